//! The teleoperation panel's logic, driven without a display: keys → gradient, sliders,
//! levitation, reset, pause, and export of a run folder with every simulated step.

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use endonav::Model;
use endonav::math::Vec3;
use endonav::run::{PAPER_COLUMNS, RunOptions, Summary};
use endonav::teleop::{HeldKeys, Request, Runner, Session, TeleopState};

use crate::common::{spec, tempdir};

fn model() -> Arc<Model> {
    Arc::new(Model::compile(&spec("[task]\nduration = 60.0\n")).expect("compiles"))
}

fn setup() -> (Arc<Model>, Session, TeleopState) {
    let m = model();
    let session = Session::new(m.clone(), RunOptions::default());
    let state = TeleopState::new(&m, "out".into());
    (m, session, state)
}

/// Carries out the state's pending requests on the session, as the simulation thread does.
fn apply(state: &mut TeleopState, session: &mut Session) -> Vec<Summary> {
    state
        .take_requests()
        .iter()
        .filter_map(|r| session.apply(r).expect("request succeeds"))
        .collect()
}

/// Reads a dataset: its header and the t column.
fn read_dataset(dir: &Path) -> (String, Vec<f64>) {
    let text = std::fs::read_to_string(dir.join("dataset.csv")).expect("dataset.csv exists");
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_string();
    let t = lines
        .map(|l| {
            assert_eq!(l.split(',').count(), 12, "12 columns in {l}");
            l.split(',')
                .next()
                .unwrap()
                .parse::<f64>()
                .expect("t parses")
        })
        .collect();
    (header, t)
}

#[test]
fn holding_right_ramps_grad_bx_by_the_sensitivity_up_to_the_magnitude() {
    // Section V-B: → raises ∇B_x by the sensitivity each frame; the magnitude slider caps it.
    let (_, _, mut s) = setup();
    s.set_magnitude(0.3);
    s.set_sensitivity(0.02);
    for n in 1..=10 {
        s.frame(HeldKeys::RIGHT);
        let expected = 0.02 * n as f64;
        assert!(
            (s.gradient.x - expected).abs() < 1e-12,
            "frame {n}: {}",
            s.gradient.x
        );
    }
    // 15 frames = 0.3 T/m; 20 more frames stay at the limit.
    for _ in 0..25 {
        s.frame(HeldKeys::RIGHT);
    }
    assert_eq!(s.gradient.x, 0.3);
    assert_eq!((s.gradient.y, s.gradient.z), (0.0, 0.0));
    // ← brings it back down by the same amount per frame; releasing holds the value.
    s.frame(HeldKeys {
        left: true,
        ..HeldKeys::default()
    });
    assert!((s.gradient.x - 0.28).abs() < 1e-12);
    s.frame(HeldKeys::default());
    assert!((s.gradient.x - 0.28).abs() < 1e-12);
    assert_eq!(s.controls().command, s.gradient);
}

#[test]
fn the_other_keys_drive_y_and_z() {
    // ↑/↓ → ∇B_y, W/S → ∇B_z (Section V-B), with the default sensitivity per frame.
    let (_, _, mut s) = setup();
    let k = s.sensitivity;
    s.frame(HeldKeys {
        up: true,
        s: true,
        ..HeldKeys::default()
    });
    assert_eq!(s.gradient, Vec3::new(0.0, k, -k));
    s.frame(HeldKeys {
        down: true,
        w: true,
        ..HeldKeys::default()
    });
    s.frame(HeldKeys {
        down: true,
        w: true,
        ..HeldKeys::default()
    });
    assert!((s.gradient - Vec3::new(0.0, -k, k)).norm() < 1e-15);
}

#[test]
fn sliders_clamp_to_their_ranges() {
    // The magnitude never exceeds the coil limit (1 T/m, Section IV), the real-time factor
    // stays within RTF_RANGE, non-finite input is ignored.
    let (m, _, mut s) = setup();
    s.set_magnitude(3.0);
    assert_eq!(s.magnitude, m.coils().max_gradient);
    s.set_real_time_factor(1e9);
    assert_eq!(s.real_time_factor, endonav::teleop::RTF_RANGE.1);
    s.set_real_time_factor(f64::NAN);
    assert_eq!(s.real_time_factor, endonav::teleop::RTF_RANGE.1);
    s.toggle_pause();
    assert!(s.controls().paused);
}

#[test]
fn levitation_toggle_switches_the_models_levitation() {
    // Off by default (spec actuation.levitation = false); on adds W_a/(τ_m V M_sat) to ∇B_z,
    // off removes it again. Closed form from Table I (eq. 11, 12, 15; V cancels):
    // (ρ − ρ_f) g/(τ_m M_sat) with ρ = 0.8·7500 + 0.2·1500 = 0.0522402 T/m (DESIGN.md ≈ 0.0522).
    let (_, mut session, mut s) = setup();
    assert!(!s.levitation);
    assert_eq!(session.sim().model().coils().levitation_gradient, 0.0);
    s.toggle_levitation();
    apply(&mut s, &mut session);
    let lev = session.sim().model().coils().levitation_gradient;
    assert!(session.sim().model().spec().actuation.levitation);
    let closed = (0.8 * 7500.0 + 0.2 * 1500.0 - 1060.0) * 9.81 / (0.8 * 1.23e6);
    assert!((lev - closed).abs() < 1e-12 * closed, "{lev} vs {closed}");
    let out = session.step(s.controls().command).unwrap().unwrap();
    assert_eq!(out.gradient.z, lev);
    s.toggle_levitation();
    apply(&mut s, &mut session);
    assert_eq!(session.sim().model().coils().levitation_gradient, 0.0);
    let out = session.step(s.controls().command).unwrap().unwrap();
    assert_eq!(out.gradient.z, 0.0);
}

