//! Comparing a student's answer with a task's expected value, by the expected value's type: numbers and
//! entries within `abs + rel·|expected|`, angles modulo 2π, rotations by the angle of R_expᵀ·R_got, poses by
//! that angle and the distance of the positions, quaternions up to sign, `reaches` by forward kinematics,
//! paths by collision checks. A failed comparison says where and by how much (`detail`, hidden for hidden
//! tasks) and names the classic mistakes (`note`, always shown): a matrix transposed or of the wrong shape, a
//! pose given as a rotation, the inverse transform, degrees where radians were meant, a quaternion with its
//! scalar last.

use std::f64::consts::{PI, TAU};

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, UnitQuaternion};

use crate::exercise::Tol;
use crate::value::{format_number, Expectation, MapPathValue, PathValue, RobotValue, SymValue, TrajValue, Value};
use robo_engine::model::chain::Iso;
use robo_engine::model::JointKind;

/// The outcome of one comparison.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Verdict {
    /// Whether the answer is right.
    pub pass: bool,
    /// Which entries differ and by how much, or a remark on a right answer (shown for visible tasks only).
    pub detail: String,
    /// A classic mistake or a shape or type that does not fit (shown for every task: it names no value).
    pub note: Option<String>,
}

impl Verdict {
    fn pass() -> Verdict {
        Verdict { pass: true, ..Verdict::default() }
    }

    fn pass_with(detail: impl Into<String>) -> Verdict {
        Verdict { pass: true, detail: detail.into(), note: None }
    }

    fn fail(detail: impl Into<String>) -> Verdict {
        Verdict { pass: false, detail: detail.into(), note: None }
    }

    fn note(note: impl Into<String>) -> Verdict {
        Verdict { pass: false, detail: String::new(), note: Some(note.into()) }
    }

    fn with_note(mut self, note: impl Into<String>) -> Verdict {
        self.note = Some(note.into());
        self
    }
}

fn num(x: f64) -> String {
    format_number(x)
}

fn deg(x: f64) -> String {
    format!("{}°", format_number(x.to_degrees()))
}

