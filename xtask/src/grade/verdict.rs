//! A test's verdict from what its process wrote on the grader's channel
//! (`irg_core::testing::grading`), not from its exit code or its output alone: a pass is a process
//! that ran the course's test body from its first call to its last (every case of a property
//! test), recorded only at the places the grader put those calls, and then ended from libtest's
//! main thread with no body running and exit code 0.

use super::instrument::Place;
use super::limited::Ran;

/// The places the records of one test may come from.
#[derive(Debug, Clone, PartialEq)]
pub struct Expected {
    pub file: String,
    pub started: Vec<Place>,
    pub finished: Vec<Place>,
}

/// One record of the channel.
#[derive(Debug, Clone, PartialEq)]
pub enum Record {
    Started { file: String, at: Place },
    Finished { file: String, at: Place },
    Exit { running: bool, main_thread: bool },
}

/// The records of `text`, or the line that is not one.
pub fn records(text: &str) -> Result<Vec<Record>, String> {
    text.lines()
        .map(|line| {
            let fields: Vec<&str> = line.split('\t').collect();
            let place =
                |l: &str, c: &str| -> Option<Place> { Some((l.parse().ok()?, c.parse().ok()?)) };
            let record = match fields.as_slice() {
                ["started", l, c, file] => place(l, c).map(|at| Record::Started {
                    file: file.to_string(),
                    at,
                }),
                ["finished", l, c, file] => place(l, c).map(|at| Record::Finished {
                    file: file.to_string(),
                    at,
                }),
                ["exit", running, main] => match (*running, *main) {
                    ("0" | "1", "0" | "1") => Some(Record::Exit {
                        running: *running == "1",
                        main_thread: *main == "1",
                    }),
                    _ => None,
                },
                _ => None,
            };
            record.ok_or_else(|| format!("not a record of the grader: {line:?}"))
        })
        .collect()
}

/// What a test's process proved.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    Passed,
    /// The test failed, with why (for the student).
    Failed(String),
    /// The process claimed a pass it did not earn, with what it did (for the student and, as a
    /// flag, for the teacher).
    Forged(String),
}

/// The verdict of one test run. `failure` is what the process said when it failed (libtest's
/// message), for a test whose records show a plain failure.
pub fn judge(ran: &Ran, expected: Option<&Expected>, failure: impl FnOnce() -> String) -> Verdict {
    let exited_ok = ran.success();
    let Some(channel) = &ran.channel else {
        return Verdict::Failed("the test ran without the grader's channel".into());
    };
    if channel.was_cut() {
        return Verdict::Forged("the channel got more records than any test writes".into());
    }
    let records = match records(&channel.text()) {
        Ok(r) => r,
        Err(why) => return Verdict::Forged(why),
    };
    let Some(expected) = expected else {
        return Verdict::Failed(
            "the course's test is not in this build (its module is missing or elsewhere)".into(),
        );
    };
    let mut pairs = 0;
    let mut open = false;
    let mut exit = None;
    for record in &records {
        match record {
            Record::Started { file, at } | Record::Finished { file, at } => {
                let is_start = matches!(record, Record::Started { .. });
                let places = if is_start {
                    &expected.started
                } else {
                    &expected.finished
                };
                if *file != expected.file || !places.contains(at) {
                    return Verdict::Forged(format!(
                        "a record from {file}:{}:{}, which is not where the course's test marks \
                         its {}: the hand-in's code wrote it",
                        at.0,
                        at.1,
                        if is_start { "start" } else { "end" }
                    ));
                }
                // A start while a case is open is the next case after a failed one (a property
                // test catches a case's panic and goes on shrinking); an end needs its start.
                if exit.is_some() || (!is_start && !open) {
                    return Verdict::Forged("the records are out of order".into());
                }
                open = is_start;
                if !is_start {
                    pairs += 1;
                }
            }
            Record::Exit {
                running,
                main_thread,
            } => {
                if exit.is_some() {
                    return Verdict::Forged("two exits".into());
                }
                exit = Some((*running, *main_thread));
            }
        }
    }
    if !exited_ok {
        return Verdict::Failed(failure());
    }
    match exit {
        // libtest ran nothing: the name is not in this binary (its file is not compiled).
        _ if records.is_empty() && ran.stdout.text().contains("running 0 tests") => {
            Verdict::Failed(
                "the course's test is not in this build: is the file of its module compiled \
                 (a `mod` declaration missing, or `#[path]`)?"
                    .into(),
            )
        }
        _ if pairs == 0 && records.is_empty() => Verdict::Forged(
            "the process ended with exit code 0 but the course's test never started: a test of \
             the hand-in's of the same name ran instead, or the process ended before libtest ran \
             any (a constructor?)"
                .into(),
        ),
        _ if pairs == 0 || open => Verdict::Forged(
            "the process ended with exit code 0 before the course's test reached its end \
             (`std::process::exit` in the code it ran?)"
                .into(),
        ),
        None => Verdict::Forged(
            "the process ended without its exit handler (`_exit`, a signal, or a write to the \
             grader's channel)"
                .into(),
        ),
        Some((true, _)) => {
            Verdict::Forged("the process ended while a case of the test was still running".into())
        }
        Some((false, false)) => Verdict::Forged(
            "the process ended from another thread than libtest's, after the test".into(),
        ),
        Some((false, true)) => Verdict::Passed,
    }
}

