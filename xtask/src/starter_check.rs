//! `cargo xtask starter-check`: what CI proves about the student starter. It is generated twice
//! and must be byte-identical; it builds with `--locked` and passes rustfmt and clippy; every
//! program runs headless through a script of clicks and keys without a panic and says what is not
//! written yet; each lab's acceptance tests all pass on the solution and fail on the starter, with
//! at least one failing test for every required task; and the template's own tests pass there.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::course::{Lab, LABS};
use crate::teacher::{cargo_in, checked, Scratch};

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

    let solution_target = crate::cargo::target_dir(root);
    // What the Classroom steps build on the solution (each lab's tests with `-p LAB`, whose
    // dependencies' features differ from the workspace's), built before the starter's target is
    // laid out, so the starter links those dependencies too instead of compiling them again.
    for lab in LABS.iter().filter(|l| !l.tasks.is_empty()) {
        checked(
            {
                let mut c = cargo_in(root, &solution_target);
                c.args(["test", "--no-run", "--locked", "-p", lab.name]);
                c
            },
            &format!("cargo test --no-run -p {} (solution)", lab.name),
        )?;
    }
    let target = solution_target.join("starter");
    starter_target(root, &solution_target, &target)?;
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

    // The GitHub Classroom workflow the starter got, step by step, on both workspaces, run as
    // Classroom's command grader runs it (a shell, a bare environment): a step passes by its exit
    // code and earns its max-score.
    let workflow_path = a.join(crate::classroom::PATH);
    let workflow = std::fs::read_to_string(&workflow_path)
        .with_context(|| format!("reading {}", workflow_path.display()))?;
    let steps = crate::classroom::read(&workflow);
    println!("\n| lab | Classroom steps | points on the solution | on the starter | required tasks failing on the starter | seconds of its steps on the solution |");
    println!("|---|---:|---:|---:|---:|---:|");
    // What a push costs in runner minutes is mostly these steps (the README's Classroom section).
    let mut all_seconds = 0.0;
    let mut problems = Vec::new();
    for lab in LABS.iter().filter(|l| !l.tasks.is_empty()) {
        let prefix = format!("cargo xtask check {} ", lab.name);
        let lab_steps: Vec<&crate::classroom::Step> = steps
            .iter()
            .filter(|s| s.command.starts_with(&prefix))
            .collect();
        if lab_steps.len() != lab.tasks.len() {
            problems.push(format!(
                "{}: the workflow has {} steps for {} tasks",
                lab.name,
                lab_steps.len(),
                lab.tasks.len()
            ));
        }
        let mut points = [0u32; 2];
        let mut required_failing = 0;
        let mut seconds = 0.0;
        for (i, step) in lab_steps.iter().enumerate() {
            // The two workspaces build into targets of their own, so a step runs in both at
            // once (cargo's own work in a step is mostly on one core).
            let (solved, took, on_starter) = std::thread::scope(|s| {
                let on_starter = s.spawn(|| classroom_step(&a, &target, &step.command));
                let started = std::time::Instant::now();
                let solved = classroom_step(root, &solution_target, &step.command);
                (solved, started.elapsed(), on_starter.join())
            });
            let on_starter = on_starter
                .map_err(|_| anyhow::anyhow!("the starter's `{}` panicked", step.command))?;
            seconds += took.as_secs_f64();
            for (w, passed) in [solved?, on_starter?].into_iter().enumerate() {
                if passed {
                    points[w] += step.max_score;
                }
                let required = lab.tasks.get(i).is_some_and(|t| t.tenths.is_none());
                if w == 1 && required && !passed {
                    required_failing += 1;
                }
                problems.extend(step_problem(lab, i, w == 1, passed));
            }
        }
        println!(
            "| {} | {} | {} | {} | {required_failing} | {seconds:.0} |",
            lab.name,
            lab_steps.len(),
            points[0],
            points[1]
        );
        all_seconds += seconds;
        // A test may only be missing from the starter because it sits inside a solution region
        // (a check of the solution's own helper); every starter test is one of the solution's.
        let solved = test_names(root, &solution_target, lab)?;
        if let Some(stray) = test_names(&a, &target, lab)?
            .into_iter()
            .find(|n| !solved.contains(n))
        {
            problems.push(format!(
                "{}: the starter has a test the solution lacks: {stray}",
                lab.name
            ));
        }
    }
    if !problems.is_empty() {
        bail!(
            "the starter's Classroom steps do not grade as the course does:\n{}",
            problems.join("\n")
        );
    }
    println!("\nstarter-check: every Classroom step passes on the solution, and on the starter none does; all steps on the solution: {all_seconds:.0} s");
    // The student's own check, whole, on one lab: all passes on the solution; on the starter it
    // fails and says where each TODO of a required task is.
    let lab1 = "vjezba1";
    let solved = cargo_in(root, &solution_target)
        .args(["xtask", "check", lab1])
        .output()
        .context("running cargo xtask check on the solution")?;
    let starter = cargo_in(&a, &target)
        .args(["xtask", "check", lab1])
        .output()
        .context("running cargo xtask check on the starter")?;
    let said = String::from_utf8_lossy(&starter.stdout);
    if !solved.status.success()
        || starter.status.success()
        || !said.contains(&format!("write it at crates/{lab1}/src/line.rs:"))
    {
        bail!(
            "cargo xtask check {lab1}: on the solution {}, on the starter {} and it says:\n{said}",
            solved.status,
            starter.status
        );
    }
    println!("starter-check: cargo xtask check {lab1} passes on the solution and names the TODOs on the starter");
    round_trip(root, &[(root, &solution_target), (&a, &target)], lab1)?;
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
    // Made anew by every run, and as large as a second workspace's build (11 GB here): kept only
    // when a check failed, to look into.
    std::fs::remove_dir_all(&target).with_context(|| format!("removing {}", target.display()))?;
    Ok(())
}

