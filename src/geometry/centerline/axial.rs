//! `AxialChunks`: exact nearest-segment search on one polyline by certified lower bounds, a
//! handful of segment tests per query whatever the polyline's length.
//!
//! The polyline is cut into chunks of consecutive segments that stay within ε of the straight
//! line through the chunk's first point along its axis u, with the points' axial coordinates
//! s_k = (P_k − O)·u strictly increasing. A point x of segment j (between P_j and P_{j+1}) is
//! x = O + s u + w with s ∈ \[s_j, s_{j+1}\] and |w| ≤ ε (the distance to a line is convex, so
//! its largest value on a segment is at an end). For a query p = O + s_p u + w_p, ρ = |w_p|:
//!
//! |p − x|² = (s_p − s)² + |w_p − w|² ≥ gap_j² + max(ρ − ε, 0)²,
//!
//! gap_j the distance from s_p to \[s_j, s_{j+1}\]. The search evaluates the segment whose
//! interval holds s_p, then walks outwards on each side while the bound does not exceed the
//! best distance found; gap_j only grows along each walk, so the first segment the bound
//! excludes ends it. Other chunks are visited only when their own bound (gap to the chunk's
//! interval) does not exceed the best. Bounds are compared with a relative margin of 1e-9
//! (and an absolute 1e-9 of the chunk's size), far above rounding, so a skipped segment's computed distance is strictly larger
//! than the best: the caller's (distance, index)-lexicographic minimum over the evaluated
//! segments is the full scan's first minimum, bit for bit.
//!
//! On a straight branch one chunk covers everything and a query evaluates one or two
//! segments; a curved branch gets chunks of a few segments (ε = 1 % of the smallest radius).

use crate::math::{Real, Vec3};

/// Largest chunk, in segments (bounds the greedy build's quadratic check).
const MAX_CHUNK: usize = 256;
/// Relative safety margin on every bound \[-\].
const REL: Real = 1e-9;

/// One chunk: segments `first..last` (points `first..=last`).
#[derive(Clone, Debug, PartialEq)]
struct Chunk {
    /// First point \[m\].
    origin: Vec3,
    /// Unit axis.
    axis: Vec3,
    /// Deviation bound ε \[m\] (with margin).
    eps: Real,
    /// Absolute rounding allowance of the chunk's bounds \[m\].
    tol: Real,
    /// Segments per unit of axial coordinate (a first guess of the segment holding s) \[1/m\].
    density: Real,
    first: usize,
    last: usize,
}

/// A run of consecutive chunks (`lo..hi`) and a sphere enclosing their points, so that a long
/// curved polyline with many chunks is searched in about √(chunks) bound tests.
#[derive(Clone, Debug, PartialEq)]
struct Group {
    centre: Vec3,
    /// Enclosing radius \[m\] (with margin).
    radius: Real,
    /// Rounding allowance \[m\].
    tol: Real,
    lo: usize,
    hi: usize,
}

/// Chunks beyond which they are grouped \[-\].
const GROUP_ABOVE: usize = 8;

/// The chunks of one polyline and the axial coordinate of each point in its chunk.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct AxialChunks {
    chunks: Vec<Chunk>,
    /// Runs of chunks with enclosing spheres (empty with at most [`GROUP_ABOVE`] chunks).
    groups: Vec<Group>,
    /// `s[k]` for chunk c and point k lives at `s_at[c] + (k − first)`.
    s: Vec<Real>,
    s_at: Vec<usize>,
}

/// Axis, axial coordinates and deviation of points `a..=b` about the line P_a → P_b, or
/// `None` if the coordinates are not strictly increasing.
fn fit(points: &[Vec3], a: usize, b: usize) -> Option<(Vec3, Real)> {
    let d = points[b] - points[a];
    let len = d.norm();
    if !(len > 0.0 && len.is_finite()) {
        return None;
    }
    let u = d / len;
    let mut prev = Real::NEG_INFINITY;
    let mut dev: Real = 0.0;
    for q in &points[a..=b] {
        let r = q - points[a];
        let s = r.dot(&u);
        if s <= prev {
            return None;
        }
        prev = s;
        dev = dev.max((r - u * s).norm());
    }
    Some((u, dev))
}

