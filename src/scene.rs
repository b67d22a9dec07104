//! Pictures of an arm among obstacles, as SVG written by hand: the workspace views of a planned path (the
//! obstacles, the tree or roadmap the planner grew, the arm at its ends and the tool's way), and an animated
//! SVG of the arm moving (SMIL `<animate>`: it plays in any browser, without script).
//!
//! Views: an arm whose joints all turn about the base's z axis moves in a plane and gets the top view (x–y);
//! any other arm a top view and a side view (x–z). Obstacles are drawn as their outlines in the view: a
//! sphere as a circle, a cylinder or capsule as a thick stroke along its axis (a circle seen end-on), a box
//! or a mesh's hull as the outline of its corners.

use std::fmt::Write;

use nalgebra::Vector3;

use crate::plot::escape;
use robo_engine::collision::{Solid, World};
use robo_engine::kinematics::fk;
use robo_engine::model::{JointKind, Robot};
use robo_engine::planning::Graph;

const PANEL: f64 = 420.0;
const PAD: f64 = 30.0;

/// One view: which world axes go right and up.
#[derive(Clone, Copy)]
struct View {
    right: usize,
    up: usize,
    title: &'static str,
}

/// Where a view's world box goes on the page.
struct Place {
    min: [f64; 2],
    scale: f64,
    x0: f64,
    y0: f64,
}

impl Place {
    fn at(&self, v: View, p: &Vector3<f64>) -> (f64, f64) {
        (
            self.x0 + PAD + (p[v.right] - self.min[0]) * self.scale,
            self.y0 + PAD + PANEL - (p[v.up] - self.min[1]) * self.scale,
        )
    }
}

/// Whether every joint turns about (or slides along) the base's z axis at every configuration: a planar arm.
fn planar(robot: &Robot) -> bool {
    let q = vec![0.3; robot.n()];
    let Ok(frames) = fk::frames(robot, &q) else { return false };
    let z = robot.base.rotation * Vector3::z();
    robot.joints.iter().enumerate().all(|(i, j)| {
        let axis = (frames[i] * j.pre).rotation * j.axis.into_inner();
        j.kind == JointKind::Revolute && axis.cross(&z).norm() < 1e-9
    })
}

fn views(robot: &Robot) -> Vec<View> {
    if planar(robot) {
        vec![View { right: 0, up: 1, title: "x–y" }]
    } else {
        vec![View { right: 0, up: 1, title: "top view (x–y)" }, View { right: 0, up: 2, title: "side view (x–z)" }]
    }
}

/// The corners of the box the arm can reach (its links' lengths about the base).
fn reach_box(base: Vector3<f64>, reach: f64) -> Vec<Vector3<f64>> {
    let r = reach.max(1e-3);
    vec![base - Vector3::repeat(r), base + Vector3::repeat(r)]
}

/// The frame origins of the arm at q (base to the last link).
fn arm_points(robot: &Robot, q: &[f64]) -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    fk::origins(robot, q, &mut out);
    out.into_iter().map(Vector3::from).collect()
}

/// The points an obstacle's outline passes through (for the bounds), in world coordinates.
fn obstacle_points(solid: &Solid, pose: &robo_engine::model::Iso) -> Vec<Vector3<f64>> {
    let c = pose.translation.vector;
    let r = |radius: f64| {
        [Vector3::x(), Vector3::y(), Vector3::z()]
            .iter()
            .flat_map(|e| [c + e * radius, c - e * radius])
            .collect::<Vec<_>>()
    };
    match solid {
        Solid::Sphere { radius } => r(*radius),
        Solid::Cylinder { radius, height } | Solid::Capsule { radius, height } => {
            let u = pose.rotation * Vector3::z() * (height / 2.0);
            let mut p = r(*radius);
            p.extend(r(*radius).into_iter().flat_map(|x| [x + u, x - u]));
            p
        }
        Solid::Box { size } => corners(size, pose),
        Solid::Hull { points } => points.iter().map(|p| pose * nalgebra::Point3::from(*p)).map(|p| p.coords).collect(),
    }
}

fn corners(size: &Vector3<f64>, pose: &robo_engine::model::Iso) -> Vec<Vector3<f64>> {
    let h = size / 2.0;
    (0..8)
        .map(|k| {
            let s = |b: usize| if k & b == 0 { -1.0 } else { 1.0 };
            pose * nalgebra::Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
        })
        .map(|p| p.coords)
        .collect()
}

/// The convex hull of 2-D points (monotone chain), counter-clockwise.
fn hull(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut out: Vec<(f64, f64)> = Vec::new();
    for pass in 0..2 {
        let start = out.len();
        let points: Box<dyn Iterator<Item = &(f64, f64)>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in points {
            while out.len() >= start + 2 && cross(out[out.len() - 2], out[out.len() - 1], q) <= 0.0 {
                out.pop();
            }
            out.push(q);
        }
        out.pop();
    }
    out
}

