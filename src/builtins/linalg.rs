//! Builtins for vectors and matrices: construction, inverse, determinant, rank, SVD, eigenvalues, solve.

use std::rc::Rc;

use nalgebra::{DMatrix, DVector, IsometryMatrix3, Vector3};

use super::{opt, p, ret, var, Builtin, Call, PTy, RET_ANY};
use crate::diag::Diag;
use crate::value::{format_number, Type, Value};
use robo_engine::linalg;

fn eye(c: &mut Call) -> Result<Value, Diag> {
    let n = c.int(0, 1)?;
    c.check_size(n as f64 * n as f64)?;
    Ok(Value::matrix(DMatrix::identity(n, n)))
}

fn filled(c: &mut Call, x: f64) -> Result<Value, Diag> {
    if c.has(1) {
        let (m, n) = (c.int(0, 0)?, c.int(1, 0)?);
        c.check_size(m as f64 * n as f64)?;
        Ok(Value::matrix(DMatrix::from_element(m, n, x)))
    } else {
        let n = c.int(0, 0)?;
        c.check_size(n as f64)?;
        Ok(Value::vector(DVector::from_element(n, x)))
    }
}

fn zeros(c: &mut Call) -> Result<Value, Diag> {
    filled(c, 0.0)
}
fn ones(c: &mut Call) -> Result<Value, Diag> {
    filled(c, 1.0)
}

fn diag(c: &mut Call) -> Result<Value, Diag> {
    if c.rest.len() == 1 {
        match &c.rest[0].0 {
            Value::Vector(v) => return Ok(Value::matrix(DMatrix::from_diagonal(v))),
            Value::Matrix(m) => return Ok(Value::vector(m.diagonal())),
            _ => {}
        }
    }
    let mut items = Vec::with_capacity(c.rest.len());
    for (v, span) in &c.rest {
        match v {
            Value::Num(x) => items.push(*x),
            other => {
                return Err(Diag::error(
                    "robo::type::argument",
                    format!("`diag` takes numbers, one vector or one matrix, found {}", other.ty().phrase()),
                    *span,
                    "here",
                ))
            }
        }
    }
    Ok(Value::matrix(DMatrix::from_diagonal(&DVector::from_vec(items))))
}

fn det(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Num(c.square(0)?.determinant()))
}

fn inv(c: &mut Call) -> Result<Value, Diag> {
    match c.value(0)?.clone() {
        Value::Pose(p) => Ok(Value::Pose(Rc::new(pose_inverse(&p)))),
        Value::Rotation(r) => Ok(Value::Rotation(Rc::new(r.inverse()))),
        Value::Quat(q) => {
            let n2 = q.norm_squared();
            if n2 < 1e-300 {
                return Err(c.error_at(0, "robo::value::singular", "the zero quaternion has no inverse", "norm 0"));
            }
            Ok(Value::Quat(Rc::new(q.conjugate() / n2)))
        }
        Value::DualQuat(d) => Ok(super::args::dq_value(robo_engine::spatial::dual_quaternion::conjugate(&d))),
        Value::Num(x) if x != 0.0 => Ok(Value::Num(1.0 / x)),
        Value::Num(_) => Err(c.error_at(0, "robo::value::singular", "0 has no inverse", "zero")),
        Value::Matrix(_) => {
            let m = c.square(0)?;
            let n = m.nrows();
            let r = linalg::rank(&m);
            if r < n {
                return Err(c
                    .error_at(
                        0,
                        "robo::value::singular",
                        format!("this matrix is singular (rank {r} of {n}), it has no inverse"),
                        "singular",
                    )
                    .with_help("pinv(M) gives the pseudoinverse"));
            }
            m.try_inverse()
                .map(Value::matrix)
                .ok_or_else(|| c.error_at(0, "robo::value::singular", "this matrix is singular", "singular"))
        }
        v => Err(c.type_error(0, &v)),
    }
}

/// inv(T) in closed form: [Rᵀ, −Rᵀp; 0, 1].
pub fn pose_inverse(p: &IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
    let rt = p.rotation.inverse();
    let t: Vector3<f64> = -(rt * p.translation.vector);
    IsometryMatrix3::from_parts(nalgebra::Translation3::from(t), rt)
}

fn pinv(c: &mut Call) -> Result<Value, Diag> {
    let m = c.matrix(0)?;
    m.pseudo_inverse(1e-12)
        .map(Value::matrix)
        .map_err(|e| c.error_at(0, "robo::value::svd", format!("the pseudoinverse failed: {e}"), ""))
}

