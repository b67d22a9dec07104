//! Sampling-based motion planning in configuration space (lecture chapter 7): RRT-Connect, with a
//! conservative edge check and shortcut smoothing. Deterministic for a seed; bounded by iterations, by the
//! caller's budget and by a time limit.
//!
//! **Edges are free everywhere, not only where checked.** At a configuration with clearance d, no point of
//! the arm moves farther than Σᵢ |Δqᵢ|·Rᵢ for a joint step Δq, where Rᵢ bounds the distance of every point
//! moved by joint i from its axis (the lengths of the links after it, plus the capsule radius; 1 for a
//! prismatic joint). The check advances along an edge by steps whose bound stays below the clearance of the
//! state it starts from, and never by more than `step` in any joint.

use std::time::{Duration, Instant};

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::budget::{Budget, Exhausted};
use crate::collision::{self, World};
use crate::model::{JointKind, Robot};

/// What a planning problem is made of.
pub struct Problem<'a> {
    /// The arm.
    pub robot: &'a Robot,
    /// Its link capsule radius (robots without collision shapes).
    pub radius: f64,
    /// The obstacles.
    pub world: &'a World,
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
    /// A joint the planner cannot sample: a prismatic joint without limits.
    Unbounded {
        /// the joint (0-based)
        joint: usize,
    },
    /// The robot's geometry cannot be checked.
    Collision(collision::CollisionError),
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

/// The collision checker of a problem: clearances, and the conservative edge check.
struct Checker<'a> {
    problem: &'a Problem<'a>,
    scene: collision::Scene,
    /// Per joint: a bound of the distance from its axis of every point it moves (m per rad, or 1).
    arm: Vec<f64>,
    step: f64,
    checks: usize,
    budget: Budget,
}

impl<'a> Checker<'a> {
    fn new(problem: &'a Problem<'a>, step: f64, budget: Budget) -> Self {
        let robot = problem.robot;
        let n = robot.n();
        // the lengths of the fixed transforms after joint i, the tool and the radius bound the lever arm
        let lengths: Vec<f64> = (0..n)
            .map(|i| {
                robot.joints[i].post.translation.vector.norm()
                    + robot.joints.get(i + 1).map_or(0.0, |j| j.pre.translation.vector.norm())
            })
            .collect();
        let geometry = problem
            .robot
            .links()
            .iter()
            .flat_map(|l| l.collision.iter())
            .map(|c| c.origin.translation.vector.norm() + extent(&c.shape))
            .fold(0.0, f64::max);
        // a prismatic joint after joint i lengthens its lever by at most its stroke
        let stroke = |k: usize| match (robot.joints[k].kind, robot.joints[k].limits) {
            (JointKind::Prismatic, Some((lo, hi))) => lo.abs().max(hi.abs()),
            _ => 0.0,
        };
        let arm = (0..n)
            .map(|i| match robot.joints[i].kind {
                JointKind::Prismatic => 1.0,
                JointKind::Revolute => {
                    lengths[i..].iter().sum::<f64>()
                        + (i + 1..n).map(stroke).sum::<f64>()
                        + robot.tool.translation.vector.norm()
                        + problem.radius
                        + geometry
                }
            })
            .collect();
        Checker { problem, scene: collision::Scene::new(problem.world), arm, step, checks: 0, budget }
    }

    /// The clearance at q (positive: free).
    fn clearance(&mut self, q: &[f64]) -> Result<f64, PlanError> {
        self.checks += 1;
        self.budget.spend(1).map_err(PlanError::Stopped)?;
        let p = self.problem;
        self.scene.clearance(p.robot, p.radius, q).map_err(PlanError::Collision)
    }

    /// Whether the straight edge from a (free, with clearance `da`) to b is free at every configuration.
    fn edge(&mut self, a: &[f64], b: &[f64], da: f64) -> Result<bool, PlanError> {
        let delta: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
        let lever: f64 = delta.iter().zip(&self.arm).map(|(d, r)| d.abs() * r).sum();
        let biggest = delta.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
        if biggest == 0.0 {
            return Ok(true);
        }
        let (mut s, mut d) = (0.0, da);
        let mut q = a.to_vec();
        while s < 1.0 {
            // the largest advance whose motion bound stays within the clearance, and within `step`
            let by_clearance = if lever > 0.0 { 0.9 * d / lever } else { 1.0 };
            let by_step = self.step / biggest;
            let ds = by_clearance.min(by_step).max(1e-9);
            s = (s + ds).min(1.0);
            for (k, x) in q.iter_mut().enumerate() {
                *x = a[k] + s * delta[k];
            }
            d = self.clearance(&q)?;
            if d <= 0.0 {
                return Ok(false);
            }
        }
        Ok(true)
    }
}

