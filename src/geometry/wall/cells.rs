//! Certified face cells, precomputed at load: exact wall queries in contact at the cost of
//! four dot products.
//!
//! The cell of triangle t is the polytope above t bounded by its face plane (height h from 0
//! to a certified H_t), one plane per edge and up to [`MAX_EXTRA`] more: across an edge where
//! the neighbour u rises into the lumen (a concave wall, e.g. the inside of a tube), the
//! bisector plane `h_t(p) = π_u(p)` (t's side is where t's plane is the nearer); elsewhere (a
//! flat or convex edge, or an opening) the plane through the edge perpendicular to t; and the
//! bisector with any other triangle sharing a vertex that would otherwise intrude. Inside the
//! cell the foot of the perpendicular lies in t, so the distance to t is h. H_t is certified
//! at load against every triangle u whose box comes within H_t of the cell's box, by one of
//! three bounds valid on the whole cell (its vertices are enumerated: at most 8 planes):
//!
//! 1. u lies on or below t's plane: dist(p, u) ≥ h(p);
//! 2. u's plane is no nearer than t's at the cell's six vertices: dist(p, u) ≥ π_u(p) ≥ h(p)
//!    (π_u − h is linear, so its minimum over the cell is at a vertex);
//! 3. u's box is at least H_t from the cell's box: dist(p, u) ≥ H_t ≥ h(p).
//!
//! Triangles whose boxes are farther than H_t from the cell's box are farther than H_t from
//! every cell point. So for p in the cell, t is a nearest triangle and h the exact wall
//! distance (up to a tolerance of 1e-12 × the mesh size for coplanar neighbours). When some
//! triangle passes no bound, H_t is halved (four times at most, else the triangle has no
//! cell). A query walks from the last cell to the neighbour across the violated edge.

use std::collections::HashMap;

use parry3d_f64::bounding_volume::Aabb;

use crate::math::{Real, Vec3, to_parry};

/// Tolerance of the certificate relative to the triangle's longest edge: files in f32
/// (binary STL) leave "coplanar" neighbours folded by ~1e-7 of their size.
pub(crate) const TOLERANCE: Real = 1e-6;

/// Most triangles a cell is certified against (its height is lowered until so).
pub(crate) const MAX_ROW: usize = 400;

/// Most cells a query walks through from the last one.
pub(crate) const HOPS: usize = 4;

/// No cell (index sentinel).
pub(crate) const NO_CELL: u32 = u32::MAX;

/// Most bisector planes with vertex neighbours added to a cell.
pub(crate) const MAX_EXTRA: usize = 3;

/// Most planes bounding a cell's sides.
const MAX_PLANES: usize = 3 + MAX_EXTRA;

/// One triangle's cell.
#[derive(Clone, Copy, Debug)]
struct Cell {
    /// Face plane: unit inward normal and offset (h = n·p − off).
    n: Vec3,
    off: Real,
    /// Side planes (unit normals, offsets): inside when m·p ≥ c; the first `count` are used.
    m: [Vec3; MAX_PLANES],
    c: [Real; MAX_PLANES],
    count: u8,
    /// Certified height H_t \[m\] (negative: no cell).
    height: Real,
    /// The triangle beyond each side plane ([`NO_CELL`] at an opening).
    across: [u32; MAX_PLANES],
}

/// The certified cells of every triangle.
#[derive(Clone, Debug, Default)]
pub(crate) struct Cells {
    /// The height the cells were asked for \[m\].
    pub target: Real,
    cells: Vec<Cell>,
}

