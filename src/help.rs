//! Help for people: the list of builtins grouped by family, each builtin's entry, and the words of the
//! language that are not builtins (keywords, units, settings, blocks) — shared by `robo help` and the REPL's
//! `:help`, wrapped to the terminal's width.

use crate::builtins;
use crate::syntax::units::UNITS;

/// The width to wrap to: the terminal's when stdout is one, else 80.
pub fn width() -> usize {
    use std::io::IsTerminal;
    if std::io::stdout().is_terminal() {
        if let Some((terminal_size::Width(w), _)) = terminal_size::terminal_size() {
            return (w as usize).clamp(40, 200);
        }
    }
    80
}

/// `text` wrapped at word boundaries to `width` columns; continuation lines start with `indent` spaces.
pub fn wrap(text: &str, width: usize, indent: usize) -> String {
    let mut out = String::new();
    let mut column = 0;
    for word in text.split_whitespace() {
        let len = word.chars().count();
        if column > 0 && column + 1 + len > width {
            out.push('\n');
            out.push_str(&" ".repeat(indent));
            column = indent;
        } else if column > 0 {
            out.push(' ');
            column += 1;
        }
        out.push_str(word);
        column += len;
    }
    out
}

/// `prefix` then `text` wrapped to `width`, continuation lines indented to the end of the prefix.
fn hanging(prefix: &str, text: &str, width: usize) -> String {
    let indent = prefix.chars().count();
    let body = wrap(text, width.saturating_sub(indent).max(20), 0);
    let mut out = String::new();
    for (i, line) in body.lines().enumerate() {
        out.push_str(&if i == 0 { prefix.to_string() } else { " ".repeat(indent) });
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// Every builtin, grouped by family, one line each (summaries wrapped), then the other help topics.
pub fn listing(width: usize) -> String {
    let all = builtins::all();
    let name_width = all.iter().map(|b| b.name.chars().count()).max().unwrap_or(8);
    let mut out = String::new();
    let mut family = "";
    for b in all {
        if b.family != family {
            family = b.family;
            out.push_str(&format!("\n{family}:\n"));
        }
        out.push_str(&hanging(&format!("  {:<name_width$}  ", b.name), b.summary, width));
    }
    out.push_str(&format!(
        "\n{}\n",
        wrap(
            &format!("also: {} (keywords and blocks), units, set — `help NAME` explains each", TOPICS.join(", ")),
            width,
            2
        )
    ));
    out
}

/// The words that are not builtins and their explanations.
const TOPICS: &[&str] = &[
    "let", "fn", "for", "while", "break", "continue", "if", "print", "check", "use", "set", "robot", "dh", "dynamics",
    "config", "units", "exercise", "task", "param", "hint", "answer", "grade", "sheet",
];

fn units_text() -> String {
    let list: Vec<String> =
        UNITS.iter().map(|(u, f, d)| format!("{u} ({d}, × {})", crate::value::format_number(*f))).collect();
    format!(
        "units: a number followed directly by its unit, converted to SI when read: 30deg, 800mm, 2s, 1.5kg. \
         Values carry no units; the checker tracks the kind (length, angle, …) and stops a length where an \
         angle belongs. The units: {}.",
        list.join(", ")
    )
}

/// The help text of `name`: a builtin's doc entry, or a keyword, unit, setting or block.
pub fn topic(name: &str, width: usize) -> Option<String> {
    if let Some(b) = builtins::lookup(name) {
        // each line wrapped, continuation lines indented under its text
        let mut out = String::new();
        for line in b.help_text().lines() {
            let lead = line.len() - line.trim_start().len();
            for part in wrap(line.trim_start(), width.saturating_sub(lead).max(20), 2).lines() {
                out.push_str(&" ".repeat(lead));
                out.push_str(part);
                out.push('\n');
            }
        }
        return Some(out);
    }
    let text = match name {
        "let" => "let NAME = VALUE binds a name (in a block: for the rest of the block). NAME = VALUE rebinds it."
            .to_string(),
        "fn" => "fn NAME(a, b) = EXPR defines a function at the top level; the body may be a block \
                 { statements; value } whose last expression is the value returned."
            .to_string(),
        "for" => "for x in ITER { … } runs the block for each integer of a range a..b, each number of a vector, \
                  each item of a list or each row of a matrix."
            .to_string(),
        "while" => "while COND { … } runs the block while COND is true; each iteration is a step of the run's \
                    budget (--max-steps, --timeout)."
            .to_string(),
        "break" | "continue" => "break leaves the innermost for or while loop; continue starts its next \
                                 iteration. Both stand only inside a loop."
            .to_string(),
        "if" => "if COND { … } else { … } runs one block; as a value (with else) each block ends with its value: \
                 let s = if x > 0 { 1 } else { -1 }."
            .to_string(),
        "print" => "print a, b, … prints values side by side; a bare expression prints `source = value`.".to_string(),
        "check" => "check COND and check a ≈ b tol T are assertions: a failed one is reported and the run goes \
                    on (exit 1). ≈ compares numbers, vectors, matrices, rotations and poses entry by entry."
            .to_string(),
        "use" => "use \"path\" runs another file once in this scope: relative to the script's folder (.robo may be \
                  left out), else a file of the standard library such as \"robots/puma560\"."
            .to_string(),
        "set" => {
            let settings: Vec<String> =
                crate::check::SETTINGS.iter().map(|(k, v)| format!("set {k} {}", v.join("|"))).collect();
            format!(
                "set KEY VALUE changes a setting of the run: {}. `set angles deg` prints angles in degrees.",
                settings.join(", ")
            )
        }
        "robot" | "dh" | "dynamics" | "config" => {
            "robot NAME \"title\" { dh standard { | theta | d | a | alpha | limits | … } \
             dynamics { | link | mass | com | inertia | … } base POSE tool POSE config NAME = [q…] } defines a \
             robot from its DH table (standard or modified); a joint variable q1, q2, … stands in the θ column \
             (revolute) or the d column (prismatic). See docs/language.md §4."
                .to_string()
        }
        "exercise" | "task" | "param" | "hint" => {
            "exercise \"title\" { param L1 = choose(0.5m..1m, step: 0.1m); robot …; task ID \"what it asks\" \
             points N tol X hidden = EXPECTED; hint \"text\" when VALUE } is a solution sheet: each student's \
             params are drawn from a hash of their id, each task's expected value is compared with the student's \
             answer by its type (poses by angle and distance, quaternions up to sign, reaches(robot, target) \
             for any IK branch, any_of(…)). See docs/language.md §8."
                .to_string()
        }
        "answer" => "answer ID = VALUE, in a student's answers file, answers task ID of the exercise; the \
                     exercise's robots and params are in scope. id \"s1234\" names the student."
            .to_string(),
        "grade" | "sheet" => "robo grade SOLUTION ANSWERS|DIR [--format text|json|junit|csv] [--report DIR] grades \
                              answers files, each in the sandbox; robo sheet SOLUTION --student ID prints a \
                              student's parameters and the task texts. See docs/language.md §8."
            .to_string(),
        "units" | "unit" => units_text(),
        u if UNITS.iter().any(|(n, _, _)| *n == u) => units_text(),
        _ => return None,
    };
    Some(wrap(&text, width, 0) + "\n")
}

/// The help for a name that has none: "did you mean".
pub fn unknown(name: &str) -> String {
    let names = builtins::all().iter().map(|b| b.name).chain(TOPICS.iter().copied());
    match crate::diag::did_you_mean(name, names) {
        Some(s) => format!("no builtin or topic `{name}`; did you mean `{s}`?"),
        None => format!("no builtin or topic `{name}`; `help` lists them"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_keeps_words_whole_and_within_the_width() {
        let text = "the quick brown fox jumps over the lazy dog again and again";
        let w = wrap(text, 20, 2);
        assert!(w.lines().all(|l| l.chars().count() <= 20), "{w}");
        assert_eq!(w.split_whitespace().collect::<Vec<_>>(), text.split_whitespace().collect::<Vec<_>>());
        assert!(w.lines().skip(1).all(|l| l.starts_with("  ")));
    }

    #[test]
    fn every_topic_has_help_and_the_listing_fits() {
        for t in TOPICS {
            assert!(topic(t, 80).is_some(), "{t}");
        }
        assert!(topic("deg", 80).unwrap().contains("mm"));
        assert!(topic("nosuch", 80).is_none());
        let l = listing(80);
        assert!(l.lines().all(|line| line.chars().count() <= 80), "a line is too wide");
        assert!(l.contains("fk") && l.contains("also:"));
    }
}
