//! `cargo xtask starter OUT [--labs a,b]`: the workspace a course hands to its students, generated
//! from the solutions.
//!
//! What a student writes is marked in the lab crates and in `shaders/<lab>/` by whole-line
//! markers (ARCHITECTURE.md, "Solution regions"):
//!
//! ```text
//! // BEGIN SOLUTION
//! // task: Bresenham's line for every octant (lab 1, 1.2)
//! // starter: missing!();
//! // starter: Vec::new()
//! ...the solution...
//! // END SOLUTION
//! ```
//!
//! The starter gets, at the same indentation, a `// TODO(student): <task>` line, the starter lines
//! (`missing!()` becomes `irg_core::missing!("<lab>: <task>")`, which says once on the terminal what
//! is still to be written) and a closing `// END TODO`. The closing line keeps the round trip
//! checkable: every generation fills the starter's regions back from the solution and requires the
//! solution's exact text, so a starter can never drift from what it was made of.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::course::{self, Lab};

const BEGIN: &str = "// BEGIN SOLUTION";
const END: &str = "// END SOLUTION";
const TASK: &str = "// task:";
const STARTER: &str = "// starter:";
const TODO: &str = "// TODO(student):";
const END_TODO: &str = "// END TODO";
const MISSING: &str = "missing!()";

/// Files of the teacher's workspace that a student workspace does not get: CI, the gallery and
/// screenshots of the solutions, the tidy check of this repository's own layout (it names CI's
/// files), and the generator itself.
const TEACHER_ONLY: &[&str] = &[
    ".ci/",
    ".github/",
    "docs/",
    "tests/tests/tidy.rs",
    "xtask/src/grade/",
    "xtask/src/grade_check/",
    "xtask/src/starter.rs",
    "xtask/src/starter_readme.rs",
    "xtask/src/classroom.rs",
    "xtask/src/starter_check.rs",
    "xtask/src/gallery.rs",
    "xtask/src/scenario.rs",
    "xtask/src/teacher.rs",
];
/// A line of the teacher's xtask (any file of `xtask/src/`) that ends with this comment is left out
/// of the student's copy.
const TEACHER_LINE: &str = "// teacher only";

/// Extensions of the files that may hold solution regions.
const SOURCE_EXTENSIONS: &[&str] = &["rs", "glsl", "vert", "frag", "geom"];

/// One solution region of a file; line numbers count from 1.
#[derive(Debug, Clone, PartialEq)]
struct Region {
    begin: usize,
    end: usize,
    indent: String,
    task: String,
    starter: Vec<String>,
}

/// An error that points at a line of a file.
fn at(file: &str, line: usize, what: impl std::fmt::Display) -> anyhow::Error {
    anyhow::anyhow!("{file}:{line}: {what}")
}

fn is_marker(line: &str, marker: &str) -> bool {
    line.trim() == marker
}

/// The regions of `text` (named `file` in errors), checked: every BEGIN has its END, none nests or
/// overlaps another, and each says what the student writes.
fn regions(file: &str, text: &str) -> Result<Vec<Region>> {
    let mut found = Vec::new();
    let mut open: Option<Region> = None;
    let mut in_header = false;
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let trimmed = line.trim();
        if is_marker(line, BEGIN) {
            if let Some(outer) = &open {
                bail!(at(
                    file,
                    n,
                    format!(
                        "`{BEGIN}` inside the region opened on line {}: regions do not nest",
                        outer.begin
                    )
                ));
            }
            let indent = line[..line.len() - line.trim_start().len()].to_string();
            open = Some(Region {
                begin: n,
                end: 0,
                indent,
                task: String::new(),
                starter: Vec::new(),
            });
            in_header = true;
        } else if is_marker(line, END) {
            let Some(mut region) = open.take() else {
                bail!(at(
                    file,
                    n,
                    format!("`{END}` without a `{BEGIN}` before it")
                ));
            };
            if region.task.is_empty() {
                bail!(at(
                    file,
                    region.begin,
                    format!("the region has no `{TASK} ...` line saying what the student writes")
                ));
            }
            region.end = n;
            found.push(region);
            in_header = false;
        } else if let Some(region) = open.as_mut().filter(|_| in_header) {
            if let Some(task) = trimmed.strip_prefix(TASK) {
                if !region.task.is_empty() {
                    bail!(at(file, n, "a second `// task:` line in one region"));
                }
                region.task = task.trim().to_string();
                if region.task.is_empty() {
                    bail!(at(file, n, "an empty `// task:` line"));
                }
            } else if let Some(code) = trimmed.strip_prefix(STARTER) {
                region
                    .starter
                    .push(code.strip_prefix(' ').unwrap_or(code).to_string());
            } else {
                in_header = false;
            }
        } else if open.is_none() && (trimmed.starts_with(TASK) || trimmed.starts_with(STARTER)) {
            bail!(at(file, n, "a region header line outside a region"));
        }
    }
    if let Some(region) = open {
        bail!(at(
            file,
            region.begin,
            format!("`{BEGIN}` without its `{END}`")
        ));
    }
    Ok(found)
}

