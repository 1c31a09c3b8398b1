//! `weft flatten --auto-cut` / `--seams seams.txt`: cut a non-disk mesh open, flatten the
//! cut mesh, write the result back on the original mesh, report the seams.
//!
//! Seam file format: one seam per line, whitespace-separated 0-based vertex indices of the
//! input mesh along an edge path (consecutive vertices must share an edge; a closed seam
//! repeats its first vertex at the end). Blank lines and text after `#` are ignored.
//! Errors name the file and line (a bad index, a pair that shares no edge): exit 2.
//!
//! With `--seams` alone the cut is exactly the seams (a result that is still not a disk
//! fails with the not-disk message, exit 2); with `--auto-cut` too, automatic cuts complete
//! it to a disk; `--auto-cut` alone cuts automatically.
//!
//! Output OBJ: the original `v` lines, one `vt` per cut vertex, `f a/ta b/tb c/tc`
//! ([`weft::io::obj::write_obj_cut`]); the `--svg` pattern is drawn from the cut mesh. The summary
//! and the JSON `cut` field list per seam the 3D length and both sides' uv lengths.

use crate::pipeline::{self, Outcome};
use crate::Failure;
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;
use weft::mesh::{cut_along, cut_to_disk, cut_to_disk_along, CutMesh};
use weft::seams::{seam_report, SeamLength};
use weft::SolverOptions;

/// What the cut produced, for the summary and the JSON report.
pub struct CutRun {
    pub cut: CutMesh,
    pub seams: Vec<SeamLength>,
    pub original_vertices: usize,
    pub seconds_cut: f64,
}

/// Reads a seam file (see the module docs).
pub fn read_seams(path: &Path) -> Result<(Vec<Vec<u32>>, Vec<usize>), Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        Failure::input(format!("cannot read the seam file {}: {e}", path.display()))
    })?;
    parse_seams(&text).map_err(|m| Failure::input(format!("{}: {m}", path.display())))
}

/// Parses seam text into the seams and the (1-based) line of each; the error names the line.
pub fn parse_seams(text: &str) -> Result<(Vec<Vec<u32>>, Vec<usize>), String> {
    weft::mesh::parse_seams(text).map_err(|e| e.message)
}

/// Reads `input`, cuts it, flattens the cut mesh and has `write(cut, uv)` write the
/// outputs (the OBJ on the original mesh: [`weft::io::obj::write_obj_cut`]). The cut keeps
/// every original vertex index, so `constraints` name vertices of the mesh as given (a
/// grain curve must then not cross a seam: its edges must survive the cut).
pub fn run(
    input: &Path,
    constraints: &weft::Constraints,
    options: &SolverOptions,
    auto_cut: bool,
    seams: Option<&Path>,
    progress: &mut dyn FnMut(u32, f64) -> ControlFlow<()>,
    write: impl FnOnce(&CutMesh, &[[f64; 2]]) -> Result<(), Failure>,
) -> Result<(Outcome, CutRun), Failure> {
    options.check().map_err(|e| Failure::from_weft(&e))?;
    let start = Instant::now();
    let mesh = pipeline::load(input)?;
    let t_read = start.elapsed().as_secs_f64();
    let t = Instant::now();
    let user = seams.map(read_seams).transpose()?;
    let label = |e: weft::Error, what: &str| {
        let mut f = Failure::from_weft(&e);
        f.message = format!("{what}: {}", f.message);
        f
    };
    let cut = match (&user, seams) {
        (Some((user, lines)), Some(path)) => {
            let what = path.display().to_string();
            if auto_cut {
                cut_to_disk_along(&mesh, user)
            } else {
                cut_along(&mesh, user)
            }
            .map_err(|e| label(with_line(e, lines), &what))?
        }
        _ => cut_to_disk(&mesh).map_err(|e| label(e, &input.display().to_string()))?,
    };
    let seconds_cut = t.elapsed().as_secs_f64();
    let mut outcome = pipeline::flatten_mesh(cut.mesh(), input, constraints, options, progress)?;
    // The report names the vertex of the mesh as given, not of the cut mesh.
    if let Some(g) = &mut outcome.grain {
        g.vertex = cut.vertex_map()[g.vertex as usize];
    }
    let t_write = Instant::now();
    write(&cut, &outcome.uv)?;
    outcome.timings.read = t_read;
    outcome.timings.write = t_write.elapsed().as_secs_f64();
    outcome.timings.total = start.elapsed().as_secs_f64();
    let report = seam_report(&cut, &outcome.uv).map_err(|e| Failure::from_weft(&e))?;
    let run = CutRun {
        original_vertices: mesh.vertex_count(),
        cut,
        seams: report,
        seconds_cut,
    };
    Ok((outcome, run))
}