/// x − y wrapped to (−π, π].
fn angle_diff(x: f64, y: f64) -> f64 {
    let d = (x - y).rem_euclid(TAU);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

/// What a value is, for notes: "a 3×3 matrix", "a vector of 2".
fn what(v: &Value) -> String {
    match v {
        Value::Vector(x) | Value::Angles(x) => format!("a vector of {}", x.len()),
        Value::Matrix(m) => format!("a {}×{} matrix", m.nrows(), m.ncols()),
        Value::List(items) => format!("a list of {}", items.len()),
        other => other.ty().phrase(),
    }
}

/// Compares `got` with `expected` under `tol`.
pub fn compare(expected: &Value, got: &Value, tol: &Tol) -> Verdict {
    match expected {
        Value::Expect(e) => match &**e {
            Expectation::Reaches { robot, target } => reaches(robot, target, got, tol),
            Expectation::AnyOf(items) => any_of(items, got, tol),
        },
        Value::Num(e) => number(*e, got, tol, false),
        Value::Angle(e) => number(*e, got, tol, true),
        Value::Bool(e) => match got {
            Value::Bool(g) if g == e => Verdict::pass(),
            Value::Bool(g) => Verdict::fail(format!("got {g}, expected {e}")),
            other => mismatch("true or false", other),
        },
        Value::Str(e) => match got {
            Value::Str(g) if g == e => Verdict::pass(),
            Value::Str(g) if g.trim().eq_ignore_ascii_case(e.trim()) => {
                Verdict::fail(format!("got \"{g}\", expected \"{e}\"")).with_note("the text differs in case or spaces")
            }
            Value::Str(g) => Verdict::fail(format!("got \"{g}\", expected \"{e}\"")),
            other => mismatch("a string", other),
        },
        Value::Vector(e) => vector(e, false, got, tol),
        Value::Angles(e) => vector(e, true, got, tol),
        Value::Matrix(e) => matrix(e, got, tol),
        Value::Rotation(e) => rotation(e, got, tol),
        Value::Pose(e) => pose(e, got, tol),
        Value::Quat(e) => {
            let e = [e.w, e.i, e.j, e.k];
            let g = match got {
                Value::Quat(q) => [q.w, q.i, q.j, q.k],
                Value::Vector(v) | Value::Angles(v) if v.len() == 4 => [v[0], v[1], v[2], v[3]],
                other => return mismatch("a quaternion (w, x, y, z)", other),
            };
            up_to_sign(&e, &g, tol, true)
        }
        Value::DualQuat(e) => {
            let e: Vec<f64> = e.real.coords.iter().chain(e.dual.coords.iter()).copied().collect();
            match got {
                Value::DualQuat(g) => {
                    let g: Vec<f64> = g.real.coords.iter().chain(g.dual.coords.iter()).copied().collect();
                    up_to_sign(&e, &g, tol, false)
                }
                other => mismatch("a dual quaternion", other),
            }
        }
        Value::List(items) => list(items, got, tol),
        Value::Trajectory(e) => trajectory(e, got, tol),
        Value::Path(e) => path(e, got, tol),
        Value::MapPath(e) => map_path(e, got, tol),
        Value::Sym(e) => symbolic(e, got, tol),
        Value::Tf(e) => transfer_function(e, got, tol),
        other => Verdict::note(format!("{} cannot be compared", other.ty().phrase())),
    }
}

fn mismatch(expected: &str, got: &Value) -> Verdict {
    Verdict::note(format!("expected {expected}, got {}", what(got)))
}

fn number(e: f64, got: &Value, tol: &Tol, angle: bool) -> Verdict {
    let g = match got {
        Value::Num(x) | Value::Angle(x) => *x,
        Value::Vector(v) | Value::Angles(v) if v.len() == 1 => v[0],
        other => return mismatch(if angle { "an angle" } else { "a number" }, other),
    };
    if angle {
        let d = angle_diff(g, e);
        if d.abs() <= tol.angle {
            return if (g - e).abs() > PI {
                Verdict::pass_with("the same angle, a full turn apart")
            } else {
                Verdict::pass()
            };
        }
        let v = Verdict::fail(format!("got {}, expected {} (off by {})", deg(g), deg(e), deg(d.abs())));
        // a number in degrees: `30` where `30deg` (0.5236 rad) was meant
        if in_degrees(g, e) {
            return v.with_note(
                "this looks like degrees where radians were meant: write the angle with `deg` (`30deg`) or in rad",
            );
        }
        return v;
    }
    if tol.close(g, e) {
        return Verdict::pass();
    }
    Verdict::fail(format!("got {}, expected {} (off by {})", num(g), num(e), num((g - e).abs())))
}

/// Whether `g` is the angle `e` (rad) written in degrees, to the precision answers are written with.
fn in_degrees(g: f64, e: f64) -> bool {
    let d = (g - e.to_degrees()).rem_euclid(360.0);
    e.abs() > 1e-6 && d.min(360.0 - d) <= 0.05
}

fn as_vector(got: &Value) -> Option<DVector<f64>> {
    match got {
        Value::Vector(v) | Value::Angles(v) => Some((**v).clone()),
        Value::Num(x) | Value::Angle(x) => Some(DVector::from_element(1, *x)),
        Value::Matrix(m) if m.nrows() == 1 || m.ncols() == 1 => {
            Some(DVector::from_iterator(m.len(), m.iter().copied()))
        }
        _ => None,
    }
}

/// The entries that differ, as "entry 2 is 0.5, expected 0.7 (off by 0.2)"; at most three, then how many more.
fn differing(list: &[(String, f64, f64, f64)], angle: bool) -> String {
    let show = |x: f64| if angle { deg(x) } else { num(x) };
    let mut parts: Vec<String> = list
        .iter()
        .take(3)
        .map(|(at, g, e, d)| format!("{at} is {}, expected {} (off by {})", show(*g), show(*e), show(*d)))
        .collect();
    if list.len() > 3 {
        parts.push(format!("and {} more", list.len() - 3));
    }
    parts.join("; ")
}

fn vector(e: &DVector<f64>, angles: bool, got: &Value, tol: &Tol) -> Verdict {
    let Some(g) = as_vector(got) else {
        return mismatch(&format!("a vector of {}", e.len()), got);
    };
    if g.len() != e.len() {
        return Verdict::note(format!("expected {} entries, got {}", e.len(), g.len()));
    }
    let off: Vec<(String, f64, f64, f64)> = (0..e.len())
        .filter_map(|i| {
            let d = if angles { angle_diff(g[i], e[i]) } else { g[i] - e[i] };
            let ok = if angles { d.abs() <= tol.angle } else { tol.close(g[i], e[i]) };
            (!ok).then(|| (format!("entry {}", i + 1), g[i], e[i], d.abs()))
        })
        .collect();
    if off.is_empty() {
        return Verdict::pass();
    }
    let v = Verdict::fail(differing(&off, angles));
    if angles && (0..e.len()).all(|i| in_degrees(g[i], e[i]) || angle_diff(g[i], e[i]).abs() <= tol.angle) {
        return v.with_note("these look like degrees where radians were meant: write the angles with `deg` (`[30deg, 45deg]`) or in rad");
    }
    v
}

fn entries(e: &DMatrix<f64>, g: &DMatrix<f64>, tol: &Tol) -> Vec<(String, f64, f64, f64)> {
    let mut off = Vec::new();
    for i in 0..e.nrows() {
        for j in 0..e.ncols() {
            if !tol.close(g[(i, j)], e[(i, j)]) {
                off.push((
                    format!("entry ({}, {})", i + 1, j + 1),
                    g[(i, j)],
                    e[(i, j)],
                    (g[(i, j)] - e[(i, j)]).abs(),
                ));
            }
        }
    }
    off
}

fn matrix(e: &DMatrix<f64>, got: &Value, tol: &Tol) -> Verdict {
    let g = match got {
        Value::Vector(v) | Value::Angles(v) if e.ncols() == 1 || e.nrows() == 1 => DMatrix::from_iterator(
            e.nrows(),
            e.ncols(),
            v.iter().copied().chain(std::iter::repeat(f64::NAN)).take(e.len()),
        ),
        other => match other.as_dmatrix() {
            Some(m) => m,
            None => return mismatch(&format!("a {}×{} matrix", e.nrows(), e.ncols()), other),
        },
    };
    let (r, c) = e.shape();
    if let Value::Vector(v) | Value::Angles(v) = got {
        if v.len() != e.len() {
            return Verdict::note(format!("expected a {r}×{c} matrix, got a vector of {}", v.len()));
        }
    }
    if g.shape() == (r, c) {
        let off = entries(e, &g, tol);
        if off.is_empty() {
            return Verdict::pass();
        }
        let v = Verdict::fail(differing(&off, false));
        if r == c && entries(e, &g.transpose(), tol).is_empty() {
            return v.with_note("the matrix is transposed (rows and columns swapped)");
        }
        return v;
    }
    if g.shape() == (c, r) {
        return if entries(e, &g.transpose(), tol).is_empty() {
            Verdict::note(format!("the matrix is transposed: expected {r}×{c}, got {c}×{r} with the right entries"))
        } else {
            Verdict::note(format!("expected a {r}×{c} matrix, got {c}×{r}"))
        };
    }
    Verdict::note(format!("expected a {r}×{c} matrix, got {}×{}", g.nrows(), g.ncols()))
}

/// The rotation of a 3×3 matrix that is one to the precision answers are written with, else why not.
fn rotation_of(m: &Matrix3<f64>) -> Result<Rotation3<f64>, String> {
    let err = (m.transpose() * m - Matrix3::identity()).abs().max();
    if !err.is_finite() || err > 2e-3 {
        return Err(format!("this 3×3 matrix is not a rotation (RᵀR differs from I by {})", num(err)));
    }
    if m.determinant() < 0.0 {
        return Err("this 3×3 matrix is a reflection, not a rotation (det R = −1)".into());
    }
    Ok(Rotation3::from_matrix_eps(m, 1e-12, 100, Rotation3::identity()))
}

fn rotation(e: &Rotation3<f64>, got: &Value, tol: &Tol) -> Verdict {
    let g = match got {
        Value::Rotation(r) => **r,
        Value::Quat(q) if (q.norm() - 1.0).abs() < 1e-3 => UnitQuaternion::from_quaternion(**q).to_rotation_matrix(),
        Value::Matrix(m) if m.shape() == (3, 3) => {
            let m3: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
            match rotation_of(&m3) {
                Ok(r) => r,
                Err(why) => {
                    let e_m: DMatrix<f64> = DMatrix::from_column_slice(3, 3, e.matrix().as_slice());
                    if entries(&e_m, &m.transpose(), tol).is_empty() {
                        return Verdict::note("the matrix is transposed (rows and columns swapped)");
                    }
                    return Verdict::note(why);
                }
            }
        }
        Value::Pose(p) => {
            let right = (e.transpose() * p.rotation).angle() <= tol.angle;
            return Verdict::note(format!(
                "a pose where a rotation was expected{}",
                if right { " (its rotation part is right)" } else { "" }
            ));
        }
        Value::Matrix(m) if m.shape() == (4, 4) => {
            return Verdict::note("a 4×4 transform where a rotation (3×3) was expected");
        }
        other => return mismatch("a rotation", other),
    };
    let angle = (e.transpose() * g).angle();
    if angle <= tol.angle {
        return Verdict::pass();
    }
    let v = Verdict::fail(format!("the orientation is off by {}", deg(angle)));
    if (e * g).angle() <= tol.angle {
        return v.with_note("this is the inverse rotation (the transpose of the expected one)");
    }
    v
}

fn pose_of(m: &DMatrix<f64>) -> Result<Iso, String> {
    let bottom = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
    let want = [0.0, 0.0, 0.0, 1.0];
    if bottom.iter().zip(want).any(|(a, b)| (a - b).abs() > 1e-6) {
        return Err("the last row of a homogeneous transform is [0, 0, 0, 1]".into());
    }
    let r = rotation_of(&m.fixed_view::<3, 3>(0, 0).into_owned())?;
    let p = nalgebra::Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
    Ok(Iso::from_parts(p, r))
}

fn pose(e: &Iso, got: &Value, tol: &Tol) -> Verdict {
    let g = match got {
        Value::Pose(p) => **p,
        Value::Matrix(m) if m.shape() == (4, 4) => match pose_of(m) {
            Ok(p) => p,
            Err(why) => {
                let e_m = DMatrix::from_column_slice(4, 4, e.to_homogeneous().as_slice());
                if entries(&e_m, &m.transpose(), tol).is_empty() {
                    return Verdict::note("the matrix is transposed (rows and columns swapped)");
                }
                return Verdict::note(why);
            }
        },
        Value::Rotation(_) | Value::Matrix(_) if got.as_dmatrix().is_some_and(|m| m.shape() == (3, 3)) => {
            let m = got.as_dmatrix().expect("checked");
            let right = rotation_of(&m.fixed_view::<3, 3>(0, 0).into_owned())
                .is_ok_and(|r| (e.rotation.transpose() * r).angle() <= tol.angle);
            return Verdict::note(format!(
                "a rotation where a pose was expected: the translation is missing{}",
                if right { " (the rotation is right)" } else { "" }
            ));
        }
        other => return mismatch("a pose (a 4×4 homogeneous transform)", other),
    };
    let angle = (e.rotation.transpose() * g.rotation).angle();
    let distance = (g.translation.vector - e.translation.vector).norm();
    if angle <= tol.angle && distance <= tol.abs {
        return Verdict::pass();
    }
    let mut parts = Vec::new();
    if distance > tol.abs {
        parts.push(format!("the position is off by {} m", num(distance)));
    }
    if angle > tol.angle {
        parts.push(format!("the orientation is off by {}", deg(angle)));
    }
    let v = Verdict::fail(parts.join("; "));
    let inverse = g.inverse();
    if (e.rotation.transpose() * inverse.rotation).angle() <= tol.angle
        && (inverse.translation.vector - e.translation.vector).norm() <= tol.abs
    {
        return v.with_note("this is the inverse transform (the frames swapped)");
    }
    v
}

fn up_to_sign(e: &[f64], g: &[f64], tol: &Tol, quaternion: bool) -> Verdict {
    let within = |s: f64, g: &[f64]| e.iter().zip(g).all(|(e, g)| tol.close(s * g, *e));
    if within(1.0, g) {
        return Verdict::pass();
    }
    if within(-1.0, g) {
        return Verdict::pass_with("the negated value: q and −q are the same rotation");
    }
    let off: Vec<(String, f64, f64, f64)> = e
        .iter()
        .zip(g)
        .enumerate()
        .filter(|(_, (e, g))| !tol.close(**g, **e))
        .map(|(i, (e, g))| (format!("entry {}", i + 1), *g, *e, (g - e).abs()))
        .collect();
    let v = Verdict::fail(differing(&off, false));
    if quaternion {
        let rolled = [g[3], g[0], g[1], g[2]];
        if within(1.0, &rolled) || within(-1.0, &rolled) {
            return v.with_note("the scalar part is last: robo's quaternions are (w, x, y, z)");
        }
    }
    v
}

fn list(items: &[Value], got: &Value, tol: &Tol) -> Verdict {
    let Value::List(g) = got else {
        return mismatch(&format!("a list of {}", items.len()), got);
    };
    if g.len() != items.len() {
        return Verdict::note(format!("expected a list of {}, got {}", items.len(), g.len()));
    }
    let mut details = Vec::new();
    let mut note = None;
    for (i, (e, g)) in items.iter().zip(g.iter()).enumerate() {
        let v = compare(e, g, tol);
        if !v.pass {
            details.push(format!("item {}: {}", i + 1, if v.detail.is_empty() { "wrong" } else { &v.detail }));
            note = note.or(v.note.map(|n| format!("item {}: {n}", i + 1)));
        }
    }
    if details.is_empty() {
        return Verdict::pass();
    }
    Verdict { pass: false, detail: details.join("; "), note }
}

fn any_of(items: &[Value], got: &Value, tol: &Tol) -> Verdict {
    let verdicts: Vec<Verdict> = items.iter().map(|e| compare(e, got, tol)).collect();
    if let Some(v) = verdicts.iter().find(|v| v.pass) {
        return v.clone();
    }
    let note = verdicts.iter().find_map(|v| v.note.clone());
    Verdict { pass: false, detail: format!("matches none of the {} accepted answers", items.len()), note }
}

fn reaches(robot: &RobotValue, target: &Value, got: &Value, tol: &Tol) -> Verdict {
    let n = robot.robot.n();
    let q = match as_vector(got) {
        Some(q) if q.len() == n => q,
        _ => {
            return Verdict::note(format!(
                "expected a joint vector of {n} values (one per joint of `{}`), got {}",
                robot.robot.name,
                what(got)
            ))
        }
    };
    let miss = |q: &[f64]| -> Option<(f64, f64)> {
        let tool = robo_engine::kinematics::fk::fk(&robot.robot, q).ok()?;
        let p = tool.translation.vector;
        Some(match target {
            Value::Vector(t) if t.len() == 2 => (((p.x - t[0]).powi(2) + (p.y - t[1]).powi(2)).sqrt(), 0.0),
            Value::Vector(t) => (((p.x - t[0]).powi(2) + (p.y - t[1]).powi(2) + (p.z - t[2]).powi(2)).sqrt(), 0.0),
            Value::Pose(t) => ((p - t.translation.vector).norm(), (t.rotation.transpose() * tool.rotation).angle()),
            _ => return None,
        })
    };
    let Some((distance, angle)) = miss(q.as_slice()) else {
        return Verdict::note("the answer is not a usable joint vector (not finite)");
    };
    if distance <= tol.abs && angle <= tol.angle {
        // inside the limits, allowing full turns of revolute joints
        for (i, j) in robot.robot.joints.iter().enumerate() {
            let Some((lo, hi)) = j.limits else { continue };
            let inside = |x: f64| x >= lo - tol.angle && x <= hi + tol.angle;
            let ok = match j.kind {
                JointKind::Revolute => (-2..=2).any(|k| inside(q[i] + k as f64 * TAU)),
                JointKind::Prismatic => q[i] >= lo - tol.abs && q[i] <= hi + tol.abs,
            };
            if !ok {
                let show = |x: f64| if j.kind == JointKind::Revolute { deg(x) } else { format!("{} m", num(x)) };
                return Verdict::fail(format!(
                    "the tool reaches the target, but joint {} = {} is outside its limits {}..{}",
                    i + 1,
                    show(q[i]),
                    show(lo),
                    show(hi)
                ));
            }
        }
        return Verdict::pass();
    }
    let mut parts = Vec::new();
    if distance > tol.abs {
        parts.push(format!("fk({}, q) puts the tool {} m from the target", robot.robot.name, num(distance)));
    }
    if angle > tol.angle {
        parts.push(format!("the tool is turned {} from the target orientation", deg(angle)));
    }
    let v = Verdict::fail(parts.join("; "));
    let revolute = robot.robot.joints.iter().all(|j| j.kind == JointKind::Revolute);
    if revolute {
        let radians: Vec<f64> = q.iter().map(|x| x.to_radians()).collect();
        if miss(&radians).is_some_and(|(d, a)| d <= 10.0 * tol.abs && a <= 10.0 * tol.angle) {
            return v.with_note("these look like degrees where radians were meant: write the angles with `deg` (`[30deg, 45deg]`) or in rad");
        }
    }
    v
}

fn trajectory(e: &TrajValue, got: &Value, tol: &Tol) -> Verdict {
    let Value::Trajectory(g) = got else {
        return mismatch("a trajectory", got);
    };
    let (de, dg) = (e.traj.duration(), g.traj.duration());
    if !tol.close(dg, de) {
        return Verdict::fail(format!("it lasts {} s, expected {} s", num(dg), num(de)));
    }
    if e.traj.dof() != g.traj.dof() {
        return Verdict::note(format!("expected a move of {} joints, got {}", e.traj.dof(), g.traj.dof()));
    }
    const SAMPLES: usize = 50;
    for k in 0..=SAMPLES {
        let t = de * k as f64 / SAMPLES as f64;
        let span = crate::diag::Span::default();
        let (Ok(ve), Ok(vg)) = (e.at(t, None, span), g.at(t.min(dg), None, span)) else {
            return Verdict::note("the trajectory cannot be evaluated");
        };
        let v = compare(&ve, &vg, tol);
        if !v.pass {
            return Verdict { pass: false, detail: format!("at t = {} s: {}", num(t), v.detail), note: v.note };
        }
    }
    Verdict::pass()
}

fn path(e: &PathValue, got: &Value, tol: &Tol) -> Verdict {
    let n = e.robot.robot.n();
    let waypoints: Vec<Vec<f64>> = match got {
        Value::Path(p) => p.path.waypoints.clone(),
        Value::List(items) => {
            let mut w = Vec::with_capacity(items.len());
            for item in items.iter() {
                match as_vector(item) {
                    Some(q) => w.push(q.as_slice().to_vec()),
                    None => {
                        return Verdict::note(format!("a path is a list of joint vectors; one item is {}", what(item)))
                    }
                }
            }
            w
        }
        Value::Matrix(m) => (0..m.nrows()).map(|i| m.row(i).iter().copied().collect()).collect(),
        other => return mismatch("a path (what `plan` returns, or a list of joint vectors)", other),
    };
    if waypoints.len() < 2 {
        return Verdict::note("a path has at least two waypoints, the start and the goal");
    }
    if let Some(bad) = waypoints.iter().position(|w| w.len() != n) {
        return Verdict::note(format!(
            "waypoint {} has {} values; `{}` has {n} joints",
            bad + 1,
            waypoints[bad].len(),
            e.robot.robot.name
        ));
    }
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol.angle.max(tol.abs));
    let (start, goal) = (&e.path.waypoints[0], e.path.waypoints.last().expect("a path has waypoints"));
    if !close(&waypoints[0], start) {
        return Verdict::fail("the path does not start at the start configuration");
    }
    if !close(waypoints.last().expect("checked"), goal) {
        return Verdict::fail("the path does not end at the goal configuration");
    }
    let problem = crate::value::problem(&e.robot, &e.world);
    match robo_engine::planning::first_collision(&problem, &waypoints, e.step, Default::default()) {
        Ok(None) => Verdict::pass(),
        Ok(Some(i)) => Verdict::fail(format!("the robot collides between waypoints {} and {}", i + 1, i + 2)),
        Err(_) => Verdict::note("the path cannot be checked against the world"),
    }
}

