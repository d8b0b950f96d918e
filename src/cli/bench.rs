//! `endonav bench`: steps/s and real-time factor per scenario, with and without writing.

use std::time::Instant;

use endonav::Simulation;
use endonav::run::{DatasetWriter, Observer, run_episode};
use endonav::spec::Layer;
use endonav::task::SCENARIOS;

use crate::cli::exit::BadInput;
use crate::cli::run::{mesh_layer, resolve_spec};

/// Arguments of `endonav bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Only this scenario.
    #[arg(long)]
    pub scenario: Option<String>,
    /// Minimum wall time per measurement [s].
    #[arg(long, default_value_t = 1.0)]
    pub seconds: f64,
    /// Also measure every scenario with `[physics] model = "near_wall"` (a second line,
    /// `NAME/near_wall`), in the same run.
    #[arg(long)]
    pub near_wall: bool,
    /// Instead: a step of the coil modes (`currents`, `field`) against the paper's gradient
    /// step, on one 15 cm vessel in the six-coil workspace (docs/coils.md).
    #[arg(long)]
    pub coils: bool,
    /// Also run the scenarios in this vessel mesh (start and target "auto"), beside the same
    /// scenarios in the analytic tube, without output.
    #[arg(long, value_name = "FILE")]
    pub anatomy: Option<std::path::PathBuf>,
    /// Length unit of the --anatomy file: m, cm or mm.
    #[arg(long)]
    pub units: Option<String>,
    /// Red-cell obstacles in both vessels (`[obstacles] count`).
    #[arg(long, value_name = "N")]
    pub obstacles: Option<u64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Prints one line per scenario and mode.
pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    if args.coils {
        return crate::cli::bench_coils::run(args.seconds);
    }
    if args.units.is_some() && args.anatomy.is_none() {
        return Err(BadInput("--units needs --anatomy FILE".into()).into());
    }
    if let Some(name) = &args.scenario
        && !SCENARIOS.iter().any(|s| s.name == name)
    {
        let names: Vec<_> = SCENARIOS.iter().map(|s| s.name).collect();
        return Err(BadInput(format!(
            "unknown scenario `{name}` (known: {})",
            names.join(", ")
        ))
        .into());
    }
    let extra = || {
        args.obstacles
            .map(|n| Layer::new("--obstacles").set("obstacles.count", n as i64))
            .into_iter()
            .collect::<Vec<_>>()
    };
    if let Some(file) = &args.anatomy {
        return anatomy_bench(&args, file, extra);
    }
    let dir = tempfile_dir()?;
    if !args.json {
        println!(
            "{:<21} {:>14} {:>12} {:>16} {:>12}",
            "scenario", "steps/s", "x real time", "steps/s (+csv)", "x real time"
        );
    }
    let models: &[&str] = if args.near_wall {
        &["paper", "near_wall"]
    } else {
        &["paper"]
    };
    let mut rows = Vec::new();
    for (s, model) in SCENARIOS
        .iter()
        .flat_map(|s| models.iter().map(move |m| (s, *m)))
    {
        if args.scenario.as_deref().is_some_and(|n| n != s.name) {
            continue;
        }
        let mut layers = extra();
        if model != "paper" {
            layers.push(Layer::new("--near-wall").set("physics.model", model));
        }
        let spec = resolve_spec(Some(s.name), None, layers)?;
        let name = if model == "paper" {
            s.name.to_string()
        } else {
            format!("{}/{model}", s.name)
        };
        let mut sim = Simulation::new(&spec)?;
        let dt = sim.model().dt();
        let (bare, _) = measure(&mut sim, &spec, args.seconds, || Ok(Box::new(())))?;
        // A new file per episode, as `run` and `batch` write them (re-truncating one file
        // would time the file system freeing its blocks instead); removed after each scenario.
        let scenario_dir = dir.join(s.name);
        std::fs::create_dir_all(&scenario_dir)?;
        let mut episode = 0u64;
        let (written, _) = measure(&mut sim, &spec, args.seconds, || {
            episode += 1;
            let path = scenario_dir.join(format!("{episode}.csv"));
            let f = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(&path)?);
            Ok(Box::new(DatasetWriter::new(f, false)?))
        })?;
        let _ = std::fs::remove_dir_all(&scenario_dir);
        if args.json {
            rows.push(serde_json::json!({
                "name": name,
                "steps_per_second": bare,
                "steps_per_second_csv": written,
                "real_time_factor": bare * dt,
            }));
        } else {
            println!(
                "{:<21} {:>14.0} {:>12.0} {:>16.0} {:>12.0}",
                name,
                bare,
                bare * dt,
                written,
                written * dt
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "scenarios": rows }))?
        );
    }
    Ok(())
}

