//! The Chebyshev local step: the closest Chebyshev Jacobian Y ∈ 𝔅 to a face Jacobian B
//! (paper Eq. 8), computed exactly.
//!
//! 𝔅 = { R Σ Vᵀ : R = R_{π/4}, Σ = diag(λ1, λ2), 1/λ1² + 1/λ2² = 2, V ∈ SO(2) }. With
//! 1/λ1 = √2 cos θ, 1/λ2 = √2 sin θ the yarn angle is α = 2θ. For fixed α the best V is a
//! closed-form Procrustes rotation; substituting it leaves a function of α alone:
//!
//!   ‖B − Y(α)‖² = ‖B‖² + F(α),  F(α) = 2/sin²α − (2/sin α)·√(P + Q cos α + D sin α),
//!
//! where C = Rᵀ B, P = ‖B‖², Q = ‖C row 2‖² − ‖C row 1‖², D = 2 det B. F → +∞ at α → 0, π,
//! so the projection is a 1-D minimisation over the allowed yarn angles [α0, π − α0]
//! (the shear limit, Sec. 5.2), solved by safeguarded Newton with a bisection fallback to
//! machine precision. The result is never worse than the warm start (the previous α), which
//! is what makes the local–global objective non-increasing.

use crate::linalg::{small, Mat2};
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Smallest yarn angle considered when no shear limit is set (radians).
pub const MIN_YARN_ANGLE: f64 = 1e-8;

#[cfg(test)]
thread_local!(static EVALS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) });

/// Per-face constants of F(α).
#[derive(Debug, Clone, Copy)]
struct Coeffs {
    p: f64,
    q: f64,
    d: f64,
}

impl Coeffs {
    fn new(b: &Mat2) -> Coeffs {
        let c = rt_times(b);
        let r1 = c[0] * c[0] + c[1] * c[1];
        let r2 = c[2] * c[2] + c[3] * c[3];
        Coeffs {
            p: r1 + r2,
            q: r2 - r1,
            d: 2.0 * (b[0] * b[3] - b[1] * b[2]),
        }
    }

    #[cfg(test)]
    /// F(α).
    fn value(&self, alpha: f64) -> f64 {
        self.eval(&Angle::new(alpha)).0
    }

    /// (F(α), F'(α), F''(α)); F'' is NaN where √g has no derivative (g = 0).
    #[inline]
    fn eval(&self, angle: &Angle) -> (f64, f64, f64) {
        #[cfg(test)]
        EVALS.with(|e| e.set(e.get() + 1));
        let (s, c) = (angle.sin, angle.cos);
        let g = (self.p + self.q * c + self.d * s).max(0.0);
        let g1 = -self.q * s + self.d * c;
        let g2 = self.p - g;
        let h = g.sqrt();
        let x = 1.0 / s;
        let x1 = -c * x * x;
        let x2 = (1.0 + c * c) * x * x * x;
        let f = 2.0 * x * x - 2.0 * x * h;
        if h <= f64::MIN_POSITIVE.sqrt() {
            return (f, 4.0 * x * x1, f64::NAN);
        }
        let h1 = g1 / (2.0 * h);
        let h2 = (g2 - 2.0 * h1 * h1) / (2.0 * h);
        let f1 = 4.0 * x * x1 - 2.0 * (x1 * h + x * h1);
        let f2 = 4.0 * (x1 * x1 + x * x2) - 2.0 * (x2 * h + 2.0 * x1 * h1 + x * h2);
        (f, f1, f2)
    }
}

/// An angle with its sine and cosine, so Newton steps can rotate them instead of calling
/// `sin_cos` again (the local step's cost is dominated by trigonometry).
#[derive(Debug, Clone, Copy)]
struct Angle {
    rad: f64,
    sin: f64,
    cos: f64,
}

impl Angle {
    fn new(rad: f64) -> Angle {
        let (sin, cos) = rad.sin_cos();
        Angle { rad, sin, cos }
    }

    /// The angle `to`, reached from `self` by a rotation when the step is small (Taylor
    /// series of the step's sine and cosine, exact to rounding for |δ| < 1e-2).
    fn moved_to(&self, to: f64) -> Angle {
        let d = to - self.rad;
        if d.abs() >= 1e-2 {
            return Angle::new(to);
        }
        let d2 = d * d;
        let sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
        let cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
        Angle {
            rad: to,
            sin: self.sin * cd + self.cos * sd,
            cos: self.cos * cd - self.sin * sd,
        }
    }
}

