//! Builtins for control and simulation: `pid`, `pd_gravity`, `computed_torque`, `cascade` make controllers;
//! `simulate` integrates the dynamics under a torque or a controller and returns a simulation value.

use std::rc::Rc;

use nalgebra::DVector;

use super::{opt, p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::value::{format_number, ControllerSpec, SimValue, Type, Value};
use robo_engine::control::controllers::{Controller, Law, Reference};
use robo_engine::control::simulate::{self as sim, Method, SimError, Torque};
use robo_engine::model::Robot;

fn spec(
    c: &mut Call,
    kind: &'static str,
    names: &[&'static str],
    target: usize,
    limit: usize,
    sample: usize,
) -> Result<Value, Diag> {
    let mut g = Vec::new();
    for (i, n) in names.iter().enumerate() {
        if c.has(i) {
            let v = c.value(i)?.clone();
            if !matches!(v, Value::Num(_) | Value::Vector(_)) {
                return Err(c.type_error(i, &v));
            }
            g.push((*n, v));
        } else {
            g.push((*n, Value::Num(0.0)));
        }
    }
    let t = c.value(target)?.clone();
    if !matches!(t, Value::Vector(_) | Value::Func(_)) {
        return Err(c
            .error_at(
                target,
                "robo::control::target",
                format!("a target is a joint vector or a function of t, found {}", t.ty().phrase()),
                "not a target",
            )
            .with_help("target: [90deg, 45deg], or target: fn_of_t with `fn fn_of_t(t) = …`"));
    }
    let limit = if c.has(limit) { Some(c.value(limit)?.clone()) } else { None };
    let sample = if c.has(sample) {
        let s = c.num(sample)?;
        if s <= 0.0 {
            return Err(c.error_at(sample, "robo::value::range", "the sample period is a time > 0", "not > 0"));
        }
        Some(s)
    } else {
        None
    };
    let gravity = names.contains(&"kv") && c.has(6) && matches!(c.value(6)?, Value::Bool(true));
    Ok(Value::Controller(Rc::new(ControllerSpec { kind, gains: g, target: t, limit, sample, gravity })))
}

fn pid(c: &mut Call) -> Result<Value, Diag> {
    spec(c, "pid", &["kp", "ki", "kd"], 3, 4, 5)
}
fn pd_gravity(c: &mut Call) -> Result<Value, Diag> {
    spec(c, "pd_gravity", &["kp", "kd"], 2, 3, 4)
}
fn computed_torque(c: &mut Call) -> Result<Value, Diag> {
    spec(c, "computed_torque", &["kp", "kd"], 2, 3, 4)
}
fn cascade(c: &mut Call) -> Result<Value, Diag> {
    spec(c, "cascade", &["kp", "kv", "ki"], 3, 4, 5)
}

fn gain_of(spec: &ControllerSpec, name: &str, n: usize) -> Result<Vec<f64>, String> {
    match spec.gains.iter().find(|(k, _)| *k == name).map(|(_, v)| v) {
        Some(Value::Num(x)) => Ok(vec![*x; n]),
        Some(Value::Vector(v)) if v.len() == n => Ok(v.iter().copied().collect()),
        Some(Value::Vector(v)) => Err(format!("`{name}` has {} gains, the robot has {n} joints", v.len())),
        _ => Ok(vec![0.0; n]),
    }
}

fn simulate_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot(0)?;
    if !r.robot.has_dynamics() {
        return Err(c
            .error_at(
                0,
                "robo::dynamics::none",
                format!("`{}` has no mass properties to simulate", r.robot.name),
                "no dynamics",
            )
            .with_help("add a table `dynamics { | link | mass | com | inertia | … }` to the robot"));
    }
    let n = r.robot.n();
    let q0 = c.joints(1, &r)?;
    let duration = c.num(2)?;
    let dt = c.num(3)?;
    if duration.is_nan() || dt.is_nan() || duration <= 0.0 || dt <= 0.0 || dt > duration {
        return Err(c.error("robo::value::range", "`for:` and `dt:` are times > 0 with dt ≤ for", "bad times"));
    }
    if duration / dt > 1e7 {
        return Err(c.error_at(
            3,
            "robo::value::range",
            format!("{} steps are too many (the limit is 10 million)", format_number((duration / dt).round())),
            "too small",
        ));
    }
    let qd0 = if c.has(4) { c.joints(4, &r)? } else { vec![0.0; n] };
    let method = match c.choice(7, &["rk4", "euler"], "rk4")? {
        "euler" => Method::SemiImplicitEuler,
        _ => Method::Rk4,
    };
    let drives = if c.has(8) { matches!(c.value(8)?, Value::Bool(true)) } else { true };
    let span = c.span;
    c.check_size((duration / dt + 1.0) * 4.0 * n as f64)?;
    let opts = sim::Options { duration, dt, method, drives, budget: c.budget() };
    let robot = r.robot.clone();
    let mut torque = torque_source(c, &robot)?;
    let record = sim::simulate(&robot, &q0, &qd0, &mut torque, &opts).map_err(|(t, e)| match e {
        SimError::Failed(e) => Diag::error(
            "robo::simulate::failed",
            format!("the simulation stopped at t = {} s: {e}", format_number(t)),
            span,
            "here",
        ),
        SimError::Stopped(e) => crate::caps::limit_diag(e, span),
    })?;
    let (what, setpoint) = match (c.has(6), c.has(5)) {
        (true, _) => match c.value(6)? {
            Value::Controller(spec) => {
                let setpoint = match &spec.target {
                    Value::Vector(v) => Some(v.as_slice().to_vec()),
                    _ => None,
                };
                (format!("{} under {}", r.robot.name, spec.describe()), setpoint)
            }
            _ => (r.robot.name.clone(), None),
        },
        (false, true) => (format!("{} under a given torque", r.robot.name), None),
        (false, false) => (format!("{}, free (no torque)", r.robot.name), None),
    };
    Ok(Value::Sim(Rc::new(SimValue { record, what, setpoint, structure: r.structure() })))
}

/// The torque source of `simulate`: a controller (`controller:`), a torque (`tau:`: a vector, a number, or a
/// function of (t, q, qd) called back in the script), or none.
fn torque_source<'a>(c: &mut Call<'a>, robot: &Robot) -> Result<Torque<'a>, Diag> {
    let n = robot.n();
    let span = c.span;
    Ok(if c.has(6) {
        let Value::Controller(spec) = c.value(6)?.clone() else { return Err(c.type_error(6, c.value(6)?)) };
        let law = (|| -> Result<Law, String> {
            let g = |name| gain_of(&spec, name, n);
            Ok(match spec.kind {
                "pid" => Law::Pid { kp: g("kp")?, ki: g("ki")?, kd: g("kd")? },
                "pd_gravity" => Law::PdGravity { kp: g("kp")?, kd: g("kd")? },
                "computed_torque" => Law::ComputedTorque { kp: g("kp")?, kd: g("kd")? },
                _ => Law::Cascade { kpos: g("kp")?, kv: g("kv")?, ki: g("ki")?, gravity: spec.gravity },
            })
        })()
        .map_err(|e| c.error_at(6, "robo::control::gains", e, "gains"))?;
        let limit = match &spec.limit {
            None => None,
            Some(Value::Num(x)) => Some(vec![*x; n]),
            Some(Value::Vector(v)) if v.len() == n => Some(v.iter().copied().collect()),
            Some(_) => {
                return Err(c.error_at(
                    6,
                    "robo::control::limit",
                    format!("a torque limit is a number or one per joint ({n})"),
                    "bad limit",
                ))
            }
        };
        let reference = match &spec.target {
            Value::Vector(v) if v.len() == n => Reference::Fixed(v.iter().copied().collect()),
            Value::Vector(v) => {
                return Err(c.error_at(
                    6,
                    "robo::control::target",
                    format!("the target has {} values, the robot has {n} joints", v.len()),
                    "wrong length",
                ))
            }
            Value::Func(_) => {
                let f = spec.target.clone();
                let apply = c.apply.take();
                let Some(apply) = apply else {
                    return Err(c.error(e_code(), "cannot call back into the script here", ""));
                };
                Reference::from_positions(move |t: f64| -> Result<Vec<f64>, String> {
                    match apply(&f, vec![Value::Num(t)], span) {
                        Ok(Value::Vector(v)) if v.len() == n => Ok(v.iter().copied().collect()),
                        Ok(other) => {
                            Err(format!("the target function returned {}, not a vector of {n}", other.ty().phrase()))
                        }
                        Err(d) => Err(d.message),
                    }
                })
            }
            other => return Err(c.type_error(6, other)),
        };
        Controller::new(law, reference, limit, spec.sample, n).into_torque(robot.clone())
    } else if c.has(5) {
        match c.value(5)?.clone() {
            Value::Vector(v) if v.len() == n => Torque::Constant(v.iter().copied().collect()),
            Value::Num(x) => Torque::Constant(vec![x; n]),
            Value::Func(_) => {
                let f = c.value(5)?.clone();
                let Some(apply) = c.apply.take() else {
                    return Err(c.error(e_code(), "cannot call back into the script here", ""));
                };
                Torque::Sampled {
                    period: None,
                    source: Box::new(move |t, q, qd| {
                        let args = vec![
                            Value::Num(t),
                            Value::vector(DVector::from_column_slice(q)),
                            Value::vector(DVector::from_column_slice(qd)),
                        ];
                        match apply(&f, args, span) {
                            Ok(Value::Vector(v)) if v.len() == n => Ok(v.iter().copied().collect()),
                            Ok(other) => Err(format!(
                                "the torque function returned {}, not a vector of {n}",
                                other.ty().phrase()
                            )),
                            Err(d) => Err(d.message),
                        }
                    }),
                }
            }
            other => {
                return Err(c.error_at(
                    5,
                    "robo::control::torque",
                    format!(
                        "a torque is a vector of {n}, a number, or a function of (t, q, qd), found {}",
                        other.ty().phrase()
                    ),
                    "not a torque",
                ))
            }
        }
    } else {
        Torque::Constant(vec![0.0; n])
    })
}

