//! Monkey runs: a few hundred random input steps against an exercise, replayable by their seed;
//! after each, the lab's own check that what it steers by stays finite and sane.

use super::{control_switches, run, Exercise, Step, TestRun};
use crate::input::{Control, Input, Key, MouseButton};

/// A value whose numbers an exercise uploads or steers by, so each must stay finite.
pub trait Finite {
    /// Whether every number in it is finite (not NaN, not infinite).
    fn all_finite(&self) -> bool;
}

macro_rules! finite_by_is_finite {
($($t:ty),*) => {$(
    impl Finite for $t {
        fn all_finite(&self) -> bool {
            self.is_finite()
        }
    }
)*};
}
finite_by_is_finite!(
    f32,
    f64,
    glam::Vec2,
    glam::Vec3,
    glam::Vec4,
    glam::Quat,
    glam::Mat3,
    glam::Mat4
);

impl<T: Finite> Finite for [T] {
    fn all_finite(&self) -> bool {
        self.iter().all(Finite::all_finite)
    }
}

impl<T: Finite> Finite for Vec<T> {
    fn all_finite(&self) -> bool {
        self.as_slice().all_finite()
    }
}

impl Finite for crate::scene::Transform {
    fn all_finite(&self) -> bool {
        self.position.all_finite() && self.orientation.all_finite() && self.scale.all_finite()
    }
}

impl Finite for crate::scene::Camera {
    fn all_finite(&self) -> bool {
        self.transform.all_finite()
            && [self.half_height, self.near, self.far].all_finite()
            && self.view_matrix().all_finite()
    }
}

impl Finite for crate::scene::Light {
    fn all_finite(&self) -> bool {
        self.transform.all_finite() && [self.ambient, self.diffuse, self.specular].all_finite()
    }
}

/// `Err` naming `what` and showing its value when one of its numbers is NaN or infinite: the
/// brick of a lab's monkey check (`finite("camera", &lab.camera)?`).
pub fn finite<T: Finite + std::fmt::Debug + ?Sized>(what: &str, value: &T) -> Result<(), String> {
    if value.all_finite() {
        Ok(())
    } else {
        Err(format!("{what} is not finite: {value:?}"))
    }
}

/// `Err(what)` unless `ok`: a lab's own sanity rule in a monkey check.
pub fn sane(ok: bool, what: impl FnOnce() -> String) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(what())
    }
}

/// Drawable size a monkey run starts at and comes back to: small, so its frames are cheap.
pub const MONKEY_SIZE: (u32, u32) = (160, 120);

/// Most frames the steps of one monkey run render (held keys, drags and waits share them).
pub const MONKEY_FRAMES: u32 = 240;

