//! Householder reflections on fixed-length columns, for [`super::small_svd`]: the pivoted QR that
//! preconditions a wide matrix's one-sided Jacobi (`Aᵀ P = Q R`), and the orthonormal completion
//! of a set of orthonormal columns (the vectors of numerically zero singular values). Everything
//! on the stack; a column is `[f64; L]`, zero beyond its length.

/// The most reflectors a [`Qr`] holds: the rows of a twist, the most columns the small SVD's
/// factorisations have.
pub(super) const MAX_REFLECTORS: usize = 6;

/// The Householder reflectors `Hⱼ = I − 2 wⱼ wⱼᵀ` (`|wⱼ| = 1`, zero above `j`) of a pivoted QR,
/// `T P = H₀ ⋯ Hₖ₋₁ [R; 0]`, and the permutation: column `j` of `T P` is column `perm[j]` of `T`.
pub(super) struct Qr<const L: usize> {
    reflectors: [[f64; L]; MAX_REFLECTORS],
    used: [bool; MAX_REFLECTORS],
    /// Column `j` of `T P` is column `perm[j]` of `T`.
    pub(super) perm: [usize; MAX_REFLECTORS],
}

impl<const L: usize> Qr<L> {
    /// No reflectors yet, the identity permutation.
    #[inline(always)]
    pub(super) fn none() -> Qr<L> {
        Qr { reflectors: [[0.0; L]; MAX_REFLECTORS], used: [false; MAX_REFLECTORS], perm: [0, 1, 2, 3, 4, 5] }
    }

    /// `x ← H₀ ⋯ Hₖ₋₁ x`: the orthogonal `Q` of the factorisation applied to `x`.
    #[inline(always)]
    pub(super) fn apply_q(&self, x: &mut [f64; L], k: usize) {
        for j in (0..k).rev() {
            if self.used[j] {
                reflect(x, &self.reflectors[j]);
            }
        }
    }
}

/// Householder QR with column pivoting of the first `k` columns of `t` (the remaining column of
/// largest norm first, by norms downdated step by step: they choose the order only), in place:
/// `t[c][r]` becomes `R[r][c]` for `r ≤ c`, zero below. A remaining part whose squares
/// underflow counts as zero.
#[inline(always)]
pub(super) fn pivoted_qr<const L: usize>(t: &mut [[f64; L]; MAX_REFLECTORS], k: usize) -> Qr<L> {
    let mut qr = Qr::none();
    let mut norms2 = [0.0; MAX_REFLECTORS];
    for (norm2, column) in norms2.iter_mut().zip(t.iter()).take(k) {
        *norm2 = dot(column, column);
    }
    for j in 0..k {
        let mut best = j;
        for c in j + 1..k {
            if norms2[c] > norms2[best] {
                best = c;
            }
        }
        t.swap(j, best);
        qr.perm.swap(j, best);
        norms2.swap(j, best);
        let Some((alpha, w)) = reflector(&t[j], j) else {
            continue; // nothing below the diagonal to reflect
        };
        for (column, norm2) in t.iter_mut().zip(norms2.iter_mut()).take(k).skip(j + 1) {
            reflect(column, &w);
            *norm2 -= column[j] * column[j];
        }
        for x in t[j].iter_mut().skip(j + 1) {
            *x = 0.0;
        }
        t[j][j] = alpha;
        qr.reflectors[j] = w;
        qr.used[j] = true;
    }
    qr
}

/// Columns `kept..d` of `basis` become an orthonormal basis of the complement of the first
/// `kept` (orthonormal) columns in `ℝᵈ`: the last columns of the Householder `Q` of those
/// (`kept` ≤ [`MAX_REFLECTORS`], as many as a [`Qr`] holds).
pub(super) fn complete_basis<const L: usize>(basis: &mut [[f64; L]; L], kept: usize, d: usize) {
    debug_assert!(kept <= MAX_REFLECTORS);
    if kept >= d {
        return;
    }
    // Householder QR of the d × kept matrix (the entries beyond d are zero).
    let mut a = [[0.0; L]; L];
    a[..kept].copy_from_slice(&basis[..kept]);
    let mut qr = Qr::<L>::none();
    for j in 0..kept {
        let Some((_, w)) = reflector(&a[j], j) else {
            continue;
        };
        for column in a.iter_mut().take(kept).skip(j) {
            reflect(column, &w);
        }
        qr.reflectors[j] = w;
        qr.used[j] = true;
    }
    for (c, column) in basis.iter_mut().enumerate().take(d).skip(kept) {
        let mut x = [0.0; L];
        x[c] = 1.0;
        qr.apply_q(&mut x, kept);
        *column = x;
    }
}

