//! Flow field: flux conservation, profile limits, Womersley values, bifurcations, blending.
//!
//! Centerlines are built directly (straight tube, Y bifurcation, bend, stenosis); each test
//! says where its expected number comes from.

use std::f64::consts::{PI, TAU};

use endonav::flow::{Flow, FlowField};
use endonav::forces::haberman_sayre;
use endonav::geometry::centerline::{Branch, CenterlineGraph};
use endonav::math::Vec3;
use endonav::spec::{FlowSpec, ProfileKind, Split, TableQuantity, WaveformKind};

/// Blood (the values the paper's simulator uses for the fluid): ρ_f \[kg/m³\], η \[Pa·s\].
const RHO_F: f64 = 1060.0;
const ETA: f64 = 3.5e-3;
/// The paper's tube: radius 1.5 mm.
const R0: f64 = 1.5e-3;

fn tube(r: f64, len: f64) -> CenterlineGraph {
    CenterlineGraph {
        branches: vec![Branch::new(
            vec![Vec3::new(0.0, 0.0, r), Vec3::new(len, 0.0, r)],
            vec![r, r],
        )],
    }
}

/// Y bifurcation at x = 20 mm: parent along +x (radius R0), daughters at ±30° in the xy plane,
/// 20 mm long, radii `r1`, `r2`.
fn y_bifurcation(r1: f64, r2: f64) -> CenterlineGraph {
    let j = Vec3::new(0.02, 0.0, 0.0);
    let mut parent = Branch::new(vec![Vec3::zeros(), j], vec![R0, R0]);
    parent.children = vec![1, 2];
    let daughter = |angle: f64, r: f64| {
        let d = Vec3::new(angle.cos(), angle.sin(), 0.0);
        let n = 21;
        let pts = (0..n)
            .map(|k| j + d * (0.02 * k as f64 / (n - 1) as f64))
            .collect();
        let mut b = Branch::new(pts, vec![r; n]);
        b.parent = Some(0);
        b
    };
    CenterlineGraph {
        branches: vec![parent, daughter(PI / 6.0, r1), daughter(-PI / 6.0, r2)],
    }
}

/// Quarter-circle bend of centerline radius `rc` in the xy plane, `n` segments, radius R0.
fn bend(rc: f64, n: usize) -> CenterlineGraph {
    let pts = (0..=n)
        .map(|k| {
            let a = 0.5 * PI * k as f64 / n as f64;
            Vec3::new(rc * a.sin(), rc * (1.0 - a.cos()), 0.0)
        })
        .collect();
    CenterlineGraph {
        branches: vec![Branch::new(pts, vec![R0; n + 1])],
    }
}

/// Stenosis radius: R0 (1 − 0.5 exp(−((x − 10 mm)/2 mm)²)), a 50 % Gaussian narrowing.
fn stenosis_radius(x: f64) -> f64 {
    R0 * (1.0 - 0.5 * (-((x - 0.01) / 0.002).powi(2)).exp())
}

fn stenosis() -> CenterlineGraph {
    let n = 201;
    let xs: Vec<f64> = (0..n).map(|k| 0.02 * k as f64 / (n - 1) as f64).collect();
    CenterlineGraph {
        branches: vec![Branch::new(
            xs.iter().map(|&x| Vec3::new(x, 0.0, 0.0)).collect(),
            xs.iter().map(|&x| stenosis_radius(x)).collect(),
        )],
    }
}

fn spec(profile: ProfileKind) -> FlowSpec {
    FlowSpec {
        profile,
        ..FlowSpec::default()
    }
}

/// Gauss–Legendre nodes and weights on [0, 1] (Newton on P_n; Golub–Welsch-free textbook
/// recurrence, Numerical Recipes `gauleg`).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p1, mut p2) = (1.0, 0.0);
            for j in 0..n {
                let p3 = p2;
                p2 = p1;
                p1 = ((2 * j + 1) as f64 * z * p2 - j as f64 * p3) / (j + 1) as f64;
            }
            dp = n as f64 * (z * p1 - p2) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        out.push((0.5 * (1.0 - z), 1.0 / ((1.0 - z * z) * dp * dp)));
    }
    out
}

