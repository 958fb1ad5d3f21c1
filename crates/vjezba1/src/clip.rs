//! Clipping to a rectangular sub-region ("odsijecanje", lab 1): the rectangle, the lab's
//! centred half-size sub-region, the per-fragment test the line algorithms discard with, and
//! Cohen-Sutherland clipping of a segment's endpoints (extra task, book 8.8).

use irg_core::glam::IVec2;

/// An axis-aligned rectangle of fragments, both corners inclusive. Empty when `xmin > xmax` or
/// `ymin > ymax`; an empty rectangle contains nothing and clips everything away.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ClipRect {
    /// Leftmost column inside.
    pub xmin: i32,
    /// Bottom row inside.
    pub ymin: i32,
    /// Rightmost column inside.
    pub xmax: i32,
    /// Top row inside.
    pub ymax: i32,
}

impl ClipRect {
    /// The rectangle from `(xmin, ymin)` to `(xmax, ymax)`, inclusive.
    pub const fn new(xmin: i32, ymin: i32, xmax: i32, ymax: i32) -> ClipRect {
        ClipRect {
            xmin,
            ymin,
            xmax,
            ymax,
        }
    }

    /// All fragments of a `width x height` raster: `(0, 0)` to `(width - 1, height - 1)`.
    pub fn from_size(width: u32, height: u32) -> ClipRect {
        ClipRect::new(0, 0, last_index(width, 0), last_index(height, 0))
    }

    /// The lab 1 sub-region: half the raster's width and half its height, centred in it.
    pub fn centred_half(width: u32, height: u32) -> ClipRect {
        // BEGIN SOLUTION
        // task: the sub-region of half the window's width and height, centred in it (lab 1, 1.2)
        // starter: missing!();
        // starter: ClipRect::from_size(width, height)
        let (x0, y0) = (width / 4, height / 4);
        let to_i32 = |v: u32| i32::try_from(v).unwrap_or(i32::MAX);
        ClipRect::new(
            to_i32(x0),
            to_i32(y0),
            last_index(width / 2, x0),
            last_index(height / 2, y0),
        )
        // END SOLUTION
    }

    /// True when the rectangle holds no fragment.
    pub fn is_empty(&self) -> bool {
        self.xmin > self.xmax || self.ymin > self.ymax
    }

    /// Whether fragment `(x, y)` lies inside (the edges count as inside). This is the
    /// per-fragment test the lab's Bresenham uses to discard fragments outside the sub-region.
    pub fn contains(&self, x: i32, y: i32) -> bool {
        (self.xmin..=self.xmax).contains(&x) && (self.ymin..=self.ymax).contains(&y)
    }

    /// The four corners, counter-clockwise from the bottom-left: draw them as a closed polygon
    /// outline to show the sub-region's green border.
    pub fn corners(&self) -> [IVec2; 4] {
        [
            IVec2::new(self.xmin, self.ymin),
            IVec2::new(self.xmax, self.ymin),
            IVec2::new(self.xmax, self.ymax),
            IVec2::new(self.xmin, self.ymax),
        ]
    }

    /// Cohen-Sutherland clipping (book 8.8): the part of segment `p0`-`p1` inside the rectangle,
    /// as new endpoints in the same order, or `None` when nothing of it is inside.
    ///
    /// Fragment centres are the integer points, so the segment is clipped against the rectangle
    /// of centres `[xmin, xmax] x [ymin, ymax]`; intersections are computed in floating point and
    /// only the final endpoints are rounded to fragments (a value in `[xmin, xmax]` rounds into
    /// it, so the result always lies inside). A Bresenham line between the rounded endpoints may
    /// light a slightly different fragment near the border than the unclipped line with
    /// per-fragment discarding, because rounding moves the endpoint off the original line by up to
    /// half a fragment; and a segment that only grazes a corner fragment may be rejected here while
    /// per-fragment discarding keeps that fragment.
    pub fn cohen_sutherland(&self, p0: IVec2, p1: IVec2) -> Option<(IVec2, IVec2)> {
        // BEGIN SOLUTION
        // task: Cohen-Sutherland clipping of a segment to the rectangle (lab 1 extra task, book 8.8)
        // starter: missing!();
        // starter: let _ = (p0, p1);
        // starter: None
        if self.is_empty() {
            return None;
        }
        let (mut a, mut b) = (p0.as_dvec2(), p1.as_dvec2());
        let (mut code_a, mut code_b) = (self.outcode(a), self.outcode(b));
        for _ in 0..MAX_CLIP_STEPS {
            if code_a | code_b == 0 {
                return Some((round(a), round(b)));
            }
            if code_a & code_b != 0 {
                // Both ends beyond the same side: the segment cannot cross the rectangle.
                return None;
            }
            if code_a != 0 {
                a = self.move_to_side(a, b, code_a);
                code_a = self.outcode(a);
            } else {
                b = self.move_to_side(b, a, code_b);
                code_b = self.outcode(b);
            }
        }
        None
        // END SOLUTION
    }
}

// BEGIN SOLUTION
// task: Cohen-Sutherland clipping of a segment to the rectangle (lab 1 extra task, book 8.8)
use irg_core::glam::DVec2;

/// Cohen-Sutherland outcode bits (book 8.8): on which sides of the rectangle a point lies.
const LEFT: u8 = 1;
const RIGHT: u8 = 2;
const BOTTOM: u8 = 4;
const TOP: u8 = 8;

/// In exact arithmetic an endpoint moves onto each of the four sides at most once; float rounding
/// can land a hair outside a side and repeat that side's move, so twice that for both endpoints
/// is a bound that is never reached in practice and only keeps the loop finite.
const MAX_CLIP_STEPS: usize = 16;

