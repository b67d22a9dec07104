//! 2-D maps for a point or disc robot and the classical planners of the lecture's chapter 7: A* and Dijkstra
//! on a grid, the visibility graph, the generalized Voronoi roadmap, exact (trapezoidal) and approximate cell
//! decomposition, the quadtree and potential fields.
//!
//! A map is a rectangle `[0, w] × [0, h]` with polygon and circle obstacles. A point is free when it is not
//! strictly inside an obstacle (touching is allowed: the visibility graph runs along obstacle edges); a disc
//! robot of radius `inflate` is free when its centre keeps at least `inflate` from every obstacle and from
//! the map's border. Every method returns the same [`MapPath`]: waypoints from the start exactly to the goal
//! exactly, joined by straight segments that are free, and what the method built, for pictures.

mod cells;
mod field;
mod grid;
mod search;
mod visibility;
mod voronoi;

use std::time::Duration;

use nalgebra::Vector2;

use crate::budget::{Budget, Exhausted};

pub use cells::{cell_decomposition, quadtree, Cell, Decomposition};
pub use field::{potential_field, FieldOptions};
pub use grid::{grid_search, Grid, GridOptions, Search};
pub use visibility::visibility_graph;
pub use voronoi::voronoi;

/// A point of the plane.
pub type P2 = Vector2<f64>;

/// The numerical slack of "touching is free" (relative to the map's size).
const SLACK: f64 = 1e-9;

/// An obstacle of a map.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A simple polygon, its corners in order (either orientation).
    Polygon(Vec<P2>),
    /// A disc.
    Circle {
        /// its centre
        center: P2,
        /// its radius (> 0)
        radius: f64,
    },
}

impl Shape {
    /// The signed distance of a point: negative inside.
    pub fn distance(&self, p: P2) -> f64 {
        match self {
            Shape::Circle { center, radius } => (p - center).norm() - radius,
            Shape::Polygon(v) => {
                let d = polygon_boundary_distance(v, p);
                if inside_polygon(v, p) {
                    -d
                } else {
                    d
                }
            }
        }
    }

    /// The point of the obstacle's boundary nearest to `p`.
    pub fn closest(&self, p: P2) -> P2 {
        match self {
            Shape::Circle { center, radius } => {
                let d = p - center;
                let n = d.norm();
                if n < 1e-300 {
                    center + Vector2::new(*radius, 0.0)
                } else {
                    center + d * (radius / n)
                }
            }
            Shape::Polygon(v) => {
                let mut best = (f64::INFINITY, v[0]);
                for i in 0..v.len() {
                    let c = closest_on_segment(v[i], v[(i + 1) % v.len()], p);
                    let d = (c - p).norm_squared();
                    if d < best.0 {
                        best = (d, c);
                    }
                }
                best.1
            }
        }
    }

    /// Its bounding box: lower and upper corner.
    pub fn bounds(&self) -> (P2, P2) {
        match self {
            Shape::Circle { center, radius } => (center.add_scalar(-radius), center.add_scalar(*radius)),
            Shape::Polygon(v) => v
                .iter()
                .fold((P2::repeat(f64::INFINITY), P2::repeat(f64::NEG_INFINITY)), |(lo, hi), p| (lo.inf(p), hi.sup(p))),
        }
    }

    /// The smallest distance between the segment a–b and the obstacle (0 when they meet).
    pub fn segment_distance(&self, a: P2, b: P2) -> f64 {
        match self {
            Shape::Circle { center, radius } => ((closest_on_segment(a, b, *center) - center).norm() - radius).max(0.0),
            Shape::Polygon(v) => {
                if inside_polygon(v, a) {
                    return 0.0;
                }
                let mut d = f64::INFINITY;
                for i in 0..v.len() {
                    d = d.min(segment_segment_distance(a, b, v[i], v[(i + 1) % v.len()]));
                    if d == 0.0 {
                        break;
                    }
                }
                d
            }
        }
    }

    /// Whether the segment a–b passes through the obstacle's interior (touching its boundary does not).
    pub fn segment_enters(&self, a: P2, b: P2, slack: f64) -> bool {
        match self {
            Shape::Circle { center, radius } => (closest_on_segment(a, b, *center) - center).norm() < radius - slack,
            Shape::Polygon(v) => {
                // the segment cut where it meets the boundary; a piece whose midpoint is strictly inside enters
                let mut ts = vec![0.0, 1.0];
                self.meets(a, b, slack, &mut ts);
                ts.sort_by(f64::total_cmp);
                let d = b - a;
                ts.windows(2).any(|w| {
                    w[1] - w[0] > 1e-12 && {
                        let m = a + d * (0.5 * (w[0] + w[1]));
                        inside_polygon(v, m) && polygon_boundary_distance(v, m) > slack
                    }
                })
            }
        }
    }

