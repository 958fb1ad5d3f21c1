//! The procedural robot head `resources/glava/`: geometry, material and the five maps.
//!
//! The head is a union of rounded boxes (head, jaw, eyes, ears, antenna stick and ball) that
//! overlap without boolean operations, which is exactly what a z-buffer has to sort out (lab 8).
//! Each part owns a rectangle of the texture atlas, split into 3 x 2 cells, one per box side;
//! atlas positions are multiples of one 32-pixel panel so that the panel seams of the maps fall
//! on cell borders.

use std::path::Path;

use glam::{Vec2, Vec3};

use super::obj::{Mtl, ObjBuilder};
use super::texture::{hash01, mix, scale, smoothstep, write, Canvas};

/// Texture side in pixels.
const SIZE: u32 = 512;
/// Panels per texture side (one panel is `SIZE / UNITS` = 32 pixels).
const UNITS: u32 = 16;

/// What a part looks like in the maps.
#[derive(Clone, Copy, PartialEq)]
enum Look {
    Plating,
    Lens,
    Grille,
    Lamp,
}

/// One rounded box of the head.
struct Part {
    center: Vec3,
    half: Vec3,
    radius: f32,
    /// Grid segments along each rounded edge and along each flat stretch.
    arc_steps: usize,
    flat_steps: usize,
    /// Atlas origin (in panels from the bottom-left) and cell side (in panels).
    atlas: (u32, u32),
    cell: u32,
    look: Look,
}

const fn part(
    center: [f32; 3],
    half: [f32; 3],
    radius: f32,
    steps: (usize, usize),
    atlas: (u32, u32),
    cell: u32,
    look: Look,
) -> Part {
    Part {
        center: Vec3::from_array(center),
        half: Vec3::from_array(half),
        radius,
        arc_steps: steps.0,
        flat_steps: steps.1,
        atlas,
        cell,
        look,
    }
}

/// Head, jaw (the slot between them is the mouth), eyes sticking out of the face, ears, antenna.
const PARTS: [Part; 8] = [
    part(
        [0.0, 0.12, 0.0],
        [0.5, 0.4, 0.45],
        0.08,
        (2, 8),
        (0, 0),
        5,
        Look::Plating,
    ),
    part(
        [0.0, -0.42, 0.03],
        [0.4, 0.1, 0.38],
        0.05,
        (2, 5),
        (0, 10),
        2,
        Look::Grille,
    ),
    part(
        [-0.2, 0.2, 0.47],
        [0.12, 0.12, 0.12],
        0.1,
        (3, 1),
        (6, 10),
        1,
        Look::Lens,
    ),
    part(
        [0.2, 0.2, 0.47],
        [0.12, 0.12, 0.12],
        0.1,
        (3, 1),
        (9, 10),
        1,
        Look::Lens,
    ),
    part(
        [-0.55, 0.1, 0.0],
        [0.08, 0.18, 0.18],
        0.04,
        (2, 3),
        (12, 10),
        1,
        Look::Plating,
    ),
    part(
        [0.55, 0.1, 0.0],
        [0.08, 0.18, 0.18],
        0.04,
        (2, 3),
        (12, 12),
        1,
        Look::Plating,
    ),
    part(
        [0.0, 0.68, 0.0],
        [0.025, 0.18, 0.025],
        0.02,
        (2, 2),
        (6, 12),
        1,
        Look::Plating,
    ),
    part(
        [0.0, 0.9, 0.0],
        [0.07, 0.07, 0.07],
        0.07,
        (4, 0),
        (9, 12),
        1,
        Look::Lamp,
    ),
];

