//! A route along the centerline graph from one point to another, through the branch tree.

use crate::geometry::centerline::CenterlineIndex;
use crate::math::{MIN_VAL, Real, Vec3};

/// A polyline along the centerline, with the local lumen radius at each point.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Route {
    points: Vec<Vec3>,
    radii: Vec<Real>,
    arc: Vec<Real>,
    cursor: usize,
}

impl Route {
    /// The route from `from` to `to` \[m\]: projected onto the graph, then up the tree to the
    /// common ancestor branch and down to the target's branch.
    pub fn plan(index: &CenterlineIndex, from: &Vec3, to: &Vec3) -> Self {
        let graph = index.graph();
        let (Some(a), Some(b)) = (index.project(from), index.project(to)) else {
            return Self::straight(from, to);
        };
        let ancestors = |mut i: usize| {
            let mut v = vec![i];
            while let Some(p) = graph.branches[i].parent {
                if v.contains(&p) {
                    break;
                }
                v.push(p);
                i = p;
            }
            v
        };
        let up = ancestors(a.branch);
        let down = ancestors(b.branch);
        let lca = up.iter().copied().find(|i| down.contains(i));
        let Some(lca) = lca else {
            return Self::straight(from, to);
        };
        let mut route = Self::default();
        route.push(*from, a.radius);
        // Pieces (branch, s0, s1), traversed in order.
        let mut pieces: Vec<(usize, Real, Real)> = Vec::new();
        if a.branch == lca && b.branch == lca {
            pieces.push((lca, a.s, b.s));
        } else {
            let mut s_start = a.s;
            for &i in up.iter().take_while(|&&i| i != lca) {
                pieces.push((i, s_start, 0.0));
                s_start = graph.branches[graph.branches[i].parent.unwrap_or(i)].length();
            }
            let lca_len = graph.branches[lca].length();
            let entry = if a.branch == lca { a.s } else { lca_len };
            let exit = if b.branch == lca { b.s } else { lca_len };
            pieces.push((lca, entry, exit));
            let chain: Vec<usize> = down.iter().copied().take_while(|&i| i != lca).collect();
            for &i in chain.iter().rev() {
                let end = if i == b.branch {
                    b.s
                } else {
                    graph.branches[i].length()
                };
                pieces.push((i, 0.0, end));
            }
        }
        for (i, s0, s1) in pieces {
            let br = &graph.branches[i];
            let (lo, hi) = (s0.min(s1), s0.max(s1));
            let mut ss: Vec<Real> = vec![s0];
            let inner: Vec<Real> = br
                .arc
                .iter()
                .copied()
                .filter(|&s| s > lo && s < hi)
                .collect();
            if s1 >= s0 {
                ss.extend(inner);
            } else {
                ss.extend(inner.into_iter().rev());
            }
            ss.push(s1);
            for s in ss {
                let (p, _, r) = br.at(s);
                route.push(p, r);
            }
        }
        route.push(*to, b.radius);
        route
    }

    fn straight(from: &Vec3, to: &Vec3) -> Self {
        let mut r = Self::default();
        r.push(*from, Real::INFINITY);
        r.push(*to, Real::INFINITY);
        r
    }

    fn push(&mut self, p: Vec3, radius: Real) {
        if let Some(last) = self.points.last() {
            let d = (p - last).norm();
            if d < 1e-9 {
                return;
            }
            let s = self.arc.last().copied().unwrap_or(0.0) + d;
            self.arc.push(s);
        } else {
            self.arc.push(0.0);
        }
        self.points.push(p);
        self.radii.push(radius);
    }

    /// Total length \[m\].
    pub fn length(&self) -> Real {
        self.arc.last().copied().unwrap_or(0.0)
    }

    /// Arc length of the closest route point to `p`, searching forward from the last one
    /// (the route is followed, not jumped along).
    pub fn locate(&mut self, p: &Vec3) -> (Real, Real) {
        let n = self.points.len();
        if n < 2 {
            return (0.0, Real::INFINITY);
        }
        let lo = self.cursor.saturating_sub(2);
        let hi = (self.cursor + 64).min(n - 1);
        let mut best = (Real::INFINITY, 0.0, lo);
        for i in lo..hi {
            let a = self.points[i];
            let seg = self.points[i + 1] - a;
            let len2 = seg.norm_squared().max(MIN_VAL);
            let u = ((p - a).dot(&seg) / len2).clamp(0.0, 1.0);
            let d = (p - (a + seg * u)).norm();
            if d < best.0 {
                best = (d, self.arc[i] + u * len2.sqrt(), i);
            }
        }
        self.cursor = best.2;
        (best.1, self.radii[best.2])
    }

    /// The route point at arc length `s` \[m\] (clamped).
    pub fn at(&self, s: Real) -> Vec3 {
        let n = self.points.len();
        if n == 0 {
            return Vec3::zeros();
        }
        if s <= 0.0 || n == 1 {
            return self.points[0];
        }
        let i = self.arc.partition_point(|&a| a <= s);
        if i >= n {
            return self.points[n - 1];
        }
        let (a, b) = (self.points[i - 1], self.points[i]);
        let u = (s - self.arc[i - 1]) / (self.arc[i] - self.arc[i - 1]).max(MIN_VAL);
        a + (b - a) * u
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::centerline::{Branch, CenterlineGraph};

    /// A Y: parent along +x to (1, 0, 0), daughters up and down in y.
    fn y_graph() -> CenterlineIndex {
        let mut p = Branch::new(vec![Vec3::zeros(), Vec3::x()], vec![0.1, 0.1]);
        let mut d1 = Branch::new(vec![Vec3::x(), Vec3::new(2.0, 1.0, 0.0)], vec![0.08, 0.08]);
        let mut d2 = Branch::new(vec![Vec3::x(), Vec3::new(2.0, -1.0, 0.0)], vec![0.08, 0.08]);
        p.children = vec![1, 2];
        d1.parent = Some(0);
        d2.parent = Some(0);
        CenterlineIndex::new(CenterlineGraph {
            branches: vec![p, d1, d2],
        })
    }

    #[test]
    fn route_between_daughters_passes_the_junction() {
        let g = y_graph();
        let from = Vec3::new(1.5, 0.5, 0.0);
        let to = Vec3::new(1.5, -0.5, 0.0);
        let r = Route::plan(&g, &from, &to);
        // Down d1 to the junction, then out along d2: 2·√0.5 long.
        assert!(
            (r.length() - 2.0 * 0.5f64.sqrt()).abs() < 1e-12,
            "{}",
            r.length()
        );
        assert!((r.at(0.5f64.sqrt()) - Vec3::x()).norm() < 1e-12);
    }

    #[test]
    fn route_from_parent_into_a_daughter() {
        let g = y_graph();
        let r = Route::plan(&g, &Vec3::new(0.2, 0.0, 0.0), &Vec3::new(2.0, -1.0, 0.0));
        assert!((r.length() - (0.8 + 2f64.sqrt())).abs() < 1e-12);
    }
}
