//! What the student starter says about the parts of a lab that are still to be written.
//!
//! `cargo xtask starter` replaces each solution region with a neutral body that calls
//! [`missing!`](crate::missing!), so a lab with nothing written yet still opens and draws what the
//! template draws, and the terminal says, once per part, what is left to do. A shader region is
//! marked by a `// TODO(student):` line instead, which [`crate::gl::Shader`] reports the same way.

use std::collections::BTreeSet;
use std::sync::Mutex;

/// Says once per process that the part described by `what` is not written yet; later calls with the
/// same text stay quiet, so a function called every frame does not flood the terminal. Returns
/// whether this call was the first.
pub fn report(what: &str) -> bool {
    static SAID: Mutex<BTreeSet<String>> = Mutex::new(BTreeSet::new());
    // A poisoned set only means another thread panicked while printing; the set itself is fine.
    let mut said = SAID.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let first = said.insert(what.to_owned());
    if first {
        eprintln!("not written yet: {what}");
    }
    first
}

/// `missing!("Bresenham's line (1.2.2)")` in a starter body: see [`report`].
#[macro_export]
macro_rules! missing {
    ($what:expr) => {
        $crate::missing::report($what)
    };
}

#[cfg(test)]
mod tests {
    use super::report;

    #[test]
    fn each_part_is_reported_once() {
        assert!(report("test part one"));
        assert!(!report("test part one"));
        assert!(report("test part two"));
    }
}
