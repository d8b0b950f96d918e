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
    let start = Instant::now();
    let mut obs = sim.reset(seed);
    controller.reset(seed);
    let direct = controller.applies_gradient_directly();
    loop {
        let action = controller.act(&obs);
        let out = if direct {
            sim.step_applied_ref(action)?
        } else {
            sim.step_ref(action)?
        };
        sink.record(out)?;
        if out.terminated || out.truncated {
            break;
        }
        obs = sim.observation();
    }
    Ok(EpisodeResult {
        steps: sim.data().step,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}
