//! The warm-started Chebyshev projection of [`super::chebyshev`] for `LANES` faces at once,
//! written without branches so the compiler turns each line into one SIMD instruction.
//!
//! Every iteration after the first starts each face from its previous yarn angle, which is
//! close to the new minimum, so a fixed number of Newton steps on F(α) (the
//! F of `chebyshev.rs`) settles almost every face. The yarn angle is carried as
//! (cos α, sin α) and moved by rotations (short Taylor series), so no face calls `sin_cos`.
//! A lane is accepted only when the result is as good as the scalar path's would be:
//! F'' > 0 at every Newton iterate (one basin, no saddle), the last step below
//! [`CONVERGED`] (a further step would be below ~1e-11 rad; the tests check it), α inside
//! the allowed interval, and F at the result not above F at the warm start — which is the
//! local step's monotone guarantee.
//! Lanes that fail any test are marked unsettled and redone by the scalar, safeguarded
//! [`super::chebyshev::project`] (the first iteration, shear-limit contacts, degenerate
//! faces). No fused multiply–add is used, so every instruction set gives the same bits.

use std::f64::consts::FRAC_1_SQRT_2;

/// Faces per batch.
pub const LANES: usize = 16;
/// Most Newton steps per face (the warm start is typically 1e-3 rad away: 1e-3 → 1e-6 →
/// 1e-12); a batch stops earlier once all its lanes have converged.
const NEWTON_STEPS: usize = 5;
/// The first `LONG_STEPS` Newton steps may turn α by up to `MAX_STEP`, the later ones by up
/// to `MAX_SHORT_STEP` (their rotation needs a much shorter series; a face still moving
/// that far is not converged and goes to the scalar path anyway).
const LONG_STEPS: usize = 2;
const MAX_STEP: f64 = 0.5;
const MAX_SHORT_STEP: f64 = 1e-2;
/// A face whose last Newton step is shorter than this (radians) is converged: α is then
/// within ~1e-9 rad of the minimiser and F within rounding of its minimum.
const CONVERGED: f64 = 1e-6;

/// Inputs: per lane the face Jacobian B (row-major, as `Mat2`) and the warm start
/// (cos α, sin α); NaN warm starts simply come back unsettled.
#[derive(Clone, Copy, Default)]
pub struct Batch {
    pub b: [[f64; LANES]; 4],
    pub cos: [f64; LANES],
    pub sin: [f64; LANES],
}

impl Batch {
    /// Puts face Jacobian `b` with warm start (cos α, sin α) into `lane`.
    #[inline]
    pub fn set(&mut self, lane: usize, b: &[f64; 4], cos: f64, sin: f64) {
        for (row, &value) in self.b.iter_mut().zip(b) {
            row[lane] = value;
        }
        (self.cos[lane], self.sin[lane]) = (cos, sin);
    }
}

/// Outputs: the target Y, the new (cos α, sin α), ‖B − Y‖² and whether the lane settled.
#[derive(Clone, Copy)]
pub struct Settled {
    pub target: [[f64; LANES]; 4],
    pub cos: [f64; LANES],
    pub sin: [f64; LANES],
    pub distance_sq: [f64; LANES],
    pub ok: [bool; LANES],
}

impl Default for Settled {
    fn default() -> Self {
        Settled {
            target: [[0.0; LANES]; 4],
            cos: [0.0; LANES],
            sin: [0.0; LANES],
            distance_sq: [0.0; LANES],
            ok: [false; LANES],
        }
    }
}

/// Projects a batch; `sin_min` = sin α0 (the allowed yarn angles [α0, π − α0] are exactly
/// those with sin α ≥ sin α0).
#[allow(unsafe_code)] // the call of the AVX2 copy below
pub fn project_batch(batch: &Batch, sin_min: f64, out: &mut Settled) {
    #[cfg(all(target_arch = "x86_64", not(miri)))]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        unsafe { project_batch_avx2(batch, sin_min, out) };
        return;
    }
    project_lanes(batch, sin_min, out);
}

// `unsafe` only because a `#[target_feature]` function must be on Rust before 1.86 (the
// crate's minimum is 1.80); its body is safe code compiled for AVX2.
#[cfg(all(target_arch = "x86_64", not(miri)))]
#[target_feature(enable = "avx2")]
#[allow(unsafe_code)]
unsafe fn project_batch_avx2(batch: &Batch, sin_min: f64, out: &mut Settled) {
    project_lanes(batch, sin_min, out);
}

