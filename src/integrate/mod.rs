//! Fixed-step RK4 with contact sub-stepping.
//!
//! Each logged step of `dt` is split into `n` equal sub-steps, `n = 1` in free flight; near or
//! in contact `n` is chosen so that (a) ω·h ≤ `integrator.stability`, ω being the contact's
//! natural frequency at the expected peak indentation on the stiffer (unloading) branch, and
//! (b) the normal motion per sub-step is at most `integrator.resolution` of that peak.
//! The contact memory is updated after every sub-step; RK4 stages see it frozen. The action is
//! held through all stages and sub-steps; stages produce no records. Every force of every
//! stage comes from [`crate::forces::evaluate`].

mod fluid;
mod magnet;
mod step;
mod substeps;
mod wall_step;

pub use magnet::coil_force;
pub use step::{advance, advance_coils, forward, reevaluate};
pub use substeps::{SubstepRule, substeps};

use crate::flow::{Flow, SinusoidRotor};
use crate::forces::ForceLaws;
use crate::geometry::Anatomy;
use crate::math::Real;
use crate::spec::IntegratorSpec;

/// What a step reads of the model: the laws, the vessel, the flow, the integrator.
#[derive(Clone, Copy, Debug)]
pub struct Physics<'a> {
    /// Every force law's constants.
    pub laws: &'a ForceLaws,
    /// The vessel.
    pub anatomy: &'a Anatomy,
    /// The blood flow.
    pub flow: &'a Flow,
    /// The integrator's constants.
    pub integrator: &'a Integrator,
}

/// The integrator's constants, compiled once per model.
#[derive(Clone, Debug)]
pub struct Integrator {
    /// Logged step dt \[s\].
    pub dt: Real,
    /// The `[integrator]` settings.
    settings: IntegratorSpec,
    /// The sub-step rule's precomputed constants.
    rule: SubstepRule,
    /// The model's flow when it is the paper's uniform sinusoid (its stage velocities by
    /// rotation, see [`SinusoidRotor`]).
    rotor: Option<SinusoidRotor>,
    /// The robot's inertia m + C_A ρ_f V \[kg\] (m without the added mass).
    mass: Real,
    /// Exact wall distances within this reach of the robot's centre \[m\].
    reach: Real,
}

impl Integrator {
    /// The reach of the integrator's wall queries for a robot of radius `radius` \[m\]: exact
    /// within two radii (contact and the strongest electrostatic pull); farther, a mesh may
    /// answer from its cache (see `Anatomy::query_within`).
    pub fn wall_reach(radius: Real) -> Real {
        2.0 * radius
    }

    /// The constants for `settings` with the robot and contact law of `laws` in `flow`.
    pub fn compile(settings: &IntegratorSpec, laws: &ForceLaws, flow: &Flow) -> Self {
        let dt = settings.dt;
        // The added mass moves with the robot: it is inertia in contact as in free flight.
        let mass = laws.inertia();
        Self {
            dt,
            rule: SubstepRule::new(&laws.contact, mass, dt, settings),
            rotor: SinusoidRotor::new(flow, dt),
            settings: settings.clone(),
            mass,
            reach: Self::wall_reach(laws.robot.radius),
        }
    }

    /// The `[integrator]` settings.
    pub fn settings(&self) -> &IntegratorSpec {
        &self.settings
    }
}
