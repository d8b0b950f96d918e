//! Coil systems (issue 16): the exact loop field against magpylib 6.3
//! (`../shared/coils/`), closed forms, and the field's own laws (∇·B = 0, ∇×B = 0).

use endonav::actuation::{CurrentLoop, Field, MU_0, PointDipole};
use endonav::math::{Mat3, Vec3};
use rand::{Rng, SeedableRng};

use crate::common::shared;

/// The configurations of `../shared/coils/coils.json`: loops with a current in A·turns.
fn configurations(path: &std::path::Path) -> Vec<(String, Vec<(CurrentLoop, f64)>)> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let v3 = |v: &serde_json::Value| {
        let a: Vec<f64> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        Vec3::new(a[0], a[1], a[2])
    };
    doc.as_object()
        .unwrap()
        .iter()
        .map(|(name, loops)| {
            let loops = loops
                .as_array()
                .unwrap()
                .iter()
                .map(|l| {
                    (
                        CurrentLoop {
                            centre: v3(&l["centre"]),
                            axis: v3(&l["axis"]).normalize(),
                            radius: l["radius"].as_f64().unwrap(),
                            turns: 1.0,
                        },
                        l["current"].as_f64().unwrap(),
                    )
                })
                .collect();
            (name.clone(), loops)
        })
        .collect()
}

fn field_of(loops: &[(CurrentLoop, f64)], p: &Vec3) -> Field {
    let mut f = Field::zero();
    for (l, i) in loops {
        f.add_scaled(&l.field_per_ampere(p), *i);
    }
    f
}

/// magpylib 6.3's B (exact, ~1e-15) and its central-difference gradient (~1e-7 of max |g|)
/// at every point of the three configurations: B within 1e-9 relative, ∇B within 1e-6 of
/// the point's max |g|.
#[test]
fn the_loop_field_equals_magpylibs_at_every_reference_point() {
    let Some(dir) = shared("coils") else { return };
    let configs = configurations(&dir.join("coils.json"));
    let mut reader = csv::Reader::from_path(dir.join("reference.csv")).unwrap();
    let mut rows = 0;
    for rec in reader.records() {
        let rec = rec.unwrap();
        let x: Vec<f64> = (1..16).map(|i| rec[i].parse().unwrap()).collect();
        let loops = &configs.iter().find(|(n, _)| n == &rec[0]).unwrap().1;
        let p = Vec3::new(x[0], x[1], x[2]);
        let f = field_of(loops, &p);
        let b_ref = Vec3::new(x[3], x[4], x[5]);
        let g_ref = Mat3::from_row_slice(&x[6..15]);
        let b_err = (f.b - b_ref).norm();
        assert!(
            b_err <= 1e-9 * b_ref.norm(),
            "{} at {p:?}: B {:?} vs {b_ref:?}",
            &rec[0],
            f.b
        );
        let g_max = g_ref.abs().max();
        let g_err = (f.g - g_ref).abs().max();
        assert!(
            g_err <= 1e-6 * g_max,
            "{} at {p:?}: g err {g_err:e} of {g_max:e}",
            &rec[0]
        );
        rows += 1;
    }
    assert_eq!(rows, 172, "README: 172 points");
}

/// On the axis, B_z = μ0 I R² / (2 (R² + z²)^{3/2}) (Jackson §5.5), B_x = B_y = 0.
#[test]
fn on_the_axis_the_field_is_the_closed_form() {
    let r = 0.05;
    let coil = CurrentLoop {
        centre: Vec3::zeros(),
        axis: Vec3::z(),
        radius: r,
        turns: 3.0,
    };
    for z in [-1.0, -0.1, -0.02, 0.0, 1e-9, 0.01, 0.05, 0.3, 10.0] {
        let f = coil.field_per_ampere(&Vec3::new(0.0, 0.0, z));
        let want = 3.0 * MU_0 * r * r / (2.0 * (r * r + z * z).powf(1.5));
        assert!(
            (f.b.z - want).abs() <= 1e-14 * want,
            "z = {z}: {} vs {want}",
            f.b.z
        );
        assert_eq!((f.b.x, f.b.y), (0.0, 0.0));
        // dB_z/dz of the closed form, and the radial terms −½ of it (∇·B = 0).
        let dz = -3.0 * 3.0 * MU_0 * r * r * z / (2.0 * (r * r + z * z).powf(2.5));
        assert!((f.g[(2, 2)] - dz).abs() <= 1e-13 * want / r);
        assert!((f.g[(0, 0)] + 0.5 * dz).abs() <= 1e-13 * want / r);
    }
}

