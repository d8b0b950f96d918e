//! `summary.json`: one episode's outcome, and what is needed to reproduce it.

use serde::{Deserialize, Serialize};

use crate::run::EpisodeResult;
use crate::sim::Simulation;

/// The episode summary written next to `dataset.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Steps recorded (rows of `dataset.csv`).
    pub steps: u64,
    /// Simulated time \[s\].
    pub sim_time_s: f64,
    /// The target was reached.
    pub reached_target: bool,
    /// Time at which it was reached \[s\], null otherwise.
    pub time_to_target_s: Option<f64>,
    /// Ended by reaching the target.
    pub terminated: bool,
    /// Ended by the time limit or by leaving the vessel.
    pub truncated: bool,
    /// Left through an inlet or outlet.
    pub exited: bool,
    /// Steps that ended in wall contact.
    pub contact_steps: u64,
    /// Largest ‖F_c‖ at the end of a step \[N\].
    pub max_contact_force_n: f64,
    /// Steps that ended touching an obstacle (absent without obstacles).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_contact_steps: Option<u64>,
    /// Obstacle bodies whose centre was projected back into the lumen (absent without
    /// obstacles).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_corrections: Option<u64>,
    /// Steps that ended with the robot outside the CFD grid, where the fluid velocity is zero
    /// (absent unless `[flow] profile = "cfd"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flow_outside_steps: Option<u64>,
    /// The largest |coil current| of the episode \[A\] (coil modes only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_current_a: Option<f64>,
    /// The largest total coil power Σ R I² of the episode \[W\] (coil modes only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_power_w: Option<f64>,
    /// Sum of rewards.
    pub total_reward: f64,
    /// `task.control_dt`, the control period \[s\] (absent when unset: one decision per
    /// step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control_dt_s: Option<f64>,
    /// Decisions taken: actions chosen, each held for `control_dt / dt` steps (the last may be
    /// cut short by the episode's end); absent when `task.control_dt` is unset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decisions: Option<u64>,
    /// Start position \[m\].
    pub start_position: [f64; 3],
    /// Final position \[m\].
    pub final_position: [f64; 3],
    /// Final velocity \[m/s\].
    pub final_velocity: [f64; 3],
    /// Target \[m\].
    pub target: [f64; 3],
    /// Target radius \[m\].
    pub target_radius_m: f64,
    /// Distance to the target at the end \[m\].
    pub final_d_target_m: f64,
    /// Wall-clock time of the episode loop \[s\].
    pub wall_time_s: f64,
    /// Steps per wall-clock second.
    pub steps_per_second: f64,
    /// Simulated seconds per wall-clock second.
    pub real_time_factor: f64,
    /// Mean RK4 sub-steps per logged step.
    pub mean_substeps: f64,
    /// Scenario preset, if one was used.
    pub scenario: Option<String>,
    /// Seed.
    pub seed: u64,
    /// Logged step \[s\].
    pub dt: f64,
    /// Whether `dataset.csv` has the extended columns.
    pub extended: bool,
    /// The crate version that wrote this.
    pub endonav_version: String,
    /// The complete spec, next to this file.
    pub spec_file: String,
    /// The dataset, next to this file.
    pub dataset_file: String,
    /// The run was stopped by a signal and kept what it had (`endonav run --keep-partial`):
    /// `dataset.csv` holds the steps up to the stop. Absent (false) otherwise.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub interrupted: bool,
}

impl Summary {
    /// The summary of the episode `sim` has just finished.
    pub fn of(
        sim: &Simulation,
        run: &EpisodeResult,
        scenario: Option<&str>,
        extended: bool,
    ) -> Self {
        let m = sim.model();
        let d = sim.data();
        let wall = run.wall_time_s.max(1e-9);
        Self {
            steps: d.step,
            sim_time_s: d.t,
            reached_target: d.terminated && !d.exited,
            time_to_target_s: d.time_to_target,
            terminated: d.terminated,
            truncated: d.truncated,
            exited: d.exited,
            contact_steps: d.contact_steps,
            max_contact_force_n: d.max_contact_force,
            obstacle_contact_steps: sim.obstacle_world().map(|_| d.obstacle_contact_steps),
            obstacle_corrections: sim.obstacle_world().map(|w| w.counters().corrections),
            flow_outside_steps: m.flow().cfd().map(|_| d.flow_outside_steps),
            peak_current_a: m.drive().map(|_| d.peak_current),
            peak_power_w: m.drive().map(|_| d.peak_power),
            total_reward: d.total_reward,
            control_dt_s: m.task().control_dt,
            decisions: m
                .task()
                .control_dt
                .map(|_| d.step.div_ceil(m.task().decision_steps)),
            start_position: d.start.into(),
            final_position: d.position.into(),
            final_velocity: d.velocity.into(),
            target: d.target.into(),
            target_radius_m: m.task().target_radius,
            final_d_target_m: d.d_target,
            wall_time_s: run.wall_time_s,
            steps_per_second: d.step as f64 / wall,
            real_time_factor: d.t / wall,
            mean_substeps: d.total_substeps as f64 / (d.step.max(1)) as f64,
            scenario: scenario.map(str::to_string),
            seed: d.seed,
            dt: m.dt(),
            extended,
            endonav_version: env!("CARGO_PKG_VERSION").to_string(),
            spec_file: "spec.toml".into(),
            dataset_file: "dataset.csv".into(),
            interrupted: false,
        }
    }
}
