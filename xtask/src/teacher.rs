//! What only the teacher's verbs share (starter-check, grade, grade-check, gallery): cargo in
//! another workspace, scratch folders, commands that must succeed, and ids as the grader's
//! reports show them. A leaf, and
//! left out of the student's copy with the verbs that use it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use anyhow::{bail, Context, Result};
use unicode_normalization::UnicodeNormalization as _;

use crate::cargo::last_lines;

/// The rustc that cargo uses (`RUSTC`), else `rustc` (rustup's proxy picks the toolchain cargo
/// runs with).
pub fn rustc() -> PathBuf {
    std::env::var_os("RUSTC").map_or_else(|| "rustc".into(), PathBuf::from)
}

/// Cargo in the workspace `dir`, building into `target`: another workspace laid out like this one
/// (the starter, a grading workspace) needs a target of its own, because cargo names a workspace
/// member's artifacts by its path relative to the workspace and decides freshness by file times.
/// The assets are the ones beside the sources, not the ones compiled into the last irg-core built
/// there.
pub fn cargo_in(dir: &Path, target: &Path) -> Command {
    let mut c = crate::cargo::cargo(dir);
    c.env("CARGO_TARGET_DIR", target).env("IRG_ASSETS", dir);
    c
}

/// `cargo metadata`'s JSON of the workspace `root` (`deps`: with its dependencies too).
fn metadata(root: &Path, deps: bool) -> Result<serde_json::Value> {
    let mut c = crate::cargo::cargo(root);
    c.args(["metadata", "--format-version", "1", "--locked"]);
    if !deps {
        c.arg("--no-deps");
    }
    let output = checked(c, "cargo metadata")?;
    serde_json::from_slice(&output.stdout).context("cargo metadata's JSON")
}

/// The names of the packages of `metadata` that pass `keep`.
fn package_names(
    metadata: &serde_json::Value,
    keep: impl Fn(&serde_json::Value) -> bool,
) -> Vec<String> {
    let mut names: Vec<String> = metadata["packages"]
        .as_array()
        .into_iter()
        .flatten()
        .filter(|p| keep(p))
        .filter_map(|p| p["name"].as_str().map(str::to_string))
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The workspace's own packages: what a workspace laid out like this one builds itself.
pub fn members(root: &Path) -> Result<Vec<String>> {
    Ok(package_names(&metadata(root, false)?, |_| true))
}

/// Build-time crates with which a build script finds or builds native code on the system it runs
/// on.
const PROBES: &[&str] = &["pkg-config", "cc", "bindgen", "cmake", "vcpkg"];

/// The dependencies whose builds look at the system they run on: a `links` key, or a build
/// script that uses one of [`PROBES`] (russimp-sys, x11-dl, openssl-sys, ring, ...).
pub fn system_crates(root: &Path) -> Result<Vec<String>> {
    Ok(package_names(&metadata(root, true)?, |p| {
        !p["links"].is_null()
            || p["dependencies"].as_array().into_iter().flatten().any(|d| {
                d["kind"] == "build" && d["name"].as_str().is_some_and(|n| PROBES.contains(&n))
            })
    }))
}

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

/// Runs `command` capturing its output; when it fails, the error is `what` with the last lines of
/// both streams.
pub fn checked(mut command: Command, what: &str) -> Result<Output> {
    let output = command
        .output()
        .with_context(|| format!("cannot run {what}"))?;
    if !output.status.success() {
        bail!(
            "{what} failed ({}):\n{}\n\n{}",
            output.status,
            last_lines(&String::from_utf8_lossy(&output.stdout), 60),
            last_lines(&String::from_utf8_lossy(&output.stderr), 60)
        );
    }
    Ok(output)
}

/// `text` without control characters (escape codes, newlines, bidirectional overrides), for a
/// terminal line or a one-line field.
pub fn printable(text: &str) -> String {
    text.chars()
        .filter(|c| !c.is_control() && !is_bidi_control(*c))
        .collect()
}

/// `text` without control characters but its line breaks and tabs, for a message shown as a
/// block.
pub fn printable_keeping_lines(text: &str) -> String {
    text.chars()
        .filter(|c| matches!(c, '\n' | '\t') || (!c.is_control() && !is_bidi_control(*c)))
        .collect()
}

/// The characters that reorder what follows them on screen (a name could show as another).
fn is_bidi_control(c: char) -> bool {
    matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{200e}' | '\u{200f}')
}

/// The key under which two folder names are one folder on a case-insensitive, normalising file
/// system.
pub fn folded(folder: &str) -> String {
    folder.nfc().collect::<String>().to_lowercase()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ids::folder;

    #[test]
    fn one_folder_on_windows_and_macos_is_one_key() {
        assert_eq!(folded(&folder("ANA")), folded(&folder("ana")));
        assert_eq!(folded(&folder("c\u{30c}")), folded(&folder("\u{10c}")));
    }

    #[test]
    fn printable_text_has_no_escape_codes_or_reordering() {
        assert_eq!(printable("ana\u{1b}[2J\r\nmarko"), "ana[2Jmarko");
        assert_eq!(printable("abc\u{202e}fdp.exe"), "abcfdp.exe");
    }
}
