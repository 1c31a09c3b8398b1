//! Least-squares conformal maps (Lévy et al. 2002): the start of every iterative method.
//!
//! Minimises Σ_t w_t ((u_x − v_y)² + (u_y + v_x)²) over uv (`#V by 2`), w_t = A_t
//! (textbook, area-weighted) or A_t² (CGAL's weighting). Without user pins two far-apart
//! boundary vertices are pinned at their edge-path distance and the result is scaled so the
//! uv area equals the 3-D area (true scale). With user pins they fix placement and scale;
//! a single user pin gets the farthest boundary vertex as a second pin along +u. Yarn
//! lines are eliminated as in the global step, so the start already satisfies them.
//! Precondition: a validated disk mesh.
//!
//! Three stages, so that a caller can run other work beside the factorisation (the solver
//! runs the global step's): [`lscm_start`] (pins, layouts, ordering), [`lscm_assemble`],
//! [`LscmSystem::solve`] (factorisation, solve, scaling); [`lscm`] runs all three.
//!
//! Large meshes (from `linalg::RENUMBER_FROM` vertices): the pin search and the
//! fill-reducing ordering of the vertex graph run side by side; the system is assembled
//! directly in that elimination order (gathered per column from the corners of its vertex,
//! each entry summing its faces in ascending order), with no triplets to sort. Smaller
//! ones are assembled by slot and ordered by faer's AMD.

use super::conditioning::condition_lower_bound;
use super::conditioning::{check_condition, factor_failure, largest_diagonal, Entry};
use super::layout::{check_no_collapse, AxisLayout, Unknowns};
use super::pins::{far_boundary_pair, farthest_boundary_vertex};
use crate::constraints::Constraints;
use crate::error::{Error, ErrorKind, Result};
use crate::geometry::{uv_signed_area, FaceGeometry};
use crate::linalg::{
    fill_reducing_order, FactorTimings, Scalar, Slot, SparseCholesky, UpperCsc, RENUMBER_FROM,
};
use crate::mesh::{Mesh, Topology};
use faer::c64;
use std::time::Instant;

/// How LSCM weights each face's conformal energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LscmWeighting {
    /// w_t = A_t: the conformal energy integrated over the surface (textbook LSCM).
    #[default]
    Area,
    /// w_t = A_t², as CGAL's `LSCM_parameterizer_3` assembles it.
    AreaSquared,
}

/// Seconds per stage of one [`lscm`] call (for benchmarks).
#[derive(Debug, Clone, Copy, Default)]
pub struct LscmTimings {
    /// Choice of the default pins (geometric anchor, double Dijkstra sweep).
    pub pins: f64,
    /// Constraint layouts of u and v.
    pub layouts: f64,
    /// Assembly of the triplets and of the right-hand side.
    pub assembly: f64,
    /// Triplets to compressed columns.
    pub compress: f64,
    /// Fill-reducing ordering.
    pub order: f64,
    /// Symbolic analysis (elimination tree, supernodes).
    pub symbolic: f64,
    /// Numeric factorisation.
    pub numeric: f64,
    /// Triangular solves.
    pub solve: f64,
    /// Scatter to per-vertex uv, area check and rescale.
    pub finish: f64,
}

impl LscmTimings {
    fn add_factor(&mut self, f: crate::linalg::FactorTimings) {
        self.compress += f.compress;
        self.order += f.order;
        self.symbolic += f.symbolic;
        self.numeric += f.numeric;
    }
}

/// Computes the LSCM flattening of `mesh` honouring `constraints`.
pub fn lscm(
    mesh: &Mesh,
    geometry: &FaceGeometry,
    topology: &Topology,
    constraints: &Constraints,
    weighting: LscmWeighting,
) -> Result<Vec<[f64; 2]>> {
    lscm_with_timings(mesh, geometry, topology, constraints, weighting).map(|r| r.0)
}

