//! `robo fmt`: canonical formatting of `.robo` source.
//!
//! The formatter works on tokens and never joins or splits lines, so the statements stay what they were;
//! it only rewrites the space between tokens, the indentation, blank lines, and the columns of DH and
//! dynamics tables. Comments are kept where they are (an inline comment keeps its column while the code
//! before it fits). After formatting, the result is parsed and its syntax tree compared with the original's
//! (spans aside): a difference is an internal error and nothing is written.
//!
//! The rules:
//! - two spaces per open `{`; a line inside `(` or `[` is aligned after the bracket, or indented four more
//!   when the bracket ends its line; a line continuing a statement after `=` or an operator is indented four
//!   more; a `hint` line two more than its task; a line that starts with a closing bracket goes back to the
//!   indentation of the line that opened it;
//! - one space around binary operators, `=`, `≈`, `and`/`or`, after `,`, `;` and a keyword argument's `:`,
//!   and inside `{ … }` on one line; none inside `( … )` and `[ … ]`, around `..`, `^`, `.`, a slice's `:`,
//!   before `'`, after a unary `-`, or between a function and its `(`;
//! - trailing spaces removed, at most one blank line in a row, none at the start, one newline at the end;
//! - the rows of a table (lines starting with `|`) padded so that their `|` line up.

use crate::diag::Diag;

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Word(String),
    Num(String),
    Str(String),
    Op(String),
    Comment(String),
    Newline,
    /// `\` at the end of a line: the statement goes on.
    Cont,
}

fn is_ident_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_' || ('\u{3b1}'..='\u{3c9}').contains(&c) || ('\u{391}'..='\u{3a9}').contains(&c)
}

fn is_ident_char(c: char) -> bool {
    is_ident_start(c) || c.is_ascii_digit()
}

fn lex(text: &str) -> Vec<Tok> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let take_while = |i: &mut usize, f: &dyn Fn(char) -> bool| {
        let start = *i;
        while *i < chars.len() && f(chars[*i]) {
            *i += 1;
        }
        chars[start..*i].iter().collect::<String>()
    };
    while i < chars.len() {
        let c = chars[i];
        match c {
            '\n' => {
                out.push(Tok::Newline);
                i += 1;
            }
            // `\r\n` and a lone `\r` end a line as `\n` does (the grammar's NEWLINE)
            '\r' => {
                out.push(Tok::Newline);
                i += if chars.get(i + 1) == Some(&'\n') { 2 } else { 1 };
            }
            ' ' | '\t' | '\u{feff}' => i += 1,
            // `\` then a line end: the statement goes on (the grammar's `"\\" ~ NEWLINE`)
            '\\' if matches!(chars.get(i + 1), Some('\n' | '\r')) => {
                out.push(Tok::Cont);
                i += match (chars.get(i + 1), chars.get(i + 2)) {
                    (Some('\r'), Some('\n')) => 3,
                    _ => 2,
                };
            }
            '#' => out.push(Tok::Comment(take_while(&mut i, &|c| c != '\n').trim_end().to_string())),
            '"' => {
                let start = i;
                i += 1;
                while i < chars.len() && chars[i] != '"' && chars[i] != '\n' {
                    if chars[i] == '\\' && i + 1 < chars.len() && chars[i + 1] != '\n' {
                        i += 1;
                    }
                    i += 1;
                }
                if i < chars.len() && chars[i] == '"' {
                    i += 1;
                }
                out.push(Tok::Str(chars[start..i].iter().collect()));
            }
            c if c.is_ascii_digit() => {
                let mut s = take_while(&mut i, &|c| c.is_ascii_digit());
                if i + 1 < chars.len() && chars[i] == '.' && chars[i + 1].is_ascii_digit() {
                    i += 1;
                    s.push('.');
                    s.push_str(&take_while(&mut i, &|c| c.is_ascii_digit()));
                }
                if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                    let mut j = i + 1;
                    if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                        j += 1;
                    }
                    if j < chars.len() && chars[j].is_ascii_digit() {
                        s.extend(&chars[i..j]);
                        i = j;
                        s.push_str(&take_while(&mut i, &|c| c.is_ascii_digit()));
                    }
                }
                if i < chars.len() && chars[i] == '°' {
                    s.push('°');
                    i += 1;
                } else if i < chars.len() && (chars[i].is_ascii_alphabetic() || chars[i] == '_') {
                    s.push_str(&take_while(&mut i, &|c| c.is_ascii_alphanumeric() || c == '_'));
                }
                out.push(Tok::Num(s));
            }
            c if is_ident_start(c) => out.push(Tok::Word(take_while(&mut i, &is_ident_char))),
            _ => {
                let two: String = chars[i..(i + 2).min(chars.len())].iter().collect();
                if ["==", "!=", "<=", ">=", "~=", ".."].contains(&two.as_str()) {
                    out.push(Tok::Op(two));
                    i += 2;
                } else {
                    out.push(Tok::Op(c.to_string()));
                    i += 1;
                }
            }
        }
    }
    out
}

