//! The recent history the panel's plots and trajectory are drawn from (no GUI types).

use std::collections::VecDeque;

use crate::math::{Real, Vec3};
use crate::teleop::Snapshot;

/// Seconds of history the time plots show \[s\].
const PLOT_WINDOW: Real = 10.0;

/// Most trajectory points kept; beyond, every other point is dropped (display only).
const MAX_TRAJECTORY: usize = 20_000;

/// The recent history the plots and the trajectory are drawn from.
#[derive(Default)]
pub(crate) struct History {
    pub episode: u64,
    pub recent: VecDeque<Snapshot>,
    pub trajectory: Vec<Vec3>,
    pub last: Option<Snapshot>,
}

impl History {
    pub fn push(&mut self, s: Snapshot) {
        if s.episode != self.episode {
            *self = History {
                episode: s.episode,
                ..History::default()
            };
        }
        self.recent.push_back(s);
        while self.recent.front().is_some_and(|f| s.t - f.t > PLOT_WINDOW) {
            self.recent.pop_front();
        }
        self.trajectory.push(s.position);
        if self.trajectory.len() > MAX_TRAJECTORY {
            let kept: Vec<Vec3> = self.trajectory.iter().step_by(2).copied().collect();
            self.trajectory = kept;
        }
        self.last = Some(s);
    }
}
