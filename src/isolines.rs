//! Isolines of a flattening and the Chebyshev net they form (paper Fig. 4).
//!
//! Inputs: a [`Mesh`] (`#V by 3` positions, `#F by 3` triangles) and its flattening `uv`
//! (`#V by 2`, u = warp, v = weft, true scale). For a level c of one coordinate s (u or v)
//! the level set is intersected with every triangle and the pieces are chained across shared
//! edges into [`Isoline`]s: each a sequence of points in uv (`#P by 2`) and in 3D (`#P by 3`),
//! open (both ends on the boundary) or closed (a loop). Levels are c = k·h + offset for every
//! integer k whose level meets the piece (an offset beyond 2^20·h is first reduced modulo h,
//! see [`level_offset`]). The work is bounded: a spacing that would make more than
//! [`MAX_SEGMENTS`] segments (or net nodes) is refused.
//!
//! **Degenerate levels.** A vertex whose value equals the level counts as *above* it
//! (a consistent symbolic perturbation of the level downwards). Then every triangle holds at
//! most one segment, every crossed edge joins exactly two segments (one at the boundary), so
//! the chains never branch. A level through a vertex gives the vertex itself as the crossing
//! point (repeated copies are merged); a level equal to the smallest value on the piece gives
//! no line, and one that touches a local maximum at a single vertex gives a one-point loop,
//! which is dropped.
//!
//! **Exactness.** Every point has its level coordinate set to c exactly, lies on a mesh edge
//! (`edges[k]` with parameter `t[k]`: point = (1 − t)·p_a + t·p_b in uv and in 3D), hence on
//! the surface. Chains run with the larger values on their left in uv (for faces that are not
//! flipped): u-isolines run towards −v, v-isolines towards +u.
//!
//! **Net.** [`net`] finds the nodes where u = i·h + offset_u and v = j·h + offset_v (the
//! crossings of u-isoline i with v-level j, found along the u-isolines) and links consecutive
//! nodes along every u- and v-isoline: a quad Chebyshev net of `#N` nodes (uv `#N by 2`,
//! 3D `#N by 3`, integer labels `#N by 2`) and `#E by 2` edges.

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use std::collections::HashMap;

/// Which uv coordinate an isoline holds constant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// u = const: on the surface such a line follows a weft yarn (the direction J2).
    U,
    /// v = const: on the surface such a line follows a warp yarn (the direction J1).
    V,
}

impl Axis {
    /// 0 for u, 1 for v: the uv column the axis holds constant.
    pub fn index(self) -> usize {
        match self {
            Axis::U => 0,
            Axis::V => 1,
        }
    }

    /// "u" or "v".
    pub fn name(self) -> &'static str {
        match self {
            Axis::U => "u",
            Axis::V => "v",
        }
    }
}

/// One isoline: a chain of points on the surface where `axis` equals `level`.
#[derive(Debug, Clone, PartialEq)]
pub struct Isoline {
    /// The coordinate held constant.
    pub axis: Axis,
    /// The level index k: `level = k * spacing + offset`, with the offset as
    /// [`level_offset`] reduces it.
    pub k: i64,
    /// The level value (exactly the level coordinate of every point).
    pub level: f64,
    /// True for a loop (the last point connects back to the first; it is not repeated).
    pub closed: bool,
    /// Points in uv, `#P by 2`.
    pub uv: Vec<[f64; 2]>,
    /// Points in 3D, `#P by 3`.
    pub xyz: Vec<[f64; 3]>,
    /// The mesh edge `[a, b]` each point lies on, `#P by 2`.
    pub edges: Vec<[u32; 2]>,
    /// The parameter of each point on its edge: point = (1 − t)·p_a + t·p_b.
    pub t: Vec<f64>,
}

impl Isoline {
    /// The number of points.
    pub fn len(&self) -> usize {
        self.uv.len()
    }

    /// True when the line has no points (never for lines returned by [`isolines`]).
    pub fn is_empty(&self) -> bool {
        self.uv.is_empty()
    }

    /// The length on the surface (3D), including the closing segment of a loop.
    pub fn length_3d(&self) -> f64 {
        let n = self.xyz.len();
        let segments = if self.closed { n } else { n.saturating_sub(1) };
        (0..segments)
            .map(|i| dist3(self.xyz[i], self.xyz[(i + 1) % n]))
            .sum()
    }
}

