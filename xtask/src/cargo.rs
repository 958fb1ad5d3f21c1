//! Cargo as the chores run it: the workspace root, its target directory, cargo commands in this
//! workspace or another one, and their output. A leaf: it knows no verb.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use anyhow::{bail, Context, Result};

/// The workspace root (xtask lives one level below it).
pub fn root() -> PathBuf {
    let mut root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    root.pop();
    root
}

/// The cargo that runs this xtask (`CARGO`, which cargo sets for `cargo run`), else `cargo`.
pub fn program() -> PathBuf {
    std::env::var_os("CARGO").map_or_else(|| "cargo".into(), PathBuf::from)
}

/// The rustc that cargo uses (`RUSTC`), else `rustc` (rustup's proxy picks the toolchain cargo
/// runs with).
pub fn rustc() -> PathBuf {
    std::env::var_os("RUSTC").map_or_else(|| "rustc".into(), PathBuf::from)
}

/// Cargo in the workspace `root`.
pub fn cargo(root: &Path) -> Command {
    let mut c = Command::new(program());
    c.current_dir(root);
    c
}

/// Cargo in the workspace `dir`, building into `target`: another workspace laid out like this one
/// (the starter, a grading workspace) needs a target of its own, because cargo names a workspace
/// member's artifacts by its path relative to the workspace and decides freshness by file times.
/// The assets are the ones beside the sources, not the ones compiled into the last irg-core built
/// there.
pub fn cargo_in(dir: &Path, target: &Path) -> Command {
    let mut c = cargo(dir);
    c.env("CARGO_TARGET_DIR", target).env("IRG_ASSETS", dir);
    c
}

/// Where cargo puts build outputs (`CARGO_TARGET_DIR` or `target/`).
pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from)
}

/// Runs `command` with the terminal's streams; an error names it and how it ended.
pub fn run(mut command: Command) -> Result<()> {
    let status = command
        .status()
        .with_context(|| format!("cannot run {command:?}"))?;
    if !status.success() {
        bail!("{command:?} failed ({status})");
    }
    Ok(())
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

/// The last `n` lines of a program's output, where what went wrong is.
pub fn last_lines(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_lines_keeps_the_end() {
        assert_eq!(last_lines("a\nb\r\nc\n", 2), "b\nc");
        assert_eq!(last_lines("a\nb", 5), "a\nb");
        assert_eq!(last_lines("", 3), "");
    }
}
