//! A* and Dijkstra on an occupancy grid. The grid tiles the map exactly; a cell is blocked when its closed
//! square meets an obstacle's interior (or comes closer to it than the robot's radius), so a straight move
//! between the centres of two free neighbours is free. Diagonal moves need both side cells free (no corner
//! cutting). A* uses the octile distance (the exact 8-connected distance on an empty grid), which is
//! admissible and consistent, so it finds a path of the same cost as Dijkstra.

use std::collections::BinaryHeap;
use std::time::Instant;

use super::{check_ends, drop_collinear, tick, Built, Map, MapError, MapPath, Shape, P2};
use crate::budget::Budget;

/// An occupancy grid over `[0, cols·cell.x] × [0, rows·cell.y]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Cells per row.
    pub cols: usize,
    /// Rows.
    pub rows: usize,
    /// A cell's width and height.
    pub cell: P2,
    /// Row-major, row 0 at y = 0: true where blocked.
    pub blocked: Vec<bool>,
}

/// What a grid search found: the cells from start to goal and their cost (None: unreachable), and the cells
/// it expanded, in order.
pub type Search = (Option<(Vec<u32>, f64)>, Vec<u32>);

/// The settings of a grid search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridOptions {
    /// The largest cell side.
    pub resolution: f64,
    /// 4 or 8 neighbours.
    pub connect: usize,
    /// The robot's radius (0: a point).
    pub inflate: f64,
    /// A* (true) or Dijkstra (false).
    pub heuristic: bool,
}

impl Grid {
    /// The grid of a map: cells at most `resolution` on a side, blocked for a disc of radius `inflate`.
    pub fn of_map(map: &Map, resolution: f64, inflate: f64, budget: &Budget) -> Result<Grid, MapError> {
        let (cols, rows) = super::grid_shape(map, resolution)?;
        let cell = P2::new(map.size.x / cols as f64, map.size.y / rows as f64);
        let mut blocked = vec![false; cols * rows];
        let slack = map.slack();
        // the border: cells closer to it than the radius
        if inflate > slack {
            for r in 0..rows {
                for c in 0..cols {
                    let lo = P2::new(c as f64 * cell.x, r as f64 * cell.y);
                    let hi = lo + cell;
                    if lo.x.min(lo.y).min(map.size.x - hi.x).min(map.size.y - hi.y) < inflate - slack {
                        blocked[r * cols + c] = true;
                    }
                }
            }
        }
        let mut count = 0;
        for o in &map.obstacles {
            let (olo, ohi) = o.bounds();
            let c0 = (((olo.x - inflate) / cell.x).floor().max(0.0) as usize).min(cols);
            let c1 = (((ohi.x + inflate) / cell.x).floor().max(0.0) as usize + 1).min(cols);
            let r0 = (((olo.y - inflate) / cell.y).floor().max(0.0) as usize).min(rows);
            let r1 = (((ohi.y + inflate) / cell.y).floor().max(0.0) as usize + 1).min(rows);
            for r in r0..r1 {
                for c in c0..c1 {
                    count += 1;
                    tick(budget, count)?;
                    let i = r * cols + c;
                    if blocked[i] {
                        continue;
                    }
                    let lo = P2::new(c as f64 * cell.x, r as f64 * cell.y);
                    if square_blocked(o, lo, lo + cell, inflate, slack) {
                        blocked[i] = true;
                    }
                }
            }
        }
        Ok(Grid { cols, rows, cell, blocked })
    }

    /// The cell a point lies in (points on the far border in the last cell).
    pub fn cell_of(&self, p: P2) -> usize {
        let c = ((p.x / self.cell.x).floor().max(0.0) as usize).min(self.cols - 1);
        let r = ((p.y / self.cell.y).floor().max(0.0) as usize).min(self.rows - 1);
        r * self.cols + c
    }

    /// The centre of a cell.
    pub fn centre(&self, i: usize) -> P2 {
        P2::new(((i % self.cols) as f64 + 0.5) * self.cell.x, ((i / self.cols) as f64 + 0.5) * self.cell.y)
    }

