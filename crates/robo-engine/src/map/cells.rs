//! Cell decomposition: exact (vertical trapezoids), approximate (a grid of free cells) and the quadtree.
//! Free space is cut into convex cells; neighbouring cells share a portal (a piece of their common side).
//! The search runs on the portals' midpoints (A*); the path found is then pulled tight through the channel of
//! cells it crosses (the funnel algorithm), which gives the shortest path inside that channel. Every segment
//! of it lies in the convex cells it crosses, so it is free.

use std::collections::HashMap;
use std::time::Instant;

use super::grid::square_blocked;
use super::search::{astar, Graph};
use super::{check_ends, cross, tick, Built, Map, MapError, MapPath, Shape, P2};
use crate::budget::Budget;

/// A convex cell: its corners counter-clockwise, from the lower left.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// The corners (four; a trapezoid's may repeat where it narrows to a point).
    pub corners: [P2; 4],
    /// Free, or (a quadtree's leaf) blocked or mixed at the smallest size.
    pub free: bool,
}

impl Cell {
    fn centroid(&self) -> P2 {
        self.corners.iter().sum::<P2>() / 4.0
    }

    fn contains(&self, p: P2, slack: f64) -> bool {
        (0..4).all(|k| {
            let (a, b) = (self.corners[k], self.corners[(k + 1) % 4]);
            (b - a).norm_squared() == 0.0 || cross(b - a, p - a) >= -slack * (b - a).norm()
        })
    }
}

/// The cells of free space and the portals between neighbours.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Decomposition {
    /// The cells (free ones, and the quadtree's blocked leaves).
    pub cells: Vec<Cell>,
    /// Two neighbouring free cells and the ends of the side piece they share.
    pub portals: Vec<(usize, usize, P2, P2)>,
}

/// The circle obstacles of the exact decomposition as polygons: the regular 32-gon around the circle.
fn polygons(map: &Map) -> Vec<Vec<P2>> {
    map.obstacles
        .iter()
        .map(|o| match o {
            Shape::Polygon(v) => v.clone(),
            Shape::Circle { center, radius } => {
                let m = 32;
                let r = radius / (std::f64::consts::PI / m as f64).cos();
                (0..m)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / m as f64;
                        center + P2::new(a.cos(), a.sin()) * r
                    })
                    .collect()
            }
        })
        .collect()
}

/// The exact vertical (trapezoidal) decomposition of a point robot's free space.
fn trapezoids(map: &Map, budget: &Budget) -> Result<Decomposition, MapError> {
    let (w, h) = (map.size.x, map.size.y);
    let polys = polygons(map);
    // the non-vertical sides, left end first; the floor and ceiling first of all
    let mut lines: Vec<(P2, P2)> = vec![(P2::new(0.0, 0.0), P2::new(w, 0.0)), (P2::new(0.0, h), P2::new(w, h))];
    let mut xs = vec![0.0, w];
    for v in &polys {
        for i in 0..v.len() {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            xs.push(a.x);
            if (a.x - b.x).abs() > 0.0 {
                lines.push(if a.x < b.x { (a, b) } else { (b, a) });
            }
        }
    }
    // where sides cross (overlapping obstacles, or a side leaving the map through the floor or the
    // ceiling), a slab ends too: within a slab every side is then straight inside the map
    let mut count = 0;
    for i in 0..lines.len() {
        for j in i + 1..lines.len() {
            count += 1;
            tick(budget, count)?;
            let ((a, b), (c, d)) = (lines[i], lines[j]);
            let (r, s) = (b - a, d - c);
            let den = cross(r, s);
            if den.abs() > 1e-300 {
                let t = cross(c - a, s) / den;
                let u = cross(c - a, r) / den;
                if t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0 {
                    xs.push(a.x + t * r.x);
                }
            }
        }
    }
    let slack = map.slack();
    xs.retain(|x| *x >= 0.0 && *x <= w);
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() <= slack);
    let y_at = |l: usize, x: f64| -> f64 {
        let (a, b) = lines[l];
        (a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)).clamp(0.0, h)
    };
    // a cell's midpoint is never on a side (it lies strictly between two lines, inside its slab)
    let blocked = |p: P2| polys.iter().any(|v| super::inside_polygon(v, p));
    // cells as (x0, x1, lower line, upper line)
    let mut cells: Vec<(f64, f64, usize, usize)> = Vec::new();
    let mut portals = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    for s in xs.windows(2) {
        let (xa, xb) = (s[0], s[1]);
        if xb - xa <= slack {
            continue;
        }
        let xm = 0.5 * (xa + xb);
        let mut across: Vec<usize> =
            (0..lines.len()).filter(|&l| lines[l].0.x <= xa + slack && lines[l].1.x >= xb - slack).collect();
        across.sort_by(|&i, &j| y_at(i, xm).total_cmp(&y_at(j, xm)).then(i.cmp(&j)));
        let mut now = Vec::new();
        for pair in across.windows(2) {
            let (lo, hi) = (pair[0], pair[1]);
            count += 1;
            tick(budget, count)?;
            let (ylo, yhi) = (y_at(lo, xm), y_at(hi, xm));
            if yhi - ylo <= slack || blocked(P2::new(xm, 0.5 * (ylo + yhi))) {
                continue;
            }
            // the same two sides as a cell of the last slab: one trapezoid
            let id = match open.iter().find(|&&c| cells[c].2 == lo && cells[c].3 == hi && cells[c].1 == xa) {
                Some(&c) => {
                    cells[c].1 = xb;
                    c
                }
                None => {
                    cells.push((xa, xb, lo, hi));
                    cells.len() - 1
                }
            };
            now.push(id);
        }
        for &p in &open {
            for &c in &now {
                if p == c {
                    continue;
                }
                let (p0, p1) = (y_at(cells[p].2, xa), y_at(cells[p].3, xa));
                let (c0, c1) = (y_at(cells[c].2, xa), y_at(cells[c].3, xa));
                let (y0, y1) = (p0.max(c0), p1.min(c1));
                if y1 - y0 > slack {
                    portals.push((p, c, P2::new(xa, y0), P2::new(xa, y1)));
                }
            }
        }
        open = now;
    }
    let cells = cells
        .iter()
        .map(|&(x0, x1, lo, hi)| Cell {
            corners: [
                P2::new(x0, y_at(lo, x0)),
                P2::new(x1, y_at(lo, x1)),
                P2::new(x1, y_at(hi, x1)),
                P2::new(x0, y_at(hi, x0)),
            ],
            free: true,
        })
        .collect();
    Ok(Decomposition { cells, portals })
}

