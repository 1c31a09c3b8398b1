//! Outline crossings reported everywhere: the library summary, `weft flatten` (summary,
//! JSON, exit 3 unless `--allow-overlap`) and `weft check` on a flattened OBJ, each checked
//! against the brute-force count over every pair of outline edges.

use crate::cli_common::*;
use crate::common::shared_mesh;
use crate::temp_dir::TempDir;
use serde_json::Value;
use std::process::Output;
use weft::mesh::Topology;
use weft::outline::{edge_crossings_brute_force, outline_edges, Overlaps};
use weft::{Constraints, Mesh, Solver, SolverOptions};

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited, not killed")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The O(#B²) count over the outline of `mesh` laid out at `uv`.
fn brute_force(mesh: &Mesh, uv: &[[f64; 2]]) -> Overlaps {
    edge_crossings_brute_force(&outline_edges(mesh, &Topology::new(mesh)), uv)
}

/// A developable cone whose rulings wind once round the axis while waving up and down, so
/// that its cone angle is about 3.2π; cut open along one ruling and cut off near the apex
/// (r in [1, 2]). Its isometric development, an annular sector of about 1.6 turns, lies
/// over itself: no face flips, but the outline crosses itself.
fn wound_cone() -> Mesh {
    let (n, rows) = (96usize, 3usize);
    let ruling = |i: usize| {
        let p = std::f64::consts::TAU * i as f64 / n as f64;
        let d = [p.cos(), p.sin(), 0.8 * (3.0 * p).sin()];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        [d[0] / l, d[1] / l, d[2] / l]
    };
    let mut positions = Vec::new();
    for j in 0..=rows {
        let r = 1.0 + j as f64 / rows as f64;
        for i in 0..=n {
            let d = ruling(i);
            positions.push([r * d[0], r * d[1], r * d[2]]);
        }
    }
    let mut triangles = Vec::new();
    for j in 0..rows {
        for i in 0..n {
            let a = (j * (n + 1) + i) as u32;
            let (b, c, d) = (a + 1, a + n as u32 + 1, a + n as u32 + 2);
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    Mesh::new(positions, triangles).unwrap()
}

/// The uv of a flattened OBJ.
fn read_uv(path: &std::path::Path) -> (Mesh, Vec<[f64; 2]>) {
    let (mesh, uv) = weft::io::read_obj_with_uv(path).unwrap();
    (mesh, uv.expect("one vt per vertex"))
}

fn pair_text(first: [[u32; 2]; 2]) -> String {
    let [[a, b], [c, d]] = first;
    format!("first edges {a}-{b} and {c}-{d}")
}

/// Octo_cut2 with the paper's settings (the unconstrained local–global result with the
/// paper's motion stop rule, whose limbs lie on top of each other): 26 crossing pairs, as
/// the brute force counts, and `Solver::error` names the same first pair.
#[test]
fn octo_cut2_paper_result_crosses_its_outline_26_times() {
    let Some(mesh) = shared_mesh("Octo_cut2.obj") else {
        return;
    };
    let paper = SolverOptions {
        stop_rule: weft::StopRule::Motion,
        injective: false,
        ..SolverOptions::default()
    };
    let mut solver = Solver::new(&mesh, &Constraints::new(), &paper).unwrap();
    solver.flatten().unwrap();
    let e = solver.error();
    let reference = brute_force(&mesh, solver.uv());
    assert_eq!(reference.count, 26);
    assert_eq!(e.overlaps, 26);
    assert_eq!(e.first_overlap, reference.first);
    assert_eq!(solver.overlaps(), reference);
}

#[test]
fn the_library_reports_the_crossings_of_the_wound_cone() {
    let mesh = wound_cone();
    // The development itself: without the safeguards, which replace a winding start.
    let unconstrained = SolverOptions {
        injective: false,
        ..SolverOptions::default()
    };
    let mut solver = Solver::new(&mesh, &Constraints::new(), &unconstrained).unwrap();
    assert_eq!(solver.error().overlaps, 0, "no uv yet: nothing is laid out");
    solver.init_lscm().unwrap();
    let lscm = brute_force(&mesh, solver.uv());
    assert!(lscm.count > 0, "the development winds over itself");
    assert_eq!(solver.overlaps(), lscm);
    solver.flatten().unwrap();
    let e = solver.error();
    let reference = brute_force(&mesh, solver.uv());
    assert_eq!(
        (e.overlaps, e.first_overlap),
        (reference.count, reference.first)
    );
    assert!(e.overlaps > 0 && e.flipped == 0, "{e:?}");
    assert!(e.error_avg < 1e-6, "developable: {e:?}");
}

/// Before: exit 0, "flipped 0", nothing said about the outline. Now: exit 3 after writing,
/// the JSON `overlaps` is the brute-force count of the written uv, and the message names the
/// first pair of edges. `--method lscm` is used because it is the plain development.
#[test]
fn a_crossing_outline_exits_3_and_names_the_first_pair() {
    let dir = TempDir::new("wound_cone_exit");
    let mesh = wound_cone();
    weft::io::write_obj(
        dir.path().join("cone.obj"),
        &mesh,
        &vec![[0.0; 2]; mesh.vertex_count()],
    )
    .unwrap();
    let args = [
        "flatten", "cone.obj", "-o", "out.obj", "--method", "lscm", "--json",
    ];
    let o = weft(dir.path(), &args);
    assert_eq!(code(&o), 3, "{}", text(&o.stderr));
    let (flat, uv) = read_uv(&dir.path().join("out.obj"));
    let reference = brute_force(&flat, &uv);
    assert!(reference.count > 0);
    let v: Value = serde_json::from_str(text(&o.stdout).trim()).unwrap();
    assert_eq!(v["overlaps"].as_u64(), Some(reference.count as u64));
    assert_eq!(v["flipped"].as_u64(), Some(0));
    let [[a, b], [c, d]] = reference.first.unwrap();
    assert_eq!(v["first_overlap"], serde_json::json!([[a, b], [c, d]]));
    let line = format!(
        "written, but the outline crosses itself: {} pairs of outline edges overlap, {}",
        reference.count,
        pair_text(reference.first.unwrap())
    );
    let stderr = text(&o.stderr);
    assert!(stderr.contains(&line), "{stderr}");
    assert!(!stderr.contains("the piece folds"), "{stderr}");
    assert!(stderr.contains(&format!(
        "  overlaps        {} (the outline crosses itself; {})",
        reference.count,
        pair_text(reference.first.unwrap())
    )));
}

/// `--allow-overlap`: exit 0, the overlaps still in the summary and the JSON.
#[test]
fn allow_overlap_exits_0_and_reports_the_crossings() {
    let dir = TempDir::new("wound_cone_allow");
    let mesh = wound_cone();
    weft::io::write_obj(
        dir.path().join("cone.obj"),
        &mesh,
        &vec![[0.0; 2]; mesh.vertex_count()],
    )
    .unwrap();
    let o = weft(
        dir.path(),
        &[
            "flatten",
            "cone.obj",
            "-o",
            "out.obj",
            "--json",
            "--allow-overlap",
        ],
    );
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let (flat, uv) = read_uv(&dir.path().join("out.obj"));
    let reference = brute_force(&flat, &uv);
    assert!(reference.count > 0);
    let v: Value = serde_json::from_str(text(&o.stdout).trim()).unwrap();
    assert_eq!(v["overlaps"].as_u64(), Some(reference.count as u64));
    assert_eq!(v["allow_overlap"], Value::Bool(true));
    let stderr = text(&o.stderr);
    assert!(
        stderr.contains(&format!("  overlaps        {} (", reference.count)),
        "{stderr}"
    );
    assert!(!stderr.contains("written, but"), "{stderr}");
}

/// A piece that unrolls cleanly: 0 overlaps, `first_overlap` null, exit 0.
#[test]
fn a_clean_piece_reports_no_overlap() {
    let dir = TempDir::new("saddle_clean");
    let mesh = weft::generate::saddle(12, 2.0, 0.3);
    weft::io::write_obj(
        dir.path().join("s.obj"),
        &mesh,
        &vec![[0.0; 2]; mesh.vertex_count()],
    )
    .unwrap();
    let o = weft(dir.path(), &["flatten", "s.obj", "-o", "out.obj", "--json"]);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let v: Value = serde_json::from_str(text(&o.stdout).trim()).unwrap();
    assert_eq!(v["overlaps"].as_u64(), Some(0));
    assert_eq!(v["first_overlap"], Value::Null);
    assert!(text(&o.stderr).contains("  overlaps        0\n"));
}

/// `weft check` on a flattened OBJ reads its vt and reports flipped faces and crossings
/// (the brute-force count); on a mesh without vt there is no uv section.
#[test]
fn check_reports_the_overlaps_of_a_flattened_obj() {
    let dir = TempDir::new("check_overlaps");
    let mesh = wound_cone();
    // The development itself: without the safeguards, which replace a winding start.
    let unconstrained = SolverOptions {
        injective: false,
        ..SolverOptions::default()
    };
    let mut solver = Solver::new(&mesh, &Constraints::new(), &unconstrained).unwrap();
    solver.init_lscm().unwrap();
    let uv = solver.uv().to_vec();
    weft::io::write_obj(dir.path().join("flat.obj"), &mesh, &uv).unwrap();
    let reference = brute_force(&mesh, &uv);
    let o = weft(dir.path(), &["check", "flat.obj"]);
    assert_eq!(code(&o), 0, "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("uv (vt):\n  flipped   0\n"), "{out}");
    let line = format!(
        "  overlaps  {} (the outline crosses itself; {})\n",
        reference.count,
        pair_text(reference.first.unwrap())
    );
    assert!(out.contains(&line), "{out}");
    // Folded: every face of a mirrored layout flips, and the first is face 0.
    let mirrored: Vec<[f64; 2]> = uv.iter().map(|w| [-w[0], w[1]]).collect();
    weft::io::write_obj(dir.path().join("mirrored.obj"), &mesh, &mirrored).unwrap();
    let out = text(&weft(dir.path(), &["check", "mirrored.obj"]).stdout);
    let faces = mesh.triangle_count();
    assert!(
        out.contains(&format!(
            "  flipped   {faces} (the piece folds over itself; first face 0)"
        )),
        "{out}"
    );
    let off = dir.path().join("flat.off");
    std::fs::write(&off, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
    let out = text(&weft(dir.path(), &["check", "flat.off"]).stdout);
    assert!(!out.contains("uv (vt)"), "{out}");
}
