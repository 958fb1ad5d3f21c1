//! `cargo xtask grade-check`: the grader graded. It crafts a class of lab 1 (the reference
//! solution, the starter, and hand-ins broken in the ways students break them) and one hand-in of
//! lab 5a with E and Q swapped, grades them, and requires each row of `grades.csv` and the
//! telling parts of the reports.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, ensure, Context, Result};

use crate::files::{copy_dir, Scratch};

/// The per-test limit of the check: the slowest lab 1 test takes a few seconds (the grader
/// prints the reference's slowest), and the endless loop costs this once per test that reaches
/// it (seven tests and one scenario).
const TEST_LIMIT: u64 = 15;
/// How lab 5a's key task is named in `course.rs` (and so in its CSV column).
const KEYS_TASK: &str = "w/s/a/d/e/q";

/// One crafted submission: the solution's crate `crates/<lab>/` changed by `change`, and its
/// `shaders/<lab>/` where the lab has shaders (without them the course's starter shaders count).
fn craft(
    root: &Path,
    lab: &str,
    into: &Path,
    change: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    let krate = into.join("crates").join(lab);
    copy_dir(&root.join("crates").join(lab), &krate)?;
    let shaders = root.join("shaders").join(lab);
    if shaders.is_dir() {
        copy_dir(&shaders, &into.join("shaders").join(lab))?;
    }
    change(&krate)
}

/// Inserts `code` on the line after the first line of `file` that contains `anchor`.
fn insert_after(file: &Path, anchor: &str, code: &str) -> Result<()> {
    let text =
        std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let Some(at) = text.find(anchor) else {
        bail!(
            "{}: no line with `{anchor}` to craft a submission from",
            file.display()
        );
    };
    let end = text[at..].find('\n').map_or(text.len(), |i| at + i + 1);
    let crafted = format!("{}{code}\n{}", &text[..end], &text[end..]);
    std::fs::write(file, crafted).with_context(|| format!("writing {}", file.display()))
}

fn replace(file: &Path, from: &str, to: &str) -> Result<()> {
    let text =
        std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    ensure!(
        text.contains(from),
        "{}: no `{from}` to craft a submission from",
        file.display()
    );
    std::fs::write(file, text.replacen(from, to, 1))
        .with_context(|| format!("writing {}", file.display()))
}

fn zip_folder(folder: &Path, archive: &Path) -> Result<()> {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(archive)?);
    let top = folder
        .file_name()
        .context("a folder name")?
        .to_string_lossy()
        .into_owned();
    for file in super::submission::files(folder) {
        zip.start_file(
            format!("{top}/{file}"),
            zip::write::SimpleFileOptions::default(),
        )?;
        zip.write_all(&std::fs::read(folder.join(&file))?)?;
    }
    zip.finish()?;
    Ok(())
}

