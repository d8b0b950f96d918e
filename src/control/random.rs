//! `random`: bounded random gradients, each held for a given time.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::actuation::Action;
use crate::control::Controller;
use crate::math::{Real, Vec3};
use crate::task::Observation;

/// Each component uniform in [−`max`, `max`] \[T/m\], redrawn every `hold` \[s\].
#[derive(Clone, Debug)]
pub struct RandomGradients {
    max: Real,
    hold: Real,
    next_change: Real,
    current: Vec3,
    rng: ChaCha8Rng,
}

impl RandomGradients {
    /// A random controller.
    pub fn new(max: Real, hold: Real) -> Self {
        Self {
            max,
            hold,
            next_change: 0.0,
            current: Vec3::zeros(),
            rng: ChaCha8Rng::seed_from_u64(0),
        }
    }
}

impl Controller for RandomGradients {
    fn act(&mut self, obs: &Observation) -> Action {
        if obs.t >= self.next_change {
            let m = self.max;
            let mut draw = || self.rng.random_range(-m..=m);
            self.current = Vec3::new(draw(), draw(), draw());
            self.next_change = obs.t + self.hold;
        }
        Action::Commanded(self.current)
    }

    fn reset(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
        self.rng.set_stream(4);
        self.next_change = 0.0;
    }
}
