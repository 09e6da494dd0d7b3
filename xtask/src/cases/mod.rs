//! The cases, one module per crate.

pub mod mesh;