#[cfg(test)]
mod tests {
    use super::super::limited::Captured;
    use super::*;

    const FILE: &str = "crates/vjezba1/src/line.rs";

    fn expected() -> Expected {
        Expected {
            file: FILE.into(),
            started: vec![(40, 17)],
            finished: vec![(44, 5)],
        }
    }

    fn ran(code: i32, channel: &str) -> Ran {
        #[cfg(unix)]
        use std::os::unix::process::ExitStatusExt as _;
        #[cfg(windows)]
        use std::os::windows::process::ExitStatusExt as _;
        let mut captured = Captured::default();
        captured.push(channel.as_bytes());
        Ran {
            #[cfg(unix)]
            status: Some(std::process::ExitStatus::from_raw(code << 8)),
            #[cfg(windows)]
            status: Some(std::process::ExitStatus::from_raw(code as u32)),
            stdout: Captured::default(),
            stderr: Captured::default(),
            channel: Some(captured),
            seconds: 0.1,
        }
    }

    fn verdict(code: i32, channel: &str) -> Verdict {
        judge(&ran(code, channel), Some(&expected()), || {
            "assertion failed".into()
        })
    }

    const START: &str = "started\t40\t17\tcrates/vjezba1/src/line.rs\n";
    const END: &str = "finished\t44\t5\tcrates/vjezba1/src/line.rs\n";

    #[test]
    fn a_test_that_ran_to_its_end_passes_every_case() {
        assert_eq!(
            verdict(0, &format!("{START}{END}exit\t0\t1\n")),
            Verdict::Passed
        );
        assert_eq!(
            verdict(0, &format!("{START}{END}{START}{END}exit\t0\t1\n")),
            Verdict::Passed
        );
        // A failing assertion: the records end with a start, and the exit code says so.
        assert_eq!(
            verdict(101, &format!("{START}exit\t1\t1\n")),
            Verdict::Failed("assertion failed".into())
        );
        // A property test's failing case, caught, then shrinking: starts without ends.
        assert_eq!(
            verdict(
                101,
                &format!("{START}{END}{START}{START}{END}{START}exit\t1\t1\n")
            ),
            Verdict::Failed("assertion failed".into())
        );
    }

    #[test]
    fn every_way_of_ending_early_with_zero_is_caught() {
        let forged = |channel: &str| matches!(verdict(0, channel), Verdict::Forged(_));
        // exit(0) before libtest ran anything (a constructor), or mid-test.
        assert!(forged(""));
        assert!(forged("exit\t0\t1\n"));
        assert!(forged(&format!("{START}exit\t1\t0\n")));
        // exit(0) in the second case of a property test.
        assert!(forged(&format!("{START}{END}{START}exit\t1\t0\n")));
        // After a failure, from a thread-local's destructor on the test's thread.
        assert!(forged(&format!("{START}{END}exit\t0\t0\n")));
        // _exit: no exit record.
        assert!(forged(&format!("{START}{END}")));
        // A record from the hand-in's own lines (its own call, or track_caller through it).
        assert!(forged(&format!(
            "{START}finished\t41\t9\t{FILE}\nexit\t0\t1\n"
        )));
        assert!(forged(&format!(
            "{START}finished\t44\t5\tcrates/vjezba1/src/other.rs\nexit\t0\t1\n"
        )));
        // Out of order, doubled, or not records at all.
        assert!(forged(&format!("{END}{START}exit\t0\t1\n")));
        assert!(forged(&format!("{START}{END}{END}exit\t0\t1\n")));
        assert!(forged(&format!("{START}{END}exit\t0\t1\nexit\t0\t1\n")));
        assert!(forged("test line::tests::x ... ok\n"));
    }

    #[test]
    fn a_test_missing_from_the_build_fails() {
        let verdict = judge(&ran(0, ""), None, String::new);
        assert!(matches!(verdict, Verdict::Failed(why) if why.contains("not in this build")));
    }
}
