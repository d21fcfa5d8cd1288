//! Putting the emitted crate on disk: write only what changed, atomically; or, in check mode,
//! write nothing and list what is out of date.

use std::path::{Path, PathBuf};

use super::Generated;

/// What a write or check found.
#[derive(Debug, Default, PartialEq, Eq)]
pub struct Outcome {
    /// Files whose contents differ from (or are missing in) the directory.
    pub stale: Vec<PathBuf>,
    /// Files in the crate directory that the generator does not produce.
    pub extra: Vec<PathBuf>,
    /// Files written (write mode).
    pub written: Vec<PathBuf>,
}

/// Files under `dir` (recursively, skipping `target/`), relative, sorted.
fn existing_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    if !dir.exists() {
        return Ok(out);
    }
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d)? {
            let path = entry?.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "target") {
                    stack.push(path);
                }
            } else if let Ok(rel) = path.strip_prefix(dir) {
                out.push(rel.to_path_buf());
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Writes `contents` to `path` through a temporary file in the same directory and a rename, so
/// a reader never sees half a file.
fn write_atomically(path: &Path, contents: &str) -> std::io::Result<()> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)?;
    }
    let tmp = path.with_extension(format!(
        "{}.mmgen-tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    std::fs::write(&tmp, contents)?;
    std::fs::rename(&tmp, path)
}

/// Compares the crate with `out_dir/<crate name>/`; unless `check`, brings the directory up to
/// date (writing only changed files and removing files it does not produce).
///
/// # Errors
/// Any I/O error reading or writing the directory.
pub fn ensure_crate(
    generated: &Generated,
    out_dir: &Path,
    check: bool,
) -> std::io::Result<Outcome> {
    let dir = out_dir.join(&generated.crate_name);
    let mut outcome = Outcome::default();
    for file in &generated.files {
        let path = dir.join(&file.path);
        let current = std::fs::read_to_string(&path).ok();
        if current.as_deref() != Some(file.contents.as_str()) {
            outcome.stale.push(path.clone());
            if !check {
                write_atomically(&path, &file.contents)?;
                outcome.written.push(path);
            }
        }
    }
    let produced: Vec<PathBuf> = generated
        .files
        .iter()
        .map(|f| PathBuf::from(&f.path))
        .collect();
    for rel in existing_files(&dir)? {
        if !produced.contains(&rel) {
            let path = dir.join(&rel);
            if !check {
                std::fs::remove_file(&path)?;
            }
            outcome.extra.push(path);
        }
    }
    Ok(outcome)
}
