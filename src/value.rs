//! Runtime values of the language: numbers, vectors, matrices, rotations, poses, quaternions, …

mod control;
mod expect;
mod json;
mod map;
mod path;
mod print;
mod robot;
mod sym;
mod table;
mod tf;
mod trajectory;
mod world;

use std::rc::Rc;

use nalgebra::{DMatrix, DVector, DualQuaternion, IsometryMatrix3, Quaternion, Rotation3};

pub use control::{ControllerSpec, SimValue, SIM_FIELDS};
pub use expect::Expectation;
pub use json::to_json;
pub use map::{pair, point, MapPathValue, MapValue, MAP_FIELDS, MAP_PATH_FIELDS};
pub use path::{problem, CSpaceValue, PathValue, RoadmapValue, CSPACE_FIELDS, PATH_FIELDS, ROADMAP_FIELDS};
pub use print::{format_number, Printer};
pub use robot::{DhTable, RobotValue, SymCells, ROBOT_FIELDS};
pub use sym::{lagrange_field, lagrange_text, matrix_text, SymValue, LAGRANGE_FIELDS};
pub use table::Table;
pub use tf::{complex_of, complex_text, complex_value, tf_error_text, tf_inline, tf_of, tf_text, tf_value};
pub use trajectory::{
    follow_text, response_field, TrajValue, Which, RESPONSE_CHARACTERISTICS, RESPONSE_FIELDS, TRAJ_FIELDS,
};
pub use world::{WorldValue, WORLD_FIELDS};

use crate::syntax::FnDef;

/// A value. Cloning is cheap: everything larger than a number is shared.
#[derive(Clone, Debug)]
#[repr(C, u64)] // whole-word parts: see `eval::Stop`
pub enum Value {
    /// A real number (SI units).
    Num(f64),
    /// A number that is an angle (radians): from an angle literal, a builtin that returns angles, or
    /// arithmetic on angles. Prints in degrees under `set angles deg`; otherwise it is a number.
    Angle(f64),
    /// `true` / `false`
    Bool(bool),
    /// Text.
    Str(Rc<str>),
    /// A column vector.
    Vector(Rc<DVector<f64>>),
    /// A vector of angles (radians): joint values of an all-revolute robot, Euler angles, a `linspace` of
    /// angles. Prints in degrees under `set angles deg`; otherwise it is a vector.
    Angles(Rc<DVector<f64>>),
    /// A matrix.
    Matrix(Rc<DMatrix<f64>>),
    /// An element of SO(3).
    Rotation(Rc<Rotation3<f64>>),
    /// An element of SE(3).
    Pose(Rc<IsometryMatrix3<f64>>),
    /// A quaternion (w, x, y, z), not necessarily unit.
    Quat(Rc<Quaternion<f64>>),
    /// A dual quaternion.
    DualQuat(Rc<DualQuaternion<f64>>),
    /// A list of values (what `frames`, `svd` or `euler(R, …)` return).
    List(Rc<Vec<Value>>),
    /// `lo..hi`: an interval, and in `for` the integers from lo to hi.
    Range(Rc<[f64; 2]>),
    /// A user function.
    Func(Rc<FnDef>),
    /// A builtin function, by its place in the registry.
    Builtin(Rc<BuiltinId>),
    /// A robot: its chain, DH table and named configurations.
    Robot(Rc<RobotValue>),
    /// A controller: its law, gains, target, limits and sample period.
    Controller(Rc<ControllerSpec>),
    /// The result of `simulate`: q, q̇, q̈ and τ over time.
    Sim(Rc<SimValue>),
    /// A trajectory: a PTP move, spline, Bézier curve, Cartesian move or a sequence of moves.
    Trajectory(Rc<TrajValue>),
    /// `m.velocity`, `m.acceleration` or `m.pose` of a trajectory: called with a time.
    Method(Rc<TrajValue>, Which),
    /// A table of named columns (what `sample` returns).
    Table(Rc<Table>),
    /// A world of obstacles (`world NAME { … }`).
    World(Rc<WorldValue>),
    /// A planned path (`plan`, `smooth`).
    Path(Rc<PathValue>),
    /// A 2-D map of obstacles (`map NAME { … }`).
    Map(Rc<MapValue>),
    /// A path on a map (`astar`, `visibility_graph`, …): its type is `path` too.
    MapPath(Rc<MapPathValue>),
    /// The configuration space of a two-joint arm (`cspace`), drawable.
    CSpace(Rc<CSpaceValue>),
    /// A probabilistic roadmap (`roadmap`), queried by `plan(…, planner: "prm", roadmap: …)`.
    Roadmap(Rc<RoadmapValue>),
    /// An expected value that accepts several answers (`reaches`, `any_of`), for the tasks of an exercise.
    Expect(Rc<Expectation>),
    /// A symbolic expression or matrix (`sym("l1")`, `fk(robot)` without q).
    Sym(Rc<SymValue>),
    /// The equations of motion of a chain by Lagrange (`lagrange(robot)`).
    Lagrange(Rc<robo_engine::symbolic::Lagrange>),
    /// A transfer function G(s) (`tf`, `s = tf("s")`, `pt1`, `feedback`, …).
    Tf(Rc<robo_engine::control::tf::Tf>),
    /// A complex number (poles and zeros).
    Complex(Rc<robo_engine::control::tf::C64>),
}