impl AxialChunks {
    /// The chunks of `points` (at least two, no repeated consecutive point) with deviation at
    /// most `eps_max` \[m\] (a chunk of one segment has none).
    pub fn new(points: &[Vec3], eps_max: Real) -> Self {
        let mut out = Self {
            chunks: Vec::new(),
            groups: Vec::new(),
            s: Vec::new(),
            s_at: Vec::new(),
        };
        let n = points.len();
        if n < 2 {
            return out;
        }
        let mut a = 0;
        while a + 1 < n {
            let mut b = a + 1;
            let (mut u, mut dev) = fit(points, a, b).unwrap_or((Vec3::x(), 0.0));
            while b + 1 < n && b + 1 - a <= MAX_CHUNK {
                match fit(points, a, b + 1) {
                    Some((u2, d2)) if d2 <= eps_max => {
                        b += 1;
                        u = u2;
                        dev = d2;
                    }
                    _ => break,
                }
            }
            let origin = points[a];
            out.s_at.push(out.s.len());
            let mut extent: Real = 0.0;
            for q in &points[a..=b] {
                let s = (q - origin).dot(&u);
                out.s.push(s);
                extent = extent.max((q - origin).norm());
            }
            let span = out.s[out.s.len() - 1] - out.s[out.s.len() - 1 - (b - a)];
            out.chunks.push(Chunk {
                origin,
                axis: u,
                eps: dev * (1.0 + 1e-6) + REL * extent,
                tol: REL * extent + 1e-300,
                density: (b - a) as Real / span,
                first: a,
                last: b,
            });
            a = b;
        }
        let nc = out.chunks.len();
        if nc > GROUP_ABOVE {
            let g = ((nc as Real).sqrt().ceil() as usize).max(2);
            for lo in (0..nc).step_by(g) {
                let hi = (lo + g).min(nc);
                let pts = &points[out.chunks[lo].first..=out.chunks[hi - 1].last];
                let centre = pts.iter().sum::<Vec3>() / pts.len() as Real;
                let radius = pts.iter().map(|q| (q - centre).norm()).fold(0.0, Real::max);
                out.groups.push(Group {
                    centre,
                    radius: radius * (1.0 + 1e-9),
                    tol: REL * (radius + centre.norm()) + 1e-300,
                    lo,
                    hi,
                });
            }
        }
        out
    }

    /// The safe lower bound on the distance from `p` to group `g`'s points' hull \[m\].
    #[inline]
    fn group_bound(&self, g: usize, p: &Vec3) -> Real {
        let gr = &self.groups[g];
        let lb = (p - gr.centre).norm() - gr.radius;
        (lb - REL * lb.abs() - gr.tol).max(0.0)
    }

