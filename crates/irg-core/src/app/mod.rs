//! The runtime: the [`Exercise`] trait, [`run`], and the windowed and headless runners behind it.
//!
//! An exercise never names winit or glutin. It gets a [`Ctx`] (GL, assets, size, held keys, time),
//! our own [`Input`] events and one call per frame; the same type is driven by a real window, by a
//! headless run with a scripted input, and by the tests.

mod cli;
mod ctx;
mod fps;
pub(crate) mod headless;
mod player;
mod script;
mod window;

use std::process::ExitCode;

pub use cli::{parse_size, Args};
pub use ctx::Ctx;
pub use fps::FpsCounter;
pub use headless::{HeadlessPath, HeadlessRun, HEADLESS_DT, HEADLESS_ENV};
// The input vocabulary lives in its own leaf module; exercises keep naming it through `app`.
pub use crate::input::{join_controls, Control, HeldKeys, Input, Key, MouseButton};
pub use script::{parse_script, ScriptError, Step};

/// Flips a switch of an exercise (an extra task on a key) and returns its new value.
pub fn toggle(flag: &mut bool) -> bool {
    *flag = !*flag;
    *flag
}

/// "on" or "off", for the console line a switch prints.
pub fn on_off(flag: bool) -> &'static str {
    if flag {
        "on"
    } else {
        "off"
    }
}

/// Controls every windowed run has, listed after the exercise's own.
pub const COMMON_CONTROLS: &[Control] = &[
    Control {
        keys: "Esc",
        action: "quit",
    },
    Control {
        keys: "F1",
        action: "print the controls",
    },
    Control {
        keys: "F12",
        action: "save a screenshot (PNG in the working directory)",
    },
];

/// An exercise: what each lab implements. Only [`Exercise::new`] and [`Exercise::render`] are
/// required; the other callbacks do nothing unless overridden.
pub trait Exercise: Sized + 'static {
    /// Window title (the FPS counter is appended).
    const TITLE: &'static str;
    /// Default drawable size in physical pixels (`--size` overrides it).
    const SIZE: (u32, u32) = (900, 600);
    /// The exercise's controls, printed by F1 and `--help`.
    const CONTROLS: &'static [Control] = &[];

    /// Builds the exercise: load shaders and models, create buffers.
    fn new(ctx: &mut Ctx) -> anyhow::Result<Self>;
    /// Reacts to one input event.
    fn input(&mut self, _ctx: &mut Ctx, _event: &Input) {}
    /// Advances time by `dt` seconds (fixed 1/60 s in headless runs).
    fn update(&mut self, _ctx: &mut Ctx, _dt: f32) {}
    /// Draws one frame into the screen (`Ctx::bind_screen` is already bound).
    fn render(&mut self, ctx: &mut Ctx);
}

/// Formats the controls of `E` as F1 and `--help` show them.
pub fn controls_text<E: Exercise>() -> String {
    let all: Vec<&Control> = E::CONTROLS.iter().chain(COMMON_CONTROLS).collect();
    let width = all.iter().map(|c| c.keys.len()).max().unwrap_or(0);
    let mut out = format!("Controls of {}:\n", E::TITLE);
    for c in all {
        out.push_str(&format!("  {:width$}  {}\n", c.keys, c.action));
    }
    out
}

/// Why a run could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// No usable OpenGL 3.3 core context (driver, display or EGL missing).
    #[error("{what}: {detail}\nThis program needs OpenGL 3.3 core ({how}). Run `cargo xtask doctor` to see what this machine offers.")]
    NoOpenGl {
        /// Which step failed.
        what: String,
        /// The system's error.
        detail: String,
        /// What to check.
        how: &'static str,
    },
    /// OpenGL works, but not at this size: larger than the driver's limit, or no memory for it.
    #[error("cannot make an offscreen framebuffer of {width}x{height}: {source}")]
    Size {
        /// Asked width in pixels.
        width: u32,
        /// Asked height in pixels.
        height: u32,
        /// What GL said.
        source: crate::gl::GlError,
    },
    /// An environment variable the runtime reads has a value it does not know.
    #[error("{name}={value:?} is not understood; use {expected}")]
    Environment {
        /// The variable.
        name: &'static str,
        /// Its value.
        value: String,
        /// What it may be.
        expected: &'static str,
    },
    /// The exercise's own set-up failed (missing shader or model, ...).
    #[error("{0:#}")]
    Exercise(anyhow::Error),
}

/// Options of one run, from the command line or a test.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Model path for 3D exercises.
    pub model: Option<std::path::PathBuf>,
    /// Drawable size; `None` means the exercise's default.
    pub size: Option<(u32, u32)>,
    /// Frames after the script (`None`: headless 1, windowed until closed).
    pub frames: Option<u32>,
    /// The scripted input.
    pub steps: Vec<Step>,
    /// Where to write the PNG of the last frame.
    pub screenshot: Option<std::path::PathBuf>,
}

/// Entry point of every exercise binary: parses the command line, runs windowed or headless, and
/// turns failures into a message and an exit code (0 ok, 1 runtime error, 2 usage error).
pub fn run<E: Exercise>() -> ExitCode {
    // Lab 3's u_time counts from here: the program's start, start-up included.
    let started = std::time::Instant::now();
    init_logging();
    use clap::{CommandFactory, FromArgMatches};
    let command = Args::command()
        .name(E::TITLE)
        .after_help(controls_text::<E>());
    let args = match command
        .try_get_matches()
        .and_then(|m| Args::from_arg_matches(&m))
    {
        Ok(a) => a,
        // clap prints help (exit 0) and usage errors (exit 2) itself.
        Err(e) => e.exit(),
    };
    let steps = match args.script() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let options = RunOptions {
        model: args.model.clone(),
        size: args.size,
        frames: args.frames,
        steps,
        screenshot: args.screenshot.clone(),
    };
    let result = if args.headless {
        headless::run_to_end::<E>(options)
    } else {
        window::run::<E>(options, started)
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn init_logging() {
    // Warnings by default so the console stays for what the lab prints; RUST_LOG=debug for more.
    let _ = env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn"))
        .format_timestamp(None)
        .try_init();
}

/// Writes a PNG and says where, creating the folder if needed.
pub(crate) fn save_png(image: &image::RgbaImage, path: &std::path::Path) -> anyhow::Result<()> {
    use anyhow::Context as _;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    image
        .save(path)
        .with_context(|| format!("cannot write screenshot {}", path.display()))?;
    Ok(())
}
