//! Kinematics benchmarks (criterion). Figures and the command are in `benches/README.md`.
//!
//! `cargo bench --bench kinematics -- --output-format bencher`

mod common;

use std::hint::black_box;

use common::{PANDA_Q, UR5_Q, chain};
use criterion::{Criterion, criterion_group, criterion_main};
use jaclab::kinematics::dexterity::Measure;
use jaclab::kinematics::joint_map::{MapJob, MapSpec};
use jaclab::kinematics::workspace::CloudSpec;
use jaclab::kinematics::{AnalysisOptions, Chain, Jacobian, SingularityAnalysis};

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
    // The whole analysis into a reused result (no allocation), and the reference path.
    let options = AnalysisOptions::default();
    let mut out = SingularityAnalysis::empty();
    c.bench_function("analyze/ur5", |b| {
        b.iter(|| ur5.analyze_into(black_box(&UR5_Q), &options, &mut out).map(|()| out.rank))
    });
    c.bench_function("analyze/panda", |b| {
        b.iter(|| panda.analyze_into(black_box(&PANDA_Q), &options, &mut out).map(|()| out.rank))
    });
    c.bench_function("analyze_reference/ur5", |b| {
        b.iter(|| ur5.analyze_reference(black_box(&UR5_Q), &options).map(|a| a.rank))
    });
    c.bench_function("analyze_reference/panda", |b| {
        b.iter(|| panda.analyze_reference(black_box(&PANDA_Q), &options).map(|a| a.rank))
    });
}

/// A 256 × 256 UR5 map over q2, q3 (full turns), the curves included: on every core
/// (`map/ur5/256`), on one (`map/ur5/256/one-thread`), and the cells alone on one
/// (`map/ur5/256/cells`, whose time / 65 536 is the per-cell cost).
fn maps(c: &mut Criterion) {
    let ur5 = chain("ur5");
    let pi = std::f64::consts::PI;
    let spec = MapSpec {
        x_range: Some((-pi, pi)),
        y_range: Some((-pi, pi)),
        ..MapSpec::new(1, 2, 256, Measure::Manipulability)
    };
    let mut group = c.benchmark_group("map");
    group.sample_size(20);
    group.bench_function("ur5/256", |b| {
        b.iter(|| ur5.joint_map(black_box(&UR5_Q), &spec).map(|m| m.singular_curves.len()))
    });
    group.bench_function("ur5/256/one-thread", |b| {
        b.iter(|| {
            let Ok(mut job) = MapJob::new(&ur5, black_box(&UR5_Q), &spec) else { return 0 };
            let _ = job.advance(usize::MAX);
            job.finish().map_or(0, |m| m.singular_curves.len())
        })
    });
    // The cells alone, one thread: time / 65 536 is the cost of one cell.
    group.bench_function("ur5/256/cells", |b| {
        b.iter(|| {
            let Ok(mut job) = MapJob::new(&ur5, black_box(&UR5_Q), &spec) else { return false };
            job.advance(usize::MAX).unwrap_or(false)
        })
    });
    group.finish();
    let mut group = c.benchmark_group("workspace");
    group.sample_size(10);
    let cloud = CloudSpec { samples: 100_000, ..Default::default() };
    group.bench_function("ur5/100000", |b| b.iter(|| ur5.workspace_cloud(black_box(&cloud)).map(|p| p.len())));
    group.finish();
}

/// An n-joint snake (standard DH, alternating twists).
fn snake(joints: u32) -> (Chain, Vec<f64>) {
    use jaclab::robots::dh::{DhConvention, DhRow, DhTable};
    let rows: Vec<DhRow> = (0..joints)
        .map(|i| {
            let alpha = if i % 2 == 0 { std::f64::consts::FRAC_PI_2 } else { -std::f64::consts::FRAC_PI_2 };
            DhRow::revolute(&format!("j{i}"), 0.05, alpha, 0.0, None)
        })
        .collect();
    let Ok(snake) = DhTable::new(DhConvention::Standard, rows).to_chain("snake") else { panic!("the snake builds") };
    // Angles spread over ±2 rad the same way for any length (the cost of a sine does not
    // depend on it, but the pose should not favour a short chain).
    (snake, (0..joints).map(|i| 2.0 * (1.3 * f64::from(i)).sin()).collect())
}

/// 20- and 200-joint snakes: the Jacobians' cost grows linearly (time(chain200) /
/// time(chain20) ≤ 11).
fn long_chains(c: &mut Criterion) {
    for joints in [20, 200] {
        let (snake, q) = snake(joints);
        let mut out = Jacobian::zeros(joints as usize);
        c.bench_function(&format!("jacobian/spatial/chain{joints}"), |b| {
            b.iter(|| snake.spatial_jacobian_into(black_box(&q), &mut out).map(|g| g.translation.x))
        });
        c.bench_function(&format!("jacobian/geometric/chain{joints}"), |b| {
            b.iter(|| snake.geometric_jacobian_into(black_box(&q), &mut out).map(|g| g.translation.x))
        });
    }
    let (snake, q) = snake(200);
    let options = AnalysisOptions::default();
    c.bench_function("analyze/chain200", |b| b.iter(|| snake.analyze(black_box(&q), &options).map(|a| a.rank)));
}

criterion_group!(benches, jacobians, maps, long_chains);
criterion_main!(benches);
