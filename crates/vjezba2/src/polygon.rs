//! Polygons on the raster (lab 2, book 4.2): orientation, edge equations, convexity, the
//! point-polygon test (4.2.3) and the convex scanline fill (4.2.4), plus the angle and distance
//! helpers of the extra tasks.
//!
//! A polygon is a slice of vertices in drawing order; the last vertex connects back to the first.
//! With y growing upwards (origin bottom-left), a positive shoelace area means counter-clockwise.

use irg_core::glam::{IVec2, Vec2};
use irg_core::raster::{Color, Grafika};
use vjezba1::{draw_line, ClipRect};

/// Vertices must lie within `±MAX_COORD`, far beyond any raster, so that the edge equations and
/// the fill's scanline intersections are exact in `i64` (products stay below 2^58).
const MAX_COORD: u32 = 1 << 24;

/// Why a vertex list is not a usable polygon.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, it has {0}; add vertices first")]
    TooFewVertices(usize),
    /// A vertex equals the next one (cyclically), giving an edge of length zero.
    #[error("vertex {index} {vertex} is repeated by the next vertex; remove the duplicate")]
    DuplicateVertex {
        /// Position of the first of the two equal vertices.
        index: usize,
        /// The repeated vertex.
        vertex: IVec2,
    },
    /// The signed area is zero: all vertices on one line (or a figure whose parts cancel).
    #[error("the polygon has zero area (are all vertices on one line?)")]
    ZeroArea,
    /// A vertex is further than 2^24 fragments from the origin.
    #[error("vertex {0} is outside the supported range of ±16777216 fragments")]
    OutOfRange(IVec2),
}

/// The order of a polygon's vertices (lab 2 question 2), seen with y pointing up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Orientation {
    /// Clockwise: negative signed area.
    Clockwise,
    /// Counter-clockwise: positive signed area.
    CounterClockwise,
    /// Fewer than three vertices or zero area: no orientation.
    Degenerate,
}

/// Where a point lies relative to a polygon (book 4.2.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointClass {
    /// Strictly inside.
    Inside,
    /// On an edge (or a vertex).
    OnEdge,
    /// Outside.
    Outside,
}

/// The line through an edge as `a x + b y + c = 0`. For the edge from `V_i` to `V_(i+1)` the
/// manual gives `a = y_i - y_(i+1)`, `b = x_(i+1) - x_i`, `c = x_i y_(i+1) - x_(i+1) y_i`, so that
/// [`eval`](Self::eval) is positive for points left of the edge's direction (y up).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EdgeEquation {
    /// Coefficient of x.
    pub a: i64,
    /// Coefficient of y.
    pub b: i64,
    /// Constant term.
    pub c: i64,
}

impl EdgeEquation {
    /// The equation of the edge from `from` to `to`.
    fn through(from: IVec2, to: IVec2) -> EdgeEquation {
        // BEGIN SOLUTION
        // task: the equation a x + b y + c = 0 of the edge from `from` to `to`, as the manual gives it (lab 2, 4.2.3)
        // starter: missing!();
        // starter: let _ = (from, to);
        // starter: EdgeEquation { a: 0, b: 0, c: 0 }
        let (x0, y0, x1, y1) = (
            i64::from(from.x),
            i64::from(from.y),
            i64::from(to.x),
            i64::from(to.y),
        );
        EdgeEquation {
            a: y0 - y1,
            b: x1 - x0,
            c: x0 * y1 - x1 * y0,
        }
        // END SOLUTION
    }

    /// `a x + b y + c` at `p`: zero on the edge's line, positive to its left, negative to its
    /// right. Exact for equations from [`edge_equations`] and any `i32` point.
    pub fn eval(&self, p: IVec2) -> i64 {
        self.a * i64::from(p.x) + self.b * i64::from(p.y) + self.c
    }
}

/// The polygon's edges as (start, end) pairs, the last one closing the polygon.
fn edges(poly: &[IVec2]) -> impl Iterator<Item = (IVec2, IVec2)> + Clone + '_ {
    poly.iter()
        .copied()
        .zip(poly.iter().copied().cycle().skip(1))
}

/// `(a - o) x (b - o)`: positive when `o -> a -> b` turns left, negative when it turns right, zero
/// when the three points are on one line. `i128` so any `i32` input is exact.
pub fn cross(o: IVec2, a: IVec2, b: IVec2) -> i128 {
    let d = |p: IVec2| {
        (
            i128::from(p.x) - i128::from(o.x),
            i128::from(p.y) - i128::from(o.y),
        )
    };
    let ((ax, ay), (bx, by)) = (d(a), d(b));
    ax * by - ay * bx
}

