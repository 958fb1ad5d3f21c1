//! vjezba10 on an offscreen context: more than ten bodies, each with its texture; the lit term
//! against the Phong model computed here; shadows where the CPU says they fall, ambient only outside
//! the cone, coloured lights that mix, the keys (each flips its switch, the arrows and +/- move
//! every light), and a golden image.

mod common;

use common::{ambient_only, pixel_of, pixel_ray, World};
use irg_core::gl::Texture;
use irg_core::glam::Vec3;
use irg_core::glow::{self, HasContext};
use irg_core::scene::Camera;
use irg_core::testing::{self, assert_golden, near, rgb8, TestRun, Tolerance};
use vjezba10::{Vjezba10, AMBIENT};

const SIZE: (u32, u32) = (320, 180);
/// Enough for the test's shadows, cheap on llvmpipe.
const TEST_RESOLUTION: u32 = 512;

/// Where a ray from the light through `p` meets the floor (y = 0).
fn on_floor_behind(light: Vec3, p: Vec3) -> Vec3 {
    let t = light.y / (light.y - p.y);
    light + (p - light) * t
}

fn luminance(c: [u8; 4]) -> u32 {
    c[..3].iter().map(|&v| v as u32).sum()
}

fn start(script: &str) -> Option<TestRun<Vjezba10>> {
    let mut run = testing::run::<Vjezba10>(Some(SIZE), "")?;
    run.exercise_mut().resolution = TEST_RESOLUTION;
    run.script(script);
    Some(run)
}

/// The model file each body of the scene is placed from (the scene's layout, written out here).
fn model_of(name: &str) -> &'static str {
    match name {
        "floor" => "scene/floor.obj",
        "cube" | "column" => "scene/cube_uv.obj",
        "sphere" => "scene/sphere.obj",
        "torus" => "scene/torus.obj",
        "frame" => "scene/frame.obj",
        "head" => "glava/glava.obj",
        other => panic!("a body the test does not know: {other}"),
    }
}

/// The line of a `.mtl` or `.obj` file that starts with `key`, without it.
fn line_after<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    text.lines()
        .find_map(|l| l.trim().strip_prefix(key))
        .map(str::trim)
}

