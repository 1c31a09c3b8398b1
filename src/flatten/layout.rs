//! Elimination of constraints by substitution.
//!
//! Per axis (0 = u, 1 = v) every vertex gets a [`Slot`] (`linalg::fixed_solve`'s): a free
//! unknown, a fixed value, or unused (a vertex no face references). Vertices on one yarn line share a slot, pinned
//! vertices take a fixed slot, so the reduced systems stay symmetric positive definite and
//! u and v may end up with different matrices. [`Unknowns::assemble`] builds the reduced
//! upper triangle of a symmetric quadratic form over (axis, vertex) positions, plus the
//! couplings to fixed values that move to the right-hand side.

use crate::constraints::Constraints;
use crate::error::{Error, ErrorKind, Result};
use crate::linalg::{Scalar, Slot, UpperCsc};
use crate::parallel::prelude::*;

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
        for &c in &class {
            let c = c as usize;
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

/// Refuses constraints that force two distinct referenced vertices to one uv: both share
/// their u (one same-u class, or pins to the same u) and their v. Such a pair would
/// coincide in every flattening, collapsing the faces between them (one same-u and one
/// same-v line through the two ends of an edge is the simplest case). Only vertices named
/// by a constraint can share a coordinate with another, so only they are compared.
pub fn check_no_collapse(
    layouts: [&AxisLayout; 2],
    constraints: &Constraints,
    triangles: &[[u32; 3]],
) -> Result<()> {
    // A coordinate's identity: its free unknown, or the value it is fixed to.
    type Identity = (bool, u64);
    let identity = |axis: usize, v: u32| -> Option<Identity> {
        let l = layouts[axis];
        match l.slots[v as usize] {
            Slot::Free(i) => Some((false, i as u64)),
            // + 0.0 makes -0.0 and 0.0 one value.
            Slot::Fixed(f) => Some((true, (l.fixed_values[f as usize] + 0.0).to_bits())),
            Slot::Unused => None,
        }
    };
    let named = constraints
        .pins()
        .iter()
        .map(|p| p.0)
        .chain(constraints.lines(0).iter().flatten().copied())
        .chain(constraints.lines(1).iter().flatten().copied());
    let mut keys: Vec<(Identity, Identity, u32)> = named
        .filter_map(|v| Some((identity(0, v)?, identity(1, v)?, v)))
        .collect();
    keys.sort_unstable();
    keys.dedup();
    let Some(pair) = keys
        .windows(2)
        .find(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
    else {
        return Ok(());
    };
    let (a, b) = (pair[0].2, pair[1].2);
    let face = triangles
        .iter()
        .position(|t| t.contains(&a) && t.contains(&b));
    let collapse = match face {
        Some(f) => format!("; face {f}, which has both, would collapse"),
        None => String::new(),
    };
    Err(Error::new(
        ErrorKind::InvalidConstraints,
        format!(
            "conflicting constraints: vertices {a} and {b} are forced to the same u (same-u \
             line or pin) and the same v (same-v line or pin), so they would coincide in the \
             flattening{collapse}"
        ),
    )
    .at_vertex(a))
}

/// Refuses constraints under which a face cannot keep a positive orientation, which a
/// flattening that must not fold needs: a face whose three vertices are forced to one u
/// or one v (same-u or same-v line, or pins to one value) collapses to a segment, and a
/// face whose three vertices are all pinned (both coordinates) keeps the orientation of
/// its pins. Names the face and its vertices.
pub fn check_no_forced_fold(layouts: [&AxisLayout; 2], triangles: &[[u32; 3]]) -> Result<()> {
    let fixed = |axis: usize, v: u32| -> Option<f64> {
        let l = layouts[axis];
        match l.slots[v as usize] {
            Slot::Fixed(f) if l.anchor != Some(f) => Some(l.fixed_values[f as usize]),
            _ => None,
        }
    };
    for (f, t) in triangles.iter().enumerate() {
        for (axis, l) in layouts.iter().enumerate() {
            let same =
                t[1..]
                    .iter()
                    .all(|&v| match (l.slots[t[0] as usize], l.slots[v as usize]) {
                        (Slot::Free(a), Slot::Free(b)) => a == b,
                        (Slot::Fixed(a), Slot::Fixed(b)) => {
                            l.fixed_values[a as usize] == l.fixed_values[b as usize]
                        }
                        _ => false,
                    });
            if same {
                let a = axis_name(axis);
                return Err(Error::new(
                    ErrorKind::InvalidConstraints,
                    format!(
                        "conflicting constraints: the vertices {}, {} and {} of face {f} are \
                         forced to the same {a} (same-{a} line or pins), so the face would \
                         collapse",
                        t[0], t[1], t[2]
                    ),
                )
                .at_face(f as u32));
            }
        }
        let p: Option<Vec<[f64; 2]>> = t
            .iter()
            .map(|&v| Some([fixed(0, v)?, fixed(1, v)?]))
            .collect();
        if let Some(p) = p {
            let area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1])
                - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
            if area.is_nan() || area <= 0.0 {
                let how = if area < 0.0 { "inverted" } else { "collapsed" };
                return Err(Error::new(
                    ErrorKind::InvalidConstraints,
                    format!(
                        "the pins of vertices {}, {} and {} put face {f} {how} (its pinned                          corners run clockwise against the face's orientation, or lie on a                          line); a flattening that must not fold cannot honour them                          (--allow-overlap, or injective = false, accepts it)",
                        t[0], t[1], t[2]
                    ),
                )
                .at_face(f as u32));
            }
        }
    }
    Ok(())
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

/// The free unknowns of one or two axes, numbered axis after axis: unknown
/// `offset[a] + i` is `Free(i)` of `layouts[a]`; with the vertices that share each one
/// (one vertex each without yarn lines).
pub struct Unknowns<'a> {
    layouts: Vec<&'a AxisLayout>,
    offsets: Vec<u32>,
    /// CSR over unknowns: their vertices, ascending.
    ptr: Vec<u32>,
    vertices: Vec<u32>,
}

