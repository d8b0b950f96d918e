//! The vessel as the obstacles see it: a triangle mesh for rapier, and the centerline (the
//! anatomy's [`CenterlineIndex`]) for lumen checks, exits and spawning.

use std::sync::Arc;

use rand::Rng;

use crate::geometry::Anatomy;
use crate::geometry::centerline::{
    Branch, CenterlineGraph, CenterlineIndex, CenterlineProjection, SegmentHit,
};
use crate::geometry::surface::TriangleMesh;
use crate::math::{MIN_VAL, Real, Vec3, perpendicular};
use crate::obstacles::tube_mesh;

/// One centerline segment: branch and index of its first point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SegmentRef {
    /// Branch index.
    pub branch: u32,
    /// Segment index in the branch (points `seg`, `seg + 1`).
    pub seg: u32,
}

/// Most branches the pruned check orders on the stack (more: every branch is tested).
const MAX_PRUNED: usize = 16;

/// Where a point lies relative to one branch's polyline.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BranchDistance {
    /// Distance to the nearest polyline point \[m\].
    pub full: Real,
    /// Distance perpendicular to the nearest segment \[m\] (differs from `full` only past an
    /// end of the branch).
    pub radial: Real,
    /// Radius at the nearest point \[m\].
    pub radius: Real,
    /// How far past the branch's start (`at_start`) or end the point lies \[m\] (0 if not).
    pub beyond: Real,
    /// The overshoot, if any, is at the start.
    pub at_start: bool,
    /// Index of the nearest segment.
    pub seg: usize,
}

/// The branch distance of the index's nearest point `h` of branch `h.branch` to `p`.
pub(crate) fn branch_distance_of(
    index: &CenterlineIndex,
    p: &Vec3,
    h: &SegmentHit,
) -> BranchDistance {
    let br = &index.graph().branches[h.branch];
    let (i, last) = (h.segment, br.points.len().saturating_sub(2));
    let (dir, len) = index.segment(h.branch, i);
    let over = h.along - h.x;
    let at_start = i == 0 && over < 0.0;
    let beyond = if at_start || (i == last && over > 0.0) {
        over.abs()
    } else {
        0.0
    };
    let u = h.x / len.max(MIN_VAL);
    BranchDistance {
        full: h.distance(),
        radial: (p - br.points[i] - dir * h.along).norm(),
        radius: br.radii[i] + (br.radii[i + 1] - br.radii[i]) * u,
        beyond,
        at_start,
        seg: i,
    }
}

/// The nearest point of branch `b` to `p` by a scan of every segment (the definition).
pub(crate) fn branch_distance(
    index: &CenterlineIndex,
    b: usize,
    p: &Vec3,
) -> Option<BranchDistance> {
    index
        .nearest_on_scan(b, p)
        .map(|h| branch_distance_of(index, p, &h))
}

/// Where a point sits relative to the lumen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LumenCheck {
    /// Inside, with this clearance from the (inscribed) wall \[m\].
    Inside(Real),
    /// Through the wall: the nearest branch, its centerline point, and the radial direction.
    Outside {
        /// Branch index.
        branch: usize,
        /// Nearest centerline point \[m\].
        axis_point: Vec3,
        /// Unit radial direction from the axis to the point \[-\].
        radial: Vec3,
        /// Inscribed lumen radius there \[m\].
        radius: Real,
    },
    /// Beyond an open end (inlet or outlet).
    Exited,
}

/// The vessel for the obstacle world.
#[derive(Clone, Debug)]
pub struct ObstacleWall {
    /// The wall surface rapier collides with \[m\].
    pub mesh: Arc<TriangleMesh>,
    /// The centerline (branch 0 from the inlet) and its nearest-point index.
    index: Arc<CenterlineIndex>,
    /// Ratio of the mesh's inscribed radius to the centerline radius \[-\]
    /// (cos(π/N) for an N-gon tube; 1 for a mesh whose radii are inscribed already).
    pub inscribed: Real,
    /// Largest |dR/ds| along the centerline \[-\]: the lumen clearance of a point changes by
    /// at most (1 + this) times its displacement.
    pub radius_slope: Real,
}

impl ObstacleWall {
    /// A tube of `sides`-gon rings around a centerline (the generator used for the analytic
    /// cylinder and for test anatomies).
    pub fn tube(centerline: CenterlineGraph, sides: u32) -> Self {
        Self::tube_on(Arc::new(CenterlineIndex::new(centerline)), sides)
    }

