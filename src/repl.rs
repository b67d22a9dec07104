//! The REPL: rustyline with history, completion of builtins, names and keywords, multi-line input while a
//! bracket is open, and the commands `:help`, `:load`, `:type`, `:quit`.

use std::borrow::Cow;
use std::cell::RefCell;
use std::path::PathBuf;
use std::rc::Rc;

use rustyline::completion::{Completer, Pair};
use rustyline::error::ReadlineError;
use rustyline::highlight::Highlighter;
use rustyline::hint::Hinter;
use rustyline::history::DefaultHistory;
use rustyline::validate::Validator;
use rustyline::{Context, Editor, Helper};

use crate::output::{Format, Output};
use crate::session::Session;

const COMMANDS: &[&str] = &[":help", ":load", ":type", ":quit"];

struct RoboHelper {
    /// Bound names, updated after each input.
    names: Rc<RefCell<Vec<String>>>,
    /// The fields of each bound value that has them (`puma560.` completes `qn`, `limits`, …).
    fields: Rc<RefCell<Fields>>,
}

/// Each bound name with the fields of its value.
type Fields = Vec<(String, Vec<String>)>;

impl RoboHelper {
    /// The candidates for the text before the cursor: where the word starts and its completions.
    fn candidates(&self, before: &str) -> (usize, Vec<String>) {
        // `use "robots/pu` → stdlib files
        if let Some(q) = before.rfind('"') {
            let head = before[..q].trim_end();
            if head.ends_with("use") && before[q + 1..].chars().all(|c| c != '"') {
                let word = &before[q + 1..];
                let found = crate::stdlib::names().filter(|n| n.starts_with(word)).map(str::to_string).collect();
                return (q + 1, found);
            }
        }
        let start = before.rfind(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).map(|i| i + 1).unwrap_or(0);
        let word = &before[start..];
        // `name.fi` → the fields of the value bound to name
        if start > 0 && before[..start].ends_with('.') {
            let owner_end = start - 1;
            let owner_start =
                before[..owner_end].rfind(|c: char| !(c.is_alphanumeric() || c == '_')).map(|i| i + 1).unwrap_or(0);
            let owner = &before[owner_start..owner_end];
            let fields = self.fields.borrow();
            let found = fields
                .iter()
                .find(|(n, _)| n == owner)
                .map(|(_, f)| f.iter().filter(|x| x.starts_with(word)).cloned().collect())
                .unwrap_or_default();
            return (start, found);
        }
        // `set an` → settings, `set angles d` → their values
        let words: Vec<&str> = before.split_whitespace().collect();
        let settings = crate::check::SETTINGS;
        if words.first() == Some(&"set") {
            let trailing = before.ends_with(char::is_whitespace);
            let found: Vec<String> = match (words.len(), trailing) {
                (1, true) | (2, false) => settings.iter().map(|(k, _)| k.to_string()).collect(),
                (2, true) | (3, false) => settings
                    .iter()
                    .filter(|(k, _)| *k == words[1])
                    .flat_map(|(_, v)| v.iter().map(|x| x.to_string()))
                    .collect(),
                _ => Vec::new(),
            };
            return (start, found.into_iter().filter(|c| c.starts_with(word)).collect());
        }
        if word.is_empty() {
            return (start, Vec::new());
        }
        let mut out: Vec<String> = Vec::new();
        let mut push = |s: &str| {
            if s.starts_with(word) && !out.iter().any(|p| p == s) {
                out.push(s.to_string());
            }
        };
        if word.starts_with(':') {
            COMMANDS.iter().for_each(|c| push(c));
        } else {
            self.names.borrow().iter().for_each(|n| push(n));
            crate::builtins::all().iter().for_each(|b| push(b.name));
            crate::builtins::CONSTANTS.iter().for_each(|c| push(c));
            crate::check::KEYWORDS.iter().for_each(|k| push(k));
        }
        out.sort();
        (start, out)
    }
}

impl Completer for RoboHelper {
    type Candidate = Pair;
    fn complete(&self, line: &str, pos: usize, _ctx: &Context<'_>) -> rustyline::Result<(usize, Vec<Pair>)> {
        let (start, found) = self.candidates(&line[..pos]);
        Ok((start, found.into_iter().map(|s| Pair { display: s.clone(), replacement: s }).collect()))
    }
}

