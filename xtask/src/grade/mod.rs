//! `cargo xtask grade --lab LAB SUBMISSION... [--out DIR] [--jobs N]`: grades a class's hand-ins
//! of one lab with the course's own acceptance tests and scenarios, and writes a report per
//! student, `grades.csv` and an HTML index.
//!
//! Each submission is built in a grading workspace made from the starter (only the graded lab
//! stripped, every other lab solved): the student's `src/` and `shaders/<lab>/` go in, the
//! course's `Cargo.toml` and tests stay. The reference solution is graded first in the same way;
//! its pictures are what the students' are compared with, and if it does not pass its own tests
//! the grades are not trustworthy and the run fails (after writing everything).

pub mod check;
mod limited;
mod report;
mod submission;

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};

use crate::cargo::{cargo_in, last_lines, target_dir};
use crate::course::{Lab, Scenario, Task};
use crate::files::{copy_dir, Scratch};
use crate::scenario;
use submission::Found;

/// The reference's folder in the output; a student of that name is refused.
const REFERENCE: &str = "_reference";
/// The grader's own builds (the first of each job compiles every dependency) get this long.
const WARM_UP_LIMIT: Duration = Duration::from_secs(3600);

/// Time limits of one submission; a scenario's run gets the limit of a test.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub build: Duration,
    pub test: Duration,
    /// All of a submission's tests together; what is left after it is not run.
    pub tests_total: Duration,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            build: Duration::from_secs(300),
            test: Duration::from_secs(60),
            tests_total: Duration::from_secs(600),
        }
    }
}

/// Arguments of `cargo xtask grade`.
#[derive(clap::Args)]
pub struct Args {
    /// The lab the hand-ins are of, e.g. vjezba1.
    #[arg(long, value_parser = crate::course::lab)]
    lab: &'static Lab,
    /// Where the reports go (default: target/grades/<lab>/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// How many hand-ins are graded at a time.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    jobs: u16,
    /// Seconds a hand-in's build may take.
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(1..))]
    build_limit: u64,
    /// Seconds each test (and each scenario's run) may take.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u64).range(1..))]
    test_limit: u64,
    /// Seconds all of a hand-in's tests may take together.
    #[arg(long, default_value_t = 600, value_parser = clap::value_parser!(u64).range(1..))]
    tests_limit: u64,
    /// The hand-ins: folders or .zip files, each named after its student.
    #[arg(required = true)]
    submissions: Vec<PathBuf>,
}

impl Args {
    fn limits(&self) -> Limits {
        Limits {
            build: Duration::from_secs(self.build_limit),
            test: Duration::from_secs(self.test_limit),
            tests_total: Duration::from_secs(self.tests_limit),
        }
    }
}

/// One acceptance test's outcome.
#[derive(Debug, Clone)]
pub struct TestResult {
    /// The test binary: `lib`, or the name of a file in `tests/`.
    pub binary: String,
    pub name: String,
    pub passed: bool,
    pub seconds: f64,
    /// Why it failed: the panic message, the time limit, the signal.
    pub message: String,
}

/// A submission's build.
#[derive(Debug, Clone)]
pub struct Build {
    pub ok: bool,
    pub seconds: f64,
    /// The compiler's errors (or cargo's, or the time limit) when it failed.
    pub errors: String,
}

/// One scenario's picture.
#[derive(Clone)]
pub struct Picture {
    pub scenario: &'static Scenario,
    /// Whether the run wrote its picture (`<scenario>.png` in the student's folder).
    pub rendered: bool,
    /// Why there is no picture, or how it compares with the reference's.
    pub verdict: String,
    pub matches: bool,
}

/// Everything the grader learnt about one submission.
#[derive(Clone)]
pub struct Graded {
    pub id: String,
    /// A submission that could not be graded at all (unreadable, no crate): one line.
    pub refused: Option<String>,
    pub notes: Vec<String>,
    pub build: Option<Build>,
    pub tests: Vec<TestResult>,
    pub pictures: Vec<Picture>,
    pub seconds: f64,
}

