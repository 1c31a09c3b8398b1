//! The joint local–global phase: block local–global iterations (see `joint`), each
//! accelerated by Anderson's extrapolation or an L-BFGS candidate, and the rule that ends
//! the phase.
//!
//! Two stop rules:
//! - without the Newton polish, once the seams match within `seam_tolerance`, the
//!   library's quality rule [`objective_settled`]: the local–global result is the answer,
//!   so it runs until E has settled;
//! - with it, a hand-over once E has left its fast phase: E fell by at most
//!   [`HANDOVER_DECREASE`] over the last [`HANDOVER_WINDOW`] iterations (or has settled
//!   with the seams matched), and the seams either match or creep as well (their largest
//!   mismatch fell by at most that fraction over the window: a garment whose seams close
//!   slowly, like the C test's half tubes at 1.1e-4 after 500 iterations, would otherwise
//!   run to `max_iterations`; the polish closes them, moving every piece while one is
//!   open).
//!   The first iterations close the seams and give up the separate solutions' strain, E
//!   falling by orders of magnitude; after that E creeps by a few per cent per iteration
//!   along the pieces' in-plane bending, which a Newton step resolves in one move
//!   (`joint::newton`). Measured on the test garments and the 10 × 20k benchmark (see
//!   docs/notes/2026-12-24-garment-speed.md), the polish from the hand-over ends at the
//!   same or lower ratios to the pieces' own errors as from the settled state, and the
//!   hundreds of creeping iterations are saved. It is the usual globalisation of a
//!   Newton method by a cheap first-order start (Nocedal & Wright, *Numerical
//!   Optimization*, 2nd ed., §3.5 on the choice of the starting point): the Newton phase
//!   needs a start in its basin, not a converged one.

use super::{flatten_into, unflatten_from, GarmentOptions, Joint, PieceSystem, State};
use crate::error::Result;
use crate::flatten::anderson::Anderson;
use crate::flatten::local_step::YarnAngle;
use crate::flatten::quasi_newton::QuasiNewton;
use crate::flatten::stop::{fell_at_most, objective_settled};

/// Iterations the hand-over's decrease of E is measured over.
pub const HANDOVER_WINDOW: usize = 10;

/// E has left its fast phase once it fell by at most this fraction over the last
/// [`HANDOVER_WINDOW`] iterations (it no longer halves: about 7 % per iteration).
pub const HANDOVER_DECREASE: f64 = 0.5;

/// The sufficient-decrease fraction of the L-BFGS candidate's backtracking test.
const ARMIJO: f64 = 1e-4;

/// Whether the phase may stop at `history` (see the module documentation): `hand_over`
/// when the Newton polish follows.
pub(super) fn may_stop(
    mismatches: &[f64],
    options: &GarmentOptions,
    hand_over: bool,
    history: &[f64],
    weighted_area: f64,
) -> bool {
    let matched = mismatches
        .last()
        .is_some_and(|&m| m <= options.seam_tolerance);
    if hand_over && history.len() > HANDOVER_WINDOW {
        // The seams too may creep: then the polish closes them (it moves every piece
        // while a seam is open).
        let seams_creep = matched || fell_at_most(mismatches, HANDOVER_WINDOW, HANDOVER_DECREASE);
        if seams_creep && fell_at_most(history, HANDOVER_WINDOW, HANDOVER_DECREASE) {
            return true;
        }
    }
    matched && objective_settled(history, weighted_area)
}

/// The flattened vectors of the acceleration (all pieces' uv, vertex-interleaved).
struct Flat {
    uv: Vec<f64>,
    plain: Vec<f64>,
    accelerated: Vec<f64>,
    residual: Vec<f64>,
    gradient: Vec<f64>,
}

/// The acceleration of the plain steps.
enum Accelerator {
    None,
    Anderson(Anderson),
    QuasiNewton(QuasiNewton),
}

