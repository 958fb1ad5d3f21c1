//! Helpers for headless tests: run an exercise with a script on an offscreen context, look at the
//! pixels, compare with a golden image.
//!
//! Runs are serialised by a process-wide lock: llvmpipe already uses every core for one context,
//! and one context at a time keeps GL state and timings independent between tests.
//!
//! A GL test never passes silently: when no headless context can be made it fails with the
//! reason. `IRG_SKIP_GL=1` is the explicit opt-out: then each GL test says on the terminal that it
//! was skipped, and the test binary's last line counts them ([`skip_gl`]).

use std::collections::BTreeSet;
use std::ffi::OsStr;
use std::io::Write as _;
use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

use image::{Rgba, RgbaImage};

use crate::app::{parse_script, Exercise, HeadlessRun, StartError, Step};

pub mod grading;
mod monkey;
mod soak;

pub use monkey::{finite, keys_of, monkey, sane, Finite, MONKEY_FRAMES, MONKEY_SIZE};
pub use soak::{
    control_switches, soak, GlObjectCounts, SoakReport, PROBED_GL_NAMES, SOAK_BASELINE_ENV,
    SOAK_FRAMES_ENV, SOAK_RSS_GROWTH, SOAK_RSS_GROWTH_ENV,
};

static GL_LOCK: Mutex<()> = Mutex::new(());

/// The environment variable that skips GL tests instead of failing them: `IRG_SKIP_GL=1`.
pub const SKIP_GL_ENV: &str = "IRG_SKIP_GL";

/// The GL tests this process skipped (by name: a test may ask for several runs), for the line it
/// prints as it exits.
static SKIPPED_GL_TESTS: Mutex<BTreeSet<String>> = Mutex::new(BTreeSet::new());

/// Whether a value of [`SKIP_GL_ENV`] skips GL tests: `1` does; unset, empty or `0` does not;
/// anything else is a mistake, said as such rather than guessed at.
fn skip_requested(value: Option<&OsStr>) -> Result<bool, String> {
    match value.map(OsStr::to_str) {
        None | Some(Some("" | "0")) => Ok(false),
        Some(Some("1")) => Ok(true),
        Some(_) => Err(format!(
            "{SKIP_GL_ENV}={:?} is not understood: set it to 1 to skip the GL tests, or unset it",
            value.map(|v| v.to_string_lossy()).unwrap_or_default()
        )),
    }
}

/// Whether this GL test is skipped because `IRG_SKIP_GL=1`. A skipped test says so on the
/// terminal at once (written past libtest's capture, so it shows for a passing test too), and the
/// test binary's last line, after libtest's summary, says how many it skipped. (`.ci/run` unsets
/// it: the project's own CI runs every GL test; GitHub's Windows and macOS runners, which have no
/// OpenGL 3.3, set it.) Tests that make a context without [`run`] call it first.
pub fn skip_gl() -> bool {
    let skip = skip_requested(std::env::var_os(SKIP_GL_ENV).as_deref())
        .unwrap_or_else(|message| panic!("{message}"));
    if !skip {
        return false;
    }
    // A skipped test proves nothing, so a grading run has none (the grader's sandbox never sets
    // the variable; a hand-in that sets it fails here instead of passing).
    assert!(
        !grading::active(),
        "{SKIP_GL_ENV}=1 in a grading run: GL tests are graded, never skipped"
    );
    // libtest names each test's thread after the test.
    let thread = std::thread::current();
    let test = thread.name().unwrap_or("unnamed thread").to_string();
    let mut skipped = SKIPPED_GL_TESTS
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let first = skipped.is_empty();
    if skipped.insert(test.clone()) {
        let line = format!("skipped GL test {test} ({SKIP_GL_ENV}=1)\n");
        let _ = std::io::stderr().write_all(line.as_bytes());
    }
    if first {
        extern "C" {
            fn atexit(callback: extern "C" fn()) -> std::ffi::c_int;
        }
        // SAFETY: `atexit` is the C runtime's; the callback only reads a static and writes to
        // stderr, both valid while the process exits.
        if unsafe { atexit(report_skipped_gl_tests) } != 0 {
            let _ = std::io::stderr()
                .write_all(b"cannot register the count of skipped GL tests for the exit\n");
        }
    }
    true
}

/// Runs as the test binary exits, after libtest's `test result` line.
extern "C" fn report_skipped_gl_tests() {
    let count = SKIPPED_GL_TESTS
        .lock()
        .map_or_else(|poisoned| poisoned.into_inner().len(), |s| s.len());
    let _ = std::io::stderr().write_all(
        format!("{SKIP_GL_ENV}=1: {count} GL test(s) of this test binary were skipped, not run\n")
            .as_bytes(),
    );
}

