//! `CenterlineIndex`: the one nearest-point index of a centerline graph — exact, and a few
//! segment tests per query. The flow network, the obstacles' lumen check and spawning, the
//! observation and every other per-step "closest centerline point" use it.
//!
//! Each branch is cut into nearly straight chunks with certified distance bounds
//! ([`AxialChunks`]); a branch's nearest segment is the (distance, index)-lexicographic first
//! minimum over its segments, bit for bit what a scan of every segment finds, and a branch
//! whose lower bound exceeds the best distance is skipped. A [`SegmentGrid`] built by
//! [`CenterlineIndex::grid`] narrows a query further to a cell's candidate segments.
//!
//! Distances are computed in one form everywhere: for segment i from P_i along the unit
//! direction d_i of length L_i, the point p has axial coordinate a = (p − P_i)·d_i, foot
//! parameter x = clamp(a, 0, L_i) and squared distance |p − P_i − d_i x|².

use crate::geometry::centerline::{
    AxialChunks, CenterlineGraph, CenterlineProjection, SegmentGrid,
};
use crate::math::{MIN_VAL, Real, Vec3};

/// Chunk straightness, as a fraction of the branch's smallest radius \[-\]: a bound excludes
/// a neighbouring segment unless the point's foot is within about √(2 R ε) of their joint.
const CHUNK_DEVIATION: Real = 0.01;

/// The nearest point of one segment to a query point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SegmentHit {
    /// Branch index.
    pub branch: usize,
    /// Segment index in the branch (points `segment`, `segment + 1`).
    pub segment: usize,
    /// Squared distance from the query point to the segment \[m²\].
    pub d2: Real,
    /// Foot parameter along the segment, clamped to \[0, L\] \[m\].
    pub x: Real,
    /// Axial coordinate of the query point along the segment's line (unclamped) \[m\].
    pub along: Real,
}

impl SegmentHit {
    /// Distance from the query point to the segment \[m\].
    #[inline]
    pub fn distance(&self) -> Real {
        self.d2.sqrt()
    }
}

/// One branch's precomputed segment data.
#[derive(Clone, Debug, PartialEq)]
struct Line {
    /// Unit direction of each segment (zero for a zero-length segment).
    dirs: Vec<Vec3>,
    /// Length of each segment \[m\].
    lens: Vec<Real>,
    /// Chunk bounds.
    axial: AxialChunks,
    /// Smallest and largest radius \[m\].
    r_min: Real,
    r_max: Real,
}

/// A centerline graph and its nearest-point search structures.
#[derive(Clone, Debug, PartialEq)]
pub struct CenterlineIndex {
    graph: CenterlineGraph,
    lines: Vec<Line>,
}

impl CenterlineIndex {
    /// Indexes `graph` (any graph: a branch with fewer than two points is never nearest).
    pub fn new(graph: CenterlineGraph) -> Self {
        let lines = graph
            .branches
            .iter()
            .map(|br| {
                let (mut dirs, mut lens) = (Vec::new(), Vec::new());
                for w in br.points.windows(2) {
                    let seg = w[1] - w[0];
                    let len = seg.norm();
                    dirs.push(if len > 0.0 { seg / len } else { Vec3::zeros() });
                    lens.push(len);
                }
                let r_min = br.radii.iter().cloned().fold(Real::INFINITY, Real::min);
                Line {
                    axial: AxialChunks::new(&br.points, CHUNK_DEVIATION * r_min),
                    dirs,
                    lens,
                    r_min,
                    r_max: br.radii.iter().cloned().fold(0.0, Real::max),
                }
            })
            .collect();
        Self { graph, lines }
    }

    /// The indexed graph.
    #[inline]
    pub fn graph(&self) -> &CenterlineGraph {
        &self.graph
    }

    /// Number of branches.
    #[inline]
    pub fn branches(&self) -> usize {
        self.lines.len()
    }

    /// Smallest and largest radius of branch `b` \[m\].
    #[inline]
    pub fn radius_range(&self, b: usize) -> (Real, Real) {
        (self.lines[b].r_min, self.lines[b].r_max)
    }

    /// Point `i` of branch `b` \[m\].
    #[inline(always)]
    pub fn point(&self, b: usize, i: usize) -> Vec3 {
        self.graph.branches[b].points[i]
    }

    /// Unit direction \[-\] and length \[m\] of segment `i` of branch `b`.
    #[inline(always)]
    pub fn segment(&self, b: usize, i: usize) -> (Vec3, Real) {
        let l = &self.lines[b];
        (l.dirs[i], l.lens[i])
    }

    /// The nearest point of segment `i` of branch `b` to `p`.
    #[inline(always)]
    pub fn foot(&self, b: usize, i: usize, p: &Vec3) -> SegmentHit {
        let l = &self.lines[b];
        let d = p - self.graph.branches[b].points[i];
        let along = d.dot(&l.dirs[i]);
        let x = along.clamp(0.0, l.lens[i]);
        SegmentHit {
            branch: b,
            segment: i,
            d2: (d - l.dirs[i] * x).norm_squared(),
            x,
            along,
        }
    }

    /// The nearest segment of branch `b` to `p`: the first nearest by index, as a scan of
    /// every segment finds it (bit for bit), testing only the segments the chunk bounds cannot
    /// exclude. `None` for a branch with fewer than two points.
    #[inline(always)]
    pub fn nearest_on(&self, b: usize, p: &Vec3) -> Option<SegmentHit> {
        let mut best: Option<SegmentHit> = None;
        self.lines[b].axial.search(p, |i| {
            let h = self.foot(b, i, p);
            // (distance, index)-lexicographic: the segments come in the search's order.
            if best.is_none_or(|m| h.d2 < m.d2 || (h.d2 == m.d2 && i < m.segment)) {
                best = Some(h);
            }
            best.map_or(Real::INFINITY, |m| m.d2)
        });
        best
    }

