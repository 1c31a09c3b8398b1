//! No silent wrong piece: meshes far from unit scale flatten as at unit scale, thin strips
//! whose systems double precision cannot resolve are refused by name, constraints that
//! collapse vertices are refused, a huge error is never "converged", and the CLI says
//! (exit 3) when a written piece folds over itself.

use crate::cli_common::*;
use crate::temp_dir::TempDir;
use serde_json::Value;
use std::process::Output;
use weft::{generate, Constraints, ErrorKind, Mesh, Method, Solver, SolverOptions};

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited, not killed")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn scaled(mesh: &Mesh, factor: f64) -> Mesh {
    let p = mesh.positions().iter();
    let positions = p.map(|p| [p[0] * factor, p[1] * factor, p[2] * factor]);
    Mesh::new(positions.collect(), mesh.triangles().to_vec()).unwrap()
}

fn flatten(mesh: &Mesh, method: Method) -> weft::Result<(Vec<[f64; 2]>, weft::Report)> {
    let options = SolverOptions {
        method,
        ..SolverOptions::default()
    };
    let mut solver = Solver::new(mesh, &Constraints::new(), &options)?;
    let report = solver.flatten()?;
    Ok((solver.uv().to_vec(), report))
}

/// max |a·factor − b| / max |a·factor|.
fn relative_difference(a: &[[f64; 2]], b: &[[f64; 2]], factor: f64) -> f64 {
    let scale = a
        .iter()
        .map(|w| w[0].abs().max(w[1].abs()))
        .fold(0.0, f64::max)
        * factor;
    let d = a.iter().zip(b).map(|(x, y)| {
        (x[0] * factor - y[0])
            .abs()
            .max((x[1] * factor - y[1]).abs())
    });
    d.fold(0.0, f64::max) / scale
}

/// Before the normalisation the 1e-160 mesh failed ("not connected to any pinned vertex":
/// its face areas, ~1e-320, are subnormal). A power-of-two scale must give exactly the
/// scaled uv; 1e-160 differs from it only by the rounding of the scaled input, which the
/// iterations amplify as they do at any scale (measured 1.2e-12 at 1e-160, 1.8e-12 at
/// 1e-20, where nothing is normalised).
#[test]
fn far_scaled_meshes_flatten_as_at_unit_scale() {
    let mesh = generate::noisy(&generate::saddle(16, 1.0, 1.0), 0.01, 3);
    for method in [Method::Lscm, Method::Chebyshev] {
        let (uv, report) = flatten(&mesh, method).unwrap();
        let exact = 2f64.powi(-531); // ≈ 1.4e-160
        let (uv2, report2) = flatten(&scaled(&mesh, exact), method).unwrap();
        assert!(
            uv.iter()
                .zip(&uv2)
                .all(|(a, b)| a[0] * exact == b[0] && a[1] * exact == b[1]),
            "{method:?}: 2^-531 is not bit-identical"
        );
        assert_eq!(report.error_avg, report2.error_avg);
        assert_eq!(report.iterations, report2.iterations);
        for factor in [1e-160, 1e140] {
            let (uv2, report2) = flatten(&scaled(&mesh, factor), method).unwrap();
            let rel = relative_difference(&uv, &uv2, factor);
            let bound = if method == Method::Lscm { 1e-12 } else { 1e-10 };
            assert!(rel < bound, "{method:?} at {factor:e}: relative {rel:e}");
            assert!(
                (report2.error_avg - report.error_avg).abs() <= 1e-9 * report.error_avg,
                "{method:?} at {factor:e}: error_avg {:e} vs {:e}",
                report2.error_avg,
                report.error_avg
            );
            assert!(report2.converged);
        }
    }
}

/// A flat strip of `cells` cells, `length` by `width`, each cell split along the
/// diagonal from (i, 0) to (i + 1, 1).
fn strip(cells: usize, length: f64, width: f64) -> Mesh {
    let mut positions = Vec::new();
    for j in 0..2 {
        for i in 0..=cells {
            positions.push([length * i as f64 / cells as f64, width * j as f64, 0.0]);
        }
    }
    let n = cells as u32 + 1;
    let mut triangles = Vec::new();
    for i in 0..cells as u32 {
        let (a, b, c, d) = (i, i + 1, i + n, i + n + 1);
        triangles.push([a, b, d]);
        triangles.push([a, d, c]);
    }
    Mesh::new(positions, triangles).unwrap()
}

