//! [`Chain::analyze`]: the whole singularity analysis of [`super::singularity`] with its
//! matrices on the stack, for chains of up to [`MAX_SMALL_COLS`] joints (every arm of the built-ins and of
//! ROS descriptions; a longer chain takes [`Chain::analyze_reference`]).
//!
//! One pass of the local transforms gives the joint axes and the geometric Jacobian together
//! (the pattern tests read the axes it computed), the Jacobian stays in stack arrays, and one
//! SVD of the analysed rows ([`super::small_svd`]) gives the singular values with both full
//! factors. The velocity ellipsoids come from each 3-row block's Gram matrix in closed form
//! ([`super::ellipsoid::block_ellipsoid`]). The pattern tests take their sets of axes as bit
//! masks ([`super::pattern_masks`]). [`Chain::analyze_into`] also reuses the vectors of a
//! previous result, so after the first pose of a batch nothing is allocated unless a pattern
//! is found (its vector of joint indices).

use nalgebra::Vector3;

use super::KinematicsError;
use super::chain::{Chain, JointKind};
use super::ellipsoid::{Ellipsoid, Ellipsoids, block_ellipsoid};
use super::forward::JointAxis;
use super::singularity::{
    AnalysisOptions, RowSet, SingularityAnalysis, canonical_sign_is_negative, detect_patterns, wrist_decoupling_with,
};
use super::small_svd::{MAX_SMALL_COLS, SmallSvd, small_svd_beyond_rank_into, small_svd_into};

/// The most joints (not degrees of freedom: mimic joints count) the fast path holds.
const MAX_FAST_JOINTS: usize = 2 * MAX_SMALL_COLS;

impl Chain {
    /// Full singularity analysis of the geometric Jacobian at `q`: SVD, rank at
    /// `options.rank_tolerance`, null spaces, patterns, wrist decoupling and ellipsoids.
    ///
    /// ```
    /// use jaclab::kinematics::{AnalysisOptions, RowSet};
    /// use jaclab::robots::builtin;
    /// // Spong's two-link arm stretched out: the linear rows have rank 1, and the null space
    /// // turns the shoulder against the elbow (which moves the tip only at second order).
    /// let arm = builtin::planar2r(1.0, 1.0).unwrap();
    /// let options = AnalysisOptions { rows: RowSet::Linear, ..Default::default() };
    /// let a = arm.analyze(&[0.3, 0.0], &options).unwrap();
    /// assert!(a.singular && a.rank == 1);
    /// assert_eq!(a.null_space.len(), 1);
    /// ```
    pub fn analyze(&self, q: &[f64], options: &AnalysisOptions) -> Result<SingularityAnalysis, KinematicsError> {
        let mut out = SingularityAnalysis::empty();
        self.analyze_into(q, options, &mut out)?;
        Ok(out)
    }

    /// [`Chain::analyze`] into `out`, reusing its vectors: after the first call on a chain of
    /// up to [`MAX_SMALL_COLS`] joints, nothing is allocated unless a pattern is found (its
    /// vector of joint indices). On an error
    /// `out` is left as it was.
    pub fn analyze_into(
        &self,
        q: &[f64],
        options: &AnalysisOptions,
        out: &mut SingularityAnalysis,
    ) -> Result<(), KinematicsError> {
        let n = self.dof_count();
        if n > MAX_SMALL_COLS || self.joints().len() > MAX_FAST_JOINTS {
            *out = self.analyze_reference(q, options)?;
            return Ok(());
        }
        if !(options.geometry_tolerance.is_finite() && options.geometry_tolerance > 0.0) {
            return Err(KinematicsError::BadTolerance {
                what: "the geometry tolerance",
                value: options.geometry_tolerance,
            });
        }
        self.check_q(q)?;
        if !(options.rank_tolerance.is_finite() && options.rank_tolerance > 0.0) {
            return Err(KinematicsError::BadTolerance { what: "the rank tolerance", value: options.rank_tolerance });
        }
        let mut axes = [JointAxis::PLACEHOLDER; MAX_FAST_JOINTS];
        let base_from_tool = self.visit_joint_axes(q, |i, axis| axes[i] = axis);
        let axes = &axes[..self.joints().len()];
        let centre = base_from_tool.translation.vector;
        let mut columns = [[0.0; 6]; MAX_SMALL_COLS];
        geometric_columns(self, axes, &centre, &mut columns);
        let columns = &columns[..n];

        // The ellipsoids first: everything that can fail comes before `out` is written.
        let linear_velocity = block_ellipsoid(columns, 0, &centre)?;
        let angular_velocity = block_ellipsoid(columns, 3, &centre)?;

        let (start, count) = options.rows.range();
        let tolerance = options.rank_tolerance;
        // All six rows: the main SVD's factors are read beyond the rank only (null space, lost
        // directions); a 3-row block's `U` also gives its ellipsoid.
        let mut main = SmallSvd::EMPTY;
        if options.rows == RowSet::All {
            small_svd_beyond_rank_into(columns, start, count, tolerance, &mut main)?;
        } else {
            small_svd_into(columns, start, count, tolerance, &mut main)?;
        }

        let values = main.singular_values();
        let rank = values.iter().filter(|&&s| s > tolerance).count();
        let min_mn = values.len();
        out.rows = options.rows;
        out.tolerance = tolerance;
        out.geometry_tolerance = options.geometry_tolerance;
        out.singular_values.clear();
        out.singular_values.extend_from_slice(values);
        out.rank = rank;
        out.manipulability = values.iter().product();
        out.condition_number = if rank < min_mn { f64::INFINITY } else { values[0] / values[min_mn - 1] };
        out.singular = rank < count.min(n);
        set_vectors(&mut out.lost_directions, (rank..count).map(|c| main.u_column(c)));
        set_vectors(&mut out.null_space, (rank..n).map(|c| main.v_column(c)));
        out.patterns = detect_patterns(axes, options.geometry_tolerance);
        out.wrist = wrist_decoupling_with(self, axes, options.geometry_tolerance, || determinant6(columns));
        out.ellipsoids = Ellipsoids {
            linear_velocity,
            angular_velocity,
            force: Ellipsoid {
                semi_axes: linear_velocity.semi_axes.map(|s| 1.0 / s.max(tolerance)),
                ..linear_velocity
            },
        };
        Ok(())
    }
}

