//! Cargo as the chores run it: the workspace root, its target directory, cargo commands and
//! their output. A leaf: it knows no verb.

use std::path::{Path, PathBuf};
use std::process::Command;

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

/// Cargo in the workspace `root`, without what `cargo run` told this xtask about itself
/// ([`RUN_ENV`]).
pub fn cargo(root: &Path) -> Command {
    let mut c = Command::new(program());
    c.current_dir(root);
    for (key, _) in std::env::vars_os() {
        if key.to_str().is_some_and(is_run_env) {
            c.env_remove(key);
        }
    }
    c
}

/// What `cargo run` sets for the program it runs (here: xtask's manifest, package and binary).
/// A cargo started with them sees them too, and build scripts that declare
/// `rerun-if-env-changed=CARGO_MANIFEST_DIR` (ring's does) would then be run again, with all
/// that depends on them rebuilt, and again by the next cargo run from a shell.
const RUN_ENV: &[&str] = &[
    "CARGO_MANIFEST_DIR",
    "CARGO_MANIFEST_PATH",
    "CARGO_CRATE_NAME",
    "CARGO_BIN_NAME",
    "CARGO_PRIMARY_PACKAGE",
    "OUT_DIR",
];

fn is_run_env(key: &str) -> bool {
    RUN_ENV.contains(&key) || key.starts_with("CARGO_PKG_")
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

/// The last `n` lines of a program's output, where what went wrong is.
pub fn last_lines(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cargo_runs_without_what_cargo_run_told_xtask() {
        assert!(is_run_env("CARGO_MANIFEST_DIR"));
        assert!(is_run_env("CARGO_PKG_VERSION_MAJOR"));
        assert!(!is_run_env("CARGO_TARGET_DIR"));
        assert!(!is_run_env("CARGO_HOME"));
        assert!(!is_run_env("CARGO_INCREMENTAL"));
        // This test runs under cargo, which set CARGO_MANIFEST_DIR for it.
        let c = cargo(Path::new("."));
        assert!(c
            .get_envs()
            .any(|(k, v)| k == "CARGO_MANIFEST_DIR" && v.is_none()));
    }

    #[test]
    fn last_lines_keeps_the_end() {
        assert_eq!(last_lines("a\nb\r\nc\n", 2), "b\nc");
        assert_eq!(last_lines("a\nb", 5), "a\nb");
        assert_eq!(last_lines("", 3), "");
    }
}
