//! Grading: a solution sheet's exercises against students' answer files.
//!
//! For every student the solution runs again with that student's personal parameters (so each gets their
//! own expected values), then the student's file runs in the same session under the sandbox policy: it
//! sees the exercise's robots, params and `use`d files, but not the solution's `let` values (they often
//! hold the answers), and it cannot read the solution file. Its `answer` statements are compared with the
//! tasks by [`compare`]. Students are graded in parallel, each in its own session.

pub mod compare;
mod formats;
mod report;

use std::path::{Path, PathBuf};
use std::time::Duration;

use rayon::prelude::*;

use crate::caps::{Caps, Limits};
use crate::diag::Diag;
use crate::exercise::TaskRecord;
use crate::output::{Format, Output};
use crate::session::{Session, Status};
use crate::syntax::Stmt;
use crate::value::Value;

pub use formats::GradeFormat;

/// How to grade.
#[derive(Clone, Debug)]
pub struct Options {
    /// The output format.
    pub format: GradeFormat,
    /// Write the class summary here.
    pub report: Option<PathBuf>,
    /// The student id of a single answers file (else its `id` line or its file name).
    pub student: Option<String>,
    /// Exit 1 when a student scores below this (points, or a percentage when `percent`).
    pub min_score: Option<(f64, bool)>,
    /// Wall time per submission.
    pub timeout: Duration,
    /// Evaluation steps per submission.
    pub max_steps: u64,
}

impl Default for Options {
    fn default() -> Self {
        let strict = Limits::strict();
        Options {
            format: GradeFormat::Text,
            report: None,
            student: None,
            min_score: None,
            timeout: strict.timeout.unwrap_or(Duration::from_secs(10)),
            max_steps: strict.max_steps.unwrap_or(1_000_000_000),
        }
    }
}

/// How a task went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Right.
    Passed,
    /// Answered, wrong.
    Failed,
    /// No answer (or the file stopped before it).
    Unanswered,
}

/// One task of one student.
#[derive(Clone, Debug)]
pub struct TaskResult {
    /// The task id.
    pub id: String,
    /// What it asks.
    pub text: String,
    /// Points given.
    pub score: f64,
    /// Points possible.
    pub max: f64,
    /// How it went.
    pub outcome: Outcome,
    /// Hidden task: the feedback shows no values.
    pub hidden: bool,
    /// The feedback line.
    pub feedback: String,
    /// The classic mistake or misfit the comparison named (no values in it), for the class summary.
    pub note: Option<String>,
    /// The hints whose value the answer matches.
    pub hints: Vec<String>,
}

/// One student's result.
#[derive(Clone, Debug)]
pub struct StudentResult {
    /// The student id.
    pub student: String,
    /// The answers file.
    pub file: PathBuf,
    /// The exercise title(s).
    pub title: String,
    /// Every task of the sheet, in order.
    pub tasks: Vec<TaskResult>,
    /// The diagnostic that stopped the file, in one line.
    pub error: Option<String>,
    /// The line it stopped at.
    pub error_line: Option<usize>,
}

impl StudentResult {
    /// Points scored.
    pub fn score(&self) -> f64 {
        self.tasks.iter().map(|t| t.score).sum()
    }

    /// Points possible.
    pub fn max(&self) -> f64 {
        self.tasks.iter().map(|t| t.max).sum()
    }
}

/// A student's submission: who, and which file.
#[derive(Clone, Debug)]
pub struct Submission {
    /// The id (from the `id` line, the file or folder name, or `--student`).
    pub student: String,
    /// The answers file (`None`: a student folder without one).
    pub file: Option<PathBuf>,
    /// The folder name or file the submission came from, for messages.
    pub origin: PathBuf,
}

/// Why grading could not run.
#[derive(Debug)]
pub enum GradeError {
    /// The solution file does not run: its diagnostics, rendered.
    Solution(String),
    /// A file or folder problem: the message.
    Io(String),
}

/// The solution sheet as read once.
#[derive(Clone, Debug)]
pub struct Solution {
    /// Its path.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
}

/// The `id "…"` of an answers file, found in its text without parsing it (the file may not parse).
pub fn id_line(text: &str) -> Option<String> {
    text.lines().find_map(|line| {
        let rest = line.trim_start().strip_prefix("id")?;
        if !rest.starts_with([' ', '\t']) {
            return None;
        }
        let rest = rest.trim_start().strip_prefix('"')?;
        let id = &rest[..rest.find('"')?];
        (!id.trim().is_empty()).then(|| id.trim().to_string())
    })
}

