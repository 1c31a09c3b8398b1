//! Deterministic generators of the test-mesh catalogue.
//!
//! Every generator returns a disk-topology [`Mesh`] whose triangles are counter-clockwise
//! seen from the side the normal points to ("outward" for the hemisphere, cylinder and
//! cone, "up" (+z) for the height fields), and, where one is known, a ground-truth uv
//! (`#V by 2`, same vertex order) that is a Chebyshev net of the mesh:
//!
//! | generator | ground truth | its Chebyshev error |
//! |---|---|---|
//! | [`plane`], [`sheared_square`] | the parameter domain | 0 (up to rounding) |
//! | [`cylinder_patch`], [`cone_patch`], [`wavy_plane`], [`ruffle`] | the exact development | 0 (up to rounding): the cells are planar |
//! | [`translational`] | the arc lengths (s, t) | O(h⁴ κ⁴): chords are shorter than arcs |
//! | [`saddle`], [`egg_crate`], [`hemisphere`] | none (doubly curved, not a known net) | — |
//!
//! Grid meshes ([`grid`]) number vertex (i, j), i along s, j along t, as `j * (nx + 1) + i`
//! (see [`grid_index`]); cell (i, j) is split by the diagonal from (i+1, j) to (i, j+1).
//! Randomness ([`noisy`], [`irregular`], [`shuffle_vertices`]) comes from [`SplitMix64`]
//! seeded by the caller, so every output is a pure function of the arguments.
//!
//! The generators panic on nonsensical parameters (zero cells, non-positive sizes): they
//! build test data, not user input.

use crate::mesh::Mesh;
use std::f64::consts::PI;

/// The SplitMix64 generator (Steele, Lea, Flood 2014): tiny, fast, and good enough for
/// test jitter. Fully determined by its seed.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [-1, 1).
    pub fn symmetric(&mut self) -> f64 {
        2.0 * self.next_f64() - 1.0
    }

    /// Uniform in 0..n (n > 0), by rejection (no modulo bias).
    pub fn below(&mut self, n: u64) -> u64 {
        assert!(n > 0);
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let x = self.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }
}

/// Index of grid vertex (i, j), `0 <= i <= nx`, `0 <= j <= ny`.
pub fn grid_index(nx: usize, i: usize, j: usize) -> u32 {
    (j * (nx + 1) + i) as u32
}

/// The parameters (s, t) ∈ [0, 1]² of the `(nx + 1) * (ny + 1)` grid vertices.
pub fn grid_params(nx: usize, ny: usize) -> Vec<[f64; 2]> {
    assert!(nx > 0 && ny > 0, "a grid needs at least one cell each way");
    let mut st = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            st.push([i as f64 / nx as f64, j as f64 / ny as f64]);
        }
    }
    st
}

/// The `2 * nx * ny` triangles of the grid, counter-clockwise in (s, t).
pub fn grid_triangles(nx: usize, ny: usize) -> Vec<[u32; 3]> {
    let mut t = Vec::with_capacity(2 * nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let (a, b) = (grid_index(nx, i, j), grid_index(nx, i + 1, j));
            let (c, d) = (grid_index(nx, i, j + 1), grid_index(nx, i + 1, j + 1));
            t.push([a, b, c]);
            t.push([b, d, c]);
        }
    }
    t
}

fn mesh_from(positions: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Mesh {
    Mesh::new(positions, triangles).expect("generated arrays are well formed")
}

/// The unit square [0, 1]² cut into `nx × ny` cells of two triangles each, mapped to 3-D by
/// `f(s, t)`. The normal is ∂f/∂s × ∂f/∂t. Vertex numbering: [`grid_index`].
pub fn grid(nx: usize, ny: usize, f: impl Fn(f64, f64) -> [f64; 3]) -> Mesh {
    let positions = grid_params(nx, ny).iter().map(|p| f(p[0], p[1])).collect();
    mesh_from(positions, grid_triangles(nx, ny))
}

/// The flat rectangle [0, width] × [0, height] in z = 0, `nx × ny` cells, normal +z;
/// ground truth uv = (x, y).
pub fn plane(nx: usize, ny: usize, width: f64, height: f64) -> (Mesh, Vec<[f64; 2]>) {
    assert!(width > 0.0 && height > 0.0);
    let mesh = grid(nx, ny, |s, t| [s * width, t * height, 0.0]);
    let uv = mesh.positions().iter().map(|p| [p[0], p[1]]).collect();
    (mesh, uv)
}

/// A planar parallelogram ("sheared square", paper Fig. 7) with unit-length sides
/// e1 = (1, 0, 0) and e2 = (cos α, sin α, 0), α = `angle_deg` the yarn angle (so the shear
/// angle is 90° − α), `n × n` cells aligned with the sides. Ground truth uv = (s, t): the
/// Chebyshev net whose yarns run along the sides, with error 0. Vertex (i, j) sits at
/// s e1 + t e2; the corner triangle `[0, 1, n + 1]` has one side along each yarn.
pub fn sheared_square(n: usize, angle_deg: f64) -> (Mesh, Vec<[f64; 2]>) {
    assert!(angle_deg > 0.0 && angle_deg < 180.0);
    let a = angle_deg.to_radians();
    let (c, s) = (a.cos(), a.sin());
    let mesh = grid(n, n, |u, v| [u + v * c, v * s, 0.0]);
    (mesh, grid_params(n, n))
}

/// The hyperbolic paraboloid ("pringle") z = k (x² − y²) / 2 over the square
/// [−size/2, size/2]², `n × n` cells, normal up. Gaussian curvature −k² at the centre.
pub fn saddle(n: usize, size: f64, k: f64) -> Mesh {
    grid(n, n, |s, t| {
        let (x, y) = ((s - 0.5) * size, (t - 0.5) * size);
        [x, y, 0.5 * k * (x * x - y * y)]
    })
}

/// A doubly curved bumpy sheet z = A sin(2π w x) sin(2π w y) over the unit square
/// (`amplitude` A, `waves` w), `n × n` cells, normal up. Neither developable nor a known net.
pub fn egg_crate(n: usize, amplitude: f64, waves: f64) -> Mesh {
    grid(n, n, |x, y| {
        [
            x,
            y,
            amplitude * (2.0 * PI * waves * x).sin() * (2.0 * PI * waves * y).sin(),
        ]
    })
}

/// A corrugated sheet z = A sin(2π w x) over the unit square (`amplitude` A, `waves` w),
/// `nx × ny` cells, normal up. It is developable (ruled along y) and, since every cell lies
/// between two rulings, the mesh is exactly developable: the ground truth uv unrolls it
/// (u = chord length along x from x = 0, v = y), error 0.
pub fn wavy_plane(nx: usize, ny: usize, amplitude: f64, waves: f64) -> (Mesh, Vec<[f64; 2]>) {
    let z = |x: f64| amplitude * (2.0 * PI * waves * x).sin();
    let mesh = grid(nx, ny, |x, y| [x, y, z(x)]);
    let mut u = vec![0.0; nx + 1];
    for i in 1..=nx {
        let (x0, x1) = ((i - 1) as f64 / nx as f64, i as f64 / nx as f64);
        u[i] = u[i - 1] + (x1 - x0).hypot(z(x1) - z(x0));
    }
    let uv = (0..(nx + 1) * (ny + 1))
        .map(|v| [u[v % (nx + 1)], mesh.positions()[v][1]])
        .collect();
    (mesh, uv)
}

/// A patch of the cylinder of radius `radius` around the y axis: angle φ ∈
/// [−sweep/2, sweep/2] (radians, measured from +z) times y ∈ [0, height], `nx × ny` cells,
/// normal outward (away from the axis). Exactly developable (cells are planar); ground
/// truth uv = (chord length along φ from the φ = −sweep/2 edge, y), error 0.
pub fn cylinder_patch(
    nx: usize,
    ny: usize,
    radius: f64,
    sweep: f64,
    height: f64,
) -> (Mesh, Vec<[f64; 2]>) {
    assert!(radius > 0.0 && sweep > 0.0 && sweep < 2.0 * PI && height > 0.0);
    let phi = |s: f64| (s - 0.5) * sweep;
    let mesh = grid(nx, ny, |s, t| {
        let p = phi(s);
        [radius * p.sin(), t * height, radius * p.cos()]
    });
    let chord = 2.0 * radius * (0.5 * sweep / nx as f64).sin();
    let uv = (0..(nx + 1) * (ny + 1))
        .map(|v| [(v % (nx + 1)) as f64 * chord, mesh.positions()[v][1]])
        .collect();
    (mesh, uv)
}

/// A patch of the cone with apex at the origin opening along +z, half opening angle
/// `half_angle` (radians): points r (sin β cos φ, sin β sin φ, cos β) with φ ∈ [0, sweep],
/// r ∈ [r0, r1] (distance from the apex along the ruling), `nx × ny` cells (i along φ),
/// normal outward (away from the axis). Every cell lies in the plane of two rulings, so the
/// mesh is exactly developable; ground truth uv = r (cos ψ_i, sin ψ_i) with ψ_i the
/// unrolled angle of ruling i (the accumulated 3-D angles between consecutive rulings),
/// taken clockwise (ψ_i ≤ 0) so that the development keeps the orientation. Error 0.
pub fn cone_patch(
    nx: usize,
    ny: usize,
    half_angle: f64,
    r0: f64,
    r1: f64,
    sweep: f64,
) -> (Mesh, Vec<[f64; 2]>) {
    assert!(half_angle > 0.0 && half_angle < 0.5 * PI && 0.0 < r0 && r0 < r1 && sweep > 0.0);
    assert!(sweep < 2.0 * PI);
    let (sb, cb) = half_angle.sin_cos();
    let ruling = |s: f64| {
        let p = s * sweep;
        [sb * p.cos(), sb * p.sin(), cb]
    };
    let rulings: Vec<[f64; 3]> = (0..=nx).map(|i| ruling(i as f64 / nx as f64)).collect();
    cone_over(&rulings, ny, r0, r1)
}

/// The cone over unit `rulings` (`nx + 1` directions from the apex at the origin, in
/// order), cut to distances [r0, r1] from the apex with `ny` cells along the rulings: grid
/// vertex (i, j) (see [`grid_index`]) at r_j `rulings[i]`, r_j = r0 + (j / ny)(r1 − r0).
/// Every cell lies in the plane of two rulings, so the mesh is exactly developable; its
/// development r (cos ψ_i, sin ψ_i), ψ_i the 3-D angles between consecutive rulings
/// accumulated clockwise (ψ_i ≤ 0), keeps the orientation (d/dφ × d/dr is the normal of
/// the mesh, and in the plane (ψ, r) must map to a counter-clockwise pair). Error 0.
fn cone_over(rulings: &[[f64; 3]], ny: usize, r0: f64, r1: f64) -> (Mesh, Vec<[f64; 2]>) {
    let nx = rulings.len() - 1;
    let mut positions = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        let r = r0 + (j as f64 / ny as f64) * (r1 - r0);
        positions.extend(rulings.iter().map(|d| [r * d[0], r * d[1], r * d[2]]));
    }
    let mesh = mesh_from(positions, grid_triangles(nx, ny));
    let mut psi = vec![0.0; nx + 1];
    for i in 1..=nx {
        let (a, b) = (rulings[i - 1], rulings[i]);
        let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        psi[i] = psi[i - 1] - norm3(cross3(a, b)).atan2(dot);
    }
    let uv = (0..(nx + 1) * (ny + 1))
        .map(|v| {
            let (i, j) = (v % (nx + 1), v / (nx + 1));
            let r = r0 + (j as f64 / ny as f64) * (r1 - r0);
            [r * psi[i].cos(), r * psi[i].sin()]
        })
        .collect();
    (mesh, uv)
}

