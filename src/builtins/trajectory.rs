//! Builtins for trajectories: `ptp`, `spline`, `lin`, `circ`, `bezier`, `split`, `bernstein`, `sequence`
//! make and join moves; `sample` turns a move or a simulation into a table, `write_csv` writes one, and
//! `check_limits` reports where a move leaves the robot's limits.

use std::rc::Rc;

use nalgebra::Vector3;

use super::{opt, optd, p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::syntax::units::Dim;
use crate::value::{follow_text, format_number, RobotValue, Table, TrajValue, Type, Value};
use robo_engine::kinematics::{fk, ik};
use robo_engine::model::chain::Iso;
use robo_engine::trajectory::limits::Quantity;
use robo_engine::trajectory::{
    self as traj, Bezier, BlendError, Cartesian, Ends, FollowError, FollowFailure, PathLimits, PosePath, ProfileError,
    Ptp, PtpSpec, SampleError, Segment, Sequence, Shape, Spline, SplineError, Sync, Trajectory,
};

// ---------------------------------------------------------------------------------------------------------
// argument helpers

/// A number or a vector of n, as n numbers.
fn per_joint(c: &Call, i: usize, n: usize) -> Result<Vec<f64>, Diag> {
    match c.value(i)? {
        Value::Num(x) => Ok(vec![*x; n]),
        Value::Vector(v) if v.len() == n => Ok(v.as_slice().to_vec()),
        Value::Vector(v) => Err(c
            .error_at(
                i,
                "robo::value::size",
                format!(
                    "`{}` needs one value per joint ({n}), this vector has {}",
                    c.builtin.forms[c.form][i].name,
                    v.len()
                ),
                format!("{} values", v.len()),
            )
            .with_help("or one number for all joints")),
        other => Err(c.type_error(i, other)),
    }
}

/// A point: a number (then the move is scalar) or a vector.
fn point(c: &Call, i: usize, v: &Value) -> Result<(Vec<f64>, bool), Diag> {
    match v {
        Value::Num(x) => Ok((vec![*x], true)),
        Value::Vector(v) => Ok((v.as_slice().to_vec(), false)),
        other => Err(c.error_at(
            i,
            "robo::type::argument",
            format!("a point is a number or a vector, found {}", other.ty().phrase()),
            "not a point",
        )),
    }
}

/// A list of points (numbers or vectors, or the rows of a matrix).
fn points(c: &Call, i: usize) -> Result<(Vec<Vec<f64>>, bool), Diag> {
    let out = match c.value(i)? {
        Value::List(items) => {
            let mut pts = Vec::with_capacity(items.len());
            let mut scalar = true;
            for it in items.iter() {
                let (p, s) = point(c, i, it)?;
                scalar &= s;
                pts.push(p);
            }
            (pts, scalar && !items.is_empty())
        }
        Value::Vector(v) => (v.iter().map(|x| vec![*x]).collect(), true),
        Value::Matrix(m) => ((0..m.nrows()).map(|r| m.row(r).iter().copied().collect()).collect(), false),
        other => return Err(c.type_error(i, other)),
    };
    let dim = out.0.first().map(|p| p.len()).unwrap_or(0);
    if let Some(k) = out.0.iter().position(|p| p.len() != dim) {
        return Err(c.error_at(
            i,
            "robo::value::size",
            format!("point {} has {} values, point 1 has {dim}", k + 1, out.0[k].len()),
            "points of different sizes",
        ));
    }
    Ok(out)
}

fn profile_diag(c: &Call, joint: Option<usize>, e: &ProfileError, duration_arg: usize) -> Diag {
    let who = match joint {
        Some(j) => format!("joint {}", j + 1),
        None => "the move".to_string(),
    };
    match e {
        ProfileError::BadLimit => c
            .error(
                "robo::trajectory::limits",
                format!("the velocity and acceleration limits of {who} must be positive and finite"),
                "here",
            )
            .with_help("give vmax: and amax: as positive numbers, one for all joints or one per joint"),
        ProfileError::BadBoundary => c
            .error(
                "robo::trajectory::boundary",
                format!("the start or end velocity of {who} is above vmax or points against the move"),
                "here",
            )
            .with_help("v0 and v1 go in the direction of the move and stay within vmax"),
        ProfileError::TooShort { needed } => c
            .error(
                "robo::trajectory::boundary",
                format!(
                    "{who} cannot change from its start to its end velocity within the move: at amax that takes a distance of {}",
                    format_number(*needed)
                ),
                "here",
            )
            .with_help("lower v0 or v1, or raise amax"),
        ProfileError::DurationTooShort { minimum } => {
            let d = if c.has(duration_arg) {
                format!("duration {} s", format_number(c.num(duration_arg).unwrap_or(0.0)))
            } else {
                "this duration".into()
            };
            Diag::error(
                "robo::trajectory::duration",
                format!("{d} cannot be met: {who} needs at least {} s within its limits", format_number(*minimum)),
                c.arg_span(duration_arg),
                "too short",
            )
            .with_help("give a longer duration, or raise vmax and amax")
        }
        ProfileError::DurationTooLong { maximum } => Diag::error(
            "robo::trajectory::duration",
            format!(
                "with its start and end velocities {who} cannot be slowed to last so long: at most {} s",
                format_number(*maximum)
            ),
            c.arg_span(duration_arg),
            "too long",
        )
        .with_help("shorten the duration or lower v0 and v1"),
    }
}

fn robot_rates(c: &Call, i: usize, robot: Option<&RobotValue>, n: usize, vel: bool) -> Result<Vec<f64>, Diag> {
    if c.has(i) {
        return per_joint(c, i, n);
    }
    let word = if vel { "vmax" } else { "amax" };
    let Some(r) = robot else {
        return Err(c.error("robo::call::missing", format!("`ptp` without a robot needs `{word}:`"), "here"));
    };
    r.robot.joints.iter().map(|j| if vel { j.vmax } else { j.amax }).collect::<Option<Vec<f64>>>().ok_or_else(|| {
        c.error(
            "robo::call::missing",
            format!(
                "`ptp` needs `{word}:`: robot `{}` has no {} limits",
                r.robot.name,
                if vel { "velocity" } else { "acceleration" }
            ),
            "here",
        )
        .with_help(format!(
            "give `{word}:` (one number, or one per joint), or add a `{word}` column to the robot's DH table"
        ))
    })
}

// ---------------------------------------------------------------------------------------------------------
// builtins

fn ptp_fn(c: &mut Call) -> Result<Value, Diag> {
    let off = if c.form == 0 { 1 } else { 0 };
    let robot = if c.form == 0 { Some(c.robot(0)?) } else { None };
    let (from, s1) = point(c, off, c.value(off)?)?;
    let (to, s2) = point(c, off + 1, c.value(off + 1)?)?;
    let n = from.len();
    if to.len() != n {
        return Err(c.error_at(
            off + 1,
            "robo::value::size",
            format!("`to` has {} values, `from` {n}", to.len()),
            format!("{} values", to.len()),
        ));
    }
    if let Some(r) = &robot {
        for (i, arg) in [(off, &from), (off + 1, &to)] {
            if arg.len() != r.robot.n() {
                c.joints(i, r)?;
            }
        }
        if let Some(j) = (0..n).find(|&j| !limit_ok(r, j, from[j]) || !limit_ok(r, j, to[j])) {
            c.warn(
                "robo::trajectory::joint_limits",
                format!("the move starts or ends outside the limits of joint {} of `{}`", j + 1, r.robot.name),
                "check_limits(robot, m) lists every violation",
            );
        }
    }
    let vmax = robot_rates(c, off + 2, robot.as_deref(), n, true)?;
    let amax = robot_rates(c, off + 3, robot.as_deref(), n, false)?;
    let shape = match c.choice(off + 4, &["trapezoid", "sine"], "trapezoid")? {
        "sine" => Shape::Sine,
        _ => Shape::Trapezoid,
    };
    let sync = match c.choice(off + 5, &["none", "time", "full"], "time")? {
        "none" => Sync::None,
        "full" => Sync::Full,
        _ => Sync::Time,
    };
    let duration = if c.has(off + 6) { Some(c.num(off + 6)?) } else { None };
    if let Some(d) = duration {
        if !(d > 0.0 && d.is_finite()) {
            return Err(c.error_at(
                off + 6,
                "robo::trajectory::duration",
                "a duration must be positive",
                "not positive",
            ));
        }
    }
    if sync == Sync::Full && (c.has(off + 7) || c.has(off + 8)) {
        let arg = if c.has(off + 7) { off + 7 } else { off + 8 };
        return Err(c
            .error_at(
                arg,
                "robo::trajectory::boundary",
                "a fully synchronous move goes from rest to rest",
                "not with sync \"full\"",
            )
            .with_help("drop v0/v1, or use sync: \"time\" (all joints end together) for moves through a velocity"));
    }
    let v0 = if c.has(off + 7) { per_joint(c, off + 7, n)? } else { vec![0.0; n] };
    let v1 = if c.has(off + 8) { per_joint(c, off + 8, n)? } else { vec![0.0; n] };
    let spec = PtpSpec { from, to, vmax, amax, v0, v1, shape, sync, duration };
    let m = Ptp::new(&spec).map_err(|e| profile_diag(c, e.joint, &e.error, off + 6))?;
    Ok(TrajValue::value(Trajectory::Ptp(m), "ptp", robot, s1 && s2))
}

fn limit_ok(r: &RobotValue, j: usize, x: f64) -> bool {
    r.robot.joints[j].limits.is_none_or(|(lo, hi)| x >= lo - 1e-12 && x <= hi + 1e-12)
}

fn spline_fn(c: &mut Call) -> Result<Value, Diag> {
    let (pts, scalar) = points(c, 0)?;
    if pts.len() < 2 {
        return Err(c.error_at(0, "robo::trajectory::points", "a spline needs at least two points", "too few points"));
    }
    let dim = pts[0].len();
    let times: Vec<f64> = if c.has(1) {
        let t = c.vector(1)?;
        if t.len() != pts.len() {
            return Err(c.error_at(
                1,
                "robo::value::size",
                format!("{} times for {} points", t.len(), pts.len()),
                "one time per point",
            ));
        }
        t.as_slice().to_vec()
    } else {
        (0..pts.len()).map(|k| k as f64).collect()
    };
    let ends = match c.choice(2, &["clamped", "natural"], "clamped")? {
        "natural" => {
            if c.has(3) || c.has(4) {
                return Err(c
                    .error_at(
                        if c.has(3) { 3 } else { 4 },
                        "robo::trajectory::ends",
                        "natural ends have zero acceleration, not given velocities",
                        "not with natural ends",
                    )
                    .with_help("drop v0/v1, or use ends: \"clamped\""));
            }
            Ends::Natural
        }
        _ => Ends::Clamped(
            if c.has(3) { per_joint(c, 3, dim)? } else { vec![0.0; dim] },
            if c.has(4) { per_joint(c, 4, dim)? } else { vec![0.0; dim] },
        ),
    };
    let s = Spline::new(&times, &pts, &ends).map_err(|e| match e {
        SplineError::TimesNotIncreasing(k) => c
            .error_at(1, "robo::trajectory::times", format!("time {} is not after time {k}", k + 1), "not increasing")
            .with_help("the times of the points increase strictly"),
        SplineError::TooFewPoints => {
            c.error_at(0, "robo::trajectory::points", "a spline needs at least two points", "")
        }
        SplineError::Ragged(k) => c.error_at(0, "robo::value::size", format!("point {} has another size", k + 1), ""),
    })?;
    Ok(TrajValue::value(Trajectory::Spline(s), "spline", None, scalar))
}

/// A pose argument (a pose, a 4×4 matrix) or a joint vector (then its FK pose and the configuration).
enum Place {
    Pose(Iso),
    Point(Vector3<f64>),
    Joints(Vec<f64>),
}

fn place(c: &Call, i: usize, robot: &RobotValue, allow_joints: bool) -> Result<Place, Diag> {
    let v = c.value(i)?;
    match v {
        Value::Vector(q) if allow_joints && q.len() == robot.robot.n() => Ok(Place::Joints(q.as_slice().to_vec())),
        Value::Vector(p) if p.len() == 3 => Ok(Place::Point(Vector3::new(p[0], p[1], p[2]))),
        Value::Pose(_) | Value::Matrix(_) | Value::DualQuat(_) => Ok(Place::Pose(c.pose(i)?)),
        Value::Vector(q) => Err(c.error_at(
            i,
            "robo::value::size",
            format!(
                "`{}` is a pose, a point [x, y, z]{}; this vector has {} values",
                c.builtin.forms[c.form][i].name,
                if allow_joints {
                    format!(" or the {} joint values of the start", robot.robot.n())
                } else {
                    String::new()
                },
                q.len()
            ),
            format!("{} values", q.len()),
        )),
        other => Err(c.type_error(i, other)),
    }
}

fn follow_diag(c: &Call, kind: &str, e: &FollowError) -> Diag {
    let p = e.position;
    let at = format!(
        "at t = {} s ({} % of the way), tool at [{}, {}, {}]",
        format_number(e.t),
        format_number((e.fraction * 1000.0).round() / 10.0),
        format_number(p.x),
        format_number(p.y),
        format_number(p.z)
    );
    let (message, help) = match &e.reason {
        FollowFailure::OutOfReach { beyond } => (
            format!(
                "the {kind} move leaves the workspace {at}: at least {} m beyond the reach",
                format_number(*beyond)
            ),
            "shorten the move or bring it closer to the robot's base",
        ),
        FollowFailure::Singular { .. } => (
            format!("the {kind} move passes a singular configuration {at}: {}", follow_text(&e.reason)),
            "move the path away from the singularity (a stretched arm, aligned wrist axes), or use ptp there",
        ),
        FollowFailure::Boundary { .. } => (
            format!("the {kind} move leaves the workspace {at}: {}", follow_text(&e.reason)),
            "shorten the move or bring it closer to the robot's base",
        ),
        FollowFailure::NoSolution { .. } => (
            format!("the {kind} move cannot be followed {at}: {}", follow_text(&e.reason)),
            "the path leaves the reachable workspace or the joint limits there",
        ),
        FollowFailure::Jump { .. } => (
            format!("the {kind} move cannot be followed continuously {at}: {}", follow_text(&e.reason)),
            "a path through a singularity changes the arm's branch; go around it, or use ptp",
        ),
        FollowFailure::StartMismatch { .. } => (
            format!("the start of the {kind} move does not match: {}", follow_text(&e.reason)),
            "give `from:` as the start pose, or as joint values that reach it",
        ),
    };
    c.error("robo::trajectory::unreachable", message, "this move").with_help(help)
}

fn cart_limits(c: &Call, v: usize) -> Result<PathLimits, Diag> {
    let lim = PathLimits {
        v: c.num(v)?,
        a: c.num(v + 1)?,
        w: if c.has(v + 2) { c.num(v + 2)? } else { f64::INFINITY },
        dw: f64::INFINITY,
    };
    for (k, x) in [(v, lim.v), (v + 1, lim.a), (v + 2, lim.w)] {
        if x.is_nan() || x <= 0.0 || (k < v + 2 && !x.is_finite()) {
            return Err(c.error_at(
                k,
                "robo::trajectory::limits",
                "a speed or acceleration limit must be positive",
                "not positive",
            ));
        }
    }
    let dw = if lim.w.is_finite() {
        if c.has(v + 3) {
            c.num(v + 3)?
        } else {
            lim.w * lim.a / lim.v
        }
    } else {
        f64::INFINITY
    };
    if dw.is_nan() || dw <= 0.0 {
        return Err(c.error_at(
            v + 3,
            "robo::trajectory::limits",
            "an acceleration limit must be positive",
            "not positive",
        ));
    }
    Ok(PathLimits { dw, ..lim })
}

/// The start configuration and pose of a Cartesian move.
fn start_of(c: &Call, from: &Place, robot: &RobotValue, seed: usize) -> Result<(Vec<f64>, Iso), Diag> {
    let target = match from {
        Place::Joints(q) => return Ok((q.clone(), fk::fk_unchecked(&robot.robot, q))),
        Place::Pose(p) => ik::Target::Pose(*p),
        Place::Point(p) => ik::Target::Position(*p),
    };
    let mut opts = ik::Options::default();
    if c.has(seed) {
        opts.q0 = Some(c.joints(seed, robot)?);
    }
    let sol = ik::solve(&robot.robot, &target, &opts).map_err(|_| {
        c.error("robo::trajectory::unreachable", "the start of the move has no IK solution", "this move")
            .with_help("give `from:` as joint values")
    })?;
    // a pose is the start as given; a point starts with the orientation the solution has there
    let pose = match from {
        Place::Pose(p) => *p,
        _ => fk::fk_unchecked(&robot.robot, &sol.q),
    };
    Ok((sol.q, pose))
}

fn target_pose(to: &Place, start: &Iso, robot: &RobotValue) -> Iso {
    match to {
        Place::Pose(p) => *p,
        Place::Point(p) => Iso::from_parts((*p).into(), start.rotation),
        Place::Joints(q) => fk::fk_unchecked(&robot.robot, q),
    }
}

fn default_samples(duration: f64) -> usize {
    ((duration / 0.005).ceil() as usize + 1).clamp(50, 20_000)
}

/// Arms that cannot turn the tool (a planar arm of two joints) follow only the position.
fn position_only(robot: &RobotValue) -> bool {
    !robo_engine::kinematics::manipulability::task_rows(&robot.robot).iter().any(|&r| r >= 3)
}

fn cartesian(c: &mut Call, kind: &'static str) -> Result<Value, Diag> {
    let robot = c.robot(0)?;
    let circ = kind == "circ";
    let to_arg = if circ { 3 } else { 2 };
    let from = place(c, 1, &robot, true)?;
    let to = place(c, to_arg, &robot, false)?;
    let lim = cart_limits(c, to_arg + 1)?;
    let samples_arg = to_arg + 5;
    let seed_arg = to_arg + 6;
    // a start given as a pose may be taken on any IK branch: try them, nearest `q0:` first
    let (starts, start) = match &from {
        Place::Pose(p) => {
            let near = if c.has(seed_arg) { Some(c.joints(seed_arg, &robot)?) } else { None };
            let starts = traj::cartesian::start_branches(&robot.robot, &ik::Target::Pose(*p), near.as_deref());
            if starts.is_empty() {
                return Err(c
                    .error("robo::trajectory::unreachable", "the start of the move has no IK solution", "this move")
                    .with_help("give `from:` as joint values"));
            }
            (starts, *p)
        }
        _ => {
            let (q0, start) = start_of(c, &from, &robot, seed_arg)?;
            (vec![q0], start)
        }
    };
    let end = target_pose(&to, &start, &robot);
    let pos_only = position_only(&robot);
    let end = if pos_only { Iso::from_parts(end.translation, start.rotation) } else { end };
    let seg = if circ {
        let via = match place(c, 2, &robot, false)? {
            Place::Pose(p) => p.translation.vector,
            Place::Point(p) => p,
            Place::Joints(q) => fk::fk_unchecked(&robot.robot, &q).translation.vector,
        };
        Segment::arc(&start, &via, &end, &lim)
    } else {
        Segment::line(&start, &end, &lim)
    }
    .map_err(|e| match e {
        traj::cartesian::PathError::Collinear => c
            .error_at(
                2,
                "robo::trajectory::circle",
                "the start, via and end points lie on one line: no circle passes through them",
                "on one line",
            )
            .with_help("move the via point off the line, or use lin"),
        traj::cartesian::PathError::NoMotion => c.error(
            "robo::trajectory::no_motion",
            format!("the {kind} move goes nowhere: start and end are the same pose"),
            "this move",
        ),
        traj::cartesian::PathError::NeedsAngularSpeed => c
            .error("robo::trajectory::limits", "a pure reorientation needs an angular speed limit", "this move")
            .with_help("give `w:` (rad/s)"),
        traj::cartesian::PathError::Profile(_) => {
            c.error("robo::trajectory::limits", "the limits must be positive", "this move")
        }
    })?;
    let path = PosePath::single(seg);
    let samples = if c.has(samples_arg) { c.int(samples_arg, 2)? } else { default_samples(path.duration()) };
    if samples > 1_000_000 {
        return Err(c.error_at(
            samples_arg,
            "robo::trajectory::samples",
            "at most 1,000,000 samples are solved along a move",
            "too many",
        ));
    }
    let (m, _) = traj::cartesian::follow_first(&robot.robot, &path, pos_only, &starts, samples).map_err(|fails| {
        let d = follow_diag(c, kind, &fails[0].1);
        if fails.len() < 2 {
            return d;
        }
        let tried: Vec<String> = fails
            .iter()
            .map(|(q, e)| {
                let q: Vec<String> = q.iter().map(|x| format_number(*x)).collect();
                format!("[{}] stops {} % of the way", q.join(", "), format_number((e.fraction * 1000.0).round() / 10.0))
            })
            .collect();
        let help = d.help.clone().unwrap_or_default();
        d.with_help(format!(
            "{help}; every start branch of the pose was tried ({}), in this order: {}",
            fails.len(),
            tried.join("; ")
        ))
    })?;
    Ok(TrajValue::value(Trajectory::Cartesian(Box::new(m)), kind, Some(robot), false))
}

fn lin_fn(c: &mut Call) -> Result<Value, Diag> {
    cartesian(c, "lin")
}

fn circ_fn(c: &mut Call) -> Result<Value, Diag> {
    cartesian(c, "circ")
}

fn bezier_fn(c: &mut Call) -> Result<Value, Diag> {
    let (pts, scalar) = points(c, 0)?;
    if pts.is_empty() {
        return Err(c.error_at(0, "robo::trajectory::points", "a Bézier curve needs at least one point", "no points"));
    }
    let duration = c.num_or(1, 1.0)?;
    if !(duration > 0.0 && duration.is_finite()) {
        return Err(c.error_at(1, "robo::trajectory::duration", "a duration must be positive", "not positive"));
    }
    Ok(TrajValue::value(Trajectory::bezier(Bezier { points: pts }, duration), "bezier", None, scalar))
}

fn trajectory_arg(c: &Call, i: usize) -> Result<Rc<TrajValue>, Diag> {
    match c.value(i)? {
        Value::Trajectory(t) => Ok(t.clone()),
        other => Err(c.type_error(i, other)),
    }
}

fn split_fn(c: &mut Call) -> Result<Value, Diag> {
    let b = trajectory_arg(c, 0)?;
    let Trajectory::Bezier { curve, duration, .. } = &b.traj else {
        return Err(c.error_at(
            0,
            "robo::type::argument",
            format!("`split` divides a Bézier curve, this is a {} move", b.kind),
            "not a Bézier curve",
        ));
    };
    let u = c.num(1)?;
    if !(0.0..=1.0).contains(&u) || u == 0.0 || u == 1.0 {
        return Err(c.error_at(
            1,
            "robo::value::range",
            "the split parameter lies strictly between 0 and 1",
            "outside (0, 1)",
        ));
    }
    // each half is a curve of its own (its control points from De Casteljau's subdivision), over the same
    // parameter range as the original: h[1](end) = b(u), h[2](0) = b(u)
    let (l, r) = curve.split(u);
    let half = |curve: Bezier| TrajValue::value(Trajectory::bezier(curve, *duration), "bezier", None, b.scalar);
    Ok(Value::list(vec![half(l), half(r)]))
}

fn bernstein_fn(c: &mut Call) -> Result<Value, Diag> {
    let i = c.int(0, 0)?;
    let n = c.int(1, 0)?;
    if n > 1000 {
        return Err(c.error_at(
            1,
            "robo::value::range",
            format!("Bernstein polynomials up to degree 1000, found {n}"),
            "too high",
        ));
    }
    if i > n {
        return Err(c.error_at(
            0,
            "robo::value::range",
            format!("B_(i,n) needs i ≤ n, found i = {i}, n = {n}"),
            "i > n",
        ));
    }
    Ok(Value::Num(traj::bezier::bernstein(i, n, c.num(2)?)))
}

fn sequence_fn(c: &mut Call) -> Result<Value, Diag> {
    let items = match c.value(0)? {
        Value::List(items) if !items.is_empty() => items.clone(),
        Value::List(_) => {
            return Err(c.error_at(0, "robo::trajectory::points", "a sequence needs at least one move", "empty"))
        }
        other => return Err(c.type_error(0, other)),
    };
    let mut parts = Vec::with_capacity(items.len());
    for it in items.iter() {
        match it {
            Value::Trajectory(t) => parts.push(t.clone()),
            other => {
                return Err(c.error_at(
                    0,
                    "robo::type::argument",
                    format!("a sequence is a list of moves, found {}", other.ty().phrase()),
                    "not a move",
                ))
            }
        }
    }
    let zone = c.num_or(1, 0.0)?;
    if !(zone >= 0.0 && zone.is_finite()) {
        return Err(c.error_at(1, "robo::trajectory::zone", "the zone radius is a length (or angle) ≥ 0", "negative"));
    }
    let robot = parts[0].robot.clone();
    let scalar = parts.iter().all(|p| p.scalar);
    let all_cartesian = parts.iter().all(|p| matches!(p.traj, Trajectory::Cartesian(_)));
    let traj = if all_cartesian && parts.len() > 1 {
        blend_cartesian(c, &parts, zone)?
    } else {
        let moves: Vec<Trajectory> = parts.iter().map(|p| p.traj.clone()).collect();
        Trajectory::Sequence(Sequence::new(moves, zone).map_err(|(k, e)| {
            match e {
                traj::SequenceError::Follow(f) => c.error_at(
                    0,
                    "robo::trajectory::follow",
                    format!("move {} cannot be followed: {}", k + 1, follow_text(&f)),
                    "here",
                ),
                traj::SequenceError::Dof => c.error_at(
                    0,
                    "robo::value::size",
                    format!(
                        "move {} has {} coordinate(s), move 1 has {}",
                        k + 1,
                        parts[k].traj.dof(),
                        parts[0].traj.dof()
                    ),
                    "moves of different sizes",
                ),
                traj::SequenceError::Gap(gap) => c
                    .error_at(
                        0,
                        "robo::trajectory::gap",
                        format!(
                            "move {} does not start where move {k} ends (they differ by {})",
                            k + 1,
                            format_number(gap)
                        ),
                        "a gap",
                    )
                    .with_help("each move starts at the end of the one before: from: m.end"),
            }
        })?)
    };
    Ok(Value::Trajectory(Rc::new(TrajValue { traj, kind: "sequence", robot, scalar, parts })))
}

fn blend_cartesian(c: &Call, parts: &[Rc<TrajValue>], zone: f64) -> Result<Trajectory, Diag> {
    let moves: Vec<&Cartesian> = parts
        .iter()
        .filter_map(|p| match &p.traj {
            Trajectory::Cartesian(m) => Some(&**m),
            _ => None,
        })
        .collect();
    let m = traj::blend_cartesian(&moves, zone).map_err(|e| match e {
        BlendError::OtherRobot { k } => c.error_at(
            0,
            "robo::trajectory::robot",
            format!("move {} is of robot `{}`, move 1 of `{}`", k + 1, moves[k].robot.name, moves[0].robot.name),
            "another robot",
        ),
        BlendError::MixedTargets => c.error_at(
            0,
            "robo::trajectory::robot",
            "moves to poses and moves to points cannot be blended together",
            "mixed targets",
        ),
        BlendError::Gap { k, gap } => c
            .error_at(
                0,
                "robo::trajectory::gap",
                format!(
                    "move {} does not start where move {k} ends (the tool is {} m apart)",
                    k + 1,
                    format_number(gap)
                ),
                "a gap",
            )
            .with_help("each move starts at the end of the one before"),
        BlendError::Follow(e) => follow_diag(c, "blended", &e),
    })?;
    Ok(Trajectory::Cartesian(Box::new(m)))
}

/// Samples q, q̇, q̈ of a move at `times` within the run's budget and size cap (columns q₁…qₙ, q̇₁…q̇ₙ,
/// q̈₁…q̈ₙ).
pub(super) fn sample(c: &Call, m: &TrajValue, times: &[f64]) -> Result<Vec<Vec<f64>>, Diag> {
    c.check_size(times.len() as f64 * 3.0 * m.traj.dof() as f64)?;
    m.traj.sample_within(times, &c.budget()).map_err(|e| match e {
        SampleError::Follow(t, f) => m.eval_err(t, f, c.span),
        SampleError::Stopped(e) => c.limit_error(e),
    })
}

/// The sample times of `sample` and `check_limits`: every dt, n points, or the given times.
fn sample_times(
    c: &Call,
    duration: f64,
    dt_arg: usize,
    n_arg: Option<usize>,
    times_arg: Option<usize>,
    default_n: usize,
) -> Result<Vec<f64>, Diag> {
    const MAX: usize = 50_000_000;
    if let Some(ta) = times_arg.filter(|&i| c.has(i)) {
        let t = c.vector(ta)?;
        if let Some(k) = t.iter().position(|x| !x.is_finite()) {
            return Err(c.error_at(
                ta,
                "robo::value::nan",
                format!("sample time {} is not a finite number", k + 1),
                "not finite",
            ));
        }
        return Ok(t.as_slice().to_vec());
    }
    let n = if c.has(dt_arg) {
        let dt = c.num(dt_arg)?;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(c.error_at(dt_arg, "robo::trajectory::dt", "the sample step must be positive", "not positive"));
        }
        let steps = (duration / dt * (1.0 - 1e-12)).ceil();
        if steps >= MAX as f64 {
            return Err(c
                .error_at(
                    dt_arg,
                    "robo::trajectory::dt",
                    format!("{} samples are too many (at most 50,000,000)", format_number(steps + 1.0)),
                    "too small",
                )
                .with_help("sample with a larger dt"));
        }
        let steps = steps.max(0.0) as usize;
        return Ok((0..=steps).map(|k| (k as f64 * dt).min(duration)).collect());
    } else if let Some(na) = n_arg.filter(|&i| c.has(i)) {
        let n = c.int(na, 2)?;
        if n > MAX {
            return Err(c.error_at(
                na,
                "robo::trajectory::dt",
                format!("{n} samples are too many (at most 50,000,000)"),
                "too many",
            ));
        }
        n
    } else {
        default_n
    };
    Ok((0..n).map(|k| duration * k as f64 / (n - 1) as f64).collect())
}

