//! The compiled mesh wall: parry3d-f64's `TriMesh` and BVH over the inward-oriented surface,
//! signed wall queries with a cache, and the openings the robot leaves through.
//!
//! Sign: the closest point's feature (face, edge or vertex) carries an angle-weighted
//! pseudo-normal (Bærentzen & Aanæs 2005), pointing into the lumen; the distance is positive
//! when the point is on that side. Boundary edges use their single face's normal. Openings are
//! not walls: no cap is ever added to the queried surface.
//!
//! Speed: a BVH query costs ~0.6 µs next to the wall but ~7.6 µs on the axis of a
//! 64k-triangle cylinder, where nothing can be pruned. Queries therefore go through a
//! [`WallCache`] and these levels, cheapest first (design and error bounds: `docs/meshes.md`):
//! 0. **cell** (once [`prepare_contact`](VesselMesh::prepare_contact) ran): `p` lies in the
//!    certified cell of the last nearest face or of a face a few cells away
//!    (`geometry::wall::cells`): exact, a few dot products.
//! 1. **far**, (a) by the clearance ball of `p`'s slab along the centerline
//!    (`geometry::wall::clearance`, once [`set_centerline`](VesselMesh::set_centerline)
//!    ran), or (b) by the exact distance at the cached point minus the distance moved
//!    (1-Lipschitz bound) when that is still ≥ the caller's `reach` and the point moved less
//!    than `far_tolerance × distance`: no triangle is touched; the sample is flagged `far`.
//! 2. **nearest few**: the nearest of the k ≤ [`MAX_NEAR`] triangles that were nearest at the
//!    cached point is at least as near as the cached lower bound on every other triangle
//!    (minus the distance moved): k triangle tests, most rejected by their plane distance.
//! 3. **candidates**: within `margin` of the point where they were collected, the candidate
//!    list provably contains the closest triangle (every triangle within d₀ + 2·margin of
//!    that point): a brute-force pass over at most [`MAX_CANDIDATES`] triangles.
//! 4. **full**: rebuilds the candidates. Near the last closest triangle, its distance is an
//!    upper bound on the nearest, so one box query of the BVH collects them; otherwise the
//!    BVH's best-first search runs first. Far from a finely meshed wall no list is kept.
//!
//! Levels 0 and 2–4 are exact (level 0 within `cells::TOLERANCE` of a triangle's size).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;

use crate::error::MeshError;
use crate::geometry::centerline::CenterlineGraph;
use crate::geometry::io::load_mesh;
use crate::geometry::surface::{
    DiameterRange, LoadedMesh, Opening, TriangleMesh, lumen_diameter, pseudo_normals,
};
use crate::geometry::wall::cache::WallCache;
use crate::geometry::wall::cells::{Cells, NO_CELL};
use crate::geometry::wall::clearance::{BallProof, Clearance, NO_BALL};
use crate::geometry::wall::query::Wall;
use crate::geometry::wall::sample::WallSample;
use crate::geometry::wall::smooth::SmoothWall;
use crate::geometry::wall::triangle::{Feature, closest_point};
use crate::math::{MIN_VAL, Real, Vec3, to_parry};
use crate::spec::Units;

/// Largest candidate list kept in the cache (level 3 above); a rebuild that finds more
/// than 4× this many boxes in reach keeps no list.
pub(crate) const MAX_CANDIDATES: usize = 24;

/// Largest set of nearest triangles evaluated at level 2.
pub(crate) const MAX_NEAR: usize = 6;

/// Default relative travel allowed before a far sample is refreshed (level 1 above): the
/// far-field distance is then within 5 % (the electrostatic 1/h² term within ~10 %, where
/// it is already ≥ (reach/r)² times weaker than at contact). Callers that cut the far
/// field off at `reach` may set [`VesselMesh::far_tolerance`] to infinity: far samples then
/// cost a bound check only, refreshed when the bound reaches `reach`.
pub(crate) const DEFAULT_FAR_TOLERANCE: Real = 0.05;

