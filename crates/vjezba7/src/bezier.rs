//! Bezier curves of lab 7 (book chapter 7.3): the approximating curve by Bernstein polynomials
//! (formulas 7.7 and 7.8) and by de Casteljau's construction, and the interpolating curve whose
//! control polygon is found by inverting the Bernstein matrix (7.3.2, formula 7.17).
//!
//! Every curve is parameterised over `t` in `[0, 1]`; a `t` outside is clamped (an animation that
//! overshoots its last frame stays at the end point) and a NaN `t` gives `None`. A curve needs at
//! least two control points.
//!
//! What the lab asks is in solution regions: the Bernstein weights and the point of the curve, the
//! uniform samples, the interpolating cubic's control polygon, and the extras' tangent and n-point
//! curve. [`bezier_de_casteljau`] is not a task: it is the independent construction the tests
//! compare the Bernstein form with.

use irg_core::glam::{DVec3, Vec3};

/// Why a Bezier control polygon cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BezierError {
    /// The curve needs more points than it was given.
    #[error("at least {needed} points are needed, {found} were given")]
    TooFewPoints {
        /// Minimum number of points.
        needed: usize,
        /// Number of points passed.
        found: usize,
    },
    /// A point held NaN or infinity.
    #[error("the input contains NaN or infinity; check the model or the computation producing it")]
    NonFinite,
    /// The linear system of the n-point interpolating curve has no unique solution.
    #[error(transparent)]
    Solve(#[from] primjer_glm::SolveError),
}

/// The Bernstein weights `b_{i,n}(t) = C(n, i) t^i (1 - t)^(n - i)` for `i = 0..=n` (formula 7.8),
/// in f64 with the binomial coefficient built multiplicatively, `C(n, i+1) = C(n, i) (n - i)/(i + 1)`,
/// so no factorial overflows: 25 points (C(24, 12) ~ 2.7e6) are far from f64's limits. Public, as
/// the weights the curve, its tangent and both interpolating systems are built from.
pub fn bernstein_weights(degree: usize, t: f64) -> impl Iterator<Item = f64> {
    // BEGIN SOLUTION
    // task: the Bernstein polynomials b_{i,n}(t) = C(n, i) t^i (1 - t)^(n - i), i = 0..=n (7.2, formula 7.8)
    // starter: missing!();
    // starter: let _ = (degree, t);
    // starter: std::iter::empty()
    let s = 1.0 - t;
    (0..=degree).scan(1.0f64, move |binom, i| {
        let w = *binom * t.powi(i as i32) * s.powi((degree - i) as i32);
        *binom *= (degree - i) as f64 / (i + 1) as f64;
        Some(w)
    })
    // END SOLUTION
}

/// The clamped parameter, or `None` when the curve cannot be evaluated.
fn parameter(control: &[Vec3], t: f32) -> Option<f64> {
    (control.len() >= 2 && !t.is_nan()).then(|| f64::from(t.clamp(0.0, 1.0)))
}

/// `Some(p)` in f32 when finite: NaN or infinite control points yield `None`, never NaN output.
fn finite(p: DVec3) -> Option<Vec3> {
    let p = p.as_vec3();
    p.is_finite().then_some(p)
}

/// Point `p(t) = sum_i r_i b_{i,n}(t)` of the approximating Bezier curve with control polygon
/// `control` (formula 7.7, the weights of 7.8), the evaluation lab 7 asks for.
///
/// Returns `None` for fewer than two control points, a NaN `t` or non-finite control points.
pub fn bezier_bernstein(control: &[Vec3], t: f32) -> Option<Vec3> {
    let t = parameter(control, t)?;
    // BEGIN SOLUTION
    // task: the point p(t) = sum of r_i b_{i,n}(t) of the approximating Bezier curve, None when not finite (7.2, formula 7.7)
    // starter: missing!();
    // starter: let _ = (control, t);
    // starter: None
    let sum = control
        .iter()
        .zip(bernstein_weights(control.len() - 1, t))
        .fold(DVec3::ZERO, |acc, (r, w)| acc + r.as_dvec3() * w);
    finite(sum)
    // END SOLUTION
}

/// The same point as [`bezier_bernstein`] by de Casteljau's construction: repeated linear
/// interpolation between neighbouring control points, which only forms convex combinations and so
/// stays accurate for any number of points. Allocates one copy of the control polygon.
pub fn bezier_de_casteljau(control: &[Vec3], t: f32) -> Option<Vec3> {
    let t = parameter(control, t)?;
    let mut pts: Vec<DVec3> = control.iter().map(|p| p.as_dvec3()).collect();
    for level in (1..pts.len()).rev() {
        for i in 0..level {
            pts[i] = pts[i].lerp(pts[i + 1], t);
        }
    }
    finite(pts[0])
}

