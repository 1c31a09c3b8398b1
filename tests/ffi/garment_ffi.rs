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

/// `weft_garment_solve_with` with options set in the C struct equals the Rust API with the
/// same `GarmentOptions`, bit for bit, and the reports carry the Rust solution's numbers.
#[test]
fn garment_options_and_reports_match_the_rust_api() {
    let [front, back] = generate::bodice_tube(NX, NY);
    let grain = [0.0, 1.0, 0.0];
    let mut rust = Garment::new();
    for (name, mesh) in [("front", &front), ("back", &back)] {
        let g = weft::Grain {
            direction: grain,
            at_vertex: None,
        };
        rust.add_piece(name, mesh.clone(), Some(g));
    }
    rust.add_seam((0, &column(NX)), (1, &column(0)), false);
    rust.add_seam((1, &column(NX)), (0, &column(0)), false);
    let mut options = GarmentOptions::default();
    options.solver.shear_limit_deg = 75.0;
    options.max_balance = 8.0;
    options.newton_iterations = 5;
    let want = rust.solve(&options).unwrap();

    let mut g = null_mut();
    unsafe {
        assert_eq!(weft_garment_new(&mut g), weft_status::WEFT_OK);
        for (name, mesh) in [(c"front", &front), (c"back", &back)] {
            let m = c_mesh(mesh);
            let mut index = 0;
            let s = weft_garment_add_piece(g, name.as_ptr(), m, grain.as_ptr(), -1, &mut index);
            assert_eq!(s, weft_status::WEFT_OK, "{}", last_error());
            weft_mesh_free(m);
        }
        let mut seam = 0;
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
        let mut o = weft_garment_options_default();
        o.shear_limit_deg = 75.0;
        o.max_balance = 8.0;
        o.newton_iterations = 5;
        let mut report = weft_garment_report::default();
        let s = weft_garment_solve_with(g, &o, &mut report);
        assert_eq!(s, weft_status::WEFT_OK, "{}", last_error());
        assert_eq!(report.iterations, want.iterations);
        assert_eq!(report.newton_iterations, want.newton_iterations);
        assert_eq!(report.converged, want.converged);
        assert_eq!(report.max_seam_mismatch, want.max_seam_mismatch);
        assert_eq!(Some(&report.objective), want.objective_history.last());
        for (k, p) in want.pieces.iter().enumerate() {
            let mut uv = vec![0.0; 2 * p.uv.len()];
            assert_eq!(
                weft_garment_get_uv(g, k, uv.as_mut_ptr(), p.uv.len()),
                weft_status::WEFT_OK
            );
            let expect: Vec<f64> = p.uv.iter().flatten().copied().collect();
            assert_eq!(uv, expect, "piece {k}");
            let mut r = weft_piece_report::default();
            assert_eq!(
                weft_garment_piece_report(g, k, &mut r),
                weft_status::WEFT_OK
            );
            assert_eq!(r.error_avg, p.error.error_avg);
            assert_eq!(r.max_shear_deg, p.error.max_shear_deg);
            assert_eq!(r.flipped, p.error.flipped);
            assert_eq!(r.overlaps, p.error.overlaps);
            assert_eq!(r.separate_error_avg, p.separate_error.error_avg);
            assert_eq!(r.separate_iterations, p.separate_report.iterations);
            let grain = p.grain.as_ref().unwrap();
            assert!(r.has_grain);
            assert_eq!(r.grain_angle_deg, grain.angle_deg);
            assert_eq!(r.grain_vertex, grain.vertex);
        }
        // A bad field: named, the garment left unsolved, the report untouched.
        o.max_balance = f64::INFINITY;
        let mut untouched = weft_garment_report::default();
        assert_eq!(
            weft_garment_solve_with(g, &o, &mut untouched),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(
            last_error().starts_with("options.max_balance: "),
            "{}",
            last_error()
        );
        assert_eq!(untouched, weft_garment_report::default());
        let mut r = weft_piece_report::default();
        assert_eq!(
            weft_garment_piece_report(g, 0, &mut r),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        assert!(last_error().contains("not solved"), "{}", last_error());
        weft_garment_free(g);
    }
}