/// Before: 100 cells of 1 × 1e-7 returned Ok, "converged", 0 flipped, error_avg 7.2e15, a
/// 0.73 × 1.8e-3 piece; 1000 cells of 1 × 1e-6 failed with "a vertex is not connected to
/// any pinned vertex". Their LSCM systems have κ ≥ 7e15 or are indefinite in double
/// precision: now both are refused as ill-conditioned, naming the worst face.
#[test]
fn thin_strips_are_refused_as_ill_conditioned() {
    for (cells, width, why) in [
        (100, 1e-7, "condition number of at least"),
        (1000, 1e-6, "not positive definite in double precision"),
    ] {
        let mesh = strip(cells, 1.0, width);
        assert!(weft::mesh::validate(&mesh).is_valid());
        let e = flatten(&mesh, Method::Chebyshev).unwrap_err();
        assert_eq!(e.kind, ErrorKind::IllConditioned, "{}", e.message);
        assert!(e.message.contains("too ill-conditioned"), "{}", e.message);
        assert!(e.message.contains(why), "{}", e.message);
        let face = e.face.expect("names the worst face");
        assert!(
            e.message
                .contains(&format!("face {face}, whose longest edge is")),
            "{}",
            e.message
        );
    }
    // The same strip, only 1e-2 wide, is well-conditioned and flattens to itself.
    let mesh = strip(100, 1.0, 1e-2);
    let (uv, report) = flatten(&mesh, Method::Chebyshev).unwrap();
    assert!(report.converged && report.flipped == 0 && report.error_avg < 1e-12);
    let (a, b) = (uv[0], uv[100]);
    let length = (a[0] - b[0]).hypot(a[1] - b[1]);
    assert!((length - 1.0).abs() < 1e-9, "length {length}");
}

#[test]
fn thin_strip_exits_2_from_the_cli() {
    let dir = TempDir::new("thin_strip");
    let mesh = strip(100, 1.0, 1e-7);
    weft::io::write_obj(dir.path().join("strip.obj"), &mesh, &[[0.0; 2]; 202]).unwrap();
    let o = weft(
        dir.path(),
        &["flatten", "strip.obj", "-o", "out.obj", "--no-pattern"],
    );
    assert_eq!(code(&o), 2, "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("too ill-conditioned to flatten in double precision"),
        "{}",
        text(&o.stderr)
    );
    assert!(!dir.path().join("out.obj").exists());
}

/// Before, same_u and same_v on the two ends of an edge collapsed a face silently.
#[test]
fn constraints_that_collapse_vertices_are_refused() {
    let mesh = generate::saddle(6, 1.0, 0.5);
    let options = SolverOptions::default();
    let refused = |c: &Constraints| match Solver::new(&mesh, c, &options) {
        Ok(_) => panic!("accepted {c:?}"),
        Err(e) => e,
    };
    // Vertices 8 and 9 are the two ends of a grid edge (one face holds both).
    let mut c = Constraints::new();
    c.same_u(&[8, 9]).same_v(&[9, 8]);
    let e = refused(&c);
    assert_eq!(e.kind, ErrorKind::InvalidConstraints);
    assert!(
        e.message.contains("vertices 8 and 9") && e.message.contains("would collapse"),
        "{}",
        e.message
    );
    // Through a chain of lines: 8 ~u 20 ~u 30 and 8 ~v 30.
    let mut c = Constraints::new();
    c.same_u(&[8, 20]).same_u(&[20, 30]).same_v(&[30, 8]);
    let e = refused(&c);
    assert_eq!(e.kind, ErrorKind::InvalidConstraints);
    assert!(e.message.contains("vertices 8 and 30"), "{}", e.message);
    // A line and pins: 3 pinned to v = 0.5, 4 to v = 0.5, both on one same-u line.
    let mut c = Constraints::new();
    c.pin_uv(3, 0.0, 0.5)
        .pin_uv(4, 1.0, 0.5)
        .same_u(&[3, 40, 4]);
    let e = refused(&c);
    // Pinned to different u, 3 and 4 contradict before anything collapses.
    assert_eq!(e.kind, ErrorKind::InvalidArgument, "{}", e.message);
    let mut c = Constraints::new();
    c.pin_uv(3, 0.0, 0.5).same_u(&[3, 40]).same_v(&[40, 3]);
    assert!(refused(&c).message.contains("vertices 3 and 40"));
    // Two pins at one point.
    let mut c = Constraints::new();
    c.pin_uv(3, 0.25, 0.5).pin_uv(30, 0.25, 0.5);
    assert!(refused(&c).message.contains("vertices 3 and 30"));
    // One u line and one v line crossing at a vertex are fine.
    let mut c = Constraints::new();
    c.same_u(&[8, 15, 22]).same_v(&[14, 15, 16]);
    let mut s = Solver::new(&mesh, &c, &options).unwrap();
    assert!(s.flatten().is_ok());
}

