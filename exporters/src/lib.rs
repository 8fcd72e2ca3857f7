//! Exporters of Lamella: thin functions from the neutral part, sheet and assembly data of
//! `lamella-fabrication` to the bytes of DXF, SVG, PDF (the book), CSV/JSON (schedules,
//! strips.json, slats.json), glTF and STEP. They see the data, never the algorithms that made
//! it.
//!
//! ```
//! use lamella_exporters::dxf_out::{DxfVersion, part_dxf};
//! use lamella_exporters::gltf::glb;
//! use lamella_fabrication::{fabricate, pipeline, scenario};
//!
//! let t = scenario::load_template("bamboo-roof")?;
//! let set = pipeline::strips_and_slats(&pipeline::strip_web(&t)?, Some(&t), &Default::default())?;
//! let fab = fabricate::fabricate(&t, &set)?;
//! // One part's cut file: R2000 DXF in millimetres.
//! let dxf = part_dxf(&fab.parts[0], DxfVersion::R2000).expect("DXF");
//! assert!(String::from_utf8_lossy(&dxf).contains("AC1015"));
//! // An (empty) assembly is still a valid GLB container.
//! assert_eq!(&glb("demo", &[])[0..4], b"glTF");
//! # Ok::<(), lamella_fabrication::FabricationError>(())
//! ```

use thiserror::Error;

pub mod blocks;
pub mod book;
pub mod csv;
pub mod dxf_out;
pub mod erection;
pub use lamella_fabrication::font;
pub mod gltf;
pub mod pdf;
pub mod saddles;
pub mod schedules;
pub mod step;
pub mod stripjson;
pub mod svg;

/// Errors of the exporters.
#[derive(Debug, Error)]
pub enum ExportError {
    /// Writing a file failed.
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    /// A document that cannot be written as asked.
    #[error("{0}")]
    Format(String),
}

/// The one float formatter for text outputs: fixed decimals, no `-0`, so files diff cleanly.
pub fn fmt_fixed(value: f64, decimals: usize) -> String {
    let s = format!("{value:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_fixed;

    #[test]
    fn negative_zero_prints_as_zero() {
        assert_eq!(fmt_fixed(-0.0001, 3), "0.000");
        assert_eq!(fmt_fixed(-1.25, 1), "-1.2");
        assert_eq!(fmt_fixed(2.0, 0), "2");
    }
}
