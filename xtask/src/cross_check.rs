//! `cargo xtask cross-check`: clippy (with `-D warnings`) over every crate and every target kind
//! for Windows and Apple Silicon macOS, from a Linux machine, so a typo in a `cfg(windows)` or
//! `cfg(target_os = "macos")` block fails here before it reaches a student's laptop.
//!
//! Nothing is linked (clippy stops at type-checking and lints), so no foreign linker, SDK or
//! system library is needed; two needs of russimp-sys's build script are met by hand instead:
//!
//! - where `prebuilt` is on (x86_64 Windows) it unpacks its assimp package, which it would
//!   otherwise download. An empty archive in `RUSSIMP_PACKAGE_DIR` keeps it off the network;
//!   type-checking needs no library from it.
//! - its bindgen asks clang for the target's C headers, which a Linux machine lacks (no Windows
//!   SDK, no macOS SDK). `BINDGEN_EXTRA_CLANG_ARGS_<target>` points clang at the host's headers,
//!   so the bindings get the host's layout: right for type-checking, never for linking.
//!
//! The check shares cargo's target directory with the ordinary build: the build scripts and proc
//! macros it needs are host code that the Linux build has already compiled, which is most of a
//! cold check's time. That sharing is why each target gets a cargo run of its own, with
//! `RUSSIMP_PACKAGE_DIR` only where `prebuilt` is on: russimp-sys's build script reads the
//! variable when it is compiled (`option_env!`), and for a target without `prebuilt` it is the
//! very build script of the Linux build, which would otherwise be rebuilt, with russimp-sys and
//! everything above it, by the next ordinary build.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

/// The foreign targets checked: what students' Windows laptops and Macs build for. An Intel Mac
/// (`x86_64-apple-darwin`) compiles the same `cfg(target_os = "macos")` code as Apple Silicon;
/// only its russimp-sys features differ.
pub const TARGETS: &[&str] = &["x86_64-pc-windows-msvc", "aarch64-apple-darwin"];

/// Whether russimp's `prebuilt` must be on for a target: exactly where russimp-sys 2.0.2 publishes
/// a package (its release workflow packs x86_64 Windows with MSVC, x86_64 macOS and x86_64 Linux;
/// Linux links the distribution's assimp instead). An Apple Silicon Mac links Homebrew's, and an
/// ARM or GNU Windows has none to download. `crates/irg-core/Cargo.toml` makes the choice; the
/// check holds it to this table, as cargo resolves it for each target.
const PREBUILT: &[(&str, bool)] = &[
    ("x86_64-pc-windows-msvc", true),
    ("x86_64-apple-darwin", true),
    ("aarch64-apple-darwin", false),
    ("x86_64-unknown-linux-gnu", false),
    ("aarch64-pc-windows-msvc", false),
    ("x86_64-pc-windows-gnu", false),
];

/// Installs the targets' standard libraries where they are missing (the one step of its own that
/// needs the network), holds `prebuilt` to [`PREBUILT`], then runs clippy for each target; fails
/// after all ran if any failed.
pub fn run(root: &Path) -> Result<()> {
    let host = host_triple()?;
    add_targets(root)?;
    for &(target, wanted) in PREBUILT {
        if russimp_sys_of(root, target)?.prebuilt != wanted {
            bail!(
                "russimp's `prebuilt` is {} for {target}, where russimp-sys {}: see \
                 crates/irg-core/Cargo.toml",
                if wanted { "off" } else { "on" },
                if wanted {
                    "publishes a package"
                } else {
                    "publishes no package (its download would fail)"
                }
            );
        }
    }
    let packages = crate::cargo::target_dir(root)
        .join("cross-check")
        .join("russimp-package");
    let mut failed = Vec::new();
    for &target in TARGETS {
        println!("== cross-check: clippy for {target} ==");
        let mut clippy = crate::cargo::cargo(root);
        without_cargo_runs_package(&mut clippy);
        clippy
            .args(["clippy", "--workspace", "--all-targets", "--locked"])
            .args(["--target", target, "--", "-D", "warnings"])
            .env(
                format!("BINDGEN_EXTRA_CLANG_ARGS_{}", target.replace('-', "_")),
                format!("--target={host}"),
            );
        let russimp = russimp_sys_of(root, target)?;
        if russimp.prebuilt {
            placeholder_package(&packages, &russimp.version, target)?;
            clippy.env("RUSSIMP_PACKAGE_DIR", &packages);
        }
        if let Err(e) = crate::cargo::run(clippy) {
            eprintln!("cross-check: {target} failed: {e:#}");
            failed.push(target);
        }
    }
    if !failed.is_empty() {
        bail!("clippy found errors for {} (above)", failed.join(" and "));
    }
    println!(
        "cross-check: {} type-check and lint clean",
        TARGETS.join(" and ")
    );
    Ok(())
}

/// Removes what `cargo run` set for xtask itself (`CARGO_MANIFEST_DIR`, `CARGO_PKG_NAME`, ...)
/// from a cargo command's environment. Build scripts such as ring's and the cc crate's ask to rerun
/// when those change, and cargo compares them in its own environment: inherited, they would make
/// the check rebuild host code that the ordinary build (started from a shell) compiled, and that
/// build rebuild it back (ring, reqwest, russimp-sys's build script, then russimp-sys and all
/// above it).
fn without_cargo_runs_package(command: &mut Command) {
    for (name, _) in std::env::vars_os() {
        let Some(name) = name.to_str() else { continue };
        if name.starts_with("CARGO_PKG_")
            || matches!(
                name,
                "CARGO_MANIFEST_DIR"
                    | "CARGO_MANIFEST_PATH"
                    | "CARGO_MANIFEST_LINKS"
                    | "CARGO_CRATE_NAME"
                    | "CARGO_BIN_NAME"
                    | "CARGO_PRIMARY_PACKAGE"
            )
        {
            command.env_remove(name);
        }
    }
}

