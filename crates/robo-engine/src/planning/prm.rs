//! Roadmaps: the probabilistic roadmap (PRM), built once and queried by A*, and the dynamic roadmap (DRM):
//! a roadmap with a voxel map of the workspace, so that obstacles that appear after the build invalidate
//! the edges whose sweep they touch, without a single collision check.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::time::{Duration, Instant};

use super::nn::Index;
use super::{check_end, distance, Checker, Clearances, Graph, Options, Path, PlanError, Problem, Setup};
use crate::collision::{self, Voxel};

/// A probabilistic roadmap (Kavraki et al. 1996): free configurations joined to their nearest neighbours by
/// free straight edges, built once and queried for many start–goal pairs.
#[derive(Clone, Debug)]
pub struct Roadmap {
    /// The configurations.
    pub nodes: Vec<Vec<f64>>,
    /// Their clearances (per body).
    clearance: Vec<Clearances>,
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
    /// The voxel map of a dynamic roadmap.
    pub voxels: Option<VoxelMap>,
}

/// What each roadmap edge sweeps through the workspace.
#[derive(Clone, Debug)]
pub struct VoxelMap {
    /// The voxels' edge length (m).
    pub size: f64,
    /// For each voxel, the edges (as (i, j) with i < j) whose sweep touches it.
    index: HashMap<Voxel, Vec<(u32, u32)>>,
    /// The box of voxels the sweeps fill.
    bounds: ([i32; 3], [i32; 3]),
}

impl VoxelMap {
    /// The number of voxels some edge sweeps.
    pub fn voxel_count(&self) -> usize {
        self.index.len()
    }
}

impl Roadmap {
    /// The number of (undirected) edges.
    pub fn edge_count(&self) -> usize {
        self.edges.iter().map(Vec::len).sum::<usize>() / 2
    }

    /// The roadmap as a graph (each edge once).
    pub fn graph(&self) -> Graph {
        let edges =
            self.edges.iter().enumerate().flat_map(|(i, e)| e.iter().filter(move |x| x.0 > i).map(move |x| (i, x.0)));
        Graph { nodes: self.nodes.clone(), edges: edges.collect() }
    }
}