/// C = R_{π/4}ᵀ B.
#[inline]
pub(crate) fn rt_times(b: &Mat2) -> Mat2 {
    let k = FRAC_1_SQRT_2;
    [
        k * (b[0] + b[2]),
        k * (b[1] + b[3]),
        k * (b[2] - b[0]),
        k * (b[3] - b[1]),
    ]
}

/// The result of projecting one face Jacobian.
#[derive(Debug, Clone, Copy)]
pub struct Projection {
    /// The closest Chebyshev Jacobian.
    pub target: Mat2,
    /// Its yarn angle α (radians).
    pub alpha: f64,
    /// cos α and sin α (the warm start of the next iteration's batched projection).
    pub cos_alpha: f64,
    pub sin_alpha: f64,
    /// ‖B − Y‖²_F.
    pub distance_sq: f64,
}

/// Projects `b` onto 𝔅 restricted to yarn angles in `[lo, hi]`. `warm` is the previous α
/// of this face (NaN when there is none: the interval is then scanned for the best basin).
pub fn project(b: &Mat2, warm: f64, lo: f64, hi: f64) -> Projection {
    if !warm.is_finite() {
        return project_cold(b, &ScanGrid::new(lo, hi));
    }
    let k = Coeffs::new(b);
    projection_at(b, &minimise(&k, Angle::new(warm.clamp(lo, hi)), lo, hi))
}

fn projection_at(b: &Mat2, angle: &Angle) -> Projection {
    let target = target_at(b, angle);
    // Measured directly: ‖B‖² + F(α) loses digits to cancellation near a perfect fit.
    Projection {
        target,
        alpha: angle.rad,
        cos_alpha: angle.cos,
        sin_alpha: angle.sin,
        distance_sq: small::frobenius_sq(&small::sub(b, &target)),
    }
}

/// Y(α) = R Σ Vᵀ with the Procrustes-optimal V for this α.
pub fn target_for(b: &Mat2, alpha: f64) -> Mat2 {
    target_at(b, &Angle::new(alpha))
}

fn target_at(b: &Mat2, angle: &Angle) -> Mat2 {
    // Half-angle formulas, each branch on the side where it does not cancel.
    let (s, c) = (angle.sin, angle.cos);
    let (st, ct) = if c >= 0.0 {
        let ct = (0.5 * (1.0 + c)).sqrt();
        (s / (2.0 * ct), ct)
    } else {
        let st = (0.5 * (1.0 - c)).sqrt();
        (st, s / (2.0 * st))
    };
    let l1 = FRAC_1_SQRT_2 / ct;
    let l2 = FRAC_1_SQRT_2 / st;
    let c = rt_times(b);
    // V = rotation by φ with (cos φ, sin φ) ∝ (c11 λ1 + c22 λ2, c12 λ1 − c21 λ2).
    let (x, y) = (c[0] * l1 + c[3] * l2, c[1] * l1 - c[2] * l2);
    let r = (x * x + y * y).sqrt();
    let r = if r.is_finite() { r } else { x.hypot(y) };
    let (cp, sp) = if r > 0.0 { (x / r, y / r) } else { (1.0, 0.0) };
    let k = FRAC_1_SQRT_2;
    [
        k * (l1 * cp + l2 * sp),
        k * (l1 * sp - l2 * cp),
        k * (l1 * cp - l2 * sp),
        k * (l1 * sp + l2 * cp),
    ]
}

/// The coarse grid of yarn angles the first iteration scans, with their sines and cosines
/// (the same for every face of a solve, so computed once rather than per face).
#[derive(Clone, Copy)]
pub struct ScanGrid {
    lo: f64,
    hi: f64,
    angles: [Angle; SAMPLES],
}

const SAMPLES: usize = 13;

impl ScanGrid {
    pub fn new(lo: f64, hi: f64) -> ScanGrid {
        let (a, b) = (lo.max(0.02), hi.min(PI - 0.02));
        let (a, b) = if a < b { (a, b) } else { (lo, hi) };
        let at = |i: usize| a + (b - a) * (i as f64) / ((SAMPLES - 1) as f64);
        ScanGrid {
            lo,
            hi,
            angles: std::array::from_fn(|i| Angle::new(at(i))),
        }
    }
}

