//! Wall effect on the drag of a sphere in a tube.

/// Largest confinement λ = r/R used by [`haberman_sayre`] (larger values are clamped; the same
/// limit as the drag law's local wall factor).
pub const LAMBDA_MAX: f64 = 0.95;

/// Haberman–Sayre wall-correction factor K(λ) for a sphere moving along the axis of a
/// cylindrical tube, λ = r/R (sphere radius over tube radius), at low Reynolds number:
///
/// K(λ) = (1 − 0.75857 λ⁵) / (1 − 2.1050 λ + 2.0865 λ³ − 1.7068 λ⁵ + 0.72603 λ⁶)
///
/// (Haberman, W. L. & Sayre, R. M. 1958, "Motion of rigid and fluid spheres in stationary and
/// moving liquids inside cylindrical tubes", David Taylor Model Basin Report 1143). The Stokes
/// drag in the tube is K · 6πηr·(v − u). K(0) = 1; `lambda` is clamped to \[0, [`LAMBDA_MAX`]\]
/// (the fit is an extrapolation near the wall; the formula stays finite up to λ = 1, K(1) ≈ 331).
///
/// ```
/// use endonav::forces::haberman_sayre;
/// assert_eq!(haberman_sayre(0.0), 1.0);
/// assert!((haberman_sayre(0.5) - 5.870005).abs() < 1e-6);
/// // The paper's robot (r = 250 µm) in its 1.5 mm tube: λ = 1/6, K = 1.51817.
/// assert!((haberman_sayre(1.0 / 6.0) - 1.51817).abs() < 1e-5);
/// ```
#[inline]
pub fn haberman_sayre(lambda: f64) -> f64 {
    let l = lambda.clamp(0.0, LAMBDA_MAX);
    let l2 = l * l;
    let l3 = l2 * l;
    let l5 = l3 * l2;
    let l6 = l3 * l3;
    (1.0 - 0.75857 * l5) / (1.0 - 2.1050 * l + 2.0865 * l3 - 1.7068 * l5 + 0.72603 * l6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unconfined_limit_is_one() {
        // λ → 0: an unbounded fluid, Stokes' law unchanged.
        assert_eq!(haberman_sayre(0.0), 1.0);
        assert_eq!(haberman_sayre(-0.1), 1.0);
    }

    #[test]
    fn small_confinement_slope_is_faxens() {
        // The first-order centerline correction K ≈ 1 + 2.104 λ (Faxén 1922; Bohlin 1960
        // gives 2.10444): independent of the Haberman–Sayre fit.
        let l = 1e-6;
        let slope = (haberman_sayre(l) - 1.0) / l;
        assert!((slope - 2.10444).abs() < 2e-3, "{slope}");
    }

    #[test]
    fn grows_monotonically_to_the_wall() {
        let mut last = 1.0;
        for k in 1..=95 {
            let v = haberman_sayre(k as f64 / 100.0);
            assert!(v > last && v.is_finite());
            last = v;
        }
        assert_eq!(haberman_sayre(2.0), haberman_sayre(LAMBDA_MAX));
    }
}
