//! Forward dynamics (lecture 4, "Direktes Dynamisches Problem"): q̈ = M(q)⁻¹ (τ − C(q, q̇)q̇ − g(q) − friction),
//! by the composite rigid body mass matrix and a Cholesky solve; and the gravity load g(q).

use nalgebra::Vector3;

use super::crba::mass_matrix_into;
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
    // bias = C q̇ + g (+ friction): inverse dynamics at zero acceleration
    qdd.iter_mut().for_each(|x| *x = 0.0);
    rne_into(robot, q, qd, qdd, &RneOptions { gravity, drives, wrench: None }, bias);
    mass_matrix_into(robot, q, drives, m);
    for i in 0..n {
        qdd[i] = tau[i] - bias[i];
    }
    cholesky_solve(m, n, qdd)
}

/// Solves M x = b in place for a symmetric positive definite M (column-major), overwriting M with its
/// Cholesky factor.
pub fn cholesky_solve(m: &mut [f64], n: usize, b: &mut [f64]) -> Result<(), DynamicsError> {
    let at = |r: usize, c: usize| c * n + r;
    for j in 0..n {
        let mut d = m[at(j, j)];
        for k in 0..j {
            d -= m[at(j, k)] * m[at(j, k)];
        }
        if d.is_nan() || d <= 1e-300 {
            return Err(DynamicsError::Singular);
        }
        let d = d.sqrt();
        m[at(j, j)] = d;
        for i in j + 1..n {
            let mut s = m[at(i, j)];
            for k in 0..j {
                s -= m[at(i, k)] * m[at(j, k)];
            }
            m[at(i, j)] = s / d;
        }
    }
    // L y = b, then Lᵀ x = y
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= m[at(i, k)] * b[k];
        }
        b[i] = s / m[at(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= m[at(k, i)] * b[k];
        }
        b[i] = s / m[at(i, i)];
    }
    Ok(())
}