/// The quad net of isoline crossings (see the module docs).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Net {
    /// Node positions in uv, `#N by 2`: exactly (i·h + offset_u, j·h + offset_v) up to the
    /// rounding of the interpolation along the u-isoline (v within ~1e-15 relative).
    pub uv: Vec<[f64; 2]>,
    /// Node positions on the surface, `#N by 3`.
    pub xyz: Vec<[f64; 3]>,
    /// Node labels `[i, j]`, `#N by 2`.
    pub ij: Vec<[i64; 2]>,
    /// Edges between neighbouring nodes along an isoline, `#E by 2` node indices.
    pub edges: Vec<[u32; 2]>,
}

fn dist3(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn check_inputs(mesh: &Mesh, uv: &[[f64; 2]], spacing: f64, offset: f64) -> Result<()> {
    if uv.len() != mesh.vertex_count() {
        return Err(Error::invalid_argument(format!(
            "uv has {} rows, the mesh has {} vertices",
            uv.len(),
            mesh.vertex_count()
        )));
    }
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(Error::invalid_argument(format!(
            "isoline spacing must be positive and finite, got {spacing}"
        )));
    }
    if !offset.is_finite() {
        return Err(Error::invalid_argument(format!(
            "isoline offset must be finite, got {offset}"
        )));
    }
    for tri in mesh.triangles() {
        for &v in tri {
            let w = uv[v as usize];
            if !(w[0].is_finite() && w[1].is_finite()) {
                return Err(Error::invalid_argument(format!(
                    "uv of vertex {v} is not finite ({}, {})",
                    w[0], w[1]
                ))
                .at_vertex(v));
            }
        }
    }
    Ok(())
}

/// The largest number of line segments one [`isolines`] call makes (each triangle a level
/// crosses holds one segment; a point costs 56 bytes, so this is about 0.6 GB of points),
/// and of nodes one [`net`] makes. A spacing that needs more is refused before any work.
pub const MAX_SEGMENTS: usize = 10_000_000;

/// Offsets up to this many spacings from 0 are used as given (so the levels and labels of
/// ordinary offsets are exactly k·h + offset); larger ones are reduced modulo the spacing.
const REDUCE_BEYOND: f64 = (1u64 << 20) as f64;

/// Values (and offsets) more than this many spacings from 0 are refused: near 2^40·h the
/// rounding of k·h + offset is already 2^-12·h, and growing.
const RESOLVED_WITHIN: f64 = (1u64 << 40) as f64;

/// The offset the levels k·spacing + offset actually use: `offset` itself when
/// |offset| <= 2^20·spacing, otherwise `offset.rem_euclid(spacing)`, in [0, spacing]. The
/// reduction describes the same set of levels (the remainder is exact; adding the spacing
/// to a negative one rounds once), only the labels k count from the reduced offset. For a
/// huge offset the level set is only as well defined as the offset's own float value: an
/// offset of 1e20 is a multiple of 16384 away from its neighbours, so its remainder modulo
/// a spacing of a few units is as good as arbitrary.
pub fn level_offset(spacing: f64, offset: f64) -> f64 {
    if offset.abs() <= REDUCE_BEYOND * spacing {
        offset
    } else {
        offset.rem_euclid(spacing)
    }
}

/// The (min, max) of `axis` over the corners of every face.
fn triangle_ranges(mesh: &Mesh, uv: &[[f64; 2]], axis: Axis) -> Vec<(f64, f64)> {
    let a = axis.index();
    mesh.triangles()
        .iter()
        .map(|tri| {
            let s = tri.map(|v| uv[v as usize][a]);
            (s[0].min(s[1]).min(s[2]), s[0].max(s[1]).max(s[2]))
        })
        .collect()
}

/// The range of `axis` over the vertices faces use.
fn value_range(ranges: &[(f64, f64)]) -> (f64, f64) {
    ranges
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |r, &(lo, hi)| {
            (r.0.min(lo), r.1.max(hi))
        })
}

/// Whether min, max and offset all lie within 2^40 spacings of 0, where consecutive levels
/// are distinct and the level index fits an i64 with room.
fn resolved(min: f64, max: f64, spacing: f64, offset: f64) -> bool {
    let magnitude = min.abs().max(max.abs()).max(offset.abs());
    magnitude / spacing <= RESOLVED_WITHIN
}

/// About how many levels lie in (lo, hi]: exact up to the rounding at the ends.
fn level_count(lo: f64, hi: f64, spacing: f64, offset: f64) -> f64 {
    (((hi - offset) / spacing).floor() - ((lo - offset) / spacing).floor()).max(0.0)
}

