//! Self-overlap of a flattened piece: the pairs of outline (boundary) edges that cross in uv.
//!
//! A cutting room can cut a piece only if its outline is a simple closed curve. Folded
//! faces are counted by the metrics (`flipped`); this module counts the other way a piece
//! overlaps itself: parts of the outline lying across each other in the plane (limbs on top
//! of each other, a frill wound past a full turn).
//!
//! Shapes: `uv` is `#V by 2`, triangles `#F by 3`, outline edges `#B by 2` (vertex indices,
//! in face orientation). The outline edges are the mesh edges used by exactly one face, in
//! the order of [`Topology::edges`] (sorted by smaller, then larger vertex), so the same
//! mesh gives the same edge numbers and the same first pair everywhere.
//!
//! The rule: two outline edges overlap when
//! - they share no vertex and their closed segments have a point in common: a proper
//!   crossing, an endpoint touching the other edge, coinciding endpoints, or a collinear
//!   overlap all count;
//! - they share a vertex and have more than that vertex in common: they are collinear and
//!   leave it in the same direction (the outline doubles back on itself). Meeting only at
//!   the shared vertex is how consecutive outline edges join and does not count, also at a
//!   pinched vertex where the outline passes twice.
//!
//! Edges with a non-finite uv coordinate are left out. All tests are exact: orientations
//! by Shewchuk's adaptive predicates (the `robust` crate), everything else by comparisons
//! of the input coordinates, so touching and collinear cases are decided exactly, with no
//! tolerance, for coordinates up to about 1e150 in magnitude (beyond, the predicate's
//! products overflow; the solver's uv is far inside that range).
//!
//! Cost: the edges are binned into a uniform grid whose cells are about one edge long
//! (coarsened until every edge sits in few cells), and only pairs sharing a cell are
//! tested, each pair in exactly one cell: O(#B) work plus the pairs that share a cell, for
//! outlines whose edges have similar lengths. Counting stops at [`MAX_COUNTED`] pairs (a
//! piece collapsed to a point would otherwise make every pair count, quadratic work).
//! Serial and deterministic.

use crate::error::Result;
use crate::mesh::{Mesh, Topology};
use robust::{orient2d, Coord};

/// Counting stops here: an outline with this many overlapping pairs is tangled beyond
/// repair, and the work of counting further grows with the square of the outline.
pub const MAX_COUNTED: u32 = 1 << 24;

/// The overlapping pairs of outline edges of a uv piece.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Overlaps {
    /// Pairs of outline edges that overlap (see the module docs), at most [`MAX_COUNTED`].
    pub count: u32,
    /// The first overlapping pair, each edge as its two vertex indices in face orientation:
    /// the pair with the lowest (first, second) outline edge numbers; `None` when none.
    /// When the count reached [`MAX_COUNTED`] it is the first pair found.
    pub first: Option<[[u32; 2]; 2]>,
}

/// The outline edges of a mesh (edges used by one face), oriented as in that face, in the
/// order of [`Topology::edges`].
pub fn outline_edges(mesh: &Mesh, topology: &Topology) -> Vec<[u32; 2]> {
    let tris = mesh.triangles();
    (0..topology.edges.len())
        .filter_map(|e| match topology.half_edges_of_edge(e) {
            // Half-edge h runs from corner h % 3 of face h / 3 to the next corner.
            &[h] => {
                let (t, k) = (&tris[h as usize / 3], h as usize % 3);
                Some([t[k], t[(k + 1) % 3]])
            }
            _ => None,
        })
        .collect()
}

/// The overlapping pairs of outline edges of the piece `triangles` (`#F by 3`) laid out at
/// `uv` (`#V by 2`). Fails (InvalidMesh, naming the face) when a triangle indexes past `uv`.
pub fn outline_crossings(triangles: &[[u32; 3]], uv: &[[f64; 2]]) -> Result<Overlaps> {
    // The topology reads only the triangles; the positions are placeholders.
    let mesh = Mesh::new(vec![[0.0; 3]; uv.len()], triangles.to_vec())?;
    let topology = Topology::new(&mesh);
    Ok(edge_crossings(&outline_edges(&mesh, &topology), uv))
}

