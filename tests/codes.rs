//! The diagnostic codes that need files, flags or a second thread to appear: each produced once, by its code.

mod common;

use std::path::Path;
use std::process::Command;

use robo::output::Format;

fn run_in(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let run = common::run_text_out(name, text, Some(&path), Format::Text, dir);
    format!("{}{}", run.stdout, run.stderr)
}

fn urdf(links: &[&str], joints: &[(&str, &str, &str, &str)]) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"t\">\n");
    for l in links {
        s.push_str(&format!("  <link name=\"{l}\"/>\n"));
    }
    for (name, kind, parent, child) in joints {
        s.push_str(&format!(
            "  <joint name=\"{name}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    <origin xyz=\"0 0 0.1\"/>\n    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n"
        ));
    }
    s.push_str("</robot>\n");
    s
}

#[test]
fn urdf_codes() {
    let dir = common::empty_dir("codes-urdf");
    let cases: Vec<(&str, String, &str)> = vec![
        ("robo::urdf::root", urdf(&["a", "b"], &[("j1", "revolute", "a", "b"), ("j2", "revolute", "b", "a")]), ""),
        ("robo::urdf::tip", urdf(&["a", "b"], &[("j1", "revolute", "a", "b")]), ", tip: \"nosuch\""),
        ("robo::urdf::link", urdf(&["a"], &[("j1", "revolute", "a", "b")]), ""),
        ("robo::urdf::joint_type", urdf(&["a", "b"], &[("j1", "floating", "a", "b")]), ""),
        ("robo::urdf::axis", urdf(&["a", "b"], &[("j1", "revolute", "a", "b")]).replace("0 0 1", "0 0 0"), ""),
        ("robo::urdf::no_joints", urdf(&["a", "b"], &[("j1", "fixed", "a", "b")]), ""),
    ];
    for (code, text, extra) in cases {
        std::fs::write(dir.join("t.urdf"), text).unwrap();
        let out = run_in(&dir, "t.robo", &format!("let r = urdf(\"t.urdf\"{extra})\n"));
        assert!(out.contains(code), "{code}:\n{out}");
    }
}

#[test]
fn file_codes() {
    let dir = common::empty_dir("codes-files");
    // a `use`d file that is not text
    std::fs::write(dir.join("bad.robo"), [0xff, 0xfe, 0x00]).unwrap();
    let out = run_in(&dir, "a.robo", "use \"bad\"\n");
    assert!(out.contains("robo::use::read"), "{out}");
    // a plot into a folder that does not exist
    let out = run_in(&dir, "b.robo", "use \"robots/planar2\"\nplot(planar2, [0, 0], \"no/such/folder/arm.svg\")\n");
    assert!(out.contains("robo::plot::write"), "{out}");
    // a robot with a mesh collision shape
    let mesh = urdf(&["a", "b"], &[("j1", "revolute", "a", "b")]).replace(
        "  <link name=\"b\"/>",
        "  <link name=\"b\"><collision><geometry><mesh filename=\"part.stl\"/></geometry></collision></link>",
    );
    std::fs::write(dir.join("mesh.urdf"), mesh).unwrap();
    let out = run_in(
        &dir,
        "c.robo",
        "let r = urdf(\"mesh.urdf\")\nworld w { sphere radius: 0.1 at: trans(1, 0, 0) }\ncollides(r, w, [0])\n",
    );
    assert!(out.contains("robo::collision::mesh"), "{out}");
    // `robo test` of a folder without scripts
    let empty = common::empty_dir("codes-empty");
    let out = Command::new(env!("CARGO_BIN_EXE_robo")).args(["test", "."]).current_dir(&empty).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("robo::test::none"));
}

#[test]
fn an_interrupt_stops_the_run_and_says_so() {
    let (mut session, _out, err) = common::session(Format::Text);
    let flag = session.caps.interrupt.clone();
    let raiser = std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(200));
        flag.store(true, std::sync::atomic::Ordering::Relaxed);
    });
    let status = session.run_source("<loop>", "let x = 0\nwhile true { x = x + 1 }\n", None);
    raiser.join().unwrap();
    // robo::limit::interrupt prints as the one word
    assert_eq!(status, robo::session::Status::Interrupted, "robo::limit::interrupt");
    assert_eq!(err.text().trim(), "interrupted");
}
