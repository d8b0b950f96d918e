//! Runs a scenario for a fixed number of steps on the analytic cylinder or on a mesh, for
//! instruction counts (callgrind) and steps/s of the wall query in the full simulator.
//!
//! `cargo run --release --example mesh_steps -- SCENARIO STEPS [bare|csv] [MESH [UNITS [auto]]]`
//!
//! A mesh not in the paper's frame (any UNITS but m, or `auto`) starts and aims on its own
//! centerline (`task.start = task.target = "auto"`).
//!
//! Episodes restart (seed 0) when they end, as in `benches/steps.rs`. Under callgrind, the
//! instructions of one step are the difference between two runs of different `STEPS`
//! divided by the difference; or, exactly, with `--toggle-collect=mesh_steps::run` (only the
//! stepping loop is counted: divide by `STEPS`).

use std::time::Instant;

use endonav::control::Controller;
use endonav::run::{DatasetWriter, Observer};
use endonav::task::Scenario;
use endonav::{Simulation, Spec};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: mesh_steps SCENARIO STEPS [bare|csv] [MESH [UNITS [auto]]]";
    let name = args.first().ok_or(usage)?;
    let steps: u64 = args.get(1).ok_or(usage)?.parse()?;
    let csv = args.get(2).is_some_and(|m| m == "csv");
    let preset = Scenario::find(name).ok_or("unknown scenario")?;
    let mut layers = vec![("preset".to_string(), preset.toml.to_string())];
    if let Some(mesh) = args.get(3) {
        let units = args.get(4).map_or("m", String::as_str);
        let mut layer = format!("[anatomy]\nkind = \"mesh\"\nfile = {mesh:?}\nunits = {units:?}\n");
        if units != "m" || args.get(5).is_some_and(|a| a == "auto") {
            // A real mesh is not in the paper's frame: start and target on its centerline.
            layer += "[task]\nstart = \"auto\"\ntarget = \"auto\"\n";
            layers.insert(0, ("anatomy".to_string(), layer));
        } else {
            layers.push(("anatomy".to_string(), layer));
        }
    }
    let refs: Vec<(&str, &str)> = layers
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let spec = Spec::from_toml_layers(&refs)?;
    let t0 = Instant::now();
    let mut sim = Simulation::new(&spec)?;
    let setup = t0.elapsed().as_secs_f64();
    let mut controller = endonav::control::Scripted::from_spec(&spec.controller);
    let path = std::env::temp_dir().join(format!("mesh_steps_{}.csv", std::process::id()));
    let mut sink: Box<dyn Observer> = if csv {
        let f = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(&path)?);
        Box::new(DatasetWriter::new(f, false)?)
    } else {
        Box::new(())
    };
    let start = Instant::now();
    let (episodes, levels) = run(&mut sim, &mut controller, sink.as_mut(), steps)?;
    drop(sink);
    let wall = start.elapsed().as_secs_f64();
    let _ = std::fs::remove_file(&path);
    println!(
        "{name} {} {steps} steps in {episodes} episodes: {wall:.3} s, {:.0} steps/s, \
         cache levels (far, same/cell, candidates, bvh) {:?}; setup {setup:.3} s",
        if csv { "csv" } else { "bare" },
        steps as f64 / wall,
        levels
    );
    if let endonav::geometry::Anatomy::Mesh { mesh, .. } = &sim.model().anatomy() {
        println!(
            "{} triangles, {} clearance balls, cells (count, min height): {:?}",
            mesh.triangle_count(),
            mesh.clearance_balls(),
            mesh.cell_coverage()
        );
    }
    let d = sim.data();
    println!(
        "final t = {:.4} s, position {:?}, velocity {:?}",
        d.t, d.position, d.velocity
    );
    Ok(())
}

/// The stepping loop (a separate function for `callgrind --toggle-collect`): returns the
/// episodes run and the wall-cache level counts summed over them.
#[inline(never)]
fn run(
    sim: &mut Simulation,
    controller: &mut dyn Controller,
    sink: &mut dyn Observer,
    steps: u64,
) -> Result<(u64, [u64; 4]), Box<dyn std::error::Error>> {
    let mut obs = sim.reset(0);
    controller.reset(0);
    let mut episodes = 1;
    let mut levels = [0u64; 4];
    let mut add = |l: &[u64; 4]| levels.iter_mut().zip(l).for_each(|(a, b)| *a += b);
    for _ in 0..steps {
        let a = controller.act(&obs);
        sim.step(a)?;
        let out = sim.last_outcome();
        sink.step(sim, out)?;
        if out.terminated || out.truncated {
            add(&sim.data().wall_cache.levels);
            obs = sim.reset(0);
            controller.reset(0);
            episodes += 1;
        } else {
            obs = sim.observation();
        }
    }
    add(&sim.data().wall_cache.levels);
    Ok((episodes, levels))
}