/// `project` without a warm start, over a precomputed grid of `ScanGrid::new(lo, hi)`.
pub fn project_cold(b: &Mat2, grid: &ScanGrid) -> Projection {
    let k = Coeffs::new(b);
    projection_at(b, &global_minimum(&k, grid))
}

/// Without a warm start (first iteration): F has at most a few basins over the allowed
/// angles, so sample a coarse grid, refine the two lowest sampled local minima by Newton
/// and keep the better.
fn global_minimum(k: &Coeffs, grid: &ScanGrid) -> Angle {
    let (lo, hi) = (grid.lo, grid.hi);
    let f: [f64; SAMPLES] = std::array::from_fn(|i| k.eval(&grid.angles[i]).0);
    let mut best = [(f64::INFINITY, 0usize); 2];
    for i in 0..SAMPLES {
        let is_local_min = (i == 0 || f[i] <= f[i - 1]) && (i + 1 == SAMPLES || f[i] <= f[i + 1]);
        if is_local_min && f[i] < best[1].0 {
            best[1] = (f[i], i);
            if best[1].0 < best[0].0 {
                best.swap(0, 1);
            }
        }
    }
    let first = minimise(k, grid.angles[best[0].1], lo, hi);
    if best[1].0.is_infinite() {
        return first;
    }
    let second = minimise(k, grid.angles[best[1].1], lo, hi);
    if k.eval(&second).0 < k.eval(&first).0 {
        second
    } else {
        first
    }
}

/// Minimises F on [lo, hi] from `start`, going downhill to the nearest local minimum:
/// Newton steps while F' keeps its sign (widening the step when Newton is unusable), and
/// once a step crosses the minimum, safeguarded Newton inside that tight bracket. F
/// decreases along the way, so the result is never worse than `start` (checked anyway).
fn minimise(k: &Coeffs, start: Angle, lo: f64, hi: f64) -> Angle {
    let (f0, d0, d2) = k.eval(&start);
    if d0 == 0.0 || !d0.is_finite() {
        return start;
    }
    let (dir, bound) = if d0 < 0.0 { (1.0, hi) } else { (-1.0, lo) };
    let mut step = if d2 > 0.0 { (d0 / d2).abs() } else { 0.05 };
    let (mut a, mut fa, mut da) = (start, f0, d0);
    for _ in 0..200 {
        let target = (a.rad + dir * step).clamp(lo, hi);
        let x = a.moved_to(target);
        let tiny = (target - a.rad).abs() <= 1e-9 * a.rad;
        if tiny && d2 > 0.0 {
            return x; // a converged Newton step: x is exact to rounding
        }
        let (fx, dx, d2x) = k.eval(&x);
        if !(fx.is_finite() && dx.is_finite()) {
            step *= 0.25;
            continue;
        }
        if (dx < 0.0) != (da < 0.0) {
            let (x, fx) = root_of_derivative(k, (a, fa, da), (x, fx, dx, d2x));
            return if fx <= f0 { x } else { start };
        }
        if fx > fa {
            step *= 0.5; // overshot into the next basin without crossing a minimum's slope
            continue;
        }
        if target == bound {
            return x; // F' keeps its sign up to the end of the allowed interval
        }
        step = if d2x > 0.0 {
            (dx / d2x).abs().max(1e-12 * x.rad)
        } else {
            2.0 * step
        };
        (a, fa, da) = (x, fx, dx);
    }
    if fa <= f0 {
        a
    } else {
        start
    }
}

/// A minimum of F between `a` and `b`, whose F' have opposite signs: Newton from the
/// lower of the two, bisection when Newton leaves the bracket or stalls.
/// Returns the point and F there (for a final step below 1e-9 rad, F before it: the step
/// changes F by O(step³) beyond the decrease Newton predicts, far below rounding).
fn root_of_derivative(
    k: &Coeffs,
    (a, fa, da): (Angle, f64, f64),
    (b, fb, db, d2b): (Angle, f64, f64, f64),
) -> (Angle, f64) {
    // F' < 0 at `neg`, > 0 at `pos`.
    let (mut neg, mut pos) = if da < 0.0 {
        (a.rad, b.rad)
    } else {
        (b.rad, a.rad)
    };
    let (mut x, mut fx, mut d1, mut d2) = if fb < fa {
        (b, fb, db, d2b)
    } else {
        let (f, d, dd) = k.eval(&a);
        (a, f, d, dd)
    };
    let mut last_step = (pos - neg).abs();
    for _ in 0..100 {
        if d1 < 0.0 {
            neg = x.rad;
        } else {
            pos = x.rad;
        }
        let newton = x.rad - d1 / d2;
        let newton_ok = d2 > 0.0
            && (newton - neg) * (newton - pos) < 0.0
            && (newton - x.rad).abs() < 0.5 * last_step;
        let next = if newton_ok { newton } else { 0.5 * (neg + pos) };
        let step = (next - x.rad).abs();
        last_step = step;
        x = x.moved_to(next);
        if newton_ok && step <= 1e-9 * x.rad {
            break;
        }
        (fx, d1, d2) = k.eval(&x);
        if d1 == 0.0 || (pos - neg).abs() <= 4.0 * f64::EPSILON * x.rad {
            break;
        }
    }
    (x, fx)
}

