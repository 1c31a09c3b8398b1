//! Cutting a mesh open into a topological disk: along user seams, automatically, or both.
//!
//! The flattening needs a disk (one component, χ = 1, one boundary loop). Sleeves are tubes,
//! closed surfaces have no boundary, handles need more cuts. A cut turns a set of interior
//! edges into boundary: every vertex on the cut is split into one copy per fan of faces
//! that the cut separates around it.
//!
//! - [`cut_along`]: exactly the user's seams. A seam is an edge path given as a vertex
//!   sequence (`seams[i]` has ≥ 2 vertices; consecutive vertices must share an edge; a
//!   closed seam repeats its first vertex at the end). The result need not be a disk.
//! - [`cut_to_disk`]: automatic cuts. Several boundary loops (a tube) → shortest edge paths
//!   joining the loops; a closed genus-0 surface → a slit along the shortest edge path
//!   between two far vertices; handles → the tree–cotree cut graph (shortest-path forest
//!   grown from the boundary or from a root, a maximum spanning tree of the dual graph
//!   weighted by the length of the loop each edge closes, the leftover edges), pruned to a
//!   minimal cut graph. A disk comes back unchanged (no seams).
//! - [`cut_to_disk_along`]: the user's seams first, then automatic cuts for what remains.
//!
//! Result ([`CutMesh`]): an ordinary [`Mesh`] (flatten it, query errors and isolines, export
//! it), the map cut vertex → original vertex, and the seams with their pairs of sides.
//! Shapes and numbering: the cut mesh has the **same faces in the same order** (face f of
//! the cut mesh is face f of the original with its corners renumbered, so
//! `vertex_map[cut_tri[f][k]] == original_tri[f][k]`) and half-edge `3 f + k` means the
//! same edge in both. Vertex `v < original_vertex_count` keeps its number (and position):
//! it is the copy of `v` holding the face corner with the smallest index; the extra copies
//! are appended, ordered by (original vertex, smallest corner). Unreferenced vertices are
//! kept. Seam edges are listed seam by seam, in path order.
//!
//! Preconditions: the mesh must pass [`crate::mesh::validate`] apart from disk-ness (no
//! degenerate, duplicate or non-manifold elements, consistent orientation); automatic cuts
//! also need a single component. Errors: `InvalidMesh` / `NotDisk` from validation,
//! `InvalidArgument` for a bad seam (naming the seam, its position and the offending pair).
//!
//! Cost: validation and two topology builds (linear), Dijkstra on the edge graph and one
//! sort of the edges (E log E), union-find over corners (near-linear). No printing.

use super::heap::HeapItem;
use super::topology::{find, union, Topology};
use super::{validate_with, Mesh, ProblemKind};
use crate::error::{Error, ErrorKind, Result};
use crate::geometry::{norm3, sub3};
use std::collections::BinaryHeap;

/// Where a seam came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SeamOrigin {
    /// Given by the user ([`cut_along`]).
    User,
    /// Chosen by [`cut_to_disk`].
    Automatic,
}

/// One cut edge and its two sides in the cut mesh.
///
/// Along the seam the edge runs from `original[0]` to `original[1]`. The *left* side is the
/// face whose half-edge runs that way (for an outward-oriented surface, the face on the left
/// when walking the seam on the outside), the *right* side the face running it backwards.
/// `left[i]` and `right[i]` are the two cut copies of `original[i]` (equal at a seam end that
/// does not split, e.g. the tip of a slit).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeamEdge {
    /// The original vertices (a, b) in the seam's direction.
    pub original: [u32; 2],
    /// Cut vertices of a and b on the left side.
    pub left: [u32; 2],
    /// Cut vertices of a and b on the right side.
    pub right: [u32; 2],
    /// Half-edge `3 f + k` of the left face (runs a → b).
    pub left_half_edge: u32,
    /// Half-edge `3 f + k` of the right face (runs b → a).
    pub right_half_edge: u32,
}

