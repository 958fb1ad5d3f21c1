//! Draws a scene's objects grouped by mesh and shader, binding each program and VAO once.
use glam::Mat4;

use super::material::Material;
use super::mesh::Mesh;
use super::transform::Transform;
use crate::gl::Shader;

/// Which mesh of a [`Renderer`] an object uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshId(usize);

/// One thing in the scene: a mesh drawn with a shader at a transform, with a material.
#[derive(Debug, Clone)]
pub struct Object {
    /// The mesh (owned by the renderer, so many objects can share one upload).
    pub mesh: MeshId,
    /// The program it is drawn with.
    pub shader: Shader,
    /// Where it is.
    pub transform: Transform,
    /// How it reflects light.
    pub material: Material,
    /// Hidden objects are skipped.
    pub visible: bool,
}

impl Object {
    /// A visible object with the default material at the origin.
    pub fn new(mesh: MeshId, shader: Shader) -> Self {
        Object {
            mesh,
            shader,
            transform: Transform::default(),
            material: Material::default(),
            visible: true,
        }
    }
}

/// What one [`Renderer::draw`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DrawStats {
    /// Groups of objects sharing mesh and shader (one program and VAO bind each).
    pub groups: usize,
    /// Draw calls issued.
    pub draws: usize,
}

/// Holds the scene's meshes and objects and draws them.
///
/// Objects that share a mesh and a shader are drawn together as in panel 4a of primjerOpenGL, which
/// lab 5.2.1 asks for: the program, the VAO and the view and projection uniforms are set once per
/// group, then only the model matrix (and the material) changes per object before each
/// `glDrawElements`. Instancing (panel 4b) would save the per-object uniform calls, but it needs
/// every shader to read the model matrix as an attribute, and the labs pass it as a uniform; at the
/// scene sizes of the labs the uniform loop is not the bottleneck (see the vjezba5a benchmark).
#[derive(Default)]
pub struct Renderer {
    meshes: Vec<Mesh>,
    /// The objects, in the order they were added.
    pub objects: Vec<Object>,
    order: Vec<usize>,
}

impl Renderer {
    /// An empty scene.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes a mesh and returns its id for [`Object::mesh`].
    pub fn add_mesh(&mut self, mesh: Mesh) -> MeshId {
        self.meshes.push(mesh);
        MeshId(self.meshes.len() - 1)
    }

    /// The mesh with this id.
    pub fn mesh(&self, id: MeshId) -> &Mesh {
        &self.meshes[id.0]
    }

    /// The mesh with this id, to change it (normals, transform).
    pub fn mesh_mut(&mut self, id: MeshId) -> &mut Mesh {
        &mut self.meshes[id.0]
    }

    /// All meshes, in the order they were added.
    pub fn meshes_mut(&mut self) -> &mut [Mesh] {
        &mut self.meshes
    }

    /// Adds an object; returns its index in [`Renderer::objects`].
    pub fn add(&mut self, object: Object) -> usize {
        self.objects.push(object);
        self.objects.len() - 1
    }

    /// Draws every visible object: V' = P * V * M * v with `u_projection`, `u_view`, `u_model` as
    /// three separate uniforms, plus `u_normal_matrix` (mat3(transpose(inverse(M))), for normals in
    /// world space) and the material (`u_material.*`). `per_shader` runs once per group after the
    /// shader is bound, to set what the exercise adds (lights, the eye, switches).
    pub fn draw(
        &mut self,
        view: &Mat4,
        projection: &Mat4,
        mut per_shader: impl FnMut(&Shader),
    ) -> DrawStats {
        let objects = &self.objects;
        self.order.clear();
        self.order
            .extend((0..objects.len()).filter(|&i| objects[i].visible));
        // Stable sort keeps insertion order within a group (it matters when depth testing is off).
        self.order
            .sort_by_key(|&i| (objects[i].mesh, objects[i].shader.program().0.get()));
        let mut stats = DrawStats::default();
        let mut current: Option<(MeshId, u32)> = None;
        for &i in &self.order {
            let object = &objects[i];
            let key = (object.mesh, object.shader.program().0.get());
            let mesh = &self.meshes[object.mesh.0];
            if current != Some(key) {
                current = Some(key);
                stats.groups += 1;
                object.shader.bind();
                object.shader.set_mat4("u_view", view);
                object.shader.set_mat4("u_projection", projection);
                per_shader(&object.shader);
                // After `per_shader`, which may draw with another VAO of its own.
                mesh.bind();
            }
            let model = object.transform.model_matrix();
            object.shader.set_mat4("u_model", &model);
            object
                .shader
                .set_mat3("u_normal_matrix", &crate::math::normal_matrix(&model));
            object.material.apply(&object.shader);
            mesh.draw_bound();
            stats.draws += 1;
        }
        stats
    }
}
