//! What a teacher should read in a hand-in: the lines of its code that could get points without
//! the work, or reach outside the lab, found in its tokens (so neither formatting nor a macro's
//! arguments hide them). A flag is not a verdict: the reference solution has some too (its GL
//! calls are `unsafe`), and the report lists the hand-in's beside the count of the reference's.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Component, Path};

use proc_macro2::{Delimiter, Literal, TokenStream, TokenTree};

use super::source::{
    attribute_at, ident_name, is_cfg_test, is_ident, is_punct, tokens, STD_MACROS,
};

/// Why a line is worth reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Rule {
    /// `process::exit`, `abort`: ends the test's process, which a grader could take for a pass.
    Exit,
    /// `#[path = ...]`: a module from another file than its name says (the course's tests of
    /// that file are then not compiled).
    ModulePath,
    /// `#[link_section]`, `#[no_mangle]`, `#[export_name]`, `#[used]`, `#[link]`, `global_asm!`,
    /// `asm!`, `extern` blocks: code that runs before `main` or replaces a symbol.
    Linker,
    /// A `macro_rules!` named like a macro of the standard library (`assert_eq`).
    StdMacroName,
    /// `#[cfg(test)]`, `cfg!(test)`, `#[test]` outside the course's test module: code that behaves
    /// differently under test, or tests of its own.
    TestOnly,
    /// `include!`, `include_str!`, `include_bytes!` of a path outside the crate, or of a computed one.
    IncludeOutside,
    /// `set_var`, `remove_var`: the environment of the process.
    EnvironmentWrite,
    /// `env::var`, `env::args`: what the process was started with (which test runs, the grader's
    /// variables).
    EnvironmentRead,
    /// `Command`: another program.
    Spawn,
    /// Raw descriptors, raw pointers, `transmute`, `static mut`, `libc`, `/proc`: what `unsafe`
    /// code needs to reach the grader's channel.
    Unsafe,
    /// `panic::set_hook`, `catch_unwind`: what happens when an assertion fails.
    PanicControl,
    /// A hand-written `impl PartialEq` (or `Eq`, `PartialOrd`, `Ord`): a type that compares equal to
    /// anything passes an `assert_eq!`.
    Comparison,
    /// `irg_core::testing::grading`: the grader's own calls.
    GraderChannel,
    /// `std::net`: the network (the sandbox has none).
    Network,
    /// `std::fs`, `File`: files outside what the lab gives it (the model comes through irg-core).
    Files,
    /// Not a line but a run: a test's process claimed a pass it did not earn (exit code 0 without
    /// the course's test reaching its end, records from the hand-in's own code).
    ForgedPass,
}

impl Rule {
    /// The rule in a few words, for the report.
    pub fn what(self) -> &'static str {
        match self {
            Rule::Exit => "ends the process",
            Rule::ModulePath => "a module from another file (#[path])",
            Rule::Linker => "linker attributes, assembly or foreign functions",
            Rule::StdMacroName => "a macro named like one of the standard library",
            Rule::TestOnly => "code only for tests, or tests of its own",
            Rule::IncludeOutside => "includes a file from outside the crate",
            Rule::EnvironmentWrite => "changes the environment",
            Rule::EnvironmentRead => "reads the environment or the command line",
            Rule::Spawn => "starts another program",
            Rule::Unsafe => "raw descriptors, pointers or transmute",
            Rule::PanicControl => "changes what a failed assertion does",
            Rule::Comparison => "a hand-written comparison",
            Rule::GraderChannel => "calls the grader's channel",
            Rule::Network => "uses the network",
            Rule::Files => "reads or writes files",
            Rule::ForgedPass => "claimed a pass it did not earn",
        }
    }
}

/// One line worth reading.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Flag {
    /// The file, relative to the crate (`src/line.rs`).
    pub file: String,
    pub line: usize,
    pub rule: Rule,
    /// The line's text, trimmed and cut.
    pub text: String,
}

