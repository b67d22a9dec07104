//! `robo grade` and `robo sheet` as an instructor uses them: the examples graded with the points and
//! feedback they should get, every output format read back, personal parameters, the sandbox against a
//! hostile batch, and the exit codes.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn robo(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_robo")).args(args).current_dir(dir).output().expect("robo runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The JSON lines of `--format json`, by student.
fn by_student(text: &str) -> BTreeMap<String, serde_json::Value> {
    text.lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}"));
            (v["student"].as_str().expect("a student id").to_string(), v)
        })
        .collect()
}

/// The test of task `id` in a student's JSON object.
fn task<'a>(student: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    student["tests"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["name"].as_str().unwrap().starts_with(&format!("{id}: ")))
        .unwrap_or_else(|| panic!("no task {id} in {student}"))
}

fn examples() -> (PathBuf, PathBuf) {
    let dir = common::root().join("examples/grading");
    (dir.join("solution.robo"), dir.join("answers"))
}

#[test]
fn the_examples_get_the_points_and_feedback_they_deserve() {
    let (solution, answers) = examples();
    let out =
        robo(&["grade", solution.to_str().unwrap(), answers.to_str().unwrap(), "--format", "json"], common::root());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let all = by_student(&stdout(&out));
    let score = |s: &str| all[s]["score"].as_f64().unwrap();
    for s in all.values() {
        assert_eq!(s["max_score"].as_f64(), Some(10.0));
        assert_eq!(s["tests"].as_array().unwrap().len(), 7, "every task listed for every student");
    }
    assert_eq!(score("right"), 10.0);
    // the other IK branch is right, the negated quaternion is right (and says why)
    assert_eq!(task(&all["other_branch"], "ik")["score"].as_f64(), Some(2.0));
    assert_eq!(score("other_branch"), 4.0);
    assert_eq!(score("negated_quat"), 2.0);
    assert!(task(&all["negated_quat"], "quat")["output"].as_str().unwrap().contains("same rotation"));
    // degrees where radians were meant: the hint, and the mistake named without a hint
    let d = &all["degrees"];
    assert_eq!(score("degrees"), 0.0);
    assert!(task(d, "fk")["output"].as_str().unwrap().contains("hint: the joint angles went in as radians"));
    assert!(task(d, "ik")["output"].as_str().unwrap().contains("degrees where radians were meant"));
    assert!(task(d, "ptp")["output"].as_str().unwrap().contains("hint: the goal went in as 90 rad"));
    // transposed matrices are named as such, the quaternion as a 4-vector (w, x, y, z) is right
    let t = &all["transposed"];
    assert!(task(t, "pose")["output"].as_str().unwrap().contains("transposed"));
    assert!(task(t, "jac")["output"].as_str().unwrap().contains("transposed"));
    assert_eq!(task(t, "quat")["score"].as_f64(), Some(1.0));
    // partly wrong: which entries differ and by how much; a pose given as a rotation; a path through the
    // obstacle
    let p = &all["partly_wrong"];
    assert_eq!(score("partly_wrong"), 3.0);
    assert!(task(p, "pose")["output"].as_str().unwrap().contains("a rotation where a pose was expected"));
    assert!(task(p, "jac")["output"].as_str().unwrap().contains("entry (1, 1) is"));
    assert!(task(p, "path")["output"].as_str().unwrap().contains("collides"));
    assert!(task(p, "ik")["output"].as_str().unwrap().contains("from the target"));
}