/// `bench --anatomy FILE`: steps/s without output of each scenario in the mesh (start and
/// target "auto") and, in the same run, in the analytic tube.
fn anatomy_bench(
    args: &BenchArgs,
    file: &std::path::Path,
    extra: impl Fn() -> Vec<Layer>,
) -> anyhow::Result<()> {
    let mut rows = Vec::new();
    for s in SCENARIOS {
        if args.scenario.as_deref().is_some_and(|n| n != s.name) {
            continue;
        }
        let mut layers = vec![mesh_layer(file, args.units.as_deref())];
        layers.extend(extra());
        let mesh_spec = resolve_spec(Some(s.name), None, layers)?;
        let tube_spec = resolve_spec(Some(s.name), None, extra())?;
        let mut mesh = Simulation::new(&mesh_spec)?;
        let mut tube = Simulation::new(&tube_spec)?;
        let dt = mesh.model().dt();
        let (m, m_sub) = measure(&mut mesh, &mesh_spec, args.seconds, || Ok(Box::new(())))?;
        let (t, t_sub) = measure(&mut tube, &tube_spec, args.seconds, || Ok(Box::new(())))?;
        if args.json {
            rows.push(serde_json::json!({
                "name": s.name,
                "anatomy_steps_per_second": m,
                "tube_steps_per_second": t,
                "anatomy_substeps_per_step": m_sub,
                "tube_substeps_per_step": t_sub,
            }));
        } else {
            // The header with the first row: a file that fails to load prints nothing.
            if rows.is_empty() {
                println!(
                    "{:<11} {:>16} {:>16} {:>12} {:>14} {:>14}",
                    "scenario",
                    "mesh steps/s",
                    "tube steps/s",
                    "tube/mesh",
                    "mesh x real",
                    "sub-steps m/t"
                );
                rows.push(serde_json::Value::Null);
            }
            println!(
                "{:<11} {:>16.0} {:>16.0} {:>12.2} {:>14.1} {:>14}",
                s.name,
                m,
                t,
                t / m,
                m * dt,
                format!("{m_sub:.2}/{t_sub:.2}")
            );
        }
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "scenarios": rows }))?
        );
    }
    Ok(())
}

/// Steps/s of back-to-back episodes (each observed by a new `sink`) for at least `seconds`,
/// and the mean number of integrator sub-steps per step over them.
fn measure(
    sim: &mut Simulation,
    spec: &endonav::Spec,
    seconds: f64,
    mut sink: impl FnMut() -> anyhow::Result<Box<dyn Observer>>,
) -> anyhow::Result<(f64, f64)> {
    let start = Instant::now();
    let (mut steps, mut substeps) = (0u64, 0u64);
    let mut seed = 0;
    while start.elapsed().as_secs_f64() < seconds {
        let mut controller = endonav::control::Scripted::from_spec(&spec.controller);
        let mut s = sink()?;
        let r = run_episode(sim, &mut controller, seed, s.as_mut())?;
        steps += r.steps;
        substeps += sim.data().total_substeps;
        seed += 1;
    }
    let rate = steps as f64 / start.elapsed().as_secs_f64();
    Ok((rate, substeps as f64 / steps.max(1) as f64))
}

fn tempfile_dir() -> anyhow::Result<std::path::PathBuf> {
    let dir = std::env::temp_dir().join(format!("endonav-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}
