//! The grader's output: per student a Markdown page and a self-contained HTML page (pictures
//! inlined), and for the class `grades.csv` and an HTML index with thumbnails.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use image::RgbaImage;

use super::{score, Graded, Picture, Score, REFERENCE};
use crate::course::{points, Lab};
use crate::scenario;

/// The most of a build log or a failure message a page shows.
const MESSAGE_MAX: usize = 6000;
const THUMBNAIL: u32 = 160;

/// Writes every page, the CSV and the index into `out`; `reference` is the reference solution's
/// run, whose pictures the students' are compared with.
pub fn write(lab: &'static Lab, out: &Path, reference: &Graded, graded: &[Graded]) -> Result<()> {
    let mut graded = graded.to_vec();
    for g in &mut graded {
        compare_pictures(out, &g.id, &mut g.pictures)?;
    }
    let mut reference = reference.clone();
    for p in reference.pictures.iter_mut().filter(|p| p.rendered) {
        p.verdict = "the reference".into();
        p.matches = true;
    }
    graded.sort_by_key(|g| g.id.to_lowercase());
    for g in graded.iter().chain(std::iter::once(&reference)) {
        let folder = out.join(&g.id);
        std::fs::create_dir_all(&folder)?;
        let s = score(lab, g);
        std::fs::write(folder.join("report.md"), markdown(lab, g, &s))
            .with_context(|| format!("writing {}", folder.join("report.md").display()))?;
        std::fs::write(folder.join("report.html"), html(lab, out, g, &s)?)
            .with_context(|| format!("writing {}", folder.join("report.html").display()))?;
    }
    std::fs::write(out.join("grades.csv"), csv(lab, &graded)).context("writing grades.csv")?;
    std::fs::write(
        out.join("index.html"),
        index(lab, out, &reference, &graded)?,
    )
    .context("writing index.html")?;
    Ok(())
}

/// Compares each rendered picture of `id` with the reference's and writes `<name>-diff.png`.
fn compare_pictures(out: &Path, id: &str, pictures: &mut [Picture]) -> Result<()> {
    for p in pictures.iter_mut().filter(|p| p.rendered) {
        let name = p.scenario.name;
        let theirs = out.join(id).join(format!("{name}.png"));
        let reference = out.join(REFERENCE).join(format!("{name}.png"));
        let (Ok(theirs), Ok(reference)) = (image::open(&theirs), image::open(&reference)) else {
            p.verdict = "no reference picture to compare with".into();
            continue;
        };
        let comparison = scenario::compare(&theirs.to_rgba8(), &reference.to_rgba8());
        let diff = out.join(id).join(format!("{name}-diff.png"));
        comparison
            .diff
            .save(&diff)
            .with_context(|| format!("writing {}", diff.display()))?;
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

/// The page's first lines: the verdict a student reads first.
fn headline(lab: &Lab, g: &Graded, s: &Score) -> Vec<String> {
    let mut lines = Vec::new();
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
        "Graded: the submission's `src/` and `shaders/{}/`; its Cargo.toml and tests are the \
         course's.",
        lab.name
    ));
    lines.extend(g.notes.iter().cloned());
    lines
}

fn task_kind(tenths: Option<u32>) -> String {
    tenths.map_or("required".into(), |t| format!("extra ({} boda)", points(t)))
}

fn markdown(lab: &Lab, g: &Graded, s: &Score) -> String {
    let mut md = format!("# {}: {}\n\n", lab.name, g.id);
    for line in headline(lab, g, s) {
        let _ = writeln!(md, "{line}\n");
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
            let _ = writeln!(md, "`{test}`:\n\n```text\n{}\n```\n", cut(why));
        }
    }
    if !g.pictures.is_empty() {
        md.push_str("\n## Pictures\n\nYours, the reference's, and where they differ (red).\n\n");
        for p in &g.pictures {
            let name = p.scenario.name;
            let _ = writeln!(md, "### {name}: {}\n\n{}\n", p.scenario.shows, p.verdict);
            if p.rendered {
                let _ = writeln!(
                    md,
                    "| yours | reference | difference |\n|---|---|---|\n\
                     | ![]({name}.png) | ![](../{REFERENCE}/{name}.png) | ![]({name}-diff.png) |\n"
                );
            }
        }
    }
    let others: Vec<_> = g
        .tests
        .iter()
        .filter(|t| !lab.tasks.iter().any(|k| k.tests.contains(&t.name.as_str())))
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
        let _ = writeln!(md, "\n## Build errors\n\n```text\n{}\n```", cut(&b.errors));
    }
    md
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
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

const BASE64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

fn base64(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &b)| n | u32::from(b) << (16 - 8 * i));
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(BASE64[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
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
        base64(&png_bytes(&picture)?)
    ))
}

const STYLE: &str = "body{font-family:system-ui,sans-serif;max-width:72rem;margin:2rem auto;\
                     padding:0 1rem;color:#222}table{border-collapse:collapse;margin:1rem 0}\
                     td,th{border:1px solid #ccc;padding:.3rem .6rem;vertical-align:top;\
                     text-align:left}pre{background:#f4f4f4;padding:.6rem;overflow:auto;\
                     white-space:pre-wrap}.ok{color:#176f2c}.bad{color:#b00020;font-weight:bold}\
                     img{max-width:100%;image-rendering:pixelated}.none{color:#888}";

