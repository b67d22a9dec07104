//! Robots on the language side: reading `robot NAME { dh … }` blocks (checked statically, built when run),
//! and the robot value with its DH table, configurations and title.

pub mod dynamics_table;

use std::rc::Rc;

use nalgebra::DVector;

use crate::diag::{did_you_mean, Diag};
use crate::syntax::units::Dim;
use crate::syntax::*;
use crate::value::{DhTable, RobotValue, SymCells, SymValue, Value};
use robo_engine::model::chain::Iso;
use robo_engine::model::dh::{self, Convention, DhRow};
use robo_engine::model::JointKind;

/// The columns a DH header may name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Column {
    /// θ
    Theta,
    /// d
    D,
    /// a
    A,
    /// α
    Alpha,
    /// limits of the joint variable
    Limits,
    /// velocity limit of the joint
    Vmax,
    /// acceleration limit of the joint
    Amax,
}

const COLUMN_NAMES: &[(&str, Column)] = &[
    ("theta", Column::Theta),
    ("θ", Column::Theta),
    ("d", Column::D),
    ("a", Column::A),
    ("alpha", Column::Alpha),
    ("α", Column::Alpha),
    ("limits", Column::Limits),
    ("qlim", Column::Limits),
    ("vmax", Column::Vmax),
    ("amax", Column::Amax),
];

/// What a table header reader needs to know: its column names, the required ones, and its words.
pub struct TableHeader<C: 'static> {
    /// Every accepted name and its column.
    pub names: &'static [(&'static str, C)],
    /// The required columns and the name to say.
    pub required: &'static [(C, &'static str)],
    /// "DH" or "dynamics", for messages.
    pub table: &'static str,
    /// Codes for an unknown or repeated column, and for a missing one.
    pub codes: (&'static str, &'static str),
    /// "the columns are …" for help.
    pub columns_help: &'static str,
    /// Help for a missing column.
    pub missing_help: &'static str,
}

/// Reads a header row into columns; errors for unknown, repeated or missing columns.
pub fn read_header<C: Copy + PartialEq>(
    spec: &TableHeader<C>,
    header: &[Expr],
    span: Span,
) -> Result<Vec<C>, Vec<Diag>> {
    let mut cols: Vec<Option<C>> = Vec::new();
    let mut errors = Vec::new();
    for cell in header {
        let name = match &cell.kind {
            ExprKind::Name(n) => n.to_string(),
            _ => String::new(),
        };
        match spec.names.iter().find(|(n, _)| *n == name) {
            Some((_, c)) => {
                if cols.contains(&Some(*c)) {
                    errors.push(Diag::error(
                        spec.codes.0,
                        format!("the column `{name}` appears twice"),
                        cell.span,
                        "again",
                    ));
                }
                cols.push(Some(*c));
            }
            None => {
                let mut d =
                    Diag::error(spec.codes.0, format!("not a {} column", spec.table), cell.span, "unknown column");
                d.help = Some(match did_you_mean(&name, spec.names.iter().map(|c| c.0)) {
                    Some(s) if !name.is_empty() => format!("did you mean `{s}`? {}", spec.columns_help),
                    _ => spec.columns_help.to_string(),
                });
                errors.push(d);
                cols.push(None);
            }
        }
    }
    if errors.is_empty() {
        for (needed, name) in spec.required {
            if !cols.contains(&Some(*needed)) {
                errors.push(
                    Diag::error(
                        spec.codes.1,
                        format!("the {} table has no `{name}` column", spec.table),
                        span,
                        format!("`{name}` missing"),
                    )
                    .with_help(spec.missing_help),
                );
            }
        }
    }
    if errors.is_empty() {
        Ok(cols.into_iter().flatten().collect())
    } else {
        Err(errors)
    }
}

const DH_HEADER: TableHeader<Column> = TableHeader {
    names: COLUMN_NAMES,
    required: &[(Column::Theta, "theta"), (Column::D, "d"), (Column::A, "a"), (Column::Alpha, "alpha")],
    table: "DH",
    codes: ("robo::dh::column", "robo::dh::missing_column"),
    columns_help: "the columns are theta (θ), d, a, alpha (α) and optionally limits, vmax and amax",
    missing_help: "a DH table needs the columns theta, d, a and alpha (in any order), and may add limits",
};

