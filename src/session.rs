//! A session: sources, the checker and the interpreter kept together, running scripts and REPL lines
//! through parse → check → eval, and resolving `use` against the script's folder and the stdlib.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use crate::caps::{Caps, FileError};
use crate::check::{Checker, Loader};
use crate::diag::{Diag, SourceMap};
use crate::eval::{Host, Interp, Stop};
use crate::output::Output;
use crate::stdlib;
use crate::syntax::{parse_program, Program, Span};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Everything ran and every check passed.
    Ok,
    /// Ran to the end, but a check failed (exit code 1).
    CheckFailed,
    /// A syntax, check or runtime error (exit code 2).
    Error,
    /// Stopped by Ctrl-C (exit code 130, as a shell reports SIGINT).
    Interrupted,
}

impl Status {
    /// The process exit code.
    pub fn exit_code(self) -> i32 {
        match self {
            Status::Ok => 0,
            Status::CheckFailed => 1,
            Status::Error => 2,
            Status::Interrupted => 130,
        }
    }
}

/// The code of an interrupted run, printed as the one word "interrupted".
const INTERRUPT: &str = "robo::limit::interrupt";

/// The deepest nesting of brackets accepted (deeper input is an error, not a stack overflow).
pub const MAX_NESTING: usize = 200;

#[derive(Default)]
struct LoadState {
    /// The folder of each file that came from disk, by file id.
    dirs: HashMap<u32, PathBuf>,
    /// Files loaded (canonical paths or `stdlib:NAME`).
    loaded: Vec<String>,
    /// Files being loaded (for cycle errors).
    in_progress: Vec<String>,
    /// Programs checked but not yet run, by the span of their `use` path.
    pending: HashMap<(u32, u32), Rc<Program>>,
}

struct LoadCtx<'a> {
    sources: &'a mut SourceMap,
    state: &'a mut LoadState,
    caps: &'a Caps,
}

impl Loader for LoadCtx<'_> {
    fn load(&mut self, path: &str, span: Span) -> Result<Option<Rc<Program>>, Diag> {
        let with_ext = if path.ends_with(".robo") { path.to_string() } else { format!("{path}.robo") };
        let mut found: Option<(String, String, String, Option<PathBuf>)> = None; // key, name, text, dir
        if let Some(dir) = self.state.dirs.get(&span.file) {
            let candidate = dir.join(&with_ext);
            // the policy decides from the path alone, before the file is looked at
            self.caps.read_path(&with_ext, Some(dir)).map_err(|e| e.diag(span, &with_ext))?;
            if candidate.is_file() {
                let (_, text) = self.caps.read_text(&with_ext, Some(dir)).map_err(|e| match e {
                    FileError::Io { error, .. } => Diag::error(
                        "robo::use::read",
                        format!("cannot read `{}`: {error}", candidate.display()),
                        span,
                        "",
                    ),
                    other => other.diag(span, &with_ext),
                })?;
                let key = candidate.canonicalize().unwrap_or(candidate.clone()).display().to_string();
                let parent = candidate.parent().map(Path::to_path_buf);
                found = Some((key, candidate.display().to_string(), text, parent));
            }
        }
        if found.is_none() {
            let name = with_ext.trim_end_matches(".robo");
            if let Some(text) = stdlib::get(name) {
                found = Some((format!("stdlib:{name}"), format!("stdlib/{name}.robo"), text.to_string(), None));
            }
        }
        let Some((key, name, text, dir)) = found else {
            let mut d = Diag::error(
                "robo::use::not_found",
                format!(
                    "cannot find `{path}`: there is no `{with_ext}` next to the script, nor in the standard library"
                ),
                span,
                "no such file",
            );
            let suggestion = crate::diag::did_you_mean(path, stdlib::names());
            d.help = Some(match suggestion {
                Some(s) => format!(
                    "did you mean \"{s}\"? the standard library has: {}",
                    stdlib::names().collect::<Vec<_>>().join(", ")
                ),
                None => format!(
                    "paths are relative to the script's folder, `.robo` may be left out; the standard library has: {}",
                    stdlib::names().collect::<Vec<_>>().join(", ")
                ),
            });
            return Err(d);
        };
        if self.state.in_progress.contains(&key) {
            return Err(Diag::error(
                "robo::use::cycle",
                format!("`{path}` uses itself (through a cycle of `use`)"),
                span,
                "cycle",
            ));
        }
        if self.state.loaded.contains(&key) {
            return Ok(None);
        }
        let file = self.sources.add(name, text.as_str());
        if let Some(d) = dir {
            self.state.dirs.insert(file, d);
        }
        let program = parse_checked(&text, file).map_err(|mut errs| errs.remove(0))?;
        self.state.loaded.push(key.clone());
        let program = Rc::new(program);
        self.state.pending.insert((span.file, span.start), program.clone());
        Ok(Some(program))
    }
}

