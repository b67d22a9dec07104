//! Runs `robo test tests/lang`: the language testing itself with `check` statements.

use std::process::Command;

#[test]
fn language_tests_pass() {
    let out = Command::new(env!("CARGO_BIN_EXE_robo"))
        .args(["test", "tests/lang"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "robo test failed:\n{stdout}\n{stderr}");
    assert!(stdout.contains(" 0 failed"), "{stdout}");
    // every file reports ok, and a good number of checks ran
    let files = stdout.lines().filter(|l| l.contains(" ... ")).count();
    assert!(files >= 3, "{stdout}");
    assert!(!stdout.contains("FAILED") && !stdout.contains("ERROR"), "{stdout}");
}
