//! Project chores, run as `cargo xtask <command>` (the alias lives in .cargo/config.toml).
//!
//! - `dist`: the template's post-build copy, done properly: release binaries, each in
//!   `dist/<bin>/` with `shaders/` and `resources/` beside it, so it runs from any directory.
//! - `gen-resources`: regenerates `resources/` deterministically.
//! - `bless`: rewrites the golden images from the current rendering (never under CI).
//! - `doctor`: what OpenGL this machine offers and which system packages are missing.
//! - `cross-check`: clippy for Windows and Apple Silicon macOS from Linux (no linking).
//! - `bench`: the benchmarks, each printing its ratio against a baseline measured in the same run.
//! - `soak`: every 3D lab for 10,000 headless frames with all its controls switched; memory,
//!   live GL objects and GL errors must stay flat.
//! - `starter OUT [--labs a,b]`: the students' workspace, made from this one. // teacher only
//! - `starter-check`: the starter builds, runs, and fails its tests where work is left. // teacher only
//! - `grade --lab LAB SUBMISSION...`: a class's hand-ins of one lab graded, with reports. // teacher only
//! - `grade-check`: the grader grades crafted hand-ins as it must. // teacher only
//! - `gallery [--check]`: every lab's scenarios rendered into `docs/gallery/` (or checked). // teacher only

mod course; // teacher only
mod cross_check;
mod doctor;
mod gallery; // teacher only
mod gen_resources;
mod grade; // teacher only
mod scenario; // teacher only
mod starter; // teacher only
mod starter_check; // teacher only

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{bail, Context, Result};

const USAGE: &str = concat!(
    "usage: cargo xtask <dist [BIN...] | gen-resources | bless | doctor | cross-check | bench | soak",
    " | starter OUT [--labs vjezba1,vjezba2] | starter-check", // teacher only
    " | gallery [--check]",                                    // teacher only
    " | grade --lab LAB SUBMISSION... [--out DIR] [--jobs N] | grade-check", // teacher only
    ">"
);

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("dist") => dist(&args[1..]),
        Some("gen-resources") => gen_resources::run(&root()),
        Some("bless") => bless(),
        Some("doctor") => doctor::run(&root()),
        Some("cross-check") => cross_check::run(&root()),
        Some("bench") => bench(),
        Some("soak") => soak(),
        Some("starter") => starter::run(&root(), &args[1..]), // teacher only
        Some("starter-check") => starter_check::run(&root()), // teacher only
        Some("gallery") => gallery::run(&root(), &args[1..]), // teacher only
        Some("grade") => grade::run(&root(), &args[1..]),     // teacher only
        Some("grade-check") => grade::check::run(&root()),    // teacher only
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

/// Builds the release binaries (all, or those named) and lays each out in `dist/<bin>/`, with
/// the dynamic libraries it needs from build scripts beside it: on Windows and macOS russimp's
/// `prebuilt` links assimp dynamically from its download (`assimp.dll`, `libassimp*.dylib`), and
/// outside `cargo run` nothing else tells the system where that is.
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
    let dist = root.join("dist");
    for bin in &bins {
        let built = build_release(bin)?;
        let out = dist.join(bin);
        if out.exists() {
            std::fs::remove_dir_all(&out).with_context(|| format!("clearing {}", out.display()))?;
        }
        std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
        for file in std::iter::once(&built.exe).chain(&built.libraries) {
            let name = file
                .file_name()
                .with_context(|| format!("{} has no file name", file.display()))?;
            let target = out.join(name);
            std::fs::copy(file, &target)
                .with_context(|| format!("copying {} to {}", file.display(), target.display()))?;
        }
        copy_dir(&root.join("shaders"), &out.join("shaders"))?;
        copy_dir(&root.join("resources"), &out.join("resources"))?;
        println!("{}", out.display());
    }
    println!("Each folder runs from any working directory: the binary finds shaders/ and resources/ (on Windows and macOS also assimp's library) beside itself.");
    Ok(())
}

/// A release binary and the dynamic libraries from build scripts that it loads at start.
#[derive(Debug, Default, PartialEq)]
struct Built {
    exe: PathBuf,
    libraries: Vec<PathBuf>,
}

