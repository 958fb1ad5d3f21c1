//! `cargo xtask handin LAB [--name "Ime Prezime"]`: the zip a student hands in, holding exactly
//! what the teacher's grader takes: the lab crate's `src/` and `shaders/<lab>/` (and the crate's
//! `Cargo.toml`, by which the grader finds the crate; it compiles the course's own). It is
//! `handin/<name>-<lab>.zip`, written whole or not at all, after `cargo xtask check` has said
//! whether the lab passes.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::course::{self, Lab};

/// Arguments of `cargo xtask handin`.
#[derive(clap::Args)]
pub struct Args {
    /// The lab to hand in, e.g. vjezba1.
    #[arg(value_parser = course::lab)]
    pub lab: &'static Lab,
    /// Your name, as the zip is named and the teacher's report shows it (default: `git config
    /// user.name`).
    #[arg(long)]
    pub name: Option<String>,
}

/// Why the grader would not take `name` as it is, if it would not: it names the zip and, in the
/// teacher's report, the student's folder, so it must be one a folder can have on every system.
pub fn refuse_name(name: &str) -> Option<String> {
    if name.trim().is_empty() {
        return Some("the name is empty".into());
    }
    if name.starts_with('.') {
        return Some("a name that starts with `.` is a hidden file's".into());
    }
    let folder = crate::ids::folder(name);
    if folder != name {
        return Some(format!(
            "the grader would show `{name}` as `{folder}`: use letters, digits, spaces, `-`, `_` \
             and `.` (no `/`, `\\`, quotes or symbols), and nothing at either end but letters or \
             digits"
        ));
    }
    None
}

/// The name from `git config user.name`, if git has one.
fn git_name(root: &Path) -> Option<String> {
    let output = std::process::Command::new("git")
        .args(["config", "user.name"])
        .current_dir(root)
        .output()
        .ok()?;
    let name = String::from_utf8_lossy(&output.stdout).trim().to_string();
    (output.status.success() && !name.is_empty()).then_some(name)
}

/// The files of the hand-in of `lab` in the workspace `root`, as (path in the zip below the
/// hand-in's top folder, bytes); every one read before anything is written.
pub fn files(root: &Path, lab: &Lab) -> Result<Vec<(String, Vec<u8>)>> {
    let krate = root.join("crates").join(lab.name);
    let src = krate.join("src");
    if !src.is_dir() {
        bail!(
            "{} is not here: run `cargo xtask handin` in your lab workspace (the one the course \
             gave you), where crates/{}/src/ is",
            src.display(),
            lab.name
        );
    }
    let mut out = Vec::new();
    let manifest = krate.join("Cargo.toml");
    out.push((
        format!("crates/{}/Cargo.toml", lab.name),
        std::fs::read(&manifest).with_context(|| format!("cannot read {}", manifest.display()))?,
    ));
    collect(&src, &format!("crates/{}/src", lab.name), &mut out)?;
    let shaders = root.join("shaders").join(lab.name);
    if shaders.is_dir() {
        collect(&shaders, &format!("shaders/{}", lab.name), &mut out)?;
    }
    Ok(out)
}

fn collect(dir: &Path, shown: &str, out: &mut Vec<(String, Vec<u8>)>) -> Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read {}", dir.display()))?
        .collect::<std::io::Result<_>>()
        .with_context(|| format!("cannot read {}", dir.display()))?;
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        let kind = entry.file_type()?;
        let inside = format!("{shown}/{name}");
        if kind.is_symlink() {
            bail!(
                "{} is a symbolic link: the grader takes files, not links (copy the file there)",
                path.display()
            );
        } else if kind.is_dir() {
            collect(&path, &inside, out)?;
        } else {
            let bytes =
                std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
            out.push((inside, bytes));
        }
    }
    Ok(())
}

