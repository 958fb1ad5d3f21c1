//! Tidy: invariants of the repository that no compiler checks, held by reading the sources as text
//! (in the spirit of rust-analyzer's tidy test). Each test lists every violation as `path:line: what`.
//!
//! The Rust sources are read through a small lexer that blanks comments and string contents, so a
//! word in a doc comment or an error message never counts as code, and a path in code never counts
//! as a reference to a file.

use std::collections::{BTreeMap, HashSet};
use std::fs;
use std::path::{Component, Path, PathBuf};

// ---------------------------------------------------------------------------------------------
// 1. Layers inside irg-core
// ---------------------------------------------------------------------------------------------

/// The top-level modules of `crates/irg-core/src` and their layers: a module may use a module of its
/// own layer or a lower one. Layer 0 is pure CPU code, so it can be unit-tested without a context;
/// `gl` must not know about scenes, and nothing below the runtime depends on it, so the runtime can
/// change how it drives exercises without touching what they draw with.
const LAYERS: &[(&str, u8)] = &[
    ("input", 0),
    ("raster", 0),
    ("math", 0),
    ("geometry", 0),
    ("assets", 0),
    ("missing", 0),
    ("gl", 1),
    ("scene", 2),
    ("app", 3),
    ("testing", 4),
];

fn layer_of(module: &str) -> Option<u8> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|&(_, l)| l)
}

fn allowed_for(module: &str) -> String {
    let own = layer_of(module).unwrap_or(0);
    let names: Vec<&str> = LAYERS
        .iter()
        .filter(|&&(m, l)| l <= own && m != module)
        .map(|&(m, _)| m)
        .collect();
    names.join(", ")
}

#[test]
fn irg_core_modules_respect_layers() {
    let src = root().join("crates/irg-core/src");
    let mut v = Violations::default();

    // A module nobody ranked would pass silently, so a new one must be given a layer here.
    for entry in fs::read_dir(&src).expect("read crates/irg-core/src") {
        let path = entry.expect("directory entry").path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let module = name.strip_suffix(".rs").unwrap_or(&name);
        if module != "lib" && layer_of(module).is_none() {
            v.push(
                &path,
                1,
                format!("module `{module}` has no layer in tidy.rs's LAYERS"),
            );
        }
    }

    // `crate::Ctx` is `crate::app::Ctx` under another name: resolve what lib.rs brings to the root.
    let lib = lex(&read(&src.join("lib.rs"))).tokens();
    let mut root_names: BTreeMap<String, String> = BTreeMap::new();
    let mut depth = 0usize;
    for (i, t) in lib.iter().enumerate() {
        match t.text.as_str() {
            "{" => depth += 1,
            "}" => depth = depth.saturating_sub(1),
            "use" if depth == 0 => {
                let mut paths = Vec::new();
                parse_use_tree(&lib, i + 1, &[], &mut paths);
                for p in paths {
                    let bound = p.alias.clone().or_else(|| p.segments.last().cloned());
                    if let (Some(first), Some(bound)) = (p.segments.first(), bound) {
                        if layer_of(first).is_some() && bound != "*" {
                            root_names.insert(bound, first.clone());
                        }
                    }
                }
            }
            _ => {}
        }
    }
    let resolve = |name: &str| -> Option<String> {
        if layer_of(name).is_some() {
            Some(name.to_string())
        } else {
            root_names.get(name).cloned()
        }
    };

    for path in rust_files(&src) {
        let rel_to_src: Vec<String> = path
            .strip_prefix(&src)
            .unwrap()
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        if rel_to_src == ["lib.rs"] {
            continue;
        }
        // The module path of the file: src/gl/mod.rs is `gl`, src/gl/shader.rs is `gl::shader`.
        let mut module_path: Vec<String> = rel_to_src
            .iter()
            .map(|s| s.strip_suffix(".rs").unwrap_or(s).to_string())
            .collect();
        if module_path.last().map(String::as_str) == Some("mod") {
            module_path.pop();
        }
        let own = module_path[0].clone();
        let Some(own_layer) = layer_of(&own) else {
            continue; // already reported above
        };

        // One line per module reached, however many of its items a `use` group names.
        let mut reached: BTreeMap<(usize, String), Vec<String>> = BTreeMap::new();
        for (line, written) in root_paths(&module_path, &lex(&read(&path)).tokens()) {
            let Some(target) = written.segments.first().and_then(|f| resolve(f)) else {
                continue;
            };
            if target != own && layer_of(&target).unwrap() > own_layer {
                let item = format!("{}{}", written.prefix, written.segments.join("::"));
                reached.entry((line, target)).or_default().push(item);
            }
        }
        for ((line, target), items) in reached {
            v.push(
                &path,
                line,
                format!(
                    "`{own}` uses `{target}` ({}); `{own}` may use only: {}",
                    items.join(", "),
                    allowed_for(&own)
                ),
            );
        }
    }

    v.assert(
        "irg-core's modules use only their own layer or a lower one (see LAYERS in tests/tests/tidy.rs)",
    );
}