/// The closest rotation (ARAP's local step), with its squared distance.
pub fn project_rotation(b: &Mat2) -> (Mat2, f64) {
    let r = small::closest_rotation(b);
    (r, small::frobenius_sq(&small::sub(b, &r)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist_sq(b: &Mat2, y: &Mat2) -> f64 {
        (0..4).map(|i| (b[i] - y[i]).powi(2)).sum()
    }

    fn in_target_set(y: &Mat2) -> bool {
        // J = Y⁻¹ has unit columns and positive determinant.
        let d = y[0] * y[3] - y[1] * y[2];
        let j = [y[3] / d, -y[1] / d, -y[2] / d, y[0] / d];
        let c1 = (j[0] * j[0] + j[2] * j[2]).sqrt();
        let c2 = (j[1] * j[1] + j[3] * j[3]).sqrt();
        d > 0.0 && (c1 - 1.0).abs() < 1e-12 && (c2 - 1.0).abs() < 1e-12
    }

    fn brute_force_min(b: &Mat2, lo: f64, hi: f64) -> f64 {
        // Dense scan over α and φ directly in the definition of 𝔅.
        let mut best = f64::INFINITY;
        let (na, np) = (2000, 720);
        for i in 0..=na {
            let alpha = lo + (hi - lo) * i as f64 / na as f64;
            let (st, ct) = (0.5 * alpha).sin_cos();
            let (l1, l2) = (FRAC_1_SQRT_2 / ct, FRAC_1_SQRT_2 / st);
            for j in 0..np {
                let phi = 2.0 * PI * j as f64 / np as f64;
                let (sp, cp) = phi.sin_cos();
                let k = FRAC_1_SQRT_2;
                let y = [
                    k * (l1 * cp + l2 * sp),
                    k * (l1 * sp - l2 * cp),
                    k * (l1 * cp - l2 * sp),
                    k * (l1 * sp + l2 * cp),
                ];
                best = best.min(dist_sq(b, &y));
            }
        }
        best
    }

    #[test]
    fn identity_is_its_own_projection() {
        let p = project(
            &[1.0, 0.0, 0.0, 1.0],
            f64::NAN,
            MIN_YARN_ANGLE,
            PI - MIN_YARN_ANGLE,
        );
        assert!(p.distance_sq < 1e-24, "{}", p.distance_sq);
        assert!((p.alpha - PI / 2.0).abs() < 1e-7);
    }

    #[test]
    fn chebyshev_jacobians_are_fixed_points() {
        for &(alpha, phi) in &[(0.7, 0.3), (2.1, -1.2), (1.2, 2.9), (0.3, 0.0)] {
            let y = {
                let b0 = [1.0, 0.0, 0.0, 1.0];
                let _ = b0;
                let (st, ct) = (0.5f64 * alpha).sin_cos();
                let (l1, l2) = (FRAC_1_SQRT_2 / ct, FRAC_1_SQRT_2 / st);
                let (sp, cp) = f64::sin_cos(phi);
                let k = FRAC_1_SQRT_2;
                [
                    k * (l1 * cp + l2 * sp),
                    k * (l1 * sp - l2 * cp),
                    k * (l1 * cp - l2 * sp),
                    k * (l1 * sp + l2 * cp),
                ]
            };
            assert!(in_target_set(&y));
            let p = project(&y, f64::NAN, MIN_YARN_ANGLE, PI - MIN_YARN_ANGLE);
            assert!(p.distance_sq < 1e-20, "alpha {alpha}: {}", p.distance_sq);
            assert!((p.alpha - alpha).abs() < 1e-7);
        }
    }

    #[test]
    fn projection_matches_brute_force_and_its_own_distance() {
        let cases: [Mat2; 6] = [
            [1.3, 0.2, -0.4, 0.8],
            [0.2, 0.1, 0.05, 0.3],
            [3.0, 1.0, 2.0, 4.0],
            [1.0, 2.0, 3.0, -1.0], // flipped
            [0.0, 0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0, 10.0],
        ];
        for b in &cases {
            let (lo, hi) = (0.05, PI - 0.05);
            let p = project(b, f64::NAN, lo, hi);
            assert!(in_target_set(&p.target), "{b:?}");
            let direct = dist_sq(b, &p.target);
            assert!(
                (direct - p.distance_sq).abs() < 1e-10 * (1.0 + direct),
                "{b:?}"
            );
            let brute = brute_force_min(b, lo, hi);
            assert!(
                p.distance_sq <= brute + 1e-9 * (1.0 + brute),
                "{b:?}: {} > {brute}",
                p.distance_sq
            );
            assert!(
                p.distance_sq >= brute - 2e-3 * (1.0 + brute),
                "{b:?}: brute force beat by too much"
            );
        }
    }

    #[test]
    fn shear_limit_is_respected_and_never_worse_than_warm_start() {
        let b = [2.0, 1.5, 0.1, 0.4];
        let (lo, hi) = (PI / 4.0, 3.0 * PI / 4.0);
        for &warm in &[0.8, 1.0, 1.5, 2.3, f64::NAN] {
            let p = project(&b, warm, lo, hi);
            assert!(p.alpha >= lo && p.alpha <= hi);
            if warm.is_finite() {
                let k = Coeffs::new(&b);
                assert!(k.value(p.alpha) <= k.value(warm.clamp(lo, hi)) + 1e-15);
            }
        }
    }
}

#[cfg(test)]
mod speed {
    use super::*;
    #[test]
    #[ignore]
    fn projection_speed() {
        let mut seed = 1u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let bs: Vec<Mat2> = (0..200_000)
            .map(|_| {
                [
                    0.8 + 0.4 * rnd(),
                    0.3 * rnd() - 0.15,
                    0.3 * rnd() - 0.15,
                    0.8 + 0.4 * rnd(),
                ]
            })
            .collect();
        let warm: Vec<f64> = bs
            .iter()
            .map(|b| project(b, f64::NAN, MIN_YARN_ANGLE, PI - MIN_YARN_ANGLE).alpha + 1e-3)
            .collect();
        EVALS.with(|e| e.set(0));
        let t = std::time::Instant::now();
        let mut acc = 0.0;
        for (b, w) in bs.iter().zip(&warm) {
            acc += project(b, *w, MIN_YARN_ANGLE, PI - MIN_YARN_ANGLE).distance_sq;
        }
        eprintln!("{} evals", EVALS.with(|e| e.get()) as f64 / bs.len() as f64);
        eprintln!(
            "{:.1} ns per projection ({acc})",
            t.elapsed().as_secs_f64() * 1e9 / bs.len() as f64
        );
    }
}
#[cfg(test)]
mod basin_check {
    use super::*;

    /// The first-iteration projection (no warm start) against 200 Newton descents spread
    /// over (0, π): it must find the global minimum of F for random Jacobians, flipped and
    /// degenerate ones included.
    #[test]
    fn coarse_scan_finds_the_global_minimum() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (lo, hi) = (MIN_YARN_ANGLE, PI - MIN_YARN_ANGLE);
        let mut worse = 0;
        for _ in 0..5000 {
            let s = 3.0 * rnd();
            let b = [
                s * (rnd() - 0.3),
                s * (rnd() - 0.5),
                s * (rnd() - 0.5),
                s * (rnd() - 0.3),
            ];
            let k = Coeffs::new(&b);
            let fast = k.eval(&global_minimum(&k, &ScanGrid::new(lo, hi))).0;
            let dense = (1..200)
                .map(|i| minimise(&k, Angle::new(PI * i as f64 / 200.0), lo, hi))
                .map(|a| k.eval(&a).0)
                .fold(f64::INFINITY, f64::min);
            if fast > dense + 1e-12 * (1.0 + dense.abs()) {
                worse += 1;
            }
        }
        assert_eq!(worse, 0);
    }
}
