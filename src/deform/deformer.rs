//! The stateful deformer: the mesh, its uv domain and handles, the current positions, and
//! the local–global iteration over them (see the module docs of `deform`).

use super::bending::{self, Csr};
use super::colliders::{self, Collider};
use super::domain::{corner_uv_from_vertex_uv, Jacobian, UvDomain};
use super::dynamics::{self, Dynamics};
use super::global::{self, GlobalSystem};
use super::local;
use super::options::{DeformReport, DeformerOptions};
use crate::error::{Error, Result};
use crate::linalg::{deterministic_sum, Slot, CHUNK};
use crate::mesh::{validate_with, Mesh, ProblemKind, Topology};
use crate::metrics::FaceMetrics;
use crate::parallel::prelude::*;
use std::time::Instant;

/// A deformation in progress (see the module docs).
pub struct Deformer {
    mesh: Mesh,
    topology: Topology,
    domain: UvDomain,
    options: DeformerOptions,
    /// The uv-domain Laplacian, full symmetric (for the bending term and energy).
    laplacian: Csr,
    laplacian_upper: Vec<(u32, u32, f64)>,
    interior: Vec<bool>,
    /// Component of each vertex (smallest vertex of the component), u32::MAX if unused.
    component: Vec<u32>,
    /// Handles in the order given: (vertex, target).
    handles: Vec<(u32, [f64; 3])>,
    /// Index into `handles` per vertex.
    handle_of: Vec<Option<u32>>,
    colliders: Vec<Collider>,
    system: Option<GlobalSystem>,
    movable: Vec<bool>,
    x: Vec<[f64; 3]>,
    previous: Vec<[f64; 3]>,
    dynamics: Dynamics,
    targets: Vec<Jacobian>,
    face_energy: Vec<f64>,
    vertex_rhs: Vec<[f64; 3]>,
    mass: Vec<f64>,
    history: Vec<f64>,
    iterations: u32,
    factorizations: u32,
}

impl Deformer {
    /// A deformer for `mesh` (valid and manifold, any topology) with a per-vertex `uv`
    /// (`#V by 2`), starting at the mesh's positions.
    pub fn new(mesh: &Mesh, uv: &[[f64; 2]], options: &DeformerOptions) -> Result<Deformer> {
        let corner_uv = corner_uv_from_vertex_uv(mesh, uv)?;
        Deformer::with_corner_uv(mesh, &corner_uv, options)
    }

    /// A deformer with a uv per face corner (`#F` entries, corner k of face t in
    /// `corner_uv[t][k]`), e.g. a closed cylinder whose uv is cut open along a seam.
    pub fn with_corner_uv(
        mesh: &Mesh,
        corner_uv: &[[[f64; 2]; 3]],
        options: &DeformerOptions,
    ) -> Result<Deformer> {
        options.check()?;
        let topology = Topology::new(mesh);
        // Any topology is fine (a closed cylinder, several pieces); defects are not.
        if let Some(p) = validate_with(mesh, &topology)
            .problems
            .into_iter()
            .find(|p| {
                !matches!(
                    p.kind,
                    ProblemKind::NotDisk | ProblemKind::SeveralComponents
                )
            })
        {
            return Err(Error {
                kind: p.kind.error_kind(),
                message: p.message,
                vertex: p.vertex,
                face: p.face,
            });
        }
        let domain = UvDomain::new(mesh, corner_uv)?;
        let n = mesh.vertex_count();
        let laplacian_upper = domain.laplacian_triplets(mesh.triangles());
        let laplacian = Csr::from_upper(n, &laplacian_upper);
        let interior = (0..n as u32)
            .map(|v| topology.referenced[v as usize] && !topology.is_boundary_vertex(v))
            .collect();
        let component = components(n, mesh.triangles());
        let f = mesh.triangle_count();
        let mass = domain
            .lumped_area
            .iter()
            .map(|a| a * options.density)
            .collect();
        Ok(Deformer {
            x: mesh.positions().to_vec(),
            previous: mesh.positions().to_vec(),
            mesh: mesh.clone(),
            topology,
            domain,
            options: options.clone(),
            laplacian,
            laplacian_upper,
            interior,
            component,
            handles: Vec::new(),
            handle_of: vec![None; n],
            colliders: Vec::new(),
            system: None,
            movable: vec![false; n],
            dynamics: Dynamics::new(n),
            targets: vec![[[0.0; 3]; 2]; f],
            face_energy: vec![0.0; f],
            vertex_rhs: vec![[0.0; 3]; n],
            mass,
            history: Vec::new(),
            iterations: 0,
            factorizations: 0,
        })
    }

