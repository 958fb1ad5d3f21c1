//! Line segments on the raster (lab 1, book 4.1): Bresenham with a floating-point and with an
//! integer decision variable, Xiaolin Wu's antialiased line, and a colour by line length.
//!
//! Every algorithm takes an optional [`ClipRect`]: with one, the algorithm itself tests each
//! fragment against the sub-region and discards those outside (the lab's per-fragment clipping),
//! so `plot` is never called outside it.

use crate::ClipRect;
use irg_core::glam::{IVec2, Vec2};
use irg_core::raster::{Color, Grafika};

/// Bresenham's algorithm with a floating-point decision variable, as the book derives it (4.1):
/// `yf` starts at -0.5, grows by the slope each step, and when it reaches 0 the minor coordinate
/// steps and `yf` drops by 1. Works in all eight octants by walking the axis with the larger
/// extent; both endpoints are plotted; the fragments do not depend on the endpoints' order.
pub fn bresenham_float(p0: IVec2, p1: IVec2, clip: Option<ClipRect>, plot: impl FnMut(i32, i32)) {
    // BEGIN SOLUTION
    // task: Bresenham's line with the float decision yf in all eight octants, discarding the fragments outside `clip` (lab 1, 1.2)
    // starter: missing!();
    // starter: let _ = (p0, p1, clip, plot);
    let walk = Walk::new(p0, p1);
    let slope = walk.len_minor as f64 / walk.len_major.max(1) as f64;
    let mut yf = -0.5;
    walk.run(clip, plot, || {
        yf += slope;
        if yf >= -FLOAT_TIE_EPSILON {
            yf -= 1.0;
            true
        } else {
            false
        }
    });
    // END SOLUTION
}

/// Bresenham's algorithm with integers only (lab 1 extra task): the float version multiplied by
/// `2 * dx`, so `yf = -0.5`, `+ dy/dx`, `- 1` become `e = -dx`, `+ 2 dy`, `- 2 dx`, and the test
/// `e >= 0` is exact. Lights exactly the fragments [`bresenham_float`] lights.
pub fn bresenham_int(p0: IVec2, p1: IVec2, clip: Option<ClipRect>, plot: impl FnMut(i32, i32)) {
    // BEGIN SOLUTION
    // task: Bresenham's line with integer variables only (lab 1 extra task, 0.3 points)
    // starter: missing!();
    // starter: let _ = (p0, p1, clip, plot);
    let walk = Walk::new(p0, p1);
    let (two_minor, two_major) = (2 * walk.len_minor, 2 * walk.len_major);
    let mut e = -walk.len_major;
    walk.run(clip, plot, || {
        e += two_minor;
        if e >= 0 {
            e -= two_major;
            true
        } else {
            false
        }
    });
    // END SOLUTION
}

/// Xiaolin Wu's antialiased line (lab 1 extra task). For each step along the major axis the ideal
/// line passes between two fragments of the minor axis; each gets the share of the line closer to
/// it as `coverage` in `(0, 1]`, so the staircase of Bresenham becomes a soft gradient. Fragment
/// centres are the integer points; the endpoint columns are not attenuated (no end-gap weighting),
/// and fragments with zero coverage are not plotted.
pub fn wu_line(p0: Vec2, p1: Vec2, clip: Option<ClipRect>, mut plot: impl FnMut(i32, i32, f32)) {
    // BEGIN SOLUTION
    // task: an antialiased line, Xiaolin Wu's: each fragment's coverage in (0, 1] (lab 1 extra task, 0.5 points)
    // starter: missing!();
    // starter: let _ = (p0, p1, clip, &mut plot);
    let steep = (p1.y - p0.y).abs() > (p1.x - p0.x).abs();
    // Work in (major, minor) coordinates so one loop serves all octants.
    let to_major_minor = |p: Vec2| if steep { Vec2::new(p.y, p.x) } else { p };
    let (mut a, mut b) = (to_major_minor(p0), to_major_minor(p1));
    if a.x > b.x {
        std::mem::swap(&mut a, &mut b);
    }
    let run = b.x - a.x;
    let gradient = if run > 0.0 { (b.y - a.y) / run } else { 0.0 };
    let mut emit = |major: i32, minor: i32, coverage: f32| {
        let (x, y) = if steep {
            (minor, major)
        } else {
            (major, minor)
        };
        if coverage > 0.0 && clip.is_none_or(|r| r.contains(x, y)) {
            plot(x, y, coverage);
        }
    };
    for major in (a.x.round() as i32)..=(b.x.round() as i32) {
        let minor = a.y + (major as f32 - a.x) * gradient;
        let below = minor.floor();
        let frac = minor - below;
        emit(major, below as i32, 1.0 - frac);
        emit(major, below as i32 + 1, frac);
    }
    // END SOLUTION
}