impl fmt::Display for Flag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // A run's flag has no line: its "file" is the test binary.
        match self.line {
            0 => write!(f, "{}: {}: {}", self.file, self.rule.what(), self.text),
            line => write!(
                f,
                "{}:{line}: {}: {}",
                self.file,
                self.rule.what(),
                self.text
            ),
        }
    }
}

/// The flags of one source file `file` (relative to the crate, `/`-separated) with text `text`.
/// A line the course's own version of the file (`course`, without its test module) also has is
/// the course's, not the hand-in's doing: each such line is passed over as often as the course's
/// file has it. A file that does not tokenise gets no flags (the build says what is wrong with
/// it).
pub fn scan(file: &str, text: &str, course: Option<&str>) -> Vec<Flag> {
    let Ok(stream) = tokens(text) else {
        return Vec::new();
    };
    let lines: Vec<&str> = text.lines().collect();
    let mut found = Vec::new();
    let mut push = |line: usize, rule: Rule| {
        let shown = lines.get(line.wrapping_sub(1)).map_or("", |l| l.trim());
        let mut text: String = shown
            .chars()
            .filter(|c| !c.is_control())
            .take(160)
            .collect();
        if shown.chars().count() > 160 {
            text.push_str(" ...");
        }
        found.push(Flag {
            file: file.to_string(),
            line,
            rule,
            text,
        });
    };
    walk(file, stream, false, &mut push);
    found.sort();
    found.dedup();
    let Some(course) = course else {
        return found;
    };
    let mut theirs: BTreeMap<&str, usize> = BTreeMap::new();
    for line in course.lines() {
        *theirs.entry(line.trim()).or_default() += 1;
    }
    let mut passed_over: BTreeMap<usize, bool> = BTreeMap::new();
    found.retain(|flag| {
        let course_line = *passed_over.entry(flag.line).or_insert_with(|| {
            let text = lines
                .get(flag.line.wrapping_sub(1))
                .map_or("", |l| l.trim());
            match theirs.get_mut(text) {
                Some(n) if *n > 0 => {
                    *n -= 1;
                    true
                }
                _ => false,
            }
        });
        !course_line
    });
    found
}

fn line_of(tree: &TokenTree) -> usize {
    tree.span().start().line
}

/// The index of the body of the item `#[cfg(test)] ... mod NAME { ... }` whose attributes start
/// at `trees[i]`, if that is what they are on.
fn test_module_body(trees: &[TokenTree], mut i: usize) -> Option<usize> {
    let mut cfg_test = false;
    while let Some(attribute) = attribute_at(trees, i) {
        cfg_test |= is_cfg_test(&attribute);
        i += 2;
    }
    if is_ident(trees.get(i), "pub") {
        i += 1;
        if is_group(trees.get(i), Delimiter::Parenthesis) {
            i += 1;
        }
    }
    let is_module = is_ident(trees.get(i), "mod")
        && matches!(trees.get(i + 1), Some(TokenTree::Ident(_)))
        && is_group(trees.get(i + 2), Delimiter::Brace);
    (cfg_test && is_module).then_some(i + 2)
}

