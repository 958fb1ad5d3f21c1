//! [`Curve`]: the class lab 7 asks for "like `Mesh`": one Bezier curve with its control points, the
//! vertices sampled at uniform `t` (drawn as `GL_LINE_STRIP`) and their GPU copy, refreshed only when
//! the points, the kind, the colour or the number of samples change.
//!
//! The CPU side ([`bezier_control`], [`ArcLength`]) needs no GL, so it is tested on its own; the
//! curve maths itself is in [`crate::bezier`] (formulas 7.7, 7.8 and 7.17 of the book), the GL
//! buffers are the template's [`Lines`]. [`ArcLength`] is not a task of the manual: it makes the
//! flight's speed constant.

use std::fmt;
use std::rc::Rc;

use irg_core::gl::GlError;
use irg_core::glam::Vec3;
use irg_core::glow;
use irg_core::scene::Lines;

use crate::bezier::{
    bezier_bernstein, bezier_tangent, interpolating_control_n, interpolating_cubic_control,
    sample_uniform, BezierError,
};

/// Which Bezier curve a [`Curve`] builds from its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveKind {
    /// The approximating curve of all points (formulas 7.7 and 7.8): the points are its control
    /// polygon, the curve passes only through the first and the last.
    Approximating,
    /// The interpolating cubic through the last four points, met at `t = 0, 1/3, 2/3, 1`; its
    /// control polygon is `R = B^-1 P` (book 7.3.2, formula 7.17).
    InterpolatingCubic,
    /// The interpolating curve of degree `n - 1` through all `n` points (lab 7's last extra task).
    InterpolatingN,
}

impl CurveKind {
    /// How many of the newest points the curve is built from, given `available` points.
    pub fn used_points(self, available: usize) -> usize {
        match self {
            CurveKind::InterpolatingCubic => available.min(4),
            CurveKind::Approximating | CurveKind::InterpolatingN => available,
        }
    }

    /// The fewest points the curve can be built from.
    pub fn min_points(self) -> usize {
        match self {
            CurveKind::InterpolatingCubic => 4,
            CurveKind::Approximating | CurveKind::InterpolatingN => 2,
        }
    }
}

impl fmt::Display for CurveKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CurveKind::Approximating => "approximating Bezier curve",
            CurveKind::InterpolatingCubic => "interpolating cubic",
            CurveKind::InterpolatingN => "n-point interpolating curve",
        })
    }
}

/// Why a curve has nothing to draw. The curve then holds no vertices (never NaN ones).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// Not enough points for this kind.
    #[error("the {kind} needs at least {needed} points, there are {found}; add more")]
    TooFewPoints {
        /// The curve.
        kind: CurveKind,
        /// Its minimum.
        needed: usize,
        /// How many there are.
        found: usize,
    },
    /// Every point the curve uses is the same point: the "curve" has no length and no direction.
    #[error("the {kind}: its {count} points coincide, so the curve is a single point; move the camera before adding the next point")]
    Coincident {
        /// The curve.
        kind: CurveKind,
        /// How many points coincide.
        count: usize,
    },
    /// NaN or infinite points, or a singular interpolation system.
    #[error("the {kind}: {source}")]
    Bezier {
        /// The curve.
        kind: CurveKind,
        /// What the maths reported.
        source: BezierError,
    },
    /// GL refused to create the curve's buffers.
    #[error(transparent)]
    Gl(#[from] GlError),
}

/// The control polygon of the Bezier curve of `kind` through or near `points`: the points
/// themselves for the approximating curve, the solved polygon for the interpolating ones.
///
/// # Errors
/// Too few points, coincident points (all that the curve uses), non-finite points or a singular
/// system, as [`CurveError`] says.
pub fn bezier_control(kind: CurveKind, points: &[Vec3]) -> Result<Vec<Vec3>, CurveError> {
    let used = &points[points.len() - kind.used_points(points.len())..];
    if used.len() < kind.min_points() {
        return Err(CurveError::TooFewPoints {
            kind,
            needed: kind.min_points(),
            found: used.len(),
        });
    }
    let bezier = |source| CurveError::Bezier { kind, source };
    if !used.iter().all(|p| p.is_finite()) {
        return Err(bezier(BezierError::NonFinite));
    }
    // Relative to the size of the coordinates, so float noise of a camera that did not move counts
    // as "the same point" anywhere in the scene.
    let tolerance = 1e-6 * (1.0 + used[0].abs().max_element());
    if used.iter().all(|p| p.distance(used[0]) <= tolerance) {
        return Err(CurveError::Coincident {
            kind,
            count: used.len(),
        });
    }
    match kind {
        CurveKind::Approximating => Ok(used.to_vec()),
        CurveKind::InterpolatingCubic => {
            let four = [used[0], used[1], used[2], used[3]];
            interpolating_cubic_control(four)
                .map(Vec::from)
                .map_err(bezier)
        }
        CurveKind::InterpolatingN => {
            let control = interpolating_control_n(used).map_err(bezier)?;
            // A badly conditioned system may still "solve" into overflow.
            if control.iter().all(|p| p.is_finite()) {
                Ok(control)
            } else {
                Err(bezier(BezierError::NonFinite))
            }
        }
    }
}

