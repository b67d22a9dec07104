//! Criterion benchmarks of the planners on the two problems of `../shared/reference/peer-benchmarks.json`,
//! replayed with OMPL's settings of the recorded runs (the range a fifth of the space's diagonal, states
//! checked 1 % of the space's extent apart):
//!
//! - `plan 2d`: a point in [0, 1]² among three discs and two boxes, from (0.05, 0.05) to (0.95, 0.95);
//! - `plan 6d`: a planar arm of six 0.25 m links among four discs, from all zeros to q1 = 3 rad;
//! - `checks 6d`: the clearance of the arm at one configuration, by robo's kernel (obstacles in SIMD lanes),
//!   by its four-configuration batch (the FK of the four in SIMD lanes, as VAMP batches), and by parry called one
//!   link–obstacle pair at a time.
//!
//! Each plan iteration uses the next seed, so criterion's figures are over seeds (a mean of plans, in
//! effect). Printed once, before them (`bench/planning_peers.py` reads these lines, and runs OMPL on the same
//! problems): the median collision checks per plan; the per-plan median time over seeds 0..=50, each seed the
//! best of five runs of its (deterministic) plan, which is the statistic of OMPL's recorded figures; and
//! RRT*'s first-solution success within 1 s on 50 seeds.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use robo_engine::collision::{Obstacle, Scene, Solid, World};
use robo_engine::model::chain::Joint;
use robo_engine::model::dh::{robot_from_dh, Convention, DhRow};
use robo_engine::model::link::{Collision, Link, Shape};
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

