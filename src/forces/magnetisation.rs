//! The robot's moment in a coil system's field, and the force on it (coil modes).
//!
//! A soft-magnetic sphere in the applied field B magnetises along B (the robot turns
//! instantly with the field, Section II-A, so the moment stays aligned): linearly below
//! saturation with the apparent susceptibility of a sphere, χ_a = χ / (1 + N χ), N = 1/3
//! the sphere's demagnetisation factor, and at M_sat above (Abbott et al. 2007, "Modeling
//! magnetic torque and force for controlled manipulation of soft-magnetic bodies", IEEE
//! Trans. Robot. 23(6), eq. 9–12):
//!
//! m(B) = τ_m V χ_a B / μ0 for |B| < B_s = μ0 M_sat / χ_a, and τ_m V M_sat B/|B| above,
//!
//! continuous at |B| = B_s (both give τ_m V M_sat there). The force is F = ∇(m·B) at fixed
//! m, F_j = Σ_i m_i ∂B_i/∂x_j = gᵀ m (eq. 13–14 of the paper with the moment of the field),
//! computed exactly from B and its gradient g: no finite differences. Equivalently
//! F = ∇W(|B|) with the co-energy W(b) = ∫₀^b |m|(b') db' (what the tests difference).
//!
//! Symbols: τ_m volume fraction \[-\], V robot volume \[m³\], χ intrinsic susceptibility of
//! the magnetic material \[-\], μ0 \[T·m/A\], M_sat \[A/m\], B \[T\], g \[T/m\], m \[A·m²\], F \[N\].

use crate::actuation::{Field, MU_0};
use crate::math::{Real, Vec3};

/// The robot's magnetisation law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Magnetisation {
    /// The saturated moment τ_m V M_sat \[A·m²\] (the paper's capacity, eq. 15).
    pub saturated: Real,
    /// The linear moment per tesla τ_m V χ_a / μ0 \[A·m²/T\].
    pub per_tesla: Real,
}

impl Magnetisation {
    /// The law of a robot of volume `volume` \[m³\], fraction `tau_m` \[-\], saturation
    /// `m_sat` \[A/m\] and intrinsic susceptibility `chi` \[-\].
    ///
    /// ```
    /// use endonav::forces::Magnetisation;
    /// // Table I robot, χ → ∞: χ_a = 3, saturation at μ0 M_sat / 3 = 0.515 T.
    /// let m = Magnetisation::new(6.545e-11, 0.8, 1.23e6, f64::INFINITY);
    /// assert!((m.saturation_field() - 0.5152).abs() < 1e-4);
    /// ```
    pub fn new(volume: Real, tau_m: Real, m_sat: Real, chi: Real) -> Self {
        let chi_a = if chi.is_finite() {
            chi / (1.0 + chi / 3.0)
        } else {
            3.0
        };
        Self {
            saturated: tau_m * volume * m_sat,
            per_tesla: tau_m * volume * chi_a / MU_0,
        }
    }

    /// |B| at which the moment saturates, B_s = μ0 M_sat / χ_a \[T\].
    pub fn saturation_field(&self) -> Real {
        self.saturated / self.per_tesla
    }

    /// The moment m(B) \[A·m²\] in the field `b` \[T\].
    #[inline]
    pub fn moment(&self, b: &Vec3) -> Vec3 {
        let linear = b * self.per_tesla;
        let n = linear.norm();
        if n > self.saturated {
            linear * (self.saturated / n)
        } else {
            linear
        }
    }

    /// The magnetic torque τ = m(B) × B \[N·m\] in the field `b` \[T\]. The moment of this
    /// law is induced along B at every instant, as in an isotropic soft-magnetic sphere,
    /// which has no shape anisotropy and no remanence to turn it away from the field (Abbott
    /// et al. 2007: the torque on a soft-magnetic body comes from its shape anisotropy, none
    /// for a sphere): τ is zero up to the rounding of the cross product, and no torque acts
    /// on the robot's rotation.
    ///
    /// ```
    /// use endonav::forces::Magnetisation;
    /// use endonav::math::Vec3;
    /// let m = Magnetisation::new(6.545e-11, 0.8, 1.23e6, f64::INFINITY);
    /// let b = Vec3::new(3e-3, -7e-3, 1e-2);
    /// assert!(m.torque(&b).norm() <= 1e-15 * m.moment(&b).norm() * b.norm());
    /// ```
    #[inline]
    pub fn torque(&self, b: &Vec3) -> Vec3 {
        self.moment(b).cross(b)
    }

    /// F = gᵀ m(B) \[N\] for the field and gradient `f` at the robot.
    #[inline]
    pub fn force(&self, f: &Field) -> Vec3 {
        f.g.tr_mul(&self.moment(&f.b))
    }

    /// The co-energy W(|B|) = ∫₀^{|B|} |m|(b) db \[J\], whose gradient is the force.
    pub fn coenergy(&self, b: Real) -> Real {
        let bs = self.saturation_field();
        if b <= bs {
            0.5 * self.per_tesla * b * b
        } else {
            0.5 * self.saturated * bs + self.saturated * (b - bs)
        }
    }
}
