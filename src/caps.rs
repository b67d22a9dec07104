//! The capability boundary: everything a run may touch outside its own values goes through here — the files
//! it reads (`use`, `urdf`, the script itself) and writes (`plot`, `write_csv`), the work it may spend
//! (steps, wall time, an interrupt) and the size of one allocation.
//!
//! **Invariant:** no other module of the language crate calls `std::fs`; a refused access is decided from the
//! path (made absolute and normalised, then with symlinks resolved) before any file is opened.
//!
//! Relative paths are relative to the folder of the script that names them (the REPL: the current folder);
//! `--out DIR` sends relative written paths into DIR instead.

use std::cell::RefCell;
use std::collections::HashSet;
use std::fs;
use std::io::Read;
use std::path::{Component, Path, PathBuf};
use std::rc::Rc;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

use crate::diag::{Diag, Span};
use crate::value::format_number;
use robo_engine::budget::{Budget, Exhausted};

/// The largest number of elements one value may hold by default (10⁸ numbers, 800 MB).
pub const MAX_ELEMENTS: usize = 100_000_000;
/// The largest file a script may read (scripts, URDF files).
pub const MAX_READ_BYTES: u64 = 64 << 20;

/// What files a run may read and write.
#[derive(Clone, Debug, Default)]
pub enum Policy {
    /// Any file the process may read or write.
    #[default]
    Open,
    /// Reads only inside these folders (and the built-in stdlib), no writes (grading, `robo run --sandbox`).
    Sandbox {
        /// The folders reads may come from (canonical).
        roots: Vec<PathBuf>,
    },
}

/// The limits of one run.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Evaluation steps (loop iterations, function calls, engine iterations); `None` = no limit.
    pub max_steps: Option<u64>,
    /// Wall time of one run; `None` = no limit.
    pub timeout: Option<Duration>,
    /// Elements of one value (vector, matrix, table, sample).
    pub max_elements: usize,
    /// Elements of all the large values a run makes together (`zeros`, samples, list literals, products):
    /// bounds the memory a loop of allocations can take; `None` = no limit.
    pub max_total: Option<f64>,
}

impl Default for Limits {
    /// `robo run` and the REPL: no step or time limit (a script may legitimately run long), 10⁸ elements.
    fn default() -> Self {
        Limits { max_steps: None, timeout: None, max_elements: MAX_ELEMENTS, max_total: None }
    }
}

impl Limits {
    /// The strict limits of the sandbox: 10 s, 10⁹ steps, 10⁷ elements per value, 2·10⁸ in all (1.6 GB).
    pub fn strict() -> Self {
        Limits {
            max_steps: Some(1_000_000_000),
            timeout: Some(Duration::from_secs(10)),
            max_elements: 10_000_000,
            max_total: Some(2e8),
        }
    }
}

/// The capabilities of a session: its file policy, output folder, limits, interrupt flag and the budget of
/// the run in progress.
#[derive(Clone, Debug, Default)]
pub struct Caps {
    /// What may be read and written.
    pub policy: Policy,
    /// Where relative written paths go instead of the script's folder (`--out DIR`).
    pub out: Option<PathBuf>,
    /// Steps, time, size.
    pub limits: Limits,
    /// Raised by Ctrl-C; stops the run in progress at its next check.
    pub interrupt: Arc<AtomicBool>,
    /// The budget of the run in progress (made by [`Caps::start_run`]).
    pub budget: Budget,
    /// Where writes may land (`robo run`: the script's folder, or `--out`); `None`: anywhere the policy allows
    /// (`--allow-write`, the REPL, the library).
    pub write_root: Option<PathBuf>,
    /// Every file the session read (the scripts, `use`d files, URDFs): never overwritten by the run.
    pub read_files: Rc<RefCell<HashSet<PathBuf>>>,
    /// Files never read whatever the policy (canonical paths): the solution sheet while a student's file runs.
    pub deny_read: Vec<PathBuf>,
    /// Writes succeed without touching the disk (the solution sheet run once per student by `robo grade`).
    pub discard_writes: bool,
    /// The elements made by the run in progress, for [`Limits::max_total`].
    pub made: Rc<std::cell::Cell<f64>>,
}

