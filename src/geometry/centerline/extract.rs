//! Centerline extraction from an open-ended lumen surface.
//!
//! 1. The open boundary loops are the inlet (the largest, unless told) and the outlets.
//! 2. The lumen is voxelised by a flood fill from the inlet centre on a grid of spacing
//!    h = r_min/6 (r_min: the smallest opening's equivalent radius): each voxel centre gets its
//!    distance to the wall (parry3d-f64 point projection) and is inside when it lies on the
//!    lumen side of the closest wall feature (angle-weighted pseudo-normals). Voxels beyond an
//!    opening's plane near that opening are excluded, so the fill cannot leak out.
//! 3. Dijkstra on the 26-connected inside voxels with cost length/(d + h/10)², which prefers
//!    the maximal-clearance path, from the inlet to each outlet centre.
//! 4. Each path is resampled at h, smoothed, and every point is moved in its normal plane to the
//!    local maximum of the wall distance (the inscribed-sphere centre), then smoothed again;
//!    its radius is the distance to the wall there (the inscribed-sphere radius).
//! 5. The paths share their start, and are merged into branches where they diverge
//!    ([`graph_from_paths`]).

use crate::error::MeshError;
use crate::geometry::centerline::CenterlineGraph;
use crate::geometry::centerline::merge::{RadiusPath, graph_from_paths};
use crate::geometry::surface::TriangleMesh;
use crate::math::{Real, Vec3, from_parry, to_parry};
use parry3d_f64::query::PointQueryWithLocation;
use parry3d_f64::shape::{TriMesh, TrianglePointLocation};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, VecDeque};

/// An open boundary loop of a mesh: an inlet or outlet.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopFrame {
    /// Vertex indices around the loop.
    pub vertices: Vec<u32>,
    /// Area-weighted centre \[m\].
    pub centre: Vec3,
    /// Unit normal pointing out of the lumen \[-\].
    pub normal: Vec3,
    /// Equivalent radius √(A/π) \[m\].
    pub radius: Real,
}

/// Upper bound on the voxel grid (memory and time).
const MAX_VOXELS: Real = 2.0e7;

fn invalid(defect: String) -> MeshError {
    MeshError::Centerline(defect)
}

/// The open boundary loops of a manifold mesh (edges used by exactly one triangle), chained
/// along the triangles' winding; in order of their smallest vertex index.
pub fn boundary_loops(mesh: &TriangleMesh) -> Vec<Vec<u32>> {
    let mut count: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &mesh.triangles {
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut next: Vec<(u32, u32)> = Vec::new();
    for t in &mesh.triangles {
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            if count[&(a.min(b), a.max(b))] == 1 {
                next.push((a, b));
            }
        }
    }
    next.sort_unstable();
    let mut succ: HashMap<u32, u32> = HashMap::new();
    for &(a, b) in &next {
        succ.entry(a).or_insert(b);
    }
    let mut seen: HashMap<u32, bool> = HashMap::new();
    let mut loops = Vec::new();
    for &(start, _) in &next {
        if seen.contains_key(&start) {
            continue;
        }
        let mut lp = vec![start];
        seen.insert(start, true);
        let mut v = start;
        while let Some(&w) = succ.get(&v) {
            if w == start || seen.contains_key(&w) {
                break;
            }
            seen.insert(w, true);
            lp.push(w);
            v = w;
        }
        if lp.len() >= 3 {
            loops.push(lp);
        }
    }
    loops
}