/// Laterally, a point beyond an opening's plane counts as having left through it up to this
/// multiple of the opening's largest radius.
pub(crate) const EXIT_LATERAL_FACTOR: Real = 1.5;

/// A vessel anatomy from a triangle mesh, ready for wall queries.
#[derive(Clone)]
pub struct VesselMesh {
    /// The file it came from.
    pub path: PathBuf,
    /// Inlets and outlets (boundary loops), normals pointing out of the lumen.
    pub openings: Vec<Opening>,
    /// Relative travel before a far sample is refreshed (default 0.05: the far-field distance
    /// is then within 5 %; callers that cut the far field off at their reach may set it to
    /// infinity, and far samples then cost a bound check only).
    pub far_tolerance: Real,
    /// Lumen diameter estimate, `None` when no ray hit a wall.
    pub lumen_diameter: Option<DiameterRange>,
    /// Bounding box (min, max) \[m\].
    pub bbox: (Vec3, Vec3),
    /// Warnings from loading and from the lumen estimate.
    pub warnings: Vec<String>,
    trimesh: TriMesh,
    /// Certified empty balls along the centerline (the far field; empty without one).
    clearance: Clearance,
    /// Certified face cells (the contact level; `None` until prepared).
    cells: Option<Cells>,
    vertices: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    face_normals: Vec<Vec3>,
    /// Face planes (unit normal, offset n·a); a zero normal for degenerate triangles.
    planes: Vec<(Vec3, Real)>,
    /// In-plane inward edge normals and offsets: the foot of `p` is inside triangle `t` iff
    /// `m·p ≥ c` for its three `(m, c)` (c = +∞ for degenerate triangles: never inside).
    edge_planes: Vec<[(Vec3, Real); 3]>,
    edge_normals: Vec<[Vec3; 3]>,
    vertex_normals: Vec<Vec3>,
    /// The smooth wall (`None`: the exact facets answer every query).
    smooth: Option<Arc<SmoothWall>>,
}

impl std::fmt::Debug for VesselMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VesselMesh")
            .field("path", &self.path)
            .field("triangles", &self.triangles.len())
            .field("openings", &self.openings.len())
            .finish()
    }
}

impl VesselMesh {
    /// Loads, validates and compiles a mesh file.
    pub fn load(path: &Path, units: Units) -> Result<Self, MeshError> {
        Self::from_loaded(load_mesh(path, units)?)
    }

    /// Compiles a loaded (welded, inward-oriented) mesh.
    pub fn from_loaded(loaded: LoadedMesh) -> Result<Self, MeshError> {
        let LoadedMesh {
            path,
            mesh,
            openings,
            bbox,
            mut warnings,
            ..
        } = loaded;
        let trimesh = mesh.trimesh(&path)?;
        let TriangleMesh {
            vertices,
            triangles,
        } = mesh;
        let (face_normals, edge_normals, vertex_normals) = pseudo_normals(&vertices, &triangles);
        let lumen_diameter =
            lumen_diameter(&trimesh, &vertices, &vertex_normals, bbox, &mut warnings);
        let planes = face_normals
            .iter()
            .zip(&triangles)
            .map(|(n, t)| (*n, n.dot(&vertices[t[0] as usize])))
            .collect();
        let edge_planes = triangles
            .iter()
            .zip(&face_normals)
            .map(|(t, n)| {
                let e = |k: usize| {
                    let a = vertices[t[k] as usize];
                    let b = vertices[t[(k + 1) % 3] as usize];
                    let m = n.cross(&(b - a));
                    if n.norm_squared() > 0.5 {
                        (m, m.dot(&a))
                    } else {
                        (Vec3::zeros(), Real::INFINITY)
                    }
                };
                [e(0), e(1), e(2)]
            })
            .collect();
        Ok(VesselMesh {
            path,
            openings,
            far_tolerance: DEFAULT_FAR_TOLERANCE,
            lumen_diameter,
            bbox,
            warnings,
            trimesh,
            clearance: Clearance::default(),
            cells: None,
            vertices,
            triangles,
            face_normals,
            planes,
            edge_planes,
            edge_normals,
            vertex_normals,
            smooth: None,
        })
    }

