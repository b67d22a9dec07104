//! Forward dynamics (lecture 4, "Direktes Dynamisches Problem"): q̈ = M(q)⁻¹ (τ − C(q, q̇)q̇ − g(q) − friction),
//! by the composite rigid body mass matrix and a Cholesky solve, or by the articulated-body algorithm for long
//! chains (where it is faster); and the gravity load g(q).

use nalgebra::Vector3;

use super::crba::mass_matrix_and_bias_into;
use super::rne::{rne_into, RneOptions};
use super::{check, DynamicsError};
use crate::model::Robot;

/// The joint torques that hold the arm still against gravity, g(q).
pub fn gravity_load(robot: &Robot, q: &[f64], gravity: Option<Vector3<f64>>) -> Result<Vec<f64>, DynamicsError> {
    check(robot, "q", q)?;
    let n = robot.n();
    let zero = vec![0.0; n];
    let mut tau = vec![0.0; n];
    rne_into(robot, q, &zero, &zero, &RneOptions { gravity, drives: false, wrench: None }, &mut tau);
    Ok(tau)
}

/// How forward dynamics is computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// The faster of the two for the chain's length ([`ABA_FROM`]).
    #[default]
    Auto,
    /// The mass matrix (CRBA) and the bias in one pass, then M = L D Lᵀ: O(n³), fastest for short chains.
    Crba,
    /// The articulated-body algorithm: O(n).
    Aba,
}

/// The chain length from which [`Method::Auto`] takes the articulated-body algorithm: where it overtakes
/// CRBA + LDLᵀ on the scaling bench's chains (callgrind: ABA runs fewer instructions from 2 joints on, 3002
/// against 4008 at 6; paired whole-process runs: level at 2–4 joints within this host's noise, ABA ahead
/// from 6).
pub const ABA_FROM: usize = 6;

impl Method {
    /// Whether a chain of n joints takes the articulated-body algorithm.
    pub fn aba(self, n: usize) -> bool {
        match self {
            Method::Auto => n >= ABA_FROM,
            Method::Crba => false,
            Method::Aba => true,
        }
    }
}

/// q̈ for torques τ at (q, q̇) by the method best for the chain's length. `drives` includes motor inertia
/// and friction where given.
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
    fdyn_with(robot, q, qd, tau, drives, gravity, Method::Auto)
}

/// [`fdyn`] by the given method.
pub fn fdyn_with(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
    method: Method,
) -> Result<Vec<f64>, DynamicsError> {
    check(robot, "q", q)?;
    check(robot, "qd", qd)?;
    check(robot, "tau", tau)?;
    let n = robot.n();
    let mut qdd = vec![0.0; n];
    if method.aba(n) {
        super::aba::aba_into(robot, q, qd, tau, drives, gravity, &mut qdd)?;
    } else {
        let mut scratch = vec![0.0; n * n + n];
        crba_into(robot, q, qd, tau, drives, gravity, &mut qdd, &mut scratch)?;
    }
    Ok(qdd)
}

/// Forward dynamics by CRBA + LDLᵀ with caller scratch of n² + n values (no allocation); for chains of
/// [`ABA_FROM`] joints or more by the articulated-body algorithm (the scratch unused).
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
    if Method::Auto.aba(robot.n()) {
        return super::aba::aba_into(robot, q, qd, tau, drives, gravity, qdd);
    }
    crba_into(robot, q, qd, tau, drives, gravity, qdd, scratch)
}

/// Forward dynamics by CRBA + LDLᵀ into caller slices (scratch of n² + n values).
#[allow(clippy::too_many_arguments)]
pub fn crba_into(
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

/// Solves M x = b in place (b becomes x) for a symmetric positive definite M, column-major n×n, as
/// M = L D Lᵀ with a unit lower L: no square roots and one division per column, whose latency is what
/// bounds a 6×6 solve. Up to 8 joints on fixed-size arrays (unrolled, in registers); beyond, nalgebra's
/// Cholesky. M is not changed.
pub fn cholesky_solve(m: &[f64], n: usize, b: &mut [f64]) -> Result<(), DynamicsError> {
    match n {
        0 => Ok(()),
        1 => ldlt_fixed::<1>(m, b),
        2 => ldlt_fixed::<2>(m, b),
        3 => ldlt_fixed::<3>(m, b),
        4 => ldlt_fixed::<4>(m, b),
        5 => ldlt_fixed::<5>(m, b),
        6 => ldlt_fixed::<6>(m, b),
        7 => ldlt_fixed::<7>(m, b),
        8 => ldlt_fixed::<8>(m, b),
        _ => {
            let mm = nalgebra::DMatrix::from_column_slice(n, n, &m[..n * n]);
            let chol = mm.cholesky().ok_or(DynamicsError::Singular)?;
            let x = chol.solve(&nalgebra::DVector::from_column_slice(&b[..n]));
            b[..n].copy_from_slice(x.as_slice());
            Ok(())
        }
    }
}

/// [`cholesky_solve`] for an N×N matrix, on arrays.
fn ldlt_fixed<const N: usize>(m: &[f64], b: &mut [f64]) -> Result<(), DynamicsError> {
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
    b[..N].copy_from_slice(&x);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::cholesky_solve;

    /// M = AᵀA + I is symmetric positive definite; the solve must leave a residual M x − b at round-off, for
    /// the fixed sizes and for the general path beyond them.
    #[test]
    fn solves_spd_systems_of_every_size() {
        for n in 1..=12 {
            let a = nalgebra::DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
            let m = a.transpose() * &a + nalgebra::DMatrix::identity(n, n);
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
            let mut x = b.clone();
            cholesky_solve(m.as_slice(), n, &mut x).unwrap();
            let r = &m * nalgebra::DVector::from_column_slice(&x) - nalgebra::DVector::from_column_slice(&b);
            assert!(r.amax() < 1e-13, "n = {n}: residual {}", r.amax());
        }
        // not positive definite: an error, not a NaN
        let m = [1.0, 2.0, 2.0, 1.0];
        assert!(cholesky_solve(&m, 2, &mut [1.0, 1.0]).is_err());
        let m: Vec<f64> = (0..100).map(|k| if k % 11 == 0 { -1.0 } else { 0.0 }).collect();
        assert!(cholesky_solve(&m, 10, &mut [1.0; 10]).is_err());
    }
}
