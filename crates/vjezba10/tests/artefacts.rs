//! The shadow-map artefacts of lab 10 and their fixes, measured: acne on a lit floor without the
//! bias and none with it, less acne with slope bias or front-face culling, soft edges with PCF and
//! hard ones, where the CPU's ray casting says, without it, and peter-panning at the base of a cube
//! resting on the floor as the bias grows. Also what the CPU's ray casting says of keys L (each
//! light shadowed by its own map), M (the overlay's linearised depth) and R (penumbrae narrowing
//! with the resolution).
//!
//! Each floor pixel's lit fraction is read from three renders of the same view: with shadows,
//! without them (fully lit) and with the light's diffuse and specular at zero (ambient only):
//! lit = (shadowed - ambient) / (full - ambient), 1 for a lit fragment and 0 for a shadowed one,
//! whatever the floor's texture there.

mod common;

use common::{ambient_only, pixel_of};
use image::RgbaImage;
use irg_core::glam::{Mat4, Vec2, Vec3};
use irg_core::testing::{self, TestRun};
use vjezba10::{Fixes, Vjezba10};

const SIZE: (u32, u32) = (320, 180);

fn start(resolution: u32) -> Option<TestRun<Vjezba10>> {
    let mut run = testing::run::<Vjezba10>(Some(SIZE), "")?;
    run.exercise_mut().resolution = resolution;
    run.script("");
    Some(run)
}

/// The renders a lit fraction is computed from.
struct Renders {
    shadowed: RgbaImage,
    full: RgbaImage,
    ambient: RgbaImage,
}

fn render(run: &mut TestRun<Vjezba10>) -> Renders {
    run.script("");
    let shadowed = run.image.clone();
    run.exercise_mut().shadows = false;
    run.script("");
    let full = run.image.clone();
    let ex = run.exercise_mut();
    let saved = ex.white;
    ex.white[0].diffuse = Vec3::ZERO;
    ex.white[0].specular = Vec3::ZERO;
    run.script("");
    let ambient = run.image.clone();
    let ex = run.exercise_mut();
    ex.white = saved;
    ex.shadows = true;
    Renders {
        shadowed,
        full,
        ambient,
    }
}

impl Renders {
    /// The lit fraction at image pixel (x, y); `None` where the light adds too little to tell.
    fn lit(&self, x: u32, y: u32) -> Option<f32> {
        let sum = |img: &RgbaImage| {
            img.get_pixel(x, y).0[..3]
                .iter()
                .map(|&c| f32::from(c))
                .sum::<f32>()
        };
        let (s, f, a) = (sum(&self.shadowed), sum(&self.full), sum(&self.ambient));
        (f - a > 60.0).then(|| (s - a) / (f - a))
    }
}

/// The world point of the floor (y = 0) seen at the centre of image pixel (x, y), if any.
fn floor_point(ex: &Vjezba10, x: u32, y: u32) -> Option<Vec3> {
    let inverse =
        (ex.camera.perspective_matrix(SIZE.0, SIZE.1) * ex.camera.view_matrix()).inverse();
    let ndc = Vec2::new(
        2.0 * (x as f32 + 0.5) / SIZE.0 as f32 - 1.0,
        1.0 - 2.0 * (y as f32 + 0.5) / SIZE.1 as f32,
    );
    let near = inverse.project_point3(ndc.extend(-1.0));
    let far = inverse.project_point3(ndc.extend(1.0));
    let t = near.y / (near.y - far.y);
    let p = near + (far - near) * t;
    (t > 0.0 && t < 1.0 && p.x.abs() < 9.5 && p.z.abs() < 9.5).then_some(p)
}

/// The triangles of every body but the floor, in world space, with each body's bounding box.
struct Occluders(Vec<(Vec3, Vec3, Vec<[Vec3; 3]>)>);

impl Occluders {
    /// Every body but the floor (what can shadow it).
    fn of(ex: &Vjezba10) -> Occluders {
        Occluders::where_(ex, |name| name != "floor")
    }

