//! Exercises as they run: the personal parameters drawn for a student, each task's expected value, points,
//! tolerance and hints, and the answers of a student's file. The `grade` module compares them.
//!
//! A personal parameter is drawn from a stable hash, so a sheet is the same for a student forever:
//! `index = splitmix64(fnv1a64(title ␀ student ␀ name)) mod count` over the UTF-8 bytes, where `count` is the
//! number of choices and the choices are in the order written (a range `lo..hi` with `step: s` is
//! lo, lo + s, …, up to hi).

use std::rc::Rc;

use crate::syntax::units::Dim;
use crate::syntax::{Expr, ExprKind, Span, TaskDef};
use crate::value::Value;

/// The tolerances of a task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tol {
    /// Absolute tolerance of numbers, entries and distances (m).
    pub abs: f64,
    /// Relative tolerance of numbers and entries: `|got − expected| ≤ abs + rel·|expected|`.
    pub rel: f64,
    /// Tolerance of angles and of the rotation angle between two orientations (rad).
    pub angle: f64,
}

impl Default for Tol {
    /// Without `tol`: 1e-3 absolute (answers copied with four decimals pass), 1e-4 relative, 1e-3 rad.
    fn default() -> Self {
        Tol { abs: 1e-3, rel: 1e-4, angle: 1e-3 }
    }
}

impl Tol {
    /// `tol X`: a length sets the distance tolerance, an angle the angle tolerance, a plain number both; an
    /// explicit tolerance is absolute only.
    pub fn given(x: f64, dim: Option<Dim>) -> Tol {
        let default = Tol::default();
        match dim {
            Some(Dim::Length) => Tol { abs: x, rel: 0.0, angle: default.angle },
            _ => Tol { abs: x, rel: 0.0, angle: x },
        }
    }

    /// Whether `got` is within tolerance of `expected`.
    pub fn close(&self, got: f64, expected: f64) -> bool {
        (got - expected).abs() <= self.abs + self.rel * expected.abs()
    }
}

/// A personal parameter as drawn.
#[derive(Clone, Debug)]
pub struct ParamRecord {
    /// Its name.
    pub name: Rc<str>,
    /// Its value for this student.
    pub value: Value,
    /// The unit kind it was written in (for `robo sheet`: `L1 = 0.7 m`).
    pub dim: Option<Dim>,
}

/// A task with its values for one student.
#[derive(Clone, Debug)]
pub struct TaskRecord {
    /// The task as written.
    pub def: Rc<TaskDef>,
    /// Points.
    pub points: f64,
    /// Tolerances.
    pub tol: Tol,
    /// The expected value.
    pub expected: Value,
    /// The hints: text, and the value a wrong answer that deserves it has.
    pub hints: Vec<(String, Value)>,
}

/// An exercise as run for one student.
#[derive(Clone, Debug, Default)]
pub struct ExerciseRecord {
    /// The title.
    pub title: String,
    /// Its parameters in order.
    pub params: Vec<ParamRecord>,
    /// Its tasks in order.
    pub tasks: Vec<TaskRecord>,
}

/// One `answer ID = value` of a student's file.
#[derive(Clone, Debug)]
pub struct AnswerRecord {
    /// The task id.
    pub id: Rc<str>,
    /// The value.
    pub value: Value,
    /// The statement.
    pub span: Span,
}

/// What a run records of exercises and answers.
#[derive(Clone, Debug, Default)]
pub struct Grading {
    /// The student whose parameters are drawn (`None`: every parameter takes its first choice).
    pub student: Option<String>,
    /// Exercises defined, in order.
    pub exercises: Vec<ExerciseRecord>,
    /// Answers given, in order (a later answer to the same task replaces an earlier one).
    pub answers: Vec<AnswerRecord>,
    /// The `id "…"` of the file, if it has one.
    pub id_line: Option<String>,
    /// Running a student's file: an `exercise` there is an error.
    pub answers_only: bool,
    /// The exercise being defined.
    pub current: Option<usize>,
}

