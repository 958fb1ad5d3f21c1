//! Drawable sizes at their edges, through a real binary (`stamps`): a side of 0 is a usage error
//! (exit 2), 1x1 works, a size beyond the driver's limit is clamped to it with a one-line
//! message, and a script's `resize` to 1x1 and back leaves a working picture. Headless tests need
//! no display; the window test runs under Xvfb and is ignored here (`.ci/run` runs it).

use std::path::Path;
use std::process::Output;

use irg_tests::{picture, scripted};

/// Runs `stamps` with `args` (in a window under Xvfb, or headless) and returns its output.
fn stamps(window: bool, args: &[&str]) -> Output {
    irg_tests::run_exercise(env!("CARGO_BIN_EXE_stamps"), window, args)
}

fn text(output: &Output) -> String {
    format!(
        "exit {:?}\n{}{}",
        output.status.code(),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

/// Runs `stamps` and requires success; `None` when `IRG_SKIP_GL=1` skips GL tests, and a
/// failure with the program's reason when it has no OpenGL, as `irg_core::testing` does.
fn stamps_ok(window: bool, args: &[&str]) -> Option<Output> {
    if irg_core::testing::skip_gl() {
        return None;
    }
    let output = stamps(window, args);
    let all = text(&output);
    if !window && output.status.code() == Some(1) && all.contains("needs OpenGL 3.3") {
        irg_core::testing::fail_without_gl(&all);
    }
    assert!(
        output.status.success(),
        "stamps {args:?} (window: {window}) failed:\n{all}"
    );
    Some(output)
}

#[test]
fn a_side_of_zero_or_beyond_any_window_system_is_a_usage_error() {
    for size in ["0x0", "0x5", "5x0", "65536x5", "x5", "-1x5"] {
        // `=` so clap takes `-1x5` as the value, not as a flag.
        let output = stamps(false, &[&format!("--size={size}"), "--frames", "1"]);
        let all = text(&output);
        assert_eq!(output.status.code(), Some(2), "--size {size}:\n{all}");
        assert!(all.contains("--size"), "--size {size}: {all}");
    }
}

#[test]
fn one_by_one_renders_one_pixel() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("one.png");
    let args = ["--size", "1x1", "--input", "key c", "--screenshot"];
    let Some(_) = stamps_ok(false, &[&args[..], &[&out.to_string_lossy()]].concat()) else {
        return;
    };
    let one = picture(&out);
    assert_eq!(one.dimensions(), (1, 1));
    assert_eq!(one.get_pixel(0, 0).0, [0, 0, 102, 255], "key c: blue");
}

#[test]
fn a_size_beyond_the_driver_is_clamped_with_one_line_saying_so() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("wide.png");
    // 65535 is beyond every driver's limit today (16384 on llvmpipe, 32768 on large GPUs).
    let Some(output) = stamps_ok(
        false,
        &[
            "--size",
            "65535x100",
            "--screenshot",
            &out.to_string_lossy(),
        ],
    ) else {
        return;
    };
    let stderr = String::from_utf8_lossy(&output.stderr);
    let line = stderr
        .lines()
        .find(|l| l.contains("--size 65535x100 is larger than this driver's"))
        .unwrap_or_else(|| panic!("no message about the clamped size:\n{stderr}"));
    // "... this driver's MxN; using WxH": the picture has the size the line names.
    let using = line
        .rsplit_once("using ")
        .map(|(_, s)| s.trim())
        .unwrap_or_else(|| panic!("no new size in: {line}"));
    let (w, h) = using
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
        .unwrap_or_else(|| panic!("no WxH in: {line}"));
    assert!(w < 65535, "{line}");
    assert_eq!(h, 100, "only the side beyond the limit changes: {line}");
    assert_eq!(picture(&out).dimensions(), (w, h), "{line}");
}

/// A script that resizes to 1x1, takes a picture there, resizes back and clicks: the pictures
/// `one` and `end` must show a working target at both sizes.
fn one_by_one_and_back(dir: &Path, window: bool) -> Option<(image::RgbaImage, image::RgbaImage)> {
    let one = dir.join("one.png");
    let end = dir.join("end.png");
    let script = format!(
        "key c; resize 1 1; frames 2; screenshot {}; resize 120 80; frames 2; click 20 30",
        one.display()
    );
    stamps_ok(window, &scripted(&script, &end.to_string_lossy()))?;
    Some((picture(&one), picture(&end)))
}

fn assert_one_by_one_and_back(one: &image::RgbaImage, end: &image::RgbaImage) {
    assert_eq!(one.dimensions(), (1, 1), "resized to 1x1");
    assert_eq!(one.get_pixel(0, 0).0, [0, 0, 102, 255], "blue at 1x1");
    assert_eq!(end.dimensions(), (120, 80), "resized back");
    assert_eq!(
        end.get_pixel(20, 30).0,
        [255, 0, 0, 255],
        "a click after the way back"
    );
    assert_eq!(end.get_pixel(100, 10).0, [0, 0, 102, 255], "background");
}

#[test]
fn a_script_resizes_headless_to_one_by_one_and_back() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let Some((one, end)) = one_by_one_and_back(dir.path(), false) else {
        return;
    };
    assert_one_by_one_and_back(&one, &end);
}

#[test]
#[ignore = "needs Xvfb; .ci/run runs it"]
fn a_window_resized_to_one_by_one_and_back_still_draws() {
    // Minimising needs a window manager to iconify the window, which Xvfb alone does not have;
    // the 0x0 path it takes is the runner's `minimized` flag, not tested here.
    let dir = tempfile::tempdir().expect("temporary folder");
    let (one, end) = one_by_one_and_back(dir.path(), true).expect("a window run never skips");
    assert_one_by_one_and_back(&one, &end);
    // The same pictures as headless: the script means the same in both runners.
    let headless = dir.path().join("headless");
    std::fs::create_dir(&headless).expect("a folder for the headless run");
    if let Some((h_one, h_end)) = one_by_one_and_back(&headless, false) {
        assert_eq!(one, h_one, "1x1: window and headless differ");
        assert_eq!(end, h_end, "back: window and headless differ");
    }
    // A window that starts at 1x1 draws too.
    let out = dir.path().join("start.png");
    stamps_ok(
        true,
        &[
            "--size",
            "1x1",
            "--input",
            "key c",
            "--screenshot",
            &out.to_string_lossy(),
        ],
    );
    let start = picture(&out);
    assert_eq!(start.dimensions(), (1, 1));
    assert_eq!(start.get_pixel(0, 0).0, [0, 0, 102, 255]);
}
