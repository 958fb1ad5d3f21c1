//! Running a step of a hand-in (its build, a test, a scenario) with a time limit and a cap on what
//! is kept of its output, and, for a test, the grader's channel at its descriptor 3. The step is a
//! process group's leader (process-wrap): at the limit the whole group is killed, and in the
//! sandbox that is bubblewrap, whose end takes its whole PID namespace with it.

use std::io::Read;
use std::process::{Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use process_wrap::std::CommandWrap;

/// Bytes kept from the start of a stream, and from its end.
const HEAD: usize = 48 * 1024;
const TAIL: usize = 16 * 1024;

/// What is kept of one output stream: its start and its end, and how much was dropped between.
#[derive(Debug, Default, Clone)]
pub struct Captured {
    head: Vec<u8>,
    tail: Vec<u8>,
    total: u64,
}

impl Captured {
    pub fn push(&mut self, bytes: &[u8]) {
        self.total += bytes.len() as u64;
        let room = HEAD.saturating_sub(self.head.len());
        let (to_head, rest) = bytes.split_at(room.min(bytes.len()));
        self.head.extend_from_slice(to_head);
        self.tail.extend_from_slice(rest);
        if self.tail.len() > 2 * TAIL {
            self.tail.drain(..self.tail.len() - TAIL);
        }
    }

    /// The stream as text; a cut is marked with how many bytes were left out.
    pub fn text(&self) -> String {
        let kept_tail = self.tail.len().min(TAIL);
        let cut = self.total - (self.head.len() + kept_tail) as u64;
        let mut text = String::from_utf8_lossy(&self.head).into_owned();
        if cut > 0 {
            text.push_str(&format!("\n[... {cut} bytes of output cut ...]\n"));
        }
        text.push_str(&String::from_utf8_lossy(
            &self.tail[self.tail.len() - kept_tail..],
        ));
        text
    }

    /// Whether bytes were left out (the channel's records must all be there to count).
    pub fn was_cut(&self) -> bool {
        self.total > (self.head.len() + self.tail.len().min(TAIL)) as u64
    }
}

/// How a limited run ended.
#[derive(Debug)]
pub struct Ran {
    /// `None` when the run was killed at its limit.
    pub status: Option<ExitStatus>,
    pub stdout: Captured,
    pub stderr: Captured,
    /// What arrived on the grader's channel, when the run had one.
    pub channel: Option<Captured>,
    pub seconds: f64,
}

impl Ran {
    pub fn success(&self) -> bool {
        self.status.is_some_and(|s| s.success())
    }

    /// One line for a report: how the run ended when it did not end well.
    pub fn ending(&self, limit: Duration) -> String {
        match self.status {
            None => format!("killed after {} s (the time limit)", limit.as_secs()),
            Some(status) if status.success() => "ok".into(),
            Some(status) => match status.code() {
                Some(code) => format!("exit code {code}"),
                None => format!("ended by a signal ({status})"),
            },
        }
    }
}

fn drain(mut from: impl Read + Send + 'static) -> mpsc::Receiver<Captured> {
    let (send, receive) = mpsc::channel();
    std::thread::spawn(move || {
        let mut captured = Captured::default();
        let mut buffer = [0u8; 16 * 1024];
        while let Ok(n) = from.read(&mut buffer) {
            if n == 0 {
                break;
            }
            captured.push(&buffer[..n]);
        }
        let _ = send.send(captured);
    });
    receive
}

/// Runs `command` for at most `limit`; with `channel`, a pipe is its descriptor
/// [`super::sandbox::CHANNEL_FD`] and what the run writes there comes back in [`Ran::channel`].
pub fn run(mut command: Command, limit: Duration, channel: bool) -> std::io::Result<Ran> {
    command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let records = if channel {
        attach_channel(&mut command)?
    } else {
        None
    };
    let start = Instant::now();
    let mut wrapped = CommandWrap::from(command);
    #[cfg(unix)]
    wrapped.wrap(process_wrap::std::ProcessGroup::leader());
    // A grader killed by hand takes its step with it (bubblewrap then ends the sandbox).
    #[cfg(target_os = "linux")]
    wrapped.wrap(process_wrap::std::PropagateThreadDeath::new(9)?);
    let mut child = wrapped.spawn()?;
    // The command holds the parent's end of the channel's pipe: without it gone the pipe would
    // never end.
    drop(wrapped);
    let stdout = child.stdout().take().map(drain);
    let stderr = child.stderr().take().map(drain);
    let records = records.map(drain);
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break Some(status);
        }
        if start.elapsed() >= limit {
            let _ = child.kill();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let seconds = start.elapsed().as_secs_f64();
    // Without a sandbox a grandchild that left the process group could hold a pipe open for
    // ever: wait a little, then report what arrived.
    let collect = |r: Option<mpsc::Receiver<Captured>>| {
        r.and_then(|r| r.recv_timeout(Duration::from_secs(5)).ok())
    };
    Ok(Ran {
        status,
        stdout: collect(stdout).unwrap_or_default(),
        stderr: collect(stderr).unwrap_or_default(),
        channel: collect(records).or(channel.then(Captured::default)),
        seconds,
    })
}

#[cfg(unix)]
fn attach_channel(command: &mut Command) -> std::io::Result<Option<std::io::PipeReader>> {
    use command_fds::{CommandFdExt, FdMapping};
    let (reader, writer) = std::io::pipe()?;
    command
        .fd_mappings(vec![FdMapping {
            parent_fd: writer.into(),
            child_fd: super::sandbox::CHANNEL_FD,
        }])
        .map_err(std::io::Error::other)?;
    Ok(Some(reader))
}

#[cfg(not(unix))]
fn attach_channel(_command: &mut Command) -> std::io::Result<Option<std::io::PipeReader>> {
    Err(std::io::Error::other(
        "the grader's channel needs a Unix system",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    // `sh -c`: only the Unix tests start a shell (on Windows this would be dead code).
    #[cfg(unix)]
    fn shell(script: &str) -> Command {
        let mut c = Command::new("sh");
        c.args(["-c", script]);
        c
    }

    #[test]
    fn output_is_cut_in_the_middle_and_says_how_much() {
        let mut c = Captured::default();
        for _ in 0..1000 {
            c.push(&[b'x'; 1000]);
        }
        c.push(b"THE END");
        let text = c.text();
        assert!(text.len() < HEAD + TAIL + 100, "{}", text.len());
        assert!(text.ends_with("THE END"));
        let cut = 1_000_007 - (HEAD + TAIL) as u64;
        assert!(text.contains(&format!("[... {cut} bytes of output cut ...]")));
        assert!(c.was_cut());
    }

    #[test]
    fn short_output_is_kept_whole() {
        let mut c = Captured::default();
        c.push(b"hello ");
        c.push(b"world");
        assert_eq!(c.text(), "hello world");
        assert!(!c.was_cut());
    }

    #[cfg(unix)]
    #[test]
    fn an_endless_program_and_its_children_are_killed_at_the_limit() {
        let start = Instant::now();
        // The child of the shell would keep the pipe open if only the shell were killed.
        let ran = run(
            shell("sleep 30 & echo started; while :; do :; done"),
            Duration::from_millis(500),
            false,
        )
        .expect("sh runs");
        assert!(ran.status.is_none());
        assert!(
            start.elapsed() < Duration::from_secs(4),
            "{:?}",
            start.elapsed()
        );
        assert_eq!(ran.stdout.text(), "started\n");
        assert!(ran
            .ending(Duration::from_secs(7))
            .contains("killed after 7 s"));
    }

    #[cfg(unix)]
    #[test]
    fn exit_codes_both_streams_and_the_channel_are_reported() {
        let ran = run(
            shell("echo out; echo err >&2; echo record >&3; exit 3"),
            Duration::from_secs(20),
            true,
        )
        .expect("sh runs");
        assert!(!ran.success());
        assert_eq!(ran.ending(Duration::from_secs(1)), "exit code 3");
        assert_eq!(
            (ran.stdout.text(), ran.stderr.text()),
            ("out\n".into(), "err\n".into())
        );
        assert_eq!(ran.channel.map(|c| c.text()), Some("record\n".into()));
        // Without a channel there is no descriptor 3 to write to.
        let ran = run(shell("echo record >&3"), Duration::from_secs(20), false).expect("sh");
        assert!(!ran.success() && ran.channel.is_none());
    }
}
