//! Manipulability ellipsoids at the tool, for the renderer and the read-outs.
//!
//! - Linear (angular) velocity ellipsoid: the image `{J_v q̇ : |q̇| ≤ 1}` (resp. `J_ω`); principal
//!   axes are the left singular vectors `uᵢ` of the 3 × n block, semi-axes its singular values
//!   `σᵢ` (zero where the block has fewer than three, e.g. a 2-joint arm).
//! - Force ellipsoid: `{f : |J_vᵀ f| ≤ 1}`, the tool forces that unit joint torques can resist
//!   statically; same axes, semi-axes `1/σᵢ`.
//!
//! At an exact singularity the velocity ellipsoid is flat (a zero semi-axis, never NaN). The
//! force ellipsoid's semi-axis along a lost direction is unbounded; it is reported as
//! `1 / max(σᵢ, tolerance)` with the caller's rank tolerance, so it stays finite and is exactly
//! the length the rank decision treats as "infinite". Axes always form a right-handed
//! orthonormal frame (columns of `axes`).

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::KinematicsError;
use super::svd::full_svd;

/// An ellipsoid `{centre + axes · diag(semi_axes) · u : |u| ≤ 1}` in base coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    /// Centre (the tool origin).
    pub centre: Vector3<f64>,
    /// Principal axes as the columns of a rotation matrix (right-handed).
    pub axes: Matrix3<f64>,
    /// Semi-axis lengths, in the order of the columns of `axes` (descending for velocity,
    /// ascending for force).
    pub semi_axes: Vector3<f64>,
}

/// The three ellipsoids of the analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoids {
    /// Linear velocity `J_v` (m/s per unit joint speed).
    pub linear_velocity: Ellipsoid,
    /// Angular velocity `J_ω` (rad/s per unit joint speed).
    pub angular_velocity: Ellipsoid,
    /// Force `{f : |J_vᵀ f| ≤ 1}` (N per unit joint torque).
    pub force: Ellipsoid,
}

/// Left singular vectors (full 3×3, right-handed) and the three singular values of a 3 × n
/// block, padded with zeros when n < 3.
fn block_svd(block: &DMatrix<f64>) -> Result<(Matrix3<f64>, Vector3<f64>), KinematicsError> {
    let svd = full_svd(block)?;
    let mut axes = Matrix3::zeros();
    for c in 0..3 {
        for r in 0..3 {
            axes[(r, c)] = svd.u[(r, c)];
        }
    }
    if axes.determinant() < 0.0 {
        let flipped = -axes.column(2);
        axes.set_column(2, &flipped);
    }
    let mut sigma = Vector3::zeros();
    for (i, s) in svd.singular_values.iter().take(3).enumerate() {
        sigma[i] = *s;
    }
    Ok((axes, sigma))
}

/// The velocity ellipsoid of a 3 × n block (`J_v` or `J_ω`) centred at `centre`.
pub fn velocity_ellipsoid(block: &DMatrix<f64>, centre: &Vector3<f64>) -> Result<Ellipsoid, KinematicsError> {
    if block.nrows() != 3 {
        return Err(KinematicsError::ShapeMismatch { what: "ellipsoid block rows", expected: 3, got: block.nrows() });
    }
    let (axes, semi_axes) = block_svd(block)?;
    Ok(Ellipsoid { centre: *centre, axes, semi_axes })
}

/// The force ellipsoid of the linear block `J_v`: semi-axes `1 / max(σᵢ, tolerance)`.
pub fn force_ellipsoid(
    linear_block: &DMatrix<f64>,
    centre: &Vector3<f64>,
    tolerance: f64,
) -> Result<Ellipsoid, KinematicsError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(KinematicsError::BadTolerance { what: "the rank tolerance", value: tolerance });
    }
    let velocity = velocity_ellipsoid(linear_block, centre)?;
    Ok(Ellipsoid {
        centre: *centre,
        axes: velocity.axes,
        semi_axes: velocity.semi_axes.map(|s| 1.0 / s.max(tolerance)),
    })
}

/// All three ellipsoids from a base-axes geometric Jacobian `j` (6 × n) at tool origin `centre`.
pub fn ellipsoids(j: &DMatrix<f64>, centre: &Vector3<f64>, tolerance: f64) -> Result<Ellipsoids, KinematicsError> {
    let linear = j.rows(0, 3).into_owned();
    let angular = j.rows(3, 3).into_owned();
    Ok(Ellipsoids {
        linear_velocity: velocity_ellipsoid(&linear, centre)?,
        angular_velocity: velocity_ellipsoid(&angular, centre)?,
        force: force_ellipsoid(&linear, centre, tolerance)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_and_lengths_are_the_svd() {
        let block = DMatrix::from_row_slice(3, 4, &[1.0, 0.2, -0.3, 0.0, 0.5, 2.0, 0.1, 0.4, -0.2, 0.3, 0.7, 1.1]);
        let e = velocity_ellipsoid(&block, &Vector3::zeros()).unwrap();
        // J Jᵀ = U Σ² Uᵀ
        let jjt = &block * block.transpose();
        let rebuilt = e.axes * Matrix3::from_diagonal(&e.semi_axes.map(|s| s * s)) * e.axes.transpose();
        let diff = (DMatrix::from_iterator(3, 3, rebuilt.iter().copied()) - jjt).abs().max();
        assert!(diff < 1e-13, "{diff}");
        assert!((e.axes.determinant() - 1.0).abs() < 1e-13);
        assert!(e.semi_axes[0] >= e.semi_axes[1] && e.semi_axes[1] >= e.semi_axes[2]);
    }

    #[test]
    fn flat_and_finite_when_rank_deficient() {
        // Two parallel columns and a 2-column block: rank 1, then the padded third axis.
        let block = DMatrix::from_row_slice(3, 2, &[1.0, 2.0, 0.0, 0.0, 0.0, 0.0]);
        let v = velocity_ellipsoid(&block, &Vector3::zeros()).unwrap();
        assert!((v.semi_axes[0] - 5f64.sqrt()).abs() < 1e-14);
        assert_eq!((v.semi_axes[1], v.semi_axes[2]), (0.0, 0.0));
        let f = force_ellipsoid(&block, &Vector3::zeros(), 1e-9).unwrap();
        assert!(f.semi_axes.iter().all(|s| s.is_finite()));
        assert!((f.semi_axes[0] - 1.0 / 5f64.sqrt()).abs() < 1e-14);
        assert_eq!(f.semi_axes[2], 1.0 / 1e-9);
        assert!(v.axes.iter().all(|x| x.is_finite()));
    }
}
