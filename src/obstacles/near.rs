//! `NearCache`: the bodies that can be near the robot until the next rapier step.
//!
//! Built once per rapier step from every body; each logged step then scans only its few
//! candidates. The answer is the full scan's, exactly (same bodies, same order, same
//! arithmetic), whenever the conservative bound below holds, and the full scan is used
//! otherwise: a body not in the list was farther than `reach + limit` from the robot's
//! position `p0` at the rapier step, and since then it moved at most `v_max · (t − t0)` and the
//! robot `|p − p0|`.

use crate::forces::NearObstacle;
use crate::math::{Real, Vec3};
use crate::obstacles::ObstacleState;

/// Candidate bodies for the robot–obstacle contact and the nearest-obstacle distance.
#[derive(Clone, Debug, Default)]
pub(crate) struct NearCache {
    /// Robot position at the build \[m\].
    p0: Vec3,
    /// Time of the build (the states' time) \[s\].
    t0: Real,
    /// Largest body speed \[m/s\].
    v_max: Real,
    /// Every body farther than `reach + limit` from `p0` is left out \[m\].
    limit: Real,
    /// Smallest centre distance minus reach at the build \[m\].
    d_min: Real,
    /// Indices (ascending) of the candidates.
    pub ids: Vec<u32>,
    /// Scratch: each body's centre distance minus reach at the build \[m\].
    gaps: Vec<Real>,
    /// Whether the cache was built since the states last changed.
    pub valid: bool,
}

impl NearCache {
    /// Rebuilds from `states` (at time `t0`) for a robot at `p0` \[m\] moving at `v0` \[m/s\];
    /// `h` \[s\] is the rapier interval the list must last, `reach` \[m\] the contact distance.
    pub fn build(
        &mut self,
        states: &[ObstacleState],
        t0: Real,
        p0: &Vec3,
        v0: &Vec3,
        h: Real,
        reach: Real,
    ) {
        self.gaps.clear();
        let mut v_max: Real = 0.0;
        let mut d_min = Real::INFINITY;
        for s in states {
            v_max = v_max.max(s.velocity.norm());
            let g = (s.position - p0).norm() - reach;
            d_min = d_min.min(g);
            self.gaps.push(g);
        }
        // Budget for the robot's and the bodies' travel over the interval (twice the robot's
        // current speed: it may accelerate), plus the near-list margin of one step.
        let budget = 4.0 * (v0.norm() + v_max) * h + 1e-9;
        let limit = budget.max(d_min + 2.0 * budget);
        self.ids.clear();
        for (s, g) in states.iter().zip(&self.gaps) {
            if *g <= limit {
                self.ids.push(s.id);
            }
        }
        self.p0 = *p0;
        self.t0 = t0;
        self.v_max = v_max;
        self.limit = limit;
        self.d_min = d_min;
        self.valid = true;
    }

    /// Whether a query at time `t` \[s\] for a robot at `p` moving at `v` over `dt` may use
    /// the candidates only.
    pub fn covers(&self, t: Real, p: &Vec3, v: &Vec3, dt: Real) -> bool {
        if !self.valid {
            return false;
        }
        // The states' time may be ahead of t (rapier steps at the start of its interval).
        let drift = self.v_max * (t - self.t0).abs() + (p - self.p0).norm();
        // Near-list membership: dist < reach + 2 (|v| + |v_o|) dt + 1e-9.
        // 1e-12 m of slack covers the rounding of the distances.
        let near_ok = drift + 2.0 * (v.norm() + self.v_max) * dt + 1e-9 + 1e-12 < self.limit;
        // The nearest body is a candidate: some candidate is within d_min + drift, every
        // other body beyond limit − drift.
        let nearest_ok = self.d_min + 2.0 * drift + 1e-12 < self.limit;
        near_ok && nearest_ok
    }
}

/// The near-list scan over `bodies` (all, or the candidates): the bodies within contact
/// reach of a robot at `p` \[m\] moving at `v` \[m/s\] during `dt` \[s\], `since` \[s\] after
/// the states' time; returns the smallest surface gap \[m\].
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn scan<'a>(
    bodies: impl Iterator<Item = &'a ObstacleState>,
    reach: Real,
    since: Real,
    p: &Vec3,
    v: &Vec3,
    dt: Real,
    out: &mut Vec<NearObstacle>,
) -> Real {
    let mut nearest = Real::INFINITY;
    let robot_travel = v.norm() * dt;
    for s in bodies {
        let c = s.position + s.velocity * since;
        let dist = (c - p).norm();
        nearest = nearest.min(dist - reach);
        let margin = 2.0 * (robot_travel + s.velocity.norm() * dt) + 1e-9;
        if dist < reach + margin {
            out.push(NearObstacle {
                id: s.id,
                position: c,
                velocity: s.velocity,
            });
        }
    }
    nearest
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    #[test]
    fn the_candidates_give_the_full_scan_whenever_the_bound_holds() {
        // 300 bodies at 0.1 m/s around a robot; queries over one 1 ms interval (the
        // states' time ahead of the query, as in the simulation) with the robot drifting:
        // whenever `covers` holds, the candidate scan must equal the full scan exactly.
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let reach = 253e-6;
        let states: Vec<ObstacleState> = (0..300)
            .map(|i| ObstacleState {
                id: i,
                position: Vec3::new(
                    rng.random_range(-2e-3..2e-3),
                    rng.random_range(-1e-3..1e-3),
                    rng.random_range(-1e-3..1e-3),
                ),
                velocity: Vec3::new(0.1, rng.random_range(-0.01..0.01), 0.0),
                axis: Vec3::y(),
                radius: 3e-6,
            })
            .collect();
        let (h, dt) = (1e-3, 2e-4);
        let mut covered = 0;
        for trial in 0..200 {
            let p0 = Vec3::new(rng.random_range(-1e-3..1e-3), 0.0, 0.0);
            let v = Vec3::new(rng.random_range(-0.05..0.05), 0.0, 0.0);
            let mut cache = NearCache::default();
            cache.build(&states, h, &p0, &v, h, reach);
            for k in 0..5 {
                let t = k as Real * dt;
                let p = p0 + v * t + Vec3::new(0.0, 1e-6 * trial as Real, 0.0);
                let (mut a, mut b) = (Vec::new(), Vec::new());
                let full = scan(states.iter(), reach, t - h, &p, &v, dt, &mut a);
                if cache.covers(t, &p, &v, dt) {
                    covered += 1;
                    let ids = cache.ids.iter().map(|&i| &states[i as usize]);
                    let fast = scan(ids, reach, t - h, &p, &v, dt, &mut b);
                    assert_eq!(full.to_bits(), fast.to_bits(), "trial {trial} step {k}");
                    assert_eq!(a, b, "trial {trial} step {k}");
                }
            }
        }
        // The bound holds for most queries (else the cache would be useless).
        assert!(covered > 900, "{covered} of 1000");
    }
}
