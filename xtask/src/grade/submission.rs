//! A student's submission: unpacked, found, and put into a grading workspace. What is graded is
//! the student's `src/` and `shaders/<lab>/`; the lab's `Cargo.toml` and tests are the course's,
//! and so is every test module at the end of a source file.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::files::copy_dir;

/// The most a zip may unpack to, and the most entries it may hold: a submission is a crate.
const ZIP_MAX_BYTES: u64 = 256 * 1024 * 1024;
const ZIP_MAX_ENTRIES: usize = 20_000;
/// How deep below the submission's top the crate and its shaders are looked for.
const SEARCH_DEPTH: usize = 4;

/// Where a submission's files are.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// The lab crate's folder (with `Cargo.toml` and `src/`).
    pub krate: PathBuf,
    /// The lab's `shaders/<lab>/` folder, when the submission has one.
    pub shaders: Option<PathBuf>,
}

/// The student id of a submission: its folder's name, or its zip's name without `.zip`.
pub fn student_id(path: &Path) -> Option<String> {
    let name = path.file_name()?.to_str()?;
    let id = name.strip_suffix(".zip").unwrap_or(name);
    (!id.is_empty() && !id.starts_with('.')).then(|| id.to_string())
}

/// Unpacks the zip `archive` into `into`. An entry that would land outside `into` (an absolute
/// path, `..`), a symbolic link, or an archive larger than [`ZIP_MAX_BYTES`] refuses the whole
/// zip: nothing of a crafted archive reaches the disk outside the scratch folder.
pub fn unzip(archive: &Path, into: &Path) -> Result<()> {
    let file = std::fs::File::open(archive)
        .with_context(|| format!("cannot open {}", archive.display()))?;
    let mut zip = zip::ZipArchive::new(file)
        .with_context(|| format!("{} is not a zip archive", archive.display()))?;
    if zip.len() > ZIP_MAX_ENTRIES {
        bail!(
            "the zip holds {} entries (at most {ZIP_MAX_ENTRIES})",
            zip.len()
        );
    }
    // Check every entry before writing any.
    let mut total = 0u64;
    for i in 0..zip.len() {
        let entry = zip.by_index(i).context("a damaged zip entry")?;
        let name = entry.name().map(|n| n.into_owned()).unwrap_or_default();
        if entry.enclosed_name().is_none() || escapes(&name) {
            bail!("refused: the zip entry `{name}` points outside the submission's folder");
        }
        if entry.is_symlink() {
            bail!("refused: the zip entry `{name}` is a symbolic link");
        }
        total += entry.size();
    }
    if total > ZIP_MAX_BYTES {
        bail!("the zip unpacks to {total} bytes (at most {ZIP_MAX_BYTES})");
    }
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).context("a damaged zip entry")?;
        let Some(relative) = entry.enclosed_name() else {
            bail!("refused: a zip entry points outside the submission's folder");
        };
        let path = into.join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&path)?;
            continue;
        }
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let mut out = std::fs::File::create(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        std::io::copy(&mut entry, &mut out)
            .with_context(|| format!("unpacking {}", entry.name().unwrap_or_default()))?;
    }
    Ok(())
}

/// A name with a `..` anywhere, a root or a drive: refused even where `..` would stay inside,
/// because no tool that packs a crate writes one. Both separators count (zips made on Windows).
fn escapes(name: &str) -> bool {
    let unified = name.replace('\\', "/");
    unified.starts_with('/')
        || unified.split('/').any(|part| part == "..")
        || unified.as_bytes().get(1) == Some(&b':')
}

/// The folders below `top` (itself included) down to [`SEARCH_DEPTH`], sorted, without hidden
/// folders and build outputs.
fn folders(top: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut level = vec![top.to_path_buf()];
    for _ in 0..=SEARCH_DEPTH {
        let mut next = Vec::new();
        for dir in level {
            if let Ok(entries) = std::fs::read_dir(&dir) {
                for entry in entries.flatten() {
                    let name = entry.file_name();
                    let name = name.to_string_lossy();
                    let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
                    if is_dir && !name.starts_with('.') && name != "target" {
                        next.push(entry.path());
                    }
                }
            }
            out.push(dir);
        }
        level = next;
    }
    out.sort();
    out
}

/// Whether `manifest` is the manifest of the package `lab`.
fn names_package(manifest: &Path, lab: &str) -> bool {
    let Ok(text) = std::fs::read_to_string(manifest) else {
        return false;
    };
    let mut in_package = false;
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            in_package = line == "[package]";
        } else if in_package {
            if let Some(value) = line.strip_prefix("name").map(str::trim_start) {
                if let Some(value) = value.strip_prefix('=') {
                    return value.trim().trim_matches('"') == lab;
                }
            }
        }
    }
    false
}

