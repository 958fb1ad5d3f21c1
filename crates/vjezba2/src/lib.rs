//! Lab 2, "Crtanje i popunjavanje poligona": the user clicks the vertices of a convex polygon, its
//! edges are drawn with lab 1's Bresenham, a right click fills it with the convex scanline fill
//! (book 4.2.4) and every further right click tests a point with the edge equations (book 4.2.3).
//!
//! The polygon algorithms are in [`polygon`] (the fill, the point test, orientation, convexity and
//! the extras' angle and distances), the lines come from lab 1's crate, and this file is the
//! interaction around them. The polygon is kept in fragment coordinates and the raster is redrawn
//! from it whenever it, a switch or the window size change.
//!
//! What the lab asks the student to write is between solution markers that the course's starter
//! replaces with a `TODO(student)`: each algorithm of [`polygon`], and here the vertices added by
//! left clicks with the concave warning, the edges drawn while defining, and the right click that
//! fills and then tests points. The lab's tests (`cargo test -p vjezba2`) check each of them.

pub mod polygon;

pub use polygon::{
    classify_point, cross, distance_to_nearest_edge, distance_to_nearest_vertex,
    distance_to_segment, draw_polygon_outline, edge_equations, fill_convex, fill_polygon,
    fill_polygon_with, fill_rows, interior_angle_deg, is_convex, orientation, signed_area2,
    validate, would_stay_convex, EdgeEquation, FillRow, Orientation, PointClass, PolygonError,
};

use irg_core::app::{on_off, toggle, Control, Ctx, Exercise, Input, Key, MouseButton};
use irg_core::gl::RasterView;
use irg_core::glam::IVec2;
use irg_core::raster::{Color, Grafika, DEFAULT_FRAGMENT_PX};
use vjezba1::ClipRect;

/// Colour of the edges while the polygon is being defined.
pub const EDGE_COLOR: Color = Color::WHITE;
/// Colour of the filled polygon.
pub const FILL_COLOR: Color = Color::BLUE;
/// A tested point outside the polygon.
pub const OUTSIDE_COLOR: Color = Color::RED;
/// A tested point inside the polygon or on an edge.
pub const INSIDE_COLOR: Color = Color::GREEN;

/// What the right mouse button does next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Left clicks add vertices; edges are shown; a right click fills.
    Defining,
    /// The polygon is shown filled; right clicks test points.
    Filled,
}

/// The lab 2 exercise: the polygon, the tested points and the extras' switches.
pub struct Vjezba2 {
    view: RasterView,
    /// The raster everything is drawn into.
    pub raster: Grafika,
    /// The polygon's vertices in click order, fragment coordinates (origin bottom-left).
    pub vertices: Vec<IVec2>,
    /// Defining or filled.
    pub phase: Phase,
    /// Points tested with right clicks after the fill, and how each was classified.
    pub tested: Vec<(IVec2, PointClass)>,
    /// Accept vertices that make the polygon concave (key K), to try extra questions 2.2.1.
    pub allow_concave: bool,
    /// Extra: print the interior angle of the last three vertices when a vertex is added (key U).
    pub print_angles: bool,
    /// Extra: colour the interior by the distance to the nearest vertex (key V).
    pub shade_by_vertex: bool,
    /// Extra: colour every fragment of the raster by its distance to the nearest edge (key E).
    pub edge_distance_field: bool,
}

// BEGIN SOLUTION
// task: add the clicked vertex; warn on the console and refuse it when it makes the polygon concave (lab 2, 2.2)
/// Which edge a new vertex `p` would fold back onto, if it does: `p` on the line of the last
/// edge but behind its end, or the closing edge from `p` to the first vertex running back along
/// the first edge. Such a vertex is neither convex nor concave, only a zero-width spike, and once
/// accepted every later vertex would look concave (the user would be stuck); so it is refused
/// with its own message, also when K allows concave polygons.
fn folds_back(poly: &[IVec2], p: IVec2) -> Option<&'static str> {
    let folds = |a: IVec2, b: IVec2, c: IVec2| {
        let (u, v) = ((b - a).as_i64vec2(), (c - b).as_i64vec2());
        u.perp_dot(v) == 0 && u.dot(v) < 0
    };
    // While every vertex is on one line the closing edge always runs back; that polygon is only
    // degenerate (the fill says so), and the first vertex off the line decides.
    let collinear = poly
        .iter()
        .all(|&q| (q - poly[0]).perp_dot(p - poly[0]) == 0);
    match poly {
        [.., a, b] if folds(*a, *b, p) => Some("the last edge"),
        [first, second, ..] if !collinear && folds(p, *first, *second) => Some("the first edge"),
        _ => None,
    }
}
// END SOLUTION

impl Vjezba2 {
    /// The view that shows the raster (its upload counter is what tests look at).
    pub fn view(&self) -> &RasterView {
        &self.view
    }