/// Why a write was refused although the policy allows writing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum WriteRefusal {
    /// The target is a `.robo` script.
    Script,
    /// The run read this file.
    ReadByRun,
    /// The target is outside the folder writes may land in.
    Outside(PathBuf),
}

/// Why a file could not be read or written.
#[derive(Debug)]
pub enum FileError {
    /// The policy refuses it.
    Refused {
        /// the path as resolved
        path: PathBuf,
        /// reading or writing
        write: bool,
        /// the folders reads may come from
        roots: Vec<PathBuf>,
    },
    /// Not a regular file (a folder, a device, a pipe).
    NotAFile {
        /// the path as resolved
        path: PathBuf,
    },
    /// Larger than [`MAX_READ_BYTES`].
    TooLarge {
        /// the path as resolved
        path: PathBuf,
        /// its size in bytes
        size: u64,
    },
    /// A write that would overwrite a script or a file the run read, or land outside its folder.
    WriteRefused {
        /// the path as resolved
        path: PathBuf,
        /// why
        why: WriteRefusal,
    },
    /// The operating system's error.
    Io {
        /// the path as resolved
        path: PathBuf,
        /// what went wrong
        error: std::io::Error,
    },
}

impl FileError {
    /// Why a file could not be read, in a few words (for the command line's own messages).
    pub fn reason(&self) -> String {
        match self {
            FileError::Io { error, .. } => error.to_string(),
            FileError::NotAFile { .. } => "not a regular file".to_string(),
            FileError::TooLarge { size, .. } => format!("{size} bytes, more than a script may have"),
            FileError::Refused { .. } | FileError::WriteRefused { .. } => "refused".to_string(),
        }
    }

    /// The diagnostic at `span`, the path argument, which the script wrote as `given`.
    pub fn diag(&self, span: Span, given: &str) -> Diag {
        match self {
            FileError::Refused { write: true, .. } => Diag::error(
                "robo::sandbox::write",
                format!("the sandbox refuses to write `{given}`: sandboxed runs write no files"),
                span,
                "refused by the sandbox",
            )
            .with_help("`robo grade` and `robo run --sandbox` write no files; outside the sandbox the file is written"),
            FileError::Refused { path, write: false, roots } => Diag::error(
                "robo::sandbox::read",
                format!("the sandbox refuses to read `{given}`: it is outside the script's folder"),
                span,
                "refused by the sandbox",
            )
            .with_help(format!(
                "a sandboxed script reads only files in its own folder{} and the standard library; this is `{}`",
                match roots.first() {
                    Some(r) => format!(" (`{}`)", r.display()),
                    None => String::new(),
                },
                path.display()
            )),
            FileError::WriteRefused { why, .. } => {
                let (reason, help) = match why {
                    WriteRefusal::Script => (
                        "it is a .robo script".to_string(),
                        "write plots and tables to .svg and .csv files".to_string(),
                    ),
                    WriteRefusal::ReadByRun => (
                        "this run read it".to_string(),
                        "write to another file name; a run never overwrites its own inputs".to_string(),
                    ),
                    WriteRefusal::Outside(root) => (
                        format!("it is outside `{}`, where this run writes", root.display()),
                        "write next to the script, or run with --out DIR or --allow-write".to_string(),
                    ),
                };
                Diag::error("robo::io::refused", format!("refusing to write `{given}`: {reason}"), span, "refused")
                    .with_help(help)
            }
            FileError::NotAFile { .. } => {
                Diag::error("robo::io::read", format!("`{given}` is not a regular file"), span, "not a file")
                    .with_help("give the path of a file (not a folder or a device)")
            }
            FileError::TooLarge { size, .. } => Diag::error(
                "robo::io::read",
                format!(
                    "`{given}` is {} MB, larger than the {} MB a script may read",
                    format_number((*size as f64 / 1e6).round()),
                    MAX_READ_BYTES >> 20
                ),
                span,
                "too large",
            ),
            FileError::Io { error, .. } => Diag::error(
                if matches!(error.kind(), std::io::ErrorKind::NotFound) {
                    "robo::io::not_found"
                } else {
                    "robo::io::read"
                },
                format!("cannot open `{given}`: {}", plain_io(error)),
                span,
                "here",
            )
            .with_help("paths are relative to the script's folder"),
        }
    }
}

