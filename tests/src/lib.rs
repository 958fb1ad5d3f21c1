//! Cross-exercise headless tests live in tests/.