/// Parses with a guard against pathological nesting.
pub fn parse_checked(text: &str, file: u32) -> Result<Program, Vec<Diag>> {
    let mut depth = 0usize;
    let mut in_str = false;
    let mut in_comment = false;
    for (i, c) in text.char_indices() {
        match c {
            '\n' => in_comment = false,
            _ if in_comment => {}
            '"' => in_str = !in_str,
            '#' if !in_str => in_comment = true,
            '(' | '[' | '{' if !in_str => {
                depth += 1;
                if depth > MAX_NESTING {
                    let span = Span { file, start: i as u32, end: i as u32 + 1 };
                    return Err(vec![Diag::error(
                        "robo::syntax::nesting",
                        format!("brackets nest deeper than {MAX_NESTING} levels"),
                        span,
                        "too deep",
                    )]);
                }
            }
            ')' | ']' | '}' if !in_str => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    parse_program(text, file)
}

/// The statements before the first syntax error, and that error: the text is cut where the line of the
/// error begins and parsed again until what is left parses (a statement the error breaks may begin lines
/// earlier).
fn parse_prefix(text: &str, file: u32) -> (Program, Option<Diag>) {
    let mut end = text.len();
    let mut first: Option<Diag> = None;
    for _ in 0..64 {
        match parse_checked(&text[..end], file) {
            Ok(p) => return (p, first),
            Err(mut errs) => {
                let d = errs.remove(0);
                let at = d.labels.first().map_or(0, |l| l.span.start as usize).min(end);
                let cut = text[..at].rfind('\n').map_or(0, |i| i + 1);
                first.get_or_insert(d);
                // no progress: drop the last line
                end = if cut < end { cut } else { text[..end.saturating_sub(1)].rfind('\n').map_or(0, |i| i + 1) };
                if end == 0 {
                    break;
                }
            }
        }
    }
    (Program::default(), first)
}

/// A session of robo: one script run, a REPL, or one file of `robo test`.
pub struct Session {
    /// Output and sources.
    pub output: Output,
    /// The checker's knowledge of bound names.
    pub checker: Checker,
    /// The interpreter's bindings.
    pub interp: Interp,
    /// What runs may read, write and spend.
    pub caps: Caps,
    loads: LoadState,
}

struct HostImpl<'a> {
    output: &'a mut Output,
    loads: &'a mut LoadState,
}

impl Host for HostImpl<'_> {
    fn output(&mut self) -> &mut Output {
        self.output
    }
    fn source_text(&self, span: Span) -> String {
        self.output.sources.slice(span).to_string()
    }
    fn take_use(&mut self, span: Span) -> Option<Rc<Program>> {
        self.loads.pending.remove(&(span.file, span.start))
    }
    fn file_dir(&self, file: u32) -> Option<PathBuf> {
        self.loads.dirs.get(&file).cloned()
    }
}

impl Session {
    /// A new session writing to `output`.
    pub fn new(output: Output) -> Self {
        Session::with_caps(output, Caps::default())
    }

    /// A new session with these capabilities (a sandbox, limits, `--out`).
    pub fn with_caps(output: Output, caps: Caps) -> Self {
        Session { output, checker: Checker::default(), interp: Interp::default(), caps, loads: LoadState::default() }
    }

