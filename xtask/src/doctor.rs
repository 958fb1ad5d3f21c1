//! `cargo xtask doctor`: tells a student what their machine offers and what to install.

use std::path::Path;
use std::process::Command;

use anyhow::Result;

/// How doctor recognises that a requirement is installed.
enum Probe {
    /// Any of these files in the usual library folders (the unversioned `.so` is what a -dev
    /// package adds, and what the linker needs).
    Lib(&'static [&'static str]),
    /// A program on `PATH`.
    Program(&'static str),
    /// A header in the system include folder.
    Header(&'static str),
}

/// Something the project needs at build or run time, and the packages that provide it. The
/// package lists are the README's prerequisites lines, word for word (a test holds them equal).
struct Requirement {
    what: &'static str,
    /// All must pass.
    probes: &'static [Probe],
    debian: &'static str,
    fedora: &'static str,
    arch: &'static str,
}

const REQUIREMENTS: &[Requirement] = &[
    Requirement {
        what: "C and C++ toolchain (rustc links with `cc`; russimp links libstdc++)",
        probes: &[Probe::Program("cc"), Probe::Program("c++")],
        debian: "build-essential",
        fedora: "gcc gcc-c++",
        arch: "base-devel",
    },
    Requirement {
        what: "pkg-config (openssl-sys finds OpenSSL with it)",
        probes: &[Probe::Program("pkg-config")],
        debian: "pkg-config",
        fedora: "pkgconf-pkg-config",
        arch: "pkgconf",
    },
    Requirement {
        what: "OpenSSL headers (reqwest in russimp-sys's build script)",
        probes: &[Probe::Header("openssl/ssl.h")],
        debian: "libssl-dev",
        fedora: "openssl-devel",
        arch: "openssl",
    },
    Requirement {
        what: "zlib (russimp-sys links -lz)",
        probes: &[Probe::Lib(&["libz.so"])],
        debian: "zlib1g-dev",
        fedora: "zlib-devel",
        arch: "zlib",
    },
    Requirement {
        what: "assimp (model import, russimp links it)",
        probes: &[Probe::Lib(&["libassimp.so"])],
        debian: "libassimp-dev",
        fedora: "assimp-devel",
        arch: "assimp",
    },
    Requirement {
        what: "libclang (russimp's bindgen at build time)",
        probes: &[Probe::Lib(&[
            "libclang.so",
            "libclang-14.so.1",
            "libclang-15.so.1",
            "libclang-16.so.1",
            "libclang-17.so.1",
            "libclang-18.so.1",
            "libclang-19.so.1",
        ])],
        debian: "libclang-dev",
        fedora: "clang-devel",
        arch: "clang",
    },
    Requirement {
        what: "EGL with Mesa's driver (headless runs and tests)",
        probes: &[
            Probe::Lib(&["libEGL.so.1"]),
            Probe::Lib(&["libEGL_mesa.so.0"]),
        ],
        debian: "libegl1 libegl-mesa0",
        fedora: "mesa-libEGL",
        arch: "libglvnd",
    },
    Requirement {
        what: "OpenGL and Mesa's drivers (llvmpipe works without a GPU)",
        probes: &[
            Probe::Lib(&["libGL.so.1"]),
            Probe::Lib(&["dri/swrast_dri.so"]),
        ],
        debian: "libgl1 libgl1-mesa-dri",
        fedora: "mesa-libGL mesa-dri-drivers",
        arch: "mesa",
    },
];

const LIB_DIRS: &[&str] = &[
    "/usr/lib/x86_64-linux-gnu",
    "/usr/lib/aarch64-linux-gnu",
    "/usr/lib64",
    "/usr/lib",
    "/usr/local/lib",
];

fn lib_found(files: &[&str]) -> bool {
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

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|path| std::env::split_paths(&path).any(|d| d.join(program).is_file()))
}

impl Probe {
    fn passes(&self) -> bool {
        match self {
            Probe::Lib(files) => lib_found(files),
            Probe::Program(name) => on_path(name),
            Probe::Header(name) => ["/usr/include", "/usr/local/include"]
                .iter()
                .any(|d| Path::new(d).join(name).is_file()),
        }
    }
}

