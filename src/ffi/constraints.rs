//! `weft_constraints`: pins and yarn lines.

use super::boundary::{
    ffi_call, ffi_value, free_handle, new_handle, output, reference_mut, slice, Failure,
};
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
        out.write(new_handle(weft_constraints {
            inner: Constraints::new(),
        }));
        Ok(())
    })
}

/// Releases a constraint set. NULL is a no-op. Solvers built with it keep their own copy.
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_free(constraints: *mut weft_constraints) {
    ffi_value((), || free_handle(constraints, "constraints"))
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
        let c = reference_mut(constraints, "constraints")?;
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
        let c = reference_mut(constraints, "constraints")?;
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
        let c = reference_mut(constraints, "constraints")?;
        let vertices = line(vertices, count)?;
        c.inner.same_v(vertices);
        Ok(())
    })
}

fn line<'a>(vertices: *const u32, count: usize) -> Result<&'a [u32], Failure> {
    let vertices = slice(vertices, count, "vertices")?;
    if vertices.is_empty() {
        return Err(Failure::invalid(
            "a yarn line needs at least one vertex (count is 0)",
        ));
    }
    Ok(vertices)
}

/// Sets the grain: the warp yarn through `vertex` runs along `(x, y, z)` projected onto the
/// surface there, u increasing along it; `vertex` -1 picks the vertex nearest the area
/// centroid. The direction must be three finite numbers, not all zero, and `vertex` -1 or
/// a 32-bit vertex index (`WEFT_ERR_INVALID_ARGUMENT`); that the vertex exists and the
/// direction is not along the normal there is checked by `weft_solver_new`. A solver built
/// with a grain starts from the draped net (see `weft_solver_init_drape`).
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_set_grain(
    constraints: *mut weft_constraints,
    x: f64,
    y: f64,
    z: f64,
    vertex: i64,
) -> weft_status {
    ffi_call(|| {
        let c = reference_mut(constraints, "constraints")?;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) || (x == 0.0 && y == 0.0 && z == 0.0)
        {
            return Err(Failure::invalid(format!(
                "the grain direction ({x}, {y}, {z}) must be three finite numbers, not all zero"
            )));
        }
        let at = match vertex {
            -1 => None,
            v => Some(u32::try_from(v).map_err(|_| {
                Failure::invalid(format!(
                    "the grain vertex {v} is neither -1 (automatic) nor a vertex index"
                ))
            })?),
        };
        c.inner.set_grain([x, y, z], at);
        Ok(())
    })
}

/// Sets the grain curve: the `count` vertices are an edge path that is one warp yarn (they
/// share their v). With a grain too, u increases along the grain direction, and the grain
/// vertex (if not -1) must lie on the curve. `count` must be at least 2; vertices are
/// checked by `weft_solver_new` (out of range, repeated, or not joined by an edge:
/// `WEFT_ERR_INVALID_ARGUMENT` naming the vertex).
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_set_grain_curve(
    constraints: *mut weft_constraints,
    vertices: *const u32,
    count: usize,
) -> weft_status {
    ffi_call(|| {
        let c = reference_mut(constraints, "constraints")?;
        let vertices = slice(vertices, count, "vertices")?;
        if vertices.len() < 2 {
            return Err(Failure::invalid(format!(
                "the grain curve needs at least two vertices (count is {count})"
            )));
        }
        c.inner.set_grain_curve(vertices);
        Ok(())
    })
}

/// Removes the grain and the grain curve.
#[no_mangle]
pub unsafe extern "C" fn weft_constraints_clear_grain(
    constraints: *mut weft_constraints,
) -> weft_status {
    ffi_call(|| {
        let c = reference_mut(constraints, "constraints")?;
        c.inner.clear_grain();
        Ok(())
    })
}
