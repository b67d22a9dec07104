//! The capability boundary as a user meets it: paths relative to the script, `--out`, the sandbox, the
//! execution budget (time, steps) and Ctrl-C in the REPL. Each runs the real binary.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;

fn robo(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robo")).args(args).current_dir(dir).output().unwrap()
}

fn fresh(name: &str) -> common::Scratch {
    common::empty_dir(&format!("caps-{name}"))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const PLOT: &str = "use \"robots/planar2\"\nplot(planar2, [30deg, 45deg], \"arm.svg\")\n";
const LOOP: &str = "let x = 1\nfor i in 1..1e15 {\n  let y = i\n}\n";

#[test]
fn a_script_writes_next_to_itself_from_any_folder() {
    let (script_dir, caller) = (fresh("beside"), fresh("caller"));
    std::fs::write(script_dir.join("p.robo"), PLOT).unwrap();
    let out = robo(&["run", script_dir.join("p.robo").to_str().unwrap()], &caller);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(script_dir.join("arm.svg").is_file(), "the plot is next to the script");
    assert!(!caller.join("arm.svg").exists(), "nothing in the caller's folder");
    // a relative script path works the same
    std::fs::remove_file(script_dir.join("arm.svg")).unwrap();
    let parent = script_dir.parent().unwrap();
    let rel = format!("{}/p.robo", script_dir.file_name().unwrap().to_str().unwrap());
    assert_eq!(robo(&["run", &rel], parent).status.code(), Some(0));
    assert!(script_dir.join("arm.svg").is_file());
}

#[test]
fn out_sends_written_files_to_a_folder() {
    let (script_dir, out_dir) = (fresh("out-script"), fresh("out-dir"));
    std::fs::write(script_dir.join("p.robo"), PLOT).unwrap();
    let out = robo(&["run", "p.robo", "--out", out_dir.to_str().unwrap()], &script_dir);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out_dir.join("arm.svg").is_file());
    assert!(!script_dir.join("arm.svg").exists());
    // --out must be a folder
    let bad = robo(&["run", "p.robo", "--out", "no-such-folder"], &script_dir);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("is not a folder"), "{}", stderr(&bad));
}

#[test]
fn the_sandbox_refuses_reads_outside_and_all_writes() {
    let d = fresh("sandbox");
    let inner = d.join("student");
    std::fs::create_dir_all(&inner).unwrap();
    std::fs::write(d.join("secret.robo"), "let s = 42\n").unwrap();
    std::fs::write(inner.join("local.robo"), "let here = 1\n").unwrap();
    let cases = [
        ("escape.robo", "use \"../secret\"\n", "robo::sandbox::read", "use \"../secret\""),
        ("deep.robo", "use \"../../x\"\n", "robo::sandbox::read", "use \"../../x\""),
        ("etc.robo", "let r = urdf(\"/etc/hostname\")\n", "robo::sandbox::read", "urdf(\"/etc/hostname\")"),
        ("write.robo", PLOT, "robo::sandbox::write", "\"arm.svg\""),
        ("csv.robo", "write_csv([[1, 2]], \"t.csv\")\n", "robo::sandbox::write", "\"t.csv\""),
    ];
    for (name, text, code, line) in cases {
        std::fs::write(inner.join(name), text).unwrap();
        let out = robo(&["run", "--sandbox", name], &inner);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(code) && err.contains("sandbox"), "{name}: {err}");
        assert!(err.contains(line), "{name} shows the line: {err}");
    }
    assert!(!inner.join("arm.svg").exists() && !inner.join("t.csv").exists(), "nothing was written");
    // what the sandbox allows: files in the folder, the stdlib
    std::fs::write(inner.join("fine.robo"), "use \"local\"\nuse \"robots/puma560\"\nhere + puma560.n\n").unwrap();
    let out = robo(&["run", "--sandbox", "fine.robo"], &inner);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("= 7"));
    // the same files run unsandboxed
    assert_eq!(robo(&["run", "escape.robo"], &inner).status.code(), Some(0));
}

#[test]
fn a_runaway_loop_stops_at_the_timeout_and_at_the_step_limit() {
    let d = fresh("runaway");
    std::fs::write(d.join("loop.robo"), LOOP).unwrap();
    let start = Instant::now();
    let out = robo(&["run", "--timeout", "300ms", "loop.robo"], &d);
    let took = start.elapsed();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("robo::limit::time") && err.contains("0.3 s"), "{err}");
    assert!(err.contains("for i in 1..1e15 {"), "the diagnostic is at the loop: {err}");
    assert!(took < Duration::from_secs(20), "stopped promptly: {took:?}");

    let out = robo(&["run", "--max-steps", "5000", "loop.robo"], &d);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("robo::limit::steps") && err.contains("5000 steps"), "{err}");
    assert!(err.contains("for i in 1..1e15 {"), "{err}");

    // exactly N iterations fit in N steps; one more does not
    std::fs::write(d.join("ten.robo"), "for i in 1..10 {\n  let y = i\n}\n").unwrap();
    assert_eq!(robo(&["run", "--max-steps", "10", "ten.robo"], &d).status.code(), Some(0));
    assert_eq!(robo(&["run", "--max-steps", "9", "ten.robo"], &d).status.code(), Some(2));

    // a recursion counts its calls; engine loops (simulation steps) count too
    std::fs::write(d.join("rec.robo"), "fn f(n) = if n == 0 { 0 } else { f(n - 1) + 1 }\nf(100)\n").unwrap();
    let out = robo(&["run", "--max-steps", "50", "rec.robo"], &d);
    assert!(stderr(&out).contains("robo::limit::steps"), "{}", stderr(&out));
    std::fs::write(
        d.join("sim.robo"),
        "use \"robots/puma560\"\nsimulate(puma560, from: puma560.qz, for: 1s, dt: 1ms)\n",
    )
    .unwrap();
    let out = robo(&["run", "--max-steps", "500", "sim.robo"], &d);
    assert!(stderr(&out).contains("robo::limit::steps"), "{}", stderr(&out));
    assert_eq!(robo(&["run", "--max-steps", "5000", "sim.robo"], &d).status.code(), Some(0));

    // a while loop spends a step per iteration too
    std::fs::write(d.join("while.robo"), "let k = 0\nwhile true {\n  k = k + 1\n}\n").unwrap();
    let out = robo(&["run", "--max-steps", "1000", "while.robo"], &d);
    let err = stderr(&out);
    assert!(err.contains("robo::limit::steps") && err.contains("while true {"), "{err}");

    // bad limits are refused by the command line
    assert_eq!(robo(&["run", "--timeout", "soon", "loop.robo"], &d).status.code(), Some(2));
}