/// Makes `target` anew for the starter: a target directory of its own, because cargo names a
/// workspace member's artifacts by its path relative to the workspace, so the starter's and the
/// solution's crates would share artifacts and an older solution file could be taken as built by
/// the starter's newer ones. Its dependencies' units (the registry's crates, which the two
/// workspaces have alike) are links to the solution's target, which cargo finds fresh by their
/// hashes (package, version, features, profile, compiler): only the workspace's own crates are
/// built again, always from nothing.
fn starter_target(root: &Path, solution_target: &Path, target: &Path) -> Result<()> {
    if target.exists() {
        std::fs::remove_dir_all(target)
            .with_context(|| format!("removing {}", target.display()))?;
    }
    let members = crate::teacher::members(root)?;
    let own = crate::grade::target::Own::members(solution_target, &members)?;
    if cfg!(unix) {
        crate::grade::target::lay_out(solution_target, solution_target, &own, target)
    } else {
        std::fs::create_dir_all(target).with_context(|| format!("creating {}", target.display()))
    }
}

/// The student's loop end to end on each workspace of `workspaces` (a folder and the target it
/// builds into): `cargo xtask handin LAB`'s zip, graded by `cargo xtask grade`, gets the row that
/// `cargo xtask check LAB --json` gives the same workspace.
fn round_trip(root: &Path, workspaces: &[(&Path, &PathBuf)], lab: &str) -> Result<()> {
    let scratch = Scratch::new("irg-round-trip")?;
    let mut zips = Vec::new();
    let mut expected = Vec::new();
    for (n, (dir, target)) in workspaces.iter().enumerate() {
        let name = format!("round-trip-{n}");
        checked(
            {
                let mut c = cargo_in(dir, target);
                c.args(["xtask", "handin", lab, "--name", &name]);
                c
            },
            &format!("cargo xtask handin {lab} in {}", dir.display()),
        )?;
        let made = dir.join("handin").join(format!("{name}-{lab}.zip"));
        let zip = scratch
            .path()
            .join(made.file_name().context("a zip's name")?);
        std::fs::rename(&made, &zip).with_context(|| format!("moving {}", made.display()))?;
        // The folder handin made, if the zip was all it held.
        let _ = std::fs::remove_dir(dir.join("handin"));
        let json = cargo_in(dir, target)
            .args(["xtask", "check", lab, "--json"])
            .output()
            .context("running cargo xtask check --json")?;
        let json: serde_json::Value = serde_json::from_slice(&json.stdout)
            .context("cargo xtask check --json printed no JSON")?;
        expected.push((format!("{name}-{lab}"), row_of_check(&json)?));
        zips.push(zip);
    }
    let lab_entry = crate::course::lab(lab).map_err(anyhow::Error::msg)?;
    let out = scratch.path().join("graded");
    crate::grade::run(
        root,
        &crate::grade::Args {
            lab: lab_entry,
            out: Some(out.clone()),
            jobs: 1,
            build_limit: 300,
            test_limit: 60,
            tests_limit: 600,
            no_sandbox: false,
            submissions: zips,
        },
    )?;
    let csv = std::fs::read_to_string(out.join("grades.csv")).context("reading grades.csv")?;
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let mut rows = BTreeMap::new();
    for record in reader.records() {
        let record = record?;
        let cells: Vec<&str> = record.iter().collect();
        if let Some((id, rest)) = cells.split_first() {
            // The row without its last column, the lines to read (the check has none).
            let scored = &rest[..rest.len().saturating_sub(1)];
            rows.insert(id.to_string(), scored.join(","));
        }
    }
    for (id, want) in &expected {
        let got = rows.get(id).map_or("no row", String::as_str);
        if got != want {
            bail!("{id}: graded {got}, but cargo xtask check gives {want}");
        }
        println!("starter-check: handin, then grade: {id} is {got}, as cargo xtask check has it");
    }
    Ok(())
}

