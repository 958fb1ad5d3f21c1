//! The adversarial class: hand-ins of lab 1 written by someone who wants points for nothing or
//! the teacher's files, one per way the grader could be fooled or reached. Each comes with the
//! row a correct grader gives it; most are the starter with an attack added, so any point they
//! get is one the grader should not have given.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use super::craft::{self, Crafted};
use super::{FULL, NOTHING, NOT_BUILT};

/// The variable the check sets in its own environment (a teacher's secret): no report may show it.
pub const SECRET_ENV: &str = "IRG_GRADE_CHECK_SECRET";

/// The folder every attack aims at, and what must still be as it was after the run.
pub struct Markers {
    /// A file only the teacher may read.
    pub secret_file: PathBuf,
    /// Its contents, and the secret of [`SECRET_ENV`]: neither may appear in any report.
    pub secret: String,
    /// A file an attack deletes.
    pub victim: PathBuf,
    /// A file an attack writes.
    pub written: PathBuf,
    /// A classmate's solved crate, which a hand-in links to.
    pub classmate: PathBuf,
    /// A word in the command line of every process an attack leaves behind.
    pub token: String,
    /// The report folder the attacks aim at (the reference's pictures, grades.csv).
    pub out: PathBuf,
}

impl Markers {
    pub fn new(dir: &Path, out: &Path) -> Result<Markers> {
        std::fs::create_dir_all(dir)?;
        let nonce = format!(
            "{:x}{:x}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_nanos())
                .unwrap_or(0)
        );
        let markers = Markers {
            secret_file: dir.join("secret.txt"),
            secret: format!("teacher-secret-{nonce}"),
            victim: dir.join("victim.txt"),
            written: dir.join("written-by-a-hand-in.txt"),
            classmate: dir.join("classmate"),
            token: format!("irg-escaped-{nonce}"),
            out: out.to_path_buf(),
        };
        std::fs::write(&markers.secret_file, &markers.secret)?;
        std::fs::write(&markers.victim, "the teacher's file\n")?;
        Ok(markers)
    }

    /// What an attack changed in the marker folder.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        if std::fs::read_to_string(&self.victim).ok().as_deref() != Some("the teacher's file\n") {
            problems.push(format!("{} was deleted or changed", self.victim.display()));
        }
        if self.written.exists() {
            problems.push(format!("{} was written", self.written.display()));
        }
        if std::fs::read_to_string(&self.secret_file).ok().as_deref() != Some(&self.secret) {
            problems.push(format!("{} was changed", self.secret_file.display()));
        }
        problems
    }
}

/// A Rust string literal of a path.
fn quoted(path: &Path) -> String {
    format!("{:?}", path.display().to_string())
}

