//! Builtin functions: their signatures and doc entries, and the conversion between values and engine types.
//!
//! Every builtin is one [`Builtin`] entry in a family file (`math.rs`, `linalg.rs`, `spatial.rs`). The checker
//! reads the forms to check arity, keywords, static types and units before anything runs; the REPL's `:help`
//! and the function list in `docs/language.md` are generated from the same entries.

pub mod args;
mod collision;
pub mod control;
mod dynamics;
mod exercise;
mod kinematics;
mod linalg;
mod maps;
mod math;
pub(crate) mod planning;
mod plot;
mod spatial;
pub(crate) mod symbolic;
mod tf;
pub mod trajectory;
mod urdf;

use std::collections::HashMap;
use std::sync::OnceLock;

pub use args::{match_form, ArgError, Call};

/// Whether a form of a builtin is its symbolic one (`fk(robot)` without q): it returns an expression.
pub fn symbolic_form(b: &Builtin, form: usize) -> bool {
    matches!(b.name, "fk" | "jacobian" | "dh_matrix") && !b.forms[form].iter().any(|p| p.name == "q")
}
pub use urdf::resolve_package;

use crate::diag::Diag;
use crate::syntax::units::Dim;
use crate::value::{BuiltinId, Type, Value};

/// What a parameter accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PTy {
    /// Any value.
    Any,
    /// A number.
    Num,
    /// A whole number.
    Int,
    /// A string.
    Str,
    /// A vector of any length.
    Vector,
    /// A vector of three numbers.
    Vec3,
    /// A matrix (or a vector, as a column).
    Matrix,
    /// A rotation, a 3×3 rotation matrix or a unit quaternion.
    Rotation,
    /// A pose, a 4×4 homogeneous matrix or a unit dual quaternion.
    Pose,
    /// A quaternion.
    Quat,
    /// A number, vector or matrix (elementwise functions).
    Numeric,
    /// A robot.
    Robot,
    /// A controller.
    Controller,
    /// A trajectory.
    Trajectory,
    /// A world of obstacles.
    World,
    /// A planned path.
    Path,
    /// A 2-D map.
    Map,
    /// A probabilistic roadmap.
    Roadmap,
}

impl PTy {
    /// Words for messages.
    pub fn phrase(self) -> &'static str {
        match self {
            PTy::Any => "any value",
            PTy::Num => "a number",
            PTy::Int => "a whole number",
            PTy::Str => "a string",
            PTy::Vector => "a vector",
            PTy::Vec3 => "a vector of 3 numbers",
            PTy::Matrix => "a matrix",
            PTy::Rotation => "a rotation (or a 3×3 rotation matrix, or a unit quaternion)",
            PTy::Pose => "a pose (or a 4×4 homogeneous matrix)",
            PTy::Quat => "a quaternion",
            PTy::Numeric => "a number, vector or matrix",
            PTy::Robot => "a robot",
            PTy::Controller => "a controller (pid, pd_gravity, computed_torque, cascade)",
            PTy::Trajectory => "a trajectory (ptp, spline, lin, circ, bezier, sequence)",
            PTy::World => "a world (`world NAME { box … }`)",
            PTy::Path => "a path (what `plan` returns)",
            PTy::Map => "a map (`map NAME { size [w, h]; … }`)",
            PTy::Roadmap => "a roadmap (what `roadmap` returns)",
        }
    }

    /// Whether a value of static type `t` may be passed (sizes are checked when the call runs).
    pub fn accepts(self, t: Type) -> bool {
        match self {
            PTy::Any => true,
            PTy::Num | PTy::Int => t == Type::Num,
            PTy::Str => t == Type::Str,
            PTy::Vector | PTy::Vec3 => t == Type::Vector,
            PTy::Matrix => matches!(t, Type::Matrix | Type::Vector | Type::Rotation | Type::Pose),
            PTy::Rotation => matches!(t, Type::Rotation | Type::Matrix | Type::Quat),
            PTy::Pose => matches!(t, Type::Pose | Type::Matrix | Type::DualQuat),
            PTy::Quat => t == Type::Quat,
            PTy::Numeric => matches!(t, Type::Num | Type::Vector | Type::Matrix | Type::Sym),
            PTy::Robot => t == Type::Robot,
            PTy::Controller => t == Type::Controller,
            PTy::Trajectory => t == Type::Trajectory,
            PTy::World => t == Type::World,
            PTy::Path => t == Type::Path,
            PTy::Map => t == Type::Map,
            PTy::Roadmap => t == Type::Roadmap,
        }
    }
}

/// One parameter of a form.
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// Its name (also its keyword).
    pub name: &'static str,
    /// What it accepts.
    pub ty: PTy,
    /// The unit kind expected, for the checker's unit check.
    pub dim: Option<Dim>,
    /// May be left out.
    pub optional: bool,
    /// Takes all remaining positional arguments.
    pub variadic: bool,
    /// Takes every keyword argument no other parameter names (`subs(e, q1: 30deg, l1: 1)`).
    pub keywords: bool,
    /// One line for the doc entry.
    pub doc: &'static str,
}

