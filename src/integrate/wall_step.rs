//! The near-wall laws integrated after each sub-step's RK4 update.

use super::Physics;
use super::fluid::fluid_rotation;
use crate::data::Data;
use crate::flow::FlowField;
use crate::geometry::WallSample;
use crate::math::{Real, Vec3};

/// The laws integrated after each sub-step's RK4 update (too stiff or too non-smooth for
/// it), over a sub-step of `h` \[s\] that ended at `t` \[s\] at the state of `data`, with the
/// contact memory committed there, `wall` the wall and `u` the fluid velocity \[m/s\] there,
/// and `f_start` \[N\] the contact
/// force at the sub-step's start (`onset`: the robot touched the wall in this sub-step), in
/// this order: ω relaxes towards the fluid's rotation
/// ½∇×u ([`crate::forces::RotationLaw`]); the near-wall resistance
/// ([`crate::forces::LubricationLaw`]) acts on v and ω implicitly; at the onset of a contact
/// the approach speed loses the film's share ([`crate::forces::WetImpactLaw`]); the Coulomb
/// impulse of
/// [`crate::forces::FrictionLaw`] with the normal impulse ½(F_start + F_end) h acts at the
/// contact point.
#[allow(clippy::too_many_arguments)]
pub(super) fn wall_step(
    ph: &Physics,
    data: &mut Data,
    wall: &WallSample,
    u: &Vec3,
    f_start: Real,
    onset: bool,
    t: Real,
    h: Real,
) {
    let laws = ph.laws;
    let fluid = if ph.flow.is_uniform() {
        Vec3::zeros()
    } else {
        fluid_rotation(ph.flow, &data.position, t)
    };
    data.angular_velocity = laws.rotation.relax(&data.angular_velocity, &fluid, h);
    let gap = wall.gap(laws.robot.radius);
    if laws.lubrication.is_on() && !wall.far {
        // The fluid at the wall: at rest under a no-slip profile, the flow itself under the
        // uniform one (which slides along the wall).
        let u_wall = if ph.flow.is_uniform() {
            *u
        } else {
            ph.flow.velocity(&wall.closest, t)
        };
        let (v, w) = laws.lubrication.relax(
            &data.velocity,
            &data.angular_velocity,
            gap,
            &wall.normal,
            u,
            &u_wall,
            h,
            !laws.wet_impact.is_on(),
        );
        data.velocity = v;
        data.angular_velocity = w;
    }
    if onset && laws.wet_impact.is_on() {
        let n = &wall.normal;
        let vn = data.velocity.dot(n);
        if vn < 0.0 {
            data.velocity -= n * (vn * (1.0 - laws.wet_impact.factor(-vn)));
        }
    }
    let d = -gap;
    if !laws.friction.is_on() || (d <= 0.0 && f_start <= 0.0) {
        return;
    }
    let f_end = if d > 0.0 {
        laws.contact.magnitude(d, &data.contact)
    } else {
        0.0
    };
    let normal_impulse = 0.5 * (f_start + f_end) * h;
    let (dv, dw) = laws.friction.impulse(
        &data.velocity,
        &data.angular_velocity,
        &wall.normal,
        normal_impulse,
    );
    data.velocity += dv;
    data.angular_velocity += dw;
}
