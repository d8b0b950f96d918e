//! The exact field of a circular current loop (complete elliptic integrals).
//!
//! A loop of radius a \[m\] and N turns carrying I \[A\], centred at c with unit normal n (a
//! positive current circulates by the right-hand rule about n). In its cylinder coordinates
//! (ρ, z) with s = a² + ρ² + z², λ = 2aρ/s and C = μ0 N I a / 2, the Biot–Savart integrals
//! are (Jackson, Classical Electrodynamics, 3rd ed., §5.5; Simpson et al. 2001, NASA
//! TM-2001-211031, written here through the integrals J(ν, p; λ) of [`LoopIntegrals`]):
//!
//! - B_ρ = C z s^{−3/2} J(3/2, 1), B_z = C s^{−3/2} (a J(3/2, 0) − ρ J(3/2, 1));
//! - ∂B_z/∂z = −3 C z s^{−5/2} (a J(5/2, 0) − ρ J(5/2, 1));
//! - ∂B_z/∂ρ = ∂B_ρ/∂z = −C (s^{−3/2} J(3/2, 1) + 3 s^{−5/2} (aρ J(5/2, 0)
//!   − (a² + ρ²) J(5/2, 1) + aρ J(5/2, 2)));
//! - ∂B_ρ/∂ρ = −B_ρ/ρ − ∂B_z/∂z (∇·B = 0), and B_ρ/ρ in the azimuthal direction.
//!
//! Every ρ-odd quantity carries its factor ρ explicitly (J(ν, 1) = λ · J(ν, 1)/λ), so the
//! axis needs no special case; far away λ → 0 and the series of [`LoopIntegrals`] is exact.
//! The only singularity is the wire itself (λ = 1).

use crate::actuation::{Field, LoopIntegrals, MU_0, SymField};
use crate::math::{Real, Vec3};

/// A circular loop of `turns` turns: the geometry of a coil of known shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentLoop {
    /// Centre c \[m\].
    pub centre: Vec3,
    /// Unit normal n \[-\].
    pub axis: Vec3,
    /// Radius a \[m\].
    pub radius: Real,
    /// Number of turns N \[-\] (the field scales with N·I).
    pub turns: Real,
}

impl CurrentLoop {
    /// B \[T/A\] and ∂B_i/∂x_j \[T/(m·A)\] at `p` \[m\] per ampere of coil current.
    ///
    /// ```
    /// use endonav::actuation::{CurrentLoop, MU_0};
    /// use endonav::math::Vec3;
    /// let coil = CurrentLoop { centre: Vec3::zeros(), axis: Vec3::z(), radius: 0.05, turns: 1.0 };
    /// // At the centre: B = μ0 N I / (2a).
    /// let f = coil.field_per_ampere(&Vec3::zeros());
    /// assert!((f.b.z - MU_0 / 0.1).abs() < 1e-20 && f.b.x == 0.0);
    /// ```
    pub fn field_per_ampere(&self, p: &Vec3) -> Field {
        self.unit_sym(p).field()
    }

    /// [`CurrentLoop::field_per_ampere`] with the gradient's six independent entries: the
    /// loop's frame quantities combined straight into them,
    /// g = q 1 + (∂B_z/∂z − q) n nᵀ + w (ρ nᵀ + n ρᵀ) + κ ρ ρᵀ (ρ the position's part
    /// across the axis, q = B_ρ/ρ, w = (∂B_z/∂ρ)/ρ, κ = (∂B_ρ/∂ρ − B_ρ/ρ)/ρ²), with no
    /// 3 × 3 matrix products.
    #[inline]
    pub fn unit_sym(&self, p: &Vec3) -> SymField {
        let n = &self.axis;
        let d = p - self.centre;
        // A loop facing along a coordinate axis (the six-coil preset's): its frame is that
        // axis and the two others, and half the products below are zero.
        if n.y == 0.0 && n.z == 0.0 {
            return self.aligned::<0, 1, 2>(n.x, &d);
        }
        if n.z == 0.0 && n.x == 0.0 {
            return self.aligned::<1, 2, 0>(n.y, &d);
        }
        if n.x == 0.0 && n.y == 0.0 {
            return self.aligned::<2, 0, 1>(n.z, &d);
        }
        let z = d.dot(n);
        let r = d - n * z;
        let f = self.frame(r.norm_squared(), z);
        let t = f.bz_z - f.q;
        let (tn, wn, kr) = (n * t, n * f.w, r * f.kappa);
        let g = |i: usize, j: usize| tn[i] * n[j] + wn[i] * r[j] + wn[j] * r[i] + kr[i] * r[j];
        let q = f.q;
        SymField {
            b: [
                r.x * q + n.x * f.bz,
                r.y * q + n.y * f.bz,
                r.z * q + n.z * f.bz,
            ],
            g: [
                q + g(0, 0),
                q + g(1, 1),
                q + g(2, 2),
                g(0, 1),
                g(0, 2),
                g(1, 2),
            ],
        }
    }