/// Derivative `p'(t) = n sum_{i<n} (r_{i+1} - r_i) b_{i,n-1}(t)` of the curve, the direction of
/// travel for a camera that looks along the curve (lab 7's first extra task). Its length is the
/// speed in units per unit of `t`; it is zero where control points coincide, so normalise with
/// `normalize_or_zero`/`try_normalize`. `None` in the same cases as [`bezier_bernstein`].
pub fn bezier_tangent(control: &[Vec3], t: f32) -> Option<Vec3> {
    let t = parameter(control, t)?;
    // BEGIN SOLUTION
    // task: the tangent p'(t) = n sum of (r_{i+1} - r_i) b_{i,n-1}(t), exact instead of two nearby points (7.2, extra task 1: look along the tangent, 0.5 points)
    // starter: missing!();
    // starter: let _ = (control, t);
    // starter: None
    let n = control.len() - 1;
    let sum = control
        .windows(2)
        .zip(bernstein_weights(n - 1, t))
        .fold(DVec3::ZERO, |acc, (pair, w)| {
            acc + (pair[1] - pair[0]).as_dvec3() * w
        });
    finite(sum * n as f64)
    // END SOLUTION
}

/// `n_points` points of the approximating curve at uniformly spaced parameters `t = i / (n - 1)`
/// (lab 7: for four points, `t = 0/3, 1/3, 2/3, 3/3`), ready for `GL_LINE_STRIP`. One point gives
/// the start of the curve. Empty when the curve cannot be evaluated (see [`bezier_bernstein`]).
pub fn sample_uniform(control: &[Vec3], n_points: usize) -> Vec<Vec3> {
    // BEGIN SOLUTION
    // task: n points of the curve at uniform t = i / (n - 1), e.g. t = 0/3, 1/3, 2/3, 3/3 for four (7.2)
    // starter: missing!();
    // starter: let _ = (control, n_points);
    // starter: Vec::new()
    let steps = n_points.saturating_sub(1).max(1) as f32;
    (0..n_points)
        .map_while(|i| bezier_bernstein(control, i as f32 / steps))
        .collect()
    // END SOLUTION
}

/// Control polygon `r_0..r_3` of the cubic Bezier curve that passes through `p_0..p_3` at
/// `t = 0, 1/3, 2/3, 1` (book 7.3.2): the four conditions `p_k = sum_i b_{i,3}(k/3) r_i` form the
/// 4x4 Bernstein matrix `B`, and `R = B^-1 P` (formula 7.17), one coordinate at a time. This is the
/// 4x4 case glm handles, as lab 7 says; [`interpolating_control_n`] takes any number of points.
///
/// `B` depends only on the parameters, never on the points, so it is always invertible; identical
/// points just give a degenerate (constant or straight) curve.
///
/// # Errors
/// [`BezierError::NonFinite`] when a point is NaN or infinite.
pub fn interpolating_cubic_control(p: [Vec3; 4]) -> Result<[Vec3; 4], BezierError> {
    if !p.iter().all(|v| v.is_finite()) {
        return Err(BezierError::NonFinite);
    }
    // BEGIN SOLUTION
    // task: the control polygon R = B^-1 P of the cubic through the four points at t = 0, 1/3, 2/3, 1 (7.2, book 7.3.2, formula 7.17)
    // starter: missing!();
    // starter: Ok(p)
    // Row k holds b_{0..3,3}(k/3); glam takes columns, hence the transpose.
    let rows = [0.0, 1.0, 2.0, 3.0].map(|k: f64| {
        let mut row = [0.0f32; 4];
        for (cell, w) in row.iter_mut().zip(bernstein_weights(3, k / 3.0)) {
            *cell = w as f32;
        }
        row
    });
    let inverse = irg_core::glam::Mat4::from_cols_array_2d(&rows)
        .transpose()
        .inverse();
    let [x, y, z] =
        [0, 1, 2].map(|axis| inverse * irg_core::glam::Vec4::from_array(p.map(|v| v[axis])));
    Ok([0, 1, 2, 3].map(|i| Vec3::new(x[i], y[i], z[i])))
    // END SOLUTION
}

