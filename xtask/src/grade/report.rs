//! The grader's output: per student a Markdown page and a self-contained HTML page (pictures
//! inlined), and for the class `grades.csv` and an HTML index with thumbnails.
//!
//! Everything in it that a hand-in chose (its id, its panic messages, its compiler errors, its
//! pictures) is shown as data: CSV cells that a spreadsheet would take for a formula are
//! neutralised, HTML is escaped, Markdown code blocks are fenced longer than any run of backticks
//! in them, pictures are decoded within limits and encoded again, and every file is created new in
//! a folder the grader made (nothing follows a link a run could have planted).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use anyhow::{bail, Context, Result};
use base64::Engine as _;
use image::RgbaImage;
use percent_encoding::{utf8_percent_encode, AsciiSet, NON_ALPHANUMERIC};

use super::{score, Expectations, Graded, Picture, Score, REFERENCE};
use crate::course::{points, Lab};
use crate::scenario;

/// The most of a build log or a failure message a page shows.
const MESSAGE_MAX: usize = 6000;
const THUMBNAIL: u32 = 160;
/// The largest picture a scenario run may hand back, in bytes and pixels a side.
const PICTURE_BYTES: u64 = 64 << 20;
const PICTURE_SIDE: u32 = 8192;

/// What a URL path segment keeps as it is (RFC 3986's unreserved characters).
const SEGMENT: &AsciiSet = &NON_ALPHANUMERIC
    .remove(b'-')
    .remove(b'_')
    .remove(b'.')
    .remove(b'~');

/// The line every page and the console carry when the run had no sandbox.
pub const UNSANDBOXED: &str = "NOT SANDBOXED (--no-sandbox): the hand-ins' code ran as the \
                               teacher, with the teacher's files and network; any of it, this \
                               report included, may have been changed by a hand-in.";

/// Creates `path` (which must not exist: not even as a link) and writes `bytes` into it.
fn write_new(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .with_context(|| format!("creating {}", path.display()))?;
    file.write_all(bytes)
        .with_context(|| format!("writing {}", path.display()))
}

/// Moves a scenario's picture from the run's folder into the report: a regular file of a
/// picture's size that decodes within the limits, written again by the grader.
pub fn take_picture(from: &Path, to: &Path) -> Result<()> {
    let meta = std::fs::symlink_metadata(from)
        .with_context(|| format!("the run wrote no {}", from.display()))?;
    if !meta.is_file() || meta.len() > PICTURE_BYTES {
        bail!("the run's picture is not a regular file of a picture's size");
    }
    let mut reader = image::ImageReader::open(from)?.with_guessed_format()?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(PICTURE_SIDE);
    limits.max_image_height = Some(PICTURE_SIDE);
    limits.max_alloc = Some(512 << 20);
    reader.limits(limits);
    let picture = reader
        .decode()
        .context("the run's picture does not decode as a PNG within the limits")?
        .to_rgba8();
    if let Some(dir) = to.parent() {
        std::fs::create_dir_all(dir)?;
    }
    write_new(to, &png_bytes(&picture)?)
}

/// Writes every page, the CSV and the index into `out`; `reference` is the reference solution's
/// run, whose pictures the students' are compared with.
pub fn write(
    lab: &'static Lab,
    out: &Path,
    reference: &Graded,
    graded: &[Graded],
    expectations: &Expectations,
    sandboxed: bool,
) -> Result<()> {
    let mut graded = graded.to_vec();
    for g in &mut graded {
        compare_pictures(out, &g.folder, &mut g.pictures)?;
    }
    let mut reference = reference.clone();
    for p in reference.pictures.iter_mut().filter(|p| p.rendered) {
        p.verdict = "the reference".into();
        p.matches = true;
    }
    graded.sort_by_key(|g| g.id.to_lowercase());
    let context = Run {
        lab,
        out,
        sandboxed,
        reference_flags: reference.flags.len(),
    };
    for g in graded.iter().chain(std::iter::once(&reference)) {
        let folder = out.join(&g.folder);
        std::fs::create_dir_all(&folder)?;
        let s = score(lab, g, expectations);
        write_new(
            &folder.join("report.md"),
            markdown(&context, g, &s).as_bytes(),
        )?;
        write_new(
            &folder.join("report.html"),
            html(&context, g, &s)?.as_bytes(),
        )?;
    }
    write_new(&out.join("grades.csv"), &csv(lab, &graded, expectations)?)?;
    write_new(
        &out.join("index.html"),
        index(&context, &reference, &graded, expectations)?.as_bytes(),
    )?;
    Ok(())
}

