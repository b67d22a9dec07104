//! List literals (vector, matrix or list), 1-based indexing and slicing, and fields such as `T.p`.

use std::rc::Rc;

use nalgebra::{DMatrix, DVector};

use crate::diag::{did_you_mean, Diag};
use crate::syntax::{Expr, Ident, Span};
use crate::value::{format_number, SymValue, Value};
use robo_engine::symbolic::SymMatrix;

/// `[…]`: numbers make a vector, equal-length vectors make a matrix of rows, anything else a list.
pub fn list_value(values: Vec<Value>, exprs: &[Expr]) -> Result<Value, Diag> {
    if values.iter().all(|v| matches!(v, Value::Num(_))) {
        return Ok(Value::vector(DVector::from_iterator(
            values.len(),
            values.iter().map(|v| if let Value::Num(x) = v { *x } else { 0.0 }),
        )));
    }
    if values.iter().all(|v| matches!(v, Value::Vector(_))) {
        let rows: Vec<&DVector<f64>> =
            values.iter().filter_map(|v| if let Value::Vector(x) = v { Some(&**x) } else { None }).collect();
        let n = rows[0].len();
        same_lengths(&rows.iter().map(|r| r.len()).collect::<Vec<_>>(), exprs)?;
        return Ok(Value::matrix(DMatrix::from_fn(rows.len(), n, |i, j| rows[i][j])));
    }
    if let Some(v) = symbolic_list(&values, exprs)? {
        return Ok(v);
    }
    Ok(Value::list(values))
}

/// `[l1, 0, 0]` with a symbol in it: a symbolic vector; rows of such vectors: a symbolic matrix.
fn symbolic_list(values: &[Value], exprs: &[Expr]) -> Result<Option<Value>, Diag> {
    use robo_engine::symbolic::Expr as E;
    if !values.iter().any(|v| matches!(v, Value::Sym(_))) {
        return Ok(None);
    }
    let scalar = |v: &Value| match v {
        Value::Num(x) => Some(E::num(*x)),
        Value::Sym(s) => s.scalar().cloned(),
        _ => None,
    };
    if let Some(data) = values.iter().map(scalar).collect::<Option<Vec<E>>>() {
        return Ok(Some(Value::Sym(std::rc::Rc::new(SymValue::Matrix(SymMatrix { rows: data.len(), cols: 1, data })))));
    }
    let column = |v: &Value| -> Option<Vec<E>> {
        match v {
            Value::Vector(x) => Some(x.iter().map(|x| E::num(*x)).collect()),
            Value::Sym(s) => match &**s {
                SymValue::Matrix(m) if m.cols == 1 => Some(m.data.clone()),
                _ => None,
            },
            _ => None,
        }
    };
    let Some(rows) = values.iter().map(column).collect::<Option<Vec<Vec<E>>>>() else {
        return Ok(None);
    };
    let n = rows[0].len();
    same_lengths(&rows.iter().map(Vec::len).collect::<Vec<_>>(), exprs)?;
    let m = SymMatrix::from_fn(rows.len(), n, |i, j| rows[i][j].clone());
    Ok(Some(Value::Sym(std::rc::Rc::new(SymValue::Matrix(m)))))
}

/// The rows of a matrix literal have one length, or the error names the first row that differs.
fn same_lengths(lens: &[usize], exprs: &[Expr]) -> Result<(), Diag> {
    let n = lens[0];
    match lens.iter().position(|l| *l != n) {
        None => Ok(()),
        Some(bad) => Err(Diag::error(
            "robo::value::ragged",
            format!("the rows of a matrix must have one length: row 1 has {n}, row {} has {}", bad + 1, lens[bad]),
            exprs[bad].span,
            entries(lens[bad]),
        )
        .with_label(exprs[0].span, entries(n))),
    }
}

fn entries(n: usize) -> String {
    format!("{n} {}", if n == 1 { "entry" } else { "entries" })
}

/// One evaluated index.
pub enum Index {
    /// `:`
    All(Span),
    /// `i`
    At(Value, Span),
    /// `a:b`
    Slice(Value, Value, Span),
}

