//! Every Jacobian kind of every built-in robot against finite differences of forward
//! kinematics (which knows nothing of twists or adjoints).
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use common::{Numeric, Rng, all_robots, max_diff, numeric_jacobian};
use jaclab::kinematics::analytical::{euler_angles, euler_rate_matrix};
use jaclab::kinematics::jacobian::GeometricReference;
use jaclab::kinematics::{EulerConvention, JacobianKind, ReferenceFrame};
use nalgebra::Vector3;

const POSES: usize = 12;
const TOL: f64 = 1e-8;

#[test]
fn spatial_and_body_match_differences_of_g() {
    let mut rng = Rng::new(1);
    for chain in all_robots() {
        for _ in 0..POSES {
            let q = rng.pose(&chain);
            let js = chain.spatial_jacobian(&q).unwrap();
            let d = max_diff(&js, &numeric_jacobian(&chain, &q, Numeric::Spatial));
            assert!(d < TOL, "{} spatial at {q:?}: {d}", chain.name());
            let jb = chain.body_jacobian(&q).unwrap();
            let d = max_diff(&jb, &numeric_jacobian(&chain, &q, Numeric::Body));
            assert!(d < TOL, "{} body at {q:?}: {d}", chain.name());
        }
    }
}

#[test]
fn geometric_matches_differences_in_every_frame_and_point() {
    let mut rng = Rng::new(2);
    let point = Vector3::new(0.05, -0.12, 0.2);
    for chain in all_robots() {
        for _ in 0..POSES {
            let q = rng.pose(&chain);
            for (frame, tool_axes) in [(ReferenceFrame::Base, false), (ReferenceFrame::Tool, true)] {
                for p in [Vector3::zeros(), point] {
                    let reference = GeometricReference { frame, point_in_tool: p };
                    let j = chain.jacobian(JacobianKind::Geometric, &q, &reference, 1e-9).unwrap();
                    let numeric = numeric_jacobian(&chain, &q, Numeric::Geometric { point: p, tool_axes });
                    let d = max_diff(&j, &numeric);
                    assert!(d < TOL, "{} geometric {frame:?} {p:?} at {q:?}: {d}", chain.name());
                }
            }
        }
    }
}

#[test]
fn analytical_kinds_match_differences_of_euler_angles() {
    let mut rng = Rng::new(3);
    let point = Vector3::new(0.0, 0.03, 0.1);
    let mut compared = 0;
    for chain in all_robots() {
        let mut checked = 0;
        while checked < POSES {
            let q = rng.pose(&chain);
            let r = chain.base_from_tool(&q).unwrap().rotation.to_rotation_matrix().into_inner();
            for (kind, convention) in [
                (JacobianKind::AnalyticalZyz, EulerConvention::Zyz),
                (JacobianKind::AnalyticalRpy, EulerConvention::Rpy),
            ] {
                let alpha = euler_angles(&r, convention);
                // Stay clear of the representation singularity and of the ±π branch cut.
                let clear = euler_rate_matrix(&alpha, convention).determinant().abs() > 0.2
                    && alpha.iter().all(|a| a.abs() < 3.0);
                if !clear {
                    continue;
                }
                let reference = GeometricReference { frame: ReferenceFrame::Base, point_in_tool: point };
                let ja = chain.jacobian(kind, &q, &reference, 1e-9).unwrap();
                let numeric = numeric_jacobian(&chain, &q, Numeric::Analytical { point, convention });
                let d = max_diff(&ja, &numeric);
                assert!(d < 1e-7, "{} {kind:?} at {q:?}: {d}", chain.name());
                compared += 1;
            }
            checked += 1;
        }
    }
    // Most random poses are clear of both representation singularities.
    assert!(compared > 7 * POSES, "only {compared} comparisons ran");
}
