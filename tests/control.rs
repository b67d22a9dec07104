//! Simulation and control against closed forms and invariants: energy of a frictionless free swing, the
//! step response of a PID loop on a one-joint arm, gravity compensation, computed torque, torque limits and
//! anti-windup, the zero-order hold of a sampled controller.

mod common;

fn run(script: &str) -> serde_json::Value {
    common::eval_json(script)
}

const PLANAR2: &str = "robot arm {\n dh standard {\n | theta | d | a | alpha |\n | q1 | 0 | 1m | 0 |\n | q2 | 0 | 0.8m | 0 |\n }\n dynamics {\n | link | mass | com | inertia |\n | 1 | 2kg | [-0.5, 0, 0] | [0, 0.1667, 0.1667, 0, 0, 0] |\n | 2 | 1kg | [-0.4, 0, 0] | diag(0, 0.0533, 0.0533) |\n }\n gravity [0, -9.81, 0]\n}\n";

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn free_swing_conserves_energy_with_rk4() {
    let script = format!(
        "{PLANAR2}let s = simulate(arm, from: [30deg, -20deg], for: 5s, dt: 1ms)\nlet e0 = energy(arm, s.q[1, :], s.qd[1, :])\nlet e1 = energy(arm, s.final, s.qd[5001, :])\n[sum(e0), sum(e1)]\n"
    );
    let e = numbers(&run(&script));
    let drift = ((e[1] - e[0]) / e[0]).abs();
    assert!(drift < 1e-6, "relative energy drift {drift:e} ({} → {})", e[0], e[1]);
}

#[test]
fn semi_implicit_euler_converges_at_first_order_to_rk4() {
    let end = |method: &str, dt: &str| {
        numbers(&run(&format!(
            "{PLANAR2}simulate(arm, from: [30deg, -20deg], for: 1s, dt: {dt}, method: \"{method}\").final\n"
        )))
    };
    let exact = end("rk4", "0.1ms");
    let err = |v: Vec<f64>| v.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let (e1, e2) = (err(end("euler", "2ms")), err(end("euler", "1ms")));
    let ratio = e1 / e2;
    assert!((1.7..2.3).contains(&ratio), "halving dt should halve the error: {e1:e} / {e2:e} = {ratio}");
}

#[test]
fn pid_on_one_joint_matches_the_second_order_step_response() {
    // J = m r² = 1 kg·m² about a vertical axis (gravity does not act), τ = kp e − kd q̇:
    // q(t) = q*(1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t)), ω = √kp, ζ = kd / (2√kp)
    let (kp, kd, target) = (100.0f64, 10.0f64, 0.5f64);
    let script = format!(
        "robot one {{\n dh standard {{\n | theta | d | a | alpha |\n | q1 | 0 | 1m | 0 |\n }}\n dynamics {{\n | link | mass | com | inertia |\n | 1 | 1kg | [0, 0, 0] | [0, 0, 0, 0, 0, 0] |\n }}\n}}\nlet s = simulate(one, from: [0], for: 1.5s, dt: 0.1ms, control: pid(kp: {kp}, kd: {kd}, target: [{target}]))\n[s(0.1s)[1], s(0.3s)[1], s(0.6s)[1], s(1.5s)[1]]\n"
    );
    let got = numbers(&run(&script));
    let w = kp.sqrt();
    let z = kd / (2.0 * w);
    let wd = w * (1.0 - z * z).sqrt();
    for (k, t) in [0.1, 0.3, 0.6, 1.5].iter().enumerate() {
        let exact = target * (1.0 - (-z * w * t).exp() * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin()));
        assert!((got[k] - exact).abs() < 2e-4, "t = {t}: {} vs {exact}", got[k]);
    }
}

#[test]
fn gravity_compensation_and_computed_torque_reach_the_target() {
    let pd = numbers(&run(&format!("{PLANAR2}simulate(arm, from: [0, 0], for: 4s, dt: 1ms, control: pd_gravity(kp: 200, kd: 30, target: [90deg, 45deg])).final\n")));
    assert!(
        (pd[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-4 && (pd[1] - std::f64::consts::FRAC_PI_4).abs() < 1e-4,
        "{pd:?}"
    );
    let pid_no_i = numbers(&run(&format!("{PLANAR2}simulate(arm, from: [0, 0], for: 4s, dt: 1ms, control: pid(kp: 200, kd: 30, target: [90deg, 45deg])).final\n")));
    assert!(
        (pid_no_i[0] - std::f64::consts::FRAC_PI_2).abs() > 1e-3,
        "without compensation gravity leaves an error: {pid_no_i:?}"
    );
    let ct = numbers(&run(&format!("{PLANAR2}simulate(arm, from: [0, 0], for: 2s, dt: 1ms, control: computed_torque(kp: 100, kd: 20, target: [90deg, 45deg])).final\n")));
    assert!((ct[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-6, "{ct:?}");
    let cas = numbers(&run(&format!("{PLANAR2}simulate(arm, from: [0, 0], for: 6s, dt: 1ms, control: cascade(kp: 5, kv: 60, ki: 200, target: [90deg, 45deg])).final\n")));
    assert!(
        (cas[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-3 && (cas[1] - std::f64::consts::FRAC_PI_4).abs() < 1e-3,
        "{cas:?}"
    );
}

#[test]
fn torque_limits_hold_and_the_controller_samples_with_a_zero_order_hold() {
    let tau = run(&format!(
        "{PLANAR2}let s = simulate(arm, from: [0, 0], for: 1s, dt: 1ms, control: pid(kp: 500, ki: 50, kd: 30, target: [90deg, 45deg], limit: 20, sample: 10ms))\ns.tau\n"
    ));
    let rows: Vec<Vec<f64>> = tau.as_array().unwrap().iter().map(numbers).collect();
    assert_eq!(rows.len(), 1001);
    assert!(rows.iter().all(|r| r.iter().all(|x| x.abs() <= 20.0 + 1e-12)), "limits respected");
    // held constant within each 10 ms period, changing between periods
    for k in 0..100 {
        for j in 1..10 {
            assert_eq!(rows[10 * k + j], rows[10 * k], "step {}", 10 * k + j);
        }
    }
    assert!(rows.iter().any(|r| *r != rows[0]), "the torque changes over the move");
}

#[test]
fn a_torque_function_of_the_script_drives_the_simulation() {
    // τ = −g(q)·0 + a spring: a function (t, q, qd) written in robo
    let v = numbers(&run(&format!(
        "{PLANAR2}fn hold(t, q, qd) = gravity_load(arm, q) - 5 * qd\nsimulate(arm, from: [30deg, 20deg], for: 1s, dt: 1ms, torque: hold).final\n"
    )));
    assert!((v[0] - 30f64.to_radians()).abs() < 1e-6 && (v[1] - 20f64.to_radians()).abs() < 1e-6, "{v:?}");
}
