//! The hand-ins' target directories. The course's dependencies (irg-core, the earlier labs, every
//! crate of the registry) are built once per grading run, by the course's own code, into a base
//! directory that no hand-in can write: a hand-in's build runs in a fresh target directory whose
//! entries are links into the base (read-only in the sandbox), except the graded lab's own, which
//! the hand-in's build makes anew. So no hand-in's build or tests can change what the next is
//! built with, and none pays for the dependencies again.
//!
//! Cargo finds a dependency fresh by its fingerprint (a hash of its package, features and
//! profile) and by the times of its files: the base is built after the grading workspace is laid
//! out, and the hand-in's lab crate is written after the base, so every file cargo compares is as
//! new as it must be.
//!
//! A new base starts as a copy of the teacher's own build of the registry's crates ([`seed`]): the
//! sandbox shows the crate cache at the teacher's path, so only the course's crates are built.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// Folders of a profile's build directory that hold its units, entry by entry.
const UNITS: &[&str] = &["deps", "build", ".fingerprint"];

/// What of the base belongs to the graded lab, and is left out of every hand-in's target.
#[derive(Debug, Default)]
pub struct Own {
    /// Hashes of the lab's units (`-<hash>` in their file names).
    pub hashes: BTreeSet<String>,
    /// The crate names of the lab's targets (`vjezba1`, `headless`): a binary's messages name
    /// only its copy outside `deps/`, so its `deps/<name>-<hash>` is known by the name.
    pub targets: BTreeSet<String>,
    /// The lab's package name (`.fingerprint/<name>-<hash>`, `build/<name>-<hash>`); the
    /// workspace's every package for [`Own::members`].
    pub packages: BTreeSet<String>,
}

impl Own {
    /// The lab's units in cargo's JSON messages of the base's build (`manifest` the lab's
    /// manifest as the build saw it).
    pub fn from_messages(messages: &str, manifest: &Path, package: &str) -> Own {
        let mut own = Own {
            packages: BTreeSet::from([package.to_string()]),
            ..Own::default()
        };
        for line in messages.lines() {
            let Ok(message) = serde_json::from_str::<serde_json::Value>(line) else {
                continue;
            };
            let ours = message["manifest_path"]
                .as_str()
                .is_some_and(|p| Path::new(p) == manifest);
            if message["reason"] != "compiler-artifact" || !ours {
                continue;
            }
            if let Some(name) = message["target"]["name"].as_str() {
                own.targets.insert(name.replace('-', "_"));
            }
            let names = message["filenames"].as_array().into_iter().flatten();
            for name in names.filter_map(|n| n.as_str()) {
                if let Some(hash) = hash_of(name) {
                    own.hashes.insert(hash.to_string());
                }
            }
        }
        own
    }

    /// Every unit of the packages `packages` in the target directory `target`, known by their
    /// fingerprints (`<profile>/.fingerprint/<package>-<hash>`, whose hash every file of the unit
    /// carries): what a workspace laid out like this one must build itself.
    pub fn members(target: &Path, packages: &[String]) -> Result<Own> {
        let mut own = Own {
            packages: packages.iter().cloned().collect(),
            ..Own::default()
        };
        let Ok(profiles) = std::fs::read_dir(target) else {
            return Ok(own);
        };
        for profile in profiles.flatten() {
            let Ok(units) = std::fs::read_dir(profile.path().join(".fingerprint")) else {
                continue;
            };
            for unit in units.flatten() {
                let name = unit.file_name();
                let Some(name) = name.to_str() else { continue };
                if let Some((package, hash)) = name.rsplit_once('-') {
                    if is_hash(hash) && own.packages.contains(package) {
                        own.hashes.insert(hash.to_string());
                    }
                }
            }
        }
        Ok(own)
    }

    /// Whether `name` in the profile folder `folder` is one of these units.
    fn owns(&self, folder: &str, name: &str) -> bool {
        match folder {
            "deps" => {
                let of_target = |unit: &str| {
                    self.targets.iter().any(|t| {
                        unit.strip_prefix(t.as_str())
                            .and_then(|rest| rest.strip_prefix('-'))
                            .is_some_and(|rest| is_hash(rest.split('.').next().unwrap_or("")))
                    })
                };
                hash_of(name).is_some_and(|h| self.hashes.contains(h))
                    || of_target(name)
                    || name.strip_prefix("lib").is_some_and(of_target)
            }
            _ => name.rsplit_once('-').is_some_and(|(package, hash)| {
                is_hash(hash) && (self.packages.contains(package) || self.hashes.contains(hash))
            }),
        }
    }
}

