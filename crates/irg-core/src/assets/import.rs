//! TODO import
