//! `cargo xtask grade --lab LAB SUBMISSION... [--out DIR] [--jobs N] [--no-sandbox]`: grades a
//! class's hand-ins of one lab with the course's own acceptance tests and scenarios, and writes a
//! report per student, `grades.csv` and an HTML index.
//!
//! A hand-in is written by someone who may want points for nothing, so:
//!
//! - every step that runs its code (the build, each test, each scenario) runs in a sandbox
//!   ([`sandbox`]) and starts from the same read-only course: the grading workspace (the starter
//!   with the graded lab stripped and every lab it builds on solved) and the course's dependencies,
//!   built once into a base no hand-in can write ([`target`]);
//! - the course's tests are the course's: the lab's `Cargo.toml`, `tests/`, every test module at
//!   the end of a source file and every source file without a task come from the course, and
//!   their standard macros are called by full path ([`instrument`], [`submission`]);
//! - a test passes when its process proves, on a channel the hand-in's safe code cannot reach,
//!   that the course's test body ran to its end ([`verdict`]); the exit code and the output alone
//!   prove nothing;
//! - what cannot be prevented is listed for the teacher to read ([`scan`]).
//!
//! The reference solution is graded first, the same way: its pictures are what the students' are
//! compared with, its tests say which tests count and where their records come from, and if it
//! does not pass its own tests the grades are not trustworthy and the run fails (after writing
//! everything).

mod instrument;
mod limited;
mod report;
pub mod sandbox;
mod scan;
mod source;
pub mod submission;
pub mod target;
mod verdict;

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};

use crate::cargo::target_dir;
use crate::course::{Lab, Scenario, LABS};
use crate::files::copy_dir;
use crate::ids;
use crate::scenario;
use crate::score::{self, Outcome, Score, TestOutcome};
use crate::teacher::Scratch;
use instrument::Place;
use sandbox::{inside, Isolation, Kind, Mount, Program, Step};
use scan::Flag;
use submission::Found;
use verdict::{Expected, Verdict};

/// The reference's folder in the output.
const REFERENCE: &str = "_reference";
/// The folder of the students' folders in the output, so no id meets the report's own files.
const STUDENTS: &str = "students";
/// The crate whose build script writes into its own sources (see `Grader::writable_sources`).
const WRITES_ITS_SOURCES: &str = "russimp-sys-";
/// The course's base build (every dependency, once per target directory) gets this long.
const WARM_UP_LIMIT: Duration = Duration::from_secs(3600);

/// Time limits of one submission; a scenario's run gets the limit of a test.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub build: Duration,
    pub test: Duration,
    /// All of a submission's tests together; what is left after it is not run.
    pub tests_total: Duration,
}

/// Arguments of `cargo xtask grade`.
#[derive(clap::Args, Clone)]
pub struct Args {
    /// The lab the hand-ins are of, e.g. vjezba1.
    #[arg(long, value_parser = crate::course::lab)]
    pub lab: &'static Lab,
    /// Where the reports go (default: target/grades/<lab>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// How many hand-ins are graded at a time.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: u16,
    /// Seconds a hand-in's build may take.
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(1..))]
    pub build_limit: u64,
    /// Seconds each test (and each scenario's run) may take.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u64).range(1..))]
    pub test_limit: u64,
    /// Seconds all of a hand-in's tests may take together.
    #[arg(long, default_value_t = 600, value_parser = clap::value_parser!(u64).range(1..))]
    pub tests_limit: u64,
    /// Grade without the sandbox: the hand-ins' code runs as you, with your files (every page of
    /// the report says so). For a machine where bubblewrap cannot run.
    #[arg(long)]
    pub no_sandbox: bool,
    /// The hand-ins: folders or .zip files, each named after its student.
    #[arg(required = true)]
    pub submissions: Vec<PathBuf>,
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
    /// Why it failed: the panic message, the time limit, the missing end.
    pub message: String,
    /// The process claimed a pass it did not earn.
    pub forged: bool,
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
    /// The id as handed in (shown, never used as a path).
    pub id: String,
    /// Its folder in the report, relative to `--out` (`students/<name>`, or `_reference`).
    pub folder: String,
    /// A submission that could not be graded at all (unreadable, no crate): one line.
    pub refused: Option<String>,
    pub notes: Vec<String>,
    /// Lines of the hand-in for the teacher to read.
    pub flags: Vec<Flag>,
    pub build: Option<Build>,
    pub tests: Vec<TestResult>,
    pub pictures: Vec<Picture>,
    pub seconds: f64,
}

impl Graded {
    fn new(id: &str, folder: &str) -> Graded {
        Graded {
            id: id.to_string(),
            folder: folder.to_string(),
            refused: None,
            notes: Vec::new(),
            flags: Vec::new(),
            build: None,
            tests: Vec::new(),
            pictures: Vec::new(),
            seconds: 0.0,
        }
    }

    pub fn built(&self) -> bool {
        self.build.as_ref().is_some_and(|b| b.ok)
    }

    /// The tests' outcomes for the scoring core.
    pub fn outcomes(&self) -> Vec<TestOutcome> {
        self.tests
            .iter()
            .map(|t| TestOutcome {
                binary: t.binary.clone(),
                name: t.name.clone(),
                outcome: if t.passed {
                    Outcome::Passed
                } else {
                    Outcome::Failed(t.message.clone())
                },
            })
            .collect()
    }
}

