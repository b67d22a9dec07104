//! Closed-form inverse kinematics by Paden–Kahan subproblems on the chain's screw axes (Murray, Li,
//! Sastry, "A Mathematical Introduction to Robotic Manipulation", §3.3; lecture 3, "Geometrische Methoden"):
//!
//! - planar arms of two revolute joints (position) and of three (pose in the plane);
//! - six-joint arms whose last three axes meet in a point (a spherical wrist) and whose first two axes
//!   intersect, with a revolute or prismatic third joint (Puma 560: 8 branches, Stanford arm: 4).
//!
//! With the joint axes ξᵢ at the reference configuration q_ref = −offsets, FK(q_ref + θ) =
//! e^{ξ₁θ₁} ⋯ e^{ξₙθₙ} · FK(q_ref), which is what the subproblems solve.

use nalgebra::{Rotation3, Unit, Vector3};

use super::fk::fk_unchecked;
use crate::model::chain::Iso;
use crate::model::{JointKind, Robot};
use crate::spatial::euler::wrap;

/// A joint's screw axis in the world frame at the reference configuration.
#[derive(Clone, Copy, Debug)]
struct Screw {
    kind: JointKind,
    omega: Vector3<f64>,
    point: Vector3<f64>,
}

impl Screw {
    fn transform(&self, theta: f64) -> Iso {
        match self.kind {
            JointKind::Revolute => {
                let r = Rotation3::from_axis_angle(&Unit::new_unchecked(self.omega), theta);
                let t = self.point - r * self.point;
                Iso::from_parts(t.into(), r)
            }
            JointKind::Prismatic => Iso::from_parts((self.omega * theta).into(), Rotation3::identity()),
        }
    }
}

/// What the closed form found.
#[derive(Clone, Debug, PartialEq)]
pub enum Analytic {
    /// The solutions (possibly none: the target is out of reach).
    Solutions(Vec<Vec<f64>>),
    /// None: the target (its wrist point) is nearer the first axis than the arm can fold, inside the inner
    /// edge of the annulus |l₁ − l₂| ≤ r ≤ l₁ + l₂ of a planar pair.
    TooClose {
        /// the target's distance from the first axis (m)
        distance: f64,
        /// the inner radius |l₁ − l₂| (m)
        inner: f64,
    },
    /// Infinitely many: `free` joint (0-based) may take any value; a representative set is given.
    Infinite {
        /// the free joint
        free: usize,
        /// solutions with the free joint at its reference value
        solutions: Vec<Vec<f64>>,
    },
}

/// The kind of target the closed form needs.
#[derive(Clone, Copy, Debug)]
pub enum Goal {
    /// A tool position (planar 2R).
    Position(Vector3<f64>),
    /// A full pose.
    Pose(Iso),
}

/// Which closed form applies to a robot, if any.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Structure {
    /// Planar, two revolute joints.
    Planar2,
    /// Planar, three revolute joints.
    Planar3,
    /// Six joints, spherical wrist, intersecting first two axes.
    SphericalWrist,
}

fn screws(robot: &Robot) -> (Vec<Screw>, Vec<f64>, Iso) {
    let q_ref: Vec<f64> = robot.joints.iter().map(|j| -j.offset).collect();
    let mut t = *robot.first();
    let mut out = Vec::with_capacity(robot.n());
    for step in robot.steps() {
        out.push(Screw { kind: step.kind, omega: t.rotation * step.axis.into_inner(), point: t.translation.vector });
        // at q_ref the motion is the identity
        step.after.apply(&mut t);
    }
    let home = t;
    (out, q_ref, home)
}

/// The closest points of two lines, and their distance.
fn line_distance(a: &Screw, b: &Screw) -> (f64, Vector3<f64>) {
    let w = a.point - b.point;
    let c = a.omega.cross(&b.omega);
    if c.norm() < 1e-12 {
        // parallel
        let d = (w - b.omega * w.dot(&b.omega)).norm();
        return (d, a.point);
    }
    let d = w.dot(&c).abs() / c.norm();
    // the point on a closest to b
    let n2 = b.omega.cross(&c);
    let s = (b.point - a.point).dot(&n2) / a.omega.dot(&n2);
    (d, a.point + a.omega * s)
}

