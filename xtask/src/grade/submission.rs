//! A student's hand-in: copied out of where the teacher keeps it (a zip unpacked, a folder copied
//! without following links, both with the same limits), found, and laid out as the grader compiles
//! it. What is graded is the student's `src/` and `shaders/<lab>/`; the lab's `Cargo.toml`, its
//! `tests/`, every test module at the end of a source file and every source file without a task
//! (a solution region) are the course's.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Read as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use unicode_normalization::UnicodeNormalization as _;

use super::instrument::{combine, Marks};

/// The most a hand-in may hold, and the most entries: a hand-in is a crate.
const MAX_BYTES: u64 = 256 * 1024 * 1024;
const MAX_ENTRIES: usize = 20_000;
/// How deep below the hand-in's top the crate and its shaders are looked for.
const SEARCH_DEPTH: usize = 4;
/// The largest `Cargo.toml` read while looking for the crate.
const MANIFEST_MAX: u64 = 64 * 1024;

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

/// A relative path as a key that two names a case-insensitive or normalising file system (macOS,
/// Windows) would take for one file share.
fn folded(path: &str) -> String {
    path.nfc().collect::<String>().to_lowercase()
}

/// Counts what a hand-in unpacks to, and refuses it past the limits or at a second entry of one
/// (folded) name.
#[derive(Default)]
struct Budget {
    bytes: u64,
    entries: usize,
    names: BTreeSet<String>,
}

impl Budget {
    fn take(&mut self, name: &str, bytes: u64) -> Result<()> {
        self.entries += 1;
        self.bytes += bytes;
        if self.entries > MAX_ENTRIES {
            bail!("refused: the hand-in holds more than {MAX_ENTRIES} entries");
        }
        if self.bytes > MAX_BYTES {
            bail!("refused: the hand-in unpacks to more than {MAX_BYTES} bytes");
        }
        if !self.names.insert(folded(name.trim_end_matches('/'))) {
            bail!(
                "refused: `{name}` is in the hand-in twice (names that differ only in case or \
                 accents are one file on Windows and macOS)"
            );
        }
        Ok(())
    }
}

/// Unpacks the zip `archive` into `into`. An entry that would land outside `into` (an absolute
/// path, `..`), a symbolic link, two entries of one name, or an archive past the limits refuses
/// the whole zip before anything is written.
pub fn unzip(archive: &Path, into: &Path) -> Result<()> {
    let file = std::fs::File::open(archive)
        .with_context(|| format!("cannot open {}", archive.display()))?;
    let mut zip = zip::ZipArchive::new(file)
        .with_context(|| format!("{} is not a zip archive", archive.display()))?;
    // A reader keeps one entry of a name; the archive's own count says whether it held more.
    if let Some(declared) = declared_entries(archive)? {
        if declared != zip.len() {
            bail!(
                "refused: the zip holds {declared} entries but only {} names: an entry is in it \
                 twice",
                zip.len()
            );
        }
    }
    if zip.len() > MAX_ENTRIES {
        bail!(
            "refused: the zip holds {} entries (at most {MAX_ENTRIES})",
            zip.len()
        );
    }
    let mut budget = Budget::default();
    for i in 0..zip.len() {
        let entry = zip.by_index(i).context("a damaged zip entry")?;
        let name = entry.name().map(|n| n.into_owned()).unwrap_or_default();
        if entry.enclosed_name().is_none() || escapes(&name) {
            bail!("refused: the zip entry `{name}` points outside the submission's folder");
        }
        if entry.is_symlink() {
            bail!("refused: the zip entry `{name}` is a symbolic link");
        }
        budget.take(&name, entry.size())?;
    }
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).context("a damaged zip entry")?;
        let Some(relative) = entry.enclosed_name() else {
            bail!("refused: a zip entry points outside the submission's folder");
        };
        let path = into.join(&relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&path)?;
            continue;
        }
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let mut out = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        // The declared size is the archive's word: the bytes written are counted again.
        let limit = entry.size().min(MAX_BYTES);
        let copied = std::io::copy(&mut (&mut entry).take(limit + 1), &mut out)
            .with_context(|| format!("unpacking {}", entry.name().unwrap_or_default()))?;
        if copied > limit {
            bail!(
                "refused: the zip entry `{}` is larger than it says",
                relative.display()
            );
        }
    }
    Ok(())
}