/// A builtin function by identity: its index in the registry (`builtins::all()`) and its name. Values refer
/// to builtins without knowing the registry; the evaluator resolves the index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BuiltinId {
    /// The index in `builtins::all()`.
    pub index: u16,
    /// Its name, for printing.
    pub name: &'static str,
}

/// Named constants.
pub fn constant(name: &str) -> Option<f64> {
    match name {
        "pi" => Some(std::f64::consts::PI),
        _ => None,
    }
}

/// The names of all constants.
pub const CONSTANTS: &[&str] = &["pi"];

/// The static type of a value, as the checker and messages name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Type {
    /// number
    Num,
    /// bool
    Bool,
    /// string
    Str,
    /// vector
    Vector,
    /// matrix
    Matrix,
    /// rotation
    Rotation,
    /// pose
    Pose,
    /// quaternion
    Quat,
    /// dual quaternion
    DualQuat,
    /// list
    List,
    /// range
    Range,
    /// function
    Func,
    /// robot
    Robot,
    /// controller
    Controller,
    /// simulation
    Sim,
    /// trajectory
    Trajectory,
    /// table
    Table,
    /// world
    World,
    /// path
    Path,
    /// 2-D map
    Map,
    /// expectation
    Expect,
    /// roadmap
    Roadmap,
    /// C-space grid
    CSpace,
    /// symbolic expression or matrix
    Sym,
    /// Lagrange equations of motion
    Lagrange,
    /// transfer function
    Tf,
    /// complex number
    Complex,
}

impl Type {
    /// The name users see, also the `type` of `--format json`.
    pub fn name(self) -> &'static str {
        match self {
            Type::Num => "number",
            Type::Bool => "bool",
            Type::Str => "string",
            Type::Vector => "vector",
            Type::Matrix => "matrix",
            Type::Rotation => "rotation",
            Type::Pose => "pose",
            Type::Quat => "quaternion",
            Type::DualQuat => "dual_quaternion",
            Type::List => "list",
            Type::Range => "range",
            Type::Func => "function",
            Type::Robot => "robot",
            Type::Controller => "controller",
            Type::Sim => "simulation",
            Type::Trajectory => "trajectory",
            Type::Table => "table",
            Type::World => "world",
            Type::Path => "path",
            Type::Map => "map",
            Type::Expect => "expectation",
            Type::Roadmap => "roadmap",
            Type::CSpace => "cspace",
            Type::Sym => "expression",
            Type::Lagrange => "equations",
            Type::Tf => "transfer_function",
            Type::Complex => "complex",
        }
    }

    /// Help for calling a value of this type as if it were a function: the slip it usually is.
    pub fn call_help(self) -> &'static str {
        match self {
            Type::Num => "multiplication is written with `*`: 2 * (a + b)",
            Type::Vector | Type::Matrix | Type::List => {
                "index with square brackets: v[1] (indices start at 1), m[2, 3], m[:, 1]"
            }
            _ => "only functions take arguments",
        }
    }

    /// "a number", "an expression"-style phrase for messages.
    pub fn phrase(self) -> String {
        let name = match self {
            Type::DualQuat => "dual quaternion",
            Type::Tf => "transfer function",
            Type::Complex => "complex number",
            t => t.name(),
        };
        let article = if name.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
        format!("{article} {name}")
    }
}

