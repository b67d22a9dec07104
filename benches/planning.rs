//! Criterion benchmarks of the planners on the 6-D peer problem of `../shared/reference/peer-benchmarks.json`
//! (a planar arm of six 0.25 m links among four discs, from all zeros to q1 = 3 rad): RRT-Connect and RRT to
//! the first path, RRT* with 2000 samples, a 500-node PRM built and queried. Each iteration plans with the
//! next seed, so the figures are over seeds; the collision checks per plan are printed once.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use robo_engine::collision::{Obstacle, Solid, World};
use robo_engine::model::dh::{robot_from_dh, Convention, DhRow};
use robo_engine::model::{Iso, JointKind, Robot};
use robo_engine::planning::{self, Options, Problem};

fn arm6() -> Robot {
    let rows: Vec<DhRow> = (1..=6)
        .map(|k| DhRow {
            theta: 0.0,
            d: 0.0,
            a: 0.25,
            alpha: 0.0,
            joint: Some(JointKind::Revolute),
            name: format!("q{k}"),
            limits: None,
            vmax: None,
            amax: None,
        })
        .collect();
    robot_from_dh("arm6", Convention::Standard, &rows, Iso::identity(), Iso::identity()).unwrap()
}

fn world() -> World {
    let c = 0.565685;
    World {
        obstacles: [(c, c), (-c, c), (c, -c), (-c, -c)]
            .iter()
            // vertical capsules: in the arm's plane each is a disc of radius 0.25
            .map(|&(x, y)| Obstacle {
                solid: Solid::Capsule { radius: 0.25, height: 1.0 },
                pose: Iso::translation(x, y, 0.0),
            })
            .collect(),
    }
}

fn bench(c: &mut Criterion) {
    let (robot, world) = (arm6(), world());
    let problem = Problem { robot: &robot, radius: 0.0, world: &world };
    let (start, goal) = ([0.0; 6], [3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    // OMPL's settings of the recorded runs: the range a fifth of the space's diagonal (robo's default too)
    // and states checked at 1 % of the space's extent (the diagonal, 2π√6)
    let resolution = 0.01 * (6.0f64).sqrt() * std::f64::consts::TAU;
    let opts = |seed: u64| Options { seed, step: resolution, ..Options::default() };
    let checks = |f: &dyn Fn(u64) -> planning::Path| {
        let mut v: Vec<usize> = (0..21).map(|s| f(s).checks).collect();
        v.sort_unstable();
        v[10]
    };
    let connect = |s: u64| planning::rrt_connect(&problem, &start, &goal, &opts(s)).unwrap();
    let rrt = |s: u64| planning::rrt(&problem, &start, &goal, &opts(s)).unwrap();
    let star = |s: u64| planning::rrt_star(&problem, &start, &goal, &Options { max_iterations: 2000, ..opts(s) });
    let solved = (0..21).filter(|&s| star(s).is_ok()).count();
    eprintln!(
        "median collision checks: rrt_connect {}, rrt {}; rrt_star with 2000 samples solves {solved} of 21 seeds",
        checks(&connect),
        checks(&rrt)
    );
    let mut g = c.benchmark_group("plan 6d");
    g.sample_size(20);
    let mut seed = 0u64;
    g.bench_function("rrt_connect 6d", |b| {
        b.iter(|| {
            seed += 1;
            black_box(connect(seed))
        })
    });
    g.bench_function("rrt 6d", |b| {
        b.iter(|| {
            seed += 1;
            black_box(rrt(seed))
        })
    });
    g.sample_size(10);
    g.bench_function("rrt_star 6d 2000 samples", |b| {
        b.iter(|| {
            seed += 1;
            black_box(star(seed).ok())
        })
    });
    g.bench_function("prm 6d build 500 + query", |b| {
        b.iter(|| {
            seed += 1;
            let map = planning::prm_build(&problem, 500, 10, &opts(seed)).unwrap();
            black_box(planning::prm_query(&problem, &map, &start, &goal, &opts(seed)).ok())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
