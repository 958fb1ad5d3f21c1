//! `cargo xtask bench`: the benchmarks, each printing its ratio against a baseline measured in the
//! same run: criterion's (raster, lines, fill, mesh preparation), the frame time of each 3D lab
//! against an empty frame, and instanced drawing.

use std::path::Path;

use anyhow::Result;

use crate::cargo::{cargo, run as run_command};

pub fn run(root: &Path) -> Result<()> {
    let mut criterion = cargo(root);
    criterion.args(["bench", "-p", "irg-core", "-p", "vjezba2"]);
    run_command(criterion)?;
    let mut frames = cargo(root);
    frames.args([
        "test",
        "--release",
        "--workspace",
        "--",
        "--ignored",
        "--nocapture",
        "frame_time",
    ]);
    run_command(frames)?;
    let mut instances = cargo(root);
    instances.args([
        "run",
        "--release",
        "-p",
        "vjezba5a",
        "--example",
        "instances",
    ]);
    run_command(instances)
}
