//! Red-blood-cell obstacles (issue 5): lumen, advection, robot contact, determinism.

use std::sync::Arc;

use endonav::flow::FlowField;
use endonav::geometry::centerline::{Branch, CenterlineGraph};
use endonav::math::Vec3;
use endonav::obstacles::{LumenCheck, ObstacleModel, ObstacleWall, ObstacleWorld};
use endonav::run::{DatasetWriter, EXTENDED_COLUMNS, PAPER_COLUMNS};
use endonav::{Simulation, Spec};

use crate::common::spec;

/// Plug flow of speed `v` along the local centerline tangent (follows bends and branches).
struct AlongCenterline {
    graph: CenterlineGraph,
    v: f64,
}

impl FlowField for AlongCenterline {
    fn velocity(&self, p: &Vec3, _t: f64) -> Vec3 {
        self.graph
            .project(p)
            .map(|pr| pr.tangent * self.v)
            .unwrap_or_else(Vec3::zeros)
    }
}

/// A quarter-circle bend of centreline radius 5 mm, lumen radius 1 mm, in the xy-plane.
fn bend() -> CenterlineGraph {
    let n = 40;
    let pts: Vec<Vec3> = (0..=n)
        .map(|i| {
            let a = std::f64::consts::FRAC_PI_2 * i as f64 / n as f64;
            Vec3::new(5e-3 * a.sin(), 5e-3 * (1.0 - a.cos()), 0.0)
        })
        .collect();
    let r = vec![1e-3; pts.len()];
    CenterlineGraph {
        branches: vec![Branch::new(pts, r)],
    }
}

/// A Y: a 10 mm parent along +x, two 10 mm daughters at ±30°, lumen radius 1 mm.
fn bifurcation() -> CenterlineGraph {
    let j = Vec3::new(0.01, 0.0, 0.0);
    let mut parent = Branch::new(vec![Vec3::zeros(), j], vec![1e-3, 1e-3]);
    parent.children = vec![1, 2];
    let mut kids = Vec::new();
    for s in [1.0, -1.0] {
        let d = Vec3::new(30f64.to_radians().cos(), s * 30f64.to_radians().sin(), 0.0);
        let pts: Vec<Vec3> = (0..=10).map(|i| j + d * (1e-3 * i as f64)).collect();
        let mut b = Branch::new(pts, vec![1e-3; 11]);
        b.parent = Some(0);
        kids.push(b);
    }
    let mut branches = vec![parent];
    branches.extend(kids);
    CenterlineGraph { branches }
}

/// A world of `count` cells over the whole vessel, the robot parked far away.
fn world(graph: &CenterlineGraph, count: u64, v: f64) -> (ObstacleWorld, AlongCenterline) {
    let s = spec(&format!(
        "[obstacles]\ncount = {count}\nwindow = 0.0\nscale = 4.0\n[flow]\nv_pulse = 0.0\n"
    ));
    let wall = ObstacleWall::tube(graph.clone(), 16);
    let model = Arc::new(ObstacleModel::compile_with_wall(&s, wall, 1e-3).expect("model"));
    let flow = AlongCenterline {
        graph: graph.clone(),
        v,
    };
    let far = Vec3::new(1.0, 1.0, 1.0);
    (ObstacleWorld::new(model, 7, &flow, 0.0, &far), flow)
}

/// Runs `steps` rapier steps and asserts that every centre stays in the lumen after each.
fn stays_in_lumen(graph: CenterlineGraph, name: &str) {
    let (mut w, flow) = world(&graph, 150, 0.05);
    let far = Vec3::new(1.0, 1.0, 1.0);
    let h = w.model().rapier_dt;
    // 3000 steps of 1 ms at 5 cm/s = 15 cm of travel: every cell crosses the 1–2 cm vessel
    // and is recycled several times.
    for k in 1..=3000 {
        w.step(&flow, k as f64 * h, &far, &Vec3::zeros());
        for s in w.states() {
            let c = w.model().wall.check(&s.position, 0.0);
            assert!(
                matches!(c, LumenCheck::Inside(_)),
                "{name}: body {} at {:?} is {c:?} after step {k}",
                s.id,
                s.position
            );
        }
    }
    let c = w.counters();
    eprintln!("{name}: {c:?}");
    // Each cell crosses the vessel several times: recycling must have happened.
    assert!(c.recycled > 150, "{name}: {c:?}");
    // Corrections are the exception (seams at junctions), not the rule.
    assert!(c.corrections < c.recycled, "{name}: {c:?}");
}