/// The number of entries the zip's end record declares (`None` for a zip64 archive, whose count
/// is elsewhere and which no crate of a hand-in's size needs).
fn declared_entries(archive: &Path) -> Result<Option<usize>> {
    use std::io::{Seek, SeekFrom};
    let mut file = std::fs::File::open(archive)?;
    let length = file.seek(SeekFrom::End(0))?;
    // The end record is 22 bytes and may be followed by a comment of up to 65,535.
    let tail = length.min(22 + 65_535);
    file.seek(SeekFrom::Start(length - tail))?;
    let mut bytes = Vec::with_capacity(tail as usize);
    file.take(tail).read_to_end(&mut bytes)?;
    let Some(at) = bytes
        .windows(4)
        .rposition(|w| w == [0x50, 0x4b, 0x05, 0x06])
    else {
        return Ok(None);
    };
    let total = bytes
        .get(at + 10..at + 12)
        .map(|b| u16::from_le_bytes([b[0], b[1]]));
    Ok(total.filter(|&n| n != 0xffff).map(usize::from))
}

/// Copies the folder hand-in `from` into `into`: regular files and folders only (a link, a pipe
/// or a device refuses the hand-in, so no hand-in can point at a classmate's folder or at the
/// teacher's files), without build outputs and hidden folders, within the zips' limits.
pub fn copy_folder(from: &Path, into: &Path) -> Result<()> {
    let mut budget = Budget::default();
    let mut stack = vec![PathBuf::new()];
    while let Some(relative) = stack.pop() {
        let dir = from.join(&relative);
        std::fs::create_dir_all(into.join(&relative))?;
        let mut entries: Vec<_> = std::fs::read_dir(&dir)
            .with_context(|| format!("reading {}", dir.display()))?
            .collect::<std::io::Result<_>>()?;
        entries.sort_by_key(|e| e.file_name());
        for entry in entries {
            let name = entry.file_name();
            let shown = relative.join(&name);
            let kind = entry.file_type()?;
            if kind.is_symlink() {
                bail!(
                    "refused: `{}` is a symbolic link (hand in files, not links)",
                    shown.display()
                );
            }
            if kind.is_dir() {
                let skipped = name.to_string_lossy().starts_with('.') || name == "target";
                if !skipped {
                    budget.take(&shown.to_string_lossy(), 0)?;
                    stack.push(shown);
                }
            } else if kind.is_file() {
                let size = entry.metadata()?.len();
                budget.take(&shown.to_string_lossy(), size)?;
                copy_regular(&entry.path(), &into.join(&shown), size)?;
            } else {
                bail!("refused: `{}` is not a regular file", shown.display());
            }
        }
    }
    Ok(())
}

/// Copies one regular file without following a link at either end, and no more than `size` bytes
/// (a file that grows while it is copied does not fill the disk).
fn copy_regular(from: &Path, to: &Path, size: u64) -> Result<()> {
    let file = std::fs::File::open(from).with_context(|| format!("reading {}", from.display()))?;
    if !file.metadata()?.is_file() {
        bail!("refused: `{}` is not a regular file", from.display());
    }
    let mut out = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(to)
        .with_context(|| format!("writing {}", to.display()))?;
    std::io::copy(&mut file.take(size), &mut out)
        .with_context(|| format!("copying {}", from.display()))?;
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

/// Whether `manifest` is the manifest of the package `lab` (a regular file of a manifest's
/// size: the grader reads nothing else while it looks).
fn names_package(manifest: &Path, lab: &str) -> bool {
    let Ok(meta) = std::fs::symlink_metadata(manifest) else {
        return false;
    };
    if !meta.is_file() || meta.len() > MANIFEST_MAX {
        return false;
    }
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

/// Every regular file below `dir`, as `/`-separated paths relative to it, sorted.
pub fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let Ok(kind) = entry.file_type() else {
                continue;
            };
            if kind.is_dir() {
                stack.push(entry.path());
            } else if kind.is_file() {
                out.push(relative(dir, &entry.path()));
            }
        }
    }
    out.sort();
    out
}

