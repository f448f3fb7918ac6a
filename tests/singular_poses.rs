//! `analyze` on known singular poses, and the resolved-rate controller driving a tool along a
//! straight line without inverse kinematics.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use common::robot;
use jaclab::kinematics::resolved_rate::{RateSolver, joint_rates, resolved_rate_step};
use jaclab::kinematics::singularity::PatternKind;
use jaclab::kinematics::{AnalysisOptions, RowSet};
use nalgebra::{DMatrix, DVector, Vector3};

fn names(chain: &jaclab::kinematics::Chain, joints: &[usize]) -> Vec<String> {
    joints.iter().map(|&j| chain.joints()[j].name.clone()).collect()
}

#[test]
fn puma_wrist_singularity_at_q5_zero() {
    let chain = robot("puma560");
    let q = [0.3, 0.5, -0.4, 0.7, 0.0, -0.2];
    let a = chain.analyze(&q, &AnalysisOptions::default()).unwrap();
    assert_eq!(a.rank, 5);
    assert!(a.singular);
    assert!(a.condition_number.is_infinite());
    assert!(*a.singular_values.last().unwrap() < 1e-12);
    let collinear: Vec<_> = a.patterns.iter().filter(|p| p.kind == PatternKind::CollinearRevolute).collect();
    assert_eq!(collinear.len(), 1);
    assert_eq!(names(&chain, &collinear[0].joints), ["q4", "q6"]);
    // The self-motion: q4 and q6 turn against each other.
    assert_eq!(a.null_space.len(), 1);
    let n = &a.null_space[0];
    let s = std::f64::consts::FRAC_1_SQRT_2;
    for (value, expected) in n.iter().zip([0.0, 0.0, 0.0, s, 0.0, -s]) {
        assert!((value.abs() - expected.abs()).abs() < 1e-12 && value * expected >= -1e-15, "{n:?}");
    }
    // The arm is fine, the wrist is not: det J₂₂ = 0, det J₁₁ ≠ 0.
    let w = a.wrist.unwrap();
    assert!(w.det_j22.abs() < 1e-12 && w.det_j11.abs() > 1e-3, "{w:?}");
    // The lost direction is a twist the wrist cannot make: J lost = 0 in the left null space sense.
    let j = chain.geometric_jacobian(&q).unwrap();
    let lost = DVector::from_vec(a.lost_directions[0].clone());
    let residual = j.transpose() * lost;
    assert!(residual.norm() < 1e-12);
    // And a regular pose next to it is regular.
    let regular = chain.analyze(&[0.3, 0.5, -0.4, 0.7, 0.3, -0.2], &AnalysisOptions::default()).unwrap();
    assert_eq!(regular.rank, 6);
    assert!(!regular.singular && regular.condition_number.is_finite() && regular.patterns.is_empty());
}

#[test]
fn ur5_elbow_singularity_at_q3_zero() {
    let chain = robot("ur5");
    let q = [0.2, -1.0, 0.0, -0.8, 1.1, 0.4];
    let a = chain.analyze(&q, &AnalysisOptions::default()).unwrap();
    assert_eq!(a.rank, 5);
    assert!(a.singular);
    let coplanar: Vec<_> = a.patterns.iter().filter(|p| p.kind == PatternKind::ParallelCoplanar).collect();
    assert_eq!(coplanar.len(), 1, "{:?}", a.patterns);
    assert_eq!(names(&chain, &coplanar[0].joints), ["shoulder_lift", "elbow", "wrist_1"]);
    let bent = chain.analyze(&[0.2, -1.0, 0.6, -0.8, 1.1, 0.4], &AnalysisOptions::default()).unwrap();
    assert_eq!(bent.rank, 6);
    assert!(bent.patterns.is_empty());
}

#[test]
fn planar2r_stretched_loses_the_radial_direction() {
    let chain = robot("planar2r");
    let options = AnalysisOptions { rows: RowSet::Linear, ..Default::default() };
    let a = chain.analyze(&[0.0, 0.0], &options).unwrap();
    assert_eq!(a.singular_values.len(), 2);
    assert!((a.singular_values[0] - 5f64.sqrt()).abs() < 1e-14);
    assert!(a.singular_values[1] < 1e-15);
    assert_eq!(a.rank, 1);
    assert!(a.singular);
    assert!(a.manipulability.abs() < 1e-15);
    // Lost: the radial x direction (and z, which a planar arm never reaches).
    assert_eq!(a.lost_directions.len(), 2);
    assert!(a.lost_directions.iter().any(|d| (d[0].abs() - 1.0).abs() < 1e-14));
    assert!(a.lost_directions.iter().any(|d| (d[2].abs() - 1.0).abs() < 1e-14));
    // Null space: (−1, 2)/√5 keeps the tool still to first order (sign: largest entry positive).
    let n = &a.null_space[0];
    assert!((n[0] + 1.0 / 5f64.sqrt()).abs() < 1e-14 && (n[1] - 2.0 / 5f64.sqrt()).abs() < 1e-14, "{n:?}");
    // Velocity ellipsoid is flat, force ellipsoid finite.
    let e = a.ellipsoids.linear_velocity;
    assert!(e.semi_axes[1] < 1e-15 && e.semi_axes[2] == 0.0);
    assert!(a.ellipsoids.force.semi_axes.iter().all(|s| s.is_finite() && *s > 0.0));
    // Bent, the same rows have full rank 2.
    let bent = chain.analyze(&[0.0, 1.0], &options).unwrap();
    assert_eq!(bent.rank, 2);
    assert!(!bent.singular);
    assert!((bent.manipulability - 1f64.sin()).abs() < 1e-14);
}

