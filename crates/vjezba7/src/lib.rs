//! Lab 7: Bezier curves. The user flies the camera (as in lab 5a) and adds control points at the
//! camera's position; after each point the control polygon (black), the approximating Bezier curve
//! of all points (purple) and the interpolating cubic through the last four (blue) are redrawn
//! (figure 7.1a). Space flies the eye along the interpolating curve at a constant speed, looking
//! at the origin (figure 7.1b).
//!
//! Extras, each on a key: look along the tangent, or SLERP between the orientations stored with the
//! points; the curve built in a geometry shader; the interpolating curve through all points.
//!
//! The curves themselves are this crate's: [`bezier`] (Bernstein polynomials, the interpolating
//! control polygon, the tangent) and [`curve`] (the [`Curve`] class the lab asks for "like `Mesh`",
//! and the arc-length table of the flight).

pub mod bezier;
pub mod curve;

use anyhow::Context as _;
use irg_core::app::{join_controls, Control, Ctx, Exercise, Input, Key};
use irg_core::gl::Shader;
use irg_core::glam::{Mat4, Quat, Vec3};
use irg_core::glow::{self, HasContext};
use irg_core::scene::{Camera, FpsControls, Lines, Mesh, Transform};

pub use curve::{bezier_control, ArcLength, Curve, CurveError, CurveKind};

/// Background: light, so that the black control polygon shows.
pub const BACKGROUND: [f32; 3] = [0.93, 0.93, 0.9];
/// The control polygon (figure 7.1a: black).
pub const POLYGON: [f32; 3] = [0.0, 0.0, 0.0];
/// The approximating curve (figure 7.1a: purple).
pub const APPROXIMATING: [f32; 3] = [0.6, 0.0, 0.75];
/// The interpolating curve (figure 7.1a: "modra", blue, as lab 1's lines; a deeper blue than the z
/// axis's pure blue, so the two stay apart).
pub const INTERPOLATING: [f32; 3] = [0.1, 0.25, 0.85];
/// The reference model.
pub const MODEL: [f32; 3] = [0.62, 0.62, 0.62];
/// The model used when none is given on the command line.
pub const DEFAULT_MODEL: &str = "kocka.obj";
/// Samples per curve at the start (also the geometry shader's `max_vertices`).
pub const DEFAULT_SAMPLES: usize = 64;
/// Most samples Plus allows on the CPU.
pub const MAX_SAMPLES: usize = 256;
/// Most samples the geometry shader emits (its `max_vertices`, shaders/vjezba7/curve.geom).
pub const GS_MAX_SAMPLES: usize = 64;
/// Most control points the geometry shader takes: the six vertices of its input primitive,
/// `triangles_adjacency`, the largest of OpenGL 3.3.
pub const GS_MAX_POINTS: usize = 6;
/// Flight speed at the start, in units per second.
pub const DEFAULT_SPEED: f32 = 1.0;
/// Half the size of the cross that marks each control point.
const MARKER: f32 = 0.04;
/// Length of the coordinate axes.
const AXES: f32 = 2.5;

/// Where the eye looks during the flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LookMode {
    /// At the origin (the main task, figure 7.1b).
    Origin,
    /// Along the curve's tangent (extra task 1).
    Tangent,
    /// The orientations stored with the points, interpolated by SLERP (extra task 2).
    Slerp,
}

impl LookMode {
    fn next(self) -> Self {
        match self {
            LookMode::Origin => LookMode::Tangent,
            LookMode::Tangent => LookMode::Slerp,
            LookMode::Slerp => LookMode::Origin,
        }
    }

    fn describe(self) -> &'static str {
        match self {
            LookMode::Origin => "at the origin",
            LookMode::Tangent => "along the tangent",
            LookMode::Slerp => "with the stored orientations (SLERP)",
        }
    }
}

