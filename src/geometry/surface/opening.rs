//! Open boundary loops as inlets and outlets: centre, outward normal, equivalent diameter,
//! planarity.

use serde::Serialize;

use crate::math::{MIN_VAL, Real, Vec3};

/// One open boundary loop of a vessel mesh, seen as a disc the robot may leave through.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Opening {
    /// Area centroid of the loop (on its best-fit plane) \[m\].
    pub centre: Vec3,
    /// Unit normal of the best-fit plane, pointing out of the lumen \[-\].
    pub normal: Vec3,
    /// Area of the loop projected on that plane \[m²\].
    pub area: Real,
    /// Loop length \[m\].
    pub perimeter: Real,
    /// Equivalent diameter: that of the circle with the loop's perimeter, perimeter/π \[m\].
    /// This is the convention of the `../shared/meshes` README (it reproduces its table; the
    /// area-based value is lower for non-planar or non-convex loops).
    pub diameter: Real,
    /// Area-equivalent diameter √(4·area/π) of the projected loop \[m\].
    pub area_diameter: Real,
    /// Largest distance of a loop vertex from the centre \[m\].
    pub max_radius: Real,
    /// Planarity: largest distance of a loop vertex from the best-fit plane \[m\].
    pub planarity: Real,
    /// Number of vertices on the loop.
    pub vertices: usize,
}

impl Opening {
    /// The opening of a loop given in its triangles' edge direction on a mesh whose normals
    /// point into the lumen (then the loop's vector area points out of the lumen).
    ///
    /// The plane is the one normal to the loop's vector area ½Σ pᵢ × pᵢ₊₁ (for a planar loop,
    /// its own plane); the area is that vector's length, the area of the projection.
    pub fn from_loop(points: &[Vec3]) -> Self {
        let n = points.len().max(1);
        let c0 = points.iter().sum::<Vec3>() / n as Real;
        let mut vec_area = Vec3::zeros();
        for k in 0..points.len() {
            let a = points[k] - c0;
            let b = points[(k + 1) % points.len()] - c0;
            vec_area += a.cross(&b) * 0.5;
        }
        let area = vec_area.norm();
        let normal = if area > MIN_VAL {
            vec_area / area
        } else {
            Vec3::z()
        };
        // Area centroid of the fan, projected on the plane.
        let mut centre = Vec3::zeros();
        let mut wsum = 0.0;
        for k in 0..points.len() {
            let a = points[k] - c0;
            let b = points[(k + 1) % points.len()] - c0;
            let w = a.cross(&b).dot(&normal) * 0.5;
            centre += (a + b) / 3.0 * w;
            wsum += w;
        }
        let mut centre = if wsum.abs() > MIN_VAL {
            c0 + centre / wsum
        } else {
            c0
        };
        // The best-fit plane through the mean point; the centre is put on it.
        centre -= normal * (centre - c0).dot(&normal);
        let planarity = points
            .iter()
            .map(|p| (p - c0).dot(&normal).abs())
            .fold(0.0, Real::max);
        let max_radius = points
            .iter()
            .map(|p| (p - centre).norm())
            .fold(0.0, Real::max);
        let perimeter: Real = (0..points.len())
            .map(|k| (points[(k + 1) % points.len()] - points[k]).norm())
            .sum();
        Opening {
            centre,
            normal,
            area,
            perimeter,
            diameter: perimeter / std::f64::consts::PI,
            area_diameter: (4.0 * area / std::f64::consts::PI).sqrt(),
            max_radius,
            planarity,
            vertices: points.len(),
        }
    }

    /// Signed distance of `p` beyond the opening's plane, along the outward normal \[m\].
    #[inline]
    pub fn beyond(&self, p: &Vec3) -> Real {
        (p - self.centre).dot(&self.normal)
    }

    /// Distance of `p` from the opening's axis (the line through the centre along the normal)
    /// \[m\].
    #[inline]
    pub fn lateral(&self, p: &Vec3) -> Real {
        let d = p - self.centre;
        (d - self.normal * d.dot(&self.normal)).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_polygon_gives_its_area_and_normal() {
        // A 64-gon of circumradius 1 in z = 2, counter-clockwise seen from +z:
        // area = (N/2) sin(2π/N) (the polygon's exact area), normal +z.
        let n = 64;
        let pts: Vec<Vec3> = (0..n)
            .map(|k| {
                let a = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                Vec3::new(a.cos() + 5.0, a.sin(), 2.0)
            })
            .collect();
        let o = Opening::from_loop(&pts);
        let exact = 0.5 * n as f64 * (2.0 * std::f64::consts::PI / n as f64).sin();
        assert!((o.area - exact).abs() < 1e-12);
        assert!((o.normal - Vec3::z()).norm() < 1e-12);
        assert!((o.centre - Vec3::new(5.0, 0.0, 2.0)).norm() < 1e-12);
        assert!(o.planarity < 1e-12);
    }
}
