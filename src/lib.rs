//! endonav: a physics-informed simulator of magnetic micro-robots navigating blood vessels,
//! and a generator of reinforcement-learning datasets from that navigation.
//!
//! The physics is that of the paper in `docs/physics.md` (Sections III and V); the
//! architecture follows MuJoCo's spec → model → data split:
//!
//! - [`Spec`]: what the user wrote (TOML, Table I defaults), built by
//!   [`Spec::resolve`] from layers ([`spec`]);
//! - [`Model`]: `Model::compile(&spec)`, validated and precomputed, read-only;
//! - [`Data`]: the state that changes;
//! - [`Simulation`]: `reset(seed)`, `step(action)`, `forward()`.
//!
//! One step: the controller's [`actuation::Action`] → [`actuation::GradientCoils`] → RK4
//! ([`integrate`]) whose every stage sums the laws of [`forces`] at the state, the flow
//! ([`flow`]) and the wall ([`geometry`]) sampled there → [`task`] judges it (reward, end) →
//! observers ([`run`]) see one record.
//!
//! ```
//! use endonav::{Simulation, Spec, math::Vec3};
//! let mut sim = Simulation::new(&Spec::default()).unwrap();
//! let out = sim.step(Vec3::new(-0.3, 0.0, 0.0)).unwrap();
//! assert_eq!(out.step, 0);
//! assert!((out.t - 2e-4).abs() < 1e-18);
//! ```

pub mod actuation;
pub mod batch;
pub mod control;
pub mod data;
pub mod error;
pub mod export;
pub mod flow;
pub mod forces;
pub mod geometry;
pub mod integrate;
pub mod math;
pub mod model;
pub mod obstacles;
pub mod plot;
pub mod run;
pub mod sim;
pub mod spec;
pub mod task;
pub mod teleop;

pub use data::Data;
pub use model::Model;
pub use sim::{Decision, Simulation, StepOutcome};
pub use spec::Spec;