impl Hinter for RoboHelper {
    type Hint = String;
}
impl Highlighter for RoboHelper {
    fn highlight<'l>(&self, line: &'l str, _pos: usize) -> Cow<'l, str> {
        Cow::Borrowed(line)
    }
}
impl Validator for RoboHelper {}
impl Helper for RoboHelper {}

/// Whether input is incomplete: a bracket still open (outside strings and comments), or the last line ending
/// in `\`, `=`, a comma or a binary operator (a statement continues after those, as in a script).
pub fn is_incomplete(text: &str) -> bool {
    let mut depth: i64 = 0;
    let mut in_str = false;
    let mut escaped = false;
    let mut last_code = "";
    for line in text.lines() {
        let mut code_end = line.len();
        for (i, c) in line.char_indices() {
            if in_str {
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == '"' {
                    in_str = false;
                }
                continue;
            }
            match c {
                '"' => in_str = true,
                '#' => {
                    code_end = i;
                    break;
                }
                '(' | '[' | '{' => depth += 1,
                ')' | ']' | '}' => depth -= 1,
                _ => {}
            }
        }
        in_str = false;
        if !line[..code_end].trim().is_empty() {
            last_code = &line[..code_end];
        }
    }
    depth > 0 || text.trim_end().ends_with('\\') || continues(last_code.trim_end())
}

/// A line that a statement continues after: `=` (not a comparison), a comma, a binary operator.
fn continues(line: &str) -> bool {
    if line.ends_with("==") || line.ends_with("!=") || line.ends_with("<=") || line.ends_with(">=") {
        return true; // a comparison waits for its right side
    }
    if line.ends_with(['=', ',', '+', '-', '*', '/', '^', '<', '>', '≈']) || line.ends_with("..") {
        return true;
    }
    let word = line.rsplit(|c: char| !(c.is_alphanumeric() || c == '_')).next().unwrap_or("");
    matches!(word, "and" | "or" | "not") && line.len() > word.len()
}

fn history_path() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("ROBO_HISTORY") {
        return Some(PathBuf::from(p));
    }
    std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".robo_history"))
}

/// What a REPL line asked for.
#[derive(Debug, PartialEq)]
pub enum Answer {
    /// Keep reading.
    Continue,
    /// `:quit`
    Quit,
}