/// Each stage is one loop over the lanes with straight-line code in its body, which is
/// the shape the compiler's vectoriser reliably turns into SIMD instructions.
#[inline(always)]
fn project_lanes(batch: &Batch, sin_min: f64, out: &mut Settled) {
    let k = FRAC_1_SQRT_2;
    let b = &batch.b;
    // C = R_{π/4}ᵀ B and the constants (P, Q, D) of F (see chebyshev.rs).
    let mut cm = [[0.0; LANES]; 4];
    let (mut p, mut q, mut d) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    for i in 0..LANES {
        cm[0][i] = k * (b[0][i] + b[2][i]);
        cm[1][i] = k * (b[1][i] + b[3][i]);
        cm[2][i] = k * (b[2][i] - b[0][i]);
        cm[3][i] = k * (b[3][i] - b[1][i]);
        let r1 = cm[0][i] * cm[0][i] + cm[1][i] * cm[1][i];
        let r2 = cm[2][i] * cm[2][i] + cm[3][i] * cm[3][i];
        p[i] = r1 + r2;
        q[i] = r2 - r1;
        d[i] = 2.0 * (b[0][i] * b[3][i] - b[1][i] * b[2][i]);
    }
    let (mut c, mut s) = (batch.cos, batch.sin);
    let mut ok = [true; LANES];
    let mut f_start = [0.0; LANES];
    let mut last = [0.0; LANES];
    for it in 0..NEWTON_STEPS {
        for i in 0..LANES {
            let (f, f1, f2) = eval(p[i], q[i], d[i], c[i], s[i]);
            if it == 0 {
                f_start[i] = f;
            }
            ok[i] &= f2 > 0.0;
            let step = -f1 / f2;
            last[i] = step.abs();
            (c[i], s[i]) = if it < LONG_STEPS {
                rotate(c[i], s[i], step.clamp(-MAX_STEP, MAX_STEP))
            } else {
                rotate_short(c[i], s[i], step.clamp(-MAX_SHORT_STEP, MAX_SHORT_STEP))
            };
        }
        // Late in a solve most warm starts are within 1e-6 rad after one or two steps:
        // the batch stops as soon as every lane that can still settle has converged. The
        // test is per batch, and batches are fixed runs of faces, so the thread count
        // does not change the result.
        if (0..LANES).all(|i| !ok[i] || last[i] <= CONVERGED) {
            break;
        }
    }
    for i in 0..LANES {
        // Rotations keep c² + s² = 1 to rounding; one Newton step for 1/√ removes drift.
        let norm = 1.5 - 0.5 * (c[i] * c[i] + s[i] * s[i]);
        (c[i], s[i]) = (c[i] * norm, s[i] * norm);
        ok[i] &= last[i] <= CONVERGED && s[i] >= sin_min;
        let inv_s = 1.0 / s[i];
        let g = (p[i] + q[i] * c[i] + d[i] * s[i]).max(0.0);
        let f_end = 2.0 * inv_s * inv_s - 2.0 * inv_s * g.sqrt();
        // Near convergence F changes by less than its rounding: keep the warm start then,
        // as the scalar path does, so the local step never increases the objective.
        let improved = f_end <= f_start[i]; // false for NaN
        c[i] = if improved { c[i] } else { batch.cos[i] };
        s[i] = if improved { s[i] } else { batch.sin[i] };
    }
    for i in 0..LANES {
        let y = target([cm[0][i], cm[1][i], cm[2][i], cm[3][i]], c[i], s[i]);
        let mut dist = 0.0;
        for j in 0..4 {
            out.target[j][i] = y[j];
            dist += (b[j][i] - y[j]) * (b[j][i] - y[j]);
        }
        out.distance_sq[i] = dist;
        out.ok[i] = ok[i] && dist.is_finite();
    }
    out.cos = c;
    out.sin = s;
}

/// (F, F', F'') at the angle (c, s) = (cos α, sin α): one square root, two divisions.
#[inline(always)]
fn eval(p: f64, q: f64, d: f64, c: f64, s: f64) -> (f64, f64, f64) {
    let g = (p + q * c + d * s).max(0.0);
    let g1 = d * c - q * s;
    let g2 = p - g;
    let h = g.sqrt();
    let inv = 1.0 / (s * h); // g = 0 gives ∞ and an unsettled lane
    let x = h * inv; // 1 / sin α
    let inv_h = s * inv;
    let x1 = -c * x * x;
    let x2 = (1.0 + c * c) * x * x * x;
    let h1 = 0.5 * g1 * inv_h;
    let h2 = 0.5 * (g2 - 2.0 * h1 * h1) * inv_h;
    let f = 2.0 * x * x - 2.0 * x * h;
    let f1 = 4.0 * x * x1 - 2.0 * (x1 * h + x * h1);
    let f2 = 4.0 * (x1 * x1 + x * x2) - 2.0 * (x2 * h + 2.0 * x1 * h1 + x * h2);
    (f, f1, f2)
}

