//! The rows of the paper's Table II, every number checked in full against the table itself,
//! Table I and the closed forms of Section III and eq. 26; no expected value comes from the
//! program's output.
//!
//! Table II rounds to 5 decimals: each entry is within `HALF_UNIT` = 5e-6 (of its unit) of
//! the value the paper's simulator logged. Its rows are end-of-step records: the state after
//! the step, the action held through it, and that step's reward. Row 3's state is inside the
//! target radius, where the episode ends, and row 2's reward confirms the reading: as a
//! start-of-step record it would imply an acceleration toward the target of the opposite sign
//! to the drag's deceleration (see row 2).

use endonav::Simulation;
use endonav::actuation::Action;
use endonav::flow::FlowField;
use endonav::forces::ContactState;
use endonav::forces::Law;
use endonav::math::Vec3;

use crate::common::sim;

// Table I.
/// Radius of the micro-robot r \[m\].
const R: f64 = 250e-6;
/// Density of the magnetic material ρ_m \[kg/m³\].
const RHO_M: f64 = 7500.0;
/// Density of the polymer matrix ρ_poly \[kg/m³\].
const RHO_POLY: f64 = 1500.0;
/// Density of blood ρ_f \[kg/m³\].
const RHO_F: f64 = 1060.0;
/// Viscosity of blood η \[Pa·s\].
const ETA: f64 = 0.0035;
/// Ferromagnetic ratio τ_m \[-\].
const TAU_M: f64 = 0.8;
/// Gravity g \[m/s²\].
const G: f64 = 9.81;
/// Saturation magnetization M_sat \[A/m\].
const M_SAT: f64 = 1.23e6;
/// Tube diameter D \[m\].
const D_TUBE: f64 = 0.003;
/// Pulse speed amplitude v_pulse \[m/s\] and cardiac frequency f_c \[Hz\].
const V_PULSE: f64 = 0.06;
const F_C: f64 = 1.2;
/// Net charge q \[C\].
const Q: f64 = 1e-12;
/// Poisson ratios ν_r, ν_w \[-\] and Young's moduli E_r, E_w \[Pa\] of robot and wall.
const NU_R: f64 = 0.45;
const NU_W: f64 = 0.5;
const E_R: f64 = 1e6;
const E_W: f64 = 0.5e6;

// Section V-E and eq. 26.
/// The logged step (5 kHz) \[s\].
const DT: f64 = 2e-4;
/// Reward weights of eq. 26: progress \[1/m\], contact \[1/N\], bonus, target radius \[m\].
const W_PROGRESS: f64 = 5000.0;
const W_CONTACT: f64 = 1e6;
const BONUS: f64 = 5000.0;
const TARGET_RADIUS: f64 = 5e-4;
/// The target of Section V-F \[m\].
const TARGET: [f64; 3] = [0.45, 0.0, 0.0015];

/// The tube's axis: y = 0, z = D/2 (DESIGN.md: the shipped cylinder is placed so that Table
/// II's coordinates mean the same thing, the robot resting on the floor z = 0 at z = r).
const AXIS_Z: f64 = D_TUBE / 2.0;

/// Half a unit of Table II's 5th decimal.
const HALF_UNIT: f64 = 5e-6;

// Not in the paper: the crate's documented choices (spec.rs defaults, docs/physics.md), used
// only to bound the acceleration over a step.
/// Drag coefficient of eq. 9's quadratic term \[-\].
const CD: f64 = 0.4;
/// Relative permittivity of blood in eq. 16 \[-\].
const EPS_R: f64 = 74.2;
/// Vacuum permittivity ε_0 \[F/m\] (CODATA 2018).
const EPS_0: f64 = 8.854_187_812_8e-12;

const PI: f64 = std::f64::consts::PI;

/// V = 4/3 π r³ \[m³\].
fn volume() -> f64 {
    4.0 / 3.0 * PI * R.powi(3)
}

/// m = ρV with ρ by the rule of mixtures (eq. 12) \[kg\].
fn mass() -> f64 {
    (TAU_M * RHO_M + (1.0 - TAU_M) * RHO_POLY) * volume()
}

