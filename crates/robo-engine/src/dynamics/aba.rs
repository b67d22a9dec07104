//! Forward dynamics by the articulated-body algorithm (Featherstone, "Rigid Body Dynamics Algorithms", §7.3):
//! O(n) in the joints, against the O(n³) of the mass matrix and its factorisation. Three passes over the
//! chain: velocities and bias forces outwards, articulated inertias inwards, accelerations outwards.
//!
//! Everything is in world-origin Plücker coordinates, as in the CRBA: a motion is [ω; v] with v the
//! velocity of the body point at the world origin, a force [n; f] with n about the origin. Then an
//! articulated inertia passes to the parent unchanged (no transform between bodies), and only the joint
//! axes S_i = [z_i; o_i × z_i] (revolute) or [0; z_i] (prismatic) move with q: Ṡ_i = v_i × S_i.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::DynamicsError;
use crate::model::Robot;

/// One body's records between the passes.
#[derive(Clone, Copy, Default)]
struct Record {
    /// The joint's motion subspace.
    s: Vector6<f64>,
    /// The velocity-product acceleration v × S q̇.
    c: Vector6<f64>,
    /// Articulated inertia.
    ia: Matrix6<f64>,
    /// Articulated bias force.
    pa: Vector6<f64>,
    /// Iᴬ S, Sᵀ Iᴬ S (+ the drive's reflected inertia), τ − Sᵀ pᴬ (− the drive's friction).
    u: Vector6<f64>,
    d: f64,
    tu: f64,
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Vec<Record>> = const { std::cell::RefCell::new(Vec::new()) };
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

fn six(a: Vector3<f64>, b: Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

fn halves(v: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]))
}

/// The motion cross product v × m.
fn cross_motion(v: &Vector6<f64>, m: &Vector6<f64>) -> Vector6<f64> {
    let ((w, vl), (mw, mv)) = (halves(v), halves(m));
    six(w.cross(&mw), w.cross(&mv) + vl.cross(&mw))
}

/// The force cross product v ×* f.
fn cross_force(v: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let ((w, vl), (n, fl)) = (halves(v), halves(f));
    six(w.cross(&n) + vl.cross(&fl), w.cross(&fl))
}

/// q̈ for torques τ at (q, q̇) by the articulated-body algorithm. `drives` includes motor inertia and
/// friction where given; `gravity` replaces the robot's.
pub fn aba(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
) -> Result<Vec<f64>, DynamicsError> {
    super::fdyn::fdyn_with(robot, q, qd, tau, drives, gravity, super::fdyn::Method::Aba)
}

/// [`aba`] into a caller's slice (sizes checked by the caller; no allocation after the first call on a
/// thread).
pub fn aba_into(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    drives: bool,
    gravity: Option<Vector3<f64>>,
    qdd: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = robot.n();
    let chain = robot.zbodies();
    let g = gravity.unwrap_or(robot.gravity);
    let links = robot.links();
    super::small::with_scratch(&SCRATCH, n, |st| {
        // outwards: the body frames in the world, velocities, rigid inertias about the origin, bias forces
        let (mut rot, mut origin) = (Matrix3::identity(), Vector3::zeros());
        let mut v = Vector6::zeros();
        for (i, b) in chain.iter().enumerate() {
            let x = q[i] + b.offset;
            let rows = Matrix3::from_fn(|r, c| b.rows[r][c]);
            let pos = Vector3::new(b.pos[0], b.pos[1], b.pos[2]);
            let (r_local, p_local) = if b.prismatic {
                (rows, pos + rows.column(2) * x)
            } else {
                let (s, c) = x.sin_cos();
                (rows * Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0), pos)
            };
            origin += rot * p_local;
            rot *= r_local;
            let z: Vector3<f64> = rot.column(2).into_owned();
            let s = if b.prismatic { six(Vector3::zeros(), z) } else { six(z, origin.cross(&z)) };
            let vj = s * qd[i];
            v += vj;
            // the body's spatial inertia about the world origin
            let com = origin + rot * Vector3::new(b.com[0], b.com[1], b.com[2]);
            let ic = rot * Matrix3::from_fn(|r, k| b.inertia[k][r]) * rot.transpose();
            let cx = skew(&com) * b.mass;
            let mut inertia = Matrix6::zeros();
            inertia.fixed_view_mut::<3, 3>(0, 0).copy_from(&(ic + cx * skew(&com).transpose()));
            inertia.fixed_view_mut::<3, 3>(0, 3).copy_from(&cx);
            inertia.fixed_view_mut::<3, 3>(3, 0).copy_from(&cx.transpose());
            inertia.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Matrix3::identity() * b.mass));
            st[i] = Record {
                s,
                c: cross_motion(&v, &vj),
                ia: inertia,
                pa: cross_force(&v, &(inertia * v)),
                ..Record::default()
            };
        }
        // inwards: articulated inertias and bias forces, handed to the parent as they are
        for i in (0..n).rev() {
            let rec = st[i];
            let u = rec.ia * rec.s;
            let mut d = rec.s.dot(&u);
            let mut tu = tau[i] - rec.s.dot(&rec.pa);
            if drives {
                let drive = &links[i + 1].drive;
                d += drive.torque(0.0, 1.0) - drive.torque(0.0, 0.0);
                tu -= drive.torque(qd[i], 0.0);
            }
            if d.abs() <= f64::EPSILON * (1.0 + rec.ia.diagonal().amax()) {
                return Err(DynamicsError::Singular);
            }
            st[i].u = u;
            st[i].d = d;
            st[i].tu = tu;
            if i > 0 {
                let ia = rec.ia - u * (u.transpose() / d);
                let pa = rec.pa + ia * rec.c + u * (tu / d);
                st[i - 1].ia += ia;
                st[i - 1].pa += pa;
            }
        }
        // outwards: accelerations, from the world accelerating upwards against gravity
        let mut a = six(Vector3::zeros(), -g);
        for i in 0..n {
            let rec = &st[i];
            a += rec.c;
            qdd[i] = (rec.tu - rec.u.dot(&a)) / rec.d;
            a += rec.s * qdd[i];
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::testing::{close, on_random_chains};

    #[test]
    fn equals_the_mass_matrix_solve_on_random_chains() {
        on_random_chains(41, |robot, q, qd, tau| {
            for drives in [false, true] {
                let by_crba =
                    super::super::fdyn::fdyn_with(robot, q, qd, tau, drives, None, super::super::fdyn::Method::Crba)
                        .unwrap();
                let by_aba = aba(robot, q, qd, tau, drives, None).unwrap();
                let err = by_crba.iter().zip(&by_aba).map(|(a, b)| (a - b).abs() / (1.0 + a.abs())).fold(0.0, f64::max);
                // 1e-12 up to nine joints; beyond, round-off grows with the conditioning of M
                assert!(err < 1e-12 * (robot.n() as f64 / 9.0).max(1.0), "n = {}: {err:e}", robot.n());
            }
        });
    }

    #[test]
    fn inverts_newton_euler() {
        on_random_chains(43, |robot, q, qd, qdd| {
            let tau = super::super::rne(robot, q, qd, qdd, &Default::default()).unwrap();
            let back = aba(robot, q, qd, &tau, true, None).unwrap();
            assert!(close(&back, qdd), "{back:?} vs {qdd:?}");
        });
    }
}
