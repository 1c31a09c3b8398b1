//! How the seams' compromise splits between the pieces of a test garment of
//! `tests/integration/garment.rs` (the two-piece bodice by default, or the sleeve sewn to
//! itself or the three-piece garment; 16 × 24 cells per panel, grain y) as the
//! balance bound `GarmentOptions::max_balance` grows: per piece its joint error_avg
//! against its own separate flattening's, the seam mismatch, the joint iterations and the
//! warp at each piece's grain vertex.
//!
//! ```text
//! cargo run --release --example garment_balance -- [--iterations N] [--lbfgs M]
//!     [--weight W] [--run-to-cap] [--split] [--newton N] [--anderson M] [--no-grain] [--mirror]
//!     [--garment bodice|sleeve|three] [MAX_BALANCE...]
//! ```
//!
//! `--iterations` is `max_iterations` (default 500), `--lbfgs` the joint L-BFGS history
//! (default 0: Anderson), `--weight` the seam weight (default 1000); `--run-to-cap` sets
//! the seam tolerance to 0 so the stop rule never fires and every run makes N iterations;
//! `--split` turns on `seam_split` (the bordered global step), `--anderson` sets the
//! joint Anderson history (`solver.anderson_history`, default 5), `--no-grain` flattens
//! without a grain, `--mirror` solves the garment's mirror image x → −x (the same
//! shapes, each grid's diagonals the other way). The seam column lists each seam's uv length (side a).

use std::f64::consts::PI;
use weft::constraints::Grain;
use weft::garment::{Garment, GarmentOptions};
use weft::generate;

const NX: usize = 16;
const NY: usize = 24;

fn column(i: usize) -> Vec<u32> {
    (0..=NY).map(|j| generate::grid_index(NX, i, j)).collect()
}

fn main() {
    let mut grain = Some(Grain {
        direction: [0.0, 1.0, 0.0],
        at_vertex: None,
    });
    let mut base = GarmentOptions::default();
    let mut bounds: Vec<f64> = Vec::new();
    let mut which = String::from("bodice");
    let mut mirror = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| {
            args.next()
                .unwrap_or_else(|| panic!("{name} needs a value"))
        };
        match a.as_str() {
            "--iterations" => base.max_iterations = value(&a).parse().expect("--iterations N"),
            "--lbfgs" => base.lbfgs_history = value(&a).parse().expect("--lbfgs M"),
            "--weight" => base.seam_weight = value(&a).parse().expect("--weight W"),
            "--run-to-cap" => base.seam_tolerance = 0.0,
            "--split" => base.seam_split = true,
            "--newton" => base.newton_iterations = value(&a).parse().expect("--newton N"),
            "--anderson" => base.solver.anderson_history = value(&a).parse().expect("--anderson M"),
            "--garment" => which = value(&a),
            "--no-grain" => grain = None,
            "--mirror" => mirror = true,
            _ => bounds.push(a.parse().expect("max_balance values")),
        }
    }
    let mut g = Garment::new();
    let panels: Vec<(&str, weft::Mesh)> = match which.as_str() {
        "bodice" => {
            let [front, back] = generate::bodice_tube(NX, NY);
            vec![("front", front), ("back", back)]
        }
        "sleeve" => vec![("sleeve", generate::sleeve_tube(NX, NY))],
        "three" => {
            let cuts = [-0.5 * PI, 0.5 * PI, PI];
            let names = ["front", "back_right", "back_left"];
            names
                .into_iter()
                .zip(generate::tube_panels(&cuts, NX, NY, true))
                .collect()
        }
        other => panic!("--garment bodice|sleeve|three, got {other}"),
    };
    let k = panels.len();
    for (name, mesh) in panels {
        // The mirror image x → −x (winding reversed to keep the normal outward): the same
        // garment with the grid's diagonals the other way.
        let mesh = if mirror {
            let positions = mesh
                .positions()
                .iter()
                .map(|p| [-p[0], p[1], p[2]])
                .collect();
            let triangles = mesh
                .triangles()
                .iter()
                .map(|t| [t[0], t[2], t[1]])
                .collect();
            weft::Mesh::new(positions, triangles).expect("mirrored mesh")
        } else {
            mesh
        };
        g.add_piece(name, mesh, grain);
    }
    // Each panel's column NX is sewn to the next one's column 0 (a sleeve to itself).
    for i in 0..k {
        g.add_seam((i, &column(NX)), ((i + 1) % k, &column(0)), false);
    }
    let names: Vec<&str> = g.pieces.iter().map(|p| p.name.as_str()).collect();
    println!(
        "| max_balance | iterations | E | seam mismatch | seam uv lengths | {} ratio | {} warp ° |",
        names.join(" ratio | "),
        names.join(" warp ° | ")
    );
    println!("|---|---|---|---|---|{}", "---|".repeat(2 * k));
    if bounds.is_empty() {
        bounds = vec![1.0, 4.0, 8.0, 16.0, 32.0, 100.0, 1e3, 1e4, 1e6];
    }
    let bounds_first = bounds[0];
    for max_balance in bounds {
        let options = GarmentOptions {
            max_balance,
            ..base.clone()
        };
        let s = g.solve(&options).expect("solve");
        let ratio = |k: usize| s.pieces[k].error.error_avg / s.pieces[k].separate_error.error_avg;
        let warp = |k: usize| s.pieces[k].grain.map_or(f64::NAN, |r| r.angle_deg);
        let ratios: Vec<String> = (0..k).map(|p| format!("{:.2}", ratio(p))).collect();
        let warps: Vec<String> = (0..k).map(|p| format!("{:.3}", warp(p))).collect();
        println!(
            "| {max_balance} | {}+{} {:?} ({:.2}s) | {:.6e} | {:.2e} | {} | {} | {} |",
            s.iterations,
            s.newton_iterations,
            s.newton_stop,
            s.seconds_joint,
            s.objective_history[s.objective_history.len() - 1],
            s.max_seam_mismatch,
            s.seams
                .iter()
                .map(|r| format!("{:.5}", r.uv_length_a))
                .collect::<Vec<_>>()
                .join(" "),
            ratios.join(" | "),
            warps.join(" | ")
        );
        if max_balance == bounds_first {
            let errors: Vec<String> = (0..k)
                .map(|p| format!("{} {:.3e}", names[p], s.pieces[p].separate_error.error_avg))
                .collect();
            println!("separate error_avg: {}", errors.join(", "));
        }
    }
}
