//! Sampling-based motion planning in configuration space (lecture chapter 7): RRT, RRT-Connect, RRT*,
//! PRM and the dynamic roadmap, constrained RRT, narrow-passage samplers, shortcut smoothing and the C-space
//! grid. Deterministic for a seed; bounded by iterations, by the caller's budget and by a time limit.
//!
//! **Edges are free everywhere, not only where checked**: see [`check`] for the clearance certificate every
//! planner proves its edges with.

use std::time::{Duration, Instant};

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::budget::{Budget, Exhausted};
use crate::collision::{self, World};
use crate::model::{JointKind, Robot};

mod check;
mod constrained;
mod cspace;
mod nn;
mod prm;
mod rrt;
mod smooth;

pub use check::first_collision;
use check::{Checker, Clearances};
pub use constrained::{constrained_rrt, Constrained, Constraint, Projection};
pub use cspace::{cspace, CSpace};
pub use prm::{drm_build, drm_query, prm_build, prm_query, Roadmap, VoxelMap};
pub use rrt::{rrt, rrt_connect, rrt_star, RRT_STAR_ITERATIONS};
pub use smooth::smooth;

/// What a planning problem is made of.
pub struct Problem<'a> {
    /// The arm.
    pub robot: &'a Robot,
    /// Its link capsule radius (robots without collision shapes).
    pub radius: f64,
    /// The obstacles.
    pub world: &'a World,
    /// Whether links that are not neighbours must also keep apart from each other (see
    /// [`collision::self_pairs`]).
    pub self_collision: bool,
}

/// How to plan.
#[derive(Clone, Debug)]
pub struct Options {
    /// Seed of the random samples.
    pub seed: u64,
    /// The largest joint step between two checked states of an edge (rad or m).
    pub step: f64,
    /// The longest edge a tree grows by at once (joint-space distance); `None`: a fifth of the space's
    /// diagonal.
    pub range: Option<f64>,
    /// Samples drawn at most.
    pub max_iterations: usize,
    /// Wall time at most.
    pub time: Option<Duration>,
    /// The caller's budget: each collision check spends one step.
    pub budget: Budget,
    /// How the samples are drawn.
    pub sampler: Sampler,
    /// RRT*: stop at the first path instead of spending every sample.
    pub first: bool,
}

/// How a planner draws its samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampler {
    /// Uniformly in the sampling box.
    Uniform,
    /// The bridge test (Hsu et al. 2003): a colliding sample, a second one about `sigma` from it (a
    /// Gaussian step per joint); when that collides too, their midpoint when it is free. Such points lie in
    /// narrow passages between obstacles. One draw in ten stays uniform, so open space is sampled too.
    Bridge {
        /// the spread of the second end (rad or m per joint)
        sigma: f64,
    },
    /// Dynamic domain (Yershova et al. 2005): a sample counts only within its nearest node's domain; a node
    /// whose extension was blocked gets a domain of this radius (the others keep an unbounded one), widened
    /// by a tenth each time it grows again, so the trees stop drawing samples that only push them against
    /// obstacles. A radius of a few times the range works well.
    DynamicDomain {
        /// the domain radius of a node next to an obstacle (joint-space distance)
        radius: f64,
    },
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: 0,
            step: 1f64.to_radians(),
            range: None,
            max_iterations: 100_000,
            time: None,
            budget: Budget::default(),
            sampler: Sampler::Uniform,
            first: false,
        }
    }
}

/// A planned path and what it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The configurations from start to goal; consecutive ones joined by straight joint-space edges.
    pub waypoints: Vec<Vec<f64>>,
    /// Samples drawn.
    pub iterations: usize,
    /// Collision checks made.
    pub checks: usize,
    /// Nodes of both trees.
    pub nodes: usize,
    /// Wall time.
    pub time: Duration,
    /// The tree (or trees, or roadmap) the search grew, for pictures.
    pub graph: Graph,
}

/// The nodes and edges a planner grew.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Graph {
    /// The configurations.
    pub nodes: Vec<Vec<f64>>,
    /// Pairs of node indices joined by a free straight edge.
    pub edges: Vec<(usize, usize)>,
}

