//! `dataset.csv` files → D4RL arrays (`observations`, `actions`, `rewards`, `terminals`,
//! `timeouts`, `next_observations`, `infos/*`) in one `.npz`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::export::npy;
use crate::export::{ExportError, NpzWriter};
use crate::geometry::{Wall, WallCache};
use crate::math::Vec3;
use crate::model::Model;
use crate::run::Summary;
use crate::sim::Simulation;
use crate::spec::Spec;
use crate::task::{OBS_DIM, OBSERVATION_NAMES, OBSERVATION_SCALE, Observation};

/// What was exported.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ExportSummary {
    /// Episodes.
    pub episodes: usize,
    /// Transitions (rows).
    pub transitions: usize,
}

/// The first 11 columns of `dataset.csv` and the reward, by position (the paper's order).
const COLUMNS: [&str; 12] = [
    "t", "x", "y", "z", "v_x", "v_y", "v_z", "v_fluid", "grad_bx", "grad_by", "grad_bz", "reward",
];

/// The element type of `observations` and `next_observations`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ObsDtype {
    /// float32 (the default: what learners take).
    #[default]
    F32,
    /// float64: the environment's values exactly (`VesselNavEnv(dtype=numpy.float64)`).
    F64,
}

impl std::str::FromStr for ObsDtype {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "float32" => Ok(Self::F32),
            "float64" => Ok(Self::F64),
            other => Err(format!("dtype `{other}`: expected float32 or float64")),
        }
    }
}

#[derive(Default)]
struct Arrays {
    observations: Vec<f64>,
    next_observations: Vec<f64>,
    actions: Vec<f32>,
    /// The applied gradients exactly \[T/m\] (`infos/applied_actions`).
    applied_actions: Vec<f64>,
    rewards: Vec<f32>,
    terminals: Vec<bool>,
    timeouts: Vec<bool>,
    t: Vec<f64>,
    step: Vec<i64>,
    episode_id: Vec<i64>,
    seed: Vec<i64>,
    exited: Vec<bool>,
    /// Index into `specs` of each transition's episode.
    spec_index: Vec<i64>,
    /// The distinct `spec.toml` texts, in order of first appearance.
    specs: Vec<String>,
}

/// Exports the run folders `episodes` (`(episode id, folder)`, each with `summary.json`,
/// `dataset.csv` and `spec.toml`, in order: a run folder alone, or a batch's done episodes,
/// `crate::batch::episode_folders`) to `out` (atomically).
///
/// Transition k of an episode is (state before step k, applied gradient of step k, reward of
/// step k, state after step k): `observations[k]` is built from row k−1 (row −1: the state
/// after `reset(seed)`), `next_observations[k]` from row k, so at a time-out the next
/// observation is the true last state. `terminals` is set on the last transition of an episode
/// that reached the target, `timeouts` on the last of one that was truncated (time limit or
/// left the vessel); never both. With `task.control_dt` set, a transition is a decision: its
/// `control_dt / dt` rows (fewer for the last), the action of its first, the sum of their
/// rewards, the observation before the first and after the last. `infos/applied_actions`
/// keeps the actions in f64, `infos/spec_index` indexes `specs`, the distinct `spec.toml`
/// texts.
pub fn export_npz(episodes: &[(i64, PathBuf)], out: &Path) -> Result<ExportSummary, ExportError> {
    export_npz_as(episodes, out, ObsDtype::F32)
}

