//! Builtins for kinematics: forward kinematics, frames, DH link transforms, Jacobians, manipulability,
//! singularities, ellipsoids, velocity and force mappings, inverse kinematics.

use std::rc::Rc;

use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use super::{opt, p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::value::RobotValue;
use crate::value::{format_number, Type, Value};
use robo_engine::kinematics::ik_analytic::{self, Analytic, Goal};
use robo_engine::kinematics::jacobian::JacobianFrame;
use robo_engine::kinematics::{fk, ik, jacobian, manipulability as manip};
use robo_engine::model::dh;

fn pose_value(p: robo_engine::model::chain::Iso) -> Value {
    Value::Pose(Rc::new(p))
}

fn fk_fn(c: &mut Call) -> Result<Value, Diag> {
    if c.form == 1 {
        return super::symbolic::fk_symbolic(c, 1);
    }
    let r = c.robot_ref(0)?;
    let q = c.joints_ref(1, r)?;
    if let Some(k) = frame_arg(c, 2, r.robot.n())? {
        return Ok(pose_value(fk::frame(&r.robot, q, k).map_err(|e| c.error(e_code(), format!("{e:?}"), ""))?));
    }
    Ok(pose_value(fk::fk_unchecked(&r.robot, q)))
}

fn fk_fast(args: &[&Value]) -> Option<Value> {
    let [r, q] = args else { return None };
    let (r, q) = super::fast_robot_q(r, q)?;
    Some(pose_value(fk::fk_unchecked(&r.robot, q)))
}

fn jacobian_fast(args: &[&Value]) -> Option<Value> {
    let [r, q] = args else { return None };
    let (r, q) = super::fast_robot_q(r, q)?;
    let j = jacobian::jacobian(&r.robot, q, JacobianFrame::World).ok()?;
    Some(Value::matrix(DMatrix::from_column_slice(6, r.robot.n(), j.as_slice())))
}

/// The fast entries of the kinematics builtins (see [`super::FastFn`]).
pub static FAST: &[(&str, super::FastFn)] = &[("fk", fk_fast), ("jacobian", jacobian_fast)];

/// The `frame:` argument at `i`, a frame number 0..=n (0 is the base), if given.
pub(super) fn frame_arg(c: &Call, i: usize, n: usize) -> Result<Option<usize>, Diag> {
    if !c.has(i) {
        return Ok(None);
    }
    let k = c.int(i, 0)?;
    if k > n {
        return Err(c.error_at(
            i,
            "robo::value::index",
            format!("frames are numbered 0..{n} (0 is the base)"),
            "no such frame",
        ));
    }
    Ok(Some(k))
}

fn e_code() -> &'static str {
    "robo::kinematics"
}

fn frames_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let frames = fk::frames(&r.robot, &q).map_err(|e| c.error(e_code(), format!("{e:?}"), ""))?;
    Ok(Value::list(frames.into_iter().map(pose_value).collect()))
}

/// Argument 1 as a row 1..n of the DH table of robot `r`, or the error (no table, no such row).
pub(super) fn dh_row(c: &Call, r: &RobotValue) -> Result<usize, Diag> {
    let Some(table) = &r.dh else {
        return Err(c
            .error_at(0, "robo::dh::none", format!("`{}` was not built from a DH table", r.robot.name), "no DH table")
            .with_help("fk(robot, frame: k) gives the frames of any robot, symbolically without q"));
    };
    let i = c.int(1, 1)?;
    if i > table.rows.len() {
        return Err(c.error_at(
            1,
            "robo::value::index",
            format!("the DH table has rows 1..{}", table.rows.len()),
            "no such row",
        ));
    }
    Ok(i)
}

fn dh_row_and_q(c: &Call) -> Result<(Rc<RobotValue>, usize, f64), Diag> {
    let r = c.robot(0)?;
    let i = dh_row(c, &r)?;
    let table = r.dh.as_ref().expect("checked in dh_row");
    let joints: Vec<usize> =
        table.rows.iter().enumerate().filter(|(_, row)| row.joint.is_some()).map(|(k, _)| k).collect();
    let row = &table.rows[i - 1];
    let q = match (c.value(2)?, row.joint) {
        (Value::Num(x), _) => *x,
        (Value::Vector(v), Some(_)) => {
            let k = joints.iter().position(|k| *k == i - 1).unwrap_or(0);
            if v.len() != joints.len() {
                return Err(c.error_at(
                    2,
                    "robo::value::size",
                    format!("give the joint value of row {i}, or all {} joint values", joints.len()),
                    "wrong length",
                ));
            }
            v[k]
        }
        (Value::Vector(_), None) => 0.0,
        (other, _) => return Err(c.type_error(2, other)),
    };
    Ok((r.clone(), i - 1, q))
}