impl Graded {
    fn new(id: &str) -> Graded {
        Graded {
            id: id.to_string(),
            refused: None,
            notes: Vec::new(),
            build: None,
            tests: Vec::new(),
            pictures: Vec::new(),
            seconds: 0.0,
        }
    }

    fn refused(id: &str, why: &str) -> Graded {
        Graded {
            refused: Some(why.to_string()),
            ..Graded::new(id)
        }
    }

    pub fn built(&self) -> bool {
        self.build.as_ref().is_some_and(|b| b.ok)
    }
}

/// How one task of the points table came out.
#[derive(Clone)]
pub struct TaskScore {
    pub task: &'static Task,
    pub passed: bool,
    /// Points earned, in tenths (extras only).
    pub tenths: u32,
    /// Each of its tests that did not pass, with why.
    pub failing: Vec<(String, String)>,
}

/// A submission's points.
#[derive(Clone)]
pub struct Score {
    pub tasks: Vec<TaskScore>,
    pub required_passed: usize,
    pub required: usize,
    /// The extras' points, in tenths, after the lab's cap.
    pub tenths: u32,
}

impl Score {
    /// Every required task passed: the lab is passed.
    pub fn passed(&self) -> bool {
        self.required_passed == self.required
    }
}

/// Points by the course table: a required task passes when all its tests pass; an extra's
/// points count when all its tests pass; the extras together are capped where the manual caps
/// them. A test that did not run (no build, not found) does not pass.
pub fn score(lab: &'static Lab, graded: &Graded) -> Score {
    let mut tasks = Vec::new();
    for task in lab.tasks {
        let mut failing = Vec::new();
        for &name in task.tests {
            let runs: Vec<&TestResult> = graded.tests.iter().filter(|t| t.name == name).collect();
            if runs.is_empty() {
                let why = if graded.built() {
                    "not among the built tests"
                } else {
                    "not built"
                };
                failing.push((name.to_string(), why.to_string()));
            }
            for run in runs.into_iter().filter(|t| !t.passed) {
                failing.push((name.to_string(), run.message.clone()));
            }
        }
        let passed = failing.is_empty();
        tasks.push(TaskScore {
            task,
            passed,
            tenths: if passed { task.tenths.unwrap_or(0) } else { 0 },
            failing,
        });
    }
    let required = lab.tasks.iter().filter(|t| t.tenths.is_none()).count();
    let required_passed = tasks
        .iter()
        .filter(|t| t.task.tenths.is_none() && t.passed)
        .count();
    let sum: u32 = tasks.iter().map(|t| t.tenths).sum();
    let tenths = lab.extras_max_tenths.map_or(sum, |cap| sum.min(cap));
    Score {
        tasks,
        required_passed,
        required,
        tenths,
    }
}

/// A submission to grade: where it is, or why it cannot be.
struct Entry {
    id: String,
    found: Result<Found, String>,
}

/// Unpacks and finds every submission; a broken one becomes a refusal, never an error.
fn entries(lab: &Lab, paths: &[PathBuf], unpacked: &Path) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    for path in paths {
        let Some(id) = submission::student_id(path) else {
            // The id names a folder of the report: never a path.
            out.push(Entry {
                id: format!("unnamed-{}", out.len() + 1),
                found: Err(format!(
                    "cannot take a student id from the name of {}",
                    path.display()
                )),
            });
            continue;
        };
        let found = if id == REFERENCE {
            Err(format!(
                "`{REFERENCE}` is the reference's folder in the report"
            ))
        } else if out.iter().any(|e| e.id == id) {
            Err(format!("a second submission named `{id}`"))
        } else if path.is_dir() {
            submission::find(path, lab.name).map_err(|e| format!("{e:#}"))
        } else if path.extension().is_some_and(|e| e == "zip") {
            let into = unpacked.join(format!("{}", out.len()));
            submission::unzip(path, &into)
                .and_then(|()| submission::find(&into, lab.name))
                .map_err(|e| format!("{e:#}"))
        } else if path.exists() {
            Err("neither a folder nor a .zip".into())
        } else {
            Err(format!("{} does not exist", path.display()))
        };
        out.push(Entry { id, found });
    }
    out
}