/// [`lscm`], also returning the seconds spent per stage.
pub fn lscm_with_timings(
    mesh: &Mesh,
    geometry: &FaceGeometry,
    topology: &Topology,
    constraints: &Constraints,
    weighting: LscmWeighting,
) -> Result<(Vec<[f64; 2]>, LscmTimings)> {
    let start = lscm_start(mesh, topology, constraints)?;
    lscm_assemble(mesh, geometry, topology, weighting, &start).solve(mesh, geometry, constraints)
}

/// What LSCM decides before assembling: the pins and constraint layouts, and on large
/// meshes a fill-reducing order of the vertex graph (`order[k]` = vertex eliminated k-th),
/// which the global step's factorisation can share.
pub struct LscmStart {
    layouts: [AxisLayout; 2],
    pub vertex_order: Option<Vec<u32>>,
    timings: LscmTimings,
}

/// The first stage of [`lscm_with_timings`]. On large meshes (from [`RENUMBER_FROM`]
/// vertices) the pin search (two Dijkstra sweeps) and the fill-reducing ordering of the
/// vertex graph, independent and both sequential, run side by side; that ordering,
/// restricted to the free unknowns, then orders the reduced system. Small systems are
/// ordered as numbered (see `SparseCholesky::factor_csc`).
pub fn lscm_start(
    mesh: &Mesh,
    topology: &Topology,
    constraints: &Constraints,
) -> Result<LscmStart> {
    let mut tm = LscmTimings::default();
    let large = mesh.vertex_count() >= RENUMBER_FROM;
    let ((layouts, pins_s, layouts_s), (vertex_order, order_s)) = crate::parallel::join(
        || {
            let clock = Instant::now();
            let pins = default_pins(mesh, topology, constraints);
            let pins_s = clock.elapsed().as_secs_f64();
            let layouts = match pins
                .iter()
                .find_map(|p| layouts_with(topology, mesh.triangles(), constraints, p).ok())
            {
                Some(l) => Ok(l),
                None => layouts_with(topology, mesh.triangles(), constraints, &pins[0]),
            };
            (layouts, pins_s, clock.elapsed().as_secs_f64() - pins_s)
        },
        || {
            let clock = Instant::now();
            let order = large
                .then(|| fill_reducing_order(mesh.vertex_count(), |v| topology.neighbors(v as u32)))
                .transpose();
            (order, clock.elapsed().as_secs_f64())
        },
    );
    (tm.pins, tm.layouts, tm.order) = (pins_s, layouts_s, order_s);
    let (layouts, vertex_order) = (layouts?, vertex_order?);
    Ok(LscmStart {
        layouts,
        vertex_order,
        timings: tm,
    })
}

/// An LSCM system assembled from an [`LscmStart`], not yet factored.
pub struct LscmSystem<'a> {
    start: &'a LscmStart,
    system: System,
    timings: LscmTimings,
}

enum System {
    Hermitian(Assembled<c64>),
    Real(Assembled<f64>),
}

/// The second stage of [`lscm_with_timings`]: the assembly, as one complex Hermitian
/// system when u and v share their slots with the textbook weighting, else as the real
/// (u, v) system.
pub fn lscm_assemble<'a>(
    mesh: &Mesh,
    geometry: &FaceGeometry,
    topology: &Topology,
    weighting: LscmWeighting,
    start: &'a LscmStart,
) -> LscmSystem<'a> {
    let (layouts, vertex_order) = (&start.layouts, start.vertex_order.as_deref());
    let mut tm = start.timings;
    let hermitian = weighting == LscmWeighting::Area && layouts[0].slots == layouts[1].slots;
    let tris = mesh.triangles();
    let system = if hermitian {
        System::Hermitian(assemble_hermitian(
            geometry,
            topology,
            tris,
            layouts,
            vertex_order,
            &mut tm,
        ))
    } else {
        System::Real(assemble_real(
            geometry,
            topology,
            tris,
            layouts,
            weighting,
            vertex_order,
            &mut tm,
        ))
    };
    LscmSystem {
        start,
        system,
        timings: tm,
    }
}