fn is_hash(text: &str) -> bool {
    text.len() == 16 && text.bytes().all(|b| b.is_ascii_hexdigit())
}

/// The `-<16 hex>` of a unit's file name (`libvjezba1-0123456789abcdef.rlib`,
/// `headless-0123456789abcdef`, `vjezba1-0123456789abcdef.d`).
fn hash_of(path: &str) -> Option<&str> {
    let name = Path::new(path).file_name()?.to_str()?;
    let stem = name.split('.').next()?;
    let (_, hash) = stem.rsplit_once('-')?;
    is_hash(hash).then_some(hash)
}

/// Makes `target` (new) a target directory for one hand-in: for each of the base's profile
/// folders, every entry of `deps/`, `build/` and `.fingerprint/` but the lab's is a link to where
/// the step sees the base (`base_seen`).
#[cfg(unix)]
pub fn lay_out(base: &Path, base_seen: &Path, own: &Own, target: &Path) -> Result<()> {
    std::fs::create_dir(target).with_context(|| format!("creating {}", target.display()))?;
    let Ok(profiles) = std::fs::read_dir(base) else {
        return Ok(());
    };
    for profile in profiles.flatten() {
        if !profile.file_type()?.is_dir() {
            continue;
        }
        let profile_name = profile.file_name();
        for folder in UNITS {
            let from = profile.path().join(folder);
            let Ok(entries) = std::fs::read_dir(&from) else {
                continue;
            };
            let into = target.join(&profile_name).join(folder);
            std::fs::create_dir_all(&into)?;
            for entry in entries.flatten() {
                let name = entry.file_name();
                let Some(text) = name.to_str() else { continue };
                if own.owns(folder, text) {
                    continue;
                }
                let seen: PathBuf = base_seen.join(&profile_name).join(folder).join(&name);
                std::os::unix::fs::symlink(&seen, into.join(&name))
                    .with_context(|| format!("linking {}", into.join(&name).display()))?;
            }
        }
    }
    Ok(())
}

#[cfg(not(unix))]
pub fn lay_out(_base: &Path, _base_seen: &Path, _own: &Own, _target: &Path) -> Result<()> {
    anyhow::bail!("the grader needs a Unix system")
}

/// Copies the units of `from`'s `debug` profile, but `skip`'s, into the target directory `to`,
/// with their files' times, and says how many entries it copied. Cargo finds a copied unit as
/// built as it was in `from`, wherever the workspace sits, where the crate cache and the toolchain
/// are where `from`'s build saw them (a registry crate's fingerprint hashes its source's path)
/// and its features are alike; a unit that differs is built again, so a seed may save time and
/// can never make a build wrong. Copies, not links: what is built again overwrites a copy only.
pub fn seed(from: &Path, to: &Path, skip: &Own) -> Result<usize> {
    let mut copied = 0;
    for folder in UNITS {
        let source = from.join("debug").join(folder);
        let Ok(entries) = std::fs::read_dir(&source) else {
            continue;
        };
        let into = to.join("debug").join(folder);
        std::fs::create_dir_all(&into).with_context(|| format!("creating {}", into.display()))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let Some(text) = name.to_str() else { continue };
            if skip.owns(folder, text) {
                continue;
            }
            copy_keeping_times(&entry.path(), &into.join(&name))?;
            copied += 1;
        }
    }
    Ok(copied)
}

/// Copies the file or folder `from` to `to`, every file with its modification time (which cargo
/// compares with its sources' and its dependencies').
pub fn copy_keeping_times(from: &Path, to: &Path) -> Result<()> {
    let meta = std::fs::metadata(from).with_context(|| format!("reading {}", from.display()))?;
    if meta.is_dir() {
        std::fs::create_dir_all(to).with_context(|| format!("creating {}", to.display()))?;
        for entry in
            std::fs::read_dir(from).with_context(|| format!("reading {}", from.display()))?
        {
            let entry = entry?;
            copy_keeping_times(&entry.path(), &to.join(entry.file_name()))?;
        }
        return Ok(());
    }
    std::fs::copy(from, to).with_context(|| format!("copying {}", from.display()))?;
    std::fs::File::options()
        .write(true)
        .open(to)?
        .set_modified(meta.modified()?)
        .with_context(|| format!("setting the time of {}", to.display()))
}

/// Arguments of `cargo xtask seed-target`.
#[derive(clap::Args)]
pub struct SeedArgs {
    /// The new target directory.
    to: PathBuf,
    /// Also leave out the crates whose builds look at the system (a `links` key, or a build
    /// script that uses pkg-config, cc, bindgen, cmake or vcpkg), so the build finds them anew
    /// where it runs.
    #[arg(long)]
    system_crates_anew: bool,
}

