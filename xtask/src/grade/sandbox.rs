//! The sandbox of every step that runs a hand-in's code: its build, each test, each scenario.
//!
//! On Linux it is bubblewrap (`bwrap`): new user, PID, network, IPC and UTS namespaces (no
//! network at all; nothing the step starts outlives it, whatever process group or session it
//! makes, because the kernel ends a PID namespace with its first process); no capabilities, no
//! further namespaces; a read-only view of the system's libraries, the toolchain and the crate
//! cache; writable only what the step needs (the hand-in's target directory while it builds, a
//! private `/tmp`, a scenario's picture folder); the teacher's home, the report folder, the
//! reference's results and every other hand-in not there at all; an environment with nothing of
//! the teacher's but the GL driver's settings. Inside, the grader's own binary sets the limits
//! (memory, file size, processes, CPU time, no core files) and then runs the step.
//!
//! The same steps run without a sandbox with `--no-sandbox` (macOS, or a Linux without user
//! namespaces): then only the limits, the cleared environment and the time limit hold.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

/// Where things are inside the sandbox.
pub mod inside {
    /// The grading workspace (the course's copy, the hand-in's crate laid over it).
    pub const WORK: &str = "/irg/work";
    /// The hand-in's target directory.
    pub const TARGET: &str = "/irg/target";
    /// The prebuilt dependencies the hand-in's target directory links to.
    pub const BASE: &str = "/irg/base";
    /// Where a scenario writes its picture.
    pub const PICTURES: &str = "/irg/pictures";
    pub const TOOLCHAIN: &str = "/irg/toolchain";
    pub const LAUNCHER: &str = "/irg/bin/xtask";
}

/// The descriptor at which a test finds the grader's channel (`irg_core::testing::grading`).
pub const CHANNEL_FD: i32 = 3;

/// The teacher's environment variables a step keeps: the GL driver's choice and settings (a GPU
/// machine may need them), nothing else.
const GL_VARIABLES: &[&str] = &[
    "MESA_",
    "LIBGL_",
    "GALLIUM_",
    "LP_",
    "__EGL_VENDOR_LIBRARY_",
    "__GLX_VENDOR_LIBRARY_NAME",
    "EGL_PLATFORM",
    "DRI_PRIME",
];

/// Limits of every process of a step (set inside, by the launcher).
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Address space per process, bytes.
    pub memory: u64,
    /// Largest file a process may write, bytes.
    pub file_size: u64,
    /// Processes and threads of the step (in its own user namespace; not set without a sandbox,
    /// where the count would be the teacher's whole account).
    pub processes: u64,
    /// CPU seconds per process.
    pub cpu_seconds: u64,
    /// Size of the private `/tmp`, bytes.
    pub tmp: u64,
}

impl Default for Limits {
    /// Room for rustc on the heaviest lab and for llvmpipe's threads on a many-core machine, far
    /// below what would hurt the machine.
    fn default() -> Self {
        Limits {
            memory: 8 << 30,
            file_size: 2 << 30,
            processes: 1024,
            cpu_seconds: 3600,
            tmp: 1 << 30,
        }
    }
}

/// What a step may see: a folder of the host at a place inside.
#[derive(Debug, Clone)]
pub struct Mount {
    pub host: PathBuf,
    pub inside: PathBuf,
    pub writable: bool,
}

impl Mount {
    pub fn read_only(host: impl Into<PathBuf>, inside: impl Into<PathBuf>) -> Mount {
        Mount {
            host: host.into(),
            inside: inside.into(),
            writable: false,
        }
    }

    pub fn writable(host: impl Into<PathBuf>, inside: impl Into<PathBuf>) -> Mount {
        Mount {
            host: host.into(),
            inside: inside.into(),
            writable: true,
        }
    }
}

/// Whether a step builds (rustc needs the C toolchain and `/proc`) or runs the hand-in's code
/// (which gets neither: no shells, no `/proc/self/fd`, no `/proc/self/mem`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Build,
    Run,
}

/// The program of a step.
#[derive(Debug, Clone)]
pub enum Program {
    /// The toolchain's cargo.
    Cargo,
    /// A program at this path (as the step sees it).
    At(PathBuf),
}

