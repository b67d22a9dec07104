//! Pictures of a 2-D map and of a path on it, as SVG written by hand: the obstacles (and grown by the
//! robot's radius), what the method built (the grid and the cells it expanded, the roadmap, the cells and
//! the channel, the force field and its local minimum), and the path from start (green) to goal (red).

use std::fmt::Write;

use crate::plot::escape;
use crate::value::{format_number, MapPathValue, MapValue};
use robo_engine::map::{Built, Shape, P2};

/// The larger side of the map's panel, in pixels.
const PANEL: f64 = 600.0;
const PAD: f64 = 40.0;

/// Map coordinates to the page (y up).
struct Page {
    scale: f64,
    height: f64,
}

impl Page {
    fn x(&self, p: P2) -> f64 {
        PAD + p.x * self.scale
    }
    fn y(&self, p: P2) -> f64 {
        PAD + 30.0 + (self.height - p.y) * self.scale
    }
    fn pt(&self, p: P2) -> String {
        format!("{:.2},{:.2}", self.x(p), self.y(p))
    }
}

fn polygon(s: &mut String, page: &Page, v: &[P2], style: &str) {
    let pts: Vec<String> = v.iter().map(|p| page.pt(*p)).collect();
    let _ = write!(s, r#"<polygon points="{}" {style}/>"#, pts.join(" "));
}

fn obstacles(s: &mut String, page: &Page, m: &MapValue) {
    for o in &m.map.obstacles {
        match o {
            Shape::Polygon(v) => polygon(s, page, v, r##"fill="#777" stroke="#333""##),
            Shape::Circle { center, radius } => {
                let _ = write!(
                    s,
                    r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#777" stroke="#333"/>"##,
                    page.x(*center),
                    page.y(*center),
                    radius * page.scale
                );
            }
        }
    }
}

/// Rows of set cells of a grid as run-length rectangles (a picture of a million cells stays small).
fn cell_runs(s: &mut String, page: &Page, cols: usize, rows: usize, cell: P2, set: &dyn Fn(usize) -> bool, fill: &str) {
    for r in 0..rows {
        let mut c = 0;
        while c < cols {
            if !set(r * cols + c) {
                c += 1;
                continue;
            }
            let start = c;
            while c < cols && set(r * cols + c) {
                c += 1;
            }
            let lo = P2::new(start as f64 * cell.x, (r + 1) as f64 * cell.y);
            let _ = write!(
                s,
                r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{fill}"/>"#,
                page.x(lo),
                page.y(lo),
                (c - start) as f64 * cell.x * page.scale,
                cell.y * page.scale
            );
        }
    }
}

fn built(s: &mut String, page: &Page, b: &Built) {
    match b {
        Built::Grid { grid, expanded } => {
            let mut seen = vec![false; grid.blocked.len()];
            for &i in expanded {
                seen[i as usize] = true;
            }
            cell_runs(s, page, grid.cols, grid.rows, grid.cell, &|i| seen[i], "#cfe3ff");
            cell_runs(s, page, grid.cols, grid.rows, grid.cell, &|i| grid.blocked[i], "#bbb");
        }
        Built::Roadmap { nodes, edges, .. } => {
            let mut d = String::new();
            for &(a, b) in edges {
                let _ = write!(d, "M{}L{}", page.pt(nodes[a]), page.pt(nodes[b]));
            }
            let _ = write!(s, r##"<path d="{d}" stroke="#8ab" stroke-width="0.8" fill="none"/>"##);
            // a dense roadmap (the Voronoi one) is its edges; a sparse one shows its nodes too
            for n in nodes.iter().filter(|_| nodes.len() <= 300) {
                let _ = write!(s, r##"<circle cx="{:.2}" cy="{:.2}" r="1.6" fill="#468"/>"##, page.x(*n), page.y(*n));
            }
        }
        Built::Cells { cells, channel } => {
            let mut in_channel = vec![false; cells.cells.len()];
            for &c in channel {
                in_channel[c] = true;
            }
            for (k, c) in cells.cells.iter().enumerate() {
                let style = if !c.free {
                    r##"fill="#bbb" stroke="#999" stroke-width="0.5""##
                } else if in_channel[k] {
                    r##"fill="#d8f0d0" stroke="#7a7" stroke-width="0.6""##
                } else {
                    r##"fill="none" stroke="#9bc" stroke-width="0.6""##
                };
                polygon(s, page, &c.corners, style);
            }
        }
        Built::Field { at, force, minimum } => {
            let len = 0.4 * PANEL / 24.0;
            let mut d = String::new();
            for (p, f) in at.iter().zip(force) {
                if f.norm() == 0.0 {
                    continue;
                }
                let (x, y) = (page.x(*p), page.y(*p));
                let (dx, dy) = (f.x * len, -f.y * len);
                let (ex, ey) = (x + dx, y + dy);
                // the head: two strokes back from the tip
                let (hx, hy) = (-dx * 0.35, -dy * 0.35);
                let _ = write!(
                    d,
                    "M{x:.1},{y:.1}L{ex:.1},{ey:.1}M{:.1},{:.1}L{ex:.1},{ey:.1}L{:.1},{:.1}",
                    ex + hx - hy * 0.5,
                    ey + hy + hx * 0.5,
                    ex + hx + hy * 0.5,
                    ey + hy - hx * 0.5
                );
            }
            let _ = write!(s, r##"<path d="{d}" stroke="#a87" stroke-width="0.8" fill="none"/>"##);
            if let Some(q) = minimum {
                let (x, y) = (page.x(*q), page.y(*q));
                let _ = write!(
                    s,
                    r##"<path d="M{:.1},{:.1}L{:.1},{:.1}M{:.1},{:.1}L{:.1},{:.1}" stroke="#c00" stroke-width="2.5"/><text x="{:.1}" y="{:.1}" fill="#c00">local minimum ({}, {})</text>"##,
                    x - 7.0,
                    y - 7.0,
                    x + 7.0,
                    y + 7.0,
                    x - 7.0,
                    y + 7.0,
                    x + 7.0,
                    y - 7.0,
                    x + 10.0,
                    y - 10.0,
                    format_number((q.x * 1000.0).round() / 1000.0),
                    format_number((q.y * 1000.0).round() / 1000.0)
                );
            }
        }
    }
}

/// The page of a map: its frame, obstacles and what `inner` draws over them.
fn page_of(m: &MapValue, title: &str, subtitle: &str, inner: &dyn Fn(&mut String, &Page)) -> String {
    let size = m.map.size;
    let scale = PANEL / size.x.max(size.y);
    let page = Page { scale, height: size.y };
    let (w, h) = (size.x * scale + 2.0 * PAD, size.y * scale + 2.0 * PAD + 40.0);
    let mut s = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/><text x="{:.1}" y="22" text-anchor="middle" font-size="14">{}</text><text x="{:.1}" y="40" text-anchor="middle" fill="#555">{}</text>"##,
        w / 2.0,
        escape(title),
        w / 2.0,
        escape(subtitle)
    );
    let (lo, hi) = (P2::new(0.0, size.y), P2::new(size.x, 0.0));
    let _ = write!(
        s,
        r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#fafafa" stroke="#333"/>"##,
        page.x(lo),
        page.y(lo),
        page.x(hi) - page.x(lo),
        page.y(hi) - page.y(lo)
    );
    inner(&mut s, &page);
    // the axes' ends
    let _ = write!(
        s,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#555">0</text><text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#555">{}</text><text x="{:.1}" y="{:.1}" text-anchor="end" fill="#555">{}</text>"##,
        page.x(P2::zeros()),
        page.y(P2::zeros()) + 15.0,
        page.x(P2::new(size.x, 0.0)),
        page.y(P2::zeros()) + 15.0,
        format_number(size.x),
        page.x(P2::zeros()) - 4.0,
        page.y(P2::new(0.0, size.y)) + 4.0,
        format_number(size.y)
    );
    s.push_str("</svg>\n");
    s
}

/// The picture of a map alone.
pub fn map_svg(m: &MapValue) -> String {
    page_of(m, &format!("map {}", m.name), "", &|s, page| obstacles(s, page, m))
}

/// The picture of a path on its map.
pub fn path_svg(p: &MapPathValue) -> String {
    let title = format!(
        "{} on {}: length {}{}",
        p.method,
        p.map.name,
        format_number((p.path.length() * 1e4).round() / 1e4),
        if p.path.reached { "" } else { " (goal not reached)" }
    );
    let subtitle = format!(
        "{} waypoints, {} expanded, {} nodes, clearance {}",
        p.path.waypoints.len(),
        p.path.expanded,
        p.path.nodes,
        format_number((p.clearance() * 1e4).round() / 1e4)
    );
    page_of(&p.map, &title, &subtitle, &|s, page| {
        // cells and grids lie under the obstacles; roadmaps and fields over them
        let under = matches!(p.path.built, Built::Grid { .. } | Built::Cells { .. });
        if under {
            built(s, page, &p.path.built);
        }
        if let Built::Roadmap { grown, .. } = &p.path.built {
            for g in grown {
                polygon(s, page, g, r##"fill="#e4e4e4" stroke="#999" stroke-dasharray="4 3""##);
            }
        }
        obstacles(s, page, &p.map);
        if !under {
            built(s, page, &p.path.built);
        }
        let pts: Vec<String> = p.path.waypoints.iter().map(|q| page.pt(*q)).collect();
        let _ = write!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#1565c0" stroke-width="2.5" stroke-linejoin="round"/>"##,
            pts.join(" ")
        );
        for (q, colour) in [(p.path.waypoints[0], "#2e7d32"), (p.goal, "#c62828")] {
            let _ = write!(s, r#"<circle cx="{:.2}" cy="{:.2}" r="5" fill="{colour}"/>"#, page.x(q), page.y(q));
        }
    })
}