/// |W_a| = V(ρ − ρ_f) g (eq. 11) \[N\].
fn weight() -> f64 {
    (TAU_M * RHO_M + (1.0 - TAU_M) * RHO_POLY - RHO_F) * volume() * G
}

/// τ_m V M_sat (eq. 15) \[A·m²\].
fn capacity() -> f64 {
    TAU_M * volume() * M_SAT
}

/// Hertz stiffness K = 4/3 E* √r (eq. 22), E* from eq. 23 \[N/m^1.5\].
fn stiffness() -> f64 {
    let e_star = 1.0 / ((1.0 - NU_R * NU_R) / E_R + (1.0 - NU_W * NU_W) / E_W);
    4.0 / 3.0 * e_star * R.sqrt()
}

/// The electrostatic pull at contact, q²/(4π ε ε_0 r²) (eq. 20, its largest value) \[N\].
fn electrostatic_max() -> f64 {
    Q * Q / (4.0 * PI * EPS_R * EPS_0 * R * R)
}

/// The drag coefficients (a, b) of |F_d| = (a w + b) w at relative speed w: eq. 9 with C_d and
/// the Stokes term of Section III-G, both times the Haberman–Sayre factor K(λ), λ = r/(D/2).
fn drag_coefficients() -> (f64, f64) {
    let l = R / AXIS_Z;
    let k = (1.0 - 0.75857 * l.powi(5))
        / (1.0 - 2.1050 * l + 2.0865 * l.powi(3) - 1.7068 * l.powi(5) + 0.72603 * l.powi(6));
    (0.5 * RHO_F * PI * R * R * CD * k, 6.0 * PI * ETA * R * k)
}

/// Gap δ = R_tube − ρ − r between the robot at `p` and the wall \[m\] (negative: indentation).
fn gap(p: &Vec3) -> f64 {
    AXIS_Z - p.y.hypot(p.z - AXIS_Z) - R
}

fn target() -> Vec3 {
    Vec3::from(TARGET)
}

/// Upper bounds over one contact-free step of `DT` from a state with velocity `v`, fluid
/// speed `u` (along x, Section V-A) and the held gradient `grad`.
struct StepBounds {
    /// |dv/dt| \[m/s²\].
    accel: f64,
    /// |d²v/dt²| \[m/s³\].
    jerk: f64,
    /// Displacement over the step \[m\].
    travel: f64,
    /// |∂a/∂v| \[1/s\] (how much the acceleration moves when v does).
    accel_per_speed: f64,
}

/// |a| ≤ (|F_m| + |W_a| + F_el,max + |F_d|(w_max))/m: F_m = τ_m V M_sat ∇B (eq. 15) and W_a are
/// constant through the step, F_el is at most its contact value (eq. 20), and the drag is
/// evaluated at a relative speed w_max = |v − u| + `SPEED_MARGIN`, which bounds it through the
/// step because the robot's and the fluid's velocities change by at most (|a| + u̇_max)·dt
/// (asserted below). |da/dt| ≤ (|∂F_d/∂v| (|a| + u̇_max) + dF_el/dt)/m, with
/// |∂F_d/∂v| ≤ 2 a w + b for F_d = −(a|w| + b) w, u̇_max = v_pulse·2π f_c, and
/// |dF_el/dt| ≤ 3 q²/(4πεε₀) |v|/r³ (the gap and the normal both change at most at |v|).
fn step_bounds(v: &Vec3, u: f64, grad: &Vec3) -> StepBounds {
    const SPEED_MARGIN: f64 = 0.05;
    let (a, b) = drag_coefficients();
    let m = mass();
    let w = (v - Vec3::new(u, 0.0, 0.0)).norm() + SPEED_MARGIN;
    let accel = (capacity() * grad.norm() + weight() + electrostatic_max() + (a * w + b) * w) / m;
    let u_dot = V_PULSE * 2.0 * PI * F_C;
    assert!(
        (accel + u_dot) * DT < SPEED_MARGIN,
        "the drag bound holds through the step"
    );
    let v_max = v.norm() + accel * DT;
    let el_rate = 3.0 * electrostatic_max() * v_max / R;
    StepBounds {
        accel,
        jerk: ((2.0 * a * w + b) * (accel + u_dot) + el_rate) / m,
        travel: v_max * DT,
        accel_per_speed: (2.0 * a * w + b) / m,
    }
}