/// One step: a program, its arguments, folder, mounts and environment (on top of the few
/// variables every step gets).
#[derive(Debug, Clone)]
pub struct Step {
    pub kind: Kind,
    pub program: Program,
    pub args: Vec<OsString>,
    pub cwd: PathBuf,
    pub mounts: Vec<Mount>,
    pub env: Vec<(String, OsString)>,
    pub limits: Limits,
}

/// How steps are isolated.
#[derive(Debug, Clone)]
pub enum Isolation {
    Bwrap {
        bwrap: PathBuf,
        host: Host,
    },
    /// `--no-sandbox`: the teacher's account, with the limits and a cleared environment.
    None {
        host: Host,
    },
}

/// What the host lends every step: the toolchain, the crate cache and the grader's binary.
#[derive(Debug, Clone)]
pub struct Host {
    /// The toolchain's root (`rustc --print sysroot`).
    pub toolchain: PathBuf,
    /// `CARGO_HOME`; its `registry/` (and `git/`) are the crate cache.
    pub cargo_home: PathBuf,
    /// This program, which sets the limits before it runs a step.
    pub launcher: PathBuf,
}

impl Host {
    /// The toolchain, crate cache and launcher of this process.
    pub fn find() -> Result<Host> {
        let output = Command::new(crate::teacher::rustc())
            .args(["--print", "sysroot"])
            .output()
            .context("running rustc --print sysroot")?;
        if !output.status.success() {
            bail!(
                "rustc --print sysroot failed: {}",
                String::from_utf8_lossy(&output.stderr)
            );
        }
        let toolchain = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
        let cargo_home = std::env::var_os("CARGO_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
            .context("neither CARGO_HOME nor HOME is set: where is cargo's crate cache?")?;
        let launcher = std::env::current_exe().context("the grader's own path")?;
        Ok(Host {
            toolchain,
            cargo_home,
            launcher,
        })
    }
}

impl Isolation {
    pub fn is_sandboxed(&self) -> bool {
        matches!(self, Isolation::Bwrap { .. })
    }

    pub fn host(&self) -> &Host {
        match self {
            Isolation::Bwrap { host, .. } | Isolation::None { host } => host,
        }
    }

    /// bubblewrap, checked by running one sandboxed program; the error says why it cannot run
    /// here and what to do.
    pub fn sandbox(host: Host) -> Result<Isolation> {
        if !cfg!(target_os = "linux") {
            bail!(
                "the grader's sandbox is bubblewrap, which is Linux's alone: grade on Linux (on \
                 Windows in WSL 2), or pass --no-sandbox to grade without one (then a hand-in's \
                 code runs as you, and every page of the report says so)"
            );
        }
        let isolation = Isolation::Bwrap {
            bwrap: PathBuf::from("bwrap"),
            host,
        };
        let probe = Step {
            kind: Kind::Run,
            program: Program::At(PathBuf::from(inside::LAUNCHER)),
            args: vec!["--help".into()],
            cwd: PathBuf::from("/"),
            mounts: Vec::new(),
            env: Vec::new(),
            limits: Limits::default(),
        };
        let output = match isolation.command(&probe).output() {
            Ok(output) => output,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
                "bubblewrap is not installed: `sudo apt-get install bubblewrap` (Fedora: `dnf \
                 install bubblewrap`, Arch: `pacman -S bubblewrap`), or pass --no-sandbox"
            ),
            Err(e) => bail!("cannot run bwrap: {e}"),
        };
        if !output.status.success() {
            let said = String::from_utf8_lossy(&output.stderr);
            bail!(
                "bubblewrap cannot make a sandbox here: {}\nIt needs unprivileged user \
                 namespaces: `sudo sysctl kernel.unprivileged_userns_clone=1` (Debian), or on \
                 Ubuntu 23.10 and later `sudo sysctl kernel.apparmor_restrict_unprivileged_userns=0`; \
                 inside a container, run it with user namespaces allowed. Or pass --no-sandbox.",
                said.trim()
            );
        }
        Ok(isolation)
    }