/// Lab 10.2: "više od 10 objekata s teksturama". The scene has more than ten bodies, every one
/// textured, and each body's texture holds the image its model's `.mtl` names in `map_Kd` (the
/// files read here as text and PNG, without assimp, against the texture's level 0 read back from
/// GL, its rows bottom-up as GL stores them).
#[test]
fn more_than_ten_bodies_each_with_the_texture_its_mtl_names() {
    let Some(run) = start("") else { return };
    let ex = run.exercise();
    let textured = ex
        .scene
        .bodies
        .iter()
        .filter(|b| b.texture.is_some())
        .count();
    assert!(
        textured > 10 && textured == ex.scene.bodies.len(),
        "{textured} of {} bodies textured",
        ex.scene.bodies.len()
    );
    let gl = run.ctx().gl();
    let mut files = std::collections::BTreeSet::new();
    for body in &ex.scene.bodies {
        let obj = run
            .ctx()
            .assets()
            .resource(model_of(body.name))
            .unwrap_or_else(|e| panic!("{e}"));
        let dir = obj.parent().expect("a model lies in a folder");
        let read = |p: &std::path::Path| {
            std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        };
        let mtl = dir.join(line_after(&read(&obj), "mtllib").expect("an mtllib line"));
        let mtl = read(&mtl);
        let map = line_after(&mtl, "map_Kd").expect("a map_Kd line");
        let path = dir.join(map.replace("\\\\", "/").replace('\\', "/"));
        let mut want = image::open(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .to_rgba8();
        image::imageops::flip_vertical_in_place(&mut want);
        let texture = &ex.scene.textures[body.texture.expect("textured")];
        assert_eq!(texture.size(), want.dimensions(), "{}", body.name);
        let mut got = vec![0u8; want.as_raw().len()];
        // SAFETY: reads level 0 of a 2D texture of this size as RGBA bytes into a buffer of
        // exactly that size (rows of 4-byte pixels need no pack alignment).
        unsafe {
            gl.bind_texture(glow::TEXTURE_2D, Some(texture.raw()));
            gl.get_tex_image(
                glow::TEXTURE_2D,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelPackData::Slice(Some(&mut got)),
            );
            gl.bind_texture(glow::TEXTURE_2D, None);
        }
        assert!(
            got == *want.as_raw(),
            "{}: its texture is not {}",
            body.name,
            path.display()
        );
        files.insert(path);
    }
    assert!(
        files.len() >= 4,
        "the bodies share too few images: {files:?}"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// Lab 10.2's lighting against the Phong model computed here. Shadows off and each body given a
/// one-colour texture of its own (so the texel is known exactly, and a body drawn with another's
/// texture shows): a fragment inside the spotlight's cone is
/// Ia·ka + Id·texel·max(0, n·l) + Is·ks·max(0, r·v)^n, one outside it Ia·ka alone, whatever its
/// texture (the texture replaces only kd). The ray through each sampled pixel, cast here at the
/// scene's triangles, says which body it shows, where, and with which interpolated normal.
#[test]
fn each_body_shows_its_texel_lit_as_the_phong_model_says() {
    let size = SIZE;
    let Some(mut run) = start("") else { return };
    let gl = run.ctx().gl_rc().clone();
    let bodies = run.exercise().scene.bodies.len();
    let colours: Vec<[u8; 4]> = (0..bodies)
        .map(|i| {
            let i = i as u32;
            [
                (70 + 47 * i % 170) as u8,
                (230 - 29 * i % 150) as u8,
                (90 + 83 * i % 160) as u8,
                255,
            ]
        })
        .collect();
    let ex = run.exercise_mut();
    ex.shadows = false;
    for (i, rgba) in colours.iter().enumerate() {
        let solid = Texture::solid(&gl, *rgba).expect("a 1x1 texture");
        ex.scene.textures.push(solid);
        ex.scene.bodies[i].texture = Some(ex.scene.textures.len() - 1);
    }
    // Per body: samples compared and matched; and how many were inside the cone, outside it, and
    // had a visible highlight. Two views: the program's own, which sees every body, and one from
    // where the floor mirrors the light at (0.5, 0, 3.5), inside the cone, so a highlight shows.
    let mut per_body = vec![(0usize, 0usize); bodies];
    let (mut inside, mut outside, mut highlights) = (0, 0, 0);
    let mut misses = Vec::new();
    let start_camera = run.exercise().camera;
    let mirror = Camera::looking_at(Vec3::new(-2.5, 8.4, 2.9), Vec3::new(0.5, 0.0, 3.5), Vec3::Y);
    for camera in [start_camera, mirror] {
        run.exercise_mut().camera = camera;
        run.script("");
        let ex = run.exercise();
        let world = World::of(ex);
        let spot = ex.white[0];
        let (axis, cos_cutoff) = (spot.view.direction.normalize(), spot.view.cutoff.cos());
        let eye = ex.camera.transform.position;
        let hit_at = |x: u32, y: u32| {
            let (o, d) = pixel_ray(ex, (x, y), size);
            world.first_hit(o, d)
        };
        for y in (2..size.1 - 2).step_by(6) {
            for x in (2..size.0 - 2).step_by(6) {
                let Some(hit) = hit_at(x, y) else { continue };
                // Away from silhouettes, where the pixel's centre may show the other body.
                let same = |p: Option<common::WorldHit>| p.map(|h| h.body) == Some(hit.body);
                if !same(hit_at(x - 1, y - 1)) || !same(hit_at(x + 1, y + 1)) {
                    continue;
                }
                let p = hit.point;
                let cone = (p - spot.view.position).normalize().dot(axis);
                if (cone - cos_cutoff).abs() < 0.01 {
                    continue;
                }
                let material = ex.scene.bodies[hit.body].material;
                let texel = Vec3::new(
                    f32::from(colours[hit.body][0]),
                    f32::from(colours[hit.body][1]),
                    f32::from(colours[hit.body][2]),
                ) / 255.0;
                let mut c = AMBIENT * material.ambient;
                if cone > cos_cutoff {
                    inside += 1;
                    let (n, l, v) = (
                        hit.normal,
                        (spot.view.position - p).normalize(),
                        (eye - p).normalize(),
                    );
                    let nl = n.dot(l).max(0.0);
                    c += spot.diffuse * texel * nl;
                    if nl > 0.0 {
                        let r = 2.0 * n.dot(l) * n - l;
                        let s = r.dot(v).max(0.0).powf(material.shininess);
                        c += spot.specular * material.specular * s;
                        highlights += usize::from(material.specular.x * s > 0.05);
                    }
                } else {
                    outside += 1;
                }
                let (want, got) = (rgb8(c.to_array()), run.pixel(x, y));
                per_body[hit.body].0 += 1;
                if near(got, want, 3) {
                    per_body[hit.body].1 += 1;
                } else {
                    misses.push((ex.scene.bodies[hit.body].name, x, y, got, want));
                }
            }
        }
    }
    let ex = run.exercise();
    eprintln!(
        "samples per body (compared, matched) {per_body:?}; inside the cone {inside}, outside \
         {outside}, with a highlight {highlights}"
    );
    let seen = per_body.iter().filter(|(n, _)| *n >= 4).count();
    assert!(seen > 10, "too few bodies sampled: {per_body:?}");
    for (i, &(n, ok)) in per_body.iter().enumerate() {
        assert!(
            ok * 10 >= n * 9,
            "{}: {ok} of {n} samples match; misses {misses:?}",
            ex.scene.bodies[i].name
        );
    }
    let (n, ok) = per_body
        .iter()
        .fold((0, 0), |(n, ok), &(a, b)| (n + a, ok + b));
    assert!(ok * 100 >= n * 97, "{ok} of {n} match; misses {misses:?}");
    assert!(
        inside > 50 && outside > 50 && highlights > 3,
        "inside the cone {inside}, outside {outside}, highlights {highlights}"
    );
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn the_floor_behind_an_occluder_is_in_shadow_and_open_floor_is_lit() {
    let Some(mut run) = start("") else { return };
    let ex = run.exercise();
    let spot = ex.white[0].view;
    let column = ex
        .scene
        .bodies
        .iter()
        .find(|b| b.name == "column")
        .expect("the scene has a column");
    let shadow = on_floor_behind(spot.position, column.transform.position);
    assert!(
        spot.in_cone(shadow),
        "the test setup needs the shadow inside the cone: {shadow}"
    );
    let (sx, sy) = pixel_of(ex, shadow, SIZE);
    // Open floor on the light's side of the small cube, inside the cone.
    let open = Vec3::new(1.5, 0.0, 3.6);
    assert!(spot.in_cone(open));
    let (ox, oy) = pixel_of(ex, open, SIZE);
    let (shadowed, lit) = (run.pixel(sx, sy), run.pixel(ox, oy));

    let ambient = ambient_only(&mut run);
    run.script("key x");
    assert!(!run.exercise().shadows);
    let (unshadowed, lit_without) = (run.pixel(sx, sy), run.pixel(ox, oy));

    // The same surface point is much darker with the shadow test than without it ...
    assert!(
        luminance(shadowed) * 2 < luminance(unshadowed),
        "shadow {shadowed:?} vs the same point lit {unshadowed:?}"
    );
    // ... and lit by the ambient term alone (PCF may leave a texel's worth of light at an edge).
    assert!(
        near(shadowed, ambient.get_pixel(sx, sy).0, 3),
        "{shadowed:?} vs ambient {:?}",
        ambient.get_pixel(sx, sy).0
    );
    // Open floor is lit either way, and brighter than its ambient.
    assert!(near(lit, lit_without, 2), "{lit:?} vs {lit_without:?}");
    assert!(
        luminance(lit) > luminance(ambient.get_pixel(ox, oy).0) + 60,
        "{lit:?}"
    );
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn outside_the_cone_is_ambient_only() {
    let Some(mut run) = start("") else { return };
    let ex = run.exercise();
    let outside = Vec3::new(-7.0, 0.0, 4.0);
    assert!(!ex.white[0].view.in_cone(outside));
    let inside = ex.white[0].target + Vec3::new(0.5, 0.0, 2.5);
    assert!(ex.white[0].view.in_cone(inside));
    let (x, y) = pixel_of(ex, outside, SIZE);
    let (ix, iy) = pixel_of(ex, inside, SIZE);
    let (out_lit, in_lit) = (run.pixel(x, y), run.pixel(ix, iy));
    let ambient = ambient_only(&mut run);
    assert!(
        near(out_lit, ambient.get_pixel(x, y).0, 1),
        "{out_lit:?} vs {:?}",
        ambient.get_pixel(x, y).0
    );
    assert!(luminance(out_lit) > 0, "ambient must not be black");
    // The control: inside the cone the light adds to the ambient.
    assert!(luminance(in_lit) > luminance(ambient.get_pixel(ix, iy).0) + 60);
}

#[test]
fn three_coloured_lights_mix_where_they_overlap() {
    let Some(mut run) = start("key l") else {
        return;
    };
    // A fixed setup: the floor alone, so no body hides or shadows the point.
    run.exercise_mut().scene.bodies.truncate(1);
    run.script("");
    let ex = run.exercise();
    assert!(ex.three_lights && ex.active_spots().len() == 3);
    assert_eq!(ex.maps().len(), 3);
    let [red, green, blue] = ex.rgb.map(|s| s.view);
    let margin = 3f32.to_radians();
    let inside = |v: irg_core::scene::SpotlightView, p: Vec3| {
        irg_core::scene::SpotlightView {
            cutoff: v.cutoff - margin,
            ..v
        }
        .in_cone(p)
    };
    let outside = |v: irg_core::scene::SpotlightView, p: Vec3| {
        !irg_core::scene::SpotlightView {
            cutoff: v.cutoff + margin,
            ..v
        }
        .in_cone(p)
    };
    // Floor points lit by red and green but not blue; the one nearest the camera.
    let point = (-40..=40)
        .flat_map(|i| (-40..=40).map(move |k| Vec3::new(i as f32 * 0.2, 0.0, k as f32 * 0.2)))
        .filter(|&p| inside(red, p) && inside(green, p) && outside(blue, p))
        .max_by(|a, b| a.z.total_cmp(&b.z))
        .expect("the red and green cones overlap outside the blue one");
    let (x, y) = pixel_of(ex, point, SIZE);
    let mixed = run.pixel(x, y);
    let ambient = ambient_only(&mut run).get_pixel(x, y).0;
    assert!(
        mixed[0] as u32 > ambient[0] as u32 + 30,
        "red missing at {point}: {mixed:?} vs {ambient:?}"
    );
    assert!(
        mixed[1] as u32 > ambient[1] as u32 + 30,
        "green missing at {point}: {mixed:?} vs {ambient:?}"
    );
    assert!(
        mixed[2].abs_diff(ambient[2]) <= 2,
        "blue must not reach {point}: {mixed:?} vs {ambient:?}"
    );
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn every_key_changes_what_it_should_without_gl_errors() {
    let Some(mut run) = start("") else { return };
    let base = run.image.clone();
    for key in ["b", "o", "c", "p"] {
        run.script(&format!("key {key}"));
        assert_ne!(base, run.image, "key {key} changed nothing");
        run.script(&format!("key {key}"));
    }
    let fixes = run.exercise().fixes;
    assert_eq!(fixes, vjezba10::Fixes::default());
    // The overlay: the top-right corner shows the map, grey, its centre (the aim point) near/bright.
    run.script("key m");
    assert!(run.exercise().show_map);
    let side = SIZE.1 / 3;
    let centre = run.pixel(SIZE.0 - side / 2, side / 2);
    assert!(
        centre[0] == centre[1] && centre[1] == centre[2] && centre[0] > 100,
        "{centre:?}"
    );
    run.script("key m");
    // The resolution cycles and the maps follow at the next frame.
    run.script("key r");
    assert_eq!(run.exercise().resolution, 1024);
    assert!(run.exercise().maps().iter().all(|m| m.resolution() == 1024));
    // One map per active light: the white light alone has one, the three coloured ones three.
    assert_eq!(
        run.exercise().maps().len(),
        run.exercise().active_spots().len()
    );
    run.script("key l");
    assert_eq!(run.exercise().maps().len(), 3);
    run.script("key l");
    assert_eq!(
        run.exercise().maps().len(),
        run.exercise().active_spots().len()
    );
    // The light moves while an arrow is held and keeps aiming at its target.
    let before = run.exercise().white[0];
    run.script("down right; frames 10; up right");
    let after = run.exercise().white[0];
    assert!(after.view.position.x > before.view.position.x + 0.4);
    assert!((after.view.axis() - (after.target - after.view.position).normalize()).length() < 1e-5);
    assert_ne!(base, run.image);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn nothing_is_uploaded_per_frame() {
    let Some(mut run) = start("frames 3") else {
        return;
    };
    let uploads: Vec<u32> = run
        .exercise()
        .scene
        .meshes
        .iter()
        .map(|m| m.uploads())
        .collect();
    run.script("key l; frames 3");
    let again: Vec<u32> = run
        .exercise()
        .scene
        .meshes
        .iter()
        .map(|m| m.uploads())
        .collect();
    assert_eq!(uploads, again);
}

#[test]
fn golden_image() {
    let Some(run) = testing::run::<Vjezba10>(Some((640, 360)), "") else {
        return;
    };
    assert_golden("vjezba10", &run.image, Tolerance::default());
    drop(run);
    let Some(run) = testing::run::<Vjezba10>(Some((640, 360)), "key l; key m") else {
        return;
    };
    assert_golden("vjezba10-rgb", &run.image, Tolerance::default());
}

/// The performance figure of the issue: frame time at 1280 x 720 with the shadow pass and without
/// it, in one run. `cargo test -p vjezba10 --test headless -- --ignored --nocapture`.
#[test]
#[ignore]
fn frame_time_with_and_without_the_shadow_pass() {
    let Some(mut run) = testing::run::<Vjezba10>(Some((1280, 720)), "frames 5") else {
        return;
    };
    let measure = |run: &mut TestRun<Vjezba10>| {
        use irg_core::glow::HasContext;
        let frames = 60;
        let start = std::time::Instant::now();
        run.script(&format!("frames {frames}"));
        // SAFETY: waits for the GPU on the run's current context.
        unsafe { run.ctx().gl().finish() };
        start.elapsed().as_secs_f64() * 1000.0 / (frames + 1) as f64
    };
    let with = measure(&mut run);
    run.script("key x; frames 5");
    let without = measure(&mut run);
    println!(
        "vjezba10 1280x720, shadow map {}: {with:.2} ms/frame with the shadow pass, {without:.2} ms without, ratio {:.2}",
        run.exercise().resolution,
        with / without
    );
}

/// B, O, C, P each flip exactly their field of the fixes, X only the shadows, L only the lights,
/// M only the overlay; each key twice gives back the start.
#[test]
fn each_key_flips_exactly_its_switch() {
    use vjezba10::Fixes;
    let Some(mut run) = start("") else { return };
    let state = |ex: &Vjezba10| (ex.fixes, ex.shadows, ex.three_lights, ex.show_map);
    let start_state = state(run.exercise());
    let d = Fixes::default();
    assert_eq!(start_state, (d, true, false, false));
    let expected = [
        ("b", (Fixes { bias: !d.bias, ..d }, true, false, false)),
        (
            "o",
            (
                Fixes {
                    slope_bias: !d.slope_bias,
                    ..d
                },
                true,
                false,
                false,
            ),
        ),
        (
            "c",
            (
                Fixes {
                    cull_front: !d.cull_front,
                    ..d
                },
                true,
                false,
                false,
            ),
        ),
        ("p", (Fixes { pcf: !d.pcf, ..d }, true, false, false)),
        ("x", (d, false, false, false)),
        ("l", (d, true, true, false)),
        ("m", (d, true, false, true)),
    ];
    for (key, after) in expected {
        run.script(&format!("key {key}"));
        assert_eq!(state(run.exercise()), after, "after key {key}");
        run.script(&format!("key {key}"));
        assert_eq!(state(run.exercise()), start_state, "key {key} twice");
    }
    assert_eq!(run.gl_errors(), 0);
}

/// The arrows and +/-: held for 10 frames of 1/60 s, each moves the white light and every
/// coloured one by LIGHT_SPEED·10/60 along its axis (Right +x, Left -x, Down +z, Up -z, + up,
/// - down); their targets stay and they keep aiming at them.
#[test]
fn arrows_and_plus_minus_move_every_light_along_its_axis() {
    let Some(mut run) = start("") else { return };
    let step = vjezba10::LIGHT_SPEED * 10.0 / 60.0;
    for (key, axis) in [
        ("right", Vec3::X),
        ("left", Vec3::NEG_X),
        ("down", Vec3::Z),
        ("up", Vec3::NEG_Z),
        ("plus", Vec3::Y),
        ("minus", Vec3::NEG_Y),
    ] {
        let ex = run.exercise();
        let before: Vec<vjezba10::Spot> = ex.white.iter().chain(&ex.rgb).copied().collect();
        run.script(&format!("down {key}; frames 10; up {key}"));
        let ex = run.exercise();
        for (i, (b, a)) in before
            .iter()
            .zip(ex.white.iter().chain(&ex.rgb))
            .enumerate()
        {
            let moved = a.view.position - b.view.position;
            assert!(
                (moved - axis * step).length() < 1e-4,
                "key {key}, light {i}: moved by {moved} instead of {}",
                axis * step
            );
            assert_eq!(a.target, b.target, "key {key}, light {i}: the target moved");
            assert!(
                (a.view.axis() - (a.target - a.view.position).normalize()).length() < 1e-5,
                "key {key}, light {i} no longer aims at its target"
            );
        }
    }
    assert_eq!(run.gl_errors(), 0);
}

/// The course's own head (its `.mtl` names only `map_Kd`, as Blender exported it) stands in the
/// scene as the generated one does: lab 10 uses only the diffuse map, so the picture is the same,
/// and the console names the head in use.
#[test]
fn the_course_layout_head_draws_as_the_generated_one() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let model = testing::write_course_head(dir.path());
    let Some(course) = testing::run_with_model::<Vjezba10>(Some(SIZE), Some(model.clone()), "")
    else {
        return;
    };
    assert!(
        course.said(&format!("head: {}", model.display())),
        "{:#?}",
        course.console()
    );
    let course_image = course.image.clone();
    drop(course);
    let Some(generated) = testing::run::<Vjezba10>(Some(SIZE), "") else {
        return;
    };
    if let Err(e) = testing::compare(&generated.image, &course_image, Tolerance::default()) {
        panic!("the course-layout head differs from the generated one: {e}");
    }
}