/// A loop in an arbitrary pose at random points (on axis, in the plane, near the wire, far):
/// the gradient is symmetric (∇×B = 0) and trace-free (∇·B = 0) to 1e-9 of its largest
/// entry, and equals central differences of B (h = 1e-7 of the distance) to 1e-5.
#[test]
fn the_gradient_is_symmetric_trace_free_and_the_derivative_of_b() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
    let coil = CurrentLoop {
        centre: Vec3::new(0.01, -0.02, 0.03),
        axis: Vec3::new(0.3, -0.5, 0.8).normalize(),
        radius: 0.07,
        turns: 100.0,
    };
    for k in 0..3000 {
        let scale = [0.01, 0.1, 0.5, 5.0][k % 4];
        let p = coil.centre
            + Vec3::new(
                rng.random_range(-scale..scale),
                rng.random_range(-scale..scale),
                rng.random_range(-scale..scale),
            );
        let f = coil.field_per_ampere(&p);
        let gmax = f.g.abs().max();
        assert!((f.g - f.g.transpose()).abs().max() <= 1e-9 * gmax, "{p:?}");
        assert!(f.g.trace().abs() <= 1e-9 * gmax, "{p:?}");
        let h = 1e-7 * (p - coil.centre).norm().max(0.01);
        for j in 0..3 {
            let mut e = Vec3::zeros();
            e[j] = h;
            let d =
                (coil.field_per_ampere(&(p + e)).b - coil.field_per_ampere(&(p - e)).b) / (2.0 * h);
            for i in 0..3 {
                assert!((f.g[(i, j)] - d[i]).abs() <= 1e-5 * gmax, "{p:?} g{i}{j}");
            }
        }
    }
}

/// Far away a loop is a dipole N I π a² n: the relative difference is of the expansion's next
/// order, O((a/r)²) (Jackson §5.6: the next multipole of a loop is the octupole, relative
/// (a/r)² with a coefficient below 2 on and off the axis), so ≤ 3 (a/r)², and it shrinks as
/// (a/r)² (÷4 when r doubles).
#[test]
fn far_away_a_loop_is_its_dipole() {
    let coil = CurrentLoop {
        centre: Vec3::new(0.0, 0.1, 0.0),
        axis: Vec3::new(1.0, 1.0, 0.0).normalize(),
        radius: 0.05,
        turns: 10.0,
    };
    let dipole = PointDipole {
        position: coil.centre,
        moment_per_ampere: coil.moment_per_ampere(),
    };
    for dir in [
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, -0.3, 0.4),
    ] {
        let dir = dir.normalize();
        let rel = |r: f64| {
            let p = coil.centre + dir * r;
            let (a, b) = (coil.field_per_ampere(&p), dipole.field_per_ampere(&p));
            (
                (a.b - b.b).norm() / b.b.norm(),
                (a.g - b.g).abs().max() / b.g.abs().max(),
            )
        };
        for r in [1.0_f64, 2.0, 10.0] {
            let ar2 = (0.05 / r).powi(2);
            let (eb, eg) = rel(r);
            assert!(
                eb <= 3.0 * ar2 && eg <= 5.0 * ar2,
                "r = {r}: {eb:e} {eg:e} vs {ar2:e}"
            );
            let (eb2, _) = rel(2.0 * r);
            assert!((eb / eb2 - 4.0).abs() < 0.1, "r = {r}: ratio {}", eb / eb2);
        }
    }
}

/// The Table I robot's magnetisation with a shape-limited χ_a = 3 (χ → ∞).
fn table1_magnetisation() -> endonav::forces::Magnetisation {
    let v = 4.0 / 3.0 * std::f64::consts::PI * 250e-6_f64.powi(3);
    endonav::forces::Magnetisation::new(v, 0.8, 1.23e6, f64::INFINITY)
}

