//! One coil: its field model (a loop of known geometry or calibrated sources) and its limits.

use crate::actuation::{CurrentLoop, Field, PointDipole, SymField};
use crate::math::{Real, Vec3};

/// How a coil's field is modelled.
#[derive(Clone, Debug, PartialEq)]
pub enum CoilModel {
    /// A circular loop of known geometry (exact field).
    Loop(CurrentLoop),
    /// Calibrated point dipoles, each with a moment per ampere.
    Sources(Vec<PointDipole>),
}

/// A coil of a coil system.
#[derive(Clone, Debug, PartialEq)]
pub struct Coil {
    /// Name (e.g. `x+`).
    pub name: String,
    /// The field model.
    pub model: CoilModel,
    /// Largest |current| \[A\] (> 0).
    pub max_current: Real,
    /// Resistance \[Ω\] (≥ 0; for the power limit).
    pub resistance: Real,
}

impl Coil {
    /// B \[T/A\] and its gradient \[T/(m·A)\] at `p` \[m\] per ampere of this coil's current.
    #[inline]
    pub fn field_per_ampere(&self, p: &Vec3) -> Field {
        self.unit_sym(p).field()
    }

    /// [`Coil::field_per_ampere`] with the gradient's six independent entries.
    #[inline]
    pub fn unit_sym(&self, p: &Vec3) -> SymField {
        match &self.model {
            CoilModel::Loop(l) => l.unit_sym(p),
            CoilModel::Sources(s) => {
                let mut f = SymField::default();
                for d in s {
                    f.add_scaled(&d.unit_sym(p), 1.0);
                }
                f
            }
        }
    }
}