    /// Replaces the handles: each `(vertex, target)` pins `vertex` to `target` from the next
    /// iteration on. Refactors (once, at the next step) only when the set of handle
    /// vertices changes; the same vertices with new targets cost nothing. An empty list
    /// removes all handles.
    pub fn set_handles(&mut self, handles: &[(u32, [f64; 3])]) -> Result<()> {
        let n = self.mesh.vertex_count();
        let mut handle_of = vec![None; n];
        for (i, &(v, p)) in handles.iter().enumerate() {
            if v as usize >= n {
                return Err(Error::invalid_argument(format!(
                    "handle {i} names vertex {v}, but the mesh has {n} vertices"
                ))
                .at_vertex(v));
            }
            if !self.topology.referenced[v as usize] {
                return Err(Error::invalid_argument(format!(
                    "handle {i} names vertex {v}, which no face uses"
                ))
                .at_vertex(v));
            }
            if p.iter().any(|c| !c.is_finite()) {
                return Err(Error::invalid_argument(format!(
                    "the target of handle vertex {v} is not finite"
                ))
                .at_vertex(v));
            }
            if handle_of[v as usize].replace(i as u32).is_some() {
                return Err(Error::invalid_argument(format!(
                    "vertex {v} is given as a handle twice"
                ))
                .at_vertex(v));
            }
        }
        let same_set = handle_of
            .iter()
            .zip(&self.handle_of)
            .all(|(a, b)| a.is_some() == b.is_some());
        if !same_set {
            self.system = None;
        }
        self.handles = handles.to_vec();
        self.handle_of = handle_of;
        self.history.clear();
        Ok(())
    }

    /// Moves the target of an existing handle (no refactorisation).
    pub fn move_handle(&mut self, vertex: u32, target: [f64; 3]) -> Result<()> {
        let Some(i) = self.handle_of.get(vertex as usize).copied().flatten() else {
            return Err(Error::invalid_argument(format!(
                "vertex {vertex} is not a handle (set it with set_handles first)"
            ))
            .at_vertex(vertex));
        };
        if target.iter().any(|c| !c.is_finite()) {
            return Err(Error::invalid_argument(format!(
                "the target of handle vertex {vertex} is not finite"
            ))
            .at_vertex(vertex));
        }
        self.handles[i as usize].1 = target;
        self.history.clear();
        Ok(())
    }

    /// The handles as `(vertex, target)`, in the order given.
    pub fn handles(&self) -> &[(u32, [f64; 3])] {
        &self.handles
    }

    /// Replaces the options; refactors at the next step only when the matrix changes
    /// (shear or bending weight, time step, density).
    pub fn set_options(&mut self, options: &DeformerOptions) -> Result<()> {
        options.check()?;
        if !self.options.same_matrix(options) {
            self.system = None;
        }
        if options.density != self.options.density {
            for (m, a) in self.mass.iter_mut().zip(&self.domain.lumped_area) {
                *m = a * options.density;
            }
        }
        if options.dynamic() != self.options.dynamic() {
            self.dynamics.stop();
        }
        self.options = options.clone();
        self.history.clear();
        Ok(())
    }

    pub fn options(&self) -> &DeformerOptions {
        &self.options
    }

    /// Adds a collider (applied after every global step, in the order added).
    pub fn add_collider(&mut self, collider: Collider) {
        self.colliders.push(collider);
    }

    /// Removes all colliders.
    pub fn clear_colliders(&mut self) {
        self.colliders.clear();
    }

    pub fn colliders(&self) -> &[Collider] {
        &self.colliders
    }

    /// Replaces the current positions (`#V by 3`, finite) and zeroes the velocities.
    pub fn set_positions(&mut self, positions: &[[f64; 3]]) -> Result<()> {
        if positions.len() != self.x.len() {
            return Err(Error::invalid_argument(format!(
                "positions have {} rows, the mesh has {} vertices",
                positions.len(),
                self.x.len()
            )));
        }
        if let Some(v) = positions
            .iter()
            .position(|p| p.iter().any(|c| !c.is_finite()))
        {
            return Err(
                Error::invalid_argument(format!("position of vertex {v} is not finite"))
                    .at_vertex(v as u32),
            );
        }
        self.x.copy_from_slice(positions);
        self.dynamics.stop();
        self.history.clear();
        Ok(())
    }

