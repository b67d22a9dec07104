//! Recursive Newton–Euler inverse dynamics (lecture 4, "Rekursiver Newton-Euler Algorithmus"; Luh, Walker,
//! Paul 1980), in body frames: τ = M(q)q̈ + C(q, q̇)q̇ + g(q) (+ the drives' G²Jm q̈, G²B q̇, |G|Tc, where given)
//! (+ Jᵀ·W for a wrench W the tool exerts on its surroundings).

use nalgebra::{Vector3, Vector6};

use super::small::{add, axpy, cross, mul, scale, tmul, v3, with_scratch, M3, V3};
use super::{check, DynamicsError};
use crate::model::Robot;
use crate::spatial::trig::Plain;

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
    let n = robot.n();
    let g = opts.gravity.unwrap_or(robot.gravity);
    let tip = opts.wrench.map(|w| tip_wrench(robot, q, &w)).unwrap_or([[0.0; 3]; 2]);
    let chain = robot.zbodies();
    let motion = Motion { q: &q[..n], qd: &qd[..n], qdd: &qdd[..n], gravity: v3(&g), tip };
    let tau = &mut tau[..n];
    #[cfg(target_arch = "x86_64")]
    if crate::spatial::trig::has_fma() {
        // SAFETY: the CPU has FMA and AVX2 (checked just above)
        with_scratch(&WIDE, n, |st| unsafe { wide::rne(chain, robot.offsets4(), &motion, tau, st) });
    } else {
        with_scratch(&SCRATCH, n, |st| rne_scalar(chain, &motion, tau, st));
    }
    #[cfg(not(target_arch = "x86_64"))]
    with_scratch(&SCRATCH, n, |st| rne_scalar(chain, &motion, tau, st));
    if opts.drives {
        for (i, t) in tau.iter_mut().enumerate() {
            *t += robot.links()[i + 1].drive.torque(qd[i], qdd[i]);
        }
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Vec<State>> = const { std::cell::RefCell::new(Vec::new()) };
    #[cfg(target_arch = "x86_64")]
    static WIDE: std::cell::RefCell<Vec<wide::State>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// What the Newton–Euler kernels are given: the joint positions, velocities and accelerations (one per
/// record), gravity in the world frame, and the tip wrench [f; m] in body n′.
struct Motion<'a> {
    q: &'a [f64],
    qd: &'a [f64],
    qdd: &'a [f64],
    gravity: V3,
    tip: [V3; 2],
}

/// The wrench the chain carries at the tip for a wrench W the tool exerts on its surroundings (world
/// frame, moment about the tool point): W itself, in body frame n′, with the moment about its origin.
fn tip_wrench(robot: &Robot, q: &[f64], wr: &Vector6<f64>) -> [V3; 2] {
    let n = robot.n();
    let pose = crate::kinematics::fk::fk_unchecked(robot, q);
    let last =
        crate::kinematics::fk::frames(robot, q).map(|fr| fr[n] * robot.joints[n - 1].post.inverse()).unwrap_or(pose);
    let to_body = (last.rotation * robot.tip_align()).inverse();
    let force = to_body * Vector3::new(wr[0], wr[1], wr[2]);
    let moment = to_body * Vector3::new(wr[3], wr[4], wr[5]);
    let tool_point = to_body * (pose.translation.vector - last.translation.vector);
    [v3(&force), v3(&(moment + tool_point.cross(&force)))]
}

/// What the backward pass needs of body i: its rotation from body i−1 (rows), its origin there, and its
/// inertial force and moment about its origin, all in its own frame.
#[derive(Clone, Copy, Default)]
struct State {
    rot: M3,
    pos: V3,
    force: V3,
    moment: V3,
}

