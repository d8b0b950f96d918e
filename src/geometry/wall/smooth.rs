//! The smooth wall of a mesh: a C² signed-distance field blended from the vertices' osculating
//! quadrics, so that the gap δ and the normal n are continuous across facet edges and
//! vertices (design, error bound and sources: `docs/meshes.md`, "The smooth wall").
//!
//! Each vertex i carries a jet (`geometry::wall::jets`): unit normal nᵢ and shape operator Kᵢ.
//! At a point p, with hᵢ = nᵢ·(p − vᵢ) its height over vᵢ's tangent plane and
//! sᵢ = (p − vᵢ) − hᵢ nᵢ its tangential offset, vertex i predicts the signed distance
//! fᵢ(p) = hᵢ − ½ sᵢᵀ Kᵢ sᵢ (the height over its osculating paraboloid). The wall's distance
//! is their partition-of-unity blend (an implicit moving-least-squares surface of the vertex
//! jets: Shen, O'Brien & Shewchuk, *Interpolating and approximating implicit surfaces from
//! polygon soup*, SIGGRAPH 2004; Kolluri, *Provably good moving least squares*, ACM TALG 4,
//! 2008), f = Σ wᵢ fᵢ / Σ wᵢ, with weights
//! wᵢ = (1 − |sᵢ|²/σᵢ²)³₊ · χ(fᵢ):
//! a C² bump of the offset from vᵢ's normal line (an ellipse on the tangent plane through
//! [`SUPPORT`] × each incident edge, stretched along long edges only) times a C² window in the predicted distance ([`WINDOW`]: 1 up to 1.2 × the band, 0
//! beyond 1.6 × the band), which keeps the opposite wall of a vessel out. f is C² wherever some weight is positive; the
//! normal is ∇f/|∇f| and the nearest point p − f n.
//!
//! Each query blends the vertices whose support holds p. A per-robot list in the
//! [`WallCache`] holds every vertex whose support comes within `margin` of the point where the
//! list was built (hᵢ and sᵢ are 1-Lipschitz in p, so the list is exact while p stays within
//! `margin` of it); one cell of a grid over the supports (`geometry::wall::support_grid`)
//! rebuilds it. The blend runs over a short list filtered from it by the same bound for a
//! radius [`SHORT`] × `margin`, so that a robot resting or sliding on the wall blends only the
//! vertices that can weigh where it is.

use crate::geometry::wall::cache::WallCache;
use crate::geometry::wall::jets::{Jet, fit_jets};
use crate::geometry::wall::sample::WallSample;
use crate::geometry::wall::support_grid::SupportGrid;
use crate::math::{MIN_VAL, Real, Vec3};
use nalgebra::Matrix3;

/// Support radius of a vertex's weight as a multiple of its longest edge \[-\]: every point of
/// a triangle is nearer than its longest edge to each of its corners, so above the wall every
/// point has at least three vertices of positive weight.
pub const SUPPORT: Real = 1.5;

/// The window in fᵢ as multiples of the band: full weight up to 1.2 × band, none beyond
/// 1.6 × band (the opposite wall of a lumen wider than 1.6 × band + the query's height stays
/// out of the blend) \[-\].
pub const WINDOW: (Real, Real) = (1.2, 1.6);

/// One vertex's jet and support.
#[derive(Clone, Copy, Debug)]
struct Vertex {
    /// Position \[m\].
    v: Vec3,
    /// Unit normal into the lumen \[-\].
    n: Vec3,
    /// Shape operator \[1/m\].
    k: Matrix3<Real>,
    /// Metric of the elliptic support on the tangent plane (weight (1 − sᵀ M s)³) \[1/m²\].
    m: Matrix3<Real>,
    /// Largest and smallest semi-axis of the support ellipse \[m\].
    sigma: Real,
    minor: Real,
    /// Longest edge h \[m\], and over the vertex's edges e the largest |eᵀKe| \[m\] and
    /// |Ke| \[-\] (κh² and κh on an isotropic mesh): the local terms of the error bound.
    h: Real,
    bd: Real,
    bn: Real,
    /// Largest height of the support above the tangent plane: `h1` + `bend` \[m\].
    reach: Real,
    /// Largest ½|sᵀKs| over the support ellipse \[m\].
    bend: Real,
    /// The support ellipse's inverse metric M⁺ on the tangent plane (its extent along a
    /// unit u is √(uᵀM⁺u)) \[m²\].
    extent: Matrix3<Real>,
}

