//! The input format of primjer-glm: equation rows and points, one per line.
//!
//! ```text
//! # the manual's system (14): a x + b y + c z = d, one equation per line
//! system
//! 1 1 1 6
//! −1 −2 1 −2
//! 2 1 3 13
//! # the manual's triangle and point: A, B, C, then T
//! barycentric
//! 1 −1 2
//! 1 −2 1
//! 1 1 3
//! 6 −6 13
//! ```
//!
//! A line of four numbers is an equation row, three rows make a system; a line of three numbers is
//! a point, four points make a barycentric task (A, B, C, T). The labels `system` and `barycentric`
//! are optional; where given, the lines after them must be of that kind. Numbers are separated by
//! spaces, tabs or commas; `#` starts a comment. Both the ASCII minus and the Unicode minus sign
//! (U+2212, which the template's `input.txt` used) are accepted. Empty input means the manual's two
//! tasks.

use irg_core::glam::{Mat3, Vec3};

/// One task to solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Problem {
    /// `matrix * (x, y, z) = rhs`.
    System {
        /// The coefficients, row i holding equation i.
        matrix: Mat3,
        /// The right-hand sides.
        rhs: Vec3,
    },
    /// Barycentric coordinates of `t` in the triangle `a, b, c`.
    Barycentric {
        /// Vertex A.
        a: Vec3,
        /// Vertex B.
        b: Vec3,
        /// Vertex C.
        c: Vec3,
        /// The point T.
        t: Vec3,
    },
}

/// The manual's two tasks: system (14), and T(6, −6, 13) in A(1, −1, 2), B(1, −2, 1), C(1, 1, 3).
pub fn default_problems() -> Vec<Problem> {
    vec![
        Problem::System {
            matrix: Mat3::from_cols_array(&[1.0, -1.0, 2.0, 1.0, -2.0, 1.0, 1.0, 1.0, 3.0]),
            rhs: Vec3::new(6.0, -2.0, 13.0),
        },
        Problem::Barycentric {
            a: Vec3::new(1.0, -1.0, 2.0),
            b: Vec3::new(1.0, -2.0, 1.0),
            c: Vec3::new(1.0, 1.0, 3.0),
            t: Vec3::new(6.0, -6.0, 13.0),
        },
    ]
}

/// What is wrong with an input text; every variant names the line (1-based).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A token is not a number.
    #[error("line {line}: `{token}` is not a number")]
    NotANumber {
        /// Line of the token.
        line: usize,
        /// The token as written.
        token: String,
    },
    /// A line has neither 4 numbers (an equation) nor 3 (a point).
    #[error(
        "line {line}: expected 4 numbers (an equation a b c d) or 3 (a point x y z), found {found}"
    )]
    WrongCount {
        /// The line.
        line: usize,
        /// How many numbers it has.
        found: usize,
    },
    /// A task stopped before all its lines were given, or another kind of line interrupted it.
    #[error("line {line}: the {kind} started on line {start} needs {needed} lines of {width} numbers, but has only {found}")]
    Incomplete {
        /// Where the interruption (or the end of the input) is.
        line: usize,
        /// Where the unfinished task began.
        start: usize,
        /// "system" or "barycentric task".
        kind: &'static str,
        /// Lines that task needs.
        needed: usize,
        /// Numbers per line of that task.
        width: usize,
        /// Lines it got.
        found: usize,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    System,
    Barycentric,
}

impl Kind {
    fn from_width(width: usize) -> Option<Kind> {
        match width {
            4 => Some(Kind::System),
            3 => Some(Kind::Barycentric),
            _ => None,
        }
    }

    fn width(self) -> usize {
        match self {
            Kind::System => 4,
            Kind::Barycentric => 3,
        }
    }

    fn lines(self) -> usize {
        match self {
            Kind::System => 3,
            Kind::Barycentric => 4,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Kind::System => "system",
            Kind::Barycentric => "barycentric task",
        }
    }

    fn build(self, rows: &[[f32; 4]]) -> Problem {
        let v = |i: usize| Vec3::new(rows[i][0], rows[i][1], rows[i][2]);
        match self {
            Kind::System => Problem::System {
                matrix: Mat3::from_cols(v(0), v(1), v(2)).transpose(),
                rhs: Vec3::new(rows[0][3], rows[1][3], rows[2][3]),
            },
            Kind::Barycentric => Problem::Barycentric {
                a: v(0),
                b: v(1),
                c: v(2),
                t: v(3),
            },
        }
    }
}

/// The task being read: its kind, the line it began on and the rows so far.
struct Open {
    kind: Kind,
    start: usize,
    rows: Vec<[f32; 4]>,
}

impl Open {
    fn incomplete(&self, line: usize) -> InputError {
        InputError::Incomplete {
            line,
            start: self.start,
            kind: self.kind.name(),
            needed: self.kind.lines(),
            width: self.kind.width(),
            found: self.rows.len(),
        }
    }
}

