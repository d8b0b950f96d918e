//! The paper's straight vessel, analytically: the exact reference for every mesh query.

use crate::geometry::wall::cache::WallCache;
use crate::geometry::wall::query::Wall;
use crate::geometry::wall::sample::WallSample;
use crate::math::{MIN_VAL, Real, Vec3};

/// A straight circular tube along +x from `x = 0` to `x = length`.
///
/// The paper's vessel (Section V-A, Table I): D = 3 mm, 0.5 m long, axis through
/// (y = 0, z = 1.5 mm), so the floor is the plane z = 0 and gravity points −z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Lumen radius R \[m\].
    pub radius: Real,
    /// Length along x \[m\].
    pub length: Real,
    /// y of the axis \[m\].
    pub axis_y: Real,
    /// z of the axis \[m\].
    pub axis_z: Real,
}

impl Cylinder {
    /// The paper's vessel: D = 3 mm, L = 0.5 m, axis at y = 0, z = 1.5 mm.
    pub fn paper() -> Self {
        Self {
            radius: 1.5e-3,
            length: 0.5,
            axis_y: 0.0,
            axis_z: 1.5e-3,
        }
    }

    /// Distance of a point from the axis \[m\].
    #[inline]
    pub fn radial_offset(&self, p: &Vec3) -> Real {
        ((p.y - self.axis_y).powi(2) + (p.z - self.axis_z).powi(2)).sqrt()
    }

    /// A point on the axis at arc length `s` from the inlet \[m\].
    pub fn axis_point(&self, s: Real) -> Vec3 {
        Vec3::new(s, self.axis_y, self.axis_z)
    }
}

impl Wall for Cylinder {
    /// Exact nearest wall point, distance and inward normal.
    ///
    /// On the axis itself the direction is undefined; the floor (normal +z) is chosen.
    #[inline]
    fn query(&self, p: &Vec3, _cache: &mut WallCache) -> WallSample {
        let dy = p.y - self.axis_y;
        let dz = p.z - self.axis_z;
        let rho = (dy * dy + dz * dz).sqrt();
        let (uy, uz) = if rho > MIN_VAL {
            (dy / rho, dz / rho)
        } else {
            (0.0, -1.0)
        };
        WallSample {
            distance: self.radius - rho,
            normal: Vec3::new(0.0, -uy, -uz),
            closest: Vec3::new(
                p.x,
                self.axis_y + self.radius * uy,
                self.axis_z + self.radius * uz,
            ),
            far: false,
        }
    }

    /// Whether the point has left through an end plane (x < 0 or x > length).
    #[inline]
    fn exited(&self, p: &Vec3) -> bool {
        p.x < 0.0 || p.x > self.length
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_point_has_upward_normal() {
        let c = Cylinder::paper();
        let w = c.query(&Vec3::new(0.1, 0.0, 0.5e-3), &mut WallCache::default());
        assert!((w.distance - 0.5e-3).abs() < 1e-15);
        assert!((w.normal - Vec3::z()).norm() < 1e-15);
        assert!(w.closest.z.abs() < 1e-15);
    }

    #[test]
    fn table_ii_row_1_is_indented_about_30_um() {
        // Table II row 1: y = -1.28 mm, z = 1.51 mm; r = 250 µm.
        let c = Cylinder::paper();
        let w = c.query(
            &Vec3::new(0.11604, -0.00128, 0.00151),
            &mut WallCache::default(),
        );
        let delta = w.gap(250e-6);
        assert!((delta + 30.04e-6).abs() < 0.1e-6, "delta = {delta}");
    }
}