/// Axis-aligned cells and an index grid of the finest size (`cols × rows`, each fine cell's leaf): the
/// portals between free leaves from the index grid.
fn rect_portals(cells: &[Cell], index: &[u32], cols: usize, rows: usize, fine: P2) -> Vec<(usize, usize, P2, P2)> {
    // (a, b, vertical) → the shared side's extent
    let mut shared: HashMap<(usize, usize), (P2, P2)> = HashMap::new();
    let mut add = |a: usize, b: usize, p: P2, q: P2| {
        if a == b || !cells[a].free || !cells[b].free {
            return;
        }
        let e = shared.entry((a.min(b), a.max(b))).or_insert((p, q));
        e.0 = e.0.inf(&p);
        e.1 = e.1.sup(&q);
    };
    for r in 0..rows {
        for c in 0..cols {
            let i = index[r * cols + c] as usize;
            if c + 1 < cols {
                let x = (c + 1) as f64 * fine.x;
                add(
                    i,
                    index[r * cols + c + 1] as usize,
                    P2::new(x, r as f64 * fine.y),
                    P2::new(x, (r + 1) as f64 * fine.y),
                );
            }
            if r + 1 < rows {
                let y = (r + 1) as f64 * fine.y;
                add(
                    i,
                    index[(r + 1) * cols + c] as usize,
                    P2::new(c as f64 * fine.x, y),
                    P2::new((c + 1) as f64 * fine.x, y),
                );
            }
        }
    }
    let mut out: Vec<_> = shared.into_iter().map(|((a, b), (p, q))| (a, b, p, q)).collect();
    out.sort_by_key(|x| (x.0, x.1));
    out
}

fn rect(lo: P2, hi: P2, free: bool) -> Cell {
    Cell { corners: [lo, P2::new(hi.x, lo.y), hi, P2::new(lo.x, hi.y)], free }
}

/// Whether a rectangle is free for a disc of radius `inflate`: of every obstacle and of the border.
fn rect_free(map: &Map, lo: P2, hi: P2, inflate: f64) -> bool {
    let slack = map.slack();
    lo.x.min(lo.y).min(map.size.x - hi.x).min(map.size.y - hi.y) >= inflate - slack
        && !map.obstacles.iter().any(|o| square_blocked(o, lo, hi, inflate, slack))
}

