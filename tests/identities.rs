//! Identities at random (seeded) angles, through the language and through the engine: Euler round trips
//! for all 12 conventions, RᵀR = I, q·q* = 1, slerp endpoints and constant angular speed.

mod common;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo_engine::spatial::{euler, quaternion, rotation};

const PI: f64 = std::f64::consts::PI;

#[test]
fn euler_round_trips_all_conventions_through_the_language() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut script = String::new();
    for conv in euler::ALL {
        for _ in 0..5 {
            let (a, b, c): (f64, f64, f64) =
                (rng.random_range(-PI..PI), rng.random_range(-PI..PI), rng.random_range(-PI..PI));
            script.push_str(&format!(
                "let R = euler(\"{conv}\", {a}, {b}, {c})\n\
                 check R' * R ≈ eye(3) tol 1e-14\n\
                 check det(R) ≈ 1 tol 1e-14\n\
                 let s = euler(R, \"{conv}\")\n\
                 check length(s) == 2\n\
                 check euler(\"{conv}\", s[1][1], s[1][2], s[1][3]) ≈ R tol 1e-12\n\
                 check euler(\"{conv}\", s[2][1], s[2][2], s[2][3]) ≈ R tol 1e-12\n"
            ));
        }
    }
    let (mut session, _out, err) = common::session(robo::output::Format::Text);
    let status = session.run_source("<identities>", &script, None);
    assert_eq!(status, robo::session::Status::Ok, "{}", err.text());
    assert_eq!(session.interp.checks.passed, 12 * 5 * 5);
}

#[test]
fn euler_first_solution_recovers_the_angles_in_range() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for name in euler::ALL {
        let conv = euler::Convention::parse(name).unwrap();
        for _ in 0..200 {
            let a = rng.random_range(-3.1..3.1);
            let c = rng.random_range(-3.1..3.1);
            // middle angle inside the principal range, away from gimbal lock
            let b = if conv.is_proper() { rng.random_range(0.05..PI - 0.05) } else { rng.random_range(-1.5..1.5) };
            let sols = euler::from_rotation(&euler::to_rotation(conv, [a, b, c]), conv);
            let s = sols.solutions[0];
            assert!(
                (s[0] - a).abs() < 1e-9 && (s[1] - b).abs() < 1e-9 && (s[2] - c).abs() < 1e-9,
                "{name}: {s:?} vs {:?}",
                [a, b, c]
            );
        }
    }
}

#[test]
fn quaternion_identities() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..500 {
        let r = rotation::rpy(rng.random_range(-PI..PI), rng.random_range(-1.5..1.5), rng.random_range(-PI..PI));
        let q = quaternion::from_rotation(&r);
        let qq = q * q.conjugate();
        assert!((qq.w - 1.0).abs() < 1e-14 && qq.imag().norm() < 1e-14);
        let v = nalgebra::Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        assert!((quaternion::rotate(&q, &v) - r * v).norm() < 1e-14);
        assert!((quaternion::to_rotation(&q).matrix() - r.matrix()).abs().max() < 1e-14);
    }
}

#[test]
fn slerp_endpoints_and_constant_speed() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..100 {
        let a = quaternion::from_rotation(&rotation::rpy(
            rng.random_range(-PI..PI),
            rng.random_range(-1.5..1.5),
            rng.random_range(-PI..PI),
        ));
        let b = quaternion::from_rotation(&rotation::rpy(
            rng.random_range(-PI..PI),
            rng.random_range(-1.5..1.5),
            rng.random_range(-PI..PI),
        ));
        let angle = |p: &nalgebra::Quaternion<f64>, q: &nalgebra::Quaternion<f64>| {
            2.0 * p.coords.dot(&q.coords).abs().min(1.0).acos()
        };
        assert!(angle(&quaternion::slerp(&a, &b, 0.0), &a) < 1e-7);
        assert!(angle(&quaternion::slerp(&a, &b, 1.0), &b) < 1e-7);
        let total = angle(&a, &b);
        assert!(total <= PI + 1e-12, "the shorter arc is at most π");
        let steps = 10;
        for k in 0..steps {
            let (t0, t1) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            let step = angle(&quaternion::slerp(&a, &b, t0), &quaternion::slerp(&a, &b, t1));
            assert!((step - total / steps as f64).abs() < 1e-7, "step {k}: {step} vs {}", total / steps as f64);
        }
    }
}