/// The number of waves of a [`ruffle`] with cone angle above 2π.
pub const RUFFLE_WAVES: usize = 6;

/// A ruffle (a frill, a circle-skirt hem): the developable cone annulus of total cone angle
/// `cone_angle` Θ, cut open along one ruling. Vertex (i, j) (see [`grid_index`], `ns`
/// cells along the hem, `nr` along the rulings) is r_j γ(s_i) with r_j = r1 + (j / nr)(r2 −
/// r1) the distance from the apex and s_i = i Θ / ns the arc length along γ, a unit-speed
/// closed curve of length Θ on the unit sphere:
///
/// - Θ ≤ 2π: the circle of latitude of radius sin β = Θ / 2π (a cone of half opening angle
///   β around +z; Θ = 2π is the flat annulus);
/// - Θ > 2π: the wavy curve around the equator whose latitude is A sin(k φ) at longitude
///   φ, k = [`RUFFLE_WAVES`], with A solved (bisection on the spectrally accurate trapezoid
///   length) so that its length is Θ, and reparametrised by arc length (Gauss–Legendre
///   cumulative length, Newton per vertex): the flounces of a hem with more fabric than
///   the circle it hangs from.
///
/// The two ends s = 0 and s = Θ are separate vertices at the same points (the cut), so the
/// mesh is a disk; the normal is ∂/∂s × ∂/∂r. Every cell lies in the plane of two
/// rulings, so the mesh is exactly developable: the returned ground truth is its
/// isometric development, the planar annular sector r (cos ψ_i, sin ψ_i), ψ_i the
/// accumulated 3-D angles between consecutive rulings (clockwise, ψ_i ≤ 0; in all a little
/// under Θ, as chords are shorter than arcs), Chebyshev error 0 up to rounding. For Θ > 2π
/// that sector overlaps itself (the hem wraps more than once round the plane), for Θ < 2π
/// it does not: the two test cases of an injective flattening.
pub fn ruffle(cone_angle: f64, ns: usize, nr: usize, r1: f64, r2: f64) -> (Mesh, Vec<[f64; 2]>) {
    assert!(cone_angle > 0.0 && cone_angle.is_finite() && ns >= 3 && nr > 0);
    assert!(0.0 < r1 && r1 < r2);
    let theta = cone_angle;
    let mut rulings: Vec<[f64; 3]> = if theta <= 2.0 * PI {
        let sb = theta / (2.0 * PI);
        let cb = (1.0 - sb * sb).max(0.0).sqrt();
        (0..=ns)
            .map(|i| {
                let p = (i as f64 / ns as f64) * 2.0 * PI;
                [sb * p.cos(), sb * p.sin(), cb]
            })
            .collect()
    } else {
        let curve = WavyLatitude::with_length(theta, RUFFLE_WAVES as f64);
        curve.unit_speed_points(ns)
    };
    // The cut: both ends at exactly the same point.
    rulings[ns] = rulings[0];
    cone_over(&rulings, nr, r1, r2)
}

/// The curve φ ↦ (cos λ cos φ, cos λ sin φ, sin λ), λ = A sin(k φ), φ ∈ [0, 2π], on the unit
/// sphere (see [`ruffle`]).
struct WavyLatitude {
    amplitude: f64,
    waves: f64,
}

impl WavyLatitude {
    fn point(&self, phi: f64) -> [f64; 3] {
        let lat = self.amplitude * (self.waves * phi).sin();
        let (sl, cl) = lat.sin_cos();
        [cl * phi.cos(), cl * phi.sin(), sl]
    }

    fn speed(&self, phi: f64) -> f64 {
        let lat = self.amplitude * (self.waves * phi).sin();
        let dlat = self.amplitude * self.waves * (self.waves * phi).cos();
        lat.cos().hypot(dlat)
    }

