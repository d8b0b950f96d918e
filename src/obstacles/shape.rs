//! One obstacle's geometry: the convex collider, its volume and its equivalent sphere.

use std::f64::consts::PI;

use rapier3d_f64::prelude::ColliderBuilder;

use crate::math::Real;
use crate::spec::{ObstacleShape, ObstacleSpec};

/// The rounded rim of the disc as a fraction of its half thickness \[-\].
const RIM_FRACTION: Real = 0.5;

/// The size of one obstacle, after `scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleGeometry {
    /// The shape kind.
    pub shape: ObstacleShape,
    /// Disc (or sphere) radius \[m\].
    pub radius: Real,
    /// Half thickness \[m\] (= radius for a sphere).
    pub half_thickness: Real,
    /// Volume of the collider \[m³\].
    pub volume: Real,
    /// Radius of the sphere of the same volume \[m\]: used for Stokes drag and for the
    /// robot–obstacle Hertz contact.
    pub equivalent_radius: Real,
}

impl ObstacleGeometry {
    /// The geometry a spec describes.
    ///
    /// ```
    /// use endonav::obstacles::ObstacleGeometry;
    /// use endonav::spec::ObstacleSpec;
    /// // A 7.8 µm × 2.5 µm disc with a 0.625 µm rim, by hand: core π·3.275²·2.5 = 84.2,
    /// // band π·(3.9² − 3.275²)·1.25 = 17.6, rim 2π·3.54·(π·0.625²/2) = 13.7 (µm³), so
    /// // V ≈ 1.155e-16 m³ and r_eq = (3V/4π)^{1/3} ≈ 3.02 µm.
    /// let g = ObstacleGeometry::new(&ObstacleSpec::default());
    /// assert!((g.volume - 1.155e-16).abs() < 0.01e-16, "{}", g.volume);
    /// assert!((g.equivalent_radius - 3.02e-6).abs() < 0.01e-6);
    /// ```
    pub fn new(spec: &ObstacleSpec) -> Self {
        let radius = 0.5 * spec.diameter * spec.scale;
        let (half_thickness, volume) = match spec.shape {
            ObstacleShape::Sphere => (radius, 4.0 / 3.0 * PI * radius.powi(3)),
            ObstacleShape::Biconcave => {
                let h = 0.5 * spec.thickness * spec.scale;
                let b = RIM_FRACTION * h;
                let rc = radius - b;
                // Round cylinder = cylinder (rc, half height h − b) dilated by a ball of
                // radius b: full-height core + side band + the rim (a half disc of radius b
                // revolved about the axis, by Pappus).
                let core = PI * rc * rc * 2.0 * h;
                let band = PI * (radius * radius - rc * rc) * 2.0 * (h - b);
                let rim = 2.0 * PI * (rc + 4.0 * b / (3.0 * PI)) * (0.5 * PI * b * b);
                (h, core + band + rim)
            }
        };
        Self {
            shape: spec.shape,
            radius,
            half_thickness,
            volume,
            equivalent_radius: (3.0 * volume / (4.0 * PI)).cbrt(),
        }
    }

    /// Radius of the smallest sphere enclosing the collider \[m\] (lumen checks).
    pub fn bounding_radius(&self) -> Real {
        (self.radius * self.radius + self.half_thickness * self.half_thickness).sqrt()
    }

    /// The rapier collider (friction-free, inelastic: cells slide and do not bounce).
    pub fn collider(&self, density: Real) -> ColliderBuilder {
        let b = match self.shape {
            ObstacleShape::Sphere => ColliderBuilder::ball(self.radius),
            ObstacleShape::Biconcave => {
                let rim = RIM_FRACTION * self.half_thickness;
                ColliderBuilder::round_cylinder(self.half_thickness - rim, self.radius - rim, rim)
            }
        };
        b.density(density).friction(0.0).restitution(0.0)
    }
}