impl Value {
    /// Its type.
    pub fn ty(&self) -> Type {
        match self {
            Value::Num(_) | Value::Angle(_) => Type::Num,
            Value::Bool(_) => Type::Bool,
            Value::Str(_) => Type::Str,
            Value::Vector(_) | Value::Angles(_) => Type::Vector,
            Value::Matrix(_) => Type::Matrix,
            Value::Rotation(_) => Type::Rotation,
            Value::Pose(_) => Type::Pose,
            Value::Quat(_) => Type::Quat,
            Value::DualQuat(_) => Type::DualQuat,
            Value::List(_) => Type::List,
            Value::Range(..) => Type::Range,
            Value::Func(_) | Value::Builtin(_) | Value::Method(..) => Type::Func,
            Value::Robot(_) => Type::Robot,
            Value::Controller(_) => Type::Controller,
            Value::Sim(_) => Type::Sim,
            Value::Trajectory(_) => Type::Trajectory,
            Value::Table(_) => Type::Table,
            Value::World(_) => Type::World,
            Value::Path(_) | Value::MapPath(_) => Type::Path,
            Value::Map(_) => Type::Map,
            Value::Expect(_) => Type::Expect,
            Value::Roadmap(_) => Type::Roadmap,
            Value::CSpace(_) => Type::CSpace,
            Value::Sym(_) => Type::Sym,
            Value::Lagrange(_) => Type::Lagrange,
            Value::Tf(_) => Type::Tf,
            Value::Complex(_) => Type::Complex,
        }
    }

    /// The names `value.name` accepts (for messages and completion): a robot's fields and configurations, a
    /// table's columns, a pose's `R`, `p`, `t`, …
    pub fn field_names(&self) -> Vec<String> {
        let fixed: &[&str] = match self {
            Value::Pose(_) => &["R", "p", "t"],
            Value::Quat(_) => &["w", "x", "y", "z", "v"],
            Value::DualQuat(_) => &["real", "dual"],
            Value::Range(..) => &["lo", "hi"],
            Value::Sim(_) => SIM_FIELDS,
            Value::Trajectory(t) if t.response().is_some() => RESPONSE_FIELDS,
            Value::Trajectory(_) => TRAJ_FIELDS,
            Value::Vector(_) => &["x", "y", "z"],
            Value::Robot(_) => ROBOT_FIELDS,
            Value::Table(_) => &["rows", "columns", "data"],
            Value::World(_) => WORLD_FIELDS,
            Value::Path(_) => PATH_FIELDS,
            Value::Map(_) => MAP_FIELDS,
            Value::MapPath(_) => MAP_PATH_FIELDS,
            Value::Roadmap(_) => ROADMAP_FIELDS,
            Value::CSpace(_) => CSPACE_FIELDS,
            Value::Sym(_) => &["p", "R"],
            Value::Lagrange(_) => LAGRANGE_FIELDS,
            Value::Tf(_) => &["num", "den", "order"],
            Value::Complex(_) => &["re", "im", "abs", "arg"],
            _ => &[],
        };
        let mut names: Vec<String> = fixed.iter().map(|s| s.to_string()).collect();
        match self {
            Value::Robot(r) => names.extend(r.configs.iter().map(|(n, _)| n.clone())),
            Value::Table(t) => names.extend(t.names.iter().cloned()),
            _ => {}
        }
        names
    }

    /// Whether it carries the angle tag.
    pub fn is_angle(&self) -> bool {
        matches!(self, Value::Angle(_) | Value::Angles(_))
    }

    /// The value without its angle tag, lists included: what builtins and operators compute with.
    #[inline]
    pub fn plain(self) -> Value {
        match self {
            Value::Angle(x) => Value::Num(x),
            Value::Angles(v) => Value::Vector(v),
            Value::List(_) => self.plain_list(),
            other => other,
        }
    }

    fn plain_list(self) -> Value {
        match self {
            Value::List(items) if items.iter().any(|v| v.is_angle() || matches!(v, Value::List(_))) => {
                Value::list(items.iter().cloned().map(Value::plain).collect())
            }
            other => other,
        }
    }

    /// The value tagged as angles: numbers and vectors (and those in a list); other values unchanged.
    pub fn angle(self) -> Value {
        match self {
            Value::Num(x) => Value::Angle(x),
            Value::Vector(v) => Value::Angles(v),
            Value::List(items) => Value::list(items.iter().cloned().map(Value::angle).collect()),
            other => other,
        }
    }

    /// Tagged as angles when `yes`.
    pub fn angle_if(self, yes: bool) -> Value {
        if yes {
            self.angle()
        } else {
            self
        }
    }

    /// A vector value.
    pub fn vector(v: DVector<f64>) -> Value {
        Value::Vector(Rc::new(v))
    }

    /// A matrix value.
    pub fn matrix(m: DMatrix<f64>) -> Value {
        Value::Matrix(Rc::new(m))
    }

