//! The episode loop: observe → act (once per step) → step → observers.

use std::time::Instant;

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
/// sees the reset, every step and the end.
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
    loop {
        sim.step(controller.act(&obs))?;
        let out = sim.last_outcome();
        observer.step(sim, out)?;
        if out.terminated || out.truncated {
            break;
        }
        obs = sim.observation();
    }
    observer.end(sim)?;
    Ok(EpisodeResult {
        steps: sim.data().step,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}