/// A Rust string literal holding `s`.
fn rust_string(s: &str) -> String {
    format!("{s:?}")
}

/// `text` with every region replaced by its starter; `lab` names the messages of `missing!()`.
fn strip(file: &str, text: &str, lab: &str, regions: &[Region]) -> Result<String> {
    let rust = file.ends_with(".rs");
    let lines: Vec<&str> = text.lines().collect();
    let mut out = String::with_capacity(text.len());
    let mut next = 0;
    for region in regions {
        for line in &lines[next..region.begin - 1] {
            out.push_str(line);
            out.push('\n');
        }
        let indent = &region.indent;
        let _ = writeln!(out, "{indent}{TODO} {}", region.task);
        for code in &region.starter {
            let code = if code.contains(MISSING) {
                if !rust {
                    bail!(at(
                        file,
                        region.begin,
                        "`missing!()` is for Rust; a shader's `// TODO(student):` line is reported by the loader"
                    ));
                }
                let message = rust_string(&format!("{lab}: {}", region.task));
                code.replace(MISSING, &format!("irg_core::missing!({message})"))
            } else {
                code.clone()
            };
            if code.is_empty() {
                out.push('\n');
            } else {
                let _ = writeln!(out, "{indent}{code}");
            }
        }
        let _ = writeln!(out, "{indent}{END_TODO}");
        next = region.end;
    }
    for line in &lines[next..] {
        out.push_str(line);
        out.push('\n');
    }
    Ok(out)
}

/// Whether the solution's `file` holds a task for the student (a solution region). A lab's file
/// without one is the course's alone: the grader compiles its own copy of it whatever a hand-in's
/// says (the lab 8 checks and the lab 5 square check are such files).
pub fn has_regions(file: &str, text: &str) -> Result<bool> {
    Ok(!regions(file, text)?.is_empty())
}

/// The solution `text` of `file` with only the regions whose task line contains `task` replaced
/// by their starter: a submission that left that one task undone (the grader's check uses it).
pub fn strip_task(file: &str, text: &str, lab: &str, task: &str) -> Result<String> {
    let chosen: Vec<Region> = regions(file, text)?
        .into_iter()
        .filter(|r| r.task.contains(task))
        .collect();
    if chosen.is_empty() {
        bail!("{file}: no solution region whose task says `{task}`");
    }
    strip(file, text, lab, &chosen)
}

/// The starter's text with its TODO blocks replaced, in order, by the solution's regions: the
/// inverse of [`strip`], used to prove a generation lost nothing.
fn fill(file: &str, starter: &str, solution: &str, regions: &[Region]) -> Result<String> {
    let solution: Vec<&str> = solution.lines().collect();
    let mut out = String::with_capacity(starter.len() * 2);
    let mut pending = regions.iter();
    let mut in_todo = false;
    for (i, line) in starter.lines().enumerate() {
        if in_todo {
            in_todo = !is_marker(line, END_TODO);
            continue;
        }
        if line.trim().starts_with(TODO) {
            let Some(region) = pending.next() else {
                bail!(at(
                    file,
                    i + 1,
                    "the starter has more TODO blocks than the solution has regions"
                ));
            };
            for solved in &solution[region.begin - 1..region.end] {
                out.push_str(solved);
                out.push('\n');
            }
            in_todo = true;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    if in_todo || pending.next().is_some() {
        bail!("{file}: the starter's TODO blocks do not match the solution's regions");
    }
    Ok(out)
}

/// The lab whose crate or shader folder holds `path` (relative, with `/`), if any.
fn lab_of(path: &str) -> Option<&'static Lab> {
    let mut parts = path.split('/');
    let (top, name) = (parts.next()?, parts.next()?);
    parts.next()?;
    if top != "crates" && top != "shaders" {
        return None;
    }
    course::LABS.iter().find(|lab| lab.name == name)
}

/// Whether regions are looked for in this file.
fn is_source(path: &str) -> bool {
    Path::new(path)
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| SOURCE_EXTENSIONS.contains(&e))
}

