//! Diagnostics: one error/warning type shared by every stage, rendered by miette.
//!
//! Every user-facing problem is a [`Diag`]: a stable code (`robo::…`), a lower-case message, labelled spans
//! and optional help. Stages build them through the constructors below; the renderer turns them into
//! miette reports with the source line and a caret under the span.

use std::fmt;
use std::sync::Arc;

use miette::{Diagnostic, GraphicalReportHandler, GraphicalTheme, LabeledSpan, NamedSource, Severity};

/// A byte range in one source file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    /// Index into the session's `SourceMap`.
    pub file: u32,
    /// Start byte.
    pub start: u32,
    /// End byte (exclusive).
    pub end: u32,
}

impl Span {
    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span { file: self.file, start: self.start.min(other.start), end: self.end.max(other.end) }
    }
}

/// A labelled place in the source.
#[derive(Clone, Debug)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What to say under the caret (may be empty).
    pub text: String,
}

/// One diagnostic: an error or a warning with a code, spans and help.
#[derive(Clone, Debug)]
pub struct Diag {
    /// Stable code such as `robo::name::unknown`.
    pub code: &'static str,
    /// Lower-case message without a final full stop.
    pub message: String,
    /// The spans to underline, the first one primary.
    pub labels: Vec<Label>,
    /// Advice, if there is some.
    pub help: Option<String>,
    /// Error or warning.
    pub warning: bool,
}

impl Diag {
    /// A new error with a primary label.
    pub fn error(code: &'static str, message: impl Into<String>, span: Span, label: impl Into<String>) -> Self {
        Diag {
            code,
            message: message.into(),
            labels: vec![Label { span, text: label.into() }],
            help: None,
            warning: false,
        }
    }

    /// A new warning with a primary label.
    pub fn warning(code: &'static str, message: impl Into<String>, span: Span, label: impl Into<String>) -> Self {
        Diag { warning: true, ..Diag::error(code, message, span, label) }
    }

    /// Adds help text.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Adds a secondary label.
    pub fn with_label(mut self, span: Span, text: impl Into<String>) -> Self {
        self.labels.push(Label { span, text: text.into() });
        self
    }

    /// The file of the primary label.
    pub fn file(&self) -> u32 {
        self.labels.first().map(|l| l.span.file).unwrap_or(0)
    }
}

impl fmt::Display for Diag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Diag {}

/// A source file known to the session: scripts, `use`d files, REPL lines.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// Name shown in diagnostics.
    pub name: String,
    /// The full text.
    pub text: Arc<str>,
}

/// All source files of a session, indexed by `Span::file`.
#[derive(Default, Debug)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// Registers a file and returns its id.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<Arc<str>>) -> u32 {
        self.files.push(SourceFile { name: name.into(), text: text.into() });
        (self.files.len() - 1) as u32
    }

    /// The file with this id.
    pub fn get(&self, id: u32) -> &SourceFile {
        &self.files[id as usize]
    }

    /// The text under a span.
    pub fn slice(&self, span: Span) -> &str {
        let text = &self.get(span.file).text;
        text.get(span.start as usize..span.end as usize).unwrap_or("")
    }
}

struct Rendered<'a> {
    diag: &'a Diag,
    source: NamedSource<Arc<str>>,
}

impl fmt::Debug for Rendered<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.diag.fmt(f)
    }
}
impl fmt::Display for Rendered<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.diag.message)
    }
}
impl std::error::Error for Rendered<'_> {}

impl Diagnostic for Rendered<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        Some(Box::new(self.diag.code))
    }
    fn severity(&self) -> Option<Severity> {
        Some(if self.diag.warning { Severity::Warning } else { Severity::Error })
    }
    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.diag.help.as_ref().map(|h| Box::new(h.as_str()) as Box<dyn fmt::Display>)
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let file = self.diag.file();
        Some(Box::new(self.diag.labels.iter().filter(move |l| l.span.file == file).enumerate().map(|(i, l)| {
            let text = if l.text.is_empty() { None } else { Some(l.text.clone()) };
            let start = l.span.start as usize;
            let len = (l.span.end - l.span.start) as usize;
            if i == 0 {
                LabeledSpan::new_primary_with_span(text, (start, len))
            } else {
                LabeledSpan::new_with_span(text, (start, len))
            }
        })))
    }
}