    /// Fits the smooth wall (`geometry::wall::smooth`) for queries up to `band` \[m\] from
    /// the wall: from then on every query within its band answers from it (δ and n
    /// continuous), [`query_facets`](Self::query_facets) from the exact facets.
    pub fn set_smooth(&mut self, band: Real) {
        match &mut self.smooth {
            Some(s) => Arc::make_mut(s).set_band(band),
            None => {
                self.smooth = Some(Arc::new(SmoothWall::build(
                    &self.vertices,
                    &self.triangles,
                    &self.vertex_normals,
                    band,
                )))
            }
        }
    }

    /// Narrows the smooth wall's band to `band` \[m\] (`SmoothWall::narrow`), if it has one
    /// and the band is wider: for callers that need the wall only within `band`.
    pub fn narrow_smooth(&mut self, band: Real) {
        if let Some(s) = &mut self.smooth {
            Arc::make_mut(s).narrow(band);
        }
    }

    /// Drops the smooth wall: the exact facets answer every query.
    pub fn set_facets(&mut self) {
        self.smooth = None;
    }

    /// The smooth wall, once [`set_smooth`](Self::set_smooth) fitted it.
    pub fn smooth(&self) -> Option<&SmoothWall> {
        self.smooth.as_deref()
    }

    /// The exact facet query (whatever the wall model): nearest triangle point, signed
    /// distance and pseudo-normal sign at `p` \[m\].
    pub fn query_facets(&self, p: &Vec3, cache: &mut WallCache) -> WallSample {
        self.query_facets_within(p, Real::INFINITY, cache)
    }

    /// Certifies clearance balls along `centerline` (the far level of the queries; see
    /// `geometry::wall::clearance`). Costs one exact query per ball (spacing a quarter of
    /// the local radius). Without it, far queries rely on the last exact distance alone.
    pub fn set_centerline(&mut self, centerline: &CenterlineGraph) {
        let mut cache = WallCache::default();
        let clearance = Clearance::build(
            centerline,
            |c| self.query_facets(c, &mut cache).distance,
            |c| !self.exited(c),
        );
        self.clearance = clearance;
    }

    /// Precomputes the certified face cells up to height `reach` \[m\] (level 0 of the
    /// queries; see `geometry::wall::cells`): pass the reach the simulation queries with
    /// (twice the robot radius). Costs about one BVH box query per triangle.
    pub fn prepare_contact(&mut self, reach: Real) {
        if self.cells.as_ref().is_some_and(|c| c.target == reach) || reach.is_nan() || reach <= 0.0
        {
            return;
        }
        let bvh = self.trimesh.bvh();
        let cells = Cells::build(
            &self.vertices,
            &self.triangles,
            &self.planes,
            reach.min(Real::MAX),
            |aabb, out| out.extend(bvh.intersect_aabb(aabb)),
        );
        self.cells = Some(cells);
    }

    /// Diagnostics of the certified face cells, once [`prepare_contact`](Self::prepare_contact)
    /// built them: how many triangles have a cell, and the smallest certified height among
    /// them \[m\] (the reach it was prepared for when every cell reaches it).
    pub fn cell_coverage(&self) -> Option<(usize, Real)> {
        self.cells.as_ref().map(Cells::coverage)
    }

    /// Number of clearance balls (0 until [`set_centerline`](Self::set_centerline)).
    pub fn clearance_balls(&self) -> usize {
        self.clearance.len()
    }

    /// Number of wall triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The wall vertices \[m\] and triangles (normals into the lumen).
    pub fn surface(&self) -> (&[Vec3], &[[u32; 3]]) {
        (&self.vertices, &self.triangles)
    }