/// Builds one binary in release mode and reads from cargo's messages where it and the build
/// scripts' libraries are, so `CARGO_TARGET_DIR`, `--target` set in a config or
/// `CARGO_BUILD_TARGET` (an Apple Silicon Mac building for x86_64) all land in the same layout.
fn build_release(bin: &str) -> Result<Built> {
    let mut build = cargo();
    build.args([
        "rustc",
        "--release",
        "-p",
        bin,
        "--bin",
        bin,
        "--message-format=json-render-diagnostics",
    ]);
    if cfg!(target_os = "macos") {
        // The prebuilt libassimp's install name is `@rpath/...`: without an rpath the binary only
        // finds it under `cargo run`, which sets DYLD_FALLBACK_LIBRARY_PATH. `cargo rustc` passes
        // this to the binary's own link alone, so no dependency is rebuilt for it.
        build.args(["--", "-C", "link-arg=-Wl,-rpath,@executable_path"]);
    }
    build.stderr(std::process::Stdio::inherit());
    let output = build
        .output()
        .with_context(|| format!("cannot run {build:?}"))?;
    if !output.status.success() {
        bail!("{build:?} failed ({})", output.status);
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let mut built = built_from_messages(&stdout, bin)?;
    let mut libraries = Vec::new();
    for dir in std::mem::take(&mut built.libraries) {
        libraries.extend(dynamic_libraries(&dir)?);
    }
    built.libraries = libraries;
    Ok(built)
}

/// From cargo's JSON messages: the executable of `bin`, and (in `libraries`) every link search
/// folder that a build script put inside its own `OUT_DIR`. Folders outside it are the system's
/// (russimp-sys adds Homebrew's `lib/` on a Mac), whose libraries a dist must not carry.
fn built_from_messages(messages: &str, bin: &str) -> Result<Built> {
    let mut exe = None;
    let mut folders = Vec::new();
    for line in messages.lines().filter(|l| l.starts_with('{')) {
        let message: serde_json::Value = serde_json::from_str(line)
            .with_context(|| format!("cargo printed a message that is not JSON: {line}"))?;
        match message["reason"].as_str() {
            Some("compiler-artifact")
                if message["target"]["name"] == bin
                    && message["target"]["kind"]
                        .as_array()
                        .is_some_and(|k| k.iter().any(|k| k == "bin")) =>
            {
                exe = message["executable"].as_str().map(PathBuf::from);
            }
            Some("build-script-executed") => {
                let Some(out_dir) = message["out_dir"].as_str().map(Path::new) else {
                    continue;
                };
                let paths = message["linked_paths"].as_array().into_iter().flatten();
                for path in paths.filter_map(|p| p.as_str()).map(search_folder) {
                    if path.starts_with(out_dir) && !folders.contains(&path) {
                        folders.push(path);
                    }
                }
            }
            _ => {}
        }
    }
    let exe = exe.with_context(|| format!("cargo built no executable named `{bin}`"))?;
    Ok(Built {
        exe,
        libraries: folders,
    })
}

/// A `cargo:rustc-link-search` value without its `KIND=` (the kinds cargo knows; a Windows path
/// has a `:` but an `=` only in a folder name, which is then kept).
fn search_folder(value: &str) -> PathBuf {
    let path = ["native=", "dependency=", "crate=", "framework=", "all="]
        .iter()
        .find_map(|kind| value.strip_prefix(kind))
        .unwrap_or(value);
    PathBuf::from(path)
}

/// The dynamic libraries of this system's kind (`.dll`, `.dylib`, `.so`) directly in `dir`,
/// sorted; a folder that does not exist has none.
fn dynamic_libraries(dir: &Path) -> Result<Vec<PathBuf>> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(Vec::new());
    };
    let mut libraries = Vec::new();
    for entry in entries {
        let path = entry
            .with_context(|| format!("reading {}", dir.display()))?
            .path();
        let is_library = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case(std::env::consts::DLL_EXTENSION));
        if is_library && path.is_file() {
            libraries.push(path);
        }
    }
    libraries.sort();
    Ok(libraries)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Messages as cargo prints them, trimmed to the fields `dist` reads: a build script whose
    /// search paths are one inside its OUT_DIR and one of the system's, the binary, and a library.
    fn messages(out_dir: &str, system: &str, exe: &str) -> String {
        let json = |s: &str| serde_json::to_string(s).unwrap();
        [
            r#"{"reason":"compiler-artifact","target":{"name":"irg_core","kind":["lib"]},"executable":null}"#.to_string(),
            format!(
                r#"{{"reason":"build-script-executed","package_id":"russimp-sys","linked_paths":[{},{}],"out_dir":{}}}"#,
                json(&format!("native={system}")),
                json(&format!("native={out_dir}/dylib/bin")),
                json(out_dir),
            ),
            format!(
                r#"{{"reason":"compiler-artifact","target":{{"name":"vjezba1","kind":["bin"]}},"executable":{}}}"#,
                json(exe)
            ),
            r#"{"reason":"build-finished","success":true}"#.to_string(),
        ]
        .join("\n")
    }

    #[test]
    fn messages_give_the_binary_and_only_the_build_scripts_own_folders() {
        let out = "/home/Ivana Horvat-Šimić/irg lab/target/release/build/russimp-sys-1/out";
        let exe = "/home/Ivana Horvat-Šimić/irg lab/target/release/vjezba1";
        let built =
            built_from_messages(&messages(out, "/opt/homebrew/lib/", exe), "vjezba1").unwrap();
        assert_eq!(
            built,
            Built {
                exe: PathBuf::from(exe),
                libraries: vec![PathBuf::from(format!("{out}/dylib/bin"))],
            }
        );
        let err = built_from_messages(&messages(out, "/x", exe), "vjezba2").unwrap_err();
        assert!(err.to_string().contains("`vjezba2`"), "{err}");
    }

    #[test]
    fn windows_paths_in_messages_keep_their_backslashes() {
        let exe = r"C:\Users\Ivana Horvat-Šimić\irglab-rs\target\release\vjezba1.exe";
        let built = built_from_messages(&messages(r"C:\o", r"C:\sys", exe), "vjezba1").unwrap();
        assert_eq!(built.exe, PathBuf::from(exe));
        assert_eq!(
            search_folder(r"native=\\server\share\Ivana Horvat-Šimić\out\dylib\bin"),
            PathBuf::from(r"\\server\share\Ivana Horvat-Šimić\out\dylib\bin")
        );
        assert_eq!(search_folder(r"D:\a=b\lib"), PathBuf::from(r"D:\a=b\lib"));
    }

    /// Where `Path::starts_with` sees drive letters and backslashes as Windows does.
    #[cfg(windows)]
    #[test]
    fn windows_out_dir_is_recognised() {
        let out = r"C:\Users\Ivana Horvat-Šimić\irglab-rs\target\release\build\russimp-sys-1\out";
        let built =
            built_from_messages(&messages(out, r"C:\sys\lib", r"C:\x.exe"), "vjezba1").unwrap();
        assert_eq!(
            built.libraries,
            vec![PathBuf::from(format!(r"{out}/dylib/bin"))]
        );
    }

    #[test]
    fn only_this_systems_dynamic_libraries_are_carried() {
        let dir = tempfile::tempdir().unwrap();
        let ext = std::env::consts::DLL_EXTENSION;
        for name in [
            format!("assimp.{ext}"),
            format!("libassimp.5.{}", ext.to_uppercase()),
            "zlibstatic.lib".to_string(),
            "libz.a".to_string(),
        ] {
            std::fs::write(dir.path().join(name), b"x").unwrap();
        }
        std::fs::create_dir(dir.path().join(format!("folder.{ext}"))).unwrap();
        let found = dynamic_libraries(dir.path()).unwrap();
        let names: Vec<String> = found
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                format!("assimp.{ext}"),
                format!("libassimp.5.{}", ext.to_uppercase())
            ]
        );
        assert!(dynamic_libraries(&dir.path().join("missing"))
            .unwrap()
            .is_empty());
    }
}
