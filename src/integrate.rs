//! Fixed-step RK4 with contact sub-stepping.
//!
//! Each logged step of `dt` is split into `n` equal sub-steps, `n = 1` in free flight; near or
//! in contact `n` is chosen so that (a) ω·h ≤ `integrator.stability`, ω being the contact's
//! natural frequency at the expected peak indentation on the stiffer (unloading) branch, and
//! (b) the normal motion per sub-step is at most `integrator.resolution` of that peak.
//! The contact memory is updated after every sub-step; RK4 stages see it frozen. The action is
//! held through all stages and sub-steps; stages produce no records.

use crate::data::Data;
use crate::flow::{FlowField, SinusoidRotor};
use crate::forces::{ContactState, DragLaw, ForceBreakdown};
use crate::geometry::{WallCache, WallSample};
use crate::math::{Real, Vec3};
use crate::model::Model;
use crate::obstacles::obstacle_force;

/// The drag at velocity `v` \[m/s\] in fluid moving at `u` \[m/s\] at `p` \[m\] (eq. 9 and the
/// Stokes term, with the model's wall factor).
#[inline(always)]
fn drag_force(model: &Model, u: Vec3, p: &Vec3, v: &Vec3) -> Vec3 {
    if model.local_wall_factor {
        let k = crate::flow::haberman_sayre(model.radius / model.flow.local_radius(p));
        let law = &model.drag_unconfined;
        DragLaw {
            quadratic: law.quadratic * k,
            linear: law.linear * k,
        }
        .force(&(v - u))
    } else {
        model.drag.force(&(v - u))
    }
}

/// The total force at an RK4 stage \[N\]: `fixed` (magnetic + weight) plus drag,
/// electrostatic and contact, without the breakdown.
#[inline(always)]
fn stage_force(
    model: &Model,
    fixed: &Vec3,
    u: Vec3,
    p: &Vec3,
    v: &Vec3,
    contact: &ContactState,
    wall: &WallSample,
) -> Vec3 {
    let gap = wall.gap(model.radius);
    let mut f = fixed + drag_force(model, u, p, v) + model.electrostatic.force(gap, &wall.normal);
    if gap < 0.0 {
        f += wall.normal * model.contact.magnitude(-gap, contact);
    }
    f
}

/// What every RK4 stage of a step shares.
struct Stage<'a> {
    /// Magnetic + weight \[N\].
    fixed: Vec3,
    /// 1/m \[1/kg\].
    inv_m: Real,
    /// Exact wall distances within this reach \[m\].
    reach: Real,
    /// The obstacle model when bodies are near (else `None`).
    obstacles: Option<&'a crate::obstacles::ObstacleModel>,
    /// The logged step's start time \[s\].
    t_start: Real,
    /// The stage time \[s\].
    t: Real,
    /// The contact memory, frozen through the stages.
    contact: ContactState,
}

/// The acceleration \[m/s²\] at an RK4 stage state (`ps`, `vs`) at time `ts` \[s\], with the
/// fluid velocity `u` if already known.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn stage_acceleration(
    model: &Model,
    st: &Stage,
    ps: &Vec3,
    vs: &Vec3,
    u: Option<Vec3>,
    memo: &mut FluidMemo,
    cache: &mut WallCache,
    near: &[crate::obstacles::NearObstacle],
) -> Vec3 {
    let wall = model.anatomy.query_within(ps, st.reach, cache);
    let u = match u {
        Some(u) => u,
        None => memo.velocity(model, ps, st.t),
    };
    let mut f = stage_force(model, &st.fixed, u, ps, vs, &st.contact, &wall);
    // Obstacles (none: `None`, one predictable branch).
    if let Some(o) = st.obstacles {
        f += obstacle_force(&o.law, near, ps, st.t - st.t_start);
    }
    f * st.inv_m
}

