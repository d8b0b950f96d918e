//! The action of one step.

use crate::math::Vec3;

/// What one step applies, held through all its RK4 stages and sub-steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// A gradient (∇B_x, ∇B_y, ∇B_z) \[T/m\] commanded by a controller: the coil system adds
    /// the levitation gradient (if on) and saturates it.
    Commanded(Vec3),
    /// A gradient \[T/m\] already as applied (e.g. a recorded dataset's `grad_b*` columns):
    /// only saturated, no levitation added.
    Applied(Vec3),
}

impl Action {
    /// The gradient the action names \[T/m\].
    pub fn gradient(&self) -> Vec3 {
        match self {
            Action::Commanded(g) | Action::Applied(g) => *g,
        }
    }
}

impl From<Vec3> for Action {
    /// A bare gradient is a commanded one.
    fn from(g: Vec3) -> Self {
        Action::Commanded(g)
    }
}

impl Default for Action {
    /// No gradient commanded.
    fn default() -> Self {
        Action::Commanded(Vec3::zeros())
    }
}
