//! The check pass: before anything runs, finds unknown names, wrong arity, unknown keywords, type errors it
//! can see and unit kinds that do not fit, and reports them all together.

mod robot;

use std::rc::Rc;

use crate::builtins::{self, args};
use crate::diag::{did_you_mean, Diag};
use crate::syntax::units::Dim;
use crate::syntax::*;
use crate::value::Type;

/// What the checker knows about a name.
#[derive(Clone, Debug, Default)]
struct Info {
    ty: Option<Type>,
    dim: Option<Dim>,
    /// For user functions: the number of parameters.
    arity: Option<usize>,
    /// For user functions: the parameter list as written.
    params: Option<String>,
    /// For robots: the names of their configurations.
    configs: Option<Rc<Vec<String>>>,
    /// For robots from a DH table: whether every joint is revolute (joint vectors are then angles).
    revolute: Option<bool>,
}

/// What the checker knows about an expression.
#[derive(Clone, Copy, Debug, Default)]
struct ExprInfo {
    ty: Option<Type>,
    dim: Option<Dim>,
}

impl ExprInfo {
    fn ty(ty: Type) -> Self {
        ExprInfo { ty: Some(ty), dim: None }
    }
}

/// Loads the file of a `use` statement for the checker.
pub trait Loader {
    /// The program behind `use "path"` at `span`; `Ok(None)` if it was loaded before.
    fn load(&mut self, path: &str, span: Span) -> Result<Option<Rc<Program>>, Diag>;
}

/// Settings that `set` accepts: key, values.
pub const SETTINGS: &[(&str, &[&str])] = &[("angles", &["deg", "rad"]), ("notation", &["unicode", "ascii", "latex"])];

/// The keywords of the language (for completion and suggestions).
pub const KEYWORDS: &[&str] = &[
    "let", "fn", "for", "in", "if", "else", "print", "check", "tol", "use", "set", "true", "false", "and", "or", "not",
    "while", "break", "continue",
];

/// The checker's state; kept between REPL lines.
#[derive(Clone, Default)]
pub struct Checker {
    globals: Vec<(Rc<str>, Info)>,
    scopes: Vec<Vec<(Rc<str>, Info)>>,
    /// Errors found.
    pub errors: Vec<Diag>,
    /// Warnings found.
    pub warnings: Vec<Diag>,
    /// Loops around the statement being checked (in the current function), for `break` and `continue`.
    loops: usize,
    /// The task ids of the exercise being checked (`Some` inside `exercise { … }`).
    exercise: Option<Vec<Rc<str>>>,
    /// The tasks an answers file may answer (set when grading: `answer` to another id is an error).
    pub known_tasks: Option<Vec<String>>,
}

/// The loader of statements inside blocks, where `use` is an error before anything is loaded.
struct NoLoader;

impl Loader for NoLoader {
    fn load(&mut self, _path: &str, span: Span) -> Result<Option<Rc<Program>>, Diag> {
        Err(Diag::error("robo::use::nested", "`use` stands at the top level of a script", span, "inside a block"))
    }
}

impl Checker {
    /// Checks a program's statements at the top level.
    pub fn check_program(&mut self, program: &Program, loader: &mut dyn Loader) {
        for stmt in &program.stmts {
            self.stmt(stmt, loader, true);
        }
    }

    /// Declares a top-level name whose value is bound outside a script (the REPL's `ans`): known to exist,
    /// of no static type.
    pub fn declare_global(&mut self, name: &str) {
        let name: Rc<str> = Rc::from(name);
        if !self.globals.iter().any(|(n, _)| *n == name) {
            self.globals.push((name, Info::default()));
        }
    }

    /// Forgets a top-level name.
    pub fn remove_global(&mut self, name: &str) {
        self.globals.retain(|(n, _)| &**n != name);
    }

    /// Names bound at the top level.
    pub fn global_names(&self) -> Vec<String> {
        self.globals.iter().map(|(n, _)| n.to_string()).collect()
    }

    fn lookup(&self, name: &str) -> Option<&Info> {
        for scope in self.scopes.iter().rev() {
            if let Some((_, info)) = scope.iter().rev().find(|(n, _)| &**n == name) {
                return Some(info);
            }
        }
        self.globals.iter().rev().find(|(n, _)| &**n == name).map(|(_, i)| i)
    }

    fn define(&mut self, name: &Rc<str>, info: Info) {
        match self.scopes.last_mut() {
            Some(scope) => scope.push((name.clone(), info)),
            None => {
                if let Some(slot) = self.globals.iter_mut().find(|(n, _)| n == name) {
                    slot.1 = info;
                } else {
                    self.globals.push((name.clone(), info));
                }
            }
        }
    }

    fn error(&mut self, d: Diag) {
        self.errors.push(d);
    }

    fn block(&mut self, block: &Block, loader: &mut dyn Loader) {
        self.scopes.push(Vec::new());
        for s in &block.stmts {
            self.stmt(s, loader, false);
        }
        self.scopes.pop();
    }

