//! Where LSCM puts its two pins: two boundary vertices far apart, at their distance along
//! mesh edges (Dijkstra; an upper bound of the geodesic distance, exact on straight edge
//! paths). The distance only sets LSCM's scale, which is then normalised to the 3-D area.

use crate::geometry::{norm3, sub3};
use crate::linalg::breadth_first_order;
use crate::mesh::heap::HeapItem;
use crate::mesh::{Mesh, Topology};
use crate::parallel::prelude::*;
use std::collections::BinaryHeap;

/// The vertex graph with edge lengths, renumbered breadth-first so that a sweep's memory
/// accesses stay local however the mesh numbers its vertices (a shuffled 1M-face mesh
/// made Dijkstra wait on cache misses), with one contiguous `(neighbour, length)` run per
/// vertex; the lengths are computed once for all sweeps. Distances are exactly those of
/// a sweep over the mesh as numbered: each is the smallest `d(u) + |uw|` over the
/// neighbours settled before, whatever the order of the heap.
pub struct EdgeGraph {
    ptr: Vec<u32>,
    adj: Vec<(u32, f64)>,
    /// Vertex of the mesh -> its number here.
    new_of_old: Vec<u32>,
}

impl EdgeGraph {
    pub fn new(mesh: &Mesh, topology: &Topology) -> EdgeGraph {
        let p = mesh.positions();
        let n = mesh.vertex_count();
        let old_of_new = breadth_first_order(n, &|v| topology.neighbors(v as u32));
        let mut new_of_old = vec![0u32; n];
        for (k, &v) in old_of_new.iter().enumerate() {
            new_of_old[v as usize] = k as u32;
        }
        let mut ptr = Vec::with_capacity(n + 1);
        ptr.push(0u32);
        for &v in &old_of_new {
            ptr.push(ptr.last().unwrap() + topology.neighbors(v).len() as u32);
        }
        let map = &new_of_old;
        let adj = crate::parallel::install(|| {
            old_of_new
                .par_iter()
                .flat_map_iter(|&v| {
                    let pv = p[v as usize];
                    topology
                        .neighbors(v)
                        .iter()
                        .map(move |&w| (map[w as usize], norm3(sub3(pv, p[w as usize]))))
                })
                .collect()
        });
        EdgeGraph {
            ptr,
            adj,
            new_of_old,
        }
    }

    /// Edge-path distances from `source`, indexed by this graph's numbering.
    fn sweep(&self, source: u32) -> Vec<f64> {
        let mut dist = vec![f64::INFINITY; self.ptr.len() - 1];
        let mut heap = BinaryHeap::new();
        let source = self.new_of_old[source as usize];
        dist[source as usize] = 0.0;
        heap.push(HeapItem(0.0, source));
        while let Some(HeapItem(d, v)) = heap.pop() {
            if d > dist[v as usize] {
                continue;
            }
            let run = &self.adj[self.ptr[v as usize] as usize..self.ptr[v as usize + 1] as usize];
            for &(w, len) in run {
                let nd = d + len;
                if nd < dist[w as usize] {
                    dist[w as usize] = nd;
                    heap.push(HeapItem(nd, w));
                }
            }
        }
        dist
    }

    /// Edge-path distances from `source` to every vertex (infinite where unreachable).
    pub fn distances(&self, source: u32) -> Vec<f64> {
        let dist = self.sweep(source);
        self.new_of_old.iter().map(|&k| dist[k as usize]).collect()
    }

    /// The boundary vertex farthest from `source`, with its distance (lowest index on ties).
    pub fn farthest_boundary_vertex(&self, topology: &Topology, source: u32) -> (u32, f64) {
        let dist = self.sweep(source);
        let mut best = (source, 0.0);
        for v in topology.boundary_loops.iter().flatten().copied() {
            let d = dist[self.new_of_old[v as usize] as usize];
            if d.is_finite() && (d > best.1 || (d == best.1 && v < best.0)) {
                best = (v, d);
            }
        }
        best
    }
}

/// Edge-path distances from `source` to every vertex (infinite where unreachable).
pub fn edge_distances(mesh: &Mesh, topology: &Topology, source: u32) -> Vec<f64> {
    EdgeGraph::new(mesh, topology).distances(source)
}

/// The boundary vertex farthest from `source`, with its distance (lowest index on ties).
pub fn farthest_boundary_vertex(mesh: &Mesh, topology: &Topology, source: u32) -> (u32, f64) {
    EdgeGraph::new(mesh, topology).farthest_boundary_vertex(topology, source)
}

/// The boundary vertex farthest from the vertex centroid (lowest index on ties): a vertex
/// chosen by the geometry, not by how the vertices are numbered. It starts the pin search
/// and anchors the translation of the global step, so relabelling a mesh does not change
/// the iterations.
pub fn geometric_anchor(mesh: &Mesh, topology: &Topology) -> u32 {
    let p = mesh.positions();
    let used: Vec<usize> = (0..p.len()).filter(|&v| topology.referenced[v]).collect();
    let mut centroid = [0.0; 3];
    for &v in &used {
        for k in 0..3 {
            centroid[k] += p[v][k] / used.len() as f64;
        }
    }
    let mut best = (used.first().copied().unwrap_or(0) as u32, -1.0);
    for v in topology.boundary_loops.iter().flatten().copied() {
        let d = norm3(sub3(p[v as usize], centroid));
        if d > best.1 || (d == best.1 && v < best.0) {
            best = (v, d);
        }
    }
    best.0
}

/// Two boundary vertices far apart (a double sweep from [`geometric_anchor`]) and their
/// edge-path distance.
pub fn far_boundary_pair(mesh: &Mesh, topology: &Topology) -> (u32, u32, f64) {
    let graph = EdgeGraph::new(mesh, topology);
    let (a, _) = graph.farthest_boundary_vertex(topology, geometric_anchor(mesh, topology));
    let (b, d) = graph.farthest_boundary_vertex(topology, a);
    (a, b, d)
}
