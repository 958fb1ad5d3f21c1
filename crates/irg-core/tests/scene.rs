//! The scene classes on an offscreen context: `Mesh` loads the manual's cube with outward faces and
//! re-sends its vertices once per change, and `Renderer` draws objects sharing a mesh and a shader
//! as one group. (Lab 4's normalisation is tested in vjezba4, whose code it is.)

use std::path::PathBuf;

use irg_core::app::{Ctx, Exercise};
use irg_core::assets::import::MeshData;
use irg_core::assets::Assets;
use irg_core::geometry::{face_normal, GeometryError};
use irg_core::gl::Shader;
use irg_core::glam::{Mat4, Quat, Vec3};
use irg_core::scene::{DrawStats, Mesh, MeshError, Object, Renderer};
use irg_core::testing::{self, TestRun};

/// Only provides the context and one shader; the tests build meshes on its context themselves.
struct Probe {
    shader: Shader,
}

impl Exercise for Probe {
    const TITLE: &'static str = "scene test";

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        Ok(Probe {
            shader: ctx.load_shader(&["common/solid.vert", "common/solid.frag"])?,
        })
    }

    fn render(&mut self, _ctx: &mut Ctx) {}
}

fn start() -> Option<TestRun<Probe>> {
    testing::run::<Probe>(Some((64, 64)), "")
}

