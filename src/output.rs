//! Where results go: printed values (text or the JSON contract) on stdout, diagnostics on stderr.

use std::io::{self, Write};

use crate::diag::{Diag, Renderer, SourceMap};
use crate::value::{to_json, Printer, Value};

/// Output format of `robo run`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Format {
    /// `source = value`, for people.
    #[default]
    Text,
    /// One JSON object per printed value, one per line.
    Json,
}

/// The session's output: formats values and renders diagnostics against the sources.
pub struct Output {
    /// All source files, for rendering diagnostics.
    pub sources: SourceMap,
    /// Printing settings (`set angles deg`).
    pub printer: Printer,
    format: Format,
    out: Box<dyn Write>,
    err: Box<dyn Write>,
    renderer: Renderer,
    closed: bool,
    /// Suppress printed values (`robo test` shows only check results).
    pub quiet: bool,
}

impl Output {
    /// Output to the given writers.
    pub fn new(format: Format, out: Box<dyn Write>, err: Box<dyn Write>, color: bool) -> Self {
        Output {
            sources: SourceMap::default(),
            printer: Printer::default(),
            format,
            out,
            err,
            renderer: Renderer::new(color, 100),
            closed: false,
            quiet: false,
        }
    }

    /// Output to the process's stdout and stderr; diagnostics wrap to the terminal's width (80 when stderr
    /// is not a terminal).
    pub fn stdio(format: Format) -> Self {
        let terminal = std::io::IsTerminal::is_terminal(&io::stderr());
        let color = terminal && std::env::var_os("NO_COLOR").is_none();
        let width = match terminal_size::terminal_size_of(io::stderr()) {
            Some((terminal_size::Width(w), _)) if terminal => (w as usize).clamp(40, 200),
            _ => 80,
        };
        let mut out = Output::new(format, Box::new(io::stdout()), Box::new(io::stderr()), color);
        out.renderer = Renderer::new(color, width);
        out
    }

    /// Whether stdout was closed by the reader.
    pub fn closed(&self) -> bool {
        self.closed
    }

    fn write_out(&mut self, text: &str) {
        if self.closed {
            return;
        }
        if let Err(e) = self.out.write_all(text.as_bytes()).and_then(|_| self.out.flush()) {
            if e.kind() == io::ErrorKind::BrokenPipe {
                self.closed = true;
            }
        }
    }

    fn write_err(&mut self, text: &str) {
        let _ = self.err.write_all(text.as_bytes());
        let _ = self.err.flush();
    }

    /// A bare expression statement: `source = value`. Angles print as the value's tag says.
    pub fn value(&mut self, source: &str, value: &Value) {
        if self.quiet {
            return;
        }
        let line = match self.format {
            Format::Text => format!("{source} = {}\n", self.printer.format(value, 2)),
            Format::Json => json_line(source, value),
        };
        self.write_out(&line);
    }

    /// A `print` statement: the values side by side (text) or one object each (JSON).
    pub fn print(&mut self, items: &[(String, Value)]) {
        if self.quiet {
            return;
        }
        let text = match self.format {
            Format::Text => {
                let parts: Vec<String> = items.iter().map(|(_, v)| self.printer.format(v, 2)).collect();
                format!("{}\n", parts.join(" "))
            }
            Format::Json => items.iter().map(|(s, v)| json_line(s, v)).collect(),
        };
        self.write_out(&text);
    }

    /// A plain line on stdout (REPL answers, test summaries).
    pub fn line(&mut self, text: &str) {
        self.write_out(&format!("{text}\n"));
    }

    /// A line of text on stderr (a notice such as "interrupted").
    pub fn line_err(&mut self, text: &str) {
        self.write_err(&format!("{text}\n"));
    }

    /// An error or warning, rendered on stderr.
    pub fn diag(&mut self, d: &Diag) {
        let text = self.renderer.render(d, &self.sources);
        self.write_err(&text);
    }

    /// A warning raised while running. Warnings about the standard library's own files are not shown:
    /// they are known and curated (the Puma 560's link 1 breaks the triangle inequality, as in the toolbox).
    pub fn warning(&mut self, d: &Diag) {
        if self.sources.get(d.file()).name.starts_with("stdlib/") {
            return;
        }
        self.diag(d);
    }

    /// A failed `check`.
    pub fn check_failed(&mut self, d: &Diag) {
        self.diag(d);
    }
}

fn json_line(source: &str, value: &Value) -> String {
    let obj = serde_json::json!({"source": source, "type": value.ty().name(), "value": to_json(value)});
    format!("{obj}\n")
}
