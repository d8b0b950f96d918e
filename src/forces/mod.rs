//! The force laws on the robot, one per file, and the one evaluation that sums them.
//!
//! - [`Law`]: the list of laws (the one place a new law is named) and their summation order;
//! - one file per law: [`magnetic_capacity`] (eq. 13–15), [`Drag`] (eq. 9 + Stokes + wall
//!   factor, [`haberman_sayre`]), [`apparent_weight`] (eq. 10–12), [`ElectrostaticLaw`]
//!   (eq. 16–20), [`ContactLaw`] (eq. 21–25), [`ObstacleContactLaw`] (robot–red-cell Hertz);
//! - [`ForceLaws`]: every law's constants, compiled from the spec;
//! - [`evaluate`]: every law at one [`Sample`] of state and environment, into a
//!   [`ForceBreakdown`] (per-law parts and their sum). RK4 stages, breakdowns and
//!   `Simulation::forward` all go through it.
//!
//! Adding a law: its file here, a variant of [`Law`], and its line in [`ForceLaws::force`].

mod apparent_weight;
mod breakdown;
mod contact;
mod drag;
mod electrostatic;
mod evaluate;
mod law;
mod laws;
mod magnetic;
mod obstacle_contact;
mod wall_factor;

pub use apparent_weight::apparent_weight;
pub use breakdown::ForceBreakdown;
pub use contact::{ContactLaw, ContactState};
pub use drag::{Drag, DragLaw};
pub use electrostatic::{ElectrostaticLaw, coulomb_constant};
pub use evaluate::{Sample, evaluate, stage_total};
pub use law::Law;
pub use laws::{ForceLaws, Robot};
pub use magnetic::{magnetic_capacity, magnetic_force};
pub use obstacle_contact::{NearObstacle, ObstacleContactLaw};
pub use wall_factor::{LAMBDA_MAX, haberman_sayre};
