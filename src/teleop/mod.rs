//! The interactive teleoperation panel of the paper's Section V-B, and the logic under it.
//!
//! - [`TeleopState`]: the panel as a plain state machine (keys → gradient, sliders,
//!   levitation, reset, pause, export), testable without a display;
//! - [`Session`]: the simulation and the full record of the current episode, exported as a
//!   run folder exactly like `endonav run` writes one;
//! - [`Runner`]: the 5 kHz simulation thread, paced to the wall clock, linked to the window by
//!   a mutex it takes once per batch;
//! - [`scene`]: the 3D workspace's geometry and orbit camera (no GUI types);
//! - `run_window` (feature `teleop`): the eframe/egui window with the five components
//!   A (3D workspace), B (hemodynamic monitor), C (gradient controller), D (utilities),
//!   E (force diagnostic).

#[cfg(feature = "teleop")]
mod app;
#[cfg(feature = "teleop")]
mod draw;
#[cfg(feature = "teleop")]
mod history;
mod runner;
pub mod scene;
mod session;
mod state;

#[cfg(feature = "teleop")]
pub use app::{WindowOptions, WindowReport, run_window};
pub use runner::{Link, Runner, SNAPSHOT_EVERY, Snapshot, Status};
pub use session::{Session, TeleopError};
pub use state::{Controls, DEFAULT_SENSITIVITY, HeldKeys, RTF_RANGE, Request, TeleopState};
