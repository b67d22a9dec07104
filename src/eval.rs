//! The evaluator: runs checked statements, binding names, calling builtins and user functions.

pub mod ops;
mod place;

use std::rc::Rc;

use crate::builtins::{self, args, Builtin, Call};
use crate::caps::Caps;
use crate::diag::Diag;
use crate::output::Output;
use crate::syntax::units::Dim;
use crate::syntax::*;
use crate::value::Value;

// `repr(C, u64)` (here and on `Value`) keeps `Flow<Value>` from sharing the value's tag byte and makes every
// part of a value a whole word: with the niche, every `?` copied a value from its byte 1 on, and reading it
// back stalled store forwarding (`x = x + q[1]` took 1.5× as long, the fk loop 1.1×).
/// Why evaluation stopped early.
#[derive(Debug)]
#[repr(C, u64)]
pub enum Stop {
    /// A runtime error.
    Error(Box<Diag>),
    /// The output was closed (`robo run x | head -1`): stop quietly.
    Closed,
    /// `break` at this span: caught by the innermost loop.
    Break(Span),
    /// `continue` at this span: caught by the innermost loop.
    Continue(Span),
}

impl Stop {
    /// A `break` or `continue` that reached a function or the top level (the checker rejects those; kept
    /// total): an error there.
    pub fn outside_loop(self) -> Stop {
        match self {
            Stop::Break(span) | Stop::Continue(span) => {
                Diag::error("robo::loop::outside", "`break` and `continue` stand inside a loop", span, "here").into()
            }
            other => other,
        }
    }
}

impl From<Diag> for Stop {
    fn from(d: Diag) -> Self {
        Stop::Error(Box::new(d))
    }
}

/// Results of a run of statements.
pub type Flow<T> = Result<T, Stop>;

/// The deepest chain of user-function calls before an error.
pub const MAX_CALL_DEPTH: usize = 100_000;

/// Stack the evaluator may use by default; the `robo` binary runs on a large stack and raises it.
pub const DEFAULT_STACK_BUDGET: usize = 1 << 20;

/// The budget under the `robo` binary, whose evaluation thread has a 512 MiB stack.
pub const CLI_STACK_BUDGET: usize = 256 << 20;

/// The address of a local: how deep the stack is (it grows down on every supported platform).
#[inline(never)]
fn stack_position() -> usize {
    let marker = 0u8;
    std::hint::black_box(&marker) as *const u8 as usize
}

/// Counts of `check` statements.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CheckCounts {
    /// Passed.
    pub passed: usize,
    /// Failed.
    pub failed: usize,
}

/// The interpreter's state: bindings and settings, kept between REPL lines.
pub struct Interp {
    /// Top-level bindings; a name is bound here at most once.
    globals: Vec<(Rc<str>, Value)>,
    /// Changes whenever a name is added to or removed from `globals` (drawn from [`GLOBALS_VERSION`], so no
    /// two interpreters share one): a name's memo "not a global" holds while it is unchanged.
    globals_version: u64,
    /// Argument buffers of builtin calls, reused so that a call allocates none.
    spare_values: Vec<Vec<Value>>,
    spare_args: Vec<Vec<Option<(Value, Span)>>>,
    spare_indices: Vec<Vec<place::Index>>,
    locals: Vec<(Rc<str>, Value)>,
    frame: usize,
    depth: usize,
    stack_base: usize,
    dir_cache: Option<(u32, Option<Rc<std::path::Path>>)>,
    /// Bytes of stack evaluation may use before a deep recursion is reported as an error.
    pub stack_budget: usize,
    /// Checks run so far.
    pub checks: CheckCounts,
    /// What the run may read, write and spend (set by the session before each run).
    pub caps: Rc<Caps>,
    /// Steps left of the chunk prepaid from the budget (see [`Interp::tick`]).
    fuel: u64,
    /// The value of the last bare expression at the top level (the REPL's `ans`).
    pub last: Option<Value>,
    /// Exercises, their tasks and parameters, and the answers given (for `robo grade` and `robo sheet`).
    pub grading: crate::exercise::Grading,
}

/// What the evaluator needs from its surroundings: output, sources, the checker's facts, `use`d files.
pub trait Host {
    /// Where printed values, warnings and check failures go.
    fn output(&mut self) -> &mut Output;
    /// The source text under a span.
    fn source_text(&self, span: Span) -> String;
    /// The program a `use` statement refers to, if it has not run yet.
    fn take_use(&mut self, span: Span) -> Option<Rc<Program>>;
    /// The folder of a source file, for paths relative to the script.
    fn file_dir(&self, file: u32) -> Option<std::path::PathBuf>;
}

/// The evaluator as the robot builder sees it: cells evaluated in the current scope.
struct RobotCells<'a, 'h> {
    interp: &'a mut Interp,
    host: &'a mut (dyn Host + 'h),
}

impl crate::robots::Cells for RobotCells<'_, '_> {
    type Stop = Stop;

    fn eval(&mut self, e: &Expr) -> Flow<Value> {
        self.interp.eval(e, self.host).map(Value::plain)
    }

    fn lookup(&self, name: &str) -> Option<Value> {
        self.interp.lookup(&Rc::from(name)).cloned()
    }

    fn warn(&mut self, d: &Diag) {
        self.host.output().warning(d);
    }

    fn read_bytes(&mut self, path: &str, span: crate::syntax::Span) -> Result<Vec<u8>, Diag> {
        let dir = self.interp.dir_of(span.file, self.host);
        let caps = self.interp.caps.clone();
        caps.read_bytes(path, dir.as_deref()).map(|(_, data)| data).map_err(|e| match e {
            crate::caps::FileError::Io { error, .. } => {
                Diag::error("robo::world::mesh", format!("cannot read `{path}`: {error}"), span, "here")
                    .with_help("the path is relative to the script's folder")
            }
            other => other.diag(span, path),
        })
    }
}

impl Default for Interp {
    fn default() -> Self {
        Interp {
            globals: Vec::new(),
            globals_version: next_globals_version(),
            spare_values: Vec::new(),
            spare_args: Vec::new(),
            spare_indices: Vec::new(),
            locals: Vec::new(),
            frame: 0,
            depth: 0,
            stack_base: 0,
            dir_cache: None,
            stack_budget: DEFAULT_STACK_BUDGET,
            checks: CheckCounts::default(),
            caps: Rc::default(),
            fuel: 0,
            last: None,
            grading: crate::exercise::Grading::default(),
        }
    }
}

#[inline]
fn same(a: &Rc<str>, b: &Rc<str>) -> bool {
    // names are interned per thread, so equal names are mostly one pointer; short distinct ones differ early
    Rc::ptr_eq(a, b) || (a.len() == b.len() && a.as_bytes().first() == b.as_bytes().first() && **a == **b)
}

/// The source of `Interp::globals_version`: process-wide, so a version is never seen twice.
static GLOBALS_VERSION: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

