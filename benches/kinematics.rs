//! Kinematics benchmarks (criterion). Figures and the command are in `benches/README.md`.
//!
//! `cargo bench --bench kinematics -- --output-format bencher`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use jaclab::kinematics::{AnalysisOptions, Chain, Jacobian};
use jaclab::robots::builtin;

const UR5_Q: [f64; 6] = [0.3, -1.1, 1.4, -0.6, 1.2, 0.4];
const PANDA_Q: [f64; 7] = [0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.6];

fn chain(name: &str) -> Chain {
    match builtin::find(name).map(|r| r.chain(&[])) {
        Some(Ok(chain)) => chain,
        _ => panic!("built-in robot {name} must load"),
    }
}

fn jacobians(c: &mut Criterion) {
    let ur5 = chain("ur5");
    let panda = chain("panda");
    let mut out6 = Jacobian::zeros(6);
    let mut out7 = Jacobian::zeros(7);
    c.bench_function("jacobian/spatial/ur5", |b| {
        b.iter(|| ur5.spatial_jacobian_into(black_box(&UR5_Q), &mut out6).map(|g| g.translation.x))
    });
    c.bench_function("jacobian/spatial/panda", |b| {
        b.iter(|| panda.spatial_jacobian_into(black_box(&PANDA_Q), &mut out7).map(|g| g.translation.x))
    });
    c.bench_function("jacobian/body/ur5", |b| {
        b.iter(|| ur5.body_jacobian_into(black_box(&UR5_Q), &mut out6).map(|g| g.translation.x))
    });
    c.bench_function("jacobian/geometric/ur5", |b| {
        b.iter(|| ur5.geometric_jacobian_into(black_box(&UR5_Q), &mut out6).map(|g| g.translation.x))
    });
    c.bench_function("forward/ur5", |b| b.iter(|| ur5.base_from_tool(black_box(&UR5_Q)).map(|g| g.translation.x)));
    let options = AnalysisOptions::default();
    c.bench_function("analyze/ur5", |b| b.iter(|| ur5.analyze(black_box(&UR5_Q), &options).map(|a| a.rank)));
    c.bench_function("analyze/panda", |b| b.iter(|| panda.analyze(black_box(&PANDA_Q), &options).map(|a| a.rank)));
}

criterion_group!(benches, jacobians);
criterion_main!(benches);
