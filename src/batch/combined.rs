//! The combined outputs of a finished batch: one `dataset.csv` of every episode (and
//! `dataset.npz`), written by `batch` and by `merge` through the same code, so they agree.

use std::io::Write;
use std::path::Path;

use crate::batch::{BatchError, EpisodeStatus, Manifest};
use crate::run::AtomicFile;

/// The combined dataset, in the batch folder.
pub const COMBINED_DATASET: &str = "dataset.csv";
/// The offline-RL export, in the batch folder (when the batch file has `npz = true`).
pub const COMBINED_NPZ: &str = "dataset.npz";

/// Writes `dataset.csv` in `out`: the header `episode,` + the episodes' header, then every
/// done episode's rows in index order, each prefixed by the episode index. The rows are the
/// episodes' bytes unchanged.
pub fn write_combined_dataset(out: &Path, manifest: &Manifest) -> Result<(), BatchError> {
    use rayon::prelude::*;
    let path = out.join(COMBINED_DATASET);
    let mut file = AtomicFile::create(&path).map_err(|e| BatchError::io(&path, e))?;
    let done: Vec<_> = manifest
        .episodes
        .iter()
        .filter(|e| e.status == EpisodeStatus::Done)
        .collect();
    let mut header: Option<Vec<u8>> = None;
    // Episodes are read and prefixed in parallel, a few per worker at a time (bounded memory),
    // and written in index order.
    for group in done.chunks(4 * rayon::current_num_threads().max(1)) {
        let parts: Vec<Result<HeadAndRows, BatchError>> = group
            .par_iter()
            .map(|e| {
                let src = out.join(e.dir()).join("dataset.csv");
                let bytes = std::fs::read(&src).map_err(|err| BatchError::io(&src, err))?;
                prefixed_rows(&bytes, e.index, &src)
            })
            .collect();
        for (part, e) in parts.into_iter().zip(group) {
            let (head, rows) = part?;
            match &header {
                None => {
                    file.write_all(b"episode,")
                        .and_then(|_| file.write_all(&head))
                        .map_err(|err| BatchError::io(&path, err))?;
                    header = Some(head);
                }
                Some(h) if *h != head => {
                    let src = out.join(e.dir()).join("dataset.csv");
                    return Err(BatchError::invalid(
                        src.display().to_string(),
                        "its columns differ from the other episodes'",
                    ));
                }
                Some(_) => {}
            }
            file.write_all(&rows)
                .map_err(|err| BatchError::io(&path, err))?;
        }
    }
    if header.is_none() {
        // No episode finished: still a valid CSV with the paper's columns.
        writeln!(file, "episode,{}", crate::run::PAPER_COLUMNS)
            .map_err(|err| BatchError::io(&path, err))?;
    }
    file.commit().map_err(|e| BatchError::io(&path, e))
}

/// An episode's header line and its prefixed rows.
type HeadAndRows = (Vec<u8>, Vec<u8>);

/// An episode's header line (with its newline) and its rows, each prefixed by `index,`
/// (bytes unchanged otherwise; a last row without a newline gets one).
fn prefixed_rows(bytes: &[u8], index: usize, src: &Path) -> Result<HeadAndRows, BatchError> {
    let Some(end) = bytes.iter().position(|&b| b == b'\n') else {
        return Err(BatchError::invalid(
            src.display().to_string(),
            "has no header line",
        ));
    };
    let head = bytes[..=end].to_vec();
    let prefix = format!("{index},");
    let body = &bytes[end + 1..];
    let mut rows = Vec::with_capacity(body.len() + body.len() / 100 * prefix.len() + 64);
    for line in body.split_inclusive(|&b| b == b'\n') {
        rows.extend_from_slice(prefix.as_bytes());
        rows.extend_from_slice(line);
        if line.last() != Some(&b'\n') {
            rows.push(b'\n');
        }
    }
    Ok((head, rows))
}

/// Everything written once a whole batch is finished: the combined dataset, and
/// `dataset.npz` when the batch asks for it.
pub fn finalize(out: &Path, manifest: &Manifest) -> Result<(), BatchError> {
    write_combined_dataset(out, manifest)?;
    if manifest.batch.npz {
        let path = out.join(COMBINED_NPZ);
        crate::export::export_npz(&manifest.done_folders(out), &path).map_err(|e| match e {
            crate::export::ExportError::Io { path, source } => BatchError::io(path, source),
            other => BatchError::invalid(path.display().to_string(), other.to_string()),
        })?;
    }
    Ok(())
}
