//! The paper's coil system: a uniform gradient, each component limited (Section IV).

use crate::actuation::Action;
use crate::math::{Real, Vec3};

/// Each component of `gradient` \[T/m\] clamped to ±`limit` \[T/m\].
#[inline]
pub fn saturate(gradient: &Vec3, limit: Real) -> Vec3 {
    gradient.map(|g| g.clamp(-limit, limit))
}

/// `gradient` \[T/m\] scaled down to norm at most `limit` \[T/m\], its direction kept.
///
/// ```
/// use endonav::actuation::saturate_magnitude;
/// use endonav::math::Vec3;
/// // (2, −3, 0.9) has norm 3.71618; limited to 1 T/m: (0.53819, −0.80728, 0.24218).
/// let g = saturate_magnitude(&Vec3::new(2.0, -3.0, 0.9), 1.0);
/// assert!((g - Vec3::new(0.53819, -0.80728, 0.24218)).norm() < 1e-5);
/// ```
#[inline]
pub fn saturate_magnitude(gradient: &Vec3, limit: Real) -> Vec3 {
    let n2 = gradient.norm_squared();
    if n2 > limit * limit {
        gradient * (limit / n2.sqrt())
    } else {
        *gradient
    }
}

/// The coil system of the paper: the gradient is the same everywhere, each component
/// saturated at `max_gradient`; with the levitation toggle on, |W_a| / (τ_m V M_sat) along
/// `up` (∇B_z for the paper's gravity) is added to every commanded gradient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradientCoils {
    /// Coil limit \[T/m\]: per gradient component, or on the norm when `magnitude`.
    pub max_gradient: Real,
    /// Limit the gradient's norm rather than each component (`actuation.saturation`).
    pub magnitude: bool,
    /// The gradient along `up` added by the levitation toggle \[T/m\] (0 when off).
    pub levitation_gradient: Real,
    /// The unit vector opposite gravity \[-\] ((0, 0, 1) for the paper's gravity).
    pub up: Vec3,
}

impl GradientCoils {
    /// The gradient the coils apply for `action` \[T/m\].
    ///
    /// ```
    /// use endonav::actuation::{Action, GradientCoils};
    /// use endonav::math::Vec3;
    /// let coils = GradientCoils {
    ///     max_gradient: 1.0,
    ///     magnitude: false,
    ///     levitation_gradient: 0.05,
    ///     up: Vec3::z(),
    /// };
    /// let g = coils.apply(&Action::Commanded(Vec3::new(2.0, 0.0, 0.1)));
    /// assert_eq!(g, Vec3::new(1.0, 0.0, 0.1 + 0.05));
    /// // An applied gradient is only saturated.
    /// assert_eq!(coils.apply(&Action::Applied(Vec3::new(0.0, -3.0, 0.1))), Vec3::new(0.0, -1.0, 0.1));
    /// ```
    #[inline]
    pub fn apply(&self, action: &Action) -> Vec3 {
        let g = match action {
            Action::Commanded(c) | Action::Directed { gradient: c, .. } => c + self.levitation(),
            Action::Applied(g) => *g,
            // Currents mean nothing to the paper's uniform gradient (refused by `step`).
            Action::Currents(_) => return Vec3::zeros(),
        };
        if self.magnitude {
            saturate_magnitude(&g, self.max_gradient)
        } else {
            saturate(&g, self.max_gradient)
        }
    }
}

impl GradientCoils {
    /// The gradient the levitation toggle adds \[T/m\]: `levitation_gradient` along `up`, with
    /// −0 in the components `up` does not have (adding −0 changes no bit, so with the paper's
    /// gravity only ∇B_z changes).
    #[inline]
    pub fn levitation(&self) -> Vec3 {
        self.up.map(|u| {
            if u == 0.0 {
                -0.0
            } else {
                u * self.levitation_gradient
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturation_is_per_component() {
        let g = saturate(&Vec3::new(2.0, -3.0, 0.5), 1.0);
        assert_eq!(g, Vec3::new(1.0, -1.0, 0.5));
    }

    #[test]
    fn magnitude_saturation_keeps_the_direction_at_the_limit() {
        // Issue #15: (2, −3, 0.9) becomes that direction with norm 1; inside the limit the
        // gradient is unchanged.
        let c = Vec3::new(2.0, -3.0, 0.9);
        let coils = GradientCoils {
            max_gradient: 1.0,
            magnitude: true,
            levitation_gradient: 0.0,
            up: Vec3::z(),
        };
        let g = coils.apply(&Action::Applied(c));
        assert!((g.norm() - 1.0).abs() < 1e-15, "{g:?}");
        assert!((g.normalize() - c.normalize()).norm() < 1e-15, "{g:?}");
        let small = Vec3::new(0.3, -0.4, 0.5);
        assert_eq!(coils.apply(&Action::Applied(small)), small);
        // The paper's rule clamps each component instead: norm √3 for this vector.
        let paper = GradientCoils {
            magnitude: false,
            ..coils
        };
        let p = paper.apply(&Action::Applied(c));
        assert_eq!(p, Vec3::new(1.0, -1.0, 0.9));
    }
}
