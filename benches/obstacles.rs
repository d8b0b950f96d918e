//! Steps/s with 0, 100 and 1 000 obstacles in the paper's cylinder and in the shipped
//! bifurcation (`meshes/bifurcation.stl`), the robot held near its start against the flow by
//! a proportional gradient (`hold`), default obstacle settings (docs/obstacles.md,
//! "Performance").
//!
//! `cargo bench --bench obstacles`. Target: ≥ 50× real time with 100 obstacles, i.e.
//! ≥ 250 000 logged steps/s at dt = 0.2 ms.
//!
//! Driver mode (one case, a fixed number of steps, no criterion; for callgrind):
//! `ENDONAV_OBSTACLES_DRIVER=bifurcation:100:20000 target/release/deps/obstacles-<hash>`
//! prints the steps/s and the rapier steps taken.
//! `ENDONAV_OBSTACLES_DRIVER=teleop:bifurcation:100:RTF:SECONDS` runs the panel's simulation
//! thread (`teleop::Runner`, no window) paced at real-time factor RTF for SECONDS and prints
//! its achieved real-time factor and stepping capacity.

use std::time::Instant;

use criterion::{Criterion, Throughput};
use endonav::math::Vec3;
use endonav::{Simulation, Spec};

const STEPS: u64 = 5_000;

/// The spec of one case: `anatomy` is `cylinder` or `bifurcation`.
fn spec(anatomy: &str, count: u64) -> Spec {
    let mut toml = format!("[obstacles]\ncount = {count}\n");
    if anatomy == "bifurcation" {
        let file = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/bifurcation.stl");
        // Target in the +y daughter (the default one is 0.45 m down the paper's cylinder).
        toml.push_str(&format!(
            "[anatomy]\nkind = \"mesh\"\nfile = {file:?}\n[task]\ntarget = [0.017, 0.0034, 0.0015]\n"
        ));
    }
    Spec::from_toml_layers(&[("bench", &toml)]).expect("spec")
}

/// A proportional hold of the robot at `x0` \[m\] against the flow: −0.1 T/m roughly
/// balances the drag of the mean flow (0.1 m/s), 200 T/m² pulls it back.
fn hold(x: &Vec3, x0: &Vec3) -> Vec3 {
    Vec3::new(-0.1 - 200.0 * (x.x - x0.x), 0.0, 0.0)
}

/// `steps` logged steps, resetting when an episode ends; returns the number of resets.
fn run(sim: &mut Simulation, steps: u64) -> u64 {
    let x0 = sim.reset(0).position;
    let mut x = x0;
    let mut resets = 0;
    for _ in 0..steps {
        let out = sim.step(hold(&x, &x0)).expect("bench step");
        x = out.position;
        if out.terminated || out.truncated {
            sim.reset(0);
            resets += 1;
        }
    }
    resets
}

/// The teleop simulation thread on one case, paced at `rtf` for `secs` of wall time.
fn teleop(anatomy: &str, count: u64, rtf: f64, secs: f64) {
    use endonav::Model;
    use endonav::run::RunOptions;
    use endonav::teleop::{Controls, Runner, Session};
    use std::sync::Arc;
    use std::time::Duration;
    let model = Arc::new(Model::compile(&spec(anatomy, count)).expect("compiles"));
    let session = Session::new(model, RunOptions::default());
    let x0 = session.sim().data().position;
    let mut controls = Controls {
        command: hold(&x0, &x0),
        paused: false,
        real_time_factor: rtf,
    };
    let runner = Runner::spawn(session, controls).expect("thread starts");
    let t0 = Instant::now();
    let mut last = None;
    while t0.elapsed().as_secs_f64() < secs {
        // The window's frame: read the status, send the held gradient (a user holding the
        // robot against the flow, as `hold` does).
        std::thread::sleep(Duration::from_millis(16));
        let status = runner.receive().1;
        // A gentler gain than `hold`'s: the loop closes only once per 16 ms frame.
        controls.command = Vec3::new(-0.1 - 10.0 * (status.position.x - x0.x), 0.0, 0.0);
        runner.send(controls, Vec::new());
        if status.done || status.error.is_some() {
            println!(
                "episode ended early: done {} error {:?}",
                status.done, status.error
            );
            last = Some(status);
            break;
        }
        last = Some(status);
    }
    let wall = t0.elapsed().as_secs_f64();
    if let Some(s) = last {
        println!(
            "teleop {anatomy}/{count} at RTF {rtf}: {} steps, t = {:.3} s in {wall:.2} s wall; \
             achieved RTF (last second) {:.3}, capacity {:.0} steps/s = RTF {:.1}",
            s.steps,
            s.t,
            s.real_time_factor,
            s.capacity_steps_per_s,
            s.capacity_steps_per_s * 2e-4
        );
    }
    if let Some(session) = runner.stop() {
        let d = session.sim().data();
        println!(
            "RK4 sub-steps per step {:.1}, robot displacement {:?} m",
            d.total_substeps as f64 / d.step.max(1) as f64,
            (d.position - x0).as_slice()
        );
    }
}

fn driver(arg: &str) {
    if let Some(rest) = arg.strip_prefix("teleop:") {
        let v: Vec<&str> = rest.split(':').collect();
        let num = |k: usize, d: f64| v.get(k).and_then(|s| s.parse().ok()).unwrap_or(d);
        teleop(
            v.first().copied().unwrap_or("bifurcation"),
            num(1, 100.0) as u64,
            num(2, 1.0),
            num(3, 5.0),
        );
        return;
    }
    let mut it = arg.split(':');
    let anatomy = it.next().unwrap_or("cylinder");
    let count: u64 = it.next().and_then(|s| s.parse().ok()).unwrap_or(100);
    let steps: u64 = it.next().and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let mut sim = Simulation::new(&spec(anatomy, count)).expect("compiles");
    sim.reset(0);
    let t0 = Instant::now();
    let resets = run(&mut sim, steps);
    let secs = t0.elapsed().as_secs_f64();
    let dx = sim.data().position - sim.data().start;
    println!("robot displacement from the start {:?} m", dx.as_slice());
    let c = sim.obstacle_world().map(|w| w.counters());
    println!(
        "RK4 sub-steps per step {:.1}",
        sim.data().total_substeps as f64 / sim.data().step.max(1) as f64
    );
    println!(
        "{anatomy}/{count}: {steps} steps in {secs:.3} s = {:.0} steps/s; {resets} resets; last episode {c:?}",
        steps as f64 / secs
    );
}

fn main() {
    if let Ok(arg) = std::env::var("ENDONAV_OBSTACLES_DRIVER") {
        driver(&arg);
        return;
    }
    let mut cr = Criterion::default().configure_from_args();
    let mut g = cr.benchmark_group("obstacles");
    g.throughput(Throughput::Elements(STEPS));
    g.sample_size(10);
    for anatomy in ["cylinder", "bifurcation"] {
        for count in [0u64, 100, 1000] {
            let mut sim = Simulation::new(&spec(anatomy, count)).expect("compiles");
            g.bench_function(format!("{anatomy}/{count}"), |b| {
                b.iter(|| run(&mut sim, STEPS))
            });
        }
    }
    g.finish();
    cr.final_summary();
}
