//! libtest's human output, read: which tests a test binary ran and how each came out, and what a
//! failing one said. A leaf: `check` reads the output of a whole binary, the starter check too.

use std::collections::BTreeMap;

/// How one test came out, as libtest printed it.
#[derive(Debug, Clone, PartialEq)]
pub enum Result {
    Ok,
    Failed,
    Ignored,
}

/// The tests of one run of a test binary: `test NAME ... ok|FAILED|ignored` lines, in order.
pub fn results(stdout: &str) -> Vec<(String, Result)> {
    stdout
        .lines()
        .filter_map(|line| {
            let rest = line.strip_prefix("test ")?;
            let (name, outcome) = rest.rsplit_once(" ... ")?;
            let outcome = match outcome.trim() {
                "ok" => Result::Ok,
                "FAILED" => Result::Failed,
                o if o.starts_with("ignored") => Result::Ignored,
                _ => return None,
            };
            Some((name.trim().to_string(), outcome))
        })
        .collect()
}

/// What each failing test printed (libtest's `---- NAME stdout ----` sections), by name.
pub fn failures(stdout: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut rest = stdout;
    while let Some(start) = rest.find("---- ") {
        let after = &rest[start + 5..];
        let Some(header_end) = after.find(" stdout ----") else {
            break;
        };
        let name = after[..header_end].to_string();
        let body = &after[header_end + " stdout ----".len()..];
        let end = [body.find("\n---- "), body.find("\nfailures:\n")]
            .into_iter()
            .flatten()
            .min()
            .unwrap_or(body.len());
        out.insert(name, body[..end].trim().to_string());
        rest = &body[end..];
    }
    out
}

/// The assertion of a failure message in one line: the panic's message without the thread and
/// place, `left`/`right` joined.
pub fn first_line(message: &str) -> String {
    let mut lines = message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("note:") && !l.starts_with("stack backtrace"));
    let mut first = lines.next().unwrap_or("").to_string();
    if let Some(rest) = first.strip_prefix("thread '") {
        // `thread 'name' (id) panicked at file:line:col:` then the message on the next line.
        if rest.contains("panicked at") {
            first = lines.next().unwrap_or("").to_string();
        }
    }
    let mut joined = first;
    for extra in lines.take(2) {
        if extra.starts_with("left:") || extra.starts_with("right:") {
            joined.push_str("; ");
            joined.push_str(extra);
        }
    }
    joined.chars().take(240).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const RUN: &str = "\nrunning 3 tests\ntest a::b ... ok\ntest c ... FAILED\ntest d ... ignored, window\n\nfailures:\n\n---- c stdout ----\n\nthread 'c' (42) panicked at crates/vjezba1/tests/headless.rs:103:5:\nassertion `left == right` failed: blue fragments\n  left: 3\n right: 4\nnote: run with `RUST_BACKTRACE=1` environment variable to display a backtrace\n\n\nfailures:\n    c\n\ntest result: FAILED. 1 passed; 1 failed; 1 ignored";

    #[test]
    fn results_and_failures_are_read() {
        assert_eq!(
            results(RUN),
            vec![
                ("a::b".to_string(), Result::Ok),
                ("c".to_string(), Result::Failed),
                ("d".to_string(), Result::Ignored)
            ]
        );
        let failed = failures(RUN);
        assert_eq!(failed.len(), 1);
        assert!(failed["c"].contains("blue fragments"), "{failed:?}");
        assert_eq!(
            first_line(&failed["c"]),
            "assertion `left == right` failed: blue fragments; left: 3; right: 4"
        );
    }
}
