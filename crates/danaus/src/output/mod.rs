//! Output files: atomic writes.

pub mod atomic;

pub use atomic::{write_atomic, write_bytes_atomic};