fn transpose(c: &mut Call) -> Result<Value, Diag> {
    match c.value(0)?.clone() {
        Value::Vector(v) => Ok(Value::matrix(DMatrix::from_row_slice(1, v.len(), v.as_slice()))),
        Value::Rotation(r) => Ok(Value::Rotation(Rc::new(r.inverse()))),
        Value::Matrix(m) => Ok(Value::matrix(m.transpose())),
        Value::Num(x) => Ok(Value::Num(x)),
        v => Err(c.type_error(0, &v)),
    }
}

fn rank(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Num(linalg::rank(&c.matrix(0)?) as f64))
}

fn trace(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Num(c.square(0)?.trace()))
}

fn norm(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Num(match c.value(0)? {
        Value::Num(x) => x.abs(),
        Value::Vector(v) => v.norm(),
        Value::Matrix(m) => m.norm(),
        Value::Quat(q) => q.norm(),
        v => return Err(c.type_error(0, v)),
    }))
}

fn cross(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::vec3(c.vec3(0)?.cross(&c.vec3(1)?)))
}

fn dot(c: &mut Call) -> Result<Value, Diag> {
    let (a, b) = (c.vector(0)?, c.vector(1)?);
    if a.len() != b.len() {
        return Err(c.error(
            "robo::value::size",
            format!("`dot` needs vectors of one length, found {} and {}", a.len(), b.len()),
            "different lengths",
        ));
    }
    Ok(Value::Num(a.dot(&b)))
}

fn svd(c: &mut Call) -> Result<Value, Diag> {
    let m = c.matrix(0)?;
    let svd = m.clone().svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return Err(c.error_at(0, "robo::value::svd", "the singular value decomposition failed", ""));
    };
    // nalgebra does not sort: order by descending singular value
    let s = svd.singular_values;
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|a, b| s[*b].total_cmp(&s[*a]));
    let u = DMatrix::from_columns(&order.iter().map(|i| u.column(*i).into_owned()).collect::<Vec<_>>());
    let v = DMatrix::from_columns(&order.iter().map(|i| vt.row(*i).transpose()).collect::<Vec<_>>());
    let s = DVector::from_iterator(order.len(), order.iter().map(|i| s[*i]));
    Ok(Value::list(vec![Value::matrix(u), Value::vector(s), Value::matrix(v)]))
}

fn eig(c: &mut Call) -> Result<Value, Diag> {
    let m = c.square(0)?;
    if c.has(1) && matches!(c.value(1)?, Value::Bool(true)) {
        if (&m - m.transpose()).abs().max() > 1e-12 * m.abs().max().max(1.0) {
            return Err(c.error_at(
                0,
                "robo::value::not_symmetric",
                "eigenvectors are given for symmetric matrices only",
                "not symmetric",
            ));
        }
        let (values, vectors) = linalg::symmetric_eigen(&m);
        return Ok(Value::list(vec![Value::vector(values), Value::matrix(vectors)]));
    }
    match linalg::eigenvalues(&m) {
        Ok(v) => Ok(Value::vector(v)),
        Err(linalg::EigError::NotSquare) => Err(c.error_at(0, "robo::value::size", "eig needs a square matrix", "")),
        Err(linalg::EigError::Complex { imaginary }) => Err(c
            .error_at(
                0,
                "robo::value::complex",
                format!("this matrix has complex eigenvalues (imaginary parts up to {})", format_number(imaginary)),
                "complex eigenvalues",
            )
            .with_help("robo has real numbers only; symmetric matrices always have real eigenvalues")),
    }
}

fn solve(c: &mut Call) -> Result<Value, Diag> {
    let a = c.square(0)?;
    let b_is_vector = matches!(c.value(1)?, Value::Vector(_));
    let b = c.matrix(1)?;
    if b.nrows() != a.nrows() {
        return Err(c.error_at(
            1,
            "robo::value::size",
            format!("solve(A, b) needs b with {} rows, found {}", a.nrows(), b.nrows()),
            "wrong size",
        ));
    }
    let Some(x) = linalg::solve(&a, &b) else {
        return Err(c
            .error_at(0, "robo::value::singular", "A is singular: A x = b has no unique solution", "singular")
            .with_help("pinv(A) * b gives the least-squares solution"));
    };
    Ok(if b_is_vector { Value::vector(x.column(0).into_owned()) } else { Value::matrix(x) })
}