/// Which closed form fits the robot.
pub fn structure(robot: &Robot) -> Option<Structure> {
    let (s, _, _) = screws(robot);
    let revolute = |i: usize| s[i].kind == JointKind::Revolute;
    let planar_rows = super::manipulability::task_rows(robot);
    let planar = planar_rows.len() < 6;
    match robot.n() {
        2 if planar && revolute(0) && revolute(1) => Some(Structure::Planar2),
        3 if planar && (0..3).all(revolute) => Some(Structure::Planar3),
        6 if (0..6).filter(|i| *i != 2).all(revolute) => {
            let (d45, c) = line_distance(&s[3], &s[4]);
            let on6 = (c - s[5].point).cross(&s[5].omega).norm();
            let (d12, _) = line_distance(&s[0], &s[1]);
            let not_parallel =
                s[0].omega.cross(&s[1].omega).norm() > 1e-9 && s[3].omega.cross(&s[4].omega).norm() > 1e-9;
            (d45 < 1e-9 && on6 < 1e-9 && d12 < 1e-9 && not_parallel).then_some(Structure::SphericalWrist)
        }
        _ => None,
    }
}

// ---- Paden–Kahan subproblems ----

/// SP1: θ with e^{ωθ}(p − r) = (q − r), for points at equal distance from the axis.
fn sp1(s: &Screw, p: &Vector3<f64>, q: &Vector3<f64>) -> f64 {
    let (u, v) = (p - s.point, q - s.point);
    let up = u - s.omega * s.omega.dot(&u);
    let vp = v - s.omega * s.omega.dot(&v);
    s.omega.dot(&up.cross(&vp)).atan2(up.dot(&vp))
}

/// SP2: (θ₁, θ₂) with e^{ξ₁θ₁} e^{ξ₂θ₂} p = q for axes meeting at r; empty if none.
fn sp2(s1: &Screw, s2: &Screw, r: &Vector3<f64>, p: &Vector3<f64>, q: &Vector3<f64>) -> Vec<(f64, f64)> {
    let (w1, w2) = (s1.omega, s2.omega);
    let (u, v) = (p - r, q - r);
    let c12 = w1.dot(&w2);
    let denom = c12 * c12 - 1.0;
    if denom.abs() < 1e-12 {
        return Vec::new();
    }
    let alpha = (c12 * w2.dot(&u) - w1.dot(&v)) / denom;
    let beta = (c12 * w1.dot(&v) - w2.dot(&u)) / denom;
    let cross = w1.cross(&w2);
    let g2 = (u.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12) / cross.norm_squared();
    let scale = u.norm_squared().max(1e-300);
    if g2 < -1e-9 * scale {
        return Vec::new();
    }
    let gammas: Vec<f64> = if g2.abs() <= 1e-12 * scale { vec![0.0] } else { vec![g2.sqrt(), -g2.sqrt()] };
    let a1 = Screw { point: *r, ..*s1 };
    let a2 = Screw { point: *r, ..*s2 };
    gammas
        .into_iter()
        .map(|g| {
            let c = r + w1 * alpha + w2 * beta + cross * g;
            (sp1(&a1, &c, q), sp1(&a2, p, &c))
        })
        .collect()
}

/// SP3: θ with ‖e^{ξθ}p − q‖ = δ (revolute), or d with ‖p + ω d − q‖ = δ (prismatic).
fn sp3(s: &Screw, p: &Vector3<f64>, q: &Vector3<f64>, delta: f64) -> Vec<f64> {
    match s.kind {
        JointKind::Prismatic => {
            // |w + ω d|² = δ², w = p − q
            let w = p - q;
            let b = s.omega.dot(&w);
            let disc = b * b - (w.norm_squared() - delta * delta);
            if disc < -1e-12 {
                Vec::new()
            } else if disc.abs() <= 1e-12 {
                vec![-b]
            } else {
                vec![-b + disc.sqrt(), -b - disc.sqrt()]
            }
        }
        JointKind::Revolute => {
            let (u, v) = (p - s.point, q - s.point);
            let up = u - s.omega * s.omega.dot(&u);
            let vp = v - s.omega * s.omega.dot(&v);
            let theta0 = s.omega.dot(&up.cross(&vp)).atan2(up.dot(&vp));
            let h = s.omega.dot(&(p - q));
            let d2 = delta * delta - h * h;
            let (nu, nv) = (up.norm(), vp.norm());
            if nu < 1e-12 || nv < 1e-12 {
                return Vec::new();
            }
            let c = (nu * nu + nv * nv - d2) / (2.0 * nu * nv);
            if c.abs() > 1.0 + 1e-12 {
                Vec::new()
            } else if (c.abs() - 1.0).abs() <= 1e-12 {
                vec![theta0 - c.clamp(-1.0, 1.0).acos()]
            } else {
                let a = c.acos();
                vec![theta0 + a, theta0 - a]
            }
        }
    }
}