/// A seam: an edge path of the original mesh that the cut opened.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Seam {
    /// The original vertices along the seam (a closed seam repeats its first at the end).
    pub vertices: Vec<u32>,
    /// Its cut edges: `seam_edges()[edges.clone()]`. Edges of the path that were already
    /// boundary, or already cut by an earlier seam, are not repeated here.
    pub edges: std::ops::Range<usize>,
    pub origin: SeamOrigin,
}

/// A mesh cut open, with the way back to the original (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct CutMesh {
    mesh: Mesh,
    vertex_map: Vec<u32>,
    original_vertex_count: usize,
    seam_edges: Vec<SeamEdge>,
    seams: Vec<Seam>,
}

impl CutMesh {
    /// The cut mesh (faces in the original order).
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Takes the cut mesh out.
    pub fn into_mesh(self) -> Mesh {
        self.mesh
    }

    /// Per cut vertex, its original vertex (`#V_cut` entries; identity on the first
    /// `original_vertex_count`).
    pub fn vertex_map(&self) -> &[u32] {
        &self.vertex_map
    }

    /// The vertex count of the original mesh.
    pub fn original_vertex_count(&self) -> usize {
        self.original_vertex_count
    }

    /// The original triangles: the cut triangles mapped back through `vertex_map`.
    pub fn original_triangles(&self) -> Vec<[u32; 3]> {
        self.mesh
            .triangles()
            .iter()
            .map(|t| t.map(|v| self.vertex_map[v as usize]))
            .collect()
    }

    /// Every cut edge with its two sides, seam by seam.
    pub fn seam_edges(&self) -> &[SeamEdge] {
        &self.seam_edges
    }

    /// The seams, in order: user seams first, then automatic ones.
    pub fn seams(&self) -> &[Seam] {
        &self.seams
    }

    /// Nothing was cut.
    pub fn is_identity(&self) -> bool {
        self.seam_edges.is_empty()
    }

    /// The uncut mesh as a trivial cut (no seams).
    fn identity(mesh: &Mesh) -> CutMesh {
        CutMesh {
            mesh: mesh.clone(),
            vertex_map: (0..mesh.vertex_count() as u32).collect(),
            original_vertex_count: mesh.vertex_count(),
            seam_edges: Vec::new(),
            seams: Vec::new(),
        }
    }
}

/// Parses a seam file (the `--seams` file of `weft flatten`): one seam per line,
/// whitespace-separated 0-based vertex indices along an edge path; blank lines and text
/// after `#` are ignored. Returns the seams and the (1-based) line of each, for
/// [`cut_along`] / [`cut_to_disk_along`] and for naming the line of a seam they refuse.
/// `InvalidArgument` naming the line for a word that is not a vertex index, and for a text
/// with no seam at all. Whether the indices and edges exist is the cut's check.
pub fn parse_seams(text: &str) -> Result<(Vec<Vec<u32>>, Vec<usize>)> {
    let mut seams = Vec::new();
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        let mut seam = Vec::new();
        for word in line.split_whitespace() {
            let v = word.parse::<u32>().map_err(|_| {
                Error::invalid_argument(format!(
                    "line {}: {word:?} is not a vertex index (0-based, non-negative)",
                    i + 1
                ))
            })?;
            seam.push(v);
        }
        if !seam.is_empty() {
            seams.push(seam);
            lines.push(i + 1);
        }
    }
    if seams.is_empty() {
        return Err(Error::invalid_argument(
            "the seam file holds no seam (one seam per line: 0-based vertex indices along an \
             edge path)",
        ));
    }
    Ok((seams, lines))
}

/// Cuts `mesh` open along exactly the given seams (see the module docs for the format and
/// the errors). The result may still not be a disk; [`cut_to_disk_along`] completes it.
pub fn cut_along(mesh: &Mesh, seams: &[Vec<u32>]) -> Result<CutMesh> {
    let topo = Topology::new(mesh);
    check_cuttable(mesh, &topo, false)?;
    let mut paths = Vec::with_capacity(seams.len());
    for (i, seam) in seams.iter().enumerate() {
        paths.push(seam_path(&topo, mesh.vertex_count(), i, seam)?);
    }
    apply_cut(mesh, &topo, paths, SeamOrigin::User)
}

