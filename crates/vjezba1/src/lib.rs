//! Lab 1, "Crtanje linija na rasterskim prikaznim jedinicama": segments drawn with the mouse on a
//! magnified raster with Bresenham's algorithm (book 4.1), optionally clipped to the centred
//! half-size sub-region, plus the lab's four extra tasks.
//!
//! Everything is drawn on the CPU into a [`Grafika`] and shown by a [`RasterView`]; the segments
//! are kept in fragment coordinates and the raster is redrawn from them whenever they, a switch or
//! the window size change.
//!
//! What the lab asks the student to write is in this crate, each part between solution markers
//! that the course's starter replaces with a `TODO(student)`: the line algorithms in [`line`]
//! (Bresenham with a float decision, and as extras the integer one, Wu's antialiased line and the
//! colour by length), the sub-region and Cohen-Sutherland in [`clip`], and here the segments made
//! by clicks, the right click's `odsijecanje` and the green border. The lab's tests
//! (`cargo test -p vjezba1`) check each of them. Lab 2 draws its edges with [`draw_line`].

pub mod clip;
pub mod line;

pub use clip::ClipRect;
pub use line::{bresenham_float, bresenham_int, draw_line, draw_line_aa, length_color, wu_line};

use irg_core::app::{on_off, toggle, Control, Ctx, Exercise, Input, Key, MouseButton};
use irg_core::gl::RasterView;
use irg_core::glam::IVec2;
use irg_core::raster::{Color, Grafika, DEFAULT_FRAGMENT_PX};

/// Colour of the segments: "modra", blue.
pub const LINE_COLOR: Color = Color::BLUE;
/// Colour of the sub-region's border when `odsijecanje` is on.
pub const BORDER_COLOR: Color = Color::GREEN;
/// Colour of the start point of a segment whose end has not been clicked yet.
pub const PENDING_COLOR: Color = Color::WHITE;

/// One segment, endpoints in fragment coordinates (origin bottom-left), in click order.
pub type Segment = (IVec2, IVec2);

/// Which line algorithm lights a segment's fragments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineAlgorithm {
    /// Bresenham with the float decision `yf` of the lab's text (the default).
    Float,
    /// Bresenham with the integer decision `e` scaled by `2 dx` (key I).
    Integer,
    /// Xiaolin Wu's antialiased line (key A).
    Wu,
}

/// How one segment is drawn: what the line algorithm gets. Drawing goes through this, so it is
/// what the picture shows, and tests can tell the switches apart by it as well as by pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LinePlan {
    /// The endpoints handed to the line algorithm: the clicked ones, or with Cohen-Sutherland
    /// the clipped ones.
    pub from: IVec2,
    /// See `from`.
    pub to: IVec2,
    /// The algorithm.
    pub algorithm: LineAlgorithm,
    /// The region the algorithm tests each fragment against (per-fragment discarding); `None`
    /// without `odsijecanje`, or when Cohen-Sutherland already clipped the endpoints.
    pub discard: Option<ClipRect>,
}

/// The lab 1 exercise: its segments, the clipping switch and the extras' switches.
pub struct Vjezba1 {
    view: RasterView,
    /// The raster everything is drawn into.
    pub raster: Grafika,
    /// Finished segments, in the order they were drawn.
    pub segments: Vec<Segment>,
    /// The first click of a segment still waiting for its second click.
    pub pending: Option<IVec2>,
    /// The lab's `odsijecanje`: draw only inside the centred half-size sub-region (right click).
    pub odsijecanje: bool,
    /// Extra: colour each segment by its length instead of blue (key L).
    pub color_by_length: bool,
    /// Extra: the integer-only Bresenham instead of the one with a float decision (key I).
    pub integer: bool,
    /// Extra: antialiased lines with Xiaolin Wu's algorithm (key A); overrides `integer`.
    pub antialiased: bool,
    /// Extra: clip the segments' endpoints with Cohen-Sutherland (book 8.8) instead of discarding
    /// fragments one by one (key C); only matters while `odsijecanje` is on.
    pub cohen_sutherland: bool,
}

impl Vjezba1 {
    /// The view that shows the raster (its upload counter is what tests look at).
    pub fn view(&self) -> &RasterView {
        &self.view
    }

    /// The active sub-region: half the raster's width and height, centred, while `odsijecanje`
    /// is on; `None` (the whole raster) otherwise.
    pub fn clip_rect(&self) -> Option<ClipRect> {
        self.odsijecanje
            .then(|| ClipRect::centred_half(self.raster.width(), self.raster.height()))
    }

    /// Redraws the raster from the segments: background, then (step one of the lab's picture
    /// when clipping) the green border, then every segment, then the pending start point.
    fn redraw(&mut self) {
        self.raster.draw_checkerboard();
        // BEGIN SOLUTION
        // task: with `odsijecanje` on, first draw the border of the sub-region in green (lab 1, 1.2)
        // starter: missing!();
        if let Some(r) = self.clip_rect() {
            let c = r.corners();
            for i in 0..c.len() {
                draw_line(
                    &mut self.raster,
                    c[i],
                    c[(i + 1) % c.len()],
                    BORDER_COLOR,
                    None,
                );
            }
        }
        // END SOLUTION
        for i in 0..self.segments.len() {
            self.draw_segment(self.segments[i]);
        }
        if let Some(p) = self.pending {
            self.raster.set_pixel(p.x, p.y, PENDING_COLOR);
        }
    }

