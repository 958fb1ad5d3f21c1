//! Finding shaders and resources, and importing models into plain CPU data.
pub mod import;
mod resolver;

pub use resolver::*;
