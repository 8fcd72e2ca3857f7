//! Where commands put their outputs, without ever losing a user's files.
//!
//! * A folder output (`build`, `strips`) goes only into a folder that does not exist, is empty,
//!   or holds an earlier Lamella output (its `manifest.json` says so); `--force` replaces any
//!   other folder. A folder that contains the command's own input is never replaced.
//! * A file output (`import`, `web`, `optimize`, `refine`) replaces only an earlier Lamella web
//!   (`"format": "lamella-web"`), or any regular file with `--force`; never a folder or device.
//! * Everything is written beside the target first and swapped in at the end (an atomic
//!   exchange of the two folders where the file system has it), so the previous output stays
//!   in place until the new one is complete. SIGINT and SIGTERM remove the partial output; the
//!   leftovers of a killed run are removed by the next run into the same place, which says so.
//! * Failures while writing are I/O errors (exit code 3), not bad input.

mod guard;
mod leftovers;
mod stdout;
mod target;

pub use guard::{PAUSE_ENV, install_signal_cleanup};
pub use stdout::{emit, emit_raw, failed as stdout_failed, say};
pub use target::{FileTarget, FolderTarget, MANIFEST_FORMAT, WEB_FORMAT};
