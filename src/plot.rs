//! Pictures as SVG, written by hand (no font or system libraries needed): the stick figure of an arm with
//! its frames, in top and side views for spatial arms, with the velocity or force manipulability ellipse
//! (its projections for spatial arms).

use std::fmt::Write;

use nalgebra::{DMatrix, Vector3};

use robo_engine::kinematics::jacobian::{self, JacobianFrame};
use robo_engine::kinematics::{fk, manipulability};
use robo_engine::model::chain::Iso;
use robo_engine::model::Robot;

const VIEW: f64 = 420.0;
const MARGIN: f64 = 40.0;

/// A 2-D view: which world axes go right and up, and its title.
struct View {
    right: usize,
    up: usize,
    title: &'static str,
}

struct Frame2 {
    min: [f64; 2],
    scale: f64,
    x0: f64,
}

impl Frame2 {
    fn map(&self, p: [f64; 2]) -> (f64, f64) {
        (self.x0 + MARGIN + (p[0] - self.min[0]) * self.scale, MARGIN + VIEW - (p[1] - self.min[1]) * self.scale)
    }
}

fn project(v: &View, p: &Vector3<f64>) -> [f64; 2] {
    [p[v.right], p[v.up]]
}

/// The SVG of `robot` at `q`. Planar arms get one view (x–y) with the velocity manipulability ellipse at
/// the tool; spatial arms a top view (x–y) and a side view (x–z).
pub fn arm_svg(robot: &Robot, q: &[f64], kind: EllipseKind) -> Result<String, String> {
    let frames = fk::frames(robot, q).map_err(|e| format!("{e:?}"))?;
    let tool = fk::fk(robot, q).map_err(|e| format!("{e:?}"))?;
    let task = manipulability::task_rows(robot);
    let planar = task.len() < 6;
    let views: Vec<View> = if planar {
        vec![View { right: 0, up: 1, title: "x–y" }]
    } else {
        vec![View { right: 0, up: 1, title: "top view (x–y)" }, View { right: 0, up: 2, title: "side view (x–z)" }]
    };
    // the joint origins, then each link's frame origin, then the tool: the polyline of the arm
    let mut points: Vec<Vector3<f64>> = Vec::new();
    for (i, j) in robot.joints.iter().enumerate() {
        points.push(frames[i].translation.vector);
        points.push((frames[i] * j.pre).translation.vector);
    }
    points.push(frames[robot.n()].translation.vector);
    points.push(tool.translation.vector);
    points.dedup_by(|a, b| (*a - *b).norm() < 1e-12);
    let reach: f64 = points.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>().max(1e-3);
    let axis_len = 0.12 * reach;
    let width = views.len() as f64 * (VIEW + 2.0 * MARGIN);
    let height = VIEW + 2.0 * MARGIN + 30.0;
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = write!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for (k, v) in views.iter().enumerate() {
        let ellipse = view_ellipse(robot, q, kind, planar, v);
        let mut pts: Vec<[f64; 2]> = points.iter().map(|p| project(v, p)).collect();
        pts.push(project(v, &robot.base.translation.vector));
        for f in &frames {
            for a in 0..3 {
                pts.push(project(v, &(f.translation.vector + f.rotation.matrix().column(a) * axis_len)));
            }
        }
        if let Some((r, _)) = &ellipse {
            let c = project(v, &tool.translation.vector);
            pts.push([c[0] - r, c[1] - r]);
            pts.push([c[0] + r, c[1] + r]);
        }
        let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &pts {
            for d in 0..2 {
                min[d] = min[d].min(p[d]);
                max[d] = max[d].max(p[d]);
            }
        }
        let span = (max[0] - min[0]).max(max[1] - min[1]).max(1e-3) * 1.1;
        let centre = [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0];
        let min = [centre[0] - span / 2.0, centre[1] - span / 2.0];
        let f2 = Frame2 { min, scale: VIEW / span, x0: k as f64 * (VIEW + 2.0 * MARGIN) };
        let label = match (kind, planar) {
            (EllipseKind::Force, true) => "force ellipse",
            (EllipseKind::Force, false) => "force ellipsoid, projected",
            (_, true) => "velocity ellipse",
            (_, false) => "velocity ellipsoid, projected",
        };
        let drawn = ellipse.as_ref().map(|e| (e, label));
        draw_view(&mut svg, v, &f2, span, robot, &frames, &tool, &points, axis_len, drawn);
    }
    let _ = write!(svg, "</svg>");
    Ok(svg)
}

