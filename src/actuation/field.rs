//! A magnetic field and its gradient at one point.

use crate::math::{Mat3, Real, Vec3};

/// The vacuum permeability μ0 \[T·m/A\] (CODATA 2022: 1.25663706127e-6, since the 2019 SI
/// redefinition 1.3e-10 below 4π·1e-7; magpylib 6.3 uses the same value).
pub const MU_0: Real = 1.256_637_061_27e-6;

/// B and its gradient at one point: what a source (or a coil per ampere) gives there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// Flux density B \[T\] (per ampere for a coil's unit field: \[T/A\]).
    pub b: Vec3,
    /// Gradient g_ij = ∂B_i/∂x_j \[T/m\] (per ampere: \[T/(m·A)\]); symmetric and trace-free
    /// in a current-free region.
    pub g: Mat3,
}

impl Field {
    /// No field.
    pub fn zero() -> Self {
        Self {
            b: Vec3::zeros(),
            g: Mat3::zeros(),
        }
    }

    /// `self + k · other` (superposition of sources, or of coils with current `k` \[A\]).
    #[inline]
    pub fn add_scaled(&mut self, other: &Field, k: Real) {
        self.b += other.b * k;
        self.g += other.g * k;
    }

    /// The gradient force per unit moment along the field, (b̂·∇)B = g b̂ \[T/m\] (g symmetric):
    /// the paper's "∇B" for a moment aligned with B (eq. 14–15); zero where B = 0.
    ///
    /// ```
    /// use endonav::actuation::Field;
    /// use endonav::math::{Mat3, Vec3};
    /// let f = Field { b: Vec3::new(0.0, 0.0, 0.02), g: Mat3::new(-0.5, 0.0, 0.3, 0.0, -0.5, 0.0, 0.3, 0.0, 1.0) };
    /// assert_eq!(f.gradient_along_field(), Vec3::new(0.3, 0.0, 1.0));
    /// ```
    #[inline]
    pub fn gradient_along_field(&self) -> Vec3 {
        let n = self.b.norm();
        if n > 0.0 {
            self.g.transpose() * (self.b / n)
        } else {
            Vec3::zeros()
        }
    }
}

/// B and the six independent entries of its symmetric gradient at one point: what the coil
/// modes sum over the coils (a source's gradient is symmetric in a current-free region, so
/// half the matrix carries it all).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SymField {
    /// Flux density B \[T\] (per ampere: \[T/A\]).
    pub b: [Real; 3],
    /// ∂B_i/∂x_j \[T/m\] (per ampere: \[T/(m·A)\]) as (xx, yy, zz, xy, xz, yz).
    pub g: [Real; 6],
}

impl SymField {
    /// `self + k · other`.
    #[inline(always)]
    pub fn add_scaled(&mut self, other: &SymField, k: Real) {
        for (s, o) in self.b.iter_mut().zip(&other.b) {
            *s += o * k;
        }
        for (s, o) in self.g.iter_mut().zip(&other.g) {
            *s += o * k;
        }
    }

    /// As a [`Field`] (the gradient filled symmetrically).
    #[inline(always)]
    pub fn field(&self) -> Field {
        let g = &self.g;
        Field {
            b: Vec3::new(self.b[0], self.b[1], self.b[2]),
            g: Mat3::new(g[0], g[3], g[4], g[3], g[1], g[5], g[4], g[5], g[2]),
        }
    }
}

impl From<&Field> for SymField {
    /// The upper triangle of `f`'s gradient (the lower one is its mirror).
    #[inline(always)]
    fn from(f: &Field) -> Self {
        Self {
            b: [f.b.x, f.b.y, f.b.z],
            g: crate::math::upper_triangle(&f.g),
        }
    }
}
