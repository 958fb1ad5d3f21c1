//! A model as one drawable body: CPU arrays (positions, normals, tangent frames) and a VAO.
use std::path::Path;
use std::rc::Rc;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use glow::HasContext;

use super::material::Material;
use crate::assets::import::{load_model, ImportError, MaterialData, MeshData, ModelData};
use crate::geometry::{triangles, Aabb, GeometryError};
use crate::gl::{as_bytes, GlError, GlObject};

/// Floats per interleaved vertex: position 3, normal 3, uv 2, tangent 4 (attribute locations 0, 1,
/// 2, 3 in every shader of the project). The tangent's w is its handedness: +1 when the bitangent
/// is N x T, -1 where the texture is mirrored (see [`tangent_frames`]).
pub const FLOATS_PER_VERTEX: usize = 12;

/// Why a mesh could not be made.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The model file could not be imported.
    #[error(transparent)]
    Import(#[from] ImportError),
    /// The data is inconsistent (bad indices, no points).
    #[error("{0}")]
    Geometry(#[from] GeometryError),
    /// Attribute arrays of different lengths.
    #[error("mesh `{name}`: {what} has {found} entries for {expected} positions")]
    Attribute {
        /// Mesh name.
        name: String,
        /// Which array.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The number of positions.
        expected: usize,
    },
    /// GL refused to create the vertex array or a buffer.
    #[error(transparent)]
    Gl(#[from] GlError),
}

/// How a lab computes vertex normals from a mesh's positions and triangle indices (three per
/// triangle), one normal per position. Lab 8's formula 8.1 is `vjezba8c::vertex_normals`; the
/// template has none of its own, so a mesh without normals in its file has zero normals until a
/// lab gives it a formula ([`Mesh::set_normal_formula`]).
pub type NormalFormula = fn(&[Vec3], &[u32]) -> Result<Vec<Vec3>, GeometryError>;

/// Joins all meshes of a model into one (indices offset), so a whole model can be normalised and
/// drawn as one body. An attribute that some meshes lack is dropped for normals (a lab computes
/// them by formula 8.1 instead) and zero-filled for uvs and tangents.
pub fn merge_meshes(model: &ModelData) -> MeshData {
    let all_normals = model.meshes.iter().all(|m| !m.normals.is_empty());
    let any_uvs = model.meshes.iter().any(|m| !m.uvs.is_empty());
    let any_tangents = model.meshes.iter().any(|m| !m.tangents.is_empty());
    let mut out = MeshData {
        name: model
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        positions: Vec::new(),
        normals: Vec::new(),
        uvs: Vec::new(),
        tangents: Vec::new(),
        bitangents: Vec::new(),
        indices: Vec::new(),
        material_index: model.meshes.first().map_or(0, |m| m.material_index),
    };
    for m in &model.meshes {
        let base = out.positions.len() as u32;
        let n = m.positions.len();
        out.positions.extend_from_slice(&m.positions);
        if all_normals {
            out.normals.extend_from_slice(&m.normals);
        }
        if any_uvs {
            out.uvs.extend(
                m.uvs
                    .iter()
                    .copied()
                    .chain(std::iter::repeat(Vec2::ZERO))
                    .take(n),
            );
        }
        if any_tangents {
            for (merged, part) in [
                (&mut out.tangents, &m.tangents),
                (&mut out.bitangents, &m.bitangents),
            ] {
                merged.extend(
                    part.iter()
                        .copied()
                        .chain(std::iter::repeat(Vec3::ZERO))
                        .take(n),
                );
            }
        }
        out.indices.extend(m.indices.iter().map(|i| i + base));
    }
    out
}

/// The tangent frames the shaders get: each tangent with its handedness in w, -1 where the
/// import's bitangent points against N x T (the texture is mirrored there, as on the mirrored half
/// of a symmetric model), else +1. A shader then rebuilds B = w (N x T) and needs no third
/// attribute. Without bitangents every frame is right-handed.
pub fn tangent_frames(normals: &[Vec3], tangents: &[Vec3], bitangents: &[Vec3]) -> Vec<Vec4> {
    tangents
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let n = normals.get(i).copied().unwrap_or(Vec3::ZERO);
            let mirrored = bitangents.get(i).is_some_and(|b| n.cross(*t).dot(*b) < 0.0);
            t.extend(if mirrored { -1.0 } else { 1.0 })
        })
        .collect()
}

/// Interleaves the attributes for the GPU (missing uvs or tangents become zeros).
pub fn interleave(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: &[Vec2],
    tangents: &[Vec4],
) -> Vec<f32> {
    let mut out = Vec::with_capacity(positions.len() * FLOATS_PER_VERTEX);
    for (i, p) in positions.iter().enumerate() {
        let n = normals.get(i).copied().unwrap_or(Vec3::ZERO);
        let uv = uvs.get(i).copied().unwrap_or(Vec2::ZERO);
        let t = tangents.get(i).copied().unwrap_or(Vec4::ZERO);
        out.extend_from_slice(&[p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y, t.x, t.y, t.z, t.w]);
    }
    out
}

