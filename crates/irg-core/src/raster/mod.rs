//! The pure-CPU raster of labs 1 and 2: the `Grafika` fragment buffer, line algorithms,
//! clipping and convex polygons. Nothing here calls OpenGL; uploading the raster as a texture
//! lives in the runtime, which re-sends it only when [`Grafika::generation`] changed.
//!
//! Coordinates are fragments with the origin at the bottom-left, y growing upwards, as in the
//! template; [`fragment_from_window`] converts mouse positions.

mod clip;
mod color;
mod grafika;
mod line;
mod polygon;

pub use clip::ClipRect;
pub use color::Color;
pub use grafika::{fragment_from_window, raster_size_for_window, Grafika, DEFAULT_FRAGMENT_PX};
pub use line::{bresenham_float, bresenham_int, length_color, wu_line};
pub use polygon::{
    classify_point, distance_to_nearest_edge, distance_to_nearest_vertex, distance_to_segment,
    edge_equations, fill_convex, interior_angle_deg, is_convex, orientation, signed_area2,
    validate, would_stay_convex, EdgeEquation, Orientation, PointClass, PolygonError,
};