/// (c, s) turned by `d` radians, |d| ≤ MAX_STEP: Taylor series of sin d to d¹⁵ and cos d
/// to d¹⁶ (remainders below 1e-19 there) in nested form; the coefficients are
/// reciprocals so that no division is spent on them.
#[inline(always)]
fn rotate(c: f64, s: f64, d: f64) -> (f64, f64) {
    // 1/((2k)(2k+1)) and 1/((2k−1)(2k)), innermost first.
    const SIN: [f64; 7] = [
        1.0 / 210.0,
        1.0 / 156.0,
        1.0 / 110.0,
        1.0 / 72.0,
        1.0 / 42.0,
        1.0 / 20.0,
        1.0 / 6.0,
    ];
    const COS: [f64; 8] = [
        1.0 / 240.0,
        1.0 / 182.0,
        1.0 / 132.0,
        1.0 / 90.0,
        1.0 / 56.0,
        1.0 / 30.0,
        1.0 / 12.0,
        1.0 / 2.0,
    ];
    let d2 = d * d;
    let sd = d * SIN.iter().fold(1.0, |acc, &k| 1.0 - d2 * k * acc);
    let cd = COS.iter().fold(1.0, |acc, &k| 1.0 - d2 * k * acc);
    (c * cd - s * sd, s * cd + c * sd)
}

/// `rotate` for |d| ≤ MAX_SHORT_STEP: sin d to d⁷, cos d to d⁸ (remainders below 1e-20).
#[inline(always)]
fn rotate_short(c: f64, s: f64, d: f64) -> (f64, f64) {
    let d2 = d * d;
    let sd = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
    let cd = 1.0
        - d2 * 0.5
            * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
    (c * cd - s * sd, s * cd + c * sd)
}