/// [`export_npz`] with the observations in `dtype`.
pub fn export_npz_as(
    episodes: &[(i64, PathBuf)],
    out: &Path,
    dtype: ObsDtype,
) -> Result<ExportSummary, ExportError> {
    let mut a = Arrays::default();
    let mut models: HashMap<String, Arc<Model>> = HashMap::new();
    for (id, dir) in episodes {
        add_episode(&mut a, *id, dir, &mut models)?;
    }
    let n = a.rewards.len();
    let mut w = NpzWriter::create(out)?;
    let obs = |v: &[f64]| match dtype {
        ObsDtype::F32 => {
            let v: Vec<f32> = v.iter().map(|&x| x as f32).collect();
            npy::f32_array(&[n, OBS_DIM], &v)
        }
        ObsDtype::F64 => npy::f64_matrix(&[n, OBS_DIM], v),
    };
    w.add("observations", &obs(&a.observations))?;
    w.add("actions", &npy::f32_array(&[n, 3], &a.actions))?;
    w.add("rewards", &npy::f32_array(&[n], &a.rewards))?;
    w.add("terminals", &npy::bool_array(&a.terminals))?;
    w.add("timeouts", &npy::bool_array(&a.timeouts))?;
    w.add("next_observations", &obs(&a.next_observations))?;
    w.add(
        "infos/applied_actions",
        &npy::f64_matrix(&[n, 3], &a.applied_actions),
    )?;
    w.add("infos/t", &npy::f64_array(&a.t))?;
    w.add("infos/step", &npy::i64_array(&a.step))?;
    w.add("infos/episode_id", &npy::i64_array(&a.episode_id))?;
    w.add("infos/seed", &npy::i64_array(&a.seed))?;
    w.add("infos/exited", &npy::bool_array(&a.exited))?;
    w.add(
        "infos/observation_names",
        &npy::str_array(&OBSERVATION_NAMES),
    )?;
    w.add("infos/spec_index", &npy::i64_array(&a.spec_index))?;
    let specs: Vec<&str> = a.specs.iter().map(String::as_str).collect();
    w.add("specs", &npy::str_array(&specs))?;
    w.add(
        "infos/observation_scale",
        &npy::f64_array(&OBSERVATION_SCALE),
    )?;
    w.commit()?;
    Ok(ExportSummary {
        episodes: episodes.len(),
        transitions: n,
    })
}

/// The observation of a `dataset.csv` row's state: time `t` \[s\], position `p` \[m\],
/// velocity `v` \[m/s\], fluid speed `v_fluid` \[m/s\], the gradient applied through the step
/// `g` \[T/m\], with the episode's `target` \[m\]; the gap from an exact wall query.
fn row_observation(
    model: &Model,
    t: f64,
    p: &Vec3,
    v: &Vec3,
    v_fluid: f64,
    g: &Vec3,
    target: &Vec3,
) -> [f64; OBS_DIM] {
    let wall = model.anatomy().query(p, &mut WallCache::default());
    Observation {
        t,
        position: *p,
        velocity: *v,
        // |(s, 0, 0)| = |s| exactly (√(s²) rounds back to |s|).
        fluid_velocity: Vec3::new(v_fluid, 0.0, 0.0),
        gradient: *g,
        target: *target,
        d_target: (target - p).norm(),
        gap: wall.gap(model.radius()),
        wall_normal: wall.normal,
        ..Observation::default()
    }
    .vector(model.anatomy())
}

