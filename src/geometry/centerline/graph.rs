//! The centerline graph: branches as polylines with a lumen radius per point.

use crate::math::{MIN_VAL, Real, Vec3};

/// One branch: a polyline from its start (inlet or junction) to its end (outlet or junction).
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// Polyline points \[m\], at least two.
    pub points: Vec<Vec3>,
    /// Lumen radius at each point \[m\] (inscribed-sphere radius).
    pub radii: Vec<Real>,
    /// Cumulative arc length at each point \[m\], `arc[0] = 0`.
    pub arc: Vec<Real>,
    /// The branch this one leaves from at its start, if any.
    pub parent: Option<usize>,
    /// Branches that leave from this one's end.
    pub children: Vec<usize>,
}

impl Branch {
    /// A branch from points and radii; computes the arc length.
    pub fn new(points: Vec<Vec3>, radii: Vec<Real>) -> Self {
        let mut arc = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                s += (p - points[i - 1]).norm();
            }
            arc.push(s);
        }
        Self {
            points,
            radii,
            arc,
            parent: None,
            children: Vec::new(),
        }
    }

    /// Total arc length \[m\].
    pub fn length(&self) -> Real {
        *self.arc.last().unwrap_or(&0.0)
    }

    /// Point, unit tangent and radius at arc length `s` \[m\] (clamped to the branch).
    pub fn at(&self, s: Real) -> (Vec3, Vec3, Real) {
        let n = self.points.len();
        let s = s.clamp(0.0, self.length());
        let i = match self.arc.binary_search_by(|a| a.total_cmp(&s)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        };
        let seg = self.points[i + 1] - self.points[i];
        let len = seg.norm().max(MIN_VAL);
        let u = ((s - self.arc[i]) / len).clamp(0.0, 1.0);
        let point = self.points[i] + seg * u;
        let radius = self.radii[i] + (self.radii[i + 1] - self.radii[i]) * u;
        (point, seg / len, radius)
    }
}

/// Where a point projects onto the centerline graph.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CenterlineProjection {
    /// Index of the branch.
    pub branch: usize,
    /// Arc length along that branch \[m\].
    pub s: Real,
    /// The centerline point \[m\].
    pub point: Vec3,
    /// Unit tangent, pointing downstream \[-\].
    pub tangent: Vec3,
    /// Local lumen radius R(s) \[m\].
    pub radius: Real,
    /// Vector from the centerline point to the query point, perpendicular to the tangent
    /// except past a branch end \[m\].
    pub offset: Vec3,
    /// Distance from the query point to the centerline point \[m\].
    pub distance: Real,
}

/// Branches joined at bifurcations; branch 0 starts at the inlet.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CenterlineGraph {
    /// The branches; `parent`/`children` give the topology.
    pub branches: Vec<Branch>,
}

impl CenterlineGraph {
    /// A graph from branches whose `parent` fields are set: fills every `children` list
    /// (in branch order). Branch 0 must be the inlet branch (no parent).
    pub fn from_branches(mut branches: Vec<Branch>) -> Self {
        for b in branches.iter_mut() {
            b.children.clear();
        }
        for i in 0..branches.len() {
            if let Some(p) = branches[i].parent
                && p < branches.len()
            {
                branches[p].children.push(i);
            }
        }
        Self { branches }
    }

    /// Checks the topology and numbers: ≥ 1 branch, branch 0 without parent, parents valid and
    /// earlier than their children, ≥ 2 finite points per branch with positive radii, and each
    /// child starting within its parent's end radius of the parent's last point.
    pub fn check(&self) -> Result<(), String> {
        if self.branches.is_empty() {
            return Err("centerline has no branches".into());
        }
        for (i, b) in self.branches.iter().enumerate() {
            if b.points.len() < 2
                || b.points.len() != b.radii.len()
                || b.arc.len() != b.points.len()
            {
                return Err(format!(
                    "branch {i}: needs at least 2 points, one radius per point"
                ));
            }
            if !b.points.iter().all(crate::math::is_finite) {
                return Err(format!("branch {i}: non-finite point"));
            }
            if !b.radii.iter().all(|r| r.is_finite() && *r > 0.0) {
                return Err(format!("branch {i}: radii must be finite and > 0"));
            }
            match (i, b.parent) {
                (0, Some(_)) => {
                    return Err("branch 0 (the inlet branch) must have no parent".into());
                }
                (0, None) => {}
                (_, None) => return Err(format!("branch {i}: only branch 0 may lack a parent")),
                (_, Some(p)) if p >= i => {
                    return Err(format!("branch {i}: parent {p} must be an earlier branch"));
                }
                (_, Some(p)) => {
                    let pb = &self.branches[p];
                    let gap = (b.points[0] - pb.points[pb.points.len() - 1]).norm();
                    let tol = pb.radii[pb.radii.len() - 1].max(b.radii[0]);
                    if gap > tol {
                        return Err(format!(
                            "branch {i} starts {gap:e} from the end of its parent {p} (more than its radius)"
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Branches with no children (ending at outlets).
    pub fn leaves(&self) -> Vec<usize> {
        (0..self.branches.len())
            .filter(|&i| self.branches[i].children.is_empty())
            .collect()
    }

    /// The branches from branch 0 down to `branch`, in order.
    pub fn path_to(&self, branch: usize) -> Vec<usize> {
        let mut path = vec![branch];
        let mut b = branch;
        while let Some(p) = self.branches.get(b).and_then(|x| x.parent) {
            path.push(p);
            b = p;
            if path.len() > self.branches.len() {
                break;
            }
        }
        path.reverse();
        path
    }

    /// Closest point on any branch by a scan of every segment (the definition; per-step
    /// queries use [`CenterlineIndex`](super::CenterlineIndex)).
    pub fn project(&self, p: &Vec3) -> Option<CenterlineProjection> {
        let mut best: Option<CenterlineProjection> = None;
        for (b, br) in self.branches.iter().enumerate() {
            for i in 0..br.points.len().saturating_sub(1) {
                let cand = project_on_segment(br, b, i, p);
                if best.is_none_or(|bp| cand.distance < bp.distance) {
                    best = Some(cand);
                }
            }
        }
        best
    }
}

/// Projection of `p` onto segment `i` of branch `br` (index `b`).
#[inline]
fn project_on_segment(br: &Branch, b: usize, i: usize, p: &Vec3) -> CenterlineProjection {
    let a = br.points[i];
    let seg = br.points[i + 1] - a;
    let len2 = seg.norm_squared().max(MIN_VAL);
    let u = ((p - a).dot(&seg) / len2).clamp(0.0, 1.0);
    let q = a + seg * u;
    let len = len2.sqrt();
    CenterlineProjection {
        branch: b,
        s: br.arc[i] + u * len,
        point: q,
        tangent: seg / len,
        radius: br.radii[i] + (br.radii[i + 1] - br.radii[i]) * u,
        offset: p - q,
        distance: (p - q).norm(),
    }
}
