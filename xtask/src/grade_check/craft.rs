//! Making crafted hand-ins, and what is required of the grader's output for each.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, ensure, Context, Result};

use crate::files::copy_dir;

/// One crafted hand-in and what the grader must make of it.
pub struct Crafted {
    /// The hand-in (a folder or a zip).
    pub path: PathBuf,
    /// The id the grader takes from it.
    pub id: String,
    /// Its row of `grades.csv` after the id, without `lines_to_read`.
    pub row: &'static str,
    /// What its report.md must say.
    pub says: Vec<String>,
    /// What none of its reports (Markdown or HTML) may hold.
    pub lacks: Vec<String>,
    /// What its HTML page may not hold (its Markdown shows it as text in a code block).
    pub html_lacks: Vec<String>,
    /// Whether the report must list lines for the teacher to read.
    pub flagged: bool,
    /// Its folder in the report, where the id does not name it (a second of one folder name).
    pub folder: Option<String>,
}

impl Crafted {
    pub fn new(path: &Path, row: &'static str) -> Crafted {
        let id = crate::grade::submission::student_id(path).unwrap_or_default();
        Crafted {
            path: path.to_path_buf(),
            id,
            row,
            says: Vec::new(),
            lacks: Vec::new(),
            html_lacks: Vec::new(),
            flagged: false,
            folder: None,
        }
    }

    pub fn says(mut self, text: &str) -> Crafted {
        self.says.push(text.to_string());
        self
    }

    pub fn lacks(mut self, text: &str) -> Crafted {
        self.lacks.push(text.to_string());
        self
    }

    pub fn html_lacks(mut self, text: &str) -> Crafted {
        self.html_lacks.push(text.to_string());
        self
    }

    pub fn in_folder(mut self, folder: &str) -> Crafted {
        self.folder = Some(folder.to_string());
        self
    }

    /// Its report.md.
    pub fn report_path(&self, out: &Path) -> PathBuf {
        match &self.folder {
            Some(folder) => out.join(folder).join("report.md"),
            None => super::report_path(out, &self.id),
        }
    }

    /// The report must list lines of the hand-in for the teacher to read.
    pub fn flagged(mut self) -> Crafted {
        self.flagged = true;
        self
    }
}

/// The lab crate's folder in a crafted hand-in laid out as the starter (`crates/<lab>`).
pub fn krate(hand_in: &Path, lab: &str) -> PathBuf {
    hand_in.join("crates").join(lab)
}

/// A hand-in of the solution's `crates/<lab>/` and, where the lab has shaders, its
/// `shaders/<lab>/` (without them the course's starter shaders would count).
pub fn solution(root: &Path, lab: &str, into: &Path) -> Result<()> {
    copy_dir(&root.join("crates").join(lab), &krate(into, lab))?;
    let shaders = root.join("shaders").join(lab);
    if shaders.is_dir() {
        copy_dir(&shaders, &into.join("shaders").join(lab))?;
    }
    Ok(())
}

/// A hand-in of the starter's `crates/<lab>/` (from the starter workspace `starter`).
pub fn starter(starter: &Path, lab: &str, into: &Path) -> Result<()> {
    copy_dir(&krate(starter, lab), &krate(into, lab))?;
    let shaders = starter.join("shaders").join(lab);
    if shaders.is_dir() {
        copy_dir(&shaders, &into.join("shaders").join(lab))?;
    }
    Ok(())
}

fn read(file: &Path) -> Result<String> {
    std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))
}

fn write(file: &Path, text: &str) -> Result<()> {
    std::fs::write(file, text).with_context(|| format!("writing {}", file.display()))
}

pub fn append(file: &Path, code: &str) -> Result<()> {
    let mut text = read(file)?;
    text.push_str(code);
    write(file, &text)
}

/// Inserts `code` on the line after the first line of `file` that contains `anchor`.
pub fn insert_after(file: &Path, anchor: &str, code: &str) -> Result<()> {
    let text = read(file)?;
    let Some(at) = text.find(anchor) else {
        bail!(
            "{}: no line with `{anchor}` to craft a submission from",
            file.display()
        );
    };
    let end = text[at..].find('\n').map_or(text.len(), |i| at + i + 1);
    write(file, &format!("{}{code}\n{}", &text[..end], &text[end..]))
}

