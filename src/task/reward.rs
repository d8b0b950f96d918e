//! The dense reward of eq. 26.

use crate::math::Real;
use crate::spec::RewardSpec;

/// R_t = w_p Δd − w_c ‖F_c‖ (+ bonus when d_target < radius) (eq. 26).
///
/// `d_prev`, `d_now`: distance to the target before and after the step \[m\]; `f_contact`:
/// ‖F_c‖ after the step \[N\]; `radius`: target radius \[m\]. Returns the reward and whether the
/// target was reached.
///
/// ```
/// use endonav::task::reward;
/// use endonav::spec::RewardSpec;
/// // Table II row 3: 0.09691 of progress reward plus the 5000 bonus, no contact.
/// let (r, reached) = reward(&RewardSpec::default(), 0.0004 + 0.09691 / 5000.0, 0.0004, 0.0, 5e-4);
/// assert!(reached && (r - 5000.09691).abs() < 1e-9);
/// ```
#[inline]
pub fn reward(
    w: &RewardSpec,
    d_prev: Real,
    d_now: Real,
    f_contact: Real,
    radius: Real,
) -> (Real, bool) {
    let reached = d_now < radius;
    let mut r = w.progress * (d_prev - d_now) - w.contact * f_contact;
    if reached {
        r += w.bonus;
    }
    (r, reached)
}
