//! Project chores, run as `cargo xtask <command>` (the alias lives in .cargo/config.toml). One
//! module per command; `cargo`, `files`, `course`, `score` and `libtest` are the leaves they share,
//! and none of them reaches back into this file. `cargo xtask help` lists the commands.

mod bench;
mod bless;
mod cargo;
mod check;
mod classroom; // teacher only
mod course;
mod cross_check;
mod dist;
mod doctor;
mod files;
mod gallery; // teacher only
mod gen_resources;
mod grade; // teacher only
mod grade_check; // teacher only
mod handin;
mod ids;
mod libtest;
mod scenario; // teacher only
mod score;
mod soak;
mod starter; // teacher only
mod starter_check; // teacher only
mod starter_readme; // teacher only
mod teacher; // teacher only

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The chores of irglab-rs.
#[derive(Parser)]
#[command(name = "cargo xtask", bin_name = "cargo xtask")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Release builds in dist/<bin>/ with shaders/ and resources/ beside each binary.
    Dist(dist::Args),
    /// Regenerates resources/ (deterministic; the outputs are committed).
    GenResources,
    /// Rewrites the golden images in tests/golden/ from the current rendering (never under CI).
    Bless,
    /// The system packages the build needs, and the OpenGL this machine offers.
    Doctor,
    /// Clippy for Windows and Apple Silicon macOS from here (type-checked, not linked).
    CrossCheck,
    /// The benchmarks, each against a baseline measured in the same run.
    Bench,
    /// Every 3D lab for 10,000 headless frames; memory, GL objects and errors must stay flat.
    Soak,
    /// Your lab's acceptance tests, task by task, with the manual's points.
    Check(check::Args),
    /// The zip to hand in: your lab crate's src/ and shaders, as the grader takes them.
    Handin(handin::Args),
    #[command(about = "The students' workspace, generated from this one")] // teacher only
    Starter(starter::Args), // teacher only
    #[command(about = "The starter builds, runs, and fails where work is left")] // teacher only
    StarterCheck, // teacher only
    #[command(about = "Every lab's scenarios rendered into docs/gallery/")] // teacher only
    Gallery(gallery::Args), // teacher only
    #[command(about = "A class's hand-ins of one lab graded, with reports")] // teacher only
    Grade(grade::Args), // teacher only
    #[command(about = "The grader grades crafted hand-ins as it must")] // teacher only
    GradeCheck(grade_check::Args), // teacher only
    #[command(about = "A new target directory with this one's dependencies")] // teacher only
    SeedTarget(grade::target::SeedArgs), // teacher only
    #[command(hide = true)] // teacher only
    Limits(grade::sandbox::LimitsArgs), // teacher only
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let root = cargo::root();
    let result = match cli.command {
        Command::Dist(args) => dist::run(&root, &args),
        Command::GenResources => gen_resources::run(&root),
        Command::Bless => bless::run(&root),
        Command::Doctor => doctor::run(&root),
        Command::CrossCheck => cross_check::run(&root),
        Command::Bench => bench::run(&root),
        Command::Soak => soak::run(&root),
        Command::Check(args) => check::run(&root, &args),
        Command::Handin(args) => handin::run(&root, &args),
        Command::Starter(args) => starter::run(&root, &args), // teacher only
        Command::StarterCheck => starter_check::run(&root),   // teacher only
        Command::Gallery(args) => gallery::run(&root, &args), // teacher only
        Command::Grade(args) => grade::run(&root, &args).map(drop), // teacher only
        Command::GradeCheck(args) => grade_check::run(&root, &args), // teacher only
        Command::SeedTarget(args) => grade::target::seed_command(&root, &args), // teacher only
        Command::Limits(args) => grade::sandbox::launch(&args), // teacher only
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