/// The distribution family from `/etc/os-release` (`ID` and `ID_LIKE`), if it is one we name.
fn distribution() -> Option<&'static str> {
    let text = std::fs::read_to_string("/etc/os-release").ok()?;
    let ids: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("ID=").or_else(|| l.strip_prefix("ID_LIKE=")))
        .flat_map(|v| v.trim_matches('"').split_whitespace())
        .collect();
    ["debian", "ubuntu", "fedora", "rhel", "arch"]
        .into_iter()
        .find(|d| ids.contains(d))
}

/// The install command of each distribution for `missing`, in the README's order.
fn install_lines(missing: &[&Requirement]) -> [(&'static str, String); 3] {
    let list = |f: fn(&Requirement) -> &'static str| {
        missing.iter().map(|r| f(r)).collect::<Vec<_>>().join(" ")
    };
    [
        (
            "Debian/Ubuntu",
            format!("sudo apt-get install {}", list(|r| r.debian)),
        ),
        ("Fedora", format!("sudo dnf install {}", list(|r| r.fedora))),
        ("Arch", format!("sudo pacman -S {}", list(|r| r.arch))),
    ]
}

/// Checks the system first (doctor itself builds without any of it, so it can say what is
/// missing), then builds the smallest program and reports the OpenGL it gets, headless and in a
/// window.
pub fn run(root: &Path) -> Result<()> {
    let mut missing = Vec::new();
    if cfg!(target_os = "linux") {
        println!("== System packages ==");
        for r in REQUIREMENTS {
            let ok = r.probes.iter().all(Probe::passes);
            println!("  [{}] {}", if ok { "ok" } else { "missing" }, r.what);
            if !ok {
                missing.push(r);
            }
        }
        if missing.is_empty() {
            println!("  everything the build needs is installed");
        } else {
            let family = match distribution() {
                Some("debian" | "ubuntu") => Some("Debian/Ubuntu"),
                Some("fedora" | "rhel") => Some("Fedora"),
                Some("arch") => Some("Arch"),
                _ => None,
            };
            println!("Install what is missing:");
            for (name, line) in install_lines(&missing) {
                if family.is_none_or(|f| f == name) {
                    println!("  {line}");
                }
            }
            println!("then run `cargo xtask doctor` again for the OpenGL checks.");
        }
    } else {
        println!("== Other systems ==");
        println!("  macOS:   OpenGL 3.3 core comes with the OS; russimp's `prebuilt` feature brings assimp");
        println!("  Windows: install the GPU vendor's driver for OpenGL 3.3; russimp's `prebuilt` feature brings assimp");
    }
    if !missing.is_empty() {
        return Ok(());
    }
    crate::grade::sandbox::doctor(); // teacher only
    println!("== Building primjer-opengl (the smallest program) ==");
    let built = crate::cargo::cargo(root)
        .args(["build", "-q", "-p", "primjer-opengl"])
        .status();
    if !built.is_ok_and(|s| s.success()) {
        println!("  the build failed (above): the OpenGL checks need it");
        return Ok(());
    }
    let exe = crate::cargo::target_dir(root)
        .join("debug")
        .join(format!("primjer-opengl{}", std::env::consts::EXE_SUFFIX));
    println!("== OpenGL, headless (tests and --headless) ==");
    let headless = ["--headless", "--frames", "1"];
    // irg-core's `HeadlessPath::DEFAULT`: macOS has CGL only (no EGL, and winit's event loop is
    // the main thread's alone, which tests never are).
    let paths: &[(&str, &str)] = if cfg!(target_os = "macos") {
        &[("CGL context", "cgl")]
    } else {
        &[("EGL device", "egl"), ("invisible window", "window")]
    };
    for &(path, value) in paths {
        print!("  {path} ({HEADLESS_ENV}={value}): ");
        match gl_probe(&exe, &headless, Some(value)) {
            Ok(line) => println!("{line}"),
            Err(why) => println!("not available:\n{}", indented(&why)),
        }
    }
    let set = std::env::var(HEADLESS_ENV).ok().filter(|v| !v.is_empty());
    let how = match &set {
        Some(value) => format!("{HEADLESS_ENV}={value} is set"),
        None if cfg!(target_os = "macos") => format!("{HEADLESS_ENV} unset: a CGL context"),
        None => format!("{HEADLESS_ENV} unset: the EGL device, else an invisible window"),
    };
    match gl_probe(&exe, &headless, None) {
        Ok(line) => println!(
            "  tests and --headless use here: the {} ({how})",
            headless_path(&line).unwrap_or("unnamed path")
        ),
        Err(_) => println!(
            "  tests and --headless have no OpenGL here ({how}): GL tests fail, `IRG_SKIP_GL=1` skips them"
        ),
    }
    println!("== OpenGL, in a window ==");
    let display =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    if !display && !cfg!(any(target_os = "windows", target_os = "macos")) {
        println!("  no display (DISPLAY / WAYLAND_DISPLAY unset): windowed runs need one, or `xvfb-run -a`");
    } else {
        match gl_probe(&exe, &["--frames", "1"], None) {
            Ok(line) => println!("  {line}"),
            Err(why) => println!("  not available:\n{}", indented(&why)),
        }
    }
    Ok(())
}