fn next_globals_version() -> u64 {
    GLOBALS_VERSION.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// Where a name is bound: its index in `Interp::locals` or `Interp::globals`.
#[derive(Clone, Copy)]
enum Binding {
    Local(usize),
    Global(usize),
}

/// A name's memo (`Memo::at`): the tag in the top two bits, the slot or version below.
const MEMO_GLOBAL: u64 = 1 << 62;
const MEMO_NOT_GLOBAL: u64 = 2 << 62;
const MEMO_VALUE: u64 = (1 << 62) - 1;

impl Interp {
    /// The value bound to `name`, if any.
    pub fn lookup(&self, name: &Rc<str>) -> Option<&Value> {
        for (n, v) in self.locals[self.frame..].iter().rev() {
            if same(n, name) {
                return Some(v);
            }
        }
        for (n, v) in self.globals.iter().rev() {
            if same(n, name) {
                return Some(v);
            }
        }
        None
    }

    /// Binds a name at the top level (the REPL's `ans`).
    pub fn set_global(&mut self, name: &str, value: Value) {
        self.bind(&Rc::from(name), value, true);
    }

    /// Unbinds a top-level name (what a solution sheet keeps from its students' files).
    pub fn remove_global(&mut self, name: &str) {
        self.globals.retain(|(n, _)| &**n != name);
        self.globals_version = next_globals_version();
    }

    /// The value bound to `name`, using and updating the memo of its `Name` node: the locals of the current
    /// frame are searched (they are few), a global is found at its remembered slot.
    #[inline(always)]
    fn lookup_memo(&self, name: &Rc<str>, memo: &Memo) -> Option<&Value> {
        match self.binding(name, memo)? {
            Binding::Local(i) => Some(&self.locals[i].1),
            Binding::Global(i) => Some(&self.globals[i].1),
        }
    }

    /// Where `name` is bound, using and updating `memo`.
    #[inline(always)]
    fn binding(&self, name: &Rc<str>, memo: &Memo) -> Option<Binding> {
        for (i, (n, _)) in self.locals.iter().enumerate().skip(self.frame).rev() {
            if same(n, name) {
                return Some(Binding::Local(i));
            }
        }
        let m = memo.at.get();
        if m & !MEMO_VALUE == MEMO_GLOBAL {
            // names in `globals` are unique, so the slot still holding this name is its binding
            let i = (m & MEMO_VALUE) as usize;
            if self.globals.get(i).is_some_and(|(n, _)| same(n, name)) {
                return Some(Binding::Global(i));
            }
        } else if m == MEMO_NOT_GLOBAL | (self.globals_version & MEMO_VALUE) {
            return None;
        }
        self.find_global(name, memo).map(Binding::Global)
    }

    /// The slot of a global `name` by a search, remembered in `memo`.
    #[inline(never)]
    fn find_global(&self, name: &Rc<str>, memo: &Memo) -> Option<usize> {
        let i = self.globals.iter().rposition(|(n, _)| same(n, name));
        memo.at.set(match i {
            Some(i) => MEMO_GLOBAL | i as u64,
            None => MEMO_NOT_GLOBAL | (self.globals_version & MEMO_VALUE),
        });
        i
    }

    /// The value bound to a top-level name.
    pub fn global(&self, name: &str) -> Option<&Value> {
        self.globals.iter().rev().find(|(n, _)| &**n == name).map(|(_, v)| v)
    }

    /// The field names of every top-level value that has fields (for completion after `name.`).
    pub fn global_fields(&self) -> Vec<(String, Vec<String>)> {
        self.globals.iter().map(|(n, v)| (n.to_string(), v.field_names())).filter(|(_, f)| !f.is_empty()).collect()
    }

    /// The names bound at the top level (for completion).
    pub fn global_names(&self) -> Vec<String> {
        self.globals.iter().map(|(n, _)| n.to_string()).collect()
    }

    fn bind(&mut self, name: &Rc<str>, value: Value, top: bool) {
        if top && self.locals.len() == self.frame && self.frame == 0 {
            if let Some(slot) = self.globals.iter_mut().rev().find(|(n, _)| same(n, name)) {
                slot.1 = value;
            } else {
                self.globals.push((name.clone(), value));
                self.globals_version = next_globals_version();
            }
        } else {
            self.locals.push((name.clone(), value));
        }
    }

    fn assign(&mut self, name: &Ident, memo: &Memo, value: Value) -> Flow<()> {
        match self.binding(&name.name, memo) {
            Some(Binding::Local(i)) => self.locals[i].1 = value,
            Some(Binding::Global(i)) => self.globals[i].1 = value,
            None => return Err(unbound(name)),
        }
        Ok(())
    }
}

/// Assigning to a name that is not bound.
#[cold]
fn unbound(name: &Ident) -> Stop {
    Stop::from(
        Diag::error("robo::name::unbound", format!("`{}` is not bound", name.name), name.span, "assigned here")
            .with_help(format!("bind it first with `let {} = …`", name.name)),
    )
}

impl Interp {
    /// Runs the statements of a program at the top level.
    pub fn run(&mut self, program: &Program, host: &mut dyn Host) -> Flow<()> {
        if self.depth == 0 && self.locals.is_empty() {
            self.stack_base = stack_position();
        }
        for stmt in &program.stmts {
            self.exec(stmt, host, true).map_err(Stop::outside_loop)?;
            if host.output().closed() {
                return Err(Stop::Closed);
            }
        }
        Ok(())
    }

    fn block(&mut self, block: &Block, host: &mut dyn Host) -> Flow<()> {
        let mark = self.locals.len();
        let result = block.stmts.iter().try_for_each(|s| self.exec(s, host, false));
        self.locals.truncate(mark);
        result
    }

    /// Runs a statement: bindings, assignments and `if` here (the statements of a loop body), the others in
    /// [`Interp::exec_other`] (whose frame is large).
    fn exec(&mut self, stmt: &Stmt, host: &mut dyn Host, top: bool) -> Flow<()> {
        match stmt {
            Stmt::Let { name, value, .. } => {
                let v = self.eval(value, host)?;
                self.bind(&name.name, v, top);
            }
            Stmt::Assign { name, value, memo, .. } => {
                let v = self.eval(value, host)?;
                self.assign(name, memo, v)?;
            }
            Stmt::If { cond, then, otherwise, .. } => {
                if self.condition(cond, host)? {
                    self.block(then, host)?;
                } else if let Some(other) = otherwise {
                    self.exec(other, host, false)?;
                }
            }
            _ => self.exec_other(stmt, host, top)?,
        }
        Ok(())
    }

    #[inline(never)]
    fn exec_other(&mut self, stmt: &Stmt, host: &mut dyn Host, top: bool) -> Flow<()> {
        match stmt {
            Stmt::Let { .. } | Stmt::Assign { .. } | Stmt::If { .. } => self.exec(stmt, host, top)?,
            Stmt::Fn(def) => self.bind(&def.name.name, Value::Func(def.clone()), top),
            Stmt::World(def) => {
                let w = crate::world::build(&mut RobotCells { interp: self, host }, def)?;
                self.bind(&def.name.name, crate::world::value(w), top);
            }
            Stmt::Map(def) => {
                let m = crate::map::build(&mut RobotCells { interp: self, host }, def)?;
                self.bind(&def.name.name, crate::map::value(m), top);
            }
            Stmt::Robot(def) => {
                let r = crate::robots::build(&mut RobotCells { interp: self, host }, def)?;
                self.bind(&def.name.name, Value::Robot(Rc::new(r)), top);
            }
            Stmt::For { var, iter, body, .. } => self.for_loop(var, iter, body, host)?,
            Stmt::While { cond, body, .. } => self.while_loop(cond, body, host)?,
            Stmt::Break(span) => return Err(Stop::Break(*span)),
            Stmt::Continue(span) => return Err(Stop::Continue(*span)),
            Stmt::Block(b) => self.block(b, host)?,
            Stmt::Print { args, .. } => {
                let mut items = Vec::with_capacity(args.len());
                for a in args {
                    let v = self.eval(a, host)?;
                    items.push((host.source_text(a.span), v));
                }
                host.output().print(&items);
            }
            Stmt::Check { expr, span } => self.check(expr, *span, host)?,
            Stmt::Use { path_span, .. } => {
                if let Some(program) = host.take_use(*path_span) {
                    let saved = (std::mem::take(&mut self.locals), self.frame);
                    self.frame = 0;
                    let result = self.run(&program, host);
                    self.locals = saved.0;
                    self.frame = saved.1;
                    result?;
                }
            }
            Stmt::Set { key, value, .. } => {
                use robo_engine::symbolic::Notation;
                match &*key.name {
                    "angles" => host.output().printer.degrees = &*value.name == "deg",
                    "notation" => {
                        host.output().printer.notation = match &*value.name {
                            "ascii" => Notation::Ascii,
                            "latex" => Notation::Latex,
                            _ => Notation::Unicode,
                        }
                    }
                    _ => {}
                }
            }
            Stmt::Expr(e) => {
                let v = self.eval(e, host)?;
                let source = host.source_text(e.span);
                host.output().value(&source, &v);
                if top {
                    self.last = Some(v);
                }
            }
            Stmt::Exercise(def) => self.exercise(def, host)?,
            Stmt::Param { name, value, .. } => {
                let record = self.param(name, value, host)?;
                self.bind(&name.name, record.value.clone(), true);
                host.output().value(&format!("param {}", name.name), &record.value);
                if let Some(i) = self.grading.current {
                    self.grading.exercises[i].params.push(record);
                }
            }
            Stmt::Task(def) => {
                let record = self.task(def, host)?;
                host.output().value(&format!("task {}", def.id.name), &record.expected);
                if let Some(i) = self.grading.current {
                    self.grading.exercises[i].tasks.push(record);
                }
            }
            Stmt::Answer { id, value, span } => {
                let v = self.eval(value, host)?;
                host.output().value(&format!("answer {}", id.name), &v);
                self.grading.answers.push(crate::exercise::AnswerRecord { id: id.name.clone(), value: v, span: *span });
            }
            Stmt::StudentId { id, .. } => self.grading.id_line = Some(id.clone()),
        }
        Ok(())
    }

    fn exercise(&mut self, def: &ExerciseDef, host: &mut dyn Host) -> Flow<()> {
        if self.grading.answers_only {
            return Err(Diag::error(
                "robo::answer::exercise",
                "an answers file answers the exercise; it does not define one",
                def.title_span,
                "an exercise in an answers file",
            )
            .with_help("write `answer ID = value` lines; the exercise's robots and params are already in scope")
            .into());
        }
        self.grading.exercises.push(crate::exercise::ExerciseRecord { title: def.title.clone(), ..Default::default() });
        self.grading.current = Some(self.grading.exercises.len() - 1);
        let result = def.body.stmts.iter().try_for_each(|s| self.exec(s, host, true));
        self.grading.current = None;
        result
    }

    /// `param NAME = value`, drawing `choose(…)` for the student.
    fn param(&mut self, name: &Ident, value: &Expr, host: &mut dyn Host) -> Flow<crate::exercise::ParamRecord> {
        use crate::exercise::{literal_dim, pick, range_choices, ParamRecord};
        let ExprKind::Call { callee, args, .. } = &value.kind else {
            let v = self.eval(value, host)?;
            return Ok(ParamRecord { name: name.name.clone(), value: v, dim: literal_dim(value) });
        };
        if !matches!(&callee.kind, ExprKind::Name(n) if &**n == "choose") || self.lookup(&Rc::from("choose")).is_some()
        {
            let v = self.eval(value, host)?;
            return Ok(ParamRecord { name: name.name.clone(), value: v, dim: literal_dim(value) });
        }
        let bad = |span: Span, msg: String| -> Stop {
            Diag::error("robo::exercise::choose", msg, span, "here")
                .with_help("`choose(0.5m..1m, step: 0.1m)` or `choose([0.5m, 0.8m, 1m])`")
                .into()
        };
        let choices_arg = args
            .iter()
            .find(|a| a.name.is_none())
            .ok_or_else(|| bad(value.span, "`choose` needs the choices".into()))?;
        let step_arg = args.iter().find(|a| a.name.as_ref().is_some_and(|n| &*n.name == "step"));
        if let Some(other) = args.iter().find(|a| a.name.as_ref().is_some_and(|n| &*n.name != "step")) {
            return Err(bad(other.value.span, "`choose` takes the choices and `step:`".into()));
        }
        let dim = literal_dim(&choices_arg.value);
        let choices: Vec<Value> = match self.eval(&choices_arg.value, host)? {
            Value::Range(r) => {
                let [lo, hi] = *r;
                let Some(step_arg) = step_arg else {
                    return Err(bad(choices_arg.value.span, "a range of choices needs `step:`".into()));
                };
                let step = match self.eval(&step_arg.value, host)?.plain() {
                    Value::Num(x) => x,
                    other => {
                        return Err(bad(
                            step_arg.value.span,
                            format!("`step:` is a number, not {}", other.ty().phrase()),
                        ))
                    }
                };
                let numbers = range_choices(lo, hi, step).map_err(|m| bad(value.span, m))?;
                numbers
                    .into_iter()
                    .map(|x| if dim == Some(Dim::Angle) { Value::Angle(x) } else { Value::Num(x) })
                    .collect()
            }
            Value::List(items) => items.to_vec(),
            Value::Vector(v) => v.iter().map(|x| Value::Num(*x)).collect(),
            Value::Angles(v) => v.iter().map(|x| Value::Angle(*x)).collect(),
            other => {
                return Err(bad(
                    choices_arg.value.span,
                    format!("the choices are a range or a list, not {}", other.ty().phrase()),
                ))
            }
        };
        if choices.is_empty() {
            return Err(bad(choices_arg.value.span, "there is nothing to choose from".into()));
        }
        let title = self.grading.current.map(|i| self.grading.exercises[i].title.clone()).unwrap_or_default();
        let index = match &self.grading.student {
            Some(id) => pick(&title, id, &name.name, choices.len()),
            None => 0,
        };
        Ok(ParamRecord { name: name.name.clone(), value: choices[index].clone(), dim })
    }

    /// A task's expected value, points, tolerance and hints.
    fn task(&mut self, def: &Rc<TaskDef>, host: &mut dyn Host) -> Flow<crate::exercise::TaskRecord> {
        use crate::exercise::{comparable, literal_dim, TaskRecord, Tol, COMPARABLE};
        let number = |this: &mut Self, e: &Expr, what: &str, host: &mut dyn Host| -> Flow<f64> {
            match this.eval(e, host)?.plain() {
                Value::Num(x) if x.is_finite() && x > 0.0 => Ok(x),
                other => Err(Diag::error(
                    "robo::task::number",
                    format!("{what} is a positive number"),
                    e.span,
                    format!("this is {}", crate::value::Printer::default().format(&other, 0).replace('\n', "; ")),
                )
                .into()),
            }
        };
        let points = match &def.points {
            Some(e) => number(self, e, "`points`", host)?,
            None => 1.0,
        };
        let tol = match &def.tol {
            Some(e) => {
                let x = number(self, e, "`tol`", host)?;
                Tol::given(x, literal_dim(e))
            }
            None => Tol::default(),
        };
        let value_of = |this: &mut Self, e: &Expr, host: &mut dyn Host| -> Flow<Value> {
            let v = this.eval(e, host)?;
            if !comparable(&v) {
                return Err(Diag::error(
                    "robo::task::expected",
                    format!("a task cannot expect {}", v.ty().phrase()),
                    e.span,
                    format!("this is {}", v.ty().phrase()),
                )
                .with_help(format!("a task expects {COMPARABLE}"))
                .into());
            }
            Ok(v)
        };
        let expected = value_of(self, &def.expected, host)?;
        let mut hints = Vec::with_capacity(def.hints.len());
        for h in &def.hints {
            hints.push((h.text.clone(), value_of(self, &h.when, host)?));
        }
        Ok(TaskRecord { def: def.clone(), points, tol, expected, hints })
    }

    fn for_loop(&mut self, var: &Ident, iter: &Expr, body: &Block, host: &mut dyn Host) -> Flow<()> {
        let it = self.eval(iter, host)?;
        let mark = self.locals.len();
        self.locals.push((var.name.clone(), Value::Num(0.0)));
        let slot = self.locals.len() - 1;
        let head = var.span.to(iter.span);
        // Ok(true): go on; Ok(false): `break`
        let mut run = |this: &mut Self, v: Value| -> Flow<bool> {
            this.tick(head)?;
            this.locals[slot].1 = v;
            let inner = this.locals.len();
            let r = body.stmts.iter().try_for_each(|s| this.exec(s, host, false));
            this.locals.truncate(inner);
            match r {
                Ok(()) | Err(Stop::Continue(_)) => Ok(true),
                Err(Stop::Break(_)) => Ok(false),
                Err(e) => Err(e),
            }
        };
        let mut each = |this: &mut Self, items: &mut dyn Iterator<Item = Value>| -> Flow<()> {
            for v in items {
                if !run(this, v)? {
                    break;
                }
            }
            Ok(())
        };
        let result = match it {
            Value::Range(r) => {
                let [lo, hi] = *r;
                let mut x = lo;
                let mut numbers = std::iter::from_fn(|| {
                    let v = (x <= hi + 1e-9).then_some(Value::Num(x));
                    x += 1.0;
                    v
                });
                each(self, &mut numbers)
            }
            Value::Vector(v) => each(self, &mut v.iter().map(|x| Value::Num(*x))),
            Value::Angles(v) => each(self, &mut v.iter().map(|x| Value::Angle(*x))),
            Value::List(items) => each(self, &mut items.iter().cloned()),
            Value::Matrix(m) => {
                each(self, &mut (0..m.nrows()).map(|i| Value::vector(m.row(i).transpose().into_owned())))
            }
            other => Err(Diag::error(
                "robo::type::loop",
                format!("cannot loop over {}", other.ty().phrase()),
                iter.span,
                format!("this is {}", other.ty().phrase()),
            )
            .with_help("loop over a range `1..n`, a vector, a list or the rows of a matrix")
            .into()),
        };
        self.locals.truncate(mark);
        result
    }

    fn while_loop(&mut self, cond: &Expr, body: &Block, host: &mut dyn Host) -> Flow<()> {
        let head = cond.span;
        while self.condition(cond, host)? {
            self.tick(head)?;
            match self.block(body, host) {
                Ok(()) | Err(Stop::Continue(_)) => {}
                Err(Stop::Break(_)) => break,
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }

    fn condition(&mut self, cond: &Expr, host: &mut dyn Host) -> Flow<bool> {
        match self.eval(cond, host)? {
            Value::Bool(b) => Ok(b),
            other => Err(Diag::error(
                "robo::type::condition",
                format!("a condition must be true or false, found {}", other.ty().phrase()),
                cond.span,
                "not a bool",
            )
            .with_help("compare explicitly, e.g. `x != 0` or `norm(v) > 1e-9`")
            .into()),
        }
    }

    fn check(&mut self, expr: &Expr, span: Span, host: &mut dyn Host) -> Flow<()> {
        let failure = match &expr.kind {
            ExprKind::Approx { lhs, rhs, tol } => {
                let (a, b) = (self.eval(lhs, host)?, self.eval(rhs, host)?);
                let tol_value = self.tolerance(tol.as_deref(), host)?;
                let r = ops::approx(&a.clone().plain(), &b.clone().plain(), tol_value)
                    .map_err(|e| op_diag(e, expr.span))?;
                (!r.equal).then(|| {
                    let printer = host.output().printer;
                    // the difference of two angles is an angle
                    let diff = if a.is_angle() && b.is_angle() {
                        printer.format(&Value::Angle(r.difference), 0)
                    } else {
                        crate::value::format_number(r.difference)
                    };
                    Diag::error(
                        "robo::check::failed",
                        format!(
                            "check failed: the sides differ by {diff}{} (tol {})",
                            if r.place.is_empty() { String::new() } else { format!(" {}", r.place) },
                            crate::value::format_number(tol_value)
                        ),
                        lhs.span,
                        format!("this is {}", printer.format(&a, 0).replace('\n', "; ")),
                    )
                    .with_label(rhs.span, format!("expected {}", printer.format(&b, 0).replace('\n', "; ")))
                })
            }
            ExprKind::Binary { op, lhs, rhs, .. }
                if matches!(op, BinOp::Eq | BinOp::Ne | BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge) =>
            {
                let (a, b) = (self.eval(lhs, host)?, self.eval(rhs, host)?);
                let ok = ops::binary(*op, &a.clone().plain(), &b.clone().plain()).map_err(|e| op_diag(e, expr.span))?;
                (!matches!(ok, Value::Bool(true))).then(|| {
                    let printer = host.output().printer;
                    Diag::error(
                        "robo::check::failed",
                        format!("check failed: `{}` does not hold", op.symbol()),
                        lhs.span,
                        format!("this is {}", printer.format(&a, 0).replace('\n', "; ")),
                    )
                    .with_label(rhs.span, format!("this is {}", printer.format(&b, 0).replace('\n', "; ")))
                })
            }
            _ => match self.eval(expr, host)? {
                Value::Bool(true) => None,
                Value::Bool(false) => {
                    Some(Diag::error("robo::check::failed", "check failed", expr.span, "this is false"))
                }
                other => {
                    return Err(Diag::error(
                        "robo::type::condition",
                        format!("`check` needs a condition, found {}", other.ty().phrase()),
                        expr.span,
                        "not a bool",
                    )
                    .with_help("write `check a ≈ b tol 1e-9` or `check cond`")
                    .into())
                }
            },
        };
        match failure {
            None => self.checks.passed += 1,
            Some(d) => {
                self.checks.failed += 1;
                let _ = span;
                host.output().check_failed(&d);
            }
        }
        Ok(())
    }

    fn tolerance(&mut self, tol: Option<&Expr>, host: &mut dyn Host) -> Flow<f64> {
        let Some(t) = tol else {
            return Ok(DEFAULT_TOLERANCE);
        };
        match self.eval(t, host)?.plain() {
            Value::Num(x) if x >= 0.0 => Ok(x),
            other => Err(Diag::error(
                "robo::value::tolerance",
                "a tolerance is a number ≥ 0",
                t.span,
                format!("this is {}", crate::value::Printer::default().format(&other, 0)),
            )
            .into()),
        }
    }

    /// Evaluates an expression.
    ///
    /// Inlined into each caller: literals and names, the leaves of every expression, are read here, and
    /// the other kinds are one call away (each kind its own function, so that no frame is larger than its
    /// kind needs).
    #[inline(always)]
    pub fn eval(&mut self, expr: &Expr, host: &mut dyn Host) -> Flow<Value> {
        match &expr.kind {
            // an angle literal carries the angle tag at run time
            ExprKind::Num { value, dim } => {
                Ok(if *dim == Some(Dim::Angle) { Value::Angle(*value) } else { Value::Num(*value) })
            }
            ExprKind::Name(name) => self.name(name, &expr.memo, expr.span),
            ExprKind::Call { callee, args, .. } => self.call(callee, args, &expr.memo, expr.span, host),
            ExprKind::Binary { op, op_span, lhs, rhs } => self.binary(expr, op, op_span, lhs, rhs, host),
            ExprKind::Index { target, indices } => self.index(expr, target, indices, host),
            _ => self.eval_other(expr, host),
        }
    }

    /// `lhs op rhs`.
    #[inline(never)]
    fn binary(
        &mut self,
        expr: &Expr,
        op: &BinOp,
        op_span: &Span,
        lhs: &Expr,
        rhs: &Expr,
        host: &mut dyn Host,
    ) -> Flow<Value> {
        // `and` / `or` short-circuit
        if matches!(op, BinOp::And | BinOp::Or) {
            let a = self.eval(lhs, host)?;
            if let Value::Bool(x) = a {
                if (*op == BinOp::And && !x) || (*op == BinOp::Or && x) {
                    return Ok(Value::Bool(x));
                }
            }
            let b = self.eval(rhs, host)?;
            return ops::binary(*op, &a, &b).map_err(|e| op_diag(e, *op_span).into());
        }
        let a = self.eval(lhs, host)?;
        let b = self.eval(rhs, host)?;
        // plain numbers, the common case, without the operator table (a result that is not finite goes
        // through it for its diagnostic)
        if let (Value::Num(x), Value::Num(y)) = (&a, &b) {
            let r = match op {
                BinOp::Add => x + y,
                BinOp::Sub => x - y,
                BinOp::Mul => x * y,
                _ => f64::NAN,
            };
            if r.is_finite() {
                return Ok(Value::Num(r));
            }
        }
        if *op == BinOp::Mul {
            self.caps.check_size(ops::product_elements(&a, &b), *op_span)?;
        }
        let angle = ops::keeps_angle(*op, &a, &b);
        let (a, b) = (a.plain(), b.plain());
        let v = ops::binary(*op, &a, &b).map_err(|e| op_diag_sides(e, *op_span, lhs, &a, rhs, &b))?;
        finite(v.angle_if(angle), expr.span)
    }

    /// `target[indices]`.
    #[inline(never)]
    fn index(&mut self, expr: &Expr, target: &Expr, indices: &[IndexArg], host: &mut dyn Host) -> Flow<Value> {
        let t = match (&target.kind, indices) {
            (ExprKind::Field { target: inner, name }, [IndexArg::At(e)]) => {
                let t = self.eval(inner, host)?;
                if let (Value::Pose(p), [b'p' | b't']) = (&t, name.name.as_bytes()) {
                    let i = self.eval(e, host)?.plain();
                    return Ok(place::position_entry(p, &i, e.span)?);
                }
                let angle = matches!(t, Value::Angles(_));
                place::field(&t.plain(), name, inner.span)?.angle_if(angle)
            }
            _ => self.eval(target, host)?,
        };
        // one entry of a vector, the common case: read directly (anything else as below)
        if let (Value::Vector(v) | Value::Angles(v), [IndexArg::At(e)]) = (&t, indices) {
            let angle = matches!(t, Value::Angles(_));
            let i = self.eval(e, host)?.plain();
            if let Some(k) = place::entry(&i, v.len()) {
                return Ok(Value::Num(v[k]).angle_if(angle));
            }
            let r = place::index(&t.plain(), &[place::Index::At(i, e.span)], target.span, expr.span);
            return Ok(r?.angle_if(angle));
        }
        let mut idx = self.spare_indices.pop().unwrap_or_default();
        for i in indices {
            idx.push(match i {
                IndexArg::All(s) => place::Index::All(*s),
                IndexArg::At(e) => place::Index::At(self.eval(e, host)?.plain(), e.span),
                IndexArg::Slice(a, b) => {
                    place::Index::Slice(self.eval(a, host)?.plain(), self.eval(b, host)?.plain(), a.span.to(b.span))
                }
            });
        }
        // entries and slices of a vector of angles are angles
        let angle = matches!(t, Value::Angles(_));
        let r = place::index(&t.plain(), &idx, target.span, expr.span);
        idx.clear();
        self.spare_indices.push(idx);
        Ok(r?.angle_if(angle))
    }

    /// The kinds of expression `eval` leaves to a function of their own (their locals would make its frame
    /// large for every kind).
    #[inline(never)]
    fn eval_other(&mut self, expr: &Expr, host: &mut dyn Host) -> Flow<Value> {
        match &expr.kind {
            ExprKind::Bool(b) => Ok(Value::Bool(*b)),
            ExprKind::Str(s) => Ok(Value::Str(s.clone())),
            ExprKind::List(items) => {
                let mut values = Vec::with_capacity(items.len());
                for item in items {
                    values.push(self.eval(item, host)?);
                }
                let elements: f64 = values.iter().map(elements_of).sum();
                self.caps.check_size(elements, expr.span)?;
                // [30deg, 45deg] is a vector of angles; a bare 0 joins either
                let angles = values.iter().any(|v| matches!(v, Value::Angle(_)))
                    && values.iter().all(|v| matches!(v, Value::Angle(_) | Value::Num(0.0)));
                let values = values.into_iter().map(Value::plain).collect();
                Ok(place::list_value(values, items)?.angle_if(angles))
            }
            ExprKind::Unary { op, expr: inner } => {
                let v = self.eval(inner, host)?;
                let angle = v.is_angle() && *op == UnOp::Neg;
                Ok(ops::unary(*op, &v.plain()).map_err(|e| op_diag(e, expr.span))?.angle_if(angle))
            }
            ExprKind::Approx { lhs, rhs, tol } => {
                let (a, b) = (self.eval(lhs, host)?.plain(), self.eval(rhs, host)?.plain());
                let t = self.tolerance(tol.as_deref(), host)?;
                let r = ops::approx(&a, &b, t).map_err(|e| op_diag(e, expr.span))?;
                Ok(Value::Bool(r.equal))
            }
            ExprKind::Range { lo, hi } => {
                let (a, b) = (self.eval(lo, host)?.plain(), self.eval(hi, host)?.plain());
                match (a, b) {
                    (Value::Num(x), Value::Num(y)) => Ok(Value::Range(Rc::new([x, y]))),
                    (a, b) => Err(Diag::error(
                        "robo::type::range",
                        format!("a range `lo..hi` needs numbers, found {} and {}", a.ty().phrase(), b.ty().phrase()),
                        expr.span,
                        "",
                    )
                    .into()),
                }
            }
            ExprKind::Num { .. }
            | ExprKind::Name(_)
            | ExprKind::Call { .. }
            | ExprKind::Binary { .. }
            | ExprKind::Index { .. } => self.eval(expr, host),
            ExprKind::Field { target, name } => {
                let t = self.eval(target, host)?;
                let angle = matches!(t, Value::Angles(_));
                Ok(place::field(&t.plain(), name, target.span)?.angle_if(angle))
            }
            ExprKind::Transpose(inner) => {
                let v = self.eval(inner, host)?.plain();
                ops::transpose(&v).map_err(|e| op_diag(e, expr.span).into())
            }
            ExprKind::If { cond, then, otherwise } => {
                if self.condition(cond, host)? {
                    self.value_block(then, host)
                } else {
                    self.eval(otherwise, host)
                }
            }
            ExprKind::Block(b) => self.value_block(b, host),
        }
    }

    fn value_block(&mut self, b: &ValueBlock, host: &mut dyn Host) -> Flow<Value> {
        let mark = self.locals.len();
        let r = (|| {
            for s in &b.stmts {
                self.exec(s, host, false)?;
            }
            self.eval(&b.value, host)
        })();
        self.locals.truncate(mark);
        r
    }

    #[inline(always)]
    fn name(&self, name: &Rc<str>, memo: &Memo, span: Span) -> Flow<Value> {
        if let Some(v) = self.lookup_memo(name, memo) {
            return Ok(v.clone());
        }
        self.name_unbound(name, span)
    }

    /// A name that is no variable: a constant, a builtin as a value, or an error.
    #[inline(never)]
    fn name_unbound(&self, name: &Rc<str>, span: Span) -> Flow<Value> {
        if let Some(c) = builtins::constant(name) {
            return Ok(Value::Num(c));
        }
        if let Some(b) = builtins::lookup(name) {
            return Ok(Value::Builtin(Rc::new(builtins::id(b))));
        }
        Err(Diag::error("robo::name::unknown", format!("unknown name `{name}`"), span, "not defined").into())
    }

    #[inline(never)]
    fn call(&mut self, callee: &Expr, args: &[Arg], memo: &Memo, span: Span, host: &mut dyn Host) -> Flow<Value> {
        let f = match &callee.kind {
            ExprKind::Name(n) => match self.lookup_memo(n, &callee.memo) {
                Some(v) => v.clone(),
                None => match builtin_memo(n, memo) {
                    Some((b, index)) => {
                        if let Some(fast) = builtins::fast(index) {
                            let positional = args.len() <= MAX_FAST_ARGS && args.iter().all(|a| a.name.is_none());
                            if args.iter().all(|a| matches!(a.value.kind, ExprKind::Name(_))) {
                                if let Some(v) = self.call_fast(b, fast, args) {
                                    return Ok(v);
                                }
                            } else if positional {
                                return self.call_fast_owned(b, fast, args, memo, span, host);
                            }
                        }
                        return self.call_builtin(b, args, Some(memo), span, host);
                    }
                    None => self.name(n, &callee.memo, callee.span)?,
                },
            },
            _ => self.eval(callee, host)?,
        };
        match f {
            Value::Builtin(b) => self.call_builtin(builtins::get(*b), args, None, span, host),
            Value::Func(def) => self.call_user(&def, args, span, host),
            Value::Sim(s) => {
                let [Arg { name: None, value }] = args else {
                    return Err(Diag::error("robo::call::arity", "a simulation takes one time: s(t)", span, "").into());
                };
                match self.eval(value, host)?.plain() {
                    Value::Num(t) => Ok(s.joints(nalgebra::DVector::from_vec(s.at(t, &s.record.q)))),
                    other => Err(Diag::error(
                        "robo::type::argument",
                        format!("a simulation is called with a time, found {}", other.ty().phrase()),
                        value.span,
                        "not a time",
                    )
                    .into()),
                }
            }
            Value::Trajectory(m) => {
                let t = self.time_arg(args, span, "a trajectory", host)?;
                let v = m.at(t, None, span)?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(not_finite_move(callee.span, t).into())
                }
            }
            Value::Method(m, which) => {
                let t = self.time_arg(args, span, "a trajectory's method", host)?;
                let v = m.at(t, Some(which), span)?;
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(not_finite_move(callee.span, t).into())
                }
            }
            other => Err(Diag::error(
                "robo::type::not_callable",
                format!("{} cannot be called", other.ty().phrase()),
                callee.span,
                format!("this is {}", other.ty().phrase()),
            )
            .with_help(other.ty().call_help())
            .into()),
        }
    }

    /// The one time argument of `m(t)` or `m.velocity(t)`.
    fn time_arg(&mut self, args: &[Arg], span: Span, what: &str, host: &mut dyn Host) -> Flow<f64> {
        let [Arg { name: None, value }] = args else {
            return Err(Diag::error("robo::call::arity", format!("{what} takes one time: m(t)"), span, "")
                .with_help("for example m(0.5s)")
                .into());
        };
        match self.eval(value, host)?.plain() {
            Value::Num(t) => Ok(t),
            other => Err(Diag::error(
                "robo::type::argument",
                format!("{what} is called with a time, found {}", other.ty().phrase()),
                value.span,
                "not a time",
            )
            .into()),
        }
    }

    /// The folder of a source file, cached (builtins get it with every call).
    /// One evaluation step (a loop iteration or a function call) at `span`. Steps are prepaid from the
    /// run's budget in chunks of up to 1024, so the budget's clock and interrupt flag are read once a chunk
    /// and a step limit is met exactly.
    #[inline]
    fn tick(&mut self, span: Span) -> Flow<()> {
        if self.fuel > 0 {
            self.fuel -= 1;
            return Ok(());
        }
        self.refuel(span)
    }

    #[cold]
    fn refuel(&mut self, span: Span) -> Flow<()> {
        let budget = &self.caps.budget;
        let chunk = budget.remaining_steps().clamp(1, 1024);
        budget.spend(chunk).map_err(|e| crate::caps::limit_diag(e, span))?;
        self.fuel = chunk - 1;
        Ok(())
    }

    /// Starts a run: the next step draws a fresh chunk from the (new) budget.
    pub fn start_run(&mut self, caps: Rc<Caps>) {
        self.caps = caps;
        self.fuel = 0;
    }

    fn dir_of(&mut self, file: u32, host: &dyn Host) -> Option<Rc<std::path::Path>> {
        if let Some((f, d)) = &self.dir_cache {
            if *f == file {
                return d.clone();
            }
        }
        let d: Option<Rc<std::path::Path>> = host.file_dir(file).map(|p| Rc::from(p.as_path()));
        self.dir_cache = Some((file, d.clone()));
        d
    }

    fn call_user(&mut self, def: &Rc<FnDef>, args: &[Arg], span: Span, host: &mut dyn Host) -> Flow<Value> {
        if let Some(kw) = args.iter().find_map(|a| a.name.as_ref()) {
            return Err(Diag::error(
                "robo::call::keyword",
                format!("`{}` takes positional arguments only", def.name.name),
                kw.span,
                "keyword",
            )
            .into());
        }
        if args.len() != def.params.len() {
            return Err(Diag::error(
                "robo::call::arity",
                format!(
                    "`{}` takes {} argument{}, got {}",
                    def.name.name,
                    def.params.len(),
                    if def.params.len() == 1 { "" } else { "s" },
                    args.len()
                ),
                span,
                "",
            )
            .into());
        }
        let mut values = Vec::with_capacity(args.len());
        for a in args {
            values.push(self.eval(&a.value, host)?);
        }
        self.call_user_values(def, values, span, host)
    }

    /// Calls a user function with evaluated arguments (arity checked by the caller).
    fn call_user_values(
        &mut self,
        def: &Rc<FnDef>,
        values: Vec<Value>,
        span: Span,
        host: &mut dyn Host,
    ) -> Flow<Value> {
        self.tick(span)?;
        let used = self.stack_base.saturating_sub(stack_position());
        if self.depth >= MAX_CALL_DEPTH || used > self.stack_budget {
            return Err(Diag::error(
                "robo::call::depth",
                "calls nest too deep".to_string(),
                span,
                "while calling this",
            )
            .with_help("a recursive function needs a case that returns without calling itself")
            .into());
        }
        let saved_frame = self.frame;
        let mark = self.locals.len();
        self.frame = mark;
        for (p, v) in def.params.iter().zip(values) {
            self.locals.push((p.name.clone(), v));
        }
        self.depth += 1;
        let r = self.eval(&def.body, host).map_err(Stop::outside_loop);
        self.depth -= 1;
        self.locals.truncate(mark);
        self.frame = saved_frame;
        r
    }

    /// Calls a function value with evaluated arguments: what builtins use to call back into the script
    /// (a torque or reference given as a function).
    pub fn apply(&mut self, f: &Value, values: Vec<Value>, span: Span, host: &mut dyn Host) -> Result<Value, Diag> {
        match f {
            Value::Func(def) => {
                if values.len() != def.params.len() {
                    return Err(Diag::error(
                        "robo::call::arity",
                        format!(
                            "`{}` is called with {} arguments but takes {}",
                            def.name.name,
                            values.len(),
                            def.params.len()
                        ),
                        span,
                        "",
                    )
                    .with_help(format!(
                        "define it as `fn {}({})`",
                        def.name.name,
                        ["t", "q", "qd"][..values.len().min(3)].join(", ")
                    )));
                }
                self.call_user_values(def, values, span, host).map(Value::plain).map_err(|e| match e {
                    Stop::Error(d) => *d,
                    Stop::Closed => Diag::error("robo::io::closed", "the output was closed", span, ""),
                    Stop::Break(s) | Stop::Continue(s) => {
                        Diag::error("robo::loop::outside", "`break` and `continue` stand inside a loop", s, "here")
                    }
                })
            }
            other => Err(Diag::error(
                "robo::type::not_callable",
                format!("{} cannot be called here", other.ty().phrase()),
                span,
                "not a fn",
            )
            .with_help("give a function defined with `fn`")),
        }
    }

    /// Calls builtin `b` through its fast entry `fast` when every argument is a bound name given by position:
    /// the arguments are borrowed where they are bound, no [`Call`] is built. `None` when that does not
    /// apply (another kind of argument, or the entry did not decide, or the result is not finite): the
    /// call then takes the general path, which reads the names again (reading has no effects) and gives
    /// the diagnostics.
    #[inline]
    fn call_fast(&self, b: &'static Builtin, fast: builtins::FastFn, args: &[Arg]) -> Option<Value> {
        if args.len() > MAX_FAST_ARGS {
            return None;
        }
        let unset = Value::Bool(false);
        let mut values = [&unset; MAX_FAST_ARGS];
        for (v, a) in values.iter_mut().zip(args) {
            let (None, ExprKind::Name(n)) = (&a.name, &a.value.kind) else { return None };
            *v = self.lookup_memo(n, &a.value.memo)?;
        }
        fast_result(b, fast, &values[..args.len()])
    }

    /// [`Interp::call_fast`] for arguments that are not all names (`sin(2 * t)`, `fk(r, q + dq)`): they are
    /// evaluated once, in order, and lent to the fast entry. When it does not decide, the general path
    /// takes these same values (an argument is never evaluated twice).
    fn call_fast_owned(
        &mut self,
        b: &'static Builtin,
        fast: builtins::FastFn,
        args: &[Arg],
        memo: &Memo,
        span: Span,
        host: &mut dyn Host,
    ) -> Flow<Value> {
        self.with_values(|this, values| {
            let mut angle_args = false;
            for a in args {
                let v = this.eval(&a.value, host)?;
                angle_args |= v.is_angle();
                values.push(v);
            }
            if values.len() <= MAX_FAST_ARGS {
                let unset = Value::Bool(false);
                let mut refs = [&unset; MAX_FAST_ARGS];
                refs.iter_mut().zip(values.iter()).for_each(|(r, v)| *r = v);
                if let Some(v) = fast_result(b, fast, &refs[..values.len()]) {
                    return Ok(v);
                }
            }
            // builtins compute with plain numbers; the result is tagged by the builtin's entry
            for v in values.iter_mut() {
                *v = std::mem::replace(v, Value::Bool(false)).plain();
            }
            this.with_params(|this, params| {
                this.choose_form(b, args, Some(memo), span, host, params, values, angle_args)
            })
        })
    }

    /// Calls builtin `b` with the arguments of a call site (`memo` is the site's memo, when it has one).
    fn call_builtin(
        &mut self,
        b: &'static Builtin,
        args: &[Arg],
        memo: Option<&Memo>,
        span: Span,
        host: &mut dyn Host,
    ) -> Flow<Value> {
        self.with_params(|this, params| this.call_builtin_with(b, args, memo, span, host, params))
    }

    /// Runs `f` with a reused, empty buffer of values (so that a call allocates none).
    #[inline]
    fn with_values<R>(&mut self, f: impl FnOnce(&mut Self, &mut Vec<Value>) -> R) -> R {
        let mut values = self.spare_values.pop().unwrap_or_default();
        let r = f(self, &mut values);
        values.clear();
        self.spare_values.push(values);
        r
    }

    /// Runs `f` with a reused, empty buffer of a builtin's parameters.
    #[inline]
    fn with_params<R>(&mut self, f: impl FnOnce(&mut Self, &mut Vec<Option<(Value, Span)>>) -> R) -> R {
        let mut params = self.spare_args.pop().unwrap_or_default();
        let r = f(self, &mut params);
        params.clear();
        self.spare_args.push(params);
        r
    }

    /// [`Interp::call_builtin`] with an empty buffer for the parameters.
    ///
    /// A call site remembers the form its last argument types chose and the parameter slot of each argument
    /// (the form depends only on the types: arity and keywords are fixed at a call site). When that form
    /// takes no variadic or keyword parameters, the arguments are evaluated straight into their slots; if
    /// their types differ from the remembered ones, they go back in order and the form is chosen again.
    fn call_builtin_with(
        &mut self,
        b: &'static Builtin,
        args: &[Arg],
        memo: Option<&Memo>,
        span: Span,
        host: &mut dyn Host,
        params: &mut Vec<Option<(Value, Span)>>,
    ) -> Flow<Value> {
        let mut angle_args = false;
        if let Some((f, packed)) = memo.map(|m| (m.form.get(), m.slots.get())).filter(|(f, _)| f & FORM_PLAIN != 0) {
            let form = (f >> 48) as usize & 0xff;
            params.extend((0..b.forms[form].len()).map(|_| None));
            let mut signature = 1 << 63;
            for (i, a) in args.iter().enumerate() {
                let v = self.eval(&a.value, host)?;
                angle_args |= v.is_angle();
                let v = v.plain();
                signature |= (v.ty() as u64) << (6 * i);
                params[(packed >> (8 * i)) as usize & 0xff] = Some((v, arg_span(a)));
            }
            if f & FORM_SIGNATURE == signature {
                return self.call_form(b, span, host, params, Vec::new(), Vec::new(), angle_args, form);
            }
            // other types than last time: the values in argument order, for choosing the form again
            return self.with_values(|this, values| {
                let slot = |i: usize| (packed >> (8 * i)) as usize & 0xff;
                values.extend((0..args.len()).filter_map(|i| params[slot(i)].take()).map(|p| p.0));
                params.clear();
                this.choose_form(b, args, memo, span, host, params, values, angle_args)
            });
        }
        self.with_values(|this, values| {
            for a in args {
                // builtins compute with plain numbers; the result is tagged by the builtin's entry below
                let v = this.eval(&a.value, host)?;
                angle_args |= v.is_angle();
                values.push(v.plain());
            }
            this.choose_form(b, args, memo, span, host, params, values, angle_args)
        })
    }

    /// Chooses the form of builtin `b` for the argument `values` (remembered in the call site's `memo`), sorts
    /// them into its parameters and calls it.
    #[allow(clippy::too_many_arguments)]
    fn choose_form(
        &mut self,
        b: &'static Builtin,
        args: &[Arg],
        memo: Option<&Memo>,
        span: Span,
        host: &mut dyn Host,
        params: &mut Vec<Option<(Value, Span)>>,
        values: &mut Vec<Value>,
        angle_args: bool,
    ) -> Flow<Value> {
        let kw = |i: usize| args[i].name.as_ref().map(|n| &*n.name);
        let (form, slots) = match args::select_typed(b, args.len(), &kw, &|i| Some(values[i].ty())) {
            args::Selection::Form(form, slots) => (form, slots),
            args::Selection::Type { form, arg, param } => {
                return Err(args::type_error_diag(b, form, param, values[arg].ty(), arg_span(&args[arg])).into())
            }
            args::Selection::Args(e) => {
                let spans: Vec<Span> = args.iter().map(arg_span).collect();
                let kws: Vec<Option<&str>> = (0..args.len()).map(kw).collect();
                return Err(args::arg_error_diag(b, &e, span, &spans, &kws).into());
            }
        };
        let signature = type_signature(values);
        let params_of = &b.forms[form];
        params.resize_with(params_of.len(), || None);
        let mut rest = Vec::new();
        let mut named = Vec::new();
        let mut plain = true;
        for ((v, a), &slot) in values.drain(..).zip(args).zip(&slots) {
            if let (true, Some(n)) = (params_of[slot].keywords, &a.name) {
                named.push((n.name.clone(), v, arg_span(a)));
                plain = false;
            } else if params_of[slot].variadic {
                rest.push((v, arg_span(a)));
                plain = false;
            } else {
                params[slot] = Some((v, arg_span(a)));
            }
        }
        if let (Some(m), true, Some(sig), Some(packed), true) = (memo, plain, signature, pack_slots(&slots), form < 256)
        {
            m.form.set(sig | FORM_PLAIN | (form as u64) << 48);
            m.slots.set(packed);
        }
        self.call_form(b, span, host, params, rest, named, angle_args, form)
    }

    /// Calls builtin `b` in form `form` with its parameters filled in.
    #[allow(clippy::too_many_arguments)]
    fn call_form(
        &mut self,
        b: &'static Builtin,
        span: Span,
        host: &mut dyn Host,
        params: &mut Vec<Option<(Value, Span)>>,
        rest: Vec<(Value, Span)>,
        named: Vec<(Rc<str>, Value, Span)>,
        angle_args: bool,
        form: usize,
    ) -> Flow<Value> {
        let mut warnings = Vec::new();
        let dir = self.dir_of(span.file, host);
        let caps = self.caps.clone();
        let mut apply = |f: &Value, values: Vec<Value>, sp: Span| self.apply(f, values, sp, &mut *host);
        let mut call = Call {
            builtin: b,
            span,
            form,
            args: std::mem::take(params),
            rest,
            named,
            warnings: &mut warnings,
            dir,
            caps,
            apply: Some(&mut apply),
        };
        let result = (b.func)(&mut call);
        *params = std::mem::take(&mut call.args);
        let (rest, named) = (call.rest, call.named);
        for w in warnings {
            host.output().warning(&w);
        }
        let angle = angle_result(b, angle_args);
        let v = result?.angle_if(angle);
        if v.is_finite() {
            return Ok(v);
        }
        // the inputs are still here: their magnitudes name the one that made the result overflow
        let inputs = params.iter().flatten().map(|(v, s)| (v, *s));
        let inputs = inputs.chain(rest.iter().map(|(v, s)| (v, *s))).chain(named.iter().map(|(_, v, s)| (v, *s)));
        let magnitudes: Vec<(Span, f64, f64)> = inputs
            .map(|(v, s)| {
                let (big, small) = magnitudes(v);
                (s, big, small)
            })
            .collect();
        Err(not_finite_call(b.name, span, &magnitudes).into())
    }
}

/// The most arguments a fast entry is tried with.
const MAX_FAST_ARGS: usize = 3;

/// What builtin `b`'s fast entry gives for `values`, tagged as the builtin's entry says; `None` when it does
/// not decide or the result is not finite (the general path then reports it).
#[inline]
fn fast_result(b: &Builtin, fast: builtins::FastFn, values: &[&Value]) -> Option<Value> {
    let v = fast(values)?.angle_if(angle_result(b, values.iter().any(|v| v.is_angle())));
    v.is_finite().then_some(v)
}

/// Whether builtin `b`'s result is tagged as an angle (given whether an argument was one).
fn angle_result(b: &Builtin, angle_args: bool) -> bool {
    b.returns.angle || (b.returns.keeps_angle && angle_args)
}

/// The span of a call's argument, its keyword included.
fn arg_span(a: &Arg) -> Span {
    a.name.as_ref().map(|n| n.span.to(a.value.span)).unwrap_or(a.value.span)
}

/// The builtin a call's callee `name` names, remembered in the call's memo (`Memo::at`: its index + 1,
/// or `u64::MAX` for none).
#[inline]
fn builtin_memo(name: &str, memo: &Memo) -> Option<(&'static Builtin, usize)> {
    match memo.at.get() {
        0 => {
            let b = builtins::lookup(name);
            let index = b.map(|b| builtins::id(b).index as usize);
            memo.at.set(index.map_or(u64::MAX, |i| i as u64 + 1));
            b.zip(index)
        }
        u64::MAX => None,
        i => Some((builtins::all()[(i - 1) as usize], (i - 1) as usize)),
    }
}

/// A call's memo of its form (`Memo::form`): bit 63 set, [`FORM_PLAIN`], the form in bits 48–55, six bits of
/// type per argument below.
const FORM_SIGNATURE: u64 = (1 << 63) | ((1 << 48) - 1);

/// Set in a call's memo when its form was chosen (and its arguments fill plain parameters, none variadic or
/// keywords): only then is the memo read.
const FORM_PLAIN: u64 = 1 << 56;

// six bits hold every type (`Complex` is the last)
const _: () = assert!((crate::value::Type::Complex as u64) < 64);

/// The argument types as one number (at most eight arguments), for [`Memo::form`].
fn type_signature(values: &[Value]) -> Option<u64> {
    if values.len() > 8 {
        return None;
    }
    Some(values.iter().enumerate().fold(1 << 63, |sig, (i, v)| sig | (v.ty() as u64) << (6 * i)))
}

/// Parameter slots as one number, eight bits each (at most eight arguments and 256 parameters).
fn pack_slots(slots: &[usize]) -> Option<u64> {
    if slots.len() > 8 || slots.iter().any(|s| *s > 0xff) {
        return None;
    }
    Some(slots.iter().enumerate().fold(0, |p, (i, s)| p | (*s as u64) << (8 * i)))
}

/// The numbers a value holds (for the size cap of list literals).
fn elements_of(v: &Value) -> f64 {
    match v {
        Value::Vector(v) | Value::Angles(v) => v.len() as f64,
        Value::Matrix(m) => m.len() as f64,
        Value::List(items) => items.iter().map(elements_of).sum(),
        _ => 1.0,
    }
}

/// The tolerance of `a ≈ b` without `tol`.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// The largest magnitude and the smallest non-zero magnitude of the numbers in a value.
fn magnitudes(v: &Value) -> (f64, f64) {
    let mut big = 0.0f64;
    let mut small = f64::INFINITY;
    let mut see = |x: f64| {
        let a = x.abs();
        big = big.max(a);
        if a > 0.0 {
            small = small.min(a);
        }
    };
    fn walk(v: &Value, see: &mut dyn FnMut(f64)) {
        match v {
            Value::Num(x) | Value::Angle(x) => see(*x),
            Value::Vector(x) | Value::Angles(x) => x.iter().for_each(|x| see(*x)),
            Value::Quat(q) => q.coords.iter().for_each(|x| see(*x)),
            Value::List(items) => items.iter().for_each(|i| walk(i, see)),
            Value::Range(r) => r.iter().for_each(|x| see(*x)),
            other => {
                if let Some(m) = other.as_dmatrix() {
                    m.iter().for_each(|x| see(*x))
                }
            }
        }
    }
    walk(v, &mut see);
    (big, small)
}

/// A builtin returned a value that is not finite: the error names the input that made it so (the one with
/// the most extreme magnitude).
fn not_finite_call(name: &str, span: Span, inputs: &[(Span, f64, f64)]) -> Diag {
    let message = format!("`{name}` gives a result that is not a finite number for these inputs");
    let help = "keep the inputs within about 1e-150..1e150 (other units help), or look for a division by a tiny number";
    // the input farthest from 1 on a log scale
    let score = |&(_, big, small): &(Span, f64, f64)| -> f64 {
        let up = if big > 0.0 { big.log10() } else { 0.0 };
        let down = if small.is_finite() { -small.log10() } else { 0.0 };
        up.max(down)
    };
    match inputs.iter().max_by(|a, b| score(a).total_cmp(&score(b))).filter(|w| score(w) > 100.0) {
        Some(&(at, big, small)) => {
            let label = if big.log10() >= -small.log10() {
                format!("holds {}: numbers this large overflow", crate::value::format_number(big))
            } else {
                format!("holds {}: dividing by numbers this small overflows", crate::value::format_number(small))
            };
            Diag::error("robo::math::not_finite", message, at, label).with_help(help)
        }
        None => Diag::error("robo::math::not_finite", message, span, "not finite").with_help(help),
    }
}

/// Evaluating a move gave a value that is not finite.
fn not_finite_move(callee: Span, t: f64) -> Diag {
    Diag::error(
        "robo::math::not_finite",
        format!("this move gives a value that is not a finite number at t = {}", crate::value::format_number(t)),
        callee,
        "this move",
    )
    .with_help(
        "its start, goal or limits are too large or too small to compute with: keep them within about 1e-150..1e150",
    )
}

#[inline]
fn finite(v: Value, span: Span) -> Flow<Value> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(not_finite(span))
    }
}