/// Which manipulability ellipse an arm plot draws at the tool.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EllipseKind {
    /// The tool velocities of ‖q̇‖ = 1.
    Velocity,
    /// The tool forces of ‖τ‖ = 1 (unbounded, so not drawn, at a singular configuration).
    Force,
    /// None.
    None,
}

/// An ellipse as (its largest radius, [(unit axis, radius)]), in metres.
type Ellipse = (f64, Vec<([f64; 2], f64)>);

/// The ellipse drawn in view `v`: for planar arms the x–y task ellipse, for spatial arms the projection of
/// the translational ellipsoid onto the view's plane. The velocity ellipsoid {J_v q̇ : ‖q̇‖ ≤ 1} has the
/// shape matrix A = J_v J_vᵀ and projects to the 2×2 block of A; the force ellipsoid has A⁻¹ (for a planar
/// task the inverse of the block). Scaled to a quarter of the reach; `None` where it is unbounded.
fn view_ellipse(robot: &Robot, q: &[f64], kind: EllipseKind, planar: bool, v: &View) -> Option<Ellipse> {
    if kind == EllipseKind::None {
        return None;
    }
    let j = jacobian::jacobian(robot, q, JacobianFrame::World).ok()?;
    let jv = DMatrix::from_fn(3, robot.n(), |r, c| j[(r, c)]);
    let a = &jv * jv.transpose();
    let (r, u) = (v.right, v.up);
    let block = |m: &DMatrix<f64>| nalgebra::Matrix2::new(m[(r, r)], m[(r, u)], m[(u, r)], m[(u, u)]);
    let shape = match (kind, planar) {
        (EllipseKind::Force, true) => block(&a).try_inverse()?,
        (EllipseKind::Force, false) => {
            let scale = a.amax().max(1e-300);
            // a relative test of invertibility: a singular arm has no bounded force ellipsoid
            if (a.clone() / scale).determinant().abs() < 1e-12 {
                return None;
            }
            block(&a.try_inverse()?)
        }
        _ => block(&a),
    };
    let eig = nalgebra::SymmetricEigen::new(shape);
    let radii: Vec<f64> = eig.eigenvalues.iter().map(|l| l.max(0.0).sqrt()).collect();
    let largest = radii.iter().copied().fold(0.0, f64::max);
    if !(largest.is_finite() && largest > 0.0) {
        return None;
    }
    let scale = 0.25 * robo_engine::kinematics::ik::reach(robot).min(10.0) / largest;
    let axes =
        (0..2).map(|i| ([eig.eigenvectors[(0, i)], eig.eigenvectors[(1, i)]], radii[i] * scale)).collect::<Vec<_>>();
    Some((largest * scale, axes))
}