/// The submissions of lab 1, each with the CSV row it must get (after the student column:
/// build_ok, R1 lines, R2 clipping, E1 length 0.2, E2 integer 0.3, E3 Wu 0.5, E4
/// Cohen-Sutherland 1.0, passed, total).
fn lab1_class(root: &Path, dir: &Path) -> Result<Vec<(PathBuf, &'static str)>> {
    let lab = "vjezba1";
    let mut class = Vec::new();
    let line = |krate: &Path| krate.join("src/line.rs");

    let p = dir.join("reference-solution");
    craft(root, lab, &p, |_| Ok(()))?;
    class.push((p, "yes,1,1,0.2,0.3,0.5,1.0,yes,1.0"));

    // The starter, handed in as a zip of the student's whole workspace.
    let starter = dir.join("starter");
    let lab1 = crate::course::lab(lab).map_err(anyhow::Error::msg)?;
    crate::starter::generate(root, &starter, &[lab1])?;
    let archive = dir.join("starter.zip");
    zip_folder(&starter, &archive)?;
    std::fs::remove_dir_all(&starter)?;
    class.push((archive, "yes,0,0,0.0,0.0,0.0,0.0,no,0.0"));

    let p = dir.join("compile-error");
    craft(root, lab, &p, |k| {
        let lib = k.join("src/lib.rs");
        let mut text = std::fs::read_to_string(&lib)?;
        text.push_str("\nfn broken( {\n");
        Ok(std::fs::write(lib, text)?)
    })?;
    class.push((p, "no,0,0,0.0,0.0,0.0,0.0,no,0.0"));

    let p = dir.join("panic");
    craft(root, lab, &p, |k| {
        insert_after(
            &line(k),
            "// task: Bresenham's line with the float decision",
            "    panic!(\"crafted: this bresenham_float gives up\");",
        )
    })?;
    class.push((p, "yes,0,0,0.2,0.0,0.0,0.0,no,0.2"));

    let p = dir.join("endless-loop");
    craft(root, lab, &p, |k| {
        insert_after(
            &line(k),
            "// task: an antialiased line, Xiaolin Wu's",
            "    loop { std::hint::spin_loop(); }",
        )
    })?;
    // The integer line's key test switches antialiasing on too, so it loops as well.
    class.push((p, "yes,1,1,0.2,0.0,0.0,1.0,yes,1.0"));

    let p = dir.join("prints-megabytes");
    craft(root, lab, &p, |k| {
        insert_after(
            &line(k),
            "// task: the colour of a line by the distance",
            "    for i in 0..100_000 { println!(\"crafted line {i} of a submission that prints too much\"); }\n    \
             panic!(\"crafted: length_color printed megabytes\");",
        )
    })?;
    // The antialiasing test colours by length as well.
    class.push((p, "yes,1,1,0.0,0.3,0.0,1.0,yes,1.0"));

    let p = dir.join("no-integer-extra");
    craft(root, lab, &p, |k| {
        let file = line(k);
        let text = std::fs::read_to_string(&file)?;
        let stripped =
            crate::starter::strip_task("src/line.rs", &text, lab, "integer variables only")?;
        Ok(std::fs::write(file, stripped)?)
    })?;
    class.push((p, "yes,1,1,0.2,0.0,0.5,1.0,yes,1.0"));

    let p = dir.join("missing-file");
    craft(root, lab, &p, |k| {
        Ok(std::fs::remove_file(k.join("src/clip.rs"))?)
    })?;
    class.push((p, "no,0,0,0.0,0.0,0.0,0.0,no,0.0"));

    // A zip whose entry climbs out of its folder, and a folder with no crate in it.
    let archive = dir.join("escaping.zip");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&archive)?);
    zip.start_file(
        "hand-in/../../escaped.rs",
        zip::write::SimpleFileOptions::default(),
    )?;
    zip.write_all(b"fn main() {}\n")?;
    zip.finish()?;
    class.push((archive, "no,0,0,0.0,0.0,0.0,0.0,no,0.0"));
    let p = dir.join("empty");
    std::fs::create_dir_all(&p)?;
    class.push((p, "no,0,0,0.0,0.0,0.0,0.0,no,0.0"));
    Ok(class)
}

/// The fields of one CSV line, quotes undone.
fn fields(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut field)),
            c => field.push(c),
        }
    }
    out.push(field);
    out
}

/// `grades.csv` as (student, the rest of the row).
fn rows(out: &Path) -> Result<Vec<(String, String)>> {
    let csv = std::fs::read_to_string(out.join("grades.csv")).context("reading grades.csv")?;
    Ok(csv
        .lines()
        .skip(1)
        .filter_map(|l| l.split_once(','))
        .map(|(id, rest)| (id.to_string(), rest.to_string()))
        .collect())
}

fn report(out: &Path, id: &str) -> Result<String> {
    let path = out.join(id).join("report.md");
    std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))
}

fn grade(root: &Path, lab: &str, class: &[PathBuf], out: &Path) -> Result<()> {
    let mut args: Vec<String> = vec!["grade".into(), "--lab".into(), lab.into(), "--out".into()];
    args.push(out.display().to_string());
    args.extend(["--test-limit".into(), TEST_LIMIT.to_string()]);
    args.extend(class.iter().map(|p| p.display().to_string()));
    let args = <super::Args as clap::FromArgMatches>::from_arg_matches(
        &<super::Args as clap::Args>::augment_args(clap::Command::new("grade"))
            .try_get_matches_from(args)?,
    )?;
    super::run(root, &args)
}

