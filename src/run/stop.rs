//! An observer that stops an episode when a flag is raised (a batch's abort, a signal).

use std::io;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::run::Observer;
use crate::sim::{Simulation, StepOutcome};

/// Checks `flag` every 4096 steps and stops the episode with an I/O error of kind
/// `Interrupted`: its files are then not committed, so nothing half-written stays.
#[derive(Debug)]
pub struct StopFlag<'a> {
    flag: &'a AtomicBool,
    count: u32,
}

impl<'a> StopFlag<'a> {
    /// Watches `flag`.
    pub fn new(flag: &'a AtomicBool) -> Self {
        Self { flag, count: 0 }
    }
}

impl Observer for StopFlag<'_> {
    #[inline]
    fn step(&mut self, _sim: &Simulation, _out: &StepOutcome) -> io::Result<()> {
        self.count = self.count.wrapping_add(1);
        if self.count.is_multiple_of(4096) && self.flag.load(Ordering::Relaxed) {
            return Err(io::Error::new(
                io::ErrorKind::Interrupted,
                "episode abandoned",
            ));
        }
        Ok(())
    }
}
