//! Wavefront OBJ, read and written in one place.
//!
//! - [`read`]: the mesh reader (`v`, `f`; per-vertex uv when every corner of a vertex
//!   names one `vt`; a mesh split by its `vt`).
//! - [`corner_uv`]: the `vt` index of every face corner (meshes cut open only in uv, e.g.
//!   a closed cylinder with a cut-open strip as uv), read and written back with new
//!   positions.
//! - [`write`]: a flattening with one `vt` per vertex (`f a/a b/b c/c`).
//! - [`cut`]: the write-back of a cut mesh (original `v`, one `vt` per cut vertex,
//!   `f a/ta b/tb c/tc`).

pub mod corner_uv;
pub mod cut;
pub mod read;
pub mod write;

pub use corner_uv::{
    read_corner_uv_str, read_obj_corner_uv, write_obj_corner_uv, write_obj_corner_uv_to_writer,
    CornerUv,
};
pub(crate) use cut::check_cut_uv;
pub use cut::{to_obj_cut_string, write_obj_cut, write_obj_cut_to_writer};
pub use read::{
    read_obj, read_obj_split_by_uv, read_obj_split_by_uv_str, read_obj_str, read_obj_with_uv,
    read_obj_with_uv_str,
};
pub use write::{to_obj_string, write_obj, write_obj_to_writer};
// For `crate::io::obj::…` callers of the shared line writers.
#[allow(unused_imports)]
pub(crate) use write::{write_formatted, write_v_vt};
