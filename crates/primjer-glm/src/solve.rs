//! Linear systems of the maths refresher: the 3x3 system by the inverse matrix (task 14),
//! barycentric coordinates (formulas 7 and 8) and an n x n solver, the library lab 7's extra task
//! may use for its interpolating curve ("Možete koristiti biblioteku poput Armadillo").

use irg_core::glam::{Mat3, Vec3};

/// What can go wrong when solving a linear system.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The system matrix has no inverse, so there is no unique solution.
    #[error(
        "the {size}x{size} system matrix is singular (its determinant is ~0): the equations are \
         dependent, so there is no unique solution; check that the rows are not multiples of each other"
    )]
    SingularMatrix {
        /// Number of rows (and columns) of the matrix.
        size: usize,
    },
    /// The matrix and the right-hand side do not describe the same system.
    #[error(
        "a system with {rhs_len} unknowns needs {expected} matrix elements (row-major n*n), got {found}"
    )]
    DimensionMismatch {
        /// Length of the right-hand side, i.e. n.
        rhs_len: usize,
        /// n * n.
        expected: usize,
        /// Length of the matrix slice that was passed.
        found: usize,
    },
    /// An input held NaN or infinity, which would silently poison every result.
    #[error("the input contains NaN or infinity; check where the numbers come from")]
    NonFinite,
    /// The three vertices of a triangle do not span a plane, so barycentric coordinates are not
    /// defined even after the manual's row replacement.
    #[error(
        "the triangle is degenerate (its vertices are collinear or coincide): barycentric \
         coordinates are undefined"
    )]
    DegenerateTriangle,
}

/// Barycentric coordinates `(t1, t2, t3)` with `T = t1 A + t2 B + t3 C` (formula 7), and which row
/// of the system had to be replaced to get them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Barycentric {
    /// `(t1, t2, t3)`.
    pub coords: Vec3,
    /// `Some(i)` when row `i` (0 = x, 1 = y, 2 = z) of system 8 was singular and was replaced by
    /// `t1 + t2 + t3 = 1`, as the manual prescribes; `None` when the plain system was solved.
    pub replaced_row: Option<usize>,
}

// BEGIN SOLUTION
// task: when is the 3x3 matrix singular (refresher, Baricentrične koordinate: "matrica nije invertibilna")
/// Relative tolerance for calling a 3x3 matrix singular. The determinant is compared with the
/// product of the column lengths (Hadamard's bound, the largest |det| those columns can have), so
/// the test does not depend on the units of the input; f32 carries ~7 digits, hence 1e-6.
const SINGULAR_3X3: f32 = 1e-6;

/// `|det(m)|` divided by Hadamard's bound: 1 for orthogonal columns, 0 for dependent ones.
fn relative_det(m: &Mat3) -> f32 {
    let bound = m.x_axis.length() * m.y_axis.length() * m.z_axis.length();
    if bound == 0.0 {
        0.0
    } else {
        m.determinant().abs() / bound
    }
}
// END SOLUTION

/// Solves `a * x = b` as the refresher teaches: `x = a^-1 * b`.
///
/// # Errors
/// [`SolveError::NonFinite`] for NaN/infinite input, [`SolveError::SingularMatrix`] when `a` has no
/// inverse (determinant ~0 relative to the size of its columns).
pub fn solve3(a: Mat3, b: Vec3) -> Result<Vec3, SolveError> {
    if !a.is_finite() || !b.is_finite() {
        return Err(SolveError::NonFinite);
    }
    // BEGIN SOLUTION
    // task: solve system 14 by the inverse matrix, x = A^-1 b, rejecting a singular A (refresher, Zadatak)
    // starter: missing!();
    // starter: Ok(Vec3::ZERO)
    if relative_det(&a) <= SINGULAR_3X3 {
        return Err(SolveError::SingularMatrix { size: 3 });
    }
    Ok(a.inverse() * b)
    // END SOLUTION
}

