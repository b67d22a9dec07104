//! Determinism: every example run twice prints the same bytes and writes the same files byte for byte, and
//! grading a class twice gives the same report (plans, IK restarts and samplers are seeded; wall times are
//! never printed).

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            for (k, v) in files(&p) {
                out.insert(PathBuf::from(p.file_name().unwrap()).join(k), v);
            }
        } else {
            out.insert(p.file_name().unwrap().into(), std::fs::read(&p).unwrap());
        }
    }
    out
}

fn run_twice(args: &[&str], name: &str) {
    let mut seen = Vec::new();
    for k in 0..2 {
        let out_dir = common::empty_dir(&format!("determinism-{name}-{k}"));
        let mut full: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        if full[0] == "run" {
            full.push("--out".into());
            full.push(out_dir.display().to_string());
        } else {
            full.push("--report".into());
            full.push(out_dir.display().to_string());
        }
        let out = Command::new(env!("CARGO_BIN_EXE_robo")).args(&full).current_dir(common::root()).output().unwrap();
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        seen.push((out.stdout, out.stderr, files(&out_dir)));
    }
    assert!(seen[0].0 == seen[1].0, "{name}: stdout differs between two runs");
    assert!(seen[0].1 == seen[1].1, "{name}: stderr differs between two runs");
    assert_eq!(seen[0].2.keys().collect::<Vec<_>>(), seen[1].2.keys().collect::<Vec<_>>(), "{name}: other files");
    for (f, bytes) in &seen[0].2 {
        assert!(*bytes == seen[1].2[f], "{name}: {} differs between two runs", f.display());
    }
}

#[test]
fn examples_print_and_write_the_same_bytes_every_time() {
    let dir = common::root().join("examples");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "robo") {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            run_twice(&["run", p.to_str().unwrap()], &name);
            n += 1;
        }
    }
    assert!(n >= 4);
    run_twice(&["run", "examples/grading/solution.robo"], "solution");
    run_twice(&["grade", "examples/grading/solution.robo", "examples/grading/answers", "--format", "json"], "grade");
}
