//! `manifest.json`: every episode's identity, spec, outcome and files, in index order and
//! without timings, so that two runs of the same batch compare byte for byte.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::batch::{BatchError, PlannedEpisode, Shard};
use crate::run::{AtomicFile, Summary};

/// The manifest format tag.
pub const FORMAT: &str = "endonav-batch/1";
/// The manifest of a whole (or merged) batch.
pub const MANIFEST: &str = "manifest.json";
/// Wall-clock figures of a whole batch (not compared, not deterministic).
pub const TIMINGS: &str = "timings.json";

/// The manifest file name of a shard (`manifest.json` for the whole batch).
pub fn manifest_name(shard: Shard) -> String {
    if shard.is_all() {
        MANIFEST.into()
    } else {
        format!("manifest-shard-{}-of-{}.json", shard.index, shard.count)
    }
}

/// The timings file name of a shard (`timings.json` for the whole batch).
pub fn timings_name(shard: Shard) -> String {
    if shard.is_all() {
        TIMINGS.into()
    } else {
        format!("timings-shard-{}-of-{}.json", shard.index, shard.count)
    }
}

/// What the manifest records about the batch as a whole.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatchHeader {
    /// [`FORMAT`].
    pub format: String,
    /// The crate version that planned the batch.
    pub endonav_version: String,
    /// The batch file's name (no folder).
    pub batch_file: String,
    /// `fnv1a64` of the batch file's text.
    pub batch_hash: String,
    /// `fnv1a64` of every distinct resolved spec, concatenated in order.
    pub specs_hash: String,
    /// Episodes in the whole batch.
    pub episodes: usize,
    /// Anatomy names, in order.
    pub anatomies: Vec<String>,
    /// Controller names, in order.
    pub controllers: Vec<String>,
    /// Override names, in order (empty: none).
    pub overrides: Vec<String>,
    /// Seeds per combination.
    pub seeds: usize,
    /// Distinct specs (compiled models).
    pub distinct_specs: usize,
    /// `dataset.csv` files have the extended columns.
    pub extended: bool,
    /// `dataset.npz` is written when the batch is complete.
    pub npz: bool,
    /// The batch-wide scenario preset.
    pub scenario: Option<String>,
}

/// Where an episode stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EpisodeStatus {
    /// `summary.json` is complete: the folder is finished.
    Done,
    /// The simulation failed; `error.json` says why (re-running gives the same failure).
    Failed,
    /// Not run yet (or interrupted).
    Pending,
}

/// An episode's outcome (the deterministic fields of its `summary.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeOutcome {
    /// Steps recorded.
    pub steps: u64,
    /// Simulated time \[s\].
    pub sim_time_s: f64,
    /// Ended by reaching the target.
    pub terminated: bool,
    /// Ended by the time limit or by leaving the vessel.
    pub truncated: bool,
    /// Left through an inlet or outlet.
    pub exited: bool,
    /// Time at which the target was reached \[s\].
    pub time_to_target_s: Option<f64>,
    /// Steps that ended in wall contact.
    pub contact_steps: u64,
    /// Largest contact force \[N\].
    pub max_contact_force_n: f64,
    /// Sum of rewards.
    pub total_reward: f64,
    /// Final distance to the target \[m\].
    pub final_d_target_m: f64,
    /// Start position \[m\].
    pub start_position: [f64; 3],
    /// Target \[m\].
    pub target: [f64; 3],
}

impl EpisodeOutcome {
    fn of(s: &Summary) -> Self {
        Self {
            steps: s.steps,
            sim_time_s: s.sim_time_s,
            terminated: s.terminated,
            truncated: s.truncated,
            exited: s.exited,
            time_to_target_s: s.time_to_target_s,
            contact_steps: s.contact_steps,
            max_contact_force_n: s.max_contact_force_n,
            total_reward: s.total_reward,
            final_d_target_m: s.final_d_target_m,
            start_position: s.start_position,
            target: s.target,
        }
    }
}

