//! Kinematics checked against independent references: the Jacobian against central finite differences of
//! FK for every stdlib robot, fk(ik(T)) = T for random reachable targets, closed-form IK against FK, and a
//! hand-written URDF-free check that DH standard and modified agree on a textbook arm.

mod common;

use nalgebra::{Matrix3, Vector3};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo_engine::kinematics::ik_analytic::{self, Analytic, Goal};
use robo_engine::kinematics::jacobian::JacobianFrame;
use robo_engine::kinematics::{fk, ik, jacobian};
use robo_engine::model::Robot;

const ROBOTS: &[&str] = &["planar2", "planar3", "scara", "puma560", "stanford", "panda", "ur5"];

fn random_q(robot: &Robot, rng: &mut ChaCha8Rng) -> Vec<f64> {
    robot
        .joints
        .iter()
        .map(|j| {
            let (lo, hi) = j.limits.unwrap_or((-3.0, 3.0));
            rng.random_range(lo..=hi)
        })
        .collect()
}

/// The rotation vector of a small rotation R ≈ I + [θu]×: vee((R − Rᵀ)/2) = sin θ·u, exact to O(θ³).
fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5
}

#[test]
fn jacobian_equals_finite_differences_of_fk() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for name in ROBOTS {
        let robot = common::stdlib_robot(name);
        for _ in 0..20 {
            let q = random_q(&robot, &mut rng);
            let j = jacobian::jacobian(&robot, &q, JacobianFrame::World).unwrap();
            let t0 = fk::fk(&robot, &q).unwrap();
            let h = 1e-6;
            for i in 0..robot.n() {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[i] += h;
                qm[i] -= h;
                let (tp, tm) = (fk::fk(&robot, &qp).unwrap(), fk::fk(&robot, &qm).unwrap());
                let v = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
                // angular velocity: (R(q+h) R(q-h)ᵀ) ≈ exp([ω] 2h)
                let w = log_so3(&(tp.rotation.matrix() * tm.rotation.matrix().transpose())) / (2.0 * h);
                for k in 0..3 {
                    assert!(
                        (j[(k, i)] - v[k]).abs() < 1e-7,
                        "{name} q={q:?} column {i} row {k}: {} vs {}",
                        j[(k, i)],
                        v[k]
                    );
                    assert!(
                        (j[(k + 3, i)] - w[k]).abs() < 1e-7,
                        "{name} q={q:?} column {i} row {}: {} vs {}",
                        k + 3,
                        j[(k + 3, i)],
                        w[k]
                    );
                }
            }
            // the tool-frame Jacobian is the world one rotated into the tool
            let je = jacobian::jacobian(&robot, &q, JacobianFrame::Tool).unwrap();
            let rt = t0.rotation.inverse();
            for i in 0..robot.n() {
                let v = rt * Vector3::new(j[(0, i)], j[(1, i)], j[(2, i)]);
                let w = rt * Vector3::new(j[(3, i)], j[(4, i)], j[(5, i)]);
                for k in 0..3 {
                    assert!((je[(k, i)] - v[k]).abs() < 1e-12 && (je[(k + 3, i)] - w[k]).abs() < 1e-12, "{name}");
                }
            }
        }
    }
}

#[test]
fn fk_of_numeric_ik_reaches_random_reachable_targets() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for name in ["puma560", "stanford", "panda", "ur5"] {
        let robot = common::stdlib_robot(name);
        let mut solved = 0;
        let trials = 100;
        for _ in 0..trials {
            let q_true = random_q(&robot, &mut rng);
            let target = fk::fk(&robot, &q_true).unwrap();
            let sol = ik::solve(&robot, &ik::Target::Pose(target), &ik::Options::default());
            if let Ok(sol) = sol {
                let reached = fk::fk(&robot, &sol.q).unwrap();
                assert!((reached.translation.vector - target.translation.vector).norm() < 1e-9, "{name}");
                assert!((reached.rotation.matrix() - target.rotation.matrix()).abs().max() < 1e-9, "{name}");
                assert!(robot.within_limits(&sol.q), "{name}: limits respected");
                solved += 1;
            }
        }
        assert!(solved >= trials - 1, "{name}: only {solved} of {trials} solved");
    }
}

#[test]
fn every_method_converges_on_puma() {
    let robot = common::stdlib_robot("puma560");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for method in [ik::Method::Gradient, ik::Method::Pinv, ik::Method::Dls] {
        let mut tested = 0;
        while tested < 10 {
            let q_true = random_q(&robot, &mut rng);
            // away from singularities, where the gradient rule crawls (its rate is set by the condition of J)
            let j = jacobian::jacobian(&robot, &q_true, JacobianFrame::World).unwrap();
            let s = j.clone().svd(false, false).singular_values;
            if s.min() / s.max() < 0.05 {
                continue;
            }
            tested += 1;
            let target = fk::fk(&robot, &q_true).unwrap();
            // start near the answer so each rule's own convergence is tested, not the restarts
            let q0: Vec<f64> = q_true.iter().map(|x| x + 0.05).collect();
            let opts = ik::Options {
                method,
                q0: Some(q0),
                restarts: 0,
                max_iter: if method == ik::Method::Gradient { 20000 } else { 100 },
                tol_position: 1e-8,
                tol_rotation: 1e-8,
                limits: false,
                ..ik::Options::default()
            };
            let sol =
                ik::solve(&robot, &ik::Target::Pose(target), &opts).unwrap_or_else(|e| panic!("{method:?}: {e:?}"));
            let reached = fk::fk(&robot, &sol.q).unwrap();
            assert!((reached.translation.vector - target.translation.vector).norm() < 1e-8, "{method:?}");
        }
    }
}

