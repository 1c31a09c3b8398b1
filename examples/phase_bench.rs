//! Per-phase timings of the sparse parts of a flattening on irregular spherical caps
//! (issue 5: 1M faces in ≤ 10 s, ≤ 2 GB peak memory).
//!
//! ```text
//! cargo run --release --example phase_bench -- [SIZES...] [--runs N] [--dump DIR] [--compare DIR]
//! ```
//! SIZES are face counts in thousands (default `100 300 1000`). Each phase is run `--runs`
//! times (default 3) and the median is printed. `--dump DIR` writes the LSCM uv and the uv
//! after ten global solves as raw little-endian f64 to DIR; `--compare DIR` reports the
//! largest difference to such a dump relative to the uv extent (0 = bit-identical).
//! `--flatten` instead runs one whole default flattening per size and prints its phases.

use std::path::PathBuf;
use std::time::Instant;
use weft::flatten::global::GlobalStep;
use weft::flatten::layout::AxisLayout;
use weft::flatten::lscm::{lscm_with_timings, LscmTimings};
use weft::flatten::pins::{far_boundary_pair, geometric_anchor};
use weft::geometry::FaceGeometry;
use weft::mesh::{validate_with, Topology};
use weft::{generate, Constraints, LscmWeighting, Mesh, Solver, SolverOptions};