#[test]
fn four_parallel_and_four_intersecting_patterns() {
    // UR5 with wrist 2 at zero: axes 2, 3, 4 and 6 are all parallel.
    let chain = robot("ur5");
    let a = chain.analyze(&[0.2, -1.0, 0.5, -0.8, 0.0, 0.4], &AnalysisOptions::default()).unwrap();
    let four: Vec<_> = a.patterns.iter().filter(|p| p.kind == PatternKind::FourParallel).collect();
    assert_eq!(four.len(), 1, "{:?}", a.patterns);
    assert_eq!(names(&chain, &four[0].joints), ["shoulder_lift", "elbow", "wrist_1", "wrist_3"]);
    assert!(a.singular);
    // Elbow with the wrist centre on the base axis: axis 1 meets the three wrist axes
    // (Spong's shoulder singularity, a2 c2 + a3 c23 = 0).
    let elbow = robot("elbow");
    let q2: f64 = 0.6;
    let q3 = (-(0.5 * q2.cos()) / 0.5).acos() - q2; // a2 c2 + a3 c23 = 0 with a2 = a3 = 0.5
    let a = elbow.analyze(&[0.1, q2, q3, 0.3, 0.8, 0.2], &AnalysisOptions::default()).unwrap();
    let hit: Vec<_> = a.patterns.iter().filter(|p| p.kind == PatternKind::FourIntersecting).collect();
    assert_eq!(hit.len(), 1, "{:?}", a.patterns);
    assert_eq!(names(&elbow, &hit[0].joints), ["q1", "q4", "q5", "q6"]);
    assert!(a.wrist.unwrap().det_j11.abs() < 1e-12);
    assert!(a.singular);
}

#[test]
fn resolved_rate_drives_the_tool_along_a_straight_line() {
    let chain = robot("ur5");
    let mut q = vec![0.3, -1.2, 1.5, -1.6, -1.4, 0.2];
    let start = chain.base_from_tool(&q).unwrap();
    let p0 = start.translation.vector;
    let direction = Vector3::new(0.1, -0.15, 0.05);
    let (steps, dt, gain) = (400, 0.005, 10.0);
    let mut worst: f64 = 0.0;
    for k in 1..=steps {
        let t = k as f64 * dt;
        let g = chain.base_from_tool(&q).unwrap();
        // Track p(t) = p0 + direction·t and hold the start orientation (feedback on both).
        let target = p0 + direction * t;
        let position_error = target - g.translation.vector;
        let orientation_error = (start.rotation * g.rotation.inverse()).scaled_axis();
        let v = direction + position_error * gain;
        let w = orientation_error * gain;
        let twist = DVector::from_vec(vec![v.x, v.y, v.z, w.x, w.y, w.z]);
        let (next, _qd) =
            resolved_rate_step(&chain, &q, &twist, RowSet::All, dt, RateSolver::PseudoInverse { tolerance: 1e-9 })
                .unwrap();
        q = next;
        let p = chain.base_from_tool(&q).unwrap().translation.vector;
        // Distance from the ideal line.
        let rel = p - p0;
        let off_line = (rel - direction.normalize() * rel.dot(&direction.normalize())).norm();
        worst = worst.max(off_line);
    }
    let end = chain.base_from_tool(&q).unwrap();
    let travelled = end.translation.vector - p0;
    assert!((travelled - direction * (steps as f64 * dt)).norm() < 1e-3, "{travelled}");
    assert!(worst < 1e-4, "left the line by {worst} m");
    let turned = (start.rotation * end.rotation.inverse()).angle();
    assert!(turned < 1e-4, "orientation drifted by {turned} rad");
}