/// Fails the running GL test because no OpenGL context could be made, with `reason` (the
/// runtime's message, which names the path tried, what to install and `cargo xtask doctor`) and
/// the way to skip instead.
pub fn fail_without_gl(reason: &dyn std::fmt::Display) -> ! {
    panic!(
        "{reason}\nGL tests fail where no OpenGL context can be made; `{SKIP_GL_ENV}=1` skips them \
         instead (and counts them)."
    )
}

thread_local! {
    static HOLDS_LOCK: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// A finished (or paused) headless run, holding the GL lock until dropped.
pub struct TestRun<E: Exercise> {
    // Declared first so the run (and its GL context) is gone before the lock is released.
    run: HeadlessRun<E>,
    /// The last frame, right side up.
    pub image: RgbaImage,
    /// Set by [`TestRun::expect_gl_errors`]: the drop check then lets errors pass.
    gl_errors_expected: bool,
    _lock: MutexGuard<'static, ()>,
}

impl<E: Exercise> Drop for TestRun<E> {
    fn drop(&mut self) {
        HOLDS_LOCK.with(|h| h.set(false));
        // Errors made after the last frame (by the test's own GL calls) have not been polled yet.
        self.run.ctx().poll_errors();
        let errors = self.gl_errors();
        // A second panic while unwinding would abort and hide the first failure.
        if errors > 0 && !self.gl_errors_expected && !std::thread::panicking() {
            panic!(
                "{}: the run reported {errors} GL error(s); run the test with RUST_LOG=debug to see \
                 each message, or call `expect_gl_errors()` if the test provokes them on purpose",
                E::TITLE
            );
        }
    }
}

impl<E: Exercise> TestRun<E> {
    /// The exercise's state.
    pub fn exercise(&self) -> &E {
        self.run.exercise()
    }

    /// The exercise's state, mutably (to set up a scene before the next frame).
    pub fn exercise_mut(&mut self) -> &mut E {
        self.run.exercise_mut()
    }

    /// The runtime context of the run (its GL context, input state, clock).
    pub fn ctx(&self) -> &crate::Ctx {
        self.run.ctx()
    }

    /// Colour at image pixel (x, y), origin top-left.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        self.image.get_pixel(x, y).0
    }

    /// Applies one script step without rendering or refreshing [`TestRun::image`].
    pub fn apply(&mut self, step: &Step) -> anyhow::Result<()> {
        self.run.apply(step)
    }

    /// Renders one frame and refreshes [`TestRun::image`] with it.
    pub fn frame(&mut self) {
        self.run.frame();
        self.image = self.run.screenshot();
    }

    /// Reads the last frame back now, right side up, leaving [`TestRun::image`] as it is.
    pub fn screenshot(&self) -> RgbaImage {
        self.run.screenshot()
    }

    /// Applies more of a script, then renders one frame and refreshes [`TestRun::image`].
    pub fn script(&mut self, script: &str) {
        let steps = parse_script(script).unwrap_or_else(|e| panic!("bad test script: {e}"));
        self.run.play(&steps).unwrap_or_else(|e| panic!("{e:#}"));
        self.frame();
    }

    /// GL errors during the run so far.
    pub fn gl_errors(&self) -> u32 {
        self.ctx().gl_errors()
    }

    /// Lets this run end with GL errors: for tests that provoke them on purpose. Without it a run
    /// that saw any GL error fails when it is dropped.
    pub fn expect_gl_errors(&mut self) {
        self.gl_errors_expected = true;
    }

    /// Counts the live GL objects of the run's context by probing names (see [`GlObjectCounts`]).
    pub fn live_gl_objects(&self) -> GlObjectCounts {
        GlObjectCounts::probe(self.ctx().gl(), |name| self.run.gl_proc_address(name))
    }

    /// The exercise and the runtime context together, to call an exercise's method that takes
    /// `&mut Ctx` (as `input` would) without going through a key.
    pub fn exercise_and_ctx(&mut self) -> (&mut E, &mut crate::Ctx) {
        self.run.exercise_and_ctx()
    }

    /// The runtime context, mutably (to reload shaders as a window's watcher would).
    pub fn ctx_mut(&mut self) -> &mut crate::Ctx {
        self.run.ctx_mut()
    }

    /// What the exercise printed with `Ctx::say` so far, oldest line first.
    pub fn console(&self) -> &[String] {
        self.ctx().console()
    }

    /// Whether some line the exercise printed contains `text`.
    pub fn said(&self, text: &str) -> bool {
        self.console().iter().any(|line| line.contains(text))
    }
}

