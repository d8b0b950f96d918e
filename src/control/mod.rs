//! Who chooses the magnetic gradients: the `Controller` trait, scripted schedules (the
//! paper's scenario presets are in `crate::task`), the centerline autopilot, its noisy variant, random
//! gradients, replay of a recorded dataset, and ONNX policies (feature `onnx`).

mod autopilot;
mod build;
mod controller;
mod noisy;
#[cfg(feature = "onnx")]
mod onnx;
mod random;
mod replay;
mod route;
mod scripted;

pub use autopilot::{Autopilot, AutopilotParams};
pub use build::build;
pub use controller::Controller;
pub use noisy::Noisy;
#[cfg(feature = "onnx")]
pub use onnx::OnnxPolicy;
pub use random::RandomGradients;
pub use replay::Replay;
pub use route::Route;
pub use scripted::Scripted;