    /// The facet query behind [`Wall::query_within`] (levels 0–4 of the module docs).
    #[inline]
    pub fn query_facets_within(&self, p: &Vec3, reach: Real, cache: &mut WallCache) -> WallSample {
        if !crate::math::is_finite(p) {
            return WallSample {
                distance: Real::NAN,
                normal: Vec3::z(),
                closest: *p,
                far: false,
            };
        }
        // Level 0: the certified cell of the last nearest face (or its neighbour).
        if let Some(cells) = &self.cells
            && cache.cell != NO_CELL
        {
            if let Some((t, h)) = cells.locate(cache.cell, p) {
                cache.cell = t;
                cache.levels[1] += 1;
                let n = cells.normal(t);
                return WallSample {
                    distance: h,
                    normal: n,
                    closest: p - n * h,
                    far: false,
                };
            }
            cache.cell = NO_CELL;
        }
        // Level 1a: far by a clearance ball, walked along the centerline from the last one.
        if cache.ball != NO_BALL {
            match self.clearance.walk(cache.ball, p) {
                Some(b) => {
                    cache.ball = b;
                    if let Some((estimate, normal)) = self.clearance.far(b, p, reach) {
                        cache.levels[0] += 1;
                        let normal = normal.unwrap_or(cache.normal);
                        return WallSample {
                            distance: estimate,
                            normal,
                            closest: p - normal * estimate,
                            far: true,
                        };
                    }
                }
                None => cache.ball = NO_BALL,
            }
        }
        let s = self.levels_1_to_4(p, reach, cache);
        if let Some(cells) = &self.cells
            && !s.far
            && cells.height_in(cache.triangle, p).is_some()
        {
            cache.cell = cache.triangle;
        }
        s
    }

    /// Levels 1–4 (module docs).
    #[inline(never)]
    fn levels_1_to_4(&self, p: &Vec3, reach: Real, cache: &mut WallCache) -> WallSample {
        let moved = (p - cache.point).norm();
        // Near: the last exact distance puts the wall within reach; no far proof can hold.
        let near = cache.distance + moved < reach;
        if !near {
            // Level 1b: far by the last exact distance.
            if cache.distance > 0.0
                && cache.distance - moved >= reach
                && moved <= self.far_tolerance * cache.distance
            {
                cache.levels[0] += 1;
                let estimate = cache.distance + cache.normal.dot(&(p - cache.point));
                return WallSample {
                    distance: estimate,
                    normal: cache.normal,
                    closest: p - cache.normal * estimate,
                    far: true,
                };
            }
        }
        // Level 2: the nearest few, proven closest by the cached lower bound on the rest.
        let k = cache.near.min(cache.candidates.len());
        if k > 0 && cache.second.is_finite() {
            let bound = cache.second - moved;
            let (mut best, mut bd, mut bq, mut bf) = (0usize, Real::INFINITY, *p, Feature::Face);
            for &t in &cache.candidates[..k] {
                // The plane distance is a lower bound on the triangle distance: skip triangles
                // that cannot be nearer (coplanar neighbours tie with the best: skipped too).
                let (n, off) = self.planes[t as usize];
                if (n.dot(p) - off).abs() >= bd * (1.0 - 1e-12) {
                    continue;
                }
                let (d, q, f) = self.closest(p, t as usize);
                if d < bd {
                    (best, bd, bq, bf) = (t as usize, d, q, f);
                }
            }
            if bd <= bound {
                cache.levels[1] += 1;
                cache.triangle = best as u32;
                return self.signed(p, best, bq, bf);
            }
        }
        // Level 3: the candidate list.
        let from_anchor = (p - cache.anchor).norm();
        if from_anchor <= cache.margin && !cache.candidates.is_empty() {
            cache.levels[2] += 1;
            let mut scored = std::mem::take(&mut cache.scratch);
            scored.clear();
            // Exact distances where they can matter, plane-distance lower bounds elsewhere:
            // sorted, every entry is still a lower bound for itself and all after it, and the
            // nearest is exact (the list is ordered nearest-first from the last query).
            let mut bd = Real::INFINITY;
            for &t in &cache.candidates {
                let (n, off) = self.planes[t as usize];
                let lower = (n.dot(p) - off).abs();
                // Strictly greater: a bound never ties with the exact nearest; and within
                // `margin` of the best, exact values keep the level-2 gap tight.
                if lower > bd + cache.margin {
                    scored.push((lower, t));
                } else {
                    let d = self.distance_to(p, t as usize);
                    bd = bd.min(d);
                    scored.push((d, t));
                }
            }
            // Triangles outside the list are ≥ (their bound at the anchor) − from_anchor away.
            let outside = cache.second_outside - from_anchor;
            let s = self.settle(p, &mut scored, outside, cache);
            cache.scratch = scored;
            return s;
        }
        self.full_query(p, reach, cache)
    }

