//! primjer-opengl on an offscreen context: what each panel must show.

use irg_core::testing::{self, assert_golden, near, rgb8, Tolerance};
use primjer_opengl::{grid_layout, tiling, PrimjerOpenGl, CLEAR, PANEL1_COLOR};

const SIZE: (u32, u32) = (900, 600);

#[test]
fn panels_show_what_the_template_draws() {
    let Some(run) = testing::run::<PrimjerOpenGl>(Some(SIZE), "") else {
        return;
    };
    let grid = grid_layout(SIZE.0, SIZE.1);
    let h = SIZE.1;

    // Panel 1: the uniform colour at the triangle's centre.
    let (x, y) = grid[0].centre_in_image(h);
    assert!(
        near(run.pixel(x, y), rgb8(PANEL1_COLOR), 1),
        "{:?}",
        run.pixel(x, y)
    );

    // Panel 2: red, green and blue near the three corners.
    let v = grid[1];
    let at = |fx: f32, fy: f32| {
        let px = (v.x as f32 + fx * v.width as f32) as u32;
        let py = h - 1 - (v.y as f32 + fy * v.height as f32) as u32;
        run.pixel(px, py)
    };
    let (bl, br, top) = (at(0.03, 0.01), at(0.97, 0.01), at(0.5, 0.97));
    assert!(
        bl[0] > 200 && bl[1] < 40 && bl[2] < 40,
        "bottom-left {bl:?}"
    );
    assert!(
        br[1] > 200 && br[0] < 40 && br[2] < 40,
        "bottom-right {br:?}"
    );
    assert!(top[2] > 200 && top[0] < 40 && top[1] < 40, "top {top:?}");

    // The empty sixth cell is the clear colour everywhere.
    let empty = irg_core::gl::Viewport {
        x: 600,
        y: 0,
        width: 300,
        height: 300,
    };
    let clear = rgb8(CLEAR);
    for py in 0..h {
        for px in 0..SIZE.0 {
            if empty.contains_image_pixel(px, py, h) {
                assert!(
                    near(run.pixel(px, py), clear, 1),
                    "({px},{py}) {:?}",
                    run.pixel(px, py)
                );
            }
        }
    }
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn uniform_loop_and_instancing_draw_the_same_picture() {
    let Some(run) = testing::run::<PrimjerOpenGl>(Some(SIZE), "") else {
        return;
    };
    let grid = grid_layout(SIZE.0, SIZE.1);
    let crop = |v: irg_core::gl::Viewport| {
        let top = SIZE.1 as i32 - v.y - v.height;
        image::imageops::crop_imm(
            &run.image,
            v.x as u32,
            top as u32,
            v.width as u32,
            v.height as u32,
        )
        .to_image()
    };
    let (a, b) = (crop(grid[3]), crop(grid[4]));
    let clear = rgb8(CLEAR);
    assert!(a.pixels().any(|p| p.0 != clear), "panel 4a is empty");
    // The same fragments are covered, exactly. Colours may differ by a rounding step: the two
    // viewports sit at different window positions, and the rasteriser's float interpolation is
    // not translation invariant to the last bit.
    for (i, (p, q)) in a.pixels().zip(b.pixels()).enumerate() {
        let (x, y) = (i as u32 % a.width(), i as u32 / a.width());
        assert_eq!(
            p.0 == clear,
            q.0 == clear,
            "coverage differs at ({x},{y}): {:?} vs {:?}",
            p.0,
            q.0
        );
        assert!(
            near(p.0, q.0, 2),
            "colour differs at ({x},{y}): {:?} vs {:?}",
            p.0,
            q.0
        );
    }
    assert_eq!(run.gl_errors(), 0);
}

/// Key T in the program's own 900 x 600 window: the template's 2 x 3 grid leaves its bottom-right
/// cell empty (image x 600..900, y 300..600); the tiling fills it, with panel 4b's right half.
#[test]
fn key_t_tiles_the_default_window_with_no_empty_place() {
    let Some(mut run) = testing::run::<PrimjerOpenGl>(Some(SIZE), "") else {
        return;
    };
    let clear = rgb8(CLEAR);
    let old_empty_cell = |run: &testing::TestRun<PrimjerOpenGl>| {
        (600..900)
            .flat_map(|x| (300..600).map(move |y| (x, y)))
            .filter(|&(x, y)| !near(run.pixel(x, y), clear, 1))
            .count()
    };
    assert_eq!(old_empty_cell(&run), 0, "the grid's sixth cell is empty");
    run.script("key t");
    assert!(run.exercise().tiled);
    assert!(
        old_empty_cell(&run) > 5000,
        "the tiling leaves the grid's empty cell empty"
    );
    // Resizing follows the window: a tall one gets the columns.
    run.script("resize 600 900");
    assert_eq!(run.image.dimensions(), (600, 900));
    let first = tiling(5, 600, 900)[0];
    assert_eq!((first.width, first.height), (240, 300));
    let (x, y) = first.centre_in_image(900);
    assert!(near(run.pixel(x, y), rgb8(PANEL1_COLOR), 1));
    run.script("key t");
    assert!(!run.exercise().tiled);
    assert_eq!(run.gl_errors(), 0);
}

/// A triangle of panel NDC positions with their colours.
type Triangle = [([f32; 2], [f32; 3]); 3];

/// The colour GL interpolates at `p` inside `tri`: the barycentric mix of the vertex colours.
fn interpolate(tri: Triangle, p: [f32; 2]) -> [f32; 3] {
    let [(a, ca), (b, cb), (c, cc)] = tri;
    let cross = |o: [f32; 2], u: [f32; 2], v: [f32; 2]| {
        (u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0])
    };
    let area = cross(a, b, c);
    let (wa, wb) = (cross(p, b, c) / area, cross(a, p, c) / area);
    let wc = 1.0 - wa - wb;
    [0, 1, 2].map(|k| wa * ca[k] + wb * cb[k] + wc * cc[k])
}

