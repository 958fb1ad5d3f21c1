//! The CPU side of the picture tests of labs 5 and 6: project a mesh's edges with the same
//! matrices the GPU used and ask whether the read-back wires lie on them.

use std::collections::BTreeSet;

use irg_core::glam::{Mat4, Vec2, Vec3};
use irg_core::glow::{self, HasContext};

use irg_core::scene::Transform;

use crate::scene::Lab5Scene;

/// The edges `(i, j)` with `i < j` of triangles given as index triples, each once.
pub fn unique_edges(triangles: impl IntoIterator<Item = [u32; 3]>) -> Vec<(u32, u32)> {
    let mut set = BTreeSet::new();
    for [a, b, c] in triangles {
        for (i, j) in [(a, b), (b, c), (c, a)] {
            set.insert((i.min(j), i.max(j)));
        }
    }
    set.into_iter().collect()
}

/// The triangles of an index list as triples.
pub fn triangles(indices: &[u32]) -> impl Iterator<Item = [u32; 3]> + '_ {
    indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]])
}

/// Where a point lands in the image (pixel centres at integer + 0.5 from the top-left corner,
/// as `glViewport` over the whole drawable places them); `None` behind the eye.
pub fn to_image(mvp: Mat4, p: Vec3, size: (u32, u32)) -> Option<Vec2> {
    to_viewport(mvp, p, [0, 0, size.0, size.1], size)
}

/// Where a point lands in an image of `size` drawn through the GL viewport `(x, y, w, h)`
/// (origin bottom-left, as `glViewport` takes it); `None` behind the eye.
pub fn to_viewport(mvp: Mat4, p: Vec3, viewport: [u32; 4], size: (u32, u32)) -> Option<Vec2> {
    let clip = mvp * p.extend(1.0);
    if clip.w <= 1e-6 {
        return None;
    }
    Some(ndc_to_viewport(
        clip.truncate().truncate() / clip.w,
        viewport,
        size,
    ))
}

/// A point of normalised device coordinates in an image of `size` (rows from the top) drawn
/// through the GL viewport `(x, y, w, h)`.
pub fn ndc_to_viewport(ndc: Vec2, [x, y, w, h]: [u32; 4], size: (u32, u32)) -> Vec2 {
    let top = size.1 as f32 - (y + h) as f32;
    Vec2::new(
        x as f32 + (ndc.x + 1.0) * 0.5 * w as f32,
        top + (1.0 - ndc.y) * 0.5 * h as f32,
    )
}

/// The edges projected into the image; edges with an end behind the eye are left out.
pub fn project_edges(
    positions: &[Vec3],
    edges: &[(u32, u32)],
    mvp: Mat4,
    viewport: [u32; 4],
    size: (u32, u32),
) -> Vec<[Vec2; 2]> {
    edges
        .iter()
        .filter_map(|&(i, j)| {
            Some([
                to_viewport(mvp, positions[i as usize], viewport, size)?,
                to_viewport(mvp, positions[j as usize], viewport, size)?,
            ])
        })
        .collect()
}

/// The part of segment `[a, b]` inside the axis-aligned rectangle `[min, max]` (what a viewport's
/// clipping leaves of it), by clipping the parameter range against each side.
pub fn clip_segment([a, b]: [Vec2; 2], min: Vec2, max: Vec2) -> Option<[Vec2; 2]> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (p, q) in [
        (-d.x, a.x - min.x),
        (d.x, max.x - a.x),
        (-d.y, a.y - min.y),
        (d.y, max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| [a + d * t0, a + d * t1])
}

/// Distance from `p` to the segment `[a, b]`.
pub fn segment_distance(p: Vec2, [a, b]: [Vec2; 2]) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + t * ab)
}

/// Distance from `p` to the nearest of `segments` (infinite when there are none).
pub fn distance_to_segments(p: Vec2, segments: &[[Vec2; 2]]) -> f32 {
    segments
        .iter()
        .map(|s| segment_distance(p, *s))
        .fold(f32::INFINITY, f32::min)
}

/// A read-back RGBA picture, rows from the top (`Picture::new(img.width(), img.height(),
/// img.as_raw())` of an `image::RgbaImage`), so this module needs no image crate.
#[derive(Debug, Clone, Copy)]
pub struct Picture<'a> {
    width: u32,
    height: u32,
    rgba: &'a [u8],
}

