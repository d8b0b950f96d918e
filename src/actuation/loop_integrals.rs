//! The angular integrals of a circular current loop's Biot–Savart field.
//!
//! A loop of radius a seen from (ρ, z) in its own cylinder coordinates has
//! D² = s (1 − λ cos φ) with s = a² + ρ² + z², λ = 2aρ/s ∈ [0, 1); its field and gradient
//! are sums of
//!
//! J(ν, p; λ) = (1/2π) ∫₀^{2π} cos^p φ (1 − λ cos φ)^{−ν} dφ,
//!
//! for ν = 3/2, 5/2 and p = 0, 1, 2 (the powers of D in B and ∂B). Two exact evaluations,
//! each where it is stable:
//!
//! - λ ≤ [`SERIES_LIMIT`]: the binomial series J = Σ_j (ν)_j/j! c(j+p) λ^j, c(n) the mean of
//!   cos^n φ, as polynomials in λ² with constant coefficients; every term is positive (no
//!   cancellation), and J(ν, 1)/λ is summed without the division, so the loop's axis
//!   (λ = 0) and far field (λ → 0) are exact;
//! - λ above it: with φ = π − 2θ, 1 − λ cos φ = (1 + λ)(1 − m sin²θ), m = 2λ/(1 + λ), so
//!   J(ν, p) = (2/π)(1 + λ)^{−ν} ∫₀^{π/2} (2 sin²θ − 1)^p (1 − m sin²θ)^{−ν} dθ, which is built
//!   from the complete elliptic integrals K(m), E(m) (crate `ellip`) by
//!   ∫(1 − m x)^{−3/2} = E/(1 − m), ∫(1 − m x)^{−5/2} = (2(2 − m)E − (1 − m)K)/(3(1 − m)²)
//!   (Gradshteyn & Ryzhik 2.584) and x = (1 − (1 − m x))/m; there m ≥ 0.26, so the divisions by
//!   m lose at most a digit and a half.

use crate::math::Real;
use std::f64::consts::FRAC_2_PI;

/// Below this λ the series is summed, above it the elliptic integrals are used \[-\].
pub const SERIES_LIMIT: Real = 0.15;

/// The five integrals the loop's field and gradient need at one λ \[-\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopIntegrals {
    /// J(3/2, 0).
    pub j30: Real,
    /// J(3/2, 1)/λ (finite at λ = 0: 3/4).
    pub l3: Real,
    /// J(5/2, 0).
    pub j50: Real,
    /// J(5/2, 1)/λ (finite at λ = 0: 5/4).
    pub l5: Real,
    /// J(5/2, 2).
    pub j52: Real,
}

impl LoopIntegrals {
    /// The integrals at `lambda` ∈ [0, 1) (1 is the wire itself, where they diverge).
    ///
    /// ```
    /// use endonav::actuation::LoopIntegrals;
    /// // On the axis (λ = 0): J(ν, 0) = 1, J(ν, 1)/λ = ν/2, J(5/2, 2) = 1/2 (the mean of cos²).
    /// let j = LoopIntegrals::at(0.0);
    /// assert_eq!((j.j30, j.l3, j.j50, j.l5, j.j52), (1.0, 0.75, 1.0, 1.25, 0.5));
    /// ```
    #[inline]
    pub fn at(lambda: Real) -> Self {
        if lambda <= SERIES_LIMIT {
            series(lambda)
        } else {
            elliptic(lambda)
        }
    }
}

/// Terms of each series kept, as a polynomial in μ = λ² (λ^{2·TERMS} ≤ 0.15^24 ≈ 2e-20: the
/// tail is below rounding).
const TERMS: usize = 12;

/// The mean of cos^n φ over a period for even n, (n − 1)!!/n!!.
const fn mean_cos_power(n: usize) -> f64 {
    let mut c = 1.0;
    let mut k = 1;
    while 2 * k <= n {
        c *= (2 * k - 1) as f64 / (2 * k) as f64;
        k += 1;
    }
    c
}

/// The coefficients of one series in μ = λ²: (ν)_j/j! · c(j + p) for the even j (`odd` false;
/// p = 2 when `square`) or (ν)_j/j! · c(j + 1) for the odd j, the term of J(ν, 1)/λ.
const fn series_table(nu: f64, odd: bool, square: bool) -> [f64; TERMS] {
    let mut out = [0.0; TERMS];
    let mut coef = 1.0;
    let mut j = 0;
    while j < 2 * TERMS {
        if (j % 2 == 1) == odd {
            let n = if odd {
                j + 1
            } else if square {
                j + 2
            } else {
                j
            };
            out[j / 2] = coef * mean_cos_power(n);
        }
        coef *= (nu + j as f64) / (j as f64 + 1.0);
        j += 1;
    }
    out
}

const J30: [f64; TERMS] = series_table(1.5, false, false);
const L3: [f64; TERMS] = series_table(1.5, true, false);
const J50: [f64; TERMS] = series_table(2.5, false, false);
const L5: [f64; TERMS] = series_table(2.5, true, false);
const J52: [f64; TERMS] = series_table(2.5, false, true);