/// The colour of a line by its length (lab 1 extra task): the [`Color::ramp`] hue at
/// `length / max_length`, blue for short lines to red for lines of `max_length` or longer (for
/// example the raster's diagonal). A `max_length` that is not positive gives red.
pub fn length_color(p0: IVec2, p1: IVec2, max_length: f32) -> Color {
    // BEGIN SOLUTION
    // task: the colour of a line by the distance between its endpoints (lab 1 extra task, 0.2 points)
    // starter: missing!();
    // starter: let _ = (p0, p1, max_length);
    // starter: Color::BLUE
    let length = p0.as_vec2().distance(p1.as_vec2());
    let t = if max_length > 0.0 {
        length / max_length
    } else {
        1.0
    };
    Color::ramp(t)
    // END SOLUTION
}

/// Draws segment `p0`-`p1` in colour `c` on `g` with [`bresenham_float`], the lab's required
/// algorithm (so lab 2's edges need no extra task), discarding fragments outside `clip` (and, as
/// always, outside the raster).
pub fn draw_line(g: &mut Grafika, p0: IVec2, p1: IVec2, c: Color, clip: Option<ClipRect>) {
    bresenham_float(p0, p1, clip, |x, y| {
        g.set_pixel(x, y, c);
    });
}

/// Draws an antialiased segment on `g` with [`wu_line`], blending `c` over what is already there.
pub fn draw_line_aa(g: &mut Grafika, p0: Vec2, p1: Vec2, c: Color, clip: Option<ClipRect>) {
    wu_line(p0, p1, clip, |x, y, coverage| {
        g.blend_pixel(x, y, c, coverage);
    });
}

// BEGIN SOLUTION
// task: the helpers your Bresenham lines share, e.g. walking the longer axis in all eight octants (lab 1, 1.2)
/// Slack for the float decision `yf >= 0`. The slope `dy/dx` is not exact in binary, so after many
/// additions a tie (the ideal line passing exactly half-way between two fragments, which the
/// integer variant decides exactly) could go either way. The accumulated error stays far below
/// this and every non-tie is at least `1 / (2 dx)` away from zero, so both variants agree for
/// lines up to about a million fragments long.
const FLOAT_TIE_EPSILON: f64 = 1e-9;

/// One line prepared for walking: the endpoints are ordered so the walk always advances the
/// major axis (the one with the larger extent) forwards. Ordering by the major axis, not by
/// argument order, is what makes `p0 -> p1` and `p1 -> p0` light the same fragments: ties are
/// broken in the same direction either way.
struct Walk {
    start: IVec2,
    /// Unit step along the major axis.
    major: IVec2,
    /// Unit step (with sign) along the minor axis.
    minor: IVec2,
    /// Extent along the major axis (fragments - 1).
    len_major: i64,
    /// Extent along the minor axis, never more than `len_major`.
    len_minor: i64,
}

impl Walk {
    fn new(p0: IVec2, p1: IVec2) -> Walk {
        let dx = i64::from(p1.x) - i64::from(p0.x);
        let dy = i64::from(p1.y) - i64::from(p0.y);
        let x_major = dx.abs() >= dy.abs();
        let backwards = if x_major { dx < 0 } else { dy < 0 };
        let (start, dx, dy) = if backwards {
            (p1, -dx, -dy)
        } else {
            (p0, dx, dy)
        };
        let sign = |d: i64| d.signum() as i32;
        if x_major {
            Walk {
                start,
                major: IVec2::X,
                minor: IVec2::new(0, sign(dy)),
                len_major: dx,
                len_minor: dy.abs(),
            }
        } else {
            Walk {
                start,
                major: IVec2::Y,
                minor: IVec2::new(sign(dx), 0),
                len_major: dy,
                len_minor: dx.abs(),
            }
        }
    }

