//! Pure-CPU geometry of the template: bounding boxes, face normals, the triangles of an index
//! list. (Lab 4's normalisation and point-and-body tests are in the vjezba4 crate, lab 6's
//! back-face tests in vjezba6, lab 7's Bezier curves in vjezba7, lab 8's vertex normals by formula
//! 8.1 in vjezba8c.)
//!
//! Meshes are passed as plain slices, `positions: &[Vec3]` and `indices: &[u32]` with three indices
//! per triangle, counter-clockwise seen from outside (the convention of lab 4), so the functions
//! work on whatever the importer or a test builds and know nothing about GL buffers.

mod aabb;
mod normals;

pub use aabb::Aabb;
pub use normals::face_normal;

use glam::Vec3;

/// What can go wrong in the geometry of this module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// The index list does not consist of whole triangles.
    #[error("{len} indices is not a multiple of 3: the index list must hold whole triangles")]
    IndexCount {
        /// Number of indices passed.
        len: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "triangle {triangle} refers to vertex {index}, but the mesh has only {vertex_count} \
         vertices (indices start at 0 here; .obj files count from 1)"
    )]
    IndexOutOfRange {
        /// Number of the triangle (index position / 3).
        triangle: usize,
        /// The offending vertex index.
        index: u32,
        /// Number of positions.
        vertex_count: usize,
    },
    /// A bounding box of nothing was asked for.
    #[error("no points were given: a bounding box needs at least one point")]
    NoPoints,
    /// An input held NaN or infinity.
    #[error("the input contains NaN or infinity; check the model or the computation producing it")]
    NonFinite,
    /// Every point coincides, so there is no extent to scale to the 2x2x2 cube (lab 4's
    /// normalisation, `vjezba4::normalization_matrix`).
    #[error(
        "the bounding box has zero extent on every axis (all points coincide): cannot normalise"
    )]
    ZeroExtent,
}

/// The corners of every triangle, after checking once that the index list is whole triangles
/// and every index exists, so per-triangle loops (here and in the labs) never index out of bounds.
/// Each item is the triangle's vertex indices and its three positions.
///
/// # Errors
/// [`GeometryError::IndexCount`] when the indices are not whole triangles,
/// [`GeometryError::IndexOutOfRange`] for an index past the positions.
pub fn triangles<'a>(
    positions: &'a [Vec3],
    indices: &'a [u32],
) -> Result<impl Iterator<Item = ([usize; 3], [Vec3; 3])> + 'a, GeometryError> {
    if !indices.chunks_exact(3).remainder().is_empty() {
        return Err(GeometryError::IndexCount { len: indices.len() });
    }
    if let Some((pos, &index)) = indices
        .iter()
        .enumerate()
        .find(|&(_, &i)| i as usize >= positions.len())
    {
        return Err(GeometryError::IndexOutOfRange {
            triangle: pos / 3,
            index,
            vertex_count: positions.len(),
        });
    }
    Ok(indices.chunks_exact(3).map(move |t| {
        let ids = [t[0] as usize, t[1] as usize, t[2] as usize];
        (ids, ids.map(|i| positions[i]))
    }))
}

/// Meshes shared by the tests of the submodules.
#[cfg(test)]
mod test_meshes {
    use glam::Vec3;

    /// The manual's `kocka.obj` (chapter 4.1, with the first vertex `v 0 0 0` the conversion
    /// lost), its faces converted to 0-based indices, centred at the origin and scaled to
    /// `[-1, 1]^3`. Counter-clockwise seen from outside.
    pub fn cube() -> (Vec<Vec3>, Vec<u32>) {
        let unit = [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 1.0],
            [1.0, 1.0, 0.0],
            [1.0, 1.0, 1.0],
            [0.0, 1.0, 0.0],
            [0.0, 1.0, 1.0],
        ];
        let faces: [u32; 36] = [
            1, 3, 2, 3, 4, 2, 3, 5, 4, 5, 6, 4, 5, 7, 6, 7, 8, 6, 7, 1, 8, 1, 2, 8, 1, 5, 3, 1, 7,
            5, 2, 4, 6, 2, 6, 8,
        ];
        (
            unit.iter()
                .map(|&p| Vec3::from_array(p) * 2.0 - Vec3::ONE)
                .collect(),
            faces.iter().map(|i| i - 1).collect(),
        )
    }
}