#[test]
fn damped_least_squares_stays_bounded_at_a_singularity() {
    let chain = robot("planar2r");
    let j = chain.geometric_jacobian(&[0.0, 1e-7]).unwrap();
    let jv = DMatrix::from_fn(2, 2, |r, c| j[(r, c)]);
    let twist = DVector::from_vec(vec![1.0, 0.0]); // radial, the nearly lost direction
    let pinv = joint_rates(&jv, &twist, RateSolver::PseudoInverse { tolerance: 1e-12 }).unwrap();
    let dls = joint_rates(&jv, &twist, RateSolver::DampedLeastSquares { damping: 0.05 }).unwrap();
    assert!(pinv.norm() > 1e6, "pseudo-inverse blows up near the singularity: {}", pinv.norm());
    assert!(dls.norm() < 50.0, "damped least squares stays bounded: {}", dls.norm());
    // Away from singularities DLS with tiny damping equals the pseudo-inverse.
    let j = chain.geometric_jacobian(&[0.3, 1.2]).unwrap();
    let jv = DMatrix::from_fn(2, 2, |r, c| j[(r, c)]);
    let a = joint_rates(&jv, &twist, RateSolver::PseudoInverse { tolerance: 1e-12 }).unwrap();
    let b = joint_rates(&jv, &twist, RateSolver::DampedLeastSquares { damping: 1e-9 }).unwrap();
    assert!((a - b).norm() < 1e-12);
    assert!(joint_rates(&jv, &twist, RateSolver::DampedLeastSquares { damping: 0.0 }).is_err());
}

#[test]
fn builtin_poses_are_what_they_are_named() {
    for robot in jaclab::robots::builtin::BUILTINS {
        let chain = robot.chain(&[]).unwrap();
        assert_eq!(robot.poses[0].0, "home", "{}", robot.name);
        let options = AnalysisOptions { rows: robot.task_rows, ..Default::default() };
        for (name, q) in robot.poses {
            let a = chain.analyze(q, &options).unwrap();
            if *name == "home" {
                assert!(!a.singular, "{} home is singular", robot.name);
            } else {
                assert!(a.singular, "{} pose '{name}' is not singular: {:?}", robot.name, a.singular_values);
            }
        }
    }
}

/// `σ_min` of the task rows of `chain`'s geometric Jacobian at `q`, by nalgebra's SVD.
fn task_sigma_min(chain: &jaclab::kinematics::Chain, q: &[f64], rows: RowSet) -> f64 {
    let j = chain.geometric_jacobian(q).unwrap();
    let (start, count) = rows.range();
    let task = DMatrix::from_fn(count, j.ncols(), |r, c| j[(start + r, c)]);
    task.singular_values().iter().copied().fold(f64::INFINITY, f64::min)
}

#[test]
fn snap_from_random_poses_of_every_built_in_is_singular_and_no_single_joint_move_is_nearer() {
    use jaclab::kinematics::snap::SnapOptions;
    let mut rng = common::Rng::new(2026);
    for spec in jaclab::robots::builtin::BUILTINS {
        let chain = spec.chain(&[]).unwrap();
        let rows = spec.task_rows;
        let limits: Vec<(f64, f64)> = chain.dofs().iter().map(jaclab::kinematics::joint_map::default_range).collect();
        for _ in 0..2 {
            let q: Vec<f64> = limits.iter().map(|&(lo, hi)| rng.uniform(lo.max(-3.0), hi.min(3.0))).collect();
            let options = SnapOptions { rows, ..Default::default() };
            let Some(snap) = chain.nearest_singularity(&q, &options).unwrap() else {
                panic!("{}: every built-in has singular poses", spec.name)
            };
            assert!(task_sigma_min(&chain, &snap.q, rows) <= 1e-9, "{}: not singular at {:?}", spec.name, snap.q);
            assert!(
                snap.q.iter().zip(&limits).all(|(x, (lo, hi))| *x >= lo - 1e-12 && *x <= hi + 1e-12),
                "{}: outside the limits",
                spec.name
            );
            // An independent scan of every single-joint move: where det of a square task
            // Jacobian changes sign between two samples, a singular pose lies between them.
            let (_, m) = rows.range();
            if m != chain.dof_count() {
                continue;
            }
            let det = |p: &[f64]| {
                let j = chain.geometric_jacobian(p).unwrap();
                let (start, count) = rows.range();
                DMatrix::from_fn(count, j.ncols(), |r, c| j[(start + r, c)]).determinant()
            };
            let samples = 1500;
            for (k, &(lo, hi)) in limits.iter().enumerate() {
                let spacing = (hi - lo) / samples as f64;
                let mut moved = q.clone();
                let mut previous: Option<f64> = None;
                for s in 0..=samples {
                    moved[k] = lo + spacing * s as f64;
                    let d = det(&moved);
                    if let Some(p) = previous
                        && (p > 0.0) != (d > 0.0)
                        && p.abs().max(d.abs()) > 1e-9
                    {
                        let far = (moved[k] - q[k]).abs().max((moved[k] - spacing - q[k]).abs());
                        assert!(
                            snap.distance <= far + 1e-9,
                            "{}: moving q{} alone reaches a singular pose within {far}, snap found {}",
                            spec.name,
                            k + 1,
                            snap.distance
                        );
                    }
                    previous = Some(d);
                }
            }
        }
    }
}
