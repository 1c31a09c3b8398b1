//! `weft-bench --series`: how the time grows with the mesh size.
//!
//! For every size in --sizes and every generated family (`generate::irregular_hemisphere`,
//! `generate::irregular_sheet`: well-shaped irregular triangles, shuffled vertex order) the
//! mesh is written to a temporary OBJ and flattened --runs times by a **child process**,
//! the `weft` executable beside this one running
//! `weft flatten TMP.obj -o TMP_out.obj --json --no-pattern -q`.
//! A child per run is what users pay (process start, reading, validation, LSCM, iterations,
//! writing, teardown) and gives each run its own peak memory (VmHWM); the parent times the
//! child from spawn to exit and reads the per-phase times from its JSON. The table shows
//! medians; the growth exponents are least-squares slopes of ln(seconds) against ln(faces)
//! over the sizes ≥ 10k (below that constant costs dominate), and `whole ÷ n ln n` is the
//! whole time over n ln n relative to the 10k point of the same family, so that the claim
//! "no faster than about n log n" can be read off directly (it stays near 1).

use crate::args::{solver_options, BenchArgs, Family};
use crate::catalogue::{
    build_profile, command_line, in_scratch_dir, machine, median, report_header, shared_cases,
    utc_date,
};
use crate::Failure;
use clap::ValueEnum;
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;
use weft::{generate, Mesh, SolverOptions};

/// The seed of every generated mesh: the series is the same on every machine.
const SEED: u64 = 1;

/// The face count the growth fits start at and the ratio column is normalised to.
const REFERENCE_FACES: u64 = 10_000;

/// One mesh of the series.
struct Case {
    /// "hemisphere", "sheet", or "file" (a mesh of --meshes DIR).
    family: &'static str,
    name: String,
    /// The requested face count (generated meshes only).
    target: Option<u64>,
    path: PathBuf,
}

/// The part of the child's `weft flatten --json` object the table uses. Fields added with
/// the series are optional so that an older binary's JSON still parses.
#[derive(Deserialize, Clone)]
struct ChildReport {
    vertices: usize,
    faces: usize,
    iterations: u32,
    seconds_read: f64,
    seconds_lscm: f64,
    seconds_iterations: f64,
    error_avg: Option<f64>,
    flipped: u32,
    seconds_validate: Option<f64>,
    seconds_factor: Option<f64>,
    seconds_local: Option<f64>,
    seconds_global: Option<f64>,
    peak_memory_bytes: Option<u64>,
}

/// One child run: the parent's wall time and the child's whole JSON object.
#[derive(Serialize)]
struct RunRecord {
    wall_seconds: f64,
    child: serde_json::Value,
}

/// The medians over the runs of one mesh (None where the child did not report the value).
#[derive(Serialize, Clone, Default)]
struct Medians {
    whole: f64,
    read: f64,
    validate: Option<f64>,
    lscm: f64,
    factor: Option<f64>,
    iterations_seconds: f64,
    local_ms_per_iteration: Option<f64>,
    global_ms_per_iteration: Option<f64>,
    iterations: f64,
    error_avg: Option<f64>,
    flipped: f64,
    peak_memory_mb: Option<f64>,
}

#[derive(Serialize)]
struct Row {
    family: &'static str,
    mesh: String,
    target_faces: Option<u64>,
    faces: usize,
    vertices: usize,
    /// None when a run failed (then `failure` says why).
    median: Option<Medians>,
    failure: Option<String>,
    runs: Vec<RunRecord>,
    /// Whole seconds / (n ln n), relative to the family's reference (10k) row.
    whole_over_nlogn: Option<f64>,
}

/// The fitted exponents of one family.
#[derive(Serialize)]
struct Growth {
    family: &'static str,
    points: usize,
    whole: Option<f64>,
    lscm: Option<f64>,
    factor: Option<f64>,
    iterations_seconds: Option<f64>,
    /// Local + global time per iteration: the growth with the iteration count factored out.
    per_iteration: Option<f64>,
    iterations: Option<f64>,
    /// The slope of n ln n itself over the same sizes (what "about n log n" means here).
    n_log_n: Option<f64>,
}

pub fn run(args: &BenchArgs) -> Result<u8, Failure> {
    let options = solver_options(args)?;
    let exe = weft_beside_me()?;
    in_scratch_dir("weft-bench-series", |scratch| {
        series_in(args, &options, &exe, scratch)
    })
}