#[allow(clippy::too_many_arguments)]
fn draw_view(
    svg: &mut String,
    v: &View,
    f2: &Frame2,
    span: f64,
    robot: &Robot,
    frames: &[Iso],
    tool: &Iso,
    points: &[Vector3<f64>],
    axis_len: f64,
    ellipse: Option<(&Ellipse, &str)>,
) {
    let names = ["x", "y", "z"];
    // title and grid with a scale bar
    let _ = write!(
        svg,
        r##"<text x="{:.1}" y="{:.1}" fill="#333" text-anchor="middle" font-size="14">{} — {}</text>"##,
        f2.x0 + MARGIN + VIEW / 2.0,
        MARGIN - 16.0,
        robot.name,
        v.title
    );
    let step = nice_step(span / 5.0);
    let first = (f2.min[0] / step).ceil() as i64;
    let last = ((f2.min[0] + span) / step).floor() as i64;
    for i in first..=last {
        let x = i as f64 * step;
        let (px, py0) = f2.map([x, f2.min[1]]);
        let (_, py1) = f2.map([x, f2.min[1] + span]);
        let _ = write!(svg, r##"<line x1="{px:.1}" y1="{py0:.1}" x2="{px:.1}" y2="{py1:.1}" stroke="#eee"/>"##);
        let _ = write!(
            svg,
            r##"<text x="{px:.1}" y="{:.1}" fill="#999" text-anchor="middle">{}</text>"##,
            py0 + 14.0,
            crate::value::format_number(x)
        );
    }
    let first = (f2.min[1] / step).ceil() as i64;
    let last = ((f2.min[1] + span) / step).floor() as i64;
    for i in first..=last {
        let y = i as f64 * step;
        let (px0, py) = f2.map([f2.min[0], y]);
        let (px1, _) = f2.map([f2.min[0] + span, y]);
        let _ = write!(svg, r##"<line x1="{px0:.1}" y1="{py:.1}" x2="{px1:.1}" y2="{py:.1}" stroke="#eee"/>"##);
        let _ = write!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" fill="#999" text-anchor="end">{}</text>"##,
            px0 - 4.0,
            py + 4.0,
            crate::value::format_number(y)
        );
    }
    let _ = write!(
        svg,
        r##"<text x="{:.1}" y="{:.1}" fill="#666">{} (m) →</text><text x="{:.1}" y="{:.1}" fill="#666">↑ {} (m)</text>"##,
        f2.x0 + MARGIN + VIEW - 60.0,
        MARGIN + VIEW + 28.0,
        names[v.right],
        f2.x0 + 4.0,
        MARGIN - 2.0,
        names[v.up]
    );
    // base
    let (bx, by) = f2.map(project(v, &robot.base.translation.vector));
    let _ = write!(svg, r##"<path d="M {:.1} {:.1} l -10 16 h 20 z" fill="#bbb" stroke="#555"/>"##, bx, by);
    // links
    let path: Vec<String> = points
        .iter()
        .map(|p| {
            let (x, y) = f2.map(project(v, p));
            format!("{x:.1},{y:.1}")
        })
        .collect();
    let _ = write!(
        svg,
        r##"<polyline points="{}" fill="none" stroke="#3465a4" stroke-width="6" stroke-linecap="round" stroke-linejoin="round"/>"##,
        path.join(" ")
    );
    // joints
    for (i, _) in robot.joints.iter().enumerate() {
        let p = (frames[i] * robot.joints[i].pre).translation.vector;
        let (x, y) = f2.map(project(v, &p));
        let _ = write!(
            svg,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="6" fill="white" stroke="#204a87" stroke-width="2"/><text x="{:.1}" y="{:.1}" fill="#204a87">{}</text>"##,
            x + 8.0,
            y - 8.0,
            i + 1
        );
    }
    // frames: x red, y green, z blue
    let colours = ["#cc0000", "#4e9a06", "#3465a4"];
    // each frame once: the tool frame only where it differs from the last link frame
    let last = frames.last().copied().unwrap_or_else(Iso::identity);
    let tool_differs = (tool.to_homogeneous() - last.to_homogeneous()).amax() > 1e-12;
    for f in frames.iter().chain(tool_differs.then_some(tool)) {
        let o = f.translation.vector;
        let (ox, oy) = f2.map(project(v, &o));
        for (a, colour) in colours.iter().enumerate() {
            let tip = o + f.rotation.matrix().column(a) * axis_len;
            let (x, y) = f2.map(project(v, &tip));
            if ((x - ox).powi(2) + (y - oy).powi(2)).sqrt() > 1.0 {
                let _ = write!(
                    svg,
                    r##"<line x1="{ox:.1}" y1="{oy:.1}" x2="{x:.1}" y2="{y:.1}" stroke="{}" stroke-width="1.5"/>"##,
                    colour
                );
            }
        }
    }
    // tool point and the ellipse
    let (ex, ey) = f2.map(project(v, &tool.translation.vector));
    let _ = write!(svg, r##"<circle cx="{ex:.1}" cy="{ey:.1}" r="4" fill="#cc0000"/>"##);
    if let Some(((_, axes), label)) = ellipse {
        let (a0, r0) = axes[0];
        let r1 = axes[1].1;
        let angle = -a0[1].atan2(a0[0]).to_degrees();
        let _ = write!(
            svg,
            r##"<ellipse cx="{ex:.1}" cy="{ey:.1}" rx="{:.2}" ry="{:.2}" transform="rotate({angle:.2} {ex:.1} {ey:.1})" fill="#f57900" fill-opacity="0.15" stroke="#ce5c00"/>"##,
            (r0 * f2.scale).max(0.5),
            (r1 * f2.scale).max(0.5)
        );
        let _ = write!(svg, r##"<text x="{:.1}" y="{:.1}" fill="#ce5c00">{label}</text>"##, ex + 8.0, ey + 16.0);
    }
}

fn nice_step(x: f64) -> f64 {
    let e = 10f64.powf(x.log10().floor());
    let m = x / e;
    e * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// The units of a robot's joints on plot axes: rad for revolute, m for prismatic, both when mixed; plain
/// coordinates for curves without a robot.
pub struct Units {
    base: Option<(&'static str, &'static str)>,
}

impl Units {
    /// From the joint structure ("RRP"), or `None` for a curve of coordinates.
    pub fn of(structure: Option<&str>) -> Units {
        let base = structure.map(|s| match (s.contains('R'), s.contains('P')) {
            (true, false) => ("rad", "N·m"),
            (false, true) => ("m", "N"),
            _ => ("rad or m", "N·m or N"),
        });
        Units { base }
    }

    /// "q (rad)", "q̇ (rad/s)", "q̈ (rad/s²)" for derivative order 0, 1, 2.
    pub fn label(&self, name: &str, order: usize) -> String {
        let per = ["", "/s", "/s²"][order.min(2)];
        match self.base {
            Some(("rad or m", _)) => format!("{name} (rad{per} or m{per})"),
            Some((u, _)) => format!("{name} ({u}{per})"),
            None => ["coordinates", "velocity (per s)", "acceleration (per s²)"][order.min(2)].to_string(),
        }
    }

    /// "τ (N·m)".
    pub fn torque(&self) -> String {
        format!("τ ({})", self.base.map(|b| b.1).unwrap_or("N·m or N"))
    }
}

/// Side length of one tool-path view.
const PATH_VIEW: f64 = 330.0;

/// Stacked panels of time series, one line per joint (q, q̇ and τ of a simulation; q, q̇, q̈ of a move), the
/// set-point of a controller dashed in the first panel, and for moves of a robot the tool path below: a top
/// view (x–y) and a side view (x–z), start marked by a circle, end by a square.
pub fn time_series_with_path_svg(
    title: &str,
    t: &[f64],
    panels: &[(&str, &Vec<Vec<f64>>)],
    setpoint: Option<&[f64]>,
    path: Option<&[[f64; 3]]>,
) -> String {
    const W: f64 = 720.0;
    const H: f64 = 200.0;
    const LEFT: f64 = 70.0;
    const TOP: f64 = 40.0;
    let colours = ["#3465a4", "#cc0000", "#4e9a06", "#f57900", "#75507b", "#c4a000", "#555753", "#06989a"];
    let series_height = TOP + panels.len() as f64 * (H + 40.0) + 20.0;
    let height = series_height + if path.is_some() { PATH_VIEW + 90.0 } else { 0.0 };
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{height}" viewBox="0 0 {w} {height}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>"#,
        w = W + LEFT + 30.0
    );
    let _ = write!(
        svg,
        r##"<text x="{:.1}" y="20" text-anchor="middle" font-size="14" fill="#333">{title}</text>"##,
        LEFT + W / 2.0
    );
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0).max(t.first().copied().unwrap_or(0.0) + 1e-9),
    );
    let joints = panels.first().and_then(|p| p.1.first()).map(|r| r.len()).unwrap_or(0);
    for (k, (label, rows)) in panels.iter().enumerate() {
        let y0 = TOP + k as f64 * (H + 40.0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in rows.iter() {
            for x in r {
                lo = lo.min(*x);
                hi = hi.max(*x);
            }
        }
        let target = if k == 0 { setpoint } else { None };
        for x in target.unwrap_or(&[]) {
            lo = lo.min(*x);
            hi = hi.max(*x);
        }
        if !lo.is_finite() || hi - lo < 1e-12 {
            lo -= 1.0;
            hi += 1.0;
        }
        let pad = 0.05 * (hi - lo);
        let (lo, hi) = (lo - pad, hi + pad);
        let map = |ti: f64, v: f64| (LEFT + (ti - t0) / (t1 - t0) * W, y0 + H - (v - lo) / (hi - lo) * H);
        let _ = write!(svg, r##"<rect x="{LEFT}" y="{y0}" width="{W}" height="{H}" fill="none" stroke="#ccc"/>"##);
        let _ = write!(svg, r##"<text x="{:.1}" y="{:.1}" fill="#333">{label}</text>"##, LEFT, y0 - 6.0);
        let step = nice_step((hi - lo) / 4.0);
        let mut v = (lo / step).ceil() * step;
        while v <= hi {
            let (_, y) = map(t0, v);
            let _ = write!(
                svg,
                r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" text-anchor="end" fill="#999">{}</text>"##,
                LEFT + W,
                LEFT - 4.0,
                y + 4.0,
                crate::value::format_number((v / step).round() * step)
            );
            v += step;
        }
        for j in 0..joints {
            let pts: Vec<String> = t
                .iter()
                .zip(rows.iter())
                .map(|(ti, r)| {
                    let (x, y) = map(*ti, r[j]);
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            let _ = write!(
                svg,
                r##"<polyline points="{}" fill="none" stroke="{}" stroke-width="1.5"/>"##,
                pts.join(" "),
                colours[j % colours.len()]
            );
        }
        if let Some(target) = target {
            for (j, x) in target.iter().enumerate() {
                let ((xa, y), (xb, _)) = (map(t0, *x), map(t1, *x));
                let _ = write!(
                    svg,
                    r##"<line x1="{xa:.1}" y1="{y:.1}" x2="{xb:.1}" y2="{y:.1}" stroke="{}" stroke-dasharray="6 4"/>"##,
                    colours[j % colours.len()]
                );
            }
            let _ = write!(
                svg,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="end" fill="#666">dashed: the set-point</text>"##,
                LEFT + W,
                y0 - 6.0
            );
        }
    }
    // time axis and legend
    let yb = TOP + panels.len() as f64 * (H + 40.0) - 24.0;
    let step = nice_step((t1 - t0) / 6.0);
    let mut x = (t0 / step).ceil() * step;
    while x <= t1 + 1e-12 {
        let px = LEFT + (x - t0) / (t1 - t0) * W;
        let _ = write!(
            svg,
            r##"<text x="{px:.1}" y="{yb:.1}" text-anchor="middle" fill="#999">{}</text>"##,
            crate::value::format_number((x / step).round() * step)
        );
        x += step;
    }
    let _ = write!(svg, r##"<text x="{:.1}" y="{:.1}" fill="#666">t (s) →</text>"##, LEFT + W - 40.0, yb + 16.0);
    for j in 0..joints {
        let _ = write!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" fill="{}">q{}</text>"##,
            LEFT + j as f64 * 40.0,
            yb + 16.0,
            colours[j % colours.len()],
            j + 1
        );
    }
    if let Some(points) = path {
        // a path in one horizontal plane (a planar arm) needs only the top view
        let (zlo, zhi) =
            points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[2]), hi.max(p[2])));
        let views: &[(usize, usize, &str)] = if zhi - zlo < 1e-9 {
            &[(0, 1, "top view (x–y)")]
        } else {
            &[(0, 1, "top view (x–y)"), (0, 2, "side view (x–z)")]
        };
        for (k, &(a, b, name)) in views.iter().enumerate() {
            path_view(&mut svg, points, a, b, LEFT + k as f64 * (PATH_VIEW + 60.0), series_height + 30.0, name);
        }
    }
    svg.push_str("</svg>");
    svg
}

/// One projection of a tool path into a square box, equal scales on both axes.
fn path_view(svg: &mut String, points: &[[f64; 3]], a: usize, b: usize, x0: f64, y0: f64, name: &str) {
    let axis = ["x", "y", "z"];
    let (mut lo_a, mut hi_a, mut lo_b, mut hi_b) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for p in points {
        lo_a = lo_a.min(p[a]);
        hi_a = hi_a.max(p[a]);
        lo_b = lo_b.min(p[b]);
        hi_b = hi_b.max(p[b]);
    }
    let span = (hi_a - lo_a).max(hi_b - lo_b).max(1e-6) * 1.15;
    let (ca, cb) = (0.5 * (lo_a + hi_a), 0.5 * (lo_b + hi_b));
    let map = |p: &[f64; 3]| (x0 + PATH_VIEW * (0.5 + (p[a] - ca) / span), y0 + PATH_VIEW * (0.5 - (p[b] - cb) / span));
    let _ = write!(
        svg,
        r##"<rect x="{x0}" y="{y0}" width="{PATH_VIEW}" height="{PATH_VIEW}" fill="none" stroke="#ccc"/>"##
    );
    let _ = write!(
        svg,
        r##"<text x="{x0:.1}" y="{:.1}" fill="#333">tool path, {name}: {} → right, {} ↑, width {} m</text>"##,
        y0 - 6.0,
        axis[a],
        axis[b],
        crate::value::format_number(span)
    );
    // ticks on both axes (metres)
    let step = nice_step(span / 4.0);
    let (lo_a, lo_b) = (ca - span / 2.0, cb - span / 2.0);
    let mut v = (lo_a / step).ceil() * step;
    while v <= lo_a + span {
        let x = x0 + PATH_VIEW * (v - lo_a) / span;
        let _ = write!(
            svg,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#999"/><text x="{x:.1}" y="{:.1}" text-anchor="middle" fill="#999">{}</text>"##,
            y0 + PATH_VIEW,
            y0 + PATH_VIEW + 4.0,
            y0 + PATH_VIEW + 16.0,
            crate::value::format_number((v / step).round() * step)
        );
        v += step;
    }
    let mut v = (lo_b / step).ceil() * step;
    while v <= lo_b + span {
        let y = y0 + PATH_VIEW * (1.0 - (v - lo_b) / span);
        let _ = write!(
            svg,
            r##"<line x1="{:.1}" y1="{y:.1}" x2="{x0:.1}" y2="{y:.1}" stroke="#999"/><text x="{:.1}" y="{:.1}" text-anchor="end" fill="#999">{}</text>"##,
            x0 - 4.0,
            x0 - 6.0,
            y + 4.0,
            crate::value::format_number((v / step).round() * step)
        );
        v += step;
    }
    let pts: Vec<String> = points
        .iter()
        .map(|p| {
            let (x, y) = map(p);
            format!("{x:.1},{y:.1}")
        })
        .collect();
    let _ = write!(svg, r##"<polyline points="{}" fill="none" stroke="#3465a4" stroke-width="2"/>"##, pts.join(" "));
    if let (Some(first), Some(last)) = (points.first(), points.last()) {
        let (x, y) = map(first);
        let _ = write!(svg, r##"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="#4e9a06"/>"##);
        let (x, y) = map(last);
        let _ = write!(svg, r##"<rect x="{:.1}" y="{:.1}" width="8" height="8" fill="#cc0000"/>"##, x - 4.0, y - 4.0);
    }
    // the legend of the marks
    let ly = y0 + PATH_VIEW + 32.0;
    let _ = write!(
        svg,
        r##"<circle cx="{:.1}" cy="{:.1}" r="4" fill="#4e9a06"/><text x="{:.1}" y="{:.1}" fill="#666">start</text><rect x="{:.1}" y="{:.1}" width="8" height="8" fill="#cc0000"/><text x="{:.1}" y="{:.1}" fill="#666">end</text>"##,
        x0 + 4.0,
        ly - 4.0,
        x0 + 12.0,
        ly,
        x0 + 56.0,
        ly - 8.0,
        x0 + 68.0,
        ly
    );
}

/// The configuration space of a two-joint arm: obstacle cells filled, free cells white, with paths drawn over
/// it (each a polyline of joint values, start marked by a circle, goal by a square). Revolute axes in degrees.
pub fn cspace_svg(
    grid: &robo_engine::planning::CSpace,
    title: &str,
    degrees: [bool; 2],
    paths: &[&[Vec<f64>]],
    graph: Option<&robo_engine::planning::Graph>,
) -> String {
    let (w, h) = (480.0, 480.0);
    let (left, top) = (70.0, 40.0);
    let (width, height) = (left + w + 30.0, top + h + 60.0);
    let [(x0, x1), (y0, y1)] = grid.bounds;
    let sx = |x: f64| left + (x - x0) / (x1 - x0) * w;
    let sy = |y: f64| top + h - (y - y0) / (y1 - y0) * h;
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = write!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = write!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
        left + w / 2.0,
        escape(title)
    );
    // obstacle cells, merged into runs along each row
    let (cw, ch) = (w / grid.cells[0] as f64, h / grid.cells[1] as f64);
    for j in 0..grid.cells[1] {
        let mut i = 0;
        while i < grid.cells[0] {
            if grid.free[j * grid.cells[0] + i] {
                i += 1;
                continue;
            }
            let start = i;
            while i < grid.cells[0] && !grid.free[j * grid.cells[0] + i] {
                i += 1;
            }
            let _ = write!(
                s,
                r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#888"/>"##,
                left + start as f64 * cw,
                top + h - (j + 1) as f64 * ch,
                (i - start) as f64 * cw + 0.3,
                ch + 0.3
            );
        }
    }
    let _ = write!(s, r##"<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#333"/>"##);
    // ticks: five per axis
    let show = |v: f64, deg: bool| if deg { format!("{}°", format_tick(v.to_degrees())) } else { format_tick(v) };
    for k in 0..=4 {
        let (x, y) = (x0 + (x1 - x0) * k as f64 / 4.0, y0 + (y1 - y0) * k as f64 / 4.0);
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"#,
            sx(x),
            top + h + 16.0,
            show(x, degrees[0])
        );
        let _ = write!(
            s,
            r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
            left - 6.0,
            sy(y) + 4.0,
            show(y, degrees[1])
        );
    }
    let _ = write!(s, r#"<text x="{}" y="{}" text-anchor="middle">q1</text>"#, left + w / 2.0, top + h + 36.0);
    let _ = write!(s, r#"<text x="18" y="{}" text-anchor="middle">q2</text>"#, top + h / 2.0);
    // the tree or roadmap the planner grew, thin, under the paths
    if let Some(g) = graph {
        let _ = write!(s, r##"<g stroke="#6baed6" stroke-width="0.7">"##);
        for &(a, b) in &g.edges {
            let (p, q) = (&g.nodes[a], &g.nodes[b]);
            if p.len() == 2 && q.len() == 2 {
                let _ = write!(
                    s,
                    r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}"/>"#,
                    sx(p[0]),
                    sy(p[1]),
                    sx(q[0]),
                    sy(q[1])
                );
            }
        }
        s.push_str("</g>");
    }
    let colours = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd"];
    for (k, path) in paths.iter().enumerate() {
        let colour = colours[k % colours.len()];
        let points: Vec<String> =
            path.iter().filter(|q| q.len() == 2).map(|q| format!("{:.2},{:.2}", sx(q[0]), sy(q[1]))).collect();
        let _ =
            write!(s, r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#, points.join(" "));
        if let (Some(a), Some(b)) = (path.first(), path.last()) {
            let _ = write!(s, r#"<circle cx="{:.2}" cy="{:.2}" r="5" fill="{colour}"/>"#, sx(a[0]), sy(a[1]));
            let _ = write!(
                s,
                r#"<rect x="{:.2}" y="{:.2}" width="10" height="10" fill="{colour}"/>"#,
                sx(b[0]) - 5.0,
                sy(b[1]) - 5.0
            );
        }
    }
    let _ = write!(
        s,
        r##"<text x="{}" y="{}" text-anchor="middle" fill="#555">grey: C_obs, white: C_free, blue: the planner's tree or roadmap; ● start, ■ goal</text>"##,
        left + w / 2.0,
        top + h + 52.0
    );
    s.push_str("</svg>\n");
    s
}

fn format_tick(x: f64) -> String {
    crate::value::format_number((x * 100.0).round() / 100.0)
}

/// Text escaped for SVG.
pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The Bode plot: magnitude (dB) above phase (°), both over log ω with a line per decade.
pub fn bode_svg(omega: &[f64], mag: &[f64], phase: &[f64], title: &str) -> String {
    let (w, ph, left, top) = (720.0, 230.0, 70.0, 40.0);
    let pw = w - left - 30.0;
    let (lo, hi) = (omega[0].log10(), omega[omega.len() - 1].log10());
    let x = |om: f64| left + (om.log10() - lo) / (hi - lo) * pw;
    let mut svg = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>"##,
        2.0 * ph + top + 70.0
    );
    let title_line = title.lines().filter(|l| !l.trim().is_empty()).skip(1).map(str::trim).collect::<Vec<_>>();
    let _ = write!(
        svg,
        r##"<text x="{left}" y="22" font-size="14">Bode plot of G(s) = ({}) / ({})</text>"##,
        title_line.first().unwrap_or(&""),
        title_line.get(2).unwrap_or(&"")
    );
    for (k, (data, label)) in [(mag, "magnitude (dB)"), (phase, "phase (°)")].into_iter().enumerate() {
        let y0 = top + k as f64 * (ph + 30.0);
        let (mut dlo, mut dhi) =
            data.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        if dhi - dlo <= 1e-9 || !dhi.is_finite() || !dlo.is_finite() {
            dlo -= 1.0;
            dhi += 1.0;
        }
        let step = nice_step((dhi - dlo) / 5.0);
        let (dlo, dhi) = ((dlo / step).floor() * step, (dhi / step).ceil() * step);
        let y = |v: f64| y0 + ph - (v - dlo) / (dhi - dlo) * ph;
        let _ = write!(svg, r##"<rect x="{left}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>"##);
        let mut v = dlo;
        while v <= dhi + 1e-9 * step {
            let _ = write!(
                svg,
                r##"<line x1="{left}" x2="{:.1}" y1="{yy:.1}" y2="{yy:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
                left + pw,
                left - 6.0,
                y(v) + 4.0,
                format_tick(v),
                yy = y(v)
            );
            v += step;
        }
        for d in lo.floor() as i32..=hi.ceil() as i32 {
            let om = 10f64.powi(d);
            if om.log10() < lo - 1e-9 || om.log10() > hi + 1e-9 {
                continue;
            }
            let _ = write!(
                svg,
                r##"<line x1="{xx:.1}" x2="{xx:.1}" y1="{y0}" y2="{:.1}" stroke="#ddd"/><text x="{xx:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
                y0 + ph,
                y0 + ph + 15.0,
                format_tick(om),
                xx = x(om)
            );
        }
        let pts: Vec<String> = omega.iter().zip(data).map(|(om, v)| format!("{:.1},{:.1}", x(*om), y(*v))).collect();
        let _ = write!(
            svg,
            r##"<polyline points="{}" fill="none" stroke="#3465a4" stroke-width="2"/><text x="14" y="{:.1}" transform="rotate(-90 14 {:.1})" text-anchor="middle">{label}</text>"##,
            pts.join(" "),
            y0 + ph / 2.0,
            y0 + ph / 2.0
        );
    }
    let _ = write!(
        svg,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">ω (rad/s)</text></svg>"##,
        left + pw / 2.0,
        2.0 * ph + top + 60.0
    );
    svg
}
