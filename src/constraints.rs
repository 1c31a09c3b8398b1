//! User constraints on a flattening (paper Sec. 4.3, Fig. 7): pinned uv positions and
//! yarn lines — sets of vertices that share their u ("same u") or their v ("same v").
//!
//! The set only records what was asked; it is checked against a mesh (indices, and
//! contradictions such as a vertex pinned twice to different places) when a solver is
//! built, and eliminated from the linear systems by substitution (see `flatten::global`).

/// Pins and yarn lines. Vertex indices refer to the mesh the set is used with.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Constraints {
    pub(crate) pins: Vec<(u32, [f64; 2])>,
    pub(crate) same_u: Vec<Vec<u32>>,
    pub(crate) same_v: Vec<Vec<u32>>,
    pub(crate) grain: Option<Grain>,
    pub(crate) grain_curve: Option<Vec<u32>>,
}

/// The requested grain: the warp runs along `direction` (projected onto the surface) at
/// `at_vertex`, or at the vertex nearest the area centroid when `None`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grain {
    pub direction: [f64; 3],
    pub at_vertex: Option<u32>,
}

impl Constraints {
    /// An empty set: the flattening is then free up to a translation.
    pub fn new() -> Self {
        Self::default()
    }

    /// Pins vertex `vertex` at `(u, v)`.
    pub fn pin_uv(&mut self, vertex: u32, u: f64, v: f64) -> &mut Self {
        self.pins.push((vertex, [u, v]));
        self
    }

    /// All `vertices` share one u coordinate (they lie on one yarn running along v).
    pub fn same_u(&mut self, vertices: &[u32]) -> &mut Self {
        self.same_u.push(vertices.to_vec());
        self
    }

    /// All `vertices` share one v coordinate (they lie on one yarn running along u).
    pub fn same_v(&mut self, vertices: &[u32]) -> &mut Self {
        self.same_v.push(vertices.to_vec());
        self
    }

    /// The pins, in the order given.
    pub fn pins(&self) -> &[(u32, [f64; 2])] {
        &self.pins
    }

    /// The same-u lines (axis 0) or same-v lines (axis 1).
    pub fn lines(&self, axis: usize) -> &[Vec<u32>] {
        if axis == 0 {
            &self.same_u
        } else {
            &self.same_v
        }
    }

    /// No pins, no yarn lines, no grain and no grain curve.
    pub fn is_empty(&self) -> bool {
        self.pins.is_empty()
            && self.same_u.is_empty()
            && self.same_v.is_empty()
            && self.grain.is_none()
            && self.grain_curve.is_none()
    }

    /// Sets the grain: the warp yarn through `at_vertex` (default: the vertex nearest the
    /// area centroid) runs along `direction` projected onto the surface there, u increasing
    /// along it. The solver then starts from a draped net (see `Solver::init_drape`).
    /// Checked when a solver is built: a zero or non-finite direction, one along the
    /// surface normal, or a vertex out of range is an `InvalidArgument`.
    pub fn set_grain(&mut self, direction: [f64; 3], at_vertex: Option<u32>) -> &mut Self {
        self.grain = Some(Grain {
            direction,
            at_vertex,
        });
        self
    }

    /// Sets the grain curve: an edge path of vertices that is one warp yarn (it also gets
    /// a same-v line), e.g. the centre front. With a grain direction too, u increases
    /// along the direction; without one, along the path's order. Checked when a solver is
    /// built: fewer than two vertices, a vertex out of range or repeated, or consecutive
    /// vertices sharing no edge is an `InvalidArgument`.
    pub fn set_grain_curve(&mut self, vertices: &[u32]) -> &mut Self {
        self.grain_curve = Some(vertices.to_vec());
        self
    }

    /// Removes the grain and the grain curve.
    pub fn clear_grain(&mut self) -> &mut Self {
        self.grain = None;
        self.grain_curve = None;
        self
    }

    /// The grain, if set.
    pub fn grain(&self) -> Option<Grain> {
        self.grain
    }

    /// The grain curve, if set.
    pub fn grain_curve(&self) -> Option<&[u32]> {
        self.grain_curve.as_deref()
    }
}
