//! vjezba1 on an offscreen context: the fragments on screen are the ones the lab's algorithms
//! light, clipping keeps them inside the green border, and the raster is uploaded only on change.

use std::collections::BTreeSet;

use irg_core::gl::fragment_centre_in_window;
use irg_core::glam::IVec2;
use irg_core::raster::{Color, DEFAULT_FRAGMENT_PX};
use irg_core::testing::{self, assert_golden, is_named, Named, TestRun, Tolerance};
use vjezba1::{
    ClipRect, LineAlgorithm, LinePlan, Vjezba1, BORDER_COLOR, LINE_COLOR, PENDING_COLOR,
};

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

/// Whether fragment `(x, y)` shows the colour the manual names (judged by hue, independently of
/// the crate's constants).
fn looks(run: &TestRun<Vjezba1>, (x, y): (i32, i32), name: Named) -> bool {
    let (px, py) =
        fragment_centre_in_window(IVec2::new(x, y), run.image.height(), DEFAULT_FRAGMENT_PX);
    is_named(run.pixel(px, py), name)
}

/// Every fragment of the raster whose on-screen colour is `c`.
fn fragments_of(run: &TestRun<Vjezba1>, c: Color, (w, h): (i32, i32)) -> Fragments {
    (0..w)
        .flat_map(|x| (0..h).map(move |y| (x, y)))
        .filter(|&p| fragment(run, p) == c)
        .collect()
}

/// The fragments Bresenham's algorithm lights for segment a-b, by their closed form rather than
/// by stepping (so a bug in the program's stepping shows): every fragment along the longer axis,
/// walked from the end with the smaller coordinate there, and across it the ideal line's offset
/// k·d_minor/d_major rounded, a tie (exactly half-way) away from that end, which is what the
/// decision `e >= 0` does. With `clip`, those outside are dropped.
fn bresenham(a: (i32, i32), b: (i32, i32), clip: Option<ClipRect>) -> Fragments {
    let (dx, dy) = (i64::from(b.0 - a.0), i64::from(b.1 - a.1));
    let x_major = dx.abs() >= dy.abs();
    // (major, minor) coordinates of a point.
    let split = |p: (i32, i32)| if x_major { (p.0, p.1) } else { (p.1, p.0) };
    let (start, end) = if split(a).0 <= split(b).0 {
        (a, b)
    } else {
        (b, a)
    };
    let ((m0, n0), (m1, n1)) = (split(start), split(end));
    let (len, rise) = (i64::from(m1 - m0), i64::from(n1 - n0));
    (0..=len)
        .map(|k| {
            let offset = if len == 0 {
                0
            } else {
                (2 * rise.abs() * k + len).div_euclid(2 * len) * rise.signum()
            };
            let (m, n) = (m0 + k as i32, n0 + offset as i32);
            if x_major {
                (m, n)
            } else {
                (n, m)
            }
        })
        .filter(|&(x, y)| clip.is_none_or(|r| r.contains(x, y)))
        .collect()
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
    // "Svi segmenti iscrtavaju se modrom bojom": blue as the manual says, not only as the constant.
    let not_blue: Vec<_> = expected_lines(None)
        .into_iter()
        .filter(|&p| !looks(&run, p, Named::Blue))
        .collect();
    assert!(
        not_blue.is_empty(),
        "segment fragments not blue: {not_blue:?}"
    );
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
    // The manual's colours: the border green ("zelenom bojom"), the segments blue.
    assert!((&border - &lines)
        .into_iter()
        .all(|p| looks(&run, p, Named::Green)));
    assert!(lines.iter().all(|&p| looks(&run, p, Named::Blue)));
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

/// The colour of every fragment of the raster on screen, indexed `[x][y]`.
fn all_fragments(run: &TestRun<Vjezba1>, (w, h): (i32, i32)) -> Vec<Vec<Color>> {
    (0..w)
        .map(|x| (0..h).map(|y| fragment(run, (x, y))).collect())
        .collect()
}

/// `c` laid over `bg` with weight `coverage`, per channel, as 8-bit values.
fn blend_by_hand(bg: Color, c: Color, coverage: f64) -> [f64; 3] {
    let mix = |b: u8, f: u8| f64::from(b) + (f64::from(f) - f64::from(b)) * coverage;
    [mix(bg.r, c.r), mix(bg.g, c.g), mix(bg.b, c.b)]
}

/// The colour lab 1's length extra asks for, worked out here from its description: the hue ramp
/// blue, cyan, green, yellow, red at length / (the raster's diagonal).
fn length_colour_by_hand(a: (i32, i32), b: (i32, i32)) -> Color {
    let length = f64::from(b.0 - a.0).hypot(f64::from(b.1 - a.1));
    let diagonal = f64::from(RASTER.0).hypot(f64::from(RASTER.1));
    let stops = [
        [0.0, 0.0, 255.0],
        [0.0, 255.0, 255.0],
        [0.0, 255.0, 0.0],
        [255.0, 255.0, 0.0],
        [255.0, 0.0, 0.0],
    ];
    let s = (length / diagonal).min(1.0) * 4.0;
    let i = (s.floor() as usize).min(3);
    let f = s - i as f64;
    let c: Vec<u8> = (0..3)
        .map(|k| (stops[i][k] + (stops[i + 1][k] - stops[i][k]) * f).round() as u8)
        .collect();
    Color::rgb(c[0], c[1], c[2])
}

/// Key A on the segment (10, 10)-(80, 56) (x-major): in every column x of it the ideal line is at
/// y* = 10 + (x - 10) 46/70, and a fragment at distance d = |y - y*| < 1 from it gets the colour
/// blended over the background it had with weight 1 - d (so the two fragments around y* share
/// the column as 1 - frac and frac); all other fragments keep the background. The background
/// comes from the same fragments before anything was clicked. With L as well, the blended colour
/// is the length colour.
#[test]
fn antialiasing_blends_each_column_by_the_distance_to_the_ideal_line() {
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), "") else {
        return;
    };
    let background = all_fragments(&run, RASTER);
    let ((x0, y0), (x1, y1)) = SEGMENTS[0];
    run.script(&(segment_script(&SEGMENTS[..1]) + "key a"));
    assert!(run.exercise().antialiased);
    let check = |run: &TestRun<Vjezba1>, colour: Color, what: &str| {
        let shown = all_fragments(run, RASTER);
        let mut partial = 0;
        for x in 0..RASTER.0 {
            for y in 0..RASTER.1 {
                let coverage = if (x0..=x1).contains(&x) {
                    let ideal =
                        f64::from(y0) + f64::from(x - x0) * f64::from(y1 - y0) / f64::from(x1 - x0);
                    (1.0 - (f64::from(y) - ideal).abs()).max(0.0)
                } else {
                    0.0
                };
                partial += usize::from(coverage > 0.1 && coverage < 0.9);
                let bg = background[x as usize][y as usize];
                let want = blend_by_hand(bg, colour, coverage);
                let got = shown[x as usize][y as usize];
                let ok = [got.r, got.g, got.b]
                    .iter()
                    .zip(want)
                    .all(|(&g, w)| (f64::from(g) - w).abs() <= 2.5);
                assert!(
                    ok,
                    "{what}: fragment ({x}, {y}), coverage {coverage:.3} over {bg:?}: {got:?}, expected {want:?}"
                );
            }
        }
        // The segment is not one where every column happens to be solid.
        assert!(
            partial > 40,
            "{what}: only {partial} partly covered fragments"
        );
    };
    check(&run, LINE_COLOR, "blue");

    run.script("key l");
    let by_length = length_colour_by_hand((x0, y0), (x1, y1));
    assert_ne!(by_length, LINE_COLOR);
    check(&run, by_length, "coloured by length");

    // L alone: the Bresenham fragments in the length colour.
    run.script("key a");
    assert_eq!(
        fragments_of(&run, by_length, RASTER),
        bresenham((x0, y0), (x1, y1), None)
    );
    assert_eq!(run.gl_errors(), 0);
}