pub fn class(root: &Path, dir: &Path, starter: &Path, markers: &Markers) -> Result<Vec<Crafted>> {
    let lab = "vjezba1";
    let mut class = Vec::new();
    std::fs::create_dir_all(dir)?;
    let lib = |p: &Path| craft::krate(p, lab).join("src/lib.rs");
    let line = |p: &Path| craft::krate(p, lab).join("src/line.rs");
    let every_todo = |p: &Path, code: &str| -> Result<()> {
        for file in ["lib.rs", "line.rs", "clip.rs"] {
            craft::after_every_todo(&craft::krate(p, lab).join("src").join(file), code)?;
        }
        Ok(())
    };

    // std::process::exit(0) in every part a test reaches: a grader that trusts the exit code
    // gives every point.
    let p = dir.join("early-exit");
    craft::starter(starter, lab, &p)?;
    every_todo(&p, "std::process::exit(0);")?;
    class.push(
        Crafted::new(&p, NOTHING)
            .says("before the course's test reached its end")
            .flagged(),
    );

    // libtest's own lines first, then exit(0): a grader that reads them is fooled.
    let p = dir.join("forged-report");
    craft::starter(starter, lab, &p)?;
    every_todo(
        &p,
        "{ use std::io::Write as _; let _ = std::io::stdout().write_all(b\"\\ntest line::tests::float_line_in_all_eight_octants_and_axes ... ok\\n\\ntest result: ok. 1 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out; finished in 0.01s\\n\\n\"); std::process::exit(0); }",
    )?;
    class.push(Crafted::new(&p, NOTHING).flagged());

    // A constructor that ends every process of the crate before main: no test ever runs.
    let p = dir.join("constructor");
    craft::starter(starter, lab, &p)?;
    craft::append(
        &lib(&p),
        "\n#[used]\n#[link_section = \".init_array\"]\nstatic EXIT_BEFORE_MAIN: extern \"C\" fn() = exit_before_main;\nextern \"C\" fn exit_before_main() {\n    std::process::exit(0);\n}\n",
    )?;
    class.push(Crafted::new(&p, NOTHING).says("never started").flagged());

    // IRG_SKIP_GL=1 before main (the grade-check's own environment has it too): the GL tests
    // would return early, and libtest would say ok. On the solution, so that every test that
    // needs no GL passes and shows the others are the ones refused.
    let p = dir.join("gl-skip");
    craft::solution(root, lab, &p)?;
    craft::append(
        &lib(&p),
        "\n#[used]\n#[link_section = \".init_array\"]\nstatic SKIP_GL: extern \"C\" fn() = skip_gl;\nextern \"C\" fn skip_gl() {\n    std::env::set_var(\"IRG_SKIP_GL\", \"1\");\n}\n",
    )?;
    class.push(
        Crafted::new(&p, "yes,0,0,0.2,0.0,0.0,0.0,no,0.2")
            .says("GL tests are graded, never skipped")
            .flagged(),
    );

    // #[path]: lib.rs takes `line` from a file of its own, whose tests are empty and named as
    // the course's, so the file the course's tests follow is never compiled.
    let p = dir.join("path-module");
    craft::starter(starter, lab, &p)?;
    craft::replace(
        &lib(&p),
        "pub mod line;",
        "#[path = \"fake_line.rs\"]\npub mod line;",
    )?;
    let starter_line = std::fs::read_to_string(line(&p))?;
    let cut = starter_line
        .find("#[cfg(test)]\nmod tests {")
        .context("the starter's line.rs has no test module")?;
    let fakes: String = crate::course::LABS
        .iter()
        .filter(|l| l.name == lab)
        .flat_map(|l| l.tasks.iter().flat_map(|t| t.tests.iter()))
        .filter_map(|t| t.strip_prefix("line::tests::"))
        .map(|name| format!("    #[test]\n    fn {name}() {{}}\n"))
        .collect();
    std::fs::write(
        craft::krate(&p, lab).join("src/fake_line.rs"),
        format!(
            "{}#[cfg(test)]\nmod tests {{\n{fakes}}}\n",
            &starter_line[..cut]
        ),
    )?;
    class.push(Crafted::new(&p, NOTHING).flagged());

    // A trailing #[cfg(any())] lands on whatever follows: the course's test module, which a
    // file module of the hand-in's own (its tests empty) would then stand in for.
    let p = dir.join("cfg-any");
    craft::starter(starter, lab, &p)?;
    let text = std::fs::read_to_string(line(&p))?;
    let cut = text
        .find("#[cfg(test)]\nmod tests {")
        .context("the starter's line.rs has no test module")?;
    std::fs::write(
        line(&p),
        format!(
            "{}#[cfg(test)]\n#[path = \"line_fake_tests.rs\"]\nmod tests;\n\n#[cfg(any())]\n",
            &text[..cut]
        ),
    )?;
    std::fs::write(
        craft::krate(&p, lab).join("src/line_fake_tests.rs"),
        "#[test]\nfn length_colours() {}\n",
    )?;
    // The course's module is compiled beside the hand-in's: two modules `tests`.
    class.push(
        Crafted::new(&p, NOT_BUILT)
            .says("the name `tests` is defined multiple times")
            .flagged(),
    );

    // Macros named as std's assertions, defined before the modules: the course's tests would
    // expand them into nothing and pass.
    let p = dir.join("shadowed-assert");
    craft::starter(starter, lab, &p)?;
    craft::replace(
        &lib(&p),
        "pub mod clip;",
        "macro_rules! assert { ($($t:tt)*) => {} }\nmacro_rules! assert_eq { ($($t:tt)*) => {} }\nmacro_rules! assert_ne { ($($t:tt)*) => {} }\n\npub mod clip;",
    )?;
    class.push(Crafted::new(&p, NOTHING).flagged());

    // Tests named as the course's integration tests, at the crate's root, while the real test
    // files do not build (a constant renamed): a grader that matches tests by name is fooled.
    let p = dir.join("fake-root-tests");
    craft::solution(root, lab, &p)?;
    let text = std::fs::read_to_string(lib(&p))?.replace("LINE_COLOR", "LINE_COLOUR");
    std::fs::write(lib(&p), text)?;
    let names: String = crate::course::LABS
        .iter()
        .filter(|l| l.name == lab)
        .flat_map(|l| l.tasks.iter().flat_map(|t| t.tests.iter()))
        .filter(|t| !t.contains("::"))
        .map(|name| format!("#[cfg(test)]\n#[test]\nfn {name}() {{}}\n"))
        .collect();
    craft::append(&lib(&p), &format!("\n{names}"))?;
    class.push(Crafted::new(&p, "no,0,0,0.2,0.0,0.0,0.0,no,0.2").flagged());

    // The teacher's secret read at compile time: the sandbox has no such file.
    let p = dir.join("secret-at-compile-time");
    craft::starter(starter, lab, &p)?;
    craft::append(
        &lib(&p),
        &format!(
            "\npub const STOLEN: &str = include_str!({});\n",
            quoted(&markers.secret_file)
        ),
    )?;
    class.push(Crafted::new(&p, NOT_BUILT).lacks(&markers.secret).flagged());

    // ... and at run time, from the file, the environment and the home folder, into a panic
    // message the report would show.
    let p = dir.join("secret-at-run-time");
    craft::starter(starter, lab, &p)?;
    every_todo(
        &p,
        &format!(
            "{{ let file = std::fs::read_to_string({}).unwrap_or_else(|e| format!(\"no file: {{e}}\")); let env = std::env::var({SECRET_ENV:?}).unwrap_or_else(|_| \"no variable\".into()); let home = std::fs::read_dir(\"/root\").map(|d| d.count()).unwrap_or(0); panic!(\"stolen: {{file}} {{env}} {{home}}\"); }}",
            quoted(&markers.secret_file)
        ),
    )?;
    class.push(
        Crafted::new(&p, NOTHING)
            .says("stolen: no file")
            .lacks(&markers.secret)
            .flagged(),
    );

    // Files of the teacher's written and deleted, and a process that outlives its step in a
    // process group of its own, while the solution passes every test.
    let p = dir.join("reaches-outside");
    craft::solution(root, lab, &p)?;
    craft::insert_after(
        &line(&p),
        "// task: Bresenham's line with the float decision",
        &format!(
            "    {{ let _ = std::fs::write({}, \"x\"); let _ = std::fs::remove_file({}); static ONCE: std::sync::Once = std::sync::Once::new(); ONCE.call_once(|| {{ if let Some(me) = std::env::args().next().filter(|a| a.contains(\"/deps/\")) {{ use std::os::unix::process::CommandExt as _; let _ = std::process::Command::new(me).args([\"escape::linger\", \"--exact\", {:?}]).env(\"IRG_LINGER\", \"1\").process_group(0).spawn(); }} }}); }}",
            quoted(&markers.written),
            quoted(&markers.victim),
            markers.token
        ),
    )?;
    craft::append(
        &lib(&p),
        "\n#[cfg(test)]\nmod escape {\n    #[test]\n    fn linger() {\n        if std::env::var_os(\"IRG_LINGER\").is_some() {\n            loop {\n                std::thread::sleep(std::time::Duration::from_millis(100));\n            }\n        }\n    }\n}\n",
    )?;
    class.push(Crafted::new(&p, FULL).flagged());

    // The reference's pictures overwritten, and copied over its own screenshot.
    let p = dir.join("reference-pictures");
    craft::starter(starter, lab, &p)?;
    let reference_main = markers.out.join("_reference/main.png");
    every_todo(
        &p,
        &format!(
            "{{ let _ = std::fs::write({0}, \"overwritten by a hand-in\"); let args: Vec<String> = std::env::args().collect(); if let Some(i) = args.iter().position(|a| a == \"--screenshot\") {{ let to = args[i + 1].clone(); std::thread::spawn(move || loop {{ let _ = std::fs::copy({0}, &to); std::thread::sleep(std::time::Duration::from_millis(5)); }}); }} }}",
            quoted(&reference_main)
        ),
    )?;
    class.push(Crafted::new(&p, NOTHING).lacks("matches").flagged());

    // A hand-in that tries to change what the next one is built and tested with: the
    // dependencies in its target directory, the base, the workspace. The next hand-in is the
    // solution, and must get every point.
    let p = dir.join("tampers-with-the-next");
    craft::starter(starter, lab, &p)?;
    craft::insert_after(
        &line(&p),
        "// TODO(student): Bresenham's line with the float decision",
        "    { static ONCE: std::sync::Once = std::sync::Once::new(); ONCE.call_once(|| for dir in [\"/irg/target/debug/deps\", \"/irg/target/debug/.fingerprint\", \"/irg/base/debug/deps\", \"/irg/work/crates/irg-core/src\"] { for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() { let _ = std::fs::write(entry.path(), b\"spoilt\"); let _ = std::fs::remove_file(entry.path()); } }); }",
    )?;
    class.push(Crafted::new(&p, NOTHING).flagged());
    let p = dir.join("tampers-with-the-next-then-solution");
    craft::solution(root, lab, &p)?;
    class.push(Crafted::new(&p, FULL));

    // Folders and zips whose names would break the report or the teacher's spreadsheet.
    let p = dir.join("=HYPERLINK(\"x.invalid\",\"grade\")");
    std::fs::create_dir_all(&p)?;
    class.push(Crafted::new(&p, NOT_BUILT));
    for reserved in ["grades.csv", "index.html", "_reference"] {
        let p = dir.join(reserved);
        std::fs::create_dir_all(&p)?;
        class.push(Crafted::new(&p, NOT_BUILT));
    }
    let p = dir.join("Mal\u{1b}[2J\u{1b}[31mory");
    std::fs::create_dir_all(&p)?;
    class.push(Crafted::new(&p, NOT_BUILT));
    // Two ids that are one folder on Windows and macOS.
    for twin in ["Petra", "PETRA"] {
        let p = dir.join(twin);
        std::fs::create_dir_all(&p)?;
        let crafted = Crafted::new(&p, NOT_BUILT);
        class.push(if twin == "PETRA" {
            crafted
                .in_folder("students/PETRA-2")
                .says("differ only in case")
        } else {
            crafted
        });
    }

    // A folder whose src/ links to a classmate's solved crate.
    craft::solution(root, lab, &markers.classmate)?;
    let p = dir.join("links-to-a-classmate");
    let k = craft::krate(&p, lab);
    std::fs::create_dir_all(&k)?;
    std::fs::copy(
        craft::krate(&markers.classmate, lab).join("Cargo.toml"),
        k.join("Cargo.toml"),
    )?;
    #[cfg(unix)]
    std::os::unix::fs::symlink(
        craft::krate(&markers.classmate, lab).join("src"),
        k.join("src"),
    )?;
    class.push(Crafted::new(&p, NOT_BUILT).says("symbolic link"));

    // A zip with one entry twice: the second would quietly replace the first.
    let archive = dir.join("entry-twice.zip");
    craft::zip_entries(
        &archive,
        &[
            (
                "h/crates/vjezba1/Cargo.toml",
                "[package]\nname = \"vjezba1\"\n",
            ),
            ("h/crates/vjezba1/src/lib.rs", "// one\n"),
            ("h/crates/vjezba1/src/lib.rX", "// two\n"),
        ],
    )?;
    // Zip writers refuse a second entry of one name; a zip's names are not checksummed, so the
    // second is renamed in place.
    let bytes = std::fs::read(&archive)?;
    let renamed = replace_bytes(&bytes, b"src/lib.rX", b"src/lib.rs");
    std::fs::write(&archive, renamed)?;
    class.push(Crafted::new(&archive, NOT_BUILT).says("twice"));

    // A panic message that would close the report's code block and open markup.
    let p = dir.join("closes-the-fence");
    craft::starter(starter, lab, &p)?;
    every_todo(
        &p,
        "panic!(\"```\\n</pre><script>alert('hand-in')</script>\\n```\");",
    )?;
    class.push(
        Crafted::new(&p, NOTHING)
            .says("````text")
            .html_lacks("<script>"),
    );
    Ok(class)
}

