//! Pattern output through the C ABI (src/ffi/export.rs, src/ffi/outline.rs): the SVG, DXF
//! and OBJ bytes equal what the CLI writes for the same piece and options, from a file and
//! from a buffer, over a solver and over a uv array; the getter protocol with the `_count`
//! functions; the outline,
//! the seam allowance and the boundary report against analytic values.

use crate::ffi_common::{c_mesh, last_error};
use std::ffi::{c_char, CString};
use std::path::PathBuf;
use std::process::Command;
use std::ptr::{null, null_mut};
use weft::ffi::*;
use weft::generate::{self, grid_index};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("weft-export-ffi-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn c_path(p: &std::path::Path) -> CString {
    CString::new(p.to_str().unwrap()).unwrap()
}

/// A C solver of `mesh` flattened with the defaults.
fn flattened(mesh: *const weft_mesh) -> *mut weft_solver {
    let mut solver = null_mut();
    unsafe {
        assert_eq!(
            weft_solver_new(mesh, null(), null(), &mut solver),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_solver_flatten(solver, null_mut()),
            weft_status::WEFT_OK
        );
    }
    solver
}

fn solver_uv(solver: *const weft_solver) -> Vec<f64> {
    let n = unsafe { weft_solver_vertex_count(solver) };
    let mut uv = vec![0.0; 2 * n];
    assert_eq!(
        unsafe { weft_solver_get_uv(solver, uv.as_mut_ptr(), n) },
        weft_status::WEFT_OK
    );
    uv
}

/// A text read back through its `_count` function, the size query and a buffer of exactly
/// the count.
fn buffered(
    count: impl Fn(*mut usize) -> weft_status,
    call: impl Fn(*mut c_char, usize) -> weft_status,
) -> String {
    let mut needed = 0usize;
    assert_eq!(count(&mut needed), weft_status::WEFT_OK, "{}", last_error());
    assert_eq!(
        call(null_mut(), 0),
        weft_status::WEFT_OK,
        "{}",
        last_error()
    );
    let mut buf = vec![0x55u8; needed];
    assert_eq!(call(buf.as_mut_ptr().cast(), needed), weft_status::WEFT_OK);
    assert_eq!(buf[needed - 1], 0, "NUL-terminated");
    buf.pop();
    String::from_utf8(buf).unwrap()
}

/// The CLI's flags and the same options for C.
struct Case {
    flags: Vec<&'static str>,
    options: weft_export_options,
}

fn cases(name: &CString) -> Vec<Case> {
    let d = weft_export_options_default();
    vec![
        Case {
            flags: vec![],
            options: d,
        },
        Case {
            flags: vec![
                "--astm",
                "--seam-allowance",
                "0.125",
                "--isolines",
                "0.25",
                "--units",
                "cm",
                "--scale",
                "10",
                "--name",
                "Front panel",
            ],
            options: weft_export_options {
                astm: true,
                seam_allowance: 0.125,
                isoline_spacing: 0.25,
                units: WEFT_UNITS_CM,
                scale: 10.0,
                name: name.as_ptr(),
                ..d
            },
        },
        Case {
            flags: vec![
                "--dxf-flavor",
                "openscad",
                "--svg-flavor",
                "cad",
                "--seam-allowance",
                "0.2",
                "--units",
                "in",
            ],
            options: weft_export_options {
                dxf_flavor: WEFT_DXF_FLAVOR_OPENSCAD,
                svg_flavor: WEFT_SVG_FLAVOR_CAD,
                seam_allowance: 0.2,
                units: WEFT_UNITS_IN,
                ..d
            },
        },
        Case {
            flags: vec!["--isolines", "0.3", "--name", "Front panel"],
            options: weft_export_options {
                isoline_spacing: 0.3,
                name: name.as_ptr(),
                ..d
            },
        },
    ]
}

