//! vjezba9 on an offscreen context: the texture adds detail flat Phong lacks, each map changes the
//! picture, each key flips its map, side by side shows both as separate renders would, the arrows
//! turn the head, and a golden image.

use image::RgbaImage;
use irg_core::testing::{self, assert_golden, rgb8, Tolerance};
use vjezba9::{Maps, Vjezba9, CLEAR};

const SIZE: (u32, u32) = (420, 280);

fn luminance(p: &image::Rgba<u8>) -> f64 {
    p.0[..3].iter().map(|&v| v as f64).sum::<f64>() / 3.0
}

/// The fraction of horizontal neighbours, both on the head (not background), whose brightness
/// differs by more than 6 levels: texture detail (seams, rivets) is such a step, smooth Phong
/// shading changes by a level or two per pixel except at the few silhouette edges.
fn detail(image: &RgbaImage) -> f64 {
    detail_on(image, CLEAR)
}

/// [`detail`] for an image whose background is `clear`.
fn detail_on(image: &RgbaImage, clear: [f32; 3]) -> f64 {
    let clear = rgb8(clear);
    let (mut sum, mut n) = (0.0, 0u32);
    for y in 0..image.height() {
        for x in 0..image.width() - 1 {
            let (a, b) = (image.get_pixel(x, y), image.get_pixel(x + 1, y));
            if a.0 != clear && b.0 != clear {
                sum += ((luminance(a) - luminance(b)).abs() > 6.0) as u32 as f64;
                n += 1;
            }
        }
    }
    assert!(n > 1000, "the head covers only {n} pixels");
    sum / n as f64
}

fn differing(a: &RgbaImage, b: &RgbaImage) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0.iter()).any(|(x, y)| x.abs_diff(*y) > 4))
        .count()
}

