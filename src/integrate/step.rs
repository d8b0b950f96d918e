//! One logged step: the RK4 stages and sub-steps, and the forces at a state.

use super::Physics;
use super::fluid::{FluidMemo, flow_local, lumen_radius};
use super::magnet::{CoilMagnet, StageMagnet, Uniform};
use super::substeps::substeps;
use super::wall_step::wall_step;
use crate::actuation::{CoilDrive, Currents, Field};
use crate::data::Data;
use crate::flow::FlowField;
use crate::forces::{
    FlowLocal, ForceBreakdown, ForceLaws, Law, Sample, evaluate, evaluate_in, stage_total,
};
use crate::geometry::{Wall, WallCache};
use crate::math::{Real, Vec3};

/// Every force at the state of `data`, sampling the wall exactly and the flow at `data.t`
/// (what `Simulation::forward` stores): the wall sample and the lumen radius are kept in
/// `data` for [`reevaluate`].
pub fn forward(ph: &Physics, data: &mut Data) -> ForceBreakdown {
    data.wall = ph.anatomy.query(&data.position, &mut data.wall_cache);
    data.lumen_radius = lumen_radius(ph, &data.position);
    let u = ph.flow.velocity(&data.position, data.t);
    let memo = &mut FluidMemo::new(ph.flow);
    data.flow_local = flow_local(ph, &data.position, &u, &data.wall, data.t, memo);
    evaluate(ph.laws, &sample_of(data, &u, &data.gradient, 0.0))
}

/// Every force at the state of `data` from the environment sampled there last (the wall, the
/// fluid velocity and the lumen radius of `data.forces`): no wall or flow query, e.g. after
/// the obstacles near the robot changed.
pub fn reevaluate(laws: &ForceLaws, data: &Data) -> ForceBreakdown {
    evaluate(
        laws,
        &sample_of(data, &data.forces.fluid_velocity, &data.gradient, 0.0),
    )
}

/// The sample of the state of `data` with the fluid velocity `u` \[m/s\] and the applied
/// `gradient` \[T/m\], `obstacle_dt` \[s\] into the step.
#[inline(always)]
fn sample_of<'a>(data: &'a Data, u: &'a Vec3, gradient: &'a Vec3, obstacle_dt: Real) -> Sample<'a> {
    Sample {
        position: &data.position,
        velocity: &data.velocity,
        gradient,
        fluid_velocity: u,
        wall: &data.wall,
        lumen_radius: data.lumen_radius,
        contact: &data.contact,
        obstacles: &data.near_obstacles,
        obstacle_dt,
        flow: &data.flow_local,
    }
}

/// What every RK4 stage of a step shares.
struct Stage<'a> {
    /// The forces fixed through the step (magnetic + weight) \[N\].
    fixed: Vec3,
    /// The applied gradient \[T/m\].
    gradient: Vec3,
    /// 1/m \[1/kg\].
    inv_m: Real,
    /// The obstacles near the robot this step.
    near: &'a [crate::forces::NearObstacle],
    /// The logged step's start time \[s\].
    t_start: Real,
    /// The stage time \[s\].
    t: Real,
    /// The contact memory, frozen through the stages.
    contact: crate::forces::ContactState,
}

/// The acceleration \[m/s²\] at an RK4 stage state (`ps`, `vs`) at the stage's time, with the
/// fluid velocity `u` if already known.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn stage_acceleration<const ALL_LAWS: bool, M: StageMagnet>(
    ph: &Physics,
    st: &Stage,
    ps: &Vec3,
    vs: &Vec3,
    u: Option<Vec3>,
    memo: &mut FluidMemo,
    cache: &mut WallCache,
    magnet: &M,
) -> Vec3 {
    let wall = ph.anatomy.query_within(ps, ph.integrator.reach, cache);
    let u = match u {
        Some(u) => u,
        None => memo.velocity(ph.flow, ps, st.t),
    };
    let local = if ALL_LAWS {
        flow_local(ph, ps, &u, &wall, st.t, memo)
    } else {
        FlowLocal::default()
    };
    let s = Sample {
        flow: &local,
        position: ps,
        velocity: vs,
        gradient: &st.gradient,
        fluid_velocity: &u,
        wall: &wall,
        lumen_radius: lumen_radius(ph, ps),
        contact: &st.contact,
        obstacles: st.near,
        obstacle_dt: st.t - st.t_start,
    };
    if M::ON {
        (stage_total::<ALL_LAWS>(ph.laws, &s, &st.fixed) + magnet.force(ps)) * st.inv_m
    } else {
        stage_total::<ALL_LAWS>(ph.laws, &s, &st.fixed) * st.inv_m
    }
}

