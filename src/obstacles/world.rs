//! `ObstacleWorld`: the bodies, their flow coupling, recycling and the travelling window.
//!
//! Every body's state lives here; only the bodies that may touch the wall or another body
//! during the coming rapier step are rapier bodies ([`RapierSet`]), the others move as rapier
//! would move a body without contacts (docs/obstacles.md, "Cost").

use std::sync::Arc;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d_f64::prelude::RigidBodyHandle;

use crate::flow::FlowField;
use crate::math::{MIN_VAL, Real, Vec3};
use crate::obstacles::near::{NearCache, scan};
use crate::obstacles::rapier_set::RapierSet;
use crate::obstacles::{LumenCheck, NearObstacle, ObstacleModel};

/// Newton iterations of the implicit robot-contact solve (converges in 3–5).
const NEWTON_ITERATIONS: usize = 12;

/// One obstacle as observers see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleState {
    /// Index (stable across recycling) \[-\].
    pub id: u32,
    /// Centre \[m\] at time `t`.
    pub position: Vec3,
    /// Velocity \[m/s\] (constant until the next rapier step).
    pub velocity: Vec3,
    /// Unit symmetry axis of the disc \[-\].
    pub axis: Vec3,
    /// Equivalent-sphere radius \[m\].
    pub radius: Real,
}

/// Corrections made to keep the bodies in the vessel, and the rapier work.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ObstacleCounters {
    /// Rapier steps taken.
    pub rapier_steps: u64,
    /// Bodies that left through an outlet (or the inlet) and re-entered upstream.
    pub recycled: u64,
    /// Bodies re-spawned because they left the travelling window.
    pub respawned: u64,
    /// Bodies whose centre was found through the wall and projected back.
    pub corrections: u64,
    /// Sum over rapier steps of the bodies rapier simulated (the others could touch nothing).
    pub active_body_steps: u64,
}

/// The obstacle world of one episode.
pub struct ObstacleWorld {
    model: Arc<ObstacleModel>,
    rapier: RapierSet,
    /// Rapier handle of each active body.
    handles: Vec<Option<RigidBodyHandle>>,
    states: Vec<ObstacleState>,
    /// Centre clearance from the inscribed wall at the states \[m\] (from the lumen check).
    clearance: Vec<Real>,
    /// Scratch: whether each body needs rapier this step; the sweep list.
    need: Vec<bool>,
    sweep: Vec<(Real, Real, u32)>,
    near: NearCache,
    /// Time of `states` \[s\].
    t_states: Real,
    rng: ChaCha8Rng,
    seed: u64,
    counters: ObstacleCounters,
}

impl std::fmt::Debug for ObstacleWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObstacleWorld")
            .field("bodies", &self.states.len())
            .field("t", &self.t_states)
            .field("counters", &self.counters)
            .finish()
    }
}

/// A clone rebuilds the rapier world of the active bodies from their states: the clone
/// continues the same physics, but rapier's contact warm-start cache is not carried over, so
/// the clone's trajectory is not bit-identical to the original's.
impl Clone for ObstacleWorld {
    fn clone(&self) -> Self {
        let mut w = Self::empty(self.model.clone(), self.seed);
        w.rng = self.rng.clone();
        w.counters = self.counters;
        w.t_states = self.t_states;
        w.states = self.states.clone();
        w.clearance = self.clearance.clone();
        w.near = self.near.clone();
        w.handles = self
            .handles
            .iter()
            .zip(&self.states)
            .map(|(h, s)| {
                h.map(|_| {
                    w.rapier
                        .insert(&self.model, &s.position, &s.velocity, &s.axis)
                })
            })
            .collect();
        w.need = vec![false; w.states.len()];
        w
    }
}

impl ObstacleWorld {
    fn empty(model: Arc<ObstacleModel>, seed: u64) -> Self {
        let mixed = model.spec.seed ^ seed.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        Self {
            rapier: RapierSet::new(&model),
            handles: Vec::new(),
            states: Vec::new(),
            clearance: Vec::new(),
            need: Vec::new(),
            sweep: Vec::new(),
            near: NearCache::default(),
            t_states: 0.0,
            rng: ChaCha8Rng::seed_from_u64(mixed),
            seed,
            counters: ObstacleCounters::default(),
            model,
        }
    }