fn dh_matrix(c: &mut Call) -> Result<Value, Diag> {
    if c.form == 1 {
        return super::symbolic::dh_matrix_symbolic(c);
    }
    let (r, i, q) = dh_row_and_q(c)?;
    let table = r.dh.as_ref().expect("checked in dh_row_and_q");
    Ok(pose_value(dh::link_transform(table.convention, &table.rows[i], q)))
}

fn dh_inverse(c: &mut Call) -> Result<Value, Diag> {
    let (r, i, q) = dh_row_and_q(c)?;
    let table = r.dh.as_ref().expect("checked in dh_row_and_q");
    Ok(pose_value(dh::link_transform_inverse(table.convention, &table.rows[i], q)))
}

fn jac_frame(c: &Call, i: usize) -> Result<JacobianFrame, Diag> {
    Ok(match c.choice(i, &["base", "world", "tool"], "base")? {
        "tool" => JacobianFrame::Tool,
        _ => JacobianFrame::World,
    })
}

fn jacobian_fn(c: &mut Call) -> Result<Value, Diag> {
    if c.form == 1 {
        return super::symbolic::jacobian_symbolic(c);
    }
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let frame = jac_frame(c, 2)?;
    let j = jacobian::jacobian(&r.robot, &q, frame).map_err(|e| c.error(e_code(), format!("{e:?}"), ""))?;
    Ok(Value::matrix(DMatrix::from_column_slice(6, r.robot.n(), j.as_slice())))
}

/// The Jacobian rows a measure uses: `axes` given, else the robot's task rows (planar arms: x, y (, φ)).
fn task_jacobian(c: &Call, r: &RobotValue, q: &[f64], axes_param: usize) -> Result<DMatrix<f64>, Diag> {
    let j =
        jacobian::jacobian(&r.robot, q, JacobianFrame::World).map_err(|e| c.error(e_code(), format!("{e:?}"), ""))?;
    let j = DMatrix::from_column_slice(6, r.robot.n(), j.as_slice());
    let rows: Vec<usize> = match c.choice(axes_param, &["task", "all", "trans", "rot"], "task")? {
        "all" => (0..6).collect(),
        "trans" => vec![0, 1, 2],
        "rot" => vec![3, 4, 5],
        _ => manip::task_rows(&r.robot),
    };
    Ok(j.select_rows(rows.iter()))
}

fn manipulability_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let measure = match c.choice(2, &["yoshikawa", "min_sv", "inv_cond", "det"], "yoshikawa")? {
        "min_sv" => manip::Measure::MinSv,
        "inv_cond" => manip::Measure::InvCond,
        "det" => manip::Measure::Det,
        _ => manip::Measure::Yoshikawa,
    };
    let j = task_jacobian(c, &r, &q, 3)?;
    match manip::manipulability(&j, measure) {
        Some(x) => Ok(Value::Num(x)),
        None => Err(c
            .error_at(
                2,
                "robo::kinematics::not_square",
                format!("\"det\" needs a square Jacobian; these rows give {}×{}", j.nrows(), j.ncols()),
                "not square",
            )
            .with_help("use \"yoshikawa\" (√det(J Jᵀ)), or choose axes: that give as many rows as joints")),
    }
}

/// Singular values below this fraction of the largest count as lost.
const SINGULAR_TOLERANCE: f64 = 1e-9;

fn singular_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let j = task_jacobian(c, &r, &q, 2)?;
    let (rank, _) = manip::singularity(&j, SINGULAR_TOLERANCE);
    Ok(Value::Bool(rank < j.nrows().min(j.ncols())))
}

fn singularity_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let j = task_jacobian(c, &r, &q, 2)?;
    let (rank, lost) = manip::singularity(&j, SINGULAR_TOLERANCE);
    let directions = if lost.is_empty() {
        Value::matrix(DMatrix::zeros(j.nrows(), 0))
    } else {
        Value::matrix(DMatrix::from_columns(&lost))
    };
    Ok(Value::list(vec![Value::Num(rank as f64), directions]))
}