const KEYWORDS: &[&str] = &[
    "let", "fn", "for", "in", "if", "else", "print", "check", "tol", "use", "set", "and", "or", "not", "while", "when",
];
/// Words that begin a robot or map block's items: what follows them is their value, not an index or call.
const ITEM_WORDS: &[&str] = &["base", "tool", "gravity", "collision", "size", "polygon"];
const BINARY: &[&str] = &["+", "-", "*", "/", "==", "!=", "<", "<=", ">", ">=", "≈", "~=", "=", "and", "or"];

fn text(t: &Tok) -> &str {
    match t {
        Tok::Word(s) | Tok::Num(s) | Tok::Str(s) | Tok::Op(s) | Tok::Comment(s) => s,
        Tok::Newline => "\n",
        Tok::Cont => "\\",
    }
}

/// Whether the token ends a value (so a following `-` is binary and a following `(` a call).
fn ends_value(t: Option<&Tok>) -> bool {
    match t {
        Some(Tok::Num(_) | Tok::Str(_)) => true,
        Some(Tok::Word(w)) => !KEYWORDS.contains(&w.as_str()) || w == "true" || w == "false",
        Some(Tok::Op(o)) => matches!(o.as_str(), ")" | "]" | "}" | "'"),
        _ => false,
    }
}

fn op_is(t: &Tok, ops: &[&str]) -> bool {
    matches!(t, Tok::Op(o) if ops.contains(&o.as_str()))
}

/// Whether a space goes between `prev` and `t`. `first`: `prev` is the first token of the line; `inner`: the
/// innermost open bracket; `after_sign`: `prev` is a unary sign.
fn space_between(prev: &Tok, t: &Tok, first: bool, inner: Option<char>, after_sign: bool) -> bool {
    if after_sign
        || op_is(t, &[",", ";", ")", "]", "'", ".", "..", "^"])
        || op_is(prev, &["(", "[", ".", "..", "^", "!"])
    {
        return false;
    }
    if op_is(t, &[":"]) {
        // `m[1, :]`: a whole-axis slice after a comma
        return op_is(prev, &[","]);
    }
    if op_is(t, &["(", "["]) {
        // `print(…)` and calls stick to their `(`; a robot item's value (`gravity [0, 0, -9.81]`) and a
        // keyword's operand do not
        let item = first && matches!(prev, Tok::Word(w) if ITEM_WORDS.contains(&w.as_str()));
        let print = matches!(prev, Tok::Word(w) if w == "print");
        return !(ends_value(Some(prev)) && !item || print);
    }
    if op_is(prev, &[":"]) {
        // a slice's colon inside an index has no spaces, a keyword argument's one after
        return inner != Some('[');
    }
    true
}

/// One line's code tokens, spaced. `brackets` is the stack of open brackets before the line (their kinds);
/// it is updated.
fn space_line(toks: &[Tok], brackets: &mut Vec<char>) -> String {
    space_line_cols(toks, brackets).0
}

/// [`space_line`], and the column (in characters) after each token.
fn space_line_cols(toks: &[Tok], brackets: &mut Vec<char>) -> (String, Vec<usize>) {
    let mut out = String::new();
    let mut cols = Vec::with_capacity(toks.len());
    let mut width = 0;
    let mut prev: Option<&Tok> = None;
    let mut after_sign = false;
    for (k, t) in toks.iter().enumerate() {
        let unary = op_is(t, &["-", "+"]) && !ends_value(prev);
        if let Some(p) = prev {
            if space_between(p, t, k == 1, brackets.last().copied(), after_sign) {
                out.push(' ');
                width += 1;
            }
        }
        out.push_str(text(t));
        width += text(t).chars().count();
        cols.push(width);
        match text(t) {
            "(" => brackets.push('('),
            "[" => brackets.push('['),
            "{" => brackets.push('{'),
            ")" | "]" | "}" => {
                brackets.pop();
            }
            _ => {}
        }
        after_sign = unary;
        prev = Some(t);
    }
    (out, cols)
}

