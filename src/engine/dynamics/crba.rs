//! The joint-space mass matrix M(q) by the composite rigid body algorithm (Featherstone, "Rigid Body
//! Dynamics Algorithms", §6.2; lecture 4): each body's composite inertia (itself and everything beyond it)
//! times its joint's motion gives one column, carried back to the joints before it.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::{check, DynamicsError};
use crate::engine::model::{JointKind, Robot};

/// M(q), n×n, symmetric positive (semi-)definite. Includes the drives' reflected inertia G²·Jm when
/// `drives` is set and they are given.
pub fn mass_matrix(robot: &Robot, q: &[f64], drives: bool) -> Result<DMatrix<f64>, DynamicsError> {
    check(robot, "q", q)?;
    let n = robot.n();
    let mut m = DMatrix::zeros(n, n);
    mass_matrix_into(robot, q, drives, m.as_mut_slice());
    Ok(m)
}

/// [`mass_matrix`] into a column-major n×n slice (no allocation for up to 16 joints).
///
/// Everything is expressed in the world frame: each body's spatial inertia about the world origin,
/// (m, h = m·c, I_O = I_c + m(|c|²·1 − c cᵀ)), so that composite bodies are plain sums; the momentum of
/// composite i under joint i's unit motion, projected on joint j's axis about its origin, is M_ij.
pub fn mass_matrix_into(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64]) {
    const MAX: usize = 16;
    let n = robot.n();
    if n > MAX {
        let mut heap = vec![Joint::default(); n];
        return crba_world(robot, q, drives, m, &mut heap);
    }
    let mut joints = [Joint::default(); MAX];
    crba_world(robot, q, drives, m, &mut joints[..n]);
}

#[derive(Clone, Copy, Default)]
struct Joint {
    axis: Vector3<f64>,
    origin: Vector3<f64>,
    mass: f64,
    h: Vector3<f64>,
    inertia_o: Matrix3<f64>,
}

fn crba_world(robot: &Robot, q: &[f64], drives: bool, m: &mut [f64], js: &mut [Joint]) {
    let n = robot.n();
    // forward: joint axes and origins, and each body's inertia about the world origin
    let mut t = crate::engine::model::chain::Iso::identity();
    for i in 0..n {
        let step = &robot.steps()[i];
        if i == 0 {
            t = *robot.first();
        } else {
            robot.steps()[i - 1].after.apply(&mut t);
        }
        let r = t.rotation.matrix();
        let axis = if step.z { r.column(2).into_owned() } else { r * step.axis.into_inner() };
        let origin = t.translation.vector;
        crate::engine::model::chain::apply_motion(&mut t, step.kind, &step.axis, step.z, q[i] + step.offset);
        let b = robot.body(i);
        let r = t.rotation.matrix();
        let c = t.translation.vector + r * b.com;
        let ic = r * b.inertia * r.transpose();
        let inertia_o = ic + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * b.mass;
        js[i] = Joint { axis, origin, mass: b.mass, h: c * b.mass, inertia_o };
    }
    // backward: composites as sums, one column each
    let (mut cm, mut ch, mut ci) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for i in (0..n).rev() {
        cm += js[i].mass;
        ch += js[i].h;
        ci += js[i].inertia_o;
        let (a, o) = (js[i].axis, js[i].origin);
        // the twist of joint i's unit motion, at the world origin: (ω, v_O)
        let (w, v) = match robot.joints[i].kind {
            JointKind::Revolute => (a, o.cross(&a)),
            JointKind::Prismatic => (Vector3::zeros(), a),
        };
        let p = v * cm + w.cross(&ch);
        let l = ci * w + ch.cross(&v);
        for j in 0..=i {
            let (aj, oj) = (js[j].axis, js[j].origin);
            let value = match robot.joints[j].kind {
                JointKind::Revolute => aj.dot(&(l - oj.cross(&p))),
                JointKind::Prismatic => aj.dot(&p),
            };
            m[i * n + j] = value;
            m[j * n + i] = value;
        }
        if drives {
            m[i * n + i] += robot.links()[i + 1].drive.reflected_inertia();
        }
    }
}
