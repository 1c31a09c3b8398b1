//! `weft flatten --grain X,Y,Z [--grain-at V]` and `--grain-curve FILE`: the JSON `grain`
//! object, the summary line, and bad values refused with exit 2 naming them.

use crate::cli_common::weft;
use crate::temp_dir::TempDir;
use std::process::Output;
use weft::generate;

/// The cylinder patch of `flatten_grain` (radius 1, axis y, 12 × 16 cells) as cyl.obj.
fn cylinder_dir(tag: &str) -> TempDir {
    let d = TempDir::new(tag);
    let (mesh, uv) = generate::cylinder_patch(12, 16, 1.0, 2.0, 3.0);
    weft::io::write_obj(d.path().join("cyl.obj"), &mesh, &uv).unwrap();
    d
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "weft failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

const FINE: [&str; 4] = ["--tol", "1e-9", "--max-iters", "5000"];

fn flatten(d: &TempDir, extra: &[&str]) -> Output {
    let mut args = vec!["flatten", "cyl.obj", "-o", "out.obj", "--json"];
    args.extend(FINE);
    args.extend(extra);
    weft(d.path(), &args)
}

/// The grain along the cylinder's axis: the development is exact and the warp at the grain
/// vertex runs along the axis; the report names the vertex asked for.
#[test]
fn grain_along_the_cylinder_axis_is_reported() {
    let d = cylinder_dir("grain-cli-axis");
    let j = json(&flatten(&d, &["--grain", "0,1,0", "-q"]));
    println!("{}", j["grain"]);
    let g = &j["grain"];
    let angle = g["angle_deg"].as_f64().unwrap();
    assert!(angle <= 0.5, "angle {angle}");
    assert!(
        j["error_avg"].as_f64().unwrap() <= 1e-12,
        "{}",
        j["error_avg"]
    );
    let dir: Vec<f64> = g["direction"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        (dir[1] - 1.0).abs() < 1e-9 && dir[0].abs() < 1e-9,
        "{dir:?}"
    );
    assert!(g["vertex"].as_u64().unwrap() < 13 * 17);

    let v = generate::grid_index(12, 3, 5);
    let out = flatten(&d, &["--grain=0,-1,0", "--grain-at", &v.to_string()]);
    let j = json(&out);
    assert_eq!(j["grain"]["vertex"].as_u64(), Some(v as u64));
    assert!(j["grain"]["angle_deg"].as_f64().unwrap() <= 0.5);
    assert!((j["grain"]["direction"][1].as_f64().unwrap() + 1.0).abs() < 1e-9);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let line = stderr
        .lines()
        .find(|l| l.trim_start().starts_with("grain "))
        .unwrap_or_else(|| panic!("no grain line in\n{stderr}"));
    assert!(line.contains(&format!("vertex {v},")), "{line}");

    // Without a grain the object is null.
    let j = json(&flatten(&d, &["-q"]));
    assert!(j["grain"].is_null(), "{}", j["grain"]);
}

/// A grain curve (a column of the cylinder, along its axis) read from a file with commas,
/// spaces, newlines and comments; its vertices end on one warp yarn.
#[test]
fn grain_curve_file_is_one_warp_yarn() {
    let d = cylinder_dir("grain-cli-curve");
    let column: Vec<String> = (0..=16)
        .map(|j| generate::grid_index(12, 4, j).to_string())
        .collect();
    let text = format!(
        "# column 4, bottom to top\n{}\n{}  # rest\n",
        column[..8].join(", "),
        column[8..].join(" ")
    );
    d.write("curve.txt", text);
    let j = json(&flatten(&d, &["--grain-curve", "curve.txt", "-q"]));
    let g = &j["grain"];
    assert!(g["angle_deg"].as_f64().unwrap() <= 0.5, "{g}");
    assert!(
        j["error_avg"].as_f64().unwrap() <= 1e-12,
        "{}",
        j["error_avg"]
    );
    // u increases along the file's order: bottom to top, +y.
    assert!(g["direction"][1].as_f64().unwrap() > 0.999, "{g}");
    let vertex = g["vertex"].as_u64().unwrap() as u32;
    assert!(
        (0..=16).any(|j| generate::grid_index(12, 4, j) == vertex),
        "vertex {vertex} is not on the curve"
    );
}

fn fails_naming(d: &TempDir, extra: &[&str], needles: &[&str]) {
    let out = flatten(d, extra);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{extra:?}: {stderr}");
    assert!(stderr.starts_with("weft: error:"), "{extra:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{extra:?}: {n:?} not in {stderr}");
    }
    assert!(
        !d.path().join("out.obj").exists(),
        "{extra:?} wrote out.obj"
    );
}

#[test]
fn bad_grain_values_exit_2_naming_them() {
    let d = cylinder_dir("grain-cli-bad");
    fails_naming(
        &d,
        &["--grain", "1,2"],
        &["\"1,2\"", "three finite numbers"],
    );
    fails_naming(&d, &["--grain", "1,x,0"], &["\"1,x,0\""]);
    fails_naming(&d, &["--grain", "1,inf,0"], &["\"1,inf,0\""]);
    fails_naming(&d, &["--grain", "0,0,0"], &["zero vector"]);
    fails_naming(
        &d,
        &["--grain", "0,1,0", "--grain-at", "999"],
        &["vertex 999"],
    );
    fails_naming(&d, &["--grain-at", "5"], &["--grain-at 5", "--grain"]);
    // Along the normal at vertex (6, 8), the middle of the patch: +z.
    let mid = generate::grid_index(12, 6, 8).to_string();
    fails_naming(
        &d,
        &["--grain", "0,0,1", "--grain-at", &mid],
        &[&format!("vertex {mid}"), "normal"],
    );
    let a = generate::grid_index(12, 0, 0);
    let b = generate::grid_index(12, 5, 0);
    d.write("gap.txt", format!("{a} {b}\n"));
    fails_naming(
        &d,
        &["--grain-curve", "gap.txt"],
        &[&format!("vertices {a} and {b} share no edge")],
    );
    d.write("word.txt", "0 1\n2 x3\n");
    fails_naming(
        &d,
        &["--grain-curve", "word.txt"],
        &["word.txt", "line 2", "\"x3\""],
    );
    d.write("short.txt", "# one\n7\n");
    fails_naming(
        &d,
        &["--grain-curve", "short.txt"],
        &["at least two vertices"],
    );
    fails_naming(&d, &["--grain-curve", "missing.txt"], &["missing.txt"]);
    fails_naming(&d, &["--grain", "0,1,0", "--method", "lscm"], &["lscm"]);
}
