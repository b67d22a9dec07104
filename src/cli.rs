//! The command line: `robo run|check|test|repl|help`, exit codes 0 (ok), 1 (a check failed), 2 (error).

use std::path::{Path, PathBuf};

use std::time::Duration;

use clap::{Parser, Subcommand, ValueEnum};

use crate::caps::Caps;

use crate::output::{Format, Output};
use crate::session::{Session, Status};

/// robo — a declarative robotics language.
#[derive(Parser, Debug)]
#[command(
    name = "robo",
    version,
    disable_help_subcommand = true,
    about = "A declarative robotics language: kinematics, dynamics, trajectories, planning"
)]
pub struct Cli {
    /// What to do (the REPL when left out).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Output formats of `robo run`.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum FormatArg {
    /// `source = value` lines for people.
    Text,
    /// One JSON object per printed value, one per line.
    Json,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a script.
    Run {
        /// The .robo file (`-`: read the script from standard input).
        file: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: FormatArg,
        /// Write the files the script writes (plots, CSV) into DIR instead of next to the script.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Stop the run after this much wall time: `5s`, `500ms`, `2m` (default: no limit).
        #[arg(long, value_name = "TIME", value_parser = parse_duration)]
        timeout: Option<Duration>,
        /// Stop the run after N evaluation steps (loop iterations, calls, engine iterations).
        #[arg(long, value_name = "N")]
        max_steps: Option<u64>,
        /// Run under the grading sandbox: reads only in the script's folder and the stdlib, no writes,
        /// strict limits (10 s, 10⁹ steps, 10⁷ numbers per value, 2·10⁸ in all) unless --timeout/--max-steps say
        /// otherwise.
        #[arg(long)]
        sandbox: bool,
        /// Let the script write files anywhere (by default only next to itself, or under --out).
        #[arg(long)]
        allow_write: bool,
    },
    /// Parse and check a script without running it.
    Check {
        /// The .robo file.
        file: PathBuf,
    },
    /// Run the `check` statements of files (folders are searched for .robo files).
    Test {
        /// Files or folders (default: the current folder).
        paths: Vec<PathBuf>,
    },
    /// Grade students' answer files against a solution sheet.
    Grade {
        /// The solution sheet (`exercise "title" { … task … }`).
        solution: PathBuf,
        /// One answers file, or a folder of them (one .robo file or folder per student).
        answers: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: GradeFormatArg,
        /// Write a class summary (points histogram, pass rates per task, common failures) into DIR.
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
        /// The student id of a single answers file (else its `id "…"` line, else its file name).
        #[arg(long, value_name = "ID")]
        student: Option<String>,
        /// Exit with 1 when a student scores below this: points (`6`) or a percentage (`75%`).
        #[arg(long, value_name = "SCORE", value_parser = parse_score)]
        min_score: Option<(f64, bool)>,
        /// Wall time each answers file may take (default 10s).
        #[arg(long, value_name = "TIME", value_parser = parse_duration)]
        timeout: Option<Duration>,
        /// Evaluation steps each answers file may take (default 10⁹).
        #[arg(long, value_name = "N")]
        max_steps: Option<u64>,
    },
    /// A student's personal parameters and the task texts of a solution sheet (never the expected values).
    Sheet {
        /// The solution sheet.
        solution: PathBuf,
        /// The student id.
        #[arg(long, value_name = "ID")]
        student: String,
    },
    /// Format .robo files canonically, in place (folders: every .robo file under them).
    Fmt {
        /// Rewrite nothing: print what would change and exit 1 if anything would.
        #[arg(long)]
        check: bool,
        /// Files or folders (default: the current folder).
        paths: Vec<PathBuf>,
    },
    /// The long explanation of a diagnostic code, with an example.
    Explain {
        /// The code, e.g. robo::name::unknown (the `robo::` may be left out).
        code: String,
    },
    /// The interactive prompt.
    Repl,
    /// The doc entry of a builtin, or the list of builtins.
    Help {
        /// A builtin's name.
        name: Option<String>,
    },
}

fn read(path: &Path) -> Result<String, i32> {
    crate::caps::read_regular(path).map_err(|e| {
        eprintln!("error[robo::io]: cannot read `{}`: {}", path.display(), e.reason());
        2
    })
}

/// The script on standard input (`robo run -`), at most as large as a file may be.
fn read_stdin() -> Result<String, i32> {
    use std::io::Read;
    let mut bytes = Vec::new();
    let limit = crate::caps::MAX_READ_BYTES;
    if let Err(e) = std::io::stdin().lock().take(limit + 1).read_to_end(&mut bytes) {
        eprintln!("error[robo::io]: cannot read standard input: {e}");
        return Err(2);
    }
    if bytes.len() as u64 > limit {
        eprintln!("error[robo::io]: standard input is larger than a script may be ({} MB)", limit >> 20);
        return Err(2);
    }
    String::from_utf8(bytes).map_err(|e| {
        eprintln!(
            "error[robo::io::utf8]: standard input is not UTF-8 text (invalid byte at {})",
            e.utf8_error().valid_up_to()
        );
        2
    })
}