impl Path {
    /// The length in joint space: the sum of the Euclidean lengths of its edges.
    pub fn length(&self) -> f64 {
        self.waypoints.windows(2).map(|w| distance(&w[0], &w[1])).sum()
    }
}

/// Why no path was found.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanError {
    /// A start or goal of the wrong length.
    Size {
        /// the joints of the robot
        expected: usize,
    },
    /// The start or the goal is outside the joint limits.
    OutsideLimits {
        /// the goal (else the start)
        goal: bool,
        /// the joint (0-based)
        joint: usize,
    },
    /// The start or the goal collides.
    InCollision {
        /// the goal (else the start)
        goal: bool,
        /// the closest pair there
        nearest: collision::Nearest,
    },
    /// The start or the goal collides with itself (self-collision on).
    SelfCollision {
        /// the goal (else the start)
        goal: bool,
        /// the two links that meet (1-based as in [`collision::Nearest::link`])
        links: (usize, usize),
    },
    /// A joint the planner cannot sample: a prismatic joint without limits.
    Unbounded {
        /// the joint (0-based)
        joint: usize,
    },
    /// The robot's geometry cannot be checked.
    Collision(collision::CollisionError),
    /// The start or the goal does not keep the constraint of a constrained plan.
    Constraint {
        /// the goal (else the start)
        goal: bool,
        /// its error (m, or rad when `angle`)
        violation: f64,
        /// whether the constraint is an orientation (the error an angle)
        angle: bool,
    },
    /// No path within the iterations or the time.
    NotFound {
        /// samples drawn
        iterations: usize,
        /// collision checks made
        checks: usize,
        /// the time limit ran out (else the iterations)
        timed_out: bool,
    },
    /// The caller's budget ran out.
    Stopped(Exhausted),
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// The diagonal of a sampling box (joint-space distance): the default range is a fifth of it.
pub fn diagonal(bounds: &[(f64, f64)]) -> f64 {
    bounds.iter().map(|(lo, hi)| (hi - lo).powi(2)).sum::<f64>().sqrt()
}

/// The sampling box: the joint limits, [−π, π] for revolute joints without limits.
pub fn bounds(robot: &Robot) -> Result<Vec<(f64, f64)>, PlanError> {
    robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| match (j.limits, j.kind) {
            (Some((lo, hi)), _) if lo.is_finite() && hi.is_finite() => Ok((lo, hi)),
            (_, JointKind::Revolute) => Ok((-std::f64::consts::PI, std::f64::consts::PI)),
            (_, JointKind::Prismatic) => Err(PlanError::Unbounded { joint: i }),
        })
        .collect()
}

/// Checks a start or goal: its length, the joint limits and its clearance (not counted as a check).
fn check_end(checker: &mut Checker, q: &[f64], goal: bool, bounds: &[(f64, f64)]) -> Result<(), PlanError> {
    let problem = checker.problem();
    if q.len() != problem.robot.n() {
        return Err(PlanError::Size { expected: problem.robot.n() });
    }
    if let Some(joint) = q.iter().zip(bounds).position(|(x, (lo, hi))| *x < lo - 1e-12 || *x > hi + 1e-12) {
        return Err(PlanError::OutsideLimits { goal, joint });
    }
    if problem.self_collision {
        let pairs = collision::self_pairs(problem.robot, problem.radius);
        let mut d = Vec::new();
        collision::self_distances_of(problem.robot, problem.radius, q, &pairs, &mut d).map_err(PlanError::Collision)?;
        if let Some(k) = d.iter().position(|x| *x <= 0.0) {
            let frames = collision::bodies(problem.robot);
            let (i, j) = pairs[k];
            return Err(PlanError::SelfCollision { goal, links: (frames[i], frames[j]) });
        }
    }
    // the fast clearance first; the closest pair only to explain a collision
    if checker.clearance(q)? > 0.0 {
        return Ok(());
    }
    match collision::nearest(problem.robot, problem.radius, problem.world, q).map_err(PlanError::Collision)? {
        // (parry's GJK and the closed form may disagree by a rounding on a touching contact)
        Some(mut nearest) => {
            nearest.distance = nearest.distance.min(0.0);
            Err(PlanError::InCollision { goal, nearest })
        }
        None => Ok(()),
    }
}