    /// How segment `(p0, p1)` is drawn under the current switches; `None` when Cohen-Sutherland
    /// rejects it (nothing of it is inside the region).
    pub fn plan(&self, (p0, p1): Segment) -> Option<LinePlan> {
        let algorithm = if self.antialiased {
            LineAlgorithm::Wu
        } else if self.integer {
            LineAlgorithm::Integer
        } else {
            LineAlgorithm::Float
        };
        let clip = self.clip_rect();
        // With Cohen-Sutherland the endpoints are moved into the region first and nothing is left
        // to discard; otherwise the line algorithm tests every fragment against the region.
        let (from, to, discard) = match clip {
            Some(r) if self.cohen_sutherland => {
                let (a, b) = r.cohen_sutherland(p0, p1)?;
                (a, b, None)
            }
            _ => (p0, p1, clip),
        };
        Some(LinePlan {
            from,
            to,
            algorithm,
            discard,
        })
    }

    fn draw_segment(&mut self, segment: Segment) {
        let color = if self.color_by_length {
            // The longest segment that fits (the raster's diagonal) is red; the length is the
            // clicked segment's, clipped or not.
            let diagonal = (self.raster.width() as f32).hypot(self.raster.height() as f32);
            length_color(segment.0, segment.1, diagonal)
        } else {
            LINE_COLOR
        };
        let Some(plan) = self.plan(segment) else {
            return;
        };
        let raster = &mut self.raster;
        let mut plot = |x, y| {
            raster.set_pixel(x, y, color);
        };
        let (p0, p1) = (plan.from, plan.to);
        match plan.algorithm {
            LineAlgorithm::Wu => {
                draw_line_aa(raster, p0.as_vec2(), p1.as_vec2(), color, plan.discard)
            }
            LineAlgorithm::Integer => bresenham_int(p0, p1, plan.discard, &mut plot),
            LineAlgorithm::Float => bresenham_float(p0, p1, plan.discard, &mut plot),
        }
    }

    fn click(&mut self, ctx: &mut Ctx, p: IVec2) {
        ctx.say(format!("click: fragment ({}, {})", p.x, p.y));
        // BEGIN SOLUTION
        // task: the first click starts a segment, the second ends it and adds it to `segments` (lab 1, 1.2)
        // starter: missing!();
        match self.pending.take() {
            None => self.pending = Some(p),
            Some(start) => {
                self.segments.push((start, p));
                ctx.say(format!(
                    "segment {}: ({}, {}) - ({}, {})",
                    self.segments.len(),
                    start.x,
                    start.y,
                    p.x,
                    p.y
                ));
            }
        }
        // END SOLUTION
    }

    fn key(&mut self, ctx: &mut Ctx, key: Key) -> bool {
        let (name, value) = match key {
            Key::Char('l') => ("colour by length", toggle(&mut self.color_by_length)),
            Key::Char('i') => ("integer Bresenham", toggle(&mut self.integer)),
            Key::Char('a') => ("antialiasing (Wu)", toggle(&mut self.antialiased)),
            Key::Char('c') => (
                "Cohen-Sutherland clipping",
                toggle(&mut self.cohen_sutherland),
            ),
            Key::Char('x') => {
                self.segments.clear();
                self.pending = None;
                ctx.say("all segments deleted");
                return true;
            }
            _ => return false,
        };
        ctx.say(format!("{name}: {}", on_off(value)));
        true
    }
}

impl Exercise for Vjezba1 {
    const TITLE: &'static str = "vjezba1: lines on a raster";
    /// The template's 97 x 97 raster of 10-pixel fragments.
    const SIZE: (u32, u32) = (970, 970);
    const CONTROLS: &'static [Control] = &[
        Control {
            keys: "left click",
            action: "start a segment, then end it (fragments are printed)",
        },
        Control {
            keys: "right click",
            action: "toggle odsijecanje: draw only inside the centred sub-region",
        },
        Control {
            keys: "L",
            action: "extra: colour segments by their length",
        },
        Control {
            keys: "I",
            action: "extra: integer-only Bresenham instead of the float one",
        },
        Control {
            keys: "A",
            action: "extra: antialiased lines (Xiaolin Wu; replaces either Bresenham while on)",
        },
        Control {
            keys: "C",
            action: "extra: Cohen-Sutherland clipping instead of discarding fragments",
        },
        Control {
            keys: "X",
            action: "delete all segments",
        },
    ];

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let view = RasterView::new(ctx.shaders_mut(), DEFAULT_FRAGMENT_PX)?;
        Ok(Vjezba1 {
            raster: view.new_raster(ctx.screen()),
            view,
            segments: Vec::new(),
            pending: None,
            odsijecanje: false,
            color_by_length: false,
            integer: false,
            antialiased: false,
            cohen_sutherland: false,
        })
    }

    fn input(&mut self, ctx: &mut Ctx, event: &Input) {
        let changed = match (self.view.pressed(ctx.screen(), event), event) {
            (Some((MouseButton::Left, fragment)), _) => {
                self.click(ctx, fragment);
                true
            }
            (Some((MouseButton::Right, _)), _) => {
                // BEGIN SOLUTION
                // task: a right click inverts `odsijecanje` and redraws (lab 1, 1.2)
                // starter: missing!();
                // starter: false
                self.odsijecanje = !self.odsijecanje;
                ctx.say(format!("odsijecanje: {}", on_off(self.odsijecanje)));
                true
                // END SOLUTION
            }
            (_, Input::KeyPress(key)) => self.key(ctx, *key),
            _ => false,
        };
        if changed {
            self.view.invalidate();
        }
    }

    fn render(&mut self, ctx: &mut Ctx) {
        if self.view.prepare(ctx.screen(), &mut self.raster) {
            self.redraw();
        }
        self.view.draw(ctx.screen(), &self.raster);
    }
}
