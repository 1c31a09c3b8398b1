//! Grain control: which seed and direction the draped start uses, the start uv it gives,
//! and the report of where the warp ended up.
//!
//! The seed comes from, in this order: the grain curve (the warp yarn is that vertex path;
//! the grain vertex, when given, must lie on it), the grain (direction projected onto the
//! surface at its vertex), or — for the Chebyshev method with no pins — the longest
//! same-v (warp) or same-u (weft) line of at least three vertices that is an edge path.
//! The start: the net of [`drape`] gives uv to the vertices it reaches (from a grain
//! direction on a piece that is not [`is_developable`], only to those within
//! [`DRAPE_CORE_RINGS`] edge rings of the seed); LSCM with those pinned fills the rest
//! (vertices on yarn lines stay free, so the fill satisfies the lines). User pins keep
//! their place: the draped uv is translated onto them on average.

use super::drape::{self, default_yarn_length, Seed, MIN_DRAPE_YARN_ANGLE_DEG};
use super::lscm::lscm;
use super::options::{Method, SolverOptions};
use crate::constraints::Constraints;
use crate::error::{Error, Result};
use crate::geometry::{cross3, dot3, norm3, sub3, uv_signed_area, FaceGeometry};
use crate::mesh::{Mesh, Topology};
use crate::metrics::FaceMetrics;

/// Where the warp ended up against the grain that was asked for.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GrainReport {
    /// The grain direction used: projected onto the surface at `vertex`, unit.
    pub direction: [f64; 3],
    /// The seed vertex: the grain's vertex, else the vertex nearest the area centroid (or
    /// the middle of the grain curve or the seeding line).
    pub vertex: u32,
    /// Angle in degrees between `direction` and the final warp yarn through `vertex` (the
    /// line of constant v through it): the larger of its deviations from the grain where
    /// it leaves the vertex with u increasing and, measured from the grain's straight
    /// continuation, with u decreasing; angles on the surface in the vertex's polar chart
    /// (see `drape::yarn_deviation`). NaN when the uv is degenerate there.
    pub angle_deg: f64,
}

/// The drape seed for these constraints, if any (see the module docs); errors name the
/// offending vertex.
pub fn seed_for(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    constraints: &Constraints,
    method: Method,
) -> Result<Option<Seed>> {
    let n = mesh.vertex_count();
    let grain = constraints.grain();
    if let Some(g) = grain {
        if let Some(v) = g.at_vertex {
            if v as usize >= n {
                return Err(Error::invalid_argument(format!(
                    "the grain names vertex {v}, but the mesh has {n} vertices"
                ))
                .at_vertex(v));
            }
            if !topology.referenced[v as usize] {
                return Err(Error::invalid_argument(format!(
                    "the grain names vertex {v}, which no face uses"
                ))
                .at_vertex(v));
            }
        }
    }
    if let Some(curve) = constraints.grain_curve() {
        drape::check_edge_path(topology, curve, n, "grain curve")?;
        let mut path = curve.to_vec();
        let at = match grain.and_then(|g| g.at_vertex) {
            Some(v) => path.iter().position(|&w| w == v).ok_or_else(|| {
                Error::invalid_argument(format!("the grain vertex {v} is not on the grain curve"))
                    .at_vertex(v)
            })?,
            None => drape::path_middle(mesh, &path),
        };
        let v = path[at];
        let mut t = drape::path_tangent(mesh, &path, at);
        if let Some(g) = grain {
            let d = drape::project_grain(mesh, topology, v, g.direction)?;
            if dot3(d, t) < 0.0 {
                path.reverse();
                t = t.map(|x| -x);
            }
        }
        return Ok(Some(Seed {
            vertex: v,
            direction: t,
            warp_path: Some(path),
            weft_path: None,
        }));
    }
    if let Some(g) = grain {
        let v = g
            .at_vertex
            .unwrap_or_else(|| drape::central_vertex(mesh, geometry, &topology.referenced));
        let d = drape::project_grain(mesh, topology, v, g.direction)?;
        return Ok(Some(Seed {
            vertex: v,
            direction: d,
            warp_path: None,
            weft_path: None,
        }));
    }
    if method != Method::Chebyshev || !constraints.pins().is_empty() {
        return Ok(None);
    }
    // The longest yarn line that is an edge path seeds the drape.
    let mut best: Option<(f64, usize, &Vec<u32>)> = None;
    for axis in [1, 0] {
        for line in constraints.lines(axis) {
            if line.len() < 3 || !drape::is_edge_path(topology, line) {
                continue;
            }
            let l = path_length(mesh, line);
            if best.map_or(true, |b| l > b.0) {
                best = Some((l, axis, line));
            }
        }
    }
    Ok(best.map(|(_, axis, line)| {
        let at = drape::path_middle(mesh, line);
        let v = line[at];
        let t = drape::path_tangent(mesh, line, at);
        if axis == 1 {
            Seed {
                vertex: v,
                direction: t,
                warp_path: Some(line.clone()),
                weft_path: None,
            }
        } else {
            // The weft runs along the line; the warp u = t × n makes (u, t) positive.
            let nrm = drape::vertex_normal(mesh, topology, v);
            let u = cross3(t, nrm);
            let l = norm3(u);
            Seed {
                vertex: v,
                direction: u.map(|x| x / l),
                warp_path: None,
                weft_path: Some(line.clone()),
            }
        }
    }))
}