#[test]
fn reset_returns_to_the_start() {
    // The default start is (0.01, 0, 0.0015) m (Table II's tube, TaskSpec default).
    let (_, mut session, mut s) = setup();
    s.set_sensitivity(0.05);
    for _ in 0..6 {
        s.frame(HeldKeys {
            up: true,
            right: true,
            ..HeldKeys::default()
        });
    }
    for _ in 0..500 {
        session.step(s.controls().command).unwrap();
    }
    let start = Vec3::new(0.01, 0.0, 1.5e-3);
    assert!((session.sim().data().position - start).norm() > 1e-4);
    s.reset();
    assert_eq!(s.gradient, Vec3::zeros());
    apply(&mut s, &mut session);
    let d = session.sim().data();
    assert_eq!(d.position, start);
    assert_eq!(d.velocity, Vec3::zeros());
    assert_eq!((d.step, d.t), (0, 0.0));
    assert!(session.record().is_empty());
}

#[test]
fn export_writes_a_run_folder_with_one_row_per_step() {
    // 1234 steps taken → 1234 rows, t_i = (i + 1) dt (no step dropped), and a summary that
    // agrees; the same files `endonav run` writes.
    let dir = tempdir();
    let (m, mut session, mut s) = setup();
    s.out_dir = dir.path().to_path_buf();
    s.set_sensitivity(0.01);
    for i in 0..1234 {
        if i % 10 == 0 {
            s.frame(HeldKeys::RIGHT);
        }
        session.step(s.controls().command).unwrap();
    }
    let folder = s.export();
    let summaries = apply(&mut s, &mut session);
    assert_eq!(summaries.len(), 1);
    assert_eq!(summaries[0].steps, 1234);
    let (header, t) = read_dataset(&folder);
    assert_eq!(header, PAPER_COLUMNS);
    assert_eq!(t.len(), 1234);
    for (i, ti) in t.iter().enumerate() {
        assert!(
            (ti - (i + 1) as f64 * m.dt()).abs() < 1e-12,
            "row {i}: t = {ti}"
        );
    }
    let json = std::fs::read_to_string(folder.join("summary.json")).unwrap();
    let summary: Summary = serde_json::from_str(&json).unwrap();
    assert_eq!(summary.steps, 1234);
    assert_eq!(summary.dataset_file, "dataset.csv");
    let spec_text = std::fs::read_to_string(folder.join("spec.toml")).unwrap();
    endonav::Spec::from_toml_layers(&[("spec.toml", &spec_text)]).expect("spec.toml reloads");
}

#[test]
fn the_simulation_thread_records_every_step() {
    // The threaded path: run at 20× real time, pause, export; the dataset has exactly the
    // steps the simulation took (t_i = (i + 1) dt), however the window sampled them.
    let dir = tempdir();
    let (m, session, mut s) = setup();
    s.out_dir = dir.path().to_path_buf();
    s.set_real_time_factor(20.0);
    s.gradient = Vec3::new(0.1, 0.0, 0.0);
    let runner = Runner::spawn(session, s.controls()).expect("thread starts");
    let deadline = Instant::now() + Duration::from_secs(120);
    let mut snapshots = 0;
    loop {
        let (snaps, status) = runner.receive();
        snapshots += snaps.len();
        if status.steps >= 3000 || Instant::now() > deadline {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    s.toggle_pause();
    let folder = s.export();
    runner.send(s.controls(), s.take_requests());
    while runner.link().handled < 1 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    let status = runner.receive().1;
    let session = runner.stop().expect("the thread returns its session");
    let (_, summary) = match status.last_export {
        Some(Ok(x)) => x,
        other => panic!("export failed: {other:?}"),
    };
    let (_, t) = read_dataset(&folder);
    assert!(t.len() >= 3000, "{} rows", t.len());
    assert_eq!(t.len() as u64, summary.steps);
    assert_eq!(t.len(), session.record().len());
    for (i, ti) in t.iter().enumerate() {
        assert!(
            (ti - (i + 1) as f64 * m.dt()).abs() < 1e-12,
            "row {i}: t = {ti}"
        );
    }
    assert!(snapshots > 0, "the window received snapshots");
    assert!(session.record().iter().all(|o| o.command.x == 0.1));
}

#[test]
fn requests_are_carried_out_in_order() {
    // Export then reset: the export holds the episode before the reset.
    let dir = tempdir();
    let (_, mut session, mut s) = setup();
    s.out_dir = dir.path().to_path_buf();
    for _ in 0..50 {
        session.step(Vec3::zeros()).unwrap();
    }
    let folder = s.export();
    s.reset();
    assert_eq!(
        s.take_requests()
            .iter()
            .map(|r| matches!(r, Request::Reset))
            .collect::<Vec<_>>(),
        [false, true]
    );
    let r = session.apply(&Request::Export(folder.clone())).unwrap();
    assert_eq!(r.map(|x| x.steps), Some(50));
    session.apply(&Request::Reset).unwrap();
    assert_eq!(read_dataset(&folder).1.len(), 50);
    assert!(session.record().is_empty());
}
