//! Operators on values: arithmetic, products of rotations/poses/quaternions, comparison, `≈`.

use std::rc::Rc;

use nalgebra::{DMatrix, DVector, Vector3};

use crate::syntax::{BinOp, UnOp};
use crate::value::{format_number, tf_of, SymValue, Value};
use robo_engine::spatial::{dual_quaternion, quaternion};
use robo_engine::symbolic::{Expr, SymMatrix};

/// Why an operation failed: a message and optional help, placed by the caller.
#[derive(Debug)]
pub struct OpError {
    /// Stable code.
    pub code: &'static str,
    /// The message.
    pub message: String,
    /// Advice.
    pub help: Option<String>,
}

fn err(code: &'static str, message: impl Into<String>) -> OpError {
    OpError { code, message: message.into(), help: None }
}

fn err_help(code: &'static str, message: impl Into<String>, help: impl Into<String>) -> OpError {
    OpError { code, message: message.into(), help: Some(help.into()) }
}

fn vec3(v: &DVector<f64>) -> Option<Vector3<f64>> {
    (v.len() == 3).then(|| Vector3::new(v[0], v[1], v[2]))
}

fn mismatch(op: BinOp, a: &Value, b: &Value) -> OpError {
    let help = match (op, a, b) {
        (BinOp::Add | BinOp::Sub, Value::Pose(_), _) | (BinOp::Add | BinOp::Sub, _, Value::Pose(_)) => {
            Some("poses compose with `*`; T.p is the translation vector".to_string())
        }
        (BinOp::Add | BinOp::Sub, Value::Rotation(_), _) | (BinOp::Add | BinOp::Sub, _, Value::Rotation(_)) => {
            Some("rotations compose with `*`".to_string())
        }
        (BinOp::Mul, Value::Vector(_), Value::Vector(_)) => {
            Some("dot(a, b) or cross(a, b); elementwise is not an operator".to_string())
        }
        (_, Value::Str(_), _) | (_, _, Value::Str(_)) => Some("strings do not take part in arithmetic".to_string()),
        (BinOp::Mul, Value::Vector(_), _) => Some("a matrix multiplies a vector from the left: M * v".to_string()),
        _ => None,
    };
    OpError {
        code: "robo::type::operator",
        message: format!("cannot apply `{}` to {} and {}", op.symbol(), a.ty().phrase(), b.ty().phrase()),
        help,
    }
}

fn size_error(op: BinOp, a: (usize, usize), b: (usize, usize)) -> OpError {
    err("robo::value::size", format!("sizes do not fit for `{}`: {}×{} and {}×{}", op.symbol(), a.0, a.1, b.0, b.1))
}

/// A matrix result, collapsed to a number when 1×1 (so v' * v is a number).
fn matrix_result(m: DMatrix<f64>) -> Value {
    if m.shape() == (1, 1) {
        Value::Num(m[(0, 0)])
    } else {
        Value::matrix(m)
    }
}