/// Spong's columns `[zᵢ₋₁ × (oₙ − oᵢ₋₁); zᵢ₋₁]` (revolute) or `[zᵢ₋₁; 0]` (prismatic) of the joint
/// `axes`, summed by the chain rule into their degrees of freedom in `columns` (zero on entry):
/// [`Chain::geometric_jacobian_into`]'s columns (to the bit for one-to-one chains; for mimic
/// joints, whose frames that function composes as quaternions, to rounding).
fn geometric_columns(chain: &Chain, axes: &[JointAxis], o_n: &Vector3<f64>, columns: &mut [[f64; 6]; MAX_SMALL_COLS]) {
    for (joint, axis) in chain.joints().iter().zip(axes) {
        let z = axis.direction;
        let v = match axis.kind {
            JointKind::Revolute => z.cross(&(o_n - axis.point)),
            JointKind::Prismatic => z,
        };
        let w = if axis.kind == JointKind::Revolute { z } else { Vector3::zeros() };
        let column = [v.x, v.y, v.z, w.x, w.y, w.z];
        let Some(dof) = joint.drive.dof else { continue };
        if chain.is_one_to_one() {
            columns[dof] = column;
        } else {
            for (out, x) in columns[dof].iter_mut().zip(column) {
                *out += joint.drive.multiplier * x;
            }
        }
    }
}

/// Overwrites `target` with `vectors` in the canonical sign of [`super::singularity`], reusing
/// the vectors already there.
fn set_vectors<'a>(target: &mut Vec<Vec<f64>>, vectors: impl Iterator<Item = &'a [f64]>) {
    let mut count = 0;
    for v in vectors {
        if count == target.len() {
            target.push(Vec::with_capacity(v.len()));
        }
        let slot = &mut target[count];
        slot.clear();
        let sign = if canonical_sign_is_negative(v) { -1.0 } else { 1.0 };
        slot.extend(v.iter().map(|x| sign * x));
        count += 1;
    }
    target.truncate(count);
}

/// `det J` of a square 6 × 6 Jacobian by LU with partial pivoting (nalgebra's algorithm).
fn determinant6(columns: &[[f64; 6]]) -> f64 {
    if columns.len() != 6 {
        return 0.0;
    }
    // a[r][c], row-major copy.
    let mut a = [[0.0; 6]; 6];
    for (c, column) in columns.iter().enumerate() {
        for (row, x) in a.iter_mut().zip(column) {
            row[c] = *x;
        }
    }
    let mut det = 1.0;
    for k in 0..6 {
        let pivot = (k..6).fold(k, |best, r| if a[r][k].abs() > a[best][k].abs() { r } else { best });
        if a[pivot][k] == 0.0 {
            return 0.0;
        }
        if pivot != k {
            a.swap(pivot, k);
            det = -det;
        }
        det *= a[k][k];
        let (above, below) = a.split_at_mut(k + 1);
        let pivot_row = &above[k];
        for row in below.iter_mut() {
            let factor = row[k] / pivot_row[k];
            for (x, p) in row.iter_mut().zip(pivot_row).skip(k + 1) {
                *x -= factor * p;
            }
        }
    }
    det
}
