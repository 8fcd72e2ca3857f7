//! Output targets: the rules for what may be replaced, the atomic write, leftover cleanup.

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::io::Write;
use std::path::{Component, Path, PathBuf};

use super::guard::{Pending, lock, pause_point, remove_path};
use super::leftovers::{
    PARTIAL_MARKER, clean_leftovers, is_lamella_output, json_format_is, sibling,
};
use super::say;
use crate::error::CliError;

/// `format` of the `manifest.json` that marks a folder as a Lamella output.
pub const MANIFEST_FORMAT: &str = "lamella-manifest";
/// `format` of a web.json file Lamella wrote.
pub const WEB_FORMAT: &str = "lamella-web";

fn io_err(what: &str, p: &Path, e: std::io::Error) -> CliError {
    CliError::Io(format!("cannot {what} {}: {e}", p.display()))
}

/// Splits an output path into its folder and name. An existing path is resolved first, so that
/// `-o .` or a symlink names the real place.
fn split(path: &Path) -> Result<(PathBuf, OsString), CliError> {
    let resolved = match std::fs::canonicalize(path) {
        Ok(p) => p,
        Err(_) => path.to_path_buf(),
    };
    let name = resolved
        .file_name()
        .ok_or_else(|| {
            CliError::Input(format!("{} does not name a file or folder", path.display()))
        })?
        .to_os_string();
    let parent = resolved
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    Ok((parent, name))
}

/// Where an output goes: the resolved path, split into folder and name, with what the command
/// reads (never to be replaced) and whether `--force` was given.
#[derive(Debug, Clone)]
struct Place {
    path: PathBuf,
    parent: PathBuf,
    name: OsString,
    force: bool,
    inputs: Vec<PathBuf>,
}

impl Place {
    fn new(path: &Path, force: bool, inputs: &[&Path]) -> Result<Place, CliError> {
        let (parent, name) = split(path)?;
        Ok(Place {
            path: parent.join(&name),
            parent,
            name,
            force,
            inputs: inputs.iter().map(|p| p.to_path_buf()).collect(),
        })
    }
}

/// Refuses to replace a place that holds one of the command's inputs.
fn refuse_inputs_inside(target: &Path, inputs: &[&Path], what: &str) -> Result<(), CliError> {
    let Ok(t) = std::fs::canonicalize(target) else {
        return Ok(());
    };
    for input in inputs {
        if let Ok(i) = std::fs::canonicalize(input) {
            if i.starts_with(&t) && i != t {
                return Err(CliError::Input(format!(
                    "the output {what} {} contains the input {}; replacing it would delete the \
                     input (choose another -o)",
                    target.display(),
                    input.display()
                )));
            }
        }
    }
    Ok(())
}

/// A folder output: checked when the command starts, written as a whole at its end.
#[derive(Debug, Clone)]
pub struct FolderTarget(Place);

impl FolderTarget {
    /// Checks that `path` may be written (see the module docs); leftovers of killed runs are
    /// removed when the output is written, not before.
    /// `inputs` are the files the command reads; a folder holding one is never replaced.
    pub fn prepare(path: &Path, force: bool, inputs: &[&Path]) -> Result<Self, CliError> {
        let t = FolderTarget(Place::new(path, force, inputs)?);
        t.check(path)?;
        Ok(t)
    }

    /// The folder the output goes to.
    pub fn path(&self) -> &Path {
        &self.0.path
    }

