//! `endonav merge`: shard folders into the folder an unsharded run would have written.

use std::path::{Path, PathBuf};

use crate::batch::{
    BatchError, EpisodeStatus, MANIFEST, Manifest, PlannedEpisode, Shard, TIMINGS, Timings,
    finalize,
};
use crate::run::AtomicFile;

/// Merges the shard manifests found in `inputs` (folders; the same folder may hold several
/// shards) into `out` (which may be one of them): copies every episode folder, writes
/// `manifest.json`, the combined `dataset.csv` (and `dataset.npz`) and a merged `timings.json`.
///
/// Refused, before anything is copied: folders without shard manifests, shards of different
/// batches, a missing or doubled shard, a shard with pending episodes.
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<Manifest, BatchError> {
    let mut shards: Vec<(PathBuf, Manifest)> = Vec::new();
    let mut seen_dirs: Vec<PathBuf> = Vec::new();
    for dir in inputs {
        let canon = dir
            .canonicalize()
            .map_err(|e| BatchError::invalid(dir.display().to_string(), e.to_string()))?;
        if seen_dirs.contains(&canon) {
            continue;
        }
        seen_dirs.push(canon);
        let mut found = 0;
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .map_err(|e| BatchError::io(dir, e))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("manifest-shard-") && n.ends_with(".json"))
            .collect();
        names.sort();
        for n in names {
            shards.push((dir.clone(), Manifest::read(&dir.join(&n))?));
            found += 1;
        }
        if found == 0 {
            return Err(BatchError::invalid(
                dir.display().to_string(),
                "no shard manifest (manifest-shard-K-of-N.json) in this folder",
            ));
        }
    }
    let (_, first) = &shards[0];
    let header = first.batch.clone();
    let count = first.shard.map_or(1, |s| s[1]);
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (i, (dir, m)) in shards.iter().enumerate() {
        let origin = dir.display().to_string();
        if m.batch != header {
            return Err(BatchError::invalid(
                origin,
                format!(
                    "holds a shard of another batch (batch hash {}, expected {})",
                    m.batch.batch_hash, header.batch_hash
                ),
            ));
        }
        let [k, n] = m
            .shard
            .ok_or_else(|| BatchError::invalid(&origin, "not a shard manifest"))?;
        if n != count || k >= n {
            return Err(BatchError::invalid(
                origin,
                format!("shard {k}/{n} does not fit a batch of {count} shards"),
            ));
        }
        if by_index[k].replace(i).is_some() {
            return Err(BatchError::invalid(
                origin,
                format!("shard {k}/{n} given twice"),
            ));
        }
        if !m.finished() {
            return Err(BatchError::invalid(
                origin,
                format!(
                    "shard {k}/{n} is not finished ({} episodes pending): run it again with --resume",
                    m.counts.pending
                ),
            ));
        }
        let shard = Shard::new(k, n)?;
        if m.episodes.iter().any(|e| !shard.contains(e.index)) {
            return Err(BatchError::invalid(
                origin,
                format!("shard {k}/{n} lists foreign episodes"),
            ));
        }
    }
    if let Some(k) = by_index.iter().position(Option::is_none) {
        return Err(BatchError::invalid(
            "merge",
            format!(
                "shard {k}/{count} is missing: give every folder of shards 0..{}",
                count - 1
            ),
        ));
    }
    let mut planned: Vec<PlannedEpisode> = shards
        .iter()
        .flat_map(|(_, m)| m.episodes.iter().map(|e| e.planned()))
        .collect();
    planned.sort_by_key(|e| e.index);
    if planned.len() != header.episodes || planned.iter().enumerate().any(|(i, e)| e.index != i) {
        return Err(BatchError::invalid(
            "merge",
            format!(
                "the shards list {} episodes, the batch has {}",
                planned.len(),
                header.episodes
            ),
        ));
    }
    if out.exists() && !out.is_dir() {
        return Err(BatchError::invalid(
            "--out",
            format!("{}: exists and is not a folder", out.display()),
        ));
    }
    let out_manifest = out.join(MANIFEST);
    if out_manifest.exists() && Manifest::read(&out_manifest)?.batch != header {
        return Err(BatchError::invalid(
            "--out",
            format!("{} holds a different batch", out.display()),
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| BatchError::io(out, e))?;
    let out_canon = out.canonicalize().map_err(|e| BatchError::io(out, e))?;
    let mut timings = Timings::default();
    for (dir, m) in &shards {
        let same = dir.canonicalize().map_err(|e| BatchError::io(dir, e))? == out_canon;
        for e in &m.episodes {
            if same || e.status == EpisodeStatus::Pending {
                continue;
            }
            let dst_dir = out.join(e.dir());
            std::fs::create_dir_all(&dst_dir).map_err(|err| BatchError::io(&dst_dir, err))?;
            // Listed with summary.json (or error.json) last: the folder completes last.
            for f in &e.files {
                copy_atomic(&dir.join(f), &out.join(f))?;
            }
        }
        let k = m.shard.map_or(0, |s| s[0]);
        let t =
            Timings::read_or_default(&dir.join(crate::batch::timings_name(Shard::new(k, count)?)));
        timings.runs.extend(t.runs);
        timings.episodes.extend(t.episodes);
    }
    let manifest = Manifest::scan(&header, Shard::ALL, &planned, out);
    if !manifest.finished() {
        return Err(BatchError::invalid(
            "merge",
            format!(
                "{} episodes are missing from the shard folders",
                manifest.counts.pending
            ),
        ));
    }
    manifest.write(&out_manifest)?;
    timings.write(&out.join(TIMINGS))?;
    finalize(out, &manifest)?;
    Ok(manifest)
}

fn copy_atomic(src: &Path, dst: &Path) -> Result<(), BatchError> {
    let mut from = std::fs::File::open(src).map_err(|e| BatchError::io(src, e))?;
    let mut to = AtomicFile::create(dst).map_err(|e| BatchError::io(dst, e))?;
    std::io::copy(&mut from, &mut to).map_err(|e| BatchError::io(dst, e))?;
    to.commit().map_err(|e| BatchError::io(dst, e))
}
