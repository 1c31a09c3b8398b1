//! How the seams' compromise splits between the pieces of the two-piece bodice (the test
//! garment of `tests/integration/garment.rs`, 16 × 24 cells per panel, grain y) as the
//! balance bound `GarmentOptions::max_balance` grows: per piece its joint error_avg
//! against its own separate flattening's, the seam mismatch, the joint iterations and the
//! warp at each piece's grain vertex.
//!
//! ```text
//! cargo run --release --example garment_balance -- [--iterations N] [--lbfgs M]
//!     [--weight W] [--run-to-cap] [MAX_BALANCE...]
//! ```
//!
//! `--iterations` is `max_iterations` (default 500), `--lbfgs` the joint L-BFGS history
//! (default 0: Anderson), `--weight` the seam weight (default 1000); `--run-to-cap` sets
//! the seam tolerance to 0 so the stop rule never fires and every run makes N iterations.

use weft::constraints::Grain;
use weft::garment::{Garment, GarmentOptions};
use weft::generate;

const NX: usize = 16;
const NY: usize = 24;

fn column(i: usize) -> Vec<u32> {
    (0..=NY).map(|j| generate::grid_index(NX, i, j)).collect()
}

fn main() {
    let grain = Some(Grain {
        direction: [0.0, 1.0, 0.0],
        at_vertex: None,
    });
    let [front, back] = generate::bodice_tube(NX, NY);
    let mut g = Garment::new();
    g.add_piece("front", front, grain);
    g.add_piece("back", back, grain);
    g.add_seam((0, &column(NX)), (1, &column(0)), false);
    g.add_seam((1, &column(NX)), (0, &column(0)), false);
    println!("| max_balance | iterations | seam mismatch | front ratio | back ratio | front warp ° | back warp ° |");
    println!("|---|---|---|---|---|---|---|");
    let mut base = GarmentOptions::default();
    let mut bounds: Vec<f64> = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().unwrap_or_else(|| panic!("{name} needs a value"));
        match a.as_str() {
            "--iterations" => base.max_iterations = value(&a).parse().expect("--iterations N"),
            "--lbfgs" => base.lbfgs_history = value(&a).parse().expect("--lbfgs M"),
            "--weight" => base.seam_weight = value(&a).parse().expect("--weight W"),
            "--run-to-cap" => base.seam_tolerance = 0.0,
            _ => bounds.push(a.parse().expect("max_balance values")),
        }
    }
    if bounds.is_empty() {
        bounds = vec![1.0, 4.0, 8.0, 16.0, 32.0, 100.0, 1e3, 1e4, 1e6];
    }
    for max_balance in bounds {
        let options = GarmentOptions {
            max_balance,
            ..base.clone()
        };
        let s = g.solve(&options).expect("solve");
        let ratio = |k: usize| s.pieces[k].error.error_avg / s.pieces[k].separate_error.error_avg;
        let warp = |k: usize| s.pieces[k].grain.map_or(f64::NAN, |r| r.angle_deg);
        println!(
            "| {max_balance} | {} | {:.2e} | {:.2} | {:.2} | {:.3} | {:.3} |",
            s.iterations,
            s.max_seam_mismatch,
            ratio(0),
            ratio(1),
            warp(0),
            warp(1)
        );
        if max_balance == 1.0 {
            println!(
                "separate error_avg: front {:.3e}, back {:.3e}",
                s.pieces[0].separate_error.error_avg, s.pieces[1].separate_error.error_avg
            );
        }
    }
}