impl LscmSystem<'_> {
    /// The last stage of [`lscm_with_timings`]: factorisation, solve, and the rescaling to
    /// the 3-D area when no pin fixes the scale.
    pub fn solve(
        self,
        mesh: &Mesh,
        geometry: &FaceGeometry,
        constraints: &Constraints,
    ) -> Result<(Vec<[f64; 2]>, LscmTimings)> {
        let (layouts, mut tm) = (&self.start.layouts, self.timings);
        const SYSTEM: &str = "LSCM system";
        let (mut uv, kappa) = match self.system {
            System::Hermitian(a) => finish_hermitian(a, layouts, &mut tm),
            System::Real(a) => finish_real(a, layouts, &mut tm),
        }
        .map_err(|e| factor_failure(e, SYSTEM, geometry))?;
        check_condition(kappa, SYSTEM, geometry)?;
        rescale(mesh, geometry, constraints, &mut uv, &mut tm)?;
        Ok((uv, tm))
    }
}

/// Refuses a degenerate or inverted result; without pins, scales uv to the 3-D area.
fn rescale(
    mesh: &Mesh,
    geometry: &FaceGeometry,
    constraints: &Constraints,
    uv: &mut [[f64; 2]],
    tm: &mut LscmTimings,
) -> Result<()> {
    let finish = Instant::now();
    let uv_area = signed_area(mesh, uv);
    if uv_area.is_nan() || uv_area <= 0.0 {
        return Err(Error::solve_failed(format!(
            "LSCM produced a degenerate or inverted flattening (uv area {uv_area:e})"
        )));
    }
    if constraints.pins().is_empty() {
        let s = (geometry.total_area / uv_area).sqrt();
        uv.iter_mut().for_each(|w| *w = [w[0] * s, w[1] * s]);
    }
    tm.finish += finish.elapsed().as_secs_f64();
    Ok(())
}

/// Candidate extra pin sets, tried in order (the second turns the pair by 90° for when
/// the two pins lie on one same-u line).
fn default_pins(mesh: &Mesh, topology: &Topology, c: &Constraints) -> Vec<Vec<(u32, [f64; 2])>> {
    let mut pinned: Vec<u32> = c.pins().iter().map(|p| p.0).collect();
    pinned.sort_unstable();
    pinned.dedup();
    match pinned.len() {
        0 => {
            let (a, b, d) = far_boundary_pair(mesh, topology);
            vec![
                vec![(a, [0.0, 0.0]), (b, [d, 0.0])],
                vec![(a, [0.0, 0.0]), (b, [0.0, d])],
            ]
        }
        1 => {
            let (v, at) = c.pins()[0];
            let (b, d) = farthest_boundary_vertex(mesh, topology, v);
            vec![vec![(b, [at[0] + d, at[1]])], vec![(b, [at[0], at[1] + d])]]
        }
        _ => vec![vec![]],
    }
}

fn layouts_with(
    topology: &Topology,
    triangles: &[[u32; 3]],
    constraints: &Constraints,
    extra: &[(u32, [f64; 2])],
) -> Result<[AxisLayout; 2]> {
    let anchor = extra.first().map(|p| p.0).unwrap_or(0);
    let r = &topology.referenced;
    let lu = AxisLayout::new(0, r, constraints, extra, anchor)?;
    let lv = AxisLayout::new(1, r, constraints, extra, anchor)?;
    if lu.free_count + lv.free_count == 0 {
        return Err(Error::new(
            ErrorKind::InvalidArgument,
            "every vertex is fixed: nothing to solve",
        ));
    }
    check_no_collapse([&lu, &lv], constraints, triangles)?;
    Ok([lu, lv])
}

/// A system assembled in `order` (in elimination order; `None`: as numbered), with its
/// right-hand side in slot numbering.
struct Assembled<T> {
    matrix: UpperCsc<T>,
    rhs: Vec<T>,
    order: Option<Vec<u32>>,
}

