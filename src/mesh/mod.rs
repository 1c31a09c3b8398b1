//! Triangle meshes: storage, construction from flat arrays and files, validation and topology.
//!
//! A [`Mesh`] holds `#V by 3` f64 positions and `#F by 3` u32 corner indices. Construction
//! refuses only what makes the arrays unusable (empty, index out of range, non-finite
//! coordinates); everything topological (degenerate, duplicate, non-manifold, orientation,
//! disk-ness, components) is reported by [`validate`] and enforced by the solvers.

mod cut;
pub(crate) mod heap;
mod topology;
mod validate;

pub use cut::{
    cut_along, cut_to_disk, cut_to_disk_along, parse_seams, CutMesh, Seam, SeamEdge, SeamOrigin,
};
pub use topology::Topology;
pub use validate::{validate, validate_with, Problem, ProblemKind, ValidationReport};

use crate::error::{Error, Result};
use std::path::Path;

/// Most vertices a mesh may have: vertex ids are u32.
pub const MAX_VERTICES: usize = u32::MAX as usize;
/// Most triangles a mesh may have: corner ids 3 t + k are u32.
pub const MAX_TRIANGLES: usize = (u32::MAX / 3) as usize;

/// A triangle mesh: positions `#V by 3`, triangles `#F by 3` (counter-clockwise corners
/// define the outward normal).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Builds a mesh, refusing an empty mesh, an index out of range or a non-finite
    /// coordinate (the error names the face or vertex).
    pub fn new(positions: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Result<Mesh> {
        validate::check_arrays(&positions, &triangles)?;
        Ok(Mesh {
            positions,
            triangles,
        })
    }

    /// Builds a mesh from flat arrays: `positions.len() == 3 * #V`, `triangles.len() == 3 * #F`.
    pub fn from_flat(positions: &[f64], triangles: &[u32]) -> Result<Mesh> {
        if positions.len() % 3 != 0 || triangles.len() % 3 != 0 {
            return Err(Error::invalid_argument(format!(
                "flat arrays must hold whole rows: {} position values and {} triangle indices \
                 are not multiples of 3",
                positions.len(),
                triangles.len()
            )));
        }
        // The copies are the size of the caller's arrays: allocated fallibly (an out-of-memory
        // error, not an abort).
        let p = crate::fallible::try_collect(
            positions.len() / 3,
            positions.chunks_exact(3).map(|c| [c[0], c[1], c[2]]),
            "the copy of the mesh positions",
        )?;
        let t = crate::fallible::try_collect(
            triangles.len() / 3,
            triangles.chunks_exact(3).map(|c| [c[0], c[1], c[2]]),
            "the copy of the mesh triangles",
        )?;
        Mesh::new(p, t)
    }

    /// Reads an OBJ, OFF or STL file, chosen by extension (`.obj`, `.off`, `.stl`; anything
    /// else is tried as OBJ).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Mesh> {
        crate::io::read_mesh(path.as_ref())
    }

    /// Vertex positions, `#V by 3`.
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// Triangles, `#F by 3` vertex indices.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The validation report of this mesh (see [`validate`]).
    pub fn validate(&self) -> ValidationReport {
        validate(self)
    }
}