/// One job's grading workspace and target directory.
struct Job<'a> {
    lab: &'static Lab,
    course: &'a Path,
    work: PathBuf,
    target: PathBuf,
    out: &'a Path,
    limits: Limits,
}

/// What a build made: the test executables (with their binary's label) and the program.
#[derive(Default)]
struct Made {
    tests: Vec<(String, PathBuf)>,
    program: Option<PathBuf>,
}

impl Job<'_> {
    fn cargo(&self) -> Command {
        let mut c = cargo_in(&self.work, &self.target);
        // The teacher's own flags (`-D warnings`, say) would fail a hand-in that only warns.
        c.env_remove("RUSTFLAGS");
        c
    }

    /// Builds the lab's program and every test binary; a target that does not compile leaves
    /// the others built (`--keep-going`), so one broken test file costs only its tests.
    fn build(&self, limit: Duration) -> (Build, Made) {
        let mut command = self.cargo();
        command.args([
            "build",
            "--locked",
            "--keep-going",
            "--message-format",
            "json",
            "--bins",
            "--tests",
            "-p",
            self.lab.name,
        ]);
        let ran = match limited::run(command, limit) {
            Ok(ran) => ran,
            Err(e) => {
                let build = Build {
                    ok: false,
                    seconds: 0.0,
                    errors: format!("cannot run cargo: {e}"),
                };
                return (build, Made::default());
            }
        };
        let manifest = self
            .work
            .join("crates")
            .join(self.lab.name)
            .join("Cargo.toml");
        let (made, errors) = read_cargo_messages(&ran.stdout.text(), &manifest);
        let ok = ran.success();
        let errors = if ok {
            String::new()
        } else if ran.status.is_none() {
            format!("the build was {}\n", ran.ending(limit))
        } else if errors.is_empty() {
            ran.stderr.text()
        } else {
            errors
        };
        let build = Build {
            ok,
            seconds: ran.seconds,
            errors,
        };
        (build, made)
    }

    /// Grades one submission; its build gets `build_limit`.
    fn grade(&self, id: &str, found: &Found, build_limit: Duration) -> Graded {
        let start = Instant::now();
        let folder = self.out.join(id);
        let mut graded = Graded::new(id);
        if let Err(e) = std::fs::create_dir_all(&folder) {
            graded.refused = Some(format!("cannot create {}: {e}", folder.display()));
            return graded;
        }
        match submission::install(found, self.course, &self.work, self.lab.name) {
            Ok(installed) => {
                for file in installed.missing {
                    graded
                        .notes
                        .push(format!("missing: {file} (the starter has it)"));
                }
                if !installed.tests_replaced.is_empty() {
                    graded.notes.push(format!(
                        "the test modules of {} are the course's",
                        installed.tests_replaced.join(", ")
                    ));
                }
                if installed.own_shaders {
                    graded
                        .notes
                        .push(format!("own shaders: shaders/{}/", self.lab.name));
                }
            }
            Err(e) => {
                graded.refused = Some(format!("cannot put the submission in place: {e:#}"));
                return graded;
            }
        }
        let (build, made) = self.build(build_limit);
        graded.build = Some(build);
        graded.tests = self.run_tests(&made);
        graded.pictures = self.render(&made, &folder);
        graded.seconds = start.elapsed().as_secs_f64();
        graded
    }

    fn run_tests(&self, made: &Made) -> Vec<TestResult> {
        let crate_dir = self.work.join("crates").join(self.lab.name);
        let test_command = |exe: &Path| {
            let mut c = Command::new(exe);
            // What `cargo test` gives a test binary: the package as working directory.
            c.current_dir(&crate_dir)
                .env("CARGO_MANIFEST_DIR", &crate_dir)
                .env("IRG_ASSETS", &self.work)
                .env("RUST_BACKTRACE", "0");
            c
        };
        let mut results = Vec::new();
        let mut spent = Duration::ZERO;
        for (binary, exe) in &made.tests {
            let mut list = test_command(exe);
            list.args(["--list", "--format", "terse"]);
            let names: Vec<String> = match limited::run(list, self.limits.test) {
                Ok(ran) if ran.success() => ran
                    .stdout
                    .text()
                    .lines()
                    .filter_map(|l| l.strip_suffix(": test"))
                    .map(str::to_string)
                    .collect(),
                _ => Vec::new(),
            };
            for name in names {
                let mut result = TestResult {
                    binary: binary.clone(),
                    name: name.clone(),
                    passed: false,
                    seconds: 0.0,
                    message: String::new(),
                };
                if spent >= self.limits.tests_total {
                    result.message = format!(
                        "not run: the submission's tests had used their {} s",
                        self.limits.tests_total.as_secs()
                    );
                    results.push(result);
                    continue;
                }
                let mut one = test_command(exe);
                one.args([name.as_str(), "--exact", "--test-threads", "1"]);
                match limited::run(one, self.limits.test) {
                    // An `#[ignore]`d test (a window test) is not an acceptance test.
                    Ok(ran) if ran.success() && ran.stdout.text().contains(" ... ignored") => {
                        continue;
                    }
                    Ok(ran) => {
                        spent += Duration::from_secs_f64(ran.seconds);
                        result.seconds = ran.seconds;
                        result.passed = ran.success();
                        if !result.passed {
                            result.message = failure_message(&name, &ran, self.limits.test);
                        }
                    }
                    Err(e) => result.message = format!("cannot run the test: {e}"),
                }
                results.push(result);
            }
        }
        results
    }

    fn render(&self, made: &Made, folder: &Path) -> Vec<Picture> {
        self.lab
            .scenarios
            .iter()
            .map(|scenario| {
                let png = folder.join(format!("{}.png", scenario.name));
                let _ = std::fs::remove_file(&png);
                let mut picture = Picture {
                    scenario,
                    rendered: false,
                    verdict: String::new(),
                    matches: false,
                };
                let Some(program) = &made.program else {
                    picture.verdict = "not rendered: the program did not build".into();
                    return picture;
                };
                let command = scenario::command(program, &self.work, scenario, &png);
                match limited::run(command, self.limits.test) {
                    Ok(ran) if ran.success() && png.is_file() => picture.rendered = true,
                    Ok(ran) => {
                        picture.verdict = format!(
                            "not rendered: the program ended with {}\n{}",
                            ran.ending(self.limits.test),
                            last_lines(&ran.stderr.text(), 12)
                        );
                    }
                    Err(e) => picture.verdict = format!("not rendered: cannot run it: {e}"),
                }
                picture
            })
            .collect()
    }
}