fn path_length(mesh: &Mesh, path: &[u32]) -> f64 {
    let p = mesh.positions();
    path.windows(2)
        .map(|w| norm3(crate::geometry::sub3(p[w[1] as usize], p[w[0] as usize])))
        .sum()
}

/// A draped start.
pub struct DrapedStart {
    /// `#V by 2`.
    pub uv: Vec<[f64; 2]>,
    /// Per vertex, whether the net gave it its uv; `None` when the start is the fallback.
    pub net_reached: Option<Vec<bool>>,
}

/// The draped start (see the module docs). Falls back to LSCM turned so that its warp at
/// the seed runs along the grain when the net reaches fewer than two vertices or its fill
/// folds (the solver then holds the yarn through the seed by the whole grain line).
///
/// With a grain direction (no grain curve) on a piece that is not [`is_developable`], only
/// the net's vertices within [`DRAPE_CORE_RINGS`] edge rings of the seed are kept and LSCM
/// fills the rest, and only the part of the net those vertices need is walked; on a
/// developable piece the whole net is walked and kept.
///
/// `beside` runs on the net's reached vertices (the `net_reached` a start the net gives
/// returns) side by side with the LSCM fill, as soon as the net is walked; its result is
/// `None` when the net reaches fewer than two vertices (the start is then the fallback)
/// or `beside` is. The caller's work (the global step's factorisation for the grain line
/// through the net) thus overlaps the fill; it must not depend on the fill, and is wasted
/// when the fill folds and the fallback is taken.
pub fn draped_uv<R: Send>(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    constraints: &Constraints,
    seed: &Seed,
    options: &SolverOptions,
    beside: Option<impl FnOnce(&[bool]) -> R + Send>,
) -> (Result<DrapedStart>, Option<R>) {
    let core = (constraints.grain().is_some()
        && constraints.grain_curve().is_none()
        && !is_developable(mesh, topology))
    .then_some(DRAPE_CORE_RINGS);
    draped_uv_with_core(
        mesh,
        topology,
        geometry,
        constraints,
        seed,
        options,
        core,
        beside,
    )
}

/// Edge rings round the seed whose net uv a start from a grain direction keeps (LSCM, with
/// them pinned, fills the rest). The whole net is exact along its two geodesic generators,
/// the optimum's net is not, and the local–global iterations creep from the one to the
/// other: measured (default options, grain along the natural or principal axis;
/// docs/notes/2026-12-24-grain-iterations.md), the whole net / 2 rings take pringles2 99 /
/// 72 iterations, the generated bodice front 184 / 66, spline panel 96 / 47, lofted sail
/// 41 / 40, irregular sheet 60 / 57, the compass saddle 213 / 70, each to an error_avg within
/// 0.5–1.1× of the whole net's. The core still fixes the start's orientation and scale
/// (the grain line runs inside it).
pub const DRAPE_CORE_RINGS: usize = 2;

