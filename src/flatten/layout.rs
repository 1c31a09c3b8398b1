//! Elimination of constraints by substitution (DESIGN.md §2, "Constraints").
//!
//! Per axis (0 = u, 1 = v) every vertex gets a [`Slot`]: a free unknown, a fixed value, or
//! unused (a vertex no face references). Vertices on one yarn line share a slot, pinned
//! vertices take a fixed slot, so the reduced systems stay symmetric positive definite and
//! u and v may end up with different matrices. [`ReducedAssembly`] turns entries of a
//! symmetric quadratic form over (axis, vertex) positions into the reduced upper triangle
//! plus the couplings to fixed values that move to the right-hand side.

use crate::constraints::Constraints;
use crate::error::{Error, Result};

/// Where one coordinate of one vertex comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// Unknown number `i` of this axis.
    Free(u32),
    /// Fixed value number `i` of this axis.
    Fixed(u32),
    /// Not referenced by any face.
    Unused,
}

/// The slots of one axis and the values of its fixed slots.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisLayout {
    pub slots: Vec<Slot>,
    pub free_count: usize,
    pub fixed_values: Vec<f64>,
    /// The fixed slot that only removes the translation; it follows the current uv.
    pub anchor: Option<u32>,
}

impl AxisLayout {
    /// Builds the layout of `axis`. `extra_pins` are added to the user's pins (LSCM's two
    /// default pins); when the axis ends up with no fixed value, the class of `anchor`
    /// becomes a translation pin.
    pub fn new(
        axis: usize,
        referenced: &[bool],
        constraints: &Constraints,
        extra_pins: &[(u32, [f64; 2])],
        anchor: u32,
    ) -> Result<AxisLayout> {
        let n = referenced.len();
        let class = line_classes(n, constraints.lines(axis), axis)?;
        let mut class_value: Vec<Option<(f64, u32)>> = vec![None; n];
        for &(v, uv) in constraints.pins().iter().chain(extra_pins) {
            check_vertex(v, n, "pin")?;
            let value = uv[axis];
            if !value.is_finite() {
                return Err(Error::invalid_argument(format!(
                    "vertex {v} is pinned to a non-finite {}",
                    axis_name(axis)
                ))
                .at_vertex(v));
            }
            let c = class[v as usize] as usize;
            match class_value[c] {
                Some((old, by)) if old != value => {
                    return Err(contradiction(axis, v, value, by, old));
                }
                _ => class_value[c] = Some((value, v)),
            }
        }
        let mut used = vec![false; n];
        for v in 0..n {
            used[class[v] as usize] |= referenced[v];
        }
        let mut anchor_slot = None;
        if class_value.iter().all(|c| c.is_none()) {
            let c = class[anchor as usize] as usize;
            class_value[c] = Some((0.0, anchor));
            anchor_slot = Some(0);
        }
        let mut class_slot = vec![Slot::Unused; n];
        let (mut free, mut fixed_values) = (0u32, Vec::new());
        for v in 0..n {
            let c = class[v] as usize;
            if class_slot[c] != Slot::Unused || !(used[c] || class_value[c].is_some()) {
                continue;
            }
            class_slot[c] = match class_value[c] {
                Some((value, _)) => {
                    fixed_values.push(value);
                    Slot::Fixed(fixed_values.len() as u32 - 1)
                }
                None => {
                    free += 1;
                    Slot::Free(free - 1)
                }
            };
        }
        let slots = (0..n).map(|v| class_slot[class[v] as usize]).collect();
        Ok(AxisLayout {
            slots,
            free_count: free as usize,
            fixed_values,
            anchor: anchor_slot,
        })
    }

    /// Sets the anchor's fixed value to the current coordinate of its vertices (keeps the
    /// piece where it is; the energy does not depend on a translation).
    pub fn follow_anchor(&mut self, current: impl Fn(u32) -> f64) {
        if let Some(a) = self.anchor {
            if let Some(v) = self.slots.iter().position(|s| *s == Slot::Fixed(a)) {
                self.fixed_values[a as usize] = current(v as u32);
            }
        }
    }

    /// The coordinate of vertex `v` given the solved unknowns `x` of this axis.
    #[inline]
    pub fn value(&self, v: usize, x: &[f64]) -> Option<f64> {
        match self.slots[v] {
            Slot::Free(i) => Some(x[i as usize]),
            Slot::Fixed(i) => Some(self.fixed_values[i as usize]),
            Slot::Unused => None,
        }
    }
}

