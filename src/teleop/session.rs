//! A teleoperated episode: the simulation, every step it took, and its export as a run folder.

use std::path::Path;
use std::sync::Arc;

use crate::error::{RunError, SpecError, StepError};
use crate::math::Vec3;
use crate::model::Model;
use crate::run::{Observer, Recorder, RunOptions, Summary};
use crate::sim::{Simulation, StepOutcome};
use crate::teleop::Request;

/// A panel request that could not be carried out.
#[derive(Debug, thiserror::Error)]
pub enum TeleopError {
    /// The model could not be recompiled (levitation toggle).
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// Writing the run folder failed.
    #[error(transparent)]
    Run(#[from] RunError),
}

/// The simulation of a teleoperation session and the full record of its current episode.
///
/// Every [`StepOutcome`] since the last reset is kept (a [`Recorder`]), so an export writes
/// the run folder `endonav run` would have written: one row per simulated step, the obstacles
/// at the recorded steps.
#[derive(Clone, Debug)]
pub struct Session {
    sim: Simulation,
    record: Recorder,
    opts: RunOptions,
    /// Wall-clock time spent in this episode while not paused \[s\].
    pub wall_time_s: f64,
}

impl Session {
    /// A session over `model`, reset with `opts.seed`.
    pub fn new(model: Arc<Model>, opts: RunOptions) -> Self {
        let mut sim = Simulation::from_model(model);
        sim.reset(opts.seed);
        let mut record = Recorder::new(&sim);
        // Only buffers in memory: cannot fail.
        let _ = record.reset(&sim);
        Self {
            sim,
            record,
            opts,
            wall_time_s: 0.0,
        }
    }

    /// The simulation.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }

    /// Every step of the current episode, oldest first.
    pub fn record(&self) -> &[StepOutcome] {
        self.record.outcomes()
    }

    /// Whether the episode has ended (target reached, time limit, or left the vessel).
    pub fn done(&self) -> bool {
        self.sim.done()
    }

    /// One step with the commanded gradient \[T/m\], recorded; `None` once the episode is over.
    pub fn step(&mut self, command: Vec3) -> Result<Option<StepOutcome>, StepError> {
        if self.sim.done() {
            return Ok(None);
        }
        let out = *self.sim.step(command)?;
        // Only buffers in memory: cannot fail.
        let _ = self.record.step(&self.sim, &out);
        Ok(Some(out))
    }

    /// A new episode at the spec's start with the same seed; the record is cleared.
    pub fn reset(&mut self) {
        self.sim.reset(self.opts.seed);
        let _ = self.record.reset(&self.sim);
        self.wall_time_s = 0.0;
    }

    /// Switches the model's levitation gradient on or off, keeping the episode's state: the
    /// model is recompiled with `actuation.levitation` changed (the anatomy is reused).
    pub fn set_levitation(&mut self, on: bool) -> Result<(), SpecError> {
        let old = self.sim.model();
        if old.spec().actuation.levitation == on {
            return Ok(());
        }
        let mut spec = old.spec().clone();
        spec.actuation.levitation = on;
        let model = Arc::new(Model::compile_with(&spec, old.anatomy().clone())?);
        let data = self.sim.data().clone();
        let mut sim = Simulation::from_model(model);
        *sim.data_mut() = data;
        sim.forward();
        self.sim = sim;
        Ok(())
    }

    /// Carries out one panel request; an export returns its summary.
    pub fn apply(&mut self, req: &Request) -> Result<Option<Summary>, TeleopError> {
        match req {
            Request::Reset => self.reset(),
            Request::Levitation(on) => self.set_levitation(*on)?,
            Request::Export(dir) => return Ok(Some(self.export(dir)?)),
        }
        Ok(None)
    }

    /// Writes the current episode into the folder `out` (created if needed): the run folder
    /// `endonav run` writes ([`crate::run::RunFolder`]), each file atomic.
    ///
    /// `spec.toml` holds the spec in force at export time; a levitation toggled during the
    /// episode shows in the dataset's `grad_bz` column, which records the applied gradient.
    pub fn export(&self, out: &Path) -> Result<Summary, RunError> {
        self.record
            .write_folder(&self.sim, out, &self.opts, self.wall_time_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Spec;

    #[test]
    fn levitation_toggle_keeps_the_state() {
        // Toggling must not move the robot: only the model's levitation gradient changes
        // (0 → W_a/(τ_m V M_sat) ≈ 0.0522 T/m, DESIGN.md).
        let model = Arc::new(Model::compile(&Spec::default()).unwrap());
        let mut s = Session::new(model, RunOptions::default());
        for _ in 0..10 {
            s.step(Vec3::zeros()).unwrap();
        }
        let before = s.sim().data().position;
        s.set_levitation(true).unwrap();
        assert_eq!(s.sim().data().position, before);
        assert_eq!(s.sim().data().step, 10);
        assert!((s.sim().model().coils().levitation_gradient - 0.0522).abs() < 1e-3);
        let out = s.step(Vec3::zeros()).unwrap().unwrap();
        assert!((out.gradient.z - s.sim().model().coils().levitation_gradient).abs() < 1e-15);
    }
}
