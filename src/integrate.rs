//! Fixed-step RK4 with contact sub-stepping.
//!
//! Each logged step of `dt` is split into `n` equal sub-steps, `n = 1` in free flight; near or
//! in contact `n` is chosen so that (a) ω·h ≤ `integrator.stability`, ω being the contact's
//! natural frequency at the expected peak indentation on the stiffer (unloading) branch, and
//! (b) the normal motion per sub-step is at most `integrator.resolution` of that peak.
//! The contact memory is updated after every sub-step; RK4 stages see it frozen. The action is
//! held through all stages and sub-steps; stages produce no records. Every force of every
//! stage comes from [`crate::forces::evaluate`].

use crate::actuation::{CoilDrive, CoilSystem, Currents, Field};
use crate::data::Data;
use crate::flow::{FD_SPACE_STEP, Flow, FlowField, SinusoidRotor};
use crate::forces::{
    ContactLaw, FlowLocal, ForceBreakdown, ForceLaws, Law, Magnetisation, Sample, evaluate,
    evaluate_in, stage_total,
};
use crate::geometry::{Anatomy, Wall, WallCache, WallSample};
use crate::math::{Real, Vec3};
use crate::spec::IntegratorSpec;

/// What a step reads of the model: the laws, the vessel, the flow, the integrator.
#[derive(Clone, Copy, Debug)]
pub struct Physics<'a> {
    /// Every force law's constants.
    pub laws: &'a ForceLaws,
    /// The vessel.
    pub anatomy: &'a Anatomy,
    /// The blood flow.
    pub flow: &'a Flow,
    /// The integrator's constants.
    pub integrator: &'a Integrator,
}

/// The integrator's constants, compiled once per model.
#[derive(Clone, Debug)]
pub struct Integrator {
    /// Logged step dt \[s\].
    pub dt: Real,
    /// The `[integrator]` settings.
    settings: IntegratorSpec,
    /// The sub-step rule's precomputed constants.
    rule: SubstepRule,
    /// The model's flow when it is the paper's uniform sinusoid (its stage velocities by
    /// rotation, see [`SinusoidRotor`]).
    rotor: Option<SinusoidRotor>,
    /// The robot's inertia m + C_A ρ_f V \[kg\] (m without the added mass).
    mass: Real,
    /// Exact wall distances within this reach of the robot's centre \[m\].
    reach: Real,
}

impl Integrator {
    /// The reach of the integrator's wall queries for a robot of radius `radius` \[m\]: exact
    /// within two radii (contact and the strongest electrostatic pull); farther, a mesh may
    /// answer from its cache (see `Anatomy::query_within`).
    pub fn wall_reach(radius: Real) -> Real {
        2.0 * radius
    }

    /// The constants for `settings` with the robot and contact law of `laws` in `flow`.
    pub fn compile(settings: &IntegratorSpec, laws: &ForceLaws, flow: &Flow) -> Self {
        let dt = settings.dt;
        // The added mass moves with the robot: it is inertia in contact as in free flight.
        let mass = laws.inertia();
        Self {
            dt,
            rule: SubstepRule::new(&laws.contact, mass, dt, settings),
            rotor: SinusoidRotor::new(flow, dt),
            settings: settings.clone(),
            mass,
            reach: Self::wall_reach(laws.robot.radius),
        }
    }

    /// The `[integrator]` settings.
    pub fn settings(&self) -> &IntegratorSpec {
        &self.settings
    }
}