impl Vertex {
    /// The box around the support \[m\]: its ellipse on the tangent plane, ±`reach` along n
    /// (a point for a vertex without edges).
    fn support_box(&self) -> (Vec3, Vec3) {
        let ext = Vec3::from_fn(|k, _| {
            self.reach * self.n[k].abs() + self.extent[(k, k)].max(0.0).sqrt()
        });
        let ext = if self.sigma > 0.0 { ext } else { Vec3::zeros() };
        (self.v - ext, self.v + ext)
    }
}

/// What the lists' filter reads of a vertex, packed (the filter runs over tens of vertices
/// per list rebuild).
#[derive(Clone, Copy, Debug)]
struct Near {
    /// Position \[m\].
    v: Vec3,
    /// Unit normal \[-\].
    n: Vec3,
    /// The support metric M's upper triangle (xx, yy, zz, xy, xz, yz) \[1/m²\].
    m: [Real; 6],
    /// The support's height `reach` \[m\].
    reach: Real,
    /// 1 / the support ellipse's smallest semi-axis, rounded up \[1/m\].
    inv_minor: Real,
}

/// Relative slack of [`Near::may_weigh_within`]'s bound over rounding: its list is a superset
/// of the list by the exact bound, and a vertex it keeps beyond that has zero weight at every
/// point the list serves (so the blend skips it) \[-\].
const ROUNDING: Real = 1e-12;

impl Near {
    fn of(x: &Vertex) -> Self {
        Self {
            v: x.v,
            n: x.n,
            m: crate::math::upper_triangle(&x.m),
            reach: x.reach,
            inv_minor: (1.0 + ROUNDING) / x.minor.max(Real::MIN_POSITIVE),
        }
    }

    /// Whether this vertex's support can reach a point within `m` \[m\] of `p` (a vertex
    /// for which it is false has zero weight everywhere in that ball).
    #[inline(always)]
    fn may_weigh_within(&self, p: &Vec3, m: Real) -> bool {
        let d = p - self.v;
        let h = self.n.dot(&d);
        let s = d - self.n * h;
        // ‖s′‖_M ≤ ‖s‖_M + m √λ_max(M) = ‖s‖_M + m / minor for |p′ − p| ≤ m.
        let grow = 1.0 + m * self.inv_minor;
        let [xx, yy, zz, xy, xz, yz] = self.m;
        let q = s.x * s.x * xx
            + s.y * s.y * yy
            + s.z * s.z * zz
            + 2.0 * (s.x * s.y * xy + s.x * s.z * xz + s.y * s.z * yz);
        h.abs() < (self.reach + m) * (1.0 + ROUNDING) && q < grow * grow * (1.0 + ROUNDING)
    }
}

/// The short list's radius as a fraction of the list's margin \[-\]: a robot resting or
/// sliding on the wall blends only the few vertices that can weigh within this radius, and
/// refilters them from the cached list when it moves farther.
pub(crate) const SHORT: Real = 0.25;

/// The support grid's cell edge as a multiple of the list margin \[-\].
const CELL: Real = 2.0;

/// The smooth wall of one mesh.
#[derive(Clone)]
pub struct SmoothWall {
    vertices: Vec<Vertex>,
    /// Whether a query that must rebuild its vertex list first tries the facets' far proof
    /// (see [`far_proofs`](Self::far_proofs)).
    far_proofs: bool,
    /// The vertices as the lists' filter reads them (built with the band).
    near: Vec<Near>,
    /// Every vertex whose support box comes within `margin` of a cell, by cell.
    grid: SupportGrid,
    /// How far a query may move from where its cached list was built \[m\].
    margin: Real,
    /// How far a query may move from where its short list was filtered (`SHORT` × `margin`)
    /// \[m\].
    short: Real,
    /// The band \[m\].
    band: Real,
    /// Window: full weight for |fᵢ| ≤ `h0`, none for |fᵢ| ≥ `h1` \[m\].
    h0: Real,
    h1: Real,
    /// The bound on the smooth wall's distance from the facets that far proofs add to a
    /// caller's reach (see [`slack`](Self::slack)) \[m\].
    slack: Real,
}

