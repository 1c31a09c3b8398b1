//! The `weft` command as users run it: the built binary in a fresh temporary folder.
//! Exit status 0 success, 2 bad input, 1 other failure; a readable summary on stderr; one
//! JSON object on stdout with `--json`; no panic text ever.

use crate::cli_common::*;
use crate::temp_dir::TempDir;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use weft::{Constraints, Mesh, Solver, SolverOptions};

fn bundled() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/saddle.obj")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited, not killed by a signal")
}

/// No panic message, no backtrace, whatever happened.
fn assert_no_panic_text(o: &Output) {
    let all = format!("{}{}", stdout(o), stderr(o));
    for bad in [
        "panicked",
        "RUST_BACKTRACE",
        "stack backtrace",
        "thread 'main'",
    ] {
        assert!(!all.contains(bad), "output contains {bad:?}:\n{all}");
    }
}

/// Runs `weft flatten ARGS --json` and returns the parsed object; stdout must hold exactly
/// one JSON object on one line.
fn flatten_json(dir: &Path, args: &[&str]) -> Value {
    let mut all = vec!["flatten"];
    all.extend_from_slice(args);
    all.push("--json");
    let o = weft(dir, &all);
    assert_eq!(code(&o), 0, "stderr: {}", stderr(&o));
    let out = stdout(&o);
    assert_eq!(
        out.lines().count(),
        1,
        "one line of JSON on stdout, got:\n{out}"
    );
    let v: Value = serde_json::from_str(out.trim()).expect("stdout is JSON");
    assert!(v.is_object());
    v
}

fn num(v: &Value, key: &str) -> f64 {
    v.get(key)
        .unwrap_or_else(|| panic!("JSON lacks {key}: {v}"))
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {v}"))
}

/// The Chebyshev error summary of a uv, computed by the library (independently of the CLI).
fn library_error(mesh: &Mesh, uv: &[[f64; 2]]) -> weft::ErrorSummary {
    let mut s = Solver::new(mesh, &Constraints::new(), &SolverOptions::default()).unwrap();
    s.set_uv(uv).unwrap();
    s.error()
}

#[test]
fn flatten_without_input_writes_the_bundled_piece() {
    let dir = TempDir::new("default");
    let o = weft(dir.path(), &["flatten"]);
    assert_eq!(code(&o), 0, "stderr: {}", stderr(&o));
    assert!(stdout(&o).is_empty(), "no --json: nothing on stdout");
    assert_no_panic_text(&o);
    let input = Mesh::from_file(bundled()).unwrap();
    assert_eq!(
        files(dir.path()),
        ["flattened.obj"],
        "flatten writes its OBJ and nothing else"
    );
    let out_path = dir.path().join("flattened.obj");
    let text = std::fs::read_to_string(&out_path).expect("flattened.obj in the current folder");
    // v lines: the input positions, bit for bit, in input order.
    let (out, uv) = weft::mesh::read_obj_with_uv(&out_path).unwrap();
    assert_eq!(out.vertex_count(), input.vertex_count());
    for (k, (a, b)) in out.positions().iter().zip(input.positions()).enumerate() {
        for c in 0..3 {
            assert_eq!(a[c].to_bits(), b[c].to_bits(), "vertex {k}: {a:?} != {b:?}");
        }
    }
    assert_eq!(out.triangles(), input.triangles());
    let vt = text.lines().filter(|l| l.starts_with("vt ")).count();
    assert_eq!(vt, input.vertex_count());
    let faces = text.lines().filter(|l| l.starts_with("f ")).count();
    assert_eq!(faces, input.triangle_count());
    // The written uv is a real Chebyshev flattening, far better than the LSCM start.
    let uv = uv.expect("f a/a b/b c/c gives per-vertex uv");
    let e = library_error(&input, &uv);
    assert_eq!(e.flipped, 0);
    assert!(e.error_avg < 1e-3, "error_avg {}", e.error_avg);
    // The summary on stderr names every quantity.
    let err = stderr(&o);
    for key in [
        "vertices",
        "faces",
        "chebyshev",
        "iterations",
        "converged",
        "seconds",
        "error_avg",
        "error_sum",
        "face_error_max",
        "flipped",
        "max shear",
    ] {
        assert!(err.contains(key), "summary lacks {key}:\n{err}");
    }
    // stderr is not a terminal here: no progress bar.
    assert!(
        !err.contains("iteration 1/"),
        "progress shown off a terminal:\n{err}"
    );
}