/// Advances `data` by one logged step with the applied `gradient` held, leaving
/// `data.forces` evaluated at the new state. Returns the number of sub-steps.
pub fn advance(ph: &Physics, data: &mut Data, gradient: &Vec3) -> u32 {
    // The paper's model compiles to a step that never looks at the near-wall laws.
    if ph.laws.beyond_paper() {
        advance_with::<true, _>(ph, data, gradient, &Uniform)
    } else {
        advance_with::<false, _>(ph, data, gradient, &Uniform)
    }
}

/// Advances `data` by one logged step of a coil mode: the coil `currents` \[A\] held, the
/// magnetic force evaluated from the coils' field at every stage's position (`start`: their
/// field at `data.position`, already evaluated). Returns the number of sub-steps.
pub fn advance_coils(
    ph: &Physics,
    data: &mut Data,
    drive: &CoilDrive,
    currents: &Currents,
    start: &Field,
) -> u32 {
    let magnet = CoilMagnet {
        drive,
        currents,
        magnetisation: &ph.laws.magnetisation,
        start: ph.laws.magnetisation.force(start),
    };
    if ph.laws.beyond_paper() {
        advance_with::<true, _>(ph, data, &Vec3::zeros(), &magnet)
    } else {
        advance_with::<false, _>(ph, data, &Vec3::zeros(), &magnet)
    }
}

