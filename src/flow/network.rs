//! The flow network: each centerline branch with its share of the inlet flow, and the
//! per-branch projection the field is evaluated from.

use crate::error::SpecError;
use crate::flow::spec::Split;
use crate::geometry::centerline::{AxialChunks, CenterlineGraph};
use crate::math::{MIN_VAL, Vec3};

/// One branch as the flow field sees it (precomputed segment data, smoothed tangents).
#[derive(Clone, Debug, PartialEq)]
pub struct FlowBranch {
    /// Polyline points \[m\].
    points: Vec<Vec3>,
    /// Unit direction of each segment.
    dirs: Vec<Vec3>,
    /// Length of each segment \[m\].
    lens: Vec<f64>,
    /// Unit tangent at each point (mean of the adjacent segments' directions).
    tangents: Vec<Vec3>,
    /// Lumen radius at each point \[m\].
    radii: Vec<f64>,
    /// Taper dR/ds at each point \[-\] (mean of the adjacent segments', like `tangents`).
    slopes: Vec<f64>,
    /// Nearly straight runs of segments with certified distance bounds
    /// ([`AxialChunks`]): a projection tests only the segments that can be nearest.
    axial: AxialChunks,
    /// Largest radius \[m\].
    r_max: f64,
    /// Share of the inlet flow rate carried by this branch \[-\].
    pub fraction: f64,
    /// `fraction · R_in²` \[m²\]: the local mean speed is w(t) · scale / R(s)².
    pub scale: f64,
}

/// Chunk straightness, as a fraction of the branch's smallest radius \[-\]: a bound excludes
/// a neighbouring segment unless the point's foot is within about √(2 R ε) of their joint.
const CHUNK_DEVIATION: f64 = 0.01;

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
    /// Closest point of this branch to `p`: the first nearest segment by index, as a scan of
    /// every segment would find it (bit for bit), testing only the segments the chunk bounds
    /// cannot exclude.
    #[inline(always)]
    pub fn project(&self, p: &Vec3, branch: usize) -> BranchHit {
        let mut best = (f64::INFINITY, 0usize, 0.0);
        self.axial.search(p, |i| {
            let (d2, x) = self.foot(p, i);
            // (distance, index)-lexicographic: the segments come in the search's order.
            if d2 < best.0 || (d2 == best.0 && i < best.1) {
                best = (d2, i, x);
            }
            best.0
        });
        self.hit(p, branch, best)
    }

    /// [`FlowBranch::project`] when only the segments `lo..=hi` can be the nearest (a
    /// [`crate::geometry::centerline::SegmentGrid`] cell's list): the same hit, bit for bit.
    #[inline(always)]
    pub fn project_range(&self, p: &Vec3, branch: usize, lo: usize, hi: usize) -> BranchHit {
        let mut best = (f64::INFINITY, 0usize, 0.0);
        for i in lo..=hi {
            let (d2, x) = self.foot(p, i);
            if d2 < best.0 {
                best = (d2, i, x);
            }
        }
        self.hit(p, branch, best)
    }

    /// Squared distance from `p` to segment `i` \[m²\] and its foot parameter \[m\].
    #[inline(always)]
    fn foot(&self, p: &Vec3, i: usize) -> (f64, f64) {
        let d = p - self.points[i];
        let x = d.dot(&self.dirs[i]).clamp(0.0, self.lens[i]);
        ((d - self.dirs[i] * x).norm_squared(), x)
    }

    /// The polyline points \[m\] and their chunks (to build a grid over the branches).
    pub(crate) fn polyline(&self) -> (&[Vec3], &AxialChunks) {
        (&self.points, &self.axial)
    }

    /// Smallest radius of the branch \[m\].
    pub(crate) fn min_radius(&self) -> f64 {
        self.radius_range().0
    }

    /// A certified lower bound on the distance from `p` to this branch \[m\].
    #[inline]
    pub(crate) fn lower_bound(&self, p: &Vec3) -> f64 {
        self.axial.lower_bound(p)
    }

    /// Largest radius of the branch \[m\].
    pub(crate) fn max_radius(&self) -> f64 {
        self.r_max
    }

    /// [`FlowBranch::project`] by a scan of every segment (the definition).
    #[cfg(test)]
    fn project_scan(&self, p: &Vec3, branch: usize) -> BranchHit {
        self.project_range(p, branch, 0, self.lens.len() - 1)
    }

    /// The hit of segment `i` at foot parameter `x` \[m\], `d2` \[m²\] away.
    #[inline(always)]
    fn hit(&self, p: &Vec3, branch: usize, best: (f64, usize, f64)) -> BranchHit {
        let (d2, i, x) = best;
        let u = x / self.lens[i].max(MIN_VAL);
        let e = p - self.points[i] - self.dirs[i] * x;
        let axial = e.dot(&self.dirs[i]);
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
            (e - self.dirs[i] * axial) * (slope / radius)
        };
        BranchHit {
            branch,
            distance: d2.sqrt(),
            rho,
            radius,
            tangent,
            radial,
        }
    }

    /// The arc-length-weighted mean radius \[m\] (Murray's law uses it).
    pub fn mean_radius(&self) -> f64 {
        let len: f64 = self.lens.iter().sum();
        let integral: f64 = (0..self.lens.len())
            .map(|i| 0.5 * (self.radii[i] + self.radii[i + 1]) * self.lens[i])
            .sum();
        integral / len.max(MIN_VAL)
    }

    /// Smallest and largest radius on the branch \[m\].
    pub fn radius_range(&self) -> (f64, f64) {
        self.radii
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(a, b), &r| (a.min(r), b.max(r)))
    }

    /// Whether the branch is one straight line of constant radius (then its flow is the
    /// same everywhere along it).
    pub fn is_straight_uniform(&self) -> bool {
        let d0 = self.dirs[0];
        let (rmin, rmax) = self.radius_range();
        self.dirs.iter().all(|d| d.dot(&d0) > 1.0 - 1e-12) && rmax - rmin <= 1e-12 * rmax
    }

    /// Unit direction from the first to the last point.
    pub fn chord_direction(&self) -> Vec3 {
        let d = self.points[self.points.len() - 1] - self.points[0];
        d / d.norm().max(MIN_VAL)
    }
}