fn sample_fn(c: &mut Call) -> Result<Value, Diag> {
    match c.value(0)?.clone() {
        Value::Trajectory(m) => {
            let times = sample_times(c, m.traj.duration(), 1, Some(2), Some(3), 101)?;
            let cols = sample(c, &m, &times)?;
            let n = m.traj.dof();
            let mut names = vec!["t".to_string()];
            for prefix in ["q", "qd", "qdd"] {
                for i in 1..=n {
                    names.push(if m.scalar && n == 1 { prefix.to_string() } else { format!("{prefix}{i}") });
                }
            }
            let mut all = vec![times];
            all.extend(cols);
            Ok(Value::Table(Rc::new(Table { names, cols: all })))
        }
        Value::Sim(s) => {
            let r = &s.record;
            let duration = *r.t.last().unwrap_or(&0.0);
            let times = sample_times(c, duration, 1, Some(2), Some(3), r.t.len())?;
            let n = r.q.first().map(|q| q.len()).unwrap_or(0);
            let mut names = vec!["t".to_string()];
            let mut cols = vec![times.clone()];
            for (prefix, which) in [("q", &r.q), ("qd", &r.qd), ("qdd", &r.qdd), ("tau", &r.tau)] {
                let rows: Vec<Vec<f64>> = times.iter().map(|&t| s.at(t, which)).collect();
                for i in 0..n {
                    names.push(format!("{prefix}{}", i + 1));
                    cols.push(rows.iter().map(|r| r[i]).collect());
                }
            }
            Ok(Value::Table(Rc::new(Table { names, cols })))
        }
        other => Err(c.type_error(0, &other)),
    }
}