/// A path from the crate root as the code wrote it: `prefix` is `crate::` or the `super::`s that
/// climbed there, `segments` what follows.
struct RootPath {
    prefix: String,
    segments: Vec<String>,
}

/// Every path in a file of the module `module_path` (`["gl", "shader"]`) that starts at the crate
/// root, with its line: `crate::..` anywhere, `use crate::{..}` groups flattened, and `super::`
/// chains that climb out of the top-level module.
fn root_paths(module_path: &[String], toks: &[Token]) -> Vec<(usize, RootPath)> {
    let mut out = Vec::new();
    // Inline `mod x { .. }` blocks deepen the module path, which changes where `super` leads.
    let mut braces: Vec<bool> = Vec::new();
    let mut next_brace_is_mod = false;
    for (i, t) in toks.iter().enumerate() {
        match t.text.as_str() {
            "mod" if toks.get(i + 2).is_some_and(|b| b.text == "{") => next_brace_is_mod = true,
            "{" => {
                braces.push(next_brace_is_mod);
                next_brace_is_mod = false;
            }
            "}" => {
                braces.pop();
            }
            _ => {}
        }
        let depth = module_path.len() + braces.iter().filter(|&&m| m).count();
        let starts_path = i == 0 || toks[i - 1].text != "::";
        let from_root = if t.text == "crate" && next_is(toks, i, "::") {
            Some((i + 2, "crate::".to_string()))
        } else if t.text == "super" && starts_path && next_is(toks, i, "::") {
            let mut j = i;
            let mut climbs = 0;
            while toks.get(j).is_some_and(|s| s.text == "super") && next_is(toks, j, "::") {
                climbs += 1;
                j += 2;
            }
            (climbs >= depth).then(|| (j, "super::".repeat(climbs)))
        } else {
            None
        };
        if let Some((start, prefix)) = from_root {
            let mut paths = Vec::new();
            parse_use_tree(toks, start, &[], &mut paths);
            out.extend(paths.into_iter().map(|p| {
                let path = RootPath {
                    prefix: prefix.clone(),
                    segments: p.segments,
                };
                (t.line, path)
            }));
        }
    }
    out
}

fn next_is(toks: &[Token], i: usize, text: &str) -> bool {
    toks.get(i + 1).is_some_and(|t| t.text == text)
}

/// One path of a flattened `use` tree (`a::{b, c::d as e}` gives `a::b` and `a::c::d as e`), or of
/// a path in an expression, which is a tree without braces.
struct UsePath {
    segments: Vec<String>,
    alias: Option<String>,
}