fn e_code() -> &'static str {
    "robo::control"
}

const TARGET: super::Param = p("target", PTy::Any, "the joint target: a vector, or a function of t giving one");
const LIMIT: super::Param = opt("limit", PTy::Any, "torque limit |τ| ≤ limit, a number or one per joint");
const SAMPLE: super::Param =
    opt("sample", PTy::Num, "the controller's sample period (s); default: every integration step");

/// The control builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "pid",
        family: "control",
        forms: &[&[opt("kp", PTy::Any, "proportional gain(s)"), opt("ki", PTy::Any, "integral gain(s)"), opt("kd", PTy::Any, "derivative gain(s)"), TARGET, LIMIT, SAMPLE]],
        returns: ret(Type::Controller),
        summary: "A PID controller per joint, τ = Kp e + Ki ∫e dt + Kd ė with e = q_target − q; the integrator holds while the torque saturates at `limit` (anti-windup). Gains are numbers or one per joint.",
        example: "pid(kp: 100, ki: 1, kd: 20, target: [90deg, 45deg])",
        reference: "lecture 5, PID-Regler",
        func: pid,
    },
    Builtin {
        name: "pd_gravity",
        family: "control",
        forms: &[&[opt("kp", PTy::Any, "proportional gain(s)"), opt("kd", PTy::Any, "derivative gain(s)"), TARGET, LIMIT, SAMPLE]],
        returns: ret(Type::Controller),
        summary: "PD control with gravity compensation, τ = Kp e + Kd ė + g(q): no steady-state error under gravity.",
        example: "pd_gravity(kp: 100, kd: 20, target: [90deg, 45deg])",
        reference: "lecture 5",
        func: pd_gravity,
    },
    Builtin {
        name: "computed_torque",
        family: "control",
        forms: &[&[opt("kp", PTy::Any, "proportional gain(s)"), opt("kd", PTy::Any, "derivative gain(s)"), TARGET, LIMIT, SAMPLE]],
        returns: ret(Type::Controller),
        summary: "Computed-torque control, τ = M(q)(q̈_d + Kd ė + Kp e) + C(q, q̇)q̇ + g(q): the error obeys ë + Kd ė + Kp e = 0 when the model is exact.",
        example: "computed_torque(kp: 100, kd: 20, target: [90deg, 45deg])",
        reference: "lecture 5; inverse dynamics control",
        func: computed_torque,
    },
    Builtin {
        name: "cascade",
        family: "control",
        forms: &[&[
            opt("kp", PTy::Any, "position-loop gain(s) (1/s)"),
            opt("kv", PTy::Any, "velocity-loop proportional gain(s)"),
            opt("ki", PTy::Any, "velocity-loop integral gain(s)"),
            TARGET,
            LIMIT,
            SAMPLE,
            opt("gravity", PTy::Any, "true: add the gravity load g(q)"),
        ]],
        returns: ret(Type::Controller),
        summary: "A cascade as the lecture draws it: a position P loop gives the velocity set-point q̇_set = q̇_d + Kp e, a velocity PI loop the torque τ = Kv (q̇_set − q̇) + Ki ∫(q̇_set − q̇) dt.",
        example: "cascade(kp: 10, kv: 50, ki: 5, target: [90deg, 45deg])",
        reference: "lecture 5, Kaskadenregelung",
        func: cascade,
    },
    Builtin {
        name: "simulate",
        family: "control",
        forms: &[&[
            p("robot", PTy::Robot, "a robot with a dynamics table"),
            p("from", PTy::Vector, "the start configuration q₀"),
            p("for", PTy::Num, "the duration (s)"),
            p("dt", PTy::Num, "the integration step (s)"),
            opt("qd0", PTy::Vector, "the start velocities (default 0)"),
            opt("torque", PTy::Any, "a constant torque (vector or number), or a function (t, q, qd) giving one"),
            opt("control", PTy::Controller, "a controller (pid, pd_gravity, computed_torque, cascade)"),
            opt("method", PTy::Str, "\"rk4\" (default) or \"euler\" (semi-implicit)"),
            opt("drives", PTy::Any, "true (default): motor inertia and friction where given"),
        ]],
        returns: ret(Type::Sim),
        summary: "Integrates the forward dynamics from q₀ under a torque or a controller (sampled at its own period, zero-order hold): a simulation with fields t, q, qd, qdd, tau (one row per step), duration and final; s(t) interpolates q; plot(s, \"file.svg\") draws q, q̇ and τ over time.",
        example: "use \"robots/puma560\"; simulate(puma560, from: puma560.qn, for: 0.1s, dt: 1ms)",
        reference: "lecture 5; Runge–Kutta",
        func: simulate_fn,
    },
];