/// The six sides: outward axis, and the surface's u and v axes with `u x v = outward`, so a
/// grid walked u-then-v is counter-clockwise seen from outside.
const SIDES: [(Vec3, Vec3, Vec3); 6] = [
    (Vec3::Z, Vec3::X, Vec3::Y),
    (Vec3::X, Vec3::NEG_Z, Vec3::Y),
    (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    (Vec3::NEG_X, Vec3::Z, Vec3::Y),
    (Vec3::Y, Vec3::X, Vec3::NEG_Z),
    (Vec3::NEG_Y, Vec3::X, Vec3::Z),
];

/// Coordinates from `-h` to `h` along one side, dense on the two rounded edges.
fn axis_samples(h: f32, r: f32, arc_steps: usize, flat_steps: usize) -> Vec<f32> {
    let quarter = std::f32::consts::FRAC_PI_2;
    let arc = |j: usize| -(h - r) - r * (quarter * j as f32 / arc_steps as f32).cos();
    let mut s: Vec<f32> = (0..=arc_steps).map(arc).collect();
    s.extend((1..flat_steps).map(|i| -(h - r) + 2.0 * (h - r) * i as f32 / flat_steps as f32));
    // With no flat stretch the two arcs meet in one sample; do not repeat it.
    let skip = usize::from(flat_steps == 0);
    s.extend((0..=arc_steps).rev().skip(skip).map(|j| -arc(j)));
    s
}

impl Part {
    /// Atlas rectangle of one side as (origin, size) in uv units, inset half a pixel so that
    /// bilinear filtering does not bleed across cells.
    fn cell_rect(&self, side: usize) -> (Vec2, Vec2) {
        let unit = 1.0 / UNITS as f32;
        let inset = 0.5 / SIZE as f32;
        let col = (side % 3) as u32;
        let row = (side / 3) as u32;
        let origin = Vec2::new(
            (self.atlas.0 + col * self.cell) as f32 * unit,
            (self.atlas.1 + row * self.cell) as f32 * unit,
        );
        let size = Vec2::splat(self.cell as f32 * unit);
        (origin + Vec2::splat(inset), size - Vec2::splat(2.0 * inset))
    }

    fn add_to(&self, mesh: &mut ObjBuilder) {
        let inner = self.half - Vec3::splat(self.radius);
        for (side, &(out, u_axis, v_axis)) in SIDES.iter().enumerate() {
            let hu = u_axis.abs().dot(self.half);
            let hv = v_axis.abs().dot(self.half);
            let hn = out.abs().dot(self.half);
            let us = axis_samples(hu, self.radius, self.arc_steps, self.flat_steps);
            let vs = axis_samples(hv, self.radius, self.arc_steps, self.flat_steps);
            let (origin, size) = self.cell_rect(side);
            let first = mesh.positions.len() as u32;
            for &v in &vs {
                for &u in &us {
                    // Project the box surface point onto the rounded box around `inner`.
                    let q = out * hn + u_axis * u + v_axis * v;
                    let core = q.clamp(-inner, inner);
                    let normal = (q - core).normalize();
                    let position = self.center + core + normal * self.radius;
                    let t = Vec2::new((u + hu) / (2.0 * hu), (v + hv) / (2.0 * hv));
                    mesh.vertex(position, origin + t * size, normal);
                }
            }
            mesh.grid(first, us.len() as u32 - 1, vs.len() as u32 - 1);
        }
    }

    /// Which side's cell the atlas panel `(px, py)` (bottom-left origin) belongs to, if any.
    fn side_at(&self, px: u32, py: u32) -> Option<usize> {
        let (x0, y0) = self.atlas;
        if px < x0 || py < y0 || px >= x0 + 3 * self.cell || py >= y0 + 2 * self.cell {
            return None;
        }
        Some(((py - y0) / self.cell * 3 + (px - x0) / self.cell) as usize)
    }
}

/// The head as one OBJ mesh.
pub fn mesh() -> ObjBuilder {
    let mut mesh = ObjBuilder::default();
    for p in &PARTS {
        p.add_to(&mut mesh);
    }
    mesh
}

/// Per-pixel description of the maps, shared by all five so they line up.
struct Texel {
    /// Surface height in `[0, 1]`: panels, seam grooves, rivet domes.
    height: f32,
    /// Distance to the nearest seam in pixels.
    seam: f32,
    /// 1 on a rivet's dome.
    rivet: f32,
    look: Option<Look>,
    /// Whether this is the front side of its part (the jaw's grille is only in front).
    front: bool,
    panel_hash: f32,
}

fn texel(x: u32, y: u32) -> Texel {
    let panel = SIZE / UNITS;
    let (fx, fy) = ((x % panel) as f32 + 0.5, (y % panel) as f32 + 0.5);
    let p = panel as f32;
    let seam = fx.min(p - fx).min(fy).min(p - fy);
    // Atlas panels are counted from the bottom because uvs are (v up).
    let (px, py) = (x / panel, UNITS - 1 - y / panel);
    let found = PARTS
        .iter()
        .find_map(|part| part.side_at(px, py).map(|side| (part.look, side)));
    let rivet = [
        (6.0, 6.0),
        (p - 6.0, 6.0),
        (6.0, p - 6.0),
        (p - 6.0, p - 6.0),
    ]
    .iter()
    .map(|&(rx, ry)| {
        let d = ((fx - rx).powi(2) + (fy - ry).powi(2)).sqrt();
        (1.0 - (d / 2.8).powi(2)).max(0.0).sqrt()
    })
    .fold(0.0, f32::max);
    let rivet = if matches!(found, Some((Look::Plating, _))) {
        rivet
    } else {
        0.0
    };
    let groove = smoothstep(0.0, 3.0, seam);
    Texel {
        height: 0.25 + 0.5 * groove + 0.25 * rivet,
        seam,
        rivet,
        look: found.map(|(look, _)| look),
        front: found.is_some_and(|(_, side)| side == 0),
        panel_hash: hash01(px, py, 7),
    }
}

fn diffuse(t: &Texel, y: u32) -> [f32; 3] {
    // The material's Kd, so the textured head looks like the untextured one of lab 8.
    let body = [0.5882, 0.4039, 0.1451];
    let seam_dark = 0.45 + 0.55 * smoothstep(0.0, 2.5, t.seam);
    let base = match t.look {
        None => return [0.2, 0.2, 0.2],
        Some(Look::Plating) => scale(body, 0.85 + 0.3 * t.panel_hash),
        Some(Look::Lens) => [0.25, 0.85, 0.95],
        Some(Look::Lamp) => [0.95, 0.15, 0.1],
        Some(Look::Grille) if t.front && y % 8 < 3 => [0.08, 0.06, 0.04],
        Some(Look::Grille) => scale(body, 0.8),
    };
    let metal = [0.75, 0.75, 0.72];
    scale(mix(base, metal, t.rivet * 0.8), seam_dark)
}

fn maps() -> [(&'static str, Canvas); 5] {
    let texels: Vec<Texel> = (0..SIZE * SIZE)
        .map(|i| texel(i % SIZE, i / SIZE))
        .collect();
    let at = |x: u32, y: u32| &texels[(y * SIZE + x) as usize];
    let height = Canvas::from_fn(SIZE, SIZE, |x, y| {
        let t = at(x, y);
        let slot = t.look == Some(Look::Grille) && t.front && y % 8 < 3;
        [if slot { 0.1 } else { t.height }]
    });
    let normal = height.normal_map(6.0);
    let diffuse = Canvas::from_fn(SIZE, SIZE, |x, y| diffuse(at(x, y), y));
    let ao = Canvas::from_fn(SIZE, SIZE, |x, y| {
        let t = at(x, y);
        let ring = t.rivet > 0.0 && t.rivet < 0.5;
        [(0.5 + 0.5 * smoothstep(0.0, 6.0, t.seam)) * if ring { 0.85 } else { 1.0 }]
    });
    let gloss = Canvas::from_fn(SIZE, SIZE, |x, y| {
        let t = at(x, y);
        let panel = match t.look {
            Some(Look::Lens) | Some(Look::Lamp) => 0.95,
            _ => 0.25 + 0.6 * hash01(x / (SIZE / UNITS), y / (SIZE / UNITS), 11),
        };
        let g = panel * smoothstep(0.0, 2.0, t.seam);
        [g + (0.9 - g) * t.rivet]
    });
    [
        ("_Diffuse.png", diffuse),
        ("_Normal.png", normal),
        ("_Ao.png", ao),
        ("_Glossiness.png", gloss),
        ("_Height.png", height),
    ]
}

/// MTL keywords of the extra maps; each arrives in assimp 5.2 as a distinct texture type:
/// `map_Kd` -> diffuse, `map_Ka` -> ambient (used for AO), `norm` -> normals,
/// `map_Ns` -> shininess (glossiness), `map_bump` -> height.
const MAPS: [(&str, &str); 5] = [
    ("map_Kd", "textures\\\\_Diffuse.png"),
    ("map_Ka", "textures\\\\_Ao.png"),
    ("norm", "textures\\\\_Normal.png"),
    ("map_Ns", "textures\\\\_Glossiness.png"),
    ("map_bump", "textures\\\\_Height.png"),
];

/// Writes `glava.obj`, `glava.mtl` and `textures/*.png` into `dir`.
pub fn write_all(dir: &Path) -> anyhow::Result<()> {
    let mtl = Mtl {
        name: "Body",
        ns: 10.000002,
        ka: Vec3::splat(0.1),
        kd: Vec3::new(0.5882, 0.4039, 0.1451),
        ks: Vec3::splat(0.2),
        maps: &MAPS,
    };
    write(&dir.join("glava.mtl"), mtl.to_text().as_bytes())?;
    let header = "glava.obj: procedural robot head generated by `cargo xtask gen-resources`\n\
                  quads in v/vt/vn, counter-clockwise seen from outside";
    let obj = mesh().to_obj(header, "glava.mtl", "Body", "glava");
    write(&dir.join("glava.obj"), obj.as_bytes())?;
    for (name, canvas) in maps() {
        write(&dir.join("textures").join(name), &canvas.to_png()?)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_is_outward_quads_of_moderate_size() {
        let mesh = mesh();
        super::super::obj::check::assert_outward("glava", &mesh);
        assert!(mesh.faces.iter().all(|f| f.len() == 4));
        assert!(
            (1000..6000).contains(&mesh.positions.len()),
            "{}",
            mesh.positions.len()
        );
        assert!(mesh
            .uvs
            .iter()
            .all(|t| (0.0..=1.0).contains(&t.x) && (0.0..=1.0).contains(&t.y)));
    }

    #[test]
    fn eyes_stick_out_of_the_face() {
        let mesh = mesh();
        let face_front = PARTS[0].center.z + PARTS[0].half.z;
        let max_z = mesh.positions.iter().map(|p| p.z).fold(f32::MIN, f32::max);
        assert!(max_z > face_front + 0.1, "{max_z}");
    }

    #[test]
    fn samples_are_symmetric_and_increasing() {
        for (h, r, a, f) in [(0.5, 0.08, 2, 8), (0.07, 0.07, 4, 0)] {
            let s = axis_samples(h, r, a, f);
            assert_eq!(s[0], -h);
            assert_eq!(*s.last().unwrap(), h);
            assert!(s.windows(2).all(|w| w[1] > w[0]), "{s:?}");
        }
    }

    #[test]
    fn atlas_cells_do_not_overlap() {
        let mut owner = vec![None; (UNITS * UNITS) as usize];
        for (i, p) in PARTS.iter().enumerate() {
            for py in 0..UNITS {
                for px in 0..UNITS {
                    if p.side_at(px, py).is_some() {
                        let slot = &mut owner[(py * UNITS + px) as usize];
                        assert_eq!(*slot, None, "parts {slot:?} and {i} share panel {px},{py}");
                        *slot = Some(i);
                    }
                }
            }
        }
    }
}