fn page(title: &str, body: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\
         <style>{STYLE}</style></head><body>\n{body}</body></html>\n",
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

fn html(lab: &Lab, out: &Path, g: &Graded, s: &Score) -> Result<String> {
    let mut body = format!("<h1>{}: {}</h1>\n", lab.name, escape(&g.id));
    for line in headline(lab, g, s) {
        let _ = writeln!(body, "<p>{}</p>", inline(&line));
    }
    if g.refused.is_some() {
        return Ok(page(&g.id, &body));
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
                "<h3>{name}: {}</h3>\n<p>{}</p>",
                escape(p.scenario.shows),
                escape(&p.verdict)
            );
            if p.rendered {
                let _ = writeln!(
                    body,
                    "<table><tr><th>yours</th><th>reference</th><th>difference</th></tr><tr>\
                     <td>{}</td><td>{}</td><td>{}</td></tr></table>",
                    img(&out.join(&g.id).join(format!("{name}.png")), None)?,
                    img(&out.join(REFERENCE).join(format!("{name}.png")), None)?,
                    img(&out.join(&g.id).join(format!("{name}-diff.png")), None)?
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
    Ok(page(&format!("{}: {}", lab.name, g.id), &body))
}

fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The class's table: per student the build, each task (required: 1 or 0; extra: its points),
/// whether every required task passed, and the total of the extras after the lab's cap.
pub fn csv(lab: &'static Lab, graded: &[Graded]) -> String {
    let mut header = vec!["student".to_string(), "build_ok".to_string()];
    for (i, t) in lab.tasks.iter().enumerate() {
        header.push(format!(
            "{} {}: {}",
            task_tag(lab, i),
            task_kind(t.tenths),
            t.what
        ));
    }
    header.extend(["passed".to_string(), "total".to_string()]);
    let mut text = header
        .iter()
        .map(|h| csv_field(h))
        .collect::<Vec<_>>()
        .join(",");
    text.push('\n');
    for g in graded {
        let s = score(lab, g);
        let mut row = vec![
            g.id.clone(),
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
        text.push_str(
            &row.iter()
                .map(|f| csv_field(f))
                .collect::<Vec<_>>()
                .join(","),
        );
        text.push('\n');
    }
    text
}

/// `R1`, `R2` for required tasks and `E1`, `E2` for extras, in the table's order.
fn task_tag(lab: &Lab, index: usize) -> String {
    let task = &lab.tasks[index];
    let same_kind = lab.tasks[..index]
        .iter()
        .filter(|t| t.tenths.is_some() == task.tenths.is_some())
        .count();
    format!(
        "{}{}",
        if task.tenths.is_some() { 'E' } else { 'R' },
        same_kind + 1
    )
}

fn index(lab: &'static Lab, out: &Path, reference: &Graded, graded: &[Graded]) -> Result<String> {
    let rs = score(lab, reference);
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
                   <th>extras</th>",
    );
    for p in &reference.pictures {
        let _ = write!(body, "<th>{}</th>", escape(p.scenario.name));
    }
    body.push_str("</tr>\n");
    for g in graded {
        let s = score(lab, g);
        let link = format!(
            "<a href=\"{0}/report.html\">{1}</a>",
            escape(&percent(&g.id)),
            escape(&g.id)
        );
        if let Some(why) = &g.refused {
            let _ = writeln!(
                body,
                "<tr><td>{link}</td><td colspan=\"{}\" class=\"bad\">not graded: {}</td></tr>",
                4 + reference.pictures.len(),
                escape(why)
            );
            continue;
        }
        let _ = write!(
            body,
            "<tr><td>{link}</td><td>{}</td><td>{} / {}</td><td>{}</td><td>{}</td>",
            if g.built() {
                "<span class=\"ok\">ok</span>"
            } else {
                "<span class=\"bad\">failed</span>"
            },
            s.required_passed,
            s.required,
            verdict(s.passed()),
            points(s.tenths)
        );
        for p in &reference.pictures {
            let png = out.join(&g.id).join(format!("{}.png", p.scenario.name));
            let _ = write!(body, "<td>{}</td>", img(&png, Some(THUMBNAIL))?);
        }
        body.push_str("</tr>\n");
    }
    body.push_str("</table>\n");
    Ok(page(&format!("{}: grades", lab.name), &body))
}

/// A student id as a relative URL: folder names may hold spaces and `#`.
fn percent(id: &str) -> String {
    let mut url = String::new();
    for b in id.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            url.push(b as char);
        } else {
            let _ = write!(url, "%{b:02X}");
        }
    }
    url
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_of_the_rfc_4648_vectors() {
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded, "{plain}");
        }
    }

    #[test]
    fn csv_quotes_what_needs_it() {
        assert_eq!(csv_field("plain"), "plain");
        assert_eq!(csv_field("a, b"), "\"a, b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }

    #[test]
    fn ids_become_urls_and_markup_is_escaped() {
        assert_eq!(
            percent("Ivana Horvat-Šimić"),
            "Ivana%20Horvat-%C5%A0imi%C4%87"
        );
        assert_eq!(escape("<b>&\"</b>"), "&lt;b&gt;&amp;&quot;&lt;/b&gt;");
        assert_eq!(
            inline("see `src/a.rs` now"),
            "see <code>src/a.rs</code> now"
        );
    }

    #[test]
    fn long_messages_are_cut_on_a_character_boundary() {
        let long = "č".repeat(MESSAGE_MAX);
        let shown = cut(&long);
        assert!(shown.contains("more bytes in the log"));
        assert!(shown.len() < MESSAGE_MAX + 100);
    }
}
