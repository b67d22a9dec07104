//! The formats `robo grade` prints: text for people, JSON shaped like Gradescope's `results.json`, JUnit XML
//! for CI dashboards, and CSV for the gradebook. Every format lists every task of every student.

use serde_json::json;

use super::{Outcome, StudentResult, TaskResult};
use crate::syntax::units::Dim;
use crate::value::{format_number, Printer, Value};

/// An output format of `robo grade`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradeFormat {
    /// For people.
    Text,
    /// Gradescope `results.json`: one object per student, one per line.
    Json,
    /// JUnit XML: a test suite per student, a test case per task.
    Junit,
    /// One row per student, a column of points per task.
    Csv,
}

/// The results in `format`; `single`: one answers file was graded.
pub fn render(results: &[StudentResult], format: GradeFormat, single: bool) -> String {
    match format {
        GradeFormat::Text => text(results, single),
        GradeFormat::Json => results.iter().map(|r| json(r).to_string() + "\n").collect(),
        GradeFormat::Junit => junit(results),
        GradeFormat::Csv => csv(results),
    }
}

fn pts(x: f64) -> String {
    format_number(x)
}

/// The feedback of a task with its hints, one line.
fn feedback(t: &TaskResult) -> String {
    let mut s = t.feedback.clone();
    for h in &t.hints {
        s.push_str(&format!("; hint: {h}"));
    }
    s
}

fn text(results: &[StudentResult], single: bool) -> String {
    let mut out = String::new();
    for r in results {
        out.push_str(&format!(
            "{} — {} ({}): {}/{} points\n",
            r.title,
            r.student,
            r.file.display(),
            pts(r.score()),
            pts(r.max())
        ));
        let width = r.tasks.iter().map(|t| t.id.chars().count()).max().unwrap_or(1);
        for t in &r.tasks {
            let verdict = match t.outcome {
                Outcome::Passed => "right",
                Outcome::Failed => "WRONG",
                Outcome::Unanswered => "none",
            };
            let score = format!("{}/{}", pts(t.score), pts(t.max));
            out.push_str(&format!("  {:<width$}  {score:>5}  {verdict:<5}  {}\n", t.id, t.text));
            if t.outcome != Outcome::Passed || t.feedback != "right" {
                out.push_str(&format!("  {:<width$}  {:>5}  {}\n", "", "", t.feedback));
            }
            for h in &t.hints {
                out.push_str(&format!("  {:<width$}  {:>5}  hint: {h}\n", "", ""));
            }
        }
        if let Some(e) = &r.error {
            out.push_str(&format!("  the file stopped: {e}\n"));
        }
        out.push('\n');
    }
    if !single && !results.is_empty() {
        let scores: Vec<f64> = results.iter().map(StudentResult::score).collect();
        let max = results[0].max();
        let mean = scores.iter().sum::<f64>() / scores.len() as f64;
        let full = scores.iter().filter(|s| (**s - max).abs() < 1e-9).count();
        let broken = results.iter().filter(|r| r.error.is_some()).count();
        out.push_str(&format!(
            "{} students: mean {}/{} points, {full} with full points, {broken} whose file stopped early\n",
            results.len(),
            format_number((mean * 100.0).round() / 100.0),
            pts(max)
        ));
    } else if out.ends_with("\n\n") {
        out.pop();
    }
    out
}

fn json(r: &StudentResult) -> serde_json::Value {
    let tests: Vec<serde_json::Value> = r
        .tasks
        .iter()
        .map(|t| {
            json!({
                "name": format!("{}: {}", t.id, t.text),
                "score": t.score,
                "max_score": t.max,
                "status": if t.outcome == Outcome::Passed { "passed" } else { "failed" },
                "output": feedback(t),
                "visibility": if t.hidden { "after_published" } else { "visible" },
            })
        })
        .collect();
    json!({
        "student": r.student,
        "score": r.score(),
        "max_score": r.max(),
        "output": r.error.as_ref().map(|e| format!("the file stopped: {e}")).unwrap_or_default(),
        "tests": tests,
    })
}

/// Text escaped for XML attributes and content.
fn xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // characters XML 1.0 cannot hold
            c if (c as u32) < 0x20 && !matches!(c, '\n' | '\t' | '\r') => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

fn junit(results: &[StudentResult]) -> String {
    let tests: usize = results.iter().map(|r| r.tasks.len()).sum();
    let failures: usize = results.iter().flat_map(|r| &r.tasks).filter(|t| t.outcome != Outcome::Passed).count();
    let title = results.first().map(|r| r.title.as_str()).unwrap_or("robo grade");
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str(&format!(
        "<testsuites name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\">\n",
        xml(title)
    ));
    for r in results {
        let failed = r.tasks.iter().filter(|t| t.outcome != Outcome::Passed).count();
        out.push_str(&format!(
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failed}\" errors=\"0\" skipped=\"0\">\n",
            xml(&r.student),
            r.tasks.len()
        ));
        out.push_str("    <properties>\n");
        out.push_str(&format!("      <property name=\"score\" value=\"{}\"/>\n", pts(r.score())));
        out.push_str(&format!("      <property name=\"max_score\" value=\"{}\"/>\n", pts(r.max())));
        out.push_str(&format!("      <property name=\"file\" value=\"{}\"/>\n", xml(&r.file.display().to_string())));
        out.push_str("    </properties>\n");
        for t in &r.tasks {
            let name = xml(&format!("{}: {}", t.id, t.text));
            let class = xml(&format!("{}.{}", r.title, r.student));
            if t.outcome == Outcome::Passed {
                out.push_str(&format!("    <testcase name=\"{name}\" classname=\"{class}\"/>\n"));
            } else {
                let kind = if t.outcome == Outcome::Unanswered { "unanswered" } else { "wrong" };
                out.push_str(&format!(
                    "    <testcase name=\"{name}\" classname=\"{class}\">\n      <failure message=\"{}\" type=\"{kind}\">{}/{} points</failure>\n    </testcase>\n",
                    xml(&feedback(t)),
                    pts(t.score),
                    pts(t.max)
                ));
            }
        }
        if let Some(e) = &r.error {
            out.push_str(&format!("    <system-err>{}</system-err>\n", xml(e)));
        }
        out.push_str("  </testsuite>\n");
    }
    out.push_str("</testsuites>\n");
    out
}

/// A CSV field, quoted when it must be.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn csv(results: &[StudentResult]) -> String {
    let mut out = String::from("student");
    if let Some(first) = results.first() {
        for t in &first.tasks {
            out.push(',');
            out.push_str(&field(&t.id));
        }
    }
    out.push_str(",total,max_score\n");
    for r in results {
        out.push_str(&field(&r.student));
        for t in &r.tasks {
            out.push(',');
            out.push_str(&pts(t.score));
        }
        out.push_str(&format!(",{},{}\n", pts(r.score()), pts(r.max())));
    }
    out
}

/// A parameter's value as `robo sheet` shows it: `0.7 m`, `30°`, `2 kg`.
pub fn param_value(v: &Value, dim: Option<Dim>, printer: &Printer) -> String {
    match (v, dim) {
        (Value::Angle(x), _) => format!("{}°", format_number(x.to_degrees())),
        (Value::Num(x), Some(Dim::Length)) => format!("{} m", format_number(*x)),
        (Value::Num(x), Some(Dim::Mass)) => format!("{} kg", format_number(*x)),
        (Value::Num(x), Some(Dim::Time)) => format!("{} s", format_number(*x)),
        (other, _) => printer.format(other, 0).replace('\n', "; "),
    }
}
