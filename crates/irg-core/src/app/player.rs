//! The one script player of both runners: what each step of an input script means, and when a
//! run ends, decided here once, so a script does the same in a window as headless.
//!
//! A runner asks [`Player::next`] before each frame and reports each frame drawn with
//! [`Player::drawn`]; through [`Stage`] the player delivers events, resizes the drawable and takes
//! pictures.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};

use anyhow::Context as _;
use image::RgbaImage;

use super::ctx::Ctx;
use super::script::Step;
use super::{save_png, Exercise, RunOptions};
use crate::gl::read_pixels_rgba;
use crate::input::Input;

/// Frames a window may take to grant a scripted resize before the script fails (window systems
/// resize asynchronously; headless it is immediate).
const RESIZE_FRAMES: u32 = 120;

/// What a runner offers the player.
pub(crate) trait Stage {
    /// The drawable's size and scale factor, and whether the exercise asked to quit.
    fn view(&self) -> StageView;
    /// Delivers an event to the exercise (positions already physical).
    fn send(&mut self, event: &Input);
    /// Asks for a drawable of `size` physical pixels; the player waits until [`view`](Self::view) shows it.
    fn request_size(&mut self, size: (u32, u32)) -> anyhow::Result<()>;
    /// Renders the exercise as it is now, without a time step, and reads the picture back.
    fn still(&mut self) -> RgbaImage;
}

/// What the player needs to know of a stage between steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StageView {
    /// The drawable's size in physical pixels.
    pub(crate) size: (u32, u32),
    /// Physical pixels per logical pixel.
    pub(crate) scale_factor: f64,
    /// The exercise asked to quit.
    pub(crate) quit: bool,
}

impl Ctx {
    /// What the player sees of a run with this context.
    pub(crate) fn stage_view(&self) -> StageView {
        StageView {
            size: self.size(),
            scale_factor: self.scale_factor(),
            quit: self.quit_requested,
        }
    }
}

/// What the runner does after [`Player::next`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Next {
    /// Draw a frame (the script waits for frames, or the run's last frames are due).
    Frame,
    /// The script is over and the run goes on until the user closes the window.
    Idle,
    /// The run is over: the script, its frames and the screenshot are done, or the exercise quit.
    End,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Wait {
    Nothing,
    /// `frames N`: this many frames still to draw.
    Frames(u32),
    /// `resize W H`: until the drawable has this physical size, for at most `frames_left` frames.
    Size {
        size: (u32, u32),
        frames_left: u32,
    },
}

/// Plays the steps of a script, then the run's last frames and its `--screenshot`.
#[derive(Debug)]
pub(crate) struct Player {
    steps: VecDeque<Step>,
    wait: Wait,
    /// Frames after the script; `None`: the run goes on until it is closed.
    tail: Option<u32>,
    screenshot: Option<PathBuf>,
    any_frame_drawn: bool,
}

impl Player {
    /// The player of a run from the command line. `--frames` or `--screenshot` make a run end:
    /// after the script, `--frames` frames (default 1) are drawn, the screenshot is written, and
    /// the program exits. Without either, a headless run draws one frame and a window stays open.
    pub(crate) fn for_run(options: &RunOptions, headless: bool) -> Self {
        let ends = headless || options.screenshot.is_some();
        let tail = options.frames.or(if ends { Some(1) } else { None });
        Player::new(options.steps.clone(), tail, options.screenshot.clone())
    }

    /// Plays `steps`, then `tail` frames (`None`: forever), then writes `screenshot`.
    pub(crate) fn new(steps: Vec<Step>, tail: Option<u32>, screenshot: Option<PathBuf>) -> Self {
        Player {
            steps: steps.into(),
            wait: Wait::Nothing,
            tail,
            screenshot,
            any_frame_drawn: false,
        }
    }