#[test]
fn every_format_lists_every_task_and_reads_back() {
    let (solution, answers) = examples();
    let (s, a) = (solution.to_str().unwrap(), answers.to_str().unwrap());
    let json = by_student(&stdout(&robo(&["grade", s, a, "--format", "json"], common::root())));
    // CSV: one row per student, points per task, the totals equal JSON's
    let csv = stdout(&robo(&["grade", s, a, "--format", "csv"], common::root()));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, ["student", "pose", "quat", "fk", "jac", "ik", "ptp", "path", "total", "max_score"]);
    let mut rows = 0;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), header.len(), "{line}");
        let total: f64 = cells[1..8].iter().map(|c| c.parse::<f64>().unwrap()).sum();
        assert_eq!(cells[8].parse::<f64>().unwrap(), total);
        assert_eq!(json[cells[0]]["score"].as_f64().unwrap(), total, "{line}");
        for (k, id) in header[1..8].iter().enumerate() {
            assert_eq!(task(&json[cells[0]], id)["score"].as_f64().unwrap(), cells[k + 1].parse::<f64>().unwrap());
        }
        rows += 1;
    }
    assert_eq!(rows, json.len());
    // JUnit: testsuites > testsuite per student > testcase per task, failures counted
    let xml = stdout(&robo(&["grade", s, a, "--format", "junit"], common::root()));
    let doc = roxmltree::Document::parse(&xml).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    let suites: Vec<_> = root.children().filter(|n| n.has_tag_name("testsuite")).collect();
    assert_eq!(suites.len(), json.len());
    let mut failures_total = 0;
    for suite in &suites {
        let student = suite.attribute("name").unwrap();
        let cases: Vec<_> = suite.children().filter(|n| n.has_tag_name("testcase")).collect();
        assert_eq!(cases.len(), 7);
        assert_eq!(suite.attribute("tests"), Some("7"));
        let failed = cases.iter().filter(|c| c.children().any(|n| n.has_tag_name("failure"))).count();
        assert_eq!(suite.attribute("failures").unwrap().parse::<usize>().unwrap(), failed);
        failures_total += failed;
        for c in &cases {
            assert!(c.attribute("name").is_some() && c.attribute("classname").is_some());
            let id = c.attribute("name").unwrap().split(':').next().unwrap();
            let passed = task(&json[student], id)["status"] == "passed";
            assert_eq!(passed, !c.children().any(|n| n.has_tag_name("failure")), "{student} {id}");
        }
    }
    assert_eq!(root.attribute("failures").unwrap().parse::<usize>().unwrap(), failures_total);
    // text: a line per task with its points
    let text = stdout(&robo(&["grade", s, a], common::root()));
    assert!(text.contains("right (") && text.contains(": 10/10 points"), "{text}");
    assert!(text.contains("6 students: mean"), "{text}");
}

#[test]
fn one_answers_file_gives_exactly_one_json_object() {
    let (solution, answers) = examples();
    let file = answers.join("right.robo");
    let out = robo(&["grade", solution.to_str().unwrap(), file.to_str().unwrap(), "--format", "json"], common::root());
    let text = stdout(&out);
    assert_eq!(text.lines().count(), 1, "{text}");
    let v: serde_json::Value = serde_json::from_str(text.trim()).unwrap();
    assert_eq!(v["score"].as_f64(), Some(10.0));
    assert_eq!(v["student"], "right");
    for t in v["tests"].as_array().unwrap() {
        assert!(["visible", "after_published"].contains(&t["visibility"].as_str().unwrap()));
        assert!(t["max_score"].as_f64().unwrap() > 0.0);
    }
}

const SHEET: &str = r#"
exercise "Sheet 4" {
  param L1 = choose(0.5m..1.0m, step: 0.1m)
  robot arm {
    dh standard {
      | theta | d | a    | alpha |
      | q1    | 0 | L1   | 0     |
      | q2    | 0 | 0.5m | 0     |
    }
  }
  let secret = fk(arm, [30deg, 45deg])
  task a "⁰T₂ at q = (30°, 45°)" points 2 hidden = secret
    hint "check the DH convention" when fk(arm.modified, [30deg, 45deg])
    hint "angles in degrees where radians were meant" when fk(arm, [30, 45])
  task b "L1 + 1 m" = L1 + 1m
}
"#;

fn sheet_dir(name: &str) -> common::Scratch {
    let dir = common::empty_dir(name);
    std::fs::write(dir.join("solution.robo"), SHEET).unwrap();
    dir
}

