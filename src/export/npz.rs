//! `.npz`: a zip of `.npy` members, as `numpy.savez` writes and `numpy.load` reads.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::export::ExportError;

/// Writes an `.npz` atomically. Members are stored uncompressed with the zip epoch
/// (1980-01-01) as their time, so the same arrays give the same bytes. Like
/// [`crate::run::AtomicFile`] (which cannot be used: the zip writer needs `Seek`) it writes a
/// temporary file and renames it on commit; dropped uncommitted, it removes the temporary.
pub struct NpzWriter {
    zip: Option<ZipWriter<File>>,
    tmp: PathBuf,
    path: PathBuf,
}

impl NpzWriter {
    /// Creates `.<name>.tmp` beside `path`.
    pub fn create(path: &Path) -> Result<Self, ExportError> {
        let io = |source| ExportError::Io {
            path: path.to_path_buf(),
            source,
        };
        let name = path
            .file_name()
            .ok_or_else(|| ExportError::invalid(path, "no file name"))?
            .to_string_lossy()
            .into_owned();
        let tmp = path.with_file_name(format!(".{name}.tmp"));
        let file = File::create(&tmp).map_err(io)?;
        Ok(Self {
            zip: Some(ZipWriter::new(file)),
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// Adds the array `key` (member `key.npy`) from complete NPY bytes.
    pub fn add(&mut self, key: &str, npy: &[u8]) -> Result<(), ExportError> {
        let opts = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Stored)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644)
            .large_file(npy.len() as u64 >= u64::from(u32::MAX));
        let path = self.path.clone();
        let zip = self.zip.as_mut().expect("not yet committed");
        zip.start_file(format!("{key}.npy"), opts)
            .map_err(|e| ExportError::Io {
                path: path.clone(),
                source: std::io::Error::other(e),
            })?;
        zip.write_all(npy).map_err(|e| ExportError::Io {
            path: self.path.clone(),
            source: e,
        })
    }

    /// Finishes the zip and renames it into place.
    pub fn commit(mut self) -> Result<(), ExportError> {
        let path = self.path.clone();
        let tmp = self.tmp.clone();
        let zip = self.zip.take().expect("not yet committed");
        let file = zip.finish().map_err(|e| ExportError::Io {
            path: path.clone(),
            source: std::io::Error::other(e),
        })?;
        file.sync_all().map_err(|source| ExportError::Io {
            path: path.clone(),
            source,
        })?;
        drop(file);
        std::fs::rename(&tmp, &path).map_err(|source| ExportError::Io { path, source })
    }
}

impl Drop for NpzWriter {
    fn drop(&mut self) {
        if self.zip.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}
