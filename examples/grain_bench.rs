//! Default flattening against the draped start along a grain: error_avg, iterations, wall
//! time (median and minimum of `--runs`, default 3, the two starts interleaved so that a
//! busy machine slows both alike) and the warp angle at the seed.
//!
//! ```text
//! cargo run --release --example grain_bench -- [--shared DIR] [--runs N] [--newton]
//! ```
//! The shared meshes (DIR, default `../shared/meshes`, skipped when absent) get the grain
//! along their principal axis (the largest-variance direction of the vertices); the
//! generated pieces along their natural axis. `--newton` turns on the Newton phase
//! (`SolverOptions::newton`) for both starts.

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
    let runs: usize = value("--runs").map_or(3, |r| r.parse().expect("--runs N"));
    let shared = value("--shared").unwrap_or_else(|| "../shared/meshes".into());
    let mut pieces: Vec<(String, Mesh, [f64; 3])> = Vec::new();
    for name in ["pringles2", "cathead", "bob", "Octo_cut2", "hemisphere"] {
        let path = std::path::Path::new(&shared).join(format!("{name}.obj"));
        if let Ok(mesh) = Mesh::from_file(&path) {
            let axis = principal_axis(&mesh);
            pieces.push((name.into(), mesh, axis));
        } else {
            eprintln!("skipping {name}: {} not readable", path.display());
        }
    }
    let y = [0.0, 1.0, 0.0];
    pieces.push(("bodice_front(48)".into(), generate::bodice_front(48, 5), y));
    pieces.push(("spline_panel(48)".into(), generate::spline_panel(48, 9), y));
    pieces.push((
        "irregular_sheet(20k)".into(),
        generate::irregular_sheet(20_000, 3),
        y,
    ));
    pieces.push((
        "compass_saddle(10, 10, 1/200)".into(),
        generate::compass_saddle(10, 10.0, 1.0 / 200.0).0,
        [1.0, 0.0, 0.0],
    ));
    pieces.push((
        "sphere_fishnet(7, 0.1, 1)".into(),
        generate::sphere_fishnet(7, 0.1, 1.0).0,
        [1.0, 0.0, 0.0],
    ));
    // Curved enough that the net's fill folds: the draped start falls back to LSCM.
    pieces.push((
        "egg_crate(32, 0.3, 1)".into(),
        generate::egg_crate(32, 0.3, 1.0),
        y,
    ));
    pieces.push((
        "egg_crate(32, 0.15, 2)".into(),
        generate::egg_crate(32, 0.15, 2.0),
        y,
    ));
    pieces.push((
        "cylinder_patch(12, 16)".into(),
        generate::cylinder_patch(12, 16, 1.0, 2.0, 3.0).0,
        y,
    ));
    println!(
        "| mesh | faces | start | iterations | seconds (median / min) | error_avg | max shear ° | warp angle at seed ° |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let options = SolverOptions {
        newton: args.iter().any(|a| a == "--newton"),
        ..SolverOptions::default()
    };
    for (name, mesh, axis) in &pieces {
        let mut with = Constraints::new();
        with.set_grain(*axis, None);
        let setups = [Constraints::new(), with];
        let mut seconds = [Vec::new(), Vec::new()];
        let mut last = [None, None];
        for _ in 0..runs {
            for (k, c) in setups.iter().enumerate() {
                let t = Instant::now();
                let mut s = Solver::new(mesh, c, &options).expect("solver");
                let report = s.flatten().expect("flatten");
                seconds[k].push(t.elapsed().as_secs_f64());
                last[k] = Some((s, report));
            }
        }
        for k in 0..2 {
            let (s, report) = last[k].take().expect("at least one run");
            let e = s.error();
            let angle = match s.grain_report() {
                Some(r) => format!("{:.3}", r.angle_deg),
                None => "—".into(),
            };
            let min = seconds[k].iter().copied().fold(f64::INFINITY, f64::min);
            println!(
                "| {name} | {} | {} | {} | {:.3} / {:.3} | {:.3e} | {:.1} | {angle} |",
                mesh.triangle_count(),
                if k == 1 { "drape" } else { "LSCM" },
                report.iterations,
                median(seconds[k].clone()),
                min,
                e.error_avg,
                e.max_shear_deg,
            );
        }
    }
}
