//! Criterion benchmarks of the 2-D map planners:
//!
//! - `astar grid 1024`: A* on a 1024 × 1024 grid with 25 % of the cells blocked at random (seeded), from one
//!   corner to the other, 8-connected without corner cutting; robo's `Grid::search` and, on the same grid
//!   with the same moves and costs, the `pathfinding` crate's `astar` (the yardstick the issue names);
//! - `visibility graph 100 polygons`: the exact shortest path across a 100 × 100 map among 100 random
//!   triangles and quadrilaterals;
//! - `voronoi`, `trapezoids` and `quadtree` on the same map.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo_engine::budget::Budget;
use robo_engine::map::{self, Grid, Map, Shape, P2};

const N: usize = 1024;

fn random_grid() -> Grid {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut blocked: Vec<bool> = (0..N * N).map(|_| rng.random::<f64>() < 0.25).collect();
    blocked[0] = false;
    blocked[N * N - 1] = false;
    Grid { cols: N, rows: N, cell: P2::new(1.0, 1.0), blocked }
}

/// The same search by the `pathfinding` crate: integer costs (1 and √2 in micro-units), octile heuristic.
fn pathfinding_astar(g: &Grid) -> Option<u64> {
    const STRAIGHT: u64 = 1_000_000;
    const DIAGONAL: u64 = 1_414_214;
    let n = g.cols as i64;
    let free = |c: i64, r: i64| c >= 0 && r >= 0 && c < n && r < n && !g.blocked[(r * n + c) as usize];
    let goal = (n - 1, n - 1);
    pathfinding::directed::astar::astar(
        &(0i64, 0i64),
        |&(c, r)| {
            let mut out = Vec::with_capacity(8);
            for (dc, dr) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (nc, nr) = (c + dc, r + dr);
                if !free(nc, nr) {
                    continue;
                }
                if dc != 0 && dr != 0 {
                    if !free(nc, r) || !free(c, nr) {
                        continue;
                    }
                    out.push(((nc, nr), DIAGONAL));
                } else {
                    out.push(((nc, nr), STRAIGHT));
                }
            }
            out
        },
        |&(c, r)| {
            let (dx, dy) = ((goal.0 - c).unsigned_abs(), (goal.1 - r).unsigned_abs());
            let (lo, hi) = (dx.min(dy), dx.max(dy));
            lo * DIAGONAL + (hi - lo) * STRAIGHT
        },
        |&p| p == goal,
    )
    .map(|(_, cost)| cost)
}

/// 100 random convex obstacles (triangles and quadrilaterals about 4 m across) that do not overlap, in a
/// 100 m square, the corners (2, 2) and (98, 98) left free.
fn hundred_polygons() -> Map {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut obstacles: Vec<Shape> = Vec::new();
    let mut centres: Vec<P2> = Vec::new();
    while obstacles.len() < 100 {
        let c = P2::new(rng.random_range(5.0..95.0), rng.random_range(5.0..95.0));
        if centres.iter().any(|o| (o - c).norm() < 6.5) {
            continue;
        }
        let k = if rng.random::<bool>() { 3 } else { 4 };
        let turn = rng.random_range(0.0..std::f64::consts::TAU);
        let v = (0..k)
            .map(|i| {
                let a = turn + std::f64::consts::TAU * i as f64 / k as f64;
                c + P2::new(a.cos(), a.sin()) * rng.random_range(1.5..3.0)
            })
            .collect();
        centres.push(c);
        obstacles.push(Shape::Polygon(v));
    }
    Map { size: P2::new(100.0, 100.0), obstacles }
}

fn bench(c: &mut Criterion) {
    let g = random_grid();
    let budget = Budget::default();
    let (ours, _) = g.search(0, N * N - 1, 8, true, &budget).unwrap();
    let (_, cost) = ours.expect("the corners are connected");
    let theirs = pathfinding_astar(&g).expect("pathfinding agrees they are connected");
    assert!((cost - theirs as f64 / 1e6).abs() < 1e-3 * cost, "robo {cost}, pathfinding {}", theirs as f64 / 1e6);
    let mut group = c.benchmark_group("astar grid 1024");
    group.sample_size(20);
    group.bench_function("robo", |b| b.iter(|| black_box(g.search(0, N * N - 1, 8, true, &budget).unwrap())));
    group.bench_function("pathfinding", |b| b.iter(|| black_box(pathfinding_astar(&g))));
    group.finish();

    let m = hundred_polygons();
    let (from, to) = (P2::new(2.0, 2.0), P2::new(98.0, 98.0));
    let mut group = c.benchmark_group("maps 100 polygons");
    group.sample_size(10);
    group.bench_function("visibility graph", |b| {
        b.iter(|| black_box(map::visibility_graph(&m, from, to, 0.0, &budget).unwrap()))
    });
    group.bench_function("visibility graph, inflate 0.5", |b| {
        b.iter(|| black_box(map::visibility_graph(&m, from, to, 0.5, &budget).unwrap()))
    });
    group.bench_function("voronoi", |b| b.iter(|| black_box(map::voronoi(&m, from, to, 0.5, 0.0, &budget).unwrap())));
    group.bench_function("trapezoids", |b| {
        b.iter(|| black_box(map::cell_decomposition(&m, from, to, None, 0.0, &budget).unwrap()))
    });
    group.bench_function("quadtree", |b| {
        b.iter(|| black_box(map::quadtree(&m, from, to, 100.0 / 128.0, 0.0, &budget).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
