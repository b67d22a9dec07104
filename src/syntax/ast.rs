//! The abstract syntax tree. Every node carries the span of its source text.

use std::rc::Rc;

use super::units::Dim;

pub use crate::diag::Span;

/// A name and where it was written.
#[derive(Clone, Debug)]
pub struct Ident {
    /// The name.
    pub name: Rc<str>,
    /// Where.
    pub span: Span,
}

/// A whole script or REPL input.
#[derive(Clone, Debug, Default)]
pub struct Program {
    /// The statements in order.
    pub stmts: Vec<Stmt>,
}

/// A statement. (Fields are named as the variant's doc reads.)
#[allow(missing_docs)]
#[derive(Clone, Debug)]
pub enum Stmt {
    /// `let name = value`
    Let { name: Ident, value: Expr, span: Span },
    /// `name = value` (rebinds an existing name)
    Assign { name: Ident, value: Expr, span: Span, memo: Memo },
    /// `fn name(params) = body`
    Fn(Rc<FnDef>),
    /// `for var in iter { body }`
    For { var: Ident, iter: Expr, body: Block, span: Span },
    /// `while cond { body }`
    While { cond: Expr, body: Block, span: Span },
    /// `break`: leaves the innermost loop
    Break(Span),
    /// `continue`: the next iteration of the innermost loop
    Continue(Span),
    /// `if cond { … } else …`
    If { cond: Expr, then: Block, otherwise: Option<Box<Stmt>>, span: Span },
    /// A bare block (the `else` of an `if`).
    Block(Block),
    /// `print a, b`
    Print { args: Vec<Expr>, span: Span },
    /// `check expr`
    Check { expr: Expr, span: Span },
    /// `use "path"`
    Use { path: String, path_span: Span, span: Span },
    /// `set key value`
    Set { key: Ident, value: Ident, span: Span },
    /// `robot NAME "title" from OTHER { … }`
    Robot(Rc<RobotDef>),
    /// `world NAME { box size: … at: …; … }`
    World(Rc<WorldDef>),
    /// `map NAME { size [w, h]; polygon […]; circle center: … radius: … }`
    Map(Rc<WorldDef>),
    /// `exercise "title" { … }`: robots, params and tasks of a solution sheet.
    Exercise(Rc<ExerciseDef>),
    /// `param NAME = value` (a personal parameter when the value is `choose(…)`).
    Param { name: Ident, value: Expr, span: Span },
    /// `task ID "text" points N tol X hidden = expected` with its hints.
    Task(Rc<TaskDef>),
    /// `answer ID = value` in a student's file.
    Answer { id: Ident, value: Expr, span: Span },
    /// `id "s1234"` in a student's file: who wrote it.
    StudentId { id: String, span: Span },
    /// A bare expression: printed as `source = value`.
    Expr(Expr),
}

/// An exercise: a solution sheet's robots, params and tasks.
#[derive(Debug)]
pub struct ExerciseDef {
    /// The title (part of every personal parameter's seed).
    pub title: String,
    /// Where the title is.
    pub title_span: Span,
    /// The statements of the block.
    pub body: Block,
    /// The whole definition.
    pub span: Span,
}

/// A task of an exercise.
#[derive(Debug)]
pub struct TaskDef {
    /// Its id (`answer ID = …` answers it).
    pub id: Ident,
    /// What it asks.
    pub text: String,
    /// `points N` (1 when left out).
    pub points: Option<Expr>,
    /// `tol X`.
    pub tol: Option<Expr>,
    /// `hidden`: counts, but feedback shows no expected value.
    pub hidden: bool,
    /// The expected value.
    pub expected: Expr,
    /// `hint "text" when VALUE`, in order.
    pub hints: Vec<HintDef>,
    /// The whole task.
    pub span: Span,
}

/// `hint "text" when VALUE`: shown when a wrong answer matches VALUE.
#[derive(Debug)]
pub struct HintDef {
    /// The hint.
    pub text: String,
    /// The value a typical wrong answer has.
    pub when: Expr,
    /// The whole clause.
    pub span: Span,
}

/// A world definition (`world`, and the 2-D `map`): named obstacles.
#[derive(Debug)]
pub struct WorldDef {
    /// Its name.
    pub name: Ident,
    /// The obstacles, in order.
    pub items: Vec<WorldItem>,
    /// The whole definition.
    pub span: Span,
}

/// One obstacle of a world: `box size: [0.2, 0.2, 1] at: trans(1, 0, 0)`.
#[derive(Debug)]
pub struct WorldItem {
    /// The solid: box, sphere, cylinder, capsule, mesh.
    pub kind: Ident,
    /// A file name after the kind (`mesh "part.stl"`).
    pub file: Option<(String, Span)>,
    /// A map item's value after the kind (`size [10, 10]`, `polygon [[0, 0], …]`).
    pub value: Option<Expr>,
    /// Its settings, `name: value`.
    pub args: Vec<(Ident, Expr)>,
    /// The whole item.
    pub span: Span,
}

/// A robot definition.
#[derive(Debug)]
pub struct RobotDef {
    /// Its name.
    pub name: Ident,
    /// The optional title string.
    pub title: Option<String>,
    /// `from OTHER`: the robot whose chain it takes.
    pub from: Option<Ident>,
    /// The items of the block, in order.
    pub items: Vec<RobotItem>,
    /// The whole definition.
    pub span: Span,
}

