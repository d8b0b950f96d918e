//! `endonav params`.

use std::io::Write;
use std::path::PathBuf;

use crate::cli::run::resolve_spec;

/// Arguments of `endonav params`.
#[derive(Debug, clap::Args)]
pub struct ParamsArgs {
    /// Lay this scenario preset over the defaults.
    #[arg(long)]
    pub scenario: Option<String>,
    /// Lay this (partial) spec over the defaults and the preset.
    #[arg(long)]
    pub spec: Option<PathBuf>,
}

/// Prints the complete spec as TOML.
pub fn run(args: ParamsArgs) -> anyhow::Result<()> {
    let spec = resolve_spec(args.scenario.as_deref(), args.spec.as_deref(), Vec::new())?;
    let _ = write!(std::io::stdout().lock(), "{}", spec.to_toml());
    Ok(())
}
