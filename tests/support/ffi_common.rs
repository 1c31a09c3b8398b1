//! The C-API calls every `tests/ffi` file needs: the thread's last error message and a mesh
//! handle made from a Rust [`Mesh`], as a C caller would make them.

use std::ffi::CStr;
use std::ptr::null_mut;
use weft::ffi::*;
use weft::Mesh;

/// `weft_last_error_message()` of this thread, as a String.
pub fn last_error() -> String {
    // SAFETY: the library returns a valid NUL-terminated string owned by this thread.
    unsafe { CStr::from_ptr(weft_last_error_message()) }
        .to_string_lossy()
        .into_owned()
}

/// A `weft_mesh` of `mesh` (free it with `weft_mesh_free`); panics with the library's message
/// when the mesh is refused.
pub fn c_mesh(mesh: &Mesh) -> *mut weft_mesh {
    let p: Vec<f64> = mesh.positions().iter().flatten().copied().collect();
    let t: Vec<u32> = mesh.triangles().iter().flatten().copied().collect();
    let mut out = null_mut();
    // SAFETY: the arrays hold 3 × the counts passed, and `out` is a valid place to write.
    let s = unsafe {
        weft_mesh_new(
            p.as_ptr(),
            mesh.vertex_count(),
            t.as_ptr(),
            mesh.triangle_count(),
            &mut out,
        )
    };
    assert_eq!(s, weft_status::WEFT_OK, "{}", last_error());
    out
}
