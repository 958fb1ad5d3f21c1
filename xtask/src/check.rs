//! `cargo xtask check [LAB] [--task R1] [--json] [--junit FILE]`: the student's self-check. It
//! builds the lab's tests once, runs its acceptance tests (the course table's, `course::LABS`),
//! and scores them by the same core as the teacher's grader (`score`): one line per task with
//! the manual's points, and for a task that does not pass yet its first failing assertion and
//! where its `TODO(student)` is. It exits with 0 only when every required task passes (with
//! `--task`, when that task passes: a GitHub Classroom step).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::course::{self, points, tag, Lab, Task, LABS};
use crate::libtest;
use crate::score::{self, Outcome, Score, TestOutcome};

/// Arguments of `cargo xtask check`.
#[derive(clap::Args)]
pub struct Args {
    /// The lab (default: the lab whose folder you are in; elsewhere, a line for every lab).
    #[arg(value_parser = course::lab)]
    pub lab: Option<&'static Lab>,
    /// Only this task: R1, R2, ... (required) or E1, E2, ... (extras), as `grades.csv` names them.
    #[arg(long)]
    pub task: Option<String>,
    /// The result as JSON on stdout instead of lines.
    #[arg(long)]
    pub json: bool,
    /// Also write the result as JUnit XML (one test case per task), for GitLab, Jenkins, IDEs.
    #[arg(long)]
    pub junit: Option<PathBuf>,
}

/// The task of `lab` that `tag` names.
pub fn task_by_tag(lab: &'static Lab, tag_text: &str) -> Result<usize> {
    (0..lab.tasks.len())
        .find(|&i| tag(lab, i).eq_ignore_ascii_case(tag_text))
        .with_context(|| {
            let tags: Vec<String> = (0..lab.tasks.len()).map(|i| tag(lab, i)).collect();
            format!(
                "{} has no task `{tag_text}`; its tasks: {}",
                lab.name,
                tags.join(", ")
            )
        })
}

/// A lab's check: how each task came out, from one build and one run of each test binary.
pub struct Checked {
    pub lab: &'static Lab,
    pub score: Score,
    /// The tasks checked (all, or the one of `--task`), by index into `lab.tasks`.
    pub tasks: Vec<usize>,
    /// The compiler's first errors, when the lab does not build.
    pub build_errors: Option<String>,
}

impl Checked {
    /// Whether what was asked passed: every required task, or the one task of `--task`.
    pub fn ok(&self) -> bool {
        if self.build_errors.is_some() {
            return false;
        }
        match self.tasks.as_slice() {
            [one] if self.tasks.len() < self.lab.tasks.len() => self.score.tasks[*one].passed,
            _ => self.score.passed(),
        }
    }
}

/// The test binaries of `lab`'s package in cargo's JSON messages, labelled as the grader labels
/// them, and the compiler's errors as it renders them.
fn test_binaries(messages: &str, manifest: &Path) -> (BTreeMap<String, PathBuf>, String) {
    let mut binaries = BTreeMap::new();
    let mut errors = String::new();
    for line in messages.lines() {
        let Ok(message) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        let ours = message["manifest_path"]
            .as_str()
            .is_some_and(|p| Path::new(p) == manifest);
        match message["reason"].as_str() {
            Some("compiler-artifact") if ours && message["profile"]["test"] == true => {
                let Some(exe) = message["executable"].as_str() else {
                    continue;
                };
                let kind = message["target"]["kind"][0].as_str().unwrap_or("");
                let name = message["target"]["name"].as_str().unwrap_or("");
                let label = match kind {
                    "lib" => "lib".to_string(),
                    "bin" => format!("bin {name}"),
                    _ => format!("tests/{name}.rs"),
                };
                binaries.insert(label, PathBuf::from(exe));
            }
            Some("compiler-message") if message["message"]["level"] == "error" => {
                if let Some(rendered) = message["message"]["rendered"].as_str() {
                    errors.push_str(rendered);
                }
            }
            _ => {}
        }
    }
    (binaries, errors)
}