/// Largest angle defect, in radians, at which an interior vertex counts as flat for
/// [`is_developable`]. A corner angle computed from rounded positions is off by about
/// ε·|p|/ℓ (ε = 2.2e-16, |p| the coordinates' magnitude, ℓ the edge length they are
/// subtracted over), so an exactly developable mesh whose vertices are f64 values shows
/// defects of order 1e-13 even at |p|/ℓ = 1e3 with ten corners round a vertex; 1e-9 leaves
/// four orders of margin. A doubly curved piece has defect K·A (Gaussian curvature times the
/// vertex's area): of the garment-like pieces measured
/// (docs/notes/2026-12-24-grain-iterations.md) the irregular sheet has the smallest largest
/// defect, 8.6e-5 rad. Angles are scale-free, so the tolerance holds at any mesh size.
pub const DEVELOPABLE_ANGLE_DEFECT: f64 = 1e-9;

/// Whether the piece is developable: at every interior vertex the angle defect 2π − Σ of
/// its corner angles (the discrete Gaussian curvature of Descartes' angle-defect theorem,
/// as in Meyer et al. 2003, "Discrete differential-geometry operators") is at most
/// [`DEVELOPABLE_ANGLE_DEFECT`] in magnitude. A developable piece unfolds isometrically,
/// its draped net is exact everywhere, so the draped start keeps all of it; a doubly curved
/// piece's net is exact along its generators only, and [`draped_uv`] keeps its core. A
/// piece without interior vertices counts as developable (a strip of triangles unfolds).
pub fn is_developable(mesh: &Mesh, topology: &Topology) -> bool {
    max_angle_defect(mesh, topology) <= DEVELOPABLE_ANGLE_DEFECT
}

/// The largest |angle defect| over the referenced interior vertices (0 without any; NaN
/// when a corner angle is, so that such a piece never counts as developable).
pub fn max_angle_defect(mesh: &Mesh, topology: &Topology) -> f64 {
    let p = mesh.positions();
    let mut angle_sum = vec![0.0; mesh.vertex_count()];
    for t in mesh.triangles() {
        for k in 0..3 {
            let o = p[t[k] as usize];
            let a = sub3(p[t[(k + 1) % 3] as usize], o);
            let b = sub3(p[t[(k + 2) % 3] as usize], o);
            angle_sum[t[k] as usize] += norm3(cross3(a, b)).atan2(dot3(a, b));
        }
    }
    (0..mesh.vertex_count() as u32)
        .filter(|&v| topology.referenced[v as usize] && !topology.is_boundary_vertex(v))
        .map(|v| (2.0 * std::f64::consts::PI - angle_sum[v as usize]).abs())
        .fold(0.0, |m: f64, d| if d.is_nan() || d > m { d } else { m })
}