/// `cargo xtask seed-target`: a new target directory holding this workspace's built
/// dependencies (every unit but the workspace's own), for `.ci/fresh-system`.
pub fn seed_command(root: &Path, args: &SeedArgs) -> Result<()> {
    let mut anew = crate::teacher::members(root)?;
    if args.system_crates_anew {
        anew.extend(crate::teacher::system_crates(root)?);
    }
    let from = crate::cargo::target_dir(root);
    let copied = seed(&from, &args.to, &Own::members(&from, &anew)?)?;
    println!(
        "seed-target: {copied} entries of {} copied into {}; built anew: {}",
        from.display(),
        args.to.display(),
        anew.join(", ")
    );
    Ok(())
}

/// What the base holds: every file's path, size and modification time (and, on Unix, its inode's
/// change time, which no process can set back). A hand-in that changed the base would change this.
#[derive(Debug, PartialEq)]
pub struct Snapshot(Vec<(PathBuf, u64, Option<std::time::SystemTime>, i64)>);

impl Snapshot {
    pub fn of(base: &Path) -> Result<Snapshot> {
        let mut files = Vec::new();
        let mut stack = vec![base.to_path_buf()];
        while let Some(dir) = stack.pop() {
            for entry in
                std::fs::read_dir(&dir).with_context(|| format!("reading {}", dir.display()))?
            {
                let entry = entry?;
                let meta = entry.metadata()?;
                if meta.is_dir() {
                    stack.push(entry.path());
                    continue;
                }
                #[cfg(unix)]
                let changed = std::os::unix::fs::MetadataExt::ctime(&meta);
                #[cfg(not(unix))]
                let changed = 0;
                files.push((entry.path(), meta.len(), meta.modified().ok(), changed));
            }
        }
        files.sort();
        Ok(Snapshot(files))
    }
}