/// The runtime's variable that forces a headless path (irg-core's `HEADLESS_ENV`; doctor builds
/// without irg-core).
const HEADLESS_ENV: &str = "IRG_HEADLESS";

/// Runs the smallest exercise for one frame, with `IRG_HEADLESS` set to `headless` when given,
/// and returns the OpenGL line the runtime logged (`... (3.3 core: yes)`), or the program's own
/// reason why there is none.
fn gl_probe(exe: &Path, args: &[&str], headless: Option<&str>) -> Result<String, String> {
    let mut command = Command::new(exe);
    command.args(args).env("RUST_LOG", "irg_core=info");
    if let Some(value) = headless {
        command.env(HEADLESS_ENV, value);
    }
    let out = command
        .output()
        .map_err(|e| format!("cannot start {}: {e}", exe.display()))?;
    let text = String::from_utf8_lossy(&out.stderr);
    match text.lines().find(|l| l.contains("OpenGL ")) {
        Some(line) if out.status.success() => {
            let at = line.find("OpenGL ").unwrap_or(0);
            Ok(format!("{} (3.3 core: yes)", line[at..].trim()))
        }
        _ => Err(format!("{} ({})", text.trim_end(), out.status)),
    }
}

/// The path a headless run's OpenGL line names: `... (headless: EGL device, EGL 1.5)` gives
/// `EGL device`.
fn headless_path(line: &str) -> Option<&str> {
    let rest = &line[line.find("(headless: ")? + "(headless: ".len()..];
    rest.split([',', ')']).next()
}

fn indented(text: &str) -> String {
    text.lines()
        .map(|l| format!("    {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_headless_path_is_read_from_the_runtime_line() {
        let line = "OpenGL 4.5 (Core Profile) Mesa 22.3.6 on llvmpipe (LLVM 15.0.6, 256 bits) \
                    (headless: invisible window, GLX 1.4) (3.3 core: yes)";
        assert_eq!(headless_path(line), Some("invisible window"));
        assert_eq!(
            headless_path("OpenGL 4.5 on llvmpipe (headless: EGL device)"),
            Some("EGL device")
        );
        assert_eq!(headless_path("OpenGL 4.5 on llvmpipe"), None);
    }

    /// The README's prerequisites lines are what doctor prints when everything is missing, so a
    /// package added to one and not the other fails here (and `.ci/run` installs the README's).
    #[test]
    fn readme_lines_are_the_doctor_lines() {
        let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
            .expect("README.md");
        let all: Vec<&Requirement> = REQUIREMENTS.iter().collect();
        for (name, line) in install_lines(&all) {
            let bullet = format!("- **{name}**: `{line}`");
            assert!(
                readme.lines().any(|l| l == bullet),
                "README.md lacks the line\n{bullet}"
            );
        }
    }
}
