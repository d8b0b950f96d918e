//! Scripted, piecewise-constant gradient schedules.

use crate::actuation::Action;
use crate::control::Controller;
use crate::math::{Real, Vec3};
use crate::spec::ControllerSpec;
use crate::task::Observation;

/// Holds `gradient[i]` from `times[i]` until the next time \[s\], \[T/m\].
#[derive(Clone, Debug, PartialEq)]
pub struct Scripted {
    segments: Vec<(Real, Vec3)>,
    cursor: usize,
}

impl Scripted {
    /// A schedule from `(start time [s], gradient [T/m])` pairs, sorted by time.
    /// Before the first start time the gradient is zero.
    pub fn new(mut segments: Vec<(Real, Vec3)>) -> Self {
        segments.sort_by(|a, b| a.0.total_cmp(&b.0));
        Self {
            segments,
            cursor: 0,
        }
    }

    /// The schedule of a `[controller]` spec (`schedule` rows `[t, ∇B_x, ∇B_y, ∇B_z]`).
    pub fn from_spec(spec: &ControllerSpec) -> Self {
        Self::new(
            spec.schedule
                .iter()
                .map(|r| (r[0], Vec3::new(r[1], r[2], r[3])))
                .collect(),
        )
    }

    /// The gradient scheduled at time `t` \[s\].
    pub fn at(&self, t: Real) -> Vec3 {
        let i = self.segments.partition_point(|(ts, _)| *ts <= t);
        if i == 0 {
            Vec3::zeros()
        } else {
            self.segments[i - 1].1
        }
    }
}

impl Controller for Scripted {
    fn act(&mut self, obs: &Observation) -> Action {
        // Time only moves forward within an episode: advance a cursor instead of searching.
        if self.cursor > 0 && obs.t < self.segments[self.cursor - 1].0 {
            self.cursor = 0;
        }
        while self.cursor < self.segments.len() && self.segments[self.cursor].0 <= obs.t {
            self.cursor += 1;
        }
        Action::Commanded(if self.cursor == 0 {
            Vec3::zeros()
        } else {
            self.segments[self.cursor - 1].1
        })
    }

    fn reset(&mut self, _seed: u64) {
        self.cursor = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holds_each_segment_until_the_next() {
        let s = Scripted::new(vec![
            (1.0, Vec3::new(0.0, 1.0, 0.0)),
            (0.0, Vec3::new(1.0, 0.0, 0.0)),
        ]);
        assert_eq!(s.at(-0.5), Vec3::zeros());
        assert_eq!(s.at(0.0), Vec3::x());
        assert_eq!(s.at(0.999), Vec3::x());
        assert_eq!(s.at(1.0), Vec3::y());
    }
}