/// Runs `E` headless at `size` (its default when `None`) through `script`, then renders one more
/// frame and reads it back.
///
/// Returns `None` only when `IRG_SKIP_GL=1` skips GL tests ([`skip_gl`]). Without a context
/// (no headless path, `app::HeadlessPath`, gives OpenGL 3.3) the test fails with the reason
/// ([`fail_without_gl`]); any other failure (the exercise cannot start, a bad script) panics with
/// the message.
pub fn run<E: Exercise>(size: Option<(u32, u32)>, script: &str) -> Option<TestRun<E>> {
    run_with_model::<E>(size, None, script)
}

/// [`run`] with a model path, as given on the command line.
pub fn run_with_model<E: Exercise>(
    size: Option<(u32, u32)>,
    model: Option<PathBuf>,
    script: &str,
) -> Option<TestRun<E>> {
    if skip_gl() {
        return None;
    }
    // A second run while this thread still holds a TestRun would wait for itself forever.
    assert!(
        !HOLDS_LOCK.with(|h| h.get()),
        "a TestRun is still alive on this thread: drop it before starting another run"
    );
    let lock = GL_LOCK
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let steps: Vec<Step> = parse_script(script).unwrap_or_else(|e| panic!("bad test script: {e}"));
    let run = match HeadlessRun::<E>::new(size, model.as_deref()) {
        Ok(r) => r,
        Err(e @ StartError::NoOpenGl { .. }) => fail_without_gl(&e),
        Err(e) => panic!("{} failed to start: {e}", E::TITLE),
    };
    // Only a live TestRun marks the thread.
    HOLDS_LOCK.with(|h| h.set(true));
    let mut test_run = TestRun {
        run,
        image: RgbaImage::new(1, 1),
        gl_errors_expected: false,
        _lock: lock,
    };
    test_run
        .run
        .play(&steps)
        .unwrap_or_else(|e| panic!("{e:#}"));
    test_run.frame();
    Some(test_run)
}

/// Per-channel tolerance and pixel budget of a golden comparison.
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    /// Largest per-channel difference that still counts as equal.
    pub channel: u8,
    /// Fraction (0..1) of the reference's drawn pixels, those not of its background colour, that
    /// may go unmatched (see [`compare`]).
    pub budget: f64,
}

impl Default for Tolerance {
    /// Rasterisers differ in rounding by a pixel at edges and by a few levels in colour; the
    /// one-pixel neighbourhood and 8/255 absorb that, and 0.5 % of what is drawn still catches a
    /// missing 1-pixel line in a sparse wireframe (the `golden_comparison_sees_*` tests of
    /// vjezba5a, vjezba6 and vjezba7).
    fn default() -> Self {
        Tolerance {
            channel: 8,
            budget: 0.005,
        }
    }
}

/// Runs a program to its end with stdout and stderr captured, as `Command::output` does, but kills
/// it and panics naming `what` when it runs longer than `limit`: a program that hangs fails its
/// test instead of stalling the whole run.
pub fn output_within(
    command: &mut std::process::Command,
    limit: std::time::Duration,
    what: &str,
) -> std::process::Output {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = command
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {what}: {e}"));
    // Read both pipes while waiting: a child that fills a pipe would otherwise block forever.
    let drain = |pipe: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            if let Some(mut pipe) = pipe {
                let _ = pipe.read_to_end(&mut bytes);
            }
            bytes
        })
    };
    let stdout = drain(
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let stderr = drain(
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let started = std::time::Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if started.elapsed() > limit => {
                let _ = child.kill();
                let _ = child.wait();
                panic!("{what} still ran after {limit:?} and was killed");
            }
            Ok(None) => std::thread::sleep(std::time::Duration::from_millis(20)),
            Err(e) => panic!("cannot wait for {what}: {e}"),
        }
    };
    std::process::Output {
        status,
        stdout: stdout.join().unwrap_or_default(),
        stderr: stderr.join().unwrap_or_default(),
    }
}