/// How much the exact one-step progress |p − s − T| − |p − T| (s = v·dt) can change when p
/// and v are each off by up to `HALF_UNIT` per component (Table II's rounding): ∂/∂v is
/// −dt·(unit vector), and ∂/∂p is the difference of two unit vectors x/|x| − y/|y| with
/// |x − y| = |s|, at most 2|s|/(|x| + |y|) (Dunkl–Williams, inner-product form).
fn rounding_of_progress(p: &Vec3, v: &Vec3) -> f64 {
    let t = target();
    let delta = 3f64.sqrt() * HALF_UNIT;
    let s = v * DT;
    let spread = (p - s - t).norm() + (p - t).norm() - 2.0 * delta;
    2.0 * s.norm() / spread * delta + DT * delta
}

/// Places the robot at time `t` \[s\] in state (`p`, `v`) with no contact memory, and resets
/// the distance the next step's progress is measured from.
fn place(s: &mut Simulation, t: f64, p: Vec3, v: Vec3) {
    let dt = s.model().dt();
    let d = s.data_mut();
    d.step = (t / dt).round() as u64;
    d.t = d.step as f64 * dt;
    d.position = p;
    d.velocity = v;
    d.contact = ContactState::default();
    d.d_target = (p - d.target).norm();
}

/// A long episode (Table II's rows are at t ≈ 20–29 s, past the default 5 s limit).
fn long_sim() -> Simulation {
    let s = sim("[task]\nduration = 60.0\n");
    assert_eq!(s.model().dt(), DT);
    assert_eq!(s.data().target, target());
    s
}

/// v_fluid = 0.10 + 0.06 sin(2π·1.2·t) (Section V-A, Table I) at the table's times; the table
/// rounds to 5 decimals, so the model must agree to 1e-5.
#[test]
fn v_fluid_column_matches_all_three_rows() {
    let s = sim("");
    for (t, v) in [(28.43, 0.13996), (29.3344, 0.15721), (20.9128, 0.13384)] {
        let u = s
            .model()
            .flow()
            .velocity(&Vec3::new(0.2, 0.0, 0.0015), t)
            .norm();
        assert!((u - v).abs() < 1e-5, "t = {t}: {u} vs {v}");
    }
}

