//! A point dipole: the source of a calibrated coil model.
//!
//! B(p) = μ0/(4π r³) (3 (m·r̂) r̂ − m), r = p − position, and
//! ∂B_i/∂x_j = 3μ0/(4π r⁵) (m_i r_j + m_j r_i + (m·r) δ_ij − 5 (m·r) r_i r_j / r²)
//! (Jackson, Classical Electrodynamics, 3rd ed., eq. 5.56, differentiated). A calibrated coil
//! is a sum of such sources with moments proportional to its current, fitted to measurements
//! (Petruska, Edelmann & Nelson 2017, "Model-based calibration for magnetic manipulation",
//! IEEE Trans. Magn. 53(7); the ETH MPEM).

use crate::actuation::{Field, MU_0, SymField};
use crate::math::Vec3;

/// A point dipole whose moment is proportional to its coil's current.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointDipole {
    /// Position \[m\].
    pub position: Vec3,
    /// Moment per ampere of coil current \[A·m²/A\].
    pub moment_per_ampere: Vec3,
}

impl PointDipole {
    /// B \[T/A\] and ∂B_i/∂x_j \[T/(m·A)\] at `p` \[m\] per ampere (infinite at the source).
    ///
    /// ```
    /// use endonav::actuation::{MU_0, PointDipole};
    /// use endonav::math::Vec3;
    /// let d = PointDipole { position: Vec3::zeros(), moment_per_ampere: Vec3::z() };
    /// // On the axis: B = μ0 m / (2π z³).
    /// let f = d.field_per_ampere(&Vec3::new(0.0, 0.0, 0.1));
    /// assert!((f.b.z - MU_0 / (2.0 * std::f64::consts::PI * 1e-3)).abs() < 1e-18);
    /// ```
    pub fn field_per_ampere(&self, p: &Vec3) -> Field {
        self.unit_sym(p).field()
    }

    /// [`PointDipole::field_per_ampere`] with the gradient's six independent entries.
    #[inline]
    pub fn unit_sym(&self, p: &Vec3) -> SymField {
        let m = &self.moment_per_ampere;
        let r = p - self.position;
        let r2 = r.norm_squared();
        let inv_r = 1.0 / r2.sqrt();
        let k = MU_0 / (4.0 * std::f64::consts::PI) * inv_r * inv_r * inv_r;
        let mr = m.dot(&r);
        let b = (r * (3.0 * mr / r2) - m) * k;
        let k5 = 3.0 * k / r2;
        let c = 5.0 * mr / r2;
        let g = |i: usize, j: usize| (m[i] * r[j] + r[i] * m[j] - r[i] * r[j] * c) * k5;
        SymField {
            b: [b.x, b.y, b.z],
            g: [
                g(0, 0) + mr * k5,
                g(1, 1) + mr * k5,
                g(2, 2) + mr * k5,
                g(0, 1),
                g(0, 2),
                g(1, 2),
            ],
        }
    }
}