fn resource(name: &str) -> PathBuf {
    Assets::locate()
        .and_then(|a| a.resource(name))
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn kocka_has_eight_vertices_and_twelve_outward_triangles() {
    let Some(run) = start() else { return };
    let (mesh, _material) = Mesh::load(run.ctx().gl_rc(), &resource("kocka.obj")).unwrap();
    assert_eq!(mesh.positions().len(), 8);
    assert_eq!(mesh.triangle_count(), 12);
    let mut distinct = mesh.positions().to_vec();
    distinct.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
    distinct.dedup();
    assert_eq!(distinct.len(), 8, "{distinct:?}");
    // Outward normals (formula 4.2 on counter-clockwise faces): the centre lies half the cube's
    // size behind every face. (Lab 4's plane test on this cube is in vjezba4's tests.)
    let centre = mesh.bounding_box().unwrap().centre();
    assert_eq!(centre, Vec3::splat(0.5));
    for (k, t) in mesh.indices().chunks_exact(3).enumerate() {
        let [a, b, c] = [0, 1, 2].map(|i| mesh.positions()[t[i] as usize]);
        let behind = face_normal(a, b, c).dot(centre - a);
        assert!(behind < -0.49, "triangle {k} faces inwards: {t:?}");
    }
    drop(mesh);
    assert_eq!(run.gl_errors(), 0);
}

/// A stand-in for a lab's normal formula (the template has none; lab 8's is vjezba8c's): every
/// vertex's normal points away from the centroid of the positions.
fn radial(positions: &[Vec3], _indices: &[u32]) -> Result<Vec<Vec3>, GeometryError> {
    let centre = positions.iter().sum::<Vec3>() / positions.len().max(1) as f32;
    Ok(positions
        .iter()
        .map(|p| (*p - centre).normalize_or_zero())
        .collect())
}

fn one_normal_too_few(positions: &[Vec3], indices: &[u32]) -> Result<Vec<Vec3>, GeometryError> {
    let mut n = radial(positions, indices)?;
    n.pop();
    Ok(n)
}

/// A file without normals gives zero normals until the lab's formula is set; then the formula's
/// normals, computed again from the new positions when the mesh is transformed; file normals turn
/// with the normal matrix. Each change is one upload.
#[test]
fn normals_come_from_the_file_or_the_labs_formula() {
    let Some(mut run) = start() else { return };
    let gl = run.ctx().gl_rc().clone();
    let (mut mesh, _) = Mesh::load(&gl, &resource("kocka.obj")).unwrap();
    assert!(mesh.normals().iter().all(|n| *n == Vec3::ZERO));
    assert!(!mesh.computed_normals());
    assert!(
        !mesh.use_computed_normals(true),
        "no formula: nothing to compute"
    );
    assert_eq!(mesh.uploads(), 1, "one upload when the mesh is made");
    assert!(matches!(
        mesh.set_normal_formula(one_normal_too_few),
        Err(MeshError::Attribute { .. })
    ));
    mesh.set_normal_formula(radial).unwrap();
    assert!(mesh.computed_normals());
    assert_eq!(mesh.normals(), radial(mesh.positions(), &[]).unwrap());
    assert_eq!(mesh.uploads(), 2);

    let (positions, normals) = (mesh.positions().to_vec(), mesh.normals().to_vec());
    let turn = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let m = Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))
        * Mat4::from_quat(turn)
        * Mat4::from_scale(Vec3::splat(3.0));
    mesh.apply_transform(m);
    assert_eq!(mesh.uploads(), 3);
    for (i, (p, n)) in positions.iter().zip(&normals).enumerate() {
        assert!(mesh.positions()[i].abs_diff_eq(m.transform_point3(*p), 1e-5));
        // Computed again from the moved positions: radial normals only turn with the body.
        assert!(
            mesh.normals()[i].abs_diff_eq(turn * *n, 1e-5),
            "{} vs {}",
            mesh.normals()[i],
            turn * *n
        );
    }
    // Frames draw without sending anything again.
    run.script("frames 3");
    assert_eq!(mesh.uploads(), 3);

    // File normals stay the file's (the formula only on request) and turn with the mesh.
    let data = MeshData {
        name: "tilted".into(),
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: vec![Vec3::new(0.0, 0.6, 0.8); 3],
        uvs: Vec::new(),
        tangents: Vec::new(),
        bitangents: Vec::new(),
        indices: vec![0, 1, 2],
        material_index: 0,
    };
    let mut file = Mesh::new(&gl, &data).unwrap();
    file.set_normal_formula(radial).unwrap();
    assert!(!file.computed_normals());
    file.apply_transform(Mat4::from_quat(turn));
    assert!(file
        .normals()
        .iter()
        .all(|n| n.abs_diff_eq(turn * Vec3::new(0.0, 0.6, 0.8), 1e-5)));
    assert!(file.use_computed_normals(true));
    assert!(!file.use_computed_normals(false));
    assert!(file
        .normals()
        .iter()
        .all(|n| n.abs_diff_eq(turn * Vec3::new(0.0, 0.6, 0.8), 1e-5)));
    drop((mesh, file));
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn renderer_groups_objects_sharing_mesh_and_shader() {
    let Some(run) = start() else { return };
    let gl = run.ctx().gl_rc();
    let shader = run.exercise().shader.clone();
    let mut renderer = Renderer::new();
    let cube = renderer.add_mesh(Mesh::load(gl, &resource("kocka.obj")).unwrap().0);
    let mut left = Object::new(cube, shader.clone());
    left.transform.position = Vec3::new(-2.0, 0.0, 0.0);
    let right = Object::new(cube, shader.clone());
    renderer.add(left);
    renderer.add(right);
    let (view, projection) = (Mat4::IDENTITY, Mat4::IDENTITY);
    let mut per_group = 0;
    let stats = renderer.draw(&view, &projection, |_| per_group += 1);
    assert_eq!(
        stats,
        DrawStats {
            groups: 1,
            draws: 2
        }
    );
    assert_eq!(per_group, 1);
    // Another mesh with the same shader makes a second group, wherever it was added.
    let other = renderer.add_mesh(Mesh::load(gl, &resource("scene/cube_uv.obj")).unwrap().0);
    renderer.objects.insert(1, Object::new(other, shader));
    assert_eq!(
        renderer.draw(&view, &projection, |_| {}),
        DrawStats {
            groups: 2,
            draws: 3
        }
    );
    renderer.objects[0].visible = false;
    assert_eq!(
        renderer.draw(&view, &projection, |_| {}),
        DrawStats {
            groups: 2,
            draws: 2
        }
    );
    drop(renderer);
    assert_eq!(run.gl_errors(), 0);
}