/// Y(α) = R Σ Vᵀ with the Procrustes-optimal V, as `chebyshev::target_at`.
#[inline(always)]
fn target(cm: [f64; 4], c: f64, s: f64) -> [f64; 4] {
    let k = FRAC_1_SQRT_2;
    // Half angles: the root on the side where it does not cancel, the other from
    // sin(α/2) cos(α/2) = sin α / 2.
    let m = (0.5 * (1.0 + c.abs())).sqrt();
    let other = 0.5 * s / m;
    let (ct, st) = if c >= 0.0 { (m, other) } else { (other, m) };
    let inv = 1.0 / (ct * st);
    let (l1, l2) = (k * st * inv, k * ct * inv); // 1/(√2 cos θ), 1/(√2 sin θ)
    let (x, y) = (cm[0] * l1 + cm[3] * l2, cm[1] * l1 - cm[2] * l2);
    let r = (x * x + y * y).sqrt();
    let inv_r = 1.0 / r;
    let (cp, sp) = if r > 0.0 {
        (x * inv_r, y * inv_r)
    } else {
        (1.0, 0.0)
    };
    [
        k * (l1 * cp + l2 * sp),
        k * (l1 * sp - l2 * cp),
        k * (l1 * cp - l2 * sp),
        k * (l1 * sp + l2 * cp),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flatten::chebyshev::{project, MIN_YARN_ANGLE};
    use std::f64::consts::PI;

    fn random_jacobians(n: usize, seed: u64) -> Vec<[f64; 4]> {
        let mut rng = crate::generate::SplitMix64::new(seed);
        (0..n)
            .map(|_| {
                let s = 0.2 + 2.0 * rng.next_f64();
                [
                    s * (1.0 + 0.4 * rng.symmetric()),
                    s * 0.5 * rng.symmetric(),
                    s * 0.5 * rng.symmetric(),
                    s * (1.0 + 0.4 * rng.symmetric()),
                ]
            })
            .collect()
    }

    /// Settled lanes agree with the scalar projection from the same warm start and never
    /// exceed the warm start's distance; the settle rate is high for warm starts near the
    /// answer. (The scalar path stops once a Newton step is below 1e-9 α, which leaves α a
    /// few 1e-9 rad, and more where F is very flat, off — hence loose bounds on α and Y, a
    /// tight one on the batch's own stationarity; the distances agree to rounding.)
    #[test]
    fn settled_lanes_match_the_scalar_projection() {
        let (lo, hi) = (MIN_YARN_ANGLE, PI - MIN_YARN_ANGLE);
        let bs = random_jacobians(4000, 11);
        let mut settled = 0;
        for (n, chunk) in bs.chunks(LANES).enumerate() {
            let mut batch = Batch::default();
            let mut warm = [0.0; LANES];
            for (i, b) in chunk.iter().enumerate() {
                let exact = project(b, f64::NAN, lo, hi).alpha;
                warm[i] = (exact + 2e-3 * (if n % 2 == 0 { 1.0 } else { -1.0 })).clamp(lo, hi);
                let (sin, cos) = warm[i].sin_cos();
                batch.set(i, b, cos, sin);
            }
            let mut out = Settled::default();
            project_batch(&batch, lo.sin(), &mut out);
            for (i, b) in chunk.iter().enumerate() {
                let scalar = project(b, warm[i], lo, hi);
                let at_warm = project(b, f64::NAN, warm[i], warm[i]).distance_sq;
                if out.ok[i] {
                    settled += 1;
                    let alpha = out.sin[i].atan2(out.cos[i]);
                    assert!((alpha - scalar.alpha).abs() < 1e-6, "{b:?}");
                    // Stationary to rounding: |F'| tiny next to F'' (the Newton step left).
                    let k = FRAC_1_SQRT_2;
                    let cm = [
                        k * (b[0] + b[2]),
                        k * (b[1] + b[3]),
                        k * (b[2] - b[0]),
                        k * (b[3] - b[1]),
                    ];
                    let (r1, r2) = (cm[0].powi(2) + cm[1].powi(2), cm[2].powi(2) + cm[3].powi(2));
                    let d = 2.0 * (b[0] * b[3] - b[1] * b[2]);
                    let (_, f1, f2) = eval(r1 + r2, r2 - r1, d, out.cos[i], out.sin[i]);
                    assert!((f1 / f2).abs() < 1e-11, "{b:?}: Newton step {}", f1 / f2);
                    assert!((out.cos[i].powi(2) + out.sin[i].powi(2) - 1.0).abs() < 1e-15);
                    let tol = 1e-12 * (1.0 + scalar.distance_sq);
                    assert!((out.distance_sq[i] - scalar.distance_sq).abs() < tol);
                    assert!(out.distance_sq[i] <= at_warm + tol);
                    for k in 0..4 {
                        assert!((out.target[k][i] - scalar.target[k]).abs() < 1e-5);
                    }
                }
            }
        }
        assert!(settled as f64 > 0.95 * bs.len() as f64, "settled {settled}");
    }

    #[test]
    fn nan_warm_starts_and_degenerate_faces_are_left_to_the_scalar_path() {
        let mut batch = Batch::default();
        batch.b[0] = [1.0; LANES];
        batch.b[3] = [1.0; LANES];
        batch.cos = [f64::NAN; LANES];
        batch.sin = [f64::NAN; LANES];
        batch.cos[1] = 0.0;
        batch.sin[1] = 1.0;
        for k in 0..4 {
            batch.b[k][2] = 0.0; // B = 0: F' has no root, √g = 0
        }
        batch.cos[2] = 0.0;
        batch.sin[2] = 1.0;
        let mut out = Settled::default();
        project_batch(&batch, MIN_YARN_ANGLE.sin(), &mut out);
        assert!(!out.ok[0] && out.ok[1] && !out.ok[2]);
        assert!(out.distance_sq[1] < 1e-24);
    }
}

#[cfg(test)]
mod speed {
    use super::*;
    use crate::flatten::chebyshev::{project, MIN_YARN_ANGLE};
    use std::f64::consts::PI;

    /// `cargo test --release --lib batch_speed -- --ignored --nocapture`
    #[test]
    #[ignore]
    fn batch_speed() {
        let (lo, hi) = (MIN_YARN_ANGLE, PI - MIN_YARN_ANGLE);
        let mut rng = crate::generate::SplitMix64::new(5);
        let n = 200_000;
        let mut batches = Vec::new();
        for _ in 0..n / LANES {
            let mut batch = Batch::default();
            for i in 0..LANES {
                let b = [
                    0.8 + 0.4 * rng.next_f64(),
                    0.3 * rng.next_f64() - 0.15,
                    0.3 * rng.next_f64() - 0.15,
                    0.8 + 0.4 * rng.next_f64(),
                ];
                let a = project(&b, f64::NAN, lo, hi).alpha + 1e-3;
                let (sin, cos) = a.sin_cos();
                batch.set(i, &b, cos, sin);
            }
            batches.push(batch);
        }
        let mut out = Settled::default();
        let (mut ok, mut acc) = (0, 0.0);
        let t = std::time::Instant::now();
        for b in &batches {
            project_batch(b, lo.sin(), &mut out);
            ok += out.ok.iter().filter(|&&o| o).count();
            acc += out.distance_sq[0];
        }
        let ns = t.elapsed().as_secs_f64() * 1e9 / n as f64;
        eprintln!("{ns:.1} ns per face, settled {ok} of {n} ({acc})");
    }
}
