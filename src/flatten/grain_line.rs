//! The grain line: keeps the warp through the grain vertex on the grain while the
//! local–global iterations run.
//!
//! The objective is not invariant under rotations of the uv plane (which uv direction is
//! the warp matters), so without a constraint the iterations turn the draped net towards
//! the orientation the surface favours (3.1° on the shared hemisphere). The grain asks that
//! the warp yarn through the grain vertex start along the grain; the draped start makes
//! that yarn the geodesic along it (the compass construction's generator). This module
//! asks the same of the iterations: along that geodesic, for `GRAIN_LINE_NODES` chords
//! either way, v must not change in each face the geodesic crosses — `∂v/∂s = ∇v · τ = 0`, the continuous form of a same-v
//! yarn line for a curve that runs through faces rather than along edges.
//!
//! It enters as a quadratic penalty (the penalty method, e.g. Nocedal & Wright, "Numerical
//! Optimization", §17.1): per piece of the geodesic of length ℓ in face t, unit tangent τ,
//! `w (Σ_k v_k ∇φ_k·τ)²`, `w = GRAIN_LINE_WEIGHT · ℓ · h`, i.e. `GRAIN_LINE_WEIGHT` times
//! the face's own Laplacian stiffness along τ. Each term couples only the three vertices of
//! one face, so the v system keeps the sparsity of the Laplacian and is factored once, like
//! every other constraint; when u and v share their layout the term is a low-rank update
//! of the shared factor instead ([`GrainLine::on_slots`], `linalg::woodbury`). The loop
//! minimises the objective plus this term, which is part of the reported objective; both
//! steps still never increase the sum.

use super::drape::{self, Seed};
use crate::geometry::{dot3, norm3, sub3, FaceGeometry};
use crate::linalg::fixed_solve::Coupling;
use crate::linalg::Slot;
use crate::mesh::{Mesh, Topology};

/// Chords of the generator each way from the grain vertex that carry the penalty. One is
/// enough to hold the yarn through the grain vertex on the grain and leaves the rest of
/// the piece to the objective: measured against four (default options, grain along the
/// principal or natural axis), error_avg on the shared hemisphere 3.7e-4 against 7.1e-4,
/// cathead 1.8e-2 against 1.9e-2, the generated bodice 4.1e-6 against 4.4e-6, the yarn
/// through the seed within 0.001° of the grain either way; a longer line holds a strongly
/// curved piece to one geodesic across its width.
pub const GRAIN_LINE_NODES: usize = 1;

/// The penalty's stiffness relative to a face's own (see the module docs). Measured on the
/// hemisphere (grain along its principal axis, a four-chord line, the warp averaged over
/// the faces around the seed): 1e2 / 1e3 / 1e4 leave the warp 0.54° / 0.51° / 0.12° off
/// the grain at the seed (3.1° without), error_avg 6.2e-4 / 6.0e-4 / 5.7e-4.
pub const GRAIN_LINE_WEIGHT: f64 = 1e4;

/// Per face, the 3×3 quadratic form on the v of its corners that the grain line adds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GrainLine {
    /// Faces carrying a term, ascending, each once.
    faces: Vec<u32>,
    /// The form of `faces[k]`, row-major, symmetric.
    forms: Vec<[[f64; 3]; 3]>,
}

impl GrainLine {
    /// The grain line of `seed` on `mesh` (the solver's working mesh) with chord `h`, each
    /// way as far as the faces it enters have every corner `reached` (`#V`) by the net:
    /// beyond, the start's uv is the fill's, whose warp is not the generator (a start that
    /// is not the net at all passes every vertex as reached). Empty when no chord
    /// qualifies.
    pub fn new(
        mesh: &Mesh,
        topology: &Topology,
        geometry: &FaceGeometry,
        seed: &Seed,
        h: f64,
        reached: &[bool],
    ) -> GrainLine {
        let p = mesh.positions();
        let tris = mesh.triangles();
        let mut terms: Vec<(u32, [[f64; 3]; 3])> = Vec::new();
        for arm in drape::warp_generator(mesh, topology, geometry, seed, h, GRAIN_LINE_NODES) {
            for (face, a, b) in arm {
                let d = sub3(b, a);
                let l = norm3(d);
                let t = tris[face as usize];
                if !t.iter().all(|&v| reached[v as usize]) {
                    break;
                }
                let Some(c) = tangent_gradient(p, t, &geometry.grad[face as usize], d) else {
                    continue;
                };
                let w = GRAIN_LINE_WEIGHT * l * h;
                let form = std::array::from_fn(|i| std::array::from_fn(|j| w * c[i] * c[j]));
                terms.push((face, form));
            }
        }
        terms.sort_by_key(|&(f, _)| f);
        let mut line = GrainLine::default();
        for (f, form) in terms {
            if line.faces.last() == Some(&f) {
                let last = line.forms.last_mut().expect("a face has a form");
                for i in 0..3 {
                    for j in 0..3 {
                        last[i][j] += form[i][j];
                    }
                }
            } else {
                line.faces.push(f);
                line.forms.push(form);
            }
        }
        line
    }

    pub fn is_empty(&self) -> bool {
        self.faces.is_empty()
    }

