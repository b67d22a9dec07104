//! The `robo` command as a user runs it: exit codes, the JSON contract, `check`, `test`, the REPL on piped
//! input, a closed pipe.

use std::io::Write;
use std::process::{Command, Stdio};

mod common;

fn robo(args: &[&str], dir: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_robo")).args(args).current_dir(dir).output().unwrap()
}

fn temp_dir(name: &str) -> common::Scratch {
    common::empty_dir(&format!("cli-{name}"))
}

fn write(dir: &std::path::Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn exit_codes_are_0_1_2() {
    let d = temp_dir("exit");
    write(&d, "ok.robo", "let a = 1\na + 1\n");
    write(&d, "fail.robo", "check 1 ≈ 2\n");
    write(&d, "err.robo", "rotzz(1)\n");
    write(&d, "runtime.robo", "let v = [1, 2]\nv[3]\n");
    assert_eq!(robo(&["run", "ok.robo"], &d).status.code(), Some(0));
    assert_eq!(robo(&["run", "fail.robo"], &d).status.code(), Some(1));
    let err = robo(&["run", "err.robo"], &d);
    assert_eq!(err.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&err.stderr);
    assert!(stderr.contains("did you mean `rotz`?"), "{stderr}");
    assert!(err.stdout.is_empty(), "errors go to stderr only");
    assert_eq!(robo(&["run", "runtime.robo"], &d).status.code(), Some(2));
    assert_eq!(robo(&["run", "missing.robo"], &d).status.code(), Some(2));
}

#[test]
fn json_contract() {
    let d = temp_dir("json");
    write(
        &d,
        "j.robo",
        "1 + 1\ntrue\n\"s\"\n[1, 2]\n[[1, 2], [3, 4]]\nrotz(0)\ntrans(1, 2, 3)\nquat(1, 0, 0, 0)\n\
         dualquat(rotation: quat(1, 0, 0, 0), translation: [2, 0, 0])\nprint 5, \"x\"\nrotzz(1)\n",
    );
    // rotzz is an error found before anything runs: nothing on stdout, exit 2
    let out = robo(&["run", "j.robo", "--format", "json"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    write(&d, "j.robo", &std::fs::read_to_string(d.join("j.robo")).unwrap().replace("rotzz(1)\n", ""));
    let out = robo(&["run", "j.robo", "--format", "json"], &d);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect();
    let types: Vec<&str> = lines.iter().map(|l| l["type"].as_str().unwrap()).collect();
    assert_eq!(
        types,
        [
            "number",
            "bool",
            "string",
            "vector",
            "matrix",
            "rotation",
            "pose",
            "quaternion",
            "dual_quaternion",
            "number",
            "string"
        ]
    );
    assert_eq!(lines[0]["source"], "1 + 1");
    assert_eq!(lines[0]["value"], 2.0);
    assert_eq!(lines[3]["value"], serde_json::json!([1.0, 2.0]));
    assert_eq!(lines[4]["value"], serde_json::json!([[1.0, 2.0], [3.0, 4.0]]));
    assert_eq!(lines[6]["value"][0], serde_json::json!([1.0, 0.0, 0.0, 1.0]));
    assert_eq!(lines[7]["value"], serde_json::json!([1.0, 0.0, 0.0, 0.0]));
    assert_eq!(lines[8]["value"]["real"], serde_json::json!([1.0, 0.0, 0.0, 0.0]));
    assert_eq!(lines[8]["value"]["dual"], serde_json::json!([0.0, 1.0, 0.0, 0.0]));
    assert_eq!(lines[10]["source"], "\"x\"");
    // the planning and exercise values
    write(
        &d,
        "p.robo",
        "use \"robots/planar2\"\nworld w { sphere radius: 0.1 at: trans(1.2, 0.9, 0) }\n\
         roadmap(planar2, in: w, samples: 20)\ncspace(planar2, w, resolution: 20deg)\nreaches(planar2, [1, 1, 0])\nw\n",
    );
    let out = robo(&["run", "p.robo", "--format", "json"], &d);
    let lines: Vec<serde_json::Value> =
        String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let types: Vec<&str> = lines.iter().map(|l| l["type"].as_str().unwrap()).collect();
    assert_eq!(types, ["roadmap", "cspace", "expectation", "world"]);
    assert_eq!(lines[0]["value"]["nodes"], 20);
    assert_eq!(lines[1]["value"]["cells"], serde_json::json!([17, 16]));
    assert_eq!(lines[2]["value"]["expect"], "reaches(planar2, [1, 1, 0])");
    assert_eq!(lines[3]["value"]["obstacles"], 1);
}

#[test]
fn symbolic_and_control_values_print_as_json() {
    let d = temp_dir("json-symbolic");
    write(
        &d,
        "s.robo",
        "use \"robots/planar2\"\nfk(planar2)[1, 4]\nlet s = tf(\"s\")\n(s + 2) / (s^2 + 4)\npole(1 / (s^2 + 2*s + 5))[2]\n\
         robot r {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1 | 0 |\n  }\n  dynamics {\n    | link | mass | com | inertia |\n    | 1 | 1kg | [0, 0, 0] | [1, 1, 1, 0, 0, 0] |\n  }\n}\nlagrange(r)\n",
    );
    let out = robo(&["run", "s.robo", "--format", "json"], &d);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let lines: Vec<serde_json::Value> =
        String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let types: Vec<&str> = lines.iter().map(|l| l["type"].as_str().unwrap()).collect();
    assert_eq!(types, ["expression", "transfer_function", "complex", "equations"]);
    assert_eq!(lines[0]["value"]["ascii"], "c1 + 0.8*c12");
    assert_eq!(lines[0]["value"]["symbols"], serde_json::json!(["q1", "q2"]));
    // coefficients highest power first, as `tf` takes them
    assert_eq!(lines[1]["value"]["num"], serde_json::json!([1.0, 2.0]));
    assert_eq!(lines[1]["value"]["den"], serde_json::json!([1.0, 0.0, 4.0]));
    assert_eq!(lines[2]["value"], serde_json::json!({"re": -1.0, "im": 2.0}));
    // I_zz + m·a² (parallel axes): 1 + 1·1²
    assert_eq!(lines[3]["value"]["tau"], serde_json::json!(["2*qdd1"]));
}

#[test]
fn check_command_does_not_run() {
    let d = temp_dir("check");
    write(&d, "c.robo", "print \"ran\"\ncheck 1 ≈ 2\n");
    let out = robo(&["check", "c.robo"], &d);
    assert_eq!(out.status.code(), Some(0));
    assert!(!String::from_utf8_lossy(&out.stdout).contains("ran"));
    write(&d, "bad.robo", "let a = tarns(1, 2, 3)\nlet b = rotz(1, 2)\n");
    let out = robo(&["check", "bad.robo"], &d);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("tarns") && stderr.contains("rotz"), "both errors reported together: {stderr}");
}

#[test]
fn test_command_reports_per_file_and_fails_on_a_failed_check() {
    let d = temp_dir("test");
    std::fs::create_dir_all(d.join("sub")).unwrap();
    write(&d, "a.robo", "check 1 + 1 == 2\n");
    write(&d.join("sub"), "b.robo", "check 2 ≈ 2.5 tol 0.1\ncheck true\n");
    let out = robo(&["test", "."], &d);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("a.robo ... ok (1 passed, 0 failed)"), "{stdout}");
    assert!(stdout.contains("b.robo ... FAILED (1 passed, 1 failed)"), "{stdout}");
    assert!(stdout.contains("checks: 2 passed, 1 failed"), "{stdout}");
}

#[test]
fn use_relative_to_the_script() {
    let d = temp_dir("use");
    std::fs::create_dir_all(d.join("lib")).unwrap();
    write(&d.join("lib"), "helpers.robo", "fn double(x) = 2 * x\nlet answer = 42\n");
    write(&d, "main.robo", "use \"lib/helpers\"\ndouble(answer)\n");
    let out = robo(&["run", "main.robo"], &d);
    assert_eq!(String::from_utf8_lossy(&out.stdout), "double(answer) = 84\n");
    write(&d, "cycle_a.robo", "use \"cycle_b\"\n");
    write(&d, "cycle_b.robo", "use \"cycle_a\"\n");
    let out = robo(&["run", "cycle_a.robo"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("robo::use::cycle"));
}

#[test]
fn repl_on_piped_input() {
    let d = temp_dir("repl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_robo"))
        .arg("repl")
        .env("ROBO_HISTORY", d.join("history"))
        .current_dir(&d)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"let x = 2\nx * 3\nlet m = [1,\n  2]\nm\n:type m\n:help rotz\nrotzz(1)\nx\n:quit\n")
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stdout.contains("x * 3 = 6"), "{stdout}");
    assert!(stdout.contains("m = [1, 2]"), "multi-line input: {stdout}");
    assert!(stdout.contains("vector of 2"), "{stdout}");
    assert!(stdout.contains("Rotation about the z axis"), "{stdout}");
    assert!(stderr.contains("did you mean `rotz`?"), "{stderr}");
    assert!(stdout.contains("x = 2"), "a bound name persists after an error: {stdout}");
    assert!(std::fs::read_to_string(d.join("history")).unwrap().contains("x * 3"), "history is saved");
}