/// The real coupled system over (u, v): any weighting, any yarn lines. The form is
/// Σ_t w_t [u; v]ᵀ [[G G, K], [Kᵀ, G G]] [u; v] per face, G G = ∇φ_i·∇φ_j and
/// K_ij = ∇φ_i × ∇φ_j (the signed-area coupling).
fn assemble_real(
    geometry: &FaceGeometry,
    topology: &Topology,
    triangles: &[[u32; 3]],
    layouts: &[AxisLayout; 2],
    weighting: LscmWeighting,
    vertex_order: Option<&[u32]>,
    tm: &mut LscmTimings,
) -> Assembled<f64> {
    let clock = Instant::now();
    let unknowns = Unknowns::new(&[&layouts[0], &layouts[1]]);
    let order = vertex_order.map(|o| unknowns.order_from_vertices(o));
    let (matrix, coupling) = unknowns.assemble_in_order(
        triangles,
        |v| topology.corners_of_vertex(v),
        |t, [b, i], [a, j]| {
            let area = geometry.area[t];
            let w = match weighting {
                LscmWeighting::Area => area,
                LscmWeighting::AreaSquared => area * area,
            };
            let g = &geometry.grad[t];
            let k = match (b, a) {
                _ if a == b => return Some(w * (g[i][0] * g[j][0] + g[i][1] * g[j][1])),
                (0, _) => w * (g[i][1] * g[j][0] - g[i][0] * g[j][1]),
                _ => w * (g[j][1] * g[i][0] - g[j][0] * g[i][1]),
            };
            // K_ii = 0: u and v of one vertex do not interact.
            (k != 0.0).then_some(k)
        },
        order.as_deref(),
    );
    drop(coupling);
    let n = unknowns.len();
    let rhs = fixed_rhs(geometry, triangles, layouts, weighting, n);
    drop(unknowns);
    tm.assembly = clock.elapsed().as_secs_f64();
    Assembled { matrix, rhs, order }
}

/// The factorisation, solve and scatter of [`assemble_real`]'s system.
fn finish_real(
    system: Assembled<f64>,
    layouts: &[AxisLayout; 2],
    tm: &mut LscmTimings,
) -> Result<(Vec<[f64; 2]>, f64)> {
    let (x, kappa) = system.solve(tm)?;
    let clock = Instant::now();
    let (xu, xv) = x.split_at(layouts[0].free_count);
    let uv = (0..layouts[0].slots.len())
        .map(|v| {
            [
                layouts[0].value(v, xu).unwrap_or(0.0),
                layouts[1].value(v, xv).unwrap_or(0.0),
            ]
        })
        .collect();
    tm.finish = clock.elapsed().as_secs_f64();
    Ok((uv, kappa))
}

impl<T: Entry> Assembled<T> {
    /// Factors the matrix (dropped once factored) and solves; returns the solution in
    /// slot numbering and a lower bound of the matrix's condition number (see
    /// `conditioning`), adding the stage timings.
    fn solve(self, tm: &mut LscmTimings) -> Result<(Vec<T>, f64)> {
        let Assembled {
            matrix,
            mut rhs,
            order,
        } = self;
        let (mut chol, ft) = factor_assembled(&matrix, order.as_deref())?;
        let largest = largest_diagonal(&matrix);
        drop(matrix);
        tm.add_factor(ft);
        let clock = Instant::now();
        solve_assembled(&mut chol, &mut rhs, order.as_deref())?;
        tm.solve = clock.elapsed().as_secs_f64();
        let kappa = condition_lower_bound(&mut chol, largest);
        Ok((rhs, kappa))
    }
}

/// Factors a matrix assembled in `order` (already in elimination order), or as numbered.
fn factor_assembled<T: Scalar>(
    matrix: &UpperCsc<T>,
    order: Option<&[u32]>,
) -> Result<(SparseCholesky<T>, FactorTimings)> {
    let identity: Option<Vec<u32>> = order.map(|o| (0..o.len() as u32).collect());
    SparseCholesky::factor_csc(matrix, identity.as_deref(), 1)
}

/// Solves with `x` in slot numbering for a matrix assembled in `order`.
fn solve_assembled<T: Scalar>(
    chol: &mut SparseCholesky<T>,
    x: &mut [T],
    order: Option<&[u32]>,
) -> Result<()> {
    let Some(order) = order else {
        return chol.solve_in_place(x, 1);
    };
    let mut y: Vec<T> = order.iter().map(|&u| x[u as usize]).collect();
    chol.solve_in_place(&mut y, 1)?;
    for (k, &u) in order.iter().enumerate() {
        x[u as usize] = y[k];
    }
    Ok(())
}