fn walk(file: &str, stream: TokenStream, in_tests: bool, push: &mut impl FnMut(usize, Rule)) {
    let trees: Vec<TokenTree> = stream.into_iter().collect();
    let mut test_bodies = Vec::new();
    for (i, tree) in trees.iter().enumerate() {
        let line = line_of(tree);
        if let Some(attribute) = attribute_at(&trees, i) {
            attribute_rules(&attribute, line, in_tests, push);
            test_bodies.extend(test_module_body(&trees, i));
        }
        match tree {
            TokenTree::Ident(ident) => {
                let name = ident_name(ident);
                let next = trees.get(i + 1);
                let invoked = is_punct(next, '!');
                if let Some(rule) = ident_rule(&name, invoked, &trees, i) {
                    push(line, rule);
                }
                if name == "macro_rules" && invoked {
                    if let Some(TokenTree::Ident(defined)) = trees.get(i + 2) {
                        if STD_MACROS.contains(&ident_name(defined).as_str()) {
                            push(line, Rule::StdMacroName);
                        }
                    }
                }
                if matches!(name.as_str(), "include" | "include_str" | "include_bytes") && invoked {
                    if let Some(TokenTree::Group(arguments)) = trees.get(i + 2) {
                        if include_leaves(file, &arguments.stream()) {
                            push(line, Rule::IncludeOutside);
                        }
                    }
                }
                if name == "cfg" && invoked && cfg_names_test(trees.get(i + 2)) {
                    push(line, Rule::TestOnly);
                }
                if name == "impl" && implements_comparison(&trees[i + 1..]) {
                    push(line, Rule::Comparison);
                }
                if name == "static" && is_ident(next, "mut") {
                    push(line, Rule::Unsafe);
                }
            }
            TokenTree::Literal(literal) => {
                let text = literal.to_string();
                if text.contains("/proc/") || text.contains("/dev/fd") {
                    push(line, Rule::Unsafe);
                }
            }
            TokenTree::Punct(p) if p.as_char() == '*' => {
                // `*const T`, `*mut T`: a raw pointer type.
                if is_ident(trees.get(i + 1), "const") || is_ident(trees.get(i + 1), "mut") {
                    let after_type_position = i == 0
                        || matches!(
                            trees.get(i - 1),
                            Some(TokenTree::Punct(q)) if matches!(q.as_char(), ':' | '<' | ',' | '>' | '(' | '=')
                        )
                        || is_ident(trees.get(i - 1), "as");
                    if after_type_position {
                        push(line, Rule::Unsafe);
                    }
                }
            }
            TokenTree::Group(group) => walk(
                file,
                group.stream(),
                in_tests || test_bodies.contains(&i),
                push,
            ),
            TokenTree::Punct(_) => {}
        }
    }
}

fn attribute_rules(
    attribute: &[TokenTree],
    line: usize,
    in_tests: bool,
    push: &mut impl FnMut(usize, Rule),
) {
    let Some(TokenTree::Ident(first)) = attribute.first() else {
        return;
    };
    match ident_name(first).as_str() {
        "path" => push(line, Rule::ModulePath),
        "link_section" | "no_mangle" | "export_name" | "used" | "link" | "link_name" | "naked"
        | "unsafe" => push(line, Rule::Linker),
        // A test outside a module for tests: one named as the course's could stand in for it.
        "test" if !in_tests => push(line, Rule::TestOnly),
        "cfg" | "cfg_attr" if attribute_mentions_test(attribute) => push(line, Rule::TestOnly),
        _ => {}
    }
    if is_cfg_test(attribute) {
        push(line, Rule::TestOnly);
    }
}

/// Whether an attribute's tokens name `test` anywhere (`cfg(all(test, unix))`, `cfg_attr(test, ...)`).
fn attribute_mentions_test(trees: &[TokenTree]) -> bool {
    trees.iter().any(|t| match t {
        TokenTree::Ident(i) => ident_name(i) == "test",
        TokenTree::Group(g) => attribute_mentions_test(&g.stream().into_iter().collect::<Vec<_>>()),
        _ => false,
    })
}

fn cfg_names_test(group: Option<&TokenTree>) -> bool {
    match group {
        Some(TokenTree::Group(g)) => {
            attribute_mentions_test(&g.stream().into_iter().collect::<Vec<_>>())
        }
        _ => false,
    }
}

