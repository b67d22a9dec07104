//! Recursive Newton–Euler inverse dynamics (lecture 4, "Rekursiver Newton-Euler Algorithmus"; Luh, Walker,
//! Paul 1980), in body frames: τ = M(q)q̈ + C(q, q̇)q̇ + g(q) (+ the drives' G²Jm q̈, G²B q̇, |G|Tc, where given)
//! (+ Jᵀ·W for a wrench W the tool exerts on its surroundings).

use nalgebra::{Vector3, Vector6};

use super::{body_transform, check, DynamicsError};
use crate::engine::model::{JointKind, Robot};

/// Options of one inverse dynamics evaluation.
#[derive(Clone, Copy, Debug)]
pub struct RneOptions {
    /// Gravity acceleration in the world frame (m/s²); `None` uses the robot's.
    pub gravity: Option<Vector3<f64>>,
    /// Include the drives (motor inertia and friction) where they are given.
    pub drives: bool,
    /// A wrench [f; m] (N, N·m) that the tool exerts on its surroundings, in the world frame, m about the
    /// tool point.
    pub wrench: Option<Vector6<f64>>,
}

impl Default for RneOptions {
    fn default() -> Self {
        RneOptions { gravity: None, drives: true, wrench: None }
    }
}

/// Joint torques (N·m, or N for prismatic joints) for positions q, velocities q̇ and accelerations q̈.
pub fn rne(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], opts: &RneOptions) -> Result<Vec<f64>, DynamicsError> {
    check(robot, "q", q)?;
    check(robot, "qd", qd)?;
    check(robot, "qdd", qdd)?;
    let mut tau = vec![0.0; robot.n()];
    rne_into(robot, q, qd, qdd, opts, &mut tau);
    Ok(tau)
}

/// [`rne`] into a caller's slice (sizes checked by the caller; no allocation for up to 16 joints).
pub fn rne_into(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], opts: &RneOptions, tau: &mut [f64]) {
    const MAX: usize = 16;
    let n = robot.n();
    if n > MAX {
        let mut heap = vec![State::default(); n];
        return rne_impl(robot, q, qd, qdd, opts, tau, &mut heap);
    }
    let mut states = [State::default(); MAX];
    rne_impl(robot, q, qd, qdd, opts, tau, &mut states[..n]);
}

#[derive(Clone, Copy, Default)]
struct State {
    rot: nalgebra::Matrix3<f64>, // body i−1 → body i rotation (columns: body i axes in i−1)
    pos: Vector3<f64>,           // origin of body i in body i−1
    force: Vector3<f64>,         // inertial force of body i (body frame)
    moment: Vector3<f64>,        // inertial moment about its origin
}

fn rne_impl(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], opts: &RneOptions, tau: &mut [f64], st: &mut [State]) {
    let n = robot.n();
    let g = opts.gravity.unwrap_or(robot.gravity);
    // body 0's parent is the world: start with ω = 0 and the base accelerating upwards against gravity
    let mut w = Vector3::zeros();
    let mut wd = Vector3::zeros();
    let mut vd = -g;
    for i in 0..n {
        let t = body_transform(robot, i, q[i]);
        let r = *t.rotation.matrix();
        let p = t.translation.vector;
        let rt = r.transpose();
        let a = robot.joints[i].axis.into_inner();
        // acceleration of body i's origin from the parent's motion
        let vd_parent = vd + wd.cross(&p) + w.cross(&w.cross(&p));
        let w_in = rt * w;
        let (wi, wdi, vdi) = match robot.joints[i].kind {
            JointKind::Revolute => {
                let wi = w_in + a * qd[i];
                (wi, rt * wd + w_in.cross(&(a * qd[i])) + a * qdd[i], rt * vd_parent)
            }
            JointKind::Prismatic => (w_in, rt * wd, rt * vd_parent + w_in.cross(&(a * qd[i])) * 2.0 + a * qdd[i]),
        };
        let body = robot.body(i);
        let c = body.com;
        let ac = vdi + wdi.cross(&c) + wi.cross(&wi.cross(&c));
        let f = ac * body.mass;
        let nm = body.inertia * wdi + wi.cross(&(body.inertia * wi));
        st[i] = State { rot: r, pos: p, force: f, moment: nm + c.cross(&f) };
        w = wi;
        wd = wdi;
        vd = vdi;
    }
    // backward: the wrench each body passes to its parent, in its own frame
    let (mut f, mut m) = (Vector3::zeros(), Vector3::zeros());
    if let Some(wr) = opts.wrench {
        // the tool pushes on its surroundings with W, so the chain carries W at the tool point
        let pose = crate::engine::kinematics::fk::fk_unchecked(robot, q);
        let last = crate::engine::kinematics::fk::frames(robot, q)
            .map(|fr| fr[n] * robot.joints[n - 1].post.inverse())
            .unwrap_or(pose);
        let rinv = last.rotation.inverse();
        let force = rinv * Vector3::new(wr[0], wr[1], wr[2]);
        let moment = rinv * Vector3::new(wr[3], wr[4], wr[5]);
        let tool_point = rinv * (pose.translation.vector - last.translation.vector);
        f = force;
        m = moment + tool_point.cross(&force);
    }
    for i in (0..n).rev() {
        let s = &st[i];
        if i + 1 < n {
            let child = &st[i + 1];
            let fc = child.rot * f;
            m = child.rot * m + child.pos.cross(&fc);
            f = fc;
        }
        f += s.force;
        m += s.moment;
        let a = robot.joints[i].axis.into_inner();
        tau[i] = match robot.joints[i].kind {
            JointKind::Revolute => m.dot(&a),
            JointKind::Prismatic => f.dot(&a),
        };
        if opts.drives {
            tau[i] += robot.links()[i + 1].drive.torque(qd[i], qdd[i]);
        }
    }
}