/// The zip of `files` below the top folder `top`.
pub fn zip(top: &str, files: &[(String, Vec<u8>)]) -> Result<Vec<u8>> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default();
    for (path, bytes) in files {
        zip.start_file(format!("{top}/{path}"), options)?;
        zip.write_all(bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}

/// Makes the hand-in of `lab` in `root` named `name`; returns the zip's path.
pub fn make(root: &Path, lab: &Lab, name: &str) -> Result<PathBuf> {
    if let Some(why) = refuse_name(name) {
        bail!("{why}");
    }
    let files = files(root, lab)?;
    let top = format!("{name}-{}", lab.name);
    let bytes = zip(&top, &files)?;
    let dir = root.join("handin");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join(format!("{top}.zip"));
    let partial = dir.join(format!(".{top}.zip.partial"));
    std::fs::write(&partial, &bytes).with_context(|| format!("writing {}", partial.display()))?;
    std::fs::rename(&partial, &path).with_context(|| format!("writing {}", path.display()))?;
    for (file, content) in &files {
        println!("  {file} ({} bytes)", content.len());
    }
    println!(
        "handin: {} ({} files, {} bytes): hand this file in",
        path.display(),
        files.len(),
        bytes.len()
    );
    Ok(path)
}

pub fn run(root: &Path, args: &Args) -> Result<()> {
    let inside = std::env::current_dir()
        .ok()
        .and_then(|d| d.canonicalize().ok())
        .zip(root.canonicalize().ok())
        .is_some_and(|(cwd, root)| cwd.starts_with(root));
    if !inside {
        bail!(
            "run `cargo xtask handin` inside your lab workspace ({})",
            root.display()
        );
    }
    let name = match &args.name {
        Some(name) => name.clone(),
        None => git_name(root).context(
            "who are you? git has no user.name here: cargo xtask handin LAB --name \"Ime Prezime\"",
        )?,
    };
    // The name is checked before the check runs: a refused name writes nothing.
    if let Some(why) = refuse_name(&name) {
        bail!("{why}");
    }
    let checked = crate::check::check(
        root,
        args.lab,
        &(0..args.lab.tasks.len()).collect::<Vec<_>>(),
    )?;
    make(root, args.lab, &name)?;
    if checked.build_errors.is_some() {
        eprintln!(
            "warning: {} does not build, so the grader will give it nothing: `cargo xtask check {}` shows the errors",
            args.lab.name, args.lab.name
        );
    } else if !checked.ok() {
        let left: Vec<String> = checked
            .score
            .missing()
            .map(|t| t.task.what.to_string())
            .collect();
        eprintln!(
            "warning: not every required task passes yet ({}): `cargo xtask check {}` says what fails",
            left.join("; "),
            args.lab.name
        );
    } else {
        println!(
            "handin: every required task passes; extras {} boda",
            course::points(checked.score.tenths)
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_grader_takes_as_they_are() {
        assert_eq!(refuse_name("Ivana Horvat-Šimić"), None);
        assert_eq!(refuse_name("ana.kovac_2"), None);
        for bad in [
            "",
            "   ",
            ".hidden",
            "Ana/Marko",
            "=HYPERLINK(1)",
            "con",
            " Ana",
            "Ana\u{1b}[2J",
        ] {
            assert!(refuse_name(bad).is_some(), "{bad:?}");
        }
    }

    #[test]
    fn the_zip_holds_the_crate_and_its_shaders_and_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        let lab = course::lab("vjezba3").unwrap();
        std::fs::create_dir_all(root.join("crates/vjezba3/src/nested")).unwrap();
        std::fs::create_dir_all(root.join("crates/vjezba3/tests")).unwrap();
        std::fs::create_dir_all(root.join("shaders/vjezba3")).unwrap();
        std::fs::write(
            root.join("crates/vjezba3/Cargo.toml"),
            "[package]\nname = \"vjezba3\"\n",
        )
        .unwrap();
        std::fs::write(root.join("crates/vjezba3/src/lib.rs"), "mod nested;\n").unwrap();
        std::fs::write(root.join("crates/vjezba3/src/nested/mod.rs"), "").unwrap();
        std::fs::write(root.join("crates/vjezba3/tests/headless.rs"), "").unwrap();
        std::fs::write(root.join("shaders/vjezba3/a.frag"), "void main() {}\n").unwrap();
        let path = make(root, lab, "Ana").unwrap();
        assert_eq!(path, root.join("handin/Ana-vjezba3.zip"));
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let names: Vec<String> = (0..zip.len())
            .map(|i| zip.by_index(i).unwrap().name().unwrap().to_string())
            .collect();
        assert_eq!(
            names,
            [
                "Ana-vjezba3/crates/vjezba3/Cargo.toml",
                "Ana-vjezba3/crates/vjezba3/src/lib.rs",
                "Ana-vjezba3/crates/vjezba3/src/nested/mod.rs",
                "Ana-vjezba3/shaders/vjezba3/a.frag",
            ]
        );
        // A refused name or a missing crate writes nothing.
        assert!(make(root, lab, "Ana/Marko").is_err());
        assert!(make(root, course::lab("vjezba4").unwrap(), "Ana").is_err());
        let written: Vec<_> = std::fs::read_dir(root.join("handin")).unwrap().collect();
        assert_eq!(written.len(), 1);
    }
}
