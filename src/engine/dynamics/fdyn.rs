//! Forward dynamics (lecture 4, "Direktes Dynamisches Problem"): q̈ = M(q)⁻¹ (τ − C(q, q̇)q̇ − g(q) − friction),
//! by the composite rigid body mass matrix and a Cholesky solve; and the gravity load g(q).

use nalgebra::Vector3;

use super::crba::mass_matrix_and_bias_into;
use super::rne::{rne_into, RneOptions};
use super::{check, DynamicsError};
use crate::engine::model::Robot;

/// The joint torques that hold the arm still against gravity, g(q).
pub fn gravity_load(robot: &Robot, q: &[f64], gravity: Option<Vector3<f64>>) -> Result<Vec<f64>, DynamicsError> {
    check(robot, "q", q)?;
    let n = robot.n();
    let zero = vec![0.0; n];
    let mut tau = vec![0.0; n];
    rne_into(robot, q, &zero, &zero, &RneOptions { gravity, drives: false, wrench: None }, &mut tau);
    Ok(tau)
}

/// q̈ for torques τ at (q, q̇). `drives` includes motor inertia and friction where given.
pub fn fdyn(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
) -> Result<Vec<f64>, DynamicsError> {
    check(robot, "q", q)?;
    check(robot, "qd", qd)?;
    check(robot, "tau", tau)?;
    let n = robot.n();
    let mut qdd = vec![0.0; n];
    let mut scratch = vec![0.0; n * n + n];
    fdyn_into(robot, q, qd, tau, drives, gravity, &mut qdd, &mut scratch)?;
    Ok(qdd)
}

/// [`fdyn`] with caller scratch of n² + n values (no allocation).
#[allow(clippy::too_many_arguments)]
pub fn fdyn_into(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
    qdd: &mut [f64],
    scratch: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = robot.n();
    let (m, bias) = scratch.split_at_mut(n * n);
    // M and the bias C q̇ + g (+ friction) in one pass over the chain
    mass_matrix_and_bias_into(robot, q, qd, gravity.unwrap_or(robot.gravity), drives, m, bias);
    for i in 0..n {
        qdd[i] = tau[i] - bias[i];
    }
    cholesky_solve(m, n, qdd)
}

/// Solves M x = b in place for a symmetric positive definite M (column-major), overwriting M's lower
/// triangle with its Cholesky factor L (M = L Lᵀ). The reciprocals of L's diagonal are kept, so the whole
/// solve takes n square roots and n divisions: their latency, not the multiply–adds, bounds a 6×6 solve.
pub fn cholesky_solve(m: &mut [f64], n: usize, b: &mut [f64]) -> Result<(), DynamicsError> {
    // the common sizes with the size known at compile time: fully unrolled, in registers
    match n {
        1 => return cholesky_fixed::<1>(m, b),
        2 => return cholesky_fixed::<2>(m, b),
        3 => return cholesky_fixed::<3>(m, b),
        4 => return cholesky_fixed::<4>(m, b),
        5 => return cholesky_fixed::<5>(m, b),
        6 => return cholesky_fixed::<6>(m, b),
        7 => return cholesky_fixed::<7>(m, b),
        _ => {}
    }
    const MAX: usize = 16;
    let mut inv_stack = [0.0; MAX];
    let mut inv_heap = Vec::new();
    let inv: &mut [f64] = if n <= MAX {
        &mut inv_stack[..n]
    } else {
        inv_heap.resize(n, 0.0);
        &mut inv_heap
    };
    assert!(m.len() >= n * n && b.len() >= n, "cholesky_solve: sizes");
    for j in 0..n {
        let (done, rest) = m.split_at_mut(j * n);
        let col_j = &mut rest[..n];
        // column j of L: m[i][j] −= Σₖ L[i][k] L[j][k] for k < j, for i ≥ j
        for k in 0..j {
            let col_k = &done[k * n..(k + 1) * n];
            let ljk = col_k[j];
            for i in j..n {
                col_j[i] -= col_k[i] * ljk;
            }
        }
        let d = col_j[j];
        if d.is_nan() || d <= 1e-300 {
            return Err(DynamicsError::Singular);
        }
        let d = d.sqrt();
        let r = 1.0 / d;
        col_j[j] = d;
        inv[j] = r;
        for x in &mut col_j[j + 1..n] {
            *x *= r;
        }
    }
    // L y = b, then Lᵀ x = y
    for i in 0..n {
        let yi = b[i] * inv[i];
        b[i] = yi;
        let col = &m[i * n..(i + 1) * n];
        for k in i + 1..n {
            b[k] -= col[k] * yi;
        }
    }
    for i in (0..n).rev() {
        let col = &m[i * n..(i + 1) * n];
        let mut s = b[i];
        for k in i + 1..n {
            s -= col[k] * b[k];
        }
        b[i] = s * inv[i];
    }
    Ok(())
}

/// [`cholesky_solve`] for an N×N matrix, on arrays, as M = L D Lᵀ with a unit lower L: no square roots, one
/// division per column. M's lower triangle is left holding L (unit diagonal implied) with D on the diagonal.
fn cholesky_fixed<const N: usize>(m: &mut [f64], b: &mut [f64]) -> Result<(), DynamicsError> {
    let mut l = [[0.0; N]; N]; // l[col][row]
    for (c, col) in l.iter_mut().enumerate() {
        col.copy_from_slice(&m[c * N..(c + 1) * N]);
    }
    let mut d = [0.0; N];
    let mut inv = [0.0; N];
    for j in 0..N {
        // column j −= Σ_{k<j} L_jk d_k · column k (rows j and below)
        let (done, rest) = l.split_at_mut(j);
        let col = &mut rest[0];
        for (colk, dk) in done.iter().zip(&d) {
            let w = colk[j] * dk;
            for (x, y) in col[j..].iter_mut().zip(&colk[j..]) {
                *x -= y * w;
            }
        }
        let dj = l[j][j];
        if dj.is_nan() || dj <= 1e-300 {
            return Err(DynamicsError::Singular);
        }
        let r = 1.0 / dj;
        d[j] = dj;
        inv[j] = r;
        for x in &mut l[j][j + 1..] {
            *x *= r;
        }
    }
    let mut x = [0.0; N];
    x.copy_from_slice(&b[..N]);
    for i in 0..N {
        let yi = x[i];
        for k in i + 1..N {
            x[k] -= l[i][k] * yi;
        }
    }
    for i in 0..N {
        x[i] *= inv[i];
    }
    for i in (0..N).rev() {
        let mut s = x[i];
        for k in i + 1..N {
            s -= l[i][k] * x[k];
        }
        x[i] = s;
    }
    for (c, col) in l.iter_mut().enumerate() {
        col[c] = d[c];
        m[c * N..(c + 1) * N].copy_from_slice(col);
    }
    b[..N].copy_from_slice(&x);
    Ok(())
}