/// One episode in the manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestEntry {
    /// Index in the batch.
    pub index: usize,
    /// Folder name under `episodes/`.
    pub id: String,
    /// Anatomy name.
    pub anatomy: String,
    /// Controller name.
    pub controller: String,
    /// Override name.
    #[serde(default, rename = "override", skip_serializing_if = "Option::is_none")]
    pub variant: Option<String>,
    /// Seed.
    pub seed: u64,
    /// The complete spec, relative to the batch folder.
    pub spec_file: String,
    /// `fnv1a64` of that spec file.
    pub spec_hash: String,
    /// Done, failed or pending.
    pub status: EpisodeStatus,
    /// The outcome, when done.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outcome: Option<EpisodeOutcome>,
    /// The failure, when failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The episode's files, relative to the batch folder (empty while pending).
    pub files: Vec<String>,
}

impl ManifestEntry {
    /// The episode's folder relative to the batch folder.
    pub fn dir(&self) -> String {
        format!("episodes/{}", self.id)
    }

    /// The planned episode this entry describes (its spec index is not recorded: 0).
    pub fn planned(&self) -> PlannedEpisode {
        PlannedEpisode {
            index: self.index,
            id: self.id.clone(),
            anatomy: self.anatomy.clone(),
            controller: self.controller.clone(),
            variant: self.variant.clone(),
            seed: self.seed,
            spec_hash: self.spec_hash.clone(),
            spec: 0,
        }
    }
}

/// Episode counts by status.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Counts {
    /// Episodes listed.
    pub total: usize,
    /// Done.
    pub done: usize,
    /// Failed.
    pub failed: usize,
    /// Pending.
    pub pending: usize,
}

/// The whole manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The batch.
    pub batch: BatchHeader,
    /// The shard this manifest covers (absent: the whole batch).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<[usize; 2]>,
    /// Counts by status.
    pub counts: Counts,
    /// The episodes, by index.
    pub episodes: Vec<ManifestEntry>,
}

/// The episode's summary, if its folder is complete (summary.json is written last).
pub fn read_summary(dir: &Path) -> Option<Summary> {
    // A machine crash before the batch's final sync can leave renamed but empty files: such an
    // episode is not done (a dataset always ends with a newline).
    if !ends_with_newline(&dir.join("dataset.csv")) {
        return None;
    }
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    serde_json::from_str(&text).ok()
}

/// Whether the file exists, is not empty and its last byte is a newline.
fn ends_with_newline(path: &Path) -> bool {
    use std::io::{Read, Seek, SeekFrom};
    let Ok(mut f) = std::fs::File::open(path) else {
        return false;
    };
    let mut last = [0u8; 1];
    f.seek(SeekFrom::End(-1)).is_ok() && f.read_exact(&mut last).is_ok() && last[0] == b'\n'
}