/// Labels at this column or later are not drawn under their line (see [`Renderer::render`]).
const MAX_COLUMN: usize = 10_000;
/// Lines longer than this (the label's, or one shown around it) are not echoed whole: an excerpt is shown.
const MAX_LINE: usize = 1_000;

/// Renders diagnostics as text, with or without colour, at a fixed width.
pub struct Renderer {
    handler: GraphicalReportHandler,
}

impl Renderer {
    /// A renderer; `color` picks the ANSI theme.
    pub fn new(color: bool, width: usize) -> Self {
        let theme = if color { GraphicalTheme::unicode() } else { GraphicalTheme::unicode_nocolor() };
        Renderer { handler: GraphicalReportHandler::new_themed(theme).with_width(width) }
    }

    /// Renders one diagnostic against the session's sources. A label far into a long line (miette's
    /// renderer handles columns below 65,536 only) is rendered as the message and its line and column.
    pub fn render(&self, diag: &Diag, sources: &SourceMap) -> String {
        let file = sources.get(diag.file());
        let text = &file.text;
        // a line around a label that is too long to echo (a file that is not a script, a generated one)
        let long = diag.labels.iter().filter(|l| l.span.file == diag.file()).find_map(|l| {
            let start = (l.span.start as usize).min(text.len());
            let start = (0..=start).rev().find(|i| text.is_char_boundary(*i)).unwrap_or(0);
            let line_start = text[..start].rfind('\n').map(|i| i + 1).unwrap_or(0);
            let prev_start = text[..line_start.saturating_sub(1)].rfind('\n').map(|i| i + 1).unwrap_or(0);
            let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
            let next_end = text.get(line_end + 1..).and_then(|t| t.find('\n')).map_or(text.len(), |i| line_end + 1 + i);
            let column = text[line_start..start].chars().count();
            let too_long =
                column >= MAX_COLUMN || text[prev_start..next_end.min(text.len())].lines().any(|l| l.len() > MAX_LINE);
            too_long.then(|| (text[..start].matches('\n').count() + 1, column, line_start, start, line_end))
        });
        if let Some((line, column, line_start, start, line_end)) = long {
            let help = diag.help.as_ref().map(|h| format!("\n  help: {h}")).unwrap_or_default();
            let kind = if diag.warning { "warning" } else { "error" };
            // an excerpt of 40 characters each side of the label
            let before: String =
                text[line_start..start].chars().rev().take(40).collect::<Vec<_>>().into_iter().rev().collect();
            let after: String = text[start..line_end].chars().take(40).collect();
            let lead = if before.chars().count() < column { "…" } else { "" };
            let tail = if after.chars().count() < text[start..line_end].chars().count() { "…" } else { "" };
            let caret = " ".repeat(lead.chars().count() + before.chars().count());
            return format!(
                "{}\n\n  {kind}: {}\n  at {}:{line}:{} (the line is too long to show whole)\n    {lead}{before}{after}{tail}\n    {caret}^{help}\n",
                diag.code, diag.message, file.name, column + 1
            );
        }
        let rendered = Rendered { diag, source: NamedSource::new(file.name.clone(), file.text.clone()) };
        let mut out = String::new();
        if self.handler.render_report(&mut out, &rendered).is_err() {
            out = format!("{}: {}\n", diag.code, diag.message);
        }
        out
    }
}

/// The edit distance between two names (optimal string alignment: a swap of neighbours counts one).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[a.len()][b.len()]
}

/// The closest candidate to `name`, if one is close enough to suggest.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = match name.chars().count() {
        0..=1 => 0,
        2 => 1,
        3..=5 => 2,
        _ => 3,
    };
    candidates
        .into_iter()
        .map(|c| (edit_distance(&name.to_lowercase(), &c.to_lowercase()), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, c)| (*d, c.len()))
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(did_you_mean("rotzz", ["rotx", "rotz", "trans"]), Some("rotz"));
        assert_eq!(did_you_mean("tarns", ["rotx", "rotz", "trans"]), Some("trans"));
        assert_eq!(did_you_mean("banana", ["rotx", "rotz", "trans"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("dge", "deg"), 1);
        assert_eq!(edit_distance("tarns", "trans"), 1);
    }
}