fn ellipsoid_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let force = c.choice(2, &["velocity", "force"], "velocity")? == "force";
    let j = task_jacobian(c, &r, &q, 3)?;
    let (radii, axes) = manip::ellipsoid(&j, force);
    // singular by the same relative tolerance as `singularity` (numerically σ_min is 1e-17, not 0)
    let (rank, _) = manip::singularity(&j, SINGULAR_TOLERANCE);
    if force && (rank < j.nrows() || radii.iter().any(|x| !x.is_finite())) {
        return Err(c
            .error(
                "robo::kinematics::singular",
                "at a singularity the force ellipsoid is unbounded in the lost directions",
                "singular configuration",
            )
            .with_help("singularity(robot, q) names the lost directions"));
    }
    Ok(Value::list(vec![Value::vector(radii), Value::matrix(axes)]))
}

fn twist_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let qd = c.vector(2)?;
    if qd.len() != r.robot.n() {
        return Err(c.error_at(
            2,
            "robo::value::size",
            format!("one joint velocity per joint ({})", r.robot.n()),
            "wrong length",
        ));
    }
    let j = jacobian::jacobian(&r.robot, &q, jac_frame(c, 3)?).map_err(|e| c.error(e_code(), format!("{e:?}"), ""))?;
    let v: Vector6<f64> = &j * DVector::from_column_slice(qd.as_slice());
    Ok(Value::vector(DVector::from_column_slice(v.as_slice())))
}

fn joint_torques_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let q = c.joints(1, &r)?;
    let w = c.vector(2)?;
    if w.len() != 6 {
        return Err(c.error_at(2, "robo::value::size", "a wrench is [fx, fy, fz, mx, my, mz]", "not 6 values"));
    }
    let j = jacobian::jacobian(&r.robot, &q, jac_frame(c, 3)?).map_err(|e| c.error(e_code(), format!("{e:?}"), ""))?;
    let tau = j.transpose() * Vector6::from_column_slice(w.as_slice());
    Ok(Value::vector(DVector::from_column_slice(tau.as_slice())))
}

fn target(c: &Call, i: usize) -> Result<ik::Target, Diag> {
    Ok(match c.value(i)? {
        Value::Vector(v) if v.len() == 3 => ik::Target::Position(Vector3::new(v[0], v[1], v[2])),
        Value::Vector(v) => {
            return Err(c.error_at(
                i,
                "robo::value::size",
                format!("a position target has 3 values, this one {}", v.len()),
                "not [x, y, z]",
            ))
        }
        _ => ik::Target::Pose(c.pose(i)?),
    })
}

fn ik_fn(c: &mut Call) -> Result<Value, Diag> {
    let (r, sol) = ik_solve(c)?;
    Ok(r.joints(DVector::from_vec(sol.q)))
}

/// `ik` with its statistics: a one-row table of the joint values, the iterations and starts used and the
/// residual, so methods can be compared (the lecture's gradient method against pinv and dls).
fn ik_report_fn(c: &mut Call) -> Result<Value, Diag> {
    let (r, sol) = ik_solve(c)?;
    let mut names: Vec<String> = r.robot.joints.iter().map(|j| j.name.clone()).collect();
    let mut cols: Vec<Vec<f64>> = sol.q.iter().map(|x| vec![*x]).collect();
    for (name, x) in [
        ("iterations", sol.iterations as f64),
        ("starts", sol.attempts as f64),
        ("position_error", sol.position_error),
        ("rotation_error", sol.rotation_error),
    ] {
        names.push(name.to_string());
        cols.push(vec![x]);
    }
    Ok(Value::Table(Rc::new(crate::value::Table { names, cols })))
}

