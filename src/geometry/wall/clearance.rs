//! Clearance balls along the centerline: a certified far field for mesh wall queries.
//!
//! At load, points are sampled along every centerline branch (spacing a quarter of the local
//! radius) and the exact unsigned distance r to the wall is computed at each (one BVH query;
//! centres outside the lumen or beyond an opening are dropped). The open ball B(c, r) holds no
//! wall point, and the distance is 1-Lipschitz, so for any point p:
//!
//! d(p) ≥ r − |p − c|  (the certificate),
//!
//! and when this bound is ≥ the caller's reach the query needs no triangle at all. The ball to
//! use is carried in the [`WallCache`](crate::geometry::WallCache): a robot travelling along
//! the vessel walks from ball to ball along its branch (one dot product per query), and the
//! balls' own BVH finds one from scratch when the walk is lost (start, junctions).
//!
//! The far sample's distance is the estimate r − ρ (ρ the offset from the branch line through
//! c), which is ≥ the certified bound; on a straight tube it is the exact distance to the
//! inscribed facet planes (within the facet sagitta of the analytic tube). Its normal is the
//! radial direction toward the axis. Neither feeds the contact law (no contact is possible
//! beyond the reach); only the far-field electrostatic term uses them (see `docs/meshes.md`).

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};

use crate::geometry::centerline::CenterlineGraph;
use crate::math::{MIN_VAL, Real, Vec3, to_parry};

/// Ball spacing along a branch as a fraction of the local centerline radius.
pub(crate) const BALL_SPACING: Real = 0.25;

/// No ball (a `u32` index sentinel).
pub(crate) const NO_BALL: u32 = u32::MAX;

/// One certified ball.
#[derive(Clone, Copy, Debug)]
struct Ball {
    /// Centre \[m\].
    centre: Vec3,
    /// Unit branch tangent at the centre \[-\].
    tangent: Vec3,
    /// Certified empty radius (exact wall distance at the centre) \[m\].
    radius: Real,
    /// Half the spacing to the neighbours along the branch \[m\].
    half: Real,
    /// Previous and next ball on the same branch ([`NO_BALL`] at the ends or gaps).
    links: [u32; 2],
}

/// The clearance balls of a mesh (empty when the mesh has no centerline).
#[derive(Clone, Default)]
pub(crate) struct Clearance {
    balls: Vec<Ball>,
    /// BVH over the balls' bounding boxes (for lookups from scratch).
    bvh: Option<Bvh>,
}

/// What a ball proves at a point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BallProof {
    /// The ball used.
    pub ball: u32,
    /// The certified lower bound on the wall distance \[m\].
    pub bound: Real,
    /// The distance estimate r − ρ \[m\] (≥ `bound`).
    pub estimate: Real,
    /// Radial unit vector from the wall toward the branch line (the inward normal estimate),
    /// `None` on the line itself.
    pub normal: Option<Vec3>,
}