    /// The command that runs `step`.
    pub fn command(&self, step: &Step) -> Command {
        let host = self.host();
        let sandboxed = self.is_sandboxed();
        let (toolchain, launcher) = if sandboxed {
            (
                PathBuf::from(inside::TOOLCHAIN),
                PathBuf::from(inside::LAUNCHER),
            )
        } else {
            (host.toolchain.clone(), host.launcher.clone())
        };
        let program = match &step.program {
            Program::Cargo => toolchain.join("bin").join("cargo"),
            Program::At(path) => path.clone(),
        };
        let mut env: Vec<(String, OsString)> = vec![
            ("HOME".into(), "/tmp".into()),
            ("TMPDIR".into(), "/tmp".into()),
            ("LANG".into(), "C.UTF-8".into()),
            ("CARGO_HOME".into(), host.cargo_home.clone().into()),
            ("RUSTC".into(), toolchain.join("bin").join("rustc").into()),
            ("CARGO_TERM_COLOR".into(), "never".into()),
            ("CARGO_INCREMENTAL".into(), "0".into()),
            ("RUST_BACKTRACE".into(), "0".into()),
        ];
        let path = if sandboxed {
            format!("{}/bin:/usr/bin:/bin", inside::TOOLCHAIN)
        } else {
            // Without a sandbox the C toolchain is wherever the teacher's PATH finds it.
            std::env::var("PATH").unwrap_or_else(|_| "/usr/bin:/bin".into())
        };
        env.push(("PATH".into(), path.into()));
        if !sandboxed {
            // A private /tmp of a sort: the step's own folder (the caller mounts none).
            env.retain(|(k, _)| k != "HOME" && k != "TMPDIR");
        }
        for (key, value) in std::env::vars_os() {
            let Some(key) = key.to_str() else { continue };
            if GL_VARIABLES.iter().any(|p| key.starts_with(p)) {
                env.push((key.to_string(), value));
            }
        }
        env.extend(step.env.iter().cloned());

        let mut launch: Vec<OsString> = vec![
            "limits".into(),
            "--memory".into(),
            step.limits.memory.to_string().into(),
            "--file-size".into(),
            step.limits.file_size.to_string().into(),
            "--cpu".into(),
            step.limits.cpu_seconds.to_string().into(),
        ];
        if sandboxed {
            launch.extend([
                "--processes".into(),
                step.limits.processes.to_string().into(),
            ]);
        }
        launch.push("--".into());
        launch.push(program.into());
        launch.extend(step.args.iter().cloned());

        match self {
            Isolation::None { .. } => {
                let mut command = Command::new(launcher);
                command.args(launch).current_dir(&step.cwd).env_clear();
                command.envs(env);
                command
            }
            Isolation::Bwrap { bwrap, host } => {
                let mut command = Command::new(bwrap);
                command.args(bwrap_args(host, step));
                for (key, value) in env {
                    command.arg("--setenv").arg(key).arg(value);
                }
                command.arg("--chdir").arg(&step.cwd).arg("--");
                command.arg(launcher).args(launch);
                // bwrap itself sees nothing of the teacher's environment either.
                command.env_clear();
                command
            }
        }
    }
}

/// The system's top folders: a merged `/usr` links them, an older layout has them as folders.
const TOP_FOLDERS: &[&str] = &["/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"];

/// What the dynamic linker and the C toolchain read in `/etc`.
const ETC: &[&str] = &[
    "/etc/ld.so.cache",
    "/etc/ld.so.conf",
    "/etc/ld.so.conf.d",
    "/etc/alternatives",
    "/etc/glvnd",
    "/etc/drirc",
];

