//! A* on a weighted graph with node positions: the search of every roadmap and cell graph on a map.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::{tick, MapError, P2};
use crate::budget::Budget;

/// An undirected graph with non-negative edge costs, in adjacency lists.
#[derive(Clone, Debug, Default)]
pub(crate) struct Graph {
    pub points: Vec<P2>,
    pub adjacent: Vec<Vec<(usize, f64)>>,
}

impl Graph {
    pub fn add_node(&mut self, p: P2) -> usize {
        self.points.push(p);
        self.adjacent.push(Vec::new());
        self.points.len() - 1
    }

    pub fn add_edge(&mut self, a: usize, b: usize, cost: f64) {
        self.adjacent[a].push((b, cost));
        self.adjacent[b].push((a, cost));
    }

    /// Each undirected edge once.
    pub fn edges(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for (a, adj) in self.adjacent.iter().enumerate() {
            out.extend(adj.iter().filter(|(b, _)| *b > a).map(|(b, _)| (a, *b)));
        }
        out
    }
}

/// An entry of the open list: smallest f first, then the larger g (deeper) first.
#[derive(PartialEq)]
pub(crate) struct Open {
    pub f: f64,
    pub g: f64,
    pub node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.f.total_cmp(&self.f).then(self.g.total_cmp(&other.g))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The cheapest node sequence from `start` to `goal`, by A* with the straight-line distance as heuristic
/// (admissible when every edge costs at least the distance between its ends), and how many nodes it expanded.
pub(crate) fn astar(g: &Graph, start: usize, goal: usize, budget: &Budget) -> Result<(Vec<usize>, usize), MapError> {
    let n = g.points.len();
    let mut cost = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut heap = BinaryHeap::new();
    let h = |i: usize| (g.points[i] - g.points[goal]).norm();
    cost[start] = 0.0;
    heap.push(Open { f: h(start), g: 0.0, node: start });
    let mut expanded = 0;
    while let Some(Open { node, g: gn, .. }) = heap.pop() {
        if closed[node] || gn > cost[node] {
            continue;
        }
        closed[node] = true;
        expanded += 1;
        tick(budget, expanded)?;
        if node == goal {
            let mut seq = vec![goal];
            while *seq.last().unwrap() != start {
                seq.push(parent[*seq.last().unwrap()]);
            }
            seq.reverse();
            return Ok((seq, expanded));
        }
        for &(m, c) in &g.adjacent[node] {
            let ng = gn + c;
            if ng < cost[m] {
                cost[m] = ng;
                parent[m] = node;
                heap.push(Open { f: ng + h(m), g: ng, node: m });
            }
        }
    }
    Err(MapError::Unreachable { expanded })
}