impl ClipRect {
    fn outcode(&self, p: DVec2) -> u8 {
        let mut code = 0;
        if p.x < f64::from(self.xmin) {
            code |= LEFT;
        } else if p.x > f64::from(self.xmax) {
            code |= RIGHT;
        }
        if p.y < f64::from(self.ymin) {
            code |= BOTTOM;
        } else if p.y > f64::from(self.ymax) {
            code |= TOP;
        }
        code
    }

    /// Moves `p` (outside on the sides in `code`) along the segment towards `q` onto one of those
    /// sides. `q` is not beyond that side (else the segment was rejected), so the divisor is never
    /// zero.
    fn move_to_side(&self, p: DVec2, q: DVec2, code: u8) -> DVec2 {
        let d = q - p;
        if code & (LEFT | RIGHT) != 0 {
            let x = f64::from(if code & LEFT != 0 {
                self.xmin
            } else {
                self.xmax
            });
            DVec2::new(x, p.y + d.y * (x - p.x) / d.x)
        } else {
            let y = f64::from(if code & BOTTOM != 0 {
                self.ymin
            } else {
                self.ymax
            });
            DVec2::new(p.x + d.x * (y - p.y) / d.y, y)
        }
    }
}

fn round(p: DVec2) -> IVec2 {
    IVec2::new(p.x.round() as i32, p.y.round() as i32)
}
// END SOLUTION

/// The last index of `len` fragments starting at `start` (`start - 1` when `len` is 0).
fn last_index(len: u32, start: u32) -> i32 {
    let last = i64::from(start) + i64::from(len) - 1;
    last.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
}

#[cfg(test)]
mod tests {
    use super::*;
    use irg_core::glam::DVec2;
    use proptest::prelude::*;

    /// Distance from `p` to the segment `a`-`b`: to the nearer end where the foot of the
    /// perpendicular falls outside the segment (or the segment is a point), else to the foot.
    fn distance_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
        if a == b {
            return p.distance(a);
        }
        let t = ((p - a).dot(b - a) / a.distance_squared(b)).clamp(0.0, 1.0);
        p.distance(a.lerp(b, t))
    }

    #[test]
    fn contains_is_inclusive() {
        let r = ClipRect::new(2, 3, 5, 7);
        assert!(r.contains(2, 3) && r.contains(5, 7) && r.contains(4, 4));
        assert!(!r.contains(1, 3) && !r.contains(6, 7) && !r.contains(2, 8) && !r.contains(2, 2));
        let empty = ClipRect::new(1, 1, 0, 5);
        assert!(empty.is_empty() && !empty.contains(0, 1) && !empty.contains(1, 1));
    }

    #[test]
    fn sizes_and_centred_half() {
        assert_eq!(ClipRect::from_size(80, 60), ClipRect::new(0, 0, 79, 59));
        assert!(ClipRect::from_size(0, 60).is_empty());
        assert_eq!(
            ClipRect::centred_half(100, 80),
            ClipRect::new(25, 20, 74, 59)
        );
        assert_eq!(ClipRect::centred_half(10, 6), ClipRect::new(2, 1, 6, 3));
        assert!(ClipRect::centred_half(1, 1).is_empty());
        let c = ClipRect::new(1, 2, 3, 4).corners();
        assert_eq!(c[0], IVec2::new(1, 2));
        assert_eq!(c[2], IVec2::new(3, 4));
    }

    #[test]
    fn cohen_sutherland_known_cases() {
        let r = ClipRect::new(0, 0, 10, 10);
        let p = |x, y| IVec2::new(x, y);
        assert_eq!(
            r.cohen_sutherland(p(1, 2), p(3, 4)),
            Some((p(1, 2), p(3, 4)))
        );
        assert_eq!(
            r.cohen_sutherland(p(-5, 5), p(15, 5)),
            Some((p(0, 5), p(10, 5)))
        );
        assert_eq!(
            r.cohen_sutherland(p(5, 20), p(5, -20)),
            Some((p(5, 10), p(5, 0)))
        );
        assert_eq!(
            r.cohen_sutherland(p(-5, -5), p(15, 15)),
            Some((p(0, 0), p(10, 10)))
        );
        assert_eq!(r.cohen_sutherland(p(-5, 0), p(-1, 10)), None);
        // Crosses the outcode regions without touching the rectangle.
        assert_eq!(r.cohen_sutherland(p(-5, 8), p(3, 20)), None);
        assert_eq!(
            ClipRect::new(1, 1, 0, 0).cohen_sutherland(p(0, 0), p(1, 1)),
            None
        );
    }

    proptest! {
        #[test]
        fn cohen_sutherland_output_is_inside_and_on_the_segment(
            x0 in -300i32..300, y0 in -300i32..300, x1 in -300i32..300, y1 in -300i32..300,
            rx in -100i32..100, ry in -100i32..100, rw in 0i32..150, rh in 0i32..150,
        ) {
            let r = ClipRect::new(rx, ry, rx + rw, ry + rh);
            let (p0, p1) = (IVec2::new(x0, y0), IVec2::new(x1, y1));
            if let Some((a, b)) = r.cohen_sutherland(p0, p1) {
                prop_assert!(r.contains(a.x, a.y) && r.contains(b.x, b.y));
                // Rounding moves an endpoint by at most half a fragment per axis.
                for e in [a, b] {
                    let d = distance_to_segment(e.as_dvec2(), p0.as_dvec2(), p1.as_dvec2());
                    prop_assert!(d <= 0.7072, "{e} is {d} away from the segment");
                }
            }
            if r.contains(x0, y0) && r.contains(x1, y1) {
                prop_assert_eq!(r.cohen_sutherland(p0, p1), Some((p0, p1)));
            }
        }
    }
}