/// The workspace's files as git knows them (tracked and not ignored), sorted, relative with `/`.
fn workspace_files(root: &Path) -> Result<Vec<String>> {
    let output = Command::new("git")
        .args([
            "ls-files",
            "-z",
            "--cached",
            "--others",
            "--exclude-standard",
        ])
        .current_dir(root)
        .output()
        .context("running git ls-files (the starter is made from a git checkout)")?;
    if !output.status.success() {
        bail!(
            "git ls-files failed in {}: {}",
            root.display(),
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    let mut files: Vec<String> = output
        .stdout
        .split(|&b| b == 0)
        .filter(|name| !name.is_empty())
        .map(|name| String::from_utf8_lossy(name).into_owned())
        // A file deleted in the working tree but not yet in the index is not part of the tree.
        .filter(|name| root.join(name).is_file())
        .collect();
    files.sort();
    files.dedup();
    Ok(files)
}

/// `text` without its lines that end in [`TEACHER_LINE`]. A marker on a line of its own is an
/// error: rustfmt puts a long line's trailing comment there, and leaving out only the comment
/// would keep the line it was meant for (a clap attribute without its verb does not compile).
fn without_teacher_lines(path: &str, text: &str) -> Result<String> {
    let mut kept = String::new();
    for (n, line) in text.lines().enumerate() {
        let line_end = line.trim_end();
        if line_end.trim_start() == TEACHER_LINE {
            bail!(
                "{path}:{}: `{TEACHER_LINE}` stands on a line of its own (rustfmt moves a long \
                 line's comment): shorten the line it belongs to so the comment ends it",
                n + 1
            );
        }
        if !line_end.ends_with(TEACHER_LINE) {
            kept.push_str(line);
            kept.push('\n');
        }
    }
    Ok(kept)
}

fn teacher_only(path: &str) -> bool {
    TEACHER_ONLY
        .iter()
        .any(|t| path == *t || (t.ends_with('/') && path.starts_with(t)))
}

/// Arguments of `cargo xtask starter`.
#[derive(clap::Args)]
pub struct Args {
    /// The new (empty) folder to write the starter into.
    out: PathBuf,
    /// Only these labs get their solution regions stripped (default: every lab), e.g.
    /// `--labs vjezba1,vjezba2`; the others ship solved.
    #[arg(long, value_delimiter = ',', value_parser = course::lab)]
    labs: Option<Vec<&'static Lab>>,
}

/// A TODO line of the generated starter, for the student README.
struct Todo {
    path: String,
    line: usize,
    task: String,
}

pub fn run(root: &Path, args: &Args) -> Result<()> {
    let all: Vec<&'static Lab> = course::LABS.iter().collect();
    generate(root, &args.out, args.labs.as_deref().unwrap_or(&all))
}

/// Writes the starter into the new folder `out`, with the solution regions of `labs` stripped.
pub fn generate(root: &Path, out: &Path, labs: &[&'static Lab]) -> Result<()> {
    if out.exists()
        && std::fs::read_dir(out)
            .with_context(|| format!("reading {}", out.display()))?
            .next()
            .is_some()
    {
        bail!("{} is not empty; give a new folder", out.display());
    }
    let stripped_labs: Vec<&str> = labs.iter().map(|l| l.name).collect();

    // Read and check everything before writing anything, so an error leaves no half-made starter.
    let mut outputs: BTreeMap<String, Vec<u8>> = BTreeMap::new();
    let mut rewritten: Vec<(String, Vec<Region>)> = Vec::new();
    for path in workspace_files(root)? {
        if teacher_only(&path) {
            continue;
        }
        let bytes = std::fs::read(root.join(&path)).with_context(|| format!("reading {path}"))?;
        let mut contents = bytes;
        if is_source(&path) {
            let text =
                String::from_utf8(contents).with_context(|| format!("{path}: not UTF-8 text"))?;
            let found = regions(&path, &text)?;
            let lab = lab_of(&path);
            if let (Some(first), None) = (found.first(), lab) {
                bail!(at(
                    &path,
                    first.begin,
                    "a solution region outside a lab crate or a lab's shader folder"
                ));
            }
            contents = match lab {
                Some(lab) if !found.is_empty() && stripped_labs.contains(&lab.name) => {
                    let starter = strip(&path, &text, lab.name, &found)?;
                    rewritten.push((path.clone(), found));
                    starter.into_bytes()
                }
                _ => text.into_bytes(),
            };
        }
        if path.starts_with("xtask/src/") && path.ends_with(".rs") {
            let text = String::from_utf8(contents).with_context(|| format!("{path}: not UTF-8"))?;
            contents = without_teacher_lines(&path, &text)?.into_bytes();
        }
        outputs.insert(path, contents);
    }
    let readme = root.join("README.md");
    let teacher_readme = std::fs::read_to_string(&readme)
        .with_context(|| format!("reading {}", readme.display()))?;

    for (path, contents) in &outputs {
        let target = out.join(path);
        if let Some(dir) = target.parent() {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        std::fs::write(&target, contents)
            .with_context(|| format!("writing {}", target.display()))?;
        #[cfg(unix)]
        {
            let mode = std::fs::metadata(root.join(path))?.permissions();
            std::fs::set_permissions(&target, mode)?;
        }
    }

    // The starter lines are written as one line each; rustfmt lays them out as the rest of the
    // workspace is laid out, so the student's `cargo fmt --check` starts clean.
    let rust_files: Vec<PathBuf> = rewritten
        .iter()
        .filter(|(p, _)| p.ends_with(".rs"))
        .map(|(p, _)| out.join(p))
        .collect();
    if !rust_files.is_empty() {
        let status = Command::new("rustfmt")
            .args(["--edition", "2021"])
            .args(&rust_files)
            .status()
            .context("running rustfmt (rustup component add rustfmt)")?;
        if !status.success() {
            bail!("rustfmt failed on the starter's files ({status})");
        }
    }

    let mut todos = Vec::new();
    for (path, found) in &rewritten {
        let starter = std::fs::read_to_string(out.join(path))
            .with_context(|| format!("reading back {path}"))?;
        let solution = String::from_utf8_lossy(&std::fs::read(root.join(path))?).into_owned();
        let back = fill(path, &starter, &solution, found)?;
        if back != normalised(&solution) {
            let line = first_difference(&back, &solution);
            bail!(at(
                path,
                line,
                "filling the starter back from the solution does not give the solution (rustfmt changed code outside a region?)"
            ));
        }
        for (i, line) in starter.lines().enumerate() {
            if let Some(task) = line.trim().strip_prefix(TODO) {
                todos.push(Todo {
                    path: path.clone(),
                    line: i + 1,
                    task: task.trim().to_string(),
                });
            }
        }
    }

    let student_readme =
        crate::starter_readme::student_readme(&teacher_readme, &stripped_labs, |lab| {
            todos
                .iter()
                .filter(|t| lab_of(&t.path).is_some_and(|l| l.name == lab))
                .map(|t| (format!("{}:{}", t.path, t.line), t.task.clone()))
                .collect()
        });
    std::fs::write(out.join("README.md"), student_readme)
        .with_context(|| format!("writing {}", out.join("README.md").display()))?;
    let packages = crate::classroom::debian_packages(&teacher_readme)
        .context("README.md has no `- **Debian/Ubuntu**: `sudo apt-get install ...`` line")?;
    let workflow = out.join(crate::classroom::PATH);
    if let Some(dir) = workflow.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(&workflow, crate::classroom::workflow(labs, &packages))
        .with_context(|| format!("writing {}", workflow.display()))?;

    println!(
        "starter: {} files into {}; {} regions in {} files replaced ({} labs stripped)",
        outputs.len(),
        out.display(),
        todos.len(),
        rewritten.len(),
        stripped_labs.len()
    );
    Ok(())
}

/// `text` with a final newline, as [`strip`] and [`fill`] write every line.
fn normalised(text: &str) -> String {
    text.lines().map(|l| format!("{l}\n")).collect()
}

fn first_difference(a: &str, b: &str) -> usize {
    a.lines()
        .zip(b.lines())
        .position(|(x, y)| x != y)
        .map_or_else(|| a.lines().count().min(b.lines().count()) + 1, |i| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines are joined here so that no line of this file is itself a marker.
    fn text(lines: &[&str]) -> String {
        lines.iter().map(|l| format!("{l}\n")).collect()
    }

    fn begin(indent: &str) -> String {
        format!("{indent}{BEGIN}")
    }

    fn end(indent: &str) -> String {
        format!("{indent}{END}")
    }

    fn solution() -> String {
        text(&[
            "pub fn line(a: i32, b: i32) -> Vec<i32> {",
            &begin("    "),
            "    // task: Bresenham's line (1.2)",
            "    // starter: missing!();",
            "    // starter: let _ = (a, b);",
            "    // starter: Vec::new()",
            "    (a..=b).collect()",
            &end("    "),
            "}",
        ])
    }

    #[test]
    fn a_region_becomes_its_starter_and_fills_back() {
        let solution = solution();
        let found = regions("lib.rs", &solution).expect("valid regions");
        assert_eq!(found.len(), 1);
        assert_eq!((found[0].begin, found[0].end), (2, 8));
        let starter = strip("lib.rs", &solution, "vjezba1", &found).expect("strip");
        assert_eq!(
            starter,
            text(&[
                "pub fn line(a: i32, b: i32) -> Vec<i32> {",
                "    // TODO(student): Bresenham's line (1.2)",
                "    irg_core::missing!(\"vjezba1: Bresenham's line (1.2)\");",
                "    let _ = (a, b);",
                "    Vec::new()",
                "    // END TODO",
                "}",
            ])
        );
        assert_eq!(
            fill("lib.rs", &starter, &solution, &found).expect("fill"),
            solution
        );
    }

    #[test]
    fn task_text_is_escaped_in_the_message() {
        let solution = text(&[
            &begin(""),
            "// task: the \"inside\" test \\ 2.2",
            "// starter: missing!();",
            "x();",
            &end(""),
        ]);
        let found = regions("a.rs", &solution).expect("valid");
        let starter = strip("a.rs", &solution, "vjezba2", &found).expect("strip");
        assert!(
            starter.contains(r#"irg_core::missing!("vjezba2: the \"inside\" test \\ 2.2");"#),
            "{starter}"
        );
    }

    #[test]
    fn shader_regions_have_no_missing_macro() {
        let shader = text(&[
            &begin("    "),
            "    // task: Phong (8.2.3)",
            "    // starter: missing!();",
            "    color = vec3(1.0);",
            &end("    "),
        ]);
        let found = regions("shaders/vjezba8c/lighting.glsl", &shader).expect("valid");
        let err = strip(
            "shaders/vjezba8c/lighting.glsl",
            &shader,
            "vjezba8c",
            &found,
        )
        .expect_err("missing!() in GLSL");
        assert!(err.to_string().contains("for Rust"), "{err}");
    }

    #[test]
    fn broken_regions_are_errors_with_file_and_line() {
        let cases = [
            (
                text(&[&begin(""), "// task: t", "x"]),
                "f.rs:1:",
                "without its",
            ),
            (text(&["x", &end("")]), "f.rs:2:", "without a"),
            (
                text(&[&begin(""), "// task: t", &begin("  "), &end(""), &end("")]),
                "f.rs:3:",
                "do not nest",
            ),
            (
                text(&[&begin(""), "x", &end("")]),
                "f.rs:1:",
                "no `// task:",
            ),
            (text(&["// task: stray"]), "f.rs:1:", "outside a region"),
        ];
        for (source, place, what) in cases {
            let err = regions("f.rs", &source).expect_err("must be rejected");
            let message = err.to_string();
            assert!(
                message.starts_with(place) && message.contains(what),
                "{message}"
            );
        }
    }

    #[test]
    fn only_lab_crates_and_lab_shaders_hold_regions() {
        assert_eq!(
            lab_of("crates/vjezba1/src/lib.rs").map(|l| l.name),
            Some("vjezba1")
        );
        assert_eq!(
            lab_of("shaders/vjezba8c/lighting.glsl").map(|l| l.name),
            Some("vjezba8c")
        );
        assert!(lab_of("crates/irg-core/src/lib.rs").is_none());
        assert!(lab_of("xtask/src/main.rs").is_none());
        assert!(lab_of("crates/vjezba1").is_none());
    }

    #[test]
    fn a_changed_starter_does_not_fill_back() {
        let solution = solution();
        let found = regions("lib.rs", &solution).expect("valid");
        let starter = strip("lib.rs", &solution, "vjezba1", &found).expect("strip");
        let broken = starter.replace("// END TODO\n", "");
        let filled = fill("lib.rs", &broken, &solution, &found);
        assert!(filled.is_err() || filled.is_ok_and(|f| f != solution));
    }

    #[test]
    fn a_teacher_marker_alone_on_its_line_is_an_error() {
        let kept = without_teacher_lines(
            "xtask/src/main.rs",
            "    Check,\n    Grade, // teacher only\n}\n",
        )
        .unwrap();
        assert_eq!(kept, "    Check,\n}\n");
        let moved =
            "    #[command(about = \"long\")]\n    // teacher only\n    Seed, // teacher only\n";
        let error = without_teacher_lines("xtask/src/main.rs", moved).unwrap_err();
        assert!(
            error.to_string().contains("xtask/src/main.rs:2:"),
            "{error}"
        );
    }

    #[test]
    fn teacher_files_stay_out() {
        assert!(teacher_only(".ci/run"));
        assert!(teacher_only("xtask/src/starter.rs"));
        assert!(!teacher_only("xtask/src/main.rs"));
        assert!(!teacher_only("crates/vjezba1/src/lib.rs"));
    }
}