/// Key T at 900 x 600, the tiles worked out here: the template's three panels in a top row of
/// 300 x 240 viewports (image y 0..240), 4a and 4b below in 450 x 360 ones (y 240..600), every one
/// 5:4, together the whole window. Each tile shows its panel stretched to its viewport, checked at
/// pixels against the vertex colours interpolated there: 1 the uniform colour, 2 red, green and
/// blue near its corners, 3 its four triangles at their centroids, 4a the same in each of sixteen
/// quarter-size copies of panel 3; 4b shows what 4a shows.
#[test]
fn key_t_tiles_show_the_panels() {
    let (w, h) = SIZE;
    let Some(run) = testing::run::<PrimjerOpenGl>(Some((w, h)), "key t") else {
        return;
    };
    // (left, top, width, height) of each tile in the image (origin top-left).
    let tiles: [(u32, u32, u32, u32); 5] = [
        (0, 0, 300, 240),
        (300, 0, 300, 240),
        (600, 0, 300, 240),
        (0, 240, 450, 360),
        (450, 240, 450, 360),
    ];
    let area: u32 = tiles.iter().map(|t| t.2 * t.3).sum();
    assert_eq!(area, w * h, "the tiles cover the window");
    for (t, v) in tiles.iter().zip(tiling(5, w, h)) {
        assert_eq!(
            *t,
            (
                v.x as u32,
                h - (v.y + v.height) as u32,
                v.width as u32,
                v.height as u32
            )
        );
    }
    let clear = rgb8(CLEAR);
    // The pixel of tile `i` nearest to a point of its panel given in NDC, and the NDC of that
    // pixel's centre.
    let at = |i: usize, nx: f32, ny: f32| {
        let (left, top, tw, th) = tiles[i];
        let (left, top, tw, th) = (left as f32, top as f32, tw as f32, th as f32);
        let x = (left + (nx + 1.0) / 2.0 * tw - 0.5).round();
        let y = (top + (1.0 - ny) / 2.0 * th - 0.5).round();
        let centre = [
            (x + 0.5 - left) / tw * 2.0 - 1.0,
            1.0 - (y + 0.5 - top) / th * 2.0,
        ];
        (run.pixel(x as u32, y as u32), centre)
    };
    // Tile `i` near `p` (in the panel's NDC, scaled by `scale` about `offset`) shows triangle
    // `tri` there, its vertex colours interpolated to the pixel's centre.
    let expect =
        |i: usize, tri: Triangle, p: [f32; 2], offset: [f32; 2], scale: f32, what: &str| {
            let (got, centre) = at(i, offset[0] + scale * p[0], offset[1] + scale * p[1]);
            let local = [0, 1].map(|k| (centre[k] - offset[k]) / scale);
            let want = interpolate(tri, local);
            assert!(
                near(got, rgb8(want), 2),
                "tile {i} {what} at {local:?}: {got:?}, expected {want:?}"
            );
        };
    let centroid = |tri: Triangle| [0, 1].map(|k| (tri[0].0[k] + tri[1].0[k] + tri[2].0[k]) / 3.0);
    let (red, green, blue) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let (cyan, magenta, yellow) = ([0.0, 1.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 0.0]);
    let (a, b, c) = ([-1.0, -1.0], [1.0, -1.0], [0.0, 1.0]);
    let (d, e, f) = ([-0.4, -0.1], [0.4, -0.1], [0.0, -0.9]);
    let panel1 = [a, b, c].map(|p| (p, PANEL1_COLOR));
    expect(0, panel1, centroid(panel1), [0.0; 2], 1.0, "panel 1");
    // Panel 2, near each corner: 6 % of the way from it to the centroid.
    let panel2 = [(a, red), (b, green), (c, blue)];
    let middle = centroid(panel2);
    for (corner, _) in panel2 {
        let p = [0, 1].map(|k| corner[k] + (middle[k] - corner[k]) * 0.06);
        expect(1, panel2, p, [0.0; 2], 1.0, "panel 2 corner");
    }
    // Panel 3's four triangles (indices 0 5 3, 3 5 4, 5 1 4, 3 4 2).
    let panel3: [Triangle; 4] = [
        [(a, red), (f, yellow), (d, cyan)],
        [(d, cyan), (f, yellow), (e, magenta)],
        [(f, yellow), (b, green), (e, magenta)],
        [(d, cyan), (e, magenta), (c, blue)],
    ];
    for tri in panel3 {
        expect(2, tri, centroid(tri), [0.0; 2], 1.0, "panel 3");
    }
    // Panel 4a: the copy in cell (j, i) is panel 3 scaled by 1/4 about (j + 0.25, i + 0.25).
    let steps = [-1.0f32, -0.5, 0.0, 0.5];
    for i in steps {
        for j in steps {
            for tri in panel3 {
                expect(
                    3,
                    tri,
                    centroid(tri),
                    [j + 0.25, i + 0.25],
                    0.25,
                    "panel 4a copy",
                );
            }
        }
    }
    // Panel 4b: what 4a shows, pixel for pixel (up to a rounding step of the colours).
    let (_, top, tw, th) = tiles[3];
    for y in top..top + th {
        for x in 0..tw {
            let (a, b) = (run.pixel(x, y), run.pixel(tiles[4].0 + x, y));
            assert_eq!(a == clear, b == clear, "coverage differs at ({x}, {y})");
            assert!(near(a, b, 2), "({x}, {y}): {a:?} vs {b:?}");
        }
    }
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn golden_image() {
    let Some(mut run) = testing::run::<PrimjerOpenGl>(Some(SIZE), "") else {
        return;
    };
    assert_golden("primjer-opengl", &run.image, Tolerance::default());
    run.script("key t");
    assert_golden("primjer-opengl-tiled", &run.image, Tolerance::default());
}

/// `cargo xtask bench` (or `cargo test --release -p primjer-opengl -- --ignored frame_time`).
#[test]
#[ignore = "benchmark"]
fn frame_time() {
    testing::report_frame_time::<PrimjerOpenGl>(SIZE, "", 200);
}