/// Parses one number; the Unicode minus (U+2212) counts as `-`.
fn number(token: &str, line: usize) -> Result<f32, InputError> {
    let ascii = token.replace('\u{2212}', "-");
    ascii
        .parse::<f32>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| InputError::NotANumber {
            line,
            token: token.to_string(),
        })
}

/// Reads the tasks of `text` (format in the module docs); empty input (or only comments) gives
/// [`default_problems`].
///
/// # Errors
/// The first malformed line, as an [`InputError`].
pub fn parse(text: &str) -> Result<Vec<Problem>, InputError> {
    let mut problems = Vec::new();
    let mut open: Option<Open> = None;
    let mut last_line = 0;
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        last_line = line;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let label = match content.to_ascii_lowercase().as_str() {
            "system" => Some(Kind::System),
            "barycentric" => Some(Kind::Barycentric),
            _ => None,
        };
        if let Some(kind) = label {
            if let Some(o) = open.as_ref().filter(|o| !o.rows.is_empty()) {
                return Err(o.incomplete(line));
            }
            open = Some(Open {
                kind,
                start: line,
                rows: Vec::new(),
            });
            continue;
        }
        let numbers = content
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
            .map(|t| number(t, line))
            .collect::<Result<Vec<f32>, _>>()?;
        let kind = Kind::from_width(numbers.len()).ok_or(InputError::WrongCount {
            line,
            found: numbers.len(),
        })?;
        let o = open.get_or_insert(Open {
            kind,
            start: line,
            rows: Vec::new(),
        });
        if o.kind != kind {
            return Err(o.incomplete(line));
        }
        let mut row = [0.0; 4];
        row[..numbers.len()].copy_from_slice(&numbers);
        o.rows.push(row);
        if o.rows.len() == kind.lines() {
            problems.push(kind.build(&o.rows));
            open = None;
        }
    }
    if let Some(o) = open {
        return Err(o.incomplete(last_line));
    }
    if problems.is_empty() {
        return Ok(default_problems());
    }
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MANUAL: &str = "system\n1 1 1 6\n\u{2212}1 \u{2212}2 1 \u{2212}2\n2 1 3 13\n\
                          barycentric\n1 \u{2212}1 2\n1 \u{2212}2 1\n1 1 3\n6 \u{2212}6 13\n";

    #[test]
    fn the_manual_tasks_with_unicode_minus_equal_the_defaults() {
        assert_eq!(parse(MANUAL).unwrap(), default_problems());
        // The same without labels, with ASCII minus, commas and comments.
        let plain =
            "# system\n1,1,1,6\n-1 -2 1 -2\n2 1 3 13 # last row\n1 -1 2\n1 -2 1\n1 1 3\n6 -6 13";
        assert_eq!(parse(plain).unwrap(), default_problems());
    }

    #[test]
    fn empty_input_means_the_defaults() {
        assert_eq!(parse("").unwrap(), default_problems());
        assert_eq!(parse("\n  # nothing\n\n").unwrap(), default_problems());
    }

    #[test]
    fn rows_are_equations() {
        let p = parse("1 2 3 4\n5 6 7 8\n9 10 11 12").unwrap();
        let Problem::System { matrix, rhs } = p[0] else {
            panic!("{p:?}")
        };
        assert_eq!(matrix.row(0), Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(matrix.row(2), Vec3::new(9.0, 10.0, 11.0));
        assert_eq!(rhs, Vec3::new(4.0, 8.0, 12.0));
    }

    #[test]
    fn malformed_input_names_the_line() {
        let cases: [(&str, InputError); 5] = [
            (
                "1 1 1 6\n1 x 1 2",
                InputError::NotANumber {
                    line: 2,
                    token: "x".into(),
                },
            ),
            ("1 2\n", InputError::WrongCount { line: 1, found: 2 }),
            (
                "1 1 1 inf\n",
                InputError::NotANumber {
                    line: 1,
                    token: "inf".into(),
                },
            ),
            (
                "1 1 1 6\n1 2 3",
                InputError::Incomplete {
                    line: 2,
                    start: 1,
                    kind: "system",
                    needed: 3,
                    width: 4,
                    found: 1,
                },
            ),
            (
                "barycentric\n1 2 3 4",
                InputError::Incomplete {
                    line: 2,
                    start: 1,
                    kind: "barycentric task",
                    needed: 4,
                    width: 3,
                    found: 0,
                },
            ),
        ];
        for (text, expected) in cases {
            assert_eq!(parse(text).unwrap_err(), expected, "{text:?}");
        }
        let cut = parse("system\n1 1 1 6\n").unwrap_err();
        assert!(
            cut.to_string()
                .contains("needs 3 lines of 4 numbers, but has only 1"),
            "{cut}"
        );
    }
}