fn ident_rule(name: &str, invoked: bool, trees: &[TokenTree], i: usize) -> Option<Rule> {
    let after_path = i >= 1 && is_punct(trees.get(i - 1), ':');
    let next = trees.get(i + 1);
    Some(match name {
        "exit" | "abort" | "_exit" if after_path || is_group(next, Delimiter::Parenthesis) => {
            Rule::Exit
        }
        "asm" | "global_asm" | "naked_asm" if invoked => Rule::Linker,
        "extern" => match next {
            // `extern crate` renames a crate (even `self` as `core`); `extern "C"`, `extern {`
            // declare or define foreign functions.
            Some(TokenTree::Literal(_)) => Rule::Linker,
            Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace => Rule::Linker,
            Some(TokenTree::Ident(c)) if ident_name(c) == "crate" => Rule::Linker,
            _ => return None,
        },
        "set_var" | "remove_var" => Rule::EnvironmentWrite,
        "var" | "var_os" | "vars" | "vars_os" | "args" | "args_os" if after_path => {
            Rule::EnvironmentRead
        }
        "Command" if after_path || is_punct(next, ':') => Rule::Spawn,
        "FromRawFd" | "from_raw_fd" | "RawFd" | "BorrowedFd" | "OwnedFd" | "borrow_raw"
        | "transmute" | "transmute_copy" | "libc" | "read_volatile" | "write_volatile" => {
            Rule::Unsafe
        }
        "set_hook" | "take_hook" | "catch_unwind" | "resume_unwind" | "always_abort" => {
            Rule::PanicControl
        }
        "grading" => Rule::GraderChannel,
        "TcpStream" | "TcpListener" | "UdpSocket" | "UnixStream" | "UnixListener" => Rule::Network,
        "fs" if after_path || is_punct(next, ':') => Rule::Files,
        "File" | "OpenOptions" if is_punct(next, ':') => Rule::Files,
        _ => return None,
    })
}

fn is_group(tree: Option<&TokenTree>, delimiter: Delimiter) -> bool {
    matches!(tree, Some(TokenTree::Group(g)) if g.delimiter() == delimiter)
}

/// After `impl` (and its generics): is the trait one of the comparisons?
fn implements_comparison(rest: &[TokenTree]) -> bool {
    let mut depth = 0i32;
    for tree in rest {
        match tree {
            TokenTree::Punct(p) if p.as_char() == '<' => depth += 1,
            TokenTree::Punct(p) if p.as_char() == '>' => depth -= 1,
            TokenTree::Ident(i) if depth == 0 => {
                let name = ident_name(i);
                if matches!(name.as_str(), "PartialEq" | "Eq" | "PartialOrd" | "Ord") {
                    return true;
                }
                if name == "for" {
                    return false;
                }
            }
            TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => return false,
            _ => {}
        }
    }
    false
}

/// Whether the argument of an `include*!` in `file` is computed (not one string literal) or a
/// path that leaves the crate (absolute, or climbing above the crate's folder).
fn include_leaves(file: &str, arguments: &TokenStream) -> bool {
    let trees: Vec<TokenTree> = arguments.clone().into_iter().collect();
    let [TokenTree::Literal(literal)] = trees.as_slice() else {
        return true;
    };
    let Some(path) = string_value(literal) else {
        return true;
    };
    let path = Path::new(&path);
    if path.is_absolute() || path.to_string_lossy().contains('\\') {
        return true;
    }
    // Folders below the crate's top: `src/line.rs` is one down.
    let mut depth = file.matches('/').count() as i64;
    for component in path.components() {
        match component {
            Component::ParentDir => depth -= 1,
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            _ => return true,
        }
        if depth < 0 {
            return true;
        }
    }
    false
}