#[inline]
fn position(v: &Value, span: Span, len: usize, what: &str) -> Result<usize, Diag> {
    match entry(v, len) {
        Some(i) => Ok(i),
        None => position_slow(v, span, len, what),
    }
}

/// The 0-based position of index `v` among `len` entries when it is a whole number in 1..=len (tested
/// without `fract`, a library call on baseline x86-64); `None` for what [`position`] reports.
#[inline]
pub fn entry(v: &Value, len: usize) -> Option<usize> {
    match v {
        Value::Num(x) if *x >= 1.0 && *x <= len as f64 && (*x as usize) as f64 == *x => Some(*x as usize - 1),
        _ => None,
    }
}

/// [`position`] for what is not a whole number in range: the error that says why.
#[cold]
#[inline(never)]
fn position_slow(v: &Value, span: Span, len: usize, what: &str) -> Result<usize, Diag> {
    let Value::Num(x) = v else {
        return Err(Diag::error(
            "robo::type::index",
            format!("an index is a whole number, found {}", v.ty().phrase()),
            span,
            "",
        ));
    };
    if x.fract() != 0.0 {
        return Err(Diag::error(
            "robo::value::index",
            format!("an index is a whole number, found {}", format_number(*x)),
            span,
            "not whole",
        ));
    }
    if *x < 1.0 {
        return Err(Diag::error(
            "robo::value::index",
            format!("index {} is out of range", format_number(*x)),
            span,
            "too small",
        )
        .with_help("indices start at 1, as in the lecture's q₁ … qₙ"));
    }
    if *x as usize > len {
        return Err(Diag::error(
            "robo::value::index",
            format!("index {} is out of range for {what} of {len}", format_number(*x)),
            span,
            "too large",
        ));
    }
    Ok(*x as usize - 1)
}

/// The 0-based positions an index selects, and whether it was a single position.
fn select(ix: &Index, len: usize, what: &str) -> Result<(Vec<usize>, bool), Diag> {
    match ix {
        Index::All(_) => Ok(((0..len).collect(), false)),
        Index::At(v, s) => Ok((vec![position(v, *s, len, what)?], true)),
        Index::Slice(a, b, s) => {
            let lo = position(a, *s, len, what)?;
            let hi = position(b, *s, len, what)?;
            if hi < lo {
                return Err(Diag::error("robo::value::index", "a slice a:b needs a ≤ b", *s, ""));
            }
            Ok(((lo..=hi).collect(), false))
        }
    }
}

fn index_span(ix: &Index) -> Span {
    match ix {
        Index::All(s) | Index::At(_, s) | Index::Slice(_, _, s) => *s,
    }
}

/// `pose.p[i]`: the entry, without building the vector.
#[inline]
pub fn position_entry(pose: &nalgebra::IsometryMatrix3<f64>, i: &Value, span: Span) -> Result<Value, Diag> {
    Ok(Value::Num(pose.translation.vector[position(i, span, 3, "a vector")?]))
}

