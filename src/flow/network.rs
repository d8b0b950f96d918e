//! The flow network: each centerline branch with its share of the inlet flow and the
//! per-point tables the field is evaluated from; the nearest points come from the anatomy's
//! [`CenterlineIndex`].

use crate::error::SpecError;
use crate::geometry::centerline::{CenterlineIndex, SegmentHit};
use crate::math::{MIN_VAL, Vec3};
use crate::spec::Split;

/// One branch as the flow field sees it: smoothed tangents, radii and taper per point, and its
/// flow share (the segments themselves are the index's).
#[derive(Clone, Debug, PartialEq)]
pub struct FlowBranch {
    /// Unit tangent at each point (mean of the adjacent segments' directions).
    tangents: Vec<Vec3>,
    /// Lumen radius at each point \[m\].
    radii: Vec<f64>,
    /// Taper dR/ds at each point \[-\] (mean of the adjacent segments', like `tangents`).
    slopes: Vec<f64>,
    /// Share of the inlet flow rate carried by this branch \[-\].
    pub fraction: f64,
    /// `fraction · R_in²` \[m²\]: the local mean speed is w(t) · scale / R(s)².
    pub scale: f64,
}

/// Where a point projects on one branch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BranchHit {
    /// Branch index.
    pub branch: usize,
    /// Distance from the point to the closest centerline point \[m\].
    pub distance: f64,
    /// Radial offset ρ from the centerline, perpendicular to the segment \[m\].
    pub rho: f64,
    /// Local lumen radius R(s) \[m\].
    pub radius: f64,
    /// Smoothed unit tangent (downstream).
    pub tangent: Vec3,
    /// The radial velocity per unit axial speed, (w/R) dR/ds \[-\], w the radial offset
    /// vector: streamlines keep r/R constant in a tapering branch (zero where R is constant).
    pub radial: Vec3,
}

impl FlowBranch {
    /// The flow quantities at the index's nearest point `h` of this branch to `p`.
    #[inline(always)]
    pub fn hit(&self, index: &CenterlineIndex, p: &Vec3, h: &SegmentHit) -> BranchHit {
        let (i, x) = (h.segment, h.x);
        let (dir, len) = index.segment(h.branch, i);
        let u = x / len.max(MIN_VAL);
        let e = p - index.point(h.branch, i) - dir * x;
        let axial = e.dot(&dir);
        let rho = (e.norm_squared() - axial * axial).max(0.0).sqrt();
        let (t0, t1) = (self.tangents[i], self.tangents[i + 1]);
        let tangent = if t0 == t1 {
            t0 // a straight stretch: no blending of tangents, no normalisation
        } else {
            let t = t0 * (1.0 - u) + t1 * u;
            t / t.norm().max(MIN_VAL)
        };
        let radius = self.radii[i] + (self.radii[i + 1] - self.radii[i]) * u;
        let (s0, s1) = (self.slopes[i], self.slopes[i + 1]);
        let slope = if s0 == s1 { s0 } else { s0 + (s1 - s0) * u };
        let radial = if slope == 0.0 {
            Vec3::zeros()
        } else {
            (e - dir * axial) * (slope / radius)
        };
        BranchHit {
            branch: h.branch,
            distance: h.d2.sqrt(),
            rho,
            radius,
            tangent,
            radial,
        }
    }

    /// Smallest and largest radius on the branch \[m\].
    pub fn radius_range(&self) -> (f64, f64) {
        self.radii
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(a, b), &r| (a.min(r), b.max(r)))
    }
}

/// The arc-length-weighted mean radius of branch `b` \[m\] (Murray's law uses it).
fn mean_radius(index: &CenterlineIndex, b: usize) -> f64 {
    let br = &index.graph().branches[b];
    let n = br.points.len();
    let lens: Vec<f64> = (0..n - 1).map(|i| index.segment(b, i).1).collect();
    let len: f64 = lens.iter().sum();
    let integral: f64 = (0..n - 1)
        .map(|i| 0.5 * (br.radii[i] + br.radii[i + 1]) * lens[i])
        .sum();
    integral / len.max(MIN_VAL)
}

/// Whether branch `b` of `index` is one straight line of constant radius (then its flow is
/// the same everywhere along it).
pub fn is_straight_uniform(index: &CenterlineIndex, b: usize) -> bool {
    let n = index.graph().branches[b].points.len();
    let d0 = index.segment(b, 0).0;
    let (rmin, rmax) = index.radius_range(b);
    (0..n - 1).all(|i| index.segment(b, i).0.dot(&d0) > 1.0 - 1e-12) && rmax - rmin <= 1e-12 * rmax
}

