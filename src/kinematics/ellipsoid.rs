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
use super::small_svd::{SmallSvd, small_svd};
use super::svd::full_svd;
use super::symmetric3::{ascending_order, closed_form_eigen3};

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
    Ok(axes_and_lengths(Matrix3::from_fn(|r, c| svd.u[(r, c)]), svd.singular_values.as_slice()))
}

/// Left singular vectors `u` (columns) made right-handed, and singular values padded with
/// zeros to three.
fn axes_and_lengths(u: Matrix3<f64>, values: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
    let mut sigma = Vector3::zeros();
    for (i, s) in values.iter().take(3).enumerate() {
        sigma[i] = *s;
    }
    (right_handed(u), sigma)
}

/// `axes` with its third column negated where that makes it a rotation (det +1).
fn right_handed(mut axes: Matrix3<f64>) -> Matrix3<f64> {
    if axes.determinant() < 0.0 {
        let flipped = -axes.column(2);
        axes.set_column(2, &flipped);
    }
    axes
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

/// The velocity ellipsoid of the rows `start..start + 3` (a block `B`, 3 × n) of the matrix
/// whose columns are `columns` (a Jacobian's, `[v; ω]`), centred at `centre`: its axes are
/// the left singular vectors of `B`, the eigenvectors of the Gram matrix `B Bᵀ` (3 × 3, in
/// closed form: [`closed_form_eigen3`]), and its semi-axes the singular values, each taken as
/// `|Bᵀ u|` for its axis `u`. That length is accurate to `ε |B|` even for a small semi-axis,
/// where `√λ` of the Gram matrix's eigenvalue would carry an error of `ε |B|² / σ`: an error
/// `δ` in the direction of `u` changes `|Bᵀ u|` only at second order. One-sided Jacobi on the
/// block ([`small_svd`]) gives the same ellipsoid to rounding at about four times the cost; it
/// is kept for a block whose entries' squares could overflow or underflow. [`super::Chain::analyze`] takes its
/// ellipsoids from here; [`ellipsoids`] is the reference (nalgebra's SVD).
pub fn block_ellipsoid(
    columns: &[[f64; 6]],
    start: usize,
    centre: &Vector3<f64>,
) -> Result<Ellipsoid, KinematicsError> {
    let row_block = |column: &[f64; 6]| Vector3::new(column[start], column[start + 1], column[start + 2]);
    let mut gram = Matrix3::zeros();
    let mut largest = 0.0f64;
    for column in columns {
        let b = row_block(column);
        gram += b * b.transpose();
        largest = largest.max(b.amax());
    }
    // Entries whose squares could underflow or overflow (or are not finite) take Jacobi, which
    // scales them first.
    let representable = largest == 0.0 || (1e-140..=1e140).contains(&largest);
    let Some((_, vectors)) = closed_form_eigen3(&gram).filter(|_| representable) else {
        // Zero tolerance: every axis of a nonzero semi-axis is its singular vector, however
        // small the block (the vectors are normalised after scaling to largest entry 1).
        return Ok(from_small_svd(&small_svd(columns, start, 3, 0.0)?, centre));
    };
    let mut squares = [0.0; 3];
    for column in columns {
        let b = row_block(column);
        for (i, square) in squares.iter_mut().enumerate() {
            let x = b.dot(&vectors.column(i));
            *square += x * x;
        }
    }
    // Descending, ties in index order (the squares are never −0, so negating keeps ties).
    let order = ascending_order(&[-squares[0], -squares[1], -squares[2]]);
    let axes = right_handed(Matrix3::from_fn(|r, c| vectors[(r, order[c])]));
    Ok(Ellipsoid { centre: *centre, axes, semi_axes: Vector3::from_fn(|i, _| squares[order[i]].sqrt()) })
}

/// The velocity ellipsoid of a 3-row block from its SVD: axes the columns of `U` (made
/// right-handed), semi-axes the singular values padded with zeros.
fn from_small_svd(svd: &SmallSvd, centre: &Vector3<f64>) -> Ellipsoid {
    let (axes, semi_axes) = axes_and_lengths(Matrix3::from_fn(|r, c| svd.u_column(c)[r]), svd.singular_values());
    Ellipsoid { centre: *centre, axes, semi_axes }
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

    /// The fast ellipsoid of a block of Jacobian columns satisfies `A diag(s²) Aᵀ = B Bᵀ`, and
    /// is the reference's (nalgebra's SVD) wherever that satisfies it too (nalgebra 0.35's
    /// SVD returns wrong values for some rank-deficient blocks, dimforge/nalgebra#1172: the
    /// rank-one case here is one), for random, rank-deficient, two-column, tiny, huge,
    /// underflowing and overflowing blocks.
    #[test]
    fn block_ellipsoid_equals_the_reference() {
        let mut state = 17u64;
        let mut unit = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut cases: Vec<Vec<[f64; 6]>> = Vec::new();
        for n in 1..=8 {
            cases.push((0..n).map(|_| std::array::from_fn(|_| unit())).collect());
        }
        // Rank 1 in the linear rows (parallel columns), a zero angular block, and scales.
        let column: [f64; 6] = std::array::from_fn(|_| unit());
        cases.push(
            (0..4).map(|k| std::array::from_fn(|r| if r < 3 { column[r] * (k as f64 - 1.5) } else { 0.0 })).collect(),
        );
        // Scaled: 6 columns (a wide block) and 2 and 3 (tall and square: their axes come from the
        // normalised side, which must not fall back to the completion for tiny values).
        for scale in [1e-170, 1e-150, 1e150, 1e200] {
            for n in [6, 3, 2] {
                cases.push(cases[n - 1].iter().map(|c| c.map(|x| x * scale)).collect());
            }
        }
        let centre = Vector3::new(0.1, 0.2, 0.3);
        let mut compared = 0;
        for columns in &cases {
            for start in [0, 3] {
                let fast = block_ellipsoid(columns, start, &centre).unwrap();
                let block = DMatrix::from_fn(3, columns.len(), |r, c| columns[c][start + r]);
                let scale = block.abs().max().max(f64::MIN_POSITIVE);
                // Both sides scaled to largest entry 1, so that B Bᵀ cannot overflow here.
                let residual = |e: &Ellipsoid| {
                    let s = e.semi_axes / scale;
                    let shape = e.axes * Matrix3::from_diagonal(&s.component_mul(&s)) * e.axes.transpose();
                    let b = &block / scale;
                    (DMatrix::from_iterator(3, 3, shape.iter().copied()) - &b * b.transpose()).abs().max()
                };
                assert_eq!(fast.centre, centre);
                assert!((fast.axes.determinant() - 1.0).abs() < 1e-14);
                assert!(
                    residual(&fast) < 1e-14,
                    "{} columns, rows {start}.., scale {scale:e}: A diag(s²) Aᵀ misses B Bᵀ by {}",
                    columns.len(),
                    residual(&fast)
                );
                let reference = velocity_ellipsoid(&block, &centre).unwrap();
                if residual(&reference) > 1e-14 {
                    continue;
                }
                compared += 1;
                for i in 0..3 {
                    let (a, b) = (fast.semi_axes[i], reference.semi_axes[i]);
                    assert!((a - b).abs() <= 1e-14 * scale, "semi-axis {i}: {a} vs {b} ({} columns)", columns.len());
                }
                let shape = |e: &Ellipsoid| e.axes * Matrix3::from_diagonal(&e.semi_axes) * e.axes.transpose();
                let diff = (shape(&fast) - shape(&reference)).abs().max();
                assert!(diff <= 1e-13 * scale, "shapes differ by {diff} ({} columns)", columns.len());
            }
        }
        assert!(compared >= 20, "only {compared} of {} blocks compared", 2 * cases.len());
    }
}