/// F = ∇(m·B) at fixed m (= gᵀ m, exact from B and ∇B) against central differences of m·B
/// with m frozen, and against central differences of the co-energy W(|B|) (F = ∇W for a
/// moment aligned with B), below saturation (|B| ≈ 0.05 T) and above (|B| ≈ 2 T).
#[test]
fn the_force_is_the_gradient_of_m_dot_b_in_both_regimes() {
    let mag = table1_magnetisation();
    let coil = CurrentLoop {
        centre: Vec3::zeros(),
        axis: Vec3::new(0.2, 0.1, 1.0).normalize(),
        radius: 0.05,
        turns: 1.0,
    };
    let p = Vec3::new(0.013, -0.021, 0.034);
    let unit = coil.field_per_ampere(&p);
    for target in [0.05, 2.0] {
        let current = target / unit.b.norm();
        let field = |q: &Vec3| {
            let mut f = Field::zero();
            f.add_scaled(&coil.field_per_ampere(q), current);
            f
        };
        let f0 = field(&p);
        let saturated = f0.b.norm() > mag.saturation_field();
        assert_eq!(saturated, target > 1.0);
        let force = mag.force(&f0);
        let m0 = mag.moment(&f0.b);
        let h = 1e-6;
        for j in 0..3 {
            let mut e = Vec3::zeros();
            e[j] = h;
            let (bp, bm) = (field(&(p + e)).b, field(&(p - e)).b);
            let d_mb = (m0.dot(&bp) - m0.dot(&bm)) / (2.0 * h);
            let d_w = (mag.coenergy(bp.norm()) - mag.coenergy(bm.norm())) / (2.0 * h);
            let scale = force.norm();
            assert!(
                (force[j] - d_mb).abs() <= 1e-6 * scale,
                "{target} T, F{j}: {} vs {d_mb}",
                force[j]
            );
            assert!(
                (force[j] - d_w).abs() <= 1e-6 * scale,
                "{target} T, F{j}: {} vs {d_w}",
                force[j]
            );
        }
    }
}

/// Across the saturation transition |B| = B_s the moment and the force are continuous: a
/// relative change of 1e-9 in the current changes them by ~1e-9, not by a jump; the
/// saturated moment equals τ_m V M_sat (the paper's capacity, 6.440e-5 A·m², DESIGN.md).
#[test]
fn the_force_is_continuous_across_saturation() {
    let mag = table1_magnetisation();
    assert!((mag.saturated - 6.440e-5).abs() < 0.001e-5);
    let coil = CurrentLoop {
        centre: Vec3::zeros(),
        axis: Vec3::z(),
        radius: 0.05,
        turns: 1.0,
    };
    let p = Vec3::new(0.01, 0.0, 0.02);
    let unit = coil.field_per_ampere(&p);
    let at = |k: f64| {
        let mut f = Field::zero();
        f.add_scaled(&unit, k * mag.saturation_field() / unit.b.norm());
        (mag.moment(&f.b), mag.force(&f))
    };
    let (m_lo, f_lo) = at(1.0 - 1e-9);
    let (m_hi, f_hi) = at(1.0 + 1e-9);
    assert!((m_lo.norm() - mag.saturated).abs() <= 2e-9 * mag.saturated);
    assert!((m_hi.norm() - mag.saturated).abs() <= 1e-12 * mag.saturated);
    assert!(
        (f_hi - f_lo).norm() <= 5e-9 * f_hi.norm(),
        "{f_lo:?} vs {f_hi:?}"
    );
}

/// The `field` mode's solve at points of the six-coil workspace: a reachable target — the B
/// and (b̂·∇)B that some currents within the limits make there — is met within 1e-9
/// relative, in B and in (b̂·∇)B (also at the centre, where the symmetric six coils can make
/// only five of the six components: the solve is a least-squares one).
#[test]
fn a_reachable_field_target_is_met() {
    use endonav::actuation::{CoilSystem, solve_currents};
    let six = CoilSystem::six_coil();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(61);
    for p in [
        Vec3::zeros(),
        Vec3::new(0.05, -0.03, 0.02),
        Vec3::new(-0.08, 0.08, -0.08),
    ] {
        for _ in 0..20 {
            let i0: Vec<f64> = (0..6).map(|_| rng.random_range(-20.0..20.0)).collect();
            let target = six.field(&p, &i0);
            let (b, g) = (target.b, target.gradient_along_field());
            let unit = six.unit_fields(&p);
            let i = solve_currents(&six, &unit, &b, &g);
            assert!(
                six.headroom(i.as_slice()) >= 1.0,
                "reachable: within the limits"
            );
            let f = six.field(&p, i.as_slice());
            assert!(
                (f.b - b).norm() <= 1e-9 * b.norm(),
                "{p:?}: B {:?} vs {b:?}",
                f.b
            );
            let along = f.gradient_along_field();
            assert!(
                (along - g).norm() <= 1e-9 * g.norm(),
                "{p:?}: g {along:?} vs {g:?}"
            );
        }
    }
}