/// The solve behind `ik` and `ik_report`: options from the arguments, errors that say why it failed.
fn ik_solve(c: &mut Call) -> Result<(Rc<RobotValue>, ik::Solution), Diag> {
    let r = c.robot(0)?;
    let goal = target(c, 1)?;
    let method = match c.choice(2, &["gradient", "pinv", "dls"], "dls")? {
        "gradient" => ik::Method::Gradient,
        "pinv" => ik::Method::Pinv,
        _ => ik::Method::Dls,
    };
    let mut opts = ik::Options { method, ..ik::Options::default() };
    if c.has(3) {
        opts.q0 = Some(c.joints(3, &r)?);
    }
    if c.has(4) {
        let l = c.num(4)?;
        if l <= 0.0 {
            return Err(c.error_at(4, "robo::value::range", "the damping λ is a number > 0", "not > 0"));
        }
        opts.lambda = Some(l);
    }
    if c.has(5) {
        let t = c.num(5)?;
        if t <= 0.0 {
            return Err(c.error_at(
                5,
                "robo::value::range",
                "the tolerance is a number > 0 (metres and radians)",
                "not > 0",
            ));
        }
        opts.tol_position = t;
        opts.tol_rotation = t;
    }
    if c.has(6) {
        opts.max_iter = c.int(6, 1)?;
    }
    if c.has(7) {
        opts.seed = c.int(7, 0)? as u64;
    }
    if c.has(8) {
        opts.limits = matches!(c.value(8)?, Value::Bool(true));
    }
    if method == ik::Method::Gradient {
        opts.max_iter = opts.max_iter.max(if c.has(6) { 0 } else { 2000 });
    }
    opts.budget = c.budget();
    match ik::solve(&r.robot, &goal, &opts) {
        Ok(sol) => Ok((r, sol)),
        Err(ik::Failure::Stopped(e)) => Err(c.limit_error(e)),
        Err(ik::Failure::OutOfReach { beyond }) => Err(c
            .error_at(
                1,
                "robo::ik::unreachable",
                format!(
                    "the target is out of reach: at least {} m farther than the arm can extend",
                    format_number(beyond)
                ),
                "too far",
            )
            .with_help(format!(
                "no point of `{}` gets farther than {} m from its first joint (the sum of its link lengths; the \
                 true reach may be less)",
                r.robot.name,
                format_number(ik::reach(&r.robot))
            ))),
        Err(ik::Failure::NotConverged {
            position_error,
            rotation_error,
            singular,
            at_limits,
            iterations,
            attempts,
        }) => {
            // never suggest the method that was just used
            let other = if method == ik::Method::Dls { "method: \"pinv\"" } else { "method: \"dls\"" };
            let why = if at_limits {
                "the joint limits stop it (try limits: false to see an unconstrained solution)".to_string()
            } else if singular {
                format!("it ends at a singular configuration (try another q0:, or {other})")
            } else {
                format!("try another q0:, more max_iter:, or {other}")
            };
            let starts = if attempts == 1 { "1 start".to_string() } else { format!("{attempts} starts") };
            Err(c
                .error_at(
                    1,
                    "robo::ik::no_solution",
                    format!(
                        "no joint values reach this target: stopped after {iterations} iterations ({starts} of at \
                         most {}), the best is {} m and {} rad away",
                        opts.max_iter,
                        format_number(position_error),
                        format_number(rotation_error)
                    ),
                    "not reached",
                )
                .with_help(why))
        }
        Err(ik::Failure::BadStart { expected }) => {
            Err(c.error_at(3, "robo::value::size", format!("q0 needs {expected} values"), "wrong length"))
        }
    }
}