/// [`draped_uv`] keeping the net within `core` edge rings of the seed (`None`: the whole
/// net).
#[allow(clippy::too_many_arguments)]
fn draped_uv_with_core<R: Send>(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    constraints: &Constraints,
    seed: &Seed,
    options: &SolverOptions,
    core: Option<usize>,
    beside: Option<impl FnOnce(&[bool]) -> R + Send>,
) -> (Result<DrapedStart>, Option<R>) {
    let h = default_yarn_length(mesh, topology);
    let min_angle = options
        .yarn_angle_range()
        .0
        .max(MIN_DRAPE_YARN_ANGLE_DEG.to_radians());
    let near = core.map(|rings| within_rings(mesh, topology, seed.vertex, rings));
    let net = match &near {
        Some(near) => core_net(mesh, topology, geometry, seed, h, min_angle, near),
        None => drape::drape(mesh, topology, geometry, seed, h, min_angle, None),
    };
    let mut reached = net.vertex_uv(mesh, &topology.referenced);
    keep_consistent(mesh, geometry, topology, seed.vertex, &mut reached);
    if let Some(near) = &near {
        for (r, n) in reached.iter_mut().zip(near) {
            if !n {
                *r = None;
            }
        }
    }
    // Vertices on yarn lines or pinned by the user keep their own constraints.
    let n = mesh.vertex_count();
    let mut constrained = vec![false; n];
    for axis in 0..2 {
        for line in constraints.lines(axis) {
            line.iter().for_each(|&v| constrained[v as usize] = true);
        }
    }
    let pins = constraints.pins();
    let offsets: Vec<[f64; 2]> = pins
        .iter()
        .filter_map(|&(v, at)| reached[v as usize].map(|w| [at[0] - w[0], at[1] - w[1]]))
        .collect();
    if !offsets.is_empty() {
        let k = offsets.len() as f64;
        let du = offsets.iter().map(|o| o[0]).sum::<f64>() / k;
        let dv = offsets.iter().map(|o| o[1]).sum::<f64>() / k;
        for w in reached.iter_mut().flatten() {
            *w = [w[0] + du, w[1] + dv];
        }
    }
    for &(v, _) in pins {
        constrained[v as usize] = true;
    }
    let mut fill = constraints.clone();
    let mut count = 0;
    for (v, w) in reached.iter().enumerate() {
        if let (Some(w), false) = (w, constrained[v]) {
            fill.pin_uv(v as u32, w[0], w[1]);
            count += 1;
        }
    }
    let referenced = topology.referenced.iter().filter(|&&r| r).count();
    let net_reached: Vec<bool> = reached.iter().map(Option::is_some).collect();
    let (filled, side) = if count == referenced {
        // The net reaches every vertex: nothing to fill.
        let uv = reached.iter().map(|w| w.unwrap_or([0.0; 2])).collect();
        (Some(uv), beside.map(|f| f(&net_reached)))
    } else if count >= 2 {
        let (uv, side) = crate::linalg::join_if(
            beside.is_some(),
            || lscm(mesh, geometry, topology, &fill, options.lscm_weighting).ok(),
            || beside.map(|f| f(&net_reached)),
        );
        (uv, side)
    } else {
        (None, None)
    };
    if let Some(uv) = filled {
        if !mesh
            .triangles()
            .iter()
            .any(|t| uv_signed_area(t, &uv) <= 0.0)
        {
            let net_reached = Some(net_reached);
            return (Ok(DrapedStart { uv, net_reached }), side);
        }
    }
    let uv = lscm(
        mesh,
        geometry,
        topology,
        constraints,
        options.lscm_weighting,
    );
    let start = uv.map(|mut uv| {
        if pins.is_empty() {
            turn_to_grain(mesh, topology, geometry, seed, &mut uv);
        }
        DrapedStart {
            uv,
            net_reached: None,
        }
    });
    (start, side)
}

/// Per vertex, whether it is within `rings` edges of `seed`.
fn within_rings(mesh: &Mesh, topology: &Topology, seed: u32, rings: usize) -> Vec<bool> {
    let tris = mesh.triangles();
    let mut near = vec![false; mesh.vertex_count()];
    near[seed as usize] = true;
    let mut front = vec![seed];
    for _ in 0..rings {
        let mut next = Vec::new();
        for v in front {
            for &c in topology.corners_of_vertex(v) {
                for &w in &tris[(c / 3) as usize] {
                    if !near[w as usize] {
                        near[w as usize] = true;
                        next.push(w);
                    }
                }
            }
        }
        front = next;
    }
    near
}