/// A triangle mesh: the CPU arrays and their GPU copy (VAO + interleaved VBO + EBO).
///
/// The CPU arrays are the truth; every change ([`Mesh::apply_transform`],
/// [`Mesh::set_normal_formula`], [`Mesh::use_computed_normals`]) rewrites them and refreshes the
/// GPU copy once.
pub struct Mesh {
    gl: Rc<glow::Context>,
    name: String,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    file_normals: Vec<Vec3>,
    formula: Option<NormalFormula>,
    computed_normals: bool,
    uvs: Vec<Vec2>,
    tangents: Vec<Vec4>,
    indices: Vec<u32>,
    vao: glow::VertexArray,
    vbo: glow::Buffer,
    ebo: glow::Buffer,
    uploads: u32,
    binds: std::cell::Cell<u32>,
}

impl Mesh {
    /// Uploads a mesh. When the data has no normals they are zero until a lab gives the mesh a
    /// [`NormalFormula`] ([`Mesh::set_normal_formula`], lab 8's formula 8.1).
    pub fn new(gl: &Rc<glow::Context>, data: &MeshData) -> Result<Self, MeshError> {
        let n = data.positions.len();
        let check = |what: &'static str, len: usize| {
            if len != 0 && len != n {
                Err(MeshError::Attribute {
                    name: data.name.clone(),
                    what,
                    found: len,
                    expected: n,
                })
            } else {
                Ok(())
            }
        };
        check("normals", data.normals.len())?;
        check("uvs", data.uvs.len())?;
        check("tangents", data.tangents.len())?;
        check("bitangents", data.bitangents.len())?;
        // Only whole triangles of existing vertices are drawn: the check is what is wanted here,
        // not the triangles themselves.
        let _ = triangles(&data.positions, &data.indices)?;
        // SAFETY: objects are created on the current context and filled below.
        let (vao, vbo, ebo) = unsafe {
            (
                gl.create_vertex_array()
                    .map_err(GlError::creating(GlObject::VertexArray))?,
                gl.create_buffer()
                    .map_err(GlError::creating(GlObject::Buffer))?,
                gl.create_buffer()
                    .map_err(GlError::creating(GlObject::Buffer))?,
            )
        };
        let normals = if data.normals.is_empty() {
            vec![Vec3::ZERO; n]
        } else {
            data.normals.clone()
        };
        let tangents = tangent_frames(&normals, &data.tangents, &data.bitangents);
        let mut mesh = Mesh {
            gl: Rc::clone(gl),
            name: data.name.clone(),
            positions: data.positions.clone(),
            normals,
            file_normals: data.normals.clone(),
            formula: None,
            computed_normals: false,
            uvs: data.uvs.clone(),
            tangents,
            indices: data.indices.clone(),
            vao,
            vbo,
            ebo,
            uploads: 0,
            binds: std::cell::Cell::new(0),
        };
        mesh.configure();
        Ok(mesh)
    }

    /// Imports a model file, joins its meshes and uploads them; returns the mesh and the Phong
    /// material of its first part (the default material when the file has none).
    pub fn load(gl: &Rc<glow::Context>, path: &Path) -> Result<(Self, Material), MeshError> {
        let (mesh, data) = Mesh::load_with_material(gl, path)?;
        Ok((mesh, Material::from(&data)))
    }

    /// As [`Mesh::load`], but returns the whole material of the file, texture paths included
    /// (labs 9 and 10 load its maps). Import warnings (a missing texture, skipped lines) are logged
    /// as warnings, which the default log level shows.
    pub fn load_with_material(
        gl: &Rc<glow::Context>,
        path: &Path,
    ) -> Result<(Self, MaterialData), MeshError> {
        let model = load_model(path)?;
        for w in &model.warnings {
            log::warn!("{}: {w}", path.display());
        }
        let data = merge_meshes(&model);
        let material = model
            .materials
            .get(data.material_index)
            .cloned()
            .unwrap_or_default();
        Ok((Mesh::new(gl, &data)?, material))
    }

    fn configure(&mut self) {
        let gl = &self.gl;
        let stride = (FLOATS_PER_VERTEX * 4) as i32;
        // SAFETY: the VAO, VBO and EBO belong to this mesh; the EBO binding is VAO state.
        unsafe {
            gl.bind_vertex_array(Some(self.vao));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.vbo));
            for (location, size, offset) in [(0, 3, 0), (1, 3, 3), (2, 2, 6), (3, 4, 8)] {
                gl.enable_vertex_attrib_array(location);
                gl.vertex_attrib_pointer_f32(
                    location,
                    size,
                    glow::FLOAT,
                    false,
                    stride,
                    offset * 4,
                );
            }
            gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(self.ebo));
            gl.buffer_data_u8_slice(
                glow::ELEMENT_ARRAY_BUFFER,
                as_bytes(&self.indices),
                glow::STATIC_DRAW,
            );
            gl.bind_vertex_array(None);
        }
        self.upload_vertices();
    }

    fn upload_vertices(&mut self) {
        let data = interleave(&self.positions, &self.normals, &self.uvs, &self.tangents);
        // SAFETY: the VBO belongs to this mesh.
        unsafe {
            self.gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.vbo));
            self.gl
                .buffer_data_u8_slice(glow::ARRAY_BUFFER, as_bytes(&data), glow::STATIC_DRAW);
            self.gl.bind_buffer(glow::ARRAY_BUFFER, None);
        }
        self.uploads += 1;
    }

    /// Rewrites the vertices with `m` (normals with its inverse transpose) and refreshes the GPU
    /// copy. This is how lab 4's normalisation (`vjezba4::normalize`) is applied: once, to the
    /// data.
    pub fn apply_transform(&mut self, m: Mat4) {
        let normal_matrix = crate::math::normal_matrix(&m);
        let linear = Mat3::from_mat4(m);
        for p in &mut self.positions {
            *p = m.transform_point3(*p);
        }
        for list in [&mut self.normals, &mut self.file_normals] {
            for n in list.iter_mut() {
                *n = (normal_matrix * *n).normalize_or_zero();
            }
        }
        // Computed normals are computed again from the new positions: a formula of normalised
        // face normals is not linear in them (a non-uniform scale changes their weights).
        if self.computed_normals {
            if let Some(normals) = self.computed() {
                self.normals = normals;
            }
        }
        // A mirroring transform (negative determinant) turns every frame's handedness over.
        let flip = if linear.determinant() < 0.0 {
            -1.0
        } else {
            1.0
        };
        for t in &mut self.tangents {
            *t = (linear * t.truncate())
                .normalize_or_zero()
                .extend(t.w * flip);
        }
        self.upload_vertices();
    }

    /// Gives the mesh the lab's formula for vertex normals (lab 8's formula 8.1,
    /// `vjezba8c::vertex_normals`). A mesh whose file has no normals uses it at once; one that has
    /// them keeps the file's until [`Mesh::use_computed_normals`] switches.
    ///
    /// # Errors
    /// [`MeshError::Attribute`] when the formula gives a normal count other than the positions',
    /// [`MeshError::Geometry`] when it fails; the mesh keeps its normals then.
    pub fn set_normal_formula(&mut self, formula: NormalFormula) -> Result<(), MeshError> {
        let normals = self.checked(formula)?;
        self.formula = Some(formula);
        if self.file_normals.is_empty() {
            self.normals = normals;
            self.computed_normals = true;
            self.upload_vertices();
        }
        Ok(())
    }

    /// Switches between the file's normals and those of the lab's formula
    /// ([`Mesh::set_normal_formula`]); without a formula nothing changes. When the file has no
    /// normals the computed ones are always used. Returns whether computed normals are now in use.
    pub fn use_computed_normals(&mut self, computed: bool) -> bool {
        let computed = computed || self.file_normals.is_empty();
        if computed != self.computed_normals {
            let normals = if computed {
                self.computed()
            } else {
                Some(self.file_normals.clone())
            };
            if let Some(normals) = normals {
                self.normals = normals;
                self.computed_normals = computed;
                self.upload_vertices();
            }
        }
        self.computed_normals
    }

    /// The normals of the lab's formula for the current positions, when it has one that works.
    fn computed(&self) -> Option<Vec<Vec3>> {
        let formula = self.formula?;
        self.checked(formula).ok()
    }

    fn checked(&self, formula: NormalFormula) -> Result<Vec<Vec3>, MeshError> {
        let normals = formula(&self.positions, &self.indices)?;
        if normals.len() != self.positions.len() {
            return Err(MeshError::Attribute {
                name: self.name.clone(),
                what: "the normal formula's result",
                found: normals.len(),
                expected: self.positions.len(),
            });
        }
        Ok(normals)
    }

    /// Whether the normals in use were computed by the lab's formula (8.1) rather than read from the
    /// file (or left zero, without a formula).
    pub fn computed_normals(&self) -> bool {
        self.computed_normals
    }

    /// The axis-aligned bounding box of the positions.
    pub fn bounding_box(&self) -> Result<Aabb, MeshError> {
        Ok(Aabb::from_points(&self.positions)?)
    }

    /// Binds the VAO and draws all triangles with `glDrawElements`.
    pub fn draw(&self) {
        self.bind();
        self.draw_bound();
    }

    /// Binds the VAO (counted, see [`Mesh::binds`]), for several [`Mesh::draw_bound`] in a row.
    pub fn bind(&self) {
        // SAFETY: the VAO belongs to this mesh.
        unsafe { self.gl.bind_vertex_array(Some(self.vao)) };
        self.binds.set(self.binds.get() + 1);
    }

    /// Draws all triangles with `glDrawElements`, with this mesh's VAO already bound by
    /// [`Mesh::bind`] (as the renderer does once per group of objects).
    pub fn draw_bound(&self) {
        // SAFETY: the caller bound this mesh's VAO, whose EBO holds `indices.len()` u32 indices.
        unsafe {
            self.gl.draw_elements(
                glow::TRIANGLES,
                self.indices.len() as i32,
                glow::UNSIGNED_INT,
                0,
            );
        }
    }

    /// How many times the VAO was bound ([`Mesh::bind`], [`Mesh::draw`]): tests check that a
    /// group of objects sharing the mesh binds it once.
    pub fn binds(&self) -> u32 {
        self.binds.get()
    }

    /// The VAO, for exercises that issue their own draw calls.
    pub fn vao(&self) -> glow::VertexArray {
        self.vao
    }

    /// Name from the file.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Vertex positions.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Vertex normals in use.
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// Texture coordinates (empty when the file has none).
    pub fn uvs(&self) -> &[Vec2] {
        &self.uvs
    }

    /// Tangents with their handedness in w (empty when the file has none; see [`tangent_frames`]).
    pub fn tangents(&self) -> &[Vec4] {
        &self.tangents
    }

    /// Triangle indices, three per face.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// How many times the vertex buffer was uploaded (tests check nothing is re-sent per frame).
    pub fn uploads(&self) -> u32 {
        self.uploads
    }
}