#[test]
fn json_report_has_every_field_and_matches_the_written_file() {
    let dir = TempDir::new("json");
    let v = flatten_json(dir.path(), &["-o", "piece.obj"]);
    let mesh = Mesh::from_file(bundled()).unwrap();
    assert_eq!(v["vertices"].as_u64(), Some(mesh.vertex_count() as u64));
    assert_eq!(v["faces"].as_u64(), Some(mesh.triangle_count() as u64));
    assert_eq!(v["converged"].as_bool(), Some(true));
    assert_eq!(v["method"].as_str(), Some("chebyshev"));
    assert_eq!(v["output"].as_str(), Some("piece.obj"));
    let iterations = v["iterations"].as_u64().expect("iterations is an integer");
    assert!((1..1000).contains(&iterations), "iterations {iterations}");
    assert_eq!(v["flipped"].as_u64(), Some(0));
    let seconds = num(&v, "seconds");
    assert!(seconds > 0.0 && seconds < 60.0, "seconds {seconds}");
    let (avg, sum, max) = (
        num(&v, "error_avg"),
        num(&v, "error_sum"),
        num(&v, "face_error_max"),
    );
    assert!(avg > 0.0 && avg.is_finite());
    assert!(sum > 0.0 && sum.is_finite());
    assert!(max >= avg, "face max {max} below the average {avg}");
    let shear = num(&v, "max_shear_deg");
    assert!((0.0..90.0).contains(&shear));
    // The numbers describe the file that was written.
    let (_, uv) = weft::mesh::read_obj_with_uv(&dir.path().join("piece.obj")).unwrap();
    let e = library_error(&mesh, &uv.unwrap());
    assert!(
        (e.error_avg - avg).abs() <= 1e-12 * avg,
        "{} vs {avg}",
        e.error_avg
    );
    assert!((e.error_sum - sum).abs() <= 1e-12 * sum);
    assert!((e.face_max - max).abs() <= 1e-12 * max);
    // Better than the LSCM start, by the report and by an LSCM-only run.
    assert!(avg < num(&v, "lscm_error_avg"));
    let lscm = flatten_json(dir.path(), &["--method", "lscm", "-o", "lscm.obj"]);
    assert_eq!(lscm["iterations"].as_u64(), Some(0));
    assert!(
        avg < num(&lscm, "error_avg") / 10.0,
        "{avg} vs LSCM {}",
        lscm["error_avg"]
    );
    // The objective went down.
    assert!(num(&v, "objective") < num(&v, "objective_initial"));
}

#[test]
fn methods_lscm_and_arap_work_and_chebyshev_beats_both_on_its_own_error() {
    let dir = TempDir::new("methods");
    let cheb = flatten_json(dir.path(), &["-o", "c.obj"]);
    let arap = flatten_json(dir.path(), &["--method", "arap", "-o", "a.obj"]);
    let lscm = flatten_json(dir.path(), &["--method", "lscm", "-o", "l.obj"]);
    assert_eq!(arap["method"].as_str(), Some("arap"));
    assert_eq!(lscm["method"].as_str(), Some("lscm"));
    assert!(arap["iterations"].as_u64().unwrap() >= 1);
    for (v, file) in [(&arap, "a.obj"), (&lscm, "l.obj")] {
        assert_eq!(v["flipped"].as_u64(), Some(0));
        let text = std::fs::read_to_string(dir.path().join(file)).unwrap();
        let vt = text.lines().filter(|l| l.starts_with("vt ")).count();
        assert_eq!(vt as u64, v["vertices"].as_u64().unwrap());
    }
    assert!(num(&cheb, "error_avg") < num(&arap, "error_avg"));
    assert!(num(&arap, "error_avg") < num(&lscm, "error_avg"));
}