/// The ∇B_z column, 0.05324 T/m in all three rows, is not the levitation gradient of the
/// levitation toggle (Section V-B), W_a/(τ_m V M_sat) = (ρ − ρ_f) g/(τ_m M_sat) (eq. 11, 15;
/// V cancels) = 5240·9.81/(0.8·1.23e6) = 0.0522402 T/m (DESIGN.md: ≈ 0.0522). What it is
/// cannot be derived from the paper. Candidates, each checked below against the rounding:
/// - W_a plus the electrostatic pull at contact, q²/(4πεε₀r²) = 1.94e-9 N (ε = 74.2, the
///   crate's choice; the paper gives none): 0.0522703; matching 0.05324 would need a pull of
///   6.5e-8 N, i.e. ε ≈ 2.2, not blood;
/// - g = 10 m/s² instead of Table I's 9.81: 0.0532520, which rounds to 0.05325, not 0.05324;
/// - the levitation gradient plus 0.001 T/m: 0.0532402, which rounds to 0.05324 exactly, as if
///   the operator had levitation on and one 0.001 T/m step of the W key held (Section V-B's
///   keyboard control; the paper gives no key step, so this is a reading, not a derivation).
///
/// Tested: the model's levitation gradient is the closed form, the candidates are as stated,
/// and the table's gradient is applied as given (no saturation) by `step(Action::Applied(..))`. In every
/// row it exceeds the levitation gradient by 2 %, a net upward F_m,z − W_a = 6.4e-8 N, which
/// agrees with rows 2 and 3 moving upward (v_z > 0) away from the floor.
#[test]
fn gradient_column_against_the_levitation_gradient() {
    let table = 0.05324;
    let levitation = weight() / capacity();
    let rho = TAU_M * RHO_M + (1.0 - TAU_M) * RHO_POLY;
    assert!((levitation - (rho - RHO_F) * G / (TAU_M * M_SAT)).abs() < 1e-15);
    let s = sim("[actuation]\nlevitation = true\n");
    let model = s.model().coils().levitation_gradient;
    assert!(
        (model - levitation).abs() < 1e-12 * levitation,
        "{model} vs {levitation}"
    );
    // Not the levitation gradient, with or without the electrostatic pull, nor g = 10.
    assert!((levitation - table).abs() > HALF_UNIT);
    let with_pull = (weight() + electrostatic_max()) / capacity();
    assert!((with_pull - table).abs() > HALF_UNIT);
    let g10 = weight() / G * 10.0 / capacity();
    assert!((g10 - table).abs() > HALF_UNIT);
    // Levitation + 0.001 T/m rounds to it.
    assert!((levitation + 0.001 - table).abs() <= HALF_UNIT);
    // The net force is upward: F_m,z − W_a > 0.
    assert!(capacity() * table - weight() > 0.0);
    // The table's actions are applied as they are (below the 1 T/m coil limit, Section IV).
    let mut s = long_sim();
    let action = Vec3::new(0.0, -0.3, table);
    let out = *s.step(Action::Applied(action)).unwrap();
    assert_eq!(out.gradient, action);
}

/// Row 1 (t = 28.43, (0.11604, −0.00128, 0.00151), reward −1462.16885): the robot presses
/// into the side wall and the reward is dominated by −1e6‖F_c‖ (eq. 26).
///
/// Closed form (eq. 21–23): K = 4/3 E* √r with 1/E* = (1 − ν_r²)/E_r + (1 − ν_w²)/E_w (Table
/// I) = 9176.0 N/m^1.5; the indentation d = ρ + r − R with ρ = √(y² + (z − D/2)²) the distance
/// from the axis (y = 0, z = D/2), R = D/2 = 1.5 mm, r = 250 µm: at the rounded point
/// d = 30.04 µm and 1e6·K·d^1.5 = 1510.7. The table's y and z are rounded (±5e-6 m), so
/// ρ ∈ [√(0.001275² + 0.000005²), √(0.001285² + 0.000015²)], d ∈ [25.01, 35.09] µm and the
/// penalty ∈ [1147.7, 1907.1]; the program must give the closed form at each point (the tube
/// is the analytic cylinder: exact distance, so only float rounding, 1e-9 relative).
///
/// The table's penalty is 1462.16885 + 5000Δd, with |Δd| ≤ v_max·dt (the distance to the
/// target is 1-Lipschitz in the position). v_max bounds the robot's speed anywhere: relative
/// to the fluid, drag limits it to the terminal speed of the largest non-contact force (all
/// three gradients at the 1 T/m coil limit, plus W_a and the contact electrostatic pull), and
/// the wall returns at most the energy it took (restitution ≤ 1); the fluid adds at most
/// v_mean + v_pulse. That gives |5000Δd| ≤ 1.3: the table's 1462.17 ± 1.3 must lie in the band
/// (it does with a margin of 300 either side; the table's exact penalty corresponds to
/// d = 29.4 µm, inside the rounding of the position).
#[test]
fn row_1_contact_penalty_is_the_hertz_closed_form_within_the_rounding() {
    let mut s = long_sim();
    let k = stiffness();
    let closed = |y: f64, z: f64| {
        let d = y.hypot(z - AXIS_Z) + R - AXIS_Z;
        W_CONTACT * k * d.powf(1.5)
    };
    let mut program = |y: f64, z: f64| {
        let v = Vec3::new(0.11879, -0.12894, -0.00056);
        place(&mut s, 28.43, Vec3::new(0.11604, y, z), v);
        let f = s.forward();
        assert!(f.gap < 0.0, "in contact at y = {y}, z = {z}");
        W_CONTACT * f[Law::Contact].norm()
    };
    // The rounded point and the two extreme corners of the rounding box.
    let (y, z) = (-0.00128, 0.00151);
    let (y_lo, z_lo) = (y + HALF_UNIT, z - HALF_UNIT);
    let (y_hi, z_hi) = (y - HALF_UNIT, z + HALF_UNIT);
    let (lo, at, hi) = (closed(y_lo, z_lo), closed(y, z), closed(y_hi, z_hi));
    for ((py, pz), want) in [((y_lo, z_lo), lo), ((y, z), at), ((y_hi, z_hi), hi)] {
        let got = program(py, pz);
        assert!(
            (got - want).abs() <= 1e-9 * want,
            "({py}, {pz}): program {got} vs closed form {want}"
        );
    }
    assert!(lo < at && at < hi, "{lo} {at} {hi}");
    // The speed bound: terminal speed a w² + b w = F_max, plus the fluid's fastest.
    let (a, b) = drag_coefficients();
    let f_max = capacity() * 3f64.sqrt() * 1.0 + weight() + electrostatic_max();
    let v_term = (-b + (b * b + 4.0 * a * f_max).sqrt()) / (2.0 * a);
    let v_max = v_term + 0.10 + V_PULSE;
    let progress_bound = W_PROGRESS * v_max * DT;
    assert!(progress_bound < 1.5, "{progress_bound}");
    let table = 1462.16885;
    assert!(
        lo < table - progress_bound && table + progress_bound < hi,
        "table penalty {table} ± {progress_bound} outside [{lo}, {hi}]"
    );
}

