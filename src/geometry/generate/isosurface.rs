//! Triangulating the zero set of a field: marching tetrahedra, plane clipping, and relaxation
//! with re-projection onto the exact surface.
//!
//! Marching tetrahedra on the Freudenthal (6-tetrahedra-per-cube, shared main diagonal)
//! decomposition of a regular grid gives a manifold surface with no ambiguous cases: every
//! output vertex lives on a grid edge and is shared by all triangles touching that edge.
//! The open ends are then cut by planes, and a few rounds of umbrella smoothing followed by
//! Newton projection onto F = 0 even out the marching-tetrahedra slivers and put every vertex
//! on the exact surface, so the only remaining error is the facet sagitta.

use crate::geometry::surface::TriangleMesh;
use crate::math::{Real, Vec3};
use std::collections::HashMap;

/// A smooth scalar field, negative inside the lumen, whose zero set is the wall.
pub trait Field {
    /// The field value at `p`.
    fn value(&self, p: &Vec3) -> Real;

    /// Its gradient (central differences with step `1e-7` of the field's length scale).
    fn gradient(&self, p: &Vec3) -> Vec3 {
        let h = 1e-8;
        let mut g = Vec3::zeros();
        for k in 0..3 {
            let mut e = Vec3::zeros();
            e[k] = h;
            g[k] = (self.value(&(p + e)) - self.value(&(p - e))) / (2.0 * h);
        }
        g
    }

    /// `p` moved along the gradient onto the zero set (Newton, a few iterations).
    fn project(&self, p: &Vec3) -> Vec3 {
        let mut x = *p;
        for _ in 0..20 {
            let f = self.value(&x);
            let g = self.gradient(&x);
            let g2 = g.norm_squared();
            if g2 < 1e-20 {
                break;
            }
            x -= g * (f / g2);
            if f.abs() < 1e-13 {
                break;
            }
        }
        x
    }
}

/// A plane that opens the surface: the half-space `(p − point)·normal > 0` is cut away.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CutPlane {
    /// A point on the plane (the opening's centre) \[m\].
    pub point: Vec3,
    /// Unit normal pointing out of the kept domain \[-\].
    pub normal: Vec3,
}

impl CutPlane {
    fn distance(&self, p: &Vec3) -> Real {
        (p - self.point).dot(&self.normal)
    }
}

/// Marching tetrahedra over the box `[lo, hi]` with spacing `h`; triangles face −F (inwards).
pub fn marching_tetrahedra(field: &dyn Field, lo: Vec3, hi: Vec3, h: Real) -> TriangleMesh {
    let n = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / h).ceil() as usize).max(1) + 1);
    let idx = |i: usize, j: usize, k: usize| (k * n[1] + j) * n[0] + i;
    let pos = |i: usize, j: usize, k: usize| lo + Vec3::new(i as Real, j as Real, k as Real) * h;
    // Field at every grid node; exact zeros are nudged so no vertex sits on the surface.
    let mut vals = vec![0.0; n[0] * n[1] * n[2]];
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let v = field.value(&pos(i, j, k));
                vals[idx(i, j, k)] = if v == 0.0 { 1e-300 } else { v };
            }
        }
    }
    // The six tetrahedra of a cube, as corner bit masks (x = 1, y = 2, z = 4), all on 0–7.
    const TETS: [[usize; 4]; 6] = [
        [0, 1, 3, 7],
        [0, 3, 2, 7],
        [0, 2, 6, 7],
        [0, 6, 4, 7],
        [0, 4, 5, 7],
        [0, 5, 1, 7],
    ];
    let mut mesh = TriangleMesh::default();
    let mut edge_vertex: HashMap<(usize, usize), u32> = HashMap::new();
    for k in 0..n[2] - 1 {
        for j in 0..n[1] - 1 {
            for i in 0..n[0] - 1 {
                let corner = |c: usize| idx(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                let cpos = |c: usize| pos(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                for tet in TETS {
                    let g = tet.map(corner);
                    let v = g.map(|c| vals[c]);
                    let inside: Vec<usize> = (0..4).filter(|&a| v[a] < 0.0).collect();
                    if inside.is_empty() || inside.len() == 4 {
                        continue;
                    }
                    let outside: Vec<usize> = (0..4).filter(|&a| v[a] >= 0.0).collect();
                    let mut vertex = |a: usize, b: usize, mesh: &mut TriangleMesh| {
                        let key = (g[a].min(g[b]), g[a].max(g[b]));
                        *edge_vertex.entry(key).or_insert_with(|| {
                            let t = v[a] / (v[a] - v[b]);
                            let p = cpos(tet[a]) + (cpos(tet[b]) - cpos(tet[a])) * t;
                            mesh.vertices.push(p);
                            (mesh.vertices.len() - 1) as u32
                        })
                    };
                    let neg = cpos(tet[inside[0]]);
                    let tris: Vec<[u32; 3]> = if inside.len() == 1 || outside.len() == 1 {
                        let (lone, others) = if inside.len() == 1 {
                            (inside[0], outside.clone())
                        } else {
                            (outside[0], inside.clone())
                        };
                        vec![[
                            vertex(lone, others[0], &mut mesh),
                            vertex(lone, others[1], &mut mesh),
                            vertex(lone, others[2], &mut mesh),
                        ]]
                    } else {
                        let (a, b, c, d) = (inside[0], inside[1], outside[0], outside[1]);
                        let ac = vertex(a, c, &mut mesh);
                        let ad = vertex(a, d, &mut mesh);
                        let bd = vertex(b, d, &mut mesh);
                        let bc = vertex(b, c, &mut mesh);
                        vec![[ac, ad, bd], [ac, bd, bc]]
                    };
                    for t in tris {
                        mesh.triangles.push(orient_towards(&mesh.vertices, t, &neg));
                    }
                }
            }
        }
    }
    mesh
}

/// The triangle wound so that its right-hand normal points towards `target`.
fn orient_towards(vertices: &[Vec3], t: [u32; 3], target: &Vec3) -> [u32; 3] {
    let [a, b, c] = t.map(|i| vertices[i as usize]);
    if (b - a).cross(&(c - a)).dot(&(target - a)) < 0.0 {
        [t[0], t[2], t[1]]
    } else {
        t
    }
}

/// Cuts away the part of the mesh beyond `plane`; new vertices lie on crossing edges, shared
/// between the two triangles of each edge, so the result stays manifold with a planar rim.
pub fn clip(mesh: &TriangleMesh, plane: &CutPlane) -> TriangleMesh {
    let d: Vec<Real> = mesh.vertices.iter().map(|p| plane.distance(p)).collect();
    let mut out = TriangleMesh {
        vertices: mesh.vertices.clone(),
        triangles: Vec::new(),
    };
    let mut cut: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &mesh.triangles {
        let keep = t.map(|i| d[i as usize] <= 0.0);
        if keep.iter().all(|&k| k) {
            out.triangles.push(*t);
            continue;
        }
        if !keep.iter().any(|&k| k) {
            continue;
        }
        // Sutherland–Hodgman on one triangle, preserving the winding.
        let mut poly: Vec<u32> = Vec::with_capacity(4);
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            let (da, db) = (d[a as usize], d[b as usize]);
            if da <= 0.0 {
                poly.push(a);
            }
            if (da <= 0.0) != (db <= 0.0) {
                let key = (a.min(b), a.max(b));
                let v = *cut.entry(key).or_insert_with(|| {
                    let (pa, pb) = (mesh.vertices[a as usize], mesh.vertices[b as usize]);
                    let s = da / (da - db);
                    out.vertices.push(pa + (pb - pa) * s);
                    (out.vertices.len() - 1) as u32
                });
                poly.push(v);
            }
        }
        for k in 1..poly.len().saturating_sub(1) {
            out.triangles.push([poly[0], poly[k], poly[k + 1]]);
        }
    }
    compact(&out)
}