#[test]
fn iteration_cap_and_shear_limit_are_honoured() {
    let dir = TempDir::new("options");
    let capped = flatten_json(dir.path(), &["--max-iters", "2"]);
    assert_eq!(capped["iterations"].as_u64(), Some(2));
    assert_eq!(capped["converged"].as_bool(), Some(false));
    let free = flatten_json(dir.path(), &[]);
    // Anderson acceleration (default history 5) needs fewer iterations than plain steps.
    let plain = flatten_json(dir.path(), &["--anderson", "0"]);
    assert_eq!(plain["anderson_history"].as_u64(), Some(0));
    assert_eq!(plain["converged"].as_bool(), Some(true));
    assert!(
        free["iterations"].as_u64() < plain["iterations"].as_u64(),
        "accelerated {} vs plain {}",
        free["iterations"],
        plain["iterations"]
    );
    // L-BFGS is reported in the JSON, its own time included, and keeps the error at or
    // below the default's on the bundled saddle (it converges further before stopping).
    let lbfgs = flatten_json(dir.path(), &["--lbfgs", "5"]);
    assert_eq!(lbfgs["lbfgs_history"].as_u64(), Some(5));
    assert_eq!(free["lbfgs_history"].as_u64(), Some(0));
    assert_eq!(lbfgs["converged"].as_bool(), Some(true));
    assert!(num(&lbfgs, "seconds_acceleration") > 0.0);
    assert_eq!(num(&free, "seconds_acceleration"), 0.0);
    assert!(
        num(&lbfgs, "error_avg") <= 1.05 * num(&free, "error_avg"),
        "L-BFGS {} vs default {}",
        lbfgs["error_avg"],
        free["error_avg"]
    );
    let limited = flatten_json(dir.path(), &["--shear-limit", "85"]);
    assert!(
        num(&limited, "max_shear_deg") < num(&free, "max_shear_deg") - 1.0,
        "limit 85° (shear ≤ 5° targeted): {} vs free {}",
        limited["max_shear_deg"],
        free["max_shear_deg"]
    );
    assert!(num(&limited, "error_avg") > num(&free, "error_avg"));
}

#[test]
fn explicit_input_and_off_files_are_read() {
    let dir = TempDir::new("off");
    // A bent strip (two planar quads folded along x = 1): developable, error ~ 0.
    let off = "OFF\n6 4 0\n0 0 0\n1 0 0\n2 0 1\n0 1 0\n1 1 0\n2 1 1\n3 0 1 4\n3 0 4 3\n3 1 2 5\n3 1 5 4\n";
    dir.write("strip.off", off);
    let v = flatten_json(dir.path(), &["strip.off", "-o", "strip.obj"]);
    assert_eq!(v["vertices"].as_u64(), Some(6));
    assert_eq!(v["faces"].as_u64(), Some(4));
    assert!(
        num(&v, "error_avg") < 1e-10,
        "developable strip: {}",
        v["error_avg"]
    );
    assert!(dir.path().join("strip.obj").is_file());
}

#[test]
fn missing_input_file_is_bad_input() {
    let dir = TempDir::new("missing");
    let o = weft(dir.path(), &["flatten", "no-such-mesh.obj"]);
    assert_eq!(code(&o), 2);
    let err = stderr(&o);
    assert!(err.starts_with("weft: error: "), "{err}");
    assert!(err.contains("no-such-mesh.obj"), "{err}");
    assert!(!dir.path().join("flattened.obj").exists());
    assert_no_panic_text(&o);
}

