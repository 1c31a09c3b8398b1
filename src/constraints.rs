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

    pub fn is_empty(&self) -> bool {
        self.pins.is_empty() && self.same_u.is_empty() && self.same_v.is_empty()
    }
}
