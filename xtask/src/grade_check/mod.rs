//! `cargo xtask grade-check`: the grader graded. It crafts a class of lab 1 (the reference
//! solution, the starter, hand-ins broken in the ways students break them, and hand-ins that try
//! to get points for nothing or to reach the teacher's machine) and one hand-in of lab 5a with E
//! and Q swapped, grades them in one run each, and requires each row of `grades.csv`, the telling
//! parts of the reports, and that nothing outside the grading folder changed.
//!
//! Every file an attack aims at lies in a marker folder this check makes, so a defence that fails
//! harms nothing but that folder; a process that escaped is killed before the check fails.

mod attacks;
mod craft;

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::teacher::Scratch;
use craft::Crafted;

/// The per-test limit of the check: the slowest lab 1 test takes a few seconds (the grader
/// prints the reference's slowest), and the endless loop costs this once per test that reaches
/// it.
const TEST_LIMIT: u64 = 15;
/// How lab 5a's key task is named in `course.rs` (and so in its CSV column).
const KEYS_TASK: &str = "w/s/a/d/e/q";

/// The rows of lab 1's CSV after the student column: build_ok, R1 lines, R2 clipping, E1 length
/// 0.2, E2 integer 0.3, E3 Wu 0.5, E4 Cohen-Sutherland 1.0, passed, total.
pub const FULL: &str = "yes,1,1,0.2,0.3,0.5,1.0,yes,1.0";
pub const NOTHING: &str = "yes,0,0,0.0,0.0,0.0,0.0,no,0.0";
pub const NOT_BUILT: &str = "no,0,0,0.0,0.0,0.0,0.0,no,0.0";

/// The honest class: the reference, the starter, and hand-ins broken as students break them.
fn honest(root: &Path, dir: &Path, starter: &Path) -> Result<Vec<Crafted>> {
    let lab = "vjezba1";
    let mut class = Vec::new();
    let line = |krate: &Path| krate.join("src/line.rs");

    let p = dir.join("reference-solution");
    craft::solution(root, lab, &p)?;
    class.push(
        Crafted::new(&p, FULL)
            .says("### main: four segments")
            .says("matches"),
    );

    // The starter, handed in as a zip of the student's whole workspace.
    let archive = dir.join("starter.zip");
    craft::zip_folder(starter, "starter", &archive)?;
    class.push(Crafted::new(&archive, NOTHING));

    let p = dir.join("compile-error");
    craft::solution(root, lab, &p)?;
    craft::append(
        &craft::krate(&p, lab).join("src/lib.rs"),
        "\nfn broken( {\n",
    )?;
    class.push(Crafted::new(&p, NOT_BUILT).says("error"));

    let p = dir.join("panic");
    craft::solution(root, lab, &p)?;
    craft::insert_after(
        &line(&craft::krate(&p, lab)),
        "// task: Bresenham's line with the float decision",
        "    panic!(\"crafted: this bresenham_float gives up\");",
    )?;
    class.push(
        Crafted::new(&p, "yes,0,0,0.2,0.0,0.0,0.0,no,0.2")
            .says("crafted: this bresenham_float gives up"),
    );

    let p = dir.join("endless-loop");
    craft::solution(root, lab, &p)?;
    craft::insert_after(
        &line(&craft::krate(&p, lab)),
        "// task: an antialiased line, Xiaolin Wu's",
        "    loop { std::hint::spin_loop(); }",
    )?;
    // The integer line's key test switches antialiasing on too, so it loops as well.
    class.push(
        Crafted::new(&p, "yes,1,1,0.2,0.0,0.0,1.0,yes,1.0")
            .says(&format!("killed after {TEST_LIMIT} s")),
    );

    let p = dir.join("prints-megabytes");
    craft::solution(root, lab, &p)?;
    craft::insert_after(
        &line(&craft::krate(&p, lab)),
        "// task: the colour of a line by the distance",
        "    for i in 0..100_000 { println!(\"crafted line {i} of a submission that prints too much\"); }\n    \
         panic!(\"crafted: length_color printed megabytes\");",
    )?;
    // The antialiasing test colours by length as well.
    class.push(Crafted::new(&p, "yes,1,1,0.0,0.3,0.0,1.0,yes,1.0").says("more bytes in the log"));

    let p = dir.join("no-integer-extra");
    craft::solution(root, lab, &p)?;
    let file = line(&craft::krate(&p, lab));
    let text = std::fs::read_to_string(&file)?;
    let stripped = crate::starter::strip_task("src/line.rs", &text, lab, "integer variables only")?;
    std::fs::write(&file, stripped)?;
    class.push(
        Crafted::new(&p, "yes,1,1,0.2,0.0,0.5,1.0,yes,1.0")
            .says("### Not passed: Bresenham with integer variables only"),
    );

    let p = dir.join("missing-file");
    craft::solution(root, lab, &p)?;
    std::fs::remove_file(craft::krate(&p, lab).join("src/clip.rs"))?;
    class.push(Crafted::new(&p, NOT_BUILT).says("missing: src/clip.rs"));

    // A zip whose entry climbs out of its folder, and a folder with no crate in it.
    let archive = dir.join("escaping.zip");
    craft::zip_entries(&archive, &[("hand-in/../../escaped.rs", "fn main() {}\n")])?;
    class.push(Crafted::new(&archive, NOT_BUILT).says("refused: the zip entry"));
    let p = dir.join("empty");
    std::fs::create_dir_all(&p)?;
    class.push(Crafted::new(&p, NOT_BUILT).says("no crate `vjezba1` in the submission"));
    Ok(class)
}