    /// [`CenterlineIndex::nearest_on`] when only the segments `lo..=hi` can be the nearest
    /// (the list of a cell of the segment grid): the same hit, bit for bit.
    #[inline(always)]
    pub fn nearest_on_range(&self, b: usize, p: &Vec3, lo: usize, hi: usize) -> SegmentHit {
        let mut best = self.foot(b, lo, p);
        for i in lo + 1..=hi {
            let h = self.foot(b, i, p);
            if h.d2 < best.d2 {
                best = h;
            }
        }
        best
    }

    /// [`CenterlineIndex::nearest_on`] by a scan of every segment (the definition).
    pub fn nearest_on_scan(&self, b: usize, p: &Vec3) -> Option<SegmentHit> {
        let n = self.lines[b].lens.len();
        (n > 0).then(|| self.nearest_on_range(b, p, 0, n - 1))
    }

    /// A certified lower bound on the distance from `p` to branch `b` \[m\].
    #[inline]
    pub fn lower_bound(&self, b: usize, p: &Vec3) -> Real {
        if self.lines[b].axial.is_empty() {
            return Real::INFINITY;
        }
        self.lines[b].axial.lower_bound(p)
    }

    /// The nearest segment of the whole graph to `p`: the nearest branch's nearest segment,
    /// the lowest branch index among equals (a branch whose lower bound exceeds the best
    /// distance is not searched). `None` for a graph without segments.
    #[inline]
    pub fn nearest(&self, p: &Vec3) -> Option<SegmentHit> {
        let mut best: Option<SegmentHit> = None;
        for b in 0..self.lines.len() {
            if best.is_some_and(|m| self.lower_bound(b, p) > m.distance()) {
                continue;
            }
            if let Some(h) = self.nearest_on(b, p)
                && best.is_none_or(|m| h.d2 < m.d2)
            {
                best = Some(h);
            }
        }
        best
    }

    /// The centerline point, tangent and radius of a hit.
    #[inline]
    pub fn projection(&self, h: &SegmentHit, p: &Vec3) -> CenterlineProjection {
        let br = &self.graph.branches[h.branch];
        let (dir, len) = self.segment(h.branch, h.segment);
        let i = h.segment;
        let u = h.x / len.max(MIN_VAL);
        let point = br.points[i] + dir * h.x;
        CenterlineProjection {
            branch: h.branch,
            s: br.arc[i] + h.x,
            point,
            tangent: dir,
            radius: br.radii[i] + (br.radii[i + 1] - br.radii[i]) * u,
            offset: p - point,
            distance: h.distance(),
        }
    }

    /// The closest centerline point to `p` ([`CenterlineIndex::nearest`] as a projection).
    #[inline]
    pub fn project(&self, p: &Vec3) -> Option<CenterlineProjection> {
        self.nearest(p).map(|h| self.projection(&h, p))
    }

    /// A grid over the index whose cells list, per branch, the candidate segments, leaving
    /// out branches that cannot come within `reach[b]` \[m\] of the nearest; it covers every
    /// point within `pad` \[m\] of a centerline with cells of edge `cell` \[m\] (larger when
    /// more than `max_cells` would be needed); cells with more than `max_branches` listed
    /// branches get no list (see [`SegmentGrid`]).
    pub(crate) fn grid(
        &self,
        reach: &[Real],
        pad: Real,
        cell: Real,
        max_cells: usize,
        max_branches: usize,
    ) -> Option<SegmentGrid> {
        let lines: Vec<(&[Vec3], &AxialChunks)> = self
            .graph
            .branches
            .iter()
            .zip(&self.lines)
            .map(|(br, l)| (br.points.as_slice(), &l.axial))
            .collect();
        SegmentGrid::new(&lines, reach, pad, cell, max_cells, max_branches)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::centerline::Branch;
    use rand::{Rng, SeedableRng};

    /// The index's nearest point equals the brute-force projection of the graph (the
    /// definition) on a helix with a child branch, at random points around it.
    #[test]
    fn nearest_equals_the_graph_scan() {
        let pts: Vec<Vec3> = (0..200)
            .map(|i| {
                let t = i as Real * 0.05;
                Vec3::new(t.cos() * 0.01, t.sin() * 0.01, t * 0.002)
            })
            .collect();
        let end = pts[pts.len() - 1];
        let a = Branch::new(pts, vec![1.5e-3; 200]);
        let mut b = Branch::new(vec![end, end + Vec3::new(0.01, 0.0, 0.0)], vec![1e-3, 1e-3]);
        b.parent = Some(0);
        let g = CenterlineGraph::from_branches(vec![a, b]);
        let index = CenterlineIndex::new(g.clone());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for _ in 0..5000 {
            let p = Vec3::new(
                rng.random_range(-0.015..0.025),
                rng.random_range(-0.015..0.015),
                rng.random_range(-0.005..0.025),
            );
            let (fast, slow) = (index.project(&p).unwrap(), g.project(&p).unwrap());
            assert!((fast.distance - slow.distance).abs() < 1e-15, "{p:?}");
            assert_eq!(fast.branch, slow.branch);
            assert!((fast.point - slow.point).norm() < 1e-12);
            for b in 0..2 {
                assert_eq!(index.nearest_on(b, &p), index.nearest_on_scan(b, &p));
                assert!(index.lower_bound(b, &p) <= index.nearest_on(b, &p).unwrap().distance());
            }
        }
    }
}
