//! The `plot` builtin: draws an arm at a configuration, or a simulation over time, into an SVG file.

use super::{opt, p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::value::{Type, Value};

fn plot_fn(c: &mut Call) -> Result<Value, Diag> {
    let file_arg = if c.form == 0 { 2 } else { 1 };
    let file = c.str(file_arg)?;
    if !file.ends_with(".svg") {
        return Err(c.error_at(
            file_arg,
            "robo::plot::format",
            "plots are written as SVG: the file name ends in `.svg`",
            "not .svg",
        ));
    }
    let svg = if c.form == 0 {
        let r = c.robot(0)?;
        let q = c.joints(1, &r)?;
        let kind = match c.choice(3, &["velocity", "force", "none"], "velocity")? {
            "force" => crate::plot::EllipseKind::Force,
            "none" => crate::plot::EllipseKind::None,
            _ => crate::plot::EllipseKind::Velocity,
        };
        crate::plot::arm_svg(&r.robot, &q, kind).map_err(|e| c.error(e_code(), e, ""))?
    } else {
        match c.value(0)? {
            Value::Sim(s) => {
                let u = crate::plot::Units::of(Some(&s.structure));
                crate::plot::time_series_with_path_svg(
                    &format!("simulation of {}", s.what),
                    &s.record.t,
                    &[(&u.label("q", 0), &s.record.q), (&u.label("q̇", 1), &s.record.qd), (&u.torque(), &s.record.tau)],
                    s.setpoint.as_deref(),
                    None,
                )
            }
            Value::Trajectory(m) => trajectory_svg(c, m)?,
            Value::CSpace(cs) => crate::plot::cspace_svg(&cs.grid, &cs.describe(), degrees(&cs.robot), &[]),
            Value::Path(p) if p.robot.robot.n() == 2 => {
                // the path over the C-space it was planned in
                // 240 cells along the longer range of the planner's sampling box (a path exists, so it has one)
                let widest = robo_engine::planning::bounds(&p.robot.robot)
                    .unwrap_or_default()
                    .iter()
                    .map(|(lo, hi)| hi - lo)
                    .fold(0.0, f64::max);
                let resolution = (widest / 240.0).max(1e-6);
                let grid = super::planning::cspace_grid(c, &p.robot, &p.world, resolution)?;
                let title = format!(
                    "{} in {}: a {} path of length {}",
                    p.robot.robot.name,
                    p.world.name,
                    p.planner,
                    crate::value::format_number(p.path.length())
                );
                crate::plot::cspace_svg(&grid, &title, degrees(&p.robot), &[&p.path.waypoints])
            }
            Value::Path(p) => {
                // more joints: the joint values along the path, by waypoint
                let t: Vec<f64> = (0..p.path.waypoints.len()).map(|k| k as f64).collect();
                let u = crate::plot::Units::of(Some(&p.robot.structure()));
                crate::plot::time_series_with_path_svg(
                    &p.describe(),
                    &t,
                    &[(&u.label("q", 0), &p.path.waypoints)],
                    None,
                    None,
                )
            }
            other => return Err(c.type_error(0, other)),
        }
    };
    c.write_file(file_arg, svg.as_bytes(), "robo::plot::write")?;
    Ok(Value::Str(file))
}

/// q, q̇ and q̈ over time, and the tool path for moves of a robot.
fn trajectory_svg(c: &Call, m: &crate::value::TrajValue) -> Result<String, Diag> {
    let duration = m.traj.duration();
    let samples = 600;
    let times: Vec<f64> = (0..=samples).map(|k| duration * k as f64 / samples as f64).collect();
    let cols = super::trajectory::sample(c, m, &times)?;
    let n = m.traj.dof();
    let rows = |k: usize| -> Vec<Vec<f64>> {
        (0..times.len()).map(|r| (0..n).map(|i| cols[k * n + i][r]).collect()).collect()
    };
    let (q, qd, qdd) = (rows(0), rows(1), rows(2));
    let path: Option<Vec<[f64; 3]>> = match (&m.traj, &m.robot) {
        (robo_engine::trajectory::Trajectory::Cartesian(cart), _) => Some(
            times
                .iter()
                .map(|&t| {
                    let p = cart.path.eval(t).pose.translation.vector;
                    [p.x, p.y, p.z]
                })
                .collect(),
        ),
        (_, Some(r)) => Some(
            q.iter()
                .map(|qi| {
                    let p = robo_engine::kinematics::fk::fk_unchecked(&r.robot, qi).translation.vector;
                    [p.x, p.y, p.z]
                })
                .collect(),
        ),
        _ => None,
    };
    let structure = m.robot.as_ref().map(|r| r.structure());
    let u = crate::plot::Units::of(structure.as_deref());
    Ok(crate::plot::time_series_with_path_svg(
        &m.describe(),
        &times,
        &[(&u.label("q", 0), &q), (&u.label("q̇", 1), &qd), (&u.label("q̈", 2), &qdd)],
        None,
        path.as_deref(),
    ))
}

/// Which joints of a robot are revolute (their axes are drawn in degrees).
fn degrees(r: &crate::value::RobotValue) -> [bool; 2] {
    let rev = |i: usize| r.robot.joints.get(i).is_some_and(|j| j.kind == robo_engine::model::JointKind::Revolute);
    [rev(0), rev(1)]
}

fn e_code() -> &'static str {
    "robo::plot"
}

/// The plotting builtins.
pub static BUILTINS: &[Builtin] = &[Builtin {
    name: "plot",
    family: "plots",
    forms: &[
        &[
            p("robot", PTy::Robot, "the robot"),
            p("q", PTy::Vector, "joint values"),
            p("file", PTy::Str, "the SVG file to write, relative to the script's folder"),
            opt(
                "ellipse",
                PTy::Str,
                "the manipulability ellipse at the tool: \"velocity\" (default), \"force\" or \"none\"; spatial arms get its projection in each view",
            ),
        ],
        &[p("value", PTy::Any, "a simulation or a trajectory"), p("file", PTy::Str, "the SVG file to write, relative to the script's folder")],
    ],
    returns: ret(Type::Str),
    summary: "Draws into an SVG file: plot(robot, q, file) the arm at q as a stick figure with its joints and frames (x red, y green, z blue), one x–y view with the velocity manipulability ellipse for planar arms, top and side views for spatial ones; plot(simulation, file) q, q̇ and τ of every joint over time; plot(trajectory, file) q, q̇ and q̈ per joint over time, and for moves of a robot the tool path in a top and a side view. Returns the file name.",
    example: "use \"robots/planar2\"; plot(planar2, [30deg, 45deg], \"doc-example-arm.svg\")",
    reference: "",
    func: plot_fn,
}];