fn ik_all_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    let goal = target(c, 1)?;
    let agoal = match goal {
        ik::Target::Pose(p) => Goal::Pose(p),
        ik::Target::Position(p) => Goal::Position(p),
    };
    let robot = &r.robot;
    let to_list = |c: &mut Call, mut sols: Vec<Vec<f64>>| {
        // solutions within the joint limits first; say how many are not
        sols.sort_by_key(|q| !robot.within_limits(q));
        let outside = sols.iter().filter(|q| !robot.within_limits(q)).count();
        if outside > 0 {
            c.warn(
                "robo::ik::limits",
                format!("{outside} of the {} solutions are outside the joint limits", sols.len()),
                "they are listed last; the arm cannot take those branches",
            );
        }
        Value::list(sols.into_iter().map(|q| r.joints(DVector::from_vec(q))).collect())
    };
    if let Some(result) = ik_analytic::solve_all(&r.robot, &agoal) {
        return Ok(match result {
            Analytic::Solutions(sols) => {
                match sols.len() {
                    0 => {
                        c.warn(
                            "robo::ik::unreachable",
                            "no solution: the target is outside the workspace",
                            "ik_all returns an empty list",
                        );
                    }
                    1 => c.warn(
                        "robo::ik::boundary",
                        "one solution: the target is on the workspace boundary (the arm is stretched or folded)",
                        "here the two elbow branches meet; the Jacobian is singular",
                    ),
                    _ => {}
                }
                to_list(c, sols)
            }
            Analytic::TooClose { distance, inner } => {
                c.warn(
                    "robo::ik::unreachable",
                    format!(
                        "no solution: the target is {} m from the first joint's axis, closer than the arm folds \
                         (|l₁ − l₂| = {} m)",
                        format_number(distance),
                        format_number(inner)
                    ),
                    "ik_all returns an empty list",
                );
                to_list(c, Vec::new())
            }
            Analytic::Infinite { free, solutions } => {
                c.warn(
                    "robo::ik::infinite",
                    format!(
                        "infinitely many solutions: joint {} may take any value (the target is on its axis)",
                        free + 1
                    ),
                    format!("the list holds the solutions with q{} = 0", free + 1),
                );
                to_list(c, solutions)
            }
        });
    }
    // numeric multi-start with de-duplication
    let mut found: Vec<Vec<f64>> = Vec::new();
    let opts = ik::Options { restarts: 0, ..ik::Options::default() };
    let mut ws = ik::Workspace::new(r.robot.n());
    for start in 0..200u64 {
        let o = ik::Options { seed: start, q0: Some(random_start(&r.robot, start)), ..opts.clone() };
        if let Ok(sol) = ik::solve_with(&r.robot, &goal, &o, &mut ws) {
            if !found.iter().any(|f| f.iter().zip(&sol.q).all(|(a, b)| angle_close(*a, *b))) {
                found.push(sol.q);
            }
        }
    }
    if found.is_empty() {
        c.warn(
            "robo::ik::unreachable",
            "no solution found from 200 starts",
            "the target may be outside the workspace or excluded by the joint limits",
        );
    }
    Ok(to_list(c, found))
}

fn angle_close(a: f64, b: f64) -> bool {
    robo_engine::spatial::euler::wrap(a - b).abs() < 1e-6
}

fn random_start(robot: &robo_engine::model::Robot, seed: u64) -> Vec<f64> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    robot
        .joints
        .iter()
        .map(|j| match j.limits {
            Some((lo, hi)) if lo.is_finite() && hi.is_finite() => rng.random_range(lo..=hi),
            _ => rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        })
        .collect()
}

const ROBOT: super::Param = p("robot", PTy::Robot, "the robot");
const Q: super::Param = p("q", PTy::Vector, "joint values, one per joint (rad or m)");

/// The arguments of `ik` and `ik_report`.
const IK_FORM: &[super::Param] = &[
    ROBOT,
    p("target", PTy::Any, "a pose, or a position [x, y, z] (position only)"),
    opt("method", PTy::Str, "\"dls\" (default; Levenberg–Marquardt), \"pinv\" (Newton with J⁺), \"gradient\" (Jᵀe)"),
    opt("q0", PTy::Vector, "the start (default: 0, or the middle of the limits)"),
    opt("lambda", PTy::Num, "fixed damping λ of \"dls\" (default adaptive)"),
    opt("tol", PTy::Num, "tolerance of the pose error, in metres and radians (default 1e-10)"),
    opt("max_iter", PTy::Int, "iterations per start (default 100; 2000 for gradient)"),
    opt("seed", PTy::Int, "seed of the random restarts (default 0)"),
    opt("limits", PTy::Any, "true (default): stay within the joint limits"),
];

