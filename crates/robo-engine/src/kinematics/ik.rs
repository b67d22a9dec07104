//! Numerical inverse kinematics (lecture 3): gradient descent on the pose error (Jacobian transpose),
//! Newton steps with the pseudoinverse, and damped least squares (Levenberg–Marquardt), with joint limits,
//! position-only targets and seeded restarts.
//!
//! The error is e = [p* − p; θ·u] with θ·u the axis–angle of R*·Rᵀ, both in the world frame; a solution is
//! accepted when ‖p* − p‖ ≤ tol_position (m) and θ ≤ tol_rotation (rad).

use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3, Vector6};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use super::jacobian::{fk_jacobian_into, JacobianFrame};
use crate::model::chain::Iso;
use crate::model::{JointKind, Robot};
use crate::spatial::axis_angle::to_axis_angle;

/// The iteration rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// q += α·Jᵀe with the step α that minimises the linearised error.
    Gradient,
    /// q += J⁺e (Newton–Raphson with the pseudoinverse).
    Pinv,
    /// q += Jᵀ(JJᵀ + λ²I)⁻¹e; with λ unset, Levenberg–Marquardt with an adaptive damping.
    Dls,
}

/// What to solve for.
#[derive(Clone, Copy, Debug)]
pub enum Target {
    /// A full pose.
    Pose(Iso),
    /// A tool position only (m).
    Position(Vector3<f64>),
}

/// Options of a solve.
#[derive(Clone, Debug)]
pub struct Options {
    /// The iteration rule.
    pub method: Method,
    /// Start configuration; the middle of the limits (or 0) when `None`.
    pub q0: Option<Vec<f64>>,
    /// Fixed damping λ for `Dls`; adaptive when `None`.
    pub lambda: Option<f64>,
    /// Position tolerance (m).
    pub tol_position: f64,
    /// Orientation tolerance (rad).
    pub tol_rotation: f64,
    /// Iterations per attempt.
    pub max_iter: usize,
    /// Random restarts after the first attempt.
    pub restarts: usize,
    /// Seed of the restarts.
    pub seed: u64,
    /// Keep q within the joint limits.
    pub limits: bool,
    /// The caller's budget: each attempt spends its iteration cap.
    pub budget: crate::budget::Budget,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Dls,
            q0: None,
            lambda: None,
            tol_position: 1e-10,
            tol_rotation: 1e-10,
            max_iter: 100,
            restarts: 50,
            seed: 0,
            limits: true,
            budget: crate::budget::Budget::default(),
        }
    }
}

/// A solution.
#[derive(Clone, Debug)]
pub struct Solution {
    /// The joint values.
    pub q: Vec<f64>,
    /// ‖p* − p‖ (m).
    pub position_error: f64,
    /// The angle between R* and R (rad); 0 for position targets.
    pub rotation_error: f64,
    /// Iterations used in all attempts.
    pub iterations: usize,
    /// Attempts made (1 = no restart).
    pub attempts: usize,
    /// Whether q is within the joint limits.
    pub within_limits: bool,
}

/// Why no solution was found.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// The target is farther from the first joint than the arm reaches.
    OutOfReach {
        /// how far beyond the reach (m)
        beyond: f64,
    },
    /// Did not converge; the best residual found.
    NotConverged {
        /// best position error (m)
        position_error: f64,
        /// best orientation error (rad)
        rotation_error: f64,
        /// whether the best attempt ended at a singular configuration
        singular: bool,
        /// whether the limits were binding at the best attempt
        at_limits: bool,
        /// iterations of all attempts together
        iterations: usize,
        /// starts tried (the first and the restarts)
        attempts: usize,
    },
    /// The caller's budget ran out (steps, time or an interrupt) between attempts.
    Stopped(crate::budget::Exhausted),
    /// A start vector of the wrong size.
    BadStart {
        /// joints of the robot
        expected: usize,
    },
}

/// The pose error e = [p* − p; θu] and its two norms.
pub fn pose_error(target: &Target, pose: &Iso) -> (Vector6<f64>, f64, f64) {
    match target {
        Target::Pose(t) => {
            let dp = t.translation.vector - pose.translation.vector;
            let dr = t.rotation * pose.rotation.inverse();
            let (axis, angle) = to_axis_angle(&dr);
            let w = axis * angle;
            (Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z), dp.norm(), angle)
        }
        Target::Position(p) => {
            let dp = p - pose.translation.vector;
            (Vector6::new(dp.x, dp.y, dp.z, 0.0, 0.0, 0.0), dp.norm(), 0.0)
        }
    }
}