/// What every page needs to know of the run.
struct Run<'a> {
    lab: &'static Lab,
    out: &'a Path,
    sandboxed: bool,
    /// How many lines of the reference the scan lists (its GL calls are `unsafe`, say): a
    /// hand-in's count reads against it.
    reference_flags: usize,
}

/// Compares each rendered picture of `folder` with the reference's and writes `<name>-diff.png`.
fn compare_pictures(out: &Path, folder: &str, pictures: &mut [Picture]) -> Result<()> {
    for p in pictures.iter_mut().filter(|p| p.rendered) {
        let name = p.scenario.name;
        let theirs = out.join(folder).join(format!("{name}.png"));
        let reference = out.join(REFERENCE).join(format!("{name}.png"));
        let (Ok(theirs), Ok(reference)) = (image::open(&theirs), image::open(&reference)) else {
            p.verdict = "no reference picture to compare with".into();
            continue;
        };
        let comparison = scenario::compare(&theirs.to_rgba8(), &reference.to_rgba8());
        let diff = out.join(folder).join(format!("{name}-diff.png"));
        write_new(&diff, &png_bytes(&comparison.diff)?)?;
        p.matches = comparison.matches;
        p.verdict = comparison.summary;
    }
    Ok(())
}

fn cut(text: &str) -> String {
    if text.len() <= MESSAGE_MAX {
        return text.trim_end().to_string();
    }
    let mut end = MESSAGE_MAX;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!(
        "{}\n[... {} more bytes in the log ...]",
        &text[..end],
        text.len() - end
    )
}

/// A Markdown code block holding `text` as it is: its fence is longer than any run of backticks
/// in the text, so no line of it can close the block.
fn fenced(text: &str) -> String {
    let longest = text.split(|c| c != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest.max(2) + 1);
    format!("{fence}text\n{text}\n{fence}")
}