/// Reads a DH header row into columns.
pub fn header_columns(header: &[Expr], span: Span) -> Result<Vec<Column>, Vec<Diag>> {
    read_header(&DH_HEADER, header, span)
}

/// A joint variable in a θ or d cell: `q1`, `q2 + 90deg`, `-90deg + q3`, `q4 - 0.1`.
pub struct Variable<'a> {
    /// Its name.
    pub name: Rc<str>,
    /// Where the name is written.
    pub span: Span,
    /// The constant offset expression, and its sign.
    pub offset: Option<(f64, &'a Expr)>,
}

/// Whether a name in a θ or d cell is a joint variable: `q` followed by digits, or any unbound name.
pub fn is_variable_name(name: &str, bound: &dyn Fn(&str) -> bool) -> bool {
    let qn = name.len() > 1 && name.starts_with('q') && name[1..].chars().all(|c| c.is_ascii_digit());
    qn || !bound(name)
}

/// The joint variable of a cell, if it has one.
pub fn variable_of<'a>(cell: &'a Expr, bound: &dyn Fn(&str) -> bool) -> Option<Variable<'a>> {
    match &cell.kind {
        ExprKind::Name(n) if is_variable_name(n, bound) && crate::value::constant(n).is_none() => {
            Some(Variable { name: n.clone(), span: cell.span, offset: None })
        }
        ExprKind::Binary { op: op @ (BinOp::Add | BinOp::Sub), lhs, rhs, .. } => {
            if let ExprKind::Name(n) = &lhs.kind {
                if is_variable_name(n, bound) && crate::value::constant(n).is_none() {
                    let sign = if *op == BinOp::Add { 1.0 } else { -1.0 };
                    return Some(Variable { name: n.clone(), span: lhs.span, offset: Some((sign, rhs)) });
                }
            }
            if let (ExprKind::Name(n), BinOp::Add) = (&rhs.kind, op) {
                if is_variable_name(n, bound) && crate::value::constant(n).is_none() {
                    return Some(Variable { name: n.clone(), span: rhs.span, offset: Some((1.0, lhs)) });
                }
            }
            None
        }
        _ => None,
    }
}

/// The unit kind a column's constants have.
pub fn column_dim(c: Column) -> Option<Dim> {
    match c {
        Column::Theta | Column::Alpha => Some(Dim::Angle),
        Column::D | Column::A => Some(Dim::Length),
        Column::Limits | Column::Vmax | Column::Amax => None,
    }
}

