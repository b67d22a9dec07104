//! Planning checked independently of the planner: every edge of every path re-checked by a dense sweep with
//! geometry written here (link segments against circles), on the 6-D problem of
//! shared/reference/peer-benchmarks.json (a planar arm of six 0.25 m links among four discs).

use nalgebra::Vector3;
use robo_engine::collision::{Obstacle, Solid, World};
use robo_engine::model::dh::{robot_from_dh, Convention, DhRow};
use robo_engine::model::{Iso, JointKind, Robot};
use robo_engine::planning::{self, Options, Problem};

const CIRCLES: [(f64, f64, f64); 4] = [
    (0.565685, 0.565685, 0.25),
    (-0.565685, 0.565685, 0.25),
    (0.565685, -0.565685, 0.25),
    (-0.565685, -0.565685, 0.25),
];

fn arm6() -> Robot {
    arm(6)
}

/// The planar arm of `n` links of 0.25 m.
fn arm(n: usize) -> Robot {
    let row = |k: usize| DhRow {
        theta: 0.0,
        d: 0.0,
        a: 0.25,
        alpha: 0.0,
        joint: Some(JointKind::Revolute),
        name: format!("q{k}"),
        limits: None,
        vmax: None,
        amax: None,
    };
    let rows: Vec<DhRow> = (1..=n).map(row).collect();
    robot_from_dh(&format!("arm{n}"), Convention::Standard, &rows, Iso::identity(), Iso::identity()).unwrap()
}

fn world() -> World {
    World {
        obstacles: CIRCLES
            .iter()
            // vertical capsules: in the arm's plane z = 0 each is the disc of the problem
            .map(|&(x, y, r)| Obstacle {
                solid: Solid::Capsule { radius: r, height: 1.0 },
                pose: Iso::translation(x, y, 0.0),
            })
            .collect(),
    }
}

/// The joint positions of the planar arm at q, written here.
fn points(q: &[f64]) -> Vec<(f64, f64)> {
    let (mut x, mut y, mut a) = (0.0, 0.0, 0.0);
    let mut out = vec![(x, y)];
    for qi in q {
        a += qi;
        x += 0.25 * a.cos();
        y += 0.25 * a.sin();
        out.push((x, y));
    }
    out
}

