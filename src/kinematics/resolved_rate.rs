//! Resolved-rate motion: moving the tool with a desired twist without solving inverse
//! kinematics (the seed note's closing remark of its first section): `q̇ = J⁺ ξ` by the
//! pseudo-inverse, or `q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ξ` by damped least squares, which stays bounded
//! near singularities at the price of tracking error.

use nalgebra::{DMatrix, DVector};

use super::KinematicsError;
use super::chain::Chain;
use super::singularity::RowSet;
use super::small_svd::{MAX_SMALL_COLS, MAX_SMALL_ROWS, small_svd};

/// How to turn a task-space twist into joint rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateSolver {
    /// Moore–Penrose pseudo-inverse; singular values `σ ≤ tolerance` are treated as zero.
    PseudoInverse {
        /// Absolute tolerance on singular values.
        tolerance: f64,
    },
    /// Damped least squares with damping `λ > 0` (each `1/σ` becomes `σ / (σ² + λ²)`).
    DampedLeastSquares {
        /// The damping factor `λ`.
        damping: f64,
    },
}

/// Joint rates `q̇` for task velocity `twist` through the m × n Jacobian `j`.
///
/// ```
/// use jaclab::kinematics::resolved_rate::{joint_rates, RateSolver};
/// use nalgebra::{DMatrix, DVector};
/// let j = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 0.5]);
/// let qd = joint_rates(&j, &DVector::from_vec(vec![1.0, 1.0]), RateSolver::PseudoInverse { tolerance: 1e-9 }).unwrap();
/// assert_eq!(qd.as_slice(), &[0.5, 2.0]);
/// ```
pub fn joint_rates(
    j: &DMatrix<f64>,
    twist: &DVector<f64>,
    solver: RateSolver,
) -> Result<DVector<f64>, KinematicsError> {
    if twist.len() != j.nrows() {
        return Err(KinematicsError::ShapeMismatch { what: "twist length", expected: j.nrows(), got: twist.len() });
    }
    if !twist.iter().all(|x| x.is_finite()) {
        return Err(KinematicsError::NonFiniteInput { what: "the desired twist" });
    }
    if !j.iter().all(|x| x.is_finite()) {
        return Err(KinematicsError::NonFiniteInput { what: "the Jacobian" });
    }
    let (threshold, damping) = match solver {
        RateSolver::PseudoInverse { tolerance } => {
            if !(tolerance.is_finite() && tolerance > 0.0) {
                return Err(KinematicsError::BadTolerance { what: "the pseudo-inverse tolerance", value: tolerance });
            }
            (tolerance, 0.0)
        }
        RateSolver::DampedLeastSquares { damping } => {
            if !(damping.is_finite() && damping > 0.0) {
                return Err(KinematicsError::BadTolerance { what: "the damping", value: damping });
            }
            (0.0, damping)
        }
    };
    let gain = |sigma: f64| {
        if damping > 0.0 {
            sigma / (sigma * sigma + damping * damping)
        } else if sigma > threshold {
            1.0 / sigma
        } else {
            0.0
        }
    };
    // q̇ = Σᵢ vᵢ · gain(σᵢ) · (uᵢᵀ ξ). Jacobians of up to 6 rows and 8 joints take the stack SVD
    // (nalgebra 0.35's returns wrong values for some rank-deficient matrices,
    // dimforge/nalgebra#1172: exactly the singular poses this is driven through).
    let mut qd = DVector::zeros(j.ncols());
    if j.nrows() <= MAX_SMALL_ROWS && j.ncols() <= MAX_SMALL_COLS {
        let columns: Vec<[f64; 6]> =
            (0..j.ncols()).map(|c| std::array::from_fn(|r| if r < j.nrows() { j[(r, c)] } else { 0.0 })).collect();
        let svd = small_svd(&columns, 0, j.nrows(), threshold)?;
        for (i, &sigma) in svd.singular_values().iter().enumerate() {
            let coefficient = gain(sigma) * svd.u_column(i).iter().zip(twist.iter()).map(|(a, b)| a * b).sum::<f64>();
            for (out, v) in qd.iter_mut().zip(svd.v_column(i)) {
                *out += coefficient * v;
            }
        }
        return Ok(qd);
    }
    let svd = nalgebra::SVD::try_new(j.clone(), true, true, f64::EPSILON, 0).ok_or(KinematicsError::SvdFailed)?;
    let u = svd.u.as_ref().ok_or(KinematicsError::SvdFailed)?;
    let v_t = svd.v_t.as_ref().ok_or(KinematicsError::SvdFailed)?;
    for (i, &sigma) in svd.singular_values.iter().enumerate() {
        let coefficient = gain(sigma) * u.column(i).dot(twist);
        qd.axpy(coefficient, &v_t.row(i).transpose(), 1.0);
    }
    Ok(qd)
}

/// One resolved-rate step of length `dt`: joint rates for the desired tool twist (geometric
/// `[v; ω]`, base axes, tool origin; restricted to `rows`) and the next configuration
/// `q + q̇ dt`. Returns `(q_next, q̇)`.
pub fn resolved_rate_step(
    chain: &Chain,
    q: &[f64],
    desired: &DVector<f64>,
    rows: RowSet,
    dt: f64,
    solver: RateSolver,
) -> Result<(Vec<f64>, DVector<f64>), KinematicsError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(KinematicsError::BadTolerance { what: "the time step", value: dt });
    }
    let j = chain.geometric_jacobian(q)?;
    let (start, count) = rows.range();
    let selected = DMatrix::from_fn(count, chain.dof_count(), |r, c| j[(start + r, c)]);
    let qd = joint_rates(&selected, desired, solver)?;
    let next = q.iter().zip(qd.iter()).map(|(q, qd)| q + qd * dt).collect();
    Ok((next, qd))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The angular block of a Unitree A1 leg (hip, then two parallel axes): rank 2. nalgebra
    /// 0.35's SVD with vectors gives σ₁ = 1.5635 for it (the exact value is √2,
    /// dimforge/nalgebra#1172); the rates must still reproduce a reachable twist exactly.
    #[test]
    fn rates_through_a_rank_deficient_block_reproduce_a_reachable_twist() {
        let j = DMatrix::from_row_slice(
            3,
            3,
            &[
                1.0,
                0.0,
                1.3877787807814457e-17,
                0.0,
                0.816894641899631,
                0.8168946418996309,
                0.0,
                0.5767869138908004,
                0.5767869138908005,
            ],
        );
        // A twist in the range: J times some rates.
        let twist = &j * DVector::from_row_slice(&[0.3, -0.2, 0.7]);
        let qd = joint_rates(&j, &twist, RateSolver::PseudoInverse { tolerance: 1e-9 }).unwrap();
        let reached = (&j * &qd - &twist).abs().max();
        assert!(reached < 1e-14, "J q̇ misses the twist by {reached} (nalgebra's SVD: by 0.074)");
        // The minimum-norm rates: nothing along the null space (0, 1, −1)/√2.
        assert!((qd[1] - qd[2]).abs() < 1e-14, "{qd}");
    }
}
