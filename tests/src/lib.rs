//! Cross-exercise headless tests live in `tests/tests/`; golden images of every exercise in
//! `tests/golden/`. The only code of its own is two tiny exercises that window tests run:
//! `src/bin/clock.rs` (the runtime's clock) and `src/bin/stamps.rs` (one script in a window and
//! headless).

use std::path::Path;
use std::process::{Command, Output};
use std::time::Duration;

/// Longer than any run of the tiny exercises takes; a run that passes it hangs.
pub const TIME_LIMIT: Duration = Duration::from_secs(60);

/// Runs the exercise binary `exe` with `args`, in a window under Xvfb or headless, and returns
/// its output; a run past [`TIME_LIMIT`] is killed and fails the test.
pub fn run_exercise(exe: &str, window: bool, args: &[&str]) -> Output {
    let mut command = if window {
        let mut c = Command::new("xvfb-run");
        c.args(["-a", "-s", "-screen 0 640x480x24"]).arg(exe);
        c
    } else {
        let mut c = Command::new(exe);
        c.arg("--headless");
        c
    };
    command.args(args);
    let what = format!("{exe} {args:?} (window: {window}; a window needs xvfb and xauth)");
    irg_core::testing::output_within(&mut command, TIME_LIMIT, &what)
}

/// The arguments of a scripted run of `stamps` at 120x80: the script, then 2 frames and the
/// screenshot `end`.
pub fn scripted<'a>(script: &'a str, end: &'a str) -> [&'a str; 8] {
    [
        "--size",
        "120x80",
        "--input",
        script,
        "--frames",
        "2",
        "--screenshot",
        end,
    ]
}

/// A picture a run wrote; a file that is not there fails the test, naming it.
pub fn picture(path: &Path) -> image::RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{} was not written: {e}", path.display()))
        .to_rgba8()
}
