//! `robo fmt`: idempotent and meaning-preserving on every script of the repository (a formatted script
//! prints the same values as the original), and the command's check mode, in-place mode and errors.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use robo::output::Format;

fn robo_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            robo_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "robo") {
            out.push(p);
        }
    }
}

/// The printed values of a run, as JSON without the `source` field (the echo of the source text, which
/// formatting may respace).
fn values(name: &str, text: &str, path: &Path, out: &Path) -> (Vec<serde_json::Value>, String) {
    let run = common::run_text_out(name, text, Some(path), Format::Json, out);
    let values = run
        .stdout
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap_or(serde_json::Value::String(l.into()));
            if let Some(o) = v.as_object_mut() {
                o.remove("source");
            }
            v
        })
        .collect();
    (values, run.stderr.lines().filter(|l| !l.contains("─") && !l.contains('│')).count().to_string())
}

#[test]
fn formatting_is_idempotent_and_keeps_what_every_script_prints() {
    let mut files = Vec::new();
    for dir in ["examples", "stdlib", "tests/cases"] {
        robo_files(&common::root().join(dir), &mut files);
    }
    let out = common::empty_dir("fmt-runs");
    let mut runs = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let formatted = match robo::fmt::format(&text) {
            Ok(t) => t,
            Err(robo::fmt::FmtError::Syntax(_)) => continue, // the syntax error cases
            Err(e) => panic!("{}: {e:?}", f.display()),
        };
        assert_eq!(robo::fmt::format(&formatted).unwrap(), formatted, "{}: not idempotent", f.display());
        // what a script prints does not change (the error cases print their error at the same place)
        let is_ok_case =
            f.components().any(|c| c.as_os_str() == "ok") || f.starts_with(common::root().join("examples"));
        if is_ok_case && text != formatted {
            let name = f.display().to_string();
            assert_eq!(values(&name, &text, f, &out), values(&name, &formatted, f, &out), "{name}");
            runs += 1;
        }
    }
    assert!(files.len() > 100 && runs > 5, "{} files, {runs} compared by running", files.len());
}

#[test]
fn the_repository_is_formatted() {
    let out = Command::new(env!("CARGO_BIN_EXE_robo"))
        .args(["fmt", "--check", "examples", "stdlib", "tests/lang"])
        .current_dir(common::root())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
}

#[test]
fn check_mode_in_place_mode_and_errors() {
    let dir = common::empty_dir("fmt-cli");
    let messy = "let x=1+2\nrobot r {\ndh standard {\n| theta | d | a | alpha |\n| q1 | 0 | 1m | 0 |\n}\n}\n";
    std::fs::write(dir.join("a.robo"), messy).unwrap();
    let run = |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_robo")).args(args).current_dir(&dir).output().unwrap();
    let out = run(&["fmt", "--check", "a.robo"]);
    assert_eq!(out.status.code(), Some(1));
    let shown = String::from_utf8_lossy(&out.stdout);
    assert!(
        shown.contains("a.robo is not formatted") && shown.contains("- let x=1+2") && shown.contains("+ let x = 1 + 2"),
        "{shown}"
    );
    assert_eq!(std::fs::read_to_string(dir.join("a.robo")).unwrap(), messy, "--check writes nothing");
    let out = run(&["fmt", "."]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        std::fs::read_to_string(dir.join("a.robo")).unwrap(),
        "let x = 1 + 2\nrobot r {\n  dh standard {\n    | theta | d | a  | alpha |\n    | q1    | 0 | 1m | 0     |\n  }\n}\n"
    );
    assert_eq!(run(&["fmt", "--check", "a.robo"]).status.code(), Some(0));
    // a file that does not parse: its diagnostic, exit 2, untouched
    std::fs::write(dir.join("b.robo"), "let x = [1, 2\n").unwrap();
    let out = run(&["fmt", "b.robo"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("robo::syntax"));
    assert_eq!(std::fs::read_to_string(dir.join("b.robo")).unwrap(), "let x = [1, 2\n");
}