    /// [`CurrentLoop::unit_sym`] of a loop whose axis is `sign` (±1) times the coordinate
    /// axis `K` (`I`, `J` the two others), `d` the point's offset from the centre \[m\]: ρ has
    /// no K component, so g_KK = ∂B_z/∂z, g_KI = ±w ρ_I and g_IJ = q δ_IJ + κ ρ_I ρ_J across
    /// the axis.
    #[inline(always)]
    fn aligned<const K: usize, const I: usize, const J: usize>(
        &self,
        sign: Real,
        d: &Vec3,
    ) -> SymField {
        let (ri, rj) = (d[I], d[J]);
        let f = self.frame(ri * ri + rj * rj, sign * d[K]);
        let sw = sign * f.w;
        let mut b = [0.0; 3];
        b[K] = sign * f.bz;
        b[I] = f.q * ri;
        b[J] = f.q * rj;
        // The entries (xx, yy, zz, xy, xz, yz): the diagonal at K, I, J, the off-diagonal
        // pairs {K, I}, {K, J}, {I, J} at 3 + (the index the pair leaves out) mapped
        // z → xy, y → xz, x → yz.
        let mut g = [0.0; 6];
        g[K] = f.bz_z;
        g[I] = f.q + f.kappa * ri * ri;
        g[J] = f.q + f.kappa * rj * rj;
        g[5 - J] = sw * ri;
        g[5 - I] = sw * rj;
        g[5 - K] = f.kappa * ri * rj;
        SymField { b, g }
    }

    /// The field in the loop's frame at ρ² \[m²\] and z \[m\] (per ampere).
    #[inline(always)]
    fn frame(&self, rho2: Real, z: Real) -> Frame {
        let a = self.radius;
        let s = a * a + rho2 + z * z;
        let inv_s = 1.0 / s;
        let rho = rho2.sqrt();
        let j = LoopIntegrals::at(2.0 * a * rho * inv_s);
        let ca = 0.5 * MU_0 * self.turns * a * a;
        let cs52 = ca * (inv_s * inv_s * inv_s.sqrt());
        let q = 2.0 * cs52 * z * j.l3;
        let bz_z = -3.0 * cs52 * z * (j.j50 - 2.0 * rho2 * j.l5 * inv_s);
        Frame {
            q,
            bz: cs52 * s * (j.j30 - 2.0 * rho2 * j.l3 * inv_s),
            bz_z,
            w: -cs52 * (2.0 * j.l3 + 3.0 * (j.j50 + j.j52 - 2.0 * (a * a + rho2) * j.l5 * inv_s)),
            // (∂B_ρ/∂ρ − B_ρ/ρ) ρ̂ρ̂ᵀ: O(ρ²), dropped within rounding of the axis.
            kappa: if rho > 1e-12 * a {
                (-2.0 * q - bz_z) / rho2
            } else {
                0.0
            },
        }
    }

    /// The loop's dipole moment per ampere, N π a² n \[A·m²/A\] (its far field).
    pub fn moment_per_ampere(&self) -> Vec3 {
        self.axis * (self.turns * std::f64::consts::PI * self.radius * self.radius)
    }
}

/// A loop's field in its own frame (per ampere).
struct Frame {
    /// B_ρ/ρ \[T/(m·A)\].
    q: Real,
    /// B_z \[T/A\].
    bz: Real,
    /// ∂B_z/∂z \[T/(m·A)\].
    bz_z: Real,
    /// (∂B_z/∂ρ)/ρ \[T/(m²·A)\].
    w: Real,
    /// (∂B_ρ/∂ρ − B_ρ/ρ)/ρ² \[T/(m³·A)\].
    kappa: Real,
}