    /// A vector of three.
    pub fn vec3(v: nalgebra::Vector3<f64>) -> Value {
        Value::vector(DVector::from_column_slice(v.as_slice()))
    }

    /// A list value.
    pub fn list(items: Vec<Value>) -> Value {
        Value::List(Rc::new(items))
    }

    /// Whether every number inside is finite (no NaN or infinity).
    #[inline]
    pub fn is_finite(&self) -> bool {
        match self {
            Value::Num(x) | Value::Angle(x) => x.is_finite(),
            Value::Vector(v) | Value::Angles(v) => all_finite(v.as_slice()),
            Value::Pose(p) => all_finite(p.rotation.matrix().as_slice()) && all_finite(p.translation.vector.as_slice()),
            _ => self.is_finite_other(),
        }
    }

    #[inline(never)]
    fn is_finite_other(&self) -> bool {
        match self {
            Value::Num(_) | Value::Angle(_) | Value::Vector(_) | Value::Angles(_) | Value::Pose(_) => self.is_finite(),
            Value::Matrix(m) => all_finite(m.as_slice()),
            Value::Rotation(r) => all_finite(r.matrix().as_slice()),
            Value::Quat(q) => all_finite(q.coords.as_slice()),
            Value::DualQuat(d) => d.real.coords.iter().chain(d.dual.coords.iter()).all(|x| x.is_finite()),
            Value::List(items) => items.iter().all(Value::is_finite),
            Value::Range(r) => r.iter().all(|x| x.is_finite()),
            Value::Table(t) => t.cols.iter().all(|c| c.iter().all(|x| x.is_finite())),
            Value::Trajectory(m) => m.traj.duration().is_finite(),
            Value::Tf(g) => g.is_finite(),
            Value::Complex(z) => z.re.is_finite() && z.im.is_finite(),
            Value::Sym(s) => match &**s {
                SymValue::Scalar(e) => e.terms().all(|(_, c)| c.is_finite()),
                SymValue::Matrix(m) => m.data.iter().all(|e| e.terms().all(|(_, c)| c.is_finite())),
            },
            _ => true,
        }
    }

    /// The matrix of a matrix-like value (matrix, rotation, pose), for arithmetic and comparison.
    pub fn as_dmatrix(&self) -> Option<DMatrix<f64>> {
        match self {
            Value::Matrix(m) => Some((**m).clone()),
            Value::Rotation(r) => Some(DMatrix::from_column_slice(3, 3, r.matrix().as_slice())),
            Value::Pose(p) => Some(DMatrix::from_column_slice(4, 4, p.to_homogeneous().as_slice())),
            _ => None,
        }
    }
}

/// Whether every number is finite, without a branch per number.
/// Whether every number is finite. x·0 is 0 for a finite x and NaN for the others: four sums of those keep
/// the loop free of branches, and they cannot overflow.
#[inline]
fn all_finite(xs: &[f64]) -> bool {
    let mut sums = [0.0f64; 4];
    let mut chunks = xs.chunks_exact(4);
    for c in &mut chunks {
        for k in 0..4 {
            sums[k] += c[k] * 0.0;
        }
    }
    let tail: f64 = chunks.remainder().iter().map(|x| x * 0.0).sum();
    (sums[0] + sums[1]) + (sums[2] + sums[3]) + tail == 0.0
}

// Payloads larger than two words are behind an `Rc` (ranges and complex numbers too), so a value is three
// words: the evaluator moves values through every call and result.
const _: () = assert!(std::mem::size_of::<Value>() == 24);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_agrees_with_each_number_checked_alone() {
        let specials = [f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
        for len in 0..11 {
            // large finite numbers: the products with 0 must not overflow into a false "not finite"
            let base: Vec<f64> = (0..len).map(|k| if k % 2 == 0 { 1e308 } else { -3.5e-300 }).collect();
            assert!(all_finite(&base), "len {len}");
            for at in 0..len {
                for x in specials {
                    let mut v = base.clone();
                    v[at] = x;
                    assert_eq!(all_finite(&v), v.iter().all(|x| x.is_finite()), "len {len}, {x} at {at}");
                }
            }
        }
        let pose = nalgebra::IsometryMatrix3::translation(1.0, f64::NAN, 0.0);
        assert!(!Value::Pose(Rc::new(pose)).is_finite());
        assert!(Value::Pose(Rc::new(nalgebra::IsometryMatrix3::identity())).is_finite());
    }
}