/// What laying a hand-in out noticed, and where its course tests mark their ends.
#[derive(Debug, Default)]
pub struct Installed {
    /// The course's source files (with a task) the hand-in does not have.
    pub missing: Vec<String>,
    /// Source files whose own test module was replaced by the course's.
    pub tests_replaced: Vec<String>,
    /// Files without a task that the hand-in changed: the course's copy was compiled.
    pub course_files_kept: Vec<String>,
    /// Whether the hand-in brought its own shaders.
    pub own_shaders: bool,
    /// The hand-in's own Rust sources (`src/...`) as it wrote them, for the scan.
    pub sources: Vec<(String, String)>,
    /// Per source file with the course's tests appended (`src/line.rs`): the tests' marks, and the
    /// line where the course's part begins.
    pub marks: BTreeMap<String, (u32, BTreeMap<String, Vec<Marks>>)>,
}

/// The parts of the course a hand-in is laid over.
pub struct Course<'a> {
    /// The lab's name.
    pub lab: &'a str,
    /// The solution's lab crate (which files have tasks, and their test modules).
    pub solution: &'a Path,
    /// The grading workspace's lab crate, its tests instrumented.
    pub krate: &'a Path,
    /// The grading workspace's `shaders/<lab>/`, when it has one.
    pub shaders: Option<&'a Path>,
}