/// Cuts `mesh` open into a disk automatically (see the module docs); a disk is returned
/// unchanged. `NotDisk` for several components, `InvalidMesh` for malformed input.
pub fn cut_to_disk(mesh: &Mesh) -> Result<CutMesh> {
    let topo = Topology::new(mesh);
    check_cuttable(mesh, &topo, true)?;
    if topo.is_disk() {
        return Ok(CutMesh::identity(mesh));
    }
    let cut = auto_cut_edges(mesh, &topo);
    let paths = chains(&topo, &cut);
    let result = apply_cut(mesh, &topo, paths, SeamOrigin::Automatic)?;
    let after = Topology::new(&result.mesh);
    if !after.is_disk() {
        // Not expected for valid input (cutting all edges off a dual spanning tree gives a
        // disk and pruning keeps it one); reported rather than asserted.
        return Err(Error::new(
            ErrorKind::NotDisk,
            format!(
                "automatic cutting did not produce a disk (χ = {}, {} boundary loops, {} \
                 components); cut along seams instead",
                after.euler_characteristic,
                after.boundary_loops.len(),
                after.components
            ),
        ));
    }
    Ok(result)
}

/// The user's seams first ([`cut_along`]), then automatic cuts of the result until it is a
/// disk ([`cut_to_disk`]); the maps and seams refer to the original `mesh`. `NotDisk` when
/// the seams split the mesh into several pieces.
pub fn cut_to_disk_along(mesh: &Mesh, seams: &[Vec<u32>]) -> Result<CutMesh> {
    let first = cut_along(mesh, seams)?;
    let second = cut_to_disk(&first.mesh).map_err(|mut e| {
        if e.kind == ErrorKind::NotDisk {
            e.message = format!("after cutting along the seams: {}", e.message);
        }
        e
    })?;
    Ok(compose(first, second))
}

/// `second` cuts `first.mesh`; the composition cuts the original mesh of `first`.
fn compose(first: CutMesh, second: CutMesh) -> CutMesh {
    let vertex_map: Vec<u32> = second
        .vertex_map
        .iter()
        .map(|&v| first.vertex_map[v as usize])
        .collect();
    let tris = second.mesh.triangles();
    let mut seam_edges = first.seam_edges;
    for e in &mut seam_edges {
        (e.left, e.right) = sides(tris, e.left_half_edge, e.right_half_edge);
    }
    let offset = seam_edges.len();
    for e in &second.seam_edges {
        seam_edges.push(SeamEdge {
            original: e.original.map(|v| first.vertex_map[v as usize]),
            ..*e
        });
    }
    let mut seams = first.seams;
    for s in second.seams {
        seams.push(Seam {
            vertices: s
                .vertices
                .iter()
                .map(|&v| first.vertex_map[v as usize])
                .collect(),
            edges: s.edges.start + offset..s.edges.end + offset,
            origin: s.origin,
        });
    }
    CutMesh {
        mesh: second.mesh,
        vertex_map,
        original_vertex_count: first.original_vertex_count,
        seam_edges,
        seams,
    }
}

/// Everything but disk-ness must be valid; `several_components` only for automatic cuts.
fn check_cuttable(mesh: &Mesh, topo: &Topology, automatic: bool) -> Result<()> {
    let report = validate_with(mesh, topo);
    let blocking = report.problems.iter().find(|p| match p.kind {
        ProblemKind::NotDisk => false,
        ProblemKind::SeveralComponents => automatic,
        _ => true,
    });
    match blocking {
        None => Ok(()),
        Some(p) => {
            let mut e = Error::new(
                p.kind.error_kind(),
                format!("cannot cut the mesh open: {}", p.message),
            );
            e.vertex = p.vertex;
            e.face = p.face;
            Err(e)
        }
    }
}

/// Index of edge {a, b} in the sorted `topo.edges`.
fn edge_index(topo: &Topology, a: u32, b: u32) -> Option<usize> {
    let key = [a.min(b), a.max(b)];
    topo.edges.binary_search(&key).ok()
}