/// An upper bound of the distance the tool can be from the first joint's origin: the sum of the link
/// lengths plus the prismatic strokes.
pub fn reach(robot: &Robot) -> f64 {
    let mut r = 0.0;
    for j in &robot.joints {
        r += j.pre.translation.vector.norm() + j.post.translation.vector.norm();
        if j.kind == JointKind::Prismatic {
            r += j.limits.map(|(lo, hi)| lo.abs().max(hi.abs())).unwrap_or(f64::INFINITY);
        }
    }
    r + robot.tool.translation.vector.norm()
}

fn clamp_to_limits(robot: &Robot, q: &mut [f64]) {
    for (x, j) in q.iter_mut().zip(&robot.joints) {
        if let Some((lo, hi)) = j.limits {
            *x = x.clamp(lo, hi);
        }
    }
}

fn wrap_revolute(robot: &Robot, q: &mut [f64]) {
    // bring revolute joints without limits, or whose limits allow it, into (−π, π]
    for (x, j) in q.iter_mut().zip(&robot.joints) {
        if j.kind == JointKind::Revolute && x.abs() > std::f64::consts::PI {
            let w = crate::spatial::euler::wrap(*x);
            if j.limits.is_none_or(|(lo, hi)| w >= lo && w <= hi) {
                *x = w;
            }
        }
    }
}

fn random_q(robot: &Robot, rng: &mut ChaCha8Rng) -> Vec<f64> {
    robot
        .joints
        .iter()
        .map(|j| match (j.limits, j.kind) {
            (Some((lo, hi)), _) if lo.is_finite() && hi.is_finite() => rng.random_range(lo..=hi),
            (_, JointKind::Revolute) => rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            (_, JointKind::Prismatic) => rng.random_range(0.0..1.0),
        })
        .collect()
}

fn default_start(robot: &Robot) -> Vec<f64> {
    robot
        .joints
        .iter()
        .map(|j| j.limits.map(|(lo, hi)| if lo <= 0.0 && hi >= 0.0 { 0.0 } else { 0.5 * (lo + hi) }).unwrap_or(0.0))
        .collect()
}

/// Scratch space for repeated solves (no allocation per iteration).
pub struct Workspace {
    jac: Matrix6xX<f64>,
    q: Vec<f64>,
}

impl Workspace {
    /// Scratch for a robot of `n` joints.
    pub fn new(n: usize) -> Self {
        Workspace { jac: Matrix6xX::zeros(n), q: vec![0.0; n] }
    }
}

/// Solves IK. Returns the first attempt that meets the tolerances (restarts are seeded, so the result is
/// deterministic), else why it failed.
pub fn solve(robot: &Robot, target: &Target, opts: &Options) -> Result<Solution, Failure> {
    let mut ws = Workspace::new(robot.n());
    solve_with(robot, target, opts, &mut ws)
}