impl std::fmt::Debug for SmoothWall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SmoothWall")
            .field("vertices", &self.vertices.len())
            .field("band", &self.band)
            .finish()
    }
}

impl SmoothWall {
    /// Fits the vertex jets of a mesh (`pseudo`: angle-weighted vertex normals, any length)
    /// and builds the supports for queries up to `band` \[m\] from the wall.
    pub(crate) fn build(
        vertices: &[Vec3],
        triangles: &[[u32; 3]],
        pseudo: &[Vec3],
        band: Real,
    ) -> Self {
        let jets = fit_jets(vertices, triangles, pseudo);
        // Per vertex, its edges' tangential covariance C = Σ e eᵀ (in the jet's tangent
        // frame), then the metric M = C⁻¹ scaled so that every edge has eᵀMe = 1/SUPPORT²:
        // an ellipse around the vertex's normal line that holds every incident triangle (the
        // quadratic form is convex, so its largest value on a triangle is at a corner) and
        // stretches along long edges only.
        let frame = |n: &Vec3| {
            let t1 = n
                .cross(&Vec3::x())
                .try_normalize(0.1)
                .unwrap_or_else(|| n.cross(&Vec3::y()).normalize());
            (t1, n.cross(&t1))
        };
        let mut cov = vec![nalgebra::Matrix2::<Real>::zeros(); vertices.len()];
        let mut longest = vec![0.0 as Real; vertices.len()];
        let edges = || {
            triangles.iter().flat_map(|t| {
                (0..3).flat_map(move |k| {
                    let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
                    [(a, b), (b, a)]
                })
            })
        };
        for (a, b) in edges() {
            let e = vertices[b] - vertices[a];
            let (t1, t2) = frame(&jets[a].normal);
            let x = nalgebra::Vector2::new(t1.dot(&e), t2.dot(&e));
            cov[a] += x * x.transpose();
            longest[a] = longest[a].max(e.norm());
        }
        let metric0: Vec<nalgebra::Matrix2<Real>> = cov
            .iter()
            .zip(&longest)
            .map(|(c, &l)| {
                let tr = c.trace();
                match c.try_inverse() {
                    Some(inv) if c.determinant() > 1e-6 * tr * tr => inv,
                    _ if l > 0.0 => nalgebra::Matrix2::identity() / (l * l),
                    _ => nalgebra::Matrix2::zeros(),
                }
            })
            .collect();
        let mut top = vec![0.0 as Real; vertices.len()];
        let (mut bd, mut bn) = (
            vec![0.0 as Real; vertices.len()],
            vec![0.0 as Real; vertices.len()],
        );
        for (a, b) in edges() {
            let e = vertices[b] - vertices[a];
            let (t1, t2) = frame(&jets[a].normal);
            let x = nalgebra::Vector2::new(t1.dot(&e), t2.dot(&e));
            top[a] = top[a].max((x.transpose() * metric0[a] * x)[0]);
            let ke = jets[a].shape * e;
            bd[a] = bd[a].max(e.dot(&ke).abs());
            bn[a] = bn[a].max(ke.norm());
        }
        let vertices = (0..vertices.len())
            .map(|i| {
                let Jet { normal, shape } = jets[i];
                let (t1, t2) = frame(&normal);
                let m0 = if top[i] > 0.0 {
                    metric0[i] / (SUPPORT * SUPPORT * top[i])
                } else {
                    nalgebra::Matrix2::zeros()
                };
                let eig = m0.symmetric_eigenvalues();
                let (lo, hi) = (eig.min(), eig.max());
                let lift = |a: &nalgebra::Matrix2<Real>| {
                    t1 * t1.transpose() * a[(0, 0)]
                        + (t1 * t2.transpose() + t2 * t1.transpose()) * a[(0, 1)]
                        + t2 * t2.transpose() * a[(1, 1)]
                };
                let m = lift(&m0);
                let inv = m0.try_inverse().unwrap_or_else(nalgebra::Matrix2::zeros);
                // max over sᵀM s ≤ 1 of |sᵀKs|: the largest |eigenvalue| of M⁻¹K (2 × 2).
                let k0 = nalgebra::Matrix2::new(
                    t1.dot(&(shape * t1)),
                    t1.dot(&(shape * t2)),
                    t2.dot(&(shape * t1)),
                    t2.dot(&(shape * t2)),
                );
                let a = inv * k0;
                let (tr, det) = (a.trace(), a.determinant());
                let disc = (0.25 * tr * tr - det).max(0.0).sqrt();
                let bend = 0.5 * (0.5 * tr.abs() + disc);
                Vertex {
                    v: vertices[i],
                    n: normal,
                    k: shape,
                    m,
                    sigma: if lo > 0.0 { 1.0 / lo.sqrt() } else { 0.0 },
                    minor: if hi > 0.0 { 1.0 / hi.sqrt() } else { 0.0 },
                    h: longest[i],
                    bd: bd[i],
                    bn: bn[i],
                    reach: 0.0,
                    bend: if bend.is_finite() { bend } else { 0.0 },
                    extent: lift(&inv),
                }
            })
            .collect();
        let mut wall = Self {
            vertices,
            far_proofs: true,
            near: Vec::new(),
            grid: SupportGrid::default(),
            margin: 0.0,
            short: 0.0,
            band: Real::NAN,
            h0: 0.0,
            h1: 0.0,
            slack: 0.0,
        };
        wall.set_band(band);
        wall
    }

