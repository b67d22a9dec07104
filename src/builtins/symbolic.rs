//! Builtins for symbolic derivations: symbols, substitution, derivatives, printing in a notation, the
//! symbolic forms of `fk`, `jacobian` and `dh_matrix`, and `lagrange`.

use std::rc::Rc;

use super::{keywords, opt, p, ret, Builtin, Call, PTy, RET_ANY};
use crate::diag::{did_you_mean, Diag};
use crate::value::{SymValue, Type, Value};
use robo_engine::symbolic::print::Notation;
use robo_engine::symbolic::{Expr, SymError, SymMatrix};

/// A symbolic error at argument `i`.
pub fn sym_error(c: &Call, i: usize, e: SymError) -> Diag {
    c.error_at(i, "robo::sym::unsupported", e.to_string(), "here").with_help(
        "symbolic expressions are polynomials in symbols, sines and cosines of sums of symbols, and exponentials",
    )
}

/// Argument `i` as a symbolic value (numbers, vectors and matrices count as constant ones).
pub fn as_sym(c: &Call, i: usize) -> Result<SymValue, Diag> {
    let v = c.value(i)?;
    SymValue::from_value(v).ok_or_else(|| c.type_error(i, v))
}

fn is_identifier(s: &str) -> bool {
    let mut ch = s.chars();
    ch.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_') && ch.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn sym_fn(c: &mut Call) -> Result<Value, Diag> {
    let name = c.str(0)?;
    if !is_identifier(&name) {
        return Err(c
            .error_at(0, "robo::sym::name", format!("`{name}` is not a symbol name"), "not a name")
            .with_help(
                "a symbol is named like a variable: a letter, then letters, digits or _ (\"l1\", \"m2\", \"theta\")",
            ));
    }
    Ok(Value::Sym(Rc::new(SymValue::Scalar(Expr::sym(&name)))))
}

/// The numbers to substitute, by symbol: keyword arguments `l1: 0.5`, and `q: [..]`, `qd: [..]`, `qdd: [..]`
/// for the joint vectors when the expression has no symbol of that name.
/// Numbers and expressions to put in for symbols, by name.
type Substitutions = (Vec<(String, f64)>, Vec<(String, Expr)>);

fn substitutions(c: &Call, symbols: &[Rc<str>]) -> Result<Substitutions, Diag> {
    let mut numbers: Vec<(String, f64)> = Vec::new();
    let mut exprs: Vec<(String, Expr)> = Vec::new();
    let known = |n: &str| symbols.iter().any(|s| &**s == n);
    for (name, v, span) in &c.named {
        let unknown = || {
            let names: Vec<&str> = symbols.iter().map(|s| &**s).collect();
            let mut d = Diag::error(
                "robo::sym::unknown",
                format!("`{name}` is not a symbol of this expression"),
                *span,
                "no such symbol",
            );
            d = match did_you_mean(name, names.iter().copied()) {
                Some(s) => d.with_help(format!("did you mean `{s}`? Its symbols: {}", names.join(", "))),
                None if names.is_empty() => d.with_help("the expression has no symbols left"),
                None => d.with_help(format!("its symbols: {}", names.join(", "))),
            };
            d
        };
        if numbers.iter().any(|(n, _)| n == &**name) || exprs.iter().any(|(n, _)| n == &**name) {
            return Err(Diag::error("robo::call::duplicate", format!("`{name}` is given twice"), *span, "again"));
        }
        match v {
            Value::Num(x) | Value::Angle(x) if known(name) => numbers.push((name.to_string(), *x)),
            Value::Sym(s) if known(name) => match &**s {
                SymValue::Scalar(e) => exprs.push((name.to_string(), e.clone())),
                SymValue::Matrix(_) => {
                    return Err(Diag::error(
                        "robo::type::subs",
                        format!("`{name}` stands for one value, found a symbolic matrix"),
                        *span,
                        "not one value",
                    ))
                }
            },
            Value::Vector(q) | Value::Angles(q) if !known(name) && matches!(&**name, "q" | "qd" | "qdd") => {
                for (k, x) in q.iter().enumerate() {
                    numbers.push((format!("{name}{}", k + 1), *x));
                }
            }
            // a joint's value may be given whether or not this entry depends on it
            Value::Num(_) | Value::Angle(_) if robo_engine::symbolic::print::joint_derivative(name).is_some() => {}
            _ if !known(name) => return Err(unknown()),
            other => {
                return Err(Diag::error(
                    "robo::type::subs",
                    format!("`{name}` stands for a number or an expression, found {}", other.ty().phrase()),
                    *span,
                    "not a number",
                ))
            }
        }
    }
    Ok((numbers, exprs))
}

