//! `cargo xtask starter-check`: what CI proves about the student starter. It is generated twice
//! and must be byte-identical; it builds with `--locked` and passes rustfmt and clippy; every
//! program runs headless through a script of clicks and keys without a panic and says what is not
//! written yet; each lab's acceptance tests all pass on the solution and fail on the starter, with
//! at least one failing test for every required task; and the template's own tests pass there.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::cargo::{cargo_in, checked};
use crate::course::{Lab, LABS};
use crate::files::Scratch;

/// Clicks of both buttons, a drag, keys that switch the labs' extras, motion: enough to reach the
/// code of every task, short enough for a few frames.
const SCRIPT: &str = "frames 1; click 120 120; click 320 200; click 220 320; click 140 300; \
                      rclick 200 200; rclick 210 210; move 260 240; key Space; key 1; key 2; \
                      key A; key C; key W; frames 3";

/// Every file below `dir`, relative, with its bytes.
fn tree(dir: &Path) -> Result<BTreeMap<PathBuf, Vec<u8>>> {
    let mut files = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).with_context(|| format!("reading {}", d.display()))? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let bytes = std::fs::read(&path)?;
                files.insert(path.strip_prefix(dir)?.to_path_buf(), bytes);
            }
        }
    }
    Ok(files)
}

/// `test NAME ... ok|FAILED` lines of libtest's output, as (name, passed).
fn test_results(stdout: &str) -> Vec<(String, bool)> {
    stdout
        .lines()
        .filter_map(|line| {
            let rest = line.strip_prefix("test ")?;
            let (name, outcome) = rest.rsplit_once(" ... ")?;
            match outcome.trim() {
                "ok" => Some((name.trim().to_string(), true)),
                "FAILED" => Some((name.trim().to_string(), false)),
                _ => None,
            }
        })
        .collect()
}

pub fn run(root: &Path) -> Result<()> {
    let scratch = Scratch::new("irg-starter-check")?;
    let (a, b) = (scratch.path().join("a"), scratch.path().join("b"));
    let all: Vec<&'static Lab> = LABS.iter().collect();
    for out in [&a, &b] {
        crate::starter::generate(root, out, &all)?;
    }
    if tree(&a)? != tree(&b)? {
        bail!("two generations of the starter differ");
    }
    println!("starter-check: two generations are byte-identical");

    // A target directory of its own: cargo names a workspace member's artifacts by its path
    // relative to the workspace, so the starter's and the solution's crates would share artifacts
    // and an older solution file could be taken as built by the starter's newer ones.
    let solution_target = crate::cargo::target_dir(root);
    let target = solution_target.join("starter");
    checked(
        {
            let mut c = cargo_in(&a, &target);
            c.args(["build", "--workspace", "--all-targets", "--locked"]);
            c
        },
        "cargo build --workspace --all-targets --locked (starter)",
    )?;
    checked(
        {
            let mut c = cargo_in(&a, &target);
            c.args(["fmt", "--all", "--", "--check"]);
            c
        },
        "cargo fmt --check (starter)",
    )?;
    checked(
        {
            let mut c = cargo_in(&a, &target);
            c.args([
                "clippy",
                "--workspace",
                "--all-targets",
                "--locked",
                "--",
                "-D",
                "warnings",
            ]);
            c
        },
        "cargo clippy -D warnings (starter)",
    )?;
    println!("starter-check: builds with --locked, rustfmt and clippy are clean");

    for lab in LABS {
        let main = a.join("crates").join(lab.name).join("src/main.rs");
        let windowed = std::fs::read_to_string(&main)
            .with_context(|| format!("reading {}", main.display()))?
            .contains("irg_core::run::<");
        let exe = target.join("debug").join(lab.name);
        let mut command = Command::new(&exe);
        command
            .current_dir(&a)
            .env("IRG_ASSETS", &a)
            .stdin(std::process::Stdio::null());
        if windowed {
            command.args(["--headless", "--input", SCRIPT, "--frames", "2"]);
        }
        let output = checked(command, &format!("{} (starter, headless script)", lab.name))?;
        let said = String::from_utf8_lossy(&output.stderr);
        let missing = said
            .lines()
            .filter(|l| l.contains("not written yet: "))
            .count();
        println!(
            "starter-check: {:<15} ran; {missing} parts reported missing",
            lab.name
        );
    }

    println!("\n| lab | tests in the starter | failing on the starter | passing on the solution |");
    println!("|---|---:|---:|---:|");
    let mut problems = Vec::new();
    for lab in LABS {
        let tests = |dir: &Path, target: &Path, which: &str| -> Result<Vec<(String, bool)>> {
            let output = cargo_in(dir, target)
                .args(["test", "--locked", "--no-fail-fast", "-p", lab.name])
                .output()
                .with_context(|| format!("running the tests of {} ({which})", lab.name))?;
            Ok(test_results(&String::from_utf8_lossy(&output.stdout)))
        };
        let solved = tests(root, &solution_target, "solution")?;
        let results = tests(&a, &target, "starter")?;
        let failing: Vec<&str> = results
            .iter()
            .filter(|(_, ok)| !ok)
            .map(|(n, _)| n.as_str())
            .collect();
        let passing_solved = solved.iter().filter(|(_, ok)| *ok).count();
        println!(
            "| {} | {} | {} | {} |",
            lab.name,
            results.len(),
            failing.len(),
            passing_solved
        );
        if passing_solved != solved.len() {
            problems.push(format!(
                "{}: only {passing_solved} of {} tests pass on the solution",
                lab.name,
                solved.len()
            ));
        }
        // A test may only be missing from the starter because it sits inside a solution region
        // (a check of the solution's own helper); every starter test is one of the solution's.
        let solved_names: Vec<&str> = solved.iter().map(|(n, _)| n.as_str()).collect();
        if let Some((stray, _)) = results
            .iter()
            .find(|(n, _)| !solved_names.contains(&n.as_str()))
        {
            problems.push(format!(
                "{}: the starter has a test the solution lacks: {stray}",
                lab.name
            ));
        }
        problems.extend(unchecked_tasks(lab, &failing));
    }
    if !problems.is_empty() {
        bail!(
            "the starter's acceptance tests miss tasks:\n{}",
            problems.join("\n")
        );
    }
    println!("\nstarter-check: every required task has a test that fails on the starter");
    // The template's own tests know nothing of the labs' solutions: they pass for students too.
    checked(
        {
            let mut c = cargo_in(&a, &target);
            c.args([
                "test",
                "--locked",
                "-p",
                "irg-core",
                "-p",
                "irg-tests",
                "-p",
                "xtask",
            ]);
            c
        },
        "the template's tests (irg-core, tests/, xtask) in the starter",
    )?;
    println!("starter-check: the template's own tests pass in the starter");
    Ok(())
}

