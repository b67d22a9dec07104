//! Builtins for motion planning: `plan` finds a collision-free path of a robot through a world, `smooth`
//! shortens one by shortcutting.

use std::rc::Rc;
use std::time::Duration;

use super::{opt, optd, p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::syntax::units::Dim;
use crate::value::{format_number, problem, PathValue, RoadmapValue, RobotValue, Type, Value};
use robo_engine::planning::{self, Options, PlanError};

/// The planners `plan` knows (more come with the planning issue).
const PLANNERS: &[&str] = &["rrt_connect", "rrt", "rrt_star", "prm", "drm", "constrained"];

/// The samplers of `plan` and `roadmap`.
const SAMPLERS: &[&str] = &["uniform", "bridge", "dynamic_domain"];

/// What `planner: "constrained"` can hold.
const HOLDS: &[&str] = &["height", "x", "y", "z", "orientation"];

/// The samples and neighbours of a roadmap built by `plan(…, planner: "prm")` without one.
const PRM_SAMPLES: usize = 500;
const PRM_K: usize = 10;

fn plan_error(c: &Call, e: PlanError, robot: &RobotValue) -> Diag {
    let which = |goal: bool| if goal { ("goal", 3) } else { ("start", 2) };
    match e {
        PlanError::Size { expected } => {
            c.error("robo::value::size", format!("`from:` and `to:` need one value per joint ({expected})"), "here")
        }
        PlanError::OutsideLimits { goal, joint } => {
            let (what, arg) = which(goal);
            c.error_at(
                arg,
                "robo::plan::limits",
                format!("the {what} is outside the limits of joint {} of `{}`", joint + 1, robot.robot.name),
                "outside the limits",
            )
        }
        PlanError::InCollision { goal, nearest } => {
            let (what, arg) = which(goal);
            let p = nearest.on_robot;
            c.error_at(
                arg,
                "robo::plan::collision",
                format!(
                    "the {what} collides: link {} meets obstacle {} at [{}, {}, {}] ({} m deep)",
                    nearest.link,
                    nearest.obstacle + 1,
                    format_number(p.x),
                    format_number(p.y),
                    format_number(p.z),
                    format_number(-nearest.distance)
                ),
                "in collision",
            )
            .with_help("start and goal must be free: `collides(robot, world, q)` tells")
        }
        PlanError::SelfCollision { goal, links } => {
            let (what, arg) = which(goal);
            c.error_at(
                arg,
                "robo::plan::self_collision",
                format!("the {what} collides with itself: links {} and {} meet", links.0, links.1),
                "self-collision",
            )
            .with_help("with `self_collision: true` links that are not neighbours must keep apart; fold the arm differently, or leave the option out")
        }
        PlanError::Unbounded { joint } => c
            .error_at(
                0,
                "robo::plan::unbounded",
                format!("prismatic joint {} has no limits to sample within", joint + 1),
                "no limits",
            )
            .with_help("give the joint a `limits` column"),
        PlanError::Collision(_) => c
            .error_at(
                0,
                "robo::collision::mesh",
                "the robot has a collision mesh that could not be read",
                "an unread mesh",
            )
            .with_help(
                "`urdf` warned which file it could not read; put the mesh where the URDF names it (STL or COLLADA)",
            ),
        PlanError::Constraint { goal, violation, angle } => {
            let (what, arg) = which(goal);
            let by = if angle {
                format!("{}°", format_number(violation.to_degrees()))
            } else {
                format!("{} m", format_number(violation))
            };
            c.error_at(
                arg,
                "robo::plan::constraint",
                format!("the {what} does not keep the constraint: its tool is off by {by}"),
                "off the constraint",
            )
            .with_help("the constraint is what the start holds (its tool height or orientation); give a goal that holds it too, within `tol:`")
        }
        PlanError::NotFound { iterations, checks, timed_out } => c
            .error(
                "robo::plan::not_found",
                format!(
                    "no path found within {} ({iterations} sample{}, {checks} collision checks)",
                    if timed_out { "the time limit" } else { "`max_iterations:`" },
                    if iterations == 1 { "" } else { "s" }
                ),
                "no path",
            )
            .with_help(
                "allow more `max_iterations:` or `time:`, another `seed:`, or check that start and goal are connected",
            ),
        PlanError::Stopped(e) => c.limit_error(e),
    }
}

/// A path value of the robot in the world.
fn path_value(
    path: planning::Path,
    robot: &Rc<RobotValue>,
    world: &Rc<crate::value::WorldValue>,
    planner: impl Into<String>,
    seed: u64,
    step: f64,
) -> Value {
    Value::Path(Rc::new(PathValue {
        path,
        robot: robot.clone(),
        world: world.clone(),
        planner: planner.into(),
        seed,
        step,
    }))
}

/// Planner options with the call's budget, and its `seed:` and `step:` (argument positions given) when set.
fn seeded_options(c: &Call, seed: usize, step: usize) -> Result<Options, Diag> {
    let mut opts = Options { budget: c.budget(), ..Options::default() };
    if c.has(seed) {
        opts.seed = c.int(seed, 0)? as u64;
    }
    if c.has(step) {
        let x = c.num(step)?;
        if !(x > 0.0 && x.is_finite()) {
            return Err(c.error_at(step, "robo::value::range", "the step is an angle > 0", "not > 0"));
        }
        opts.step = x;
    }
    Ok(opts)
}

/// The `sampler:` at argument i (uniform when not given); `range` scales the defaults of the others.
fn sampler_opt(c: &Call, i: usize, range: f64, samplers: &[&'static str]) -> Result<planning::Sampler, Diag> {
    Ok(match c.choice(i, samplers, "uniform")? {
        "bridge" => planning::Sampler::Bridge { sigma: 0.05 * range },
        // twice the default range (a fifth of the diagonal)
        "dynamic_domain" => planning::Sampler::DynamicDomain { radius: 0.4 * range },
        _ => planning::Sampler::Uniform,
    })
}

/// The diagonal of a robot's sampling box (joint space), or 1 when it has none.
fn diagonal(robot: &RobotValue) -> f64 {
    planning::bounds(&robot.robot).map(|b| planning::diagonal(&b)).unwrap_or(1.0)
}

/// A bool argument.
fn flag(c: &Call, i: usize) -> Result<bool, Diag> {
    match c.value(i)? {
        Value::Bool(b) => Ok(*b),
        v => Err(c.type_error(i, v)),
    }
}

/// The constrained task of `plan(…, planner: "constrained", hold: …)`: what the start holds.
fn constrained_task(c: &Call, robot: &RobotValue, from: &[f64]) -> Result<planning::Constrained, Diag> {
    use planning::{Constraint, Projection};
    let hold = c.choice(13, HOLDS, "height")?;
    let pose = robo_engine::kinematics::fk::fk(&robot.robot, from)
        .map_err(|_| c.error("robo::value::size", "`from:` needs one value per joint", "here"))?;
    let constraint = match hold {
        "orientation" => Constraint::Orientation { rotation: pose.rotation },
        axis => {
            let axis = match axis {
                "x" => 0,
                "y" => 1,
                _ => 2,
            };
            Constraint::Coordinate { axis, value: pose.translation.vector[axis] }
        }
    };
    let projection = match c.choice(14, &["retraction", "gradient"], "retraction")? {
        "gradient" => Projection::Gradient,
        _ => Projection::Retraction,
    };
    let tolerance = if c.has(15) { c.num(15)? } else { 1e-3 };
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(c.error_at(15, "robo::value::range", "the tolerance is a distance or an angle > 0", "not > 0"));
    }
    Ok(planning::Constrained { constraint, tolerance, projection, step_size: 0.05 })
}

fn plan_fn(c: &mut Call) -> Result<Value, Diag> {
    let robot = c.robot(0)?;
    let world = c.world(1)?;
    let (from, to) = (c.joints(2, &robot)?, c.joints(3, &robot)?);
    let planner = c.choice(4, PLANNERS, "rrt_connect")?;
    let mut opts = seeded_options(c, 5, 6)?;
    if c.has(7) {
        opts.max_iterations = c.int(7, 1)?;
    } else if planner == "rrt_star" {
        opts.max_iterations = planning::RRT_STAR_ITERATIONS;
    }
    if c.has(8) {
        let t = c.num(8)?;
        if !(t > 0.0 && t.is_finite()) {
            return Err(c.error_at(8, "robo::value::range", "the time limit is a time > 0", "not > 0"));
        }
        opts.time = Some(Duration::from_secs_f64(t));
    }
    if c.has(9) {
        let r = c.num(9)?;
        if !(r > 0.0 && r.is_finite()) {
            return Err(c.error_at(9, "robo::value::range", "the range is a joint distance > 0", "not > 0"));
        }
        opts.range = Some(r);
    }
    opts.sampler = sampler_opt(c, 11, diagonal(&robot), SAMPLERS)?;
    if c.has(12) {
        opts.first = flag(c, 12)?;
    }
    for (i, name, only) in [
        (13, "hold", "constrained"),
        (14, "projection", "constrained"),
        (15, "tol", "constrained"),
        (16, "margin", "drm"),
    ] {
        if c.has(i) && planner != only {
            return Err(c
                .error_at(
                    i,
                    "robo::plan::option",
                    format!("`{name}:` belongs to `planner: \"{only}\"`"),
                    "not used by this planner",
                )
                .with_help(format!("write `planner: \"{only}\"`, or leave `{name}:` out")));
        }
    }
    let mut problem = problem(&robot, &world);
    if c.has(17) {
        problem.self_collision = flag(c, 17)?;
    }
    if c.has(10) && planner != "prm" && planner != "drm" {
        return Err(c
            .error_at(10, "robo::plan::roadmap", "a roadmap is queried by `planner: \"prm\"` or `\"drm\"`", "not used")
            .with_help("write `plan(robot, in: world, from: …, to: …, planner: \"prm\", roadmap: rm)`"));
    }
    if planner == "constrained" {
        let task = constrained_task(c, &robot, &from)?;
        let path =
            planning::constrained_rrt(&problem, &from, &to, &task, &opts).map_err(|e| plan_error(c, e, &robot))?;
        return Ok(path_value(path, &robot, &world, "constrained", opts.seed, opts.step));
    }
    if planner == "drm" {
        if !c.has(10) {
            return Err(c
                .error("robo::plan::roadmap", "`planner: \"drm\"` queries a dynamic roadmap", "no `roadmap:`")
                .with_help("build one with `roadmap(robot, in: world, voxel: 5cm)` and pass it as `roadmap: rm`"));
        }
        let Value::Roadmap(rm) = c.value(10)? else { return Err(c.type_error(10, c.value(10)?)) };
        if rm.map.voxels.is_none() || rm.robot.robot.name != robot.robot.name || rm.robot.robot.n() != robot.robot.n() {
            return Err(c
                .error_at(
                    10,
                    "robo::plan::roadmap",
                    format!("this is not a dynamic roadmap of `{}`", robot.robot.name),
                    "no voxel map for this robot",
                )
                .with_help(
                    "build one for this robot with `roadmap(robot, in: world, voxel: 5cm)`; `voxel:` makes it dynamic",
                ));
        }
        let margin = if c.has(16) { c.num(16)? } else { 0.0 };
        if !(margin >= 0.0 && margin.is_finite()) {
            return Err(c.error_at(16, "robo::value::range", "the margin is a distance ≥ 0", "negative"));
        }
        let (path, _) = planning::drm_query(&problem, &rm.map, &from, &to, margin, &opts).map_err(|e| match e {
            PlanError::NotFound { .. } => {
                c.error(
                    "robo::plan::not_found",
                    "the roadmap's free edges do not connect the start to the goal",
                    "no path",
                )
                .with_help("the new obstacles cut the roadmap: build a denser one (`samples:`), or a smaller `margin:`")
            }
            other => plan_error(c, other, &robot),
        })?;
        return Ok(path_value(path, &robot, &world, "drm", rm.seed, rm.map.step));
    }
    if planner == "prm" {
        let built;
        let mut seed = opts.seed;
        let map = if c.has(10) {
            let Value::Roadmap(rm) = c.value(10)? else { return Err(c.type_error(10, c.value(10)?)) };
            if !Rc::ptr_eq(&rm.world, &world)
                || rm.robot.robot.name != robot.robot.name
                || rm.robot.robot.n() != robot.robot.n()
            {
                return Err(c
                    .error_at(
                        10,
                        "robo::plan::roadmap",
                        format!(
                            "this roadmap was built for `{}` in `{}`, not for `{}` in `{}`",
                            rm.robot.robot.name, rm.world.name, robot.robot.name, world.name
                        ),
                        "another robot or world",
                    )
                    .with_help("build a roadmap for this robot and world: `roadmap(robot, in: world)`"));
            }
            seed = rm.seed;
            &rm.map
        } else {
            built = planning::prm_build(&problem, PRM_SAMPLES, PRM_K, &opts).map_err(|e| plan_error(c, e, &robot))?;
            &built
        };
        let path = planning::prm_query(&problem, map, &from, &to, &opts).map_err(|e| match e {
            PlanError::NotFound { .. } => c
                .error("robo::plan::not_found", "the roadmap does not connect the start to the goal", "no path")
                .with_help("build a denser roadmap (`roadmap(…, samples: 2000)`) or use another planner"),
            other => plan_error(c, other, &robot),
        })?;
        return Ok(path_value(path, &robot, &world, "prm", seed, map.step));
    }
    let found = match planner {
        "rrt" => planning::rrt(&problem, &from, &to, &opts),
        "rrt_star" => planning::rrt_star(&problem, &from, &to, &opts),
        _ => planning::rrt_connect(&problem, &from, &to, &opts),
    };
    let path = found.map_err(|e| plan_error(c, e, &robot))?;
    let name = match opts.sampler {
        planning::Sampler::Uniform => planner.to_string(),
        planning::Sampler::Bridge { .. } => format!("{planner}, bridge sampling"),
        planning::Sampler::DynamicDomain { .. } => format!("{planner}, dynamic domain"),
    };
    Ok(path_value(path, &robot, &world, name, opts.seed, opts.step))
}

fn roadmap_fn(c: &mut Call) -> Result<Value, Diag> {
    let robot = c.robot(0)?;
    let world = c.world(1)?;
    let samples = if c.has(2) { c.int(2, 1)? } else { PRM_SAMPLES };
    let k = if c.has(3) { c.int(3, 1)? } else { PRM_K };
    let mut opts = seeded_options(c, 4, 5)?;
    // a roadmap has no tree to keep domains for
    opts.sampler = sampler_opt(c, 6, diagonal(&robot), &SAMPLERS[..2])?;
    c.check_size(samples as f64 * (robot.robot.n() + k) as f64)?;
    let mut problem = problem(&robot, &world);
    if c.has(8) {
        problem.self_collision = flag(c, 8)?;
    }
    let map = if c.has(7) {
        let voxel = c.num(7)?;
        if !(voxel > 1e-4 && voxel.is_finite()) {
            return Err(c.error_at(
                7,
                "robo::value::range",
                "the voxel side is a length of at least 0.1 mm",
                "too small",
            ));
        }
        planning::drm_build(&problem, samples, k, voxel, &opts)
    } else {
        planning::prm_build(&problem, samples, k, &opts)
    }
    .map_err(|e| plan_error(c, e, &robot))?;
    Ok(Value::Roadmap(Rc::new(RoadmapValue { map, robot, world, seed: opts.seed })))
}

fn cspace_fn(c: &mut Call) -> Result<Value, Diag> {
    let robot = c.robot(0)?;
    let world = c.world(1)?;
    if robot.robot.n() != 2 {
        return Err(c
            .error_at(
                0,
                "robo::plan::cspace",
                format!("cspace draws two-joint arms; `{}` has {} joints", robot.robot.name, robot.robot.n()),
                "not two joints",
            )
            .with_help("for more joints, plan with `plan` and check configurations with `collides`"));
    }
    let resolution = if c.has(2) { c.num(2)? } else { 2f64.to_radians() };
    if !(resolution > 0.0 && resolution.is_finite()) {
        return Err(c.error_at(2, "robo::value::range", "the resolution is a joint step > 0", "not > 0"));
    }
    let grid = cspace_grid(c, &robot, &world, resolution)?;
    Ok(Value::CSpace(Rc::new(crate::value::CSpaceValue { grid, robot, world })))
}

/// The C-space grid of a two-joint arm (at most 4000 cells per joint).
pub(super) fn cspace_grid(
    c: &Call,
    robot: &Rc<RobotValue>,
    world: &Rc<crate::value::WorldValue>,
    resolution: f64,
) -> Result<planning::CSpace, Diag> {
    let problem = problem(robot, world);
    planning::cspace(&problem, resolution, &c.budget()).map_err(|e| plan_error(c, e, robot))
}

fn path_arg(c: &Call, i: usize) -> Result<Rc<PathValue>, Diag> {
    match c.value(i)? {
        Value::Path(p) => Ok(p.clone()),
        v => Err(c.type_error(i, v)),
    }
}

fn smooth_fn(c: &mut Call) -> Result<Value, Diag> {
    if let Value::MapPath(m) = c.value(0)? {
        let m = m.clone();
        let iterations = if c.has(1) { c.int(1, 0)? } else { 100 };
        let seed = if c.has(2) { c.int(2, 0)? as u64 } else { 0 };
        let t0 = std::time::Instant::now();
        let waypoints =
            robo_engine::map::shortcut(&m.map.map, &m.path.waypoints, m.inflate, iterations, seed, &c.budget())
                .map_err(|e| c.limit_error(e))?;
        let mut path = m.path.clone();
        path.waypoints = waypoints;
        path.time += t0.elapsed();
        let method = format!("{}, smoothed", m.method);
        return Ok(Value::MapPath(Rc::new(crate::value::MapPathValue { path, method, ..(*m).clone() })));
    }
    let p = path_arg(c, 0)?;
    let iterations = if c.has(1) { c.int(1, 0)? } else { 100 };
    let seed = if c.has(2) { c.int(2, 0)? as u64 } else { p.seed };
    let problem = problem(&p.robot, &p.world);
    let path = planning::smooth(&problem, &p.path, iterations, seed, p.step, &c.budget())
        .map_err(|e| plan_error(c, e, &p.robot))?;
    Ok(path_value(path, &p.robot, &p.world, format!("{}, smoothed", p.planner), seed, p.step))
}

/// The `step:` of `plan` and `roadmap`.
const STEP: super::Param =
    optd("step", PTy::Num, Dim::Angle, "the largest joint step between two checked states of an edge (default 1°)");

/// The planning builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "plan",
        family: "planning",
        forms: &[&[
            p("robot", PTy::Robot, "the robot (link capsules of its `collision radius`, or its URDF collision shapes)"),
            p("in", PTy::World, "the world of obstacles"),
            p("from", PTy::Vector, "the start configuration"),
            p("to", PTy::Vector, "the goal configuration"),
            opt("planner", PTy::Str, "\"rrt_connect\" (default; two trees), \"rrt\" (one tree with a goal bias), \"rrt_star\" (rewiring; spends all its samples, 2000 by default, and returns the shortest path found), \"prm\" (A* through a roadmap), \"drm\" (a dynamic roadmap among new obstacles) or \"constrained\" (every waypoint holds the start's tool height or orientation)"),
            opt("seed", PTy::Int, "seed of the random samples (default 0): the same seed gives the same path"),
            STEP,
            opt("max_iterations", PTy::Int, "samples at most (default 100000)"),
            optd("time", PTy::Num, Dim::Time, "wall time at most (default: none)"),
            opt("range", PTy::Num, "the longest edge a tree grows by at once, in joint space (default: a fifth of the space's diagonal)"),
            opt("roadmap", PTy::Roadmap, "for `planner: \"prm\"`: the roadmap to query (default: one of 500 samples built for this query); for `\"drm\"`: the dynamic roadmap (`roadmap(…, voxel:)`), queried among this call's world"),
            opt("sampler", PTy::Str, "\"uniform\" (default), \"bridge\" (the bridge test: points between two colliding ones, in narrow passages) or \"dynamic_domain\" (samples only near nodes that were blocked before, where they help)"),
            opt("first", PTy::Any, "for `\"rrt_star\"`: `true` stops at the first path instead of spending every sample"),
            opt("hold", PTy::Str, "for `\"constrained\"`: what the start holds and every waypoint keeps: \"height\" (default; the tool's z), \"x\", \"y\", \"z\" or \"orientation\""),
            opt("projection", PTy::Str, "for `\"constrained\"`: \"retraction\" (default; first-order Newton steps with the Jacobian) or \"gradient\" (randomized gradient descent)"),
            opt("tol", PTy::Num, "for `\"constrained\"`: how far a waypoint may be off the constraint (default 1 mm, or 0.001 rad for an orientation)"),
            optd("margin", PTy::Num, Dim::Length, "for `\"drm\"`: the clearance the roadmap's edges keep from the obstacles (default 0; > 0 is the distance-aware variant)"),
            opt("self_collision", PTy::Any, "`true`: links that are not neighbours (and do not touch at q = 0) must also keep apart from each other (default `false`)"),
        ]],
        returns: ret(Type::Path),
        summary: "A collision-free path from one configuration to another by RRT-Connect (two trees grown towards random samples and towards each other), RRT (one tree, one sample in twenty the goal), RRT* (rewiring: the shortest path within its samples), PRM (A* through a roadmap), DRM (a dynamic roadmap that leaves out the edges new obstacles block) or constrained RRT (the tool's height or orientation held, by first-order retraction or randomized gradient descent). Every edge is free at every configuration on it (proven with a clearance bound, checked states at most `step` apart). The path has .waypoints, .length and the iterations, collision checks and nodes it took.",
        example: "use \"robots/planar2\"; world w { sphere radius: 0.3 at: trans(1.2, 0.6, 0) }; plan(planar2, in: w, from: [0, 0], to: [90deg, 0], seed: 1, step: 5deg).n",
        reference: "lecture 7, RRT-Connect (Kuffner & LaValle 2000)",
        func: plan_fn,
    },
    Builtin {
        name: "roadmap",
        family: "planning",
        forms: &[&[
            p("robot", PTy::Robot, "the robot"),
            p("in", PTy::World, "the world of obstacles"),
            opt("samples", PTy::Int, "free configurations to keep (default 500; at most 20 draws each)"),
            opt("k", PTy::Int, "neighbours each node tries to join (default 10)"),
            opt("seed", PTy::Int, "seed of the samples (default 0)"),
            STEP,
            opt("sampler", PTy::Str, "\"uniform\" (default) or \"bridge\" (nodes in narrow passages)"),
            optd("voxel", PTy::Num, Dim::Length, "makes it a dynamic roadmap (DRM): the side of the voxels each edge's sweep is recorded in, so that `plan(…, planner: \"drm\", roadmap: rm)` in another world leaves out the edges its obstacles block"),
            opt("self_collision", PTy::Any, "`true`: nodes and edges also keep non-neighbouring links apart (default `false`)"),
        ]],
        returns: ret(Type::Roadmap),
        summary: "A probabilistic roadmap (PRM): free configurations sampled uniformly (or by the bridge test), each joined to its k nearest neighbours where the straight edge is free. Built once, it answers any number of `plan(…, planner: \"prm\", roadmap: rm)` queries by A*; with `voxel:` it is a dynamic roadmap that `plan(…, planner: \"drm\", roadmap: rm)` queries among obstacles added later. Fields .nodes, .edges, .samples, .checks.",
        example: "use \"robots/planar2\"; world w { sphere radius: 0.3 at: trans(1.2, 0.6, 0) }; roadmap(planar2, in: w, samples: 200, seed: 1).nodes",
        reference: "lecture 7, probabilistic roadmaps (Kavraki, Švestka, Latombe, Overmars 1996)",
        func: roadmap_fn,
    },
    Builtin {
        name: "cspace",
        family: "planning",
        forms: &[&[
            p("robot", PTy::Robot, "a two-joint arm"),
            p("world", PTy::World, "the obstacles"),
            optd("resolution", PTy::Num, Dim::Angle, "the largest cell side per joint (default 2°)"),
        ]],
        returns: ret(Type::CSpace),
        summary: "The configuration space of a two-joint arm on a grid: each cell free (C_free) or colliding at its centre (C_obs). `plot(cs, \"c.svg\")` draws it; fields .free (a matrix, rows q2, columns q1, 1 where free), .q1, .q2 (the cell centres) and .free_fraction.",
        example: "use \"robots/planar2\"; world w { sphere radius: 0.3 at: trans(1.2, 0.6, 0) }; cspace(planar2, w, resolution: 5deg).free_fraction",
        reference: "lecture 7, Konfigurationsraum",
        func: cspace_fn,
    },
    Builtin {
        name: "smooth",
        family: "planning",
        forms: &[&[
            p("path", PTy::Path, "a path from `plan`, or one on a map (`astar`, `voronoi`, …)"),
            opt("iterations", PTy::Int, "shortcut attempts (default 100)"),
            opt("seed", PTy::Int, "seed of the shortcut points (default: the path's; 0 for a path on a map)"),
        ]],
        returns: ret(Type::Path),
        summary: "A path shortened by shortcutting: two random points of it joined directly where that edge is free. The ends stay and the length never grows.",
        example: "use \"robots/planar2\"; world w { sphere radius: 0.3 at: trans(1.2, 0.6, 0) }; let p = plan(planar2, in: w, from: [0, 0], to: [90deg, 0], seed: 1, step: 5deg); smooth(p, iterations: 50).length <= p.length",
        reference: "lecture 7, path smoothing",
        func: smooth_fn,
    },
];