/// Calls `f` with every level index k with `min < k·spacing + offset <= max`, in order.
/// Nothing for a NaN or empty range, a spacing that is not positive, or values beyond the
/// resolved range (see [`level_indices`]).
fn for_each_level(min: f64, max: f64, spacing: f64, offset: f64, mut f: impl FnMut(i64)) {
    let usable = min <= max && spacing > 0.0 && resolved(min, max, spacing, offset);
    if !usable {
        return;
    }
    let mut k = ((min - offset) / spacing).floor() as i64 - 1;
    while k as f64 * spacing + offset <= max {
        let level = k as f64 * spacing + offset;
        if level > min {
            f(k);
        }
        k += 1;
    }
}

/// The level indices k with `min < k·h + offset <= max` (the levels that can give a line).
/// Empty when the range is empty or NaN, the spacing is not positive, or any of min, max
/// and offset lies more than 2^40 spacings from 0 (reduce a large offset first with
/// [`level_offset`]; [`isolines`] refuses such values). The caller bounds the length,
/// (max − min)/spacing + 1.
pub fn level_indices(min: f64, max: f64, spacing: f64, offset: f64) -> Vec<i64> {
    let mut out = Vec::new();
    for_each_level(min, max, spacing, offset, |k| out.push(k));
    out
}

/// A number for a message: plain for ordinary magnitudes, in e-notation for tiny or huge ones
/// (a spacing of 1e-300 is not 300 zeros, nor a count of 1e300 lines 300 digits).
fn num(x: f64) -> String {
    if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Refuses levels that cannot be computed: more than [`MAX_SEGMENTS`] segments, or values
/// too far from 0 for the spacing. `offset` is already reduced.
fn check_levels(ranges: &[(f64, f64)], axis: Axis, spacing: f64, offset: f64) -> Result<()> {
    let (min, max) = value_range(ranges);
    if min > max {
        return Ok(());
    }
    let name = axis.name();
    // Finite whenever the values are resolved (at most 2^41 levels per face).
    let segments: f64 = ranges
        .iter()
        .map(|&(lo, hi)| level_count(lo, hi, spacing, offset))
        .sum();
    if segments.is_finite() && segments > MAX_SEGMENTS as f64 {
        let lines = level_count(min, max, spacing, offset);
        return Err(Error::invalid_argument(format!(
            "isoline spacing {} is too fine for this piece: {name} from {min} to {max} would \
             make {} {name}-isolines with about {} segments, more than the limit of \
             {MAX_SEGMENTS} segments",
            num(spacing),
            num(lines),
            num(segments)
        )));
    }
    if !resolved(min, max, spacing, offset) {
        return Err(Error::invalid_argument(format!(
            "isoline spacing {} is too fine for {name} values from {min} to {max}: levels \
             more than 2^40 spacings from 0 are not resolved in double precision",
            num(spacing)
        )));
    }
    Ok(())
}

/// All isolines of `axis` at levels k·spacing + offset, ordered by k, then by the smallest
/// edge they cross. An offset beyond 2^20 spacings is first reduced modulo the spacing (see
/// [`level_offset`]; `k` and `level` of the lines then refer to the reduced offset).
/// Errors: `InvalidArgument` for a uv of the wrong length or non-finite, a spacing that is
/// not positive and finite, a non-finite offset, or a spacing too fine for the piece: more
/// than [`MAX_SEGMENTS`] segments, or values more than 2^40 spacings from 0.
pub fn isolines(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    axis: Axis,
    spacing: f64,
    offset: f64,
) -> Result<Vec<Isoline>> {
    check_inputs(mesh, uv, spacing, offset)?;
    let offset = level_offset(spacing, offset);
    let ranges = triangle_ranges(mesh, uv, axis);
    check_levels(&ranges, axis, spacing, offset)?;
    // (level, triangle) for every triangle a level crosses, by level then triangle: each
    // level visits only its own triangles, in mesh order as a scan of all would.
    let mut crossed: Vec<(i64, u32)> = Vec::new();
    for (t, &(lo, hi)) in ranges.iter().enumerate() {
        for_each_level(lo, hi, spacing, offset, |k| crossed.push((k, t as u32)));
    }
    crossed.sort_unstable();
    let triangles = mesh.triangles();
    let mut out = Vec::new();
    for group in crossed.chunk_by(|x, y| x.0 == y.0) {
        let k = group[0].0;
        let level = k as f64 * spacing + offset;
        let faces = group.iter().map(|&(_, t)| &triangles[t as usize]);
        out.extend(lines_at(mesh, uv, axis, level, k, faces));
    }
    Ok(out)
}

/// The isolines of `axis` at one `level` (labelled `k`). Preconditions as [`isolines`].
pub fn isolines_at(mesh: &Mesh, uv: &[[f64; 2]], axis: Axis, level: f64, k: i64) -> Vec<Isoline> {
    lines_at(mesh, uv, axis, level, k, mesh.triangles().iter())
}

/// The isolines at `level` through `faces` (every face the level crosses, in mesh order).
fn lines_at<'a>(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    axis: Axis,
    level: f64,
    k: i64,
    faces: impl Iterator<Item = &'a [u32; 3]>,
) -> Vec<Isoline> {
    let a = axis.index();
    let above = |v: u32| uv[v as usize][a] >= level;
    // Directed segments per triangle: from the crossing of the above->below edge to the
    // crossing of the below->above edge (walking the corners in order), so the values
    // above the level lie on the left.
    let mut next: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
    let mut has_incoming: HashMap<(u32, u32), bool> = HashMap::new();
    for tri in faces {
        let mut exit = None;
        let mut entry = None;
        for c in 0..3 {
            let (p, q) = (tri[c], tri[(c + 1) % 3]);
            match (above(p), above(q)) {
                (true, false) => exit = Some(key(p, q)),
                (false, true) => entry = Some(key(p, q)),
                _ => {}
            }
        }
        if let (Some(from), Some(to)) = (exit, entry) {
            next.insert(from, to);
            has_incoming.insert(to, true);
            has_incoming.entry(from).or_insert(false);
        }
    }
    let mut starts: Vec<(u32, u32)> = has_incoming
        .iter()
        .filter(|(_, &incoming)| !incoming)
        .map(|(&e, _)| e)
        .collect();
    starts.sort_unstable();
    let mut visited: HashMap<(u32, u32), bool> = HashMap::new();
    let mut chains = Vec::new();
    for start in starts {
        chains.push((walk(start, &next, &mut visited), false));
    }
    let mut rest: Vec<(u32, u32)> = next.keys().copied().collect();
    rest.sort_unstable();
    for start in rest {
        if !visited.contains_key(&start) {
            chains.push((walk(start, &next, &mut visited), true));
        }
    }
    chains
        .into_iter()
        .filter_map(|(edges, closed)| build_line(mesh, uv, axis, level, k, &edges, closed))
        .collect()
}

