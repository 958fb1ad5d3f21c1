//! `cargo xtask doctor`: tells a student what their machine offers and what to install.

use std::path::{Path, PathBuf};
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

/// The kinds of Mac the README's set-up tells apart, each with its own assimp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mac {
    /// An Intel Mac: russimp's `prebuilt` downloads assimp for `x86_64-apple-darwin`.
    Intel,
    /// Apple Silicon with the native arm64 toolchain: russimp-sys has no package for
    /// `aarch64-apple-darwin`, so the build links Homebrew's assimp from `/opt/homebrew/lib`.
    AppleSilicon,
    /// Apple Silicon with the x86_64 toolchain under Rosetta 2 (the README's fallback): the
    /// x86_64 package, as on an Intel Mac.
    Rosetta,
}

impl Mac {
    /// The kind that doctor itself runs as: it is built by the toolchain that builds the labs, so
    /// its architecture is theirs, and Rosetta says whether it is translated.
    fn current() -> Mac {
        let translated = Command::new("sysctl")
            .args(["-n", "sysctl.proc_translated"])
            .output()
            .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "1");
        Mac::of(cfg!(target_arch = "aarch64"), translated)
    }

    fn of(arm64_toolchain: bool, translated: bool) -> Mac {
        match (arm64_toolchain, translated) {
            (true, _) => Mac::AppleSilicon,
            (false, true) => Mac::Rosetta,
            (false, false) => Mac::Intel,
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Mac::Intel => "an Intel Mac (x86_64): assimp comes with russimp's `prebuilt` download",
            Mac::AppleSilicon => {
                "Apple Silicon, native arm64 toolchain: assimp comes from Homebrew (/opt/homebrew)"
            }
            Mac::Rosetta => {
                "Apple Silicon, x86_64 toolchain under Rosetta 2 (the fallback): assimp comes with \
                 russimp's `prebuilt` download"
            }
        }
    }
}

/// One requirement on a Mac or a Windows PC: whether it is met and the README's step for it.
#[derive(Debug)]
struct Need {
    what: &'static str,
    ok: bool,
    fix: &'static str,
}

/// What a Mac of `kind` needs; `exists` tells whether a file is there.
fn mac_needs(kind: Mac, exists: &dyn Fn(&Path) -> bool) -> Vec<Need> {
    // clang-sys's own places (bindgen loads libclang from them), and LIBCLANG_PATH's.
    let libclang = std::env::var_os("LIBCLANG_PATH")
        .is_some_and(|d| exists(&Path::new(&d).join("libclang.dylib")))
        || [
            "/Library/Developer/CommandLineTools/usr/lib/libclang.dylib",
            "/Applications/Xcode.app/Contents/Developer/Toolchains/XcodeDefault.xctoolchain/usr/lib/libclang.dylib",
        ]
        .iter()
        .any(|f| exists(Path::new(f)));
    let mut needs = vec![Need {
        what: "Xcode Command Line Tools (the C compiler, the linker, libclang for bindgen)",
        ok: libclang,
        fix: "xcode-select --install",
    }];
    if kind == Mac::AppleSilicon {
        needs.push(Need {
            what: "Homebrew in /opt/homebrew (russimp-sys's build script links from its lib/)",
            ok: exists(Path::new("/opt/homebrew/bin/brew")),
            fix: "install Homebrew as https://brew.sh says",
        });
        needs.push(Need {
            what: "Homebrew's assimp (no prebuilt assimp exists for aarch64-apple-darwin)",
            ok: exists(Path::new("/opt/homebrew/lib/libassimp.dylib")),
            fix: "brew install assimp (or the Rosetta route of the README, set-up on macOS)",
        });
    }
    needs
}

/// What a Windows PC needs; `arm64` and `msvc` describe doctor's own toolchain, which builds
/// the labs, and `exists` tells whether a file is there.
fn windows_needs(arm64: bool, msvc: bool, exists: &dyn Fn(&Path) -> bool) -> Vec<Need> {
    let program_files = |var: &str, default: &str| {
        std::env::var_os(var).map_or_else(|| PathBuf::from(default), PathBuf::from)
    };
    let libclang = std::env::var_os("LIBCLANG_PATH")
        .is_some_and(|d| exists(&Path::new(&d).join("libclang.dll")))
        || exists(
            &program_files("ProgramFiles", r"C:\Program Files").join(r"LLVM\bin\libclang.dll"),
        );
    let installer = program_files("ProgramFiles(x86)", r"C:\Program Files (x86)")
        .join(r"Microsoft Visual Studio\Installer\vswhere.exe");
    vec![
        Need {
            what: "the MSVC toolchain (russimp-sys cannot build with the GNU one)",
            ok: msvc,
            fix: "rustup default stable-x86_64-pc-windows-msvc",
        },
        Need {
            what: "an x86_64 toolchain (russimp-sys publishes no prebuilt assimp for ARM Windows)",
            ok: !arm64,
            fix: "rustup default stable-x86_64-pc-windows-msvc",
        },
        Need {
            what: "Visual Studio Build Tools, \"Desktop development with C++\" (link.exe, the SDK)",
            ok: exists(&installer),
            fix: "the Visual Studio Installer (README, set-up on Windows, step 1)",
        },
        Need {
            what: "LLVM's libclang (bindgen in russimp-sys's build script)",
            ok: libclang,
            fix: "winget install LLVM.LLVM, or set LIBCLANG_PATH to the folder with libclang.dll",
        },
    ]
}

