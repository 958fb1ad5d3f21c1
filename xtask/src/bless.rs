//! `cargo xtask bless`: rewrites the golden images from the current rendering (never under CI).

use std::path::Path;

use anyhow::{bail, Result};

use crate::cargo::{cargo, run as run_command};

pub fn run(root: &Path) -> Result<()> {
    if std::env::var_os("CI").is_some() {
        bail!("refusing to bless golden images under CI");
    }
    let mut test = cargo(root);
    test.args(["test", "--workspace"]).env("IRG_BLESS", "1");
    run_command(test)?;
    println!("Golden images rewritten in tests/golden/. Look at every changed PNG before committing (git status).");
    Ok(())
}
