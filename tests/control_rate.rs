//! `[task] control_dt`: the action held for control_dt/dt physics steps, one decision each.
//!
//! Expected values come from the definition in the issue (#18 item 1), not from a former
//! output: a decision's reward is the sum of its physics steps' rewards (eq. 26 per step), the
//! controller is asked once per decision, and with control_dt = dt a run is byte for byte the
//! run without the key.

use std::fs;

use endonav::actuation::Action;
use endonav::control::Controller;
use endonav::run::{RunOptions, write_run};
use endonav::task::{Observation, Scenario};
use endonav::{Model, Simulation, Spec};

use crate::common::{run_in, sim, tempdir};

/// The upstream preset (a constant commanded gradient, no levitation) for 0.05 s.
fn upstream(extra: &str) -> Spec {
    let preset = Scenario::find("upstream").expect("a preset");
    Spec::from_toml_layers(&[
        ("scenario upstream", preset.toml),
        ("test", &format!("[task]\nduration = 0.05\n{extra}")),
    ])
    .expect("valid spec")
}

fn write(spec: &Spec, extended: bool, dir: &std::path::Path) -> endonav::run::Summary {
    let model = std::sync::Arc::new(Model::compile(spec).unwrap());
    let mut controller = endonav::control::build(&spec.controller, &model).unwrap();
    let opts = RunOptions {
        seed: 3,
        extended,
        ..RunOptions::default()
    };
    write_run(model, controller.as_mut(), &opts, dir, &mut ()).unwrap()
}

#[test]
fn control_dt_equal_to_dt_writes_the_same_dataset_byte_for_byte() {
    let dir = tempdir();
    let plain = write(&upstream(""), false, &dir.path().join("a"));
    let dt = Model::compile(&upstream("")).unwrap().dt();
    let same = write(
        &upstream(&format!("control_dt = {dt:e}\n")),
        false,
        &dir.path().join("b"),
    );
    assert_eq!(plain.steps, same.steps);
    let a = fs::read(dir.path().join("a/dataset.csv")).unwrap();
    let b = fs::read(dir.path().join("b/dataset.csv")).unwrap();
    assert!(a == b, "control_dt = dt changed dataset.csv");
    // The unset key writes no summary field; the set one says what it is.
    let text = fs::read_to_string(dir.path().join("a/summary.json")).unwrap();
    assert!(!text.contains("control_dt_s") && !text.contains("decisions"));
    assert_eq!(same.control_dt_s, Some(dt));
    assert_eq!(same.decisions, Some(same.steps));
}

/// Counts the calls and returns a different gradient at each, so that a held action shows.
struct Counting {
    calls: Vec<u64>,
}

impl Controller for Counting {
    fn act(&mut self, obs: &Observation) -> Action {
        self.calls.push(obs.step);
        let k = self.calls.len() as f64;
        Action::Commanded(endonav::math::Vec3::new(-0.01 * k.min(50.0), 0.0, 0.0))
    }
}

