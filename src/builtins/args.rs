//! Matching call arguments to a builtin's forms, and typed access to them inside an implementation.

use std::rc::Rc;

use nalgebra::{
    DMatrix, DVector, DualQuaternion, IsometryMatrix3, Matrix3, Matrix4, Quaternion, Rotation3, Translation3, Vector3,
};

use super::{Builtin, Param};
use crate::diag::{did_you_mean, Diag};
use crate::syntax::Span;
use crate::value::{format_number, Value};
use robo_engine::spatial::{dual_quaternion, quaternion, rotation};

/// Why arguments fit no form.
#[derive(Clone, Debug, PartialEq)]
pub enum ArgError {
    /// Wrong count of positional arguments.
    Count {
        /// how many were given
        given: usize,
    },
    /// A keyword the form does not have; the index of the argument.
    UnknownKeyword {
        /// argument index
        arg: usize,
        /// a close keyword
        suggestion: Option<&'static str>,
    },
    /// A parameter given twice; the index of the second.
    Duplicate {
        /// argument index
        arg: usize,
    },
    /// A required parameter left out.
    Missing {
        /// its name
        name: &'static str,
    },
}

/// For one form: the parameter index each argument goes to, or why it does not fit.
/// `kw(i)` is argument i's keyword (None = positional), for i in 0..n, in call order.
pub fn match_form<'k>(form: &[Param], n: usize, kw: &dyn Fn(usize) -> Option<&'k str>) -> Result<Vec<usize>, ArgError> {
    debug_assert!(form.len() <= 64, "forms have at most 64 parameters");
    let mut filled: u64 = 0;
    let bit = |i: usize| 1u64 << i;
    let mut slots = Vec::with_capacity(n);
    let mut next = 0;
    let positional = (0..n).filter(|i| kw(*i).is_none()).count();
    for i in 0..n {
        match kw(i) {
            None => {
                while next < form.len() && filled & bit(next) != 0 && !form[next].variadic {
                    next += 1;
                }
                if next >= form.len() {
                    return Err(ArgError::Count { given: positional });
                }
                filled |= bit(next);
                slots.push(next);
                if !form[next].variadic {
                    next += 1;
                }
            }
            Some(name) => {
                let Some(idx) = form.iter().position(|p| p.name == name && !p.keywords) else {
                    if let Some(idx) = form.iter().position(|p| p.keywords) {
                        filled |= bit(idx);
                        slots.push(idx);
                        continue;
                    }
                    return Err(ArgError::UnknownKeyword { arg: i, suggestion: None });
                };
                if filled & bit(idx) != 0 {
                    return Err(ArgError::Duplicate { arg: i });
                }
                filled |= bit(idx);
                slots.push(idx);
            }
        }
    }
    for (i, p) in form.iter().enumerate() {
        if filled & bit(i) == 0 && !p.optional {
            return Err(if (0..n).any(|a| kw(a).is_some()) {
                ArgError::Missing { name: p.name }
            } else {
                ArgError::Count { given: positional }
            });
        }
    }
    Ok(slots)
}

/// Picks the first form the arguments fit; on failure, the error of the form that came closest.
pub fn select_form<'k>(
    b: &Builtin,
    n: usize,
    kw: &dyn Fn(usize) -> Option<&'k str>,
) -> Result<(usize, Vec<usize>), ArgError> {
    let mut best: Option<ArgError> = None;
    for (fi, form) in b.forms.iter().enumerate() {
        match match_form(form, n, kw) {
            Ok(slots) => return Ok((fi, slots)),
            Err(e) => {
                let rank = |e: &ArgError| match e {
                    ArgError::Count { .. } => 0,
                    ArgError::Missing { .. } => 1,
                    ArgError::Duplicate { .. } => 2,
                    ArgError::UnknownKeyword { .. } => 1,
                };
                if best.as_ref().is_none_or(|b| rank(&e) > rank(b)) {
                    best = Some(e);
                }
            }
        }
    }
    Err(best.unwrap_or(ArgError::Count { given: n }))
}

/// The outcome of choosing a form with the argument types known (statically or at run time).
pub enum Selection {
    /// Form index and the parameter of each argument.
    Form(usize, Vec<usize>),
    /// Arity fits form `form`, but argument `arg` has the wrong type for parameter `param`.
    Type {
        /// form index
        form: usize,
        /// argument index
        arg: usize,
        /// parameter index
        param: usize,
    },
    /// No form fits the arguments' count or keywords.
    Args(ArgError),
}