/// Σ_{k<N} table\[k\] μ^k by Horner's rule.
#[inline(always)]
fn horner<const N: usize>(table: &[f64; TERMS], mu: Real) -> Real {
    table[..N].iter().rev().fold(0.0, |acc, c| acc * mu + c)
}

/// The first `N` terms of every series at μ = λ².
#[inline(always)]
fn series_terms<const N: usize>(mu: Real) -> LoopIntegrals {
    LoopIntegrals {
        j30: horner::<N>(&J30, mu),
        l3: horner::<N>(&L3, mu),
        j50: horner::<N>(&J50, mu),
        l5: horner::<N>(&L5, mu),
        j52: horner::<N>(&J52, mu),
    }
}

/// The binomial series of every integral (λ ≤ [`SERIES_LIMIT`]), with as many terms as its
/// tail needs to stay below rounding: after N terms it is at most 1.3e-18 of the first term
/// for N = 5 up to μ = 1e-4, N = 8 up to μ = 4e-3 and N = 12 up to μ = 0.0225 (the five
/// tables' tails summed at those μ).
#[inline]
fn series(lambda: Real) -> LoopIntegrals {
    let mu = lambda * lambda;
    if mu <= 1e-4 {
        series_terms::<5>(mu)
    } else if mu <= 4e-3 {
        series_terms::<8>(mu)
    } else {
        series_terms::<TERMS>(mu)
    }
}

/// The integrals from K(m) and E(m) (λ > [`SERIES_LIMIT`]): three divisions, by 1 + λ,
/// 1 − λ and λ (m = 2λ/(1 + λ), 1 − m = (1 − λ)/(1 + λ)).
#[inline]
fn elliptic(lambda: Real) -> LoopIntegrals {
    let inv_q = 1.0 / (1.0 + lambda);
    let inv_l = 1.0 / lambda;
    let m = 2.0 * lambda * inv_q;
    let mc = (1.0 - lambda) * inv_q;
    let inv_mc = (1.0 + lambda) / (1.0 - lambda);
    let inv_m = 0.5 * (1.0 + lambda) * inv_l;
    // The crate refuses only m > 1 or NaN; λ < 1 keeps m < 1.
    let (k, e) = ellip::ellipke(m).unwrap_or((Real::NAN, Real::NAN));
    // A(ν, q) = ∫₀^{π/2} sin^{2q}θ (1 − m sin²θ)^{−ν} dθ.
    let a10 = k;
    let a30 = e * inv_mc;
    let a50 = (2.0 * (2.0 - m) * e - mc * k) * (inv_mc * inv_mc) * (1.0 / 3.0);
    let a31 = (a30 - a10) * inv_m;
    let a51 = (a50 - a30) * inv_m;
    let a52 = (a51 - a31) * inv_m;
    let s3 = FRAC_2_PI * inv_q * inv_q.sqrt();
    let s5 = s3 * inv_q;
    LoopIntegrals {
        j30: s3 * a30,
        l3: s3 * (2.0 * a31 - a30) * inv_l,
        j50: s5 * a50,
        l5: s5 * (2.0 * a51 - a50) * inv_l,
        j52: s5 * (4.0 * a52 - 4.0 * a51 + a50),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// J(ν, p; λ) by the trapezoidal rule, which converges geometrically for a periodic
    /// analytic integrand (Trefethen & Weideman 2014): an independent evaluation.
    fn quadrature(nu: Real, p: i32, lambda: Real) -> Real {
        let n = 20000;
        let h = 2.0 * std::f64::consts::PI / n as Real;
        (0..n)
            .map(|i| {
                let phi = i as Real * h;
                phi.cos().powi(p) * (1.0 - lambda * phi.cos()).powf(-nu)
            })
            .sum::<Real>()
            / n as Real
    }

    #[test]
    fn both_evaluations_match_quadrature_on_both_sides_of_the_switch() {
        for lambda in [1e-6, 0.05, 0.1, 0.15, 0.1500001, 0.2, 0.3, 0.5, 0.8, 0.95] {
            let j = LoopIntegrals::at(lambda);
            let want = [
                (j.j30, quadrature(1.5, 0, lambda)),
                (j.l3 * lambda, quadrature(1.5, 1, lambda)),
                (j.j50, quadrature(2.5, 0, lambda)),
                (j.l5 * lambda, quadrature(2.5, 1, lambda)),
                (j.j52, quadrature(2.5, 2, lambda)),
            ];
            for (i, (got, want)) in want.iter().enumerate() {
                // The quadrature of an odd integral sums O(1) terms to O(λ): 1e-14 absolute.
                assert!(
                    (got - want).abs() <= 1e-12 * want.abs() + 1e-14,
                    "λ = {lambda}, integral {i}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn the_series_and_the_elliptic_form_agree_where_they_meet() {
        for lambda in [0.15, 0.16, 0.2] {
            let (a, b) = (series(lambda), elliptic(lambda));
            for (x, y) in [
                (a.j30, b.j30),
                (a.l3, b.l3),
                (a.j50, b.j50),
                (a.l5, b.l5),
                (a.j52, b.j52),
            ] {
                assert!((x - y).abs() <= 5e-14 * y.abs(), "λ = {lambda}: {x} vs {y}");
            }
        }
    }
}
