//! The task sections of the spec: start, target, time limit (`[task]`) and the reward
//! weights of eq. 26 (`[reward]`).

use serde::{Deserialize, Serialize};

/// A point in the spec: `[x, y, z]` \[m\], `"auto"` or `"random"`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PointSpec {
    /// A fixed point \[m\].
    At([f64; 3]),
    /// A keyword.
    Named(PointKeyword),
}

/// Point keywords.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointKeyword {
    /// The anatomy's default: for a start 2 % along the inlet branch; for a target 90 % along
    /// the longest root-to-outlet path (the paper's tube: x = 0.01 m and x = 0.45 m on the axis).
    Auto,
    /// A point on the centerline drawn from the episode seed (uniform in arc length, at least
    /// `task.random_margin` from the branch ends).
    Random,
}

/// The episode: where the robot starts, where it should go, how long it may take.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TaskSpec {
    /// Start position of the centre \[m\]: `[x, y, z]`, `"auto"` (2 % along the inlet branch)
    /// or `"random"` (on the centerline, from the seed).
    pub start: PointSpec,
    /// Start velocity \[m/s\].
    pub start_velocity: [f64; 3],
    /// Target point \[m\] (Section V-F: (0.45, 0, 0.0015)): `[x, y, z]`, `"auto"` (90 % along
    /// the longest path of the centerline) or `"random"`.
    pub target: PointSpec,
    /// Target radius: reached when d_target < this \[m\] (eq. 26: 5e-4).
    pub target_radius: f64,
    /// Time limit \[s\]; the episode is truncated when it is reached.
    pub duration: f64,
    /// Random starts and targets keep at least this distance from branch ends, or a quarter
    /// of the branch's length where that is less (a branch shorter than four margins keeps
    /// its middle half) \[m\].
    pub random_margin: f64,
    /// A random target keeps at least this straight-line distance from the start \[m\]
    /// (unset: 4 × `target_radius`).
    pub random_separation: Option<f64>,
    /// What leaving the vessel through an open end does to the episode: `"truncate"` (the
    /// default, as at the time limit) or `"terminate"` (a failure: a TD learner must not
    /// bootstrap through it; docs/python.md).
    pub exit: ExitRule,
    /// The control period \[s\]: a controller's action is held for `control_dt / dt`
    /// physics steps and their rewards summed into one decision (unset: `dt`, the paper's
    /// one action per physics step). It must be a multiple of the physics step `dt` within
    /// 1e-9 relative (docs/python.md, "Control rate").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control_dt: Option<f64>,
}

/// How an episode ends when the robot leaves the vessel (`task.exit`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExitRule {
    /// Truncated, like the time limit (the first wave's behaviour).
    #[default]
    Truncate,
    /// Terminated, like reaching the target: the episode's last state has no future.
    Terminate,
}

impl Default for TaskSpec {
    fn default() -> Self {
        Self {
            start: PointSpec::At([0.01, 0.0, 1.5e-3]),
            start_velocity: [0.0; 3],
            target: PointSpec::At([0.45, 0.0, 1.5e-3]),
            target_radius: 5e-4,
            duration: 5.0,
            random_margin: 5e-3,
            random_separation: None,
            exit: ExitRule::Truncate,
            control_dt: None,
        }
    }
}

/// Reward weights of eq. 26.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RewardSpec {
    /// Weight of the progress Δd \[1/m\] (5000).
    pub progress: f64,
    /// Weight of the contact force ‖F_c‖ \[1/N\] (1e6).
    pub contact: f64,
    /// Bonus on the step the target is reached \[-\] (5000).
    pub bonus: f64,
    /// Weight of the robot–obstacle contact force \[1/N\] (0: the paper's reward).
    pub obstacle_contact: f64,
    /// Which ‖F_c‖ of a step the contact term penalizes. Unset: `"step_end"` (the paper's)
    /// with `physics.model = "paper"`, `"step_max"` with `"near_wall"`
    /// ([`crate::spec::Spec::contact_sample`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_force: Option<ContactSample>,
    /// Subtracted from the reward of the step on which the robot leaves the vessel \[-\] (0:
    /// the paper's reward).
    pub exit_penalty: f64,
}

/// Which contact force of a logged step the reward's contact term reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactSample {
    /// ‖F_c‖ at the end of the step (eq. 26 as the paper samples it; an impact that begins
    /// and ends inside one step is not seen).
    StepEnd,
    /// The largest ‖F_c‖ at the ends of the step's sub-steps (every impact is seen).
    StepMax,
}

impl Default for RewardSpec {
    fn default() -> Self {
        Self {
            progress: 5000.0,
            contact: 1e6,
            bonus: 5000.0,
            obstacle_contact: 0.0,
            contact_force: None,
            exit_penalty: 0.0,
        }
    }
}