    /// The band \[m\]: queries up to this distance from the wall are blended at full weight.
    pub fn band(&self) -> Real {
        self.band
    }

    /// Rebuilds the height windows and the supports' grid for `band` \[m\].
    pub(crate) fn set_band(&mut self, band: Real) {
        if band == self.band || !band.is_finite() || band <= 0.0 {
            return;
        }
        self.band = band;
        self.slack = 0.4 * band;
        self.h0 = WINDOW.0 * band;
        self.h1 = WINDOW.1 * band;
        let h1 = self.h1;
        let mut sigmas = Vec::with_capacity(self.vertices.len());
        let boxes: Vec<(Vec3, Vec3)> = self
            .vertices
            .iter_mut()
            .map(|x| {
                x.reach = h1 + x.bend;
                if x.minor > 0.0 {
                    sigmas.push(x.minor);
                }
                x.support_box()
            })
            .collect();
        sigmas.sort_unstable_by(Real::total_cmp);
        self.margin = 0.5 * sigmas.get(sigmas.len() / 2).copied().unwrap_or(0.0);
        self.short = SHORT * self.margin;
        let cell = if self.margin > 0.0 {
            CELL * self.margin
        } else {
            boxes
                .iter()
                .map(|(a, b)| (b - a).amax())
                .fold(0.0, Real::max)
                .max(1e-9)
        };
        self.near = self.vertices.iter().map(Near::of).collect();
        // A cell keeps the vertices whose support comes within its half-diagonal plus the
        // margin of its centre (the list filter's own bound, for that radius).
        let near = &self.near;
        self.grid = SupportGrid::build(&boxes, self.margin, cell, |v, c, r| {
            near[v].may_weigh_within(c, r)
        });
    }

    /// The smooth sample at `p`, or `None` where no vertex's support holds `p` (farther than
    /// the band from the wall: the caller answers from the facets).
    #[inline]
    pub fn query(&self, p: &Vec3, cache: &mut WallCache) -> Option<WallSample> {
        if self.needs_list(p, cache) {
            self.collect(p, cache);
        }
        if cache.smooth.is_empty() {
            return None;
        }
        let moved = (p - cache.hot_anchor).norm_squared();
        if moved.is_nan() || moved > self.short * self.short {
            self.filter(p, cache);
        }
        let (f, g) = self.blend(p, &cache.hot)?;
        let normal = g.try_normalize(MIN_VAL)?;
        cache.smooth_at = *p;
        cache.smooth_distance = f;
        Some(WallSample {
            distance: f,
            normal,
            closest: p - normal * f,
            far: false,
        })
    }

