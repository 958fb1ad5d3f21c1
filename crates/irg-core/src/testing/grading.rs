//! The grader's proof that a course test ran to its end.
//!
//! `cargo xtask grade` runs each acceptance test of a student's hand-in in a sandboxed process of
//! its own, and it does not take the process's word for the verdict: the hand-in's code runs in
//! that process and could print libtest's `ok` line itself, or end the process with exit code 0
//! before a failing assertion. So in its own copy of the course's tests the grader puts a call of
//! [`started`] first in the body of every test and a call of [`finished`] last, and gives the
//! process a pipe, whose descriptor `IRG_GRADE_FD` names. Each call writes one record to it with
//! the place in the source it was called from (`#[track_caller]`): the hand-in's code can call
//! these functions too, but only from its own lines, which the grader rejects. When the process
//! exits a handler writes whether a test body was still running (an `exit()` from inside a test)
//! and whether the process ended from its main thread, as libtest ends it.
//!
//! The records are lines of tab-separated fields:
//!
//! ```text
//! started   LINE  COLUMN  FILE
//! finished  LINE  COLUMN  FILE
//! exit      RUNNING(0|1)  MAIN_THREAD(0|1)
//! ```
//!
//! Safe Rust in the sandbox cannot reach the descriptor: writing to it takes `unsafe`
//! (`FromRawFd`) or `/proc/self/fd`, which the sandbox does not mount. Code with `unsafe` can;
//! the grader's report lists such code for the teacher to read.
//!
//! Without `IRG_GRADE_FD` (every run but a grader's) both calls do nothing, and the course's
//! sources never call them.

/// The environment variable that names the grader's descriptor.
pub const GRADE_FD_ENV: &str = "IRG_GRADE_FD";

/// Whether this process runs under the grader (`IRG_GRADE_FD` set to a descriptor).
pub fn active() -> bool {
    imp::channel().is_some()
}

/// Marks the start of a course test's body: the grader puts this call first in each body.
#[track_caller]
pub fn started() {
    imp::record(imp::Event::Started, std::panic::Location::caller());
}

/// Marks the end of a course test's body: the grader puts this call last in each body, so only a
/// body that ran to its end (past every assertion) gets here.
#[track_caller]
pub fn finished() {
    imp::record(imp::Event::Finished, std::panic::Location::caller());
}

#[cfg(unix)]
mod imp {
    use std::fs::File;
    use std::io::Write as _;
    use std::mem::ManuallyDrop;
    use std::os::fd::FromRawFd as _;
    use std::panic::Location;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Once, OnceLock};

    pub enum Event {
        Started,
        Finished,
    }

    /// Whether a test body has started and not finished: an exit now is an exit from inside it.
    static RUNNING: AtomicBool = AtomicBool::new(false);
    static AT_EXIT: Once = Once::new();

    /// The grader's descriptor, read once.
    pub fn channel() -> Option<i32> {
        static FD: OnceLock<Option<i32>> = OnceLock::new();
        *FD.get_or_init(|| {
            std::env::var(super::GRADE_FD_ENV)
                .ok()?
                .parse::<i32>()
                .ok()
                .filter(|fd| *fd > 2)
        })
    }

    fn write(fd: i32, line: &str) {
        // SAFETY: `fd` is the grader's pipe, open for the life of the process (nothing here closes
        // it: ManuallyDrop keeps the File from doing so). A line shorter than PIPE_BUF is written
        // whole by one write, so records of two threads never interleave.
        let mut pipe = ManuallyDrop::new(unsafe { File::from_raw_fd(fd) });
        // Nothing to do if the grader is gone: its verdict is then "no record".
        let _ = pipe.write_all(line.as_bytes());
    }

    pub fn record(event: Event, at: &Location<'_>) {
        let Some(fd) = channel() else {
            return;
        };
        AT_EXIT.call_once(|| {
            // SAFETY: plain calls into the C library with valid arguments. FD_CLOEXEC keeps the
            // descriptor out of programs the test starts (the lab's binary is the student's code);
            // `at_exit` only reads atomics and writes one line.
            unsafe {
                libc::fcntl(fd, libc::F_SETFD, libc::FD_CLOEXEC);
                libc::atexit(at_exit);
            }
        });
        let name = match event {
            Event::Started => {
                RUNNING.store(true, Ordering::SeqCst);
                "started"
            }
            Event::Finished => {
                RUNNING.store(false, Ordering::SeqCst);
                "finished"
            }
        };
        write(
            fd,
            &format!("{name}\t{}\t{}\t{}\n", at.line(), at.column(), at.file()),
        );
    }

    /// Whether the calling thread is the process's first: libtest returns from `main` there,
    /// while a test runs on a thread of its own.
    fn on_main_thread() -> bool {
        #[cfg(target_os = "linux")]
        {
            // SAFETY: both calls only return the calling thread's and process's ids.
            unsafe { libc::gettid() == libc::getpid() }
        }
        #[cfg(target_os = "macos")]
        {
            // SAFETY: only returns whether the caller is the main thread.
            unsafe { libc::pthread_main_np() != 0 }
        }
        #[cfg(not(any(target_os = "linux", target_os = "macos")))]
        {
            false
        }
    }

    extern "C" fn at_exit() {
        if let Some(fd) = channel() {
            let running = RUNNING.load(Ordering::SeqCst);
            write(
                fd,
                &format!(
                    "exit\t{}\t{}\n",
                    u8::from(running),
                    u8::from(on_main_thread())
                ),
            );
        }
    }
}