/// A path on a map: it starts at the expected start, ends at the expected end, and every segment is free
/// for the expected robot radius. Any free path passes (the shortest is not asked for).
fn map_path(e: &MapPathValue, got: &Value, tol: &Tol) -> Verdict {
    use robo_engine::map::P2;
    let points: Vec<P2> = match got {
        Value::MapPath(p) => p.path.waypoints.clone(),
        Value::List(items) => {
            let mut w = Vec::with_capacity(items.len());
            for item in items.iter() {
                match as_vector(item) {
                    Some(q) if q.len() == 2 => w.push(P2::new(q[0], q[1])),
                    _ => {
                        return Verdict::note(format!(
                            "a path on a map is a list of points [x, y]; one item is {}",
                            what(item)
                        ))
                    }
                }
            }
            w
        }
        Value::Matrix(m) if m.ncols() == 2 => (0..m.nrows()).map(|i| P2::new(m[(i, 0)], m[(i, 1)])).collect(),
        other => return mismatch("a path on a map (or a list of points [x, y])", other),
    };
    if points.len() < 2 {
        return Verdict::note("a path has at least two waypoints, the start and the goal");
    }
    let (start, end) = (e.path.waypoints[0], *e.path.waypoints.last().expect("a path has waypoints"));
    let close = |a: P2, b: P2| (a - b).norm() <= tol.abs.max(1e-9);
    if !close(points[0], start) {
        return Verdict::fail(format!("the path does not start at ({}, {})", num(start.x), num(start.y)));
    }
    if !close(*points.last().expect("checked"), end) {
        return Verdict::fail(format!("the path does not end at ({}, {})", num(end.x), num(end.y)));
    }
    match points.windows(2).position(|w| !e.map.map.segment_free(w[0], w[1], e.inflate)) {
        None => Verdict::pass(),
        Some(i) => Verdict::fail(format!("the path runs into an obstacle between waypoints {} and {}", i + 1, i + 2)),
    }
}