    /// Whether the cached vertex list does not cover `p` (a query would rebuild it).
    #[inline]
    pub(crate) fn needs_list(&self, p: &Vec3, cache: &WallCache) -> bool {
        // A NaN anchor (no list yet) is never within the margin.
        let moved = (p - cache.smooth_anchor).norm_squared();
        moved.is_nan() || moved > self.margin * self.margin
    }

    /// Whether the last smooth sample proves the facets within `reach` + [`slack`](Self::slack)
    /// of `p` \[m\]: its distance plus the distance moved since is below `reach` (the facets
    /// are within the slack of the smooth wall, and their distance is 1-Lipschitz), so that
    /// no far proof at that reach can hold.
    #[inline]
    pub(crate) fn near(&self, p: &Vec3, reach: Real, cache: &WallCache) -> bool {
        // NaN (no sample yet) compares false.
        cache.smooth_distance + (p - cache.smooth_at).norm() < reach
    }

    /// The bound on |δ_smooth − δ_facets| at `p` \[m\] right after a query there with the same
    /// cache: over the vertices blended at `p`, max |eᵀKe| (their stated ½ max |eᵀKe| from the
    /// surface the mesh samples, `docs/meshes.md`, plus the facets' linear interpolation of
    /// it, at most ⅙ max |eᵀKe|); 0 where no vertex is blended (the facets answered);
    /// infinite when the cache does not hold `p`'s lists.
    pub fn facet_error(&self, p: &Vec3, cache: &WallCache) -> Real {
        if self.needs_list(p, cache) {
            return Real::INFINITY;
        }
        if cache.smooth.is_empty() {
            return 0.0;
        }
        let moved = (p - cache.hot_anchor).norm_squared();
        if moved.is_nan() || moved > self.short * self.short {
            return Real::INFINITY;
        }
        let mut out: Real = 0.0;
        for &i in &cache.hot {
            let x = &self.vertices[i as usize];
            let d = p - x.v;
            let h = x.n.dot(&d);
            let s = d - x.n * h;
            if h.abs() < x.reach && s.dot(&(x.m * s)) < 1.0 {
                out = out.max(x.bd);
            }
        }
        out
    }

    /// How much farther than a caller's reach the facets must prove the wall before they
    /// answer for the smooth wall (far samples): above the smooth wall's distance from the
    /// facets on any mesh the band is used with (½κh² ≤ 0.4 × band) \[m\].
    #[inline]
    pub fn slack(&self) -> Real {
        self.slack
    }

    /// Whether a query that must rebuild its vertex list first tries the facets' far proof
    /// (`VesselMesh::query_within`): on for the wall as built, whose robot flies far from
    /// the wall and is then answered from the facets' far levels alone; off once
    /// narrowed (`narrow`), since its callers (the red cells not proven inside the
    /// centerline's inscribed tube) are mostly near the wall, where the proof fails after
    /// building a facet candidate list. Without it they get the smooth wall's own sample,
    /// which leads to the same decisions wherever the facets lie within the far proofs'
    /// slack of the smooth wall, and follows the smooth wall where they do not (coarse
    /// meshes: `docs/meshes.md`).
    #[inline]
    pub fn far_proofs(&self) -> bool {
        self.far_proofs
    }

    /// Narrows the band to `band` \[m\] (below the current one) for callers that need the
    /// wall only near it, keeping the slack of far proofs and turning the far proofs before
    /// list rebuilds off ([`far_proofs`](Self::far_proofs)). The field is unchanged wherever
    /// every vertex blended there predicts |fᵢ| ≤ 1.2 × `band` (full window weight in both);
    /// the supports' grid gets thinner boxes, so that rebuilding a list costs less.
    pub(crate) fn narrow(&mut self, band: Real) {
        if band < self.band {
            self.far_proofs = false;
            let slack = self.slack;
            self.set_band(band);
            self.slack = slack.max(self.slack);
        }
    }