/// Prints the needs of a Mac or a Windows PC and what to do for those not met. The probes only
/// look in the usual places, so the build is tried anyway: where it fails, these lines say why.
fn print_needs(title: &str, needs: &[Need]) {
    println!("== {title} ==");
    for n in needs {
        println!("  [{}] {}", if n.ok { "ok" } else { "missing" }, n.what);
    }
    if needs.iter().all(|n| n.ok) {
        println!("  everything the build needs is installed");
    } else {
        println!("Install what is missing:");
        for n in needs.iter().filter(|n| !n.ok) {
            println!("  {}", n.fix);
        }
    }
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
    } else if cfg!(target_os = "macos") {
        let mac = Mac::current();
        print_needs(
            &format!("macOS: {}", mac.describe()),
            &mac_needs(mac, &|p| p.exists()),
        );
        println!("  OpenGL 3.3 core comes with macOS (4.1 core through CGL)");
    } else if cfg!(windows) {
        print_needs(
            "Windows",
            &windows_needs(
                cfg!(target_arch = "aarch64"),
                cfg!(target_env = "msvc"),
                &|p| p.is_file(),
            ),
        );
        println!(
            "  OpenGL 3.3 needs the GPU vendor's driver (Remote Desktop and most VMs offer 1.1)"
        );
    } else {
        println!("== Other systems ==");
        println!("  doctor knows Linux, macOS and Windows; the build needs assimp, libclang and OpenGL 3.3");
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

    #[test]
    fn each_kind_of_mac_is_told_its_own_assimp() {
        assert_eq!(Mac::of(true, false), Mac::AppleSilicon);
        assert_eq!(Mac::of(false, true), Mac::Rosetta);
        assert_eq!(Mac::of(false, false), Mac::Intel);
        let nothing = |_: &Path| false;
        let fixes = |mac| -> Vec<&str> { mac_needs(mac, &nothing).iter().map(|n| n.fix).collect() };
        assert!(fixes(Mac::AppleSilicon).contains(
            &"brew install assimp (or the Rosetta route of the README, set-up on macOS)"
        ));
        for mac in [Mac::Intel, Mac::Rosetta, Mac::AppleSilicon] {
            assert!(fixes(mac).contains(&"xcode-select --install"), "{mac:?}");
        }
        for mac in [Mac::Intel, Mac::Rosetta] {
            assert!(!fixes(mac).iter().any(|f| f.contains("brew")), "{mac:?}");
        }
        let all = |_: &Path| true;
        assert!(mac_needs(Mac::AppleSilicon, &all).iter().all(|n| n.ok));
    }

    #[test]
    fn windows_names_the_toolchain_and_libclang() {
        let nothing = |_: &Path| false;
        let missing = |arm64, msvc| -> Vec<&str> {
            windows_needs(arm64, msvc, &nothing)
                .iter()
                .filter(|n| !n.ok)
                .map(|n| n.what)
                .collect()
        };
        let x64 = missing(false, true);
        assert!(x64.iter().any(|w| w.contains("libclang")), "{x64:?}");
        assert!(!x64.iter().any(|w| w.contains("toolchain")), "{x64:?}");
        assert!(missing(true, true)
            .iter()
            .any(|w| w.contains("x86_64 toolchain")));
        assert!(missing(false, false).iter().any(|w| w.contains("MSVC")));
    }

    /// What doctor tells a Mac or a Windows PC to run is in the README's set-up, the Rosetta
    /// fallback it points to included.
    #[test]
    fn the_readme_has_the_mac_and_windows_steps() {
        let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
            .expect("README.md");
        for command in [
            "brew install assimp",
            "xcode-select --install",
            "winget install LLVM.LLVM",
            "rustup override set stable-x86_64-apple-darwin",
        ] {
            assert!(readme.contains(command), "README.md lacks `{command}`");
        }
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