/// The first `n` errors of the compiler's output (each starts with `error`).
fn first_errors(rendered: &str, n: usize) -> String {
    let mut out = String::new();
    let mut count = 0;
    for line in rendered.lines() {
        if line.starts_with("error") {
            count += 1;
            if count > n {
                let rest = rendered.matches("\nerror").count() + 1 - n;
                let _ = writeln!(
                    out,
                    "... and {rest} more errors (`cargo build -p <lab>` shows all)"
                );
                break;
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    out.trim_end().to_string()
}

/// Builds `lab`'s tests in the workspace `root` and runs the tests of `tasks` (indices into
/// `lab.tasks`).
pub fn check(root: &Path, lab: &'static Lab, tasks: &[usize]) -> Result<Checked> {
    let krate = root.join("crates").join(lab.name);
    let manifest = krate.join("Cargo.toml");
    let output = crate::cargo::cargo(root)
        .args([
            "test",
            "--no-run",
            "-p",
            lab.name,
            "--message-format",
            "json-diagnostic-rendered-ansi",
        ])
        .env("CARGO_TERM_COLOR", "never")
        .output()
        .context("running cargo test --no-run")?;
    let messages = String::from_utf8_lossy(&output.stdout);
    let (binaries, errors) = test_binaries(&messages, &manifest);
    let wanted: Vec<&str> = tasks
        .iter()
        .flat_map(|&i| lab.tasks[i].tests.iter().copied())
        .collect();
    if !output.status.success() {
        let errors = if errors.is_empty() {
            crate::cargo::last_lines(&String::from_utf8_lossy(&output.stderr), 30)
        } else {
            first_errors(&strip_ansi(&errors), 3)
        };
        let score = score::score(lab, &[], score::Built::No, |_| None);
        return Ok(Checked {
            lab,
            score,
            tasks: tasks.to_vec(),
            build_errors: Some(errors),
        });
    }
    let mut outcomes = Vec::new();
    for (binary, exe) in &binaries {
        let mut run = Command::new(exe);
        run.args(&wanted)
            .arg("--exact")
            .current_dir(&krate)
            .env("CARGO_MANIFEST_DIR", &krate)
            // A skipped GL test proves nothing, here as in the grader: without OpenGL it fails
            // and says what to install.
            .env_remove(irg_core::testing::SKIP_GL_ENV)
            .stdin(std::process::Stdio::null());
        let ran = run
            .output()
            .with_context(|| format!("running {}", exe.display()))?;
        let stdout = String::from_utf8_lossy(&ran.stdout);
        let failures = libtest::failures(&stdout);
        for (name, result) in libtest::results(&stdout) {
            let outcome = match result {
                libtest::Result::Ok => Outcome::Passed,
                libtest::Result::Ignored => Outcome::Ignored,
                libtest::Result::Failed => Outcome::Failed(
                    failures
                        .get(&name)
                        .cloned()
                        .unwrap_or_else(|| "failed (no message)".into()),
                ),
            };
            outcomes.push(TestOutcome {
                binary: binary.clone(),
                name,
                outcome,
            });
        }
        // A binary that ended without its summary (a crash, an exit from inside a test) did not
        // get to report the tests it had left.
        if !stdout.contains("test result:") {
            let why = format!(
                "{binary} ended before it reported every test ({}): {}",
                ran.status,
                crate::cargo::last_lines(&String::from_utf8_lossy(&ran.stderr), 3)
            );
            for name in &wanted {
                if !outcomes.iter().any(|o| o.name == *name) {
                    outcomes.push(TestOutcome {
                        binary: binary.clone(),
                        name: name.to_string(),
                        outcome: Outcome::Failed(why.clone()),
                    });
                }
            }
        }
    }
    let score = score::score(lab, &outcomes, score::Built::Yes, |_| None);
    Ok(Checked {
        lab,
        score,
        tasks: tasks.to_vec(),
        build_errors: None,
    })
}

/// `text` without the terminal's colour codes (the compiler renders them for a terminal).
fn strip_ansi(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' && chars.peek() == Some(&'[') {
            for c in chars.by_ref() {
                if c.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// Where the student writes `task`: the `TODO(student)` lines of the workspace's lab crate and
/// shaders whose task text the table's task names.
pub fn todos(root: &Path, lab: &Lab, task: &Task) -> Vec<String> {
    let mut found = Vec::new();
    for (dir, shown) in [
        (
            root.join("crates").join(lab.name),
            format!("crates/{}", lab.name),
        ),
        (
            root.join("shaders").join(lab.name),
            format!("shaders/{}", lab.name),
        ),
    ] {
        let mut files = Vec::new();
        collect_files(&dir, &mut files);
        files.sort();
        for file in files {
            let Ok(text) = std::fs::read_to_string(&file) else {
                continue;
            };
            for (i, line) in text.lines().enumerate() {
                let Some(todo) = line.trim().strip_prefix("// TODO(student):") else {
                    continue;
                };
                if task.todos.iter().any(|t| todo.contains(t)) {
                    let relative = file.strip_prefix(&dir).unwrap_or(&file);
                    found.push(format!(
                        "{shown}/{}:{}",
                        relative.to_string_lossy().replace('\\', "/"),
                        i + 1
                    ));
                }
            }
        }
    }
    found
}

fn collect_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            collect_files(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// The lab whose crate or shader folder `dir` is in, below the workspace `root`.
fn lab_of_folder(root: &Path, dir: &Path) -> Option<&'static Lab> {
    let relative = dir.strip_prefix(root).ok()?;
    let mut parts = relative.components();
    let top = parts.next()?.as_os_str().to_str()?;
    let name = parts.next()?.as_os_str().to_str()?;
    (top == "crates" || top == "shaders")
        .then(|| LABS.iter().find(|l| l.name == name))
        .flatten()
}

/// The lines `check` prints for one lab.
pub fn lines(root: &Path, checked: &Checked) -> String {
    let lab = checked.lab;
    let mut out = format!("{}: {}\n", lab.name, lab.chapter);
    if let Some(errors) = &checked.build_errors {
        let _ = writeln!(
            out,
            "  the lab does not build, so no test ran; the compiler's first errors:\n\n{}\n",
            indent(errors, "    ")
        );
    }
    for &i in &checked.tasks {
        let t = &checked.score.tasks[i];
        let kind = t
            .task
            .tenths
            .map_or("required".to_string(), |p| format!("{} boda", points(p)));
        // A task's text that names its section already keeps it once.
        let section = lab.section_of(t.task);
        let section = if t.task.what.contains(section) {
            String::new()
        } else {
            format!("{section}, ")
        };
        let _ = writeln!(
            out,
            "  [{}] {:<3} {} ({section}{kind})",
            if t.passed { " ok " } else { "FAIL" },
            tag(lab, i),
            t.task.what,
        );
        if !t.passed && checked.build_errors.is_none() {
            if let Some((test, why)) = t.failing.first() {
                let _ = writeln!(out, "         {test}: {}", libtest::first_line(why));
            }
            for todo in todos(root, lab, t.task) {
                let _ = writeln!(out, "         write it at {todo}");
            }
        }
    }
    if checked.tasks.len() == lab.tasks.len() {
        let extras: u32 = lab.tasks.iter().filter_map(|t| t.tenths).sum();
        if extras > 0 {
            let cap = lab
                .extras_max_tenths
                .map(|c| format!(" (at most {} boda count)", points(c)))
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "  extras: {} of {} boda{cap}",
                points(checked.score.tenths),
                points(extras)
            );
        }
        if !lab.scenarios.is_empty() {
            out.push_str(
                "  the grader also renders these pictures and sets them beside the reference's:\n",
            );
            for scenario in lab.scenarios {
                let png = format!("{}-{}.png", lab.name, scenario.name);
                let _ = writeln!(
                    out,
                    "    {}: {}\n      {}",
                    scenario.name,
                    scenario.shows,
                    scenario.command_line(lab, &png)
                );
            }
        }
        if checked.ok() {
            out.push_str("  all required tasks pass: the lab is passed\n");
        } else {
            let left: Vec<String> = (0..lab.tasks.len())
                .filter(|&i| lab.tasks[i].tenths.is_none() && !checked.score.tasks[i].passed)
                .map(|i| format!("{} ({})", tag(lab, i), lab.tasks[i].what))
                .collect();
            let _ = writeln!(out, "  left to do: {}", left.join("; "));
        }
    }
    out
}

fn indent(text: &str, by: &str) -> String {
    text.lines()
        .map(|l| format!("{by}{l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The check as JSON: the lab, each task (its tag, the manual's points, passed, the failing
/// tests with their messages, its TODO lines), the extras after the cap, and the verdict.
pub fn json(root: &Path, checked: &Checked) -> serde_json::Value {
    let lab = checked.lab;
    let tasks: Vec<serde_json::Value> = checked
        .tasks
        .iter()
        .map(|&i| {
            let t = &checked.score.tasks[i];
            serde_json::json!({
                "tag": tag(lab, i),
                "task": t.task.what,
                "section": lab.section_of(t.task),
                "required": t.task.tenths.is_none(),
                "points": t.task.tenths.map(points),
                "passed": t.passed,
                "failing": t.failing.iter().map(|(test, why)| serde_json::json!({
                    "test": test,
                    "message": why,
                })).collect::<Vec<_>>(),
                "todo": todos(root, lab, t.task),
            })
        })
        .collect();
    serde_json::json!({
        "lab": lab.name,
        "chapter": lab.chapter,
        "asks": lab.asks,
        "built": checked.build_errors.is_none(),
        "build_errors": checked.build_errors,
        "tasks": tasks,
        "extras": points(checked.score.tenths),
        "passed": checked.ok(),
    })
}

/// The check as JUnit XML: one test suite for the lab, one test case per task.
pub fn junit(checked: &Checked) -> String {
    let lab = checked.lab;
    let escape = |t: &str| html_escape::encode_double_quoted_attribute(t).into_owned();
    let failed = checked
        .tasks
        .iter()
        .filter(|&&i| !checked.score.tasks[i].passed)
        .count();
    let mut xml = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failed}\">\n",
        escape(lab.name),
        checked.tasks.len()
    );
    for &i in &checked.tasks {
        let t = &checked.score.tasks[i];
        let _ = write!(
            xml,
            "    <testcase classname=\"{}\" name=\"{}\"",
            escape(lab.name),
            escape(&format!("{} {}", tag(lab, i), t.task.what))
        );
        if t.passed {
            xml.push_str("/>\n");
            continue;
        }
        xml.push_str(">\n");
        let message = match (&checked.build_errors, t.failing.first()) {
            (Some(errors), _) => format!("the lab does not build\n{errors}"),
            (None, Some((test, why))) => format!("{test}: {why}"),
            (None, None) => "not passed".into(),
        };
        let _ = writeln!(
            xml,
            "      <failure message=\"{}\">{}</failure>\n    </testcase>",
            escape(&libtest::first_line(&message)),
            html_escape::encode_text(&message)
        );
    }
    xml.push_str("  </testsuite>\n</testsuites>\n");
    xml
}

/// Writes `text` to `path` whole or not at all: into a file beside it, then renamed (an
/// interrupted check leaves no half-written report).
fn write_whole(path: &Path, text: &str) -> Result<()> {
    let name = path
        .file_name()
        .with_context(|| format!("{} names no file", path.display()))?;
    let partial = path.with_file_name(format!(".{}.partial", name.to_string_lossy()));
    std::fs::write(&partial, text).with_context(|| format!("writing {}", partial.display()))?;
    std::fs::rename(&partial, path).with_context(|| format!("writing {}", path.display()))
}

pub fn run(root: &Path, args: &Args) -> Result<()> {
    let lab = match args.lab {
        Some(lab) => Some(lab),
        None => std::env::current_dir()
            .ok()
            .and_then(|dir| lab_of_folder(root, &dir)),
    };
    let Some(lab) = lab else {
        if args.task.is_some() {
            bail!("--task needs the lab it is a task of: cargo xtask check LAB --task R1");
        }
        return summary(root, args);
    };
    let tasks = match &args.task {
        Some(t) => vec![task_by_tag(lab, t)?],
        None => (0..lab.tasks.len()).collect(),
    };
    if lab.tasks.is_empty() {
        println!(
            "{}: nothing to write in this lab, so nothing to check",
            lab.name
        );
        return Ok(());
    }
    let checked = check(root, lab, &tasks)?;
    if args.json {
        println!("{:#}", json(root, &checked));
    } else {
        print!("{}", lines(root, &checked));
    }
    if let Some(path) = &args.junit {
        write_whole(path, &junit(&checked))?;
    }
    if checked.ok() {
        Ok(())
    } else if checked.build_errors.is_some() {
        bail!("{} does not build", lab.name)
    } else {
        bail!("not every task checked passes yet")
    }
}

/// One line per lab: required tasks passed and extras.
fn summary(root: &Path, args: &Args) -> Result<()> {
    let mut all = Vec::new();
    let mut ok = true;
    for lab in LABS.iter().filter(|l| !l.tasks.is_empty()) {
        let checked = check(root, lab, &(0..lab.tasks.len()).collect::<Vec<_>>())?;
        ok &= checked.ok();
        if args.json {
            all.push(json(root, &checked));
        } else if let Some(errors) = &checked.build_errors {
            println!(
                "{:<15} does not build: {}",
                lab.name,
                errors.lines().next().unwrap_or("")
            );
        } else {
            println!(
                "{:<15} required {}/{}, extras {} boda{}",
                lab.name,
                checked.score.required_passed,
                checked.score.required,
                points(checked.score.tenths),
                if checked.ok() {
                    ""
                } else {
                    " (not passed yet)"
                }
            );
        }
    }
    if args.json {
        println!("{:#}", serde_json::Value::Array(all));
    }
    if ok {
        Ok(())
    } else {
        bail!("not every lab is passed yet: `cargo xtask check LAB` says what is left")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_follow_the_table_and_name_tasks() {
        let lab = course::lab("vjezba1").unwrap();
        let tags: Vec<String> = (0..lab.tasks.len()).map(|i| tag(lab, i)).collect();
        assert_eq!(tags, ["R1", "R2", "E1", "E2", "E3", "E4"]);
        assert_eq!(task_by_tag(lab, "e2").unwrap(), 3);
        let err = task_by_tag(lab, "R9").unwrap_err().to_string();
        assert!(err.contains("R1, R2, E1"), "{err}");
    }

    #[test]
    fn a_build_error_is_its_first_errors() {
        let rendered =
            "error[E0425]: one\n --> a.rs:1:1\n\nerror: two\n\nerror: three\n\nerror: four\n";
        let shown = first_errors(rendered, 2);
        assert!(
            shown.starts_with("error[E0425]: one\n --> a.rs:1:1"),
            "{shown}"
        );
        assert!(shown.contains("error: two") && !shown.contains("three"));
        assert!(
            shown.ends_with("2 more errors (`cargo build -p <lab>` shows all)"),
            "{shown}"
        );
        assert_eq!(
            strip_ansi("\u{1b}[1m\u{1b}[31merror\u{1b}[0m: x"),
            "error: x"
        );
    }

    /// The table's words for where each task is written name regions that exist, and every region
    /// of a lab is some task's of that lab (else `check` could not say where to write it).
    #[test]
    fn every_region_is_a_tasks_and_every_task_names_its_regions() {
        let root = crate::cargo::root();
        let regions_of = |lab: &Lab| -> Vec<String> {
            let mut files = Vec::new();
            collect_files(&root.join("crates").join(lab.name), &mut files);
            collect_files(&root.join("shaders").join(lab.name), &mut files);
            files
                .iter()
                .filter_map(|f| std::fs::read_to_string(f).ok())
                .flat_map(|text| {
                    text.lines()
                        // A region's task line; in the starter, the TODO line that replaced it.
                        .filter_map(|l| {
                            let l = l.trim();
                            l.strip_prefix("// task:")
                                .or_else(|| l.strip_prefix("// TODO(student):"))
                                .map(str::to_string)
                        })
                        .collect::<Vec<_>>()
                })
                .collect()
        };
        let all: Vec<String> = LABS.iter().flat_map(&regions_of).collect();
        for lab in LABS {
            for task in lab.tasks {
                assert!(
                    !task.todos.is_empty(),
                    "{}: \"{}\" says nowhere",
                    lab.name,
                    task.what
                );
                for words in task.todos {
                    assert!(
                        all.iter().any(|r| r.contains(words)),
                        "{}: \"{words}\" names no region",
                        lab.name
                    );
                }
            }
            for region in regions_of(lab) {
                assert!(
                    lab.tasks
                        .iter()
                        .any(|t| t.todos.iter().any(|w| region.contains(w))),
                    "{}: no task of the table names the region \"{region}\"",
                    lab.name
                );
            }
        }
    }

    #[test]
    fn the_folder_says_which_lab() {
        let root = Path::new("/w");
        assert_eq!(
            lab_of_folder(root, Path::new("/w/crates/vjezba2/src")).map(|l| l.name),
            Some("vjezba2")
        );
        assert_eq!(
            lab_of_folder(root, Path::new("/w/shaders/vjezba8c")).map(|l| l.name),
            Some("vjezba8c")
        );
        assert!(lab_of_folder(root, Path::new("/w/crates/irg-core")).is_none());
        assert!(lab_of_folder(root, Path::new("/w")).is_none());
    }
}