/// An irregular grid of `2 n²` faces on a spherical cap of radius 1, vertices shuffled.
fn cap(n: usize) -> Mesh {
    let (mesh, _) = generate::irregular(n, n, 0.35, 7, |s, t| {
        let (x, y) = (0.7 * (2.0 * s - 1.0), 0.7 * (2.0 * t - 1.0));
        [x, y, (1.0 - x * x - y * y).sqrt()]
    });
    generate::shuffle_vertices(&mesh, 3).0
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

#[derive(Default)]
struct Samples {
    rows: Vec<(&'static str, Vec<f64>)>,
}

impl Samples {
    fn add(&mut self, name: &'static str, seconds: f64) {
        match self.rows.iter_mut().find(|r| r.0 == name) {
            Some(r) => r.1.push(seconds),
            None => self.rows.push((name, vec![seconds])),
        }
    }
}

fn time<R>(s: &mut Samples, name: &'static str, f: impl FnOnce() -> R) -> R {
    let t = Instant::now();
    let r = f();
    s.add(name, t.elapsed().as_secs_f64());
    r
}

fn write_f64(path: &PathBuf, uv: &[[f64; 2]]) {
    let bytes: Vec<u8> = uv
        .as_flattened()
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    std::fs::write(path, bytes).expect("write dump");
}

fn read_f64(path: &PathBuf) -> Option<Vec<f64>> {
    let bytes = std::fs::read(path).ok()?;
    Some(
        bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect(),
    )
}

/// max |a − b| / max |a|, or None when there is no such dump.
fn compare(path: &PathBuf, uv: &[[f64; 2]]) -> Option<f64> {
    let old = read_f64(path)?;
    let new = uv.as_flattened();
    if old.len() != new.len() {
        return Some(f64::INFINITY);
    }
    let scale = old.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = old
        .iter()
        .zip(new)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    Some(diff / scale)
}

fn main() {
    let mut sizes = Vec::new();
    let (mut runs, mut dump, mut cmp) = (3usize, None, None);
    let mut whole = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--runs" => runs = args.next().expect("--runs N").parse().expect("N"),
            "--dump" => dump = Some(PathBuf::from(args.next().expect("--dump DIR"))),
            "--compare" => cmp = Some(PathBuf::from(args.next().expect("--compare DIR"))),
            "--flatten" => whole = true,
            s => sizes.push(s.parse::<usize>().expect("size in thousands of faces")),
        }
    }
    if sizes.is_empty() {
        sizes = vec![100, 300, 1000];
    }
    println!("threads: {}", rayon::current_num_threads());
    for k in sizes {
        let n = ((k as f64 * 1000.0 / 2.0).sqrt()).round() as usize;
        let mesh = cap(n);
        if whole {
            // The whole flattening with default options, once: Solver::new to convergence.
            let t = Instant::now();
            let mut solver =
                Solver::new(&mesh, &Constraints::new(), &SolverOptions::default()).expect("solver");
            let report = solver.flatten().expect("flatten");
            let tm = solver.timings();
            println!(
                "{k}k flatten: {:.2} s, {} iterations, lscm {:.2} s, factor {:.2} s, local {:.2} s, \
                 global {:.2} s, error_avg {:.3e}",
                t.elapsed().as_secs_f64(),
                report.iterations,
                tm.lscm,
                tm.factor,
                tm.local,
                tm.global,
                report.error_avg
            );
            continue;
        }
        println!(
            "\n## {}k: {} faces, {} vertices (median of {runs})\n",
            k,
            mesh.triangle_count(),
            mesh.vertex_count()
        );
        let mut s = Samples::default();
        let (mut lscm_uv, mut global_uv) = (Vec::new(), Vec::new());
        for _ in 0..runs {
            let topology = time(&mut s, "Topology::new", || Topology::new(&mesh));
            let report = time(&mut s, "validate_with", || validate_with(&mesh, &topology));
            assert!(report.is_valid());
            let geometry = time(&mut s, "FaceGeometry::new", || FaceGeometry::new(&mesh));
            let c = Constraints::new();
            time(&mut s, "  (far_boundary_pair alone)", || {
                far_boundary_pair(&mesh, &topology)
            });
            let (uv, lt): (_, LscmTimings) = time(&mut s, "LSCM total", || {
                lscm_with_timings(&mesh, &geometry, &topology, &c, LscmWeighting::Area)
                    .expect("lscm")
            });
            s.add("  pins", lt.pins);
            s.add("  layouts", lt.layouts);
            s.add("  assembly", lt.assembly);
            s.add("  compress", lt.compress);
            s.add("  order", lt.order);
            s.add("  symbolic", lt.symbolic);
            s.add("  numeric", lt.numeric);
            s.add("  solve", lt.solve);
            s.add("  finish", lt.finish);
            let layouts = time(&mut s, "global layouts", || {
                let anchor = geometric_anchor(&mesh, &topology);
                let r = &topology.referenced;
                [
                    AxisLayout::new(0, r, &c, &[], anchor).unwrap(),
                    AxisLayout::new(1, r, &c, &[], anchor).unwrap(),
                ]
            });
            let mut global = time(&mut s, "GlobalStep::new", || {
                GlobalStep::new(&geometry, mesh.triangles(), layouts, None).expect("global")
            });
            let targets: Vec<[f64; 4]> = (0..mesh.triangle_count())
                .map(|t| {
                    let (a, b) = ((t as f64 * 0.37).sin(), (t as f64 * 0.11).cos());
                    [1.0 + 0.1 * a, 0.05 * b, -0.05 * b, 1.0 - 0.1 * a]
                })
                .collect();
            let mut g_uv = uv.clone();
            let t = Instant::now();
            for _ in 0..10 {
                global.solve(&targets, &mut g_uv, None).expect("solve");
            }
            s.add("10 global solves", t.elapsed().as_secs_f64());
            let gt = global.timings();
            s.add("  rhs gather", gt.rhs);
            s.add("  triangular solves", gt.solve);
            s.add("  write-back, means", gt.write);
            drop(global);
            // What the solver could do: LSCM and the global factorisation are independent
            // and both mostly sequential (the numeric factorisations run with Par::Seq).
            let (a, b) = time(&mut s, "LSCM ‖ GlobalStep::new (rayon::join)", || {
                rayon::join(
                    || lscm_with_timings(&mesh, &geometry, &topology, &c, LscmWeighting::Area),
                    || {
                        let anchor = geometric_anchor(&mesh, &topology);
                        let r = &topology.referenced;
                        let l = [
                            AxisLayout::new(0, r, &c, &[], anchor).unwrap(),
                            AxisLayout::new(1, r, &c, &[], anchor).unwrap(),
                        ];
                        GlobalStep::new(&geometry, mesh.triangles(), l, None)
                    },
                )
            });
            a.expect("lscm");
            b.expect("global");
            // The whole solver, one iteration (includes the local step, not ours).
            let t = Instant::now();
            let mut solver = Solver::new(&mesh, &c, &SolverOptions::default()).expect("solver");
            let t_new = t.elapsed().as_secs_f64();
            solver.step(1).expect("step");
            let tm = solver.timings();
            s.add("Solver::new", t_new);
            s.add("Solver step(1): lscm", tm.lscm);
            s.add("Solver step(1): factor", tm.factor);
            s.add("Solver step(1): global", tm.global);
            s.add("Solver::new + step(1)", t.elapsed().as_secs_f64());
            lscm_uv = uv;
            global_uv = g_uv;
        }
        println!("| phase | median s | min s | max s |\n|---|---|---|---|");
        for (name, v) in &s.rows {
            let (lo, hi) = v
                .iter()
                .fold((f64::MAX, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
            println!(
                "| {name} | {:.3} | {:.3} | {:.3} |",
                median(v.clone()),
                lo,
                hi
            );
        }
        if let Some(d) = &dump {
            std::fs::create_dir_all(d).expect("dump dir");
            write_f64(&d.join(format!("lscm_{k}.f64")), &lscm_uv);
            write_f64(&d.join(format!("global_{k}.f64")), &global_uv);
        }
        if let Some(d) = &cmp {
            let a = compare(&d.join(format!("lscm_{k}.f64")), &lscm_uv);
            let b = compare(&d.join(format!("global_{k}.f64")), &global_uv);
            println!(
                "\nrelative max difference to {}: lscm {a:?}, global {b:?}",
                d.display()
            );
        }
    }
}