/// Builds a roadmap of `samples` free configurations (drawn by the options' sampler; at most 20 draws per
/// node), each joined to its `k` nearest neighbours where the straight edge is free.
pub fn prm_build(problem: &Problem, samples: usize, k: usize, opts: &Options) -> Result<Roadmap, PlanError> {
    let mut setup = Setup::open(problem, opts)?;
    let (mut nodes, mut clearance) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
    let mut index = Index::new(setup.bounds.len());
    let mut drawn = 0;
    while nodes.len() < samples && drawn < samples.saturating_mul(20) {
        if setup.out_of_time(opts) {
            break;
        }
        drawn += 1;
        let q = setup.sample()?;
        if let Some(c) = setup.checker.clearances(&q)? {
            index.add(&q);
            nodes.push(q);
            clearance.push(c);
        }
    }
    let checker = &mut setup.checker;
    let mut edges: Vec<Vec<(usize, f64)>> = vec![Vec::new(); nodes.len()];
    for i in 0..nodes.len() {
        // the node itself comes first
        for (d, j) in index.nearest_n(&nodes[i], k + 1) {
            if j == i || edges[i].iter().any(|&(m, _)| m == j) {
                continue; // tried from the other end
            }
            if checker.edge(&nodes[i], &clearance[i], &nodes[j], &clearance[j])? {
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
        time: setup.began.elapsed(),
        voxels: None,
    })
}

/// Builds a dynamic roadmap (Leven and Hutchinson 2002): a roadmap as [`prm_build`] builds it in the
/// problem's world (the static obstacles; often none), and for every edge the voxels of side `voxel` (m)
/// that the robot sweeps along it. States along the edge are taken close enough that no point of the robot
/// moves more than a quarter voxel between them, and a voxel counts as swept when its centre is within half
/// a voxel plus half its diagonal of the robot at one of them, so every voxel holding a point the robot
/// passes through is in the edge's set.
pub fn drm_build(
    problem: &Problem,
    samples: usize,
    k: usize,
    voxel: f64,
    opts: &Options,
) -> Result<Roadmap, PlanError> {
    let mut map = prm_build(problem, samples, k, opts)?;
    let began = Instant::now();
    let checker = Checker::new(problem, opts.step, opts.budget.clone());
    let mut index: HashMap<Voxel, Vec<(u32, u32)>> = HashMap::new();
    let mut swept = Vec::new();
    for (i, edges) in map.edges.iter().enumerate() {
        for &(j, _) in edges.iter().filter(|e| e.0 > i) {
            let (a, b) = (&map.nodes[i], &map.nodes[j]);
            let states = ((checker.motion(a, b) / (0.5 * voxel)).ceil() as usize).max(1);
            opts.budget.spend(states as u64 + 1).map_err(PlanError::Stopped)?;
            swept.clear();
            let mut q = a.clone();
            for s in 0..=states {
                let t = s as f64 / states as f64;
                for (x, (u, v)) in q.iter_mut().zip(a.iter().zip(b)) {
                    *x = u + t * (v - u);
                }
                collision::robot_voxels(problem.robot, problem.radius, &q, voxel, 0.5 * voxel, &mut swept)
                    .map_err(PlanError::Collision)?;
            }
            swept.sort_unstable();
            swept.dedup();
            for v in &swept {
                index.entry(*v).or_default().push((i as u32, j as u32));
            }
        }
    }
    let mut lo = [i32::MAX; 3];
    let mut hi = [i32::MIN; 3];
    for v in index.keys() {
        for a in 0..3 {
            lo[a] = lo[a].min(v[a]);
            hi[a] = hi[a].max(v[a]);
        }
    }
    map.voxels = Some(VoxelMap { size: voxel, index, bounds: (lo, hi) });
    map.time += began.elapsed();
    Ok(map)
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
    query(problem, map, start, goal, opts, &HashSet::new())
}

/// A path through a dynamic roadmap among the obstacles of the problem's world, which may differ from the
/// world it was built in: the edges whose swept voxels come within `margin` (m) of an obstacle are left out
/// (with a margin > 0, the distance-aware variant: the path keeps that clearance along the roadmap), then
/// the query runs as [`prm_query`]'s does. Returns the path and the number of edges left out. A roadmap
/// without a voxel map leaves none out.
pub fn drm_query(
    problem: &Problem,
    map: &Roadmap,
    start: &[f64],
    goal: &[f64],
    margin: f64,
    opts: &Options,
) -> Result<(Path, usize), PlanError> {
    let mut blocked = HashSet::new();
    if let Some(v) = &map.voxels {
        if !v.index.is_empty() {
            for voxel in collision::world_voxels(problem.world, v.size, margin, v.bounds) {
                if let Some(edges) = v.index.get(&voxel) {
                    blocked.extend(edges.iter().map(|&(i, j)| (i as usize, j as usize)));
                }
            }
        }
    }
    let path = query(problem, map, start, goal, opts, &blocked)?;
    Ok((path, blocked.len()))
}

fn query(
    problem: &Problem,
    map: &Roadmap,
    start: &[f64],
    goal: &[f64],
    opts: &Options,
    blocked: &HashSet<(usize, usize)>,
) -> Result<Path, PlanError> {
    let began = Instant::now();
    let bounds = super::bounds(problem.robot)?;
    let mut checker = Checker::new(problem, map.step, opts.budget.clone());
    check_end(&mut checker, start, false, &bounds)?;
    check_end(&mut checker, goal, true, &bounds)?;
    let not_found = |checks| PlanError::NotFound { iterations: 0, checks, timed_out: false };
    let cs = checker.clearances(start)?.ok_or(not_found(checker.checks))?;
    let cg = checker.clearances(goal)?.ok_or(not_found(checker.checks))?;
    let n = map.nodes.len();
    if checker.edge(start, &cs, goal, &cg)? {
        return Ok(Path {
            waypoints: vec![start.to_vec(), goal.to_vec()],
            iterations: 0,
            checks: checker.checks,
            nodes: n,
            time: began.elapsed(),
            graph: map.graph(),
        });
    }
    // the free edges from an end to its nearest roadmap nodes (a scan: one query does not pay for a tree)
    let attach = |q: &[f64], c: &[f64], checker: &mut Checker| -> Result<Vec<(usize, f64)>, PlanError> {
        let mut near: Vec<(f64, usize)> = map.nodes.iter().enumerate().map(|(i, p)| (distance(p, q), i)).collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut out = Vec::new();
        for &(d, j) in near.iter().take(map.k.max(10)) {
            if checker.edge(q, c, &map.nodes[j], &map.clearance[j])? {
                out.push((j, d));
            }
        }
        Ok(out)
    };
    let from_start = attach(start, &cs, &mut checker)?;
    let to_goal = attach(goal, &cg, &mut checker)?;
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
    let free = |i: usize, j: usize| !blocked.contains(&(i.min(j), i.max(j)));
    let neighbours = |i: usize| -> Vec<(usize, f64)> {
        if i == s {
            return from_start.clone();
        }
        let mut out: Vec<(usize, f64)> =
            if i < n { map.edges[i].iter().copied().filter(|&(j, _)| free(i, j)).collect() } else { Vec::new() };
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
    let mut graph = map.graph();
    graph.edges.retain(|&(i, j)| free(i, j));
    Ok(Path { waypoints, iterations: expanded, checks: checker.checks, nodes: n, time: began.elapsed(), graph })
}