    /// The parameters t ∈ [0, 1] where the segment a + t(b − a) meets the obstacle's boundary (a circle:
    /// where it touches it).
    fn meets(&self, a: P2, b: P2, slack: f64, ts: &mut Vec<f64>) {
        let d = b - a;
        match self {
            Shape::Circle { center, radius } => {
                let l2 = d.norm_squared();
                if l2 > 0.0 {
                    let t = ((center - a).dot(&d) / l2).clamp(0.0, 1.0);
                    if ((a + d * t - center).norm() - radius).abs() <= slack {
                        ts.push(t);
                    }
                }
            }
            Shape::Polygon(v) => {
                for i in 0..v.len() {
                    let (p, q) = (v[i], v[(i + 1) % v.len()]);
                    let e = q - p;
                    let den = cross(d, e);
                    if den.abs() > 1e-300 {
                        let t = cross(p - a, e) / den;
                        let u = cross(p - a, d) / den;
                        if (-1e-12..=1.0 + 1e-12).contains(&u) && (0.0..=1.0).contains(&t) {
                            ts.push(t);
                        }
                    }
                    // the polygon's corners on the segment
                    let l2 = d.norm_squared();
                    if l2 > 0.0 {
                        let t = (p - a).dot(&d) / l2;
                        if (0.0..=1.0).contains(&t) && (a + d * t - p).norm() <= slack {
                            ts.push(t);
                        }
                    }
                }
            }
        }
    }
}

/// A 2-D map: its size and its obstacles.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// Width and height: the map is `[0, w] × [0, h]`.
    pub size: P2,
    /// The obstacles.
    pub obstacles: Vec<Shape>,
}

impl Map {
    /// The larger side.
    pub fn scale(&self) -> f64 {
        self.size.x.max(self.size.y)
    }

    fn slack(&self) -> f64 {
        SLACK * self.scale()
    }

    /// The distance of a point from the map's border (negative outside).
    pub fn border_distance(&self, p: P2) -> f64 {
        p.x.min(p.y).min(self.size.x - p.x).min(self.size.y - p.y)
    }

    /// The signed distance from the nearest obstacle and which one (None: no obstacles).
    pub fn nearest(&self, p: P2) -> (f64, Option<usize>) {
        let mut best = (f64::INFINITY, None);
        for (i, o) in self.obstacles.iter().enumerate() {
            let d = o.distance(p);
            if d < best.0 {
                best = (d, Some(i));
            }
        }
        best
    }

    /// The clearance of a point: its distance from the nearest obstacle or the border, negative inside one.
    pub fn clearance(&self, p: P2) -> f64 {
        self.nearest(p).0.min(self.border_distance(p))
    }

    /// The smallest clearance along the segment a–b (obstacles and border).
    pub fn segment_clearance(&self, a: P2, b: P2) -> f64 {
        let border = self.border_distance(a).min(self.border_distance(b));
        self.obstacles.iter().fold(border, |m, o| m.min(o.segment_distance(a, b)))
    }

    /// Whether a disc of radius `inflate` (a point for 0) at p is free.
    pub fn point_free(&self, p: P2, inflate: f64) -> bool {
        let s = self.slack();
        self.border_distance(p) >= inflate - s && self.nearest(p).0 >= inflate - s
    }