fn world6() -> World {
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

/// The point robot: two prismatic joints (x, then y) in [0, 1], a sphere of radius 0 at the tool.
fn point() -> Robot {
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
    let tip = Link {
        collision: vec![Collision { origin: Iso::identity(), shape: Shape::Sphere { radius: 0.0 } }],
        ..Link::default()
    };
    Robot::new("point", vec![joint("x", Vector3::x()), joint("y", Vector3::y())], Iso::identity(), Iso::identity())
        .unwrap()
        .with_links(vec![Link::default(), Link::default(), tip])
}

fn world2() -> World {
    let discs = [(0.5, 0.5, 0.15), (0.25, 0.72, 0.1), (0.75, 0.28, 0.1)].map(|(x, y, r)| Obstacle {
        solid: Solid::Cylinder { radius: r, height: 1.0 },
        pose: Iso::translation(x, y, 0.0),
    });
    let boxes = [(0.2, 0.15, 0.4, 0.35), (0.6, 0.62, 0.8, 0.82)].map(|(x0, y0, x1, y1)| Obstacle {
        solid: Solid::Box { size: Vector3::new(x1 - x0, y1 - y0, 1.0) },
        pose: Iso::translation((x0 + x1) / 2.0, (y0 + y1) / 2.0, 0.0),
    });
    World { obstacles: discs.into_iter().chain(boxes).collect() }
}

fn median(mut v: Vec<usize>) -> usize {
    v.sort_unstable();
    v[v.len() / 2]
}

fn bench(c: &mut Criterion) {
    let (arm, w6) = (arm6(), world6());
    let p6 = Problem { robot: &arm, radius: 0.0, world: &w6, self_collision: false };
    let (pt, w2) = (point(), world2());
    let p2 = Problem { robot: &pt, radius: 0.0, world: &w2, self_collision: false };
    let (s6, g6) = ([0.0; 6], [3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let (s2, g2) = ([0.05, 0.05], [0.95, 0.95]);
    let res6 = 0.01 * 6f64.sqrt() * std::f64::consts::TAU;
    let res2 = 0.01 * 2f64.sqrt();
    let o6 = move |seed: u64| Options { seed, step: res6, ..Options::default() };
    let o2 = move |seed: u64| Options { seed, step: res2, ..Options::default() };
    let connect6 = |s: u64| planning::rrt_connect(&p6, &s6, &g6, &o6(s)).unwrap();
    let connect2 = |s: u64| planning::rrt_connect(&p2, &s2, &g2, &o2(s)).unwrap();
    let rrt6 = |s: u64| planning::rrt(&p6, &s6, &g6, &o6(s)).unwrap();
    eprintln!(
        "median collision checks: rrt_connect 2d {}, rrt_connect 6d {}, rrt 6d {}",
        median((0..51).map(|s| connect2(s).checks).collect()),
        median((0..51).map(|s| connect6(s).checks).collect()),
        median((0..21).map(|s| rrt6(s).checks).collect())
    );
    // OMPL's figure is the median over runs of one plan's time; this is the same over seeds 0..=50. A seed
    // always gives the same plan, so each is timed as the best of five runs, which leaves out the moments
    // this shared host is slow.
    let per_plan = |plan: &dyn Fn(u64) -> planning::Path| -> f64 {
        let mut times: Vec<f64> = (0..51u64)
            .map(|s| {
                (0..5)
                    .map(|_| {
                        let t = Instant::now();
                        black_box(plan(s));
                        t.elapsed().as_secs_f64() * 1e6
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        times.sort_by(f64::total_cmp);
        times[times.len() / 2]
    };
    eprintln!(
        "per-plan median µs: rrt_connect 2d {:.2}, rrt_connect 6d {:.2}",
        per_plan(&connect2),
        per_plan(&connect6)
    );
    // RRT*'s first path within 1 s, on 50 seeds
    let mut times = Vec::new();
    let mut solved = 0;
    for seed in 0..50 {
        let opts = Options { first: true, max_iterations: usize::MAX, time: Some(Duration::from_secs(1)), ..o6(seed) };
        let t = Instant::now();
        if planning::rrt_star(&p6, &s6, &g6, &opts).is_ok() {
            solved += 1;
            times.push(t.elapsed().as_secs_f64());
        }
    }
    times.sort_by(f64::total_cmp);
    eprintln!(
        "rrt_star 6d first solution within 1 s: {solved} of 50 seeds, median {:.4} s",
        times.get(times.len() / 2).copied().unwrap_or(f64::NAN)
    );

    let mut g = c.benchmark_group("plan 2d");
    let mut seed = 0u64;
    g.bench_function("rrt_connect 2d", |b| {
        b.iter(|| {
            seed += 1;
            black_box(connect2(seed))
        })
    });
    g.finish();
    let mut g = c.benchmark_group("plan 6d");
    g.sample_size(20);
    g.bench_function("rrt_connect 6d", |b| {
        b.iter(|| {
            seed += 1;
            black_box(connect6(seed))
        })
    });
    g.bench_function("rrt 6d", |b| {
        b.iter(|| {
            seed += 1;
            black_box(rrt6(seed))
        })
    });
    g.sample_size(10);
    g.bench_function("rrt_star 6d 2000 samples", |b| {
        b.iter(|| {
            seed += 1;
            black_box(planning::rrt_star(&p6, &s6, &g6, &Options { max_iterations: 2000, ..o6(seed) }).ok())
        })
    });
    g.bench_function("prm 6d build 500 + query", |b| {
        b.iter(|| {
            seed += 1;
            let map = planning::prm_build(&p6, 500, 10, &o6(seed)).unwrap();
            black_box(planning::prm_query(&p6, &map, &s6, &g6, &o6(seed)).ok())
        })
    });
    g.finish();

    // single checks: 1024 configurations of the arm, each check one of them
    let qs: Vec<[f64; 6]> =
        (0..1024).map(|k| std::array::from_fn(|j| ((k * 7 + j * 13) % 97) as f64 / 97.0 * 6.2 - 3.1)).collect();
    let scene = Scene::new(&w6);
    let mut g = c.benchmark_group("checks 6d");
    let (mut out, mut origins) = (Vec::new(), Vec::new());
    let mut k = 0;
    g.bench_function("robo, one configuration", |b| {
        b.iter(|| {
            k = (k + 1) % qs.len();
            black_box(scene.capsule_clearances(&arm, 0.0, &qs[k], &mut out, &mut origins).unwrap())
        })
    });
    // as the planners batch them: the FK of four in SIMD lanes, then each one's distances
    let mut probe = robo_engine::collision::Probe::new(&arm, 0.0);
    g.bench_function("robo, four configurations", |b| {
        b.iter(|| {
            k = (k + 4) % (qs.len() - 3);
            probe.prepare4(std::array::from_fn(|l| qs[k + l].as_slice())).unwrap();
            let mut free = [false; 4];
            for (l, f) in free.iter_mut().enumerate() {
                *f = probe.clearances_of(&scene, l, &qs[k + l], &mut out).unwrap();
            }
            black_box(free)
        })
    });
    // parry: the link capsules at q against every obstacle, one pair at a time
    use parry3d_f64::math::{Pose, Vector};
    use parry3d_f64::shape::Capsule;
    let obstacles: Vec<(Capsule, Pose)> = w6
        .obstacles
        .iter()
        .map(|o| {
            let t = o.pose.translation.vector;
            (
                Capsule::new(Vector::new(0.0, 0.0, -0.5), Vector::new(0.0, 0.0, 0.5), 0.25),
                Pose::from_translation(Vector::new(t.x, t.y, t.z)),
            )
        })
        .collect();
    g.bench_function("parry, one configuration", |b| {
        b.iter(|| {
            k = (k + 1) % qs.len();
            let frames = robo_engine::kinematics::fk::frames(&arm, &qs[k]).unwrap();
            let mut best = f64::INFINITY;
            for pair in frames.windows(2) {
                let (a, e) = (pair[0].translation.vector, pair[1].translation.vector);
                let link = Capsule::new(Vector::new(a.x, a.y, a.z), Vector::new(e.x, e.y, e.z), 0.0);
                for (shape, at) in &obstacles {
                    let d = parry3d_f64::query::distance(&Pose::IDENTITY, &link, at, shape).unwrap().distance;
                    best = best.min(d);
                }
            }
            black_box(best)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
