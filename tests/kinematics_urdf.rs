//! URDF loading: a hand-written 3-joint URDF gives the same FK and Jacobian as its DH table; tips,
//! branching files, fixed joints, inertials, and the errors that name the offending element.

mod common;

fn run(script: &str) -> common::Run {
    common::run_text(
        "tests/urdf.robo",
        script,
        Some(&common::root().join("tests/urdf.robo")),
        robo::output::Format::Text,
    )
}

#[test]
fn hand_written_urdf_matches_its_dh_table() {
    let script = r#"
let arm = urdf("data/three_joint.urdf")
robot dh3 {
  dh standard {
    | theta | d    | a    | alpha |
    | q1    | 0.4m | 0    | 90deg |
    | q2    | 0    | 0.5m | 0     |
    | q3    | 0    | 0.3m | 0     |
  }
}
check arm.n == 3
for q in [[0, 0, 0], [0.3, -0.7, 1.1], [-2.5, 1.2, 0.4], [1, 1, 1]] {
  check fk(arm, q) ≈ fk(dh3, q) tol 1e-12
  check jacobian(arm, q) ≈ jacobian(dh3, q) tol 1e-12
}
check arm.limits[1, :] ≈ [-3, 3]
check arm.limits[2, :] ≈ [-2, 2]
"#;
    let r = run(script);
    assert_eq!(r.status, robo::session::Status::Ok, "{}", r.stderr);
}

#[test]
fn tips_leaves_and_errors() {
    let r = run("let a = urdf(\"data/three_joint.urdf\", tip: \"l2\")\ncheck a.n == 2\n");
    assert_eq!(r.status, robo::session::Status::Ok, "{}", r.stderr);
    let r = run("let a = urdf(\"data/branching.urdf\")\n");
    assert_eq!(r.status, robo::session::Status::Error);
    assert!(r.stderr.contains("robo::urdf::leaves") && r.stderr.contains("the leaves are left,"), "{}", r.stderr);
    let r = run("let a = urdf(\"data/branching.urdf\", tip: \"right\")\ncheck a.structure == \"P\"\n");
    assert_eq!(r.status, robo::session::Status::Ok, "{}", r.stderr);
    let r = run("let a = urdf(\"data/three_joint.urdf\", tip: \"tool1\")\n");
    assert!(r.stderr.contains("did you mean \"tool0\"?"), "{}", r.stderr);
    let r = run("let a = urdf(\"data/rtb-1.5-reference.json\")\n");
    assert!(r.stderr.contains("robo::urdf::parse"), "{}", r.stderr);
}

#[test]
fn inertials_and_collisions_are_kept() {
    let (mut session, _, err) = common::session(robo::output::Format::Text);
    let status = session.run_source("t", "let a = urdf(\"tests/data/three_joint.urdf\")\n", None);
    assert_eq!(status, robo::session::Status::Ok, "{}", err.text());
    let Some(robo::value::Value::Robot(r)) = session.interp.lookup(&std::rc::Rc::from("a")) else { panic!() };
    let link1 = &r.robot.links()[1];
    let inertial = link1.inertial.as_ref().expect("link 1 has an inertial");
    assert_eq!(inertial.mass, 2.0);
    assert!((inertial.com - nalgebra::Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-15);
    assert_eq!(link1.collision.len(), 1);
}

#[test]
fn package_paths_resolve_without_ros() {
    let dir = common::empty_dir("pkg");
    std::fs::create_dir_all(dir.join("my_robot/meshes")).unwrap();
    std::fs::write(dir.join("my_robot/meshes/link.stl"), "solid x\nendsolid x\n").unwrap();
    std::fs::create_dir_all(dir.join("my_robot/urdf")).unwrap();
    let resolved = robo::builtins::resolve_package("package://my_robot/meshes/link.stl", &dir.join("my_robot/urdf"));
    assert_eq!(resolved, dir.join("my_robot/meshes/link.stl").display().to_string());
}