fn write_csv_fn(c: &mut Call) -> Result<Value, Diag> {
    let file = c.str(1)?;
    let text = match c.value(0)? {
        Value::Table(t) => t.csv(),
        Value::Matrix(m) => {
            let t = Table {
                names: (1..=m.ncols()).map(|k| format!("c{k}")).collect(),
                cols: (0..m.ncols()).map(|j| m.column(j).iter().copied().collect()).collect(),
            };
            t.csv()
        }
        other => return Err(c.type_error(0, other)),
    };
    c.write_file(1, text.as_bytes(), "robo::io::write")?;
    Ok(Value::Str(file))
}

fn check_limits_fn(c: &mut Call) -> Result<Value, Diag> {
    let robot = c.robot(0)?;
    let m = trajectory_arg(c, 1)?;
    let n = robot.robot.n();
    if m.traj.dof() != n {
        return Err(c.error_at(
            1,
            "robo::value::size",
            format!("the move has {} coordinates, `{}` {n} joints", m.traj.dof(), robot.robot.name),
            "another size",
        ));
    }
    let duration = m.traj.duration();
    let default_n = ((duration / 1e-3).ceil() as usize + 1).clamp(2, 100_001);
    let times = sample_times(c, duration, 2, None, None, default_n)?;
    let given = |c: &Call, i: usize| -> Result<Option<Vec<f64>>, Diag> {
        if c.has(i) {
            per_joint(c, i, n).map(Some)
        } else {
            Ok(None)
        }
    };
    let (vmax, amax) = (given(c, 3)?, given(c, 4)?);
    let cols = sample(c, &m, &times)?;
    let found = traj::limits::excursions(&robot.robot, &times, &cols, vmax.as_deref(), amax.as_deref());
    let report = found
        .iter()
        .map(|x| {
            let unit =
                if robot.robot.joints[x.joint].kind == robo_engine::model::JointKind::Revolute { "rad" } else { "m" };
            let (what, unit) = match x.quantity {
                Quantity::Position => ("position", unit.to_string()),
                Quantity::Velocity => ("velocity", format!("{unit}/s")),
                Quantity::Acceleration => ("acceleration", format!("{unit}/s²")),
            };
            Value::Str(Rc::from(format!(
                "joint {} {what} {} {unit} exceeds its limit by {} from t = {} s to {} s",
                x.joint + 1,
                format_number(x.worst_value),
                format_number(x.excess),
                format_number(x.from),
                format_number(x.to)
            )))
        })
        .collect();
    Ok(Value::list(report))
}