/// The manual's `kocka.obj` (chapter 4.1) from `resources/`, as lab 4's normalisation leaves it:
/// centred at the origin and scaled to `[-1, 1]^3`, counter-clockwise seen from outside, with the
/// file's eight vertices in the file's order. Tests of the labs that reason about the cube's faces
/// (the point-and-body tests, back-face culling) share it.
pub fn kocka() -> (Vec<glam::Vec3>, Vec<u32>) {
    let path = crate::assets::Assets::locate()
        .and_then(|a| a.resource("kocka.obj"))
        .unwrap_or_else(|e| panic!("{e}"));
    let model = crate::assets::import::load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    let mesh = &model.meshes[0];
    let positions = mesh
        .positions
        .iter()
        .map(|&p| p * 2.0 - glam::Vec3::ONE)
        .collect();
    (positions, mesh.indices.clone())
}

/// Writes the generated robot head into `dir` the way the course hands out its own: `glava.obj`,
/// a Blender-style `glava.mtl` whose material `Body` names only
/// `map_Kd textures\\_Diffuse.png` (the backslash doubled, as in the course's file), and every
/// map in `textures/` under the course's names. The same geometry, coefficients and maps as
/// `resources/glava/`, so a lab should draw it as it draws the generated head. Returns the
/// `.obj`'s path.
pub fn write_course_head(dir: &std::path::Path) -> PathBuf {
    let generated = crate::assets::workspace_root()
        .join("resources")
        .join("glava");
    let copy = |from: &std::path::Path, to: &std::path::Path| {
        std::fs::copy(from, to)
            .unwrap_or_else(|e| panic!("cannot copy {} to {}: {e}", from.display(), to.display()));
    };
    let textures = dir.join("textures");
    std::fs::create_dir_all(&textures)
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", textures.display()));
    copy(&generated.join("glava.obj"), &dir.join("glava.obj"));
    for map in [
        "_Diffuse.png",
        "_Ao.png",
        "_Glossiness.png",
        "_Normal.png",
        "_Height.png",
    ] {
        copy(&generated.join("textures").join(map), &textures.join(map));
    }
    let own = std::fs::read_to_string(generated.join("glava.mtl"))
        .unwrap_or_else(|e| panic!("cannot read the generated glava.mtl: {e}"));
    // The coefficients stay; of the maps only the diffuse one is named, as Blender exported it.
    let coefficients: String = own
        .lines()
        .filter(|l| !l.starts_with("map_") && !l.starts_with("norm") && !l.starts_with("newmtl"))
        .map(|l| format!("{l}\n"))
        .collect();
    let mtl = format!(
        "# Blender MTL File: 'glava.blend'\n# Material Count: 1\n\nnewmtl Body\n{coefficients}map_Kd textures\\\\_Diffuse.png\n"
    );
    let path = dir.join("glava.mtl");
    std::fs::write(&path, mtl).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    dir.join("glava.obj")
}

/// Where golden images live: `tests/golden/` of the workspace.
pub fn golden_dir() -> PathBuf {
    crate::assets::workspace_root().join("tests").join("golden")
}

/// Reads `tests/golden/<name>.png` (tests that check the comparison on a golden picture); a
/// missing or unreadable file panics with its path and what to do.
pub fn read_golden(name: &str) -> RgbaImage {
    let path = golden_dir().join(format!("{name}.png"));
    match image::open(&path) {
        Ok(i) => i.to_rgba8(),
        Err(e) => panic!(
            "golden image {} cannot be read ({e}); run `cargo xtask bless` to create it",
            path.display()
        ),
    }
}

/// Compares `image` with `tests/golden/<name>.png` by [`compare`]. On a mismatch writes
/// `<name>-actual.png` and `<name>-diff.png` beside it and panics with the numbers. `IRG_BLESS=1`
/// (what `cargo xtask bless` sets) rewrites the reference instead, except under CI, where
/// blessing is refused.
pub fn assert_golden(name: &str, image: &RgbaImage, tolerance: Tolerance) {
    let dir = golden_dir();
    let reference = dir.join(format!("{name}.png"));
    let bless = std::env::var_os("IRG_BLESS").is_some_and(|v| v == "1");
    if bless {
        assert!(
            std::env::var_os("CI").is_none(),
            "refusing to bless golden images under CI"
        );
        std::fs::create_dir_all(&dir)
            .unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
        image
            .save(&reference)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", reference.display()));
        eprintln!("blessed {}", reference.display());
        return;
    }
    let expected = match image::open(&reference) {
        Ok(i) => i.to_rgba8(),
        Err(e) => panic!(
            "golden image {} cannot be read ({e}); run `cargo xtask bless` to create it and look at it before committing",
            reference.display()
        ),
    };
    let report = compare(&expected, image, tolerance);
    let actual = dir.join(format!("{name}-actual.png"));
    let diff = dir.join(format!("{name}-diff.png"));
    if report.is_ok() {
        // The pictures of an earlier failure would only mislead now.
        let _ = std::fs::remove_file(&actual);
        let _ = std::fs::remove_file(&diff);
    }
    if let Err(msg) = report {
        let _ = image.save(&actual);
        let _ = diff_image(&expected, image).save(&diff);
        panic!(
            "{name}: {msg}\n  reference {}\n  actual    {}\n  diff      {}",
            reference.display(),
            actual.display(),
            diff.display()
        );
    }
}