impl Clearance {
    /// Samples the centerline and certifies a ball at each sample with `distance(c)` (the
    /// exact signed wall distance; centres with a non-positive distance or for which
    /// `inside(c)` is false are dropped).
    pub fn build(
        graph: &CenterlineGraph,
        mut distance: impl FnMut(&Vec3) -> Real,
        inside: impl Fn(&Vec3) -> bool,
    ) -> Self {
        let mut c = Clearance::default();
        for branch in &graph.branches {
            let length = branch.length();
            if length.is_nan() || length <= 0.0 {
                continue;
            }
            let mut s = 0.0;
            let mut prev = NO_BALL;
            let mut prev_s = Real::NAN;
            loop {
                let (point, tangent, radius) = branch.at(s);
                let step = (BALL_SPACING * radius).max(length * 1e-5);
                let d = distance(&point);
                if d > 0.0 && inside(&point) {
                    let i = c.balls.len() as u32;
                    c.balls.push(Ball {
                        centre: point,
                        tangent,
                        radius: d,
                        half: step / 2.0,
                        links: [NO_BALL, NO_BALL],
                    });
                    if prev != NO_BALL {
                        c.balls[prev as usize].links[1] = i;
                        c.balls[i as usize].links[0] = prev;
                        // Half the actual spacing on each side.
                        let h = (s - prev_s) / 2.0;
                        let pb = &mut c.balls[prev as usize];
                        pb.half = pb.half.max(h);
                        c.balls[i as usize].half = h;
                    }
                    prev = i;
                    prev_s = s;
                } else {
                    prev = NO_BALL;
                }
                if s >= length {
                    break;
                }
                s = (s + step).min(length);
            }
        }
        if !c.balls.is_empty() {
            let boxes: Vec<Aabb> = c
                .balls
                .iter()
                .map(|b| {
                    Aabb::new(
                        to_parry(&(b.centre - Vec3::repeat(b.radius))),
                        to_parry(&(b.centre + Vec3::repeat(b.radius))),
                    )
                })
                .collect();
            c.bvh = Some(Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes));
        }
        c
    }

    /// Number of balls.
    pub fn len(&self) -> usize {
        self.balls.len()
    }

    /// Walks from ball `start` along its branch to the ball whose slab holds `p`; `None` when
    /// `start` is not a ball or `p` is beyond the end of its branch run (the caller then looks
    /// a ball up with [`find`](Self::find)).
    #[inline]
    pub fn walk(&self, start: u32, p: &Vec3) -> Option<u32> {
        let mut b = start;
        // A few slabs per query at most (a query moves far less than the spacing).
        for _ in 0..64 {
            let ball = self.balls.get(b as usize)?;
            let along = (p - ball.centre).dot(&ball.tangent);
            let k = if along > ball.half {
                1
            } else if along < -ball.half {
                0
            } else {
                return Some(b);
            };
            b = ball.links[k];
        }
        None
    }

    /// The far sample ball `b` proves at `p` for `reach` \[m\]: the distance estimate r − ρ
    /// and the radial normal (`None` on the branch line), or `None` when the certified bound
    /// r − |p − c| is below `reach`.
    #[inline]
    pub fn far(&self, b: u32, p: &Vec3, reach: Real) -> Option<(Real, Option<Vec3>)> {
        let ball = self.balls.get(b as usize)?;
        let v = p - ball.centre;
        let d2 = v.norm_squared();
        let lim = ball.radius - reach;
        if lim <= 0.0 || lim.is_nan() || d2 > lim * lim || d2.is_nan() {
            return None;
        }
        let along = v.dot(&ball.tangent);
        let radial = v - ball.tangent * along;
        let rho = radial.norm();
        Some((ball.radius - rho, (rho > MIN_VAL).then(|| -radial / rho)))
    }

    /// The best ball for `p` among those whose box contains it, if any proves a positive bound.
    pub fn find(&self, p: &Vec3) -> Option<BallProof> {
        let bvh = self.bvh.as_ref()?;
        let q = to_parry(p);
        let probe = Aabb::new(q, q);
        bvh.intersect_aabb(&probe)
            .map(|b| self.prove(b as usize, p))
            .filter(|x| x.bound > 0.0)
            .max_by(|a, b| a.bound.total_cmp(&b.bound))
    }

    /// The proof of ball `b` at `p`.
    fn prove(&self, b: usize, p: &Vec3) -> BallProof {
        let ball = &self.balls[b];
        let v = p - ball.centre;
        let along = v.dot(&ball.tangent);
        let radial = v - ball.tangent * along;
        let rho = radial.norm();
        BallProof {
            ball: b as u32,
            bound: ball.radius - v.norm(),
            estimate: ball.radius - rho,
            normal: (rho > MIN_VAL).then(|| -radial / rho),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::centerline::Branch;

    /// A straight tube of radius 1 mm along x, exact distance R − ρ.
    fn tube_clearance() -> Clearance {
        let graph = CenterlineGraph {
            branches: vec![Branch::new(
                vec![Vec3::zeros(), Vec3::new(0.01, 0.0, 0.0)],
                vec![1e-3, 1e-3],
            )],
        };
        let dist = |p: &Vec3| 1e-3 - (p.y * p.y + p.z * p.z).sqrt();
        Clearance::build(&graph, dist, |p: &Vec3| p.x >= 0.0 && p.x <= 0.01)
    }

    #[test]
    fn walk_and_find_prove_the_tube_distance_from_below() {
        // Expected: the certificate r − |p − c| never exceeds the exact R − ρ, and the
        // estimate r − ρ equals it (the centres are on the axis, r = R exactly).
        let c = tube_clearance();
        // Spacing R/4 over 10 mm: 41 balls.
        assert_eq!(c.len(), 41);
        let mut ball = c.find(&Vec3::new(1e-4, 0.0, 0.0)).unwrap().ball;
        for i in 0..200 {
            let p = Vec3::new(5e-5 * i as Real, 3e-4 * (i as Real * 0.1).sin(), 1e-4);
            let exact = 1e-3 - (p.y * p.y + p.z * p.z).sqrt();
            ball = c.walk(ball, &p).unwrap();
            let proof = c.prove(ball as usize, &p);
            let far = c.far(ball, &p, 0.0).unwrap();
            assert_eq!(far.0, proof.estimate);
            assert!(proof.bound <= exact + 1e-15);
            assert!((proof.estimate - exact).abs() < 1e-15);
            // The walk stops at the slab holding p: the bound is within ½·spacing of exact.
            assert!(proof.bound > exact - 0.126e-3, "i = {i}: {proof:?}");
            let n = proof.normal.unwrap();
            assert!((n + Vec3::new(0.0, p.y, p.z).normalize()).norm() < 1e-12);
        }
        // Beyond the end of the branch the walk gives up.
        assert!(c.walk(ball, &Vec3::new(0.02, 0.0, 0.0)).is_none());
        assert!(c.find(&Vec3::new(0.02, 0.0, 0.0)).is_none());
    }
}