const FROM_Q: super::Param = p("from", PTy::Any, "start joint values (a vector, or a number for one joint)");
const TO_Q: super::Param = p("to", PTy::Any, "end joint values");
const VMAX: super::Param =
    opt("vmax", PTy::Any, "velocity limit: one number, or one per joint (default: the robot's vmax column)");
const AMAX: super::Param =
    opt("amax", PTy::Any, "acceleration limit: one number, or one per joint (default: the robot's amax column)");
const PROFILE: super::Param =
    opt("profile", PTy::Str, "\"trapezoid\" (default, Rampenprofil) or \"sine\" (Sinoidenprofil)");
const SYNC: super::Param = opt("sync", PTy::Str, "\"none\" (each joint ends on its own), \"time\" (default: all end together) or \"full\" (also the same ramp phases)");
const DURATION: super::Param =
    optd("duration", PTy::Num, Dim::Time, "a required duration (s); an error if the limits cannot meet it");
const V0: super::Param = opt("v0", PTy::Any, "start velocities (default 0)");
const V1: super::Param = opt("v1", PTy::Any, "end velocities (default 0)");

const CART_FROM: super::Param =
    p("from", PTy::Any, "the start: joint values, or a pose (its IK solution starts the move)");
const CART_TO: super::Param = p("to", PTy::Any, "the end: a pose, or a point [x, y, z] (keeping the orientation)");
const SPEED: super::Param = p("v", PTy::Num, "tool speed limit (m/s)");
const ACCEL: super::Param = p("a", PTy::Num, "tool acceleration limit (m/s²)");
const OMEGA: super::Param = opt("w", PTy::Num, "angular speed limit of the orientation (rad/s); default unlimited");
const DOMEGA: super::Param = opt("dw", PTy::Num, "angular acceleration limit (rad/s²); default w·a/v");
const SAMPLES: super::Param = opt(
    "samples",
    PTy::Int,
    "how many points along the move are solved and checked (default one per 5 ms, at least 50)",
);
const SEED: super::Param = opt("q0", PTy::Vector, "joint values near the wanted IK branch, when `from:` is a pose");

