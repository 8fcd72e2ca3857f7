//! The `lamella` command line: argument parsing lives in `main.rs`; this library holds what the
//! commands share (the build driver, the check report, the bench, safe output and exit codes).
//!
//! The domain lives in the library crates: geometry in `lamella-core`, templates, strips, parts,
//! hardware and the assembly model in `lamella-fabrication`, the writers (and the book and
//! schedules) in `lamella-exporters`; the commands and tests use them by those names.

pub mod bench;
pub mod build;
pub mod check;
pub mod error;
pub mod output;
pub mod project;
