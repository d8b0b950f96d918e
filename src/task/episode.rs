//! The task of an episode, compiled from `[task]` and `[reward]`: where it starts, where it
//! should go, when it ends, and what each step earns.

use crate::error::SpecError;
use crate::geometry::{Anatomy, Wall};
use crate::math::{Real, Vec3};
use crate::spec::{ContactSample, ExitRule, PointKeyword, PointSpec, RewardSpec, TaskSpec};
use crate::task::{
    PointChoice, Stream, along_inlet, along_longest_path, random_draw, random_point, reward,
};

/// How one step ended, as the task judges it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Judgement {
    /// The step's reward (eq. 26, less the obstacle-contact term when obstacles exist).
    pub reward: Real,
    /// The target was reached, or the robot left the vessel with `task.exit = "terminate"`:
    /// the episode terminates.
    pub terminated: bool,
    /// The time limit was reached, or the robot left the vessel with `task.exit =
    /// "truncate"` (never with `terminated`).
    pub truncated: bool,
    /// The robot left through an inlet or outlet (and did not reach the target).
    pub exited: bool,
}

/// What one step did, as the task needs to know it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// Distance to the target before the step \[m\].
    pub d_prev: Real,
    /// Distance to the target after it \[m\].
    pub d_now: Real,
    /// ‖F_c‖ the reward penalizes \[N\]: at the end of the step, or the step's largest
    /// (`reward.contact_force`); 0 off the wall.
    pub contact_force: Real,
    /// ‖robot–obstacle force‖ at the end of the step \[N\] (`None` without obstacles).
    pub obstacle_force: Option<Real>,
    /// The robot is past an inlet or outlet.
    pub outside: bool,
    /// Steps taken, this one included.
    pub steps: u64,
}

/// Default `task.random_separation`, in target radii: a random target at least 4 target radii
/// from the start (no episode that starts inside its target).
pub const RANDOM_SEPARATION_RADII: Real = 4.0;

/// Draws of a random target before the farthest one is kept.
pub const SEPARATION_DRAWS: u32 = 64;

/// The compiled task.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// Start position \[m\] (or drawn per episode).
    pub start: PointChoice,
    /// Start velocity \[m/s\].
    pub start_velocity: Vec3,
    /// Target \[m\] (or drawn per episode).
    pub target: PointChoice,
    /// Target radius \[m\].
    pub target_radius: Real,
    /// Steps until the time limit.
    pub max_steps: u64,
    /// Random points keep this far from branch ends \[m\].
    pub random_margin: Real,
    /// A random target keeps at least this distance from a random start \[m\].
    pub random_separation: Real,
    /// Reward weights (eq. 26).
    pub reward: RewardSpec,
    /// Which contact force of a step the reward penalizes (`Spec::contact_sample`).
    pub contact_sample: ContactSample,
    /// Whether leaving the vessel terminates (else truncates) the episode.
    pub exit_terminates: bool,
    /// Physics steps per decision: a controller's action is held this many steps
    /// (`task.control_dt / dt`; 1 when unset, the paper's).
    pub decision_steps: u64,
    /// `task.control_dt` as the spec sets it \[s\] (`None`: unset, one decision per step).
    pub control_dt: Option<Real>,
}

/// Relative tolerance within which `task.control_dt` must be a multiple of `dt`.
pub const CONTROL_DT_TOLERANCE: Real = 1e-9;

/// Physics steps per decision for `task.control_dt = control_dt` \[s\] and the physics step
/// `dt` \[s\]: refused (naming the key and the value) unless it is a positive finite multiple
/// of `dt` within [`CONTROL_DT_TOLERANCE`] relative.
pub fn decision_steps(control_dt: Real, dt: Real) -> Result<u64, SpecError> {
    let bad = |reason: String| SpecError::invalid("task.control_dt", control_dt, &reason);
    if !(control_dt.is_finite() && control_dt > 0.0) {
        return Err(bad(format!(
            "must be a positive multiple of the physics step dt = {dt} s"
        )));
    }
    let k = (control_dt / dt).round();
    if k < 1.0 || (k * dt - control_dt).abs() > CONTROL_DT_TOLERANCE * control_dt {
        let near = (k.max(1.0)) * dt;
        return Err(bad(format!(
            "is not a multiple of the physics step dt = {dt} s (within 1e-9 relative; the nearest is {near} s)"
        )));
    }
    if k > u32::MAX as Real {
        return Err(bad(format!("is more than {} physics steps", u32::MAX)));
    }
    Ok(k as u64)
}

