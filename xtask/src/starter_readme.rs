//! The README of the student starter, written from the course table (`course::LABS`) and the
//! teacher's README: the set-up sections a student needs, every lab with the manual's points of
//! its extras, and the file and line of every TODO.

use crate::course::{points, LABS};

/// The section of the teacher's README that starts with the heading `heading`, up to the next
/// heading of the same level or the first of its subsections titled "For teachers...": those say
/// what only the teacher does (packing a lab), and the student's copy must not tell it.
fn section<'a>(readme: &'a str, heading: &str) -> Option<&'a str> {
    let start = readme.find(&format!("\n{heading}\n"))? + 1;
    let level = heading.split(' ').next().unwrap_or("##");
    let mut end = start + heading.len();
    for line in readme[end..].split_inclusive('\n') {
        let (hashes, title) = line.split_once(' ').unwrap_or(("", ""));
        let is_heading = !hashes.is_empty() && hashes.bytes().all(|b| b == b'#');
        if is_heading
            && (hashes == level
                || (hashes.len() > level.len() && title.starts_with("For teachers")))
        {
            break;
        }
        end += line.len();
    }
    Some(&readme[start..end])
}

/// The README of the student workspace. `todos(lab)` lists a stripped lab's TODO lines as
/// (`path:line`, task).
pub fn student_readme(
    teacher_readme: &str,
    stripped: &[&str],
    todos: impl Fn(&str) -> Vec<(String, String)>,
) -> String {
    let mut out = String::from(
        "# irglab-rs: your lab workspace\n\n\
         The lab template of the course *Interaktivna računalna grafika*, in Rust. Each lab is one \
         crate under `crates/`; you write the parts marked `// TODO(student):` (Rust in the lab's \
         crate, GLSL in `shaders/<lab>/`). Everything else (the window, the raster, shaders, \
         textures, model import, the scene classes) is the template in `crates/irg-core`.\n\n\
         ## Work on a lab: write, check, hand in\n\n\
         ```sh\n\
         cargo run -p vjezba1            # open the lab's window (F1 lists its controls)\n\
         cargo xtask check vjezba1       # each task: passed or not, its points, where to write it\n\
         cargo xtask handin vjezba1      # handin/<your name>-vjezba1.zip, what the teacher grades\n\
         ```\n\n\
         `cargo xtask check` runs the lab's acceptance tests (the checks your teacher runs) and \
         prints one line per task as the grader scores it: required tasks and the extras with the \
         manual's points (\"0.3 boda\"), the extras' total after the lab's cap, and for a task \
         that does not pass yet its first failing assertion and the file and line of its \
         `// TODO(student):`. In a lab's folder `cargo xtask check` alone checks that lab; \
         anywhere else it prints one line for every lab. `--task R1` checks one task, `--json` \
         and `--junit FILE` write the result for other tools. It exits with 0 when every required \
         task passes.\n\n\
         `cargo xtask handin LAB` zips exactly what the grader takes: the lab crate's `src/` and \
         `shaders/<lab>/` (your name from `git config user.name`, or `--name \"Ime Prezime\"`). \
         The grader compiles the course's own `Cargo.toml`, tests and every file without a \
         TODO, so write your code in the files the TODOs are in.\n\n\
         Until you write a part, the program still opens and draws what the template draws, and \
         the terminal says once what is not written yet (`not written yet: ...`). Replace the \
         lines between a `// TODO(student):` line and its `// END TODO` with your code (the \
         `irg_core::missing!` call included), and keep the function signatures: the tests call \
         them. `cargo test -p vjezba1` runs every test of the lab, with libtest's own output.\n\n",
    );
    if let Some(prerequisites) = section(teacher_readme, "## Prerequisites") {
        out.push_str(prerequisites.trim_end());
        out.push_str("\n\n");
    }
    out.push_str("## The labs\n\n");
    for lab in LABS {
        out.push_str(&format!(
            "### `{}`: {}\n\n{}\n\n",
            lab.name, lab.chapter, lab.asks
        ));
        let extras: Vec<(u32, &str)> = lab
            .tasks
            .iter()
            .filter_map(|t| Some((t.tenths?, t.what)))
            .collect();
        if !extras.is_empty() {
            let cap = lab
                .extras_max_tenths
                .map(|m| format!(" (together at most {} boda)", points(m)))
                .unwrap_or_default();
            out.push_str(&format!("Extra tasks{cap}:\n\n"));
            for (tenths, what) in extras {
                out.push_str(&format!("- ({} boda) {what}\n", points(tenths)));
            }
            out.push('\n');
        }
        if stripped.contains(&lab.name) {
            let todos = todos(lab.name);
            if todos.is_empty() {
                out.push_str("Nothing to write in this crate.\n\n");
            } else {
                out.push_str("Where to write:\n\n");
                for (place, task) in todos {
                    out.push_str(&format!("- `{place}`: {task}\n"));
                }
                out.push('\n');
            }
        } else {
            out.push_str("This lab comes solved: read it, run it, build on it.\n\n");
        }
        out.push_str(&format!(
            "Controls and details: [`crates/{0}/README.md`](crates/{0}/README.md).\n\n",
            lab.name
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readme_keeps_the_prerequisites_and_lists_todos() {
        let teacher = "# t\n\nintro\n\n## Prerequisites\n\n- Rust\n\n## Run and test\n\nx\n";
        let readme = student_readme(teacher, &["vjezba1"], |lab| {
            if lab == "vjezba1" {
                vec![(
                    "crates/vjezba1/src/line.rs:7".into(),
                    "Bresenham (1.2)".into(),
                )]
            } else {
                Vec::new()
            }
        });
        assert!(
            readme.contains("## Prerequisites\n\n- Rust\n\n## The labs"),
            "{readme}"
        );
        assert!(!readme.contains("## Run and test"));
        assert!(readme.contains("- `crates/vjezba1/src/line.rs:7`: Bresenham (1.2)"));
        assert!(readme.contains("- (0.5 boda) antialiased lines"));
        assert!(readme.contains("together at most 1.0 boda"));
    }

    #[test]
    fn a_section_stops_before_its_subsections_for_teachers() {
        let teacher = "# t\n\n## Prerequisites\n\n- Rust\n\n### Set-up on Windows\n\n1. rustup\n\n\
                       ### For teachers: packing a lab\n\ncargo xtask dist\n\n\
                       ### After the teacher's part\n\nz\n\n## Run and test\n\nx\n";
        assert_eq!(
            section(teacher, "## Prerequisites"),
            Some("## Prerequisites\n\n- Rust\n\n### Set-up on Windows\n\n1. rustup\n\n")
        );
        // Without a part for teachers: to the next heading of the level, or the end of the file.
        let plain = "## Prerequisites\n\n- Rust\n\n### Set-up\n\ny\n\n## Run\n\nx\n";
        assert_eq!(
            section(&format!("\n{plain}"), "## Run"),
            Some("## Run\n\nx\n")
        );
        assert_eq!(
            section(&format!("\n{plain}"), "## Prerequisites"),
            Some("## Prerequisites\n\n- Rust\n\n### Set-up\n\ny\n\n")
        );
        assert_eq!(section(plain, "## Missing"), None);
    }

    #[test]
    fn the_students_readme_has_the_set_up_but_not_the_teachers_packing() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md");
        let teacher = std::fs::read_to_string(&path).expect("README.md");
        let readme = student_readme(&teacher, &[], |_| Vec::new());
        for kept in [
            "## Prerequisites",
            "### Set-up on Windows",
            "### Set-up on macOS",
        ] {
            assert!(readme.contains(kept), "{kept} is missing:\n{readme}");
        }
        assert!(!readme.contains("For teachers"), "{readme}");
        assert!(!readme.contains("cargo xtask dist"), "{readme}");
    }
}
