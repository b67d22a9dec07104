//! Trajectories against the Robotics Toolbox 1.5 values where the definitions coincide (through the
//! language): `trapezoidal` is robo's single-joint trapezoid with vmax = V and amax = V/t_blend;
//! `mtraj(trapezoidal, …)` is a fully synchronous PTP (every joint blends for T/3); `ctraj` is a LIN move
//! whose path parameter follows the same trapezoid, so its poses are the tool poses of robo's LIN.

mod common;

use serde_json::Value as Json;

fn numbers(v: &Json) -> Vec<f64> {
    let mut out = Vec::new();
    common::flatten(v, &mut out);
    out
}

fn close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (i, (a, b)) in got.iter().zip(want).enumerate() {
        assert!((a - b).abs() <= tol, "{what} entry {i}: {a} vs reference {b}");
    }
}

/// Column `name` of `sample(m, times: …)`.
fn column(script: &str, name: &str) -> Vec<f64> {
    numbers(&common::eval_json(&format!("{script}\nlet tab = sample(m, times: ts)\ntab.{name}\n")))
}

#[test]
fn trapezoidal_matches_single_joint_ptp() {
    let r = common::rtb_reference();
    let tr = &r["trajectories"];
    // (entry, V, sample step): RTB's default V is 1.5·(q1 − q0)/T
    let cases = [
        ("trapezoidal_0_1_t_linspace_0_2_21", "0.75", 0.1),
        ("trapezoidal_0_1_t_linspace_0_2_21_V0.6", "0.6", 0.1),
        ("trapezoidal_0_1_11_steps", "0.15", 1.0),
    ];
    for (key, v, step) in cases {
        let e = &tr[key];
        let tb = e["tblend"].as_f64().unwrap();
        let n: usize = if step == 1.0 { 11 } else { 21 };
        let times: Vec<String> = (0..n).map(|k| format!("{}", k as f64 * step)).collect();
        let script = format!(
            "let V = {v}\nlet m = ptp(from: 0, to: 1, vmax: V, amax: V / {tb})\nlet ts = [{}]",
            times.join(", ")
        );
        let dur = numbers(&common::eval_json(&format!("{script}\nm.duration")));
        close(&dur, &[(n - 1) as f64 * step], 1e-12, key);
        let phases = numbers(&common::eval_json(&format!("{script}\nm.phases[1, 1]")));
        close(&phases, &[tb], 1e-12, &format!("{key} blend time"));
        close(&column(&script, "q"), &numbers(&e["q"]), 1e-12, &format!("{key} q"));
        close(&column(&script, "qd"), &numbers(&e["qd"]), 1e-12, &format!("{key} qd"));
        close(&column(&script, "qdd"), &numbers(&e["qdd"]), 1e-12, &format!("{key} qdd"));
    }
}

#[test]
fn mtraj_trapezoidal_is_fully_synchronous_ptp() {
    let r = common::rtb_reference();
    let e = &r["trajectories"]["mtraj_trapezoidal_qz_to_qr_t_linspace_0_2_11"];
    // RTB: each joint V = 1.5·d/T and blend T/3 with T = 2, so the leading joint has vmax = 1.5·(π/2)/2 and
    // amax = vmax / (2/3); the others follow in the same phases.
    let script = "use \"robots/puma560\"\nlet v = 1.5 * (pi / 2) / 2\nlet m = ptp(puma560, from: puma560.qz, to: puma560.qr, vmax: v, amax: v / (2 / 3), sync: \"full\")\nlet tab = sample(m, n: 11)";
    let q = numbers(&common::eval_json(&format!("{script}\ntab.data[:, 2:7]")));
    let qd = numbers(&common::eval_json(&format!("{script}\ntab.data[:, 8:13]")));
    close(&q, &numbers(&e["q"]), 1e-12, "mtraj q");
    close(&qd, &numbers(&e["qd"]), 1e-12, "mtraj qd");
}

#[test]
fn ctraj_poses_are_the_tool_poses_of_lin() {
    let r = common::rtb_reference();
    let e = &r["trajectories"]["ctraj_5"];
    // ctraj(T0, T1, 5) scales by trapezoidal(0, 1, 5): T = 4 (step units), V = 1.5/4, blend 4/3. Along a path of
    // length L that is v = V·L, a = (V / (4/3))·L; the orientation follows the same parameter.
    let script = "use \"robots/puma560\"\nlet T0 = fk(puma560, puma560.qn)\nlet T1 = trans(0.1, 0.2, 0.3) * T0 * rotz(0.5)\nlet L = norm([0.1, 0.2, 0.3])\nlet V = 1.5 / 4\nlet m = lin(puma560, from: puma560.qn, to: T1, v: V * L, a: V / (4 / 3) * L)";
    let t0 = numbers(&common::eval_json(&format!("{script}\nT0")));
    close(&t0, &numbers(&e["T0"]), 1e-12, "T0");
    for (k, want) in e["poses"].as_array().unwrap().iter().enumerate() {
        let path = numbers(&common::eval_json(&format!("{script}\nm.pose({k})")));
        close(&path, &numbers(want), 1e-12, &format!("ctraj pose {k} (path)"));
        // and the joint motion reaches it: fk of m(t) is the same pose
        let arm = numbers(&common::eval_json(&format!("{script}\nfk(puma560, m({k}))")));
        close(&arm, &numbers(want), 1e-9, &format!("ctraj pose {k} (fk of the IK)"));
    }
}