#[cold]
#[inline(never)]
fn not_finite(span: Span) -> Stop {
    Stop::from(
        Diag::error("robo::math::not_finite", "the result is not a finite number", span, "gives NaN or infinity")
            .with_help("look for a division by a tiny number or an overflow"),
    )
}

fn op_diag(e: ops::OpError, span: Span) -> Diag {
    let d = Diag::error(e.code, e.message, span, "");
    match e.help {
        Some(h) => d.with_help(h),
        None => d,
    }
}

fn op_diag_sides(e: ops::OpError, op_span: Span, lhs: &Expr, a: &Value, rhs: &Expr, b: &Value) -> Stop {
    if e.code == "robo::math::division_by_zero" && matches!(b, Value::Num(y) if *y == 0.0) {
        // point at the zero, the operand that is wrong
        let mut d = Diag::error(e.code, e.message, rhs.span, "this is 0");
        d.help = e.help.or_else(|| Some("the divisor must not be 0".to_string()));
        return d.into();
    }
    let mut d =
        Diag::error(e.code, e.message, op_span, "").with_label(lhs.span, describe(a)).with_label(rhs.span, describe(b));
    d.help = e.help;
    d.into()
}

fn describe(v: &Value) -> String {
    match v {
        Value::Vector(x) => format!("a vector of {}", x.len()),
        Value::Matrix(m) => format!("a {}×{} matrix", m.nrows(), m.ncols()),
        other => other.ty().phrase(),
    }
}
