//! Scalar maths, elementwise on vectors and matrices: trigonometry, roots, exponentials, rounding, min/max/sum.

use nalgebra::DVector;

use super::{opt, p, pd, ret, ret_angle, Builtin, Call, PTy, Returns, RET_ANY};
use crate::diag::Diag;
use crate::syntax::units::Dim;
use crate::value::{format_number, Type, Value};

/// A domain test and its description, such as "values ≥ 0".
type Domain = Option<(fn(f64) -> bool, &'static str)>;

/// Applies `f` elementwise; `domain` rejects inputs outside it with a message.
fn map(c: &mut Call, f: fn(f64) -> f64, domain: Domain) -> Result<Value, Diag> {
    let check = |x: f64| -> Result<f64, Diag> {
        if let Some((ok, what)) = domain {
            if !ok(x) {
                return Err(c.error_at(
                    0,
                    "robo::math::domain",
                    format!("`{}` is defined for {what}, got {}", c.builtin.name, format_number(x)),
                    "outside the domain",
                ));
            }
        }
        Ok(f(x))
    };
    match c.value(0)? {
        Value::Num(x) => Ok(Value::Num(check(*x)?)),
        Value::Vector(v) => {
            let mut out = DVector::zeros(v.len());
            for (o, x) in out.iter_mut().zip(v.iter()) {
                *o = check(*x)?;
            }
            Ok(Value::vector(out))
        }
        Value::Matrix(m) => {
            let mut out = (**m).clone();
            for x in out.iter_mut() {
                *x = check(*x)?;
            }
            Ok(Value::matrix(out))
        }
        Value::Sym(s) => {
            let f: fn(
                &robo_engine::symbolic::Expr,
            ) -> Result<robo_engine::symbolic::Expr, robo_engine::symbolic::SymError> = match c.builtin.name {
                "sin" => |e| e.sin(),
                "cos" => |e| e.cos(),
                "exp" => |e| e.exp(),
                _ => {
                    return Err(c
                        .error_at(
                            0,
                            "robo::sym::unsupported",
                            format!("`{}` of a symbolic expression has no closed form here", c.builtin.name),
                            "symbolic",
                        )
                        .with_help("symbolic expressions take +, −, *, / by numbers, whole powers, sin, cos and exp"))
                }
            };
            let crate::value::SymValue::Scalar(e) = &**s else {
                return Err(c.error_at(
                    0,
                    "robo::sym::unsupported",
                    format!("`{}` of a symbolic matrix", c.builtin.name),
                    "a matrix",
                ));
            };
            let r = f(e).map_err(|err| super::symbolic::sym_error(c, 0, err))?;
            Ok(crate::value::SymValue::Scalar(r).into_value())
        }
        v => Err(c.type_error(0, v)),
    }
}

/// [`map`] of one number, as a fast entry (`None` outside the domain: the general path reports it).
fn map_number(args: &[&Value], f: fn(f64) -> f64, domain: Domain) -> Option<Value> {
    let [x] = args else { return None };
    let x = super::fast_num(x)?;
    domain.is_none_or(|(ok, _)| ok(x)).then(|| Value::Num(f(x)))
}

/// An elementwise builtin and its fast entry for one number.
macro_rules! elementwise {
    ($fname:ident, $fast:ident, $f:expr, $domain:expr) => {
        fn $fname(c: &mut Call) -> Result<Value, Diag> {
            map(c, $f, $domain)
        }
        fn $fast(args: &[&Value]) -> Option<Value> {
            map_number(args, $f, $domain)
        }
    };
}

elementwise!(sin, sin_fast, f64::sin, None);
elementwise!(cos, cos_fast, f64::cos, None);
elementwise!(tan, tan_fast, f64::tan, Some((|x: f64| x.cos().abs() > 1e-15, "angles other than ±90°")));
elementwise!(asin, asin_fast, f64::asin, Some((|x: f64| (-1.0..=1.0).contains(&x), "values in [-1, 1]")));
elementwise!(acos, acos_fast, f64::acos, Some((|x: f64| (-1.0..=1.0).contains(&x), "values in [-1, 1]")));
elementwise!(atan, atan_fast, f64::atan, None);
elementwise!(sqrt, sqrt_fast, f64::sqrt, Some((|x: f64| x >= 0.0, "values ≥ 0")));
elementwise!(abs, abs_fast, f64::abs, None);
elementwise!(exp, exp_fast, f64::exp, Some((|x: f64| x < 709.0, "values below 709 (larger overflow)")));
elementwise!(log, log_fast, f64::ln, Some((|x: f64| x > 0.0, "values > 0")));
elementwise!(floor, floor_fast, f64::floor, None);
elementwise!(ceil, ceil_fast, f64::ceil, None);
elementwise!(to_deg, to_deg_fast, f64::to_degrees, None);
elementwise!(to_rad, to_rad_fast, f64::to_radians, None);

fn atan2_fast(args: &[&Value]) -> Option<Value> {
    let [y, x] = args else { return None };
    Some(Value::Num(super::fast_num(y)?.atan2(super::fast_num(x)?)))
}

/// The fast entries of the maths builtins (see [`super::FastFn`]).
pub static FAST: &[(&str, super::FastFn)] = &[
    ("sin", sin_fast),
    ("cos", cos_fast),
    ("tan", tan_fast),
    ("asin", asin_fast),
    ("acos", acos_fast),
    ("atan", atan_fast),
    ("sqrt", sqrt_fast),
    ("abs", abs_fast),
    ("exp", exp_fast),
    ("log", log_fast),
    ("floor", floor_fast),
    ("ceil", ceil_fast),
    ("to_deg", to_deg_fast),
    ("to_rad", to_rad_fast),
    ("atan2", atan2_fast),
];

fn round(c: &mut Call) -> Result<Value, Diag> {
    if !c.has(1) {
        return map(c, f64::round, None);
    }
    let digits = c.int(1, 0)? as i32;
    let scale = 10f64.powi(digits);
    let v = c.value(0)?.clone();
    let r = |x: f64| (x * scale).round() / scale;
    Ok(match v {
        Value::Num(x) => Value::Num(r(x)),
        Value::Vector(x) => Value::vector(x.map(r)),
        Value::Matrix(m) => Value::matrix(m.map(r)),
        other => return Err(c.type_error(0, &other)),
    })
}

fn atan2(c: &mut Call) -> Result<Value, Diag> {
    let (y, x) = (c.num(0)?, c.num(1)?);
    Ok(Value::Num(y.atan2(x)))
}

fn numbers(c: &Call) -> Result<Vec<f64>, Diag> {
    if c.rest.len() == 1 {
        return match &c.rest[0].0 {
            Value::Vector(v) if !v.is_empty() => Ok(v.iter().copied().collect()),
            Value::Vector(_) => Err(Diag::error(
                "robo::value::empty",
                format!("`{}` of an empty vector", c.builtin.name),
                c.rest[0].1,
                "empty",
            )),
            Value::Num(x) => Ok(vec![*x]),
            Value::Matrix(m) => Ok(m.iter().copied().collect()),
            v => Err(Diag::error(
                "robo::type::argument",
                format!("`{}` takes numbers or one vector, found {}", c.builtin.name, v.ty().phrase()),
                c.rest[0].1,
                "here",
            )),
        };
    }
    c.rest
        .iter()
        .map(|(v, span)| match v {
            Value::Num(x) => Ok(*x),
            other => Err(Diag::error(
                "robo::type::argument",
                format!("`{}` takes numbers or one vector, found {}", c.builtin.name, other.ty().phrase()),
                *span,
                "here",
            )),
        })
        .collect()
}

fn min(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Num(numbers(c)?.into_iter().fold(f64::INFINITY, f64::min)))
}
fn max(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Num(numbers(c)?.into_iter().fold(f64::NEG_INFINITY, f64::max)))
}
fn sum(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Num(match c.value(0)? {
        Value::Num(x) => *x,
        Value::Vector(v) => v.sum(),
        Value::Matrix(m) => m.sum(),
        v => return Err(c.type_error(0, v)),
    }))
}

