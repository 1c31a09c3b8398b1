//! Garments through the C ABI: the bodice solved by the handle equals the Rust API's bit for
//! bit; bad seams and calls out of order get statuses naming the problem and leave the
//! outputs untouched.

use crate::ffi_common::{c_mesh, last_error};
use std::ptr::{null, null_mut};
use weft::ffi::*;
use weft::garment::{Garment, GarmentOptions};
use weft::generate;

const NX: usize = 10;
const NY: usize = 14;

fn column(i: usize) -> Vec<u32> {
    (0..=NY).map(|j| generate::grid_index(NX, i, j)).collect()
}

#[test]
fn garment_handle_matches_the_rust_api() {
    let [front, back] = generate::bodice_tube(NX, NY);
    let grain = [0.0, 1.0, 0.0];
    let mut rust = Garment::new();
    for (name, mesh) in [("front", &front), ("back", &back)] {
        rust.add_piece(
            name,
            mesh.clone(),
            Some(weft::Grain {
                direction: grain,
                at_vertex: None,
            }),
        );
    }
    rust.pieces[1].shrinkage = Some([3.0, 1.0]);
    rust.add_seam((0, &column(NX)), (1, &column(0)), false);
    rust.add_seam((1, &column(NX)), (0, &column(0)), false);
    let want = rust.solve(&GarmentOptions::default()).unwrap();

    let mut g = null_mut();
    unsafe {
        assert_eq!(weft_garment_new(&mut g), weft_status::WEFT_OK);
        let mut uv = vec![7.0; 2 * front.vertex_count()];
        // Not solved yet: the output stays untouched.
        assert_eq!(
            weft_garment_get_uv(g, 0, uv.as_mut_ptr(), front.vertex_count()),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(last_error().contains("not solved"), "{}", last_error());
        assert!(uv.iter().all(|&x| x == 7.0));
        for (k, (name, mesh)) in [(c"front", &front), (c"back", &back)]
            .into_iter()
            .enumerate()
        {
            let m = c_mesh(mesh);
            let mut index = usize::MAX;
            let s = weft_garment_add_piece(g, name.as_ptr(), m, grain.as_ptr(), -1, &mut index);
            assert_eq!(s, weft_status::WEFT_OK, "{}", last_error());
            assert_eq!(index, k);
            weft_mesh_free(m);
        }
        assert_eq!(
            weft_garment_set_shrinkage(g, 1, 3.0, 1.0),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_garment_set_shrinkage(g, 5, 3.0, 1.0),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        let mut seam = usize::MAX;
        for (a, av, b, bv) in [(0, column(NX), 1, column(0)), (1, column(NX), 0, column(0))] {
            let s = weft_garment_add_seam(
                g,
                a,
                av.as_ptr(),
                av.len(),
                b,
                bv.as_ptr(),
                bv.len(),
                0,
                &mut seam,
            );
            assert_eq!(s, weft_status::WEFT_OK);
        }
        assert_eq!(seam, 1);
        assert_eq!(
            weft_garment_solve(g),
            weft_status::WEFT_OK,
            "{}",
            last_error()
        );
        for (k, p) in want.pieces.iter().enumerate() {
            let mut uv = vec![0.0; 2 * p.uv.len()];
            // Too small a buffer is refused.
            assert_eq!(
                weft_garment_get_uv(g, k, uv.as_mut_ptr(), p.uv.len() - 1),
                weft_status::WEFT_ERR_BUFFER_TOO_SMALL
            );
            assert_eq!(
                weft_garment_get_uv(g, k, uv.as_mut_ptr(), p.uv.len()),
                weft_status::WEFT_OK
            );
            let expect: Vec<f64> = p.uv.iter().flatten().copied().collect();
            assert_eq!(uv, expect, "piece {k}");
        }
        for (k, r) in want.seams.iter().enumerate() {
            let mut got = weft_seam_report::default();
            assert_eq!(
                weft_garment_seam_report(g, k, &mut got),
                weft_status::WEFT_OK
            );
            assert_eq!(got.uv_length_a, r.uv_length_a);
            assert_eq!(got.uv_length_b, r.uv_length_b);
            assert_eq!(got.difference, r.difference);
            assert_eq!(got.cut_length_a, r.cut_length_a);
            assert!(got.relative_difference <= 1e-3);
        }
        let mut got = weft_seam_report::default();
        assert_eq!(
            weft_garment_seam_report(g, 2, &mut got),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(
            last_error().contains("seam 2 is out of range"),
            "{}",
            last_error()
        );
        assert_eq!(got, weft_seam_report::default());
        // A seam that is no edge path: solve refuses it naming the seam, piece and vertices.
        let bad = [0u32, 2];
        let s = weft_garment_add_seam(g, 0, bad.as_ptr(), 2, 1, bad.as_ptr(), 2, 0, &mut seam);
        assert_eq!(s, weft_status::WEFT_OK);
        assert_eq!(
            weft_garment_solve(g),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        let e = last_error();
        assert!(
            e.contains(
                "seam \"seam 2\" side a (piece \"front\") is not an edge path: vertices 0 and 2"
            ),
            "{e}"
        );
        // The failed solve dropped the old solution.
        assert_eq!(
            weft_garment_seam_report(g, 0, &mut got),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        let mut index = 0;
        assert_eq!(
            weft_garment_add_piece(g, null(), null(), null(), -1, &mut index),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        weft_garment_free(g);
        weft_garment_free(null_mut());
    }
}