fn linspace(c: &mut Call) -> Result<Value, Diag> {
    let (a, b) = (c.num(0)?, c.num(1)?);
    let n = if c.has(2) { c.int(2, 1)? } else { 100 };
    c.check_size(n as f64)?;
    if n == 1 {
        return Ok(Value::vector(DVector::from_element(1, b)));
    }
    Ok(Value::vector(DVector::from_fn(n, |i, _| a + (b - a) * i as f64 / (n - 1) as f64)))
}

fn length(c: &mut Call) -> Result<Value, Diag> {
    Ok(Value::Num(match c.value(0)? {
        Value::Vector(v) => v.len() as f64,
        Value::List(l) => l.len() as f64,
        Value::Str(s) => s.chars().count() as f64,
        Value::Matrix(m) => m.nrows().max(m.ncols()) as f64,
        v => return Err(c.type_error(0, v)),
    }))
}

fn size(c: &mut Call) -> Result<Value, Diag> {
    let (r, k) = match c.value(0)? {
        Value::Vector(v) => (v.len(), 1),
        Value::Num(_) => (1, 1),
        Value::List(l) => (l.len(), 1),
        v => match v.as_dmatrix() {
            Some(m) => m.shape(),
            None => return Err(c.type_error(0, v)),
        },
    };
    Ok(Value::vector(DVector::from_vec(vec![r as f64, k as f64])))
}