    /// The cheapest cell sequence from `start` to `goal` (cell indices) with its cost, and the cells expanded
    /// in order; None when the goal cannot be reached.
    pub fn search(
        &self,
        start: usize,
        goal: usize,
        connect: usize,
        heuristic: bool,
        budget: &Budget,
    ) -> Result<Search, MapError> {
        let (cols, rows) = (self.cols as i64, self.rows as i64);
        let (wx, wy) = (self.cell.x, self.cell.y);
        let diag = wx.hypot(wy);
        let (gc, gr) = ((goal % self.cols) as i64, (goal / self.cols) as i64);
        let h = |i: usize| -> f64 {
            if !heuristic {
                return 0.0;
            }
            let dx = ((i % self.cols) as i64 - gc).abs() as f64;
            let dy = ((i / self.cols) as i64 - gr).abs() as f64;
            if connect == 4 {
                dx * wx + dy * wy
            } else if dx >= dy {
                dy * diag + (dx - dy) * wx
            } else {
                dx * diag + (dy - dx) * wy
            }
        };
        let n = self.blocked.len();
        let mut g = vec![f64::INFINITY; n];
        let mut parent = vec![u32::MAX; n];
        let mut closed = vec![false; n];
        let mut expanded = Vec::new();
        let mut heap = BinaryHeap::new();
        g[start] = 0.0;
        heap.push(super::search::Open { f: h(start), g: 0.0, node: start });
        const MOVES: [(i64, i64); 8] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
        while let Some(super::search::Open { node, g: gn, .. }) = heap.pop() {
            if closed[node] || gn > g[node] {
                continue;
            }
            closed[node] = true;
            expanded.push(node as u32);
            tick(budget, expanded.len())?;
            if node == goal {
                let mut seq = vec![goal as u32];
                while *seq.last().unwrap() as usize != start {
                    seq.push(parent[*seq.last().unwrap() as usize]);
                }
                seq.reverse();
                return Ok((Some((seq, gn)), expanded));
            }
            let (c, r) = ((node % self.cols) as i64, (node / self.cols) as i64);
            for &(dc, dr) in &MOVES[..connect] {
                let (nc, nr) = (c + dc, r + dr);
                if nc < 0 || nr < 0 || nc >= cols || nr >= rows {
                    continue;
                }
                let m = (nr * cols + nc) as usize;
                if self.blocked[m] || closed[m] {
                    continue;
                }
                let step = if dc == 0 {
                    wy
                } else if dr == 0 {
                    wx
                } else {
                    // no corner cutting: both side cells free
                    if self.blocked[(r * cols + nc) as usize] || self.blocked[(nr * cols + c) as usize] {
                        continue;
                    }
                    diag
                };
                let ng = gn + step;
                if ng < g[m] {
                    g[m] = ng;
                    parent[m] = node as u32;
                    heap.push(super::search::Open { f: ng + h(m), g: ng, node: m });
                }
            }
        }
        Ok((None, expanded))
    }
}

/// Whether the closed square lo–hi meets the obstacle's interior (`inflate` 0) or comes closer to it than
/// `inflate`.
pub(crate) fn square_blocked(o: &Shape, lo: P2, hi: P2, inflate: f64, slack: f64) -> bool {
    let centre = 0.5 * (lo + hi);
    let half_diagonal = 0.5 * (hi - lo).norm();
    let d = o.distance(centre);
    if d >= inflate + half_diagonal {
        return false;
    }
    if d < inflate - slack {
        return true;
    }
    let corners = [lo, P2::new(hi.x, lo.y), hi, P2::new(lo.x, hi.y)];
    let sides = (0..4).map(|k| (corners[k], corners[(k + 1) % 4]));
    match o {
        // the square's point nearest the centre
        Shape::Circle { center, radius } => (center.sup(&lo).inf(&hi) - center).norm() - radius < inflate - slack,
        Shape::Polygon(v) => {
            if inflate > slack {
                sides.map(|(a, b)| o.segment_distance(a, b)).fold(f64::INFINITY, f64::min) < inflate - slack
                    || v.iter().any(|p| p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y)
            } else {
                v.iter().any(|p| p.x > lo.x + slack && p.x < hi.x - slack && p.y > lo.y + slack && p.y < hi.y - slack)
                    || sides.clone().any(|(a, b)| o.segment_enters(a, b, slack))
                    || d < -slack
            }
        }
    }
}

/// A* (`heuristic: true`) or Dijkstra on the map's grid from one point to another.
pub fn grid_search(map: &Map, from: P2, to: P2, opts: &GridOptions, budget: &Budget) -> Result<MapPath, MapError> {
    let t0 = Instant::now();
    check_ends(map, from, to, opts.inflate)?;
    let grid = Grid::of_map(map, opts.resolution, opts.inflate, budget)?;
    let (s, g) = (grid.cell_of(from), grid.cell_of(to));
    for (goal, c) in [(false, s), (true, g)] {
        if grid.blocked[c] {
            return Err(MapError::Coarse { goal });
        }
    }
    let (found, expanded) = grid.search(s, g, opts.connect, opts.heuristic, budget)?;
    let Some((cells, _)) = found else {
        return Err(MapError::Unreachable { expanded: expanded.len() });
    };
    let mut waypoints = vec![from];
    // within one cell the straight segment is free (the cell is convex and free)
    if cells.len() > 1 {
        waypoints.extend(cells.iter().map(|&i| grid.centre(i as usize)));
    }
    waypoints.push(to);
    drop_collinear(&mut waypoints);
    Ok(MapPath {
        waypoints,
        reached: true,
        expanded: expanded.len(),
        nodes: grid.blocked.iter().filter(|b| !**b).count(),
        time: t0.elapsed(),
        built: Built::Grid { grid, expanded },
    })
}
