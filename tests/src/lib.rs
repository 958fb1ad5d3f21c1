//! Cross-exercise headless tests live in `tests/tests/`; golden images of every exercise in
//! `tests/golden/`. This crate has no code of its own.
