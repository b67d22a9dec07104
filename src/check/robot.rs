//! Checking a `robot NAME { … }` block: its DH and dynamics tables (by the same column and row rules the
//! builder uses, `robots::header_columns`, `robots::row_shape`), settings, configurations and its fields.

use super::*;

impl Checker {
    pub(super) fn robot(&mut self, def: &RobotDef, top: bool) {
        use crate::robots::{self, Column};
        if !top {
            self.error(Diag::error(
                "robo::robot::nested",
                "robots are defined at the top level of a script",
                def.name.span,
                "inside a block",
            ));
        }
        let mut configs: Vec<String> = Vec::new();
        let (mut revolute_table, mut all_revolute, mut inherited_revolute) = (false, true, None);
        if let Some(from) = &def.from {
            match self.lookup(&from.name).cloned() {
                Some(info) if info.ty == Some(Type::Robot) || info.ty.is_none() => {
                    inherited_revolute = info.revolute;
                    if let Some(c) = &info.configs {
                        configs.extend(c.iter().cloned());
                    }
                }
                Some(info) => {
                    let t = info.ty.unwrap_or(Type::Num);
                    self.error(Diag::error(
                        "robo::type::robot",
                        format!("`{}` is {}, not a robot", from.name, t.phrase()),
                        from.span,
                        "not a robot",
                    ));
                }
                None => self.unknown_name(&from.name, from.span),
            }
        }
        let mut tables = 0;
        for item in &def.items {
            match item {
                RobotItem::Base(e) | RobotItem::Tool(e) => {
                    let info = self.expr(e);
                    if let Some(t) = info.ty.filter(|t| *t != Type::Pose) {
                        self.error(
                            Diag::error(
                                "robo::type::pose",
                                format!("`base` and `tool` are poses, found {}", t.phrase()),
                                e.span,
                                format!("this is {}", t.phrase()),
                            )
                            .with_help("for example `base trans(0, 0, 0.5)` or `tool trans(0, 0, 0.1) * rotz(-45deg)`"),
                        );
                    }
                }
                RobotItem::Dynamics { header, rows, span } => {
                    use crate::robots::dynamics_table;
                    let header_span = match (header.first(), header.last()) {
                        (Some(a), Some(b)) => a.span.to(b.span),
                        _ => *span,
                    };
                    match dynamics_table::columns(header, header_span) {
                        Err(errs) => self.errors.extend(errs),
                        Ok(cols) => {
                            for row in rows {
                                if row.cells.len() != cols.len() {
                                    self.error(
                                        Diag::error(
                                            "robo::dynamics::row_length",
                                            format!(
                                                "this row has {} cells, the header {}",
                                                row.cells.len(),
                                                cols.len()
                                            ),
                                            row.span,
                                            format!("{} cells", row.cells.len()),
                                        )
                                        .with_help("every row has one cell per column of the header"),
                                    );
                                    continue;
                                }
                                for (col, cell) in cols.iter().zip(&row.cells) {
                                    let info = self.expr(cell);
                                    let name = format!("{col:?}").to_lowercase();
                                    self.expect_dim(cell, info, dynamics_table::column_dim(*col), &name);
                                }
                            }
                        }
                    }
                }
                RobotItem::Gravity(e) | RobotItem::Collision(_, e) => {
                    self.expr(e);
                }
                RobotItem::Config(n, e) => {
                    let info = self.expr(e);
                    if let Some(t) = info.ty.filter(|t| *t != Type::Vector) {
                        self.error(Diag::error(
                            "robo::type::config",
                            format!("a configuration is a vector of joint values, found {}", t.phrase()),
                            e.span,
                            "not a vector",
                        ));
                    }
                    configs.push(n.name.to_string());
                }
                RobotItem::Dh { convention, header, rows, span } => {
                    tables += 1;
                    if tables == 2 || def.from.is_some() {
                        self.error(
                            Diag::error(
                                "robo::robot::from",
                                "a robot has one chain: this is a second one",
                                *span,
                                "second chain",
                            )
                            .with_help(
                                "a robot made `from` another takes its chain; define a new robot for a new table",
                            ),
                        );
                    }
                    if let Err(d) = robots::convention_of(convention, *span) {
                        self.error(d);
                    }
                    let header_span = match (header.first(), header.last()) {
                        (Some(a), Some(b)) => a.span.to(b.span),
                        _ => *span,
                    };
                    let cols = match robots::header_columns(header, header_span) {
                        Ok(c) => c,
                        Err(errs) => {
                            self.errors.extend(errs);
                            continue;
                        }
                    };
                    let mut joints = 0;
                    let mut row_errors = false;
                    revolute_table = true;
                    for row in rows {
                        let bound = |n: &str| self.lookup(n).is_some() || builtins::constant(n).is_some();
                        let shape = match robots::row_shape(&cols, row, &bound) {
                            Ok(s) => s,
                            Err(errs) => {
                                self.errors.extend(errs);
                                row_errors = true;
                                continue;
                            }
                        };
                        if shape.joint.is_some() {
                            joints += 1;
                        }
                        if shape.joint == Some(robo_engine::model::JointKind::Prismatic) {
                            all_revolute = false;
                        }
                        for (col, cell) in &shape.constants {
                            let info = self.expr(cell);
                            self.expect_dim(cell, info, robots::column_dim(*col), col_name(*col));
                        }
                        if let Some(v) = &shape.variable {
                            if let Some((_, off)) = v.offset {
                                let info = self.expr(off);
                                let col = if shape.joint == Some(robo_engine::model::JointKind::Revolute) {
                                    Column::Theta
                                } else {
                                    Column::D
                                };
                                self.expect_dim(off, info, robots::column_dim(col), col_name(col));
                            }
                        }
                        for (col, cell) in &shape.rates {
                            if matches!(&cell.kind, ExprKind::Name(n) if &**n == "none") {
                                continue;
                            }
                            let info = self.expr(cell);
                            if let Some(t) = info.ty.filter(|t| *t != Type::Num) {
                                self.error(
                                    Diag::error(
                                        "robo::dh::rate",
                                        format!("{} is a number per joint, found {}", col_name(*col), t.phrase()),
                                        cell.span,
                                        "not a number",
                                    )
                                    .with_help("in rad/s (rad/s²) for revolute joints, m/s (m/s²) for prismatic ones"),
                                );
                            }
                        }
                        if let Some(cell) = shape.limits {
                            if matches!(&cell.kind, ExprKind::Name(n) if &**n == "none") {
                                continue;
                            }
                            let info = self.expr(cell);
                            if let Some(t) = info.ty.filter(|t| *t != Type::Range) {
                                self.error(
                                    Diag::error(
                                        "robo::dh::limits",
                                        format!("limits are a range `lo..hi`, found {}", t.phrase()),
                                        cell.span,
                                        "not a range",
                                    )
                                    .with_help("for example `-170deg..170deg`, or `none` for a fixed row"),
                                );
                            }
                            let expected = match shape.joint {
                                Some(robo_engine::model::JointKind::Revolute) => Some(Dim::Angle),
                                Some(robo_engine::model::JointKind::Prismatic) => Some(Dim::Length),
                                None => None,
                            };
                            if shape.joint.is_none() {
                                self.error(
                                    Diag::error(
                                        "robo::dh::limits",
                                        "a fixed row (no joint variable) has no limits",
                                        cell.span,
                                        "no joint here",
                                    )
                                    .with_help("write `none` in the limits cell of a fixed row"),
                                );
                            } else if let (Some(found), Some(exp)) = (info.dim, expected) {
                                if found != exp {
                                    let kind = if exp == Dim::Angle { "revolute" } else { "prismatic" };
                                    self.error(
                                        Diag::error(
                                            "robo::dh::limits_unit",
                                            format!(
                                                "the limits of a {kind} joint are {}s, found {}",
                                                exp,
                                                found.phrase()
                                            ),
                                            cell.span,
                                            format!("this is {}", found.phrase()),
                                        )
                                        .with_help(format!(
                                            "write them with {}, e.g. {}",
                                            exp.units(),
                                            if exp == Dim::Angle { "`-170deg..170deg`" } else { "`0.3m..1.2m`" }
                                        )),
                                    );
                                }
                            }
                        }
                    }
                    if joints == 0 && !rows.is_empty() && !row_errors {
                        self.error(Diag::error("robo::dh::no_joints", "this DH table has no joint variable", *span, "no joints")
                            .with_help("a joint variable is a name such as `q1` in the theta column (revolute) or the d column (prismatic)"));
                    }
                    if rows.is_empty() {
                        self.error(
                            Diag::error("robo::dh::empty", "this DH table has no rows", *span, "empty")
                                .with_help("after the header, one row per link: | q1 | 0 | 1m | 0 |"),
                        );
                    }
                }
            }
        }
        if tables == 0 && def.from.is_none() {
            self.error(
                Diag::error(
                    "robo::robot::empty",
                    format!("robot `{}` has no joints", def.name.name),
                    def.name.span,
                    "no chain",
                )
                .with_help(
                    "give it a table `dh standard { | theta | d | a | alpha | … }` or build it `from` another robot",
                ),
            );
        }
        let revolute = if revolute_table { Some(all_revolute) } else { inherited_revolute };
        self.define(
            &def.name.name,
            Info { ty: Some(Type::Robot), configs: Some(Rc::new(configs)), revolute, ..Info::default() },
        );
    }

