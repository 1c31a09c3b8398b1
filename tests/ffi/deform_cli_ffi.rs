//! `weft deform` end to end, and the `weft_deformer` C ABI called from Rust.

use std::process::Command;
use weft::ffi::*;
use weft::generate::{self, grid_index};

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("weft-deform-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn weft_deform_moves_the_handles_and_keeps_the_uv() {
    let n = 10;
    let (mesh, uv) = generate::plane(n, n, 1.0, 1.0);
    let input = tmp("flat.obj");
    weft::io::write_obj(&input, &mesh, &uv).unwrap();
    let handles = tmp("handles.txt");
    let (a, b, c) = (
        grid_index(n, 0, 0),
        grid_index(n, n, 0),
        grid_index(n, 0, n),
    );
    std::fs::write(
        &handles,
        format!("# vertex x y z\n{a} 0 0 0\n{b} 1 0 0\n\n{c} 0.5 0.8660254037844386 0\n"),
    )
    .unwrap();
    let out = tmp("out.obj");
    let run = Command::new(env!("CARGO_BIN_EXE_weft"))
        .args(["deform", input.to_str().unwrap(), "--handles"])
        .arg(&handles)
        .args(["--gravity", "0,0,-1", "--iters", "300", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(stderr.contains("iterations"), "{stderr}");
    let (deformed, uv_out) = weft::io::read_obj_with_uv(&out).unwrap();
    assert_eq!(uv_out.unwrap(), uv);
    assert_eq!(deformed.triangles(), mesh.triangles());
    let p = deformed.positions();
    assert_eq!(p[c as usize], [0.5, 0.8660254037844386, 0.0]);
    assert!(
        p.iter().any(|q| q[2] < -1e-3),
        "gravity should sag the free corner"
    );

    // A bad handle line names the line; an out-of-range vertex names the vertex.
    std::fs::write(&handles, "0 1 2\n").unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_weft"))
        .args(["deform", input.to_str().unwrap(), "--handles"])
        .arg(&handles)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("line 1"));
    std::fs::write(&handles, "999 1 2 3\n").unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_weft"))
        .args(["deform", input.to_str().unwrap(), "--handles"])
        .arg(&handles)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("vertex 999"));
}

#[test]
fn the_c_deformer_shears_a_square_and_reports_stretch_and_shear() {
    let n = 8;
    let (mesh, uv) = generate::plane(n, n, 1.0, 1.0);
    let pos: Vec<f64> = mesh.positions().iter().flatten().copied().collect();
    let tri: Vec<u32> = mesh.triangles().iter().flatten().copied().collect();
    let flat_uv: Vec<f64> = uv.iter().flatten().copied().collect();
    unsafe {
        let mut m = std::ptr::null_mut();
        assert_eq!(
            weft_mesh_new(
                pos.as_ptr(),
                mesh.vertex_count(),
                tri.as_ptr(),
                mesh.triangle_count(),
                &mut m
            ),
            weft_status::WEFT_OK
        );
        let mut options = weft_deformer_options_default();
        assert_eq!(options.max_iterations, 200);
        options.tolerance = 1e-9;
        let mut d = std::ptr::null_mut();
        assert_eq!(
            weft_deformer_new(m, flat_uv.as_ptr(), mesh.vertex_count(), &options, &mut d),
            weft_status::WEFT_OK
        );
        let pulled = grid_index(n, 0, n);
        let vs = [grid_index(n, 0, 0), grid_index(n, n, 0), pulled];
        let ts = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        assert_eq!(
            weft_deformer_set_handles(d, vs.as_ptr(), ts.as_ptr(), 3),
            weft_status::WEFT_OK
        );
        let mut report = weft_deform_report::default();
        for k in 1..=30 {
            let a = (90.0 - k as f64).to_radians();
            let t = [a.cos(), a.sin(), 0.0];
            assert_eq!(
                weft_deformer_move_handles(d, &pulled, t.as_ptr(), 1),
                weft_status::WEFT_OK
            );
            assert_eq!(weft_deformer_step(d, 20, &mut report), weft_status::WEFT_OK);
        }
        assert_eq!(weft_deformer_deform(d, &mut report), weft_status::WEFT_OK);
        let f = weft_deformer_triangle_count(d);
        let mut stretch = vec![0.0; 2 * f];
        let mut shear = vec![0.0; f];
        assert_eq!(
            weft_deformer_face_stretch(d, stretch.as_mut_ptr(), f),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_deformer_shear_angles(d, shear.as_mut_ptr(), f),
            weft_status::WEFT_OK
        );
        let mean_err = stretch.iter().map(|s| (s - 1.0).abs()).sum::<f64>() / stretch.len() as f64;
        let mean_shear = shear.iter().sum::<f64>() / f as f64;
        assert!(mean_err < 1e-3, "{mean_err}");
        assert!((mean_shear - 30.0).abs() < 0.5, "{mean_shear}");
        // Short buffers and non-handles are errors that write nothing.
        let mut small = vec![7.0; 3];
        assert_eq!(
            weft_deformer_get_positions(d, small.as_mut_ptr(), 1),
            weft_status::WEFT_ERR_BUFFER_TOO_SMALL
        );
        assert_eq!(small, vec![7.0; 3]);
        let not_a_handle = grid_index(n, n, n);
        assert_eq!(
            weft_deformer_move_handles(d, &not_a_handle, ts.as_ptr(), 1),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        let c = [0.5, 0.5, -0.2];
        assert_eq!(
            weft_deformer_add_sphere(d, c.as_ptr(), 0.0),
            weft_status::WEFT_ERR_INVALID_ARGUMENT
        );
        let mut x = vec![0.0; 3 * mesh.vertex_count()];
        assert_eq!(
            weft_deformer_get_positions(d, x.as_mut_ptr(), mesh.vertex_count()),
            weft_status::WEFT_OK
        );
        assert_eq!(
            &x[3 * pulled as usize..3 * pulled as usize + 2],
            &[60f64.to_radians().cos(), 60f64.to_radians().sin()]
        );
        weft_deformer_free(d);
        weft_deformer_free(std::ptr::null_mut());
        weft_mesh_free(m);
    }
}