/// Flux ∫ u·n dA over the disc of radius `r` centred at `c` with unit normal `n`:
/// Gauss–Legendre in ρ (`nr` nodes), the trapezoid rule in θ (`nt` nodes).
fn flux(flow: &Flow, c: Vec3, n: Vec3, r: f64, t: f64, nr: usize, nt: usize) -> f64 {
    let a = if n.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let e1 = n.cross(&a).normalize();
    let e2 = n.cross(&e1);
    let mut q = 0.0;
    for (x, w) in gauss_legendre(nr) {
        let rho = x * r;
        for k in 0..nt {
            let th = TAU * k as f64 / nt as f64;
            let p = c + (e1 * th.cos() + e2 * th.sin()) * rho;
            q += w * r * rho * (TAU / nt as f64) * flow.velocity(&p, t).dot(&n);
        }
    }
    q
}

#[test]
fn default_reproduces_the_paper_exactly() {
    // Paper Section V-A: u = (v_mean + v_pulse sin(2π f_c t)) x̂ everywhere, Table I values.
    let flow = Flow::compile(&FlowSpec::default(), &tube(R0, 0.5), RHO_F, ETA).unwrap();
    assert!(
        matches!(flow, Flow::Uniform { .. }),
        "the uniform fast path"
    );
    for t in [0.0, 0.1, 0.37, 2.0] {
        let p = Vec3::new(0.2, 1e-3, 0.5e-3);
        let expect = 0.10 + 0.06 * (TAU * 1.2 * t).sin();
        assert_eq!(flow.velocity(&p, t), Vec3::new(expect, 0.0, 0.0));
    }
}

#[test]
fn flux_equals_flow_rate_on_a_straight_tube() {
    // Q(t) = w(t) π R² for every profile (same mean by construction), 1e-6 relative.
    let waveforms = [WaveformKind::Sinusoid, WaveformKind::Iliac];
    for profile in [
        ProfileKind::Uniform,
        ProfileKind::Poiseuille,
        ProfileKind::Womersley,
    ] {
        for waveform in waveforms {
            let s = FlowSpec {
                profile,
                waveform,
                ..FlowSpec::default()
            };
            let flow = Flow::compile(&s, &tube(R0, 0.05), RHO_F, ETA).unwrap();
            for t in [0.0, 0.13, 0.4, 0.71] {
                let q = flux(&flow, Vec3::new(0.02, 0.0, R0), Vec3::x(), R0, t, 48, 16);
                let want = flow.inlet_mean_speed(t) * PI * R0 * R0;
                assert!(
                    (q - want).abs() <= 1e-6 * want.abs(),
                    "{profile:?} {waveform:?} t {t}: {q} vs {want}"
                );
                assert!((flow.flow_rate(0, t) - want).abs() <= 1e-12 * want.abs());
            }
        }
    }
}

#[test]
fn poiseuille_axis_is_twice_the_mean_and_zero_at_the_wall() {
    // Poiseuille: u(0) = 2w, u(R) = 0; outside the lumen (indentation) clamped to 0.
    let flow = Flow::compile(&spec(ProfileKind::Poiseuille), &tube(R0, 0.05), RHO_F, ETA).unwrap();
    let t = 0.3;
    let w = 0.10 + 0.06 * (TAU * 1.2 * t).sin();
    let axis = flow.velocity(&Vec3::new(0.01, 0.0, R0), t);
    assert!((axis.x - 2.0 * w).abs() < 1e-15 && axis.y == 0.0 && axis.z == 0.0);
    let wall = flow.velocity(&Vec3::new(0.01, R0, R0), t);
    assert!(wall.norm() < 1e-15);
    let outside = flow.velocity(&Vec3::new(0.01, 0.0, 2.1 * R0), t);
    assert_eq!(outside.norm(), 0.0);
    // Half radius: 2w (1 − 1/4) = 1.5 w.
    let half = flow.velocity(&Vec3::new(0.01, 0.5 * R0, R0), t);
    assert!((half.x - 1.5 * w).abs() < 1e-15);
}