/// Row 2 (t = 29.3344, p = (0.22677, 0.00066, 0.00157), v = (0.21537, −0.19283, 0.00074),
/// action (0, −0.3, 0.05324), reward 0.21647): a safe step, no contact (gap 586 µm), so the
/// reward is 5000·Δd alone (eq. 26) and Δd = 0.21647/5000 = 43.29 µm.
///
/// What the state implies for Δd. The row is the state at the end of its step, so the step
/// started at p − s with s = v·dt − ∫∫a; |s − v·dt| ≤ ½ A dt² for |a| ≤ A, and the distance to
/// the target is 1-Lipschitz, so Δd lies within ½ A dt² of the exact-geometry value
/// |p − v·dt − T| − |p − T| (5000× that: 0.215955). A bounds the acceleration through the
/// step from the forces' closed forms (`step_bounds`: F_m = τ_m V M_sat ∇B = 1.96e-5 N,
/// drag ≤ 1.03e-5 N, W_a = 3.36e-6 N): A ≈ 81 m/s², 5000·½A dt² ≈ 0.0081. The table's own
/// rounding adds `rounding_of_progress` (≈ 4e-9 m: v and p each ±5e-6) and ±5e-6 on the
/// reward. The program's step from the (rounded) state forward lies within ½ A dt² of
/// |p − T| − |p + v·dt − T| (5000×: 0.215922).
///
/// The bands are wide because A is dominated by F_m,y, nearly perpendicular to the target
/// direction. Sharper: the two rewards differ by their acceleration terms, and the table's
/// reward pins the component toward the target of the acceleration at the row's state,
/// 2(Δd_lin − Δd)/dt² = −5.14 m/s² (drag decelerating the robot, v_x > u), within the
/// rounding (×2/dt²: 0.25 m/s²) and the third-order term (J·dt/3 ≤ 0.75 m/s², J the jerk
/// bound): 1.0 m/s² in all. The program's acceleration at that state from `forward()` must
/// agree. This checks the drag model against the paper's simulator: it holds with the
/// Haberman–Sayre wall factor and C_d = 0.4 (−5.24 m/s²); without the wall factor, or with
/// Stokes drag alone, the deceleration would be −3.5 m/s², outside.
#[test]
fn row_2_no_contact_and_its_reward_is_5000_delta_d() {
    let (t, p, v) = (
        29.3344,
        Vec3::new(0.22677, 0.00066, 0.00157),
        Vec3::new(0.21537, -0.19283, 0.00074),
    );
    let (u, grad, reward) = (0.15721, Vec3::new(0.0, -0.3, 0.05324), 0.21647);
    let target = target();
    let bounds = step_bounds(&v, u, &grad);
    // No contact at the state nor anywhere within the step's reach.
    let g = gap(&p);
    assert!(g > bounds.travel, "gap {g} vs travel {}", bounds.travel);
    let mut s = long_sim();
    place(&mut s, t, p, v);
    s.data_mut().gradient = grad;
    let f = s.forward();
    assert!((f.gap - g).abs() < 1e-12, "gap {} vs {g}", f.gap);
    assert_eq!(f[Law::Contact], Vec3::zeros());
    assert!((f.fluid_velocity.x - u).abs() < HALF_UNIT);
    // The table's reward against the state (no contact term, no bonus: d_target = 0.2232).
    let d = (p - target).norm();
    assert!(d > TARGET_RADIUS);
    let back = (p - v * DT - target).norm() - d;
    let half_a = 0.5 * bounds.accel * DT * DT;
    let tol = W_PROGRESS * (half_a + rounding_of_progress(&p, &v)) + HALF_UNIT;
    assert!(
        (reward - W_PROGRESS * back).abs() <= tol,
        "table {reward} vs {} ± {tol}",
        W_PROGRESS * back
    );
    // The program's step from that state.
    let out = *s.step(Action::Applied(grad)).unwrap();
    assert!(!out.terminated && !out.truncated);
    assert_eq!(out.gradient, grad);
    assert!(out.forces.gap > 0.0 && out.forces[Law::Contact] == Vec3::zeros());
    assert!((out.d_target_prev - d).abs() < 1e-15);
    let delta = out.d_target_prev - out.d_target;
    assert!(
        (out.reward - W_PROGRESS * delta).abs() <= 1e-12,
        "reward {} vs 5000·Δd = {}",
        out.reward,
        W_PROGRESS * delta
    );
    let forward = d - (p + v * DT - target).norm();
    assert!(
        (delta - forward).abs() <= half_a,
        "program 5000·Δd {} vs {} ± {}",
        out.reward,
        W_PROGRESS * forward,
        W_PROGRESS * half_a
    );
    // The acceleration along the target direction that the table's reward implies, against
    // the program's at the same state.
    let x = p - v * DT - target;
    let x_hat = x / x.norm();
    let implied = 2.0 * (back - reward / W_PROGRESS) / (DT * DT);
    let rounding = 2.0 / (DT * DT) * (rounding_of_progress(&p, &v) + HALF_UNIT / W_PROGRESS);
    let curvature = 2.0 / (DT * DT) * half_a * half_a / (2.0 * (x.norm() - half_a));
    // The program's acceleration is taken at the rounded velocity.
    let at_rounded = bounds.accel_per_speed * 3f64.sqrt() * HALF_UNIT;
    let tol = bounds.jerk * DT / 3.0 + rounding + curvature + at_rounded;
    let program = -x_hat.dot(&(f.total / s.model().robot().mass));
    eprintln!(
        "row 2: table 5000Δd {reward} vs {:.6} ± {:.6}; program {:.6} vs {:.6} ± {:.6}; \
         acceleration toward the target: table {implied:.3} ± {tol:.3}, program {program:.3} m/s²",
        W_PROGRESS * back,
        W_PROGRESS * half_a + W_PROGRESS * rounding_of_progress(&p, &v) + HALF_UNIT,
        out.reward,
        W_PROGRESS * forward,
        W_PROGRESS * half_a,
    );
    assert!(
        (program - implied).abs() <= tol,
        "acceleration toward the target: program {program} vs table {implied} ± {tol} m/s²"
    );
}