/// `text` as Markdown inline text (an id in a heading): no markup of its own.
fn markdown_text(text: &str) -> String {
    let mut out = String::new();
    for c in crate::teacher::printable(text).chars() {
        if "\\`*_{}[]()#+-.!|<>~".contains(c) {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// The page's first lines: the verdict a student reads first.
fn headline(context: &Run, g: &Graded, s: &Score) -> Vec<String> {
    let lab = context.lab;
    let mut lines = Vec::new();
    if !context.sandboxed {
        lines.push(UNSANDBOXED.to_string());
    }
    if let Some(why) = &g.refused {
        lines.push(format!("Not graded: {why}"));
        return lines;
    }
    let extras_max = lab
        .extras_max_tenths
        .unwrap_or_else(|| lab.tasks.iter().filter_map(|t| t.tenths).sum());
    lines.push(format!(
        "Required tasks: {} of {} passed ({}). Extra tasks: {} of {} points.",
        s.required_passed,
        s.required,
        if s.passed() {
            "the lab is passed"
        } else {
            "the lab is not passed yet"
        },
        points(s.tenths),
        points(extras_max)
    ));
    let passed = g.tests.iter().filter(|t| t.passed).count();
    match &g.build {
        Some(b) if b.ok => lines.push(format!(
            "Build: ok ({:.1} s). Tests: {passed} of {} passed.",
            b.seconds,
            g.tests.len()
        )),
        Some(b) => lines.push(format!(
            "Build: FAILED ({:.1} s); the compiler's errors are at the end. Tests that built: \
             {passed} of {} passed.",
            b.seconds,
            g.tests.len()
        )),
        None => {}
    }
    lines.push(format!(
        "Graded: the submission's `src/` and `shaders/{}/`; its Cargo.toml, its tests and the \
         source files without a task are the course's.",
        lab.name
    ));
    lines.extend(g.notes.iter().cloned());
    if !g.flags.is_empty() {
        lines.push(format!(
            "For the teacher: {} lines to read (the reference has {}), listed at the end.",
            g.flags.len(),
            context.reference_flags
        ));
    }
    lines
}

fn task_kind(tenths: Option<u32>) -> String {
    tenths.map_or("required".into(), |t| format!("extra ({} boda)", points(t)))
}

fn markdown(context: &Run, g: &Graded, s: &Score) -> String {
    let mut md = format!("# {}: {}\n\n", context.lab.name, markdown_text(&g.id));
    for line in headline(context, g, s) {
        let _ = writeln!(md, "{}\n", crate::teacher::printable(&line));
    }
    if g.refused.is_some() {
        return md;
    }
    md.push_str("## Tasks\n\n| task | kind | result | points |\n|---|---|---|---:|\n");
    for t in &s.tasks {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            t.task.what,
            task_kind(t.task.tenths),
            if t.passed { "passed" } else { "**not passed**" },
            t.task.tenths.map(|_| points(t.tenths)).unwrap_or_default()
        );
    }
    for t in s.tasks.iter().filter(|t| !t.passed) {
        let _ = writeln!(md, "\n### Not passed: {}\n", t.task.what);
        for (test, why) in &t.failing {
            let _ = writeln!(md, "`{test}`:\n\n{}\n", fenced(&cut(why)));
        }
    }
    if !g.pictures.is_empty() {
        md.push_str("\n## Pictures\n\nYours, the reference's, and where they differ (red).\n\n");
        for p in &g.pictures {
            let name = p.scenario.name;
            let _ = writeln!(
                md,
                "### {name}: {}\n\n{}\n",
                p.scenario.shows,
                fenced(&p.verdict)
            );
            if p.rendered {
                let up = "../".repeat(g.folder.matches('/').count() + 1);
                let _ = writeln!(
                    md,
                    "| yours | reference | difference |\n|---|---|---|\n\
                     | ![]({name}.png) | ![]({up}{REFERENCE}/{name}.png) | ![]({name}-diff.png) |\n"
                );
            }
        }
    }
    let others: Vec<_> = g
        .tests
        .iter()
        .filter(|t| {
            !context
                .lab
                .tasks
                .iter()
                .any(|k| k.tests.contains(&t.name.as_str()))
        })
        .collect();
    if !others.is_empty() {
        md.push_str("\n## The lab's other tests (no points of their own)\n\n");
        for t in others {
            let _ = writeln!(
                md,
                "- `{}` ({}): {}",
                t.name,
                t.binary,
                if t.passed { "passed" } else { "not passed" }
            );
        }
    }
    if let Some(b) = g.build.as_ref().filter(|b| !b.ok) {
        let _ = writeln!(md, "\n## Build errors\n\n{}", fenced(&cut(&b.errors)));
    }
    if !g.flags.is_empty() {
        let lines: Vec<String> = g.flags.iter().map(ToString::to_string).collect();
        let _ = writeln!(
            md,
            "\n## For the teacher: lines to read\n\nWhat could get points without the work, or \
             reach outside the lab (a line is not a verdict).\n\n{}",
            fenced(&lines.join("\n"))
        );
    }
    md
}

fn escape(text: &str) -> String {
    html_escape::encode_double_quoted_attribute(&crate::teacher::printable_keeping_lines(text))
        .into_owned()
}

/// Markdown's inline code (`name`) as HTML, for the headline's lines.
fn inline(text: &str) -> String {
    let mut html = String::new();
    for (i, part) in escape(text).split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(html, "<code>{part}</code>");
        } else {
            html.push_str(part);
        }
    }
    html
}

fn png_bytes(picture: &RgbaImage) -> Result<Vec<u8>> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    picture
        .write_to(&mut bytes, image::ImageFormat::Png)
        .context("encoding a PNG")?;
    Ok(bytes.into_inner())
}

