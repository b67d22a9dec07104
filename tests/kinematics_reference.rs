//! Kinematics against the Robotics Toolbox for Python 1.5 reference values (Puma 560, Stanford arm, Panda),
//! evaluated through the language with the stdlib robots, to 1e-9.

mod common;

use serde_json::Value as Json;

fn agree(prelude: &str, expr: &str, expected: &Json, tol: f64) {
    let script = format!("{prelude}\n{expr}\n");
    let got = common::eval_json(&script);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    common::flatten(&got, &mut a);
    common::flatten(expected, &mut b);
    assert_eq!(a.len(), b.len(), "`{expr}`: {got} vs {expected}");
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!((x - y).abs() <= tol, "`{expr}` entry {i}: {x} vs reference {y} (diff {:e})", (x - y).abs());
    }
}

const PUMA: &str = "use \"robots/puma560\"";

#[test]
fn puma560_configurations_match() {
    let r = common::rtb_reference();
    let configs = &r["puma560"]["configs"];
    for name in ["qz", "qr", "qn", "qs"] {
        agree(PUMA, &format!("puma560.{name}"), &configs[name], 1e-15);
    }
}

#[test]
fn puma560_fkine_jacobians_manipulability() {
    let r = common::rtb_reference();
    for config in ["qz", "qr", "qn"] {
        let at = &r["puma560"]["at"][config];
        let q = format!("puma560.{config}");
        agree(PUMA, &format!("fk(puma560, {q})"), &at["fkine"], 1e-9);
        agree(PUMA, &format!("frames(puma560, {q})"), &at["fkine_all"], 1e-9);
        agree(PUMA, &format!("jacobian(puma560, {q})"), &at["jacob0"], 1e-9);
        agree(PUMA, &format!("jacobian(puma560, {q}, frame: \"tool\")"), &at["jacobe"], 1e-9);
        agree(PUMA, &format!("svd(jacobian(puma560, {q}))[2]"), &at["singular_values_jacob0"], 1e-9);
        let m = &at["manipulability"];
        agree(PUMA, &format!("manipulability(puma560, {q})"), &m["yoshikawa"], 1e-9);
        agree(PUMA, &format!("manipulability(puma560, {q}, axes: \"trans\")"), &m["yoshikawa_trans"], 1e-9);
        agree(PUMA, &format!("manipulability(puma560, {q}, measure: \"inv_cond\")"), &m["invcondition"], 1e-9);
        agree(PUMA, &format!("manipulability(puma560, {q}, measure: \"min_sv\")"), &m["minsingular"], 1e-9);
        agree(PUMA, &format!("manipulability(puma560, {q}, measure: \"det\")"), &m["abs_det_jacob0"], 1e-9);
    }
}

#[test]
fn puma560_all_eight_analytic_branches() {
    let r = common::rtb_reference();
    let branches = r["puma560"]["ikine_a_of_fkine_qn"].as_object().unwrap();
    assert_eq!(branches.len(), 8);
    let got = common::eval_json(&format!("{PUMA}\nik_all(puma560, fk(puma560, puma560.qn))\n"));
    let sols: Vec<Vec<f64>> = got
        .as_array()
        .unwrap()
        .iter()
        .map(|item| item["value"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
        .collect();
    assert_eq!(sols.len(), 8, "{got}");
    let wrap = |x: f64| (x + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    for (name, b) in branches {
        let q: Vec<f64> = b["q"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let found = sols.iter().any(|s| s.iter().zip(&q).all(|(a, b)| wrap(a - b).abs() < 1e-9));
        assert!(found, "branch {name} {q:?} not among {sols:?}");
    }
}

#[test]
fn stanford_arm() {
    let r = common::rtb_reference();
    let s = &r["stanford"];
    let pre = "use \"robots/stanford\"";
    let q = Json::Array(s["q"].as_array().unwrap().clone()).to_string();
    agree(pre, &format!("fk(stanford, {q})"), &s["fkine"], 1e-9);
    agree(pre, &format!("jacobian(stanford, {q})"), &s["jacob0"], 1e-9);
    agree(pre, "fk(stanford, stanford.qz)", &s["fkine_qz"], 1e-9);
}

#[test]
fn panda_modified_dh_with_and_without_tool() {
    let r = common::rtb_reference();
    let p = &r["panda_mdh"];
    let pre = "use \"robots/panda\"\nrobot flange from panda { tool trans(0, 0, 0) }";
    agree(pre, "panda.qr", &p["qr"], 1e-15);
    agree(pre, "panda.tool", &p["tool"], 1e-15);
    agree(pre, "fk(panda, panda.qr)", &p["fkine_qr_with_tool"], 1e-9);
    agree(pre, "fk(flange, panda.qr)", &p["fkine_qr_flange_no_tool"], 1e-9);
    agree(pre, "jacobian(panda, panda.qr)", &p["jacob0_qr_with_tool"], 1e-9);
    agree(pre, "manipulability(panda, panda.qr)", &p["manipulability_yoshikawa_qr"], 1e-9);
}

#[test]
fn lm_reference_target_is_reached() {
    // RTB's ikine_LM result is 1e-4 m off (its tol bounds a squared error); robo reaches the target itself.
    let r = common::rtb_reference();
    let t = r["ikine_LM"]["target"].to_string();
    let script = format!(
        "{PUMA}\nlet T = pose({t})\nlet q = ik(puma560, T, q0: puma560.qn)\ncheck fk(puma560, q) ≈ T tol 1e-9\n"
    );
    let run = common::run_text("<lm>", &script, None, robo::output::Format::Text);
    assert_eq!(run.status, robo::session::Status::Ok, "{}", run.stderr);
}