fn sheet_l1(dir: &Path, id: &str) -> String {
    let out = robo(&["sheet", "solution.robo", "--student", id], dir);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    text.lines().find(|l| l.starts_with("L1 = ")).unwrap_or_else(|| panic!("no L1 line:\n{text}")).to_string()
}

#[test]
fn personal_parameters_are_fixed_per_id_and_spread_over_the_range() {
    let dir = sheet_dir("sheet-params");
    let text = stdout(&robo(&["sheet", "solution.robo", "--student", "s1001"], &dir));
    // the parameters and the task texts, never the expected values
    assert!(text.starts_with("Sheet 4 — student s1001\n"), "{text}");
    assert!(text.contains("a (2 points): ⁰T₂ at q = (30°, 45°)") && text.contains("b (1 point): L1 + 1 m"), "{text}");
    assert!(!text.contains("0.258819") && !text.contains("pose"), "{text}");
    // the same id always draws the same value; 40 ids draw every one of the six
    assert_eq!(sheet_l1(&dir, "s1001"), sheet_l1(&dir, "s1001"));
    let mut seen = std::collections::BTreeSet::new();
    for i in 0..40 {
        let line = sheet_l1(&dir, &format!("s{i}"));
        let value: f64 = line.trim_start_matches("L1 = ").trim_end_matches(" m").parse().unwrap();
        assert!((0.5..=1.0).contains(&value) && ((value * 10.0).round() - value * 10.0).abs() < 1e-9, "{line}");
        seen.insert(line);
    }
    assert_eq!(seen.len(), 6, "{seen:?}");
}

#[test]
fn a_student_is_graded_against_their_own_parameters() {
    let dir = sheet_dir("sheet-own");
    let l1: f64 = sheet_l1(&dir, "anna").trim_start_matches("L1 = ").trim_end_matches(" m").parse().unwrap();
    // anna writes her number down; graded as anna it is right, as someone with another L1 it is not
    std::fs::write(dir.join("anna.robo"), format!("answer b = {}m\n", l1 + 1.0)).unwrap();
    let other = (0..100).map(|i| format!("x{i}")).find(|id| sheet_l1(&dir, id) != format!("L1 = {l1} m")).unwrap();
    let json = |args: &[&str]| -> serde_json::Value { serde_json::from_str(stdout(&robo(args, &dir)).trim()).unwrap() };
    let as_anna = json(&["grade", "solution.robo", "anna.robo", "--format", "json"]);
    assert_eq!(as_anna["student"], "anna");
    assert_eq!(task(&as_anna, "b")["score"].as_f64(), Some(1.0), "{as_anna}");
    let as_other = json(&["grade", "solution.robo", "anna.robo", "--format", "json", "--student", &other]);
    assert_eq!(as_other["student"], other.as_str());
    assert_eq!(task(&as_other, "b")["score"].as_f64(), Some(0.0));
    // an `id` line names the student too
    std::fs::write(dir.join("sub.robo"), format!("id \"anna\"\nanswer b = {}m\n", l1 + 1.0)).unwrap();
    let by_line = json(&["grade", "solution.robo", "sub.robo", "--format", "json"]);
    assert_eq!(by_line["student"], "anna");
    assert_eq!(task(&by_line, "b")["score"].as_f64(), Some(1.0));
}

#[test]
fn hints_show_for_hidden_tasks_but_values_do_not() {
    let dir = sheet_dir("sheet-hints");
    std::fs::write(dir.join("modified.robo"), "answer a = fk(arm.modified, [30deg, 45deg])\n").unwrap();
    std::fs::write(dir.join("degrees.robo"), "answer a = fk(arm, [30, 45])\n").unwrap();
    std::fs::write(dir.join("off.robo"), "answer a = fk(arm, [31deg, 45deg])\n").unwrap();
    let all = by_student(&stdout(&robo(&["grade", "solution.robo", ".", "--format", "json"], &dir)));
    let out = |s: &str| task(&all[s], "a")["output"].as_str().unwrap().to_string();
    assert!(out("modified").contains("hint: check the DH convention"), "{}", out("modified"));
    assert!(out("degrees").contains("hint: angles in degrees"), "{}", out("degrees"));
    // a hidden task says it is wrong, not by how much
    assert_eq!(out("off"), "does not match the expected value");
    assert_eq!(task(&all["off"], "a")["visibility"], "after_published");
}

