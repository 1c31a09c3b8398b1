//! `weft-bench --series` as it is run: the built binary, two small sizes, one run each. The
//! table must have its columns and sane numbers (sizes within 10%, iterations, a finite
//! small error, peak memory on Linux) and the plot must be well-formed SVG with drawn lines.
//! (That `weft flatten --json` carries the per-phase fields the series reads is
//! `cli_flatten_json.rs`.)

use crate::cli_common::weft_bench;
use crate::temp_dir::TempDir;
use serde_json::Value;

/// The cells of the markdown table row whose first cell is `mesh`.
fn row<'a>(table: &'a str, mesh: &str) -> Vec<&'a str> {
    let line = table
        .lines()
        .find(|l| l.starts_with(&format!("| {mesh} |")))
        .unwrap_or_else(|| panic!("no row for {mesh}:\n{table}"));
    line.trim_matches('|').split('|').map(str::trim).collect()
}

const COLUMNS: [&str; 16] = [
    "mesh",
    "faces",
    "vertices",
    "whole s",
    "read s",
    "validate s",
    "LSCM s",
    "factor s",
    "iterations s",
    "local ms/it",
    "global ms/it",
    "iterations",
    "error_avg",
    "flipped",
    "peak MB",
    "whole ÷ n ln n",
];

#[test]
fn series_reports_every_phase_and_plots() {
    let dir = TempDir::new("series");
    let svg = dir.path().join("OUT.svg");
    let json = dir.path().join("rows.json");
    let o = weft_bench(
        dir.path(),
        &[
            "--series",
            "--sizes",
            "3000,6000",
            "--runs",
            "1",
            "--plot",
            svg.to_str().unwrap(),
            "--json-out",
            json.to_str().unwrap(),
        ],
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "exit {:?}\nstdout:\n{out}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    let header = out
        .lines()
        .find(|l| l.starts_with("| mesh |"))
        .unwrap_or_else(|| panic!("no table header:\n{out}"));
    let columns: Vec<&str> = header.trim_matches('|').split('|').map(str::trim).collect();
    assert_eq!(columns, COLUMNS, "columns of\n{out}");

    for family in ["hemisphere", "sheet"] {
        for size in [3000.0, 6000.0] {
            let cells = row(&out, &format!("{family} {size}"));
            assert_eq!(cells.len(), COLUMNS.len(), "{family} {size}: {cells:?}");
            let cell = |name: &str| cells[COLUMNS.iter().position(|c| *c == name).unwrap()];
            let number = |name: &str| -> f64 {
                cell(name)
                    .parse()
                    .unwrap_or_else(|_| panic!("{family} {size} {name}: {:?}", cell(name)))
            };
            let faces = number("faces");
            assert!(
                (faces / size - 1.0).abs() <= 0.10,
                "{family} {size}: {faces} faces"
            );
            assert!(number("vertices") > 0.0);
            assert!(number("iterations") >= 1.0, "{family} {size}: {cells:?}");
            let error = number("error_avg");
            assert!(
                error.is_finite() && error < 1.0,
                "{family} {size}: error_avg {error}"
            );
            // The timing columns, "whole s" to "global ms/it".
            for phase in &COLUMNS[3..11] {
                let t = number(phase);
                assert!(t.is_finite() && t >= 0.0, "{family} {size} {phase}: {t}");
            }
            // The parent's wall time holds the child's phases.
            assert!(number("whole s") >= number("LSCM s") + number("iterations s"));
            if cfg!(target_os = "linux") {
                assert!(number("peak MB") > 0.0, "{family} {size}: {cells:?}");
            }
        }
    }
    assert!(out.contains("Growth exponents"), "{out}");

    let text = std::fs::read_to_string(&svg).expect("the plot was written");
    let doc = roxmltree::Document::parse(&text).expect("the plot is well-formed XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let drawn = doc
        .descendants()
        .filter(|n| matches!(n.tag_name().name(), "polyline" | "path"))
        .count();
    assert!(drawn >= 4, "{drawn} polylines/paths in the plot");

    let rows: Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("--json-out was written"))
            .expect("--json-out is JSON");
    let rows = rows["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 4);
    for r in rows {
        let runs = r["runs"].as_array().expect("runs");
        assert_eq!(runs.len(), 1);
        assert!(runs[0]["wall_seconds"].as_f64().unwrap() > 0.0);
        assert!(runs[0]["child"]["seconds_factor"].is_number(), "{r}");
    }
}
