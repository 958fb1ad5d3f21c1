//! One script, played in a real window (under Xvfb) and headless, gives the same pictures: every
//! step means the same in both runners because one player serves both. The `stamps` exercise
//! marks each kind of input at an exact pixel. `.ci/run` runs it
//! (`cargo test -p irg-tests --test window_player -- --ignored`).

use irg_tests::{picture, scripted};

/// Runs `stamps` with `args`, in a window under Xvfb or headless; panics with its output when it
/// fails.
fn stamps(window: bool, args: &[&str]) {
    let output = irg_tests::run_exercise(env!("CARGO_BIN_EXE_stamps"), window, args);
    assert!(
        output.status.success(),
        "stamps {args:?} (window: {window}) failed:\n{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
#[ignore = "needs Xvfb; .ci/run runs it"]
fn a_script_gives_the_same_pictures_in_a_window_and_headless() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let shot = |runner: &str, name: &str| dir.path().join(format!("{runner}-{name}.png"));
    for (runner, window) in [("window", true), ("headless", false)] {
        let script = format!(
            "click 20 30; rclick 60 20; frames 2; key c; screenshot {}; \
             down w; scroll 3; mouse 15 0; frames 1; screenshot {}; up w; \
             resize 160 100; frames 2; mclick 150 90",
            shot(runner, "a").display(),
            shot(runner, "b").display(),
        );
        let end = shot(runner, "end");
        stamps(window, &scripted(&script, &end.to_string_lossy()));
    }
    for name in ["a", "b", "end"] {
        let (w, h) = (
            picture(&shot("window", name)),
            picture(&shot("headless", name)),
        );
        assert_eq!(w.dimensions(), h.dimensions(), "picture {name}: sizes");
        let differing = w.pixels().zip(h.pixels()).filter(|(a, b)| a != b).count();
        assert_eq!(
            differing, 0,
            "picture {name}: {differing} pixels differ between the window and headless"
        );
    }
    // The pictures show what the steps did, so equality is not two blank frames.
    let a = picture(&shot("headless", "a"));
    assert_eq!(
        a.get_pixel(20, 30).0,
        [255, 0, 0, 255],
        "left click at 20,30"
    );
    assert_eq!(
        a.get_pixel(60, 20).0,
        [0, 255, 0, 255],
        "right click at 60,20"
    );
    assert_eq!(
        a.get_pixel(100, 10).0,
        [0, 0, 102, 255],
        "key c: blue background"
    );
    let b = picture(&shot("headless", "b"));
    assert_eq!(
        b.get_pixel(14, 2).0,
        [255, 255, 255, 255],
        "three wheel ticks"
    );
    assert_eq!(b.get_pixel(5, 77).0, [255, 255, 255, 255], "w held");
    assert_eq!(
        b.get_pixel(57, 77).0,
        [255, 0, 255, 255],
        "mouse moved by 15"
    );
    let end = picture(&shot("headless", "end"));
    assert_eq!(end.dimensions(), (160, 100), "resized");
    assert_eq!(
        end.get_pixel(150, 90).0,
        [255, 255, 0, 255],
        "middle click after the resize"
    );
    assert_eq!(end.get_pixel(5, 97).0, [0, 0, 102, 255], "w released");
}

#[test]
#[ignore = "needs Xvfb; .ci/run runs it"]
fn a_window_with_a_screenshot_and_no_frames_writes_it_and_ends() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("out.png");
    stamps(
        true,
        &[
            "--input",
            "click 10 10",
            "--screenshot",
            &out.to_string_lossy(),
        ],
    );
    assert_eq!(picture(&out).get_pixel(10, 10).0, [255, 0, 0, 255]);
}
