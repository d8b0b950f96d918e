//! `ObstacleWorld`: the bodies, their flow coupling, recycling and the travelling window.
//!
//! Every body's state lives here; only the bodies that may touch the wall or another body
//! during the coming rapier step are rapier bodies (`RapierSet`), the others move as rapier
//! would move a body without contacts (docs/obstacles.md, "Cost").

use std::sync::Arc;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d_f64::prelude::RigidBodyHandle;

use crate::flow::FlowField;
use crate::forces::NearObstacle;
use crate::geometry::{Anatomy, Wall, WallCache};
use crate::math::{MIN_VAL, Real, Vec3};
use crate::obstacles::model::EXACT_CHECK;
use crate::obstacles::near::{NearCache, scan};
use crate::obstacles::rapier_set::RapierSet;
use crate::obstacles::wall::SegmentRef;
use crate::obstacles::{LumenCheck, ObstacleModel};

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
    /// Nearest centerline segment at the last lumen check.
    seg: Vec<Option<SegmentRef>>,
    /// Scratch: whether each body needs rapier this step; whether a free body's whole step
    /// is proven inside its segment's tube; the swept extent along x of each body.
    need: Vec<bool>,
    proven: Vec<bool>,
    sweep: Vec<(Real, Real)>,
    /// Scratch: centre \[m\] and radius \[m\] of each body's swept ball.
    swept: Vec<(Vec3, Real)>,
    /// Scratch: the bodies' centres \[m\] and the flow velocity there \[m/s\], evaluated
    /// together (per-time work of the field done once).
    centres: Vec<Vec3>,
    flow_u: Vec<Vec3>,
    /// Bodies sorted by the start of their swept extent (kept between steps: nearly sorted).
    order: Vec<u32>,
    near: NearCache,
    /// Each body's wall-query cache (a mesh anatomy's own wall; empty otherwise).
    wall_caches: Vec<WallCache>,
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
        w.seg = self.seg.clone();
        w.order = self.order.clone();
        w.near = self.near.clone();
        w.wall_caches = self.wall_caches.clone();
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
        w.proven = vec![false; w.states.len()];
        w.sweep = vec![(0.0, 0.0); w.states.len()];
        w.swept = vec![(Vec3::zeros(), 0.0); w.states.len()];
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
            seg: Vec::new(),
            need: Vec::new(),
            proven: Vec::new(),
            sweep: Vec::new(),
            swept: Vec::new(),
            centres: Vec::new(),
            flow_u: Vec::new(),
            order: Vec::new(),
            near: NearCache::default(),
            wall_caches: Vec::new(),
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
            w.seg.push(None);
            w.need.push(false);
            w.proven.push(false);
            w.sweep.push((0.0, 0.0));
            w.swept.push((Vec3::zeros(), 0.0));
            w.order.push(i as u32);
            w.wall_caches.push(WallCache::default());
        }
        for i in 0..w.states.len() {
            w.fit_inside(i);
            w.locate(i);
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

    /// Refreshes body `i`'s clearance from the inscribed wall (0 when not inside) and
    /// nearest segment.
    fn locate(&mut self, i: usize) {
        let (c, seg) = self.model.wall.check_segment(&self.states[i].position, 0.0);
        self.clearance[i] = match c {
            LumenCheck::Inside(c) => c,
            _ => 0.0,
        };
        self.seg[i] = seg;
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
            let (b, s) = match (m.half_window, m.wall.project(robot)) {
                (Some(hw), Some(pr)) => {
                    let off = self.rng.random_range(-hw..hw);
                    m.wall.walk(pr.branch, pr.s, off, a, &mut self.rng)
                }
                _ => {
                    // Whole vessel: a branch in proportion to its length.
                    let total = m.wall.total_length();
                    let mut x = self.rng.random_range(0.0..total.max(MIN_VAL));
                    let mut pick = (0, 0.0);
                    for (i, br) in m.wall.centerline().branches.iter().enumerate() {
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
        let (b, s) = match (m.half_window, m.wall.project(robot)) {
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
        self.centres.clear();
        self.centres.extend(self.states.iter().map(|s| s.position));
        flow.velocities(&self.centres, t, &mut self.flow_u);
        let a = m.geometry.bounding_radius();
        let lip = 1.0 + m.wall.radius_slope;
        for (((s, u), cache), &clear) in self
            .states
            .iter_mut()
            .zip(&self.flow_u)
            .zip(self.wall_caches.iter_mut())
            .zip(&self.clearance)
        {
            let p = s.position;
            // Drag toward the flow, exact for constant u over h (stable for h ≫ τ).
            let u_eff = u + drift;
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
            // The centerline's inscribed tube lies inside the lumen: a body whose clearance
            // from it stays above its bounding radius through the step cannot touch the wall.
            if let Some(wall) = &m.mesh_wall
                && clear - lip * v_new.norm() * h <= a
            {
                v_new = wall_constraint(wall, &p, &v_new, a, h, cache);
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
    /// `h` \[s\] at their current velocities, and in `proven` the free bodies whose whole
    /// step stays inside their segment's tube (docs/obstacles.md, "Cost").
    fn mark_active(&mut self, h: Real) {
        let m = &self.model;
        let wall = &m.wall;
        let a = m.geometry.bounding_radius();
        // Rapier creates contacts within its prediction distance of a surface only: a body
        // kept farther than that from the wall and the other bodies through its whole step is
        // moved by rapier exactly as a free body is (x + v h). Four times that distance of
        // margin covers it with room for rounding.
        let margin = 4.0 * RapierSet::prediction_distance(m);
        let lip = 1.0 + wall.radius_slope;
        for (i, s) in self.states.iter().enumerate() {
            let travel = s.velocity.norm() * h;
            // Active bodies stay active until twice the margin is clear (no flip-flop).
            let factor = if self.handles[i].is_some() { 2.0 } else { 1.0 };
            self.proven[i] = false;
            self.need[i] = match self.seg[i] {
                Some(sg) => {
                    // Both ends of the straight step within the segment's tube, shrunk by
                    // the body and the margin: so is the whole step (convexity).
                    let end = s.position + s.velocity * h;
                    let (d, u1, r) = wall.segment_tube(sg, &s.position, &end);
                    let free = d <= r - a - factor * margin;
                    self.proven[i] = free && (0.0..=1.0).contains(&u1);
                    !free
                }
                // The clearance shrinks at most (1 + |dR/ds|) × the travel.
                None => self.clearance[i] < factor * (lip * travel + a + margin),
            };
            // The anatomy's own wall is met through its query: rapier only for body pairs
            // (the proof above still spares the lumen check).
            if m.mesh_wall.is_some() {
                self.need[i] = false;
            }
            // Swept ball of the step: centre at mid-travel, radius a + travel / 2 + margin.
            let mid = s.position + s.velocity * (0.5 * h);
            let rho = a + 0.5 * travel + margin;
            self.sweep[i] = (mid.x - rho, mid.x + rho);
            self.swept[i] = (mid, rho);
        }
        // Insertion sort of the previous order: nearly sorted, so about linear.
        let key = |i: u32| (self.sweep[i as usize].0, i);
        for k in 1..self.order.len() {
            let cur = self.order[k];
            let kc = key(cur);
            let mut j = k;
            while j > 0 && {
                let kp = key(self.order[j - 1]);
                kp.0.total_cmp(&kc.0).then(kp.1.cmp(&kc.1)).is_gt()
            } {
                self.order[j] = self.order[j - 1];
                j -= 1;
            }
            self.order[j] = cur;
        }
        let contact = 2.0 * a + margin;
        for k in 0..self.order.len() {
            let i = self.order[k] as usize;
            let end = self.sweep[i].1;
            let si = &self.states[i];
            for &j in &self.order[k + 1..] {
                let j = j as usize;
                if self.sweep[j].0 > end {
                    break;
                }
                // Disjoint swept balls cannot meet.
                let (ci, ri) = self.swept[i];
                let (cj, rj) = self.swept[j];
                if (cj - ci).norm_squared() > (ri + rj) * (ri + rj) {
                    continue;
                }
                let sj = &self.states[j];
                // Closest approach over [0, h] of the two centres moving linearly.
                let dp = sj.position - si.position;
                let dv = sj.velocity - si.velocity;
                let s = (-dp.dot(&dv) / dv.norm_squared().max(MIN_VAL)).clamp(0.0, h);
                if (dp + dv * s).norm() < contact {
                    self.need[i] = true;
                    self.need[j] = true;
                }
            }
        }
        for (p, n) in self.proven.iter_mut().zip(&self.need) {
            *p &= !*n;
        }
    }

    /// Recycling, window re-spawning and lumen corrections after a rapier step; refreshes
    /// every body's clearance.
    fn keep_in_vessel(&mut self, flow: &dyn FlowField, t: Real, robot: &Vec3) {
        let m = self.model.clone();
        if let Some(wall) = &m.mesh_wall {
            return self.keep_in_mesh(wall, flow, t, robot);
        }
        let a = m.geometry.bounding_radius();
        let tangent = m
            .wall
            .project(robot)
            .map(|p| p.tangent)
            .unwrap_or_else(Vec3::x);
        for i in 0..self.states.len() {
            let p = self.states[i].position;
            let mut place = None;
            let check = if self.proven[i] {
                // Free, and its whole step inside its segment's tube: still inside.
                LumenCheck::Inside(self.clearance[i])
            } else {
                let (c, seg) = m.wall.check_segment(&p, 0.0);
                self.seg[i] = seg;
                c
            };
            match check {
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
                    self.locate(i);
                }
                LumenCheck::Inside(c) => {
                    if !self.proven[i] {
                        self.clearance[i] = c;
                    }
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
                self.locate(i);
            }
        }
    }
}

impl ObstacleWorld {
    /// [`keep_in_vessel`](Self::keep_in_vessel) against a mesh anatomy's own wall: a body
    /// that left through an opening is recycled at the window's upstream edge; one not well
    /// inside the centerline's inscribed tube (clearance above its bounding radius) whose
    /// centre came nearer the wall than half its bounding radius (a body–body push in rapier
    /// can do that) is moved back along the wall normal (the smooth wall's, then the exact
    /// facets' near the wall); one that left the window is re-spawned at its other edge,
    /// inside the same wall.
    fn keep_in_mesh(&mut self, wall: &Anatomy, flow: &dyn FlowField, t: Real, robot: &Vec3) {
        let m = self.model.clone();
        let tangent = m
            .wall
            .project(robot)
            .map(|p| p.tangent)
            .unwrap_or_else(Vec3::x);
        for i in 0..self.states.len() {
            let p = self.states[i].position;
            let mut place = None;
            if wall.exited(&p) {
                self.counters.recycled += 1;
                place = Some(self.edge_point(robot, true));
            } else {
                // Checked against the wall unless proven inside the centerline's inscribed
                // tube through the step, or well inside it now.
                if !self.proven[i] {
                    self.locate(i);
                }
                if !self.proven[i]
                    && self.clearance[i] <= m.geometry.bounding_radius()
                    && self.fit_inside(i)
                {
                    self.counters.corrections += 1;
                }
                if let Some(hw) = m.half_window {
                    let off = self.states[i].position - robot;
                    if off.norm() > hw {
                        self.counters.respawned += 1;
                        let downstream = off.dot(&tangent) > 0.0;
                        place = Some(self.edge_point(robot, downstream));
                    }
                }
            }
            if let Some(q) = place {
                // The states run one rapier step h ahead of the robot, whose observers
                // (`Simulation::obstacles`, obstacles.csv) extrapolate back by up to h: a
                // re-entered body starts h of travel downstream of its entry point, so that
                // the extrapolation stays inside too.
                let v = flow.velocity(&q, t);
                let s = &mut self.states[i];
                s.position = q + v * m.rapier_dt;
                s.velocity = v;
                self.wall_caches[i] = WallCache::default();
                self.fit_inside(i);
                self.locate(i);
            }
        }
    }

    /// With a mesh anatomy's own wall, moves body `i` back into the lumen when its centre is
    /// nearer the wall than half its bounding radius (smooth wall, and the exact facets within
    /// [`EXACT_CHECK`] of the wall), cancelling its velocity into the wall; returns whether it
    /// moved. Nothing without a mesh wall.
    fn fit_inside(&mut self, i: usize) -> bool {
        let m = self.model.clone();
        let Some(wall) = &m.mesh_wall else {
            return false;
        };
        let c_min = 0.5 * m.geometry.bounding_radius();
        let cache = &mut self.wall_caches[i];
        let s = &mut self.states[i];
        let mut moved = false;
        // A far sample proves both walls farther than `c_min` (the smooth wall's far proof is
        // the facets' beyond `c_min` plus its slack, `VesselMesh::query_within`).
        let w = wall.query_within(&s.position, c_min, cache);
        if !w.far && w.distance < c_min && w.distance.is_finite() {
            s.position += w.normal * (c_min - w.distance);
            moved = true;
        }
        // The exact facets too where the wall model may be off by more than the margin left
        // (and within [`EXACT_CHECK`], as on meshes without the error terms).
        if !w.far
            && w.distance < EXACT_CHECK
            && (moved || w.distance < c_min + wall.model_error(&s.position, cache))
        {
            // Far beyond half the check's distance (a far proof there keeps the facets'
            // candidate lists, `VesselMesh::query_facets_within`): not within `c_min`.
            let e = wall.query_exact_within(&s.position, c_min.max(0.5 * EXACT_CHECK), cache);
            if !e.far && e.distance < c_min && e.distance.is_finite() {
                s.position += e.normal * (c_min - e.distance);
                moved = true;
            }
        }
        if moved {
            let n = wall.query_within(&s.position, EXACT_CHECK, cache).normal;
            let vn = s.velocity.dot(&n);
            if vn < 0.0 {
                s.velocity -= n * vn;
            }
        }
        moved
    }
}

/// A body's velocity `v` \[m/s\] at `p` \[m\] after the wall's contact over a step of `h`
/// \[s\]: the component into the wall is cut so that its bounding sphere (radius `a` \[m\])
/// ends the step no deeper than touching the anatomy's wall (inelastic and frictionless, as
/// rapier's wall collider was: restitution 0, friction 0).
#[inline]
fn wall_constraint(
    wall: &Anatomy,
    p: &Vec3,
    v: &Vec3,
    a: Real,
    h: Real,
    cache: &mut WallCache,
) -> Vec3 {
    let reach = 2.0 * a + v.norm() * h;
    let w = wall.query_within(p, reach, cache);
    if w.far || !w.distance.is_finite() {
        return *v;
    }
    let end = w.distance - a + h * v.dot(&w.normal);
    if end < 0.0 {
        v + w.normal * (-end / h)
    } else {
        *v
    }
}