#[test]
fn the_sandbox_has_a_time_limit_of_its_own() {
    let d = fresh("sandbox-time");
    std::fs::write(d.join("loop.robo"), LOOP).unwrap();
    let out = robo(&["run", "--sandbox", "--timeout", "200ms", "loop.robo"], &d);
    assert!(stderr(&out).contains("robo::limit::time"), "{}", stderr(&out));
    let out = robo(&["run", "--sandbox", "--max-steps", "1000", "loop.robo"], &d);
    assert!(stderr(&out).contains("robo::limit::steps"), "{}", stderr(&out));
}

#[test]
fn scripts_are_read_only_from_regular_files() {
    let d = fresh("devices");
    let out = robo(&["run", "/dev/zero"], &d);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not a regular file"), "{}", stderr(&out));
    let out = robo(&["run", "."], &d);
    assert_eq!(out.status.code(), Some(2));
}

#[cfg(unix)]
#[test]
fn ctrl_c_in_the_repl_interrupts_the_line_and_keeps_the_bindings() {
    use std::io::{BufRead, BufReader};
    let d = fresh("sigint");
    let mut child = Command::new(env!("CARGO_BIN_EXE_robo"))
        .arg("repl")
        .current_dir(&d)
        .env("ROBO_HISTORY", d.join("history"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    // one input: it prints, then loops; the loop is running once "go" has been read
    stdin.write_all(b"let a = 41\nprint \"go\"; for i in 1..1e15 { let y = i }\n").unwrap();
    stdin.flush().unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut seen = String::new();
    while !seen.contains("go") {
        let mut line = String::new();
        if out.read_line(&mut line).unwrap() == 0 {
            panic!("the REPL ended before the loop: {seen}");
        }
        seen.push_str(&line);
    }
    // interrupt it as a terminal's Ctrl-C would
    let status = Command::new("kill").arg("-INT").arg(child.id().to_string()).status().unwrap();
    assert!(status.success());
    stdin.write_all(b"a + 1\n").unwrap();
    drop(stdin);
    // read the rest on a thread, so a REPL that does not stop is killed instead of hanging the test
    let reader = std::thread::spawn(move || {
        let mut rest = String::new();
        let _ = std::io::Read::read_to_string(&mut out, &mut rest);
        rest
    });
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(30) {
            let _ = child.kill();
            panic!("the REPL did not stop its loop");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let rest = reader.join().unwrap();
    let out = child.wait_with_output().unwrap();
    let se = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "the REPL goes on and ends normally: {se}");
    assert!(se.contains("interrupted"), "{se}");
    assert!(rest.contains("a + 1 = 42"), "the binding made before survives: {rest} / {se}");
}

#[test]
fn a_run_never_overwrites_scripts_or_its_inputs_and_writes_only_beside_itself() {
    let d = fresh("writes");
    let s = d.join("s");
    std::fs::create_dir_all(&s).unwrap();
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/stdlib/robots/ur5.urdf"), s.join("arm.urdf")).unwrap();
    let cases = [
        ("script.robo", "write_csv([[1, 2]], \"other.robo\")\n", "it is a .robo script"),
        ("itself.robo", "write_csv([[1, 2]], \"itself.robo\")\n", "it is a .robo script"),
        ("input.robo", "let arm = urdf(\"arm.urdf\")\nwrite_csv([[1, 2]], \"arm.urdf\")\n", "this run read it"),
        ("outside.robo", "write_csv([[1, 2]], \"../outside.csv\")\n", "where this run writes"),
    ];
    for (name, text, why) in cases {
        std::fs::write(s.join(name), text).unwrap();
        let out = robo(&["run", name], &s);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains("robo::io::refused") && err.contains(why), "{name}: {err}");
    }
    assert!(std::fs::read_to_string(s.join("itself.robo")).unwrap().starts_with("write_csv"), "the script is intact");
    assert!(std::fs::read_to_string(s.join("arm.urdf")).unwrap().contains("<robot"), "the input is intact");
    assert!(!d.join("outside.csv").exists());
    // --allow-write lets it write elsewhere; --out makes DIR the place
    assert_eq!(robo(&["run", "--allow-write", "outside.robo"], &s).status.code(), Some(0));
    assert!(d.join("outside.csv").is_file());
    std::fs::write(s.join("beside.robo"), "write_csv([[1, 2]], \"t.csv\")\n").unwrap();
    let o = d.join("o");
    std::fs::create_dir_all(&o).unwrap();
    assert_eq!(robo(&["run", "--out", o.to_str().unwrap(), "beside.robo"], &s).status.code(), Some(0));
    assert!(o.join("t.csv").is_file());
}
