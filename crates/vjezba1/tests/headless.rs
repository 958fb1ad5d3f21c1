//! vjezba1 on an offscreen context: the fragments on screen are the ones the lab's algorithms
//! light, clipping keeps them inside the green border, and the raster is uploaded only on change.

use std::collections::BTreeSet;

use irg_core::gl::fragment_centre_in_window;
use irg_core::glam::IVec2;
use irg_core::raster::{bresenham_float, length_color, ClipRect, Color, DEFAULT_FRAGMENT_PX};
use irg_core::testing::{self, assert_golden, TestRun, Tolerance};
use vjezba1::{LineAlgorithm, LinePlan, Vjezba1, BORDER_COLOR, LINE_COLOR, PENDING_COLOR};

const SIZE: (u32, u32) = (970, 970);
/// The raster of the default window: 97 x 97 fragments.
const RASTER: (i32, i32) = (97, 97);

type Fragments = BTreeSet<(i32, i32)>;
/// A segment as two fragment coordinates, as the tests click it.
type Clicks = ((i32, i32), (i32, i32));

/// `click X Y` at the centre of fragment `(x, y)` of a window `height` pixels high.
fn click_at(button: &str, (x, y): (i32, i32), height: u32) -> String {
    let (px, py) = fragment_centre_in_window(IVec2::new(x, y), height, DEFAULT_FRAGMENT_PX);
    format!("{button} {px} {py}; ")
}

fn segment_script(segments: &[Clicks]) -> String {
    segments
        .iter()
        .map(|&(a, b)| click_at("click", a, SIZE.1) + &click_at("click", b, SIZE.1))
        .collect()
}

/// The colour on screen at the centre of fragment `(x, y)`.
fn fragment(run: &TestRun<Vjezba1>, (x, y): (i32, i32)) -> Color {
    let (px, py) =
        fragment_centre_in_window(IVec2::new(x, y), run.image.height(), DEFAULT_FRAGMENT_PX);
    Color::from(run.pixel(px, py))
}

/// Every fragment of the raster whose on-screen colour is `c`.
fn fragments_of(run: &TestRun<Vjezba1>, c: Color, (w, h): (i32, i32)) -> Fragments {
    (0..w)
        .flat_map(|x| (0..h).map(move |y| (x, y)))
        .filter(|&p| fragment(run, p) == c)
        .collect()
}

fn bresenham(a: (i32, i32), b: (i32, i32), clip: Option<ClipRect>) -> Fragments {
    let mut s = Fragments::new();
    bresenham_float(IVec2::from(a), IVec2::from(b), clip, |x, y| {
        s.insert((x, y));
    });
    s
}

const SEGMENTS: [Clicks; 3] = [
    ((10, 10), (80, 56)),
    ((20, 76), (70, 26)),
    ((48, 2), (45, 95)),
];

fn expected_lines(clip: Option<ClipRect>) -> Fragments {
    SEGMENTS
        .iter()
        .flat_map(|&(a, b)| bresenham(a, b, clip))
        .collect()
}

#[test]
fn clicks_light_exactly_the_bresenham_fragments_in_blue() {
    let Some(run) = testing::run::<Vjezba1>(Some(SIZE), &segment_script(&SEGMENTS)) else {
        return;
    };
    let ex = run.exercise();
    assert_eq!((ex.raster.width(), ex.raster.height()), (97, 97));
    assert_eq!(ex.segments.len(), 3);
    assert_eq!(ex.segments[0], (IVec2::new(10, 10), IVec2::new(80, 56)));
    assert_eq!(ex.pending, None);
    assert_eq!(fragments_of(&run, LINE_COLOR, RASTER), expected_lines(None));
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn the_pending_start_point_is_shown() {
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), &click_at("click", (30, 40), SIZE.1))
    else {
        return;
    };
    assert_eq!(run.exercise().pending, Some(IVec2::new(30, 40)));
    assert_eq!(fragment(&run, (30, 40)), PENDING_COLOR);
    run.script(&click_at("click", (35, 40), SIZE.1));
    assert_eq!(run.exercise().pending, None);
    assert_eq!(
        fragments_of(&run, LINE_COLOR, RASTER),
        bresenham((30, 40), (35, 40), None)
    );
}

