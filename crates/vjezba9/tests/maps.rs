//! What each map of lab 9 does, on a flat textured quad whose maps the test writes itself, against
//! a CPU evaluation of the Phong model written here (not the program's): the diffuse texture
//! replaces Kd by the texel at (u, v), the right way up (key T); ambient
//! occlusion darkens only the ambient term and only where the map is dark; the glossiness map sets
//! the highlight's exponent texel by texel; the normal map turns the normal in the tangent frame,
//! the right way also where the UVs are mirrored; parallax mapping shifts the texture by the view
//! direction's part in the surface.

use std::path::{Path, PathBuf};

use image::{Rgba, RgbaImage};
use irg_core::glam::{Vec2, Vec3};
use irg_core::scene::{Camera, Light, Transform};
use irg_core::testing::{self, TestRun};
use vjezba9::{Maps, Vjezba9};

const SIZE: (u32, u32) = (240, 240);

/// A folder of the test's own files, removed when dropped (also when the test panics).
struct Scratch(tempfile::TempDir);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = tempfile::Builder::new()
            .prefix(&format!("irg-vjezba9-{name}-"))
            .tempdir()
            .unwrap();
        Scratch(dir)
    }

    fn path(&self, file: &str) -> PathBuf {
        self.0.path().join(file)
    }
}

/// A 64x64 texture, `left` for u < 0.5 and `right` for u >= 0.5 (rows top first, as files are).
fn halves(path: &Path, left: [u8; 4], right: [u8; 4]) {
    RgbaImage::from_fn(64, 64, |x, _| Rgba(if x < 32 { left } else { right }))
        .save(path)
        .unwrap();
}

/// The quad [-1, 1]^2 in z = 0 facing +z, u along +x (or along -x when `mirrored`) and v along +y,
/// with the material `mtl` (its lines after `newmtl`).
fn quad(dir: &Scratch, mirrored: bool, mtl: &str) -> PathBuf {
    let u = |x: f32| {
        if mirrored {
            (1.0 - x) / 2.0
        } else {
            (x + 1.0) / 2.0
        }
    };
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mut obj = String::from("mtllib quad.mtl\nusemtl Quad\n");
    for (x, y) in corners {
        obj += &format!("v {x} {y} 0\n");
    }
    for (x, y) in corners {
        obj += &format!("vt {} {}\n", u(x), (y + 1.0) / 2.0);
    }
    obj += "vn 0 0 1\n";
    // Counter-clockwise seen from +z in both cases: the winding is the positions'.
    obj += "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
    std::fs::write(dir.path("quad.obj"), obj).unwrap();
    std::fs::write(dir.path("quad.mtl"), format!("newmtl Quad\n{mtl}")).unwrap();
    dir.path("quad.obj")
}

/// The chapter's model, evaluated here: Ia ka ao + Id kd max(0, n.l) + Is ks max(0, r.v)^s.
struct Shade {
    ka: Vec3,
    kd: Vec3,
    ks: Vec3,
    shininess: f32,
    ao: f32,
}