/// Picks the first form whose arity and parameter types fit; `ty(i)` is argument i's type if known.
pub fn select_typed<'k>(
    b: &Builtin,
    n: usize,
    kw: &dyn Fn(usize) -> Option<&'k str>,
    ty: &dyn Fn(usize) -> Option<crate::value::Type>,
) -> Selection {
    let mut mismatch = None;
    for (fi, form) in b.forms.iter().enumerate() {
        let Ok(slots) = match_form(form, n, kw) else {
            continue;
        };
        let bad = slots.iter().enumerate().find(|(ai, pi)| ty(*ai).is_some_and(|t| !form[**pi].ty.accepts(t)));
        match bad {
            None => return Selection::Form(fi, slots),
            Some((ai, pi)) => {
                if mismatch.is_none() {
                    mismatch = Some(Selection::Type { form: fi, arg: ai, param: *pi });
                }
            }
        }
    }
    if let Some(m) = mismatch {
        return m;
    }
    match select_form(b, n, kw) {
        Ok((fi, slots)) => Selection::Form(fi, slots),
        Err(e) => Selection::Args(e),
    }
}

/// The diagnostic for an argument of the wrong type.
pub fn type_error_diag(b: &Builtin, form: usize, param: usize, found: crate::value::Type, span: Span) -> Diag {
    let p = &b.forms[form][param];
    Diag::error(
        "robo::type::argument",
        format!("`{}` expects {} for `{}`, found {}", b.name, p.ty.phrase(), p.name, found.phrase()),
        span,
        format!("this is {}", found.phrase()),
    )
    .with_help(format!("expected {}", signature_list(b)))
}

/// `f(a)`, `f(a, b)` or `f(c)` for help texts.
pub fn signature_list(b: &Builtin) -> String {
    let sigs = b.signatures();
    match sigs.len() {
        1 => sigs[0].clone(),
        n => format!("{} or {}", sigs[..n - 1].join(", "), sigs[n - 1]),
    }
}

/// The diagnostic for an [`ArgError`] at a call.
pub fn arg_error_diag(b: &Builtin, e: &ArgError, call_span: Span, arg_spans: &[Span], kws: &[Option<&str>]) -> Diag {
    let sigs = signature_list(b);
    match e {
        ArgError::Count { given } => {
            let counts: Vec<usize> = b.forms.iter().map(|f| f.iter().filter(|p| !p.optional).count()).collect();
            let expected = if b.forms.len() == 1 && !b.forms[0].iter().any(|p| p.variadic) {
                let n = counts[0];
                format!("{n} argument{}", if n == 1 { "" } else { "s" })
            } else {
                "other arguments".to_string()
            };
            Diag::error(
                "robo::call::arity",
                format!("`{}` takes {expected}, got {given}", b.name),
                call_span,
                format!("{given} argument{}", if *given == 1 { "" } else { "s" }),
            )
            .with_help(format!("expected {sigs}"))
        }
        ArgError::UnknownKeyword { arg, .. } => {
            let name = kws.get(*arg).copied().flatten().unwrap_or("");
            let all: Vec<&str> = b.forms.iter().flat_map(|f| f.iter().map(|p| p.name)).collect();
            let help = match did_you_mean(name, all.iter().copied()) {
                Some(s) => format!("did you mean `{s}:`? expected {sigs}"),
                None => format!("expected {sigs}"),
            };
            let s = arg_spans[*arg];
            let span = Span { end: s.start + name.len() as u32, ..s };
            Diag::error(
                "robo::call::keyword",
                format!("`{}` has no argument `{name}`", b.name),
                span,
                "unknown keyword",
            )
            .with_help(help)
        }
        ArgError::Duplicate { arg } => Diag::error(
            "robo::call::duplicate",
            format!("an argument of `{}` is given twice", b.name),
            arg_spans[*arg],
            "given again here",
        )
        .with_help(format!("expected {sigs}")),
        ArgError::Missing { name } => Diag::error(
            "robo::call::missing",
            format!("`{}` needs the argument `{name}`", b.name),
            call_span,
            format!("`{name}:` missing"),
        )
        .with_help(format!("expected {sigs}")),
    }
}

/// How a builtin calls a function value of the script: (function, arguments, call site) → result.
pub type Apply<'a> = dyn FnMut(&Value, Vec<Value>, Span) -> Result<Value, Diag> + 'a;

