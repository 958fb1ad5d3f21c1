//! `cargo xtask doctor`: tells a student what their machine offers and what to install.

use std::path::Path;
use std::process::Command;

use anyhow::Result;

/// A shared library the project needs at run or build time, and the packages that provide it.
struct Requirement {
    what: &'static str,
    /// File names to look for in the usual library folders.
    files: &'static [&'static str],
    debian: &'static str,
    fedora: &'static str,
    arch: &'static str,
}

const REQUIREMENTS: &[Requirement] = &[
    Requirement {
        what: "EGL (headless runs and tests)",
        files: &["libEGL.so.1"],
        debian: "libegl1 libegl-mesa0",
        fedora: "mesa-libEGL",
        arch: "libglvnd mesa",
    },
    Requirement {
        what: "OpenGL driver (Mesa llvmpipe works without a GPU)",
        files: &["libGL.so.1", "dri/swrast_dri.so"],
        debian: "libgl1 libgl1-mesa-dri",
        fedora: "mesa-libGL mesa-dri-drivers",
        arch: "mesa",
    },
    Requirement {
        what: "assimp (model import, russimp links it)",
        files: &["libassimp.so"],
        debian: "libassimp-dev",
        fedora: "assimp-devel",
        arch: "assimp",
    },
    Requirement {
        what: "libclang (russimp's bindgen at build time)",
        files: &[
            "libclang.so",
            "libclang-14.so.1",
            "libclang-15.so.1",
            "libclang-16.so.1",
        ],
        debian: "libclang-dev",
        fedora: "clang-devel",
        arch: "clang",
    },
];

const LIB_DIRS: &[&str] = &[
    "/usr/lib/x86_64-linux-gnu",
    "/usr/lib/aarch64-linux-gnu",
    "/usr/lib64",
    "/usr/lib",
    "/usr/local/lib",
];

fn found(files: &[&str]) -> bool {
    let in_dirs = |f: &str| LIB_DIRS.iter().any(|d| Path::new(d).join(f).exists());
    let in_llvm = |f: &str| {
        std::fs::read_dir("/usr/lib")
            .into_iter()
            .flatten()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().starts_with("llvm-"))
            .any(|e| e.path().join("lib").join(f).exists())
    };
    files.iter().any(|f| in_dirs(f) || in_llvm(f))
}

pub fn run(root: &Path) -> Result<()> {
    println!("== OpenGL, headless (EGL) ==");
    match irg_core::app::describe_headless() {
        Ok(info) => {
            println!(
                "  version   {}\n  renderer  {}\n  GLSL      {}",
                info.version, info.renderer, info.glsl
            );
            println!(
                "  3.3 core: {}",
                if info.meets_requirement() {
                    "yes"
                } else {
                    "NO"
                }
            );
        }
        Err(e) => println!("  not available: {e}"),
    }
    println!("== OpenGL, in a window ==");
    let display =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    if !display && !cfg!(any(target_os = "windows", target_os = "macos")) {
        println!("  no display (DISPLAY / WAYLAND_DISPLAY unset): windowed runs need one, or `xvfb-run -a`");
    } else {
        window_check(root);
    }
    if cfg!(target_os = "linux") {
        println!("== System libraries ==");
        let mut missing = Vec::new();
        for r in REQUIREMENTS {
            let ok = found(r.files);
            println!("  [{}] {}", if ok { "ok" } else { "missing" }, r.what);
            if !ok {
                missing.push(r);
            }
        }
        if !missing.is_empty() {
            let list = |f: fn(&Requirement) -> &'static str| {
                missing.iter().map(|r| f(r)).collect::<Vec<_>>().join(" ")
            };
            println!("Install what is missing:");
            println!(
                "  Debian/Ubuntu: sudo apt-get install {}",
                list(|r| r.debian)
            );
            println!("  Fedora:        sudo dnf install {}", list(|r| r.fedora));
            println!("  Arch:          sudo pacman -S {}", list(|r| r.arch));
        }
    }
    println!("== Other systems ==");
    println!("  macOS:   brew install assimp (or build with russimp's `prebuilt` feature, the default there); OpenGL 3.3 core comes with the OS");
    println!("  Windows: russimp's `prebuilt` feature downloads assimp; install the GPU vendor's driver for OpenGL 3.3");
    Ok(())
}

/// Opens the smallest exercise in a window for one frame and reports what the runtime logged.
fn window_check(root: &Path) {
    let exe = root
        .join("target/debug")
        .join(format!("primjer-opengl{}", std::env::consts::EXE_SUFFIX));
    if !exe.exists() {
        println!("  build it first: cargo build -p primjer-opengl");
        return;
    }
    let output = Command::new(&exe)
        .args(["--frames", "1"])
        .env("RUST_LOG", "irg_core=info")
        .output();
    match output {
        Ok(out) => {
            let text = String::from_utf8_lossy(&out.stderr);
            match text.lines().find(|l| l.contains("OpenGL ")) {
                Some(line) if out.status.success() => println!("  {}", line.trim()),
                _ => println!("  failed ({}):\n{text}", out.status),
            }
        }
        Err(e) => println!("  cannot start {}: {e}", exe.display()),
    }
}