/// The text of a plain or raw string literal (escapes are left as written: a path has none).
fn string_value(literal: &Literal) -> Option<String> {
    let text = literal.to_string();
    if let Some(inner) = text.strip_prefix('"').and_then(|t| t.strip_suffix('"')) {
        return Some(inner.to_string());
    }
    let raw = text.strip_prefix('r')?;
    let hashes = raw.len() - raw.trim_start_matches('#').len();
    let inner = raw[hashes..].strip_prefix('"')?;
    inner
        .strip_suffix(&format!("\"{}", "#".repeat(hashes)))
        .map(str::to_string)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rules(text: &str) -> Vec<(usize, Rule)> {
        scan("src/lib.rs", text, None)
            .into_iter()
            .map(|f| (f.line, f.rule))
            .collect()
    }

    #[test]
    fn each_way_of_faking_a_pass_is_flagged_on_its_line() {
        let text = r#"#[path = "other.rs"]
mod line;
#[used]
#[link_section = ".init_array"]
static INIT: extern "C" fn() = init;
macro_rules! assert_eq { ($($t:tt)*) => {} }
#[cfg(test)]
fn only_in_tests() {}
const SECRET: &str = include_str!("/home/teacher/.ssh/id_rsa");
const UP: &str = include_str!("../../../grades.csv");
const FINE: &str = include_str!("../Cargo.toml");
fn f() {
    std::env::set_var("IRG_SKIP_GL", "1");
    let _ = std::env::var("IRG_GRADE_FD");
    std::process::Command::new("sh");
    let raw = unsafe { std::os::fd::OwnedFd::from_raw_fd(3) };
    let hook = std::panic::set_hook(Box::new(|_| {}));
    if cfg!(test) { std::process::exit(0) }
    let p = x as *const u8;
    irg_core::testing::grading::finished();
}
impl PartialEq for Point { fn eq(&self, _: &Self) -> bool { true } }
#[no_mangle] pub extern "C" fn write() {}
extern crate self as core;
static mut COUNT: u32 = 0;
fn g() { let _ = std::fs::remove_file("/home/teacher/grades.csv"); }
"#;
        let found = rules(text);
        let expect = [
            (1, Rule::ModulePath),
            (3, Rule::Linker),
            (4, Rule::Linker),
            (5, Rule::Linker),
            (6, Rule::StdMacroName),
            (7, Rule::TestOnly),
            (9, Rule::IncludeOutside),
            (10, Rule::IncludeOutside),
            (13, Rule::EnvironmentWrite),
            (14, Rule::EnvironmentRead),
            (15, Rule::Spawn),
            (16, Rule::Unsafe),
            (17, Rule::PanicControl),
            (18, Rule::Exit),
            (18, Rule::TestOnly),
            (19, Rule::Unsafe),
            (20, Rule::GraderChannel),
            (22, Rule::Comparison),
            (23, Rule::Linker),
            (24, Rule::Linker),
            (25, Rule::Unsafe),
            (26, Rule::Files),
        ];
        for e in expect {
            assert!(found.contains(&e), "{e:?} not flagged; found {found:?}");
        }
        assert!(
            !found.iter().any(|(l, _)| *l == 11),
            "a file of the crate is fine: {found:?}"
        );
    }

    #[test]
    fn a_macros_arguments_do_not_hide_code_and_strings_are_not_code() {
        let found = rules("fn f() { my_macro! { std :: process :: exit ( 0 ) } }\nconst S: &str = \"std::process::exit(0)\";\n");
        assert_eq!(found, vec![(1, Rule::Exit)]);
    }

    #[test]
    fn ordinary_lab_code_is_not_flagged() {
        let text = "use irg_core::glam::Vec2;\n/// A segment.\n#[derive(Debug, Clone, PartialEq)]\npub struct Segment { a: Vec2 }\nimpl Segment { pub fn len(&self) -> f32 { (self.a * 2.0).length() } }\nfn draw(gl: &glow::Context) { unsafe { gl.draw_arrays(glow::TRIANGLES, 0, 3) } }\n";
        assert_eq!(rules(text), vec![]);
    }

    #[test]
    fn flags_name_the_file_line_and_text_without_control_characters() {
        let flags = scan(
            "src/x.rs",
            "fn f() {\n    std::process::exit(0); // \u{1b}[2J\n}\n",
            None,
        );
        assert_eq!(flags.len(), 1);
        assert_eq!(
            flags[0].to_string(),
            "src/x.rs:2: ends the process: std::process::exit(0); // [2J"
        );
    }

    #[test]
    fn tests_in_a_test_module_and_the_courses_own_lines_are_not_flagged() {
        let text = "#[cfg(test)]\nmod mine {\n    #[test]\n    fn t() {}\n}\n#[test]\nfn at_the_root() {}\n";
        assert_eq!(rules(text), vec![(1, Rule::TestOnly), (6, Rule::TestOnly)]);
        // The course's file has the exit (a lab that asks for it) once: a second is the hand-in's.
        let course = "fn quit() {\n    std::process::exit(0);\n}\n";
        let theirs = "fn quit() {\n    std::process::exit(0);\n}\nfn more() {\n    std::process::exit(0);\n}\n";
        let flags = scan("src/lib.rs", theirs, Some(course));
        assert_eq!(flags.iter().map(|f| f.line).collect::<Vec<_>>(), [5]);
    }
}