#[test]
fn womersley_is_zero_at_and_beyond_the_wall() {
    // No slip: S(1) = 0 exactly (the shape's numerator vanishes at ξ = 1).
    let flow = Flow::compile(&spec(ProfileKind::Womersley), &tube(R0, 0.05), RHO_F, ETA).unwrap();
    for t in [0.0, 0.2, 0.5] {
        let near = flow.velocity(&Vec3::new(0.01, R0 * (1.0 - 1e-9), R0), t);
        assert!(near.norm() < 1e-8, "{near}");
        assert_eq!(flow.velocity(&Vec3::new(0.01, 1.2 * R0, R0), t).norm(), 0.0);
    }
}

/// Complex amplitude S(ξ) of a pure oscillation w = sin(ωt) (v_mean 0, v_pulse 1, Ŵ₁ = −i):
/// u(ωt = π/2) = Re S, u(ωt = 0) = Im S.
fn oscillatory_shape(flow: &Flow, xi: f64, f: f64) -> (f64, f64) {
    let p = Vec3::new(0.01, xi * R0, R0);
    (flow.velocity(&p, 0.25 / f).x, flow.velocity(&p, 0.0).x)
}

#[test]
fn womersley_tends_to_poiseuille_as_alpha_vanishes() {
    // α = R √(ωρ/η) → 0 (large viscosity): the quasi-steady Poiseuille profile 2w(t)(1 − ξ²).
    // The deviation is O(α²) (the first correction of the J0 series), so it must fall ~100×
    // when α falls 10×.
    let f = 1.2;
    let mut dev = Vec::new();
    for alpha in [0.5, 0.05] {
        let omega = TAU * f;
        let eta = omega * RHO_F * R0 * R0 / (alpha * alpha);
        let s = FlowSpec {
            profile: ProfileKind::Womersley,
            ..FlowSpec::default()
        };
        let flow = Flow::compile(&s, &tube(R0, 0.05), RHO_F, eta).unwrap();
        let mut worst: f64 = 0.0;
        for t in [0.0, 0.1, 0.3, 0.6] {
            let w = flow.inlet_mean_speed(t);
            for xi in [0.0, 0.3, 0.6, 0.9] {
                let u = flow.velocity(&Vec3::new(0.01, xi * R0, R0), t).x;
                let pois = 2.0 * w * (1.0 - xi * xi);
                worst = worst.max((u - pois).abs() / (2.0 * w));
            }
        }
        dev.push(worst);
    }
    assert!(dev[1] < 1e-4, "{dev:?}");
    assert!(dev[0] / dev[1] > 50.0, "O(α²) convergence: {dev:?}");
}

