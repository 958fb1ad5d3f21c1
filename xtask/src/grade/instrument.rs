//! The course's tests as the grader compiles them. Two changes, both on the course's text (never
//! the student's), and neither moves a line, so a failing assertion's `file:line` is the one a
//! student finds in the course's test:
//!
//! - each `#[test]` function's body gets a call of `irg_core::testing::grading::started()` after
//!   its opening brace and of `finished()` before its closing one; the grader knows the line and
//!   column of each call and accepts only records from there (`testing::grading`);
//! - each invocation of a standard macro (`assert_eq!`, `panic!`, `vec!`, ...) is written with its
//!   full path, `::std::assert_eq!`, so a macro of the same name that a hand-in defines before the
//!   course's module is not the one the test expands.
//!
//! Then [`combine`] appends the instrumented test module of a course source file to the student's
//! version of the file, after an item that takes any attribute the student's text ends with.

use std::collections::BTreeMap;

use anyhow::{bail, Result};
use proc_macro2::{Delimiter, TokenStream, TokenTree};

use super::source::{
    attribute_at, attribute_is, ident_name, is_ident, is_path_separator, is_punct, line_column,
    range, test_module, tokens, STD_MACROS,
};

const STARTED: &str = "::irg_core::testing::grading::started();";
const FINISHED: &str = "::irg_core::testing::grading::finished();";

/// A place in a file, as `std::panic::Location` gives it: 1-based line and column.
pub type Place = (u32, u32);

/// The places of one course test's two calls.
#[derive(Debug, Clone, PartialEq)]
pub struct Marks {
    pub started: Place,
    pub finished: Place,
}

/// A course text with its tests instrumented, and where each test's calls are (by function name;
/// a name that two tests share, in two modules of one file, keeps both places).
#[derive(Debug)]
pub struct Instrumented {
    pub text: String,
    pub marks: BTreeMap<String, Vec<Marks>>,
}

/// One insertion into the text, at a byte offset of the original.
struct Edit {
    at: usize,
    text: String,
    /// Which test's call this is: (name, is the start).
    mark: Option<(String, bool)>,
}

/// Instruments every `#[test]` function of `text` and qualifies its standard macros.
pub fn instrument(file: &str, text: &str) -> Result<Instrumented> {
    let stream = tokens(text).map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
    let mut edits = Vec::new();
    walk(file, stream, &mut edits)?;
    // The sort is stable: at one offset (an empty body) the start stays before the end.
    edits.sort_by_key(|e| e.at);
    let mut out = String::with_capacity(text.len() + edits.len() * 48);
    let mut copied = 0;
    let mut calls: Vec<(String, bool, usize)> = Vec::new();
    for edit in &edits {
        out.push_str(&text[copied..edit.at]);
        copied = edit.at;
        if let Some((name, is_start)) = &edit.mark {
            // The call's place is where its path begins, after the padding space.
            let lead = edit.text.len() - edit.text.trim_start().len();
            calls.push((name.clone(), *is_start, out.len() + lead));
        }
        out.push_str(&edit.text);
    }
    out.push_str(&text[copied..]);

    let mut marks: BTreeMap<String, Vec<Marks>> = BTreeMap::new();
    let mut open: Option<(String, Place)> = None;
    for (name, is_start, offset) in calls {
        let place = line_column(&out, offset);
        match (is_start, open.take()) {
            (true, None) => open = Some((name, place)),
            (false, Some((started_name, started))) if started_name == name => {
                marks.entry(name).or_default().push(Marks {
                    started,
                    finished: place,
                });
            }
            _ => bail!("{file}: the calls around `{name}` do not pair up (a test inside a test?)"),
        }
    }
    Ok(Instrumented { text: out, marks })
}