/// An unreachable target (up to 1e4 T/m) saturates: the currents end at the limits (one
/// coil at its maximum or the power at its limit) and never beyond, and the achieved
/// gradient points the target's way.
#[test]
fn an_unreachable_field_target_saturates_within_the_limits() {
    use endonav::actuation::{CoilSystem, solve_currents};
    let six = CoilSystem::six_coil();
    for p in [
        Vec3::zeros(),
        Vec3::new(0.02, 0.01, -0.03),
        Vec3::new(-0.055, 0.0, 0.0),
    ] {
        let unit = six.unit_fields(&p);
        for g in [
            Vec3::new(100.0, 0.0, 0.0),
            Vec3::new(-30.0, 40.0, 80.0),
            Vec3::new(0.0, 0.0, -1e4),
        ] {
            let b = g.normalize() * 0.01;
            let i = solve_currents(&six, &unit, &b, &g);
            let peak = i.peak();
            let power = six.power(i.as_slice());
            let pmax = six.max_power.unwrap();
            assert!(peak <= 30.0 && power <= pmax, "{peak} A, {power} W");
            assert!(
                peak >= 30.0 * (1.0 - 1e-6) || power >= pmax * (1.0 - 1e-6),
                "{p:?} {g:?}: saturated: {peak} A, {power} W"
            );
            let along = six.field(&p, i.as_slice()).gradient_along_field();
            assert!(
                along.dot(&g) > 0.0 && along.norm() < g.norm(),
                "{p:?} {g:?}: {along:?}"
            );
        }
    }
}

/// The shipped six-coil preset reaches 1 T/m at the centre of its 20 cm workspace (Section
/// IV): one pair in opposition gives 3 μ0 N I a² d / (a² + d²)^{5/2} = 0.535 T/m, the two
/// others add half of theirs each (∇·B = 0): 1.07 T/m along z alone.
#[test]
fn the_six_coil_preset_reaches_one_tesla_per_metre_at_the_centre() {
    use endonav::actuation::{CoilSystem, max_gradient_at};
    let six = CoilSystem::six_coil();
    let (a, d, ni) = (0.10_f64, 0.15_f64, 600.0 * 30.0);
    let pair = 3.0 * MU_0 * ni * a * a * d / (a * a + d * d).powf(2.5);
    // Currents: each pair in opposition (both positive: anti-Helmholtz), z against x and y;
    // 1e-3 A less on z− leaves a small field along −z to align the moment.
    let i = [-30.0, -30.0, -30.0, -30.0, 30.0, 30.0 - 1e-3];
    let f = six.field(&Vec3::zeros(), &i);
    let along = f.gradient_along_field();
    assert!(
        (along.norm() - 2.0 * pair).abs() < 1e-4 * pair,
        "{along:?} vs {}",
        2.0 * pair
    );
    assert!(2.0 * pair > 1.0);
    let reach = max_gradient_at(&six, &Vec3::zeros(), 24);
    assert!(reach.gradient >= 1.0, "{reach:?}");
}

/// A short cylinder (15 cm) centred in the six-coil workspace, in a coil mode.
fn coil_spec(mode: &str) -> String {
    format!(
        "[anatomy]\nlength = 0.15\n[actuation]\nmode = \"{mode}\"\n\
         workspace_origin = [-0.075, 0.0, -0.0015]\n\
         [task]\nduration = 0.05\nstart = [0.02, 0.0, 0.0015]\ntarget = [0.12, 0.0, 0.0015]\n"
    )
}