/// One builtin call being evaluated: its arguments sorted into the chosen form's parameters.
pub struct Call<'a> {
    /// The builtin.
    pub builtin: &'static Builtin,
    /// The span of the whole call.
    pub span: Span,
    /// Which form matched.
    pub form: usize,
    /// Per parameter of the form: the value and the span of its argument.
    pub args: Vec<Option<(Value, Span)>>,
    /// The values of a variadic parameter.
    pub rest: Vec<(Value, Span)>,
    /// The keyword arguments of a keywords parameter: name, value, span.
    pub named: Vec<(Rc<str>, Value, Span)>,
    /// Warnings to report after the call.
    pub warnings: &'a mut Vec<Diag>,
    /// The folder of the script making the call (for file arguments).
    pub dir: Option<Rc<std::path::Path>>,
    /// What the call may read, write and spend.
    pub caps: Rc<crate::caps::Caps>,
    /// Calls a function value of the script (for torques and references given as functions).
    pub apply: Option<&'a mut Apply<'a>>,
}

impl Call<'_> {
    fn param(&self, i: usize) -> &Param {
        &self.builtin.forms[self.form][i]
    }

    /// Reads the text file named by argument `i` (a string), relative to the script's folder, through the
    /// capability boundary. Returns the resolved path and the text; an operating-system error is reported
    /// with `code`.
    pub fn read_text(&self, i: usize, code: &'static str) -> Result<(std::path::PathBuf, String), Diag> {
        let path = self.str(i)?;
        self.caps.read_text(&path, self.dir.as_deref()).map_err(|e| match e {
            crate::caps::FileError::Io { error, .. } => self
                .error_at(i, code, format!("cannot read `{path}`: {error}"), "here")
                .with_help("the path is relative to the script's folder"),
            other => other.diag(self.arg_span(i), &path),
        })
    }

    /// Writes `data` to the file named by argument `i`, relative to the script's folder (or `--out`),
    /// through the capability boundary.
    /// An operating-system error is reported with `code`.
    pub fn write_file(&self, i: usize, data: &[u8], code: &'static str) -> Result<std::path::PathBuf, Diag> {
        let path = self.str(i)?;
        self.caps.write(&path, self.dir.as_deref(), data).map_err(|e| match e {
            crate::caps::FileError::Io { error, .. } => {
                self.error_at(i, code, format!("cannot write `{path}`: {error}"), "here")
            }
            other => other.diag(self.arg_span(i), &path),
        })
    }

    /// Checks that a value of `elements` numbers may be made (the size cap of one value), at the call.
    pub fn check_size(&self, elements: f64) -> Result<(), Diag> {
        self.caps.check_size(elements, self.span)
    }

    /// The budget of the run, for engine loops.
    pub fn budget(&self) -> robo_engine::budget::Budget {
        self.caps.budget.clone()
    }

    /// The diagnostic of a budget that stopped an engine loop of this call.
    pub fn limit_error(&self, e: robo_engine::budget::Exhausted) -> Diag {
        crate::caps::limit_diag(e, self.span)
    }

    /// A type error at argument `i`.
    pub fn type_error(&self, i: usize, found: &Value) -> Diag {
        let p = self.param(i);
        let span = self.arg_span(i);
        if p.ty == super::PTy::Any {
            // the parameter's doc line says what it takes
            return Diag::error(
                "robo::type::argument",
                format!("`{}` cannot take {} for `{}`", self.builtin.name, found.ty().phrase(), p.name),
                span,
                format!("this is {}", found.ty().phrase()),
            )
            .with_help(format!("`{}`: {}", p.name, p.doc));
        }
        Diag::error(
            "robo::type::argument",
            format!(
                "`{}` expects {} for `{}`, found {}",
                self.builtin.name,
                p.ty.phrase(),
                p.name,
                found.ty().phrase()
            ),
            span,
            format!("this is {}", found.ty().phrase()),
        )
        .with_help(format!("expected {}", signature_list(self.builtin)))
    }

    /// An error at argument `i` with a custom message.
    pub fn error_at(&self, i: usize, code: &'static str, message: impl Into<String>, label: impl Into<String>) -> Diag {
        Diag::error(code, message, self.arg_span(i), label)
    }

    /// An error at the whole call.
    pub fn error(&self, code: &'static str, message: impl Into<String>, label: impl Into<String>) -> Diag {
        Diag::error(code, message, self.span, label)
    }

    /// The span of argument `i` (the call if it was left out).
    pub fn arg_span(&self, i: usize) -> Span {
        self.args.get(i).and_then(|a| a.as_ref()).map(|a| a.1).unwrap_or(self.span)
    }

    /// Whether argument `i` was given.
    #[inline]
    pub fn has(&self, i: usize) -> bool {
        self.args.get(i).is_some_and(|a| a.is_some())
    }

    /// The raw value of argument `i`.
    #[inline]
    pub fn value(&self, i: usize) -> Result<&Value, Diag> {
        match self.args.get(i).and_then(|a| a.as_ref()) {
            Some((v, _)) => Ok(v),
            None => Err(self.missing(i)),
        }
    }

    #[cold]
    #[inline(never)]
    fn missing(&self, i: usize) -> Diag {
        self.error("robo::call::missing", format!("`{}` needs `{}`", self.builtin.name, self.param(i).name), "")
    }

    /// Argument `i` as a number.
    pub fn num(&self, i: usize) -> Result<f64, Diag> {
        match self.value(i)? {
            Value::Num(x) => Ok(*x),
            v => Err(self.type_error(i, v)),
        }
    }

    /// Argument `i` as a number, or `default` when left out.
    pub fn num_or(&self, i: usize, default: f64) -> Result<f64, Diag> {
        if self.has(i) {
            self.num(i)
        } else {
            Ok(default)
        }
    }

    /// Argument `i` as a whole number ≥ `min`.
    pub fn int(&self, i: usize, min: i64) -> Result<usize, Diag> {
        let x = self.num(i)?;
        if x.fract() != 0.0 || x < min as f64 || x > 1e9 {
            return Err(self.error_at(
                i,
                "robo::value::integer",
                format!(
                    "`{}` needs a whole number ≥ {min} for `{}`, got {}",
                    self.builtin.name,
                    self.param(i).name,
                    format_number(x)
                ),
                "not allowed here",
            ));
        }
        Ok(x as usize)
    }

    /// Argument `i` as a string.
    pub fn str(&self, i: usize) -> Result<Rc<str>, Diag> {
        match self.value(i)? {
            Value::Str(s) => Ok(s.clone()),
            v => Err(self.type_error(i, v)),
        }
    }

    /// Argument `i` as a vector.
    pub fn vector(&self, i: usize) -> Result<Rc<DVector<f64>>, Diag> {
        self.vector_ref(i).cloned()
    }

    /// Argument `i` as a vector, borrowed.
    pub fn vector_ref(&self, i: usize) -> Result<&Rc<DVector<f64>>, Diag> {
        match self.value(i)? {
            Value::Vector(v) => Ok(v),
            v => Err(self.type_error(i, v)),
        }
    }

    /// Argument `i` as a vector of three numbers.
    pub fn vec3(&self, i: usize) -> Result<Vector3<f64>, Diag> {
        let v = self.vector(i)?;
        if v.len() != 3 {
            return Err(self.error_at(
                i,
                "robo::value::size",
                format!(
                    "`{}` expects a vector of 3 numbers for `{}`, found one of {}",
                    self.builtin.name,
                    self.param(i).name,
                    v.len()
                ),
                format!("length {}", v.len()),
            ));
        }
        Ok(Vector3::new(v[0], v[1], v[2]))
    }

    /// Argument `i` as a matrix (a vector counts as a column).
    pub fn matrix(&self, i: usize) -> Result<DMatrix<f64>, Diag> {
        let v = self.value(i)?;
        match v {
            Value::Vector(x) => Ok(DMatrix::from_column_slice(x.len(), 1, x.as_slice())),
            _ => v.as_dmatrix().ok_or_else(|| self.type_error(i, v)),
        }
    }

    /// Argument `i` as a square matrix.
    pub fn square(&self, i: usize) -> Result<DMatrix<f64>, Diag> {
        let m = self.matrix(i)?;
        if m.nrows() != m.ncols() {
            return Err(self.error_at(
                i,
                "robo::value::size",
                format!("`{}` needs a square matrix, found a {}×{} one", self.builtin.name, m.nrows(), m.ncols()),
                format!("{}×{}", m.nrows(), m.ncols()),
            ));
        }
        Ok(m)
    }

    /// Argument `i` as a rotation: a rotation, a 3×3 rotation matrix, or a unit quaternion.
    pub fn rotation(&self, i: usize) -> Result<Rotation3<f64>, Diag> {
        match self.value(i)? {
            Value::Rotation(r) => Ok(**r),
            Value::Quat(q) => {
                self.unit_quat(i, q)?;
                Ok(quaternion::to_rotation(q))
            }
            Value::Matrix(m) => {
                if m.shape() != (3, 3) {
                    return Err(self.error_at(
                        i,
                        "robo::value::size",
                        format!("a rotation matrix is 3×3, this one is {}×{}", m.nrows(), m.ncols()),
                        "not 3×3",
                    ));
                }
                let m3 = Matrix3::from_fn(|r, c| m[(r, c)]);
                rotation_from_matrix(&m3).map_err(|msg| {
                    self.error_at(i, "robo::value::not_rotation", "this matrix is not a rotation", msg)
                        .with_help("a rotation matrix has RᵀR = I and det R = 1 (tolerance 1e-6)")
                })
            }
            v => Err(self.type_error(i, v)),
        }
    }

    /// Argument `i` as a pose: a pose, a 4×4 homogeneous matrix, or a unit dual quaternion.
    pub fn pose(&self, i: usize) -> Result<IsometryMatrix3<f64>, Diag> {
        match self.value(i)? {
            Value::Pose(p) => Ok(**p),
            Value::DualQuat(d) => {
                if !dual_quaternion::is_unit(d, 1e-6) {
                    return Err(self.error_at(
                        i,
                        "robo::value::not_unit",
                        "this dual quaternion is not a unit dual quaternion",
                        "not a rigid transform",
                    ));
                }
                Ok(dual_quaternion::to_isometry(d))
            }
            Value::Matrix(m) => pose_from_matrix(m).map_err(|msg| {
                self.error_at(i, "robo::value::not_pose", "this matrix is not a homogeneous transform", msg).with_help(
                    "a pose is [[R, p], [0, 0, 0, 1]] with R a rotation (RᵀR = I, det R = 1, tolerance 1e-6)",
                )
            }),
            v => Err(self.type_error(i, v)),
        }
    }

    /// Argument `i` as a quaternion.
    pub fn quat(&self, i: usize) -> Result<Quaternion<f64>, Diag> {
        match self.value(i)? {
            Value::Quat(q) => Ok(**q),
            v => Err(self.type_error(i, v)),
        }
    }

    /// Argument `i` as a unit quaternion (norm 1 within 1e-6).
    pub fn unit_quat(&self, i: usize, q: &Quaternion<f64>) -> Result<(), Diag> {
        let n = q.norm();
        if (n - 1.0).abs() > 1e-6 {
            return Err(self
                .error_at(
                    i,
                    "robo::value::not_unit",
                    format!("this quaternion is not unit (norm {})", format_number(n)),
                    "norm ≠ 1",
                )
                .with_help("only unit quaternions are rotations; normalize(q) divides by the norm"));
        }
        Ok(())
    }

    /// Argument `i` as a robot with numbers in every cell (what numeric algorithms need).
    pub fn robot(&self, i: usize) -> Result<Rc<crate::value::RobotValue>, Diag> {
        self.robot_ref(i).cloned()
    }

    /// Argument `i` as a robot with numeric cells, borrowed (see [`Call::robot`]).
    pub fn robot_ref(&self, i: usize) -> Result<&Rc<crate::value::RobotValue>, Diag> {
        let r = match self.value(i)? {
            Value::Robot(r) => r,
            v => return Err(self.type_error(i, v)),
        };
        if let Some(cells) = &r.symbolic {
            let names: Vec<String> = cells.symbols().iter().map(|n| n.to_string()).collect();
            return Err(self
                .error_at(
                    i,
                    "robo::sym::robot",
                    format!(
                        "`{}` has symbolic parameters ({}): `{}` needs numbers",
                        r.robot.name,
                        names.join(", "),
                        self.builtin.name
                    ),
                    "symbolic robot",
                )
                .with_help(format!(
                    "derive symbolically and substitute: subs(fk({}), {}: …, q1: …), or give the cells numbers",
                    r.robot.name,
                    names.first().map(String::as_str).unwrap_or("l1")
                )));
        }
        Ok(r)
    }

    /// Argument `i` as a robot, symbolic cells allowed.
    pub fn robot_any(&self, i: usize) -> Result<Rc<crate::value::RobotValue>, Diag> {
        match self.value(i)? {
            Value::Robot(r) => Ok(r.clone()),
            v => Err(self.type_error(i, v)),
        }
    }

    /// Argument `i` as a world.
    pub fn world(&self, i: usize) -> Result<Rc<crate::value::WorldValue>, Diag> {
        match self.value(i)? {
            Value::World(w) => Ok(w.clone()),
            v => Err(self.type_error(i, v)),
        }
    }

    /// Argument `i` as a joint vector of the robot's length.
    pub fn joints(&self, i: usize, robot: &crate::value::RobotValue) -> Result<Vec<f64>, Diag> {
        self.joints_ref(i, robot).map(<[f64]>::to_vec)
    }

    /// Argument `i` as a joint vector of the robot's length, borrowed (no copy).
    pub fn joints_ref(&self, i: usize, robot: &crate::value::RobotValue) -> Result<&[f64], Diag> {
        let v = match self.value(i)? {
            Value::Vector(v) => v,
            other => return Err(self.type_error(i, other)),
        };
        let n = robot.robot.n();
        if v.len() != n {
            return Err(self
                .error_at(
                    i,
                    "robo::value::size",
                    format!("`{}` has {n} joints, this vector {} values", robot.robot.name, v.len()),
                    format!("{} values", v.len()),
                )
                .with_help(format!(
                    "one value per joint: [{}]",
                    (1..=n).map(|k| format!("q{k}")).collect::<Vec<_>>().join(", ")
                )));
        }
        Ok(v.as_slice())
    }

    /// Argument `i` as one of the given strings (`default` when left out).
    pub fn choice(&self, i: usize, options: &[&'static str], default: &'static str) -> Result<&'static str, Diag> {
        if !self.has(i) {
            return Ok(default);
        }
        let s = self.str(i)?;
        match options.iter().find(|o| **o == &*s) {
            Some(o) => Ok(o),
            None => {
                let mut d = self.error_at(
                    i,
                    "robo::value::choice",
                    format!(
                        "`{}` takes {} for `{}`, found \"{s}\"",
                        self.builtin.name,
                        or_list(options),
                        self.param(i).name
                    ),
                    "not one of them",
                );
                if let Some(m) = did_you_mean(&s, options.iter().copied()) {
                    d.help = Some(format!("did you mean \"{m}\"?"));
                }
                Err(d)
            }
        }
    }

    /// Adds a warning at the call.
    pub fn warn(&mut self, code: &'static str, message: impl Into<String>, help: impl Into<String>) {
        let d = Diag::warning(code, message, self.span, "").with_help(help);
        self.warnings.push(d);
    }
}

