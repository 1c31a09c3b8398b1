//! `weft_mesh_new_ex` from Rust: float positions interleaved with other vertex data and
//! 16-bit indices with a pad per face give the mesh, and the flattening, of `weft_mesh_new`
//! on the same values converted, bit for bit; the desc's checks name the field.

use crate::ffi_common::last_error;
use std::ffi::c_void;
use std::ptr::{null, null_mut};
use weft::ffi::*;

/// A host vertex: position, normal, texture coordinate (the normal and uv are never read).
#[repr(C)]
#[derive(Clone, Copy)]
struct HostVertex {
    position: [f32; 3],
    normal: [f32; 3],
    uv: [f32; 2],
}

/// The flattened uv of `mesh` after 25 iterations, bit patterns.
unsafe fn flattened(mesh: *const weft_mesh) -> Vec<u64> {
    let mut options = weft_solver_options_default();
    options.max_iterations = 25;
    let mut s = null_mut();
    assert_eq!(
        weft_solver_new(mesh, null(), &options, &mut s),
        weft_status::WEFT_OK,
        "{}",
        last_error()
    );
    assert_eq!(weft_solver_flatten(s, null_mut()), weft_status::WEFT_OK);
    let n = weft_solver_vertex_count(s);
    let mut uv = vec![0.0; 2 * n];
    assert_eq!(
        weft_solver_get_uv(s, uv.as_mut_ptr(), n),
        weft_status::WEFT_OK
    );
    weft_solver_free(s);
    uv.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn float_strided_u16_input_is_weft_mesh_new_bit_for_bit() {
    let mesh = weft::generate::saddle(12, 2.0, 0.3);
    let vertices: Vec<HostVertex> = mesh
        .positions()
        .iter()
        .map(|p| HostVertex {
            position: p.map(|x| x as f32),
            normal: [f32::NAN; 3],
            uv: [f32::NAN; 2],
        })
        .collect();
    let faces: Vec<[u16; 4]> = mesh
        .triangles()
        .iter()
        .map(|t| [t[0] as u16, t[1] as u16, t[2] as u16, u16::MAX])
        .collect();
    let converted: Vec<f64> = vertices
        .iter()
        .flat_map(|v| v.position.map(f64::from))
        .collect();
    let indices: Vec<u32> = mesh.triangles().iter().flatten().copied().collect();
    let desc = weft_mesh_desc {
        positions: vertices.as_ptr().cast::<c_void>(),
        position_type: RawScalarType(weft_scalar_type::F32 as u32),
        position_stride: std::mem::size_of::<HostVertex>(),
        vertex_count: vertices.len(),
        indices: faces.as_ptr().cast::<c_void>(),
        index_type: RawIndexType(weft_index_type::U16 as u32),
        index_stride: std::mem::size_of::<[u16; 4]>(),
        triangle_count: faces.len(),
    };
    unsafe {
        let (mut ex, mut plain) = (null_mut(), null_mut());
        assert_eq!(
            weft_mesh_new_ex(&desc, &mut ex),
            weft_status::WEFT_OK,
            "{}",
            last_error()
        );
        assert_eq!(
            weft_mesh_new(
                converted.as_ptr(),
                vertices.len(),
                indices.as_ptr(),
                faces.len(),
                &mut plain
            ),
            weft_status::WEFT_OK
        );
        let n = vertices.len();
        let (mut pa, mut pb) = (vec![0.0; 3 * n], vec![1.0; 3 * n]);
        assert_eq!(
            weft_mesh_get_positions(ex, pa.as_mut_ptr(), n),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_mesh_get_positions(plain, pb.as_mut_ptr(), n),
            weft_status::WEFT_OK
        );
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&pa), bits(&pb), "the positions differ");
        let (mut ta, mut tb) = (vec![0u32; 3 * faces.len()], vec![1u32; 3 * faces.len()]);
        assert_eq!(
            weft_mesh_get_triangles(ex, ta.as_mut_ptr(), faces.len()),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_mesh_get_triangles(plain, tb.as_mut_ptr(), faces.len()),
            weft_status::WEFT_OK
        );
        assert_eq!(ta, tb, "the triangles differ");
        assert_eq!(ta, indices);
        assert_eq!(flattened(ex), flattened(plain), "the flattenings differ");
        weft_mesh_free(ex);
        weft_mesh_free(plain);
    }
}

#[test]
fn bad_descs_name_the_field_and_read_nothing() {
    let p = [0.0f64, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let t = [0u32, 1, 2];
    let good = weft_mesh_desc {
        positions: p.as_ptr().cast(),
        position_type: RawScalarType(0),
        position_stride: 0,
        vertex_count: 3,
        indices: t.as_ptr().cast(),
        index_type: RawIndexType(0),
        index_stride: 0,
        triangle_count: 1,
    };
    let cases: [(weft_mesh_desc, &str); 5] = [
        (
            weft_mesh_desc {
                position_stride: 16,
                ..good
            },
            "desc.position_stride 16 is below one row of 3 double (24 bytes)",
        ),
        (
            weft_mesh_desc {
                position_stride: 28,
                ..good
            },
            "desc.position_stride 28 is not a multiple of 8",
        ),
        (
            weft_mesh_desc {
                position_type: RawScalarType(2),
                ..good
            },
            "desc.position_type 2 is not a weft_scalar_type",
        ),
        (
            weft_mesh_desc {
                // Never dereferenced: the extent check comes first.
                positions: 8 as *const c_void,
                vertex_count: 1 << 31,
                position_stride: 1 << 40,
                ..good
            },
            "exceed the address space",
        ),
        (
            weft_mesh_desc {
                indices: (t.as_ptr() as usize + 2) as *const c_void,
                ..good
            },
            "desc.indices is not aligned to 4 bytes",
        ),
    ];
    unsafe {
        let mut m = null_mut();
        assert_eq!(weft_mesh_new_ex(&good, &mut m), weft_status::WEFT_OK);
        weft_mesh_free(m);
        for (desc, needle) in cases {
            let mut m = null_mut();
            assert_eq!(
                weft_mesh_new_ex(&desc, &mut m),
                weft_status::WEFT_ERR_INVALID_ARGUMENT,
                "{needle}"
            );
            assert!(last_error().contains(needle), "{}", last_error());
            assert!(m.is_null());
        }
    }
}
