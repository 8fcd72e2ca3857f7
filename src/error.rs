//! Errors of the command line and their exit codes.

use thiserror::Error;

/// What a command can end with besides success.
#[derive(Debug, Error)]
pub enum CliError {
    /// Bad input or usage: exit code 2.
    #[error("{0}")]
    Input(String),
    /// The input was read but a check threshold failed, or warnings were denied: exit code 1.
    #[error("{0}")]
    Failed(String),
    /// Reading or writing failed for a reason outside the input (a full disk, no permission,
    /// a broken device): exit code 3.
    #[error("{0}")]
    Io(String),
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Failed(_) => 1,
            CliError::Io(_) => 3,
        }
    }
}

impl From<lamella_core::WebError> for CliError {
    fn from(e: lamella_core::WebError) -> Self {
        match &e {
            lamella_core::WebError::Io { source, .. } => CliError::from_read(source, e.to_string()),
            _ => CliError::Input(e.to_string()),
        }
    }
}

impl CliError {
    /// A failed read of an input: a path that names nothing readable is bad input (2); a
    /// device or file system that fails while reading is I/O (3).
    pub fn from_read(e: &std::io::Error, message: String) -> CliError {
        use std::io::ErrorKind as K;
        match e.kind() {
            K::NotFound
            | K::PermissionDenied
            | K::IsADirectory
            | K::InvalidData
            | K::InvalidInput
            | K::NotADirectory => CliError::Input(message),
            _ => CliError::Io(message),
        }
    }
}

impl From<lamella_fabrication::FabricationError> for CliError {
    fn from(e: lamella_fabrication::FabricationError) -> Self {
        let io = fabrication_io(&e);
        match io {
            Some(source) => CliError::from_read(source, e.to_string()),
            None => CliError::Input(e.to_string()),
        }
    }
}

impl From<lamella_core::edit::EditError> for CliError {
    fn from(e: lamella_core::edit::EditError) -> Self {
        match edit_io(&e) {
            Some(source) => CliError::from_read(source, e.to_string()),
            None => CliError::Input(e.to_string()),
        }
    }
}

/// The read error anywhere in a fabrication error's chain: a failed read decides between bad
/// input and I/O.
fn fabrication_io(e: &lamella_fabrication::FabricationError) -> Option<&std::io::Error> {
    use lamella_fabrication::FabricationError as F;
    match e {
        F::Edit(edit) => edit_io(edit),
        F::In { source, .. } => fabrication_io(source),
        F::Web(lamella_core::WebError::Io { source, .. })
        | F::WebIn {
            source: lamella_core::WebError::Io { source, .. },
            ..
        } => Some(source),
        _ => None,
    }
}

/// The read error behind an edit's reference surface, if that is what failed.
fn edit_io(e: &lamella_core::edit::EditError) -> Option<&std::io::Error> {
    match e {
        lamella_core::edit::EditError::SurfaceRead { source, .. } => match source.as_ref() {
            lamella_core::WebError::Io { source, .. } => Some(source),
            _ => None,
        },
        _ => None,
    }
}