const fn elem(
    name: &'static str,
    summary: &'static str,
    example: &'static str,
    returns: Returns,
    func: super::BuiltinFn,
) -> Builtin {
    Builtin { name, family: "math", forms: ELEM_FORMS, returns, summary, example, reference: "", func }
}

const fn trig(name: &'static str, summary: &'static str, example: &'static str, func: super::BuiltinFn) -> Builtin {
    Builtin { name, family: "math", forms: TRIG_FORMS, returns: RET_ANY, summary, example, reference: "", func }
}

const ELEM_FORMS: &[&[super::Param]] = &[&[p("x", PTy::Numeric, "a number, or a vector or matrix (elementwise)")]];
const TRIG_FORMS: &[&[super::Param]] =
    &[&[pd("x", PTy::Numeric, Dim::Angle, "an angle (or a vector or matrix of them)")]];

const NUM_OR_SAME: Returns = RET_ANY;
/// A number or the same shape, in the unit of the argument (an angle stays an angle).
const SAME_UNIT: Returns = super::ret_like_args(None);

/// The maths builtins.
pub static BUILTINS: &[Builtin] = &[
    trig("sin", "The sine of an angle in radians.", "sin(30deg)", sin),
    trig("cos", "The cosine of an angle in radians.", "cos(60deg)", cos),
    trig("tan", "The tangent of an angle in radians.", "tan(45deg)", tan),
    elem("asin", "The arcsine in [−π/2, π/2] (radians).", "asin(0.5)", ret_angle_any(), asin),
    elem("acos", "The arccosine in [0, π] (radians).", "acos(0.5)", ret_angle_any(), acos),
    elem("atan", "The arctangent in (−π/2, π/2) (radians).", "atan(1)", ret_angle_any(), atan),
    Builtin {
        name: "atan2",
        family: "math",
        forms: &[&[p("y", PTy::Num, "the y (sine) part"), p("x", PTy::Num, "the x (cosine) part")]],
        returns: ret_angle(Type::Num),
        summary: "The angle of the point (x, y) in (−π, π], quadrant-correct. Note the order: y first.",
        example: "atan2(1, -1)",
        reference: "",
        func: atan2,
    },
    elem("sqrt", "The square root (of values ≥ 0).", "sqrt(2)", NUM_OR_SAME, sqrt),
    elem("abs", "The absolute value.", "abs(-3)", SAME_UNIT, abs),
    elem("exp", "e to the power x.", "exp(1)", NUM_OR_SAME, exp),
    elem("log", "The natural logarithm (of values > 0).", "log(10)", NUM_OR_SAME, log),
    elem("floor", "Rounds down to a whole number.", "floor(2.7)", SAME_UNIT, floor),
    elem("ceil", "Rounds up to a whole number.", "ceil(2.1)", SAME_UNIT, ceil),
    elem("to_deg", "Radians to a plain number of degrees (to_deg(pi) = 180).", "to_deg(pi / 4)", NUM_OR_SAME, to_deg),
    elem(
        "to_rad",
        "A plain number of degrees to radians (to_rad(180) = π); same as the unit `deg`.",
        "to_rad(90)",
        ret_angle_any(),
        to_rad,
    ),
    Builtin {
        name: "round",
        family: "math",
        forms: &[&[
            p("x", PTy::Numeric, "a number, vector or matrix"),
            opt("digits", PTy::Int, "decimal places, default 0"),
        ]],
        returns: SAME_UNIT,
        summary: "Rounds to the nearest whole number, or to `digits` decimal places.",
        example: "round(pi, 2)",
        reference: "",
        func: round,
    },
    Builtin {
        name: "min",
        family: "math",
        forms: &[&[super::var("x", PTy::Any, "numbers, or one vector")]],
        returns: super::ret_like_args(Some(Type::Num)),
        summary: "The smallest of several numbers or of a vector's entries.",
        example: "min([3, 1, 2])",
        reference: "",
        func: min,
    },
    Builtin {
        name: "max",
        family: "math",
        forms: &[&[super::var("x", PTy::Any, "numbers, or one vector")]],
        returns: super::ret_like_args(Some(Type::Num)),
        summary: "The largest of several numbers or of a vector's entries.",
        example: "max(3, 1, 2)",
        reference: "",
        func: max,
    },
    Builtin {
        name: "sum",
        family: "math",
        forms: &[&[p("x", PTy::Numeric, "a vector or matrix")]],
        returns: ret(Type::Num),
        summary: "The sum of all entries.",
        example: "sum([1, 2, 3])",
        reference: "",
        func: sum,
    },
];

const fn ret_angle_any() -> Returns {
    Returns { ty: None, angle: true, keeps_angle: false }
}