/// The code of a table row: `| a | b |` cells, each spaced; `None` when the line is not a row.
fn row_cells(toks: &[Tok]) -> Option<Vec<String>> {
    if !matches!(toks.first(), Some(Tok::Op(o)) if o == "|") {
        return None;
    }
    let mut cells = Vec::new();
    let mut current: Vec<Tok> = Vec::new();
    let mut depth = 0i32;
    for t in &toks[1..] {
        match t {
            Tok::Op(o) if o == "|" && depth == 0 => {
                let mut b = Vec::new();
                cells.push(space_line(&current, &mut b));
                current.clear();
            }
            _ => {
                if let Tok::Op(o) = t {
                    match o.as_str() {
                        "(" | "[" | "{" => depth += 1,
                        ")" | "]" | "}" => depth -= 1,
                        _ => {}
                    }
                }
                current.push(t.clone());
            }
        }
    }
    if !current.is_empty() {
        return None; // a row that does not end with `|`: leave it to the ordinary rules
    }
    Some(cells)
}

struct Line {
    /// Code tokens (no comment, no newline).
    code: Vec<Tok>,
    /// The comment at its end, with the column it stood at.
    comment: Option<(String, usize)>,
    /// It ends with `\`.
    cont: bool,
}

fn split_lines(text: &str, toks: Vec<Tok>) -> Vec<Line> {
    // the column of each comment in the original, by line
    let comment_cols: Vec<Option<usize>> = text
        .split('\n')
        .map(|l| {
            let mut in_str = false;
            for (col, c) in l.chars().enumerate() {
                match c {
                    '"' => in_str = !in_str,
                    '#' if !in_str => return Some(col),
                    _ => {}
                }
            }
            None
        })
        .collect();
    let mut lines = Vec::new();
    let mut cur = Line { code: Vec::new(), comment: None, cont: false };
    let mut row = 0;
    for t in toks {
        match t {
            Tok::Newline => {
                lines.push(std::mem::replace(&mut cur, Line { code: Vec::new(), comment: None, cont: false }));
                row += 1;
            }
            Tok::Cont => {
                cur.cont = true;
                lines.push(std::mem::replace(&mut cur, Line { code: Vec::new(), comment: None, cont: false }));
                row += 1;
            }
            Tok::Comment(c) => cur.comment = Some((c, comment_cols.get(row).copied().flatten().unwrap_or(0))),
            other => cur.code.push(other),
        }
    }
    lines.push(cur);
    lines
}

/// Why a text was not formatted.
#[derive(Debug)]
pub enum FmtError {
    /// It does not parse: the diagnostics (file id 0).
    Syntax(Vec<Diag>),
    /// The formatted text would mean something else (a bug of the formatter): nothing is written.
    Meaning,
}

/// Formats a source text.
pub fn format(source: &str) -> Result<String, FmtError> {
    let original = crate::session::parse_checked(source, 0).map_err(FmtError::Syntax)?;
    let formatted = format_tokens(source);
    match crate::session::parse_checked(&formatted, 0) {
        Ok(p) if same_tree(&original, &p) => Ok(formatted),
        _ => Err(FmtError::Meaning),
    }
}

/// The lines that differ between two texts, as `-` and `+` lines with the old line numbers (a longest
/// common subsequence of lines).
pub fn diff(old: &str, new: &str) -> Vec<String> {
    let (a, b): (Vec<&str>, Vec<&str>) = (old.lines().collect(), new.lines().collect());
    let (n, m) = (a.len(), b.len());
    if n * m > 25_000_000 {
        return vec!["(too large to show the difference)".into()];
    }
    let mut lcs = vec![vec![0u32; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[i][j] = if a[i] == b[j] { lcs[i + 1][j + 1] + 1 } else { lcs[i + 1][j].max(lcs[i][j + 1]) };
        }
    }
    let (mut i, mut j, mut out) = (0, 0, Vec::new());
    while i < n || j < m {
        if i < n && j < m && a[i] == b[j] {
            i += 1;
            j += 1;
        } else if j < m && (i == n || lcs[i][j + 1] >= lcs[i + 1][j]) {
            out.push(format!("{:>5} + {}", i + 1, b[j]));
            j += 1;
        } else {
            out.push(format!("{:>5} - {}", i + 1, a[i]));
            i += 1;
        }
    }
    out
}

