//! How the cost grows with the chain: DH chains of 6, 12, 24, 48 and 96 joints (revolute, α alternating
//! ±90° and 0, every link with a mass, an offset centre of mass and a full inertia), for FK, FK + Jacobian,
//! RNEA, CRBA, the articulated-body algorithm and forward dynamics by CRBA + LDLᵀ. IDs `scaling/<what>/<n>`;
//! `python3 bench/scaling_plot.py` turns criterion's estimates into the table and plot of docs/language.md.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::{Matrix3, Matrix6xX, Vector3};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo_engine::dynamics::{aba::aba_into, crba::mass_matrix_into, fdyn::crba_into, rne::rne_into, RneOptions};
use robo_engine::kinematics::fk;
use robo_engine::kinematics::jacobian::{fk_jacobian_into, JacobianFrame};
use robo_engine::model::dh::{robot_from_dh, Convention, DhRow};
use robo_engine::model::link::{Inertial, Link};
use robo_engine::model::{Iso, JointKind, Robot};

/// A chain of n revolute joints with bodies.
pub fn chain(n: usize) -> Robot {
    let alphas = [std::f64::consts::FRAC_PI_2, 0.0, -std::f64::consts::FRAC_PI_2];
    let rows: Vec<DhRow> = (0..n)
        .map(|k| DhRow {
            theta: 0.0,
            d: 0.1,
            a: 0.3,
            alpha: alphas[k % 3],
            joint: Some(JointKind::Revolute),
            name: format!("q{}", k + 1),
            limits: None,
            vmax: None,
            amax: None,
        })
        .collect();
    let r = robot_from_dh("chain", Convention::Standard, &rows, Iso::identity(), Iso::identity()).unwrap();
    let links = (0..=n)
        .map(|k| {
            let inertial = Inertial {
                mass: 1.0 + 0.1 * (k % 5) as f64,
                com: Vector3::new(-0.15, 0.01 * (k % 3) as f64, 0.02),
                inertia: Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025),
            };
            Link { inertial: Some(inertial), ..Link::default() }
        })
        .collect();
    r.with_links(links)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    for n in [6usize, 12, 24, 48, 96] {
        let r = chain(n);
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        let qs: Vec<Vec<f64>> = (0..16).map(|_| (0..n).map(|_| rng.random_range(-3.0..3.0)).collect()).collect();
        let v: Vec<f64> = (0..n).map(|i| 0.05 * (i % 7) as f64 - 0.1).collect();
        let mut k = 0;
        let mut next = || {
            k = (k + 1) & 15;
            k
        };
        group.bench_with_input(BenchmarkId::new("fk", n), &n, |b, _| {
            b.iter(|| black_box(fk::fk_unchecked(&r, black_box(&qs[next()]))))
        });
        let mut jac = Matrix6xX::zeros(n);
        group.bench_with_input(BenchmarkId::new("jacobian", n), &n, |b, _| {
            b.iter(|| black_box(fk_jacobian_into(&r, black_box(&qs[next()]), JacobianFrame::World, &mut jac)))
        });
        let opts = RneOptions { drives: false, ..RneOptions::default() };
        let mut tau = vec![0.0; n];
        group.bench_with_input(BenchmarkId::new("rnea", n), &n, |b, _| {
            b.iter(|| {
                rne_into(&r, black_box(&qs[next()]), &v, &v, &opts, &mut tau);
                black_box(tau[0])
            })
        });
        let mut m = vec![0.0; n * n];
        group.bench_with_input(BenchmarkId::new("crba", n), &n, |b, _| {
            b.iter(|| {
                mass_matrix_into(&r, black_box(&qs[next()]), false, &mut m);
                black_box(m[0])
            })
        });
        let mut qdd = vec![0.0; n];
        group.bench_with_input(BenchmarkId::new("aba", n), &n, |b, _| {
            b.iter(|| {
                aba_into(&r, black_box(&qs[next()]), &v, &v, false, None, &mut qdd).unwrap();
                black_box(qdd[0])
            })
        });
        let mut scratch = vec![0.0; n * n + n];
        group.bench_with_input(BenchmarkId::new("fdyn crba", n), &n, |b, _| {
            b.iter(|| {
                crba_into(&r, black_box(&qs[next()]), &v, &v, false, None, &mut qdd, &mut scratch).unwrap();
                black_box(qdd[0])
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
