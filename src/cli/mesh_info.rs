//! `endonav mesh info FILE [--units U] [--json]`.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;

use endonav::geometry::io::mesh_info;
use endonav::spec::Units;

/// Report a mesh file: counts, bounding box, open loops, winding, volume, defects.
#[derive(Debug, Clone, clap::Args)]
pub struct MeshInfoArgs {
    /// The mesh file (.stl, .obj or .vtp).
    pub file: PathBuf,
    /// Length unit of the file's coordinates: m, cm or mm.
    #[arg(long, default_value = "m")]
    pub units: Units,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mesh info`.
pub fn run(args: MeshInfoArgs) -> anyhow::Result<()> {
    let info = mesh_info(&args.file, args.units)?;
    let text = if args.json {
        serde_json::to_string_pretty(&info).context("serializing mesh info")? + "\n"
    } else {
        info.to_string()
    };
    // A closed pipe (`| head`) is not an error.
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e).context("writing to stdout"),
        _ => Ok(()),
    }
}