    /// Applies steps until one needs frames drawn, and says what the runner does next.
    pub(crate) fn next(&mut self, stage: &mut impl Stage) -> anyhow::Result<Next> {
        loop {
            if stage.view().quit {
                return Ok(Next::End);
            }
            match self.wait {
                Wait::Nothing | Wait::Frames(0) => self.wait = Wait::Nothing,
                Wait::Frames(_) => return Ok(Next::Frame),
                Wait::Size { size, frames_left } => {
                    if stage.view().size == size {
                        self.wait = Wait::Nothing;
                    } else if frames_left == 0 {
                        let now = stage.view().size;
                        anyhow::bail!(
                            "input script: the window system did not resize the window to {}x{} pixels (it is {}x{})",
                            size.0,
                            size.1,
                            now.0,
                            now.1
                        );
                    } else {
                        return Ok(Next::Frame);
                    }
                }
            }
            let Some(step) = self.steps.pop_front() else {
                break;
            };
            // A script's positions and sizes are logical pixels, as the window's size is.
            let factor = stage.view().scale_factor;
            match step {
                Step::Event(e) => stage.send(&e.at_scale(factor)),
                Step::Frames(n) => self.wait = Wait::Frames(n),
                Step::Resize(w, h) => {
                    let size = (physical(w, factor), physical(h, factor));
                    stage.request_size(size)?;
                    self.wait = Wait::Size {
                        size,
                        frames_left: RESIZE_FRAMES,
                    };
                }
                Step::Screenshot(path) if !self.any_frame_drawn => {
                    // A picture shows a drawn frame: the first frame comes before it.
                    self.steps.push_front(Step::Screenshot(path));
                    return Ok(Next::Frame);
                }
                Step::Screenshot(path) => write(&stage.still(), &path)?,
            }
        }
        match self.tail {
            None => Ok(Next::Idle),
            Some(0) => {
                if let Some(path) = self.screenshot.take() {
                    write(&stage.still(), &path).context("--screenshot")?;
                }
                self.tail = None;
                self.steps.clear();
                Ok(Next::End)
            }
            Some(_) => Ok(Next::Frame),
        }
    }

    /// Tells a player that starts in the middle of a run that frames were drawn before it.
    pub(crate) fn already_drawn(&mut self) {
        self.any_frame_drawn = true;
    }

    /// Counts one frame the runner drew.
    pub(crate) fn drawn(&mut self) {
        self.any_frame_drawn = true;
        match &mut self.wait {
            Wait::Frames(n) => *n = n.saturating_sub(1),
            Wait::Size { frames_left, .. } => *frames_left = frames_left.saturating_sub(1),
            Wait::Nothing if self.steps.is_empty() => {
                if let Some(n) = self.tail.as_mut() {
                    *n = n.saturating_sub(1);
                }
            }
            Wait::Nothing => {}
        }
    }

    /// Whether the player still has something to do, so a window must keep drawing frames.
    pub(crate) fn busy(&self) -> bool {
        !self.steps.is_empty() || self.wait != Wait::Nothing || self.tail.is_some()
    }
}

/// Logical pixels to physical ones at `factor`, at least 1.
fn physical(logical: u32, factor: f64) -> u32 {
    (f64::from(logical) * factor)
        .round()
        .clamp(1.0, f64::from(u32::MAX)) as u32
}

fn write(image: &RgbaImage, path: &Path) -> anyhow::Result<()> {
    save_png(image, path)?;
    println!("screenshot: {}", path.display());
    Ok(())
}

/// Delivers one event the same way in both runners: the context tracks it (held keys, cursor,
/// size) before the exercise sees it.
pub(crate) fn deliver<E: Exercise>(exercise: &mut E, ctx: &mut Ctx, event: &Input) {
    ctx.track(event);
    exercise.input(ctx, event);
}

/// One frame of an exercise, the same in both runners: the time step, then a render into the
/// bound screen, then the GL errors it caused are counted.
pub(crate) fn draw_frame<E: Exercise>(exercise: &mut E, ctx: &mut Ctx, dt: f32) {
    exercise.update(ctx, dt);
    ctx.begin_frame();
    exercise.render(ctx);
    ctx.poll_errors();
}

