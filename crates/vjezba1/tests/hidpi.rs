//! HiDPI screens, simulated under Xvfb with winit's `WINIT_X11_SCALE_FACTOR`: the window and the
//! raster's fragments are logical pixels, so at scale factor 2 vjezba1's window is 1940x1940
//! physical pixels and a fragment 20x20; a script (logical pixels) clicks the same fragments at
//! both factors, and the factor-2 screenshot is the factor-1 picture scaled by two.
//!
//! These need a real window: `.ci/run` runs them under Xvfb (`cargo test -p vjezba1 --test hidpi
//! -- --ignored`); the README's `cargo test --workspace` does not.

use std::path::Path;
use std::process::Command;

use image::RgbaImage;
use irg_core::testing::{compare, Tolerance};

/// The golden script of vjezba1's first segment, in logical pixels.
const SCRIPT: &str = "click 105 865; click 805 405";

/// Runs vjezba1 in a window under Xvfb at `factor`; returns its screenshot and the fragments it
/// printed for the clicks.
fn window_run(dir: &Path, factor: &str) -> (RgbaImage, Vec<String>) {
    let shot = dir.join(format!("factor-{factor}.png"));
    let output = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 2400x2400x24"])
        .arg(env!("CARGO_BIN_EXE_vjezba1"))
        .args(["--frames", "3", "--input", SCRIPT, "--screenshot"])
        .arg(&shot)
        .env("WINIT_X11_SCALE_FACTOR", factor)
        .output()
        .unwrap_or_else(|e| panic!("cannot run xvfb-run ({e}): apt-get install xvfb xauth"));
    assert!(
        output.status.success(),
        "vjezba1 at scale factor {factor} failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let clicks = String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter(|l| l.starts_with("click: fragment"))
        .map(str::to_owned)
        .collect();
    let image = image::open(&shot)
        .unwrap_or_else(|e| panic!("{}: {e}", shot.display()))
        .to_rgba8();
    (image, clicks)
}

/// Each pixel of `image` as a 2x2 block.
fn doubled(image: &RgbaImage) -> RgbaImage {
    RgbaImage::from_fn(image.width() * 2, image.height() * 2, |x, y| {
        *image.get_pixel(x / 2, y / 2)
    })
}

#[test]
#[ignore = "needs Xvfb; .ci/run runs it"]
fn scale_factor_two_doubles_the_window_and_the_fragments_and_clicks_keep_their_fragment() {
    let scratch = tempfile::tempdir().unwrap();
    let (one, clicks_one) = window_run(scratch.path(), "1");
    let (two, clicks_two) = window_run(scratch.path(), "2");
    assert_eq!(
        one.dimensions(),
        (970, 970),
        "the default window at factor 1"
    );
    assert_eq!(
        two.dimensions(),
        (1940, 1940),
        "twice the physical size at factor 2"
    );
    assert_eq!(
        clicks_one,
        ["click: fragment (10, 10)", "click: fragment (80, 56)"],
        "the script's logical positions at factor 1"
    );
    assert_eq!(clicks_two, clicks_one, "the same fragments at factor 2");
    // The segment is drawn (blue fragments exist), and factor 2 is factor 1 with 20-pixel
    // fragments: the same picture scaled by two.
    let blue = one
        .pixels()
        .filter(|p| p.0[2] > 200 && p.0[0] < 60 && p.0[1] < 60)
        .count();
    assert!(blue > 5000, "the segment is not drawn ({blue} blue pixels)");
    if let Err(e) = compare(&doubled(&one), &two, Tolerance::default()) {
        panic!("factor 2 is not the factor-1 picture scaled by two: {e}");
    }
}
