//! The `field` mode's current solve: currents that make a field B and a gradient along it
//! (b̂·∇)B at a point, by least squares, within the limits.
//!
//! With b̂ = B_t/|B_t| fixed, both targets are linear in the currents (MPEM formulation,
//! Petruska et al. 2017; Kummer et al. 2010 eq. 7 with the force per unit moment):
//!
//! Σ_k I_k b_k = B_t,  Σ_k I_k g_kᵀ b̂ = G_t,
//!
//! b_k, g_k coil k's field and gradient per ampere. The field comes first (the moment's
//! direction, hence what the gradient means, depends on it): in the currents scaled by their
//! limits, x_k = I_k / I_max,k,
//!
//! 1. x_B, the minimum-norm solution of the field rows A_B x = B_t (SVD; singular values below
//!    1e-10 of the largest dropped: rounding, not coils), and P = 1 − A_B⁺A_B, the projector onto the currents that
//!    make no field there;
//! 2. the gradient rows in that null space, M = A_G P, r = G_t − A_G x_B: x = x_B + y with the
//!    minimum-norm least-squares y = M⁺r when x is within every limit (a reachable target is
//!    met exactly),
//! 3. else the damped least-squares y(μ) = Σ_i σ_i/(σ_i² + μ)(u_iᵀr) v_i (Tikhonov,
//!    Levenberg–Marquardt) with the smallest damping μ for which x meets every limit
//!    (bisection on log μ): the best gradient within the ellipsoid |y| ≤ |y(μ)| with the field
//!    kept exactly, never the huge, uselessly scaled currents a near-singular direction asks
//!    for; or, if closer, the exact y scaled by the largest factor within the limits (the
//!    command's direction kept). If the field alone exceeds the limits it is scaled down into
//!    them (its direction kept). The limits are never exceeded. Where they bind this is a
//!    feasible least-squares approximation, not the box-constrained optimum (which could also
//!    move currents within the null space to free room).

use nalgebra::{DMatrix, DVector};

use crate::actuation::{CoilSystem, Currents, Field};
use crate::math::{Real, Vec3};

/// Bisection steps on log μ (each halves the bracket of log μ; 60 reach rounding).
const BISECTIONS: usize = 60;

/// The pseudo-inverse parts of `m`: its thin SVD with the singular values below 1e-10 of the
/// largest set to zero (`None` if the SVD fails).
fn svd_parts(m: DMatrix<Real>) -> Option<(DMatrix<Real>, DVector<Real>, DMatrix<Real>)> {
    let svd = m.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let mut sigma = svd.singular_values;
    let cutoff = 1e-10 * sigma.max();
    sigma.iter_mut().for_each(|s| {
        if *s <= cutoff {
            *s = 0.0;
        }
    });
    Some((u, sigma, v_t))
}

/// The damped least-squares solutions y(μ) = Σ_i σ_i/(σ_i² + μ) (u_iᵀ r) v_i of one right-hand
/// side r (μ = 0: the minimum-norm least-squares solution), with u_iᵀ r computed once: the
/// bisections below evaluate it some hundred times per solve.
struct Damped {
    /// σ_i (zero: dropped).
    sigma: Vec<Real>,
    /// u_iᵀ r.
    c: Vec<Real>,
    /// vᵀ, one row per σ_i.
    v_t: DMatrix<Real>,
}

impl Damped {
    fn new(
        u: &DMatrix<Real>,
        sigma: &DVector<Real>,
        v_t: DMatrix<Real>,
        r: &DVector<Real>,
    ) -> Self {
        let c = u.transpose() * r;
        Self {
            sigma: sigma.iter().copied().collect(),
            c: c.iter().copied().collect(),
            v_t,
        }
    }

    /// y(μ) into `out` (its length the number of unknowns).
    fn at_into(&self, mu: Real, out: &mut [Real]) {
        out.iter_mut().for_each(|x| *x = 0.0);
        for (s, (&sv, &ci)) in self.sigma.iter().zip(&self.c).enumerate() {
            if sv > 0.0 {
                let k = sv / (sv * sv + mu) * ci;
                for (x, v) in out.iter_mut().zip(self.v_t.row(s).iter()) {
                    *x += v * k;
                }
            }
        }
    }

    /// y(μ).
    fn at(&self, mu: Real) -> DVector<Real> {
        let mut y = DVector::zeros(self.v_t.ncols());
        self.at_into(mu, y.as_mut_slice());
        y
    }
}

/// The largest k ∈ \[0, 1\] for which the scaled currents x + k y (x within the limits; the
/// current of coil j is L_j times its entry, L_j its limit) meet every coil's limit and the
/// power limit.
fn scale_within(system: &CoilSystem, x: &[Real], y: &[Real], limit: &[Real]) -> Real {
    let mut k: Real = 1.0;
    for (&xj, &yj) in x.iter().zip(y) {
        if yj > 0.0 {
            k = k.min((1.0 - xj) / yj);
        } else if yj < 0.0 {
            k = k.min((-1.0 - xj) / yj);
        }
    }
    if let Some(pmax) = system.max_power {
        // a k² + 2 b k + c ≤ P_max, c ≤ P_max at k = 0.
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for (j, coil) in system.coils.iter().enumerate() {
            let w = coil.resistance * limit[j] * limit[j];
            a += w * y[j] * y[j];
            b += w * x[j] * y[j];
            c += w * x[j] * x[j];
        }
        if a > 0.0 {
            let root = (-b + (b * b - a * (c - pmax)).max(0.0).sqrt()) / a;
            k = k.min(root);
        }
    }
    k.max(0.0)
}