/// Barycentric coordinates of `t` in the triangle `a, b, c`, by solving system 8 (the matrix with
/// columns A, B, C) with the inverse matrix.
///
/// When that matrix is singular (the triangle's plane passes through the origin: a vertex at the
/// origin, or all vertices in the xy, xz or yz plane) the manual replaces the problematic row by
/// `t1 + t2 + t3 = 1`. The problematic row is the one the other two rows and the new one can best
/// do without: each row is tried and the replacement that leaves the best-conditioned matrix is kept.
///
/// The coordinates sum to 1 only when `t` lies in the triangle's plane; for a point off the plane
/// (like the manual's task, `T(6,-6,13)` gives `(9,-2,-1)`) the plain system still has its unique
/// solution, while after a row replacement the dropped equation is not satisfied.
///
/// # Errors
/// [`SolveError::NonFinite`] for NaN/infinite input; [`SolveError::DegenerateTriangle`] when no row
/// replacement helps (collinear or coincident vertices).
pub fn barycentric(a: Vec3, b: Vec3, c: Vec3, t: Vec3) -> Result<Barycentric, SolveError> {
    // BEGIN SOLUTION
    // task: barycentric coordinates of T by system 8, replacing the problematic row by t1 + t2 + t3 = 1 when [A B C] is singular (refresher, Baricentrične koordinate)
    // starter: missing!();
    // starter: let _ = (a, b, c, t);
    // starter: Ok(Barycentric { coords: Vec3::ZERO, replaced_row: None })
    let m = Mat3::from_cols(a, b, c);
    match solve3(m, t) {
        Ok(coords) => {
            return Ok(Barycentric {
                coords,
                replaced_row: None,
            })
        }
        Err(SolveError::SingularMatrix { .. }) => {}
        Err(e) => return Err(e),
    }
    let replaced = |row: usize| {
        let mut m = m;
        let mut rhs = t;
        for col in 0..3 {
            m.col_mut(col)[row] = 1.0;
        }
        rhs[row] = 1.0;
        (m, rhs)
    };
    let best_row = (0..3)
        .max_by(|&i, &j| relative_det(&replaced(i).0).total_cmp(&relative_det(&replaced(j).0)))
        .unwrap_or(0);
    let (m, rhs) = replaced(best_row);
    match solve3(m, rhs) {
        Ok(coords) => Ok(Barycentric {
            coords,
            replaced_row: Some(best_row),
        }),
        Err(SolveError::SingularMatrix { .. }) => Err(SolveError::DegenerateTriangle),
        Err(e) => Err(e),
    }
    // END SOLUTION
}

/// Relative pivot tolerance of [`solve_n`], in f64: a pivot smaller than this times the largest
/// matrix element means the remaining rows are (numerically) dependent.
const SINGULAR_NXN: f64 = 1e-12;