const OWN_CONTROLS: &[Control] = &[
    Control {
        keys: "P",
        action: "add a control point at the camera (its orientation is remembered)",
    },
    Control {
        keys: "Backspace / C",
        action: "remove the last point / all points",
    },
    Control {
        keys: "Space",
        action: "start/stop the flight along the interpolating curve",
    },
    Control {
        keys: "L",
        action:
            "flight looks: at the origin -> along the tangent -> SLERP of the stored orientations",
    },
    Control {
        keys: "G",
        action:
            "build the curves in the geometry shader (triangles_adjacency: up to 6 points) on/off",
    },
    Control {
        keys: "N",
        action: "interpolating curve through all points instead of the last four on/off",
    },
    Control {
        keys: "Plus/Minus",
        action: "twice / half as many samples per curve",
    },
    Control {
        keys: "Up/Down",
        action: "fly faster/slower",
    },
    Control {
        keys: "F",
        action: "model wireframe / flat",
    },
];

const CONTROL_COUNT: usize = FpsControls::HELP.len() + OWN_CONTROLS.len();
const CONTROLS: [Control; CONTROL_COUNT] = join_controls(&[FpsControls::HELP, OWN_CONTROLS]);

/// The exercise: the camera, the control points and their curves, the flight.
pub struct Vjezba7 {
    /// The camera, steered by [`Vjezba7::controls`] or moved by the flight.
    pub camera: Camera,
    /// Lab 5a's steering.
    pub controls: FpsControls,
    points: Vec<Vec3>,
    orientations: Vec<Quat>,
    /// Purple: the approximating Bezier curve of all points.
    pub approximating: Curve,
    /// Blue: the interpolating cubic of the last four points (or through all with
    /// [`Vjezba7::n_point`]); the flight follows it.
    pub interpolating: Curve,
    /// Distance flown along the interpolating curve while the flight runs.
    pub flight: Option<f32>,
    /// Flight speed in units per second, whatever the frame rate.
    pub speed: f32,
    /// Where the eye looks during the flight.
    pub look: LookMode,
    /// Whether the cubic is built in the geometry shader.
    pub geometry_shader: bool,
    /// Whether the interpolating curve goes through all points.
    pub n_point: bool,
    /// Whether the model is drawn as a wireframe (else flat).
    pub wireframe: bool,
    /// What was last said about the curves the geometry shader leaves to the CPU, so it is said
    /// once when it changes, not at every point.
    gs_note: String,
    polygon: Lines,
    markers: Lines,
    axes: Lines,
    gs_points: Lines,
    model: Mesh,
    lines_shader: Shader,
    model_shader: Shader,
    gs_shader: Shader,
}

impl Vjezba7 {
    /// The control points in the order they were added.
    pub fn points(&self) -> &[Vec3] {
        &self.points
    }

    /// The camera orientation stored with each point.
    pub fn orientations(&self) -> &[Quat] {
        &self.orientations
    }

    /// Adds a control point with the orientation to interpolate there, and rebuilds the curves.
    pub fn add_point(&mut self, ctx: &mut Ctx, position: Vec3, orientation: Quat) {
        self.points.push(position);
        self.orientations.push(orientation);
        ctx.say(format!(
            "point {}: ({:.3}, {:.3}, {:.3})",
            self.points.len(),
            position.x,
            position.y,
            position.z
        ));
        self.refresh(ctx);
    }

    /// Removes the newest point.
    pub fn remove_last_point(&mut self, ctx: &mut Ctx) {
        if self.points.pop().is_some() {
            self.orientations.pop();
            ctx.say(format!(
                "removed the last point, {} left",
                self.points.len()
            ));
            self.refresh(ctx);
        }
    }

    /// Removes every point.
    pub fn clear_points(&mut self, ctx: &mut Ctx) {
        self.points.clear();
        self.orientations.clear();
        ctx.say("all points removed");
        self.refresh(ctx);
    }

