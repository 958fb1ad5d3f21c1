//! Cross-exercise headless tests live in `tests/tests/`; golden images of every exercise in
//! `tests/golden/`. The only code of its own is two tiny exercises that window tests run:
//! `src/bin/clock.rs` (the runtime's clock) and `src/bin/stamps.rs` (one script in a window and
//! headless).