fn add_episode(
    a: &mut Arrays,
    id: i64,
    dir: &Path,
    models: &mut HashMap<String, Arc<Model>>,
) -> Result<(), ExportError> {
    let read = |name: &str| {
        let p = dir.join(name);
        std::fs::read_to_string(&p).map_err(|source| ExportError::Io { path: p, source })
    };
    let summary_path = dir.join("summary.json");
    let summary: Summary = serde_json::from_str(&read("summary.json")?)
        .map_err(|e| ExportError::invalid(&summary_path, e.to_string()))?;
    let spec_text = read("spec.toml")?;
    let model = match models.get(&spec_text) {
        Some(m) => m.clone(),
        None => {
            let spec_path = dir.join("spec.toml");
            let spec = Spec::from_toml_layers(&[(&spec_path.display().to_string(), &spec_text)])
                .map_err(|e| ExportError::invalid(&spec_path, e.to_string()))?;
            let m = Arc::new(
                Model::compile(&spec)
                    .map_err(|e| ExportError::invalid(&spec_path, e.to_string()))?,
            );
            models.insert(spec_text.clone(), m.clone());
            m
        }
    };
    let spec_index = match a.specs.iter().position(|s| *s == spec_text) {
        Some(i) => i,
        None => {
            a.specs.push(spec_text.clone());
            a.specs.len() - 1
        }
    };
    // The start state exactly as the episode saw it.
    let mut sim = Simulation::from_model(model.clone());
    let o0 = sim.reset(summary.seed);
    let start: [f64; 3] = o0.position.into();
    // A guard against a summary from another spec or seed, not an exactness test: 1 nm.
    let moved = start
        .iter()
        .zip(summary.start_position)
        .any(|(a, b)| (a - b).abs() > 1e-9);
    if moved {
        return Err(ExportError::invalid(
            &summary_path,
            format!(
                "start_position {:?} differs from the spec's start {start:?}",
                summary.start_position
            ),
        ));
    }
    let target = Vec3::from(summary.target);
    let mut prev = Observation { target, ..o0 }.vector(model.anatomy());
    let csv_path = dir.join("dataset.csv");
    let bad = |m: String| ExportError::invalid(&csv_path, m);
    let mut r = csv::Reader::from_path(&csv_path).map_err(|e| bad(e.to_string()))?;
    let header = r.headers().map_err(|e| bad(e.to_string()))?.clone();
    if header.len() < COLUMNS.len() || header.iter().zip(COLUMNS).any(|(h, c)| h != c) {
        return Err(bad(format!(
            "the first columns are not the paper's {}",
            COLUMNS.join(",")
        )));
    }
    // Physics steps per decision: one transition per decision, its reward the sum of its
    // rows' (in order, as `Simulation::step_decision` sums them).
    let k = model.task().decision_steps;
    let mut rows = 0u64;
    let mut in_decision = 0u64;
    let mut reward = 0.0f64;
    let mut record = csv::StringRecord::new();
    let mut v = [0.0f64; 12];
    while r.read_record(&mut record).map_err(|e| bad(e.to_string()))? {
        for (i, x) in v.iter_mut().enumerate() {
            let s = record.get(i).unwrap_or("");
            *x = s
                .parse()
                .map_err(|_| bad(format!("row {}: `{s}` is not a number", rows + 1)))?;
        }
        let p = Vec3::new(v[1], v[2], v[3]);
        let vel = Vec3::new(v[4], v[5], v[6]);
        let g = Vec3::new(v[8], v[9], v[10]);
        let next = row_observation(&model, v[0], &p, &vel, v[7], &g, &target);
        if in_decision == 0 {
            a.t.push(prev[0]);
            a.observations.extend_from_slice(&prev);
            a.actions.extend([v[8] as f32, v[9] as f32, v[10] as f32]);
            a.applied_actions.extend([v[8], v[9], v[10]]);
            a.step.push(rows as i64);
            a.episode_id.push(id);
            a.seed.push(summary.seed as i64);
            a.terminals.push(false);
            a.timeouts.push(false);
            a.exited.push(false);
            a.spec_index.push(spec_index as i64);
            reward = v[11];
        } else {
            reward += v[11];
        }
        in_decision += 1;
        if in_decision == k {
            a.next_observations.extend_from_slice(&next);
            a.rewards.push(reward as f32);
            in_decision = 0;
        }
        prev = next;
        rows += 1;
    }
    if in_decision > 0 {
        // The last decision, cut short by the episode's end.
        a.next_observations.extend_from_slice(&prev);
        a.rewards.push(reward as f32);
    }
    if rows != summary.steps {
        return Err(bad(format!(
            "{rows} rows, but summary.json says {} steps",
            summary.steps
        )));
    }
    if rows > 0 {
        let last = a.rewards.len() - 1;
        a.terminals[last] = summary.terminated;
        a.timeouts[last] = summary.truncated && !summary.terminated;
        a.exited[last] = summary.exited;
    }
    Ok(())
}