    /// [`ObstacleWall::tube`] around an indexed centerline (shared, e.g. the anatomy's).
    pub fn tube_on(index: Arc<CenterlineIndex>, sides: u32) -> Self {
        let mesh = tube_mesh(&index, sides);
        let radius_slope = index
            .graph()
            .branches
            .iter()
            .flat_map(|br| {
                br.points
                    .windows(2)
                    .zip(br.radii.windows(2))
                    .map(|(p, r)| (r[1] - r[0]).abs() / (p[1] - p[0]).norm().max(MIN_VAL))
            })
            .fold(0.0, Real::max);
        Self {
            mesh: Arc::new(mesh),
            index,
            inscribed: (std::f64::consts::PI / sides.max(3) as Real).cos(),
            radius_slope,
        }
    }

    /// The wall of a compiled anatomy (around its centerline, sharing its index).
    pub fn of_anatomy(anatomy: &Anatomy, sides: u32) -> Self {
        Self::tube_on(anatomy.centerline_index().clone(), sides)
    }

    /// The centerline graph.
    pub fn centerline(&self) -> &CenterlineGraph {
        self.index.graph()
    }

    /// Total centerline length \[m\].
    pub fn total_length(&self) -> Real {
        self.centerline().branches.iter().map(Branch::length).sum()
    }

    /// Classifies the point `p` for a body of bounding radius `a` \[m\].
    ///
    /// Equal to [`ObstacleWall::check_full`], bit for bit, at the cost of a few segment
    /// tests: each branch's nearest segment comes from its chunk bounds, and a branch whose
    /// clearance cannot reach the best one found is skipped (`check_segment`).
    pub fn check(&self, p: &Vec3, a: Real) -> LumenCheck {
        self.check_segment(p, a).0
    }

    /// [`ObstacleWall::check`], and the nearest segment of the branch giving the clearance
    /// when inside.
    ///
    /// Branches are visited by increasing lower bound L_b on their distance. Once some
    /// clearance c ≥ 0 is found, a branch with R_max,b · inscribed − L_b − a below c (less a
    /// relative 1e-9 for rounding) cannot give the largest clearance, nor tie it; the
    /// answer is then `Inside`, for which the skipped branches play no part.
    pub(crate) fn check_segment(&self, p: &Vec3, a: Real) -> (LumenCheck, Option<SegmentRef>) {
        let nb = self.index.branches();
        if nb > MAX_PRUNED {
            return self.check_full_segment(p, a, |b| branch_distance(&self.index, b, p));
        }
        let mut lbs = [0.0; MAX_PRUNED];
        let mut order = [0usize; MAX_PRUNED];
        for b in 0..nb {
            lbs[b] = self.index.lower_bound(b, p);
            let mut k = b;
            while k > 0 && lbs[order[k - 1]] > lbs[b] {
                order[k] = order[k - 1];
                k -= 1;
            }
            order[k] = b;
        }
        let mut best_clear = Real::NEG_INFINITY;
        let mut best: Option<(usize, Real, usize)> = None;
        let mut exited = false;
        for &b in &order[..nb] {
            let r_max = self.index.radius_range(b).1;
            let ub = r_max * self.inscribed - lbs[b] - a;
            let slack = 1e-9 * (r_max + lbs[b] + a.abs());
            if best_clear >= 0.0 && ub + slack < best_clear {
                continue;
            }
            let br = &self.centerline().branches[b];
            let Some(h) = self.index.nearest_on(b, p) else {
                continue;
            };
            let d = branch_distance_of(&self.index, p, &h);
            let Some(clear) = self.clearance_of(br, &d, a, &mut exited) else {
                continue;
            };
            // The first largest by branch index, as the full check's ascending loop.
            if clear > best_clear || (clear == best_clear && best.is_some_and(|x| b < x.0)) {
                best_clear = clear;
                best = Some((b, d.radius * self.inscribed, d.seg));
            }
        }
        self.conclude(p, best_clear, best, exited)
    }

    /// The closest centerline point to `p` (the index's).
    pub fn project(&self, p: &Vec3) -> Option<CenterlineProjection> {
        self.index.project(p)
    }