/// The `weft` executable in the folder of this one: `cargo build --release --features bench`
/// builds both there, from the same sources.
fn weft_beside_me() -> Result<PathBuf, Failure> {
    let me = std::env::current_exe()
        .map_err(|e| Failure::other(format!("cannot locate the weft-bench executable: {e}")))?;
    let exe = me.with_file_name(format!("weft{}", std::env::consts::EXE_SUFFIX));
    if exe.is_file() {
        Ok(exe)
    } else {
        Err(Failure::other(format!(
            "the series runs {} in child processes, and there is no such file: build it with \
             `cargo build --release --features bench`",
            exe.display()
        )))
    }
}

fn series_in(
    args: &BenchArgs,
    options: &SolverOptions,
    exe: &Path,
    scratch: &Path,
) -> Result<u8, Failure> {
    let mut cases = Vec::new();
    if !args.no_generated {
        for family in families(args.family) {
            for &size in &args.sizes {
                cases.push(Case {
                    family: family_name(family),
                    name: format!("{} {size}", family_name(family)),
                    target: Some(size),
                    path: scratch.join(format!("{}-{size}.obj", family_name(family))),
                });
            }
        }
    }
    // Shared meshes only when asked for: the series is about generated sizes.
    if let Some(dir) = &args.meshes {
        let (_, files) = shared_cases(Some(dir))?;
        cases.extend(files.into_iter().map(|c| Case {
            family: "file",
            name: c.name,
            target: None,
            path: c.path,
        }));
    }
    if cases.is_empty() {
        return Err(Failure::input("no meshes to benchmark"));
    }
    let tty = std::io::stderr().is_terminal();
    let out_path = scratch.join("out.obj");
    let mut rows = Vec::new();
    for case in &cases {
        if let Some(target) = case.target {
            // Generated one at a time and dropped once written: the parent stays small.
            let mesh = generate_mesh(case.family, target);
            write_plain_obj(&case.path, &mesh)?;
        }
        rows.push(measure(case, args, exe, &out_path, tty));
        if case.target.is_some() {
            let _ = std::fs::remove_file(&case.path);
        }
    }
    if tty {
        eprint!("\r{:72}\r", "");
    }
    normalise(&mut rows);
    let growth: Vec<Growth> = ["hemisphere", "sheet"]
        .into_iter()
        .filter(|f| rows.iter().any(|r| r.family == *f))
        .map(|f| fit(f, &rows))
        .collect();
    let report = render(args, options, &rows, &growth);
    crate::output::print("the report", &report)?;
    if let Some(path) = &args.plot {
        let svg = plot(&rows).map_err(|e| Failure::other(format!("cannot draw the plot: {e}")))?;
        crate::output::write_text(path, "the plot", &svg)?;
    }
    if let Some(path) = &args.json_out {
        let json = serde_json::json!({
            "weft_version": env!("CARGO_PKG_VERSION"),
            "build": build_profile(),
            "machine": machine(),
            "command": command_line(),
            "date": utc_date(),
            "runs": args.runs,
            "method": options.method,
            "max_iterations": options.max_iterations,
            "stop_rule": options.stop_rule,
            "tolerance": options.tolerance,
            "anderson_history": options.anderson_history,
            "lbfgs_history": options.lbfgs_history,
            "rows": rows,
            "growth": growth,
        });
        let text = serde_json::to_string_pretty(&json)
            .map_err(|e| Failure::other(format!("cannot encode the JSON rows: {e}")))?;
        crate::output::write_text(path, "the JSON rows", &(text + "\n"))?;
    }
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| r.failure.is_some())
        .map(|r| r.mesh.as_str())
        .collect();
    if failed.is_empty() {
        Ok(0)
    } else {
        Err(Failure::other(format!("failed on: {}", failed.join(", "))))
    }
}

fn families(f: Family) -> Vec<Family> {
    match f {
        Family::All => vec![Family::Hemisphere, Family::Sheet],
        one => vec![one],
    }
}

fn family_name(f: Family) -> &'static str {
    match f {
        Family::Hemisphere => "hemisphere",
        Family::Sheet => "sheet",
        Family::All => "all",
    }
}

fn generate_mesh(family: &str, target: u64) -> Mesh {
    match family {
        "hemisphere" => generate::irregular_hemisphere(target as usize, SEED),
        _ => generate::irregular_sheet(target as usize, SEED),
    }
}

