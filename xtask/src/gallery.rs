//! `cargo xtask gallery [--check]`: every scenario of every lab (`course::LABS`) rendered headless
//! into `docs/gallery/<lab>-<name>.png`, with `docs/gallery/README.md` listing each picture and the
//! command that reproduces it. `--check` renders into a temporary folder instead and fails when a
//! picture no longer matches the committed one within the golden tolerance, or the page differs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{bail, Context, Result};

use crate::course::{Lab, Scenario, LABS};
use crate::scenario;

const GALLERY: &str = "docs/gallery";

/// A debug build of the heaviest lab renders its scenario in seconds; this only stops a hang.
const RUN_LIMIT: Duration = Duration::from_secs(300);

/// Arguments of `cargo xtask gallery`.
#[derive(clap::Args)]
pub struct Args {
    /// Render into a temporary folder and fail where a picture or the page differs from the
    /// committed one, instead of rewriting them.
    #[arg(long)]
    check: bool,
}

pub fn run(root: &Path, args: &Args) -> Result<()> {
    let check = args.check;
    let labs: Vec<&Lab> = LABS.iter().filter(|l| !l.scenarios.is_empty()).collect();
    build(root, &labs)?;
    let gallery = root.join(GALLERY);
    if check {
        let scratch = tempfile::Builder::new()
            .prefix("irg-gallery-")
            .tempdir()
            .context("creating a temporary folder for the pictures")?;
        render_all(root, &labs, scratch.path())?;
        let differences = differences(root, &labs, scratch.path(), &gallery)?;
        if !differences.is_empty() {
            bail!(
                "the gallery differs from what the programs draw now:\n  {}\nRun `cargo xtask gallery`, look at each changed picture and commit them.",
                differences.join("\n  ")
            );
        }
        println!(
            "gallery: {} pictures and README.md as committed",
            count(&labs)
        );
    } else {
        std::fs::create_dir_all(&gallery)
            .with_context(|| format!("creating {}", gallery.display()))?;
        render_all(root, &labs, &gallery)?;
        for stale in stale_pictures(&labs, &gallery)? {
            std::fs::remove_file(&stale)
                .with_context(|| format!("removing {}", stale.display()))?;
            println!("removed {} (no scenario draws it)", stale.display());
        }
        let readme = gallery.join("README.md");
        std::fs::write(&readme, page(&labs))
            .with_context(|| format!("writing {}", readme.display()))?;
        println!(
            "{GALLERY}/: {} pictures and README.md. Look at every changed picture before committing.",
            count(&labs)
        );
    }
    Ok(())
}

fn count(labs: &[&Lab]) -> usize {
    labs.iter().map(|l| l.scenarios.len()).sum()
}

fn file_name(lab: &Lab, scenario: &Scenario) -> String {
    format!("{}-{}.png", lab.name, scenario.name)
}

fn build(root: &Path, labs: &[&Lab]) -> Result<()> {
    let mut build = crate::cargo::cargo(root);
    // The selection of CI's build and of `cargo test --workspace`, so their binaries are reused:
    // with `--bins` (or `-p` each) the dev-dependencies no longer unify features, irg-core gets
    // another hash and every lab would be built a second time.
    build.args(["build", "--workspace", "--all-targets"]);
    if std::env::var_os("CI").is_some() {
        build.arg("--locked");
    }
    crate::cargo::run(build).with_context(|| {
        let names: Vec<&str> = labs.iter().map(|l| l.name).collect();
        format!("building {}", names.join(", "))
    })
}

/// Renders every scenario into `out`.
fn render_all(root: &Path, labs: &[&Lab], out: &Path) -> Result<()> {
    let debug = crate::cargo::target_dir(root).join("debug");
    for lab in labs {
        let exe = debug.join(format!("{}{}", lab.name, std::env::consts::EXE_SUFFIX));
        for scenario in lab.scenarios {
            let png = out.join(file_name(lab, scenario));
            let what = format!("{} {}", lab.name, scenario.name);
            // Only a picture this run writes may count: the last run's would hide a failure.
            if png.exists() {
                std::fs::remove_file(&png)
                    .with_context(|| format!("removing {}", png.display()))?;
            }
            let mut command = scenario::command(&exe, root, scenario, &png);
            let output = irg_core::testing::output_within(&mut command, RUN_LIMIT, &what);
            if !output.status.success() || !png.is_file() {
                bail!(
                    "{what}: `{}` failed ({}) without writing {}:\n{}{}",
                    shell_command(lab, scenario),
                    output.status,
                    png.display(),
                    String::from_utf8_lossy(&output.stdout),
                    String::from_utf8_lossy(&output.stderr)
                );
            }
            println!("{what}");
        }
    }
    Ok(())
}