/// `target[indices]`.
pub fn index(target: &Value, indices: &[Index], target_span: Span, span: Span) -> Result<Value, Diag> {
    match (target, indices) {
        (Value::Vector(v), [Index::At(i, s)]) => Ok(Value::Num(v[position(i, *s, v.len(), "a vector")?])),
        (Value::Vector(v), [i]) => {
            let (pos, single) = select(i, v.len(), "a vector")?;
            Ok(if single {
                Value::Num(v[pos[0]])
            } else {
                Value::vector(DVector::from_iterator(pos.len(), pos.iter().map(|k| v[*k])))
            })
        }
        (Value::List(items), [i]) => {
            let (pos, single) = select(i, items.len(), "a list")?;
            Ok(if single {
                items[pos[0]].clone()
            } else {
                Value::list(pos.iter().map(|k| items[*k].clone()).collect())
            })
        }
        (Value::Table(t), [i]) => {
            let (pos, single) = select(i, t.rows(), "the rows of a table")?;
            Ok(if single {
                Value::vector(DVector::from_iterator(t.cols.len(), t.cols.iter().map(|c| c[pos[0]])))
            } else {
                Value::matrix(DMatrix::from_fn(pos.len(), t.cols.len(), |r, c| t.cols[c][pos[r]]))
            })
        }
        (Value::Str(s), [i]) => {
            let chars: Vec<char> = s.chars().collect();
            let (pos, _) = select(i, chars.len(), "a string")?;
            Ok(Value::Str(Rc::from(pos.iter().map(|k| chars[*k]).collect::<String>())))
        }
        (Value::Matrix(_) | Value::Rotation(_) | Value::Pose(_), [i, j]) => {
            let m = target.as_dmatrix().unwrap_or_default();
            let (rows, single_r) = select(i, m.nrows(), "the rows of a matrix")?;
            let (cols, single_c) = select(j, m.ncols(), "the columns of a matrix")?;
            Ok(match (single_r, single_c) {
                (true, true) => Value::Num(m[(rows[0], cols[0])]),
                (true, false) => {
                    Value::vector(DVector::from_iterator(cols.len(), cols.iter().map(|c| m[(rows[0], *c)])))
                }
                (false, true) => {
                    Value::vector(DVector::from_iterator(rows.len(), rows.iter().map(|r| m[(*r, cols[0])])))
                }
                (false, false) => Value::matrix(DMatrix::from_fn(rows.len(), cols.len(), |r, c| m[(rows[r], cols[c])])),
            })
        }
        (Value::Sym(sym), _) if matches!(&**sym, SymValue::Matrix(_)) => {
            let SymValue::Matrix(m) = &**sym else { unreachable!("matched a matrix") };
            let (rows, cols) = match indices {
                [i] if m.cols == 1 => (select(i, m.rows, "a vector")?.0, vec![0]),
                [i, j] => {
                    (select(i, m.rows, "the rows of a matrix")?.0, select(j, m.cols, "the columns of a matrix")?.0)
                }
                _ => {
                    return Err(Diag::error(
                        "robo::value::index",
                        format!("a symbolic {}×{} matrix takes two indices [row, column]", m.rows, m.cols),
                        span,
                        format!("{} indices", indices.len()),
                    ))
                }
            };
            let out = SymMatrix::from_fn(rows.len(), cols.len(), |r, c| m.at(rows[r], cols[c]).clone());
            Ok(if out.rows == 1 && out.cols == 1 {
                SymValue::Scalar(out.data[0].clone()).into_value()
            } else if out.rows == 1 {
                SymValue::Matrix(out.transpose()).into_value()
            } else {
                SymValue::Matrix(out).into_value()
            })
        }
        (Value::Matrix(_) | Value::Rotation(_) | Value::Pose(_), [i]) => Err(Diag::error(
            "robo::value::index",
            format!("{} takes two indices [row, column]", target.ty().phrase()),
            index_span(i),
            "one index",
        )
        .with_help("M[i, :] is row i, M[:, j] column j")),
        (Value::Vector(_) | Value::List(_) | Value::Str(_), _) => Err(Diag::error(
            "robo::value::index",
            format!("{} takes one index", target.ty().phrase()),
            span,
            format!("{} indices", indices.len()),
        )),
        _ => Err(Diag::error(
            "robo::type::index",
            format!("{} cannot be indexed", target.ty().phrase()),
            target_span,
            format!("this is {}", target.ty().phrase()),
        )),
    }
}

