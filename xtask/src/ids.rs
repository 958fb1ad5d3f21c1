//! Student ids as folders, as the grader stores them and `cargo xtask handin` checks them. An id
//! is the name of a hand-in's file or folder, chosen by whoever made it: it may hold a
//! spreadsheet formula, markup, terminal escape codes, or differ from another only in case or in
//! how an accent is encoded (one folder on Windows and macOS).

use unicode_normalization::UnicodeNormalization as _;

/// The longest folder name the report makes from an id.
const FOLDER_MAX: usize = 80;

/// Names Windows keeps for devices, in any case and with any extension.
const WINDOWS_DEVICES: &[&str] = &[
    "con", "prn", "aux", "nul", "com1", "com2", "com3", "com4", "com5", "com6", "com7", "com8",
    "com9", "lpt1", "lpt2", "lpt3", "lpt4", "lpt5", "lpt6", "lpt7", "lpt8", "lpt9",
];

/// The folder name of `id`: its NFC form with every character that is not a letter, a digit, a
/// space, `-`, `_` or `.` replaced by `_`, no leading or trailing dot or space, no Windows device
/// name, at most [`FOLDER_MAX`] characters; never empty.
pub fn folder(id: &str) -> String {
    let cleaned: String = id
        .nfc()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, ' ' | '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .take(FOLDER_MAX)
        .collect();
    let trimmed = cleaned.trim_matches(|c| c == '.' || c == ' ');
    let mut name = if trimmed.is_empty() {
        "student".to_string()
    } else {
        trimmed.to_string()
    };
    let stem = name.split('.').next().unwrap_or("").to_lowercase();
    if WINDOWS_DEVICES.contains(&stem.as_str()) {
        name.insert(0, '_');
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_are_safe_names_of_their_own() {
        assert_eq!(folder("Ivana Horvat-Šimić"), "Ivana Horvat-Šimić");
        assert_eq!(folder("../../etc"), "_.._etc");
        assert_eq!(folder("=HYPERLINK(\"http://x\")"), "_HYPERLINK__http___x__");
        assert_eq!(folder("a/b\\c"), "a_b_c");
        assert_eq!(folder("..."), "student");
        assert_eq!(folder("CON"), "_CON");
        assert_eq!(folder("nul.txt"), "_nul.txt");
        assert_eq!(folder(&"x".repeat(500)).chars().count(), FOLDER_MAX);
        // Decomposed č becomes the precomposed one: the same folder on every system.
        assert_eq!(folder("c\u{30c}"), "\u{10d}");
    }
}
