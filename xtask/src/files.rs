//! Files and folders as the chores handle them: a scratch folder that cleans up after itself, a
//! plain recursive copy, and the workspace's binaries. A leaf: it knows no verb.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// A scratch folder removed when dropped, also when a check fails half-way.
pub struct Scratch(pub PathBuf);

impl Scratch {
    /// A new, empty folder `name-<pid>` in the system's temporary folder.
    pub fn new(name: &str) -> Result<Scratch> {
        let dir = std::env::temp_dir().join(format!("{name}-{}", std::process::id()));
        if dir.exists() {
            std::fs::remove_dir_all(&dir).with_context(|| format!("clearing {}", dir.display()))?;
        }
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        Ok(Scratch(dir))
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Copies the folder `from` into `to` (created), recursively. Symbolic links are followed: this
/// is for the project's own trees, never for a student's hand-in (`grade::submission` copies
/// those).
pub fn copy_dir(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to).with_context(|| format!("creating {}", to.display()))?;
    for entry in std::fs::read_dir(from).with_context(|| format!("reading {}", from.display()))? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target).with_context(|| {
                format!("copying {} to {}", entry.path().display(), target.display())
            })?;
        }
    }
    Ok(())
}

/// Binary crates: every `crates/<name>` with a `src/main.rs`, sorted.
pub fn binaries(root: &Path) -> Result<Vec<String>> {
    let mut bins = Vec::new();
    for entry in std::fs::read_dir(root.join("crates")).context("reading crates/")? {
        let path = entry?.path();
        if path.join("src/main.rs").is_file() {
            if let Some(name) = path.file_name().and_then(|n| n.to_str()) {
                bins.push(name.to_string());
            }
        }
    }
    bins.sort();
    Ok(bins)
}
