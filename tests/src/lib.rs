//! Cross-exercise headless tests live in `tests/tests/`; golden images of every exercise in
//! `tests/golden/`. The only code of its own is `src/bin/clock.rs`, the exercise the window test of
//! the runtime's clock runs.