impl<'a> Unknowns<'a> {
    pub fn new(layouts: &[&'a AxisLayout]) -> Self {
        let mut offsets = vec![0u32];
        for l in layouts {
            offsets.push(offsets.last().unwrap() + l.free_count as u32);
        }
        let n = *offsets.last().unwrap() as usize;
        let mut ptr = vec![0u32; n + 1];
        for (l, &o) in layouts.iter().zip(&offsets) {
            for s in &l.slots {
                if let Slot::Free(i) = s {
                    ptr[(o + i) as usize + 1] += 1;
                }
            }
        }
        for j in 0..n {
            ptr[j + 1] += ptr[j];
        }
        let mut cursor = ptr.clone();
        let mut vertices = vec![0u32; ptr[n] as usize];
        for (l, &o) in layouts.iter().zip(&offsets) {
            for (v, s) in l.slots.iter().enumerate() {
                if let Slot::Free(i) = s {
                    let c = &mut cursor[(o + i) as usize];
                    vertices[*c as usize] = v as u32;
                    *c += 1;
                }
            }
        }
        Unknowns {
            layouts: layouts.to_vec(),
            offsets,
            ptr,
            vertices,
        }
    }

    /// Number of unknowns.
    pub fn len(&self) -> usize {
        self.ptr.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The vertices of unknown `u`, ascending.
    pub fn vertices(&self, u: usize) -> &[u32] {
        &self.vertices[self.ptr[u] as usize..self.ptr[u + 1] as usize]
    }

    /// The elimination order of the unknowns induced by an order of the vertices: per
    /// vertex in `vertex_order`, its unknown on each axis, each unknown at its first
    /// occurrence (so (u, v) of one vertex stay neighbours).
    pub fn order_from_vertices(&self, vertex_order: &[u32]) -> Vec<u32> {
        let n = self.len();
        let mut seen = vec![false; n];
        let mut order = Vec::with_capacity(n);
        for &v in vertex_order {
            for (l, &o) in self.layouts.iter().zip(&self.offsets) {
                if let Slot::Free(i) = l.slots[v as usize] {
                    let k = o + i;
                    if !seen[k as usize] {
                        seen[k as usize] = true;
                        order.push(k);
                    }
                }
            }
        }
        assert_eq!(order.len(), n, "the vertex order misses a vertex");
        order
    }

    /// Assembles the reduced upper triangle of a quadratic form given per face: its
    /// entry between position (axis, corner) `row` and `col` of face `t` is
    /// `entry(t, row, col)` (`None`: structurally zero). Positions on fixed slots become
    /// couplings `(unknown, axis, fixed slot, value)`, value the entry of the unknown's row
    /// and the fixed column: the right-hand side of `unknown` loses `value` times that
    /// fixed value.
    ///
    /// Gathered per column over the corners of its vertices (`corners(v)`: the corners
    /// `3 t + k` of vertex v, ascending), in parallel over fixed chunks of columns: every
    /// entry sums its face terms in ascending face order whatever the thread count.
    pub fn assemble<'c, T: Scalar>(
        &self,
        triangles: &[[u32; 3]],
        corners: impl Fn(u32) -> &'c [u32] + Sync,
        entry: impl Fn(usize, [usize; 2], [usize; 2]) -> Option<T> + Sync,
    ) -> (UpperCsc<T>, Vec<Coupling<T>>) {
        self.assemble_in_order(triangles, corners, entry, None)
    }

    /// [`assemble`](Self::assemble) with the unknowns renumbered: unknown `order[k]`
    /// becomes row and column `k` (so does the row of each coupling). With an order that
    /// keeps neighbours together (a fill-reducing one) consecutive columns touch the same
    /// faces, which on a badly numbered mesh halves the assembly time.
    pub fn assemble_in_order<'c, T: Scalar>(
        &self,
        triangles: &[[u32; 3]],
        corners: impl Fn(u32) -> &'c [u32] + Sync,
        entry: impl Fn(usize, [usize; 2], [usize; 2]) -> Option<T> + Sync,
        order: Option<&[u32]>,
    ) -> (UpperCsc<T>, Vec<Coupling<T>>) {
        let n = self.len();
        let rank: Vec<u32> = match order {
            Some(order) => {
                assert_eq!(order.len(), n);
                let mut rank = vec![0u32; n];
                for (k, &u) in order.iter().enumerate() {
                    rank[u as usize] = k as u32;
                }
                rank
            }
            None => Vec::new(),
        };
        let renumber = |u: u32| if rank.is_empty() { u } else { rank[u as usize] };
        type Piece<T> = (Vec<u32>, Vec<u32>, Vec<T>, Vec<Coupling<T>>);
        let pieces: Vec<Piece<T>> = crate::parallel::install(|| {
            (0..n.div_ceil(ASSEMBLY_CHUNK))
                .into_par_iter()
                .map(|chunk| {
                    let cols = chunk * ASSEMBLY_CHUNK..((chunk + 1) * ASSEMBLY_CHUNK).min(n);
                    let mut counts = Vec::with_capacity(cols.len());
                    let mut rows = Vec::with_capacity(cols.len() * 8);
                    let mut vals = Vec::with_capacity(cols.len() * 8);
                    let mut couplings = Vec::new();
                    let mut acc: Vec<(u32, T)> = Vec::with_capacity(32);
                    for c in cols {
                        let u = order.map_or(c, |o| o[c] as usize);
                        let a = self.offsets.partition_point(|&o| o as usize <= u) - 1;
                        acc.clear();
                        for &v in self.vertices(u) {
                            for &corner in corners(v) {
                                let (t, k) = ((corner / 3) as usize, (corner % 3) as usize);
                                for (i, &w) in triangles[t].iter().enumerate() {
                                    for (b, (l, &o)) in
                                        self.layouts.iter().zip(&self.offsets).enumerate()
                                    {
                                        let slot = l.slots[w as usize];
                                        let r = match slot {
                                            Slot::Free(s) => renumber(o + s),
                                            Slot::Fixed(_) => u32::MAX,
                                            Slot::Unused => continue,
                                        };
                                        if r != u32::MAX && r as usize > c {
                                            continue;
                                        }
                                        if let Slot::Fixed(f) = slot {
                                            // The entry of row c, column (fixed) (b, i).
                                            if let Some(x) = entry(t, [a, k], [b, i]) {
                                                couplings.push((c as u32, b as u8, f, x));
                                            }
                                            continue;
                                        }
                                        let Some(x) = entry(t, [b, i], [a, k]) else {
                                            continue;
                                        };
                                        if let Some(e) = acc.iter_mut().find(|e| e.0 == r) {
                                            e.1 += x;
                                        } else {
                                            acc.push((r, x));
                                        }
                                    }
                                }
                            }
                        }
                        acc.sort_unstable_by_key(|e| e.0);
                        counts.push(acc.len() as u32);
                        rows.extend(acc.iter().map(|e| e.0));
                        vals.extend(acc.iter().map(|e| e.1));
                    }
                    (counts, rows, vals, couplings)
                })
                .collect()
        });
        let nnz = pieces.iter().map(|p| p.1.len()).sum();
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0u32);
        let (mut row_idx, mut values) = (Vec::with_capacity(nnz), Vec::with_capacity(nnz));
        let mut couplings = Vec::new();
        for (counts, rows, vals, c) in pieces {
            for k in counts {
                col_ptr.push(col_ptr.last().unwrap() + k);
            }
            row_idx.extend_from_slice(&rows);
            values.extend_from_slice(&vals);
            couplings.extend_from_slice(&c);
        }
        (
            UpperCsc {
                n,
                col_ptr,
                row_idx,
                values,
            },
            couplings,
        )
    }
}

/// `(unknown, axis, fixed slot, value)`: the right-hand side of the unknown loses `value`
/// times that fixed value.
pub type Coupling<T> = (u32, u8, u32, T);

/// Columns per parallel work item of [`Unknowns::assemble`].
const ASSEMBLY_CHUNK: usize = 2048;

/// The corners `3 t + k` of every vertex, ascending (CSR over `vertex_count` vertices).
pub fn vertex_corners(vertex_count: usize, triangles: &[[u32; 3]]) -> (Vec<u32>, Vec<u32>) {
    let mut ptr = vec![0u32; vertex_count + 1];
    for t in triangles {
        for &v in t {
            ptr[v as usize + 1] += 1;
        }
    }
    for v in 0..vertex_count {
        ptr[v + 1] += ptr[v];
    }
    let mut cursor = ptr.clone();
    let mut corners = vec![0u32; triangles.len() * 3];
    for (t, tri) in triangles.iter().enumerate() {
        for (k, &v) in tri.iter().enumerate() {
            let c = &mut cursor[v as usize];
            corners[*c as usize] = (3 * t + k) as u32;
            *c += 1;
        }
    }
    (ptr, corners)
}
