//! One batch episode into its folder: `spec.toml`, `dataset.csv`, then `summary.json` last.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};

use crate::error::RunError;
use crate::mdp::{AtomicFile, DatasetWriter, RecordSink, Summary, run_episode};
use crate::model::Model;
use crate::sim::{Simulation, StepOutcome};

/// Wall-clock figures of one episode (kept in `timings.json`, out of the folder).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EpisodeTiming {
    /// Steps simulated.
    pub steps: u64,
    /// Wall-clock time of the episode loop \[s\].
    pub wall_time_s: f64,
}

/// Checks an abort flag every few thousand steps and stops the episode (an I/O error of kind
/// `Interrupted`); the dataset's temporary file is then removed, so nothing half-written stays.
struct Abortable<'a, S> {
    inner: S,
    abort: &'a AtomicBool,
    count: u32,
}

impl<S: RecordSink> RecordSink for Abortable<'_, S> {
    #[inline]
    fn record(&mut self, out: &StepOutcome) -> std::io::Result<()> {
        self.count = self.count.wrapping_add(1);
        if self.count.is_multiple_of(4096) && self.abort.load(Ordering::Relaxed) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::Interrupted,
                "episode abandoned",
            ));
        }
        self.inner.record(out)
    }
}

/// Runs one episode of `model` (its controller built from the spec) with `seed` into `dir`.
///
/// Files are written atomically in the order `spec.toml`, `dataset.csv`, `summary.json`, so a
/// complete `summary.json` means a complete folder. They are not synced one by one (three
/// fsyncs per episode would serialise the jobs on the disk): the runner syncs the file system
/// when the batch stops, and the resume scan rejects an empty `dataset.csv`. The summary's timing fields
/// (`wall_time_s`, `steps_per_second`, `real_time_factor`) are written as 0 so that folders
/// are byte-reproducible; the real figures are returned. When `abort` is raised mid-episode the
/// episode is abandoned (an `Interrupted` I/O error) and no `dataset.csv` or summary appears.
pub fn write_episode(
    model: Arc<Model>,
    spec_toml: &str,
    seed: u64,
    scenario: Option<&str>,
    extended: bool,
    dir: &Path,
    abort: &AtomicBool,
) -> Result<(Summary, EpisodeTiming), RunError> {
    std::fs::create_dir_all(dir)?;
    AtomicFile::write_all_unsynced(&dir.join("spec.toml"), spec_toml.as_bytes())?;
    let mut controller = model
        .spec()
        .controller
        .build_shared(&model)
        .map_err(std::io::Error::other)?;
    let mut sim = Simulation::from_model(model);
    let file = AtomicFile::create(&dir.join("dataset.csv"))?;
    let mut sink = Abortable {
        inner: DatasetWriter::new(file, extended)?,
        abort,
        count: 0,
    };
    let result = run_episode(&mut sim, controller.as_mut(), seed, &mut sink)?;
    sink.inner.into_inner()?.commit_unsynced()?;
    let mut summary = Summary::of(&sim, &result, scenario, extended);
    summary.wall_time_s = 0.0;
    summary.steps_per_second = 0.0;
    summary.real_time_factor = 0.0;
    let json = serde_json::to_string_pretty(&summary).map_err(std::io::Error::other)? + "\n";
    AtomicFile::write_all_unsynced(&dir.join("summary.json"), json.as_bytes())?;
    Ok((
        summary,
        EpisodeTiming {
            steps: result.steps,
            wall_time_s: result.wall_time_s,
        },
    ))
}
