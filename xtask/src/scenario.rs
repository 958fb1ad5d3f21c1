//! One scenario of a lab (`course::Scenario`): the command line that renders it headless, and the
//! comparison of its picture with a reference under the golden tolerance of the tests. The gallery
//! and the grader share both, so a picture the gallery commits is judged as a student's is.

use std::path::Path;
use std::process::{Command, Stdio};

use image::{Rgba, RgbaImage};
use irg_core::testing::{self, Tolerance};

use crate::course::Scenario;

/// `exe` rendering `scenario` headless into `png`, with the assets of `assets` (as `IRG_ASSETS` and
/// the working directory, so a relative model path in the arguments means the same for every
/// program); stdin is closed so a program that asks for input cannot wait for it. The caller runs it.
pub fn command(exe: &Path, assets: &Path, scenario: &Scenario, png: &Path) -> Command {
    let mut command = Command::new(exe);
    command
        .args(arguments(scenario, png))
        .env("IRG_ASSETS", assets)
        .current_dir(assets)
        .stdin(Stdio::null());
    command
}

/// The program's arguments that render `scenario` headless into `png`.
pub fn arguments(scenario: &Scenario, png: &Path) -> Vec<std::ffi::OsString> {
    let mut args: Vec<std::ffi::OsString> = vec!["--headless".into()];
    args.extend(scenario.args.iter().map(Into::into));
    args.extend(["--screenshot".into(), png.into()]);
    args
}

/// How a picture compares with its reference.
pub struct Comparison {
    /// Whether the picture matches within `Tolerance::default()` (irg-core's golden comparison).
    pub matches: bool,
    /// One line for a person: "matches", or how many pixels differ and by how much.
    pub summary: String,
    /// The reference dimmed to grey, with every pixel that differs by more than the channel
    /// tolerance in bright red; the reference's size.
    pub diff: RgbaImage,
}

const DIFFERS: Rgba<u8> = Rgba([255, 0, 0, 255]);

/// Compares `picture` with `reference` as the golden tests do (`irg_core::testing::compare`).
pub fn compare(picture: &RgbaImage, reference: &RgbaImage) -> Comparison {
    let tolerance = Tolerance::default();
    let mut diff = RgbaImage::from_fn(reference.width(), reference.height(), |x, y| {
        let [r, g, b, _] = reference.get_pixel(x, y).0;
        // A quarter of the luminance keeps the shapes readable under the red.
        let grey = ((u32::from(r) * 299 + u32::from(g) * 587 + u32::from(b) * 114) / 4000) as u8;
        Rgba([grey, grey, grey, 255])
    });
    if picture.dimensions() != reference.dimensions() {
        let (w, h) = picture.dimensions();
        let (rw, rh) = reference.dimensions();
        return Comparison {
            matches: false,
            summary: format!("the picture is {w}x{h}, the reference {rw}x{rh}"),
            diff,
        };
    }
    let mut differing = 0usize;
    let mut max = 0u8;
    for (x, y, p) in picture.enumerate_pixels() {
        let q = reference.get_pixel(x, y);
        let d =
            p.0.iter()
                .zip(q.0)
                .map(|(a, b)| a.abs_diff(b))
                .max()
                .unwrap_or(0);
        max = max.max(d);
        if d > tolerance.channel {
            differing += 1;
            diff.put_pixel(x, y, DIFFERS);
        }
    }
    let total = reference.width() as usize * reference.height() as usize;
    let counted = format!("{differing} of {total} pixels differ (max {max})");
    match testing::compare(reference, picture, tolerance) {
        Ok(()) if differing == 0 => Comparison {
            matches: true,
            summary: "matches".into(),
            diff,
        },
        Ok(()) => Comparison {
            matches: true,
            summary: format!("matches within the tolerance: {counted}"),
            diff,
        },
        Err(why) => Comparison {
            matches: false,
            summary: format!("{counted}: {why}"),
            diff,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BACKGROUND: Rgba<u8> = Rgba([30, 30, 40, 255]);
    const LINE: Rgba<u8> = Rgba([80, 160, 255, 255]);

    /// A 64x48 picture with a vertical line and a filled square: 1,072 drawn pixels, so the budget
    /// of 0.5 % lets 5 go unmatched.
    fn picture() -> RgbaImage {
        RgbaImage::from_fn(64, 48, |x, y| {
            if x == 50 || ((8..40).contains(&x) && (8..40).contains(&y)) {
                LINE
            } else {
                BACKGROUND
            }
        })
    }

    #[test]
    fn identical_pictures_match() {
        let c = compare(&picture(), &picture());
        assert!(c.matches);
        assert_eq!(c.summary, "matches");
        assert_eq!(c.diff.dimensions(), (64, 48));
        assert!(!c.diff.pixels().any(|p| *p == DIFFERS));
    }

    #[test]
    fn one_changed_pixel_is_within_the_tolerance() {
        let mut changed = picture();
        changed.put_pixel(56, 30, Rgba([255, 255, 255, 255]));
        let c = compare(&changed, &picture());
        assert!(c.matches, "{}", c.summary);
        assert!(
            c.summary.contains("1 of 3072 pixels differ (max 225)"),
            "{}",
            c.summary
        );
        assert_eq!(*c.diff.get_pixel(56, 30), DIFFERS);
        assert_eq!(c.diff.pixels().filter(|p| **p == DIFFERS).count(), 1);
    }

    #[test]
    fn a_missing_line_does_not_match() {
        let mut erased = picture();
        for y in 0..48 {
            erased.put_pixel(50, y, BACKGROUND);
        }
        let c = compare(&erased, &picture());
        assert!(!c.matches, "{}", c.summary);
        assert!(
            c.summary.starts_with("48 of 3072 pixels differ"),
            "{}",
            c.summary
        );
        assert_eq!(c.diff.pixels().filter(|p| **p == DIFFERS).count(), 48);
    }

    #[test]
    fn different_sizes_do_not_match() {
        let small = RgbaImage::from_pixel(32, 48, BACKGROUND);
        let c = compare(&small, &picture());
        assert!(!c.matches);
        assert_eq!(c.summary, "the picture is 32x48, the reference 64x48");
        assert_eq!(c.diff.dimensions(), (64, 48));
    }

    #[test]
    fn the_command_renders_headless_into_the_png() {
        let scenario = Scenario {
            name: "main",
            shows: "",
            args: &["--size", "480x360", "--input", "key L; click 10 10"],
        };
        let c = command(
            Path::new("/bin/lab"),
            Path::new("/assets"),
            &scenario,
            Path::new("/out/lab-main.png"),
        );
        let args: Vec<_> = c
            .get_args()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            args,
            [
                "--headless",
                "--size",
                "480x360",
                "--input",
                "key L; click 10 10",
                "--screenshot",
                "/out/lab-main.png"
            ]
        );
        assert_eq!(c.get_current_dir(), Some(Path::new("/assets")));
        assert!(c
            .get_envs()
            .any(|(k, v)| k == "IRG_ASSETS" && v == Some(std::ffi::OsStr::new("/assets"))));
    }
}
