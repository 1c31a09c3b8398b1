//! `weft flatten --auto-cut` / `--seams`: a tube fails uncut (exit 2, the not-disk message
//! with χ, the loop count and the cut options), flattens developably when cut, honours a
//! seam file exactly, names a bad seam's line and pair, and writes the original mesh back
//! with per-corner vt.

use crate::cli_common::weft;
use crate::cut_common::*;
use crate::temp_dir::TempDir;
use std::path::Path;
use std::process::Output;
use weft::Mesh;

fn write_obj(path: &Path, mesh: &Mesh) {
    let mut s = String::new();
    for p in mesh.positions() {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for t in mesh.triangles() {
        s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(path, s).unwrap();
}

fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

#[test]
fn tube_fails_uncut_and_flattens_developably_with_auto_cut() {
    let scratch = TempDir::new("cut-cli-auto");
    let d = scratch.path().to_path_buf();
    let (n, m, h) = (24, 8, 2.0);
    write_obj(&d.join("tube.obj"), &tube(n, m, 1.0, h));
    let out = weft(&d, &["flatten", "tube.obj", "-q"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    for needle in ["χ = 0", "2 boundary loop(s)", "--auto-cut", "--seams"] {
        assert!(err.contains(needle), "missing {needle:?}: {err}");
    }

    let out = weft(
        &d,
        &[
            "flatten",
            "tube.obj",
            "--auto-cut",
            "--svg",
            "tube.svg",
            "--json",
            "--tol",
            "1e-10",
            "--max-iters",
            "2000",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j = json(&out);
    assert!(j["error_avg"].as_f64().unwrap() < 1e-8, "{j}");
    assert_eq!(j["flipped"], 0);
    let cut = &j["cut"];
    assert_eq!(cut["original_vertices"], n * (m + 1));
    assert_eq!(cut["cut_vertices"], n * (m + 1) + m + 1);
    assert_eq!(cut["seams"].as_array().unwrap().len(), 1);
    let seam = &cut["seams"][0];
    assert_eq!(seam["origin"], "automatic");
    assert!((seam["length_3d"].as_f64().unwrap() - h).abs() < 1e-12);
    assert!((seam["left_uv"].as_f64().unwrap() - h).abs() < 1e-6);
    assert!((seam["right_uv"].as_f64().unwrap() - h).abs() < 1e-6);
    assert!(seam["difference"].as_f64().unwrap().abs() < 1e-6);
    let summary = String::from_utf8_lossy(&out.stderr);
    assert!(
        summary.contains("seam 0") && summary.contains("uv left"),
        "{summary}"
    );

    // The OBJ is the original mesh with per-corner vt.
    let text = std::fs::read_to_string(d.join("flattened.obj")).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("v ")).count(),
        n * (m + 1)
    );
    assert_eq!(
        text.lines().filter(|l| l.starts_with("vt ")).count(),
        n * (m + 1) + m + 1
    );
    let back = weft::io::read_obj_str(&text).unwrap();
    assert_eq!(back.triangles(), tube(n, m, 1.0, h).triangles());
    // --svg draws the cut piece from the solver's uv, the same as `weft export` of the OBJ;
    // without --svg no SVG appears.
    let (cut_mesh, cut_uv) = weft::io::read_obj_split_by_uv(&d.join("flattened.obj")).unwrap();
    let piece = weft::Piece::new(&cut_mesh, &cut_uv, &Default::default()).unwrap();
    let expected = weft::export::pattern_svg(&piece, &Default::default()).unwrap();
    assert_eq!(
        std::fs::read_to_string(d.join("tube.svg")).unwrap(),
        expected
    );
    assert!(!d.join("pattern.svg").exists());
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn seam_file_is_honoured_and_bad_seams_are_named() {
    let scratch = TempDir::new("cut-cli-seams");
    let d = scratch.path().to_path_buf();
    let (n, m) = (12, 4);
    write_obj(&d.join("tube.obj"), &tube(n, m, 1.0, 1.0));
    let seam: Vec<String> = (0..=m).map(|j| (j * n + j).to_string()).collect();
    std::fs::write(
        d.join("seams.txt"),
        format!("# staircase\n{}\n", seam.join(" ")),
    )
    .unwrap();
    let out = weft(
        &d,
        &[
            "flatten",
            "tube.obj",
            "--seams",
            "seams.txt",
            "--json",
            "-q",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j = json(&out);
    assert_eq!(j["cut"]["seam_edges"], m);
    assert_eq!(j["cut"]["seams"][0]["origin"], "user");
    assert_eq!(j["cut"]["seams"][0]["edges"], m);

    std::fs::write(d.join("bad.txt"), "0 1\n\n# x\n2 3 40\n").unwrap();
    let out = weft(&d, &["flatten", "tube.obj", "--seams", "bad.txt"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.txt") && err.contains("line 4") && err.contains("vertices 3 and 40"),
        "{err}"
    );
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn torus_needs_auto_cut_after_a_single_seam() {
    let scratch = TempDir::new("cut-cli-torus");
    let d = scratch.path().to_path_buf();
    let (n, m) = (16, 8);
    write_obj(&d.join("torus.obj"), &torus(n, m, 3.0, 1.0));
    let meridian: Vec<String> = (0..=m).map(|j| ((j % m) * n).to_string()).collect();
    std::fs::write(d.join("seams.txt"), meridian.join(" ") + "\n").unwrap();
    let out = weft(&d, &["flatten", "torus.obj", "--seams", "seams.txt", "-q"]);
    assert_eq!(out.status.code(), Some(2), "a meridian leaves a tube");
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a topological disk"));
    let out = weft(
        &d,
        &[
            "flatten",
            "torus.obj",
            "--seams",
            "seams.txt",
            "--auto-cut",
            "--json",
            "-q",
        ],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j = json(&out);
    let seams = j["cut"]["seams"].as_array().unwrap();
    assert_eq!(seams[0]["origin"], "user");
    assert_eq!(seams[0]["edges"], m);
    assert!(seams[1..].iter().all(|s| s["origin"] == "automatic"));
    assert_eq!(j["flipped"], 0);
    std::fs::remove_dir_all(d).unwrap();
}