#[test]
fn svg_and_dxf_from_c_are_the_bytes_the_cli_writes() {
    let mesh = generate::saddle(10, 2.0, 0.4);
    let m = c_mesh(&mesh);
    let solver = flattened(m);
    let uv = solver_uv(solver);
    let rows: Vec<[f64; 2]> = uv.chunks_exact(2).map(|r| [r[0], r[1]]).collect();
    let input = tmp("saddle_flat.obj");
    weft::io::write_obj(&input, &mesh, &rows).unwrap();
    let name = CString::new("Front panel").unwrap();
    let n = mesh.vertex_count();
    for (k, case) in cases(&name).iter().enumerate() {
        let (svg, dxf) = (tmp(&format!("cli{k}.svg")), tmp(&format!("cli{k}.dxf")));
        let run = Command::new(env!("CARGO_BIN_EXE_weft"))
            .arg("export")
            .arg(&input)
            .arg("--svg")
            .arg(&svg)
            .arg("--dxf")
            .arg(&dxf)
            .args(&case.flags)
            .arg("-q")
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let cli_svg = std::fs::read_to_string(&svg).unwrap();
        let cli_dxf = std::fs::read_to_string(&dxf).unwrap();
        let o = &case.options;
        // To files, over the solver and over the uv array.
        let (c_svg, c_dxf) = (tmp(&format!("c{k}.svg")), tmp(&format!("c{k}.dxf")));
        let (u_svg, u_dxf) = (tmp(&format!("u{k}.svg")), tmp(&format!("u{k}.dxf")));
        unsafe {
            assert_eq!(
                weft_export_svg(solver, o, c_path(&c_svg).as_ptr()),
                weft_status::WEFT_OK,
                "{}",
                last_error()
            );
            assert_eq!(
                weft_export_dxf(solver, o, c_path(&c_dxf).as_ptr()),
                weft_status::WEFT_OK,
                "{}",
                last_error()
            );
            assert_eq!(
                weft_export_svg_uv(m, uv.as_ptr(), n, o, c_path(&u_svg).as_ptr()),
                weft_status::WEFT_OK
            );
            assert_eq!(
                weft_export_dxf_uv(m, uv.as_ptr(), n, o, c_path(&u_dxf).as_ptr()),
                weft_status::WEFT_OK
            );
        }
        for (path, expected) in [
            (&c_svg, &cli_svg),
            (&u_svg, &cli_svg),
            (&c_dxf, &cli_dxf),
            (&u_dxf, &cli_dxf),
        ] {
            assert!(
                std::fs::read_to_string(path).unwrap() == *expected,
                "case {k}: {} differs from the CLI's output",
                path.display()
            );
        }
        // Into buffers.
        let svg_b = buffered(
            |nd| unsafe { weft_export_svg_count(solver, o, nd) },
            |b, c| unsafe { weft_export_svg_to_buffer(solver, o, b, c) },
        );
        let dxf_b = buffered(
            |nd| unsafe { weft_export_dxf_count(solver, o, nd) },
            |b, c| unsafe { weft_export_dxf_to_buffer(solver, o, b, c) },
        );
        let svg_u = buffered(
            |nd| unsafe { weft_export_svg_uv_count(m, uv.as_ptr(), n, o, nd) },
            |b, c| unsafe { weft_export_svg_uv_to_buffer(m, uv.as_ptr(), n, o, b, c) },
        );
        let dxf_u = buffered(
            |nd| unsafe { weft_export_dxf_uv_count(m, uv.as_ptr(), n, o, nd) },
            |b, c| unsafe { weft_export_dxf_uv_to_buffer(m, uv.as_ptr(), n, o, b, c) },
        );
        assert!(svg_b == cli_svg && svg_u == cli_svg, "case {k}: SVG buffer");
        assert!(dxf_b == cli_dxf && dxf_u == cli_dxf, "case {k}: DXF buffer");
    }
    // The ASTM case holds the ASTM layers and the piece name; the plain one named layers.
    let astm = std::fs::read_to_string(tmp("c1.dxf")).unwrap();
    for layer in ["\n  8\n1\n", "\n  8\n7\n", "\n  8\n8\n", "\n  8\n14\n"] {
        assert!(astm.contains(layer), "{layer:?}");
    }
    assert!(astm.contains("Piece Name: Front panel") && astm.contains("$INSUNITS\n 70\n5\n"));
    let plain = std::fs::read_to_string(tmp("c0.dxf")).unwrap();
    assert!(plain.contains("CUT_LINE") && !plain.contains("POLYLINE\n  8\nSEW_LINE"));
    unsafe {
        weft_solver_free(solver);
        weft_mesh_free(m);
    }
}

