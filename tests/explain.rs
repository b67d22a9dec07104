//! `robo explain`: every code the source can emit has an explanation, every explanation names a code the
//! source emits, and every explanation's example produces its code.

mod common;

use std::collections::BTreeSet;
use std::path::Path;

use robo::output::Format;

fn sources(dir: &Path, out: &mut Vec<String>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") && !p.ends_with("explain.rs") {
            out.push(std::fs::read_to_string(&p).unwrap());
        }
    }
}

/// Every `"robo::…"` literal and `error[robo::…]` in the source of both crates.
fn emitted() -> BTreeSet<String> {
    let mut texts = Vec::new();
    sources(&common::root().join("src"), &mut texts);
    sources(&common::root().join("crates/robo-engine/src"), &mut texts);
    let mut codes = BTreeSet::new();
    for t in &texts {
        for (open, close) in [("\"robo::", '"'), ("error[robo::", ']')] {
            let mut rest = t.as_str();
            while let Some(i) = rest.find(open) {
                let after = &rest[i + open.len()..];
                let end = after
                    .find(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == ':'))
                    .unwrap_or(after.len());
                if after[end..].starts_with(close) && end > 0 && !after[..end].ends_with(':') {
                    codes.insert(format!("robo::{}", &after[..end]));
                }
                rest = &after[end..];
            }
        }
    }
    codes
}

#[test]
fn every_emitted_code_has_an_explanation_and_no_explanation_is_stale() {
    let known: BTreeSet<String> = robo::explain::EXPLANATIONS.iter().map(|e| e.code.to_string()).collect();
    let mut emitted = emitted();
    // emitted by `robo explain` itself (its own file is not scanned: it names every code)
    emitted.insert("robo::explain".to_string());
    assert!(emitted.len() > 150, "the scan finds the codes ({})", emitted.len());
    let missing: Vec<_> = emitted.difference(&known).collect();
    assert!(missing.is_empty(), "codes without an explanation: {missing:?}");
    let stale: Vec<_> = known.difference(&emitted).collect();
    assert!(stale.is_empty(), "explanations of codes nothing emits: {stale:?}");
    assert_eq!(known.len(), robo::explain::EXPLANATIONS.len(), "each code explained once");
}

#[test]
fn every_example_produces_its_code() {
    let dir = common::empty_dir("explain-examples");
    let mut wrong = Vec::new();
    for e in robo::explain::EXPLANATIONS {
        let Some(example) = e.example else { continue };
        let path = dir.join("example.robo");
        std::fs::write(&path, example).unwrap();
        let run = common::run_text_out("example.robo", example, Some(&path), Format::Text, &dir);
        let all = format!("{}{}", run.stdout, run.stderr);
        let found = all.lines().any(|l| l.trim() == e.code || l.contains(&format!("[{}]", e.code)));
        if !found {
            wrong.push(format!("{}:\n{example}\n--- gave:\n{all}", e.code));
        }
    }
    assert!(wrong.is_empty(), "{} examples do not produce their code:\n\n{}", wrong.len(), wrong.join("\n\n"));
}

#[test]
fn the_command_prints_an_explanation_or_fails() {
    let out =
        std::process::Command::new(env!("CARGO_BIN_EXE_robo")).args(["explain", "name::unknown"]).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("robo::name::unknown\n\n") && text.contains("For example:"), "{text}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_robo"))
        .args(["explain", "robo::nme::unknown"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("did you mean `robo::name::unknown`?"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("error[robo::explain]"));
}

/// Codes a script alone cannot produce (files, flags, the REPL) are produced by some other test: their code
/// appears in a snapshot or a test file.
#[test]
fn every_code_without_an_example_is_tested_elsewhere() {
    let mut texts = String::new();
    for dir in ["tests", "tests/snapshots"] {
        for e in std::fs::read_dir(common::root().join(dir)).unwrap().flatten() {
            let p = e.path();
            if p.is_file() {
                texts.push_str(&std::fs::read_to_string(&p).unwrap_or_default());
            }
        }
    }
    let untested: Vec<&str> = robo::explain::EXPLANATIONS
        .iter()
        .filter(|e| e.example.is_none() && !texts.contains(e.code) && !UNREACHABLE.contains(&e.code))
        .map(|e| e.code)
        .collect();
    assert!(untested.is_empty(), "codes no test produces: {untested:?}");
}

/// Internal guards behind earlier checks: no input reaches them today (kept so that a change that makes them
/// reachable reports an error instead of panicking).
const UNREACHABLE: &[&str] = &[
    "robo::kinematics",
    "robo::control",
    "robo::plot",
    "robo::value::svd",
    "robo::value::nan",
    "robo::dh::invalid",
    "robo::io::closed",
    // no input found yet that reaches it: a single LIN or CIRC that cannot be followed is refused when made
    "robo::trajectory::follow",
    // the line editor failing to start or to read (not a terminal problem a test can make)
    "robo::repl",
    // the formatter's own safety net: its tests format every script of the repository without reaching it
    "robo::fmt::meaning",
];