    /// Every body, the floor too (what a light sees).
    fn all(ex: &Vjezba10) -> Occluders {
        Occluders::where_(ex, |_| true)
    }

    fn where_(ex: &Vjezba10, keep: impl Fn(&str) -> bool) -> Occluders {
        let bodies = ex.scene.bodies.iter().filter(|b| keep(b.name));
        Occluders(
            bodies
                .map(|b| {
                    let m: Mat4 = b.transform.model_matrix();
                    let mesh = &ex.scene.meshes[b.mesh];
                    let p: Vec<Vec3> = mesh
                        .positions()
                        .iter()
                        .map(|&v| m.transform_point3(v))
                        .collect();
                    let tris = mesh
                        .indices()
                        .chunks_exact(3)
                        .map(|t| [p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]])
                        .collect();
                    let lo = p.iter().copied().fold(Vec3::INFINITY, Vec3::min);
                    let hi = p.iter().copied().fold(Vec3::NEG_INFINITY, Vec3::max);
                    (lo, hi, tris)
                })
                .collect(),
        )
    }

    /// Whether the open segment from `a` to `b` passes through a body (Möller–Trumbore per
    /// triangle, `vjezba4::ray_triangle`, after a slab test against the body's box).
    fn block(&self, a: Vec3, b: Vec3) -> bool {
        let d = b - a;
        self.0.iter().any(|(lo, hi, tris)| {
            let inv = d.recip();
            let (t1, t2) = ((*lo - a) * inv, (*hi - a) * inv);
            let (enter, leave) = (t1.min(t2).max_element(), t1.max(t2).min_element());
            enter <= leave && leave > 0.0 && enter < 1.0 && tris.iter().any(|&t| hits(a, d, t))
        })
    }

    /// The distance along the unit `dir` from `origin` to the nearest triangle, if any.
    fn nearest(&self, origin: Vec3, dir: Vec3) -> Option<f32> {
        self.0
            .iter()
            .flat_map(|(_, _, tris)| tris.iter())
            .filter_map(|&t| vjezba4::ray_triangle(origin, dir, t).map(|(t, _)| t))
            .min_by(f32::total_cmp)
    }
}

/// Whether the open segment from `origin` to `origin + d` passes through the triangle.
fn hits(origin: Vec3, d: Vec3, triangle: [Vec3; 3]) -> bool {
    vjezba4::ray_triangle(origin, d, triangle).is_some_and(|(t, _)| t > 1e-4 && t < 1.0 - 1e-4)
}

/// Floor pixels inside the light's cone with a readable lit fraction: (x, y, world point, lit).
fn floor_samples(run: &TestRun<Vjezba10>, r: &Renders) -> Vec<(u32, u32, Vec3, f32)> {
    let ex = run.exercise();
    let spot = ex.white[0].view;
    let mut out = Vec::new();
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let Some(p) = floor_point(ex, x, y) else {
                continue;
            };
            if !spot.in_cone(p) {
                continue;
            }
            if let Some(lit) = r.lit(x, y) {
                out.push((x, y, p, lit));
            }
        }
    }
    out
}

/// The fraction of the floor's lit fragments that come out shadowed (acne), with only the floor
/// in the scene, so that nothing can shadow it. PCF off: each fragment is one comparison.
fn acne(fixes: Fixes, resolution: u32) -> Option<f64> {
    let mut run = start(resolution)?;
    let ex = run.exercise_mut();
    ex.scene.bodies.retain(|b| b.name == "floor");
    ex.fixes = Fixes {
        pcf: false,
        ..fixes
    };
    let renders = render(&mut run);
    let samples = floor_samples(&run, &renders);
    assert!(samples.len() > 5000, "only {} floor samples", samples.len());
    let wrong = samples.iter().filter(|s| s.3 < 0.5).count();
    assert_eq!(run.gl_errors(), 0);
    Some(wrong as f64 / samples.len() as f64)
}