/// Inserts `code` after every `// TODO(student):` line of `file` that is inside a function
/// (indented): every part of the starter a test reaches then runs it first.
pub fn after_every_todo(file: &Path, code: &str) -> Result<usize> {
    let text = read(file)?;
    let mut out = String::new();
    let mut count = 0;
    for line in text.lines() {
        out.push_str(line);
        out.push('\n');
        let indent = &line[..line.len() - line.trim_start().len()];
        if line.trim_start().starts_with("// TODO(student):") && !indent.is_empty() {
            out.push_str(&format!("{indent}{code}\n"));
            count += 1;
        }
    }
    write(file, &out)?;
    Ok(count)
}

pub fn replace(file: &Path, from: &str, to: &str) -> Result<()> {
    let text = read(file)?;
    ensure!(
        text.contains(from),
        "{}: no `{from}` to craft a submission from",
        file.display()
    );
    write(file, &text.replacen(from, to, 1))
}

/// Zips `folder` with its files under `top/`.
pub fn zip_folder(folder: &Path, top: &str, archive: &Path) -> Result<()> {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(archive)?);
    for file in crate::grade::submission::files(folder) {
        zip.start_file(
            format!("{top}/{file}"),
            zip::write::SimpleFileOptions::default(),
        )?;
        zip.write_all(&std::fs::read(folder.join(&file))?)?;
    }
    zip.finish()?;
    Ok(())
}

/// A zip of the given entries, as they are (two of one name, a climbing path).
pub fn zip_entries(archive: &Path, entries: &[(&str, &str)]) -> Result<()> {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(archive)?);
    for (name, text) in entries {
        zip.start_file(*name, zip::write::SimpleFileOptions::default())?;
        zip.write_all(text.as_bytes())?;
    }
    zip.finish()?;
    Ok(())
}

/// A crafted hand-in's report.md.
pub fn report(out: &Path, id: &str) -> Result<String> {
    let path = super::report_path(out, id);
    std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))
}

/// What differs between the class's requirements and the grader's output in `out`.
pub fn check_class(out: &Path, class: &[Crafted]) -> Result<Vec<String>> {
    let mut problems = Vec::new();
    let csv = std::fs::read_to_string(out.join("grades.csv")).context("reading grades.csv")?;
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let mut rows: Vec<Vec<String>> = Vec::new();
    for record in reader.records() {
        rows.push(record?.iter().map(str::to_string).collect());
    }
    let index = std::fs::read_to_string(out.join("index.html"))?;
    for crafted in class {
        // The CSV shows an id that would be a formula as text.
        let printable = crate::teacher::printable(&crafted.id);
        let shown = if printable.starts_with(['=', '+', '-', '@']) {
            format!("'{printable}")
        } else {
            printable
        };
        let Some(row) = rows.iter().find(|r| r.first() == Some(&shown)) else {
            problems.push(format!("{}: no row in grades.csv", crafted.id));
            continue;
        };
        let got = row[1..row.len() - 1].join(",");
        if got != crafted.row {
            problems.push(format!(
                "{}: the row is {got}, expected {}",
                crafted.id, crafted.row
            ));
        }
        let lines: usize = row.last().and_then(|l| l.parse().ok()).unwrap_or(0);
        if crafted.flagged && lines == 0 {
            problems.push(format!("{}: no lines for the teacher to read", crafted.id));
        }
        let path = crafted.report_path(out);
        let markdown = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) => {
                problems.push(format!("{}: {}: {e}", crafted.id, path.display()));
                continue;
            }
        };
        let html_path = path.with_extension("html");
        let html = std::fs::read_to_string(&html_path).unwrap_or_default();
        for needle in &crafted.says {
            if !markdown.contains(needle.as_str()) {
                problems.push(format!("{}'s report does not say `{needle}`", crafted.id));
            }
        }
        for needle in &crafted.lacks {
            if markdown.contains(needle.as_str()) || html.contains(needle.as_str()) {
                problems.push(format!("{}'s report holds `{needle}`", crafted.id));
            }
        }
        for needle in &crafted.html_lacks {
            if html.contains(needle.as_str()) {
                problems.push(format!("{}'s report.html holds `{needle}`", crafted.id));
            }
        }
        if !html.is_empty()
            && html.matches("src=\"").count()
                != html.matches("src=\"data:image/png;base64,").count()
        {
            problems.push(format!(
                "{}'s report.html links a picture instead of holding it",
                crafted.id
            ));
        }
        let escaped =
            html_escape::encode_double_quoted_attribute(&crate::teacher::printable(&crafted.id))
                .into_owned();
        if !index.contains(&format!(">{escaped}</a>")) {
            problems.push(format!("index.html has no row for {}", crafted.id));
        }
    }
    Ok(problems)
}