/// An IO error in words, without the "(os error 2)" tail.
fn plain_io(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(k) => s[..k].to_lowercase(),
        None => s.to_lowercase(),
    }
}

/// `base/path` made absolute with `.` and `..` resolved lexically (no file system access).
pub fn normalise(path: &Path, base: Option<&Path>) -> PathBuf {
    let joined = match base {
        Some(b) if path.is_relative() => b.join(path),
        _ => path.to_path_buf(),
    };
    let absolute =
        if joined.is_relative() { std::env::current_dir().map(|d| d.join(&joined)).unwrap_or(joined) } else { joined };
    let mut out = PathBuf::new();
    for c in absolute.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other.as_os_str()),
        }
    }
    out
}

impl Caps {
    /// The capabilities of a sandboxed run of a script in `folder`: reads there only, no writes, strict limits.
    pub fn sandbox(folder: &Path) -> Caps {
        let root = normalise(folder, None);
        let root = root.canonicalize().unwrap_or(root);
        Caps { policy: Policy::Sandbox { roots: vec![root] }, limits: Limits::strict(), ..Caps::default() }
    }

    /// Starts the budget of a run: the step count and the clock start now, and a pending interrupt is
    /// cleared.
    pub fn start_run(&mut self) {
        self.interrupt.store(false, std::sync::atomic::Ordering::Relaxed);
        self.made = Rc::default();
        self.budget = if self.limits.max_steps.is_none() && self.limits.timeout.is_none() {
            // Ctrl-C still stops an unlimited run
            Budget::new(None, None, self.interrupt.clone())
        } else {
            Budget::new(self.limits.max_steps, self.limits.timeout, self.interrupt.clone())
        };
    }

    /// Whether the policy lets a run read `path` (already normalised).
    fn may_read(&self, path: &Path) -> Result<(), FileError> {
        if !self.deny_read.is_empty() {
            let resolved = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
            if self.deny_read.contains(&resolved) {
                let roots = match &self.policy {
                    Policy::Sandbox { roots } => roots.clone(),
                    Policy::Open => Vec::new(),
                };
                return Err(FileError::Refused { path: path.to_path_buf(), write: false, roots });
            }
        }
        match &self.policy {
            Policy::Open => Ok(()),
            Policy::Sandbox { roots } => {
                let inside = |p: &Path| roots.iter().any(|r| p.starts_with(r));
                // lexically first, then with symlinks resolved (metadata only, nothing is opened)
                let resolved = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
                if inside(path) && inside(&resolved) {
                    Ok(())
                } else {
                    Err(FileError::Refused { path: path.to_path_buf(), write: false, roots: roots.clone() })
                }
            }
        }
    }

    /// The resolved path a script's `path` names for reading, if the policy allows it (nothing is opened).
    pub fn read_path(&self, path: &str, base: Option<&Path>) -> Result<PathBuf, FileError> {
        let p = normalise(Path::new(path), base);
        self.may_read(&p)?;
        Ok(p)
    }

    /// Reads a text file a script names (relative to `base`, its folder): a regular file of at most
    /// [`MAX_READ_BYTES`], allowed by the policy.
    pub fn read_text(&self, path: &str, base: Option<&Path>) -> Result<(PathBuf, String), FileError> {
        let p = self.read_path(path, base)?;
        let text = read_regular(&p)?;
        self.note_read(&p);
        Ok((p, text))
    }