#[test]
fn out_of_range_index_is_bad_input_naming_the_vertex() {
    let dir = TempDir::new("range");
    dir.write(
        "bad.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 9\n",
    );
    for sub in ["flatten", "check"] {
        let o = weft(dir.path(), &[sub, "bad.obj"]);
        assert_eq!(code(&o), 2, "{sub}");
        let err = stderr(&o);
        assert!(err.starts_with("weft: error: "), "{err}");
        assert!(err.contains("vertex 9"), "{sub}: {err}");
        assert!(err.contains("bad.obj"), "{sub}: {err}");
        assert_no_panic_text(&o);
    }
}

#[test]
fn non_manifold_edge_is_bad_input_naming_edge_and_faces() {
    let dir = TempDir::new("nonmanifold");
    // Three faces on the edge 0-1.
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
    dir.write("fin.obj", text);
    let o = weft(dir.path(), &["flatten", "fin.obj"]);
    assert_eq!(code(&o), 2);
    let err = stderr(&o);
    assert!(err.contains("fin.obj"), "{err}");
    assert!(
        err.contains("edge 0-1") && err.contains("faces (0, 1, 2)"),
        "{err}"
    );
    assert_no_panic_text(&o);
    let c = weft(dir.path(), &["check", "fin.obj"]);
    assert_eq!(code(&c), 2);
    assert!(stdout(&c).contains("non_manifold_edge"), "{}", stdout(&c));
}