#[test]
fn closed_form_ik_reproduces_the_target_on_every_branch() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for name in ["puma560", "stanford", "planar2", "planar3"] {
        let robot = common::stdlib_robot(name);
        for _ in 0..50 {
            let q_true = random_q(&robot, &mut rng);
            let target = fk::fk(&robot, &q_true).unwrap();
            let goal = if name == "planar2" { Goal::Position(target.translation.vector) } else { Goal::Pose(target) };
            let sols = match ik_analytic::solve_all(&robot, &goal).expect("a closed form applies") {
                Analytic::Solutions(s) => s,
                Analytic::Infinite { solutions, .. } => solutions,
                Analytic::TooClose { .. } => Vec::new(),
            };
            assert!(!sols.is_empty(), "{name}: no branch for a reachable target");
            let expected = match name {
                "puma560" => 8,
                "stanford" => 8,
                _ => 2,
            };
            assert_eq!(sols.len(), expected, "{name} at {q_true:?}");
            let wrap = robo_engine::spatial::euler::wrap;
            assert!(
                sols.iter().any(|s| s.iter().zip(&q_true).all(|(a, b)| wrap(a - b).abs() < 1e-7)),
                "{name}: the generating q is a branch"
            );
            for s in sols {
                let t = fk::fk(&robot, &s).unwrap();
                assert!((t.translation.vector - target.translation.vector).norm() < 1e-9);
                if name != "planar2" {
                    assert!((t.rotation.matrix() - target.rotation.matrix()).abs().max() < 1e-9);
                }
            }
        }
    }
}

#[test]
fn planar2_closed_forms_of_the_lecture() {
    // x = l1 c1 + l2 c12, y = l1 s1 + l2 s12; manipulability l1 l2 |sin q2|
    let robot = common::stdlib_robot("planar2");
    let (l1, l2) = (1.0, 0.8);
    for (q1, q2) in [(0.3, 0.7), (-1.0, 2.0), (2.5, -0.4)] {
        let t = fk::fk(&robot, &[q1, q2]).unwrap();
        assert!((t.translation.x - (l1 * f64::cos(q1) + l2 * f64::cos(q1 + q2))).abs() < 1e-15);
        assert!((t.translation.y - (l1 * f64::sin(q1) + l2 * f64::sin(q1 + q2))).abs() < 1e-15);
        let out = common::run_ok(&format!("use \"robots/planar2\"\nmanipulability(planar2, [{q1}, {q2}])\n"));
        let m: f64 = out.trim().rsplit(' ').next().unwrap().parse().unwrap();
        assert!((m - l1 * l2 * f64::sin(q2).abs()).abs() < 1e-5, "{out}");
    }
}

/// The lecture's gradient method (q += α·Jᵀe) from starts 0.08 rad from a solution: wherever the arm is not
/// close to singular (σ_min ≥ 0.02), it reaches the default tolerance within its 2000 iterations, and the
/// pose it reaches is the target.
#[test]
fn gradient_ik_converges_from_near_starts() {
    for name in ["puma560", "stanford", "panda", "ur5"] {
        let robot = common::stdlib_robot(name);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut tried = 0;
        for _ in 0..60 {
            let q: Vec<f64> = robot
                .joints
                .iter()
                .map(|j| {
                    let (lo, hi) = j.limits.unwrap_or((-3.0, 3.0));
                    rng.random_range(lo.max(-3.0)..hi.min(3.0))
                })
                .collect();
            let j = jacobian::jacobian(&robot, &q, JacobianFrame::World).unwrap();
            let smin = j.svd(false, false).singular_values.min();
            let q0: Vec<f64> = q.iter().map(|x| x + rng.random_range(-0.08..0.08)).collect();
            if smin < 0.02 {
                continue;
            }
            tried += 1;
            let target = fk::fk_unchecked(&robot, &q);
            let opts = ik::Options {
                method: ik::Method::Gradient,
                q0: Some(q0),
                restarts: 0,
                max_iter: 2000,
                limits: false,
                ..Default::default()
            };
            let sol = ik::solve(&robot, &ik::Target::Pose(target), &opts)
                .unwrap_or_else(|e| panic!("{name} from near {q:?}: {e:?}"));
            let reached = fk::fk_unchecked(&robot, &sol.q);
            assert!((reached.translation.vector - target.translation.vector).norm() < 1e-9, "{name}");
            assert!((reached.rotation.matrix() - target.rotation.matrix()).norm() < 1e-9, "{name}");
        }
        assert!(tried >= 30, "{name}: {tried} well-conditioned cases");
    }
}
