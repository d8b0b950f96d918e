//! One batch episode into its folder: `spec.toml`, `dataset.csv`, then `summary.json` last.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use serde::{Deserialize, Serialize};

use crate::error::RunError;
use crate::model::Model;
use crate::run::{Durability, RunOptions, StopFlag, Summary, write_run};

/// Wall-clock figures of one episode (kept in `timings.json`, out of the folder).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeTiming {
    /// Steps simulated.
    pub steps: u64,
    /// Wall-clock time of the episode loop \[s\].
    pub wall_time_s: f64,
}

/// Runs one episode of `model` (its controller built from the spec) with `seed` into `dir`:
/// the run folder `endonav run` writes ([`write_run`]), byte for byte but the summary's
/// wall-clock fields.
///
/// The files are not synced one by one (three fsyncs per episode would serialise the jobs on
/// the disk): the runner syncs the file system when the batch stops, and the resume scan
/// rejects an empty `dataset.csv`. The summary's timing fields (`wall_time_s`,
/// `steps_per_second`, `real_time_factor`) are written as 0 so that folders are
/// byte-reproducible; the real figures are returned. When `abort` is raised mid-episode the
/// episode is abandoned (an `Interrupted` I/O error) and no `dataset.csv` or summary appears.
pub fn write_episode(
    model: Arc<Model>,
    seed: u64,
    scenario: Option<&str>,
    extended: bool,
    dir: &Path,
    abort: &AtomicBool,
) -> Result<(Summary, EpisodeTiming), RunError> {
    let mut controller =
        crate::control::build(&model.spec().controller, &model).map_err(std::io::Error::other)?;
    let opts = RunOptions {
        scenario: scenario.map(str::to_string),
        seed,
        extended,
        durability: Durability::Unsynced,
        zero_timings: true,
    };
    let summary = write_run(
        model,
        controller.as_mut(),
        &opts,
        dir,
        &mut StopFlag::new(abort),
    )?;
    let timing = EpisodeTiming {
        steps: summary.steps,
        wall_time_s: summary.wall_time_s,
    };
    Ok((summary, timing))
}
