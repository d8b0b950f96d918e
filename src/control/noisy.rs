//! `noisy`: the autopilot plus Gaussian or Ornstein–Uhlenbeck noise on the gradient.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::actuation::Action;
use crate::control::{Autopilot, Controller};
use crate::math::{Real, Vec3};
use crate::spec::NoiseKind;
use crate::task::Observation;

/// Autopilot + noise of standard deviation `std` \[T/m\].
#[derive(Clone, Debug)]
pub struct Noisy {
    inner: Autopilot,
    kind: NoiseKind,
    std: Real,
    theta: Real,
    dt: Real,
    state: Vec3,
    rng: ChaCha8Rng,
}

impl Noisy {
    /// Wraps `inner`; `theta` \[1/s\] is the OU reversion rate, `dt` \[s\] the step.
    pub fn new(inner: Autopilot, kind: NoiseKind, std: Real, theta: Real, dt: Real) -> Self {
        Self {
            inner,
            kind,
            std,
            theta,
            dt,
            state: Vec3::zeros(),
            rng: ChaCha8Rng::seed_from_u64(0),
        }
    }

    fn normal3(&mut self) -> Vec3 {
        let mut n = || -> Real { StandardNormal.sample(&mut self.rng) };
        Vec3::new(n(), n(), n())
    }
}

impl Controller for Noisy {
    fn act(&mut self, obs: &Observation) -> Action {
        let clean = self.inner.command(obs);
        let n = self.normal3();
        let noise = match self.kind {
            NoiseKind::Gaussian => n * self.std,
            NoiseKind::Ou => {
                // Exact discretization of the OU process over one step.
                let a = (-self.theta * self.dt).exp();
                self.state = self.state * a + n * (self.std * (1.0 - a * a).sqrt());
                self.state
            }
        };
        Action::Commanded(clean + noise)
    }

    fn reset(&mut self, seed: u64) {
        self.inner.reset(seed);
        self.rng = ChaCha8Rng::seed_from_u64(seed);
        self.rng.set_stream(3);
        self.state = Vec3::zeros();
    }
}