    /// The blended distance f \[m\] and its gradient ∇f \[-\] over the vertices `list`.
    #[inline]
    fn blend(&self, p: &Vec3, list: &[u32]) -> Option<(Real, Vec3)> {
        let (mut sw, mut swf) = (0.0, 0.0);
        let (mut swg, mut sfdw, mut sdw) = (Vec3::zeros(), Vec3::zeros(), Vec3::zeros());
        for &i in list {
            let x = &self.vertices[i as usize];
            let d = p - x.v;
            let h = x.n.dot(&d);
            if h.abs() >= x.reach {
                continue;
            }
            let s = d - x.n * h;
            let ms = x.m * s;
            let q = s.dot(&ms);
            if q >= 1.0 {
                continue;
            }
            let ks = x.k * s;
            let fi = h - 0.5 * s.dot(&ks);
            if fi.abs() >= self.h1 {
                continue;
            }
            let gi = x.n - ks;
            let (chi, dchi) = window(fi, self.h0, self.h1);
            let u = 1.0 - q;
            let w = u * u * u * chi;
            let dw = ms * (-6.0 * u * u * chi) + gi * (u * u * u * dchi);
            sw += w;
            swf += w * fi;
            swg += gi * w;
            sfdw += dw * fi;
            sdw += dw;
        }
        if sw <= 1e-300 {
            return None;
        }
        let f = swf / sw;
        Some((f, (swg + sfdw - sdw * f) / sw))
    }

    /// Filters the short list at `p` (within `margin` of the list's anchor) from the cached
    /// list: every vertex whose support comes within `short` of `p`, by the bound of
    /// [`collect`](Self::collect). A query within `short` of `p` (and within `margin` of the
    /// list's anchor) has every vertex of positive weight in it, in the list's order, so that
    /// its blend is the full list's, bit for bit.
    #[inline(never)]
    fn filter(&self, p: &Vec3, cache: &mut WallCache) {
        cache.hot.clear();
        cache.hot_anchor = *p;
        let m = self.short;
        for &i in &cache.smooth {
            if self.near[i as usize].may_weigh_within(p, m) {
                cache.hot.push(i);
            }
        }
    }

    /// Rebuilds the cached list at `p`: every vertex whose support comes within `margin`.
    #[cold]
    fn collect(&self, p: &Vec3, cache: &mut WallCache) {
        cache.smooth.clear();
        cache.smooth_anchor = *p;
        // The short list was filtered from the old list.
        cache.hot_anchor = Vec3::repeat(Real::NAN);
        if !crate::math::is_finite(p) {
            cache.smooth_anchor = Vec3::repeat(Real::NAN);
            return;
        }
        let m = self.margin;
        // The cell's vertices are ascending: so is the list.
        for &i in self.grid.cell_of(p) {
            if self.near[i as usize].may_weigh_within(p, m) {
                cache.smooth.push(i);
            }
        }
    }

    /// The local scales of the error bound at `p` (`docs/meshes.md`), over the vertices
    /// blended there, `None` where none is.
    pub fn local_scale(&self, p: &Vec3, cache: &mut WallCache) -> Option<LocalScale> {
        self.query(p, cache)?;
        let mut out = LocalScale::default();
        for &i in &cache.smooth {
            let x = &self.vertices[i as usize];
            let d = p - x.v;
            let hh = x.n.dot(&d);
            let s = d - x.n * hh;
            if hh.abs() < x.reach && s.dot(&(x.m * s)) < 1.0 {
                out.spacing = out.spacing.max(x.h);
                out.curvature = out.curvature.max(x.k.symmetric_eigenvalues().amax());
                out.edge_sagitta = out.edge_sagitta.max(x.bd);
                out.edge_turn = out.edge_turn.max(x.bn);
            }
        }
        Some(out)
    }
}

/// The local scales of the smooth wall's error bound at a point: over the vertices blended
/// there, the longest edge h, the largest principal curvature κ, and over their edges e the
/// largest |eᵀKe| (≤ κh²) and |Ke| (≤ κh).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LocalScale {
    /// h \[m\].
    pub spacing: Real,
    /// κ \[1/m\].
    pub curvature: Real,
    /// max |eᵀKe| \[m\].
    pub edge_sagitta: Real,
    /// max |Ke| \[-\].
    pub edge_turn: Real,
}

