//! From source text to the AST: runs the pest grammar and maps its errors to diagnostics in plain words.

use std::collections::HashMap;
use std::rc::Rc;

use pest::iterators::Pair;
use pest::Parser;
use pest_derive::Parser;

use super::ast::*;
use super::units;
use crate::diag::Diag;

#[derive(Parser)]
#[grammar = "../grammar/robo.pest"]
struct RoboParser;

/// Parses a whole program. On failure returns every diagnostic found (syntax errors stop at the first).
pub fn parse_program(text: &str, file: u32) -> Result<Program, Vec<Diag>> {
    let mut pairs = match RoboParser::parse(Rule::program, text) {
        Ok(p) => p,
        Err(e) => return Err(vec![syntax_error(e, text, file)]),
    };
    let program = pairs.next().expect("the grammar always yields a program");
    let mut b = Builder { file, errors: Vec::new() };
    let mut stmts = Vec::new();
    for pair in program.into_inner() {
        if pair.as_rule() != Rule::EOI {
            stmts.push(b.stmt(pair));
        }
    }
    if b.errors.is_empty() {
        Ok(Program { stmts })
    } else {
        Err(b.errors)
    }
}

/// A phrase for a grammar rule, as users should read it.
pub fn phrase_for_rule(rule: &str) -> Option<&'static str> {
    Some(match rule {
        "expr" | "or_expr" | "and_expr" | "not_expr" | "cmp_expr" | "range_expr" | "add_expr" | "mul_expr"
        | "unary_expr" | "pow_expr" | "postfix_expr" | "primary" => "an expression",
        _ => return None,
    })
}

fn rule_phrase(rule: &Rule) -> &'static str {
    match rule {
        Rule::EOI => "the end of the statement",
        Rule::expr
        | Rule::or_expr
        | Rule::and_expr
        | Rule::not_expr
        | Rule::cmp_expr
        | Rule::range_expr
        | Rule::add_expr
        | Rule::mul_expr
        | Rule::unary_expr
        | Rule::pow_expr
        | Rule::postfix_expr
        | Rule::paren
        | Rule::if_expr
        | Rule::expr_stmt => "an expression",
        Rule::number | Rule::digits => "a number",
        Rule::unit => "a unit such as `mm` or `deg`",
        Rule::string | Rule::str_inner => "a string in double quotes",
        Rule::ident | Rule::kw_name => "a name",
        Rule::list => "a list `[…]`",
        Rule::call_args => "an argument list `(…)`",
        Rule::index_args | Rule::index => "an index `[…]`",
        Rule::field => "a field `.name`",
        Rule::transpose => "`'`",
        Rule::block | Rule::value_block => "a block `{ … }`",
        Rule::params => "parameter names",
        Rule::arg | Rule::kwarg => "an argument",
        Rule::slice | Rule::slice_all => "a slice",
        Rule::op_or => "`or`",
        Rule::op_and => "`and`",
        Rule::op_not => "`not`",
        Rule::op_approx => "`≈`",
        Rule::op_cmp => "a comparison",
        Rule::op_range => "`..`",
        Rule::op_add | Rule::op_mul | Rule::op_pow => "an operator",
        Rule::op_neg => "`-`",
        Rule::kw_let | Rule::let_stmt => "`let`",
        Rule::kw_fn | Rule::fn_stmt => "`fn`",
        Rule::kw_for | Rule::for_stmt => "`for`",
        Rule::kw_while | Rule::while_stmt => "`while`",
        Rule::kw_break | Rule::break_stmt => "`break`",
        Rule::kw_continue | Rule::continue_stmt => "`continue`",
        Rule::fn_block => "a function body `{ … }`",
        Rule::kw_in => "`in`",
        Rule::kw_if | Rule::if_stmt => "`if`",
        Rule::kw_else => "`else`",
        Rule::kw_print | Rule::print_stmt => "`print`",
        Rule::kw_check | Rule::check_stmt => "`check`",
        Rule::kw_tol => "`tol`",
        Rule::kw_use | Rule::use_stmt => "`use`",
        Rule::kw_set | Rule::set_stmt => "`set`",
        Rule::kw_true | Rule::kw_false => "a boolean",
        Rule::assign_stmt => "an assignment",
        Rule::program | Rule::stmt => "a statement",
        Rule::keyword => "a keyword",
        Rule::robot_stmt | Rule::ctx_robot => "`robot`",
        Rule::world_stmt | Rule::ctx_world => "`world`",
        Rule::map_stmt | Rule::ctx_map => "`map`",
        Rule::world_body => "a world block `{ … }`",
        Rule::world_item => "an obstacle such as `box size: [x, y, z] at: POSE`",
        Rule::robot_body => "a robot block `{ … }`",
        Rule::dh_block | Rule::ctx_dh => "`dh standard { … }`",
        Rule::dh_conv => "`standard` or `modified`",
        Rule::dh_row => "a table row `| … |`",
        Rule::dh_cell => "a table cell",
        Rule::base_item | Rule::ctx_base => "`base`",
        Rule::tool_item | Rule::ctx_tool => "`tool`",
        Rule::config_item | Rule::ctx_config => "`config`",
        Rule::ctx_from => "`from`",
        Rule::dynamics_block | Rule::ctx_dynamics => "`dynamics { … }`",
        Rule::gravity_item | Rule::ctx_gravity => "`gravity`",
        Rule::collision_item | Rule::ctx_collision => "`collision`",
        Rule::exercise_stmt | Rule::ctx_exercise => "`exercise`",
        Rule::param_stmt | Rule::ctx_param => "`param`",
        Rule::task_stmt | Rule::ctx_task => "`task`",
        Rule::task_points | Rule::ctx_points => "`points N`",
        Rule::task_tol => "`tol X`",
        Rule::ctx_hidden => "`hidden`",
        Rule::hint_clause | Rule::ctx_hint => "`hint \"text\" when VALUE`",
        Rule::ctx_when => "`when`",
        Rule::answer_stmt | Rule::ctx_answer => "`answer`",
        Rule::student_stmt | Rule::ctx_id => "`id \"…\"`",
        _ => "something else",
    }
}