#[test]
fn the_texture_adds_detail_that_flat_phong_lacks() {
    let Some(mut run) = testing::run::<Vjezba9>(Some(SIZE), "") else {
        return;
    };
    assert!(run.exercise().available.diffuse, "glava.mtl names map_Kd");
    assert_eq!(run.exercise().maps, Maps::BASE);
    let textured = detail(&run.image);
    run.script("key t");
    assert_eq!(run.exercise().maps, Maps::NONE);
    let flat = detail(&run.image);
    assert!(
        textured > 2.0 * flat,
        "textured {textured:.3} vs flat {flat:.3}"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// The comparison, across binaries: vjezba9's textured head shows detail that lab 8's
/// Phong shading (vjezba8c, the same model without textures) does not.
#[test]
fn the_textured_head_shows_detail_vjezba8c_does_not() {
    let textured = {
        let Some(run) = testing::run::<Vjezba9>(Some(SIZE), "") else {
            return;
        };
        detail(&run.image)
    };
    let Some(run) = testing::run::<vjezba8c::Vjezba8c>(Some(SIZE), "") else {
        return;
    };
    let phong = detail_on(&run.image, vjezba8c::CLEAR);
    assert!(
        textured > 2.0 * phong,
        "vjezba9 {textured:.3} vs vjezba8c {phong:.3}"
    );
}

#[test]
fn every_map_changes_the_picture() {
    let Some(mut run) = testing::run::<Vjezba9>(Some(SIZE), "") else {
        return;
    };
    for key in ["1", "2", "3", "4"] {
        let before = run.image.clone();
        run.script(&format!("key {key}"));
        let changed = differing(&before, &run.image);
        assert!(changed > 50, "key {key} changed only {changed} pixels");
    }
    assert_eq!(run.exercise().maps, Maps::ALL);
    // Normal mapping adds detail on top of the texture.
    let all = detail(&run.image);
    run.script("key 3");
    assert!(all > detail(&run.image), "the normal map must add relief");
    assert_eq!(run.gl_errors(), 0);
}

/// Key V, pixel by pixel: the left half of an 840x280 frame is a 420x280 render with no maps
/// (Kd only), the right half one with the maps in use (here all of them).
#[test]
fn side_by_side_halves_equal_separate_renders_without_and_with_the_maps() {
    let alone = |maps: Maps| {
        let mut run = testing::run::<Vjezba9>(Some(SIZE), "")?;
        run.exercise_mut().maps = maps;
        run.script("");
        assert_eq!(run.gl_errors(), 0);
        Some(run.image.clone())
    };
    let Some(unmapped) = alone(Maps::NONE) else {
        return;
    };
    let mapped = alone(Maps::ALL).unwrap();
    let mut run = testing::run::<Vjezba9>(Some((840, 280)), "key 1; key 2; key 3; key 4").unwrap();
    assert!(!run.exercise().side_by_side);
    run.script("key v");
    assert!(run.exercise().side_by_side);
    assert_eq!(run.exercise().maps, Maps::ALL);
    // The golden comparison, not exact equality: the right half's viewport starts at x = 420,
    // and a rasteriser may round a silhouette pixel there otherwise than at x = 0.
    for (name, x0, reference) in [("left", 0, &unmapped), ("right", 420, &mapped)] {
        let half = image::imageops::crop_imm(&run.image, x0, 0, 420, 280).to_image();
        if let Err(e) = testing::compare(reference, &half, testing::Tolerance::default()) {
            panic!("{name} half differs from its own render: {e}");
        }
    }
    assert!(
        differing(&unmapped, &mapped) > 1000,
        "the two halves must differ for the check to mean anything"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// Left/Right: held for 30 frames of 1/60 s, Right turns the head about +y by TURN_SPEED·0.5
/// and Left back; the picture is that of the head placed at the angle by hand, not the unturned
/// one.
#[test]
fn arrows_turn_the_head_about_y_at_turn_speed() {
    use irg_core::glam::Quat;
    let angle = vjezba9::TURN_SPEED * 30.0 / 60.0;
    let Some(mut by_hand) = testing::run::<Vjezba9>(Some(SIZE), "") else {
        return;
    };
    by_hand.exercise_mut().head.orientation = Quat::from_rotation_y(angle);
    by_hand.script("");
    let turned_by_hand = by_hand.image.clone();
    drop(by_hand);
    let mut run = testing::run::<Vjezba9>(Some(SIZE), "").unwrap();
    let unturned = run.image.clone();
    run.script("down right; frames 30; up right");
    let q = run.exercise().head.orientation;
    assert!(
        q.angle_between(Quat::from_rotation_y(angle)) < 1e-4,
        "Right: {q} instead of {angle} rad about +y"
    );
    // 30 small turns and one turn by the whole angle agree to 1e-4 rad, not to the bit: the
    // pictures are compared as goldens are.
    if let Err(e) = testing::compare(&turned_by_hand, &run.image, testing::Tolerance::default()) {
        panic!("the picture is not that of the turned head: {e}");
    }
    assert!(
        differing(&unturned, &run.image) > 1000,
        "turning the head must change the picture"
    );
    run.script("down left; frames 30; up left");
    let q = run.exercise().head.orientation;
    assert!(
        q.angle_between(Quat::IDENTITY) < 1e-4,
        "Left must turn back: {q}"
    );
    assert_eq!(run.gl_errors(), 0);
}

/// Each of T, 1, 2, 3, 4 flips exactly its field of the maps (and again back), V only the side by
/// side view.
#[test]
fn each_map_key_flips_exactly_its_field() {
    let Some(mut run) = testing::run::<Vjezba9>(Some(SIZE), "") else {
        return;
    };
    let base = Maps::BASE;
    let flipped: [(&str, Maps); 5] = [
        (
            "t",
            Maps {
                diffuse: false,
                ..base
            },
        ),
        ("1", Maps { ao: true, ..base }),
        (
            "2",
            Maps {
                gloss: true,
                ..base
            },
        ),
        (
            "3",
            Maps {
                normal: true,
                ..base
            },
        ),
        (
            "4",
            Maps {
                parallax: true,
                ..base
            },
        ),
    ];
    for (key, expected) in flipped {
        run.script(&format!("key {key}"));
        assert_eq!(run.exercise().maps, expected, "after key {key}");
        assert!(!run.exercise().side_by_side, "key {key}");
        run.script(&format!("key {key}"));
        assert_eq!(run.exercise().maps, base, "key {key} twice");
    }
    run.script("key v");
    assert!(run.exercise().side_by_side);
    assert_eq!(run.exercise().maps, base);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn side_by_side_shows_unmapped_left_and_mapped_right() {
    let Some(run) = testing::run::<Vjezba9>(Some((840, 280)), "key v") else {
        return;
    };
    assert!(run.exercise().side_by_side);
    let half = |x0: u32| image::imageops::crop_imm(&run.image, x0, 0, 420, 280).to_image();
    let (left, right) = (half(0), half(420));
    let (r, l) = (detail(&right), detail(&left));
    assert!(r > 2.0 * l, "mapped {r:.3} vs unmapped {l:.3}");
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn a_model_without_textures_renders_with_its_colour() {
    let path = irg_core::assets::workspace_root().join("resources/kocka.obj");
    let Some(run) =
        testing::run_with_model::<Vjezba9>(Some(SIZE), Some(path), "key 1; key 2; key 3; key 4")
    else {
        return;
    };
    assert!(!run.exercise().available.diffuse);
    let clear = rgb8(CLEAR);
    assert!(run.image.pixels().filter(|p| p.0 != clear).count() > 1000);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn golden_image() {
    let Some(run) = testing::run::<Vjezba9>(Some((600, 300)), "key 1; key 2; key 3; key 4; key v")
    else {
        return;
    };
    assert_golden("vjezba9", &run.image, Tolerance::default());
}

/// The course's own files: its `.mtl` names only `map_Kd` (Blender's export), the other maps lie
/// beside the diffuse texture under the course's names. Every key still switches its map, and the
/// head with all of them on, side by side, is the picture of the generated head, whose `.mtl`
/// names every map.
#[test]
fn the_course_layout_head_draws_as_the_generated_one() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let model = testing::write_course_head(dir.path());
    let script = "key 1; key 2; key 3; key 4; key v";
    let Some(course) = testing::run_with_model::<Vjezba9>(Some(SIZE), Some(model.clone()), script)
    else {
        return;
    };
    assert_eq!(course.exercise().maps, Maps::ALL);
    assert!(
        course.said(&format!("head: {}", model.display())),
        "{:#?}",
        course.console()
    );
    for name in ["_Ao.png", "_Glossiness.png", "_Normal.png", "_Height.png"] {
        assert!(
            course.said(name),
            "{name} taken by its name: {:#?}",
            course.console()
        );
    }
    let course_image = course.image.clone();
    drop(course);
    let Some(generated) = testing::run::<Vjezba9>(Some(SIZE), script) else {
        return;
    };
    assert!(
        !generated.said("the course's file name"),
        "the generated .mtl names every map"
    );
    if let Err(e) = testing::compare(&generated.image, &course_image, Tolerance::default()) {
        panic!("the course-layout head differs from the generated one: {e}");
    }
}