    /// A world of `model.count` bodies placed at random (seeded by the spec's obstacle seed
    /// mixed with the episode `seed`) in the window around `robot` \[m\], moving with the flow
    /// at time `t` \[s\].
    pub fn new(
        model: Arc<ObstacleModel>,
        seed: u64,
        flow: &dyn FlowField,
        t: Real,
        robot: &Vec3,
    ) -> Self {
        let mut w = Self::empty(model, seed);
        let m = w.model.clone();
        for i in 0..m.count {
            let p = w.initial_point(robot);
            let axis = w.random_axis();
            w.states.push(ObstacleState {
                id: i as u32,
                position: p,
                velocity: flow.velocity(&p, t),
                axis,
                radius: m.geometry.equivalent_radius,
            });
            w.handles.push(None);
            w.clearance.push(0.0);
            w.need.push(false);
        }
        for i in 0..w.states.len() {
            w.clearance[i] = w.centre_clearance(&w.states[i].position);
        }
        w.t_states = t;
        w
    }

    /// The compiled obstacle model.
    pub fn model(&self) -> &ObstacleModel {
        &self.model
    }

    /// Every body, at [`ObstacleWorld::time`].
    pub fn states(&self) -> &[ObstacleState] {
        &self.states
    }

    /// Time of the states \[s\] (the last rapier step).
    pub fn time(&self) -> Real {
        self.t_states
    }

    /// Corrections and recycling so far.
    pub fn counters(&self) -> ObstacleCounters {
        self.counters
    }

    /// Clearance of a centre from the inscribed wall \[m\] (0 when not inside).
    fn centre_clearance(&self, p: &Vec3) -> Real {
        match self.model.wall.check(p, 0.0) {
            LumenCheck::Inside(c) => c,
            _ => 0.0,
        }
    }

    fn random_axis(&mut self) -> Vec3 {
        let z: Real = self.rng.random_range(-1.0..1.0);
        let phi = std::f64::consts::TAU * self.rng.random::<Real>();
        let s = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(s * phi.cos(), s * phi.sin(), z)
    }

    /// A point uniformly at random in the window (or the whole vessel), away from the robot.
    fn initial_point(&mut self, robot: &Vec3) -> Vec3 {
        let m = self.model.clone();
        let a = m.geometry.bounding_radius();
        let mut p = Vec3::zeros();
        for _ in 0..32 {
            let (b, s) = match (m.half_window, m.wall.centerline.project(robot)) {
                (Some(hw), Some(pr)) => {
                    let off = self.rng.random_range(-hw..hw);
                    m.wall.walk(pr.branch, pr.s, off, a, &mut self.rng)
                }
                _ => {
                    // Whole vessel: a branch in proportion to its length.
                    let total = m.wall.total_length();
                    let mut x = self.rng.random_range(0.0..total.max(MIN_VAL));
                    let mut pick = (0, 0.0);
                    for (i, br) in m.wall.centerline.branches.iter().enumerate() {
                        if x <= br.length() {
                            pick = (i, x);
                            break;
                        }
                        x -= br.length();
                    }
                    pick
                }
            };
            p = m.wall.random_point(b, s, a, &mut self.rng).0;
            if (p - robot).norm() > 2.0 * m.law.reach() {
                break;
            }
        }
        p
    }

    /// A point at the window's upstream (`upstream = true`) or downstream edge, or at the
    /// inlet when the window covers the vessel or reaches past the inlet.
    fn edge_point(&mut self, robot: &Vec3, upstream: bool) -> Vec3 {
        let m = self.model.clone();
        let a = m.geometry.bounding_radius();
        // Spread re-entries over a few body sizes so they do not stack.
        let jitter = self.rng.random_range(0.0..8.0) * a;
        let (b, s) = match (m.half_window, m.wall.centerline.project(robot)) {
            (Some(hw), Some(pr)) => {
                let d = if upstream { -hw + jitter } else { hw - jitter };
                m.wall.walk(pr.branch, pr.s, d, a, &mut self.rng)
            }
            _ => (0, a + jitter),
        };
        m.wall.random_point(b, s, a, &mut self.rng).0
    }

