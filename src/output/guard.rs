//! Partial outputs undone on SIGINT/SIGTERM/SIGHUP, and the pause points the signal tests use.
//!
//! Every temporary file or folder an output writer creates is registered here before it is
//! created and deregistered once it has been renamed into place. The writer holds the registry
//! lock while it changes anything on disk, so a signal arriving mid-write waits until the disk is
//! in a known state, then removes what is registered and exits 128 + the signal number.

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, OnceLock};

/// What a signal must undo.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Pending {
    /// A temporary output: removed.
    Remove(PathBuf),
    /// The previous output, swapped out to `old` after the new one went to `target`: put
    /// back, so that an interrupted command always leaves the previous output in place.
    Restore { old: PathBuf, target: PathBuf },
}

static PENDING: Mutex<Vec<Pending>> = Mutex::new(Vec::new());

/// Environment variable naming a pause point: the process stops there (says so on stderr and
/// sleeps) so that a test can send it a real signal at a known point of the write.
pub const PAUSE_ENV: &str = "LAMELLA_TEST_PAUSE";

/// The registry of partial outputs, locked. A poisoned lock is still usable: the list itself is
/// always consistent.
pub(crate) fn lock() -> MutexGuard<'static, Vec<Pending>> {
    PENDING.lock().unwrap_or_else(|p| p.into_inner())
}

/// Undoes one registered step (see [`Pending`]).
fn undo(p: &Pending) {
    match p {
        Pending::Remove(path) => {
            let _ = remove_path(path);
        }
        Pending::Restore { old, target } => {
            use rustix::fs::{CWD, RenameFlags, renameat_with};
            if renameat_with(CWD, old, CWD, target, RenameFlags::EXCHANGE).is_ok() {
                let _ = remove_path(old);
            } else if remove_path(target).is_ok() {
                let _ = std::fs::rename(old, target);
            }
        }
    }
}

/// Removes a file or a folder tree, whichever `p` is; a missing path is fine.
pub(crate) fn remove_path(p: &Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(p) {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(p),
        Ok(_) => std::fs::remove_file(p),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

/// Starts the thread that handles SIGINT and SIGTERM (once per process). Without it the
/// default action would end the process and leave a half-written temporary folder behind.
pub fn install_signal_cleanup() {
    static ONCE: OnceLock<()> = OnceLock::new();
    ONCE.get_or_init(|| {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                let pending = lock();
                // Newest first: a restore runs before the removal of what it swapped.
                for p in pending.iter().rev() {
                    undo(p);
                }
                let name = match sig {
                    SIGINT => "SIGINT",
                    SIGTERM => "SIGTERM",
                    _ => "SIGHUP",
                };
                let what = if pending.is_empty() {
                    String::new()
                } else {
                    "; the partial output was removed and the previous one kept".to_string()
                };
                super::say(&format!("lamella: interrupted by {name}{what}"));
                std::process::exit(128 + sig);
            }
        });
    });
}

/// Stops here for good when [`PAUSE_ENV`] names `point`: a testing aid, so that signals can
/// be sent at an exact point of a write instead of after a guessed delay. Called without the
/// registry lock held, so the signal handler can still run.
pub(crate) fn pause_point(point: &str) {
    if std::env::var_os(PAUSE_ENV).is_some_and(|v| v == point) {
        super::say(&format!("lamella: paused at {point}"));
        loop {
            std::thread::sleep(std::time::Duration::from_secs(3600));
        }
    }
}