/// The outlines of the obstacles in one view.
fn draw_obstacles(s: &mut String, world: &World, v: View, place: &Place) {
    for o in &world.obstacles {
        let c = place.at(v, &o.pose.translation.vector);
        match &o.solid {
            Solid::Sphere { radius } => {
                let _ = write!(
                    s,
                    r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#bbb" stroke="#777"/>"##,
                    c.0,
                    c.1,
                    radius * place.scale
                );
            }
            Solid::Cylinder { radius, height } | Solid::Capsule { radius, height } => {
                let u = o.pose.rotation * Vector3::z() * (height / 2.0);
                let (a, b) =
                    (place.at(v, &(o.pose.translation.vector - u)), place.at(v, &(o.pose.translation.vector + u)));
                let cap = if matches!(o.solid, Solid::Capsule { .. }) { "round" } else { "square" };
                // seen end-on, the stroke is a dot: drawn as a circle
                if (a.0 - b.0).hypot(a.1 - b.1) < 0.5 {
                    let _ = write!(
                        s,
                        r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#bbb" stroke="#777"/>"##,
                        c.0,
                        c.1,
                        radius * place.scale
                    );
                } else {
                    let _ = write!(
                        s,
                        r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#bbb" stroke-width="{:.2}" stroke-linecap="{cap}"/>"##,
                        a.0,
                        a.1,
                        b.0,
                        b.1,
                        2.0 * radius * place.scale
                    );
                }
            }
            Solid::Box { .. } | Solid::Hull { .. } => {
                let outline = hull(obstacle_points(&o.solid, &o.pose).iter().map(|p| place.at(v, p)).collect());
                let points: Vec<String> = outline.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
                let _ = write!(s, r##"<polygon points="{}" fill="#bbb" stroke="#777"/>"##, points.join(" "));
            }
        }
    }
}

fn polyline(place: &Place, v: View, points: &[Vector3<f64>]) -> String {
    points.iter().map(|p| place.at(v, p)).map(|(x, y)| format!("{x:.2},{y:.2}")).collect::<Vec<_>>().join(" ")
}

/// The places of the views side by side, fitting every point given; the page's width and height.
fn layout(views: &[View], points: &[Vector3<f64>], x0: f64, y0: f64) -> (Vec<Place>, f64, f64) {
    let places = views
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
            for p in points {
                for (a, axis) in [v.right, v.up].into_iter().enumerate() {
                    lo[a] = lo[a].min(p[axis]);
                    hi[a] = hi[a].max(p[axis]);
                }
            }
            let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-6) * 1.1;
            let mid = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
            Place {
                min: [mid[0] - span / 2.0, mid[1] - span / 2.0],
                scale: PANEL / span,
                x0: x0 + k as f64 * (PANEL + 2.0 * PAD),
                y0,
            }
        })
        .collect();
    (places, x0 + views.len() as f64 * (PANEL + 2.0 * PAD), y0 + PANEL + 2.0 * PAD + 20.0)
}

fn frame_and_title(s: &mut String, place: &Place, v: View) {
    let _ = write!(
        s,
        r##"<rect x="{:.1}" y="{:.1}" width="{PANEL}" height="{PANEL}" fill="none" stroke="#333"/><text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
        place.x0 + PAD,
        place.y0 + PAD,
        place.x0 + PAD + PANEL / 2.0,
        place.y0 + PAD + PANEL + 18.0,
        v.title
    );
}

/// The workspace views of a path as an SVG group starting at (x0, y0): obstacles, the tool positions of
/// the grown graph's nodes and its edges, the tool's way along the path, and the arm at start (blue) and
/// goal (red). Returns the group and its width and height.
pub fn workspace(
    robot: &Robot,
    world: &World,
    waypoints: &[Vec<f64>],
    graph: Option<&Graph>,
    x0: f64,
    y0: f64,
) -> (String, f64, f64) {
    let views = views(robot);
    let tool = |q: &[f64]| fk::fk_unchecked(robot, q).translation.vector;
    // the tool's way: every edge in 20 pieces
    let mut way = Vec::new();
    for w in waypoints.windows(2) {
        for k in 0..20 {
            let s = k as f64 / 20.0;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
            way.push(tool(&q));
        }
    }
    if let Some(last) = waypoints.last() {
        way.push(tool(last));
    }
    let ends: Vec<Vec<Vector3<f64>>> =
        [waypoints.first(), waypoints.last()].into_iter().flatten().map(|q| arm_points(robot, q)).collect();
    let mut all: Vec<Vector3<f64>> = way.clone();
    all.extend(ends.iter().flatten().copied());
    if let Some(g) = graph {
        all.extend(g.nodes.iter().map(|q| tool(q)));
    }
    // the arm's reach bounds the views, so that a far obstacle does not shrink the arm to a dot
    let base = robot.base.translation.vector;
    let reach = all.iter().map(|p| (p - base).norm()).fold(0.0, f64::max) * 1.1;
    for o in &world.obstacles {
        all.extend(obstacle_points(&o.solid, &o.pose));
    }
    all.retain(|p| (p - base).norm() <= 2.0 * reach.max(1e-3));
    all.extend(reach_box(base, reach));
    let (places, width, height) = layout(&views, &all, x0, y0);
    let mut s = String::new();
    let nodes: Vec<Vector3<f64>> = graph.map(|g| g.nodes.iter().map(|q| tool(q)).collect()).unwrap_or_default();
    for (v, place) in views.iter().zip(&places) {
        let _ = write!(
            s,
            r#"<clipPath id="view{}{}"><rect x="{:.1}" y="{:.1}" width="{PANEL}" height="{PANEL}"/></clipPath><g clip-path="url(#view{}{})">"#,
            v.right,
            v.up,
            place.x0 + PAD,
            place.y0 + PAD,
            v.right,
            v.up
        );
        draw_obstacles(&mut s, world, *v, place);
        if let Some(g) = graph {
            for &(a, b) in &g.edges {
                let (p, q) = (place.at(*v, &nodes[a]), place.at(*v, &nodes[b]));
                let _ = write!(
                    s,
                    r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#9ecae1" stroke-width="0.6"/>"##,
                    p.0, p.1, q.0, q.1
                );
            }
        }
        let _ = write!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#2ca02c" stroke-width="2"/>"##,
            polyline(place, *v, &way)
        );
        for (arm, colour) in ends.iter().zip(["#1f77b4", "#d62728"]) {
            let _ = write!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="3" stroke-linejoin="round"/>"#,
                polyline(place, *v, arm)
            );
        }
        s.push_str("</g>");
        frame_and_title(&mut s, place, *v);
    }
    (s, width - x0, height - y0)
}

