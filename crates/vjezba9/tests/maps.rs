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
use vjezba9::{MapSource, Maps, Vjezba9};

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
    quad_as(
        dir,
        "quad",
        "Quad",
        mirrored,
        &format!("newmtl Quad\n{mtl}"),
    )
}

/// [`quad`] written as `<name>.obj` with material `material` and the whole `.mtl` text.
fn quad_as(dir: &Scratch, name: &str, material: &str, mirrored: bool, mtl: &str) -> PathBuf {
    let u = |x: f32| {
        if mirrored {
            (1.0 - x) / 2.0
        } else {
            (x + 1.0) / 2.0
        }
    };
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mut obj = format!("mtllib {name}.mtl\nusemtl {material}\n");
    for (x, y) in corners {
        obj += &format!("v {x} {y} 0\n");
    }
    for (x, y) in corners {
        obj += &format!("vt {} {}\n", u(x), (y + 1.0) / 2.0);
    }
    obj += "vn 0 0 1\n";
    // Counter-clockwise seen from +z in both cases: the winding is the positions'.
    obj += "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
    std::fs::write(dir.path(&format!("{name}.obj")), obj).unwrap();
    std::fs::write(dir.path(&format!("{name}.mtl")), mtl).unwrap();
    dir.path(&format!("{name}.obj"))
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
    assert!(run.exercise().available.diffuse);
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

/// How a grey map is stored: the course's AO, glossiness and height maps are grayscale PNGs, but
/// a student's tool may write them as RGB or RGBA.
#[derive(Debug, Clone, Copy)]
enum Layout {
    Grey,
    Rgb,
    Rgba,
}

/// A 64x64 grey map, `left` for u < 0.5 and `right` for u >= 0.5, in `layout`.
fn grey_halves(path: &Path, left: u8, right: u8, layout: Layout) {
    let grey = |x: u32| if x < 32 { left } else { right };
    let saved = match layout {
        Layout::Grey => image::GrayImage::from_fn(64, 64, |x, _| image::Luma([grey(x)])).save(path),
        Layout::Rgb => image::RgbImage::from_fn(64, 64, |x, _| image::Rgb([grey(x); 3])).save(path),
        Layout::Rgba => RgbaImage::from_fn(64, 64, |x, _| {
            let g = grey(x);
            Rgba([g, g, g, 255])
        })
        .save(path),
    };
    saved.unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

/// The course's own layout, as Blender wrote it: `glava.obj` with material `Body`, whose
/// `glava.mtl` names only `map_Kd textures\\_Diffuse.png` (the backslash doubled, as in the
/// course's file), and a `textures/` folder with `_Diffuse.png`. The geometry is the quad, so the
/// test knows each pixel's (u, v). Ka 0.6 0.5 0.4, Kd 0.3 (the diffuse texture's grey too), no
/// specular.
fn course_head(dir: &Scratch) -> PathBuf {
    std::fs::create_dir_all(dir.path("textures")).unwrap();
    image::RgbImage::from_pixel(8, 8, image::Rgb([77, 77, 77]))
        .save(dir.path("textures/_Diffuse.png"))
        .unwrap();
    let mtl = "# Blender MTL File: 'glava.blend'\n# Material Count: 1\n\nnewmtl Body\n\
               Ns 10.000000\nKa 0.600000 0.500000 0.400000\nKd 0.300000 0.300000 0.300000\n\
               Ks 0.000000 0.000000 0.000000\nKe 0.000000 0.000000 0.000000\nNi 1.450000\n\
               d 1.000000\nillum 2\nmap_Kd textures\\\\_Diffuse.png\n";
    quad_as(dir, "glava", "Body", false, mtl)
}

/// The course's `.mtl` names no extra map and no file of the course's names lies beside the
/// diffuse texture: each key says once which `.mtl` line would add its map, then only that it is
/// unavailable, and the map stays off.
#[test]
fn a_map_the_course_material_does_not_name_is_reported_with_the_line_to_add() {
    let dir = Scratch::new("course-bare");
    let model = course_head(&dir);
    let Some(run) = testing::run_with_model::<Vjezba9>(
        Some(SIZE),
        Some(model),
        "key 1; key 1; key 2; key 3; key 4",
    ) else {
        return;
    };
    let ex = run.exercise();
    assert!(
        ex.available.diffuse,
        "map_Kd with a doubled backslash is found"
    );
    assert_eq!(ex.maps, Maps::BASE, "no extra map is on");
    assert!(ex.sources.iter().all(|s| *s == MapSource::Missing));
    let console = run.console();
    for (key, line) in [
        (
            '1',
            "`map_Ka textures/_Ao.png` under `newmtl Body` in glava.mtl",
        ),
        ('2', "`map_Ns textures/_Glossiness.png`"),
        ('3', "`norm textures/_Normal.png`"),
        ('4', "`map_bump textures/_Height.png`"),
    ] {
        let hints: Vec<&String> = console.iter().filter(|l| l.contains(line)).collect();
        assert_eq!(
            hints.len(),
            1,
            "key {key}: the hint `{line}` once in {console:#?}"
        );
        assert!(
            hints[0].contains(&format!("({key}): unavailable")),
            "{}",
            hints[0]
        );
    }
    assert_eq!(
        console.last().map(String::as_str),
        Some("parallax (height map) (4): unavailable, the material names no map_bump map; add the line `map_bump textures/_Height.png` under `newmtl Body` in glava.mtl"),
    );
    assert!(
        console.contains(&"ambient occlusion: unavailable".to_owned()),
        "the second press of 1 only says so: {console:#?}"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// The course's folder holds every map under its own name beside `_Diffuse.png`, but the `.mtl`
/// names none: they are used, the console says which file was taken, and the AO key darkens the
/// ambient term exactly where the (grey) AO map is dark, whether the map is stored grey, RGB or
/// RGBA.
#[test]
fn the_course_file_names_are_used_when_the_material_names_no_map() {
    for layout in [Layout::Grey, Layout::Rgb, Layout::Rgba] {
        let dir = Scratch::new("course-maps");
        let model = course_head(&dir);
        grey_halves(&dir.path("textures/_Ao.png"), 64, 255, layout);
        grey_halves(&dir.path("textures/_Glossiness.png"), 128, 128, layout);
        grey_halves(&dir.path("textures/_Height.png"), 128, 128, layout);
        image::RgbImage::from_pixel(8, 8, image::Rgb([128, 128, 255]))
            .save(dir.path("textures/_Normal.png"))
            .unwrap();
        let shade = |ao: f32| Shade {
            ka: Vec3::new(0.6, 0.5, 0.4),
            kd: Vec3::splat(77.0 / 255.0),
            ks: Vec3::ZERO,
            shininess: 10.0,
            ao,
        };
        let Some(mut run) = run_quad(model, Maps::BASE, front_light()) else {
            return;
        };
        let ex = run.exercise();
        assert_eq!(ex.available, Maps::ALL, "{layout:?}");
        let ao = dir.0.path().join("textures").join("_Ao.png");
        assert_eq!(ex.sources[0], MapSource::CourseName(ao.clone()));
        let taken = format!("using {}", ao.display());
        assert!(
            run.said(&taken),
            "{layout:?}: `{taken}` in {:#?}",
            run.console()
        );
        let (eye, light) = (ex.camera.transform.position, ex.light);
        for on in [false, true] {
            if on {
                run.script("key 1");
                assert!(run.exercise().maps.ao);
                assert!(run.said("ambient occlusion: on"));
            }
            assert_matches(&run, &format!("{layout:?}, AO {on}"), |p, u| {
                let ao = if on && u < 0.5 { 64.0 / 255.0 } else { 1.0 };
                phong(&light, &shade(ao), p, Vec3::Z, eye)
            });
        }
    }
}

/// A map file that does not decode is left out, and its key says it is unavailable: it never
/// stands in as a white texture, which as a normal map would tilt every normal.
#[test]
fn a_map_that_does_not_load_is_unavailable() {
    let dir = Scratch::new("course-corrupt");
    let model = course_head(&dir);
    std::fs::write(dir.path("textures/_Normal.png"), b"not a png").unwrap();
    let Some(run) = testing::run_with_model::<Vjezba9>(Some(SIZE), Some(model), "key 3") else {
        return;
    };
    let ex = run.exercise();
    assert!(!ex.available.normal && !ex.maps.normal);
    assert_eq!(ex.sources[2], MapSource::Missing);
    assert!(
        run.said("normal map (3): unavailable"),
        "{:#?}",
        run.console()
    );
    assert_eq!(run.gl_errors(), 0);
}