/// In the `field` mode the dataset's gradient is the one achieved: a reachable command
/// (0.05 T/m along the coils' x axis, 5.5 cm from the centre, with 10 mT along it) is met
/// within 1e-9, an unreachable one (100 T/m) is not, the currents stay within the limits, and the
/// recorded gradient is (b̂·∇)B of the recorded currents at the step's start.
#[test]
fn the_field_mode_records_the_gradient_it_achieved() {
    let mut sim = crate::common::sim(&coil_spec("field"));
    for (command, reachable) in [
        (Vec3::new(0.05, 0.0, 0.0), true),
        (Vec3::new(100.0, 0.0, 0.0), false),
    ] {
        let p = sim.data().position;
        let out = *sim.step(command).unwrap();
        let drive = sim.model().drive().unwrap();
        let d = sim.data();
        let achieved = drive.field_at(&p, &d.currents).gradient_along_field();
        assert_eq!(out.gradient, achieved);
        assert_eq!(d.gradient, achieved);
        assert!(d.currents.peak() <= 30.0 && drive.power(&d.currents) <= 9000.0);
        assert!(
            (d.field.norm() - 0.01).abs() < 1e-9 * 0.01,
            "|B| = {}",
            d.field.norm()
        );
        if reachable {
            assert!(
                (achieved - command).norm() <= 1e-9 * command.norm(),
                "{achieved:?}"
            );
        } else {
            assert!(achieved.norm() < 10.0 && achieved.x > 0.05, "{achieved:?}");
        }
    }
}

