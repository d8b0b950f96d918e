//! Files that appear whole or not at all: written to a temporary name, renamed on commit.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written under a temporary name next to its final path.
///
/// Dropped without [`AtomicFile::commit`], it removes the temporary file, so an interrupted or
/// failed run never leaves a half-written output behind.
#[derive(Debug)]
pub struct AtomicFile {
    writer: Option<BufWriter<File>>,
    tmp: PathBuf,
    path: PathBuf,
}

impl AtomicFile {
    /// Creates `.<name>.tmp` beside `path`.
    pub fn create(path: &Path) -> io::Result<Self> {
        let name = path
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "no file name"))?
            .to_string_lossy()
            .into_owned();
        let tmp = path.with_file_name(format!(".{name}.tmp"));
        let file = File::create(&tmp)?;
        Ok(Self {
            writer: Some(BufWriter::with_capacity(1 << 20, file)),
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// Writes a whole file atomically.
    pub fn write_all(path: &Path, bytes: &[u8]) -> io::Result<()> {
        let mut f = Self::create(path)?;
        f.write_all(bytes)?;
        f.commit()
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs (the data is on disk before the name appears) and renames to the final
    /// path.
    pub fn commit(self) -> io::Result<()> {
        self.finish(true)
    }

    /// Flushes and renames without syncing: the file still appears whole or not at all to
    /// every process, also when the writer is killed (the kernel holds the written data), but
    /// a crash of the machine itself may leave it empty. For the many small files of a
    /// batch, whose runner syncs the file system once at the end ([`sync_filesystem`]) and
    /// whose resume check rejects empty datasets.
    pub fn commit_unsynced(self) -> io::Result<()> {
        self.finish(false)
    }

    /// [`AtomicFile::write_all`] with [`AtomicFile::commit_unsynced`].
    pub fn write_all_unsynced(path: &Path, bytes: &[u8]) -> io::Result<()> {
        let mut f = Self::create(path)?;
        f.write_all(bytes)?;
        f.commit_unsynced()
    }

    fn finish(mut self, sync: bool) -> io::Result<()> {
        let writer = self.writer.take().expect("not yet committed");
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        if sync {
            file.sync_all()?;
        }
        drop(file);
        std::fs::rename(&self.tmp, &self.path)
    }
}

impl Write for AtomicFile {
    #[inline]
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer.as_mut().expect("not yet committed").write(buf)
    }

    #[inline]
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.writer
            .as_mut()
            .expect("not yet committed")
            .write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer.as_mut().expect("not yet committed").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Flushes everything written to the file system holding `dir` to disk (Linux `syncfs`; other
/// Unix systems `sync`; elsewhere nothing).
pub fn sync_filesystem(dir: &Path) -> io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        use std::os::fd::AsRawFd;
        let d = File::open(dir)?;
        // SAFETY: `syncfs` only reads the descriptor, which `d` keeps open for the call.
        if unsafe { libc::syncfs(d.as_raw_fd()) } != 0 {
            return Err(io::Error::last_os_error());
        }
    }
    #[cfg(all(unix, not(target_os = "linux")))]
    {
        let _ = dir;
        // SAFETY: `sync` takes no arguments and cannot fail.
        unsafe { libc::sync() };
    }
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}