#[test]
fn womersley_at_large_alpha_is_plug_flow_with_a_stokes_layer() {
    // Large α: a flat core and a boundary layer 1 − S/S_core ≈ ξ^{-1/2} e^{−(1+i) y/δ} with
    // δ = √(2ν/ω) (Stokes layer; from J0's asymptotic form), and the core value
    // S(0) ≈ 1/(1 − (√2/α)(1 − i)) (mean deficit of that layer over the disc), both derived in
    // docs/flow.md.
    let f = 1.2;
    let omega = TAU * f;
    let alpha = 40.0;
    let eta = omega * RHO_F * R0 * R0 / (alpha * alpha);
    let s = FlowSpec {
        profile: ProfileKind::Womersley,
        v_mean: 0.0,
        v_pulse: 1.0,
        ..FlowSpec::default()
    };
    let flow = Flow::compile(&s, &tube(R0, 0.05), RHO_F, eta).unwrap();
    let (re0, im0) = oscillatory_shape(&flow, 0.0, f);
    // 1/(1 − a(1 − i)) with a = √2/α.
    let a = 2f64.sqrt() / alpha;
    let (dr, di) = (1.0 - a, a);
    let d2 = dr * dr + di * di;
    let (cr, ci) = (dr / d2, -di / d2);
    assert!(
        ((re0 - cr).powi(2) + (im0 - ci).powi(2)).sqrt() < 3.0 * a * a,
        "core"
    );
    // Flat core: within 1e-3 of S(0) out to ξ = 0.5 (the layer is e^{−0.5 R/δ} ≈ e^{−14}).
    let (re5, im5) = oscillatory_shape(&flow, 0.5, f);
    assert!(((re5 - re0).powi(2) + (im5 - im0).powi(2)).sqrt() < 1e-3);
    // The layer's magnitude at y = δ and 2δ.
    let nu = eta / RHO_F;
    let delta = (2.0 * nu / omega).sqrt();
    for m in [1.0, 2.0] {
        let xi = 1.0 - m * delta / R0;
        let (re, im) = oscillatory_shape(&flow, xi, f);
        // |1 − S/S0| = |S0 − S| / |S0|
        let num = ((re0 - re).powi(2) + (im0 - im).powi(2)).sqrt();
        let ratio = num / (re0 * re0 + im0 * im0).sqrt();
        let want = (-m).exp() / xi.sqrt();
        assert!(
            (ratio / want - 1.0).abs() < 0.03,
            "y = {m} δ: {ratio} vs {want}"
        );
    }
}

#[test]
fn womersley_matches_mpmath_values() {
    // α = 3 (η chosen so), paper sinusoid; at ξ = 0.5 the unit-mean harmonic shape is
    // S = 1.4876235370389216 − 0.067445583163771789 i (mpmath 1.3 besselj, 30 digits, see
    // docs/flow.md), so u = 0.1·2(1 − 0.25) + Re(−0.06 i e^{iωt} S).
    let f = 1.2;
    let omega = TAU * f;
    let eta = omega * RHO_F * R0 * R0 / 9.0;
    let flow = Flow::compile(&spec(ProfileKind::Womersley), &tube(R0, 0.05), RHO_F, eta).unwrap();
    let (sr, si) = (1.487_623_537_038_921_6, -0.067_445_583_163_771_79);
    for t in [0.0, 0.1, 0.25, 0.6] {
        let (sn, cs) = (omega * t).sin_cos();
        // −0.06 i (cos + i sin)(sr + i si) real part = 0.06 (sin·sr + cos·si)
        let want = 0.15 + 0.06 * (sn * sr + cs * si);
        let u = flow.velocity(&Vec3::new(0.01, 0.5 * R0, R0), t).x;
        assert!((u - want).abs() < 1e-7 * want.abs(), "t {t}: {u} vs {want}");
    }
}