/// Solves the n x n system `a * x = b` by Gaussian elimination with partial pivoting, in f64.
/// `a` is row-major (`a[row * n + col]`) and `n = b.len()`.
///
/// Not a task of the refresher: it stands for the library (Armadillo in the C++ template) that
/// lab 7's extra task may use, since glam, like GLM, stops at 4 x 4. It allocates because n is only
/// known at run time (the number of points the interpolating Bezier curve must pass through).
///
/// # Errors
/// [`SolveError::DimensionMismatch`] when `a.len() != n * n`, [`SolveError::NonFinite`] for
/// NaN/infinite input, [`SolveError::SingularMatrix`] when a pivot vanishes relative to the largest
/// element of `a`.
pub fn solve_n(a: &[f64], b: &[f64]) -> Result<Vec<f64>, SolveError> {
    let n = b.len();
    if a.len() != n * n {
        return Err(SolveError::DimensionMismatch {
            rhs_len: n,
            expected: n * n,
            found: a.len(),
        });
    }
    if !a.iter().chain(b).all(|v| v.is_finite()) {
        return Err(SolveError::NonFinite);
    }
    let mut m = a.to_vec();
    let mut x = b.to_vec();
    let tol = SINGULAR_NXN * a.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    for col in 0..n {
        // Partial pivoting: the largest candidate keeps the multipliers <= 1, so rounding errors
        // are not amplified.
        let pivot_row = (col..n)
            .max_by(|&i, &j| m[i * n + col].abs().total_cmp(&m[j * n + col].abs()))
            .unwrap_or(col);
        let pivot = m[pivot_row * n + col];
        if pivot.abs() <= tol {
            return Err(SolveError::SingularMatrix { size: n });
        }
        if pivot_row != col {
            for k in 0..n {
                m.swap(col * n + k, pivot_row * n + k);
            }
            x.swap(col, pivot_row);
        }
        for row in col + 1..n {
            let factor = m[row * n + col] / pivot;
            for k in col..n {
                m[row * n + k] -= factor * m[col * n + k];
            }
            x[row] -= factor * x[col];
        }
    }
    // Back substitution on the upper triangle.
    for row in (0..n).rev() {
        let tail: f64 = (row + 1..n).map(|k| m[row * n + k] * x[k]).sum();
        x[row] = (x[row] - tail) / m[row * n + row];
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The refresher's system 14 as columns of its matrix.
    fn system14() -> Mat3 {
        Mat3::from_cols(
            Vec3::new(1.0, -1.0, 2.0),
            Vec3::new(1.0, -2.0, 1.0),
            Vec3::new(1.0, 1.0, 3.0),
        )
    }

    #[test]
    fn manual_linear_system_by_inverse() {
        let b = Vec3::new(6.0, -2.0, 13.0);
        let x = solve3(system14(), b).unwrap();
        // Substituting back into x + y + z = 6, -x - 2y + z = -2, 2x + y + 3z = 13.
        assert!((x.x + x.y + x.z - 6.0).abs() < 1e-5);
        assert!((-x.x - 2.0 * x.y + x.z + 2.0).abs() < 1e-5);
        assert!((2.0 * x.x + x.y + 3.0 * x.z - 13.0).abs() < 1e-5);
        assert!((x - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-5, "{x}");
    }

    #[test]
    fn singular_3x3_is_an_error() {
        let m = Mat3::from_cols(Vec3::X, Vec3::Y, Vec3::X + Vec3::Y);
        assert_eq!(
            solve3(m, Vec3::ONE),
            Err(SolveError::SingularMatrix { size: 3 })
        );
        // Tiny but well-conditioned matrices are not singular: the test is relative.
        let tiny = Mat3::from_diagonal(Vec3::splat(1e-4));
        assert!(solve3(tiny, Vec3::ONE).is_ok());
        assert_eq!(
            solve3(Mat3::IDENTITY, Vec3::NAN),
            Err(SolveError::NonFinite)
        );
    }

    #[test]
    fn manual_barycentric_task() {
        let (a, b, c) = (
            Vec3::new(1.0, -1.0, 2.0),
            Vec3::new(1.0, -2.0, 1.0),
            Vec3::new(1.0, 1.0, 3.0),
        );
        let t = Vec3::new(6.0, -6.0, 13.0);
        let r = barycentric(a, b, c, t).unwrap();
        assert_eq!(r.replaced_row, None);
        let back = a * r.coords.x + b * r.coords.y + c * r.coords.z;
        assert!((back - t).length() < 1e-4, "{back}");
        assert!((r.coords - Vec3::new(9.0, -2.0, -1.0)).length() < 1e-4);
    }

    #[test]
    fn barycentric_in_xy_plane_replaces_the_z_row() {
        // Figure 5 of the refresher: A(1,1), B(5,2), C(1,4) in the plane z = 0.
        let (a, b, c) = (
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(5.0, 2.0, 0.0),
            Vec3::new(1.0, 4.0, 0.0),
        );
        for (p, want) in [(a, Vec3::X), (b, Vec3::Y), (c, Vec3::Z)] {
            let r = barycentric(a, b, c, p).unwrap();
            assert_eq!(r.replaced_row, Some(2));
            assert!((r.coords - want).length() < 1e-5, "{}", r.coords);
        }
        let centroid = (a + b + c) / 3.0;
        let r = barycentric(a, b, c, centroid).unwrap();
        assert!((r.coords - Vec3::splat(1.0 / 3.0)).length() < 1e-5);
    }

    #[test]
    fn barycentric_with_vertex_at_origin() {
        let (a, b, c) = (
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 1.0),
            Vec3::new(0.0, 3.0, 1.0),
        );
        let t = 0.2 * a + 0.5 * b + 0.3 * c;
        let r = barycentric(a, b, c, t).unwrap();
        assert!(r.replaced_row.is_some());
        assert!(
            (r.coords - Vec3::new(0.2, 0.5, 0.3)).length() < 1e-5,
            "{}",
            r.coords
        );
    }

    #[test]
    fn collinear_triangle_has_no_barycentric_coordinates() {
        let r = barycentric(Vec3::X, Vec3::X * 2.0, Vec3::X * 3.0, Vec3::X);
        assert_eq!(r, Err(SolveError::DegenerateTriangle));
    }

    #[test]
    fn solve_n_manual_system_and_errors() {
        let a = [1.0, 1.0, 1.0, -1.0, -2.0, 1.0, 2.0, 1.0, 3.0];
        let x = solve_n(&a, &[6.0, -2.0, 13.0]).unwrap();
        for (got, want) in x.iter().zip([1.0, 2.0, 3.0]) {
            assert!((got - want).abs() < 1e-12);
        }
        // A zero on the diagonal needs pivoting, not an error.
        let x = solve_n(&[0.0, 1.0, 1.0, 0.0], &[2.0, 3.0]).unwrap();
        assert_eq!(x, vec![3.0, 2.0]);
        assert_eq!(
            solve_n(&[1.0, 2.0, 2.0, 4.0], &[1.0, 2.0]),
            Err(SolveError::SingularMatrix { size: 2 })
        );
        assert!(matches!(
            solve_n(&[1.0, 2.0, 3.0], &[1.0, 2.0]),
            Err(SolveError::DimensionMismatch {
                expected: 4,
                found: 3,
                ..
            })
        ));
        assert_eq!(solve_n(&[f64::NAN], &[1.0]), Err(SolveError::NonFinite));
        assert_eq!(solve_n(&[], &[]), Ok(vec![]));
    }

    proptest! {
        /// Diagonally dominant systems are never singular; the solution must satisfy every row.
        #[test]
        fn solve_n_satisfies_the_system(
            n in 1usize..12,
            seed in proptest::collection::vec(-10.0f64..10.0, 144 + 12)
        ) {
            let mut a: Vec<f64> = seed[..n * n].to_vec();
            for i in 0..n {
                a[i * n + i] += 200.0;
            }
            let b = &seed[144..144 + n];
            let x = solve_n(&a, b).unwrap();
            for row in 0..n {
                let lhs: f64 = (0..n).map(|k| a[row * n + k] * x[k]).sum();
                prop_assert!((lhs - b[row]).abs() < 1e-9);
            }
        }
    }
}
