//! The pieces of `Chain::analyze` timed one by one, to see where its time goes: the main SVD
//! with both factors (`svd_full`) and with the rotations' factor only where the matrix is
//! rank-deficient (`svd_lazy`, what `analyze` takes), the linear and angular velocity
//! ellipsoids (`ellipsoids`: the two 3-row blocks' Gram matrices in closed form), and the
//! pattern tests on the joint axes (`patterns`).
//!
//! `cargo bench --bench analyze_parts -- --output-format bencher`

mod common;

use common::{PANDA_Q, UR5_Q, chain};
use criterion::{Criterion, criterion_group, criterion_main};
use jaclab::kinematics::ellipsoid::block_ellipsoid;
use jaclab::kinematics::small_svd::{small_svd, small_svd_beyond_rank};
use jaclab::kinematics::{Jacobian, singularity::detect_patterns};
use std::hint::black_box;

fn analyze_parts(c: &mut Criterion) {
    for (name, q) in [("ur5", &UR5_Q[..]), ("panda", &PANDA_Q[..])] {
        let robot = chain(name);
        let mut j = Jacobian::zeros(q.len());
        let (Ok(_), Ok(axes)) = (robot.geometric_jacobian_into(q, &mut j), robot.joint_axes(q)) else {
            panic!("{name}: the Jacobian and the axes at the bench pose");
        };
        let cols: Vec<[f64; 6]> = (0..q.len()).map(|c| std::array::from_fn(|r| j[(r, c)])).collect();
        c.bench_function(&format!("analyze_parts/svd_full/{name}"), |b| {
            b.iter(|| small_svd(black_box(&cols), 0, 6, 1e-9).map(|s| s.singular_values()[0]))
        });
        c.bench_function(&format!("analyze_parts/svd_lazy/{name}"), |b| {
            b.iter(|| small_svd_beyond_rank(black_box(&cols), 0, 6, 1e-9).map(|s| s.singular_values()[0]))
        });
        let centre = nalgebra::Vector3::zeros();
        c.bench_function(&format!("analyze_parts/ellipsoids/{name}"), |b| {
            b.iter(|| {
                let linear = block_ellipsoid(black_box(&cols), 0, &centre).map(|e| e.semi_axes[0]);
                let angular = block_ellipsoid(black_box(&cols), 3, &centre).map(|e| e.semi_axes[0]);
                (linear, angular)
            })
        });
        c.bench_function(&format!("analyze_parts/patterns/{name}"), |b| {
            b.iter(|| detect_patterns(black_box(&axes), 1e-9).len())
        });
    }
}
criterion_group!(benches, analyze_parts);
criterion_main!(benches);