/// The first edge of a path (by index: waypoints i → i + 1) along which the robot touches an obstacle, or
/// `None` when every configuration of every straight joint-space edge is free. Edges are stepped as the planners
/// step them: by at most `step` per joint, and never farther than the clearance allows.
pub fn first_collision(
    problem: &Problem,
    waypoints: &[Vec<f64>],
    step: f64,
    budget: Budget,
) -> Result<Option<usize>, PlanError> {
    let n = problem.robot.n();
    if waypoints.iter().any(|w| w.len() != n) {
        return Err(PlanError::Size { expected: n });
    }
    let mut checker = Checker::new(problem, step, budget);
    if let [only] = waypoints {
        return Ok((checker.clearance(only)? <= 0.0).then_some(0));
    }
    for (i, w) in waypoints.windows(2).enumerate() {
        let da = checker.clearance(&w[0])?;
        if da <= 0.0 || !checker.edge(&w[0], &w[1], da)? {
            return Ok(Some(i));
        }
    }
    Ok(None)
}

fn extent(shape: &crate::model::link::Shape) -> f64 {
    use crate::model::link::Shape;
    match shape {
        Shape::Box { size } => size.norm() / 2.0,
        Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
            (radius * radius + length * length / 4.0).sqrt() + radius
        }
        Shape::Sphere { radius } => *radius,
        Shape::Mesh { .. } => 0.0,
    }
}

struct Tree {
    nodes: Vec<Vec<f64>>,
    parent: Vec<usize>,
    clearance: Vec<f64>,
}

impl Tree {
    fn new(root: Vec<f64>, clearance: f64) -> Self {
        Tree { nodes: vec![root], parent: vec![usize::MAX], clearance: vec![clearance] }
    }