/// A UV sphere (`rings` × `segments`, poles included) with one small polar face removed.
fn sphere_with_tiny_hole(rings: usize, segments: usize) -> Mesh {
    use std::f64::consts::PI;
    let mut p = vec![[0.0, 0.0, 1.0]];
    for i in 1..rings {
        let th = PI * i as f64 / rings as f64;
        for j in 0..segments {
            let ph = 2.0 * PI * j as f64 / segments as f64;
            p.push([th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()]);
        }
    }
    p.push([0.0, 0.0, -1.0]);
    let s = segments as u32;
    let at = |i: u32, j: u32| 1 + (i - 1) * s + j % s;
    let mut t = Vec::new();
    for j in 1..s {
        t.push([0, at(1, j), at(1, j + 1)]); // j = 0 is the hole
    }
    for i in 1..rings as u32 - 1 {
        for j in 0..s {
            t.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            t.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    let south = p.len() as u32 - 1;
    for j in 0..s {
        t.push([south, at(rings as u32 - 1, j + 1), at(rings as u32 - 1, j)]);
    }
    Mesh::new(p, t).unwrap()
}

/// The unconstrained iterations (`injective: false`, `--allow-overlap`) fold this piece (a
/// sphere with a pin hole cannot lie flat). The injective run ends at no fabric error
/// either and higher, so the default gives up on injectivity and says so: the same folded
/// result, `injective_abandoned` in the report and the JSON, exit 3 with the note and the
/// fold named; `--allow-overlap` reports the same faces and exits 0.
#[test]
fn a_folding_piece_folds_only_with_overlap_allowed() {
    let dir = TempDir::new("sphere_hole");
    let mesh = sphere_with_tiny_hole(24, 32);
    let options = weft::SolverOptions {
        injective: false,
        ..weft::SolverOptions::default()
    };
    let (_, report, _) = weft::flatten(&mesh, &options).unwrap();
    assert!(report.flipped > 0, "the sphere no longer folds: {report:?}");
    assert!(!report.converged);
    let (_, default, _) = weft::flatten(&mesh, &weft::SolverOptions::default()).unwrap();
    assert!(default.injective_abandoned, "{default:?}");
    assert_eq!(default.flipped, report.flipped, "{default:?}");
    let uv = vec![[0.0; 2]; mesh.vertex_count()];
    weft::io::write_obj(dir.path().join("sphere.obj"), &mesh, &uv).unwrap();
    let args = [
        "flatten",
        "sphere.obj",
        "-o",
        "out.obj",
        "--no-pattern",
        "--json",
    ];
    let o = weft(dir.path(), &args);
    assert_eq!(code(&o), 3, "{}", text(&o.stderr));
    let v: Value = serde_json::from_str(text(&o.stdout).trim()).unwrap();
    assert_eq!(v["flipped"].as_u64(), Some(report.flipped as u64));
    assert_eq!(v["injective_abandoned"], Value::Bool(true));
    assert!(text(&o.stderr).contains("no flattening without overlap was found"));
    assert!(text(&o.stderr).contains("written, but the piece folds"));
    assert!(dir.path().join("out.obj").is_file());
    let mut allowed = args.to_vec();
    allowed.push("--allow-overlap");
    let o = weft(dir.path(), &allowed);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let v: Value = serde_json::from_str(text(&o.stdout).trim()).unwrap();
    assert_eq!(v["flipped"].as_u64(), Some(report.flipped as u64));
    assert_eq!(v["converged"], Value::Bool(false));
    assert_eq!(v["allow_overlap"], Value::Bool(true));
    assert!(text(&o.stderr).contains("(the piece folds over itself; first face"));
    assert!(!text(&o.stderr).contains("written, but the piece folds"));
}

/// A finished run whose error_avg is ≥ 1 or not finite is never converged, even when a
/// stop rule ends it (here a loose tolerance stops a folded start at once).
#[test]
fn a_huge_error_is_never_converged() {
    let mesh = sphere_with_tiny_hole(24, 32);
    let options = SolverOptions {
        stop_rule: weft::StopRule::Motion,
        tolerance: 10.0,
        // One run: with the safeguards on, flatten would start again unconstrained.
        injective: false,
        ..SolverOptions::default()
    };
    let mut s = Solver::new(&mesh, &Constraints::new(), &options).unwrap();
    let report = s.flatten().unwrap();
    assert_eq!(
        report.iterations, 1,
        "the stop rule ends the first iteration"
    );
    assert!(
        report.error_avg >= weft::flatten::ERROR_AVG_LIMIT,
        "{report:?}"
    );
    assert!(!report.converged);
}