/// Writes `v` and `f` lines only: an input to be flattened has no uv, and zero `vt` lines
/// (what `export::write_obj` would add) would inflate the child's read time by a third.
fn write_plain_obj(path: &Path, mesh: &Mesh) -> Result<(), Failure> {
    weft::io::write_file(path, |w| {
        for p in mesh.positions() {
            writeln!(w, "v {} {} {}", p[0], p[1], p[2])?;
        }
        for t in mesh.triangles() {
            writeln!(w, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
        }
        Ok(())
    })
    .map_err(|e| Failure::other(e.message))
}

/// The child's arguments: the mesh, the scratch output, and the solver options of `args`.
fn child_args(case: &Case, args: &BenchArgs, out: &Path) -> Vec<String> {
    let method = args
        .iteration
        .method
        .to_possible_value()
        .map(|v| v.get_name().to_string())
        .unwrap_or_default();
    vec![
        "flatten".into(),
        case.path.display().to_string(),
        "-o".into(),
        out.display().to_string(),
        "--json".into(),
        "--no-pattern".into(),
        "-q".into(),
        // A benchmark times pieces that fold too (Octo_cut2); their exit status 3 is no failure.
        "--allow-overlap".into(),
        "--method".into(),
        method,
        "--max-iters".into(),
        args.iteration.max_iters.to_string(),
        "--stop-rule".into(),
        weft::StopRule::from(args.iteration.stop_rule).name().into(),
        "--tol".into(),
        args.iteration.tol.to_string(),
        "--anderson".into(),
        args.iteration.anderson.to_string(),
        "--lbfgs".into(),
        args.iteration.lbfgs.to_string(),
    ]
}

/// Runs the child `--runs` times on one mesh and takes the medians.
fn measure(case: &Case, args: &BenchArgs, exe: &Path, out: &Path, tty: bool) -> Row {
    let child_args = child_args(case, args, out);
    let mut runs = Vec::new();
    let mut reports = Vec::new();
    let mut failure = None;
    for r in 0..args.runs {
        if tty {
            eprint!(
                "\rweft-bench --series: {} run {}/{}   ",
                case.name,
                r + 1,
                args.runs
            );
        }
        match run_child(exe, &child_args) {
            Ok((wall, value, report)) => {
                runs.push(RunRecord {
                    wall_seconds: wall,
                    child: value,
                });
                reports.push((wall, report));
            }
            Err(m) => {
                failure = Some(m);
                break;
            }
        }
    }
    let (faces, vertices) = reports
        .last()
        .map(|(_, r)| (r.faces, r.vertices))
        .unwrap_or((0, 0));
    let median = (failure.is_none() && !reports.is_empty()).then(|| medians(&reports));
    Row {
        family: case.family,
        mesh: case.name.clone(),
        target_faces: case.target,
        faces,
        vertices,
        median,
        failure,
        runs,
        whole_over_nlogn: None,
    }
}

/// One child run: (wall seconds from spawn to exit, the JSON object, its parsed fields).
fn run_child(exe: &Path, args: &[String]) -> Result<(f64, serde_json::Value, ChildReport), String> {
    let start = Instant::now();
    let output = Command::new(exe)
        .args(args)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
    let wall = start.elapsed().as_secs_f64();
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let last = stderr
            .lines()
            .rev()
            .find(|l| l.starts_with("weft:"))
            .unwrap_or("");
        return Err(format!(
            "weft flatten exited with {}: {last}",
            output.status
        ));
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    let line = stdout
        .lines()
        .rev()
        .find(|l| l.trim_start().starts_with('{'))
        .ok_or_else(|| "weft flatten printed no JSON object".to_string())?;
    let value: serde_json::Value =
        serde_json::from_str(line).map_err(|e| format!("bad JSON from weft flatten: {e}"))?;
    let report = ChildReport::deserialize(&value)
        .map_err(|e| format!("unexpected JSON from weft flatten: {e}"))?;
    Ok((wall, value, report))
}

/// The median of `f` over the reports, None if any report lacks the value.
fn median_of(
    reports: &[(f64, ChildReport)],
    f: impl Fn(f64, &ChildReport) -> Option<f64>,
) -> Option<f64> {
    let mut xs: Vec<f64> = reports
        .iter()
        .map(|(w, r)| f(*w, r))
        .collect::<Option<_>>()?;
    Some(median(&mut xs))
}

fn medians(reports: &[(f64, ChildReport)]) -> Medians {
    let per_iteration = |total: Option<f64>, r: &ChildReport| {
        total
            .filter(|_| r.iterations > 0)
            .map(|t| 1e3 * t / r.iterations as f64)
    };
    Medians {
        whole: median_of(reports, |w, _| Some(w)).unwrap_or(f64::NAN),
        read: median_of(reports, |_, r| Some(r.seconds_read)).unwrap_or(f64::NAN),
        validate: median_of(reports, |_, r| r.seconds_validate),
        lscm: median_of(reports, |_, r| Some(r.seconds_lscm)).unwrap_or(f64::NAN),
        factor: median_of(reports, |_, r| r.seconds_factor),
        iterations_seconds: median_of(reports, |_, r| Some(r.seconds_iterations))
            .unwrap_or(f64::NAN),
        local_ms_per_iteration: median_of(reports, |_, r| per_iteration(r.seconds_local, r)),
        global_ms_per_iteration: median_of(reports, |_, r| per_iteration(r.seconds_global, r)),
        iterations: median_of(reports, |_, r| Some(r.iterations as f64)).unwrap_or(f64::NAN),
        error_avg: median_of(reports, |_, r| r.error_avg),
        flipped: median_of(reports, |_, r| Some(r.flipped as f64)).unwrap_or(f64::NAN),
        peak_memory_mb: median_of(reports, |_, r| {
            r.peak_memory_bytes.map(|b| b as f64 / (1024.0 * 1024.0))
        }),
    }
}

/// The family's reference row: the one whose requested size is nearest 10k (log distance).
fn reference<'a>(family: &str, rows: &'a [Row]) -> Option<&'a Row> {
    let distance = |r: &Row| {
        (r.target_faces.unwrap_or(1) as f64 / REFERENCE_FACES as f64)
            .ln()
            .abs()
    };
    rows.iter()
        .filter(|r| r.family == family && r.median.is_some() && r.faces > 1)
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
}

