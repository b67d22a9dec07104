//! Symbolic values: an expression, or a matrix (a column is a vector) of expressions; and the Lagrange
//! equations of a chain with their parts.

use std::rc::Rc;

use nalgebra::DMatrix;

use super::Value;
use robo_engine::symbolic::print::{self as sprint, Notation};
use robo_engine::symbolic::{Expr, Lagrange, SymMatrix};

/// A symbolic expression or matrix.
#[derive(Clone, Debug, PartialEq)]
pub enum SymValue {
    /// One expression.
    Scalar(Expr),
    /// A matrix of expressions; a vector is a one-column matrix.
    Matrix(SymMatrix),
}

/// The fields of `lagrange(robot)`.
pub const LAGRANGE_FIELDS: &[&str] = &["T", "V", "L", "tau", "M", "C", "g", "q"];

impl SymValue {
    /// A value as a symbolic one: numbers, vectors (one column), matrices, rotations and poses (4×4) are
    /// constant ones; `None` for other kinds.
    pub fn from_value(v: &Value) -> Option<SymValue> {
        Some(match v {
            Value::Sym(s) => (**s).clone(),
            Value::Num(x) | Value::Angle(x) => SymValue::Scalar(Expr::num(*x)),
            Value::Vector(x) | Value::Angles(x) => {
                SymValue::Matrix(SymMatrix { rows: x.len(), cols: 1, data: x.iter().map(|v| Expr::num(*v)).collect() })
            }
            other => {
                let m = other.as_dmatrix()?;
                SymValue::Matrix(SymMatrix::from_fn(m.nrows(), m.ncols(), |i, j| Expr::num(m[(i, j)])))
            }
        })
    }

    /// The expression, when this is one (not a matrix).
    pub fn scalar(&self) -> Option<&Expr> {
        match self {
            SymValue::Scalar(e) => Some(e),
            SymValue::Matrix(_) => None,
        }
    }

    /// As a value: a number when no symbol is left, a numeric matrix when no entry has one.
    pub fn into_value(self) -> Value {
        match self {
            SymValue::Scalar(e) => match e.as_number() {
                Some(x) => Value::Num(x),
                None => Value::Sym(Rc::new(SymValue::Scalar(e))),
            },
            SymValue::Matrix(m) => {
                let numbers: Option<Vec<f64>> = m.data.iter().map(Expr::as_number).collect();
                match numbers {
                    Some(x) if m.cols == 1 => Value::vector(nalgebra::DVector::from_vec(x)),
                    Some(x) => Value::matrix(DMatrix::from_row_slice(m.rows, m.cols, &x)),
                    None => Value::Sym(Rc::new(SymValue::Matrix(m))),
                }
            }
        }
    }

    /// Every symbol in it, sorted.
    pub fn symbols(&self) -> Vec<Rc<str>> {
        let mut out: Vec<Rc<str>> = match self {
            SymValue::Scalar(e) => e.symbols(),
            SymValue::Matrix(m) => m.data.iter().flat_map(Expr::symbols).collect(),
        };
        out.sort();
        out.dedup();
        out
    }

    /// Entrywise.
    pub fn map(&self, f: &dyn Fn(&Expr) -> Expr) -> SymValue {
        match self {
            SymValue::Scalar(e) => SymValue::Scalar(f(e)),
            SymValue::Matrix(m) => SymValue::Matrix(m.map(f)),
        }
    }

    /// Printed in a notation: one line for an expression, aligned rows for a matrix (LaTeX: a bmatrix).
    pub fn text(&self, notation: Notation, indent: usize) -> String {
        match self {
            SymValue::Scalar(e) => sprint::collected(e, &is_rate, notation),
            SymValue::Matrix(m) => matrix_text(m, notation, indent),
        }
    }
}

/// Rows of strings, columns aligned (by characters; combining marks take no column).
pub fn matrix_text(m: &SymMatrix, notation: Notation, indent: usize) -> String {
    let cells: Vec<String> = m.data.iter().map(|e| sprint::collected(e, &is_rate, notation)).collect();
    if notation == Notation::Latex {
        let rows: Vec<String> = (0..m.rows).map(|r| cells[r * m.cols..(r + 1) * m.cols].join(" & ")).collect();
        return format!("\\begin{{bmatrix}} {} \\end{{bmatrix}}", rows.join(" \\\\ "));
    }
    let width = |s: &str| s.chars().filter(|c| !('\u{300}'..='\u{36f}').contains(c)).count();
    let widths: Vec<usize> =
        (0..m.cols).map(|c| (0..m.rows).map(|r| width(&cells[r * m.cols + c])).max().unwrap_or(0)).collect();
    let pad = " ".repeat(indent + 2);
    let mut out = format!("symbolic {}×{}", m.rows, m.cols);
    for r in 0..m.rows {
        out.push('\n');
        out.push_str(&pad);
        for c in 0..m.cols {
            let s = &cells[r * m.cols + c];
            if c > 0 {
                out.push_str("   ");
            }
            out.push_str(s);
            if c + 1 < m.cols {
                out.push_str(&" ".repeat(widths[c] - width(s)));
            }
        }
    }
    out
}

/// Whether a name is a velocity or acceleration of a joint (`qd1`, `qdd2`): what τ is collected by.
fn is_rate(n: &str) -> bool {
    matches!(sprint::joint_derivative(n), Some(1 | 2))
}

/// The Lagrange derivation, printed as the lecture sets it up.
pub fn lagrange_text(l: &Lagrange, notation: Notation, indent: usize) -> String {
    let pad = " ".repeat(indent + 2);
    let mut out = format!("equations of motion of {} joints (Lagrange)", l.tau.len());
    out.push_str(&format!("\n{pad}T = {}", sprint::collected(&l.kinetic, &is_rate, notation)));
    out.push_str(&format!("\n{pad}V = {}", sprint::to_string(&l.potential, notation)));
    for (i, t) in l.tau.iter().enumerate() {
        let tau = match notation {
            Notation::Ascii => format!("tau{}", i + 1),
            Notation::Unicode => sprint::name(&format!("tau{}", i + 1), notation),
            Notation::Latex => format!("\\tau_{{{}}}", i + 1),
        };
        out.push_str(&format!("\n{pad}{tau} = {}", sprint::collected(t, &is_rate, notation)));
    }
    out
}

/// A field of `lagrange(robot)`.
pub fn lagrange_field(l: &Lagrange, f: &str) -> Option<Value> {
    let column = |v: &[Expr]| SymValue::Matrix(SymMatrix { rows: v.len(), cols: 1, data: v.to_vec() }).into_value();
    Some(match f {
        "T" => SymValue::Scalar(l.kinetic.clone()).into_value(),
        "V" => SymValue::Scalar(l.potential.clone()).into_value(),
        "L" => SymValue::Scalar(l.lagrangian.clone()).into_value(),
        "tau" => column(&l.tau),
        "M" => SymValue::Matrix(l.m.clone()).into_value(),
        "C" => SymValue::Matrix(l.c.clone()).into_value(),
        "g" => column(&l.g),
        "q" => Value::list(l.q.iter().map(|n| Value::Str(Rc::from(n.as_str()))).collect()),
        _ => return None,
    })
}