/// Centre, outward normal and equivalent radius of each loop.
pub fn openings(mesh: &TriangleMesh, loops: &[Vec<u32>]) -> Result<Vec<LoopFrame>, MeshError> {
    let mut out = Vec::new();
    for (k, lp) in loops.iter().enumerate() {
        let pts: Vec<Vec3> = lp
            .iter()
            .map(|&i| mesh.vertices.get(i as usize).copied())
            .collect::<Option<_>>()
            .ok_or_else(|| invalid(format!("loop {k}: vertex index out of range")))?;
        let mean = pts.iter().sum::<Vec3>() / pts.len() as Real;
        let mut area_vec = Vec3::zeros();
        let mut centre = Vec3::zeros();
        let mut area = 0.0;
        for i in 0..pts.len() {
            let (a, b) = (pts[i] - mean, pts[(i + 1) % pts.len()] - mean);
            let c = a.cross(&b);
            area_vec += c / 2.0;
            let w = c.norm() / 2.0;
            centre += (mean + (pts[i] + pts[(i + 1) % pts.len()] - 2.0 * mean) / 3.0) * w;
            area += w;
        }
        if area_vec.norm() <= 0.0 || area <= 0.0 {
            return Err(invalid(format!("loop {k} encloses no area")));
        }
        let centre = centre / area;
        let mut normal = area_vec.normalize();
        // Outward: away from the wall vertices next to the loop.
        let on_loop: std::collections::HashSet<u32> = lp.iter().copied().collect();
        let mut inner = Vec3::zeros();
        let mut n_inner = 0;
        for t in &mesh.triangles {
            if t.iter().any(|v| on_loop.contains(v)) {
                for v in t.iter().filter(|v| !on_loop.contains(v)) {
                    inner += mesh.vertices[*v as usize];
                    n_inner += 1;
                }
            }
        }
        if n_inner > 0 && (inner / n_inner as Real - centre).dot(&normal) > 0.0 {
            normal = -normal;
        }
        out.push(LoopFrame {
            vertices: lp.clone(),
            centre,
            normal,
            radius: (area_vec.norm() / std::f64::consts::PI).sqrt(),
        });
    }
    Ok(out)
}

/// Wall distance with an inside/outside sign, from parry's projection and pseudo-normals.
pub(crate) struct WallDistance {
    trimesh: TriMesh,
    face: Vec<Vec3>,
    vertex: Vec<Vec3>,
    edge: HashMap<(u32, u32), Vec3>,
}

impl WallDistance {
    /// Builds the query structure (normals of `mesh` must point into the lumen).
    pub fn new(mesh: &TriangleMesh) -> Result<Self, MeshError> {
        if mesh.triangles.is_empty() {
            return Err(invalid("no triangles".into()));
        }
        let verts = mesh.vertices.iter().map(to_parry).collect();
        let trimesh =
            TriMesh::new(verts, mesh.triangles.clone()).map_err(|e| invalid(format!("{e:?}")))?;
        let mut face = Vec::with_capacity(mesh.triangles.len());
        let mut vertex = vec![Vec3::zeros(); mesh.vertices.len()];
        let mut edge: HashMap<(u32, u32), Vec3> = HashMap::new();
        for t in &mesh.triangles {
            let p = t.map(|i| mesh.vertices[i as usize]);
            let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
            let n = if n.norm() > 0.0 { n.normalize() } else { n };
            face.push(n);
            for c in 0..3 {
                let (u, w) = (p[(c + 1) % 3] - p[c], p[(c + 2) % 3] - p[c]);
                let angle = if u.norm() > 0.0 && w.norm() > 0.0 {
                    u.angle(&w)
                } else {
                    0.0
                };
                vertex[t[c] as usize] += n * angle;
                let (a, b) = (t[c], t[(c + 1) % 3]);
                *edge.entry((a.min(b), a.max(b))).or_insert_with(Vec3::zeros) += n;
            }
        }
        Ok(Self {
            trimesh,
            face,
            vertex,
            edge,
        })
    }