    /// Reads a binary file a script names (a mesh), as [`Caps::read_text`] reads text.
    pub fn read_bytes(&self, path: &str, base: Option<&Path>) -> Result<(PathBuf, Vec<u8>), FileError> {
        let p = self.read_path(path, base)?;
        let meta = fs::metadata(&p).map_err(|error| FileError::Io { path: p.clone(), error })?;
        if !meta.is_file() {
            return Err(FileError::NotAFile { path: p });
        }
        if meta.len() > MAX_READ_BYTES {
            return Err(FileError::TooLarge { path: p, size: meta.len() });
        }
        let mut data = Vec::new();
        fs::File::open(&p)
            .and_then(|f| f.take(MAX_READ_BYTES + 1).read_to_end(&mut data))
            .map_err(|error| FileError::Io { path: p.clone(), error })?;
        self.note_read(&p);
        Ok((p, data))
    }

    /// Records that the session read `path` (so no run overwrites it).
    pub fn note_read(&self, path: &Path) {
        let p = normalise(path, None);
        let p = p.canonicalize().unwrap_or(p);
        self.read_files.borrow_mut().insert(p);
    }

    /// Writes a file a script names: relative paths go next to the script (`base`) or into `--out`.
    /// Returns the path written.
    pub fn write(&self, path: &str, base: Option<&Path>, data: &[u8]) -> Result<PathBuf, FileError> {
        let given = Path::new(path);
        let base = match &self.out {
            Some(out) => Some(out.as_path()),
            None => base,
        };
        let p = normalise(given, base);
        if self.discard_writes {
            return Ok(p);
        }
        if let Policy::Sandbox { roots } = &self.policy {
            return Err(FileError::Refused { path: p, write: true, roots: roots.clone() });
        }
        let refuse = |why| Err(FileError::WriteRefused { path: p.clone(), why });
        if p.extension().is_some_and(|e| e == "robo") {
            return refuse(WriteRefusal::Script);
        }
        let resolved = p.canonicalize().unwrap_or_else(|_| p.clone());
        if self.read_files.borrow().contains(&resolved) {
            return refuse(WriteRefusal::ReadByRun);
        }
        if let Some(root) = &self.write_root {
            let root_resolved = root.canonicalize().unwrap_or_else(|_| root.clone());
            let parent = p.parent().map(|d| d.canonicalize().unwrap_or_else(|_| d.to_path_buf()));
            if !(p.starts_with(root) || parent.is_some_and(|d| d.starts_with(&root_resolved))) {
                return refuse(WriteRefusal::Outside(root.clone()));
            }
        }
        fs::write(&p, data).map_err(|error| FileError::Io { path: p.clone(), error })?;
        Ok(p)
    }

    /// Checks that a value of `elements` numbers may be made.
    pub fn check_size(&self, elements: f64, span: Span) -> Result<(), Diag> {
        size_check(elements, self.limits.max_elements, span)?;
        if let Some(total) = self.limits.max_total {
            let made = self.made.get() + elements;
            self.made.set(made);
            if made > total {
                return Err(Diag::error(
                    "robo::limit::size",
                    format!(
                        "the run has made {} numbers in all, more than the {} a sandboxed run may make",
                        format_number(made),
                        format_number(total)
                    ),
                    span,
                    "one value too many",
                )
                .with_help("keep fewer large values, or make them smaller"));
            }
        }
        Ok(())
    }
}

/// The entries of a folder, sorted by name, hidden ones (`.name`) left out.
pub fn list_dir(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
        .collect();
    entries.sort();
    Ok(entries)
}

/// Writes a file the command itself makes (`robo grade --report`), creating its folder.
pub fn write_output(path: &Path, data: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir)?;
    }
    fs::write(path, data)
}

/// Reads a regular file of at most [`MAX_READ_BYTES`] as text (the script itself, `:load`).
pub fn read_regular(p: &Path) -> Result<String, FileError> {
    let meta = fs::metadata(p).map_err(|error| FileError::Io { path: p.to_path_buf(), error })?;
    if !meta.is_file() {
        return Err(FileError::NotAFile { path: p.to_path_buf() });
    }
    if meta.len() > MAX_READ_BYTES {
        return Err(FileError::TooLarge { path: p.to_path_buf(), size: meta.len() });
    }
    let mut text = String::new();
    fs::File::open(p)
        .and_then(|f| f.take(MAX_READ_BYTES + 1).read_to_string(&mut text))
        .map_err(|error| FileError::Io { path: p.to_path_buf(), error })?;
    Ok(text)
}