/// Drops unreferenced vertices (renumbering in first-use order, deterministic).
pub fn compact(mesh: &TriangleMesh) -> TriangleMesh {
    let mut map = vec![u32::MAX; mesh.vertices.len()];
    let mut out = TriangleMesh::default();
    for t in &mesh.triangles {
        let nt = t.map(|i| {
            if map[i as usize] == u32::MAX {
                map[i as usize] = out.vertices.len() as u32;
                out.vertices.push(mesh.vertices[i as usize]);
            }
            map[i as usize]
        });
        out.triangles.push(nt);
    }
    out
}

/// Umbrella smoothing followed by projection onto F = 0, `rounds` times. Rim vertices (on a
/// cut plane) move only along their rim and are projected onto the plane ∩ surface.
pub fn relax(mesh: &mut TriangleMesh, field: &dyn Field, planes: &[CutPlane], rounds: usize) {
    let nv = mesh.vertices.len();
    // Edge use counts identify rim edges (used once).
    let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &mesh.triangles {
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); nv];
    let mut rim_neighbours: Vec<Vec<u32>> = vec![Vec::new(); nv];
    let mut sorted: Vec<_> = edges.into_iter().collect();
    sorted.sort_unstable();
    for ((a, b), count) in sorted {
        neighbours[a as usize].push(b);
        neighbours[b as usize].push(a);
        if count == 1 {
            rim_neighbours[a as usize].push(b);
            rim_neighbours[b as usize].push(a);
        }
    }
    let plane_of = |p: &Vec3| {
        planes
            .iter()
            .min_by(|x, y| x.distance(p).abs().total_cmp(&y.distance(p).abs()))
            .copied()
    };
    for _ in 0..rounds {
        let old = mesh.vertices.clone();
        for v in 0..nv {
            let rim = !rim_neighbours[v].is_empty();
            let ring = if rim {
                &rim_neighbours[v]
            } else {
                &neighbours[v]
            };
            if ring.is_empty() {
                continue;
            }
            let mut c = Vec3::zeros();
            for &u in ring {
                c += old[u as usize];
            }
            c /= ring.len() as Real;
            // Half-way towards the centroid keeps the smoothing from folding thin triangles.
            let target = old[v] * 0.5 + c * 0.5;
            mesh.vertices[v] = match (rim, plane_of(&target)) {
                (true, Some(pl)) => project_in_plane(field, &pl, &target),
                _ => field.project(&target),
            };
        }
    }
}

/// Newton projection onto F = 0 restricted to a plane.
fn project_in_plane(field: &dyn Field, plane: &CutPlane, p: &Vec3) -> Vec3 {
    let mut x = p - plane.normal * plane.distance(p);
    for _ in 0..8 {
        let f = field.value(&x);
        let mut g = field.gradient(&x);
        g -= plane.normal * g.dot(&plane.normal);
        let g2 = g.norm_squared();
        if g2 < 1e-20 {
            break;
        }
        x -= g * (f / g2);
        if f.abs() < 1e-13 {
            break;
        }
    }
    x
}