    /// Distance to the wall \[m\], positive on the lumen side, and the closest wall point.
    pub fn signed(&self, p: &Vec3) -> (Real, Vec3) {
        let (proj, (tri, loc)) = self
            .trimesh
            .project_local_point_and_get_location(to_parry(p), false);
        let q = from_parry(proj.point);
        let t = self.trimesh.indices()[tri as usize];
        let n = match loc {
            TrianglePointLocation::OnVertex(i) => self.vertex[t[i as usize] as usize],
            TrianglePointLocation::OnEdge(i, _) => {
                let (a, b) = match i {
                    0 => (t[0], t[1]),
                    1 => (t[1], t[2]),
                    _ => (t[0], t[2]),
                };
                self.edge
                    .get(&(a.min(b), a.max(b)))
                    .copied()
                    .unwrap_or(self.face[tri as usize])
            }
            _ => self.face[tri as usize],
        };
        let d = (p - q).norm();
        if (p - q).dot(&n) >= 0.0 {
            (d, q)
        } else {
            (-d, q)
        }
    }
}

/// Extracts the centerline of an open-ended lumen: one branch path from the inlet (loop
/// `inlet`, default the largest) to each other loop, merged into a branch tree.
pub fn extract_centerline(
    mesh: &TriangleMesh,
    loops: &[Vec<u32>],
    inlet: Option<usize>,
) -> Result<CenterlineGraph, MeshError> {
    let open = openings(mesh, loops)?;
    if open.len() < 2 {
        return Err(invalid(format!(
            "{} open boundary loop(s): need an inlet and at least one outlet",
            open.len()
        )));
    }
    let inlet = match inlet {
        Some(k) if k < open.len() => k,
        Some(k) => {
            return Err(invalid(format!(
                "inlet loop {k} does not exist ({} loops)",
                open.len()
            )));
        }
        None => (0..open.len())
            .max_by(|&a, &b| open[a].radius.total_cmp(&open[b].radius))
            .unwrap_or(0),
    };
    let wall = WallDistance::new(mesh)?;
    let rmin = open
        .iter()
        .map(|o| o.radius)
        .fold(Real::INFINITY, Real::min);
    let mut lo = Vec3::repeat(Real::INFINITY);
    let mut hi = Vec3::repeat(Real::NEG_INFINITY);
    for v in &mesh.vertices {
        lo = lo.inf(v);
        hi = hi.sup(v);
    }
    let ext = hi - lo;
    let h = (rmin / 6.0).max((ext.x * ext.y * ext.z / MAX_VOXELS).cbrt());
    if !(h.is_finite() && h > 0.0) {
        return Err(invalid("degenerate bounding box or openings".into()));
    }
    let grid = VoxelGrid::flood(&wall, &open, inlet, lo, hi, h)?;
    let mut paths = Vec::new();
    let dist = grid.dijkstra(grid.seed);
    for (k, o) in open.iter().enumerate() {
        if k == inlet {
            continue;
        }
        let target = grid
            .nearest_inside(&(o.centre - o.normal * h))
            .ok_or_else(|| invalid(format!("outlet loop {k} is not reachable from the inlet")))?;
        let mut voxels = Vec::new();
        let mut v = target;
        while v != grid.seed {
            voxels.push(v);
            v = match dist.get(&v) {
                Some(&(_, Some(prev))) => prev,
                _ => {
                    return Err(invalid(format!(
                        "outlet loop {k} is not connected to the inlet inside the lumen"
                    )));
                }
            };
        }
        voxels.push(grid.seed);
        voxels.reverse();
        let mut pts = vec![open[inlet].centre];
        pts.extend(voxels.iter().map(|&v| grid.centre(v)));
        pts.push(o.centre);
        paths.push(refine_path(&wall, &pts, h));
    }
    let graph = graph_from_paths(&paths, 0.5);
    graph.check().map_err(invalid)?;
    Ok(graph)
}

/// Flood-filled inside voxels with their wall distance.
struct VoxelGrid {
    lo: Vec3,
    h: Real,
    dims: [usize; 3],
    inside: HashMap<usize, Real>,
    seed: usize,
}

