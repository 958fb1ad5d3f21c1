//! Files and folders as the chores handle them: a plain recursive copy and the workspace's
//! binaries. A leaf: it knows no verb.

use std::path::Path;

use anyhow::{Context, Result};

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