    /// Whether the segment a–b is free for a disc of radius `inflate` (a point for 0: touching allowed).
    pub fn segment_free(&self, a: P2, b: P2, inflate: f64) -> bool {
        let s = self.slack();
        if self.border_distance(a).min(self.border_distance(b)) < inflate - s {
            return false;
        }
        let (lo, hi) = (a.inf(&b).add_scalar(-inflate - s), a.sup(&b).add_scalar(inflate + s));
        let near = |o: &&Shape| {
            let (olo, ohi) = o.bounds();
            !(olo.x > hi.x || olo.y > hi.y || ohi.x < lo.x || ohi.y < lo.y)
        };
        if inflate > s {
            return self.obstacles.iter().filter(near).all(|o| o.segment_distance(a, b) >= inflate - s);
        }
        if self.obstacles.iter().filter(near).any(|o| o.segment_enters(a, b, s)) {
            return false;
        }
        // a point robot may touch an obstacle, but not squeeze between two that touch (or an obstacle and the
        // border): a piece of the segment along a boundary with no free side is blocked
        let mut ts = vec![0.0, 1.0];
        for o in self.obstacles.iter().filter(near) {
            if o.segment_distance(a, b) <= s {
                o.meets(a, b, s, &mut ts);
            }
        }
        let on_border = |p: P2| self.border_distance(p) <= s;
        if ts.len() == 2 && !on_border(a) && !on_border(b) {
            return true;
        }
        ts.sort_by(f64::total_cmp);
        let d = b - a;
        let normal = P2::new(-d.y, d.x) / d.norm().max(1e-300);
        let e = 1e3 * s;
        let blocked = |p: P2| self.border_distance(p) < 0.0 || self.obstacles.iter().any(|o| o.distance(p) < 0.0);
        !ts.windows(2).any(|w| {
            w[1] - w[0] > 1e-9 && {
                let m = a + d * (0.5 * (w[0] + w[1]));
                blocked(m + normal * e) && blocked(m - normal * e)
            }
        })
    }

    /// The smallest clearance along a polyline.
    pub fn path_clearance(&self, points: &[P2]) -> f64 {
        match points {
            [] => f64::INFINITY,
            [p] => self.clearance(*p),
            _ => points.windows(2).fold(f64::INFINITY, |m, w| m.min(self.segment_clearance(w[0], w[1]))),
        }
    }
}

/// What a method built, for its picture.
#[derive(Clone, Debug, PartialEq)]
pub enum Built {
    /// An occupancy grid and the cells the search expanded.
    Grid {
        /// the grid
        grid: Grid,
        /// expanded cells, by index
        expanded: Vec<u32>,
    },
    /// A roadmap (visibility graph, Voronoi roadmap) and the obstacles as the robot sees them (grown).
    Roadmap {
        /// nodes
        nodes: Vec<P2>,
        /// edges between nodes
        edges: Vec<(usize, usize)>,
        /// the obstacles grown by the robot's radius, as polygons (empty when not grown)
        grown: Vec<Vec<P2>>,
    },
    /// A decomposition into cells and the channel of cells the path runs through.
    Cells {
        /// the decomposition
        cells: Decomposition,
        /// the cells of the channel, start to goal
        channel: Vec<usize>,
    },
    /// A potential field: its negative gradient (the force) sampled on a grid.
    Field {
        /// sample points
        at: Vec<P2>,
        /// the unit force there (zero inside obstacles)
        force: Vec<P2>,
        /// where it stopped in a local minimum
        minimum: Option<P2>,
    },
}

/// A path on a map.
#[derive(Clone, Debug, PartialEq)]
pub struct MapPath {
    /// From the start to the goal (or, for a potential field in a local minimum, to where it stopped).
    pub waypoints: Vec<P2>,
    /// Whether it reaches the goal.
    pub reached: bool,
    /// Nodes, cells or steps the method expanded.
    pub expanded: usize,
    /// Nodes of its graph (grid cells, roadmap nodes, cells).
    pub nodes: usize,
    /// Wall time.
    pub time: Duration,
    /// What the method built.
    pub built: Built,
}

impl MapPath {
    /// The length of the polyline.
    pub fn length(&self) -> f64 {
        self.waypoints.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }
}

/// Why a method found no path.
#[derive(Clone, Debug, PartialEq)]
pub enum MapError {
    /// The start (or the goal) lies outside the map.
    Outside {
        /// the goal, not the start
        goal: bool,
    },
    /// The start (or the goal) lies inside an obstacle (or closer to it than the robot's radius).
    Blocked {
        /// the goal, not the start
        goal: bool,
        /// the obstacle (None: the map's border)
        obstacle: Option<usize>,
        /// the point's clearance
        clearance: f64,
    },
    /// The start (or goal) is free but its grid cell or cell is not (the cells are too coarse there).
    Coarse {
        /// the goal, not the start
        goal: bool,
    },
    /// Start and goal are not connected in what the method built.
    Unreachable {
        /// nodes expanded before giving up
        expanded: usize,
    },
    /// The resolution asks for more cells than the limit.
    TooFine {
        /// cells asked for
        cells: f64,
        /// the limit
        limit: usize,
    },
    /// The budget (steps, time, interrupt) ran out.
    Stopped(Exhausted),
}