    /// Number of chunks.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.chunks.len()
    }

    /// Whether there is no chunk (fewer than two points).
    pub fn is_empty(&self) -> bool {
        self.chunks.is_empty()
    }

    /// Axial coordinate of `p` in chunk `c`, and the perpendicular distance reduced by ε,
    /// floored at 0 \[m\].
    #[inline]
    fn frame(&self, c: usize, p: &Vec3) -> (Real, Real) {
        let ch = &self.chunks[c];
        let r = p - ch.origin;
        let s = r.dot(&ch.axis);
        let rho = (r - ch.axis * s).norm();
        (s, (rho - ch.eps).max(0.0))
    }

    /// The squared threshold the bound √(gap² + r²) must exceed to exclude a segment when the
    /// best squared distance is `best2`: ((√best2 + tol) / (1 − 1e-9))², rounded up by a
    /// further relative 1e-9 (far above the rounding of these few operations).
    #[inline]
    fn threshold(tol: Real, best2: Real) -> Real {
        let t = (best2.sqrt() + tol) / (1.0 - REL);
        t * t * (1.0 + REL)
    }

    /// A certified lower bound on the distance from `p` to the whole polyline \[m\].
    #[inline]
    pub fn lower_bound(&self, p: &Vec3) -> Real {
        if self.chunks.len() == 1 {
            return self.chunk_bound(0, p);
        }
        let mut lb = Real::INFINITY;
        if self.groups.is_empty() {
            for c in 0..self.chunks.len() {
                lb = lb.min(self.chunk_bound(c, p));
            }
            return lb;
        }
        self.lower_bound_grouped(p)
    }

    /// [`AxialChunks::lower_bound`] with groups (kept out of line: the common straight case
    /// stays small).
    #[inline(never)]
    fn lower_bound_grouped(&self, p: &Vec3) -> Real {
        let mut lb = Real::INFINITY;
        for g in 0..self.groups.len() {
            // A group whose sphere is no nearer than the bound so far cannot lower it.
            if self.group_bound(g, p) < lb {
                for c in self.groups[g].lo..self.groups[g].hi {
                    lb = lb.min(self.chunk_bound(c, p));
                }
            }
        }
        lb
    }

    #[inline]
    fn chunk_bound(&self, c: usize, p: &Vec3) -> Real {
        let ch = &self.chunks[c];
        let (s, r) = self.frame(c, p);
        let at = self.s_at[c];
        let (lo, hi) = (self.s[at], self.s[at + ch.last - ch.first]);
        let gap = (lo - s).max(s - hi).max(0.0);
        let lb = (gap * gap + r * r).sqrt();
        (lb - REL * lb - ch.tol).max(0.0)
    }

    /// Calls `eval(j)` for every segment j that may be the nearest to `p` (at least one),
    /// in an order of its own; `eval` updates the caller's best and returns its squared
    /// distance \[m²\] (+inf before any). Every segment not evaluated is strictly farther
    /// than the final best, so a (distance, index)-lexicographic minimum kept by `eval` is
    /// the full scan's first minimum.
    #[inline(always)]
    pub fn search(&self, p: &Vec3, mut eval: impl FnMut(usize) -> Real) {
        let n = self.chunks.len();
        if n == 1 {
            // A straight polyline: one walk.
            self.scan(0, p, Real::INFINITY, &mut eval);
            return;
        }
        if n == 0 {
            return;
        }
        if !self.groups.is_empty() {
            return self.search_grouped(p, eval);
        }
        // The chunk with the smallest bound first: its best prunes the others.
        let start = self.nearest_looking(0, n, p);
        let best2 = self.scan(start, p, Real::INFINITY, &mut eval);
        self.scan_rest(0, n, start, p, best2, &mut eval);
    }

    /// The chunk in `lo..hi` with the smallest bound (the first of equals).
    #[inline(always)]
    fn nearest_looking(&self, lo: usize, hi: usize, p: &Vec3) -> usize {
        let mut start = lo;
        let mut lb = Real::INFINITY;
        for c in lo..hi {
            let b = self.chunk_bound(c, p);
            if b < lb {
                lb = b;
                start = c;
            }
        }
        start
    }

    /// Walks every chunk of `lo..hi` but `skip` whose bound does not exclude it; returns the
    /// best squared distance \[m²\].
    #[inline(always)]
    fn scan_rest(
        &self,
        lo: usize,
        hi: usize,
        skip: usize,
        p: &Vec3,
        mut best2: Real,
        eval: &mut impl FnMut(usize) -> Real,
    ) -> Real {
        for c in lo..hi {
            if c == skip {
                continue;
            }
            let b = self.chunk_bound(c, p);
            if b > 0.0 && b * b > best2 {
                continue;
            }
            best2 = self.scan(c, p, best2, eval);
        }
        best2
    }

    /// [`AxialChunks::search`] with groups: the nearest-looking chunk of the nearest-looking
    /// group first, then every group and chunk whose bound does not exclude it.
    #[inline(never)]
    fn search_grouped(&self, p: &Vec3, mut eval: impl FnMut(usize) -> Real) {
        let mut g0 = 0;
        let mut lb = Real::INFINITY;
        for g in 0..self.groups.len() {
            let b = self.group_bound(g, p);
            if b < lb {
                lb = b;
                g0 = g;
            }
        }
        let start = self.nearest_looking(self.groups[g0].lo, self.groups[g0].hi, p);
        let mut best2 = self.scan(start, p, Real::INFINITY, &mut eval);
        for g in 0..self.groups.len() {
            let b = self.group_bound(g, p);
            if b > 0.0 && b * b > best2 {
                continue;
            }
            let (lo, hi) = (self.groups[g].lo, self.groups[g].hi);
            best2 = self.scan_rest(lo, hi, start, p, best2, &mut eval);
        }
    }

    /// The walk through chunk `c` (module docs); returns the best squared distance.
    #[inline(always)]
    fn scan(
        &self,
        c: usize,
        p: &Vec3,
        mut best2: Real,
        eval: &mut impl FnMut(usize) -> Real,
    ) -> Real {
        let ch = &self.chunks[c];
        let (s_p, r) = self.frame(c, p);
        let at = self.s_at[c];
        let segs = ch.last - ch.first;
        let s = &self.s[at..=at + segs];
        if !(s_p.is_finite() && r.is_finite()) {
            // A non-finite query: evaluate everything, the caller's comparisons decide.
            for j in 0..segs {
                best2 = eval(ch.first + j);
            }
            return best2;
        }
        let r2 = r * r;
        let mut limit = Self::threshold(ch.tol, best2);
        let gap = (s[0] - s_p).max(s_p - s[segs]).max(0.0);
        if gap * gap + r2 > limit {
            return best2;
        }
        // The segment whose interval holds s_p (the first or last one beyond the ends): the
        // number of interior points at or below s_p, from a guess by uniform spacing.
        let mut k = ((s_p - s[0]) * ch.density).clamp(0.0, (segs - 1) as Real) as usize;
        while k > 0 && s[k] > s_p {
            k -= 1;
        }
        while k + 1 < segs && s[k + 1] <= s_p {
            k += 1;
        }
        best2 = eval(ch.first + k);
        limit = Self::threshold(ch.tol, best2);
        #[allow(clippy::needless_range_loop)] // j indexes the segments, s_j their start
        for j in k + 1..segs {
            let gap = s[j] - s_p;
            if gap * gap + r2 > limit {
                break;
            }
            best2 = eval(ch.first + j);
            limit = Self::threshold(ch.tol, best2);
        }
        for j in (0..k).rev() {
            let gap = s_p - s[j + 1];
            if gap * gap + r2 > limit {
                break;
            }
            best2 = eval(ch.first + j);
            limit = Self::threshold(ch.tol, best2);
        }
        best2
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    /// First minimum of |p − seg_j| over all segments (the definition).
    fn full(points: &[Vec3], p: &Vec3) -> (Real, usize) {
        let mut best = (Real::INFINITY, 0);
        for j in 0..points.len() - 1 {
            let d = seg_d2(points, j, p);
            if d < best.0 {
                best = (d, j);
            }
        }
        best
    }

    fn seg_d2(points: &[Vec3], j: usize, p: &Vec3) -> Real {
        let a = points[j];
        let d = points[j + 1] - a;
        let u = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        (p - (a + d * u)).norm_squared()
    }

    fn searched(ax: &AxialChunks, points: &[Vec3], p: &Vec3) -> ((Real, usize), usize) {
        let mut best = (Real::INFINITY, usize::MAX);
        let mut evals = 0;
        ax.search(p, |j| {
            evals += 1;
            let d = seg_d2(points, j, p);
            if d < best.0 || (d == best.0 && j < best.1) {
                best = (d, j);
            }
            best.0
        });
        (best, evals)
    }

    /// Straight, wavy, helical and a U-turn polylines: the search equals the full scan at
    /// random points in and around them, and a straight line needs few evaluations.
    #[test]
    fn search_equals_the_full_scan() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let shapes: Vec<(Vec<Vec3>, Real)> = vec![
            (
                (0..48)
                    .map(|i| Vec3::new(2.5e-4 * i as Real, 0.0, 1.5e-3))
                    .collect(),
                1.5e-3,
            ),
            (
                (0..200)
                    .map(|i| {
                        let s = i as Real * 1e-3;
                        Vec3::new(s, 2e-3 * (s * 40.0).sin(), 1e-3 * (s * 25.0).cos())
                    })
                    .collect(),
                1e-3,
            ),
            (
                (0..150)
                    .map(|i| {
                        let a = i as Real * 0.1;
                        Vec3::new(5e-3 * a.cos(), 5e-3 * a.sin(), 1e-3 * a)
                    })
                    .collect(),
                1e-3,
            ),
            (
                // A long gently curved vessel: many chunks, grouped.
                (0..3000)
                    .map(|i| {
                        let a = i as Real * 2e-3;
                        Vec3::new(0.03 * a.cos(), 0.03 * a.sin(), 2e-3 * (3.0 * a).sin())
                    })
                    .collect(),
                1e-3,
            ),
            (
                // Out along x, a half circle, back: far parts of the branch come close.
                (0..60)
                    .map(|i| Vec3::new(2e-4 * i as Real, 0.0, 0.0))
                    .chain((1..30).map(|i| {
                        let a = std::f64::consts::PI * i as Real / 30.0;
                        Vec3::new(0.0118 + 1e-3 * a.sin(), 1e-3 - 1e-3 * a.cos(), 0.0)
                    }))
                    .chain((0..60).map(|i| Vec3::new(0.0118 - 2e-4 * i as Real, 2e-3, 0.0)))
                    .collect(),
                5e-4,
            ),
        ];
        for (k, (pts, r)) in shapes.iter().enumerate() {
            let ax = AxialChunks::new(pts, 0.01 * r);
            let lo = pts
                .iter()
                .fold(Vec3::repeat(Real::INFINITY), |a, p| a.inf(p));
            let hi = pts
                .iter()
                .fold(Vec3::repeat(-Real::INFINITY), |a, p| a.sup(p));
            let mut evals = 0;
            let n = 5000;
            for t in 0..n {
                let p = if t % 2 == 0 {
                    // Near the line: a vertex plus a ball of 1.2 r.
                    let v = pts[rng.random_range(0..pts.len())];
                    v + Vec3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                    ) * (1.2 * r)
                } else {
                    let f = Vec3::new(rng.random(), rng.random(), rng.random());
                    lo - Vec3::repeat(3.0 * r) + (hi - lo + Vec3::repeat(6.0 * r)).component_mul(&f)
                };
                let (got, e) = searched(&ax, pts, &p);
                evals += e;
                assert_eq!(got, full(pts, &p), "shape {k} at {p:?}");
                assert!(ax.lower_bound(&p) <= got.0.sqrt(), "shape {k}");
            }
            // Exactly on vertices (ties between neighbours).
            for v in pts {
                assert_eq!(searched(&ax, pts, v).0, full(pts, v));
            }
            if k == 0 {
                assert_eq!(ax.len(), 1);
                assert!(evals < 3 * n, "{evals}");
            }
            if k == 3 {
                assert!(!ax.groups.is_empty());
            }
        }
    }
}
