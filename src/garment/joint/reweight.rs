//! The polish's piece weights found by Lawson's algorithm.
//!
//! The joint phase asks for every piece within `piece_error_ratio` of its reference error
//! (`GarmentOptions::piece_error_ratio`): a minimax over the pieces' ratios
//! ρ_p = error_p / reference_p. The polish minimises a weighted sum instead,
//! E = Σ_p c_p E_p + seams, and no fixed weighting (the balance's c_p, bounded by
//! `max_balance`) gives the minimax for every garment: a piece nearly exact on its own is
//! held to its small reference only by a weight far above the others'.
//!
//! Lawson's algorithm (C. L. Lawson 1961, "Contributions to the theory of linear least
//! maximum approximation"; Rice & Usow 1968, "The Lawson algorithm and extensions";
//! Ellacott & Williams 1976 on its convergence) turns a minimax into a sequence of weighted
//! least-squares problems: solve with weights c, then raise each weight by its current error,
//! c_p ← c_p · ρ_p^γ, and solve again. Here one "solve" is a round of the Newton polish
//! under fixed weights, ended when it stalls (E settled, no descent step) or when the
//! largest ratio has stopped falling ([`plateaued`]: more steps under these weights would
//! not change the minimax); then [`reweighted`] updates the weights and the next round
//! continues from the same uv. Rice & Usow's exponent γ > 1/2 (Lawson's γ on the squared
//! residual is 1/2) speeds the linear convergence of the plain update; γ = 1 is used
//! here, as measured (docs/notes/2026-12-24-garment-lawson.md) a piece's ratio falls about
//! in proportion to its weight, so one round brings it near the target. The weights are
//! normalised so that the smallest is 1 — the balance's convention (the seam weight is
//! relative to the least-weighted piece) — and each round changes a weight by at most
//! [`MAX_STEP`] and keeps it within [`MAX_SPREAD`] of the smallest.
//!
//! Which pieces move: the polish moves the pieces over their allowed error; after a
//! reweighting also their seam neighbours (`forced`), since a heavier piece can only give up
//! error if the pieces it is sewn to take the seams' compromise, and those may be within
//! their allowance (held by the polish otherwise).
//!
//! What changes with c_p: the face weights of the objective (`Joint::piece_weight`), of the
//! gradient and of the model Hessian blocks (`PieceSystem::faces`, read at every
//! assembly), the grain line's 2 c_p Q (the blocks are rebuilt per round) and the damping
//! metric μ · 2L_p, which the block assembles from the geometry with the current c_p at
//! every factorisation. The local–global factor (`PieceSystem::chol`, `upper`) keeps the
//! balance's weights: it is used by the local–global phase only, which is over.
//!
//! E is non-increasing within a round only: a reweighting changes E at the same uv, so
//! `objective_history` gets that new value as an extra entry, whose index goes to
//! `GarmentSolution::reweighted_at`. The rounds keep the state with the smallest largest
//! ratio seen at a round's end: the result is never worse than the first round's, which is
//! the polish without reweighting up to its plateau. They stop when every piece is within
//! its allowance, when a round did not lower the largest ratio, after [`LAWSON_ROUNDS`]
//! reweightings, or at the polish's step cap or work budget (shared by all rounds).

use super::newton::{self, Moving};
use super::{GarmentOptions, Joint, NewtonStop, PieceSystem, State};
use crate::error::Result;
use crate::flatten::face_hessian::Curvature;

/// The most reweightings of one solve.
pub const LAWSON_ROUNDS: u32 = 3;

/// The exponent γ of the update c_p ← c_p ρ_p^γ.
const EXPONENT: f64 = 1.0;

/// The most a weight changes in one round (factor), against a ratio far off.
pub const MAX_STEP: f64 = 16.0;

/// The largest weight over the smallest.
pub const MAX_SPREAD: f64 = 1e4;

/// Accepted steps over which a round's largest ratio must fall by more than
/// [`PLATEAU_GAIN`] (a fraction) to go on under the same weights.
pub(super) const PLATEAU_WINDOW: usize = 10;
pub(super) const PLATEAU_GAIN: f64 = 0.01;

/// max_p error_p / allowed_p (0 for a piece allowed nothing: it cannot be reweighted).
pub(super) fn worst_ratio(errors: &[f64], allowed: &[f64]) -> f64 {
    errors
        .iter()
        .zip(allowed)
        .map(|(e, a)| if *a > 0.0 { e / a } else { 0.0 })
        .fold(0.0, f64::max)
}

/// Whether the largest ratio after each accepted step, `worst`, fell by at most
/// [`PLATEAU_GAIN`] over the last [`PLATEAU_WINDOW`] steps.
pub(super) fn plateaued(worst: &[f64]) -> bool {
    let n = worst.len();
    n > PLATEAU_WINDOW && {
        let before = worst[n - 1 - PLATEAU_WINDOW];
        before - worst[n - 1] <= PLATEAU_GAIN * before
    }
}

/// Lawson's update of the weights `weights` by the ratios `ratios` (each piece's error over
/// its allowed error), normalised to a smallest weight of 1.
pub(super) fn reweighted(weights: &[f64], ratios: &[f64]) -> Vec<f64> {
    let raw: Vec<f64> = weights
        .iter()
        .zip(ratios)
        .map(|(c, r)| {
            let factor = r.powf(EXPONENT).clamp(1.0 / MAX_STEP, MAX_STEP);
            c * if factor.is_finite() { factor } else { 1.0 }
        })
        .collect();
    let least = raw.iter().copied().fold(f64::INFINITY, f64::min);
    raw.iter().map(|c| (c / least).min(MAX_SPREAD)).collect()
}