/// The local lumen radius the drag law reads at `p` \[m\] (NaN when it reads none).
#[inline(always)]
fn lumen_radius(ph: &Physics, p: &Vec3) -> Real {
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
fn flow_local(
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

/// The magnetic force that depends on the stage's position (coil modes), or none (the
/// paper's uniform gradient, whose force is fixed through the step): resolved at compile
/// time, so the gradient mode's step is the same code as without coil modes.
trait StageMagnet {
    /// Whether there is a position-dependent magnetic force.
    const ON: bool;
    /// The force at `p` \[N\].
    fn force(&self, p: &Vec3) -> Vec3;

    /// The force at the step's start position `p` \[N\] (what the caller may have evaluated).
    #[inline(always)]
    fn start_force(&self, p: &Vec3) -> Vec3 {
        self.force(p)
    }

    /// The force at a sub-step's end `p` \[N\]; at the step's end (`last`), keeping what the
    /// next step can reuse in `data`.
    #[inline(always)]
    fn end_force(&self, p: &Vec3, _data: &mut Data, _last: bool) -> Vec3 {
        self.force(p)
    }
}

/// The paper's gradient: no position-dependent force.
struct Uniform;

impl StageMagnet for Uniform {
    const ON: bool = false;
    #[inline(always)]
    fn force(&self, _: &Vec3) -> Vec3 {
        Vec3::zeros()
    }
}

/// A coil system with its currents held through the step, on the robot's moment.
struct CoilMagnet<'a> {
    drive: &'a CoilDrive,
    currents: &'a Currents,
    magnetisation: &'a Magnetisation,
    /// The force at the step's start position, already evaluated \[N\].
    start: Vec3,
}

impl StageMagnet for CoilMagnet<'_> {
    const ON: bool = true;
    #[inline(always)]
    fn end_force(&self, p: &Vec3, data: &mut Data, last: bool) -> Vec3 {
        if !last {
            return self.force(p);
        }
        // The coils' fields per ampere, kept for the next step's start (same position); their
        // sum is `force`'s to the bit (the same terms added in the same order).
        let q = p + self.drive.origin;
        self.drive.system.unit_fields_into(&q, &mut data.coil_units);
        data.coil_units_at = *p;
        let f = CoilSystem::combine(&data.coil_units, self.currents.as_slice());
        self.magnetisation.force(&f)
    }
    #[inline(always)]
    fn start_force(&self, _: &Vec3) -> Vec3 {
        self.start
    }
    #[inline(always)]
    fn force(&self, p: &Vec3) -> Vec3 {
        self.magnetisation
            .force(&self.drive.field_at(p, self.currents))
    }
}

/// The coil system's magnetic force at `p` \[m\] with `currents` \[A\] \[N\] (coil modes).
pub fn coil_force(laws: &ForceLaws, drive: &CoilDrive, p: &Vec3, currents: &Currents) -> Vec3 {
    laws.magnetisation.force(&drive.field_at(p, currents))
}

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

/// The fluid velocity, evaluated once per time instant when the flow is uniform in space
/// (RK4 stages 2 and 3 share a time, and stage 4 shares its time with the step's end).
struct FluidMemo {
    uniform: bool,
    t_bits: u64,
    u: Vec3,
    /// The time of `a` (bits) and ∂u/∂t there \[m/s²\].
    a_bits: u64,
    a: Vec3,
}

impl FluidMemo {
    fn new(flow: &Flow) -> Self {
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
    fn seed_acceleration(&mut self, t: Real, a: Vec3) {
        self.a_bits = t.to_bits();
        self.a = a;
    }

    /// ∂u/∂t at `p`, `t` \[m/s²\], evaluated once per time instant when the flow is uniform.
    #[inline(always)]
    fn acceleration(&mut self, flow: &Flow, p: &Vec3, t: Real) -> Vec3 {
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
    fn velocity(&mut self, flow: &Flow, p: &Vec3, t: Real) -> Vec3 {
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
fn wall_step(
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

/// The fluid's rotation rate Ω = ½ ∇×u at `p` \[m\], `t` \[s\] \[rad/s\], by central differences
/// over [`FD_SPACE_STEP`].
fn fluid_rotation(flow: &Flow, p: &Vec3, t: Real) -> Vec3 {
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

/// ‖F_c‖ of `f` \[N\] (0 off the wall, where the part is the zero vector).
#[inline(always)]
fn contact_magnitude(f: &ForceBreakdown) -> Real {
    if f.gap < 0.0 {
        f.contact_magnitude()
    } else {
        0.0
    }
}
