//! `cargo xtask soak`: the labs' ignored `soak` tests at the full frame count (`IRG_SOAK_FRAMES`
//! overrides it): every 3D lab for 10,000 headless frames with all its controls switched; memory,
//! live GL objects and GL errors must stay flat.

use std::path::Path;

use anyhow::Result;

use crate::cargo::{cargo, run as run_command};

pub fn run(root: &Path) -> Result<()> {
    let mut test = cargo(root);
    // Debug, as `cargo test`: the build is already there, overflow checks and debug assertions
    // stay on for 10,000 frames, and the frame time is llvmpipe's (optimised C) either way.
    test.args([
        "test",
        "--workspace",
        "--test",
        "soak",
        "--",
        "--ignored",
        "--nocapture",
    ]);
    // A soak that skips for want of OpenGL would prove nothing.
    test.env("CI", "1");
    run_command(test)
}