#[test]
fn the_solutions_let_values_and_file_stay_out_of_reach() {
    let dir = sheet_dir("sheet-private");
    std::fs::write(dir.join("peek.robo"), "answer a = secret\n").unwrap();
    std::fs::write(dir.join("copy.robo"), "use \"solution\"\nanswer b = L1 + 1m\n").unwrap();
    std::fs::write(dir.join("fine.robo"), "answer a = fk(arm, [30deg, 45deg])\nanswer b = L1 + 1m\n").unwrap();
    std::fs::write(dir.join("typo.robo"), "answer bb = 1\n").unwrap();
    std::fs::write(dir.join("own.robo"), "exercise \"Mine\" {\n  task a \"x\" = 1\n}\n").unwrap();
    let all = by_student(&stdout(&robo(&["grade", "solution.robo", ".", "--format", "json"], &dir)));
    assert_eq!(all.len(), 5, "the solution itself is not a student");
    assert!(all["peek"]["output"].as_str().unwrap().contains("unknown name `secret`"), "{}", all["peek"]);
    assert!(all["copy"]["output"].as_str().unwrap().contains("sandbox refuses to read"), "{}", all["copy"]);
    assert_eq!(all["fine"]["score"].as_f64(), Some(3.0));
    let typo = all["typo"]["output"].as_str().unwrap();
    assert!(typo.contains("no task `bb`") && typo.contains("did you mean `b`?"), "{typo}");
    assert!(typo.contains("robo::answer::unknown"), "{typo}");
    let own = all["own"]["output"].as_str().unwrap();
    assert!(own.contains("robo::answer::exercise"), "an answers file defines no exercise: {own}");
}

fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(files_under(&p));
        } else {
            out.push(p);
        }
    }
    out.sort();
    out
}

#[test]
fn a_hostile_batch_is_graded_without_harm() {
    let dir = sheet_dir("hostile");
    let class = dir.join("class");
    std::fs::create_dir_all(&class).unwrap();
    let outside = dir.join("outside.svg");
    let cases = [
        ("loop", "answer b = L1 + 1m\nlet x = 0\nwhile true { x = x + 1 }\n".to_string()),
        ("huge", "answer b = L1 + 1m\nlet m = zeros(100000, 100000)\n".to_string()),
        // every level of the recursion holds 72 MB: only the cap on all numbers made stops it
        (
            "hoard",
            "answer b = L1 + 1m\nfn f(n) = { let m = zeros(3000, 3000); let r = if n > 0 { f(n - 1) + m[1, 1] } else { 0 }; r }\nanswer a = f(1000)\n"
                .to_string(),
        ),
        ("deep", "fn f(n) = f(n + 1)\nanswer a = f(1)\n".to_string()),
        ("deeper", "fn f(n) = if n > 0 { 1 + f(n - 1) } else { 0 }\nanswer a = f(1000000)\n".to_string()),
        ("write", format!("answer b = L1 + 1m\nplot(arm, [0, 0], \"{}\")\n", outside.display())),
        ("passwd", "use \"../../etc/passwd\"\nanswer b = 1\n".to_string()),
        ("parse", "answer b = L1 + 1m\nanswer a = [[1, 2\n".to_string()),
        ("csv", "write_csv(sample(ptp(from: 0, to: 1, vmax: 1, amax: 1), n: 3), \"t.csv\")\n".to_string()),
    ];
    for (name, text) in &cases {
        std::fs::write(class.join(format!("{name}.robo")), text).unwrap();
    }
    let before = files_under(&dir);
    let started = std::time::Instant::now();
    let out = robo(&["grade", "solution.robo", "class", "--format", "json", "--timeout", "2s"], &dir);
    assert_eq!(out.status.code(), Some(0), "grading ran: {}", stderr(&out));
    assert!(started.elapsed().as_secs() < 60);
    let all = by_student(&stdout(&out));
    assert_eq!(all.len(), cases.len(), "a report for each");
    let stopped = |s: &str| all[s]["output"].as_str().unwrap().to_string();
    assert!(stopped("loop").contains("robo::limit::time"), "{}", stopped("loop"));
    assert!(stopped("huge").contains("robo::limit::size"), "{}", stopped("huge"));
    assert!(stopped("hoard").contains("numbers in all"), "{}", stopped("hoard"));
    assert!(
        stopped("deep").contains("nest too deep") || stopped("deep").contains("robo::call::depth"),
        "{}",
        stopped("deep")
    );
    assert!(!stopped("deeper").is_empty(), "a million nested calls stop with a diagnostic");
    assert!(stopped("write").contains("robo::sandbox::write"), "{}", stopped("write"));
    assert!(stopped("passwd").contains("robo::sandbox::read"), "{}", stopped("passwd"));
    assert!(stopped("parse").contains("robo::syntax"), "{}", stopped("parse"));
    assert!(stopped("csv").contains("robo::sandbox::write"), "{}", stopped("csv"));
    // what was answered before the failure keeps its points
    for s in ["loop", "huge", "hoard", "write", "parse"] {
        assert_eq!(task(&all[s], "b")["score"].as_f64(), Some(1.0), "{s}: {}", all[s]);
        assert!(task(&all[s], "a")["output"].as_str().unwrap().starts_with("not answered"), "{s}");
    }
    assert_eq!(files_under(&dir), before, "grading wrote nothing");
    assert!(!outside.exists());
}

