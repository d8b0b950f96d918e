//! `Simulation`: the bundle a user holds — `reset`, `step`, `forward`.

use std::sync::Arc;

use crate::actuation::{Action, Currents, Field};
use crate::data::Data;
use crate::error::{SpecError, StepError};
use crate::forces::{ContactState, ForceBreakdown, Law};
use crate::geometry::{Wall, WallCache};
use crate::integrate;
use crate::math::{Real, Vec3, is_finite};
use crate::model::Model;
use crate::obstacles::{ObstacleState, ObstacleWorld};
use crate::spec::{ContactSample, Spec};
use crate::task::{Observation, Transition};

/// Speeds above this are a blow-up, not physics \[m/s\].
const MAX_SPEED: Real = 1e3;

/// What one step produced (owned, `Copy`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepOutcome {
    /// Index of this step (0-based).
    pub step: u64,
    /// Time at the end of the step \[s\].
    pub t: Real,
    /// Position at the end of the step \[m\].
    pub position: Vec3,
    /// Velocity at the end of the step \[m/s\].
    pub velocity: Vec3,
    /// The gradient applied through the step \[T/m\] (levitation added, saturated).
    pub gradient: Vec3,
    /// The gradient the controller commanded \[T/m\].
    pub command: Vec3,
    /// Reward of eq. 26.
    pub reward: Real,
    /// Distance to the target before the step \[m\].
    pub d_target_prev: Real,
    /// Distance to the target after the step \[m\].
    pub d_target: Real,
    /// The target was reached on this step.
    pub terminated: bool,
    /// Time limit reached or the robot left the vessel (never together with `terminated`).
    pub truncated: bool,
    /// The robot left through an inlet or outlet on this step.
    pub exited: bool,
    /// Every force at the end of the step.
    pub forces: ForceBreakdown,
    /// Sub-steps used.
    pub substeps: u32,
    /// The largest ‖F_c‖ at the ends of the step's sub-steps \[N\] (0: no contact).
    pub contact_max: Real,
    /// ∫‖F_c‖ dt over the step (trapezoid rule over its sub-steps) \[N·s\].
    pub contact_impulse: Real,
    /// The robot's angular velocity ω at the end of the step \[rad/s\] (zero unless the
    /// friction is on).
    pub angular_velocity: Vec3,
    /// Surface gap to the nearest obstacle at the end of the step \[m\] (+inf: none).
    pub nearest_obstacle: Real,
}

/// What one decision ([`Simulation::step_decision`]) produced.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Decision {
    /// The sum of its physics steps' rewards (eq. 26 each), in order.
    pub reward: Real,
    /// Physics steps taken: `task.control_dt / dt`, fewer when the episode ended first.
    pub steps: u64,
}

/// A model and its data: one robot in one vessel. `Send`, no global state.
#[derive(Clone, Debug)]
pub struct Simulation {
    model: Arc<Model>,
    data: Data,
    /// The rapier bodies (`None` without obstacles: nothing of them is on the hot path).
    obstacles: Option<ObstacleWorld>,
    /// The outcome of the last step (written in place: no copy per step).
    last: StepOutcome,
}

impl Simulation {
    /// Compiles the spec and resets with seed 0.
    pub fn new(spec: &Spec) -> Result<Self, SpecError> {
        Ok(Self::from_model(Arc::new(Model::compile(spec)?)))
    }