/// The artifacts of the lab's package in cargo's JSON messages, and the compiler's errors as it
/// renders them for a terminal.
fn read_cargo_messages(json: &str, manifest: &Path) -> (Made, String) {
    let mut made = Made::default();
    let mut errors = String::new();
    let ours = |m: &serde_json::Value| {
        m["manifest_path"]
            .as_str()
            .is_some_and(|p| Path::new(p) == manifest)
    };
    for line in json.lines() {
        let Ok(message) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        match message["reason"].as_str() {
            Some("compiler-artifact") if ours(&message) => {
                let Some(exe) = message["executable"].as_str() else {
                    continue;
                };
                let kind = message["target"]["kind"][0].as_str().unwrap_or("");
                let name = message["target"]["name"].as_str().unwrap_or("");
                if message["profile"]["test"].as_bool() == Some(true) {
                    let label = match kind {
                        "lib" => "lib".to_string(),
                        "bin" => format!("bin {name}"),
                        _ => format!("tests/{name}.rs"),
                    };
                    made.tests.push((label, PathBuf::from(exe)));
                } else if kind == "bin" {
                    made.program = Some(PathBuf::from(exe));
                }
            }
            Some("compiler-message") if message["message"]["level"] == "error" => {
                if let Some(rendered) = message["message"]["rendered"].as_str() {
                    errors.push_str(rendered);
                }
            }
            _ => {}
        }
    }
    (made, errors)
}