/// Parses the use tree that starts at `toks[i]`, appending its paths to `out` under `prefix`, and
/// returns the index after it. Malformed input ends the tree early rather than panicking.
fn parse_use_tree(
    toks: &[Token],
    mut i: usize,
    prefix: &[String],
    out: &mut Vec<UsePath>,
) -> usize {
    let Some(t) = toks.get(i) else {
        return i;
    };
    if t.text == "{" {
        i += 1;
        while let Some(t) = toks.get(i) {
            if t.text == "}" {
                return i + 1;
            }
            let after = parse_use_tree(toks, i, prefix, out);
            match toks.get(after).map(|t| t.text.as_str()) {
                Some(",") => i = after + 1,
                Some("}") => return after + 1,
                _ => return after,
            }
        }
        return i;
    }
    let mut path = prefix.to_vec();
    path.push(t.text.clone());
    if t.text == "*" {
        out.push(UsePath {
            segments: path,
            alias: None,
        });
        return i + 1;
    }
    if !t.is_ident() {
        return i;
    }
    i += 1;
    if toks.get(i).is_some_and(|t| t.text == "::")
        && toks
            .get(i + 1)
            .is_some_and(|n| n.is_ident() || n.text == "{" || n.text == "*")
    {
        return parse_use_tree(toks, i + 1, &path, out);
    }
    let mut alias = None;
    if toks.get(i).is_some_and(|t| t.text == "as") {
        alias = toks.get(i + 1).map(|t| t.text.clone());
        i += 2;
    }
    out.push(UsePath {
        segments: path,
        alias,
    });
    i
}

// ---------------------------------------------------------------------------------------------
// 2. The window system stays inside the runtime
// ---------------------------------------------------------------------------------------------

#[test]
fn window_system_crates_only_in_the_runtime() {
    // Spelled in pieces so that a plain text search for these names does not find this file.
    let forbidden = [
        concat!("win", "it"),
        concat!("glu", "tin"),
        concat!("glu", "tin_", "win", "it"),
        concat!("raw_", "window_", "handle"),
    ];
    let runtime = root().join("crates/irg-core/src/app");
    let mut v = Violations::default();
    for path in workspace_rust_files() {
        if path.starts_with(&runtime) {
            continue;
        }
        for t in lex(&read(&path)).tokens() {
            if forbidden.contains(&t.text.as_str()) {
                v.push(
                    &path,
                    t.line,
                    format!(
                        "names `{}`; only crates/irg-core/src/app/ may, everything else sees \
                         irg-core's own `Ctx` and `Input`",
                        t.text
                    ),
                );
            }
        }
    }
    v.assert("the window-system crates are named only inside irg-core's runtime (src/app/)");
}

// ---------------------------------------------------------------------------------------------
// 3. Exercises never bind framebuffer 0
// ---------------------------------------------------------------------------------------------

#[test]
fn exercises_never_bind_framebuffer_zero() {
    let mut v = Violations::default();
    for path in workspace_rust_files() {
        if !is_exercise_file(&path) {
            continue;
        }
        let toks = lex(&read(&path)).tokens();
        for (i, t) in toks.iter().enumerate() {
            if t.text != "bind_framebuffer" || !next_is(&toks, i, "(") {
                continue;
            }
            // The framebuffer is the last argument both of `gl.bind_framebuffer(target, fb)` and of
            // `HasContext::bind_framebuffer(gl, target, fb)`.
            if last_argument(&toks, i + 1) == ["None"] {
                v.push(
                    &path,
                    t.line,
                    "binds framebuffer 0 (`bind_framebuffer(.., None)`); call `ctx.bind_screen()`, \
                     which also works headless"
                        .to_string(),
                );
            }
        }
    }
    v.assert("exercises bind the screen with ctx.bind_screen(), never framebuffer 0");
}

fn is_exercise_file(path: &Path) -> bool {
    let Ok(rel) = path.strip_prefix(root().join("crates")) else {
        return false;
    };
    let krate = rel
        .components()
        .next()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .unwrap_or_default();
    krate.starts_with("vjezba") || krate.starts_with("primjer-")
}

