//! File formats: the mesh readers (Wavefront OBJ through `tobj`, OFF and STL hand-written,
//! [`read_mesh`] choosing by extension), the OBJ writers ([`obj`]: uv per vertex, per
//! corner, the cut write-back) and atomic file writing ([`atomic`]). Drawings (SVG, DXF)
//! are `crate::export`'s.
//!
//! Output: a [`Mesh`] with positions `#V by 3` in the file's vertex order and count, including
//! vertices no face uses, and triangles `#F by 3` in file order (polygons fan-triangulated).
//! `read_obj_with_uv` also returns per-vertex uv (`#V by 2`) when every corner of each vertex
//! refers to one and the same `vt`. STL facets become triangles in file order; corners with
//! equal coordinates (0 and -0 alike) are welded into one vertex, numbered and placed as at
//! its first appearance.
//!
//! Text (OBJ, OFF, ASCII STL): a UTF-8 byte-order mark at the start is skipped. Bytes that are
//! not UTF-8 (Latin-1 names from older exporters) are accepted where the reader drops the
//! text anyway: OBJ and OFF comments, OBJ `o`/`g`/`s`/`usemtl`/`mtllib` lines and the ASCII
//! STL `solid`/`endsolid` lines; anywhere else they are an error naming the line.
//!
//! No data of the file is dropped and none is made up: an OFF holding fewer or more vertices
//! or faces than its header claims is refused with both counts; a binary STL must be
//! 84 + 50·n bytes long, and a header count above n (a file cut at a facet boundary) is
//! refused; a count below n (0 from streaming exporters, which cannot seek back to fill it
//! in) is overruled by the n facets the file holds. An ASCII STL must end with `endsolid`
//! (several `solid` blocks are read as one mesh).
//!
//! Errors: a missing/unreadable file is `Io` naming the path; anything malformed (bytes that
//! are not text, garbage, truncated lines, bad counts, indices out of range) is
//! `InvalidMesh` naming the line (text) or facet (binary STL), and for the readers given a
//! path, the file. No input makes these functions panic.

pub mod atomic;
mod chunk_pipe;
pub mod obj;
pub mod off;
pub mod stl;
mod text;

pub use atomic::write_file;
pub use obj::{
    read_obj, read_obj_split_by_uv, read_obj_split_by_uv_str, read_obj_str, read_obj_with_uv,
    read_obj_with_uv_str, write_obj, write_obj_to_writer,
};
pub use off::{read_off, read_off_str};
pub use stl::{read_stl, read_stl_bytes};

use crate::error::Result;
use crate::mesh::Mesh;
use std::path::Path;

/// Reads an OBJ, OFF or STL file, chosen by extension (`.obj`, `.off`, `.stl`, any case;
/// anything else is tried as OBJ).
pub fn read_mesh(path: &Path) -> Result<Mesh> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "off" => read_off(path),
        "stl" => read_stl(path),
        _ => read_obj(path),
    }
}