fn finish(robot: &Robot, q_ref: &[f64], thetas: Vec<Vec<f64>>, goal: &Goal) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for th in thetas {
        let q: Vec<f64> = th
            .iter()
            .zip(q_ref)
            .zip(&robot.joints)
            .map(
                |((t, r), j)| {
                    if j.kind == JointKind::Revolute {
                        within_limits_turn(wrap(t + r), j.limits)
                    } else {
                        t + r
                    }
                },
            )
            .collect();
        let pose = fk_unchecked(robot, &q);
        let ok = match goal {
            Goal::Position(p) => (pose.translation.vector - p).norm() < 1e-9,
            Goal::Pose(t) => {
                (pose.translation.vector - t.translation.vector).norm() < 1e-9
                    && (pose.rotation.matrix() - t.rotation.matrix()).abs().max() < 1e-9
            }
        };
        let dup = out.iter().any(|o| o.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
        if ok && !dup {
            out.push(q);
        }
    }
    out
}

/// All closed-form solutions for a robot of a known [`Structure`]; `None` if none applies or the goal
/// does not fit it (a pose target for the position-only planar 2R uses its position).
pub fn solve_all(robot: &Robot, goal: &Goal) -> Option<Analytic> {
    let st = structure(robot)?;
    let (s, q_ref, home) = screws(robot);
    let home_inv = home.inverse();
    match st {
        Structure::Planar2 => {
            let target = match goal {
                Goal::Position(p) => *p,
                Goal::Pose(t) => t.translation.vector,
            };
            let pe0 = home.translation.vector;
            Some(planar_two(robot, &s[0], &s[1], &pe0, &target, &q_ref, &Goal::Position(target), 0))
        }
        Structure::Planar3 => {
            let Goal::Pose(t) = goal else { return None };
            // joint 3's origin follows joints 1 and 2 only
            let o3 = s[2].point;
            let o3_goal = *t * (home_inv * nalgebra::Point3::from(o3));
            let rel = t.rotation * home.rotation.inverse();
            let (axis, angle) = crate::spatial::axis_angle::to_axis_angle(&rel);
            let heading = if angle.abs() < 1e-12 { 0.0 } else { angle * axis.dot(&s[0].omega).signum() };
            if angle > 1e-12 && axis.cross(&s[0].omega).norm() > 1e-9 {
                return Some(Analytic::Solutions(Vec::new())); // not an in-plane orientation
            }
            let two = planar_two(robot, &s[0], &s[1], &o3, &o3_goal.coords, &q_ref, &Goal::Pose(*t), 3);
            let complete = |sols: Vec<Vec<f64>>| -> Vec<Vec<f64>> {
                let thetas: Vec<Vec<f64>> = sols
                    .into_iter()
                    .map(|q| {
                        let (t1, t2) = (q[0] - q_ref[0], q[1] - q_ref[1]);
                        let s1 = s[0].omega.dot(&s[0].omega);
                        let k2 = s[1].omega.dot(&s[0].omega) * s1;
                        let k3 = s[2].omega.dot(&s[0].omega);
                        vec![t1, t2, (heading - t1 - k2 * t2) / k3]
                    })
                    .collect();
                finish(robot, &q_ref, thetas, goal)
            };
            Some(match two {
                Analytic::Solutions(v) => Analytic::Solutions(complete(v)),
                Analytic::Infinite { free, solutions } => Analytic::Infinite { free, solutions: complete(solutions) },
                too_close @ Analytic::TooClose { .. } => too_close,
            })
        }
        Structure::SphericalWrist => {
            let Goal::Pose(t) = goal else { return None };
            let (_, wrist) = line_distance(&s[3], &s[4]);
            let (_, r12) = line_distance(&s[0], &s[1]);
            let g = *t * home_inv; // e^{ξ1θ1}⋯e^{ξ6θ6}
            let pw_goal = g.transform_point(&wrist.into()).coords;
            let delta = (pw_goal - r12).norm();
            let mut thetas = Vec::new();
            let on_axis1 = (pw_goal - s[0].point).cross(&s[0].omega).norm() < 1e-9;
            for t3 in sp3(&s[2], &wrist, &r12, delta) {
                let p3 = s[2].transform(t3).transform_point(&wrist.into()).coords;
                for (t1, t2) in sp2(&s[0], &s[1], &r12, &p3, &pw_goal) {
                    let g13 = s[0].transform(t1) * s[1].transform(t2) * s[2].transform(t3);
                    let m = g13.inverse() * g; // e^{ξ4θ4} e^{ξ5θ5} e^{ξ6θ6}
                    let p6 = wrist + s[5].omega;
                    let target6 = m.transform_point(&p6.into()).coords;
                    for (t4, t5) in sp2(&s[3], &s[4], &wrist, &p6, &target6) {
                        let perp = any_perpendicular(&s[5].omega);
                        let p = wrist + perp;
                        let g45 = s[3].transform(t4) * s[4].transform(t5);
                        let q6 = (g45.inverse() * m).transform_point(&p.into()).coords;
                        let t6 = sp1(&s[5], &p, &q6);
                        thetas.push(vec![t1, t2, t3, t4, t5, t6]);
                    }
                }
            }
            let sols = finish(robot, &q_ref, thetas, goal);
            Some(if on_axis1 && !sols.is_empty() {
                Analytic::Infinite { free: 0, solutions: sols }
            } else {
                Analytic::Solutions(sols)
            })
        }
    }
}

