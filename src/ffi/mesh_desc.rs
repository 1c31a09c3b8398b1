//! `weft_mesh_new_ex`: a mesh from a host's own vertex and index buffers, described by a
//! `weft_mesh_desc` (float or double positions, 16- or 32-bit indices, byte strides), in the
//! manner of xatlas' `MeshDecl`, so that interleaved or single-precision buffers go in
//! without a conversion pass by the caller.

use super::boundary::{ffi_call, output, reference, Element, Failure, Strided};
use super::mesh::{mesh_out, values, weft_mesh};
use super::status::weft_status;
use crate::mesh::{MAX_TRIANGLES, MAX_VERTICES};
use crate::Mesh;
use std::ffi::c_void;

/// The element type of `weft_mesh_desc::positions`.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum weft_scalar_type {
    /// `double` (the default, as `weft_mesh_new`).
    F64 = 0,
    /// `float`; converted exactly to double.
    F32 = 1,
}

/// The element type of `weft_mesh_desc::indices`.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum weft_index_type {
    /// `uint32_t` (the default, as `weft_mesh_new`).
    U32 = 0,
    /// `uint16_t`.
    U16 = 1,
}

/// A `weft_scalar_type` as stored by C: any 32-bit value, checked by `weft_mesh_new_ex`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawScalarType(pub u32);

/// A `weft_index_type` as stored by C: any 32-bit value, checked by `weft_mesh_new_ex`.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawIndexType(pub u32);

/// The buffers of a mesh as the host holds them (the model is xatlas' `MeshDecl`). A
/// zero-initialised desc with the two pointers and counts set describes the packed double /
/// uint32 arrays of `weft_mesh_new`.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy)]
pub struct weft_mesh_desc {
    /// Vertex v's x y z are the three consecutive `position_type` values at byte offset
    /// `v * position_stride`.
    pub positions: *const c_void,
    /// `WEFT_SCALAR_TYPE_F64` (0) or `WEFT_SCALAR_TYPE_F32`.
    pub position_type: RawScalarType,
    /// Bytes from one vertex to the next; 0 = packed (3 x the element size). At least 3 x
    /// the element size and a multiple of the element's alignment.
    pub position_stride: usize,
    /// The number of vertices (at most 4294967295).
    pub vertex_count: usize,
    /// Triangle t's three corner indices are the consecutive `index_type` values at byte
    /// offset `t * index_stride`.
    pub indices: *const c_void,
    /// `WEFT_INDEX_TYPE_U32` (0) or `WEFT_INDEX_TYPE_U16`.
    pub index_type: RawIndexType,
    /// Bytes from one triangle to the next; 0 = packed (3 x the index size). At least 3 x
    /// the index size and a multiple of its alignment.
    pub index_stride: usize,
    /// The number of triangles (at most 1431655765).
    pub triangle_count: usize,
}

/// Builds a mesh from the buffers `desc` describes (copied and converted exactly: floats to
/// double, 16-bit indices to 32-bit), with the same result as `weft_mesh_new` on the same
/// values in its packed layout, bit for bit. Refused with `WEFT_ERR_INVALID_ARGUMENT`
/// before anything is read: an unknown `position_type` or `index_type`, a stride below one
/// row or not a multiple of the element's alignment, a misaligned pointer, an extent past
/// the address space, counts above the limits of `weft_mesh_new` (each message names the
/// desc field); `WEFT_ERR_NULL_ARGUMENT` for a NULL `desc`, `out`, or buffer with a non-zero
/// count. Then as `weft_mesh_new`: `WEFT_ERR_INVALID_MESH` for an empty mesh, an index out of
/// range (naming the face) or a non-finite or huge coordinate (naming the vertex). On success
/// `*out` receives a new handle to free with `weft_mesh_free`.
#[no_mangle]
pub unsafe extern "C" fn weft_mesh_new_ex(
    desc: *const weft_mesh_desc,
    out: *mut *mut weft_mesh,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let d = *reference(desc, "desc")?;
        values(
            d.vertex_count,
            MAX_VERTICES,
            "desc.vertex_count",
            "vertices",
        )?;
        values(
            d.triangle_count,
            MAX_TRIANGLES,
            "desc.triangle_count",
            "triangles",
        )?;
        let scalar = match d.position_type.0 {
            t if t == weft_scalar_type::F64 as u32 => weft_scalar_type::F64,
            t if t == weft_scalar_type::F32 as u32 => weft_scalar_type::F32,
            t => {
                return Err(Failure::invalid(format!(
                    "desc.position_type {t} is not a weft_scalar_type"
                )))
            }
        };
        let index = match d.index_type.0 {
            t if t == weft_index_type::U32 as u32 => weft_index_type::U32,
            t if t == weft_index_type::U16 as u32 => weft_index_type::U16,
            t => {
                return Err(Failure::invalid(format!(
                    "desc.index_type {t} is not a weft_index_type"
                )))
            }
        };
        let (nv, nt) = (d.vertex_count, d.triangle_count);
        let position = match scalar {
            weft_scalar_type::F64 => Element {
                size: 8,
                name: "double",
            },
            weft_scalar_type::F32 => Element {
                size: 4,
                name: "float",
            },
        };
        let corner = match index {
            weft_index_type::U32 => Element {
                size: 4,
                name: "uint32_t",
            },
            weft_index_type::U16 => Element {
                size: 2,
                name: "uint16_t",
            },
        };
        let ps = Strided::new(
            d.positions,
            d.position_stride,
            nv,
            &position,
            ("position", "positions"),
        )?;
        let is = Strided::new(d.indices, d.index_stride, nt, &corner, ("index", "indices"))?;
        let mut positions =
            crate::fallible::try_with_capacity(nv, "the copy of the mesh positions")?;
        for v in 0..nv {
            positions.push(match scalar {
                weft_scalar_type::F64 => ps.row::<f64, f64>(v, |x| x),
                weft_scalar_type::F32 => ps.row::<f32, f64>(v, f64::from),
            });
        }
        let mut triangles =
            crate::fallible::try_with_capacity(nt, "the copy of the mesh triangles")?;
        for t in 0..nt {
            triangles.push(match index {
                weft_index_type::U32 => is.row::<u32, u32>(t, |i| i),
                weft_index_type::U16 => is.row::<u16, u32>(t, u32::from),
            });
        }
        mesh_out(Mesh::new(positions, triangles)?, out);
        Ok(())
    })
}