impl Task {
    /// Compiles `task` and `reward` (its contact force read as `contact_sample`) for a robot
    /// of radius `robot_radius` \[m\] in `anatomy`, stepped at `dt` \[s\]: fixed starts must
    /// hold the robot inside the lumen, fixed targets must be inside it.
    pub fn compile(
        task: &TaskSpec,
        reward: &RewardSpec,
        contact_sample: ContactSample,
        anatomy: &Anatomy,
        robot_radius: Real,
        dt: Real,
    ) -> Result<Self, SpecError> {
        let r = robot_radius;
        let start = match task.start {
            PointSpec::At(p) => PointChoice::Fixed(Vec3::from(p)),
            // At least a robot diameter inside the inlet plane.
            PointSpec::Named(PointKeyword::Auto) => {
                PointChoice::Fixed(along_inlet(anatomy, 0.02, 2.0 * r))
            }
            PointSpec::Named(PointKeyword::Random) => PointChoice::Random,
        };
        let target = match task.target {
            PointSpec::At(p) => PointChoice::Fixed(Vec3::from(p)),
            PointSpec::Named(PointKeyword::Auto) => {
                PointChoice::Fixed(along_longest_path(anatomy, 0.9))
            }
            PointSpec::Named(PointKeyword::Random) => PointChoice::Random,
        };
        if let PointChoice::Fixed(p) = start
            && !anatomy.contains(&p, r)
        {
            return Err(SpecError::invalid(
                "task.start",
                format!("[{}, {}, {}]", p.x, p.y, p.z),
                &format!(
                    "the robot (radius {r} m) centred there is not inside the vessel's lumen{}",
                    anatomy.describe()
                ),
            ));
        }
        if let PointChoice::Fixed(p) = target
            && !anatomy.contains(&p, 0.0)
        {
            return Err(SpecError::invalid(
                "task.target",
                format!("[{}, {}, {}]", p.x, p.y, p.z),
                &format!("not inside the vessel's lumen{}", anatomy.describe()),
            ));
        }
        Ok(Self {
            start,
            start_velocity: Vec3::from(task.start_velocity),
            target,
            target_radius: task.target_radius,
            max_steps: (task.duration / dt).round().max(1.0) as u64,
            random_margin: task.random_margin,
            random_separation: task
                .random_separation
                .unwrap_or(RANDOM_SEPARATION_RADII * task.target_radius),
            reward: reward.clone(),
            contact_sample,
            exit_terminates: task.exit == ExitRule::Terminate,
            decision_steps: match task.control_dt {
                None => 1,
                Some(c) => decision_steps(c, dt)?,
            },
            control_dt: task.control_dt,
        })
    }

    /// The start point of the episode with this seed \[m\].
    pub fn start_for(&self, anatomy: &Anatomy, seed: u64) -> Vec3 {
        match self.start {
            PointChoice::Fixed(p) => p,
            PointChoice::Random => random_point(anatomy, seed, Stream::Start, self.random_margin),
        }
    }

    /// The target of the episode with this seed \[m\]. A random target is drawn again (up to
    /// 64 times, `SEPARATION_DRAWS`, then the farthest draw is kept) while it lies closer than
    /// `random_separation` to the start.
    pub fn target_for(&self, anatomy: &Anatomy, seed: u64) -> Vec3 {
        match self.target {
            PointChoice::Fixed(p) => p,
            PointChoice::Random => {
                let start = self.start_for(anatomy, seed);
                let mut best = (Real::NEG_INFINITY, start);
                for draw in 0..SEPARATION_DRAWS {
                    let p = random_draw(anatomy, seed, Stream::Target, self.random_margin, draw);
                    let d = (p - start).norm();
                    if d >= self.random_separation {
                        return p;
                    }
                    if d > best.0 {
                        best = (d, p);
                    }
                }
                best.1
            }
        }
    }

    /// The reward and the end of episode for one step: eq. 26 (and the obstacle-contact
    /// term, and `reward.exit_penalty` on leaving), terminated on reaching the target,
    /// truncated at the time limit, on leaving the vessel truncated or terminated by
    /// `task.exit`.
    #[inline]
    pub fn judge(&self, s: &Transition) -> Judgement {
        let (mut r, reached) = reward(
            &self.reward,
            s.d_prev,
            s.d_now,
            s.contact_force,
            self.target_radius,
        );
        if let Some(f) = s.obstacle_force {
            r -= self.reward.obstacle_contact * f;
        }
        let exited = s.outside && !reached;
        if exited && self.reward.exit_penalty != 0.0 {
            r -= self.reward.exit_penalty;
        }
        let failed = exited && self.exit_terminates;
        Judgement {
            reward: r,
            terminated: reached || failed,
            truncated: !reached && !failed && (s.outside || s.steps >= self.max_steps),
            exited,
        }
    }
}
