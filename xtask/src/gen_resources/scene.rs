//! Extra meshes and textures for the scene of lab 10 (more than ten textured objects).

use std::f32::consts::{PI, TAU};
use std::path::Path;

use glam::{Vec2, Vec3};

use super::obj::{Mtl, ObjBuilder};
use super::texture::{hash01, mix, scale, smoothstep, write, Canvas};

/// Side of the scene textures in pixels.
const TEX: u32 = 256;

/// A 20 x 20 plane at y = 0 facing +y, 10 x 10 quads, uvs repeating every 2 units (`GL_REPEAT`).
pub fn floor() -> ObjBuilder {
    let mut m = ObjBuilder::default();
    let n = 10;
    let first = m.positions.len() as u32;
    // Rows run towards -z so that u = +x, v = -z and u x v = +y (counter-clockwise from above).
    for r in 0..=n {
        for c in 0..=n {
            let (x, z) = (-10.0 + 2.0 * c as f32, 10.0 - 2.0 * r as f32);
            m.vertex(Vec3::new(x, 0.0, z), Vec2::new(c as f32, r as f32), Vec3::Y);
        }
    }
    m.grid(first, n, n);
    m
}

/// A unit-radius UV sphere; the pole rows are triangles, the rest quads.
pub fn sphere() -> ObjBuilder {
    let (slices, stacks) = (32u32, 16u32);
    let mut m = ObjBuilder::default();
    // Rows from the south pole up, columns eastwards: u grows with longitude, v with latitude.
    for s in 0..=stacks {
        let v = s as f32 / stacks as f32;
        let lat = -PI / 2.0 + PI * v;
        for k in 0..=slices {
            let u = k as f32 / slices as f32;
            let lon = TAU * u;
            let n = Vec3::new(lat.cos() * lon.sin(), lat.sin(), lat.cos() * lon.cos());
            m.vertex(n, Vec2::new(u, v), n);
        }
    }
    let stride = slices + 1;
    for s in 0..stacks {
        for k in 0..slices {
            let a = s * stride + k;
            let (b, c, d) = (a + 1, a + 1 + stride, a + stride);
            match s {
                0 => m.face(&[a, c, d]),
                _ if s == stacks - 1 => m.face(&[a, b, d]),
                _ => m.face(&[a, b, c, d]),
            }
        }
    }
    m
}

/// A torus around the y axis: ring radius 0.7, tube radius 0.3.
pub fn torus() -> ObjBuilder {
    let (ring, tube) = (48u32, 16u32);
    let (big, small) = (0.7, 0.3);
    let mut m = ObjBuilder::default();
    for t in 0..=tube {
        let v = t as f32 / tube as f32;
        let phi = TAU * v;
        for r in 0..=ring {
            let u = r as f32 / ring as f32;
            let theta = TAU * u;
            let dir = Vec3::new(theta.sin(), 0.0, theta.cos());
            let n = dir * phi.cos() + Vec3::Y * phi.sin();
            m.vertex(dir * big + n * small, Vec2::new(u * 4.0, v), n);
        }
    }
    m.grid(0, ring, tube);
    m
}

/// Appends one planar quad, corners counter-clockwise seen from outside.
fn flat_face(m: &mut ObjBuilder, corners: [Vec3; 4], uvs: [Vec2; 4]) {
    let n = (corners[2] - corners[0]).cross(corners[3] - corners[1]);
    let idx: Vec<u32> = corners
        .iter()
        .zip(uvs)
        .map(|(&p, uv)| m.vertex(p, uv, n))
        .collect();
    m.face(&idx);
}

/// The parallelogram `p0 + a*u + b*v` (a, b in {0, 1}) with uvs `uv_scale * (a*|u|, b*|v|)`;
/// `u x v` points outwards.
fn flat_rect(m: &mut ObjBuilder, p0: Vec3, u: Vec3, v: Vec3, uv_scale: f32) {
    let (su, sv) = (u.length() * uv_scale, v.length() * uv_scale);
    flat_face(
        m,
        [p0, p0 + u, p0 + u + v, p0 + v],
        [
            Vec2::ZERO,
            Vec2::new(su, 0.0),
            Vec2::new(su, sv),
            Vec2::new(0.0, sv),
        ],
    );
}

