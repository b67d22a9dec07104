//! The `plot` builtin: draws an arm at a configuration, or a simulation over time, into an SVG file.

use super::{opt, optd, p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::syntax::units::Dim;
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
            Value::CSpace(cs) => crate::plot::cspace_svg(&cs.grid, &cs.describe(), degrees(&cs.robot), &[], None),
            Value::Roadmap(rm) => {
                let graph = rm.map.graph();
                if rm.robot.robot.n() == 2 {
                    let grid = super::planning::cspace_grid(c, &rm.robot, &rm.world, widest_cell(&rm.robot))?;
                    let title = format!(
                        "roadmap of {} in {}: {} nodes, {} edges",
                        rm.robot.robot.name,
                        rm.world.name,
                        rm.map.nodes.len(),
                        rm.map.edge_count()
                    );
                    let left = crate::plot::cspace_svg(&grid, &title, degrees(&rm.robot), &[], Some(&graph));
                    let (right, w, h) =
                        crate::scene::workspace(&rm.robot.robot, &rm.world.world, &[], Some(&graph), 580.0, 40.0);
                    crate::scene::beside(&left, 580.0, &right, w, h.max(540.0) + 40.0)
                } else {
                    workspace_page(&rm.robot.robot, &rm.world.world, &[], Some(&graph), &rm.describe())
                }
            }
            Value::Path(p) if p.robot.robot.n() == 2 => {
                // the path over the C-space it was planned in, and in the workspace beside it
                let grid = super::planning::cspace_grid(c, &p.robot, &p.world, widest_cell(&p.robot))?;
                let title = format!(
                    "{} in {}: a {} path of length {}",
                    p.robot.robot.name,
                    p.world.name,
                    p.planner,
                    crate::value::format_number(p.path.length())
                );
                let left = crate::plot::cspace_svg(
                    &grid,
                    &title,
                    degrees(&p.robot),
                    &[&p.path.waypoints],
                    Some(&p.path.graph),
                );
                let (right, w, h) = crate::scene::workspace(
                    &p.robot.robot,
                    &p.world.world,
                    &p.path.waypoints,
                    Some(&p.path.graph),
                    580.0,
                    40.0,
                );
                crate::scene::beside(&left, 580.0, &right, w, h.max(540.0) + 40.0)
            }
            Value::Map(m) => crate::mapplot::map_svg(m),
            Value::MapPath(p) => crate::mapplot::path_svg(p),
            Value::Path(p) => {
                workspace_page(&p.robot.robot, &p.world.world, &p.path.waypoints, Some(&p.path.graph), &p.describe())
            }
            other => return Err(c.type_error(0, other)),
        }
    };
    c.write_file(file_arg, svg.as_bytes(), "robo::plot::write")?;
    Ok(Value::Str(file))
}

/// The frames of an animation: 120 configurations along a path (even joint-space speed) or a trajectory
/// (even time steps), the length of one run, and the world.
fn animate_fn(c: &mut Call) -> Result<Value, Diag> {
    let robot = c.robot(0)?;
    let file = c.str(2)?;
    if !file.ends_with(".svg") {
        return Err(c.error_at(
            2,
            "robo::plot::format",
            "animations are written as SVG: the file name ends in `.svg`",
            "not .svg",
        ));
    }
    let n = robot.robot.n();
    let count = 120;
    let (frames, seconds, world) = match c.value(1)? {
        Value::Path(p) => {
            if p.robot.robot.n() != n {
                return Err(c.error_at(
                    1,
                    "robo::value::size",
                    format!("this path moves {} joints, `{}` has {n}", p.robot.robot.n(), robot.robot.name),
                    "another robot's path",
                ));
            }
            let w = &p.path.waypoints;
            let lengths: Vec<f64> = w
                .windows(2)
                .map(|e| e[0].iter().zip(&e[1]).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt())
                .collect();
            let total: f64 = lengths.iter().sum();
            let mut frames = Vec::with_capacity(count + 1);
            for k in 0..=count {
                let mut at = total * k as f64 / count as f64;
                let mut i = 0;
                while i + 1 < lengths.len() && at > lengths[i] {
                    at -= lengths[i];
                    i += 1;
                }
                let s = if lengths.get(i).is_some_and(|l| *l > 0.0) { (at / lengths[i]).clamp(0.0, 1.0) } else { 0.0 };
                let (a, b) = (&w[i], w.get(i + 1).unwrap_or(&w[i]));
                frames.push(a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect::<Vec<f64>>());
            }
            (frames, 4.0, Some(p.world.clone()))
        }
        Value::Trajectory(m) => {
            if m.traj.dof() != n {
                return Err(c.error_at(
                    1,
                    "robo::value::size",
                    format!("this trajectory moves {} joints, `{}` has {n}", m.traj.dof(), robot.robot.name),
                    "another size",
                ));
            }
            let duration = m.traj.duration();
            let times: Vec<f64> = (0..=count).map(|k| duration * k as f64 / count as f64).collect();
            let cols = super::trajectory::sample(c, m, &times)?;
            let frames = (0..times.len()).map(|r| (0..n).map(|i| cols[i][r]).collect()).collect();
            (frames, duration, None)
        }
        other => return Err(c.type_error(1, other)),
    };
    let world = if c.has(3) { Some(c.world(3)?) } else { world };
    let seconds = if c.has(4) {
        let d = c.num(4)?;
        if !(d > 0.0 && d.is_finite()) {
            return Err(c.error_at(4, "robo::value::range", "the duration is a time > 0", "not > 0"));
        }
        d
    } else {
        seconds
    };
    let empty = robo_engine::collision::World::default();
    let obstacles = world.as_ref().map_or(&empty, |w| &w.world);
    let title =
        format!("{} moving{}", robot.robot.name, world.as_ref().map(|w| format!(" in {}", w.name)).unwrap_or_default());
    let svg = crate::scene::animate(&robot.robot, obstacles, &frames, seconds, &title);
    c.write_file(2, svg.as_bytes(), "robo::plot::write")?;
    Ok(Value::Str(file))
}