    /// Plots `len_major + 1` fragments; before each step `step_minor` says whether the minor
    /// coordinate advances too. Only this decision differs between the Bresenham variants.
    fn run(
        &self,
        clip: Option<ClipRect>,
        mut plot: impl FnMut(i32, i32),
        mut step_minor: impl FnMut() -> bool,
    ) {
        let mut p = self.start;
        let mut emit = |p: IVec2| {
            if clip.is_none_or(|r| r.contains(p.x, p.y)) {
                plot(p.x, p.y);
            }
        };
        emit(p);
        for _ in 0..self.len_major {
            if step_minor() {
                p += self.minor;
            }
            p += self.major;
            emit(p);
        }
    }
}

#[cfg(test)]
mod walk_tests {
    use super::*;

    #[test]
    fn extreme_endpoints_do_not_overflow_the_set_up() {
        // Walking such a line would take 2^32 steps; its set-up is what could overflow.
        let w = Walk::new(
            IVec2::new(i32::MAX, i32::MAX),
            IVec2::new(i32::MIN, i32::MIN),
        );
        assert_eq!(
            (w.start, w.len_major, w.len_minor),
            (IVec2::MIN, u32::MAX.into(), u32::MAX.into())
        );
    }
}
// END SOLUTION

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::{BTreeMap, BTreeSet};

    type Fragments = BTreeSet<(i32, i32)>;

    fn int_set(p0: IVec2, p1: IVec2, clip: Option<ClipRect>) -> Fragments {
        let mut s = Fragments::new();
        bresenham_int(p0, p1, clip, |x, y| {
            assert!(s.insert((x, y)), "({x}, {y}) plotted twice");
        });
        s
    }

    fn float_set(p0: IVec2, p1: IVec2, clip: Option<ClipRect>) -> Fragments {
        let mut s = Fragments::new();
        bresenham_float(p0, p1, clip, |x, y| {
            s.insert((x, y));
        });
        s
    }

    /// What a correct line is: one fragment per major-axis coordinate from end to end, each
    /// within half a fragment of the ideal line along the minor axis.
    fn assert_is_line(p0: IVec2, p1: IVec2, s: &Fragments) {
        assert!(s.contains(&(p0.x, p0.y)) && s.contains(&(p1.x, p1.y)));
        let d = p1 - p0;
        let x_major = d.x.abs() >= d.y.abs();
        assert_eq!(s.len() as i32, d.x.abs().max(d.y.abs()) + 1);
        for &(x, y) in s {
            let (major, minor, m0, n0, dm, dn) = if x_major {
                (x, y, p0.x, p0.y, d.x, d.y)
            } else {
                (y, x, p0.y, p0.x, d.y, d.x)
            };
            let slope = if dm == 0 { 0.0 } else { dn as f64 / dm as f64 };
            let ideal = n0 as f64 + (major - m0) as f64 * slope;
            assert!(
                (minor as f64 - ideal).abs() <= 0.5 + 1e-9,
                "({x},{y}) off the line"
            );
        }
    }

    /// A direction into each of the eight octants, along each axis and each diagonal, and none.
    const DIRECTIONS: [(i32, i32); 17] = [
        (7, 3),
        (3, 7),
        (-3, 7),
        (-7, 3),
        (-7, -3),
        (-3, -7),
        (3, -7),
        (7, -3),
        (5, 0),
        (0, 5),
        (-5, 0),
        (0, -5),
        (4, 4),
        (-4, 4),
        (-4, -4),
        (4, -4),
        (0, 0),
    ];

    #[test]
    fn float_line_in_all_eight_octants_and_axes() {
        let o = IVec2::new(3, -2);
        for d in DIRECTIONS {
            let p1 = o + IVec2::from(d);
            assert_is_line(o, p1, &float_set(o, p1, None));
        }
    }

    #[test]
    fn integer_line_in_all_eight_octants_and_axes() {
        let o = IVec2::new(3, -2);
        for d in DIRECTIONS {
            let p1 = o + IVec2::from(d);
            assert_is_line(o, p1, &int_set(o, p1, None));
        }
    }

    fn set(v: &[(i32, i32)]) -> Fragments {
        v.iter().copied().collect()
    }

    #[test]
    fn known_fragments_of_the_float_line() {
        let p = IVec2::new;
        // The manual's question 1.2(b): a steep line from (0,0) to (4,12) has 13 fragments.
        assert_eq!(float_set(p(0, 0), p(4, 12), None).len(), 13);
        // A tie at x = 1 (exactly half-way) steps up, in both directions.
        let tie = set(&[(0, 0), (1, 1), (2, 1)]);
        assert_eq!(float_set(p(0, 0), p(2, 1), None), tie);
        assert_eq!(float_set(p(2, 1), p(0, 0), None), tie);
        assert_eq!(
            float_set(p(0, 0), p(5, 2), None),
            set(&[(0, 0), (1, 0), (2, 1), (3, 1), (4, 2), (5, 2)])
        );
    }

    #[test]
    fn known_fragments_of_the_integer_line() {
        let p = IVec2::new;
        assert_eq!(int_set(p(0, 0), p(4, 12), None).len(), 13);
        let tie = set(&[(0, 0), (1, 1), (2, 1)]);
        assert_eq!(int_set(p(0, 0), p(2, 1), None), tie);
        assert_eq!(int_set(p(2, 1), p(0, 0), None), tie);
    }

    #[test]
    fn extreme_endpoints_do_not_overflow() {
        let (from, to) = (
            IVec2::new(i32::MAX - 3, i32::MIN),
            IVec2::new(i32::MAX, i32::MIN + 1),
        );
        assert_eq!(float_set(from, to, None).len(), 4);
        assert_eq!(int_set(from, to, None).len(), 4);
    }

    #[test]
    fn clipped_line_never_leaves_the_region() {
        let r = ClipRect::new(2, 2, 5, 5);
        let inside: Fragments = (2..=5).map(|i| (i, i)).collect();
        let (p0, p1) = (IVec2::new(0, 0), IVec2::new(9, 9));
        assert_eq!(float_set(p0, p1, Some(r)), inside);
        assert!(float_set(p0, p1, Some(ClipRect::new(1, 1, 0, 0))).is_empty());
    }

    #[test]
    fn clipped_integer_line_never_leaves_the_region() {
        let r = ClipRect::new(2, 2, 5, 5);
        let s = int_set(IVec2::new(0, 0), IVec2::new(9, 9), Some(r));
        assert_eq!(s, (2..=5).map(|i| (i, i)).collect());
        assert!(int_set(
            IVec2::new(0, 0),
            IVec2::new(9, 9),
            Some(ClipRect::new(1, 1, 0, 0))
        )
        .is_empty());
    }

    #[test]
    fn wu_horizontal_and_diagonal_are_solid() {
        let mut seen = Vec::new();
        wu_line(Vec2::new(0.0, 2.0), Vec2::new(4.0, 2.0), None, |x, y, c| {
            seen.push((x, y, c))
        });
        assert_eq!(seen, (0..=4).map(|x| (x, 2, 1.0)).collect::<Vec<_>>());
        seen.clear();
        wu_line(Vec2::new(3.0, 3.0), Vec2::new(0.0, 0.0), None, |x, y, c| {
            seen.push((x, y, c))
        });
        assert_eq!(seen, (0..=3).map(|i| (i, i, 1.0)).collect::<Vec<_>>());
    }

    #[test]
    fn wu_splits_coverage_between_two_fragments() {
        let mut cover = BTreeMap::new();
        wu_line(Vec2::new(0.0, 0.0), Vec2::new(1.0, 4.0), None, |x, y, c| {
            cover.insert((x, y), c);
        });
        // Steep: at y = 2 the line is at x = 0.5, shared equally.
        assert!((cover[&(0, 2)] - 0.5).abs() < 1e-6);
        assert!((cover[&(1, 2)] - 0.5).abs() < 1e-6);
        assert!((cover[&(0, 1)] - 0.75).abs() < 1e-6);
    }

    #[test]
    fn grafika_lines() {
        let mut g = Grafika::new(10, 10);
        draw_line(
            &mut g,
            IVec2::new(-5, 3),
            IVec2::new(20, 3),
            Color::BLUE,
            None,
        );
        assert!((0..10).all(|x| g.pixel(x, 3) == Some(Color::BLUE)));
        draw_line(
            &mut g,
            IVec2::new(0, 5),
            IVec2::new(9, 5),
            Color::RED,
            Some(ClipRect::new(2, 0, 4, 9)),
        );
        assert_eq!(g.pixel(1, 5), Some(Color::BLACK));
        assert_eq!(g.pixel(2, 5), Some(Color::RED));
        assert_eq!(g.pixel(5, 5), Some(Color::BLACK));
    }

    #[test]
    fn grafika_antialiased_line() {
        let mut g = Grafika::new(10, 10);
        draw_line_aa(
            &mut g,
            Vec2::new(0.0, 7.5),
            Vec2::new(9.0, 7.5),
            Color::WHITE,
            None,
        );
        assert_eq!(g.pixel(4, 7), Some(Color::rgb(128, 128, 128)));
        assert_eq!(g.pixel(4, 8), Some(Color::rgb(128, 128, 128)));
    }

    #[test]
    fn length_colours() {
        let o = IVec2::ZERO;
        assert_eq!(length_color(o, o, 10.0), Color::BLUE);
        assert_eq!(length_color(o, IVec2::new(6, 8), 10.0), Color::RED);
        assert_eq!(length_color(o, IVec2::new(0, 5), 10.0), Color::GREEN);
        assert_eq!(length_color(o, IVec2::new(0, 5), 0.0), Color::RED);
    }

    fn point(range: i32) -> impl Strategy<Value = IVec2> {
        (-range..range, -range..range).prop_map(|(x, y)| IVec2::new(x, y))
    }

    proptest! {
        #[test]
        fn float_line_is_a_correct_line(p0 in point(200), p1 in point(200)) {
            assert_is_line(p0, p1, &float_set(p0, p1, None));
        }

        #[test]
        fn integer_line_is_a_correct_line(p0 in point(200), p1 in point(200)) {
            assert_is_line(p0, p1, &int_set(p0, p1, None));
        }

        #[test]
        fn float_and_integer_agree(p0 in point(2000), p1 in point(2000)) {
            prop_assert_eq!(float_set(p0, p1, None), int_set(p0, p1, None));
        }

        #[test]
        fn reversed_endpoints_give_the_same_float_fragments(p0 in point(500), p1 in point(500)) {
            prop_assert_eq!(float_set(p0, p1, None), float_set(p1, p0, None));
        }

        #[test]
        fn reversed_endpoints_give_the_same_integer_fragments(p0 in point(500), p1 in point(500)) {
            prop_assert_eq!(int_set(p0, p1, None), int_set(p1, p0, None));
        }

        #[test]
        fn discarding_equals_the_unclipped_line_restricted(
            p0 in point(100), p1 in point(100),
            rx in -60i32..60, ry in -60i32..60, rw in -1i32..80, rh in -1i32..80,
        ) {
            let r = ClipRect::new(rx, ry, rx + rw, ry + rh);
            let restricted = |s: Fragments| -> Fragments {
                s.into_iter().filter(|&(x, y)| r.contains(x, y)).collect()
            };
            prop_assert_eq!(float_set(p0, p1, Some(r)), restricted(float_set(p0, p1, None)));
        }

        #[test]
        fn integer_discarding_equals_the_unclipped_line_restricted(
            p0 in point(100), p1 in point(100),
            rx in -60i32..60, ry in -60i32..60, rw in -1i32..80, rh in -1i32..80,
        ) {
            let r = ClipRect::new(rx, ry, rx + rw, ry + rh);
            let restricted = |s: Fragments| -> Fragments {
                s.into_iter().filter(|&(x, y)| r.contains(x, y)).collect()
            };
            prop_assert_eq!(int_set(p0, p1, Some(r)), restricted(int_set(p0, p1, None)));
        }

        #[test]
        fn wu_coverage_is_a_fraction_and_sums_to_one(
            x0 in -50.0f32..50.0, y0 in -50.0f32..50.0, x1 in -50.0f32..50.0, y1 in -50.0f32..50.0,
        ) {
            let steep = (y1 - y0).abs() > (x1 - x0).abs();
            let mut per_step: BTreeMap<i32, f32> = BTreeMap::new();
            wu_line(Vec2::new(x0, y0), Vec2::new(x1, y1), None, |x, y, c| {
                assert!(c > 0.0 && c <= 1.0);
                *per_step.entry(if steep { y } else { x }).or_default() += c;
            });
            prop_assert!(!per_step.is_empty());
            for total in per_step.values() {
                prop_assert!((total - 1.0).abs() < 1e-4);
            }
        }
    }
}
