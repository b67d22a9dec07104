//! A builtin's fast entry gives what its general path gives: the same value, bit for bit, and the same
//! diagnostic where the general path reports one. The fast entry is taken with the arguments borrowed where
//! they are bound (every argument a name) and with arguments evaluated first (each an `if` expression
//! here); the general path is forced by naming the arguments with their keywords.

mod common;

use robo::output::Format;
use robo::session::Status;

/// Per builtin with a fast entry: argument lists, each a list of expressions bound to names first.
const CASES: &[(&str, &[&[&str]])] = &[
    ("sin", &[&["0.3"], &["-2.5"], &["30deg"], &["1e5"], &["[0.1, 0.2]"]]),
    ("cos", &[&["0.3"], &["-2.5"], &["60deg"], &["[30deg, 40deg]"]]),
    ("tan", &[&["0.3"], &["45deg"], &["90deg"], &["[0.1, 0.2]"]]),
    ("asin", &[&["0.5"], &["-1"], &["1.5"], &["[0.5, 2]"]]),
    ("acos", &[&["0.5"], &["1"], &["-1.01"]]),
    ("atan", &[&["1"], &["-3e8"], &["30deg"]]),
    ("sqrt", &[&["2"], &["0"], &["-1"], &["[4, 9]"]]),
    ("abs", &[&["-2"], &["-30deg"], &["[-1, 2]"]]),
    ("exp", &[&["1"], &["708"], &["710"]]),
    ("log", &[&["2"], &["0"], &["-1"]]),
    ("floor", &[&["2.5"], &["-2.5"]]),
    ("ceil", &[&["2.5"], &["-2.5"]]),
    ("to_deg", &[&["1"], &["30deg"], &["1e307"]]),
    ("to_rad", &[&["180"], &["[90, 180]"]]),
    ("atan2", &[&["1", "2"], &["-1", "-0.5"], &["30deg", "1"], &["0", "0"], &["[1]", "1"]]),
    (
        "fk",
        &[
            &["ur5", "[0.1, -1.2, 0.8, -0.5, 1.1, 0.3]"],
            &["puma560", "[10deg, 20deg, 30deg, 40deg, 50deg, 60deg]"],
            &["planar2", "[30deg, 45deg]"],
            &["planar2", "[1, 2, 3]"],
            &["arm", "[0.5]"],
        ],
    ),
    (
        "jacobian",
        &[
            &["ur5", "[0.1, -1.2, 0.8, -0.5, 1.1, 0.3]"],
            &["puma560", "[0, 0, 0, 0, 0, 0]"],
            &["planar2", "[30deg]"],
            &["arm", "[0.5]"],
        ],
    ),
];

const PRELUDE: &str = "use \"robots/ur5\"\nuse \"robots/puma560\"\nuse \"robots/planar2\"\n\
                       let l1 = sym(\"l1\")\n\
                       robot arm {\n  dh standard {\n    | theta | d | a  | alpha |\n    | q1    | 0 | l1 | 0     |\n  }\n}\n";

/// How the arguments are given.
#[derive(Clone, Copy, PartialEq)]
enum Way {
    /// as names: the fast entry on borrowed values
    Names,
    /// as expressions: the fast entry on evaluated values
    Expressions,
    /// with their keywords: the general path
    Keywords,
}

/// What `name(args…)` gives: the value's full-precision form (`{:?}` of the value), or the error printed.
fn outcome(name: &str, args: &[&str], way: Way) -> String {
    let mut script = String::from(PRELUDE);
    let mut names = Vec::new();
    for (i, a) in args.iter().enumerate() {
        // robots are bound already: pass their names through as they are
        if a.chars().all(|c| c.is_ascii_alphanumeric()) && a.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
            names.push(a.to_string());
        } else {
            script.push_str(&format!("let a{i} = {a}\n"));
            names.push(format!("a{i}"));
        }
    }
    let params = robo::builtins::lookup(name).expect("a builtin").forms[0];
    let call_args: Vec<String> = names
        .iter()
        .zip(params)
        .map(|(n, p)| match way {
            Way::Names => n.clone(),
            Way::Expressions => format!("if true {{ {n} }} else {{ {n} }}"),
            Way::Keywords => format!("{}: {n}", p.name),
        })
        .collect();
    script.push_str(&format!("let result = {name}({})\n", call_args.join(", ")));
    let (mut session, _out, err) = common::session(Format::Text);
    let status = session.run_source("<fast>", &script, None);
    match status {
        Status::Ok => format!("{:?}", session.interp.global("result").expect("bound")),
        other => format!("{other:?}: {}", diagnostic(&err.text())),
    }
}

/// A printed diagnostic without its source excerpt (whose width follows the argument's text): the code,
/// the message, the labels and the help.
fn diagnostic(text: &str) -> String {
    let lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let kept = lines.filter_map(|l| match l.split_once("╰── ") {
        Some((_, label)) => Some(label),
        None => (!l.contains('│') && !l.contains('·') && !l.starts_with('╭') && !l.starts_with('╰')).then_some(l),
    });
    kept.collect::<Vec<_>>().join("\n")
}

#[test]
fn fast_entries_give_what_the_general_path_gives() {
    let mut compared = 0;
    for (name, cases) in CASES {
        for args in *cases {
            let general = outcome(name, args, Way::Keywords);
            for way in [Way::Names, Way::Expressions] {
                assert_eq!(outcome(name, args, way), general, "{name}({})", args.join(", "));
            }
            compared += 1;
        }
    }
    assert_eq!(compared, CASES.iter().map(|(_, c)| c.len()).sum::<usize>());
}

#[test]
fn every_fast_entry_is_compared_here() {
    let mut with_fast: Vec<&str> = robo::builtins::all()
        .iter()
        .enumerate()
        .filter(|(i, _)| robo::builtins::fast(*i).is_some())
        .map(|(_, b)| b.name)
        .collect();
    let mut tested: Vec<&str> = CASES.iter().map(|(n, _)| *n).collect();
    with_fast.sort_unstable();
    tested.sort_unstable();
    assert_eq!(with_fast, tested, "a builtin with a fast entry needs its cases in CASES");
}

#[test]
fn the_fast_path_keeps_angle_tags_and_reports_what_the_general_path_reports() {
    // the result of `abs` keeps the angle of its argument; `sqrt(-1)` is a domain error either way
    let fast = outcome("abs", &["-30deg"], Way::Names);
    assert!(fast.starts_with("Angle("), "{fast}");
    let e = outcome("sqrt", &["-1"], Way::Expressions);
    assert!(e.contains("robo::math::domain"), "{e}");
    let e = outcome("fk", &["planar2", "[1, 2, 3]"], Way::Names);
    assert!(e.contains("robo::value::size"), "{e}");
    let e = outcome("fk", &["arm", "[0.5]"], Way::Expressions);
    assert!(e.contains("robo::sym::robot"), "{e}");
}