fn phong(light: &Light, s: &Shade, p: Vec3, n: Vec3, eye: Vec3) -> Vec3 {
    let l = (light.transform.position - p).normalize();
    let v = (eye - p).normalize();
    let nl = n.dot(l);
    let mut c = light.ambient * s.ka * s.ao + light.diffuse * s.kd * nl.max(0.0);
    if nl > 0.0 {
        let r = 2.0 * nl * n - l;
        c += light.specular * s.ks * r.dot(v).max(0.0).powf(s.shininess);
    }
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// Where the ray through the centre of image pixel (px, py) meets the plane z = 0.
fn on_quad(camera: &Camera, px: u32, py: u32) -> Option<Vec3> {
    let ndc = Vec2::new(
        2.0 * (px as f32 + 0.5) / SIZE.0 as f32 - 1.0,
        1.0 - 2.0 * (py as f32 + 0.5) / SIZE.1 as f32,
    );
    let inverse = (camera.perspective_matrix(SIZE.0, SIZE.1) * camera.view_matrix()).inverse();
    let near = inverse.project_point3(ndc.extend(-1.0));
    let far = inverse.project_point3(ndc.extend(1.0));
    let t = -near.z / (far.z - near.z);
    let p = near + (far - near) * t;
    (p.x.abs() < 0.95 && p.y.abs() < 0.95).then_some(p)
}

fn run_quad(model: PathBuf, maps: Maps, light: Light) -> Option<TestRun<Vjezba9>> {
    let mut run = testing::run_with_model::<Vjezba9>(Some(SIZE), Some(model), "")?;
    let ex = run.exercise_mut();
    ex.maps = maps;
    ex.light = light;
    ex.head = Transform::default();
    run.script("");
    Some(run)
}

/// Compares every 6th pixel on the quad (away from u = 0.5, where a map's halves meet) with
/// `expected(p, u)`, 8-bit within 2; returns how many were compared.
fn assert_matches(
    run: &TestRun<Vjezba9>,
    what: &str,
    expected: impl Fn(Vec3, f32) -> Vec3,
) -> usize {
    assert_matches_where(
        run,
        what,
        |uv| (uv.x - 0.5).abs() < 0.06,
        |p, uv| expected(p, uv.x),
    )
}

/// Compares every 6th pixel on the quad, except where `skip(uv)`, with `expected(p, uv)`, 8-bit
/// within 2; returns how many were compared.
fn assert_matches_where(
    run: &TestRun<Vjezba9>,
    what: &str,
    skip: impl Fn(Vec2) -> bool,
    expected: impl Fn(Vec3, Vec2) -> Vec3,
) -> usize {
    let camera = run.exercise().camera;
    let mut compared = 0;
    let mut wrong = Vec::new();
    for py in (3..SIZE.1).step_by(6) {
        for px in (3..SIZE.0).step_by(6) {
            let Some(p) = on_quad(&camera, px, py) else {
                continue;
            };
            let uv = (p.truncate() + Vec2::ONE) / 2.0;
            if skip(uv) {
                continue;
            }
            compared += 1;
            let want = (expected(p, uv) * 255.0).round();
            let got = run.pixel(px, py);
            if (0..3).any(|i| (f32::from(got[i]) - want[i]).abs() > 2.0) {
                wrong.push(format!(
                    "({px},{py}) uv {:.2} {:.2}: got {got:?}, expected {want}",
                    uv.x, uv.y
                ));
            }
        }
    }
    assert!(compared > 300, "{what}: only {compared} pixels on the quad");
    assert!(
        wrong.is_empty(),
        "{what}: {} of {compared} pixels differ from the CPU model:\n{}",
        wrong.len(),
        wrong[..wrong.len().min(8)].join("\n")
    );
    assert_eq!(run.gl_errors(), 0);
    compared
}

fn maps(ao: bool, gloss: bool, normal: bool, parallax: bool, diffuse: bool) -> Maps {
    Maps {
        diffuse,
        ao,
        gloss,
        normal,
        parallax,
    }
}

fn front_light() -> Light {
    Light {
        transform: Transform::at(Vec3::new(0.5, 1.0, 3.0)),
        ..Light::default()
    }
}

/// Key 1: the AO map (0.25 on the left half, 1 on the right) multiplies Ia ka there and nothing
/// else: the left half loses exactly 0.75 Ia ka, the right half nothing.
#[test]
fn ao_darkens_only_the_ambient_term_where_the_map_is_dark() {
    let dir = Scratch::new("ao");
    halves(&dir.path("ao.png"), [64, 64, 64, 255], [255; 4]);
    let mtl = "Ka 0.6 0.5 0.4\nKd 0.3 0.3 0.3\nKs 0 0 0\nNs 10\nmap_Ka ao.png\n";
    let model = quad(&dir, false, mtl);
    let shade = |ao: f32| Shade {
        ka: Vec3::new(0.6, 0.5, 0.4),
        kd: Vec3::splat(0.3),
        ks: Vec3::ZERO,
        shininess: 10.0,
        ao,
    };
    for on in [false, true] {
        let Some(run) = run_quad(
            model.clone(),
            maps(on, false, false, false, false),
            front_light(),
        ) else {
            return;
        };
        let eye = run.exercise().camera.transform.position;
        let light = run.exercise().light;
        assert_matches(&run, &format!("AO {on}"), |p, u| {
            let ao = if on && u < 0.5 { 64.0 / 255.0 } else { 1.0 };
            phong(&light, &shade(ao), p, Vec3::Z, eye)
        });
    }
}

/// Key 2: the glossiness map sets the exponent per texel, n = 2^(1 + 7 g): 2 where g = 0 (left),
/// 256 where g = 1 (right); without the key the material's Ns holds everywhere.
#[test]
fn glossiness_sets_the_highlight_where_the_map_says() {
    let dir = Scratch::new("gloss");
    halves(&dir.path("gloss.png"), [0, 0, 0, 255], [255; 4]);
    let mtl = "Ka 0 0 0\nKd 0.2 0.2 0.2\nKs 0.8 0.8 0.8\nNs 20\nmap_Ns gloss.png\n";
    let model = quad(&dir, false, mtl);
    // The light mirrored about the quad's normal from the eye: the highlight lies on the quad.
    let light = Light {
        transform: Transform::at(Vec3::new(-0.6, -0.6, 3.0)),
        ..Light::default()
    };
    for on in [false, true] {
        let Some(run) = run_quad(model.clone(), maps(false, on, false, false, false), light) else {
            return;
        };
        let eye = run.exercise().camera.transform.position;
        assert_matches(&run, &format!("gloss {on}"), |p, u| {
            let shininess = match (on, u < 0.5) {
                (false, _) => 20.0,
                (true, true) => 2.0,
                (true, false) => 256.0,
            };
            let s = Shade {
                ka: Vec3::ZERO,
                kd: Vec3::splat(0.2),
                ks: Vec3::splat(0.8),
                shininess,
                ao: 1.0,
            };
            phong(&light, &s, p, Vec3::Z, eye)
        });
    }
}

/// Key 3: a normal map tilted toward +v in tangent space turns the normal toward +y, lit from
/// above, on a quad with ordinary UVs and on one with u mirrored (its tangent points to -x): there
/// the bitangent must still be +y, which only the tangent's handedness gives (N x T alone is -y).
#[test]
fn the_normal_map_tilts_the_normal_in_the_tangent_frame_mirrored_uvs_too() {
    let texel = [128u8, 204, 230];
    let decoded = Vec3::from(texel.map(|c| f32::from(c) / 255.0 * 2.0 - 1.0)).normalize();
    // T = u direction, B = v direction (+y), N = +z; the mapped normal is T x + B y + N z.
    let world = |t: Vec3| (t * decoded.x + Vec3::Y * decoded.y + Vec3::Z * decoded.z).normalize();
    let light = Light {
        transform: Transform::at(Vec3::new(0.0, 3.0, 1.0)),
        ..Light::default()
    };
    let shade = Shade {
        ka: Vec3::splat(0.1),
        kd: Vec3::splat(0.7),
        ks: Vec3::splat(0.2),
        shininess: 10.0,
        ao: 1.0,
    };
    for (mirrored, tangent) in [(false, Vec3::X), (true, Vec3::NEG_X)] {
        let dir = Scratch::new(if mirrored {
            "normal-mirrored"
        } else {
            "normal"
        });
        let [r, g, b] = texel;
        halves(&dir.path("normal.png"), [r, g, b, 255], [r, g, b, 255]);
        let mtl = "Ka 0.1 0.1 0.1\nKd 0.7 0.7 0.7\nKs 0.2 0.2 0.2\nNs 10\nnorm normal.png\n";
        let model = quad(&dir, mirrored, mtl);
        let Some(run) = run_quad(model, maps(false, false, true, false, false), light) else {
            return;
        };
        let eye = run.exercise().camera.transform.position;
        let n = world(tangent);
        assert!(n.y > 0.5, "the relief leans toward the light above");
        assert_matches(&run, &format!("normal map, mirrored {mirrored}"), |p, _| {
            phong(&light, &shade, p, n, eye)
        });
    }
}

/// Key 4: parallax mapping with a height of 1 everywhere samples the texture at
/// uv + v_t (h - 0.5) s, v_t the unit vector to the eye in the tangent frame: the edge between a
/// red and a blue half is seen where that shifted uv crosses 0.5, a few pixels from where it is
/// without the key, and on the side away from the eye.
#[test]
fn parallax_shifts_the_texture_by_the_view_direction() {
    let dir = Scratch::new("parallax");
    halves(&dir.path("diffuse.png"), [255, 0, 0, 255], [0, 0, 255, 255]);
    halves(&dir.path("height.png"), [255; 4], [255; 4]);
    let mtl = "Ka 0 0 0\nKd 1 1 1\nKs 0 0 0\nNs 10\nmap_Kd diffuse.png\nmap_bump height.png\n";
    let model = quad(&dir, false, mtl);
    let scale = 0.2;
    let row = SIZE.1 / 2;
    let edge_column = |run: &TestRun<Vjezba9>| {
        (0..SIZE.0).find(|&x| {
            let c = run.pixel(x, row);
            c[2] > c[0] && c[2] > 40
        })
    };
    let mut edges = Vec::new();
    for on in [false, true] {
        let Some(mut run) = run_quad(
            model.clone(),
            maps(false, false, false, on, true),
            front_light(),
        ) else {
            return;
        };
        run.exercise_mut().parallax_scale = scale;
        run.script("");
        let camera = run.exercise().camera;
        let eye = camera.transform.position;
        // The first pixel of the row whose shifted u is past 0.5: blue from there on.
        let predicted = (0..SIZE.0)
            .find(|&x| {
                on_quad(&camera, x, row).is_some_and(|p| {
                    let v = (eye - p).normalize();
                    let shift = if on { v.x * 0.5 * scale } else { 0.0 };
                    (p.x + 1.0) / 2.0 + shift >= 0.5
                })
            })
            .unwrap();
        let measured = edge_column(&run).expect("no blue half");
        assert!(
            measured.abs_diff(predicted) <= 1,
            "parallax {on}: the edge is at column {measured}, expected {predicted}"
        );
        edges.push(measured as i32);
    }
    let shift = edges[1] - edges[0];
    // The eye is at +x: the texture is sampled further toward +u, so its edge is seen toward -x.
    assert!(shift <= -3, "parallax moved the edge by {shift} pixels");
}

/// Key T, the lab's task: with the texture on, kd is the `map_Kd` texel at the fragment's (u, v),
/// off it is the material's Kd (here not 1, so the two differ everywhere). The texture has four
/// quadrants of their own colour, so a texture seen upside down in v (rows not flipped, or
/// flipped twice) or mirrored in u puts the wrong colour on every quadrant.
#[test]
fn key_t_takes_kd_from_the_texel_at_uv_and_kd_without_it() {
    let dir = Scratch::new("diffuse");
    // (u < 0.5, v < 0.5), (u >= 0.5, v < 0.5), (u < 0.5, v >= 0.5), (u >= 0.5, v >= 0.5).
    let quadrants: [[u8; 3]; 4] = [[200, 40, 40], [40, 200, 40], [40, 40, 200], [200, 200, 40]];
    // Files store the top row (v = 1) first.
    RgbaImage::from_fn(64, 64, |x, y| {
        let [r, g, b] = quadrants[usize::from(x >= 32) + 2 * usize::from(y < 32)];
        Rgba([r, g, b, 255])
    })
    .save(dir.path("diffuse.png"))
    .unwrap();
    let mtl = "Ka 0.2 0.2 0.2\nKd 0.3 0.5 0.7\nKs 0.3 0.3 0.3\nNs 10\nmap_Kd diffuse.png\n";
    let model = quad(&dir, false, mtl);
    let Some(mut run) = run_quad(model, Maps::BASE, front_light()) else {
        return;
    };
    assert!(run.exercise().has_diffuse_map);
    let (eye, light) = (
        run.exercise().camera.transform.position,
        run.exercise().light,
    );
    let shade = |kd: Vec3| Shade {
        ka: Vec3::splat(0.2),
        kd,
        ks: Vec3::splat(0.3),
        shininess: 10.0,
        ao: 1.0,
    };
    let near_a_border = |uv: Vec2| (uv - Vec2::splat(0.5)).abs().min_element() < 0.06;
    let texel = |uv: Vec2| {
        let q = quadrants[usize::from(uv.x >= 0.5) + 2 * usize::from(uv.y >= 0.5)];
        Vec3::from(q.map(|c| f32::from(c) / 255.0))
    };
    assert_matches_where(&run, "T on: kd = texel(u, v)", near_a_border, |p, uv| {
        phong(&light, &shade(texel(uv)), p, Vec3::Z, eye)
    });
    run.script("key t");
    assert_eq!(run.exercise().maps, Maps::NONE);
    assert_matches_where(&run, "T off: kd = Kd", near_a_border, |p, _| {
        phong(&light, &shade(Vec3::new(0.3, 0.5, 0.7)), p, Vec3::Z, eye)
    });
}