    /// The current positions, `#V by 3` (original vertex order; vertices no face uses keep
    /// their input position).
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.x
    }

    /// The current velocities (`#V by 3`; zero without dynamics).
    pub fn velocities(&self) -> &[[f64; 3]] {
        &self.dynamics.velocity
    }

    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    pub fn domain(&self) -> &UvDomain {
        &self.domain
    }

    /// The objective of the positions after each local step since the last change of
    /// handles, options or positions; non-increasing without dynamics and colliders.
    pub fn objective_history(&self) -> &[f64] {
        &self.history
    }

    /// Iterations over the deformer's life.
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// How many times the global matrix was factored (for tests and benchmarks).
    pub fn factorizations(&self) -> u32 {
        self.factorizations
    }

    /// J_t of the current positions, `#F` entries.
    pub fn jacobians(&self) -> Vec<Jacobian> {
        let (tris, x) = (self.mesh.triangles(), &self.x);
        crate::parallel::install(|| {
            (0..tris.len())
                .into_par_iter()
                .map(|t| self.domain.jacobian(t, &tris[t], x))
                .collect()
        })
    }

    /// Per-face yarn stretch (‖J1‖, ‖J2‖) of the current positions, `#F by 2`.
    pub fn face_stretch(&self) -> Vec<[f64; 2]> {
        self.jacobians()
            .iter()
            .map(|j| [crate::geometry::norm3(j[0]), crate::geometry::norm3(j[1])])
            .collect()
    }

    /// Per-face shear angle |90° − angle(J1, J2)| in degrees, `#F` entries.
    pub fn shear_angles_deg(&self) -> Vec<f64> {
        self.face_metrics().iter().map(|m| m.shear_deg()).collect()
    }

    /// Per-face fabric measures of the current positions: stretch along u and v, yarn
    /// angle, Chebyshev error D²; `flipped` marks faces whose uv triangle is clockwise.
    pub fn face_metrics(&self) -> Vec<FaceMetrics> {
        let uv_flipped: Vec<bool> = self
            .domain
            .grad
            .iter()
            .map(|g| g[1][0] * g[2][1] - g[1][1] * g[2][0] < 0.0)
            .collect();
        self.jacobians()
            .iter()
            .zip(uv_flipped)
            .map(|(j, flipped)| {
                use crate::geometry::{cross3, dot3, norm3};
                let (n1, n2) = (norm3(j[0]), norm3(j[1]));
                FaceMetrics {
                    error: (n1 - 1.0).powi(2) + (n2 - 1.0).powi(2),
                    stretch_u: n1,
                    stretch_v: n2,
                    yarn_angle: norm3(cross3(j[0], j[1])).atan2(dot3(j[0], j[1])),
                    flipped,
                }
            })
            .collect()
    }

    /// Area-weighted mean of |‖J1‖ − 1| and |‖J2‖ − 1| over all faces.
    pub fn mean_stretch_error(&self) -> f64 {
        let s = self.face_stretch();
        let a = &self.domain.area;
        deterministic_sum(s.len(), |t| {
            a[t] * ((s[t][0] - 1.0).abs() + (s[t][1] - 1.0).abs())
        }) / (2.0 * self.domain.total_area)
    }

    /// Runs up to `k` iterations, fewer when the stop rule holds.
    pub fn step(&mut self, k: u32) -> Result<DeformReport> {
        let start = Instant::now();
        let mut report = DeformReport::default();
        for _ in 0..k {
            let (objective, change, pushed) = self.iterate()?;
            report.iterations += 1;
            report.objective = objective;
            report.change = change;
            report.pushed = pushed;
            if change < self.options.tolerance {
                report.converged = true;
                break;
            }
        }
        report.seconds = start.elapsed().as_secs_f64();
        Ok(report)
    }

    /// Iterates until the stop rule holds or `max_iterations` iterations have run.
    pub fn deform(&mut self) -> Result<DeformReport> {
        self.step(self.options.max_iterations)
    }

    /// The slots of the vertices for the current handles and options: handles fixed, one
    /// anchor per component without a handle when there is no inertia.
    fn slots(&self) -> Result<Vec<Slot>> {
        let n = self.x.len();
        let mut fixed: Vec<bool> = self.handle_of.iter().map(|h| h.is_some()).collect();
        if !self.options.dynamic() {
            let mut held = vec![false; n];
            for (v, &c) in self.component.iter().enumerate() {
                if c != u32::MAX && fixed[v] {
                    held[c as usize] = true;
                }
            }
            for (v, &c) in self.component.iter().enumerate() {
                if c as usize == v && !held[v] {
                    if self.options.gravity != [0.0; 3] {
                        return Err(Error::invalid_argument(format!(
                            "quasi-static gravity (time step 0) needs a handle on every \
                             piece: the piece of vertex {v} has none (add a handle or set a \
                             time step)"
                        ))
                        .at_vertex(v as u32));
                    }
                    fixed[v] = true; // anchor: stays where it is
                }
            }
        }
        let (mut free, mut fixed_count) = (0u32, 0u32);
        Ok((0..n)
            .map(|v| {
                if !self.topology.referenced[v] {
                    Slot::Unused
                } else if fixed[v] {
                    fixed_count += 1;
                    Slot::Fixed(fixed_count - 1)
                } else {
                    free += 1;
                    Slot::Free(free - 1)
                }
            })
            .collect())
    }

    fn build_system(&mut self) -> Result<()> {
        let slots = self.slots()?;
        let q = global::system_matrix(
            &self.laplacian_upper,
            &self.laplacian,
            &self.domain.lumped_area,
            &self.interior,
            &self.mass,
            &self.options,
        );
        self.movable = slots.iter().map(|s| matches!(s, Slot::Free(_))).collect();
        self.system = Some(GlobalSystem::new(slots, &q)?);
        self.factorizations += 1;
        Ok(())
    }

    /// The objective of the current positions with the current targets.
    fn objective(&self) -> f64 {
        let (a, e) = (&self.domain.area, &self.face_energy);
        let mut total = deterministic_sum(a.len(), |t| a[t] * e[t]);
        let o = &self.options;
        if o.bending_weight > 0.0 {
            total += o.bending_weight
                * bending::bending_energy(
                    &self.laplacian,
                    &self.domain.lumped_area,
                    &self.interior,
                    &self.x,
                );
        }
        if o.dynamic() || o.gravity != [0.0; 3] {
            let predicted = o.dynamic().then_some(&self.dynamics.predicted[..]);
            total += dynamics::force_energy(&self.mass, &self.x, o.time_step, o.gravity, predicted);
        }
        if total.is_finite() {
            total
        } else {
            f64::INFINITY
        }
    }

    /// One local–global iteration; returns (objective, change, vertices pushed).
    fn iterate(&mut self) -> Result<(f64, f64, u32)> {
        if self.system.is_none() {
            self.build_system()?;
        }
        let o = self.options.clone();
        if o.dynamic() {
            self.dynamics.predict(&self.x, o.time_step, o.gravity);
        }
        local::local_step(
            &self.domain,
            self.mesh.triangles(),
            &self.x,
            o.shear_weight,
            &mut self.targets,
            &mut self.face_energy,
        );
        let objective = self.objective();
        self.history.push(objective);
        global::gather_rhs(
            &self.topology,
            &self.domain,
            &self.targets,
            &self.mass,
            &self.dynamics.predicted,
            &self.options,
            &mut self.vertex_rhs,
        );
        self.previous.copy_from_slice(&self.x);
        for &(v, p) in &self.handles {
            self.x[v as usize] = p;
        }
        let system = self.system.as_mut().expect("built above");
        if let Err(e) = system.solve(&self.vertex_rhs, &mut self.x) {
            self.x.copy_from_slice(&self.previous);
            return Err(e);
        }
        let pushed = colliders::push_out_all(
            &self.colliders,
            &mut self.x,
            &self.movable,
            o.collision_margin,
        );
        if o.dynamic() {
            self.dynamics
                .update_velocity(&self.previous, &self.x, o.time_step, o.damping);
        }
        self.iterations += 1;
        let (x, prev) = (&self.x, &self.previous);
        let max_sq = crate::parallel::install(|| {
            x.par_chunks(CHUNK)
                .zip(prev.par_chunks(CHUNK))
                .map(|(a, b)| {
                    a.iter()
                        .zip(b)
                        .map(|(p, q)| {
                            let d = crate::geometry::sub3(*p, *q);
                            crate::geometry::dot3(d, d)
                        })
                        .fold(0.0, f64::max)
                })
                .reduce(|| 0.0, f64::max)
        });
        let change = max_sq.sqrt() / self.domain.total_area.sqrt();
        Ok((objective, change, pushed))
    }
}

/// Component of each vertex through shared faces, named by its smallest vertex;
/// `u32::MAX` for vertices no face uses.
fn components(n: usize, triangles: &[[u32; 3]]) -> Vec<u32> {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn find(p: &mut [u32], mut x: u32) -> u32 {
        while p[x as usize] != x {
            p[x as usize] = p[p[x as usize] as usize];
            x = p[x as usize];
        }
        x
    }
    let mut used = vec![false; n];
    for t in triangles {
        for k in 0..3 {
            used[t[k] as usize] = true;
            let (a, b) = (find(&mut parent, t[k]), find(&mut parent, t[(k + 1) % 3]));
            let (lo, hi) = (a.min(b), a.max(b));
            parent[hi as usize] = lo;
        }
    }
    (0..n as u32)
        .map(|v| {
            if used[v as usize] {
                find(&mut parent, v)
            } else {
                u32::MAX
            }
        })
        .collect()
}