/// The right-hand side of the real system: the couplings of free to fixed positions,
/// applied face by face in the order of the triplet assembly (faces ascending, corners in
/// face order), so that the sums, and with them the bits, do not depend on how the matrix
/// is stored.
fn fixed_rhs(
    geometry: &FaceGeometry,
    triangles: &[[u32; 3]],
    layouts: &[AxisLayout; 2],
    weighting: LscmWeighting,
    n: usize,
) -> Vec<f64> {
    let nu = layouts[0].free_count as u32;
    let mut x = vec![0.0; n];
    let mut add = |i: (usize, u32), j: (usize, u32), w: f64| {
        let si = layouts[i.0].slots[i.1 as usize];
        let sj = layouts[j.0].slots[j.1 as usize];
        let offset = |axis: usize| if axis == 0 { 0 } else { nu };
        let (row, axis, f) = match (si, sj) {
            (Slot::Free(a), Slot::Fixed(f)) if i != j => (a + offset(i.0), j.0, f),
            (Slot::Fixed(f), Slot::Free(b)) if i != j => (b + offset(j.0), i.0, f),
            _ => return,
        };
        x[row as usize] -= w * layouts[axis].fixed_values[f as usize];
    };
    for (t, tri) in triangles.iter().enumerate() {
        let a = geometry.area[t];
        let w = match weighting {
            LscmWeighting::Area => a,
            LscmWeighting::AreaSquared => a * a,
        };
        let g = &geometry.grad[t];
        for i in 0..3 {
            for j in 0..3 {
                if j >= i {
                    let l = w * (g[i][0] * g[j][0] + g[i][1] * g[j][1]);
                    add((0, tri[i]), (0, tri[j]), l);
                    add((1, tri[i]), (1, tri[j]), l);
                }
                let k = w * (g[i][1] * g[j][0] - g[i][0] * g[j][1]);
                if k != 0.0 {
                    add((0, tri[i]), (1, tri[j]), k);
                }
            }
        }
    }
    x
}

/// The fixed value u + iv of fixed slot `k`.
fn fixed_value(layouts: &[AxisLayout; 2], k: u32) -> c64 {
    c64::new(
        layouts[0].fixed_values[k as usize],
        layouts[1].fixed_values[k as usize],
    )
}

/// The same minimisation as one complex Hermitian system in z = u + iv, half the unknowns
/// and a quarter of the entries of the real one: E = zᴴ H z with H = L − iK, L the
/// cotangent Laplacian and K the antisymmetric area coupling (non-zero on boundary edges
/// only). Requires u and v to share their slots (pins only, no yarn lines).
fn assemble_hermitian(
    geometry: &FaceGeometry,
    topology: &Topology,
    triangles: &[[u32; 3]],
    layouts: &[AxisLayout; 2],
    vertex_order: Option<&[u32]>,
    tm: &mut LscmTimings,
) -> Assembled<c64> {
    let clock = Instant::now();
    let unknowns = Unknowns::new(&[&layouts[0]]);
    let order = vertex_order.map(|o| unknowns.order_from_vertices(o));
    // H[a][b] for a = tri[i], b = tri[j].
    let (matrix, coupling) = unknowns.assemble_in_order(
        triangles,
        |v| topology.corners_of_vertex(v),
        |t, [_, i], [_, j]| {
            let w = geometry.area[t];
            let g = &geometry.grad[t];
            let l = w * (g[i][0] * g[j][0] + g[i][1] * g[j][1]);
            let k = w * (g[i][1] * g[j][0] - g[i][0] * g[j][1]);
            Some(c64::new(l, -k))
        },
        order.as_deref(),
    );
    // Rows of the couplings are in the assembled numbering; the right-hand side is kept
    // in slot numbering, as the real system's.
    let mut rhs = vec![c64::new(0.0, 0.0); unknowns.len()];
    for &(row, _, f, h) in &coupling {
        let slot = order.as_ref().map_or(row, |o| o[row as usize]);
        rhs[slot as usize] -= h * fixed_value(layouts, f);
    }
    drop(unknowns);
    tm.assembly = clock.elapsed().as_secs_f64();
    Assembled { matrix, rhs, order }
}

