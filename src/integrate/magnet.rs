//! The magnetic force that depends on the stage position (coil modes), or none.

use crate::actuation::{CoilDrive, CoilSystem, Currents};
use crate::data::Data;
use crate::forces::{ForceLaws, Magnetisation};
use crate::math::Vec3;

/// The magnetic force that depends on the stage's position (coil modes), or none (the
/// paper's uniform gradient, whose force is fixed through the step): resolved at compile
/// time, so the gradient mode's step is the same code as without coil modes.
pub(super) trait StageMagnet {
    /// Whether there is a position-dependent magnetic force.
    const ON: bool;
    /// The force at `p` \[N\].
    fn force(&self, p: &Vec3) -> Vec3;

    /// The force at the step's start position `p` \[N\] (what the caller may have evaluated).
    #[inline(always)]
    fn start_force(&self, p: &Vec3) -> Vec3 {
        self.force(p)
    }

    /// The force at a sub-step's end `p` \[N\]; at the step's end (`last`), keeping what the
    /// next step can reuse in `data`.
    #[inline(always)]
    fn end_force(&self, p: &Vec3, _data: &mut Data, _last: bool) -> Vec3 {
        self.force(p)
    }
}

/// The paper's gradient: no position-dependent force.
pub(super) struct Uniform;

impl StageMagnet for Uniform {
    const ON: bool = false;
    #[inline(always)]
    fn force(&self, _: &Vec3) -> Vec3 {
        Vec3::zeros()
    }
}

/// A coil system with its currents held through the step, on the robot's moment.
pub(super) struct CoilMagnet<'a> {
    pub(super) drive: &'a CoilDrive,
    pub(super) currents: &'a Currents,
    pub(super) magnetisation: &'a Magnetisation,
    /// The force at the step's start position, already evaluated \[N\].
    pub(super) start: Vec3,
}

impl StageMagnet for CoilMagnet<'_> {
    const ON: bool = true;
    #[inline(always)]
    fn end_force(&self, p: &Vec3, data: &mut Data, last: bool) -> Vec3 {
        if !last {
            return self.force(p);
        }
        // The coils' fields per ampere, kept for the next step's start (same position); their
        // sum is `force`'s to the bit (the same terms added in the same order).
        let q = p + self.drive.origin;
        self.drive.system.unit_fields_into(&q, &mut data.coil_units);
        data.coil_units_at = *p;
        let f = CoilSystem::combine(&data.coil_units, self.currents.as_slice());
        self.magnetisation.force(&f)
    }
    #[inline(always)]
    fn start_force(&self, _: &Vec3) -> Vec3 {
        self.start
    }
    #[inline(always)]
    fn force(&self, p: &Vec3) -> Vec3 {
        self.magnetisation
            .force(&self.drive.field_at(p, self.currents))
    }
}

/// The coil system's magnetic force at `p` \[m\] with `currents` \[A\] \[N\] (coil modes).
pub fn coil_force(laws: &ForceLaws, drive: &CoilDrive, p: &Vec3, currents: &Currents) -> Vec3 {
    laws.magnetisation.force(&drive.field_at(p, currents))
}