#[test]
fn obstacles_stay_in_the_lumen_of_a_bend() {
    stays_in_lumen(bend(), "bend");
}

#[test]
fn obstacles_stay_in_the_lumen_of_a_bifurcation() {
    stays_in_lumen(bifurcation(), "bifurcation");
}

#[test]
fn mean_speed_matches_the_local_flow_in_a_bend() {
    // The cell relaxation time (≈ 10 µs at scale 4, docs/obstacles.md) is below rapier's
    // 1 ms step, so each free cell moves at the flow velocity; wall and cell contacts only
    // deflect a few. Tolerance: the mean speed within 5 % of the flow's.
    let (mut w, flow) = world(&bend(), 100, 0.05);
    let far = Vec3::new(1.0, 1.0, 1.0);
    let h = w.model().rapier_dt;
    let (mut sum_v, mut sum_u) = (0.0, 0.0);
    for k in 1..=300 {
        w.step(&flow, k as f64 * h, &far, &Vec3::zeros());
        for s in w.states() {
            let u = flow.velocity(&s.position, 0.0);
            sum_v += s.velocity.dot(&u.normalize());
            sum_u += u.norm();
        }
    }
    let ratio = sum_v / sum_u;
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "mean speed / flow speed = {ratio}"
    );
}

/// The robot held still (every force but contact off) in a dense stream of scale-10 cells.
fn held_robot() -> Spec {
    spec(
        "[forces]\nmagnetic = false\ndrag = false\nweight = false\nelectrostatic = false\n\
         [flow]\nv_pulse = 0.0\n[task]\nduration = 0.1\n\
         [obstacles]\ncount = 400\nscale = 10.0\nwindow = 0.006\nseed = 3\n",
    )
}

#[test]
fn a_held_robot_is_pushed_downstream_and_the_cells_slowed() {
    let mut sim = Simulation::new(&held_robot()).expect("compiles");
    let u = 0.1; // flow.v_mean (Table I), along +x.
    let x0 = sim.data().position.x;
    let mut slowed = 0;
    let mut touching_total = 0;
    while !sim.done() {
        let out = sim.step(Vec3::zeros()).expect("step");
        // Every body touching the robot must be held back (slower than the flow along x).
        let p = out.position;
        for o in sim.obstacles() {
            if (o.position - p).norm() < sim.model().radius() + o.radius {
                touching_total += 1;
                if o.velocity.x < u - 1e-9 {
                    slowed += 1;
                }
            }
        }
    }
    let d = sim.data();
    eprintln!(
        "obstacle contact steps {}, touching samples {touching_total}, slowed {slowed}, \
         robot dx {} m, vx {} m/s",
        d.obstacle_contact_steps,
        d.position.x - x0,
        d.velocity.x
    );
    assert!(
        d.obstacle_contact_steps > 10,
        "{}",
        d.obstacle_contact_steps
    );
    // Momentum exchange: the robot (at rest, no other force along x) gains +x momentum…
    assert!(d.position.x > x0 && d.velocity.x > 0.0);
    // …and the cells that touch it move slower than the flow.
    assert!(touching_total > 0 && slowed * 10 >= touching_total * 9);
}

fn dataset(s: &Spec) -> (Vec<u8>, Vec<Vec3>) {
    let mut sim = Simulation::new(s).expect("compiles");
    let mut w = DatasetWriter::with_obstacles(Vec::new(), true, s.obstacles.enabled()).unwrap();
    while !sim.done() {
        let out = sim.step(Vec3::new(-0.3, 0.0, 0.0)).expect("step");
        w.record(out).unwrap();
    }
    let pos = sim.obstacles().iter().map(|o| o.position).collect();
    (w.into_inner().unwrap(), pos)
}

