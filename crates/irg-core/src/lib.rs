//! irg-core: everything the irglab-rs exercises share.
//!
//! Dependencies point one way (see ARCHITECTURE.md): [`input`], [`raster`], [`math`],
//! [`geometry`], [`assets`] and [`missing`](mod@missing) are pure CPU code; [`gl`] wraps glow; [`scene`] builds on both;
//! [`app`] is the runtime that drives an [`Exercise`] in a window or headless. Exercises see this crate and glam, never winit or glutin.
pub mod app;
pub mod assets;
pub mod geometry;
pub mod gl;
pub mod input;
pub mod math;
pub mod missing;
pub mod raster;
pub mod scene;
pub mod testing;

pub use app::{run, Ctx, Exercise, Input, Key, MouseButton};
pub use glam;
pub use glow;
