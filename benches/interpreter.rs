//! Criterion benchmarks of the interpreter: a small script end to end in-process (parse, check, run), a
//! loop of 1,000,000 scalar iterations, and one of 100,000 `fk` calls. Whole-process timings are in
//! `bench/whole_process.sh`.

use criterion::{criterion_group, criterion_main, Criterion};
use robo::output::{Format, Output};
use robo::session::Session;

fn run(text: &str) {
    let output = Output::new(Format::Text, Box::new(std::io::sink()), Box::new(std::io::sink()), false);
    let mut session = Session::new(output);
    let status = session.run_source("<bench>", text, None);
    assert_eq!(status, robo::session::Status::Ok);
}

fn benches(c: &mut Criterion) {
    let small = include_str!("../bench/small.robo");
    c.bench_function("small script (parse + check + run)", |b| b.iter(|| run(small)));
    let looped = include_str!("../bench/loop_1e6.robo");
    let mut g = c.benchmark_group("loop");
    g.sample_size(10);
    g.bench_function("1e6 scalar iterations", |b| b.iter(|| run(looped)));
    // the interpreter's share of a builtin call (bench/pinocchio_peers.py times the same whole-process)
    let fk_loop = include_str!("../bench/fk_100k.robo");
    g.bench_function("1e5 fk calls", |b| b.iter(|| run(fk_loop)));
    g.finish();
    c.bench_function("spatial: 1000 pose products and inverses", |b| {
        b.iter(|| run("let T = trans(0.1, 0.2, 0.3) * rotz(0.4)\nlet A = T\nfor i in 1..1000 { A = inv(A * T) }\n"))
    });
}

criterion_group!(interpreter, benches);
criterion_main!(interpreter);