fn close(a: &Rgba<u8>, b: &Rgba<u8>, channel: u8) -> bool {
    a.0.iter()
        .zip(b.0.iter())
        .all(|(x, y)| x.abs_diff(*y) <= channel)
}

/// Pixels of `from` that match nothing in `to`: not the pixel at the same place (within
/// `channel`), nor, where `from` has an edge there (a neighbour not within `channel` of the
/// pixel), any pixel of the 3x3 neighbourhood. The neighbourhood forgives an edge that a
/// rasteriser put one pixel over; in a smooth region there is no edge to move, so a change of
/// colour there (a darker ambient term, a missing highlight) is not forgiven.
fn unmatched(from: &RgbaImage, to: &RgbaImage, channel: u8) -> usize {
    let (w, h) = from.dimensions();
    let around = |x: u32, y: u32| {
        (y.saturating_sub(1)..=(y + 1).min(h - 1))
            .flat_map(move |ny| (x.saturating_sub(1)..=(x + 1).min(w - 1)).map(move |nx| (nx, ny)))
    };
    let mut count = 0;
    for (x, y, p) in from.enumerate_pixels() {
        if close(p, to.get_pixel(x, y), channel) {
            continue;
        }
        let edge = around(x, y).any(|(nx, ny)| !close(p, from.get_pixel(nx, ny), channel));
        let found = edge && around(x, y).any(|(nx, ny)| close(p, to.get_pixel(nx, ny), channel));
        count += usize::from(!found);
    }
    count
}

/// The reference's background: its most frequent colour.
fn background(image: &RgbaImage) -> Rgba<u8> {
    let mut counts = std::collections::HashMap::new();
    for p in image.pixels() {
        *counts.entry(p.0).or_insert(0usize) += 1;
    }
    Rgba(
        counts
            .into_iter()
            .max_by_key(|&(c, n)| (n, c))
            .map_or([0; 4], |(c, _)| c),
    )
}

/// Compares a picture with its reference so that what rasterisers legitimately differ in passes
/// and missing or extra content fails. A pixel counts as matched when the pixel at its place in
/// the other image is within `tolerance.channel` in every channel, or, on an edge, one within one
/// pixel of it is (see `unmatched`); this is counted both ways
/// (reference pixels missing from the picture, picture pixels absent from the reference), and the
/// unmatched ones may be at most `tolerance.budget` of the reference's drawn pixels (those not of
/// its background colour), not of the frame, so a thin line in a sparse picture still counts.
/// `Err` says how they differ.
pub fn compare(
    expected: &RgbaImage,
    actual: &RgbaImage,
    tolerance: Tolerance,
) -> Result<(), String> {
    if expected.dimensions() != actual.dimensions() {
        return Err(format!(
            "size {:?} differs from the reference {:?}",
            actual.dimensions(),
            expected.dimensions()
        ));
    }
    if expected.width() == 0 || expected.height() == 0 {
        return Ok(());
    }
    let missing = unmatched(expected, actual, tolerance.channel);
    let extra = unmatched(actual, expected, tolerance.channel);
    let bg = background(expected);
    let drawn = expected
        .pixels()
        .filter(|p| !close(p, &bg, tolerance.channel))
        .count();
    let allowed = (tolerance.budget * drawn as f64).floor() as usize;
    if missing + extra > allowed {
        return Err(format!(
            "{missing} reference pixels have no match within one pixel of the picture and {extra} picture pixels none in the reference (channel tolerance {}); the budget is {:.2} % of the reference's {drawn} drawn pixels = {allowed}",
            tolerance.channel,
            tolerance.budget * 100.0
        ));
    }
    Ok(())
}

/// `image` moved by `(dx, dy)` pixels, the uncovered border filled from the nearest edge pixel
/// (what a rasteriser that rounds differently by one pixel would produce): for checking that a
/// comparison lets that pass.
pub fn shifted(image: &RgbaImage, dx: i32, dy: i32) -> RgbaImage {
    let (w, h) = image.dimensions();
    RgbaImage::from_fn(w, h, |x, y| {
        let sx = (x as i32 - dx).clamp(0, w as i32 - 1) as u32;
        let sy = (y as i32 - dy).clamp(0, h as i32 - 1) as u32;
        *image.get_pixel(sx, sy)
    })
}