/// Twice the signed area by the shoelace formula: positive for counter-clockwise vertices
/// (y up), negative for clockwise, zero for degenerate ones. Twice, so it stays an exact integer.
pub fn signed_area2(poly: &[IVec2]) -> i128 {
    // BEGIN SOLUTION
    // task: the vertex order from the sign of the polygon's (shoelace) area (lab 2, 2.1 question 3)
    // starter: missing!();
    // starter: let _ = poly;
    // starter: 0
    edges(poly)
        .map(|(p, q)| i128::from(p.x) * i128::from(q.y) - i128::from(q.x) * i128::from(p.y))
        .sum()
    // END SOLUTION
}

/// The vertex order, from the sign of the signed area (lab 2 question 3).
pub fn orientation(poly: &[IVec2]) -> Orientation {
    if poly.len() < 3 {
        return Orientation::Degenerate;
    }
    match signed_area2(poly).signum() {
        1 => Orientation::CounterClockwise,
        -1 => Orientation::Clockwise,
        _ => Orientation::Degenerate,
    }
}

/// Checks that `poly` can be filled or tested: at least three vertices, no vertex repeated by its
/// successor, non-zero area, coordinates within range. Returns the (non-degenerate) orientation.
/// Concave polygons pass: the lab's extra questions ask what fill and point test do with them.
pub fn validate(poly: &[IVec2]) -> Result<Orientation, PolygonError> {
    if poly.len() < 3 {
        return Err(PolygonError::TooFewVertices(poly.len()));
    }
    if let Some(&v) = poly
        .iter()
        .find(|v| v.x.unsigned_abs() > MAX_COORD || v.y.unsigned_abs() > MAX_COORD)
    {
        return Err(PolygonError::OutOfRange(v));
    }
    if let Some((index, (vertex, _))) = edges(poly).enumerate().find(|(_, (p, q))| p == q) {
        return Err(PolygonError::DuplicateVertex { index, vertex });
    }
    match orientation(poly) {
        Orientation::Degenerate => Err(PolygonError::ZeroArea),
        o => Ok(o),
    }
}

/// The edge equations of a valid polygon, one per edge in vertex order (edge `i` runs from
/// vertex `i` to vertex `i + 1`, the last back to vertex 0).
pub fn edge_equations(
    poly: &[IVec2],
) -> Result<impl Iterator<Item = EdgeEquation> + '_, PolygonError> {
    validate(poly)?;
    Ok(edges(poly).map(|(p, q)| EdgeEquation::through(p, q)))
}

/// Whether the polygon is convex: valid, every turn goes the same way, and the boundary winds
/// around only once (so a pentagram, whose turns all agree, is rejected). A vertex on the straight
/// line between its neighbours is allowed (convex, not strictly); one that folds the boundary back
/// on itself is not.
pub fn is_convex(poly: &[IVec2]) -> bool {
    // BEGIN SOLUTION
    // task: whether a polygon is convex: every turn the same way, the boundary around once (lab 2, 2.2)
    // starter: missing!();
    // starter: let _ = poly;
    // starter: true
    if validate(poly).is_err() {
        return false;
    }
    let n = poly.len();
    let mut turn_sign = 0;
    for i in 0..n {
        let (a, b, c) = (poly[i], poly[(i + 1) % n], poly[(i + 2) % n]);
        let turn = cross(a, b, c).signum();
        if turn == 0 {
            // Collinear: fine if the boundary goes straight on, a fold if it turns back.
            let (u, v) = (
                b.as_i64vec2() - a.as_i64vec2(),
                c.as_i64vec2() - b.as_i64vec2(),
            );
            if u.dot(v) < 0 {
                return false;
            }
        } else if turn_sign == 0 {
            turn_sign = turn;
        } else if turn != turn_sign {
            return false;
        }
    }
    // Turning the same way throughout, the edge direction rotates once around for a simple convex
    // polygon and k times for a star: each rotation flips the sign of the x-step twice.
    let dx_signs = edges(poly)
        .map(|(p, q)| (q.x - p.x).signum())
        .filter(|&s| s != 0);
    let first = dx_signs.clone().next();
    let flips = dx_signs
        .clone()
        .zip(dx_signs.skip(1).chain(first))
        .filter(|(s, t)| s != t)
        .count();
    flips <= 2
    // END SOLUTION
}