    /// Sorts the candidates' distances at `p`, stores them as the new list (nearest first),
    /// picks the level-2 set and its lower bound, and returns the sample of the nearest.
    /// `outside` bounds every triangle not in `scored` from below.
    fn settle(
        &self,
        p: &Vec3,
        scored: &mut [(Real, u32)],
        outside: Real,
        cache: &mut WallCache,
    ) -> WallSample {
        scored.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let d0 = scored[0].0;
        // Level-2 set size k: the best ratio of proven gap to triangles evaluated.
        let gap = |k: usize| scored.get(k).map_or(outside, |x| x.0.min(outside)) - d0;
        let kmax = scored.len().min(MAX_NEAR);
        let k = (1..=kmax)
            .max_by(|&a, &b| (gap(a) / a as Real).total_cmp(&(gap(b) / b as Real)))
            .unwrap_or(1);
        cache.candidates.clear();
        cache.candidates.extend(scored.iter().map(|x| x.1));
        cache.near = k;
        cache.second = d0 + gap(k);
        let (_, s) = self.sample(p, scored[0].1 as usize);
        cache.triangle = scored[0].1;
        cache.point = *p;
        cache.distance = s.distance;
        cache.normal = s.normal;
        cache.closest = s.closest;
        s
    }

    /// Level 4: BVH search, then the candidate list for the next queries.
    fn full_query(&self, p: &Vec3, reach: Real, cache: &mut WallCache) -> WallSample {
        // A clearance ball from scratch (the walk was lost, or never started).
        if cache.ball == NO_BALL
            && let Some(b) = self.clearance.find(p)
        {
            cache.ball = b.ball;
            if b.bound >= reach {
                cache.levels[0] += 1;
                return ball_sample(p, &b, cache);
            }
        }
        cache.levels[3] += 1;
        // Near the last closest triangle, its distance bounds the nearest from above: every
        // triangle within 1.5× that bound, found by one box query, contains the nearest, and
        // no best-first search is needed.
        if (cache.triangle as usize) < self.triangles.len() {
            let d_up = self.distance_to(p, cache.triangle as usize);
            if d_up < 2.0 * reach
                && let Some(s) = self.collect_candidates(p, 1.5 * d_up, cache)
            {
                return s;
            }
        }
        let pp = to_parry(p);
        let best = self.trimesh.bvh().find_best(
            Real::MAX,
            |node, _| node.aabb().distance_to_local_point(pp, true),
            |t, _| Some(self.distance_to(p, t as usize)),
        );
        let Some((t, d0)) = best else {
            return WallSample::far();
        };
        cache.anchor = *p;
        // Candidates: every triangle within d0 + 2m, m = d0/4, else d0/32 when that region
        // holds too many triangles (a point far from a finely meshed wall: there the list
        // would cost more than the BVH, and none is kept). Far from the wall (d0 ≥ 2·reach)
        // the far level serves the next queries: no list at all.
        if d0 < 2.0 * reach {
            for bound in [1.5 * d0, d0 * (1.0 + 1.0 / 16.0)] {
                if let Some(s) = self.collect_candidates(p, bound, cache) {
                    return s;
                }
            }
        }
        let (_, s) = self.sample(p, t as usize);
        cache.triangle = t;
        cache.point = *p;
        cache.distance = s.distance;
        cache.normal = s.normal;
        cache.closest = s.closest;
        cache.candidates.clear();
        cache.near = 0;
        cache.margin = -1.0;
        cache.second = Real::NAN;
        cache.second_outside = Real::NAN;
        WallSample {
            far: d0 >= 2.0 * reach,
            ..s
        }
    }

