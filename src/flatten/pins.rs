//! Where LSCM puts its two pins: two boundary vertices far apart, at their distance along
//! mesh edges (Dijkstra; an upper bound of the geodesic distance, exact on straight edge
//! paths). The distance only sets LSCM's scale, which is then normalised to the 3-D area.

use crate::geometry::{norm3, sub3};
use crate::mesh::{Mesh, Topology};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

#[derive(PartialEq)]
struct Item(f64, u32);
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Item {
    // Min-heap on distance, ties broken by vertex index for determinism.
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

/// Edge-path distances from `source` to every vertex (infinite where unreachable).
pub fn edge_distances(mesh: &Mesh, topology: &Topology, source: u32) -> Vec<f64> {
    let p = mesh.positions();
    let mut dist = vec![f64::INFINITY; mesh.vertex_count()];
    let mut heap = BinaryHeap::new();
    dist[source as usize] = 0.0;
    heap.push(Item(0.0, source));
    while let Some(Item(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        for &w in topology.neighbors(v) {
            let nd = d + norm3(sub3(p[v as usize], p[w as usize]));
            if nd < dist[w as usize] {
                dist[w as usize] = nd;
                heap.push(Item(nd, w));
            }
        }
    }
    dist
}

/// The boundary vertex farthest from `source`, with its distance (lowest index on ties).
pub fn farthest_boundary_vertex(mesh: &Mesh, topology: &Topology, source: u32) -> (u32, f64) {
    let dist = edge_distances(mesh, topology, source);
    let mut best = (source, 0.0);
    for v in topology.boundary_loops.iter().flatten().copied() {
        let d = dist[v as usize];
        if d.is_finite() && (d > best.1 || (d == best.1 && v < best.0)) {
            best = (v, d);
        }
    }
    best
}

/// Two boundary vertices far apart (a double sweep) and their edge-path distance.
pub fn far_boundary_pair(mesh: &Mesh, topology: &Topology) -> (u32, u32, f64) {
    let first = topology
        .boundary_loops
        .first()
        .and_then(|l| l.first())
        .copied()
        .unwrap_or(0);
    let (a, _) = farthest_boundary_vertex(mesh, topology, first);
    let (b, d) = farthest_boundary_vertex(mesh, topology, a);
    (a, b, d)
}