/// The exercise rendered as it is, without a time step, and read back: what a screenshot shows.
pub(crate) fn render_still<E: Exercise>(exercise: &mut E, ctx: &mut Ctx) -> RgbaImage {
    ctx.begin_frame();
    exercise.render(ctx);
    // The exercise may have left its own framebuffer bound (a shadow map).
    ctx.bind_screen();
    read_pixels_rgba(ctx.gl(), ctx.size())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::parse_script;

    /// A stage that records what the player asks of it, `frame` for each frame drawn.
    struct Log {
        calls: Vec<String>,
        size: (u32, u32),
        factor: f64,
        /// Frames a resize takes to be granted; `None`: never.
        resize_after: Option<u32>,
        pending: Option<((u32, u32), u32)>,
    }

    impl Log {
        fn new() -> Self {
            Log {
                calls: Vec::new(),
                size: (100, 100),
                factor: 1.0,
                resize_after: Some(0),
                pending: None,
            }
        }

        fn frame(&mut self) {
            self.calls.push("frame".into());
            if let Some((size, left)) = self.pending.as_mut() {
                if *left <= 1 {
                    self.size = *size;
                    self.pending = None;
                } else {
                    *left -= 1;
                }
            }
        }
    }

    impl Stage for Log {
        fn view(&self) -> StageView {
            StageView {
                size: self.size,
                scale_factor: self.factor,
                quit: false,
            }
        }
        fn send(&mut self, event: &Input) {
            self.calls.push(format!("{event:?}"));
        }
        fn request_size(&mut self, size: (u32, u32)) -> anyhow::Result<()> {
            self.calls.push(format!("resize {}x{}", size.0, size.1));
            match self.resize_after {
                Some(0) => self.size = size,
                Some(n) => self.pending = Some((size, n)),
                None => {}
            }
            Ok(())
        }
        fn still(&mut self) -> RgbaImage {
            self.calls.push("still".into());
            RgbaImage::new(1, 1)
        }
    }

    /// Plays `script` to its end; returns how it ended.
    fn play(
        script: &str,
        tail: Option<u32>,
        screenshot: Option<PathBuf>,
        log: &mut Log,
    ) -> anyhow::Result<Next> {
        let steps = parse_script(script).expect("test script parses");
        let mut player = Player::new(steps, tail, screenshot);
        for _ in 0..1000 {
            let next = player.next(log)?;
            if next != Next::Frame {
                assert!(!player.busy(), "{next:?} with work left");
                return Ok(next);
            }
            log.frame();
            player.drawn();
        }
        panic!("the player never ended: {:?}", log.calls);
    }

    #[test]
    fn steps_run_in_order_and_frames_wait() {
        let mut log = Log::new();
        let end = play("key a; frames 2; move 3 4", Some(1), None, &mut log).unwrap();
        assert_eq!(end, Next::End);
        assert_eq!(
            log.calls,
            [
                "KeyPress(Char('a'))",
                "KeyRelease(Char('a'))",
                "frame",
                "frame",
                "CursorMoved { x: 3.0, y: 4.0 }",
                "frame",
            ]
        );
    }

    #[test]
    fn without_a_tail_the_run_idles_after_the_script() {
        let mut log = Log::new();
        assert_eq!(play("frames 1", None, None, &mut log).unwrap(), Next::Idle);
        assert_eq!(log.calls, ["frame"]);
    }

    #[test]
    fn a_screenshot_waits_for_the_first_frame_then_shows_the_state_now() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
        let script = format!(
            "screenshot {}; key x; screenshot {}",
            a.display(),
            b.display()
        );
        let mut log = Log::new();
        play(&script, Some(0), None, &mut log).unwrap();
        // The key's effect is in the second picture: a still is rendered after it, not the last
        // frame read back.
        assert_eq!(
            log.calls,
            [
                "frame",
                "still",
                "KeyPress(Char('x'))",
                "KeyRelease(Char('x'))",
                "still"
            ]
        );
        assert!(a.is_file() && b.is_file());
    }

    #[test]
    fn the_run_screenshot_comes_after_the_tail_frames() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.png");
        let mut log = Log::new();
        play("key a", Some(2), Some(out.clone()), &mut log).unwrap();
        assert_eq!(&log.calls[2..], ["frame", "frame", "still"]);
        assert!(out.is_file());
    }

    #[test]
    fn command_line_runs_end_after_frames_or_a_screenshot() {
        let options = |frames, screenshot: Option<&str>| RunOptions {
            frames,
            screenshot: screenshot.map(PathBuf::from),
            ..RunOptions::default()
        };
        assert_eq!(Player::for_run(&options(None, None), true).tail, Some(1));
        assert_eq!(Player::for_run(&options(None, None), false).tail, None);
        assert_eq!(
            Player::for_run(&options(None, Some("x.png")), false).tail,
            Some(1)
        );
        assert_eq!(
            Player::for_run(&options(Some(5), None), false).tail,
            Some(5)
        );
    }

    #[test]
    fn a_resize_waits_until_granted_and_is_scaled() {
        let mut log = Log::new();
        log.factor = 2.0;
        log.resize_after = Some(3);
        play("resize 30 20; click 1 2", Some(0), None, &mut log).unwrap();
        assert_eq!(log.size, (60, 40));
        assert_eq!(
            log.calls[..5],
            [
                "resize 60x40",
                "frame",
                "frame",
                "frame",
                "CursorMoved { x: 2.0, y: 4.0 }"
            ]
        );
    }

    #[test]
    fn a_resize_never_granted_is_an_error_not_a_hang() {
        let mut log = Log::new();
        log.resize_after = None;
        let e = play("resize 30 20", Some(0), None, &mut log).unwrap_err();
        assert!(
            e.to_string().contains("did not resize the window to 30x20"),
            "{e}"
        );
    }
}
