//! Magnetic gradient force (paper eq. 13–15).
//!
//! F_m = (τ_m V M_sat) · ∇B, with the robot's moment aligned with the field instantly
//! (Section II-A) so that only the gradient vector ∇B = (∇B_x, ∇B_y, ∇B_z) matters (eq. 15).
//!
//! Symbols: τ_m ferromagnetic volume fraction \[-\], V = 4/3 π r³ robot volume \[m³\], M_sat
//! saturation magnetization \[A/m\], ∇B applied gradient \[T/m\]; F_m in \[N\]. Each gradient
//! component is limited by the coil system to ±1 T/m (Section IV; `crate::actuation`).

use crate::math::{Real, Vec3};

/// The magnetic capacity τ_m · V · M_sat \[A·m²\] (eq. 15).
///
/// ```
/// // Table I: r = 250 µm, τ_m = 0.8, M_sat = 1.23e6 A/m → 6.440e-5 A·m² (DESIGN.md).
/// let c = endonav::forces::magnetic_capacity(250e-6, 0.8, 1.23e6);
/// assert!((c - 6.440e-5).abs() < 0.001e-5);
/// ```
pub fn magnetic_capacity(radius: Real, tau_m: Real, m_sat: Real) -> Real {
    tau_m * (4.0 / 3.0) * std::f64::consts::PI * radius.powi(3) * m_sat
}

/// F_m = capacity · ∇B \[N\] (eq. 15), `capacity` \[A·m²\], `gradient` \[T/m\] (already saturated).
///
/// ```
/// use endonav::math::Vec3;
/// let f = endonav::forces::magnetic_force(6.44e-5, &Vec3::new(-0.3, 0.0, 0.05));
/// assert!((f.x + 1.932e-5).abs() < 1e-12 && (f.z - 3.22e-6).abs() < 1e-12);
/// ```
#[inline]
pub fn magnetic_force(capacity: Real, gradient: &Vec3) -> Vec3 {
    gradient * capacity
}