#[test]
fn clipping_draws_the_green_border_and_nothing_blue_outside() {
    let script = segment_script(&SEGMENTS) + &click_at("rclick", (1, 1), SIZE.1);
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), &script) else {
        return;
    };
    let region = ClipRect::centred_half(97, 97);
    assert_eq!(region, ClipRect::new(24, 24, 71, 71));
    assert!(run.exercise().odsijecanje);
    assert_eq!(run.exercise().clip_rect(), Some(region));
    let border: Fragments = (24..=71)
        .flat_map(|i| [(i, 24), (i, 71), (24, i), (71, i)])
        .collect();
    let lines = expected_lines(Some(region));
    // The border is drawn first; segments crossing it overdraw a few of its fragments.
    assert_eq!(fragments_of(&run, BORDER_COLOR, RASTER), &border - &lines);
    assert_eq!(fragments_of(&run, LINE_COLOR, RASTER), lines);
    assert!(lines.len() > 50 && lines.len() < expected_lines(None).len());

    // Cohen-Sutherland instead of discarding: still nothing outside the border.
    run.script("key c");
    assert!(run.exercise().cohen_sutherland);
    let blue = fragments_of(&run, LINE_COLOR, RASTER);
    assert!(
        !blue.is_empty() && blue.iter().all(|&(x, y)| region.contains(x, y)),
        "{blue:?}"
    );

    // A second right click switches clipping off: the whole segments are back.
    run.script(&click_at("rclick", (1, 1), SIZE.1));
    assert!(!run.exercise().odsijecanje);
    assert_eq!(fragments_of(&run, LINE_COLOR, RASTER), expected_lines(None));
    assert!(fragments_of(&run, BORDER_COLOR, RASTER).is_empty());
    assert_eq!(run.gl_errors(), 0);
}

/// Liang-Barsky clipping (another algorithm than the program's Cohen-Sutherland) of a segment
/// against the rectangle of fragment centres, endpoints rounded to fragments.
fn liang_barsky(a: (i32, i32), b: (i32, i32), r: ClipRect) -> Option<((i32, i32), (i32, i32))> {
    let (x0, y0) = (f64::from(a.0), f64::from(a.1));
    let (dx, dy) = (f64::from(b.0) - x0, f64::from(b.1) - y0);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, x0 - f64::from(r.xmin)),
        (dx, f64::from(r.xmax) - x0),
        (-dy, y0 - f64::from(r.ymin)),
        (dy, f64::from(r.ymax) - y0),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    let at = |t: f64| ((x0 + t * dx).round() as i32, (y0 + t * dy).round() as i32);
    (t0 <= t1).then(|| (at(t0), at(t1)))
}

/// From the centre into each of the eight regions around the sub-region (every side and
/// corner), across it side to side and corner to corner, and one segment in a corner region
/// that misses it.
const CLIP_CASES: [Clicks; 13] = [
    ((48, 48), (5, 50)),
    ((48, 48), (92, 45)),
    ((48, 48), (50, 3)),
    ((48, 48), (44, 93)),
    ((48, 48), (3, 3)),
    ((48, 48), (94, 6)),
    ((48, 48), (2, 90)),
    ((48, 48), (95, 94)),
    ((5, 30), (90, 61)),
    ((30, 2), (61, 95)),
    ((90, 10), (8, 85)),
    ((10, 12), (85, 88)),
    ((2, 80), (20, 95)),
];

/// Key C: with `odsijecanje` on, each segment's endpoints are clipped to the sub-region before
/// the line is drawn (they match an independent Liang-Barsky clipping), nothing is left to
/// discard, and the blue fragments are exactly the lines between the clipped endpoints. Without
/// C, the clicked endpoints go to the line algorithm with the region to discard against.
#[test]
fn key_c_clips_the_endpoints_with_cohen_sutherland() {
    let script = segment_script(&CLIP_CASES) + &click_at("rclick", (1, 1), SIZE.1);
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), &script) else {
        return;
    };
    let region = ClipRect::new(24, 24, 71, 71);
    let plan = |run: &TestRun<Vjezba1>, (a, b): Clicks| {
        run.exercise().plan((IVec2::from(a), IVec2::from(b)))
    };
    let mut discarded = Fragments::new();
    for &(a, b) in &CLIP_CASES {
        assert_eq!(
            plan(&run, (a, b)),
            Some(LinePlan {
                from: IVec2::from(a),
                to: IVec2::from(b),
                algorithm: LineAlgorithm::Float,
                discard: Some(region),
            })
        );
        discarded.extend(bresenham(a, b, Some(region)));
    }
    assert_eq!(fragments_of(&run, LINE_COLOR, RASTER), discarded);

    run.script("key c");
    let mut clipped = Fragments::new();
    for &(a, b) in &CLIP_CASES {
        let expected = liang_barsky(a, b, region);
        let got = plan(&run, (a, b));
        assert_eq!(
            got.map(|p| ((p.from.x, p.from.y), (p.to.x, p.to.y))),
            expected,
            "segment {a:?}-{b:?}"
        );
        if let Some(p) = got {
            assert_eq!(
                p.discard, None,
                "clipped endpoints leave nothing to discard"
            );
            assert!(region.contains(p.from.x, p.from.y) && region.contains(p.to.x, p.to.y));
            clipped.extend(bresenham((p.from.x, p.from.y), (p.to.x, p.to.y), None));
        }
    }
    assert_eq!(liang_barsky((2, 80), (20, 95), region), None);
    assert_eq!(fragments_of(&run, LINE_COLOR, RASTER), clipped);
    assert_eq!(run.gl_errors(), 0);
}