/// The tokens of the last argument of the call whose `(` is `toks[open]` (a trailing comma
/// ends no argument).
fn last_argument(toks: &[Token], open: usize) -> Vec<&str> {
    let mut depth = 1usize;
    let mut args: Vec<Vec<&str>> = vec![Vec::new()];
    for t in &toks[open + 1..] {
        match t.text.as_str() {
            "(" | "[" | "{" => depth += 1,
            ")" | "]" | "}" => {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            "," if depth == 1 => {
                args.push(Vec::new());
                continue;
            }
            _ => {}
        }
        args.last_mut().unwrap().push(t.text.as_str());
    }
    if args.len() > 1 && args.last().is_some_and(Vec::is_empty) {
        args.pop();
    }
    args.pop().unwrap_or_default()
}

// ---------------------------------------------------------------------------------------------
// 4. Every module says what it is
// ---------------------------------------------------------------------------------------------

#[test]
fn every_module_starts_with_a_module_doc() {
    let root = root();
    let mut dirs: Vec<PathBuf> = vec![root.join("tests/src"), root.join("xtask/src")];
    dirs.extend(crate_dirs().into_iter().map(|c| c.join("src")));
    let mut v = Violations::default();
    for dir in dirs {
        for path in rust_files(&dir) {
            let text = read(&path);
            let first = text.lines().enumerate().find(|(_, l)| !l.trim().is_empty());
            match first {
                Some((_, line)) if line.trim_start().starts_with("//!") => {}
                Some((n, _)) => v.push(
                    &path,
                    n + 1,
                    "the first line is not a `//!` comment saying what this module is for".into(),
                ),
                None => v.push(&path, 1, "the file is empty".into()),
            }
        }
    }
    v.assert("every module file starts with a `//!` line");
}

// ---------------------------------------------------------------------------------------------
// 5. The headless runner keeps each platform in its path's file
// ---------------------------------------------------------------------------------------------

/// The files of `crates/irg-core/src/app/headless/` that may name a platform (`cfg(windows)`,
/// `target_os`, ...), each for a reason. The others (the runner, the framebuffer, the invisible
/// window's hand-off) are the same on every system, so a fix for a Mac or a Windows PC touches
/// only the file of its path.
const HEADLESS_PLATFORM_FILES: &[(&str, &str)] = &[
    (
        "mod.rs",
        "declares each path's module only where its API exists",
    ),
    (
        "choice.rs",
        "the platform's default paths, and why a path is missing on this platform",
    ),
    ("egl.rs", "the EGL device's path"),
    ("cgl.rs", "macOS' CGL path"),
];

#[test]
fn headless_platform_code_stays_in_its_paths_file() {
    let platform = [
        "target_os",
        "target_vendor",
        "target_family",
        "target_env",
        "target_arch",
        "windows",
        "unix",
    ];
    let dir = root().join("crates/irg-core/src/app/headless");
    let files = rust_files(&dir);
    let mut v = Violations::default();
    for (name, _) in HEADLESS_PLATFORM_FILES {
        if !files.iter().any(|f| f.ends_with(name)) {
            v.push(
                &dir.join(name),
                1,
                "named in HEADLESS_PLATFORM_FILES but missing".into(),
            );
        }
    }
    for path in &files {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
        if HEADLESS_PLATFORM_FILES
            .iter()
            .any(|(n, _)| name.as_deref() == Some(*n))
        {
            continue;
        }
        for t in lex(&read(path)).tokens() {
            if platform.contains(&t.text.as_str()) {
                v.push(
                    path,
                    t.line,
                    format!(
                        "names the platform (`{}`): platform code of the headless runner lives in \
                         its path's file (HEADLESS_PLATFORM_FILES of tests/tests/tidy.rs)",
                        t.text
                    ),
                );
            }
        }
    }
    v.assert("the headless runner's platform code stays in the files of its paths");
}

// ---------------------------------------------------------------------------------------------
// 6. Comments and documents point only to files that exist
// ---------------------------------------------------------------------------------------------

/// The extensions of the files a comment may point to.
const REFERENCED_EXTENSIONS: &[&str] = &[
    "md", "rs", "toml", "vert", "frag", "geom", "glsl", "png", "obj", "mtl",
];

/// Names that comments mention although they are not in the repository, each for a reason.
const NOT_IN_REPOSITORY: &[(&str, &str)] = &[
    (
        "path/to/model.obj",
        "vjezba4's README: a placeholder for any model of the user's",
    ),
    (
        "resources/course/glava/glava.obj",
        "where the READMEs tell users to put the course's own robot head (git ignores the folder)",
    ),
    (
        "-actual.png",
        "what a golden mismatch writes beside the reference",
    ),
    (
        "-diff.png",
        "what a golden mismatch writes beside the reference",
    ),
    ("report.md", "the page the grader writes for each hand-in"),
];

#[test]
fn comments_point_to_files_that_exist() {
    let root = root();
    let files = repository_files();
    let names: HashSet<String> = files
        .iter()
        .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    let rel_files: Vec<String> = files.iter().map(|f| rel(f)).collect();

    let mut v = Violations::default();
    for path in &files {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        let lines: Vec<(usize, String)> = match ext {
            "rs" => lex(&read(path)).comments,
            "md" => read(path)
                .lines()
                .enumerate()
                .map(|(n, l)| (n + 1, l.to_string()))
                .collect(),
            _ => continue,
        };
        for (line, text) in lines {
            for mention in file_mentions(&text) {
                if NOT_IN_REPOSITORY.iter().any(|(n, _)| *n == mention)
                    || exists_for(&mention, path, &root, &names, &rel_files)
                {
                    continue;
                }
                v.push(
                    path,
                    line,
                    format!("mentions `{mention}`, which is not in the repository"),
                );
            }
        }
    }
    v.assert(
        "comments and documents mention only files of the repository (or a name in \
         NOT_IN_REPOSITORY of tests/tests/tidy.rs)",
    );
}

/// The words of `text` that look like a file of the repository: a path-like word ending in one of
/// [`REFERENCED_EXTENSIONS`], without URLs, without placeholders such as `<name>.png` or
/// `C:\...\tex.png`, and without what `--screenshot` is told to write.
fn file_mentions(text: &str) -> Vec<String> {
    let path_char = |c: char| c.is_ascii_alphanumeric() || "_./-".contains(c);
    let placeholder_char = |c: char| "<>*{}$".contains(c);
    let mut out = Vec::new();
    let mut previous = "";
    for word in text.split_whitespace() {
        let written = previous.ends_with("--screenshot");
        previous = word;
        if written || word.contains("://") || word.starts_with("www.") || word.contains("...") {
            continue;
        }
        for piece in word.split(|c: char| !path_char(c) && !placeholder_char(c)) {
            let piece = piece.trim_end_matches(['.', '-', '/']);
            let Some((stem, ext)) = piece.rsplit_once('.') else {
                continue;
            };
            if !REFERENCED_EXTENSIONS.contains(&ext)
                || stem.is_empty()
                || stem.ends_with('/')
                || piece.contains(placeholder_char)
                || is_numbered_placeholder(stem)
            {
                continue;
            }
            out.push(piece.trim_start_matches("./").to_string());
        }
    }
    out
}

/// `vjezbaN.rs` or `N.png`: an `N` that stands for a number, not the end of an upper-case name.
fn is_numbered_placeholder(stem: &str) -> bool {
    let file = stem.rsplit('/').next().unwrap_or(stem);
    let mut chars = file.chars().rev();
    chars.next() == Some('N') && !chars.next().is_some_and(|c| c.is_ascii_uppercase())
}

/// Whether `mention`, written in `file`, names a file of the repository: from the root, from the
/// file's own folder, inside some crate (`src/..`, `tests/..`), in `shaders/` or `resources/` (where
/// the asset resolver looks), or, for a bare name or a model-relative path such as
/// `textures/_Diffuse.png`, as the end of some repository path.
fn exists_for(
    mention: &str,
    file: &Path,
    root: &Path,
    names: &HashSet<String>,
    rel_files: &[String],
) -> bool {
    if !mention.contains('/') {
        return names.contains(mention);
    }
    let mut bases: Vec<PathBuf> = vec![root.to_path_buf(), file.parent().unwrap().to_path_buf()];
    bases.extend(crate_dirs());
    bases.push(root.join("tests"));
    bases.push(root.join("xtask"));
    bases.push(root.join("shaders"));
    bases.push(root.join("resources"));
    let inside = |p: &Path| normalize(p).is_some_and(|p| p.starts_with(root) && p.exists());
    if bases.iter().any(|b| inside(&b.join(mention))) {
        return true;
    }
    !mention.starts_with("..")
        && rel_files
            .iter()
            .any(|f| f.ends_with(&format!("/{mention}")))
}

/// `a/b/../c` as `a/c`, without touching the file system (so a path out of the repository through
/// `..` is seen as one).
fn normalize(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::CurDir => {}
            c => out.push(c),
        }
    }
    Some(out)
}

