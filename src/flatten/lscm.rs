//! Least-squares conformal maps (Lévy et al. 2002): the start of every iterative method.
//!
//! Minimises Σ_t w_t ((u_x − v_y)² + (u_y + v_x)²) over uv (`#V by 2`), w_t = A_t
//! (textbook, area-weighted) or A_t² (CGAL's weighting). Without user pins two far-apart
//! boundary vertices are pinned at their edge-path distance and the result is scaled so the
//! uv area equals the 3-D area (true scale). With user pins they fix placement and scale;
//! a single user pin gets the farthest boundary vertex as a second pin along +u. Yarn
//! lines are eliminated as in the global step, so the start already satisfies them.
//! Precondition: a validated disk mesh.

use super::layout::{apply_coupling, AxisLayout, ReducedAssembly, Slot};
use super::pins::{far_boundary_pair, farthest_boundary_vertex};
use crate::constraints::Constraints;
use crate::error::{Error, ErrorKind, Result};
use crate::geometry::{uv_signed_area, FaceGeometry};
use crate::linalg::SparseCholesky;
use crate::mesh::{Mesh, Topology};
use faer::c64;

/// How LSCM weights each face's conformal energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LscmWeighting {
    /// w_t = A_t: the conformal energy integrated over the surface (textbook LSCM).
    #[default]
    Area,
    /// w_t = A_t², as CGAL's `LSCM_parameterizer_3` assembles it.
    AreaSquared,
}

/// Computes the LSCM flattening of `mesh` honouring `constraints`.
pub fn lscm(
    mesh: &Mesh,
    geometry: &FaceGeometry,
    topology: &Topology,
    constraints: &Constraints,
    weighting: LscmWeighting,
) -> Result<Vec<[f64; 2]>> {
    let pins = default_pins(mesh, topology, constraints);
    let layouts = match pins
        .iter()
        .find_map(|p| layouts_with(topology, constraints, p).ok())
    {
        Some(l) => l,
        None => layouts_with(topology, constraints, &pins[0])?,
    };
    let hermitian = weighting == LscmWeighting::Area && layouts[0].slots == layouts[1].slots;
    let mut uv = if hermitian {
        solve_hermitian(geometry, mesh.triangles(), &layouts)?
    } else {
        solve(geometry, mesh.triangles(), &layouts, weighting)?
    };
    let uv_area = signed_area(mesh, &uv);
    if !(uv_area > 0.0) {
        return Err(Error::solve_failed(format!(
            "LSCM produced a degenerate or inverted flattening (uv area {uv_area:e})"
        )));
    }
    if constraints.pins().is_empty() {
        let s = (geometry.total_area / uv_area).sqrt();
        uv.iter_mut().for_each(|w| *w = [w[0] * s, w[1] * s]);
    }
    Ok(uv)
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
    Ok([lu, lv])
}

/// The real coupled system over (u, v): any weighting, any yarn lines.
fn solve(
    geometry: &FaceGeometry,
    triangles: &[[u32; 3]],
    layouts: &[AxisLayout; 2],
    weighting: LscmWeighting,
) -> Result<Vec<[f64; 2]>> {
    let nu = layouts[0].free_count as u32;
    let mut asm = ReducedAssembly::new([&layouts[0], &layouts[1]], [0, nu], triangles.len() * 21);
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
                    asm.add((0, tri[i]), (0, tri[j]), l);
                    asm.add((1, tri[i]), (1, tri[j]), l);
                }
                let k = w * (g[i][1] * g[j][0] - g[i][0] * g[j][1]);
                if k != 0.0 {
                    asm.add((0, tri[i]), (1, tri[j]), k);
                }
            }
        }
    }
    let n = layouts[0].free_count + layouts[1].free_count;
    let mut x = vec![0.0; n];
    apply_coupling(&mut x, &asm.coupling, [&layouts[0], &layouts[1]]);
    let mut chol = SparseCholesky::factor(n, asm.upper, 1)?;
    chol.solve_in_place(&mut x, 1)?;
    let (xu, xv) = x.split_at(nu as usize);
    let uv = (0..layouts[0].slots.len())
        .map(|v| {
            [
                layouts[0].value(v, xu).unwrap_or(0.0),
                layouts[1].value(v, xv).unwrap_or(0.0),
            ]
        })
        .collect();
    Ok(uv)
}