    fn nearest(&self, q: &[f64]) -> usize {
        let mut best = (0, f64::INFINITY);
        for (i, n) in self.nodes.iter().enumerate() {
            let d: f64 = n.iter().zip(q).map(|(a, b)| (a - b).powi(2)).sum();
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    fn path_to_root(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        while i != usize::MAX {
            out.push(self.nodes[i].clone());
            i = self.parent[i];
        }
        out
    }
}

enum Grow {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

/// Grows `tree` from its node nearest `target` towards it by at most `range`.
fn extend(tree: &mut Tree, target: &[f64], range: f64, checker: &mut Checker) -> Result<Grow, PlanError> {
    let near = tree.nearest(target);
    let from = tree.nodes[near].clone();
    let d = distance(&from, target);
    let (to, reached) = if d <= range {
        (target.to_vec(), true)
    } else {
        (from.iter().zip(target).map(|(a, b)| a + (b - a) * range / d).collect(), false)
    };
    if !checker.edge(&from, &to, tree.clearance[near])? {
        return Ok(Grow::Trapped);
    }
    let c = checker.clearance(&to)?;
    tree.nodes.push(to);
    tree.parent.push(near);
    tree.clearance.push(c);
    let i = tree.nodes.len() - 1;
    Ok(if reached { Grow::Reached(i) } else { Grow::Advanced(i) })
}

fn check_end(problem: &Problem, q: &[f64], goal: bool, bounds: &[(f64, f64)]) -> Result<(), PlanError> {
    if q.len() != problem.robot.n() {
        return Err(PlanError::Size { expected: problem.robot.n() });
    }
    if let Some(joint) = q.iter().zip(bounds).position(|(x, (lo, hi))| *x < lo - 1e-12 || *x > hi + 1e-12) {
        return Err(PlanError::OutsideLimits { goal, joint });
    }
    if let Some(nearest) =
        collision::nearest(problem.robot, problem.radius, problem.world, q).map_err(PlanError::Collision)?
    {
        if nearest.distance <= 0.0 {
            return Err(PlanError::InCollision { goal, nearest });
        }
    }
    Ok(())
}

/// What every planner starts from: the ends checked, the sampling box, the edge range, the checker and the
/// seeded generator.
struct Setup<'a> {
    began: Instant,
    bounds: Vec<(f64, f64)>,
    range: f64,
    checker: Checker<'a>,
    rng: ChaCha8Rng,
}

impl<'a> Setup<'a> {
    fn new(problem: &'a Problem<'a>, start: &[f64], goal: &[f64], opts: &Options) -> Result<Self, PlanError> {
        let began = Instant::now();
        let bounds = bounds(problem.robot)?;
        check_end(problem, start, false, &bounds)?;
        check_end(problem, goal, true, &bounds)?;
        let diagonal = bounds.iter().map(|(lo, hi)| (hi - lo).powi(2)).sum::<f64>().sqrt();
        let range = opts.range.unwrap_or(0.2 * diagonal).max(1e-9);
        let checker = Checker::new(problem, opts.step, opts.budget.clone());
        Ok(Setup { began, bounds, range, checker, rng: ChaCha8Rng::seed_from_u64(opts.seed) })
    }

    /// A uniform sample of the box.
    fn sample(&mut self) -> Vec<f64> {
        self.bounds.iter().map(|(lo, hi)| self.rng.random_range(*lo..=*hi)).collect()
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

/// RRT-Connect (Kuffner and LaValle 2000): a tree from the start and one from the goal; each sample extends
/// one tree towards it and the other connects greedily to the new node; the trees swap roles every
/// iteration.
pub fn rrt_connect(problem: &Problem, start: &[f64], goal: &[f64], opts: &Options) -> Result<Path, PlanError> {
    let mut setup = Setup::new(problem, start, goal, opts)?;
    let (began, range) = (setup.began, setup.range);
    let checker = &mut setup.checker;
    let (ca, cb) = (checker.clearance(start)?, checker.clearance(goal)?);
    let mut trees = [Tree::new(start.to_vec(), ca), Tree::new(goal.to_vec(), cb)];
    // the start tree is trees[0]; `swapped` says which tree extends this iteration
    let mut swapped = false;
    // a direct edge first
    if checker.edge(start, goal, ca)? {
        return Ok(Path {
            waypoints: vec![start.to_vec(), goal.to_vec()],
            iterations: 0,
            checks: checker.checks,
            nodes: 2,
            time: began.elapsed(),
        });
    }
    for iteration in 1..=opts.max_iterations {
        if setup.out_of_time(opts) {
            return Err(setup.not_found(iteration - 1, true));
        }
        let sample = setup.sample();
        let checker = &mut setup.checker;
        let (a, b) = if swapped { (1, 0) } else { (0, 1) };
        let grown = match extend(&mut trees[a], &sample, range, checker)? {
            Grow::Trapped => None,
            Grow::Advanced(i) | Grow::Reached(i) => Some(i),
        };
        if let Some(new) = grown {
            let target = trees[a].nodes[new].clone();
            // connect: the other tree steps towards the new node until it reaches it or is trapped
            loop {
                match extend(&mut trees[b], &target, range, checker)? {
                    Grow::Advanced(_) => continue,
                    Grow::Trapped => break,
                    Grow::Reached(j) => {
                        let mut from_a = trees[a].path_to_root(new);
                        let mut from_b = trees[b].path_to_root(j);
                        from_b.remove(0); // the meeting node, once
                        let mut waypoints = if a == 0 {
                            from_a.reverse();
                            from_a.extend(from_b);
                            from_a
                        } else {
                            from_b.reverse();
                            from_b.extend(from_a);
                            from_b
                        };
                        waypoints.dedup();
                        let nodes = trees[0].nodes.len() + trees[1].nodes.len();
                        return Ok(Path {
                            waypoints,
                            iterations: iteration,
                            checks: checker.checks,
                            nodes,
                            time: began.elapsed(),
                        });
                    }
                }
            }
        }
        swapped = !swapped;
    }
    Err(setup.not_found(opts.max_iterations, false))
}

/// RRT (LaValle 1998): one tree from the start, grown towards random samples (the goal itself one sample in
/// twenty), until a new node sees the goal over a free edge no longer than the range.
pub fn rrt(problem: &Problem, start: &[f64], goal: &[f64], opts: &Options) -> Result<Path, PlanError> {
    let mut setup = Setup::new(problem, start, goal, opts)?;
    let (began, range) = (setup.began, setup.range);
    let c0 = setup.checker.clearance(start)?;
    let mut tree = Tree::new(start.to_vec(), c0);
    for iteration in 1..=opts.max_iterations {
        if setup.out_of_time(opts) {
            return Err(setup.not_found(iteration - 1, true));
        }
        let sample = if setup.rng.random_range(0.0..1.0) < 0.05 { goal.to_vec() } else { setup.sample() };
        let checker = &mut setup.checker;
        let new = match extend(&mut tree, &sample, range, checker)? {
            Grow::Trapped => continue,
            Grow::Advanced(i) | Grow::Reached(i) => i,
        };
        let at = tree.nodes[new].clone();
        if distance(&at, goal) <= range && (at == goal || checker.edge(&at, goal, tree.clearance[new])?) {
            let mut waypoints = tree.path_to_root(new);
            waypoints.reverse();
            if waypoints.last().map(Vec::as_slice) != Some(goal) {
                waypoints.push(goal.to_vec());
            }
            return Ok(Path {
                waypoints,
                iterations: iteration,
                checks: checker.checks,
                nodes: tree.nodes.len(),
                time: began.elapsed(),
            });
        }
    }
    Err(setup.not_found(opts.max_iterations, false))
}

/// The default number of samples of RRT*, which uses all of them (it improves its path until they are
/// spent).
pub const RRT_STAR_ITERATIONS: usize = 2_000;

/// RRT* (Karaman and Frazzoli 2011): RRT whose new node takes, among the nodes within a shrinking radius
/// r = min(range, γ (ln n / n)^(1/d)), the parent that gives it the shortest path from the start, and then
/// rewires those neighbours through itself where that shortens theirs. It spends every sample (or the time)
/// and returns the shortest path to the goal found; with the same seed, more samples never give a longer
/// path. γ is chosen so that r equals the range at 100 nodes.
pub fn rrt_star(problem: &Problem, start: &[f64], goal: &[f64], opts: &Options) -> Result<Path, PlanError> {
    let mut setup = Setup::new(problem, start, goal, opts)?;
    let (began, range) = (setup.began, setup.range);
    let dim = start.len().max(1) as f64;
    let gamma = range * (100.0 / 100f64.ln()).powf(1.0 / dim);
    let c0 = setup.checker.clearance(start)?;
    if setup.checker.edge(start, goal, c0)? {
        return Ok(Path {
            waypoints: vec![start.to_vec(), goal.to_vec()],
            iterations: 0,
            checks: setup.checker.checks,
            nodes: 2,
            time: began.elapsed(),
        });
    }
    let mut tree = Tree::new(start.to_vec(), c0);
    let mut cost = vec![0.0f64];
    let mut children: Vec<Vec<usize>> = vec![Vec::new()];
    // nodes joined to the goal by a checked free edge
    let mut at_goal: Vec<usize> = Vec::new();
    let mut drawn = 0;
    for iteration in 1..=opts.max_iterations {
        if setup.out_of_time(opts) {
            break;
        }
        drawn = iteration;
        let sample = if setup.rng.random_range(0.0..1.0) < 0.05 { goal.to_vec() } else { setup.sample() };
        let checker = &mut setup.checker;
        let nearest = tree.nearest(&sample);
        let from = &tree.nodes[nearest];
        let d = distance(from, &sample);
        let new: Vec<f64> =
            if d <= range { sample } else { from.iter().zip(&sample).map(|(a, b)| a + (b - a) * range / d).collect() };
        if !checker.edge(&tree.nodes[nearest].clone(), &new, tree.clearance[nearest])? {
            continue;
        }
        let n = tree.nodes.len() as f64 + 1.0;
        let radius = range.min(gamma * (n.ln() / n).powf(1.0 / dim));
        let mut near: Vec<(f64, usize)> = tree
            .nodes
            .iter()
            .enumerate()
            .filter_map(|(i, q)| {
                let d = distance(q, &new);
                (d <= radius || i == nearest).then(|| (cost[i] + d, i))
            })
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        // the cheapest neighbour with a free edge is the parent (the nearest one is known to be free)
        let mut parent = (cost[nearest] + distance(&tree.nodes[nearest], &new), nearest);
        for &(c, i) in &near {
            if c >= parent.0 {
                break;
            }
            if checker.edge(&tree.nodes[i].clone(), &new, tree.clearance[i])? {
                parent = (c, i);
                break;
            }
        }
        let clearance = checker.clearance(&new)?;
        let id = tree.nodes.len();
        tree.nodes.push(new.clone());
        tree.parent.push(parent.1);
        tree.clearance.push(clearance);
        cost.push(parent.0);
        children.push(Vec::new());
        children[parent.1].push(id);
        // rewire the neighbours through the new node where that is shorter
        for &(_, i) in &near {
            if i == parent.1 {
                continue;
            }
            let via = cost[id] + distance(&new, &tree.nodes[i]);
            if via + 1e-12 < cost[i] && checker.edge(&new, &tree.nodes[i].clone(), clearance)? {
                let old = tree.parent[i];
                children[old].retain(|&c| c != i);
                children[id].push(i);
                tree.parent[i] = id;
                let delta = cost[i] - via;
                // the subtree of i gets shorter by the same amount
                let mut stack = vec![i];
                while let Some(k) = stack.pop() {
                    cost[k] -= delta;
                    stack.extend(children[k].iter().copied());
                }
            }
        }
        let to_goal = distance(&new, goal);
        if to_goal <= range && (new.as_slice() == goal || checker.edge(&new, goal, clearance)?) {
            at_goal.push(id);
        }
    }
    let best =
        at_goal.iter().map(|&i| (cost[i] + distance(&tree.nodes[i], goal), i)).min_by(|a, b| a.0.total_cmp(&b.0));
    let Some((_, end)) = best else {
        return Err(setup.not_found(drawn, setup.out_of_time(opts)));
    };
    let mut waypoints = tree.path_to_root(end);
    waypoints.reverse();
    if waypoints.last().map(Vec::as_slice) != Some(goal) {
        waypoints.push(goal.to_vec());
    }
    Ok(Path {
        waypoints,
        iterations: drawn,
        checks: setup.checker.checks,
        nodes: tree.nodes.len(),
        time: began.elapsed(),
    })
}

/// A probabilistic roadmap (Kavraki et al. 1996): free configurations joined to their nearest neighbours by
/// free straight edges, built once and queried for many start–goal pairs.
#[derive(Clone, Debug)]
pub struct Roadmap {
    /// The configurations.
    pub nodes: Vec<Vec<f64>>,
    /// Their clearances.
    pub clearance: Vec<f64>,
    /// For each node, its neighbours and the lengths of the edges to them (both directions listed).
    pub edges: Vec<Vec<(usize, f64)>>,
    /// Samples drawn to build it (free and not).
    pub samples: usize,
    /// Collision checks spent building it.
    pub checks: usize,
    /// The neighbours each node tried to join.
    pub k: usize,
    /// The joint step of its edge checks.
    pub step: f64,
    /// Wall time of the build.
    pub time: Duration,
}

impl Roadmap {
    /// The number of (undirected) edges.
    pub fn edge_count(&self) -> usize {
        self.edges.iter().map(Vec::len).sum::<usize>() / 2
    }
}

/// The `k` nearest of `nodes` to `q` (closest first), optionally leaving one index out.
fn k_nearest(nodes: &[Vec<f64>], q: &[f64], k: usize, skip: Option<usize>) -> Vec<(f64, usize)> {
    let mut d: Vec<(f64, usize)> =
        nodes.iter().enumerate().filter(|(i, _)| Some(*i) != skip).map(|(i, n)| (distance(n, q), i)).collect();
    let k = k.min(d.len());
    if k == 0 {
        return Vec::new();
    }
    d.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0));
    d.truncate(k);
    d.sort_by(|a, b| a.0.total_cmp(&b.0));
    d
}

/// Builds a roadmap of `samples` free configurations (uniform in the sampling box; at most 20 draws per
/// node), each joined to its `k` nearest neighbours where the straight edge is free.
pub fn prm_build(problem: &Problem, samples: usize, k: usize, opts: &Options) -> Result<Roadmap, PlanError> {
    let began = Instant::now();
    let bounds = bounds(problem.robot)?;
    let mut checker = Checker::new(problem, opts.step, opts.budget.clone());
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let (mut nodes, mut clearance) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
    let mut drawn = 0;
    while nodes.len() < samples && drawn < samples.saturating_mul(20) {
        if opts.time.is_some_and(|t| began.elapsed() > t) {
            break;
        }
        drawn += 1;
        let q: Vec<f64> = bounds.iter().map(|(lo, hi)| rng.random_range(*lo..=*hi)).collect();
        let c = checker.clearance(&q)?;
        if c > 0.0 {
            nodes.push(q);
            clearance.push(c);
        }
    }
    let mut edges: Vec<Vec<(usize, f64)>> = vec![Vec::new(); nodes.len()];
    for i in 0..nodes.len() {
        for (d, j) in k_nearest(&nodes, &nodes[i], k, Some(i)) {
            if edges[i].iter().any(|&(m, _)| m == j) {
                continue; // tried from the other end
            }
            if checker.edge(&nodes[i], &nodes[j], clearance[i])? {
                edges[i].push((j, d));
                edges[j].push((i, d));
            }
        }
    }
    Ok(Roadmap {
        nodes,
        clearance,
        edges,
        samples: drawn,
        checks: checker.checks,
        k,
        step: opts.step,
        time: began.elapsed(),
    })
}

/// A path through a roadmap: start and goal joined to their nearest nodes over free edges, then A* (with
/// the straight-line distance as its admissible heuristic) over the roadmap's edges. The roadmap is not
/// changed, so it serves any number of queries.
pub fn prm_query(
    problem: &Problem,
    map: &Roadmap,
    start: &[f64],
    goal: &[f64],
    opts: &Options,
) -> Result<Path, PlanError> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    let began = Instant::now();
    let bounds = bounds(problem.robot)?;
    check_end(problem, start, false, &bounds)?;
    check_end(problem, goal, true, &bounds)?;
    let mut checker = Checker::new(problem, map.step, opts.budget.clone());
    let (cs, cg) = (checker.clearance(start)?, checker.clearance(goal)?);
    if checker.edge(start, goal, cs)? {
        return Ok(Path {
            waypoints: vec![start.to_vec(), goal.to_vec()],
            iterations: 0,
            checks: checker.checks,
            nodes: map.nodes.len(),
            time: began.elapsed(),
        });
    }
    // the free edges from an end to its nearest roadmap nodes
    let attach = |q: &[f64], c: f64, checker: &mut Checker| -> Result<Vec<(usize, f64)>, PlanError> {
        let mut out = Vec::new();
        for (d, j) in k_nearest(&map.nodes, q, map.k.max(10), None) {
            if checker.edge(q, &map.nodes[j], c)? {
                out.push((j, d));
            }
        }
        Ok(out)
    };
    let from_start = attach(start, cs, &mut checker)?;
    let to_goal = attach(goal, cg, &mut checker)?;
    let n = map.nodes.len();
    // node n is the start, n + 1 the goal
    let (s, g) = (n, n + 1);
    let pos = |i: usize| -> &[f64] {
        if i == s {
            start
        } else if i == g {
            goal
        } else {
            &map.nodes[i]
        }
    };
    let neighbours = |i: usize| -> Vec<(usize, f64)> {
        if i == s {
            return from_start.clone();
        }
        let mut out = if i < n { map.edges[i].clone() } else { Vec::new() };
        if let Some(&(_, d)) = to_goal.iter().find(|(j, _)| *j == i) {
            out.push((g, d));
        }
        out
    };
    let mut best = vec![f64::INFINITY; n + 2];
    let mut came = vec![usize::MAX; n + 2];
    let mut heap = BinaryHeap::new();
    best[s] = 0.0;
    // f64 ordered by its bits (all values ≥ 0)
    heap.push(Reverse((distance(start, goal).to_bits(), s)));
    let mut expanded = 0;
    while let Some(Reverse((_, i))) = heap.pop() {
        if i == g {
            break;
        }
        expanded += 1;
        for (j, w) in neighbours(i) {
            let c = best[i] + w;
            if c < best[j] {
                best[j] = c;
                came[j] = i;
                heap.push(Reverse(((c + distance(pos(j), goal)).to_bits(), j)));
            }
        }
    }
    if !best[g].is_finite() {
        return Err(PlanError::NotFound { iterations: expanded, checks: checker.checks, timed_out: false });
    }
    let mut waypoints = Vec::new();
    let mut i = g;
    while i != usize::MAX {
        waypoints.push(pos(i).to_vec());
        i = came[i];
    }
    waypoints.reverse();
    waypoints.dedup();
    Ok(Path { waypoints, iterations: expanded, checks: checker.checks, nodes: n, time: began.elapsed() })
}

/// The configuration space of a two-joint arm on a grid: which cells are free.
#[derive(Clone, Debug)]
pub struct CSpace {
    /// The sampling box of each joint (its limits, or [−π, π]).
    pub bounds: [(f64, f64); 2],
    /// Cells along joint 1 and joint 2.
    pub cells: [usize; 2],
    /// Whether the configuration at each cell's centre is free, row by row: index `j * cells[0] + i` for
    /// cell i of joint 1 and j of joint 2.
    pub free: Vec<bool>,
}

impl CSpace {
    /// The joint value at the centre of cell `i` along `axis`.
    pub fn centre(&self, axis: usize, i: usize) -> f64 {
        let (lo, hi) = self.bounds[axis];
        lo + (i as f64 + 0.5) * (hi - lo) / self.cells[axis] as f64
    }

