//! The trajectory value: a move as the script sees it (the engine's `Trajectory`, what made it, its robot), its
//! fields and its evaluation at a time.

use std::rc::Rc;

use nalgebra::{DMatrix, DVector};

use super::{format_number, RobotValue, Value};
use crate::diag::{Diag, Span};
use robo_engine::kinematics::fk;
use robo_engine::trajectory::{FollowFailure, Trajectory};

/// A trajectory as the script sees it.
#[derive(Debug)]
pub struct TrajValue {
    /// The motion.
    pub traj: Trajectory,
    /// What made it: "ptp", "spline", "bezier", "lin", "circ", "sequence".
    pub kind: &'static str,
    /// The robot it moves, if any.
    pub robot: Option<Rc<RobotValue>>,
    /// Values are numbers, not vectors (a move of one coordinate given as numbers).
    pub scalar: bool,
    /// The moves of a sequence.
    pub parts: Vec<Rc<TrajValue>>,
}

/// What a method field of a trajectory gives when called with a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// q̇(t)
    Velocity,
    /// q̈(t)
    Acceleration,
    /// The tool pose at t.
    Pose,
}

impl Which {
    /// Its field name.
    pub fn name(self) -> &'static str {
        match self {
            Which::Velocity => "velocity",
            Which::Acceleration => "acceleration",
            Which::Pose => "pose",
        }
    }
}

/// The fields of a trajectory, for errors and the checker.
pub const TRAJ_FIELDS: &[&str] = &[
    "duration",
    "segments",
    "start",
    "end",
    "kind",
    "n",
    "velocity",
    "acceleration",
    "pose",
    "phases",
    "points",
    "times",
];

/// The fields of a step or impulse response: the trajectory fields that apply, then the characteristics.
pub const RESPONSE_FIELDS: &[&str] = &[
    "duration",
    "kind",
    "velocity",
    "acceleration",
    "final",
    "peak",
    "peak_time",
    "overshoot",
    "rise_time",
    "settling_time",
];

/// The characteristics of a step response (`response_field`): the fields after the first four.
pub const RESPONSE_CHARACTERISTICS: &[&str] = RESPONSE_FIELDS.split_at(4).1;

/// `= 0.0012`, or `< 1e-12` where the ratio is round-off (its digits would change with the last bit of q).
fn singular_ratio(ratio: f64) -> String {
    if ratio < 1e-12 {
        "< 1e-12".to_string()
    } else {
        format!("= {}", format_number(ratio))
    }
}

/// Why a Cartesian move cannot be followed at a point, in words.
pub fn follow_text(f: &FollowFailure) -> String {
    match f {
        FollowFailure::OutOfReach { beyond } => {
            format!("the point is at least {} m beyond the arm's reach", format_number(*beyond))
        }
        FollowFailure::Singular { ratio } => {
            format!("the arm is singular there (σ_min/σ_max {})", singular_ratio(*ratio))
        }
        FollowFailure::NoSolution { position_error, rotation_error, at_limits } => format!(
            "no IK solution near the previous sample (best residual {} m, {} rad{})",
            format_number(*position_error),
            format_number(*rotation_error),
            if *at_limits { ", joint limits binding" } else { "" }
        ),
        FollowFailure::Jump { joint, step } => {
            format!("joint {} jumps by {} between two samples (a change of IK branch)", joint + 1, format_number(*step))
        }
        FollowFailure::Boundary { ratio } => format!(
            "the arm reaches the boundary of its workspace there (nearly stretched or folded, σ_min/σ_max {})",
            singular_ratio(*ratio)
        ),
        FollowFailure::StartMismatch { position_error, rotation_error } => format!(
            "the start configuration puts the tool {} m and {} rad away from the start of the path",
            format_number(*position_error),
            format_number(*rotation_error)
        ),
    }
}

impl TrajValue {
    /// A single move (not a sequence) as a value.
    pub fn value(traj: Trajectory, kind: &'static str, robot: Option<Rc<RobotValue>>, scalar: bool) -> Value {
        Value::Trajectory(Rc::new(TrajValue { traj, kind, robot, scalar, parts: Vec::new() }))
    }

    /// The step or impulse response this is, if it is one.
    pub fn response(&self) -> Option<&robo_engine::control::tf::Response> {
        match &self.traj {
            Trajectory::Response(r) => Some(r),
            _ => None,
        }
    }

    /// One line for printing.
    pub fn describe(&self) -> String {
        let t = &self.traj;
        let who = self.robot.as_ref().map(|r| format!(" of {}", r.robot.name)).unwrap_or_default();
        let joints = match (self.kind, self.scalar) {
            (_, true) => String::new(),
            ("spline" | "bezier", false) => format!(", {} coordinates", t.dof()),
            _ => format!(", {} joints", t.dof()),
        };
        let detail = match t {
            Trajectory::Ptp(p) => format!(" ({} profile, sync {})", p.shape.name(), p.sync.name()),
            Trajectory::Spline(s) => {
                format!(" ({} cubic through {} points)", if s.natural { "natural" } else { "clamped" }, s.points.len())
            }
            Trajectory::Bezier { curve, .. } => format!(" (degree {})", curve.degree()),
            Trajectory::Cartesian(c) => format!(" ({} checked samples)", c.grid_t.len()),
            Trajectory::Sequence(s) => format!(" ({} moves)", s.parts.len()),
            Trajectory::Response(_) => " (exact at every t; sampled and drawn over that time)".to_string(),
        };
        let kind = if self.kind == "sequence" && matches!(t, Trajectory::Cartesian(_)) {
            "blended sequence"
        } else {
            self.kind
        };
        format!("{kind}{who}{joints}, {} s{detail}", format_number(t.duration()))
    }

