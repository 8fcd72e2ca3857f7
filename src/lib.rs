//! The `lamella` pipeline: scenario templates, the commands behind the CLI, and safe output.
//!
//! The binary in `main.rs` is a thin argument parser over these modules, so integration tests
//! can drive the same code.

pub mod bench;
pub mod book;
pub mod build;
pub mod check;
pub mod edit;
pub mod error;
pub mod fabricate;
pub mod hardware;
pub mod model3d;
pub mod output;
pub mod panels;
pub mod pipeline;
pub mod scenario;
pub mod schedules;
pub mod stripjson;
pub mod template;