impl From<Exhausted> for MapError {
    fn from(e: Exhausted) -> MapError {
        MapError::Stopped(e)
    }
}

/// Checks the start and goal: inside the map and free for a disc of radius `inflate`.
pub fn check_ends(map: &Map, from: P2, to: P2, inflate: f64) -> Result<(), MapError> {
    for (goal, p) in [(false, from), (true, to)] {
        if !(p.x >= 0.0 && p.y >= 0.0 && p.x <= map.size.x && p.y <= map.size.y) {
            return Err(MapError::Outside { goal });
        }
        if !map.point_free(p, inflate) {
            let (d, obstacle) = map.nearest(p);
            let border = map.border_distance(p);
            let (obstacle, clearance) = if border < d { (None, border) } else { (obstacle, d) };
            return Err(MapError::Blocked { goal, obstacle, clearance });
        }
    }
    Ok(())
}

/// Shortcutting: `iterations` times, two random points of the path (on its segments) joined directly when
/// the segment between them is free for a disc of radius `inflate`. The length never grows; the ends stay.
pub fn shortcut(
    map: &Map,
    path: &[P2],
    inflate: f64,
    iterations: usize,
    seed: u64,
    budget: &Budget,
) -> Result<Vec<P2>, Exhausted> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
    let mut w = path.to_vec();
    for k in 0..iterations {
        tick(budget, k)?;
        if w.len() < 3 {
            break;
        }
        let (i, j) = (rng.random_range(0..w.len() - 1), rng.random_range(0..w.len() - 1));
        let (i, j) = (i.min(j), i.max(j));
        let (s, t) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        // two points on one segment: nothing to cut
        if j == i {
            continue;
        }
        let (a, b) = (w[i] + (w[i + 1] - w[i]) * s, w[j] + (w[j + 1] - w[j]) * t);
        let old = (w[i + 1] - a).norm()
            + w[i + 1..=j].windows(2).map(|p| (p[1] - p[0]).norm()).sum::<f64>()
            + (b - w[j]).norm();
        if (b - a).norm() >= old - 1e-12 || !map.segment_free(a, b, inflate) {
            continue;
        }
        let mut next = w[..=i].to_vec();
        next.extend([a, b]);
        next.extend_from_slice(&w[j + 1..]);
        next.dedup();
        w = next;
    }
    drop_collinear(&mut w);
    Ok(w)
}

/// The limit on cells of a grid or decomposition (so a slip in `resolution:` is an error, not a hang).
pub const CELL_LIMIT: usize = 1 << 24;

/// The columns and rows of a grid of cells at most `resolution` on a side that tiles the map (an error
/// beyond [`CELL_LIMIT`] cells).
pub fn grid_shape(map: &Map, resolution: f64) -> Result<(usize, usize), MapError> {
    let (cols, rows) = ((map.size.x / resolution).ceil().max(1.0), (map.size.y / resolution).ceil().max(1.0));
    if cols * rows > CELL_LIMIT as f64 {
        return Err(MapError::TooFine { cells: cols * rows, limit: CELL_LIMIT });
    }
    Ok((cols as usize, rows as usize))
}

/// The smallest cells of a quadtree along a side, a power of two (its index grid is this squared): cells
/// at most `min_size` on their larger side (an error beyond [`CELL_LIMIT`] cells).
pub fn quadtree_side(map: &Map, min_size: f64) -> Result<usize, MapError> {
    let depth = (map.scale() / min_size).log2().ceil().max(0.0);
    if depth > 12.0 {
        return Err(MapError::TooFine { cells: 4f64.powf(depth), limit: CELL_LIMIT });
    }
    Ok(1 << depth as u32)
}

/// Spends budget every `chunk` steps of a loop.
pub(crate) fn tick(budget: &Budget, i: usize) -> Result<(), Exhausted> {
    if i.is_multiple_of(1024) {
        budget.spend(1024)?;
    }
    Ok(())
}

