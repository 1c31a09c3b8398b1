//! The quality stop rule: stop when the objective has settled, not when the uv stops
//! moving.
//!
//! The test is the relative function-value test of quasi-Newton codes (L-BFGS-B's
//! `factr` / SciPy's `ftol`: (f_k − f_{k+1}) / f_k ≤ ε; Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., Sec. 3.3 and the stopping tests of Byrd, Lu, Nocedal & Zhu
//! 1995), taken over a window of iterations instead of one: accelerated local–global runs
//! alternate stretches where the objective barely moves (rejected candidates, a slowly
//! bending limb) with stretches of real progress, and a one-iteration test stops in the
//! first stall. Two floors keep it from running on where there is nothing left to gain:
//! the objective per unit area at rounding level (an exact net or a developable piece),
//! and the motion rule at a thousandth of the motion tolerance (a piece that no longer
//! moves at all) while the objective no longer falls faster than the settled rate: near
//! an exact net the uv moves little per iteration while the objective still falls by a
//! fixed fraction each time (linear convergence to error 0), which is not settled.

/// Iterations the objective's decrease is measured over.
pub const QUALITY_WINDOW: usize = 40;

/// The objective has settled when it fell by at most this fraction of its value over the
/// last [`QUALITY_WINDOW`] iterations (0.05 % per iteration on average; over the first
/// iterations after a start, the same average over the iterations there are, so that a
/// warm start from a settled result stops at once).
pub const QUALITY_DECREASE: f64 = 0.02;

/// Objective per unit area (Σ A_t ‖B_t − Y_t‖² / Σ A_t) at which the piece is exact to
/// rounding: a residual of 1e-10 per Jacobian entry, far below anything a fabric shows.
pub const OBJECTIVE_FLOOR: f64 = 1e-20;

/// The quality rule's motion floor as a fraction of the motion tolerance.
pub const MOTION_FLOOR: f64 = 1e-3;

/// Whether the motion floor may stop the run: the last iteration lowered the objective
/// (`history` as for [`objective_settled`]) by at most the settled average rate,
/// [`QUALITY_DECREASE`] / [`QUALITY_WINDOW`] of its value. A history of one entry has no
/// decrease to measure and does not hold the floor back.
pub fn motion_floor_allowed(history: &[f64]) -> bool {
    match history {
        [.., before, last] => before - last <= QUALITY_DECREASE / QUALITY_WINDOW as f64 * before,
        _ => true,
    }
}

/// Whether the objective history (`history[0]` the start's objective, one entry per
/// iteration after it, non-increasing) has settled by the windowed relative-decrease
/// test, or has reached [`OBJECTIVE_FLOOR`] relative to `area` (the piece's area, in the
/// same units as the objective).
pub fn objective_settled(history: &[f64], area: f64) -> bool {
    let Some(&last) = history.last() else {
        return false;
    };
    if last <= OBJECTIVE_FLOOR * area {
        return true;
    }
    let window = QUALITY_WINDOW.min(history.len() - 1);
    if window == 0 {
        return false;
    }
    fell_at_most(history, window, QUALITY_DECREASE * (window as f64 / QUALITY_WINDOW as f64))
}

/// Whether the last value of `history` is at most `fraction` below the one `window`
/// iterations earlier (`window` < `history.len()`): the windowed relative decrease both the
/// quality rule and the barrier run's rule (see `barrier`) test.
pub(crate) fn fell_at_most(history: &[f64], window: usize, fraction: f64) -> bool {
    let (before, last) = (
        history[history.len() - 1 - window],
        history[history.len() - 1],
    );
    before - last <= fraction * before
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A geometric decrease (an exact net being approached: 3 % per iteration) never
    /// settles until the floor; a stall longer than one iteration but shorter than the
    /// window does not stop it, early or late; a creep of 0.01 % per iteration settles at
    /// once, and one of 1 % never; the window's average rate holds before it has filled.
    #[test]
    fn windowed_rule_on_synthetic_histories() {
        let geometric: Vec<f64> = (0..2000).map(|k| 0.97f64.powi(k)).collect();
        let first = (1..=geometric.len())
            .find(|&n| objective_settled(&geometric[..n], 1.0))
            .expect("reaches the floor");
        // 0.97^k ≤ 1e-20 first at k = 1512.
        assert_eq!(first, 1513);
        assert!(geometric[first - 1] <= 1e-20 && geometric[first - 2] > 1e-20);

        // Progress (1 % per iteration), a 30-iteration stall, progress again: no stop in
        // the stall. Nor in a stall of 2 iterations after 2 of progress.
        let stall = |from: usize, to: usize| {
            let mut f = 1.0;
            (0..200)
                .map(|k| {
                    if !(from..to).contains(&k) {
                        f *= 0.99;
                    }
                    f
                })
                .collect::<Vec<f64>>()
        };
        for (from, to) in [(50, 80), (3, 5)] {
            let h = stall(from, to);
            assert!(
                (1..=200).all(|n| !objective_settled(&h[..n], 1.0)),
                "stall {from}..{to}"
            );
        }
        // Falling 1.9 % over the 40 iterations settles, 2.1 % does not.
        let over = |total: f64| {
            (0..=40)
                .map(|k| 1.0 - total * k as f64 / 40.0)
                .collect::<Vec<_>>()
        };
        assert!(objective_settled(&over(0.019), 1.0));
        assert!(!objective_settled(&over(0.021), 1.0));
        assert!(!objective_settled(&over(0.021)[..21], 1.0));

        // A creep of 1e-4 per iteration: below the 5e-4 average, settled at the first
        // iteration (a warm start from a settled result).
        let creep: Vec<f64> = (0..100).map(|k| 1.0 - 1e-4 * k as f64).collect();
        let first = (1..=creep.len())
            .find(|&n| objective_settled(&creep[..n], 1.0))
            .unwrap();
        assert_eq!(first, 2);
        // 1 % per iteration never settles.
        let fast: Vec<f64> = (0..100).map(|k| 0.99f64.powi(k)).collect();
        assert!((1..=100).all(|n| !objective_settled(&fast[..n], 1.0)));
        assert!(!objective_settled(&[1.0], 1.0));
        // The floor is relative to the area: 1e-21 is exact for area 1, not for 1e-3.
        assert!(objective_settled(&[1.0, 1e-21], 1.0));
        assert!(!objective_settled(&[1.0, 1e-21], 1e-3));
        assert!(!objective_settled(&[], 1.0));
    }

    /// The motion floor is held back while the objective falls faster than 0.05 % per
    /// iteration (an exact net approached at 25 % per iteration), not at or below it.
    #[test]
    fn motion_floor_waits_for_the_objective() {
        assert!(!motion_floor_allowed(&[1e-10, 0.75e-10]));
        assert!(!motion_floor_allowed(&[1.0, 1.0 - 6e-4]));
        assert!(motion_floor_allowed(&[1.0, 1.0 - 4e-4]));
        assert!(motion_floor_allowed(&[1.0, 1.0]));
        assert!(motion_floor_allowed(&[1.0]));
        assert!(motion_floor_allowed(&[]));
    }
}