/// Windows has no grader (it needs a Unix process model): the calls do nothing there.
#[cfg(not(unix))]
mod imp {
    pub enum Event {
        Started,
        Finished,
    }

    pub fn channel() -> Option<i32> {
        None
    }

    pub fn record(_event: Event, _at: &std::panic::Location<'_>) {}
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    /// A child process of this test binary runs `child_process_entry` with the channel set to a pipe,
    /// as the grader runs a test, and the parent reads what it recorded.
    fn records_of(scenario: &str) -> (Vec<String>, std::process::ExitStatus) {
        use std::io::Read as _;
        use std::os::fd::{AsRawFd as _, OwnedFd};
        use std::os::unix::process::CommandExt as _;
        let (mut reader, writer) = std::io::pipe().expect("a pipe");
        let writer: OwnedFd = writer.into();
        let raw = writer.as_raw_fd();
        let exe = std::env::current_exe().expect("this test binary");
        let mut child = std::process::Command::new(exe);
        child
            .args([
                "testing::grading::tests::child_process_entry",
                "--exact",
                "--nocapture",
            ])
            .env("IRG_GRADING_TEST_SCENARIO", scenario)
            .env(GRADE_FD_ENV, "7")
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null());
        // SAFETY: dup2 and fcntl are async-signal-safe; they put the pipe at descriptor 7 in the
        // child only. The pipe may already be descriptor 7 here (the tests run beside each other
        // and open pipes of their own), and dup2 onto itself would keep close-on-exec set.
        unsafe {
            child.pre_exec(move || {
                let kept = if raw == 7 {
                    libc::fcntl(7, libc::F_SETFD, 0)
                } else {
                    libc::dup2(raw, 7)
                };
                if kept < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let status = child.status().expect("the child runs");
        drop(writer);
        let mut text = String::new();
        reader.read_to_string(&mut text).expect("records");
        (text.lines().map(str::to_string).collect(), status)
    }

    /// The child side of [`records_of`]: a test body as the grader instruments it, ended in the
    /// way the scenario says. Run directly (without the scenario's variable) it has nothing to do.
    #[test]
    fn child_process_entry() {
        let Ok(scenario) = std::env::var("IRG_GRADING_TEST_SCENARIO") else {
            return;
        };
        started();
        match scenario.as_str() {
            "passes" => finished(),
            "exits" => std::process::exit(0),
            "panics" => panic!("an assertion of the course"),
            _ => {}
        }
    }

    fn fields(record: &str) -> Vec<&str> {
        record.split('\t').collect()
    }

    #[test]
    fn a_body_that_ends_records_both_places_and_a_clean_exit() {
        let (records, status) = records_of("passes");
        assert!(status.success(), "{records:?}");
        assert_eq!(records.len(), 3, "{records:?}");
        let (start, end) = (fields(&records[0]), fields(&records[1]));
        assert_eq!((start[0], end[0]), ("started", "finished"));
        assert!(start[3].ends_with("grading.rs") && end[3].ends_with("grading.rs"));
        assert!(end[1].parse::<u32>().unwrap() > start[1].parse::<u32>().unwrap());
        // libtest returns from main on the main thread, with no body running.
        assert_eq!(records[2], "exit\t0\t1");
    }

    #[test]
    fn an_exit_from_inside_a_body_says_so() {
        let (records, status) = records_of("exits");
        // The exit code lies; the records do not.
        assert!(status.success());
        assert_eq!(records.len(), 2, "{records:?}");
        assert_eq!(fields(&records[0])[0], "started");
        assert_eq!(records[1], "exit\t1\t0");
    }

    #[test]
    fn a_failing_body_never_records_its_end() {
        let (records, status) = records_of("panics");
        assert!(!status.success());
        assert!(
            records.iter().all(|r| !r.starts_with("finished")),
            "{records:?}"
        );
        assert_eq!(records.last().map(String::as_str), Some("exit\t1\t1"));
    }

    #[test]
    fn without_the_variable_nothing_is_recorded() {
        // This test binary runs without IRG_GRADE_FD: the calls are no-ops.
        assert!(!active());
        started();
        finished();
    }
}