// ---------------------------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------------------------

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ is one level below the workspace root")
        .to_path_buf()
}

fn rel(path: &Path) -> String {
    let root = root();
    let rel = path.strip_prefix(&root).unwrap_or(path);
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// Folders that are build output or not ours, never part of what the checks read.
fn is_skipped_dir(path: &Path) -> bool {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    matches!(name.as_deref(), Some("target" | "dist" | ".git"))
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        if kind.is_dir() {
            if !is_skipped_dir(&path) {
                walk(&path, out);
            }
        } else if kind.is_file() {
            out.push(path);
        }
    }
}

/// Every file of the repository below the root, in a stable order.
fn repository_files() -> Vec<PathBuf> {
    let mut out = Vec::new();
    walk(&root(), &mut out);
    out.sort();
    out
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    walk(dir, &mut out);
    out.retain(|p| p.extension().is_some_and(|e| e == "rs"));
    out.sort();
    out
}

fn crate_dirs() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = fs::read_dir(root().join("crates"))
        .expect("read crates/")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("Cargo.toml").exists())
        .collect();
    dirs.sort();
    dirs
}

/// The Rust files of every workspace member: the crates, the cross-crate tests and xtask.
fn workspace_rust_files() -> Vec<PathBuf> {
    let root = root();
    let mut out = rust_files(&root.join("crates"));
    out.extend(rust_files(&root.join("tests")));
    out.extend(rust_files(&root.join("xtask")));
    out
}

