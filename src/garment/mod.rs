//! Garments: several pieces flattened together so that the two sides of every seam come
//! out with equal uv length (the garment does not pucker when sewn).
//!
//! - `description.rs`: the garment as JSON (pieces with their meshes, seams as vertex
//!   paths), read with serde; mesh paths are relative to the JSON file.
//! - `validate.rs`: the checks made before anything is solved, each refusal naming the
//!   seam, the piece and the vertex.
//! - `joint.rs`: the joint solve (per-piece Chebyshev local–global steps coupled by seam
//!   length targets).
//! - `shrinkage.rs`: the compensation of washing shrinkage in the cut pattern.
//! - `layout.rs`: the pieces side by side on one sheet, and the notches along the seams.
//! - `report.rs`: per seam its 3-D length and the uv length of each side.
//!
//! ```no_run
//! use weft::garment::{Garment, GarmentOptions};
//! let garment = Garment::from_json_file("bodice.json")?;
//! let solution = garment.solve(&GarmentOptions::default())?;
//! for seam in &solution.seams {
//!     println!("{}: {} vs {}", seam.name, seam.uv_length_a, seam.uv_length_b);
//! }
//! # Ok::<(), weft::Error>(())
//! ```

// Private: what a program uses is re-exported below (every public item is semver surface).
// `report` is public with `bench-internals` for the tests that measure seam sides with
// its `path_length`.
mod description;
mod joint;
mod layout;
#[cfg(feature = "bench-internals")]
pub mod report;
#[cfg(not(feature = "bench-internals"))]
mod report;
mod shrinkage;
mod validate;

pub use joint::{
    GarmentOptions, GarmentSolution, NewtonStop, PieceSolution, EXACT_PIECE, HANDOVER_DECREASE,
    HANDOVER_WINDOW, LAWSON_ROUNDS, NEWTON_ITERATIONS, NEWTON_WORK, PIECE_ERROR_RATIO,
};
pub use layout::{notches, sheet_layout, Notch};
pub use report::SeamReport;

use crate::constraints::Grain;
use crate::error::Result;
use crate::mesh::Mesh;

/// One piece of a garment: a disk-topology mesh, its grain and its fabric's shrinkage.
#[derive(Debug, Clone)]
pub struct GarmentPiece {
    /// Unique within the garment; also the stem of its output file (`NAME.obj`).
    pub name: String,
    pub mesh: Mesh,
    /// The grain as in `Constraints::set_grain` (None: no grain, LSCM start).
    pub grain: Option<Grain>,
    /// `[warp_pct, weft_pct]` for this piece (None: the garment's).
    pub shrinkage: Option<[f64; 2]>,
    /// The file the mesh was read from (garment files), else None.
    pub source: Option<std::path::PathBuf>,
}

/// One side of a seam: a vertex path along mesh edges of a piece, in sewing order.
#[derive(Debug, Clone, PartialEq)]
pub struct SeamSide {
    /// The piece's index in [`Garment::pieces`].
    pub piece: usize,
    /// 0-based vertices, consecutive ones sharing a boundary edge.
    pub vertices: Vec<u32>,
}

/// A seam: side `a` is sewn to side `b`, `a.vertices[0]` to `b.vertices[0]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Seam {
    /// Its name in reports and errors ("seam K" when none was given).
    pub name: String,
    pub a: SeamSide,
    pub b: SeamSide,
    /// Also match the points along the seam: the k-th edge of one side as long as the
    /// k-th of the other (both sides need the same vertex count), so notches placed at
    /// matching arc length line up. Without it only the total lengths match.
    pub match_points: bool,
}

/// Pieces and seams; build with [`Garment::add_piece`] / [`Garment::add_seam`] or read
/// with [`Garment::from_json_file`]. Checked as a whole by [`Garment::validate`], which
/// [`Garment::solve`] calls first.
#[derive(Debug, Clone, Default)]
pub struct Garment {
    pub pieces: Vec<GarmentPiece>,
    pub seams: Vec<Seam>,
    /// `[warp_pct, weft_pct]` for pieces without their own (default none: `[0, 0]`).
    pub shrinkage: [f64; 2],
}

impl Garment {
    /// An empty garment.
    pub fn new() -> Garment {
        Garment::default()
    }

    /// Adds a piece and returns its index. Names are checked by [`Garment::validate`].
    pub fn add_piece(&mut self, name: &str, mesh: Mesh, grain: Option<Grain>) -> usize {
        self.pieces.push(GarmentPiece {
            name: name.to_string(),
            mesh,
            grain,
            shrinkage: None,
            source: None,
        });
        self.pieces.len() - 1
    }

    /// Adds a seam between side `a` and side `b` (piece index, vertex path) and returns
    /// its index; it is named "seam K" (K its index).
    pub fn add_seam(
        &mut self,
        a: (usize, &[u32]),
        b: (usize, &[u32]),
        match_points: bool,
    ) -> usize {
        let k = self.seams.len();
        let side = |(piece, vertices): (usize, &[u32])| SeamSide {
            piece,
            vertices: vertices.to_vec(),
        };
        self.seams.push(Seam {
            name: format!("seam {k}"),
            a: side(a),
            b: side(b),
            match_points,
        });
        k
    }

    /// The index of the piece called `name`.
    pub fn piece_index(&self, name: &str) -> Option<usize> {
        self.pieces.iter().position(|p| p.name == name)
    }

    /// The shrinkage of piece `k`: its own, else the garment's.
    pub fn shrinkage_of(&self, k: usize) -> [f64; 2] {
        self.pieces[k].shrinkage.unwrap_or(self.shrinkage)
    }

    /// Checks the whole garment (see [`validate`]).
    pub fn validate(&self) -> Result<()> {
        validate::validate(self)
    }

    /// Validates, then flattens all pieces jointly (see [`joint`]).
    pub fn solve(&self, options: &GarmentOptions) -> Result<GarmentSolution> {
        self.validate()?;
        joint::solve(self, options)
    }
}