/// "seam i, ..." in a library message becomes "seam i (line L), ...".
fn with_line(mut e: weft::Error, lines: &[usize]) -> weft::Error {
    if let Some(rest) = e.message.strip_prefix("seam ") {
        let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
        if let Some(line) = digits.parse::<usize>().ok().and_then(|i| lines.get(i)) {
            e.message = format!("seam {digits} (line {line}){}", &rest[digits.len()..]);
        }
    }
    e
}

/// The summary lines added after the flatten summary.
pub fn summary(run: &CutRun) -> String {
    let mut s = String::new();
    let user = run
        .cut
        .seams()
        .iter()
        .filter(|x| x.origin == weft::mesh::SeamOrigin::User)
        .count();
    s += &format!(
        "  cut             {} seam(s) ({user} user, {} automatic), {} edges; {} -> {} vertices \
         ({:.3} s)\n",
        run.seams.len(),
        run.seams.len() - user,
        run.cut.seam_edges().len(),
        run.original_vertices,
        run.cut.mesh().vertex_count(),
        run.seconds_cut
    );
    const LISTED: usize = 20;
    for r in run.seams.iter().take(LISTED) {
        let relative = if r.length_3d > 0.0 {
            r.difference / r.length_3d
        } else {
            0.0
        };
        s += &format!(
            "  seam {:<3} {:>9} {:>4} edges  3D {:.6}  uv left {:.6}  right {:.6}  \
             difference {:+.3e} ({:+.2e} relative)\n",
            r.seam,
            match r.origin {
                weft::mesh::SeamOrigin::User => "user",
                weft::mesh::SeamOrigin::Automatic => "automatic",
            },
            r.edges,
            r.length_3d,
            r.left_uv,
            r.right_uv,
            r.difference,
            relative
        );
    }
    if run.seams.len() > LISTED {
        s += &format!(
            "  ... and {} more seams (see --json)\n",
            run.seams.len() - LISTED
        );
    }
    s
}

/// The JSON `cut` field: counts and the seam report.
pub fn json(run: &CutRun) -> serde_json::Value {
    let max_difference = run
        .seams
        .iter()
        .map(|s| s.difference.abs())
        .fold(0.0, f64::max);
    serde_json::json!({
        "original_vertices": run.original_vertices,
        "cut_vertices": run.cut.mesh().vertex_count(),
        "seam_edges": run.cut.seam_edges().len(),
        "seconds_cut": run.seconds_cut,
        "max_abs_difference": max_difference,
        "seams": run.seams,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seam_text_parses_and_names_bad_lines() {
        let (s, lines) = parse_seams("# sleeve seam\n0 1 2\n\n  5\t6 # tail\n").unwrap();
        assert_eq!(s, vec![vec![0, 1, 2], vec![5, 6]]);
        assert_eq!(lines, [2, 4]);
        let e = parse_seams("0 1\n2 x\n").unwrap_err();
        assert!(e.contains("line 2") && e.contains("\"x\""), "{e}");
        assert!(parse_seams("# nothing\n").is_err());
        assert!(parse_seams("1 -2").unwrap_err().contains("line 1"));
    }
}