/// The syntax tree without its spans, for comparing meaning.
fn same_tree(a: &crate::syntax::Program, b: &crate::syntax::Program) -> bool {
    strip_spans(&format!("{a:?}")) == strip_spans(&format!("{b:?}"))
}

fn strip_spans(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(i) = rest.find("Span { file: ") {
        out.push_str(&rest[..i]);
        match rest[i..].find('}') {
            Some(j) => rest = &rest[i + j + 1..],
            None => {
                rest = "";
            }
        }
        out.push('_');
    }
    out.push_str(rest);
    out
}

fn format_tokens(source: &str) -> String {
    let lines = split_lines(source, lex(source));
    let mut out: Vec<String> = Vec::new();
    // open brackets across lines: (kind, indent to continue at, indent of the line that opened it)
    let mut open: Vec<(char, usize, usize)> = Vec::new();
    let mut block_indent = 0usize;
    let mut continues = false; // the previous line ended with `=`, an operator or `\`
    let mut task_indent: Option<usize> = None;
    let mut k = 0;
    while k < lines.len() {
        let line = &lines[k];
        // a group of table rows
        if row_cells(&line.code).is_some() {
            let mut group = Vec::new();
            while k < lines.len() {
                match row_cells(&lines[k].code) {
                    Some(cells) => group.push((cells, lines[k].comment.clone())),
                    None => break,
                }
                k += 1;
            }
            let cols = group.iter().map(|(c, _)| c.len()).max().unwrap_or(0);
            let widths: Vec<usize> = (0..cols)
                .map(|i| group.iter().filter_map(|(c, _)| c.get(i)).map(|s| s.chars().count()).max().unwrap_or(0))
                .collect();
            let indent = open.last().map_or(block_indent, |o| o.1);
            for (cells, comment) in group {
                let mut s = " ".repeat(indent);
                s.push('|');
                for (i, c) in cells.iter().enumerate() {
                    s.push(' ');
                    s.push_str(c);
                    s.push_str(&" ".repeat(widths[i] - c.chars().count()));
                    s.push_str(" |");
                }
                if let Some((c, _)) = comment {
                    s.push_str("  ");
                    s.push_str(&c);
                }
                out.push(s);
            }
            continues = false;
            continue;
        }
        if line.code.is_empty() {
            match &line.comment {
                // a comment line: at the indentation of the code around it
                Some((c, _)) => {
                    let indent = open.last().map_or(block_indent, |o| o.1);
                    out.push(format!("{}{c}", " ".repeat(indent)));
                }
                None => out.push(String::new()),
            }
            k += 1;
            continue;
        }
        let first = text(&line.code[0]).to_string();
        let closes_first = matches!(first.as_str(), ")" | "]" | "}");
        let mut indent = match open.last() {
            Some(&(_, _, opened)) if closes_first => opened,
            Some(&(kind, cont, _)) if kind != '{' => cont,
            _ if closes_first => block_indent.saturating_sub(2),
            _ => block_indent,
        };
        if continues && !closes_first {
            indent += 4;
        }
        if first == "hint" {
            indent = task_indent.map_or(indent, |t| t + 2);
        } else if first == "task" {
            task_indent = Some(indent);
        } else if !continues {
            task_indent = None;
        }
        let mut kinds: Vec<char> = open.iter().map(|o| o.0).collect();
        let (code, cols) = space_line_cols(&line.code, &mut kinds);
        let mut s = " ".repeat(indent);
        s.push_str(&code);
        if let Some((c, col)) = &line.comment {
            let width = s.chars().count();
            if *col > width + 1 {
                s.push_str(&" ".repeat(col - width));
            } else {
                s.push_str("  ");
            }
            s.push_str(c);
        }
        if line.cont {
            s.push_str(" \\");
        }
        // the brackets this line leaves open, with where their contents continue: a block two spaces in, a
        // bracket that ends the line four, else right after the bracket
        let mut local: Vec<(char, usize, usize)> = Vec::new();
        for (i, t) in line.code.iter().enumerate() {
            let closes = matches!(text(t), ")" | "]" | "}");
            if let Some(kind @ ('(' | '[' | '{')) = text(t).chars().next().filter(|_| text(t).len() == 1) {
                let cont = if kind == '{' {
                    indent + 2
                } else if i + 1 == line.code.len() {
                    indent + 4
                } else {
                    indent + cols[i]
                };
                local.push((kind, cont, indent));
            } else if closes && local.pop().is_none() {
                open.pop();
            }
        }
        open.extend(local);
        block_indent = open.iter().rev().find(|o| o.0 == '{').map_or(0, |o| o.1);
        let last = line.code.last();
        continues = line.cont
            || (matches!(last, Some(Tok::Op(s) | Tok::Word(s)) if BINARY.contains(&s.as_str()))
                && open.last().is_none_or(|o| o.0 == '{'))
            || matches!(last, Some(Tok::Op(o)) if o == "=");
        out.push(s);
        k += 1;
    }
    // blank lines: none at the start, at most one in a row, none at the end
    let mut result = String::new();
    let mut blank = 0;
    for l in out {
        let l = l.trim_end().to_string();
        if l.is_empty() {
            blank += 1;
            continue;
        }
        if blank > 0 && !result.is_empty() {
            result.push('\n');
        }
        blank = 0;
        result.push_str(&l);
        result.push('\n');
    }
    result
}