#[test]
fn exit_codes_and_report() {
    let (solution, answers) = examples();
    let (s, a) = (solution.to_str().unwrap(), answers.to_str().unwrap());
    let report = common::empty_dir("grade-report");
    let r = report.to_str().unwrap();
    let out = robo(&["grade", s, a, "--report", r], common::root());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    for f in ["points.svg", "tasks.svg", "summary.md"] {
        assert!(report.join(f).is_file(), "{f}");
    }
    let summary = std::fs::read_to_string(report.join("summary.md")).unwrap();
    assert!(summary.contains("6 students") && summary.contains("| fk |"), "{summary}");
    assert!(summary.contains("hint \"the joint angles went in as radians"), "{summary}");
    let svg = std::fs::read_to_string(report.join("tasks.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<rect").count() >= 8);
    // --min-score: 1 when a student is below it, 0 when none is
    assert_eq!(robo(&["grade", s, a, "--min-score", "50%"], common::root()).status.code(), Some(1));
    let right = answers.join("right.robo");
    assert_eq!(
        robo(&["grade", s, right.to_str().unwrap(), "--min-score", "10"], common::root()).status.code(),
        Some(0)
    );
    // a broken solution: 2, with its diagnostic
    let dir = common::empty_dir("grade-broken");
    std::fs::write(dir.join("solution.robo"), "exercise \"S\" {\n  task a \"x\" = nosuch\n}\n").unwrap();
    std::fs::write(dir.join("a.robo"), "answer a = 1\n").unwrap();
    let out = robo(&["grade", "solution.robo", "a.robo"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("unknown name `nosuch`") && stderr(&out).contains("robo::grade::solution"));
    std::fs::write(dir.join("solution.robo"), "let x = 1\n").unwrap();
    let out = robo(&["grade", "solution.robo", "a.robo"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("defines no tasks") && stderr(&out).contains("robo::grade::no_tasks"),
        "{}",
        stderr(&out)
    );
    // and no sheet either
    let out = robo(&["sheet", "solution.robo", "--student", "a"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("robo::grade::no_tasks"));
    std::fs::write(dir.join("solution.robo"), "exercise \"S\" {\n  task a \"x\" = 1\n}\n").unwrap();
    let out = robo(&["grade", "solution.robo", "missing"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("no such file or folder"));
}

/// The examples of LANGUAGE.md §8 and docs/language.md §8, as written, with the output the docs show.
#[test]
fn the_documented_examples_grade_as_shown() {
    let dir = common::empty_dir("grade-docs");
    std::fs::write(
        dir.join("solution.robo"),
        r#"# solution.robo, written by the instructor
exercise "Sheet 3" {
  use "robots/planar2"
  task a "⁰T₂ at q = (30°, 45°)"   points 2           = fk(planar2, [30deg, 45deg])
  task b "Jacobian at the same q"  points 3 tol 1e-3  = jacobian(planar2, [30deg, 45deg])
  task c "q for p = (1.2, 0.5)"    points 3           = reaches(planar2, [1.2, 0.5, 0])
}
"#,
    )
    .unwrap();
    let answers = r#"# answers.robo, written by a student
answer a = [[0.2588, -0.9659, 0, 1.0731], [0.9659, 0.2588, 0, 1.2727], [0, 0, 1, 0], [0, 0, 0, 1]]
answer b = [[-1.2727, -0.7727], [1.0731, 0.2071], [0, 0], [0, 0], [0, 0], [1, 1]]
answer c = [60.58deg, -88.21deg]     # the elbow-up branch; [-15.34deg, 88.21deg] passes too
"#;
    std::fs::write(dir.join("answers.robo"), answers).unwrap();
    let out = robo(&["grade", "solution.robo", "answers.robo"], &dir);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        stdout(&out),
        "Sheet 3 — answers (answers.robo): 8/8 points\n  a    2/2  right  ⁰T₂ at q = (30°, 45°)\n  b    3/3  right  Jacobian at the same q\n  c    3/3  right  q for p = (1.2, 0.5)\n"
    );
    // the other branch, as the comment says
    std::fs::write(dir.join("answers.robo"), answers.replace("[60.58deg, -88.21deg]", "[-15.34deg, 88.21deg]"))
        .unwrap();
    assert!(stdout(&robo(&["grade", "solution.robo", "answers.robo"], &dir)).contains("8/8 points"));
    // Sheet 4: the sheet of s1001 as the docs show it (this pins the documented hash)
    std::fs::write(
        dir.join("sheet4.robo"),
        SHEET.replace("  let secret = fk(arm, [30deg, 45deg])\n", "").replace("= secret", "= fk(arm, [30deg, 45deg])"),
    )
    .unwrap();
    let out = robo(&["sheet", "sheet4.robo", "--student", "s1001"], &dir);
    assert_eq!(
        stdout(&out),
        "Sheet 4 — student s1001\n\nL1 = 0.6 m\n\na (2 points): ⁰T₂ at q = (30°, 45°)\nb (1 point): L1 + 1 m\n"
    );
}

/// Every comparison rule once right and once wrong, through the whole command.
#[test]
fn every_rule_both_ways() {
    let dir = common::empty_dir("grade-rules");
    std::fs::write(
        dir.join("solution.robo"),
        r#"exercise "Rules" {
  use "robots/planar2"
  task num "a number" = 2.5
  task ang "an angle" = 30deg
  task vec "a vector" = [1, 2, 3]
  task mat "a matrix" = [[1, 2], [3, 4]]
  task rot "a rotation" = rotz(30deg)
  task pose "a pose" tol 1mm = trans(1, 0, 0) * rotz(90deg)
  task q "a quaternion" = quat(rotz(90deg))
  task dq "a dual quaternion" = dualquat(trans(1, 0, 0) * rotz(90deg))
  task yes "a bool" = true
  task word "a string" = "RR"
  task list "a list" = [1, rotz(10deg)]
  task move "a move" = ptp(from: [0, 0], to: [1, 2], vmax: 1, amax: 2)
  task ik "an IK solution" = reaches(planar2, [1.2, 0.5, 0])
  task either "either" = any_of(1, 2)
  task deg "a tolerance in degrees" tol 1deg = 30deg
}
"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("right.robo"),
        r#"answer num = 2.5004
answer ang = 30deg + 360deg
answer vec = [1, 2, 3.0004]
answer mat = [[1, 2], [3, 4]]
answer rot = [[0.8660, -0.5, 0], [0.5, 0.8660, 0], [0, 0, 1]]
answer pose = trans(1.0005, 0, 0) * rotz(90deg)
answer q = -quat(rotz(90deg))
answer dq = -dualquat(trans(1, 0, 0) * rotz(90deg))
answer yes = true
answer word = "RR"
answer list = [1, rotz(10deg)]
answer move = ptp(from: [0, 0], to: [1, 2], vmax: 1, amax: 2)
answer ik = ik_all(planar2, [1.2, 0.5, 0])[2]
answer either = 2
answer deg = 30.8deg
"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("wrong.robo"),
        r#"answer num = 2.6
answer ang = 31deg
answer vec = [1, 2]
answer mat = [[1, 2], [3, 5]]
answer rot = rotz(31deg)
answer pose = trans(1.002, 0, 0) * rotz(90deg)
answer q = quat(rotz(91deg))
answer dq = dualquat(trans(1.1, 0, 0) * rotz(90deg))
answer yes = false
answer word = "rr"
answer list = [1, rotz(11deg)]
answer move = ptp(from: [0, 0], to: [1, 2], vmax: 1, amax: 1)
answer ik = [0, 0]
answer either = 3
answer deg = 31.2deg
"#,
    )
    .unwrap();
    let all = by_student(&stdout(&robo(&["grade", "solution.robo", ".", "--format", "json"], &dir)));
    let ids =
        ["num", "ang", "vec", "mat", "rot", "pose", "q", "dq", "yes", "word", "list", "move", "ik", "either", "deg"];
    for id in ids {
        let r = task(&all["right"], id);
        assert_eq!(r["status"], "passed", "right {id}: {r}");
        let w = task(&all["wrong"], id);
        assert_eq!(w["status"], "failed", "wrong {id}: {w}");
        assert!(!w["output"].as_str().unwrap().is_empty(), "wrong {id} says why");
    }
    let out = |id: &str| task(&all["wrong"], id)["output"].as_str().unwrap().to_string();
    assert_eq!(out("vec"), "expected 3 entries, got 2");
    assert_eq!(out("mat"), "entry (2, 2) is 5, expected 4 (off by 1)");
    assert_eq!(out("pose"), "the position is off by 0.002 m");
    assert!(out("word").contains("case"), "{}", out("word"));
    assert!(out("list").starts_with("item 2: the orientation is off by 1°"), "{}", out("list"));
    // 2 rad at 1 rad/s: 0.5 s to accelerate, 1.5 s cruising (2.5 s); with 1 rad/s² 1 s each way, 1 s cruising
    assert_eq!(out("move"), "it lasts 3 s, expected 2.5 s");
    assert_eq!(out("either"), "matches none of the 2 accepted answers");
}

#[test]
fn a_path_on_a_map_passes_when_it_is_free_from_start_to_goal() {
    let dir = common::empty_dir("grade-map");
    std::fs::write(
        dir.join("solution.robo"),
        r#"map floor {
  size [10, 10]
  polygon [[2, 2], [4, 2], [4, 6], [2, 6]]
  circle center: [7, 7] radius: 1
}
exercise "Maps" {
  task route "any free route" = astar(floor, from: [0.5, 0.5], to: [9, 9], resolution: 0.1)
  task wide "a route for a disc of 0.5" = visibility_graph(floor, from: [0.5, 0.5], to: [9, 9], inflate: 0.5)
}
"#,
    )
    .unwrap();
    // another route than the solution's, as points and as a method's path (it keeps 0.5 along the border)
    std::fs::write(
        dir.join("right.robo"),
        "answer route = astar(floor, from: [0.5, 0.5], to: [9, 9], connect: 4)\nanswer wide = [[0.5, 0.5], [9, 0.5], [9, 9]]\n",
    )
    .unwrap();
    // straight through both obstacles; a route too close to the square for the disc; the wrong goal
    std::fs::write(
        dir.join("wrong.robo"),
        "answer route = [[0.5, 0.5], [9, 9]]\nanswer wide = [[0.5, 0.5], [4.2, 1.8], [9, 9]]\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("late.robo"),
        "answer route = [[0.5, 0.5], [9, 0.5], [9, 8]]\nanswer wide = [[0.5, 0.5]]\n",
    )
    .unwrap();
    let all = by_student(&stdout(&robo(&["grade", "solution.robo", ".", "--format", "json"], &dir)));
    for id in ["route", "wide"] {
        assert_eq!(task(&all["right"], id)["status"], "passed", "{}", task(&all["right"], id));
        assert_eq!(task(&all["wrong"], id)["status"], "failed", "{}", task(&all["wrong"], id));
    }
    let out = |who: &str, id: &str| task(&all[who], id)["output"].as_str().unwrap().to_string();
    assert_eq!(out("wrong", "route"), "the path runs into an obstacle between waypoints 1 and 2");
    assert_eq!(out("late", "route"), "the path does not end at (9, 9)");
    assert!(out("late", "wide").contains("at least two waypoints"), "{}", out("late", "wide"));
}

#[test]
fn symbolic_answers_and_transfer_functions_are_graded_by_their_values() {
    let dir = common::empty_dir("sheet-symbolic");
    std::fs::write(
        dir.join("solution.robo"),
        r#"
exercise "Derivations" {
  let l1 = sym("l1")
  let l2 = sym("l2")
  robot arm {
    dh standard {
      | theta | d | a  | alpha |
      | q1    | 0 | l1 | 0     |
      | q2    | 0 | l2 | 0     |
    }
  }
  task T "⁰T₂ symbolically" = fk(arm)
  task x "the tool's x" = fk(arm)[1, 4]
  task loop "the closed loop of a PI controller around 1/(s + 1)" = feedback(pid_tf(kp: 10, ki: 2) * pt1(1, 1s))
}
"#,
    )
    .unwrap();
    // by another route: the angle-sum products written out, the loop by hand
    std::fs::write(
        dir.join("right.robo"),
        r#"let l1 = sym("l1")
let l2 = sym("l2")
let q1 = sym("q1")
let q2 = sym("q2")
let c12 = cos(q1) * cos(q2) - sin(q1) * sin(q2)
let s12 = sin(q1) * cos(q2) + cos(q1) * sin(q2)
answer T = [[c12, -s12, 0, l1 * cos(q1) + l2 * c12], [s12, c12, 0, l1 * sin(q1) + l2 * s12], [0, 0, 1, 0], [0, 0, 0, 1]]
answer x = l1 * cos(q1) + l2 * cos(q1 + q2)
let s = tf("s")
answer loop = (10 * s + 2) / (s^2 + 11 * s + 2)
"#,
    )
    .unwrap();
    // c₂ for c₁₂: the classic slip; the loop without its integrator
    std::fs::write(
        dir.join("wrong.robo"),
        r#"let l1 = sym("l1")
let l2 = sym("l2")
let q1 = sym("q1")
let q2 = sym("q2")
answer x = l1 * cos(q1) + l2 * cos(q2)
answer loop = feedback(10 * pt1(1, 1s))
"#,
    )
    .unwrap();
    let all = by_student(&stdout(&robo(&["grade", "solution.robo", ".", "--format", "json"], &dir)));
    for id in ["T", "x", "loop"] {
        assert_eq!(task(&all["right"], id)["status"], "passed", "{}", task(&all["right"], id));
    }
    for id in ["x", "loop"] {
        assert_eq!(task(&all["wrong"], id)["status"], "failed", "{}", task(&all["wrong"], id));
    }
    let out = |id: &str| task(&all["wrong"], id)["output"].as_str().unwrap().to_string();
    assert!(out("x").starts_with("differs at l1 = ") && out("x").contains("q2 = "), "{}", out("x"));
    assert!(out("loop").starts_with("differs at s = 0.3 + 0.7i"), "{}", out("loop"));
}
