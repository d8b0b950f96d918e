//! A tube triangle mesh around a centerline graph (N-gon rings), for anatomies without a mesh.

use crate::geometry::centerline::CenterlineIndex;
use crate::geometry::surface::TriangleMesh;
use crate::math::{MIN_VAL, Real, Vec3, perpendicular};

/// Rings are placed at most this many local radii apart along a branch \[-\].
const RING_SPACING: Real = 1.0;

/// The tube wall of every branch of `graph`: rings of `sides` vertices on the radius R(s),
/// frames carried by parallel transport, the ends left open (inlet and outlets).
///
/// Where branches meet, the triangles of one branch that lie inside another branch's lumen
/// are dropped, so the junction has no internal walls (the seam it leaves is a few
/// triangles wide; the lumen check of [`crate::obstacles::ObstacleWall`] covers it).
pub fn tube_mesh(index: &CenterlineIndex, sides: u32) -> TriangleMesh {
    let graph = index.graph();
    let n = sides.max(3) as usize;
    let mut mesh = TriangleMesh::default();
    for (bi, br) in graph.branches.iter().enumerate() {
        let len = br.length();
        let r_min = br.radii.iter().cloned().fold(Real::INFINITY, Real::min);
        let rings = ((len / (RING_SPACING * r_min.max(MIN_VAL))).ceil() as usize).max(1);
        let (_, t0, _) = br.at(0.0);
        let mut normal = perpendicular(&t0);
        let base = mesh.vertices.len() as u32;
        for k in 0..=rings {
            let s = len * k as Real / rings as Real;
            let (c, t, r) = br.at(s);
            // Parallel transport of the frame.
            normal = normal - t * normal.dot(&t);
            normal /= normal.norm().max(MIN_VAL);
            let binormal = t.cross(&normal);
            for j in 0..n {
                let a = std::f64::consts::TAU * j as Real / n as Real;
                mesh.vertices
                    .push(c + (normal * a.cos() + binormal * a.sin()) * r);
            }
        }
        for k in 0..rings {
            for j in 0..n {
                let a = base + (k * n + j) as u32;
                let b = base + (k * n + (j + 1) % n) as u32;
                let c = a + n as u32;
                let d = b + n as u32;
                for tri in [[a, c, b], [b, c, d]] {
                    let centroid =
                        tri.iter().map(|&i| mesh.vertices[i as usize]).sum::<Vec3>() / 3.0;
                    if !inside_other_branch(index, bi, &centroid) {
                        mesh.triangles.push(tri);
                    }
                }
            }
        }
    }
    mesh
}

/// Whether `p` lies well inside the lumen of a branch other than `skip`: within 97 % of the
/// radius of that branch's nearest point, not past its ends.
fn inside_other_branch(index: &CenterlineIndex, skip: usize, p: &Vec3) -> bool {
    let graph = index.graph();
    (0..graph.branches.len()).any(|b| {
        b != skip
            && index.nearest_on_scan(b, p).is_some_and(|h| {
                let br = &graph.branches[b];
                let (i, x) = (h.segment, h.x);
                let over = h.along - x;
                let past_end = (i == 0 && over < 0.0) || (i + 2 == br.points.len() && over > 0.0);
                let u = x / index.segment(b, i).1.max(MIN_VAL);
                let radius = br.radii[i] + (br.radii[i + 1] - br.radii[i]) * u;
                !past_end && h.distance() < 0.97 * radius
            })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::centerline::{Branch, CenterlineGraph};

    #[test]
    fn straight_tube_vertices_lie_on_the_radius() {
        let g = CenterlineGraph {
            branches: vec![Branch::new(
                vec![Vec3::zeros(), Vec3::new(0.01, 0.0, 0.0)],
                vec![1e-3, 1e-3],
            )],
        };
        let m = tube_mesh(&CenterlineIndex::new(g), 12);
        // 10 spacings of R = 1 mm → 11 rings of 12 vertices, 2·12·10 triangles.
        assert_eq!(m.vertices.len(), 11 * 12);
        assert_eq!(m.triangles.len(), 240);
        for v in &m.vertices {
            assert!(((v.y * v.y + v.z * v.z).sqrt() - 1e-3).abs() < 1e-15);
        }
    }
}
