//! Placeholder, written with its lab.
