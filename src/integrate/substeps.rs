//! How many sub-steps a step needs (the rule of the module's header).

use super::Integrator;
use crate::data::Data;
use crate::forces::{ContactLaw, Law};
use crate::math::Real;
use crate::spec::IntegratorSpec;

/// Relative margin by which [`single_substep_suffices`] stays inside the full rule's
/// one-sub-step region, so that rounding in its cube-root-free comparisons never changes the
/// answer.
const FAST_MARGIN: Real = 1e-9;

/// The constants of [`substeps`]' cube-root-free test for one sub-step, from the model.
#[derive(Clone, Copy, Debug)]
pub struct SubstepRule {
    /// 1/K \[m^{3/2}/N\].
    inv_k: Real,
    /// 1.25 m / K, so that X = this × v_n² \[m^{5/2}\] (up to rounding).
    impact: Real,
    /// Largest stiffness for ω dt ≤ stability, m (stability/dt)², less the margin \[N/m\].
    s_max: Real,
    /// q³ with q = s_max / (p K / (1 − set ratio)): the static F/K above which the unloading
    /// top is too stiff, less the margin \[m^{3/2}\].
    q3: Real,
    /// Whether the floor of the peak estimate (1e-9 m) passes the stability test.
    floor_ok: bool,
    /// 1 / (resolution × (1 − margin)) and 1 / (contact resolution × (1 − margin)) \[-\].
    inv_resolution: Real,
    inv_contact_resolution: Real,
}

impl SubstepRule {
    /// 1 / (the resolution in force × (1 − margin)): the contact resolution when `coarse`.
    #[inline(always)]
    fn travel_scale(&self, coarse: bool) -> Real {
        if coarse {
            self.inv_contact_resolution
        } else {
            self.inv_resolution
        }
    }

    /// The rule's constants for the contact law `law`, the robot's mass `mass` \[kg\], the
    /// step `dt` \[s\] and the integrator settings.
    pub fn new(law: &ContactLaw, mass: Real, dt: Real, spec: &IntegratorSpec) -> Self {
        let k = law.stiffness;
        let tight = 1.0 - FAST_MARGIN;
        let s = spec.stability / dt;
        let s_max = mass * s * s * tight;
        let c = law.exponent * k / (1.0 - law.set_ratio).max(0.05);
        let q = s_max / c;
        Self {
            inv_k: 1.0 / k,
            impact: 1.25 * mass / k,
            s_max,
            q3: q * q * q * tight,
            floor_ok: 1e-9 <= q * q * tight,
            inv_resolution: 1.0 / (spec.resolution * tight),
            inv_contact_resolution: 1.0 / (spec.contact_resolution * tight),
        }
    }
}

/// Whether [`substeps`] gives 1 for the expected peak from the static push (no impact
/// estimate), decided without the cube root: the rule's three conditions, raised to powers,
/// each with a relative margin so that rounding never turns a "no" of the full rule into a
/// "yes" here. `vn2`: squared normal speed \[m²/s²\]; `push`: normal push \[N\];
/// `travel`: normal travel in one step over the resolution, less the margin
/// ([`SubstepRule::travel_scale`]) \[m\]. `false` means "compute it in full".
#[inline(always)]
fn single_substep_suffices(
    law: &ContactLaw,
    rule: &SubstepRule,
    data: &Data,
    d_now: Real,
    vn2: Real,
    push: Real,
    travel: Real,
) -> bool {
    let tight = 1.0 - FAST_MARGIN;
    // Margins of 1e-9 dwarf the few-ulp differences between x, y here and in `substeps`.
    let y = push * rule.inv_k;
    let x = rule.impact * vn2;
    // The impact estimate X^{2/5} exceeds d_static = y^{2/3} exactly when X³ > y⁵.
    let y2 = y * y;
    if x * x * x >= y2 * y2 * y * tight {
        return false;
    }
    // ω dt ≤ stability  ⇔  stiffness ≤ m (stability / dt)².
    if law.stiffness_at(d_now, &data.contact) > rule.s_max {
        return false;
    }
    // Unloading top c·sqrt(max(y^{2/3}, 1e-9)) ≤ s_max  ⇔  y ≤ q³ and 1e-9 ≤ q².
    if y > rule.q3 || !rule.floor_ok {
        return false;
    }
    // Normal travel ≤ resolution × max(d_now, y^{2/3}, 1e-9).
    let t = travel;
    t <= d_now || t <= 1e-9 || t * t * t <= y2
}

/// How many sub-steps the coming step needs (1 in free flight).
pub fn substeps(integrator: &Integrator, law: &ContactLaw, data: &Data) -> u32 {
    let rule = &integrator.rule;
    let f = &data.forces;
    if law.stiffness <= 0.0 {
        return 1;
    }
    let dt = integrator.dt;
    let m = integrator.mass;
    let v = &data.velocity;
    let non_contact = f.total - f[Law::Contact];
    let reach = v.norm() * dt + non_contact.norm() / m * dt * dt;
    if f.gap > reach && data.contact.max_indentation <= 0.0 {
        return 1;
    }
    let vn = v.dot(&f.normal);
    let approach = (-vn).max(0.0);
    let push = (-non_contact.dot(&f.normal)).max(0.0);
    let k = law.stiffness;
    // Expected peak indentation: now, static under the push, or from the approach energy
    // (½ m v² = 0.4 K d^{5/2}).
    let d_now = (-f.gap).max(0.0);
    // d_static = (F/K)^{2/3}; d_impact = X^{2/5}, X = 1.25 m v²/K, is the larger exactly when
    // X > (F/K)^{5/3} = (F/K)·d_static, so the power is taken only then (rarely: impacts).
    let spec = &integrator.settings;
    // Normal motion that changes an indentation: any while in contact, only the approach
    // before it (a robot leaving the wall needs no resolution).
    // The coarser in-contact bound holds while this step cannot reach the force's zero
    // (the release at d_0 = set ratio × d_m), the other non-smooth end of the law.
    let d_release = law.set_ratio * d_now.max(data.contact.max_indentation);
    let normal_speed = if d_now <= 0.0 { approach } else { vn.abs() };
    let coarse = d_now > 0.0 && d_now - d_release > 2.0 * vn.abs() * dt;
    let vn2 = approach * approach;
    let travel = normal_speed * dt * rule.travel_scale(coarse);
    if single_substep_suffices(law, rule, data, d_now, vn2, push, travel) {
        return 1;
    }
    let resolution = if coarse {
        spec.contact_resolution
    } else {
        spec.resolution
    };
    let y = push / k;
    let x = 1.25 * m * approach * approach / k;
    let cy = y.cbrt();
    let d_static = cy * cy;
    let d_peak_estimate = if x > y * d_static {
        x.powf(0.4)
    } else {
        d_static
    };
    // Stiffness: the local one on the current branch, or, for the coming peak, the top of
    // the unloading branch (the stiffest part of an impact).
    let d_coming = d_peak_estimate.max(1e-9);
    let unload_top = law.exponent * k * d_coming.sqrt() / (1.0 - law.set_ratio).max(0.05);
    let stiffness = law.stiffness_at(d_now, &data.contact).max(unload_top);
    let d_peak = d_now.max(d_coming);
    let omega = (stiffness / m).sqrt();
    let n_stab = (omega * dt / spec.stability).ceil();
    let n_res = (normal_speed * dt / (resolution * d_peak)).ceil();
    n_stab.max(n_res).clamp(1.0, spec.max_substeps as Real) as u32
}
