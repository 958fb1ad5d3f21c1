//! vjezba6: the GPU's front faces (body 1 culled in scene space, body 2 in projection space) are
//! the ones `vjezba6::front_faces` computes on the CPU, seen in the picture: the edges
//! of front faces are drawn, those only back faces have are not.

use irg_core::glam::{Mat4, Vec2, Vec3, Vec4};
use irg_core::glow::{self, HasContext};
use irg_core::scene::Camera;
use irg_core::testing::{self, assert_golden, compare, rgb8, TestRun, Tolerance};
use vjezba5a::check::{
    compare_wires, coverage, distance_to_segments, project_edges, scene_segments, triangles,
    unique_edges, wire_near, Picture,
};
use vjezba5a::CLEAR;
use vjezba6::{front_faces, Culling, Vjezba6};

const SIZE: (u32, u32) = (320, 240);

/// Eyes around the cube (looking at the body's centre), one of them nearly in the plane of a face.
fn eyes(centre: Vec3) -> Vec<Vec3> {
    let mut eyes = vec![
        Vec3::new(3.0, 4.0, 1.0),
        Vec3::new(-3.0, 2.0, 4.0),
        Vec3::new(0.5, -4.0, 2.0),
        Vec3::new(4.0, 0.3, -3.0),
        Vec3::new(-2.0, -1.0, -4.0),
    ];
    // 2e-3 in front of the face x = +0.7 of the body (it is scaled by 0.7).
    eyes.push(centre + Vec3::new(0.702, 1.3, 4.0));
    eyes.into_iter()
        .map(|e| {
            if e.distance(centre) < 3.0 {
                centre + (e - centre).normalize() * 4.0
            } else {
                e
            }
        })
        .collect()
}

/// Front-face edges and edges that only back faces have, projected, by the CPU's classification.
struct Expected {
    front: Vec<[Vec2; 2]>,
    back_only: Vec<[Vec2; 2]>,
}

fn expected(run: &TestRun<Vjezba6>, body: usize) -> Expected {
    let scene = &run.exercise().scene;
    let m = scene.model_matrix(body);
    let world: Vec<Vec3> = scene
        .mesh()
        .positions()
        .iter()
        .map(|p| m.transform_point3(*p))
        .collect();
    let indices = scene.mesh().indices();
    let vp = scene.projection_matrix(SIZE) * scene.view_matrix();
    let eye = scene.camera.transform.position;
    let faces = front_faces(&world, indices, eye, vp).unwrap();
    assert_eq!(
        faces.scene, faces.projected,
        "algorithms 1 and 3 disagree on the CPU for eye {eye}"
    );
    let front_tris = triangles(indices)
        .zip(&faces.scene)
        .filter(|(_, f)| **f)
        .map(|(t, _)| t);
    let front_edges = unique_edges(front_tris);
    let back_edges: Vec<(u32, u32)> = unique_edges(triangles(indices))
        .into_iter()
        .filter(|e| !front_edges.contains(e))
        .collect();
    Expected {
        front: project_edges(&world, &front_edges, vp, [0, 0, SIZE.0, SIZE.1], SIZE),
        back_only: project_edges(&world, &back_edges, vp, [0, 0, SIZE.0, SIZE.1], SIZE),
    }
}

/// Points of back-only edges more than 3 px from every front edge: where a wrongly kept back face
/// would show.
fn back_samples(e: &Expected) -> Vec<Vec2> {
    e.back_only
        .iter()
        .flat_map(|[a, b]| (1..20).map(move |k| a.lerp(*b, k as f32 / 20.0)))
        .filter(|p| distance_to_segments(*p, &e.front) > 3.0)
        .collect()
}

fn show_only(run: &mut TestRun<Vjezba6>, body: usize, eye: Vec3) {
    let scene = &mut run.exercise_mut().scene;
    let centre = scene.renderer.objects[body].transform.position;
    for (i, o) in scene.renderer.objects.iter_mut().enumerate() {
        o.visible = i == body;
    }
    scene.camera = Camera::looking_at(eye, centre, Vec3::Y);
    run.script("");
}