/// Finds the crate `lab` in a submission, laid out as the starter has it (`crates/<lab>/` and
/// `shaders/<lab>/` of a whole workspace), or as the crate folder alone, at any depth down to
/// [`SEARCH_DEPTH`] (a zip of a folder adds one).
pub fn find(top: &Path, lab: &str) -> Result<Found> {
    let all = folders(top);
    let crates: Vec<&PathBuf> = all
        .iter()
        .filter(|d| names_package(&d.join("Cargo.toml"), lab) && d.join("src").is_dir())
        .collect();
    let krate = match crates.as_slice() {
        [one] => (*one).clone(),
        [] => bail!(
            "no crate `{lab}` in the submission: expected a folder with a Cargo.toml that says \
             name = \"{lab}\" and a src/ folder (as in the starter, crates/{lab}/)"
        ),
        many => bail!(
            "{} crates named `{lab}` in the submission ({}); hand in one",
            many.len(),
            listed(top, many)
        ),
    };
    let shaders: Vec<&PathBuf> = all
        .iter()
        .filter(|d| {
            d.file_name().is_some_and(|n| n == lab)
                && d.parent()
                    .and_then(Path::file_name)
                    .is_some_and(|n| n == "shaders")
        })
        .collect();
    let shaders = match shaders.as_slice() {
        [] => None,
        [one] => Some((*one).clone()),
        many => bail!(
            "{} folders shaders/{lab}/ in the submission ({}); hand in one",
            many.len(),
            listed(top, many)
        ),
    };
    Ok(Found { krate, shaders })
}

/// The paths, relative to `top`, for a message that names several.
fn listed(top: &Path, paths: &[&PathBuf]) -> String {
    paths
        .iter()
        .map(|p| relative(top, p))
        .collect::<Vec<_>>()
        .join(", ")
}

fn relative(top: &Path, path: &Path) -> String {
    let shown = path.strip_prefix(top).unwrap_or(path);
    if shown.as_os_str().is_empty() {
        ".".into()
    } else {
        shown
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/")
    }
}

/// Every file below `dir`, as `/`-separated paths relative to it, sorted.
pub fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.is_file() {
                out.push(relative(dir, &path));
            }
        }
    }
    out.sort();
    out
}

/// The line where a file's own test module begins: `#[cfg(test)]` followed by `mod tests {` (or
/// `pub(crate) mod tests {`). By the course's convention it is the last item of the file.
fn tests_start(text: &str) -> Option<usize> {
    let lines: Vec<&str> = text.lines().collect();
    (0..lines.len().saturating_sub(1)).rev().find(|&i| {
        lines[i].trim() == "#[cfg(test)]"
            && matches!(
                lines[i + 1].trim(),
                "mod tests {" | "pub(crate) mod tests {" | "pub mod tests {"
            )
    })
}

/// The student's `student` source with its test module replaced by the course's (the one that
/// ends `course`); a file without one gets the course's appended. A course file without a test
/// module leaves the student's text as it is.
pub fn with_course_tests(student: &str, course: &str) -> String {
    let Some(start) = tests_start(course) else {
        return student.to_string();
    };
    let course_tests: Vec<&str> = course.lines().skip(start).collect();
    let own: Vec<&str> = match tests_start(student) {
        Some(end) => student.lines().take(end).collect(),
        None => student.lines().collect(),
    };
    let mut out = own.join("\n");
    out = out.trim_end().to_string();
    out.push_str("\n\n");
    out.push_str(&course_tests.join("\n"));
    out.push('\n');
    out
}

/// What installing a submission noticed, for the report.
#[derive(Debug, Default)]
pub struct Installed {
    /// The starter's source files the submission does not have.
    pub missing: Vec<String>,
    /// Source files whose test module was replaced by the course's.
    pub tests_replaced: Vec<String>,
    /// Whether the submission brought its own shaders.
    pub own_shaders: bool,
}