    fn add_vertex(&mut self, ctx: &mut Ctx, p: IVec2) {
        if self.phase == Phase::Filled {
            ctx.say(
                "the polygon is already filled: right click tests points, X starts a new polygon",
            );
            return;
        }
        // BEGIN SOLUTION
        // task: add the clicked vertex; warn on the console when it makes the polygon concave, and refuse it unless K allows concave polygons (lab 2, 2.2)
        // starter: missing!();
        // starter: let _ = p;
        if self.vertices.contains(&p) {
            ctx.say(format!(
                "({}, {}) is already a vertex; click another fragment",
                p.x, p.y
            ));
            return;
        }
        if let Some(edge) = folds_back(&self.vertices, p) {
            ctx.say(format!(
                "vertex ({}, {}) would fold the polygon back onto itself (it lies on the line of {edge}, going back); not added: click off that line",
                p.x, p.y
            ));
            return;
        }
        if !would_stay_convex(&self.vertices, p) {
            // The manual asks for the warning whenever a vertex makes the polygon concave; K only
            // decides whether the vertex is kept.
            if !self.allow_concave {
                ctx.say(format!(
                    "warning: vertex ({}, {}) would make the polygon concave; not added (K allows concave polygons)",
                    p.x, p.y
                ));
                return;
            }
            ctx.say(format!(
                "warning: vertex ({}, {}) makes the polygon concave; added, because K allows concave polygons",
                p.x, p.y
            ));
        }
        self.vertices.push(p);
        let n = self.vertices.len();
        let mut message = format!("vertex {n}: ({}, {})", p.x, p.y);
        if let &[.., a, b, c] = self.vertices.as_slice() {
            if (b - a).perp_dot(c - b) == 0 {
                message.push_str("; it is collinear with the previous two vertices");
            }
        }
        ctx.say(message);
        // END SOLUTION
        if self.print_angles {
            if let Some(angle) = interior_angle_deg(&self.vertices) {
                ctx.say(format!(
                    "interior angle at vertex {}: {angle:.1} degrees",
                    self.vertices.len() - 1
                ));
            }
        }
    }

    fn right_click(&mut self, ctx: &mut Ctx, p: IVec2) {
        // BEGIN SOLUTION
        // task: the first right click fills the polygon (edges no longer shown), each further one tests and records the clicked point (lab 2, 2.2)
        // starter: missing!();
        // starter: let _ = (ctx, p);
        match self.phase {
            Phase::Defining => match validate(&self.vertices) {
                Ok(o) => {
                    self.phase = Phase::Filled;
                    let order = match o {
                        Orientation::Clockwise => "clockwise",
                        _ => "counter-clockwise",
                    };
                    let kind = if is_convex(&self.vertices) {
                        "convex"
                    } else {
                        "concave"
                    };
                    ctx.say(format!(
                        "filled: {} vertices, {order}, {kind}",
                        self.vertices.len()
                    ));
                }
                Err(e) => ctx.say(format!("cannot fill: {e}")),
            },
            Phase::Filled => match classify_point(&self.vertices, p) {
                Ok(class) => {
                    self.tested.push((p, class));
                    let verdict = match class {
                        PointClass::Inside => "inside",
                        PointClass::OnEdge => "on an edge",
                        PointClass::Outside => "outside",
                    };
                    ctx.say(format!("point ({}, {}) is {verdict}", p.x, p.y));
                }
                Err(e) => ctx.say(format!("cannot test the point: {e}")),
            },
        }
        // END SOLUTION
    }

    fn key(&mut self, ctx: &mut Ctx, key: Key) -> bool {
        let (name, value) = match key {
            Key::Char('k') => ("concave polygons allowed", toggle(&mut self.allow_concave)),
            Key::Char('u') => ("interior angles printed", toggle(&mut self.print_angles)),
            Key::Char('v') => (
                "interior by distance to the nearest vertex",
                toggle(&mut self.shade_by_vertex),
            ),
            Key::Char('e') => (
                "raster by distance to the nearest edge",
                toggle(&mut self.edge_distance_field),
            ),
            Key::Char('x') => {
                self.vertices.clear();
                self.tested.clear();
                self.phase = Phase::Defining;
                ctx.say("cleared: click the vertices of a new polygon");
                return true;
            }
            _ => return false,
        };
        ctx.say(format!("{name}: {}", on_off(value)));
        true
    }