    /// Bodies within contact reach of a robot at `p` \[m\] moving at `v` \[m/s\] during a step
    /// of `dt` \[s\] starting at `t` \[s\], positions extrapolated to `t`; returns the smallest
    /// surface gap to any body \[m\] (+inf with none).
    ///
    /// Scans the few candidates listed at the last rapier step when the conservative bound
    /// allows it (`near` module), every body otherwise; the result is the same.
    pub fn near(&self, t: Real, p: &Vec3, v: &Vec3, dt: Real, out: &mut Vec<NearObstacle>) -> Real {
        out.clear();
        let reach = self.model.law.reach();
        let since = t - self.t_states;
        if self.near.covers(t, p, v, dt) {
            let ids = self.near.ids.iter().map(|&i| &self.states[i as usize]);
            scan(ids, reach, since, p, v, dt, out)
        } else {
            scan(self.states.iter(), reach, since, p, v, dt, out)
        }
    }

    /// One rapier step of h = `rapier_dt` from the states' time, with the robot at `robot_p`
    /// \[m\] moving at `robot_v` \[m/s\] (its contacts act on the bodies implicitly), then
    /// recycling, window re-spawning and lumen corrections. Afterwards the states are at
    /// `t_new` \[s\].
    pub fn step(&mut self, flow: &dyn FlowField, t_new: Real, robot_p: &Vec3, robot_v: &Vec3) {
        let m = self.model.clone();
        let h = m.rapier_dt;
        let t = self.t_states;
        let decay = (-h / m.relaxation_time.max(MIN_VAL)).exp();
        let law = m.law;
        let drift = m.weight / m.drag;
        for s in &mut self.states {
            let p = s.position;
            // Drag toward the flow, exact for constant u over h (stable for h ≫ τ).
            let u_eff = flow.velocity(&p, t) + drift;
            let mut v_new = u_eff + (s.velocity - u_eff) * decay;
            // Robot contact, implicit in the indentation: d1 + (h K / γ) d1^{3/2} = d_pred.
            let r = p - robot_p;
            let dist = r.norm();
            if law.stiffness > 0.0
                && dist > MIN_VAL
                && dist < law.reach() + (v_new - robot_v).norm() * h
            {
                let n = r / dist;
                let d0 = law.reach() - dist;
                let d_pred = d0 - h * (v_new - robot_v).dot(&n);
                if d_pred > 0.0 {
                    let c = h * law.stiffness / m.drag;
                    let mut d1 = d_pred.min((d_pred / c).powf(2.0 / 3.0));
                    for _ in 0..NEWTON_ITERATIONS {
                        let g = d1 + c * d1 * d1.sqrt() - d_pred;
                        let dg = 1.0 + 1.5 * c * d1.sqrt();
                        d1 = (d1 - g / dg).clamp(0.0, d_pred);
                    }
                    v_new += n * (law.stiffness * d1 * d1.sqrt() / m.drag);
                }
            }
            s.velocity = v_new;
        }
        self.mark_active(h);
        for i in 0..self.states.len() {
            let s = &self.states[i];
            match (self.need[i], self.handles[i]) {
                (true, None) => {
                    self.handles[i] =
                        Some(self.rapier.insert(&m, &s.position, &s.velocity, &s.axis));
                }
                (true, Some(hd)) => self.rapier.set(hd, Some(&s.position), &s.velocity),
                (false, Some(hd)) => {
                    self.rapier.remove(hd);
                    self.handles[i] = None;
                }
                (false, None) => {}
            }
        }
        if self.rapier.len() > 0 {
            self.rapier.step();
            self.counters.active_body_steps += self.rapier.len() as u64;
        }
        for (s, hd) in self.states.iter_mut().zip(&self.handles) {
            match hd {
                Some(hd) => (s.position, s.velocity) = self.rapier.get(*hd),
                // What rapier does to a body without contacts.
                None => s.position += s.velocity * h,
            }
        }
        self.counters.rapier_steps += 1;
        self.keep_in_vessel(flow, t_new, robot_p);
        self.t_states = t_new;
        self.near
            .build(&self.states, t_new, robot_p, robot_v, h, law.reach());
    }

