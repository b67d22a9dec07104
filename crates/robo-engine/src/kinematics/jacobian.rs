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

/// Four lanes wide, on the walk of [`super::frame`]: joint i's unit twist at the world origin (ω, v_O) is
/// stored as it comes, and column i is that twist moved to the tool's origin, [v_O + ω × pₑ; ω] (for a
/// revolute joint ω × (pₑ − oᵢ) + 0, for a prismatic one the axis and 0: both kinds in one formula).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
unsafe fn fk_jacobian_fused(robot: &Robot, q: &[f64], frame: JacobianFrame, jac: &mut Matrix6xX<f64>) -> Iso {
    let n = robot.n();
    let (cols, rest) = jac.as_mut_slice().as_chunks_mut::<3>();
    debug_assert!(rest.is_empty());
    let cols = &mut cols[..2 * n];
    let pose = super::frame::tool_pose(robot, q, |i, w, v| {
        v.store3(&mut cols[2 * i]);
        w.store3(&mut cols[2 * i + 1]);
    });
    let pe = pose.translation.vector;
    for col in cols.as_chunks_mut::<2>().0 {
        let ([vx, vy, vz], [wx, wy, wz]) = (col[0], col[1]);
        col[0] = [
            Fused::madd(wy, pe.z, Fused::madd(-wz, pe.y, vx)),
            Fused::madd(wz, pe.x, Fused::madd(-wx, pe.z, vy)),
            Fused::madd(wx, pe.y, Fused::madd(-wy, pe.x, vz)),
        ];
    }
    if frame == JacobianFrame::Tool {
        to_tool_frame(&pose, jac.as_mut_slice().as_chunks_mut::<6>().0);
    }
    pose
}

/// The columns' rows [v; ω] from the world frame into the tool frame.
fn to_tool_frame(pose: &Iso, cols: &mut [[f64; 6]]) {
    let back = pose.rotation.inverse();
    for col in cols.iter_mut() {
        let v = back * Vector3::new(col[0], col[1], col[2]);
        let w = back * Vector3::new(col[3], col[4], col[5]);
        *col = [v.x, v.y, v.z, w.x, w.y, w.z];
    }
}

#[inline(always)]
fn fk_jacobian_body<A: Arith>(robot: &Robot, q: &[f64], frame: JacobianFrame, jac: &mut Matrix6xX<f64>) -> Iso {
    let n = robot.n();
    // column-major 6×n: column i is cols[i]
    let (cols, rest) = jac.as_mut_slice().as_chunks_mut::<6>();
    debug_assert!(rest.is_empty());
    let (cols, steps) = (&mut cols[..n], &robot.steps()[..n]);
    // first pass: the pose, and each joint's origin (into the v rows, for now) and axis (into the ω rows)
    let pose = fk_body::<A>(robot, q, &mut |i, r, p| {
        let step = &steps[i];
        let z = if step.z {
            [r[0][2], r[1][2], r[2][2]]
        } else {
            let a = step.axis.into_inner();
            [0, 1, 2].map(|k| A::madd(r[k][0], a.x, A::madd(r[k][1], a.y, r[k][2] * a.z)))
        };
        cols[i] = [p[0], p[1], p[2], z[0], z[1], z[2]];
    });
    // second pass: v = z × (p_e − p) for a revolute joint, v = z and ω = 0 for a prismatic one
    let pe = pose.translation.vector;
    for (col, step) in cols.iter_mut().zip(steps) {
        let [px, py, pz, zx, zy, zz] = *col;
        *col = match step.kind {
            JointKind::Revolute => {
                let (dx, dy, dz) = (pe.x - px, pe.y - py, pe.z - pz);
                [A::madd(zy, dz, -(zz * dy)), A::madd(zz, dx, -(zx * dz)), A::madd(zx, dy, -(zy * dx)), zx, zy, zz]
            }
            JointKind::Prismatic => [zx, zy, zz, 0.0, 0.0, 0.0],
        };
    }
    if frame == JacobianFrame::Tool {
        to_tool_frame(&pose, cols);
    }
    pose
}

/// The 6×n geometric Jacobian.
pub fn jacobian(robot: &Robot, q: &[f64], frame: JacobianFrame) -> Result<Matrix6xX<f64>, RobotError> {
    fk_jacobian(robot, q, frame).map(|(_, j)| j)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The four-lane Jacobian (twists at the world origin moved to the tool) against the scalar one (each
    /// column z × (pₑ − o) from the rows of the pose), in both frames, on random chains with revolute and
    /// prismatic joints about tilted axes, DH tables, and base and tool transforms.
    #[test]
    fn the_wide_jacobian_equals_the_scalar_one() {
        crate::model::testing::on_random_chains(29, |robot, q, _, _| {
            let n = robot.n();
            for frame in [JacobianFrame::World, JacobianFrame::Tool] {
                let (mut wide, mut scalar) = (Matrix6xX::zeros(n), Matrix6xX::zeros(n));
                let pose = fk_jacobian_into(robot, q, frame, &mut wide);
                let plain_pose = fk_jacobian_body::<Plain>(robot, q, frame, &mut scalar);
                let d = (pose.to_homogeneous() - plain_pose.to_homogeneous()).abs().max();
                assert!(d < 1e-12, "pose, n = {n}: {d:e}");
                let d = (&wide - &scalar).abs().max();
                assert!(d < 1e-12, "{frame:?} Jacobian, n = {n}: {d:e}\n{wide}\n{scalar}");
            }
        });
    }
}