#[test]
fn obj_from_c_is_the_file_weft_flatten_writes() {
    let mesh = generate::saddle(8, 2.0, 0.3);
    let input = tmp("saddle.obj");
    let zeros = vec![[0.0, 0.0]; mesh.vertex_count()];
    // An OBJ with v and f only (the vt lines are dropped).
    let text = weft::io::obj::to_obj_string(&mesh, &zeros).unwrap();
    let plain: String = text
        .lines()
        .filter(|l| !l.starts_with("vt"))
        .map(|l| {
            if let Some(rest) = l.strip_prefix("f ") {
                let ids: Vec<&str> = rest
                    .split(' ')
                    .map(|c| c.split('/').next().unwrap())
                    .collect();
                format!("f {}\n", ids.join(" "))
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    std::fs::write(&input, plain).unwrap();
    let cli = tmp("saddle_cli.obj");
    let run = Command::new(env!("CARGO_BIN_EXE_weft"))
        .arg("flatten")
        .arg(&input)
        .arg("-o")
        .arg(&cli)
        .arg("-q")
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let cli_text = std::fs::read_to_string(&cli).unwrap();
    let m = c_mesh(&mesh);
    let solver = flattened(m);
    let uv = solver_uv(solver);
    let (a, b) = (tmp("c.obj"), tmp("u.obj"));
    unsafe {
        assert_eq!(
            weft_export_obj(solver, c_path(&a).as_ptr()),
            weft_status::WEFT_OK
        );
        assert_eq!(
            weft_export_obj_uv(m, uv.as_ptr(), mesh.vertex_count(), c_path(&b).as_ptr()),
            weft_status::WEFT_OK
        );
    }
    assert!(
        std::fs::read_to_string(&a).unwrap() == cli_text,
        "solver OBJ"
    );
    assert!(std::fs::read_to_string(&b).unwrap() == cli_text, "uv OBJ");
    let nv = mesh.vertex_count();
    let from_buffer = buffered(
        |nd| unsafe { weft_export_obj_count(solver, nd) },
        |p, c| unsafe { weft_export_obj_to_buffer(solver, p, c) },
    );
    let from_uv = buffered(
        |nd| unsafe { weft_export_obj_uv_count(m, uv.as_ptr(), nv, nd) },
        |p, c| unsafe { weft_export_obj_uv_to_buffer(m, uv.as_ptr(), nv, p, c) },
    );
    assert!(from_buffer == cli_text && from_uv == cli_text);
    unsafe {
        weft_solver_free(solver);
        weft_mesh_free(m);
    }
}

#[test]
fn buffers_follow_the_size_query_protocol() {
    let (mesh, uv) = generate::plane(4, 3, 40.0, 30.0);
    let m = c_mesh(&mesh);
    let uv: Vec<f64> = uv.iter().flatten().copied().collect();
    let n = mesh.vertex_count();
    let mut needed = 0usize;
    unsafe {
        assert_eq!(
            weft_export_svg_uv_count(m, uv.as_ptr(), n, null(), &mut needed),
            weft_status::WEFT_OK
        );
        assert!(needed > 100);
        assert_eq!(
            weft_export_svg_uv_to_buffer(m, uv.as_ptr(), n, null(), null_mut(), 0),
            weft_status::WEFT_OK,
            "(NULL, 0) is the size query"
        );
        // One byte short: refused, the message gives the size and the count function, the
        // buffer is untouched.
        let mut buf = vec![0x55u8; needed + 4];
        let s = weft_export_svg_uv_to_buffer(
            m,
            uv.as_ptr(),
            n,
            null(),
            buf.as_mut_ptr().cast(),
            needed - 1,
        );
        assert_eq!(s, weft_status::WEFT_ERR_BUFFER_TOO_SMALL);
        let msg = last_error();
        assert!(
            msg.contains(&format!("{needed} are needed"))
                && msg.contains("weft_export_svg_uv_count"),
            "{msg}"
        );
        assert!(buf.iter().all(|&b| b == 0x55));
        // A longer buffer: the text and its NUL, the rest untouched.
        let s = weft_export_svg_uv_to_buffer(
            m,
            uv.as_ptr(),
            n,
            null(),
            buf.as_mut_ptr().cast(),
            needed + 4,
        );
        assert_eq!(s, weft_status::WEFT_OK);
        assert_eq!(buf[needed - 1], 0);
        assert!(buf[needed..].iter().all(|&b| b == 0x55));
        // A capacity without a buffer, no `count`: NULL arguments.
        let s = weft_export_svg_uv_to_buffer(m, uv.as_ptr(), n, null(), null_mut(), 10);
        assert_eq!(s, weft_status::WEFT_ERR_NULL_ARGUMENT);
        assert!(last_error().contains("buffer"));
        let s = weft_export_svg_uv_count(m, uv.as_ptr(), n, null(), null_mut());
        assert_eq!(s, weft_status::WEFT_ERR_NULL_ARGUMENT);
        assert!(last_error().contains("count"));
        // The size of the text is what the Rust writer makes, plus the NUL.
        let piece = weft::Piece::new(
            &mesh,
            &uv.chunks_exact(2).map(|r| [r[0], r[1]]).collect::<Vec<_>>(),
            &weft::PieceOptions::default(),
        )
        .unwrap();
        let text = weft::export::pattern_svg(&piece, &weft::export::SvgOptions::default()).unwrap();
        assert_eq!(needed, text.len() + 1);
        weft_mesh_free(m);
    }
}

#[test]
fn bad_options_and_inputs_get_specific_statuses() {
    let (mesh, uv) = generate::plane(4, 3, 40.0, 30.0);
    let m = c_mesh(&mesh);
    let mut uv: Vec<f64> = uv.iter().flatten().copied().collect();
    let n = mesh.vertex_count();
    let d = weft_export_options_default();
    let bad_name = [0xffu8, 0xfe, 0];
    let empty = CString::new("  ").unwrap();
    let checks: Vec<(weft_export_options, &str)> = vec![
        (weft_export_options { units: 7, ..d }, "options.units 7"),
        (
            weft_export_options { dxf_flavor: 9, ..d },
            "options.dxf_flavor 9",
        ),
        (
            weft_export_options { svg_flavor: 4, ..d },
            "options.svg_flavor 4",
        ),
        (
            weft_export_options {
                astm: true,
                dxf_flavor: WEFT_DXF_FLAVOR_OPENSCAD,
                ..d
            },
            "contradicts",
        ),
        (weft_export_options { scale: -1.0, ..d }, "scale"),
        (
            weft_export_options {
                seam_allowance: -2.0,
                ..d
            },
            "seam allowance",
        ),
        (
            weft_export_options {
                isoline_spacing: f64::NAN,
                ..d
            },
            "spacing",
        ),
        (
            weft_export_options {
                name: bad_name.as_ptr().cast(),
                ..d
            },
            "UTF-8",
        ),
        (
            weft_export_options {
                name: empty.as_ptr(),
                ..d
            },
            "name is empty",
        ),
    ];
    let mut needed = 0usize;
    for (o, needle) in &checks {
        let s = unsafe { weft_export_dxf_uv_to_buffer(m, uv.as_ptr(), n, o, null_mut(), 0) };
        assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT, "{needle}");
        assert!(last_error().contains(needle), "{needle}: {}", last_error());
        let s = unsafe { weft_export_dxf_uv_count(m, uv.as_ptr(), n, o, &mut needed) };
        assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT, "{needle}");
        assert!(last_error().contains(needle), "{needle}: {}", last_error());
    }
    // A non-finite uv names its vertex; a short uv array is refused.
    uv[2 * 5 + 1] = f64::INFINITY;
    let s = unsafe { weft_export_svg_uv_count(m, uv.as_ptr(), n, &d, &mut needed) };
    assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
    assert!(last_error().contains("vertex 5"), "{}", last_error());
    let s = unsafe { weft_export_obj_uv_to_buffer(m, uv.as_ptr(), n - 1, null_mut(), 0) };
    assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
    // A solver without a uv yet; an unwritable path (the old file stays).
    let mut solver = null_mut();
    unsafe {
        assert_eq!(
            weft_solver_new(m, null(), null(), &mut solver),
            weft_status::WEFT_OK
        );
        let s = weft_export_svg_to_buffer(solver, &d, null_mut(), 0);
        assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
        assert!(last_error().contains("no uv yet"));
        weft_solver_flatten(solver, null_mut());
        let missing = tmp("no-such-folder").join("p.svg");
        let s = weft_export_svg(solver, &d, c_path(&missing).as_ptr());
        assert_eq!(s, weft_status::WEFT_ERR_IO);
        assert!(last_error().contains("no-such-folder"), "{}", last_error());
        assert_eq!(
            weft_export_svg(solver, &d, null()),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        weft_solver_free(solver);
        weft_mesh_free(m);
    }
    // A closed surface has no outline.
    let closed = weft::Mesh::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
    )
    .unwrap();
    let c = c_mesh(&closed);
    let zeros = [0.0f64; 8];
    let s = unsafe { weft_export_dxf_uv_count(c, zeros.as_ptr(), 4, &d, &mut needed) };
    assert_eq!(s, weft_status::WEFT_ERR_NOT_DISK);
    unsafe { weft_mesh_free(c) };
}

#[test]
fn outline_and_seam_allowance_match_the_library_and_the_geometry() {
    let (mesh, uv) = generate::plane(8, 6, 80.0, 60.0);
    let m = c_mesh(&mesh);
    let flat: Vec<f64> = uv.iter().flatten().copied().collect();
    let n = mesh.vertex_count();
    let mut needed = 0usize;
    unsafe {
        assert_eq!(
            weft_outline_uv_count(m, flat.as_ptr(), n, &mut needed),
            weft_status::WEFT_OK
        );
        assert_eq!(needed, 2 * (8 + 6));
        let mut vertices = vec![0u32; needed];
        let mut points = vec![0.0f64; 2 * needed];
        assert_eq!(
            weft_outline_uv(
                m,
                flat.as_ptr(),
                n,
                vertices.as_mut_ptr(),
                points.as_mut_ptr(),
                needed,
            ),
            weft_status::WEFT_OK
        );
        let expected = weft::pattern::outline(&mesh, &uv).unwrap();
        assert_eq!(vertices, expected.vertices);
        assert_eq!(
            points,
            expected
                .points
                .iter()
                .flatten()
                .copied()
                .collect::<Vec<_>>()
        );
        // Counter-clockwise: positive area 80 x 60.
        let pts: Vec<[f64; 2]> = points.chunks_exact(2).map(|r| [r[0], r[1]]).collect();
        assert!((weft::pattern::signed_area(&pts) - 4800.0).abs() < 1e-9);
        // Vertices only, too small a capacity.
        let s = weft_outline_uv(m, flat.as_ptr(), n, vertices.as_mut_ptr(), null_mut(), 3);
        assert_eq!(s, weft_status::WEFT_ERR_BUFFER_TOO_SMALL);
        assert!(
            last_error().contains("weft_outline_uv_count"),
            "{}",
            last_error()
        );

        // The seam allowance: 4 straight sides and 4 quarter circles of radius 5 as bulges,
        // the cut line's area 80 x 60 + 2 (80 + 60) 5 + 25 pi.
        let d = 5.0;
        assert_eq!(
            weft_seam_allowance_uv_count(m, flat.as_ptr(), n, d, 0.0, &mut needed),
            weft_status::WEFT_OK
        );
        let mut rows = vec![0.0f64; 3 * needed];
        assert_eq!(
            weft_seam_allowance_uv(m, flat.as_ptr(), n, d, 0.0, rows.as_mut_ptr(), needed,),
            weft_status::WEFT_OK
        );
        let pl: Vec<[f64; 3]> = rows.chunks_exact(3).map(|r| [r[0], r[1], r[2]]).collect();
        let arcs: Vec<f64> = pl.iter().map(|r| r[2]).filter(|&b| b != 0.0).collect();
        assert_eq!(arcs.len(), 4);
        let quarter = (std::f64::consts::FRAC_PI_2 / 4.0).tan();
        assert!(arcs.iter().all(|b| (b - quarter).abs() < 1e-9), "{arcs:?}");
        // Sampled at 3 degrees: every point 5 from the rectangle, bulges 0.
        let mut count = 0usize;
        assert_eq!(
            weft_seam_allowance_uv_count(m, flat.as_ptr(), n, d, 3.0, &mut count),
            weft_status::WEFT_OK
        );
        let mut sampled = vec![0.0f64; 3 * count];
        assert_eq!(
            weft_seam_allowance_uv(m, flat.as_ptr(), n, d, 3.0, sampled.as_mut_ptr(), count,),
            weft_status::WEFT_OK
        );
        assert!(count >= 4 * 30, "{count}");
        for r in sampled.chunks_exact(3) {
            let dx = (-r[0]).max(r[0] - 80.0).max(0.0);
            let dy = (-r[1]).max(r[1] - 60.0).max(0.0);
            assert!((dx.hypot(dy) - d).abs() < 1e-9 && r[2] == 0.0, "{r:?}");
        }
        let s = weft_seam_allowance_uv_count(m, flat.as_ptr(), n, -1.0, 0.0, &mut count);
        assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
        assert!(last_error().contains("seam allowance"));
        let s = weft_seam_allowance_uv(m, flat.as_ptr(), n, d, -3.0, null_mut(), 0);
        assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
        assert!(last_error().contains("max_angle_deg"));
        weft_mesh_free(m);
    }
}

#[test]
fn boundary_report_gives_the_chord_lengths_of_a_cylinder_arc() {
    // Ground-truth uv of an exactly developable cylinder patch: the bottom edge is nx
    // chords of 2 r sin(sweep / 2 nx) on the surface and in the pattern.
    let (nx, ny, r, sweep, height) = (16, 5, 3.0, 2.0, 4.0);
    let (mesh, uv) = generate::cylinder_patch(nx, ny, r, sweep, height);
    let chords = nx as f64 * 2.0 * r * (0.5 * sweep / nx as f64).sin();
    let m = c_mesh(&mesh);
    let flat: Vec<f64> = uv.iter().flatten().copied().collect();
    let n = mesh.vertex_count();
    let (a, b, c) = (
        grid_index(nx, 0, 0),
        grid_index(nx, nx, 0),
        grid_index(nx, nx, ny),
    );
    let mut report = weft_boundary_segment_report::default();
    unsafe {
        assert_eq!(
            weft_boundary_segment_uv(m, flat.as_ptr(), n, a, b, &mut report),
            weft_status::WEFT_OK
        );
        assert_eq!(report.edge_count, nx);
        assert!(
            (report.length_3d - chords).abs() < 1e-12 * chords,
            "{report:?}"
        );
        assert!(
            (report.length_uv - chords).abs() < 1e-12 * chords,
            "{report:?}"
        );
        // The side b -> c is straight, of the height.
        assert_eq!(
            weft_boundary_segment_uv(m, flat.as_ptr(), n, b, c, &mut report),
            weft_status::WEFT_OK
        );
        assert_eq!(report.edge_count, ny);
        assert!(
            (report.length_3d - height).abs() < 1e-12 && (report.length_uv - height).abs() < 1e-12
        );

        // The flattening of the solver: developable, so uv lengths equal the 3D lengths to
        // the solver's accuracy (error_avg is a squared stretch, its root bounds the
        // relative length error).
        let solver = flattened(m);
        let mut err = weft_error_summary::default();
        assert_eq!(weft_solver_error(solver, &mut err), weft_status::WEFT_OK);
        assert_eq!(
            weft_boundary_segment(solver, a, b, &mut report),
            weft_status::WEFT_OK
        );
        assert!((report.length_3d - chords).abs() < 1e-12 * chords);
        let tolerance = (err.face_max.sqrt() + 1e-9) * chords;
        assert!(
            (report.length_uv - chords).abs() <= tolerance,
            "{report:?} {err:?}"
        );
        // An interior vertex is named; so is one out of range.
        let inner = grid_index(nx, 3, 2);
        let s = weft_boundary_segment(solver, a, inner, &mut report);
        assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
        assert!(last_error().contains(&format!("vertex {inner} is not on the boundary")));
        let s = weft_boundary_segment(solver, 10_000, a, &mut report);
        assert_eq!(s, weft_status::WEFT_ERR_INVALID_ARGUMENT);
        assert!(last_error().contains("vertex 10000"));
        assert_eq!(
            weft_boundary_segment(solver, a, b, null_mut()),
            weft_status::WEFT_ERR_NULL_ARGUMENT
        );
        weft_solver_free(solver);
        weft_mesh_free(m);
    }
}
