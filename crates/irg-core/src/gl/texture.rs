//! Placeholder: textures are written with primjer-assimp / lab 9.
/// A 2D texture loaded from a file.
pub struct Texture;