fn n_log_n(n: usize) -> f64 {
    n as f64 * (n as f64).ln()
}

/// Fills `whole_over_nlogn` for the generated rows.
fn normalise(rows: &mut [Row]) {
    let refs: Vec<(&'static str, f64)> = ["hemisphere", "sheet"]
        .into_iter()
        .filter_map(|f| {
            let r = reference(f, rows)?;
            Some((f, r.median.as_ref()?.whole / n_log_n(r.faces)))
        })
        .collect();
    for row in rows.iter_mut() {
        let Some((_, per)) = refs.iter().find(|(f, _)| *f == row.family) else {
            continue;
        };
        if let Some(m) = &row.median {
            if row.faces > 1 {
                row.whole_over_nlogn = Some(m.whole / n_log_n(row.faces) / per);
            }
        }
    }
}

/// Least-squares slope of ln y against ln x; None with fewer than two usable points.
fn slope(points: &[(f64, f64)]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0 && y.is_finite())
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

fn fit(family: &'static str, rows: &[Row]) -> Growth {
    let used: Vec<(&Row, &Medians)> = rows
        .iter()
        .filter(|r| r.family == family && r.target_faces.is_some_and(|t| t >= REFERENCE_FACES))
        .filter_map(|r| Some((r, r.median.as_ref()?)))
        .collect();
    let series = |f: &dyn Fn(&Medians) -> Option<f64>| {
        let pts: Vec<(f64, f64)> = used
            .iter()
            .filter_map(|(r, m)| Some((r.faces as f64, f(m)?)))
            .collect();
        slope(&pts)
    };
    Growth {
        family,
        points: used.len(),
        whole: series(&|m| Some(m.whole)),
        lscm: series(&|m| Some(m.lscm)),
        factor: series(&|m| m.factor),
        iterations_seconds: series(&|m| Some(m.iterations_seconds)),
        per_iteration: series(&|m| Some(m.local_ms_per_iteration? + m.global_ms_per_iteration?)),
        iterations: series(&|m| Some(m.iterations)),
        n_log_n: slope(
            &used
                .iter()
                .map(|(r, _)| (r.faces as f64, n_log_n(r.faces)))
                .collect::<Vec<_>>(),
        ),
    }
}

fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.filter(|v| v.is_finite())
        .map(f)
        .unwrap_or_else(|| "—".to_string())
}