/// Every force at one state, given the fluid velocity `u` \[m/s\] and the wall sample there.
#[inline(always)]
pub fn forces_at(
    model: &Model,
    u: Vec3,
    p: &Vec3,
    v: &Vec3,
    gradient: &Vec3,
    contact: &ContactState,
    wall: &WallSample,
) -> ForceBreakdown {
    let gap = wall.gap(model.radius);
    let magnetic = gradient * model.capacity;
    let drag = drag_force(model, u, p, v);
    let electrostatic = model.electrostatic.force(gap, &wall.normal);
    let contact = if gap < 0.0 {
        wall.normal * model.contact.magnitude(-gap, contact)
    } else {
        Vec3::zeros()
    };
    ForceBreakdown {
        magnetic,
        drag,
        weight: model.weight,
        electrostatic,
        contact,
        obstacle: Vec3::zeros(),
        total: magnetic + drag + model.weight + electrostatic + contact,
        fluid_velocity: u,
        gap,
        normal: wall.normal,
    }
}

/// Every force at one state (queries the flow and the wall).
pub fn evaluate(
    model: &Model,
    t: Real,
    p: &Vec3,
    v: &Vec3,
    gradient: &Vec3,
    contact: &ContactState,
    cache: &mut WallCache,
) -> ForceBreakdown {
    let wall = model.anatomy.query(p, cache);
    let u = model.flow.velocity(p, t);
    forces_at(model, u, p, v, gradient, contact, &wall)
}

/// The fluid velocity, evaluated once per time instant when the flow is uniform in space
/// (RK4 stages 2 and 3 share a time, and stage 4 shares its time with the step's end).
struct FluidMemo {
    uniform: bool,
    t_bits: u64,
    u: Vec3,
}

impl FluidMemo {
    fn new(model: &Model) -> Self {
        Self {
            uniform: model.flow.is_uniform(),
            t_bits: u64::MAX,
            u: Vec3::zeros(),
        }
    }