    /// The length by the trapezoid rule, spectrally accurate for a smooth periodic speed.
    fn length(&self) -> f64 {
        let n = 4096;
        let h = 2.0 * PI / n as f64;
        (0..n).map(|m| self.speed(m as f64 * h)).sum::<f64>() * h
    }

    /// The curve of length `length` (> 2π): the amplitude by bisection (the length grows
    /// with it, from 2π at A = 0).
    fn with_length(length: f64, waves: f64) -> WavyLatitude {
        let (mut lo, mut hi) = (0.0, 0.5 * PI);
        assert!(
            WavyLatitude {
                amplitude: hi,
                waves
            }
            .length()
                > length,
            "cone angle {length} is too large for {waves} waves"
        );
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (WavyLatitude {
                amplitude: mid,
                waves,
            })
            .length()
                < length
            {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-16 * hi {
                break;
            }
        }
        WavyLatitude {
            amplitude: 0.5 * (lo + hi),
            waves,
        }
    }

    /// The length from a to b by 5-point Gauss–Legendre.
    fn arc(&self, a: f64, b: f64) -> f64 {
        const X: [f64; 5] = [
            0.0,
            0.538_469_310_105_683_1,
            -0.538_469_310_105_683_1,
            0.906_179_845_938_664,
            -0.906_179_845_938_664,
        ];
        const W: [f64; 5] = [
            128.0 / 225.0,
            0.478_628_670_499_366_5,
            0.478_628_670_499_366_5,
            0.236_926_885_056_189_1,
            0.236_926_885_056_189_1,
        ];
        let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
        h * X
            .iter()
            .zip(W)
            .map(|(x, w)| w * self.speed(c + h * x))
            .sum::<f64>()
    }

    /// `n + 1` points at equal arc length steps, from φ = 0 to φ = 2π.
    fn unit_speed_points(&self, n: usize) -> Vec<[f64; 3]> {
        let fine = 64 * n;
        let h = 2.0 * PI / fine as f64;
        let mut cumulative = vec![0.0; fine + 1];
        for m in 0..fine {
            cumulative[m + 1] = cumulative[m] + self.arc(m as f64 * h, (m + 1) as f64 * h);
        }
        let total = cumulative[fine];
        let mut m = 0;
        (0..=n)
            .map(|i| {
                let s = total * i as f64 / n as f64;
                while m + 1 < fine && cumulative[m + 1] <= s {
                    m += 1;
                }
                let start = m as f64 * h;
                let mut phi = start + (s - cumulative[m]) / self.speed(start);
                for _ in 0..4 {
                    phi -= (cumulative[m] + self.arc(start, phi) - s) / self.speed(phi);
                }
                self.point(phi)
            })
            .collect()
    }
}

/// The upper hemisphere of radius `radius` centred at the origin, as a disk open at the
/// equator: a pole vertex (index 0) and `rings` latitude rings of `4 * rings` vertices at
/// polar angles k π / (2 rings), k = 1..=rings (ring k, longitude j has index
/// 1 + (k − 1) · 4 rings + j); a triangle fan around the pole, two triangles per cell
/// elsewhere: `4 rings (2 rings − 1)` faces, `1 + 4 rings²` vertices. Normals point
/// outward. The cells near the pole are thin (width ∝ sin of the polar angle).
pub fn hemisphere(rings: usize, radius: f64) -> Mesh {
    assert!(rings > 0 && radius > 0.0);
    let seg = 4 * rings;
    let mut p = vec![[0.0, 0.0, radius]];
    for k in 1..=rings {
        let th = k as f64 * 0.5 * PI / rings as f64;
        for j in 0..seg {
            let ph = j as f64 * 2.0 * PI / seg as f64;
            p.push([
                radius * th.sin() * ph.cos(),
                radius * th.sin() * ph.sin(),
                radius * th.cos(),
            ]);
        }
    }
    let idx = |k: usize, j: usize| (1 + (k - 1) * seg + j % seg) as u32;
    let mut t = Vec::new();
    for j in 0..seg {
        t.push([0, idx(1, j), idx(1, j + 1)]);
    }
    for k in 1..rings {
        for j in 0..seg {
            let (a, b, c, d) = (idx(k, j), idx(k + 1, j), idx(k + 1, j + 1), idx(k, j + 1));
            t.push([a, b, c]);
            t.push([a, c, d]);
        }
    }
    mesh_from(p, t)
}

/// The translational surface f(s, t) = a(s) + b(t) − a(0) − b(0) over [0, 1]², `n × n`
/// cells. When a and b are unit-speed curves ([`arc`]), (s, t) are arc lengths and the
/// surface is an exact Chebyshev net (the s- and t-lines are translates of a and b);
/// the returned ground truth uv is (s, t). Its discrete Chebyshev error is not 0 but
/// O(h⁴ κ⁴) per face (mesh edges are chords, shorter than the arcs by h³κ²/24).
pub fn translational(
    n: usize,
    a: impl Fn(f64) -> [f64; 3],
    b: impl Fn(f64) -> [f64; 3],
) -> (Mesh, Vec<[f64; 2]>) {
    let (a0, b0) = (a(0.0), b(0.0));
    let mesh = grid(n, n, |s, t| {
        let (p, q) = (a(s), b(t));
        [
            p[0] + q[0] - a0[0] - b0[0],
            p[1] + q[1] - a0[1] - b0[1],
            p[2] + q[2] - a0[2] - b0[2],
        ]
    });
    (mesh, grid_params(n, n))
}

/// A unit-speed circular arc through the origin with unit tangent `tangent` there, bending
/// towards the unit vector `normal` (perpendicular to `tangent`) with radius `radius`
/// (negative bends away from `normal`; infinite gives the straight line):
/// c(s) = R sin(s/R) T + R (1 − cos(s/R)) N.
pub fn arc(radius: f64, tangent: [f64; 3], normal: [f64; 3]) -> impl Fn(f64) -> [f64; 3] {
    move |s| {
        let (x, y) = if radius.is_infinite() {
            (s, 0.0)
        } else {
            (
                radius * (s / radius).sin(),
                radius * (1.0 - (s / radius).cos()),
            )
        };
        [
            x * tangent[0] + y * normal[0],
            x * tangent[1] + y * normal[1],
            x * tangent[2] + y * normal[2],
        ]
    }
}

