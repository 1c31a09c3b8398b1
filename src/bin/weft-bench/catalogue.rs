//! `weft-bench` (the catalogue): per mesh, the median over N runs of the whole pipeline (read, validate,
//! LSCM, iterate, write to a temporary file) and of the flattening alone (the iterations,
//! LSCM excluded, as the paper times it), with the iterations, error_avg and flipped faces.
//! Meshes: every `*.obj` in ../shared/meshes (or --meshes DIR) plus generated ones
//! (`weft::generate`), each written to a temporary OBJ first so that every mesh goes
//! through the same pipeline. A markdown report goes to stdout.
//!
//! `--series` runs the scaling series instead (series.rs): sizes from 3k to 1M faces, one
//! child `weft flatten --json` process per run, per-phase medians and growth exponents.

use crate::args::{solver_options, BenchArgs, DEFAULT_MESHES};
use crate::pipeline::{self, Outcome};
use crate::Failure;
use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use weft::{generate, Constraints, Mesh, Method, SolverOptions};

/// The authors' code on ../shared/meshes (BENCHMARKS.md): iterations, seconds (flattening
/// only), error_avg, flipped.
const AUTHORS: [(&str, u32, f64, f64, u32); 4] = [
    ("pringles2", 59, 0.08, 5.91e-5, 0),
    ("cathead", 201, 0.024, 8.15e-1, 1),
    ("Octo_cut2", 162, 2.4, 2.87e-1, 26),
    ("bob", 374, 1.16, 1.01e-1, 0),
];

pub struct Case {
    pub name: String,
    pub source: &'static str,
    pub path: PathBuf,
}

struct Row {
    case: Case,
    result: Result<Measured, String>,
}

struct Measured {
    last: Outcome,
    whole: f64,
    flatten: f64,
    lscm: f64,
}

pub fn run(args: &BenchArgs) -> Result<u8, Failure> {
    let options = solver_options(args)?;
    in_scratch_dir("weft-bench", |scratch| bench_in(args, &options, scratch))
}

/// Runs `work` in a fresh temporary folder `PREFIX-PID`, removed afterwards.
pub fn in_scratch_dir(
    prefix: &str,
    work: impl FnOnce(&Path) -> Result<u8, Failure>,
) -> Result<u8, Failure> {
    let scratch = std::env::temp_dir().join(format!("{prefix}-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).map_err(|e| {
        Failure::other(format!(
            "cannot create the scratch folder {}: {e}",
            scratch.display()
        ))
    })?;
    let result = work(&scratch);
    let _ = std::fs::remove_dir_all(&scratch);
    result
}

fn bench_in(args: &BenchArgs, options: &SolverOptions, scratch: &Path) -> Result<u8, Failure> {
    let (dir, mut cases) = shared_cases(args.meshes.as_deref())?;
    if !args.no_generated {
        cases.extend(generated_cases(scratch)?);
    }
    if cases.is_empty() {
        return Err(Failure::input("no meshes to benchmark"));
    }
    let tty = std::io::stderr().is_terminal();
    let out_path = scratch.join("out.obj");
    let mut rows = Vec::new();
    for case in cases {
        let mut whole = Vec::new();
        let mut flat = Vec::new();
        let mut lscm = Vec::new();
        let mut last = None;
        let mut failure = None;
        for r in 0..args.runs {
            if tty {
                eprint!("\rweft-bench: {} run {}/{}   ", case.name, r + 1, args.runs);
            }
            match run_once(&case.path, &out_path, options) {
                Ok(o) => {
                    whole.push(o.timings.total);
                    flat.push(o.timings.iterate);
                    lscm.push(o.timings.lscm);
                    last = Some(o);
                }
                Err(f) => {
                    failure = Some(f.message);
                    break;
                }
            }
        }
        let result = match (failure, last) {
            (Some(m), _) => Err(m),
            (None, Some(last)) => Ok(Measured {
                last,
                whole: median(&mut whole),
                flatten: median(&mut flat),
                lscm: median(&mut lscm),
            }),
            (None, None) => Err("no run".to_string()),
        };
        rows.push(Row { case, result });
    }
    if tty {
        eprint!("\r{:60}\r", "");
    }
    let report = render(args, options, dir.as_deref(), &rows);
    crate::output::print("the report", &report)?;
    let failed: Vec<&str> = rows
        .iter()
        .filter(|r| r.result.is_err())
        .map(|r| r.case.name.as_str())
        .collect();
    if failed.is_empty() {
        Ok(0)
    } else {
        Err(Failure::other(format!("failed on: {}", failed.join(", "))))
    }
}

