//! Standard output that can fail without changing a command's outcome.
//!
//! A closed pipe (`lamella check … | head`) ends the output quietly; any other write error
//! (a full disk behind `>file`, `/dev/full`) is said once on standard error and turns an
//! otherwise successful command into exit code 3. Neither ever changes a failure's own code.

use std::io::Write;
use std::sync::atomic::{AtomicU8, Ordering};

const OPEN: u8 = 0;
const CLOSED: u8 = 1;
const FAILED: u8 = 2;

static STATE: AtomicU8 = AtomicU8::new(OPEN);

/// Writes text (with its own line ends) to standard output and flushes it, so that a write
/// error is seen here and not lost at exit.
pub fn emit_raw(text: &str) {
    if STATE.load(Ordering::Relaxed) != OPEN {
        return;
    }
    let mut out = std::io::stdout().lock();
    let result = out.write_all(text.as_bytes()).and_then(|()| out.flush());
    if let Err(e) = result {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            STATE.store(CLOSED, Ordering::Relaxed);
        } else {
            STATE.store(FAILED, Ordering::Relaxed);
            say(&format!("lamella: cannot write to standard output: {e}"));
        }
    }
}

/// Writes one line to standard output; see [`emit_raw`].
pub fn emit(line: &str) {
    emit_raw(&format!("{line}\n"));
}

/// True when standard output failed with an error other than a closed pipe.
pub fn failed() -> bool {
    STATE.load(Ordering::Relaxed) == FAILED
}

/// Writes one line to standard error, ignoring a failure: with standard error gone there is
/// nobody left to tell, and the exit code still says what happened.
pub fn say(line: &str) {
    let mut e = std::io::stderr().lock();
    let _ = writeln!(e, "{line}");
}

/// `println!` that survives a closed pipe or a full disk behind standard output.
#[macro_export]
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::output::emit(&format!($($arg)*))
    };
}