/// `a · b` of two columns of the same length.
#[inline]
pub(super) fn dot<const L: usize>(a: &[f64; L], b: &[f64; L]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The Householder reflector of `x`'s part from entry `j` on: `I − 2 w wᵀ` with `|w| = 1`, zero
/// above `j`, taking that part to `α e_j`, `α = −sign(xⱼ) |x[j..]|` (so `w ∝ x − α e_j` has no
/// cancellation); `None` where the part is zero.
#[inline]
fn reflector<const L: usize>(x: &[f64; L], j: usize) -> Option<(f64, [f64; L])> {
    let mut w = *x;
    for entry in w.iter_mut().take(j) {
        *entry = 0.0;
    }
    let norm2 = dot(&w, &w);
    if norm2 == 0.0 {
        return None;
    }
    let norm = norm2.sqrt();
    let alpha = if w[j] >= 0.0 { -norm } else { norm };
    // |x − α eⱼ|² = |x|² − 2 α xⱼ + α² = 2 |x| (|x| + |xⱼ|): no second sum.
    let inverse = 1.0 / (2.0 * norm * (norm + w[j].abs())).sqrt();
    w[j] -= alpha;
    for entry in w.iter_mut() {
        *entry *= inverse;
    }
    Some((alpha, w))
}

/// `x ← (I − 2 w wᵀ) x`.
#[inline]
fn reflect<const L: usize>(x: &mut [f64; L], w: &[f64; L]) {
    let along = dot(x, w);
    for (a, b) in x.iter_mut().zip(w) {
        *a -= 2.0 * along * b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Columns of length `L` from a fixed pseudo-random sequence.
    fn columns<const L: usize>(seed: u64) -> [[f64; L]; MAX_REFLECTORS] {
        let mut state = seed;
        std::array::from_fn(|_| {
            std::array::from_fn(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
        })
    }

    /// `Q R = A P` to rounding, `R` upper triangular with non-increasing |diagonal| (pivoting).
    fn check_qr<const L: usize>(a: &[[f64; L]; MAX_REFLECTORS], k: usize, what: &str) {
        let mut t = *a;
        let qr = pivoted_qr(&mut t, k);
        for (c, column) in t.iter().enumerate().take(k) {
            assert!(column.iter().skip(c + 1).all(|x| *x == 0.0), "{what}: R column {c}");
            let mut rebuilt = *column;
            qr.apply_q(&mut rebuilt, k);
            for (x, y) in rebuilt.iter().zip(&a[qr.perm[c]]) {
                assert!((x - y).abs() < 1e-14, "{what}: column {c}: {x} vs {y}");
            }
        }
        for c in 1..k {
            assert!(t[c][c].abs() <= t[c - 1][c - 1].abs() * (1.0 + 1e-15), "{what}: pivot order");
        }
    }

    #[test]
    fn pivoted_qr_rebuilds_the_matrix_with_orthogonal_q() {
        for (seed, k) in [(1, 6), (2, 4), (3, 1)] {
            check_qr(&columns::<6>(seed), k, &format!("6-entry columns, seed {seed}"));
            // A wide matrix's Aᵀ: columns of eight entries.
            check_qr(&columns::<8>(seed), k, &format!("8-entry columns, seed {seed}"));
        }
        // A zero column (nothing to reflect: the `None` branch) and two equal ones (rank 4).
        let mut a = columns::<6>(4);
        a[2] = [0.0; 6];
        a[5] = a[1];
        check_qr(&a, 6, "rank-deficient");
        let mut t = a;
        pivoted_qr(&mut t, 6);
        assert!(t[5][5].abs() < 1e-15 && t[4][4].abs() < 1e-15, "the two last pivots vanish: {t:?}");
    }

    #[test]
    fn completion_is_orthonormal_and_orthogonal_to_the_kept_columns() {
        // Two orthonormal columns in ℝ⁵, completed by three.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let mut basis = [[0.0; 8]; 8];
        basis[0] = [s, s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        basis[1] = [0.0, 0.0, 0.6, 0.8, 0.0, 0.0, 0.0, 0.0];
        complete_basis(&mut basis, 2, 5);
        for a in 0..5 {
            assert!(basis[a].iter().skip(5).all(|x| *x == 0.0));
            for b in 0..5 {
                let expected = if a == b { 1.0 } else { 0.0 };
                assert!((dot(&basis[a], &basis[b]) - expected).abs() < 1e-14, "{a} {b}");
            }
        }
    }
}