impl Drop for Mesh {
    fn drop(&mut self) {
        // SAFETY: the objects belong to this mesh and are not used after it.
        unsafe {
            self.gl.delete_vertex_array(self.vao);
            self.gl.delete_buffer(self.vbo);
            self.gl.delete_buffer(self.ebo);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaving_puts_each_attribute_in_its_slot() {
        let v = interleave(
            &[Vec3::new(1.0, 2.0, 3.0)],
            &[Vec3::Z],
            &[Vec2::new(0.5, 0.25)],
            &[],
        );
        assert_eq!(
            v,
            vec![1.0, 2.0, 3.0, 0.0, 0.0, 1.0, 0.5, 0.25, 0.0, 0.0, 0.0, 0.0]
        );
    }

    #[test]
    fn tangent_frames_carry_the_handedness_of_mirrored_uvs() {
        // N = +z, T = +x: B = +y is right-handed (u right, v up); B = -y is a texture mirrored in v,
        // and T = -x with B = +y one mirrored in u.
        let n = [Vec3::Z; 3];
        let t = [Vec3::X, Vec3::X, Vec3::NEG_X];
        let b = [Vec3::Y, Vec3::NEG_Y, Vec3::Y];
        let frames = tangent_frames(&n, &t, &b);
        assert_eq!(
            frames,
            vec![
                Vec3::X.extend(1.0),
                Vec3::X.extend(-1.0),
                Vec3::NEG_X.extend(-1.0)
            ]
        );
        // Rebuilding B = w (N x T) gives the import's bitangent back.
        for (f, b) in frames.iter().zip(b) {
            assert_eq!(Vec3::Z.cross(f.truncate()) * f.w, b);
        }
        assert_eq!(
            tangent_frames(&n, &t, &[]),
            t.map(|t| t.extend(1.0)).to_vec()
        );
    }

    #[test]
    fn merging_offsets_indices_and_drops_partial_normals() {
        let part = |x: f32, normals: bool| MeshData {
            name: "p".into(),
            positions: vec![
                Vec3::new(x, 0.0, 0.0),
                Vec3::new(x, 1.0, 0.0),
                Vec3::new(x, 0.0, 1.0),
            ],
            normals: if normals { vec![Vec3::X; 3] } else { vec![] },
            uvs: vec![Vec2::ONE; 3],
            tangents: vec![],
            bitangents: vec![],
            indices: vec![0, 1, 2],
            material_index: 0,
        };
        let model = ModelData {
            path: "m.obj".into(),
            meshes: vec![part(0.0, true), part(1.0, false)],
            materials: vec![],
            warnings: vec![],
        };
        let m = merge_meshes(&model);
        assert_eq!(m.indices, vec![0, 1, 2, 3, 4, 5]);
        assert_eq!(m.positions.len(), 6);
        assert!(m.normals.is_empty());
        assert_eq!(m.uvs.len(), 6);
        assert_eq!(m.name, "m");
    }
}