    fn check(&self, shown: &Path) -> Result<(), CliError> {
        let meta = match std::fs::symlink_metadata(&self.0.path) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(io_err("inspect", shown, e)),
        };
        if !meta.is_dir() {
            return Err(CliError::Input(format!(
                "{} is an existing file, not a folder; refusing to replace it (choose another -o)",
                shown.display()
            )));
        }
        let inputs: Vec<&Path> = self.0.inputs.iter().map(PathBuf::as_path).collect();
        refuse_inputs_inside(&self.0.path, &inputs, "folder")?;
        let empty = std::fs::read_dir(&self.0.path)
            .map_err(|e| io_err("read", shown, e))?
            .next()
            .is_none();
        if empty || is_lamella_output(&self.0.path) {
            return Ok(());
        }
        if self.0.force {
            // Never the folder the user stands in, or one above it.
            if let Ok(cwd) = std::env::current_dir().and_then(std::fs::canonicalize) {
                if cwd.starts_with(&self.0.path) {
                    return Err(CliError::Input(format!(
                        "{} holds the working folder; --force does not replace it (choose \
                         another -o)",
                        shown.display()
                    )));
                }
            }
            return Ok(());
        }
        Err(CliError::Input(format!(
            "{} exists and is not a Lamella output folder (it is not empty, and has no Lamella \
             manifest.json listing every file in it); choose another folder, or pass --force \
             to replace it with all it contains",
            shown.display()
        )))
    }

    /// Writes `files` (paths relative to the folder) as the whole folder: into a temporary
    /// sibling, then swapped with the previous folder in one step, which is then removed.
    pub fn write(&self, files: &BTreeMap<String, Vec<u8>>) -> Result<(), CliError> {
        self.check(&self.0.path)?;
        clean_leftovers(&self.0.parent, &self.0.name, &self.0.path);
        for rel in files.keys() {
            let ok = Path::new(rel)
                .components()
                .all(|c| matches!(c, Component::Normal(_)));
            if !ok || rel.is_empty() {
                return Err(CliError::Io(format!(
                    "internal: bad output file name `{rel}`"
                )));
            }
        }
        std::fs::create_dir_all(&self.0.parent).map_err(|e| io_err("create", &self.0.parent, e))?;
        let tmp = sibling(&self.0.parent, &self.0.name, "tmp", std::process::id());
        let result = self.write_into(&tmp, files);
        if result.is_err() {
            let mut pending = lock();
            let _ = remove_path(&tmp);
            pending.retain(|p| p != &Pending::Remove(tmp.clone()));
        }
        result
    }

    fn write_into(&self, tmp: &Path, files: &BTreeMap<String, Vec<u8>>) -> Result<(), CliError> {
        {
            let mut pending = lock();
            pending.push(Pending::Remove(tmp.to_path_buf()));
            remove_path(tmp).map_err(|e| io_err("clear", tmp, e))?;
            std::fs::create_dir(tmp).map_err(|e| io_err("create", tmp, e))?;
            let marker = tmp.join(PARTIAL_MARKER);
            std::fs::write(&marker, b"").map_err(|e| io_err("write", &marker, e))?;
        }
        let half = files.len() / 2;
        for (k, (rel, bytes)) in files.iter().enumerate() {
            {
                let _pending = lock();
                let p = tmp.join(rel);
                if let Some(d) = p.parent() {
                    std::fs::create_dir_all(d).map_err(|e| io_err("create", d, e))?;
                }
                let mut f = std::fs::File::create(&p).map_err(|e| io_err("write", &p, e))?;
                f.write_all(bytes).map_err(|e| io_err("write", &p, e))?;
            }
            if k + 1 == half {
                pause_point("folder-half-written");
            }
        }
        {
            let _pending = lock();
            let marker = tmp.join(PARTIAL_MARKER);
            std::fs::remove_file(&marker).map_err(|e| io_err("remove", &marker, e))?;
        }
        pause_point("folder-written");
        let mut pending = lock();
        let previous = match std::fs::symlink_metadata(&self.0.path) {
            Err(_) => {
                std::fs::rename(tmp, &self.0.path)
                    .map_err(|e| io_err("rename into", &self.0.path, e))?;
                pending.retain(|p| p != &Pending::Remove(tmp.to_path_buf()));
                None
            }
            Ok(_) => Some(self.swap_in(tmp, &mut pending)?),
        };
        drop(pending);
        if let Some(old) = previous {
            pause_point("folder-swapped");
            let mut pending = lock();
            let removed = remove_path(&old);
            pending.retain(|p| !matches!(p, Pending::Restore { old: o, .. } if o == &old));
            if let Err(e) = removed {
                say(&format!(
                    "lamella: the new output is in place, but the previous one could not be \
                     removed from {}: {e}",
                    old.display()
                ));
            }
        }
        Ok(())
    }

    /// Puts the complete folder `tmp` in place of the existing one and returns where the
    /// previous folder now is (registered for removal). Called with the registry lock held.
    fn swap_in(&self, tmp: &Path, pending: &mut Vec<Pending>) -> Result<PathBuf, CliError> {
        use rustix::fs::{CWD, RenameFlags, renameat_with};
        let restore = |pending: &mut Vec<Pending>, old: &Path| {
            pending.retain(|p| p != &Pending::Remove(tmp.to_path_buf()));
            pending.push(Pending::Restore {
                old: old.to_path_buf(),
                target: self.0.path.clone(),
            });
        };
        match renameat_with(CWD, tmp, CWD, &self.0.path, RenameFlags::EXCHANGE) {
            Ok(()) => {
                restore(pending, tmp);
                return Ok(tmp.to_path_buf());
            }
            Err(e) if e == rustix::io::Errno::INVAL || e == rustix::io::Errno::NOSYS => {}
            Err(e) => return Err(io_err("swap in", &self.0.path, e.into())),
        }
        // No atomic exchange here: two renames back to back. A signal waits for the lock, so
        // only SIGKILL can fall between them; the next run then restores the previous folder.
        let old = sibling(&self.0.parent, &self.0.name, "old", std::process::id());
        std::fs::rename(&self.0.path, &old).map_err(|e| io_err("move aside", &self.0.path, e))?;
        if let Err(e) = std::fs::rename(tmp, &self.0.path) {
            let _ = std::fs::rename(&old, &self.0.path);
            return Err(io_err("rename into", &self.0.path, e));
        }
        restore(pending, &old);
        Ok(old)
    }
}

