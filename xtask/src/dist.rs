//! `cargo xtask dist [BIN...]`: the template's post-build copy, done properly: release binaries,
//! each in `dist/<bin>/` with `shaders/` and `resources/` beside it (and assimp's library where a
//! build script downloaded it), so it runs from any directory.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::cargo::cargo;
use crate::files::{binaries, copy_dir};

/// The binaries to pack.
#[derive(clap::Args)]
pub struct Args {
    /// Only these binaries (default: every one).
    bins: Vec<String>,
}

/// Builds the release binaries (all, or those named) and lays each out in `dist/<bin>/`, with
/// the dynamic libraries it needs from build scripts beside it: on Windows and macOS russimp's
/// `prebuilt` links assimp dynamically from its download (`assimp.dll`, `libassimp*.dylib`), and
/// outside `cargo run` nothing else tells the system where that is.
pub fn run(root: &Path, args: &Args) -> Result<()> {
    let only = &args.bins;
    let all = binaries(root)?;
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
        let built = build_release(root, bin)?;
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
fn build_release(root: &Path, bin: &str) -> Result<Built> {
    let mut build = cargo(root);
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
