//! vjezba2 on an offscreen context: edges while defining, the convex fill, red/green point tests,
//! the refused concave vertex and the messages for degenerate input.

use std::collections::BTreeSet;

use irg_core::gl::fragment_centre_in_window;
use irg_core::glam::IVec2;
use irg_core::raster::{Color, DEFAULT_FRAGMENT_PX};
use irg_core::testing::{self, assert_golden, is_named, Named, TestRun, Tolerance};
use vjezba1::bresenham_int;
use vjezba2::{
    classify_point, Orientation, Phase, PointClass, Vjezba2, EDGE_COLOR, FILL_COLOR, INSIDE_COLOR,
    OUTSIDE_COLOR,
};

const SIZE: (u32, u32) = (970, 970);
const N: i32 = 97;

type Fragments = BTreeSet<(i32, i32)>;

/// A convex quadrilateral, counter-clockwise.
const QUAD: [(i32, i32); 4] = [(20, 16), (80, 16), (70, 76), (10, 66)];

/// `click`/`rclick` at the centre of each fragment.
fn clicks(button: &str, points: &[(i32, i32)]) -> String {
    points
        .iter()
        .map(|&(x, y)| {
            let (px, py) = fragment_centre_in_window(IVec2::new(x, y), SIZE.1, DEFAULT_FRAGMENT_PX);
            format!("{button} {px} {py}; ")
        })
        .collect()
}

fn fragment(run: &TestRun<Vjezba2>, (x, y): (i32, i32)) -> Color {
    let (px, py) = fragment_centre_in_window(IVec2::new(x, y), SIZE.1, DEFAULT_FRAGMENT_PX);
    Color::from(run.pixel(px, py))
}

fn all_fragments() -> impl Iterator<Item = (i32, i32)> {
    (0..N).flat_map(|x| (0..N).map(move |y| (x, y)))
}

fn fragments_of(run: &TestRun<Vjezba2>, c: Color) -> Fragments {
    all_fragments().filter(|&p| fragment(run, p) == c).collect()
}

fn polygon(points: &[(i32, i32)]) -> Vec<IVec2> {
    points.iter().map(|&p| IVec2::from(p)).collect()
}

/// The fragments inside the polygon or on its boundary, worked out here by a method of this test's
/// own, not the program's edge equations (book 4.2.3): a ray to the right counts the edges it
/// crosses (odd: inside), and a fragment on an edge's segment counts as on the boundary. Exact
/// in integers. For a convex polygon this is what the fill must cover.
fn inside_or_on(points: &[(i32, i32)]) -> Fragments {
    all_fragments().filter(|&p| in_polygon(points, p)).collect()
}

fn in_polygon(points: &[(i32, i32)], (x, y): (i32, i32)) -> bool {
    let (x, y) = (i64::from(x), i64::from(y));
    let mut inside = false;
    for (i, &(ax, ay)) in points.iter().enumerate() {
        let (bx, by) = points[(i + 1) % points.len()];
        let (ax, ay, bx, by) = (i64::from(ax), i64::from(ay), i64::from(bx), i64::from(by));
        let on_line = (bx - ax) * (y - ay) == (by - ay) * (x - ax);
        if on_line
            && (ax.min(bx)..=ax.max(bx)).contains(&x)
            && (ay.min(by)..=ay.max(by)).contains(&y)
        {
            return true;
        }
        // The edge crosses the ray's row (each end counted on one side only) right of the point:
        // x < ax + (y - ay) (bx - ax) / (by - ay), with the division multiplied out.
        if (ay > y) != (by > y) {
            let (lhs, rhs) = ((x - ax) * (by - ay), (y - ay) * (bx - ax));
            if (by > ay && lhs < rhs) || (by < ay && lhs > rhs) {
                inside = !inside;
            }
        }
    }
    inside
}

/// The fragments on the inner side of every edge's line (or on it): the polygon's kernel, which is
/// what the convex fill and the point test give for a concave polygon without horizontal edges
/// (extra questions 1 and 2). The inner side comes from the sign of the area, summed here.
fn kernel(points: &[(i32, i32)]) -> Fragments {
    let edges: Vec<((i64, i64), (i64, i64))> = (0..points.len())
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % points.len()]);
            (
                (i64::from(a.0), i64::from(a.1)),
                (i64::from(b.0), i64::from(b.1)),
            )
        })
        .collect();
    let area2: i64 = edges
        .iter()
        .map(|((ax, ay), (bx, by))| ax * by - bx * ay)
        .sum();
    all_fragments()
        .filter(|&(x, y)| {
            let (x, y) = (i64::from(x), i64::from(y));
            edges.iter().all(|((ax, ay), (bx, by))| {
                ((bx - ax) * (y - ay) - (by - ay) * (x - ax)) * area2.signum() >= 0
            })
        })
        .collect()
}

