//! Criterion benchmarks of the kinematics engine on stdlib robots: FK, FK + Jacobian, IK. Before the
//! timings it prints the IK statistics the issue asks for: success rate and median time over 1000 random
//! reachable targets with the joint limits on (Puma 560 and Panda).

mod common;

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Matrix6xX;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo_engine::kinematics::jacobian::{fk_jacobian_into, JacobianFrame};
use robo_engine::kinematics::{fk, ik};
use robo_engine::model::Robot;

fn random_q(r: &Robot, rng: &mut ChaCha8Rng) -> Vec<f64> {
    r.joints
        .iter()
        .map(|j| {
            let (lo, hi) = j.limits.unwrap_or((-3.0, 3.0));
            rng.random_range(lo..=hi)
        })
        .collect()
}

fn ik_statistics(name: &str) {
    let r = common::robot(name);
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let opts = ik::Options::default();
    let mut ws = ik::Workspace::new(r.n());
    let mut times = Vec::with_capacity(1000);
    let mut ok = 0;
    let mut attempts = 0;
    for _ in 0..1000 {
        let target = ik::Target::Pose(fk::fk(&r, &random_q(&r, &mut rng)).unwrap());
        let start = Instant::now();
        let result = ik::solve_with(&r, &target, &opts, &mut ws);
        times.push(start.elapsed().as_secs_f64());
        if let Ok(sol) = result {
            attempts += sol.attempts;
            if r.within_limits(&sol.q) && sol.position_error <= 1e-10 && sol.rotation_error <= 1e-10 {
                ok += 1;
            }
        }
    }
    times.sort_by(f64::total_cmp);
    println!(
        "ik {name}: {ok}/1000 solved within limits to 1e-10 m/rad ({:.1} %), median {:.1} µs, p90 {:.1} µs, mean starts {:.2}",
        ok as f64 / 10.0,
        times[500] * 1e6,
        times[900] * 1e6,
        attempts as f64 / ok.max(1) as f64
    );
}

fn benches(c: &mut Criterion) {
    ik_statistics("puma560");
    ik_statistics("panda");
    for name in ["puma560", "ur5", "panda"] {
        let r = common::robot(name);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let qs: Vec<Vec<f64>> = (0..64).map(|_| random_q(&r, &mut rng)).collect();
        let mut k = 0;
        c.bench_function(&format!("fk {name}"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                black_box(fk::fk_unchecked(&r, black_box(&qs[k])))
            })
        });
        let mut jac = Matrix6xX::zeros(r.n());
        c.bench_function(&format!("fk+jacobian {name}"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                black_box(fk_jacobian_into(&r, black_box(&qs[k]), JacobianFrame::World, &mut jac));
            })
        });
        let targets: Vec<ik::Target> = qs.iter().map(|q| ik::Target::Pose(fk::fk(&r, q).unwrap())).collect();
        let opts = ik::Options::default();
        let mut ws = ik::Workspace::new(r.n());
        c.bench_function(&format!("ik {name}"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                black_box(ik::solve_with(&r, &targets[k], &opts, &mut ws).ok())
            })
        });
    }
}

fn dynamics_benches(c: &mut Criterion) {
    use robo_engine::dynamics::{crba::mass_matrix_into, fdyn::fdyn_into, rne::rne_into, RneOptions};
    for (script, name) in [("let ur5 = urdf(\"robots/ur5.urdf\")\n", "ur5"), ("use \"robots/puma560\"\n", "puma560")] {
        let r = common::robot_from(script, name);
        let n = r.n();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let qs: Vec<Vec<f64>> = (0..64).map(|_| random_q(&r, &mut rng)).collect();
        let v: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.2).collect();
        let opts = RneOptions { drives: false, ..RneOptions::default() };
        let mut tau = vec![0.0; n];
        let mut k = 0;
        c.bench_function(&format!("rnea {name}"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                rne_into(&r, black_box(&qs[k]), &v, &v, &opts, &mut tau);
                black_box(tau[0])
            })
        });
        let mut m = vec![0.0; n * n];
        c.bench_function(&format!("crba {name}"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                mass_matrix_into(&r, black_box(&qs[k]), false, &mut m);
                black_box(m[0])
            })
        });
        mass_matrix_into(&r, &qs[0], false, &mut m);
        let m0 = m.clone();
        let mut rhs = v.clone();
        c.bench_function(&format!("cholesky solve {name}"), |b| {
            b.iter(|| {
                rhs.copy_from_slice(&v);
                robo_engine::dynamics::fdyn::cholesky_solve(black_box(&m0), n, &mut rhs).unwrap();
                black_box(rhs[0])
            })
        });
        let mut qdd = vec![0.0; n];
        c.bench_function(&format!("aba {name}"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                robo_engine::dynamics::aba::aba_into(&r, black_box(&qs[k]), &v, &v, false, None, &mut qdd).unwrap();
                black_box(qdd[0])
            })
        });
        let mut scratch = vec![0.0; n * n + n];
        c.bench_function(&format!("fdyn {name}"), |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                fdyn_into(&r, black_box(&qs[k]), &v, &v, false, None, &mut qdd, &mut scratch).unwrap();
                black_box(qdd[0])
            })
        });
    }
}

criterion_group!(kinematics, benches, dynamics_benches);
criterion_main!(kinematics);
