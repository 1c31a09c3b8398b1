//! The priority-queue entry of Dijkstra on mesh edges (LSCM pins, cut paths).

use std::cmp::Ordering;

/// (distance, vertex), ordered so that `BinaryHeap` pops the smallest distance first,
/// ties broken by the lower vertex index so that searches are deterministic.
#[derive(PartialEq)]
pub(crate) struct HeapItem(pub f64, pub u32);

impl Eq for HeapItem {}

impl PartialOrd for HeapItem {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for HeapItem {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