fn syntax_error(e: pest::error::Error<Rule>, text: &str, file: u32) -> Diag {
    use pest::error::{ErrorVariant, InputLocation};
    let pos = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    // The offending token: up to the next whitespace or bracket, at least one char.
    let rest = &text[pos..];
    let found_len = if rest.is_empty() {
        0
    } else {
        let first = rest.chars().next().map(char::len_utf8).unwrap_or(1);
        let word: usize =
            rest.char_indices().take_while(|(_, c)| c.is_alphanumeric() || *c == '_').map(|(_, c)| c.len_utf8()).sum();
        word.max(first)
    };
    let found = match rest.chars().next() {
        None => "the end of the input".to_string(),
        Some('\n') | Some('\r') => "the end of the line".to_string(),
        Some(_) => format!("`{}`", &rest[..found_len]),
    };
    let span = Span { file, start: pos as u32, end: (pos + found_len) as u32 };
    let positives: Vec<Rule> = match &e.variant {
        ErrorVariant::ParsingError { positives, .. } => positives.clone(),
        ErrorVariant::CustomError { .. } => vec![],
    };
    // Tokens that would only continue an expression are summed up as "an operator": listing `'`, `..`,
    // `≈`, `.name`, `(…)` and `[…]` one by one helps nobody.
    let continues = |r: &Rule| {
        matches!(
            r,
            Rule::transpose
                | Rule::op_range
                | Rule::op_and
                | Rule::op_or
                | Rule::op_approx
                | Rule::op_cmp
                | Rule::field
                | Rule::call_args
                | Rule::index_args
                | Rule::op_add
                | Rule::op_mul
                | Rule::op_pow
                | Rule::unit
                | Rule::kw_tol
        )
    };
    let mut expected: Vec<&'static str> = Vec::new();
    if positives.iter().any(continues) {
        expected.push("an operator");
    }
    for r in positives.iter().filter(|r| !continues(r)) {
        expected.push(if *r == Rule::EOI { "the end of the statement" } else { rule_phrase(r) });
    }
    match opening_bracket(text, pos) {
        Some(('(', at)) if positives.iter().any(continues) => {
            // after a name (or a call, or an index) the parentheses are a call's arguments, else a group
            let before = text[..at].trim_end().chars().last();
            let call = before.is_some_and(|c| c.is_alphanumeric() || matches!(c, '_' | ')' | ']' | '\''));
            expected.push(if call { "`,` or `)`" } else { "`)`" })
        }
        Some(('[', _)) if positives.iter().any(continues) => expected.push("`,` or `]`"),
        None if positives.iter().any(continues) && !positives.contains(&Rule::EOI) => {
            expected.push("the end of the statement")
        }
        _ => {}
    }
    expected.dedup();
    expected.retain(|p| *p != "something else");
    let expected_text = match expected.len() {
        0 => String::new(),
        1 => expected[0].to_string(),
        n => format!("{} or {}", expected[..n - 1].join(", "), expected[n - 1]),
    };
    let message = if expected_text.is_empty() {
        format!("unexpected {found}")
    } else {
        format!("expected {expected_text}, found {found}")
    };
    let mut diag = Diag::error("robo::syntax", message, span, "here");
    let (help, label) = syntax_help(text, pos, file);
    diag.help = help;
    if let Some((s, l)) = label {
        diag = diag.with_label(s, l);
    }
    diag
}

