//! The flow near the robot that the stages read: the lumen radius, the fluid velocity and
//! acceleration (memoised per time instant when uniform), the flow at the wall, the rotation.

use super::Physics;
use crate::flow::{FD_SPACE_STEP, Flow, FlowField};
use crate::forces::FlowLocal;
use crate::geometry::WallSample;
use crate::math::{Real, Vec3};

/// The local lumen radius the drag law reads at `p` \[m\] (NaN when it reads none).
#[inline(always)]
pub(super) fn lumen_radius(ph: &Physics, p: &Vec3) -> Real {
    if ph.laws.drag.is_local() {
        ph.flow.local_radius(p)
    } else {
        Real::NAN
    }
}

/// The flow near the robot at `p` \[m\] and time `t` \[s\] that the lift and the
/// fluid-acceleration force read, with `u` the fluid velocity there \[m/s\] and `wall` the
/// nearest wall: Du/Dt = ∂u/∂t ([`FlowField::acceleration`]: exact for the uniform flow) +
/// (u·∇)u (central difference along u over [`FD_SPACE_STEP`], zero for a flow uniform in
/// space) and u at the nearest wall point when the lift can act there (u itself for a flow
/// uniform in space). Zeros (and `u` at the wall) when no law reads it.
#[inline(always)]
pub(super) fn flow_local(
    ph: &Physics,
    p: &Vec3,
    u: &Vec3,
    wall: &WallSample,
    t: Real,
    memo: &mut FluidMemo,
) -> FlowLocal {
    let laws = ph.laws;
    let mut out = FlowLocal {
        acceleration: Vec3::zeros(),
        wall_velocity: *u,
    };
    if !laws.reads_flow_local() {
        return out;
    }
    if laws.added_mass.is_on() {
        let mut a = memo.acceleration(ph.flow, p, t);
        let speed = u.norm();
        if !ph.flow.is_uniform() && speed > 0.0 {
            let step = u * (FD_SPACE_STEP / speed);
            let du = ph.flow.velocity(&(p + step), t) - ph.flow.velocity(&(p - step), t);
            a += du * (speed / (2.0 * FD_SPACE_STEP));
        }
        out.acceleration = a;
    }
    // A flow uniform in space moves at the wall point as at the centre: no shear to read.
    if laws.lift.is_on()
        && !ph.flow.is_uniform()
        && !wall.far
        && laws.lift.taper(wall.gap(laws.robot.radius)) > 0.0
    {
        out.wall_velocity = ph.flow.velocity(&wall.closest, t);
    }
    out
}

/// The fluid velocity, evaluated once per time instant when the flow is uniform in space
/// (RK4 stages 2 and 3 share a time, and stage 4 shares its time with the step's end).
pub(super) struct FluidMemo {
    uniform: bool,
    t_bits: u64,
    u: Vec3,
    /// The time of `a` (bits) and ∂u/∂t there \[m/s²\].
    a_bits: u64,
    a: Vec3,
}

impl FluidMemo {
    pub(super) fn new(flow: &Flow) -> Self {
        Self {
            uniform: flow.is_uniform(),
            t_bits: u64::MAX,
            u: Vec3::zeros(),
            a_bits: u64::MAX,
            a: Vec3::zeros(),
        }
    }

    /// Stores ∂u/∂t = `a` \[m/s²\] for the time `t` \[s\] of a uniform flow (known otherwise,
    /// e.g. from the rotor).
    #[inline(always)]
    pub(super) fn seed_acceleration(&mut self, t: Real, a: Vec3) {
        self.a_bits = t.to_bits();
        self.a = a;
    }

    /// ∂u/∂t at `p`, `t` \[m/s²\], evaluated once per time instant when the flow is uniform.
    #[inline(always)]
    pub(super) fn acceleration(&mut self, flow: &Flow, p: &Vec3, t: Real) -> Vec3 {
        if !self.uniform {
            return flow.acceleration(p, t);
        }
        if self.a_bits != t.to_bits() {
            self.a = flow.acceleration(p, t);
            self.a_bits = t.to_bits();
        }
        self.a
    }

    #[inline(always)]
    pub(super) fn velocity(&mut self, flow: &Flow, p: &Vec3, t: Real) -> Vec3 {
        if !self.uniform {
            return flow.velocity(p, t);
        }
        if self.t_bits != t.to_bits() {
            self.u = flow.velocity(p, t);
            self.t_bits = t.to_bits();
        }
        self.u
    }
}

/// The fluid's rotation rate Ω = ½ ∇×u at `p` \[m\], `t` \[s\] \[rad/s\], by central differences
/// over [`FD_SPACE_STEP`].
pub(super) fn fluid_rotation(flow: &Flow, p: &Vec3, t: Real) -> Vec3 {
    let h = FD_SPACE_STEP;
    let d = |axis: usize| {
        let mut e = Vec3::zeros();
        e[axis] = h;
        (flow.velocity(&(p + e), t) - flow.velocity(&(p - e), t)) / (2.0 * h)
    };
    let (dx, dy, dz) = (d(0), d(1), d(2));
    // (∇×u)_x = ∂u_z/∂y − ∂u_y/∂z, and cyclically.
    Vec3::new(dy.z - dz.y, dz.x - dx.z, dx.y - dy.x) * 0.5
}
