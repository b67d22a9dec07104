//! The command line: `robo run|check|test|repl|help`, exit codes 0 (ok), 1 (a check failed), 2 (error).

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand, ValueEnum};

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
        /// The .robo file.
        file: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: FormatArg,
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
    /// The interactive prompt.
    Repl,
    /// The doc entry of a builtin, or the list of builtins.
    Help {
        /// A builtin's name.
        name: Option<String>,
    },
}

fn read(path: &Path) -> Result<String, i32> {
    std::fs::read_to_string(path).map_err(|e| {
        eprintln!("error[robo::io]: cannot read `{}`: {e}", path.display());
        2
    })
}

/// Runs the command line; returns the exit code.
pub fn main_with(cli: Cli) -> i32 {
    match cli.command {
        None | Some(Command::Repl) => crate::repl::run(),
        Some(Command::Run { file, format }) => {
            let Ok(text) = read(&file) else { return 2 };
            let format = match format {
                FormatArg::Text => Format::Text,
                FormatArg::Json => Format::Json,
            };
            let mut session = Session::new(Output::stdio(format));
            session.interp.stack_budget = crate::eval::CLI_STACK_BUDGET;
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
        Some(Command::Help { name }) => help(name.as_deref()),
    }
}

fn help(name: Option<&str>) -> i32 {
    match name {
        Some(n) => match crate::builtins::lookup(n) {
            Some(b) => {
                print!("{}", b.help_text());
                0
            }
            None => {
                let names = crate::builtins::all().iter().map(|b| b.name);
                match crate::diag::did_you_mean(n, names) {
                    Some(s) => eprintln!("no builtin `{n}`; did you mean `{s}`?"),
                    None => eprintln!("no builtin `{n}`; `robo help` lists them"),
                }
                2
            }
        },
        None => {
            let mut family = "";
            for b in crate::builtins::all() {
                if b.family != family {
                    family = b.family;
                    println!("\n{family}:");
                }
                println!("  {:<12} {}", b.name, b.summary);
            }
            0
        }
    }
}

/// Every .robo file under the given paths, sorted.
pub fn collect_robo_files(paths: &[PathBuf]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    fn walk(p: &Path, out: &mut Vec<PathBuf>) {
        if p.is_dir() {
            let mut entries: Vec<PathBuf> =
                std::fs::read_dir(p).into_iter().flatten().flatten().map(|e| e.path()).collect();
            entries.sort();
            for e in entries {
                walk(&e, out);
            }
        } else if p.extension().is_some_and(|x| x == "robo") {
            out.push(p.to_path_buf());
        }
    }
    for p in paths {
        if p.is_file() {
            out.push(p.clone());
        } else {
            walk(p, &mut out);
        }
    }
    out
}

fn test(paths: Vec<PathBuf>) -> i32 {
    let paths = if paths.is_empty() { vec![PathBuf::from(".")] } else { paths };
    let files = collect_robo_files(&paths);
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
            Status::Error => {
                errors += 1;
                "ERROR"
            }
        };
        println!("{} ... {verdict} ({} passed, {} failed)", file.display(), c.passed, c.failed);
    }
    println!();
    println!("{} files, {errors} with errors", files.len());
    println!("checks: {passed} passed, {failed} failed");
    if errors > 0 {
        2
    } else if failed > 0 {
        1
    } else {
        0
    }
}