/// Which tests count and where their records come from, as the reference's run showed.
#[derive(Debug, Default, Clone)]
pub struct Expectations {
    /// By test binary and name: the file and places of the reference's records.
    tests: BTreeMap<(String, String), Expected>,
}

impl Expectations {
    fn binary_of(&self, name: &str) -> Option<String> {
        self.tests
            .keys()
            .find(|(_, n)| n == name)
            .map(|(b, _)| b.clone())
    }
}

/// A submission's points by the course table: the binary of each test is the reference's.
pub fn score(lab: &'static Lab, graded: &Graded, expectations: &Expectations) -> Score {
    let built = if graded.built() {
        score::Built::Yes
    } else {
        score::Built::No
    };
    score::score(lab, &graded.outcomes(), built, |name| {
        expectations.binary_of(name)
    })
}

/// A submission to grade: where its copy is, or why it cannot be.
struct Entry {
    id: String,
    folder: String,
    found: Result<Found, String>,
}

/// Copies out and finds every submission; a broken one becomes a refusal, never an error.
fn entries(lab: &Lab, paths: &[PathBuf], copies: &Path) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    let mut taken: BTreeMap<String, (String, usize)> = BTreeMap::new();
    for (i, path) in paths.iter().enumerate() {
        let Some(id) = submission::student_id(path) else {
            out.push(Entry {
                id: format!("unnamed-{}", i + 1),
                folder: format!("{STUDENTS}/unnamed-{}", i + 1),
                found: Err(format!(
                    "cannot take a student id from the name of {}",
                    crate::teacher::printable(&path.display().to_string())
                )),
            });
            continue;
        };
        let name = ids::folder(&id);
        let key = crate::teacher::folded(&name);
        let mut folder = format!("{STUDENTS}/{name}");
        let found = if let Some((first, seen)) = taken.get_mut(&key) {
            // Both rows stay, the second under a name of its own.
            *seen += 1;
            folder = format!("{STUDENTS}/{name}-{seen}");
            Err(format!(
                "refused: the id `{}` is `{}`'s folder on Windows and macOS (they differ only in \
                 case, accents or characters a folder name cannot hold)",
                crate::teacher::printable(&id),
                crate::teacher::printable(first)
            ))
        } else {
            taken.insert(key, (id.clone(), 1));
            let into = copies.join(format!("{i}"));
            let copied = if path.is_dir() {
                submission::copy_folder(path, &into)
            } else if path.extension().is_some_and(|e| e == "zip") {
                submission::unzip(path, &into)
            } else if path.exists() {
                Err(anyhow::anyhow!("neither a folder nor a .zip"))
            } else {
                Err(anyhow::anyhow!("{} does not exist", path.display()))
            };
            copied
                .and_then(|()| submission::find(&into, lab.name))
                .map_err(|e| crate::teacher::printable(&format!("{e:#}")))
        };
        out.push(Entry { id, folder, found });
    }
    out
}

/// The labs a graded lab's workspace keeps solved: the lab's dependencies (its tests' too), and
/// theirs. Every other lab is stripped, the graded one included, so a hand-in sees no solution it
/// does not build on.
fn solved_for(root: &Path, lab: &str) -> Result<BTreeSet<String>> {
    let output = crate::cargo::cargo(root)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .output()
        .context("running cargo metadata")?;
    if !output.status.success() {
        bail!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let metadata: serde_json::Value =
        serde_json::from_slice(&output.stdout).context("reading cargo metadata")?;
    let packages = metadata["packages"].as_array().cloned().unwrap_or_default();
    let deps_of = |name: &str, dev: bool| -> Vec<String> {
        packages
            .iter()
            .filter(|p| p["name"] == name)
            .flat_map(|p| p["dependencies"].as_array().cloned().unwrap_or_default())
            .filter(|d| d["path"].is_string() && (dev || d["kind"] != "dev"))
            .filter_map(|d| d["name"].as_str().map(str::to_string))
            .collect()
    };
    let mut solved = BTreeSet::new();
    let mut queue: Vec<String> = deps_of(lab, true);
    while let Some(next) = queue.pop() {
        if solved.insert(next.clone()) {
            queue.extend(deps_of(&next, false));
        }
    }
    solved.remove(lab);
    Ok(solved)
}

/// Instruments every `#[test]` of every lab crate of the grading workspace `course` (the lab 8
/// key tests are a macro of vjezba8c's, expanded in three labs' test files).
fn instrument_course(course: &Path) -> Result<()> {
    for lab in LABS {
        let krate = course.join("crates").join(lab.name);
        for file in submission::files(&krate) {
            if !file.ends_with(".rs") {
                continue;
            }
            let path = krate.join(&file);
            let text = std::fs::read_to_string(&path)
                .with_context(|| format!("reading {}", path.display()))?;
            if !text.contains("#[test]") {
                continue;
            }
            let shown = format!("crates/{}/{file}", lab.name);
            let instrumented = instrument::instrument(&shown, &text)?;
            std::fs::write(&path, instrumented.text)?;
        }
    }
    Ok(())
}

/// What a build made: the test executables (with their binary's label) and the program, as the
/// steps see them.
#[derive(Default)]
struct Made {
    tests: BTreeMap<String, PathBuf>,
    program: Option<PathBuf>,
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
                    made.tests.insert(label, PathBuf::from(exe));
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
        crate::cargo::last_lines(&ran.stderr.text(), 12)
    )
}