/// The part of the draped net that the core's vertices (`near`) take their uv from: the
/// nodes within an index box about the seed. A vertex takes its uv from a cell whose
/// centre is within 1.25 h of it ([`drape::Net::vertex_uv`]), and a cell's corners are
/// within h of its centre, so the nodes needed lie within R = r + 2.25 h of the seed, r the
/// core's largest distance from it. The box grows from max(|i|, |j|) ≤ ⌈R / h⌉ + 1 until
/// every node on its outer ring is farther than R + h/2 from the seed. On a plane that
/// bounds the nodes outside the box too: the net is a lattice of rhombi, |x|² is a convex
/// quadratic of the index, a node outside is at least as far as the point where the
/// segment to it leaves the box, and along a side of the ring (length h) |x|² dips at most
/// h²/4 below its nearer end. On a curved piece the box is the plane's rule (the core's
/// radius is a few h). Inside the box the nodes are the whole net's bit for bit
/// ([`drape::drape`]); [`keep_consistent`]'s flood then runs over the box's net only, so a
/// core vertex joined to the seed through good faces only outside the box would lose its
/// net uv (none did on the pieces of docs/notes/2026-12-24-grain-iterations.md).
fn core_net(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    seed: &Seed,
    h: f64,
    min_angle: f64,
    near: &[bool],
) -> drape::Net {
    let p = mesh.positions();
    let o = p[seed.vertex as usize];
    let r = near
        .iter()
        .zip(p)
        .filter(|(&n, _)| n)
        .map(|(_, &x)| norm3(sub3(x, o)))
        .fold(0.0, f64::max);
    let reach = r + 2.25 * h;
    // No generator has more nodes than this (the drape's trace stops there), so a box this
    // wide is the whole net.
    let whole = 4 * mesh.triangle_count() + 16;
    let first = (reach / h).ceil() + 1.0;
    let mut n = if first < whole as f64 {
        first as usize
    } else {
        whole
    };
    loop {
        let net = drape::drape(mesh, topology, geometry, seed, h, min_angle, Some(n));
        if n >= whole || net.nearest_on_ring(n) > reach + 0.5 * h {
            return net;
        }
        n = (n + n / 2 + 1).min(whole);
    }
}

/// Keeps the draped uv only where it is a plausible net: on the faces reachable from the
/// seed across faces whose three corners are reached, not inverted, and within a factor
/// of two of true yarn length (a net that wraps over itself on a strongly curved piece
/// gives some vertices the uv of another layer).
fn keep_consistent(
    mesh: &Mesh,
    geometry: &FaceGeometry,
    topology: &Topology,
    seed: u32,
    reached: &mut [Option<[f64; 2]>],
) {
    let tris = mesh.triangles();
    let good: Vec<bool> = tris
        .iter()
        .enumerate()
        .map(|(t, tri)| {
            let Some(w) = tri
                .iter()
                .map(|&v| reached[v as usize])
                .collect::<Option<Vec<_>>>()
            else {
                return false;
            };
            let uv = [[0.0; 2], w[0], w[1], w[2]];
            let local = [1, 2, 3];
            let b = geometry.jacobian(t, &local, &uv);
            let m = FaceMetrics::from_jacobian(&b);
            !m.flipped && (0.5..=2.0).contains(&m.stretch_u) && (0.5..=2.0).contains(&m.stretch_v)
        })
        .collect();
    // Flood from the seed's good faces through vertices shared by good faces.
    let mut keep = vec![false; reached.len()];
    let mut stack = vec![seed];
    keep[seed as usize] = reached[seed as usize].is_some();
    if !keep[seed as usize] {
        stack.clear();
    }
    while let Some(v) = stack.pop() {
        for &c in topology.corners_of_vertex(v) {
            let t = (c / 3) as usize;
            if !good[t] {
                continue;
            }
            for &w in &tris[t] {
                if !keep[w as usize] {
                    keep[w as usize] = true;
                    stack.push(w);
                }
            }
        }
    }
    for (r, k) in reached.iter_mut().zip(&keep) {
        if !k {
            *r = None;
        }
    }
}

/// Rotates `uv` about the seed so that its warp there runs along the seed's direction.
pub fn turn_to_grain(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    seed: &Seed,
    uv: &mut [[f64; 2]],
) {
    let v = seed.vertex;
    let Some(w) = drape::warp_direction(mesh, topology, geometry, uv, v) else {
        return;
    };
    let nrm = drape::vertex_normal(mesh, topology, v);
    let g = seed.direction;
    let theta = dot3(cross3(w, g), nrm).atan2(dot3(w, g));
    // Turning uv by −θ turns the images of the uv axes on the surface by +θ.
    let (s, c) = (-theta).sin_cos();
    let o = uv[v as usize];
    for q in uv.iter_mut() {
        let (x, y) = (q[0] - o[0], q[1] - o[1]);
        *q = [o[0] + c * x - s * y, o[1] + s * x + c * y];
    }
}

