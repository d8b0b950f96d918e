//! `endonav teleop`: the interactive panel (paper Section V-B).

use std::path::PathBuf;
use std::sync::Arc;

use endonav::Model;
use endonav::run::RunOptions;
use endonav::teleop::{Session, TeleopState};

use crate::cli::BadInput;
use crate::cli::run::{mesh_layer, resolve_spec_layers};
use endonav::spec::Layer;

/// Arguments of `endonav teleop`.
#[derive(Debug, clap::Args)]
pub struct TeleopArgs {
    /// The vessel: a mesh (STL, OBJ, VTP; start and target "auto") or a TOML file with an
    /// `[anatomy]` section.
    #[arg(long)]
    pub anatomy: Option<PathBuf>,
    /// A (partial) TOML spec laid over the defaults and the preset.
    #[arg(long)]
    pub spec: Option<PathBuf>,
    /// Scenario preset for the physics and the task (its controller is replaced by you).
    #[arg(long)]
    pub scenario: Option<String>,
    /// Time limit of an episode [s] (overrides task.duration; the default spec's 5 s is short
    /// for steering by hand).
    #[arg(long, default_value_t = 600.0)]
    pub duration: f64,
    /// Episode seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Append the extended columns to exported datasets.
    #[arg(long)]
    pub extended: bool,
    /// Folder that "Export" writes run folders into (teleop-001, teleop-002, …).
    #[arg(long, default_value = "teleop-runs")]
    pub out: PathBuf,
    /// Close the window after this many seconds (scripted screenshots, measurements).
    #[arg(long)]
    pub quit_after: Option<f64>,
}

/// The anatomy file as a spec layer: a TOML file with an `[anatomy]` section (its relative
/// paths relative to its folder), or a vessel mesh (STL, OBJ, VTP) with start and target
/// "auto", as `run --anatomy` takes it.
fn anatomy_layer(path: &std::path::Path) -> anyhow::Result<Layer> {
    let is_toml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if !is_toml {
        return Ok(mesh_layer(path, None));
    }
    Ok(Layer::file(path)?)
}

/// Opens the panel; returns when the window is closed.
pub fn run(args: TeleopArgs) -> anyhow::Result<()> {
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return Err(BadInput(format!(
            "--duration {}: must be a finite time > 0 s",
            args.duration
        ))
        .into());
    }
    // The anatomy goes first (as `run --anatomy`): a preset or the spec may still set the
    // start and target.
    let mut pre = Vec::new();
    if let Some(a) = &args.anatomy {
        pre.push(anatomy_layer(a)?);
    }
    let extra =
        vec![Layer::new("command-line option --duration").set("task.duration", args.duration)];
    let spec = resolve_spec_layers(pre, args.scenario.as_deref(), args.spec.as_deref(), extra)?;
    let model = Arc::new(Model::compile(&spec)?);
    let opts = RunOptions {
        scenario: args.scenario.clone(),
        seed: args.seed,
        extended: args.extended,
        ..RunOptions::default()
    };
    let session = Session::new(model.clone(), opts);
    let state = TeleopState::new(&model, args.out.clone());
    open(model, session, state, args.quit_after)
}

#[cfg(feature = "teleop")]
fn open(
    model: Arc<Model>,
    session: Session,
    state: TeleopState,
    quit_after: Option<f64>,
) -> anyhow::Result<()> {
    use endonav::teleop::{WindowOptions, run_window};
    let options = WindowOptions {
        quit_after: quit_after
            .filter(|s| s.is_finite() && *s > 0.0)
            .map(std::time::Duration::from_secs_f64),
    };
    let r = run_window(model, session, state, options).map_err(anyhow::Error::msg)?;
    // The performance line: the display rate, and whether the simulation kept real time.
    eprintln!(
        "teleop: {} frames ({:.1} fps); simulation {} steps, achieved RTF {:.3}, capacity {:.0} steps/s ({:.2}x real time)",
        r.frames,
        r.fps,
        r.steps,
        r.status.real_time_factor,
        r.status.capacity_steps_per_s,
        r.status.capacity_steps_per_s * 2e-4
    );
    Ok(())
}

#[cfg(not(feature = "teleop"))]
fn open(_: Arc<Model>, _: Session, _: TeleopState, _: Option<f64>) -> anyhow::Result<()> {
    anyhow::bail!(
        "this endonav was built without the `teleop` feature (cargo build --features teleop)"
    )
}