/// The submissions at `target`: one answers file, or a folder of `.robo` files and student folders (each
/// with `answers.robo` or a single `.robo` file). The solution file itself is left out.
pub fn submissions(target: &Path, solution: &Path, student: Option<&str>) -> Result<Vec<Submission>, GradeError> {
    let stem = |p: &Path| p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let named = |file: &Path, fallback: String| -> String {
        crate::caps::read_regular(file).ok().and_then(|t| id_line(&t)).unwrap_or(fallback)
    };
    if target.is_file() {
        let id = match student {
            Some(s) => s.to_string(),
            None => named(target, stem(target)),
        };
        return Ok(vec![Submission { student: id, file: Some(target.to_path_buf()), origin: target.to_path_buf() }]);
    }
    if !target.is_dir() {
        return Err(GradeError::Io(format!("no such file or folder `{}`", target.display())));
    }
    let solution = solution.canonicalize().unwrap_or_else(|_| solution.to_path_buf());
    let entries = crate::caps::list_dir(target)
        .map_err(|e| GradeError::Io(format!("cannot read the folder `{}`: {e}", target.display())))?;
    let mut out = Vec::new();
    for entry in entries {
        if entry.canonicalize().is_ok_and(|c| c == solution) {
            continue;
        }
        if entry.is_dir() {
            let files: Vec<PathBuf> = crate::caps::list_dir(&entry)
                .unwrap_or_default()
                .into_iter()
                .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "robo"))
                .collect();
            let file = files
                .iter()
                .find(|p| p.file_name().is_some_and(|n| n == "answers.robo"))
                .cloned()
                .or_else(|| (files.len() == 1).then(|| files[0].clone()));
            let folder = entry.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let id = match &file {
                Some(f) => named(f, folder),
                None => folder,
            };
            out.push(Submission { student: id, file, origin: entry });
        } else if entry.extension().is_some_and(|e| e == "robo") {
            out.push(Submission { student: named(&entry, stem(&entry)), file: Some(entry.clone()), origin: entry });
        }
    }
    if out.is_empty() {
        return Err(GradeError::Io(format!(
            "`{}` holds no answers files (.robo files or student folders)",
            target.display()
        )));
    }
    Ok(out)
}

/// A writer into a shared buffer (the diagnostics of a run, kept for messages).
#[derive(Clone, Default)]
struct Buffer(std::rc::Rc<std::cell::RefCell<Vec<u8>>>);

