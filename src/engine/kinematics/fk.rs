//! Forward kinematics: the tool pose and every link frame, in the world frame (lecture 2, "Direkte
//! Kinematik"): ⁰Tₙ = base · A₁(q₁) ⋯ Aₙ(qₙ), then · tool.

use super::super::model::chain::{apply_motion, Iso, Robot, RobotError};

/// The tool pose base·A₁⋯Aₙ·tool. `q` has one entry per joint (rad or m).
pub fn fk(robot: &Robot, q: &[f64]) -> Result<Iso, RobotError> {
    robot.check_q(q)?;
    Ok(fk_unchecked(robot, q))
}

/// [`fk`] without the size check, for hot loops that checked once.
#[inline]
pub fn fk_unchecked(robot: &Robot, q: &[f64]) -> Iso {
    let mut t = *robot.fixed_before(0);
    for (i, j) in robot.joints.iter().enumerate() {
        apply_motion(&mut t, j.kind, &j.axis, robot.is_z(i), q[i] + j.offset);
        t *= if i + 1 < robot.n() { robot.fixed_before(i + 1) } else { robot.fixed_after_last() };
    }
    if robot.n() == 0 {
        return *robot.fixed_before(0);
    }
    t
}

/// Frames 0..=n in the world frame: frame 0 is the base, frame i follows link i (without the tool).
pub fn frames(robot: &Robot, q: &[f64]) -> Result<Vec<Iso>, RobotError> {
    robot.check_q(q)?;
    let mut out = Vec::with_capacity(robot.n() + 1);
    out.push(robot.base);
    let mut t = robot.base;
    for (i, j) in robot.joints.iter().enumerate() {
        t *= j.pre;
        apply_motion(&mut t, j.kind, &j.axis, robot.is_z(i), q[i] + j.offset);
        t *= j.post;
        out.push(t);
    }
    Ok(out)
}

/// Frame k (0..=n) in the world frame: ⁰Tₖ = base·A₁⋯Aₖ.
pub fn frame(robot: &Robot, q: &[f64], k: usize) -> Result<Iso, RobotError> {
    if k > robot.n() {
        return Err(RobotError::FrameIndex { n: robot.n(), found: k });
    }
    Ok(frames(robot, q)?[k])
}
