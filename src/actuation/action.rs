//! The action of one step.

use crate::actuation::Currents;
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
    /// A commanded gradient \[T/m\] (as [`Action::Commanded`]) with the direction of the field
    /// the `field` mode makes at the robot (any length; zero: the spec's `field_direction`,
    /// or along the gradient). The other modes ignore the direction.
    Directed {
        /// The gradient command (∇B_x, ∇B_y, ∇B_z) \[T/m\].
        gradient: Vec3,
        /// The field's direction \[-\] (normalised where used).
        direction: Vec3,
    },
    /// Coil currents \[A\] for a coil mode (`[actuation] mode = "currents"` or `"field"`),
    /// clamped to the coil system's limits.
    Currents(Currents),
}

impl Action {
    /// The gradient the action names \[T/m\] (zero for currents).
    pub fn gradient(&self) -> Vec3 {
        match self {
            Action::Commanded(g) | Action::Applied(g) => *g,
            Action::Directed { gradient, .. } => *gradient,
            Action::Currents(_) => Vec3::zeros(),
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