#[test]
fn several_pieces_and_closed_surfaces_are_refused() {
    let dir = TempDir::new("topology");
    let two = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nf 1 2 3\nf 4 5 6\n";
    dir.write("two.obj", two);
    let o = weft(dir.path(), &["flatten", "two.obj"]);
    assert_eq!(code(&o), 2);
    let err = stderr(&o);
    assert!(
        err.contains("2 connected components") && err.contains("vertex 3"),
        "{err}"
    );
    let tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
    dir.write("tetra.obj", tetra);
    let o = weft(dir.path(), &["flatten", "tetra.obj"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("not a topological disk"),
        "{}",
        stderr(&o)
    );
    assert_no_panic_text(&o);
}

#[test]
fn check_exit_codes() {
    let dir = TempDir::new("check");
    let bundled = bundled();
    let ok = weft(dir.path(), &["check", bundled.to_str().unwrap()]);
    assert_eq!(code(&ok), 0, "{}", stderr(&ok));
    let out = stdout(&ok);
    assert!(
        out.contains("valid") && out.contains("no problems"),
        "{out}"
    );
    dir.write("dup.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\n");
    let bad = weft(dir.path(), &["check", "dup.obj"]);
    assert_eq!(code(&bad), 2);
    assert!(stdout(&bad).contains("duplicate_face"), "{}", stdout(&bad));
    let missing = weft(dir.path(), &["check", "nothing.obj"]);
    assert_eq!(code(&missing), 2);
    assert_no_panic_text(&missing);
}

#[test]
fn invalid_options_are_bad_input() {
    let dir = TempDir::new("args");
    let cases: [(&[&str], &str); 8] = [
        (&["flatten", "--tol", "-1"], "tolerance"),
        (&["flatten", "--tol=-1"], "tolerance"),
        (&["flatten", "--tol", "NaN"], "tolerance"),
        (&["flatten", "--shear-limit", "120"], "shear limit"),
        (&["flatten", "--method", "conformal"], "conformal"),
        (&["flatten", "--max-iters", "-3"], "-3"),
        (&["flatten", "--anderson", "51"], "anderson"),
        (&["flatten", "--lbfgs", "51"], "lbfgs_history"),
    ];
    for (args, needle) in cases {
        let o = weft(dir.path(), args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert_no_panic_text(&o);
    }
    assert!(!dir.path().join("flattened.obj").exists());
}

#[test]
fn unwritable_output_is_a_failure_not_bad_input() {
    let dir = TempDir::new("unwritable");
    let o = weft(dir.path(), &["flatten", "-o", "no/such/folder/out.obj"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no/such/folder/out.obj"),
        "{}",
        stderr(&o)
    );
    assert_no_panic_text(&o);
}

#[test]
fn help_and_version_exit_zero() {
    let dir = TempDir::new("help");
    let h = weft(dir.path(), &["flatten", "--help"]);
    assert_eq!(code(&h), 0);
    for flag in [
        "--output",
        "--method",
        "--shear-limit",
        "--max-iters",
        "--tol",
        "--json",
    ] {
        assert!(stdout(&h).contains(flag), "help lacks {flag}");
    }
    let v = weft(dir.path(), &["--version"]);
    assert_eq!(code(&v), 0);
    assert!(stdout(&v).contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn bench_prints_a_table_row_per_mesh() {
    let dir = TempDir::new("bench");
    let meshes = dir.path().join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    std::fs::copy(bundled(), meshes.join("saddle_copy.obj")).unwrap();
    let o = weft(
        dir.path(),
        &[
            "bench",
            "--runs",
            "1",
            "--no-generated",
            "--meshes",
            "meshes",
        ],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("machine:") && out.contains("command: `weft bench"),
        "{out}"
    );
    let row = out
        .lines()
        .find(|l| l.starts_with("| saddle_copy |"))
        .unwrap_or_else(|| panic!("no row for the mesh:\n{out}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    assert_eq!(cells[3], "2048", "faces: {row}");
    assert_eq!(cells[5], "yes", "converged: {row}");
    let avg: f64 = cells[9].parse().unwrap();
    assert!(avg > 0.0 && avg < 1e-3, "{row}");
    // The saddle does not fold: no outline crossing by default.
    assert!(out.contains("| flipped | crossings |"), "{out}");
    assert_eq!(cells[12], "0", "crossings: {row}");
    let missing = weft(dir.path(), &["bench", "--meshes", "nowhere"]);
    assert_eq!(code(&missing), 2);
}

/// The names in `dir`, sorted (hidden temporaries too).
fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs `weft ARGS` with stdout a pipe whose reader has gone before weft writes.
fn with_closed_stdout(dir: &Path, args: &[&str]) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .env("RUST_BACKTRACE", "1")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

#[test]
fn closed_stdout_is_no_error() {
    // `weft flatten --json | true`, `weft check X | head -1`, `weft flatten -o - | head`:
    // the reader is gone, the work is done; exit as if it had read everything, quietly.
    let dir = TempDir::new("epipe");
    let saddle = bundled();
    let saddle = saddle.to_str().unwrap();
    for args in [
        &["flatten", "--json", "-q"][..],
        &["flatten", "-o", "-", "-q"],
        &["check", saddle],
        &["--help"],
    ] {
        let o = with_closed_stdout(dir.path(), args);
        assert_eq!(code(&o), 0, "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), "", "{args:?}");
    }
    // An invalid mesh keeps its verdict.
    let bad = dir.path().join("two.obj");
    std::fs::write(
        &bad,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 0\nv 6 5 0\nv 5 6 0\nf 1 2 3\nf 4 5 6\n",
    )
    .unwrap();
    let o = with_closed_stdout(dir.path(), &["check", bad.to_str().unwrap()]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert_eq!(stderr(&o), "");
}

#[test]
fn usage_errors_start_with_weft_error_and_exit_2() {
    let dir = TempDir::new("usage");
    for args in [
        &["flatten", "--bogus"][..],
        &["flatten", "--method"],
        &["flatten", "--svg"],
        &["frobnicate"],
        &[],
        &[
            "deform",
            "flat.obj",
            "--handles",
            "h.txt",
            "--gravity",
            "1,2",
        ],
        &["flatten", "--svg", "a.svg", "--no-pattern"],
    ] {
        let o = weft(dir.path(), args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).starts_with("weft: error: "),
            "{args:?}: {}",
            stderr(&o)
        );
        assert!(
            !stderr(&o)[1..].contains("\nerror:"),
            "{args:?}: {}",
            stderr(&o)
        );
        assert_no_panic_text(&o);
    }
    assert!(files(dir.path()).is_empty());
}

#[test]
fn flatten_writes_no_file_it_was_not_asked_for() {
    let dir = TempDir::new("implicit");
    let d = dir.path();
    // A pattern.svg of the user's beside the output stays as it is.
    std::fs::create_dir(d.join("work")).unwrap();
    let mine = d.join("work/pattern.svg");
    std::fs::write(&mine, "<svg>mine</svg>").unwrap();
    let o = weft(d, &["flatten", "-o", "work/out.obj", "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&mine).unwrap(), "<svg>mine</svg>");
    assert_eq!(files(&d.join("work")), ["out.obj", "pattern.svg"]);
    // -o .../pattern.svg gets the OBJ, not an SVG written over it.
    let o = weft(d, &["flatten", "-o", "work/pattern.svg", "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        std::fs::read(&mine).unwrap(),
        std::fs::read(d.join("work/out.obj")).unwrap()
    );
}

#[test]
fn svg_is_drawn_from_the_solvers_uv() {
    let dir = TempDir::new("svg");
    let d = dir.path();
    let o = weft(
        d,
        &["flatten", "-o", "piece.obj", "--svg", "piece.svg", "-q"],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(files(d), ["piece.obj", "piece.svg"]);
    // The SVG is exactly the pattern of the OBJ's v and vt.
    let (mesh, uv) = weft::mesh::read_obj_with_uv(&d.join("piece.obj")).unwrap();
    let piece = weft::Piece::new(&mesh, &uv.unwrap(), &Default::default()).unwrap();
    let expected = weft::export::pattern_svg(&piece, &Default::default()).unwrap();
    let svg = std::fs::read_to_string(d.join("piece.svg")).unwrap();
    assert_eq!(svg, expected);
    // Without reading the OBJ back: -o /dev/null still gives the same SVG.
    let o = weft(
        d,
        &["flatten", "-o", "/dev/null", "--svg", "again.svg", "-q"],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(d.join("again.svg")).unwrap(),
        expected
    );
    // --svg - puts it on stdout.
    let o = weft(d, &["flatten", "-o", "/dev/null", "--svg", "-", "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(stdout(&o), expected);
}

#[test]
fn dash_and_special_files_as_output() {
    let dir = TempDir::new("stdout");
    let d = dir.path();
    let o = weft(d, &["flatten", "-o", "file.obj", "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = weft(d, &["flatten", "-o", "-", "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(o.stdout, std::fs::read(d.join("file.obj")).unwrap());
    assert_eq!(files(d), ["file.obj"]);
    // stdout holds one thing only.
    let o = weft(d, &["flatten", "-o", "-", "--json", "-q"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("stdout") && stderr(&o).contains("--json"));
    if Path::new("/dev/null").exists() {
        let o = weft(d, &["flatten", "-o", "/dev/null"]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        assert_eq!(files(d), ["file.obj"]);
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            let meta = std::fs::metadata("/dev/null").unwrap();
            assert!(meta.file_type().is_char_device());
        }
    }
    if Path::new("/dev/full").exists() {
        let o = weft(d, &["flatten", "-o", "/dev/full", "-q"]);
        assert_eq!(code(&o), 1, "{}", stderr(&o));
        assert!(
            stderr(&o).starts_with("weft: error: cannot write /dev/full: "),
            "{}",
            stderr(&o)
        );
    }
}

#[test]
fn dev_stdout_into_a_closed_pipe_does_not_hang() {
    // `weft flatten -o /dev/stdout | head -c 10`.
    use std::io::Read;
    if !Path::new("/dev/stdout").exists() {
        return;
    }
    let dir = TempDir::new("devstdout");
    let mut child = Command::new(BIN)
        .args(["flatten", "-o", "/dev/stdout", "-q"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 10];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    assert_eq!(&head, b"# written ");
    // The pipe is closed now; the process must end on its own.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("weft flatten -o /dev/stdout hangs after its reader has gone");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    assert_eq!(status.code(), Some(0));
    assert_eq!(files(dir.path()), Vec::<String>::new());
}

#[test]
fn output_equal_to_an_input_is_refused_unless_forced() {
    let dir = TempDir::new("same");
    let d = dir.path();
    let original = std::fs::read(bundled()).unwrap();
    std::fs::write(d.join("in.obj"), &original).unwrap();
    let o = weft(d, &["flatten", "in.obj", "-o", "in.obj", "-q"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("-o in.obj is the input") && stderr(&o).contains("--force"),
        "{}",
        stderr(&o)
    );
    // Also under another name of the same file.
    std::fs::create_dir(d.join("sub")).unwrap();
    let o = weft(d, &["flatten", "in.obj", "-o", "./sub/../in.obj", "-q"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert_eq!(std::fs::read(d.join("in.obj")).unwrap(), original);
    let o = weft(d, &["flatten", "in.obj", "-o", "in.obj", "-q", "--force"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (_, uv) = weft::mesh::read_obj_with_uv(&d.join("in.obj")).unwrap();
    assert!(uv.is_some(), "--force replaced the input by the flattening");
    // The other commands, and two outputs on one file.
    std::fs::write(d.join("h.txt"), "0 0 0 0\n").unwrap();
    for args in [
        &["flatten", "in.obj", "-o", "a.obj", "--svg", "a.obj"][..],
        &["isolines", "in.obj", "--spacing", "0.5", "-o", "in.obj"],
        &["export", "in.obj", "--svg", "in.obj"],
        &["export", "in.obj", "--svg", "p.svg", "--dxf", "p.svg"],
        &["deform", "in.obj", "--handles", "h.txt", "-o", "in.obj"],
        &["deform", "in.obj", "--handles", "h.txt", "-o", "h.txt"],
    ] {
        let before = files(d);
        let o = weft(d, args);
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).starts_with("weft: error: -"),
            "{args:?}: {}",
            stderr(&o)
        );
        assert_eq!(files(d), before, "{args:?}");
    }
}

#[cfg(unix)]
#[test]
fn a_failed_write_keeps_the_previous_output() {
    // A file size limit makes the write fail part way, as a full disk does: with SIGXFSZ
    // ignored write(2) fails (EFBIG), without it the process is killed mid-write, as by
    // Ctrl-C. Either way the previous result stays byte for byte.
    let dir = TempDir::new("atomic");
    let d = dir.path();
    let o = weft(d, &["flatten", "-o", "out.obj", "-q"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let good = std::fs::read(d.join("out.obj")).unwrap();
    assert!(
        good.len() > 64 * 1024,
        "the output is larger than the limit"
    );
    let limited = |trap: &str| {
        Command::new("sh")
            .arg("-c")
            .arg(format!("{trap} ulimit -f 16 && exec \"$0\" \"$@\""))
            .arg(BIN)
            .args(["flatten", "--max-iters", "3", "-o", "out.obj", "-q"])
            .current_dir(d)
            .output()
            .unwrap()
    };
    let o = limited("trap '' XFSZ;");
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).starts_with("weft: error: cannot write out.obj: "),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(d.join("out.obj")).unwrap(), good);
    assert_eq!(files(d), ["out.obj"], "the temporary is removed");
    let o = limited("");
    assert!(!o.status.success(), "killed by SIGXFSZ");
    assert_eq!(std::fs::read(d.join("out.obj")).unwrap(), good);
}