/// The approximate decomposition: a grid of cells at most `resolution` on a side, the free ones kept.
fn grid_cells(map: &Map, resolution: f64, inflate: f64, budget: &Budget) -> Result<Decomposition, MapError> {
    let (cols, rows) = super::grid_shape(map, resolution)?;
    let fine = P2::new(map.size.x / cols as f64, map.size.y / rows as f64);
    let mut cells = Vec::with_capacity(cols * rows);
    for r in 0..rows {
        for c in 0..cols {
            tick(budget, cells.len())?;
            let lo = P2::new(c as f64 * fine.x, r as f64 * fine.y);
            cells.push(rect(lo, lo + fine, rect_free(map, lo, lo + fine, inflate)));
        }
    }
    let index: Vec<u32> = (0..(cols * rows) as u32).collect();
    let portals = rect_portals(&cells, &index, cols, rows, fine);
    Ok(Decomposition { cells, portals })
}

/// The quadtree: the map split into four until a cell is free, inside an obstacle, or `min_size` on its
/// larger side (then it counts as blocked).
fn quad_cells(map: &Map, min_size: f64, inflate: f64, budget: &Budget) -> Result<Decomposition, MapError> {
    let side = super::quadtree_side(map, min_size)?;
    let fine = P2::new(map.size.x / side as f64, map.size.y / side as f64);
    let mut cells = Vec::new();
    let mut index = vec![0u32; side * side];
    // (fine column, fine row, fine cells per side)
    let mut stack = vec![(0usize, 0usize, side)];
    let mut count = 0;
    while let Some((c, r, n)) = stack.pop() {
        count += 1;
        tick(budget, count)?;
        let lo = P2::new(c as f64 * fine.x, r as f64 * fine.y);
        let hi = lo + fine * n as f64;
        let free = rect_free(map, lo, hi, inflate);
        let centre = 0.5 * (lo + hi);
        let full = map.clearance(centre) < inflate - 0.5 * (hi - lo).norm();
        if free || full || n == 1 {
            let id = cells.len() as u32;
            cells.push(rect(lo, hi, free));
            for rr in r..r + n {
                index[rr * side + c..rr * side + c + n].fill(id);
            }
        } else {
            let m = n / 2;
            stack.extend([(c, r, m), (c + m, r, m), (c, r + m, m), (c + m, r + m, m)]);
        }
    }
    let portals = rect_portals(&cells, &index, side, side, fine);
    Ok(Decomposition { cells, portals })
}

/// A path through a decomposition: A* over the portals' midpoints, then pulled tight through the channel.
fn through(map: &Map, d: Decomposition, from: P2, to: P2, budget: &Budget, t0: Instant) -> Result<MapPath, MapError> {
    let slack = 1e-9 * map.scale();
    let find = |p: P2, goal: bool| {
        d.cells.iter().position(|c| c.free && c.contains(p, slack)).ok_or(MapError::Coarse { goal })
    };
    let (cs, cg) = (find(from, false)?, find(to, true)?);
    let nodes = d.cells.iter().filter(|c| c.free).count();
    if cs == cg {
        return Ok(MapPath {
            waypoints: vec![from, to],
            reached: true,
            expanded: 1,
            nodes,
            time: t0.elapsed(),
            built: Built::Cells { cells: d, channel: vec![cs] },
        });
    }
    let mut g = Graph::default();
    let (start, goal) = (g.add_node(from), g.add_node(to));
    let mut of_cell: Vec<Vec<usize>> = vec![Vec::new(); d.cells.len()];
    of_cell[cs].push(start);
    of_cell[cg].push(goal);
    for (k, &(a, b, p, q)) in d.portals.iter().enumerate() {
        let id = g.add_node(0.5 * (p + q));
        debug_assert_eq!(id, k + 2);
        of_cell[a].push(id);
        of_cell[b].push(id);
    }
    for ids in &of_cell {
        for (i, &x) in ids.iter().enumerate() {
            for &y in &ids[i + 1..] {
                g.add_edge(x, y, (g.points[x] - g.points[y]).norm());
            }
        }
    }
    let (seq, expanded) = astar(&g, start, goal, budget)?;
    // the channel: the cells between consecutive nodes, and the portals crossed, oriented left/right
    let portals: Vec<usize> = seq[1..seq.len() - 1].iter().map(|&n| n - 2).collect();
    let mut channel = vec![cs];
    let mut gates = vec![(from, from)];
    for &k in &portals {
        let (a, b, p, q) = d.portals[k];
        let here = *channel.last().unwrap();
        let next = if a == here { b } else { a };
        let mid = 0.5 * (p + q);
        let ahead = d.cells[next].centroid() - d.cells[here].centroid();
        // p is on the left when it lies left of the direction of travel
        let left_first = cross(ahead, p - mid) > 0.0;
        gates.push(if left_first { (p, q) } else { (q, p) });
        channel.push(next);
    }
    gates.push((to, to));
    let waypoints = funnel(&gates);
    Ok(MapPath {
        waypoints,
        reached: true,
        expanded,
        nodes,
        time: t0.elapsed(),
        built: Built::Cells { cells: d, channel },
    })
}

