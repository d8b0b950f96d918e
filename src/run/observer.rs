//! The one observer interface: what sees an episode at its start, after every step, and at
//! its end (the dataset writer, the obstacle CSV, the teleop recorder, a stop flag).

use std::io;

use crate::sim::{Simulation, StepOutcome};

/// Something that watches an episode. Hooks default to no-ops; an error stops the episode
/// (its files are then not committed).
pub trait Observer {
    /// After the reset, before the first step.
    fn reset(&mut self, _sim: &Simulation) -> io::Result<()> {
        Ok(())
    }

    /// After every step, with its outcome (exactly one call per step).
    fn step(&mut self, sim: &Simulation, out: &StepOutcome) -> io::Result<()>;

    /// After the last step of an episode that ended (target, time limit, exit).
    fn end(&mut self, _sim: &Simulation) -> io::Result<()> {
        Ok(())
    }
}

/// No observer.
impl Observer for () {
    #[inline]
    fn step(&mut self, _sim: &Simulation, _out: &StepOutcome) -> io::Result<()> {
        Ok(())
    }
}

/// Both, in order.
impl<A: Observer, B: Observer> Observer for (A, B) {
    fn reset(&mut self, sim: &Simulation) -> io::Result<()> {
        self.0.reset(sim)?;
        self.1.reset(sim)
    }

    #[inline]
    fn step(&mut self, sim: &Simulation, out: &StepOutcome) -> io::Result<()> {
        self.0.step(sim, out)?;
        self.1.step(sim, out)
    }

    fn end(&mut self, sim: &Simulation) -> io::Result<()> {
        self.0.end(sim)?;
        self.1.end(sim)
    }
}

impl<T: Observer + ?Sized> Observer for &mut T {
    fn reset(&mut self, sim: &Simulation) -> io::Result<()> {
        (**self).reset(sim)
    }

    #[inline]
    fn step(&mut self, sim: &Simulation, out: &StepOutcome) -> io::Result<()> {
        (**self).step(sim, out)
    }

    fn end(&mut self, sim: &Simulation) -> io::Result<()> {
        (**self).end(sim)
    }
}

impl<T: Observer + ?Sized> Observer for Box<T> {
    fn reset(&mut self, sim: &Simulation) -> io::Result<()> {
        (**self).reset(sim)
    }

    #[inline]
    fn step(&mut self, sim: &Simulation, out: &StepOutcome) -> io::Result<()> {
        (**self).step(sim, out)
    }

    fn end(&mut self, sim: &Simulation) -> io::Result<()> {
        (**self).end(sim)
    }
}
