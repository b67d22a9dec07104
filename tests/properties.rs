//! Property tests (proptest, with shrinking) on the engine: rotation, quaternion and Euler round trips over
//! all conventions, fk(ik(T)) ≈ T wherever IK reports success, the Jacobian against finite differences,
//! M symmetric positive definite, fdyn ∘ rne = identity, PTP moves within their limits, and planned paths
//! collision-free under an independent dense re-check.

mod common;

use std::sync::OnceLock;

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use robo_engine::collision::{self, Obstacle, Solid, World};
use robo_engine::dynamics::{crba, fdyn, rne};
use robo_engine::kinematics::jacobian::{self, JacobianFrame};
use robo_engine::kinematics::{fk, ik};
use robo_engine::model::chain::Iso;
use robo_engine::model::Robot;
use robo_engine::planning::{self, Options, Problem};
use robo_engine::spatial::{euler, quaternion};
use robo_engine::trajectory::{Ptp, PtpSpec, Shape, Sync, Trajectory};

const PI: f64 = std::f64::consts::PI;

fn robot(name: &str) -> &'static Robot {
    static ROBOTS: OnceLock<Vec<(String, Robot)>> = OnceLock::new();
    let all = ROBOTS.get_or_init(|| {
        ["planar2", "planar3", "scara", "puma560", "stanford", "panda", "ur5"]
            .iter()
            .map(|n| (n.to_string(), common::stdlib_robot(n)))
            .collect()
    });
    &all.iter().find(|(n, _)| n == name).expect("a stdlib robot").1
}

/// Joint values inside the limits (or ±3), from unit fractions.
fn q_of(robot: &Robot, u: &[f64]) -> Vec<f64> {
    robot
        .joints
        .iter()
        .zip(u)
        .map(|(j, s)| {
            let (lo, hi) = j.limits.unwrap_or((-3.0, 3.0));
            lo + s * (hi - lo)
        })
        .collect()
}

/// The angle between two orientations, accurate near 0 (atan2 of sin and cos; acos of the trace loses half
/// the digits there).
fn angle_between(a: &Iso, b: &Iso) -> f64 {
    let d = a.rotation.transpose() * b.rotation;
    let m = d.matrix();
    let s = Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]).norm() / 2.0;
    let c = (m.trace() - 1.0) / 2.0;
    s.atan2(c)
}

fn units(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(0.02f64..0.98, n)
}