/// The kinematics builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "fk",
        family: "kinematics",
        forms: &[
            &[ROBOT, Q, opt("frame", PTy::Int, "a frame number 0..n: ⁰Tₖ instead of the tool pose")],
            &[ROBOT, opt("frame", PTy::Int, "a frame number 0..n: ⁰Tₖ instead of the tool pose")],
        ],
        returns: ret(Type::Pose),
        summary: "Forward kinematics: the tool pose base·A₁(q₁)⋯Aₙ(qₙ)·tool in the world frame; with frame: k the pose ⁰Tₖ of link frame k (0 is the base). Without q: the symbolic matrix in the joint variables (c₁₂, s₁₂ as on the slide).",
        example: "use \"robots/planar2\"; fk(planar2, [30deg, 45deg])",
        reference: "lecture 2, Direkte Kinematik",
        func: fk_fn,
    },
    Builtin {
        name: "frames",
        family: "kinematics",
        forms: &[&[ROBOT, Q]],
        returns: ret(Type::List),
        summary: "Every link frame ⁰T₀ … ⁰Tₙ in the world frame, as a list of n + 1 poses (the tool not included).",
        example: "use \"robots/planar2\"; frames(planar2, [30deg, 45deg])",
        reference: "lecture 2, Direkte Kinematik",
        func: frames_fn,
    },
    Builtin {
        name: "dh_matrix",
        family: "kinematics",
        forms: &[
            &[ROBOT, p("i", PTy::Int, "the row of the DH table, 1..n"), p("q", PTy::Any, "the joint value of row i, or the whole joint vector")],
            &[ROBOT, p("i", PTy::Int, "the row of the DH table, 1..n")],
        ],
        returns: ret(Type::Pose),
        summary: "The link transform Aᵢ = ⁱ⁻¹Tᵢ of row i: Rz(θ)·Tz(d)·Tx(a)·Rx(α) (standard) or Tx(a)·Rx(α)·Rz(θ)·Tz(d) (modified). Without q: the symbolic matrix.",
        example: "use \"robots/planar2\"; dh_matrix(planar2, 2, [30deg, 45deg])",
        reference: "lecture 2, Denavit-Hartenberg",
        func: dh_matrix,
    },
    Builtin {
        name: "dh_inverse",
        family: "kinematics",
        forms: &[&[ROBOT, p("i", PTy::Int, "the row of the DH table, 1..n"), p("q", PTy::Any, "the joint value of row i, or the whole joint vector")]],
        returns: ret(Type::Pose),
        summary: "The inverse of Aᵢ in closed form, Rx(−α)·Tx(−a)·Tz(−d)·Rz(−θ) (standard); the same as inv(dh_matrix(…)).",
        example: "use \"robots/planar2\"; dh_inverse(planar2, 2, 45deg)",
        reference: "lecture 2, Denavit-Hartenberg",
        func: dh_inverse,
    },
    Builtin {
        name: "jacobian",
        family: "kinematics",
        forms: &[&[ROBOT, Q, opt("frame", PTy::Str, "\"base\" (default, the world frame) or \"tool\"")], &[ROBOT]],
        returns: ret(Type::Matrix),
        summary: "The 6×n geometric Jacobian, rows [v; ω] (linear first): column i is [zᵢ × (pₑ − oᵢ); zᵢ] for a revolute joint and [zᵢ; 0] for a prismatic one. Without q: the symbolic Jacobian in the world frame.",
        example: "use \"robots/planar2\"; jacobian(planar2, [30deg, 45deg])",
        reference: "lecture 2, Berechnung der Jacobi-Matrix",
        func: jacobian_fn,
    },
    Builtin {
        name: "manipulability",
        family: "kinematics",
        forms: &[&[
            ROBOT,
            Q,
            opt("measure", PTy::Str, "\"yoshikawa\" √det(J Jᵀ) (default), \"min_sv\", \"inv_cond\" σmin/σmax, \"det\" |det J|"),
            opt("axes", PTy::Str, "\"task\" (default: x, y (, φ) for planar arms, all six rows otherwise), \"all\", \"trans\", \"rot\""),
        ]],
        returns: ret(Type::Num),
        summary: "A manipulability measure from the singular values of the Jacobian's rows: 0 at a singularity. For the planar two-link arm, yoshikawa is l₁l₂|sin q₂|.",
        example: "use \"robots/planar2\"; manipulability(planar2, [30deg, 45deg])",
        reference: "lecture 2, Kinematische Singularitäten; Yoshikawa 1985",
        func: manipulability_fn,
    },
    Builtin {
        name: "singular",
        family: "kinematics",
        forms: &[&[ROBOT, Q, opt("axes", PTy::Str, "which rows count, as for manipulability")]],
        returns: ret(Type::Bool),
        summary: "Whether q is a singular configuration: the Jacobian's task rows lose rank (a singular value below 1e-9 of the largest).",
        example: "use \"robots/planar2\"; singular(planar2, [0deg, 0deg])",
        reference: "lecture 2, Kinematische Singularitäten",
        func: singular_fn,
    },
    Builtin {
        name: "singularity",
        family: "kinematics",
        forms: &[&[ROBOT, Q, opt("axes", PTy::Str, "which rows count, as for manipulability")]],
        returns: ret(Type::List),
        summary: "The rank of the task Jacobian and the task-space directions lost (unit columns, left singular vectors of the vanishing singular values), as the list [rank, directions].",
        example: "use \"robots/planar2\"; singularity(planar2, [0deg, 0deg])",
        reference: "lecture 2, Kinematische Singularitäten",
        func: singularity_fn,
    },
    Builtin {
        name: "ellipsoid",
        family: "kinematics",
        forms: &[&[
            ROBOT,
            Q,
            opt("kind", PTy::Str, "\"velocity\" (default): radii σᵢ; \"force\": radii 1/σᵢ"),
            opt("axes", PTy::Str, "which rows count, as for manipulability"),
        ]],
        returns: ret(Type::List),
        summary: "The manipulability ellipsoid at q as the list [radii, axes]: the image of ‖q̇‖ = 1 (velocity) or of ‖τ‖ = 1 (force), principal axes as unit columns, largest radius first.",
        example: "use \"robots/planar2\"; ellipsoid(planar2, [30deg, 45deg], kind: \"force\")",
        reference: "lecture 2, Geschwindigkeitsraum und Kraftraum",
        func: ellipsoid_fn,
    },
    Builtin {
        name: "twist",
        family: "kinematics",
        forms: &[&[ROBOT, Q, p("qd", PTy::Vector, "joint velocities (rad/s or m/s)"), opt("frame", PTy::Str, "\"base\" (default) or \"tool\"")]],
        returns: ret(Type::Vector),
        summary: "The velocity mapping ẋ = J(q)·q̇: the tool's [v; ω].",
        example: "use \"robots/planar2\"; twist(planar2, [30deg, 45deg], [1, 0])",
        reference: "lecture 2, Geschwindigkeitsraum und Kraftraum",
        func: twist_fn,
    },
    Builtin {
        name: "joint_torques",
        family: "kinematics",
        forms: &[&[ROBOT, Q, p("wrench", PTy::Vector, "[fx, fy, fz, mx, my, mz] at the tool (N, N·m)"), opt("frame", PTy::Str, "the wrench's frame: \"base\" (default) or \"tool\"")]],
        returns: ret(Type::Vector),
        summary: "The force mapping τ = J(q)ᵀ·F: the joint torques that hold a wrench at the tool in static equilibrium.",
        example: "use \"robots/planar2\"; joint_torques(planar2, [30deg, 45deg], [0, -10, 0, 0, 0, 0])",
        reference: "lecture 2, Geschwindigkeitsraum und Kraftraum",
        func: joint_torques_fn,
    },
    Builtin {
        name: "ik",
        family: "kinematics",
        forms: &[IK_FORM],
        returns: ret(Type::Vector),
        summary: "Numerical inverse kinematics: joint values whose tool pose (or position) is the target within tol, within the joint limits, restarting from seeded random starts when a start fails. An error says why none was found.",
        example: "use \"robots/planar2\"; ik(planar2, [1.2, 0.5, 0])",
        reference: "lecture 3, Gradientenabstieg, Pseudoinverse, Damped Least Squares",
        func: ik_fn,
    },
    Builtin {
        name: "ik_report",
        family: "kinematics",
        forms: &[IK_FORM],
        returns: ret(Type::Table),
        summary: "ik with its statistics: a one-row table of the joint values, the iterations and starts it used and the position and rotation error left, to compare the methods (gradient, pinv, dls) on the same target.",
        example: "use \"robots/planar2\"; ik_report(planar2, [1.2, 0.5, 0], method: \"gradient\").iterations",
        reference: "lecture 3, Gradientenabstieg, Pseudoinverse, Damped Least Squares",
        func: ik_report_fn,
    },
    Builtin {
        name: "ik_all",
        family: "kinematics",
        forms: &[&[ROBOT, p("target", PTy::Any, "a pose, or a position [x, y, z] for a planar two-link arm")]],
        returns: ret(Type::List),
        summary: "Every distinct IK solution: closed form for planar 2R and 3R arms and for six-joint arms with a spherical wrist (Puma 560: 8 branches), numeric multi-start with de-duplication otherwise. Warns at the workspace boundary (one solution), outside it (none) and on a joint axis (infinitely many).",
        example: "use \"robots/planar2\"; ik_all(planar2, [1.2, 0.5, 0])",
        reference: "lecture 3, Unterschiedliche Fälle der inversen Kinematik; Paden–Kahan subproblems",
        func: ik_all_fn,
    },
];