/// The currents \[A\] for the field `b` \[T\] (non-zero) and the gradient along it `g` \[T/m\]
/// at a point where the coils' unit fields are `unit` (one per coil), within the limits.
pub fn solve_currents(system: &CoilSystem, unit: &[Field], b: &Vec3, g: &Vec3) -> Currents {
    let n = unit.len();
    let dir = b / b.norm();
    let limit: Vec<Real> = system.coils.iter().map(|c| c.max_current).collect();
    let a_b = DMatrix::from_fn(3, n, |r, k| unit[k].b[r] * limit[k]);
    let along: Vec<Vec3> = unit.iter().map(|u| u.g.transpose() * dir).collect();
    let a_g = DMatrix::from_fn(3, n, |r, k| along[k][r] * limit[k]);
    let to_currents = |x: &DVector<Real>| {
        let mut out = Currents::zeros(n);
        for (k, i) in out.as_mut_slice().iter_mut().enumerate() {
            *i = x[k] * limit[k];
        }
        out
    };
    let within = |c: &Currents| system.headroom(c.as_slice()) >= 1.0;
    // 1. The field, and the projector onto the currents that make none.
    let Some((ub, sb, vb)) = svd_parts(a_b.clone()) else {
        return Currents::zeros(n);
    };
    let x_b = Damped::new(
        &ub,
        &sb,
        vb.clone(),
        &DVector::from_column_slice(b.as_slice()),
    )
    .at(0.0);
    let mut field_only = to_currents(&x_b);
    if !within(&field_only) {
        let k = system.headroom(field_only.as_slice());
        field_only.as_mut_slice().iter_mut().for_each(|i| *i *= k);
        return field_only;
    }
    let mut pinv_a = DMatrix::zeros(n, 3);
    for (s, &sv) in sb.iter().enumerate() {
        if sv > 0.0 {
            pinv_a += vb.row(s).transpose() * ub.column(s).transpose() / sv;
        }
    }
    let p = DMatrix::identity(n, n) - pinv_a * &a_b;
    // 2. The gradient with the field kept.
    let r = DVector::from_column_slice(g.as_slice()) - &a_g * &x_b;
    let m = a_g * p;
    let Some((u, sigma, v_t)) = svd_parts(m.clone()) else {
        return field_only;
    };
    let damped = Damped::new(&u, &sigma, v_t, &r);
    let y0 = damped.at(0.0);
    let exact = to_currents(&(&x_b + &y0));
    if within(&exact) {
        return exact;
    }
    // x_b + k y (y = y(μ) or y0, the scratch `y`) as currents, without allocating.
    let mut y = vec![0.0; n];
    let currents_of = |y: &[Real], k: Real| {
        let mut out = Currents::zeros(n);
        for (j, i) in out.as_mut_slice().iter_mut().enumerate() {
            *i = (x_b[j] + y[j] * k) * limit[j];
        }
        out
    };
    // The residual of the gradient rows for the currents `c`.
    let residual = |c: &Currents| {
        let x = DVector::from_fn(n, |k, _| c.as_slice()[k] / limit[k]);
        (&m * (x - &x_b) - &r).norm()
    };
    // Candidate: the exact gradient currents scaled by the largest factor within the limits
    // (the command's direction kept, shorter): k ≤ 1 meeting every coil's |x_j + k y_j| ≤ 1
    // (linear in k) and the power Σ R_j L_j² (x_j + k y_j)² ≤ P_max (quadratic), in closed
    // form, then stepped down by ulps while rounding leaves a limit exceeded.
    let mut k_lo = scale_within(system, x_b.as_slice(), y0.as_slice(), &limit);
    while k_lo > 0.0 && !within(&currents_of(y0.as_slice(), k_lo)) {
        k_lo = if k_lo > 1e-300 {
            k_lo * (1.0 - 4.0 * Real::EPSILON)
        } else {
            0.0
        };
    }
    let scaled = to_currents(&(&x_b + &y0 * k_lo));
    // 3. The smallest damping within the limits: from σ_max² · 1e-16 (all but undamped) to
    // σ_max² · 1e16 (all but the field alone).
    let s2 = sigma.max() * sigma.max();
    if s2 <= 0.0 {
        return field_only;
    }
    let (mut lo, mut hi) = ((s2 * 1e-16).ln(), (s2 * 1e16).ln());
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        damped.at_into(mid.exp(), &mut y);
        if within(&currents_of(&y, 1.0)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let mut best = to_currents(&(&x_b + damped.at(hi.exp())));
    // Rounding at the bracket's feasible end: never above a limit.
    system.limit(best.as_mut_slice());
    // The better of the damped and the scaled currents.
    if residual(&scaled) < residual(&best) {
        scaled
    } else {
        best
    }
}
