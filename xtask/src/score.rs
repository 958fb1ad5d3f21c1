//! The scoring core: test outcomes become per-task verdicts and points by the course table
//! (`course::LABS`). `cargo xtask check`, `cargo xtask grade` and the GitHub Classroom workflow all
//! score through [`score`], so the three cannot disagree on the same outcomes. A leaf: it knows
//! how outcomes were obtained no more than the table does.
//!
//! The rules: a task passes when every one of its tests passed; a test that did not run (not
//! built, not found, ignored) has not passed; an extra task's points (the manual's "0.3 boda")
//! count when it passes; the extras together stop at the lab's cap where the manual gives one.

use crate::course::{Lab, Task};

/// How one test came out.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    Passed,
    /// Why not: the failing assertion, the time limit, the missing end of the test.
    Failed(String),
    /// `#[ignore]`d where it was run: it proved nothing.
    Ignored,
}

/// One test's outcome, by its test binary (`lib`, `tests/headless.rs`) and libtest's name.
#[derive(Debug, Clone, PartialEq)]
pub struct TestOutcome {
    pub binary: String,
    pub name: String,
    pub outcome: Outcome,
}

/// How one task of the table came out.
#[derive(Clone)]
pub struct TaskScore {
    pub task: &'static Task,
    pub passed: bool,
    /// Points earned, in tenths (extras only).
    pub tenths: u32,
    /// Each of its tests that did not pass, with why.
    pub failing: Vec<(String, String)>,
}

/// A lab's points.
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

    /// The required tasks that have not passed yet.
    pub fn missing(&self) -> impl Iterator<Item = &TaskScore> {
        self.tasks
            .iter()
            .filter(|t| t.task.tenths.is_none() && !t.passed)
    }
}

/// Where the build stands, for the reason of a test that has no outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Built {
    Yes,
    No,
}

/// Scores `outcomes` by `lab`'s table. `binary_of(name)` is the test binary a test of the table
/// must come from (the grader knows it from the reference; `None` takes it from any binary, and
/// then every binary's test of that name must pass).
pub fn score(
    lab: &'static Lab,
    outcomes: &[TestOutcome],
    built: Built,
    binary_of: impl Fn(&str) -> Option<String>,
) -> Score {
    let mut tasks = Vec::new();
    for task in lab.tasks {
        let mut failing = Vec::new();
        for &name in task.tests {
            let binary = binary_of(name);
            let runs: Vec<&TestOutcome> = outcomes
                .iter()
                .filter(|t| t.name == name && binary.as_ref().is_none_or(|b| *b == t.binary))
                .collect();
            if runs.is_empty() {
                let why = match built {
                    Built::Yes => "not among the built tests",
                    Built::No => "not built",
                };
                failing.push((name.to_string(), why.to_string()));
            }
            for run in runs {
                match &run.outcome {
                    Outcome::Passed => {}
                    Outcome::Failed(why) => failing.push((name.to_string(), why.clone())),
                    Outcome::Ignored => {
                        failing.push((name.to_string(), "ignored (#[ignore]): not run".into()))
                    }
                }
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

#[cfg(test)]
mod tests {
    use super::*;

    static LAB: Lab = Lab {
        name: "vjezba0",
        chapter: "",
        asks: "",
        tasks: &[
            Task {
                what: "lines",
                tenths: None,
                tests: &["a", "line::tests::b"],
                section: None,
                todos: &[],
            },
            Task {
                what: "clipping",
                tenths: None,
                tests: &["c"],
                section: None,
                todos: &[],
            },
            Task {
                what: "colour",
                tenths: Some(6),
                tests: &["d"],
                section: None,
                todos: &[],
            },
            Task {
                what: "integer",
                tenths: Some(7),
                tests: &["e"],
                section: None,
                todos: &[],
            },
        ],
        extras_max_tenths: Some(10),
        scenarios: &[],
    };

    fn outcome(binary: &str, name: &str, outcome: Outcome) -> TestOutcome {
        TestOutcome {
            binary: binary.into(),
            name: name.into(),
            outcome,
        }
    }

    #[test]
    fn a_task_passes_when_all_its_tests_pass_and_extras_stop_at_the_cap() {
        let all = [
            outcome("tests/headless.rs", "a", Outcome::Passed),
            outcome("lib", "line::tests::b", Outcome::Passed),
            outcome("tests/headless.rs", "c", Outcome::Passed),
            outcome("lib", "d", Outcome::Passed),
            outcome("lib", "e", Outcome::Passed),
        ];
        let s = score(&LAB, &all, Built::Yes, |_| None);
        assert!(s.passed());
        assert_eq!((s.required_passed, s.required), (2, 2));
        // 0.6 + 0.7 = 1.3, capped at 1.0.
        assert_eq!(s.tenths, 10);

        let mut broken = all.to_vec();
        broken[1].outcome = Outcome::Failed("assertion `left == right` failed".into());
        let s = score(&LAB, &broken, Built::Yes, |_| None);
        assert!(!s.passed() && !s.tasks[0].passed && s.tasks[1].passed);
        assert_eq!(
            s.missing().map(|t| t.task.what).collect::<Vec<_>>(),
            ["lines"]
        );
        assert_eq!(s.tasks[0].failing[0].0, "line::tests::b");
    }

    #[test]
    fn missing_ignored_and_misplaced_tests_do_not_pass() {
        let some = [
            outcome("tests/headless.rs", "a", Outcome::Passed),
            outcome("lib", "line::tests::b", Outcome::Passed),
            outcome("lib", "d", Outcome::Ignored),
            // `c` belongs to tests/headless.rs: a test of that name in lib is not it.
            outcome("lib", "c", Outcome::Passed),
        ];
        let binary_of = |name: &str| (name == "c").then(|| "tests/headless.rs".to_string());
        let s = score(&LAB, &some, Built::Yes, binary_of);
        assert!(s.tasks[0].passed);
        assert_eq!(
            s.tasks[1].failing,
            [("c".into(), "not among the built tests".into())]
        );
        assert!(s.tasks[2].failing[0].1.contains("ignored"));
        assert_eq!(s.tasks[3].failing[0].1, "not among the built tests");
        assert_eq!(s.tenths, 0);
        let s = score(&LAB, &[], Built::No, |_| None);
        assert_eq!(s.tasks[0].failing[0].1, "not built");
        // Without a binary to match, every test of the name counts.
        let twice = [
            outcome("lib", "c", Outcome::Passed),
            outcome("tests/headless.rs", "c", Outcome::Failed("no".into())),
        ];
        assert!(!score(&LAB, &twice, Built::Yes, |_| None).tasks[1].passed);
    }
}
