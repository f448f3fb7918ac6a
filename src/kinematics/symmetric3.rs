//! Eigen-decompositions of symmetric 3 × 3 matrices, on the stack: cyclic Jacobi
//! ([`jacobi_eigen3`], iterative, for the normal equations of the pattern tests) and a closed
//! form ([`closed_form_eigen3`], for the ellipsoids' Gram matrices `B Bᵀ`).
//!
//! The closed form follows D. Eberly, "A Robust Eigensolver for 3 × 3 Symmetric Matrices"
//! (Geometric Tools, 2014): the eigenvalues from the trigonometric solution of the shifted,
//! scaled characteristic cubic; the eigenvector of the eigenvalue farthest from the other two
//! as the largest cross product of two rows of `A − λI`; the second from the 2 × 2 problem on
//! the plane normal to the first (so two close eigenvalues still get orthonormal vectors);
//! the third as the cross product of those. Its eigenvalues have an absolute error of a few
//! `ε ‖A‖`, which is why [`super::analyze`] takes the ellipsoids' lengths from `|Bᵀ u|`, not
//! from `√λ`.

use nalgebra::{Matrix3, Vector3};

use super::trig::sin_cos;

/// √3.
const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// Eigenvalues and eigenvectors (columns) of a symmetric 3 × 3 matrix by cyclic Jacobi
/// rotations; `None` for a non-finite matrix. (nalgebra's 3 × 3 SVD costs about five times as
/// much.)
pub fn jacobi_eigen3(m: &Matrix3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let mut a = *m;
    let mut v = Matrix3::identity();
    for _ in 0..32 {
        let mut rotated = false;
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let apq = a[(p, q)];
            if apq.abs() <= f64::EPSILON * 0.5 * (a[(p, p)].abs() + a[(q, q)].abs()) || apq == 0.0 {
                continue;
            }
            rotated = true;
            let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
            let t = if theta.abs() > 1e150 {
                0.5 / theta
            } else {
                theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
            };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            a[(p, p)] -= t * apq;
            a[(q, q)] += t * apq;
            a[(p, q)] = 0.0;
            a[(q, p)] = 0.0;
            let r = 3 - p - q;
            let (arp, arq) = (a[(r, p)], a[(r, q)]);
            a[(r, p)] = c * arp - s * arq;
            a[(p, r)] = a[(r, p)];
            a[(r, q)] = s * arp + c * arq;
            a[(q, r)] = a[(r, q)];
            for k in 0..3 {
                let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                v[(k, p)] = c * vkp - s * vkq;
                v[(k, q)] = s * vkp + c * vkq;
            }
        }
        if !rotated {
            return Some((Vector3::new(a[(0, 0)], a[(1, 1)], a[(2, 2)]), v));
        }
    }
    None
}

/// Eigenvalues (ascending) and orthonormal eigenvectors (columns, right-handed) of a symmetric
/// 3 × 3 matrix (its upper triangle is read) in closed form; `None` for a non-finite matrix.
pub fn closed_form_eigen3(m: &Matrix3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let largest = m.iter().fold(0.0f64, |s, x| s.max(x.abs()));
    if largest == 0.0 {
        return Some((Vector3::zeros(), Matrix3::identity()));
    }
    // Scaled to largest |entry| 1: no square overflows or underflows.
    // One division: the scaled entries are within an ulp of `m / largest`.
    let inverse = 1.0 / largest;
    let a = Matrix3::from_fn(|r, c| m[(r.min(c), r.max(c))] * inverse);
    let off = a[(0, 1)] * a[(0, 1)] + a[(0, 2)] * a[(0, 2)] + a[(1, 2)] * a[(1, 2)];
    // A diagonal matrix is its own decomposition (and the trigonometric form divides by zero
    // for a multiple of the identity).
    let (values, vectors) = if off == 0.0 { (a.diagonal(), Matrix3::identity()) } else { trigonometric(&a, off)? };
    let order = ascending_order(&[values[0], values[1], values[2]]);
    let mut sorted = Matrix3::from_fn(|r, c| vectors[(r, order[c])]);
    if sorted.determinant() < 0.0 {
        sorted.set_column(2, &-sorted.column(2));
    }
    Some((Vector3::from_fn(|i, _| values[order[i]] * largest), sorted))
}

/// The indices `0, 1, 2` in ascending order of `values` by `total_cmp`, ties in index order:
/// `sort_by` for three (a stable bubble sort of three compares, without the call).
pub(crate) fn ascending_order(values: &[f64; 3]) -> [usize; 3] {
    let mut order = [0, 1, 2];
    for (a, b) in [(0, 1), (1, 2), (0, 1)] {
        if values[order[a]].total_cmp(&values[order[b]]).is_gt() {
            order.swap(a, b);
        }
    }
    order
}

