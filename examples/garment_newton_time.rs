//! Times the joint phases of the 10 pieces × 20k faces garment of the `garment_benchmark`
//! test (tube panels 50 × 200, grain y), once per given `newton_iterations` value:
//!
//! cargo run --release --example garment_newton_time -- [NEWTON_ITERATIONS[:MAX_ITERATIONS]...]
//!
//! Prints per run the local–global iterations, the Newton steps, the seconds of the
//! separate and joint phases, the final E and the seam mismatch, then each piece's joint
//! error_avg over its reference max(e_p, e_max / max_balance) and over its own e_p, and the
//! largest warp angle, the flipped faces and whether E ever rose.

use std::f64::consts::PI;
use weft::constraints::Grain;
use weft::garment::{Garment, GarmentOptions};
use weft::generate;

fn main() {
    // NEWTON_ITERATIONS or NEWTON_ITERATIONS:MAX_ITERATIONS (the local–global cap).
    let counts: Vec<(u32, Option<u32>)> = std::env::args()
        .skip(1)
        .map(|a| match a.split_once(':') {
            Some((n, m)) => (
                n.parse().expect("NEWTON_ITERATIONS"),
                Some(m.parse().expect("MAX_ITERATIONS")),
            ),
            None => (a.parse().expect("NEWTON_ITERATIONS"), None),
        })
        .collect();
    let cuts: Vec<f64> = (0..10).map(|k| -PI + 0.2 * PI * k as f64).collect();
    let (nx, ny) = (50, 200);
    let mut g = Garment::new();
    for (k, mesh) in generate::tube_panels(&cuts, nx, ny, true)
        .into_iter()
        .enumerate()
    {
        let grain = Grain {
            direction: [0.0, 1.0, 0.0],
            at_vertex: None,
        };
        g.add_piece(&format!("p{k}"), mesh, Some(grain));
    }
    let col = |i: usize| -> Vec<u32> { (0..=ny).map(|j| generate::grid_index(nx, i, j)).collect() };
    for k in 0..10 {
        g.add_seam((k, &col(nx)), ((k + 1) % 10, &col(0)), false);
    }
    for (newton_iterations, max_iterations) in counts {
        let defaults = GarmentOptions::default();
        let options = GarmentOptions {
            newton_iterations,
            max_iterations: max_iterations.unwrap_or(defaults.max_iterations),
            ..defaults
        };
        let s = g.solve(&options).expect("solve");
        let h = &s.objective_history;
        println!(
            "newton {newton_iterations}: {} + {} iterations ({:?}), separate {:.3}s, joint {:.3}s, E {:.6e}, mismatch {:.2e}",
            s.iterations,
            s.newton_iterations,
            s.newton_stop,
            s.seconds_separate,
            s.seconds_joint,
            h[h.len() - 1],
            s.max_seam_mismatch
        );
        // Each piece's joint error against the balance's floor of its separate one,
        // max(e_p, e_max / max_balance).
        let e_max = s
            .pieces
            .iter()
            .map(|p| p.separate_error.error_avg)
            .fold(0.0, f64::max);
        let ratios: Vec<String> = s
            .pieces
            .iter()
            .map(|p| {
                let floor = p.separate_error.error_avg.max(e_max / options.max_balance);
                format!("{:.2}", p.error.error_avg / floor)
            })
            .collect();
        println!("  piece error / reference: {}", ratios.join(" "));
        let own: Vec<String> = s
            .pieces
            .iter()
            .map(|p| format!("{:.2}", p.error.error_avg / p.separate_error.error_avg))
            .collect();
        println!("  piece error / its own separate error: {}", own.join(" "));
        let warp = s
            .pieces
            .iter()
            .filter_map(|p| p.grain.map(|g| g.angle_deg.abs()))
            .fold(0.0, f64::max);
        let flipped: u32 = s.pieces.iter().map(|p| p.error.flipped).sum();
        let rose = h.windows(2).any(|w| w[1] > w[0]);
        println!("  largest warp {warp:.4}°, flipped faces {flipped}, E rose {rose}");
    }
}