impl Cells {
    /// Builds the cells with heights up to `target` \[m\]. `planes` are the triangles' unit
    /// inward normals and offsets; `boxes_near(aabb, out)` lists the triangles whose boxes
    /// intersect `aabb` (a BVH query).
    pub fn build(
        vertices: &[Vec3],
        triangles: &[[u32; 3]],
        planes: &[(Vec3, Real)],
        target: Real,
        boxes_near: impl Fn(&Aabb, &mut Vec<u32>) + Sync,
    ) -> Self {
        use rayon::prelude::*;
        let (lo, hi) = vertices.iter().fold(
            (
                Vec3::repeat(Real::INFINITY),
                Vec3::repeat(Real::NEG_INFINITY),
            ),
            |(lo, hi), v| (lo.inf(v), hi.sup(v)),
        );
        let tol_mesh = 1e-12 * (hi - lo).norm().max(Real::MIN_POSITIVE);
        let mut edges: HashMap<(u32, u32), [u32; 2]> = HashMap::with_capacity(triangles.len() * 2);
        for (i, t) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let e = edges
                    .entry((a.min(b), a.max(b)))
                    .or_insert([NO_CELL, NO_CELL]);
                if e[0] == NO_CELL {
                    e[0] = i as u32;
                } else if e[1] == NO_CELL {
                    e[1] = i as u32;
                } else {
                    // Non-manifold edge: no walk across it, and no bisector.
                    *e = [NO_CELL - 1, NO_CELL - 1];
                }
            }
        }
        let ctx = Context {
            vertices,
            triangles,
            planes,
        };
        // Each triangle's cell depends on the mesh only: built in parallel (rayon's pool), the
        // same cells in the same order whatever the thread count.
        let cells = (0..triangles.len())
            .into_par_iter()
            .map_init(Vec::new, |row: &mut Vec<u32>, i| {
                let t = triangles[i];
                let (n, off) = planes[i];
                let mut cell = Cell {
                    n,
                    off,
                    m: [Vec3::zeros(); MAX_PLANES],
                    c: [0.0; MAX_PLANES],
                    count: 0,
                    height: -1.0,
                    across: [NO_CELL; MAX_PLANES],
                };
                if n.norm_squared() < 0.5 {
                    return cell;
                }
                let bottom = t.map(|j| vertices[j as usize]);
                let size = (0..3)
                    .map(|k| (bottom[(k + 1) % 3] - bottom[k]).norm())
                    .fold(0.0, Real::max);
                let tol = TOLERANCE * size + tol_mesh;
                for k in 0..3 {
                    let (a, b) = (t[k], t[(k + 1) % 3]);
                    let e = edges[&(a.min(b), a.max(b))];
                    let u = if e[0] == i as u32 { e[1] } else { e[0] };
                    let (va, vb) = (bottom[k], bottom[(k + 1) % 3]);
                    let perpendicular = n.cross(&(vb - va));
                    let mut plane = (perpendicular, perpendicular.dot(&va));
                    if (u as usize) < triangles.len() {
                        cell.across[k] = u;
                        if ctx.rises(&cell, u as usize, tol) {
                            plane = bisector(&cell, planes[u as usize]).unwrap_or(plane);
                        }
                    }
                    let len = plane.0.norm();
                    if len.is_nan() || len <= 0.0 {
                        return cell;
                    }
                    cell.m[k] = plane.0 / len;
                    cell.c[k] = plane.1 / len;
                }
                cell.count = 3;
                // Every point of a cell of height h lies within h of t's box (its foot is in
                // t), so one box query grown by 2h holds every triangle any certification at
                // height ≤ h needs. On a finely meshed wall a lower cell keeps that cheap: h
                // is halved until the query holds at most MAX_ROW triangles.
                let mut h = target;
                let (tlo, thi) = (
                    bottom[0].inf(&bottom[1]).inf(&bottom[2]),
                    bottom[0].sup(&bottom[1]).sup(&bottom[2]),
                );
                for _ in 0..4 {
                    row.clear();
                    let grow = Vec3::repeat(2.0 * h);
                    boxes_near(
                        &Aabb::new(to_parry(&(tlo - grow)), to_parry(&(thi + grow))),
                        row,
                    );
                    if row.len() <= MAX_ROW {
                        break;
                    }
                    h *= 0.5;
                }
                let mut tries = 0;
                while tries < 5 {
                    match ctx.certify(&cell, h, tol, i, row) {
                        Verdict::Certified => {
                            cell.height = h;
                            break;
                        }
                        Verdict::Intruder(u)
                            if (cell.count as usize) < MAX_PLANES && ctx.rises(&cell, u, tol) =>
                        {
                            let Some((m, c)) = bisector(&cell, planes[u]) else {
                                h *= 0.5;
                                tries += 1;
                                continue;
                            };
                            let k = cell.count as usize;
                            let len = m.norm();
                            cell.m[k] = m / len;
                            cell.c[k] = c / len;
                            cell.across[k] = u as u32;
                            cell.count += 1;
                        }
                        _ => {
                            h *= 0.5;
                            tries += 1;
                        }
                    }
                }
                cell
            })
            .collect();
        Self { target, cells }
    }

    /// The distance h when `p` lies in triangle `t`'s cell.
    #[inline(always)]
    pub fn height_in(&self, t: u32, p: &Vec3) -> Option<Real> {
        let c = self.cells.get(t as usize)?;
        let h = c.n.dot(p) - c.off;
        if h.is_nan() || h < 0.0 || h > c.height {
            return None;
        }
        for k in 0..c.count as usize {
            if c.m[k].dot(p) < c.c[k] {
                return None;
            }
        }
        Some(h)
    }

    /// Finds the cell holding `p` from cell `t`: `t` itself, or walking (at most `HOPS`
    /// times) to the triangle beyond the side plane `p` is farthest outside of. Returns the
    /// cell and the distance h.
    #[inline]
    pub fn locate(&self, t: u32, p: &Vec3) -> Option<(u32, Real)> {
        let mut t = t;
        for _ in 0..HOPS {
            let c = self.cells.get(t as usize)?;
            let (mut worst, mut k) = (0.0, usize::MAX);
            for j in 0..c.count as usize {
                let g = c.m[j].dot(p) - c.c[j];
                if g < worst {
                    (worst, k) = (g, j);
                }
            }
            if k == usize::MAX {
                let h = c.n.dot(p) - c.off;
                return (h >= 0.0 && h <= c.height).then_some((t, h));
            }
            t = c.across[k];
        }
        None
    }

    /// The unit inward normal of triangle `t`.
    #[inline(always)]
    pub fn normal(&self, t: u32) -> Vec3 {
        self.cells[t as usize].n
    }

    /// How many triangles have a cell, and the smallest certified height among them \[m\].
    pub fn coverage(&self) -> (usize, Real) {
        self.cells
            .iter()
            .filter(|c| c.height >= 0.0)
            .fold((0, Real::INFINITY), |(n, h), c| (n + 1, h.min(c.height)))
    }
}

