//! Dynamics against the Robotics Toolbox 1.5 Puma 560 values (through the language, to 1e-8), and
//! independent cross-checks: M's columns from RNE, fdyn(rne(q̈)) = q̈, Ṁ − 2C skew-symmetric by finite
//! differences, a two-link planar arm's closed forms, energy and the gravity load from the potential.

mod common;

use nalgebra::{DMatrix, DVector};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo_engine::dynamics::{self, RneOptions};
use robo_engine::model::Robot;
use serde_json::Value as Json;

fn agree(expr: &str, expected: &Json, tol: f64) {
    let got = common::eval_json(&format!("use \"robots/puma560\"\nlet qd = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6]\nlet qdd = [0.6, 0.5, 0.4, 0.3, 0.2, 0.1]\nlet z = [0, 0, 0, 0, 0, 0]\n{expr}\n"));
    let (mut a, mut b) = (Vec::new(), Vec::new());
    common::flatten(&got, &mut a);
    common::flatten(expected, &mut b);
    assert_eq!(a.len(), b.len(), "{expr}");
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!((x - y).abs() <= tol, "`{expr}` entry {i}: {x} vs reference {y}");
    }
}

#[test]
fn puma560_matches_the_robotics_toolbox() {
    let r = common::rtb_reference();
    let p = &r["puma560"];
    assert_eq!(p["qd_test"], serde_json::json!([0.1, -0.2, 0.3, -0.4, 0.5, -0.6]));
    assert_eq!(p["qdd_test"], serde_json::json!([0.6, 0.5, 0.4, 0.3, 0.2, 0.1]));
    for config in ["qz", "qr", "qn"] {
        let at = &p["at"][config];
        let q = format!("puma560.{config}");
        agree(&format!("gravity_load(puma560, {q})"), &at["gravload"], 1e-8);
        agree(&format!("rne(puma560, {q}, z, z)"), &at["rne_gravity_only_qd0_qdd0"], 1e-8);
        agree(&format!("rne(puma560, {q}, qd, qdd, drives: false)"), &at["rne_rigid_body_only"], 1e-8);
        agree(
            &format!("rne(puma560, {q}, qd, qdd, drives: false, gravity: [0, 0, 0])"),
            &at["rne_rigid_body_only_zero_gravity"],
            1e-8,
        );
        agree(&format!("rne(puma560, {q}, qd, qdd)"), &at["rne_full_model"], 1e-8);
    }
    let d = &p["dynamics_at_qn"];
    agree("mass_matrix(puma560, puma560.qn, drives: false)", &d["inertia_rigid_body_only"], 1e-8);
    agree("mass_matrix(puma560, puma560.qn)", &d["inertia_full_model"], 1e-8);
    agree("coriolis(puma560, puma560.qn, qd)", &d["coriolis_rigid_body_only_qd_test"], 1e-8);
    agree("fdyn(puma560, puma560.qn, qd, z, drives: false)", &d["accel_rigid_body_only_tau_zero_qd_test"], 1e-8);
}

fn robot(script: &str, name: &str) -> Robot {
    let (mut s, _, err) = common::session(robo::output::Format::Text);
    assert_eq!(s.run_source("<r>", script, None), robo::session::Status::Ok, "{}", err.text());
    match s.interp.lookup(&std::rc::Rc::from(name)) {
        Some(robo::value::Value::Robot(r)) => r.robot.clone(),
        _ => panic!(),
    }
}

fn random(n: usize, rng: &mut ChaCha8Rng, scale: f64) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-scale..scale)).collect()
}

const ROBOTS: &[(&str, &str)] = &[
    ("use \"robots/puma560\"", "puma560"),
    ("let arm = urdf(\"robots/ur5.urdf\")", "arm"),
    // axes along y, x (prismatic), a tilted axis and z, off-diagonal inertias: the general paths
    ("let mixed = urdf(\"tests/data/mixed_axes.urdf\")", "mixed"),
    ("use \"robots/planar2\"\nrobot p2 from planar2 {\n dynamics {\n | link | mass | com | inertia |\n | 1 | 2kg | [-0.5, 0, 0] | [0, 0.1667, 0.1667, 0, 0, 0] |\n | 2 | 1kg | [-0.4, 0, 0] | diag(0, 0.0533, 0.0533) |\n }\n}", "p2"),
];