/// Control polygon of the Bezier curve of degree `n - 1` through all `n` points, point `k` at
/// `t = k / (n - 1)` (lab 7's extra task): the n x n Bernstein system is solved with
/// [`primjer_glm::solve_n`] for each coordinate, the library the manual suggests (Armadillo in the
/// C++ template) because glm stops at 4x4.
///
/// High degrees interpolate exactly but oscillate between the points (and the system's condition
/// grows with n), which is why the lab's main task uses only the last four points.
///
/// # Errors
/// [`BezierError::TooFewPoints`] for fewer than two points, [`BezierError::NonFinite`] for a NaN
/// or infinite point, [`BezierError::Solve`] should the system be singular.
pub fn interpolating_control_n(points: &[Vec3]) -> Result<Vec<Vec3>, BezierError> {
    let n = points.len();
    if n < 2 {
        return Err(BezierError::TooFewPoints {
            needed: 2,
            found: n,
        });
    }
    if !points.iter().all(|v| v.is_finite()) {
        return Err(BezierError::NonFinite);
    }
    // BEGIN SOLUTION
    // task: the control polygon of the curve through all n points, point k at t = k / (n - 1): the n x n Bernstein system, solved per coordinate with primjer_glm::solve_n (7.2, extra task 4, 1.0 point)
    // starter: missing!();
    // starter: Ok(points.to_vec())
    let degree = n - 1;
    let matrix: Vec<f64> = (0..n)
        .flat_map(|k| bernstein_weights(degree, k as f64 / degree as f64))
        .collect();
    let mut coords = [Vec::new(), Vec::new(), Vec::new()];
    for (axis, out) in coords.iter_mut().enumerate() {
        let rhs: Vec<f64> = points.iter().map(|p| f64::from(p[axis])).collect();
        *out = primjer_glm::solve_n(&matrix, &rhs)?;
    }
    let [x, y, z] = coords;
    Ok((0..n)
        .map(|i| DVec3::new(x[i], y[i], z[i]).as_vec3())
        .collect())
    // END SOLUTION
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use proptest::prelude::*;

    fn polygon(max_len: usize) -> impl Strategy<Value = Vec<Vec3>> {
        proptest::collection::vec(
            (-10.0f32..10.0, -10.0f32..10.0, -10.0f32..10.0)
                .prop_map(|(x, y, z)| Vec3::new(x, y, z)),
            2..=max_len,
        )
    }

    /// Four control points of a cubic in general position, shared with the `Curve` tests.
    pub(crate) fn square() -> Vec<Vec3> {
        vec![
            Vec3::ZERO,
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::new(3.0, 2.0, 1.0),
            Vec3::new(4.0, 0.0, -1.0),
        ]
    }

    #[test]
    fn curve_starts_and_ends_at_the_end_points() {
        let c = square();
        assert_eq!(bezier_bernstein(&c, 0.0), Some(c[0]));
        assert_eq!(bezier_bernstein(&c, 1.0), Some(c[3]));
        assert_eq!(bezier_de_casteljau(&c, 0.0), Some(c[0]));
        assert_eq!(bezier_de_casteljau(&c, 1.0), Some(c[3]));
        // Clamped outside [0, 1].
        assert_eq!(bezier_bernstein(&c, 1.5), Some(c[3]));
        assert_eq!(bezier_bernstein(&c, -2.0), Some(c[0]));
    }

    #[test]
    fn bad_input_gives_none_not_nan() {
        let c = square();
        assert_eq!(bezier_bernstein(&c, f32::NAN), None);
        assert_eq!(bezier_bernstein(&c[..1], 0.5), None);
        assert_eq!(bezier_de_casteljau(&[], 0.5), None);
        assert_eq!(bezier_tangent(&c[..1], 0.5), None);
        assert_eq!(bezier_bernstein(&[Vec3::ZERO, Vec3::NAN], 0.5), None);
        assert!(sample_uniform(&c[..1], 10).is_empty());
    }

    #[test]
    fn uniform_samples_follow_the_manual() {
        let c = square();
        let s = sample_uniform(&c, 4);
        assert_eq!(s.len(), 4);
        for (k, p) in s.iter().enumerate() {
            let t = k as f32 / 3.0;
            assert!((*p - bezier_de_casteljau(&c, t).unwrap()).length() < 1e-5);
        }
        assert_eq!(sample_uniform(&c, 1), vec![c[0]]);
        assert!(sample_uniform(&c, 0).is_empty());
    }

    #[test]
    fn tangent_matches_finite_differences_and_end_edges() {
        let c = square();
        // At the ends the tangent is n times the first and last edge of the control polygon.
        assert!((bezier_tangent(&c, 0.0).unwrap() - 3.0 * (c[1] - c[0])).length() < 1e-5);
        assert!((bezier_tangent(&c, 1.0).unwrap() - 3.0 * (c[3] - c[2])).length() < 1e-5);
        let h = 1e-3;
        let fd = (bezier_bernstein(&c, 0.4 + h).unwrap() - bezier_bernstein(&c, 0.4 - h).unwrap())
            / (2.0 * h);
        assert!(
            (bezier_tangent(&c, 0.4).unwrap() - fd).length() < 1e-2,
            "{fd}"
        );
        assert_eq!(
            bezier_tangent(&[Vec3::ONE, Vec3::ONE], 0.5),
            Some(Vec3::ZERO)
        );
    }

    #[test]
    fn interpolating_cubic_passes_through_its_points() {
        let p = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 3.0, -1.0),
            Vec3::new(4.0, -2.0, 2.0),
            Vec3::new(5.0, 1.0, 0.5),
        ];
        let r = interpolating_cubic_control(p).unwrap();
        for (k, pk) in p.iter().enumerate() {
            let on = bezier_bernstein(&r, k as f32 / 3.0).unwrap();
            assert!((on - *pk).length() < 1e-5, "t = {k}/3: {on} vs {pk}");
        }
        // The closed form of the book's inverse: r1 = (-5 p0 + 18 p1 - 9 p2 + 2 p3) / 6.
        let r1 = (-5.0 * p[0] + 18.0 * p[1] - 9.0 * p[2] + 2.0 * p[3]) / 6.0;
        let r2 = (2.0 * p[0] - 9.0 * p[1] + 18.0 * p[2] - 5.0 * p[3]) / 6.0;
        assert!((r[1] - r1).length() < 1e-4 && (r[2] - r2).length() < 1e-4);
        assert!((r[0] - p[0]).length() < 1e-5 && (r[3] - p[3]).length() < 1e-5);
        // Identical points are no problem for uniform parameters: the curve is that point.
        let same = interpolating_cubic_control([Vec3::ONE; 4]).unwrap();
        assert!(same.iter().all(|v| (*v - Vec3::ONE).length() < 1e-5));
        assert_eq!(
            interpolating_cubic_control([Vec3::NAN, Vec3::ONE, Vec3::ONE, Vec3::ONE]),
            Err(BezierError::NonFinite)
        );
    }

    #[test]
    fn n_point_curve_agrees_with_the_cubic_and_rejects_bad_input() {
        let p = square();
        let cubic = interpolating_cubic_control([p[0], p[1], p[2], p[3]]).unwrap();
        let general = interpolating_control_n(&p).unwrap();
        for (a, b) in cubic.iter().zip(&general) {
            assert!((*a - *b).length() < 1e-4);
        }
        assert_eq!(
            interpolating_control_n(&p[..1]),
            Err(BezierError::TooFewPoints {
                needed: 2,
                found: 1
            })
        );
        assert_eq!(
            interpolating_control_n(&[Vec3::ZERO, Vec3::INFINITY]),
            Err(BezierError::NonFinite)
        );
    }

    proptest! {
        #[test]
        fn bernstein_equals_de_casteljau(c in polygon(25), t in 0.0f32..=1.0) {
            let a = bezier_bernstein(&c, t).unwrap();
            let b = bezier_de_casteljau(&c, t).unwrap();
            prop_assert!((a - b).length() < 1e-4, "{} vs {}", a, b);
        }

        /// 25 points exactly, the size the brief singles out.
        #[test]
        fn bernstein_is_stable_for_25_points(c in polygon(25).prop_filter("25", |c| c.len() == 25), t in 0.0f32..=1.0) {
            let a = bezier_bernstein(&c, t).unwrap();
            prop_assert!((a - bezier_de_casteljau(&c, t).unwrap()).length() < 1e-4);
        }

        #[test]
        fn n_point_curve_passes_through_every_point(p in polygon(10)) {
            let r = interpolating_control_n(&p).unwrap();
            let last = (p.len() - 1) as f32;
            for (k, pk) in p.iter().enumerate() {
                let on = bezier_de_casteljau(&r, k as f32 / last).unwrap();
                prop_assert!((on - *pk).length() < 1e-3, "k {}: {} vs {}", k, on, pk);
            }
        }
    }
}