/// [`closed_form_eigen3`] of a symmetric `a` with largest |entry| 1 and off-diagonal squares
/// summing to `off > 0`, unsorted.
fn trigonometric(a: &Matrix3<f64>, off: f64) -> Option<(Vector3<f64>, Matrix3<f64>)> {
    // A = q I + p C with trace C = 0 and |C|²_F = 6: C's eigenvalues are 2 cos(φ + 2πk/3),
    // where cos 3φ = det C / 2.
    let q = a.trace() / 3.0;
    let b = a - Matrix3::identity() * q;
    let p2 = (b[(0, 0)] * b[(0, 0)] + b[(1, 1)] * b[(1, 1)] + b[(2, 2)] * b[(2, 2)] + 2.0 * off) / 6.0;
    let p = p2.sqrt();
    let half_det = ((b * (1.0 / p)).determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = half_det.acos() / 3.0;
    // 2 cos(φ + 2π/3) = −cos φ − √3 sin φ: one sine and cosine for both (φ ∈ [0, π/3], so the
    // two terms have one sign and nothing cancels).
    let (sin, cos) = sin_cos(phi);
    let beta2 = 2.0 * cos;
    let beta0 = -cos - SQRT_3 * sin;
    let beta1 = -(beta0 + beta2);
    let values = [q + p * beta0, q + p * beta1, q + p * beta2];
    // The eigenvalue farther from the middle one first (λ₂ when det C ≥ 0), the middle one on
    // the plane normal to it, the last by the cross product.
    let (first, last) = if half_det >= 0.0 { (2, 0) } else { (0, 2) };
    let v_first = isolated_vector(a, values[first]);
    let v_middle = vector_in_complement(a, &v_first, values[1]);
    let v_last = v_first.cross(&v_middle);
    let mut vectors = Matrix3::zeros();
    vectors.set_column(first, &v_first);
    vectors.set_column(1, &v_middle);
    vectors.set_column(last, &v_last);
    // The trigonometric values lose half their digits next to a double value (acos is steep
    // at ±1), and the vectors taken with them turn within the nearly degenerate plane by as
    // much: `Vᵀ A V` is diagonal to about √ε there (to ε elsewhere), and Jacobi finishes it in
    // a sweep or two of small rotations (quadratic convergence). With `s = sin 3φ = √(1 − h²)`
    // (`h` = `half_det`), the values' error is a few `ε / s` and their smallest gap about
    // `1.15 p s`, so the vectors are off by a few `ε / (p s²)`: where `p s² ≥ 0.1` that is
    // a few times 1e-15 (at most 4e-15 from the cleaned vectors over 1.4 million random
    // matrices) and the cleanup is left out.
    if p * (1.0 - half_det * half_det) >= 0.1 {
        return Some((Vector3::from(values), vectors));
    }
    let (values, cleanup) = jacobi_eigen3(&(vectors.transpose() * a * vectors))?;
    Some((values, vectors * cleanup))
}

/// The unit vector of an eigenvalue `lambda` of multiplicity one: the largest of the cross
/// products of two rows of `A − λI` (each normal to both rows, so to the row space).
fn isolated_vector(a: &Matrix3<f64>, lambda: f64) -> Vector3<f64> {
    let shifted = a - Matrix3::identity() * lambda;
    let rows = [shifted.row(0).transpose(), shifted.row(1).transpose(), shifted.row(2).transpose()];
    let candidates = [rows[0].cross(&rows[1]), rows[0].cross(&rows[2]), rows[1].cross(&rows[2])];
    let best =
        (0..3).fold(0, |best, i| if candidates[i].norm_squared() > candidates[best].norm_squared() { i } else { best });
    let length = candidates[best].norm();
    if length > 0.0 { candidates[best] * (1.0 / length) } else { Vector3::x() }
}

/// The eigenvector of `lambda` on the plane normal to the unit eigenvector `w`: the null vector
/// of the 2 × 2 restriction of `A − λI` to an orthogonal basis `u`, `v` of that plane, taken
/// from its larger row (any vector of the plane when the restriction vanishes, a double
/// eigenvalue).
fn vector_in_complement(a: &Matrix3<f64>, w: &Vector3<f64>, lambda: f64) -> Vector3<f64> {
    // `u` normal to `w`, of length `r ∈ [1/√2, 1]` (the larger of `|w.x|`, `|w.y|` is in it)
    // and not normalised: `v = w × u` has the same length, so the restriction's entries all
    // carry `r²` and its null vector has the same direction; one normalisation at the end.
    let u = if w.x.abs() > w.y.abs() { Vector3::new(-w.z, 0.0, w.x) } else { Vector3::new(0.0, w.z, -w.y) };
    let v = w.cross(&u);
    let (au, av) = (a * u, a * v);
    let r2 = u.norm_squared();
    let m00 = u.dot(&au) - lambda * r2;
    let m01 = u.dot(&av);
    let m11 = v.dot(&av) - lambda * r2;
    // A null vector (x, y) of [[m00, m01], [m01, m11]] from its row of larger entries.
    let (x, y) = if m00.abs().max(m01.abs()) >= m11.abs() { (m01, -m00) } else { (m11, -m01) };
    // `|u x + v y| = r |(x, y)|`. The matrix is scaled to largest |entry| 1, so the squares
    // cannot overflow; `hypot` (several times the cost) only where they could underflow.
    let squares = x * x + y * y;
    let length = if squares > 1e-200 { (squares * r2).sqrt() } else { x.hypot(y) * r2.sqrt() };
    if length > 0.0 { (u * x + v * y) * (1.0 / length) } else { u * (1.0 / r2.sqrt()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Symmetric matrices of every kind of spectrum: distinct, a double value (either end), a
    /// triple one, rank one and two, nearly equal values, huge and tiny scales.
    fn cases() -> Vec<Matrix3<f64>> {
        let rotation = nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 0.7).into_inner();
        let with = |values: [f64; 3]| rotation * Matrix3::from_diagonal(&Vector3::from(values)) * rotation.transpose();
        let mut cases = vec![
            Matrix3::new(2.0, 0.3, -0.1, 0.3, 1.0, 0.4, -0.1, 0.4, 0.5),
            Matrix3::new(1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0),
            Matrix3::identity() * 3.0,
            Matrix3::from_diagonal(&Vector3::new(0.2, -4.0, 1.0)),
            Matrix3::zeros(),
        ];
        for values in [
            [1.0, 2.0, 3.0],
            [1.0, 1.0, 3.0],
            [1.0, 3.0, 3.0],
            [0.0, 0.0, 2.5],
            [0.0, 0.7, 2.5],
            [1.0, 1.0 + 1e-9, 2.0],
            [1e-12, 0.4, 0.9],
            [-1.0, 0.5, 2.0],
        ] {
            cases.push(with(values));
            cases.push(with(values) * 1e150);
            cases.push(with(values) * 1e-150);
        }
        cases
    }

    fn check(m: &Matrix3<f64>, values: &Vector3<f64>, vectors: &Matrix3<f64>, what: &str) {
        let scale = m.abs().max().max(f64::MIN_POSITIVE);
        let rebuilt = vectors * Matrix3::from_diagonal(values) * vectors.transpose();
        assert!((rebuilt - m).abs().max() <= 1e-14 * scale, "{what}: V Λ Vᵀ ≠ A for {m}");
        assert!((vectors.transpose() * vectors - Matrix3::identity()).abs().max() < 1e-14, "{what}: {vectors}");
        assert!((values.sum() - m.trace()).abs() <= 1e-14 * scale, "{what}: trace");
    }

    #[test]
    fn both_solvers_diagonalise_every_spectrum() {
        for m in cases() {
            let (values, vectors) = jacobi_eigen3(&m).unwrap();
            check(&m, &values, &vectors, "Jacobi");
            let (closed, closed_vectors) = closed_form_eigen3(&m).unwrap();
            check(&m, &closed, &closed_vectors, "closed form");
            assert!(closed[0] <= closed[1] && closed[1] <= closed[2], "{closed}");
            assert!((closed_vectors.determinant() - 1.0).abs() < 1e-14);
            // The same values as Jacobi's, sorted.
            let mut jacobi = values.as_slice().to_vec();
            jacobi.sort_by(f64::total_cmp);
            let scale = m.abs().max();
            for (x, y) in closed.iter().zip(&jacobi) {
                assert!((x - y).abs() <= 1e-14 * scale, "{closed} vs {jacobi:?} for {m}");
            }
        }
    }

    #[test]
    fn ascending_order_is_the_stable_sort() {
        let pool = [-1.0, -0.0, 0.0, 0.5, 0.5, 2.0, f64::NAN, f64::INFINITY];
        for &x in &pool {
            for &y in &pool {
                for &z in &pool {
                    let values = [x, y, z];
                    let mut expected = [0, 1, 2];
                    expected.sort_by(|&i, &j| values[i].total_cmp(&values[j]).then(i.cmp(&j)));
                    assert_eq!(ascending_order(&values), expected, "{values:?}");
                }
            }
        }
        assert_eq!(ascending_order(&[0.5, 0.5, 0.5]), [0, 1, 2]);
        assert_eq!(ascending_order(&[3.0, 2.0, 1.0]), [2, 1, 0]);
        assert_eq!(ascending_order(&[1.0, 3.0, 1.0]), [0, 2, 1]);
    }

    #[test]
    fn non_finite_matrices_are_refused() {
        for bad in [f64::NAN, f64::INFINITY] {
            let mut m = Matrix3::identity();
            m[(0, 2)] = bad;
            assert!(jacobi_eigen3(&m).is_none());
            assert!(closed_form_eigen3(&m).is_none());
        }
    }
}