/// Output formats of `robo grade`.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum GradeFormatArg {
    /// Points and feedback for people.
    Text,
    /// Gradescope results.json: one object per student, one per line.
    Json,
    /// JUnit XML.
    Junit,
    /// A gradebook: one row per student, points per task.
    Csv,
}

/// `6` (points) or `75%`.
fn parse_score(s: &str) -> Result<(f64, bool), String> {
    let (number, percent) = match s.trim().strip_suffix('%') {
        Some(n) => (n, true),
        None => (s.trim(), false),
    };
    match number.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok((x, percent)),
        _ => Err(format!("`{s}` is not a score like 6 or 75%")),
    }
}

/// `5s`, `500ms`, `2m`, `1h` or plain seconds.
fn parse_duration(s: &str) -> Result<Duration, String> {
    let s = s.trim();
    let split = s.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(s.len());
    let (number, unit) = s.split_at(split);
    let x: f64 = number.trim().parse().map_err(|_| format!("`{s}` is not a time like 5s, 500ms or 2m"))?;
    let scale = match unit {
        "" | "s" => 1.0,
        "ms" => 1e-3,
        "m" | "min" => 60.0,
        "h" => 3600.0,
        other => return Err(format!("unknown time unit `{other}`: use ms, s, m or h")),
    };
    let secs = x * scale;
    if !(0.0..1e9).contains(&secs) {
        return Err(format!("`{s}` is not a usable time"));
    }
    Ok(Duration::from_secs_f64(secs))
}

/// The capabilities `robo run` was asked for.
fn run_caps(
    file: &Path,
    out: Option<PathBuf>,
    timeout: Option<Duration>,
    max_steps: Option<u64>,
    sandbox: bool,
) -> Caps {
    let mut caps = if sandbox {
        Caps::sandbox(file.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")))
    } else {
        Caps::default()
    };
    caps.out = out;
    if timeout.is_some() {
        caps.limits.timeout = timeout;
    }
    if max_steps.is_some() {
        caps.limits.max_steps = max_steps;
    }
    caps
}

/// Runs the command line; returns the exit code.
pub fn main_with(cli: Cli) -> i32 {
    match cli.command {
        None | Some(Command::Repl) => crate::repl::run(),
        Some(Command::Run { file, format, out, timeout, max_steps, sandbox, allow_write }) => {
            let from_stdin = file.as_os_str() == "-";
            let text = if from_stdin { read_stdin() } else { read(&file) };
            let Ok(text) = text else { return 2 };
            let format = match format {
                FormatArg::Text => Format::Text,
                FormatArg::Json => Format::Json,
            };
            if let Some(dir) = &out {
                if !dir.is_dir() {
                    eprintln!("error[robo::io]: `--out {}` is not a folder", dir.display());
                    return 2;
                }
            }
            let mut caps = run_caps(&file, out, timeout, max_steps, sandbox);
            if !allow_write && !from_stdin {
                // writes land next to the script, or under --out
                let folder = file.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
                caps.write_root = Some(caps.out.clone().unwrap_or_else(|| crate::caps::normalise(folder, None)));
            }
            let mut session = Session::with_caps(Output::stdio(format), caps);
            session.interp.stack_budget = crate::eval::CLI_STACK_BUDGET;
            if from_stdin {
                // a script on standard input is in the current folder
                return session.run_source("<stdin>", &text, None).exit_code();
            }
            session.run_source(&file.display().to_string(), &text, Some(&file)).exit_code()
        }
        Some(Command::Check { file }) => {
            let Ok(text) = read(&file) else { return 2 };
            let mut session = Session::new(Output::stdio(Format::Text));
            let status = session.check_source(&file.display().to_string(), &text, Some(&file));
            if status == Status::Ok {
                println!("{}: no problems found", file.display());
            }
            status.exit_code()
        }
        Some(Command::Test { paths }) => test(paths),
        Some(Command::Grade { solution, answers, format, report, student, min_score, timeout, max_steps }) => {
            let mut opts = crate::grade::Options {
                format: match format {
                    GradeFormatArg::Text => crate::grade::GradeFormat::Text,
                    GradeFormatArg::Json => crate::grade::GradeFormat::Json,
                    GradeFormatArg::Junit => crate::grade::GradeFormat::Junit,
                    GradeFormatArg::Csv => crate::grade::GradeFormat::Csv,
                },
                report,
                student,
                min_score,
                ..Default::default()
            };
            if let Some(t) = timeout {
                opts.timeout = t;
            }
            if let Some(n) = max_steps {
                opts.max_steps = n;
            }
            crate::grade::run(&solution, &answers, &opts)
        }
        Some(Command::Sheet { solution, student }) => crate::grade::sheet(&solution, &student),
        Some(Command::Help { name }) => help(name.as_deref()),
        Some(Command::Fmt { check, paths }) => fmt(paths, check),
        Some(Command::Explain { code }) => {
            let full =
                if code.starts_with("robo::") || code == "robo" { code.clone() } else { format!("robo::{code}") };
            match crate::explain::get(full.trim()) {
                Some(e) => {
                    emit(&crate::explain::render(e, crate::help::width()));
                    0
                }
                None => {
                    eprintln!("{}", crate::explain::unknown(full.trim()));
                    2
                }
            }
        }
    }
}

/// Writes to stdout; a reader that went away (`robo help | head`) ends the output quietly.
fn emit(text: &str) -> bool {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|_| out.flush()).is_ok()
}