/// Whether appending `new` keeps the polygon under construction convex (lab 2: warn the user when
/// a click would make it concave). A vertex already in the polygon is refused. While all vertices
/// (with `new`) are still on one line the answer is `true`: nothing is concave yet, and the first
/// vertex off the line decides (a middle vertex that folded back is caught then).
pub fn would_stay_convex(poly: &[IVec2], new: IVec2) -> bool {
    // BEGIN SOLUTION
    // task: whether adding a vertex keeps the polygon convex, to warn the user when not (lab 2, 2.2)
    // starter: missing!();
    // starter: let _ = (poly, new);
    // starter: true
    if poly.contains(&new) {
        return false;
    }
    let mut candidate = Vec::with_capacity(poly.len() + 1);
    candidate.extend_from_slice(poly);
    candidate.push(new);
    let all_collinear = candidate
        .iter()
        .all(|&p| cross(candidate[0], candidate[candidate.len() - 1], p) == 0);
    all_collinear || is_convex(&candidate)
    // END SOLUTION
}

/// Point-polygon test with the edge equations (book 4.2.3): inside a convex polygon a point is on
/// the same side of every edge, on an edge where one equation is zero. Accepting "all >= 0 or all
/// <= 0" works for either vertex order without computing it first (lab 2 question 5). For a
/// concave polygon the result is only right where all edges happen to agree (extra question 2).
pub fn classify_point(poly: &[IVec2], p: IVec2) -> Result<PointClass, PolygonError> {
    // BEGIN SOLUTION
    // task: the point-polygon test with the edge equations: inside, on an edge or outside (lab 2, 4.2.3)
    // starter: missing!();
    // starter: let _ = (poly, p);
    // starter: Ok(PointClass::Outside)
    let (mut left, mut right, mut on) = (false, false, false);
    for e in edge_equations(poly)? {
        match e.eval(p).signum() {
            1 => left = true,
            -1 => right = true,
            _ => on = true,
        }
    }
    Ok(if left && right {
        PointClass::Outside
    } else if on {
        PointClass::OnEdge
    } else {
        PointClass::Inside
    })
    // END SOLUTION
}

/// One row of the convex fill as book 4.2.4 computes it (lab 2, questions on figure 2.1): where L
/// and D start, how many intersections with the row's line were computed, how often L and D moved,
/// and where they ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FillRow {
    /// The row, `y = y_p`.
    pub y: i32,
    /// L and D before any edge: the polygon's xmin and xmax (cut to the clip rectangle).
    pub start: (i32, i32),
    /// Intersections computed with the row's line: one per non-horizontal edge.
    pub intersections: usize,
    /// How many of them raised L (a left edge's intersection right of the L so far).
    pub l_raised: usize,
    /// How many of them lowered D (a right edge's intersection left of the D so far).
    pub d_lowered: usize,
    /// L and D after every edge: fragments `l..=d` are filled when `l <= d`.
    pub span: (i32, i32),
}

/// The convex scanline fill of book 4.2.4, row by row, with what each row computed. For each row
/// `y` from the lowest to the highest vertex, L starts at the polygon's xmin and D at its xmax;
/// the row's line is intersected with every non-horizontal edge, and a left edge's intersection
/// raises L where it lies right of it, a right edge's lowers D where it lies left of it. Which
/// edges are left depends on the vertex order: with y up, a counter-clockwise polygon has its
/// interior left of each edge, so its downward edges are the left ones; clockwise it is the upward
/// ones. Rows and columns outside `clip` are skipped (L and D start inside it).
///
/// Intersections are rounded inwards exactly (rational arithmetic), so the filled fragments are
/// exactly those [`classify_point`] calls `Inside` or `OnEdge` for a convex polygon. A concave
/// polygon (extra question 1) is filled wherever, within its rows, every left edge's line is to
/// the left and every right edge's line to the right: the intersection of the inner half-planes of
/// its non-horizontal edges, within the rows of its vertices (and their columns, which that
/// intersection never leaves). That is not the polygon itself: it misses the parts beyond a
/// notch, and may be empty.
pub fn fill_rows(
    poly: &[IVec2],
    clip: Option<ClipRect>,
    mut row: impl FnMut(FillRow),
) -> Result<(), PolygonError> {
    // BEGIN SOLUTION
    // task: the convex scanline fill: per row L and D from xmin and xmax, every non-horizontal edge intersected, L raised by the left edges and D lowered by the right ones, for either vertex order (lab 2, 4.2.4)
    // starter: missing!();
    // starter: let _ = (poly, clip, &mut row);
    // starter: Ok(())
    let left_edges_go_down = validate(poly)? == Orientation::CounterClockwise;
    let (mut x_from, mut x_to, mut y_from, mut y_to) = poly.iter().fold(
        (i32::MAX, i32::MIN, i32::MAX, i32::MIN),
        |(x0, x1, y0, y1), v| (x0.min(v.x), x1.max(v.x), y0.min(v.y), y1.max(v.y)),
    );
    if let Some(r) = clip {
        (x_from, x_to) = (x_from.max(r.xmin), x_to.min(r.xmax));
        (y_from, y_to) = (y_from.max(r.ymin), y_to.min(r.ymax));
    }
    for y in y_from..=y_to {
        let (mut l, mut d) = (i64::from(x_from), i64::from(x_to));
        let mut out = FillRow {
            y,
            start: (x_from, x_to),
            intersections: 0,
            l_raised: 0,
            d_lowered: 0,
            span: (x_from, x_to),
        };
        for (p, q) in edges(poly) {
            let dy = i64::from(q.y) - i64::from(p.y);
            if dy == 0 {
                // Horizontal edges lie at the lowest or highest row; the row range covers them.
                continue;
            }
            out.intersections += 1;
            // The edge's line meets row y at x = num / dy.
            let dx = i64::from(q.x) - i64::from(p.x);
            let num = i64::from(p.x) * dy + (i64::from(y) - i64::from(p.y)) * dx;
            let (num, den) = if dy < 0 { (-num, -dy) } else { (num, dy) };
            if (dy < 0) == left_edges_go_down {
                // Ceiling: the first column right of the line.
                let x = -(-num).div_euclid(den);
                if x > l {
                    (l, out.l_raised) = (x, out.l_raised + 1);
                }
            } else {
                // Floor: the last column left of the line.
                let x = num.div_euclid(den);
                if x < d {
                    (d, out.d_lowered) = (x, out.d_lowered + 1);
                }
            }
        }
        // A filled row has x_from <= L <= D <= x_to, all i32; an empty one (L > D) stays empty
        // when saturated to i32 (coordinates are within 2^24).
        let saturate = |x: i64| x.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32;
        out.span = (saturate(l), saturate(d));
        row(out);
    }
    Ok(())
    // END SOLUTION
}

