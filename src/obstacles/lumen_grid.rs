//! `SegmentGrid`: a uniform grid over the centerline that lists, per cell, the polyline
//! segments that can be nearest to a point of the cell, so that the lumen check of
//! [`crate::obstacles::ObstacleWall`] tests a few segments instead of all of them.
//!
//! For a cell of centre c and half-diagonal e, and a branch whose nearest segment to c is at
//! distance d_b, a segment at distance > d_b + 2e from c is farther than d_b + e ≥ the nearest
//! from every point of the cell (triangle inequality): it can never be the nearest and is left
//! out. A branch with d_b − e > its largest radius cannot contain a point of the cell and is
//! left out too; such a branch only matters for a point outside every lumen, for which the
//! caller falls back to the full scan. The answer for an inside point is thus exactly the full
//! scan's.

use crate::geometry::centerline::CenterlineGraph;
use crate::math::{MIN_VAL, Real, Vec3};

/// Most grid cells (the cell is enlarged to stay below) \[-\].
const MAX_CELLS: usize = 1 << 18;

/// One listed segment: branch and index of its first point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SegmentRef {
    /// Branch index.
    pub branch: u32,
    /// Segment index in the branch (points `seg`, `seg + 1`).
    pub seg: u32,
}

/// The grid (compressed rows: `start[k]..start[k + 1]` indexes `items` for cell k).
#[derive(Clone, Debug)]
pub(crate) struct SegmentGrid {
    /// Lower corner \[m\].
    origin: Vec3,
    /// Cell edge \[m\].
    cell: Real,
    /// Cells per axis.
    dims: [usize; 3],
    start: Vec<u32>,
    /// Segments per cell, grouped by branch in ascending order, segments ascending.
    items: Vec<SegmentRef>,
}

/// Distance from `p` to the segment `a`–`b` \[m\].
fn segment_distance(a: &Vec3, b: &Vec3, p: &Vec3) -> Real {
    let seg = b - a;
    let len2 = seg.norm_squared().max(MIN_VAL);
    let u = ((p - a).dot(&seg) / len2).clamp(0.0, 1.0);
    (p - (a + seg * u)).norm()
}

impl SegmentGrid {
    /// The grid of `graph`, cells about half the largest radius wide.
    pub fn new(graph: &CenterlineGraph) -> Self {
        let mut lo = Vec3::repeat(Real::INFINITY);
        let mut hi = Vec3::repeat(Real::NEG_INFINITY);
        let mut r_max: Real = 0.0;
        for br in &graph.branches {
            for p in &br.points {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
            r_max = br.radii.iter().cloned().fold(r_max, Real::max);
        }
        if !(lo.x.is_finite() && r_max > 0.0) {
            return Self {
                origin: Vec3::zeros(),
                cell: 1.0,
                dims: [0, 0, 0],
                start: vec![0],
                items: Vec::new(),
            };
        }
        let pad = 1.05 * r_max;
        lo -= Vec3::repeat(pad);
        hi += Vec3::repeat(pad);
        let ext = hi - lo;
        // Half a radius: a cell then lists a handful of segments per branch.
        let mut cell = 0.5 * r_max;
        let dims = loop {
            let d = [0, 1, 2].map(|k| ((ext[k] / cell).ceil() as usize).max(1));
            if d[0] * d[1] * d[2] <= MAX_CELLS {
                break d;
            }
            cell *= 1.25;
        };
        let half_diag = 0.5 * cell * (3.0 as Real).sqrt();
        let mut start = Vec::with_capacity(dims[0] * dims[1] * dims[2] + 1);
        let mut items = Vec::new();
        let mut dists = Vec::new();
        start.push(0);
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    let c =
                        lo + Vec3::new(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5) * cell;
                    for (b, br) in graph.branches.iter().enumerate() {
                        let r_b = br.radii.iter().cloned().fold(0.0, Real::max);
                        dists.clear();
                        dists.extend(
                            br.points
                                .windows(2)
                                .map(|w| segment_distance(&w[0], &w[1], &c)),
                        );
                        let d_b = dists.iter().cloned().fold(Real::INFINITY, Real::min);
                        if d_b - half_diag > r_b {
                            continue;
                        }
                        // A little slack over 2e for rounding.
                        let keep = d_b + 2.0 * half_diag * (1.0 + 1e-9) + 1e-12;
                        for (s, d) in dists.iter().enumerate() {
                            if *d <= keep {
                                items.push(SegmentRef {
                                    branch: b as u32,
                                    seg: s as u32,
                                });
                            }
                        }
                    }
                    start.push(items.len() as u32);
                }
            }
        }
        Self {
            origin: lo,
            cell,
            dims,
            start,
            items,
        }
    }

    /// The listed segments of the cell holding `p`, or `None` outside the grid.
    #[inline]
    pub fn cell_of(&self, p: &Vec3) -> Option<&[SegmentRef]> {
        let q = (p - self.origin) / self.cell;
        let mut idx = [0usize; 3];
        for k in 0..3 {
            let f = q[k].floor();
            if !(f >= 0.0 && (f as usize) < self.dims[k]) {
                return None;
            }
            idx[k] = f as usize;
        }
        let n = idx[0] + self.dims[0] * (idx[1] + self.dims[1] * idx[2]);
        Some(&self.items[self.start[n] as usize..self.start[n + 1] as usize])
    }
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use crate::geometry::centerline::{Branch, CenterlineGraph};
    use crate::math::Vec3;
    use crate::obstacles::{LumenCheck, ObstacleWall};

    /// A Y (10 mm parent, two 10 mm daughters at ±30°, radius 1 mm tapering to 0.8 mm).
    fn y() -> CenterlineGraph {
        let j = Vec3::new(0.01, 0.0, 0.0);
        let pts: Vec<Vec3> = (0..=20)
            .map(|i| Vec3::new(5e-4 * i as f64, 0.0, 0.0))
            .collect();
        let mut parent = Branch::new(pts, vec![1e-3; 21]);
        parent.children = vec![1, 2];
        let mut branches = vec![parent];
        for s in [1.0, -1.0] {
            let d = Vec3::new(30f64.to_radians().cos(), s * 30f64.to_radians().sin(), 0.0);
            let pts: Vec<Vec3> = (0..=20).map(|i| j + d * (5e-4 * i as f64)).collect();
            let r = (0..=20).map(|i| 1e-3 - 1e-5 * i as f64).collect();
            let mut b = Branch::new(pts, r);
            b.parent = Some(0);
            branches.push(b);
        }
        CenterlineGraph { branches }
    }

    #[test]
    fn the_grid_answers_exactly_as_the_full_scan() {
        // The grid only prunes segments that cannot be nearest (module docs): for every
        // point, inside or not, `check` must equal `check_full` bit for bit.
        let wall = ObstacleWall::tube(y(), 16);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut inside = 0;
        for _ in 0..20_000 {
            let p = Vec3::new(
                rng.random_range(-2e-3..0.022),
                rng.random_range(-8e-3..8e-3),
                rng.random_range(-1.2e-3..1.2e-3),
            );
            let a = wall.check(&p, 0.0);
            assert_eq!(a, wall.check_full(&p, 0.0), "at {p:?}");
            inside += matches!(a, LumenCheck::Inside(_)) as usize;
        }
        // Both classes are exercised.
        assert!(inside > 1000 && inside < 19_000, "{inside}");
    }
}