fn config() -> ProptestConfig {
    ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn euler_angles_round_trip_in_every_convention(conv in 0usize..12, a in -PI..PI, b in -PI..PI, c in -PI..PI) {
        let conv = euler::Convention::parse(euler::ALL[conv]).unwrap();
        let r = euler::to_rotation(conv, [a, b, c]);
        prop_assert!((r.matrix().transpose() * r.matrix() - Matrix3::identity()).abs().max() < 1e-14);
        for s in euler::from_rotation(&r, conv).solutions {
            let back = euler::to_rotation(conv, s);
            prop_assert!((back.matrix() - r.matrix()).abs().max() < 1e-9, "{:?} → {:?}", [a, b, c], s);
        }
    }

    #[test]
    fn quaternions_round_trip_and_rotate_like_their_matrix(axis in proptest::array::uniform3(-1.0f64..1.0), angle in -PI..PI, v in proptest::array::uniform3(-5.0f64..5.0)) {
        let axis = Vector3::from(axis);
        prop_assume!(axis.norm() > 1e-3);
        let r = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let q = quaternion::from_rotation(&r);
        prop_assert!((q.norm() - 1.0).abs() < 1e-12);
        prop_assert!((quaternion::to_rotation(&q).matrix() - r.matrix()).abs().max() < 1e-12);
        let v = Vector3::from(v);
        prop_assert!((quaternion::rotate(&q, &v) - r * v).norm() < 1e-12);
        // −q is the same rotation
        prop_assert!((quaternion::to_rotation(&-q).matrix() - r.matrix()).abs().max() < 1e-12);
    }

    #[test]
    fn the_jacobian_is_the_derivative_of_fk(which in 0usize..7, u in units(7)) {
        let name = ["planar2", "planar3", "scara", "puma560", "stanford", "panda", "ur5"][which];
        let robot = robot(name);
        let q = q_of(robot, &u);
        let j = jacobian::jacobian(robot, &q, JacobianFrame::World).unwrap();
        let h = 1e-6;
        for i in 0..robot.n() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let (tp, tm) = (fk::fk(robot, &qp).unwrap(), fk::fk(robot, &qm).unwrap());
            let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
            let d = tp.rotation.matrix() * tm.rotation.matrix().transpose();
            let w = Vector3::new(d[(2, 1)] - d[(1, 2)], d[(0, 2)] - d[(2, 0)], d[(1, 0)] - d[(0, 1)]) * 0.5 / (2.0 * h);
            for k in 0..3 {
                prop_assert!((j[(k, i)] - v[k]).abs() < 1e-6, "{name} column {i} row {k}");
                prop_assert!((j[(k + 3, i)] - w[k]).abs() < 1e-6, "{name} column {i} row {}", k + 3);
            }
        }
    }

    #[test]
    fn ik_reaches_what_it_reports(which in 0usize..3, u in units(7), start in units(7)) {
        let name = ["puma560", "ur5", "panda"][which];
        let robot = robot(name);
        let target = fk::fk(robot, &q_of(robot, &u)).unwrap();
        let opts = ik::Options { q0: Some(q_of(robot, &start)), restarts: 3, ..ik::Options::default() };
        if let Ok(sol) = ik::solve(robot, &ik::Target::Pose(target), &opts) {
            let reached: Iso = fk::fk(robot, &sol.q).unwrap();
            let dp = (reached.translation.vector - target.translation.vector).norm();
            let dr = angle_between(&reached, &target);
            prop_assert!(dp < 1e-9 && dr < 1e-9, "{name}: reported success {} m, {} rad away", dp, dr);
            prop_assert!((dp - sol.position_error).abs() < 1e-9);
            for (k, j) in robot.joints.iter().enumerate() {
                if let Some((lo, hi)) = j.limits {
                    prop_assert!(sol.q[k] >= lo - 1e-9 && sol.q[k] <= hi + 1e-9, "{name}: joint {k} outside its limits");
                }
            }
        }
    }

    #[test]
    fn the_mass_matrix_is_spd_and_fdyn_inverts_rne(u in units(6), qd in proptest::collection::vec(-2.0f64..2.0, 6), qdd in proptest::collection::vec(-5.0f64..5.0, 6)) {
        let robot = robot("puma560");
        let q = q_of(robot, &u);
        let m = crba::mass_matrix(robot, &q, true).unwrap();
        prop_assert!((&m - m.transpose()).abs().max() < 1e-12 * m.abs().max());
        prop_assert!(m.clone().cholesky().is_some(), "M is positive definite");
        let tau = rne::rne(robot, &q, &qd, &qdd, &rne::RneOptions::default()).unwrap();
        let back = fdyn::fdyn(robot, &q, &qd, &tau, true, None).unwrap();
        for k in 0..6 {
            prop_assert!((back[k] - qdd[k]).abs() < 1e-8 * (1.0 + qdd[k].abs()), "joint {k}: {} vs {}", back[k], qdd[k]);
        }
        // M q̈ is the part of τ that depends on q̈
        let bias = rne::rne(robot, &q, &qd, &[0.0; 6], &rne::RneOptions::default()).unwrap();
        let mq = &m * nalgebra::DVector::from_column_slice(&qdd);
        for k in 0..6 {
            prop_assert!((tau[k] - bias[k] - mq[k]).abs() < 1e-9 * (1.0 + tau[k].abs()));
        }
    }

    #[test]
    fn ptp_moves_keep_their_limits(n in 1usize..5, seed in proptest::collection::vec((-3.0f64..3.0, -3.0f64..3.0, 0.2f64..3.0, 0.2f64..10.0), 5), sine in any::<bool>(), sync in 0usize..3) {
        let take = |f: fn(&(f64, f64, f64, f64)) -> f64| seed.iter().take(n).map(f).collect::<Vec<f64>>();
        let (from, to, vmax, amax) = (take(|s| s.0), take(|s| s.1), take(|s| s.2), take(|s| s.3));
        let spec = PtpSpec {
            from: from.clone(), to: to.clone(), vmax: vmax.clone(), amax: amax.clone(),
            v0: vec![0.0; n], v1: vec![0.0; n],
            shape: if sine { Shape::Sine } else { Shape::Trapezoid },
            sync: [Sync::None, Sync::Time, Sync::Full][sync], duration: None,
        };
        let m = Ptp::new(&spec).unwrap();
        let te = m.duration();
        let times: Vec<f64> = (0..=400).map(|k| te * k as f64 / 400.0).collect();
        let cols = Trajectory::Ptp(m.clone()).sample_at(&times).unwrap();
        for i in 0..n {
            prop_assert!((cols[i][0] - from[i]).abs() < 1e-12 && (cols[i][400] - to[i]).abs() < 1e-12);
            for (v, a) in cols[n + i].iter().zip(&cols[2 * n + i]) {
                prop_assert!(v.abs() <= vmax[i] * (1.0 + 1e-9) + 1e-12);
                prop_assert!(a.abs() <= amax[i] * (1.0 + 1e-9) + 1e-12);
            }
        }
    }

    #[test]
    fn planned_paths_are_free_under_a_dense_recheck(cx in 0.6f64..1.4, cy in 0.3f64..1.2, r in 0.05f64..0.2, seed in 0u64..1000) {
        let robot = robot("planar2");
        let world = World { obstacles: vec![Obstacle { solid: Solid::Sphere { radius: r }, pose: Iso::translation(cx, cy, 0.0) }] };
        let (start, goal) = ([-0.3, 0.2], [2.0, -0.4]);
        let free = |q: &[f64]| !collision::collides(robot, 0.0, &world, q).unwrap();
        prop_assume!(free(&start) && free(&goal));
        let problem = Problem { robot, radius: 0.0, world: &world, self_collision: false };
        let opts = Options { seed, max_iterations: 20_000, ..Options::default() };
        if let Ok(path) = planning::rrt_connect(&problem, &start, &goal, &opts) {
            prop_assert_eq!(&path.waypoints[0], &start.to_vec());
            prop_assert_eq!(path.waypoints.last().unwrap(), &goal.to_vec());
            for w in path.waypoints.windows(2) {
                let biggest = w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                let steps = ((biggest / 0.1f64.to_radians()).ceil() as usize).max(1);
                for k in 0..=steps {
                    let s = k as f64 / steps as f64;
                    let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
                    prop_assert!(free(&q), "blocked at {:?}", q);
                }
            }
        }
    }
}
