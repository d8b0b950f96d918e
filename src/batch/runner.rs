//! Runs a plan (or one shard of it) into an output folder, in parallel, resumably.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use rayon::prelude::*;

use crate::batch::manifest::RunTiming;
use crate::batch::{
    BatchError, EpisodeTiming, Manifest, Plan, PlannedEpisode, Shard, Timings, manifest_name,
    timings_name, write_episode,
};
use crate::error::RunError;
use crate::run::AtomicFile;

/// Observes a batch as it runs (the CLI draws a progress bar); every method has a no-op default.
pub trait Progress: Sync {
    /// Before the first episode: episodes to run now, and those already finished (resume).
    fn start(&self, _to_run: usize, _already_done: usize) {}
    /// After each finished (or failed) episode, with its steps.
    fn episode_done(&self, _steps: u64) {}
    /// After the last episode.
    fn finish(&self) {}
}

/// No progress display.
impl Progress for () {}

/// How to run a batch.
#[derive(Clone, Debug)]
pub struct BatchOptions {
    /// The output folder (created).
    pub out: PathBuf,
    /// Worker threads (a local rayon pool; ≥ 1).
    pub jobs: usize,
    /// The subset to run.
    pub shard: Shard,
    /// Skip episodes whose folder is finished; needed to run again into a used folder.
    pub resume: bool,
    /// Raised (e.g. by Ctrl-C): no new episode starts; running ones finish.
    pub stop: Arc<AtomicBool>,
    /// Raised (e.g. by a second Ctrl-C): running episodes are abandoned, leaving no files.
    pub abort: Arc<AtomicBool>,
    /// Start at most this many episodes in this invocation, then stop as if interrupted.
    pub max_episodes: Option<usize>,
}

impl BatchOptions {
    /// Defaults: 1 job, the whole batch, no resume, flags down, no limit.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            jobs: 1,
            shard: Shard::ALL,
            resume: false,
            stop: Arc::new(AtomicBool::new(false)),
            abort: Arc::new(AtomicBool::new(false)),
            max_episodes: None,
        }
    }
}

/// What a (complete) batch invocation did.
#[derive(Clone, Debug)]
pub struct BatchReport {
    /// The manifest written.
    pub manifest: Manifest,
    /// Episodes run in this invocation.
    pub ran: usize,
    /// Episodes skipped as already finished.
    pub skipped: usize,
    /// Steps simulated in this invocation.
    pub steps: u64,
    /// Wall-clock time of the episodes \[s\].
    pub wall_time_s: f64,
    /// This invocation's throughput (also appended to `timings.json`).
    pub timing: RunTiming,
}