/// The innermost bracket still open at `pos` (outside strings and comments): its char and offset.
fn opening_bracket(text: &str, pos: usize) -> Option<(char, usize)> {
    let mut stack: Vec<(char, usize)> = Vec::new();
    let mut in_str = false;
    let mut in_comment = false;
    let mut escaped = false;
    for (i, c) in text[..pos].char_indices() {
        if in_comment {
            in_comment = c != '\n';
            continue;
        }
        if in_str {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' || c == '\n' {
                in_str = false;
            }
            continue;
        }
        match c {
            '"' => in_str = true,
            '#' => in_comment = true,
            '(' | '[' | '{' => stack.push((c, i)),
            ')' | ']' | '}' => {
                stack.pop();
            }
            _ => {}
        }
    }
    stack.pop()
}

fn line_of(text: &str, pos: usize) -> usize {
    text[..pos].matches('\n').count() + 1
}

/// Advice for common slips, read off the text around the error, and an extra label if one helps.
fn syntax_help(text: &str, pos: usize, file: u32) -> (Option<String>, Option<(Span, String)>) {
    let before = text[..pos].trim_end();
    let rest = &text[pos..];
    let help = |s: &str| (Some(s.to_string()), None);
    if rest.starts_with('"') && !rest.lines().next().unwrap_or("")[1..].contains('"') {
        return help("this string is not closed: strings end with `\"` on the same line");
    }
    if rest.starts_with('\'') {
        if before.ends_with(|c: char| c.is_whitespace() || c == '(' || c == ',')
            || before.is_empty()
            || before.ends_with("print")
        {
            return help("strings use double quotes: \"text\"");
        }
        return help("`'` transposes the value before it; strings use double quotes");
    }
    // the statements of exercises and answers files have fixed shapes: say them
    let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let first_word: String =
        text[line_start..].trim_start().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
    match first_word.as_str() {
        "task" => {
            return help(
                "a task reads `task ID \"what it asks\" points N tol X hidden = expected` (points, tol and hidden \
                 may be left out; N is a positive number)",
            )
        }
        "hint" => return help("a hint follows its task: `hint \"text\" when VALUE`"),
        "answer" if before.trim_start().starts_with("answer") && !before.contains('=') => {
            return help("an answer reads `answer ID = value`, ID being the task's id")
        }
        "param" if !before.contains('=') => {
            return help("a parameter reads `param NAME = choose(0.5m..1m, step: 0.1m)` or `param NAME = value`")
        }
        _ => {}
    }
    if let Some((open, at)) = opening_bracket(text, pos) {
        let close = match open {
            '(' => ')',
            '[' => ']',
            _ => '}',
        };
        if rest.starts_with(';') && open == '[' {
            return help("write a matrix as a list of rows: [[1, 2], [3, 4]]");
        }
        let group = open == '('
            && !text[..at]
                .trim_end()
                .chars()
                .last()
                .is_some_and(|c| c.is_alphanumeric() || matches!(c, '_' | ')' | ']' | '\''));
        if rest.starts_with(',') && group {
            return help("parentheses group one expression; a vector is written [1, 2]");
        }
        if line_of(text, at) < line_of(text, pos) || rest.trim().is_empty() {
            let span = Span { file, start: at as u32, end: at as u32 + 1 };
            return (
                Some(format!("close the `{open}` with `{close}`")),
                Some((span, format!("this `{open}` is not closed"))),
            );
        }
    }
    if before.ends_with('}') && rest.trim().is_empty() && before.contains("if") {
        return help("an `if` used as a value needs an `else` branch");
    }
    if rest.starts_with('=') && !rest.starts_with("==") {
        return help("bind a name with `let name = value`; compare with `==`");
    }
    if rest.starts_with('/') && before.ends_with('/') || rest.starts_with("//") {
        return help("comments start with `#`: # a comment");
    }
    // `30 deg`: a unit written apart from its number
    let word: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
    if !word.is_empty()
        && crate::syntax::units::lookup(&word).is_some()
        && before.ends_with(|c: char| c.is_ascii_digit())
        && text[..pos].ends_with(char::is_whitespace)
    {
        let number: String = before.chars().rev().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
        let number: String = number.chars().rev().collect();
        return help(&format!("a unit follows its number without a space: `{number}{word}`"));
    }
    if rest.starts_with('*') && before.ends_with('*') {
        return help("powers are written `x^2`");
    }
    if rest.starts_with("&&") || rest.starts_with("||") || rest.starts_with('!') && !rest.starts_with("!=") {
        return help("logical operators are written `and`, `or`, `not`");
    }
    (None, None)
}