/// Every .robo file under the given paths (files as given, folders searched), sorted; the first path that
/// does not exist is the error.
pub fn robo_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, PathBuf> {
    if let Some(missing) = paths.iter().find(|p| !p.exists()) {
        return Err(missing.clone());
    }
    let mut out = Vec::new();
    fn walk(p: &Path, out: &mut Vec<PathBuf>) {
        if p.is_dir() {
            let mut entries: Vec<PathBuf> = fs::read_dir(p).into_iter().flatten().flatten().map(|e| e.path()).collect();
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
    Ok(out)
}

/// The size check of one value: an error naming the size and the cap.
pub fn size_check(elements: f64, cap: usize, span: Span) -> Result<(), Diag> {
    if elements <= cap as f64 {
        return Ok(());
    }
    Err(Diag::error(
        "robo::limit::size",
        format!(
            "this value would hold {} numbers, more than the {} one value may hold",
            format_number(elements),
            format_number(cap as f64)
        ),
        span,
        "too large",
    )
    .with_help("make it smaller; one value holds at most 10⁸ numbers (800 MB), 10⁷ in the sandbox"))
}

/// The diagnostic of a budget that stopped the run at `span`.
pub fn limit_diag(e: Exhausted, span: Span) -> Diag {
    match e {
        Exhausted::Steps { limit } => Diag::error(
            "robo::limit::steps",
            format!("the run stopped after {} steps, its limit", format_number(limit as f64)),
            span,
            "the limit was reached here",
        )
        .with_help("a loop or recursion that does not end? raise the limit with --max-steps N"),
        Exhausted::Time { limit } => Diag::error(
            "robo::limit::time",
            format!("the run stopped after {} s, its time limit", format_number(limit.as_secs_f64())),
            span,
            "the time ran out here",
        )
        .with_help("a loop that does not end? raise the limit with --timeout, e.g. --timeout 60s"),
        Exhausted::Interrupted => Diag::error("robo::limit::interrupt", "interrupted", span, "stopped here (Ctrl-C)"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalise_resolves_dots_against_the_base() {
        let p = normalise(Path::new("../b/./c.robo"), Some(Path::new("/x/y")));
        assert_eq!(p, PathBuf::from("/x/b/c.robo"));
        assert_eq!(normalise(Path::new("/etc/hostname"), Some(Path::new("/x"))), PathBuf::from("/etc/hostname"));
    }

    #[test]
    fn the_sandbox_refuses_reads_outside_and_every_write() {
        let caps = Caps { policy: Policy::Sandbox { roots: vec![PathBuf::from("/srv/hw")] }, ..Caps::default() };
        assert!(caps.read_path("arm.urdf", Some(Path::new("/srv/hw"))).is_ok());
        assert!(matches!(
            caps.read_path("../../etc/passwd", Some(Path::new("/srv/hw"))),
            Err(FileError::Refused { write: false, .. })
        ));
        assert!(matches!(caps.read_path("/etc/hostname", None), Err(FileError::Refused { .. })));
        assert!(matches!(
            caps.write("out.svg", Some(Path::new("/srv/hw")), b""),
            Err(FileError::Refused { write: true, .. })
        ));
    }

    #[test]
    fn sizes_over_the_cap_are_errors() {
        assert!(size_check(1e8, MAX_ELEMENTS, Span::default()).is_ok());
        let d = size_check(1e9, MAX_ELEMENTS, Span::default()).unwrap_err();
        assert_eq!(d.code, "robo::limit::size");
        assert!(size_check(f64::INFINITY, MAX_ELEMENTS, Span::default()).is_err());
    }
}
