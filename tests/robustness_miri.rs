//! The pure-Rust core under Miri (scripts/miri.sh runs this file with
//! `cargo +nightly miri test --no-default-features --features parallel --test
//! robustness_miri`; it also runs as a normal test).
//! Covered: OBJ/OFF parsing (incl. tobj), array checks, topology and validation, the exact
//! Chebyshev projection (the local step) on a handful of Jacobians, and the C ABI's mesh and
//! constraint functions (pointer checks, output writes, the thread-local last error, the panic
//! boundary). Excluded (see scripts/miri.sh): anything that factors or solves (faer's sparse
//! Cholesky, the LSCM start, Solver::step), and geometry built with rayon, which Miri
//! runs far too slowly to be useful.

use std::ffi::CStr;
use std::ptr::null_mut;
use weft::ffi::*;
use weft::flatten::chebyshev::project;
use weft::{ErrorKind, Mesh};

const SQUARE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.2\nv 5 5 5\nf 1 2 4\nf 1 4 3\n";

#[test]
fn obj_and_off_parsing_and_validation_of_small_meshes() {
    let m = weft::io::read_obj_str(SQUARE).unwrap();
    assert_eq!((m.vertex_count(), m.triangle_count()), (5, 2));
    let r = m.validate();
    assert!(r.is_valid(), "{r}");
    assert_eq!(r.unreferenced_vertices, vec![4]);
    assert_eq!(
        (r.euler_characteristic, r.boundary_loops, r.components),
        (1, 1, 1)
    );
    let off =
        weft::io::read_off_str("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n").unwrap();
    assert_eq!(off.triangle_count(), 2);
    for bad in [
        "",
        "f 1 2\n",
        "v 0 0\n",
        "v 0 0 0\nf 1 2 3\n",
        "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    ] {
        assert_eq!(
            weft::io::read_obj_str(bad).unwrap_err().kind,
            ErrorKind::InvalidMesh,
            "{bad:?}"
        );
    }
    assert!(weft::io::read_off_str("OFF\n3 1\n0 0 0\n").is_err());
}

#[test]
fn validation_finds_each_defect_on_tiny_meshes() {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.5, 0.5, 1.0],
    ];
    let kinds = |t: Vec<[u32; 3]>| {
        let m = Mesh::new(p.clone(), t).unwrap();
        m.validate()
            .problems
            .iter()
            .map(|q| q.kind.name())
            .collect::<Vec<_>>()
    };
    assert!(kinds(vec![[0, 1, 3], [0, 3, 2], [0, 3, 1]]).contains(&"duplicate_face"));
    assert!(kinds(vec![[0, 1, 3], [0, 2, 3]]).contains(&"inconsistent_orientation"));
    assert!(kinds(vec![[0, 1, 3], [0, 3, 2], [0, 3, 4]]).contains(&"non_manifold_edge"));
    assert!(kinds(vec![[0, 0, 3]]).contains(&"repeated_corner"));
    assert!(Mesh::new(p.clone(), vec![[0, 1, 9]]).is_err());
}

#[test]
fn chebyshev_projection_on_a_handful_of_jacobians() {
    let (lo, hi) = (0.01, std::f64::consts::PI - 0.01);
    for b in [
        [1.0, 0.0, 0.0, 1.0],
        [2.0, 0.3, -0.1, 0.5],
        [0.0, 1.0, 1.0, 0.0],
        [1e-8, 0.0, 0.0, 1e-8],
    ] {
        let p = project(&b, f64::NAN, lo, hi);
        assert!(
            p.distance_sq.is_finite() && p.alpha.is_finite(),
            "{b:?}: {p:?}"
        );
        assert!(p.target.iter().all(|x| x.is_finite()));
    }
    let id = project(&[1.0, 0.0, 0.0, 1.0], f64::NAN, lo, hi);
    assert!(id.distance_sq < 1e-20);
}

#[test]
fn c_abi_mesh_and_constraint_calls() {
    let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0];
    let triangles = [0u32, 1, 3, 0, 3, 2];
    unsafe {
        let mut m = null_mut();
        assert_eq!(
            weft_mesh_new(positions.as_ptr(), 4, triangles.as_ptr(), 2, &mut m),
            weft_status::WEFT_OK
        );
        assert_eq!(weft_mesh_validate(m), weft_status::WEFT_OK);
        let mut out = [0.0f64; 12];
        assert_eq!(
            weft_mesh_get_positions(m, out.as_mut_ptr(), 3),
            weft_status::WEFT_ERR_BUFFER_TOO_SMALL
        );
        assert_eq!(
            weft_mesh_get_positions(m, out.as_mut_ptr(), 4),
            weft_status::WEFT_OK
        );
        assert_eq!(out, positions);
        let bad = [0u32, 1, 7];
        let mut m2 = null_mut();
        assert_eq!(
            weft_mesh_new(positions.as_ptr(), 4, bad.as_ptr(), 1, &mut m2),
            weft_status::WEFT_ERR_INVALID_MESH
        );
        let msg = CStr::from_ptr(weft_last_error_message()).to_str().unwrap();
        assert!(msg.contains("face 0") && msg.contains("vertex 7"), "{msg}");
        assert!(m2.is_null());
        assert_eq!(
            weft_mesh_validate(std::ptr::null()),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        let mut c = null_mut();
        assert_eq!(weft_constraints_new(&mut c), weft_status::WEFT_OK);
        assert_eq!(
            weft_constraints_pin_uv(c, 1, f64::NAN, 0.0),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert_eq!(
            weft_constraints_same_u(c, triangles.as_ptr(), 3),
            weft_status::WEFT_OK
        );
        weft_constraints_free(c);
        weft_mesh_free(m);
        weft_mesh_free(null_mut());
        let name = CStr::from_ptr(weft_status_name(RawStatus(99)))
            .to_str()
            .unwrap();
        assert_eq!(name, "WEFT_UNKNOWN_STATUS");
    }
}