#[test]
fn bifurcation_conserves_flow_with_the_configured_split() {
    // Murray's law (Q ∝ R³): daughter shares 1.2³/(1.2³ + 1.0³) and 1.0³/(…); then user
    // fractions [0.3, 0.7]. Fluxes through cross-sections 10 mm from the junction (far
    // outside the ~1 R blend zone): Q_parent = Q_1 + Q_2 to 1e-6.
    let graph = y_bifurcation(1.2e-3, 1.0e-3);
    let m1 = 1.2f64.powi(3) / (1.2f64.powi(3) + 1.0);
    for (split, f1) in [
        (Split::default(), m1),
        (Split::Fractions(vec![0.3, 0.7]), 0.3),
    ] {
        for profile in [ProfileKind::Poiseuille, ProfileKind::Womersley] {
            let s = FlowSpec {
                profile,
                split: split.clone(),
                ..FlowSpec::default()
            };
            let flow = Flow::compile(&s, &graph, RHO_F, ETA).unwrap();
            assert!((flow.fraction(1) - f1).abs() < 1e-12);
            assert!((flow.fraction(1) + flow.fraction(2) - flow.fraction(0)).abs() < 1e-12);
            let t = 0.2;
            let q0 = flux(&flow, Vec3::new(0.01, 0.0, 0.0), Vec3::x(), R0, t, 48, 16);
            let mut qd = [0.0; 2];
            for (k, (ang, r)) in [(PI / 6.0, 1.2e-3), (-PI / 6.0, 1.0e-3)].iter().enumerate() {
                let d = Vec3::new(ang.cos(), ang.sin(), 0.0);
                qd[k] = flux(
                    &flow,
                    Vec3::new(0.02, 0.0, 0.0) + d * 0.01,
                    d,
                    *r,
                    t,
                    48,
                    16,
                );
            }
            assert!(
                (q0 - qd[0] - qd[1]).abs() < 1e-6 * q0,
                "{profile:?}: {q0} vs {qd:?}"
            );
            assert!(
                (qd[0] / q0 - f1).abs() < 1e-6,
                "{profile:?} share {}",
                qd[0] / q0
            );
            assert!((q0 - flow.flow_rate(0, t)).abs() < 1e-6 * q0);
        }
    }
}

/// Largest change of u between consecutive samples (`n` per leg) on a path through the
/// junction of the Y, 0.3 mm off the axes: along the parent from x = 15 mm to the junction,
/// then 8 mm along daughter 1.
fn max_step_through_junction(blend: f64, n: usize) -> f64 {
    let s = FlowSpec {
        profile: ProfileKind::Poiseuille,
        blend,
        ..FlowSpec::default()
    };
    let flow = Flow::compile(&s, &y_bifurcation(1.2e-3, 1.0e-3), RHO_F, ETA).unwrap();
    let t = 0.2;
    let off = Vec3::new(0.0, 3e-4, 0.0);
    let d1 = Vec3::new((PI / 6.0).cos(), (PI / 6.0).sin(), 0.0);
    let j = Vec3::new(0.02, 0.0, 0.0);
    let legs = [
        (Vec3::new(0.015, 0.0, 0.0) + off, j + off),
        (j + off, j + off + d1 * 0.008),
    ];
    let mut last = flow.velocity(&legs[0].0, t);
    let mut worst: f64 = 0.0;
    for (a, b) in legs {
        for k in 1..=n {
            let p = a + (b - a) * (k as f64 / n as f64);
            let u = flow.velocity(&p, t);
            worst = worst.max((u - last).norm());
            last = u;
        }
    }
    worst
}

#[test]
fn field_has_no_jump_through_the_junction() {
    // Continuity: on a continuous (Lipschitz) field the largest step between samples halves
    // when the spacing halves; at a jump it stays the size of the jump. Bound: the largest
    // step at 1–1.6 µm spacing stays below 5e-3 · w_in (w_in ≈ 0.16 m/s at t = 0.2 s; the
    // Poiseuille profile's own gradient 4w/R gives ≤ 6e-4 m/s per 1.6 µm in the daughter). Without
    // blending the same line shows the jump where the nearest branch switches (the test can
    // fail).
    let w_in = 0.10 + 0.06 * (TAU * 1.2 * 0.2_f64).sin();
    let bound = 5e-3 * w_in;
    let coarse = max_step_through_junction(1.0, 5_000);
    let fine = max_step_through_junction(1.0, 10_000);
    assert!(coarse < bound, "blended: {coarse} ≥ {bound}");
    assert!(
        fine < 0.6 * coarse,
        "steps must halve with the spacing: {coarse} → {fine}"
    );
    let raw = max_step_through_junction(0.0, 5_000);
    let raw_fine = max_step_through_junction(0.0, 10_000);
    assert!(
        raw > 5.0 * bound,
        "without blending the switch should jump: {raw}"
    );
    assert!(
        raw_fine > 0.9 * raw,
        "a jump does not shrink: {raw} → {raw_fine}"
    );
}