#[test]
fn acne_without_the_bias_none_with_it_and_less_with_slope_bias_or_culling() {
    let none = Fixes {
        bias: false,
        slope_bias: false,
        cull_front: false,
        pcf: false,
    };
    let Some(raw) = acne(none, 512) else { return };
    let with_bias = acne(Fixes { bias: true, ..none }, 512).unwrap();
    let slope = acne(
        Fixes {
            slope_bias: true,
            ..none
        },
        512,
    )
    .unwrap();
    let culled = acne(
        Fixes {
            cull_front: true,
            ..none
        },
        512,
    )
    .unwrap();
    eprintln!(
        "acne on the lit floor: no fix {:.1} %, bias {:.2} %, slope bias {:.2} %, front faces culled {:.2} %",
        raw * 100.0,
        with_bias * 100.0,
        slope * 100.0,
        culled * 100.0
    );
    assert!(
        raw > 0.05,
        "without any fix the floor must show acne: {raw}"
    );
    assert_eq!(with_bias, 0.0, "the bias must remove the acne");
    assert!(slope < raw / 2.0, "slope bias: {slope} vs {raw}");
    assert!(culled < raw / 2.0, "front-face culling: {culled} vs {raw}");
}

/// Which floor samples are shadowed by the CPU's reckoning: the segment to the light passes
/// through a body. `None` where that changes within `margin` world units (the shadow's edge, where
/// the map's texels decide) or where a body hides the floor from the camera.
fn cpu_shadowed(
    occluders: &Occluders,
    eye: Vec3,
    light: Vec3,
    p: Vec3,
    margin: f32,
) -> Option<bool> {
    if occluders.block(eye, p) {
        return None;
    }
    let here = occluders.block(p, light);
    let around = [Vec3::X, Vec3::NEG_X, Vec3::Z, Vec3::NEG_Z];
    around
        .iter()
        .all(|d| occluders.block(p + *d * margin, light) == here)
        .then_some(here)
}

/// PCF off, the shadows are hard and fall where the CPU's rays from the floor to the light are
/// blocked; PCF on, the edges get intermediate values (a 3x3 mean), and only near edges.
#[test]
fn pcf_softens_the_edges_of_the_hard_shadows_the_rays_predict() {
    let Some(mut run) = start(512) else { return };
    run.exercise_mut().fixes.pcf = false;
    let hard = render(&mut run);
    run.exercise_mut().fixes.pcf = true;
    let soft = render(&mut run);
    let ex = run.exercise();
    let occluders = Occluders::of(ex);
    let (eye, light) = (ex.camera.transform.position, ex.white[0].view.position);
    let (mut agree, mut disagree, mut shadowed, mut edge_pixels) = (0, Vec::new(), 0, 0);
    let (mut hard_between, mut soft_between, mut soft_between_away_from_edges) = (0, 0, 0);
    for (x, y, p, lit) in floor_samples(&run, &hard)
        .into_iter()
        .filter(|s| (s.0 + s.1) % 2 == 0)
    {
        hard_between += usize::from(lit > 0.1 && lit < 0.9);
        let soft_lit = soft.lit(x, y).unwrap_or(lit);
        let between = soft_lit > 0.15 && soft_lit < 0.85;
        soft_between += usize::from(between);
        match cpu_shadowed(&occluders, eye, light, p, 0.08) {
            Some(s) => {
                soft_between_away_from_edges += usize::from(between);
                if (lit < 0.5) == s {
                    agree += 1;
                    shadowed += usize::from(s);
                } else {
                    disagree.push(format!("({x},{y}) {p}: lit {lit:.2}, CPU shadowed {s}"));
                }
            }
            None => edge_pixels += 1,
        }
    }
    eprintln!(
        "hard shadows: {agree} floor samples agree with the CPU ({shadowed} shadowed), {} disagree, {edge_pixels} at edges; \
         intermediate values: PCF off {hard_between}, on {soft_between} ({soft_between_away_from_edges} away from edges)",
        disagree.len()
    );
    assert!(
        agree > 3000 && shadowed > 200,
        "{agree} compared, {shadowed} shadowed"
    );
    assert!(
        disagree.len() * 1000 <= agree,
        "{} samples disagree with the CPU:\n{}",
        disagree.len(),
        disagree[..disagree.len().min(8)].join("\n")
    );
    assert_eq!(hard_between, 0, "PCF off must be all or nothing");
    assert!(
        soft_between > 50,
        "PCF must soften the edges: {soft_between}"
    );
    assert!(
        soft_between_away_from_edges * 20 <= soft_between,
        "PCF softens away from shadow edges: {soft_between_away_from_edges} of {soft_between}"
    );
}