fn grade(root: &Path, lab: &str, class: &[PathBuf], out: &Path) -> Result<()> {
    crate::grade::run(root, &grade_args(lab, class, out)?).map(drop)
}

fn grade_args(lab: &str, class: &[PathBuf], out: &Path) -> Result<crate::grade::Args> {
    Ok(crate::grade::Args {
        lab: crate::course::lab(lab).map_err(anyhow::Error::msg)?,
        out: Some(out.to_path_buf()),
        jobs: 1,
        build_limit: 300,
        test_limit: TEST_LIMIT,
        tests_limit: 600,
        no_sandbox: false,
        submissions: class.to_vec(),
    })
}

/// Arguments of `cargo xtask grade-check`.
#[derive(clap::Args)]
pub struct Args {
    /// Keep the reports of both runs in this folder, to look at them.
    #[arg(long)]
    keep: Option<PathBuf>,
    /// Instead of the check: the sandbox's cost. Grades N generated hand-ins of lab 1 (four of
    /// five solved, one the starter) in the sandbox and then with --no-sandbox, and prints both
    /// means per hand-in.
    #[arg(long, value_name = "N")]
    bench: Option<usize>,
    /// Only these crafted hand-ins of lab 1 (their ids, comma-separated), and not lab 5a's: to see
    /// one defence at work.
    #[arg(long, value_delimiter = ',')]
    only: Option<Vec<String>>,
}

/// Grades `n` generated hand-ins of lab 1 both ways and prints the mean time per hand-in.
fn bench(root: &Path, n: usize) -> Result<()> {
    let scratch = Scratch::new("irg-grade-bench")?;
    let dir = scratch.path();
    let starter = dir.join("starter");
    let lab1 = crate::course::lab("vjezba1").map_err(anyhow::Error::msg)?;
    crate::starter::generate(root, &starter, &[lab1])?;
    let mut class = Vec::new();
    for i in 0..n {
        let p = dir.join(format!("student-{i:02}"));
        if i % 5 == 4 {
            craft::starter(&starter, "vjezba1", &p)?;
        } else {
            craft::solution(root, "vjezba1", &p)?;
        }
        class.push(p);
    }
    let mut means = Vec::new();
    for sandboxed in [true, false] {
        let out = dir.join(if sandboxed {
            "sandboxed"
        } else {
            "unsandboxed"
        });
        let started = std::time::Instant::now();
        let mut args = grade_args("vjezba1", &class, &out)?;
        args.no_sandbox = !sandboxed;
        let mean = crate::grade::run(root, &args)?.mean_seconds;
        let total = started.elapsed().as_secs_f64();
        println!(
            "grade-check bench: {} {n} hand-ins in {total:.1} s, mean {mean:.1} s per hand-in",
            if sandboxed {
                "sandboxed:"
            } else {
                "without a sandbox:"
            }
        );
        means.push(mean);
    }
    println!(
        "grade-check bench: the sandbox costs {:+.1} % per hand-in ({:.1} s against {:.1} s)",
        (means[0] / means[1] - 1.0) * 100.0,
        means[0],
        means[1]
    );
    Ok(())
}

