//! Writing flattenings to files that cutting and CAD software read.
//!
//! - [`obj`]: Wavefront OBJ with the 3D positions as `v`, the flattening as `vt` and
//!   `f a/a b/b c/c` faces, so one file carries both the surface and its pattern piece.

pub mod obj;

pub use obj::{write_obj, write_obj_to_writer};
