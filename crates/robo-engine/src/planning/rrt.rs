//! The tree planners: RRT, RRT-Connect and RRT*.

use super::nn::Index;
use super::{distance, Checker, Clearances, Graph, Options, Path, PlanError, Problem, Sampler, Setup};
use rand::RngExt;

/// A tree of free configurations with a nearest-neighbour index over them, stored flat (a node costs no
/// allocation).
pub(super) struct Tree {
    /// The nodes (kept by the index).
    index: Index,
    pub parent: Vec<usize>,
    /// The clearances of node i at `clearances[i * bodies..(i + 1) * bodies]`.
    clearances: Vec<f64>,
    bodies: usize,
    /// The dynamic-domain radius of each node (infinite: unbounded).
    domain: Vec<f64>,
}

impl Tree {
    pub fn new(root: &[f64], clearance: &[f64]) -> Self {
        let mut index = Index::new(root.len());
        index.add(root);
        // room for the nodes of a quick plan
        let (mut parent, mut domain) = (Vec::with_capacity(64), Vec::with_capacity(64));
        parent.push(usize::MAX);
        domain.push(f64::INFINITY);
        let mut clearances = Vec::with_capacity(64 * clearance.len());
        clearances.extend_from_slice(clearance);
        Tree { index, parent, clearances, bodies: clearance.len(), domain }
    }

