//! Angle-weighted pseudo-normals of an inward-oriented surface (Bærentzen & Aanæs 2005): the
//! sign of a wall query's distance is the side of the closest feature's pseudo-normal.

use std::collections::HashMap;

use crate::math::Vec3;

/// Inward face normals, per-triangle edge pseudo-normals (sum of the adjacent faces'
/// normals) and angle-weighted vertex pseudo-normals.
pub(crate) type Normals = (Vec<Vec3>, Vec<[Vec3; 3]>, Vec<Vec3>);

pub(crate) fn pseudo_normals(vertices: &[Vec3], triangles: &[[u32; 3]]) -> Normals {
    let face: Vec<Vec3> = triangles
        .iter()
        .map(|t| {
            let (a, b, c) = (
                vertices[t[0] as usize],
                vertices[t[1] as usize],
                vertices[t[2] as usize],
            );
            (b - a)
                .cross(&(c - a))
                .try_normalize(0.0)
                .unwrap_or_else(Vec3::zeros)
        })
        .collect();
    let mut edge_sum: HashMap<(u32, u32), Vec3> = HashMap::with_capacity(triangles.len() * 2);
    let mut vertex = vec![Vec3::zeros(); vertices.len()];
    for (i, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let key = if a < b { (a, b) } else { (b, a) };
            *edge_sum.entry(key).or_insert_with(Vec3::zeros) += face[i];
            // Angle at corner k.
            let p = vertices[t[k] as usize];
            let u = vertices[t[(k + 1) % 3] as usize] - p;
            let w = vertices[t[(k + 2) % 3] as usize] - p;
            let angle = u.angle(&w);
            if angle.is_finite() {
                vertex[t[k] as usize] += face[i] * angle;
            }
        }
    }
    let edges = triangles
        .iter()
        .map(|t| {
            let e = |k: usize| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edge_sum[&if a < b { (a, b) } else { (b, a) }]
            };
            [e(0), e(1), e(2)]
        })
        .collect();
    (face, edges, vertex)
}