/// An `<img>` with the PNG at `path` inlined, shrunk to `width` when given; an empty cell when
/// there is no picture.
fn img(path: &Path, width: Option<u32>) -> Result<String> {
    let Ok(picture) = image::open(path) else {
        return Ok("<span class=\"none\">no picture</span>".into());
    };
    let picture = match width {
        Some(w) => {
            let h = (u64::from(picture.height()) * u64::from(w) / u64::from(picture.width().max(1)))
                .max(1) as u32;
            image::imageops::thumbnail(&picture.to_rgba8(), w, h)
        }
        None => picture.to_rgba8(),
    };
    // The thumbnail's own width, so a table column does not stretch one and squeeze another.
    let size = width.map(|w| format!(" width=\"{w}\"")).unwrap_or_default();
    Ok(format!(
        "<img alt=\"\"{size} src=\"data:image/png;base64,{}\">",
        base64::engine::general_purpose::STANDARD.encode(png_bytes(&picture)?)
    ))
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:72rem;margin:2rem auto;\
                     padding:0 1rem;color:#222}table{border-collapse:collapse;margin:1rem 0}\
                     td,th{border:1px solid #ccc;padding:.3rem .6rem;vertical-align:top;\
                     text-align:left}pre{background:#f4f4f4;padding:.6rem;overflow:auto;\
                     white-space:pre-wrap}.ok{color:#176f2c}.bad{color:#b00020;font-weight:bold}\
                     img{max-width:100%;image-rendering:pixelated}.none{color:#888}\
                     .warning{background:#b00020;color:#fff;padding:.6rem;font-weight:bold}";

fn page(context: &Run, title: &str, body: &str) -> String {
    let warning = if context.sandboxed {
        String::new()
    } else {
        format!("<p class=\"warning\">{}</p>\n", escape(UNSANDBOXED))
    };
    // No script, no style or picture from elsewhere: what a hand-in wrote stays text.
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; \
         img-src data:; style-src 'unsafe-inline'\"><title>{}</title>\
         <style>{STYLE}</style></head><body>\n{warning}{body}</body></html>\n",
        escape(title)
    )
}

fn verdict(passed: bool) -> &'static str {
    if passed {
        "<span class=\"ok\">passed</span>"
    } else {
        "<span class=\"bad\">not passed</span>"
    }
}

fn html(context: &Run, g: &Graded, s: &Score) -> Result<String> {
    let lab = context.lab;
    let out = context.out;
    let mut body = format!("<h1>{}: {}</h1>\n", lab.name, escape(&g.id));
    for line in headline(context, g, s)
        .iter()
        .skip(usize::from(!context.sandboxed))
    {
        let _ = writeln!(body, "<p>{}</p>", inline(line));
    }
    if g.refused.is_some() {
        return Ok(page(context, &g.id, &body));
    }
    body.push_str(
        "<h2>Tasks</h2>\n<table><tr><th>task</th><th>kind</th><th>result</th>\
                   <th>points</th></tr>\n",
    );
    for t in &s.tasks {
        let _ = writeln!(
            body,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(t.task.what),
            task_kind(t.task.tenths),
            verdict(t.passed),
            t.task.tenths.map(|_| points(t.tenths)).unwrap_or_default()
        );
    }
    body.push_str("</table>\n");
    for t in s.tasks.iter().filter(|t| !t.passed) {
        let _ = writeln!(body, "<h3>Not passed: {}</h3>", escape(t.task.what));
        for (test, why) in &t.failing {
            let _ = writeln!(
                body,
                "<p><code>{}</code></p><pre>{}</pre>",
                escape(test),
                escape(&cut(why))
            );
        }
    }
    if !g.pictures.is_empty() {
        body.push_str(
            "<h2>Pictures</h2>\n<p>Yours, the reference's, and where they differ \
                       (red).</p>\n",
        );
        for p in &g.pictures {
            let name = p.scenario.name;
            let _ = writeln!(
                body,
                "<h3>{name}: {}</h3>\n<pre>{}</pre>",
                escape(p.scenario.shows),
                escape(&p.verdict)
            );
            if p.rendered {
                let _ = writeln!(
                    body,
                    "<table><tr><th>yours</th><th>reference</th><th>difference</th></tr><tr>\
                     <td>{}</td><td>{}</td><td>{}</td></tr></table>",
                    img(&out.join(&g.folder).join(format!("{name}.png")), None)?,
                    img(&out.join(REFERENCE).join(format!("{name}.png")), None)?,
                    img(&out.join(&g.folder).join(format!("{name}-diff.png")), None)?
                );
            }
        }
    }
    if let Some(b) = g.build.as_ref().filter(|b| !b.ok) {
        let _ = writeln!(
            body,
            "<h2>Build errors</h2>\n<pre>{}</pre>",
            escape(&cut(&b.errors))
        );
    }
    if !g.flags.is_empty() {
        let lines: Vec<String> = g.flags.iter().map(ToString::to_string).collect();
        let _ = writeln!(
            body,
            "<h2>For the teacher: lines to read</h2>\n<p>What could get points without the work, \
             or reach outside the lab (a line is not a verdict).</p>\n<pre>{}</pre>",
            escape(&lines.join("\n"))
        );
    }
    Ok(page(context, &format!("{}: {}", lab.name, g.id), &body))
}

/// A cell as a spreadsheet shows it: one that would start a formula (`=`, `+`, `-`, `@`, a tab
/// or a carriage return: OWASP's list) gets a leading `'`, which spreadsheets take as "text".
fn cell(text: &str) -> String {
    let text = crate::teacher::printable(text);
    if text.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        format!("'{text}")
    } else {
        text
    }
}

/// The class's table: per student the build, each task (required: 1 or 0; extra: its points),
/// whether every required task passed, the total of the extras after the lab's cap, and how many
/// lines the teacher should read.
pub fn csv(lab: &'static Lab, graded: &[Graded], expectations: &Expectations) -> Result<Vec<u8>> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["student".to_string(), "build_ok".to_string()];
    for (i, t) in lab.tasks.iter().enumerate() {
        header.push(format!(
            "{} {}: {}",
            crate::course::tag(lab, i),
            task_kind(t.tenths),
            t.what
        ));
    }
    header.extend(["passed".into(), "total".into(), "lines_to_read".into()]);
    writer.write_record(header.iter().map(|h| cell(h)))?;
    for g in graded {
        let s = score(lab, g, expectations);
        let mut row = vec![
            cell(&g.id),
            if g.built() { "yes" } else { "no" }.to_string(),
        ];
        for t in &s.tasks {
            row.push(match t.task.tenths {
                None => u8::from(t.passed).to_string(),
                Some(_) => points(t.tenths),
            });
        }
        row.push(if s.passed() { "yes" } else { "no" }.to_string());
        row.push(points(s.tenths));
        row.push(g.flags.len().to_string());
        writer.write_record(&row)?;
    }
    writer.into_inner().context("writing grades.csv")
}

/// A folder of the report as a relative URL (each segment percent-encoded: ids hold spaces,
/// `#`, `?`).
fn url(folder: &str) -> String {
    folder
        .split('/')
        .map(|s| utf8_percent_encode(s, SEGMENT).to_string())
        .collect::<Vec<_>>()
        .join("/")
}

fn index(
    context: &Run,
    reference: &Graded,
    graded: &[Graded],
    expectations: &Expectations,
) -> Result<String> {
    let lab = context.lab;
    let rs = score(lab, reference, expectations);
    let reference_tests = reference.tests.iter().filter(|t| t.passed).count();
    let mut body = format!(
        "<h1>{}: {} submissions</h1>\n<p>{}</p>\n<p>The reference solution: {} of {} tests \
         passed, required {} of {}, extras {} (<a href=\"{REFERENCE}/report.html\">its \
         page</a>). Points: <a href=\"grades.csv\">grades.csv</a>.</p>\n",
        lab.name,
        graded.len(),
        escape(lab.chapter),
        reference_tests,
        reference.tests.len(),
        rs.required_passed,
        rs.required,
        points(rs.tenths)
    );
    body.push_str(
        "<table><tr><th>student</th><th>build</th><th>required</th><th>lab</th>\
                   <th>extras</th><th>lines to read</th>",
    );
    for p in &reference.pictures {
        let _ = write!(body, "<th>{}</th>", escape(p.scenario.name));
    }
    body.push_str("</tr>\n");
    for g in graded {
        let s = score(lab, g, expectations);
        let link = format!(
            "<a href=\"{}/report.html\">{}</a>",
            escape(&url(&g.folder)),
            escape(&g.id)
        );
        if let Some(why) = &g.refused {
            let _ = writeln!(
                body,
                "<tr><td>{link}</td><td colspan=\"{}\" class=\"bad\">not graded: {}</td></tr>",
                5 + reference.pictures.len(),
                escape(why)
            );
            continue;
        }
        let _ = write!(
            body,
            "<tr><td>{link}</td><td>{}</td><td>{} / {}</td><td>{}</td><td>{}</td><td>{}</td>",
            if g.built() {
                "<span class=\"ok\">ok</span>"
            } else {
                "<span class=\"bad\">failed</span>"
            },
            s.required_passed,
            s.required,
            verdict(s.passed()),
            points(s.tenths),
            g.flags.len()
        );
        for p in &reference.pictures {
            let png = context
                .out
                .join(&g.folder)
                .join(format!("{}.png", p.scenario.name));
            let _ = write!(body, "<td>{}</td>", img(&png, Some(THUMBNAIL))?);
        }
        body.push_str("</tr>\n");
    }
    body.push_str("</table>\n");
    Ok(page(context, &format!("{}: grades", lab.name), &body))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_that_would_be_formulas_are_text() {
        for formula in [
            "=HYPERLINK(\"http://x\",\"y\")",
            "+1",
            "-2+3",
            "@SUM(A1)",
            "\t=1",
            "\r+1",
        ] {
            assert!(cell(formula).starts_with('\''), "{formula:?}");
        }
        // A tab or a carriage return goes with the other control characters.
        assert_eq!(cell("\t=1"), "'=1");
        assert_eq!(cell("\rx"), "x");
        assert_eq!(cell("Ivana Horvat-Šimić"), "Ivana Horvat-Šimić");
        assert_eq!(cell("0.5"), "0.5");
    }

    #[test]
    fn the_csv_quotes_what_needs_it() {
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer
            .write_record([cell("a, b"), cell("say \"hi\""), cell("=1+1")])
            .unwrap();
        let text = String::from_utf8(writer.into_inner().unwrap()).unwrap();
        assert_eq!(text, "\"a, b\",\"say \"\"hi\"\"\",'=1+1\n");
    }

    #[test]
    fn folders_become_urls_and_markup_is_escaped() {
        assert_eq!(
            url("students/Ivana Horvat-Šimić"),
            "students/Ivana%20Horvat-%C5%A0imi%C4%87"
        );
        assert_eq!(url("students/a#b?c"), "students/a%23b%3Fc");
        assert_eq!(escape("<b>&\"</b>"), "&lt;b&gt;&amp;&quot;&lt;/b&gt;");
        assert_eq!(
            inline("see `src/a.rs` now"),
            "see <code>src/a.rs</code> now"
        );
        assert_eq!(
            markdown_text("[x](javascript:y)"),
            "\\[x\\]\\(javascript:y\\)"
        );
    }

    #[test]
    fn a_fence_is_longer_than_any_backticks_inside() {
        let message = "left: ```\n```\nright";
        let block = fenced(message);
        assert!(block.starts_with("````text\n"), "{block}");
        assert!(block.ends_with("\n````"));
        assert_eq!(fenced("plain"), "```text\nplain\n```");
    }

    #[test]
    fn long_messages_are_cut_on_a_character_boundary() {
        let long = "č".repeat(MESSAGE_MAX);
        let shown = cut(&long);
        assert!(shown.contains("more bytes in the log"));
        assert!(shown.len() < MESSAGE_MAX + 100);
    }

    #[test]
    fn a_picture_is_taken_only_as_a_picture_within_the_limits() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("good.png");
        RgbaImage::new(4, 3).save(&good).unwrap();
        take_picture(&good, &dir.path().join("out/good.png")).expect("a picture");
        assert_eq!(
            image::open(dir.path().join("out/good.png"))
                .unwrap()
                .width(),
            4
        );
        // Not twice: the report's files are new.
        assert!(take_picture(&good, &dir.path().join("out/good.png")).is_err());
        let text = dir.path().join("text.png");
        std::fs::write(&text, "not a picture").unwrap();
        assert!(take_picture(&text, &dir.path().join("out/text.png")).is_err());
        // Wider than any scenario draws: refused by its size, before its pixels are decoded.
        let wide = dir.path().join("wide.png");
        RgbaImage::new(PICTURE_SIDE + 1, 1).save(&wide).unwrap();
        let err = take_picture(&wide, &dir.path().join("out/wide.png")).unwrap_err();
        assert!(format!("{err:#}").contains("limits"), "{err:#}");
        #[cfg(unix)]
        {
            let link = dir.path().join("link.png");
            std::os::unix::fs::symlink(&good, &link).unwrap();
            assert!(take_picture(&link, &dir.path().join("out/link.png")).is_err());
        }
    }
}
