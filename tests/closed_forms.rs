//! The seed note's closed forms and Spong's textbook results, at random lengths and poses.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use common::robot;
use jaclab::robots::builtin;
use proptest::prelude::*;

proptest! {
    /// Seed Ex. 1: the SCARA's spatial Jacobian, column by column.
    #[test]
    fn scara_spatial_jacobian_is_the_seed_closed_form(
        l0 in 0.05f64..2.0, l1 in 0.05f64..2.0, l2 in 0.05f64..2.0,
        t1 in -3.1f64..3.1, t2 in -3.1f64..3.1, t3 in -3.1f64..3.1, t4 in -1.0f64..1.0,
    ) {
        let chain = builtin::scara(l0, l1, l2).unwrap();
        let js = chain.spatial_jacobian(&[t1, t2, t3, t4]).unwrap();
        let (s1, c1) = t1.sin_cos();
        let (s12, c12) = (t1 + t2).sin_cos();
        #[rustfmt::skip]
        let expected = [
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [l1 * c1, l1 * s1, 0.0, 0.0, 0.0, 1.0],
            [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, 0.0, 0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        ];
        for (c, column) in expected.iter().enumerate() {
            for (r, value) in column.iter().enumerate() {
                prop_assert!((js[(r, c)] - value).abs() < 1e-14, "J[{r},{c}] = {} vs {value}", js[(r, c)]);
            }
        }
        // The home pose of the seed: g_st(0) = (I, (0, l1 + l2, l0)).
        let home = chain.base_from_tool(&[0.0; 4]).unwrap();
        prop_assert!((home.translation.vector - nalgebra::Vector3::new(0.0, l1 + l2, l0)).norm() < 1e-14);
    }

    /// Spong's two-link planar arm: J = [[−a1 s1 − a2 s12, −a2 s12], [a1 c1 + a2 c12, a2 c12], 0, 0, 0, [1, 1]].
    #[test]
    fn planar2r_geometric_jacobian_is_spongs(
        a1 in 0.05f64..3.0, a2 in 0.05f64..3.0, t1 in -3.1f64..3.1, t2 in -3.1f64..3.1,
    ) {
        let chain = builtin::planar2r(a1, a2).unwrap();
        let j = chain.geometric_jacobian(&[t1, t2]).unwrap();
        let (s1, c1) = t1.sin_cos();
        let (s12, c12) = (t1 + t2).sin_cos();
        #[rustfmt::skip]
        let expected = [
            [-a1 * s1 - a2 * s12, -a2 * s12],
            [a1 * c1 + a2 * c12, a2 * c12],
            [0.0, 0.0], [0.0, 0.0], [0.0, 0.0],
            [1.0, 1.0],
        ];
        for (r, row) in expected.iter().enumerate() {
            for (c, value) in row.iter().enumerate() {
                prop_assert!((j[(r, c)] - value).abs() < 1e-14, "J[{r},{c}] = {} vs {value}", j[(r, c)]);
            }
        }
        // Manipulability of the position rows is |a1 a2 s2| (Spong / Yoshikawa).
        let a = chain.analyze(&[t1, t2], &jaclab::kinematics::AnalysisOptions {
            rows: jaclab::kinematics::RowSet::Linear, ..Default::default()
        }).unwrap();
        prop_assert!((a.manipulability - (a1 * a2 * t2.sin()).abs()).abs() < 1e-12);
    }

    /// Spong's elbow manipulator with spherical wrist: det J₁₁ = a2 a3 s3 (a2 c2 + a3 c23) up to
    /// sign, det J₂₂ = ±s5, and det J = det J₁₁ det J₂₂.
    #[test]
    fn elbow_decoupling_matches_spong(
        a2 in 0.1f64..1.0, a3 in 0.1f64..1.0,
        q in proptest::array::uniform6(-3.0f64..3.0),
    ) {
        let chain = builtin::elbow(0.4, a2, a3, 0.1).unwrap();
        let a = chain.analyze(&q, &Default::default()).unwrap();
        let w = a.wrist.expect("the elbow has a spherical wrist");
        let expected = a2 * a3 * q[2].sin() * (a2 * q[1].cos() + a3 * (q[1] + q[2]).cos());
        prop_assert!((w.det_j11.abs() - expected.abs()).abs() < 1e-12, "{} vs {expected}", w.det_j11);
        prop_assert!((w.det_j22.abs() - q[4].sin().abs()).abs() < 1e-12);
        prop_assert!((w.det_j - w.det_j11 * w.det_j22).abs() < 1e-12);
    }
}

/// Robotics Toolbox's PUMA 560 at `qz`: the tool sits at (a2 + a3, −d3, d1 + d4).
#[test]
fn puma_zero_pose_matches_the_toolbox_geometry() {
    let chain = robot("puma560");
    let p = chain.base_from_tool(&[0.0; 6]).unwrap().translation.vector;
    assert!((p - nalgebra::Vector3::new(0.4318 + 0.0203, -0.15005, 26.45 * 0.0254 + 0.4318)).norm() < 1e-14, "{p}");
}

/// UR5 at zero: the published DH puts the flange at (a2 + a3, −(d4 + d6), d1 − d5).
#[test]
fn ur5_zero_pose_matches_the_published_dh() {
    let chain = robot("ur5");
    let p = chain.base_from_tool(&[0.0; 6]).unwrap().translation.vector;
    let expected = nalgebra::Vector3::new(-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465);
    assert!((p - expected).norm() < 1e-14, "{p} vs {expected}");
}

/// Panda at zero: flange at (a7, 0, d1 + d3 + d5 − flange) pointing down.
#[test]
fn panda_zero_pose_matches_franka_dh() {
    let chain = robot("panda");
    let g = chain.base_from_tool(&[0.0; 7]).unwrap();
    let expected = nalgebra::Vector3::new(0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107);
    assert!((g.translation.vector - expected).norm() < 1e-14, "{}", g.translation.vector);
    let z = g.rotation * nalgebra::Vector3::z();
    assert!((z + nalgebra::Vector3::z()).norm() < 1e-14);
}

/// Stanford arm: q3 is a pure extension along the boom, so ∂p/∂q3 = z₂ has unit length and
/// the translation grows by exactly Δq3.
#[test]
fn stanford_prismatic_joint_extends_the_boom() {
    let chain = robot("stanford");
    let q = [0.3, -0.7, 0.5, 0.2, 0.4, -0.1];
    let mut q2 = q;
    q2[2] += 0.25;
    let p1 = chain.base_from_tool(&q).unwrap().translation.vector;
    let p2 = chain.base_from_tool(&q2).unwrap().translation.vector;
    assert!(((p2 - p1).norm() - 0.25).abs() < 1e-14);
    let j = chain.geometric_jacobian(&q).unwrap();
    let column: Vec<f64> = j.column(2).iter().copied().collect();
    assert!(((column[0].powi(2) + column[1].powi(2) + column[2].powi(2)).sqrt() - 1.0).abs() < 1e-14);
    assert_eq!(&column[3..], &[0.0, 0.0, 0.0]);
}