fn subs_fn(c: &mut Call) -> Result<Value, Diag> {
    let e = as_sym(c, 0)?;
    let symbols = e.symbols();
    let (numbers, exprs) = substitutions(c, &symbols)?;
    let value = |s: &str| numbers.iter().find(|(n, _)| n == s).map(|(_, x)| *x);
    let mut out = e.map(&|x| x.subs(&value));
    for (name, by) in &exprs {
        out = try_map(&out, &|x| x.subs_expr(name, by)).map_err(|err| sym_error(c, 0, err))?;
    }
    Ok(out.into_value())
}

/// Entrywise, stopping at the first error.
fn try_map(v: &SymValue, f: &dyn Fn(&Expr) -> Result<Expr, SymError>) -> Result<SymValue, SymError> {
    Ok(match v {
        SymValue::Scalar(e) => SymValue::Scalar(f(e)?),
        SymValue::Matrix(m) => {
            let data = m.data.iter().map(f).collect::<Result<Vec<_>, _>>()?;
            SymValue::Matrix(SymMatrix { rows: m.rows, cols: m.cols, data })
        }
    })
}

fn diff_fn(c: &mut Call) -> Result<Value, Diag> {
    let e = as_sym(c, 0)?;
    let x: String = match c.value(1)? {
        Value::Str(s) => s.to_string(),
        Value::Sym(s) => match s.scalar().and_then(Expr::as_symbol) {
            Some(name) => name.to_string(),
            None => {
                return Err(c
                    .error_at(
                        1,
                        "robo::sym::variable",
                        "differentiate by one symbol, not an expression",
                        "not a symbol",
                    )
                    .with_help("diff(e, \"q1\") or diff(e, x) with x = sym(\"x\")"))
            }
        },
        other => return Err(c.type_error(1, other)),
    };
    Ok(e.map(&|y| y.diff(&x)).into_value())
}

/// The notation a `format:` argument names.
pub fn notation(c: &Call, i: usize) -> Result<Notation, Diag> {
    Ok(match c.choice(i, &["unicode", "ascii", "latex"], "unicode")? {
        "ascii" => Notation::Ascii,
        "latex" => Notation::Latex,
        _ => Notation::Unicode,
    })
}

fn show_fn(c: &mut Call) -> Result<Value, Diag> {
    let n = notation(c, 1)?;
    let text = match c.value(0)? {
        Value::Lagrange(l) => crate::value::lagrange_text(l, n, 0),
        Value::Tf(g) => crate::value::tf_inline(g, n),
        _ => as_sym(c, 0)?.text(n, 0),
    };
    Ok(Value::Str(Rc::from(text.as_str())))
}

/// `fk(robot)` and `fk(robot, frame: k)`: ⁰Tₙ with the joint variables as symbols.
pub fn fk_symbolic(c: &Call, frame_param: usize) -> Result<Value, Diag> {
    let r = c.robot_any(0)?;
    let ch = r.sym_chain();
    // frame k is the frame after the row of joint k (a general chain has a frame per joint)
    let k = super::kinematics::frame_arg(c, frame_param, ch.n())?.map(|k| {
        if k == 0 || ch.rows.is_empty() {
            k
        } else {
            ch.rows.iter().enumerate().filter(|(_, r)| r.joint.is_some()).nth(k - 1).map_or(0, |x| x.0 + 1)
        }
    });
    let t = ch.fk(k).map_err(|e| sym_error(c, 0, e))?;
    Ok(SymValue::Matrix(t).into_value())
}

/// `jacobian(robot)`: the symbolic 6×n geometric Jacobian.
pub fn jacobian_symbolic(c: &Call) -> Result<Value, Diag> {
    let r = c.robot_any(0)?;
    let ch = r.sym_chain();
    Ok(SymValue::Matrix(ch.jacobian().map_err(|e| sym_error(c, 0, e))?).into_value())
}

/// `dh_matrix(robot, i)`: Aᵢ with row i's variable as a symbol.
pub fn dh_matrix_symbolic(c: &Call) -> Result<Value, Diag> {
    let r = c.robot_any(0)?;
    let i = super::kinematics::dh_row(c, &r)?;
    Ok(SymValue::Matrix(r.sym_chain().link_matrix(i - 1).map_err(|e| sym_error(c, 0, e))?).into_value())
}

