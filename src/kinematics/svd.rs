//! The full singular value decomposition that the singularity analysis (rank, null spaces)
//! and the manipulability ellipsoids (axes) share.

use nalgebra::{DMatrix, SVD};

use super::KinematicsError;

/// A full singular value decomposition `J = U Σ Vᵀ` of an m × n matrix: `u` is m × m, `v` is
/// n × n, `singular_values` holds the min(m, n) values in descending order.
#[derive(Debug, Clone, PartialEq)]
pub struct FullSvd {
    /// Left singular vectors (columns), m × m.
    pub u: DMatrix<f64>,
    /// The min(m, n) singular values, descending.
    pub singular_values: Vec<f64>,
    /// Right singular vectors (columns), n × n.
    pub v: DMatrix<f64>,
}

fn sorted_svd(matrix: DMatrix<f64>) -> Result<SVD<f64, nalgebra::Dyn, nalgebra::Dyn>, KinematicsError> {
    SVD::try_new(matrix, true, true, f64::EPSILON, 0).ok_or(KinematicsError::SvdFailed)
}

/// The full SVD of `j`. nalgebra's SVD is thin, so the missing singular vectors come from
/// padding with zero columns (for `U`) or zero rows (for `V`): `[J 0][J 0]ᵀ = J Jᵀ` and
/// `[J; 0]ᵀ[J; 0] = Jᵀ J`, so the padded factors are exact.
pub fn full_svd(j: &DMatrix<f64>) -> Result<FullSvd, KinematicsError> {
    if !j.iter().all(|x| x.is_finite()) {
        return Err(KinematicsError::NonFiniteInput { what: "the matrix to decompose" });
    }
    let (m, n) = j.shape();
    let k = m.max(n);
    let thin = sorted_svd(j.clone())?;
    let singular_values: Vec<f64> = thin.singular_values.iter().copied().collect();
    let u = if n >= m {
        thin.u.clone().ok_or(KinematicsError::SvdFailed)?
    } else {
        let mut padded = DMatrix::zeros(m, k);
        padded.view_mut((0, 0), (m, n)).copy_from(j);
        sorted_svd(padded)?.u.ok_or(KinematicsError::SvdFailed)?
    };
    let v = if m >= n {
        thin.v_t.ok_or(KinematicsError::SvdFailed)?.transpose()
    } else {
        let mut padded = DMatrix::zeros(k, n);
        padded.view_mut((0, 0), (m, n)).copy_from(j);
        sorted_svd(padded)?.v_t.ok_or(KinematicsError::SvdFailed)?.transpose()
    };
    Ok(FullSvd { u, singular_values, v })
}
