//! Live GL objects and soak runs: many frames of one exercise with every control switched,
//! checked for growing memory, growing GL object counts and GL errors.

use super::{run, Exercise};

/// The GL names probed by [`GlObjectCounts::probe`]: 1 to this, for each kind of object.
///
/// Mesa hands out the lowest free name, so the highest live name stays near the most objects a
/// context ever held at once (a lab holds tens). 65,536 also covers a leak of one object per frame
/// through a whole 10,000-frame soak on a driver that never reuses names, and probing every kind
/// up to it takes a few tens of milliseconds, so it is cheap enough to do twice per soak.
pub const PROBED_GL_NAMES: u32 = 65_536;

/// Live GL objects of one context, by kind, counted with `glIs*` on every name up to
/// [`PROBED_GL_NAMES`] rather than through our wrappers, so an object that a wrapper forgot (or
/// code that bypassed the wrappers) still counts. A name that was generated but never bound is
/// no object yet in GL's sense and is not counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GlObjectCounts {
    /// Buffer objects (vertex, index, uniform, ...).
    pub buffers: u32,
    /// Textures of every target.
    pub textures: u32,
    /// Vertex array objects.
    pub vertex_arrays: u32,
    /// Framebuffer objects.
    pub framebuffers: u32,
    /// Renderbuffers (depth attachments of offscreen targets).
    pub renderbuffers: u32,
    /// Linked or unlinked program objects.
    pub programs: u32,
    /// Shader objects (a compiled stage left undeleted after linking is a leak too).
    pub shaders: u32,
}

impl GlObjectCounts {
    /// Probes the context current on this thread. `proc_address` finds `glIsVertexArray`, which
    /// glow does not wrap; without it vertex arrays count as 0.
    pub fn probe(
        gl: &glow::Context,
        proc_address: impl Fn(&std::ffi::CStr) -> *const std::ffi::c_void,
    ) -> Self {
        use glow::HasContext;
        use std::num::NonZeroU32;
        type IsVertexArray = unsafe extern "system" fn(u32) -> u8;
        let is_vertex_array = proc_address(c"glIsVertexArray");
        let is_vertex_array: Option<IsVertexArray> = (!is_vertex_array.is_null())
            // SAFETY: the driver's glIsVertexArray has exactly this C signature.
            .then(|| unsafe {
                std::mem::transmute::<*const std::ffi::c_void, IsVertexArray>(is_vertex_array)
            });
        let mut counts = GlObjectCounts::default();
        for n in (1..=PROBED_GL_NAMES).filter_map(NonZeroU32::new) {
            // SAFETY: glIs* accept any name and only answer whether it is an object of that kind.
            unsafe {
                counts.buffers += u32::from(gl.is_buffer(glow::NativeBuffer(n)));
                counts.textures += u32::from(gl.is_texture(glow::NativeTexture(n)));
                counts.framebuffers += u32::from(gl.is_framebuffer(glow::NativeFramebuffer(n)));
                counts.renderbuffers += u32::from(gl.is_renderbuffer(glow::NativeRenderbuffer(n)));
                counts.programs += u32::from(gl.is_program(glow::NativeProgram(n)));
                counts.shaders += u32::from(gl.is_shader(glow::NativeShader(n)));
                if let Some(f) = is_vertex_array {
                    counts.vertex_arrays += u32::from(f(n.get()) != 0);
                }
            }
        }
        counts
    }

    /// The larger of `self` and `other`, kind by kind.
    pub fn max_each(&self, other: &GlObjectCounts) -> GlObjectCounts {
        GlObjectCounts {
            buffers: self.buffers.max(other.buffers),
            textures: self.textures.max(other.textures),
            vertex_arrays: self.vertex_arrays.max(other.vertex_arrays),
            framebuffers: self.framebuffers.max(other.framebuffers),
            renderbuffers: self.renderbuffers.max(other.renderbuffers),
            programs: self.programs.max(other.programs),
            shaders: self.shaders.max(other.shaders),
        }
    }