fn key(p: u32, q: u32) -> (u32, u32) {
    (p.min(q), p.max(q))
}

fn walk(
    start: (u32, u32),
    next: &HashMap<(u32, u32), (u32, u32)>,
    visited: &mut HashMap<(u32, u32), bool>,
) -> Vec<(u32, u32)> {
    let mut chain = vec![start];
    visited.insert(start, true);
    let mut at = start;
    while let Some(&n) = next.get(&at) {
        if visited.contains_key(&n) {
            break;
        }
        visited.insert(n, true);
        chain.push(n);
        at = n;
    }
    chain
}

/// The crossing of edge `(a, b)` with the level: the endpoint "below" is `p`, "above" is `q`,
/// so t = (level − s_p)/(s_q − s_p) ∈ (0, 1], and t = 1 exactly when s_q = level.
fn crossing(uv: &[[f64; 2]], a: usize, edge: (u32, u32), level: f64) -> ([u32; 2], f64) {
    let (e0, e1) = edge;
    let (p, q) = if uv[e0 as usize][a] >= level {
        (e1, e0)
    } else {
        (e0, e1)
    };
    let (sp, sq) = (uv[p as usize][a], uv[q as usize][a]);
    let t = ((level - sp) / (sq - sp)).clamp(0.0, 1.0);
    ([p, q], t)
}

fn lerp<const N: usize>(x: [f64; N], y: [f64; N], t: f64) -> [f64; N] {
    std::array::from_fn(|i| (1.0 - t) * x[i] + t * y[i])
}