/// The same minimisation as one complex Hermitian system in z = u + iv, half the unknowns
/// and a quarter of the entries of the real one: E = zᴴ H z with H = L − iK, L the
/// cotangent Laplacian and K the antisymmetric area coupling (non-zero on boundary edges
/// only). Requires u and v to share their slots (pins only, no yarn lines).
fn solve_hermitian(
    geometry: &FaceGeometry,
    triangles: &[[u32; 3]],
    layouts: &[AxisLayout; 2],
) -> Result<Vec<[f64; 2]>> {
    let slots = &layouts[0].slots;
    let fixed = |k: u32| {
        c64::new(
            layouts[0].fixed_values[k as usize],
            layouts[1].fixed_values[k as usize],
        )
    };
    let n = layouts[0].free_count;
    let mut rhs = vec![c64::new(0.0, 0.0); n];
    let mut upper = Vec::with_capacity(triangles.len() * 6);
    for (t, tri) in triangles.iter().enumerate() {
        let w = geometry.area[t];
        let g = &geometry.grad[t];
        for i in 0..3 {
            for j in i..3 {
                let l = w * (g[i][0] * g[j][0] + g[i][1] * g[j][1]);
                let k = w * (g[i][1] * g[j][0] - g[i][0] * g[j][1]);
                // H[a][b] for a = tri[i], b = tri[j]; H[b][a] is its conjugate.
                let h_ab = c64::new(l, -k);
                match (slots[tri[i] as usize], slots[tri[j] as usize]) {
                    (Slot::Free(a), Slot::Free(b)) if a <= b => upper.push((a, b, h_ab)),
                    (Slot::Free(a), Slot::Free(b)) => upper.push((b, a, h_ab.conj())),
                    (Slot::Free(a), Slot::Fixed(f)) if i != j => rhs[a as usize] -= h_ab * fixed(f),
                    (Slot::Fixed(f), Slot::Free(b)) if i != j => {
                        rhs[b as usize] -= h_ab.conj() * fixed(f)
                    }
                    _ => {}
                }
            }
        }
    }
    let mut chol = SparseCholesky::<c64>::factor(n, upper, 1)?;
    chol.solve_in_place(&mut rhs, 1)?;
    let uv = (0..slots.len())
        .map(|v| match slots[v] {
            Slot::Free(k) => [rhs[k as usize].re, rhs[k as usize].im],
            Slot::Fixed(f) => [fixed(f).re, fixed(f).im],
            Slot::Unused => [0.0, 0.0],
        })
        .collect();
    Ok(uv)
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

    #[test]
    fn hermitian_and_real_systems_agree() {
        let mesh = generate::noisy(&generate::saddle(12, 1.0, 0.8), 0.01, 7);
        let geometry = FaceGeometry::new(&mesh);
        let topology = Topology::new(&mesh);
        let c = Constraints::new();
        let pins = default_pins(&mesh, &topology, &c);
        let layouts = layouts_with(&topology, &c, &pins[0]).unwrap();
        let a = solve_hermitian(&geometry, mesh.triangles(), &layouts).unwrap();
        let b = solve(&geometry, mesh.triangles(), &layouts, LscmWeighting::Area).unwrap();
        let scale = a
            .iter()
            .map(|w| w[0].abs().max(w[1].abs()))
            .fold(0.0, f64::max);
        for (x, y) in a.iter().zip(&b) {
            assert!((x[0] - y[0]).abs() < 1e-12 * scale && (x[1] - y[1]).abs() < 1e-12 * scale);
        }
        assert!(signed_area(&mesh, &a) > 0.0);
    }
}