fn fnv1a64(bytes: impl Iterator<Item = u8>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The choice of `count` that parameter `name` of exercise `title` takes for `student`.
pub fn pick(title: &str, student: &str, name: &str, count: usize) -> usize {
    let bytes = title.bytes().chain([0]).chain(student.bytes()).chain([0]).chain(name.bytes());
    (splitmix64(fnv1a64(bytes)) % count.max(1) as u64) as usize
}

/// The most choices a range may offer.
pub const MAX_CHOICES: usize = 1_000_000;

/// The choices of a range `lo..hi` by `step`: lo, lo + step, …, hi (rounded to 12 significant digits, so
/// 0.5 + 2·0.1 is 0.7). `Err` says what is wrong.
pub fn range_choices(lo: f64, hi: f64, step: f64) -> Result<Vec<f64>, String> {
    if !(step > 0.0 && step.is_finite()) {
        return Err("`step:` must be a positive number".into());
    }
    if hi < lo {
        return Err(format!("the range is empty: {lo} is larger than {hi}"));
    }
    let n = ((hi - lo) / step + 1e-9).floor() + 1.0;
    if n > MAX_CHOICES as f64 {
        return Err(format!("the range offers {n} choices, more than {MAX_CHOICES}"));
    }
    Ok((0..n as usize).map(|k| round12(lo + k as f64 * step)).collect())
}

fn round12(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// The unit kind a literal is written in: `0.5m` → length, `0.5m..1m` → length, `[10deg, 20deg]` → angle.
pub fn literal_dim(e: &Expr) -> Option<Dim> {
    match &e.kind {
        ExprKind::Num { dim, .. } => *dim,
        ExprKind::Unary { expr, .. } => literal_dim(expr),
        ExprKind::Range { lo, .. } => literal_dim(lo),
        ExprKind::List(items) => items.first().and_then(literal_dim),
        _ => None,
    }
}

/// Whether a value can be an expected value: what the comparison rules know.
pub fn comparable(v: &Value) -> bool {
    match v {
        Value::Num(_)
        | Value::Angle(_)
        | Value::Bool(_)
        | Value::Str(_)
        | Value::Vector(_)
        | Value::Angles(_)
        | Value::Matrix(_)
        | Value::Rotation(_)
        | Value::Pose(_)
        | Value::Quat(_)
        | Value::DualQuat(_)
        | Value::Trajectory(_)
        | Value::Path(_)
        | Value::MapPath(_)
        | Value::Sym(_)
        | Value::Tf(_)
        | Value::Expect(_) => true,
        Value::List(items) => items.iter().all(comparable),
        _ => false,
    }
}

/// The kinds of value a task may expect, for the error when it expects something else.
pub const COMPARABLE: &str = "a number, angle, bool, string, vector, matrix, rotation, pose, quaternion, dual \
                              quaternion, trajectory, path, symbolic expression or matrix, transfer function, a list of those, \
                              `reaches(robot, target)` or `any_of(…)`";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_are_stable_and_spread() {
        // fixed forever: a change here changes every student's sheet
        assert_eq!(pick("Sheet 4", "s1001", "L1", 6), pick("Sheet 4", "s1001", "L1", 6));
        assert_eq!(fnv1a64(b"a".iter().copied()), 0xaf63_dc4c_8601_ec8c);
        let mut seen = [0usize; 6];
        for i in 0..600 {
            seen[pick("Sheet 4", &format!("s{i}"), "L1", 6)] += 1;
        }
        // every choice is drawn, none more than twice as often as the mean
        assert!(seen.iter().all(|&c| c > 50 && c < 200), "{seen:?}");
        // the parameter name and the title enter the seed
        let differs = (0..100).filter(|i| {
            let s = format!("s{i}");
            pick("Sheet 4", &s, "L1", 1000) != pick("Sheet 4", &s, "L2", 1000)
                && pick("Sheet 4", &s, "L1", 1000) != pick("Sheet 5", &s, "L1", 1000)
        });
        assert!(differs.count() > 95);
    }

    #[test]
    fn ranges_step_exactly() {
        assert_eq!(range_choices(0.5, 1.0, 0.1).unwrap(), vec![0.5, 0.6, 0.7, 0.8, 0.9, 1.0]);
        assert_eq!(range_choices(1.0, 1.0, 0.1).unwrap(), vec![1.0]);
        assert!(range_choices(1.0, 0.0, 0.1).is_err());
        assert!(range_choices(0.0, 1.0, 0.0).is_err());
        assert!(range_choices(0.0, 1e9, 1e-3).is_err());
    }

    #[test]
    fn tolerances() {
        let t = Tol::default();
        assert!(t.close(0.2588, 0.258819));
        assert!(!t.close(0.26, 0.2588));
        assert!(t.close(12345.6, 12346.0)); // 1e-3 + 1.23
        let mm = Tol::given(1e-3, Some(Dim::Length));
        assert_eq!((mm.abs, mm.rel, mm.angle), (1e-3, 0.0, 1e-3));
        let deg = Tol::given(0.1f64.to_radians(), Some(Dim::Angle));
        assert_eq!(deg.angle, 0.1f64.to_radians());
    }
}