    /// The kinds of which `self` holds more than `before`, with both numbers, e.g.
    /// `["buffers 14 -> 1014"]`; empty when nothing grew.
    pub fn grown_since(&self, before: &GlObjectCounts) -> Vec<String> {
        let pairs = [
            ("buffers", before.buffers, self.buffers),
            ("textures", before.textures, self.textures),
            ("vertex arrays", before.vertex_arrays, self.vertex_arrays),
            ("framebuffers", before.framebuffers, self.framebuffers),
            ("renderbuffers", before.renderbuffers, self.renderbuffers),
            ("programs", before.programs, self.programs),
            ("shaders", before.shaders, self.shaders),
        ];
        pairs
            .iter()
            .filter(|(_, b, a)| a > b)
            .map(|(kind, b, a)| format!("{kind} {b} -> {a}"))
            .collect()
    }
}

impl std::fmt::Display for GlObjectCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} buffers, {} textures, {} vertex arrays, {} framebuffers, {} renderbuffers, {} programs, {} shaders",
            self.buffers,
            self.textures,
            self.vertex_arrays,
            self.framebuffers,
            self.renderbuffers,
            self.programs,
            self.shaders
        )
    }
}

/// How many frames a soak renders: `IRG_SOAK_FRAMES`, 10,000 when unset.
pub const SOAK_FRAMES_ENV: &str = "IRG_SOAK_FRAMES";
/// The frame after which a soak takes its baseline: `IRG_SOAK_BASELINE`, when unset 1,000 or a
/// third of the frames, whichever is less, so that a shorter soak still has its warm-up behind it.
pub const SOAK_BASELINE_ENV: &str = "IRG_SOAK_BASELINE";
/// How much resident memory may grow from the baseline to the end of a soak.
pub const SOAK_RSS_GROWTH: f64 = 0.05;
/// A different allowed growth (a fraction, e.g. `0.25`): `IRG_SOAK_RSS_GROWTH`. A short soak
/// needs more room, because llvmpipe compiles and keeps a shader variant for each combination of
/// state it meets for the first time, and a short baseline comes before many of them.
pub const SOAK_RSS_GROWTH_ENV: &str = "IRG_SOAK_RSS_GROWTH";

/// The allowed growth of resident memory: [`SOAK_RSS_GROWTH_ENV`], else [`SOAK_RSS_GROWTH`].
fn rss_growth() -> f64 {
    match std::env::var(SOAK_RSS_GROWTH_ENV) {
        Ok(v) => v
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|g| g.is_finite() && *g >= 0.0)
            .unwrap_or_else(|| panic!("{SOAK_RSS_GROWTH_ENV}={v} is not a fraction such as 0.25")),
        Err(_) => SOAK_RSS_GROWTH,
    }
}

/// What a soak measured (see [`soak`]).
#[derive(Debug, Clone)]
pub struct SoakReport {
    /// Frames rendered.
    pub frames: u32,
    /// The frame after which the baseline was taken.
    pub baseline_frame: u32,
    /// Resident memory in bytes after the baseline frame (`None` where the system has no
    /// `/proc/self/statm`).
    pub rss_baseline: Option<u64>,
    /// The most resident memory of the samples up to the baseline frame: what the end is held to.
    pub rss_baseline_peak: Option<u64>,
    /// Resident memory in bytes after the last frame.
    pub rss_end: Option<u64>,
    /// Live GL objects after the baseline frame.
    pub objects_baseline: GlObjectCounts,
    /// Per kind, the most live GL objects of the samples up to the baseline frame.
    pub objects_baseline_peak: GlObjectCounts,
    /// Live GL objects after the last frame.
    pub objects_end: GlObjectCounts,
    /// Mean wall time per frame after the baseline, in milliseconds.
    pub ms_per_frame: f64,
}

/// Resident memory of this process in bytes, from `/proc/self/statm`.
#[cfg(target_os = "linux")]
fn resident_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    // The check is a ratio, so only the printed figure depends on the page size being 4 KiB.
    Some(pages * 4096)
}

#[cfg(not(target_os = "linux"))]
fn resident_bytes() -> Option<u64> {
    None
}