/// The C-space cell of a path or roadmap picture: 240 cells along the longer range of the sampling box.
fn widest_cell(robot: &crate::value::RobotValue) -> f64 {
    let widest = robo_engine::planning::bounds(&robot.robot)
        .unwrap_or_default()
        .iter()
        .map(|(lo, hi)| hi - lo)
        .fold(0.0, f64::max);
    (widest / 240.0).max(1e-6)
}

/// The workspace views alone, with a title.
fn workspace_page(
    robot: &robo_engine::model::Robot,
    world: &robo_engine::collision::World,
    waypoints: &[Vec<f64>],
    graph: Option<&robo_engine::planning::Graph>,
    title: &str,
) -> String {
    let (group, w, h) = crate::scene::workspace(robot, world, waypoints, graph, 0.0, 30.0);
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{:.0}" viewBox="0 0 {w:.0} {:.0}" font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/><text x="{:.1}" y="20" text-anchor="middle" font-size="14">{}</text>{group}</svg>
"#,
        h + 30.0,
        h + 30.0,
        w / 2.0,
        crate::plot::escape(title)
    )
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
pub static BUILTINS: &[Builtin] = &[
Builtin {
    name: "animate",
    family: "plots",
    forms: &[&[
        p("robot", PTy::Robot, "the robot"),
        p("motion", PTy::Any, "a path (from `plan`) or a trajectory of the robot's joints"),
        p("file", PTy::Str, "the SVG file to write, relative to the script's folder"),
        opt("in", PTy::World, "the obstacles to draw (default: the path's world; none for a trajectory)"),
        optd("duration", PTy::Num, Dim::Time, "how long one run of the animation lasts (default: the trajectory's duration, 4 s for a path)"),
    ]],
    returns: ret(Type::Str),
    summary: "Writes an animated SVG of the arm moving along a path or trajectory among the obstacles, repeating (SMIL animation: it plays in any browser, no script): the x–y view for planar arms, top and side views for spatial ones, with the tool's way dashed. A path is played at even joint-space speed, a trajectory in its own time. Returns the file name.",
    example: "use \"robots/planar2\"; world w { sphere radius: 0.3 at: trans(1.2, 0.6, 0) }; let p = plan(planar2, in: w, from: [0, 0], to: [90deg, 0], seed: 1, step: 5deg); animate(planar2, p, \"doc-example-move.svg\")",
    reference: "lecture 7",
    func: animate_fn,
},
Builtin {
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
        &[p("value", PTy::Any, "a simulation, trajectory, path, roadmap, C-space or map"), p("file", PTy::Str, "the SVG file to write, relative to the script's folder")],
    ],
    returns: ret(Type::Str),
    summary: "Draws into an SVG file: plot(robot, q, file) the arm at q as a stick figure with its joints and frames (x red, y green, z blue), one x–y view with the velocity manipulability ellipse for planar arms, top and side views for spatial ones; plot(simulation, file) q, q̇ and τ of every joint over time; plot(trajectory, file) q, q̇ and q̈ per joint over time, and for moves of a robot the tool path in a top and a side view; plot(path, file) for a two-joint arm the C-space with the planner's tree or roadmap and the path beside the workspace with the obstacles, the tree's tool positions, the tool's way and the arm at start (blue) and goal (red), for other arms the workspace views; plot(roadmap, file) likewise; plot(cspace, file) C_free and C_obs; plot(map, file) a map's obstacles; plot(path on a map, file) the map, the obstacles grown by the robot's radius, what the method built (the grid and the cells A* expanded, the roadmap, the cells and the channel the path runs through, the force field and its local minimum) and the path. Returns the file name.",
    example: "use \"robots/planar2\"; plot(planar2, [30deg, 45deg], \"doc-example-arm.svg\")",
    reference: "",
    func: plot_fn,
},
];