/// Peter-panning, where it shows: behind a thin wall standing on the floor (the small cube,
/// flattened to 0.008 and turned to face the light), the light's rays from the floor just behind
/// its base pass the wall a little above the floor, so the stored depth is barely nearer than the
/// floor's and a bias larger than that difference lights the floor: the shadow detaches from the
/// base. The gap is measured along the floor, away from the light, from the wall's back face to
/// the first shadowed render pixel; the CPU's rays say the shadow starts at the base.
#[test]
fn peter_panning_grows_with_the_bias_at_the_base_of_a_resting_wall() {
    let Some(mut run) = start(1024) else { return };
    let ex = run.exercise_mut();
    let light = ex.white[0].view.position;
    let wall = ex
        .scene
        .bodies
        .iter_mut()
        .find(|b| {
            b.name == "cube" && (b.transform.position - Vec3::new(1.2, 0.3, 2.6)).length() < 1e-3
        })
        .expect("the small cube resting on the floor");
    let centre = wall.transform.position;
    let away = (centre - light).with_y(0.0).normalize();
    wall.transform.scale = Vec3::new(0.3, 0.3, 0.004);
    wall.transform.orientation = irg_core::glam::Quat::from_rotation_arc(Vec3::Z, -away);
    let base = centre.with_y(0.0) + away * 0.004;
    ex.camera = irg_core::scene::Camera::looking_at(
        base + away * 0.8 + Vec3::new(0.0, 1.0, 0.0) + away.cross(Vec3::Y) * 0.8,
        base,
        Vec3::Y,
    );
    ex.fixes.pcf = false;
    let occluders = Occluders::of(run.exercise());
    let step = 0.004;
    let steps: Vec<Vec3> = (1..80).map(|i| base + away * (i as f32 * step)).collect();
    let cpu_shadow = steps
        .iter()
        .take_while(|p| occluders.block(**p, light))
        .count();
    assert!(
        cpu_shadow > 30,
        "the CPU puts only {cpu_shadow} steps of shadow behind the wall"
    );
    let mut gaps = Vec::new();
    for bias in [0.0005, 0.0015, 0.005, 0.01, 0.02] {
        run.exercise_mut().bias = bias;
        let r = render(&mut run);
        let ex = run.exercise();
        let first = steps.iter().position(|p| {
            let (x, y) = pixel_of(ex, *p, SIZE);
            r.lit(x, y).is_some_and(|lit| lit < 0.5)
        });
        gaps.push(first.map_or(f32::INFINITY, |i| i as f32 * step));
    }
    eprintln!("peter-panning behind the wall: gaps {gaps:?} (world units) for biases 0.0005, 0.0015 (default), 0.005, 0.01, 0.02");
    assert!(
        gaps[1] <= 0.03,
        "at the default bias the shadow starts at the base: {gaps:?}"
    );
    assert!(
        gaps.windows(2).all(|g| g[1] >= g[0]),
        "the gap grows with the bias: {gaps:?}"
    );
    assert!(
        gaps[3] > gaps[1] + 0.03,
        "a large bias detaches the shadow: {gaps:?}"
    );
}