/// The trajectory builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "ptp",
        family: "trajectories",
        forms: &[
            &[p("robot", PTy::Robot, "the robot (its limits are the defaults)"), FROM_Q, TO_Q, VMAX, AMAX, PROFILE, SYNC, DURATION, V0, V1],
            &[FROM_Q, TO_Q, VMAX, AMAX, PROFILE, SYNC, DURATION, V0, V1],
        ],
        returns: ret(Type::Trajectory),
        summary: "A point-to-point move in joint space: per joint a ramp (trapezoid) or sine profile, the triangular form when vmax is not reached; sync \"none\" lets every joint end on its own, \"time\" makes all end together (the others cruise slower), \"full\" gives all the same acceleration and braking phases. m(t), m.velocity(t), m.acceleration(t), m.duration, m.phases (per joint: ramp, cruise, brake times).",
        example: "ptp(from: [0, 0], to: [90deg, 45deg], vmax: [1, 1], amax: [2, 2], sync: \"full\").duration",
        reference: "lecture 6, Punkt-zu-Punkt-Steuerung; Rampenprofil, Sinoidenprofil; synchrone PTP-Bahnen",
        func: ptp_fn,
    },
    Builtin {
        name: "spline",
        family: "trajectories",
        forms: &[&[
            p("points", PTy::Any, "the via points: a list of vectors (or numbers), or the rows of a matrix"),
            opt("times", PTy::Vector, "the time of each point, increasing (default 0 s, 1 s, 2 s, …)"),
            opt("ends", PTy::Str, "\"clamped\" (default: given end velocities) or \"natural\" (zero end accelerations)"),
            opt("v0", PTy::Any, "start velocity for clamped ends (default 0)"),
            opt("v1", PTy::Any, "end velocity for clamped ends (default 0)"),
        ]],
        returns: ret(Type::Trajectory),
        summary: "A piecewise cubic through the via points at the given times, C² inside; with two points the cubic of the lecture f(t) = a₀ + a₁t + a₂t² + a₃t³ with given end positions and velocities.",
        example: "spline([0, 1, 0.5], times: [0s, 1s, 3s])(2s)",
        reference: "lecture 6, kubische Splines",
        func: spline_fn,
    },
    Builtin {
        name: "lin",
        family: "trajectories",
        forms: &[&[p("robot", PTy::Robot, "the robot"), CART_FROM, CART_TO, SPEED, ACCEL, OMEGA, DOMEGA, SAMPLES, SEED]],
        returns: ret(Type::Trajectory),
        summary: "A straight tool path (LIN) with SLERP orientation and a trapezoid along the path, followed by IK sample by sample from the previous solution (the arm stays on its branch); an error names the first point that is out of reach, singular or off the branch. m(t) gives joint values, m.pose(t) the tool pose.",
        example: "use \"robots/puma560\"; let T0 = fk(puma560, puma560.qn); lin(puma560, from: puma560.qn, to: trans(0, 0.1, 0) * T0, v: 0.2, a: 1).duration",
        reference: "lecture 6, Linearinterpolation; Steuerung im Arbeitsraum",
        func: lin_fn,
    },
    Builtin {
        name: "circ",
        family: "trajectories",
        forms: &[&[
            p("robot", PTy::Robot, "the robot"),
            CART_FROM,
            p("via", PTy::Any, "a point the arc passes through (a point, or a pose whose position is used)"),
            CART_TO,
            SPEED,
            ACCEL,
            OMEGA,
            DOMEGA,
            SAMPLES,
            SEED,
        ]],
        returns: ret(Type::Trajectory),
        summary: "A circular tool path (CIRC) from the start through `via` to the end, SLERP orientation from start to end, a trapezoid along the arc, followed by IK like lin.",
        example: "use \"robots/puma560\"; let T0 = fk(puma560, puma560.qn); circ(puma560, from: puma560.qn, via: T0.p + [0, 0.05, 0.05], to: T0.p + [0, 0.1, 0], v: 0.2, a: 1).duration",
        reference: "lecture 6, Steuerung im Arbeitsraum",
        func: circ_fn,
    },
    Builtin {
        name: "bezier",
        family: "trajectories",
        forms: &[&[p("points", PTy::Any, "the control points P₀ … Pₙ (vectors or numbers)"), optd("duration", PTy::Num, Dim::Time, "time for the curve parameter to go from 0 to 1 (default 1 s)")]],
        returns: ret(Type::Trajectory),
        summary: "A Bézier curve of degree n, P(u) = Σ B_{i,n}(u) Pᵢ, evaluated by De Casteljau: b(u) a point, b.velocity(u) dP/du; it starts at P₀ and ends at Pₙ, touching the control polygon there.",
        example: "bezier([[0, 0], [1, 2], [3, 2], [4, 0]])(0.5)",
        reference: "lecture 6, Approximation mit Bernsteinpolynomen; De-Casteljau",
        func: bezier_fn,
    },
    Builtin {
        name: "split",
        family: "trajectories",
        forms: &[&[p("curve", PTy::Trajectory, "a Bézier curve"), p("u", PTy::Num, "where to split, 0 < u < 1")]],
        returns: ret(Type::List),
        summary: "Splits a Bézier curve at u into two of the same degree (De Casteljau): each a curve of its own over the full parameter range, the first tracing the original over [0, u], the second over [u, 1].",
        example: "split(bezier([[0, 0], [1, 2], [2, 0]]), 0.5)",
        reference: "lecture 6, De-Casteljau-Algorithmus",
        func: split_fn,
    },
    Builtin {
        name: "bernstein",
        family: "trajectories",
        forms: &[&[p("i", PTy::Int, "index, 0 ≤ i ≤ n"), p("n", PTy::Int, "degree"), p("u", PTy::Num, "parameter")]],
        returns: ret(Type::Num),
        summary: "The Bernstein polynomial B_{i,n}(u) = C(n, i) uⁱ (1 − u)ⁿ⁻ⁱ.",
        example: "bernstein(1, 3, 0.5)",
        reference: "lecture 6, Bernsteinpolynome",
        func: bernstein_fn,
    },
    Builtin {
        name: "sequence",
        family: "trajectories",
        forms: &[&[
            p("moves", PTy::Any, "a list of moves, each starting where the one before ends"),
            opt("zone", PTy::Num, "blend radius around each corner (Überschleifen): a tool distance (m) when all moves are lin/circ, else a joint-space distance; default 0 (stop at each corner)"),
        ]],
        returns: ret(Type::Trajectory),
        summary: "Moves one after the other. With a zone, the next move starts while the previous one is within the zone of the corner and the two are superposed: the path leaves the corner inside the zone and the velocity stays continuous. m.segments lists the moves.",
        example: "let a = ptp(from: [0, 0], to: [1, 0], vmax: 1, amax: 2); let b = ptp(from: [1, 0], to: [1, 1], vmax: 1, amax: 2); sequence([a, b], zone: 0.2).duration",
        reference: "lecture 6, Approximierte Bahnsteuerung, Überschleifen",
        func: sequence_fn,
    },
    Builtin {
        name: "sample",
        family: "trajectories",
        forms: &[&[
            p("motion", PTy::Any, "a trajectory or a simulation"),
            optd("dt", PTy::Num, Dim::Time, "the sample step (s)"),
            opt("n", PTy::Int, "or the number of samples, evenly from start to end (default 101; a simulation: its steps)"),
            opt("times", PTy::Vector, "or the sample times"),
        ]],
        returns: ret(Type::Table),
        summary: "Samples a move into a table with columns t, q1…qn, qd1…qdn, qdd1…qddn (a simulation adds tau1…taun); t.q1 is a column, t.rows the count, t.data the matrix; write_csv(t, file) writes it.",
        example: "sample(ptp(from: 0, to: 1, vmax: 1, amax: 2), dt: 0.5s)",
        reference: "",
        func: sample_fn,
    },
    Builtin {
        name: "write_csv",
        family: "trajectories",
        forms: &[&[p("table", PTy::Any, "a table (or a matrix: columns c1, c2, …)"), p("file", PTy::Str, "the CSV file to write, relative to the script's folder")]],
        returns: ret(Type::Str),
        summary: "Writes a table as CSV: a header line with the column names, then one line per row. Returns the file name.",
        example: "write_csv(sample(ptp(from: 0, to: 1, vmax: 1, amax: 2), n: 5), \"doc-example.csv\")",
        reference: "",
        func: write_csv_fn,
    },
    Builtin {
        name: "check_limits",
        family: "trajectories",
        forms: &[&[
            p("robot", PTy::Robot, "the robot"),
            p("motion", PTy::Trajectory, "a move of the robot"),
            optd("dt", PTy::Num, Dim::Time, "the check step (default 1 ms, at most 100,001 samples)"),
            opt("vmax", PTy::Any, "velocity limits (default the robot's)"),
            opt("amax", PTy::Any, "acceleration limits (default the robot's)"),
        ]],
        returns: ret(Type::List),
        summary: "Samples the move and lists, per joint, each interval where the position, velocity or acceleration exceeds its limit, with the worst value; an empty list when the move keeps within all limits.",
        example: "use \"robots/planar2\"; check_limits(planar2, ptp(planar2, from: [0, 0], to: [1, 1], vmax: 1, amax: 2), vmax: 0.5)",
        reference: "lecture 6, Randbedingungen",
        func: check_limits_fn,
    },
];
