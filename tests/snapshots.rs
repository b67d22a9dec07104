//! Snapshot tests driven by folders: every `tests/cases/<stage>/{ok,err}/*.robo` is run and its source,
//! output, diagnostics and exit code are compared with `tests/snapshots/`. Files under `ok/` must exit 0,
//! files under `err/` must not.

mod common;

use std::path::Path;

use robo::output::Format;

fn render(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("readable case");
    let rel = path.strip_prefix(common::root()).unwrap_or(path);
    let name = rel.display().to_string().replace('\\', "/");
    // what a case writes (plots, CSV) goes to a scratch folder, never into tests/cases/
    let out = common::empty_dir("snapshot");
    let run = common::run_text_out(&name, &text, Some(path), Format::Text, &out);
    let expect_ok = rel.components().any(|c| c.as_os_str() == "ok");
    let code = run.status.exit_code();
    if expect_ok {
        assert_eq!(code, 0, "{name} should succeed:\n{}", run.stderr);
    } else {
        assert_ne!(code, 0, "{name} should fail");
    }
    let trim = |s: &str| s.lines().map(str::trim_end).collect::<Vec<_>>().join("\n");
    format!(
        "----- SOURCE\n{}\n----- OUTPUT\n{}\n----- ERROR\n{}\n----- EXIT {code}\n",
        text.trim_end(),
        trim(&run.stdout),
        trim(&run.stderr)
    )
}

macro_rules! stage {
    ($test:ident, $pattern:literal) => {
        #[test]
        fn $test() {
            insta::glob!($pattern, |path| {
                insta::assert_snapshot!(render(path));
            });
        }
    };
}

stage!(syntax, "cases/syntax/**/*.robo");
stage!(check, "cases/check/**/*.robo");
stage!(eval, "cases/eval/**/*.robo");
stage!(spatial, "cases/spatial/**/*.robo");
stage!(robot, "cases/robot/**/*.robo");
stage!(dynamics, "cases/dynamics/**/*.robo");
stage!(trajectory, "cases/trajectory/**/*.robo");
stage!(limits, "cases/limits/**/*.robo");
stage!(world, "cases/world/**/*.robo");
stage!(map, "cases/map/**/*.robo");
stage!(symbolic, "cases/symbolic/**/*.robo");
stage!(control, "cases/control/**/*.robo");
stage!(exercise, "cases/exercise/**/*.robo");
