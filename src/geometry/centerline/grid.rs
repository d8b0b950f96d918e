//! `SegmentGrid`: a uniform grid over a centerline network whose cells list, per branch, the
//! only segments that can be that branch's nearest for any point of the cell, and leave out
//! the branches that cannot come within a given reach of the nearest one.
//!
//! A query is then a cell index and a few segment tests, where [`AxialChunks`] pays bound
//! evaluations per chunk and branch. The lists are certified, not sampled: for the cell's
//! centre c and half-diagonal h, every point p of the cell has |d(p, X) − d(c, X)| ≤ h for any
//! set X (distance is 1-Lipschitz), so
//!
//! - segment j of branch b is left out only if d(c, j) > d_b(c) + 2h (+ margin): then at any
//!   p, d(p, j) ≥ d(c, j) − h > d_b(c) + h ≥ d_b(p), strictly farther than the branch's
//!   nearest segment;
//! - branch b is left out only if d_b(c) − h > min_b' (d_b'(c) + h) + reach_b (+ margin):
//!   then d_b(p) > d_min(p) + reach_b everywhere in the cell.
//!
//! Margins are a relative 1e-9 of the distances and the cell, far above rounding. A cell
//! with no list (far from every branch, or too many branches within reach) tells the caller
//! to use its general search.

use crate::geometry::centerline::AxialChunks;
use crate::math::{Real, Vec3};

/// One listed branch of a cell: its segments `lo..=hi` are the only candidates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct GridEntry {
    /// Branch index.
    pub branch: u32,
    /// First candidate segment.
    pub lo: u32,
    /// Last candidate segment.
    pub hi: u32,
}

/// The grid (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SegmentGrid {
    /// Corner of cell (0, 0, 0) \[m\].
    origin: Vec3,
    /// 1 / cell edge \[1/m\].
    inv_cell: Real,
    /// Cells along x, y, z.
    dims: [usize; 3],
    /// CSR offsets into `entries`, one more than the cells; an empty range: no list.
    starts: Vec<u32>,
    /// The cells' entries, by branch index within a cell.
    entries: Vec<GridEntry>,
}

/// Relative margin on distances (rounding is ~1e-16 relative).
const REL: Real = 1e-9;

/// Squared distance from `p` to the segment `a`–`b` \[m²\].
fn seg_d2(a: &Vec3, b: &Vec3, p: &Vec3) -> Real {
    crate::math::point_segment_d2(p, a, b)
}