fn walk(file: &str, stream: TokenStream, edits: &mut Vec<Edit>) -> Result<()> {
    let trees: Vec<TokenTree> = stream.into_iter().collect();
    let mut i = 0;
    while i < trees.len() {
        // `#[test]` (with its other attributes) on a function.
        if attribute_at(&trees, i).is_some() {
            let mut is_test = false;
            let mut should_panic = false;
            let mut j = i;
            while let Some(attribute) = attribute_at(&trees, j) {
                is_test |= attribute.len() == 1 && attribute_is(&attribute, "test");
                should_panic |= attribute_is(&attribute, "should_panic");
                j += 2;
            }
            if is_test {
                j = test_function(file, &trees, j, should_panic, edits)?;
            }
            // The attributes' own tokens hold nothing to qualify.
            i = j.max(i + 2);
            continue;
        }
        if let TokenTree::Ident(ident) = &trees[i] {
            let name = ident_name(ident);
            let invoked = is_punct(trees.get(i + 1), '!')
                && matches!(trees.get(i + 2), Some(TokenTree::Group(_)));
            let qualified = i >= 2 && is_path_separator(&trees, i - 2);
            let metavariable = i >= 1 && is_punct(trees.get(i - 1), '$');
            if invoked && !qualified && !metavariable && STD_MACROS.contains(&name.as_str()) {
                edits.push(Edit {
                    at: range(&trees[i]).start,
                    text: "::std::".into(),
                    mark: None,
                });
            }
        }
        if let TokenTree::Group(group) = &trees[i] {
            walk(file, group.stream(), edits)?;
        }
        i += 1;
    }
    Ok(())
}

/// Instruments the function whose signature starts at `trees[j]` (after its attributes) and
/// returns the index after its body.
fn test_function(
    file: &str,
    trees: &[TokenTree],
    mut j: usize,
    should_panic: bool,
    edits: &mut Vec<Edit>,
) -> Result<usize> {
    while !is_ident(trees.get(j), "fn") {
        if j >= trees.len()
            || matches!(trees.get(j), Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace)
        {
            bail!("{file}: a `#[test]` that is not on a function");
        }
        j += 1;
    }
    let name = match trees.get(j + 1) {
        Some(TokenTree::Ident(name)) => ident_name(name),
        _ => bail!("{file}: a `#[test]` function without a name"),
    };
    let mut k = j + 2;
    let mut returns = false;
    let body = loop {
        match trees.get(k) {
            Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace => break g.clone(),
            Some(_) => {
                returns |= is_punct(trees.get(k), '-') && is_punct(trees.get(k + 1), '>');
                k += 1;
            }
            None => bail!("{file}: the test `{name}` has no body"),
        }
    };
    if should_panic {
        bail!(
            "{file}: the test `{name}` is `#[should_panic]`: its end cannot be marked; write it \
             with `std::panic::catch_unwind` instead"
        );
    }
    if returns {
        bail!(
            "{file}: the test `{name}` returns a value: its end cannot be marked after the value; \
             let it return `()` and unwrap inside"
        );
    }
    edits.push(Edit {
        at: body.span_open().byte_range().end,
        text: format!(" {STARTED}"),
        mark: Some((name.clone(), true)),
    });
    // The body's own tokens (its assertions) are walked like the rest.
    walk(file, body.stream(), edits)?;
    edits.push(Edit {
        at: body.span_close().byte_range().start,
        text: format!("{FINISHED} "),
        mark: Some((name, false)),
    });
    Ok(k + 1)
}

/// A course source file as the grader compiles it: the student's version of it with the course's
/// test module appended.
#[derive(Debug)]
pub struct Combined {
    pub text: String,
    /// Where the course's part begins (1-based): records from lines before it are the student's.
    pub course_from_line: u32,
    pub marks: BTreeMap<String, Vec<Marks>>,
    /// Whether the student's text had a test module of its own, which the course's replaced.
    pub replaced_own_tests: bool,
    /// The student's text without that module: what the student wrote and the build compiles.
    pub own: String,
}