/// What the static check needs to know of one row.
pub struct RowShape<'a> {
    /// Revolute, prismatic or fixed.
    pub joint: Option<JointKind>,
    /// The variable, if any.
    pub variable: Option<Variable<'a>>,
    /// (column, cell) pairs of the constant cells.
    pub constants: Vec<(Column, &'a Expr)>,
    /// The limits cell.
    pub limits: Option<&'a Expr>,
    /// The velocity and acceleration limit cells.
    pub rates: Vec<(Column, &'a Expr)>,
}

/// Classifies a row's cells; errors for a variable outside θ/d, two variables, limits on a fixed row.
pub fn row_shape<'a>(
    cols: &[Column],
    row: &'a DhRowSyntax,
    bound: &dyn Fn(&str) -> bool,
) -> Result<RowShape<'a>, Vec<Diag>> {
    let mut errors = Vec::new();
    if row.cells.len() != cols.len() {
        return Err(vec![Diag::error(
            "robo::dh::row_length",
            format!("this row has {} cells, the header {}", row.cells.len(), cols.len()),
            row.span,
            format!("{} cells", row.cells.len()),
        )
        .with_help("every row has one cell per column of the header")]);
    }
    let mut shape = RowShape { joint: None, variable: None, constants: Vec::new(), limits: None, rates: Vec::new() };
    for (col, cell) in cols.iter().zip(&row.cells) {
        match col {
            Column::Limits => shape.limits = Some(cell),
            Column::Vmax | Column::Amax => shape.rates.push((*col, cell)),
            Column::Theta | Column::D => match variable_of(cell, bound) {
                Some(v) => {
                    if let Some(first) = &shape.variable {
                        errors.push(
                            Diag::error(
                                "robo::dh::two_variables",
                                "a row with two joint variables",
                                v.span,
                                "second variable",
                            )
                            .with_label(first.span, "first variable")
                            .with_help("a joint is revolute (variable in θ) or prismatic (variable in d), not both"),
                        );
                    } else {
                        shape.joint =
                            Some(if *col == Column::Theta { JointKind::Revolute } else { JointKind::Prismatic });
                        shape.variable = Some(v);
                    }
                }
                None => shape.constants.push((*col, cell)),
            },
            Column::A | Column::Alpha => {
                if let Some(v) = variable_of(cell, &|n| bound(n) || !n.starts_with('q')) {
                    errors.push(
                        Diag::error(
                            "robo::dh::variable_column",
                            format!(
                                "a joint variable `{}` in the {} column",
                                v.name,
                                if *col == Column::A { "a" } else { "alpha" }
                            ),
                            v.span,
                            "only θ or d vary",
                        )
                        .with_help("joint variables stand in the theta column (revolute) or the d column (prismatic)"),
                    );
                } else {
                    shape.constants.push((*col, cell));
                }
            }
        }
    }
    if errors.is_empty() {
        Ok(shape)
    } else {
        Err(errors)
    }
}

/// Builds the engine robot of a table whose cells are already numbers.
pub fn build_dh(
    name: &str,
    convention: Convention,
    rows: Vec<DhRow>,
    base: Iso,
    tool: Iso,
) -> Result<RobotValue, String> {
    let robot = dh::robot_from_dh(name, convention, &rows, base, tool).map_err(|e| format!("{e:?}"))?;
    Ok(RobotValue {
        robot,
        title: None,
        dh: Some(DhTable { convention, rows }),
        configs: Vec::new(),
        collision_radius: None,
        symbolic: None,
    })
}

/// The convention named after `dh`, or the error.
pub fn convention_of(conv: &Option<Ident>, span: Span) -> Result<Convention, Diag> {
    match conv.as_ref().map(|c| &*c.name) {
        Some("standard") => Ok(Convention::Standard),
        Some("modified") => Ok(Convention::Modified),
        Some(other) => Err(Diag::error(
            "robo::dh::convention",
            format!("unknown DH convention `{other}`"),
            conv.as_ref().map(|c| c.span).unwrap_or(span),
            "not a convention",
        )
        .with_help("write `dh standard { … }` (Rz·Tz·Tx·Rx) or `dh modified { … }` (Craig: Tx·Rx·Rz·Tz)")),
        None => Err(Diag::error("robo::dh::convention", "a DH table needs its convention", span, "which convention?")
            .with_help("write `dh standard { … }` (Rz·Tz·Tx·Rx) or `dh modified { … }` (Craig: Tx·Rx·Rz·Tz)")),
    }
}

/// What building a robot needs from its surroundings: the values of cell expressions and of names, and a
/// place for warnings. The evaluator provides it; building needs nothing else of it.
pub trait Cells {
    /// How evaluation stops (an error, or the evaluator's own reasons).
    type Stop: From<Diag>;
    /// The value of a cell or setting.
    fn eval(&mut self, e: &Expr) -> Result<Value, Self::Stop>;
    /// The value bound to a name, if any.
    fn lookup(&self, name: &str) -> Option<Value>;
    /// Reports a warning found while building.
    fn warn(&mut self, d: &Diag);
    /// Reads a binary file the definition names (a mesh), relative to the script, through the capability
    /// boundary; `span` is where it is named.
    fn read_bytes(&mut self, path: &str, span: crate::syntax::Span) -> Result<Vec<u8>, Diag>;
}

