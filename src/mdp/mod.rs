//! The MDP view of a run (paper Section V-E): reward, per-step records, dataset writers,
//! episode summaries, and the episode loop that ties a controller to a simulation.

mod atomic;
mod dataset;
mod episode;
mod run_folder;
mod summary;

pub use atomic::{AtomicFile, sync_filesystem};
pub use dataset::{
    DatasetWriter, EXTENDED_COLUMNS, OBSTACLE_EXTENDED_COLUMNS, PAPER_COLUMNS, RecordSink,
};
pub use episode::{EpisodeResult, run_episode, run_episode_observed};
pub use run_folder::{RunOptions, write_run};
pub use summary::Summary;