/// The overlapping pairs among `edges` (`#B by 2` vertex indices into `uv`): the grid count.
/// An edge with an end past `uv` or not finite is left out.
pub fn edge_crossings(edges: &[[u32; 2]], uv: &[[f64; 2]]) -> Overlaps {
    let boxes: Vec<(usize, [f64; 4])> = edges
        .iter()
        .enumerate()
        .filter_map(|(i, e)| edge_box(uv, *e).map(|b| (i, b)))
        .collect();
    if boxes.len() < 2 {
        return Overlaps::default();
    }
    let grid = Grid::new(&boxes);
    let (offsets, items) = grid.bin(&boxes);
    let mut found = Found::default();
    'cells: for c in 0..offsets.len() - 1 {
        let cell = &items[offsets[c]..offsets[c + 1]];
        for (k, &p) in cell.iter().enumerate() {
            let (i, bi) = boxes[p as usize];
            for &q in &cell[k + 1..] {
                let (j, bj) = boxes[q as usize];
                // Boxes that meet share the cell holding the lower-left corner of their
                // intersection; the pair is tested there only.
                if bi[0] > bj[2] || bj[0] > bi[2] || bi[1] > bj[3] || bj[1] > bi[3] {
                    continue;
                }
                if grid.cell(bi[0].max(bj[0]), bi[1].max(bj[1])) != c {
                    continue;
                }
                if edges_overlap(edges[i], edges[j], uv) && found.add(edges, i, j) {
                    break 'cells;
                }
            }
        }
    }
    found.overlaps
}

/// The same count by testing every pair, O(#B²): the reference for [`edge_crossings`].
pub fn edge_crossings_brute_force(edges: &[[u32; 2]], uv: &[[f64; 2]]) -> Overlaps {
    let mut found = Found::default();
    for i in 0..edges.len() {
        if edge_box(uv, edges[i]).is_none() {
            continue;
        }
        for j in i + 1..edges.len() {
            if edge_box(uv, edges[j]).is_some()
                && edges_overlap(edges[i], edges[j], uv)
                && found.add(edges, i, j)
            {
                return found.overlaps;
            }
        }
    }
    found.overlaps
}

/// Do outline edges `e` and `f` (vertex indices into `uv`) overlap by the rule of the
/// module docs? False when an end is past `uv` or not finite (such edges are left out).
pub fn edges_overlap(e: [u32; 2], f: [u32; 2], uv: &[[f64; 2]]) -> bool {
    if edge_box(uv, e).is_none() || edge_box(uv, f).is_none() {
        return false;
    }
    let p = |v: u32| uv[v as usize];
    let shared = [e[0], e[1]].into_iter().find(|v| f.contains(v));
    match shared {
        None => segments_meet(p(e[0]), p(e[1]), p(f[0]), p(f[1])),
        Some(s) => {
            let other = |g: [u32; 2]| if g[0] == s { g[1] } else { g[0] };
            doubles_back(p(s), p(other(e)), p(other(f)))
        }
    }
}

/// The pairs found so far and the lowest one.
#[derive(Default)]
struct Found {
    overlaps: Overlaps,
    lowest: Option<(usize, usize)>,
}

impl Found {
    /// Records pair (i, j), i < j; true once the count reached [`MAX_COUNTED`].
    fn add(&mut self, edges: &[[u32; 2]], i: usize, j: usize) -> bool {
        let (i, j) = (i.min(j), i.max(j));
        if self.lowest.map_or(true, |l| (i, j) < l) {
            self.lowest = Some((i, j));
            self.overlaps.first = Some([edges[i], edges[j]]);
        }
        self.overlaps.count += 1;
        self.overlaps.count >= MAX_COUNTED
    }
}

/// Bounding box [x0, y0, x1, y1] of edge `e`, or `None` when an end is past `uv` or a
/// coordinate is not finite.
fn edge_box(uv: &[[f64; 2]], e: [u32; 2]) -> Option<[f64; 4]> {
    let (a, b) = (*uv.get(e[0] as usize)?, *uv.get(e[1] as usize)?);
    a.iter().chain(&b).all(|x| x.is_finite()).then(|| {
        [
            a[0].min(b[0]),
            a[1].min(b[1]),
            a[0].max(b[0]),
            a[1].max(b[1]),
        ]
    })
}