impl std::io::Write for Buffer {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The solution run for one student: a session holding the exercise's bindings, and its tasks.
struct Prepared {
    session: Session,
    title: String,
    tasks: Vec<TaskRecord>,
}

/// Runs the solution for `student` (`None`: first choices); `Err` holds its rendered diagnostics.
/// A session that has run the solution for `student` (`None`: first choices) and holds its exercises;
/// `Err` holds the rendered diagnostics, or says that the sheet has no tasks.
fn run_solution(solution: &Solution, student: Option<&str>) -> Result<Session, GradeError> {
    let errors = Buffer::default();
    let output = Output::new(Format::Text, Box::new(std::io::sink()), Box::new(errors.clone()), false);
    // the solution is the instructor's: it reads what it likes, and its plots are not drawn once per student
    let caps = Caps { discard_writes: true, ..Caps::default() };
    let mut session = Session::with_caps(output, caps);
    session.interp.stack_budget = GRADING_STACK_BUDGET;
    session.interp.grading.student = student.map(str::to_string);
    let status = session.run_source(&solution.path.display().to_string(), &solution.text, Some(&solution.path));
    if matches!(status, Status::Error | Status::Interrupted) {
        let text = String::from_utf8_lossy(&errors.0.borrow()).into_owned();
        return Err(GradeError::Solution(text));
    }
    if session.interp.grading.exercises.iter().all(|e| e.tasks.is_empty()) {
        return Err(GradeError::Solution(format!(
            "error[robo::grade::no_tasks]: `{}` defines no tasks: a solution sheet holds `exercise \"title\" {{ task a \"…\" = expected }}`\n",
            solution.path.display()
        )));
    }
    Ok(session)
}

/// The solution file, read; `Err` is the exit code after saying why it cannot be read.
fn read_solution(path: &Path) -> Result<Solution, i32> {
    crate::caps::read_regular(path).map(|text| Solution { path: path.to_path_buf(), text }).map_err(|e| {
        eprintln!("error[robo::io]: cannot read `{}`: {}", path.display(), e.reason());
        2
    })
}

fn prepare(solution: &Solution, student: Option<&str>) -> Result<Prepared, GradeError> {
    let mut session = run_solution(solution, student)?;
    let exercises = std::mem::take(&mut session.interp.grading.exercises);
    let title = exercises.iter().map(|e| e.title.clone()).collect::<Vec<_>>().join(", ");
    let tasks: Vec<TaskRecord> = exercises.into_iter().flat_map(|e| e.tasks).collect();
    // the solution's own `let` values stay private (they often hold the answers); robots, worlds and
    // functions bound by `let` are part of the exercise
    for name in private_names(&solution.text) {
        let keep = matches!(
            session.interp.global(&name),
            Some(Value::Robot(_) | Value::World(_) | Value::Map(_) | Value::Func(_) | Value::Builtin(_))
        );
        if !keep {
            session.interp.remove_global(&name);
            session.checker.remove_global(&name);
        }
    }
    Ok(Prepared { session, title, tasks })
}

/// The names the solution file binds with `let`, at the top level and in its exercises.
fn private_names(text: &str) -> Vec<String> {
    let Ok(program) = crate::syntax::parse_program(text, 0) else { return Vec::new() };
    let mut names = Vec::new();
    let visit = |stmts: &[Stmt], names: &mut Vec<String>| {
        for s in stmts {
            if let Stmt::Let { name, .. } = s {
                names.push(name.name.to_string());
            }
        }
    };
    visit(&program.stmts, &mut names);
    for s in &program.stmts {
        if let Stmt::Exercise(e) = s {
            visit(&e.body.stmts, &mut names);
        }
    }
    names
}

/// Stack the evaluation of one submission may use (the grading threads have twice as much).
const GRADING_STACK_BUDGET: usize = 128 << 20;
const GRADING_THREAD_STACK: usize = 256 << 20;

/// The diagnostic in one line: `line 3: unknown name `plnar2` (did you mean `planar2`?)`.
fn one_line(d: &Diag, session: &Session) -> (String, Option<usize>) {
    let line = d.labels.first().map(|l| {
        let file = session.output.sources.get(l.span.file);
        file.text[..(l.span.start as usize).min(file.text.len())].matches('\n').count() + 1
    });
    let at = match line {
        Some(n) => format!("line {n}: "),
        None => String::new(),
    };
    let help = d.help.as_ref().map(|h| format!(" ({h})")).unwrap_or_default();
    (format!("{at}{}{help} [{}]", d.message, d.code), line)
}

/// Grades one submission. `Err` only when the solution itself fails.
pub fn grade_one(solution: &Solution, sub: &Submission, opts: &Options) -> Result<StudentResult, GradeError> {
    let Prepared { mut session, title, tasks } = prepare(solution, Some(&sub.student)).map_err(|e| match e {
        GradeError::Solution(text) => GradeError::Solution(format!(
            "{text}(the solution stops with the parameters of student `{}`: `robo sheet {} --student {}` shows them)\n",
            sub.student,
            solution.path.display(),
            sub.student
        )),
        other => other,
    })?;
    let mut answers: Vec<(String, Value)> = Vec::new();
    let (error, mut error_line) = (None, None);
    let mut error = error;
    match &sub.file {
        None => error = Some(format!("no answers file in `{}` (expected answers.robo)", sub.origin.display())),
        Some(file) => match crate::caps::read_regular(file) {
            Err(e) => error = Some(format!("cannot read `{}`: {}", file.display(), e.reason())),
            Ok(text) => {
                let folder = file.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
                let mut caps = Caps::sandbox(folder);
                caps.limits.timeout = Some(opts.timeout);
                caps.limits.max_steps = Some(opts.max_steps);
                caps.deny_read = vec![solution.path.canonicalize().unwrap_or_else(|_| solution.path.clone())];
                session.caps = caps;
                session.interp.grading.answers_only = true;
                session.interp.grading.answers.clear();
                session.checker.known_tasks = Some(tasks.iter().map(|t| t.def.id.name.to_string()).collect());
                let stopped = session.run_stepwise(&file.display().to_string(), &text, Some(file));
                if let Some(d) = stopped {
                    let (text, line) = one_line(&d, &session);
                    error = Some(text);
                    error_line = line;
                }
                for a in &session.interp.grading.answers {
                    answers.retain(|(id, _)| *id != *a.id);
                    answers.push((a.id.to_string(), a.value.clone()));
                }
            }
        },
    }
    let stop = error.as_ref().map(|_| error_line);
    let results = tasks
        .iter()
        .map(|t| judge(t, answers.iter().find(|(id, _)| *id == *t.def.id.name).map(|(_, v)| v), stop))
        .collect();
    Ok(StudentResult {
        student: sub.student.clone(),
        file: sub.file.clone().unwrap_or(sub.origin.clone()),
        title,
        tasks: results,
        error,
        error_line,
    })
}

/// One task's points and feedback for an answer (or none).
/// `stopped`: the file stopped early (at this line, if known).
fn judge(task: &TaskRecord, answer: Option<&Value>, stopped: Option<Option<usize>>) -> TaskResult {
    let def = &task.def;
    let mut r = TaskResult {
        id: def.id.name.to_string(),
        text: def.text.clone(),
        score: 0.0,
        max: task.points,
        outcome: Outcome::Unanswered,
        hidden: def.hidden,
        feedback: String::new(),
        note: None,
        hints: Vec::new(),
    };
    let Some(got) = answer else {
        r.feedback = match stopped {
            Some(Some(line)) => format!("not answered: the file stopped at line {line}, before this answer"),
            Some(None) => "not answered: the file stopped before this answer".into(),
            None => "not answered".into(),
        };
        return r;
    };
    let v = compare::compare(&task.expected, got, &task.tol);
    if v.pass {
        r.score = task.points;
        r.outcome = Outcome::Passed;
        r.feedback = if v.detail.is_empty() || def.hidden { "right".into() } else { format!("right: {}", v.detail) };
        return r;
    }
    r.outcome = Outcome::Failed;
    r.note = v.note.clone();
    let mut parts = Vec::new();
    if let Some(n) = &v.note {
        parts.push(n.clone());
    }
    if !def.hidden && !v.detail.is_empty() {
        parts.push(v.detail.clone());
    }
    if parts.is_empty() {
        parts.push("does not match the expected value".into());
    }
    r.feedback = parts.join("; ");
    r.hints = task
        .hints
        .iter()
        .filter(|(_, when)| compare::compare(when, got, &task.tol).pass)
        .map(|(text, _)| text.clone())
        .collect();
    r
}

/// Grades every submission, in parallel, with a progress bar on a terminal.
pub fn grade_all(solution: &Solution, subs: &[Submission], opts: &Options) -> Result<Vec<StudentResult>, GradeError> {
    use std::io::IsTerminal;
    let bar = if subs.len() > 1 && std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(subs.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template("grading {bar:40} {pos}/{len} {eta}") {
            bar.set_style(style);
        }
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .stack_size(GRADING_THREAD_STACK)
        .build()
        .map_err(|e| GradeError::Io(format!("cannot start the grading threads: {e}")))?;
    let results: Vec<Result<StudentResult, GradeError>> = pool.install(|| {
        subs.par_iter()
            .map(|s| {
                let r = grade_one(solution, s, opts);
                bar.inc(1);
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    results.into_iter().collect()
}

/// `robo grade SOLUTION TARGET`: grades, prints in the chosen format, writes the report; the exit code.
pub fn run(solution_path: &Path, target: &Path, opts: &Options) -> i32 {
    let solution = match read_solution(solution_path) {
        Ok(s) => s,
        Err(code) => return code,
    };
    // the solution must run before any student is looked at
    if let Err(e) = prepare(&solution, None) {
        return grade_error(e);
    }
    let subs = match submissions(target, solution_path, opts.student.as_deref()) {
        Ok(s) => s,
        Err(e) => return grade_error(e),
    };
    let results = match grade_all(&solution, &subs, opts) {
        Ok(r) => r,
        Err(e) => return grade_error(e),
    };
    let single = target.is_file();
    let text = formats::render(&results, opts.format, single);
    {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
    }
    if let Some(dir) = &opts.report {
        if let Err(e) = report::write(dir, &results) {
            eprintln!("error[robo::io::write]: cannot write the report into `{}`: {e}", dir.display());
            return 2;
        }
    }
    match opts.min_score {
        Some((min, percent)) => {
            let below = results.iter().any(|r| {
                let score = if percent { 100.0 * r.score() / r.max().max(1e-12) } else { r.score() };
                score < min - 1e-9
            });
            i32::from(below)
        }
        None => 0,
    }
}

fn grade_error(e: GradeError) -> i32 {
    match e {
        GradeError::Solution(text) => {
            eprint!("{text}");
            eprintln!("error[robo::grade::solution]: the solution file does not run, so nothing was graded");
        }
        GradeError::Io(msg) => eprintln!("error[robo::io]: {msg}"),
    }
    2
}

/// `robo sheet SOLUTION --student ID`: the student's parameters and the task texts; the exit code.
pub fn sheet(solution_path: &Path, student: &str) -> i32 {
    let solution = match read_solution(solution_path) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let session = match run_solution(&solution, Some(student)) {
        Ok(s) => s,
        Err(e) => return grade_error(e),
    };
    let printer = session.output.printer;
    let mut out = String::new();
    for ex in &session.interp.grading.exercises {
        out.push_str(&format!("{} — student {student}\n", ex.title));
        if !ex.params.is_empty() {
            out.push('\n');
            for p in &ex.params {
                out.push_str(&format!("{} = {}\n", p.name, formats::param_value(&p.value, p.dim, &printer)));
            }
        }
        out.push('\n');
        for t in &ex.tasks {
            let points = crate::value::format_number(t.points);
            let unit = if t.points == 1.0 { "point" } else { "points" };
            out.push_str(&format!("{} ({points} {unit}): {}\n", t.def.id.name, t.def.text));
        }
        out.push('\n');
    }
    print!("{}", out.trim_end_matches('\n').to_string() + "\n");
    0
}