    /// Collects every triangle within `bound` of `p` (which must be at least the distance to
    /// the nearest triangle) as the candidate list anchored at `p`, and returns the exact
    /// sample; `None` (cache untouched) when more than 4 × [`MAX_CANDIDATES`] triangles have
    /// boxes in reach.
    fn collect_candidates(
        &self,
        p: &Vec3,
        bound: Real,
        cache: &mut WallCache,
    ) -> Option<WallSample> {
        let lo = to_parry(&(p - Vec3::repeat(bound)));
        let hi = to_parry(&(p + Vec3::repeat(bound)));
        let aabb = parry3d_f64::bounding_volume::Aabb::new(lo, hi);
        let mut near = std::mem::take(&mut cache.scratch);
        near.clear();
        near.extend(
            self.trimesh
                .bvh()
                .intersect_aabb(&aabb)
                .take(4 * MAX_CANDIDATES + 1)
                .map(|i| (0.0, i)),
        );
        if near.len() > 4 * MAX_CANDIDATES || near.is_empty() {
            cache.scratch = near;
            return None;
        }
        for x in near.iter_mut() {
            x.0 = self.distance_to(p, x.1 as usize);
        }
        near.retain(|x| x.0 <= bound);
        if near.is_empty() {
            cache.scratch = near;
            return None;
        }
        near.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let d0 = near[0].0;
        // Keep at most MAX_CANDIDATES; every triangle left out is ≥ `limit` from `p`.
        let limit = if near.len() > MAX_CANDIDATES {
            near[MAX_CANDIDATES].0
        } else {
            bound
        };
        near.retain(|x| x.0 < limit || x.0 <= d0);
        near.truncate(MAX_CANDIDATES);
        cache.anchor = *p;
        cache.margin = ((limit - d0) / 2.0).max(0.0);
        cache.second_outside = limit;
        let s = self.settle(p, &mut near, limit, cache);
        cache.scratch = near;
        Some(s)
    }

    /// Unsigned distance from `p` to triangle `t`.
    #[inline]
    fn distance_to(&self, p: &Vec3, t: usize) -> Real {
        self.closest(p, t).0
    }

    /// Distance, closest point and feature of triangle `t`.
    #[inline]
    fn closest(&self, p: &Vec3, t: usize) -> (Real, Vec3, Feature) {
        // Fast path: the foot of the perpendicular inside the face (4 dot products).
        let [e0, e1, e2] = &self.edge_planes[t];
        if e0.0.dot(p) >= e0.1 && e1.0.dot(p) >= e1.1 && e2.0.dot(p) >= e2.1 {
            let (n, off) = self.planes[t];
            let h = n.dot(p) - off;
            return (h.abs(), p - n * h, Feature::Face);
        }
        let [a, b, c] = self.triangles[t];
        let (q, f) = closest_point(
            p,
            &self.vertices[a as usize],
            &self.vertices[b as usize],
            &self.vertices[c as usize],
        );
        ((p - q).norm(), q, f)
    }