#[test]
fn same_spec_and_seed_give_identical_obstacles_and_dataset() {
    let s =
        spec("[task]\nduration = 0.05\n[obstacles]\ncount = 200\nscale = 10.0\nwindow = 0.006\n");
    let (a, pa) = dataset(&s);
    let (b, pb) = dataset(&s);
    assert!(a == b, "datasets differ");
    assert_eq!(pa, pb);
    let header =
        String::from_utf8_lossy(&a[..a.iter().position(|&c| c == b'\n').unwrap()]).to_string();
    assert!(
        header.ends_with(",f_obstacle_n,nearest_obstacle_m"),
        "{header}"
    );
}

#[test]
fn zero_obstacles_reproduce_the_obstacle_free_run_byte_for_byte() {
    // Every obstacle key but the count changed: with count = 0 nothing of them may leak
    // into the run (same bytes as the default spec, and the header is the pre-obstacle one).
    let base = spec("[task]\nduration = 0.05\n");
    let zero = spec(
        "[task]\nduration = 0.05\n[obstacles]\ncount = 0\nscale = 10.0\nseed = 9\nwindow = 0.001\n\
         [reward]\nobstacle_contact = 1e6\n",
    );
    let (a, _) = dataset(&base);
    let (b, pos) = dataset(&zero);
    assert!(a == b, "datasets differ");
    assert!(pos.is_empty());
    let header = format!("{PAPER_COLUMNS},{EXTENDED_COLUMNS}\n");
    assert!(a.starts_with(header.as_bytes()));
}

#[test]
fn a_run_folder_gets_obstacles_csv_with_every_body_in_the_lumen() {
    use endonav::Model;
    use endonav::run::{RunOptions, write_run};
    let dir = tempfile::tempdir().unwrap();
    // 0.02 s at dt = 0.2 ms = 100 steps; rows at t = 0 and every 10th step: 11 instants.
    let s = spec("[task]\nduration = 0.02\n[obstacles]\ncount = 50\ncsv_every = 10\n");
    let model = Arc::new(Model::compile(&s).unwrap());
    let mut c = endonav::control::build(&s.controller, &model).unwrap();
    let summary = write_run(
        model,
        c.as_mut(),
        &RunOptions::default(),
        dir.path(),
        &mut (),
    )
    .unwrap();
    let text = std::fs::read_to_string(dir.path().join("obstacles.csv")).expect("obstacles.csv");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,id,x,y,z,radius"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let instants = 1 + summary.steps / 10;
    assert_eq!(summary.steps, 100);
    assert_eq!(rows.len() as u64, instants * 50);
    // No temporary file left behind.
    assert!(!dir.path().join(".obstacles.csv.tmp").exists());
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[1] as usize, k % 50, "ids in order at each instant");
        assert_eq!(r[0], (k / 50) as f64 * 10.0 * 2e-4, "t of row {k}");
        // The paper's cylinder (Table I): axis y = 0, z = 1.5 mm, radius 1.5 mm, x in [0, 0.5].
        let rho = (r[3] * r[3] + (r[4] - 1.5e-3).powi(2)).sqrt();
        assert!(
            rho < 1.5e-3 && (0.0..=0.5).contains(&r[2]),
            "row {k}: {r:?}"
        );
    }
    // Without csv_every nothing is written.
    let dir2 = tempfile::tempdir().unwrap();
    let s2 = spec("[task]\nduration = 0.02\n[obstacles]\ncount = 50\n");
    let model2 = Arc::new(Model::compile(&s2).unwrap());
    let mut c2 = endonav::control::build(&s2.controller, &model2).unwrap();
    write_run(
        model2,
        c2.as_mut(),
        &RunOptions::default(),
        dir2.path(),
        &mut (),
    )
    .unwrap();
    assert!(!dir2.path().join("obstacles.csv").exists());
}