/// The report for `seed` and the current `uv`.
pub fn report(
    mesh: &Mesh,
    topology: &Topology,
    geometry: &FaceGeometry,
    seed: &Seed,
    uv: &[[f64; 2]],
) -> GrainReport {
    let angle_deg =
        drape::yarn_deviation(mesh, topology, geometry, uv, seed.vertex, seed.direction)
            .map_or(f64::NAN, f64::to_degrees);
    GrainReport {
        direction: seed.direction,
        vertex: seed.vertex,
        angle_deg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate;

    /// Cylinder and cone patches (every cell in the plane of two rulings) are developable
    /// up to rounding, also scaled by 1000 and moved; the saddle and the garment-like pieces
    /// the grain runs are timed on are not (their smallest largest defect, the irregular
    /// sheet's, is 8.6e-5 rad).
    #[test]
    fn angle_defect_tells_developable_pieces() {
        let big = generate::cylinder_patch(120, 160, 1000.0, 2.0, 3000.0).0;
        let developable = [
            (
                "cylinder",
                generate::cylinder_patch(12, 16, 1.0, 2.0, 3.0).0,
            ),
            (
                "moved cylinder ×1000",
                generate::rigid_motion(&big, [1.0, 2.0, 3.0], 0.7, [1e3, -5e2, 7.0]),
            ),
            ("cone", generate::cone_patch(16, 12, 0.5, 1.0, 2.0, 2.0).0),
        ];
        for (name, mesh) in &developable {
            let d = max_angle_defect(mesh, &Topology::new(mesh));
            // The rounding estimate of DEVELOPABLE_ANGLE_DEFECT's docs.
            assert!(d <= 1e-13, "{name}: largest angle defect {d:e}");
            assert!(is_developable(mesh, &Topology::new(mesh)), "{name}");
        }
        let curved = [
            ("saddle", generate::saddle(16, 1.0, 0.1), 3.9e-5),
            ("bodice front", generate::bodice_front(48, 5), 1.4e-2),
            ("spline panel", generate::spline_panel(48, 9), 1.6e-4),
            ("lofted sail", generate::lofted_sail(48, 5), 1.0e-4),
            (
                "irregular sheet",
                generate::irregular_sheet(20_000, 3),
                8.5e-5,
            ),
        ];
        for (name, mesh, at_least) in &curved {
            let d = max_angle_defect(mesh, &Topology::new(mesh));
            assert!(d >= *at_least, "{name}: largest angle defect {d:e}");
            assert!(!is_developable(mesh, &Topology::new(mesh)), "{name}");
        }
    }

    /// The egg crate z = 0.3 sin 2πx sin 2πy is curved enough that the whole net's fill
    /// folds: the draped start is the turned LSCM fallback, while the milder one of
    /// amplitude 0.15 keeps the net. The net's core round the seed (a grain direction's
    /// start) fills without folding on both.
    #[test]
    fn a_strongly_curved_egg_crate_falls_back() {
        for (amplitude, core, falls_back) in [
            (0.3, None, true),
            (0.15, None, false),
            (0.3, Some(DRAPE_CORE_RINGS), false),
            (0.15, Some(DRAPE_CORE_RINGS), false),
        ] {
            let mesh = generate::egg_crate(32, amplitude, 1.0);
            let topology = Topology::new(&mesh);
            let geometry = FaceGeometry::new(&mesh);
            let mut c = Constraints::new();
            c.set_grain([0.0, 1.0, 0.0], None);
            let options = SolverOptions::default();
            let seed = seed_for(&mesh, &topology, &geometry, &c, options.method)
                .unwrap()
                .unwrap();
            let none = None::<fn(&[bool])>;
            let (start, _) =
                draped_uv_with_core(&mesh, &topology, &geometry, &c, &seed, &options, core, none);
            let start = start.unwrap();
            assert_eq!(
                start.net_reached.is_none(),
                falls_back,
                "amplitude {amplitude}, core {core:?}"
            );
        }
    }
}