// Links, and so what they leave out, are Unix's.
#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn the_labs_units_are_known_by_their_hashes_and_package() {
        let manifest = "/irg/work/crates/vjezba1/Cargo.toml";
        let messages = [
            r#"{"reason":"compiler-artifact","manifest_path":"/irg/work/crates/irg-core/Cargo.toml","filenames":["/irg/target/debug/deps/libirg_core-aaaaaaaaaaaaaaaa.rlib"]}"#,
            r#"{"reason":"compiler-artifact","manifest_path":"/irg/work/crates/vjezba1/Cargo.toml","filenames":["/irg/target/debug/deps/libvjezba1-0123456789abcdef.rlib","/irg/target/debug/deps/libvjezba1-0123456789abcdef.rmeta"]}"#,
            r#"{"reason":"compiler-artifact","manifest_path":"/irg/work/crates/vjezba1/Cargo.toml","target":{"name":"headless"},"filenames":["/irg/target/debug/deps/headless-fedcba9876543210"]}"#,
            r#"{"reason":"compiler-artifact","manifest_path":"/irg/work/crates/vjezba1/Cargo.toml","target":{"name":"vjezba1"},"filenames":["/irg/target/debug/vjezba1"]}"#,
            "not json",
        ]
        .join("\n");
        let own = Own::from_messages(&messages, Path::new(manifest), "vjezba1");
        assert_eq!(own.hashes.len(), 2);
        assert!(own.owns("deps", "headless-fedcba9876543210.d"));
        // The binary's own copy in deps/ is known by its name only.
        assert!(own.owns("deps", "vjezba1-5555555555555555"));
        assert!(own.owns("deps", "vjezba1-5555555555555555.d"));
        assert!(!own.owns("deps", "vjezba10-5555555555555555"));
        assert!(!own.owns("deps", "libvjezba10-5555555555555555.rlib"));
        assert!(own.owns("deps", "libvjezba1-0123456789abcdef.rlib"));
        assert!(!own.owns("deps", "libirg_core-aaaaaaaaaaaaaaaa.rlib"));
        assert!(own.owns(".fingerprint", "vjezba1-1111111111111111"));
        assert!(!own.owns(".fingerprint", "vjezba10-1111111111111111"));
        assert!(!own.owns("build", "vjezba1-notahash"));
    }

    #[test]
    fn a_hand_ins_target_links_all_but_the_labs_own() {
        let dir = tempfile::tempdir().unwrap();
        let base = dir.path().join("base");
        for file in [
            "debug/deps/libglam-aaaaaaaaaaaaaaaa.rlib",
            "debug/deps/libvjezba1-0123456789abcdef.rlib",
            "debug/.fingerprint/glam-aaaaaaaaaaaaaaaa/lib-glam",
            "debug/.fingerprint/vjezba1-0123456789abcdef/lib-vjezba1",
            "debug/vjezba1",
        ] {
            let path = base.join(file);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, "x").unwrap();
        }
        let mut own = Own {
            packages: BTreeSet::from(["vjezba1".to_string()]),
            ..Own::default()
        };
        own.hashes.insert("0123456789abcdef".into());
        let target = dir.path().join("t");
        lay_out(&base, Path::new("/irg/base"), &own, &target).unwrap();
        let link = target.join("debug/deps/libglam-aaaaaaaaaaaaaaaa.rlib");
        assert_eq!(
            std::fs::read_link(&link).unwrap(),
            Path::new("/irg/base/debug/deps/libglam-aaaaaaaaaaaaaaaa.rlib")
        );
        assert!(target
            .join("debug/.fingerprint/glam-aaaaaaaaaaaaaaaa")
            .is_symlink());
        assert!(!target
            .join("debug/deps/libvjezba1-0123456789abcdef.rlib")
            .exists());
        assert!(!target
            .join("debug/.fingerprint/vjezba1-0123456789abcdef")
            .exists());
        // Top-level outputs are the hand-in build's own.
        assert!(!target.join("debug/vjezba1").exists());
    }

    #[test]
    fn a_seed_copies_all_but_the_skipped_units_with_their_times() {
        let dir = tempfile::tempdir().unwrap();
        let from = dir.path().join("from");
        let old = std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000);
        for file in [
            "debug/.fingerprint/glam-cccccccccccccccc/lib-glam",
            "debug/.fingerprint/vjezba1-bbbbbbbbbbbbbbbb/lib-vjezba1",
            "debug/deps/libglam-cccccccccccccccc.rlib",
            "debug/deps/libvjezba1-bbbbbbbbbbbbbbbb.rlib",
            "debug/build/x11-dl-eeeeeeeeeeeeeeee/output",
            "debug/vjezba1",
        ] {
            let path = from.join(file);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, "x").unwrap();
            std::fs::File::options()
                .write(true)
                .open(&path)
                .unwrap()
                .set_modified(old)
                .unwrap();
        }
        let skip = Own::members(&from, &["vjezba1".to_string()]).unwrap();
        let to = dir.path().join("to");
        assert_eq!(seed(&from, &to, &skip).unwrap(), 3);
        for kept in [
            "debug/.fingerprint/glam-cccccccccccccccc/lib-glam",
            "debug/deps/libglam-cccccccccccccccc.rlib",
            "debug/build/x11-dl-eeeeeeeeeeeeeeee/output",
        ] {
            let meta = std::fs::metadata(to.join(kept)).unwrap();
            assert_eq!(meta.modified().unwrap(), old, "{kept}");
            assert!(!meta.file_type().is_symlink());
        }
        for left in [
            "debug/.fingerprint/vjezba1-bbbbbbbbbbbbbbbb",
            "debug/deps/libvjezba1-bbbbbbbbbbbbbbbb.rlib",
            // Top-level outputs are the new build's own.
            "debug/vjezba1",
        ] {
            assert!(!to.join(left).exists(), "{left}");
        }
    }

    #[test]
    fn a_workspaces_members_are_known_by_their_fingerprints() {
        let dir = tempfile::tempdir().unwrap();
        for file in [
            "debug/.fingerprint/irg-core-aaaaaaaaaaaaaaaa/lib-irg_core",
            "debug/.fingerprint/vjezba1-bbbbbbbbbbbbbbbb/test-integration-test-headless",
            "debug/.fingerprint/glam-cccccccccccccccc/lib-glam",
            "debug/deps/libirg_core-aaaaaaaaaaaaaaaa.rlib",
            "debug/deps/headless-bbbbbbbbbbbbbbbb",
            "debug/deps/libglam-cccccccccccccccc.rlib",
        ] {
            let path = dir.path().join(file);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, "x").unwrap();
        }
        let members = ["irg-core".to_string(), "vjezba1".to_string()];
        let own = Own::members(dir.path(), &members).unwrap();
        assert!(own.owns("deps", "libirg_core-aaaaaaaaaaaaaaaa.rlib"));
        // A test binary is named after its file, not its package: its hash says whose it is.
        assert!(own.owns("deps", "headless-bbbbbbbbbbbbbbbb"));
        assert!(own.owns(".fingerprint", "irg-core-aaaaaaaaaaaaaaaa"));
        assert!(own.owns("build", "vjezba1-dddddddddddddddd"));
        assert!(!own.owns("deps", "libglam-cccccccccccccccc.rlib"));
        assert!(!own.owns(".fingerprint", "glam-cccccccccccccccc"));
    }
}