/// Key I: the integer Bresenham draws (the plan says so, with or without clipping) and lights
/// the same fragments as the float one; A's Wu line takes over while on.
#[test]
fn key_i_switches_to_the_integer_bresenham() {
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), &segment_script(&CLIP_CASES)) else {
        return;
    };
    let algorithm = |run: &TestRun<Vjezba1>| {
        let ex = run.exercise();
        let all: BTreeSet<_> = ex
            .segments
            .iter()
            .filter_map(|s| ex.plan(*s).map(|p| format!("{:?}", p.algorithm)))
            .collect();
        assert_eq!(all.len(), 1, "one algorithm for every segment: {all:?}");
        all.into_iter().next().unwrap()
    };
    assert_eq!(algorithm(&run), "Float");
    let float = fragments_of(&run, LINE_COLOR, RASTER);
    run.script("key i");
    assert_eq!(algorithm(&run), "Integer");
    assert_eq!(fragments_of(&run, LINE_COLOR, RASTER), float);
    run.script(&click_at("rclick", (1, 1), SIZE.1));
    assert_eq!(algorithm(&run), "Integer");
    run.script("key a");
    assert_eq!(algorithm(&run), "Wu");
    run.script("key a; key i");
    assert_eq!(algorithm(&run), "Float");
}

#[test]
fn integer_bresenham_lights_the_same_fragments() {
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), &segment_script(&SEGMENTS)) else {
        return;
    };
    let float_image = run.image.clone();
    run.script("key i");
    assert!(run.exercise().integer);
    assert_eq!(fragments_of(&run, LINE_COLOR, RASTER), expected_lines(None));
    assert!(
        run.image == float_image,
        "integer and float Bresenham drew different pictures"
    );
}

#[test]
fn antialiasing_blends_and_length_colours_differ() {
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), &segment_script(&SEGMENTS[..1])) else {
        return;
    };
    run.script("key a");
    assert!(run.exercise().antialiased);
    // Wu's line shares each column between two fragments: partly blue ones appear, and both
    // endpoints keep full coverage.
    let partial = (0..97)
        .flat_map(|x| (0..97).map(move |y| (x, y)))
        .map(|p| fragment(&run, p))
        // Blue mixed into the background; the checkerboard's bluish markers are far greyer.
        .filter(|c| c.b < 230 && c.b > c.r.max(c.g) + 40)
        .count();
    assert!(partial > 40, "only {partial} partly covered fragments");
    assert_eq!(fragment(&run, (10, 10)), LINE_COLOR);
    assert_eq!(fragment(&run, (80, 56)), LINE_COLOR);

    run.script("key a; key l");
    let expected = length_color(IVec2::new(10, 10), IVec2::new(80, 56), 97f32.hypot(97.0));
    assert_ne!(expected, LINE_COLOR);
    assert_eq!(
        fragments_of(&run, expected, RASTER),
        bresenham((10, 10), (80, 56), None)
    );
}

#[test]
fn the_raster_is_uploaded_only_when_it_changed() {
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), "frames 3") else {
        return;
    };
    let first = run.exercise().view().uploads();
    assert_eq!(first, 1, "the first frame uploads once, idle frames never");
    run.script("frames 10; move 100 100; key z");
    assert_eq!(run.exercise().view().uploads(), first);
    run.script(&click_at("click", (5, 5), SIZE.1));
    assert_eq!(run.exercise().view().uploads(), first + 1);
    run.script("frames 5");
    assert_eq!(run.exercise().view().uploads(), first + 1);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn the_raster_follows_the_window_size() {
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), &segment_script(&SEGMENTS[..1])) else {
        return;
    };
    run.script("resize 605 400");
    assert_eq!(run.image.dimensions(), (605, 400));
    assert_eq!(
        (
            run.exercise().raster.width(),
            run.exercise().raster.height()
        ),
        (60, 40)
    );
    // The segment is kept in fragments and redrawn, cut by the smaller raster.
    let visible: Fragments = bresenham((10, 10), (80, 56), None)
        .into_iter()
        .filter(|&(x, y)| x < 60 && y < 40)
        .collect();
    assert_eq!(fragments_of(&run, LINE_COLOR, (60, 40)), visible);
    // The 5-pixel strip right of the last fragment is not part of the raster.
    assert_eq!(run.pixel(602, 200), [0, 0, 0, 255]);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn golden_image() {
    let script = segment_script(&SEGMENTS)
        + &click_at("click", (30, 46), SIZE.1)
        + &click_at("rclick", (1, 1), SIZE.1);
    let Some(run) = testing::run::<Vjezba1>(Some(SIZE), &script) else {
        return;
    };
    assert_golden("vjezba1", &run.image, Tolerance::default());
}