/// The factorisation, solve and scatter of [`assemble_hermitian`]'s system.
fn finish_hermitian(
    system: Assembled<c64>,
    layouts: &[AxisLayout; 2],
    tm: &mut LscmTimings,
) -> Result<(Vec<[f64; 2]>, f64)> {
    let (z, kappa) = system.solve(tm)?;
    let slots = &layouts[0].slots;
    let fixed = |k: u32| fixed_value(layouts, k);
    let clock = Instant::now();
    let uv = (0..slots.len())
        .map(|v| match slots[v] {
            Slot::Free(k) => [z[k as usize].re, z[k as usize].im],
            Slot::Fixed(f) => [fixed(f).re, fixed(f).im],
            Slot::Unused => [0.0, 0.0],
        })
        .collect();
    tm.finish = clock.elapsed().as_secs_f64();
    Ok((uv, kappa))
}

/// Σ of the signed uv areas of all faces.
pub fn signed_area(mesh: &Mesh, uv: &[[f64; 2]]) -> f64 {
    let tris = mesh.triangles();
    crate::linalg::deterministic_sum(tris.len(), |t| uv_signed_area(&tris[t], uv))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate;

    fn solve(
        geometry: &FaceGeometry,
        topology: &Topology,
        triangles: &[[u32; 3]],
        layouts: &[AxisLayout; 2],
        weighting: LscmWeighting,
        vertex_order: Option<&[u32]>,
        tm: &mut LscmTimings,
    ) -> Result<Vec<[f64; 2]>> {
        let system = assemble_real(
            geometry,
            topology,
            triangles,
            layouts,
            weighting,
            vertex_order,
            tm,
        );
        finish_real(system, layouts, tm).map(|r| r.0)
    }

    fn solve_hermitian(
        geometry: &FaceGeometry,
        topology: &Topology,
        triangles: &[[u32; 3]],
        layouts: &[AxisLayout; 2],
        vertex_order: Option<&[u32]>,
        tm: &mut LscmTimings,
    ) -> Result<Vec<[f64; 2]>> {
        let system = assemble_hermitian(geometry, topology, triangles, layouts, vertex_order, tm);
        finish_hermitian(system, layouts, tm).map(|r| r.0)
    }

    #[test]
    fn hermitian_and_real_systems_agree() {
        let mesh = generate::noisy(&generate::saddle(12, 1.0, 0.8), 0.01, 7);
        let geometry = FaceGeometry::new(&mesh);
        let topology = Topology::new(&mesh);
        let c = Constraints::new();
        let pins = default_pins(&mesh, &topology, &c);
        let layouts = layouts_with(&topology, mesh.triangles(), &c, &pins[0]).unwrap();
        let tm = &mut LscmTimings::default();
        let vertices: Vec<u32> = (0..mesh.vertex_count() as u32).collect();
        let reversed: Vec<u32> = vertices.iter().rev().copied().collect();
        let (t, tris) = (&topology, mesh.triangles());
        let reference = solve_hermitian(&geometry, t, tris, &layouts, None, tm).unwrap();
        // Renumbered assemblies (unknowns in a given vertex order) solve the same system.
        for order in [None, Some(&vertices[..]), Some(&reversed[..])] {
            let a = solve_hermitian(&geometry, t, tris, &layouts, order, tm).unwrap();
            let b = solve(&geometry, t, tris, &layouts, LscmWeighting::Area, order, tm).unwrap();
            agree(&a, &b);
            agree(&a, &reference);
            assert!(signed_area(&mesh, &a) > 0.0);
        }
    }

    fn agree(a: &[[f64; 2]], b: &[[f64; 2]]) {
        let scale = a
            .iter()
            .map(|w| w[0].abs().max(w[1].abs()))
            .fold(0.0, f64::max);
        for (x, y) in a.iter().zip(b) {
            assert!((x[0] - y[0]).abs() < 1e-12 * scale && (x[1] - y[1]).abs() < 1e-12 * scale);
        }
    }
}