/// What the rounds did.
pub(super) struct Rounds {
    pub iterations: u32,
    pub stop: NewtonStop,
    /// The indices into the history of the first E under new weights.
    pub reweighted_at: Vec<usize>,
    /// The weights of the returned state's round, and its index into the history.
    pub weights: Vec<f64>,
    pub kept_at: usize,
}

/// The best state seen at a round's end.
struct Best {
    worst: f64,
    uv: Vec<Vec<[f64; 2]>>,
    energy: f64,
    weights: Vec<f64>,
    at: usize,
}

/// The Newton polish from `state` in Lawson rounds (see the module documentation), each
/// piece allowed `allowed` error_avg. `joint` holds the starting weights.
pub(super) fn polish_rounds(
    joint: &Joint,
    options: &GarmentOptions,
    allowed: &[f64],
    state: &mut State,
    systems: &mut [PieceSystem],
) -> Result<Rounds> {
    let n = systems.len();
    let mut weights = joint.piece_weight.to_vec();
    let rounds = if options.piece_error_ratio > 0.0 {
        LAWSON_ROUNDS as usize
    } else {
        0
    };
    let (mut steps_left, mut work_left) = (options.newton_iterations, options.newton_work);
    let mut forced = vec![false; n];
    let mut reweighted_at = Vec::new();
    let mut iterations = 0;
    let mut best: Option<Best> = None;
    let stop = loop {
        let round = Joint {
            piece_weight: &weights,
            ..*joint
        };
        let more = reweighted_at.len() < rounds;
        let moving = Moving {
            forced: &forced,
            plateau: more,
            seam_tolerance: options.seam_tolerance,
        };
        let polish = newton::polish(
            &round,
            Curvature::Exact,
            (steps_left, work_left, allowed),
            &moving,
            &mut state.uv,
            systems,
            (&mut state.energy, &mut state.flipped),
            &mut state.history,
        )?;
        iterations += polish.iterations;
        steps_left -= polish.iterations;
        work_left -= polish.work;
        let worst = worst_ratio(&polish.errors, allowed);
        let improved = best.as_ref().map_or(true, |b| worst < b.worst);
        if improved {
            best = Some(Best {
                worst,
                uv: state.uv.clone(),
                energy: state.energy,
                weights: weights.clone(),
                at: state.history.len() - 1,
            });
        }
        if polish.stop != NewtonStop::Stalled || !more || !improved || worst <= 1.0 {
            break polish.stop;
        }
        let ratios: Vec<f64> = polish
            .errors
            .iter()
            .zip(allowed)
            .map(|(e, a)| if *a > 0.0 { e / a } else { 1.0 })
            .collect();
        weights = reweighted(&weights, &ratios);
        for (s, &c) in systems.iter_mut().zip(&weights) {
            s.faces = c;
        }
        // The pieces over their allowance and their seam neighbours move in the next round.
        let over: Vec<bool> = ratios.iter().map(|&r| r > 1.0).collect();
        forced = over.clone();
        for (pieces, _, _) in &joint.seams.seams {
            let [a, b] = *pieces;
            if over[a] || over[b] {
                forced[a] = true;
                forced[b] = true;
            }
        }
        let round = Joint {
            piece_weight: &weights,
            ..*joint
        };
        (state.energy, state.flipped) = round.local_step(&state.uv, systems);
        reweighted_at.push(state.history.len());
        state.history.push(state.energy);
    };
    let best = best.expect("one round ran");
    if best.at + 1 != state.history.len() {
        // The last round did not lower the largest ratio: back to the best round's end.
        state.uv = best.uv;
        state.energy = best.energy;
        for (s, &c) in systems.iter_mut().zip(&best.weights) {
            s.faces = c;
        }
    }
    Ok(Rounds {
        iterations,
        stop,
        reweighted_at,
        weights: best.weights,
        kept_at: best.at,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lawson's update: each weight times its ratio, the smallest then 1, a round's factor
    /// within MAX_STEP and the spread within MAX_SPREAD.
    #[test]
    fn weights_follow_the_ratios() {
        let w = reweighted(&[1.0, 4.0], &[0.87, 7.15]);
        assert_eq!(w[0], 1.0);
        assert!((w[1] - 4.0 * 7.15 / 0.87).abs() <= 1e-12 * w[1], "{w:?}");
        let w = reweighted(&[1.0, 1.0, 1.0], &[1e3, 1.0, 0.0]);
        assert_eq!(w, vec![MAX_STEP * MAX_STEP, MAX_STEP, 1.0]);
        let w = reweighted(&[1.0, 5e3], &[1.0 / MAX_STEP, MAX_STEP]);
        assert_eq!(w, vec![1.0, MAX_SPREAD]);
    }

    #[test]
    fn plateau_needs_a_full_window_of_small_gains() {
        let falling: Vec<f64> = (0..20).map(|k| 10.0 * 0.99f64.powi(k)).collect();
        assert!(!plateaued(&falling[..PLATEAU_WINDOW]));
        assert!(!plateaued(&falling), "1 % per step is 10 % per window");
        let flat: Vec<f64> = (0..=PLATEAU_WINDOW)
            .map(|k| 5.0 - 1e-3 * k as f64)
            .collect();
        assert!(plateaued(&flat));
        assert_eq!(worst_ratio(&[1.0, 6.0, 3.0], &[2.0, 3.0, 0.0]), 2.0);
    }
}