/// Handles one complete input (a statement or a `:` command) in a session.
pub fn handle(session: &mut Session, input: &str) -> Answer {
    let trimmed = input.trim();
    if trimmed.is_empty() {
        return Answer::Continue;
    }
    // `?fk`, `help fk`, `help(fk)`: what users of other REPLs type for help
    if let Some(name) = help_request(trimmed) {
        return handle(session, &format!(":help {name}"));
    }
    if let Some(cmd) = trimmed.strip_prefix(':') {
        let (name, arg) = cmd.split_once(char::is_whitespace).map(|(a, b)| (a, b.trim())).unwrap_or((cmd, ""));
        match name {
            "q" | "quit" | "exit" => return Answer::Quit,
            "help" | "h" => {
                let width = crate::help::width();
                if arg.is_empty() {
                    session.output.line(
                        "robo REPL: type statements or expressions; a bare expression prints its value, `ans` is\n\
                         the last one.\n  \
                         :help NAME   the doc entry of a builtin or a word (also ?NAME)\n  \
                         :load FILE   run a script in this session\n  \
                         :type EXPR   the type of a value (a function's forms)\n  \
                         :quit        leave (also Ctrl-D); Ctrl-C stops a running line",
                    );
                    session.output.line(crate::help::listing(width).trim_end());
                } else {
                    match crate::help::topic(arg, width) {
                        Some(text) => session.output.line(text.trim_end()),
                        None => session.output.line(&crate::help::unknown(arg)),
                    }
                }
            }
            "load" | "l" => {
                let path = PathBuf::from(arg.trim_matches('"'));
                match crate::caps::read_regular(&path) {
                    Ok(text) => {
                        session.run_source(&path.display().to_string(), &text, Some(&path));
                    }
                    Err(crate::caps::FileError::Io { error, .. }) => {
                        session.output.line(&format!("cannot read `{}`: {error}", path.display()))
                    }
                    Err(_) => session.output.line(&format!("cannot read `{}`: not a regular file", path.display())),
                }
            }
            "type" | "t" => {
                if let Some(v) = session.eval_expr_source(arg) {
                    // a function shows its forms
                    let forms = match &v {
                        crate::value::Value::Builtin(id) => crate::builtins::get(**id).signatures(),
                        crate::value::Value::Func(f) => {
                            let params: Vec<&str> = f.params.iter().map(|p| &*p.name).collect();
                            vec![format!("{}({})", f.name.name, params.join(", "))]
                        }
                        _ => Vec::new(),
                    };
                    if !forms.is_empty() {
                        session.output.line(&format!("function\n  {}", forms.join("\n  ")));
                        return Answer::Continue;
                    }
                    let shape = match &v {
                        crate::value::Value::Vector(x) => format!(" of {}", x.len()),
                        crate::value::Value::Matrix(m) => format!(" {}×{}", m.nrows(), m.ncols()),
                        crate::value::Value::List(l) => format!(" of {}", l.len()),
                        _ => String::new(),
                    };
                    session.output.line(&format!("{}{shape}", v.ty().name()));
                }
            }
            other => {
                let suggestion = crate::diag::did_you_mean(&format!(":{other}"), COMMANDS.iter().copied());
                let msg = match suggestion {
                    Some(s) => format!("unknown command `:{other}`; did you mean `{s}`?"),
                    None => format!("unknown command `:{other}`; commands: {}", COMMANDS.join(" ")),
                };
                session.output.line(&msg);
            }
        }
        return Answer::Continue;
    }
    session.interp.last = None;
    session.run_source("<repl>", input, None);
    // `ans` (and `_`) is the value of the last bare expression
    if let Some(v) = session.interp.last.take() {
        for name in ["ans", "_"] {
            session.interp.set_global(name, v.clone());
            session.checker.declare_global(name);
        }
    }
    Answer::Continue
}

/// The name asked for by `?NAME`, `help NAME` or `help(NAME)` (an empty name: `help` alone), if the input is
/// one of those.
fn help_request(input: &str) -> Option<&str> {
    let name = if let Some(rest) = input.strip_prefix('?') {
        rest.trim()
    } else if let Some(rest) = input.strip_prefix("help") {
        if rest.is_empty() || rest.starts_with(' ') {
            rest.trim()
        } else if rest.starts_with('(') && rest.ends_with(')') {
            rest[1..rest.len() - 1].trim().trim_matches('"')
        } else {
            return None;
        }
    } else {
        return None;
    };
    let word = |c: char| c.is_alphanumeric() || c == '_' || c == '°';
    name.chars().all(word).then_some(name)
}

