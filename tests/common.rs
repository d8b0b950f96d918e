//! Helpers shared by the integration tests.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use endonav::{Simulation, Spec};

/// The real `endonav` binary.
pub fn endonav() -> Command {
    Command::new(env!("CARGO_BIN_EXE_endonav"))
}

/// Runs the binary with `args` in `dir`.
pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    endonav()
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the endonav binary runs")
}

/// A fresh temporary folder.
pub fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temp dir")
}

/// A spec from TOML layered over the defaults (panics on a bad test spec).
pub fn spec(toml: &str) -> Spec {
    Spec::from_toml_layers(&[("test", toml)]).expect("test spec is valid")
}

/// A simulation of a spec given as TOML.
pub fn sim(toml: &str) -> Simulation {
    Simulation::new(&spec(toml)).expect("test spec compiles")
}

/// `<crate>/../shared/<rel>` (the shared real meshes, CFD fields and coil files) if it exists.
///
/// When it does not, a test that needs it cannot run: with the environment variable `CI` set
/// (CI sets it) this panics, naming the path, so that a CI run without `../shared` fails
/// instead of passing silently. Otherwise it returns `None` after writing
/// "SKIPPED <test>: <path> not found" straight to stderr (libtest captures only the
/// `print!`/`eprint!` macros) and counting the test, and the count is printed once more when
/// the test binary exits. Safe to call from tests running in parallel.
pub fn shared(rel: &str) -> Option<PathBuf> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared")
        .join(rel);
    if path.exists() {
        return Some(path);
    }
    if std::env::var_os("CI").is_some() {
        panic!(
            "{} not found: CI (the environment variable CI is set) requires ../shared beside the \
             crate; a test that needs it must not pass without it",
            path.display()
        );
    }
    skips::record(&path);
    None
}

/// [`shared`] for a file of the shared real-mesh folder, `../shared/meshes/<rel>`.
pub fn shared_mesh(rel: &str) -> Option<PathBuf> {
    shared(&format!("meshes/{rel}"))
}

/// Writes one line straight to stderr (visible even when libtest captures the test's
/// output, unlike `eprintln!`).
pub fn notice(line: &str) {
    // A single write of the whole line, so lines of parallel tests do not interleave.
    let _ = std::io::stderr().write_all(format!("{line}\n").as_bytes());
}

/// The count of tests skipped for lack of `../shared`, and its report at exit.
mod skips {
    use std::collections::HashSet;
    use std::path::Path;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::{Mutex, Once};

    /// Tests that skipped (each counted once however many of its files are missing).
    static TESTS: AtomicUsize = AtomicUsize::new(0);
    /// Names of the tests counted so far.
    static NAMES: Mutex<Option<HashSet<String>>> = Mutex::new(None);
    static REPORT: Once = Once::new();

    /// Notes that the running test skips because `path` is missing.
    pub fn record(path: &Path) {
        // libtest runs each test on a thread named after it; without a name (a test run on
        // the main thread), count every call.
        let thread = std::thread::current();
        let name = thread.name().filter(|n| *n != "main").map(str::to_string);
        let first = match &name {
            Some(n) => NAMES
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .get_or_insert_with(HashSet::new)
                .insert(n.clone()),
            None => true,
        };
        if first {
            TESTS.fetch_add(1, Ordering::SeqCst);
        }
        let what = name.as_deref().unwrap_or("a test");
        super::notice(&format!("SKIPPED {what}: {} not found", path.display()));
        REPORT.call_once(register_report);
    }

    #[cfg(unix)]
    fn register_report() {
        // SAFETY: `report` is an `extern "C" fn()` with no arguments, as atexit requires; it
        // only reads an atomic and writes to stderr.
        unsafe {
            libc::atexit(report);
        }
    }

    #[cfg(not(unix))]
    fn register_report() {}

    /// Runs when the test binary exits, after libtest's own summary.
    #[cfg(unix)]
    extern "C" fn report() {
        let n = TESTS.load(Ordering::SeqCst);
        if n > 0 {
            super::notice(&format!(
                "{n} test(s) skipped because ../shared/... is absent (the shared real meshes, \
                 CFD fields and coil files; with CI set they fail instead)"
            ));
        }
    }
}