    /// Unsigned distance and the signed sample for triangle `t`.
    #[inline]
    fn sample(&self, p: &Vec3, t: usize) -> (Real, WallSample) {
        let (d, q, f) = self.closest(p, t);
        (d, self.signed(p, t, q, f))
    }

    /// The signed sample for closest point `q` on feature `feature` of triangle `t`.
    #[inline]
    fn signed(&self, p: &Vec3, t: usize, q: Vec3, feature: Feature) -> WallSample {
        let tri = self.triangles[t];
        let pseudo = match feature {
            Feature::Face => self.face_normals[t],
            Feature::Edge(k) => self.edge_normals[t][k as usize],
            Feature::Vertex(k) => self.vertex_normals[tri[k as usize] as usize],
        };
        let diff = p - q;
        let d = diff.norm();
        let inside = diff.dot(&pseudo) >= 0.0;
        let normal = if d > MIN_VAL {
            if inside { diff / d } else { -diff / d }
        } else {
            pseudo.try_normalize(MIN_VAL).unwrap_or_else(Vec3::z)
        };
        WallSample {
            distance: if inside { d } else { -d },
            normal,
            closest: q,
            far: false,
        }
    }

    /// The opening with the largest diameter (the default inlet), if any.
    pub fn largest_opening(&self) -> Option<usize> {
        (0..self.openings.len()).max_by(|&a, &b| {
            self.openings[a]
                .diameter
                .total_cmp(&self.openings[b].diameter)
        })
    }
}

impl Wall for VesselMesh {
    /// Exact nearest wall point, signed distance and inward normal at `p` \[m\].
    #[inline]
    fn query(&self, p: &Vec3, cache: &mut WallCache) -> WallSample {
        self.query_within(p, Real::INFINITY, cache)
    }

    /// Like [`query`](Self::query), but when the wall is provably farther than `reach` \[m\]
    /// the answer may come from the cache alone, flagged [`WallSample::far`] (see the module
    /// docs). Callers pass the largest distance at which they need the exact wall, e.g. the
    /// robot radius plus the electrostatic cutoff.
    #[inline]
    fn query_within(&self, p: &Vec3, reach: Real, cache: &mut WallCache) -> WallSample {
        if !crate::math::is_finite(p) {
            return WallSample {
                distance: Real::NAN,
                normal: Vec3::z(),
                closest: *p,
                far: false,
            };
        }
        if let Some(smooth) = &self.smooth {
            // Before rebuilding the vertex list, the facets' far levels (clearance balls, the
            // last exact distance) may prove the wall beyond the caller's reach plus the
            // smooth wall's largest distance from the facets: a far sample, as on the facet
            // wall.
            // (Not when the last smooth sample proves the wall near: no far proof can hold;
            // nor on a narrowed wall, whose callers query near the wall: SmoothWall::far_proofs.)
            if smooth.far_proofs() && smooth.needs_list(p, cache) && !smooth.near(p, reach, cache) {
                let f = self.query_facets_within(p, reach + smooth.slack(), cache);
                if f.far {
                    return f;
                }
            }
            if let Some(s) = smooth.query(p, cache) {
                return s;
            }
        }
        self.query_facets_within(p, reach, cache)
    }

    /// Whether `p` has left the lumen through an opening: beyond its plane (outward) and
    /// within 1.5 × its largest radius of its axis (`EXIT_LATERAL_FACTOR`).
    fn exited(&self, p: &Vec3) -> bool {
        self.openings
            .iter()
            .any(|o| o.beyond(p) > 0.0 && o.lateral(p) <= EXIT_LATERAL_FACTOR * o.max_radius)
    }
}

/// The far sample a clearance ball proves (distance estimate r − ρ, radial normal).
#[inline]
fn ball_sample(p: &Vec3, b: &BallProof, cache: &WallCache) -> WallSample {
    let normal = b.normal.unwrap_or(cache.normal);
    WallSample {
        distance: b.estimate,
        normal,
        closest: p - normal * b.estimate,
        far: true,
    }
}