/// The doubly curved translational net of two circular arcs in orthogonal planes: a(s)
/// in the xz plane (tangent +x) and b(t) in the yz plane (tangent +y), with radii `ra`
/// and `rb`, both bending towards −z for positive radii (a dome; opposite signs give a
/// saddle). Normal up. See [`translational`].
pub fn translational_arcs(n: usize, ra: f64, rb: f64) -> (Mesh, Vec<[f64; 2]>) {
    translational(
        n,
        arc(ra, [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        arc(rb, [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]),
    )
}

/// An irregular grid: the `nx × ny` grid of [`grid`] with every interior vertex moved in the
/// parameter domain by up to `jitter` cell sizes in s and in t (uniform, `jitter` ≤ 0.5),
/// then mapped by `f`. A move that would leave an incident triangle with less than a
/// quarter of its nominal parameter area is redrawn (up to 16 times, else the vertex
/// stays), so triangle sizes vary but none degenerates. Returns the mesh and the jittered
/// parameters (s, t) per vertex (the ground truth uv when `f` is a Chebyshev net in (s, t)).
pub fn irregular(
    nx: usize,
    ny: usize,
    jitter: f64,
    seed: u64,
    f: impl Fn(f64, f64) -> [f64; 3],
) -> (Mesh, Vec<[f64; 2]>) {
    assert!((0.0..=0.5).contains(&jitter));
    let mut st = grid_params(nx, ny);
    let tris = grid_triangles(nx, ny);
    let mut incident = vec![Vec::new(); st.len()];
    for (t, tri) in tris.iter().enumerate() {
        for &v in tri {
            incident[v as usize].push(t);
        }
    }
    let (hx, hy) = (1.0 / nx as f64, 1.0 / ny as f64);
    let min_area = 0.25 * 0.5 * hx * hy;
    let mut rng = SplitMix64::new(seed);
    for j in 1..ny {
        for i in 1..nx {
            let v = grid_index(nx, i, j) as usize;
            let home = st[v];
            for _ in 0..16 {
                st[v] = [
                    home[0] + jitter * hx * rng.symmetric(),
                    home[1] + jitter * hy * rng.symmetric(),
                ];
                if incident[v]
                    .iter()
                    .all(|&t| signed_area2(&st, &tris[t]) >= min_area)
                {
                    break;
                }
                st[v] = home;
            }
        }
    }
    let positions = st.iter().map(|p| f(p[0], p[1])).collect();
    (mesh_from(positions, tris), st)
}

fn signed_area2(p: &[[f64; 2]], t: &[u32; 3]) -> f64 {
    let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm3(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Area-weighted unit vertex normals (zero for unreferenced vertices).
pub fn vertex_normals(mesh: &Mesh) -> Vec<[f64; 3]> {
    let p = mesh.positions();
    let mut n = vec![[0.0; 3]; p.len()];
    for t in mesh.triangles() {
        let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
        let w = cross3(sub3(b, a), sub3(c, a));
        for &v in t {
            for k in 0..3 {
                n[v as usize][k] += w[k];
            }
        }
    }
    for m in &mut n {
        let l = norm3(*m);
        if l > 0.0 {
            *m = [m[0] / l, m[1] / l, m[2] / l];
        }
    }
    n
}

/// `mesh` with every vertex moved along its (area-weighted) normal by a uniform random
/// amount in [−amplitude, amplitude); same triangles.
pub fn noisy(mesh: &Mesh, amplitude: f64, seed: u64) -> Mesh {
    let normals = vertex_normals(mesh);
    let mut rng = SplitMix64::new(seed);
    let positions = mesh
        .positions()
        .iter()
        .zip(&normals)
        .map(|(p, n)| {
            let d = amplitude * rng.symmetric();
            [p[0] + d * n[0], p[1] + d * n[1], p[2] + d * n[2]]
        })
        .collect();
    mesh_from(positions, mesh.triangles().to_vec())
}

/// `mesh` with its vertices renumbered by a random permutation (Fisher–Yates); returns the
/// new mesh and `old_to_new` (vertex `v` of `mesh` is vertex `old_to_new[v]` of the result).
/// The triangles keep their order and corner order.
pub fn shuffle_vertices(mesh: &Mesh, seed: u64) -> (Mesh, Vec<u32>) {
    let n = mesh.vertex_count();
    let mut old_to_new: Vec<u32> = (0..n as u32).collect();
    let mut rng = SplitMix64::new(seed);
    for i in (1..n).rev() {
        let j = rng.below(i as u64 + 1) as usize;
        old_to_new.swap(i, j);
    }
    let mut positions = vec![[0.0; 3]; n];
    for (v, p) in mesh.positions().iter().enumerate() {
        positions[old_to_new[v] as usize] = *p;
    }
    let triangles = mesh
        .triangles()
        .iter()
        .map(|t| t.map(|v| old_to_new[v as usize]))
        .collect();
    (mesh_from(positions, triangles), old_to_new)
}

/// `mesh` moved rigidly: rotated by `angle` radians about the unit direction of `axis`
/// through the origin (Rodrigues), then translated by `translation`.
pub fn rigid_motion(mesh: &Mesh, axis: [f64; 3], angle: f64, translation: [f64; 3]) -> Mesh {
    let l = norm3(axis);
    assert!(l > 0.0, "the rotation axis must not be zero");
    let k = [axis[0] / l, axis[1] / l, axis[2] / l];
    let (s, c) = angle.sin_cos();
    let positions = mesh
        .positions()
        .iter()
        .map(|&p| {
            let kxp = cross3(k, p);
            let kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
            let mut q = [0.0; 3];
            for i in 0..3 {
                q[i] = p[i] * c + kxp[i] * s + k[i] * kp * (1.0 - c) + translation[i];
            }
            q
        })
        .collect();
    mesh_from(positions, mesh.triangles().to_vec())
}

/// Ring `k`'s first vertex index in [`irregular_hemisphere`]'s disk: the centre is vertex 0,
/// ring `k ≥ 1` holds the `6k` vertices `1 + 3k(k − 1) ..`.
fn ring_start(k: usize) -> usize {
    if k == 0 {
        0
    } else {
        1 + 3 * k * (k - 1)
    }
}

/// The triangles of the ring disk with `rings` rings: a fan of 6 around the centre, then
/// between rings k − 1 and k a zipper that walks both rings counter-clockwise by angle,
/// always advancing the ring whose next vertex comes first (12k − 6 triangles), so every
/// triangle spans one ring edge and one radial step; 6 · rings² in all, counter-clockwise.
fn ring_disk_triangles(rings: usize) -> Vec<[u32; 3]> {
    let mut t = Vec::with_capacity(6 * rings * rings);
    for k in 1..=rings {
        let (inner_n, outer_n) = (if k == 1 { 1 } else { 6 * (k - 1) }, 6 * k);
        let inner = |i: usize| (ring_start(k - 1) + i % inner_n) as u32;
        let outer = |j: usize| (ring_start(k) + j % outer_n) as u32;
        // The centre (a "ring" of one vertex) never advances: its fan is the outer ring alone.
        let (mut i, mut j) = (usize::from(k == 1), 0);
        while i < inner_n || j < outer_n {
            // Compare the angles (i + 1) / inner_n and (j + 1) / outer_n exactly, in integers.
            let advance_outer =
                i == inner_n || (j < outer_n && (j + 1) * inner_n <= (i + 1) * outer_n);
            if advance_outer {
                t.push([inner(i), outer(j), outer(j + 1)]);
                j += 1;
            } else {
                t.push([inner(i), outer(j), inner(i + 1)]);
                i += 1;
            }
        }
    }
    t
}

/// The Lambert azimuthal equal-area map of the unit disk onto the upper unit hemisphere:
/// radius r → polar angle θ = 2 asin(r / √2), azimuth kept; the unit circle goes to the
/// equator (z = 0 exactly, radius clamped to 1 against rounding).
fn lambert([x, y]: [f64; 2]) -> [f64; 3] {
    let r = x.hypot(y).min(1.0);
    if r == 0.0 {
        return [0.0, 0.0, 1.0];
    }
    let theta = 2.0 * (r / std::f64::consts::SQRT_2).asin();
    let (s, c) = if r == 1.0 {
        (1.0, 0.0)
    } else {
        theta.sin_cos()
    };
    [s * x / r, s * y / r, c]
}

/// The smallest corner angle of a 3-D triangle, in degrees.
fn min_angle3(p: [[f64; 3]; 3]) -> f64 {
    (0..3)
        .map(|c| {
            let (u, v) = (sub3(p[(c + 1) % 3], p[c]), sub3(p[(c + 2) % 3], p[c]));
            let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
            norm3(cross3(u, v)).atan2(dot).to_degrees()
        })
        .fold(f64::INFINITY, f64::min)
}

/// [`irregular_hemisphere`]'s jitter, in units of the local ring spacing.
const JITTER: f64 = 0.3;
/// The smallest corner angle (degrees, in 3D) a jitter move may leave.
const MIN_ANGLE: f64 = 15.0;

/// The upper unit hemisphere (z ≥ 0, open at the equator, a disk) with well-shaped
/// triangles of varying size and a shuffled vertex order: a benchmark mesh of about
/// `target_faces` faces, unlike [`hemisphere`], whose pole fan of slivers and
/// latitude-ordered vertices flatter or handicap a solver in ways real meshes do not.
///
/// Construction, a pure function of the arguments:
/// 1. a disk of R = round(√(target/6)) concentric rings in the unit disk (ring k has 6k
///    vertices, zipper-triangulated to ring k − 1: 6R² faces, 1 + 3R(R + 1) vertices); the
///    ring radii are chosen so that the rings end up at equally spaced polar angles
///    θ_k = (π/2) k / R on the sphere, which keeps the triangles near the equator from being
///    stretched 2:1 as equally spaced disk radii would be under the equal-area map;
/// 2. every interior vertex moved in the disk by up to 0.3 of the local ring spacing in each
///    direction, every boundary vertex along the boundary only by up to 0.3 of its ring
///    spacing; a move that would leave an incident triangle with less than a quarter of its
///    unjittered area, or with a corner under 15° on the sphere, is redrawn (up to 16
///    times, else the vertex stays), as in [`irregular`];
/// 3. the disk mapped to the hemisphere by the Lambert azimuthal equal-area map (radius
///    r ∈ [0, 1] → polar angle θ = 2 asin(r / √2), azimuth kept): boundary vertices land
///    exactly on the equator, normals point outward;
/// 4. the vertices renumbered by [`shuffle_vertices`], as meshes from CAD exports are not in
///    any solver-friendly order.
pub fn irregular_hemisphere(target_faces: usize, seed: u64) -> Mesh {
    let rings = ((target_faces as f64 / 6.0).sqrt().round() as usize).max(1);
    let tris = ring_disk_triangles(rings);
    let n = ring_start(rings + 1);
    // Disk radius of ring k: the Lambert preimage of the polar angle (π/2) k / R.
    let radius = |k: f64| std::f64::consts::SQRT_2 * (0.25 * PI * k / rings as f64).sin();
    let mut disk = Vec::with_capacity(n);
    disk.push([0.0, 0.0]);
    for k in 1..=rings {
        for j in 0..6 * k {
            let phi = 2.0 * PI * j as f64 / (6 * k) as f64;
            let r = radius(k as f64);
            disk.push([r * phi.cos(), r * phi.sin()]);
        }
    }
    let mut incident = vec![Vec::new(); n];
    for (t, tri) in tris.iter().enumerate() {
        for &v in tri {
            incident[v as usize].push(t);
        }
    }
    let min_area: Vec<f64> = tris.iter().map(|t| 0.25 * signed_area2(&disk, t)).collect();
    // A move is kept when every incident triangle keeps a quarter of its area in the disk
    // and, on the sphere, corners of at least MIN_ANGLE (the unjittered rings have 30°):
    // the area rule alone lets needles through, and the map's anisotropy (up to 1.5:1)
    // changes angles, so they are checked where they matter, in 3D.
    let acceptable = |disk: &[[f64; 2]], t: usize| {
        signed_area2(disk, &tris[t]) >= min_area[t]
            && min_angle3(tris[t].map(|v| lambert(disk[v as usize]))) >= MIN_ANGLE
    };
    let mut rng = SplitMix64::new(seed);
    for k in 0..=rings {
        let count = if k == 0 { 1 } else { 6 * k };
        // Radial spacing at ring k (to the next ring out; to the previous one at the
        // boundary) and the angular spacing of the ring.
        let dr = if k < rings {
            radius(k as f64 + 1.0) - radius(k as f64)
        } else {
            radius(k as f64) - radius(k as f64 - 1.0)
        };
        let dphi = 2.0 * PI / (6 * k.max(1)) as f64;
        for j in 0..count {
            let v = ring_start(k) + j;
            let home = disk[v];
            for _ in 0..16 {
                disk[v] = if k == rings {
                    let phi = home[1].atan2(home[0]) + JITTER * dphi * rng.symmetric();
                    [phi.cos(), phi.sin()]
                } else {
                    [
                        home[0] + JITTER * dr * rng.symmetric(),
                        home[1] + JITTER * dr * rng.symmetric(),
                    ]
                };
                if incident[v].iter().all(|&t| acceptable(&disk, t)) {
                    break;
                }
                disk[v] = home;
            }
        }
    }
    let positions = disk.iter().map(|&p| lambert(p)).collect();
    shuffle_vertices(&mesh_from(positions, tris), seed ^ 0x5EED_5A1F).0
}

/// A gently curved sheet with an irregular triangulation and a shuffled vertex order: the
/// saddle z = 0.2 (x² − y²) over [−1, 1]², from [`irregular`] with n = round(√(target/2))
/// cells each way (2n² faces, about `target_faces`) and jitter 0.2 (smallest corner about
/// 15°; [`irregular`]'s area rule alone lets 0.3 leave corners of 6–9°), vertices
/// renumbered by [`shuffle_vertices`]. Normal up;
/// a pure function of the arguments. The benchmark companion of [`irregular_hemisphere`]:
/// negative instead of positive curvature, a square boundary with corners.
pub fn irregular_sheet(target_faces: usize, seed: u64) -> Mesh {
    let n = ((target_faces as f64 / 2.0).sqrt().round() as usize).max(1);
    let (mesh, _) = irregular(n, n, 0.2, seed, |s, t| {
        let (x, y) = (2.0 * s - 1.0, 2.0 * t - 1.0);
        [x, y, 0.2 * (x * x - y * y)]
    });
    shuffle_vertices(&mesh, seed ^ 0x5EED_5A1F).0
}

/// A compass (fishnet) Chebyshev net of `(2n + 1)²` nodes on the surface `surface(x, y)`
/// (with its partial derivatives), triangulated from its own nodes: the generators are
/// the parameter lines y = 0 and x = 0 through `surface(0, 0)` (which must be geodesics,
/// e.g. lines of mirror symmetry), with nodes at chord `h`; every further node is the
/// point of the surface at chord h from its two predecessors, far from the third (the
/// rhombus rule, solved by Newton in (x, y) from the parallelogram guess). Every
/// triangle has a yarn edge along u and one along v of length h, so the ground truth
/// uv = h (i, j) is an exact Chebyshev net (error 0 up to rounding). Vertex (i, j),
/// −n ≤ i, j ≤ n, has index [`grid_index`]`(2n, i + n, j + n)`; normal ∂S/∂x × ∂S/∂y.
pub fn compass_net(
    n: usize,
    h: f64,
    surface: impl Fn(f64, f64) -> ([f64; 3], [f64; 3], [f64; 3]),
) -> (Mesh, Vec<[f64; 2]>) {
    let m = 2 * n + 1;
    let idx = |i: i64, j: i64| ((j + n as i64) as usize) * m + (i + n as i64) as usize;
    let mut xy = vec![[0.0f64; 2]; m * m];
    let s = |q: [f64; 2]| surface(q[0], q[1]);
    // Generators: Newton on |S(q) − S(prev)|² = h² along one parameter axis.
    for axis in 0..2 {
        for dir in [1.0, -1.0] {
            let mut prev = [0.0, 0.0];
            for k in 1..=n as i64 {
                let mut q = prev;
                q[axis] += dir * h;
                let a = s(prev).0;
                for _ in 0..50 {
                    let (p, dx, dy) = s(q);
                    let d = sub3(p, a);
                    let f = dot(d, d) - h * h;
                    let df = 2.0 * dot(d, if axis == 0 { dx } else { dy });
                    let step = f / df;
                    q[axis] -= step;
                    if step.abs() < 1e-16 * h {
                        break;
                    }
                }
                let (i, j) = if axis == 0 {
                    (dir as i64 * k, 0)
                } else {
                    (0, dir as i64 * k)
                };
                xy[idx(i, j)] = q;
                prev = q;
            }
        }
    }
    let n = n as i64;
    for (si, sj) in [(1i64, 1i64), (-1, 1), (-1, -1), (1, -1)] {
        for j in 1..=n {
            for i in 1..=n {
                let qa = xy[idx(si * (i - 1), sj * j)];
                let qb = xy[idx(si * i, sj * (j - 1))];
                let qc = xy[idx(si * (i - 1), sj * (j - 1))];
                let (a, b) = (s(qa).0, s(qb).0);
                let mut q = [qa[0] + qb[0] - qc[0], qa[1] + qb[1] - qc[1]];
                for _ in 0..50 {
                    let (p, dx, dy) = s(q);
                    let (da, db) = (sub3(p, a), sub3(p, b));
                    let f = [dot(da, da) - h * h, dot(db, db) - h * h];
                    let jac = [
                        [2.0 * dot(da, dx), 2.0 * dot(da, dy)],
                        [2.0 * dot(db, dx), 2.0 * dot(db, dy)],
                    ];
                    let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
                    let step = [
                        (jac[1][1] * f[0] - jac[0][1] * f[1]) / det,
                        (jac[0][0] * f[1] - jac[1][0] * f[0]) / det,
                    ];
                    q = [q[0] - step[0], q[1] - step[1]];
                    if step[0].abs() + step[1].abs() < 1e-16 * h {
                        break;
                    }
                }
                xy[idx(si * i, sj * j)] = q;
            }
        }
    }
    let positions = xy.iter().map(|&q| s(q).0).collect();
    let mesh = mesh_from(positions, grid_triangles(2 * n as usize, 2 * n as usize));
    let uv = (0..m * m)
        .map(|v| {
            let (i, j) = ((v % m) as i64 - n, (v / m) as i64 - n);
            [h * i as f64, h * j as f64]
        })
        .collect();
    (mesh, uv)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The saddle z = k (x² − y²) / 2 meshed by its exact compass net with the warp along the
/// x centre line (see [`compass_net`]).
pub fn compass_saddle(n: usize, h: f64, k: f64) -> (Mesh, Vec<[f64; 2]>) {
    compass_net(n, h, |x, y| {
        (
            [x, y, 0.5 * k * (x * x - y * y)],
            [1.0, 0.0, k * x],
            [0.0, 1.0, -k * y],
        )
    })
}

/// A fishnet on the sphere of radius `radius` around (0, 0, −radius) (so the north pole
/// is at the origin): the exact compass net whose generators are the great circles
/// through the pole in the xz and yz planes (see [`compass_net`]; the sphere is
/// parametrised by the central projection S(x, y) = R (x, y, 1) / |(x, y, 1)| − (0, 0, R)).
/// Normal outward.
pub fn sphere_fishnet(n: usize, h: f64, radius: f64) -> (Mesh, Vec<[f64; 2]>) {
    compass_net(n, h, |x, y| {
        let (a, b) = (x / radius, y / radius);
        let l = (1.0 + a * a + b * b).sqrt();
        let l3 = l * l * l;
        let p = [radius * a / l, radius * b / l, radius / l - radius];
        // d/da of (a, b, 1)/l = (1, 0, 0)/l − a (a, b, 1)/l³; times R · (1/R).
        let dx = [1.0 / l - a * a / l3, -a * b / l3, -a / l3];
        let dy = [-a * b / l3, 1.0 / l - b * b / l3, -b / l3];
        (p, dx, dy)
    })
}

/// A bodice front with a bust bulge: 0.3 × 0.4 (x across, y up the body), two Gaussian
/// bulges of height 0.04 and a gentle roll across, on an [`irregular`] `n × 4n/3` grid
/// (jitter 0.3) whose edges follow no yarn. Normal up. The natural grain is y.
pub fn bodice_front(n: usize, seed: u64) -> Mesh {
    irregular(n, (4 * n).div_ceil(3), 0.3, seed, |s, t| {
        let (x, y) = (0.3 * s, 0.4 * t);
        let bump = |cx: f64, cy: f64| (-((x - cx).powi(2) + (y - cy).powi(2)) / 0.004).exp();
        [
            x,
            y,
            0.04 * (bump(0.1, 0.25) + bump(0.2, 0.25)) + 0.1 * (x - 0.15).powi(2),
        ]
    })
    .0
}

/// A gently doubly curved panel, 0.5 × 0.5, shaped like a bicubic (B-spline-like) patch:
/// z = 0.05 σ(s) (1 − σ(t)) + 0.08 s t with σ the smoothstep, on an [`irregular`] `n × n`
/// grid (jitter 0.3). Normal up. The natural grain is y.
pub fn spline_panel(n: usize, seed: u64) -> Mesh {
    irregular(n, n, 0.3, seed, |s, t| {
        let smooth = |a: f64| a * a * (3.0 - 2.0 * a);
        [
            0.5 * s,
            0.5 * t,
            0.05 * smooth(s) * (1.0 - smooth(t)) + 0.08 * s * t,
        ]
    })
    .0
}

/// A sail lofted between two curves, as FreeCAD's Loft of two B-splines makes it (ruled):
/// the foot, a cubic B-spline (one Bézier span) across x ∈ [0, 0.5] at y = 0 with a
/// camber depth of 0.049 in z, deepest 0.44 of the chord aft, and the head, the same at
/// y = 0.5 with a depth of 0.021 above its chord, whose aft end is raised 0.03 (twist);
/// every point is
/// `foot(s) + t (head(s) − foot(s))`, on an [`irregular`] `n × n` grid (jitter 0.3). The
/// rulings s = 0 (the luff, along y) and s = 1 (the leech) are straight and keep x = 0 and
/// x = 0.5 exactly. The camber changes along the rulings, so the surface is doubly curved
/// (a non-developable ruled surface: Gaussian curvature < 0). Normal +z. The natural
/// grain is y, along the luff.
pub fn lofted_sail(n: usize, seed: u64) -> Mesh {
    let bezier = |c: [[f64; 3]; 4], s: f64| -> [f64; 3] {
        let r = 1.0 - s;
        let b = [r * r * r, 3.0 * r * r * s, 3.0 * r * s * s, s * s * s];
        std::array::from_fn(|k| (0..4).map(|i| b[i] * c[i][k]).sum())
    };
    let (w, h) = (0.5, 0.5);
    let foot = [
        [0.0, 0.0, 0.0],
        [w / 3.0, 0.0, 0.08],
        [2.0 * w / 3.0, 0.0, 0.05],
        [w, 0.0, 0.0],
    ];
    let head = [
        [0.0, h, 0.0],
        [w / 3.0, h, 0.04],
        [2.0 * w / 3.0, h, 0.045],
        [w, h, 0.03],
    ];
    irregular(n, n, 0.3, seed, |s, t| {
        let (a, b) = (bezier(foot, s), bezier(head, s));
        // y from t itself: the Bernstein weights sum to 1 only up to rounding, and the head
        // must lie exactly at y = h.
        [a[0] + t * (b[0] - a[0]), h * t, a[2] + t * (b[2] - a[2])]
    })
    .0
}

/// The panels of a tube around the y axis cut along rulings: a torso 0.6 high (y up),
/// radius 0.15 at bust and hips narrowing to 0.13 at the waist (y = 0.25), with two bust
/// bulges of height 0.03 on the front when `bust` (around φ = ±0.4 at y = 0.42, φ measured
/// from the centre front +z towards +x). Panel k spans φ ∈ [cuts[k], cuts[k + 1]], the last
/// one up to cuts[0] + 2π, as an `nx × ny` [`grid`] (i around the tube, j up it), normal
/// outward. So panel k's column i = nx (vertices [`grid_index`]`(nx, nx, j)`) is the same
/// 3-D curve as panel k + 1's column i = 0: the seams between neighbouring panels. One cut
/// gives one panel whose columns 0 and nx are sewn to each other.
pub fn tube_panels(cuts: &[f64], nx: usize, ny: usize, bust: bool) -> Vec<Mesh> {
    assert!(!cuts.is_empty() && cuts.windows(2).all(|w| w[0] < w[1]));
    assert!(cuts[cuts.len() - 1] < cuts[0] + 2.0 * PI);
    let surface = move |phi: f64, y: f64| torso_point(phi, y, bust);
    (0..cuts.len())
        .map(|k| {
            let from = cuts[k];
            let to = cuts.get(k + 1).copied().unwrap_or(cuts[0] + 2.0 * PI);
            grid(nx, ny, |s, t| surface(from + s * (to - from), 0.6 * t))
        })
        .collect()
}

/// The two-piece bodice of [`tube_panels`]: the front (φ ∈ [−π/2, π/2], with the bust
/// bulges) and the back (φ ∈ [π/2, 3π/2], plain: the bulges have decayed to below 1e-4
/// there), cut at both side seams. Seams: front column nx with back column 0 (φ = π/2),
/// back column nx with front column 0 (φ = −π/2).
pub fn bodice_tube(nx: usize, ny: usize) -> [Mesh; 2] {
    let mut panels = tube_panels(&[-0.5 * PI, 0.5 * PI], nx, ny, true);
    let back = panels.pop().expect("two panels");
    [panels.pop().expect("two panels"), back]
}

/// A sleeve: a tube around the y axis, 0.55 long, radius 0.09 at the top tapering to 0.06
/// at the wrist, with an elbow bulge of height 0.02 off the centre (φ = 1, y = 0.3), cut
/// along the underarm φ = ±π: an `nx × ny` [`grid`] whose columns i = 0 and i = nx are the
/// same 3-D curve, sewn to each other. Normal outward.
pub fn sleeve_tube(nx: usize, ny: usize) -> Mesh {
    grid(nx, ny, |s, t| {
        let (phi, y) = (PI * (2.0 * s - 1.0), 0.55 * t);
        let taper = 0.09 - 0.03 * t;
        let d = taper * (phi - 1.0);
        let r = taper + 0.02 * (-(d * d + (y - 0.3).powi(2)) / 0.003).exp();
        [r * phi.sin(), y, r * phi.cos()]
    })
}

// ---------------------------------------------------------------------------------------
// The garment catalogue (tests/integration/garment_catalogue.rs): pieces of garments whose
// seams are known vertex paths. Every generator returns disk-topology pieces, normal
// outward, and says which vertex paths are the same 3-D curve (the seams).
// ---------------------------------------------------------------------------------------

/// A point of the torso of [`tube_panels`] at angle `phi` (from the centre front +z towards
/// +x) and height `y` ∈ [0, 0.6], with the two bust bulges when `bust`.
pub fn torso_point(phi: f64, y: f64, bust: bool) -> [f64; 3] {
    let waist = 0.13 + 0.02 * ((y - 0.25) / 0.35).powi(2).min(1.0);
    let bump = |c: f64| {
        let d = waist * (phi - c);
        (-(d * d + (y - 0.42).powi(2)) / 0.004).exp()
    };
    let r = waist
        + if bust {
            0.03 * (bump(0.4) + bump(-0.4))
        } else {
            0.0
        };
    [r * phi.sin(), y, r * phi.cos()]
}

/// Panels of the torso of [`tube_panels`] cut along curves: panel k spans φ from
/// `cuts[k](t)` to `cuts[k + 1](t)` (the last one to `cuts[0](t) + 2π`) at height
/// y = 0.6 t, as a `sizes[k] = [nx, ny]` [`grid`] (i around, j up). Panel k's column nx
/// and panel k + 1's column 0 lie on the same 3-D curve (φ = cuts[k + 1](t)), sampled at
/// each panel's own rows: with different `ny` the two sides of that seam have different
/// vertex counts, and a cut that depends on t is a curved seam (a princess line). The cuts
/// must not cross: cuts[k](t) < cuts[k + 1](t) < cuts[0](t) + 2π for every t.
pub fn torso_panels(cuts: &[&dyn Fn(f64) -> f64], sizes: &[[usize; 2]], bust: bool) -> Vec<Mesh> {
    assert!(!cuts.is_empty() && cuts.len() == sizes.len());
    (0..cuts.len())
        .map(|k| {
            let from = cuts[k];
            let [nx, ny] = sizes[k];
            grid(nx, ny, |s, t| {
                let to = match cuts.get(k + 1) {
                    Some(c) => c(t),
                    None => cuts[0](t) + 2.0 * PI,
                };
                let a = from(t);
                assert!(a < to, "the cuts of torso_panels cross at t = {t}");
                torso_point(a + s * (to - a), 0.6 * t, bust)
            })
        })
        .collect()
}

/// `mesh`, an `nx × ny` [`grid`], slit along column `column` from its bottom row up to row
/// `tip` (a dart: fabric sewn to itself where the 3-D surface has more length than a
/// plane can give it; flattened, the slit opens into a wedge). The vertices (column, j),
/// j < tip, get copies (appended in order of j) used by the faces right of the column; the
/// tip (column, tip) stays one vertex. Returns the slit mesh and the two legs of the dart,
/// both from the bottom row to the tip: the left one through the original vertices, the
/// right one through the copies, so leg `[0]` is sewn to leg `[1]` vertex by vertex.
pub fn dart(mesh: &Mesh, nx: usize, ny: usize, column: usize, tip: usize) -> (Mesh, [Vec<u32>; 2]) {
    assert!(0 < column && column < nx && 0 < tip && tip < ny);
    assert_eq!(mesh.vertex_count(), (nx + 1) * (ny + 1));
    let mut positions = mesh.positions().to_vec();
    let n = positions.len() as u32;
    let slit = |v: u32| {
        let (i, j) = (v as usize % (nx + 1), v as usize / (nx + 1));
        (i == column && j < tip).then_some(j)
    };
    for j in 0..tip {
        positions.push(positions[grid_index(nx, column, j) as usize]);
    }
    let triangles = mesh
        .triangles()
        .iter()
        .map(|t| {
            let right = t.iter().any(|&v| v as usize % (nx + 1) == column + 1);
            if !right {
                return *t;
            }
            t.map(|v| match slit(v) {
                Some(j) => n + j as u32,
                None => v,
            })
        })
        .collect();
    let left: Vec<u32> = (0..=tip).map(|j| grid_index(nx, column, j)).collect();
    let mut right: Vec<u32> = (0..tip).map(|j| n + j as u32).collect();
    right.push(grid_index(nx, column, tip));
    (mesh_from(positions, triangles), [left, right])
}

/// The radius at height y ∈ [0, 0.7] of [`skirt_gores`]: 0.12 at the waist (y = 0.7),
/// widening with a convex hip curve to 0.165 at y = 0.5, then flaring linearly to 0.26 at
/// the hem (y = 0). Not linear in y, so the skirt is doubly curved (not developable).
pub fn skirt_radius(y: f64) -> f64 {
    if y >= 0.5 {
        let d = (y - 0.5) / 0.2;
        0.165 - 0.045 * d * d
    } else {
        0.165 + 0.095 * (0.5 - y) / 0.5
    }
}

/// A skirt: the surface of revolution of [`skirt_radius`] around the y axis, cut into
/// `gores` equal gores along rulings (gore k spans φ ∈ [2πk/g, 2π(k + 1)/g] shifted by half
/// a gore, so the centre front φ = 0 is a gore's middle), each an `nx × ny` grid whose
/// interior vertices are jittered by [`irregular`] (`jitter` cell sizes, seed `seed + k`:
/// a non-uniform triangulation; the seam columns stay where they are). Gore k's column nx
/// is the same 3-D curve, with the same vertices, as gore k + 1's column 0.
pub fn skirt_gores(gores: usize, nx: usize, ny: usize, jitter: f64, seed: u64) -> Vec<Mesh> {
    assert!(gores >= 1);
    let width = 2.0 * PI / gores as f64;
    (0..gores)
        .map(|k| {
            let from = (k as f64 - 0.5) * width;
            irregular(nx, ny, jitter, seed + k as u64, |s, t| {
                let (phi, y) = (from + s * width, 0.7 * t);
                let r = skirt_radius(y);
                [r * phi.sin(), y, r * phi.cos()]
            })
            .0
        })
        .collect()
}

/// The height at angle φ of the armhole seam of [`set_in_sleeve`]: 0.40 + 0.06 cos φ (high
/// over the shoulder, φ = 0; low at the underarm, φ = ±π), a curved seam.
pub fn armhole_height(phi: f64) -> f64 {
    0.40 + 0.06 * phi.cos()
}

/// A set-in sleeve in two pieces: the sleeve of [`sleeve_tube`] (radius 0.09 tapering to
/// the wrist, an elbow bulge) below the curved armhole line y = [`armhole_height`]`(φ)`,
/// and the cap above it up to y = 0.55, with a shoulder bulge of height 0.015 over φ = 0.
/// Both are grids cut along the underarm φ = ±π (`sleeve = [nx, ny]`, `cap = [nx, ny]`),
/// each sewn to itself there (columns 0 and nx are the same 3-D curve); the sleeve's top
/// row (j = ny) and the cap's bottom row (j = 0) are the same 3-D curve, sampled at each
/// piece's own columns.
pub fn set_in_sleeve(sleeve: [usize; 2], cap: [usize; 2]) -> [Mesh; 2] {
    let arm = |phi: f64, y: f64| {
        let taper = 0.09 - 0.03 * (1.0 - y / 0.55);
        let d = taper * (phi - 1.0);
        let elbow = 0.02 * (-(d * d + (y - 0.2).powi(2)) / 0.003).exp();
        let e = taper * phi;
        let shoulder = 0.015 * (-(e * e + (y - 0.5).powi(2)) / 0.002).exp();
        let r = taper + elbow + shoulder;
        [r * phi.sin(), y, r * phi.cos()]
    };
    let lower = grid(sleeve[0], sleeve[1], |s, t| {
        let phi = PI * (2.0 * s - 1.0);
        arm(phi, t * armhole_height(phi))
    });
    let upper = grid(cap[0], cap[1], |s, t| {
        let phi = PI * (2.0 * s - 1.0);
        let y0 = armhole_height(phi);
        arm(phi, y0 + t * (0.55 - y0))
    });
    [lower, upper]
}

/// A seam found by [`split_faces`]: pieces `pieces[0]` and `pieces[1]` (indices into its
/// result), and the seam's vertex path in each piece's numbering; `paths[0][k]` and
/// `paths[1][k]` are the same vertex of the unsplit mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitSeam {
    pub pieces: [usize; 2],
    pub paths: [Vec<u32>; 2],
}

/// `mesh` cut into pieces by face labels (`labels[f]` ∈ 0..`count`): piece p has the faces
/// labelled p, its vertices in their order in `mesh`. Every maximal chain of edges between
/// faces of two different labels is returned as a seam (a closed chain as a path whose
/// last vertex is its first; a chain through a vertex where more than two such edges meet
/// is split there). The caller chooses labels that leave every piece a disk.
pub fn split_faces(mesh: &Mesh, labels: &[usize], count: usize) -> (Vec<Mesh>, Vec<SplitSeam>) {
    assert_eq!(labels.len(), mesh.triangle_count());
    let n = mesh.vertex_count();
    let mut local = vec![vec![u32::MAX; n]; count];
    // Per piece its positions and triangles.
    type Arrays = (Vec<[f64; 3]>, Vec<[u32; 3]>);
    let mut pieces: Vec<Arrays> = vec![(Vec::new(), Vec::new()); count];
    for (t, &p) in mesh.triangles().iter().zip(labels) {
        let tri = t.map(|v| {
            let slot = &mut local[p][v as usize];
            if *slot == u32::MAX {
                *slot = pieces[p].0.len() as u32;
                pieces[p].0.push(mesh.positions()[v as usize]);
            }
            *slot
        });
        pieces[p].1.push(tri);
    }
    // Per undirected edge, the labels of its faces.
    let mut faces: std::collections::BTreeMap<[u32; 2], Vec<usize>> = Default::default();
    for (t, &p) in mesh.triangles().iter().zip(labels) {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            faces.entry([a.min(b), a.max(b)]).or_default().push(p);
        }
    }
    // The cut edges per label pair, chained into paths.
    let mut pairs: std::collections::BTreeMap<[usize; 2], Vec<[u32; 2]>> = Default::default();
    for (e, l) in &faces {
        if l.len() == 2 && l[0] != l[1] {
            pairs
                .entry([l[0].min(l[1]), l[0].max(l[1])])
                .or_default()
                .push(*e);
        }
    }
    let mut seams = Vec::new();
    for (pair, edges) in pairs {
        let mut around: std::collections::BTreeMap<u32, Vec<usize>> = Default::default();
        for (k, e) in edges.iter().enumerate() {
            around.entry(e[0]).or_default().push(k);
            around.entry(e[1]).or_default().push(k);
        }
        let mut used = vec![false; edges.len()];
        // Chains start at their ends (vertices not of degree 2), then closed loops.
        let starts: Vec<u32> = around
            .iter()
            .filter(|(_, es)| es.len() != 2)
            .map(|(&v, _)| v)
            .chain(edges.iter().map(|e| e[0]))
            .collect();
        for start in starts {
            while let Some(&k) = around[&start].iter().find(|&&k| !used[k]) {
                let mut path = vec![start];
                let mut edge = k;
                loop {
                    used[edge] = true;
                    let e = edges[edge];
                    let next = if e[0] == *path.last().unwrap() {
                        e[1]
                    } else {
                        e[0]
                    };
                    path.push(next);
                    let onward = &around[&next];
                    if onward.len() != 2 {
                        break;
                    }
                    match onward.iter().find(|&&j| !used[j]) {
                        Some(&j) => edge = j,
                        None => break,
                    }
                }
                let paths = pair.map(|p| path.iter().map(|&v| local[p][v as usize]).collect());
                seams.push(SplitSeam {
                    pieces: pair,
                    paths,
                });
            }
        }
    }
    let meshes = pieces
        .into_iter()
        .map(|(positions, triangles)| mesh_from(positions, triangles))
        .collect();
    (meshes, seams)
}

/// A doubly curved square patch (the paraboloid z = −0.6 (x² + y²) over [−0.5, 0.5]², an
/// `n × n` grid, interior vertices jittered by `jitter` cell sizes with `seed`, see
/// [`irregular`]) cut into two triangular halves along its anti-diagonal i + j = n, by
/// [`split_faces`]. `staircase` false: the cut runs along the cells' diagonal edges, a
/// straight seam of diagonal edges; true: it takes whole cells (cell (i, j) in the first
/// half when i + j < n), a zig-zag seam of alternating horizontal and vertical edges.
pub fn diagonal_halves(
    n: usize,
    staircase: bool,
    jitter: f64,
    seed: u64,
) -> (Vec<Mesh>, Vec<SplitSeam>) {
    let (mesh, _) = irregular(n, n, jitter, seed, |s, t| {
        let (x, y) = (s - 0.5, t - 0.5);
        [x, y, -0.6 * (x * x + y * y)]
    });
    let labels: Vec<usize> = (0..mesh.triangle_count())
        .map(|f| {
            let (cell, second) = (f / 2, f % 2 == 1);
            let sum = cell % n + cell / n;
            let first = if staircase {
                sum < n
            } else {
                // The first triangle of a cell touches i + j + 1 at most, the second
                // i + j + 2.
                sum + usize::from(second) < n
            };
            usize::from(!first)
        })
        .collect();
    split_faces(&mesh, &labels, 2)
}