// ---------------------------------------------------------------------------------------------
// Reporting
// ---------------------------------------------------------------------------------------------

#[derive(Default)]
struct Violations(Vec<String>);

impl Violations {
    fn push(&mut self, path: &Path, line: usize, what: String) {
        self.0.push(format!("{}:{line}: {what}", rel(path)));
    }

    fn assert(self, rule: &str) {
        assert!(
            self.0.is_empty(),
            "{rule}; {} violation(s):\n{}\n",
            self.0.len(),
            self.0.join("\n")
        );
    }
}

// ---------------------------------------------------------------------------------------------
// A lexer just good enough for the checks
// ---------------------------------------------------------------------------------------------

/// A Rust file split into code and comments.
struct Lexed {
    /// The source with every comment and the contents of every string and character literal
    /// replaced by spaces; lines stay where they were.
    code: String,
    /// The text of every comment (doc comments included), per line.
    comments: Vec<(usize, String)>,
}

struct Token {
    text: String,
    line: usize,
}

impl Token {
    fn is_ident(&self) -> bool {
        self.text
            .chars()
            .next()
            .is_some_and(|c| c == '_' || c.is_alphabetic())
    }
}

fn is_ident_char(c: char) -> bool {
    c == '_' || c.is_alphanumeric()
}

fn lex(src: &str) -> Lexed {
    let s: Vec<char> = src.chars().collect();
    let mut code = String::with_capacity(src.len());
    let mut comments: Vec<(usize, String)> = Vec::new();
    let mut line = 1;
    let mut i = 0;
    // Blanks `s[from..to]` into `code`, keeping newlines, and returns the text it blanked per line.
    let blank = |code: &mut String, line: &mut usize, from: usize, to: usize| {
        let mut pieces = vec![(*line, String::new())];
        for &c in &s[from..to] {
            if c == '\n' {
                code.push('\n');
                *line += 1;
                pieces.push((*line, String::new()));
            } else {
                code.push(' ');
                pieces.last_mut().unwrap().1.push(c);
            }
        }
        pieces
    };
    while i < s.len() {
        let c = s[i];
        let next = s.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            let end = s[i..]
                .iter()
                .position(|&c| c == '\n')
                .map_or(s.len(), |p| i + p);
            comments.extend(blank(&mut code, &mut line, i, end));
            i = end;
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            let mut j = i;
            while j < s.len() {
                if s[j] == '/' && s.get(j + 1) == Some(&'*') {
                    depth += 1;
                    j += 2;
                } else if s[j] == '*' && s.get(j + 1) == Some(&'/') {
                    depth -= 1;
                    j += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    j += 1;
                }
            }
            comments.extend(blank(&mut code, &mut line, i, j));
            i = j;
        } else if let Some((open, hashes)) = string_start(&s, i) {
            // Keep the prefix and the quotes, blank the contents.
            code.extend(&s[i..=open]);
            let n = hashes.unwrap_or(0);
            let mut j = open + 1;
            while j < s.len() {
                match s[j] {
                    '\\' if hashes.is_none() => j += 2,
                    '"' if s[j + 1..].iter().take(n).filter(|&&h| h == '#').count() == n => break,
                    _ => j += 1,
                }
            }
            let close = j.min(s.len());
            blank(&mut code, &mut line, open + 1, close);
            let end = (close + 1 + n).min(s.len());
            code.extend(&s[close..end]);
            i = end;
        } else if c == '\'' && (i == 0 || !is_ident_char(s[i - 1]) || s[i - 1] == 'b') {
            // A character literal ('a', '\n', '\u{7f}'), or else a lifetime or label, left as is.
            let end = if next == Some('\\') {
                (i + 3..s.len()).find(|&j| s[j] == '\'')
            } else if s.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            if let Some(end) = end {
                code.push('\'');
                blank(&mut code, &mut line, i + 1, end);
                code.push('\'');
                i = end + 1;
            } else {
                code.push('\'');
                i += 1;
            }
        } else {
            if c == '\n' {
                line += 1;
            }
            code.push(c);
            i += 1;
        }
    }
    comments.retain(|(_, t)| !t.trim().is_empty());
    Lexed { code, comments }
}