/// [`solve`] with a caller's workspace.
pub fn solve_with(robot: &Robot, target: &Target, opts: &Options, ws: &mut Workspace) -> Result<Solution, Failure> {
    let n = robot.n();
    if let Some(q0) = &opts.q0 {
        if q0.len() != n {
            return Err(Failure::BadStart { expected: n });
        }
    }
    // out of reach: a bound from the first joint's origin
    let first =
        if n > 0 { (robot.base * robot.joints[0].pre).translation.vector } else { robot.base.translation.vector };
    let goal = match target {
        Target::Pose(t) => t.translation.vector,
        Target::Position(p) => *p,
    };
    // scaled, so that a target at 1e308 m is that far, not infinitely
    let d = goal - first;
    let scale = d.amax();
    let distance = if scale > 0.0 { scale * (d / scale).norm() } else { 0.0 };
    let beyond = distance - reach(robot);
    if beyond > 1e-9 {
        return Err(Failure::OutOfReach { beyond });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut best: Option<(f64, f64, f64, bool, bool)> = None; // (score, pos, rot, singular, at limits)
    let mut iterations = 0;
    for attempt in 0..=opts.restarts {
        opts.budget.spend(opts.max_iter as u64).map_err(Failure::Stopped)?;
        let start = if attempt == 0 {
            opts.q0.clone().unwrap_or_else(|| default_start(robot))
        } else {
            random_q(robot, &mut rng)
        };
        ws.q.copy_from_slice(&start);
        if opts.limits {
            clamp_to_limits(robot, &mut ws.q);
        }
        let outcome = iterate(robot, target, opts, ws);
        iterations += outcome.iterations;
        if outcome.converged {
            return Ok(Solution {
                q: ws.q.clone(),
                position_error: outcome.position_error,
                rotation_error: outcome.rotation_error,
                iterations,
                attempts: attempt + 1,
                within_limits: robot.within_limits(&ws.q),
            });
        }
        let score = outcome.position_error + outcome.rotation_error;
        if best.is_none_or(|b| score < b.0) {
            best = Some((score, outcome.position_error, outcome.rotation_error, outcome.singular, outcome.at_limits));
        }
    }
    let (_, p, r, singular, at_limits) = best.unwrap_or((0.0, f64::INFINITY, f64::INFINITY, false, false));
    Err(Failure::NotConverged {
        position_error: p,
        rotation_error: r,
        singular,
        at_limits,
        iterations,
        attempts: opts.restarts + 1,
    })
}

/// One undamped Gauss–Newton step after convergence, kept if it lowers the error: it costs one Jacobian
/// and takes a 1e-10 residual to round-off, so printed joint values carry no 1e-11 tails.
fn polish(
    robot: &Robot,
    target: &Target,
    opts: &Options,
    ws: &mut Workspace,
    rows: &[usize],
    err: (f64, f64),
) -> (f64, f64) {
    let n = robot.n();
    let pose = fk_jacobian_into(robot, &ws.q, JacobianFrame::World, &mut ws.jac);
    let (e, _, _) = pose_error(target, &pose);
    let jr = DMatrix::from_fn(rows.len(), n, |k, c| ws.jac[(rows[k], c)]);
    let er = DVector::from_fn(rows.len(), |k, _| e[rows[k]]);
    let Ok(pinv) = jr.pseudo_inverse(1e-10) else {
        return err;
    };
    let dq = pinv * er;
    let mut trial = ws.q.clone();
    for (x, d) in trial.iter_mut().zip(dq.iter()) {
        *x += d;
    }
    if opts.limits {
        clamp_to_limits(robot, &mut trial);
    }
    let (_, pe, re) = pose_error(target, &crate::kinematics::fk::fk_unchecked(robot, &trial));
    if pe + re < err.0 + err.1 {
        ws.q = trial;
        (pe, re)
    } else {
        err
    }
}

/// The largest joint step of one gradient iteration (rad or m).
const GRADIENT_MAX_STEP: f64 = 0.1;

struct Outcome {
    converged: bool,
    position_error: f64,
    rotation_error: f64,
    iterations: usize,
    singular: bool,
    at_limits: bool,
}

fn iterate(robot: &Robot, target: &Target, opts: &Options, ws: &mut Workspace) -> Outcome {
    let n = robot.n();
    let rows: &[usize] = match target {
        Target::Pose(_) => &[0, 1, 2, 3, 4, 5],
        Target::Position(_) => &[0, 1, 2],
    };
    let m = rows.len();
    let mut jr = DMatrix::<f64>::zeros(m, n);
    let mut er = DVector::<f64>::zeros(m);
    let mut last = (f64::INFINITY, f64::INFINITY);
    let mut stalled = 0;
    let mut singular = false;
    let mut lambda_lm = 1e-3;
    // the previous step and descent direction Jᵀe, for the Barzilai–Borwein step of the gradient method
    let mut previous: Option<(DVector<f64>, DVector<f64>)> = None;
    for it in 0..opts.max_iter {
        let pose = fk_jacobian_into(robot, &ws.q, JacobianFrame::World, &mut ws.jac);
        let (e, pe, re) = pose_error(target, &pose);
        if pe <= opts.tol_position && re <= opts.tol_rotation {
            let (pe, re) = polish(robot, target, opts, ws, rows, (pe, re));
            return Outcome {
                converged: true,
                position_error: pe,
                rotation_error: re,
                iterations: it + 1,
                singular: false,
                at_limits: false,
            };
        }
        for (k, r) in rows.iter().enumerate() {
            er[k] = e[*r];
            for c in 0..n {
                jr[(k, c)] = ws.jac[(*r, c)];
            }
        }
        let energy = 0.5 * er.norm_squared();
        let dq: DVector<f64> = match opts.method {
            Method::Gradient => {
                let g = jr.transpose() * &er;
                let jg = &jr * &g;
                let denom = jg.norm_squared();
                if denom < 1e-300 {
                    singular = true;
                    break;
                }
                // α along Jᵀe: the Barzilai–Borwein step sᵀs / sᵀy from the last two iterates (s the step in
                // q, y the change of the gradient −Jᵀe), which takes steepest descent from linear convergence
                // at the rate of cond(JᵀJ) to a few hundred iterations; the linearised optimum ⟨e, JJᵀe⟩/‖JJᵀe‖²
                // on the first iteration and whenever the BB step is not positive
                let optimal = er.dot(&jg) / denom;
                let alpha = match &previous {
                    Some((s, g_prev)) => {
                        let y = g_prev - &g; // the gradient is −Jᵀe
                        let sy = s.dot(&y);
                        if sy > 1e-300 {
                            s.norm_squared() / sy
                        } else {
                            optimal
                        }
                    }
                    None => optimal,
                };
                let step = &g * alpha;
                // a long step where JJᵀ is ill-conditioned can leave the branch the descent started on:
                // keep each step within a trust radius
                let norm = step.norm();
                let step = if norm > GRADIENT_MAX_STEP { step * (GRADIENT_MAX_STEP / norm) } else { step };
                previous = Some((step.clone(), g));
                step
            }
            Method::Pinv => match jr.clone().pseudo_inverse(1e-10) {
                Ok(p) => p * &er,
                Err(_) => break,
            },
            Method::Dls => {
                let lambda2 = match opts.lambda {
                    Some(l) => l * l,
                    None => energy + lambda_lm,
                };
                // (JᵀJ + λ²I) dq = Jᵀ e, an n×n solve
                let mut a = jr.transpose() * &jr;
                for i in 0..n {
                    a[(i, i)] += lambda2;
                }
                let g = jr.transpose() * &er;
                match a.cholesky() {
                    Some(ch) => ch.solve(&g),
                    None => break,
                }
            }
        };
        for (x, d) in ws.q.iter_mut().zip(dq.iter()) {
            *x += d;
        }
        wrap_revolute(robot, &mut ws.q);
        if opts.limits {
            clamp_to_limits(robot, &mut ws.q);
        }
        // stall detection: no progress for a few iterations means another start is better
        let progress = (last.0 - pe) + (last.1 - re);
        if progress.abs() < 1e-14 {
            stalled += 1;
            if stalled > 5 {
                break;
            }
        } else {
            stalled = 0;
        }
        if opts.lambda.is_none() && opts.method == Method::Dls {
            lambda_lm =
                if pe + re < last.0 + last.1 { (lambda_lm * 0.5).max(1e-9) } else { (lambda_lm * 4.0).min(1.0) };
        }
        last = (pe, re);
    }
    let pose = crate::kinematics::fk::fk_unchecked(robot, &ws.q);
    let (_, pe, re) = pose_error(target, &pose);
    if pe <= opts.tol_position && re <= opts.tol_rotation {
        return Outcome {
            converged: true,
            position_error: pe,
            rotation_error: re,
            iterations: opts.max_iter,
            singular: false,
            at_limits: false,
        };
    }
    let s = super::manipulability::singular_values(&jr);
    singular |= s.iter().copied().fold(f64::INFINITY, f64::min) < 1e-6;
    let at_limits = robot
        .joints
        .iter()
        .zip(&ws.q)
        .any(|(j, x)| j.limits.is_some_and(|(lo, hi)| (*x - lo).abs() < 1e-9 || (*x - hi).abs() < 1e-9));
    Outcome { converged: false, position_error: pe, rotation_error: re, iterations: opts.max_iter, singular, at_limits }
}
