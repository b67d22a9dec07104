//! Recursive Newton–Euler inverse dynamics (lecture 4, "Rekursiver Newton-Euler Algorithmus"; Luh, Walker,
//! Paul 1980), in body frames: τ = M(q)q̈ + C(q, q̇)q̇ + g(q) (+ the drives' G²Jm q̈, G²B q̇, |G|Tc, where given)
//! (+ Jᵀ·W for a wrench W the tool exerts on its surroundings).

use nalgebra::{Vector3, Vector6};

use super::small::{add, axpy, body_rt, cross, dot, mul, rows, scale, tmul, v3, with_scratch, M3, V3};
use super::{check, DynamicsError};
use crate::engine::model::{JointKind, Robot};
use crate::engine::spatial::trig::{Arith, Fused, Plain};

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

/// [`rne`] into a caller's slice (sizes checked by the caller; no allocation after the first call on a thread).
pub fn rne_into(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], opts: &RneOptions, tau: &mut [f64]) {
    with_scratch(&SCRATCH, robot.n(), |st| rne_impl(robot, q, qd, qdd, opts, tau, st));
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Vec<State>> = const { std::cell::RefCell::new(Vec::new()) };
}

#[derive(Clone, Copy, Default)]
struct State {
    rot: M3,    // body i−1 → body i rotation (columns: body i axes in i−1)
    pos: V3,    // origin of body i in body i−1
    force: V3,  // inertial force of body i (body frame)
    moment: V3, // inertial moment about its origin
}

fn rne_impl(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], opts: &RneOptions, tau: &mut [f64], st: &mut [State]) {
    #[cfg(target_arch = "x86_64")]
    if crate::engine::spatial::trig::has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        return unsafe { rne_fused(robot, q, qd, qdd, opts, tau, st) };
    }
    rne_body::<Plain>(robot, q, qd, qdd, opts, tau, st)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma,avx2")]
unsafe fn rne_fused(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: &RneOptions,
    tau: &mut [f64],
    st: &mut [State],
) {
    rne_body::<Fused>(robot, q, qd, qdd, opts, tau, st)
}

#[inline(always)]
fn rne_body<A: Arith>(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: &RneOptions,
    tau: &mut [f64],
    st: &mut [State],
) {
    let n = robot.n();
    let g = opts.gravity.unwrap_or(robot.gravity);
    // body 0's parent is the world: start with ω = 0 and the base accelerating upwards against gravity
    let mut w: V3 = [0.0; 3];
    let mut wd: V3 = [0.0; 3];
    let mut vd: V3 = [-g.x, -g.y, -g.z];
    for i in 0..n {
        let (r, p) = body_rt::<A>(robot, i, q[i]);
        let z = robot.steps()[i].z;
        let a = v3(&robot.joints[i].axis.into_inner());
        // acceleration of body i's origin from the parent's motion
        let vd_parent = add(add(vd, cross::<A>(wd, p)), cross::<A>(w, cross::<A>(w, p)));
        let w_in = tmul::<A>(&r, w);
        // w × (a·q̇) and x + s·a, short for the usual axis a = z
        let cross_axis = |w: V3, s: f64| if z { [w[1] * s, -(w[0] * s), 0.0] } else { cross::<A>(w, scale(a, s)) };
        let along = |x: V3, s: f64| if z { [x[0], x[1], x[2] + s] } else { axpy::<A>(x, s, a) };
        let (wi, wdi, vdi) = match robot.joints[i].kind {
            JointKind::Revolute => {
                let wi = along(w_in, qd[i]);
                let wdi = along(add(tmul::<A>(&r, wd), cross_axis(w_in, qd[i])), qdd[i]);
                (wi, wdi, tmul::<A>(&r, vd_parent))
            }
            JointKind::Prismatic => {
                let vdi = along(add(tmul::<A>(&r, vd_parent), scale(cross_axis(w_in, qd[i]), 2.0)), qdd[i]);
                (w_in, tmul::<A>(&r, wd), vdi)
            }
        };
        let body = robot.body(i);
        let c = v3(&body.com);
        let inertia = rows(&body.inertia);
        let ac = add(add(vdi, cross::<A>(wdi, c)), cross::<A>(wi, cross::<A>(wi, c)));
        let f = scale(ac, body.mass);
        let nm = add(mul::<A>(&inertia, wdi), cross::<A>(wi, mul::<A>(&inertia, wi)));
        st[i] = State { rot: r, pos: p, force: f, moment: add(nm, cross::<A>(c, f)) };
        w = wi;
        wd = wdi;
        vd = vdi;
    }
    // backward: the wrench each body passes to its parent, in its own frame
    let (mut f, mut m): (V3, V3) = ([0.0; 3], [0.0; 3]);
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
        f = v3(&force);
        m = v3(&(moment + tool_point.cross(&force)));
    }
    for i in (0..n).rev() {
        if i + 1 < n {
            let child = &st[i + 1];
            let fc = mul::<A>(&child.rot, f);
            m = add(mul::<A>(&child.rot, m), cross::<A>(child.pos, fc));
            f = fc;
        }
        let s = &st[i];
        f = add(f, s.force);
        m = add(m, s.moment);
        let along = |x: V3| {
            if robot.steps()[i].z {
                x[2]
            } else {
                dot::<A>(x, v3(&robot.joints[i].axis.into_inner()))
            }
        };
        tau[i] = match robot.joints[i].kind {
            JointKind::Revolute => along(m),
            JointKind::Prismatic => along(f),
        };
        if opts.drives {
            tau[i] += robot.links()[i + 1].drive.torque(qd[i], qdd[i]);
        }
    }
}