/// A single-file output (a web.json), checked at the start and written atomically.
#[derive(Debug, Clone)]
pub struct FileTarget(Place);

impl FileTarget {
    /// Checks that `path` may be written (see the module docs); leftovers of killed runs are
    /// removed when the output is written, not before.
    pub fn prepare(path: &Path, force: bool, inputs: &[&Path]) -> Result<Self, CliError> {
        let t = FileTarget(Place::new(path, force, inputs)?);
        if path.as_os_str().to_string_lossy().ends_with('/') {
            return Err(CliError::Input(format!(
                "{} ends with `/` and so names a folder; -o names the file to write",
                path.display()
            )));
        }
        t.check(path)?;
        Ok(t)
    }

    fn check(&self, shown: &Path) -> Result<(), CliError> {
        let meta = match std::fs::symlink_metadata(&self.0.path) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(io_err("inspect", shown, e)),
        };
        if meta.is_dir() {
            return Err(CliError::Input(format!(
                "{} is a folder; -o names the file to write (e.g. {}/web.json)",
                shown.display(),
                shown.display()
            )));
        }
        if !meta.is_file() {
            return Err(CliError::Input(format!(
                "{} exists and is not a regular file; refusing to replace it",
                shown.display()
            )));
        }
        if json_format_is(&self.0.path, WEB_FORMAT) {
            return Ok(());
        }
        let is_input = self.0.inputs.iter().any(|i| {
            matches!((std::fs::canonicalize(i), std::fs::canonicalize(&self.0.path)),
                (Ok(a), Ok(b)) if a == b)
        });
        if is_input {
            return Err(CliError::Input(format!(
                "{} is the input of this command; refusing to overwrite it (choose another -o)",
                shown.display()
            )));
        }
        if self.0.force {
            return Ok(());
        }
        Err(CliError::Input(format!(
            "{} exists and is not a web.json written by Lamella; choose another file, or pass \
             --force to overwrite it",
            shown.display()
        )))
    }

    /// Writes `bytes` through a temporary sibling renamed into place at the end.
    pub fn write(&self, bytes: &[u8]) -> Result<(), CliError> {
        self.check(&self.0.path)?;
        clean_leftovers(&self.0.parent, &self.0.name, &self.0.path);
        std::fs::create_dir_all(&self.0.parent).map_err(|e| io_err("create", &self.0.parent, e))?;
        let tmp = sibling(&self.0.parent, &self.0.name, "tmp", std::process::id());
        let result = (|| {
            {
                let mut pending = lock();
                pending.push(Pending::Remove(tmp.clone()));
                let mut f = std::fs::File::create(&tmp).map_err(|e| io_err("write", &tmp, e))?;
                f.write_all(bytes)
                    .and_then(|()| f.sync_all())
                    .map_err(|e| io_err("write", &tmp, e))?;
            }
            pause_point("file-written");
            let mut pending = lock();
            std::fs::rename(&tmp, &self.0.path)
                .map_err(|e| io_err("rename into", &self.0.path, e))?;
            pending.retain(|p| p != &Pending::Remove(tmp.clone()));
            Ok(())
        })();
        if result.is_err() {
            let mut pending = lock();
            let _ = remove_path(&tmp);
            pending.retain(|p| p != &Pending::Remove(tmp.clone()));
        }
        result
    }
}
