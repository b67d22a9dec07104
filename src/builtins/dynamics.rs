//! Builtins for dynamics: inverse dynamics, mass matrix, Coriolis matrix, gravity load, forward dynamics,
//! energy.

use nalgebra::{DVector, Vector3, Vector6};

use super::{opt, p, ret, Builtin, Call, PTy};
use crate::diag::Diag;
use crate::value::RobotValue;
use crate::value::{Type, Value};
use robo_engine::dynamics::{self, DynamicsError, RneOptions};

fn with_dynamics(c: &Call) -> Result<std::rc::Rc<RobotValue>, Diag> {
    let r = c.robot(0)?;
    if !r.robot.has_dynamics() {
        return Err(c
            .error_at(0, "robo::dynamics::none", format!("`{}` has no mass properties", r.robot.name), "no dynamics")
            .with_help("add a table `dynamics { | link | mass | com | inertia | … }` to the robot (or load a URDF with inertials)"));
    }
    Ok(r)
}

fn vec_n<'c>(c: &'c Call, i: usize, r: &RobotValue, what: &str) -> Result<&'c [f64], Diag> {
    let v = c.vector_ref(i)?;
    if v.len() != r.robot.n() {
        return Err(c.error_at(
            i,
            "robo::value::size",
            format!("{what} has one value per joint ({}), this one {}", r.robot.n(), v.len()),
            "wrong length",
        ));
    }
    Ok(v.as_slice())
}

fn gravity_opt(c: &Call, i: usize) -> Result<Option<Vector3<f64>>, Diag> {
    if c.has(i) {
        Ok(Some(c.vec3(i)?))
    } else {
        Ok(None)
    }
}

fn drives_opt(c: &Call, i: usize) -> Result<bool, Diag> {
    Ok(if c.has(i) { matches!(c.value(i)?, Value::Bool(true)) } else { true })
}

fn dyn_error(c: &Call, e: DynamicsError) -> Diag {
    match e {
        DynamicsError::Size { what, expected, found } => {
            c.error("robo::value::size", format!("{what} needs {expected} values, found {found}"), "")
        }
        DynamicsError::Singular => c
            .error(
                "robo::dynamics::singular",
                "the mass matrix is singular: some joint moves no mass",
                "M(q) not invertible",
            )
            .with_help("every joint must move a body with mass or inertia (or a motor inertia Jm)"),
    }
}

fn vector(v: Vec<f64>) -> Value {
    Value::vector(DVector::from_vec(v))
}

fn rne_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = with_dynamics(c)?;
    let q = c.joints_ref(1, &r)?;
    let qd = vec_n(c, 2, &r, "qd")?;
    let qdd = vec_n(c, 3, &r, "qdd")?;
    let wrench = if c.has(5) {
        let w = c.vector(5)?;
        if w.len() != 6 {
            return Err(c.error_at(5, "robo::value::size", "a wrench is [fx, fy, fz, mx, my, mz]", "not 6 values"));
        }
        Some(Vector6::from_column_slice(w.as_slice()))
    } else {
        None
    };
    let opts = RneOptions { gravity: gravity_opt(c, 4)?, drives: drives_opt(c, 6)?, wrench };
    dynamics::rne(&r.robot, q, qd, qdd, &opts).map(vector).map_err(|e| dyn_error(c, e))
}

fn mass_matrix_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = with_dynamics(c)?;
    let q = c.joints_ref(1, &r)?;
    let m = dynamics::mass_matrix(&r.robot, q, drives_opt(c, 2)?).map_err(|e| dyn_error(c, e))?;
    Ok(Value::matrix(m))
}

fn coriolis_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = with_dynamics(c)?;
    let q = c.joints_ref(1, &r)?;
    let qd = vec_n(c, 2, &r, "qd")?;
    Ok(Value::matrix(dynamics::coriolis(&r.robot, q, qd).map_err(|e| dyn_error(c, e))?))
}

fn gravity_load_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = with_dynamics(c)?;
    let q = c.joints_ref(1, &r)?;
    dynamics::gravity_load(&r.robot, q, gravity_opt(c, 2)?).map(vector).map_err(|e| dyn_error(c, e))
}

fn fdyn_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = with_dynamics(c)?;
    let q = c.joints_ref(1, &r)?;
    let qd = vec_n(c, 2, &r, "qd")?;
    let tau = vec_n(c, 3, &r, "tau")?;
    let method = match c.choice(6, &["auto", "crba", "aba"], "auto")? {
        "crba" => dynamics::fdyn::Method::Crba,
        "aba" => dynamics::fdyn::Method::Aba,
        _ => dynamics::fdyn::Method::Auto,
    };
    dynamics::fdyn::fdyn_with(&r.robot, q, qd, tau, drives_opt(c, 5)?, gravity_opt(c, 4)?, method)
        .map(vector)
        .map_err(|e| dyn_error(c, e))
}

