//! primjer-opengl on an offscreen context: what each panel must show.

use irg_core::testing::{self, assert_golden, near, rgb8, Tolerance};
use primjer_opengl::{grid_layout, square_tiling, PrimjerOpenGl, CLEAR, PANEL1_COLOR};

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

#[test]
fn key_t_tiles_with_square_viewports() {
    let Some(mut run) = testing::run::<PrimjerOpenGl>(Some((1200, 300)), "key t") else {
        return;
    };
    assert!(run.exercise().tiled);
    let tiles = square_tiling(5, 1200, 300);
    assert!(tiles.iter().all(|t| t.width == t.height && t.width == 240));
    // Panel 1 of the tiling: its centre has the uniform colour.
    let (x, y) = tiles[0].centre_in_image(300);
    assert!(near(run.pixel(x, y), rgb8(PANEL1_COLOR), 1));
    // Resizing keeps the tiling square and follows the window.
    run.script("resize 300 900");
    let tiles = square_tiling(5, 300, 900);
    let (x, y) = tiles[0].centre_in_image(900);
    assert_eq!(run.image.dimensions(), (300, 900));
    assert!(near(run.pixel(x, y), rgb8(PANEL1_COLOR), 1));
    run.script("key t");
    assert!(!run.exercise().tiled);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn golden_image() {
    let Some(run) = testing::run::<PrimjerOpenGl>(Some(SIZE), "") else {
        return;
    };
    assert_golden("primjer-opengl", &run.image, Tolerance::default());
    drop(run);
    // At 900x600 the square tiling of five panels is the 2 x 3 grid itself, so key T is pictured
    // at 1200x300, where the tiling is one row of five and the grid is not.
    let wide = (1200, 300);
    let Some(mut run) = testing::run::<PrimjerOpenGl>(Some(wide), "") else {
        return;
    };
    let grid = run.image.clone();
    run.script("key t");
    assert!(
        testing::compare(&grid, &run.image, Tolerance::default()).is_err(),
        "the tiling must differ from the grid at {wide:?}"
    );
    assert_golden("primjer-opengl-tiled", &run.image, Tolerance::default());
}

/// `cargo xtask bench` (or `cargo test --release -p primjer-opengl -- --ignored frame_time`).
#[test]
#[ignore = "benchmark"]
fn frame_time() {
    testing::report_frame_time::<PrimjerOpenGl>(SIZE, "", 200);
}