#[test]
fn bend_cross_section_carries_the_flow() {
    // 90° bend, centerline radius 20 mm, 90 segments (1°): flux through the plane normal to
    // the middle vertex tangent equals Q within the polyline's discretization (1e-3).
    let graph = bend(0.02, 90);
    let c = graph.branches[0].points[45];
    let tangent = Vec3::new((PI / 4.0).cos(), (PI / 4.0).sin(), 0.0);
    for profile in [
        ProfileKind::Uniform,
        ProfileKind::Poiseuille,
        ProfileKind::Womersley,
    ] {
        let flow = Flow::compile(&spec(profile), &graph, RHO_F, ETA).unwrap();
        let t = 0.4;
        let q = flux(&flow, c, tangent, R0, t, 48, 32);
        let want = flow.flow_rate(0, t);
        assert!((q - want).abs() < 1e-3 * want, "{profile:?}: {q} vs {want}");
    }
}

#[test]
fn tapering_flow_is_divergence_free() {
    // A cone, R from 1.5 mm to 1.0 mm over 10 mm (R' = −0.05), one segment. Blood is
    // incompressible: ∇·u = 0 (continuity). Central differences, h = 1 µm: truncation
    // O(h² u'''), rounding ~1e-16 |u|/h, both far below 1e-6 |u|/R. The tangent-only field
    // would give ∇·u = ∂u_s/∂s ≈ −2 u_s R'/R ≈ 0.08 |u|/R here.
    let (r_in, r_out, len) = (1.5e-3, 1.0e-3, 0.01);
    let graph = CenterlineGraph {
        branches: vec![Branch::new(
            vec![Vec3::zeros(), Vec3::new(len, 0.0, 0.0)],
            vec![r_in, r_out],
        )],
    };
    for profile in [ProfileKind::Uniform, ProfileKind::Poiseuille] {
        let flow = Flow::compile(&spec(profile), &graph, RHO_F, ETA).unwrap();
        let t = 0.2;
        let h = 1e-6;
        for x in [0.003, 0.005, 0.007] {
            let r = r_in + (r_out - r_in) * x / len;
            for (xi, angle) in [(0.0, 0.0), (0.3, 1.0), (0.7, 2.5), (0.9, -2.0)] {
                let p = Vec3::new(x, xi * r * f64::cos(angle), xi * r * f64::sin(angle));
                let mut div = 0.0;
                for k in 0..3 {
                    let mut e = Vec3::zeros();
                    e[k] = h;
                    div +=
                        (flow.velocity(&(p + e), t)[k] - flow.velocity(&(p - e), t)[k]) / (2.0 * h);
                }
                let u = flow.velocity(&p, t);
                assert!(
                    div.abs() < 1e-6 * u.norm() / r,
                    "{profile:?} at {p:?}: div {div} for |u| {}",
                    u.norm()
                );
                // Streamlines keep ρ/R: u_ρ / u_x = ρ R' / R (the stream function's ratio).
                if xi > 0.0 {
                    let radial = Vec3::new(0.0, p.y, p.z) / (xi * r);
                    let want = xi * (r_out - r_in) / len;
                    assert!((u.dot(&radial) / u.x - want).abs() < 1e-12, "{p:?}");
                }
            }
        }
    }
}