/// Row 3 (t = 20.9128, p = (0.44963, 0, 0.00181), v = (0.12599, 0, 0.00306), reward
/// 5000.09691): the step that reaches the target. d_target = √(0.00037² + 0.00031²) =
/// 482.7 µm < 5e-4 (and < 5e-4 anywhere in the rounding box: at most 489.9 µm), so eq. 26 pays
/// the 5000 bonus and 0.09691 = 5000·Δd is the progress (no contact: gap 940 µm).
///
/// Progress: as for row 2, Δd lies within ½ A dt² (A ≈ 21 m/s², 5000×: 0.0021) of the exact
/// |p − v·dt − T| − |p − T| (5000×: 0.095990), plus the rounding: here the target is only
/// 0.48 mm away, so the direction to it turns by |v|dt/d ≈ 0.05 rad over the step and p's
/// rounding (±5e-6 m; z has only 3 significant digits) moves the progress by up to 5000·4.5e-7
/// = 0.0023: the table's 0.09691 is 0.0009 from it, within the ±0.0043 band.
///
/// The program: from the state one step earlier along v (p − v·dt, at d_target = 501.9 µm,
/// outside the target), one step with the table's action must end inside the target radius,
/// pay exactly 5000 + 5000·Δd with Δd from the outcome's own d_target_prev and d_target,
/// terminate without being truncated, and refuse a further step; its progress lies within
/// ½ A dt² of the same exact-geometry value (it starts exactly at p − v·dt).
#[test]
fn row_3_reaching_the_target_pays_the_bonus_plus_progress_and_ends_the_episode() {
    let (t, p, v) = (
        20.9128,
        Vec3::new(0.44963, 0.0, 0.00181),
        Vec3::new(0.12599, 0.0, 0.00306),
    );
    let (u, grad, reward) = (0.13384, Vec3::new(0.0, 0.0, 0.05324), 5000.09691);
    let target = target();
    // Inside the target radius, even at the far corner of the rounding box.
    let d = (p - target).norm();
    let worst = Vec3::new(
        (p.x - target.x).abs() + HALF_UNIT,
        HALF_UNIT,
        (p.z - target.z).abs() + HALF_UNIT,
    )
    .norm();
    assert!(d < TARGET_RADIUS && worst < TARGET_RADIUS, "{d} {worst}");
    // The table's reward is the bonus plus the progress, consistent with the state.
    let progress = reward - BONUS;
    let bounds = step_bounds(&v, u, &grad);
    let start = p - v * DT;
    let lin = (start - target).norm() - d;
    let half_a = 0.5 * bounds.accel * DT * DT;
    let tol = W_PROGRESS * (half_a + rounding_of_progress(&p, &v)) + HALF_UNIT;
    assert!(
        (progress - W_PROGRESS * lin).abs() <= tol,
        "table progress {progress} vs {} ± {tol}",
        W_PROGRESS * lin
    );
    // No contact within the step's reach.
    assert!(gap(&start) > bounds.travel && gap(&p) > bounds.travel);
    // The program's arriving step.
    let mut s = long_sim();
    place(&mut s, t - DT, start, v);
    let out = *s.step(Action::Applied(grad)).unwrap();
    assert!(out.d_target_prev > TARGET_RADIUS, "{}", out.d_target_prev);
    assert!(out.d_target < TARGET_RADIUS, "{}", out.d_target);
    assert!(out.terminated && !out.truncated);
    assert_eq!(out.forces[Law::Contact], Vec3::zeros());
    let delta = out.d_target_prev - out.d_target;
    assert!(
        (out.reward - (BONUS + W_PROGRESS * delta)).abs() <= 1e-9,
        "reward {} vs 5000 + 5000·Δd = {}",
        out.reward,
        BONUS + W_PROGRESS * delta
    );
    assert!(
        (delta - lin).abs() <= half_a,
        "program progress {} vs {} ± {}",
        W_PROGRESS * delta,
        W_PROGRESS * lin,
        W_PROGRESS * half_a
    );
    eprintln!(
        "row 3: table progress {progress:.5} vs {:.6} ± {tol:.6}; program {:.6} ± {:.6}; \
         d_target {} → {}",
        W_PROGRESS * lin,
        W_PROGRESS * delta,
        W_PROGRESS * half_a,
        out.d_target_prev,
        out.d_target
    );
    assert!(
        s.step(Action::Applied(grad)).is_err(),
        "an ended episode refuses steps"
    );
}
