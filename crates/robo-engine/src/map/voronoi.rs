//! The generalized Voronoi roadmap: the points of free space equally far from two obstacles (the map's
//! border counts as one, its four sides apart). It is approximated from the point Voronoi diagram of the
//! obstacles' boundaries sampled `resolution` apart (spade's Delaunay triangulation, its dual): an edge
//! between the cells of two samples belongs to the roadmap when the samples lie on different obstacles, or
//! on sides of one obstacle that do not meet (the inside of a U). As the samples get denser the edges
//! converge to the exact diagram; the clearance along the path is measured on the real obstacles. The
//! start and goal join the nearest roadmap node they see.

use std::collections::HashMap;
use std::time::Instant;

use spade::handles::VoronoiVertex;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

use super::search::{astar, Graph};
use super::{check_ends, Built, Map, MapError, MapPath, Shape, CELL_LIMIT, P2};
use crate::budget::Budget;

/// A boundary sample: where, on which obstacle (the border is the last) and on which side of it.
#[derive(Clone, Copy, Debug)]
struct Sample {
    at: Point2<f64>,
    owner: usize,
    side: usize,
    /// sides of the owner (0 for a circle: one curved side)
    sides: usize,
}

impl HasPosition for Sample {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.at
    }
}

impl Sample {
    /// Whether the Voronoi edge between two samples separates two obstacles (not two pieces of one side).
    fn apart(&self, o: &Sample) -> bool {
        if self.owner != o.owner {
            return true;
        }
        if self.sides == 0 {
            return false;
        }
        let d = self.side.abs_diff(o.side);
        d > 1 && d != self.sides - 1
    }
}

/// The samples of a closed polygon's sides, `h` apart at most, each corner once.
fn sample_polygon(out: &mut Vec<Sample>, v: &[P2], owner: usize, h: f64) {
    for i in 0..v.len() {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        let m = ((b - a).norm() / h).ceil().max(1.0) as usize;
        for k in 0..m {
            let p = a + (b - a) * (k as f64 / m as f64);
            out.push(Sample { at: Point2::new(p.x, p.y), owner, side: i, sides: v.len() });
        }
    }
}

/// The maximum-clearance path from `from` to `to` along the Voronoi roadmap, keeping `inflate` from every
/// obstacle, with the boundaries sampled `resolution` apart.
pub fn voronoi(
    map: &Map,
    from: P2,
    to: P2,
    resolution: f64,
    inflate: f64,
    budget: &Budget,
) -> Result<MapPath, MapError> {
    let t0 = Instant::now();
    check_ends(map, from, to, inflate)?;
    if from == to {
        let built =
            Built::Roadmap { nodes: Vec::new(), edges: Vec::new(), grown: super::visibility::grown(map, inflate) };
        return Ok(MapPath {
            waypoints: vec![from, to],
            reached: true,
            expanded: 0,
            nodes: 0,
            time: t0.elapsed(),
            built,
        });
    }
    let perimeter = 2.0 * (map.size.x + map.size.y)
        + map
            .obstacles
            .iter()
            .map(|o| match o {
                Shape::Circle { radius, .. } => std::f64::consts::TAU * radius,
                Shape::Polygon(v) => (0..v.len()).map(|i| (v[(i + 1) % v.len()] - v[i]).norm()).sum(),
            })
            .sum::<f64>();
    if perimeter / resolution > CELL_LIMIT as f64 / 16.0 {
        return Err(MapError::TooFine { cells: perimeter / resolution, limit: CELL_LIMIT / 16 });
    }
    let mut samples = Vec::new();
    for (k, o) in map.obstacles.iter().enumerate() {
        match o {
            Shape::Polygon(v) => sample_polygon(&mut samples, v, k, resolution),
            Shape::Circle { center, radius } => {
                let m = (std::f64::consts::TAU * radius / resolution).ceil().max(8.0) as usize;
                for i in 0..m {
                    let a = std::f64::consts::TAU * i as f64 / m as f64;
                    let p = center + P2::new(a.cos(), a.sin()) * *radius;
                    samples.push(Sample { at: Point2::new(p.x, p.y), owner: k, side: 0, sides: 0 });
                }
            }
        }
    }
    let (w, h) = (map.size.x, map.size.y);
    let border = [P2::new(0.0, 0.0), P2::new(w, 0.0), P2::new(w, h), P2::new(0.0, h)];
    sample_polygon(&mut samples, &border, map.obstacles.len(), resolution);
    let mut dt: DelaunayTriangulation<Sample> = DelaunayTriangulation::new();
    for (i, s) in samples.iter().enumerate() {
        super::tick(budget, i)?;
        // samples are finite: the map checked its numbers
        let _ = dt.insert(*s);
    }
    let mut graph = Graph::default();
    let mut node_of: HashMap<usize, usize> = HashMap::new();
    let mut count = 0;
    for e in dt.undirected_voronoi_edges() {
        count += 1;
        super::tick(budget, count)?;
        let [s0, s1] = e.as_delaunay_edge().vertices();
        if !s0.data().apart(s1.data()) {
            continue;
        }
        let [VoronoiVertex::Inner(f0), VoronoiVertex::Inner(f1)] = e.vertices() else { continue };
        let (c0, c1) = (f0.circumcenter(), f1.circumcenter());
        let (a, b) = (P2::new(c0.x, c0.y), P2::new(c1.x, c1.y));
        let inside = |p: P2| p.x >= 0.0 && p.y >= 0.0 && p.x <= w && p.y <= h;
        if !inside(a) || !inside(b) || !map.segment_free(a, b, inflate) || map.segment_clearance(a, b) <= 0.0 {
            continue;
        }
        let mut node = |f: usize, p: P2| *node_of.entry(f).or_insert_with(|| graph.add_node(p));
        let (na, nb) = (node(f0.fix().index(), a), node(f1.fix().index(), b));
        if na != nb {
            graph.add_edge(na, nb, (b - a).norm());
        }
    }
    let roadmap = graph.points.len();
    // the start and goal join the nearest node they see
    let join = |graph: &mut Graph, p: P2| -> Option<usize> {
        let mut order: Vec<usize> = (0..roadmap).collect();
        order.sort_by(|&i, &j| (graph.points[i] - p).norm_squared().total_cmp(&(graph.points[j] - p).norm_squared()));
        let near = order.into_iter().find(|&i| map.segment_free(p, graph.points[i], inflate))?;
        let id = graph.add_node(p);
        graph.add_edge(id, near, (graph.points[near] - p).norm());
        Some(id)
    };
    let (Some(start), Some(goal)) = (join(&mut graph, from), join(&mut graph, to)) else {
        return Err(MapError::Unreachable { expanded: 0 });
    };
    let (seq, expanded) = astar(&graph, start, goal, budget)?;
    let waypoints = seq.iter().map(|&i| graph.points[i]).collect();
    let edges = graph.edges().into_iter().filter(|&(a, b)| a < roadmap && b < roadmap).collect();
    graph.points.truncate(roadmap);
    Ok(MapPath {
        waypoints,
        reached: true,
        expanded,
        nodes: roadmap,
        time: t0.elapsed(),
        built: Built::Roadmap { nodes: graph.points, edges, grown: super::visibility::grown(map, inflate) },
    })
}
