//! `endonav run`: one episode into an output folder.

use std::io::Write;
use std::path::{Path, PathBuf};

use std::sync::Arc;

use anyhow::Context;
use endonav::run::{RunOptions, Summary, write_run};
use endonav::spec::Layer;
use endonav::task::Scenario;
use endonav::{Model, Spec};

use crate::cli::BadInput;

/// Arguments of `endonav run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario preset (see `endonav scenarios`).
    #[arg(long)]
    pub scenario: Option<String>,
    /// A (partial) TOML spec laid over the defaults and the preset.
    #[arg(long)]
    pub spec: Option<PathBuf>,
    /// Time limit [s] (overrides task.duration).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// A vessel mesh (STL, OBJ, VTP) instead of the analytic tube; start and target default to
    /// the anatomy's ("auto") unless a preset or the spec sets them.
    #[arg(long)]
    pub anatomy: Option<PathBuf>,
    /// Units of the mesh coordinates: m, cm or mm.
    #[arg(long)]
    pub units: Option<String>,
    /// Controller kind (scripted, autopilot, noisy, random, replay); overrides controller.kind.
    #[arg(long)]
    pub controller: Option<String>,
    /// Episode seed (random starts/targets, noisy and random controllers).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Append the extended columns (forces, distances, flags) to dataset.csv.
    #[arg(long)]
    pub extended: bool,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Also draw the figures into OUT/figures (see `endonav plot`).
    #[arg(long)]
    pub plot: bool,
}

/// The plain run configuration (no clap types).
#[derive(Clone, Debug)]
pub struct RunConfig {
    /// The resolved spec.
    pub spec: Spec,
    /// Preset name.
    pub scenario: Option<String>,
    /// Seed.
    pub seed: u64,
    /// Extended columns.
    pub extended: bool,
    /// Output folder.
    pub out: PathBuf,
}

/// Defaults ← scenario preset ← spec file ← extra layers (e.g. from flags).
pub fn resolve_spec(
    scenario: Option<&str>,
    spec_file: Option<&Path>,
    extra: Vec<Layer>,
) -> anyhow::Result<Spec> {
    resolve_spec_layers(Vec::new(), scenario, spec_file, extra)
}

/// Defaults ← `pre` layers ← scenario preset ← spec file ← extra layers, through
/// [`Spec::resolve`].
pub fn resolve_spec_layers(
    pre: Vec<Layer>,
    scenario: Option<&str>,
    spec_file: Option<&Path>,
    extra: Vec<Layer>,
) -> anyhow::Result<Spec> {
    let mut layers = pre;
    if let Some(name) = scenario {
        let s = Scenario::find(name).ok_or_else(|| {
            let names: Vec<_> = endonav::task::SCENARIOS.iter().map(|s| s.name).collect();
            BadInput(format!(
                "unknown scenario `{name}` (known: {})",
                names.join(", ")
            ))
        })?;
        layers.push(s.layer());
    }
    if let Some(path) = spec_file {
        // Relative file paths in a spec file are relative to its folder.
        layers.push(Layer::file(path)?);
    }
    layers.extend(extra);
    Ok(Spec::resolve(&layers)?)
}

/// The layer of `--anatomy FILE` (and `--units`): a vessel mesh, with start and target
/// "auto" (a preset or the spec may still set them).
pub fn mesh_layer(file: &Path, units: Option<&str>) -> Layer {
    let mut layer = Layer::new("--anatomy")
        .set("anatomy.kind", "mesh")
        .set("anatomy.file", file.display().to_string());
    if let Some(u) = units {
        layer = layer.set("anatomy.units", u);
    }
    layer.set("task.start", "auto").set("task.target", "auto")
}