    #[inline(always)]
    fn velocity(&mut self, model: &Model, p: &Vec3, t: Real) -> Vec3 {
        if !self.uniform {
            return model.flow.velocity(p, t);
        }
        if self.t_bits != t.to_bits() {
            self.u = model.flow.velocity(p, t);
            self.t_bits = t.to_bits();
        }
        self.u
    }
}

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

    /// The rule's constants for `model`'s contact law, mass and integrator settings.
    pub fn new(model: &Model) -> Self {
        let law = &model.contact;
        let k = law.stiffness;
        let spec = &model.spec.integrator;
        let tight = 1.0 - FAST_MARGIN;
        let s = spec.stability / model.dt;
        let s_max = model.mass * s * s * tight;
        let c = law.exponent * k / (1.0 - law.set_ratio).max(0.05);
        let q = s_max / c;
        Self {
            inv_k: 1.0 / k,
            impact: 1.25 * model.mass / k,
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
    model: &Model,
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
    if model.contact.stiffness_at(d_now, &data.contact) > rule.s_max {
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
pub fn substeps(model: &Model, rule: &SubstepRule, data: &Data) -> u32 {
    let f = &data.forces;
    let law = &model.contact;
    if law.stiffness <= 0.0 {
        return 1;
    }
    let dt = model.dt;
    let m = model.mass;
    let v = &data.velocity;
    let non_contact = f.total - f.contact;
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
    let spec = &model.spec.integrator;
    // Normal motion that changes an indentation: any while in contact, only the approach
    // before it (a robot leaving the wall needs no resolution).
    // The coarser in-contact bound holds while this step cannot reach the force's zero
    // (the release at d_0 = set ratio × d_m), the other non-smooth end of the law.
    let d_release = law.set_ratio * d_now.max(data.contact.max_indentation);
    let normal_speed = if d_now <= 0.0 { approach } else { vn.abs() };
    let coarse = d_now > 0.0 && d_now - d_release > 2.0 * vn.abs() * dt;
    let vn2 = approach * approach;
    let travel = normal_speed * dt * rule.travel_scale(coarse);
    if single_substep_suffices(model, rule, data, d_now, vn2, push, travel) {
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

/// What the integrator derives from a model once; a simulation keeps it beside its model.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The model's flow when it is the paper's uniform sinusoid (its stage velocities by
    /// rotation, see [`SinusoidRotor`]).
    pub rotor: Option<SinusoidRotor>,
    /// The sub-step rule's constants.
    pub rule: SubstepRule,
}

impl Prepared {
    /// Derives the integrator's constants from `model` (rebuild after changing the model).
    pub fn new(model: &Model) -> Self {
        Self {
            rotor: SinusoidRotor::new(&model.flow, model.dt),
            rule: SubstepRule::new(model),
        }
    }
}

/// Advances `data` by one logged step with the applied `gradient` held, leaving
/// `data.forces` evaluated at the new state. Returns the number of sub-steps.
/// `prepared`: [`Prepared::new`] of this model.
pub fn advance(model: &Model, data: &mut Data, gradient: &Vec3, prepared: &Prepared) -> u32 {
    let rotor = prepared.rotor.as_ref();
    let n = substeps(model, &prepared.rule, data);
    let h = model.dt / n as Real;
    let t0 = data.t;
    // k1 of the first sub-step: the stored evaluation with the new action's magnetic force.
    let mut k1 = data.forces.total - data.forces.magnetic + gradient * model.capacity;
    let inv_m = 1.0 / model.mass;
    let mut memo = FluidMemo::new(model);
    // The paper's uniform sinusoid in free flight: the stage velocities by rotation.
    let staged = match (rotor, n) {
        (Some(r), 1) => Some(r.step_velocities(data.step, &mut data.flow_phase)),
        _ => None,
    };
    // Exact wall distances within two robot radii (contact and the strongest electrostatic
    // pull); farther, a mesh may answer from its cache (see `Anatomy::query_within`).
    let reach = 2.0 * model.radius;
    let t_end = (data.step + 1) as Real * model.dt;
    // The forces that stay fixed through the step: magnetic (the action is held) and weight.
    let fixed = gradient * model.capacity + model.weight;
    let obstacles = model
        .obstacles
        .as_deref()
        .filter(|_| !data.near_obstacles.is_empty());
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
            inv_m,
            reach,
            obstacles,
            t_start: t0,
            t: t + half,
            contact: data.contact,
        };
        let (p, v) = (data.position, data.velocity);
        let a1 = k1 * inv_m;
        let (p2, v2) = (p + v * half, v + a1 * half);
        let near = &data.near_obstacles;
        let cache = &mut data.wall_cache;
        let a2 = stage_acceleration(model, &st, &p2, &v2, u_half, &mut memo, cache, near);
        let (p3, v3) = (p + v2 * half, v + a2 * half);
        let a3 = stage_acceleration(model, &st, &p3, &v3, u_half, &mut memo, cache, near);
        let (p4, v4) = (p + v3 * h, v + a3 * h);
        st.t = t_next;
        let a4 = stage_acceleration(model, &st, &p4, &v4, u_end, &mut memo, cache, near);
        let w = h / 6.0;
        data.position = p + (v + (v2 + v3) * 2.0 + v4) * w;
        data.velocity = v + (a1 + (a2 + a3) * 2.0 + a4) * w;
        // Commit the contact memory at the new state, then evaluate there (k1 of the next
        // sub-step, and the breakdown of the record after the last).
        let wall = model
            .anatomy
            .query_within(&data.position, reach, &mut data.wall_cache);
        model
            .contact
            .commit(-wall.gap(model.radius), &mut data.contact);
        let u = match staged {
            Some((_, u_end)) => u_end,
            None => memo.velocity(model, &data.position, t_next),
        };
        data.forces = forces_at(
            model,
            u,
            &data.position,
            &data.velocity,
            gradient,
            &data.contact,
            &wall,
        );
        if !data.near_obstacles.is_empty()
            && let Some(o) = &model.obstacles
        {
            let f = obstacle_force(&o.law, &data.near_obstacles, &data.position, t_next - t0);
            data.forces.obstacle = f;
            data.forces.total += f;
        }
        k1 = data.forces.total;
    }
    data.forces_valid = true;
    n
}