/// The bisector half-space where t's plane is no farther than u's: (n_u − n)·p ≥ off_u − off
/// (`None` for parallel planes).
fn bisector(cell: &Cell, (nu, offu): (Vec3, Real)) -> Option<(Vec3, Real)> {
    let m = nu - cell.n;
    (nu.norm_squared() > 0.5 && m.norm_squared() > 1e-24).then_some((m, offu - cell.off))
}

/// The outcome of a certification attempt.
enum Verdict {
    /// Every triangle passes a bound.
    Certified,
    /// This triangle passes none.
    Intruder(usize),
    /// The cell is empty or degenerate at this height.
    Degenerate,
}

/// The mesh, for certification.
struct Context<'a> {
    vertices: &'a [Vec3],
    triangles: &'a [[u32; 3]],
    planes: &'a [(Vec3, Real)],
}

impl Context<'_> {
    /// Whether triangle `u` has a vertex above the cell's face plane (it rises into the lumen).
    fn rises(&self, cell: &Cell, u: usize, tol: Real) -> bool {
        self.triangles[u]
            .iter()
            .any(|&j| cell.n.dot(&self.vertices[j as usize]) - cell.off > tol)
    }

    /// Checks height `h` for `cell` of triangle `me` (see the module docs).
    fn certify(&self, cell: &Cell, h: Real, tol: Real, me: usize, row: &[u32]) -> Verdict {
        let corners = cell_vertices(cell, h, tol);
        if corners.len() < 4 {
            return Verdict::Degenerate;
        }
        let (lo, hi) = corners.iter().fold(
            (
                Vec3::repeat(Real::INFINITY),
                Vec3::repeat(Real::NEG_INFINITY),
            ),
            |(lo, hi), v| (lo.inf(v), hi.sup(v)),
        );
        for &u in row {
            let u = u as usize;
            if u == me {
                continue;
            }
            let tri = self.triangles[u].map(|j| self.vertices[j as usize]);
            // 1. On or below t's plane.
            if tri.iter().all(|v| cell.n.dot(v) - cell.off <= tol) {
                continue;
            }
            // 3. Boxes at least h apart.
            let ulo = tri[0].inf(&tri[1]).inf(&tri[2]);
            let uhi = tri[0].sup(&tri[1]).sup(&tri[2]);
            let gap = (ulo - hi).sup(&(lo - uhi)).sup(&Vec3::zeros());
            if gap.norm() >= h {
                continue;
            }
            // 2. u's plane no nearer than t's at every cell vertex.
            let (nu, offu) = self.planes[u];
            let plane_ok = nu.norm_squared() > 0.5
                && corners
                    .iter()
                    .all(|v| nu.dot(v) - offu - (cell.n.dot(v) - cell.off) >= -tol);
            if !plane_ok {
                return Verdict::Intruder(u);
            }
        }
        Verdict::Certified
    }
}

/// The vertices of the cell truncated at height `h`: every feasible intersection of three of
/// its bounding planes (side planes, h ≥ 0, h ≤ `h`).
fn cell_vertices(cell: &Cell, h: Real, tol: Real) -> Vec<Vec3> {
    let k = cell.count as usize;
    let mut a: Vec<(Vec3, Real)> = (0..k).map(|j| (cell.m[j], cell.c[j])).collect();
    a.push((cell.n, cell.off));
    a.push((-cell.n, -(cell.off + h)));
    let mut out = Vec::new();
    for i in 0..a.len() {
        for j in i + 1..a.len() {
            for l in j + 1..a.len() {
                let m = nalgebra::Matrix3::from_rows(&[
                    a[i].0.transpose(),
                    a[j].0.transpose(),
                    a[l].0.transpose(),
                ]);
                if m.determinant().abs() < 1e-12 {
                    continue;
                }
                let Some(inv) = m.try_inverse() else {
                    continue;
                };
                let v = inv * Vec3::new(a[i].1, a[j].1, a[l].1);
                if a.iter().all(|(n, c)| n.dot(&v) >= c - tol) {
                    out.push(v);
                }
            }
        }
    }
    out
}