/// One run of `weft flatten`'s pipeline on `input`, writing the OBJ to `output`.
fn run_once(input: &Path, output: &Path, options: &SolverOptions) -> Result<Outcome, Failure> {
    let mut progress = |_: u32, _: f64| ControlFlow::Continue(());
    pipeline::run_with(
        input,
        &Constraints::new(),
        options,
        &mut progress,
        |mesh, uv| weft::io::write_obj(output, mesh, uv).map_err(|e| Failure::from_weft(&e)),
    )
}

pub fn shared_cases(dir: Option<&Path>) -> Result<(Option<PathBuf>, Vec<Case>), Failure> {
    let dir = match dir {
        Some(d) if d.is_dir() => d.to_path_buf(),
        Some(d) => {
            return Err(Failure::input(format!(
                "--meshes {}: no such directory",
                d.display()
            )))
        }
        None => {
            let d = PathBuf::from(DEFAULT_MESHES);
            if !d.is_dir() {
                return Ok((None, Vec::new()));
            }
            d
        }
    };
    let entries = std::fs::read_dir(&dir)
        .map_err(|e| Failure::input(format!("cannot list {}: {e}", dir.display())))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x.eq_ignore_ascii_case("obj")))
        .collect();
    paths.sort();
    let cases = paths
        .into_iter()
        .map(|path| Case {
            name: path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            source: "file",
            path,
        })
        .collect();
    Ok((Some(dir), cases))
}

/// The generated catalogue: doubly curved (saddle, hemisphere, dome, egg crate), developable
/// (cylinder, cone, ruffles whose development does / does not overlap), irregularly sampled, and one large saddle for scaling.
fn generated_meshes() -> Vec<(&'static str, Mesh)> {
    use std::f64::consts::PI;
    let saddle_fn = |s: f64, t: f64| {
        let (x, y) = (s - 0.5, t - 0.5);
        [x, y, x * x - y * y]
    };
    vec![
        ("saddle 64x64", generate::saddle(64, 1.0, 2.0)),
        ("hemisphere 32 rings", generate::hemisphere(32, 1.0)),
        (
            "dome (translational arcs) 64x64",
            generate::translational_arcs(64, 1.5, 1.5).0,
        ),
        ("egg crate 64x64", generate::egg_crate(64, 0.05, 1.0)),
        (
            "cylinder patch 96x32",
            generate::cylinder_patch(96, 32, 1.0, PI, 1.0).0,
        ),
        (
            "cone patch 64x32",
            generate::cone_patch(64, 32, PI / 6.0, 0.5, 1.5, PI).0,
        ),
        (
            "irregular saddle 64x64",
            generate::irregular(64, 64, 0.35, 7, saddle_fn).0,
        ),
        (
            "ruffle 1.9π 240x8",
            generate::ruffle(1.9 * PI, 240, 8, 0.5, 1.0).0,
        ),
        (
            "ruffle 3π 240x8",
            generate::ruffle(3.0 * PI, 240, 8, 0.5, 1.0).0,
        ),
        ("saddle 256x256", generate::saddle(256, 1.0, 2.0)),
    ]
}

fn generated_cases(scratch: &Path) -> Result<Vec<Case>, Failure> {
    let mut cases = Vec::new();
    for (k, (name, mesh)) in generated_meshes().into_iter().enumerate() {
        let path = scratch.join(format!("generated-{k}.obj"));
        let zero_uv = vec![[0.0; 2]; mesh.vertex_count()];
        weft::io::write_obj(&path, &mesh, &zero_uv).map_err(|e| Failure::from_weft(&e))?;
        cases.push(Case {
            name: name.to_string(),
            source: "generated",
            path,
        });
    }
    Ok(cases)
}

