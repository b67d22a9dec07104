//! The visibility graph, exact for a point robot among polygons and for a disc robot (obstacles grown by
//! its radius). The grown obstacles are unions of discs at the polygons' convex corners (radius `inflate`)
//! and of the circle obstacles (radius r + inflate) with the offset edges between them, so a shortest path
//! is a chain of segments tangent to those discs and of arcs around them. Every site is such a disc (the
//! start and goal are discs of radius 0); the graph holds the free common tangents of every pair and the
//! free arcs between the tangent points on each disc. An arc is walked as its circumscribed polygon (corners
//! 2° apart at most), so every waypoint segment keeps the radius and the length is that of the waypoints.

use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use std::time::Instant;

use super::search::{astar, Graph};
use super::{check_ends, cross, signed_area, tick, Built, Map, MapError, MapPath, Shape, P2};
use crate::budget::Budget;

/// The largest angle one segment of an arc spans.
const ARC_STEP: f64 = 2.0 * PI / 180.0;

struct Site {
    centre: P2,
    radius: f64,
    /// for a polygon corner: its two neighbours (a segment leaving the corner between them enters the polygon)
    corner: Option<(P2, P2)>,
}

/// The shortest path from `from` to `to` for a disc of radius `inflate` (0: a point).
pub fn visibility_graph(map: &Map, from: P2, to: P2, inflate: f64, budget: &Budget) -> Result<MapPath, MapError> {
    let t0 = Instant::now();
    check_ends(map, from, to, inflate)?;
    if from == to {
        let built = Built::Roadmap { nodes: vec![from], edges: Vec::new(), grown: grown(map, inflate) };
        return Ok(MapPath {
            waypoints: vec![from, to],
            reached: true,
            expanded: 0,
            nodes: 1,
            time: t0.elapsed(),
            built,
        });
    }
    let mut sites =
        vec![Site { centre: from, radius: 0.0, corner: None }, Site { centre: to, radius: 0.0, corner: None }];
    for o in &map.obstacles {
        match o {
            Shape::Circle { center, radius } => {
                sites.push(Site { centre: *center, radius: radius + inflate, corner: None })
            }
            Shape::Polygon(v) => {
                let turn = signed_area(v).signum();
                let n = v.len();
                for i in 0..n {
                    let (u, p, w) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
                    if turn * cross(p - u, w - p) > 0.0 {
                        sites.push(Site { centre: p, radius: inflate, corner: Some((u, w)) });
                    }
                }
            }
        }
    }
    let mut graph = Graph::default();
    // the nodes on each site, by angle (a site of radius 0 has one); the start and goal first
    let mut on_site: Vec<Vec<(f64, usize)>> = vec![Vec::new(); sites.len()];
    on_site[0].push((0.0, graph.add_node(from)));
    on_site[1].push((0.0, graph.add_node(to)));
    let node_at = |graph: &mut Graph, on_site: &mut Vec<Vec<(f64, usize)>>, s: usize, n: P2| -> usize {
        let site = &sites[s];
        let angle = if site.radius > 0.0 { (n.y - site.centre.y).atan2(n.x - site.centre.x) } else { 0.0 };
        if let Some(&(_, id)) = on_site[s].iter().find(|(a, _)| (a - angle).abs() < 1e-12) {
            return id;
        }
        let id = graph.add_node(n);
        on_site[s].push((angle, id));
        id
    };
    let mut count = 0;
    for i in 0..sites.len() {
        for j in i + 1..sites.len() {
            for (a, b) in tangents(&sites[i], &sites[j]) {
                count += 1;
                tick(budget, count)?;
                if !supporting(&sites[i], a, b) || !supporting(&sites[j], b, a) || !map.segment_free(a, b, inflate) {
                    continue;
                }
                let na = node_at(&mut graph, &mut on_site, i, a);
                let nb = node_at(&mut graph, &mut on_site, j, b);
                if na != nb {
                    graph.add_edge(na, nb, (b - a).norm());
                }
            }
        }
    }
    // arcs between neighbouring tangent points on a disc: between two nodes the shorter free one, its
    // corners from the lower node to the higher
    let mut arcs: HashMap<(usize, usize), (f64, Vec<P2>)> = HashMap::new();
    for (s, nodes) in on_site.iter_mut().enumerate() {
        let site = &sites[s];
        if site.radius <= 0.0 || nodes.len() < 2 {
            continue;
        }
        nodes.sort_by(|x, y| x.0.total_cmp(&y.0));
        for k in 0..nodes.len() {
            let (a0, na) = nodes[k];
            let (mut a1, nb) = nodes[(k + 1) % nodes.len()];
            if a1 <= a0 {
                a1 += TAU;
            }
            let mut chain = arc(site.centre, site.radius, a0, a1);
            if na == nb || !chain.windows(2).all(|w| map.segment_free(w[0], w[1], inflate)) {
                continue;
            }
            let cost: f64 = chain.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
            if na > nb {
                chain.reverse();
            }
            let key = (na.min(nb), na.max(nb));
            if arcs.get(&key).is_none_or(|(c, _)| cost < *c) {
                arcs.insert(key, (cost, chain));
            }
        }
    }
    let mut keys: Vec<_> = arcs.keys().copied().collect();
    keys.sort_unstable();
    for (a, b) in keys {
        graph.add_edge(a, b, arcs[&(a, b)].0);
    }
    let (seq, expanded) = astar(&graph, 0, 1, budget)?;
    let mut waypoints = vec![graph.points[seq[0]]];
    for w in seq.windows(2) {
        // an arc joins two nodes of one disc, a tangent nodes of two discs: a pair is one or the other
        match arcs.get(&(w[0].min(w[1]), w[0].max(w[1]))) {
            Some((_, chain)) if w[0] < w[1] => waypoints.extend_from_slice(&chain[1..]),
            Some((_, chain)) => waypoints.extend(chain.iter().rev().skip(1)),
            None => waypoints.push(graph.points[w[1]]),
        }
    }
    *waypoints.first_mut().unwrap() = from;
    *waypoints.last_mut().unwrap() = to;
    Ok(MapPath {
        waypoints,
        reached: true,
        expanded,
        nodes: graph.points.len(),
        time: t0.elapsed(),
        built: Built::Roadmap { nodes: graph.points.clone(), edges: graph.edges(), grown: grown(map, inflate) },
    })
}

