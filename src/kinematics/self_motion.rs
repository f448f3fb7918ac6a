//! Null-space self-motion: the joints move while the tool pose (or its position, or its
//! orientation, by the rows asked for) stays put.
//!
//! Each step moves `step` along a unit null-space direction of the task Jacobian (the one
//! that continues the previous step: the previous direction projected onto the new null
//! space), then corrects the drift by Gauss–Newton on the task error
//! (`q ← q + J⁺ e`, `e = [p₀ − p; log(R₀ Rᵀ)]`) until it is below 1e-13. The walk stops at a
//! joint limit, or at a singularity: where the task Jacobian loses rank, where the correction
//! fails or jumps, or where `det [J; Nᵀ]` changes sign between two steps (a singularity
//! crossed between samples).

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

use super::KinematicsError;
use super::chain::Chain;
use super::singularity::RowSet;
use super::snap::{distance, task_jacobian};

/// Options of [`Chain::self_motion`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfMotionOptions {
    /// The task rows held.
    pub rows: RowSet,
    /// Number of steps.
    pub steps: usize,
    /// Joint-space length of a step (rad, m).
    pub step: f64,
    /// `1` or `-1`: which way along the first null-space direction.
    pub direction: f64,
    /// Rank tolerance of the task Jacobian.
    pub tolerance: f64,
}

impl Default for SelfMotionOptions {
    fn default() -> Self {
        Self { rows: RowSet::All, steps: 200, step: 0.01, direction: 1.0, tolerance: super::DEFAULT_RANK_TOLERANCE }
    }
}

/// Why a walk ended early.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Stop {
    /// A joint reached its limit (the joint's name).
    JointLimit(String),
    /// The task Jacobian lost rank.
    Singular,
}

/// A self-motion path.
#[derive(Debug, Clone, PartialEq)]
pub struct SelfMotion {
    /// The poses, the start first.
    pub q: Vec<Vec<f64>>,
    /// Largest position drift of the tool over the path (m).
    pub position_drift: f64,
    /// Largest orientation drift (rad).
    pub orientation_drift: f64,
    /// Joint-space length of the path.
    pub path_length: f64,
    /// Why it stopped before `steps`, if it did.
    pub stopped: Option<Stop>,
}