/// Whether a link segment meets a disc.
fn free(q: &[f64]) -> bool {
    let p = points(q);
    p.windows(2).all(|s| {
        CIRCLES.iter().all(|&(cx, cy, r)| {
            let (a, b) = (Vector3::new(s[0].0, s[0].1, 0.0), Vector3::new(s[1].0, s[1].1, 0.0));
            let c = Vector3::new(cx, cy, 0.0);
            let ab = b - a;
            let t = ((c - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            (a + ab * t - c).norm() > r
        })
    })
}

#[test]
fn rrt_connect_solves_the_6d_problem_on_every_seed_with_edges_free_everywhere() {
    let (robot, world) = (arm6(), world());
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let (start, goal) = ([0.0; 6], [3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let mut checks = Vec::new();
    // 12 seeds here (a debug build is slow); the benchmark runs 50
    for seed in 0..12 {
        let opts = Options { seed, range: Some(3.078119592388474), step: 3f64.to_radians(), ..Options::default() };
        let path =
            planning::rrt_connect(&problem, &start, &goal, &opts).unwrap_or_else(|e| panic!("seed {seed}: {e:?}"));
        assert_eq!(path.waypoints.first().unwrap(), &start.to_vec());
        assert_eq!(path.waypoints.last().unwrap(), &goal.to_vec());
        assert_free(&path, &format!("seed {seed}"));
        // the same seed gives the same path
        if seed < 3 {
            assert_eq!(planning::rrt_connect(&problem, &start, &goal, &opts).unwrap().waypoints, path.waypoints);
        }
        // smoothing keeps the ends, never lengthens, and stays free
        let smooth = planning::smooth(&problem, &path, 50, seed, 3f64.to_radians(), &Default::default()).unwrap();
        assert!(smooth.length() <= path.length() + 1e-12);
        assert_eq!(
            (smooth.waypoints.first(), smooth.waypoints.last()),
            (path.waypoints.first(), path.waypoints.last())
        );
        assert_free(&smooth, &format!("seed {seed}, smoothed"));
        checks.push(path.checks);
    }
    checks.sort();
    eprintln!("median collision checks: {}", checks[checks.len() / 2]);
}

/// Every edge of a path free by a dense sweep (0.05° in the largest joint) with the geometry written here.
fn assert_free(path: &planning::Path, what: &str) {
    for w in path.waypoints.windows(2) {
        let biggest = w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let n = ((biggest / 0.05f64.to_radians()).ceil() as usize).max(1);
        for k in 0..=n {
            let s = k as f64 / n as f64;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
            assert!(free(&q), "{what}: the edge is blocked at {q:?}");
        }
    }
}

#[test]
fn rrt_solves_the_6d_problem_too() {
    let (robot, world) = (arm6(), world());
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let (start, goal) = ([0.0; 6], [3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    for seed in 0..3 {
        let opts = Options { seed, range: Some(1.0), step: 3f64.to_radians(), ..Options::default() };
        let path = planning::rrt(&problem, &start, &goal, &opts).unwrap_or_else(|e| panic!("seed {seed}: {e:?}"));
        assert_eq!(
            (path.waypoints.first().unwrap(), path.waypoints.last().unwrap()),
            (&start.to_vec(), &goal.to_vec())
        );
        assert_free(&path, &format!("rrt seed {seed}"));
        assert_eq!(planning::rrt(&problem, &start, &goal, &opts).unwrap().waypoints, path.waypoints, "same seed");
    }
}

#[test]
fn blocked_ends_and_exhausted_budgets_are_errors_that_say_which() {
    let (robot, world) = (arm6(), world());
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    // q1 = 45° lays the arm through the disc at (0.57, 0.57)
    let blocked = [45f64.to_radians(), 0.0, 0.0, 0.0, 0.0, 0.0];
    match planning::rrt_connect(&problem, &blocked, &[3.0, 0.0, 0.0, 0.0, 0.0, 0.0], &Options::default()) {
        Err(planning::PlanError::InCollision { goal: false, nearest }) => assert_eq!(nearest.obstacle, 0),
        other => panic!("{other:?}"),
    }
    match planning::rrt_connect(&problem, &[0.0; 6], &blocked, &Options::default()) {
        Err(planning::PlanError::InCollision { goal: true, .. }) => {}
        other => panic!("{other:?}"),
    }
    let tight = Options { max_iterations: 1, ..Options::default() };
    assert!(matches!(
        planning::rrt_connect(&problem, &[0.0; 6], &[3.0, 0.0, 0.0, 0.0, 0.0, 0.0], &tight),
        Err(planning::PlanError::NotFound { timed_out: false, .. })
    ));
}

#[test]
fn rrt_star_paths_are_free_and_never_longer_with_more_samples() {
    let (robot, world) = (arm(4), world());
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let (start, goal) = ([0.0; 4], [3.0, 0.0, 0.0, 0.0]);
    let length = |p: &planning::Path| {
        p.waypoints
            .windows(2)
            .map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt())
            .sum::<f64>()
    };
    for seed in 0..2 {
        let run = |n: usize| {
            let opts = Options { seed, max_iterations: n, step: 3f64.to_radians(), ..Options::default() };
            planning::rrt_star(&problem, &start, &goal, &opts).unwrap_or_else(|e| panic!("seed {seed}, {n}: {e:?}"))
        };
        let costs: Vec<f64> = [400, 800, 1600]
            .iter()
            .map(|&n| {
                let p = run(n);
                assert_free(&p, &format!("rrt* seed {seed}, {n} samples"));
                assert_eq!(
                    (p.waypoints.first().unwrap().as_slice(), p.waypoints.last().unwrap().as_slice()),
                    (&start[..], &goal[..])
                );
                length(&p)
            })
            .collect();
        assert!(costs[1] <= costs[0] + 1e-12 && costs[2] <= costs[1] + 1e-12, "seed {seed}: {costs:?}");
        assert_eq!(run(400).waypoints, run(400).waypoints, "the same seed, the same path");
        // and no longer than the first path RRT-Connect finds on the same problem
        let opts = Options { seed, step: 3f64.to_radians(), ..Options::default() };
        let connect = planning::rrt_connect(&problem, &start, &goal, &opts).unwrap();
        assert!(
            costs[2] <= length(&connect) + 1e-9,
            "seed {seed}: rrt* {} vs rrt-connect {}",
            costs[2],
            length(&connect)
        );
        // the straight line (3 rad) is blocked; the path cannot be shorter than it
        assert!(costs[2] >= 3.0);
    }
}

#[test]
fn prm_roadmaps_answer_many_queries_with_free_shortest_paths() {
    let (robot, world) = (arm(4), world());
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let opts = Options { seed: 5, step: 3f64.to_radians(), ..Options::default() };
    let map = planning::prm_build(&problem, 400, 10, &opts).unwrap();
    assert_eq!(map.nodes.len(), 400);
    assert!(map.nodes.iter().all(|q| free(q)), "every node is free");
    let edges = map.edge_count();
    // Dijkstra over the roadmap's own edges, written here
    let dijkstra = |from: usize, to: usize| -> f64 {
        let mut best = vec![f64::INFINITY; map.nodes.len()];
        let mut done = vec![false; map.nodes.len()];
        best[from] = 0.0;
        while let Some(i) =
            (0..best.len()).filter(|&i| !done[i] && best[i].is_finite()).min_by(|&a, &b| best[a].total_cmp(&best[b]))
        {
            done[i] = true;
            for &(j, w) in &map.edges[i] {
                best[j] = best[j].min(best[i] + w);
            }
        }
        best[to]
    };
    let length = |p: &planning::Path| {
        p.waypoints
            .windows(2)
            .map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt())
            .sum::<f64>()
    };
    let mut compared = 0;
    for (i, j) in [(0, 1), (2, 3), (10, 200), (57, 311), (120, 399), (7, 8)] {
        let (start, goal) = (map.nodes[i].clone(), map.nodes[j].clone());
        let path = match planning::prm_query(&problem, &map, &start, &goal, &opts) {
            Ok(p) => p,
            Err(planning::PlanError::NotFound { .. }) => {
                assert!(dijkstra(i, j).is_infinite(), "A* missed a connection the roadmap has");
                continue;
            }
            Err(e) => panic!("{e:?}"),
        };
        assert_free(&path, &format!("prm {i} → {j}"));
        assert_eq!((path.waypoints.first().unwrap(), path.waypoints.last().unwrap()), (&start, &goal));
        if path.waypoints.len() > 2 {
            // A* with an admissible heuristic finds the shortest path of the graph
            assert!(
                (length(&path) - dijkstra(i, j)).abs() < 1e-9,
                "{i} → {j}: {} vs {}",
                length(&path),
                dijkstra(i, j)
            );
            compared += 1;
        }
    }
    assert!(compared >= 3);
    assert_eq!(map.edge_count(), edges, "queries do not change the roadmap");
}

/// The C-space grid of a two-link arm against the test's own segment–disc geometry at every cell centre.
#[test]
fn cspace_cells_agree_with_an_independent_check() {
    let robot = arm(2);
    let discs = [(0.35, 0.1, 0.06), (-0.2, 0.3, 0.08)];
    let world = World {
        obstacles: discs
            .iter()
            .map(|&(x, y, r)| Obstacle {
                solid: Solid::Capsule { radius: r, height: 1.0 },
                pose: Iso::translation(x, y, 0.0),
            })
            .collect(),
    };
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    // 3°: rows of 120 cells, four to a SIMD batch; 8°: rows of 45, the last batch of a row one cell
    for (degrees, cells) in [(3.0, 120), (8.0, 45)] {
        let grid = planning::cspace(&problem, f64::to_radians(degrees), &Default::default()).unwrap();
        assert_eq!(grid.cells, [cells, cells]);
        cspace_agrees(&grid, &discs);
    }
}

fn cspace_agrees(grid: &planning::CSpace, discs: &[(f64, f64, f64)]) {
    let mut disagree = 0;
    for j in 0..grid.cells[1] {
        for i in 0..grid.cells[0] {
            let q = [grid.centre(0, i), grid.centre(1, j)];
            let p = points(&q);
            // the smallest clearance of the two links to the discs, computed here
            let clearance = p
                .windows(2)
                .flat_map(|s| {
                    discs.iter().map(move |&(cx, cy, r)| {
                        let (a, b) = (Vector3::new(s[0].0, s[0].1, 0.0), Vector3::new(s[1].0, s[1].1, 0.0));
                        let c = Vector3::new(cx, cy, 0.0);
                        let ab = b - a;
                        let t = ((c - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
                        (a + ab * t - c).norm() - r
                    })
                })
                .fold(f64::INFINITY, f64::min);
            if clearance.abs() > 1e-9 && (clearance > 0.0) != grid.free[j * grid.cells[0] + i] {
                disagree += 1;
            }
        }
    }
    assert_eq!(disagree, 0);
    let f = grid.free_fraction();
    assert!(f > 0.5 && f < 0.99, "both discs are in reach: {f}");
}

// ---------------------------------------------------------------------------------------------------
// The 2-D peer problem: a point in [0, 1]² among three discs and two boxes, as a robot of two prismatic
// joints (x, then y) whose only collision shape is a sphere of radius 0 at its tool.

const DISCS_2D: [(f64, f64, f64); 3] = [(0.5, 0.5, 0.15), (0.25, 0.72, 0.1), (0.75, 0.28, 0.1)];
const BOXES_2D: [(f64, f64, f64, f64); 2] = [(0.2, 0.15, 0.4, 0.35), (0.6, 0.62, 0.8, 0.82)];

fn point_robot() -> Robot {
    use robo_engine::model::chain::Joint;
    use robo_engine::model::link::{Collision, Link, Shape};
    let joint = |name: &str, axis: Vector3<f64>| Joint {
        name: name.into(),
        kind: JointKind::Prismatic,
        pre: Iso::identity(),
        axis: nalgebra::Unit::new_normalize(axis),
        post: Iso::identity(),
        offset: 0.0,
        limits: Some((0.0, 1.0)),
        vmax: None,
        amax: None,
    };
    let joints = vec![joint("x", Vector3::x()), joint("y", Vector3::y())];
    let point = Link {
        collision: vec![Collision { origin: Iso::identity(), shape: Shape::Sphere { radius: 0.0 } }],
        ..Link::default()
    };
    Robot::new("point", joints, Iso::identity(), Iso::identity()).unwrap().with_links(vec![
        Link::default(),
        Link::default(),
        point,
    ])
}

fn world_2d(extra: &[(f64, f64, f64, f64)]) -> World {
    let discs = DISCS_2D.iter().map(|&(x, y, r)| Obstacle {
        solid: Solid::Cylinder { radius: r, height: 1.0 },
        pose: Iso::translation(x, y, 0.0),
    });
    let boxes = BOXES_2D.iter().chain(extra).map(|&(x0, y0, x1, y1)| Obstacle {
        solid: Solid::Box { size: Vector3::new(x1 - x0, y1 - y0, 1.0) },
        pose: Iso::translation((x0 + x1) / 2.0, (y0 + y1) / 2.0, 0.0),
    });
    World { obstacles: discs.chain(boxes).collect() }
}

/// Whether the point is outside every disc and box (and the extra boxes), written here.
fn free_2d(p: &[f64], extra: &[(f64, f64, f64, f64)]) -> bool {
    DISCS_2D.iter().all(|&(x, y, r)| (p[0] - x).hypot(p[1] - y) > r)
        && BOXES_2D.iter().chain(extra).all(|&(x0, y0, x1, y1)| !(p[0] >= x0 && p[0] <= x1 && p[1] >= y0 && p[1] <= y1))
}

/// Every edge free by a dense sweep (steps of 1e-4).
fn assert_free_2d(path: &planning::Path, extra: &[(f64, f64, f64, f64)], what: &str) {
    for w in path.waypoints.windows(2) {
        let n = ((planning_distance(&w[0], &w[1]) / 1e-4).ceil() as usize).max(1);
        for k in 0..=n {
            let s = k as f64 / n as f64;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
            assert!(free_2d(&q, extra), "{what}: the edge is blocked at {q:?}");
        }
    }
}

fn planning_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn rrt_connect_solves_the_2d_problem_on_50_of_50_seeds() {
    let (robot, world) = (point_robot(), world_2d(&[]));
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let (start, goal) = ([0.05, 0.05], [0.95, 0.95]);
    // OMPL's settings: range 0.2 × √2, states 1 % of the extent apart
    for seed in 0..50 {
        let opts = Options { seed, range: Some(0.28284271247461906), step: 0.01 * 2f64.sqrt(), ..Options::default() };
        let path =
            planning::rrt_connect(&problem, &start, &goal, &opts).unwrap_or_else(|e| panic!("seed {seed}: {e:?}"));
        assert_eq!((path.waypoints[0].as_slice(), path.waypoints.last().unwrap().as_slice()), (&start[..], &goal[..]));
        assert_free_2d(&path, &[], &format!("seed {seed}"));
    }
}

#[test]
fn rrt_connect_solves_the_6d_problem_on_50_of_50_seeds_with_dynamic_domains_too() {
    let (robot, world) = (arm6(), world());
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let (start, goal) = ([0.0; 6], [3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let resolution = 0.01 * 6f64.sqrt() * std::f64::consts::TAU;
    for seed in 0..50 {
        let sampler =
            if seed % 2 == 0 { planning::Sampler::Uniform } else { planning::Sampler::DynamicDomain { radius: 6.0 } };
        let opts = Options { seed, step: resolution, sampler, ..Options::default() };
        let path = planning::rrt_connect(&problem, &start, &goal, &opts)
            .unwrap_or_else(|e| panic!("seed {seed}, {sampler:?}: {e:?}"));
        assert_free(&path, &format!("seed {seed}, {sampler:?}"));
    }
}

#[test]
fn rrt_star_stops_at_its_first_path_when_asked() {
    let (robot, world) = (arm6(), world());
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let (start, goal) = ([0.0; 6], [3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let resolution = 0.01 * 6f64.sqrt() * std::f64::consts::TAU;
    let mut solved = 0;
    for seed in 0..6 {
        let opts = Options { seed, step: resolution, first: true, max_iterations: 20_000, ..Options::default() };
        if let Ok(path) = planning::rrt_star(&problem, &start, &goal, &opts) {
            assert_free(&path, &format!("seed {seed}"));
            // it stopped at the first path: a longer run of the same seed draws more samples
            let more = planning::rrt_star(
                &problem,
                &start,
                &goal,
                &Options { first: false, max_iterations: path.iterations + 200, ..opts },
            )
            .unwrap();
            assert!(more.iterations > path.iterations && more.length() <= path.length() + 1e-9);
            solved += 1;
        }
    }
    assert!(solved >= 5, "{solved} of 6");
}

/// A narrow passage: two big discs (cylinders) at x = 0.5 leaving a gap of 0.004 between them, and two
/// boxes closing the ways around them.
const PASS_DISCS: [(f64, f64, f64); 2] = [(0.5, 0.25, 0.248), (0.5, 0.75, 0.248)];
const PASS_BOXES: [(f64, f64, f64, f64); 2] = [(0.45, -0.1, 0.55, 0.25), (0.45, 0.75, 0.55, 1.1)];

#[test]
fn bridge_sampling_finds_a_narrow_passage_that_uniform_sampling_misses() {
    let robot = point_robot();
    let discs = PASS_DISCS.iter().map(|&(x, y, r)| Obstacle {
        solid: Solid::Cylinder { radius: r, height: 1.0 },
        pose: Iso::translation(x, y, 0.0),
    });
    let boxes = PASS_BOXES.iter().map(|&(x0, y0, x1, y1)| Obstacle {
        solid: Solid::Box { size: Vector3::new(x1 - x0, y1 - y0, 1.0) },
        pose: Iso::translation((x0 + x1) / 2.0, (y0 + y1) / 2.0, 0.0),
    });
    let world = World { obstacles: discs.chain(boxes).collect() };
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let blocked =
        |p: &[f64]| PASS_DISCS.iter().any(|&(x, y, r)| (p[0] - x).hypot(p[1] - y) <= r) || !free_box(p, &PASS_BOXES);
    let (start, goal) = ([0.1, 0.3], [0.9, 0.8]);
    let (mut bridged, mut uniform) = (0, 0);
    for seed in 0..6 {
        let bridge =
            Options { seed, step: 0.005, sampler: planning::Sampler::Bridge { sigma: 0.1 }, ..Options::default() };
        let map = planning::prm_build(&problem, 200, 10, &bridge).unwrap();
        if let Ok(path) = planning::prm_query(&problem, &map, &start, &goal, &bridge) {
            bridged += 1;
            for w in path.waypoints.windows(2) {
                for k in 0..=4000 {
                    let s = k as f64 / 4000.0;
                    let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
                    assert!(!blocked(&q), "seed {seed}: blocked at {q:?}");
                }
            }
        }
        // as many nodes drawn uniformly
        let plain = Options { seed, step: 0.005, ..Options::default() };
        let map = planning::prm_build(&problem, 200, 10, &plain).unwrap();
        if planning::prm_query(&problem, &map, &start, &goal, &plain).is_ok() {
            uniform += 1;
        }
    }
    assert!(bridged >= 5 && uniform <= 1, "bridge sampling solves {bridged} of 6, uniform {uniform} of 6");
}

#[test]
fn a_dynamic_roadmap_stops_using_the_edges_a_new_obstacle_blocks() {
    let robot = point_robot();
    let empty = World::default();
    let built = Problem { robot: &robot, radius: 0.0, world: &empty, self_collision: false };
    let opts = Options { seed: 5, step: 0.01, ..Options::default() };
    let map = planning::drm_build(&built, 300, 10, 0.02, &opts).unwrap();
    assert!(map.voxels.as_ref().unwrap().voxel_count() > 100);
    let (start, goal) = ([0.1, 0.5], [0.9, 0.5]);
    // in the empty world the way is (nearly) straight through the middle
    let (open, blocked) = planning::drm_query(&built, &map, &start, &goal, 0.0, &opts).unwrap();
    assert_eq!(blocked, 0);
    let block = [(0.35, 0.3, 0.65, 0.7)];
    let crosses = |p: &planning::Path| {
        p.waypoints.windows(2).any(|w| {
            (0..=1000).any(|k| {
                let s = k as f64 / 1000.0;
                let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
                !free_box(&q, &block)
            })
        })
    };
    assert!(crosses(&open), "the open-world path goes through where the box will be");
    // a box appears: the same roadmap answers around it, without rebuilding
    let world = World {
        obstacles: vec![Obstacle {
            solid: Solid::Box { size: Vector3::new(0.3, 0.4, 1.0) },
            pose: Iso::translation(0.5, 0.5, 0.0),
        }],
    };
    let now = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: false };
    let (around, blocked) = planning::drm_query(&now, &map, &start, &goal, 0.0, &opts).unwrap();
    assert!(blocked > 10, "{blocked} edges invalidated");
    assert!(!crosses(&around), "the new path avoids the box");
    // several queries from the one roadmap
    for (s, g) in [([0.1, 0.1], [0.9, 0.9]), ([0.2, 0.9], [0.8, 0.1]), ([0.5, 0.1], [0.5, 0.9])] {
        let (p, _) = planning::drm_query(&now, &map, &s, &g, 0.0, &opts).unwrap();
        assert!(!crosses(&p), "{s:?} → {g:?}");
    }
    // distance-aware: with a margin of 0.05 the path keeps 0.05 from the box along the roadmap
    let (wide, more) = planning::drm_query(&now, &map, &start, &goal, 0.05, &opts).unwrap();
    assert!(more > blocked);
    let grown = [(0.3, 0.25, 0.7, 0.75)];
    let inner = &wide.waypoints[1..wide.waypoints.len() - 1];
    for w in inner.windows(2) {
        for k in 0..=1000 {
            let s = k as f64 / 1000.0;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
            assert!(free_box(&q, &grown), "closer than the margin at {q:?}");
        }
    }
}

fn free_box(p: &[f64], boxes: &[(f64, f64, f64, f64)]) -> bool {
    boxes.iter().all(|&(x0, y0, x1, y1)| !(p[0] >= x0 && p[0] <= x1 && p[1] >= y0 && p[1] <= y1))
}

/// A planar 3R arm of 1, 0.8 and 0.5 m on a base pose, its joints within `limits`.
fn arm_3r(name: &str, base: Iso, limits: Option<(f64, f64)>) -> Robot {
    let row = |k: usize, a: f64| DhRow {
        theta: 0.0,
        d: 0.0,
        a,
        alpha: 0.0,
        joint: Some(JointKind::Revolute),
        name: format!("q{k}"),
        limits,
        vmax: None,
        amax: None,
    };
    robot_from_dh(name, Convention::Standard, &[row(1, 1.0), row(2, 0.8), row(3, 0.5)], base, Iso::identity()).unwrap()
}

/// The planar 3R arm standing in the world's xz plane: base turned about x by 90°.
fn standing_3r() -> Robot {
    let base = Iso::from_parts(
        nalgebra::Translation3::identity(),
        nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    );
    arm_3r("standing", base, None)
}

/// The tool height and the tool angle in the arm's plane, written here.
fn height_and_angle(q: &[f64]) -> (f64, f64) {
    let (l, mut a, mut z) = ([1.0, 0.8, 0.5], 0.0, 0.0);
    for i in 0..3 {
        a += q[i];
        z += l[i] * a.sin();
    }
    (z, a)
}

#[test]
fn constrained_paths_hold_the_tool_height_or_orientation_at_every_waypoint() {
    use planning::{Constrained, Constraint, Projection};
    let robot = standing_3r();
    // a ball the straight joint-space motion would sweep through
    let world = World {
        obstacles: vec![Obstacle { solid: Solid::Sphere { radius: 0.2 }, pose: Iso::translation(0.9, 0.0, 1.3) }],
    };
    let problem = Problem { robot: &robot, radius: 0.02, world: &world, self_collision: false };
    let start = [0.4, 0.6, -1.2];
    let (h, phi) = height_and_angle(&start);
    // goals on the constraint, solved here: height through q3, angle through q3 = φ − q1 − q2
    let (q1, q2) = (-0.3, 1.9);
    let s123 = (h - 1.0 * f64::sin(q1) - 0.8 * f64::sin(q1 + q2)) / 0.5;
    let height_goal = [q1, q2, s123.asin() - q1 - q2];
    let angle_goal = [-0.2, 0.9, phi + 0.2 - 0.9];
    for projection in [Projection::Retraction, Projection::Gradient] {
        for (constraint, goal, tol) in [
            (Constraint::Coordinate { axis: 2, value: h }, height_goal, 1e-3),
            (
                Constraint::Orientation { rotation: robo_engine::kinematics::fk::fk(&robot, &start).unwrap().rotation },
                angle_goal,
                1e-3,
            ),
        ] {
            let height = matches!(constraint, Constraint::Coordinate { .. });
            let task = Constrained { constraint, tolerance: tol, projection, step_size: 0.05 };
            let opts = Options { seed: 2, step: 0.02, max_iterations: 2000, ..Options::default() };
            let path = planning::constrained_rrt(&problem, &start, &goal, &task, &opts)
                .unwrap_or_else(|e| panic!("{projection:?}, height {height}: {e:?}"));
            assert_eq!(path.waypoints.last().unwrap(), &goal.to_vec());
            for q in &path.waypoints {
                let (z, a) = height_and_angle(q);
                let err = if height { (z - h).abs() } else { (a - phi).sin().abs() };
                assert!(err <= tol + 1e-12, "{projection:?}: off the constraint by {err} at {q:?}");
            }
            for w in path.waypoints.windows(2) {
                assert!(planning_distance(&w[0], &w[1]) <= 0.1 + 1e-9, "waypoints at most two steps apart");
            }
            // collision-free everywhere, by a dense sweep of the link segments against the ball
            let frames = |q: &[f64]| robo_engine::kinematics::fk::frames(&robot, q).unwrap();
            for w in path.waypoints.windows(2) {
                for k in 0..=50 {
                    let s = k as f64 / 50.0;
                    let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
                    let f = frames(&q);
                    for p in f.windows(2) {
                        let (a, b) = (p[0].translation.vector, p[1].translation.vector);
                        let c = Vector3::new(0.9, 0.0, 1.3);
                        let t = ((c - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                        assert!((a + (b - a) * t - c).norm() > 0.22, "{projection:?}: hits the ball at {q:?}");
                    }
                }
            }
        }
    }
    // a goal off the constraint is refused, saying by how much
    let task = Constrained {
        constraint: Constraint::Coordinate { axis: 2, value: h },
        tolerance: 1e-3,
        projection: Projection::Retraction,
        step_size: 0.05,
    };
    match planning::constrained_rrt(&problem, &start, &[0.0, 0.0, 0.0], &task, &Options::default()) {
        Err(planning::PlanError::Constraint { goal: true, violation, angle: false }) => {
            assert!((violation - h).abs() < 1e-9)
        }
        other => panic!("{other:?}"),
    }
}

/// The planar 3R arm of 1, 0.8 and 0.5 m, its joints within ±2.6 rad.
fn planar3() -> Robot {
    arm_3r("planar3", Iso::identity(), Some((-2.6, 2.6)))
}

/// The distance between the first and the third link of the planar 3R arm, written here.
fn link1_link3(q: &[f64]) -> f64 {
    let (a1, a2, a3) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
    let p1 = Vector3::new(a1.cos(), a1.sin(), 0.0);
    let p2 = p1 + Vector3::new(0.8 * a2.cos(), 0.8 * a2.sin(), 0.0);
    let p3 = p2 + Vector3::new(0.5 * a3.cos(), 0.5 * a3.sin(), 0.0);
    segments_2d([p1.x, p1.y], [0.0, 0.0], [p2.x, p2.y], [p3.x, p3.y])
}

/// The distance between two segments of the plane: 0 when they cross, else the least of the four
/// end-to-segment distances.
fn segments_2d(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let cross = |o: [f64; 2], p: [f64; 2], q: [f64; 2]| (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0]);
    let (d1, d2, d3, d4) = (cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    let point = |p: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
        let t = ((ap[0] * ab[0] + ap[1] * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1])).clamp(0.0, 1.0);
        (ap[0] - t * ab[0]).hypot(ap[1] - t * ab[1])
    };
    point(a, c, d).min(point(b, c, d)).min(point(c, a, b)).min(point(d, a, b))
}

#[test]
fn self_collision_keeps_links_that_are_not_neighbours_apart() {
    use rand::{RngExt, SeedableRng};
    let robot = planar3();
    let world = World::default();
    let problem = Problem { robot: &robot, radius: 0.0, world: &world, self_collision: true };
    assert_eq!(robo_engine::collision::self_pairs(&robot, 0.0), vec![(0, 2)]);
    // a start and goal apart whose straight edge folds link 3 across link 1
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(4);
    let mut draw = || [0.0, rng.random_range(1.9..2.6), rng.random_range(-2.6..2.6)];
    let crosses = |a: &[f64; 3], b: &[f64; 3]| {
        (0..=100).any(|k| {
            let s = k as f64 / 100.0;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect();
            link1_link3(&q) < 1e-3
        })
    };
    let (start, goal) = loop {
        let (a, b) = (draw(), draw());
        if link1_link3(&a) > 0.05 && link1_link3(&b) > 0.05 && crosses(&a, &b) {
            break (a, b);
        }
    };
    let opts = Options { seed: 3, step: 0.02, ..Options::default() };
    let path = planning::rrt_connect(&problem, &start, &goal, &opts).unwrap();
    assert!(path.waypoints.len() > 2, "the straight edge folds the arm onto itself");
    for w in path.waypoints.windows(2) {
        for k in 0..=40 {
            let s = k as f64 / 40.0;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)).collect();
            assert!(link1_link3(&q) > 0.0, "links 1 and 3 meet at {q:?}");
        }
    }
    // a folded start is refused, naming the links
    let folded = [0.0, 2.6, 2.6];
    assert!(link1_link3(&folded) < 1e-2);
    match planning::rrt_connect(&problem, &folded, &goal, &opts) {
        Err(planning::PlanError::SelfCollision { goal: false, links: (1, 3) }) => {}
        other => panic!("{other:?}"),
    }
}
