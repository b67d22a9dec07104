//! The engine must not know the language exists: no spans, values, diagnostics or IO under `src/engine/`.

use std::path::Path;

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let p = entry.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn engine_does_not_import_the_language_side() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("src/engine.rs")];
    rust_files(&root.join("src/engine"), &mut files);
    assert!(files.len() > 3, "engine files found: {files:?}");
    let forbidden = [
        "crate::syntax",
        "crate::value",
        "crate::eval",
        "crate::check",
        "crate::builtins",
        "crate::diag",
        "crate::output",
        "crate::session",
        "crate::repl",
        "crate::cli",
        "miette",
        "pest",
        "Value",
        "Span",
        "std::io",
        "std::fs",
        "println!",
        "eprintln!",
        "print!",
    ];
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for word in forbidden {
                assert!(!code.contains(word), "{}:{}: the engine uses `{word}`: {line}", f.display(), n + 1);
            }
        }
    }
}