    pub(super) fn robot_field(&mut self, info: Info, name: &Ident, target_span: Span) -> ExprInfo {
        let f = &*name.name;
        let ty = match f {
            "n" => Some(Type::Num),
            "limits" => Some(Type::Matrix),
            "vmax" | "amax" => Some(Type::Vector),
            "base" | "tool" => Some(Type::Pose),
            "name" | "title" | "structure" => Some(Type::Str),
            "modified" => Some(Type::Robot),
            _ => match &info.configs {
                Some(c) if c.iter().any(|x| x == f) => {
                    let dim = if info.revolute == Some(true) { Some(Dim::Angle) } else { None };
                    return ExprInfo { ty: Some(Type::Vector), dim };
                }
                Some(c) => {
                    let mut names: Vec<String> = crate::value::ROBOT_FIELDS.iter().map(|s| s.to_string()).collect();
                    names.extend(c.iter().cloned());
                    let mut d = Diag::error(
                        "robo::field::unknown",
                        format!("a robot has no field `{f}`"),
                        name.span,
                        "unknown field",
                    )
                    .with_label(target_span, "this is a robot");
                    d.help = Some(match did_you_mean(f, names.iter().map(|s| s.as_str())) {
                        Some(s) => format!("did you mean `.{s}`?"),
                        None => {
                            format!("fields: {}", names.iter().map(|x| format!(".{x}")).collect::<Vec<_>>().join(", "))
                        }
                    });
                    self.error(d);
                    None
                }
                None => None,
            },
        };
        ExprInfo { ty, dim: None }
    }
}

fn col_name(c: crate::robots::Column) -> &'static str {
    use crate::robots::Column;
    match c {
        Column::Theta => "theta",
        Column::D => "d",
        Column::A => "a",
        Column::Alpha => "alpha",
        Column::Limits => "limits",
        Column::Vmax => "vmax",
        Column::Amax => "amax",
    }
}