/// `image` with every colour channel moved by a deterministic pseudo-random amount in
/// `-amplitude..=amplitude` (driver rounding), alpha kept.
pub fn with_noise(image: &RgbaImage, amplitude: u8) -> RgbaImage {
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut out = image.clone();
    for p in out.pixels_mut() {
        for c in &mut p.0[..3] {
            // xorshift64: reproducible without a dependency.
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let span = 2 * i32::from(amplitude) + 1;
            let delta = (state % span as u64) as i32 - i32::from(amplitude);
            *c = (i32::from(*c) + delta).clamp(0, 255) as u8;
        }
    }
    out
}

/// Checks [`compare`] against a picture and a copy with one thin feature erased (`erase` says
/// which pixels; they get the background colour): the copy must fail, the picture shifted by one
/// pixel or with +-8/255 noise must pass (the latter holds while the channel tolerance is at least
/// 8, which it pins). Used by the labs on their sparse golden pictures.
pub fn assert_comparison_sees(
    image: &RgbaImage,
    tolerance: Tolerance,
    erase: impl Fn(u32, u32, [u8; 4]) -> bool,
) {
    let bg = background(image);
    let mut erased = image.clone();
    let mut count = 0;
    for (x, y, p) in erased.enumerate_pixels_mut() {
        if erase(x, y, p.0) {
            *p = bg;
            count += 1;
        }
    }
    assert!(
        count > 0,
        "nothing was erased: the test would prove nothing"
    );
    assert!(
        compare(image, &erased, tolerance).is_err(),
        "erasing {count} pixels of a line went unnoticed"
    );
    for (dx, dy) in [(1, 0), (0, 1), (-1, -1)] {
        if let Err(e) = compare(image, &shifted(image, dx, dy), tolerance) {
            panic!("a shift by ({dx}, {dy}) must pass: {e}");
        }
    }
    if let Err(e) = compare(image, &with_noise(image, 8), tolerance) {
        panic!("+-8/255 noise must pass: {e}");
    }
}

fn diff_image(a: &RgbaImage, b: &RgbaImage) -> RgbaImage {
    let (w, h) = (a.width().min(b.width()), a.height().min(b.height()));
    RgbaImage::from_fn(w, h, |x, y| {
        let (p, q) = (a.get_pixel(x, y).0, b.get_pixel(x, y).0);
        let d = |i: usize| p[i].abs_diff(q[i]).saturating_mul(4);
        Rgba([d(0), d(1), d(2), 255])
    })
}

/// Whether two colours are within `tol` per channel (alpha ignored).
pub fn near(a: [u8; 4], b: [u8; 4], tol: u8) -> bool {
    a[..3]
        .iter()
        .zip(&b[..3])
        .all(|(x, y)| x.abs_diff(*y) <= tol)
}

/// An `[f32; 3]` colour as the 8-bit value GL writes for it.
pub fn rgb8(c: [f32; 3]) -> [u8; 4] {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    [q(c[0]), q(c[1]), q(c[2]), 255]
}

/// A colour as the manual names it ("modra" and "plava" blue, "zelena" green, "crvena" red,
/// "purpurna" purple), for tests that check the colour the lab text asks for rather than the
/// crate's own constant for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Named {
    /// Hue 340..20 degrees.
    Red,
    /// Hue 90..150 degrees.
    Green,
    /// Hue 205..255 degrees: blue, not cyan (about 180) nor purple (about 280).
    Blue,
    /// Hue 265..320 degrees.
    Purple,
}

/// Whether a pixel is the colour `name` by its hue, clearly saturated (at least 0.6) and not dark
/// (its largest channel at least 96 of 255), so grey, black and white are none of them.
pub fn is_named(p: [u8; 4], name: Named) -> bool {
    let [r, g, b] = [p[0], p[1], p[2]].map(f32::from);
    let (max, min) = (r.max(g).max(b), r.min(g).min(b));
    if max < 96.0 || (max - min) / max < 0.6 {
        return false;
    }
    let d = max - min;
    let hue = if max == r {
        60.0 * ((g - b) / d)
    } else if max == g {
        60.0 * ((b - r) / d + 2.0)
    } else {
        60.0 * ((r - g) / d + 4.0)
    }
    .rem_euclid(360.0);
    match name {
        Named::Red => !(20.0..340.0).contains(&hue),
        Named::Green => (90.0..150.0).contains(&hue),
        Named::Blue => (205.0..255.0).contains(&hue),
        Named::Purple => (265.0..320.0).contains(&hue),
    }
}