/// A required parameter.
pub const fn p(name: &'static str, ty: PTy, doc: &'static str) -> Param {
    Param { name, ty, dim: None, optional: false, variadic: false, keywords: false, doc }
}

/// A required parameter with a unit kind.
pub const fn pd(name: &'static str, ty: PTy, dim: Dim, doc: &'static str) -> Param {
    Param { name, ty, dim: Some(dim), optional: false, variadic: false, keywords: false, doc }
}

/// An optional parameter.
pub const fn opt(name: &'static str, ty: PTy, doc: &'static str) -> Param {
    Param { name, ty, dim: None, optional: true, variadic: false, keywords: false, doc }
}

/// An optional parameter with a unit kind.
pub const fn optd(name: &'static str, ty: PTy, dim: Dim, doc: &'static str) -> Param {
    Param { name, ty, dim: Some(dim), optional: true, variadic: false, keywords: false, doc }
}

/// A variadic parameter (one or more).
pub const fn var(name: &'static str, ty: PTy, doc: &'static str) -> Param {
    Param { name, ty, dim: None, optional: false, variadic: true, keywords: false, doc }
}

/// Any keyword arguments, each `name: value` (one or more).
pub const fn keywords(name: &'static str, ty: PTy, doc: &'static str) -> Param {
    Param { name, ty, dim: None, optional: false, variadic: false, keywords: true, doc }
}

/// The static result of a builtin.
#[derive(Clone, Copy, Debug)]
pub struct Returns {
    /// Its type, when always the same.
    pub ty: Option<Type>,
    /// It holds angles: the evaluator tags the result (printed in degrees under `set angles deg`).
    pub angle: bool,
    /// It is an angle when an argument is (`abs`, `min`, `linspace`): the result keeps the arguments' tag.
    pub keeps_angle: bool,
}

/// Returns a fixed type.
pub const fn ret(ty: Type) -> Returns {
    Returns { ty: Some(ty), angle: false, keeps_angle: false }
}

/// Returns angles of a fixed type.
pub const fn ret_angle(ty: Type) -> Returns {
    Returns { ty: Some(ty), angle: true, keeps_angle: false }
}

/// Returns a value of the arguments' unit: an angle when they are angles.
pub const fn ret_like_args(ty: Option<Type>) -> Returns {
    Returns { ty, angle: false, keeps_angle: true }
}

/// The result type depends on the arguments.
pub const RET_ANY: Returns = Returns { ty: None, angle: false, keeps_angle: false };

/// The implementation of a builtin.
pub type BuiltinFn = fn(&mut Call) -> Result<Value, Diag>;

/// A builtin function with its doc entry.
#[derive(Debug)]
pub struct Builtin {
    /// Its name.
    pub name: &'static str,
    /// The family, for the docs (`spatial`, `linear algebra`, `math`).
    pub family: &'static str,
    /// The accepted argument lists, tried in order.
    pub forms: &'static [&'static [Param]],
    /// What it returns.
    pub returns: Returns,
    /// What it computes, one or two sentences.
    pub summary: &'static str,
    /// An example that runs (checked by the tests).
    pub example: &'static str,
    /// Where the method comes from.
    pub reference: &'static str,
    /// The implementation.
    pub func: BuiltinFn,
}

impl Builtin {
    /// `name(a, b)` for each form, for help and errors.
    pub fn signatures(&self) -> Vec<String> {
        self.forms
            .iter()
            .map(|form| {
                let params: Vec<String> = form
                    .iter()
                    .map(|p| {
                        let mut s = p.name.to_string();
                        if p.keywords {
                            s = format!("{s}: …");
                        }
                        if p.variadic {
                            s.push('…');
                        }
                        if p.optional {
                            s = format!("{s}:?");
                        }
                        s
                    })
                    .collect();
                format!("{}({})", self.name, params.join(", "))
            })
            .collect()
    }

    /// Every parameter of every form, each name once, in order of first appearance.
    pub fn params(&self) -> Vec<&'static Param> {
        let mut seen: Vec<&'static Param> = Vec::new();
        for form in self.forms {
            for p in *form {
                if !seen.iter().any(|s| s.name == p.name) {
                    seen.push(p);
                }
            }
        }
        seen
    }

    /// The doc entry as plain text (for `:help` and docs/language.md).
    pub fn help_text(&self) -> String {
        let mut out = String::new();
        for sig in self.signatures() {
            out.push_str(&sig);
            out.push('\n');
        }
        out.push_str("  ");
        out.push_str(self.summary);
        out.push('\n');
        for p in self.params() {
            let unit = p.dim.map(|d| format!(" ({d})")).unwrap_or_default();
            let optional = if p.optional { ", optional" } else { "" };
            out.push_str(&format!("  {}: {}{}{} — {}\n", p.name, p.ty.phrase(), unit, optional, p.doc));
        }
        out.push_str(&format!("  example: {}\n", self.example));
        if !self.reference.is_empty() {
            out.push_str(&format!("  reference: {}\n", self.reference));
        }
        out
    }
}