/// `target.name`.
pub fn field(target: &Value, name: &Ident, target_span: Span) -> Result<Value, Diag> {
    let f = &*name.name;
    let v = match (target, f) {
        (Value::Pose(p), "R") => Some(Value::Rotation(Rc::new(p.rotation))),
        (Value::Pose(p), "p" | "t") => Some(Value::vec3(p.translation.vector)),
        (Value::Quat(q), "w") => Some(Value::Num(q.w)),
        (Value::Quat(q), "x") => Some(Value::Num(q.i)),
        (Value::Quat(q), "y") => Some(Value::Num(q.j)),
        (Value::Quat(q), "z") => Some(Value::Num(q.k)),
        (Value::Quat(q), "v") => Some(Value::vec3(q.imag())),
        (Value::DualQuat(d), "real") => Some(Value::Quat(Rc::new(d.real))),
        (Value::DualQuat(d), "dual") => Some(Value::Quat(Rc::new(d.dual))),
        (Value::Range(r), "lo") => Some(Value::Num(r[0])),
        (Value::Range(r), "hi") => Some(Value::Num(r[1])),
        (Value::Sym(sym), "p" | "t" | "R") => match &**sym {
            SymValue::Matrix(m) if (m.rows, m.cols) == (4, 4) => Some(if f == "R" {
                SymValue::Matrix(SymMatrix::from_fn(3, 3, |i, j| m.at(i, j).clone())).into_value()
            } else {
                SymValue::Matrix(SymMatrix::from_fn(3, 1, |i, _| m.at(i, 3).clone())).into_value()
            }),
            _ => None,
        },
        (Value::Lagrange(l), _) => crate::value::lagrange_field(l, f),
        (Value::Tf(g), "num") => Some(Value::vector(DVector::from_iterator(g.num.len(), g.num.iter().rev().copied()))),
        (Value::Tf(g), "den") => Some(Value::vector(DVector::from_iterator(g.den.len(), g.den.iter().rev().copied()))),
        (Value::Tf(g), "order") => Some(Value::Num((g.den.len() - 1) as f64)),
        (Value::Complex(z), "re") => Some(Value::Num(z.re)),
        (Value::Complex(z), "im") => Some(Value::Num(z.im)),
        (Value::Complex(z), "abs") => Some(Value::Num(z.norm())),
        (Value::Complex(z), "arg") => Some(Value::Angle(z.arg())),
        (Value::Num(x), "re" | "abs") => Some(Value::Num(if f == "abs" { x.abs() } else { *x })),
        (Value::Num(_), "im") => Some(Value::Num(0.0)),
        (Value::Robot(r), _) => r.field(f),
        (Value::Sim(s), _) => s.field(f),
        (Value::Trajectory(t), _) if crate::value::RESPONSE_CHARACTERISTICS.contains(&f) && t.response().is_some() => {
            let r = t.response().expect("checked in the guard");
            return crate::value::response_field(r, f).map_err(|m| {
                Diag::error("robo::tf::invalid", m, name.span, "no such value").with_label(target_span, "this response")
            });
        }
        (Value::Trajectory(t), _) => t.field(f),
        (Value::Table(t), _) => t.field(f),
        (Value::World(w), _) => w.field(f),
        (Value::Path(p), _) => p.field(f),
        (Value::Map(m), _) => m.field(f),
        (Value::MapPath(p), _) => p.field(f),
        (Value::Roadmap(r), _) => r.field(f),
        (Value::CSpace(s), _) => s.field(f),
        (Value::Vector(v), "x" | "y" | "z") => {
            let k = (f.as_bytes()[0] - b'x') as usize;
            if k < v.len() {
                Some(Value::Num(v[k]))
            } else {
                None
            }
        }
        _ => None,
    };
    v.ok_or_else(|| {
        if let Value::Robot(r) = target {
            let mut names: Vec<String> = crate::value::ROBOT_FIELDS.iter().map(|s| s.to_string()).collect();
            names.extend(r.configs.iter().map(|(n, _)| n.clone()));
            let mut d = Diag::error(
                "robo::field::unknown",
                format!("robot `{}` has no field `{f}`", r.robot.name),
                name.span,
                "unknown field",
            );
            d.help = Some(match did_you_mean(f, names.iter().map(|s| s.as_str())) {
                Some(s) => format!("did you mean `.{s}`?"),
                None => format!("fields: {}", names.iter().map(|x| format!(".{x}")).collect::<Vec<_>>().join(", ")),
            });
            return d;
        }
        let fields = target.field_names();
        let mut d = Diag::error(
            "robo::field::unknown",
            format!("{} has no field `{f}`", target.ty().phrase()),
            name.span,
            "unknown field",
        )
        .with_label(target_span, format!("this is {}", target.ty().phrase()));
        d.help = if let Some(s) = did_you_mean(f, fields.iter().map(String::as_str)) {
            Some(format!("did you mean `.{s}`?"))
        } else if fields.is_empty() {
            None
        } else {
            Some(format!("fields: {}", fields.iter().map(|x| format!(".{x}")).collect::<Vec<_>>().join(", ")))
        };
        d
    })
}