/// The convex fill of [`fill_rows`]: fragments `L..=D` of each row are handed to `span(y, L, D)`
/// (only when `L <= D`).
pub fn fill_convex(
    poly: &[IVec2],
    clip: Option<ClipRect>,
    mut span: impl FnMut(i32, i32, i32),
) -> Result<(), PolygonError> {
    fill_rows(poly, clip, |r| {
        if r.span.0 <= r.span.1 {
            span(r.y, r.span.0, r.span.1);
        }
    })
}

/// The interior angle, in degrees, at the middle one of the last three vertices (lab 2 extra
/// task). The unsigned angle between the two edges is the interior one where the boundary turns
/// the polygon's way, and 360 minus it at a reflex vertex. `None` with fewer than three vertices
/// or when the middle vertex equals a neighbour.
pub fn interior_angle_deg(poly: &[IVec2]) -> Option<f64> {
    // BEGIN SOLUTION
    // task: the interior angle the last three vertices make (lab 2 extra task, 0.2 points)
    // starter: missing!();
    // starter: let _ = poly;
    // starter: None
    let &[a, b, c] = poly.last_chunk::<3>()?;
    if a == b || b == c {
        return None;
    }
    let (u, v) = (a.as_dvec2() - b.as_dvec2(), c.as_dvec2() - b.as_dvec2());
    // atan2 of |cross| and dot is accurate also near 0 and 180 degrees, unlike acos.
    let angle = u.perp_dot(v).abs().atan2(u.dot(v)).to_degrees();
    let turn = cross(a, b, c).signum();
    let reflex = match orientation(poly) {
        Orientation::CounterClockwise => turn < 0,
        Orientation::Clockwise => turn > 0,
        Orientation::Degenerate => false,
    };
    Some(if reflex { 360.0 - angle } else { angle })
    // END SOLUTION
}

/// Distance from `p` to the nearest vertex (lab 2 extra task), `None` for no vertices.
pub fn distance_to_nearest_vertex(poly: &[IVec2], p: Vec2) -> Option<f32> {
    // BEGIN SOLUTION
    // task: the distance from a fragment to the polygon's nearest vertex (lab 2 extra task, 0.3 points)
    // starter: missing!();
    // starter: let _ = (poly, p);
    // starter: None
    poly.iter()
        .map(|v| v.as_vec2().distance(p))
        .reduce(f32::min)
    // END SOLUTION
}

/// Distance from `p` to the nearest edge, as a segment, including the closing edge (lab 2 extra
/// task). `None` with fewer than two vertices.
pub fn distance_to_nearest_edge(poly: &[IVec2], p: Vec2) -> Option<f32> {
    // BEGIN SOLUTION
    // task: the distance from a fragment to the polygon's nearest edge (lab 2 extra task, 0.5 points)
    // starter: missing!();
    // starter: let _ = (poly, p);
    // starter: None
    if poly.len() < 2 {
        return None;
    }
    edges(poly)
        .map(|(a, b)| distance_to_segment(p, a.as_vec2(), b.as_vec2()))
        .reduce(f32::min)
    // END SOLUTION
}

