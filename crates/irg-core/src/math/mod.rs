//! The maths the template itself needs; the labs write theirs in their own crates (the
//! refresher's linear systems and barycentric coordinates in primjer-glm, lab 4's plane equation
//! in vjezba4, lab 5's matrices in vjezba5b).
//!
//! Conventions: column vectors, a transform acts as `V' = M * V` (the second convention of lab 5,
//! the one OpenGL shaders use), and every matrix is a plain glam type so it can be uploaded as a
//! uniform directly.

/// The matrix that takes normals to world space with a model matrix `m`: mat3(transpose(inverse(m)))
/// (lab 8's hint). A non-uniform scale would tilt normals under `m` itself; the inverse transpose
/// keeps them perpendicular to the surface.
pub fn normal_matrix(m: &glam::Mat4) -> glam::Mat3 {
    glam::Mat3::from_mat4(*m).inverse().transpose()
}

/// The world axis that makes the largest angle with the unit vector `dir`; its cross product with
/// `dir` is therefore never close to zero. A view matrix whose view-up is parallel to the viewing
/// direction takes this axis instead, so looking straight up or down stays finite.
pub fn least_parallel_axis(dir: glam::Vec3) -> glam::Vec3 {
    let a = dir.abs();
    if a.x <= a.y && a.x <= a.z {
        glam::Vec3::X
    } else if a.y <= a.z {
        glam::Vec3::Y
    } else {
        glam::Vec3::Z
    }
}