/// The rotation vector of `a · b⁻¹` (what turns `b` into `a`), base axes.
fn rotation_vector(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> Vector3<f64> {
    (a * b.inverse()).scaled_axis()
}

/// The null space of `j` (orthonormal columns: the right singular vectors beyond the rank,
/// from the full SVD), the rank, and the smallest of the kept singular values.
fn null_space(j: &DMatrix<f64>, tolerance: f64) -> Result<(DMatrix<f64>, usize, f64), KinematicsError> {
    let n = j.ncols();
    let svd = super::svd::full_svd(j)?;
    let rank = svd.singular_values.iter().filter(|s| **s > tolerance).count();
    let weakest = if rank == 0 { 0.0 } else { svd.singular_values[rank - 1] };
    Ok((svd.v.columns(rank, n - rank).into_owned(), rank, weakest))
}

/// `null`'s columns with their signs chosen to follow `previous`'s (a one-dimensional null
/// space keeps its orientation from step to step).
fn align(null: &DMatrix<f64>, previous: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = null.clone();
    if null.ncols() == previous.ncols() {
        for c in 0..null.ncols() {
            if null.column(c).dot(&previous.column(c)) < 0.0 {
                out.column_mut(c).neg_mut();
            }
        }
    }
    out
}

impl Chain {
    /// Walks the self-motion manifold from `q0` (see the module documentation). Errors where
    /// there is no null space at `q0` ([`KinematicsError::NoNullSpace`]).
    pub fn self_motion(&self, q0: &[f64], options: &SelfMotionOptions) -> Result<SelfMotion, KinematicsError> {
        self.check_q(q0)?;
        if !(options.step.is_finite() && options.step > 0.0 && options.step <= 1.0) {
            return Err(KinematicsError::BadTolerance { what: "the step (at most 1)", value: options.step });
        }
        let (_, m) = options.rows.range();
        let task = |q: &[f64]| -> Result<DMatrix<f64>, KinematicsError> { task_jacobian(self, q, options.rows) };
        let (null0, rank0, _) = null_space(&task(q0)?, options.tolerance)?;
        if null0.ncols() == 0 {
            return Err(KinematicsError::NoNullSpace {
                rows: options.rows.labels().join(", "),
                dof: self.dof_count(),
                rank: rank0,
            });
        }
        let goal = self.base_from_tool(q0)?;
        let (p0, r0) = (goal.translation.vector, goal.rotation);
        let error = |q: &[f64]| -> Result<DVector<f64>, KinematicsError> {
            let g = self.base_from_tool(q)?;
            let dp = p0 - g.translation.vector;
            let dr = rotation_vector(&r0, &g.rotation);
            let full = [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z];
            let (start, count) = options.rows.range();
            Ok(DVector::from_column_slice(&full[start..start + count]))
        };
        let drift = |q: &[f64]| -> Result<(f64, f64), KinematicsError> {
            let g = self.base_from_tool(q)?;
            let dp = (p0 - g.translation.vector).norm();
            let dr = rotation_vector(&r0, &g.rotation).norm();
            Ok(match options.rows {
                RowSet::All => (dp, dr),
                RowSet::Linear => (dp, 0.0),
                RowSet::Angular => (0.0, dr),
            })
        };
        let mut path = vec![q0.to_vec()];
        let mut q = q0.to_vec();
        let mut previous: Option<DVector<f64>> = None;
        let (mut position_drift, mut orientation_drift, mut path_length) = (0.0f64, 0.0f64, 0.0);
        let mut stopped = None;
        // Crossing a singularity flips the sign of det [J; Nᵀ] (square when J has full row rank).
        let side = |j: &DMatrix<f64>, null: &DMatrix<f64>| -> Option<f64> {
            // Only for a one-dimensional null space, whose basis the walk keeps oriented.
            (null.ncols() == 1 && j.nrows() + 1 == j.ncols() && rank0 == m).then(|| {
                let mut stacked = DMatrix::zeros(j.ncols(), j.ncols());
                stacked.rows_mut(0, j.nrows()).copy_from(j);
                stacked.rows_mut(j.nrows(), null.ncols()).copy_from(&null.transpose());
                stacked.determinant().signum()
            })
        };
        let mut previous_null = null0.clone();
        let mut previous_side = side(&task(q0)?, &null0);
        for _ in 0..options.steps {
            let (null, rank, _) = null_space(&task(&q)?, options.tolerance)?;
            if rank < rank0 || null.ncols() == 0 {
                stopped = Some(Stop::Singular);
                break;
            }
            let direction = match &previous {
                Some(prev) => {
                    let projected = &null * (null.transpose() * prev);
                    if projected.norm() < 1e-9 { null.column(0).into_owned() } else { projected.normalize() }
                }
                None => {
                    // Canonical sign: the largest component positive, then the asked direction.
                    let v = null.column(0).into_owned();
                    let big = v.iter().copied().fold(0.0f64, |a, x| if x.abs() > a.abs() + 1e-12 { x } else { a });
                    v * big.signum() * options.direction.signum()
                }
            };
            let mut next: Vec<f64> = q.iter().zip(direction.iter()).map(|(x, d)| x + options.step * d).collect();
            let mut converged = false;
            for _ in 0..30 {
                let e = error(&next)?;
                if e.norm() < 1e-13 {
                    converged = true;
                    break;
                }
                let j = task(&next)?;
                let Ok(j_pinv) = j.pseudo_inverse(options.tolerance) else { break };
                let dq = j_pinv * e;
                for (x, d) in next.iter_mut().zip(dq.iter()) {
                    *x += d;
                }
            }
            // The correction failed or jumped (to another branch): a singularity is near.
            let jump = distance(&next, &q) > 2.0 * options.step;
            if !converged || jump || !next.iter().all(|x| x.is_finite()) {
                stopped = Some(Stop::Singular);
                break;
            }
            let j_next = task(&next)?;
            let (null_next, _, _) = null_space(&j_next, options.tolerance)?;
            // Keep the basis continuous before comparing sides (flip its columns to follow).
            let aligned = align(&null_next, &previous_null);
            let now_side = side(&j_next, &aligned);
            if let (Some(before), Some(now)) = (previous_side, now_side)
                && before != now
            {
                stopped = Some(Stop::Singular);
                break;
            }
            previous_side = now_side;
            previous_null = aligned;
            if let Some((dof, _)) = self
                .dofs()
                .iter()
                .zip(&next)
                .find(|(dof, x)| dof.limits.is_some_and(|l| **x < l.lower || **x > l.upper))
            {
                stopped = Some(Stop::JointLimit(dof.name.clone()));
                break;
            }
            let (dp, dr) = drift(&next)?;
            position_drift = position_drift.max(dp);
            orientation_drift = orientation_drift.max(dr);
            let moved = DVector::from_iterator(next.len(), next.iter().zip(&q).map(|(a, b)| a - b));
            path_length += moved.norm();
            previous = Some(if moved.norm() > 0.0 { moved.normalize() } else { direction });
            q = next;
            path.push(q.clone());
        }
        Ok(SelfMotion { q: path, position_drift, orientation_drift, path_length, stopped })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots::builtin;

    #[test]
    fn the_panda_elbow_swings_while_its_tool_stays() {
        let panda = builtin::find("panda").unwrap().chain(&[]).unwrap();
        let q0 = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
        let walk = panda.self_motion(&q0, &SelfMotionOptions { steps: 300, ..Default::default() }).unwrap();
        assert!(walk.position_drift <= 1e-9 && walk.orientation_drift <= 1e-9, "{walk:?}");
        assert!(walk.q.len() > 20 && walk.path_length > 0.2, "moved {} over {} poses", walk.path_length, walk.q.len());
        let last = walk.q.last().unwrap();
        let g0 = panda.base_from_tool(&q0).unwrap();
        let g1 = panda.base_from_tool(last).unwrap();
        assert!((g0.translation.vector - g1.translation.vector).norm() < 1e-9);
        assert!((last[0] - q0[0]).abs() > 0.05 || (last[2] - q0[2]).abs() > 0.05, "the elbow swung");
        // The other direction goes the other way.
        let back =
            panda.self_motion(&q0, &SelfMotionOptions { steps: 5, direction: -1.0, ..Default::default() }).unwrap();
        let ahead = panda.self_motion(&q0, &SelfMotionOptions { steps: 5, ..Default::default() }).unwrap();
        let d = |w: &SelfMotion| DVector::from_iterator(7, w.q[1].iter().zip(&q0).map(|(a, b)| a - b));
        assert!(d(&back).dot(&d(&ahead)) < 0.0);
    }

    #[test]
    fn a_regular_six_joint_arm_has_no_self_motion_but_its_position_does() {
        let ur5 = builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let q0 = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        assert!(matches!(
            ur5.self_motion(&q0, &SelfMotionOptions::default()),
            Err(KinematicsError::NoNullSpace { .. })
        ));
        let linear = SelfMotionOptions { rows: RowSet::Linear, steps: 100, ..Default::default() };
        let walk = ur5.self_motion(&q0, &linear).unwrap();
        assert!(walk.position_drift <= 1e-9, "{}", walk.position_drift);
        assert_eq!(walk.orientation_drift, 0.0);
        assert!(walk.path_length > 0.5);
    }
}
