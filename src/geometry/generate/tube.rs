//! Sweeping a circle along a planar centerline: the ring mesh shared by the tube generators.

use crate::geometry::surface::TriangleMesh;
use crate::math::{Real, Vec3};

/// One ring of the sweep: a centre, the unit tangent there, and the lumen radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ring {
    /// Ring centre on the centerline \[m\].
    pub centre: Vec3,
    /// Unit tangent of the centerline, pointing downstream \[-\].
    pub tangent: Vec3,
    /// Lumen radius of the ring \[m\].
    pub radius: Real,
}

/// The triangulated tube through `rings`, `segments` vertices per ring, open at both ends.
///
/// The centerline must lie in a plane z = const, so the fixed frame normal n = −z is
/// perpendicular to every tangent; b = t × n completes the right-handed frame (t, n, b).
/// Vertex j of a ring sits at angle θ_j = 2πj/N from n, so vertex 0 of every ring is on the
/// floor (the lowest point of the ring). Triangles are wound so that the right-hand normal
/// points into the lumen (t × ∂θ = −radial).
pub fn sweep(rings: &[Ring], segments: usize) -> TriangleMesh {
    let n_axis = -Vec3::z();
    let mut vertices = Vec::with_capacity(rings.len() * segments);
    for ring in rings {
        let b = ring.tangent.cross(&n_axis);
        for j in 0..segments {
            let theta = std::f64::consts::TAU * j as Real / segments as Real;
            let radial = n_axis * theta.cos() + b * theta.sin();
            vertices.push(ring.centre + radial * ring.radius);
        }
    }
    let mut triangles = Vec::with_capacity(2 * segments * rings.len().saturating_sub(1));
    let id = |i: usize, j: usize| (i * segments + j % segments) as u32;
    for i in 0..rings.len().saturating_sub(1) {
        for j in 0..segments {
            triangles.push([id(i, j), id(i + 1, j), id(i, j + 1)]);
            triangles.push([id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriangleMesh {
        vertices,
        triangles,
    }
}

/// Circumferential facet sagitta of an N-gon inscribed in a circle of radius `radius`:
/// R(1 − cos(π/N)) \[m\].
pub fn ring_sagitta(radius: Real, segments: usize) -> Real {
    radius * (1.0 - (std::f64::consts::PI / segments as Real).cos())
}

/// Number of rings (at least 2) so that the swept mesh has at most `max_triangles`.
pub fn rings_for_budget(max_triangles: usize, segments: usize) -> usize {
    (max_triangles / (2 * segments)).max(1) + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_sweep_points_into_the_lumen() {
        let rings: Vec<Ring> = (0..3)
            .map(|i| Ring {
                centre: Vec3::new(i as Real, 0.0, 0.0),
                tangent: Vec3::x(),
                radius: 0.5,
            })
            .collect();
        let m = sweep(&rings, 8);
        assert_eq!(m.triangles.len(), 2 * 8 * 2);
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            let n = (b - a).cross(&(c - a));
            let centroid = (a + b + c) / 3.0;
            // Into the lumen = towards the axis (y = z = 0), by construction.
            let to_axis = Vec3::new(0.0, -centroid.y, -centroid.z);
            assert!(n.dot(&to_axis) > 0.0);
        }
        // Vertex 0 of each ring is the floor point (−z).
        assert!((m.vertices[0] - Vec3::new(0.0, 0.0, -0.5)).norm() < 1e-15);
    }
}
