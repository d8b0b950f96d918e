//! Winding: making it consistent (flip across shared edges), measuring the capped volume, and
//! orienting every normal into the lumen.
//!
//! Convention: with right-hand-rule normals pointing *out of* the enclosed volume the
//! divergence theorem gives a positive signed volume. endonav's meshes point their normals
//! *into* the lumen, so an oriented endonav mesh has a **negative** signed capped volume.
//! Open loops are capped by a fan from the loop's centroid, wound like the surface.

use serde::Serialize;

use crate::geometry::surface::topology::Topology;
use crate::math::{Real, Vec3};

/// How the file's triangles were wound, before endonav re-oriented them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Winding {
    /// Consistent, right-hand normals into the lumen (endonav's convention).
    Inward,
    /// Consistent, right-hand normals out of the lumen (the usual CAD convention).
    Outward,
    /// Neighbouring triangles disagree: some had to be flipped.
    Inconsistent,
}

impl std::fmt::Display for Winding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Winding::Inward => "inward",
            Winding::Outward => "outward",
            Winding::Inconsistent => "inconsistent",
        })
    }
}

/// Result of [`make_consistent`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Consistency {
    /// Triangles flipped (in the smaller of the two classes of each component).
    pub flipped: usize,
    /// Shared edges still wound the same way after the sweep (a non-orientable surface).
    pub conflicts: usize,
}

/// Whether triangle `t` runs the directed edge `a → b`.
fn runs(t: &[u32; 3], a: u32, b: u32) -> bool {
    (0..3).any(|k| t[k] == a && t[(k + 1) % 3] == b)
}

/// Flips triangles so that every manifold edge is run in opposite directions by its two
/// triangles (breadth-first from each component's first triangle, then the smaller set of
/// each component is the one counted as flipped).
pub fn make_consistent(tris: &mut [[u32; 3]], topo: &Topology) -> Consistency {
    let n = tris.len();
    let mut flip = vec![false; n];
    let mut seen = vec![false; n];
    let mut out = Consistency::default();
    let mut queue = std::collections::VecDeque::new();
    let mut members = Vec::new();
    let orig: Vec<[u32; 3]> = tris.to_vec();
    let oriented = |t: usize, flip: &[bool]| -> [u32; 3] {
        let o = orig[t];
        if flip[t] { [o[0], o[2], o[1]] } else { o }
    };
    for seed in 0..n {
        if seen[seed] {
            continue;
        }
        seen[seed] = true;
        queue.push_back(seed);
        members.clear();
        while let Some(t) = queue.pop_front() {
            members.push(t);
            let tt = oriented(t, &flip);
            for &u in &topo.neighbours[t] {
                let u = u as usize;
                // The shared edge, as t runs it.
                let Some((a, b)) = (0..3)
                    .map(|k| (tt[k], tt[(k + 1) % 3]))
                    .find(|&(a, b)| orig[u].contains(&a) && orig[u].contains(&b))
                else {
                    continue;
                };
                if seen[u] {
                    if runs(&oriented(u, &flip), a, b) {
                        out.conflicts += 1;
                    }
                    continue;
                }
                seen[u] = true;
                flip[u] = runs(&orig[u], a, b);
                queue.push_back(u);
            }
        }
        // Flipping a whole component changes nothing about consistency: flip the minority.
        let k = members.iter().filter(|&&t| flip[t]).count();
        if 2 * k > members.len() {
            for &t in &members {
                flip[t] = !flip[t];
            }
        }
        out.flipped += k.min(members.len() - k);
    }
    for (t, tri) in tris.iter_mut().enumerate() {
        *tri = oriented(t, &flip);
    }
    // Each conflicting edge was seen from both sides.
    out.conflicts /= 2;
    out
}

/// Signed volume enclosed by the triangles plus a fan cap over each loop (loops as
/// [`boundary_loops`](super::topology::boundary_loops) returns them), in coordinate units³.
/// Positive when the normals point out of the volume.
pub fn capped_signed_volume(vertices: &[Vec3], tris: &[[u32; 3]], loops: &[Vec<u32>]) -> Real {
    // Relative to a point near the mesh: far-from-origin coordinates lose no precision.
    let o = vertices.first().copied().unwrap_or_else(Vec3::zeros);
    let tet = |a: &Vec3, b: &Vec3, c: &Vec3| (a - o).dot(&(b - o).cross(&(c - o))) / 6.0;
    let mut v: Real = tris
        .iter()
        .map(|t| {
            tet(
                &vertices[t[0] as usize],
                &vertices[t[1] as usize],
                &vertices[t[2] as usize],
            )
        })
        .sum();
    for lp in loops {
        let c = lp.iter().map(|&i| vertices[i as usize]).sum::<Vec3>() / lp.len().max(1) as Real;
        for k in 0..lp.len() {
            // The loop runs a → b along its triangles; the cap runs b → a.
            let a = vertices[lp[k] as usize];
            let b = vertices[lp[(k + 1) % lp.len()] as usize];
            v += tet(&b, &a, &c);
        }
    }
    v
}

/// Reverses every triangle's winding.
pub fn flip_all(tris: &mut [[u32; 3]]) {
    for t in tris {
        t.swap(1, 2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::surface::topology::{boundary_loops, topology};

    /// A unit cube's 12 triangles with outward normals.
    fn cube() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let v = (0..8)
            .map(|i| Vec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let t = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        (v, t)
    }

    #[test]
    fn cube_volume_is_one_and_flips_are_repaired() {
        let (v, mut t) = cube();
        assert!((capped_signed_volume(&v, &t, &[]) - 1.0).abs() < 1e-12);
        t[3].swap(0, 1);
        t[7].swap(1, 2);
        let topo = topology(&t);
        let c = make_consistent(&mut t, &topo);
        assert_eq!(
            c,
            Consistency {
                flipped: 2,
                conflicts: 0
            }
        );
        assert!((capped_signed_volume(&v, &t, &[]).abs() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn open_box_capped_volume_is_one() {
        // Remove the top face (z = 1: triangles 2 and 3): the fan cap restores the volume.
        let (v, mut t) = cube();
        t.drain(2..4);
        let loops = boundary_loops(&t);
        assert_eq!(loops.len(), 1);
        assert!((capped_signed_volume(&v, &t, &loops) - 1.0).abs() < 1e-12);
    }
}