/// What every planner starts from: the ends checked, the sampling box, the edge range, the checker and the
/// seeded generator.
struct Setup<'a> {
    began: Instant,
    bounds: Vec<(f64, f64)>,
    range: f64,
    checker: Checker<'a>,
    rng: ChaCha8Rng,
    sampler: Sampler,
}

impl<'a> Setup<'a> {
    /// The setup of a planner without fixed ends (a roadmap's).
    fn open(problem: &'a Problem<'a>, opts: &Options) -> Result<Self, PlanError> {
        let bounds = bounds(problem.robot)?;
        let range = opts.range.unwrap_or(0.2 * diagonal(&bounds)).max(1e-9);
        let checker = Checker::new(problem, opts.step, opts.budget.clone());
        Ok(Setup {
            began: Instant::now(),
            bounds,
            range,
            checker,
            rng: ChaCha8Rng::seed_from_u64(opts.seed),
            sampler: opts.sampler,
        })
    }

    fn new(problem: &'a Problem<'a>, start: &[f64], goal: &[f64], opts: &Options) -> Result<Self, PlanError> {
        let mut setup = Setup::open(problem, opts)?;
        check_end(&mut setup.checker, start, false, &setup.bounds)?;
        check_end(&mut setup.checker, goal, true, &setup.bounds)?;
        Ok(setup)
    }

    /// A uniform sample of the box.
    fn uniform(&mut self) -> Vec<f64> {
        let mut q = Vec::with_capacity(self.bounds.len());
        self.uniform_into(&mut q);
        q
    }

    /// [`Setup::uniform`] into a buffer.
    fn uniform_into(&mut self, q: &mut Vec<f64>) {
        q.clear();
        q.extend(self.bounds.iter().map(|(lo, hi)| self.rng.random_range(*lo..=*hi)));
    }

    /// A sample by the sampler (the dynamic domain filters later, by the tree).
    fn sample(&mut self) -> Result<Vec<f64>, PlanError> {
        let mut q = Vec::with_capacity(self.bounds.len());
        self.sample_into(&mut q)?;
        Ok(q)
    }

    /// [`Setup::sample`] into a buffer (a uniform sample allocates nothing).
    fn sample_into(&mut self, q: &mut Vec<f64>) -> Result<(), PlanError> {
        match self.sampler {
            Sampler::Bridge { sigma } => *q = self.bridge(sigma)?,
            Sampler::Uniform | Sampler::DynamicDomain { .. } => self.uniform_into(q),
        }
        Ok(())
    }

    /// A bridge-test sample: up to 200 tries, then a uniform one; one draw in ten uniform.
    fn bridge(&mut self, sigma: f64) -> Result<Vec<f64>, PlanError> {
        if self.rng.random_range(0.0..1.0) < 0.1 {
            return Ok(self.uniform());
        }
        for _ in 0..200 {
            let a = self.uniform();
            if self.checker.clearances(&a)?.is_some() {
                continue;
            }
            let b: Vec<f64> = a
                .iter()
                .zip(&self.bounds)
                .map(|(x, (lo, hi))| (x + sigma * gaussian(&mut self.rng)).clamp(*lo, *hi))
                .collect();
            if self.checker.clearances(&b)?.is_some() {
                continue;
            }
            let mid: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect();
            if self.checker.clearances(&mid)?.is_some() {
                return Ok(mid);
            }
        }
        Ok(self.uniform())
    }

    /// The error of a search that ran out of iterations (`done`: samples drawn) or of time.
    fn not_found(&self, done: usize, timed_out: bool) -> PlanError {
        PlanError::NotFound { iterations: done, checks: self.checker.checks, timed_out }
    }

    /// Whether the time limit has passed.
    fn out_of_time(&self, opts: &Options) -> bool {
        opts.time.is_some_and(|t| self.began.elapsed() > t)
    }
}

/// A standard normal number (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
    let v: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}
