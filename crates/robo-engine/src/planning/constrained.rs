//! Planning on a constraint manifold: the tool's height (or another world coordinate of it) or its
//! orientation held while the arm moves (a tray carried level, a pen on a table). The planner is a
//! bidirectional RRT whose trees grow in short steps, each new configuration projected back onto the
//! constraint (Berenson et al. 2009, CBiRRT), by one of the two projections of the lecture:
//!
//! - **first-order retraction** (Stilman 2007): Newton steps Δq = −Jᶜᵀ(JᶜJᶜᵀ + λ²I)⁻¹ e(q), Jᶜ the rows of
//!   the Jacobian that the constraint error e depends on;
//! - **randomized gradient descent** (Yao and Gupta 2005): random steps around q, each kept when it lowers
//!   the error, the step size halved after a run of failures.
//!
//! Every waypoint of the path holds the constraint within the tolerance; waypoints are at most twice
//! `step_size` apart, so the straight edges between them leave it only to second order. Edges are proven collision-free
//! as every planner's are.

use nalgebra::{DMatrix, DVector, Rotation3};
use rand::RngExt;

use super::rrt::{joined, Tree};
use super::{distance, Clearances, Options, Path, PlanError, Problem, Setup};
use crate::kinematics::jacobian::{fk_jacobian, JacobianFrame};

/// What the arm keeps while it moves.
#[derive(Clone, Debug, PartialEq)]
pub enum Constraint {
    /// One world coordinate of the tool position (axis 0, 1, 2: x, y, z; z is the height) at `value`.
    Coordinate {
        /// 0, 1 or 2
        axis: usize,
        /// m
        value: f64,
    },
    /// The tool orientation.
    Orientation {
        /// the rotation held (world frame)
        rotation: Rotation3<f64>,
    },
}

/// How a configuration is brought back onto the constraint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projection {
    /// first-order retraction (Newton steps with the constraint's Jacobian)
    Retraction,
    /// randomized gradient descent
    Gradient,
}

/// A constrained planning task.
#[derive(Clone, Debug, PartialEq)]
pub struct Constrained {
    /// What is held.
    pub constraint: Constraint,
    /// How far the error may be (m, or rad for an orientation).
    pub tolerance: f64,
    /// The projection.
    pub projection: Projection,
    /// The longest joint-space step between waypoints.
    pub step_size: f64,
}

impl Constraint {
    /// The error at q (m or rad; its norm is compared with the tolerance) and the rows of the world
    /// Jacobian it changes with.
    fn error(&self, problem: &Problem, q: &[f64]) -> Result<(DVector<f64>, DMatrix<f64>), PlanError> {
        let n = q.len();
        let (pose, jac) = fk_jacobian(problem.robot, q, JacobianFrame::World)
            .map_err(|_| PlanError::Size { expected: problem.robot.n() })?;
        Ok(match self {
            Constraint::Coordinate { axis, value } => (
                DVector::from_element(1, pose.translation.vector[*axis] - value),
                DMatrix::from_fn(1, n, |_, j| jac[(*axis, j)]),
            ),
            Constraint::Orientation { rotation } => {
                // the rotation from the held orientation to the current one, as an axis times angle
                let delta = pose.rotation * rotation.inverse();
                let e = delta.scaled_axis();
                (DVector::from_column_slice(e.as_slice()), DMatrix::from_fn(3, n, |i, j| jac[(3 + i, j)]))
            }
        })
    }

    /// The size of the error at q.
    pub fn violation(&self, problem: &Problem, q: &[f64]) -> Result<f64, PlanError> {
        Ok(self.error(problem, q)?.0.norm())
    }
}