/// A symbolic answer is right when it equals the expected one at random points: the same function, however
/// it is written (c₁₂ or c₁c₂ − s₁s₂, expanded or not).
fn symbolic(e: &SymValue, got: &Value, tol: &Tol) -> Verdict {
    use robo_engine::symbolic::Expr;
    let Some(g) = SymValue::from_value(got) else { return mismatch("an expression", got) };
    let entries = |v: &SymValue| -> (usize, usize, Vec<Expr>) {
        match v {
            SymValue::Scalar(x) => (1, 1, vec![x.clone()]),
            SymValue::Matrix(m) => (m.rows, m.cols, m.data.clone()),
        }
    };
    let ((er, ec, ee), (gr, gc, ge)) = (entries(e), entries(&g));
    if (er, ec) != (gr, gc) {
        return Verdict::fail(format!("expected {er}×{ec} entries, got {gr}×{gc}"));
    }
    let mut names = e.symbols();
    names.extend(g.symbols());
    names.sort();
    names.dedup();
    // eight points, the same for every answer: a fixed sequence in [−2, 2]
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    for _ in 0..8 {
        let point: Vec<(std::rc::Rc<str>, f64)> = names
            .iter()
            .map(|n| {
                state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                (n.clone(), ((state >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0)
            })
            .collect();
        let value = |s: &str| point.iter().find(|(n, _)| &**n == s).map(|(_, x)| *x);
        for (k, (x, y)) in ee.iter().zip(&ge).enumerate() {
            let (Ok(a), Ok(b)) = (x.eval(&value), y.eval(&value)) else { continue };
            if (a - b).abs() > tol.abs + tol.rel * a.abs() {
                let at: Vec<String> = point.iter().map(|(n, v)| format!("{n} = {}", num(*v))).collect();
                let place =
                    if er * ec == 1 { String::new() } else { format!(" in entry [{}, {}]", k / ec + 1, k % ec + 1) };
                return Verdict::fail(format!(
                    "differs{place} at {}: expected {}, got {}",
                    at.join(", "),
                    num(a),
                    num(b)
                ));
            }
        }
    }
    Verdict::pass()
}

/// A transfer function is right when it takes the same values: compared at points of the complex plane, so
/// an uncancelled common factor or another way of writing it still passes.
fn transfer_function(e: &robo_engine::control::tf::Tf, got: &Value, tol: &Tol) -> Verdict {
    use robo_engine::control::tf::C64;
    let Some(g) = crate::value::tf_of(got) else { return mismatch("a transfer function", got) };
    for s in [C64::new(0.3, 0.7), C64::new(-0.45, 1.9), C64::new(1.1, -0.2), C64::new(0.05, 4.0)] {
        let (a, b) = (e.eval(s), g.eval(s));
        if (a - b).norm() > tol.abs + tol.rel * a.norm() {
            return Verdict::fail(format!(
                "differs at s = {}: expected {}, got {}",
                crate::value::complex_text(s),
                crate::value::complex_text(a),
                crate::value::complex_text(b)
            ));
        }
    }
    Verdict::pass()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::rc::Rc;

    fn v(x: &[f64]) -> Value {
        Value::vector(DVector::from_column_slice(x))
    }

    fn m(r: usize, c: usize, rows: &[f64]) -> Value {
        Value::matrix(DMatrix::from_row_slice(r, c, rows))
    }

    #[test]
    fn numbers_within_four_decimals() {
        let t = Tol::default();
        assert!(compare(&Value::Num(0.258819), &Value::Num(0.2588), &t).pass);
        let f = compare(&Value::Num(0.258819), &Value::Num(0.26), &t);
        assert!(!f.pass);
        assert_eq!(f.detail, "got 0.26, expected 0.258819 (off by 0.001181)");
        assert!(!compare(&Value::Num(1.0), &Value::Str("1".into()), &t).pass);
    }

    #[test]
    fn angles_wrap_and_catch_degrees() {
        let t = Tol::default();
        let e = Value::Angle(30f64.to_radians());
        assert!(compare(&e, &Value::Angle(390f64.to_radians()), &t).pass);
        assert!(compare(&e, &Value::Num(30f64.to_radians() - TAU), &t).pass);
        let f = compare(&e, &Value::Num(30.0), &t);
        assert!(!f.pass && f.note.as_deref().is_some_and(|n| n.contains("degrees")), "{f:?}");
        // an angle literal in degrees is right, not the mistake
        assert!(compare(&e, &Value::Angle(31f64.to_radians()), &t).note.is_none());
    }

    #[test]
    fn matrices_shapes_and_transposes() {
        let t = Tol::default();
        let e = m(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert!(compare(&e, &m(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0004]), &t).pass);
        let f = compare(&e, &m(3, 2, &[1.0, 4.0, 2.0, 5.0, 3.0, 6.0]), &t);
        assert!(!f.pass && f.note.unwrap().contains("transposed"));
        let f = compare(&e, &m(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.5, 6.0]), &t);
        assert_eq!(f.detail, "entry (2, 2) is 5.5, expected 5 (off by 0.5)");
        let f = compare(&e, &m(2, 2, &[1.0, 2.0, 3.0, 4.0]), &t);
        assert_eq!(f.note.unwrap(), "expected a 2×3 matrix, got 2×2");
        let sq = m(2, 2, &[1.0, 2.0, 3.0, 4.0]);
        let f = compare(&sq, &m(2, 2, &[1.0, 3.0, 2.0, 4.0]), &t);
        assert!(!f.pass && f.note.unwrap().contains("transposed"));
    }

    fn rz(a: f64) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), a)
    }

    #[test]
    fn rotations_and_poses_by_angle_and_distance() {
        let t = Tol::default();
        let e = Value::Rotation(Rc::new(rz(0.5)));
        assert!(compare(&e, &Value::Rotation(Rc::new(rz(0.5004))), &t).pass);
        let f = compare(&e, &Value::Rotation(Rc::new(rz(0.6))), &t);
        assert_eq!(f.detail, format!("the orientation is off by {}", deg(0.1)));
        let f = compare(&e, &Value::Rotation(Rc::new(rz(-0.5))), &t);
        assert!(f.note.unwrap().contains("inverse"));
        // a 3×3 matrix written with four decimals is a rotation
        let r = rz(0.5);
        let rounded: Vec<f64> = r.matrix().transpose().iter().map(|x| (x * 1e4).round() / 1e4).collect();
        assert!(compare(&e, &m(3, 3, &rounded), &t).pass);
        // not a rotation at all
        let f = compare(&e, &m(3, 3, &[1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]), &t);
        assert!(f.note.unwrap().contains("not a rotation"));

        let pose = Iso::from_parts(nalgebra::Translation3::new(1.0, 2.0, 0.0), rz(0.5));
        let e = Value::Pose(Rc::new(pose));
        let h = pose.to_homogeneous();
        let rows: Vec<f64> = h.transpose().iter().copied().collect();
        assert!(compare(&e, &m(4, 4, &rows), &t).pass);
        let moved = Iso::from_parts(nalgebra::Translation3::new(1.0, 2.01, 0.0), rz(0.5));
        assert_eq!(compare(&e, &Value::Pose(Rc::new(moved)), &t).detail, "the position is off by 0.01 m");
        // given as a rotation, transposed, inverted
        assert!(compare(&e, &Value::Rotation(Rc::new(rz(0.5))), &t).note.unwrap().contains("translation is missing"));
        let cols: Vec<f64> = h.iter().copied().collect();
        assert!(compare(&e, &m(4, 4, &cols), &t).note.unwrap().contains("transposed"));
        assert!(compare(&e, &Value::Pose(Rc::new(pose.inverse())), &t).note.unwrap().contains("inverse"));
        // `tol 1mm` loosens nothing else
        let mm = Tol::given(0.02, Some(crate::syntax::units::Dim::Length));
        assert!(compare(&e, &Value::Pose(Rc::new(moved)), &mm).pass);
    }

    #[test]
    fn quaternions_up_to_sign() {
        let t = Tol::default();
        let q = UnitQuaternion::from_rotation_matrix(&rz(0.7)).into_inner();
        let e = Value::Quat(Rc::new(q));
        let f = compare(&e, &Value::Quat(Rc::new(-q)), &t);
        assert!(f.pass && f.detail.contains("same rotation"));
        let f = compare(&e, &v(&[q.i, q.j, q.k, q.w]), &t);
        assert!(!f.pass && f.note.unwrap().contains("(w, x, y, z)"));
        assert!(!compare(&e, &v(&[q.w, q.i, q.j, q.k + 0.01]), &t).pass);
    }

    #[test]
    fn vectors_and_any_of() {
        let t = Tol::default();
        let e = Value::Angles(Rc::new(DVector::from_column_slice(&[0.5, -1.0])));
        assert!(compare(&e, &v(&[0.5 + TAU, -1.0]), &t).pass);
        let f = compare(&e, &v(&[0.5f64.to_degrees(), -1f64.to_degrees()]), &t);
        assert!(f.note.unwrap().contains("degrees"));
        assert_eq!(compare(&e, &v(&[0.5]), &t).note.unwrap(), "expected 2 entries, got 1");
        let any = Value::Expect(Rc::new(Expectation::AnyOf(vec![Value::Num(1.0), Value::Num(2.0)])));
        assert!(compare(&any, &Value::Num(2.0), &t).pass);
        assert!(!compare(&any, &Value::Num(3.0), &t).pass);
        assert!(compare(&Value::Bool(true), &Value::Bool(true), &t).pass);
        assert!(!compare(&Value::Bool(true), &Value::Bool(false), &t).pass);
        assert!(!compare(&Value::Str("RRP".into()), &Value::Str("RRR".into()), &t).pass);
    }
}
