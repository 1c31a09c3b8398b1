//! Where the time of a grain run goes: the garment-like pieces flattened with the default
//! options without a grain and with the grain along their natural axis, A/B interleaved
//! (`--runs`, default 5, medians), with the solver's phase timings (start, factorisation,
//! local and global steps), iterations, local steps and error_avg.
//!
//! ```text
//! cargo run --release --example grain_time -- [--shared DIR] [--runs N] [--history]
//!     [--only NAME] [--anderson M] [--newton]
//! ```
//! `--history` also prints the objective after every iteration of the last run of each
//! (per unit area, relative to the final one) at iterations 0, 10, 20, ….
//! The last column is the first iteration at which the grain run's objective is at most the
//! final objective of the run without a grain (equal quality).
//! `--only` keeps the pieces whose name starts with NAME; `--anderson` sets the Anderson
//! history length of both runs (default: the solver's); `--newton` turns on the Newton
//! phase (`SolverOptions::newton`) for both runs.

use std::time::Instant;
#[path = "../tests/support/principal_axis.rs"]
mod principal_axis;
use principal_axis::principal_axis;
use weft::{generate, Constraints, Mesh, Solver, SolverOptions};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let runs: usize = value("--runs").map_or(5, |r| r.parse().expect("--runs N"));
    let history = args.iter().any(|a| a == "--history");
    let only = value("--only");
    let shared = value("--shared").unwrap_or_else(|| "../shared/meshes".into());
    let y = [0.0, 1.0, 0.0];
    let mut pieces: Vec<(String, Mesh, [f64; 3])> = Vec::new();
    let path = std::path::Path::new(&shared).join("pringles2.obj");
    match Mesh::from_file(&path) {
        // As in grain_bench: the grain along its principal axis.
        Ok(mesh) => {
            let axis = principal_axis(&mesh);
            pieces.push(("pringles2".into(), mesh, axis));
        }
        Err(_) => eprintln!("skipping pringles2: {} not readable", path.display()),
    }
    pieces.push(("bodice_front(48)".into(), generate::bodice_front(48, 5), y));
    pieces.push(("spline_panel(48)".into(), generate::spline_panel(48, 9), y));
    pieces.push(("lofted_sail(48)".into(), generate::lofted_sail(48, 5), y));
    pieces.push((
        "irregular_sheet(20k)".into(),
        generate::irregular_sheet(20_000, 3),
        y,
    ));
    if let Some(only) = &only {
        pieces.retain(|p| p.0.starts_with(only.as_str()));
    }
    println!(
        "| mesh | faces | grain | iterations | local steps | whole s | start s | factor s | \
         local s | global s | error_avg | angle ° | to no-grain objective |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut options = SolverOptions {
        newton: args.iter().any(|a| a == "--newton"),
        ..SolverOptions::default()
    };
    if let Some(m) = value("--anderson") {
        options.anderson_history = m.parse().expect("--anderson M");
    }
    for (name, mesh, axis) in &pieces {
        let mut with = Constraints::new();
        with.set_grain(*axis, None);
        let setups = [Constraints::new(), with];
        let mut seconds: [Vec<[f64; 5]>; 2] = [Vec::new(), Vec::new()];
        let mut last = [None, None];
        for _ in 0..runs {
            for (k, c) in setups.iter().enumerate() {
                let t = Instant::now();
                let mut s = Solver::new(mesh, c, &options).expect("solver");
                let report = s.flatten().expect("flatten");
                let whole = t.elapsed().as_secs_f64();
                let tm = s.timings();
                seconds[k].push([whole, tm.lscm, tm.factor, tm.local, tm.global]);
                last[k] = Some((s, report));
            }
        }
        let mut plain_final = f64::NAN;
        for k in 0..2 {
            let (s, report) = last[k].take().expect("at least one run");
            let h = s.objective_history();
            // The iteration at which the grain run's objective is first at most the final
            // objective of the run without a grain (equal quality).
            let reach = if k == 0 {
                plain_final = h[h.len() - 1];
                "—".to_string()
            } else {
                h.iter()
                    .position(|&o| o <= plain_final)
                    .map_or("never".into(), |i| i.to_string())
            };
            let e = s.error();
            let angle = match s.grain_report() {
                Some(r) => format!("{:.4}", r.angle_deg),
                None => "—".into(),
            };
            let m: Vec<f64> = (0..5)
                .map(|i| median(seconds[k].iter().map(|s| s[i]).collect()))
                .collect();
            println!(
                "| {name} | {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.4e} | {angle} | {reach} |",
                mesh.triangle_count(),
                if k == 1 { "yes" } else { "no" },
                report.iterations,
                s.timings().local_steps,
                m[0],
                m[1],
                m[2],
                m[3],
                m[4],
                e.error_avg,
            );
            if options.newton {
                let n = s.newton_seconds();
                println!(
                    "    newton s: assemble {:.4} refactor {:.4} solve {:.4}",
                    n[0], n[1], n[2]
                );
            }
            if history {
                let last = h[h.len() - 1];
                let line: Vec<String> = h
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| i % 10 == 0 || *i == h.len() - 1)
                    .map(|(i, e)| format!("{i}:{:.3}", e / last))
                    .collect();
                println!("    history/final ({:.4e}): {}", last, line.join(" "));
            }
        }
    }
}
