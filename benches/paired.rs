//! robo's side of the paired comparison with Pinocchio in C++ (bench/pinocchio_peers.py): the same method as
//! bench/pinocchio_cpp/timing.cpp, so that the two programs can run in alternation and be compared by the same
//! statistic. For each algorithm: the median over 11 rounds of the mean time of `calls` calls, the state
//! cycling through 64 random states; `calls` as in timing.cpp.
//!
//!     cargo bench --bench paired -- path/to/robot.urdf
//!
//! prints one JSON object with the keys of timing.cpp (ns per call): fk, fk_jacobian, rnea, crba (M whole),
//! mass_matrix (the same call: robo's mass matrix is always whole), aba, fdyn (robo's default method).

mod common;

use std::hint::black_box;
use std::time::Instant;

use nalgebra::Matrix6xX;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use robo_engine::dynamics::{aba::aba_into, crba::mass_matrix_into, fdyn::fdyn_into, rne::rne_into, RneOptions};
use robo_engine::kinematics::fk;
use robo_engine::kinematics::jacobian::{fk_jacobian_into, JacobianFrame};

fn median_ns(mut f: impl FnMut(usize), calls: usize) -> f64 {
    let mut rounds: Vec<f64> = (0..11)
        .map(|_| {
            let t = Instant::now();
            for i in 0..calls {
                f(i & 63);
            }
            t.elapsed().as_secs_f64() * 1e9 / calls as f64
        })
        .collect();
    rounds.sort_by(f64::total_cmp);
    rounds[5]
}

fn main() {
    // cargo bench passes `--bench` to a harness-less target: the path is the one argument that is not a flag
    let Some(path) = std::env::args().skip(1).find(|a| !a.starts_with("--")) else {
        eprintln!("usage: cargo bench --bench paired -- ROBOT.urdf");
        std::process::exit(2);
    };
    let path = std::fs::canonicalize(&path).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(2)
    });
    let r = common::robot_from(&format!("let r = urdf({:?})\n", path.display().to_string()), "r");
    let n = r.n();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut vec = |scale: f64| -> Vec<f64> { (0..n).map(|_| scale * rng.random_range(-1.0..1.0)).collect() };
    let (mut q, mut v, mut a, mut tau) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..64 {
        q.push(vec(3.0));
        v.push(vec(1.0));
        a.push(vec(1.0));
        tau.push(vec(1.0));
    }
    let calls = (200_000 / n.max(1)).max(2000);
    let fk = median_ns(
        |k| {
            black_box(fk::fk_unchecked(&r, black_box(&q[k])));
        },
        calls,
    );
    let mut jac = Matrix6xX::zeros(n);
    let fkj = median_ns(
        |k| {
            black_box(fk_jacobian_into(&r, black_box(&q[k]), JacobianFrame::World, &mut jac));
        },
        calls,
    );
    let opts = RneOptions { drives: false, ..RneOptions::default() };
    let mut out = vec![0.0; n];
    let rnea = median_ns(
        |k| {
            rne_into(&r, black_box(&q[k]), &v[k], &a[k], &opts, &mut out);
            black_box(out[0]);
        },
        calls,
    );
    let mut m = vec![0.0; n * n];
    let crba = median_ns(
        |k| {
            mass_matrix_into(&r, black_box(&q[k]), false, &mut m);
            black_box(m[0]);
        },
        calls,
    );
    let aba = median_ns(
        |k| {
            aba_into(&r, black_box(&q[k]), &v[k], &tau[k], false, None, &mut out).unwrap();
            black_box(out[0]);
        },
        calls,
    );
    let mut scratch = vec![0.0; n * n + n];
    let fdyn = median_ns(
        |k| {
            fdyn_into(&r, black_box(&q[k]), &v[k], &tau[k], false, None, &mut out, &mut scratch).unwrap();
            black_box(out[0]);
        },
        calls,
    );
    println!(
        "{{\"n\": {n}, \"fk\": {fk:.1}, \"fk_jacobian\": {fkj:.1}, \"rnea\": {rnea:.1}, \"crba\": {crba:.1}, \
         \"mass_matrix\": {crba:.1}, \"aba\": {aba:.1}, \"fdyn\": {fdyn:.1}}}"
    );
}