/// Checks one user seam and returns it as a path of (a, b, edge) steps.
fn seam_path(topo: &Topology, nv: usize, i: usize, seam: &[u32]) -> Result<Vec<u32>> {
    if seam.len() < 2 {
        return Err(Error::invalid_argument(format!(
            "seam {i} has {} vertex(es); a seam needs at least 2 (an edge path)",
            seam.len()
        )));
    }
    if let Some((j, &v)) = seam.iter().enumerate().find(|(_, &v)| v as usize >= nv) {
        return Err(Error::invalid_argument(format!(
            "seam {i}, position {j}: vertex {v} is out of range (the mesh has {nv} vertices)"
        )));
    }
    for (j, w) in seam.windows(2).enumerate() {
        if w[0] == w[1] || edge_index(topo, w[0], w[1]).is_none() {
            return Err(Error::invalid_argument(format!(
                "seam {i}, positions {j} and {}: vertices {} and {} do not share an edge \
                 (consecutive seam vertices must be joined by a mesh edge)",
                j + 1,
                w[0],
                w[1]
            ))
            .at_vertex(w[0]));
        }
    }
    Ok(seam.to_vec())
}

/// Left and right sides (cut vertex pairs) of a seam edge from its two half-edges.
fn sides(tris: &[[u32; 3]], left: u32, right: u32) -> ([u32; 2], [u32; 2]) {
    let at = |h: u32, d: usize| tris[h as usize / 3][(h as usize % 3 + d) % 3];
    // left runs a -> b; right runs b -> a, so a is its end and b its start.
    ([at(left, 0), at(left, 1)], [at(right, 1), at(right, 0)])
}

/// Cuts along the edges of `paths` (vertex paths, already checked), splitting vertices into
/// fans, and records the seams.
fn apply_cut(
    mesh: &Mesh,
    topo: &Topology,
    paths: Vec<Vec<u32>>,
    origin: SeamOrigin,
) -> Result<CutMesh> {
    let tris = mesh.triangles();
    let nv = mesh.vertex_count();
    let mut is_cut = vec![false; topo.edges.len()];
    // (a, b, left half-edge, right half-edge) per newly cut edge, path by path.
    let mut steps: Vec<(u32, u32, u32, u32)> = Vec::new();
    let mut ranges = Vec::with_capacity(paths.len());
    for path in &paths {
        let start = steps.len();
        for w in path.windows(2) {
            let e = edge_index(topo, w[0], w[1]).expect("seam paths are checked");
            let hes = topo.half_edges_of_edge(e);
            if hes.len() != 2 || is_cut[e] {
                continue; // already boundary, or cut by an earlier seam
            }
            is_cut[e] = true;
            let starts_at_a = tris[hes[0] as usize / 3][hes[0] as usize % 3] == w[0];
            let (l, r) = if starts_at_a {
                (hes[0], hes[1])
            } else {
                (hes[1], hes[0])
            };
            steps.push((w[0], w[1], l, r));
        }
        ranges.push(start..steps.len());
    }

    // Corners joined across every uncut interior edge; each class is one cut vertex.
    let mut parent: Vec<u32> = (0..3 * tris.len() as u32).collect();
    for (e, cut) in is_cut.iter().enumerate() {
        let hes = topo.half_edges_of_edge(e);
        if *cut || hes.len() != 2 {
            continue;
        }
        let (f0, f1) = (hes[0] as usize / 3, hes[1] as usize / 3);
        for &v in &topo.edges[e] {
            let k0 = tris[f0].iter().position(|&x| x == v).expect("edge vertex");
            let k1 = tris[f1].iter().position(|&x| x == v).expect("edge vertex");
            union(&mut parent, (3 * f0 + k0) as u32, (3 * f1 + k1) as u32);
        }
    }
    const UNSET: u32 = u32::MAX;
    let mut label = vec![UNSET; parent.len()];
    let mut vertex_map: Vec<u32> = (0..nv as u32).collect();
    for v in 0..nv as u32 {
        for (i, &c) in topo.corners_of_vertex(v).iter().enumerate() {
            let r = find(&mut parent, c) as usize;
            if label[r] == UNSET {
                label[r] = if i == 0 {
                    v
                } else {
                    vertex_map.push(v);
                    (vertex_map.len() - 1) as u32
                };
            }
        }
    }
    let new_tris: Vec<[u32; 3]> = (0..tris.len())
        .map(|f| std::array::from_fn(|k| label[find(&mut parent, (3 * f + k) as u32) as usize]))
        .collect();
    let p = mesh.positions();
    let positions: Vec<[f64; 3]> = vertex_map.iter().map(|&v| p[v as usize]).collect();
    let mut seam_edges = Vec::with_capacity(steps.len());
    for &(a, b, l, r) in &steps {
        let (left, right) = sides(&new_tris, l, r);
        if left == right {
            // Both ends stayed whole: the slit is this one edge, strictly inside the surface.
            // An indexed mesh names an edge by its two vertices, so it cannot be opened.
            let seam = ranges.iter().position(|s| s.contains(&seam_edges.len()));
            return Err(Error::invalid_argument(format!(
                "seam {}: edge {a}-{b} would be a slit of a single edge with both ends \
                 inside the surface, which an indexed mesh cannot open; extend the seam by \
                 an edge (or to the boundary)",
                seam.unwrap_or(0)
            ))
            .at_vertex(a));
        }
        seam_edges.push(SeamEdge {
            original: [a, b],
            left,
            right,
            left_half_edge: l,
            right_half_edge: r,
        });
    }
    let seams = paths
        .into_iter()
        .zip(ranges)
        .map(|(vertices, edges)| Seam {
            vertices,
            edges,
            origin,
        })
        .collect();
    Ok(CutMesh {
        mesh: Mesh::new(positions, new_tris).expect("cut arrays are well formed"),
        vertex_map,
        original_vertex_count: nv,
        seam_edges,
        seams,
    })
}

