//! A run's output (paper Section V-E): the episode loop, the observers that see it, and the
//! one run-folder writer.
//!
//! - [`run_episode`]: observe → act → step, handing every step to an [`Observer`];
//! - observers: [`DatasetWriter`] (`dataset.csv` rows), [`ObstacleRows`] (`obstacles.csv`),
//!   [`Recorder`] (the teleop panel's in-memory record), [`StopFlag`] (a batch's abort);
//! - [`RunFolder`] / [`write_run`]: `spec.toml`, `dataset.csv`, `obstacles.csv`,
//!   `summary.json` ([`Summary`]), each atomic ([`AtomicFile`]).

mod atomic;
mod dataset;
mod episode;
mod folder;
mod observer;
mod obstacle_csv;
mod obstacle_rows;
mod recorder;
mod stop;
mod summary;

pub use atomic::{AtomicFile, sync_filesystem};
pub use dataset::{
    COIL_FIELD_COLUMNS, DECISION_COLUMN, DatasetWriter, EXTENDED_COLUMNS,
    OBSTACLE_EXTENDED_COLUMNS, PAPER_COLUMNS,
};
pub use episode::{EpisodeResult, run_episode};
pub use folder::{Durability, RunFolder, RunOptions, write_run};
pub use observer::Observer;
pub use obstacle_csv::{OBSTACLE_COLUMNS, ObstacleCsvWriter};
pub use obstacle_rows::ObstacleRows;
pub use recorder::Recorder;
pub use stop::StopFlag;
pub use summary::Summary;
