//! The teleoperation panel's record: every step of the current episode kept in memory, to be
//! written as a run folder at any time, exactly as `endonav run` would have written it.

use std::io;
use std::path::Path;

use crate::error::RunError;
use crate::obstacles::ObstacleState;
use crate::run::{EpisodeResult, Observer, RunFolder, RunOptions, Summary};
use crate::sim::{Simulation, StepOutcome};

/// Every step's outcome since the reset, and the obstacles at the steps a run folder records.
#[derive(Clone, Debug, Default)]
pub struct Recorder {
    outcomes: Vec<StepOutcome>,
    /// `(steps taken, t, bodies)` at the reset and every `csv_every`-th step.
    obstacles: Vec<(u64, f64, Vec<ObstacleState>)>,
    /// `[obstacles] csv_every` of the model (0: no obstacle rows).
    every: u64,
}

impl Recorder {
    /// A recorder for episodes of `sim`'s model.
    pub fn new(sim: &Simulation) -> Self {
        Self {
            every: sim.model().obstacles().map_or(0, |o| o.spec.csv_every),
            ..Self::default()
        }
    }

    /// Every step recorded, oldest first.
    pub fn outcomes(&self) -> &[StepOutcome] {
        &self.outcomes
    }

    /// Forgets the episode (call at a reset, before [`Observer::reset`]).
    pub fn clear(&mut self) {
        self.outcomes.clear();
        self.obstacles.clear();
    }

    fn keep_obstacles(&mut self, sim: &Simulation) {
        let d = sim.data();
        if self.every > 0 && d.step.is_multiple_of(self.every) {
            self.obstacles.push((d.step, d.t, sim.obstacles()));
        }
    }

    /// Writes the episode so far into the run folder `dir` ([`RunFolder`]): the same files
    /// `endonav run` writes; `sim` is the simulation the steps came from, `wall_time_s` \[s\]
    /// the wall-clock time they took.
    pub fn write_folder(
        &self,
        sim: &Simulation,
        dir: &Path,
        opts: &RunOptions,
        wall_time_s: f64,
    ) -> Result<Summary, RunError> {
        let mut folder = RunFolder::create(dir, sim.model(), opts)?;
        for (step, t, bodies) in &self.obstacles {
            folder.record_obstacles(*step, *t, bodies)?;
        }
        for o in &self.outcomes {
            folder.record_step(o)?;
        }
        let result = EpisodeResult {
            steps: self.outcomes.len() as u64,
            wall_time_s,
        };
        folder.finish(sim, &result)
    }
}

impl Observer for Recorder {
    fn reset(&mut self, sim: &Simulation) -> io::Result<()> {
        self.clear();
        self.keep_obstacles(sim);
        Ok(())
    }

    fn step(&mut self, sim: &Simulation, out: &StepOutcome) -> io::Result<()> {
        self.outcomes.push(*out);
        self.keep_obstacles(sim);
        Ok(())
    }
}
