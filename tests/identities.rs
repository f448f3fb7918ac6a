//! Identities that tie the independent computations together: `Jˢ = Ad(g) Jᵇ`, the
//! reference-point shift between spatial and geometric, body = geometric in tool axes,
//! local-frame and PoE forward kinematics, and spherical-wrist decoupling.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use common::{Rng, all_robots, max_diff, robot};
use jaclab::kinematics::jacobian::{GeometricReference, rotate_rows, shift_reference_point};
use jaclab::kinematics::se3::adjoint;
use jaclab::kinematics::{Jacobian, JacobianKind, ReferenceFrame};
use proptest::prelude::*;

fn adjoint_identity_holds(name: &str, q: &[f64]) -> Result<(), TestCaseError> {
    let chain = robot(name);
    let js = chain.spatial_jacobian(q).unwrap();
    let jb = chain.body_jacobian(q).unwrap();
    let g = chain.base_from_tool(q).unwrap();
    let mapped = adjoint(&g) * &jb;
    let d = (mapped - &js).abs().max();
    prop_assert!(d < 1e-13, "{name}: Jˢ − Ad(g)Jᵇ = {d}");
    Ok(())
}

proptest! {
    #[test]
    fn adjoint_identity_ur5(q in proptest::array::uniform6(-6.0f64..6.0)) {
        adjoint_identity_holds("ur5", &q)?;
    }

    #[test]
    fn adjoint_identity_panda(q in proptest::array::uniform7(-3.0f64..3.0)) {
        adjoint_identity_holds("panda", &q)?;
    }

    #[test]
    fn adjoint_identity_stanford(q in proptest::array::uniform6(-3.0f64..3.0)) {
        adjoint_identity_holds("stanford", &q)?;
    }

    #[test]
    fn adjoint_identity_scara(q in proptest::array::uniform4(-3.0f64..3.0)) {
        adjoint_identity_holds("scara", &q)?;
    }

    /// The geometric Jacobian is the spatial one with its reference point moved from the base
    /// origin to the tool origin: v = vˢ + ω × p.
    #[test]
    fn geometric_is_spatial_at_the_tool_origin(q in proptest::array::uniform6(-3.0f64..3.0)) {
        for name in ["puma560", "ur5", "elbow"] {
            let chain = robot(name);
            let mut js = chain.spatial_jacobian(&q).unwrap();
            let p = chain.base_from_tool(&q).unwrap().translation.vector;
            shift_reference_point(&mut js, &p);
            let j = chain.geometric_jacobian(&q).unwrap();
            prop_assert!(max_diff(&js, &j) < 1e-13);
        }
    }
}

#[test]
fn body_is_geometric_in_tool_axes() {
    let mut rng = Rng::new(10);
    for chain in all_robots() {
        for _ in 0..10 {
            let q = rng.pose(&chain);
            let reference = GeometricReference { frame: ReferenceFrame::Tool, ..Default::default() };
            let j_tool = chain.jacobian(JacobianKind::Geometric, &q, &reference, 1e-9).unwrap();
            let jb = chain.body_jacobian(&q).unwrap();
            assert!(max_diff(&j_tool, &jb) < 1e-13, "{}", chain.name());
            // And rotating back with the note's block-diagonal R gives the base-axes J.
            let r = chain.base_from_tool(&q).unwrap().rotation.to_rotation_matrix().into_inner();
            let mut back = jb.clone();
            rotate_rows(&mut back, &r);
            assert!(max_diff(&back, &chain.geometric_jacobian(&q).unwrap()) < 1e-13);
        }
    }
}

#[test]
fn local_and_poe_forward_kinematics_agree() {
    let mut rng = Rng::new(11);
    for chain in all_robots() {
        for _ in 0..20 {
            let q = rng.pose(&chain);
            let a = chain.base_from_tool(&q).unwrap().to_homogeneous();
            let b = chain.base_from_tool_poe(&q).unwrap().to_homogeneous();
            assert!((a - b).abs().max() < 1e-14, "{}", chain.name());
        }
    }
}

#[test]
fn into_forms_overwrite_stale_contents() {
    let chain = robot("panda");
    let q = [0.1, 0.2, 0.3, -1.0, 0.5, 1.2, -0.4];
    let mut out = Jacobian::from_element(7, 42.0);
    chain.spatial_jacobian_into(&q, &mut out).unwrap();
    assert_eq!(out, chain.spatial_jacobian(&q).unwrap());
    let mut out = Jacobian::from_element(7, 42.0);
    chain.geometric_jacobian_into(&q, &mut out).unwrap();
    assert_eq!(out, chain.geometric_jacobian(&q).unwrap());
    let mut wrong = Jacobian::zeros(6);
    assert!(chain.body_jacobian_into(&q, &mut wrong).is_err());
}

#[test]
fn wrist_decoupling_identity_on_every_spherical_wrist() {
    let mut rng = Rng::new(12);
    for name in ["puma560", "elbow", "stanford"] {
        let chain = robot(name);
        for _ in 0..20 {
            let q = rng.pose(&chain);
            let a = chain.analyze(&q, &Default::default()).unwrap();
            let w = a.wrist.unwrap_or_else(|| panic!("{name} has a spherical wrist"));
            assert!((w.det_j - w.det_j11 * w.det_j22).abs() < 1e-12, "{name}: {w:?}");
            let j = chain.geometric_jacobian(&q).unwrap();
            let det = nalgebra::DMatrix::from_iterator(6, 6, j.iter().copied()).determinant();
            assert!((det - w.det_j).abs() < 1e-12);
        }
    }
    // UR5 and Panda have no spherical wrist.
    assert!(robot("ur5").analyze(&[0.1, -1.0, 1.0, 0.3, 0.5, 0.2], &Default::default()).unwrap().wrist.is_none());
    let panda_q = [0.1, -0.3, 0.2, -1.5, 0.3, 1.4, 0.2];
    assert!(robot("panda").analyze(&panda_q, &Default::default()).unwrap().wrist.is_none());
}