#[test]
fn stenosis_conserves_flow_and_speeds_up_in_the_throat() {
    // Q through planes at the throat (x = 10 mm, R = R0/2) and upstream (x = 7 mm): the local
    // mean speed is Q/(π R(s)²), so the flux is Q everywhere (1e-6, quadrature on the exact
    // local disc); on the axis Poiseuille is 2Q/(π R²): 4× the inlet axis speed in the throat.
    let graph = stenosis();
    for profile in [
        ProfileKind::Uniform,
        ProfileKind::Poiseuille,
        ProfileKind::Womersley,
    ] {
        let flow = Flow::compile(&spec(profile), &graph, RHO_F, ETA).unwrap();
        let t = 0.3;
        let want = flow.flow_rate(0, t);
        for x in [0.007, 0.01] {
            let r = stenosis_radius(x);
            let q = flux(&flow, Vec3::new(x, 0.0, 0.0), Vec3::x(), r, t, 48, 16);
            assert!(
                (q - want).abs() < 1e-6 * want,
                "{profile:?} x {x}: {q} vs {want}"
            );
            assert!((flow.local_radius(&Vec3::new(x, 1e-4, 0.0)) - r).abs() < 1e-6 * r);
        }
        if profile == ProfileKind::Poiseuille {
            let throat = flow.velocity(&Vec3::new(0.01, 0.0, 0.0), t).x;
            let inlet = flow.velocity(&Vec3::new(0.0005, 0.0, 0.0), t).x;
            let (ri, rt) = (stenosis_radius(0.0005), stenosis_radius(0.01));
            assert!((throat / inlet - (ri / rt).powi(2)).abs() < 1e-9);
        }
    }
}

#[test]
fn table_waveform_from_a_flow_rate_csv() {
    // A flow-rate table Q(t) [m³/s] becomes w = Q/(π R_in²): the inlet flux equals the table.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("q.csv");
    let q = |t: f64| 5e-7 + 2e-7 * (TAU * t).sin();
    let mut csv = String::from("time_s,flow_rate_m3_per_s\n");
    for k in 0..=200 {
        let t = k as f64 / 200.0;
        csv += &format!("{t},{}\n", q(t));
    }
    std::fs::write(&path, csv).unwrap();
    let s = FlowSpec {
        profile: ProfileKind::Poiseuille,
        waveform: WaveformKind::Table,
        table: Some(path),
        table_quantity: TableQuantity::FlowRate,
        ..FlowSpec::default()
    };
    let flow = Flow::compile(&s, &tube(R0, 0.05), RHO_F, ETA).unwrap();
    for t in [0.0, 0.125, 0.33] {
        let flux_q = flux(&flow, Vec3::new(0.02, 0.0, R0), Vec3::x(), R0, t, 48, 16);
        // the table is linear between rows 5 ms apart: interpolation error ≤ 2e-7·(2π·0.005)²/8
        assert!((flux_q - q(t)).abs() < 1e-10, "t {t}: {flux_q} vs {}", q(t));
    }
    // A missing file is an error naming it.
    let bad = FlowSpec {
        waveform: WaveformKind::Table,
        table: Some("/nonexistent/q.csv".into()),
        ..FlowSpec::default()
    };
    let e = Flow::compile(&bad, &tube(R0, 0.05), RHO_F, ETA).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/q.csv"), "{e}");
}

#[test]
fn derivatives_match_the_analytic_ones() {
    // Poiseuille: shear rate |du/dρ| = 4 w ρ/R²; uniform: ∂u/∂t = v_pulse 2π f cos(2π f t).
    let flow = Flow::compile(&spec(ProfileKind::Poiseuille), &tube(R0, 0.05), RHO_F, ETA).unwrap();
    let t = 0.3;
    let w = flow.inlet_mean_speed(t);
    let rho = 0.6 * R0;
    let g = flow.shear_rate(&Vec3::new(0.01, rho, R0), t);
    let want = 4.0 * w * rho / (R0 * R0);
    assert!((g - want).abs() < 1e-6 * want, "{g} vs {want}");
    let uni = Flow::compile(&FlowSpec::default(), &tube(R0, 0.05), RHO_F, ETA).unwrap();
    let a = uni.acceleration(&Vec3::zeros(), t);
    let want = 0.06 * TAU * 1.2 * (TAU * 1.2 * t).cos();
    assert!((a.x - want).abs() < 1e-6 * want.abs(), "{} vs {want}", a.x);
}

