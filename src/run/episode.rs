//! The episode loop: observe → act (once per decision) → step → observers.

use std::time::Instant;

use crate::actuation::Action;
use crate::control::Controller;
use crate::error::RunError;
use crate::run::Observer;
use crate::sim::Simulation;

/// How an episode ended, with its counters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeResult {
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time of the loop \[s\].
    pub wall_time_s: f64,
}

/// Resets `sim` and the controller with `seed`, then steps until the episode ends; `observer`
/// sees the reset, every physics step and the end. The controller is asked for an action at
/// each decision boundary only (every `task.control_dt / dt` steps, each step when unset) and
/// its action is held in between.
pub fn run_episode(
    sim: &mut Simulation,
    controller: &mut dyn Controller,
    seed: u64,
    observer: &mut dyn Observer,
) -> Result<EpisodeResult, RunError> {
    let start = Instant::now();
    let mut obs = sim.reset(seed);
    controller.reset(seed);
    observer.reset(sim)?;
    let k = sim.model().task().decision_steps;
    // Steps left in the current decision (a counter compare per step, nothing more).
    let mut left = 0u64;
    let mut action = Action::default();
    loop {
        if left == 0 {
            action = controller.act(&obs);
            left = k;
        }
        left -= 1;
        sim.step(action)?;
        let out = sim.last_outcome();
        observer.step(sim, out)?;
        if out.terminated || out.truncated {
            break;
        }
        if left == 0 {
            obs = sim.observation();
        }
    }
    observer.end(sim)?;
    Ok(EpisodeResult {
        steps: sim.data().step,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}
