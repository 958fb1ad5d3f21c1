//! vjezba2 on an offscreen context: edges while defining, the convex fill, red/green point tests,
//! the refused concave vertex and the messages for degenerate input.

use std::collections::BTreeSet;

use irg_core::gl::fragment_centre_in_window;
use irg_core::glam::IVec2;
use irg_core::raster::{bresenham_int, classify_point, Color, PointClass, DEFAULT_FRAGMENT_PX};
use irg_core::testing::{self, assert_golden, TestRun, Tolerance};
use vjezba2::{Phase, Vjezba2, EDGE_COLOR, FILL_COLOR, INSIDE_COLOR, OUTSIDE_COLOR};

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

/// What book 4.2.3 calls inside or on an edge: what the fill must cover.
fn inside_or_on(points: &[(i32, i32)]) -> Fragments {
    let poly = polygon(points);
    all_fragments()
        .filter(|&(x, y)| classify_point(&poly, IVec2::new(x, y)) != Ok(PointClass::Outside))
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
        .exercise()
        .last_message
        .as_deref()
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
    assert_eq!(
        run.exercise().orientation(),
        irg_core::raster::Orientation::Clockwise
    );
    assert!(run
        .exercise()
        .last_message
        .as_deref()
        .is_some_and(|m| m.contains(" clockwise")));
    assert_eq!(fragments_of(&run, FILL_COLOR), inside_or_on(&QUAD));
}

#[test]
fn a_concave_vertex_is_refused_with_a_warning_unless_allowed() {
    let dent = (45, 40);
    let script = clicks("click", &QUAD[..3]) + &clicks("click", &[dent]);
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert_eq!(run.exercise().vertices, polygon(&QUAD[..3]));
    let message = run.exercise().last_message.clone().unwrap_or_default();
    assert!(
        message.contains("concave") && message.contains("(45, 40)"),
        "{message}"
    );

    // K allows it: the vertex is added and the fill says what it got.
    run.script(
        &(String::from("key k; ") + &clicks("click", &[dent]) + &clicks("rclick", &[(0, 0)])),
    );
    assert!(run.exercise().allow_concave);
    assert_eq!(run.exercise().vertices.len(), 4);
    assert_eq!(run.exercise().phase, Phase::Filled);
    assert!(run
        .exercise()
        .last_message
        .as_deref()
        .is_some_and(|m| m.ends_with("concave")));
    // The convex fill on a concave polygon covers what the point test calls inside: the kernel,
    // the inner side of every edge's line (extra questions 1 and 2).
    let concave = [QUAD[0], QUAD[1], QUAD[2], dent];
    let filled = fragments_of(&run, FILL_COLOR);
    assert!(filled.len() > 100);
    assert_eq!(filled, inside_or_on(&concave));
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
    let message = |run: &TestRun<Vjezba2>| run.exercise().last_message.clone().unwrap_or_default();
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

#[test]
fn extras_and_clear() {
    let script = clicks("click", &QUAD) + &clicks("rclick", &[(0, 0), (50, 46)]) + "key v";
    let Some(mut run) = testing::run::<Vjezba2>(Some(SIZE), &script) else {
        return;
    };
    assert!(run.exercise().shade_by_vertex);
    // Shaded by distance to the nearest vertex: many colours inside, none of them the flat fill.
    let inside = inside_or_on(&QUAD);
    let shades: BTreeSet<[u8; 4]> = inside
        .iter()
        .map(|&p| fragment(&run, p).to_array())
        .collect();
    assert!(shades.len() > 20, "{} shades", shades.len());
    assert!(fragments_of(&run, FILL_COLOR).len() < 10);
    assert_eq!(fragment(&run, (50, 46)), INSIDE_COLOR);

    // The whole raster by distance to the nearest edge: the background outside varies too.
    run.script("key v; key e; key u");
    assert!(run.exercise().edge_distance_field && run.exercise().print_angles);
    let outside: BTreeSet<[u8; 4]> = all_fragments()
        .filter(|p| !inside.contains(p))
        .map(|p| fragment(&run, p).to_array())
        .collect();
    assert!(outside.len() > 20, "{} shades outside", outside.len());
    assert_eq!(
        fragments_of(&run, FILL_COLOR),
        inside.iter().copied().filter(|&p| p != (50, 46)).collect()
    );

    run.script("key x");
    let ex = run.exercise();
    assert!(ex.vertices.is_empty() && ex.tested.is_empty() && ex.phase == Phase::Defining);
    assert!(fragments_of(&run, FILL_COLOR).is_empty());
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
        run.exercise().last_message.as_deref(),
        Some("interior angle at vertex 2: 90.0 degrees")
    );
    assert_eq!(run.gl_errors(), 0);
}