    /// The share of free cells.
    pub fn free_fraction(&self) -> f64 {
        self.free.iter().filter(|f| **f).count() as f64 / self.free.len().max(1) as f64
    }
}

/// C_free and C_obs of a two-joint arm: the clearance at the centre of every cell of a grid of cells of at
/// most `resolution` (rad or m) per joint over the sampling box.
pub fn cspace(problem: &Problem, resolution: f64, budget: &Budget) -> Result<CSpace, PlanError> {
    let b = bounds(problem.robot)?;
    let [b1, b2] = b.as_slice() else {
        return Err(PlanError::Size { expected: 2 });
    };
    let count = |(lo, hi): (f64, f64)| (((hi - lo) / resolution).ceil() as usize).clamp(1, 4000);
    let cells = [count(*b1), count(*b2)];
    let scene = collision::Scene::new(problem.world);
    let mut grid = CSpace { bounds: [*b1, *b2], cells, free: Vec::with_capacity(cells[0] * cells[1]) };
    for j in 0..cells[1] {
        budget.spend(cells[0] as u64).map_err(PlanError::Stopped)?;
        for i in 0..cells[0] {
            let q = [grid.centre(0, i), grid.centre(1, j)];
            let c = scene.clearance(problem.robot, problem.radius, &q).map_err(PlanError::Collision)?;
            grid.free.push(c > 0.0);
        }
    }
    Ok(grid)
}

/// Shortcutting: `iterations` times, two random points of the path (on its edges) joined directly when the
/// straight edge between them is free. The length never grows; the ends stay.
pub fn smooth(
    problem: &Problem,
    path: &Path,
    iterations: usize,
    seed: u64,
    step: f64,
    budget: &Budget,
) -> Result<Path, PlanError> {
    let began = Instant::now();
    let mut checker = Checker::new(problem, step, budget.clone());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut w = path.waypoints.clone();
    for _ in 0..iterations {
        if w.len() < 3 {
            break;
        }
        let (i, j) = (rng.random_range(0..w.len() - 1), rng.random_range(0..w.len() - 1));
        let (i, j) = (i.min(j), i.max(j));
        if j <= i + 1 {
            continue;
        }
        let (s, t) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        let on = |k: usize, u: f64| -> Vec<f64> { w[k].iter().zip(&w[k + 1]).map(|(a, b)| a + u * (b - a)).collect() };
        let (a, b) = (on(i, s), on(j, t));
        let old = distance(&a, &w[i + 1])
            + w[i + 1..=j].windows(2).map(|p| distance(&p[0], &p[1])).sum::<f64>()
            + distance(&w[j], &b);
        if distance(&a, &b) >= old - 1e-12 {
            continue;
        }
        let da = checker.clearance(&a)?;
        if da > 0.0 && checker.edge(&a, &b, da)? {
            let mut next = w[..=i].to_vec();
            next.push(a);
            next.push(b);
            next.extend_from_slice(&w[j + 1..]);
            next.dedup();
            w = next;
        }
    }
    Ok(Path {
        waypoints: w,
        iterations: path.iterations,
        checks: path.checks + checker.checks,
        nodes: path.nodes,
        time: path.time + began.elapsed(),
    })
}