/// Key L, each light with its own map: for each of the red, green and blue spotlights, floor
/// points inside its cone whose ray to it is blocked by a body (the CPU's ray casting) show its
/// channel at the ambient level, while another light, whose ray is free, still lights them in its
/// channel; without the shadow test the first light's channel is lit there too. A light that read
/// another light's map would shadow the wrong places.
#[test]
fn each_coloured_light_casts_its_own_shadows() {
    let Some(mut run) = start(512) else { return };
    run.script("key l");
    assert!(run.exercise().three_lights);
    assert_eq!(run.exercise().maps().len(), 3);
    let shadowed = run.image.clone();
    let ambient = ambient_only(&mut run);
    run.exercise_mut().shadows = false;
    run.script("");
    let unshadowed = run.image.clone();
    run.exercise_mut().shadows = true;
    let ex = run.exercise();
    let occluders = Occluders::of(ex);
    let eye = ex.camera.transform.position;
    let spots = ex.rgb.map(|s| s.view);
    let inside = |i: usize, p: Vec3| {
        irg_core::scene::SpotlightView {
            cutoff: spots[i].cutoff - 2f32.to_radians(),
            ..spots[i]
        }
        .in_cone(p)
    };
    let channel = |img: &RgbaImage, x: u32, y: u32, c: usize| i32::from(img.get_pixel(x, y).0[c]);
    for i in 0..3 {
        let (mut checked, mut wrong) = (0, Vec::new());
        for y in (0..SIZE.1).step_by(2) {
            for x in (0..SIZE.0).step_by(2) {
                let Some(p) = floor_point(ex, x, y) else {
                    continue;
                };
                if !inside(i, p)
                    || cpu_shadowed(&occluders, eye, spots[i].position, p, 0.15) != Some(true)
                {
                    continue;
                }
                let Some(j) = (0..3).find(|&j| {
                    j != i
                        && inside(j, p)
                        && cpu_shadowed(&occluders, eye, spots[j].position, p, 0.15) == Some(false)
                }) else {
                    continue;
                };
                checked += 1;
                let (own, other) = (
                    channel(&shadowed, x, y, i) - channel(&ambient, x, y, i),
                    channel(&shadowed, x, y, j) - channel(&ambient, x, y, j),
                );
                let without = channel(&unshadowed, x, y, i) - channel(&ambient, x, y, i);
                if own.abs() > 2 || other < 20 || without < 20 {
                    wrong.push(format!(
                        "({x},{y}) {p}: light {i} adds {own} (without shadows {without}), light {j} adds {other}"
                    ));
                }
            }
        }
        eprintln!("light {i}: {checked} floor samples in its shadow and another light's light");
        assert!(checked >= 10, "light {i}: only {checked} samples");
        assert!(
            wrong.is_empty(),
            "light {i}: {} of {checked} samples wrong:\n{}",
            wrong.len(),
            wrong[..wrong.len().min(8)].join("\n")
        );
    }
    assert_eq!(run.gl_errors(), 0);
}

