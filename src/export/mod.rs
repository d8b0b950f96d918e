//! Offline-RL export: a run or a batch as a D4RL-style `.npz` (`docs/datasets.md`).
//!
//! - [`npy`]: arrays in the NPY format 1.0, written by hand;
//! - [`NpzWriter`]: a zip of `.npy` members, byte-reproducible (fixed timestamps, stored);
//! - [`export_npz`]: `observations`, `actions`, `rewards`, `terminals`, `timeouts`,
//!   `next_observations` and `infos/*` from `dataset.csv` files.

mod d4rl;
mod error;
pub mod npy;
mod npz;

pub use d4rl::{ExportSummary, export_npz};
pub use error::ExportError;
pub use npz::NpzWriter;
