//! The geometric Jacobian, rows [v; ω] (linear first), in the world (base) frame or the tool frame
//! (lecture 2, "Berechnung der Jacobi-Matrix"): column i is [zᵢ × (pₑ − oᵢ); zᵢ] for a revolute joint and
//! [zᵢ; 0] for a prismatic one, zᵢ and oᵢ the joint's axis and origin in the world frame.

use nalgebra::{Matrix6xX, Vector3};

use super::super::model::chain::{apply_motion, Iso, JointKind, Robot, RobotError};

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
    let n = robot.n();
    // axes and origins of the joints, world frame
    let mut axes = [Vector3::zeros(); 16];
    let mut origins = [Vector3::zeros(); 16];
    let mut heap_axes = Vec::new();
    let mut heap_origins = Vec::new();
    let (axes, origins): (&mut [Vector3<f64>], &mut [Vector3<f64>]) = if n <= 16 {
        (&mut axes[..n], &mut origins[..n])
    } else {
        heap_axes.resize(n, Vector3::zeros());
        heap_origins.resize(n, Vector3::zeros());
        (&mut heap_axes[..], &mut heap_origins[..])
    };
    let mut t = *robot.first();
    for (i, step) in robot.steps().iter().enumerate() {
        axes[i] = if step.z { t.rotation.matrix().column(2).into_owned() } else { t.rotation * step.axis.into_inner() };
        origins[i] = t.translation.vector;
        apply_motion(&mut t, step.kind, &step.axis, step.z, q[i] + step.offset);
        step.after.apply(&mut t);
    }
    let pose = t;
    let pe = pose.translation.vector;
    for (i, j) in robot.joints.iter().enumerate() {
        let z = axes[i];
        let (v, w) = match j.kind {
            JointKind::Revolute => (z.cross(&(pe - origins[i])), z),
            JointKind::Prismatic => (z, Vector3::zeros()),
        };
        let (v, w) = match frame {
            JacobianFrame::World => (v, w),
            JacobianFrame::Tool => (pose.rotation.inverse() * v, pose.rotation.inverse() * w),
        };
        let mut col = jac.column_mut(i);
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
