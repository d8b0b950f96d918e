//! The controller interface: called once per step, its action held through all RK4 stages.

use crate::actuation::Action;
use crate::math::Vec3;
use crate::task::Observation;

/// A policy: an observation in, an action out — usually a commanded gradient
/// (∇B_x, ∇B_y, ∇B_z) \[T/m\] (`Action::Commanded`, or a bare [`Vec3`] `.into()` it).
///
/// The simulator adds the levitation gradient (if on) to a commanded gradient and saturates
/// each component at the coil limit; the controller need not. A replay of recorded gradients
/// returns `Action::Applied`.
pub trait Controller: Send {
    /// The action to hold through the coming step.
    fn act(&mut self, obs: &Observation) -> Action;

    /// Called at the start of each episode with its seed; stateless controllers ignore it.
    fn reset(&mut self, _seed: u64) {}
}

/// The zero controller: no gradient.
impl Controller for () {
    fn act(&mut self, _obs: &Observation) -> Action {
        Action::Commanded(Vec3::zeros())
    }
}