/// Lays the hand-in `found` out in `into` as the grader compiles it: `into/crate/` (the course's
/// crate with the hand-in's `src/`, each source file with a task keeping the course's test module
/// and each file without one the course's) and `into/shaders/` (the course's with the hand-in's
/// laid over them).
pub fn install(found: &Found, course: &Course, into: &Path) -> Result<Installed> {
    let krate = into.join("crate");
    crate::files::copy_dir(course.krate, &krate)?;
    let src = krate.join("src");
    std::fs::remove_dir_all(&src).with_context(|| format!("clearing {}", src.display()))?;
    std::fs::create_dir_all(&src)?;

    let mut installed = Installed::default();
    let theirs: Vec<String> = files(&found.krate.join("src"));
    let course_files: Vec<String> = files(&course.krate.join("src"));
    for file in &course_files {
        let solution = std::fs::read_to_string(course.solution.join("src").join(file))
            .with_context(|| format!("reading the solution's src/{file}"))?;
        let has_task = file.ends_with(".rs")
            && crate::starter::has_regions(&format!("src/{file}"), &solution)?;
        let target = src.join(file);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)?;
        }
        if !has_task {
            std::fs::copy(course.krate.join("src").join(file), &target)?;
            let course_text = std::fs::read(course.solution.join("src").join(file))?;
            let student = found.krate.join("src").join(file);
            if theirs.contains(file)
                && std::fs::read(&student).ok().as_deref() != Some(&course_text[..])
            {
                installed.course_files_kept.push(format!("src/{file}"));
            }
            continue;
        }
        if !theirs.contains(file) {
            installed.missing.push(format!("src/{file}"));
            continue;
        }
        let bytes = std::fs::read(found.krate.join("src").join(file))?;
        let student = String::from_utf8_lossy(&bytes).into_owned();
        let shown = format!("src/{file}");
        match combine(
            &format!("crates/{}/src/{file}", course.lab),
            &student,
            &solution,
        )? {
            Some(combined) => {
                if combined.replaced_own_tests {
                    installed.tests_replaced.push(shown.clone());
                }
                installed
                    .marks
                    .insert(shown.clone(), (combined.course_from_line, combined.marks));
                std::fs::write(&target, combined.text)?;
                installed.sources.push((shown, combined.own));
            }
            None => {
                std::fs::write(&target, &bytes)?;
                installed.sources.push((shown, student));
            }
        }
    }
    // The hand-in's own files (modules of its own, data): as they are.
    for file in theirs.iter().filter(|f| !course_files.contains(f)) {
        let target = src.join(file);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)?;
        }
        let bytes = std::fs::read(found.krate.join("src").join(file))?;
        if file.ends_with(".rs") {
            installed.sources.push((
                format!("src/{file}"),
                String::from_utf8_lossy(&bytes).into_owned(),
            ));
        }
        std::fs::write(&target, bytes)?;
    }

    let shaders = into.join("shaders");
    std::fs::create_dir_all(&shaders)?;
    if let Some(course_shaders) = course.shaders {
        crate::files::copy_dir(course_shaders, &shaders)?;
    }
    if let Some(own) = &found.shaders {
        crate::files::copy_dir(own, &shaders)?;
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
    fn an_entry_of_one_name_twice_refuses_the_zip() {
        let dir = tempfile::tempdir().expect("temp dir");
        let archive = dir.path().join("twice.zip");
        // Writers refuse a second entry of one name; a zip's names are not checksummed.
        zip_of(
            &archive,
            &[("h/src/lib.rs", "one"), ("h/src/lib.rX", "two")],
        );
        let mut bytes = std::fs::read(&archive).unwrap();
        let hits: Vec<usize> = bytes
            .windows(6)
            .enumerate()
            .filter(|(_, w)| *w == b"lib.rX")
            .map(|(i, _)| i)
            .collect();
        assert_eq!(hits.len(), 2, "the local header and the central directory");
        for i in hits {
            bytes[i + 5] = b's';
        }
        std::fs::write(&archive, bytes).unwrap();
        let into = dir.path().join("into");
        let err = unzip(&archive, &into).expect_err("twice").to_string();
        assert!(err.contains("twice"), "{err}");
        assert!(!into.exists());
    }

    #[test]
    fn an_entry_twice_or_in_two_cases_refuses_the_zip() {
        let dir = tempfile::tempdir().expect("temp dir");
        for (a, b) in [
            ("h/src/Lib.rs", "h/src/lib.rs"),
            // Precomposed and decomposed č.
            ("h/src/\u{10d}.rs", "h/src/c\u{30c}.rs"),
        ] {
            let archive = dir.path().join("twice.zip");
            zip_of(&archive, &[(a, "first"), (b, "second")]);
            let into = dir.path().join("into");
            let err = unzip(&archive, &into).expect_err(b).to_string();
            assert!(err.contains("twice"), "{a} {b}: {err}");
            assert!(!into.exists());
        }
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

    #[cfg(unix)]
    #[test]
    fn a_folder_is_copied_without_links_build_outputs_or_hidden_folders() {
        let dir = tempfile::tempdir().expect("temp dir");
        let hand_in = dir.path().join("Ana");
        std::fs::create_dir_all(hand_in.join("src")).unwrap();
        std::fs::create_dir_all(hand_in.join("target/debug")).unwrap();
        std::fs::create_dir_all(hand_in.join(".git")).unwrap();
        std::fs::write(hand_in.join("src/lib.rs"), "pub fn f() {}\n").unwrap();
        std::fs::write(hand_in.join("target/debug/big"), "x").unwrap();
        std::fs::write(hand_in.join(".git/HEAD"), "x").unwrap();
        let copy = dir.path().join("copy");
        copy_folder(&hand_in, &copy).expect("copies");
        assert_eq!(files(&copy), ["src/lib.rs"]);

        // A link to a classmate's folder (or anything of the teacher's) refuses the hand-in.
        let classmate = dir.path().join("Marko/src");
        std::fs::create_dir_all(&classmate).unwrap();
        std::fs::write(classmate.join("lib.rs"), "pub fn solved() {}\n").unwrap();
        std::fs::remove_dir_all(hand_in.join("src")).unwrap();
        std::os::unix::fs::symlink(&classmate, hand_in.join("src")).unwrap();
        let err = copy_folder(&hand_in, &dir.path().join("copy2"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("symbolic link"), "{err}");
    }
}