/// `"a", "b" or "c"`.
fn or_list(options: &[&str]) -> String {
    let quoted: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
    match quoted.len() {
        0 | 1 => quoted.join(""),
        n => format!("{} or {}", quoted[..n - 1].join(", "), quoted[n - 1]),
    }
}

/// A 3×3 matrix as a rotation, or why not.
pub fn rotation_from_matrix(m: &Matrix3<f64>) -> Result<Rotation3<f64>, String> {
    rotation::rotation_from_matrix(m).map_err(|e| match e {
        rotation::NotRotation::NotOrthogonal { error } => {
            format!("RᵀR differs from I by {}", format_number(error))
        }
        rotation::NotRotation::Reflection => "det R = -1: a reflection, not a rotation".to_string(),
        rotation::NotRotation::NotFinite => "has entries that are not finite".to_string(),
        rotation::NotRotation::Shape { rows, cols } => format!("{rows}×{cols}, not 3×3"),
    })
}

/// A 4×4 matrix as a pose, or why not.
pub fn pose_from_matrix(m: &DMatrix<f64>) -> Result<IsometryMatrix3<f64>, String> {
    if m.shape() != (4, 4) {
        return Err(format!("{}×{}, not 4×4", m.nrows(), m.ncols()));
    }
    let h = Matrix4::from_fn(|r, c| m[(r, c)]);
    let bottom = [h[(3, 0)], h[(3, 1)], h[(3, 2)], h[(3, 3)]];
    if (bottom[0].abs() + bottom[1].abs() + bottom[2].abs() + (bottom[3] - 1.0).abs()) > 1e-9 {
        return Err("the last row is not [0, 0, 0, 1]".into());
    }
    let r3 = h.fixed_view::<3, 3>(0, 0).into_owned();
    let rot = rotation_from_matrix(&r3)?;
    let t = Vector3::new(h[(0, 3)], h[(1, 3)], h[(2, 3)]);
    Ok(IsometryMatrix3::from_parts(Translation3::from(t), rot))
}

/// A dual quaternion value.
pub fn dq_value(d: DualQuaternion<f64>) -> Value {
    Value::DualQuat(Rc::new(d))
}