fn bwrap_args(host: &Host, step: &Step) -> Vec<OsString> {
    let mut args: Vec<OsString> = Vec::new();
    let mut push = |items: &[&str]| args.extend(items.iter().map(OsString::from));
    push(&[
        "--unshare-all",
        "--unshare-user",
        "--disable-userns",
        "--die-with-parent",
        "--new-session",
        "--cap-drop",
        "ALL",
        "--hostname",
        "grading",
        "--clearenv",
        "--ro-bind",
        "/usr",
        "/usr",
    ]);
    let run = step.kind == Kind::Run;
    if run {
        // No shells and no tools for the hand-in's code: what it may start is its own binary.
        push(&[
            "--tmpfs",
            "/usr/bin",
            "--tmpfs",
            "/usr/sbin",
            "--tmpfs",
            "/usr/local/bin",
        ]);
    }
    for top in TOP_FOLDERS {
        let path = Path::new(top);
        match std::fs::symlink_metadata(path) {
            Ok(meta) if meta.file_type().is_symlink() => {
                if let Ok(target) = std::fs::read_link(path) {
                    args.extend(["--symlink".into(), target.into(), (*top).into()]);
                }
            }
            // No shells for the hand-in's code (as /usr/bin above).
            Ok(meta) if meta.is_dir() && !(run && top.ends_with("bin")) => {
                args.extend(["--ro-bind".into(), (*top).into(), (*top).into()]);
            }
            _ => {}
        }
    }
    for etc in ETC {
        args.extend(["--ro-bind-try".into(), (*etc).into(), (*etc).into()]);
    }
    args.extend(["--dev".into(), "/dev".into()]);
    // A GPU, where there is one (Mesa's DRI drivers also read its description in /sys).
    if Path::new("/dev/dri").exists() {
        args.extend(["--dev-bind".into(), "/dev/dri".into(), "/dev/dri".into()]);
        args.extend(["--ro-bind-try".into(), "/sys".into(), "/sys".into()]);
    }
    if !run {
        args.extend(["--proc".into(), "/proc".into()]);
    }
    args.extend([
        "--size".into(),
        step.limits.tmp.to_string().into(),
        "--tmpfs".into(),
        "/tmp".into(),
    ]);
    args.extend([
        "--ro-bind".into(),
        host.toolchain.clone().into(),
        inside::TOOLCHAIN.into(),
        // The crate cache where the teacher's builds saw it: a registry crate's fingerprint
        // hashes its source's path, so the base can start as a copy of the teacher's target
        // (`target::seed`). Only the cache: the rest of CARGO_HOME (credentials) is not there.
        "--tmpfs".into(),
        host.cargo_home.clone().into(),
    ]);
    for cache in ["registry", "git"] {
        let from = host.cargo_home.join(cache);
        if from.is_dir() {
            args.extend(["--ro-bind".into(), from.clone().into(), from.into()]);
        }
    }
    args.extend([
        "--ro-bind".into(),
        host.launcher.clone().into(),
        inside::LAUNCHER.into(),
    ]);
    for mount in &step.mounts {
        let how = if mount.writable {
            "--bind"
        } else {
            "--ro-bind"
        };
        args.extend([
            how.into(),
            mount.host.clone().into(),
            mount.inside.clone().into(),
        ]);
    }
    args
}

/// `cargo xtask doctor`'s lines on the grader's sandbox: whether bubblewrap makes one here (one
/// step is run in it), and if not, why and what to do.
pub fn doctor() {
    println!("== The grader's sandbox (teachers: cargo xtask grade) ==");
    match Host::find().and_then(Isolation::sandbox) {
        Ok(_) => println!(
            "  [ok] bubblewrap makes a sandbox here (no network, its own PIDs, read-only system)"
        ),
        Err(why) => println!("  [missing] {why:#}"),
    }
}

/// `cargo xtask limits ... -- PROGRAM ARGS`: the launcher inside a step. It sets the step's
/// limits on itself, which its program inherits, and becomes the program. Inside the sandbox the
/// process count is the step's own user namespace's, so a teacher's other processes do not count.
#[derive(clap::Args, Debug)]
pub struct LimitsArgs {
    #[arg(long)]
    memory: u64,
    #[arg(long)]
    file_size: u64,
    #[arg(long)]
    cpu: u64,
    #[arg(long)]
    processes: Option<u64>,
    /// The program and its arguments.
    #[arg(last = true, required = true)]
    command: Vec<OsString>,
}

#[cfg(unix)]
pub fn launch(args: &LimitsArgs) -> Result<()> {
    use rlimit::Resource;
    use std::os::unix::process::CommandExt as _;
    let set = |resource: Resource, value: u64, what: &str| {
        resource
            .set(value, value)
            .with_context(|| format!("setting the step's limit of {what}"))
    };
    set(Resource::AS, args.memory, "memory")?;
    set(Resource::FSIZE, args.file_size, "file size")?;
    set(Resource::CPU, args.cpu, "CPU time")?;
    set(Resource::CORE, 0, "core files")?;
    if let Some(processes) = args.processes {
        set(Resource::NPROC, processes, "processes")?;
    }
    let (program, rest) = args.command.split_first().context("no program to run")?;
    let error = Command::new(program).args(rest).exec();
    bail!("cannot run {}: {error}", Path::new(program).display())
}

#[cfg(not(unix))]
pub fn launch(_args: &LimitsArgs) -> Result<()> {
    bail!("the grader's launcher needs a Unix system")
}