/// If a string literal starts at `s[i]` (`"`, `b"`, `c"`, `r"`, `r#"`, `br##"` ...), the index of
/// its opening quote and, for a raw string, its number of `#`.
fn string_start(s: &[char], i: usize) -> Option<(usize, Option<usize>)> {
    if i > 0 && is_ident_char(s[i - 1]) {
        return None;
    }
    let mut j = i;
    if matches!(s.get(j), Some('b' | 'c')) {
        j += 1;
    }
    let raw = s.get(j) == Some(&'r');
    if raw {
        j += 1;
    }
    let mut hashes = 0;
    while raw && s.get(j) == Some(&'#') {
        hashes += 1;
        j += 1;
    }
    (s.get(j) == Some(&'"')).then_some((j, raw.then_some(hashes)))
}

impl Lexed {
    /// Identifiers, `::` and single punctuation characters of the code, with their lines.
    fn tokens(&self) -> Vec<Token> {
        let s: Vec<char> = self.code.chars().collect();
        let mut out = Vec::new();
        let mut line = 1;
        let mut i = 0;
        while i < s.len() {
            let c = s[i];
            if c == '\n' {
                line += 1;
                i += 1;
            } else if c.is_whitespace() {
                i += 1;
            } else if is_ident_char(c) {
                let start = i;
                while i < s.len() && is_ident_char(s[i]) {
                    i += 1;
                }
                out.push(Token {
                    text: s[start..i].iter().collect(),
                    line,
                });
            } else if c == ':' && s.get(i + 1) == Some(&':') {
                out.push(Token {
                    text: "::".into(),
                    line,
                });
                i += 2;
            } else {
                out.push(Token {
                    text: c.to_string(),
                    line,
                });
                i += 1;
            }
        }
        out
    }
}

