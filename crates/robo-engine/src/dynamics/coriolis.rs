//! The Coriolis/centrifugal matrix C(q, q̇) with C q̇ the velocity torques and Ṁ − 2C skew-symmetric: the
//! Christoffel form, built from the symmetric bilinear form h(u, v) of inverse dynamics at zero
//! acceleration and gravity (the Robotics Toolbox's construction): C = Σₖ B(·, eₖ) q̇ₖ with
//! B(eⱼ, eₖ) = ½(h(eⱼ + eₖ) − h(eⱼ) − h(eₖ)).

use nalgebra::{DMatrix, Vector3};

use super::rne::{rne_into, RneOptions};
use super::{check, DynamicsError};
use crate::model::Robot;

/// C(q, q̇), n×n, rigid body only (the drives' friction is not a Coriolis term).
pub fn coriolis(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<DMatrix<f64>, DynamicsError> {
    check(robot, "q", q)?;
    check(robot, "qd", qd)?;
    let n = robot.n();
    let opts = RneOptions { gravity: Some(Vector3::zeros()), drives: false, wrench: None };
    let zero = vec![0.0; n];
    let mut unit = vec![0.0; n];
    // h(e_j) for each j
    let mut hj = vec![vec![0.0; n]; n];
    for j in 0..n {
        unit[j] = 1.0;
        rne_into(robot, q, &unit, &zero, &opts, &mut hj[j]);
        unit[j] = 0.0;
    }
    let mut c = DMatrix::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            c[(i, j)] += hj[j][i] * qd[j];
        }
    }
    let mut pair = vec![0.0; n];
    for j in 0..n {
        for k in j + 1..n {
            unit[j] = 1.0;
            unit[k] = 1.0;
            rne_into(robot, q, &unit, &zero, &opts, &mut pair);
            unit[j] = 0.0;
            unit[k] = 0.0;
            for i in 0..n {
                let b = 0.5 * (pair[i] - hj[j][i] - hj[k][i]);
                c[(i, j)] += b * qd[k];
                c[(i, k)] += b * qd[j];
            }
        }
    }
    Ok(c)
}
