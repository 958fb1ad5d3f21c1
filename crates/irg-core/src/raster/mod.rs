//! The pure-CPU raster of labs 1 and 2, the template part of it: the `Grafika` fragment buffer
//! (set, get and blend a fragment, clear, fill a row) and its `Color`. Nothing here calls OpenGL;
//! uploading the raster as a texture lives in the runtime, which re-sends it only when
//! [`Grafika::generation`] changed.
//!
//! What the labs ask the student to write lives in the lab crates: the line algorithms
//! (Bresenham, Wu), the colour by line length and the clipping rectangle with Cohen-Sutherland in
//! `crates/vjezba1/src/line.rs` and `crates/vjezba1/src/clip.rs`, the convex polygon algorithms
//! in `crates/vjezba2/src/polygon.rs`.
//!
//! Coordinates are fragments with the origin at the bottom-left, y growing upwards, as in the
//! template; [`fragment_from_window`] converts mouse positions.

mod color;
mod grafika;

pub use color::Color;
pub use grafika::{fragment_from_window, raster_size_for_window, Grafika, DEFAULT_FRAGMENT_PX};
