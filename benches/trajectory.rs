//! Criterion benchmarks of the trajectory engine: sampling a 6-joint PTP move at 1,000,000 points (ramp and
//! sine profiles), and a 100-sample LIN move of the Puma 560 with IK per sample (building it, which solves
//! and checks every sample, and sampling it again).

mod common;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Translation3;
use robo_engine::kinematics::fk;
use robo_engine::trajectory::{Cartesian, PathLimits, PosePath, Ptp, PtpSpec, Segment, Shape, Sync, Trajectory};

fn ptp(shape: Shape) -> Trajectory {
    let spec = PtpSpec {
        from: vec![0.0; 6],
        to: vec![1.0, -0.5, 2.0, 0.3, -1.2, 0.8],
        vmax: vec![1.0, 1.2, 1.5, 2.0, 2.0, 2.5],
        amax: vec![2.0, 2.0, 3.0, 5.0, 5.0, 6.0],
        v0: vec![0.0; 6],
        v1: vec![0.0; 6],
        shape,
        sync: Sync::Time,
        duration: None,
    };
    Trajectory::Ptp(Ptp::new(&spec).unwrap())
}

fn bench_ptp(c: &mut Criterion) {
    let mut g = c.benchmark_group("ptp");
    g.sample_size(20);
    for (name, shape) in [("trapezoid", Shape::Trapezoid), ("sine", Shape::Sine)] {
        let m = ptp(shape);
        let duration = m.duration();
        let times: Vec<f64> = (0..1_000_000).map(|k| duration * k as f64 / 999_999.0).collect();
        g.bench_function(format!("sample 6 joints x 1e6, {name}"), |b| {
            // the samples are freed outside the timing: unmapping 144 MB is not sampling
            b.iter_with_large_drop(|| m.sample_at(black_box(&times)).unwrap())
        });
    }
    g.finish();
}

fn bench_lin(c: &mut Criterion) {
    let puma = common::robot("puma560");
    let qn = [0.0, std::f64::consts::FRAC_PI_4, -std::f64::consts::PI, 0.0, std::f64::consts::FRAC_PI_4, 0.0];
    let t0 = fk::fk_unchecked(&puma, &qn);
    let t1 =
        Translation3::new(0.1, 0.2, 0.3) * t0 * nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), 0.5);
    let lim = PathLimits { v: 0.2, a: 1.0, w: f64::INFINITY, dw: f64::INFINITY };
    let seg = Segment::line(&t0, &t1, &lim).unwrap();
    let mut g = c.benchmark_group("lin");
    g.bench_function("puma560 lin, 100 samples: build (IK + checks)", |b| {
        b.iter(|| black_box(Cartesian::new(&puma, PosePath::single(seg.clone()), false, &qn, 100).unwrap()))
    });
    let m =
        Trajectory::Cartesian(Box::new(Cartesian::new(&puma, PosePath::single(seg.clone()), false, &qn, 100).unwrap()));
    let duration = m.duration();
    let times: Vec<f64> = (0..100).map(|k| duration * k as f64 / 99.0).collect();
    g.bench_function("puma560 lin, 100 samples: sample q, qd, qdd", |b| {
        b.iter(|| black_box(m.sample_at(&times).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench_ptp, bench_lin);
criterion_main!(benches);
