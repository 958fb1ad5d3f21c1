//! The binary as a student runs it: input from stdin or `--input-file`, exit codes, messages.

use std::io::Write as _;
use std::process::{Command, Output, Stdio};

fn run_with_stdin(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_primjer-glm"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    // With --input-file the program never reads stdin and may exit first: a broken pipe is fine.
    let _ = child
        .stdin
        .take()
        .expect("piped stdin")
        .write_all(stdin.as_bytes());
    child.wait_with_output().expect("the binary finishes")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn empty_stdin_solves_the_manual_tasks() {
    let out = run_with_stdin(&[], "");
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout),
        primjer_glm::run("").expect("defaults solve")
    );
    assert!(text(&out.stdout).contains("x = 1, y = 2, z = 3"));
}

#[test]
fn input_file_with_unicode_minus_is_read() {
    let file = tempfile::Builder::new()
        .suffix(".txt")
        .tempfile()
        .expect("a temp file can be made");
    let path = file.path();
    // The template's input.txt wrote negative numbers with U+2212.
    std::fs::write(path, "2 0 0 \u{2212}4\n0 4 0 2\n0 0 \u{2212}1 3\n")
        .expect("temp file is writable");
    let out = run_with_stdin(
        &["--input-file", path.to_str().expect("UTF-8 temp path")],
        "ignored 1 2",
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("x = -2, y = 0.5, z = -3"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn bad_input_exits_1_with_a_message() {
    for (input, message) in [
        (
            "1 1 1 6\n2 2 2 12\n0 1 0 1\n",
            "task 1: the 3x3 system matrix is singular",
        ),
        ("1 1 1 6\n1 one 1 2\n", "line 2: `one` is not a number"),
        ("1 2\n", "line 1: expected 4 numbers"),
    ] {
        let out = run_with_stdin(&[], input);
        assert_eq!(out.status.code(), Some(1), "{input:?}");
        assert!(
            text(&out.stderr).contains(message),
            "{input:?}: {}",
            text(&out.stderr)
        );
        assert!(out.stdout.is_empty());
    }
    let out = run_with_stdin(&["--input-file", "/nonexistent/primjer-glm.txt"], "");
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("cannot read /nonexistent/primjer-glm.txt"));
}