#[test]
fn gpu_front_faces_equal_the_cpus_for_both_algorithms() {
    let Some(mut run) = testing::run::<Vjezba6>(Some(SIZE), "") else {
        return;
    };
    for body in 0..2 {
        let centre = run.exercise().scene.renderer.objects[body]
            .transform
            .position;
        for eye in eyes(centre) {
            show_only(&mut run, body, eye);
            let e = expected(&run, body);
            let picture = Picture::new(SIZE.0, SIZE.1, run.image.as_raw());
            compare_wires(&picture, &e.front, rgb8(CLEAR), 1.5)
                .unwrap_or_else(|m| panic!("body {body}, eye {eye}: {m}"));
            let samples = back_samples(&e);
            assert!(
                samples.len() > 10,
                "body {body}, eye {eye}: no back edge to look at"
            );
            assert!(
                samples
                    .iter()
                    .all(|p| !wire_near(&picture, *p, 0, rgb8(CLEAR))),
                "body {body}, eye {eye}: a back edge is drawn"
            );

            // With culling off the same samples are drawn: the check above can fail.
            run.exercise_mut().set_culling(Culling::Off);
            run.script("");
            let all = Picture::new(SIZE.0, SIZE.1, run.image.as_raw());
            let shown = samples
                .iter()
                .filter(|p| wire_near(&all, **p, 1, rgb8(CLEAR)))
                .count();
            assert!(
                shown as f32 >= 0.9 * samples.len() as f32,
                "body {body}, eye {eye}: {shown} of {}",
                samples.len()
            );
            run.exercise_mut().set_culling(Culling::Shaders);
        }
    }
    assert_eq!(run.gl_errors(), 0);
}

/// OpenGL's own culling (key G) leaves the same edges as the geometry shaders.
#[test]
fn opengl_culling_draws_the_same_edges() {
    let Some(mut run) = testing::run::<Vjezba6>(Some(SIZE), "") else {
        return;
    };
    for eye in [Vec3::new(3.0, 4.0, 1.0), Vec3::new(-3.0, -2.0, 4.0)] {
        run.exercise_mut().scene.camera = Camera::looking_at(eye, Vec3::ZERO, Vec3::Y);
        run.script("");
        let ours = run.image.clone();
        run.script("key g");
        assert_eq!(run.exercise().culling, Culling::OpenGl);
        compare(
            &ours,
            &run.image,
            Tolerance {
                channel: 8,
                budget: 0.003,
            },
        )
        .unwrap();
        run.script("key b");
        assert_eq!(run.exercise().culling, Culling::Off);
        assert!(
            compare(&ours, &run.image, Tolerance::default()).is_err(),
            "all edges must differ"
        );
        run.script("key b");
        assert_eq!(run.exercise().culling, Culling::Shaders);
    }
    assert_eq!(run.gl_errors(), 0);
}

/// The default camera and view volume of lab 5, built here: lookAt((3,4,1), 0, y), ±0.5 high at
/// near 1, the width following the aspect of `size`.
fn default_view_projection(size: (u32, u32)) -> Mat4 {
    let aspect = size.0 as f32 / size.1 as f32;
    Mat4::frustum_rh_gl(-0.5 * aspect, 0.5 * aspect, -0.5, 0.5, 1.0, 100.0)
        * Mat4::look_at_rh(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y)
}

/// The projected edges of the front faces (by `front_faces`, scene and projection
/// tests agreeing) of both bodies, seen by `vp` from `eye` through `viewport`.
fn front_segments(
    run: &TestRun<Vjezba6>,
    vp: Mat4,
    eye: Vec3,
    viewport: [u32; 4],
    size: (u32, u32),
) -> Vec<[Vec2; 2]> {
    let scene = &run.exercise().scene;
    let mut out = Vec::new();
    for body in 0..2 {
        let m = scene.model_matrix(body);
        let mesh = scene.renderer.mesh(scene.renderer.objects[body].mesh);
        let world: Vec<Vec3> = mesh
            .positions()
            .iter()
            .map(|p| m.transform_point3(*p))
            .collect();
        let faces = front_faces(&world, mesh.indices(), eye, vp).unwrap();
        let differ: Vec<usize> = (0..faces.scene.len())
            .filter(|&i| faces.scene[i] != faces.projected[i])
            .collect();
        assert!(
            differ.is_empty(),
            "body {body}: algorithms 1 and 3 disagree on the CPU for {} faces, the first {:?}",
            differ.len(),
            &differ[..differ.len().min(5)]
        );
        let front = unique_edges(
            triangles(mesh.indices())
                .zip(&faces.scene)
                .filter(|(_, f)| **f)
                .map(|(t, _)| t),
        );
        out.extend(project_edges(&world, &front, vp, viewport, size));
    }
    out
}