fn build_line(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    axis: Axis,
    level: f64,
    k: i64,
    chain: &[(u32, u32)],
    closed: bool,
) -> Option<Isoline> {
    let a = axis.index();
    let p = mesh.positions();
    let mut line = Isoline {
        axis,
        k,
        level,
        closed,
        uv: Vec::with_capacity(chain.len()),
        xyz: Vec::with_capacity(chain.len()),
        edges: Vec::with_capacity(chain.len()),
        t: Vec::with_capacity(chain.len()),
    };
    for &edge in chain {
        let (e, t) = crossing(uv, a, edge, level);
        let mut w = lerp(uv[e[0] as usize], uv[e[1] as usize], t);
        w[a] = level;
        let x = lerp(p[e[0] as usize], p[e[1] as usize], t);
        if line.xyz.last() == Some(&x) {
            continue;
        }
        line.uv.push(w);
        line.xyz.push(x);
        line.edges.push(e);
        line.t.push(t);
    }
    if closed && line.len() > 1 && line.xyz.first() == line.xyz.last() {
        line.uv.pop();
        line.xyz.pop();
        line.edges.pop();
        line.t.pop();
    }
    if line.len() < 2 {
        return None;
    }
    if closed && line.len() < 3 {
        line.closed = false;
    }
    Some(line)
}

/// A node found along an isoline: its label, uv, 3D point and position along the line.
struct Crossing {
    ij: [i64; 2],
    uv: [f64; 2],
    xyz: [f64; 3],
}

/// The crossings of `line` with the levels of the other axis, in order along the line
/// (a point whose value equals a level counts as above it, as for the isolines).
fn crossings_along(line: &Isoline, spacing: f64, offset: f64) -> Vec<Crossing> {
    let b = 1 - line.axis.index();
    let n = line.len();
    let segments = if line.closed { n } else { n - 1 };
    let mut out = Vec::new();
    for s in 0..segments {
        let (i0, i1) = (s, (s + 1) % n);
        let (x0, x1) = (line.uv[i0][b], line.uv[i1][b]);
        let (lo, hi) = (x0.min(x1), x0.max(x1));
        // Levels c with lo < c <= hi are crossed (below at one end, above at the other).
        let mut ks = level_indices(lo, hi, spacing, offset);
        if x1 < x0 {
            ks.reverse();
        }
        for kk in ks {
            let c = kk as f64 * spacing + offset;
            let t = ((c - x0) / (x1 - x0)).clamp(0.0, 1.0);
            let mut w = lerp(line.uv[i0], line.uv[i1], t);
            w[b] = c;
            w[1 - b] = line.level;
            let ij = match line.axis {
                Axis::U => [line.k, kk],
                Axis::V => [kk, line.k],
            };
            out.push(Crossing {
                ij,
                uv: w,
                xyz: lerp(line.xyz[i0], line.xyz[i1], t),
            });
        }
    }
    out
}

/// Node lookup by label; several nodes may share a label where the flattening overlaps.
struct NodeIndex {
    by_label: HashMap<[i64; 2], Vec<u32>>,
    tolerance: f64,
}

impl NodeIndex {
    fn find_or_add(&mut self, net: &mut Net, c: &Crossing) -> u32 {
        let candidates = self.by_label.entry(c.ij).or_default();
        let best = candidates
            .iter()
            .map(|&n| (n, dist3(net.xyz[n as usize], c.xyz)))
            .min_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((n, d)) = best {
            if d <= self.tolerance {
                return n;
            }
        }
        let n = net.xyz.len() as u32;
        net.uv.push(c.uv);
        net.xyz.push(c.xyz);
        net.ij.push(c.ij);
        candidates.push(n);
        n
    }
}

/// The Chebyshev net of `uv` at spacing `spacing` with level offsets `offset_u`, `offset_v`
/// (see the module docs; each offset reduced as [`level_offset`] does, the labels i, j
/// count from the reduced offsets). Errors as [`isolines`], and `InvalidArgument` for a
/// spacing that would make more than [`MAX_SEGMENTS`] nodes.
pub fn net(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    spacing: f64,
    offset_u: f64,
    offset_v: f64,
) -> Result<Net> {
    check_inputs(mesh, uv, spacing, offset_u)?;
    check_inputs(mesh, uv, spacing, offset_v)?;
    // Refused before any line is made: the lines alone may be up to 2 × MAX_SEGMENTS.
    check_nodes(
        mesh,
        uv,
        spacing,
        [offset_u, offset_v].map(|o| level_offset(spacing, o)),
    )?;
    let u_lines = isolines(mesh, uv, Axis::U, spacing, offset_u)?;
    let v_lines = isolines(mesh, uv, Axis::V, spacing, offset_v)?;
    let (offset_u, offset_v) = (
        level_offset(spacing, offset_u),
        level_offset(spacing, offset_v),
    );
    let extent = mesh
        .positions()
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let mut index = NodeIndex {
        by_label: HashMap::new(),
        tolerance: 1e-9 * extent.max(spacing),
    };
    let mut net = Net::default();
    for (lines, other_offset) in [(&u_lines, offset_v), (&v_lines, offset_u)] {
        for line in lines.iter() {
            let nodes: Vec<u32> = crossings_along(line, spacing, other_offset)
                .iter()
                .map(|c| index.find_or_add(&mut net, c))
                .collect();
            link(&mut net, &nodes, line.closed);
        }
    }
    Ok(net)
}