impl<'a> Picture<'a> {
    /// Wraps `width * height * 4` bytes.
    ///
    /// # Panics
    /// When the buffer has another length (a test bug).
    pub fn new(width: u32, height: u32, rgba: &'a [u8]) -> Self {
        assert_eq!(rgba.len(), (width * height * 4) as usize, "picture size");
        Picture {
            width,
            height,
            rgba,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The colour at (x, y), origin top-left.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }
}

/// Whether the pixel differs from the background by more than a little in some channel.
pub fn is_wire(image: &Picture, x: u32, y: u32, background: [u8; 4]) -> bool {
    let p = image.pixel(x, y);
    p[..3]
        .iter()
        .zip(&background[..3])
        .any(|(a, b)| a.abs_diff(*b) > 24)
}

/// The table of chapter 5.2.3: each movement key and the direction it moves the steered object in
/// its own (local) frame: right, up and back are local +x, +y, +z (`e` down, `q` up).
pub const MANUAL_KEY_AXES: [(char, Vec3); 6] = [
    ('w', Vec3::new(0.0, 0.0, -1.0)),
    ('s', Vec3::new(0.0, 0.0, 1.0)),
    ('a', Vec3::new(-1.0, 0.0, 0.0)),
    ('d', Vec3::new(1.0, 0.0, 0.0)),
    ('e', Vec3::new(0.0, -1.0, 0.0)),
    ('q', Vec3::new(0.0, 1.0, 0.0)),
];

/// A world-space motion in the local frame of `frame` (right, up, back), to compare with
/// [`MANUAL_KEY_AXES`].
pub fn in_local_frame(frame: &Transform, motion: Vec3) -> Vec3 {
    Vec3::new(
        motion.dot(frame.right()),
        motion.dot(frame.up()),
        motion.dot(-frame.forward()),
    )
}

/// The manual's first table of lab 5.2.2: where lookAt((3,4,1), 0, y) takes each corner of the
/// normalised cube (view space, printed to 3 decimals).
pub const MANUAL_VIEW_TABLE: [([f32; 3], [f32; 3]); 8] = [
    ([-1.0, -1.0, -1.0], [0.632, 0.372, -6.668]),
    ([-1.0, -1.0, 1.0], [-1.265, -0.124, -6.276]),
    ([1.0, -1.0, -1.0], [1.265, -1.116, -5.491]),
    ([1.0, -1.0, 1.0], [-0.632, -1.612, -5.099]),
    ([1.0, 1.0, -1.0], [1.265, 0.124, -3.922]),
    ([1.0, 1.0, 1.0], [-0.632, -0.372, -3.530]),
    ([-1.0, 1.0, -1.0], [0.632, 1.612, -5.099]),
    ([-1.0, 1.0, 1.0], [-1.265, 1.116, -4.707]),
];

/// The manual's second table of lab 5.2.2: where frustum(-0.5, 0.5, -0.5, 0.5, 1, 100) ·
/// lookAt((3,4,1), 0, y) puts each corner of the normalised cube after the division by w (NDC,
/// printed to 3 decimals). Its z column is what an infinitely far far plane gives (vjezba5b's
/// `frustum` says why); x and y are exact.
pub const MANUAL_PROJECTION_TABLE: [([f32; 3], [f32; 3]); 8] = [
    ([-1.0, -1.0, -1.0], [0.190, 0.112, 0.700]),
    ([-1.0, -1.0, 1.0], [-0.403, -0.040, 0.681]),
    ([1.0, -1.0, -1.0], [0.461, -0.407, 0.636]),
    ([1.0, -1.0, 1.0], [-0.248, -0.632, 0.608]),
    ([1.0, 1.0, -1.0], [0.645, 0.063, 0.490]),
    ([1.0, 1.0, 1.0], [-0.358, -0.211, 0.433]),
    ([-1.0, 1.0, -1.0], [0.248, 0.632, 0.608]),
    ([-1.0, 1.0, 1.0], [-0.537, 0.474, 0.575]),
];

/// The tables are printed to 3 decimals: half a unit in the last place, plus f32 rounding.
pub const TABLE_TOLERANCE: f32 = 0.0006;

/// Checks a picture of figure 5.2c drawn into the centred square of a 900x600 window (lab 5's
/// key R): a wire within a pixel of each corner of the manual's second table (its x and y),
/// mapped through that square by hand (x from 150 over 600 pixels, y from the top over 600), and
/// nothing drawn outside it.
pub fn check_manual_square(image: &Picture, background: [u8; 4]) -> Result<(), String> {
    if (image.width(), image.height()) != (900, 600) {
        return Err(format!("{}x{}, not 900x600", image.width(), image.height()));
    }
    for (_, [x, y, _]) in MANUAL_PROJECTION_TABLE {
        let p = Vec2::new(150.0 + (x + 1.0) * 300.0, (1.0 - y) * 300.0);
        if !wire_near(image, p, 1, background) {
            return Err(format!(
                "no cube corner drawn at the manual's ({x}, {y}) = pixel {p}"
            ));
        }
    }
    for y in 0..600 {
        if let Some(x) = (0..150)
            .chain(750..900)
            .find(|&x| is_wire(image, x, y, background))
        {
            return Err(format!("drawn outside the square at ({x}, {y})"));
        }
    }
    Ok(())
}

/// Centres of every wire pixel of the image.
pub fn wire_pixels(image: &Picture, background: [u8; 4]) -> Vec<Vec2> {
    let mut out = Vec::new();
    for y in 0..image.height() {
        for x in 0..image.width() {
            if is_wire(image, x, y, background) {
                out.push(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            }
        }
    }
    out
}

/// Whether a wire pixel lies within `radius` pixels (Chebyshev) of `p`.
pub fn wire_near(image: &Picture, p: Vec2, radius: i32, background: [u8; 4]) -> bool {
    let (cx, cy) = (p.x.floor() as i32, p.y.floor() as i32);
    (-radius..=radius).any(|dy| {
        (-radius..=radius).any(|dx| {
            let (x, y) = (cx + dx, cy + dy);
            x >= 0
                && y >= 0
                && (x as u32) < image.width()
                && (y as u32) < image.height()
                && is_wire(image, x as u32, y as u32, background)
        })
    })
}

/// The fraction of sample points along the inner 80 % of a segment (inside the image) that have a
/// wire pixel within one pixel: 1.0 for a drawn edge, near 0 for one that is missing.
pub fn coverage(image: &Picture, segment: [Vec2; 2], background: [u8; 4]) -> f32 {
    let [a, b] = segment;
    let inside = |p: Vec2| {
        p.x >= 1.0
            && p.y >= 1.0
            && p.x < image.width() as f32 - 1.0
            && p.y < image.height() as f32 - 1.0
    };
    let samples: Vec<Vec2> = (0..=32)
        .map(|k| a.lerp(b, 0.1 + 0.8 * k as f32 / 32.0))
        .filter(|p| inside(*p))
        .collect();
    if samples.is_empty() {
        return 1.0;
    }
    samples
        .iter()
        .filter(|p| wire_near(image, **p, 1, background))
        .count() as f32
        / samples.len() as f32
}

/// The projected triangle edges of every visible object of `scene`, drawn with `view` and
/// `projection` into a drawable of `size`, through the scene's viewport.
pub fn scene_segments(
    scene: &Lab5Scene,
    view: Mat4,
    projection: Mat4,
    size: (u32, u32),
) -> Vec<[Vec2; 2]> {
    let mesh = scene.mesh();
    let edges = unique_edges(triangles(mesh.indices()));
    let viewport = scene.viewport(size);
    let (min, max) = (
        ndc_to_viewport(Vec2::new(-1.0, 1.0), viewport, size),
        ndc_to_viewport(Vec2::new(1.0, -1.0), viewport, size),
    );
    (0..scene.renderer.objects.len())
        .filter(|&i| scene.renderer.objects[i].visible)
        .flat_map(|i| {
            project_edges(
                mesh.positions(),
                &edges,
                projection * view * scene.model_matrix(i),
                viewport,
                size,
            )
        })
        .filter_map(|segment| clip_segment(segment, min, max))
        .collect()
}

/// Checks a wireframe picture against the projected `segments`: every wire pixel lies within
/// `tolerance` pixels of a segment (nothing is drawn where no edge projects) and every segment is
/// drawn along at least 90 % of its inner part. `Err` names the first offence.
pub fn compare_wires(
    image: &Picture,
    segments: &[[Vec2; 2]],
    background: [u8; 4],
    tolerance: f32,
) -> Result<(), String> {
    let wires = wire_pixels(image, background);
    if wires.is_empty() {
        return Err("nothing is drawn".into());
    }
    if let Some(p) = wires
        .iter()
        .find(|p| distance_to_segments(**p, segments) > tolerance)
    {
        return Err(format!(
            "wire pixel at {p} is {:.1} px from every projected edge",
            distance_to_segments(*p, segments)
        ));
    }
    for s in segments {
        let c = coverage(image, *s, background);
        if c < 0.9 {
            return Err(format!(
                "edge {} -> {} is drawn along only {:.0} % of it",
                s[0],
                s[1],
                c * 100.0
            ));
        }
    }
    Ok(())
}

/// The names of the program's active `mat4` uniforms, as GL reports them (`glGetActiveUniform`),
/// sorted: what a test of lab 5.2's step 6 ("each matrix as its own uniform") looks at.
pub fn mat4_uniforms(gl: &glow::Context, program: glow::Program) -> Vec<String> {
    // SAFETY: queries of a linked program on the current context.
    let mut names: Vec<String> = unsafe {
        (0..gl.get_active_uniforms(program))
            .filter_map(|i| gl.get_active_uniform(program, i))
            .filter(|u| u.utype == glow::FLOAT_MAT4)
            .map(|u| u.name)
            .collect()
    };
    names.sort();
    names
}

/// The value GL holds in the program's `mat4` uniform `name` (`glGetUniformfv`), `None` when the
/// program has no such active uniform.
pub fn uniform_mat4(gl: &glow::Context, program: glow::Program, name: &str) -> Option<Mat4> {
    let mut cols = [0.0f32; 16];
    // SAFETY: reads 16 floats of an active mat4 uniform of a linked program.
    unsafe {
        let location = gl.get_uniform_location(program, name)?;
        gl.get_uniform_f32(program, &location, &mut cols);
    }
    Some(Mat4::from_cols_array(&cols))
}
