//! primjerGLM of the course template, in Rust: what glam (the Rust counterpart of GLM) does with
//! vectors and matrices, and the refresher chapter's task: a 3 x 3 linear system and barycentric
//! coordinates, both solved with the inverse matrix ([`solve3`], [`barycentric`]; the student writes
//! them), and [`solve_n`], the n x n solver lab 7's extra task uses.
//!
//! Everything is produced as text by [`run`], so tests can check the program's output; the binary
//! only reads the input and prints.

mod input;
mod solve;

use std::fmt::Write as _;
use std::io::{IsTerminal, Read};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use irg_core::glam::{Mat3, Vec3};

pub use input::{default_problems, parse, InputError, Problem};
pub use solve::{barycentric, solve3, solve_n, Barycentric, SolveError};

/// Why the program could not do its work.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input text is malformed.
    #[error("malformed input: {0}")]
    Input(#[from] InputError),
    /// Task `index` (1-based) has no unique solution.
    #[error("task {index}: {source}")]
    Math {
        /// Which task, counting from 1.
        index: usize,
        /// What the solver said.
        source: SolveError,
    },
    /// The file given with `--input-file` cannot be read as text.
    #[error("cannot read {}: {source}", path.display())]
    ReadFile {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// Standard input is not readable UTF-8 text.
    #[error("cannot read stdin as UTF-8 text: {0}")]
    ReadStdin(std::io::Error),
}

/// Command line of the binary.
#[derive(Debug, Parser)]
#[command(
    name = "primjer-glm",
    about = "Vector and matrix operations with glam; solves the refresher's linear system and barycentric task",
    after_help = "Without --input-file, tasks are read from stdin when it is not a terminal; empty \
                  input solves the manual's two tasks. Format: lines of 4 numbers (a b c d of \
                  a x + b y + c z = d, three make a system) and lines of 3 numbers (points: A, B, C, \
                  T make a barycentric task), optionally after a `system` or `barycentric` line; \
                  `#` starts a comment; '-' and the Unicode minus are both accepted."
)]
pub struct Args {
    /// Read the tasks from this file instead of stdin.
    #[arg(long, value_name = "PATH")]
    pub input_file: Option<PathBuf>,
}