    fn value_of(&self, v: Vec<f64>) -> Value {
        if self.scalar && v.len() == 1 {
            Value::Num(v[0])
        } else {
            Value::vector(DVector::from_vec(v))
        }
    }

    /// Joint positions: angles for a move of an all-revolute robot.
    fn position_of(&self, v: Vec<f64>) -> Value {
        match &self.robot {
            Some(r) if !self.scalar => r.joints(DVector::from_vec(v)),
            _ => self.value_of(v),
        }
    }

    /// The error for a move that cannot be evaluated at t.
    pub(crate) fn eval_err(&self, t: f64, e: FollowFailure, span: Span) -> Diag {
        Diag::error(
            "robo::trajectory::follow",
            format!("the {} move cannot be followed at t = {} s: {}", self.kind, format_number(t), follow_text(&e)),
            span,
            "here",
        )
    }

    /// q(t), q̇(t), q̈(t) or the tool pose at t.
    pub fn at(&self, t: f64, which: Option<Which>, span: Span) -> Result<Value, Diag> {
        if !t.is_finite() {
            return Err(Diag::error("robo::value::nan", "the time is not a finite number", span, "not finite"));
        }
        let n = self.traj.dof();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        if which == Some(Which::Pose) {
            if let Trajectory::Cartesian(c) = &self.traj {
                return Ok(Value::Pose(Rc::new(c.path.eval(t.clamp(0.0, c.duration())).pose)));
            }
        }
        self.traj.eval(t, &mut q, &mut qd, &mut qdd).map_err(|e| self.eval_err(t, e, span))?;
        Ok(match which {
            None => self.position_of(q),
            Some(Which::Velocity) => self.value_of(qd),
            Some(Which::Acceleration) => self.value_of(qdd),
            Some(Which::Pose) => match &self.robot {
                Some(r) => Value::Pose(Rc::new(fk::fk_unchecked(&r.robot, &q))),
                None => {
                    return Err(Diag::error(
                        "robo::trajectory::pose",
                        format!("a {} move without a robot has no tool pose", self.kind),
                        span,
                        "no robot",
                    )
                    .with_help("pose(t) needs a move of a robot: ptp(robot, …), lin, circ"))
                }
            },
        })
    }

    /// A field as a value.
    pub fn field(self: &Rc<Self>, name: &str) -> Option<Value> {
        let t = &self.traj;
        Some(match name {
            "duration" => Value::Num(t.duration()),
            "n" => Value::Num(t.dof() as f64),
            "kind" => Value::Str(Rc::from(self.kind)),
            "start" => self.position_of(t.start().ok()?),
            "end" => self.position_of(t.end().ok()?),
            "velocity" => Value::Method(self.clone(), Which::Velocity),
            "acceleration" => Value::Method(self.clone(), Which::Acceleration),
            "pose" => Value::Method(self.clone(), Which::Pose),
            "segments" => {
                if self.parts.is_empty() {
                    Value::list(vec![Value::Trajectory(self.clone())])
                } else {
                    Value::list(self.parts.iter().map(|p| Value::Trajectory(p.clone())).collect())
                }
            }
            "phases" => match t {
                Trajectory::Ptp(p) => Value::matrix(DMatrix::from_fn(p.dof(), 3, |i, k| {
                    let pr = &p.profiles[i];
                    [pr.t1, pr.t2, pr.t3][k]
                })),
                _ => return None,
            },
            "points" => match t {
                Trajectory::Bezier { curve, .. } => points_value(&curve.points, self.scalar),
                Trajectory::Spline(s) => points_value(&s.points, self.scalar),
                _ => return None,
            },
            "times" => match t {
                Trajectory::Spline(s) => {
                    let t0 = s.times[0];
                    Value::vector(DVector::from_iterator(s.times.len(), s.times.iter().map(|x| x - t0)))
                }
                Trajectory::Sequence(s) => Value::vector(DVector::from_vec(s.starts.clone())),
                _ => return None,
            },
            _ => return None,
        })
    }
}

/// The characteristics of a step response: final value, peak and its time, overshoot (% of the final value),
/// 10–90 % rise time, 2 % settling time; the error says why one does not exist (an unstable response has no
/// final value; one that does not settle within its duration has no settling time).
pub fn response_field(r: &robo_engine::control::tf::Response, name: &str) -> Result<Value, String> {
    use robo_engine::control::tf::ResponseKind;
    if r.kind != ResponseKind::Step {
        return Err(format!("`.{name}` is a characteristic of a step response, not of an impulse response"));
    }
    let f = r.final_value().ok_or("this response does not settle (a pole is not stable): it has no final value");
    Ok(match name {
        "final" => Value::Num(f?),
        "peak" => Value::Num(r.peak().1),
        "peak_time" => Value::Num(r.peak().0),
        "overshoot" => match f? {
            0.0 => return Err("the final value is 0, so there is no overshoot relative to it".into()),
            f => Value::Num((100.0 * (r.peak().1 - f) / f.abs()).max(0.0)),
        },
        "rise_time" => {
            let f = f?;
            match (r.first_reaching(0.1 * f), r.first_reaching(0.9 * f)) {
                (Some(a), Some(b)) if f != 0.0 => Value::Num(b - a),
                _ => return Err("the response does not reach 90 % of its final value within its duration".into()),
            }
        }
        _ => {
            f?;
            Value::Num(r.settling_time(0.02).ok_or(
                "the response is not within 2 % of its final value by the end of its duration: give a longer `for:`",
            )?)
        }
    })
}

fn points_value(points: &[Vec<f64>], scalar: bool) -> Value {
    Value::list(
        points
            .iter()
            .map(|p| if scalar { Value::Num(p[0]) } else { Value::vector(DVector::from_vec(p.clone())) })
            .collect(),
    )
}