/// Distance from `p` to the segment `a`-`b`: to the nearest point of the segment, which is the
/// foot of the perpendicular when it falls between the ends and the nearer end otherwise.
pub fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    // BEGIN SOLUTION
    // task: the distance from a fragment to the polygon's nearest edge (lab 2 extra task, 0.5 points)
    // starter: missing!();
    // starter: let _ = (p, a, b);
    // starter: 0.0
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    p.distance(a + ab * t)
    // END SOLUTION
}

/// Fills a convex polygon with `c` on `g` ([`fill_convex`] cut to the raster).
pub fn fill_polygon(g: &mut Grafika, poly: &[IVec2], c: Color) -> Result<(), PolygonError> {
    let bounds = ClipRect::from_size(g.width(), g.height());
    fill_convex(poly, Some(bounds), |y, x0, x1| g.fill_span(y, x0, x1, c))
}

/// Fills a convex polygon on `g` with a colour per fragment, `color(x, y)`, for shading by
/// distance.
pub fn fill_polygon_with(
    g: &mut Grafika,
    poly: &[IVec2],
    mut color: impl FnMut(i32, i32) -> Color,
) -> Result<(), PolygonError> {
    let bounds = ClipRect::from_size(g.width(), g.height());
    fill_convex(poly, Some(bounds), |y, x0, x1| {
        g.fill_span_with(y, x0, x1, &mut color)
    })
}

