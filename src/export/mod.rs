//! Offline-RL export: a run or a batch as a D4RL-style `.npz` (`docs/datasets.md`).
//!
//! - [`npy`]: arrays in the NPY format 1.0, written by hand;
//! - [`NpzWriter`]: a zip of `.npy` members, byte-reproducible (fixed timestamps, stored);
//! - [`export_npz`]: `observations`, `actions`, `rewards`, `terminals`, `timeouts`,
//!   `next_observations`, `infos/*` and `specs` from `dataset.csv` files ([`export_npz_as`]:
//!   float64 observations).

mod d4rl;
mod error;
pub mod npy;
mod npz;

pub use d4rl::{ExportSummary, ObsDtype, export_npz, export_npz_as};
pub use error::ExportError;
pub use npz::NpzWriter;