/// Newton–Euler on [`ZBody`](crate::dynamics::ZBody) records, three lanes by hand: the kernel for CPUs
/// without AVX2 and FMA, and the reference the four-lane kernel is tested against.
fn rne_scalar(chain: &[crate::dynamics::ZBody], motion: &Motion, tau: &mut [f64], st: &mut [State]) {
    type A = Plain;
    let Motion { q, qd, qdd, gravity: g, tip } = *motion;
    let n = chain.len();
    // body 0's parent is the world: start with ω = 0 and the base accelerating upwards against gravity
    let (mut w, mut wd, mut vd): (V3, V3, V3) = ([0.0; 3], [0.0; 3], scale(g, -1.0));
    for (i, b) in chain.iter().enumerate() {
        let x = q[i] + b.offset;
        let three = |v: &[f64; 4]| [v[0], v[1], v[2]];
        let (r, p) = if b.prismatic {
            (b.rows.map(|row| three(&row)), axpy::<A>(three(&b.pos), x, three(&b.cols[2])))
        } else {
            let (s, c) = crate::spatial::trig::sin_cos(x);
            let r = b.rows.map(|row| [row[0] * c + row[1] * s, row[1] * c - row[0] * s, row[2]]);
            (r, three(&b.pos))
        };
        // acceleration of body i's origin from the parent's motion
        let vd_parent = add(add(vd, cross::<A>(wd, p)), cross::<A>(w, cross::<A>(w, p)));
        let w_in = tmul::<A>(&r, w);
        // w × z·s
        let z_cross = |w: V3, s: f64| [w[1] * s, -(w[0] * s), 0.0];
        let plus_z = |x: V3, s: f64| [x[0], x[1], x[2] + s];
        let (wi, wdi, vdi) = if b.prismatic {
            let vdi = plus_z(add(tmul::<A>(&r, vd_parent), z_cross(w_in, 2.0 * qd[i])), qdd[i]);
            (w_in, tmul::<A>(&r, wd), vdi)
        } else {
            let wdi = plus_z(add(tmul::<A>(&r, wd), z_cross(w_in, qd[i])), qdd[i]);
            (plus_z(w_in, qd[i]), wdi, tmul::<A>(&r, vd_parent))
        };
        let c = three(&b.com);
        let inertia = b.inertia.map(|row| three(&row));
        let ac = add(add(vdi, cross::<A>(wdi, c)), cross::<A>(wi, cross::<A>(wi, c)));
        let f = scale(ac, b.mass);
        let nm = add(mul::<A>(&inertia, wdi), cross::<A>(wi, mul::<A>(&inertia, wi)));
        st[i] = State { rot: r, pos: p, force: f, moment: add(nm, cross::<A>(c, f)) };
        (w, wd, vd) = (wi, wdi, vdi);
    }
    // backward: the wrench each body passes to its parent, in its own frame
    let [mut f, mut m] = tip;
    for i in (0..n).rev() {
        if i + 1 < n {
            let child = &st[i + 1];
            let fc = mul::<A>(&child.rot, f);
            m = add(mul::<A>(&child.rot, m), cross::<A>(child.pos, fc));
            f = fc;
        }
        f = add(f, st[i].force);
        m = add(m, st[i].moment);
        tau[i] = if chain[i].prismatic { f[2] } else { m[2] };
    }
}

/// The same recursion four lanes wide.
#[cfg(target_arch = "x86_64")]
mod wide {
    use super::Motion;
    use crate::dynamics::ZBody;
    use crate::simd::{load3, F4};