    /// Sends the changed points to every curve and reports the curves that cannot be drawn.
    fn refresh(&mut self, ctx: &mut Ctx) {
        let black = Vec3::from(POLYGON);
        self.polygon.set(&self.points, &[black]);
        let crosses: Vec<Vec3> = self
            .points
            .iter()
            .flat_map(|&p| {
                [Vec3::X, Vec3::Y, Vec3::Z]
                    .into_iter()
                    .flat_map(move |a| [p - a * MARKER, p + a * MARKER])
            })
            .collect();
        self.markers.set(&crosses, &[black]);
        // One triangles_adjacency primitive: the last six points, fewer padded with the last.
        let start = self.points.len().saturating_sub(GS_MAX_POINTS);
        let mut primitive = self.points[start..].to_vec();
        if let Some(&last) = primitive.last() {
            primitive.resize(GS_MAX_POINTS, last);
        }
        self.gs_points.set(&primitive, &[black]);
        let kind = if self.n_point {
            CurveKind::InterpolatingN
        } else {
            CurveKind::InterpolatingCubic
        };
        self.interpolating.set_kind(kind);
        let problems: Vec<String> = [
            self.approximating.set_points(&self.points),
            self.interpolating.set_points(&self.points),
        ]
        .into_iter()
        .filter_map(|r| r.err().map(|e| e.to_string()))
        .collect();
        for p in problems {
            ctx.say(p);
        }
        self.say_what_the_cpu_draws(ctx);
    }

    /// With G on, says once (whenever it changes) which curve the geometry shader cannot take and
    /// the CPU draws instead: more points than its input primitive holds, or the n-point curve.
    fn say_what_the_cpu_draws(&mut self, ctx: &mut Ctx) {
        let mut note = Vec::new();
        if self.geometry_shader {
            let n = self.points.len();
            if n > GS_MAX_POINTS && self.approximating.error().is_none() {
                note.push(format!(
                    "the approximating curve of {n} points is drawn on the CPU: the geometry shader's input primitive, triangles_adjacency, holds at most {GS_MAX_POINTS} points"
                ));
            }
            if self.n_point && self.interpolating.error().is_none() {
                note.push(format!(
                    "the interpolating curve through all {n} points is drawn on the CPU: the geometry shader builds only the cubic of the last four"
                ));
            }
        }
        let note = note.join("; ");
        if note != self.gs_note {
            if !note.is_empty() {
                ctx.say(note.clone());
            }
            self.gs_note = note;
        }
    }

    /// Starts the flight (when the interpolating curve exists) or stops it.
    pub fn toggle_flight(&mut self, ctx: &mut Ctx) {
        if self.flight.take().is_some() {
            ctx.say("flight stopped");
        } else if let Err(e) = self.interpolating.status() {
            ctx.say(format!("cannot fly: {e}"));
        } else {
            self.flight = Some(0.0);
            ctx.say(format!(
                "flight along the {} ({:.2} units) at {:.2} units/s, looking {}",
                self.interpolating.kind(),
                self.interpolating.arc_length().length(),
                self.speed,
                self.look.describe()
            ));
        }
        ctx.set_animating(self.flight.is_some());
    }

    /// The camera's pose `distance` along the interpolating curve (constant speed needs the
    /// arc-length table: `t` itself runs unevenly along a Bezier curve). `previous` is kept where
    /// the look direction is undefined (a zero tangent). `None` when there is no curve.
    pub fn flight_pose(&self, distance: f32, previous: Quat) -> Option<Transform> {
        let curve = &self.interpolating;
        let t = curve.arc_length().t_at(distance);
        let mut pose = Transform::at(curve.point(t)?);
        pose.orientation = previous;
        match self.look {
            LookMode::Origin => pose.look_at(Vec3::ZERO, Vec3::Y),
            LookMode::Tangent => {
                // BEGIN SOLUTION
                // task: the eye looks along the curve's tangent (bezier::bezier_tangent) during the flight, keeping the previous orientation where it vanishes (7.2, extra task 1, 0.5 points)
                // starter: missing!();
                if let Some(dir) = curve.tangent(t).and_then(Vec3::try_normalize) {
                    pose.look_at(pose.position + dir, Vec3::Y);
                }
                // END SOLUTION
            }
            LookMode::Slerp => {
                // BEGIN SOLUTION
                // task: SLERP between the camera orientations stored with the points: the stored one exactly at each point (7.2, extra task 2, 0.5 points)
                // starter: missing!();
                // The interpolating curve meets its k-th point at t = k / (n - 1), so the orientation
                // stored there is reached exactly at that point.
                let used = curve.used_points().len();
                let stored = &self.orientations[self.orientations.len() - used..];
                let x = t * (used - 1) as f32;
                let i = (x.floor() as usize).min(used - 2);
                pose.orientation = stored[i].slerp(stored[i + 1], x - i as f32).normalize();
                // END SOLUTION
            }
        }
        Some(pose)
    }