/// The baseline of frame-time measurements: a frame that only clears (and is read back).
pub struct EmptyFrame;

impl Exercise for EmptyFrame {
    const TITLE: &'static str = "empty frame";

    fn new(_ctx: &mut crate::Ctx) -> anyhow::Result<Self> {
        Ok(EmptyFrame)
    }

    fn render(&mut self, ctx: &mut crate::Ctx) {
        use glow::HasContext;
        // SAFETY: a plain clear of the bound screen.
        unsafe {
            ctx.gl().clear_color(0.0, 0.0, 0.0, 1.0);
            ctx.gl()
                .clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
    }
}

/// Mean wall time of one headless frame of `E` at `size` after `script`, each frame followed by
/// a read-back so the GPU (llvmpipe) has really finished it. Compare with [`EmptyFrame`] measured
/// in the same process: the ratio is what the exercise costs beyond clearing and reading back.
pub fn mean_frame_time<E: Exercise>(
    size: (u32, u32),
    script: &str,
    frames: u32,
) -> Option<std::time::Duration> {
    let mut run = run::<E>(Some(size), script)?;
    // Warm-up: shader compilation and first uploads are not frame cost.
    for _ in 0..3 {
        run.frame();
    }
    let start = std::time::Instant::now();
    for _ in 0..frames.max(1) {
        run.frame();
    }
    Some(start.elapsed() / frames.max(1))
}

/// Prints `name: X ms/frame (Y FPS), empty frame Z ms, ratio R` for `E` against [`EmptyFrame`]
/// at the same size, both measured now. Used by the `frame_time` benchmarks of the exercises
/// (`cargo xtask bench`).
pub fn report_frame_time<E: Exercise>(size: (u32, u32), script: &str, frames: u32) {
    // The baseline is measured before and after and the faster kept, so the first context of the
    // process (which warms up llvmpipe's threads) does not flatter the exercise.
    let (Some(before), Some(full), Some(after)) = (
        mean_frame_time::<EmptyFrame>(size, "", frames),
        mean_frame_time::<E>(size, script, frames),
        mean_frame_time::<EmptyFrame>(size, "", frames),
    ) else {
        return;
    };
    let empty = before.min(after);
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1000.0;
    println!(
        "{} at {}x{}: {:.2} ms/frame ({:.0} FPS); empty frame (clear + readback) {:.2} ms ({:.0} FPS); ratio {:.2}",
        E::TITLE,
        size.0,
        size.1,
        ms(full),
        1000.0 / ms(full),
        ms(empty),
        1000.0 / ms(empty),
        ms(full) / ms(empty)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_colours_by_hue() {
        use Named::*;
        let cases: [([u8; 4], Option<Named>); 10] = [
            ([0, 0, 255, 255], Some(Blue)),
            ([20, 40, 180, 255], Some(Blue)),
            ([0, 255, 0, 255], Some(Green)),
            ([255, 0, 0, 255], Some(Red)),
            ([153, 0, 191, 255], Some(Purple)),
            // Cyan (lab 7's old interpolating curve) is not blue, nor grey, black or white any.
            ([0, 179, 204, 255], None),
            ([0, 255, 255, 255], None),
            ([128, 128, 128, 255], None),
            ([0, 0, 0, 255], None),
            ([255, 255, 255, 255], None),
        ];
        for (p, want) in cases {
            for name in [Red, Green, Blue, Purple] {
                assert_eq!(is_named(p, name), want == Some(name), "{p:?} {name:?}");
            }
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_program_is_waited_for_and_a_hang_is_killed() {
        use std::process::Command;
        use std::time::{Duration, Instant};
        let out = output_within(
            Command::new("sh").args(["-c", "echo out; echo err >&2; exit 3"]),
            Duration::from_secs(10),
            "sh",
        );
        assert_eq!(out.status.code(), Some(3));
        assert_eq!(
            (&out.stdout[..], &out.stderr[..]),
            (&b"out\n"[..], &b"err\n"[..])
        );
        let started = Instant::now();
        let hang = std::panic::catch_unwind(|| {
            output_within(
                Command::new("sleep").arg("30"),
                Duration::from_millis(200),
                "sleep",
            )
        });
        let message = hang.expect_err("a hang fails");
        let message = message
            .downcast_ref::<String>()
            .cloned()
            .unwrap_or_default();
        assert!(message.contains("sleep still ran after"), "{message}");
        assert!(
            started.elapsed() < Duration::from_secs(5),
            "killed, not waited for"
        );
    }

    #[test]
    fn comparison_matches_within_a_pixel_and_counts_against_drawn_pixels() {
        // A grey frame with one 1-pixel line of 20 pixels: 20 drawn pixels.
        let bg = Rgba([100, 100, 100, 255]);
        let line = Rgba([200, 60, 60, 255]);
        let mut a = RgbaImage::from_pixel(30, 10, bg);
        (5..25).for_each(|x| a.put_pixel(x, 5, line));
        let mut b = a.clone();
        b.put_pixel(6, 5, Rgba([205, 60, 60, 255]));
        assert!(
            compare(&a, &b, Tolerance::default()).is_ok(),
            "within the channel tolerance"
        );
        assert!(
            compare(&a, &shifted(&a, 1, 1), Tolerance::default()).is_ok(),
            "a pixel off"
        );
        assert!(
            compare(&a, &shifted(&a, 2, 0), Tolerance::default()).is_err(),
            "two pixels off"
        );
        let blank = RgbaImage::from_pixel(30, 10, bg);
        let err = compare(&a, &blank, Tolerance::default()).unwrap_err();
        assert!(
            err.contains("20 reference pixels") && err.contains("20 drawn"),
            "{err}"
        );
        // A smooth region that changes colour (beyond the channel tolerance) is not excused by
        // the neighbourhood: there is no edge to have moved.
        let mut gradient =
            RgbaImage::from_fn(30, 10, |x, _| Rgba([100 + 2 * x as u8, 90, 80, 255]));
        let reference = gradient.clone();
        gradient.pixels_mut().for_each(|p| p.0[0] += 12);
        assert!(compare(
            &reference,
            &gradient,
            Tolerance {
                channel: 8,
                budget: 0.5
            }
        )
        .is_err());
        // Extra content counts too: a green row beside the line, where the reference has
        // background, matches nothing in the reference (no reference pixel is missing: each
        // background pixel beside the line finds background within one pixel).
        let mut extra = a.clone();
        (5..25).for_each(|x| extra.put_pixel(x, 6, Rgba([40, 200, 40, 255])));
        let err = compare(&a, &extra, Tolerance::default()).unwrap_err();
        assert!(
            err.starts_with("0 reference pixels") && err.contains("and 20 picture pixels"),
            "{err}"
        );
        assert!(compare(&blank, &a, Tolerance::default()).is_err());
        // The budget is a fraction of the drawn pixels, not of the frame's 300: the 20 missing
        // line pixels count, and the 20 background pixels in their place count too.
        let loose = Tolerance {
            channel: 8,
            budget: 2.0,
        };
        assert!(compare(&a, &blank, loose).is_ok());
        let tighter = Tolerance {
            channel: 8,
            budget: 1.5,
        };
        assert!(
            compare(&a, &blank, tighter).is_err(),
            "both ways are counted"
        );
        let c = RgbaImage::new(5, 5);
        assert!(compare(&a, &c, Tolerance::default())
            .unwrap_err()
            .contains("size"));
    }

    #[test]
    fn only_one_skips_gl_tests_and_a_typo_is_an_error() {
        let skip = |v: Option<&str>| skip_requested(v.map(OsStr::new));
        assert_eq!(skip(None), Ok(false));
        assert_eq!(skip(Some("")), Ok(false));
        assert_eq!(skip(Some("0")), Ok(false));
        assert_eq!(skip(Some("1")), Ok(true));
        let err = skip(Some("yes")).unwrap_err();
        assert!(
            err.contains("IRG_SKIP_GL=\"yes\"") && err.contains("set it to 1"),
            "{err}"
        );
    }

    #[test]
    fn a_test_without_gl_fails_with_the_reason_and_the_way_to_skip() {
        let failed = std::panic::catch_unwind(|| fail_without_gl(&"no EGL device found"));
        let payload = failed.expect_err("it panics");
        let message = payload
            .downcast_ref::<String>()
            .cloned()
            .unwrap_or_default();
        assert!(message.starts_with("no EGL device found\n"), "{message}");
        assert!(message.contains("`IRG_SKIP_GL=1` skips them"), "{message}");
    }

    #[test]
    fn colour_helpers() {
        assert_eq!(rgb8([0.5, 1.0, 1.0]), [128, 255, 255, 255]);
        assert!(near([1, 2, 3, 0], [3, 2, 1, 255], 2));
        assert!(!near([1, 2, 3, 0], [4, 2, 1, 255], 2));
    }
}