/// Why a test failed, from libtest's report of one test: the panic message it captured, or how
/// the process ended when it did not get to report.
fn failure_message(name: &str, ran: &limited::Ran, limit: Duration) -> String {
    if ran.status.is_none() {
        return format!("{} (an endless loop?)", ran.ending(limit));
    }
    let stdout = ran.stdout.text();
    let header = format!("---- {name} stdout ----");
    if let Some(start) = stdout.find(&header) {
        let rest = &stdout[start + header.len()..];
        let end = rest.find("\nfailures:").unwrap_or(rest.len());
        return rest[..end].trim().to_string();
    }
    format!(
        "the test process {}\n{}",
        ran.ending(limit),
        last_lines(&ran.stderr.text(), 12)
    )
}

fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Grades submissions from the shared queue until it is empty; a refused one is a row too.
fn run_queue(
    job: &Job,
    queue: &Mutex<VecDeque<usize>>,
    results: &Mutex<Vec<Option<Graded>>>,
    entries: &[Entry],
) {
    while let Some(i) = {
        let next = lock(queue).pop_front();
        next
    } {
        let entry = &entries[i];
        let graded = match &entry.found {
            Ok(found) => job.grade(&entry.id, found, job.limits.build),
            Err(why) => Graded::refused(&entry.id, why),
        };
        println!(
            "grade: [{}/{}] {}",
            i + 1,
            entries.len(),
            one_line(job.lab, &graded)
        );
        lock(results)[i] = Some(graded);
    }
}

/// A submission's result in one line, for the terminal.
fn one_line(lab: &'static Lab, graded: &Graded) -> String {
    if let Some(why) = &graded.refused {
        return format!("{}: not graded: {why}", graded.id);
    }
    let s = score(lab, graded);
    let passed = graded.tests.iter().filter(|t| t.passed).count();
    format!(
        "{}: build {}, {passed}/{} tests, required {}/{}, extras {}, {:.1} s",
        graded.id,
        if graded.built() { "ok" } else { "FAILED" },
        graded.tests.len(),
        s.required_passed,
        s.required,
        crate::course::points(s.tenths),
        graded.seconds
    )
}

fn print_summary(
    lab: &'static Lab,
    reference: &Graded,
    graded: &[Graded],
    total: f64,
    jobs: usize,
    out: &Path,
) {
    println!(
        "\ngrade: {} submissions of {} in {total:.1} s with {jobs} job(s)",
        graded.len(),
        lab.name
    );
    // Graded first: its time includes building whatever the target directory lacked.
    println!("grade: the reference (first): {}", one_line(lab, reference));
    let timed: Vec<f64> = graded
        .iter()
        .filter(|g| g.refused.is_none())
        .map(|g| g.seconds)
        .collect();
    if !timed.is_empty() {
        let mean = timed.iter().sum::<f64>() / timed.len() as f64;
        let max = timed.iter().cloned().fold(0.0, f64::max);
        println!("grade: per further submission: mean {mean:.1} s, slowest {max:.1} s");
    }
    if let Some(slowest) = reference
        .tests
        .iter()
        .max_by(|a, b| a.seconds.total_cmp(&b.seconds))
    {
        println!(
            "grade: the reference's slowest test: {} ({:.1} s; the limit per test must be well \
             above it)",
            slowest.name, slowest.seconds
        );
    }
    println!("grade: report: {}", out.join("index.html").display());
}