/// Runs the REPL on the terminal (or on piped stdin); returns the exit code.
pub fn run() -> i32 {
    let names = Rc::new(RefCell::new(Vec::new()));
    let fields = Rc::new(RefCell::new(Vec::new()));
    // list mode: Tab shows the candidates, as GHCi and IPython do
    let config = rustyline::Config::builder().completion_type(rustyline::CompletionType::List).build();
    let mut editor: Editor<RoboHelper, DefaultHistory> = match Editor::with_config(config) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("error[robo::repl]: cannot start the line editor: {e}");
            return 2;
        }
    };
    editor.set_helper(Some(RoboHelper { names: names.clone(), fields: fields.clone() }));
    let history = history_path();
    if let Some(h) = &history {
        let _ = editor.load_history(h);
    }
    let interactive = std::io::IsTerminal::is_terminal(&std::io::stdin());
    if interactive {
        println!("robo {} — :help for help, :quit to leave", env!("CARGO_PKG_VERSION"));
    }
    let mut session = Session::new(Output::stdio(Format::Text));
    session.interp.stack_budget = crate::eval::CLI_STACK_BUDGET;
    // Ctrl-C while a line runs raises the session's interrupt flag: the evaluation stops at its next step
    // with "interrupted" and every binding stays. At the prompt the line editor reads Ctrl-C as a key.
    let flag = session.caps.interrupt.clone();
    if let Err(e) = ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::Relaxed)) {
        eprintln!("warning[robo::repl]: Ctrl-C will end the REPL: {e}");
    }
    let mut buffer = String::new();
    let mut code = 0;
    loop {
        let prompt = if buffer.is_empty() { "robo> " } else { "  ... " };
        match editor.readline(prompt) {
            Ok(line) => {
                if !buffer.is_empty() {
                    buffer.push('\n');
                }
                buffer.push_str(&line);
                if is_incomplete(&buffer) && !buffer.trim_start().starts_with(':') {
                    continue;
                }
                let input = std::mem::take(&mut buffer);
                if !input.trim().is_empty() {
                    let _ = editor.add_history_entry(input.as_str());
                }
                if handle(&mut session, &input) == Answer::Quit {
                    break;
                }
                let mut n = session.checker.global_names();
                n.extend(session.interp.global_names());
                n.sort();
                n.dedup();
                *names.borrow_mut() = n;
                *fields.borrow_mut() = session.interp.global_fields();
            }
            Err(ReadlineError::Interrupted) => {
                buffer.clear();
            }
            Err(ReadlineError::Eof) => {
                // input that ended inside an open bracket is run, so its error is reported, not dropped
                if !buffer.trim().is_empty() {
                    handle(&mut session, &std::mem::take(&mut buffer));
                }
                break;
            }
            Err(e) => {
                let invalid = matches!(&e, ReadlineError::Io(io) if io.kind() == std::io::ErrorKind::InvalidData)
                    || e.to_string().to_lowercase().contains("utf");
                if invalid {
                    eprintln!("error[robo::io::utf8]: the input is not UTF-8 text; robo reads UTF-8 only");
                } else {
                    eprintln!("error[robo::repl]: {e}");
                }
                code = 2;
                break;
            }
        }
    }
    if let Some(h) = &history {
        let _ = editor.save_history(h);
    }
    code
}

#[cfg(test)]
mod tests {
    use super::*;

    fn helper_with(names: &[&str], fields: &[(&str, &[&str])]) -> RoboHelper {
        RoboHelper {
            names: Rc::new(RefCell::new(names.iter().map(|s| s.to_string()).collect())),
            fields: Rc::new(RefCell::new(
                fields.iter().map(|(n, f)| (n.to_string(), f.iter().map(|s| s.to_string()).collect())).collect(),
            )),
        }
    }

    #[test]
    fn completion_of_names_keywords_fields_settings_and_use_paths() {
        let h = helper_with(&["puma560", "pose1"], &[("puma560", &["n", "qn", "qr", "qz", "limits"])]);
        assert_eq!(h.candidates("fk(pu"), (3, vec!["puma560".to_string()]));
        assert!(h.candidates("wh").1.contains(&"while".to_string()), "keywords");
        assert_eq!(h.candidates("fk(puma560, puma560.q"), (20, vec!["qn".into(), "qr".into(), "qz".into()]));
        assert_eq!(h.candidates("set an"), (4, vec!["angles".to_string()]));
        assert_eq!(h.candidates("set angles "), (11, vec!["deg".to_string(), "rad".to_string()]));
        let (at, found) = h.candidates("use \"robots/pu");
        assert_eq!(at, 5);
        assert_eq!(found, vec!["robots/puma560".to_string()]);
        assert!(h.candidates(":h").1.contains(&":help".to_string()));
        assert!(h.candidates("").1.is_empty());
    }

    #[test]
    fn continuation_after_equals_commas_and_operators() {
        assert!(is_incomplete("fn sq(x) ="));
        assert!(is_incomplete("let a = 1 +"));
        assert!(is_incomplete("let ok = a and # comment"));
        assert!(is_incomplete("print a,"));
        assert!(!is_incomplete("let a = b'"));
        assert!(!is_incomplete("sand"));
        assert!(!is_incomplete("let s = \"=\""));
    }

    #[test]
    fn incomplete_input() {
        assert!(is_incomplete("let m = ptp(a,"));
        assert!(is_incomplete("for i in 1..3 {"));
        assert!(!is_incomplete("let s = \"(\""));
        assert!(!is_incomplete("f(1) # ("));
        assert!(!is_incomplete("[1, 2]"));
    }
}