/// Runs `plan`'s episodes of `opts.shard` into `opts.out`.
///
/// The manifest (`manifest.json`, or `manifest-shard-K-of-N.json`) is written before the first
/// episode (all pending) and after the last, from what is on disk; when the whole batch is
/// finished the combined `dataset.csv` (and `dataset.npz` if the batch asks) are written too.
/// Errors: bad input (a used folder without `--resume`, a folder holding another batch);
/// [`BatchError::Interrupted`] when stopped early; [`BatchError::Failed`] when episodes failed
/// numerically (their `error.json` and the manifest say why).
pub fn run_batch(
    plan: &Plan,
    opts: &BatchOptions,
    progress: &dyn Progress,
) -> Result<BatchReport, BatchError> {
    let out = &opts.out;
    if out.exists() && !out.is_dir() {
        return Err(BatchError::invalid(
            "--out",
            format!("{}: exists and is not a folder", out.display()),
        ));
    }
    let manifest_path = out.join(manifest_name(opts.shard));
    if manifest_path.exists() {
        let old = Manifest::read(&manifest_path)?;
        if old.batch != plan.header {
            return Err(BatchError::invalid(
                "--out",
                format!(
                    "{} holds a different batch (batch hash {} / specs hash {}, this one {} / {}); choose another --out",
                    out.display(),
                    old.batch.batch_hash,
                    old.batch.specs_hash,
                    plan.header.batch_hash,
                    plan.header.specs_hash
                ),
            ));
        }
        if !opts.resume {
            return Err(BatchError::invalid(
                "--out",
                format!(
                    "{} already holds this batch; pass --resume to finish it, or choose another --out",
                    out.display()
                ),
            ));
        }
    }
    let episodes_dir = out.join("episodes");
    std::fs::create_dir_all(&episodes_dir).map_err(|e| BatchError::io(&episodes_dir, e))?;
    let selection: Vec<PlannedEpisode> = plan
        .episodes
        .iter()
        .filter(|e| opts.shard.contains(e.index))
        .cloned()
        .collect();
    let before = Manifest::scan(&plan.header, opts.shard, &selection, out);
    before.write(&manifest_path)?;
    let todo: Vec<&PlannedEpisode> = selection
        .iter()
        .zip(&before.episodes)
        .filter(|(_, m)| !opts.resume || m.status == crate::batch::EpisodeStatus::Pending)
        .map(|(e, _)| e)
        .collect();
    let skipped = selection.len() - todo.len();
    progress.start(todo.len(), skipped);

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .thread_name(|i| format!("endonav-batch-{i}"))
        .build()
        .map_err(|e| BatchError::io(out, std::io::Error::other(e)))?;
    let started = AtomicUsize::new(0);
    let timings: Mutex<Vec<(String, EpisodeTiming)>> = Mutex::new(Vec::new());
    let io_errors: Mutex<Vec<BatchError>> = Mutex::new(Vec::new());
    let clock = Instant::now();
    pool.install(|| {
        todo.par_iter().with_max_len(1).for_each(|e| {
            if opts.stop.load(Ordering::SeqCst) || opts.abort.load(Ordering::SeqCst) {
                return;
            }
            if let Some(max) = opts.max_episodes
                && started.fetch_add(1, Ordering::SeqCst) >= max
            {
                opts.stop.store(true, Ordering::SeqCst);
                return;
            }
            let dir = episodes_dir.join(&e.id);
            let _ = std::fs::remove_file(dir.join("error.json"));
            let result = write_episode(
                plan.models[e.spec].clone(),
                e.seed,
                plan.header.scenario.as_deref(),
                plan.header.extended,
                &dir,
                &opts.abort,
            );
            match result {
                Ok((_, t)) => {
                    progress.episode_done(t.steps);
                    lock(&timings).push((e.id.clone(), t));
                }
                Err(RunError::Step(err)) => {
                    let json = serde_json::json!({ "error": err.to_string() });
                    let text = serde_json::to_string_pretty(&json).expect("json") + "\n";
                    let path = dir.join("error.json");
                    if let Err(io) = AtomicFile::write_all_unsynced(&path, text.as_bytes()) {
                        lock(&io_errors).push(BatchError::io(path, io));
                    }
                    progress.episode_done(0);
                }
                Err(RunError::Io(io)) if io.kind() == std::io::ErrorKind::Interrupted => {}
                Err(RunError::Io(io)) => lock(&io_errors).push(BatchError::io(dir, io)),
            }
        });
    });
    let wall = clock.elapsed().as_secs_f64();
    progress.finish();
    // The episodes' files were renamed into place unsynced: make them durable at once.
    crate::run::sync_filesystem(out).map_err(|e| BatchError::io(out, e))?;

    let manifest = Manifest::scan(&plan.header, opts.shard, &selection, out);
    manifest.write(&manifest_path)?;
    let timing = record_timings(out, opts, timings.into_inner().unwrap_or_default(), wall)?;
    if let Some(e) = io_errors
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .next()
    {
        return Err(e);
    }
    if !manifest.finished() {
        return Err(BatchError::Interrupted {
            done: manifest.counts.done + manifest.counts.failed,
            total: manifest.counts.total,
        });
    }
    if opts.shard.is_all() {
        // On the batch's own workers (`--jobs`), like the episodes.
        pool.install(|| crate::batch::combined::finalize(out, &manifest))?;
    }
    if manifest.counts.failed > 0 {
        let first = manifest
            .episodes
            .iter()
            .find_map(|e| e.error.as_ref().map(|m| format!("{}: {m}", e.id)))
            .unwrap_or_default();
        return Err(BatchError::Failed {
            failed: manifest.counts.failed,
            total: manifest.counts.total,
            first,
        });
    }
    Ok(BatchReport {
        ran: timing.episodes_run,
        skipped,
        steps: timing.steps,
        wall_time_s: wall,
        timing,
        manifest,
    })
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

fn record_timings(
    out: &Path,
    opts: &BatchOptions,
    mut ran: Vec<(String, EpisodeTiming)>,
    wall: f64,
) -> Result<RunTiming, BatchError> {
    let path = out.join(timings_name(opts.shard));
    let mut t = Timings::read_or_default(&path);
    ran.sort_by(|a, b| a.0.cmp(&b.0));
    let steps: u64 = ran.iter().map(|(_, t)| t.steps).sum();
    let w = wall.max(1e-9);
    let run = RunTiming {
        jobs: opts.jobs.max(1),
        shard: opts.shard.to_string(),
        episodes_run: ran.len(),
        steps,
        wall_time_s: wall,
        episodes_per_min: ran.len() as f64 * 60.0 / w,
        steps_per_second: steps as f64 / w,
    };
    t.runs.push(run.clone());
    t.episodes.extend(ran);
    t.write(&path)?;
    Ok(run)
}