/// Key M, figure 10.2b: the overlay's centre pixel shows the depth map where the ray from the
/// light through that pixel's map coordinates first meets the scene (the CPU's ray casting),
/// linearised as overlay.frag says: z the distance along the light's axis, brightness
/// 1 - (z - near) / (shown far - near), the shown far twice the distance to the aim point. The
/// pixel left of the overlay and the one below it are the scene's.
#[test]
fn the_overlay_shows_the_lights_depth_linearised() {
    let Some(mut run) = start(512) else { return };
    let scene = run.image.clone();
    run.script("key m");
    assert!(run.exercise().show_map);
    let ex = run.exercise();
    let spot = ex.white[0];
    let side = (SIZE.1 / 3).min(SIZE.0 / 3);
    let (px, py) = (SIZE.0 - side / 2, side / 2);
    // The pixel's centre in the overlay's texture coordinates (v up), then in the map's NDC.
    let u = ((px - (SIZE.0 - side)) as f32 + 0.5) / side as f32;
    let v = ((side - 1 - py) as f32 + 0.5) / side as f32;
    let inverse = spot.view.clip_matrix().inverse();
    let ndc = Vec2::new(2.0 * u - 1.0, 2.0 * v - 1.0);
    let (a, b) = (
        inverse.project_point3(ndc.extend(-1.0)),
        inverse.project_point3(ndc.extend(1.0)),
    );
    let dir = (b - a).normalize();
    let position = spot.view.position;
    let t = Occluders::all(ex)
        .nearest(position, dir)
        .expect("the light sees the scene");
    let z = (dir * t).dot(spot.view.axis());
    let (near, far) = (spot.view.near, spot.view.far);
    let shown_far = (2.0 * (spot.target - position).length()).min(far);
    let bright = (1.0 - (z - near) / (shown_far - near)).clamp(0.0, 1.0);
    let want = (bright * 255.0).round() as i32;
    let got = run.pixel(px, py);
    eprintln!("overlay centre: depth {z:.3} along the axis, expected {want}, got {got:?}");
    assert!(
        got[0] == got[1] && got[1] == got[2] && (i32::from(got[0]) - want).abs() <= 3,
        "overlay centre {got:?}, expected grey {want} (z {z:.3})"
    );
    assert_ne!(
        scene.get_pixel(px, py).0,
        got,
        "the overlay must cover the scene there"
    );
    for (x, y) in [(SIZE.0 - side - 1, py), (px, side + 1)] {
        assert_eq!(
            run.pixel(x, y),
            scene.get_pixel(x, y).0,
            "({x},{y}), outside the overlay, must be the scene"
        );
    }
    assert_eq!(run.gl_errors(), 0);
}

/// Key R: the resolution steps 1024 (default), 2048, 256 (wrapping round), 512, 1024, and the
/// maps follow at the next frame; with PCF (default) the penumbra is about two texels wide, so
/// at 256 texels the floor shows at least three times as many in-between samples as at 1024,
/// nearly all of them near a shadow edge by the CPU's ray casting.
#[test]
fn key_r_steps_the_resolution_and_the_penumbra_narrows_with_it() {
    let Some(mut run) = testing::run::<Vjezba10>(Some(SIZE), "") else {
        return;
    };
    assert_eq!(run.exercise().resolution, vjezba10::DEFAULT_RESOLUTION);
    assert!(run.exercise().fixes.pcf);
    let ex = run.exercise();
    let occluders = Occluders::of(ex);
    let (eye, light) = (ex.camera.transform.position, ex.white[0].view.position);
    let between = |run: &mut TestRun<Vjezba10>| {
        let r = render(run);
        let samples = floor_samples(run, &r);
        let soft: Vec<Vec3> = samples
            .iter()
            .filter(|s| s.3 > 0.1 && s.3 < 0.9)
            .map(|s| s.2)
            .collect();
        let away = soft
            .iter()
            .filter(|&&p| cpu_shadowed(&occluders, eye, light, p, 0.12).is_some())
            .count();
        (soft.len(), away)
    };
    let (at_1024, away_1024) = between(&mut run);
    let mut at_256 = (0, 0);
    for resolution in [2048, 256, 512, 1024] {
        run.script("key r");
        let ex = run.exercise();
        assert_eq!(ex.resolution, resolution);
        assert!(ex.maps().iter().all(|m| m.resolution() == resolution));
        if resolution == 256 {
            at_256 = between(&mut run);
        }
    }
    eprintln!(
        "in-between samples with PCF: {} at 256 ({} away from edges), {at_1024} at 1024 ({away_1024} away)",
        at_256.0, at_256.1
    );
    assert!(at_1024 >= 10, "only {at_1024} in-between samples at 1024");
    assert!(
        at_256.0 >= 3 * at_1024,
        "256: {} vs 1024: {at_1024}",
        at_256.0
    );
    assert!(
        at_256.1 * 20 <= at_256.0 && away_1024 * 20 <= at_1024.max(20),
        "in-between samples away from shadow edges: {at_256:?}, {away_1024} of {at_1024}"
    );
    assert_eq!(run.gl_errors(), 0);
}