/// The angle among a, a ± 2π that lies within the limits (the one nearest 0), else a itself.
fn within_limits_turn(a: f64, limits: Option<(f64, f64)>) -> f64 {
    let Some((lo, hi)) = limits else { return a };
    let tau = 2.0 * std::f64::consts::PI;
    [a, a - tau, a + tau]
        .into_iter()
        .filter(|x| *x >= lo - 1e-12 && *x <= hi + 1e-12)
        .min_by(|x, y| x.abs().total_cmp(&y.abs()))
        .unwrap_or(a)
}

fn any_perpendicular(w: &Vector3<f64>) -> Vector3<f64> {
    let a = if w.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    w.cross(&a).normalize()
}

/// The planar two-joint subproblem: joints a, b (parallel axes) moving point `p0` to `target`.
#[allow(clippy::too_many_arguments)]
fn planar_two(
    robot: &Robot,
    a: &Screw,
    b: &Screw,
    p0: &Vector3<f64>,
    target: &Vector3<f64>,
    q_ref: &[f64],
    goal: &Goal,
    n: usize,
) -> Analytic {
    let project = |v: Vector3<f64>| v - a.omega * a.omega.dot(&v);
    let delta = project(target - a.point).norm();
    let full_goal = if n == 3 { None } else { Some(goal) };
    let mk = |t1: f64, t2: f64| -> Vec<f64> {
        let mut v = vec![t1, t2];
        if n == 3 {
            v.push(0.0);
        }
        v
    };
    // the target on the first axis: distance constraint only fixes θ2, θ1 is free
    let t2s = sp3(b, p0, &a.point, delta);
    let (l1, l2) = (project(b.point - a.point).norm(), project(p0 - b.point).norm());
    if t2s.is_empty() && delta < (l1 - l2).abs() {
        return Analytic::TooClose { distance: delta, inner: (l1 - l2).abs() };
    }
    if delta < 1e-12 {
        let thetas: Vec<Vec<f64>> = t2s.iter().map(|t2| mk(0.0, *t2)).collect();
        let sols = finish_partial(robot, q_ref, thetas, full_goal);
        return Analytic::Infinite { free: 0, solutions: sols };
    }
    let mut thetas = Vec::new();
    for t2 in t2s {
        let p2 = b.transform(t2).transform_point(&(*p0).into()).coords;
        let t1 = sp1(a, &p2, target);
        thetas.push(mk(t1, t2));
    }
    Analytic::Solutions(finish_partial(robot, q_ref, thetas, full_goal))
}

fn finish_partial(robot: &Robot, q_ref: &[f64], thetas: Vec<Vec<f64>>, goal: Option<&Goal>) -> Vec<Vec<f64>> {
    match goal {
        Some(g) => finish(robot, q_ref, thetas, g),
        // a sub-chain solution: return θ + q_ref for the caller to complete
        None => thetas.into_iter().map(|th| th.iter().zip(q_ref).map(|(t, r)| t + r).collect()).collect(),
    }
}