/// The keys a list of controls names, read as the soak reads them ([`control_switches`]):
/// `W/S`, `1..9, 0`, `M / Shift+M`, `arrows, +/-`, `Tab / middle click`. Esc and F12 are left out,
/// as a monkey must not quit the run or write files.
pub fn keys_of(controls: &[Control]) -> Vec<Key> {
    let mut keys = Vec::new();
    let pressed = controls
        .iter()
        .flat_map(|c| control_switches(c.keys, MONKEY_SIZE))
        .flatten()
        .filter_map(|input| match input {
            Input::KeyPress(k) => Some(k),
            _ => None,
        });
    for k in pressed {
        if !matches!(k, Key::Escape | Key::F(12)) && !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys
}

/// splitmix64: a few lines of deterministic randomness, so a seed replays the same steps on every
/// machine without a dependency.
struct MonkeyRng(u64);

impl MonkeyRng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`).
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }

    fn chance(&mut self, percent: u64) -> bool {
        self.below(100) < percent
    }

    fn pick<T: Copy>(&mut self, from: &[T]) -> T {
        from[self.below(from.len() as u64) as usize]
    }

    /// Uniform in `[lo, hi)`.
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (self.next() >> 11) as f64 / (1u64 << 53) as f64 * (hi - lo)
    }
}

/// One random action of a monkey: a few steps meant together (a click, a drag, a held key).
struct Action {
    what: &'static str,
    steps: Vec<Step>,
}

/// What the actions of a monkey run are drawn from, with the state that shapes the next one.
struct Monkey {
    rng: MonkeyRng,
    lab_keys: Vec<Key>,
    size: (u32, u32),
    frames_left: u32,
}

impl Monkey {
    /// Keys beyond a lab's own: a lab must ignore what it does not list, not fall over it.
    const OTHER_KEYS: &'static [Key] = &[
        Key::Char('a'),
        Key::Char('j'),
        Key::Char('q'),
        Key::Char('y'),
        Key::Char('5'),
        Key::Char('9'),
        Key::Space,
        Key::Plus,
        Key::Minus,
        Key::Enter,
        Key::Tab,
        Key::Backspace,
        Key::Shift,
        Key::F(1),
        Key::F(5),
        Key::Left,
        Key::Right,
        Key::Up,
        Key::Down,
    ];

    /// Odd drawable sizes a resize goes to, 1x1 first, and the start size to come back to.
    const SIZES: &'static [(u32, u32)] = &[
        (1, 1),
        (1, 120),
        (160, 1),
        (2, 3),
        (37, 23),
        (240, 180),
        MONKEY_SIZE,
        MONKEY_SIZE,
        MONKEY_SIZE,
    ];

    fn key(&mut self) -> Key {
        if !self.lab_keys.is_empty() && self.rng.chance(75) {
            self.rng.pick(&self.lab_keys)
        } else {
            self.rng.pick(Self::OTHER_KEYS)
        }
    }

    /// Up to `n` frames from what the run may still render (none once it is spent).
    fn frames(&mut self, n: u32) -> Option<Step> {
        let n = n.min(self.frames_left);
        self.frames_left -= n;
        (n > 0).then_some(Step::Frames(n))
    }

    /// A position inside the drawable, often on its edges and corners; `outside` lets it stray a
    /// few pixels beyond, as a window reports the cursor during a drag past its border.
    fn position(&mut self, outside: bool) -> (f64, f64) {
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        let coordinate = |rng: &mut MonkeyRng, extent: f64| match rng.below(10) {
            0 | 1 => 0.0,
            2 | 3 => extent - 1.0,
            4 => extent - 0.01,
            5 if outside => rng.range(-6.0, 0.0),
            6 if outside => rng.range(extent, extent + 6.0),
            _ => rng.range(0.0, extent),
        };
        let x = coordinate(&mut self.rng, w);
        let y = coordinate(&mut self.rng, h);
        (x, y)
    }

    fn button(&mut self) -> MouseButton {
        match self.rng.below(10) {
            0..=5 => MouseButton::Left,
            6..=8 => MouseButton::Right,
            _ => MouseButton::Middle,
        }
    }

    fn action(&mut self) -> Action {
        let mut steps = Vec::new();
        let what = match self.rng.below(100) {
            0..=21 => {
                let k = self.key();
                steps.push(Step::Event(Input::KeyPress(k)));
                steps.push(Step::Event(Input::KeyRelease(k)));
                "key"
            }
            22..=33 => {
                // Held over frames, sometimes with Shift (the labs' `Shift+M`).
                let k = self.key();
                let shift = self.rng.chance(25);
                if shift {
                    steps.push(Step::Event(Input::KeyPress(Key::Shift)));
                }
                steps.push(Step::Event(Input::KeyPress(k)));
                let n = 2 + self.rng.below(7) as u32;
                steps.extend(self.frames(n));
                steps.push(Step::Event(Input::KeyRelease(k)));
                if shift {
                    steps.push(Step::Event(Input::KeyRelease(Key::Shift)));
                }
                "held key"
            }
            34..=48 => {
                let (x, y) = self.position(false);
                let button = self.button();
                steps.push(Step::Event(Input::CursorMoved { x, y }));
                steps.push(Step::Event(Input::MousePress { button, x, y }));
                steps.push(Step::Event(Input::MouseRelease { button, x, y }));
                "click"
            }
            49..=58 => {
                let (mut x, mut y) = self.position(false);
                let button = self.button();
                steps.push(Step::Event(Input::CursorMoved { x, y }));
                steps.push(Step::Event(Input::MousePress { button, x, y }));
                for i in 0..2 + self.rng.below(5) {
                    let (nx, ny) = self.position(true);
                    steps.push(Step::Event(Input::CursorMoved { x: nx, y: ny }));
                    steps.push(Step::Event(Input::MouseMotion {
                        dx: nx - x,
                        dy: ny - y,
                    }));
                    (x, y) = (nx, ny);
                    if i == 0 {
                        steps.extend(self.frames(1));
                    }
                }
                steps.push(Step::Event(Input::MouseRelease { button, x, y }));
                "drag"
            }
            59..=68 => {
                // Mostly hand-sized motion, now and then a flick far past any pitch limit.
                let reach = if self.rng.chance(15) { 1e4 } else { 300.0 };
                let (dx, dy) = (self.rng.range(-reach, reach), self.rng.range(-reach, reach));
                steps.push(Step::Event(Input::MouseMotion { dx, dy }));
                "mouse motion"
            }
            69..=73 => {
                let (x, y) = self.position(true);
                steps.push(Step::Event(Input::CursorMoved { x, y }));
                "cursor move"
            }
            74..=81 => {
                let dy = self
                    .rng
                    .pick(&[1.0, -1.0, 3.0, -3.0, 0.25, -0.5, 20.0, -20.0]);
                steps.push(Step::Event(Input::Scroll { dy }));
                "scroll"
            }
            82..=86 => {
                self.size = self.rng.pick(Self::SIZES);
                steps.push(Step::Resize(self.size.0, self.size.1));
                "resize"
            }
            _ => {
                let n = 1 + self.rng.below(4) as u32;
                steps.extend(self.frames(n));
                "frames"
            }
        };
        Action { what, steps }
    }
}

/// The actions of monkey run `seed` for an exercise with `controls`: `steps` random ones, then a
/// resize back to [`MONKEY_SIZE`] and a frame, so every run ends drawing at a normal size.
fn monkey_actions(seed: u64, steps: usize, controls: &[Control]) -> Vec<Action> {
    let mut monkey = Monkey {
        rng: MonkeyRng(seed),
        lab_keys: keys_of(controls),
        size: MONKEY_SIZE,
        frames_left: MONKEY_FRAMES,
    };
    let mut actions: Vec<Action> = (0..steps).map(|_| monkey.action()).collect();
    actions.push(Action {
        what: "back to the start size",
        steps: vec![Step::Resize(MONKEY_SIZE.0, MONKEY_SIZE.1), Step::Frames(1)],
    });
    actions
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".into())
}

/// Plays `steps` random actions on `E` headless at [`MONKEY_SIZE`]: key taps and keys held over
/// frames (the keys `E::CONTROLS` names, see [`keys_of`], and others), clicks and drags of every
/// button at positions inside and on the edges of the drawable, relative mouse motion, scrolls,
/// resizes down to 1x1 and back, waits; at most [`MONKEY_FRAMES`] frames in all. After every
/// action the run must have made no GL error and `check` (the lab's own rules: its camera and
/// lights finite, its raster state sane) must pass.
///
/// The same `seed` plays the same actions. A panic of the exercise, a GL error or a failed check
/// prints every action up to it on stderr and panics with the seed, the action and the problem.
/// Returns the run after its last frame, or `None` where [`run`] skips (no OpenGL, `CI` unset).
pub fn monkey<E: Exercise>(
    seed: u64,
    steps: usize,
    check: impl Fn(&TestRun<E>) -> Result<(), String>,
) -> Option<TestRun<E>> {
    use std::panic::{catch_unwind, AssertUnwindSafe};
    let actions = monkey_actions(seed, steps, E::CONTROLS);
    let mut run = run::<E>(Some(MONKEY_SIZE), "")?;
    for (i, action) in actions.iter().enumerate() {
        let played = catch_unwind(AssertUnwindSafe(|| {
            action.steps.iter().try_for_each(|s| run.apply(s))
        }));
        let problem = match played {
            Err(payload) => Some(format!("the exercise panicked: {}", panic_text(&*payload))),
            Ok(Err(e)) => Some(format!("a step failed: {e:#}")),
            Ok(Ok(())) if run.gl_errors() > 0 => Some(format!("{} GL errors", run.gl_errors())),
            Ok(Ok(())) => catch_unwind(AssertUnwindSafe(|| check(&run)))
                .unwrap_or_else(|payload| {
                    Err(format!("the check panicked: {}", panic_text(&*payload)))
                })
                .err(),
        };
        if let Some(problem) = problem {
            eprintln!(
                "monkey of {} with seed {seed}, its actions up to the failure:",
                E::TITLE
            );
            for (j, a) in actions[..=i].iter().enumerate() {
                eprintln!("  {j:4} {}: {:?}", a.what, a.steps);
            }
            panic!(
            "monkey of {} failed with seed {seed} ({steps} steps) at action {i} ({}: {:?}): {problem}\n  replay: testing::monkey::<_>({seed}, {steps}, check); the actions are listed above",
            E::TITLE,
            action.what,
            action.steps
        );
        }
    }
    Some(run)
}

#[cfg(test)]
mod monkey_tests {
    use super::*;

    #[test]
    fn keys_come_from_the_ways_labs_write_them() {
        let controls = [
            Control {
                keys: "W/S",
                action: "",
            },
            Control {
                keys: "1..3, 0",
                action: "",
            },
            Control {
                keys: "M / Shift+M",
                action: "",
            },
            Control {
                keys: "arrows, +/-",
                action: "",
            },
            Control {
                keys: "Tab / middle click",
                action: "",
            },
            Control {
                keys: "Esc",
                action: "",
            },
        ];
        use Key::*;
        assert_eq!(
            keys_of(&controls),
            [
                Char('w'),
                Char('s'),
                Char('1'),
                Char('2'),
                Char('3'),
                Char('0'),
                Char('m'),
                Shift,
                Left,
                Right,
                Up,
                Down,
                Plus,
                Minus,
                Tab
            ]
        );
    }

    #[test]
    fn a_seed_replays_the_same_actions_within_the_frame_budget() {
        let controls = [Control {
            keys: "W/A/S/D",
            action: "",
        }];
        let a = monkey_actions(7, 300, &controls);
        let b = monkey_actions(7, 300, &controls);
        let steps = |actions: &[Action]| {
            actions
                .iter()
                .flat_map(|a| a.steps.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(steps(&a), steps(&b));
        assert_ne!(steps(&a), steps(&monkey_actions(8, 300, &controls)));
        let frames: u32 = steps(&a)
            .iter()
            .map(|s| if let Step::Frames(n) = s { *n } else { 0 })
            .sum();
        assert!(frames <= MONKEY_FRAMES + 1, "{frames} frames");
        assert!(steps(&a).contains(&Step::Resize(1, 1)));
        assert!(steps(&a).contains(&Step::Event(Input::KeyPress(Key::Char('a')))));
    }

    #[test]
    fn finite_names_what_is_not() {
        assert!(finite("v", &glam::Vec3::ONE).is_ok());
        let e = finite("camera position", &glam::Vec3::new(0.0, f32::NAN, 1.0)).unwrap_err();
        assert!(e.contains("camera position") && e.contains("NaN"), "{e}");
        assert!(finite(
            "m",
            &glam::Mat4::from_scale(glam::Vec3::splat(f32::INFINITY))
        )
        .is_err());
    }
}