/// One item of a robot block.
#[allow(missing_docs)]
#[derive(Clone, Debug)]
pub enum RobotItem {
    /// `dh standard { | header | … | }`: the header cells and the rows of cells.
    Dh { convention: Option<Ident>, header: Vec<Expr>, rows: Vec<DhRowSyntax>, span: Span },
    /// `base expr`
    Base(Expr),
    /// `tool expr`
    Tool(Expr),
    /// `config name = expr`
    Config(Ident, Expr),
    /// `dynamics { | link | mass | com | inertia | … | }`: header cells and rows.
    Dynamics { header: Vec<Expr>, rows: Vec<DhRowSyntax>, span: Span },
    /// `gravity expr`
    Gravity(Expr),
    /// `collision radius expr` (a capsule per link, for planning)
    Collision(Ident, Expr),
}

/// One row of a DH table as written.
#[derive(Clone, Debug)]
pub struct DhRowSyntax {
    /// The cells in header order.
    pub cells: Vec<Expr>,
    /// The whole row.
    pub span: Span,
}

impl Stmt {
    /// The span of the whole statement.
    pub fn span(&self) -> Span {
        match self {
            Stmt::Let { span, .. }
            | Stmt::Assign { span, .. }
            | Stmt::For { span, .. }
            | Stmt::While { span, .. }
            | Stmt::If { span, .. }
            | Stmt::Print { span, .. }
            | Stmt::Check { span, .. }
            | Stmt::Use { span, .. }
            | Stmt::Set { span, .. }
            | Stmt::Param { span, .. }
            | Stmt::Answer { span, .. }
            | Stmt::StudentId { span, .. } => *span,
            Stmt::Exercise(e) => e.span,
            Stmt::Task(t) => t.span,
            Stmt::Fn(f) => f.span,
            Stmt::Robot(r) => r.span,
            Stmt::World(w) | Stmt::Map(w) => w.span,
            Stmt::Block(b) => b.span,
            Stmt::Break(span) | Stmt::Continue(span) => *span,
            Stmt::Expr(e) => e.span,
        }
    }
}

/// `{ stmt; stmt }`
#[derive(Clone, Debug)]
pub struct Block {
    /// The statements.
    pub stmts: Vec<Stmt>,
    /// Where.
    pub span: Span,
}

/// A user function.
#[derive(Debug)]
pub struct FnDef {
    /// Its name.
    pub name: Ident,
    /// Parameter names.
    pub params: Vec<Ident>,
    /// The body expression.
    pub body: Expr,
    /// The whole definition.
    pub span: Span,
}

/// An expression with its span.
#[derive(Clone, Debug)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where.
    pub span: Span,
    /// What the evaluator remembers about this node between evaluations.
    pub memo: Memo,
}

/// What the evaluator remembers about one node between its evaluations: for a name, where its binding
/// was found; for a call, which builtin the callee named and which form the argument types chose. The
/// syntax layer only carries it (a new node remembers nothing); the evaluator alone reads and writes it,
/// and validates what it reads, so a stale memo costs a lookup, never a wrong answer.
#[derive(Clone, Debug, Default)]
pub struct Memo {
    /// A name's binding; a call's builtin.
    pub at: std::cell::Cell<u64>,
    /// A call's argument types and the form they chose.
    pub form: std::cell::Cell<u64>,
    /// A call's arguments' parameter slots in that form.
    pub slots: std::cell::Cell<u64>,
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnOp {
    /// `-x`
    Neg,
    /// `not x`
    Not,
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `and`
    And,
    /// `or`
    Or,
}

impl BinOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
            BinOp::Eq => "==",
            BinOp::Ne => "!=",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Gt => ">",
            BinOp::Ge => ">=",
            BinOp::And => "and",
            BinOp::Or => "or",
        }
    }
}

/// A call argument, positional or `name: value`.
#[derive(Clone, Debug)]
pub struct Arg {
    /// The keyword, if given.
    pub name: Option<Ident>,
    /// The value.
    pub value: Expr,
}

/// One index inside `x[…]`.
#[derive(Clone, Debug)]
pub enum IndexArg {
    /// `:`
    All(Span),
    /// `a:b` (inclusive, 1-based)
    Slice(Expr, Expr),
    /// `i`
    At(Expr),
}

/// A block with a value: statements (in an `if` expression: `let` bindings), then the value. A function
/// body `{ … }` is one, its last statement the value.
#[derive(Clone, Debug)]
pub struct ValueBlock {
    /// The statements before the value.
    pub stmts: Vec<Stmt>,
    /// The value.
    pub value: Box<Expr>,
}

/// The kinds of expression. (Fields are named as the variant's doc reads.)
#[allow(missing_docs)]
#[derive(Clone, Debug)]
pub enum ExprKind {
    /// A number in SI, with the kind of its unit if it had one.
    Num { value: f64, dim: Option<Dim> },
    /// `true` / `false`
    Bool(bool),
    /// `"text"`
    Str(Rc<str>),
    /// A name.
    Name(Rc<str>),
    /// `[a, b, c]`
    List(Vec<Expr>),
    /// `-x`, `not x`
    Unary { op: UnOp, expr: Box<Expr> },
    /// `a + b`, …
    Binary { op: BinOp, op_span: Span, lhs: Box<Expr>, rhs: Box<Expr> },
    /// `a ≈ b tol t`
    Approx { lhs: Box<Expr>, rhs: Box<Expr>, tol: Option<Box<Expr>> },
    /// `lo..hi`
    Range { lo: Box<Expr>, hi: Box<Expr> },
    /// `f(args)`
    Call { callee: Box<Expr>, args: Vec<Arg>, args_span: Span },
    /// `x[i, j]`
    Index { target: Box<Expr>, indices: Vec<IndexArg> },
    /// `x.name`
    Field { target: Box<Expr>, name: Ident },
    /// `x'`
    Transpose(Box<Expr>),
    /// `if c { a } else { b }`
    If { cond: Box<Expr>, then: ValueBlock, otherwise: Box<Expr> },
    /// A value block standing as the else branch.
    Block(ValueBlock),
}
