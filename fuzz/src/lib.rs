//! What the fuzz targets share: running a text under the sandbox, and a generator of mostly valid programs.

use std::cell::RefCell;
use std::io::Write;
use std::rc::Rc;
use std::time::Duration;

use arbitrary::Unstructured;
use robo::caps::{Caps, Limits};
use robo::output::{Format, Output};
use robo::session::Session;

#[derive(Clone, Default)]
struct Buf(Rc<RefCell<Vec<u8>>>);

impl Write for Buf {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn session(out: Buf) -> Session {
    let dir = std::env::temp_dir().join("robo-fuzz-empty");
    let _ = std::fs::create_dir_all(&dir);
    let mut caps = Caps::sandbox(&dir);
    caps.limits = Limits {
        max_steps: Some(200_000),
        timeout: Some(Duration::from_millis(500)),
        max_elements: 1_000_000,
        max_total: Some(1e7),
    };
    Session::with_caps(Output::new(Format::Text, Box::new(out), Box::new(std::io::sink()), false), caps)
}

/// Parses and checks a text.
pub fn check(text: &str) {
    let mut s = session(Buf::default());
    s.check_source("fuzz.robo", text, None);
}

/// Runs a text in the sandbox with a small budget; returns what it printed on stdout.
pub fn run(text: &str) -> String {
    let out = Buf::default();
    let mut s = session(out.clone());
    s.run_source("fuzz.robo", text, None);
    let bytes = out.0.borrow();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Panics when `robo fmt` of a text that parses would change its meaning or is not idempotent.
pub fn check_fmt(text: &str) {
    match robo::fmt::format(text) {
        Ok(once) => {
            let twice = robo::fmt::format(&once).expect("the formatted text parses");
            assert_eq!(twice, once, "robo fmt is not idempotent on:\n{text}");
        }
        Err(robo::fmt::FmtError::Syntax(_)) => {}
        Err(robo::fmt::FmtError::Meaning) => panic!("robo fmt would change the meaning of:\n{text}"),
    }
}

/// Panics when a printed value is NaN or infinite.
pub fn assert_finite(program: &str, printed: &str) {
    for line in printed.lines() {
        let words = line.split(|c: char| !(c.is_alphanumeric() || c == '_'));
        if words.clone().any(|w| w == "NaN" || w == "inf") {
            panic!("a non-finite value was printed:\n{line}\n--- program:\n{program}");
        }
    }
}

const NUMBERS: &[&str] = &[
    "0", "1", "2", "3", "0.5", "1e-9", "1e-300", "1e300", "1.7e308", "3.14159", "30deg", "90deg", "-45deg",
    "1m", "250mm", "0.1s", "2kg", "pi", "10", "100", "1e6",
];
const NAMES: &[&str] = &["x", "y", "q", "T", "R", "v", "m", "f", "p"];
const ROBOTS: &[&str] = &["planar2", "planar3", "puma560", "scara", "ur5", "stanford", "panda", "arm"];
const FIELDS: &[&str] = &[
    "n", "R", "p", "t", "x", "y", "z", "w", "limits", "qn", "qz", "duration", "velocity", "pose", "modified",
    "waypoints", "length", "rows", "data", "lo", "hi", "real", "dual",
];
const OPS: &[&str] = &["+", "-", "*", "/", "^", "==", "!=", "<", ">=", "and", "or", "≈"];

struct Gen<'a> {
    u: Unstructured<'a>,
    depth: usize,
}

impl Gen<'_> {
    fn pick<'s>(&mut self, items: &[&'s str]) -> &'s str {
        items[self.u.choose_index(items.len()).unwrap_or(0)]
    }

    fn int(&mut self, lo: usize, hi: usize) -> usize {
        self.u.int_in_range(lo..=hi).unwrap_or(lo)
    }

    fn expr(&mut self) -> String {
        if self.depth > 4 || self.u.is_empty() {
            return self.pick(NUMBERS).to_string();
        }
        self.depth += 1;
        let e = match self.int(0, 13) {
            0 | 1 => self.pick(NUMBERS).to_string(),
            2 => self.pick(NAMES).to_string(),
            3 => self.pick(ROBOTS).to_string(),
            4 => format!("{} {} {}", self.expr(), self.pick(OPS), self.expr()),
            5 => format!("-{}", self.expr()),
            6 => {
                let n = self.int(0, 4);
                format!("[{}]", (0..n).map(|_| self.expr()).collect::<Vec<_>>().join(", "))
            }
            7 => {
                let (r, c) = (self.int(1, 3), self.int(1, 3));
                let rows: Vec<String> =
                    (0..r).map(|_| format!("[{}]", (0..c).map(|_| self.expr()).collect::<Vec<_>>().join(", "))).collect();
                format!("[{}]", rows.join(", "))
            }
            8..=10 => self.call(),
            11 => format!("{}[{}]", self.pick(NAMES), self.int(0, 4)),
            12 => format!("{}.{}", self.expr(), self.pick(FIELDS)),
            _ => format!("if {} {{ {} }} else {{ {} }}", self.expr(), self.expr(), self.expr()),
        };
        self.depth -= 1;
        e
    }

    /// A call of a builtin with as many arguments as one of its forms needs, some optional ones by keyword.
    fn call(&mut self) -> String {
        let all = robo::builtins::all();
        let b = all[self.u.choose_index(all.len()).unwrap_or(0)];
        let form = b.forms[self.u.choose_index(b.forms.len().max(1)).unwrap_or(0).min(b.forms.len().saturating_sub(1))];
        let mut args = Vec::new();
        for p in form {
            if p.optional {
                if self.u.ratio(1, 4).unwrap_or(false) {
                    args.push(format!("{}: {}", p.name, self.expr()));
                }
            } else if p.variadic {
                for _ in 0..self.int(1, 3) {
                    args.push(self.expr());
                }
            } else {
                args.push(self.expr());
            }
        }
        format!("{}({})", b.name, args.join(", "))
    }

    fn stmt(&mut self) -> String {
        match self.int(0, 11) {
            0..=2 => format!("let {} = {}", self.pick(NAMES), self.expr()),
            3..=5 => self.expr(),
            6 => format!("print {}, {}", self.expr(), self.expr()),
            7 => format!("check {} ≈ {} tol 1e-6", self.expr(), self.expr()),
            8 => format!("for {} in 1..{} {{ {} }}", self.pick(NAMES), self.int(0, 5), self.stmt_flat()),
            9 => format!("fn {}(a, b) = {}", self.pick(NAMES), self.expr()),
            10 => format!(
                "robot arm {{\n  dh standard {{\n    | theta | d | a | alpha |\n    | q1 | {} | {} | {} |\n    | q2 | 0 | {} | 0 |\n  }}\n}}",
                self.expr(),
                self.expr(),
                self.expr(),
                self.expr()
            ),
            _ => format!(
                "world w {{ sphere radius: {} at: trans({}, {}, 0) }}",
                self.expr(),
                self.expr(),
                self.expr()
            ),
        }
    }

    fn stmt_flat(&mut self) -> String {
        let s = self.stmt();
        if s.contains('\n') {
            self.expr()
        } else {
            s
        }
    }
}

/// A mostly valid program from the fuzzer's bytes.
pub fn generate(data: &[u8]) -> String {
    let mut g = Gen { u: Unstructured::new(data), depth: 0 };
    let mut lines = vec!["use \"robots/planar2\"".to_string()];
    if g.u.ratio(1, 3).unwrap_or(false) {
        lines.push("use \"robots/puma560\"".into());
    }
    if g.u.ratio(1, 4).unwrap_or(false) {
        lines.push("set angles deg".into());
    }
    let n = g.int(1, 12);
    for _ in 0..n {
        lines.push(g.stmt());
    }
    lines.join("\n") + "\n"
}