    /// Starts the budget of one run (a script, a REPL line).
    fn start_run(&mut self) {
        self.caps.start_run();
        self.interp.start_run(Rc::new(self.caps.clone()));
    }

    /// Registers a source; `path` is the file it came from (for `use` relative to it).
    pub fn add_source(&mut self, name: &str, text: &str, path: Option<&Path>) -> u32 {
        let id = self.output.sources.add(name, text);
        if let Some(p) = path {
            self.caps.note_read(p);
            let dir = p.parent().map(Path::to_path_buf).unwrap_or_default();
            let dir = if dir.as_os_str().is_empty() { PathBuf::from(".") } else { dir };
            self.loads.dirs.insert(id, dir);
            if let Ok(c) = p.canonicalize() {
                self.loads.in_progress.push(c.display().to_string());
            }
        } else {
            self.loads.dirs.entry(id).or_insert_with(|| PathBuf::from("."));
        }
        id
    }

    /// Parses and checks a source; prints every diagnostic. Returns the program if it may run.
    pub fn prepare(&mut self, file: u32) -> Option<Program> {
        let text = self.output.sources.get(file).text.clone();
        let program = match parse_checked(&text, file) {
            Ok(p) => p,
            Err(errs) => {
                for e in &errs {
                    self.output.diag(e);
                }
                return None;
            }
        };
        let snapshot = self.checker.clone();
        self.checker.errors.clear();
        self.checker.warnings.clear();
        {
            let mut ctx = LoadCtx { sources: &mut self.output.sources, state: &mut self.loads, caps: &self.caps };
            self.checker.check_program(&program, &mut ctx);
        }
        let errors = std::mem::take(&mut self.checker.errors);
        let warnings = std::mem::take(&mut self.checker.warnings);
        for w in &warnings {
            self.output.diag(w);
        }
        if !errors.is_empty() {
            for e in &errors {
                self.output.diag(e);
            }
            self.checker = snapshot;
            return None;
        }
        Some(program)
    }

    /// Parses, checks and runs a source already registered.
    pub fn run_file_id(&mut self, file: u32) -> Status {
        let snapshot = self.checker.clone();
        let Some(program) = self.prepare(file) else {
            return Status::Error;
        };
        let failed_before = self.interp.checks.failed;
        self.start_run();
        let mut host = HostImpl { output: &mut self.output, loads: &mut self.loads };
        match self.interp.run(&program, &mut host).map_err(Stop::outside_loop) {
            Ok(()) | Err(Stop::Closed) => {
                if self.interp.checks.failed > failed_before {
                    Status::CheckFailed
                } else {
                    Status::Ok
                }
            }
            Err(Stop::Error(d)) if d.code == INTERRUPT => {
                self.output.line_err("interrupted");
                self.checker = snapshot;
                Status::Interrupted
            }
            Err(Stop::Error(d)) => {
                self.output.diag(&d);
                self.checker = snapshot;
                Status::Error
            }
            // made errors by `outside_loop`
            Err(Stop::Break(_) | Stop::Continue(_)) => Status::Error,
        }
    }

    /// Registers and runs a source text.
    pub fn run_source(&mut self, name: &str, text: &str, path: Option<&Path>) -> Status {
        let id = self.add_source(name, text, path);
        self.run_file_id(id)
    }