fn axis_name(axis: usize) -> &'static str {
    if axis == 0 {
        "u"
    } else {
        "v"
    }
}

fn check_vertex(v: u32, n: usize, what: &str) -> Result<()> {
    if (v as usize) < n {
        Ok(())
    } else {
        Err(Error::invalid_argument(format!(
            "{what} names vertex {v}, but the mesh has {n} vertices"
        ))
        .at_vertex(v))
    }
}

fn contradiction(axis: usize, v: u32, value: f64, by: u32, old: f64) -> Error {
    let a = axis_name(axis);
    let how = if by == v {
        format!("vertex {v} is pinned twice, to {a} = {old} and {a} = {value}")
    } else {
        format!(
            "contradictory constraints: vertex {v} is pinned to {a} = {value}, but it shares \
             {a} (same-{a} line) with vertex {by}, pinned to {a} = {old}"
        )
    };
    Error::invalid_argument(how).at_vertex(v)
}

/// Union-find over the yarn lines of one axis; returns each vertex's class (its smallest
/// member, so the result does not depend on the order lines were given).
fn line_classes(n: usize, lines: &[Vec<u32>], axis: usize) -> Result<Vec<u32>> {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn find(p: &mut [u32], mut x: u32) -> u32 {
        while p[x as usize] != x {
            p[x as usize] = p[p[x as usize] as usize];
            x = p[x as usize];
        }
        x
    }
    for line in lines {
        for &v in line {
            check_vertex(v, n, &format!("a same-{} line", axis_name(axis)))?;
        }
        for w in line.windows(2) {
            let (a, b) = (find(&mut parent, w[0]), find(&mut parent, w[1]));
            let (lo, hi) = (a.min(b), a.max(b));
            parent[hi as usize] = lo;
        }
    }
    Ok((0..n as u32).map(|v| find(&mut parent, v)).collect())
}

/// Builder of a reduced symmetric system over the free unknowns of one or two axes.
/// Unknown `Free(i)` of axis `a` gets the global index `offset[a] + i`.
pub struct ReducedAssembly<'a> {
    layouts: [&'a AxisLayout; 2],
    offset: [u32; 2],
    /// Upper triangle of the reduced matrix, `(row, col, value)`.
    pub upper: Vec<(u32, u32, f64)>,
    /// `rhs[unknown] -= weight * fixed_value(axis, slot)` for each `(unknown, axis, slot, weight)`.
    pub coupling: Vec<(u32, u8, u32, f64)>,
}

impl<'a> ReducedAssembly<'a> {
    /// `layouts[1]` only matters when positions of axis 1 are added.
    pub fn new(layouts: [&'a AxisLayout; 2], offset: [u32; 2], capacity: usize) -> Self {
        ReducedAssembly {
            layouts,
            offset,
            upper: Vec::with_capacity(capacity),
            coupling: Vec::new(),
        }
    }

    /// Adds `w` to the symmetric entries (i, j) and (j, i) of the full quadratic form,
    /// positions being (axis, vertex); `i == j` adds `w` once to the diagonal.
    pub fn add(&mut self, i: (usize, u32), j: (usize, u32), w: f64) {
        let si = self.layouts[i.0].slots[i.1 as usize];
        let sj = self.layouts[j.0].slots[j.1 as usize];
        let distinct = i != j;
        match (si, sj) {
            (Slot::Free(a), Slot::Free(b)) => {
                let (a, b) = (a + self.offset[i.0], b + self.offset[j.0]);
                if a == b {
                    self.upper.push((a, a, if distinct { 2.0 * w } else { w }));
                } else {
                    self.upper.push((a.min(b), a.max(b), w));
                }
            }
            (Slot::Free(a), Slot::Fixed(f)) if distinct => {
                self.coupling.push((a + self.offset[i.0], j.0 as u8, f, w))
            }
            (Slot::Fixed(f), Slot::Free(b)) if distinct => {
                self.coupling.push((b + self.offset[j.0], i.0 as u8, f, w))
            }
            _ => {}
        }
    }
}

/// Applies the couplings to a right-hand side.
pub fn apply_coupling(
    rhs: &mut [f64],
    coupling: &[(u32, u8, u32, f64)],
    layouts: [&AxisLayout; 2],
) {
    for &(row, axis, slot, w) in coupling {
        rhs[row as usize] -= w * layouts[axis as usize].fixed_values[slot as usize];
    }
}