/// Arc length along a Bezier curve as a table over a dense uniform split of `t`, so that an
/// animation can move at a constant speed: `t` itself does not advance uniformly along the curve
/// (the points crowd where control points are close), the length `s` does.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ArcLength {
    /// `cumulative[i]` = length of the polyline through the samples at `t = 0, 1/n, .., i/n`.
    cumulative: Vec<f32>,
}

impl ArcLength {
    /// The table of the curve with this control polygon over `intervals` equal steps of `t`; empty
    /// (length 0) when the curve cannot be evaluated.
    pub fn new(control: &[Vec3], intervals: usize) -> Self {
        let samples = sample_uniform(control, intervals.max(1) + 1);
        let mut total = 0.0;
        let mut cumulative = Vec::with_capacity(samples.len());
        for (i, p) in samples.iter().enumerate() {
            if i > 0 {
                total += p.distance(samples[i - 1]);
            }
            cumulative.push(total);
        }
        ArcLength { cumulative }
    }

    /// Length of the whole curve (of its dense polyline).
    pub fn length(&self) -> f32 {
        self.cumulative.last().copied().unwrap_or(0.0)
    }

    /// The parameter `t` at which the curve is `s` long, by binary search in the table and linear
    /// interpolation inside one step. `s` is clamped to `[0, length]`; an empty table gives 0.
    pub fn t_at(&self, s: f32) -> f32 {
        let intervals = self.cumulative.len().saturating_sub(1);
        if intervals == 0 || s.is_nan() {
            return 0.0;
        }
        let s = s.clamp(0.0, self.length());
        // First sample beyond s; the step before it contains s.
        let i = self
            .cumulative
            .partition_point(|&c| c <= s)
            .clamp(1, intervals)
            - 1;
        let (a, b) = (self.cumulative[i], self.cumulative[i + 1]);
        let frac = if b > a { (s - a) / (b - a) } else { 0.0 };
        (i as f32 + frac) / intervals as f32
    }
}

/// One Bezier curve of lab 7 on the GPU: the points it is built from, its Bezier control polygon,
/// `samples` vertices at uniform `t` drawn as `GL_LINE_STRIP` in one colour, and an arc-length
/// table for constant-speed motion along it.
///
/// Every setter compares with the current state and refreshes (CPU samples and one buffer upload)
/// only on a change, so calling them every frame costs nothing.
pub struct Curve {
    kind: CurveKind,
    points: Vec<Vec3>,
    samples: usize,
    color: Vec3,
    control: Vec<Vec3>,
    vertices: Vec<Vec3>,
    arc: ArcLength,
    error: Option<CurveError>,
    lines: Lines,
    draws: std::cell::Cell<u32>,
}

impl Curve {
    /// Steps of `t` in the arc-length table: enough that the polyline's length is within 1e-5 of
    /// the curve's for the smooth cubics of the lab.
    pub const ARC_INTERVALS: usize = 1024;
    /// Fewest samples: a curve needs two points to be a line.
    pub const MIN_SAMPLES: usize = 2;

    /// An empty curve (it reports [`CurveError::TooFewPoints`] until it gets points).
    pub fn new(
        gl: &Rc<glow::Context>,
        kind: CurveKind,
        samples: usize,
        color: Vec3,
    ) -> Result<Self, CurveError> {
        let mut curve = Curve {
            kind,
            points: Vec::new(),
            samples: samples.max(Self::MIN_SAMPLES),
            color,
            control: Vec::new(),
            vertices: Vec::new(),
            arc: ArcLength::default(),
            error: None,
            lines: Lines::new(gl)?,
            draws: std::cell::Cell::new(0),
        };
        curve.refresh();
        Ok(curve)
    }