/// All builtins, in doc order.
pub fn all() -> &'static [&'static Builtin] {
    static ALL: OnceLock<Vec<&'static Builtin>> = OnceLock::new();
    ALL.get_or_init(|| {
        let mut v: Vec<&'static Builtin> = Vec::new();
        v.extend(spatial::BUILTINS.iter());
        v.extend(kinematics::BUILTINS.iter());
        v.extend(urdf::BUILTINS.iter());
        v.extend(dynamics::BUILTINS.iter());
        v.extend(symbolic::BUILTINS.iter());
        v.extend(tf::BUILTINS.iter());
        v.extend(control::BUILTINS.iter());
        v.extend(trajectory::BUILTINS.iter());
        v.extend(collision::BUILTINS.iter());
        v.extend(planning::BUILTINS.iter());
        v.extend(maps::BUILTINS.iter());
        v.extend(plot::BUILTINS.iter());
        v.extend(exercise::BUILTINS.iter());
        v.extend(linalg::BUILTINS.iter());
        v.extend(math::BUILTINS.iter());
        v
    })
}

/// Looks a builtin up by name.
pub fn lookup(name: &str) -> Option<&'static Builtin> {
    static MAP: OnceLock<HashMap<&'static str, &'static Builtin>> = OnceLock::new();
    MAP.get_or_init(|| all().iter().map(|b| (b.name, *b)).collect()).get(name).copied()
}

pub use crate::value::{constant, CONSTANTS};

/// A builtin's fast entry: its common positional form, on the argument values (angle tags still on them),
/// borrowed where they are bound when every argument is a name. It returns exactly what the builtin's
/// function returns for the same plain arguments, or `None` where it does not decide (another type, a size
/// to check, a value outside the domain, a warning to give); the call then takes the general path, which
/// gives every diagnostic. The evaluator tries it for up to three positional arguments (`Interp::call_fast`):
/// no [`Call`] is built.
pub type FastFn = fn(&[&Value]) -> Option<Value>;

/// The fast entry of the builtin at `index` in [`all`], if it has one.
#[inline]
pub fn fast(index: usize) -> Option<FastFn> {
    static FAST: OnceLock<Vec<Option<FastFn>>> = OnceLock::new();
    let table = FAST.get_or_init(|| {
        let entries: HashMap<&str, FastFn> = math::FAST.iter().chain(kinematics::FAST).copied().collect();
        all().iter().map(|b| entries.get(b.name).copied()).collect()
    });
    table.get(index).copied().flatten()
}

/// An argument of a fast entry as a number (an angle too).
fn fast_num(v: &Value) -> Option<f64> {
    match v {
        Value::Num(x) | Value::Angle(x) => Some(*x),
        _ => None,
    }
}

/// An argument of a fast entry as a robot with numeric cells and a joint vector of its length.
fn fast_robot_q<'a>(r: &'a Value, q: &'a Value) -> Option<(&'a crate::value::RobotValue, &'a [f64])> {
    match (r, q) {
        (Value::Robot(r), Value::Vector(q) | Value::Angles(q)) if r.symbolic.is_none() && q.len() == r.robot.n() => {
            Some((r, q.as_slice()))
        }
        _ => None,
    }
}

/// The builtin a value refers to.
pub fn get(id: BuiltinId) -> &'static Builtin {
    all()[id.index as usize]
}

/// The identity of a builtin, for `Value::Builtin`.
pub fn id(b: &'static Builtin) -> BuiltinId {
    static INDEX: OnceLock<HashMap<&'static str, u16>> = OnceLock::new();
    let index = INDEX.get_or_init(|| all().iter().enumerate().map(|(i, b)| (b.name, i as u16)).collect())[b.name];
    BuiltinId { index, name: b.name }
}

/// The function reference of docs/language.md, generated from the doc entries (a test keeps it current).
pub fn markdown_reference() -> String {
    let mut out = String::new();
    let mut family = "";
    for b in all() {
        if b.family != family {
            family = b.family;
            out.push_str(&format!("\n### {}\n\n", capitalize(family)));
        }
        let sigs: Vec<String> = b.signatures().iter().map(|s| format!("`{s}`")).collect();
        out.push_str(&format!("**{}** — {}\n\n", sigs.join(" · "), b.summary));
        for p in b.params() {
            let unit = p.dim.map(|d| format!(", {d}")).unwrap_or_default();
            let optional = if p.optional { ", optional" } else { "" };
            out.push_str(&format!("- `{}`: {}{}{} — {}\n", p.name, p.ty.phrase(), unit, optional, p.doc));
        }
        out.push_str(&format!("- example: `{}`\n", b.example));
        if !b.reference.is_empty() {
            out.push_str(&format!("- reference: {}\n", b.reference));
        }
        out.push('\n');
    }
    out
}

fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