fn lagrange_fn(c: &mut Call) -> Result<Value, Diag> {
    let r = c.robot_any(0)?;
    let ch = r.sym_chain();
    if ch.n() > 6 {
        return Err(c
            .error_at(
                0,
                "robo::sym::size",
                format!("`{}` has {} joints: too many for a symbolic derivation", r.robot.name, ch.n()),
                "too long",
            )
            .with_help("Lagrange's equations by hand grow as O(n³) and more; rne and mass_matrix give the numbers"));
    }
    if ch.bodies.iter().all(Option::is_none) {
        return Err(c
            .error_at(0, "robo::dynamics::none", format!("`{}` has no dynamics table", r.robot.name), "no masses")
            .with_help("add `dynamics { | link | mass | com | inertia | … }` to the robot"));
    }
    let l = ch.lagrange().map_err(|e| sym_error(c, 0, e))?;
    Ok(Value::Lagrange(Rc::new(l)))
}

/// The symbolic builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "sym",
        family: "symbolic",
        forms: &[&[p("name", PTy::Str, "the symbol's name: a letter, then letters, digits or _")]],
        returns: ret(Type::Sym),
        summary: "A symbol for derivations: `let l1 = sym(\"l1\")`. Arithmetic, sin, cos and exp on symbols give expressions; a DH or dynamics cell bound to one makes the robot symbolic.",
        example: "let l1 = sym(\"l1\"); let q1 = sym(\"q1\"); l1 * cos(q1)",
        reference: "lecture 2, Denavit-Hartenberg",
        func: sym_fn,
    },
    Builtin {
        name: "subs",
        family: "symbolic",
        forms: &[&[
            p("expr", PTy::Any, "an expression or symbolic matrix"),
            keywords("values", PTy::Any, "symbol: value, each a number or an expression; q: [..], qd: [..], qdd: [..] set q1, q2, … at once"),
        ]],
        returns: RET_ANY,
        summary: "Substitutes values for symbols; a number (or numeric matrix) when none is left.",
        example: "use \"robots/planar2\"; subs(fk(planar2), q1: 30deg, q2: 45deg)",
        reference: "",
        func: subs_fn,
    },
    Builtin {
        name: "diff",
        family: "symbolic",
        forms: &[&[
            p("expr", PTy::Any, "an expression or symbolic matrix"),
            p("x", PTy::Any, "the symbol, by name (\"q1\") or as a symbol value"),
        ]],
        returns: RET_ANY,
        summary: "The partial derivative ∂expr/∂x, entrywise for a matrix.",
        example: "let q1 = sym(\"q1\"); diff(sin(q1)^2, q1)",
        reference: "",
        func: diff_fn,
    },
    Builtin {
        name: "show",
        family: "symbolic",
        forms: &[&[
            p("value", PTy::Any, "an expression, symbolic matrix, equations of motion, transfer function or number"),
            opt("format", PTy::Str, "\"unicode\" (default, c₁₂), \"ascii\" (c12) or \"latex\" (c_{12})"),
        ]],
        returns: ret(Type::Str),
        summary: "The value as text in a notation: Unicode as printed, ASCII, or LaTeX for a report (`set notation latex` prints every expression so).",
        example: "use \"robots/planar2\"; show(fk(planar2), format: \"latex\")",
        reference: "",
        func: show_fn,
    },
    Builtin {
        name: "lagrange",
        family: "symbolic",
        forms: &[&[p("robot", PTy::Robot, "a robot with a DH and a dynamics table (cells may be symbols)")]],
        returns: ret(Type::Lagrange),
        summary: "The equations of motion by Lagrange: T, V, L = T − V and τᵢ = d/dt ∂L/∂q̇ᵢ − ∂L/∂qᵢ in q, q̇ (qd1, …) and q̈ (qdd1, …); fields .T .V .L .tau .M .C .g with τ = M q̈ + C q̇ + g. Rigid bodies only: motor inertia and friction are not in it.",
        example: "use \"robots/planar2\"; robot arm from planar2 { dynamics { | link | mass | com | inertia | \n | 1 | 1kg | [-0.5, 0, 0] | [0.05, 0.05, 0.1, 0, 0, 0] |\n | 2 | 1kg | [-0.4, 0, 0] | [0.03, 0.03, 0.05, 0, 0, 0] | } }; lagrange(arm).M",
        reference: "lecture 4, Methode nach Lagrange",
        func: lagrange_fn,
    },
];