/// `student`'s text with its own `#[cfg(test)] mod tests` (if any) taken out and the course's
/// (from `course`, instrumented) appended, or `None` when the course's file has no test module.
/// A student's text that is not Rust on its own (a brace or a string left open, which would swallow
/// the course's module) is refused with the reason.
pub fn combine(file: &str, student: &str, course: &str) -> Result<Option<Combined>> {
    let course_tokens = tokens(course).map_err(|e| anyhow::anyhow!("{file} (course): {e}"))?;
    let Some(module) = test_module(&course_tokens) else {
        return Ok(None);
    };
    let student_tokens = match tokens(student) {
        Ok(t) => t,
        Err(e) => {
            bail!("{file} is not Rust on its own ({e}), so the course's tests cannot follow it")
        }
    };
    let (own, replaced_own_tests) = match test_module(&student_tokens) {
        Some(theirs) => (
            format!("{}{}", &student[..theirs.start], &student[theirs.end..]),
            true,
        ),
        None => (student.to_string(), false),
    };
    let mut text = own.trim_end().to_string();
    // An attribute the student's text ends with (`#[cfg(any())]`) would land on the course's
    // module and could switch it off: this item takes it instead.
    text.push_str("\n\n// The course's tests (the grader's copy).\nconst _: () = ();\n\n");
    let course_from_line = text.matches('\n').count() as u32 + 1;
    let instrumented = instrument(file, &course[module])?;
    text.push_str(&instrumented.text);
    text.push('\n');
    let marks = instrumented
        .marks
        .into_iter()
        .map(|(name, marks)| {
            let shifted = marks
                .into_iter()
                .map(|m| Marks {
                    started: (m.started.0 + course_from_line - 1, m.started.1),
                    finished: (m.finished.0 + course_from_line - 1, m.finished.1),
                })
                .collect();
            (name, shifted)
        })
        .collect();
    Ok(Some(Combined {
        text,
        course_from_line,
        marks,
        replaced_own_tests,
        own,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(text: &str, needle: &str, nth: usize) -> Place {
        let offset = text.match_indices(needle).nth(nth).expect(needle).0;
        line_column(text, offset)
    }

    #[test]
    fn test_bodies_are_marked_where_the_records_will_say() {
        let text = "#[cfg(test)]\nmod tests {\n    #[test]\n    fn plain() {\n        assert_eq!(1, 1);\n    }\n\n    #[test]\n    #[ignore]\n    fn one_line() { assert!(true) }\n\n    fn helper() { assert!(true) }\n\n    #[test]\n    fn empty() {}\n}\n";
        let out = instrument("t.rs", text).expect("instruments");
        assert_eq!(
            out.text.lines().count(),
            text.lines().count(),
            "no line moves"
        );
        assert!(out.text.contains("::std::assert_eq!(1, 1)"), "{}", out.text);
        assert!(out.text.contains("fn helper() { ::std::assert!(true) }"));
        let names: Vec<&String> = out.marks.keys().collect();
        assert_eq!(names, ["empty", "one_line", "plain"]);
        assert_eq!(
            out.marks["plain"],
            vec![Marks {
                started: at(&out.text, STARTED, 0),
                finished: at(&out.text, FINISHED, 0),
            }]
        );
        assert_eq!(out.marks["plain"][0].started.0, 4);
        assert_eq!(
            out.marks["one_line"][0].finished,
            at(&out.text, FINISHED, 1)
        );
        assert_eq!(
            out.marks["empty"][0],
            Marks {
                started: at(&out.text, STARTED, 2),
                finished: at(&out.text, FINISHED, 2),
            }
        );
        assert!(out
            .text
            .contains(&format!("fn empty() {{ {STARTED}{FINISHED} }}")));
    }

    #[test]
    fn proptest_bodies_and_qualified_macros() {
        let text = "proptest! {\n    #[test]\n    fn prop(x in 0..3i32) {\n        prop_assert!(x < 3);\n        assert!(x >= 0, \"assert!(not a macro)\");\n        std::assert!(true);\n    }\n}\nmacro_rules! m { ($x:ident) => { $x!() } }\n";
        let out = instrument("p.rs", text).expect("instruments");
        assert_eq!(out.marks["prop"].len(), 1);
        assert!(out
            .text
            .contains("        ::std::assert!(x >= 0, \"assert!(not a macro)\")"));
        assert!(
            out.text.contains("        std::assert!(true)"),
            "already a path"
        );
        assert!(out.text.contains("prop_assert!(x < 3)"), "not std's");
        assert!(out.text.contains("$x!()"), "a metavariable");
    }

    #[test]
    fn tests_whose_end_cannot_be_marked_are_refused() {
        let err = instrument("r.rs", "#[test]\nfn r() -> Result<(), String> { Ok(()) }\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("returns a value"), "{err}");
        let err = instrument("s.rs", "#[test]\n#[should_panic]\nfn s() { panic!() }\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("should_panic"), "{err}");
    }

    const COURSE: &str = "pub fn f() -> u8 { 1 }\n\n#[cfg(test)]\nmod tests {\n    use super::*;\n\n    #[test]\n    fn one() {\n        assert_eq!(f(), 1);\n    }\n}\n";

    #[test]
    fn the_course_module_follows_the_students_text_and_an_absorbing_item() {
        let student = "pub fn f() -> u8 { 2 }\n\n#[cfg(test)]\nmod tests {\n    #[test]\n    fn fake() {}\n}\n\n#[cfg(any())]\n";
        let combined = combine("src/lib.rs", student, COURSE)
            .expect("combines")
            .expect("the course has tests");
        assert!(combined.replaced_own_tests);
        assert!(!combined.text.contains("fn fake"), "{}", combined.text);
        // The student's trailing attribute is on the absorbing item, not on the course's module.
        assert!(
            combined
                .text
                .contains("#[cfg(any())]\n\n// The course's tests (the grader's copy).\nconst _: () = ();\n\n#[cfg(test)]\nmod tests {"),
            "{}",
            combined.text
        );
        let line = combined
            .text
            .lines()
            .nth(combined.course_from_line as usize - 1);
        assert_eq!(line, Some("#[cfg(test)]"));
        let one = &combined.marks["one"][0];
        assert_eq!(one.started, at(&combined.text, STARTED, 0));
        assert_eq!(one.finished, at(&combined.text, FINISHED, 0));
        assert!(one.started.0 > combined.course_from_line);
    }

    #[test]
    fn a_student_text_that_would_swallow_the_course_module_is_refused() {
        for open in [
            "pub fn f() -> u8 { 2 }\n#[cfg(any())]\nmod hidden {\n",
            "pub fn f() -> u8 { 2 }\n/* ",
            "pub fn f() -> u8 { 2 }\nconst S: &str = r#\"",
        ] {
            let err = combine("src/lib.rs", open, COURSE).unwrap_err().to_string();
            assert!(err.contains("not Rust on its own"), "{open}: {err}");
        }
        // A course file without tests leaves the student's text alone.
        assert!(combine("src/main.rs", "fn main() {}", "fn main() {}\n")
            .unwrap()
            .is_none());
    }

    /// Every test of every lab can be graded: each course file instruments, and each test the
    /// course table names has its two calls (in its lab's files, or in the macro of another lab's
    /// that defines it: the lab 8 key tests are vjezba8c's).
    #[test]
    fn every_test_of_the_course_table_is_marked() {
        let root = crate::cargo::root();
        let mut marked: Vec<String> = Vec::new();
        for lab in crate::course::LABS {
            let krate = root.join("crates").join(lab.name);
            for file in super::super::submission::files(&krate) {
                let is_src = file.starts_with("src/");
                if !file.ends_with(".rs") || !(is_src || file.starts_with("tests/")) {
                    continue;
                }
                let text = std::fs::read_to_string(krate.join(&file)).expect("a course file");
                let marks = instrument(&file, &text)
                    .unwrap_or_else(|e| panic!("{}: {e:#}", lab.name))
                    .marks;
                if is_src {
                    // The grader's own way with a source file: the course's module appended.
                    combine(&file, &text, &text).unwrap_or_else(|e| panic!("{}: {e:#}", lab.name));
                }
                marked.extend(marks.into_keys());
            }
        }
        for lab in crate::course::LABS {
            for task in lab.tasks {
                for test in task.tests {
                    let function = test.rsplit("::").next().unwrap_or(test);
                    assert!(
                        marked.iter().any(|m| m == function),
                        "{}: `{test}` is not marked",
                        lab.name
                    );
                }
            }
        }
    }
}