impl RunArgs {
    /// Resolves the arguments into a run configuration (validating the spec).
    pub fn config(&self) -> anyhow::Result<RunConfig> {
        let mut extra = Vec::new();
        if let Some(d) = self.duration {
            if !(d.is_finite() && d > 0.0) {
                return Err(
                    BadInput(format!("--duration {d}: must be a finite time > 0 s")).into(),
                );
            }
            extra.push(Layer::new("command-line option --duration").set("task.duration", d));
        }
        if let Some(kind) = &self.controller {
            extra.push(
                Layer::new("command-line option --controller")
                    .set("controller.kind", kind.as_str()),
            );
        }
        let mut pre = Vec::new();
        if let Some(file) = &self.anatomy {
            pre.push(mesh_layer(file, self.units.as_deref()));
        } else if self.units.is_some() {
            return Err(BadInput("--units needs --anatomy FILE".into()).into());
        }
        let spec = resolve_spec_layers(pre, self.scenario.as_deref(), self.spec.as_deref(), extra)?;
        Ok(RunConfig {
            spec,
            scenario: self.scenario.clone(),
            seed: self.seed,
            extended: self.extended,
            out: self.out.clone(),
        })
    }
}

/// Runs one episode as configured, writing the folder; prints the human summary.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let cfg = args.config()?;
    let summary = execute(&cfg)?;
    print_summary(&cfg, &summary);
    if args.plot {
        let out = endonav::plot::default_out(&cfg.out);
        let files =
            endonav::plot::render_run(&cfg.out, &out).map_err(crate::cli::plot::into_anyhow)?;
        println!("  drew {} figures into {}", files.len(), out.display());
    }
    Ok(())
}

/// Compiles, runs and writes `dataset.csv`, `spec.toml`, `summary.json` (each atomically).
pub fn execute(cfg: &RunConfig) -> anyhow::Result<Summary> {
    let model = Arc::new(Model::compile(&cfg.spec)?);
    let mut controller = endonav::control::build(&cfg.spec.controller, &model)?;
    if cfg.out.exists() && !cfg.out.is_dir() {
        return Err(BadInput(format!(
            "--out {}: exists and is not a folder",
            cfg.out.display()
        ))
        .into());
    }
    std::fs::create_dir_all(&cfg.out)
        .map_err(|e| BadInput(format!("cannot create --out {}: {e}", cfg.out.display())))?;
    let opts = RunOptions {
        scenario: cfg.scenario.clone(),
        seed: cfg.seed,
        extended: cfg.extended,
        ..RunOptions::default()
    };
    write_run(model, controller.as_mut(), &opts, &cfg.out, &mut ()).with_context(|| {
        format!(
            "the run into {} failed; no dataset was written",
            cfg.out.display()
        )
    })
}

fn print_summary(cfg: &RunConfig, s: &Summary) {
    // A closed stdout (e.g. `| head`) must not turn into a panic.
    let mut out = std::io::stdout().lock();
    let p = s.final_position;
    let outcome = if s.reached_target {
        format!(
            "reached the target at t = {:.4} s",
            s.time_to_target_s.unwrap_or(f64::NAN)
        )
    } else if s.exited {
        "left the vessel (truncated)".to_string()
    } else {
        "time limit (truncated)".to_string()
    };
    let _ = writeln!(
        out,
        "{}: {} steps, {:.3} s simulated, {outcome}",
        cfg.scenario.as_deref().unwrap_or("run"),
        s.steps,
        s.sim_time_s
    );
    let _ = writeln!(
        out,
        "  final position ({:.5}, {:.5}, {:.5}) m, {:.4} m from the target",
        p[0], p[1], p[2], s.final_d_target_m
    );
    let _ = writeln!(
        out,
        "  contact on {} steps, max contact force {:.3e} N, total reward {:.3}",
        s.contact_steps, s.max_contact_force_n, s.total_reward
    );
    let _ = writeln!(
        out,
        "  {:.0} steps/s ({:.0}x real time); wrote {}",
        s.steps_per_second,
        s.real_time_factor,
        cfg.out.join("dataset.csv").display()
    );
}
