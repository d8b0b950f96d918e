//! Hertz contact with hysteretic power-law unloading (paper eq. 21–25).
//!
//! Loading (eq. 21–22): F = K d^{3/2}, K = (4/3) E* √r, with 1/E* = (1 − ν_r²)/E_r +
//! (1 − ν_w²)/E_w (eq. 23). Unloading (eq. 24): F = F_m ((d − d_0)/(d_m − d_0))^p for
//! d > d_0, else 0, from the deepest indentation d_m of this contact (force F_m = K d_m^{3/2}).
//! Here d = −δ ≥ 0 is the indentation \[m\], K \[N/m^{3/2}\], E, E* \[Pa\], ν \[-\], r \[m\],
//! p \[-\]; forces \[N\] act along the wall normal n into the lumen.
//!
//! The permanent set d_0 is not given by the paper. It follows here from a coefficient of
//! restitution e: the work returned on unloading, F_m (d_m − d_0)/(p + 1), is e² times the
//! loading work 0.4 K d_m^{5/2}, so d_0 = d_m (1 − e² (p + 1)/2.5); for p = 3/2 this is
//! d_m (1 − e²), and e = 1 makes the contact elastic. Reloading before separation follows the
//! unloading curve back up to (d_m, F_m), then Hertz again; the contact's memory is cleared when
//! the robot leaves the wall (d ≤ 0).

use crate::math::Real;

/// The contact law's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLaw {
    /// Hertz stiffness K \[N/m^{3/2}\] (eq. 22).
    pub stiffness: Real,
    /// Unloading exponent p \[-\].
    pub exponent: Real,
    /// d_0 / d_m = 1 − e² (p + 1)/2.5 \[-\].
    pub set_ratio: Real,
}

/// The hysteresis memory of the current contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactState {
    /// Deepest indentation d_m of this contact \[m\] (0: no contact yet).
    pub max_indentation: Real,
    /// Force at d_m, F_m = K d_m^{3/2} \[N\].
    pub max_force: Real,
}

impl ContactLaw {
    /// K and the set ratio from E* \[Pa\], r \[m\], p \[-\] and e \[-\].
    pub fn new(e_star: Real, radius: Real, exponent: Real, restitution: Real) -> Self {
        Self {
            stiffness: 4.0 / 3.0 * e_star * radius.sqrt(),
            exponent,
            set_ratio: (1.0 - restitution * restitution * (exponent + 1.0) / 2.5).max(0.0),
        }
    }

    /// Effective modulus E* \[Pa\] from both bodies' E \[Pa\] and ν \[-\] (eq. 23).
    ///
    /// ```
    /// // Table I: E_r = 1 MPa, ν_r = 0.45, E_w = 0.5 MPa, ν_w = 0.5 → E* = 4.353e5 Pa.
    /// let e = endonav::forces::ContactLaw::effective_modulus(1e6, 0.45, 0.5e6, 0.5);
    /// assert!((e - 4.353e5).abs() < 0.001e5);
    /// ```
    pub fn effective_modulus(e_r: Real, nu_r: Real, e_w: Real, nu_w: Real) -> Real {
        1.0 / ((1.0 - nu_r * nu_r) / e_r + (1.0 - nu_w * nu_w) / e_w)
    }

    /// Loading force K d^{3/2} \[N\] at indentation `d` \[m\] (eq. 21).
    #[inline]
    pub fn hertz(&self, d: Real) -> Real {
        if d > 0.0 {
            self.stiffness * d * d.sqrt()
        } else {
            0.0
        }
    }

    /// Contact force magnitude \[N\] at indentation `d` \[m\] given the contact's memory (eq. 25).
    ///
    /// ```
    /// use endonav::forces::{ContactLaw, ContactState};
    /// let law = ContactLaw::new(4.353e5, 250e-6, 1.5, 0.5);
    /// // Table I: K = 9176 N/m^1.5; loading at d = 30 µm: K·(3e-5)^1.5 = 1.508e-3 N.
    /// assert!((law.magnitude(30e-6, &ContactState::default()) - 1.508e-3).abs() < 1e-6);
    /// // Unloading after d_m = 30 µm with e = 0.5: d_0 = 22.5 µm, so at 26.25 µm the force is
    /// // F_m · 0.5^1.5.
    /// let mem = ContactState { max_indentation: 30e-6, max_force: law.hertz(30e-6) };
    /// let f = law.magnitude(26.25e-6, &mem);
    /// assert!((f - law.hertz(30e-6) * 0.5f64.powf(1.5)).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn magnitude(&self, d: Real, state: &ContactState) -> Real {
        if d <= 0.0 {
            return 0.0;
        }
        let dm = state.max_indentation;
        if d >= dm {
            return self.hertz(d);
        }
        let d0 = dm * self.set_ratio;
        if d <= d0 {
            return 0.0;
        }
        let ratio = (d - d0) / (dm - d0);
        state.max_force * self.unload_shape(ratio)
    }

    /// ratio^p, with the common p = 3/2 done without `powf`.
    #[inline]
    fn unload_shape(&self, ratio: Real) -> Real {
        if (self.exponent - 1.5).abs() < 1e-12 {
            ratio * ratio.sqrt()
        } else {
            ratio.powf(self.exponent)
        }
    }

    /// Local stiffness dF/dd \[N/m\] at indentation `d` \[m\] on the branch the memory selects.
    pub fn stiffness_at(&self, d: Real, state: &ContactState) -> Real {
        let d = d.max(0.0);
        if d >= state.max_indentation {
            return 1.5 * self.stiffness * d.sqrt();
        }
        let dm = state.max_indentation;
        let d0 = dm * self.set_ratio;
        let span = (dm - d0).max(1e-18);
        let ratio = ((d - d0) / span).max(0.0);
        let slope = if (self.exponent - 1.5).abs() < 1e-12 {
            ratio.sqrt()
        } else {
            ratio.powf(self.exponent - 1.0)
        };
        self.exponent * state.max_force / span * slope
    }

    /// Updates the memory after a (sub)step ends at indentation `d` \[m\].
    #[inline]
    pub fn commit(&self, d: Real, state: &mut ContactState) {
        if d <= 0.0 {
            *state = ContactState::default();
        } else if d > state.max_indentation {
            state.max_indentation = d;
            state.max_force = self.hertz(d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elastic_unloading_retraces_loading() {
        let law = ContactLaw::new(4.353e5, 250e-6, 1.5, 1.0);
        let mem = ContactState {
            max_indentation: 10e-6,
            max_force: law.hertz(10e-6),
        };
        let d = 4e-6;
        assert!((law.magnitude(d, &mem) - law.hertz(d)).abs() < 1e-15);
    }

    #[test]
    fn unloading_work_is_e_squared_of_loading_work() {
        // Trapezoid integration of both branches; the ratio must be e² (the definition of e).
        let e: Real = 0.6;
        let law = ContactLaw::new(4.353e5, 250e-6, 1.5, e);
        let dm = 20e-6;
        let mem = ContactState {
            max_indentation: dm,
            max_force: law.hertz(dm),
        };
        let n = 200_000;
        let (mut wl, mut wu) = (0.0, 0.0);
        for i in 0..n {
            let (a, b) = (dm * i as Real / n as Real, dm * (i + 1) as Real / n as Real);
            wl += 0.5 * (law.hertz(a) + law.hertz(b)) * (b - a);
            wu += 0.5 * (law.magnitude(a, &mem) + law.magnitude(b, &mem)) * (b - a);
        }
        assert!((wu / wl - e * e).abs() < 1e-6, "{}", wu / wl);
    }
}
