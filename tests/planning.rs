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
    let problem = Problem { robot: &robot, radius: 0.0, world: &world };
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
    let problem = Problem { robot: &robot, radius: 0.0, world: &world };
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
    let problem = Problem { robot: &robot, radius: 0.0, world: &world };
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
    let problem = Problem { robot: &robot, radius: 0.0, world: &world };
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
    let problem = Problem { robot: &robot, radius: 0.0, world: &world };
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
    let problem = Problem { robot: &robot, radius: 0.0, world: &world };
    let grid = planning::cspace(&problem, 3f64.to_radians(), &Default::default()).unwrap();
    assert_eq!(grid.cells, [120, 120]);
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