fn energy_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = with_dynamics(c)?;
    let q = c.joints_ref(1, &r)?;
    let qd = vec_n(c, 2, &r, "qd")?;
    let (t, u) =
        dynamics::energy(&r.robot, q, qd, drives_opt(c, 4)?, gravity_opt(c, 3)?).map_err(|e| dyn_error(c, e))?;
    Ok(vector(vec![t, u]))
}

const ROBOT: super::Param = p("robot", PTy::Robot, "a robot with a dynamics table");
const Q: super::Param = p("q", PTy::Vector, "joint positions (rad or m)");
const QD: super::Param = p("qd", PTy::Vector, "joint velocities (rad/s or m/s)");
const GRAVITY: super::Param =
    opt("gravity", PTy::Vec3, "gravity acceleration in the world frame (default the robot's, [0, 0, -9.81])");
const DRIVES: super::Param = opt("drives", PTy::Any, "true (default): include motor inertia and friction where given");

/// The dynamics builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "rne",
        family: "dynamics",
        forms: &[&[
            ROBOT,
            Q,
            QD,
            p("qdd", PTy::Vector, "joint accelerations (rad/s² or m/s²)"),
            GRAVITY,
            opt("wrench", PTy::Vector, "[fx, fy, fz, mx, my, mz] the tool exerts on its surroundings (world frame, moment about the tool point)"),
            DRIVES,
        ]],
        returns: ret(Type::Vector),
        summary: "Inverse dynamics by recursive Newton–Euler: the joint torques τ = M(q)q̈ + C(q, q̇)q̇ + g(q), plus G²Jm q̈ + G²B q̇ + |G|Tc where the drives are given, plus Jᵀ·wrench.",
        example: "use \"robots/puma560\"; rne(puma560, puma560.qn, [0, 0, 0, 0, 0, 0], [0.1, 0, 0, 0, 0, 0])",
        reference: "lecture 4, Rekursiver Newton-Euler Algorithmus; Luh, Walker, Paul 1980",
        func: rne_fn,
    },
    Builtin {
        name: "mass_matrix",
        family: "dynamics",
        forms: &[&[ROBOT, Q, DRIVES]],
        returns: ret(Type::Matrix),
        summary: "The joint-space inertia matrix M(q) (n×n, symmetric positive definite) by the composite rigid body algorithm; with the drives, G²Jm on the diagonal.",
        example: "use \"robots/puma560\"; mass_matrix(puma560, puma560.qn)",
        reference: "lecture 4; Featherstone, Rigid Body Dynamics Algorithms, §6.2",
        func: mass_matrix_fn,
    },
    Builtin {
        name: "coriolis",
        family: "dynamics",
        forms: &[&[ROBOT, Q, QD]],
        returns: ret(Type::Matrix),
        summary: "The Coriolis and centrifugal matrix C(q, q̇): C q̇ are the velocity torques, and Ṁ − 2C is skew-symmetric (the Christoffel form).",
        example: "use \"robots/puma560\"; coriolis(puma560, puma560.qn, [0.1, -0.2, 0.3, -0.4, 0.5, -0.6])",
        reference: "lecture 4, Methode nach Lagrange",
        func: coriolis_fn,
    },
    Builtin {
        name: "gravity_load",
        family: "dynamics",
        forms: &[&[ROBOT, Q, GRAVITY]],
        returns: ret(Type::Vector),
        summary: "The gravity torques g(q): what the joints must supply to hold the arm still.",
        example: "use \"robots/puma560\"; gravity_load(puma560, puma560.qn)",
        reference: "lecture 4",
        func: gravity_load_fn,
    },
    Builtin {
        name: "fdyn",
        family: "dynamics",
        forms: &[&[
            ROBOT,
            Q,
            QD,
            p("tau", PTy::Vector, "joint torques (N·m or N)"),
            GRAVITY,
            DRIVES,
            opt("method", PTy::Str, "\"crba\" (the mass matrix and an LDLᵀ solve, O(n³)), \"aba\" (the articulated-body algorithm, O(n)) or \"auto\" (default: crba below 6 joints, aba from 6, where it is faster)"),
        ]],
        returns: ret(Type::Vector),
        summary: "Forward dynamics: the joint accelerations q̈ = M(q)⁻¹(τ − C(q, q̇)q̇ − g(q) − friction), by the composite rigid body mass matrix and an LDLᵀ solve, or by the articulated-body algorithm (Featherstone) for long chains; both agree to round-off.",
        example: "use \"robots/puma560\"; fdyn(puma560, puma560.qn, [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0])",
        reference: "lecture 4, Direktes Dynamisches Problem",
        func: fdyn_fn,
    },
    Builtin {
        name: "energy",
        family: "dynamics",
        forms: &[&[ROBOT, Q, QD, GRAVITY, DRIVES]],
        returns: ret(Type::Vector),
        summary: "[kinetic, potential] energy (J): ½ q̇ᵀM(q)q̇ and −Σ mᵢ gᵀcᵢ with cᵢ the centres of mass in the world frame.",
        example: "use \"robots/puma560\"; energy(puma560, puma560.qn, [0.1, 0, 0, 0, 0, 0])",
        reference: "lecture 4, Methode nach Lagrange",
        func: energy_fn,
    },
];
