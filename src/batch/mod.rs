//! Batch dataset generation: anatomies × controllers × overrides × seeds, run in parallel,
//! resumable, shardable across cluster jobs and merged back byte for byte.
//!
//! - [`BatchFile`]: the TOML a user writes (`docs/batch.md`);
//! - [`Plan`]: the batch file expanded into an ordered episode list, every distinct spec
//!   validated and compiled before anything runs;
//! - [`run_batch`]: runs a plan (or one [`Shard`] of it) into an output folder, skipping finished
//!   episodes on resume and stopping cleanly on a flag;
//! - [`Manifest`]: `manifest.json`, deterministic (no timings; those go to `timings.json`);
//! - [`merge`]: shard folders into the output an unsharded run would have written.

mod combined;
mod episode;
mod error;
mod file;
mod hash;
mod manifest;
mod merge;
mod plan;
mod runner;
mod shard;

pub use combined::{COMBINED_DATASET, COMBINED_NPZ, finalize, write_combined_dataset};
pub use episode::{EpisodeTiming, write_episode};
pub use error::BatchError;
pub use file::{BatchFile, Entry, EntryTable, Seeds};
pub use hash::fnv1a64;
pub use manifest::{
    BatchHeader, Counts, EpisodeOutcome, EpisodeStatus, FORMAT, MANIFEST, Manifest, ManifestEntry,
    RunTiming, TIMINGS, Timings, episode_folders, manifest_name, timings_name,
};
pub use merge::merge;
pub use plan::{Plan, PlannedEpisode};
pub use runner::{BatchOptions, BatchReport, Progress, run_batch};
pub use shard::Shard;