/// The episode's failure message, if it failed.
pub fn read_error(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("error.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get("error")?.as_str().map(str::to_string)
}

/// The run folders of `input`, as `(episode id, folder)` in index order: every done episode
/// of a batch folder (`manifest.json`), or the run folder itself (`summary.json`) as episode 0.
pub fn episode_folders(input: &Path) -> Result<Vec<(i64, PathBuf)>, BatchError> {
    let manifest = input.join(MANIFEST);
    if manifest.is_file() {
        let m = Manifest::read(&manifest)?;
        return Ok(m.done_folders(input));
    }
    if input.join("summary.json").is_file() {
        return Ok(vec![(0, input.to_path_buf())]);
    }
    Err(BatchError::invalid(
        input.display().to_string(),
        "neither a batch folder (manifest.json) nor a run folder (summary.json)",
    ))
}

impl Manifest {
    /// The folders of the done episodes under the batch folder `out`, `(index, folder)` in
    /// index order.
    pub fn done_folders(&self, out: &Path) -> Vec<(i64, PathBuf)> {
        self.episodes
            .iter()
            .filter(|e| e.status == EpisodeStatus::Done)
            .map(|e| (e.index as i64, out.join(e.dir())))
            .collect()
    }

    /// Builds the manifest of `episodes` from what is on disk under `out` (so it does not
    /// depend on the order episodes finished in, nor on how many ran at once).
    pub fn scan(
        batch: &BatchHeader,
        shard: Shard,
        episodes: &[PlannedEpisode],
        out: &Path,
    ) -> Self {
        let mut counts = Counts::default();
        let entries: Vec<ManifestEntry> = episodes
            .iter()
            .map(|e| {
                let rel = format!("episodes/{}", e.id);
                let dir = out.join(&rel);
                let (status, outcome, error) = if let Some(s) = read_summary(&dir) {
                    (EpisodeStatus::Done, Some(EpisodeOutcome::of(&s)), None)
                } else if let Some(err) = read_error(&dir) {
                    (EpisodeStatus::Failed, None, Some(err))
                } else {
                    (EpisodeStatus::Pending, None, None)
                };
                let files = match status {
                    EpisodeStatus::Done => ["dataset.csv", "spec.toml", "summary.json"]
                        .iter()
                        .map(|f| format!("{rel}/{f}"))
                        .collect(),
                    EpisodeStatus::Failed => ["spec.toml", "error.json"]
                        .iter()
                        .map(|f| format!("{rel}/{f}"))
                        .collect(),
                    EpisodeStatus::Pending => Vec::new(),
                };
                counts.total += 1;
                match status {
                    EpisodeStatus::Done => counts.done += 1,
                    EpisodeStatus::Failed => counts.failed += 1,
                    EpisodeStatus::Pending => counts.pending += 1,
                }
                ManifestEntry {
                    index: e.index,
                    id: e.id.clone(),
                    anatomy: e.anatomy.clone(),
                    controller: e.controller.clone(),
                    variant: e.variant.clone(),
                    seed: e.seed,
                    spec_file: format!("{rel}/spec.toml"),
                    spec_hash: e.spec_hash.clone(),
                    status,
                    outcome,
                    error,
                    files,
                }
            })
            .collect();
        Self {
            batch: batch.clone(),
            shard: (!shard.is_all()).then_some([shard.index, shard.count]),
            counts,
            episodes: entries,
        }
    }

    /// Whether every listed episode is done or failed.
    pub fn finished(&self) -> bool {
        self.counts.pending == 0
    }

    /// Reads a manifest.
    pub fn read(path: &Path) -> Result<Self, BatchError> {
        let text = std::fs::read_to_string(path).map_err(|e| BatchError::io(path, e))?;
        serde_json::from_str(&text)
            .map_err(|e| BatchError::invalid(path.display().to_string(), e.to_string()))
    }

    /// Writes it atomically as pretty JSON with a final newline.
    pub fn write(&self, path: &Path) -> Result<(), BatchError> {
        let json = serde_json::to_string_pretty(self).expect("a manifest always serializes") + "\n";
        AtomicFile::write_all(path, json.as_bytes()).map_err(|e| BatchError::io(path, e))
    }
}

/// Wall-clock figures, kept out of the manifest.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Timings {
    /// Each invocation of `endonav batch` on this folder (resumes append).
    pub runs: Vec<RunTiming>,
    /// Each episode run, by id: wall time of its loop \[s\] and steps.
    pub episodes: BTreeMap<String, crate::batch::EpisodeTiming>,
}

/// One invocation's throughput.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunTiming {
    /// Worker threads.
    pub jobs: usize,
    /// `K/N`.
    pub shard: String,
    /// Episodes run in this invocation.
    pub episodes_run: usize,
    /// Steps simulated in this invocation.
    pub steps: u64,
    /// Wall-clock time \[s\].
    pub wall_time_s: f64,
    /// Episodes per wall-clock minute.
    pub episodes_per_min: f64,
    /// Steps per wall-clock second (all workers together).
    pub steps_per_second: f64,
}

impl Timings {
    /// Reads the file, or an empty record if it is absent or unreadable.
    pub fn read_or_default(path: &Path) -> Self {
        std::fs::read_to_string(path)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default()
    }

    /// Writes it atomically.
    pub fn write(&self, path: &Path) -> Result<(), BatchError> {
        let json = serde_json::to_string_pretty(self).expect("timings always serialize") + "\n";
        AtomicFile::write_all(path, json.as_bytes()).map_err(|e| BatchError::io(path, e))
    }
}