impl VoxelGrid {
    fn flood(
        wall: &WallDistance,
        open: &[LoopFrame],
        inlet: usize,
        lo: Vec3,
        hi: Vec3,
        h: Real,
    ) -> Result<Self, MeshError> {
        let lo = lo - Vec3::repeat(h);
        let dims = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / h).ceil() as usize) + 2);
        let mut grid = Self {
            lo,
            h,
            dims,
            inside: HashMap::new(),
            seed: 0,
        };
        let blocked = |p: &Vec3| {
            open.iter().any(|o| {
                (p - o.centre).dot(&o.normal) > -0.25 * h && (p - o.centre).norm() < 2.0 * o.radius
            })
        };
        let start = open[inlet].centre - open[inlet].normal * (0.5 * open[inlet].radius);
        let seed = grid
            .index_of(&start)
            .ok_or_else(|| invalid("inlet outside the grid".into()))?;
        let mut visited: HashMap<usize, bool> = HashMap::new();
        let mut queue = VecDeque::from([seed]);
        visited.insert(seed, true);
        while let Some(v) = queue.pop_front() {
            let c = grid.centre(v);
            let (d, _) = wall.signed(&c);
            if d <= 0.0 || blocked(&c) {
                continue;
            }
            grid.inside.insert(v, d);
            for w in grid.neighbours(v, 6) {
                if visited.insert(w, true).is_none() {
                    queue.push_back(w);
                }
            }
        }
        if !grid.inside.contains_key(&seed) {
            return Err(invalid(
                "the inlet's centre is not inside the lumen (is the mesh oriented into the lumen?)"
                    .into(),
            ));
        }
        grid.seed = seed;
        Ok(grid)
    }

    fn index_of(&self, p: &Vec3) -> Option<usize> {
        let mut ijk = [0usize; 3];
        for k in 0..3 {
            let f = ((p[k] - self.lo[k]) / self.h).round();
            if !(f >= 0.0 && (f as usize) < self.dims[k]) {
                return None;
            }
            ijk[k] = f as usize;
        }
        Some((ijk[2] * self.dims[1] + ijk[1]) * self.dims[0] + ijk[0])
    }

    fn ijk(&self, v: usize) -> [usize; 3] {
        [
            v % self.dims[0],
            (v / self.dims[0]) % self.dims[1],
            v / (self.dims[0] * self.dims[1]),
        ]
    }

    fn centre(&self, v: usize) -> Vec3 {
        let [i, j, k] = self.ijk(v);
        self.lo + Vec3::new(i as Real, j as Real, k as Real) * self.h
    }

    /// 6- or 26-connected neighbours inside the grid bounds.
    fn neighbours(&self, v: usize, connectivity: usize) -> Vec<usize> {
        let [i, j, k] = self.ijk(v).map(|x| x as i64);
        let mut out = Vec::with_capacity(connectivity);
        for dk in -1i64..=1 {
            for dj in -1i64..=1 {
                for di in -1i64..=1 {
                    let manhattan = di.abs() + dj.abs() + dk.abs();
                    if manhattan == 0 || (connectivity == 6 && manhattan > 1) {
                        continue;
                    }
                    let (a, b, c) = (i + di, j + dj, k + dk);
                    if a < 0
                        || b < 0
                        || c < 0
                        || a >= self.dims[0] as i64
                        || b >= self.dims[1] as i64
                        || c >= self.dims[2] as i64
                    {
                        continue;
                    }
                    out.push((c as usize * self.dims[1] + b as usize) * self.dims[0] + a as usize);
                }
            }
        }
        out
    }

    fn nearest_inside(&self, p: &Vec3) -> Option<usize> {
        self.inside.keys().copied().min_by(|&a, &b| {
            (self.centre(a) - p)
                .norm()
                .total_cmp(&(self.centre(b) - p).norm())
                .then(a.cmp(&b))
        })
    }

    /// Single-source shortest paths: voxel → (cost, predecessor).
    fn dijkstra(&self, source: usize) -> HashMap<usize, (Real, Option<usize>)> {
        let eps = 0.1 * self.h;
        let mut best: HashMap<usize, (Real, Option<usize>)> = HashMap::new();
        let mut heap = BinaryHeap::new();
        best.insert(source, (0.0, None));
        heap.push(Reverse((OrdF64(0.0), source)));
        while let Some(Reverse((OrdF64(cost), v))) = heap.pop() {
            if best.get(&v).is_some_and(|b| b.0 < cost) {
                continue;
            }
            let dv = self.inside[&v];
            let cv = self.centre(v);
            for w in self.neighbours(v, 26) {
                let Some(&dw) = self.inside.get(&w) else {
                    continue;
                };
                let len = (self.centre(w) - cv).norm();
                let dm = 0.5 * (dv + dw) + eps;
                let c = cost + len / (dm * dm);
                if best.get(&w).is_none_or(|b| c < b.0) {
                    best.insert(w, (c, Some(v)));
                    heap.push(Reverse((OrdF64(c), w)));
                }
            }
        }
        best
    }
}