/// Empties `out` for a new report; refuses a folder that holds anything but an earlier report.
fn prepare_out(out: &Path) -> Result<()> {
    if out.exists() {
        let empty = std::fs::read_dir(out)
            .with_context(|| format!("reading {}", out.display()))?
            .next()
            .is_none();
        if !empty && !out.join("grades.csv").is_file() {
            bail!(
                "{} is neither empty nor an earlier grading report (no grades.csv): choose \
                 another --out",
                out.display()
            );
        }
        std::fs::remove_dir_all(out).with_context(|| format!("clearing {}", out.display()))?;
    }
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))
}

pub fn run(root: &Path, options: &Args) -> Result<()> {
    let lab = options.lab;
    let limits = options.limits();
    let target_root = target_dir(root).join("grade");
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| target_dir(root).join("grades").join(lab.name));
    prepare_out(&out)?;
    let scratch = Scratch::new("irg-grade")?;
    let course = scratch.0.join("course");
    crate::starter::generate(root, &course, &[lab])
        .context("making the grading workspace from the starter")?;
    let entries = entries(lab, &options.submissions, &scratch.0.join("unpacked"));
    let reference = Found {
        krate: root.join("crates").join(lab.name),
        shaders: Some(root.join("shaders").join(lab.name)).filter(|p| p.is_dir()),
    };

    let start = Instant::now();
    let queue = Mutex::new((0..entries.len()).collect::<VecDeque<usize>>());
    let results: Mutex<Vec<Option<Graded>>> = Mutex::new(vec![None; entries.len()]);
    let reference_result: Mutex<Option<Graded>> = Mutex::new(None);
    let jobs = usize::from(options.jobs).min(entries.len()).max(1);
    std::thread::scope(|s| -> Result<()> {
        let mut handles = Vec::new();
        for j in 0..jobs {
            let work = scratch.0.join(format!("job{j}"));
            copy_dir(&course, &work)?;
            let job = Job {
                lab,
                course: &course,
                work,
                target: target_root.join(format!("job{j}")),
                out: &out,
                limits,
            };
            let (queue, results, reference_result, entries) =
                (&queue, &results, &reference_result, &entries);
            let reference = &reference;
            handles.push(s.spawn(move || {
                // The first job grades the reference; the others only build it, so that their
                // first student does not pay for compiling every dependency under the limit.
                if j == 0 {
                    let graded = job.grade(REFERENCE, reference, WARM_UP_LIMIT);
                    println!("grade: the reference solution took {:.1} s", graded.seconds);
                    *lock(reference_result) = Some(graded);
                } else if submission::install(reference, job.course, &job.work, lab.name).is_ok() {
                    job.build(WARM_UP_LIMIT);
                }
                run_queue(&job, queue, results, entries);
            }));
        }
        for h in handles {
            if h.join().is_err() {
                bail!("a grading job panicked");
            }
        }
        Ok(())
    })?;
    let total = start.elapsed().as_secs_f64();

    let reference = lock(&reference_result)
        .take()
        .context("the reference solution was not graded")?;
    let graded: Vec<Graded> = lock(&results).drain(..).flatten().collect();
    report::write(lab, &out, &reference, &graded)?;
    print_summary(lab, &reference, &graded, total, jobs, &out);
    let reference_score = score(lab, &reference);
    let reference_failing: Vec<&TestResult> =
        reference.tests.iter().filter(|t| !t.passed).collect();
    if !reference.built() || !reference_failing.is_empty() || !reference_score.passed() {
        bail!(
            "the reference solution does not pass its own tests here ({} failing{}): the grades \
             in {} are not trustworthy; `cargo xtask doctor` tells what this machine lacks",
            reference_failing.len(),
            reference_failing
                .first()
                .map(|t| format!(", e.g. {}", t.name))
                .unwrap_or_default(),
            out.display()
        );
    }
    Ok(())
}