/// The common tangent segments of two discs (radius 0 allowed): up to four, one for two points.
fn tangents(s: &Site, t: &Site) -> Vec<(P2, P2)> {
    let d = t.centre - s.centre;
    let l = d.norm();
    if l < 1e-12 {
        return Vec::new();
    }
    if s.radius == 0.0 && t.radius == 0.0 {
        return vec![(s.centre, t.centre)];
    }
    let (u, perp) = (d / l, P2::new(-d.y, d.x) / l);
    let mut out = Vec::new();
    // tangent points s + r₁n and t + σr₂n with n·d = r₁ − σr₂
    for sigma in [1.0, -1.0] {
        if sigma < 0.0 && (s.radius == 0.0 || t.radius == 0.0) {
            break; // the inner tangents of a point are its outer ones
        }
        let k = (s.radius - sigma * t.radius) / l;
        if k.abs() > 1.0 {
            continue;
        }
        let side = (1.0 - k * k).max(0.0).sqrt();
        for pm in [1.0, -1.0] {
            let n = u * k + perp * (pm * side);
            out.push((s.centre + n * s.radius, t.centre + n * (sigma * t.radius)));
        }
    }
    out
}

/// Whether the segment from a (on site s) to b leaves a polygon corner without cutting into the polygon:
/// both neighbours of the corner lie on one side of the line (only checked for point corners).
fn supporting(s: &Site, a: P2, b: P2) -> bool {
    match s.corner {
        Some((u, w)) if s.radius == 0.0 => {
            let d = b - a;
            let (cu, cw) = (cross(d, u - a), cross(d, w - a));
            cu * cw >= -1e-12 * d.norm_squared()
        }
        _ => true,
    }
}

/// The circumscribed polygon of the arc of a circle from angle a0 to a1 (counter-clockwise): the ends on
/// the circle, the corners outside it, every side tangent to it.
fn arc(c: P2, r: f64, a0: f64, a1: f64) -> Vec<P2> {
    let m = ((a1 - a0) / ARC_STEP).ceil().max(1.0) as usize;
    let delta = (a1 - a0) / m as f64;
    let at = |a: f64, rr: f64| c + P2::new(a.cos(), a.sin()) * rr;
    let mut out = vec![at(a0, r)];
    let far = r / (0.5 * delta).cos();
    out.extend((0..m).map(|k| at(a0 + (k as f64 + 0.5) * delta, far)));
    out.push(at(a1, r));
    out
}

/// The obstacles grown by the radius, as outlines for pictures (empty for a point).
pub(crate) fn grown(map: &Map, inflate: f64) -> Vec<Vec<P2>> {
    if inflate <= 0.0 {
        return Vec::new();
    }
    map.obstacles
        .iter()
        .map(|o| match o {
            Shape::Circle { center, radius } => arc(*center, radius + inflate, 0.0, TAU),
            Shape::Polygon(v) => {
                let turn = signed_area(v).signum();
                let n = v.len();
                let normal = |a: P2, b: P2| {
                    let e = (b - a).normalize();
                    P2::new(e.y, -e.x) * turn
                };
                let mut out = Vec::new();
                for i in 0..n {
                    let (u, p, w) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
                    let (n0, n1) = (normal(u, p), normal(p, w));
                    let (mut a0, mut a1) = (n0.y.atan2(n0.x), n1.y.atan2(n1.x));
                    if turn < 0.0 {
                        std::mem::swap(&mut a0, &mut a1);
                    }
                    if a1 < a0 {
                        a1 += TAU;
                    }
                    let mut piece = if turn * cross(p - u, w - p) > 0.0 {
                        arc(p, inflate, a0, a1)
                    } else {
                        vec![p + n0 * inflate, p + n1 * inflate]
                    };
                    if turn < 0.0 {
                        piece.reverse();
                    }
                    out.extend(piece);
                }
                out
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangents_touch_both_discs() {
        let s = Site { centre: P2::new(0.0, 0.0), radius: 1.0, corner: None };
        let t = Site { centre: P2::new(5.0, 1.0), radius: 0.5, corner: None };
        let ts = tangents(&s, &t);
        assert_eq!(ts.len(), 4);
        for (a, b) in ts {
            let d = (b - a).normalize();
            for site in [&s, &t] {
                // the line's distance from the centre equals the radius
                assert!((cross(d, site.centre - a).abs() - site.radius).abs() < 1e-12);
            }
            assert!(((a - s.centre).norm() - 1.0).abs() < 1e-12 && ((b - t.centre).norm() - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn arcs_keep_the_radius() {
        let c = P2::new(1.0, 2.0);
        let chain = arc(c, 0.3, 0.2, 2.5);
        for w in chain.windows(2) {
            let d = (super::super::closest_on_segment(w[0], w[1], c) - c).norm();
            assert!(d >= 0.3 - 1e-12, "{d}");
        }
        let len: f64 = chain.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        assert!((0.3 * 2.3..0.3 * 2.3 * 1.0002).contains(&len));
    }
}