/// The triple of the toolchain that runs the check (`rustc -vV`'s `host:` line).
fn host_triple() -> Result<String> {
    let out = Command::new(rustc())
        .arg("-vV")
        .output()
        .context("cannot run rustc -vV")?;
    let text = String::from_utf8_lossy(&out.stdout);
    text.lines()
        .find_map(|l| l.strip_prefix("host: "))
        .map(str::to_owned)
        .with_context(|| format!("rustc -vV printed no host line:\n{text}"))
}

fn rustc() -> std::ffi::OsString {
    std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into())
}

/// `rustup target add` for the targets whose standard library this toolchain lacks; nothing
/// (and no network) when all are there.
fn add_targets(root: &Path) -> Result<()> {
    let out = Command::new(rustc())
        .args(["--print", "sysroot"])
        .current_dir(root)
        .output()
        .context("cannot run rustc --print sysroot")?;
    let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let missing: Vec<&str> = TARGETS
        .iter()
        .copied()
        .filter(|t| !sysroot.join("lib/rustlib").join(t).join("lib").is_dir())
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let mut add = Command::new("rustup");
    add.args(["target", "add"]).args(&missing).current_dir(root);
    match add.status() {
        Ok(status) if status.success() => Ok(()),
        Ok(status) => bail!(
            "`rustup target add {}` failed ({status})",
            missing.join(" ")
        ),
        Err(e) => bail!(
            "this toolchain lacks the standard library for {} and rustup cannot be run ({e}): \
             install those targets for it",
            missing.join(", ")
        ),
    }
}

/// russimp-sys as a target builds it.
#[derive(Debug, PartialEq)]
struct RussimpSys {
    version: String,
    /// `prebuilt` is on: the build script unpacks `russimp-<version>-<target>-dylib.tar.gz`.
    prebuilt: bool,
}

/// Asks cargo (`cargo tree`, which resolves features per target as a build does) rather than
/// repeating `crates/irg-core/Cargo.toml`'s choice of targets here.
fn russimp_sys_of(root: &Path, target: &str) -> Result<RussimpSys> {
    let mut tree = crate::cargo::cargo(root);
    tree.args(["tree", "--locked", "--workspace", "--target", target])
        .args([
            "--invert",
            "russimp-sys",
            "--depth",
            "0",
            "--format",
            "{p} [{f}]",
        ]);
    let out = tree
        .output()
        .with_context(|| format!("cannot run {tree:?}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        bail!(
            "{tree:?} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    parse_tree_line(&text)
        .with_context(|| format!("cargo tree printed no russimp-sys line:\n{text}"))
}

/// `russimp-sys v2.0.2 [default,prebuilt]` (the first line) as a [`RussimpSys`].
fn parse_tree_line(text: &str) -> Option<RussimpSys> {
    let line = text.lines().next()?;
    let rest = line.strip_prefix("russimp-sys v")?;
    let (version, features) = rest.split_once(" [")?;
    let features = features.split(']').next()?;
    Some(RussimpSys {
        version: version.to_owned(),
        prebuilt: features.split(',').any(|f| f == "prebuilt"),
    })
}

/// An empty gzip'd tar, a valid archive with nothing in it: russimp-sys unpacks it and finds no
/// library, which only a link would miss. (1,024 zero bytes, the end-of-archive blocks, gzipped.)
const EMPTY_TAR_GZ: &[u8] = &[
    0x1f, 0x8b, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0x03, 0x63, 0x60, 0x18, 0x05, 0xa3, 0x60,
    0x14, 0x8c, 0x54, 0x00, 0x00, 0x2e, 0xaf, 0xb5, 0xef, 0x00, 0x04, 0x00, 0x00,
];

/// The archive russimp-sys reads from `RUSSIMP_PACKAGE_DIR` for `target`.
fn placeholder_package(dir: &Path, version: &str, target: &str) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let archive = dir.join(format!("russimp-{version}-{target}-dylib.tar.gz"));
    // Written only when different: an unchanged file is never a reason for cargo to rerun anything.
    if std::fs::read(&archive).ok().as_deref() != Some(EMPTY_TAR_GZ) {
        std::fs::write(&archive, EMPTY_TAR_GZ)
            .with_context(|| format!("writing {}", archive.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cargo_trees_line_gives_the_version_and_prebuilt() {
        assert_eq!(
            parse_tree_line("russimp-sys v2.0.2 [default,prebuilt]\n"),
            Some(RussimpSys {
                version: "2.0.2".into(),
                prebuilt: true
            })
        );
        assert_eq!(
            parse_tree_line("russimp-sys v2.0.2 [default]\n"),
            Some(RussimpSys {
                version: "2.0.2".into(),
                prebuilt: false
            })
        );
        assert_eq!(
            parse_tree_line("russimp-sys v2.0.2 []"),
            Some(RussimpSys {
                version: "2.0.2".into(),
                prebuilt: false
            })
        );
        assert_eq!(parse_tree_line("warning: something\n"), None);
    }

    /// A gzip member ends with the uncompressed size: the two 512-byte blocks of an empty tar.
    #[test]
    fn the_placeholder_is_a_gzipped_empty_tar() {
        assert_eq!(EMPTY_TAR_GZ[..3], [0x1f, 0x8b, 0x08]);
        let size = &EMPTY_TAR_GZ[EMPTY_TAR_GZ.len() - 4..];
        assert_eq!(u32::from_le_bytes(size.try_into().unwrap()), 1024);
    }
}
