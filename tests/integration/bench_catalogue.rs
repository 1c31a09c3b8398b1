//! `weft-bench` (the catalogue) as it is run: the built binary on one copied mesh, one run;
//! the report names the machine and the command, the row has the mesh's faces, converges
//! and has a small error; a missing --meshes folder is bad input (exit 2).

use crate::cli_common::weft_bench;
use crate::temp_dir::TempDir;
use std::path::Path;
use std::process::Output;

fn code(o: &Output) -> i32 {
    o.status.code().expect("exited, not killed by a signal")
}

#[test]
fn bench_prints_a_table_row_per_mesh() {
    let dir = TempDir::new("bench");
    let meshes = dir.path().join("meshes");
    std::fs::create_dir_all(&meshes).unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/saddle.obj"),
        meshes.join("saddle_copy.obj"),
    )
    .unwrap();
    let o = weft_bench(
        dir.path(),
        &["--runs", "1", "--no-generated", "--meshes", "meshes"],
    );
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("machine:") && out.contains("command: `weft-bench"),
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
    let missing = weft_bench(dir.path(), &["--meshes", "nowhere"]);
    assert_eq!(code(&missing), 2);
}