/// An animated SVG of the arm moving through `frames` (configurations, evenly spaced in time) in `seconds`,
/// among the world's obstacles, repeating: one `<animate>` of each link's end points, in every view.
pub fn animate(robot: &Robot, world: &World, frames: &[Vec<f64>], seconds: f64, title: &str) -> String {
    let views = views(robot);
    let arms: Vec<Vec<Vector3<f64>>> = frames.iter().map(|q| arm_points(robot, q)).collect();
    let mut all: Vec<Vector3<f64>> = arms.iter().flatten().copied().collect();
    for o in &world.obstacles {
        all.extend(obstacle_points(&o.solid, &o.pose));
    }
    let base = robot.base.translation.vector;
    let reach = arms.iter().flatten().map(|p| (p - base).norm()).fold(0.0, f64::max) * 1.1;
    all.retain(|p| (p - base).norm() <= 2.0 * reach.max(1e-3));
    all.extend(reach_box(base, reach));
    let (places, width, height) = layout(&views, &all, 0.0, 30.0);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/><text x="{:.1}" y="20" text-anchor="middle" font-size="14">{}</text>"#,
        width / 2.0,
        escape(title)
    );
    let dur = format!("{:.3}s", seconds.max(0.1));
    for (v, place) in views.iter().zip(&places) {
        draw_obstacles(&mut s, world, *v, place);
        // the tool's way, faint
        let way: Vec<Vector3<f64>> = arms.iter().filter_map(|a| a.last().copied()).collect();
        let _ = write!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#2ca02c" stroke-width="1" stroke-dasharray="4 3"/>"##,
            polyline(place, *v, &way)
        );
        let links = arms.first().map_or(0, |a| a.len().saturating_sub(1));
        for k in 0..links {
            let values = |end: usize, coord: usize| -> String {
                arms.iter()
                    .map(|a| {
                        let p = place.at(*v, &a[k + end]);
                        format!("{:.2}", if coord == 0 { p.0 } else { p.1 })
                    })
                    .collect::<Vec<_>>()
                    .join(";")
            };
            let first = |end: usize| place.at(*v, &arms[0][k + end]);
            let (a, b) = (first(0), first(1));
            let _ = write!(
                s,
                r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#1f77b4" stroke-width="4" stroke-linecap="round">"##,
                a.0, a.1, b.0, b.1
            );
            for (attr, end, coord) in [("x1", 0, 0), ("y1", 0, 1), ("x2", 1, 0), ("y2", 1, 1)] {
                let _ = write!(
                    s,
                    r#"<animate attributeName="{attr}" values="{}" dur="{dur}" repeatCount="indefinite"/>"#,
                    values(end, coord)
                );
            }
            s.push_str("</line>");
        }
        frame_and_title(&mut s, place, *v);
    }
    s.push_str("</svg>\n");
    s
}

/// Two SVG pictures side by side in one: `left` (a whole SVG document of the given width) and a group
/// drawn at x = that width.
pub fn beside(left: &str, left_width: f64, right_group: &str, right_width: f64, height: f64) -> String {
    let (width, h) = (left_width + right_width, height);
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{h:.0}" viewBox="0 0 {width:.0} {h:.0}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>{}<g>{right_group}</g></svg>
"#,
        left.trim_end().replacen("<svg ", "<svg x=\"0\" y=\"0\" ", 1)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_of_a_square_and_its_centre_is_the_square() {
        let h = hull(vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5)]);
        assert_eq!(h, vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    }
}