/// Multi-source Dijkstra on the edge graph: distances and the parent vertex of each vertex
/// in the shortest-path forest (`u32::MAX` for sources and unreachable vertices).
fn shortest_path_forest(mesh: &Mesh, topo: &Topology, sources: &[u32]) -> (Vec<f64>, Vec<u32>) {
    let p = mesh.positions();
    let mut dist = vec![f64::INFINITY; mesh.vertex_count()];
    let mut parent = vec![u32::MAX; mesh.vertex_count()];
    let mut heap = BinaryHeap::new();
    for &s in sources {
        dist[s as usize] = 0.0;
        heap.push(HeapItem(0.0, s));
    }
    while let Some(HeapItem(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        for &w in topo.neighbors(v) {
            let nd = d + norm3(sub3(p[v as usize], p[w as usize]));
            if nd < dist[w as usize] {
                dist[w as usize] = nd;
                parent[w as usize] = v;
                heap.push(HeapItem(nd, w));
            }
        }
    }
    (dist, parent)
}

/// The referenced vertex with the largest finite `dist` (lowest index on ties).
fn farthest(dist: &[f64], topo: &Topology) -> u32 {
    let mut best = (u32::MAX, -1.0);
    for (v, &d) in dist.iter().enumerate() {
        if topo.referenced[v] && d.is_finite() && d > best.1 {
            best = (v as u32, d);
        }
    }
    best.0
}

/// The referenced vertex nearest the vertex centroid (a label-independent root).
fn central_vertex(mesh: &Mesh, topo: &Topology) -> u32 {
    let p = mesh.positions();
    let used: Vec<usize> = (0..p.len()).filter(|&v| topo.referenced[v]).collect();
    let mut c = [0.0; 3];
    for &v in &used {
        for k in 0..3 {
            c[k] += p[v][k] / used.len() as f64;
        }
    }
    let mut best = (used[0] as u32, f64::INFINITY);
    for &v in &used {
        let d = norm3(sub3(p[v], c));
        if d < best.1 {
            best = (v as u32, d);
        }
    }
    best.0
}

/// The automatic cut graph as a per-edge flag (interior edges only; see the module docs).
fn auto_cut_edges(mesh: &Mesh, topo: &Topology) -> Vec<bool> {
    let tris = mesh.triangles();
    let p = mesh.positions();
    let ne = topo.edges.len();
    let boundary_vertices: Vec<u32> = topo.boundary_loops.iter().flatten().copied().collect();
    let mut cut = vec![false; ne];

    if boundary_vertices.is_empty() && topo.euler_characteristic == 2 {
        // Closed genus 0: slit along the shortest path between two far vertices.
        let (d0, _) = shortest_path_forest(mesh, topo, &[central_vertex(mesh, topo)]);
        let a = farthest(&d0, topo);
        let (da, parent) = shortest_path_forest(mesh, topo, &[a]);
        let b = farthest(&da, topo);
        let mut v = b;
        while parent[v as usize] != u32::MAX {
            let w = parent[v as usize];
            cut[edge_index(topo, v, w).expect("tree edge")] = true;
            v = w;
        }
        if parent[b as usize] == a {
            // A one-edge slit cannot be opened (both ends stay whole): add a second edge.
            let w = topo.neighbors(b).iter().copied().find(|&w| w != a);
            cut[edge_index(topo, b, w.expect("a closed surface")).expect("edge")] = true;
        }
        return cut;
    }

    let sources = if boundary_vertices.is_empty() {
        vec![central_vertex(mesh, topo)]
    } else {
        boundary_vertices
    };
    let (dist, parent) = shortest_path_forest(mesh, topo, &sources);
    let mut in_tree = vec![false; ne];
    for (v, &w) in parent.iter().enumerate() {
        if w != u32::MAX {
            in_tree[edge_index(topo, v as u32, w).expect("tree edge")] = true;
        }
    }
    // Dual spanning tree: maximum weight first, weight = length of the loop the edge closes.
    let mut dual: Vec<(f64, u32)> = (0..ne)
        .filter(|&e| !in_tree[e] && topo.half_edges_of_edge(e).len() == 2)
        .map(|e| {
            let [a, b] = topo.edges[e];
            let len = norm3(sub3(p[a as usize], p[b as usize]));
            (dist[a as usize] + len + dist[b as usize], e as u32)
        })
        .collect();
    dual.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut face_parent: Vec<u32> = (0..tris.len() as u32).collect();
    for &(_, e) in &dual {
        let hes = topo.half_edges_of_edge(e as usize);
        let (f0, f1) = (hes[0] / 3, hes[1] / 3);
        if find(&mut face_parent, f0) == find(&mut face_parent, f1) {
            cut[e as usize] = true; // a leftover edge: closes a loop
        } else {
            union(&mut face_parent, f0, f1);
        }
    }
    for e in 0..ne {
        cut[e] |= in_tree[e];
    }
    prune(topo, &mut cut);
    cut
}

/// Removes dangling cut edges (an interior end of cut-degree 1) until none is left.
fn prune(topo: &Topology, cut: &mut [bool]) {
    let nv = topo.referenced.len();
    let mut degree = vec![0u32; nv];
    for (e, &c) in cut.iter().enumerate() {
        if c {
            degree[topo.edges[e][0] as usize] += 1;
            degree[topo.edges[e][1] as usize] += 1;
        }
    }
    let mut stack: Vec<u32> = (0..nv as u32)
        .filter(|&v| degree[v as usize] == 1 && !topo.is_boundary_vertex(v))
        .collect();
    while let Some(v) = stack.pop() {
        if degree[v as usize] != 1 {
            continue;
        }
        let Some((e, w)) = topo
            .neighbors(v)
            .iter()
            .map(|&w| (edge_index(topo, v, w).expect("neighbour edge"), w))
            .find(|&(e, _)| cut[e])
        else {
            continue;
        };
        cut[e] = false;
        degree[v as usize] = 0;
        degree[w as usize] -= 1;
        if degree[w as usize] == 1 && !topo.is_boundary_vertex(w) {
            stack.push(w);
        }
    }
}

/// Splits the cut graph into seams: maximal paths between branch points (cut-degree ≠ 2)
/// or original boundary vertices, then the remaining closed loops.
fn chains(topo: &Topology, cut: &[bool]) -> Vec<Vec<u32>> {
    let nv = topo.referenced.len();
    let cut_edges: Vec<usize> = (0..cut.len()).filter(|&e| cut[e]).collect();
    // CSR: per vertex, indices into `cut_edges`.
    let mut offsets = vec![0usize; nv + 1];
    for &e in &cut_edges {
        offsets[topo.edges[e][0] as usize + 1] += 1;
        offsets[topo.edges[e][1] as usize + 1] += 1;
    }
    for v in 0..nv {
        offsets[v + 1] += offsets[v];
    }
    let mut cursor = offsets.clone();
    let mut incident = vec![0usize; offsets[nv]];
    for (i, &e) in cut_edges.iter().enumerate() {
        for &v in &topo.edges[e] {
            incident[cursor[v as usize]] = i;
            cursor[v as usize] += 1;
        }
    }
    let degree = |v: u32| offsets[v as usize + 1] - offsets[v as usize];
    let is_end = |v: u32| degree(v) != 2 || topo.is_boundary_vertex(v);
    let mut used = vec![false; cut_edges.len()];
    let mut out = Vec::new();
    let walk = |start: u32, first: usize, used: &mut Vec<bool>| {
        let mut path = vec![start];
        let (mut at, mut i) = (start, first);
        loop {
            used[i] = true;
            let [a, b] = topo.edges[cut_edges[i]];
            at = if a == at { b } else { a };
            path.push(at);
            if at == start || is_end(at) {
                break;
            }
            let next = incident[offsets[at as usize]..offsets[at as usize + 1]]
                .iter()
                .copied()
                .find(|&j| !used[j]);
            match next {
                Some(j) => i = j,
                None => break,
            }
        }
        path
    };
    for v in 0..nv as u32 {
        if !is_end(v) {
            continue;
        }
        for &i in &incident[offsets[v as usize]..offsets[v as usize + 1]] {
            if !used[i] {
                out.push(walk(v, i, &mut used));
            }
        }
    }
    // What is left are loops through degree-2 interior vertices only.
    for i in 0..cut_edges.len() {
        if !used[i] {
            let start = topo.edges[cut_edges[i]][0];
            out.push(walk(start, i, &mut used));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An open tube: `n` around, `m` rings along z.
    fn tube(n: usize, m: usize) -> Mesh {
        let mut p = Vec::new();
        for j in 0..=m {
            for i in 0..n {
                let a = i as f64 * std::f64::consts::TAU / n as f64;
                p.push([a.cos(), a.sin(), j as f64 * 0.3]);
            }
        }
        let id = |i: usize, j: usize| (j * n + i % n) as u32;
        let mut t = Vec::new();
        for j in 0..m {
            for i in 0..n {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        Mesh::new(p, t).unwrap()
    }

    #[test]
    fn a_tube_is_cut_once_from_loop_to_loop() {
        let cut = cut_to_disk(&tube(12, 5)).unwrap();
        assert!(Topology::new(cut.mesh()).is_disk());
        assert_eq!(cut.seams().len(), 1);
        assert_eq!(cut.seam_edges().len(), 5, "one edge per ring");
        assert_eq!(cut.mesh().vertex_count(), 12 * 6 + 6);
    }

    #[test]
    fn a_bad_seam_names_the_pair() {
        let e = cut_along(&tube(8, 2), &[vec![0, 1, 12]]).unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidArgument);
        assert!(e.message.contains("vertices 1 and 12"), "{}", e.message);
        let e = cut_along(&tube(8, 2), &[vec![0, 99]]).unwrap_err();
        assert!(
            e.message.contains("vertex 99 is out of range"),
            "{}",
            e.message
        );
        let e = cut_along(&tube(8, 2), &[vec![3]]).unwrap_err();
        assert!(e.message.contains("seam 0 has 1"), "{}", e.message);
    }
}