/// Runs the local–global iterations from `state` (whose local step the systems hold)
/// until [`may_stop`] or `options.max_iterations`; returns the iterations run and whether
/// the stop rule was met.
pub(super) fn run(
    joint: &Joint,
    options: &GarmentOptions,
    hand_over: bool,
    state: &mut State,
    systems: &mut [PieceSystem],
) -> Result<(u32, bool)> {
    // The area the objective's rounding floor is measured against: E weighs each face by
    // its piece's c_p.
    let weighted_area: f64 = systems
        .iter()
        .map(|s| s.faces * s.geometry.total_area)
        .sum();
    let dim: usize = state.uv.iter().map(|u| 2 * u.len()).sum();
    let mut accelerator = if options.lbfgs_history > 0 {
        Accelerator::QuasiNewton(QuasiNewton::new(options.lbfgs_history as usize, dim))
    } else if options.solver.anderson_history > 0 {
        Accelerator::Anderson(Anderson::new(options.solver.anderson_history as usize, dim))
    } else {
        Accelerator::None
    };
    let mut flat = Flat {
        uv: vec![0.0; dim],
        plain: vec![0.0; dim],
        accelerated: vec![0.0; dim],
        residual: vec![0.0; dim],
        gradient: vec![0.0; dim],
    };
    let split = options.seam_split && options.lbfgs_history == 0;
    let (split_count, split_sides) = joint.seams.split_sides();
    let mut iterations = 0;
    let mut mismatches = Vec::new();
    loop {
        mismatches.push(joint.seams.max_mismatch(&state.uv));
        if may_stop(
            &mismatches,
            options,
            hand_over,
            &state.history,
            weighted_area,
        ) {
            return Ok((iterations, true));
        }
        if iterations >= options.max_iterations {
            return Ok((iterations, false));
        }
        let mut plain = state.uv.clone();
        joint.global_step(&mut plain, systems)?;
        if split {
            joint.split_step((split_count, &split_sides), &mut plain, systems)?;
        }
        let accepted = match &mut accelerator {
            Accelerator::QuasiNewton(qn) => {
                lbfgs_candidate(joint, qn, &plain, &mut flat, state, systems)
            }
            Accelerator::Anderson(aa) => {
                anderson_candidate(joint, aa, &plain, &mut flat, state, systems)
            }
            Accelerator::None => false,
        };
        if !accepted {
            state.uv = plain;
            (state.energy, state.flipped) = joint.local_step(&state.uv, systems);
        }
        state.history.push(state.energy);
        iterations += 1;
    }
}

/// The systems' yarn angles, to restore after a rejected candidate's local step.
fn saved_yarn(systems: &[PieceSystem]) -> Vec<Vec<YarnAngle>> {
    systems.iter().map(|s| s.yarn.clone()).collect()
}

fn restore_yarn(systems: &mut [PieceSystem], saved: &[Vec<YarnAngle>]) {
    for (s, y) in systems.iter_mut().zip(saved) {
        s.yarn.clone_from(y);
    }
}

/// Tries the L-BFGS candidate from `state` towards `plain` (full step, then half) under
/// Armijo's test; moves `state` to it and returns true when accepted.
fn lbfgs_candidate(
    joint: &Joint,
    qn: &mut QuasiNewton,
    plain: &[Vec<[f64; 2]>],
    flat: &mut Flat,
    state: &mut State,
    systems: &mut [PieceSystem],
) -> bool {
    flatten_into(&state.uv, &mut flat.uv);
    flatten_into(plain, &mut flat.plain);
    for ((r, p), x) in flat.residual.iter_mut().zip(&flat.plain).zip(&flat.uv) {
        *r = p - x;
    }
    joint.half_gradient(&flat.residual, systems, &mut flat.gradient);
    let Some(slope) = qn.candidate(
        &flat.uv,
        &flat.gradient,
        &flat.residual,
        &mut flat.accelerated,
    ) else {
        return false;
    };
    let saved = saved_yarn(systems);
    for step in [1.0, 0.5] {
        if step < 1.0 {
            for (a, x) in flat.accelerated.iter_mut().zip(&flat.uv) {
                *a = 0.5 * (*a + x);
            }
        }
        if !flat.accelerated.iter().all(|x| x.is_finite()) {
            return false;
        }
        let mut candidate = state.uv.clone();
        unflatten_from(&flat.accelerated, &mut candidate);
        let (e, f) = joint.local_step(&candidate, systems);
        // ∇E = 2g, so the decrease of E promised along step·d is 2·step·gᵀd.
        if e <= state.energy + ARMIJO * 2.0 * step * slope && f <= state.flipped {
            (state.uv, state.energy, state.flipped) = (candidate, e, f);
            return true;
        }
        restore_yarn(systems, &saved);
    }
    false
}

/// Tries Anderson's extrapolation from `state` and `plain`; moves `state` to it and
/// returns true when it lowers E without more flipped faces.
fn anderson_candidate(
    joint: &Joint,
    aa: &mut Anderson,
    plain: &[Vec<[f64; 2]>],
    flat: &mut Flat,
    state: &mut State,
    systems: &mut [PieceSystem],
) -> bool {
    flatten_into(&state.uv, &mut flat.uv);
    flatten_into(plain, &mut flat.plain);
    aa.extrapolate(&flat.uv, &flat.plain, &mut flat.accelerated);
    if !flat.accelerated.iter().all(|x| x.is_finite()) {
        return false;
    }
    let mut candidate = state.uv.clone();
    unflatten_from(&flat.accelerated, &mut candidate);
    let saved = saved_yarn(systems);
    let (e, f) = joint.local_step(&candidate, systems);
    if e < state.energy && f <= state.flipped {
        (state.uv, state.energy, state.flipped) = (candidate, e, f);
        true
    } else {
        restore_yarn(systems, &saved);
        false
    }
}
