//! The input-script grammar of `--input` (README.md, "One command line for every program"):
//! commands separated by `;` or newlines, applied in order before the frames that follow them.

use std::path::PathBuf;

use crate::input::{Input, Key, MouseButton};

/// One step of a script.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Deliver an event to the exercise.
    Event(Input),
    /// Render this many frames.
    Frames(u32),
    /// Resize the drawable to this many pixels.
    Resize(u32, u32),
    /// Write a PNG of the current frame.
    Screenshot(PathBuf),
}

/// A script that does not parse: names the command and its position (1-based).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("input script, command {index} `{command}`: {problem}")]
pub struct ScriptError {
    /// 1-based position of the command in the script.
    pub index: usize,
    /// The command as written.
    pub command: String,
    /// What is wrong with it.
    pub problem: String,
}

/// Parses a whole script into steps. A `click` becomes a press and a release at the same place
/// (after a cursor move there, as a real mouse would report); `key` a press and a release.
pub fn parse_script(text: &str) -> Result<Vec<Step>, ScriptError> {
    let mut steps = Vec::new();
    let commands = text
        .split([';', '\n'])
        .map(str::trim)
        .filter(|c| !c.is_empty() && !c.starts_with('#'));
    for (i, command) in commands.enumerate() {
        let err = |problem: &str| ScriptError {
            index: i + 1,
            command: command.to_string(),
            problem: problem.to_string(),
        };
        let words: Vec<&str> = command.split_whitespace().collect();
        let args = &words[1..];
        let num = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
        let two = |what: &str| -> Result<(f64, f64), ScriptError> {
            match args {
                [a, b] => match (num(a), num(b)) {
                    (Some(a), Some(b)) => Ok((a, b)),
                    _ => Err(err(&format!("expects two numbers ({what})"))),
                },
                _ => Err(err(&format!("expects two numbers ({what})"))),
            }
        };
        let key = || -> Result<Key, ScriptError> {
            match args {
                [k] => Key::parse(k).ok_or_else(|| err(&format!("unknown key `{k}`"))),
                _ => Err(err("expects one key name")),
            }
        };
        match words[0].to_ascii_lowercase().as_str() {
            c @ ("click" | "rclick" | "mclick") => {
                let (x, y) = two("X Y")?;
                if x < 0.0 || y < 0.0 {
                    return Err(err("coordinates must not be negative"));
                }
                let button = match c {
                    "click" => MouseButton::Left,
                    "rclick" => MouseButton::Right,
                    _ => MouseButton::Middle,
                };
                steps.push(Step::Event(Input::CursorMoved { x, y }));
                steps.push(Step::Event(Input::MousePress { button, x, y }));
                steps.push(Step::Event(Input::MouseRelease { button, x, y }));
            }
            "move" => {
                let (x, y) = two("X Y")?;
                steps.push(Step::Event(Input::CursorMoved { x, y }));
            }
            "mouse" => {
                let (dx, dy) = two("DX DY")?;
                steps.push(Step::Event(Input::MouseMotion { dx, dy }));
            }
            "scroll" => match args {
                [d] => match num(d) {
                    // Finite as an f64 is not enough: 1e39 becomes an infinite f32, and an
                    // infinite scroll turns a zooming camera into NaN.
                    Some(dy) if (dy as f32).is_finite() => {
                        steps.push(Step::Event(Input::Scroll { dy: dy as f32 }))
                    }
                    _ => return Err(err("expects a number")),
                },
                _ => return Err(err("expects a number")),
            },
            "key" => {
                let k = key()?;
                steps.push(Step::Event(Input::KeyPress(k)));
                steps.push(Step::Event(Input::KeyRelease(k)));
            }
            "down" => steps.push(Step::Event(Input::KeyPress(key()?))),
            "up" => steps.push(Step::Event(Input::KeyRelease(key()?))),
            "frames" => match args {
                [n] => match n.parse::<u32>() {
                    Ok(n) if n > 0 => steps.push(Step::Frames(n)),
                    _ => return Err(err("expects a positive whole number")),
                },
                _ => return Err(err("expects a positive whole number")),
            },
            "resize" => match args {
                [w, h] => match (w.parse::<u32>(), h.parse::<u32>()) {
                    (Ok(w), Ok(h)) if w > 0 && h > 0 && w <= 16384 && h <= 16384 => steps.push(Step::Resize(w, h)),
                    _ => return Err(err("expects a width and a height from 1 to 16384")),
                },
                _ => return Err(err("expects a width and a height from 1 to 16384")),
            },
            // The rest of the command is the path, so a folder with spaces works (Windows users
            // are often `C:\Users\Ivana Horvat-Šimić\`); only `;` and a line end end it.
            "screenshot" => match command[words[0].len()..].trim() {
                "" => return Err(err("expects one path")),
                p => steps.push(Step::Screenshot(PathBuf::from(p))),
            },
            other => return Err(err(&format!("unknown command `{other}` (known: click, rclick, mclick, move, mouse, scroll, key, down, up, frames, resize, screenshot)"))),
        }
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_command_of_the_grammar_parses() {
        let s = parse_script(
            "click 10 20; rclick 1 2\nmove 3 4; mouse -5 6.5; key a; down w; up w; key plus; key f1; key space;\
             frames 3; resize 640 480; screenshot out.png; scroll 1; mclick 0 0; key escape; key left; key 7",
        )
        .unwrap();
        use Input::*;
        use MouseButton::*;
        assert_eq!(s[0], Step::Event(CursorMoved { x: 10.0, y: 20.0 }));
        assert_eq!(
            s[1],
            Step::Event(MousePress {
                button: Left,
                x: 10.0,
                y: 20.0
            })
        );
        assert_eq!(
            s[2],
            Step::Event(MouseRelease {
                button: Left,
                x: 10.0,
                y: 20.0
            })
        );
        assert_eq!(
            s[4],
            Step::Event(MousePress {
                button: Right,
                x: 1.0,
                y: 2.0
            })
        );
        assert_eq!(s[6], Step::Event(CursorMoved { x: 3.0, y: 4.0 }));
        assert_eq!(s[7], Step::Event(MouseMotion { dx: -5.0, dy: 6.5 }));
        assert_eq!(s[8], Step::Event(KeyPress(Key::Char('a'))));
        assert_eq!(s[9], Step::Event(KeyRelease(Key::Char('a'))));
        assert_eq!(s[10], Step::Event(KeyPress(Key::Char('w'))));
        assert_eq!(s[11], Step::Event(KeyRelease(Key::Char('w'))));
        assert_eq!(s[12], Step::Event(KeyPress(Key::Plus)));
        assert_eq!(s[14], Step::Event(KeyPress(Key::F(1))));
        assert_eq!(s[16], Step::Event(KeyPress(Key::Space)));
        assert_eq!(s[18], Step::Frames(3));
        assert_eq!(s[19], Step::Resize(640, 480));
        assert_eq!(s[20], Step::Screenshot(PathBuf::from("out.png")));
        assert_eq!(s[21], Step::Event(Scroll { dy: 1.0 }));
        assert_eq!(
            s[23],
            Step::Event(MousePress {
                button: Middle,
                x: 0.0,
                y: 0.0
            })
        );
        assert_eq!(s[25], Step::Event(KeyPress(Key::Escape)));
        assert_eq!(s[27], Step::Event(KeyPress(Key::Left)));
        assert_eq!(s[29], Step::Event(KeyPress(Key::Char('7'))));
    }

    #[test]
    fn screenshot_paths_keep_spaces_backslashes_and_non_ascii() {
        for path in [
            r"C:\Users\Ivana Horvat-Šimić\Desktop\out.png",
            r"\\server\share\lab 1\out.png",
            "/home/ivana/irg lab/out.png",
            "out.png",
        ] {
            let steps = parse_script(&format!("key a;  screenshot   {path} \r\nframes 2")).unwrap();
            assert_eq!(steps[2], Step::Screenshot(PathBuf::from(path)), "{path}");
            assert_eq!(steps[3], Step::Frames(2));
        }
    }

    #[test]
    fn empty_script_and_comments_are_fine() {
        assert_eq!(parse_script("").unwrap(), vec![]);
        assert_eq!(parse_script(" ; \n# a comment\n").unwrap(), vec![]);
    }

    #[test]
    fn malformed_commands_name_themselves_and_their_position() {
        let cases = [
            ("click 1 2; jump 3", 2, "unknown command `jump`"),
            ("click 1", 1, "expects two numbers"),
            ("key a; key nosuchkey", 2, "unknown key `nosuchkey`"),
            ("frames 0", 1, "positive whole number"),
            ("frames x", 1, "positive whole number"),
            ("resize 0 10", 1, "width and a height"),
            ("key f13", 1, "unknown key"),
            ("screenshot", 1, "one path"),
            ("move 1 NaN", 1, "two numbers"),
            ("click -1 3", 1, "negative"),
            ("key", 1, "one key name"),
            ("scroll 1e39", 1, "expects a number"),
        ];
        for (script, index, problem) in cases {
            let e = parse_script(script).unwrap_err();
            assert_eq!(e.index, index, "{script}");
            assert!(e.problem.contains(problem), "{script}: {}", e.problem);
            assert!(e.to_string().contains(&format!("command {index}")));
        }
    }

    use proptest::prelude::*;

    /// The commands of a script as `parse_script` numbers them, to hold its errors against.
    fn commands(text: &str) -> Vec<&str> {
        text.split([';', '\n'])
            .map(str::trim)
            .filter(|c| !c.is_empty() && !c.starts_with('#'))
            .collect()
    }

    /// Checks what any text may parse to: steps with finite numbers, or an error that points at
    /// one of its commands by a 1-based index and quotes it.
    fn holds_for(text: &str) -> Result<(), TestCaseError> {
        match parse_script(text) {
            Ok(steps) => {
                for step in &steps {
                    let ok = match step {
                        // `move` may leave the window (a drag past its edge does); a click may not.
                        Step::Event(Input::CursorMoved { x, y }) => x.is_finite() && y.is_finite(),
                        Step::Event(Input::MousePress { x, y, .. })
                        | Step::Event(Input::MouseRelease { x, y, .. }) => {
                            x.is_finite() && y.is_finite() && *x >= 0.0 && *y >= 0.0
                        }
                        Step::Event(Input::MouseMotion { dx, dy }) => {
                            dx.is_finite() && dy.is_finite()
                        }
                        Step::Event(Input::Scroll { dy }) => dy.is_finite(),
                        _ => true,
                    };
                    prop_assert!(ok, "{text:?} gave {step:?}");
                }
            }
            Err(e) => {
                let all = commands(text);
                prop_assert!(
                    (1..=all.len()).contains(&e.index),
                    "{text:?}: index {} of {} commands",
                    e.index,
                    all.len()
                );
                prop_assert_eq!(&e.command, all[e.index - 1], "{:?}", text);
                prop_assert!(!e.problem.is_empty());
                // The commands before the bad one are fine on their own, and their steps are
                // held to the same rules (else a bad command late in a script hides them).
                let before = all[..e.index - 1].join(";");
                prop_assert!(parse_script(&before).is_ok(), "{:?}", before);
                holds_for(&before)?;
            }
        }
        Ok(())
    }

    /// Pieces of the grammar and of what it must reject, to build scripts that get past the first
    /// word far more often than arbitrary text does.
    fn token() -> impl Strategy<Value = String> {
        let words = prop::sample::select(vec![
            "click",
            "rclick",
            "mclick",
            "move",
            "mouse",
            "scroll",
            "key",
            "down",
            "up",
            "frames",
            "resize",
            "screenshot",
            "CLICK",
            "Key",
            "#",
            "a",
            "f1",
            "f13",
            "f0",
            "plus",
            "space",
            "shift",
            "esc",
            "ab",
            "NaN",
            "inf",
            "-inf",
            "1e39",
            "1e400",
            "-0",
            "0",
            "-1",
            "4294967296",
            "16384",
            "16385",
            "0x10",
            "1.5",
            ".",
            "",
            "\u{0}",
            "ß",
            "日本",
        ])
        .prop_map(str::to_string);
        let separators = prop::sample::select(vec![";", "\n", " ", "\t", "\r\n", ";;", " ; "])
            .prop_map(str::to_string);
        prop_oneof![
            4 => words,
            3 => separators,
            2 => any::<f64>().prop_map(|v| v.to_string()),
            2 => any::<i64>().prop_map(|v| v.to_string()),
            1 => ".{0,4}",
        ]
    }

    /// An argument of a command: mostly numbers, with magnitudes around the limits of f32 and
    /// u32 (where a value that parses can still overflow), or any other piece.
    fn argument() -> impl Strategy<Value = String> {
        prop_oneof![
            2 => (-1i32..2, 0u32..400).prop_map(|(sign, e)| format!("{}1e{e}", if sign < 0 { "-" } else { "" })),
            1 => any::<u64>().prop_map(|v| v.to_string()),
            1 => token(),
        ]
    }

    /// A valid command and how many steps it becomes.
    fn valid_command() -> impl Strategy<Value = (String, usize)> {
        let coordinate = 0.0..1e6f64;
        let delta = -1e6..1e6f64;
        let key = prop::sample::select(vec![
            "a",
            "Z",
            "7",
            "space",
            "plus",
            "minus",
            "enter",
            "return",
            "escape",
            "esc",
            "tab",
            "backspace",
            "shift",
            "left",
            "right",
            "up",
            "down",
            "f1",
            "F12",
            "+",
            "-",
        ]);
        prop_oneof![
            (
                prop::sample::select(vec!["click", "rclick", "mclick", "Click"]),
                coordinate.clone(),
                coordinate.clone()
            )
                .prop_map(|(c, x, y)| (format!("{c} {x} {y}"), 3)),
            (coordinate.clone(), coordinate).prop_map(|(x, y)| (format!("move {x} {y}"), 1)),
            (delta.clone(), delta.clone()).prop_map(|(x, y)| (format!("mouse {x}  {y}"), 1)),
            (-1e3..1e3f64).prop_map(|d| (format!("scroll {d}"), 1)),
            key.clone().prop_map(|k| (format!("key {k}"), 2)),
            (prop::sample::select(vec!["down", "up", "DOWN"]), key)
                .prop_map(|(c, k)| (format!("{c}\t{k}"), 1)),
            (1..=u32::MAX).prop_map(|n| (format!("frames {n}"), 1)),
            (1..=16384u32, 1..=16384u32).prop_map(|(w, h)| (format!("resize {w} {h}"), 1)),
            "[a-z0-9_./\\\\]{1,12}".prop_map(|p| (format!("screenshot {p}"), 1)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        #[test]
        fn any_text_gives_steps_or_an_error_naming_one_of_its_commands(text in any::<String>()) {
            holds_for(&text)?;
        }

        #[test]
        fn grammar_pieces_give_steps_or_an_error_naming_one_of_their_commands(
            tokens in prop::collection::vec(token(), 0..24),
            glue in prop::sample::select(vec!["", " "]),
        ) {
            holds_for(&tokens.join(glue))?;
        }

        #[test]
        fn commands_with_odd_arguments_give_steps_or_an_error_naming_one_of_them(
            commands in prop::collection::vec(
                (
                    prop::sample::select(vec![
                        "click", "rclick", "mclick", "move", "mouse", "scroll", "key", "down",
                        "up", "frames", "resize", "screenshot", "#", "jump",
                    ]),
                    prop::collection::vec(argument(), 0..3),
                ),
                0..12,
            ),
            separator in prop::sample::select(vec![";", "\n", " ; ", "\r\n"]),
        ) {
            let text: Vec<String> =
                commands.iter().map(|(word, args)| format!("{word} {}", args.join(" "))).collect();
            holds_for(&text.join(separator))?;
        }

        #[test]
        fn valid_commands_always_parse_into_their_steps(
            commands in prop::collection::vec(
                (valid_command(), prop::sample::select(vec![";", "\n", " ; ", "\n# note\n", ";\n;", "\r\n"])),
                0..20,
            ),
        ) {
            let text: String = commands.iter().map(|((c, _), sep)| format!("{c}{sep}")).collect();
            let expected: usize = commands.iter().map(|((_, n), _)| n).sum();
            match parse_script(&text) {
                Ok(steps) => prop_assert_eq!(steps.len(), expected, "{:?}", text),
                Err(e) => prop_assert!(false, "{:?}: {}", text, e),
            }
        }
    }

    #[test]
    fn key_names() {
        assert_eq!(Key::parse("A"), Some(Key::Char('a')));
        assert_eq!(Key::parse("f12"), Some(Key::F(12)));
        assert_eq!(Key::parse("f0"), None);
        assert_eq!(Key::parse("ab"), None);
        assert_eq!(Key::parse("minus"), Some(Key::Minus));
        assert_eq!(Key::parse("down"), Some(Key::Down));
    }
}