/// Sign of the orientation of (a, b, c): 1 counter-clockwise, -1 clockwise, 0 collinear;
/// exact.
fn orientation(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> i8 {
    let coord = |p: [f64; 2]| Coord { x: p[0], y: p[1] };
    let d = orient2d(coord(a), coord(b), coord(c));
    (d > 0.0) as i8 - (d < 0.0) as i8
}

/// Is `p` inside the bounding box of a and b (for p collinear with them: on the segment)?
fn in_box(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    (0..2).all(|k| a[k].min(b[k]) <= p[k] && p[k] <= a[k].max(b[k]))
}

/// Do the closed segments ab and cd have a point in common? Exact, also for segments
/// collapsed to a point.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2) = (orientation(a, b, c), orientation(a, b, d));
    let (o3, o4) = (orientation(c, d, a), orientation(c, d, b));
    (o1 * o2 < 0 && o3 * o4 < 0)
        || (o1 == 0 && in_box(a, b, c))
        || (o2 == 0 && in_box(a, b, d))
        || (o3 == 0 && in_box(c, d, a))
        || (o4 == 0 && in_box(c, d, b))
}

/// Do the segments pq and pr (sharing p) have more than p in common: both of positive
/// length, collinear, leaving p in the same direction? For collinear nonzero directions
/// the direction is the same exactly when the signs of both coordinate differences agree.
fn doubles_back(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> bool {
    let sign = |a: f64, b: f64| (a > b) as i8 - (a < b) as i8;
    q != p
        && r != p
        && orientation(p, q, r) == 0
        && sign(q[0], p[0]) == sign(r[0], p[0])
        && sign(q[1], p[1]) == sign(r[1], p[1])
}

/// Most grid cells per edge, and most cell entries per edge on average.
const CELLS_PER_EDGE: f64 = 4.0;
const ENTRIES_PER_EDGE: f64 = 16.0;

/// A uniform grid over the edges' bounding box.
struct Grid {
    origin: [f64; 2],
    size: f64,
    nx: usize,
    ny: usize,
}

impl Grid {
    /// Cells about as wide as the mean edge extent, doubled until the grid has at most
    /// [`CELLS_PER_EDGE`] cells and [`ENTRIES_PER_EDGE`] entries per edge.
    fn new(boxes: &[(usize, [f64; 4])]) -> Grid {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut extent = 0.0;
        for (_, b) in boxes {
            lo = [lo[0].min(b[0]), lo[1].min(b[1])];
            hi = [hi[0].max(b[2]), hi[1].max(b[3])];
            extent += (b[2] - b[0]).max(b[3] - b[1]);
        }
        let n = boxes.len() as f64;
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let mut size = (extent / n).max(span * f64::EPSILON).max(f64::MIN_POSITIVE);
        loop {
            let grid = Grid::with_size(lo, hi, size);
            let cells = grid.nx as f64 * grid.ny as f64;
            if (grid.nx == 1 && grid.ny == 1)
                || (cells <= CELLS_PER_EDGE * n + 64.0
                    && grid.entries(boxes) <= ENTRIES_PER_EDGE * n)
            {
                return grid;
            }
            size *= 2.0;
        }
    }

    fn with_size(lo: [f64; 2], hi: [f64; 2], size: f64) -> Grid {
        // Capped so that the cell count stays representable; the caller coarsens further.
        // (NaN from an infinite span over an infinite size means one cell.)
        let count = |k: usize| {
            let q = ((hi[k] - lo[k]) / size).floor();
            (if q.is_nan() { 0.0 } else { q.min(1e15) }) as usize + 1
        };
        Grid {
            origin: lo,
            size,
            nx: count(0),
            ny: count(1),
        }
    }

    /// Cell entries if every edge goes into the cells its box covers.
    fn entries(&self, boxes: &[(usize, [f64; 4])]) -> f64 {
        boxes
            .iter()
            .map(|(_, b)| {
                let (x0, y0, x1, y1) = self.span(b);
                ((x1 - x0 + 1) * (y1 - y0 + 1)) as f64
            })
            .sum()
    }

    /// Column of x; monotone in x, so a box covers the columns of its two ends and all
    /// between.
    fn column(&self, x: f64, k: usize, n: usize) -> usize {
        (((x - self.origin[k]) / self.size).floor() as usize).min(n - 1)
    }

    fn span(&self, b: &[f64; 4]) -> (usize, usize, usize, usize) {
        (
            self.column(b[0], 0, self.nx),
            self.column(b[1], 1, self.ny),
            self.column(b[2], 0, self.nx),
            self.column(b[3], 1, self.ny),
        )
    }

    fn cell(&self, x: f64, y: f64) -> usize {
        self.column(y, 1, self.ny) * self.nx + self.column(x, 0, self.nx)
    }

    /// CSR of the cells: offsets (`cells + 1`) and, per cell, the positions in `boxes` of
    /// the edges whose box covers it, ascending.
    fn bin(&self, boxes: &[(usize, [f64; 4])]) -> (Vec<usize>, Vec<u32>) {
        let mut offsets = vec![0usize; self.nx * self.ny + 1];
        let each = |f: &mut dyn FnMut(usize, u32)| {
            for (p, (_, b)) in boxes.iter().enumerate() {
                let (x0, y0, x1, y1) = self.span(b);
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        f(y * self.nx + x, p as u32);
                    }
                }
            }
        };
        each(&mut |c, _| offsets[c + 1] += 1);
        for c in 0..self.nx * self.ny {
            offsets[c + 1] += offsets[c];
        }
        let mut cursor = offsets.clone();
        let mut items = vec![0u32; offsets[self.nx * self.ny]];
        each(&mut |c, p| {
            items[cursor[c]] = p;
            cursor[c] += 1;
        });
        (offsets, items)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{self, SplitMix64};

    /// The closed polygon through `points`: uv and its edges (i, i + 1).
    fn polygon(points: &[[f64; 2]]) -> (Vec<[f64; 2]>, Vec<[u32; 2]>) {
        let n = points.len() as u32;
        (points.to_vec(), (0..n).map(|i| [i, (i + 1) % n]).collect())
    }

    /// Grid count, after checking it against the brute-force count and the independent
    /// integer count (for integer coordinates).
    fn counted(uv: &[[f64; 2]], edges: &[[u32; 2]]) -> Overlaps {
        let fast = edge_crossings(edges, uv);
        assert_eq!(fast, edge_crossings_brute_force(edges, uv));
        if uv
            .iter()
            .flatten()
            .all(|x| x.fract() == 0.0 && x.abs() < 1e6)
        {
            assert_eq!(fast.count, integer_count(uv, edges), "{uv:?} {edges:?}");
        }
        fast
    }

    /// An independent O(n²) count in exact integer arithmetic (coordinates small integers).
    fn integer_count(uv: &[[f64; 2]], edges: &[[u32; 2]]) -> u32 {
        let p = |v: u32| [uv[v as usize][0] as i64, uv[v as usize][1] as i64];
        let cross = |o: [i64; 2], a: [i64; 2], b: [i64; 2]| {
            ((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])).signum()
        };
        let between = |a: [i64; 2], b: [i64; 2], x: [i64; 2]| {
            (0..2).all(|k| a[k].min(b[k]) <= x[k] && x[k] <= a[k].max(b[k]))
        };
        let mut count = 0;
        for (i, e) in edges.iter().enumerate() {
            for f in &edges[i + 1..] {
                let meet = if let Some(&s) = e.iter().find(|v| f.contains(v)) {
                    // Shared vertex: more in common only along one ray, both non-empty.
                    let o = |g: &[u32; 2]| if g[0] == s { g[1] } else { g[0] };
                    let (s, q, r) = (p(s), p(o(e)), p(o(f)));
                    let d = |a: [i64; 2]| [a[0] - s[0], a[1] - s[1]];
                    let (dq, dr) = (d(q), d(r));
                    dq != [0, 0]
                        && dr != [0, 0]
                        && cross(s, q, r) == 0
                        && dq[0] * dr[0] + dq[1] * dr[1] > 0
                } else {
                    let (a, b, c, d) = (p(e[0]), p(e[1]), p(f[0]), p(f[1]));
                    let (o1, o2, o3, o4) = (
                        cross(a, b, c),
                        cross(a, b, d),
                        cross(c, d, a),
                        cross(c, d, b),
                    );
                    (o1 * o2 < 0 && o3 * o4 < 0)
                        || (o1 == 0 && between(a, b, c))
                        || (o2 == 0 && between(a, b, d))
                        || (o3 == 0 && between(c, d, a))
                        || (o4 == 0 && between(c, d, b))
                };
                count += meet as u32;
            }
        }
        count
    }

    #[test]
    fn a_square_does_not_overlap() {
        let (uv, edges) = polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!(counted(&uv, &edges), Overlaps::default());
    }

    #[test]
    fn a_figure_eight_crosses_once() {
        let (uv, edges) = polygon(&[[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]]);
        let o = counted(&uv, &edges);
        assert_eq!(o.count, 1);
        assert_eq!(o.first, Some([[0, 1], [2, 3]]));
    }

    #[test]
    fn a_vertex_touching_an_edge_counts_once_per_edge_at_it() {
        // The spike D E F comes down to E = (2, 0) on the bottom edge A B.
        let (uv, edges) = polygon(&[
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 4.0],
            [3.0, 4.0],
            [2.0, 0.0],
            [1.0, 4.0],
            [0.0, 4.0],
        ]);
        let o = counted(&uv, &edges);
        assert_eq!(o.count, 2);
        assert_eq!(o.first, Some([[0, 1], [3, 4]]));
        // Lifted off the edge by one unit in 2^52, the spike touches nothing.
        let mut lifted = uv.clone();
        lifted[4][1] = f64::EPSILON;
        assert_eq!(counted(&lifted, &edges).count, 0);
        lifted[4][1] = -f64::EPSILON;
        assert_eq!(counted(&lifted, &edges).count, 2, "through it: crossings");
    }

    #[test]
    fn collinear_overlaps_count_and_a_straight_continuation_does_not() {
        // Apart, overlapping along the x axis; end to end; a gap.
        let uv = [
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.0],
            [3.0, 0.0],
            [2.0, 0.0],
            [2.5, 0.0],
        ];
        assert_eq!(counted(&uv, &[[0, 1], [2, 3]]).count, 1);
        assert_eq!(counted(&uv, &[[0, 1], [4, 3]]).count, 1, "touching ends");
        assert_eq!(counted(&uv, &[[0, 4], [5, 3]]).count, 0, "a gap");
        // Sharing vertex 1: straight on, folding back onto the edge, and a corner.
        assert_eq!(counted(&uv, &[[0, 1], [1, 3]]).count, 0);
        assert_eq!(counted(&uv, &[[0, 1], [1, 2]]).count, 1);
        let corner = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]];
        assert_eq!(counted(&corner, &[[0, 1], [1, 2]]).count, 0);
        // An outline going back along itself: A B, then B C back over it, C D, D A.
        let (uv, edges) = polygon(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]]);
        let o = counted(&uv, &edges);
        assert_eq!(
            o.count, 2,
            "A B with B C (doubling back) and with C D (C on it)"
        );
        assert_eq!(o.first, Some([[0, 1], [1, 2]]));
    }

    #[test]
    fn coinciding_vertices_touch() {
        // Two vertices at (1, 1): the outline touches itself there (4 pairs of edges meet).
        let (uv, edges) = polygon(&[
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 1.0],
            [2.0, 2.0],
            [0.0, 2.0],
            [1.0, 1.0],
        ]);
        assert_eq!(counted(&uv, &edges).count, 4);
    }

    #[test]
    fn an_outline_collapsed_to_a_point_counts_every_non_adjacent_pair() {
        let n = 40;
        let (uv, edges) = polygon(&vec![[3.0, -1.0]; n]);
        assert_eq!(counted(&uv, &edges).count as usize, n * (n - 3) / 2);
    }

    #[test]
    fn edges_with_a_non_finite_end_are_left_out() {
        let (mut uv, edges) = polygon(&[[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]]);
        uv[3] = [f64::NAN, 2.0];
        assert_eq!(counted(&uv, &edges).count, 0);
        uv[3] = [f64::INFINITY, 2.0];
        assert_eq!(counted(&uv, &edges).count, 0);
        let past = [[0, 1], [2, 9]];
        assert_eq!(counted(&uv, &past).count, 0);
        assert!(!edges_overlap([0, 1], [1, 3], &uv), "a non-finite end");
    }

    #[test]
    fn extreme_coordinates_do_not_break_the_grid() {
        let (uv, edges) = polygon(&[
            [-1e300, 0.0],
            [1e300, 1e-300],
            [1e300, -1e300],
            [-1e300, 1e300],
        ]);
        let o = counted(&uv, &edges);
        assert_eq!(o.count, 1);
        let (uv, edges) = polygon(&[
            [-f64::MAX, -f64::MAX],
            [f64::MAX, f64::MAX],
            [f64::MAX, 0.0],
        ]);
        assert_eq!(counted(&uv, &edges).count, 0);
    }

    /// Random closed polygons on a small integer lattice (many touching and collinear
    /// cases), of mixed edge lengths: the grid count equals both brute-force counts.
    #[test]
    fn random_lattice_polygons_match_the_brute_force_counts() {
        let mut rng = SplitMix64::new(21);
        let mut total = 0;
        for round in 0..400 {
            let n = 3 + rng.below(60) as usize;
            let side = [3, 8, 40, 1000][round % 4];
            let mut points: Vec<[f64; 2]> = (0..n)
                .map(|_| [rng.below(side) as f64, rng.below(side) as f64])
                .collect();
            if round % 5 == 0 {
                // A few far vertices: long edges across the grid.
                points[0] = [(side * 50) as f64, 0.0];
            }
            let (uv, mut edges) = polygon(&points);
            if round % 3 == 0 {
                // Several loops sharing vertices (pinches) and edges in any order.
                edges.push([0, (n / 2) as u32]);
                edges.reverse();
            }
            total += counted(&uv, &edges).count;
        }
        assert!(total > 1000, "the polygons should cross often: {total}");
    }

    /// Generated meshes with folded layouts: the count over their outline matches the
    /// brute force, and a plain layout of a disk has no overlap.
    #[test]
    fn generated_meshes_match_the_brute_force_count() {
        let mut rng = SplitMix64::new(7);
        for seed in 0..6u64 {
            let (mesh, uv) =
                generate::irregular(12 + seed as usize, 9, 0.4, seed, |x, y| [x, y, 0.0]);
            let topology = Topology::new(&mesh);
            let edges = outline_edges(&mesh, &topology);
            let plain = edge_crossings(&edges, &uv);
            assert_eq!(plain.count, 0, "seed {seed}");
            // Twist: the angle grows with the distance from the centre, winding the
            // outline over itself; plus noise.
            let turns = 0.5 + seed as f64;
            let twisted: Vec<[f64; 2]> = uv
                .iter()
                .map(|p| {
                    let (x, y) = (p[0] - 0.5, p[1] - 0.5);
                    let a = turns * std::f64::consts::TAU * x.hypot(y);
                    let (s, c) = a.sin_cos();
                    let noise = 0.01 * rng.symmetric();
                    [c * x - s * y + noise, s * x + c * y]
                })
                .collect();
            let fast = outline_crossings(mesh.triangles(), &twisted).unwrap();
            assert_eq!(
                fast,
                edge_crossings_brute_force(&edges, &twisted),
                "seed {seed}"
            );
            if seed >= 2 {
                assert!(
                    fast.count > 0,
                    "seed {seed}: the twist should wind the outline over itself"
                );
            }
        }
    }

    #[test]
    fn a_face_past_the_uv_is_refused_by_name() {
        let e = outline_crossings(&[[0, 1, 2], [1, 3, 2]], &[[0.0; 2]; 3]).unwrap_err();
        assert!(e.message.contains("face 1"), "{}", e.message);
    }
}
