//! Kinetic and potential energy (lecture 4, "Methode nach Lagrange"): T = ½ q̇ᵀ M(q) q̇,
//! U = −Σ mᵢ gᵀ cᵢ with cᵢ the centre of mass of body i in the world frame.

use nalgebra::Vector3;

use super::crba::mass_matrix;
use super::{body_transform, check, DynamicsError};
use crate::model::Robot;

/// (kinetic, potential) energy in joules; rigid body only (motor inertia included when `drives`).
pub fn energy(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
) -> Result<(f64, f64), DynamicsError> {
    check(robot, "qd", qd)?;
    let m = mass_matrix(robot, q, drives)?;
    let v = nalgebra::DVector::from_column_slice(qd);
    let kinetic = 0.5 * v.dot(&(&m * &v));
    let g = gravity.unwrap_or(robot.gravity);
    let mut t = crate::model::chain::Iso::identity();
    let mut potential = 0.0;
    for (i, qi) in q.iter().enumerate() {
        t *= body_transform(robot, i, *qi);
        let b = robot.body(i);
        let c = t.transform_point(&b.com.into()).coords;
        potential -= b.mass * g.dot(&c);
    }
    Ok((kinetic, potential))
}
