//! Rust source as the grader reads it: tokens (proc-macro2's own lexer, so comments, strings and
//! raw strings are what the compiler takes them for) with byte ranges in the text, and the items
//! the grader looks for at a file's top level.

use std::ops::Range;

use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};

/// The macros of the standard library that the course's tests may use: the instrumented tests
/// call each through `::std::`, and a hand-in that defines one by that name is a line to read.
pub const STD_MACROS: &[&str] = &[
    "assert",
    "assert_eq",
    "assert_ne",
    "assert_matches",
    "debug_assert",
    "debug_assert_eq",
    "debug_assert_ne",
    "panic",
    "unreachable",
    "unimplemented",
    "todo",
    "matches",
    "format",
    "format_args",
    "print",
    "println",
    "eprint",
    "eprintln",
    "write",
    "writeln",
    "vec",
    "concat",
    "stringify",
    "line",
    "column",
    "file",
    "module_path",
    "cfg",
    "env",
    "option_env",
    "include",
    "include_str",
    "include_bytes",
    "dbg",
    "thread_local",
    "compile_error",
];

/// The tokens of `text`, or why it is not Rust on its own (a delimiter left open, a string or a
/// comment not ended), with the line.
pub fn tokens(text: &str) -> Result<TokenStream, String> {
    text.parse::<TokenStream>().map_err(|e| {
        let at = e.span().start();
        if at.line > 0 {
            format!("line {}: {e}", at.line)
        } else {
            e.to_string()
        }
    })
}

/// The bytes of `text` that `tree` covers (a group from its opening to its closing delimiter).
pub fn range(tree: &TokenTree) -> Range<usize> {
    match tree {
        TokenTree::Group(g) => g.span_open().byte_range().start..g.span_close().byte_range().end,
        other => other.span().byte_range(),
    }
}

/// Whether `tree` is the punctuation `c`.
pub fn is_punct(tree: Option<&TokenTree>, c: char) -> bool {
    matches!(tree, Some(TokenTree::Punct(p)) if p.as_char() == c)
}

/// Whether `tree` is the identifier `name` (a raw `r#name` too: it is the same name).
pub fn is_ident(tree: Option<&TokenTree>, name: &str) -> bool {
    matches!(tree, Some(TokenTree::Ident(i)) if ident_name(i) == name)
}

/// An identifier's name without `r#`.
pub fn ident_name(ident: &proc_macro2::Ident) -> String {
    let text = ident.to_string();
    text.strip_prefix("r#").map_or(text.clone(), str::to_string)
}

/// Whether `trees[i]` and `trees[i + 1]` are `::` (the end of a path's previous segment).
pub fn is_path_separator(trees: &[TokenTree], i: usize) -> bool {
    matches!(
        (&trees.get(i), &trees.get(i + 1)),
        (Some(TokenTree::Punct(a)), Some(TokenTree::Punct(b)))
            if a.as_char() == ':' && a.spacing() == Spacing::Joint && b.as_char() == ':'
    )
}

/// An outer attribute `#[...]` starting at `trees[i]`: the bracket group's tokens.
pub fn attribute_at(trees: &[TokenTree], i: usize) -> Option<Vec<TokenTree>> {
    if !is_punct(trees.get(i), '#') {
        return None;
    }
    match trees.get(i + 1) {
        Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Bracket => {
            Some(g.stream().into_iter().collect())
        }
        _ => None,
    }
}

/// Whether an attribute's tokens are exactly `name` (`#[test]`) or `name(...)` / `name = ...`.
pub fn attribute_is(attribute: &[TokenTree], name: &str) -> bool {
    is_ident(attribute.first(), name)
}

/// Whether an attribute's tokens are `cfg(test)`.
pub fn is_cfg_test(attribute: &[TokenTree]) -> bool {
    if !is_ident(attribute.first(), "cfg") || attribute.len() != 2 {
        return false;
    }
    match &attribute[1] {
        TokenTree::Group(g) => {
            let inner: Vec<TokenTree> = g.stream().into_iter().collect();
            inner.len() == 1 && is_ident(inner.first(), "test")
        }
        _ => false,
    }
}

/// The byte range of the top-level item `#[cfg(test)] mod tests { ... }` (with its other
/// attributes and a visibility such as `pub(crate)`): the course's convention for a source
/// file's own tests.
pub fn test_module(stream: &TokenStream) -> Option<Range<usize>> {
    let trees: Vec<TokenTree> = stream.clone().into_iter().collect();
    let mut i = 0;
    while i < trees.len() {
        // An inner attribute (`#![...]`) belongs to the file, not to an item.
        if is_punct(trees.get(i), '#') && is_punct(trees.get(i + 1), '!') {
            i += 3;
            continue;
        }
        let start = i;
        let mut cfg_test = false;
        while let Some(attribute) = attribute_at(&trees, i) {
            cfg_test |= is_cfg_test(&attribute);
            i += 2;
        }
        let mut j = i;
        if is_ident(trees.get(j), "pub") {
            j += 1;
            if matches!(trees.get(j), Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Parenthesis)
            {
                j += 1;
            }
        }
        let is_tests = is_ident(trees.get(j), "mod")
            && is_ident(trees.get(j + 1), "tests")
            && matches!(trees.get(j + 2), Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace);
        if cfg_test && is_tests {
            return Some(range(&trees[start]).start..range(&trees[j + 2]).end);
        }
        i = if i == start { i + 1 } else { i };
    }
    None
}

/// The 1-based line and 1-based column (in characters, as `std::panic::Location` counts) of
/// the byte `offset` of `text`.
pub fn line_column(text: &str, offset: usize) -> (u32, u32) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..offset].chars().count() + 1;
    (line as u32, column as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_test_module_is_found_with_its_attributes() {
        let text = "//! docs\n#![allow(x)]\nfn f() {}\n\n/// the tests\n#[cfg(test)]\npub(crate) mod tests {\n    #[test]\n    fn t() {}\n}\n";
        let range = test_module(&tokens(text).unwrap()).expect("found");
        assert_eq!(
            &text[range],
            "/// the tests\n#[cfg(test)]\npub(crate) mod tests {\n    #[test]\n    fn t() {}\n}"
        );
        // Not `cfg(test)`, another name, a file module: not the course's module.
        for other in [
            "#[cfg(not(test))] mod tests {}",
            "#[cfg(test)] mod checks {}",
            "#[cfg(test)] mod tests;",
            "mod tests {}",
        ] {
            assert_eq!(test_module(&tokens(other).unwrap()), None, "{other}");
        }
    }

    #[test]
    fn text_that_is_not_rust_on_its_own_says_where() {
        let err = tokens("fn f() {\n    let s = \"open;\n}\n").unwrap_err();
        assert!(err.contains("line"), "{err}");
        assert!(tokens("mod m {\n").is_err());
        assert!(tokens("fn f() {} /* open").is_err());
        assert!(tokens("const S: &str = r#\"open").is_err());
        assert!(tokens("fn f() {}\n#[cfg(any())]\n").is_ok());
    }

    #[test]
    fn places_count_characters_as_the_compiler_does() {
        let text = "a\n  \"čć\"; x";
        assert_eq!(line_column(text, text.find('x').unwrap()), (2, 9));
        assert_eq!(line_column(text, 0), (1, 1));
    }
}