struct Builder {
    file: u32,
    errors: Vec<Diag>,
}

impl Builder {
    fn span(&self, pair: &Pair<Rule>) -> Span {
        let s = pair.as_span();
        Span { file: self.file, start: s.start() as u32, end: s.end() as u32 }
    }

    /// One `Rc` per name on this thread, across files: a name bound in a `use`d file and read in the script
    /// is then one pointer, and the evaluator's name comparison stops at the pointers.
    fn intern(&mut self, name: &str) -> Rc<str> {
        thread_local! {
            static NAMES: std::cell::RefCell<HashMap<Box<str>, Rc<str>>> = std::cell::RefCell::default();
        }
        NAMES.with_borrow_mut(|names| {
            if let Some(rc) = names.get(name) {
                return rc.clone();
            }
            // a bound on what a long run (a fuzzer, a REPL) keeps: forgetting only costs comparisons
            if names.len() >= 1 << 16 {
                names.clear();
            }
            let rc: Rc<str> = Rc::from(name);
            names.insert(name.into(), rc.clone());
            rc
        })
    }

    fn ident(&mut self, pair: Pair<Rule>) -> Ident {
        let span = self.span(&pair);
        Ident { name: self.intern(pair.as_str()), span }
    }

    fn stmt(&mut self, pair: Pair<Rule>) -> Stmt {
        let span = self.span(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        match rule {
            Rule::let_stmt => {
                inner.next(); // kw
                let name = self.ident(inner.next().unwrap());
                let value = self.expr(inner.next().unwrap());
                Stmt::Let { name, value, span }
            }
            Rule::assign_stmt => {
                let name = self.ident(inner.next().unwrap());
                let value = self.expr(inner.next().unwrap());
                Stmt::Assign { name, value, span, memo: Memo::default() }
            }
            Rule::fn_stmt => {
                inner.next();
                let name = self.ident(inner.next().unwrap());
                let mut params = Vec::new();
                let mut body = None;
                for p in inner {
                    match p.as_rule() {
                        Rule::params => {
                            for id in p.into_inner() {
                                params.push(self.ident(id));
                            }
                        }
                        Rule::fn_block => body = Some(self.fn_block(p)),
                        _ => body = Some(self.expr(p)),
                    }
                }
                Stmt::Fn(Rc::new(FnDef { name, params, body: body.unwrap(), span }))
            }
            Rule::for_stmt => {
                inner.next();
                let var = self.ident(inner.next().unwrap());
                inner.next(); // in
                let iter = self.expr(inner.next().unwrap());
                let body = self.block(inner.next().unwrap());
                Stmt::For { var, iter, body, span }
            }
            Rule::while_stmt => {
                inner.next();
                let cond = self.expr(inner.next().unwrap());
                let body = self.block(inner.next().unwrap());
                Stmt::While { cond, body, span }
            }
            Rule::break_stmt => Stmt::Break(span),
            Rule::continue_stmt => Stmt::Continue(span),
            Rule::if_stmt => {
                inner.next();
                let cond = self.expr(inner.next().unwrap());
                let then = self.block(inner.next().unwrap());
                let otherwise = inner.nth(1).map(|p| {
                    Box::new(if p.as_rule() == Rule::block { Stmt::Block(self.block(p)) } else { self.stmt(p) })
                });
                Stmt::If { cond, then, otherwise, span }
            }
            Rule::print_stmt => {
                inner.next();
                let args = inner.map(|p| self.expr(p)).collect();
                Stmt::Print { args, span }
            }
            Rule::check_stmt => {
                inner.next();
                let expr = self.expr(inner.next().unwrap());
                Stmt::Check { expr, span }
            }
            Rule::use_stmt => {
                inner.next();
                let s = inner.next().unwrap();
                let path_span = self.span(&s);
                let path = self.string(s);
                Stmt::Use { path, path_span, span }
            }
            Rule::set_stmt => {
                inner.next();
                let key = self.ident(inner.next().unwrap());
                let value = self.ident(inner.next().unwrap());
                Stmt::Set { key, value, span }
            }
            Rule::world_stmt | Rule::map_stmt => {
                inner.next(); // `world` or `map`
                let name = self.ident(inner.next().unwrap());
                let mut items = Vec::new();
                for item in inner.next().map(|b| b.into_inner()).into_iter().flatten() {
                    let span = self.span(&item);
                    let mut parts = item.into_inner();
                    let kind = self.ident(parts.next().unwrap());
                    // a world item's file name (`mesh "part.stl"`), a map item's value (`size [10, 10]`)
                    let (mut file, mut value, mut args) = (None, None, Vec::new());
                    for part in parts {
                        match part.as_rule() {
                            Rule::string => {
                                let s = self.span(&part);
                                file = Some((self.string(part), s));
                            }
                            Rule::kwarg => {
                                let mut kv = part.into_inner();
                                let key = kv.next().unwrap();
                                let key = Ident { name: self.intern(key.as_str()), span: self.span(&key) };
                                args.push((key, self.expr(kv.next().unwrap())));
                            }
                            _ => value = Some(self.expr(part)),
                        }
                    }
                    items.push(WorldItem { kind, file, value, args, span });
                }
                let def = Rc::new(WorldDef { name, items, span });
                if rule == Rule::map_stmt {
                    Stmt::Map(def)
                } else {
                    Stmt::World(def)
                }
            }
            Rule::robot_stmt => {
                inner.next(); // `robot`
                let name = self.ident(inner.next().unwrap());
                let mut title = None;
                let mut from = None;
                let mut items = Vec::new();
                while let Some(p) = inner.next() {
                    match p.as_rule() {
                        Rule::string => title = Some(self.string(p)),
                        Rule::ctx_from => from = Some(self.ident(inner.next().unwrap())),
                        Rule::robot_body => {
                            for item in p.into_inner() {
                                items.push(self.robot_item(item));
                            }
                        }
                        _ => {}
                    }
                }
                Stmt::Robot(Rc::new(RobotDef { name, title, from, items, span }))
            }
            Rule::exercise_stmt => {
                inner.next(); // `exercise`
                let t = inner.next().unwrap();
                let title_span = self.span(&t);
                let title = self.string(t);
                let body = self.block(inner.next().unwrap());
                Stmt::Exercise(Rc::new(ExerciseDef { title, title_span, body, span }))
            }
            Rule::param_stmt => {
                inner.next();
                let name = self.ident(inner.next().unwrap());
                let value = self.expr(inner.next().unwrap());
                Stmt::Param { name, value, span }
            }
            Rule::task_stmt => {
                inner.next(); // `task`
                let id = self.ident(inner.next().unwrap());
                let text = self.string(inner.next().unwrap());
                let (mut points, mut tol, mut hidden, mut expected, mut hints) = (None, None, false, None, Vec::new());
                for p in inner {
                    match p.as_rule() {
                        Rule::task_points => {
                            let n = p.into_inner().nth(1).unwrap();
                            points = Some(self.number(n));
                        }
                        Rule::task_tol => tol = Some(self.expr(p.into_inner().nth(1).unwrap())),
                        Rule::ctx_hidden => hidden = true,
                        Rule::hint_clause => {
                            let hspan = self.span(&p);
                            let mut h = p.into_inner();
                            h.next(); // `hint`
                            let text = self.string(h.next().unwrap());
                            h.next(); // `when`
                            let when = self.expr(h.next().unwrap());
                            hints.push(HintDef { text, when, span: hspan });
                        }
                        _ => expected = Some(self.expr(p)),
                    }
                }
                Stmt::Task(Rc::new(TaskDef { id, text, points, tol, hidden, expected: expected.unwrap(), hints, span }))
            }
            Rule::answer_stmt => {
                inner.next();
                let id = self.ident(inner.next().unwrap());
                let value = self.expr(inner.next().unwrap());
                Stmt::Answer { id, value, span }
            }
            Rule::student_stmt => {
                inner.next();
                let id = self.string(inner.next().unwrap());
                Stmt::StudentId { id, span }
            }
            Rule::expr_stmt => Stmt::Expr(self.expr(inner.next().unwrap())),
            r => unreachable!("statement rule {r:?}"),
        }
    }

    fn robot_item(&mut self, pair: Pair<Rule>) -> RobotItem {
        let span = self.span(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        inner.next(); // the item's word
        match rule {
            Rule::dh_block => {
                let mut convention = None;
                let mut rows: Vec<DhRowSyntax> = Vec::new();
                for p in inner {
                    match p.as_rule() {
                        Rule::dh_conv => convention = Some(self.ident(p.into_inner().next().unwrap())),
                        _ => {
                            let rspan = self.span(&p);
                            let cells = p.into_inner().map(|c| self.expr(c.into_inner().next().unwrap())).collect();
                            rows.push(DhRowSyntax { cells, span: rspan });
                        }
                    }
                }
                let header = if rows.is_empty() { Vec::new() } else { rows.remove(0).cells };
                RobotItem::Dh { convention, header, rows, span }
            }
            Rule::dynamics_block => {
                let mut rows: Vec<DhRowSyntax> = Vec::new();
                for p in inner {
                    let rspan = self.span(&p);
                    let cells = p.into_inner().map(|c| self.expr(c.into_inner().next().unwrap())).collect();
                    rows.push(DhRowSyntax { cells, span: rspan });
                }
                let header = if rows.is_empty() { Vec::new() } else { rows.remove(0).cells };
                RobotItem::Dynamics { header, rows, span }
            }
            Rule::gravity_item => RobotItem::Gravity(self.expr(inner.next().unwrap())),
            Rule::collision_item => {
                let what = self.ident(inner.next().unwrap());
                RobotItem::Collision(what, self.expr(inner.next().unwrap()))
            }
            Rule::base_item => RobotItem::Base(self.expr(inner.next().unwrap())),
            Rule::tool_item => RobotItem::Tool(self.expr(inner.next().unwrap())),
            _ => {
                let name = self.ident(inner.next().unwrap());
                RobotItem::Config(name, self.expr(inner.next().unwrap()))
            }
        }
    }

    fn block(&mut self, pair: Pair<Rule>) -> Block {
        let span = self.span(&pair);
        Block { stmts: pair.into_inner().map(|p| self.stmt(p)).collect(), span }
    }

    /// A function body `{ stmts; value }`: its last statement must be the expression it returns.
    fn fn_block(&mut self, pair: Pair<Rule>) -> Expr {
        let span = self.span(&pair);
        let mut stmts: Vec<Stmt> = pair.into_inner().map(|p| self.stmt(p)).collect();
        let value = match stmts.pop() {
            Some(Stmt::Expr(e)) => e,
            last => {
                let at = last.as_ref().map(Stmt::span).unwrap_or(span);
                self.errors.push(
                    Diag::error(
                        "robo::fn::no_value",
                        "a function's block ends with the expression whose value it returns",
                        at,
                        "this is not an expression",
                    )
                    .with_help("end the block with the value, e.g. `fn f(x) = { let y = x^2; y + 1 }`"),
                );
                if let Some(s) = last {
                    stmts.push(s);
                }
                self.mk(ExprKind::Bool(false), span)
            }
        };
        self.mk(ExprKind::Block(ValueBlock { stmts, value: Box::new(value) }), span)
    }

    fn value_block(&mut self, pair: Pair<Rule>) -> ValueBlock {
        let mut stmts = Vec::new();
        let mut value = None;
        for p in pair.into_inner() {
            match p.as_rule() {
                Rule::let_stmt | Rule::fn_stmt => stmts.push(self.stmt(p)),
                _ => value = Some(Box::new(self.expr(p))),
            }
        }
        ValueBlock { stmts, value: value.unwrap() }
    }

    fn string(&mut self, pair: Pair<Rule>) -> String {
        let raw = pair.into_inner().next().map(|p| p.as_str()).unwrap_or("");
        let mut out = String::with_capacity(raw.len());
        let mut chars = raw.chars();
        while let Some(c) = chars.next() {
            if c == '\\' {
                match chars.next() {
                    Some('n') => out.push('\n'),
                    Some('t') => out.push('\t'),
                    Some(other) => out.push(other),
                    None => {}
                }
            } else {
                out.push(c);
            }
        }
        out
    }

    fn mk(&self, kind: ExprKind, span: Span) -> Expr {
        Expr { kind, span, memo: Memo::default() }
    }

    fn expr(&mut self, pair: Pair<Rule>) -> Expr {
        let span = self.span(&pair);
        match pair.as_rule() {
            Rule::expr | Rule::expr_stmt => self.expr(pair.into_inner().next().unwrap()),
            Rule::or_expr | Rule::and_expr | Rule::add_expr | Rule::mul_expr => self.left_assoc(pair),
            Rule::not_expr => {
                let mut items: Vec<Pair<Rule>> = pair.into_inner().collect();
                let operand = items.pop().unwrap();
                let mut e = self.expr(operand);
                for op in items.into_iter().rev() {
                    let s = self.span(&op).to(e.span);
                    e = self.mk(ExprKind::Unary { op: UnOp::Not, expr: Box::new(e) }, s);
                }
                e
            }
            Rule::unary_expr => {
                let mut items: Vec<Pair<Rule>> = pair.into_inner().collect();
                let operand = items.pop().unwrap();
                let mut e = self.expr(operand);
                for op in items.into_iter().rev() {
                    let s = self.span(&op).to(e.span);
                    if op.as_str() == "-" {
                        e = match e.kind {
                            // `-2` and `- 2` are the same literal (so formatting either gives one tree)
                            ExprKind::Num { value, dim } => self.mk(ExprKind::Num { value: -value, dim }, s),
                            kind => {
                                self.mk(ExprKind::Unary { op: UnOp::Neg, expr: Box::new(self.mk(kind, e.span)) }, s)
                            }
                        };
                    } else {
                        e.span = s;
                    }
                }
                e
            }
            Rule::cmp_expr => {
                let mut inner = pair.into_inner();
                let lhs = self.expr(inner.next().unwrap());
                let Some(op) = inner.next() else { return lhs };
                let rhs = self.expr(inner.next().unwrap());
                if op.as_rule() == Rule::op_approx {
                    let tol = inner.nth(1).map(|p| Box::new(self.expr(p)));
                    return self.mk(ExprKind::Approx { lhs: Box::new(lhs), rhs: Box::new(rhs), tol }, span);
                }
                let bop = match op.as_str() {
                    "==" => BinOp::Eq,
                    "!=" => BinOp::Ne,
                    "<" => BinOp::Lt,
                    "<=" => BinOp::Le,
                    ">" => BinOp::Gt,
                    _ => BinOp::Ge,
                };
                let op_span = self.span(&op);
                self.mk(ExprKind::Binary { op: bop, op_span, lhs: Box::new(lhs), rhs: Box::new(rhs) }, span)
            }
            Rule::range_expr => {
                let mut inner = pair.into_inner();
                let lo = self.expr(inner.next().unwrap());
                if inner.next().is_none() {
                    return lo;
                }
                let hi = self.expr(inner.next().unwrap());
                self.mk(ExprKind::Range { lo: Box::new(lo), hi: Box::new(hi) }, span)
            }
            Rule::pow_expr => {
                let mut inner = pair.into_inner();
                let base = self.expr(inner.next().unwrap());
                let Some(op) = inner.next() else { return base };
                let op_span = self.span(&op);
                let exp = self.expr(inner.next().unwrap());
                self.mk(ExprKind::Binary { op: BinOp::Pow, op_span, lhs: Box::new(base), rhs: Box::new(exp) }, span)
            }
            Rule::postfix_expr => {
                let mut inner = pair.into_inner();
                let mut e = self.expr(inner.next().unwrap());
                for post in inner {
                    let pspan = self.span(&post);
                    let whole = e.span.to(pspan);
                    e = match post.as_rule() {
                        Rule::call_args => {
                            let args = post.into_inner().map(|a| self.arg(a)).collect();
                            self.mk(ExprKind::Call { callee: Box::new(e), args, args_span: pspan }, whole)
                        }
                        Rule::index_args => {
                            let indices = post.into_inner().map(|i| self.index(i)).collect();
                            self.mk(ExprKind::Index { target: Box::new(e), indices }, whole)
                        }
                        Rule::field => {
                            let name = self.ident(post.into_inner().next().unwrap());
                            self.mk(ExprKind::Field { target: Box::new(e), name }, whole)
                        }
                        _ => self.mk(ExprKind::Transpose(Box::new(e)), whole),
                    };
                }
                e
            }
            Rule::paren => {
                let mut e = self.expr(pair.into_inner().next().unwrap());
                e.span = span;
                e
            }
            Rule::number => self.number(pair),
            Rule::string => {
                let s = self.string(pair);
                self.mk(ExprKind::Str(Rc::from(s)), span)
            }
            Rule::kw_true => self.mk(ExprKind::Bool(true), span),
            Rule::kw_false => self.mk(ExprKind::Bool(false), span),
            Rule::ident => {
                let name = self.intern(pair.as_str());
                self.mk(ExprKind::Name(name), span)
            }
            Rule::list => {
                let items = pair.into_inner().map(|p| self.expr(p)).collect();
                self.mk(ExprKind::List(items), span)
            }
            Rule::if_expr => {
                let mut inner = pair.into_inner();
                inner.next();
                let cond = Box::new(self.expr(inner.next().unwrap()));
                let then = self.value_block(inner.next().unwrap());
                inner.next(); // else
                let other = inner.next().unwrap();
                let otherwise = if other.as_rule() == Rule::value_block {
                    let ospan = self.span(&other);
                    let vb = self.value_block(other);
                    Box::new(self.mk(ExprKind::Block(vb), ospan))
                } else {
                    Box::new(self.expr(other))
                };
                self.mk(ExprKind::If { cond, then, otherwise }, span)
            }
            r => unreachable!("expression rule {r:?}"),
        }
    }

    fn left_assoc(&mut self, pair: Pair<Rule>) -> Expr {
        let mut inner = pair.into_inner();
        let mut lhs = self.expr(inner.next().unwrap());
        while let Some(op) = inner.next() {
            let rhs = self.expr(inner.next().unwrap());
            let op_span = self.span(&op);
            let bop = match op.as_str() {
                "+" => BinOp::Add,
                "-" => BinOp::Sub,
                "*" => BinOp::Mul,
                "/" => BinOp::Div,
                "and" => BinOp::And,
                _ => BinOp::Or,
            };
            let span = lhs.span.to(rhs.span);
            lhs = self.mk(ExprKind::Binary { op: bop, op_span, lhs: Box::new(lhs), rhs: Box::new(rhs) }, span);
        }
        lhs
    }

    fn arg(&mut self, pair: Pair<Rule>) -> Arg {
        let inner = pair.into_inner().next().unwrap();
        if inner.as_rule() == Rule::kwarg {
            let mut kv = inner.into_inner();
            let name = self.ident(kv.next().unwrap());
            let value = self.expr(kv.next().unwrap());
            Arg { name: Some(name), value }
        } else {
            Arg { name: None, value: self.expr(inner) }
        }
    }

    fn index(&mut self, pair: Pair<Rule>) -> IndexArg {
        let inner = pair.into_inner().next().unwrap();
        match inner.as_rule() {
            Rule::slice_all => IndexArg::All(self.span(&inner)),
            _ => {
                let mut it = inner.into_inner();
                let lo = self.expr(it.next().unwrap());
                match it.next() {
                    Some(hi) => IndexArg::Slice(lo, self.expr(hi)),
                    None => IndexArg::At(lo),
                }
            }
        }
    }

    fn number(&mut self, pair: Pair<Rule>) -> Expr {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let digits = inner.next().unwrap();
        let raw: f64 = digits.as_str().parse().unwrap_or(f64::NAN);
        let overflow = |b: &mut Self, value: f64| {
            if !value.is_finite() {
                b.errors.push(
                    Diag::error(
                        "robo::syntax::overflow",
                        format!("`{}` is too large for a number (at most about 1.8e308)", digits.as_str()),
                        span,
                        "too large",
                    )
                    .with_help("numbers are 64-bit floats; write a smaller one"),
                );
            }
        };
        let Some(unit) = inner.next() else {
            overflow(self, raw);
            return self.mk(ExprKind::Num { value: raw, dim: None }, span);
        };
        let uspan = self.span(&unit);
        match units::lookup(unit.as_str()) {
            Some((factor, dim)) => {
                overflow(self, raw * factor);
                self.mk(ExprKind::Num { value: raw * factor, dim: Some(dim) }, span)
            }
            None => {
                let name = unit.as_str();
                let known: Vec<&str> = units::UNITS.iter().map(|u| u.0).collect();
                let help = if name == "pi" {
                    format!("write `{} * pi`", digits.as_str())
                } else if let Some(s) = crate::diag::did_you_mean(name, known.iter().copied()) {
                    format!("did you mean `{}{}`? units are deg, rad, m, cm, mm, s, ms, kg, g", digits.as_str(), s)
                } else {
                    "units are deg, rad, m, cm, mm, s, ms, kg, g; to multiply, write `2 * x`".to_string()
                };
                self.errors.push(
                    Diag::error("robo::unit::unknown", format!("unknown unit `{name}`"), uspan, "not a unit")
                        .with_help(help),
                );
                self.mk(ExprKind::Num { value: raw, dim: None }, span)
            }
        }
    }
}