fn env_count(name: &str) -> Option<u32> {
    let value = std::env::var(name).ok()?;
    Some(
        value
            .trim()
            .replace(['_', ','], "")
            .parse()
            .unwrap_or_else(|_| panic!("{name}={value} is not a whole number")),
    )
}

/// The inputs of one switch of a control line, for each switch the line names: `"R / G / B"`
/// gives three key presses, `"1..9, 0"` ten, `"arrows, +/-"` six, `"M / Shift+M"` M and M with
/// Shift held, `"left click"` a click. `"mouse"` gives nothing (the soak's camera motion moves
/// the mouse every frame). A line it cannot read panics, so a new kind of control line is
/// noticed rather than silently left out of the soak.
pub fn control_switches(keys: &str, size: (u32, u32)) -> Vec<Vec<crate::input::Input>> {
    use crate::input::{Input, Key, MouseButton};
    let mut text = keys.to_ascii_lowercase();
    let mut out = Vec::new();
    let (x, y) = (f64::from(size.0) * 0.4, f64::from(size.1) * 0.6);
    for (phrase, button) in [
        ("left click", MouseButton::Left),
        ("right click", MouseButton::Right),
        ("middle click", MouseButton::Middle),
    ] {
        if text.contains(phrase) {
            text = text.replace(phrase, " ");
            out.push(vec![
                Input::CursorMoved { x, y },
                Input::MousePress { button, x, y },
                Input::MouseRelease { button, x, y },
            ]);
        }
    }
    let press = |k: Key| vec![Input::KeyPress(k), Input::KeyRelease(k)];
    fn unreadable<T>(keys: &str) -> T {
        panic!("soak: cannot read the control keys `{keys}`")
    }
    for token in text
        .split(|c: char| c == '/' || c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
    {
        match token {
            "mouse" => {}
            "arrows" => out.extend([Key::Left, Key::Right, Key::Up, Key::Down].map(press)),
            t if t.len() > 1 && t.contains('+') => {
                // A chord such as shift+m: the modifiers are held around the last key.
                let parts: Vec<Key> = t
                    .split('+')
                    .map(|p| Key::parse(p).unwrap_or_else(|| unreadable(keys)))
                    .collect();
                let (last, held) = parts.split_last().unwrap_or_else(|| unreadable(keys));
                let mut chord: Vec<Input> = held.iter().map(|&k| Input::KeyPress(k)).collect();
                chord.extend(press(*last));
                chord.extend(held.iter().rev().map(|&k| Input::KeyRelease(k)));
                out.push(chord);
            }
            t if t.contains("..") || (t.len() == 3 && t.as_bytes()[1] == b'-') => {
                let (a, b) = t
                    .split_once("..")
                    .or_else(|| t.split_once('-'))
                    .unwrap_or_else(|| unreadable(keys));
                let (Some(a), Some(b)) = (a.chars().next(), b.chars().next()) else {
                    unreadable(keys)
                };
                for c in a..=b {
                    out.push(press(
                        Key::parse(&c.to_string()).unwrap_or_else(|| unreadable(keys)),
                    ));
                }
            }
            t => out.push(press(Key::parse(t).unwrap_or_else(|| unreadable(keys)))),
        }
    }
    out
}

/// Runs `E` headless at `size` after `setup` (an input script) for [`SOAK_FRAMES_ENV`] frames,
/// switching every control of `E::CONTROLS` in turn (one switch every few frames, cycling over
/// the run), moving the cursor every frame and, for labs with the fly camera (a `mouse` control),
/// flying it back and forth and turning it. Then asserts that resident memory after the last
/// frame is within [`SOAK_RSS_GROWTH`] of that up to the baseline frame (its peak over samples
/// every 50 frames; Linux only, elsewhere the memory check is skipped and says so), that no kind
/// of live GL object outnumbers its peak up to the baseline at the end, and that no GL error was
/// reported. Prints the figures and returns them;
/// `None` when there is no OpenGL here and `CI` is unset (as [`run`]).
pub fn soak<E: Exercise>(size: (u32, u32), setup: &str) -> Option<SoakReport> {
    use crate::input::{Input, Key};
    let frames = env_count(SOAK_FRAMES_ENV).unwrap_or(10_000);
    let baseline_frame = env_count(SOAK_BASELINE_ENV).unwrap_or((frames / 3).min(1_000));
    assert!(
        baseline_frame >= 1 && baseline_frame < frames,
        "soak: the baseline frame ({baseline_frame}) must lie between 1 and the frame count ({frames})"
    );
    let switches: Vec<(&str, Vec<Input>)> = E::CONTROLS
        .iter()
        .flat_map(|c| {
            control_switches(c.keys, size)
                .into_iter()
                .map(move |inputs| (c.keys, inputs))
        })
        .collect();
    let flies = E::CONTROLS.iter().any(|c| c.keys == "mouse");
    // Often enough that every switch happens many times even in a short soak, rarely enough that
    // the frames between show what each state draws (and allocates).
    const SWITCH_EVERY: u32 = 7;
    // Each leg of the flight is held this long and undone by the next, so the camera stays near
    // the scene instead of flying off for 10,000 frames.
    const LEG: u32 = 45;
    // The state at the baseline frame and at the end differs (a toggle pressed once more, a shadow
    // map at another resolution), so the end is held to the peak of samples up to the baseline,
    // which have seen each state of the switch cycle, not to the one state the baseline frame is in.
    const SAMPLE_EVERY: u32 = 50;
    let legs = [
        Key::Char('w'),
        Key::Char('s'),
        Key::Char('a'),
        Key::Char('d'),
        Key::Char('e'),
        Key::Char('q'),
    ];

    let mut run = run::<E>(Some(size), setup)?;
    let mut held: Option<Key> = None;
    let mut first_error: Option<(u32, String)> = None;
    let mut last_switch = "";
    let mut baseline = None;
    let (mut rss_peak, mut objects_peak) = (None::<u64>, GlObjectCounts::default());
    let mut timer = std::time::Instant::now();
    for frame in 1..=frames {
        let mut inputs = Vec::new();
        let t = f64::from(frame);
        inputs.push(Input::CursorMoved {
            x: f64::from(size.0) * (0.5 + 0.4 * (t * 0.013).sin()),
            y: f64::from(size.1) * (0.5 + 0.4 * (t * 0.017).cos()),
        });
        if flies {
            let leg = legs[(frame / LEG) as usize % legs.len()];
            if held != Some(leg) {
                inputs.extend(held.map(Input::KeyRelease));
                inputs.push(Input::KeyPress(leg));
                held = Some(leg);
            }
            inputs.push(Input::MouseMotion {
                dx: 6.0 * (t * 0.021).sin(),
                dy: 4.0 * (t * 0.029).cos(),
            });
        }
        if !switches.is_empty() && frame % SWITCH_EVERY == 0 {
            let (keys, switch) = &switches[(frame / SWITCH_EVERY) as usize % switches.len()];
            last_switch = keys;
            inputs.extend(switch.iter().cloned());
        }
        for input in &inputs {
            run.run.send(input);
        }
        run.frame();
        if first_error.is_none() && run.gl_errors() > 0 {
            first_error = Some((frame, last_switch.to_string()));
        }
        if frame <= baseline_frame && (frame % SAMPLE_EVERY == 0 || frame == baseline_frame) {
            let (rss, objects) = (resident_bytes(), run.live_gl_objects());
            rss_peak = rss_peak.max(rss);
            objects_peak = objects_peak.max_each(&objects);
            if frame == baseline_frame {
                baseline = Some((rss, objects));
                timer = std::time::Instant::now();
            }
        }
    }
    let elapsed = timer.elapsed();
    let rss_end = resident_bytes();
    let objects_end = run.live_gl_objects();
    let (rss_baseline, objects_baseline) = baseline.expect("the baseline frame lies in the run");
    let report = SoakReport {
        frames,
        baseline_frame,
        rss_baseline,
        rss_baseline_peak: rss_peak,
        rss_end,
        objects_baseline,
        objects_baseline_peak: objects_peak,
        objects_end,
        ms_per_frame: elapsed.as_secs_f64() * 1000.0 / f64::from(frames - baseline_frame),
    };
    let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
    println!(
        "soak {} at {}x{}: {frames} frames, {} switches of {} control lines, {:.2} ms/frame",
        E::TITLE,
        size.0,
        size.1,
        switches.len(),
        E::CONTROLS.len(),
        report.ms_per_frame
    );
    match (rss_baseline, rss_peak, rss_end) {
        (Some(b), Some(p), Some(e)) => println!(
            "  RSS after frame {baseline_frame}: {:.1} MiB (peak up to it {:.1} MiB), at the end: {:.1} MiB ({:+.2} % of the peak)",
            mib(b),
            mib(p),
            mib(e),
            (e as f64 / p as f64 - 1.0) * 100.0
        ),
        _ => println!("  memory check skipped: no /proc/self/statm on this system"),
    }
    println!("  GL objects after frame {baseline_frame}: {objects_baseline}");
    println!("  GL objects, peak up to it: {objects_peak}");
    println!("  GL objects at the end:  {objects_end}");
    if let Some((frame, keys)) = &first_error {
        run.expect_gl_errors();
        panic!(
            "soak {}: {} GL error(s), the first by frame {frame} (last switch: `{keys}`); RUST_LOG=debug shows them",
            E::TITLE,
            run.gl_errors()
        );
    }
    let grown = objects_end.grown_since(&objects_peak);
    assert!(
        grown.is_empty(),
        "soak {}: live GL objects grew from the peak up to frame {baseline_frame} to frame {frames}: {}",
        E::TITLE,
        grown.join(", ")
    );
    if let (Some(b), Some(e)) = (rss_peak, rss_end) {
        let growth = rss_growth();
        assert!(
            e as f64 <= b as f64 * (1.0 + growth),
            "soak {}: resident memory grew from a peak of {:.1} MiB up to frame {baseline_frame} to {:.1} MiB after frame {frames}, more than {} %",
            E::TITLE,
            mib(b),
            mib(e),
            growth * 100.0
        );
    }
    Some(report)
}

#[cfg(test)]
mod soak_tests {
    use super::*;
    use crate::input::{Input, Key, MouseButton};

    fn keys_of(switches: &[Vec<Input>]) -> Vec<Key> {
        switches
            .iter()
            .filter_map(|s| match s.last() {
                Some(Input::KeyRelease(k)) => Some(*k),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn control_lines_become_switches() {
        let size = (100, 100);
        assert_eq!(
            keys_of(&control_switches("R / G / B", size)),
            [Key::Char('r'), Key::Char('g'), Key::Char('b')]
        );
        assert_eq!(control_switches("1..9, 0", size).len(), 10);
        assert_eq!(
            keys_of(&control_switches("arrows, +/-", size)),
            [
                Key::Left,
                Key::Right,
                Key::Up,
                Key::Down,
                Key::Plus,
                Key::Minus
            ]
        );
        assert_eq!(
            keys_of(&control_switches("Plus/Minus", size)),
            [Key::Plus, Key::Minus]
        );
        let chord = &control_switches("M / Shift+M", size)[1];
        assert_eq!(chord.first(), Some(&Input::KeyPress(Key::Shift)));
        assert_eq!(chord.last(), Some(&Input::KeyRelease(Key::Shift)));
        let tab = control_switches("Tab / middle click", size);
        assert_eq!(tab.len(), 2);
        assert!(matches!(
            tab[0][1],
            Input::MousePress {
                button: MouseButton::Middle,
                ..
            }
        ));
        assert_eq!(keys_of(&tab), [Key::Tab]);
        assert!(control_switches("mouse", size).is_empty());
        assert_eq!(keys_of(&control_switches("0 1 2 3", size)).len(), 4);
    }

    #[test]
    #[should_panic(expected = "cannot read the control keys")]
    fn an_unreadable_control_line_is_noticed() {
        control_switches("Ctrl-wheel", (10, 10));
    }
}