/// The z component of the cross product.
pub(crate) fn cross(a: P2, b: P2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The point of the segment a–b nearest to p.
pub fn closest_on_segment(a: P2, b: P2, p: P2) -> P2 {
    let d = b - a;
    let l2 = d.norm_squared();
    if l2 <= 0.0 {
        return a;
    }
    a + d * ((p - a).dot(&d) / l2).clamp(0.0, 1.0)
}

/// Whether p lies inside the polygon (crossing number; boundary points may go either way).
pub fn inside_polygon(v: &[P2], p: P2) -> bool {
    let mut inside = false;
    let mut j = v.len() - 1;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

fn polygon_boundary_distance(v: &[P2], p: P2) -> f64 {
    (0..v.len()).map(|i| (closest_on_segment(v[i], v[(i + 1) % v.len()], p) - p).norm()).fold(f64::INFINITY, f64::min)
}

/// The distance between the segments a–b and c–d (0 when they cross or touch).
pub fn segment_segment_distance(a: P2, b: P2, c: P2, d: P2) -> f64 {
    let (r, s) = (b - a, d - c);
    let den = cross(r, s);
    if den.abs() > 1e-300 {
        let t = cross(c - a, s) / den;
        let u = cross(c - a, r) / den;
        if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
            return 0.0;
        }
    }
    [
        (closest_on_segment(c, d, a) - a).norm(),
        (closest_on_segment(c, d, b) - b).norm(),
        (closest_on_segment(a, b, c) - c).norm(),
        (closest_on_segment(a, b, d) - d).norm(),
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min)
}

/// The signed area of a polygon (positive counter-clockwise).
pub fn signed_area(v: &[P2]) -> f64 {
    0.5 * (0..v.len()).map(|i| cross(v[i], v[(i + 1) % v.len()])).sum::<f64>()
}

/// Removes consecutive waypoints that lie on one straight line (the polyline stays the same).
pub(crate) fn drop_collinear(points: &mut Vec<P2>) {
    if points.len() < 3 {
        return;
    }
    let mut out: Vec<P2> = Vec::with_capacity(points.len());
    for &p in points.iter() {
        if let [.., a, b] = out[..] {
            let (u, w) = (b - a, p - b);
            if cross(u, w).abs() <= 1e-12 * u.norm() * w.norm() && u.dot(&w) > 0.0 {
                out.pop();
            }
        }
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    *points = out;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Shape {
        Shape::Polygon(vec![P2::new(2.0, 2.0), P2::new(4.0, 2.0), P2::new(4.0, 4.0), P2::new(2.0, 4.0)])
    }

    #[test]
    fn signed_distance_of_a_square_and_a_disc() {
        let s = square();
        assert!((s.distance(P2::new(3.0, 3.0)) + 1.0).abs() < 1e-15);
        assert!((s.distance(P2::new(5.0, 3.0)) - 1.0).abs() < 1e-15);
        assert!((s.distance(P2::new(5.0, 5.0)) - 2f64.sqrt()).abs() < 1e-15);
        let c = Shape::Circle { center: P2::new(1.0, 1.0), radius: 0.5 };
        assert!((c.distance(P2::new(1.0, 3.0)) - 1.5).abs() < 1e-15);
    }

    #[test]
    fn segments_along_an_edge_touch_but_do_not_enter() {
        let s = square();
        let slack = 1e-9;
        assert!(!s.segment_enters(P2::new(2.0, 2.0), P2::new(4.0, 2.0), slack), "along an edge");
        assert!(!s.segment_enters(P2::new(0.0, 0.0), P2::new(2.0, 2.0), slack), "to a corner");
        assert!(!s.segment_enters(P2::new(0.0, 4.0), P2::new(4.0, 0.0), slack), "through a corner? no: 2,2 only");
        assert!(s.segment_enters(P2::new(2.0, 2.0), P2::new(4.0, 4.0), slack), "the diagonal");
        assert!(s.segment_enters(P2::new(0.0, 3.0), P2::new(6.0, 3.0), slack), "straight through");
        assert!(!s.segment_enters(P2::new(0.0, 5.0), P2::new(6.0, 5.0), slack), "above");
    }

    #[test]
    fn segment_distances_against_a_dense_sweep() {
        let s = square();
        let (a, b) = (P2::new(0.0, 5.0), P2::new(6.0, 4.5));
        let sweep = (0..=10000).map(|i| s.distance(a + (b - a) * (i as f64 / 10000.0))).fold(f64::INFINITY, f64::min);
        assert!((s.segment_distance(a, b) - sweep).abs() < 1e-6);
    }

    #[test]
    fn collinear_waypoints_merge() {
        let mut p = vec![P2::new(0.0, 0.0), P2::new(1.0, 1.0), P2::new(2.0, 2.0), P2::new(2.0, 3.0)];
        drop_collinear(&mut p);
        assert_eq!(p, vec![P2::new(0.0, 0.0), P2::new(2.0, 2.0), P2::new(2.0, 3.0)]);
    }
}