#[test]
fn wall_factor_from_local_confinement() {
    // The core's drag: K(r/R) with R from the flow at the robot (Haberman–Sayre 1958);
    // the paper's robot r = 250 µm in the 1.5 mm tube: λ = 1/6.
    let flow = Flow::compile(&FlowSpec::default(), &tube(R0, 0.5), RHO_F, ETA).unwrap();
    let lambda = 250e-6 / flow.local_radius(&Vec3::new(0.1, 0.0, R0));
    assert!((lambda - 1.0 / 6.0).abs() < 1e-12);
    let l: f64 = 1.0 / 6.0;
    let want = (1.0 - 0.75857 * l.powi(5))
        / (1.0 - 2.1050 * l + 2.0865 * l.powi(3) - 1.7068 * l.powi(5) + 0.72603 * l.powi(6));
    assert!((haberman_sayre(lambda) - want).abs() < 1e-12);
}

#[test]
fn bad_centerlines_and_splits_are_refused() {
    // Split with the wrong number of outlets; a branch without parent; a Womersley flow with
    // no viscosity: each error names its key.
    let s = FlowSpec {
        profile: ProfileKind::Poiseuille,
        split: Split::Fractions(vec![1.0]),
        ..FlowSpec::default()
    };
    let e = Flow::compile(&s, &y_bifurcation(1e-3, 1e-3), RHO_F, ETA).unwrap_err();
    assert!(e.to_string().contains("flow.split"), "{e}");
    let mut g = y_bifurcation(1e-3, 1e-3);
    g.branches[0].children.clear();
    g.branches[2].parent = None;
    let e = Flow::compile(&spec(ProfileKind::Poiseuille), &g, RHO_F, ETA).unwrap_err();
    assert!(e.to_string().contains("anatomy.centerline"), "{e}");
    let e = Flow::compile(&spec(ProfileKind::Womersley), &tube(R0, 0.05), RHO_F, 0.0).unwrap_err();
    assert!(e.to_string().contains("flow.profile"), "{e}");
}

/// x-displacement after 0.1 s of a passive robot (no magnetic command, weight and
/// electrostatics off so that only drag and the flow act) released at rest `y0` off the axis
/// of the paper's tube, in Poiseuille flow.
fn passive_drift(y0: f64) -> f64 {
    use endonav::{Simulation, Spec};
    let toml = format!(
        "[forces]\nweight = false\nelectrostatic = false\n[task]\nstart = [0.1, {y0}, 0.0015]\n\
         [flow]\nprofile = \"poiseuille\"\n"
    );
    let spec = Spec::from_toml_layers(&[("test", toml.as_str())]).unwrap();
    let mut sim = Simulation::new(&spec).unwrap();
    for _ in 0..500 {
        sim.step(Vec3::zeros()).unwrap();
    }
    sim.data().position.x - 0.1
}

#[test]
fn passive_robot_on_the_axis_outruns_one_near_the_wall() {
    // Poiseuille: the fluid on the axis moves at 2w, at ρ = 0.9 mm (ξ = 0.6) at 2w(1 − 0.36)
    // = 1.28w; a drag-dominated robot follows its local fluid, so the axis robot must drift
    // further downstream (ratio of the fluid speeds 1/0.64 ≈ 1.56; the robot's inertia and
    // wall factor may lower the ratio: required > 1.4; measured 1.58).
    let axis = passive_drift(0.0);
    let near_wall = passive_drift(0.0009);
    assert!(axis > 0.0 && near_wall > 0.0, "{axis} {near_wall}");
    assert!(
        axis > 1.4 * near_wall,
        "axis {axis} m vs near wall {near_wall} m"
    );
}