    fn set_samples(&mut self, ctx: &mut Ctx, samples: usize) {
        let samples = samples.clamp(Curve::MIN_SAMPLES, MAX_SAMPLES);
        self.approximating.set_samples(samples);
        self.interpolating.set_samples(samples);
        let gs = if self.geometry_shader {
            format!(" (the geometry shader emits at most {GS_MAX_SAMPLES})")
        } else {
            String::new()
        };
        ctx.say(format!("{samples} samples per curve{gs}"));
    }

    /// Whether the geometry shader draws the blue cubic now: it takes the last four of the points
    /// in its primitive, whatever their number (four or more).
    fn gs_draws_interpolating(&self) -> bool {
        self.geometry_shader && !self.n_point && self.interpolating.error().is_none()
    }

    /// Whether the geometry shader draws the purple curve now: 2 to [`GS_MAX_POINTS`] points, as
    /// many as its input primitive holds.
    fn gs_draws_approximating(&self) -> bool {
        self.geometry_shader
            && (2..=GS_MAX_POINTS).contains(&self.points.len())
            && self.approximating.error().is_none()
    }
}

impl Exercise for Vjezba7 {
    const TITLE: &'static str = "vjezba7";
    const CONTROLS: &'static [Control] = &CONTROLS;

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let lines_shader = ctx.load_shader(&["common/lines.vert", "common/lines.frag"])?;
        let model_shader = ctx.load_shader(&["vjezba7/model.vert", "vjezba7/model.frag"])?;
        let gs_shader = ctx.load_shader(&[
            "vjezba7/curve.vert",
            "vjezba7/curve.geom",
            "common/lines.frag",
        ])?;
        let path = ctx.model_path(DEFAULT_MODEL)?;
        let (mut model, _) = Mesh::load(ctx.gl_rc(), &path)
            .with_context(|| format!("loading the reference model {}", path.display()))?;
        vjezba4::normalize(&mut model)
            .with_context(|| format!("normalising the model {}", path.display()))?;
        let gl = ctx.gl_rc();
        let lines = || Lines::new(gl);
        let curve = |kind, color| Curve::new(gl, kind, DEFAULT_SAMPLES, Vec3::from(color));
        Ok(Vjezba7 {
            camera: Camera::default(),
            controls: FpsControls::default(),
            points: Vec::new(),
            orientations: Vec::new(),
            approximating: curve(CurveKind::Approximating, APPROXIMATING)?,
            interpolating: curve(CurveKind::InterpolatingCubic, INTERPOLATING)?,
            flight: None,
            speed: DEFAULT_SPEED,
            look: LookMode::Origin,
            geometry_shader: false,
            n_point: false,
            wireframe: true,
            gs_note: String::new(),
            polygon: lines()?,
            markers: lines()?,
            axes: Lines::axes(gl, AXES)?,
            gs_points: lines()?,
            model,
            lines_shader,
            model_shader,
            gs_shader,
        })
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        if ctx.steer(&mut self.controls, event, &mut self.camera.transform) {
            return;
        }
        let Input::KeyPress(key) = event else { return };
        match key {
            Key::Char('p') if self.flight.is_some() => {
                ctx.say("stop the flight (Space) before adding points")
            }
            Key::Char('p') => self.add_point(
                ctx,
                self.camera.transform.position,
                self.camera.transform.orientation,
            ),
            Key::Backspace => self.remove_last_point(ctx),
            Key::Char('c') => self.clear_points(ctx),
            Key::Space => self.toggle_flight(ctx),
            Key::Char('l') => {
                self.look = self.look.next();
                ctx.say(format!("the flight looks {}", self.look.describe()));
            }
            Key::Char('g') => {
                self.geometry_shader = !self.geometry_shader;
                let how = if self.geometry_shader {
                    "in the geometry shader (triangles_adjacency: up to 6 points per curve)"
                } else {
                    "on the CPU"
                };
                ctx.say(format!("curves built {how}"));
                self.say_what_the_cpu_draws(ctx);
            }
            Key::Char('n') => {
                self.n_point = !self.n_point;
                let kind = if self.n_point {
                    "through all points"
                } else {
                    "the cubic of the last four points"
                };
                ctx.say(format!("interpolating curve: {kind}"));
                self.refresh(ctx);
            }
            Key::Plus => self.set_samples(ctx, self.approximating.samples() * 2),
            Key::Minus => self.set_samples(ctx, self.approximating.samples() / 2),
            Key::Up => self.speed *= 1.5,
            Key::Down => self.speed /= 1.5,
            Key::Char('f') => self.wireframe = !self.wireframe,
            _ => {}
        }
    }

    fn update(&mut self, ctx: &mut Ctx, dt: f32) {
        let Some(flown) = self.flight else {
            self.controls
                .update(ctx.keys(), dt, &mut self.camera.transform);
            return;
        };
        let length = self.interpolating.arc_length().length();
        if length <= 0.0 {
            // The curve went away (points removed or made degenerate during the flight).
            self.toggle_flight(ctx);
            return;
        }
        // BEGIN SOLUTION
        // task: Space: the eye moves in time along the interpolating curve at `speed` units per second, starting over at its end, placed by flight_pose (7.2, figure 7.1b)
        // starter: missing!();
        // starter: let _ = flown;
        // Distance, not t, advances with time: constant speed at any frame rate. At the end the
        // flight starts over.
        let flown = (flown + self.speed * dt) % length;
        self.flight = Some(flown);
        if let Some(pose) = self.flight_pose(flown, self.camera.transform.orientation) {
            self.camera.transform = pose;
        }
        // END SOLUTION
        ctx.set_animating(true);
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let (w, h) = ctx.size();
        let view = self.camera.view_matrix();
        let projection = self.camera.perspective_matrix(w, h);
        let gl = ctx.gl();
        let set_matrices = |shader: &Shader| {
            shader.bind();
            shader.set_mat4("u_model", &Mat4::IDENTITY);
            shader.set_mat4("u_view", &view);
            shader.set_mat4("u_projection", &projection);
        };
        // SAFETY: state changes and draws with objects created in `new` on this context.
        unsafe {
            gl.clear_color(BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.enable(glow::DEPTH_TEST);

            set_matrices(&self.model_shader);
            self.model_shader.set_vec3("u_color", Vec3::from(MODEL));
            gl.polygon_mode(
                glow::FRONT_AND_BACK,
                if self.wireframe {
                    glow::LINE
                } else {
                    glow::FILL
                },
            );
            self.model.draw();
            gl.polygon_mode(glow::FRONT_AND_BACK, glow::FILL);
        }

        set_matrices(&self.lines_shader);
        self.axes.draw(glow::LINES);
        self.polygon.draw(glow::LINE_STRIP);
        self.markers.draw(glow::LINES);
        if !self.gs_draws_approximating() {
            self.approximating.draw();
        }
        if !self.gs_draws_interpolating() {
            self.interpolating.draw();
        }
        if self.geometry_shader {
            // BEGIN SOLUTION
            // task: the geometry shader builds the curves: up to six control points as one triangles_adjacency primitive, their number and the samples as uniforms (7.2, extra task 3, 1.0 point)
            // starter: missing!();
            // starter: let _ = (&self.gs_shader, &self.gs_points);
            set_matrices(&self.gs_shader);
            self.gs_shader.set_i32(
                "u_samples",
                self.approximating.samples().min(GS_MAX_SAMPLES) as i32,
            );
            self.gs_shader
                .set_i32("u_count", self.points.len().min(GS_MAX_POINTS) as i32);
            for (on, interpolate, color) in [
                (self.gs_draws_interpolating(), true, INTERPOLATING),
                (self.gs_draws_approximating(), false, APPROXIMATING),
            ] {
                if on {
                    self.gs_shader.set_bool("u_interpolate", interpolate);
                    self.gs_shader.set_vec3("u_color", Vec3::from(color));
                    self.gs_points.draw(glow::TRIANGLES_ADJACENCY);
                }
            }
            // END SOLUTION
        }
        // SAFETY: unbinds on this context.
        unsafe { gl.bind_vertex_array(None) };
    }
}