fn help(name: Option<&str>) -> i32 {
    let width = crate::help::width();
    match name {
        Some(n) => match crate::help::topic(n, width) {
            Some(text) => {
                emit(&text);
                0
            }
            None => {
                eprintln!("{}", crate::help::unknown(n));
                2
            }
        },
        None => {
            emit(&crate::help::listing(width));
            0
        }
    }
}

/// The .robo files under the paths a command was given (the current folder when none), or the exit code
/// after saying which path does not exist.
fn files_of(paths: Vec<PathBuf>) -> Result<Vec<PathBuf>, i32> {
    let paths = if paths.is_empty() { vec![PathBuf::from(".")] } else { paths };
    crate::caps::robo_files(&paths).map_err(|missing| {
        eprintln!("error[robo::io::not_found]: no such file or folder `{}`", missing.display());
        2
    })
}

fn fmt(paths: Vec<PathBuf>, check: bool) -> i32 {
    let files = match files_of(paths) {
        Ok(files) => files,
        Err(code) => return code,
    };
    let (mut changed, mut errors) = (0, 0);
    for file in &files {
        let Ok(text) = read(file) else {
            errors += 1;
            continue;
        };
        match crate::fmt::format(&text) {
            Ok(formatted) if formatted == text => {}
            Ok(formatted) => {
                changed += 1;
                if check {
                    let mut report = format!("{} is not formatted:\n", file.display());
                    for line in crate::fmt::diff(&text, &formatted) {
                        report.push_str(&line);
                        report.push('\n');
                    }
                    if !emit(&report) {
                        return 1;
                    }
                } else if let Err(e) = crate::caps::write_output(file, formatted.as_bytes()) {
                    eprintln!("error[robo::io::write]: cannot write `{}`: {e}", file.display());
                    errors += 1;
                } else {
                    emit(&format!("formatted {}\n", file.display()));
                }
            }
            Err(crate::fmt::FmtError::Syntax(diags)) => {
                errors += 1;
                let mut output = Output::stdio(Format::Text);
                output.sources.add(file.display().to_string(), text.as_str());
                for d in &diags {
                    output.diag(d);
                }
            }
            Err(crate::fmt::FmtError::Meaning) => {
                errors += 1;
                eprintln!(
                    "error[robo::fmt::meaning]: formatting `{}` would change what it means, so it is left as it is \
                     (a bug of robo fmt: please report the file)",
                    file.display()
                );
            }
        }
    }
    if errors > 0 {
        2
    } else if check && changed > 0 {
        eprintln!("{changed} of {} files are not formatted (`robo fmt` formats them)", files.len());
        1
    } else {
        0
    }
}

fn test(paths: Vec<PathBuf>) -> i32 {
    let files = match files_of(paths) {
        Ok(files) => files,
        Err(code) => return code,
    };
    if files.is_empty() {
        eprintln!("error[robo::test::none]: no .robo files found");
        return 2;
    }
    let (mut passed, mut failed, mut errors) = (0, 0, 0);
    for file in &files {
        let Ok(text) = read(file) else {
            errors += 1;
            continue;
        };
        let mut output = Output::stdio(Format::Text);
        output.quiet = true;
        let mut session = Session::new(output);
        session.interp.stack_budget = crate::eval::CLI_STACK_BUDGET;
        let status = session.run_source(&file.display().to_string(), &text, Some(file));
        let c = session.interp.checks;
        passed += c.passed;
        failed += c.failed;
        let verdict = match status {
            Status::Ok => "ok",
            Status::CheckFailed => "FAILED",
            Status::Error | Status::Interrupted => {
                errors += 1;
                "ERROR"
            }
        };
        if !emit(&format!("{} ... {verdict} ({} passed, {} failed)\n", file.display(), c.passed, c.failed)) {
            return 0; // the reader went away
        }
    }
    emit(&format!("\n{} files, {errors} with errors\nchecks: {passed} passed, {failed} failed\n", files.len()));
    if errors > 0 {
        2
    } else if failed > 0 {
        1
    } else {
        0
    }
}
