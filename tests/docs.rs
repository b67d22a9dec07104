//! The documentation runs: every ```robo block of docs/language.md and README.md, every builtin's example,
//! every file in examples/; and the builtin reference in docs/language.md matches the doc entries
//! (regenerate with `ROBO_BLESS=1 cargo test --test docs`).

mod common;

use std::process::Command;

use robo::output::Format;
use robo::session::Status;

fn robo_blocks(markdown: &str) -> Vec<(usize, String)> {
    let mut blocks = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for (n, line) in markdown.lines().enumerate() {
        match &mut current {
            None if line.trim_start() == "```robo" => current = Some((n + 1, String::new())),
            Some(_) if line.trim_start() == "```" => blocks.extend(current.take()),
            Some((_, text)) => {
                text.push_str(line);
                text.push('\n');
            }
            None => {}
        }
    }
    blocks
}

/// Runs each block as a script saved alone in an empty folder: what a reader who copies it gets. Returns
/// the folders (kept for the caller to look into).
fn run_blocks(file: &str) -> Vec<common::Scratch> {
    let text = std::fs::read_to_string(common::root().join(file)).unwrap();
    let blocks = robo_blocks(&text);
    assert!(!blocks.is_empty(), "{file} has robo blocks");
    let mut folders = Vec::new();
    for (line, code) in blocks {
        let dir = common::empty_dir(&format!("doc-{}-{line}", file.replace('/', "-")));
        let script = dir.join("block.robo");
        let r = common::run_text(&format!("{file}:{line}"), &code, Some(&script), Format::Text);
        assert_eq!(r.status, Status::Ok, "{file} block at line {line} failed:\n{code}\n{}", r.stderr);
        folders.push(dir);
    }
    folders
}

#[test]
fn readme_blocks_run() {
    run_blocks("README.md");
}

#[test]
fn language_reference_blocks_run_in_empty_folders_and_write_only_there() {
    let root_before = files_in(common::root());
    let folders = run_blocks("docs/language.md");
    assert_eq!(files_in(common::root()), root_before, "a docs block wrote into the repository root");
    // the plotting blocks wrote next to themselves
    assert!(folders.iter().any(|d| d.join("pid-step.svg").is_file()));
}

#[test]
fn builtin_reference_is_current() {
    let path = common::root().join("docs/language.md");
    let text = std::fs::read_to_string(&path).unwrap();
    let (start, end) = ("<!-- builtins:start -->\n", "<!-- builtins:end -->");
    let a = text.find(start).expect("start marker") + start.len();
    let b = text.find(end).expect("end marker");
    let generated = robo::builtins::markdown_reference();
    if std::env::var_os("ROBO_BLESS").is_some() {
        let updated = format!("{}{}{}", &text[..a], generated, &text[b..]);
        std::fs::write(&path, updated).unwrap();
        return;
    }
    assert!(
        text[a..b] == generated,
        "docs/language.md's builtin list is stale: run `ROBO_BLESS=1 cargo test --test docs`"
    );
}

#[test]
fn every_builtin_example_runs_and_every_builtin_is_documented() {
    for b in robo::builtins::all() {
        assert!(!b.summary.is_empty() && !b.example.is_empty(), "{} needs a summary and an example", b.name);
        assert!(b.example.contains(b.name), "{}'s example should call it: {}", b.name, b.example);
        let dir = common::empty_dir(&format!("example-{}", b.name));
        let r = common::run_text("<example>", b.example, Some(&dir.join("example.robo")), Format::Text);
        assert_eq!(r.status, Status::Ok, "example of {}: {}\n{}", b.name, b.example, r.stderr);
        assert!(r.stderr.is_empty(), "example of {} warns: {}", b.name, r.stderr);
        for form in b.forms {
            for p in *form {
                assert!(!p.doc.is_empty(), "{}: parameter {} undocumented", b.name, p.name);
            }
        }
    }
}

#[test]
fn every_example_file_runs() {
    let dir = common::root().join("examples");
    let before = files_in(&dir);
    // the plots and tables the examples write go to --out, never into examples/
    let out_dir = common::empty_dir("examples-out");
    let mut n = 0;
    for p in &before {
        if p.extension().is_some_and(|e| e == "robo") {
            n += 1;
            let out = Command::new(env!("CARGO_BIN_EXE_robo"))
                .arg("run")
                .arg(p)
                .arg("--out")
                .arg(out_dir.as_os_str())
                .current_dir(&out_dir)
                .output()
                .unwrap();
            assert!(out.status.success(), "{} failed:\n{}", p.display(), String::from_utf8_lossy(&out.stderr));
        }
    }
    assert!(n >= 1);
    assert_eq!(files_in(&dir), before, "running the examples wrote into examples/");
    assert!(out_dir.join("ptp.svg").is_file() && out_dir.join("pid-step.svg").is_file(), "plots went to --out");
}

fn files_in(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
    v.sort();
    v
}

#[test]
fn every_stdlib_file_is_built_in() {
    let dir = common::root().join("stdlib");
    let mut on_disk = Vec::new();
    fn walk(d: &std::path::Path, base: &std::path::Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, base, out);
            } else if p.extension().is_some_and(|x| x == "robo") {
                out.push(p.strip_prefix(base).unwrap().with_extension("").display().to_string().replace('\\', "/"));
            }
        }
    }
    walk(&dir, &dir, &mut on_disk);
    // data files (URDF) are built in too
    for (name, text) in robo::stdlib::DATA {
        assert_eq!(std::fs::read_to_string(dir.join(name)).unwrap(), *text, "stdlib data {name}");
    }
    on_disk.sort();
    let mut built_in: Vec<String> = robo::stdlib::names().map(str::to_string).collect();
    built_in.sort();
    assert_eq!(on_disk, built_in, "src/stdlib.rs must list every file under stdlib/");
    for name in &built_in {
        let r = common::run_text("<stdlib>", &format!("use \"{name}\"\n"), None, Format::Text);
        assert_eq!(r.status, Status::Ok, "stdlib {name}: {}", r.stderr);
    }
}
