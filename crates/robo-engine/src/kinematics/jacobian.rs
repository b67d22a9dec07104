//! The geometric Jacobian, rows [v; ω] (linear first), in the world (base) frame or the tool frame
//! (lecture 2, "Berechnung der Jacobi-Matrix"): column i is [zᵢ × (pₑ − oᵢ); zᵢ] for a revolute joint and
//! [zᵢ; 0] for a prismatic one, zᵢ and oᵢ the joint's axis and origin in the world frame.

use nalgebra::{Matrix6xX, Vector3};

use super::super::model::chain::{Iso, JointKind, Robot, RobotError};
use super::fk::fk_body;
use crate::spatial::trig::{has_fma, Arith, Fused, Plain};

/// In which frame the Jacobian's rows are expressed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JacobianFrame {
    /// The world (base) frame.
    World,
    /// The tool frame.
    Tool,
}

/// The tool pose and the 6×n geometric Jacobian in one pass.
pub fn fk_jacobian(robot: &Robot, q: &[f64], frame: JacobianFrame) -> Result<(Iso, Matrix6xX<f64>), RobotError> {
    robot.check_q(q)?;
    let n = robot.n();
    let mut jac = Matrix6xX::zeros(n);
    let pose = fk_jacobian_into(robot, q, frame, &mut jac);
    Ok((pose, jac))
}

/// [`fk_jacobian`] writing into a caller's 6×n matrix (no allocation; sizes checked by the caller).
pub fn fk_jacobian_into(robot: &Robot, q: &[f64], frame: JacobianFrame, jac: &mut Matrix6xX<f64>) -> Iso {
    #[cfg(target_arch = "x86_64")]
    if has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        return unsafe { fk_jacobian_fused(robot, q, frame, jac) };
    }
    fk_jacobian_body::<Plain>(robot, q, frame, jac)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
unsafe fn fk_jacobian_fused(robot: &Robot, q: &[f64], frame: JacobianFrame, jac: &mut Matrix6xX<f64>) -> Iso {
    fk_jacobian_body::<Fused>(robot, q, frame, jac)
}

#[inline(always)]
fn fk_jacobian_body<A: Arith>(robot: &Robot, q: &[f64], frame: JacobianFrame, jac: &mut Matrix6xX<f64>) -> Iso {
    // first pass: the pose, and each joint's axis (into the ω rows) and origin (into the v rows, for now)
    let pose = fk_body::<A>(robot, q, &mut |i, r, p| {
        let step = &robot.steps()[i];
        let z = if step.z {
            [r[0][2], r[1][2], r[2][2]]
        } else {
            let a = step.axis.into_inner();
            [0, 1, 2].map(|k| A::madd(r[k][0], a.x, A::madd(r[k][1], a.y, r[k][2] * a.z)))
        };
        let mut col = jac.column_mut(i);
        col[0] = p[0];
        col[1] = p[1];
        col[2] = p[2];
        col[3] = z[0];
        col[4] = z[1];
        col[5] = z[2];
    });
    let pe = pose.translation.vector;
    for (i, j) in robot.joints.iter().enumerate() {
        let mut col = jac.column_mut(i);
        let z = Vector3::new(col[3], col[4], col[5]);
        let (v, w) = match j.kind {
            JointKind::Revolute => (z.cross(&(pe - Vector3::new(col[0], col[1], col[2]))), z),
            JointKind::Prismatic => (z, Vector3::zeros()),
        };
        let (v, w) = match frame {
            JacobianFrame::World => (v, w),
            JacobianFrame::Tool => (pose.rotation.inverse() * v, pose.rotation.inverse() * w),
        };
        col[0] = v.x;
        col[1] = v.y;
        col[2] = v.z;
        col[3] = w.x;
        col[4] = w.y;
        col[5] = w.z;
    }
    pose
}

/// The 6×n geometric Jacobian.
pub fn jacobian(robot: &Robot, q: &[f64], frame: JacobianFrame) -> Result<Matrix6xX<f64>, RobotError> {
    fk_jacobian(robot, q, frame).map(|(_, j)| j)
}
