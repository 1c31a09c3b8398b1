//! `weft_constraints`: pins and yarn lines.

use super::boundary::{ffi_call, ffi_value, output, reference_mut, slice, Failure};
use super::status::weft_status;
use crate::Constraints;

/// A set of constraints for a flattening: pinned uv positions and yarn lines (vertices
/// sharing their u or their v). Indices are checked against the mesh by `weft_solver_new`.
#[allow(non_camel_case_types)]
pub struct weft_constraints {
    pub(crate) inner: Constraints,
}

/// Creates an empty constraint set; `*out` receives a handle to free with
/// `weft_constraints_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_new(out: *mut *mut weft_constraints) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let handle = Box::into_raw(Box::new(weft_constraints {
            inner: Constraints::new(),
        }));
        // SAFETY: `out` checked non-null and aligned.
        unsafe { out.write(handle) };
        Ok(())
    })
}

/// Releases a constraint set. NULL is a no-op. Solvers built with it keep their own copy.
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_free(constraints: *mut weft_constraints) {
    ffi_value((), || {
        if !constraints.is_null() {
            // SAFETY: a non-null handle came from `Box::into_raw` in `weft_constraints_new`.
            drop(unsafe { Box::from_raw(constraints) });
        }
    })
}

/// Pins `vertex` at `(u, v)`. `u` and `v` must be finite (`WEFT_ERR_INVALID_ARGUMENT`).
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_pin_uv(
    constraints: *mut weft_constraints,
    vertex: u32,
    u: f64,
    v: f64,
) -> weft_status {
    ffi_call(|| {
        let c = unsafe { reference_mut(constraints, "constraints") }?;
        if !(u.is_finite() && v.is_finite()) {
            return Err(Failure::invalid(format!(
                "vertex {vertex} is pinned to a non-finite uv ({u}, {v})"
            )));
        }
        c.inner.pin_uv(vertex, u, v);
        Ok(())
    })
}

/// All `count` vertices in `vertices` share one u coordinate (a yarn running along v, e.g.
/// the straight grain). `count` must be at least 1.
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_same_u(
    constraints: *mut weft_constraints,
    vertices: *const u32,
    count: usize,
) -> weft_status {
    ffi_call(|| {
        let c = unsafe { reference_mut(constraints, "constraints") }?;
        let vertices = line(vertices, count)?;
        c.inner.same_u(vertices);
        Ok(())
    })
}

/// All `count` vertices in `vertices` share one v coordinate (a yarn running along u).
/// `count` must be at least 1.
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_same_v(
    constraints: *mut weft_constraints,
    vertices: *const u32,
    count: usize,
) -> weft_status {
    ffi_call(|| {
        let c = unsafe { reference_mut(constraints, "constraints") }?;
        let vertices = line(vertices, count)?;
        c.inner.same_v(vertices);
        Ok(())
    })
}

fn line<'a>(vertices: *const u32, count: usize) -> Result<&'a [u32], Failure> {
    let vertices = unsafe { slice(vertices, count, "vertices") }?;
    if vertices.is_empty() {
        return Err(Failure::invalid(
            "a yarn line needs at least one vertex (count is 0)",
        ));
    }
    Ok(vertices)
}