/// The linear-algebra builtins.
pub static BUILTINS: &[Builtin] = &[
    Builtin {
        name: "eye",
        family: "linear algebra",
        forms: &[&[p("n", PTy::Int, "size")]],
        returns: ret(Type::Matrix),
        summary: "The n×n identity matrix.",
        example: "eye(3)",
        reference: "",
        func: eye,
    },
    Builtin {
        name: "zeros",
        family: "linear algebra",
        forms: &[&[p("n", PTy::Int, "length (or rows)"), opt("m", PTy::Int, "columns: gives a matrix")]],
        returns: RET_ANY,
        summary: "zeros(n) is a vector of n zeros, zeros(n, m) an n×m matrix of zeros.",
        example: "zeros(2, 3)",
        reference: "",
        func: zeros,
    },
    Builtin {
        name: "ones",
        family: "linear algebra",
        forms: &[&[p("n", PTy::Int, "length (or rows)"), opt("m", PTy::Int, "columns: gives a matrix")]],
        returns: RET_ANY,
        summary: "ones(n) is a vector of n ones, ones(n, m) an n×m matrix of ones.",
        example: "ones(3)",
        reference: "",
        func: ones,
    },
    Builtin {
        name: "diag",
        family: "linear algebra",
        forms: &[&[var("x", PTy::Any, "numbers or one vector (gives a diagonal matrix), or one matrix (gives its diagonal)")]],
        returns: RET_ANY,
        summary: "diag(a, b, c) and diag([a, b, c]) build a diagonal matrix; diag(M) is the diagonal of M.",
        example: "diag(0, 0.0533, 0.0533)",
        reference: "",
        func: diag,
    },
    Builtin {
        name: "det",
        family: "linear algebra",
        forms: &[&[p("M", PTy::Matrix, "a square matrix")]],
        returns: ret(Type::Num),
        summary: "The determinant.",
        example: "det([[1, 2], [3, 4]])",
        reference: "",
        func: det,
    },
    Builtin {
        name: "inv",
        family: "linear algebra",
        forms: &[&[p("x", PTy::Any, "a pose, rotation, quaternion, dual quaternion, square matrix or number")]],
        returns: RET_ANY,
        summary: "The inverse. Poses in closed form [Rᵀ, −Rᵀp; 0, 1], rotations as Rᵀ, quaternions as q*/|q|², matrices by LU (an error if singular).",
        example: "inv(trans(1, 2, 3) * rotz(90deg))",
        reference: "lecture 1, inverse of a homogeneous transform",
        func: inv,
    },
    Builtin {
        name: "pinv",
        family: "linear algebra",
        forms: &[&[p("M", PTy::Matrix, "any matrix")]],
        returns: ret(Type::Matrix),
        summary: "The Moore–Penrose pseudoinverse (via the SVD, singular values below 1e-12 dropped).",
        example: "pinv([[1, 2], [2, 4], [0, 1]])",
        reference: "lecture 3, Pseudoinverse",
        func: pinv,
    },
    Builtin {
        name: "transpose",
        family: "linear algebra",
        forms: &[&[p("M", PTy::Any, "a matrix, vector or rotation")]],
        returns: RET_ANY,
        summary: "The transpose, the same as postfix `'`. A vector becomes a 1×n row; a rotation's transpose is its inverse.",
        example: "transpose([[1, 2], [3, 4]])",
        reference: "",
        func: transpose,
    },
    Builtin {
        name: "rank",
        family: "linear algebra",
        forms: &[&[p("M", PTy::Matrix, "any matrix")]],
        returns: ret(Type::Num),
        summary: "The rank: the number of singular values above max(m, n)·ε·σ_max.",
        example: "rank([[1, 2], [2, 4]])",
        reference: "",
        func: rank,
    },
    Builtin {
        name: "trace",
        family: "linear algebra",
        forms: &[&[p("M", PTy::Matrix, "a square matrix")]],
        returns: ret(Type::Num),
        summary: "The sum of the diagonal.",
        example: "trace(eye(3))",
        reference: "",
        func: trace,
    },
    Builtin {
        name: "norm",
        family: "linear algebra",
        forms: &[&[p("x", PTy::Any, "a vector, matrix (Frobenius), quaternion or number")]],
        returns: ret(Type::Num),
        summary: "The Euclidean norm of a vector or quaternion, the Frobenius norm of a matrix.",
        example: "norm([3, 4])",
        reference: "",
        func: norm,
    },
    Builtin {
        name: "cross",
        family: "linear algebra",
        forms: &[&[p("a", PTy::Vec3, "first vector"), p("b", PTy::Vec3, "second vector")]],
        returns: ret(Type::Vector),
        summary: "The cross product a × b.",
        example: "cross([1, 0, 0], [0, 1, 0])",
        reference: "",
        func: cross,
    },
    Builtin {
        name: "dot",
        family: "linear algebra",
        forms: &[&[p("a", PTy::Vector, "first vector"), p("b", PTy::Vector, "second vector")]],
        returns: ret(Type::Num),
        summary: "The dot product a · b.",
        example: "dot([1, 2, 3], [4, 5, 6])",
        reference: "",
        func: dot,
    },
    Builtin {
        name: "svd",
        family: "linear algebra",
        forms: &[&[p("M", PTy::Matrix, "any matrix")]],
        returns: ret(Type::List),
        summary: "The singular value decomposition M = U·diag(S)·Vᵀ as the list [U, S, V], S descending (thin: U is m×k, V is n×k, k = min(m, n)).",
        example: "svd([[3, 0], [0, 4]])",
        reference: "lecture 2, manipulability",
        func: svd,
    },
    Builtin {
        name: "eig",
        family: "linear algebra",
        forms: &[&[p("M", PTy::Matrix, "a square matrix"), opt("vectors", PTy::Any, "true: also the eigenvectors (symmetric M)")]],
        returns: RET_ANY,
        summary: "The real eigenvalues, ascending (an error if some are complex). With vectors: true, for a symmetric matrix, the list [values, vectors as columns].",
        example: "eig([[2, 1], [1, 2]])",
        reference: "",
        func: eig,
    },
    Builtin {
        name: "solve",
        family: "linear algebra",
        forms: &[&[p("A", PTy::Matrix, "a square, regular matrix"), p("b", PTy::Matrix, "right-hand side, a vector or matrix")]],
        returns: RET_ANY,
        summary: "The solution x of A·x = b (LU with partial pivoting); an error if A is singular.",
        example: "solve([[2, 0], [0, 4]], [2, 2])",
        reference: "",
        func: solve,
    },
    Builtin {
        name: "linspace",
        family: "linear algebra",
        forms: &[&[p("a", PTy::Num, "first value"), p("b", PTy::Num, "last value"), opt("n", PTy::Int, "count, default 100")]],
        returns: super::ret_like_args(Some(Type::Vector)),
        summary: "n evenly spaced values from a to b, both included.",
        example: "linspace(0, 90deg, 4)",
        reference: "",
        func: linspace,
    },
    Builtin {
        name: "length",
        family: "linear algebra",
        forms: &[&[p("x", PTy::Any, "a vector, list, string or matrix")]],
        returns: ret(Type::Num),
        summary: "The number of elements of a vector or list (the larger dimension of a matrix).",
        example: "length([1, 2, 3])",
        reference: "",
        func: length,
    },
    Builtin {
        name: "size",
        family: "linear algebra",
        forms: &[&[p("x", PTy::Any, "a matrix, vector, pose or rotation")]],
        returns: ret(Type::Vector),
        summary: "[rows, columns]; a vector is a column.",
        example: "size(zeros(2, 3))",
        reference: "",
        func: size,
    },
];
