//! The obstacle CSV as an observer: every body at t = 0 and after every `csv_every`-th step.

use std::io::{self, Write};

use crate::run::{Observer, ObstacleCsvWriter};
use crate::sim::{Simulation, StepOutcome};

/// Writes `obstacles.csv` rows from the live simulation.
pub struct ObstacleRows<W: Write> {
    writer: ObstacleCsvWriter<W>,
    every: u64,
}

impl<W: Write> ObstacleRows<W> {
    /// Rows every `every` steps (≥ 1) into `writer`.
    pub fn new(writer: ObstacleCsvWriter<W>, every: u64) -> Self {
        Self {
            writer,
            every: every.max(1),
        }
    }

    /// Whether the state after `step` steps is recorded.
    pub fn records(&self, step: u64) -> bool {
        step.is_multiple_of(self.every)
    }

    /// The CSV writer (to record replayed states, or to finish it).
    pub fn writer(&mut self) -> &mut ObstacleCsvWriter<W> {
        &mut self.writer
    }

    /// Flushes and gives the file back.
    pub fn into_inner(self) -> io::Result<W> {
        self.writer.into_inner()
    }
}

impl<W: Write> Observer for ObstacleRows<W> {
    fn reset(&mut self, sim: &Simulation) -> io::Result<()> {
        self.writer.record(sim.data().t, &sim.obstacles())
    }

    fn step(&mut self, sim: &Simulation, _out: &StepOutcome) -> io::Result<()> {
        let d = sim.data();
        if self.records(d.step) {
            self.writer.record(d.t, &sim.obstacles())?;
        }
        Ok(())
    }
}