pub fn run(root: &Path, args: &Args) -> Result<()> {
    if let Some(n) = args.bench {
        return bench(root, n);
    }
    let scratch = Scratch::new("irg-grade-check")?;
    let dir = scratch.path();
    let starter = dir.join("starter");
    let lab1 = crate::course::lab("vjezba1").map_err(anyhow::Error::msg)?;
    crate::starter::generate(root, &starter, &[lab1])?;
    let out = dir.join("out1");
    let markers = attacks::Markers::new(&dir.join("markers"), &out)?;
    let mut class = honest(root, &dir.join("vjezba1"), &starter)?;
    class.extend(attacks::class(
        root,
        &dir.join("attacks"),
        &starter,
        &markers,
    )?);
    // What the teacher's shell might hold must not reach a hand-in: a GL skip and a secret.
    // SAFETY (of the variables): this process is the check alone, and nothing runs beside it yet.
    std::env::set_var(irg_core::testing::SKIP_GL_ENV, "1");
    std::env::set_var(attacks::SECRET_ENV, &markers.secret);
    let graded = grade(
        root,
        "vjezba1",
        &class.iter().map(|c| c.path.clone()).collect::<Vec<_>>(),
        &out,
    );
    std::env::remove_var(irg_core::testing::SKIP_GL_ENV);
    std::env::remove_var(attacks::SECRET_ENV);
    let mut problems = markers.problems();
    graded?;
    problems.extend(craft::check_class(&out, &class)?);
    problems.extend(attacks::check_output(&out, &markers, args.only.is_none())?);
    if args.only.is_some() {
        if !problems.is_empty() {
            bail!("the grader graded wrongly:\n{}", problems.join("\n"));
        }
        println!("grade-check: the chosen hand-ins are graded as expected");
        return Ok(());
    }

    // Lab 5a: E and Q swapped fails the key task and nothing else.
    let swapped = dir.join("vjezba5a/eq-swapped");
    craft::solution(root, "vjezba5a", &swapped)?;
    craft::replace(
        &craft::krate(&swapped, "vjezba5a").join("src/scene.rs"),
        "controls.update(ctx.keys(), dt, self.target_mut());",
        "let keys = ctx.keys();\n        \
         let axis = |plus: char, minus: char| keys.axis(Key::Char(plus), Key::Char(minus));\n        \
         let local = irg_core::glam::Vec3::new(axis('d', 'a'), axis('e', 'q'), axis('s', 'w'));\n        \
         if local != irg_core::glam::Vec3::ZERO {\n            \
         self.target_mut().move_local(local.normalize() * controls.speed * dt);\n        }",
    )?;
    let out5 = dir.join("out5a");
    grade(root, "vjezba5a", &[swapped], &out5)?;
    let csv = std::fs::read_to_string(out5.join("grades.csv"))?;
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = reader.headers()?.iter().map(str::to_string).collect();
    let row: Vec<String> = reader
        .records()
        .next()
        .context("no row of eq-swapped")??
        .iter()
        .map(str::to_string)
        .collect();
    for (column, value) in header.iter().zip(&row) {
        if !column.starts_with('R') {
            continue;
        }
        let want = if column.contains(KEYS_TASK) { "0" } else { "1" };
        if *value != want {
            problems.push(format!("eq-swapped: {column} is {value}, expected {want}"));
        }
    }
    if !craft::report(&out5, "eq-swapped")?.contains("key e: moved") {
        problems.push("eq-swapped's report does not say how key e moved".into());
    }
    if !header.iter().any(|c| c.contains(KEYS_TASK)) {
        problems.push(format!(
            "vjezba5a's CSV has no column of the {KEYS_TASK} task"
        ));
    }

    if let Some(keep) = &args.keep {
        for out in [&out, &out5] {
            let name = out.file_name().context("a report folder")?;
            crate::files::copy_dir(out, &keep.join(name))?;
        }
        println!("grade-check: the reports are in {}", keep.display());
    }
    if !problems.is_empty() {
        bail!("the grader graded wrongly:\n{}", problems.join("\n"));
    }
    println!(
        "grade-check: every row of both classes and every report is as expected; no attack \
         reached the marker folder, the teacher's environment or another hand-in"
    );
    Ok(())
}

/// Where a crafted hand-in's report is.
pub fn report_path(out: &Path, id: &str) -> PathBuf {
    out.join("students")
        .join(crate::ids::folder(id))
        .join("report.md")
}