    /// Body i's rotation from body i−1 (columns), its origin there (and its lanes as y, z, x), its inertial
    /// force and moment about its origin.
    #[derive(Clone, Copy, Default)]
    pub(super) struct State {
        cols: [F4; 3],
        pos: F4,
        pos_yzx: F4,
        force: F4,
        moment: F4,
        /// sin and cos of the joint angle, computed four joints at a time before the recursion
        sin: f64,
        cos: f64,
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn rne(chain: &[ZBody], offsets4: &[[f64; 4]], motion: &Motion, tau: &mut [f64], st: &mut [State]) {
        let Motion { q, qd, qdd, gravity: g, tip } = *motion;
        let n = chain.len();
        let (st, tau, q, qd, qdd) = (&mut st[..n], &mut tau[..n], &q[..n], &qd[..n], &qdd[..n]);
        for start in (0..n).step_by(4) {
            let (s, c) = crate::spatial::trig::sin_cos_joints4(&q[start..n.min(start + 4)], &offsets4[start / 4]);
            for (k, state) in st[start..].iter_mut().take(4).enumerate() {
                (state.sin, state.cos) = (s[k], c[k]);
            }
        }
        let (mut w, mut wd, mut vd) = (F4::default(), F4::default(), F4::new(-g[0], -g[1], -g[2], 0.0));
        for (i, b) in chain.iter().enumerate() {
            let x = q[i] + b.offset;
            let bc = load3(&b.cols);
            // rows and columns of R = B·Rz(x) (B for a prismatic joint), and the origin
            let (rows, cols, p) = if b.prismatic {
                (load3(&b.rows), bc, bc[2].madd(F4::splat(x), F4::load(&b.pos)))
            } else {
                let (s, c) = (st[i].sin, st[i].cos);
                let (cc, ss) = (F4::new(c, c, 1.0, 0.0), F4::new(s, -s, 0.0, 0.0));
                let row = |k: usize| F4::load(&b.rows_swapped[k]).madd(ss, F4::load(&b.rows[k]).mul(cc));
                let (sv, cv) = (F4::splat(s), F4::splat(c));
                let cols = [bc[1].madd(sv, bc[0].mul(cv)), bc[1].mul(cv).sub(bc[0].mul(sv)), bc[2]];
                ([row(0), row(1), row(2)], cols, F4::load(&b.pos))
            };
            let p_yzx = p.yzx();
            // acceleration of body i's origin from the parent's motion
            let vd_parent = vd.add(wd.cross_pre(p, p_yzx)).add(w.cross(w.cross_pre(p, p_yzx)));
            let w_in = w.times(&rows);
            let (qd_i, qdd_i) = (qd[i], qdd[i]);
            let (wi, wdi, vdi) = if b.prismatic {
                let coriolis = w_in.yx().mul(F4::new(2.0 * qd_i, -2.0 * qd_i, 0.0, 0.0));
                (w_in, wd.times(&rows), vd_parent.times(&rows).add(coriolis).add(F4::new(0.0, 0.0, qdd_i, 0.0)))
            } else {
                // ω̇ = Rᵀω̇ + Rᵀω × z q̇ + z q̈
                let wdi =
                    w_in.yx().madd(F4::new(qd_i, -qd_i, 0.0, 0.0), wd.times(&rows).add(F4::new(0.0, 0.0, qdd_i, 0.0)));
                (w_in.add(F4::new(0.0, 0.0, qd_i, 0.0)), wdi, vd_parent.times(&rows))
            };
            let c = F4::load(&b.com);
            let c_yzx = c.yzx();
            let inertia = load3(&b.inertia);
            let ac = vdi.add(wdi.cross_pre(c, c_yzx)).add(wi.cross(wi.cross_pre(c, c_yzx)));
            let f = ac.mul(F4::splat(b.mass));
            let moment = wdi.times(&inertia).add(wi.cross(wi.times(&inertia))).add(c.cross(f));
            st[i] = State { cols, pos: p, pos_yzx: p_yzx, force: f, moment, ..st[i] };
            (w, wd, vd) = (wi, wdi, vdi);
        }
        // backward: the wrench each body passes to its parent, in its own frame
        let (mut f, mut m) =
            (F4::new(tip[0][0], tip[0][1], tip[0][2], 0.0), F4::new(tip[1][0], tip[1][1], tip[1][2], 0.0));
        for i in (0..n).rev() {
            if i + 1 < n {
                let child = &st[i + 1];
                let fc = f.times(&child.cols);
                // p × fc = −fc × p
                m = m.times(&child.cols).sub(fc.cross_pre(child.pos, child.pos_yzx));
                f = fc;
            }
            f = f.add(st[i].force);
            m = m.add(st[i].moment);
            tau[i] = if chain[i].prismatic { f.z() } else { m.z() };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::testing::{close, on_random_chains};

    /// The four-lane kernel and the three-lane one (which CPUs without AVX2 run) give the same torques, on
    /// chains of every length up to 9, both joint kinds and any axis.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_wide_kernel_equals_the_scalar_one() {
        if !crate::spatial::trig::has_fma() {
            return;
        }
        on_random_chains(7, |robot, q, qd, qdd| {
            let n = q.len();
            let g = [0.3, -1.0, -9.81];
            let tip = [[1.0, -2.0, 0.5], [0.2, 0.1, -0.3]];
            let motion = Motion { q, qd, qdd, gravity: g, tip };
            let (mut wide_tau, mut scalar_tau) = (vec![0.0; n], vec![0.0; n]);
            let mut st = vec![wide::State::default(); n];
            // SAFETY: has_fma() checked the CPU
            unsafe { wide::rne(robot.zbodies(), robot.offsets4(), &motion, &mut wide_tau, &mut st) };
            let mut st = vec![State::default(); n];
            rne_scalar(robot.zbodies(), &motion, &mut scalar_tau, &mut st);
            assert!(close(&wide_tau, &scalar_tau), "n = {n}: {wide_tau:?} vs {scalar_tau:?}");
        });
    }
}