/// Unit direction from the first to the last point of branch `b`.
pub fn chord_direction(index: &CenterlineIndex, b: usize) -> Vec3 {
    let pts = &index.graph().branches[b].points;
    let d = pts[pts.len() - 1] - pts[0];
    d / d.norm().max(MIN_VAL)
}

/// Checks the centerline and builds the flow branches with their flow fractions.
pub fn build(index: &CenterlineIndex, split: &Split) -> Result<Vec<FlowBranch>, SpecError> {
    let graph = index.graph();
    let bad = |what: String| SpecError::invalid("anatomy.centerline", "(graph)", &what);
    let nb = graph.branches.len();
    let mut out = Vec::with_capacity(nb);
    for (b, br) in graph.branches.iter().enumerate() {
        let n = br.points.len();
        if n < 2 || br.radii.len() != n {
            return Err(bad(format!(
                "branch {b} needs >= 2 points and one radius per point"
            )));
        }
        if let Some(r) = br.radii.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
            return Err(bad(format!("branch {b} has radius {r}: must be > 0")));
        }
        let mut dirs = Vec::with_capacity(n - 1);
        let mut lens = Vec::with_capacity(n - 1);
        for i in 0..n - 1 {
            let seg = br.points[i + 1] - br.points[i];
            let len = seg.norm();
            if !(len > MIN_VAL && len.is_finite()) {
                return Err(bad(format!(
                    "branch {b} has a zero-length segment at point {i}"
                )));
            }
            dirs.push(seg / len);
            lens.push(len);
        }
        let mut tangents = Vec::with_capacity(n);
        tangents.push(dirs[0]);
        for i in 1..n - 1 {
            let t = dirs[i - 1] + dirs[i];
            tangents.push(if t.norm() > 1e-9 {
                t.normalize()
            } else {
                dirs[i]
            });
        }
        tangents.push(dirs[n - 2]);
        let seg_slope = |i: usize| (br.radii[i + 1] - br.radii[i]) / lens[i];
        let slopes = (0..n)
            .map(|i| match i {
                0 => seg_slope(0),
                i if i == n - 1 => seg_slope(n - 2),
                i => 0.5 * (seg_slope(i - 1) + seg_slope(i)),
            })
            .collect();
        out.push(FlowBranch {
            tangents,
            slopes,
            radii: br.radii.clone(),
            fraction: f64::NAN,
            scale: 0.0,
        });
    }
    // Each branch's parent: its `parent` link, or the branch listing it among `children`
    // (either suffices; where both are given they must agree).
    let mut parent: Vec<Option<usize>> = graph.branches.iter().map(|br| br.parent).collect();
    for (b, br) in graph.branches.iter().enumerate() {
        if let Some(&c) = br.children.iter().find(|&&c| c >= nb) {
            return Err(bad(format!("branch {b} lists an invalid child {c}")));
        }
        for &c in &br.children {
            match parent[c] {
                None => parent[c] = Some(b),
                Some(p) if p == b => {}
                Some(p) => {
                    return Err(bad(format!(
                        "branch {c} has parent {p} but is listed as a child of {b}"
                    )));
                }
            }
        }
    }
    if parent[0].is_some() {
        return Err(bad("branch 0 (the inlet) must have no parent".into()));
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); nb];
    for (b, p) in parent.iter().enumerate().skip(1) {
        match p {
            Some(p) if *p < nb && *p != b => children[*p].push(b),
            _ => {
                return Err(bad(format!(
                    "branch {b} has no valid parent: only branch 0 may be an inlet"
                )));
            }
        }
    }
    // Pre-order from the inlet; every branch must be reached exactly once (a tree).
    let mut order = Vec::with_capacity(nb);
    let mut stack = vec![0usize];
    while let Some(b) = stack.pop() {
        if order.contains(&b) {
            return Err(bad(format!(
                "branch {b} is reached twice: the graph is not a tree"
            )));
        }
        order.push(b);
        stack.extend(children[b].iter().rev());
    }
    if order.len() != nb {
        return Err(bad("some branches are not connected to the inlet".into()));
    }
    let outlets: Vec<usize> = (0..nb).filter(|&b| children[b].is_empty()).collect();
    match split {
        Split::Rule(_) => {
            // Murray (1926): Q ∝ R³ among the daughters of each junction.
            out[0].fraction = 1.0;
            for &b in &order {
                let total: f64 = children[b]
                    .iter()
                    .map(|&c| mean_radius(index, c).powi(3))
                    .sum();
                let parent = out[b].fraction;
                for &c in &children[b] {
                    out[c].fraction = parent * mean_radius(index, c).powi(3) / total;
                }
            }
        }
        Split::Fractions(f) => {
            if f.len() != outlets.len() {
                return Err(SpecError::invalid(
                    "flow.split",
                    format!("{f:?}"),
                    &format!(
                        "needs one fraction per outlet branch; this anatomy has {} (branches \
                         {outlets:?})",
                        outlets.len()
                    ),
                ));
            }
            for (&b, &v) in outlets.iter().zip(f) {
                out[b].fraction = v;
            }
            for &b in order.iter().rev() {
                if !children[b].is_empty() {
                    out[b].fraction = children[b].iter().map(|&c| out[c].fraction).sum();
                }
            }
        }
    }
    let r_in = out[0].radii[0];
    for br in &mut out {
        br.scale = br.fraction * r_in * r_in;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::centerline::{Branch, CenterlineGraph};
    use crate::spec::SplitRule;

    /// Inlet 0 → {1, 2}, 1 → {3, 4}: a two-level tree, linked by `children` lists only.
    fn tree() -> CenterlineGraph {
        let seg = |a: [f64; 3], b: [f64; 3], r: f64| {
            Branch::new(vec![Vec3::from(a), Vec3::from(b)], vec![r, r])
        };
        let mut g = CenterlineGraph {
            branches: vec![
                seg([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 1.0),
                seg([1.0, 0.0, 0.0], [2.0, 1.0, 0.0], 0.8),
                seg([1.0, 0.0, 0.0], [2.0, -1.0, 0.0], 0.6),
                seg([2.0, 1.0, 0.0], [3.0, 2.0, 0.0], 0.5),
                seg([2.0, 1.0, 0.0], [3.0, 0.5, 0.0], 0.4),
            ],
        };
        g.branches[0].children = vec![1, 2];
        g.branches[1].children = vec![3, 4];
        g
    }

    #[test]
    fn murray_shares_are_r_cubed_and_conserved() {
        // Murray (1926): share ∝ R³ among siblings; f_parent = Σ f_children at each junction.
        let b = build(
            &CenterlineIndex::new(tree()),
            &Split::Rule(SplitRule::Murray),
        )
        .unwrap();
        let f1 = 0.512 / (0.512 + 0.216);
        assert!((b[1].fraction - f1).abs() < 1e-15);
        assert!((b[3].fraction - f1 * 0.125 / (0.125 + 0.064)).abs() < 1e-15);
        assert!((b[0].fraction - b[1].fraction - b[2].fraction).abs() < 1e-15);
        assert!((b[1].fraction - b[3].fraction - b[4].fraction).abs() < 1e-15);
    }

    #[test]
    fn outlet_fractions_fill_the_tree() {
        // Outlets are branches 2, 3, 4 (no children), in branch order.
        let b = build(
            &CenterlineIndex::new(tree()),
            &Split::Fractions(vec![0.5, 0.2, 0.3]),
        )
        .unwrap();
        assert!((b[1].fraction - 0.5).abs() < 1e-15 && (b[2].fraction - 0.5).abs() < 1e-15);
        assert!((b[0].fraction - 1.0).abs() < 1e-15);
    }

    #[test]
    fn malformed_graphs_are_refused() {
        let mut g = tree();
        g.branches[3].parent = Some(2); // contradicts branch 1's children list
        assert!(build(&CenterlineIndex::new(g), &Split::default()).is_err());
        let mut g = tree();
        g.branches[1].children.clear(); // 3 and 4 now have no parent
        assert!(build(&CenterlineIndex::new(g), &Split::default()).is_err());
        let mut g = tree();
        g.branches[2].radii[1] = 0.0;
        assert!(build(&CenterlineIndex::new(g), &Split::default()).is_err());
    }

    #[test]
    fn projection_drops_the_axial_part_past_an_end() {
        // A point 0.3 beyond the end of a unit segment, 0.2 off its axis: distance √0.13,
        // radial offset 0.2.
        let index = CenterlineIndex::new(tree());
        let b = build(&index, &Split::default()).unwrap();
        let p = Vec3::new(1.3, 0.0, 0.2);
        let h = b[0].hit(&index, &p, &index.nearest_on(0, &p).unwrap());
        assert!((h.distance - 0.13f64.sqrt()).abs() < 1e-15 && (h.rho - 0.2).abs() < 1e-15);
    }
}