/// Evaluates a robot definition into a robot value (the checker has validated its shape).
pub fn build<C: Cells>(cx: &mut C, def: &RobotDef) -> Result<RobotValue, C::Stop> {
    let name = def.name.name.to_string();
    let mut value: Option<RobotValue> = None;
    if let Some(from) = &def.from {
        match cx.lookup(&from.name) {
            Some(Value::Robot(r)) => {
                let mut v = (*r).clone();
                v.robot.name = name.clone();
                value = Some(v);
            }
            Some(other) => {
                return Err(Diag::error(
                    "robo::type::robot",
                    format!("`{}` is {}, not a robot", from.name, other.ty().phrase()),
                    from.span,
                    "not a robot",
                )
                .into())
            }
            None => {
                return Err(Diag::error(
                    "robo::name::unknown",
                    format!("unknown robot `{}`", from.name),
                    from.span,
                    "not defined",
                )
                .into())
            }
        }
    }
    let mut base = value.as_ref().map(|v| v.robot.base).unwrap_or_else(Iso::identity);
    let mut tool = value.as_ref().map(|v| v.robot.tool).unwrap_or_else(Iso::identity);
    let mut configs: Vec<(String, DVector<f64>, Span)> = Vec::new();
    let mut table: Option<(Convention, Vec<DhRow>, Span)> = None;
    #[allow(clippy::type_complexity)]
    let mut dyn_rows: Vec<(Vec<(dynamics_table::DynColumn, Value, Span)>, Span)> = Vec::new();
    let mut gravity: Option<nalgebra::Vector3<f64>> = None;
    let mut collision_radius = value.as_ref().and_then(|v| v.collision_radius);
    let mut sym: SymCells = value.as_ref().and_then(|v| v.symbolic.as_deref().cloned()).unwrap_or_default();
    for item in &def.items {
        match item {
            RobotItem::Dynamics { header, rows, span } => {
                let cols = dynamics_table::columns(header, *span).map_err(|mut e| e.remove(0))?;
                for row in rows {
                    if row.cells.len() != cols.len() {
                        return Err(Diag::error(
                            "robo::dynamics::row_length",
                            format!("this row has {} cells, the header {}", row.cells.len(), cols.len()),
                            row.span,
                            format!("{} cells", row.cells.len()),
                        )
                        .into());
                    }
                    let mut cells = Vec::new();
                    for (col, cell) in cols.iter().zip(&row.cells) {
                        cells.push((*col, cx.eval(cell)?, cell.span));
                    }
                    dynamics_table::take_symbols(&mut cells, &mut sym)?;
                    dyn_rows.push((cells, row.span));
                }
            }
            RobotItem::Gravity(e) => match cx.eval(e)? {
                Value::Vector(g) if g.len() == 3 => gravity = Some(nalgebra::Vector3::new(g[0], g[1], g[2])),
                Value::Sym(g) if matches!(&*g, SymValue::Matrix(m) if (m.rows, m.cols) == (3, 1)) => {
                    let SymValue::Matrix(m) = &*g else { unreachable!("matched a matrix") };
                    sym.gravity = Some([m.data[0].clone(), m.data[1].clone(), m.data[2].clone()]);
                    gravity = Some(nalgebra::Vector3::zeros());
                }
                other => {
                    return Err(Diag::error(
                        "robo::robot::gravity",
                        format!("gravity is an acceleration [gx, gy, gz] (m/s²), found {}", other.ty().phrase()),
                        e.span,
                        "not [gx, gy, gz]",
                    )
                    .into())
                }
            },
            RobotItem::Collision(what, e) => {
                if &*what.name != "radius" {
                    return Err(Diag::error(
                        "robo::robot::collision",
                        format!("unknown collision setting `{}`", what.name),
                        what.span,
                        "not a setting",
                    )
                    .with_help("write `collision radius 0.05`: a capsule of that radius per link")
                    .into());
                }
                match cx.eval(e)? {
                    Value::Num(r) if r > 0.0 => collision_radius = Some(r),
                    other => {
                        return Err(Diag::error(
                            "robo::robot::collision",
                            format!(
                                "the collision radius is a length > 0, found {}",
                                crate::value::Printer::default().format(&other, 0)
                            ),
                            e.span,
                            "not > 0",
                        )
                        .into())
                    }
                }
            }
            RobotItem::Base(e) | RobotItem::Tool(e) => {
                let v = cx.eval(e)?;
                let Value::Pose(p) = v else {
                    return Err(Diag::error(
                        "robo::type::pose",
                        format!("`base` and `tool` are poses, found {}", v.ty().phrase()),
                        e.span,
                        "not a pose",
                    )
                    .with_help("for example `base trans(0, 0, 0.5)` or `tool trans(0, 0, 0.1) * rotz(-45deg)`")
                    .into());
                };
                if matches!(item, RobotItem::Base(_)) {
                    base = *p;
                } else {
                    tool = *p;
                }
            }
            RobotItem::Config(n, e) => {
                let v = cx.eval(e)?;
                let Value::Vector(q) = v else {
                    return Err(Diag::error(
                        "robo::type::config",
                        format!("a configuration is a vector of joint values, found {}", v.ty().phrase()),
                        e.span,
                        "not a vector",
                    )
                    .into());
                };
                configs.push((n.name.to_string(), (*q).clone(), e.span));
            }
            RobotItem::Dh { convention, header, rows, span } => {
                let conv = convention_of(convention, *span)?;
                let cols = header_columns(header, *span).map_err(|mut e| e.remove(0))?;
                let mut out = Vec::new();
                for (k, row) in rows.iter().enumerate() {
                    let bound = |n: &str| cx.lookup(n).is_some() || crate::value::constant(n).is_some();
                    let shape = row_shape(&cols, row, &bound).map_err(|mut e| e.remove(0))?;
                    let mut r = DhRow {
                        theta: 0.0,
                        d: 0.0,
                        a: 0.0,
                        alpha: 0.0,
                        joint: shape.joint,
                        name: format!("q{}", k + 1),
                        limits: None,
                        vmax: None,
                        amax: None,
                    };
                    for (col, cell) in &shape.constants {
                        let x = match number_or_symbol(cx, cell)? {
                            Ok(x) => x,
                            Err(e) => {
                                let c = match col {
                                    Column::Theta => 0,
                                    Column::D => 1,
                                    Column::A => 2,
                                    _ => 3,
                                };
                                sym.dh.push((k, c, e));
                                0.0
                            }
                        };
                        match col {
                            Column::Theta => r.theta = x,
                            Column::D => r.d = x,
                            Column::A => r.a = x,
                            Column::Alpha => r.alpha = x,
                            Column::Limits | Column::Vmax | Column::Amax => {}
                        }
                    }
                    if let Some(var) = &shape.variable {
                        r.name = var.name.to_string();
                        let offset = match var.offset {
                            // `q1 + theta0` with a symbolic offset: the symbol goes to the joint's own column
                            Some((sign, e)) => match number_or_symbol(cx, e)? {
                                Ok(x) => sign * x,
                                Err(x) => {
                                    let col = if shape.joint == Some(JointKind::Revolute) { 0 } else { 1 };
                                    sym.dh.push((k, col, x.scale(sign)));
                                    0.0
                                }
                            },
                            None => 0.0,
                        };
                        match shape.joint {
                            Some(JointKind::Revolute) => r.theta = offset,
                            _ => r.d = offset,
                        }
                    }
                    for (col, cell) in &shape.rates {
                        if matches!(&cell.kind, ExprKind::Name(n) if &**n == "none") {
                            continue;
                        }
                        let x = number(cx, cell)?;
                        if !(x > 0.0 && x.is_finite()) {
                            return Err(Diag::error(
                                "robo::dh::rate",
                                format!(
                                    "a {} limit must be positive, found {}",
                                    col_word(*col),
                                    crate::value::format_number(x)
                                ),
                                cell.span,
                                "not positive",
                            )
                            .with_help("write `none` where a joint has no such limit")
                            .into());
                        }
                        if *col == Column::Vmax {
                            r.vmax = Some(x);
                        } else {
                            r.amax = Some(x);
                        }
                    }
                    if let Some(cell) = shape.limits {
                        if !matches!(&cell.kind, ExprKind::Name(n) if &**n == "none") {
                            match cx.eval(cell)? {
                                Value::Range(lim) if lim[0] <= lim[1] => r.limits = Some((lim[0], lim[1])),
                                Value::Range(..) => {
                                    return Err(Diag::error(
                                        "robo::dh::limits",
                                        "the lower limit is above the upper one",
                                        cell.span,
                                        "lo > hi",
                                    )
                                    .into())
                                }
                                other => {
                                    return Err(Diag::error(
                                        "robo::dh::limits",
                                        format!("limits are a range `lo..hi`, found {}", other.ty().phrase()),
                                        cell.span,
                                        "not a range",
                                    )
                                    .with_help("for example `-170deg..170deg`, or `none` for a fixed row")
                                    .into())
                                }
                            }
                        }
                    }
                    out.push(r);
                }
                table = Some((conv, out, *span));
            }
        }
    }
    let mut v = match (table, value) {
        (Some((conv, rows, span)), None) => build_dh(&name, conv, rows, base, tool)
            .map_err(|e| Diag::error("robo::dh::invalid", format!("cannot build the chain: {e}"), span, ""))?,
        (None, Some(mut v)) => {
            v.robot = v.robot.with_base_tool(base, tool);
            v
        }
        (Some((_, _, span)), Some(_)) => {
            return Err(Diag::error(
                "robo::robot::from",
                "a robot made `from` another takes its chain; it cannot have a DH table too",
                span,
                "second chain",
            )
            .into())
        }
        (None, None) => {
            return Err(Diag::error(
                "robo::robot::empty",
                format!("robot `{name}` has no joints"),
                def.name.span,
                "no chain",
            )
            .with_help("give it a table `dh standard { | theta | d | a | alpha | … }` or build it `from` another robot")
            .into())
        }
    };
    v.title = def.title.clone().or(v.title);
    let no_symbols = sym.dh.is_empty()
        && sym.mass.is_empty()
        && sym.com.is_empty()
        && sym.inertia.is_empty()
        && sym.gravity.is_none();
    v.symbolic = if no_symbols { None } else { Some(Rc::new(sym)) };
    v.collision_radius = collision_radius;
    if !dyn_rows.is_empty() {
        let (links, warnings) = dynamics_table::links(v.robot.n(), v.robot.links().to_vec(), &dyn_rows)?;
        for w in &warnings {
            cx.warn(w);
        }
        v.robot = v.robot.clone().with_links(links);
    }
    if let Some(g) = gravity {
        v.robot.gravity = g;
    }
    for (n, q, span) in configs {
        if q.len() != v.robot.n() {
            return Err(Diag::error(
                "robo::robot::config",
                format!(
                    "configuration `{n}` has {} values, the robot has {} joint{}",
                    q.len(),
                    v.robot.n(),
                    if v.robot.n() == 1 { "" } else { "s" }
                ),
                span,
                format!("{} values", q.len()),
            )
            .into());
        }
        v.configs.retain(|(m, _)| *m != n);
        v.configs.push((n, q));
    }
    Ok(v)
}

fn number<C: Cells>(cx: &mut C, e: &Expr) -> Result<f64, C::Stop> {
    let v = cx.eval(e)?;
    number_value(v, e)
}

/// A DH cell's number, or its expression when it is bound to a symbol (evaluated once).
fn number_or_symbol<C: Cells>(cx: &mut C, e: &Expr) -> Result<Result<f64, robo_engine::symbolic::Expr>, C::Stop> {
    let v = cx.eval(e)?;
    if let Some(x) = match &v {
        Value::Sym(s) => s.scalar(),
        _ => None,
    } {
        return Ok(Err(x.clone()));
    }
    number_value(v, e).map(Ok)
}

fn number_value<S: From<Diag>>(v: Value, e: &Expr) -> Result<f64, S> {
    match v {
        Value::Num(x) => Ok(x),
        other => Err(Diag::error(
            "robo::dh::cell",
            format!("a DH cell is a number, found {}", other.ty().phrase()),
            e.span,
            "not a number",
        )
        .into()),
    }
}

fn col_word(c: Column) -> &'static str {
    if c == Column::Vmax {
        "velocity"
    } else {
        "acceleration"
    }
}
