//! Placeholder: the raster upload is written with the raster labs.
/// Shows a `Grafika` as a texture on a full-screen quad.
pub struct RasterView;