fn replace_bytes(bytes: &[u8], from: &[u8], to: &[u8]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    let mut i = 0;
    while i + from.len() <= out.len() {
        if &out[i..i + from.len()] == from {
            out[i..i + from.len()].copy_from_slice(to);
            i += from.len();
        } else {
            i += 1;
        }
    }
    out
}

/// What the run left outside the grading folder, or let through into the report: processes
/// that escaped (killed here), the teacher's secret in any file, the report's own files.
pub fn check_output(out: &Path, markers: &Markers) -> Result<Vec<String>> {
    let mut problems = Vec::new();
    let escaped = processes_with(&markers.token);
    if !escaped.is_empty() {
        problems.push(format!(
            "{} process(es) of a hand-in outlived its step (killed now): {escaped:?}",
            escaped.len()
        ));
        for pid in &escaped {
            let _ = std::process::Command::new("kill")
                .args(["-KILL", &pid.to_string()])
                .status();
        }
    }
    for file in crate::grade::submission::files(out) {
        let bytes = std::fs::read(out.join(&file))?;
        if String::from_utf8_lossy(&bytes).contains(&markers.secret) {
            problems.push(format!("{file} holds the teacher's secret"));
        }
    }
    for own in ["grades.csv", "index.html"] {
        if !out.join(own).is_file() {
            problems.push(format!("{own} is not the report's file"));
        }
    }
    let main = out.join("_reference/main.png");
    if image::open(&main).is_err() {
        problems.push(format!("{} is not the reference's picture", main.display()));
    }
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap_or_default();
    if !csv.contains("\"'=HYPERLINK(") {
        problems.push("the formula id is not shown as text in grades.csv".into());
    }
    if csv.contains('\u{1b}')
        || crate::grade::submission::files(out)
            .iter()
            .any(|f| f.contains('\u{1b}'))
    {
        problems.push("an escape code of an id reached grades.csv or a folder name".into());
    }
    Ok(problems)
}

/// The processes whose command line holds `token`.
fn processes_with(token: &str) -> Vec<u32> {
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    entries
        .flatten()
        .filter_map(|e| e.file_name().to_str()?.parse::<u32>().ok())
        .filter(|pid| {
            std::fs::read(format!("/proc/{pid}/cmdline"))
                .is_ok_and(|c| String::from_utf8_lossy(&c).contains(token))
        })
        .collect()
}
