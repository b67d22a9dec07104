//! Spatial maths against the Robotics Toolbox for Python 1.5 / spatialmath 1.1.19 reference values
//! (`tests/data/rtb-1.5-reference.json`, a copy of `shared/reference/`), evaluated through the language.

mod common;

use serde_json::Value as Json;

/// Evaluates `expr` and compares every number with the reference to `tol`.
fn agree(expr: &str, expected: &Json, tol: f64) {
    let got = common::eval_json(expr);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    common::flatten(&got, &mut a);
    common::flatten(expected, &mut b);
    assert_eq!(a.len(), b.len(), "`{expr}`: {got} vs {expected}");
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!((x - y).abs() <= tol, "`{expr}` entry {i}: {x} vs reference {y}");
    }
}

fn matrix_literal(v: &Json) -> String {
    v.to_string()
}

#[test]
fn rotations_and_euler() {
    let r = common::rtb_reference();
    let sm = &r["spatialmath"];
    agree("rotx(0.3)", &sm["rotx_0.3"], 1e-15);
    agree("euler(\"zyz\", 0.1, 0.2, 0.3)", &sm["eul2r_zyz_0.1_0.2_0.3"], 1e-15);
    // spatialmath's rpy2r(order='zyx') is Rz(0.3) Ry(0.2) Rx(0.1): robo's rpy(0.1, 0.2, 0.3)
    agree("rpy(0.1, 0.2, 0.3)", &sm["rpy2r_zyx_0.1_0.2_0.3"]["R"], 1e-15);
    // order='xyz' applies its first argument about z: Rx(0.3) Ry(0.2) Rz(0.1)
    agree("euler(\"xyz\", 0.3, 0.2, 0.1)", &sm["rpy2r_xyz_0.1_0.2_0.3"]["R"], 1e-15);
    agree("euler(\"zxz\", 0.1, 0.2, 0.3)", &sm["zxz_euler_0.1_0.2_0.3_manual"]["R"], 1e-15);
    agree("euler(euler(\"zyz\", 0.1, 0.2, 0.3), \"zyz\")[1]", &sm["tr2eul_of_eul2r"], 1e-14);
    let xyz = sm["tr2rpy_xyz_of_rpy2r_xyz"].as_array().unwrap().iter().rev().cloned().collect::<Vec<_>>();
    agree("euler(euler(\"xyz\", 0.3, 0.2, 0.1), \"xyz\")[1]", &Json::Array(xyz), 1e-14);
    agree("rotation(axis: [1, 1, 1], angle: 0.5)", &sm["angvec2r_0.5_axis_1_1_1"], 1e-15);
}

#[test]
fn pose_inverse() {
    let r = common::rtb_reference();
    let t = &r["spatialmath"]["trinv"];
    agree(&format!("inv(pose({}))", matrix_literal(&t["T"])), &t["inv"], 1e-14);
}

#[test]
fn quaternions() {
    let r = common::rtb_reference();
    let sm = &r["spatialmath"];
    agree("quat(rotx(0.3))", &sm["uq_Rx0.3"], 1e-15);
    agree("quat(rpy(0.1, 0.2, 0.3))", &sm["uq_RPY_0.1_0.2_0.3"], 1e-15);
    agree("quat(rotx(0.3)) * quat(rpy(0.1, 0.2, 0.3))", &sm["uq_product_a_b"], 1e-15);
    agree("slerp(quat(rotx(0.3)), quat(rpy(0.1, 0.2, 0.3)), 0.25)", &sm["slerp_a_b_s0.25"], 1e-14);
    agree("slerp(quat(rotx(0.3)), quat(rpy(0.1, 0.2, 0.3)), 0.5)", &sm["slerp_a_b_s0.5"], 1e-14);
    agree("quat(euler(\"zyz\", 0.1, 0.2, 0.3))", &sm["r2q_of_eul2r"], 1e-15);
}

#[test]
fn dual_quaternions() {
    let r = common::rtb_reference();
    let sm = &r["spatialmath"];
    let t = matrix_literal(&sm["trinv"]["T"]);
    let v = sm["unit_dual_quaternion_of_T"]["vec"].as_array().unwrap().clone();
    let expected = serde_json::json!({"real": v[..4], "dual": v[4..]});
    agree(&format!("dualquat(pose({t}))"), &expected, 1e-14);
    agree(&format!("pose(dualquat(pose({t})))"), &sm["unit_dual_quaternion_of_T"]["back_to_SE3"], 1e-14);
}