/// A count that is usually whole (a median of an even number of runs may end in .5).
fn count(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

fn render(args: &BenchArgs, options: &SolverOptions, rows: &[Row], growth: &[Growth]) -> String {
    let mut s = report_header(
        "weft-bench --series",
        args,
        options,
        ", one child process `weft flatten --json` per run",
    );
    s += "- whole = the child process from spawn to exit, timed by the parent (start, read, \
          validate, LSCM, iterations, write OBJ, exit); read, validate, LSCM, iterations = the \
          child's own phase times (iterations include the factorisation, done on the first \
          one); local / global = per iteration; peak = the child's VmHWM\n";
    s += &format!(
        "- whole ÷ n ln n: relative to the row nearest {REFERENCE_FACES} faces of the same family \
         (1 = growing exactly like n log n)\n\n"
    );
    s += "| mesh | faces | vertices | whole s | read s | validate s | LSCM s | factor s | iterations s | local ms/it | global ms/it | iterations | error_avg | flipped | peak MB | whole ÷ n ln n |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for row in rows {
        match (&row.median, &row.failure) {
            (Some(m), _) => {
                s += &format!(
                    "| {} | {} | {} | {:.3} | {:.3} | {} | {:.3} | {} | {:.3} | {} | {} | {} | {} | {} | {} | {} |\n",
                    row.mesh,
                    row.faces,
                    row.vertices,
                    m.whole,
                    m.read,
                    opt(m.validate, |v| format!("{v:.3}")),
                    m.lscm,
                    opt(m.factor, |v| format!("{v:.3}")),
                    m.iterations_seconds,
                    opt(m.local_ms_per_iteration, |v| format!("{v:.3}")),
                    opt(m.global_ms_per_iteration, |v| format!("{v:.3}")),
                    count(m.iterations),
                    opt(m.error_avg, |v| format!("{v:.3e}")),
                    count(m.flipped),
                    opt(m.peak_memory_mb, |v| format!("{v:.1}")),
                    opt(row.whole_over_nlogn, |v| format!("{v:.2}")),
                );
            }
            (None, failure) => {
                s += &format!(
                    "| {} | — | — | failed: {} | — | — | — | — | — | — | — | — | — | — | — | — |\n",
                    row.mesh,
                    failure.as_deref().unwrap_or("no run").replace('|', "\\|")
                );
            }
        }
    }
    if !growth.is_empty() {
        s += &format!(
            "\nGrowth exponents (least-squares slope of ln seconds against ln faces, sizes ≥ {REFERENCE_FACES}; \
             n ln n itself has the slope in the last column):\n\n"
        );
        s += "| family | sizes fitted | whole | LSCM | factor | iterations s | per iteration (local + global) | iteration count | n ln n |\n";
        s += "|---|---|---|---|---|---|---|---|---|\n";
        let e = |x: Option<f64>| opt(x, |v| format!("{v:.2}"));
        for g in growth {
            s += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                g.family,
                g.points,
                e(g.whole),
                e(g.lscm),
                e(g.factor),
                e(g.iterations_seconds),
                e(g.per_iteration),
                e(g.iterations),
                e(g.n_log_n)
            );
        }
    }
    s
}

/// A face count as a short axis label: 3k, 10k, 1M.
fn short_count(x: f64) -> String {
    if x >= 1e6 {
        format!("{}M", x / 1e6)
    } else if x >= 1e3 {
        format!("{}k", x / 1e3)
    } else {
        format!("{x}")
    }
}