#[test]
fn the_controller_acts_once_per_decision_and_the_csv_marks_decisions() {
    let spec = upstream("control_dt = 0.002\n");
    let model = std::sync::Arc::new(Model::compile(&spec).unwrap());
    assert_eq!(model.task().decision_steps, 10, "0.002 s / 0.0002 s");
    let dir = tempdir();
    let mut c = Counting { calls: Vec::new() };
    let opts = RunOptions {
        seed: 1,
        extended: true,
        ..RunOptions::default()
    };
    let s = write_run(model, &mut c, &opts, dir.path(), &mut ()).unwrap();
    // 0.05 s at 5 kHz: 250 steps, 25 decisions, the controller asked at steps 0, 10, 20, ...
    assert_eq!(s.steps, 250);
    assert_eq!(s.decisions, Some(25));
    assert_eq!(c.calls, (0..25).map(|i| 10 * i).collect::<Vec<_>>());
    let mut r = csv::Reader::from_path(dir.path().join("dataset.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let (dec, gx) = (col("decision"), col("grad_bx"));
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    for (i, row) in rows.iter().enumerate() {
        let want = if i % 10 == 0 { "1" } else { "0" };
        assert_eq!(&row[dec], want, "row {i}");
        // The gradient of decision i / 10 (no levitation, within the coil limit).
        let g: f64 = row[gx].parse().unwrap();
        let k = (i / 10 + 1) as f64;
        assert_eq!(g, -0.01 * k, "row {i}");
    }
}

#[test]
fn a_decision_sums_the_rewards_of_its_physics_steps() {
    // The same episode stepped physics step by physics step, and decision by decision.
    let toml = "[task]\nduration = 0.05\n";
    let mut fine = sim(toml);
    let mut coarse = sim(&format!("{toml}control_dt = 0.002\n"));
    fine.reset(5);
    coarse.reset(5);
    let g = endonav::math::Vec3::new(0.3, 0.0, 0.05);
    let mut decisions = 0;
    while !coarse.done() {
        let d = coarse.step_decision(g).unwrap();
        let mut sum = 0.0;
        for _ in 0..d.steps {
            sum += fine.step(g).unwrap().reward;
        }
        // Summed in the same order: equal to the bit.
        assert_eq!(d.reward, sum, "decision {decisions}");
        assert_eq!(coarse.data().position, fine.data().position);
        decisions += 1;
    }
    assert!(fine.done());
    assert_eq!(decisions, 25);
}

#[test]
fn a_decision_stops_at_the_end_of_the_episode() {
    // 0.05 s = 250 steps; decisions of 30 steps: 8 full ones, the 9th cut to 10 steps.
    let mut s: Simulation = sim("[task]\nduration = 0.05\ncontrol_dt = 0.006\n");
    s.reset(0);
    let mut steps = Vec::new();
    while !s.done() {
        steps.push(s.step_decision(endonav::math::Vec3::zeros()).unwrap().steps);
    }
    assert_eq!(steps.len(), 9);
    assert_eq!(steps[8], 10);
    assert!(s.last_outcome().truncated);
}

#[test]
fn bad_control_dt_is_refused_naming_the_key_and_the_value() {
    let dir = tempdir();
    // dt = 2e-4 s: 0, negative, NaN, infinite and 1.5 dt are not positive multiples of it.
    for value in ["0.0", "-0.002", "nan", "inf", "3e-4"] {
        fs::write(
            dir.path().join("s.toml"),
            format!("[task]\nduration = 0.01\ncontrol_dt = {value}\n"),
        )
        .unwrap();
        let out = run_in(
            dir.path(),
            &["run", "--spec", "s.toml", "--out", "o", "--seed", "0"],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{value}: {err}");
        assert!(err.contains("task.control_dt"), "{value}: {err}");
        let shown = value.trim_end_matches(".0").replace("3e-4", "0.0003");
        assert!(
            err.to_lowercase().contains(&shown.to_lowercase()),
            "{value}: {err}"
        );
        assert!(!dir.path().join("o/dataset.csv").exists());
    }
}

#[test]
fn the_npz_export_has_one_transition_per_decision() {
    let dir = tempdir();
    fs::write(
        dir.path().join("s.toml"),
        "[task]\nduration = 0.05\ncontrol_dt = 0.002\n",
    )
    .unwrap();
    let run = |args: &[&str]| {
        let out = run_in(dir.path(), args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    run(&[
        "run",
        "--scenario",
        "upstream",
        "--spec",
        "s.toml",
        "--out",
        "o",
        "--seed",
        "2",
    ]);
    run(&["export", "o", "--out", "d.npz"]);
    let bytes = fs::read(dir.path().join("d.npz")).unwrap();
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
    let len = |zip: &mut zip::ZipArchive<std::io::Cursor<Vec<u8>>>, key: &str, item: usize| {
        let f = zip.by_name(&format!("{key}.npy")).unwrap();
        // The NPY 1.0 header is padded to 64 bytes; its length is in bytes 8..10.
        let size = f.size() as usize;
        drop(f);
        let mut f = zip.by_name(&format!("{key}.npy")).unwrap();
        let mut head = [0u8; 10];
        std::io::Read::read_exact(&mut f, &mut head).unwrap();
        let h = 10 + u16::from_le_bytes([head[8], head[9]]) as usize;
        (size - h) / item
    };
    // 250 rows in decisions of 10: 25 transitions, the rewards as 25 float32.
    assert_eq!(len(&mut zip, "rewards", 4), 25);
    assert_eq!(
        len(&mut zip, "observations", 4),
        25 * endonav::task::OBS_DIM
    );
    assert_eq!(len(&mut zip, "infos/applied_actions", 8), 25 * 3);
}