    /// Sets the points the curve is built from. Returns the curve's state: `Err` when it has
    /// nothing to draw (and says why).
    pub fn set_points(&mut self, points: &[Vec3]) -> Result<(), CurveError> {
        // Bitwise comparison, so that a NaN point counts as equal to itself and is not re-sent.
        let same = points.len() == self.points.len()
            && points
                .iter()
                .zip(&self.points)
                .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits));
        if !same {
            self.points = points.to_vec();
            self.refresh();
        }
        self.status()
    }

    /// Switches the kind of curve built from the same points ([`Curve::status`] tells the result).
    pub fn set_kind(&mut self, kind: CurveKind) {
        if kind != self.kind {
            self.kind = kind;
            self.refresh();
        }
    }

    /// Sets the number of uniformly spaced samples (at least [`Curve::MIN_SAMPLES`]): the manual's
    /// "4" gives `t = 0/3, 1/3, 2/3, 3/3`.
    pub fn set_samples(&mut self, samples: usize) {
        let samples = samples.max(Self::MIN_SAMPLES);
        if samples != self.samples {
            self.samples = samples;
            self.refresh();
        }
    }

    /// Sets the colour of the line strip.
    pub fn set_color(&mut self, color: Vec3) {
        if color != self.color {
            self.color = color;
            self.refresh();
        }
    }

    /// Recomputes the samples and re-sends them: the one place that uploads.
    fn refresh(&mut self) {
        // BEGIN SOLUTION
        // task: Curve, like Mesh: build the control polygon of its kind from the points (bezier_control), sample it at uniform t, keep the arc-length table, and send the vertices to the GPU (7.2)
        // starter: missing!();
        match bezier_control(self.kind, &self.points) {
            Ok(control) => {
                self.vertices = sample_uniform(&control, self.samples);
                self.arc = ArcLength::new(&control, Self::ARC_INTERVALS);
                self.control = control;
                self.error = None;
            }
            Err(e) => {
                self.vertices.clear();
                self.control.clear();
                self.arc = ArcLength::default();
                self.error = Some(e);
            }
        }
        self.lines.set(&self.vertices, &[self.color]);
        // END SOLUTION
    }

    /// `Ok` when the curve has something to draw, else why not.
    pub fn status(&self) -> Result<(), CurveError> {
        self.error.clone().map_or(Ok(()), Err)
    }

    /// Why the curve has nothing to draw, if it has not.
    pub fn error(&self) -> Option<&CurveError> {
        self.error.as_ref()
    }

    /// The kind of curve.
    pub fn kind(&self) -> CurveKind {
        self.kind
    }

    /// All points given by [`Curve::set_points`].
    pub fn points(&self) -> &[Vec3] {
        &self.points
    }

    /// The newest points the curve is built from (the last four for the cubic), each met at
    /// `t = k / (len - 1)` by the interpolating kinds.
    pub fn used_points(&self) -> &[Vec3] {
        &self.points[self.points.len() - self.kind.used_points(self.points.len())..]
    }

    /// The Bezier control polygon actually evaluated; empty on error.
    pub fn control(&self) -> &[Vec3] {
        &self.control
    }

    /// The sampled vertices as drawn; empty on error.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Colour of the line strip.
    pub fn color(&self) -> Vec3 {
        self.color
    }

    /// Point at parameter `t` (clamped to [0, 1]); `None` on error.
    pub fn point(&self, t: f32) -> Option<Vec3> {
        bezier_bernstein(&self.control, t)
    }

    /// Derivative at `t`; `None` on error, zero where the curve stops (coincident control points).
    pub fn tangent(&self, t: f32) -> Option<Vec3> {
        bezier_tangent(&self.control, t)
    }

    /// The arc-length table (length 0 on error).
    pub fn arc_length(&self) -> &ArcLength {
        &self.arc
    }

    /// The point `s` along the curve from its start (clamped to the curve); `None` on error.
    pub fn point_at_distance(&self, s: f32) -> Option<Vec3> {
        self.point(self.arc.t_at(s))
    }

    /// How many times the vertices were sent to the GPU.
    pub fn uploads(&self) -> u32 {
        self.lines.uploads()
    }

    /// Draws the samples as one `GL_LINE_STRIP` with the bound shader (attribute 0 position, 1
    /// colour, as shaders/common/lines.vert expects). Nothing is sent here.
    pub fn draw(&self) {
        self.lines.draw(glow::LINE_STRIP);
        self.draws.set(self.draws.get() + 1);
    }

    /// How many times [`Curve::draw`] was called, i.e. the CPU's samples were drawn (tests see from
    /// it whether the geometry shader drew a curve instead).
    pub fn draws(&self) -> u32 {
        self.draws.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::bezier::tests::square as four;

    #[test]
    fn control_of_each_kind() {
        let mut p = four();
        p.insert(0, Vec3::new(-5.0, 0.0, 0.0));
        assert_eq!(bezier_control(CurveKind::Approximating, &p).unwrap(), p);
        // The cubic uses only the last four points and passes through them.
        let r = bezier_control(CurveKind::InterpolatingCubic, &p).unwrap();
        for (k, pk) in p[1..].iter().enumerate() {
            assert!((bezier_bernstein(&r, k as f32 / 3.0).unwrap() - *pk).length() < 1e-5);
        }
        let r = bezier_control(CurveKind::InterpolatingN, &p).unwrap();
        assert_eq!(r.len(), 5);
        for (k, pk) in p.iter().enumerate() {
            assert!((bezier_bernstein(&r, k as f32 / 4.0).unwrap() - *pk).length() < 1e-4);
        }
    }

    #[test]
    fn bad_input_is_an_error_with_a_message() {
        let one = [Vec3::ONE];
        let e = bezier_control(CurveKind::Approximating, &one).unwrap_err();
        assert_eq!(
            e,
            CurveError::TooFewPoints {
                kind: CurveKind::Approximating,
                needed: 2,
                found: 1
            }
        );
        assert!(e.to_string().contains("at least 2"), "{e}");
        let e = bezier_control(CurveKind::InterpolatingCubic, &four()[..3]).unwrap_err();
        assert!(matches!(
            e,
            CurveError::TooFewPoints {
                needed: 4,
                found: 3,
                ..
            }
        ));
        assert!(bezier_control(CurveKind::Approximating, &[]).is_err());
        let same = [Vec3::new(3.0, 4.0, 1.0); 4];
        for kind in [
            CurveKind::Approximating,
            CurveKind::InterpolatingCubic,
            CurveKind::InterpolatingN,
        ] {
            let e = bezier_control(kind, &same).unwrap_err();
            assert_eq!(e, CurveError::Coincident { kind, count: 4 });
            assert!(e.to_string().contains("coincide"));
        }
        // Only the points the cubic uses count: an older distinct point does not help it.
        let mut p = vec![Vec3::ZERO];
        p.extend_from_slice(&same);
        assert!(bezier_control(CurveKind::Approximating, &p).is_ok());
        assert!(matches!(
            bezier_control(CurveKind::InterpolatingCubic, &p),
            Err(CurveError::Coincident { .. })
        ));
        let mut nan = four();
        nan[2].y = f32::NAN;
        for kind in [
            CurveKind::Approximating,
            CurveKind::InterpolatingCubic,
            CurveKind::InterpolatingN,
        ] {
            let e = bezier_control(kind, &nan).unwrap_err();
            assert_eq!(
                e,
                CurveError::Bezier {
                    kind,
                    source: BezierError::NonFinite
                }
            );
        }
    }

    #[test]
    fn singular_n_point_system_is_reported() {
        // Eighty points: the Bernstein matrix is too ill-conditioned for the solver.
        let p: Vec<Vec3> = (0..80)
            .map(|i| Vec3::new(i as f32, (i % 3) as f32, 0.0))
            .collect();
        let e = bezier_control(CurveKind::InterpolatingN, &p).unwrap_err();
        assert!(
            matches!(
                e,
                CurveError::Bezier {
                    source: BezierError::Solve(_),
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("singular"), "{e}");
    }

    #[test]
    fn arc_length_of_a_straight_curve_is_exact_and_inverts() {
        // Control points crowded at the start: t runs non-uniformly along the line, s does not.
        let control = [Vec3::ZERO, Vec3::ZERO, Vec3::new(3.0, 0.0, 0.0)];
        let arc = ArcLength::new(&control, 1024);
        assert!((arc.length() - 3.0).abs() < 1e-4, "{}", arc.length());
        for s in [0.0, 0.3, 1.0, 1.7, 2.9, 3.0] {
            let p = bezier_bernstein(&control, arc.t_at(s)).unwrap();
            assert!((p.x - s).abs() < 2e-3, "s {s}: {p}");
        }
        assert_eq!(arc.t_at(-1.0), 0.0);
        assert_eq!(arc.t_at(99.0), 1.0);
        assert_eq!(arc.t_at(f32::NAN), 0.0);
        let empty = ArcLength::new(&[Vec3::ONE], 16);
        assert_eq!((empty.length(), empty.t_at(1.0)), (0.0, 0.0));
    }

    #[test]
    fn arc_length_of_a_cubic_is_monotonic() {
        let control = bezier_control(CurveKind::InterpolatingCubic, &four()).unwrap();
        let arc = ArcLength::new(&control, 256);
        let fine = ArcLength::new(&control, 4096);
        assert!((arc.length() - fine.length()).abs() < 1e-3 * fine.length());
        let ts: Vec<f32> = (0..=100)
            .map(|i| arc.t_at(arc.length() * i as f32 / 100.0))
            .collect();
        assert!(ts.windows(2).all(|w| w[1] >= w[0]));
        assert_eq!(ts[0], 0.0);
        assert!((ts[100] - 1.0).abs() < 1e-6);
    }
}
