//! A coil system: coils with current and power limits, and the field their currents make.
//!
//! Without core saturation B and ∇B are linear in the currents, [B; g] = 𝔄(p) I (Kummer et
//! al. 2010, "OctoMag", IEEE Trans. Robot. 26(6), eq. 6–7): the field is the sum of each
//! coil's field per ampere times its current.

use crate::actuation::{Coil, Field, SymField};
use crate::math::{Real, Vec3};

/// Most coils a system may have (the action's fixed-size current vector).
pub const MAX_COILS: usize = 16;

/// Coils and their shared limit.
#[derive(Clone, Debug, PartialEq)]
pub struct CoilSystem {
    /// The coils, in the order of the current vector.
    pub coils: Vec<Coil>,
    /// Largest total power Σ R_k I_k² of all coils together \[W\] (`None`: no power limit).
    pub max_power: Option<Real>,
    /// The workspace: a box of these edge lengths centred at the frame's origin \[m\]
    /// (`None`: not checked).
    pub workspace: Option<Vec3>,
}

impl CoilSystem {
    /// The field at `p` \[m\] with the coil currents `currents` \[A\] (one per coil).
    ///
    /// ```
    /// use endonav::actuation::CoilSystem;
    /// use endonav::math::Vec3;
    /// let six = CoilSystem::six_coil();
    /// // Only the +z coil, at 10 A: its field at the centre points along its axis (−z).
    /// let f = six.field(&Vec3::zeros(), &[0.0, 0.0, 0.0, 0.0, 10.0, 0.0]);
    /// assert!(f.b.z < 0.0 && f.b.x.abs() < 1e-18);
    /// ```
    pub fn field(&self, p: &Vec3, currents: &[Real]) -> Field {
        let mut f = SymField::default();
        for (coil, &i) in self.coils.iter().zip(currents) {
            if i != 0.0 {
                f.add_scaled(&coil.unit_sym(p), i);
            }
        }
        f.field()
    }

    /// The field of `currents` \[A\] from the coils' fields per ampere `unit` at a point: bit
    /// for bit [`CoilSystem::field`] there.
    pub fn combine(unit: &[Field], currents: &[Real]) -> Field {
        let mut f = SymField::default();
        for (u, &i) in unit.iter().zip(currents) {
            if i != 0.0 {
                f.add_scaled(&SymField::from(u), i);
            }
        }
        f.field()
    }

    /// Each coil's field per ampere at `p` \[m\]: the columns of 𝔄(p).
    pub fn unit_fields(&self, p: &Vec3) -> Vec<Field> {
        self.coils.iter().map(|c| c.field_per_ampere(p)).collect()
    }

    /// [`CoilSystem::unit_fields`] into `out` (cleared first; no allocation once it has room).
    pub fn unit_fields_into(&self, p: &Vec3, out: &mut Vec<Field>) {
        out.clear();
        out.extend(self.coils.iter().map(|c| c.field_per_ampere(p)));
    }

    /// The power Σ R_k I_k² of `currents` \[W\].
    pub fn power(&self, currents: &[Real]) -> Real {
        self.coils
            .iter()
            .zip(currents)
            .map(|(c, i)| c.resistance * i * i)
            .sum()
    }

    /// `currents` \[A\] brought within the limits: each clamped to ±its coil's limit, then all
    /// scaled by one factor if their power exceeds `max_power` (so the limits are never
    /// exceeded and the ratios between coils below their own limits are kept).
    pub fn limit(&self, currents: &mut [Real]) {
        for (c, i) in self.coils.iter().zip(currents.iter_mut()) {
            *i = i.clamp(-c.max_current, c.max_current);
        }
        self.limit_power(currents);
    }

    /// `currents` scaled down by one factor so that their power is at most `max_power`.
    pub fn limit_power(&self, currents: &mut [Real]) {
        if let Some(pmax) = self.max_power {
            let p = self.power(currents);
            if p > pmax {
                // The factor's rounding must not leave the power above the limit.
                let k = (pmax / p).sqrt() * (1.0 - 1e-15);
                currents.iter_mut().for_each(|i| *i *= k);
            }
        }
    }

    /// The largest factor k ≤ 1 by which `currents` can be multiplied within every limit.
    pub fn headroom(&self, currents: &[Real]) -> Real {
        let mut k: Real = 1.0;
        for (c, i) in self.coils.iter().zip(currents) {
            if i.abs() > c.max_current {
                k = k.min(c.max_current / i.abs());
            }
        }
        if let Some(pmax) = self.max_power {
            let p = self.power(currents) * k * k;
            if p > pmax {
                k *= (pmax / p).sqrt();
            }
        }
        // The factor's rounding must not leave a current or the power above its limit.
        if k < 1.0 { k * (1.0 - 1e-15) } else { 1.0 }
    }

    /// The coils' names.
    pub fn names(&self) -> Vec<&str> {
        self.coils.iter().map(|c| c.name.as_str()).collect()
    }

    /// The number of coils.
    pub fn len(&self) -> usize {
        self.coils.len()
    }

    /// Whether the system has no coil.
    pub fn is_empty(&self) -> bool {
        self.coils.is_empty()
    }
}