/// The binary: parse the command line, read the input, print [`run`]'s output. Errors go to stderr
/// with exit code 1 (clap's usage errors exit with 2).
pub fn cli_main() -> ExitCode {
    let args = Args::parse();
    let text = match read_input(&args) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    match run(&text) {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// The input text: the file if given, else stdin unless it is a terminal (then nothing: a student
/// who just runs the program gets the manual's tasks instead of a silent wait).
fn read_input(args: &Args) -> Result<String, Error> {
    if let Some(path) = &args.input_file {
        return std::fs::read_to_string(path).map_err(|source| Error::ReadFile {
            path: path.clone(),
            source,
        });
    }
    let stdin = std::io::stdin();
    if stdin.is_terminal() {
        return Ok(String::new());
    }
    let mut text = String::new();
    stdin
        .lock()
        .read_to_string(&mut text)
        .map_err(Error::ReadStdin)?;
    Ok(text)
}

/// The whole output for an input text: the glam demonstration, then every task solved.
///
/// # Errors
/// Malformed input, or a task without a unique solution (the message names the task).
pub fn run(text: &str) -> Result<String, Error> {
    let problems = parse(text)?;
    let mut out = demo();
    for (i, problem) in problems.iter().enumerate() {
        out.push('\n');
        let solved = match *problem {
            Problem::System { matrix, rhs } => solve_system(matrix, rhs),
            Problem::Barycentric { a, b, c, t } => solve_barycentric(a, b, c, t),
        };
        out.push_str(&solved.map_err(|source| Error::Math {
            index: i + 1,
            source,
        })?);
    }
    Ok(out)
}

/// A number as a student wants to read it: at most 4 decimals, no trailing zeros, no `-0`.
pub fn num(v: f32) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// A vector as `(x, y, z)`.
pub fn vec3(v: Vec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

/// A matrix as mathematicians write it, one row per line, indented.
fn mat3(m: Mat3) -> String {
    (0..3)
        .map(|r| {
            let row = m.row(r);
            format!(
                "    [{:>7} {:>7} {:>7}]\n",
                num(row.x),
                num(row.y),
                num(row.z)
            )
        })
        .collect()
}

/// What the template's primjerGLM showed, with glam: vector and matrix operations, each labelled.
pub fn demo() -> String {
    let v1 = Vec3::new(1.0, 2.0, 3.0);
    let v2 = Vec3::new(4.0, 5.0, 6.0);
    let cross = v1.cross(v2);
    // Rows written as a student reads them; glam stores columns, hence the transpose.
    let m1 = Mat3::from_cols_array(&[1.0, 2.0, 3.0, 0.0, 1.0, 4.0, 5.0, 6.0, 0.0]).transpose();
    let m2 = Mat3::from_cols_array(&[2.0, 0.0, 1.0, 1.0, 3.0, 0.0, 0.0, 1.0, 4.0]).transpose();
    let mut out = String::from("Vectors (formulas 1-6)\n");
    let mut line = |label: &str, value: String| {
        // Writing to a String cannot fail.
        let _ = writeln!(out, "  {label:<34} {value}");
    };
    line("v1", vec3(v1));
    line("v2", vec3(v2));
    line("v1 + v2", vec3(v1 + v2));
    line("v1 - v2", vec3(v1 - v2));
    line("v1 . v2 (dot product)", num(v1.dot(v2)));
    line(
        "angle between v1 and v2 [deg]",
        num(v1.angle_between(v2).to_degrees()),
    );
    line("projection of v1 on v2", vec3(v1.project_onto(v2)));
    line("v1 x v2 (cross product)", vec3(cross));
    line("normalize(v1 x v2)", vec3(cross.normalize()));
    line("-(v1 x v2)", vec3(-cross));
    let _ = write!(out, "\nMatrices\n  m1\n{}  m2\n{}", mat3(m1), mat3(m2));
    let _ = write!(out, "  m1 + m2\n{}", mat3(m1 + m2));
    let _ = write!(out, "  m1 * transpose(m2)\n{}", mat3(m1 * m2.transpose()));
    let _ = write!(out, "  inverse(m1)\n{}", mat3(m1.inverse()));
    let _ = writeln!(
        out,
        "  m1 in memory (glam, like GLM, stores columns): {:?}",
        m1.to_cols_array()
    );
    out
}

/// Solves a system by the inverse matrix and checks the solution by substituting it back.
fn solve_system(matrix: Mat3, rhs: Vec3) -> Result<String, SolveError> {
    let mut out = String::from("Linear system\n");
    for r in 0..3 {
        let row = matrix.row(r);
        let _ = writeln!(
            out,
            "  {:>6} x + {:>6} y + {:>6} z = {}",
            num(row.x),
            num(row.y),
            num(row.z),
            num(rhs[r])
        );
    }
    let x = solve3(matrix, rhs)?;
    let _ = writeln!(
        out,
        "  solution x = A^-1 * b: x = {}, y = {}, z = {}",
        num(x.x),
        num(x.y),
        num(x.z)
    );
    let _ = writeln!(
        out,
        "  check A * x = {} (b = {})",
        vec3(matrix * x),
        vec3(rhs)
    );
    Ok(out)
}

/// Barycentric coordinates of T in ABC (formula 8), saying when the manual's row replacement was
/// needed and whether T lies in the triangle's plane.
fn solve_barycentric(a: Vec3, b: Vec3, c: Vec3, t: Vec3) -> Result<String, SolveError> {
    let mut out = format!(
        "Barycentric coordinates of T{} in the triangle A{}, B{}, C{}\n",
        vec3(t),
        vec3(a),
        vec3(b),
        vec3(c)
    );
    let bary = barycentric(a, b, c, t)?;
    if let Some(row) = bary.replaced_row {
        let axis = ["x", "y", "z"][row];
        let _ = writeln!(
            out,
            "  the matrix [A B C] is singular: its {axis} row was replaced by t1 + t2 + t3 = 1, as the manual prescribes"
        );
    }
    let tc = bary.coords;
    let _ = writeln!(
        out,
        "  t1 = {}, t2 = {}, t3 = {}",
        num(tc.x),
        num(tc.y),
        num(tc.z)
    );
    let back = tc.x * a + tc.y * b + tc.z * c;
    let _ = writeln!(out, "  check t1 A + t2 B + t3 C = {}", vec3(back));
    let sum = tc.x + tc.y + tc.z;
    if (sum - 1.0).abs() > 1e-4 {
        let _ = writeln!(
            out,
            "  t1 + t2 + t3 = {}, not 1: T does not lie in the plane of ABC (formula 7 holds, but \
             T is no barycentric combination)",
            num(sum)
        );
    } else if tc.min_element() >= -1e-5 {
        let _ = writeln!(
            out,
            "  t1 + t2 + t3 = 1 and all are >= 0: T lies inside the triangle"
        );
    } else {
        let _ = writeln!(
            out,
            "  t1 + t2 + t3 = 1 but one is negative: T lies in the plane, outside the triangle"
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_printed_short() {
        assert_eq!(num(3.0), "3");
        assert_eq!(num(0.99999994), "1");
        assert_eq!(num(-0.00001), "0");
        assert_eq!(num(-2.5), "-2.5");
        assert_eq!(num(1.0 / 3.0), "0.3333");
    }

    #[test]
    fn the_manual_system_has_solution_1_2_3() {
        let Problem::System { matrix, rhs } = default_problems()[0] else {
            panic!()
        };
        let x = solve3(matrix, rhs).unwrap();
        // Substituting back must give the right-hand side.
        assert!((matrix * x - rhs).abs().max_element() < 1e-4, "{x}");
        assert!((x - Vec3::new(1.0, 2.0, 3.0)).abs().max_element() < 1e-4);
    }

    #[test]
    fn the_manual_point_has_coordinates_9_minus2_minus1() {
        let Problem::Barycentric { a, b, c, t } = default_problems()[1] else {
            panic!()
        };
        let bary = barycentric(a, b, c, t).unwrap();
        assert_eq!(bary.replaced_row, None);
        let tc = bary.coords;
        assert!((tc.x * a + tc.y * b + tc.z * c - t).abs().max_element() < 1e-4);
        assert!(
            (tc - Vec3::new(9.0, -2.0, -1.0)).abs().max_element() < 1e-4,
            "{tc}"
        );
    }

    #[test]
    fn default_output_shows_every_operation_and_both_answers() {
        let out = run("").unwrap();
        for expected in [
            "v1 + v2                            (5, 7, 9)",
            "v1 . v2 (dot product)              32",
            "v1 x v2 (cross product)            (-3, 6, -3)",
            "normalize(v1 x v2)                 (-0.4082, 0.8165, -0.4082)",
            "-(v1 x v2)                         (3, -6, 3)",
            "  inverse(m1)\n    [    -24      18       5]\n    [     20     -15      -4]\n    [     -5       4       1]\n",
            "  m1 * transpose(m2)\n    [      5       7      14]\n",
            // The manual asks how the data lie in memory: m1's rows are (1 2 3), (0 1 4), (5 6 0),
            // and glam, like GLM, stores it column after column.
            "  m1 in memory (glam, like GLM, stores columns): [1.0, 0.0, 5.0, 2.0, 1.0, 6.0, 3.0, 4.0, 0.0]\n",
            "solution x = A^-1 * b: x = 1, y = 2, z = 3",
            "t1 = 9, t2 = -2, t3 = -1",
            "t1 + t2 + t3 = 6, not 1",
        ] {
            assert!(out.contains(expected), "missing {expected:?} in\n{out}");
        }
        assert!(!out.contains("replaced"), "{out}");
    }

    #[test]
    fn a_triangle_in_a_plane_through_the_origin_uses_the_row_replacement() {
        // All of ABC in the xy plane: the z row of [A B C] is zero.
        let input = "barycentric\n1 1 0\n5 2 0\n1 4 0\n5 2 0";
        let out = run(input).unwrap();
        assert!(
            out.contains("its z row was replaced by t1 + t2 + t3 = 1"),
            "{out}"
        );
        assert!(out.contains("t1 = 0, t2 = 1, t3 = 0"), "{out}");
        assert!(out.contains("T lies inside the triangle"), "{out}");
    }

    #[test]
    fn unsolvable_tasks_are_errors_that_name_the_task() {
        let singular = "1 1 1 6\n2 2 2 12\n0 1 0 1";
        let e = run(singular).unwrap_err();
        assert!(
            matches!(
                e,
                Error::Math {
                    index: 1,
                    source: SolveError::SingularMatrix { .. }
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().starts_with("task 1: "), "{e}");
        let collinear = "1 0 0 6\n0 1 0 1\n0 0 1 1\n0 0 0\n1 1 1\n2 2 2\n1 1 1";
        let e = run(collinear).unwrap_err();
        assert!(
            matches!(
                e,
                Error::Math {
                    index: 2,
                    source: SolveError::DegenerateTriangle
                }
            ),
            "{e:?}"
        );
        assert!(matches!(
            run("1 2 3 4 5"),
            Err(Error::Input(InputError::WrongCount { line: 1, found: 5 }))
        ));
    }
}