    /// The faces carrying a term, ascending, each with its form on the v of its corners.
    pub fn terms(&self) -> impl Iterator<Item = (usize, &[[f64; 3]; 3])> {
        self.faces.iter().map(|&f| f as usize).zip(&self.forms)
    }

    /// The entry between corners `i` and `j` of face `t` (0 off the line).
    pub fn entry(&self, t: usize, i: usize, j: usize) -> f64 {
        match self.faces.binary_search(&(t as u32)) {
            Ok(k) => self.forms[k][i][j],
            Err(_) => 0.0,
        }
    }

    /// The penalty as a quadratic form on the slots of a v layout: the free slots it
    /// touches (`k`, in order of first appearance, faces ascending), its `k by k` matrix
    /// on them (row-major) and its couplings `(free slot, fixed slot, entry)` to the fixed
    /// slots (the right-hand side of the free slot loses entry times the fixed value), in
    /// face order. Corners on one slot (a yarn line) add into one unknown, as in the
    /// global step's assembly.
    pub fn on_slots(
        &self,
        triangles: &[[u32; 3]],
        slots: &[Slot],
    ) -> (Vec<u32>, Vec<f64>, Vec<Coupling>) {
        let mut free: Vec<u32> = Vec::new();
        for &f in &self.faces {
            for v in triangles[f as usize] {
                if let Slot::Free(i) = slots[v as usize] {
                    if !free.contains(&i) {
                        free.push(i);
                    }
                }
            }
        }
        let k = free.len();
        let index = |i: u32| free.iter().position(|&x| x == i).expect("a touched slot");
        let mut matrix = vec![0.0; k * k];
        let mut coupling = Vec::new();
        for (&f, form) in self.faces.iter().zip(&self.forms) {
            let t = triangles[f as usize];
            for a in 0..3 {
                for b in 0..3 {
                    match (slots[t[a] as usize], slots[t[b] as usize]) {
                        (Slot::Free(i), Slot::Free(j)) => {
                            matrix[index(i) * k + index(j)] += form[a][b]
                        }
                        (Slot::Free(i), Slot::Fixed(x)) => coupling.push((i, x, form[a][b])),
                        _ => {}
                    }
                }
            }
        }
        (free, matrix, coupling)
    }

    /// A line from its forms, faces ascending and distinct (for tests of its users).
    #[cfg(test)]
    pub(crate) fn from_forms(terms: Vec<(u32, [[f64; 3]; 3])>) -> GrainLine {
        assert!(terms.windows(2).all(|w| w[0].0 < w[1].0));
        let (faces, forms) = terms.into_iter().unzip();
        GrainLine { faces, forms }
    }

    /// The penalty of `uv` (`#V by 2`; only v is read), summed in face order.
    pub fn energy(&self, triangles: &[[u32; 3]], uv: &[[f64; 2]]) -> f64 {
        let mut e = 0.0;
        for (&f, m) in self.faces.iter().zip(&self.forms) {
            let v = triangles[f as usize].map(|k| uv[k as usize][1]);
            for i in 0..3 {
                for j in 0..3 {
                    e += v[i] * m[i][j] * v[j];
                }
            }
        }
        e
    }
}

/// `∇φ_k · τ` for the corners of face `t` and the chord `d` (projected onto the face's
/// plane, unit), in the face's local frame (corner 0 at the origin, corner 1 on +x).
fn tangent_gradient(
    p: &[[f64; 3]],
    t: [u32; 3],
    grad: &[[f64; 2]; 3],
    d: [f64; 3],
) -> Option<[f64; 3]> {
    let o = p[t[0] as usize];
    let e1 = sub3(p[t[1] as usize], o);
    let e2 = sub3(p[t[2] as usize], o);
    let t1 = e1.map(|x| x / norm3(e1));
    let y = sub3(e2, t1.map(|x| x * dot3(e2, t1)));
    let t2 = y.map(|x| x / norm3(y));
    let (x, y) = (dot3(d, t1), dot3(d, t2));
    let l = x.hypot(y);
    if !(l > 0.0 && l.is_finite()) {
        return None;
    }
    let tau = [x / l, y / l];
    Some(grad.map(|g| g[0] * tau[0] + g[1] * tau[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a planar unit right triangle, v = s·y has ∂v/∂x = 0: no penalty along x, and
    /// along y the penalty is w·s².
    #[test]
    fn the_form_measures_the_derivative_of_v_along_the_chord() {
        let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let grad = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
        let along_x = tangent_gradient(&p, [0, 1, 2], &grad, [0.3, 0.0, 0.0]).unwrap();
        let v = [0.0, 0.0, 2.0]; // v = 2y
        let dv: f64 = (0..3).map(|k| along_x[k] * v[k]).sum();
        assert_eq!(dv, 0.0);
        let along_y = tangent_gradient(&p, [0, 1, 2], &grad, [0.0, 0.5, 0.0]).unwrap();
        let dv: f64 = (0..3).map(|k| along_y[k] * v[k]).sum();
        assert!((dv - 2.0).abs() < 1e-15, "{dv}");
        // A chord off the face's plane is projected onto it.
        let tilted = tangent_gradient(&p, [0, 1, 2], &grad, [0.0, 0.5, 7.0]).unwrap();
        assert_eq!(tilted, along_y);
        assert!(tangent_gradient(&p, [0, 1, 2], &grad, [0.0, 0.0, 1.0]).is_none());
    }
}