pub fn median(xs: &mut [f64]) -> f64 {
    xs.sort_by(|a, b| a.total_cmp(b));
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

/// The report's opening lines (build, machine, command, date, solver settings), shared by
/// the catalogue and the series; `how` describes what each median is over.
pub fn report_header(title: &str, args: &BenchArgs, options: &SolverOptions, how: &str) -> String {
    let mut s = format!(
        "## {title}

"
    );
    s += &format!(
        "- weft {} ({} build)\n",
        env!("CARGO_PKG_VERSION"),
        build_profile()
    );
    s += &format!("- machine: {}\n", machine());
    s += &format!("- command: `{}`\n", command_line());
    s += &format!("- date (UTC): {}\n", utc_date());
    s += &format!(
        "- method {}, Anderson history {}, L-BFGS history {}, stop rule {} (motion tolerance {:e}), at most {} iterations; medians of {} run(s){how}\n",
        options.method.name(),
        options.anderson_history,
        options.lbfgs_history,
        options.stop_rule.name(),
        options.tolerance,
        options.max_iterations,
        args.runs
    );
    s
}

fn render(args: &BenchArgs, options: &SolverOptions, dir: Option<&Path>, rows: &[Row]) -> String {
    let mut s = report_header("weft-bench", args, options, "");
    match dir {
        Some(d) => s += &format!("- meshes from {}\n", d.display()),
        None => s += &format!("- {DEFAULT_MESHES} not found: generated meshes only\n"),
    }
    s += "- whole = read + validate + LSCM + iterate + write OBJ (in process); flattening = the \
          iterations alone (LSCM excluded, as the authors time it)\n\n";
    s += "| mesh | source | faces | iterations | converged | whole s | flattening s | LSCM s | error_avg | LSCM error_avg | flipped | crossings | authors: iterations / s / error_avg / flipped |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for row in rows {
        let authors = AUTHORS
            .iter()
            .find(|a| a.0 == row.case.name)
            .map(|a| format!("{} / {} / {:.2e} / {}", a.1, a.2, a.3, a.4))
            .unwrap_or_else(|| "—".to_string());
        match &row.result {
            Ok(m) => {
                let o = &m.last;
                let iterations = if options.method == Method::Lscm {
                    "0".to_string()
                } else {
                    o.report.iterations.to_string()
                };
                s += &format!(
                    "| {} | {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3e} | {:.3e} | {} | {} | {} |\n",
                    row.case.name,
                    row.case.source,
                    o.faces,
                    iterations,
                    if o.report.converged { "yes" } else { "no" },
                    m.whole,
                    m.flatten,
                    m.lscm,
                    o.error.error_avg,
                    o.lscm_error.error_avg,
                    o.error.flipped,
                    o.error.overlaps,
                    authors
                );
            }
            Err(message) => {
                s += &format!(
                    "| {} | {} | — | — | — | — | — | — | failed: {} | — | — | — | {} |\n",
                    row.case.name,
                    row.case.source,
                    message.replace('|', "\\|"),
                    authors
                );
            }
        }
    }
    s
}

pub fn build_profile() -> &'static str {
    if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    }
}

pub fn machine() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, m)| m.trim().to_string())
        .unwrap_or_else(|| "unknown CPU".to_string());
    let logical = cpuinfo
        .lines()
        .filter(|l| l.starts_with("processor"))
        .count();
    let available = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    format!(
        "{model}; {available} core(s) available to this process ({logical} logical CPU(s) listed); {} {}",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

pub fn command_line() -> String {
    let mut args: Vec<String> = std::env::args().collect();
    if let Some(first) = args.first_mut() {
        if let Some(name) = Path::new(first.as_str()).file_name() {
            *first = name.to_string_lossy().into_owned();
        }
    }
    args.join(" ")
}

/// Today's date (UTC) as YYYY-MM-DD, from the system clock.
pub fn utc_date() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    date_of(secs)
}

/// The UTC date of a Unix time (Howard Hinnant's civil-from-days).
fn date_of(secs: i64) -> String {
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(&mut [7.0]), 7.0);
    }

    #[test]
    fn dates_from_unix_time() {
        assert_eq!(date_of(0), "1970-01-01");
        assert_eq!(date_of(951_782_400), "2000-02-29");
        assert_eq!(date_of(1_709_251_199), "2024-02-29");
        assert_eq!(date_of(1_735_689_600), "2025-01-01");
    }

    #[test]
    fn generated_meshes_are_valid_disks() {
        for (name, mesh) in generated_meshes() {
            let report = mesh.validate();
            assert!(report.is_valid(), "{name}: {report}");
        }
    }
}
