//! `replay`: the applied gradients of an existing `dataset.csv`, simulated again.

use std::path::Path;

use crate::actuation::Action;
use crate::control::Controller;
use crate::error::SpecError;
use crate::math::Vec3;
use crate::task::Observation;

/// Replays row k's `grad_bx, grad_by, grad_bz` on step k, as the applied gradient (the
/// levitation toggle is not added again). After the last row: zero gradient.
#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    actions: Vec<Vec3>,
}

impl Replay {
    /// Reads the gradient columns of a dataset.
    pub fn from_csv(path: &Path) -> Result<Self, SpecError> {
        let bad = |m: String| SpecError::invalid("controller.replay", path.display(), &m);
        let mut reader = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
        let header = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
        let col = |name: &str| {
            header
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| bad(format!("no column `{name}`")))
        };
        let (gx, gy, gz) = (col("grad_bx")?, col("grad_by")?, col("grad_bz")?);
        let mut actions = Vec::new();
        for (i, rec) in reader.records().enumerate() {
            let rec = rec.map_err(|e| bad(e.to_string()))?;
            let get = |c: usize| -> Result<f64, SpecError> {
                rec.get(c)
                    .and_then(|v| v.parse::<f64>().ok())
                    .ok_or_else(|| bad(format!("row {}: column {c} is not a number", i + 2)))
            };
            actions.push(Vec3::new(get(gx)?, get(gy)?, get(gz)?));
        }
        Ok(Self { actions })
    }

    /// Number of recorded steps.
    pub fn len(&self) -> usize {
        self.actions.len()
    }

    /// Whether there is nothing to replay.
    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }
}

impl Controller for Replay {
    /// The recorded applied gradient of this step (zero past the recording's end).
    fn act(&mut self, obs: &Observation) -> Action {
        Action::Applied(
            self.actions
                .get(obs.step as usize)
                .copied()
                .unwrap_or_else(Vec3::zeros),
        )
    }
}