/// Key B: every edge of both bodies, as in lab 5: the wires lie on all the triangle edges
/// projected by the default camera built here (back ones included) and each is drawn; B again
/// culls again, and then the same check fails.
#[test]
fn key_b_draws_every_edge_of_both_bodies() {
    let Some(mut run) = testing::run::<Vjezba6>(Some(SIZE), "key b") else {
        return;
    };
    assert_eq!(run.exercise().culling, Culling::Off);
    let view = Mat4::look_at_rh(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
    let aspect = SIZE.0 as f32 / SIZE.1 as f32;
    let projection = Mat4::frustum_rh_gl(-0.5 * aspect, 0.5 * aspect, -0.5, 0.5, 1.0, 100.0);
    let all = scene_segments(&run.exercise().scene, view, projection, SIZE);
    assert_eq!(all.len(), 2 * 18, "the cube's 18 triangle edges, twice");
    let picture = Picture::new(SIZE.0, SIZE.1, run.image.as_raw());
    compare_wires(&picture, &all, rgb8(CLEAR), 1.5).unwrap();
    run.script("key b");
    assert_eq!(run.exercise().culling, Culling::Shaders);
    let picture = Picture::new(SIZE.0, SIZE.1, run.image.as_raw());
    assert!(
        compare_wires(&picture, &all, rgb8(CLEAR), 1.5).is_err(),
        "culled again, back edges must be missing"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// Key H: both bodies become the robot head (one mesh of thousands of faces), and the GPU's kept
/// faces equal `front_faces` face by face, for each body (scene space for body 1,
/// projection space for body 2) and three eyes; the picture's wires are the front faces' edges.
#[test]
fn key_h_culls_the_robot_heads_back_faces() {
    let Some(mut run) = testing::run::<Vjezba6>(Some(SIZE), "key h") else {
        return;
    };
    let scene = &run.exercise().scene;
    assert!(scene.showing_head());
    let head = scene.renderer.objects[0].mesh;
    assert!(scene.renderer.objects.iter().all(|o| o.mesh == head));
    assert!(scene.renderer.mesh(head).triangle_count() > 1000);
    let eye = Vec3::new(3.0, 4.0, 1.0);
    let front = front_segments(
        &run,
        default_view_projection(SIZE),
        eye,
        [0, 0, SIZE.0, SIZE.1],
        SIZE,
    );
    let picture = Picture::new(SIZE.0, SIZE.1, run.image.as_raw());
    compare_wires(&picture, &front, rgb8(CLEAR), 1.5).unwrap();

    for body in 0..2 {
        let centre = run.exercise().scene.renderer.objects[body]
            .transform
            .position;
        for eye in [
            Vec3::new(3.0, 4.0, 1.0),
            centre + Vec3::new(-3.5, 1.0, 2.0),
            centre + Vec3::new(1.0, -2.0, -3.5),
        ] {
            show_only(&mut run, body, eye);
            let scene = &run.exercise().scene;
            let m = scene.model_matrix(body);
            let mesh = scene.mesh();
            let world: Vec<Vec3> = mesh
                .positions()
                .iter()
                .map(|p| m.transform_point3(*p))
                .collect();
            let vp = scene.projection_matrix(SIZE) * scene.view_matrix();
            let faces = front_faces(&world, mesh.indices(), eye, vp).unwrap();
            let expected = if body == 0 {
                &faces.scene
            } else {
                &faces.projected
            };
            let gpu = gpu_kept_faces(&run, body);
            assert_eq!(gpu.len(), expected.len());
            let differ = gpu.iter().zip(expected).filter(|(a, b)| a != b).count();
            let kept = expected.iter().filter(|k| **k).count();
            assert!(
                differ == 0,
                "body {body}, eye {eye}: {differ} of {} faces differ ({kept} front)",
                gpu.len()
            );
            assert!(kept > 500 && kept < gpu.len() - 500, "{kept}");
        }
    }
    assert_eq!(run.gl_errors(), 0);
}

/// Key R at 900x600: the manual's lookAt((3,4,1), 0, y) and frustum(-0.5, 0.5, -0.5, 0.5, 1, 100)
/// (built here) through the centred 600x600 square: the wires are the front faces' edges
/// projected through that viewport, and nothing is drawn outside it.
#[test]
fn key_r_culls_in_the_manuals_square_view() {
    let Some(run) = testing::run::<Vjezba6>(None, "key r") else {
        return;
    };
    let size = run.image.dimensions();
    assert_eq!(size, (900, 600));
    assert!(run.exercise().scene.manual_check());
    let vp = Mat4::frustum_rh_gl(-0.5, 0.5, -0.5, 0.5, 1.0, 100.0)
        * Mat4::look_at_rh(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y);
    let front = front_segments(&run, vp, Vec3::new(3.0, 4.0, 1.0), [150, 0, 600, 600], size);
    let picture = Picture::new(size.0, size.1, run.image.as_raw());
    compare_wires(&picture, &front, rgb8(CLEAR), 1.5).unwrap();
    for y in 0..size.1 {
        if let Some(x) = (0..150)
            .chain(750..900)
            .find(|&x| vjezba5a::check::is_wire(&picture, x, y, rgb8(CLEAR)))
        {
            panic!("drawn outside the square at ({x}, {y})");
        }
    }
    assert_eq!(run.gl_errors(), 0);
}

/// The golden comparison sees one edge: the longest drawn edge of the golden picture, erased
/// where no other edge runs within 2.5 pixels, fails it; a one-pixel shift or noise passes.
#[test]
fn golden_comparison_sees_one_edge() {
    let size = (900, 600);
    let Some(run) = testing::run::<Vjezba6>(Some(size), "") else {
        return;
    };
    let golden = testing::read_golden("vjezba6");
    let scene = &run.exercise().scene;
    let vp = scene.projection_matrix(size) * scene.view_matrix();
    let edges = unique_edges(triangles(scene.mesh().indices()));
    let picture = Picture::new(size.0, size.1, golden.as_raw());
    let drawn: Vec<[Vec2; 2]> = (0..scene.renderer.objects.len())
        .flat_map(|i| {
            project_edges(
                scene.mesh().positions(),
                &edges,
                vp * scene.model_matrix(i),
                [0, 0, size.0, size.1],
                size,
            )
        })
        .filter(|s| coverage(&picture, *s, rgb8(CLEAR)) > 0.9)
        .collect();
    let longest = *drawn
        .iter()
        .max_by(|a, b| a[0].distance(a[1]).total_cmp(&b[0].distance(b[1])))
        .expect("no edge of the golden picture is drawn");
    let others: Vec<[Vec2; 2]> = drawn.iter().copied().filter(|s| *s != longest).collect();
    testing::assert_comparison_sees(&golden, Tolerance::default(), |x, y, _| {
        let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        vjezba5a::check::segment_distance(c, longest) < 1.5
            && distance_to_segments(c, &others) > 2.5
    });
}

#[test]
fn golden_images() {
    for (name, script) in [
        ("vjezba6", ""),
        ("vjezba6-head", "key h"),
        ("vjezba6-all-edges", "key b"),
    ] {
        let Some(run) = testing::run::<Vjezba6>(Some((900, 600)), script) else {
            return;
        };
        assert_golden(name, &run.image, Tolerance::default());
        assert_eq!(run.gl_errors(), 0);
    }
}

/// The GPU's decision per face of `body` (of the mesh its object holds), read exactly and without
/// anything in the lab's shaders for it: each face is drawn alone through the body's own program (with the uniforms `render`
/// gives it) inside a `GL_PRIMITIVES_GENERATED` query, which counts what the geometry shader
/// emits: one line strip for a kept face, nothing for a culled one.
fn gpu_kept_faces(run: &TestRun<Vjezba6>, body: usize) -> Vec<bool> {
    let scene = &run.exercise().scene;
    let shader = &scene.renderer.objects[body].shader;
    shader.bind();
    shader.set_mat4("u_model", &scene.model_matrix(body));
    shader.set_mat4("u_view", &scene.view_matrix());
    shader.set_mat4("u_projection", &scene.projection_matrix(SIZE));
    shader.set_vec3("u_eye", scene.camera.transform.position);
    shader.set_bool("u_cull", true);
    let gl = run.ctx().gl();
    let mesh = scene.renderer.mesh(scene.renderer.objects[body].mesh);
    let faces = mesh.indices().len() / 3;
    // SAFETY: plain draws and queries on the current context, with the mesh's own VAO.
    unsafe {
        gl.bind_vertex_array(Some(mesh.vao()));
        let query = gl.create_query().unwrap();
        let kept = (0..faces)
            .map(|i| {
                gl.begin_query(glow::PRIMITIVES_GENERATED, query);
                gl.draw_elements(glow::TRIANGLES, 3, glow::UNSIGNED_INT, (i * 12) as i32);
                gl.end_query(glow::PRIMITIVES_GENERATED);
                gl.get_query_parameter_u32(query, glow::QUERY_RESULT) > 0
            })
            .collect();
        gl.delete_query(query);
        gl.bind_vertex_array(None);
        kept
    }
}

/// Body `body`'s vertices in world space, its indices, and where it stands.
fn body_in_world(run: &TestRun<Vjezba6>, body: usize) -> (Vec<Vec3>, Vec<u32>, Vec3) {
    let scene = &run.exercise().scene;
    let m = scene.model_matrix(body);
    let world = scene
        .mesh()
        .positions()
        .iter()
        .map(|p| m.transform_point3(*p))
        .collect();
    let centre = scene.renderer.objects[body].transform.position;
    (world, scene.mesh().indices().to_vec(), centre)
}

/// Compared with `front_faces` for eyes all around each body and for eyes within 1e-3
/// of the plane of each of its faces (nearly edge-on), where an image of the outlines could not
/// tell a kept face from a culled one.
#[test]
fn gpu_front_face_sets_equal_the_cpus_including_nearly_edge_on_faces() {
    let Some(mut run) = testing::run::<Vjezba6>(Some(SIZE), "") else {
        return;
    };
    let mut edge_on_checked = 0;
    for body in 0..2 {
        let (world, indices, centre) = body_in_world(&run, body);
        let mut eyes = eyes(centre);
        // For every face, an eye 1e-3 in front of its plane and one 1e-3 behind, 4 units away.
        for t in indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| world[t[k] as usize]);
            let n = (b - a).cross(c - a).normalize();
            let along = (b - a).normalize();
            for side in [1e-3f32, -1e-3] {
                eyes.push(a + along * 4.0 + (b - a).cross(n).normalize() * 0.3 + n * side);
            }
        }
        for eye in eyes {
            show_only(&mut run, body, eye);
            let scene = &run.exercise().scene;
            let vp = scene.projection_matrix(SIZE) * scene.view_matrix();
            let faces = front_faces(&world, &indices, eye, vp).unwrap();
            let gpu = gpu_kept_faces(&run, body);
            let expected = if body == 0 {
                &faces.scene
            } else {
                &faces.projected
            };
            assert_eq!(&gpu, expected, "body {body}, eye {eye}");
            let plane_distance = indices
                .chunks_exact(3)
                .map(|t| {
                    let [a, b, c] = [0, 1, 2].map(|k| world[t[k] as usize]);
                    (b - a).cross(c - a).normalize().dot(eye - a).abs()
                })
                .fold(f32::INFINITY, f32::min);
            if plane_distance < 2e-3 {
                edge_on_checked += 1;
            }
        }
    }
    assert!(
        edge_on_checked >= 24,
        "{edge_on_checked} nearly edge-on views"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// The part of a clip-space triangle in front of the near plane (z >= -w), by Sutherland-Hodgman.
fn clip_to_near(tri: [Vec4; 3]) -> Vec<Vec4> {
    let inside = |v: Vec4| v.z + v.w;
    let mut out = Vec::new();
    for i in 0..3 {
        let (p, q) = (tri[i], tri[(i + 1) % 3]);
        let (fp, fq) = (inside(p), inside(q));
        if fp >= 0.0 {
            out.push(p);
        }
        if (fp >= 0.0) != (fq >= 0.0) {
            out.push(p + (q - p) * (fp / (fp - fq)));
        }
    }
    out
}

/// Twice the signed area on screen (NDC, counter-clockwise positive) of a clipped polygon.
fn screen_area2(poly: &[Vec4]) -> f32 {
    let pts: Vec<Vec2> = poly.iter().map(|v| v.truncate().truncate() / v.w).collect();
    (0..pts.len())
        .map(|i| pts[i].perp_dot(pts[(i + 1) % pts.len()]))
        .sum()
}

/// Lab 6 in projection space for faces that cross the eye plane or lie behind the eye: with the
/// eye inside or just outside the body, every face whose part in front of the near plane is
/// visible is kept exactly when that part runs counter-clockwise on the screen (an independent
/// reference: clip first, then the shoelace area). In scene space (body 1) those views keep
/// exactly the faces the eye is above, by the plane equation ax + by + cz + d > 0.
#[test]
fn culling_is_right_for_faces_crossing_the_eye_plane_or_behind_the_eye() {
    let Some(mut run) = testing::run::<Vjezba6>(Some(SIZE), "") else {
        return;
    };
    let mut crossing = 0;
    for body in 0..2 {
        let (world, indices, centre) = body_in_world(&run, body);
        // The body is the cube scaled by 0.7: eyes inside it and just outside its faces, looking
        // past the centre so that faces lie on both sides of the eye.
        let eyes = [
            centre + Vec3::new(0.3, 0.2, 0.1),
            centre + Vec3::new(-0.5, 0.4, 0.55),
            centre + Vec3::new(0.75, 0.1, -0.2),
            centre + Vec3::new(0.2, -0.8, 0.3),
            centre + Vec3::new(-0.9, 0.6, -0.72),
        ];
        for eye in eyes {
            let scene = &mut run.exercise_mut().scene;
            for (i, o) in scene.renderer.objects.iter_mut().enumerate() {
                o.visible = i == body;
            }
            let target = centre + (centre - eye).normalize() * 0.5 + Vec3::new(0.0, 0.05, 0.0);
            scene.camera = Camera::looking_at(eye, target, Vec3::Y);
            run.script("");
            let scene = &run.exercise().scene;
            let vp = scene.projection_matrix(SIZE) * scene.view_matrix();
            let gpu = gpu_kept_faces(&run, body);
            for (f, t) in indices.chunks_exact(3).enumerate() {
                let [a, b, c] = [0, 1, 2].map(|k| world[t[k] as usize]);
                if body == 0 {
                    let n = (b - a).cross(c - a);
                    let d = -n.dot(a);
                    let above = n.dot(eye) + d > 0.0;
                    assert_eq!(gpu[f], above, "scene space, face {f}, eye {eye}");
                    continue;
                }
                let clip = [a, b, c].map(|p| vp * p.extend(1.0));
                let visible = clip_to_near(clip);
                if visible.len() < 3 {
                    continue;
                }
                let area = screen_area2(&visible);
                if area.abs() < 1e-5 {
                    continue;
                }
                assert_eq!(gpu[f], area > 0.0, "projection space, face {f}, eye {eye}");
                // Counted only when compared: a face with vertices on both sides of the eye.
                let ws = clip.map(|v| v.w);
                if ws.iter().any(|w| *w <= 0.0) && ws.iter().any(|w| *w > 0.0) {
                    crossing += 1;
                }
            }
        }
    }
    assert!(crossing >= 5, "only {crossing} faces cross the eye plane");

    // Looking away from a body just behind the eye: all its faces lie behind the eye, and none
    // may come back mirrored into the picture, whatever the culling decided.
    for body in 0..2 {
        let centre = run.exercise().scene.renderer.objects[body]
            .transform
            .position;
        let eye = centre + Vec3::new(0.1, 0.2, 1.6);
        let scene = &mut run.exercise_mut().scene;
        for (i, o) in scene.renderer.objects.iter_mut().enumerate() {
            o.visible = i == body;
        }
        scene.camera = Camera::looking_at(eye, eye + (eye - centre), Vec3::Y);
        run.script("");
        let scene = &run.exercise().scene;
        let mvp = scene.projection_matrix(SIZE) * scene.view_matrix() * scene.model_matrix(body);
        assert!(scene
            .mesh()
            .positions()
            .iter()
            .all(|p| (mvp * p.extend(1.0)).w < 0.0));
        let picture = Picture::new(SIZE.0, SIZE.1, run.image.as_raw());
        assert!(
            vjezba5a::check::wire_pixels(&picture, rgb8(CLEAR)).is_empty(),
            "body {body} behind the eye is drawn"
        );
    }
    assert_eq!(run.gl_errors(), 0);
}
