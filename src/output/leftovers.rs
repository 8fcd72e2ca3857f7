//! Temporary siblings of an output, what marks a folder as Lamella's, and the cleanup of what a
//! killed run left behind. Only what is recognisably Lamella's own is ever removed.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use super::guard::remove_path;
use super::say;
use super::target::MANIFEST_FORMAT;

/// Name of the marker file a temporary output folder gets first of all (and loses once it is
/// complete): a leftover folder is removed only if it holds the marker or a Lamella manifest.
pub(super) const PARTIAL_MARKER: &str = ".lamella-partial";

/// How every web.json Lamella writes begins: a leftover temporary file is removed only if it is
/// empty or begins so.
const WEB_PREFIX: &[u8] = b"{\n  \"format\": \"lamella-web\"";

/// The JSON value at `path` when it is a regular file of at most 64 MiB (a manifest or web).
fn read_json(path: &Path) -> Option<serde_json::Value> {
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() || meta.len() > 64 << 20 {
        return None;
    }
    serde_json::from_slice(&std::fs::read(path).ok()?).ok()
}

/// True when the JSON file at `path` has `"format": format`.
pub(super) fn json_format_is(path: &Path, format: &str) -> bool {
    read_json(path)
        .and_then(|v| {
            v.get("format")
                .and_then(|f| f.as_str())
                .map(|f| f == format)
        })
        .unwrap_or(false)
}

/// True when `dir` holds an earlier Lamella output and nothing else: a Lamella manifest that
/// lists every file in the folder. A file a user put there (notes, a marked-up PDF) makes it
/// the user's folder again.
pub(super) fn is_lamella_output(dir: &Path) -> bool {
    let Some(m) = read_json(&dir.join("manifest.json")) else {
        return false;
    };
    if m.get("format").and_then(|f| f.as_str()) != Some(MANIFEST_FORMAT) {
        return false;
    }
    let listed: std::collections::BTreeSet<&str> = m["files"]
        .as_array()
        .map(|a| a.iter().filter_map(|f| f["path"].as_str()).collect())
        .unwrap_or_default();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            return false;
        };
        for e in entries.filter_map(Result::ok) {
            let p = e.path();
            match e.file_type() {
                Ok(t) if t.is_dir() => stack.push(p),
                Ok(t) if t.is_file() => {
                    let Ok(rel) = p.strip_prefix(dir) else {
                        return false;
                    };
                    let rel = rel.to_string_lossy();
                    if rel != "manifest.json" && !listed.contains(rel.as_ref()) {
                        return false;
                    }
                }
                _ => return false,
            }
        }
    }
    true
}

/// True when a leftover found beside the target is recognisably Lamella's own.
fn is_our_leftover(path: &Path) -> bool {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => {
            path.join(PARTIAL_MARKER).is_file()
                || json_format_is(&path.join("manifest.json"), MANIFEST_FORMAT)
        }
        Ok(m) if m.is_file() => {
            let mut head = [0u8; 32];
            let n = std::fs::File::open(path)
                .and_then(|mut f| std::io::Read::read(&mut f, &mut head))
                .ok();
            match n {
                Some(0) => true,
                Some(n) => WEB_PREFIX.starts_with(&head[..n]) || head[..n].starts_with(WEB_PREFIX),
                None => false,
            }
        }
        _ => false,
    }
}

/// The target's name as it appears in its temporary siblings: cut to 200 bytes (at a character
/// boundary), so that a name near the 255-byte limit still leaves room for the suffix.
fn short_name(name: &OsString) -> String {
    let full = name.to_string_lossy();
    let mut end = full.len().min(200);
    while !full.is_char_boundary(end) {
        end -= 1;
    }
    full[..end].to_string()
}

/// The temporary sibling of `name` for process `pid` (`.NAME.lamella-tmp-PID`), or the previous
/// output moved aside (`.NAME.lamella-old-PID`, only where folders cannot be exchanged).
pub(super) fn sibling(parent: &Path, name: &OsString, kind: &str, pid: u32) -> PathBuf {
    parent.join(format!(".{}.lamella-{kind}-{pid}", short_name(name)))
}

/// Removes the temporary siblings of `name` left by processes that no longer run, and puts a
/// previous output back where a killed run had moved it aside. Says what it did on stderr.
/// Anything else, a user's file that happens to match the pattern included, is left alone.
pub(super) fn clean_leftovers(parent: &Path, name: &OsString, target: &Path) {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    let prefix = format!(".{}.lamella-", short_name(name));
    let me = std::process::id();
    let mut found: Vec<(PathBuf, String, u32)> = entries
        .filter_map(Result::ok)
        .filter_map(|e| {
            let file = e.file_name().to_string_lossy().to_string();
            let rest = file.strip_prefix(&prefix)?;
            let (kind, pid) = rest.split_once('-')?;
            let pid: u32 = pid.parse().ok()?;
            (matches!(kind, "tmp" | "old") && pid != me).then(|| (e.path(), kind.to_string(), pid))
        })
        .filter(|(p, _, pid)| !Path::new(&format!("/proc/{pid}")).exists() && is_our_leftover(p))
        .collect();
    found.sort();
    for (path, kind, pid) in found {
        if kind == "old" && std::fs::symlink_metadata(target).is_err() {
            if std::fs::rename(&path, target).is_ok() {
                say(&format!(
                    "lamella: restored {} from {} (left by process {pid}, which was killed \
                     while replacing it)",
                    target.display(),
                    path.display()
                ));
            }
            continue;
        }
        match remove_path(&path) {
            Ok(()) => say(&format!(
                "lamella: removed {}, left by an interrupted run (process {pid})",
                path.display()
            )),
            Err(e) => say(&format!(
                "lamella: could not remove {}, left by an interrupted run: {e}",
                path.display()
            )),
        }
    }
}