/// Checks the centerline and builds the flow branches with their flow fractions.
pub fn build(graph: &CenterlineGraph, split: &Split) -> Result<Vec<FlowBranch>, SpecError> {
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
        let r_min = br.radii.iter().cloned().fold(f64::INFINITY, f64::min);
        let seg_slope = |i: usize| (br.radii[i + 1] - br.radii[i]) / lens[i];
        let slopes = (0..n)
            .map(|i| match i {
                0 => seg_slope(0),
                i if i == n - 1 => seg_slope(n - 2),
                i => 0.5 * (seg_slope(i - 1) + seg_slope(i)),
            })
            .collect();
        out.push(FlowBranch {
            axial: AxialChunks::new(&br.points, CHUNK_DEVIATION * r_min),
            r_max: br.radii.iter().cloned().fold(0.0, f64::max),
            points: br.points.clone(),
            dirs,
            lens,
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
                    .map(|&c| out[c].mean_radius().powi(3))
                    .sum();
                let parent = out[b].fraction;
                for &c in &children[b] {
                    out[c].fraction = parent * out[c].mean_radius().powi(3) / total;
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
    use crate::flow::spec::SplitRule;
    use crate::geometry::centerline::Branch;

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
        let b = build(&tree(), &Split::Rule(SplitRule::Murray)).unwrap();
        let f1 = 0.512 / (0.512 + 0.216);
        assert!((b[1].fraction - f1).abs() < 1e-15);
        assert!((b[3].fraction - f1 * 0.125 / (0.125 + 0.064)).abs() < 1e-15);
        assert!((b[0].fraction - b[1].fraction - b[2].fraction).abs() < 1e-15);
        assert!((b[1].fraction - b[3].fraction - b[4].fraction).abs() < 1e-15);
    }

    #[test]
    fn outlet_fractions_fill_the_tree() {
        // Outlets are branches 2, 3, 4 (no children), in branch order.
        let b = build(&tree(), &Split::Fractions(vec![0.5, 0.2, 0.3])).unwrap();
        assert!((b[1].fraction - 0.5).abs() < 1e-15 && (b[2].fraction - 0.5).abs() < 1e-15);
        assert!((b[0].fraction - 1.0).abs() < 1e-15);
    }

    #[test]
    fn malformed_graphs_are_refused() {
        let mut g = tree();
        g.branches[3].parent = Some(2); // contradicts branch 1's children list
        assert!(build(&g, &Split::default()).is_err());
        let mut g = tree();
        g.branches[1].children.clear(); // 3 and 4 now have no parent
        assert!(build(&g, &Split::default()).is_err());
        let mut g = tree();
        g.branches[2].radii[1] = 0.0;
        assert!(build(&g, &Split::default()).is_err());
    }

    /// The bounded projection equals the plain scan of every segment (the definition of the
    /// nearest point) in every output bit, on a wavy 200-segment branch, a straight one and
    /// the shipped bifurcation's centerline, at random points around them and on vertices.
    #[test]
    fn bounded_projection_equals_the_full_scan() {
        use rand::{Rng, SeedableRng};
        let n = 201;
        let wavy: Vec<Vec3> = (0..n)
            .map(|i| {
                let s = i as f64 * 1e-3;
                Vec3::new(s, 2e-3 * (s * 40.0).sin(), 1e-3 * (s * 25.0).cos())
            })
            .collect();
        let straight: Vec<Vec3> = (0..48)
            .map(|i| Vec3::new(2.5e-4 * i as f64, 0.0, 0.0))
            .collect();
        let mut graphs = vec![
            CenterlineGraph {
                branches: vec![Branch::new(wavy, vec![1e-3; n])],
            },
            CenterlineGraph {
                branches: vec![Branch::new(straight, vec![1.5e-3; 48])],
            },
        ];
        let file = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/meshes/bifurcation.centerline.json"
        );
        graphs.push(
            crate::geometry::centerline::read_centerline_json(std::path::Path::new(file)).unwrap(),
        );
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for g in &graphs {
            let b = build(g, &Split::default()).unwrap();
            for (k, br) in b.iter().enumerate() {
                let r = br.max_radius();
                for t in 0..4000 {
                    let v = br.points[rng.random_range(0..br.points.len())];
                    let p = if t % 50 == 0 {
                        v
                    } else {
                        let w = if t % 2 == 0 { 1.2 * r } else { 10.0 * r };
                        v + Vec3::new(
                            rng.random_range(-w..w),
                            rng.random_range(-w..w),
                            rng.random_range(-w..w),
                        )
                    };
                    let (h, full) = (br.project(&p, k), br.project_scan(&p, k));
                    assert_eq!(h, full, "{p:?}");
                    assert!(br.lower_bound(&p) <= h.distance);
                }
            }
        }
    }

    #[test]
    fn projection_drops_the_axial_part_past_an_end() {
        // A point 0.3 beyond the end of a unit segment, 0.2 off its axis: distance √0.13,
        // radial offset 0.2.
        let b = build(&tree(), &Split::default()).unwrap();
        let h = b[0].project(&Vec3::new(1.3, 0.0, 0.2), 0);
        assert!((h.distance - 0.13f64.sqrt()).abs() < 1e-15 && (h.rho - 0.2).abs() < 1e-15);
    }
}
