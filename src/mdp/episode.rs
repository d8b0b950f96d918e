//! The episode loop: observe → act (once per step) → step → record.

use std::time::Instant;

use crate::control::Controller;
use crate::error::RunError;
use crate::mdp::RecordSink;
use crate::sim::Simulation;

/// How an episode ended, with its counters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeResult {
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time of the loop \[s\].
    pub wall_time_s: f64,
}

/// Resets `sim` and the controller with `seed`, then steps until the episode ends, handing
/// every step to `sink`.
pub fn run_episode(
    sim: &mut Simulation,
    controller: &mut dyn Controller,
    seed: u64,
    sink: &mut dyn RecordSink,
) -> Result<EpisodeResult, RunError> {
    run_episode_observed(sim, controller, seed, sink, |_| Ok(()))
}

/// [`run_episode`], also calling `observe` with the simulation after the reset and after every
/// step (e.g. to record the obstacles; a no-op costs nothing).
pub fn run_episode_observed(
    sim: &mut Simulation,
    controller: &mut dyn Controller,
    seed: u64,
    sink: &mut dyn RecordSink,
    mut observe: impl FnMut(&Simulation) -> std::io::Result<()>,
) -> Result<EpisodeResult, RunError> {
    let start = Instant::now();
    let mut obs = sim.reset(seed);
    controller.reset(seed);
    observe(sim)?;
    loop {
        let out = sim.step(controller.act(&obs))?;
        sink.record(out)?;
        let done = out.terminated || out.truncated;
        observe(sim)?;
        if done {
            break;
        }
        obs = sim.observation();
    }
    Ok(EpisodeResult {
        steps: sim.data().step,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}