impl LocalScale {
    /// The stated bound on |δ_smooth − δ_true|: ½ max |eᵀKe| \[m\].
    pub fn delta_bound(&self) -> Real {
        0.5 * self.edge_sagitta
    }

    /// The stated bound on the normal's angle: ½ max |Ke| \[rad\].
    pub fn angle_bound(&self) -> Real {
        0.5 * self.edge_turn
    }
}

/// The height window χ(h) and dχ/dh: 1 for |h| ≤ h0, 0 for |h| ≥ h1, the C² smootherstep
/// 1 − (6t⁵ − 15t⁴ + 10t³) of t = (|h| − h0)/(h1 − h0) between.
#[inline]
fn window(h: Real, h0: Real, h1: Real) -> (Real, Real) {
    let a = h.abs();
    if a <= h0 {
        return (1.0, 0.0);
    }
    let t = (a - h0) / (h1 - h0);
    let chi = 1.0 - t * t * t * (t * (6.0 * t - 15.0) + 10.0);
    let d = -30.0 * t * t * (1.0 - t) * (1.0 - t) / (h1 - h0);
    (chi, d * h.signum())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_is_continuous_with_its_derivative() {
        let (h0, h1) = (1.0, 3.0);
        for &h in &[-2.9, -1.5, 0.5, 1.2, 2.0, 2.7] {
            let e = 1e-7;
            let (c, d) = window(h, h0, h1);
            let num = (window(h + e, h0, h1).0 - window(h - e, h0, h1).0) / (2.0 * e);
            assert!((num - d).abs() < 1e-6, "h = {h}: {num} vs {d}");
            assert!((0.0..=1.0).contains(&c));
        }
        assert_eq!(window(3.0, h0, h1).0, 0.0);
        assert_eq!(window(1.0, h0, h1).0, 1.0);
    }

    /// A rebuilt list (one cell of the supports' grid, filtered) holds, ascending, every
    /// vertex whose support can come within `margin` of the point (support box within
    /// `margin` of it, and the filter's bound: what a box query of all the supports, then the
    /// filter, lists), and only vertices that pass the filter's bound; on the shipped
    /// marching-tetrahedra bifurcation, at points in the lumen, near the wall and outside it,
    /// with the band as built and narrowed.
    #[test]
    fn a_rebuilt_list_holds_every_vertex_that_can_weigh_within_the_margin() {
        use rand::{Rng, SeedableRng};
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/bifurcation.stl");
        let mut mesh = crate::geometry::wall::VesselMesh::load(
            std::path::Path::new(path),
            crate::spec::Units::M,
        )
        .unwrap();
        mesh.set_smooth(5e-4);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for band in [5e-4, 2e-4] {
            mesh.narrow_smooth(band);
            let wall = mesh.smooth().unwrap();
            assert_eq!(wall.far_proofs(), band == 5e-4);
            let mut listed = 0;
            for _ in 0..1_000 {
                let v = wall.vertices[rng.random_range(0..wall.vertices.len())];
                let p = v.v
                    + v.n * rng.random_range(-4e-4..1.5e-3)
                    + Vec3::from_fn(|_, _| rng.random_range(-3e-4..3e-4));
                let mut cache = WallCache::default();
                wall.collect(&p, &mut cache);
                let m = wall.margin;
                let bound = |i: u32| wall.near[i as usize].may_weigh_within(&p, m);
                let boxed = |i: u32| {
                    let (lo, hi) = wall.vertices[i as usize].support_box();
                    (0..3).all(|k| p[k] + m >= lo[k] && p[k] - m <= hi[k])
                };
                let needed: Vec<u32> = (0..wall.near.len() as u32)
                    .filter(|&i| boxed(i) && bound(i))
                    .collect();
                let list = &cache.smooth;
                assert!(list.windows(2).all(|w| w[0] < w[1]), "{p:?}");
                assert!(list.iter().all(|&i| bound(i)), "{p:?}");
                for i in &needed {
                    assert!(list.contains(i), "{p:?}: vertex {i} missing");
                }
                listed += needed.len();
            }
            assert!(listed > 1_000 * 5, "{listed}");
        }
    }
}