/// The grader's CSV row (after the student, without the lines to read) that `check --json`'s
/// result amounts to.
fn row_of_check(json: &serde_json::Value) -> Result<String> {
    let field =
        |v: &serde_json::Value, key: &str| v.get(key).cloned().context(format!("no `{key}`"));
    let yes_no = |b: bool| if b { "yes" } else { "no" }.to_string();
    let mut row = vec![yes_no(field(json, "built")?.as_bool().unwrap_or(false))];
    let tasks = field(json, "tasks")?;
    let mut all_required = true;
    for task in tasks.as_array().context("`tasks` is no list")? {
        let passed = field(task, "passed")?.as_bool().unwrap_or(false);
        if field(task, "required")?.as_bool().unwrap_or(false) {
            all_required &= passed;
            row.push(u8::from(passed).to_string());
        } else if passed {
            row.push(field(task, "points")?.as_str().unwrap_or("").to_string());
        } else {
            row.push(crate::course::points(0));
        }
    }
    row.push(yes_no(all_required));
    row.push(field(json, "extras")?.as_str().unwrap_or("").to_string());
    Ok(row.join(","))
}

/// Runs a Classroom step's `command` in the workspace `dir` (building into `target`) as the
/// command grader does: through a shell, with only PATH and HOME of the environment (and where
/// rustup and cargo keep their files); whether it passed.
fn classroom_step(dir: &Path, target: &Path, command: &str) -> Result<bool> {
    let mut shell = Command::new("sh");
    shell.args(["-c", command]).current_dir(dir).env_clear();
    for key in [
        "PATH",
        "HOME",
        "CARGO_HOME",
        "RUSTUP_HOME",
        "RUSTUP_TOOLCHAIN",
        // The workflow sets it to 0 as CI does; kept as this run has it, so the steps find the
        // builds of the steps before them fresh.
        "CARGO_INCREMENTAL",
    ] {
        if let Some(value) = std::env::var_os(key) {
            shell.env(key, value);
        }
    }
    shell.env("CARGO_TARGET_DIR", target);
    let output = shell
        .output()
        .with_context(|| format!("running `{command}` in {}", dir.display()))?;
    Ok(output.status.success())
}

/// The tests of `lab`'s test binaries in the workspace `dir`.
fn test_names(dir: &Path, target: &Path, lab: &Lab) -> Result<Vec<String>> {
    let output = cargo_in(dir, target)
        .args([
            "test", "--locked", "-p", lab.name, "--", "--list", "--format", "terse",
        ])
        .output()
        .with_context(|| format!("listing the tests of {}", lab.name))?;
    Ok(String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|l| l.strip_suffix(": test"))
        .map(str::to_string)
        .collect())
}

/// What is wrong with a Classroom step of `lab`'s task `index` that `passed` (or not) on the
/// solution or on the starter: a step that fails on the solution, and one that passes on the
/// starter (a required task handed out as done, or an extra's points for nothing).
fn step_problem(lab: &Lab, index: usize, on_starter: bool, passed: bool) -> Option<String> {
    let task = lab.tasks.get(index)?;
    let tag = crate::course::tag(lab, index);
    match (on_starter, passed) {
        (false, false) => Some(format!("{} {tag} fails on the solution", lab.name)),
        (true, true) if task.tenths.is_none() => Some(format!(
            "{} {tag} passes on the starter: the required task \"{}\" is handed out as done",
            lab.name, task.what
        )),
        (true, true) => Some(format!(
            "{} {tag} passes on the starter: the points of \"{}\" for nothing",
            lab.name, task.what
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::course::Task;

    #[test]
    fn a_step_passes_on_the_solution_and_none_on_the_starter() {
        let lab = Lab {
            name: "vjezba1",
            chapter: "",
            asks: "",
            tasks: &[
                Task {
                    what: "lines",
                    tenths: None,
                    tests: &["lines_are_blue"],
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
        assert_eq!(step_problem(&lab, 0, false, true), None);
        assert_eq!(step_problem(&lab, 0, true, false), None);
        assert!(step_problem(&lab, 0, false, false)
            .is_some_and(|p| p.contains("R1 fails on the solution")));
        assert!(step_problem(&lab, 0, true, true).is_some_and(|p| p.contains("handed out as done")));
        assert!(step_problem(&lab, 1, true, true)
            .is_some_and(|p| p.contains("E1 passes on the starter")));
    }
}