#[cfg(test)]
mod tests {
    use super::format;

    fn f(s: &str) -> String {
        format(s).unwrap_or_else(|e| panic!("{e:?}: {s}"))
    }

    #[test]
    fn spacing() {
        assert_eq!(f("let x=1+2*3\n"), "let x = 1 + 2 * 3\n");
        assert_eq!(f("fk( planar2 ,[30deg,45deg] )\n"), "fk(planar2, [30deg, 45deg])\n");
        assert_eq!(f("let y = -x + x^2 - -1\n"), "let y = -x + x^2 - -1\n");
        assert_eq!(f("m[ 1 : 2 , : ]\n"), "m[1:2, :]\n");
        assert_eq!(f("ptp(from:0,to:1,vmax:1,amax:2)\n"), "ptp(from: 0, to: 1, vmax: 1, amax: 2)\n");
        assert_eq!(f("for i in 1 .. 3 {print i}\n"), "for i in 1..3 { print i }\n");
        assert_eq!(f("check a≈b tol 1e-9\n"), "check a ≈ b tol 1e-9\n");
        assert_eq!(f("let t = T'\nlet p = T.p\n"), "let t = T'\nlet p = T.p\n");
    }

    #[test]
    fn indentation_blank_lines_and_comments() {
        assert_eq!(f("\n\nfn f(x) = {\nlet y = x\n\n\n   y\n}\n\n"), "fn f(x) = {\n  let y = x\n\n  y\n}\n");
        assert_eq!(f("let a = 1   # one\nlet bb = 22  # two\n"), "let a = 1   # one\nlet bb = 22  # two\n");
        assert_eq!(f("let a = [1,\n2]\n"), "let a = [1,\n         2]\n");
        assert_eq!(f("let a = f(\n1)\n"), "let a = f(\n    1)\n");
        assert_eq!(f("let a =\n1\n"), "let a =\n    1\n");
        assert_eq!(f("# top\nlet a = 1\n"), "# top\nlet a = 1\n");
    }

    #[test]
    fn tables_line_up() {
        let src = "robot r {\n  dh standard {\n  | theta | d | a | alpha |\n  | q1 | 0 | 1m | 0 |\n | q2 | 0.5m | 0.8m | -90deg |\n  }\n}\n";
        assert_eq!(
            f(src),
            "robot r {\n  dh standard {\n    | theta | d    | a    | alpha  |\n    | q1    | 0    | 1m   | 0      |\n    | q2    | 0.5m | 0.8m | -90deg |\n  }\n}\n"
        );
    }

    #[test]
    fn idempotent_and_meaning_preserving_on_tricky_input() {
        for src in [
            "let x = [1, -2, 3 - 4]\nprint x\n",
            "if a { b } else { c }\n",
            "task a \"t\" points 2 = 1\n  hint \"h\" when 2\n",
            "let s = \"a  #  b\"  # c\n",
            "let v = [[1,2],[3,4]]\nv[1, 2]\n",
            "let x = 1 \\\n + 2\n",
            // found by fuzzing: a lone carriage return ends a line
            "an\r\r\u{feff}\rN\r",
            // found by fuzzing: `- 180deg` is the literal `-180deg`
            "let q = [0, 45deg,- 180deg, 1 - - 2]\n",
            "let a = 1\r\nlet b = 2 \\\r\n + 1\r\n",
        ] {
            let once = f(src);
            assert_eq!(f(&once), once, "idempotent: {src:?}");
        }
    }
}