/// Puts a submission into the grading workspace `work`: `crates/<lab>/` becomes the course's
/// crate (`course` is the starter workspace it was made from) with the student's `src/`, each
/// source file keeping the course's tests; `shaders/<lab>/` the course's shaders with the
/// student's laid over them.
pub fn install(found: &Found, course: &Path, work: &Path, lab: &str) -> Result<Installed> {
    let crate_dir = work.join("crates").join(lab);
    if crate_dir.exists() {
        std::fs::remove_dir_all(&crate_dir)
            .with_context(|| format!("clearing {}", crate_dir.display()))?;
    }
    let course_crate = course.join("crates").join(lab);
    copy_dir(&course_crate, &crate_dir)?;
    let src = crate_dir.join("src");
    std::fs::remove_dir_all(&src).with_context(|| format!("clearing {}", src.display()))?;
    copy_dir(&found.krate.join("src"), &src)?;

    let mut installed = Installed::default();
    let theirs = files(&src);
    for file in files(&course_crate.join("src")) {
        if !theirs.contains(&file) {
            installed.missing.push(format!("src/{file}"));
            continue;
        }
        if !file.ends_with(".rs") {
            continue;
        }
        let course_text = std::fs::read_to_string(course_crate.join("src").join(&file))?;
        let path = src.join(&file);
        let student_text = String::from_utf8_lossy(&std::fs::read(&path)?).into_owned();
        let graded = with_course_tests(&student_text, &course_text);
        if graded != student_text {
            installed.tests_replaced.push(format!("src/{file}"));
            std::fs::write(&path, graded)?;
        }
    }

    let shaders = work.join("shaders").join(lab);
    if shaders.exists() {
        std::fs::remove_dir_all(&shaders)?;
    }
    let course_shaders = course.join("shaders").join(lab);
    if course_shaders.is_dir() {
        copy_dir(&course_shaders, &shaders)?;
    }
    if let Some(own) = &found.shaders {
        copy_dir(own, &shaders)?;
        installed.own_shaders = true;
    }
    Ok(installed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn zip_of(path: &Path, entries: &[(&str, &str)]) {
        let file = std::fs::File::create(path).expect("create zip");
        let mut zip = zip::ZipWriter::new(file);
        for (name, text) in entries {
            zip.start_file(*name, zip::write::SimpleFileOptions::default())
                .expect("start entry");
            zip.write_all(text.as_bytes()).expect("write entry");
        }
        zip.finish().expect("finish zip");
    }

    #[test]
    fn zips_that_escape_their_folder_are_refused_before_anything_is_written() {
        let dir = tempfile::tempdir().expect("temp dir");
        for bad in [
            "../evil.rs",
            "a/../../evil.rs",
            "/etc/evil",
            "a\\..\\..\\evil",
            "C:/evil",
        ] {
            let archive = dir.path().join("bad.zip");
            zip_of(&archive, &[("ok/first.rs", "fine"), (bad, "boom")]);
            let into = dir.path().join("into");
            let err = unzip(&archive, &into).expect_err(bad).to_string();
            assert!(err.contains("refused"), "{bad}: {err}");
            assert!(!into.exists(), "{bad}: something was written");
        }
        assert!(!dir.path().join("evil.rs").exists());
    }

    #[test]
    fn a_good_zip_unpacks_and_its_crate_is_found_one_folder_down() {
        let dir = tempfile::tempdir().expect("temp dir");
        let archive = dir.path().join("Ivana Horvat-Šimić.zip");
        zip_of(
            &archive,
            &[
                (
                    "hand-in/crates/vjezba1/Cargo.toml",
                    "[package]\nname = \"vjezba1\"\n",
                ),
                ("hand-in/crates/vjezba1/src/lib.rs", "pub fn f() {}\n"),
                ("hand-in/shaders/vjezba1/a.frag", "void main() {}\n"),
            ],
        );
        assert_eq!(student_id(&archive).as_deref(), Some("Ivana Horvat-Šimić"));
        let into = dir.path().join("u");
        unzip(&archive, &into).expect("unzips");
        let found = find(&into, "vjezba1").expect("found");
        assert_eq!(found.krate, into.join("hand-in/crates/vjezba1"));
        assert_eq!(found.shaders, Some(into.join("hand-in/shaders/vjezba1")));
        assert!(find(&into, "vjezba2").is_err());
    }

    #[test]
    fn two_crates_of_the_lab_are_ambiguous() {
        let dir = tempfile::tempdir().expect("temp dir");
        for copy in ["a", "b"] {
            let c = dir.path().join(copy);
            std::fs::create_dir_all(c.join("src")).expect("mkdir");
            std::fs::write(c.join("Cargo.toml"), "[package]\nname = \"vjezba1\"\n").expect("w");
        }
        let err = find(dir.path(), "vjezba1").expect_err("two").to_string();
        assert!(err.contains("2 crates named `vjezba1`"), "{err}");
        assert!(err.contains("a, b"), "{err}");
    }

    #[test]
    fn the_course_test_module_replaces_the_students() {
        let course = "fn f() {}\n\n#[cfg(test)]\nmod tests {\n    #[test]\n    fn real() {}\n}\n";
        let student =
            "fn f() { 1; }\n\n#[cfg(test)]\nmod tests {\n    #[test]\n    fn fake() {}\n}\n";
        let graded = with_course_tests(student, course);
        assert!(graded.starts_with("fn f() { 1; }\n\n#[cfg(test)]\nmod tests {"));
        assert!(
            graded.contains("fn real()") && !graded.contains("fn fake()"),
            "{graded}"
        );
        // A student who deleted the tests gets them back; other test modules stay theirs.
        let bare = "fn f() {}\n#[cfg(test)]\nmod walk_tests {}\n";
        let graded = with_course_tests(bare, course);
        assert!(graded.contains("mod walk_tests {}") && graded.contains("fn real()"));
        assert_eq!(with_course_tests(student, "fn f() {}\n"), student);
    }
}