#[test]
fn closed_pipe_is_not_a_panic() {
    let d = temp_dir("pipe");
    write(&d, "many.robo", "for i in 1..100000 { print i }\n");
    let mut child = Command::new(env!("CARGO_BIN_EXE_robo"))
        .args(["run", "many.robo"])
        .current_dir(&d)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut first = [0u8; 4];
    std::io::Read::read_exact(&mut stdout, &mut first).unwrap();
    drop(stdout);
    let out = child.wait_with_output().unwrap();
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let d = temp_dir("deep");
    write(&d, "deep.robo", &format!("{}1{}\n", "(".repeat(5000), ")".repeat(5000)));
    let out = robo(&["run", "deep.robo"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nest deeper"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("robo::syntax::nesting"));
    write(&d, "ok.robo", &format!("{}1{}\n", "(".repeat(150), ")".repeat(150)));
    assert_eq!(robo(&["run", "ok.robo"], &d).status.code(), Some(0));
}

/// A file that is not a script (one long line) is not echoed whole in its diagnostic, by `robo run` or
/// the REPL's `:load`.
#[test]
fn long_lines_are_not_echoed_whole() {
    let d = temp_dir("long-line");
    write(&d, "data.txt", &format!("{} + ,\n", "x".repeat(100_000)));
    let out = robo(&["run", "data.txt"], &d);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.len() < 2_000 && err.contains("too long to show whole") && err.contains("robo::syntax"),
        "{}",
        err.len()
    );
    let out = repl_with(b":load data.txt\n", &d);
    assert!(String::from_utf8_lossy(&out.stderr).len() < 2_000);
}

/// Found by fuzzing: each nested index was parsed twice (as a slice, then as an index), so `x[U[U[U…` took
/// 2ⁿ steps. Forty levels must parse (and fail) at once.
#[test]
fn nested_indices_parse_in_linear_time() {
    let d = temp_dir("nested-index");
    write(&d, "n.robo", &format!("let z = x{}\n", "[U".repeat(40)));
    let mut child = Command::new(env!("CARGO_BIN_EXE_robo")).args(["check", "n.robo"]).current_dir(&d).spawn().unwrap();
    let started = std::time::Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert_eq!(status.code(), Some(2));
            break;
        }
        if started.elapsed() > std::time::Duration::from_secs(20) {
            child.kill().unwrap();
            panic!("parsing 40 nested indices hangs");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[test]
fn help_command() {
    let d = temp_dir("help");
    let out = robo(&["help", "slerp"], &d);
    assert!(String::from_utf8_lossy(&out.stdout).contains("shorter arc"));
    let out = robo(&["help", "slerpp"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("did you mean `slerp`?"));
}

#[test]
fn tables_write_csv_and_print_as_json() {
    let d = temp_dir("csv");
    write(
        &d,
        "t.robo",
        "let m = ptp(from: [0, 0], to: [1, 2], vmax: 1, amax: 2, sync: \"full\")\nlet tab = sample(m, n: 5)\nwrite_csv(tab, \"move.csv\")\ntab\n\
         robot arm {\n  dh standard {\n    | theta | d | a | alpha |\n    | q1 | 0 | 1m | 0 |\n  }\n  dynamics {\n    | link | mass | com | inertia |\n    | 1 | 1kg | [-0.5, 0, 0] | diag(0, 0.1, 0.1) |\n  }\n}\n\
         let s = simulate(arm, from: [0], for: 0.1s, dt: 1ms, torque: 1)\nsample(s, dt: 50ms)\n",
    );
    let out = robo(&["run", "t.robo", "--format", "json"], &d);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines: Vec<serde_json::Value> =
        String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).expect("JSON")).collect();
    let tab = &lines[lines.len() - 2]["value"];
    assert_eq!(tab["columns"], serde_json::json!(["t", "q1", "q2", "qd1", "qd2", "qdd1", "qdd2"]));
    let data = tab["data"].as_array().unwrap();
    assert_eq!(data.len(), 5);
    assert_eq!(data[4][1], serde_json::json!(1.0));
    assert_eq!(data[4][2], serde_json::json!(2.0));
    // the CSV holds the same numbers, exactly
    let csv = std::fs::read_to_string(d.join("move.csv")).unwrap();
    let rows: Vec<Vec<String>> = csv.lines().map(|l| l.split(',').map(str::to_string).collect()).collect();
    assert_eq!(rows[0].join(","), "t,q1,q2,qd1,qd2,qdd1,qdd2");
    assert_eq!(rows.len(), 6);
    for (r, row) in rows[1..].iter().enumerate() {
        for (c, cell) in row.iter().enumerate() {
            assert_eq!(cell.parse::<f64>().unwrap(), data[r][c].as_f64().unwrap(), "row {r} column {c}");
        }
    }
    // a simulation samples into t, q, qd, qdd, tau; with τ = 1 on a free link the start accelerates at 1/I
    let sim = &lines[lines.len() - 1]["value"];
    assert_eq!(sim["columns"], serde_json::json!(["t", "q1", "qd1", "qdd1", "tau1"]));
    let data = sim["data"].as_array().unwrap();
    assert_eq!(data.len(), 3);
    let inertia = 0.1 + 1.0 * 0.5 * 0.5;
    let qdd0 = data[0][3].as_f64().unwrap();
    assert!((qdd0 - 1.0 / inertia).abs() < 1e-9, "{qdd0}");
    assert_eq!(data[2][4], serde_json::json!(1.0));
}

#[test]
fn trajectories_and_their_methods_print_as_json() {
    let d = temp_dir("traj-json");
    write(&d, "m.robo", "let m = ptp(from: 0, to: 1, vmax: 1, amax: 2)\nm\nm.velocity\n");
    let out = robo(&["run", "m.robo", "--format", "json"], &d);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines: Vec<serde_json::Value> =
        String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).expect("JSON")).collect();
    assert_eq!(lines[0]["type"], "trajectory");
    assert_eq!(lines[0]["value"]["kind"], "ptp");
    // d = 1, v = 1, a = 2: t_e = d/v + v/a
    assert_eq!(lines[0]["value"]["duration"], serde_json::json!(1.5));
    assert_eq!(lines[1]["type"], "function");
    assert_eq!(lines[1]["value"], serde_json::json!({"method": "velocity", "of": "ptp"}));
}

