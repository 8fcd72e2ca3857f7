//! Exporters of Lamella: thin adapters from the neutral part and assembly model to DXF, SVG,
//! PDF, CSV/JSON, glTF and STEP. Each format arrives with its issue; what every writer shares
//! lives here from the start.

use thiserror::Error;

pub mod csv;
pub mod dxf_out;
pub mod font;
pub mod gltf;
pub mod pdf;
pub mod step;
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