#[test]
fn edges_are_drawn_with_bresenham_while_defining() {
    let Some(run) = testing::run::<Vjezba2>(Some(SIZE), &clicks("click", &QUAD[..3])) else {
        return;
    };
    assert_eq!(run.exercise().vertices, polygon(&QUAD[..3]));
    assert_eq!(run.exercise().phase, Phase::Defining);
    let mut edges = Fragments::new();
    for i in 0..3 {
        let (a, b) = (IVec2::from(QUAD[i]), IVec2::from(QUAD[(i + 1) % 3]));
        bresenham_int(a, b, None, |x, y| {
            edges.insert((x, y));
        });
    }
    assert_eq!(fragments_of(&run, EDGE_COLOR), edges);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn right_click_fills_then_tests_points_red_and_green() {
    let script = clicks("click", &QUAD) + &clicks("rclick", &[(0, 0)]);
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert_eq!(run.exercise().phase, Phase::Filled);
    assert!(run
        .console()
        .last()
        .is_some_and(|m| m.contains("counter-clockwise")));
    let expected = inside_or_on(&QUAD);
    assert!(expected.len() > 2500);
    assert_eq!(fragments_of(&run, FILL_COLOR), expected);
    assert!(
        fragments_of(&run, EDGE_COLOR).is_empty(),
        "edges are no longer shown"
    );

    // Inside, a vertex (on the boundary) and two points outside.
    run.script(&clicks("rclick", &[(50, 46), (20, 16), (90, 86), (5, 40)]));
    let classes: Vec<PointClass> = run.exercise().tested.iter().map(|t| t.1).collect();
    use PointClass::*;
    assert_eq!(classes, [Inside, OnEdge, Outside, Outside]);
    assert_eq!(fragment(&run, (50, 46)), INSIDE_COLOR);
    assert_eq!(fragment(&run, (20, 16)), INSIDE_COLOR);
    assert_eq!(fragment(&run, (90, 86)), OUTSIDE_COLOR);
    assert_eq!(fragment(&run, (5, 40)), OUTSIDE_COLOR);
    // The manual's colours, judged by hue: green inside or on the edge, red outside.
    let looks = |p: (i32, i32), name: Named| {
        let (px, py) = fragment_centre_in_window(IVec2::from(p), SIZE.1, DEFAULT_FRAGMENT_PX);
        is_named(run.pixel(px, py), name)
    };
    assert!(looks((50, 46), Named::Green) && looks((20, 16), Named::Green));
    assert!(looks((90, 86), Named::Red) && looks((5, 40), Named::Red));
    assert_eq!(fragments_of(&run, FILL_COLOR).len(), expected.len() - 2);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn clockwise_vertices_fill_the_same_fragments() {
    let mut reversed = QUAD;
    reversed.reverse();
    let script = clicks("click", &reversed) + &clicks("rclick", &[(0, 0)]);
    let Some(run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert_eq!(run.exercise().orientation(), Orientation::Clockwise);
    assert!(run
        .console()
        .last()
        .is_some_and(|m| m.contains(" clockwise")));
    assert_eq!(fragments_of(&run, FILL_COLOR), inside_or_on(&QUAD));
}

#[test]
fn a_concave_vertex_gets_a_warning_and_is_refused_unless_allowed() {
    let dent = (45, 40);
    let script = clicks("click", &QUAD[..3]) + &clicks("click", &[dent]);
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert_eq!(run.exercise().vertices, polygon(&QUAD[..3]));
    let message = run.console().last().cloned().unwrap_or_default();
    assert!(
        message.contains("concave") && message.contains("(45, 40)"),
        "{message}"
    );

    // K allows it: the vertex is added, still with the warning the manual asks for, and the fill
    // says what it got.
    run.script(&(String::from("key k; ") + &clicks("click", &[dent])));
    assert!(run.exercise().allow_concave);
    assert_eq!(run.exercise().vertices.len(), 4);
    let said = run.console().join("\n");
    let after_k = &said[said.rfind("concave polygons allowed: on").unwrap_or(0)..];
    assert!(
        after_k.contains("warning: vertex (45, 40) makes the polygon concave"),
        "no warning for the concave vertex with K: {after_k}"
    );
    run.script(&clicks("rclick", &[(0, 0)]));
    assert_eq!(run.exercise().phase, Phase::Filled);
    assert!(run.console().last().is_some_and(|m| m.ends_with("concave")));
    // The convex fill on a concave polygon covers what the point test calls inside: the kernel,
    // the inner side of every edge's line (extra questions 1 and 2).
    let concave = [QUAD[0], QUAD[1], QUAD[2], dent];
    let filled = fragments_of(&run, FILL_COLOR);
    assert!(filled.len() > 100);
    assert_eq!(filled, kernel(&concave));
    assert!(filled.len() < inside_or_on(&concave).len());
    assert!(filled.len() < inside_or_on(&QUAD[..3]).len());
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn degenerate_input_gets_a_message() {
    // Too few vertices for a right click.
    let script = clicks("click", &QUAD[..2]) + &clicks("rclick", &[(0, 0)]);
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    let message = |run: &TestRun<Vjezba2>| run.console().last().cloned().unwrap_or_default();
    assert_eq!(run.exercise().phase, Phase::Defining);
    assert!(message(&run).contains("at least 3"), "{}", message(&run));

    // A click on an existing vertex.
    run.script(&clicks("click", &QUAD[..1]));
    assert_eq!(run.exercise().vertices.len(), 2);
    assert!(
        message(&run).contains("already a vertex"),
        "{}",
        message(&run)
    );

    // Three collinear vertices: noted when added, refused when filling.
    run.script(&(String::from("key x; ") + &clicks("click", &[(10, 10), (20, 20), (30, 30)])));
    assert_eq!(run.exercise().vertices.len(), 3);
    assert!(message(&run).contains("collinear"), "{}", message(&run));
    run.script(&clicks("rclick", &[(0, 0)]));
    assert_eq!(run.exercise().phase, Phase::Defining);
    assert!(message(&run).contains("zero area"), "{}", message(&run));
    assert_eq!(run.gl_errors(), 0);
}

/// A vertex that folds the boundary back (collinear, going back) is refused with its own message,
/// and the user can go on: the folded start of the issue, (0,0), (10,0), (5,0), and a fold onto
/// the closing edge.
#[test]
fn a_folding_vertex_gets_its_own_message_and_the_user_goes_on() {
    let script = clicks("click", &[(0, 0), (10, 0), (5, 0)]);
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    let message = |run: &TestRun<Vjezba2>| run.console().last().cloned().unwrap_or_default();
    assert_eq!(run.exercise().vertices, polygon(&[(0, 0), (10, 0)]));
    assert!(message(&run).contains("fold"), "{}", message(&run));
    assert!(!message(&run).contains("concave"), "{}", message(&run));
    run.script(&clicks("click", &[(5, 8)]));
    assert_eq!(run.exercise().vertices.len(), 3, "{}", message(&run));

    // After (20,20), (30,20), (25,28), a vertex at (35,20) would close back along the first edge.
    run.script(
        &(String::from("key x; ") + &clicks("click", &[(20, 20), (30, 20), (25, 28), (35, 20)])),
    );
    assert_eq!(run.exercise().vertices.len(), 3);
    assert!(message(&run).contains("first edge"), "{}", message(&run));
    // With K the fold is still refused, and a real concave vertex is taken.
    run.script(&(String::from("key k; ") + &clicks("click", &[(35, 20), (25, 22)])));
    assert_eq!(run.exercise().vertices.len(), 4, "{}", message(&run));
}

fn rect(xs: std::ops::RangeInclusive<i32>, ys: std::ops::RangeInclusive<i32>) -> Fragments {
    xs.flat_map(|x| ys.clone().map(move |y| (x, y))).collect()
}

/// Extra questions 2.2.1 (1) and (2) on an L: the fill skips horizontal edges, so it is bounded by
/// the vertical edges x = 10 and x = 35 over all rows 10..=60 (the L's upright bar, worked out by
/// hand here, not by the fill), which is neither the polygon (the foot x > 35 is empty) nor its
/// kernel (the corner square); the point test uses every edge and calls inside the kernel only.
#[test]
fn the_fill_and_the_point_test_of_a_concave_l() {
    let l_shape = [(10, 10), (60, 10), (60, 35), (35, 35), (35, 60), (10, 60)];
    let script =
        String::from("key k; ") + &clicks("click", &l_shape) + &clicks("rclick", &[(0, 0)]);
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert_eq!(run.exercise().phase, Phase::Filled);
    let upright = rect(10..=35, 10..=60);
    let kernel = rect(10..=35, 10..=35);
    let foot = rect(36..=60, 10..=35);
    // (0, 0) was the first right click; it only filled.
    let filled = fragments_of(&run, FILL_COLOR);
    assert_eq!(filled, upright, "the fill of the L is its upright bar");
    assert_ne!(filled, kernel);
    assert!(filled.is_disjoint(&foot));

    // The point test: green in the kernel, red in the upright bar above it (filled, yet
    // "outside") and in the foot (part of the polygon, yet "outside").
    run.script(&clicks("rclick", &[(20, 20), (20, 50), (50, 20)]));
    assert_eq!(fragment(&run, (20, 20)), INSIDE_COLOR);
    assert_eq!(fragment(&run, (20, 50)), OUTSIDE_COLOR);
    assert_eq!(fragment(&run, (50, 20)), OUTSIDE_COLOR);
    let poly = polygon(&l_shape);
    let called_in: Fragments = all_fragments()
        .filter(|&(x, y)| classify_point(&poly, IVec2::new(x, y)) != Ok(PointClass::Outside))
        .collect();
    assert_eq!(called_in, kernel);
}

/// Distance from `p` to segment `ab`, by cases (beyond an end: to that end; else the height of
/// the triangle over the base) rather than the clamped projection the program uses.
fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (abx, aby) = (b.0 - a.0, b.1 - a.1);
    let (apx, apy) = (p.0 - a.0, p.1 - a.1);
    let (bpx, bpy) = (p.0 - b.0, p.1 - b.1);
    if apx * abx + apy * aby <= 0.0 {
        apx.hypot(apy)
    } else if bpx * abx + bpy * aby >= 0.0 {
        bpx.hypot(bpy)
    } else {
        (abx * apy - aby * apx).abs() / abx.hypot(aby)
    }
}

fn edge_distance(points: &[(i32, i32)], (x, y): (i32, i32)) -> f32 {
    let f = |(x, y): (i32, i32)| (f64::from(x), f64::from(y));
    (0..points.len())
        .map(|i| segment_distance(f((x, y)), f(points[i]), f(points[(i + 1) % points.len()])))
        .fold(f64::INFINITY, f64::min) as f32
}

fn vertex_distance(points: &[(i32, i32)], (x, y): (i32, i32)) -> f32 {
    points
        .iter()
        .map(|&(vx, vy)| f64::from(vx - x).hypot(f64::from(vy - y)))
        .fold(f64::INFINITY, f64::min) as f32
}

fn assert_near(got: Color, want: Color, at: (i32, i32), what: &str) {
    let close = got
        .to_array()
        .iter()
        .zip(want.to_array())
        .all(|(a, b)| a.abs_diff(b) <= 2);
    assert!(close, "{what} at {at:?}: {got:?}, expected {want:?}");
}

/// V: every fragment of the fill is coloured by its distance to the nearest vertex, which the
/// test computes itself (the colour scale is half the raster's side, as the README says).
#[test]
fn key_v_colours_the_interior_by_the_distance_to_the_nearest_vertex() {
    let script = clicks("click", &QUAD) + &clicks("rclick", &[(0, 0)]) + "key v";
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert!(run.exercise().shade_by_vertex);
    let scale = N as f32 / 2.0;
    let inside = inside_or_on(&QUAD);
    for &p in inside.iter().step_by(7) {
        let want = Color::ramp(vertex_distance(&QUAD, p) / scale);
        assert_near(fragment(&run, p), want, p, "V inside");
    }
    // Outside the polygon nothing changes: V off gives the same background, and the flat fill.
    let outside = |run: &TestRun<Vjezba2>| -> Vec<Color> {
        all_fragments()
            .filter(|p| !inside.contains(p))
            .map(|p| fragment(run, p))
            .collect()
    };
    let with_v = outside(&run);
    run.script("key v");
    assert!(outside(&run) == with_v, "V colours only the interior");
    assert_eq!(fragments_of(&run, FILL_COLOR), inside);
}

/// E: every fragment of the raster, the filled polygon included, is coloured by its distance to
/// the nearest edge (dimmed outside the polygon, full inside), computed here independently.
#[test]
fn key_e_colours_every_fragment_by_the_distance_to_the_nearest_edge() {
    let script = clicks("click", &QUAD) + &clicks("rclick", &[(0, 0), (50, 46)]) + "key e";
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert!(run.exercise().edge_distance_field);
    let scale = N as f32 / 4.0;
    let inside = inside_or_on(&QUAD);
    for p in all_fragments().step_by(11).filter(|&p| p != (50, 46)) {
        let field = Color::ramp(edge_distance(&QUAD, p) / scale);
        let want = if inside.contains(&p) {
            field
        } else {
            Color::BLACK.lerp(field, 0.6)
        };
        assert_near(fragment(&run, p), want, p, "E");
    }
    assert_eq!(
        fragment(&run, (50, 46)),
        INSIDE_COLOR,
        "tested points stay on top"
    );

    // While defining, the field is there too.
    run.script(&(String::from("key x; ") + &clicks("click", &QUAD[..3])));
    let mut edges = Fragments::new();
    for i in 0..3 {
        let (a, b) = (IVec2::from(QUAD[i]), IVec2::from(QUAD[(i + 1) % 3]));
        bresenham_int(a, b, None, |x, y| {
            edges.insert((x, y));
        });
    }
    for p in all_fragments().step_by(13) {
        if !edges.contains(&p) {
            let field = Color::ramp(edge_distance(&QUAD[..3], p) / scale);
            assert_near(
                fragment(&run, p),
                Color::BLACK.lerp(field, 0.6),
                p,
                "E defining",
            );
        }
    }
}

#[test]
fn extras_and_clear() {
    let script =
        clicks("click", &QUAD) + &clicks("rclick", &[(0, 0), (50, 46)]) + "key v; key e; key u";
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    let ex = run.exercise();
    assert!(ex.shade_by_vertex && ex.edge_distance_field && ex.print_angles);
    run.script("key x");
    let ex = run.exercise();
    assert!(ex.vertices.is_empty() && ex.tested.is_empty() && ex.phase == Phase::Defining);
    assert!(fragments_of(&run, FILL_COLOR).is_empty());
}

/// The switches say their new state on the console, as the user reads it after each key.
#[test]
fn switch_keys_print_their_on_off_line() {
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), "key k") else {
        return;
    };
    assert_eq!(
        run.console().last().map(String::as_str),
        Some("concave polygons allowed: on")
    );
    run.script("key k; key e");
    assert_eq!(
        run.console()[run.console().len() - 2..],
        [
            "concave polygons allowed: off",
            "raster by distance to the nearest edge: on"
        ]
    );
}

#[test]
fn the_raster_is_uploaded_only_when_it_changed() {
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), "frames 4") else {
        return;
    };
    assert_eq!(run.exercise().view().uploads(), 1);
    run.script(&(clicks("click", &QUAD[..1]) + "frames 6"));
    assert_eq!(run.exercise().view().uploads(), 2);
    run.script("move 5 5; key z; frames 3");
    assert_eq!(run.exercise().view().uploads(), 2);
}

#[test]
fn golden_image() {
    let script = clicks("click", &QUAD)
        + &clicks("rclick", &[(0, 0), (50, 46), (20, 16), (90, 86), (5, 40)]);
    let Some(run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert_golden("vjezba2", &run.image, Tolerance::default());
}

/// Key U: each new vertex prints the interior angle the last three vertices form, at the middle
/// one (vertices are numbered from 1, as the console messages count them).
#[test]
fn key_u_prints_the_interior_angle_of_the_last_three_vertices() {
    let script = format!(
        "key u; {}",
        clicks("click", &[(20, 20), (60, 20), (60, 60)])
    );
    let Some(run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert_eq!(
        run.console().last().map(String::as_str),
        Some("interior angle at vertex 2: 90.0 degrees")
    );
    assert_eq!(run.gl_errors(), 0);
}