impl SegmentGrid {
    /// Builds the grid over `branches` (polyline points and their chunks), where branch b
    /// matters within `reach[b]` \[m\] of the nearest branch, covering every point within
    /// `pad` \[m\] of a centerline, with cells of edge `cell` \[m\] (enlarged so that there
    /// are at most `max_cells`). Cells listing more than `max_branches` branches get no list.
    /// `None` when there is nothing to grid.
    pub fn new(
        branches: &[(&[Vec3], &AxialChunks)],
        reach: &[Real],
        pad: Real,
        cell: Real,
        max_cells: usize,
        max_branches: usize,
    ) -> Option<Self> {
        let pts = branches.iter().flat_map(|(p, _)| p.iter());
        let (mut lo, mut hi) = (Vec3::repeat(Real::INFINITY), Vec3::repeat(-Real::INFINITY));
        for p in pts {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if !(lo.x.is_finite() && hi.x.is_finite() && pad > 0.0 && cell > 0.0) {
            return None;
        }
        lo -= Vec3::repeat(pad);
        hi += Vec3::repeat(pad);
        let size = hi - lo;
        let volume = size.x * size.y * size.z;
        let cell = cell.max((volume / max_cells.max(1) as Real).cbrt());
        let dims = [0, 1, 2].map(|k| ((size[k] / cell).ceil() as usize).max(1));
        let ncells = dims[0] * dims[1] * dims[2];
        if ncells > 2 * max_cells.max(1) {
            return None;
        }
        let half_diag = 0.5 * cell * (3.0 as Real).sqrt();
        let centre = |ix: usize, iy: usize, iz: usize| {
            lo + Vec3::new(ix as Real + 0.5, iy as Real + 0.5, iz as Real + 0.5) * cell
        };
        // The cells within pad + h of some segment: only those get a list (a long, curved
        // vessel fills a small part of its bounding box).
        let mut near_cell = vec![false; ncells];
        let reach_cell = pad + half_diag;
        for (points, _) in branches {
            for w in points.windows(2) {
                let (a, b) = (w[0].inf(&w[1]), w[0].sup(&w[1]));
                let first =
                    |k: usize| ((a[k] - reach_cell - lo[k]) / cell).floor().max(0.0) as usize;
                let last = |k: usize| {
                    (((b[k] + reach_cell - lo[k]) / cell).floor().max(0.0) as usize)
                        .min(dims[k] - 1)
                };
                for iz in first(2)..=last(2) {
                    for iy in first(1)..=last(1) {
                        for ix in first(0)..=last(0) {
                            let k = ix + dims[0] * (iy + dims[1] * iz);
                            near_cell[k] = near_cell[k]
                                || seg_d2(&w[0], &w[1], &centre(ix, iy, iz))
                                    <= reach_cell * reach_cell;
                        }
                    }
                }
            }
        }
        let mut starts = Vec::with_capacity(ncells + 1);
        let mut entries = Vec::new();
        let mut cand: Vec<(u32, Real)> = Vec::new();
        let mut near = vec![0.0; branches.len()];
        starts.push(0);
        for iz in 0..dims[2] {
            for iy in 0..dims[1] {
                for ix in 0..dims[0] {
                    let k = ix + dims[0] * (iy + dims[1] * iz);
                    let before = entries.len();
                    let listed = near_cell[k]
                        && Self::fill(
                            branches,
                            reach,
                            half_diag,
                            max_branches,
                            &centre(ix, iy, iz),
                            &mut near,
                            &mut cand,
                            &mut entries,
                        );
                    if !listed {
                        entries.truncate(before);
                    }
                    starts.push(entries.len() as u32);
                }
            }
        }
        Some(Self {
            origin: lo,
            inv_cell: 1.0 / cell,
            dims,
            starts,
            entries,
        })
    }

    /// The entries of the cell centred at `c`; false when the cell gets no list.
    #[allow(clippy::too_many_arguments)]
    fn fill(
        branches: &[(&[Vec3], &AxialChunks)],
        reach: &[Real],
        h: Real,
        max_branches: usize,
        c: &Vec3,
        near: &mut [Real],
        cand: &mut Vec<(u32, Real)>,
        entries: &mut Vec<GridEntry>,
    ) -> bool {
        let mut d_min_ub = Real::INFINITY;
        for (b, (points, ax)) in branches.iter().enumerate() {
            let mut best = Real::INFINITY;
            ax.search(c, |j| {
                best = best.min(seg_d2(&points[j], &points[j + 1], c));
                best
            });
            near[b] = best.sqrt();
            d_min_ub = d_min_ub.min(near[b] + h);
        }
        let mut listed = 0;
        for (b, (points, ax)) in branches.iter().enumerate() {
            let d = near[b];
            let limit = d_min_ub + reach[b];
            if d - h > limit + REL * (limit + d + h) {
                continue;
            }
            listed += 1;
            if listed > max_branches {
                return false;
            }
            // Every segment within d_b(c) + 2h of c (the search visits at least those whose
            // bound does not exceed the constant it is given).
            let t = d + 2.0 * h;
            let t = t + REL * t + REL * h;
            let t2 = t * t;
            cand.clear();
            ax.search(c, |j| {
                let d2 = seg_d2(&points[j], &points[j + 1], c);
                if d2 <= t2 {
                    cand.push((j as u32, d2));
                }
                t2
            });
            let lo = cand.iter().map(|x| x.0).min();
            let hi = cand.iter().map(|x| x.0).max();
            let (Some(lo), Some(hi)) = (lo, hi) else {
                return false;
            };
            entries.push(GridEntry {
                branch: b as u32,
                lo,
                hi,
            });
        }
        listed > 0
    }

    /// The entries of the cell holding `p` (`None`: outside the grid, or a cell without a
    /// list).
    #[inline(always)]
    pub fn lookup(&self, p: &Vec3) -> Option<&[GridEntry]> {
        let q = (p - self.origin) * self.inv_cell;
        if !(q.x >= 0.0 && q.y >= 0.0 && q.z >= 0.0) {
            return None;
        }
        let (ix, iy, iz) = (q.x as usize, q.y as usize, q.z as usize);
        if ix >= self.dims[0] || iy >= self.dims[1] || iz >= self.dims[2] {
            return None;
        }
        let k = ix + self.dims[0] * (iy + self.dims[1] * iz);
        let (a, b) = (self.starts[k] as usize, self.starts[k + 1] as usize);
        (b > a).then(|| &self.entries[a..b])
    }

    /// Number of cells with a list.
    #[cfg(test)]
    fn listed_cells(&self) -> usize {
        self.starts.windows(2).filter(|w| w[1] > w[0]).count()
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};

    use super::*;

    /// Wherever a cell has a list, each listed branch's nearest segment (first by index, as a
    /// scan of every segment finds it) is in its range, and every unlisted branch is farther
    /// than the nearest branch plus its reach — at random points of a Y with a curved
    /// daughter, inside and around the lumen.
    #[test]
    fn lists_hold_the_nearest_segments_and_the_branches_within_reach() {
        let parent: Vec<Vec3> = (0..=20)
            .map(|k| Vec3::new(k as Real * 1e-3, 0.0, 0.0))
            .collect();
        let j = Vec3::new(0.02, 0.0, 0.0);
        let d1: Vec<Vec3> = (0..=30)
            .map(|k| {
                let a = 0.6 * k as Real / 30.0;
                j + Vec3::new(0.015 * a.sin(), 0.015 * (1.0 - a.cos()), 0.0)
            })
            .collect();
        let d2: Vec<Vec3> = (0..=15)
            .map(|k| j + Vec3::new(0.8, -0.6, 0.1) * (k as Real * 1e-3))
            .collect();
        let lines = [parent, d1, d2];
        let axial: Vec<AxialChunks> = lines.iter().map(|l| AxialChunks::new(l, 1e-5)).collect();
        let branches: Vec<(&[Vec3], &AxialChunks)> = lines
            .iter()
            .zip(&axial)
            .map(|(l, a)| (l.as_slice(), a))
            .collect();
        let reach = [1.5e-3, 1.0e-3, 1.2e-3];
        let grid = SegmentGrid::new(&branches, &reach, 3e-3, 4e-4, 1_000_000, 8).unwrap();
        assert!(grid.listed_cells() > 1000);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (mut hits, mut pruned) = (0, 0);
        for _ in 0..50_000 {
            let p = Vec3::new(
                rng.random_range(-3e-3..0.04),
                rng.random_range(-0.015..0.012),
                rng.random_range(-3e-3..3e-3),
            );
            let Some(list) = grid.lookup(&p) else {
                continue;
            };
            hits += 1;
            let nearest: Vec<(Real, usize)> = lines
                .iter()
                .map(|l| {
                    (0..l.len() - 1)
                        .map(|s| (seg_d2(&l[s], &l[s + 1], &p).sqrt(), s))
                        .fold((Real::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a })
                })
                .collect();
            let d_min = nearest.iter().map(|x| x.0).fold(Real::INFINITY, Real::min);
            for (b, &(d, s)) in nearest.iter().enumerate() {
                match list.iter().find(|e| e.branch as usize == b) {
                    Some(e) => assert!((e.lo as usize..=e.hi as usize).contains(&s), "{p:?}"),
                    None => {
                        pruned += 1;
                        assert!(d > d_min + reach[b], "{p:?} branch {b}");
                    }
                }
            }
        }
        assert!(hits > 10_000 && pruned > 1_000, "{hits} {pruned}");
    }
}