// ---------------------------------------------------------------------------------------------
// The checkers' own tests: a check that cannot fail proves nothing
// ---------------------------------------------------------------------------------------------

#[test]
fn lexer_keeps_comments_and_strings_out_of_the_code() {
    let src =
        "let a = \"crate::app\"; // crate::app\nlet b = r#\"x\"y\"#; /* a /* b */ c */ 'x' 'a\n";
    let lexed = lex(src);
    assert!(!lexed.code.contains("crate"), "{}", lexed.code);
    assert!(
        !lexed.code.contains('y') && lexed.code.contains("'a"),
        "{}",
        lexed.code
    );
    assert_eq!(lexed.code.lines().count(), 2);
    assert_eq!(lexed.comments[0], (1, "// crate::app".to_string()));
}

#[test]
fn use_trees_flatten() {
    let toks = lex("{a::{b, c::d as e}, f, g::*}").tokens();
    let mut paths = Vec::new();
    parse_use_tree(&toks, 0, &[], &mut paths);
    let flat: Vec<String> = paths
        .iter()
        .map(|p| {
            format!(
                "{}{}",
                p.segments.join("::"),
                p.alias
                    .as_deref()
                    .map(|a| format!(" as {a}"))
                    .unwrap_or_default()
            )
        })
        .collect();
    assert_eq!(flat, ["a::b", "a::c::d as e", "f", "g::*"]);
}

#[test]
fn mentions_skip_urls_and_placeholders() {
    let found = file_mentions(
        "see `shaders/x/a.frag`, DESIGN.md. https://x.org/a.md <name>.png {n}.obj vjezbaN.rs *.png \
         C:\\...\\tex.png --screenshot out.png",
    );
    assert_eq!(found, ["shaders/x/a.frag", "DESIGN.md"]);
}

#[test]
fn root_paths_follow_crate_and_climbing_super() {
    let src = "use crate::{app::Ctx, math::{self, Plane}};\n\
               use super::Sibling;\n\
               mod tests {\n\
                   use super::super::Cousin;\n\
                   use super::super::super::gl::Shader;\n\
               }\n\
               fn f() { super::super::scene::x(); crate::Ctx::new(); }\n";
    let module = ["math".to_string(), "solve".to_string()];
    let found: Vec<String> = root_paths(&module, &lex(src).tokens())
        .into_iter()
        .map(|(line, p)| format!("{line}: {}{}", p.prefix, p.segments.join("::")))
        .collect();
    assert_eq!(
        found,
        [
            "1: crate::app::Ctx",
            "1: crate::math::self",
            "1: crate::math::Plane",
            "5: super::super::super::gl::Shader",
            "7: super::super::scene::x",
            "7: crate::Ctx::new",
        ]
    );
}

#[test]
fn last_argument_of_both_call_forms() {
    let last = |src: &str| -> String {
        let toks = lex(src).tokens();
        let open = toks.iter().position(|t| t.text == "(").unwrap();
        last_argument(&toks, open).concat()
    };
    assert_eq!(last("gl.bind_framebuffer(glow::FRAMEBUFFER, None)"), "None");
    assert_eq!(
        last("bind_framebuffer(\n    glow::FRAMEBUFFER,\n    None,\n)"),
        "None"
    );
    assert_eq!(
        last("HasContext::bind_framebuffer(&gl, t, Some(f(a, b)))"),
        "Some(f(a,b))"
    );
}