/// A 2 x 2 x 2 box with per-side vertices: 6 quads, 24 vertices, each side mapping the whole
/// texture (unlike `kocka.obj`, whose 8 shared vertices cannot carry per-side uvs or normals).
pub fn cube_uv() -> ObjBuilder {
    let mut m = ObjBuilder::default();
    let (lo, d) = (Vec3::splat(-1.0), 2.0);
    let (x, y, z) = (Vec3::X * d, Vec3::Y * d, Vec3::Z * d);
    let sides = [
        (lo + z, x, y),      // front  (+z)
        (lo + x + z, -z, y), // right  (+x)
        (lo + x, -x, y),     // back   (-z)
        (lo, z, y),          // left   (-x)
        (lo + y + z, x, -z), // top    (+y)
        (lo, x, z),          // bottom (-y)
    ];
    for (p0, u, v) in sides {
        flat_rect(&mut m, p0, u, v, 1.0 / d);
    }
    m
}

/// A square picture frame with a square hole: outer half-size 1, hole half-size 0.6, depth 0.3.
/// Its inner sides face the hole, so it is concave and casts a shadow with a hole in it.
pub fn frame() -> ObjBuilder {
    let (outer, inner, depth) = (1.0, 0.6, 0.15);
    let square = |h: f32| [(-h, -h), (h, -h), (h, h), (-h, h)].map(|(x, y)| Vec2::new(x, y));
    let (o, i) = (square(outer), square(inner));
    let at = |p: Vec2, z: f32| p.extend(z);
    // Planar mapping of the rings: one texture across the frame.
    let uv = |p: Vec2| p * 0.5 + Vec2::splat(0.5);
    let mut m = ObjBuilder::default();
    for k in 0..4 {
        let n = (k + 1) % 4;
        flat_face(
            &mut m,
            [
                at(o[k], depth),
                at(o[n], depth),
                at(i[n], depth),
                at(i[k], depth),
            ],
            [uv(o[k]), uv(o[n]), uv(i[n]), uv(i[k])],
        );
        flat_face(
            &mut m,
            [
                at(o[k], -depth),
                at(i[k], -depth),
                at(i[n], -depth),
                at(o[n], -depth),
            ],
            [uv(o[k]), uv(i[k]), uv(i[n]), uv(o[n])],
        );
        let up = Vec3::Z * 2.0 * depth;
        flat_rect(&mut m, at(o[k], -depth), at(o[n] - o[k], 0.0), up, 0.5);
        flat_rect(&mut m, at(i[n], -depth), at(i[k] - i[n], 0.0), up, 0.5);
    }
    m
}

fn checker() -> Canvas {
    Canvas::from_fn(TEX, TEX, |x, y| {
        let light = (x / 32 + y / 32) % 2 == 0;
        if light {
            [0.85, 0.85, 0.82]
        } else {
            [0.25, 0.27, 0.3]
        }
    })
}

fn bricks() -> Canvas {
    let (bw, bh) = (64u32, 32u32);
    Canvas::from_fn(TEX, TEX, |x, y| {
        let row = y / bh;
        // Every other row is shifted by half a brick, as in a running bond.
        let xs = x + (row % 2) * bw / 2;
        let col = (xs / bw) % (TEX / bw);
        let (fx, fy) = ((xs % bw) as f32 + 0.5, (y % bh) as f32 + 0.5);
        let edge = fx.min(bw as f32 - fx).min(fy).min(bh as f32 - fy);
        let tint = 0.8 + 0.35 * hash01(col, row, 3);
        let brick = scale([0.62, 0.25, 0.16], tint);
        mix([0.7, 0.68, 0.62], brick, smoothstep(1.5, 3.0, edge))
    })
}

