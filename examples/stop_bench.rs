//! The quality stop rule (the default) against the paper's motion rule and against
//! `--tol 1e-6`: iterations, error_avg and whole seconds (`Solver::new` + `flatten`, median
//! of `--runs`, default 3) per mesh, as a Markdown table.
//!
//! ```text
//! cargo run --release --example stop_bench -- [--shared DIR] [--runs N]
//! ```
//! The shared meshes (DIR, default `../shared/meshes`, skipped when absent), the generated
//! catalogue of `weft-bench`, the pieces of the grain benchmark (with and without their
//! grain) and four torus patches.

use std::f64::consts::PI;
use std::time::Instant;
use weft::{generate, Constraints, Mesh, Solver, SolverOptions, StopRule};

/// A patch of the torus with tube radius `r` around a circle of radius `big_r`: angle
/// `su` around the axis times `sv` around the tube (centred on the outer equator).
fn torus_patch(nx: usize, ny: usize, big_r: f64, r: f64, su: f64, sv: f64) -> Mesh {
    generate::grid(nx, ny, move |s, t| {
        let (a, b) = ((s - 0.5) * su, (t - 0.5) * sv);
        let rho = big_r + r * b.cos();
        [rho * a.cos(), rho * a.sin(), r * b.sin()]
    })
}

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
    let authors = [
        ("pringles2", "5.91e-5"),
        ("cathead", "8.15e-1"),
        ("Octo_cut2", "2.87e-1"),
        ("bob", "1.01e-1"),
    ];
    let mut pieces: Vec<(String, Mesh, Constraints)> = Vec::new();
    for name in ["pringles2", "cathead", "bob", "Octo_cut2", "hemisphere"] {
        let path = std::path::Path::new(&shared).join(format!("{name}.obj"));
        match Mesh::from_file(&path) {
            Ok(mesh) => pieces.push((name.into(), mesh, Constraints::new())),
            Err(_) => eprintln!("skipping {name}: {} not readable", path.display()),
        }
    }
    let saddle_fn = |s: f64, t: f64| {
        let (x, y) = (s - 0.5, t - 0.5);
        [x, y, x * x - y * y]
    };
    let plain = |name: &str, mesh: Mesh| (name.to_string(), mesh, Constraints::new());
    let grain = |name: &str, mesh: Mesh, d: [f64; 3]| {
        let mut c = Constraints::new();
        c.set_grain(d, None);
        (name.to_string(), mesh, c)
    };
    let (x, y) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    pieces.extend([
        plain("saddle 64x64", generate::saddle(64, 1.0, 2.0)),
        plain("hemisphere 32 rings", generate::hemisphere(32, 1.0)),
        plain("dome 64x64", generate::translational_arcs(64, 1.5, 1.5).0),
        plain("egg crate 64x64", generate::egg_crate(64, 0.05, 1.0)),
        plain(
            "cylinder patch 96x32",
            generate::cylinder_patch(96, 32, 1.0, PI, 1.0).0,
        ),
        plain(
            "cone patch 64x32",
            generate::cone_patch(64, 32, PI / 6.0, 0.5, 1.5, PI).0,
        ),
        plain(
            "irregular saddle 64x64",
            generate::irregular(64, 64, 0.35, 7, saddle_fn).0,
        ),
        plain("bodice_front(48)", generate::bodice_front(48, 5)),
        plain("spline_panel(48)", generate::spline_panel(48, 9)),
        plain("irregular_sheet(20k)", generate::irregular_sheet(20_000, 3)),
        plain(
            "compass_saddle(10)",
            generate::compass_saddle(10, 10.0, 1.0 / 200.0).0,
        ),
        plain("sphere_fishnet(7)", generate::sphere_fishnet(7, 0.1, 1.0).0),
        grain("bodice_front(48) + grain", generate::bodice_front(48, 5), y),
        grain("spline_panel(48) + grain", generate::spline_panel(48, 9), y),
        grain(
            "compass_saddle(10) + grain",
            generate::compass_saddle(10, 10.0, 1.0 / 200.0).0,
            x,
        ),
        grain(
            "sphere_fishnet(7) + grain",
            generate::sphere_fishnet(7, 0.1, 1.0).0,
            x,
        ),
        grain(
            "cylinder_patch(12, 16) + grain",
            generate::cylinder_patch(12, 16, 1.0, 2.0, 3.0).0,
            y,
        ),
        plain(
            "torus patch 64x32 (R 2, r 1, π × π)",
            torus_patch(64, 32, 2.0, 1.0, PI, PI),
        ),
        plain(
            "torus patch 48x24 (R 3, r 1, π/2 × π)",
            torus_patch(48, 24, 3.0, 1.0, PI / 2.0, PI),
        ),
        plain(
            "torus patch 48x24 (R 3, r 1, π/2 × 1.5π)",
            torus_patch(48, 24, 3.0, 1.0, PI / 2.0, 1.5 * PI),
        ),
        plain(
            "torus patch 32x32 (R 3, r 1, π/3 × π/2)",
            torus_patch(32, 32, 3.0, 1.0, PI / 3.0, PI / 2.0),
        ),
    ]);
    println!("| mesh | faces | motion (old default): iterations / error_avg / s | quality (new default): iterations / error_avg / s | `--stop-rule motion --tol 1e-6`: iterations / error_avg | reference | new ÷ reference |");
    println!("|---|---|---|---|---|---|---|");
    let rules = [
        (StopRule::Motion, 1e-4),
        (StopRule::Quality, 1e-4),
        (StopRule::Motion, 1e-6),
    ];
    for (name, mesh, c) in &pieces {
        let mut cells = Vec::new();
        let mut errors = Vec::new();
        for (rule, tolerance) in rules {
            let options = SolverOptions {
                stop_rule: rule,
                tolerance,
                ..SolverOptions::default()
            };
            let mut seconds = Vec::new();
            let mut last = None;
            for _ in 0..runs {
                let t = Instant::now();
                let mut s = Solver::new(mesh, c, &options).expect("solver");
                let r = s.flatten().expect("flatten");
                seconds.push(t.elapsed().as_secs_f64());
                last = Some(r);
            }
            let r = last.expect("at least one run");
            errors.push(r.error_avg);
            cells.push(match tolerance == 1e-6 {
                true => format!("{} / {:.3e}", r.iterations, r.error_avg),
                false => format!(
                    "{} / {:.3e} / {:.3}",
                    r.iterations,
                    r.error_avg,
                    median(seconds)
                ),
            });
        }
        let (reference, value) = match authors.iter().find(|a| a.0 == name) {
            Some((_, e)) => (format!("authors {e}"), e.parse::<f64>().unwrap()),
            None => ("`--tol 1e-6`".to_string(), errors[2]),
        };
        println!(
            "| {name} | {} | {} | {} | {} | {reference} | {:.2} |",
            mesh.triangle_count(),
            cells[0],
            cells[1],
            cells[2],
            errors[1] / value
        );
    }
}