    /// Redraws the raster from the polygon: background (or the edge-distance field), then the
    /// edges while defining or the fill once filled, then the tested points.
    fn redraw(&mut self) {
        let (w, h) = (self.raster.width(), self.raster.height());
        // Distances are shown relative to a part of the raster's smaller side: a quarter for the
        // field around the edges, half inside (a vertex is at most about that far), so a typical
        // polygon gets a full gradient.
        let side = w.min(h).max(4) as f32;
        let (edge_scale, vertex_scale) = (side / 4.0, side / 2.0);
        let vertices = &self.vertices;
        if self.edge_distance_field && vertices.len() >= 2 {
            for y in 0..h as i32 {
                self.raster.fill_span_with(y, 0, w as i32 - 1, |x, y| {
                    let p = IVec2::new(x, y).as_vec2();
                    let d = distance_to_nearest_edge(vertices, p).unwrap_or(0.0);
                    // Dimmed, so it stays a background for the polygon and the test points.
                    Color::BLACK.lerp(Color::ramp(d / edge_scale), 0.6)
                });
            }
        } else {
            self.raster.draw_checkerboard();
        }
        match self.phase {
            Phase::Defining => {
                // BEGIN SOLUTION
                // task: while defining, draw every edge with lab 1's Bresenham (lab 2, 2.2)
                // starter: missing!();
                let n = vertices.len();
                // The closing edge is drawn too once there is a polygon to close.
                let edges = if n >= 3 { n } else { n.saturating_sub(1) };
                for i in 0..edges {
                    vjezba1::draw_line(
                        &mut self.raster,
                        vertices[i],
                        vertices[(i + 1) % n],
                        EDGE_COLOR,
                        None,
                    );
                }
                if n == 1 {
                    self.raster
                        .set_pixel(vertices[0].x, vertices[0].y, EDGE_COLOR);
                }
                // END SOLUTION
            }
            Phase::Filled => {
                let raster = &mut self.raster;
                let shade = self.shade_by_vertex;
                // E colours every fragment of the raster (manual, lab 2 extras), the polygon's
                // too: at full brightness inside, so the polygon still stands out of the field.
                let edge_field = self.edge_distance_field;
                // Validated when the phase changed; a failure here would only leave it unfilled.
                let bounds = ClipRect::from_size(raster.width(), raster.height());
                let _ = fill_convex(vertices, Some(bounds), |y, l, d| {
                    if shade {
                        raster.fill_span_with(y, l, d, |x, y| {
                            let p = IVec2::new(x, y).as_vec2();
                            Color::ramp(
                                distance_to_nearest_vertex(vertices, p).unwrap_or(0.0)
                                    / vertex_scale,
                            )
                        });
                    } else if edge_field {
                        raster.fill_span_with(y, l, d, |x, y| {
                            let p = IVec2::new(x, y).as_vec2();
                            Color::ramp(
                                distance_to_nearest_edge(vertices, p).unwrap_or(0.0) / edge_scale,
                            )
                        });
                    } else {
                        raster.fill_span(y, l, d, FILL_COLOR);
                    }
                });
            }
        }
        for &(p, class) in &self.tested {
            let c = if class == PointClass::Outside {
                OUTSIDE_COLOR
            } else {
                INSIDE_COLOR
            };
            self.raster.set_pixel(p.x, p.y, c);
        }
    }

    /// The order of the vertices so far (lab 2 question 3).
    pub fn orientation(&self) -> Orientation {
        orientation(&self.vertices)
    }
}

impl Exercise for Vjezba2 {
    const TITLE: &'static str = "vjezba2: polygons";
    /// The template's 97 x 97 raster of 10-pixel fragments.
    const SIZE: (u32, u32) = (970, 970);
    const CONTROLS: &'static [Control] = &[
        Control { keys: "left click", action: "add a vertex (a concave one: a warning, and refused unless K allows it)" },
        Control { keys: "right click", action: "first: fill the polygon; then: test the point (red outside, green inside/on an edge)" },
        Control { keys: "K", action: "allow concave polygons (extra questions 2.2.1)" },
        Control { keys: "U", action: "extra: print the interior angle of the last three vertices" },
        Control { keys: "V", action: "extra: colour the interior by distance to the nearest vertex" },
        Control { keys: "E", action: "extra: colour the whole raster by distance to the nearest edge" },
        Control { keys: "X", action: "clear everything and start a new polygon" },
    ];

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let view = RasterView::new(ctx.shaders_mut(), DEFAULT_FRAGMENT_PX)?;
        Ok(Vjezba2 {
            raster: view.new_raster(ctx.screen()),
            view,
            vertices: Vec::new(),
            phase: Phase::Defining,
            tested: Vec::new(),
            allow_concave: false,
            print_angles: false,
            shade_by_vertex: false,
            edge_distance_field: false,
        })
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        match (self.view.pressed(ctx.screen(), event), event) {
            (Some((MouseButton::Left, fragment)), _) => self.add_vertex(ctx, fragment),
            (Some((MouseButton::Right, fragment)), _) => self.right_click(ctx, fragment),
            (_, Input::KeyPress(key)) if self.key(ctx, *key) => {}
            _ => return,
        }
        // Whatever was handled changed the picture.
        self.view.invalidate();
    }

    fn render(&mut self, ctx: &mut Ctx) {
        if self.view.prepare(ctx.screen(), &mut self.raster) {
            self.redraw();
        }
        self.view.draw(ctx.screen(), &self.raster);
    }
}