    /// Runs a source statement by statement, as a student's answers file is graded: each top-level statement
    /// is checked and run before the next is looked at, so what ran before a failure stays done. A syntax
    /// error ends the file where the statement it breaks begins. Returns the diagnostic that stopped the file
    /// (the step and time limits count the whole file), or `None`; nothing is printed.
    pub fn run_stepwise(&mut self, name: &str, text: &str, path: Option<&Path>) -> Option<Diag> {
        let id = self.add_source(name, text, path);
        let (program, syntax) = parse_prefix(text, id);
        self.start_run();
        for stmt in program.stmts {
            let single = Program { stmts: vec![stmt] };
            {
                let mut ctx = LoadCtx { sources: &mut self.output.sources, state: &mut self.loads, caps: &self.caps };
                self.checker.check_program(&single, &mut ctx);
            }
            self.checker.warnings.clear();
            if !self.checker.errors.is_empty() {
                let first = self.checker.errors.remove(0);
                self.checker.errors.clear();
                return Some(first);
            }
            let mut host = HostImpl { output: &mut self.output, loads: &mut self.loads };
            match self.interp.run(&single, &mut host).map_err(Stop::outside_loop) {
                Ok(()) | Err(Stop::Closed) => {}
                Err(Stop::Error(d)) => return Some(*d),
                Err(Stop::Break(_) | Stop::Continue(_)) => {}
            }
        }
        syntax
    }

    /// Parses and checks only (`robo check`).
    pub fn check_source(&mut self, name: &str, text: &str, path: Option<&Path>) -> Status {
        let id = self.add_source(name, text, path);
        if self.prepare(id).is_some() {
            Status::Ok
        } else {
            Status::Error
        }
    }

    /// Evaluates one expression's source and returns its value (for the REPL's `:type`); `None` after an error,
    /// which has been printed.
    pub fn eval_expr_source(&mut self, text: &str) -> Option<crate::value::Value> {
        let id = self.add_source("<repl>", text, None);
        let program = self.prepare(id)?;
        let Some(crate::syntax::Stmt::Expr(e)) = program.stmts.first() else {
            self.output.line("`:type` takes an expression");
            return None;
        };
        let e = e.clone();
        self.start_run();
        let mut host = HostImpl { output: &mut self.output, loads: &mut self.loads };
        match self.interp.eval(&e, &mut host).map_err(Stop::outside_loop) {
            Ok(v) => Some(v),
            Err(Stop::Error(d)) if d.code == INTERRUPT => {
                self.output.line_err("interrupted");
                None
            }
            Err(Stop::Error(d)) => {
                self.output.diag(&d);
                None
            }
            Err(Stop::Closed | Stop::Break(_) | Stop::Continue(_)) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::value::Value;

    fn session() -> Session {
        Session::new(Output::new(
            crate::output::Format::Text,
            Box::new(std::io::sink()),
            Box::new(std::io::sink()),
            false,
        ))
    }

    fn number(s: &mut Session, text: &str) -> f64 {
        match s.eval_expr_source(text) {
            Some(Value::Num(x)) => x,
            other => panic!("{text}: {other:?}"),
        }
    }

    /// A name's memo (the global slot it was found at) goes stale when an earlier global is removed, as a
    /// solution sheet removes its students' names; the lookup notices and finds the binding again.
    #[test]
    fn a_stale_global_slot_is_looked_up_again() {
        let mut s = session();
        for line in ["let a = 1", "let b = 2", "fn g() = b"] {
            assert_eq!(s.run_source("<repl>", line, None), Status::Ok, "{line}");
        }
        let id = s.add_source("<repl>", "g()", None);
        let program = s.prepare(id).expect("parses");
        let run = |s: &mut Session| {
            s.start_run();
            let mut host = HostImpl { output: &mut s.output, loads: &mut s.loads };
            match &program.stmts[0] {
                crate::syntax::Stmt::Expr(e) => s.interp.eval(e, &mut host).ok(),
                _ => None,
            }
        };
        assert!(matches!(run(&mut s), Some(Value::Num(x)) if x == 2.0));
        s.interp.remove_global("a");
        s.checker.remove_global("a");
        // `b` moved to the slot `a` had; the slot remembered for it now holds `g`
        assert!(matches!(run(&mut s), Some(Value::Num(x)) if x == 2.0));
        assert_eq!(s.run_source("<repl>", "let b = 5", None), Status::Ok);
        assert!(matches!(run(&mut s), Some(Value::Num(x)) if x == 5.0));
        assert_eq!(number(&mut s, "g() + 1"), 6.0);
    }
}