/// Draws the closed outline of `poly` on `g` with lab 1's Bresenham lines (one vertex gives a
/// point, two a segment), discarding fragments outside `clip`. Also draws a [`ClipRect`]'s border
/// via [`ClipRect::corners`].
pub fn draw_polygon_outline(g: &mut Grafika, poly: &[IVec2], c: Color, clip: Option<ClipRect>) {
    for (p, q) in edges(poly) {
        draw_line(g, p, q, c, clip);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    fn pts(v: &[(i32, i32)]) -> Vec<IVec2> {
        v.iter().map(|&(x, y)| IVec2::new(x, y)).collect()
    }

    fn square_ccw() -> Vec<IVec2> {
        pts(&[(0, 0), (10, 0), (10, 10), (0, 10)])
    }

    fn reversed(p: &[IVec2]) -> Vec<IVec2> {
        p.iter().rev().copied().collect()
    }

    #[test]
    fn orientation_from_signed_area() {
        let sq = square_ccw();
        assert_eq!(signed_area2(&sq), 200);
        assert_eq!(orientation(&sq), Orientation::CounterClockwise);
        assert_eq!(orientation(&reversed(&sq)), Orientation::Clockwise);
        assert_eq!(
            orientation(&pts(&[(0, 0), (1, 1), (5, 5)])),
            Orientation::Degenerate
        );
        assert_eq!(orientation(&sq[..2]), Orientation::Degenerate);
    }

    #[test]
    fn degenerate_polygons_are_errors() {
        let p = IVec2::new;
        assert_eq!(validate(&sq2()), Err(PolygonError::TooFewVertices(2)));
        assert_eq!(
            validate(&pts(&[(0, 0), (4, 0), (4, 0), (0, 4)])),
            Err(PolygonError::DuplicateVertex {
                index: 1,
                vertex: p(4, 0)
            })
        );
        assert_eq!(
            validate(&pts(&[(0, 0), (4, 0), (0, 4), (0, 0)])),
            Err(PolygonError::DuplicateVertex {
                index: 3,
                vertex: p(0, 0)
            })
        );
        assert_eq!(
            validate(&pts(&[(0, 0), (2, 2), (4, 4)])),
            Err(PolygonError::ZeroArea)
        );
        let far = pts(&[(i32::MIN, 0), (0, 0), (0, 5)]);
        assert_eq!(validate(&far), Err(PolygonError::OutOfRange(far[0])));
        assert!(classify_point(&[], p(0, 0)).is_err());
        assert!(fill_convex(&far, None, |_, _, _| panic!("filled")).is_err());
        assert!(fill_polygon(&mut Grafika::new(4, 4), &sq2(), Color::RED).is_err());
        assert!(!PolygonError::ZeroArea.to_string().is_empty());
    }

    fn sq2() -> Vec<IVec2> {
        pts(&[(0, 0), (1, 0)])
    }

    #[test]
    fn edge_equations_follow_the_manual() {
        let tri = pts(&[(1, 2), (5, 3), (2, 7)]);
        let eqs: Vec<_> = edge_equations(&tri).unwrap().collect();
        // a = y_i - y_(i+1), b = x_(i+1) - x_i, c = x_i y_(i+1) - x_(i+1) y_i.
        // Edge 0: (1,2) -> (5,3); edge 2: (2,7) -> (1,2).
        assert_eq!(
            eqs[0],
            EdgeEquation {
                a: -1,
                b: 4,
                c: -7 // 1 * 3 - 5 * 2
            }
        );
        assert_eq!(
            eqs[2],
            EdgeEquation {
                a: 5,
                b: -1,
                c: -3 // 2 * 2 - 1 * 7
            }
        );
        for (e, (p, q)) in eqs.iter().zip(edges(&tri)) {
            assert_eq!((e.eval(p), e.eval(q)), (0, 0));
            // The third vertex of a CCW triangle lies left of each edge.
            assert!(tri.iter().all(|&v| e.eval(v) >= 0));
        }
    }

    #[test]
    fn convexity_of_hand_made_polygons() {
        let sq = square_ccw();
        assert!(is_convex(&sq) && is_convex(&reversed(&sq)));
        let l_shape = pts(&[(0, 0), (10, 0), (10, 5), (5, 5), (5, 10), (0, 10)]);
        assert!(!is_convex(&l_shape) && !is_convex(&reversed(&l_shape)));
        let pentagram = pts(&[(0, 10), (6, -8), (-9, 3), (9, 3), (-6, -8)]);
        assert_ne!(orientation(&pentagram), Orientation::Degenerate);
        assert!(!is_convex(&pentagram));
        // A vertex in the middle of an edge keeps the polygon convex; a spike does not.
        assert!(is_convex(&pts(&[
            (0, 0),
            (5, 0),
            (10, 0),
            (10, 10),
            (0, 10)
        ])));
        assert!(!is_convex(&pts(&[
            (0, 0),
            (10, 0),
            (15, 0),
            (10, 0),
            (10, 10)
        ])));
        assert!(!is_convex(&sq2()));
    }

    #[test]
    fn adding_vertices_one_by_one() {
        let p = IVec2::new;
        assert!(would_stay_convex(&[], p(0, 0)));
        assert!(would_stay_convex(&[p(0, 0)], p(10, 0)));
        assert!(!would_stay_convex(&[p(0, 0)], p(0, 0)));
        assert!(would_stay_convex(&[p(0, 0), p(10, 0)], p(20, 0)));
        let tri = pts(&[(0, 0), (10, 0), (10, 10)]);
        assert!(would_stay_convex(&tri, p(0, 10)));
        assert!(!would_stay_convex(&tri, p(8, 3)));
        assert!(!would_stay_convex(&tri, p(10, 0)));
        // Folded back while collinear: caught by the first vertex off the line.
        let folded = pts(&[(0, 0), (10, 0), (5, 0)]);
        assert!(!would_stay_convex(&folded, p(5, 5)));
        assert!(!would_stay_convex(&tri, p(i32::MAX, i32::MIN)));
    }

    #[test]
    fn point_classification_for_both_orders() {
        let p = IVec2::new;
        for sq in [square_ccw(), reversed(&square_ccw())] {
            assert_eq!(classify_point(&sq, p(5, 5)), Ok(PointClass::Inside));
            assert_eq!(classify_point(&sq, p(0, 0)), Ok(PointClass::OnEdge));
            assert_eq!(classify_point(&sq, p(10, 4)), Ok(PointClass::OnEdge));
            assert_eq!(classify_point(&sq, p(11, 4)), Ok(PointClass::Outside));
            // On the line of an edge but past its end.
            assert_eq!(classify_point(&sq, p(15, 0)), Ok(PointClass::Outside));
            assert_eq!(
                classify_point(&sq, p(i32::MIN, i32::MAX)),
                Ok(PointClass::Outside)
            );
        }
    }

    fn fill_set(poly: &[IVec2], clip: Option<ClipRect>) -> BTreeSet<(i32, i32)> {
        let mut s = BTreeSet::new();
        let mut rows = BTreeSet::new();
        fill_convex(poly, clip, |y, x0, x1| {
            assert!(x0 <= x1 && rows.insert(y), "bad span {y}: {x0}..={x1}");
            s.extend((x0..=x1).map(|x| (x, y)));
        })
        .unwrap();
        s
    }

    #[test]
    fn fill_of_a_triangle_both_orders() {
        let tri = pts(&[(0, 0), (4, 0), (0, 4)]);
        let expected: BTreeSet<_> = (0..=4)
            .flat_map(|y| (0..=4 - y).map(move |x| (x, y)))
            .collect();
        assert_eq!(fill_set(&tri, None), expected);
        assert_eq!(fill_set(&reversed(&tri), None), expected);
        let clip = ClipRect::new(1, 1, 10, 10);
        let clipped: BTreeSet<_> = expected
            .iter()
            .copied()
            .filter(|&(x, y)| clip.contains(x, y))
            .collect();
        assert_eq!(fill_set(&tri, Some(clip)), clipped);
    }

    /// The worked case of the README's answers on figure 2.1: the quadrilateral (20, 16), (80, 16),
    /// (70, 76), (10, 66), counter-clockwise and reversed. L starts at xmin = 10, D at xmax = 80;
    /// every row computes three intersections (the bottom edge is horizontal); at y = 40 the lines
    /// meet the row at x = 76 (right edge), -146 (the top edge's line, far outside) and 15.2, so
    /// L is raised once, to 16, and D lowered once, to 76; at y = 70 the top edge raises L to 34
    /// and D is lowered to 71.
    #[test]
    fn fill_rows_of_the_worked_case() {
        let quad = pts(&[(20, 16), (80, 16), (70, 76), (10, 66)]);
        for poly in [quad.clone(), reversed(&quad)] {
            let mut rows = Vec::new();
            fill_rows(&poly, None, |r| rows.push(r)).unwrap();
            assert_eq!(rows.len(), 61, "rows 16..=76");
            assert!(rows
                .iter()
                .all(|r| r.start == (10, 80) && r.intersections == 3));
            let row = |y: i32| rows.iter().find(|r| r.y == y).copied();
            assert_eq!(
                row(40),
                Some(FillRow {
                    y: 40,
                    start: (10, 80),
                    intersections: 3,
                    l_raised: 1,
                    d_lowered: 1,
                    span: (16, 76),
                })
            );
            assert_eq!(
                row(70),
                Some(FillRow {
                    y: 70,
                    start: (10, 80),
                    intersections: 3,
                    l_raised: 1,
                    d_lowered: 1,
                    span: (34, 71),
                })
            );
            // With the program's clip, the raster, L and D still start at xmin and xmax; cut to a
            // narrower clip rectangle, inside it.
            for (clip, start) in [
                (ClipRect::new(0, 0, 96, 96), (10, 80)),
                (ClipRect::new(30, 0, 60, 96), (30, 60)),
            ] {
                let mut clipped = Vec::new();
                fill_rows(&poly, Some(clip), |r| clipped.push(r)).unwrap();
                assert!(clipped.iter().all(|r| r.start == start), "{clip:?}");
            }
        }
    }

    #[test]
    fn concave_fill_is_the_half_plane_intersection_and_does_not_panic() {
        let l_shape = pts(&[(0, 0), (10, 0), (10, 5), (5, 5), (5, 10), (0, 10)]);
        // Horizontal edges are skipped, so only the vertical edges x = 0 and x = 5 bound the rows
        // 0..=10: the upright bar is filled, above the inner step y = 5 too, and the foot
        // (x > 5) is not. That is not the kernel (x, y in 0..=5).
        let expected: BTreeSet<_> = (0..=10)
            .flat_map(|y| (0..=5).map(move |x| (x, y)))
            .collect();
        assert_eq!(fill_set(&l_shape, None), expected);
    }

    #[test]
    fn grafika_fill_and_outline() {
        let mut g = Grafika::new(12, 12);
        fill_polygon(&mut g, &square_ccw(), Color::RED).unwrap();
        assert_eq!(g.pixel(10, 10), Some(Color::RED));
        assert_eq!(g.pixel(11, 10), Some(Color::BLACK));
        let big = pts(&[(-50, -50), (50, -50), (50, 50), (-50, 50)]);
        fill_polygon_with(&mut g, &big, |x, y| Color::rgb(x as u8, y as u8, 0)).unwrap();
        assert_eq!(g.pixel(3, 7), Some(Color::rgb(3, 7, 0)));
        g.clear();
        draw_polygon_outline(
            &mut g,
            &ClipRect::new(2, 2, 6, 5).corners(),
            Color::GREEN,
            None,
        );
        assert_eq!(g.pixel(2, 2), Some(Color::GREEN));
        assert_eq!(g.pixel(6, 4), Some(Color::GREEN));
        assert_eq!(g.pixel(4, 4), Some(Color::BLACK));
        draw_polygon_outline(&mut g, &[IVec2::new(1, 1)], Color::BLUE, None);
        assert_eq!(g.pixel(1, 1), Some(Color::BLUE));
    }

    #[test]
    fn interior_angles() {
        let close = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() < 1e-9;
        assert!(close(
            interior_angle_deg(&pts(&[(0, 10), (0, 0), (10, 0)])),
            90.0
        ));
        assert!(close(
            interior_angle_deg(&pts(&[(0, 0), (10, 0), (0, 10)])),
            45.0
        ));
        assert!(close(
            interior_angle_deg(&pts(&[(10, 0), (0, 0), (-10, 0)])),
            180.0
        ));
        // The last three of an L-shape meet at its reflex corner.
        let l_shape = pts(&[(5, 10), (0, 10), (0, 0), (10, 0), (10, 5), (5, 5)]);
        assert!(close(
            interior_angle_deg(&[&l_shape[1..], &l_shape[..1]].concat()),
            270.0
        ));
        assert_eq!(interior_angle_deg(&sq2()), None);
        assert_eq!(interior_angle_deg(&pts(&[(0, 0), (1, 1), (1, 1)])), None);
    }

    #[test]
    fn distances_to_the_nearest_vertex() {
        let sq = square_ccw();
        let d = |p: (f32, f32)| Vec2::new(p.0, p.1);
        assert_eq!(distance_to_nearest_vertex(&sq, d((3.0, 4.0))), Some(5.0));
        assert_eq!(distance_to_nearest_vertex(&[], d((0.0, 0.0))), None);
    }

    #[test]
    fn distances_to_the_nearest_edge() {
        let sq = square_ccw();
        let d = |p: (f32, f32)| Vec2::new(p.0, p.1);
        assert_eq!(distance_to_nearest_edge(&sq, d((3.0, 4.0))), Some(3.0));
        assert_eq!(distance_to_nearest_edge(&sq, d((13.0, 14.0))), Some(5.0));
        assert_eq!(distance_to_nearest_edge(&sq[..1], d((0.0, 0.0))), None);
        assert_eq!(
            distance_to_segment(d((1.0, 1.0)), d((0.0, 0.0)), d((0.0, 0.0))),
            2f32.sqrt()
        );
    }

    /// Counter-clockwise convex hull (Andrew's monotone chain) without collinear vertices.
    fn hull(mut p: Vec<IVec2>) -> Vec<IVec2> {
        p.sort_by_key(|v| (v.x, v.y));
        p.dedup();
        let mut h: Vec<IVec2> = Vec::new();
        for pass in [p.clone(), p.into_iter().rev().collect()] {
            let start = h.len();
            for v in pass {
                while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], v) <= 0 {
                    h.pop();
                }
                h.push(v);
            }
            h.pop();
        }
        h
    }

    fn convex_polygon() -> impl Strategy<Value = Vec<IVec2>> {
        (
            prop::collection::vec((-40i32..40, -40i32..40), 3..16),
            any::<bool>(),
        )
            .prop_map(|(v, cw)| {
                let h = hull(pts(&v));
                if cw {
                    reversed(&h)
                } else {
                    h
                }
            })
            .prop_filter("hull needs three vertices", |h| h.len() >= 3)
    }

    proptest! {
        #[test]
        fn fill_equals_inside_or_on_edge(poly in convex_polygon()) {
            prop_assert!(is_convex(&poly));
            let filled = fill_set(&poly, None);
            for y in -42..=42 {
                for x in -42..=42 {
                    let class = classify_point(&poly, IVec2::new(x, y)).unwrap();
                    let f = filled.contains(&(x, y));
                    // Every filled fragment is inside or on an edge, every inside one is filled.
                    prop_assert!(!f || class != PointClass::Outside, "({x},{y}) filled, outside");
                    prop_assert!(class != PointClass::Inside || f, "({x},{y}) inside, unfilled");
                    prop_assert_eq!(f, class != PointClass::Outside);
                }
            }
        }

        #[test]
        fn adding_hull_vertices_in_order_stays_convex(poly in convex_polygon()) {
            for k in 0..poly.len() {
                prop_assert!(would_stay_convex(&poly[..k], poly[k]));
            }
        }

        #[test]
        fn clipped_fill_is_the_fill_restricted(
            poly in convex_polygon(),
            rx in -45i32..45, ry in -45i32..45, rw in -1i32..60, rh in -1i32..60,
        ) {
            let r = ClipRect::new(rx, ry, rx + rw, ry + rh);
            let restricted: BTreeSet<_> = fill_set(&poly, None)
                .into_iter()
                .filter(|&(x, y)| r.contains(x, y))
                .collect();
            prop_assert_eq!(fill_set(&poly, Some(r)), restricted);
        }
    }
}
