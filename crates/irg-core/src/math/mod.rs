//! The maths of the refresher chapter and of labs 4 and 5, written out by hand as the labs ask.
//!
//! Conventions: column vectors, a transform acts as `V' = M * V` (the second convention of lab 5,
//! the one OpenGL shaders use), and every matrix is a plain glam type so it can be uploaded as a
//! uniform directly. Nothing here allocates except [`solve_n`], whose size is only known at run time.

mod plane;
mod solve;
mod transform;

pub use plane::Plane;
pub use solve::{barycentric, solve3, solve_n, Barycentric};
pub use transform::{frustum, look_at, rotate3d, scale3d, translate3d};

/// What can go wrong in the maths of this module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MathError {
    /// The system matrix has no inverse, so there is no unique solution.
    #[error(
        "the {size}x{size} system matrix is singular (its determinant is ~0): the equations are \
         dependent, so there is no unique solution; check that the rows are not multiples of each other"
    )]
    SingularMatrix {
        /// Number of rows (and columns) of the matrix.
        size: usize,
    },
    /// The matrix and the right-hand side do not describe the same system.
    #[error(
        "a system with {rhs_len} unknowns needs {expected} matrix elements (row-major n*n), got {found}"
    )]
    DimensionMismatch {
        /// Length of the right-hand side, i.e. n.
        rhs_len: usize,
        /// n * n.
        expected: usize,
        /// Length of the matrix slice that was passed.
        found: usize,
    },
    /// An input held NaN or infinity, which would silently poison every result.
    #[error("the input contains NaN or infinity; check where the numbers come from")]
    NonFinite,
    /// The three vertices of a triangle do not span a plane, so barycentric coordinates are not
    /// defined even after the manual's row replacement.
    #[error(
        "the triangle is degenerate (its vertices are collinear or coincide): barycentric \
         coordinates are undefined"
    )]
    DegenerateTriangle,
    /// The parameters of [`frustum`] do not describe a view volume.
    #[error("invalid view volume for frustum: {reason}")]
    InvalidFrustum {
        /// Which condition failed, in words.
        reason: &'static str,
    },
}

/// The matrix that takes normals to world space with a model matrix `m`: mat3(transpose(inverse(m)))
/// (lab 8's hint). A non-uniform scale would tilt normals under `m` itself; the inverse transpose
/// keeps them perpendicular to the surface.
pub fn normal_matrix(m: &glam::Mat4) -> glam::Mat3 {
    glam::Mat3::from_mat4(*m).inverse().transpose()
}