    /// Marks in `need` the bodies that may touch the wall or another body during a step of
    /// `h` \[s\] at their current velocities (docs/obstacles.md, "Cost").
    fn mark_active(&mut self, h: Real) {
        let m = &self.model;
        let a = m.geometry.bounding_radius();
        // Rapier's contact prediction is a fraction of the body size: one bounding radius of
        // margin covers it.
        let margin = a;
        let lip = 1.0 + m.wall.radius_slope;
        self.sweep.clear();
        for (i, s) in self.states.iter().enumerate() {
            let travel = s.velocity.norm() * h;
            // The centre's clearance shrinks at most (1 + |dR/ds|) × its travel; active
            // bodies stay active until twice the bound is clear (no flip-flop).
            let bound = lip * travel + a + margin;
            let factor = if self.handles[i].is_some() { 2.0 } else { 1.0 };
            self.need[i] = self.clearance[i] < factor * bound;
            // Swept ball of the step: centre at mid-travel, radius a + travel / 2 + margin.
            let mid = s.position.x + 0.5 * h * s.velocity.x;
            let rho = a + 0.5 * travel + margin;
            self.sweep.push((mid - rho, mid + rho, i as u32));
        }
        self.sweep
            .sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.2.cmp(&y.2)));
        let contact = 2.0 * a + margin;
        for k in 0..self.sweep.len() {
            let (_, end, i) = self.sweep[k];
            let si = &self.states[i as usize];
            for &(start_j, _, j) in &self.sweep[k + 1..] {
                if start_j > end {
                    break;
                }
                let sj = &self.states[j as usize];
                // Closest approach over [0, h] of the two centres moving linearly.
                let dp = sj.position - si.position;
                let dv = sj.velocity - si.velocity;
                let s = (-dp.dot(&dv) / dv.norm_squared().max(MIN_VAL)).clamp(0.0, h);
                if (dp + dv * s).norm() < contact {
                    self.need[i as usize] = true;
                    self.need[j as usize] = true;
                }
            }
        }
    }

    /// Recycling, window re-spawning and lumen corrections after a rapier step; refreshes
    /// every body's clearance.
    fn keep_in_vessel(&mut self, flow: &dyn FlowField, t: Real, robot: &Vec3) {
        let m = self.model.clone();
        let a = m.geometry.bounding_radius();
        let tangent = m
            .wall
            .centerline
            .project(robot)
            .map(|p| p.tangent)
            .unwrap_or_else(Vec3::x);
        for i in 0..self.states.len() {
            let p = self.states[i].position;
            let mut place = None;
            match m.wall.check(&p, 0.0) {
                LumenCheck::Exited => {
                    self.counters.recycled += 1;
                    place = Some(self.edge_point(robot, true));
                }
                LumenCheck::Outside {
                    axis_point,
                    radial,
                    radius,
                    ..
                } => {
                    self.counters.corrections += 1;
                    let back = axis_point + radial * (radius - a).max(0.0) * 0.98;
                    let s = &mut self.states[i];
                    let v = s.velocity;
                    s.velocity = v - radial * v.dot(&radial).max(0.0);
                    s.position = back;
                    self.clearance[i] = self.centre_clearance(&back);
                }
                LumenCheck::Inside(c) => {
                    self.clearance[i] = c;
                    if let Some(hw) = m.half_window {
                        let off = p - robot;
                        if off.norm() > hw {
                            self.counters.respawned += 1;
                            // Passed the robot downstream → upstream edge; fell behind
                            // upstream → downstream edge.
                            let downstream = off.dot(&tangent) > 0.0;
                            place = Some(self.edge_point(robot, downstream));
                        }
                    }
                }
            }
            if let Some(q) = place {
                let s = &mut self.states[i];
                s.position = q;
                s.velocity = flow.velocity(&q, t);
                self.clearance[i] = self.centre_clearance(&q);
            }
        }
    }
}