/// Everything the hand-ins of one run share: the read-only course and how steps run.
struct Grader<'a> {
    lab: &'static Lab,
    root: &'a Path,
    isolation: Isolation,
    /// The grading workspace, instrumented (read-only to every step).
    course: PathBuf,
    /// The course's prebuilt dependencies.
    base: PathBuf,
    /// The starter's `src/` of the lab, as the course hands it out.
    starter_src: PathBuf,
    own: target::Own,
    /// The base as its build left it: no step may change it.
    base_snapshot: Option<target::Snapshot>,
    out: &'a Path,
    limits: Limits,
    step_limits: sandbox::Limits,
}

/// Where one hand-in's step sees things.
struct Layout {
    /// The workspace, the lab's crate in it, and the target directory, as steps see them.
    work: PathBuf,
    target: PathBuf,
    /// What a step mounts (none without a sandbox).
    mounts: Vec<Mount>,
    /// The target directory on the host.
    target_host: PathBuf,
}

impl Grader<'_> {
    /// The starter's `file` (`src/line.rs`) without its test module: what the course gives every
    /// student, so the scan lists only what the hand-in added.
    fn starter_text(&self, file: &str) -> Option<String> {
        let text =
            std::fs::read_to_string(self.starter_src.join(file.strip_prefix("src/")?)).ok()?;
        let tokens = source::tokens(&text).ok()?;
        Some(match source::test_module(&tokens) {
            Some(module) => format!("{}{}", &text[..module.start], &text[module.end..]),
            None => text,
        })
    }

    fn base_seen(&self) -> PathBuf {
        if self.isolation.is_sandboxed() {
            PathBuf::from(inside::BASE)
        } else {
            self.base.clone()
        }
    }

    /// Builds the course's dependencies into the base, and learns which of its units are the
    /// lab's own (left out of every hand-in's target).
    fn build_base(&mut self, scratch: &Path) -> Result<()> {
        if !self.base.join("debug").exists() {
            // A new base starts as the teacher's build of the registry's crates (the course's
            // own are built here, from the grading workspace): the same crates, sources and
            // compiler, so cargo builds again only what differs.
            let from = target_dir(self.root);
            let members = crate::teacher::members(self.root)?;
            let started = Instant::now();
            let copied = target::seed(&from, &self.base, &target::Own::members(&from, &members)?)?;
            println!(
                "grade: the base starts as {copied} entries of {} ({:.1} s)",
                from.display(),
                started.elapsed().as_secs_f64()
            );
        }
        std::fs::create_dir_all(&self.base)?;
        let (work, target, mounts) = if self.isolation.is_sandboxed() {
            let mut mounts = vec![
                Mount::read_only(&self.course, inside::WORK),
                Mount::writable(&self.base, inside::TARGET),
            ];
            mounts.extend(self.writable_sources(scratch)?);
            (
                PathBuf::from(inside::WORK),
                PathBuf::from(inside::TARGET),
                mounts,
            )
        } else {
            (self.course.clone(), self.base.clone(), Vec::new())
        };
        let step = self.build_step(&work, &target, mounts);
        let ran = limited::run(self.isolation.command(&step), WARM_UP_LIMIT, false)
            .context("running the course's build")?;
        let manifest = work.join("crates").join(self.lab.name).join("Cargo.toml");
        let messages = ran.stdout.text();
        if !ran.success() {
            let (_, errors) = read_cargo_messages(&messages, &manifest);
            bail!(
                "the course itself does not build in the grader's {} ({}):\n{}{}",
                if self.isolation.is_sandboxed() {
                    "sandbox"
                } else {
                    "workspace"
                },
                ran.ending(WARM_UP_LIMIT),
                errors,
                crate::cargo::last_lines(&ran.stderr.text(), 30)
            );
        }
        self.own = target::Own::from_messages(&messages, &manifest, self.lab.name);
        self.base_snapshot = Some(target::Snapshot::of(&self.base)?);
        Ok(())
    }

    /// Whether the base is still as its build left it.
    fn base_intact(&self) -> bool {
        target::Snapshot::of(&self.base).ok() == self.base_snapshot
    }

    /// Copies of the crates whose build scripts write into their own sources (russimp-sys puts
    /// an empty `config.h` there while it runs bindgen), writable where the read-only crate cache
    /// has them; only the base's build runs those scripts.
    fn writable_sources(&self, scratch: &Path) -> Result<Vec<Mount>> {
        let sources = self
            .isolation
            .host()
            .cargo_home
            .join("registry")
            .join("src");
        let mut mounts = Vec::new();
        for index in std::fs::read_dir(&sources).into_iter().flatten().flatten() {
            for package in std::fs::read_dir(index.path())
                .into_iter()
                .flatten()
                .flatten()
            {
                let name = package.file_name();
                if !name.to_string_lossy().starts_with(WRITES_ITS_SOURCES) {
                    continue;
                }
                let copy = scratch.join("writable-sources").join(&name);
                target::copy_keeping_times(&package.path(), &copy)?;
                mounts.push(Mount::writable(copy, package.path()));
            }
        }
        Ok(mounts)
    }

    fn build_step(&self, work: &Path, target: &Path, mounts: Vec<Mount>) -> Step {
        let args: Vec<OsString> = [
            "build",
            "--locked",
            "--offline",
            "--keep-going",
            "--message-format",
            "json",
            "--bins",
            "--tests",
            "-p",
            self.lab.name,
        ]
        .iter()
        .map(OsString::from)
        .collect();
        Step {
            kind: Kind::Build,
            program: Program::Cargo,
            args,
            cwd: work.to_path_buf(),
            mounts,
            env: vec![
                ("CARGO_TARGET_DIR".into(), target.into()),
                ("IRG_ASSETS".into(), work.into()),
            ],
            limits: self.step_limits,
        }
    }

    /// The hand-in's workspace and target directory, in its scratch folder `dir`, where its
    /// crate and shaders are laid out (`dir/crate`, `dir/shaders`).
    fn layout(&self, dir: &Path) -> Result<Layout> {
        let target_host = dir.join("target");
        target::lay_out(&self.base, &self.base_seen(), &self.own, &target_host)?;
        if self.isolation.is_sandboxed() {
            let work = PathBuf::from(inside::WORK);
            let mounts = vec![
                Mount::read_only(&self.course, inside::WORK),
                Mount::read_only(dir.join("crate"), work.join("crates").join(self.lab.name)),
                Mount::read_only(
                    dir.join("shaders"),
                    work.join("shaders").join(self.lab.name),
                ),
                Mount::read_only(&self.base, inside::BASE),
            ];
            return Ok(Layout {
                work,
                target: PathBuf::from(inside::TARGET),
                mounts,
                target_host,
            });
        }
        // Without a sandbox the hand-in gets a copy of the workspace of its own (a hand-in's code
        // could write to a shared one), with the times of the course's files kept so that the
        // base's dependencies stay fresh.
        let work = dir.join("workspace");
        target::copy_keeping_times(&self.course, &work)?;
        let krate = work.join("crates").join(self.lab.name);
        std::fs::remove_dir_all(&krate)?;
        copy_dir(&dir.join("crate"), &krate)?;
        let shaders = work.join("shaders").join(self.lab.name);
        std::fs::remove_dir_all(&shaders)?;
        copy_dir(&dir.join("shaders"), &shaders)?;
        Ok(Layout {
            work,
            target: target_host.clone(),
            mounts: Vec::new(),
            target_host,
        })
    }

    /// Builds the lab's program and every test binary; a target that does not compile leaves
    /// the others built (`--keep-going`), so one broken test file costs only its tests.
    fn build(&self, layout: &Layout, limit: Duration) -> (Build, Made) {
        let mut mounts = layout.mounts.clone();
        mounts.push(Mount::writable(&layout.target_host, inside::TARGET));
        let step = self.build_step(&layout.work, &layout.target, mounts);
        let ran = match limited::run(self.isolation.command(&step), limit, false) {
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
        let manifest = layout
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

    /// A step that runs the hand-in's code: the target directory read-only, `extra` mounted too.
    fn run_step(
        &self,
        layout: &Layout,
        program: &Path,
        args: Vec<OsString>,
        extra: Vec<Mount>,
    ) -> Step {
        let mut mounts = layout.mounts.clone();
        mounts.push(Mount::read_only(&layout.target_host, inside::TARGET));
        mounts.extend(extra);
        let krate = layout.work.join("crates").join(self.lab.name);
        Step {
            kind: Kind::Run,
            program: Program::At(program.to_path_buf()),
            args,
            cwd: krate.clone(),
            mounts,
            env: vec![
                ("IRG_ASSETS".into(), layout.work.clone().into()),
                ("CARGO_MANIFEST_DIR".into(), krate.into()),
                (
                    irg_core::testing::grading::GRADE_FD_ENV.into(),
                    sandbox::CHANNEL_FD.to_string().into(),
                ),
            ],
            limits: self.step_limits,
        }
    }

    /// The tests of a build of the reference: every test of every test binary, without the
    /// `#[ignore]`d ones (the window tests).
    fn list_tests(&self, layout: &Layout, made: &Made) -> Result<Vec<(String, String)>> {
        let mut tests = Vec::new();
        for (binary, exe) in &made.tests {
            let list = |ignored: bool| -> Result<BTreeSet<String>> {
                let mut args: Vec<OsString> =
                    vec!["--list".into(), "--format".into(), "terse".into()];
                if ignored {
                    args.push("--ignored".into());
                }
                let step = self.run_step(layout, exe, args, Vec::new());
                let ran = limited::run(self.isolation.command(&step), self.limits.test, false)?;
                if !ran.success() {
                    bail!(
                        "the reference's {binary} cannot list its tests: {}\n{}",
                        ran.ending(self.limits.test),
                        ran.stderr.text()
                    );
                }
                Ok(ran
                    .stdout
                    .text()
                    .lines()
                    .filter_map(|l| l.strip_suffix(": test"))
                    .map(str::to_string)
                    .collect())
            };
            let ignored = list(true)?;
            for name in list(false)? {
                if !ignored.contains(&name) {
                    tests.push((binary.clone(), name));
                }
            }
        }
        Ok(tests)
    }

    /// Grades one hand-in (`expectations` None: the reference, whose run makes them).
    fn grade(
        &self,
        id: &str,
        folder: &str,
        found: &Found,
        dir: &Path,
        expectations: Option<&Expectations>,
        learned: &mut Expectations,
    ) -> Graded {
        let start = Instant::now();
        let mut graded = Graded::new(id, folder);
        let solution = self.root.join("crates").join(self.lab.name);
        let course_shaders = self.course.join("shaders").join(self.lab.name);
        let course_krate = self.course.join("crates").join(self.lab.name);
        let course = submission::Course {
            lab: self.lab.name,
            solution: &solution,
            krate: &course_krate,
            shaders: Some(course_shaders.as_path()).filter(|p| p.is_dir()),
        };
        let installed = match submission::install(found, &course, dir) {
            Ok(installed) => installed,
            Err(e) => {
                // A source file that is not Rust on its own fails the build, with the reason.
                graded.build = Some(Build {
                    ok: false,
                    seconds: 0.0,
                    errors: format!("{e:#}"),
                });
                graded.tests = self.not_run(expectations, "not built");
                graded.seconds = start.elapsed().as_secs_f64();
                return graded;
            }
        };
        for file in &installed.missing {
            graded
                .notes
                .push(format!("missing: {file} (the starter has it)"));
        }
        if !installed.tests_replaced.is_empty() && expectations.is_some() {
            graded.notes.push(format!(
                "the test modules of {} are the course's",
                installed.tests_replaced.join(", ")
            ));
        }
        if !installed.course_files_kept.is_empty() {
            graded.notes.push(format!(
                "{} hold no task: the course's were compiled, not the hand-in's changed ones",
                installed.course_files_kept.join(", ")
            ));
        }
        if installed.own_shaders {
            graded
                .notes
                .push(format!("own shaders: shaders/{}/", self.lab.name));
        }
        for (file, text) in &installed.sources {
            let course = self.starter_text(file);
            graded
                .flags
                .extend(scan::scan(file, text, course.as_deref()));
        }
        let layout = match self.layout(dir) {
            Ok(layout) => layout,
            Err(e) => {
                graded.refused = Some(format!("cannot lay out its workspace: {e:#}"));
                return graded;
            }
        };
        let limit = if expectations.is_none() {
            WARM_UP_LIMIT
        } else {
            self.limits.build
        };
        let (build, made) = self.build(&layout, limit);
        graded.build = Some(build);
        let tests: Vec<(String, String)> = match expectations {
            Some(e) => e.tests.keys().cloned().collect(),
            None if graded.built() => match self.list_tests(&layout, &made) {
                Ok(tests) => tests,
                Err(e) => {
                    graded.notes.push(format!("{e:#}"));
                    Vec::new()
                }
            },
            None => Vec::new(),
        };
        graded.tests = self.run_tests(&layout, &made, &tests, &installed, expectations, learned);
        graded.pictures = self.render(&layout, &made, &graded.folder, dir);
        for test in graded.tests.iter().filter(|t| t.forged) {
            graded.flags.push(Flag {
                file: test.binary.clone(),
                line: 0,
                rule: scan::Rule::ForgedPass,
                text: format!("{}: {}", test.name, test.message),
            });
        }
        graded.seconds = start.elapsed().as_secs_f64();
        graded
    }

    /// Every expected test, failed with `why` (a hand-in that did not get as far as its tests).
    fn not_run(&self, expectations: Option<&Expectations>, why: &str) -> Vec<TestResult> {
        expectations
            .map(|e| {
                e.tests
                    .keys()
                    .map(|(binary, name)| TestResult {
                        binary: binary.clone(),
                        name: name.clone(),
                        passed: false,
                        seconds: 0.0,
                        message: why.to_string(),
                        forged: false,
                    })
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Where the records of `name` (in the binary `binary`) must come from: for a test in a
    /// source file with a task, the places the grader put in this hand-in's copy of the file;
    /// for any other test, the reference's places (its file is the course's, the same for all).
    fn expected(
        &self,
        binary: &str,
        name: &str,
        installed: &submission::Installed,
        expectations: Option<&Expectations>,
        records: Option<&str>,
    ) -> Option<Expected> {
        let file = match expectations {
            Some(e) => e
                .tests
                .get(&(binary.to_string(), name.to_string()))?
                .file
                .clone(),
            // The reference: its first record says which file the test is in.
            None => verdict::records(records?)
                .ok()?
                .into_iter()
                .find_map(|r| match r {
                    verdict::Record::Started { file, .. } => Some(file),
                    _ => None,
                })?,
        };
        let prefix = format!("crates/{}/", self.lab.name);
        let in_task_file = file
            .strip_prefix(&prefix)
            .and_then(|f| installed.marks.get(f));
        if let Some((_, marks)) = in_task_file {
            let function = name.rsplit("::").next().unwrap_or(name);
            let marks = marks.get(function)?;
            return Some(Expected {
                file,
                started: marks.iter().map(|m| m.started).collect(),
                finished: marks.iter().map(|m| m.finished).collect(),
            });
        }
        match expectations {
            Some(e) => e
                .tests
                .get(&(binary.to_string(), name.to_string()))
                .cloned(),
            None => {
                // The reference's test in a course file: its own records are the places.
                let mut expected = Expected {
                    file,
                    started: Vec::new(),
                    finished: Vec::new(),
                };
                for record in verdict::records(records?).ok()? {
                    match record {
                        verdict::Record::Started { at, .. } => push_new(&mut expected.started, at),
                        verdict::Record::Finished { at, .. } => {
                            push_new(&mut expected.finished, at)
                        }
                        verdict::Record::Exit { .. } => {}
                    }
                }
                Some(expected)
            }
        }
    }

    fn run_tests(
        &self,
        layout: &Layout,
        made: &Made,
        tests: &[(String, String)],
        installed: &submission::Installed,
        expectations: Option<&Expectations>,
        learned: &mut Expectations,
    ) -> Vec<TestResult> {
        let mut results = Vec::new();
        let mut spent = Duration::ZERO;
        for (binary, name) in tests {
            let mut result = TestResult {
                binary: binary.clone(),
                name: name.clone(),
                passed: false,
                seconds: 0.0,
                message: String::new(),
                forged: false,
            };
            let Some(exe) = made.tests.get(binary) else {
                result.message = format!("not built ({binary} did not compile)");
                results.push(result);
                continue;
            };
            if spent >= self.limits.tests_total {
                result.message = format!(
                    "not run: the submission's tests had used their {} s",
                    self.limits.tests_total.as_secs()
                );
                results.push(result);
                continue;
            }
            let args: Vec<OsString> = [name.as_str(), "--exact", "--test-threads", "1"]
                .iter()
                .map(OsString::from)
                .collect();
            let step = self.run_step(layout, exe, args, Vec::new());
            match limited::run(self.isolation.command(&step), self.limits.test, true) {
                Ok(ran) => {
                    spent += Duration::from_secs_f64(ran.seconds);
                    result.seconds = ran.seconds;
                    let records = ran.channel.as_ref().map(|c| c.text());
                    // The reference's own tests (in its solution regions, as a student may write
                    // some) are not the course's: they mark nothing, and are not graded.
                    let unmarked = records.as_deref().is_some_and(str::is_empty);
                    let in_table = self
                        .lab
                        .tasks
                        .iter()
                        .any(|t| t.tests.contains(&name.as_str()));
                    if expectations.is_none() && ran.success() && unmarked && !in_table {
                        continue;
                    }
                    let expected =
                        self.expected(binary, name, installed, expectations, records.as_deref());
                    let limit = self.limits.test;
                    match verdict::judge(&ran, expected.as_ref(), || {
                        failure_message(name, &ran, limit)
                    }) {
                        Verdict::Passed => {
                            result.passed = true;
                            if let (None, Some(expected)) = (expectations, expected) {
                                learned
                                    .tests
                                    .insert((binary.clone(), name.clone()), expected);
                            }
                        }
                        Verdict::Failed(why) => result.message = why,
                        Verdict::Forged(why) => {
                            result.message = why;
                            result.forged = true;
                        }
                    }
                }
                Err(e) => result.message = format!("cannot run the test: {e}"),
            }
            results.push(result);
        }
        results
    }

    fn render(&self, layout: &Layout, made: &Made, folder: &str, dir: &Path) -> Vec<Picture> {
        let pictures = dir.join("pictures");
        let shown = self.out.join(folder);
        self.lab
            .scenarios
            .iter()
            .map(|scenario| {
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
                // A folder of its own per run: nothing of an earlier run can pass for this one's.
                let run_dir = pictures.join(scenario.name);
                if let Err(e) = std::fs::create_dir_all(&run_dir) {
                    picture.verdict = format!("not rendered: {e}");
                    return picture;
                }
                let seen = if self.isolation.is_sandboxed() {
                    PathBuf::from(inside::PICTURES)
                } else {
                    run_dir.clone()
                };
                let png_name = format!("{}.png", scenario.name);
                let args = scenario::arguments(scenario, &seen.join(&png_name));
                let mut step = self.run_step(
                    layout,
                    program,
                    args,
                    vec![Mount::writable(&run_dir, inside::PICTURES)],
                );
                step.cwd = layout.work.clone();
                match limited::run(self.isolation.command(&step), self.limits.test, false) {
                    Ok(ran) if ran.success() => {
                        match report::take_picture(&run_dir.join(&png_name), &shown.join(&png_name))
                        {
                            Ok(()) => picture.rendered = true,
                            Err(e) => picture.verdict = format!("not rendered: {e:#}"),
                        }
                    }
                    Ok(ran) => {
                        picture.verdict = format!(
                            "not rendered: the program ended with {}\n{}",
                            ran.ending(self.limits.test),
                            crate::cargo::last_lines(&ran.stderr.text(), 12)
                        );
                    }
                    Err(e) => picture.verdict = format!("not rendered: cannot run it: {e}"),
                }
                picture
            })
            .collect()
    }
}

fn push_new(places: &mut Vec<Place>, at: Place) {
    if !places.contains(&at) {
        places.push(at);
    }
}

/// Makes `to` hold exactly the files of `from`: a file whose bytes are already there is left as
/// it is (its time too), any other is written anew, and what `from` lacks is removed.
fn sync_tree(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to).with_context(|| format!("creating {}", to.display()))?;
    let wanted: BTreeSet<std::ffi::OsString> = std::fs::read_dir(from)?
        .map(|e| e.map(|e| e.file_name()))
        .collect::<std::io::Result<_>>()?;
    for entry in std::fs::read_dir(to)? {
        let entry = entry?;
        let is_dir = entry.file_type()?.is_dir();
        let keep =
            wanted.contains(&entry.file_name()) && from.join(entry.file_name()).is_dir() == is_dir;
        if !keep {
            if is_dir {
                std::fs::remove_dir_all(entry.path())?;
            } else {
                std::fs::remove_file(entry.path())?;
            }
        }
    }
    for name in wanted {
        let (source, target) = (from.join(&name), to.join(&name));
        if source.is_dir() {
            sync_tree(&source, &target)?;
        } else {
            let bytes = std::fs::read(&source)?;
            if std::fs::read(&target).ok().as_deref() != Some(&bytes[..]) {
                std::fs::write(&target, &bytes)
                    .with_context(|| format!("writing {}", target.display()))?;
                std::fs::set_permissions(&target, std::fs::metadata(&source)?.permissions())?;
            }
        }
    }
    Ok(())
}

fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(PoisonError::into_inner)
}

/// A submission's result in one line, for the terminal (no control characters of the id's).
fn one_line(lab: &'static Lab, graded: &Graded, expectations: &Expectations) -> String {
    let id = crate::teacher::printable(&graded.id);
    if let Some(why) = &graded.refused {
        return format!("{id}: not graded: {}", crate::teacher::printable(why));
    }
    let s = score(lab, graded, expectations);
    let passed = graded.tests.iter().filter(|t| t.passed).count();
    let flags = if graded.flags.is_empty() {
        String::new()
    } else {
        format!(", {} lines to read", graded.flags.len())
    };
    format!(
        "{id}: build {}, {passed}/{} tests, required {}/{}, extras {}{flags}, {:.1} s",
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
    expectations: &Expectations,
    total: f64,
    jobs: usize,
    out: &Path,
) {
    println!(
        "\ngrade: {} submissions of {} in {total:.1} s with {jobs} job(s)",
        graded.len(),
        lab.name
    );
    println!(
        "grade: the reference (first): {}",
        one_line(lab, reference, expectations)
    );
    let timed: Vec<f64> = graded
        .iter()
        .filter(|g| g.refused.is_none())
        .map(|g| g.seconds)
        .collect();
    if !timed.is_empty() {
        let mean = timed.iter().sum::<f64>() / timed.len() as f64;
        let max = timed.iter().cloned().fold(0.0, f64::max);
        println!("grade: per submission: mean {mean:.1} s, slowest {max:.1} s");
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

/// Empties `out` for a new report; refuses a link, or a folder that holds anything but an earlier
/// report.
fn prepare_out(out: &Path) -> Result<()> {
    if let Ok(meta) = std::fs::symlink_metadata(out) {
        if meta.file_type().is_symlink() {
            bail!(
                "{} is a symbolic link: give a real folder as --out",
                out.display()
            );
        }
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
    std::fs::create_dir_all(out.join(STUDENTS))
        .with_context(|| format!("creating {}", out.display()))
}

/// What a grading run measured.
pub struct Summary {
    /// Seconds per graded hand-in (refusals left out), on average.
    pub mean_seconds: f64,
}

pub fn run(root: &Path, args: &Args) -> Result<Summary> {
    if !cfg!(unix) {
        bail!("the grader runs on Linux (on Windows in WSL 2) or macOS");
    }
    let lab = args.lab;
    let limits = args.limits();
    let host = sandbox::Host::find()?;
    let isolation = if args.no_sandbox {
        println!("grade: WITHOUT A SANDBOX (--no-sandbox): the hand-ins' code runs as you");
        Isolation::None { host }
    } else {
        Isolation::sandbox(host)?
    };
    let grade_dir = target_dir(root).join("grade");
    std::fs::create_dir_all(&grade_dir)?;
    let lock_file = std::fs::File::create(grade_dir.join(".lock"))?;
    if lock_file.try_lock().is_err() {
        bail!(
            "another grading run uses {} (its base build is shared): wait for it to end",
            grade_dir.display()
        );
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| target_dir(root).join("grades").join(lab.name));
    prepare_out(&out)?;
    let scratch = Scratch::new("irg-grade")?;
    let fresh = scratch.path().join("course");
    let solved = solved_for(root, lab.name)?;
    let stripped: Vec<&'static Lab> = LABS.iter().filter(|l| !solved.contains(l.name)).collect();
    crate::starter::generate(root, &fresh, &stripped)
        .context("making the grading workspace from the starter")?;
    std::fs::create_dir_all(fresh.join("shaders").join(lab.name))?;
    let starter_src = scratch.path().join("starter-src");
    copy_dir(
        &fresh.join("crates").join(lab.name).join("src"),
        &starter_src,
    )?;
    instrument_course(&fresh)?;
    // The grading workspace is kept between runs, and a file keeps its time where its bytes are
    // the last run's: the base's units of unchanged crates (irg-core) stay fresh.
    let course = grade_dir.join("course");
    sync_tree(&fresh, &course)?;
    let base = grade_dir.join(if isolation.is_sandboxed() {
        "base"
    } else {
        "base-unsandboxed"
    });
    let mut grader = Grader {
        lab,
        root,
        isolation,
        course,
        base,
        starter_src,
        own: target::Own::default(),
        base_snapshot: None,
        out: &out,
        limits,
        step_limits: sandbox::Limits {
            cpu_seconds: limits.build.as_secs().max(limits.test.as_secs()) * 64,
            ..sandbox::Limits::default()
        },
    };
    let started = Instant::now();
    grader.build_base(scratch.path())?;
    println!(
        "grade: the course's dependencies built in {:.1} s",
        started.elapsed().as_secs_f64()
    );

    let copies = scratch.path().join("hand-ins");
    let entries = entries(lab, &args.submissions, &copies);
    let reference_found = Found {
        krate: root.join("crates").join(lab.name),
        shaders: Some(root.join("shaders").join(lab.name)).filter(|p| p.is_dir()),
    };
    let work = scratch.path().join("work");
    let start = Instant::now();
    let mut expectations = Expectations::default();
    let reference_dir = work.join("reference");
    std::fs::create_dir_all(&reference_dir)?;
    let reference = grader.grade(
        REFERENCE,
        REFERENCE,
        &reference_found,
        &reference_dir,
        None,
        &mut expectations,
    );
    let _ = std::fs::remove_dir_all(&reference_dir);
    println!(
        "grade: the reference solution took {:.1} s",
        reference.seconds
    );

    let tampered: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let queue = Mutex::new((0..entries.len()).collect::<VecDeque<usize>>());
    let results: Mutex<Vec<Option<Graded>>> = Mutex::new(vec![None; entries.len()]);
    let jobs = usize::from(args.jobs).min(entries.len()).max(1);
    std::thread::scope(|s| {
        for _ in 0..jobs {
            let (queue, results, entries, grader, expectations, work, tampered) = (
                &queue,
                &results,
                &entries,
                &grader,
                &expectations,
                &work,
                &tampered,
            );
            s.spawn(move || {
                while let Some(i) = {
                    let next = lock(queue).pop_front();
                    next
                } {
                    let entry = &entries[i];
                    let graded = match &entry.found {
                        Ok(found) => {
                            let dir = work.join(format!("{i}"));
                            let graded = match std::fs::create_dir_all(&dir) {
                                Ok(()) => grader.grade(
                                    &entry.id,
                                    &entry.folder,
                                    found,
                                    &dir,
                                    Some(expectations),
                                    &mut Expectations::default(),
                                ),
                                Err(e) => Graded {
                                    refused: Some(format!("cannot make its scratch folder: {e}")),
                                    ..Graded::new(&entry.id, &entry.folder)
                                },
                            };
                            let _ = std::fs::remove_dir_all(&dir);
                            if !grader.base_intact() {
                                lock(tampered).push(crate::teacher::printable(&entry.id));
                            }
                            graded
                        }
                        Err(why) => Graded {
                            refused: Some(why.clone()),
                            ..Graded::new(&entry.id, &entry.folder)
                        },
                    };
                    println!(
                        "grade: [{}/{}] {}",
                        i + 1,
                        entries.len(),
                        one_line(lab, &graded, expectations)
                    );
                    lock(results)[i] = Some(graded);
                }
            });
        }
    });
    let total = start.elapsed().as_secs_f64();
    let graded: Vec<Graded> = lock(&results).drain(..).flatten().collect();
    let sandboxed = grader.isolation.is_sandboxed();
    report::write(lab, &out, &reference, &graded, &expectations, sandboxed)?;
    print_summary(lab, &reference, &graded, &expectations, total, jobs, &out);
    let tampered = lock(&tampered).clone();
    if !tampered.is_empty() {
        bail!(
            "the course's prebuilt dependencies in {} changed while {} was graded: the grades \
             after it are not trustworthy (only without the sandbox can a hand-in reach them)",
            grader.base.display(),
            tampered.join(", ")
        );
    }
    let reference_score = score(lab, &reference, &expectations);
    let reference_failing: Vec<&TestResult> =
        reference.tests.iter().filter(|t| !t.passed).collect();
    if !reference.built() || !reference_failing.is_empty() || !reference_score.passed() {
        bail!(
            "the reference solution does not pass its own tests here ({} failing{}): the grades \
             in {} are not trustworthy; `cargo xtask doctor` tells what this machine lacks",
            reference_failing.len(),
            reference_failing
                .first()
                .map(|t| format!(", e.g. {}: {}", t.name, t.message))
                .unwrap_or_default(),
            out.display()
        );
    }
    let timed: Vec<f64> = graded
        .iter()
        .filter(|g| g.refused.is_none())
        .map(|g| g.seconds)
        .collect();
    Ok(Summary {
        mean_seconds: timed.iter().sum::<f64>() / timed.len().max(1) as f64,
    })
}