    fn stmt(&mut self, stmt: &Stmt, loader: &mut dyn Loader, top: bool) {
        match stmt {
            Stmt::Let { name, value, .. } => {
                let info = self.expr(value);
                let revolute = self.moves_revolute_robot(value);
                self.define(
                    &name.name,
                    Info { ty: info.ty, dim: info.dim, arity: None, params: None, configs: None, revolute },
                );
            }
            Stmt::Assign { name, value, .. } => {
                let info = self.expr(value);
                if self.lookup(&name.name).is_none() {
                    self.error(
                        Diag::error(
                            "robo::name::unbound",
                            format!("`{}` is not bound", name.name),
                            name.span,
                            "assigned here",
                        )
                        .with_help(format!("bind it first with `let {} = …`", name.name)),
                    );
                    self.define(
                        &name.name,
                        Info { ty: info.ty, dim: info.dim, arity: None, params: None, configs: None, revolute: None },
                    );
                } else {
                    // the type may change on assignment; forget what was known
                    let merged = Info { ty: None, dim: None, arity: None, params: None, configs: None, revolute: None };
                    self.assign_info(&name.name, merged);
                }
            }
            Stmt::Fn(def) => {
                if !top {
                    self.error(Diag::error(
                        "robo::fn::nested",
                        "functions are defined at the top level of a script",
                        def.name.span,
                        "inside a block",
                    ));
                }
                let mut seen: Vec<&str> = Vec::new();
                for p in &def.params {
                    if seen.contains(&&*p.name) {
                        self.error(Diag::error(
                            "robo::fn::duplicate_param",
                            format!("parameter `{}` appears twice", p.name),
                            p.span,
                            "again",
                        ));
                    }
                    seen.push(&p.name);
                }
                let params = def.params.iter().map(|p| p.name.to_string()).collect::<Vec<_>>().join(", ");
                self.define(
                    &def.name.name,
                    Info {
                        ty: Some(Type::Func),
                        dim: None,
                        arity: Some(def.params.len()),
                        params: Some(params),
                        configs: None,
                        revolute: None,
                    },
                );
                let saved = std::mem::take(&mut self.scopes);
                let loops = std::mem::take(&mut self.loops);
                self.scopes.push(def.params.iter().map(|p| (p.name.clone(), Info::default())).collect());
                self.expr(&def.body);
                self.scopes = saved;
                self.loops = loops;
            }
            Stmt::For { var, iter, body, .. } => {
                let it = self.expr(iter);
                let elem = match it.ty {
                    Some(Type::Range) | Some(Type::Vector) => Info {
                        ty: Some(Type::Num),
                        dim: it.dim,
                        arity: None,
                        params: None,
                        configs: None,
                        revolute: None,
                    },
                    Some(Type::Matrix) => Info {
                        ty: Some(Type::Vector),
                        dim: it.dim,
                        arity: None,
                        params: None,
                        configs: None,
                        revolute: None,
                    },
                    Some(Type::List) | None => Info::default(),
                    Some(t) => {
                        self.error(
                            Diag::error(
                                "robo::type::loop",
                                format!("cannot loop over {}", t.phrase()),
                                iter.span,
                                format!("this is {}", t.phrase()),
                            )
                            .with_help(if t == Type::Num {
                                "loop over a range such as `1..n`"
                            } else {
                                "loop over a range `1..n`, a vector, a list or the rows of a matrix"
                            }),
                        );
                        Info::default()
                    }
                };
                self.scopes.push(vec![(var.name.clone(), elem)]);
                self.loops += 1;
                for s in &body.stmts {
                    self.stmt(s, loader, false);
                }
                self.loops -= 1;
                self.scopes.pop();
            }
            Stmt::While { cond, body, .. } => {
                self.condition(cond);
                self.loops += 1;
                self.block(body, loader);
                self.loops -= 1;
            }
            Stmt::Break(span) | Stmt::Continue(span) => {
                if self.loops == 0 {
                    let word = if matches!(stmt, Stmt::Break(_)) { "break" } else { "continue" };
                    self.error(
                        Diag::error(
                            "robo::loop::outside",
                            format!("`{word}` stands inside a loop"),
                            *span,
                            "not in a `for` or `while`",
                        )
                        .with_help("`break` leaves the innermost loop, `continue` starts its next iteration"),
                    );
                }
            }
            Stmt::If { cond, then, otherwise, .. } => {
                self.condition(cond);
                self.block(then, loader);
                if let Some(o) = otherwise {
                    self.stmt(o, loader, false);
                }
            }
            Stmt::Block(b) => self.block(b, loader),
            Stmt::Print { args, .. } => {
                for a in args {
                    self.expr(a);
                }
            }
            Stmt::Check { expr, .. } => self.condition(expr),
            Stmt::Use { path, path_span, .. } => {
                if !top {
                    self.error(Diag::error(
                        "robo::use::nested",
                        "`use` stands at the top level of a script",
                        *path_span,
                        "inside a block",
                    ));
                    return;
                }
                match loader.load(path, *path_span) {
                    Ok(Some(program)) => self.check_program(&program, loader),
                    Ok(None) => {}
                    Err(d) => self.error(d),
                }
            }
            Stmt::Set { key, value, .. } => match SETTINGS.iter().find(|(k, _)| *k == &*key.name) {
                None => {
                    let mut d = Diag::error(
                        "robo::set::unknown",
                        format!("unknown setting `{}`", key.name),
                        key.span,
                        "not a setting",
                    );
                    d.help = Some(format!(
                        "settings: {}",
                        SETTINGS
                            .iter()
                            .map(|(k, v)| format!("`set {k} {}`", v.join("|")))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                    self.error(d);
                }
                Some((k, values)) => {
                    if !values.contains(&&*value.name) {
                        self.error(
                            Diag::error(
                                "robo::set::value",
                                format!("`set {k}` takes {}", values.join(" or ")),
                                value.span,
                                "not allowed",
                            )
                            .with_help(format!("write `set {k} {}`", values[0])),
                        );
                    }
                }
            },
            Stmt::Robot(def) => self.robot(def, top),
            Stmt::World(def) => {
                if !top {
                    self.error(Diag::error(
                        "robo::world::nested",
                        "worlds are defined at the top level of a script",
                        def.name.span,
                        "inside a block",
                    ));
                }
                for item in &def.items {
                    for d in crate::world::check_item(item) {
                        self.error(d);
                    }
                    for (key, e) in &item.args {
                        let info = self.expr(e);
                        // sizes, radii and heights are lengths: `radius: 30deg` is a slip, not 0.52 m
                        if matches!(&*key.name, "size" | "radius" | "height") {
                            if let Some(d) = info.dim.filter(|d| *d != Dim::Length) {
                                self.error(Diag::error(
                                    "robo::unit::mismatch",
                                    format!("`{}:` is a length, this is {}", key.name, d.phrase()),
                                    e.span,
                                    "not a length",
                                ));
                            }
                        }
                    }
                }
                self.define(&def.name.name, Info { ty: Some(Type::World), ..Info::default() });
            }
            Stmt::Map(def) => {
                if !top {
                    self.error(Diag::error(
                        "robo::world::nested",
                        "maps are defined at the top level of a script",
                        def.name.span,
                        "inside a block",
                    ));
                }
                for d in crate::map::check_def(def) {
                    self.error(d);
                }
                for item in &def.items {
                    for d in crate::map::check_item(item) {
                        self.error(d);
                    }
                    for e in item.value.iter().chain(item.args.iter().map(|(_, e)| e)) {
                        let info = self.expr(e);
                        // a map's numbers are lengths: `radius: 30deg` is a slip
                        if let Some(d) = info.dim.filter(|d| *d != Dim::Length) {
                            self.error(Diag::error(
                                "robo::unit::mismatch",
                                format!("a map's coordinates and radii are lengths, this is {}", d.phrase()),
                                e.span,
                                "not a length",
                            ));
                        }
                    }
                }
                self.define(&def.name.name, Info { ty: Some(Type::Map), ..Info::default() });
            }
            Stmt::Expr(e) => {
                self.expr(e);
            }
            Stmt::Exercise(def) => self.exercise(def, loader, top),
            Stmt::Param { name, value, .. } => {
                if self.exercise.is_none() || !top {
                    self.error(
                        Diag::error(
                            "robo::exercise::outside",
                            "`param` stands at the top of an `exercise` block",
                            name.span,
                            "not in an exercise",
                        )
                        .with_help("write `exercise \"title\" { param L1 = choose(0.5m..1m, step: 0.1m) … }`"),
                    );
                }
                let dim = match &value.kind {
                    ExprKind::Call { callee, args, .. } if matches!(&callee.kind, ExprKind::Name(n) if &**n == "choose") =>
                    {
                        for a in args {
                            self.expr(&a.value);
                        }
                        args.first().and_then(|a| crate::exercise::literal_dim(&a.value))
                    }
                    _ => self.expr(value).dim,
                };
                self.define(&name.name, Info { dim, ..Info::default() });
            }
            Stmt::Task(def) => self.task(def, top),
            Stmt::Answer { id, value, .. } => {
                if self.exercise.is_some() || !top {
                    self.error(
                        Diag::error(
                            "robo::answer::place",
                            "`answer` stands at the top level of a student's answers file",
                            id.span,
                            "not here",
                        )
                        .with_help("the solution sheet holds `task`s; the answers file `answer ID = value` lines"),
                    );
                }
                if let Some(known) = &self.known_tasks {
                    if !known.iter().any(|k| **k == *id.name) {
                        let mut d = Diag::error(
                            "robo::answer::unknown",
                            format!("there is no task `{}` to answer", id.name),
                            id.span,
                            "no such task",
                        );
                        d.help = Some(match did_you_mean(&id.name, known.iter().map(|s| s.as_str())) {
                            Some(s) => format!("did you mean `{s}`? the tasks are {}", known.join(", ")),
                            None => format!("the tasks are {}", known.join(", ")),
                        });
                        self.error(d);
                    }
                }
                self.expr(value);
            }
            Stmt::StudentId { span, .. } => {
                if self.exercise.is_some() || !top {
                    self.error(Diag::error(
                        "robo::answer::place",
                        "`id \"…\"` stands at the top level of a student's answers file",
                        *span,
                        "not here",
                    ));
                }
            }
        }
    }

    fn exercise(&mut self, def: &ExerciseDef, loader: &mut dyn Loader, top: bool) {
        if !top || self.exercise.is_some() {
            self.error(Diag::error(
                "robo::exercise::nested",
                "an exercise stands at the top level of a solution file",
                def.title_span,
                "inside a block",
            ));
            return;
        }
        self.exercise = Some(Vec::new());
        // the block's bindings are the file's: a student's answers see its robots and params
        for s in &def.body.stmts {
            self.stmt(s, loader, true);
        }
        self.exercise = None;
    }

    fn task(&mut self, def: &TaskDef, top: bool) {
        match &mut self.exercise {
            Some(ids) if top => {
                if ids.iter().any(|i| **i == *def.id.name) {
                    self.errors.push(Diag::error(
                        "robo::task::duplicate",
                        format!("task `{}` is defined twice in this exercise", def.id.name),
                        def.id.span,
                        "again",
                    ));
                } else {
                    ids.push(def.id.name.clone());
                }
            }
            _ => {
                self.error(
                    Diag::error(
                        "robo::exercise::outside",
                        "`task` stands inside an `exercise` block",
                        def.id.span,
                        "not in an exercise",
                    )
                    .with_help("write `exercise \"title\" { task a \"what it asks\" points 2 = expected }`"),
                );
            }
        }
        for e in def.points.iter().chain(&def.tol) {
            let info = self.expr(e);
            if info.ty.is_some_and(|t| t != Type::Num) {
                self.error(Diag::error("robo::task::number", "points and `tol` are numbers", e.span, "not a number"));
            }
        }
        self.expr(&def.expected);
        for h in &def.hints {
            self.expr(&h.when);
        }
    }

    fn expect_dim(&mut self, e: &Expr, info: ExprInfo, expected: Option<Dim>, column: &str) {
        if let (Some(found), Some(exp)) = (info.dim, expected) {
            if found != exp {
                self.error(
                    Diag::error(
                        "robo::unit::mismatch",
                        format!("the {column} column holds {}, found {}", plural(exp), found.phrase()),
                        e.span,
                        format!("this is {}", found.phrase()),
                    )
                    .with_help(format!("{} are written with {}", plural(exp), exp.units())),
                );
            }
        }
    }

    fn assign_info(&mut self, name: &str, info: Info) {
        for scope in self.scopes.iter_mut().rev() {
            if let Some(slot) = scope.iter_mut().rev().find(|(n, _)| &**n == name) {
                slot.1 = info;
                return;
            }
        }
        if let Some(slot) = self.globals.iter_mut().rev().find(|(n, _)| &**n == name) {
            slot.1 = info;
        }
    }

    fn condition(&mut self, cond: &Expr) {
        let info = self.expr(cond);
        if let Some(t) = info.ty {
            if t != Type::Bool {
                self.error(
                    Diag::error(
                        "robo::type::condition",
                        format!("a condition must be true or false, found {}", t.phrase()),
                        cond.span,
                        "not a bool",
                    )
                    .with_help("compare explicitly, e.g. `x != 0` or `a ≈ b tol 1e-9`"),
                );
            }
        }
    }

    fn unknown_name(&mut self, name: &str, span: Span) {
        let mut candidates: Vec<String> = self.globals.iter().map(|(n, _)| n.to_string()).collect();
        for s in &self.scopes {
            candidates.extend(s.iter().map(|(n, _)| n.to_string()));
        }
        candidates.extend(builtins::all().iter().map(|b| b.name.to_string()));
        candidates.extend(builtins::CONSTANTS.iter().map(|c| c.to_string()));
        candidates.extend(["true", "false"].iter().map(|k| k.to_string()));
        let suggestion = did_you_mean(name, candidates.iter().map(|s| s.as_str()));
        let mut d = Diag::error("robo::name::unknown", format!("unknown name `{name}`"), span, "not defined");
        d.help = match suggestion {
            _ if name == "help" => Some(
                "help is not a function: `:help fk` (or `?fk`) in the REPL, `robo help fk` on the command line".into(),
            ),
            _ if name == "ans" || name == "_" => {
                Some(format!("`{name}` is the REPL's last result; in a script, bind values with `let`"))
            }
            Some(s) => Some(format!("did you mean `{s}`?")),
            None => Some(format!("bind it first with `let {name} = …`, or see `:help` for the builtins")),
        };
        self.error(d);
    }

    fn expr(&mut self, e: &Expr) -> ExprInfo {
        match &e.kind {
            ExprKind::Num { dim, .. } => ExprInfo { ty: Some(Type::Num), dim: *dim },
            ExprKind::Bool(_) => ExprInfo::ty(Type::Bool),
            ExprKind::Str(_) => ExprInfo::ty(Type::Str),
            ExprKind::Name(name) => {
                if let Some(info) = self.lookup(name) {
                    return ExprInfo { ty: info.ty, dim: info.dim };
                }
                if builtins::constant(name).is_some() {
                    return ExprInfo { ty: Some(Type::Num), dim: None };
                }
                if builtins::lookup(name).is_some() {
                    return ExprInfo::ty(Type::Func);
                }
                self.unknown_name(name, e.span);
                ExprInfo::default()
            }
            ExprKind::List(items) => {
                let infos: Vec<ExprInfo> = items.iter().map(|i| self.expr(i)).collect();
                let dim = infos.first().and_then(|f| f.dim).filter(|d| infos.iter().all(|i| i.dim == Some(*d)));
                let ty = if infos.iter().all(|i| i.ty == Some(Type::Num)) {
                    Some(Type::Vector)
                } else if !infos.is_empty() && infos.iter().all(|i| i.ty == Some(Type::Vector)) {
                    Some(Type::Matrix)
                } else if infos.iter().any(|i| i.ty == Some(Type::Sym)) {
                    // a symbolic vector or matrix when every entry is a number or an expression
                    None
                } else if infos.iter().any(|i| matches!(i.ty, Some(t) if t != Type::Num && t != Type::Vector)) {
                    Some(Type::List)
                } else {
                    None
                };
                ExprInfo { ty, dim }
            }
            ExprKind::Unary { op, expr } => {
                let inner = self.expr(expr);
                match op {
                    UnOp::Not => {
                        if let Some(t) = inner.ty.filter(|t| *t != Type::Bool) {
                            self.error(Diag::error(
                                "robo::type::operator",
                                format!("`not` needs true or false, found {}", t.phrase()),
                                expr.span,
                                "",
                            ));
                        }
                        ExprInfo::ty(Type::Bool)
                    }
                    UnOp::Neg => inner,
                }
            }
            ExprKind::Binary { op, op_span, lhs, rhs } => self.binary(*op, *op_span, lhs, rhs),
            ExprKind::Approx { lhs, rhs, tol } => {
                let (a, b) = (self.expr(lhs), self.expr(rhs));
                self.same_dim(a, b, lhs, rhs, "compare");
                if let Some(t) = tol {
                    self.expr(t);
                }
                ExprInfo::ty(Type::Bool)
            }
            ExprKind::Range { lo, hi } => {
                let (a, b) = (self.expr(lo), self.expr(hi));
                self.same_dim(a, b, lo, hi, "join in a range");
                ExprInfo { ty: Some(Type::Range), dim: a.dim.or(b.dim) }
            }
            ExprKind::Call { callee, args, .. } => self.call(callee, args, e.span),
            ExprKind::Index { target, indices } => {
                let t = self.expr(target);
                let mut all_single = true;
                for i in indices {
                    match i {
                        IndexArg::All(_) => all_single = false,
                        IndexArg::At(x) => {
                            self.expr(x);
                        }
                        IndexArg::Slice(a, b) => {
                            all_single = false;
                            self.expr(a);
                            self.expr(b);
                        }
                    }
                }
                if let Some(ty) = t.ty {
                    if matches!(ty, Type::Num | Type::Bool | Type::Quat | Type::DualQuat | Type::Func | Type::Range) {
                        self.error(Diag::error(
                            "robo::type::index",
                            format!("{} cannot be indexed", ty.phrase()),
                            target.span,
                            format!("this is {}", ty.phrase()),
                        ));
                    }
                }
                let ty = match t.ty {
                    Some(Type::Vector) | Some(Type::Matrix) | Some(Type::Rotation) | Some(Type::Pose) if all_single => {
                        Some(Type::Num)
                    }
                    _ => None,
                };
                ExprInfo { ty, dim: t.dim }
            }
            ExprKind::Field { target, name } => {
                if let ExprKind::Name(n) = &target.kind {
                    if let Some(info) = self.lookup(n).cloned() {
                        if info.ty == Some(Type::Robot) {
                            return self.robot_field(info, name, target.span);
                        }
                        if info.ty == Some(Type::Trajectory)
                            && info.revolute == Some(true)
                            && matches!(&*name.name, "start" | "end")
                        {
                            return ExprInfo { ty: None, dim: Some(Dim::Angle) };
                        }
                    }
                }
                let t = self.expr(target);
                if t.ty == Some(Type::Robot) {
                    return self.robot_field(Info::default(), name, target.span);
                }
                let known: Option<&[(&str, Option<Type>)]> = match t.ty {
                    Some(Type::Pose) => {
                        Some(&[("R", Some(Type::Rotation)), ("p", Some(Type::Vector)), ("t", Some(Type::Vector))])
                    }
                    Some(Type::Quat) => Some(&[
                        ("w", Some(Type::Num)),
                        ("x", Some(Type::Num)),
                        ("y", Some(Type::Num)),
                        ("z", Some(Type::Num)),
                        ("v", Some(Type::Vector)),
                    ]),
                    Some(Type::DualQuat) => Some(&[("real", Some(Type::Quat)), ("dual", Some(Type::Quat))]),
                    Some(Type::Range) => Some(&[("lo", Some(Type::Num)), ("hi", Some(Type::Num))]),
                    Some(Type::Sim) => Some(&[
                        ("t", Some(Type::Vector)),
                        ("q", Some(Type::Matrix)),
                        ("qd", Some(Type::Matrix)),
                        ("qdd", Some(Type::Matrix)),
                        ("tau", Some(Type::Matrix)),
                        ("duration", Some(Type::Num)),
                        ("final", Some(Type::Vector)),
                    ]),
                    Some(Type::Trajectory) => Some(&[
                        ("duration", Some(Type::Num)),
                        ("segments", Some(Type::List)),
                        ("start", None),
                        ("end", None),
                        ("kind", Some(Type::Str)),
                        ("n", Some(Type::Num)),
                        ("velocity", Some(Type::Func)),
                        ("acceleration", Some(Type::Func)),
                        ("pose", Some(Type::Func)),
                        ("phases", Some(Type::Matrix)),
                        ("points", Some(Type::List)),
                        ("times", Some(Type::Vector)),
                        // a step response's characteristics
                        ("final", Some(Type::Num)),
                        ("peak", Some(Type::Num)),
                        ("peak_time", Some(Type::Num)),
                        ("overshoot", Some(Type::Num)),
                        ("rise_time", Some(Type::Num)),
                        ("settling_time", Some(Type::Num)),
                    ]),
                    Some(Type::Vector) => {
                        Some(&[("x", Some(Type::Num)), ("y", Some(Type::Num)), ("z", Some(Type::Num))])
                    }
                    Some(Type::Num) | Some(Type::Bool) | Some(Type::Str) | Some(Type::Matrix)
                    | Some(Type::Rotation) | Some(Type::Func) => Some(&[]),
                    _ => None,
                };
                match known {
                    None => ExprInfo::default(),
                    Some(fields) => match fields.iter().find(|(f, _)| *f == &*name.name) {
                        Some((_, ty)) => ExprInfo {
                            ty: *ty,
                            // a pose's translation is a length; other fields carry no unit the checker knows
                            dim: if t.ty == Some(Type::Pose) && matches!(&*name.name, "p" | "t") {
                                Some(Dim::Length)
                            } else {
                                None
                            },
                        },
                        None => {
                            let ty = t.ty.unwrap_or(Type::Num);
                            let mut d = Diag::error(
                                "robo::field::unknown",
                                format!("{} has no field `{}`", ty.phrase(), name.name),
                                name.span,
                                "unknown field",
                            )
                            .with_label(target.span, format!("this is {}", ty.phrase()));
                            d.help = match did_you_mean(&name.name, fields.iter().map(|(f, _)| *f)) {
                                Some(s) => Some(format!("did you mean `.{s}`?")),
                                None if fields.is_empty() => None,
                                None => Some(format!(
                                    "fields: {}",
                                    fields.iter().map(|(f, _)| format!(".{f}")).collect::<Vec<_>>().join(", ")
                                )),
                            };
                            self.error(d);
                            ExprInfo::default()
                        }
                    },
                }
            }
            ExprKind::Transpose(inner) => {
                let t = self.expr(inner);
                if t.ty == Some(Type::Pose) {
                    self.error(
                        Diag::error("robo::type::operator", "a pose has no transpose", e.span, "")
                            .with_help("inv(T) inverts a pose: [Rᵀ, −Rᵀp; 0, 1]"),
                    );
                }
                let ty = match t.ty {
                    Some(Type::Rotation) => Some(Type::Rotation),
                    Some(Type::Num) => Some(Type::Num),
                    _ => None,
                };
                ExprInfo { ty, dim: t.dim }
            }
            ExprKind::If { cond, then, otherwise } => {
                self.condition(cond);
                let a = self.value_block(then);
                let b = self.expr(otherwise);
                ExprInfo { ty: if a.ty == b.ty { a.ty } else { None }, dim: if a.dim == b.dim { a.dim } else { None } }
            }
            ExprKind::Block(b) => self.value_block(b),
        }
    }

    fn value_block(&mut self, b: &ValueBlock) -> ExprInfo {
        self.scopes.push(Vec::new());
        for s in &b.stmts {
            self.stmt(s, &mut NoLoader, false);
        }
        let v = self.expr(&b.value);
        self.scopes.pop();
        v
    }

    fn same_dim(&mut self, a: ExprInfo, b: ExprInfo, lhs: &Expr, rhs: &Expr, verb: &str) -> Option<Dim> {
        match (a.dim, b.dim) {
            (Some(x), Some(y)) if x != y => {
                self.error(
                    Diag::error(
                        "robo::unit::mismatch",
                        format!("cannot {verb} {} and {}", x.phrase(), y.phrase()),
                        rhs.span,
                        format!("this is {}", y.phrase()),
                    )
                    .with_label(lhs.span, format!("this is {}", x.phrase()))
                    .with_help("both sides need the same kind of unit"),
                );
                None
            }
            (x, y) => x.or(y),
        }
    }

    fn binary(&mut self, op: BinOp, op_span: Span, lhs: &Expr, rhs: &Expr) -> ExprInfo {
        let (a, b) = (self.expr(lhs), self.expr(rhs));
        let dim = match op {
            BinOp::Add | BinOp::Sub => self.same_dim(a, b, lhs, rhs, if op == BinOp::Add { "add" } else { "subtract" }),
            BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne => {
                self.same_dim(a, b, lhs, rhs, "compare");
                None
            }
            BinOp::Mul => match (a.dim, b.dim) {
                (Some(d), None) if b.ty == Some(Type::Num) => Some(d),
                (None, Some(d)) if a.ty == Some(Type::Num) => Some(d),
                _ => None,
            },
            BinOp::Div => match (a.dim, b.dim) {
                (Some(d), None) if b.ty == Some(Type::Num) => Some(d),
                _ => None,
            },
            _ => None,
        };
        let ty = match (a.ty, b.ty) {
            (Some(x), Some(y)) => match static_binary(op, x, y) {
                Ok(t) => t,
                Err(help) => {
                    let mut d = Diag::error(
                        "robo::type::operator",
                        format!("cannot apply `{}` to {} and {}", op.symbol(), x.phrase(), y.phrase()),
                        op_span,
                        "",
                    )
                    .with_label(lhs.span, x.phrase())
                    .with_label(rhs.span, y.phrase());
                    d.help = help;
                    self.error(d);
                    None
                }
            },
            _ => match op {
                BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne | BinOp::And | BinOp::Or => {
                    Some(Type::Bool)
                }
                _ => None,
            },
        };
        ExprInfo { ty, dim }
    }

    fn call(&mut self, callee: &Expr, args: &[Arg], span: Span) -> ExprInfo {
        let infos: Vec<ExprInfo> = args.iter().map(|a| self.expr(&a.value)).collect();
        let spans: Vec<Span> =
            args.iter().map(|a| a.name.as_ref().map(|n| n.span.to(a.value.span)).unwrap_or(a.value.span)).collect();
        if let ExprKind::Name(name) = &callee.kind {
            if let Some(info) = self.lookup(name).cloned() {
                if let Some(n) = info.arity {
                    if let Some(kw) = args.iter().find_map(|a| a.name.as_ref()) {
                        self.error(Diag::error(
                            "robo::call::keyword",
                            format!("`{name}` takes positional arguments only"),
                            kw.span,
                            "keyword",
                        ));
                    } else if n != args.len() {
                        let params = info.params.clone().unwrap_or_default();
                        self.error(
                            Diag::error(
                                "robo::call::arity",
                                format!(
                                    "`{name}` takes {n} argument{}, got {}",
                                    if n == 1 { "" } else { "s" },
                                    args.len()
                                ),
                                span,
                                format!("{} given", args.len()),
                            )
                            .with_help(format!("defined as {name}({})", params)),
                        );
                    }
                } else if let Some(t) = info.ty.filter(|t| !matches!(t, Type::Func | Type::Sim | Type::Trajectory)) {
                    self.not_callable(t, callee.span);
                }
                // the joint values of a move of an all-revolute robot are angles (for the unit checks)
                if info.ty == Some(Type::Trajectory) && info.revolute == Some(true) {
                    return ExprInfo { ty: None, dim: Some(Dim::Angle) };
                }
                return ExprInfo::default();
            }
            if let Some(b) = builtins::lookup(name) {
                let kws: Vec<Option<&str>> = args.iter().map(|a| a.name.as_ref().map(|n| &*n.name)).collect();
                let types: Vec<Option<Type>> = infos.iter().map(|i| i.ty).collect();
                match args::select_typed(b, args.len(), &|i| kws[i], &|i| types[i]) {
                    args::Selection::Form(form, slots) => {
                        for (ai, pi) in slots.iter().enumerate() {
                            self.unit_check(b, &b.forms[form][*pi], &args[ai].value, infos[ai]);
                        }
                    }
                    args::Selection::Type { form, arg, param } => {
                        let found = types[arg].unwrap_or(Type::Num);
                        self.error(args::type_error_diag(b, form, param, found, spans[arg]));
                    }
                    args::Selection::Args(err) => self.error(args::arg_error_diag(b, &err, span, &spans, &kws)),
                }
                let mut dim = if b.returns.angle { Some(Dim::Angle) } else { None };
                // joint values of an all-revolute robot are angles (for the unit checks)
                if matches!(b.name, "ik" | "ik_all") {
                    if let Some(ExprKind::Name(r)) = args.first().map(|a| &a.value.kind) {
                        if self.lookup(r).and_then(|i| i.revolute) == Some(true) {
                            dim = Some(Dim::Angle);
                        }
                    }
                }
                let ty = match args::select_typed(b, args.len(), &|i| kws[i], &|i| types[i]) {
                    args::Selection::Form(form, _) if builtins::symbolic_form(b, form) => None,
                    _ => b.returns.ty,
                };
                return ExprInfo { ty, dim };
            }
            if builtins::constant(name).is_some() {
                self.not_callable(Type::Num, callee.span);
                return ExprInfo::default();
            }
            self.unknown_name(name, callee.span);
            return ExprInfo::default();
        }
        let c = self.expr(callee);
        if let Some(t) = c.ty.filter(|t| !matches!(t, Type::Func | Type::Sim | Type::Trajectory)) {
            self.not_callable(t, callee.span);
        }
        ExprInfo::default()
    }

    /// Whether `value` makes a move of an all-revolute robot: `ptp`, `lin` or `circ` of one, or a sequence of
    /// such moves (bound names). Its joint values are then angles.
    fn moves_revolute_robot(&self, value: &Expr) -> Option<bool> {
        let ExprKind::Call { callee, args, .. } = &value.kind else {
            return None;
        };
        let ExprKind::Name(f) = &callee.kind else {
            return None;
        };
        if self.lookup(f).is_some() {
            return None;
        }
        let first = args.iter().find(|a| a.name.as_ref().is_none_or(|n| matches!(&*n.name, "robot" | "moves")))?;
        match (&**f, &first.value.kind) {
            ("ptp" | "lin" | "circ", ExprKind::Name(r)) => {
                self.lookup(r).filter(|i| i.ty == Some(Type::Robot))?.revolute
            }
            ("sequence", ExprKind::List(items)) => {
                let all = items.iter().all(|e| {
                    matches!(&e.kind, ExprKind::Name(m) if self.lookup(m).is_some_and(|i| i.ty == Some(Type::Trajectory) && i.revolute == Some(true)))
                });
                all.then_some(true)
            }
            _ => None,
        }
    }

    fn not_callable(&mut self, t: Type, span: Span) {
        self.error(
            Diag::error(
                "robo::type::not_callable",
                format!("{} cannot be called", t.phrase()),
                span,
                format!("this is {}", t.phrase()),
            )
            .with_help(t.call_help()),
        );
    }

    fn unit_check(&mut self, b: &builtins::Builtin, p: &builtins::Param, arg: &Expr, info: ExprInfo) {
        let Some(expected) = p.dim else { return };
        match info.dim {
            Some(found) if found != expected => {
                self.error(
                    Diag::error(
                        "robo::unit::mismatch",
                        format!(
                            "`{}` expects {} for `{}`, found {}",
                            b.name,
                            expected.phrase(),
                            p.name,
                            found.phrase()
                        ),
                        arg.span,
                        format!("this is {}", found.phrase()),
                    )
                    .with_help(format!(
                        "{} are written with {}",
                        plural(expected),
                        expected.units()
                    )),
                );
            }
            None if expected == Dim::Angle => {
                if let ExprKind::Num { value, dim: None } = arg.kind {
                    if value.abs() > 2.0 * std::f64::consts::PI {
                        let deg = value.to_degrees();
                        self.warnings.push(
                            Diag::warning(
                                "robo::unit::bare_angle",
                                format!(
                                    "`{}` is read as {} rad ({}°)",
                                    crate::value::format_number(value),
                                    crate::value::format_number(value),
                                    crate::value::format_number(deg.round())
                                ),
                                arg.span,
                                "radians",
                            )
                            .with_help(format!(
                                "bare numbers are SI; write `{}deg` for degrees",
                                crate::value::format_number(value)
                            )),
                        );
                    }
                }
            }
            _ => {}
        }
    }
}

fn plural(d: Dim) -> &'static str {
    match d {
        Dim::Angle => "angles",
        Dim::Length => "lengths",
        Dim::Time => "times",
        Dim::Mass => "masses",
    }
}

/// The static type of `a op b` when both types are known; `Err(help)` when the operator cannot apply.
/// Conservative: `Ok(None)` where the result depends on sizes.
fn static_binary(op: BinOp, a: Type, b: Type) -> Result<Option<Type>, Option<String>> {
    use Type::*;
    let never = |t: Type| matches!(t, Str | Func | Range | List);
    match op {
        BinOp::And | BinOp::Or => {
            if a == Bool && b == Bool {
                Ok(Some(Bool))
            } else {
                Err(Some(format!("`{}` joins conditions (true or false)", op.symbol())))
            }
        }
        BinOp::Eq | BinOp::Ne => Ok(Some(Bool)),
        BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => {
            if a == Num && b == Num {
                Ok(Some(Bool))
            } else {
                Err(Some("compare sizes with norm(…) or single entries with v[i]".into()))
            }
        }
        // symbolic arithmetic: the result is a number again when every symbol cancels
        _ if matches!(a, Sym | Tf | Complex) || matches!(b, Sym | Tf | Complex) => {
            if never(a) || never(b) || a == Bool || b == Bool {
                Err(None)
            } else {
                Ok(None)
            }
        }
        _ if never(a) || never(b) || a == Bool || b == Bool => Err(None),
        BinOp::Add | BinOp::Sub => match (a, b) {
            (Num, Num) => Ok(Some(Num)),
            (Vector, Vector) => Ok(Some(Vector)),
            (Matrix, Matrix) => Ok(Some(Matrix)),
            (Quat, Quat) => Ok(Some(Quat)),
            (Pose, _) | (_, Pose) => Err(Some("poses compose with `*`; T.p is the translation vector".into())),
            (Rotation, _) | (_, Rotation) => Err(Some("rotations compose with `*`".into())),
            _ => Err(None),
        },
        BinOp::Mul => match (a, b) {
            (Num, t) | (t, Num) if matches!(t, Num | Vector | Matrix | Quat) => Ok(Some(t)),
            (Rotation, Rotation) => Ok(Some(Rotation)),
            (Pose, Pose) | (Pose, Rotation) | (Rotation, Pose) => Ok(Some(Pose)),
            (Rotation | Pose | Quat | DualQuat, Vector) => Ok(Some(Vector)),
            (Quat, Quat) => Ok(Some(Quat)),
            (DualQuat, DualQuat) => Ok(Some(DualQuat)),
            (Vector, Vector) => Err(Some("dot(a, b) or cross(a, b); elementwise is not an operator".into())),
            (Matrix, _) | (_, Matrix) => Ok(None),
            _ => Err(None),
        },
        BinOp::Div => match (a, b) {
            (t, Num) if matches!(t, Num | Vector | Matrix | Quat) => Ok(Some(t)),
            _ => Err(Some("to divide by a matrix, multiply by inv(M) or use solve(A, b)".into())),
        },
        BinOp::Pow => match (a, b) {
            (Num, Num) => Ok(Some(Num)),
            (Matrix, Num) => Ok(Some(Matrix)),
            (Rotation, Num) => Ok(Some(Rotation)),
            _ => Err(Some("`^` takes numbers, or a square matrix or rotation to a whole power".into())),
        },
    }
}
