//! No input makes robo panic: seeded random token soup and mutated valid scripts through parse, check and
//! eval. Each failing input is printed so it can become a snapshot case.

mod common;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

const TOKENS: &[&str] = &[
    "let",
    "x",
    "y",
    "=",
    "fn",
    "f",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    ";",
    "\n",
    "+",
    "-",
    "*",
    "/",
    "^",
    "'",
    ".",
    "..",
    "≈",
    "~=",
    "tol",
    "==",
    "<",
    "and",
    "or",
    "not",
    "if",
    "else",
    "for",
    "in",
    "print",
    "check",
    "use",
    "\"angles\"",
    "set",
    "angles",
    "deg",
    "1",
    "0",
    "2.5",
    "90deg",
    "1e-9",
    "-3",
    "0.5m",
    "pi",
    "true",
    "\"s\"",
    "rotz",
    "trans",
    "inv",
    "quat",
    "euler",
    "\"zyz\"",
    "slerp",
    "dualquat",
    "pose",
    "rotation",
    "eye",
    "zeros",
    "svd",
    "eig",
    "solve",
    "diag",
    "min",
    "sqrt",
    "acos",
    "T",
    "R",
    "p",
    "w",
    "axis:",
    "angle:",
    "rotation:",
    "translation:",
    "x[1]",
    "[1, 2, 3]",
    "[[1, 0], [0, 1]]",
    "1..3",
    "#",
    "\\",
    "robot",
    "arm",
    "dh",
    "standard",
    "modified",
    "|",
    "| q1 | 0 | 1m | 0 |",
    "| theta | d | a | alpha |",
    "dynamics",
    "| link | mass |",
    "| 1 | 2kg |",
    "base",
    "tool",
    "config",
    "from",
    "fk",
    "ik",
    "ik_all",
    "jacobian",
    "rne",
    "fdyn",
    "mass_matrix",
    "simulate",
    "pid",
    "for:",
    "dt:",
    "0.01",
    "target:",
    "kp:",
    "arm.n",
    "use \"robots/planar2\"",
    "planar2",
    "[0, 0]",
    "urdf",
    "\"x.urdf\"",
    "plot",
    "manipulability",
    "singular",
    "ptp",
    "spline",
    "bezier",
    "lin",
    "sample",
    "sequence",
    "split",
    "check_limits",
    "vmax:",
    "amax:",
    "sync:",
    "\"full\"",
    "to:",
    "zone:",
    "duration:",
    "times:",
    "n:",
    "m",
    "m(0.5)",
    "m.velocity",
];

fn run_guarded(text: &str) {
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let _ = common::run_text("<fuzz>", text, None, robo::output::Format::Text);
        let _ = common::run_text("<fuzz>", text, None, robo::output::Format::Json);
    }));
    if result.is_err() {
        panic!("robo panicked on this input:\n{text}");
    }
}

#[test]
fn random_token_soup_never_panics() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    for _ in 0..3000 {
        let n = rng.random_range(1..25);
        let mut text = String::new();
        for _ in 0..n {
            text.push_str(TOKENS[rng.random_range(0..TOKENS.len())]);
            text.push(' ');
        }
        run_guarded(&text);
    }
}

#[test]
fn mutated_valid_scripts_never_panic() {
    let seeds = [
        include_str!("../examples/tour.robo"),
        include_str!("../examples/robots.robo"),
        include_str!("lang/kinematics.robo"),
        include_str!("lang/dynamics.robo"),
        include_str!("lang/spatial.robo"),
        include_str!("lang/linalg.robo"),
        include_str!("lang/language.robo"),
        include_str!("lang/trajectories.robo"),
        include_str!("lang/maps.robo"),
        include_str!("lang/symbolic.robo"),
        include_str!("lang/control.robo"),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for _ in 0..400 {
        let base: Vec<char> = seeds[rng.random_range(0..seeds.len())].chars().collect();
        let mut chars = base.clone();
        for _ in 0..rng.random_range(1..6) {
            if chars.is_empty() {
                break;
            }
            let at = rng.random_range(0..chars.len());
            match rng.random_range(0..3) {
                0 => {
                    chars.remove(at);
                }
                1 => {
                    chars.insert(at, ['(', ')', '[', ']', ',', '\'', '"', '-', '0', 'x', '\n'][rng.random_range(0..11)])
                }
                _ => {
                    let other = base[rng.random_range(0..base.len())];
                    chars[at] = other;
                }
            }
        }
        // keep runs short: cut after a few lines
        let text: String = chars.into_iter().collect();
        let short: String = text.lines().take(30).collect::<Vec<_>>().join("\n");
        run_guarded(&short);
    }
}

/// A diagnostic 65,537 columns into a line (miette draws columns below 65,536 only) is rendered without
/// the source line, and names the line and column.
#[test]
fn a_diagnostic_far_into_a_long_line_is_rendered() {
    let text = format!("{}nosuchname\n", " ".repeat(65_536));
    let r = common::run_text("long.robo", &text, None, robo::output::Format::Text);
    assert_eq!(r.status, robo::session::Status::Error);
    assert!(r.stderr.contains("unknown name `nosuchname`"), "{}", &r.stderr[..r.stderr.len().min(300)]);
    assert!(r.stderr.contains("long.robo:1:65537") && r.stderr.contains("too long to show"));
}