    pub fn push(&mut self, q: &[f64], parent: usize, clearance: &[f64]) -> usize {
        debug_assert_eq!(clearance.len(), self.bodies);
        self.index.add(q);
        self.parent.push(parent);
        self.clearances.extend_from_slice(clearance);
        self.domain.push(f64::INFINITY);
        self.parent.len() - 1
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Node i.
    pub fn node(&self, i: usize) -> &[f64] {
        self.index.point(i)
    }

    /// The clearances of node i.
    pub fn clearance(&self, i: usize) -> &[f64] {
        &self.clearances[i * self.bodies..(i + 1) * self.bodies]
    }

    pub fn nearest(&self, q: &[f64]) -> usize {
        self.index.nearest(q)
    }

    pub fn path_to_root(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        while i != usize::MAX {
            out.push(self.node(i).to_vec());
            i = self.parent[i];
        }
        out
    }

    /// The tree as a graph, its node indices after those already in it (a second tree after a first).
    pub fn append_to(self, graph: &mut Graph) {
        let offset = graph.nodes.len();
        graph.edges.extend(
            self.parent.iter().enumerate().filter(|(_, p)| **p != usize::MAX).map(|(i, p)| (p + offset, i + offset)),
        );
        graph.nodes.extend((0..self.len()).map(|i| self.node(i).to_vec()));
    }
}

/// The path where tree `a`'s node `new` met the other tree's node `j` (the start tree is `trees[0]`), with
/// both trees as its graph.
pub(super) fn joined(trees: [Tree; 2], a: usize, new: usize, j: usize, iterations: usize, setup: &Setup) -> Path {
    let from_a = trees[a].path_to_root(new);
    let mut from_b = trees[1 - a].path_to_root(j);
    from_b.remove(0); // the meeting node, once
    let (mut first, second) = if a == 0 { (from_a, from_b) } else { (from_b, from_a) };
    first.reverse();
    first.extend(second);
    first.dedup();
    let nodes = trees[0].len() + trees[1].len();
    let mut graph = Graph::default();
    let [t0, t1] = trees;
    t0.append_to(&mut graph);
    t1.append_to(&mut graph);
    Path { waypoints: first, iterations, checks: setup.checker.checks, nodes, time: setup.began.elapsed(), graph }
}

/// The path from the root of a one-tree planner to its node `end`, then to the goal when `end` is not it.
fn to_goal(tree: Tree, end: usize, goal: &[f64], iterations: usize, setup: &Setup) -> Path {
    let mut waypoints = tree.path_to_root(end);
    waypoints.reverse();
    let reached = waypoints.last().map(Vec::as_slice) == Some(goal);
    if !reached {
        waypoints.push(goal.to_vec());
    }
    let nodes = tree.len();
    let mut graph = Graph::default();
    tree.append_to(&mut graph);
    if !reached {
        graph.nodes.push(goal.to_vec());
        graph.edges.push((end, graph.nodes.len() - 1));
    }
    Path { waypoints, iterations, checks: setup.checker.checks, nodes, time: setup.began.elapsed(), graph }
}

enum Grow {
    /// blocked (or the sample was outside the nearest node's dynamic domain)
    Trapped,
    Advanced(usize),
    Reached(usize),
}

/// Grows `tree` from its node nearest `target` towards it by at most `range` (the new node is built in
/// `to`). With a dynamic domain, a target outside the nearest node's domain is skipped, and a blocked node's
/// domain shrinks to `radius`.
fn extend(
    tree: &mut Tree,
    target: &[f64],
    range: f64,
    checker: &mut Checker,
    sampler: Sampler,
    to: &mut Vec<f64>,
) -> Result<Grow, PlanError> {
    let near = tree.nearest(target);
    let from = tree.node(near);
    let d = distance(from, target);
    if d > tree.domain[near] {
        return Ok(Grow::Trapped);
    }
    let reached = d <= range;
    to.clear();
    if reached {
        to.extend_from_slice(target);
    } else {
        to.extend(from.iter().zip(target).map(|(a, b)| a + (b - a) * range / d));
    }
    if !checker.reach(from, tree.clearance(near), to)? {
        if let Sampler::DynamicDomain { radius } = sampler {
            tree.domain[near] = radius;
        }
        return Ok(Grow::Trapped);
    }
    // a node whose domain was bounded and that grows again widens it (Yershova et al.'s adaptive variant)
    if tree.domain[near].is_finite() {
        tree.domain[near] *= 1.1;
    }
    let i = tree.push(to, near, checker.found());
    Ok(if reached { Grow::Reached(i) } else { Grow::Advanced(i) })
}

/// The first clearances of a planner: of the start (free, checked by the setup).
fn clearances(checker: &mut Checker, q: &[f64]) -> Result<Clearances, PlanError> {
    // the setup proved q free; a checker that disagrees (a touching contact) stops the plan
    checker.clearances(q)?.ok_or(PlanError::NotFound { iterations: 0, checks: checker.checks, timed_out: false })
}

fn direct(setup: &Setup, start: &[f64], goal: &[f64]) -> Path {
    Path {
        waypoints: vec![start.to_vec(), goal.to_vec()],
        iterations: 0,
        checks: setup.checker.checks,
        nodes: 2,
        time: setup.began.elapsed(),
        graph: Graph { nodes: vec![start.to_vec(), goal.to_vec()], edges: vec![(0, 1)] },
    }
}

/// RRT-Connect (Kuffner and LaValle 2000): a tree from the start and one from the goal; each sample extends
/// one tree towards it and the other connects greedily to the new node; the trees swap roles every
/// iteration.
pub fn rrt_connect(problem: &Problem, start: &[f64], goal: &[f64], opts: &Options) -> Result<Path, PlanError> {
    let mut setup = Setup::new(problem, start, goal, opts)?;
    let range = setup.range;
    let (ca, cb) = (clearances(&mut setup.checker, start)?, clearances(&mut setup.checker, goal)?);
    // a direct edge first
    if setup.checker.edge(start, &ca, goal, &cb)? {
        return Ok(direct(&setup, start, goal));
    }
    let mut trees = [Tree::new(start, &ca), Tree::new(goal, &cb)];
    // the start tree is trees[0]; `swapped` says which tree extends this iteration
    let mut swapped = false;
    let (mut sample, mut to, mut target) = (Vec::new(), Vec::new(), Vec::new());
    for iteration in 1..=opts.max_iterations {
        if setup.out_of_time(opts) {
            return Err(setup.not_found(iteration - 1, true));
        }
        setup.sample_into(&mut sample)?;
        let checker = &mut setup.checker;
        let (a, b) = if swapped { (1, 0) } else { (0, 1) };
        let grown = match extend(&mut trees[a], &sample, range, checker, setup.sampler, &mut to)? {
            Grow::Trapped => None,
            Grow::Advanced(i) | Grow::Reached(i) => Some(i),
        };
        if let Some(new) = grown {
            target.clear();
            target.extend_from_slice(trees[a].node(new));
            // connect: the other tree steps towards the new node until it reaches it or is trapped
            loop {
                match extend(&mut trees[b], &target, range, checker, Sampler::Uniform, &mut to)? {
                    Grow::Advanced(_) => continue,
                    Grow::Trapped => break,
                    Grow::Reached(j) => return Ok(joined(trees, a, new, j, iteration, &setup)),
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
    let range = setup.range;
    let (c0, cg) = (clearances(&mut setup.checker, start)?, clearances(&mut setup.checker, goal)?);
    let mut tree = Tree::new(start, &c0);
    let (mut sample, mut to) = (Vec::new(), Vec::new());
    for iteration in 1..=opts.max_iterations {
        if setup.out_of_time(opts) {
            return Err(setup.not_found(iteration - 1, true));
        }
        if setup.rng.random_range(0.0..1.0) < 0.05 {
            sample.clear();
            sample.extend_from_slice(goal);
        } else {
            setup.sample_into(&mut sample)?;
        }
        let checker = &mut setup.checker;
        let new = match extend(&mut tree, &sample, range, checker, setup.sampler, &mut to)? {
            Grow::Trapped => continue,
            Grow::Advanced(i) | Grow::Reached(i) => i,
        };
        let at = tree.node(new);
        if distance(at, goal) <= range && (at == goal || checker.edge(at, tree.clearance(new), goal, &cg)?) {
            return Ok(to_goal(tree, new, goal, iteration, &setup));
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
/// path. With `first`, it stops at the first path. γ is chosen so that r equals the range at 100 nodes.
pub fn rrt_star(problem: &Problem, start: &[f64], goal: &[f64], opts: &Options) -> Result<Path, PlanError> {
    let mut setup = Setup::new(problem, start, goal, opts)?;
    let range = setup.range;
    let dim = start.len().max(1) as f64;
    let gamma = range * (100.0 / 100f64.ln()).powf(1.0 / dim);
    let (c0, cg) = (clearances(&mut setup.checker, start)?, clearances(&mut setup.checker, goal)?);
    if setup.checker.edge(start, &c0, goal, &cg)? {
        return Ok(direct(&setup, start, goal));
    }
    let mut tree = Tree::new(start, &c0);
    let mut cost = vec![0.0f64];
    let mut children: Vec<Vec<usize>> = vec![Vec::new()];
    // nodes joined to the goal by a checked free edge
    let mut at_goal: Vec<usize> = Vec::new();
    let mut drawn = 0;
    for iteration in 1..=opts.max_iterations {
        if setup.out_of_time(opts) || (opts.first && !at_goal.is_empty()) {
            break;
        }
        drawn = iteration;
        let sample = if setup.rng.random_range(0.0..1.0) < 0.05 { goal.to_vec() } else { setup.sample()? };
        let checker = &mut setup.checker;
        let nearest = tree.nearest(&sample);
        let from = tree.node(nearest);
        let d = distance(from, &sample);
        let new: Vec<f64> =
            if d <= range { sample } else { from.iter().zip(&sample).map(|(a, b)| a + (b - a) * range / d).collect() };
        let Some(clearance) = checker.edge_to(from, tree.clearance(nearest), &new)? else {
            continue;
        };
        let n = tree.len() as f64 + 1.0;
        let radius = range.min(gamma * (n.ln() / n).powf(1.0 / dim));
        let mut near: Vec<(f64, usize)> = tree
            .index
            .within(&new, radius)
            .into_iter()
            .filter(|&(_, i)| i != nearest)
            .map(|(d, i)| (cost[i] + d, i))
            .collect();
        near.push((cost[nearest] + distance(tree.node(nearest), &new), nearest));
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        // the cheapest neighbour with a free edge is the parent (the nearest one is known to be free)
        let mut parent = (cost[nearest] + distance(tree.node(nearest), &new), nearest);
        for &(c, i) in &near {
            if c >= parent.0 {
                break;
            }
            if checker.edge(tree.node(i), tree.clearance(i), &new, &clearance)? {
                parent = (c, i);
                break;
            }
        }
        let id = tree.push(&new, parent.1, &clearance);
        cost.push(parent.0);
        children.push(Vec::new());
        children[parent.1].push(id);
        // rewire the neighbours through the new node where that is shorter
        for &(_, i) in &near {
            if i == parent.1 {
                continue;
            }
            let via = cost[id] + distance(tree.node(id), tree.node(i));
            if via + 1e-12 < cost[i]
                && checker.edge(tree.node(id), tree.clearance(id), tree.node(i), tree.clearance(i))?
            {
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
        let at = tree.node(id);
        if distance(at, goal) <= range && (at == goal || checker.edge(at, tree.clearance(id), goal, &cg)?) {
            at_goal.push(id);
        }
    }
    let best = at_goal.iter().map(|&i| (cost[i] + distance(tree.node(i), goal), i)).min_by(|a, b| a.0.total_cmp(&b.0));
    let Some((_, end)) = best else {
        return Err(setup.not_found(drawn, setup.out_of_time(opts)));
    };
    Ok(to_goal(tree, end, goal, drawn, &setup))
}