    /// For the straight path from `p` to `q` \[m\]: the larger distance of its two ends to
    /// segment `seg` \[m\], the raw segment parameter of `q`'s foot \[-\] (outside \[0, 1\]
    /// past an end), and the smaller inscribed radius of the segment's two ends \[m\].
    ///
    /// The set of points within ρ of a segment is convex: a straight path whose two ends are
    /// within `radius − a` of the segment keeps a body of bounding radius `a` in that tube.
    #[inline]
    pub(crate) fn segment_tube(&self, seg: SegmentRef, p: &Vec3, q: &Vec3) -> (Real, Real, Real) {
        let br = &self.centerline().branches[seg.branch as usize];
        let k = seg.seg as usize;
        let a = br.points[k];
        let d = br.points[k + 1] - a;
        let inv = 1.0 / d.norm_squared().max(MIN_VAL);
        let foot = |x: &Vec3| {
            let raw = (x - a).dot(&d) * inv;
            ((x - (a + d * raw.clamp(0.0, 1.0))).norm(), raw)
        };
        let (dp, _) = foot(p);
        let (dq, uq) = foot(q);
        let r = br.radii[k].min(br.radii[k + 1]) * self.inscribed;
        (dp.max(dq), uq, r)
    }

    /// [`ObstacleWall::check`] over every segment (the definition).
    pub fn check_full(&self, p: &Vec3, a: Real) -> LumenCheck {
        self.check_full_segment(p, a, |b| branch_distance(&self.index, b, p))
            .0
    }

    /// The check in ascending branch order, with `dist(b)` the nearest point of branch b.
    pub(super) fn check_full_segment(
        &self,
        p: &Vec3,
        a: Real,
        dist: impl Fn(usize) -> Option<BranchDistance>,
    ) -> (LumenCheck, Option<SegmentRef>) {
        let mut best_clear = Real::NEG_INFINITY;
        let mut best = None;
        let mut exited = false;
        for (b, br) in self.centerline().branches.iter().enumerate() {
            let Some(d) = dist(b) else {
                continue;
            };
            let Some(clear) = self.clearance_of(br, &d, a, &mut exited) else {
                continue;
            };
            if clear > best_clear {
                best_clear = clear;
                best = Some((b, d.radius * self.inscribed, d.seg));
            }
        }
        self.conclude(p, best_clear, best, exited)
    }

    /// A branch's clearance at its nearest point `d` for a body of radius `a` \[m\], or
    /// `None` past an open end (then `exited` is set if the point is within the end's
    /// cross-section).
    #[inline]
    fn clearance_of(
        &self,
        br: &Branch,
        d: &BranchDistance,
        a: Real,
        exited: &mut bool,
    ) -> Option<Real> {
        let open_end = d.beyond > 0.0
            && if d.at_start {
                br.parent.is_none()
            } else {
                br.children.is_empty()
            };
        let r_in = d.radius * self.inscribed;
        if open_end {
            if d.radial < r_in {
                *exited = true;
            }
            return None;
        }
        // Past a junction end the lumen continues into the neighbour: the full distance
        // (a spherical cap) is the conservative measure there.
        Some(r_in - d.full.max(d.radial) - a)
    }

    /// The verdict from the largest clearance, its branch (index, inscribed radius, nearest
    /// segment) and whether an open end holds the point.
    fn conclude(
        &self,
        p: &Vec3,
        best_clear: Real,
        best: Option<(usize, Real, usize)>,
        exited: bool,
    ) -> (LumenCheck, Option<SegmentRef>) {
        if best_clear >= 0.0 {
            let seg = best.map(|(b, _, k)| SegmentRef {
                branch: b as u32,
                seg: k as u32,
            });
            return (LumenCheck::Inside(best_clear), seg);
        }
        if exited {
            return (LumenCheck::Exited, None);
        }
        let (b, r_in, seg) = best.unwrap_or((0, 0.0, 0));
        // The branch's first nearest segment is `seg`; without a branch, the scan of branch 0.
        let h = match best {
            Some(_) => Some(self.index.foot(b, seg, p)),
            None => self.index.nearest_on_scan(b, p),
        };
        let (axis_point, tangent) = h.map_or((p.to_owned(), Vec3::x()), |h| {
            let (dir, _) = self.index.segment(b, h.segment);
            (self.index.point(b, h.segment) + dir * h.x, dir)
        });
        let off = p - axis_point;
        let off = off - tangent * off.dot(&tangent);
        let radial = if off.norm() > MIN_VAL {
            off / off.norm()
        } else {
            perpendicular(&tangent)
        };
        (
            LumenCheck::Outside {
                branch: b,
                axis_point,
                radial,
                radius: r_in,
            },
            None,
        )
    }