/// Refuses a net of more than [`MAX_SEGMENTS`] nodes, estimated as the sum over faces of
/// (u-levels crossing it) × (v-levels crossing it). `offsets` are already reduced.
fn check_nodes(mesh: &Mesh, uv: &[[f64; 2]], spacing: f64, offsets: [f64; 2]) -> Result<()> {
    let [u, v] = [Axis::U, Axis::V].map(|axis| triangle_ranges(mesh, uv, axis));
    let nodes: f64 = u
        .iter()
        .zip(&v)
        .map(|(&(ulo, uhi), &(vlo, vhi))| {
            level_count(ulo, uhi, spacing, offsets[0]) * level_count(vlo, vhi, spacing, offsets[1])
        })
        .sum();
    if nodes > MAX_SEGMENTS as f64 {
        return Err(Error::invalid_argument(format!(
            "isoline spacing {} is too fine for a net of this piece: about {} nodes, more \
             than the limit of {MAX_SEGMENTS} nodes",
            num(spacing),
            num(nodes)
        )));
    }
    Ok(())
}

fn link(net: &mut Net, nodes: &[u32], closed: bool) {
    for w in nodes.windows(2) {
        if w[0] != w[1] {
            net.edges.push([w[0], w[1]]);
        }
    }
    if closed && nodes.len() > 2 && nodes[0] != nodes[nodes.len() - 1] {
        net.edges.push([nodes[nodes.len() - 1], nodes[0]]);
    }
}

/// The OBJ text of isolines in 3D (`v` points, one `l` line per isoline, a closed line
/// repeating its first index at the end; `g u` / `g v` groups; a comment with each level).
/// With `in_uv`, the points are written as (u, v, 0) instead.
pub fn isolines_obj(lines: &[Isoline], in_uv: bool) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# written by weft {}: {} isolines ({}), l = polylines",
        env!("CARGO_PKG_VERSION"),
        lines.len(),
        if in_uv { "uv, z = 0" } else { "3D" }
    );
    let mut base = 1usize;
    let mut group = None;
    for line in lines {
        if group != Some(line.axis) {
            let _ = writeln!(s, "g {}", line.axis.name());
            group = Some(line.axis);
        }
        let _ = writeln!(
            s,
            "# {} = {} (k = {}), {}",
            line.axis.name(),
            line.level,
            line.k,
            if line.closed { "closed" } else { "open" }
        );
        for (w, x) in line.uv.iter().zip(&line.xyz) {
            let p = if in_uv { [w[0], w[1], 0.0] } else { *x };
            let _ = writeln!(s, "v {} {} {}", p[0], p[1], p[2]);
        }
        s.push('l');
        for i in 0..line.len() {
            let _ = write!(s, " {}", base + i);
        }
        if line.closed {
            let _ = write!(s, " {base}");
        }
        s.push('\n');
        base += line.len();
    }
    s
}

/// The OBJ text of a net: `v` per node (3D, or (u, v, 0) with `in_uv`), `l a b` per edge.
pub fn net_obj(net: &Net, in_uv: bool) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# written by weft {}: Chebyshev net, {} nodes, {} edges",
        env!("CARGO_PKG_VERSION"),
        net.xyz.len(),
        net.edges.len()
    );
    for (w, x) in net.uv.iter().zip(&net.xyz) {
        let p = if in_uv { [w[0], w[1], 0.0] } else { *x };
        let _ = writeln!(s, "v {} {} {}", p[0], p[1], p[2]);
    }
    for e in &net.edges {
        let _ = writeln!(s, "l {} {}", e[0] + 1, e[1] + 1);
    }
    s
}
