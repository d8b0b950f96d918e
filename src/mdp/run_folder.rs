//! One episode into a run folder: `dataset.csv`, `spec.toml`, `summary.json`, and with
//! `[obstacles] csv_every > 0` also `obstacles.csv`, each atomic.

use std::path::Path;
use std::sync::Arc;

use crate::control::Controller;
use crate::error::RunError;
use crate::mdp::{AtomicFile, DatasetWriter, Summary, run_episode, run_episode_observed};
use crate::model::Model;
use crate::obstacles::ObstacleCsvWriter;
use crate::sim::Simulation;

/// What to record.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Scenario preset name, recorded in the summary.
    pub scenario: Option<String>,
    /// Episode seed.
    pub seed: u64,
    /// Write the extended columns.
    pub extended: bool,
}

/// Runs one episode of `model` driven by `controller` and writes the folder `out` (created if
/// needed). Nothing is left half-written: on failure no `dataset.csv` appears.
pub fn write_run(
    model: Arc<Model>,
    controller: &mut dyn Controller,
    opts: &RunOptions,
    out: &Path,
) -> Result<Summary, RunError> {
    std::fs::create_dir_all(out)?;
    let mut sim = Simulation::from_model(model);
    let path = out.join("dataset.csv");
    let file = AtomicFile::create(&path)?;
    let obstacles = sim.model().obstacles().is_some();
    let mut writer = DatasetWriter::with_obstacles(file, opts.extended, obstacles)?;
    let csv_every = sim.model().obstacles().map_or(0, |o| o.spec.csv_every);
    let result = if csv_every == 0 {
        run_episode(&mut sim, controller, opts.seed, &mut writer)?
    } else {
        let file = AtomicFile::create(&out.join("obstacles.csv"))?;
        let mut bodies = ObstacleCsvWriter::new(file)?;
        // Every body at t = 0 and after every `csv_every`-th step.
        let result = run_episode_observed(&mut sim, controller, opts.seed, &mut writer, |s| {
            let d = s.data();
            if d.step.is_multiple_of(csv_every) {
                bodies.record(d.t, &s.obstacles())?;
            }
            Ok(())
        })?;
        bodies.into_inner()?.commit()?;
        result
    };
    writer.into_inner()?.commit()?;
    let summary = Summary::of(&sim, &result, opts.scenario.as_deref(), opts.extended);
    AtomicFile::write_all(
        &out.join("spec.toml"),
        sim.model().spec().to_toml().as_bytes(),
    )?;
    let json = serde_json::to_string_pretty(&summary).map_err(std::io::Error::other)? + "\n";
    AtomicFile::write_all(&out.join("summary.json"), json.as_bytes())?;
    Ok(summary)
}