fn col(v: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

/// A binary arithmetic, comparison or logical operator.
pub fn binary(op: BinOp, a: &Value, b: &Value) -> Result<Value, OpError> {
    use Value::*;
    if matches!(a, Sym(_)) || matches!(b, Sym(_)) {
        return sym_binary(op, a, b);
    }
    if matches!(a, Tf(_)) || matches!(b, Tf(_)) {
        return tf_binary(op, a, b);
    }
    if matches!(a, Complex(_)) || matches!(b, Complex(_)) {
        return complex_binary(op, a, b);
    }
    match op {
        BinOp::And | BinOp::Or => match (a, b) {
            (Bool(x), Bool(y)) => Ok(Bool(if op == BinOp::And { *x && *y } else { *x || *y })),
            _ => Err(err(
                "robo::type::operator",
                format!(
                    "`{}` needs true or false on both sides, found {} and {}",
                    op.symbol(),
                    a.ty().phrase(),
                    b.ty().phrase()
                ),
            )),
        },
        BinOp::Eq | BinOp::Ne => {
            let eq = equal(a, b);
            Ok(Bool(if op == BinOp::Eq { eq } else { !eq }))
        }
        BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => match (a, b) {
            (Num(x), Num(y)) => Ok(Bool(match op {
                BinOp::Lt => x < y,
                BinOp::Le => x <= y,
                BinOp::Gt => x > y,
                _ => x >= y,
            })),
            _ => Err(err_help(
                "robo::type::operator",
                format!("`{}` compares numbers, found {} and {}", op.symbol(), a.ty().phrase(), b.ty().phrase()),
                "compare sizes with norm(…) or single entries with v[i]",
            )),
        },
        BinOp::Add | BinOp::Sub => {
            let s = if op == BinOp::Add { 1.0 } else { -1.0 };
            match (a, b) {
                (Num(x), Num(y)) => Ok(Num(x + s * y)),
                (Vector(x), Vector(y)) if x.len() == y.len() => Ok(Value::vector(&**x + &**y * s)),
                (Vector(x), Vector(y)) => Err(size_error(op, (x.len(), 1), (y.len(), 1))),
                (Matrix(x), Matrix(y)) if x.shape() == y.shape() => Ok(Value::matrix(&**x + &**y * s)),
                (Matrix(x), Matrix(y)) => Err(size_error(op, x.shape(), y.shape())),
                (Quat(x), Quat(y)) => Ok(Quat(Rc::new(**x + **y * s))),
                _ => Err(mismatch(op, a, b)),
            }
        }
        BinOp::Mul => multiply(a, b),
        BinOp::Div => match (a, b) {
            (_, Num(y)) if *y == 0.0 => Err(err("robo::math::division_by_zero", "division by zero")),
            (Num(x), Num(y)) => Ok(Num(x / y)),
            (Vector(x), Num(y)) => Ok(Value::vector(&**x / *y)),
            (Matrix(x), Num(y)) => Ok(Value::matrix(&**x / *y)),
            (Quat(x), Num(y)) => Ok(Quat(Rc::new(**x / *y))),
            _ => Err(OpError {
                help: Some("to divide by a matrix, multiply by inv(M) or use solve(A, b)".into()),
                ..mismatch(op, a, b)
            }),
        },
        BinOp::Pow => match (a, b) {
            (Num(x), Num(y)) => {
                if *x < 0.0 && y.fract() != 0.0 {
                    return Err(err(
                        "robo::math::domain",
                        format!(
                            "a negative number to a fractional power ({} ^ {}) is not real",
                            format_number(*x),
                            format_number(*y)
                        ),
                    ));
                }
                if *x == 0.0 && *y < 0.0 {
                    return Err(err("robo::math::division_by_zero", "0 to a negative power is a division by zero"));
                }
                Ok(Num(x.powf(*y)))
            }
            (Matrix(m), Num(k)) if m.is_square() && k.fract() == 0.0 && *k >= 0.0 && *k < 2f64.powi(63) => {
                Ok(Value::matrix(power(DMatrix::identity(m.nrows(), m.ncols()), (**m).clone(), *k as u64, |a, b| {
                    a * b
                })))
            }
            (Rotation(r), Num(k)) if k.fract() == 0.0 && k.abs() < 2f64.powi(63) => {
                let base = if *k < 0.0 { r.inverse() } else { **r };
                Ok(Rotation(Rc::new(power(nalgebra::Rotation3::identity(), base, k.abs() as u64, |a, b| a * b))))
            }
            _ => Err(OpError {
                help: Some("`^` takes numbers, or a square matrix or rotation to a whole power".into()),
                ..mismatch(op, a, b)
            }),
        },
    }
}

/// base^k by repeated squaring: about 2·log₂k products instead of k.
fn power<T: Clone>(identity: T, base: T, mut k: u64, mul: impl Fn(&T, &T) -> T) -> T {
    let (mut acc, mut square) = (identity, base);
    while k > 0 {
        if k & 1 == 1 {
            acc = mul(&acc, &square);
        }
        k >>= 1;
        if k > 0 {
            square = mul(&square, &square);
        }
    }
    acc
}

/// Whether `a op b` is an angle: a sum or difference with an angle (a plain number counts as radians), an
/// angle scaled by or divided by a plain number, the negation of one. Products and quotients of two angles,
/// comparisons and everything else are plain.
pub fn keeps_angle(op: BinOp, a: &Value, b: &Value) -> bool {
    let scalar = |v: &Value| matches!(v, Value::Num(_));
    match op {
        BinOp::Add | BinOp::Sub => a.is_angle() || b.is_angle(),
        BinOp::Mul => (a.is_angle() && scalar(b)) || (scalar(a) && b.is_angle()),
        BinOp::Div => a.is_angle() && scalar(b),
        _ => false,
    }
}

/// The numbers `a * b` would hold when it is a matrix product (an outer product can hold far more than its
/// factors); 0 otherwise.
pub fn product_elements(a: &Value, b: &Value) -> f64 {
    let shape = |v: &Value| match v {
        Value::Matrix(m) => Some(m.shape()),
        Value::Vector(v) | Value::Angles(v) => Some((v.len(), 1)),
        _ => None,
    };
    match (shape(a), shape(b)) {
        (Some((rows, _)), Some((_, cols))) => rows as f64 * cols as f64,
        _ => 0.0,
    }
}

fn multiply(a: &Value, b: &Value) -> Result<Value, OpError> {
    use Value::*;
    let op = BinOp::Mul;
    Ok(match (a, b) {
        (Num(x), Num(y)) => Num(x * y),
        (Num(s), Vector(v)) | (Vector(v), Num(s)) => Value::vector(&**v * *s),
        (Num(s), Matrix(m)) | (Matrix(m), Num(s)) => Value::matrix(&**m * *s),
        (Num(s), Quat(q)) | (Quat(q), Num(s)) => Quat(Rc::new(**q * *s)),
        (Matrix(m), Vector(v)) => {
            if m.ncols() != v.len() {
                return Err(size_error(op, m.shape(), (v.len(), 1)));
            }
            let r = &**m * &**v;
            if r.len() == 1 {
                Num(r[0])
            } else {
                Value::vector(r)
            }
        }
        (Vector(v), Matrix(m)) => {
            // a column times a row: the outer product
            if m.nrows() != 1 {
                return Err(OpError {
                    help: Some("a vector is a column; v' is its row".into()),
                    ..size_error(op, (v.len(), 1), m.shape())
                });
            }
            matrix_result(col(v) * &**m)
        }
        (Matrix(x), Matrix(y)) => {
            if x.ncols() != y.nrows() {
                return Err(size_error(op, x.shape(), y.shape()));
            }
            matrix_result(&**x * &**y)
        }
        (Rotation(x), Rotation(y)) => Rotation(Rc::new(**x * **y)),
        (Rotation(r), Vector(v)) => match vec3(v) {
            Some(p) => Value::vec3(**r * p),
            None => return Err(size_error(op, (3, 3), (v.len(), 1))),
        },
        (Pose(t), Pose(u)) => Pose(Rc::new(**t * **u)),
        (Pose(t), Rotation(r)) => {
            Pose(Rc::new(**t * nalgebra::IsometryMatrix3::from_parts(nalgebra::Translation3::identity(), **r)))
        }
        (Rotation(r), Pose(t)) => {
            Pose(Rc::new(nalgebra::IsometryMatrix3::from_parts(nalgebra::Translation3::identity(), **r) * **t))
        }
        (Pose(t), Vector(v)) => match vec3(v) {
            Some(p) => Value::vec3(t.transform_point(&p.into()).coords),
            None => {
                return Err(OpError {
                    help: Some("a pose transforms a point [x, y, z]".into()),
                    ..size_error(op, (4, 4), (v.len(), 1))
                })
            }
        },
        (Quat(x), Quat(y)) => Quat(Rc::new(**x * **y)),
        (Quat(q), Vector(v)) => {
            let Some(p) = vec3(v) else {
                return Err(err(
                    "robo::value::size",
                    format!("a quaternion rotates a vector of 3, found one of {}", v.len()),
                ));
            };
            let n = q.norm();
            if (n - 1.0).abs() > 1e-6 {
                return Err(err_help(
                    "robo::value::not_unit",
                    format!("only a unit quaternion rotates a vector; this one has norm {}", format_number(n)),
                    "normalize(q) divides by the norm",
                ));
            }
            Value::vec3(quaternion::rotate(q, &p))
        }
        (DualQuat(x), DualQuat(y)) => DualQuat(Rc::new(**x * **y)),
        (DualQuat(d), Vector(v)) => {
            let Some(p) = vec3(v) else {
                return Err(err(
                    "robo::value::size",
                    format!("a dual quaternion transforms a point of 3, found one of {}", v.len()),
                ));
            };
            if !dual_quaternion::is_unit(d, 1e-6) {
                return Err(err("robo::value::not_unit", "only a unit dual quaternion is a rigid transform"));
            }
            Value::vec3(dual_quaternion::transform_point(d, &p))
        }
        // matrix-like mixed with a plain matrix: as matrices
        (Matrix(_), Rotation(_) | Pose(_)) | (Rotation(_) | Pose(_), Matrix(_)) => {
            let (x, y) = (a.as_dmatrix().unwrap_or_default(), b.as_dmatrix().unwrap_or_default());
            if x.ncols() != y.nrows() {
                return Err(size_error(op, x.shape(), y.shape()));
            }
            matrix_result(x * y)
        }
        _ => return Err(mismatch(op, a, b)),
    })
}

/// Exact equality, used by `==`.
pub fn equal(a: &Value, b: &Value) -> bool {
    use Value::*;
    match (a, b) {
        (Num(x), Num(y)) => x == y,
        (Bool(x), Bool(y)) => x == y,
        (Str(x), Str(y)) => x == y,
        (Vector(x), Vector(y)) => x == y,
        (Quat(x), Quat(y)) => x == y,
        (List(x), List(y)) => x.len() == y.len() && x.iter().zip(y.iter()).all(|(p, q)| equal(p, q)),
        // `[]` is an empty vector; an empty list (no violations, no solutions) equals it
        (List(x), Vector(y)) | (Vector(y), List(x)) => x.is_empty() && y.is_empty(),
        (Range(x), Range(y)) => x == y,
        (Sym(x), Sym(y)) => x == y,
        (Tf(x), Tf(y)) => x == y,
        (Complex(x), Complex(y)) => x == y,
        _ => match (a.as_dmatrix(), b.as_dmatrix()) {
            (Some(x), Some(y)) => x == y,
            _ => false,
        },
    }
}

/// A unary operator.
pub fn unary(op: UnOp, v: &Value) -> Result<Value, OpError> {
    use Value::*;
    match (op, v) {
        (UnOp::Not, Bool(b)) => Ok(Bool(!b)),
        (UnOp::Not, _) => {
            Err(err("robo::type::operator", format!("`not` needs true or false, found {}", v.ty().phrase())))
        }
        (UnOp::Neg, Num(x)) => Ok(Num(-x)),
        (UnOp::Neg, Vector(x)) => Ok(Value::vector(-&**x)),
        (UnOp::Neg, Matrix(x)) => Ok(Value::matrix(-&**x)),
        (UnOp::Neg, Quat(q)) => Ok(Quat(Rc::new(-**q))),
        (UnOp::Neg, DualQuat(d)) => {
            Ok(DualQuat(Rc::new(nalgebra::DualQuaternion::from_real_and_dual(-d.real, -d.dual))))
        }
        (UnOp::Neg, Range(r)) => Ok(Range(Rc::new([-r[1], -r[0]]))),
        (UnOp::Neg, Sym(e)) => Ok(e.map(&|x| x.neg()).into_value()),
        (UnOp::Neg, Tf(g)) => Ok(crate::value::tf_value(g.neg())),
        (UnOp::Neg, Complex(z)) => Ok(Complex(Rc::new(-**z))),
        (UnOp::Neg, _) => Err(err_help(
            "robo::type::operator",
            format!("cannot negate {}", v.ty().phrase()),
            if matches!(v, Pose(_) | Rotation(_)) {
                "inv(…) inverts a pose or rotation"
            } else {
                "`-` negates numbers, vectors, matrices and quaternions"
            },
        )),
    }
}

/// Postfix `'`.
pub fn transpose(v: &Value) -> Result<Value, OpError> {
    match v {
        Value::Num(x) => Ok(Value::Num(*x)),
        Value::Vector(x) => Ok(Value::matrix(DMatrix::from_row_slice(1, x.len(), x.as_slice()))),
        Value::Matrix(m) => {
            let t = m.transpose();
            Ok(if t.ncols() == 1 { Value::vector(t.column(0).into_owned()) } else { Value::matrix(t) })
        }
        Value::Rotation(r) => Ok(Value::Rotation(Rc::new(r.inverse()))),
        Value::Pose(_) => {
            Err(err_help("robo::type::operator", "a pose has no transpose", "inv(T) inverts a pose: [Rᵀ, −Rᵀp; 0, 1]"))
        }
        _ => Err(err("robo::type::operator", format!("cannot transpose {}", v.ty().phrase()))),
    }
}

/// The outcome of `a ≈ b`.
#[derive(Debug)]
pub struct Approx {
    /// Within tolerance.
    pub equal: bool,
    /// The largest difference found.
    pub difference: f64,
    /// Where the largest difference is, e.g. "at [2, 3]".
    pub place: String,
}

/// Compares two values within `tol`: elementwise for numbers, vectors and matrices (rotations and poses
/// as their matrices), quaternions up to sign (q ≡ −q), lists item by item.
pub fn approx(a: &Value, b: &Value, tol: f64) -> Result<Approx, OpError> {
    let d = difference(a, b)?;
    Ok(Approx { equal: d.0 <= tol, difference: d.0, place: d.1 })
}

fn max_diff(x: &[f64], y: &[f64], rows: usize, cols: usize) -> (f64, String) {
    let mut best = (0.0f64, String::new());
    for (k, (p, q)) in x.iter().zip(y.iter()).enumerate() {
        let d = (p - q).abs();
        let d = if d.is_nan() { f64::INFINITY } else { d };
        if d > best.0 || (k == 0 && best.1.is_empty()) {
            let place =
                if cols == 1 { format!("at [{}]", k + 1) } else { format!("at [{}, {}]", k % rows + 1, k / rows + 1) };
            best = (d, place);
        }
    }
    best
}

fn difference(a: &Value, b: &Value) -> Result<(f64, String), OpError> {
    use Value::*;
    match (a, b) {
        (Num(x), Num(y)) => Ok(((x - y).abs(), String::new())),
        // transfer functions by their coefficients (both denominators are monic), numbers as static gains
        (Tf(_), _) | (_, Tf(_)) if tf_of(a).is_some() && tf_of(b).is_some() => {
            let (Some(x), Some(y)) = (tf_of(a), tf_of(b)) else { unreachable!("both checked in the guard") };
            if x.den.len() != y.den.len() || x.num.len() != y.num.len() {
                return Ok((f64::INFINITY, "in the order".to_string()));
            }
            let d = x
                .num
                .iter()
                .zip(&y.num)
                .chain(x.den.iter().zip(&y.den))
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            Ok((d, "in the coefficients".to_string()))
        }
        (Complex(_), Num(_) | Complex(_)) | (Num(_), Complex(_)) => {
            match (crate::value::complex_of(a), crate::value::complex_of(b)) {
                (Some(x), Some(y)) => Ok(((x - y).norm(), String::new())),
                _ => Err(mismatch(BinOp::Eq, a, b)),
            }
        }
        (Bool(x), Bool(y)) => Ok((if x == y { 0.0 } else { f64::INFINITY }, String::new())),
        (Str(x), Str(y)) => Ok((if x == y { 0.0 } else { f64::INFINITY }, String::new())),
        (Vector(x), Vector(y)) => {
            if x.len() != y.len() {
                return Err(err(
                    "robo::value::size",
                    format!("cannot compare vectors of length {} and {}", x.len(), y.len()),
                ));
            }
            Ok(max_diff(x.as_slice(), y.as_slice(), x.len(), 1))
        }
        (Quat(x), Quat(y)) => {
            let plus = (x.coords - y.coords).amax();
            let minus = (x.coords + y.coords).amax();
            Ok((plus.min(minus), String::new()))
        }
        (DualQuat(x), DualQuat(y)) => {
            let plus = (x.real.coords - y.real.coords).amax().max((x.dual.coords - y.dual.coords).amax());
            let minus = (x.real.coords + y.real.coords).amax().max((x.dual.coords + y.dual.coords).amax());
            Ok((plus.min(minus), String::new()))
        }
        (List(x), List(y)) => {
            if x.len() != y.len() {
                return Err(err(
                    "robo::value::size",
                    format!("cannot compare lists of {} and {} items", x.len(), y.len()),
                ));
            }
            let mut best = (0.0, String::new());
            for (i, (p, q)) in x.iter().zip(y.iter()).enumerate() {
                let d = difference(p, q)?;
                if d.0 > best.0 || i == 0 {
                    best = (d.0, format!("in item {} {}", i + 1, d.1).trim_end().to_string());
                }
            }
            Ok(best)
        }
        (Vector(v), m @ (Matrix(_) | Rotation(_) | Pose(_))) | (m @ (Matrix(_) | Rotation(_) | Pose(_)), Vector(v)) => {
            let mm = m.as_dmatrix().unwrap_or_default();
            if mm.len() != v.len() || (mm.nrows() != 1 && mm.ncols() != 1) {
                return Err(err(
                    "robo::type::compare",
                    format!("cannot compare a vector of {} with a {}×{} matrix", v.len(), mm.nrows(), mm.ncols()),
                ));
            }
            Ok(max_diff(mm.as_slice(), v.as_slice(), v.len(), 1))
        }
        _ => match (a.as_dmatrix(), b.as_dmatrix()) {
            (Some(x), Some(y)) => {
                if x.shape() != y.shape() {
                    return Err(err(
                        "robo::value::size",
                        format!(
                            "cannot compare a {}×{} with a {}×{} matrix",
                            x.nrows(),
                            x.ncols(),
                            y.nrows(),
                            y.ncols()
                        ),
                    ));
                }
                Ok(max_diff(x.as_slice(), y.as_slice(), x.nrows(), x.ncols()))
            }
            _ => {
                Err(err("robo::type::compare", format!("cannot compare {} with {}", a.ty().phrase(), b.ty().phrase())))
            }
        },
    }
}

fn sym_shape(v: &SymValue) -> (usize, usize) {
    match v {
        SymValue::Scalar(_) => (1, 1),
        SymValue::Matrix(m) => (m.rows, m.cols),
    }
}

/// The largest number of term products one symbolic operation may form (a power: over all its factors), and
/// of terms a power may have: far beyond the course's derivations, and each well under a second.
const SYM_TERMS: f64 = 2e5;
const SYM_POWER_TERMS: f64 = 1e4;

/// Arithmetic with a symbolic operand: `+ − * /` and whole powers, on expressions and matrices of them.
fn sym_binary(op: BinOp, a: &Value, b: &Value) -> Result<Value, OpError> {
    if matches!(op, BinOp::Eq | BinOp::Ne) {
        let eq = match (SymValue::from_value(a), SymValue::from_value(b)) {
            (Some(x), Some(y)) => x == y,
            _ => false,
        };
        return Ok(Value::Bool(if op == BinOp::Eq { eq } else { !eq }));
    }
    let (Some(x), Some(y)) = (SymValue::from_value(a), SymValue::from_value(b)) else {
        return Err(mismatch(op, a, b));
    };
    let sym_err = |e: robo_engine::symbolic::SymError| {
        err_help(
            "robo::sym::unsupported",
            e.to_string(),
            "symbolic expressions are polynomials in symbols, sines, cosines and exponentials",
        )
    };
    use SymValue::{Matrix as M, Scalar as S};
    // a product has up to |p|·|q| terms: refuse what would not fit in memory or time
    let terms = |v: &SymValue| match v {
        S(e) => e.len(),
        M(m) => m.data.iter().map(Expr::len).max().unwrap_or(0),
    };
    let inner = match (&x, &y) {
        (M(p), M(_)) => p.cols.max(1),
        _ => 1,
    };
    let big = |work: f64| {
        err_help(
            "robo::sym::size",
            format!("this would form up to {work:.0} terms"),
            "expand smaller pieces, or substitute numbers for some symbols first with subs(…)",
        )
    };
    if op == BinOp::Mul && (terms(&x) as f64) * (terms(&y) as f64) * inner as f64 > SYM_TERMS {
        return Err(big((terms(&x) as f64) * (terms(&y) as f64) * inner as f64));
    }
    if op == BinOp::Pow {
        if let (S(p), S(k)) = (&x, &y) {
            let k = k.as_number().unwrap_or(0.0).clamp(0.0, 64.0);
            // the terms of (a₁ + … + aₙ)^k: at most C(n + k − 1, k)
            let n = p.len() as f64;
            let bound = (1..=k as u32).fold(1.0f64, |b, i| b * (n - 1.0 + f64::from(i)) / f64::from(i));
            // each of the k factors multiplies up to `bound` terms by n
            if bound > SYM_POWER_TERMS || bound * n * k > SYM_TERMS {
                return Err(big(bound));
            }
        }
    }
    let out = match (op, &x, &y) {
        (BinOp::Add, S(p), S(q)) => S(p.add(q)),
        (BinOp::Sub, S(p), S(q)) => S(p.sub(q)),
        (BinOp::Add | BinOp::Sub, M(p), M(q)) => {
            let s = if op == BinOp::Add { 1.0 } else { -1.0 };
            M(p.zip(q, |u, v| u.add(&v.scale(s))).ok_or_else(|| size_error(op, sym_shape(&x), sym_shape(&y)))?)
        }
        (BinOp::Mul, S(p), S(q)) => S(p.mul(q)),
        (BinOp::Mul, S(k), M(m)) | (BinOp::Mul, M(m), S(k)) => M(m.map(|e| e.mul(k))),
        (BinOp::Mul, M(p), M(q)) => {
            // a pose times a point: the homogeneous transform of [x, y, z]
            if (p.rows, p.cols, q.rows, q.cols) == (4, 4, 3, 1) {
                let mut h = q.data.clone();
                h.push(Expr::num(1.0));
                let r = p.mul(&SymMatrix { rows: 4, cols: 1, data: h }).expect("4×4 times 4×1");
                M(SymMatrix { rows: 3, cols: 1, data: r.data[..3].to_vec() })
            } else {
                M(p.mul(q).ok_or_else(|| size_error(op, sym_shape(&x), sym_shape(&y)))?)
            }
        }
        (BinOp::Div, S(p), S(q)) => S(p.div(q).map_err(sym_err)?),
        (BinOp::Div, M(m), S(q)) => {
            let d =
                q.as_number().filter(|d| *d != 0.0).ok_or_else(|| sym_err(robo_engine::symbolic::SymError::Divide))?;
            M(m.map(|e| e.scale(1.0 / d)))
        }
        (BinOp::Pow, base, S(k)) => {
            let k = k.as_number().filter(|k| k.fract() == 0.0 && *k >= 0.0 && *k <= 64.0);
            let Some(k) = k else { return Err(sym_err(robo_engine::symbolic::SymError::Power)) };
            match base {
                S(p) => S(p.powi(k as u32)),
                M(m) if m.rows == m.cols => {
                    let mut r = SymMatrix::identity(m.rows);
                    for _ in 0..k as u32 {
                        r = r.mul(m).expect("square");
                    }
                    M(r)
                }
                M(_) => return Err(err("robo::type::operator", "only a square matrix has powers")),
            }
        }
        _ => {
            return Err(mismatch(op, a, b));
        }
    };
    Ok(out.into_value())
}

/// The block-diagram algebra: `+` parallel, `*` series, `/` and whole powers.
fn tf_binary(op: BinOp, a: &Value, b: &Value) -> Result<Value, OpError> {
    let (Some(x), Some(y)) = (tf_of(a), tf_of(b)) else {
        return Err(OpError {
            help: Some("transfer functions combine with numbers and each other: + (parallel), * (series), /, ^".into()),
            ..mismatch(op, a, b)
        });
    };
    let tf_err = |e: robo_engine::control::tf::TfError| {
        let (message, help) = crate::value::tf_error_text(&e);
        err_help("robo::tf::invalid", message, help)
    };
    let out = match op {
        BinOp::Eq | BinOp::Ne => return Ok(Value::Bool((x == y) == (op == BinOp::Eq))),
        BinOp::Add => x.add(&y),
        BinOp::Sub => x.add(&y.neg()),
        BinOp::Mul => x.mul(&y),
        BinOp::Div => {
            if y.num.iter().all(|c| *c == 0.0) {
                return Err(err("robo::math::division_by_zero", "division by a zero transfer function"));
            }
            x.div(&y).map_err(tf_err)?
        }
        BinOp::Pow => match y.as_gain() {
            Some(k) if k.fract() == 0.0 && k.abs() <= 64.0 && !matches!(b, Value::Tf(_)) => {
                if k < 0.0 && x.num.iter().all(|c| *c == 0.0) {
                    return Err(err("robo::math::division_by_zero", "a negative power of a zero transfer function"));
                }
                x.powi(k as i32).map_err(tf_err)?
            }
            _ => return Err(err("robo::type::operator", "a transfer function takes whole powers: G^2, s^-1")),
        },
        _ => {
            return Err(mismatch(op, a, b));
        }
    };
    Ok(crate::value::tf_value(out))
}

/// Arithmetic on complex numbers (and real ones with them).
fn complex_binary(op: BinOp, a: &Value, b: &Value) -> Result<Value, OpError> {
    let (Some(x), Some(y)) = (crate::value::complex_of(a), crate::value::complex_of(b)) else {
        return Err(mismatch(op, a, b));
    };
    let z = match op {
        BinOp::Eq | BinOp::Ne => return Ok(Value::Bool((x == y) == (op == BinOp::Eq))),
        BinOp::Add => x + y,
        BinOp::Sub => x - y,
        BinOp::Mul => x * y,
        BinOp::Div if y.norm() == 0.0 => return Err(err("robo::math::division_by_zero", "division by zero")),
        BinOp::Div => x / y,
        BinOp::Pow if y.im == 0.0 && y.re.fract() == 0.0 && y.re.abs() <= 1024.0 => x.powi(y.re as i32),
        _ => {
            return Err(mismatch(op, a, b));
        }
    };
    Ok(crate::value::complex_value(z))
}
