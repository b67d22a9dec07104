//! Helpers shared by the integration tests: run robo source in-process and capture what it prints.

#![allow(dead_code)]

use std::cell::RefCell;
use std::io::Write;
use std::path::Path;
use std::rc::Rc;

use robo::output::{Format, Output};
use robo::session::{Session, Status};

/// A writer whose bytes can be read after the session is done.
#[derive(Clone, Default)]
pub struct Buf(pub Rc<RefCell<Vec<u8>>>);

impl Write for Buf {
    fn write(&mut self, data: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().extend_from_slice(data);
        Ok(data.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Buf {
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.0.borrow()).into_owned()
    }
}

/// A fresh, empty folder under the system's temporary folder, named after `name`; it and what a test
/// wrote into it are removed when this is dropped, also when the test fails, so test runs leave nothing
/// behind. It reads as the folder's path.
pub struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

/// A [`Scratch`] folder named `robo-test-{name}-…`.
pub fn empty_dir(name: &str) -> Scratch {
    Scratch(tempfile::Builder::new().prefix(&format!("robo-test-{name}-")).tempdir().expect("a scratch folder"))
}

/// What one run printed and how it ended.
pub struct Run {
    pub stdout: String,
    pub stderr: String,
    pub status: Status,
}

/// A session writing into buffers, without colour.
pub fn session(format: Format) -> (Session, Buf, Buf) {
    let (out, err) = (Buf::default(), Buf::default());
    let output = Output::new(format, Box::new(out.clone()), Box::new(err.clone()), false);
    (Session::new(output), out, err)
}

/// Runs source text as a script named `name` (at `path`, for `use`).
pub fn run_text(name: &str, text: &str, path: Option<&Path>, format: Format) -> Run {
    let (mut s, out, err) = session(format);
    let status = s.run_source(name, text, path);
    Run { stdout: out.text(), stderr: err.text(), status }
}

/// [`run_text`] with the files the script writes sent to `out` (`--out`), so a test case never writes
/// into the repository.
pub fn run_text_out(name: &str, text: &str, path: Option<&Path>, format: Format, out: &Path) -> Run {
    let (mut s, stdout, err) = session(format);
    s.caps.out = Some(out.to_path_buf());
    let status = s.run_source(name, text, path);
    Run { stdout: stdout.text(), stderr: err.text(), status }
}

/// Runs source text and returns stdout, panicking with the diagnostics if it did not succeed.
pub fn run_ok(text: &str) -> String {
    let r = run_text("<test>", text, None, Format::Text);
    assert_eq!(r.status, Status::Ok, "script failed:\n{text}\n--- stderr:\n{}", r.stderr);
    r.stdout
}

/// Evaluates one expression and returns its JSON `value`.
pub fn eval_json(expr: &str) -> serde_json::Value {
    let r = run_text("<test>", expr, None, Format::Json);
    assert_eq!(r.status, Status::Ok, "`{expr}` failed:\n{}", r.stderr);
    let line = r.stdout.lines().last().unwrap_or_else(|| panic!("`{expr}` printed nothing"));
    let obj: serde_json::Value = serde_json::from_str(line).expect("valid JSON");
    obj["value"].clone()
}

/// The project root.
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every number in a JSON value (arrays, `{"value": …}` list items, dual quaternion parts), in order.
pub fn flatten(v: &serde_json::Value, out: &mut Vec<f64>) {
    use serde_json::Value as Json;
    match v {
        Json::Number(n) => out.push(n.as_f64().unwrap()),
        Json::Array(items) => items.iter().for_each(|i| flatten(i, out)),
        Json::Object(o) if o.contains_key("value") => flatten(&o["value"], out),
        Json::Object(o) => ["real", "dual"].iter().for_each(|k| flatten(&o[*k], out)),
        other => panic!("unexpected {other}"),
    }
}

/// The reference values of the Robotics Toolbox (a copy of shared/reference/rtb-1.5-reference.json).
pub fn rtb_reference() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(root().join("tests/data/rtb-1.5-reference.json")).unwrap()).unwrap()
}

/// Builds a stdlib robot through the language and returns its engine chain.
pub fn stdlib_robot(name: &str) -> robo_engine::model::Robot {
    let (mut session, _, err) = session(robo::output::Format::Text);
    let status = session.run_source("<robot>", &format!("use \"robots/{name}\"\n"), None);
    assert_eq!(status, robo::session::Status::Ok, "{}", err.text());
    match session.interp.lookup(&std::rc::Rc::from(name)) {
        Some(robo::value::Value::Robot(r)) => r.robot.clone(),
        other => panic!("{name}: {other:?}"),
    }
}
