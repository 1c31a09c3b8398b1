//! The OBJ and OFF readers on arbitrary text: never a panic; an error is `InvalidMesh`
//! (never `Io` for in-memory text) with a message; a success is a mesh that satisfies
//! `Mesh::new`'s guarantees (non-empty, indices in range, finite coordinates), whose
//! validation report can be built and printed, and whose uv (when returned) has one row
//! per vertex.
#![no_main]

#[path = "common.rs"]
mod common;

use common::{check_read_error as check_error, check_read_mesh as check_mesh};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match weft::io::read_obj_with_uv_str(&text) {
        Ok((m, uv)) => {
            check_mesh(&m);
            if let Some(uv) = uv {
                assert_eq!(uv.len(), m.vertex_count());
            }
        }
        Err(e) => check_error(&e),
    }
    match weft::io::read_off_str(&text) {
        Ok(m) => check_mesh(&m),
        Err(e) => check_error(&e),
    }
});