/// A totally ordered f64 for the heap.
#[derive(Clone, Copy, Debug, PartialEq)]
struct OrdF64(Real);
impl Eq for OrdF64 {}
impl PartialOrd for OrdF64 {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for OrdF64 {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// Resample, smooth, re-centre in the normal planes, smooth; radii = wall distance.
fn refine_path(wall: &WallDistance, pts: &[Vec3], h: Real) -> RadiusPath {
    let mut p = resample(pts, h);
    smooth(&mut p, 3, 4);
    let n = p.len();
    for i in 1..n.saturating_sub(1) {
        let t = (p[i + 1] - p[i - 1]).normalize();
        p[i] = recentre(wall, &p[i], &t);
    }
    smooth(&mut p, 2, 2);
    let radii = p.iter().map(|q| wall.signed(q).0.max(1e-3 * h)).collect();
    RadiusPath { points: p, radii }
}

/// Gradient ascent of the wall distance within the plane normal to `t`, limited to half the
/// starting clearance (so junction points do not jump into another branch).
fn recentre(wall: &WallDistance, p: &Vec3, t: &Vec3) -> Vec3 {
    let (d0, _) = wall.signed(p);
    if d0 <= 0.0 {
        return *p;
    }
    let mut x = *p;
    let mut d = d0;
    let mut step = 0.25 * d0;
    for _ in 0..60 {
        let (_, q) = wall.signed(&x);
        let mut g = x - q;
        g -= t * g.dot(t);
        if g.norm() < 1e-15 {
            break;
        }
        let y = x + g.normalize() * step;
        let (dy, _) = wall.signed(&y);
        if dy > d && (y - p).norm() <= 0.5 * d0 {
            x = y;
            d = dy;
        } else {
            step *= 0.5;
            if step < 1e-4 * d0 {
                break;
            }
        }
    }
    x
}

/// Points spaced `h` apart along the polyline (ends kept).
fn resample(pts: &[Vec3], h: Real) -> Vec<Vec3> {
    let mut arc = vec![0.0];
    for w in pts.windows(2) {
        arc.push(arc[arc.len() - 1] + (w[1] - w[0]).norm());
    }
    let total = arc[arc.len() - 1];
    let n = ((total / h).ceil() as usize).max(1);
    let mut out = Vec::with_capacity(n + 1);
    let mut seg = 0;
    for i in 0..=n {
        let s = total * i as Real / n as Real;
        while seg + 2 < arc.len() && arc[seg + 1] < s {
            seg += 1;
        }
        let l = arc[seg + 1] - arc[seg];
        let u = if l > 0.0 {
            ((s - arc[seg]) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(pts[seg] + (pts[seg + 1] - pts[seg]) * u);
    }
    out
}

/// Moving-average smoothing (window ±`half`, `passes` times), ends fixed; the window shrinks
/// near the ends so the end points are not dragged.
fn smooth(p: &mut [Vec3], half: usize, passes: usize) {
    let n = p.len();
    for _ in 0..passes {
        let old = p.to_vec();
        for i in 1..n.saturating_sub(1) {
            let w = half.min(i).min(n - 1 - i);
            let s: Vec3 = old[i - w..=i + w].iter().sum();
            p[i] = s / (2 * w + 1) as Real;
        }
    }
}