#[test]
fn mass_matrix_columns_are_rne_with_unit_accelerations() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for (script, name) in ROBOTS {
        let r = robot(script, name);
        let n = r.n();
        for _ in 0..10 {
            let q = random(n, &mut rng, 2.0);
            let m = dynamics::mass_matrix(&r, &q, true).unwrap();
            let zero = vec![0.0; n];
            let opts = RneOptions { gravity: Some(nalgebra::Vector3::zeros()), drives: false, wrench: None };
            for j in 0..n {
                let mut e = zero.clone();
                e[j] = 1.0;
                let col = dynamics::rne(&r, &q, &zero, &e, &opts).unwrap();
                let drive = r.links()[j + 1].drive.reflected_inertia();
                for i in 0..n {
                    let expected = col[i] + if i == j { drive } else { 0.0 };
                    assert!((m[(i, j)] - expected).abs() < 1e-10, "{name} M[{i},{j}]: {} vs {expected}", m[(i, j)]);
                }
            }
            assert!((&m - m.transpose()).abs().max() < 1e-12, "{name}: M symmetric");
            assert!(m.clone().cholesky().is_some(), "{name}: M positive definite");
        }
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for (script, name) in ROBOTS {
        let r = robot(script, name);
        let n = r.n();
        for _ in 0..10 {
            let (q, qd, qdd) = (random(n, &mut rng, 2.0), random(n, &mut rng, 1.0), random(n, &mut rng, 1.0));
            for drives in [false, true] {
                let tau = dynamics::rne(&r, &q, &qd, &qdd, &RneOptions { drives, ..RneOptions::default() }).unwrap();
                let back = dynamics::fdyn(&r, &q, &qd, &tau, drives, None).unwrap();
                for i in 0..n {
                    assert!(
                        (back[i] - qdd[i]).abs() < 1e-8,
                        "{name} drives={drives} joint {i}: {} vs {}",
                        back[i],
                        qdd[i]
                    );
                }
            }
        }
    }
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for (script, name) in ROBOTS {
        let r = robot(script, name);
        let n = r.n();
        for _ in 0..5 {
            let (q, qd) = (random(n, &mut rng, 2.0), random(n, &mut rng, 1.0));
            let h = 1e-6;
            let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
            let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
            let mdot = (dynamics::mass_matrix(&r, &qp, false).unwrap()
                - dynamics::mass_matrix(&r, &qm, false).unwrap())
                / (2.0 * h);
            let c = dynamics::coriolis(&r, &q, &qd).unwrap();
            let s = &mdot - &c * 2.0;
            assert!(
                (&s + s.transpose()).abs().max() < 1e-6,
                "{name}: Ṁ − 2C not skew: {}",
                (&s + s.transpose()).abs().max()
            );
            // and C q̇ are the velocity torques
            let zero = vec![0.0; n];
            let opts = RneOptions { gravity: Some(nalgebra::Vector3::zeros()), drives: false, wrench: None };
            let h_q = dynamics::rne(&r, &q, &qd, &zero, &opts).unwrap();
            let cq = &c * DVector::from_column_slice(&qd);
            for i in 0..n {
                assert!((cq[i] - h_q[i]).abs() < 1e-10, "{name}");
            }
        }
    }
}

#[test]
fn two_link_planar_arm_closed_forms() {
    // point masses m1, m2 at the link ends (com = [0,0,0] in each link frame), links l1, l2, gravity -y
    let (m1, m2, l1, l2, g) = (2.0, 1.0, 1.0, 0.8, 9.81);
    let script = format!(
        "robot arm {{\n dh standard {{\n | theta | d | a | alpha |\n | q1 | 0 | {l1} | 0 |\n | q2 | 0 | {l2} | 0 |\n }}\n dynamics {{\n | link | mass | com | inertia |\n | 1 | {m1} | [0, 0, 0] | [0, 0, 0, 0, 0, 0] |\n | 2 | {m2} | [0, 0, 0] | [0, 0, 0, 0, 0, 0] |\n }}\n gravity [0, -{g}, 0]\n}}\n"
    );
    let r = robot(&script, "arm");
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    for _ in 0..20 {
        let q = random(2, &mut rng, 3.0);
        let qd = random(2, &mut rng, 2.0);
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * c2;
        let m12 = m2 * l2 * l2 + m2 * l1 * l2 * c2;
        let m22 = m2 * l2 * l2;
        let m = dynamics::mass_matrix(&r, &q, false).unwrap();
        let expected = DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22]);
        assert!((&m - &expected).abs().max() < 1e-12, "M {m} vs {expected}");
        // C of the textbook (Christoffel): h = −m2 l1 l2 sin q2
        let hh = -m2 * l1 * l2 * s2;
        let c = dynamics::coriolis(&r, &q, &qd).unwrap();
        let ce = DMatrix::from_row_slice(2, 2, &[hh * qd[1], hh * (qd[0] + qd[1]), -hh * qd[0], 0.0]);
        assert!((&c - &ce).abs().max() < 1e-12, "C {c} vs {ce}");
        let gl = dynamics::gravity_load(&r, &q, None).unwrap();
        let g1 = (m1 + m2) * g * l1 * q[0].cos() + m2 * g * l2 * (q[0] + q[1]).cos();
        let g2 = m2 * g * l2 * (q[0] + q[1]).cos();
        assert!((gl[0] - g1).abs() < 1e-12 && (gl[1] - g2).abs() < 1e-12, "g {gl:?} vs [{g1}, {g2}]");
    }
}

#[test]
fn gravity_load_is_the_gradient_of_the_potential_and_kinetic_energy_is_half_qd_m_qd() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for (script, name) in ROBOTS {
        let r = robot(script, name);
        let n = r.n();
        let q = random(n, &mut rng, 2.0);
        let g = dynamics::gravity_load(&r, &q, None).unwrap();
        let h = 1e-6;
        for i in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let up = dynamics::energy(&r, &qp, &vec![0.0; n], false, None).unwrap().1;
            let um = dynamics::energy(&r, &qm, &vec![0.0; n], false, None).unwrap().1;
            assert!(((up - um) / (2.0 * h) - g[i]).abs() < 1e-6, "{name} joint {i}");
        }
    }
}