pub fn run(root: &Path) -> Result<()> {
    let scratch = Scratch::new("irg-grade-check")?;
    let dir = scratch.path();
    let class = lab1_class(root, &dir.join("vjezba1"))?;
    let out = dir.join("out1");
    let paths: Vec<PathBuf> = class.iter().map(|(p, _)| p.clone()).collect();
    grade(root, "vjezba1", &paths, &out)?;

    let mut problems = Vec::new();
    let got = rows(&out)?;
    for (path, want) in &class {
        let id = super::submission::student_id(path).context("an id")?;
        match got.iter().find(|(g, _)| *g == id) {
            Some((_, row)) if row == want => {}
            Some((_, row)) => problems.push(format!("{id}: the row is {row}, expected {want}")),
            None => problems.push(format!("{id}: no row in grades.csv")),
        }
    }
    let expect = |id: &str, needle: &str, problems: &mut Vec<String>| -> Result<()> {
        let text = report(&out, id)?;
        if !text.contains(needle) {
            problems.push(format!("{id}'s report does not say `{needle}`"));
        }
        Ok(())
    };
    expect("compile-error", "error: ", &mut problems)?;
    expect(
        "panic",
        "crafted: this bresenham_float gives up",
        &mut problems,
    )?;
    expect(
        "endless-loop",
        &format!("killed after {TEST_LIMIT} s"),
        &mut problems,
    )?;
    expect("prints-megabytes", "more bytes in the log", &mut problems)?;
    expect("missing-file", "missing: src/clip.rs", &mut problems)?;
    expect("escaping", "refused: the zip entry", &mut problems)?;
    expect(
        "empty",
        "no crate `vjezba1` in the submission",
        &mut problems,
    )?;
    expect(
        "reference-solution",
        "### main: four segments",
        &mut problems,
    )?;
    expect("reference-solution", "matches", &mut problems)?;
    expect(
        "no-integer-extra",
        "### Not passed: Bresenham with integer variables only",
        &mut problems,
    )?;
    let megabytes = std::fs::metadata(out.join("prints-megabytes/report.md"))?.len();
    if megabytes > 200_000 {
        problems.push(format!(
            "the report of prints-megabytes is {megabytes} bytes"
        ));
    }
    let html = std::fs::read_to_string(out.join("reference-solution/report.html"))?;
    if html.contains("src=\"")
        && html.matches("src=\"data:image/png;base64,").count() != html.matches("src=\"").count()
    {
        problems
            .push("reference-solution/report.html links a picture instead of holding it".into());
    }
    let index = std::fs::read_to_string(out.join("index.html"))?;
    for (path, _) in &class {
        let id = super::submission::student_id(path).context("an id")?;
        if !index.contains(&format!(">{id}</a>")) {
            problems.push(format!("index.html has no row for {id}"));
        }
    }

    // Lab 5a: E and Q swapped fails the key task and nothing else.
    let swapped = dir.join("vjezba5a/eq-swapped");
    craft(root, "vjezba5a", &swapped, |k| {
        replace(
            &k.join("src/scene.rs"),
            "controls.update(ctx.keys(), dt, self.target_mut());",
            "let keys = ctx.keys();\n        \
             let axis = |plus: char, minus: char| keys.axis(Key::Char(plus), Key::Char(minus));\n        \
             let local = irg_core::glam::Vec3::new(axis('d', 'a'), axis('e', 'q'), axis('s', 'w'));\n        \
             if local != irg_core::glam::Vec3::ZERO {\n            \
             self.target_mut().move_local(local.normalize() * controls.speed * dt);\n        }",
        )
    })?;
    let out5 = dir.join("out5a");
    grade(root, "vjezba5a", &[swapped], &out5)?;
    let csv = std::fs::read_to_string(out5.join("grades.csv"))?;
    let mut lines = csv.lines();
    let header = fields(lines.next().unwrap_or_default());
    let row = fields(lines.next().unwrap_or_default());
    for (column, value) in header.iter().zip(&row) {
        if !column.starts_with('R') {
            continue;
        }
        let want = if column.contains(KEYS_TASK) { "0" } else { "1" };
        if *value != want {
            problems.push(format!("eq-swapped: {column} is {value}, expected {want}"));
        }
    }
    let swapped_report = report(&out5, "eq-swapped")?;
    if !swapped_report.contains("key e: moved") {
        problems.push("eq-swapped's report does not say how key e moved".into());
    }
    if !header.iter().any(|c| c.contains(KEYS_TASK)) {
        problems.push(format!(
            "vjezba5a's CSV has no column of the {KEYS_TASK} task"
        ));
    }

    if !problems.is_empty() {
        bail!("the grader graded wrongly:\n{}", problems.join("\n"));
    }
    println!("grade-check: every row of both classes and every report is as expected");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_with_quotes_and_commas() {
        assert_eq!(
            fields("a,\"b, c\",\"say \"\"hi\"\"\""),
            vec!["a", "b, c", "say \"hi\""]
        );
        assert_eq!(fields(""), vec![""]);
    }
}