/// The log–log plot of the medians against faces: whole, LSCM, factor and iterations per
/// family (hemisphere solid with circles, sheet dashed with triangles), the shared meshes'
/// whole times as crosses, and an n ln n line through each family's 10k whole point.
fn plot(rows: &[Row]) -> Result<String, String> {
    use plotters::prelude::*;
    type Pick = fn(&Medians) -> Option<f64>;
    let phases: [(&str, RGBColor, Pick); 4] = [
        ("whole", RGBColor(0, 0, 0), |m| Some(m.whole)),
        ("LSCM", RGBColor(31, 119, 180), |m| Some(m.lscm)),
        ("factor", RGBColor(44, 160, 44), |m| m.factor),
        ("iterations", RGBColor(214, 39, 40), |m| {
            Some(m.iterations_seconds)
        }),
    ];
    let points = |family: &str, pick: Pick| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.family == family)
            .filter_map(|r| Some((r.faces as f64, pick(r.median.as_ref()?)?)))
            .filter(|&(x, y)| x > 0.0 && y > 0.0 && y.is_finite())
            .collect()
    };
    // The axes span what is drawn: every phase of the generated families, the files' whole.
    let all: Vec<(f64, f64)> = ["hemisphere", "sheet"]
        .iter()
        .flat_map(|f| phases.iter().flat_map(move |p| points(f, p.2)))
        .chain(points("file", |m| Some(m.whole)))
        .collect();
    if all.is_empty() {
        return Err("no successful run to plot".to_string());
    }
    let (xmin, xmax) = all.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.0), b.max(p.0))
    });
    let (ymin, ymax) = all.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.1), b.max(p.1))
    });
    let (x0, x1) = (xmin / 1.5, xmax * 1.5);
    let (y0, y1) = (ymin / 2.0, ymax * 2.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 680)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "weft flatten: median seconds against faces (log-log)",
                ("sans-serif", 22),
            )
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("faces")
            .y_desc("seconds")
            .x_label_formatter(&|x| short_count(*x))
            .y_label_formatter(&|y| format!("{y}"))
            .draw()
            .map_err(|e| e.to_string())?;
        for family in ["hemisphere", "sheet"] {
            for &(phase, color, pick) in &phases {
                let pts = points(family, pick);
                if pts.is_empty() {
                    continue;
                }
                let style = color.stroke_width(2);
                let label = format!("{family} {phase}");
                if family == "hemisphere" {
                    chart
                        .draw_series(LineSeries::new(pts.clone(), style))
                        .map_err(|e| e.to_string())?
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                        .map_err(|e| e.to_string())?;
                } else {
                    chart
                        .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, style))
                        .map_err(|e| e.to_string())?
                        .label(label)
                        .legend(move |(x, y)| {
                            EmptyElement::at((x, y))
                                + PathElement::new(vec![(0, 0), (10, 0)], style)
                                + PathElement::new(vec![(14, 0), (24, 0)], style)
                        });
                    chart
                        .draw_series(
                            pts.iter()
                                .map(|&p| TriangleMarker::new(p, 5, color.filled())),
                        )
                        .map_err(|e| e.to_string())?;
                }
            }
            // n ln n through the family's reference (10k) whole point.
            if let Some(r) = reference(family, rows) {
                let (n0, t0) = (r.faces, r.median.as_ref().map_or(f64::NAN, |m| m.whole));
                let line: Vec<(f64, f64)> = (0..=40)
                    .map(|k| x0 * (x1 / x0).powf(k as f64 / 40.0))
                    .map(|x| (x, t0 * x * x.ln() / n_log_n(n0)))
                    .filter(|&(_, y)| y >= y0 && y <= y1)
                    .collect();
                let grey = if family == "hemisphere" {
                    RGBColor(150, 150, 150)
                } else {
                    RGBColor(200, 170, 120)
                };
                chart
                    .draw_series(LineSeries::new(line, grey.stroke_width(1)))
                    .map_err(|e| e.to_string())?
                    .label(format!(
                        "n ln n through {family} {} whole",
                        short_count(r.target_faces.unwrap_or(0) as f64)
                    ))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], grey));
            }
        }
        let files = points("file", |m| Some(m.whole));
        if !files.is_empty() {
            let purple = RGBColor(148, 103, 189);
            chart
                .draw_series(
                    files
                        .iter()
                        .map(|&p| Cross::new(p, 5, purple.stroke_width(2))),
                )
                .map_err(|e| e.to_string())?
                .label("meshes of --meshes, whole")
                .legend(move |(x, y)| Cross::new((x + 12, y), 5, purple.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law_is_its_exponent() {
        let pts: Vec<(f64, f64)> = [1e4, 3e4, 1e5, 3e5]
            .iter()
            .map(|&x: &f64| (x, 2.5 * x.powf(1.2)))
            .collect();
        assert!((slope(&pts).unwrap() - 1.2).abs() < 1e-12);
        assert_eq!(slope(&pts[..1]), None);
    }

    #[test]
    fn short_counts() {
        assert_eq!(short_count(3000.0), "3k");
        assert_eq!(short_count(1e6), "1M");
        assert_eq!(short_count(500.0), "500");
    }
}