/// Brings q onto the constraint, or `None` when the projection does not converge.
fn project(
    problem: &Problem,
    task: &Constrained,
    mut q: Vec<f64>,
    bounds: &[(f64, f64)],
    setup: &mut Setup,
) -> Result<Option<Vec<f64>>, PlanError> {
    let clamp = |q: &mut Vec<f64>| {
        for (x, (lo, hi)) in q.iter_mut().zip(bounds) {
            *x = x.clamp(*lo, *hi);
        }
    };
    match task.projection {
        Projection::Retraction => {
            for _ in 0..50 {
                setup.checker.spend(1)?;
                let (e, jc) = task.constraint.error(problem, &q)?;
                if e.norm() <= task.tolerance {
                    return Ok(Some(q));
                }
                let m = e.len();
                let damped = &jc * jc.transpose() + DMatrix::identity(m, m) * 1e-6;
                let Some(y) = damped.lu().solve(&e) else { return Ok(None) };
                let dq = jc.transpose() * y;
                for (x, d) in q.iter_mut().zip(dq.iter()) {
                    *x -= d;
                }
                clamp(&mut q);
            }
            Ok(None)
        }
        Projection::Gradient => {
            let mut err = task.constraint.violation(problem, &q)?;
            let mut radius = task.step_size;
            let mut misses = 0;
            for _ in 0..2000 {
                if err <= task.tolerance {
                    return Ok(Some(q));
                }
                setup.checker.spend(1)?;
                let mut trial: Vec<f64> = q.iter().map(|x| x + setup.rng.random_range(-radius..=radius)).collect();
                clamp(&mut trial);
                let e = task.constraint.violation(problem, &trial)?;
                if e < err {
                    (q, err, misses) = (trial, e, 0);
                } else {
                    misses += 1;
                    if misses == 20 {
                        radius *= 0.5;
                        misses = 0;
                        if radius < 1e-9 {
                            return Ok(None);
                        }
                    }
                }
            }
            Ok((err <= task.tolerance).then_some(q))
        }
    }
}

enum Grow {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

/// Grows `tree` from its node nearest `target` towards it in projected steps, until it reaches it, stops
/// getting closer, or is blocked (the constrained extend of CBiRRT).
fn extend(
    problem: &Problem,
    task: &Constrained,
    tree: &mut Tree,
    target: &[f64],
    setup: &mut Setup,
    bounds: &[(f64, f64)],
) -> Result<Grow, PlanError> {
    let mut at = tree.nearest(target);
    let mut last = None;
    for _ in 0..1000 {
        let from = tree.node(at).to_vec();
        let d = distance(&from, target);
        if d <= task.step_size {
            // the target is on the constraint (a sample projected first, or the other tree's node)
            return Ok(match setup.checker.edge_to(&from, tree.clearance(at), target)? {
                Some(c) => Grow::Reached(tree.push(target, at, &c)),
                None => last.map_or(Grow::Trapped, Grow::Advanced),
            });
        }
        let toward: Vec<f64> = from.iter().zip(target).map(|(a, b)| a + (b - a) * task.step_size / d).collect();
        let Some(q) = project(problem, task, toward, bounds, setup)? else { break };
        // a projection that jumps, or that does not bring the tree closer, ends the extension
        if distance(&q, &from) > 2.0 * task.step_size || distance(&q, target) >= d {
            break;
        }
        let Some(c): Option<Clearances> = setup.checker.edge_to(&from, tree.clearance(at), &q)? else { break };
        at = tree.push(&q, at, &c);
        last = Some(at);
    }
    Ok(last.map_or(Grow::Trapped, Grow::Advanced))
}

/// A path from start to goal on which every waypoint keeps the constraint (both ends must keep it).
pub fn constrained_rrt(
    problem: &Problem,
    start: &[f64],
    goal: &[f64],
    task: &Constrained,
    opts: &Options,
) -> Result<Path, PlanError> {
    let mut setup = Setup::new(problem, start, goal, opts)?;
    for (q, is_goal) in [(start, false), (goal, true)] {
        let e = task.constraint.violation(problem, q)?;
        if e > task.tolerance {
            return Err(PlanError::Constraint {
                goal: is_goal,
                violation: e,
                angle: matches!(task.constraint, Constraint::Orientation { .. }),
            });
        }
    }
    let bounds = setup.bounds.clone();
    let not_free = |checks| PlanError::NotFound { iterations: 0, checks, timed_out: false };
    let cs = setup.checker.clearances(start)?.ok_or(not_free(setup.checker.checks))?;
    let cg = setup.checker.clearances(goal)?.ok_or(not_free(setup.checker.checks))?;
    let mut trees = [Tree::new(start, &cs), Tree::new(goal, &cg)];
    let mut swapped = false;
    for iteration in 1..=opts.max_iterations {
        if setup.out_of_time(opts) {
            return Err(setup.not_found(iteration - 1, true));
        }
        let raw = setup.uniform();
        let Some(sample) = project(problem, task, raw, &bounds, &mut setup)? else { continue };
        let (a, b) = if swapped { (1, 0) } else { (0, 1) };
        swapped = !swapped;
        let new = match extend(problem, task, &mut trees[a], &sample, &mut setup, &bounds)? {
            Grow::Trapped => continue,
            Grow::Advanced(i) | Grow::Reached(i) => i,
        };
        let target = trees[a].node(new).to_vec();
        if let Grow::Reached(j) = extend(problem, task, &mut trees[b], &target, &mut setup, &bounds)? {
            return Ok(joined(trees, a, new, j, iteration, &setup));
        }
    }
    Err(setup.not_found(opts.max_iterations, false))
}
