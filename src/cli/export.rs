//! `endonav export`: a run or batch folder as a D4RL-style `.npz`.

use std::path::PathBuf;

use endonav::export::{ExportError, ObsDtype, export_npz_as};
use endonav::task::OBS_DIM;

use crate::cli::BadInput;

/// Arguments of `endonav export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// A run folder (summary.json) or a batch folder (manifest.json).
    pub input: PathBuf,
    /// The `.npz` to write.
    #[arg(long)]
    pub out: PathBuf,
    /// The observations' element type: float32 (for learning) or float64 (the
    /// environment's values exactly).
    #[arg(long, default_value = "float32")]
    pub dtype: ObsDtype,
}

/// Writes the `.npz`.
pub fn run(args: ExportArgs) -> anyhow::Result<()> {
    let episodes = endonav::batch::episode_folders(&args.input).map_err(|e| -> anyhow::Error {
        if e.is_bad_input() {
            BadInput(e.to_string()).into()
        } else {
            e.into()
        }
    })?;
    let s = export_npz_as(&episodes, &args.out, args.dtype).map_err(
        |e: ExportError| -> anyhow::Error {
            if e.is_bad_input() {
                BadInput(e.to_string()).into()
            } else {
                e.into()
            }
        },
    )?;
    println!(
        "wrote {}: {} episodes, {} transitions, observations [{}, {OBS_DIM}]",
        args.out.display(),
        s.episodes,
        s.transitions,
        s.transitions
    );
    Ok(())
}