    /// A uniformly random point of the cross-section at (`branch`, `s`), at least `a` \[m\]
    /// inside the inscribed wall, and the tangent there.
    pub fn random_point(
        &self,
        branch: usize,
        s: Real,
        a: Real,
        rng: &mut impl Rng,
    ) -> (Vec3, Vec3) {
        let br = &self.centerline().branches[branch];
        let (c, t, r) = br.at(s);
        let rho_max = (r * self.inscribed - a).max(0.0) * 0.98;
        let n = perpendicular(&t);
        let bn = t.cross(&n);
        let rho = rho_max * rng.random::<Real>().sqrt();
        let phi = std::f64::consts::TAU * rng.random::<Real>();
        (c + (n * phi.cos() + bn * phi.sin()) * rho, t)
    }

    /// Walks `dist` \[m\] from (`branch`, `s`) along the centerline: upstream for negative
    /// `dist` (through parents, stopping at the inlet), downstream for positive (picking a
    /// child at random at each junction, stopping `margin` before an outlet).
    pub fn walk(
        &self,
        mut branch: usize,
        mut s: Real,
        mut dist: Real,
        margin: Real,
        rng: &mut impl Rng,
    ) -> (usize, Real) {
        let g = &self.centerline().branches;
        loop {
            let len = g[branch].length();
            let target = s + dist;
            if target < 0.0 {
                match g[branch].parent {
                    Some(p) => {
                        dist = target;
                        branch = p;
                        s = g[p].length();
                    }
                    None => return (branch, margin.min(len)),
                }
            } else if target > len {
                let ch = &g[branch].children;
                if ch.is_empty() {
                    return (branch, (len - margin).max(0.0));
                }
                dist = target - len;
                branch = ch[rng.random_range(0..ch.len())];
                s = 0.0;
            } else {
                return (branch, target);
            }
        }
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
    fn the_bounded_check_answers_exactly_as_the_full_scan() {
        // The bounds only prune segments and branches that cannot decide the answer (module
        // docs of `AxialChunks`, `ObstacleWall::check_segment`): for every point, inside or
        // not, `check_segment` must equal the full scan bit for bit (the nearest segment
        // included), on a Y and on the shipped bifurcation's centerline, for a point and a
        // body's bounding radius; and `project` must find `CenterlineGraph::project`'s
        // distance (the brute-force definition, in its own arithmetic).
        let file = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/meshes/bifurcation.centerline.json"
        );
        let bif = crate::geometry::io::read_centerline_json(std::path::Path::new(file)).unwrap();
        let cases = [
            (
                y(),
                Vec3::new(-2e-3, -8e-3, -1.2e-3),
                Vec3::new(0.022, 8e-3, 1.2e-3),
            ),
            (
                bif,
                Vec3::new(-2e-3, -9e-3, -1e-3),
                Vec3::new(0.024, 9e-3, 4e-3),
            ),
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for (g, lo, hi) in cases {
            let wall = ObstacleWall::tube(g, 16);
            let full = |p: &Vec3, a: f64| {
                wall.check_full_segment(p, a, |b| {
                    crate::obstacles::wall::branch_distance(&wall.index, b, p)
                })
            };
            let mut inside = 0;
            for k in 0..20_000 {
                let f = Vec3::new(rng.random(), rng.random(), rng.random());
                let p = lo + (hi - lo).component_mul(&f);
                let a = if k % 2 == 0 { 0.0 } else { 3.9e-6 };
                let (fast, scan) = (
                    wall.project(&p).unwrap(),
                    wall.centerline().project(&p).unwrap(),
                );
                assert!((fast.distance - scan.distance).abs() < 1e-15, "at {p:?}");
                let got = wall.check_segment(&p, a);
                assert_eq!(got, full(&p, a), "at {p:?}");
                assert_eq!(got.0, wall.check_full(&p, a));
                // The projection back uses the scan of the branch's segments.
                if let LumenCheck::Outside {
                    branch, axis_point, ..
                } = got.0
                {
                    let h = wall.index.nearest_on_scan(branch, &p).unwrap();
                    let (dir, _) = wall.index.segment(branch, h.segment);
                    let scan = wall.index.point(branch, h.segment) + dir * h.x;
                    assert_eq!(axis_point, scan, "at {p:?}");
                }
                inside += matches!(got.0, LumenCheck::Inside(_)) as usize;
            }
            // Both classes are exercised.
            assert!(inside > 1000 && inside < 19_000, "{inside}");
        }
    }
}
