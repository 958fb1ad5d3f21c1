//! The command line every binary shares (README.md, "One command line for every program").

use std::path::PathBuf;

use clap::Parser;

use super::script::{parse_script, Step};

/// `<bin> [MODEL_PATH] [--headless] [--size WxH] [--frames N] [--input SCRIPT | --input @FILE]
/// [--screenshot PATH]`
#[derive(Debug, Clone, Parser)]
#[command(disable_version_flag = true)]
pub struct Args {
    /// Model file for the 3D exercises (any format assimp reads); each exercise has a default.
    pub model: Option<PathBuf>,
    /// Render into an offscreen framebuffer (EGL, CGL or an invisible window); no window shown.
    #[arg(long)]
    pub headless: bool,
    /// Window size in logical pixels (headless: the picture's pixels), e.g. 900x600 (default: the exercise's own).
    #[arg(long, value_parser = parse_size, value_name = "WxH")]
    pub size: Option<(u32, u32)>,
    /// Frames to draw after the input script, then exit (default 1 headless or with --screenshot; otherwise a window runs until closed).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: Option<u32>,
    /// Input script (`click X Y; key a; frames 10; ...`) or @FILE to read it from a file.
    #[arg(long, value_name = "SCRIPT|@FILE")]
    pub input: Option<String>,
    /// Write a PNG of the last frame here, then exit.
    #[arg(long, value_name = "PATH")]
    pub screenshot: Option<PathBuf>,
}

/// The largest side `--size` accepts: what X11 can describe (16-bit sizes). Headless runs clamp
/// sizes beyond the driver's own limit (typically 16384 or 32768) to it, with a message.
const MAX_SIZE: u32 = 65535;

/// Parses `WxH` with both sides from 1 to 65535 (`MAX_SIZE`).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{s}` is not WxH (for example 900x600)"))?;
    let side = |v: &str| -> Result<u32, String> {
        match v.trim().parse::<u32>() {
            Ok(n) if (1..=MAX_SIZE).contains(&n) => Ok(n),
            _ => Err(format!(
                "`{s}`: each side must be a whole number from 1 to {MAX_SIZE}"
            )),
        }
    };
    Ok((side(w)?, side(h)?))
}

impl Args {
    /// The input script's steps, reading `@FILE` when given.
    pub fn script(&self) -> Result<Vec<Step>, String> {
        let Some(input) = &self.input else {
            return Ok(Vec::new());
        };
        let text = match input.strip_prefix('@') {
            Some(file) => std::fs::read_to_string(file)
                .map_err(|e| format!("cannot read input script `{file}`: {e}"))?,
            None => input.clone(),
        };
        parse_script(&text).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes() {
        assert_eq!(parse_size("900x600"), Ok((900, 600)));
        assert_eq!(parse_size("1X2"), Ok((1, 2)));
        assert_eq!(parse_size("1x1"), Ok((1, 1)));
        // Beyond a driver's limit is the runner's to clamp; beyond any window system's is not.
        assert_eq!(parse_size("20000x5"), Ok((20000, 5)));
        assert!(parse_size("900").is_err());
        assert!(parse_size("0x5").is_err());
        assert!(parse_size("0x0").is_err());
        assert!(parse_size("axb").is_err());
        assert!(parse_size("65536x5").is_err());
        assert!(parse_size("-1x5").is_err());
    }

    #[test]
    fn full_command_line() {
        let a = Args::try_parse_from([
            "x",
            "m.obj",
            "--headless",
            "--size",
            "320x200",
            "--frames",
            "3",
            "--input",
            "key a",
            "--screenshot",
            "o.png",
        ])
        .unwrap();
        assert_eq!(a.model, Some(PathBuf::from("m.obj")));
        assert!(a.headless);
        assert_eq!(a.size, Some((320, 200)));
        assert_eq!(a.frames, Some(3));
        assert_eq!(a.script().unwrap().len(), 2);
        assert_eq!(a.screenshot, Some(PathBuf::from("o.png")));
    }

    #[test]
    fn usage_errors() {
        assert!(Args::try_parse_from(["x", "--nope"]).is_err());
        assert!(Args::try_parse_from(["x", "--size", "12"]).is_err());
        assert!(Args::try_parse_from(["x", "--frames", "0"]).is_err());
        let a = Args::try_parse_from(["x", "--input", "jump"]).unwrap();
        assert!(a.script().unwrap_err().contains("command 1 `jump`"));
        let a = Args::try_parse_from(["x", "--input", "@/nonexistent/script.txt"]).unwrap();
        assert!(a.script().unwrap_err().contains("/nonexistent/script.txt"));
    }
}