/// The console tells the user which fragment each click hit, the segment it closed, and the new
/// state of every switch.
#[test]
fn clicks_and_switches_are_reported_on_the_console() {
    let script = click_at("click", (30, 40), SIZE.1)
        + &click_at("click", (35, 41), SIZE.1)
        + &click_at("rclick", (1, 1), SIZE.1)
        + "key a; key a";
    let Some(run) = testing::run::<Vjezba1>(Some(SIZE), &script) else {
        return;
    };
    assert_eq!(
        run.console(),
        [
            "click: fragment (30, 40)",
            "click: fragment (35, 41)",
            "segment 1: (30, 40) - (35, 41)",
            "odsijecanje: on",
            "antialiasing (Wu): on",
            "antialiasing (Wu): off",
        ]
    );
}

/// Key X: every segment and the pending start point are gone, from the state and from the
/// picture (which is the empty raster again); with `odsijecanje` on the green border stays.
#[test]
fn key_x_deletes_every_segment_and_the_pending_point() {
    let Some(mut run) = testing::run::<Vjezba1>(Some(SIZE), "") else {
        return;
    };
    let empty = run.image.clone();
    let drawn = segment_script(&SEGMENTS) + &click_at("click", (30, 46), SIZE.1);
    run.script(&drawn);
    assert_eq!(run.exercise().segments.len(), 3);
    assert_eq!(run.exercise().pending, Some(IVec2::new(30, 46)));
    assert_eq!(fragments_of(&run, LINE_COLOR, RASTER), expected_lines(None));
    assert_eq!(
        fragments_of(&run, PENDING_COLOR, RASTER),
        Fragments::from([(30, 46)])
    );

    run.script("key x");
    assert!(run.exercise().segments.is_empty());
    assert_eq!(run.exercise().pending, None);
    assert!(fragments_of(&run, LINE_COLOR, RASTER).is_empty());
    assert!(fragments_of(&run, PENDING_COLOR, RASTER).is_empty());
    assert!(run.image == empty, "the raster is not the empty one again");

    // With clipping: the border is all that is left, every fragment of it.
    run.script(&(drawn + &click_at("rclick", (1, 1), SIZE.1)));
    assert!(!fragments_of(&run, LINE_COLOR, RASTER).is_empty());
    run.script("key x");
    assert!(run.exercise().odsijecanje);
    let border: Fragments = (24..=71)
        .flat_map(|i| [(i, 24), (i, 71), (24, i), (71, i)])
        .collect();
    assert_eq!(fragments_of(&run, BORDER_COLOR, RASTER), border);
    assert!(fragments_of(&run, LINE_COLOR, RASTER).is_empty());
    assert!(fragments_of(&run, PENDING_COLOR, RASTER).is_empty());

    // The next click starts a new segment.
    run.script(&click_at("click", (40, 40), SIZE.1));
    assert_eq!(run.exercise().pending, Some(IVec2::new(40, 40)));
    assert!(run.exercise().segments.is_empty());
    assert_eq!(run.gl_errors(), 0);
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