    /// A simulation over an already compiled (possibly shared) model, reset with seed 0.
    pub fn from_model(model: Arc<Model>) -> Self {
        let mut sim = Self {
            data: Data::default(),
            obstacles: None,
            last: StepOutcome::default(),
            model,
        };
        sim.reset(0);
        sim
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The shared model handle.
    pub fn model_arc(&self) -> &Arc<Model> {
        &self.model
    }

    /// The data.
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// Mutable data, e.g. to place the robot; call [`Simulation::forward`] after editing state.
    pub fn data_mut(&mut self) -> &mut Data {
        self.data.forces_valid = false;
        &mut self.data
    }

    /// Starts a new episode at the spec's start state.
    pub fn reset(&mut self, seed: u64) -> Observation {
        let m = &self.model;
        let start = m.start_for(seed);
        let target = m.target_for(seed);
        self.data = Data {
            position: start,
            velocity: m.task().start_velocity,
            seed,
            start,
            target,
            d_target: (start - target).norm(),
            wall_cache: WallCache::default(),
            contact: ContactState::default(),
            ..Data::default()
        };
        self.data.gradient = m.coils().apply(&Action::default());
        if let Some(drive) = m.drive() {
            self.data.currents = Currents::zeros(drive.system.len());
            self.data.gradient = Vec3::zeros();
        }
        self.data.nearest_obstacle = Real::INFINITY;
        self.obstacles = m
            .obstacles()
            .map(|o| ObstacleWorld::new(o.clone(), seed, m.flow(), 0.0, &start));
        self.forward();
        self.observation()
    }

    /// Evaluates every force at the current state without advancing time (like MuJoCo's
    /// `mj_forward`), stores the breakdown in `data.forces` and returns it.
    pub fn forward(&mut self) -> ForceBreakdown {
        let d = &mut self.data;
        if let Some(w) = &self.obstacles {
            d.nearest_obstacle = w.near(d.t, &d.position, &d.velocity, 0.0, &mut d.near_obstacles);
        }
        d.forces = integrate::forward(&self.model.physics(), d);
        if let Some(drive) = self.model.drive() {
            let m = &self.model;
            d.forces[Law::Magnetic] =
                integrate::coil_force(m.laws(), drive, &d.position, &d.currents);
            d.forces.total = d.forces.sum();
        }
        d.forces_valid = true;
        d.forces
    }

    /// The obstacles now (empty without obstacles): centres extrapolated from the last
    /// rapier step to the current time.
    pub fn obstacles(&self) -> Vec<ObstacleState> {
        let Some(w) = &self.obstacles else {
            return Vec::new();
        };
        let dt = self.data.t - w.time();
        w.states()
            .iter()
            .map(|s| ObstacleState {
                position: s.position + s.velocity * dt,
                ..*s
            })
            .collect()
    }

    /// The obstacle world, for its counters and model (`None` without obstacles).
    pub fn obstacle_world(&self) -> Option<&ObstacleWorld> {
        self.obstacles.as_ref()
    }

    /// What a controller sees now.
    pub fn observation(&self) -> Observation {
        let d = &self.data;
        Observation {
            t: d.t,
            step: d.step,
            position: d.position,
            velocity: d.velocity,
            fluid_velocity: d.forces.fluid_velocity,
            gradient: d.gradient,
            target: d.target,
            d_target: d.d_target,
            gap: d.forces.gap,
            wall_normal: d.forces.normal,
            contact_force: d.forces.contact_magnitude(),
        }
    }

    /// Whether the episode has ended.
    pub fn done(&self) -> bool {
        self.data.terminated || self.data.truncated
    }

    /// Advances one logged step of `dt` with `action` held through it: a commanded gradient
    /// (a bare [`Vec3`] \[T/m\]: the levitation gradient is added if on, then each component
    /// saturated) or [`Action::Applied`] (only saturated, e.g. to replay a recorded dataset
    /// exactly). Returns the step's outcome, also kept as [`Simulation::last_outcome`].
    pub fn step(&mut self, action: impl Into<Action>) -> Result<&StepOutcome, StepError> {
        let action = action.into();
        let command = action.gradient();
        if self.done() {
            return Err(StepError::EpisodeOver);
        }
        if !self.data.forces_valid {
            self.forward();
        }
        if !is_finite(&command) {
            return Err(self.failure(format!("non-finite action {:?}", command.as_slice())));
        }
        let m = &*self.model;
        let drive = m.drive();
        // The coils' field at the step's start (coil modes: the first RK4 stage's).
        let mut start_field = Field::zero();
        let gradient = match drive {
            None => {
                if let Action::Currents(_) = action {
                    return Err(self.failure(
                        "coil currents as the action need [actuation] mode = \"currents\" or \"field\"".into(),
                    ));
                }
                m.coils().apply(&action)
            }
            Some(drive) => {
                if let Action::Currents(c) = &action
                    && !c.as_slice().iter().all(|i| i.is_finite())
                {
                    return Err(self.failure(format!("non-finite currents {:?}", c.as_slice())));
                }
                let d = &self.data;
                // The units of the last step's end, if the robot is still there (bit for bit).
                let cached = (!d.coil_units.is_empty() && d.coil_units_at == d.position)
                    .then_some(d.coil_units.as_slice());
                let (currents, field) = match drive.drive(&action, &d.position, cached) {
                    Ok(c) => c,
                    Err(what) => return Err(self.failure(what)),
                };
                let d = &mut self.data;
                d.peak_current = d.peak_current.max(currents.peak());
                d.peak_power = d.peak_power.max(drive.power(&currents));
                d.currents = currents;
                d.field = field.b;
                start_field = field;
                field.gradient_along_field()
            }
        };
        let d = &mut self.data;
        let before = (d.position, d.velocity, d.t);
        if let (Some(w), Some(o)) = (&mut self.obstacles, m.obstacles()) {
            // Rapier steps at the start of its interval, so the robot sees the bodies move
            // linearly through it (docs/obstacles.md).
            if d.step.is_multiple_of(o.spec.rapier_every as u64) {
                w.step(m.flow(), d.t + o.rapier_dt, &d.position, &d.velocity);
            }
            w.near(d.t, &d.position, &d.velocity, m.dt(), &mut d.near_obstacles);
            d.forces = integrate::reevaluate(m.laws(), d);
        }
        let substeps = match drive {
            None => integrate::advance(&m.physics(), d, &gradient),
            Some(drive) => {
                let currents = d.currents;
                integrate::advance_coils(&m.physics(), d, drive, &currents, &start_field)
            }
        };
        d.command = command;
        d.gradient = gradient;
        d.step += 1;
        d.t = d.step as Real * m.dt();
        d.substeps = substeps;
        d.total_substeps += substeps as u64;
        // One test for NaN or ±inf in any of the six components (they propagate into the sum;
        // a finite overflow to inf would be a blow-up too), one for the speed.
        let sum =
            d.position.x + d.position.y + d.position.z + d.velocity.x + d.velocity.y + d.velocity.z;
        if !sum.is_finite() || d.velocity.norm_squared() > MAX_SPEED * MAX_SPEED {
            let what = format!(
                "state became non-finite or blew up (position {:?}, velocity {:?})",
                d.position.as_slice(),
                d.velocity.as_slice()
            );
            return Err(Self::failure_at(d, before, what));
        }
        if d.forces.gap < -m.radius() {
            let what = format!(
                "the robot's centre went through the wall (gap {} m)",
                d.forces.gap
            );
            return Err(Self::failure_at(d, before, what));
        }
        let d_prev = d.d_target;
        let d_now = (d.position - d.target).norm();
        // The wall contact force is the zero vector off the wall.
        let f_end = if d.forces.gap < 0.0 {
            d.forces.contact_magnitude()
        } else {
            0.0
        };
        let f_contact = match m.task().contact_sample {
            ContactSample::StepEnd => f_end,
            ContactSample::StepMax => d.step_contact_max,
        };
        let f_obstacle = self
            .obstacles
            .as_ref()
            .map(|_| d.forces[Law::Obstacle].norm());
        let judged = m.task().judge(&Transition {
            d_prev,
            d_now,
            contact_force: f_contact,
            obstacle_force: f_obstacle,
            outside: m.anatomy().exited(&d.position),
            steps: d.step,
        });
        if let Some(w) = &self.obstacles {
            if f_obstacle.is_some_and(|f| f > 0.0) {
                d.obstacle_contact_steps += 1;
            }
            d.nearest_obstacle = w.near(d.t, &d.position, &d.velocity, 0.0, &mut d.near_obstacles);
        }
        d.d_target = d_now;
        d.terminated = judged.terminated;
        d.exited = judged.exited;
        d.truncated = judged.truncated;
        // Contact anywhere inside the step counts (the step's end is its last sub-step's).
        if d.step_contact_max > 0.0 {
            d.contact_steps += 1;
        }
        if let Some(cfd) = m.flow().cfd() {
            d.flow_outside_steps += outside_grid(cfd, &d.position) as u64;
        }
        d.max_contact_force = d.max_contact_force.max(d.step_contact_max);
        d.total_reward += judged.reward;
        if judged.terminated && !judged.exited {
            d.time_to_target = Some(d.t);
        }
        // Field by field: written in place, no temporary record copied over.
        let o = &mut self.last;
        o.step = d.step - 1;
        o.t = d.t;
        o.position = d.position;
        o.velocity = d.velocity;
        o.gradient = gradient;
        o.command = command;
        o.reward = judged.reward;
        o.d_target_prev = d_prev;
        o.d_target = d_now;
        o.terminated = d.terminated;
        o.truncated = d.truncated;
        o.exited = d.exited;
        o.forces = d.forces;
        o.substeps = substeps;
        o.contact_max = d.step_contact_max;
        o.contact_impulse = d.step_contact_impulse;
        o.angular_velocity = d.angular_velocity;
        o.nearest_obstacle = d.nearest_obstacle;
        Ok(&self.last)
    }

    /// Advances one decision: `action` held for `task.control_dt / dt` physics steps
    /// ([`Simulation::step`] each), stopping early when the episode ends. Returns the
    /// decision's reward, the sum of its steps' rewards in order; the last step's outcome is
    /// [`Simulation::last_outcome`]. With `control_dt` unset (or = dt) this is one step.
    pub fn step_decision(&mut self, action: impl Into<Action>) -> Result<Decision, StepError> {
        let action = action.into();
        let k = self.model.task().decision_steps;
        let mut reward = self.step(action)?.reward;
        let mut steps = 1;
        while steps < k && !self.done() {
            reward += self.step(action)?.reward;
            steps += 1;
        }
        Ok(Decision { reward, steps })
    }

    /// The outcome of the last step (all zero before the first).
    pub fn last_outcome(&self) -> &StepOutcome {
        &self.last
    }

    fn failure(&self, what: String) -> StepError {
        let d = &self.data;
        StepError::NonFinite {
            step: d.step,
            t: d.t,
            what,
            position: d.position.into(),
            velocity: d.velocity.into(),
        }
    }

    fn failure_at(d: &mut Data, before: (Vec3, Vec3, Real), what: String) -> StepError {
        let e = StepError::NonFinite {
            step: d.step - 1,
            t: before.2,
            what,
            position: before.0.into(),
            velocity: before.1.into(),
        };
        d.truncated = true;
        e
    }
}

/// Whether `p` is outside the CFD grid (out of line: off the default step's path).
#[inline(never)]
fn outside_grid(cfd: &crate::flow::CfdField, p: &Vec3) -> bool {
    !cfd.contains(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simulation_is_send_and_sync() {
        fn assert_send<T: Send + Sync>() {}
        assert_send::<Simulation>();
    }
}
