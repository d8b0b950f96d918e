//! From an action to the magnetic field and gradient at the robot.
//!
//! - [`Action`]: what a controller or a caller hands `Simulation::step`: a commanded gradient,
//!   one already applied, or coil currents;
//! - [`GradientCoils`]: the paper's coil system (Section IV), a uniform gradient saturated per
//!   component at the coil limit, with the levitation toggle of Section V-B;
//! - coil systems (docs/coils.md): [`CurrentLoop`] (exact loop field, with
//!   [`LoopIntegrals`]), [`PointDipole`] (calibrated sources), [`Coil`], [`CoilSystem`] (the
//!   TOML file and the `six_coil` preset), [`Field`] (B and ∇B at a point);
//! - the coil modes: [`CoilDrive`] ([`DriveMode`]: [`Currents`] as the action, or the
//!   gradient command through [`solve_currents`]).

mod action;
mod coil;
mod compile;
mod current_loop;
mod currents;
mod dipole;
mod drive;
mod field;
mod gradient;
mod loop_integrals;
mod reach;
mod solve;
mod system;
mod system_file;

pub use action::Action;
pub use coil::{Coil, CoilModel};
pub use current_loop::CurrentLoop;
pub use currents::Currents;
pub use dipole::PointDipole;
pub use drive::{CoilDrive, DriveMode};
pub use field::{Field, MU_0, SymField};
pub use gradient::{GradientCoils, saturate, saturate_magnitude};
pub use loop_integrals::{LoopIntegrals, SERIES_LIMIT};
pub use reach::{Reach, max_gradient_at};
pub use solve::solve_currents;
pub use system::{CoilSystem, MAX_COILS};
pub use system_file::SIX_COIL_TOML;
