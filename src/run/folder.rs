//! The run folder: the one writer of an episode's files, used by `endonav run`, batch episodes
//! and the teleoperation panel's export.
//!
//! Files, each written under a temporary name and renamed when complete, in this order:
//! `spec.toml` (the complete spec), `dataset.csv` (one row per step), with `[obstacles]
//! csv_every > 0` also `obstacles.csv`, and `summary.json` last, so a complete summary means a
//! complete folder. A failed or stopped episode leaves no `dataset.csv` and no summary.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::control::Controller;
use crate::error::RunError;
use crate::model::Model;
use crate::obstacles::ObstacleState;
use crate::run::{
    AtomicFile, DatasetWriter, EpisodeResult, Observer, ObstacleCsvWriter, ObstacleRows, Summary,
    run_episode,
};
use crate::sim::{Simulation, StepOutcome};

/// How the files reach the disk.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Durability {
    /// Each file is synced before its name appears (`endonav run`, an export).
    #[default]
    Synced,
    /// Renamed into place unsynced: whole or absent to every process, the caller syncs the
    /// file system once later (a batch's many small files, [`crate::run::sync_filesystem`]).
    Unsynced,
}

/// What a run folder records beyond the episode.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunOptions {
    /// Scenario preset name, recorded in the summary.
    pub scenario: Option<String>,
    /// Episode seed.
    pub seed: u64,
    /// Write the extended columns.
    pub extended: bool,
    /// How the files reach the disk.
    pub durability: Durability,
    /// Write the summary's wall-clock fields (`wall_time_s`, `steps_per_second`,
    /// `real_time_factor`) as 0, so that the folder is byte-reproducible (batches keep the
    /// real figures in `timings.json`).
    pub zero_timings: bool,
}

/// An open run folder: an [`Observer`] that writes the episode's rows, then
/// [`RunFolder::finish`] writes the summary.
pub struct RunFolder {
    dir: PathBuf,
    opts: RunOptions,
    dataset: DatasetWriter<AtomicFile>,
    obstacles: Option<ObstacleRows<AtomicFile>>,
}

impl RunFolder {
    /// Creates `dir` (if needed), writes `spec.toml` and opens `dataset.csv` (and
    /// `obstacles.csv`) for an episode of `model`.
    pub fn create(dir: &Path, model: &Model, opts: &RunOptions) -> Result<Self, RunError> {
        std::fs::create_dir_all(dir)?;
        let spec = model.spec().to_toml();
        let spec_path = dir.join("spec.toml");
        match opts.durability {
            Durability::Synced => AtomicFile::write_all(&spec_path, spec.as_bytes())?,
            Durability::Unsynced => AtomicFile::write_all_unsynced(&spec_path, spec.as_bytes())?,
        }
        let file = AtomicFile::create(&dir.join("dataset.csv"))?;
        let names = model.drive().map(|d| d.system.names()).unwrap_or_default();
        let task = model.task();
        let decisions = task.control_dt.map(|_| task.decision_steps);
        let dataset = DatasetWriter::with_decisions(
            file,
            opts.extended,
            model.obstacles().is_some(),
            &names,
            decisions,
        )?;
        let every = model.obstacles().map_or(0, |o| o.spec.csv_every);
        let obstacles = if every > 0 {
            let file = AtomicFile::create(&dir.join("obstacles.csv"))?;
            Some(ObstacleRows::new(ObstacleCsvWriter::new(file)?, every))
        } else {
            None
        };
        Ok(Self {
            dir: dir.to_path_buf(),
            opts: opts.clone(),
            dataset,
            obstacles,
        })
    }

    /// Appends the row of one step (e.g. a recorded one).
    pub fn record_step(&mut self, out: &StepOutcome) -> io::Result<()> {
        self.dataset.record(out)
    }

    /// Appends the obstacles at `t` \[s\] after `step` steps, if that step is recorded
    /// (`csv_every`).
    pub fn record_obstacles(
        &mut self,
        step: u64,
        t: f64,
        bodies: &[ObstacleState],
    ) -> io::Result<()> {
        if let Some(rows) = &mut self.obstacles
            && rows.records(step)
        {
            rows.writer().record(t, bodies)?;
        }
        Ok(())
    }

    /// Commits the rows and writes `summary.json` for the episode `sim` ran (`run`: its
    /// steps and wall time); returns the summary (with the real wall-clock figures).
    pub fn finish(self, sim: &Simulation, run: &EpisodeResult) -> Result<Summary, RunError> {
        self.commit(sim, run, false)
    }

    /// [`RunFolder::finish`] for an episode stopped before its end (a signal): the rows so far
    /// become a complete `dataset.csv`, and the summary says `"interrupted": true`.
    pub fn finish_interrupted(
        self,
        sim: &Simulation,
        run: &EpisodeResult,
    ) -> Result<Summary, RunError> {
        self.commit(sim, run, true)
    }

    fn commit(
        self,
        sim: &Simulation,
        run: &EpisodeResult,
        interrupted: bool,
    ) -> Result<Summary, RunError> {
        let synced = self.opts.durability == Durability::Synced;
        let commit = |f: AtomicFile| {
            if synced {
                f.commit()
            } else {
                f.commit_unsynced()
            }
        };
        commit(self.dataset.into_inner()?)?;
        if let Some(rows) = self.obstacles {
            commit(rows.into_inner()?)?;
        }
        let mut summary = Summary::of(sim, run, self.opts.scenario.as_deref(), self.opts.extended);
        summary.interrupted = interrupted;
        let mut written = summary.clone();
        if self.opts.zero_timings {
            written.wall_time_s = 0.0;
            written.steps_per_second = 0.0;
            written.real_time_factor = 0.0;
        }
        let json = serde_json::to_string_pretty(&written).map_err(io::Error::other)? + "\n";
        let path = self.dir.join("summary.json");
        if synced {
            AtomicFile::write_all(&path, json.as_bytes())?;
        } else {
            AtomicFile::write_all_unsynced(&path, json.as_bytes())?;
        }
        Ok(summary)
    }
}

impl Observer for RunFolder {
    fn reset(&mut self, sim: &Simulation) -> io::Result<()> {
        match &mut self.obstacles {
            Some(rows) => rows.reset(sim),
            None => Ok(()),
        }
    }

    #[inline]
    fn step(&mut self, sim: &Simulation, out: &StepOutcome) -> io::Result<()> {
        if self.dataset.has_coils() {
            let d = sim.data();
            self.dataset
                .record_coils(out, d.currents.as_slice(), &d.field)?;
        } else {
            self.dataset.record(out)?;
        }
        match &mut self.obstacles {
            Some(rows) => rows.step(sim, out),
            None => Ok(()),
        }
    }
}

/// Runs one episode of `model` driven by `controller` into the run folder `dir`, `extra`
/// watching it too (e.g. a [`crate::run::StopFlag`]): what `endonav run` and every batch
/// episode do. Nothing is left half-written: on failure no `dataset.csv` or summary appears.
pub fn write_run(
    model: Arc<Model>,
    controller: &mut dyn Controller,
    opts: &RunOptions,
    dir: &Path,
    extra: &mut dyn Observer,
) -> Result<Summary, RunError> {
    let mut folder = RunFolder::create(dir, &model, opts)?;
    let mut sim = Simulation::from_model(model);
    let result = run_episode(&mut sim, controller, opts.seed, &mut (&mut folder, extra))?;
    folder.finish(&sim, &result)
}