/// [`advance`] and [`advance_coils`]: the near-wall laws (and the flow near the robot they
/// read) only when `ALL_LAWS`, a position-dependent magnetic force only with a coil magnet.
#[inline(always)]
fn advance_with<const ALL_LAWS: bool, M: StageMagnet>(
    ph: &Physics,
    data: &mut Data,
    gradient: &Vec3,
    magnet: &M,
) -> u32 {
    let (laws, integ) = (ph.laws, ph.integrator);
    let rotor = integ.rotor.as_ref();
    let n = substeps(integ, &laws.contact, data);
    let h = integ.dt / n as Real;
    let t0 = data.t;
    // k1 of the first sub-step: the stored evaluation with the new action's magnetic force.
    let mut k1 =
        data.forces.total - data.forces[Law::Magnetic] + laws.fixed(Law::Magnetic, gradient);
    if M::ON {
        k1 += magnet.start_force(&data.position);
    }
    let inv_m = 1.0 / integ.mass;
    let mut memo = FluidMemo::new(ph.flow);
    // The paper's uniform sinusoid in free flight: the stage velocities by rotation.
    let staged = match (rotor, n) {
        (Some(r), 1) => Some(r.step_velocities(data.step, &mut data.flow_phase)),
        _ => None,
    };
    // ∂u/∂t at the stage times by the same rotation, for the added mass.
    let rates = match (ALL_LAWS && laws.added_mass.is_on(), rotor, staged) {
        (true, Some(r), Some(_)) => Some(r.step_rates(&data.flow_phase)),
        _ => None,
    };
    let reach = integ.reach;
    let radius = laws.robot.radius;
    let t_end = (data.step + 1) as Real * integ.dt;
    // The forces that stay fixed through the step: magnetic (the action is held) and weight.
    let fixed = laws.fixed_sum(gradient);
    // The contact force over the sub-steps: its largest value at their ends and its integral.
    let mut f_contact = contact_magnitude(&data.forces);
    let (mut f_contact_max, mut impulse) = (0.0, 0.0);
    for i in 0..n {
        let t = t0 + i as Real * h;
        let t_next = if i + 1 == n {
            t_end
        } else {
            t0 + (i + 1) as Real * h
        };
        let half = 0.5 * h;
        // The rotor's stage velocities, or the flow evaluated per stage (memoised per time
        // instant when uniform).
        let u_half = staged.map(|(u, _)| u);
        let u_end = staged.map(|(_, u)| u);
        let mut st = Stage {
            fixed,
            gradient: *gradient,
            inv_m,
            near: &data.near_obstacles,
            t_start: t0,
            t: t + half,
            contact: data.contact,
        };
        let (p, v) = (data.position, data.velocity);
        let a1 = k1 * inv_m;
        let (p2, v2) = (p + v * half, v + a1 * half);
        let cache = &mut data.wall_cache;
        if let Some((a_half, _)) = rates {
            memo.seed_acceleration(st.t, a_half);
        }
        let a2 =
            stage_acceleration::<ALL_LAWS, M>(ph, &st, &p2, &v2, u_half, &mut memo, cache, magnet);
        let (p3, v3) = (p + v2 * half, v + a2 * half);
        let a3 =
            stage_acceleration::<ALL_LAWS, M>(ph, &st, &p3, &v3, u_half, &mut memo, cache, magnet);
        let (p4, v4) = (p + v3 * h, v + a3 * h);
        st.t = t_next;
        if let Some((_, a_end)) = rates {
            memo.seed_acceleration(t_next, a_end);
        }
        let a4 =
            stage_acceleration::<ALL_LAWS, M>(ph, &st, &p4, &v4, u_end, &mut memo, cache, magnet);
        let w = h / 6.0;
        data.position = p + (v + (v2 + v3) * 2.0 + v4) * w;
        data.velocity = v + (a1 + (a2 + a3) * 2.0 + a4) * w;
        // Commit the contact memory at the new state, then evaluate there (k1 of the next
        // sub-step, and the breakdown of the record after the last).
        let wall = ph
            .anatomy
            .query_within(&data.position, reach, &mut data.wall_cache);
        let touching = data.contact.max_indentation > 0.0;
        laws.contact.commit(-wall.gap(radius), &mut data.contact);
        let u = match staged {
            Some((_, u_end)) => u_end,
            None => memo.velocity(ph.flow, &data.position, t_next),
        };
        if ALL_LAWS && laws.rotates() {
            let onset = !touching && data.contact.max_indentation > 0.0;
            wall_step(ph, data, &wall, &u, f_contact, onset, t_next, h);
        }
        let lumen = lumen_radius(ph, &data.position);
        let local = if ALL_LAWS {
            flow_local(ph, &data.position, &u, &wall, t_next, &mut memo)
        } else {
            FlowLocal::default()
        };
        data.forces = evaluate_in::<ALL_LAWS>(
            laws,
            &Sample {
                flow: &local,
                position: &data.position,
                velocity: &data.velocity,
                gradient,
                fluid_velocity: &u,
                wall: &wall,
                lumen_radius: lumen,
                contact: &data.contact,
                obstacles: &data.near_obstacles,
                obstacle_dt: t_next - t0,
            },
        );
        if M::ON {
            let p = data.position;
            data.forces[Law::Magnetic] = magnet.end_force(&p, data, i + 1 == n);
            data.forces.total = data.forces.sum();
        }
        k1 = data.forces.total;
        let f_next = contact_magnitude(&data.forces);
        if f_contact > 0.0 || f_next > 0.0 {
            impulse += 0.5 * (f_contact + f_next) * h;
            f_contact_max = f_next.max(f_contact_max);
        }
        f_contact = f_next;
        if i + 1 == n {
            // What `reevaluate` samples: the environment at the step's end.
            data.wall = wall;
            data.lumen_radius = lumen;
            if ALL_LAWS {
                data.flow_local = local;
            }
        }
    }
    data.forces_valid = true;
    data.step_contact_max = f_contact_max;
    data.step_contact_impulse = impulse;
    n
}

/// ‖F_c‖ of `f` \[N\] (0 off the wall, where the part is the zero vector).
#[inline(always)]
fn contact_magnitude(f: &ForceBreakdown) -> Real {
    if f.gap < 0.0 {
        f.contact_magnitude()
    } else {
        0.0
    }
}
