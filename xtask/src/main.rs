//! Project chores, run as `cargo xtask <command>` (the alias lives in .cargo/config.toml).
//!
//! - `dist`: the template's post-build copy, done properly: release binaries, each in
//!   `dist/<bin>/` with `shaders/` and `resources/` beside it, so it runs from any directory.
//! - `gen-resources`: regenerates `resources/` deterministically.
//! - `bless`: rewrites the golden images from the current rendering (never under CI).
//! - `doctor`: what OpenGL this machine offers and which system packages are missing.
//! - `bench`: the benchmarks, each printing its ratio against a baseline measured in the same run.
//! - `soak`: every 3D lab for 10,000 headless frames with all its controls switched; memory,
//!   live GL objects and GL errors must stay flat.
//! - `starter OUT [--labs a,b]`: the students' workspace, made from this one. // teacher only
//! - `starter-check`: the starter builds, runs, and fails its tests where work is left. // teacher only

mod course; // teacher only
mod doctor;
mod gen_resources;
mod starter; // teacher only
mod starter_check; // teacher only

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{bail, Context, Result};

const USAGE: &str = concat!(
    "usage: cargo xtask <dist [BIN...] | gen-resources | bless | doctor | bench | soak",
    " | starter OUT [--labs vjezba1,vjezba2] | starter-check", // teacher only
    ">"
);

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("dist") => dist(&args[1..]),
        Some("gen-resources") => gen_resources::run(&root()),
        Some("bless") => bless(),
        Some("doctor") => doctor::run(&root()),
        Some("bench") => bench(),
        Some("soak") => soak(),
        Some("starter") => starter::run(&root(), &args[1..]), // teacher only
        Some("starter-check") => starter_check::run(&root()), // teacher only
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root (xtask lives one level below it).
fn root() -> PathBuf {
    let mut root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    root.pop();
    root
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    c.current_dir(root());
    c
}

fn run(mut command: Command) -> Result<()> {
    let status = command
        .status()
        .with_context(|| format!("cannot run {command:?}"))?;
    if !status.success() {
        bail!("{command:?} failed ({status})");
    }
    Ok(())
}

/// Binary crates: every `crates/<name>` with a `src/main.rs`.
fn binaries(root: &Path) -> Result<Vec<String>> {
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

fn copy_dir(from: &Path, to: &Path) -> Result<()> {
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

/// Where cargo puts build outputs (`CARGO_TARGET_DIR` or `target/`).
fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from)
}

/// Builds the release binaries (all, or those named) and lays each out in `dist/<bin>/`.
fn dist(only: &[String]) -> Result<()> {
    let root = root();
    let all = binaries(&root)?;
    let bins: Vec<String> = if only.is_empty() {
        all.clone()
    } else {
        only.to_vec()
    };
    if let Some(unknown) = bins.iter().find(|b| !all.contains(b)) {
        bail!(
            "`{unknown}` is not a binary of this workspace (known: {})",
            all.join(", ")
        );
    }
    let mut build = cargo();
    build.args(["build", "--release"]);
    for bin in &bins {
        build.args(["-p", bin]);
    }
    run(build)?;
    let dist = root.join("dist");
    let release = target_dir(&root).join("release");
    for bin in &bins {
        let exe = format!("{bin}{}", std::env::consts::EXE_SUFFIX);
        let out = dist.join(bin);
        if out.exists() {
            std::fs::remove_dir_all(&out).with_context(|| format!("clearing {}", out.display()))?;
        }
        std::fs::create_dir_all(&out)?;
        std::fs::copy(release.join(&exe), out.join(&exe))
            .with_context(|| format!("copying {exe}"))?;
        copy_dir(&root.join("shaders"), &out.join("shaders"))?;
        copy_dir(&root.join("resources"), &out.join("resources"))?;
        println!("dist/{bin}/{exe}");
    }
    println!("Each folder runs from any working directory: the binary finds shaders/ and resources/ beside itself.");
    Ok(())
}

fn bless() -> Result<()> {
    if std::env::var_os("CI").is_some() {
        bail!("refusing to bless golden images under CI");
    }
    let mut test = cargo();
    test.args(["test", "--workspace"]).env("IRG_BLESS", "1");
    run(test)?;
    println!("Golden images rewritten in tests/golden/. Look at every changed PNG before committing (git status).");
    Ok(())
}

/// The labs' ignored `soak` tests at the full frame count (`IRG_SOAK_FRAMES` overrides it).
fn soak() -> Result<()> {
    let mut test = cargo();
    // Debug, as `cargo test`: the build is already there, overflow checks and debug assertions
    // stay on for 10,000 frames, and the frame time is llvmpipe's (optimised C) either way.
    test.args([
        "test",
        "--workspace",
        "--test",
        "soak",
        "--",
        "--ignored",
        "--nocapture",
    ]);
    // A soak that skips for want of OpenGL would prove nothing.
    test.env("CI", "1");
    run(test)
}

fn bench() -> Result<()> {
    let mut criterion = cargo();
    criterion.args(["bench", "-p", "irg-core", "-p", "vjezba2"]);
    run(criterion)?;
    let mut frames = cargo();
    frames.args([
        "test",
        "--release",
        "--workspace",
        "--",
        "--ignored",
        "--nocapture",
        "frame_time",
    ]);
    run(frames)?;
    let mut instances = cargo();
    instances.args([
        "run",
        "--release",
        "-p",
        "vjezba5a",
        "--example",
        "instances",
    ]);
    run(instances)
}