/// The `currents` mode applies the currents (limited) and refuses a vector of the wrong
/// length or a gradient; the magnetic force of `forward` is gᵀ m of the coils' field.
#[test]
fn the_currents_mode_takes_currents_of_the_right_length() {
    use endonav::actuation::{Action, Currents};
    use endonav::forces::Law;
    let mut sim = crate::common::sim(&coil_spec("currents"));
    let c = Currents::new(&[5.0, -5.0, 2.0, 2.0, 50.0, 1.0]).unwrap();
    sim.step(Action::Currents(c)).unwrap();
    assert_eq!(
        sim.data().currents.as_slice(),
        &[5.0, -5.0, 2.0, 2.0, 30.0, 1.0]
    );
    let f = sim.forward();
    let m = sim.model();
    let field = m
        .drive()
        .unwrap()
        .field_at(&sim.data().position, &sim.data().currents);
    assert_eq!(f[Law::Magnetic], m.laws().magnetisation.force(&field));
    let e = sim
        .step(Action::Currents(Currents::new(&[1.0; 5]).unwrap()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("5 currents") && e.contains("6 coils"), "{e}");
    let mut sim = crate::common::sim(&coil_spec("currents"));
    let e = sim.step(Vec3::new(0.1, 0.0, 0.0)).unwrap_err().to_string();
    assert!(e.contains("mode \"currents\""), "{e}");
}

/// Bad coil input is refused naming the key and the value: an anatomy outside the workspace,
/// a coil with zero radius or turns, a limit ≤ 0.
#[test]
fn bad_coil_input_names_the_key_and_the_value() {
    use endonav::actuation::CoilSystem;
    let spec = crate::common::spec("[actuation]\nmode = \"field\"\n");
    let e = endonav::Model::compile(&spec).unwrap_err().to_string();
    assert!(
        e.contains("actuation.workspace_origin = [0.0, 0.0, 0.0]") && e.contains("workspace"),
        "{e}"
    );
    let coil = |key: &str, value: &str| {
        let mut text = String::from(
            "max_power = 100.0\n[[coils]]\nname = \"a\"\ncentre = [0.0, 0.0, 0.1]\naxis = [0.0, 0.0, -1.0]\nradius = 0.05\nturns = 10\nmax_current = 5.0\n",
        );
        text = text
            .lines()
            .map(|l| {
                if l.starts_with(&format!("{key} =")) {
                    format!("{key} = {value}")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        CoilSystem::from_toml(&text, "sys.toml")
            .unwrap_err()
            .to_string()
    };
    for (key, value, want) in [
        ("radius", "0.0", "sys.toml: coils[0].radius = 0"),
        ("turns", "0", "sys.toml: coils[0].turns = 0"),
        ("max_current", "-1.0", "sys.toml: coils[0].max_current = -1"),
        ("max_power", "0.0", "sys.toml: max_power = 0"),
        (
            "axis",
            "[0.0, 0.0, 0.0]",
            "sys.toml: coils[0].axis = [0.0, 0.0, 0.0]",
        ),
    ] {
        let e = coil(key, value);
        assert!(e.contains(want), "{key}: {e}");
    }
}

/// The command line: `coils field` writes B and ∇B per point (the single loop of the shared
/// reference at its centre: μ0 I/(2a)) and refuses a wrong number of currents with exit 2;
/// `coils info --json` reports the six-coil reach; a run whose anatomy is outside the
/// workspace exits 2 naming the key.
#[test]
fn the_coils_command_line() {
    use crate::common::{run_in, tempdir};
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(
        p.join("loop.toml"),
        "[[coils]]\nname = \"l\"\ncentre = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\nradius = 0.05\nturns = 1\nmax_current = 10.0\n",
    )
    .unwrap();
    std::fs::write(p.join("points.csv"), "x,y,z\n0.0,0.0,0.0\n0.01,0.02,0.03\n").unwrap();
    let args = [
        "coils",
        "field",
        "--system",
        "loop.toml",
        "--currents",
        "2.0",
        "--points",
        "points.csv",
        "--out",
        "out.csv",
    ];
    let out = run_in(p, &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(p.join("out.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("x,y,z,bx,by,bz,gxx,gxy,gxz,gyx,gyy,gyz,gzx,gzy,gzz")
    );
    let centre: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!((centre[5] - 2.0 * MU_0 / 0.1).abs() < 1e-18, "{centre:?}");
    let mut bad = args;
    bad[5] = "1.0,2.0";
    bad[9] = "bad.csv";
    let out = run_in(p, &bad);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--currents = 1.0,2.0") && err.contains("1 coils"),
        "{err}"
    );
    assert!(!p.join("bad.csv").exists());
    let out = run_in(p, &["coils", "info", "--system", "six_coil", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        json["max_gradient_at_centre_t_per_m"].as_f64().unwrap() > 1.0,
        "{json}"
    );
    assert_eq!(json["coils"].as_array().unwrap().len(), 6);
    std::fs::write(
        p.join("far.toml"),
        "[actuation]\nmode = \"currents\"\nworkspace_origin = [0.5, 0.0, 0.0]\n",
    )
    .unwrap();
    let out = run_in(p, &["run", "--spec", "far.toml", "--out", "r"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("actuation.workspace_origin = [0.5, 0.0, 0.0]"),
        "{err}"
    );
}

/// The extended dataset of a coil mode logs the magnetic torque m × B at the step's start,
/// from the moment and field used: the moment of a soft-magnetic sphere is induced along B
/// (Abbott et al. 2007: no shape anisotropy, no torque), so each row's torque is
/// zero to within the rounding of a cross product, 1e-15 |m| |B|, with m = τ_m V χ_a B/μ0
/// (χ_a = 3 for χ → ∞, below the 0.515 T saturation) from the row's own field columns.
#[test]
fn the_coil_modes_log_the_magnetic_torque() {
    use crate::common::{run_in, tempdir};
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(
        p.join("field.toml"),
        format!(
            "{}[controller]\nschedule = [[0.0, 0.05, -0.02, 0.01]]\n",
            coil_spec("field")
        ),
    )
    .unwrap();
    let out = run_in(
        p,
        &["run", "--spec", "field.toml", "--extended", "--out", "r"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(p.join("r/dataset.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let b = [col("bx_t"), col("by_t"), col("bz_t")];
    let tau = [col("tau_m_x_nm"), col("tau_m_y_nm"), col("tau_m_z_nm")];
    assert_eq!(tau[2], header.len() - 1, "the torque comes last");
    // Table I: a = 250 µm, τ_m = 0.8; χ_a = 3.
    let volume = 4.0 / 3.0 * std::f64::consts::PI * 250e-6_f64.powi(3);
    let per_tesla = 0.8 * volume * 3.0 / MU_0;
    let mut rows = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let field = Vec3::new(v[b[0]], v[b[1]], v[b[2]]);
        let torque = Vec3::new(v[tau[0]], v[tau[1]], v[tau[2]]);
        assert!(field.norm() > 1e-3, "the field mode's 10 mT: {field:?}");
        let m = field * per_tesla;
        assert!(
            torque.norm() <= 1e-15 * m.norm() * field.norm(),
            "{torque:?} for B = {field:?}"
        );
        rows += 1;
    }
    assert!(rows > 10);
}