/// What differs between the pictures just rendered into `fresh` and the committed `gallery`, one
/// line each. The pictures of a mismatch and where they differ are kept in
/// `target/gallery-check/` for a person to look at.
fn differences(root: &Path, labs: &[&Lab], fresh: &Path, gallery: &Path) -> Result<Vec<String>> {
    let kept = crate::cargo::target_dir(root).join("gallery-check");
    if kept.exists() {
        std::fs::remove_dir_all(&kept).with_context(|| format!("clearing {}", kept.display()))?;
    }
    let mut found = Vec::new();
    for lab in labs {
        for scenario in lab.scenarios {
            let name = file_name(lab, scenario);
            let committed = gallery.join(&name);
            let reference = match image::open(&committed) {
                Ok(i) => i.to_rgba8(),
                Err(e) => {
                    found.push(format!("{GALLERY}/{name}: cannot be read ({e})"));
                    continue;
                }
            };
            let rendered = fresh.join(&name);
            let picture = image::open(&rendered)
                .with_context(|| format!("reading {}", rendered.display()))?
                .to_rgba8();
            let comparison = scenario::compare(&picture, &reference);
            if !comparison.matches {
                std::fs::create_dir_all(&kept)
                    .with_context(|| format!("creating {}", kept.display()))?;
                let stem = name.trim_end_matches(".png");
                let actual = kept.join(format!("{stem}-actual.png"));
                let diff = kept.join(format!("{stem}-diff.png"));
                picture
                    .save(&actual)
                    .with_context(|| format!("writing {}", actual.display()))?;
                comparison
                    .diff
                    .save(&diff)
                    .with_context(|| format!("writing {}", diff.display()))?;
                found.push(format!(
                    "{GALLERY}/{name}: {} (now: {}, where: {})",
                    comparison.summary,
                    actual.display(),
                    diff.display()
                ));
            }
        }
    }
    for stale in stale_pictures(labs, gallery)? {
        found.push(format!("{}: no scenario draws it", stale.display()));
    }
    let readme = gallery.join("README.md");
    match std::fs::read_to_string(&readme) {
        Ok(text) if text == page(labs) => {}
        Ok(_) => found.push(format!(
            "{GALLERY}/README.md: not the page the scenarios make"
        )),
        Err(e) => found.push(format!("{GALLERY}/README.md: cannot be read ({e})")),
    }
    Ok(found)
}

/// PNGs in `gallery` that no scenario writes (one renamed or removed since).
fn stale_pictures(labs: &[&Lab], gallery: &Path) -> Result<Vec<PathBuf>> {
    let expected: Vec<String> = labs
        .iter()
        .flat_map(|lab| lab.scenarios.iter().map(|s| file_name(lab, s)))
        .collect();
    let mut stale = Vec::new();
    if !gallery.is_dir() {
        return Ok(stale);
    }
    for entry in
        std::fs::read_dir(gallery).with_context(|| format!("reading {}", gallery.display()))?
    {
        let path = entry?.path();
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        if name.ends_with(".png") && !expected.iter().any(|e| e == name) {
            stale.push(path);
        }
    }
    stale.sort();
    Ok(stale)
}

/// The command that renders `scenario` from the workspace root.
fn shell_command(lab: &Lab, scenario: &Scenario) -> String {
    scenario.command_line(lab, &format!("{GALLERY}/{}", file_name(lab, scenario)))
}

/// `docs/gallery/README.md`.
fn page(labs: &[&Lab]) -> String {
    let mut page = String::from(
        "# Gallery\n\n\
         Every program, rendered headless by the scenarios of `xtask/src/course.rs`: the lab's\n\
         main picture and one per extra task that shows in a picture. Headless time advances\n\
         1/60 s per frame, so each command below draws this picture again, within the golden\n\
         tolerance of the tests (a GPU and llvmpipe may differ by a pixel at edges). Run the\n\
         commands from the repository root. `cargo xtask gallery` writes the pictures and this\n\
         page; CI runs `cargo xtask gallery --check`, which fails when a program no longer draws\n\
         its picture.\n\n\
         | picture | lab | what it shows | command |\n\
         |---|---|---|---|\n",
    );
    for lab in labs {
        for scenario in lab.scenarios {
            let name = file_name(lab, scenario);
            writeln!(
                page,
                "| <img src=\"{name}\" width=\"240\" alt=\"{} {}\"> | `{}` | {} | `{}` |",
                lab.name,
                scenario.name,
                lab.name,
                scenario.shows.replace('|', "\\|"),
                shell_command(lab, scenario).replace('|', "\\|")
            )
            .ok();
        }
    }
    page
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A windowed program (its `main` calls `irg_core::run`) shows in the gallery; a console
    /// program has no picture to show.
    #[test]
    fn exactly_the_windowed_programs_have_scenarios() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for lab in LABS {
            let main = root.join("crates").join(lab.name).join("src/main.rs");
            let text = std::fs::read_to_string(&main)
                .unwrap_or_else(|e| panic!("{}: {e}", main.display()));
            assert_eq!(
                text.contains("irg_core::run::<"),
                !lab.scenarios.is_empty(),
                "{}: scenarios for a windowed program, none for a console one",
                lab.name
            );
        }
    }

    #[test]
    fn every_lab_with_scenarios_has_main_and_unique_names_and_sizes() {
        for lab in LABS {
            let mut names: Vec<&str> = lab.scenarios.iter().map(|s| s.name).collect();
            assert!(
                names.is_empty() || names.contains(&"main"),
                "{}: the lab's main picture is the scenario `main`",
                lab.name
            );
            names.sort_unstable();
            names.dedup();
            assert_eq!(
                names.len(),
                lab.scenarios.len(),
                "{}: a scenario name twice",
                lab.name
            );
            for s in lab.scenarios {
                assert!(
                    s.name.chars().all(|c| c.is_ascii_lowercase()
                        || c.is_ascii_digit()
                        || c == '-'
                        || c == '.'),
                    "{} {}: a file stem of lowercase letters, digits, '-' and '.'",
                    lab.name,
                    s.name
                );
                assert!(
                    s.args.windows(2).any(|w| w[0] == "--size"),
                    "{} {}: give --size, so the picture stays small and the same on every screen",
                    lab.name,
                    s.name
                );
                assert!(
                    !s.shows.is_empty(),
                    "{} {}: say what it shows",
                    lab.name,
                    s.name
                );
            }
        }
    }
}