fn wood() -> Canvas {
    Canvas::from_fn(TEX, TEX, |x, y| {
        let (u, v) = (x as f32 / TEX as f32, y as f32 / TEX as f32);
        // Rings around an axis outside the picture, bent by a slow wave: tileable in u.
        let warp = 0.04 * (TAU * 2.0 * u).sin();
        let r = ((v - 1.6 + warp).powi(2) + 0.02).sqrt() * 18.0;
        let ring = smoothstep(0.3, 0.9, (r.fract() - 0.5).abs() * 2.0);
        mix([0.55, 0.36, 0.2], [0.36, 0.2, 0.1], ring)
    })
}

/// One scene object: file and material name, mesh, diffuse colour and texture file name.
struct Item {
    name: &'static str,
    mesh: ObjBuilder,
    kd: Vec3,
    texture: &'static str,
}

/// Writes `scene/*.obj`, one `.mtl` each, and `scene/textures/*.png` into `dir`.
pub fn write_all(dir: &Path) -> anyhow::Result<()> {
    let items = [
        Item {
            name: "floor",
            mesh: floor(),
            kd: Vec3::splat(0.8),
            texture: "checker.png",
        },
        Item {
            name: "sphere",
            mesh: sphere(),
            kd: Vec3::new(0.7, 0.7, 0.8),
            texture: "checker.png",
        },
        Item {
            name: "torus",
            mesh: torus(),
            kd: Vec3::new(0.8, 0.6, 0.4),
            texture: "wood.png",
        },
        Item {
            name: "cube_uv",
            mesh: cube_uv(),
            kd: Vec3::new(0.8, 0.5, 0.4),
            texture: "bricks.png",
        },
        Item {
            name: "frame",
            mesh: frame(),
            kd: Vec3::new(0.7, 0.5, 0.3),
            texture: "wood.png",
        },
    ];
    for item in &items {
        let map = format!("textures/{}", item.texture);
        let mtl = Mtl {
            name: item.name,
            ns: 32.0,
            ka: Vec3::splat(0.1),
            kd: item.kd,
            ks: Vec3::splat(0.3),
            maps: &[("map_Kd", &map)],
        };
        let mtl_file = format!("{}.mtl", item.name);
        write(&dir.join(&mtl_file), mtl.to_text().as_bytes())?;
        let header = format!(
            "{}.obj: generated by `cargo xtask gen-resources`",
            item.name
        );
        let obj = item.mesh.to_obj(&header, &mtl_file, item.name, item.name);
        write(&dir.join(format!("{}.obj", item.name)), obj.as_bytes())?;
    }
    for (name, canvas) in [
        ("checker.png", checker()),
        ("bricks.png", bricks()),
        ("wood.png", wood()),
    ] {
        write(&dir.join("textures").join(name), &canvas.to_png()?)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::obj::check::assert_outward;
    use super::*;

    #[test]
    fn meshes_wind_outwards() {
        for (name, mesh) in [
            ("floor", floor()),
            ("sphere", sphere()),
            ("torus", torus()),
            ("cube_uv", cube_uv()),
            ("frame", frame()),
        ] {
            assert_outward(name, &mesh);
        }
    }

    #[test]
    fn cube_has_24_vertices_and_frame_a_hole() {
        let cube = cube_uv();
        assert_eq!((cube.positions.len(), cube.faces.len()), (24, 6));
        let frame = frame();
        assert_eq!(frame.faces.len(), 16);
        // Nothing covers the centre: every face stays outside the hole's square.
        assert!(frame
            .faces
            .iter()
            .all(|f| f.iter().any(|&i| frame.positions[i as usize]
                .truncate()
                .abs()
                .max_element()
                > 0.59)));
    }

    #[test]
    fn sphere_vertices_lie_on_the_unit_sphere() {
        assert!(sphere()
            .positions
            .iter()
            .all(|p| (p.length() - 1.0).abs() < 1e-5));
    }
}
