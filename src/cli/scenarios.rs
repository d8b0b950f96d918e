//! `endonav scenarios`.

use endonav::task::SCENARIOS;
use std::io::Write;

/// One line per preset: name and what it shows.
pub fn run() -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    for s in SCENARIOS {
        let _ = writeln!(out, "{:<11} {}", s.name, s.summary);
    }
    Ok(())
}