fn repl_with(input: &[u8], dir: &std::path::Path) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_robo"))
        .arg("repl")
        .current_dir(dir)
        .env("ROBO_HISTORY", dir.join("history"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn repl_continues_after_equals_answers_help_requests_and_keeps_ans() {
    let d = temp_dir("repl-first-hour");
    let out = repl_with(
        b"fn sq(x) =\n  x^2\nsq(3)\n?fk\nhelp(rotz)\nhelp while\n1 + 1\nans * 10\n_ + 1\n:type fk\n:help\nlet m = [1,\n 2\n",
        &d,
    );
    let (so, se) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(so.contains("sq(3) = 9"), "a newline after `=` continues: {so}{se}");
    assert!(so.contains("Forward kinematics"), "?fk: {so}");
    assert!(so.contains("Rotation about the z axis"), "help(rotz): {so}");
    assert!(so.contains("runs the block while COND is true"), "help while: {so}");
    assert!(so.contains("ans * 10 = 20") && so.contains("_ + 1 = 21"), "ans and _: {so}");
    assert!(so.contains("function\n  fk(robot, q, frame:?)"), ":type shows the forms: {so}");
    assert!(so.contains("spatial:") && so.contains("kinematics:"), ":help lists builtins by family: {so}");
    assert!(se.contains("this `[` is not closed"), "unclosed input at the end is reported: {se}");
}

#[test]
fn repl_rejects_input_that_is_not_utf8() {
    let d = temp_dir("repl-utf8");
    let out = repl_with(b"let a = 1\n\xff\xfe\n", &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not UTF-8"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("robo::io::utf8"));
}

#[test]
fn help_topics_wrap_and_end_quietly_on_a_closed_pipe() {
    let d = temp_dir("help");
    for topic in ["deg", "set", "robot", "while", "fk"] {
        let out = robo(&["help", topic], &d);
        assert_eq!(out.status.code(), Some(0), "robo help {topic}");
        assert!(!out.stdout.is_empty());
    }
    let out = robo(&["help"], &d);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.lines().all(|l| l.chars().count() <= 80), "wrapped to 80 columns off a terminal");
    assert_eq!(robo(&["help", "nosuchthing"], &d).status.code(), Some(2));
    // the reader goes away before robo writes: no panic, no error
    write(&d, "t.robo", "check 1 == 1\n");
    for args in [&["help"][..], &["test", "t.robo"][..]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_robo"))
            .args(args)
            .current_dir(&d)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "robo {args:?} | head: {err}");
    }
}

#[test]
fn run_reads_standard_input_and_test_names_missing_paths() {
    let d = temp_dir("stdin");
    let mut child = Command::new(env!("CARGO_BIN_EXE_robo"))
        .args(["run", "-"])
        .current_dir(&d)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b"let a = 2\na * 21\n").unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("a * 21 = 42"));
    let out = robo(&["test", "nonexistent"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no such file or folder `nonexistent`"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("robo::io::not_found"));
}

/// The pictures of planning: the path over the C-space beside the workspace, and the animation, whose
/// link ends must be the arm's joint positions (computed here for the planar arm) at the path's ends.
#[test]
fn path_pictures_and_the_animation_show_the_arm_where_it_is() {
    let d = temp_dir("animate");
    write(
        &d,
        "a.robo",
        "use \"robots/planar2\"\nworld w { sphere radius: 0.3 at: trans(1.2, 0.6, 0) }\n\
         let p = plan(planar2, in: w, from: [0, 0], to: [90deg, 30deg], seed: 1, step: 5deg)\n\
         plot(p, \"path.svg\")\nanimate(planar2, p, \"move.svg\", duration: 3s)\n\
         animate(planar2, spline(p.waypoints), \"timed.svg\", in: w)\n\
         plot(roadmap(planar2, in: w, samples: 40), \"map.svg\")\n",
    );
    let out = robo(&["run", "a.robo"], &d);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let path = std::fs::read_to_string(d.join("path.svg")).unwrap();
    // the C-space (with the tree) and the workspace (with the obstacle) in one picture
    assert!(path.contains("C_obs") && path.contains("x–y") && path.contains("<circle"), "{path}");
    assert!(std::fs::read_to_string(d.join("map.svg")).unwrap().matches("<line").count() > 40);
    let svg = std::fs::read_to_string(d.join("move.svg")).unwrap();
    // two links, four animated coordinates each, 121 frames, 3 s
    assert_eq!(svg.matches("<animate ").count(), 8);
    assert!(svg.contains(r#"dur="3.000s""#) && svg.contains(r#"repeatCount="indefinite""#));
    let values = |attr: &str| -> Vec<Vec<f64>> {
        svg.split(&format!(r#"attributeName="{attr}" values=""#))
            .skip(1)
            .map(|rest| rest.split('"').next().unwrap().split(';').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (x2, y2) = (values("x2"), values("y2"));
    assert!(x2.iter().all(|v| v.len() == 121));
    // page coordinates are an affine map of the world's: the elbow and the tool at the start (q = 0: at
    // (1, 0) and (1.8, 0)) and at the goal (q = (90°, 30°): at (0, 1) and (−0.4, 1.69282)) must map alike
    let (elbow, tool) = (0, 1);
    let (sx, ox) = ((x2[tool][0] - x2[elbow][0]) / 0.8, x2[elbow][0] - (x2[tool][0] - x2[elbow][0]) / 0.8);
    let last = 120;
    let world_x = |page: f64| (page - ox) / sx;
    assert!((world_x(x2[elbow][last]) - 0.0).abs() < 0.02, "elbow x at the goal: {}", world_x(x2[elbow][last]));
    assert!((world_x(x2[tool][last]) + 0.4).abs() < 0.02, "tool x at the goal: {}", world_x(x2[tool][last]));
    // y: the start has both at 0, the goal's elbow at 1 (up is −y on the page)
    let (y0, sy) = (y2[elbow][0], y2[elbow][0] - y2[elbow][last]);
    assert!((y2[tool][0] - y0).abs() < 0.02 * sy.abs());
    assert!(((y0 - y2[tool][last]) / sy - 1.69282).abs() < 0.02);
    assert!(std::fs::read_to_string(d.join("timed.svg")).unwrap().contains("<animate "));
}