/// The shortest path through a sequence of gates (left, right), the first and last a point: the funnel
/// algorithm (Lee & Preparata; in the "simple stupid" form of Mononen).
pub(crate) fn funnel(gates: &[(P2, P2)]) -> Vec<P2> {
    let orient = |a: P2, b: P2, c: P2| cross(b - a, c - a);
    let start = gates[0].0;
    let mut path = vec![start];
    let (mut apex, mut left, mut right) = (start, start, start);
    let (mut li, mut ri) = (0, 0);
    let mut i = 1;
    while i < gates.len() {
        let (l, r) = gates[i];
        // the right side moves in
        if orient(apex, right, r) >= 0.0 {
            if apex == right || orient(apex, left, r) < 0.0 {
                right = r;
                ri = i;
            } else {
                // it crossed the left side: the left corner is on the path
                apex = left;
                path.push(apex);
                right = apex;
                ri = li;
                i = li + 1;
                continue;
            }
        }
        // the left side moves in
        if orient(apex, left, l) <= 0.0 {
            if apex == left || orient(apex, right, l) > 0.0 {
                left = l;
                li = i;
            } else {
                apex = right;
                path.push(apex);
                left = apex;
                li = ri;
                i = ri + 1;
                continue;
            }
        }
        i += 1;
    }
    let goal = gates[gates.len() - 1].0;
    if path.last() != Some(&goal) {
        path.push(goal);
    }
    path.dedup();
    path
}

/// A path by cell decomposition: exact (trapezoids; a point robot) when `resolution` is None, else
/// approximate with cells at most `resolution` on a side for a disc of radius `inflate`.
pub fn cell_decomposition(
    map: &Map,
    from: P2,
    to: P2,
    resolution: Option<f64>,
    inflate: f64,
    budget: &Budget,
) -> Result<MapPath, MapError> {
    let t0 = Instant::now();
    let d = match resolution {
        None => {
            check_ends(map, from, to, 0.0)?;
            trapezoids(map, budget)?
        }
        Some(r) => {
            check_ends(map, from, to, inflate)?;
            grid_cells(map, r, inflate, budget)?
        }
    };
    through(map, d, from, to, budget, t0)
}

/// A path through a quadtree of cells at least `min_size` on their larger side, for a disc of radius
/// `inflate`.
pub fn quadtree(
    map: &Map,
    from: P2,
    to: P2,
    min_size: f64,
    inflate: f64,
    budget: &Budget,
) -> Result<MapPath, MapError> {
    let t0 = Instant::now();
    check_ends(map, from, to, inflate)?;
    let d = quad_cells(map, min_size, inflate, budget)?;
    through(map, d, from, to, budget, t0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn funnel_pulls_tight_around_a_corner() {
        // an L-shaped corridor: right along y ∈ [0, 1], then up along x ∈ [2, 3]
        let gates = [
            (P2::new(0.5, 0.5), P2::new(0.5, 0.5)),
            (P2::new(2.0, 1.0), P2::new(2.0, 0.0)),
            (P2::new(2.0, 1.0), P2::new(3.0, 1.0)),
            (P2::new(2.5, 3.0), P2::new(2.5, 3.0)),
        ];
        let p = funnel(&gates);
        assert_eq!(p, vec![P2::new(0.5, 0.5), P2::new(2.0, 1.0), P2::new(2.5, 3.0)]);
    }

    #[test]
    fn funnel_goes_straight_when_it_can() {
        let gates = [
            (P2::new(0.0, 0.5), P2::new(0.0, 0.5)),
            (P2::new(1.0, 1.0), P2::new(1.0, 0.0)),
            (P2::new(2.0, 1.0), P2::new(2.0, 0.0)),
            (P2::new(3.0, 0.5), P2::new(3.0, 0.5)),
        ];
        assert_eq!(funnel(&gates), vec![P2::new(0.0, 0.5), P2::new(3.0, 0.5)]);
    }
}