/// The required tasks of `lab` none of whose tests is among `failing` (the starter's failures):
/// a task the starter would hand out as done.
fn unchecked_tasks(lab: &Lab, failing: &[&str]) -> Vec<String> {
    lab.tasks
        .iter()
        .filter(|task| task.tenths.is_none() && !task.tests.iter().any(|t| failing.contains(t)))
        .map(|task| {
            format!(
                "{}: no test of the required task \"{}\" fails on the starter (its tests: {})",
                lab.name,
                task.what,
                task.tests.join(", ")
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::course::Task;

    #[test]
    fn a_required_task_needs_a_failing_test_and_an_extra_does_not() {
        let lab = Lab {
            name: "vjezba1",
            chapter: "",
            asks: "",
            tasks: &[
                Task {
                    what: "lines",
                    tenths: None,
                    tests: &["lines_are_blue", "line::tests::octants"],
                    section: None,
                    todos: &[],
                },
                Task {
                    what: "integer lines",
                    tenths: Some(3),
                    tests: &["integer"],
                    section: None,
                    todos: &[],
                },
            ],
            extras_max_tenths: None,
            scenarios: &[],
        };
        assert!(unchecked_tasks(&lab, &["line::tests::octants"]).is_empty());
        let missed = unchecked_tasks(&lab, &["integer", "something_else"]);
        assert_eq!(missed.len(), 1);
        assert!(missed[0].contains("required task \"lines\""), "{missed:?}");
    }

    #[test]
    fn libtest_lines_are_read() {
        let out = "running 3 tests\ntest a::b ... ok\ntest c ... FAILED\ntest d ... ignored\n\
                   test result: FAILED. 1 passed; 1 failed";
        assert_eq!(
            test_results(out),
            vec![("a::b".to_string(), true), ("c".to_string(), false)]
        );
    }
}
