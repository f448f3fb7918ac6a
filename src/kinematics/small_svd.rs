//! The singular value decomposition of the small matrices the analysis meets (at most 6 rows,
//! at most [`MAX_SMALL_COLS`] columns), on the stack: no allocation, and one decomposition
//! gives the singular values with both full factors `U` (m × m) and `V` (n × n).
//!
//! One-sided Jacobi (Hestenes): the columns of `X` are rotated pairwise until they are
//! orthogonal, `X W = Z Σ`, accumulating the orthogonal `W`. A tall (or square) `A` is `X`
//! itself, so `A = Z Σ Wᵀ`. A wide one (m < n, a redundant arm's 6 × 7) is first factored
//! `Aᵀ P = Q R` (Householder QR, the remaining column of largest norm first) and `X = Rᵀ`
//! (m × m), so `A = (P Z) Σ (Q [W; 0])ᵀ` (Drmač–Veselić 2008): the rotations work on columns of
//! m entries, not n, and `Rᵀ` is closer to orthogonal columns than `A`, so they take fewer
//! sweeps (the Panda at the benchmark pose: 50 rotations in 5 sweeps, against 61 in 6 on `Aᵀ`).
//! For a square matrix the QR costs more than the sweep it saves (the UR5: 50 rotations instead
//! of 61, and slower), so it is not taken there.
//!
//! `V` is exactly orthogonal: `W`, or `Q [W; 0]` with `Q`'s last columns beyond m (the null
//! space of a wide `A`, the complement of its rows' span). `U`'s columns are the rotated columns
//! normalised (`zᵢ = xᵢ / σᵢ`) where `σᵢ` is above the caller's `zero_tolerance`, and an
//! orthonormal completion (Householder) of those where it is not: a vector of a (numerically)
//! zero singular value is then orthogonal to the others to rounding, instead of noise divided by
//! noise. The singular values have high relative accuracy (Demmel–Veselić 1992, which the
//! pivoted QR preserves); nalgebra's Golub–Kahan SVD of the same matrices (`super::svd`, the
//! reference the tests compare against) agrees to rounding.

use super::KinematicsError;
use super::householder::{MAX_REFLECTORS, Qr, complete_basis, dot, pivoted_qr};

/// The most rows [`small_svd`] takes (a twist's six).
pub const MAX_SMALL_ROWS: usize = 6;
// A wide matrix's QR has one reflector for each of its rows.
const _: () = assert!(MAX_SMALL_ROWS == MAX_REFLECTORS);
/// The most columns [`small_svd`] takes (joints of a fast analysis).
pub const MAX_SMALL_COLS: usize = 8;

/// Sweeps before giving up (a 6 × 8 matrix converges in 5 to 8; rounding cannot keep it
/// going, since a pair is rotated only while `|tᵢ·tⱼ| > p ε |tᵢ| |tⱼ|`).
const MAX_SWEEPS: usize = 60;

/// A full SVD `A = U Σ Vᵀ` of a matrix of at most 6 rows and 8 columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmallSvd {
    rows: usize,
    cols: usize,
    sigma: [f64; MAX_SMALL_ROWS],
    /// `u[c]` is column c of `U` (its first `rows` entries).
    u: [[f64; MAX_SMALL_ROWS]; MAX_SMALL_ROWS],
    /// `v[c]` is column c of `V` (its first `cols` entries).
    v: [[f64; MAX_SMALL_COLS]; MAX_SMALL_COLS],
    /// Whether the accumulated factor (`V` of a tall matrix, `U` of a wide one) was computed
    /// (see [`small_svd_beyond_rank`]).
    accumulated: bool,
}

impl SmallSvd {
    /// An SVD of no matrix, for [`small_svd_into`] to fill.
    pub const EMPTY: SmallSvd = SmallSvd {
        rows: 0,
        cols: 0,
        sigma: [0.0; MAX_SMALL_ROWS],
        u: [[0.0; MAX_SMALL_ROWS]; MAX_SMALL_ROWS],
        v: [[0.0; MAX_SMALL_COLS]; MAX_SMALL_COLS],
        accumulated: false,
    };

    /// The min(m, n) singular values, descending.
    pub fn singular_values(&self) -> &[f64] {
        &self.sigma[..self.rows.min(self.cols)]
    }

    /// Column `c` of `U` (m entries), `c < m`. Zero where [`small_svd_beyond_rank`] left it out.
    pub fn u_column(&self, c: usize) -> &[f64] {
        &self.u[c][..self.rows]
    }

    /// Column `c` of `V` (n entries), `c < n`. Zero where [`small_svd_beyond_rank`] left it out.
    pub fn v_column(&self, c: usize) -> &[f64] {
        &self.v[c][..self.cols]
    }

    /// Whether both factors are complete: always for [`small_svd`]; for
    /// [`small_svd_beyond_rank`], where the matrix has rank below min(m, n).
    pub fn has_both_factors(&self) -> bool {
        self.accumulated
    }
}

/// The SVD of the `m` rows `start..start + m` of the matrix whose columns are `columns`
/// (each a 6-vector, so `n = columns.len()`). Singular values at or below `zero_tolerance`
/// (absolute) get the vectors of the normalised side from the orthogonal completion.
#[inline(always)]
pub fn small_svd(
    columns: &[[f64; 6]],
    start: usize,
    m: usize,
    zero_tolerance: f64,
) -> Result<SmallSvd, KinematicsError> {
    returned(|out| small_svd_into(columns, start, m, zero_tolerance, out))
}

/// The SVD that `fill` writes, returned.
#[inline(always)]
fn returned(fill: impl FnOnce(&mut SmallSvd) -> Result<(), KinematicsError>) -> Result<SmallSvd, KinematicsError> {
    let mut out = SmallSvd::EMPTY;
    fill(&mut out)?;
    Ok(out)
}

/// [`small_svd`] into `out`, which it overwrites (on an error, with unspecified values),
/// instead of returning the result through each call that makes it.
#[inline(always)]
pub fn small_svd_into(
    columns: &[[f64; 6]],
    start: usize,
    m: usize,
    zero_tolerance: f64,
    out: &mut SmallSvd,
) -> Result<(), KinematicsError> {
    decompose(columns, start, m, zero_tolerance, true, out)
}

/// [`small_svd`] for a caller that reads the factors' columns beyond the rank only (the null
/// space, the lost directions), the rank counting the values above `zero_tolerance`. `V`
/// has such columns among its first min(m, n) only when the matrix is rank-deficient, so the
/// rotations are accumulated only then (they are done again with it: the same rotations, to the
/// bit). At full rank those columns are left zero, which saves a third of the work of each
/// rotation; `V`'s columns beyond min(m, n) (a wide matrix's null space), the values and `U` are
/// [`small_svd`]'s either way.
#[inline(always)]
pub fn small_svd_beyond_rank(
    columns: &[[f64; 6]],
    start: usize,
    m: usize,
    zero_tolerance: f64,
) -> Result<SmallSvd, KinematicsError> {
    returned(|out| small_svd_beyond_rank_into(columns, start, m, zero_tolerance, out))
}

/// [`small_svd_beyond_rank`] into `out`, as [`small_svd_into`].
#[inline(always)]
pub fn small_svd_beyond_rank_into(
    columns: &[[f64; 6]],
    start: usize,
    m: usize,
    zero_tolerance: f64,
    out: &mut SmallSvd,
) -> Result<(), KinematicsError> {
    decompose(columns, start, m, zero_tolerance, false, out)?;
    if out.singular_values().iter().all(|&s| s > zero_tolerance) {
        return Ok(());
    }
    decompose(columns, start, m, zero_tolerance, true, out)
}

/// One matrix's SVD into `out`, the rotations' factor accumulated if `accumulate`.
#[inline(always)]
fn decompose(
    columns: &[[f64; 6]],
    start: usize,
    m: usize,
    zero_tolerance: f64,
    accumulate: bool,
    out: &mut SmallSvd,
) -> Result<(), KinematicsError> {
    // Columns of `T` as long as they need to be: six entries unless `A` is wide with more
    // than six columns.
    if m >= columns.len() || columns.len() <= MAX_SMALL_ROWS {
        run::<MAX_SMALL_ROWS>(columns, start, m, zero_tolerance, accumulate, out)
    } else {
        run::<MAX_SMALL_COLS>(columns, start, m, zero_tolerance, accumulate, out)
    }
}

/// [`decompose`] with columns of `T` `P` entries long. A tall (or square) `A` is rotated as it
/// is; a wide one is factored first, `Aᵀ P = Q R`, and `Rᵀ` (m × m) is rotated.
fn run<const P: usize>(
    columns: &[[f64; 6]],
    start: usize,
    m: usize,
    zero_tolerance: f64,
    accumulate: bool,
    out: &mut SmallSvd,
) -> Result<(), KinematicsError> {
    let mut t = Loaded::<P>::load(columns, start, m)?;
    if t.tall {
        let mut work = Work::columns_of(&t, accumulate);
        work.rotate_until_orthogonal()?;
        finish(&t, None, &work, zero_tolerance, out);
    } else {
        let qr = t.factor();
        let mut work = Work::transposed_r(&t, accumulate);
        work.rotate_until_orthogonal()?;
        finish(&t, Some(&qr), &work, zero_tolerance, out);
    }
    Ok(())
}

/// The round-robin schedule (the circle method) of the pairs of `k` columns: `k − 1` rounds
/// (`k` when `k` is odd) of disjoint pairs, so each pair once per sweep.
#[derive(Clone, Copy)]
struct Schedule {
    rounds: [[(usize, usize); 3]; 5],
    pairs_in_round: [usize; 5],
}

/// [`Schedule`]s for `k = 0..=6`, computed at compile time.
const SCHEDULES: [Schedule; MAX_SMALL_ROWS + 1] = {
    let mut schedules = [Schedule { rounds: [[(0, 0); 3]; 5], pairs_in_round: [0; 5] }; MAX_SMALL_ROWS + 1];
    let mut k = 2;
    while k <= MAX_SMALL_ROWS {
        let players = k + k % 2;
        let mut ring = [0, 1, 2, 3, 4, 5];
        let mut round = 0;
        while round + 1 < players {
            let mut i = 0;
            while i < players / 2 {
                let (a, b) = (ring[i], ring[players - 1 - i]);
                if a < k && b < k {
                    let slot = schedules[k].pairs_in_round[round];
                    schedules[k].rounds[round][slot] = if a < b { (a, b) } else { (b, a) };
                    schedules[k].pairs_in_round[round] += 1;
                }
                i += 1;
            }
            // Rotate ring[1..players] right by one.
            let last = ring[players - 1];
            let mut j = players - 1;
            while j > 1 {
                ring[j] = ring[j - 1];
                j -= 1;
            }
            ring[1] = last;
            round += 1;
        }
        k += 1;
    }
    schedules
};

/// `T` (`A`, or `Aᵀ` when `A` is wide) in columns of `P` entries, scaled to largest |entry| 1
/// so no square overflows; after [`Loaded::factor`], `R` in its upper triangle.
struct Loaded<const P: usize> {
    /// `t[c][r]`, zero beyond each column's length.
    t: [[f64; P]; MAX_SMALL_ROWS],
    rows: usize,
    cols: usize,
    /// Whether `T` is `A` (m ≥ n) rather than `Aᵀ`.
    tall: bool,
    /// Length of the columns of `T`, max(m, n).
    p: usize,
    /// Number of columns of `T`, min(m, n).
    k: usize,
    /// The largest |entry| of `A`, divided out of `T`.
    scale: f64,
}

impl<const P: usize> Loaded<P> {
    #[inline(always)]
    fn load(columns: &[[f64; 6]], start: usize, m: usize) -> Result<Loaded<P>, KinematicsError> {
        let n = columns.len();
        if m == 0 || start + m > MAX_SMALL_ROWS {
            return Err(KinematicsError::ShapeMismatch {
                what: "small SVD rows",
                expected: MAX_SMALL_ROWS,
                got: start + m,
            });
        }
        if n == 0 || n > MAX_SMALL_COLS {
            return Err(KinematicsError::ShapeMismatch { what: "small SVD columns", expected: MAX_SMALL_COLS, got: n });
        }
        if !columns.iter().all(|c| c[start..start + m].iter().all(|x| x.is_finite())) {
            return Err(KinematicsError::NonFiniteInput { what: "the matrix to decompose" });
        }
        let tall = m >= n;
        let (p, k) = if tall { (m, n) } else { (n, m) };
        if p > P {
            return Err(KinematicsError::ShapeMismatch { what: "small SVD column length", expected: P, got: p });
        }
        let scale = columns.iter().flat_map(|c| c[start..start + m].iter()).fold(0.0f64, |s, x| s.max(x.abs()));
        let inverse = if scale > 0.0 { 1.0 / scale } else { 1.0 };
        let mut loaded = Loaded { t: [[0.0; P]; MAX_SMALL_ROWS], rows: m, cols: n, tall, p, k, scale };
        for (c, column) in columns.iter().enumerate() {
            for (r, x) in column[start..start + m].iter().enumerate() {
                let (tc, tr) = if tall { (c, r) } else { (r, c) };
                loaded.t[tc][tr] = x * inverse;
            }
        }
        Ok(loaded)
    }

    /// Pivoted Householder QR in place ([`pivoted_qr`]): `t[c][r]` becomes `R[r][c]` for
    /// `r ≤ c`.
    #[inline(always)]
    fn factor(&mut self) -> Qr<P> {
        pivoted_qr(&mut self.t, self.k)
    }
}

/// The matrix `X` being rotated (`A` itself when it is tall, m × n; `Rᵀ` of a wide one's
/// `Aᵀ P = Q R`, m × m; in columns of six entries), the accumulated rotations `W`, and the
/// squared column norms.
struct Work {
    /// `x[c][r]`, zero beyond `k`.
    x: [[f64; MAX_SMALL_ROWS]; MAX_SMALL_ROWS],
    /// `w[c][r]`: the rotations (the identity unless `accumulate`).
    w: [[f64; MAX_SMALL_ROWS]; MAX_SMALL_ROWS],
    /// Whether the rotations are applied to `w` too.
    accumulate: bool,
    /// `|x[c]|²`: exact at the start of each sweep, then updated by each rotation.
    norms2: [f64; MAX_SMALL_ROWS],
    /// Length of the columns, m.
    len: usize,
    /// Number of columns, min(m, n).
    k: usize,
}

impl Work {
    /// `X = A` for a tall `A` (`t` holding `A`).
    #[inline(always)]
    fn columns_of<const P: usize>(t: &Loaded<P>, accumulate: bool) -> Work {
        let mut work = Work::identity(t.p, t.k, accumulate);
        for (x, column) in work.x.iter_mut().zip(&t.t).take(t.k) {
            x.copy_from_slice(&column[..MAX_SMALL_ROWS]);
        }
        work
    }

    /// `X = Rᵀ` (`t` holding `R` after [`Loaded::factor`]): column `i` of `X` is row `i` of `R`.
    #[inline(always)]
    fn transposed_r<const P: usize>(r: &Loaded<P>, accumulate: bool) -> Work {
        let k = r.k;
        let mut work = Work::identity(k, k, accumulate);
        for i in 0..k {
            for c in i..k {
                work.x[i][c] = r.t[c][i];
            }
        }
        work
    }

    /// Zero columns of length `len`, `W = I` (k × k).
    #[inline(always)]
    fn identity(len: usize, k: usize, accumulate: bool) -> Work {
        let mut work = Work {
            x: [[0.0; MAX_SMALL_ROWS]; MAX_SMALL_ROWS],
            w: [[0.0; MAX_SMALL_ROWS]; MAX_SMALL_ROWS],
            accumulate,
            norms2: [0.0; MAX_SMALL_ROWS],
            len,
            k,
        };
        for (c, column) in work.w.iter_mut().enumerate().take(k) {
            column[c] = 1.0;
        }
        work
    }

    /// One-sided Jacobi: sweeps of the [`Schedule`]'s rounds until no pair is rotated, accumulating
    /// the rotations in `w` if `self.accumulate`. A pair is rotated while
    /// `(xᵢ·xⱼ)² > (m ε)² |xᵢ|² |xⱼ|²`; a column whose square underflows (|x| < 1e-154, the
    /// largest entry of `A` being 1) counts as zero.
    ///
    /// The squared norms are taken exactly at the start of each sweep and then updated by each
    /// rotation, `|xᵢ'|² = |xᵢ|² − τ γ` and `|xⱼ'|² = |xⱼ|² + τ γ` (τ the tangent, γ = xᵢ·xⱼ;
    /// Demmel–Veselić, as LAPACK's `dgesvj`), so a pair costs one dot product, not three. An
    /// update that cancels (to under a hundredth of the old value, where it could have lost
    /// more than two digits) is replaced by the exact norm.
    fn rotate_until_orthogonal(&mut self) -> Result<(), KinematicsError> {
        let threshold = self.len as f64 * f64::EPSILON;
        let threshold = threshold * threshold;
        let schedule = &SCHEDULES[self.k];
        for _ in 0..MAX_SWEEPS {
            for c in 0..self.k {
                self.norms2[c] = dot(&self.x[c], &self.x[c]);
            }
            let mut rotated = false;
            for round in 0..5 {
                let count = schedule.pairs_in_round[round];
                // All rotations of a round first (the pairs are disjoint), then apply them.
                let mut rotation = [(1.0, 0.0, 0.0, false); 3];
                for (slot, &(i, j)) in schedule.rounds[round][..count].iter().enumerate() {
                    let gamma = dot(&self.x[i], &self.x[j]);
                    let (alpha, beta) = (self.norms2[i], self.norms2[j]);
                    if alpha == 0.0 || beta == 0.0 || gamma * gamma <= threshold * alpha * beta {
                        continue;
                    }
                    let d = beta - alpha;
                    let (c, tangent) = if d.abs() > SMALL_ANGLE * gamma.abs() && d.abs() > 1e-100 {
                        small_rotation(d, gamma)
                    } else {
                        general_rotation(d, gamma)
                    };
                    rotation[slot] = (c, c * tangent, tangent * gamma, true);
                }
                for (slot, &(i, j)) in schedule.rounds[round][..count].iter().enumerate() {
                    let (c, s, shift, active) = rotation[slot];
                    if active {
                        rotated = true;
                        let (left, right) = self.x.split_at_mut(j);
                        rotate_pair(&mut left[i], &mut right[0], c, s);
                        if self.accumulate {
                            let (left, right) = self.w.split_at_mut(j);
                            rotate_pair(&mut left[i], &mut right[0], c, s);
                        }
                        for (column, updated) in [(i, self.norms2[i] - shift), (j, self.norms2[j] + shift)] {
                            self.norms2[column] = if updated > 0.01 * self.norms2[column] {
                                updated
                            } else {
                                dot(&self.x[column], &self.x[column])
                            };
                        }
                    }
                }
            }
            if !rotated {
                return Ok(());
            }
        }
        Err(KinematicsError::SvdFailed)
    }
}

/// The factors from `X W = Z Σ`: the values sorted; `U` from the rotated columns normalised
/// (`zᵢ = xᵢ / σᵢ` where `σᵢ` is above the tolerance, an orthonormal completion of those where it
/// is not), `V = W` if the rotations were accumulated. For a wide `A` (`qr`: `Aᵀ P = Q R`,
/// `X = Rᵀ`, so `R = W Σ Zᵀ` and `A = (P Z) Σ (Q W)ᵀ`): `U = P Z`, `V = Q [W; 0]`, and beyond
/// `m` the columns `Q eᵢ` (the null space, the complement of `Aᵀ`'s column space) always.
#[inline(always)]
fn finish<const P: usize>(t: &Loaded<P>, qr: Option<&Qr<P>>, work: &Work, zero_tolerance: f64, out: &mut SmallSvd) {
    let (m, n, k) = (t.rows, t.cols, t.k);
    let mut norms = [0.0; MAX_SMALL_ROWS];
    for (c, norm) in norms.iter_mut().enumerate().take(k) {
        *norm = dot(&work.x[c], &work.x[c]).sqrt();
    }
    // Descending, ties in index order: an insertion sort of at most six, inline (the library's
    // stable sort is a call, for the same comparisons).
    let mut order = [0, 1, 2, 3, 4, 5];
    for i in 1..k {
        let mut j = i;
        while j > 0 && norms[order[j]].total_cmp(&norms[order[j - 1]]).is_gt() {
            order.swap(j, j - 1);
            j -= 1;
        }
    }
    let mut sigma = [0.0; MAX_SMALL_ROWS];
    for (s, &c) in sigma.iter_mut().zip(&order).take(k) {
        *s = norms[c] * t.scale;
    }
    out.rows = m;
    out.cols = n;
    out.sigma = sigma;
    out.u = [[0.0; MAX_SMALL_ROWS]; MAX_SMALL_ROWS];
    out.v = [[0.0; MAX_SMALL_COLS]; MAX_SMALL_COLS];
    out.accumulated = work.accumulate;
    // U: zᵢ for σᵢ above the tolerance, then the completion (then P for a wide A).
    let mut z = [[0.0; MAX_SMALL_COLS]; MAX_SMALL_COLS];
    let mut kept = 0;
    while kept < k && sigma[kept] > zero_tolerance && norms[order[kept]] > 0.0 {
        let inverse = 1.0 / norms[order[kept]];
        for (out, x) in z[kept].iter_mut().zip(&work.x[order[kept]]) {
            *out = x * inverse;
        }
        kept += 1;
    }
    complete_basis(&mut z, kept, m);
    // V: W (then Q [W; 0] and Q eᵢ beyond m for a wide A). Fixed-length copies (the compiler
    // turns a copy of a variable length into a call).
    if work.accumulate {
        for (target, &c) in out.v.iter_mut().zip(&order).take(k) {
            target[..MAX_SMALL_ROWS].copy_from_slice(&work.w[c]);
        }
    }
    match qr {
        None => {
            for (target, column) in out.u.iter_mut().zip(&z) {
                target.copy_from_slice(&column[..MAX_SMALL_ROWS]);
            }
        }
        Some(qr) => {
            for (target, column) in out.u.iter_mut().zip(&z).take(m) {
                for (r, x) in column.iter().enumerate().take(m) {
                    target[qr.perm[r]] = *x;
                }
            }
            for (c, target) in out.v.iter_mut().enumerate().take(n) {
                if c >= k {
                    target[c] = 1.0;
                } else if !work.accumulate {
                    continue;
                }
                let mut x = [0.0; P];
                x.copy_from_slice(&target[..P]);
                qr.apply_q(&mut x, k);
                target[..P].copy_from_slice(&x);
            }
        }
    }
}

/// Where `|β − α| > SMALL_ANGLE |γ|` (so `|ζ| > 10⁴` and the angle is below 5·10⁻⁵, most
/// rotations of the last sweeps), [`small_rotation`] gives the rotation without square roots.
const SMALL_ANGLE: f64 = 2e4;

/// The cosine and tangent of Rutishauser's rotation for `d = β − α` and `γ` with
/// `|ζ| = |d / 2γ| > 10⁴`, by their series, without square roots and with one division:
/// `τ = 1 / (ζ + sign(ζ) √(1 + ζ²)) = 2ζ / (4ζ² + 1) · (1 + O(ζ⁻⁴)) = d γ / (d² + γ²)`, and
/// `c = 1 / √(1 + τ²) = 1 − τ²/2 + O(τ⁴)`. With `|τ| < 5·10⁻⁵` the terms left out are below
/// 10⁻¹⁷ relative: both are the exact formulas' to rounding. (Series with more terms from
/// `|ζ| > 100` on were measured too: no faster.)
#[inline]
fn small_rotation(d: f64, gamma: f64) -> (f64, f64) {
    let tangent = d * gamma / (d * d + gamma * gamma);
    (1.0 - 0.5 * tangent * tangent, tangent)
}

/// The cosine and tangent of Rutishauser's rotation for `d = β − α` and `γ` (the tangent
/// of the angle that zeroes `xᵢ·xⱼ`, the smaller root): `τ = sign(ζ) / (|ζ| + √(1 + ζ²))` with
/// `ζ = d / 2γ`, and `c = 1 / √(1 + τ²)`. Written without `ζ`, `τ = sign(d) 2γ / D` with
/// `D = |d| + √(d² + 4γ²)`, and `c = D / √(D² + 4γ²)`: two square roots and one division in a
/// row where the form in `ζ` has three divisions and two square roots (a round of rotations
/// waits on them). `d` and `γ` are at most the matrix's size (its largest entry is 1), so the
/// squares cannot overflow; where they could underflow (`|γ| ≤ 1e-150`) the form in `ζ` is
/// taken.
#[inline]
fn general_rotation(d: f64, gamma: f64) -> (f64, f64) {
    if gamma.abs() > 1e-150 {
        let two_gamma = 2.0 * gamma;
        let big = d.abs() + (d * d + two_gamma * two_gamma).sqrt();
        // `signum` of ±0 is ±1, as `ζ`'s sign is `d`'s times `γ`'s.
        (big / (big * big + two_gamma * two_gamma).sqrt(), d.signum() * two_gamma / big)
    } else {
        let zeta = d / (2.0 * gamma);
        let tangent =
            if zeta.abs() > 1e150 { 0.5 / zeta } else { zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt()) };
        (1.0 / (1.0 + tangent * tangent).sqrt(), tangent)
    }
}

#[inline]
fn rotate_pair<const L: usize>(a: &mut [f64; L], b: &mut [f64; L], c: f64, s: f64) {
    for (x, y) in a.iter_mut().zip(b.iter_mut()) {
        let (u, v) = (*x, *y);
        *x = c * u - s * v;
        *y = s * u + c * v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::svd::full_svd;
    use nalgebra::DMatrix;

    fn matrix(columns: &[[f64; 6]], start: usize, m: usize) -> DMatrix<f64> {
        DMatrix::from_fn(m, columns.len(), |r, c| columns[c][start + r])
    }

    /// `U Σ Vᵀ` rebuilds the matrix, both factors are orthogonal, and the values are nalgebra's.
    fn check(columns: &[[f64; 6]], start: usize, m: usize) {
        let a = matrix(columns, start, m);
        let n = columns.len();
        let svd = small_svd(columns, start, m, 1e-9).unwrap();
        let u = DMatrix::from_fn(m, m, |r, c| svd.u_column(c)[r]);
        let v = DMatrix::from_fn(n, n, |r, c| svd.v_column(c)[r]);
        let mut sigma = DMatrix::zeros(m, n);
        for (i, s) in svd.singular_values().iter().enumerate() {
            sigma[(i, i)] = *s;
        }
        let rebuilt = &u * sigma * v.transpose();
        assert!((rebuilt - &a).abs().max() < 1e-14, "U Σ Vᵀ ≠ A for\n{a}");
        assert!((u.transpose() * &u - DMatrix::identity(m, m)).abs().max() < 1e-14);
        assert!((v.transpose() * &v - DMatrix::identity(n, n)).abs().max() < 1e-14);
        let reference = full_svd(&a).unwrap();
        for (s, r) in svd.singular_values().iter().zip(&reference.singular_values) {
            assert!((s - r).abs() < 1e-14, "{s} vs {r}");
        }
    }

    fn pseudo_random(n: usize, seed: u64) -> Vec<[f64; 6]> {
        let mut state = seed;
        (0..n)
            .map(|_| {
                let mut c = [0.0; 6];
                for x in &mut c {
                    state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    *x = ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
                }
                c
            })
            .collect()
    }

    #[test]
    fn every_shape_rebuilds_and_matches_nalgebra() {
        for n in 1..=MAX_SMALL_COLS {
            for (start, m) in [(0, 6), (0, 3), (3, 3), (1, 2), (0, 1)] {
                for seed in 0..5 {
                    check(&pseudo_random(n, seed * 31 + n as u64), start, m);
                }
            }
        }
    }

    #[test]
    fn rank_deficient_vectors_are_orthogonal_completions() {
        // Column 3 = column 0 + column 1, column 4 = 0: rank 3 of 6 × 5, 2-D null space.
        let mut columns = pseudo_random(5, 7);
        columns[3] = std::array::from_fn(|r| columns[0][r] + columns[1][r]);
        columns[4] = [0.0; 6];
        check(&columns, 0, 6);
        let svd = small_svd(&columns, 0, 6, 1e-9).unwrap();
        let s = svd.singular_values();
        assert!(s[2] > 1e-3 && s[3] < 1e-14 && s[4] < 1e-14, "{s:?}");
        let a = matrix(&columns, 0, 6);
        for c in 3..5 {
            let null = DMatrix::from_column_slice(5, 1, svd.v_column(c));
            assert!((&a * null).abs().max() < 1e-14);
        }
        // The zero matrix: all values zero, both factors the identity's completion.
        let zero = [[0.0; 6]; 4];
        let svd = small_svd(&zero, 0, 6, 1e-9).unwrap();
        assert_eq!(svd.singular_values(), &[0.0; 4]);
        check(&zero, 0, 6);
    }

    /// Values and `U` are `small_svd`'s to the bit; `V`'s first min(m, n) columns are there
    /// exactly where the matrix is rank-deficient, its others always, and then they are
    /// `small_svd`'s too.
    #[test]
    fn factors_beyond_the_rank_are_small_svds() {
        for n in 1..=MAX_SMALL_COLS {
            for deficient in [false, true] {
                let mut columns = pseudo_random(n, 90 + n as u64);
                if deficient {
                    columns[n - 1] = [0.0; 6];
                }
                for m in [6, 3] {
                    let full = small_svd(&columns, 0, m, 1e-9).unwrap();
                    let lazy = small_svd_beyond_rank(&columns, 0, m, 1e-9).unwrap();
                    assert_eq!(lazy.singular_values(), full.singular_values());
                    let rank = full.singular_values().iter().filter(|&&s| s > 1e-9).count();
                    let both = rank < m.min(n);
                    assert_eq!(lazy.has_both_factors(), both, "n {n} m {m}");
                    assert!(full.has_both_factors());
                    // The rotations' factor is V; its columns beyond min(m, n) (a wide matrix's
                    // null space) are always there.
                    let k = m.min(n);
                    for c in 0..m {
                        assert_eq!(lazy.u_column(c), full.u_column(c), "n {n} m {m} U column {c}");
                    }
                    for c in 0..n {
                        if both || c >= k {
                            assert_eq!(lazy.v_column(c), full.v_column(c), "n {n} m {m} V column {c}");
                        } else {
                            assert!(lazy.v_column(c).iter().all(|x| *x == 0.0));
                        }
                    }
                }
            }
        }
    }

    /// The rotation from `d` and `γ` is Rutishauser's in `ζ` to a few ulps (and zeroes the
    /// pair), for either sign of each, `d = ±0`, and `γ` either side of the underflow guard.
    #[test]
    fn general_rotations_are_rutishauser_s() {
        for gamma in [1.0f64, -0.3, 1e-7, -2e-40, 5e-150, 3e-151, -1e-200] {
            for ratio in [0.0, -0.0, 1e-3, -0.7, 1.0, 3.0, -150.0, 2e4, -2e4] {
                let d = ratio * gamma.abs();
                let zeta = d / (2.0 * gamma);
                let tangent = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + tangent * tangent).sqrt();
                let (fast_c, fast_tangent) = general_rotation(d, gamma);
                assert!((fast_tangent - tangent).abs() <= 4.0 * f64::EPSILON * tangent.abs(), "{d} {gamma}");
                assert!((fast_c - c).abs() <= 2.0 * f64::EPSILON, "{d} {gamma}");
                // It zeroes the pair's product: (c² − s²) γ + c s (α − β) = 0 for s = c τ.
                let s = fast_c * fast_tangent;
                let residual = (fast_c * fast_c - s * s) * gamma - fast_c * s * d;
                assert!(residual.abs() <= 8.0 * f64::EPSILON * gamma.abs().max(d.abs()), "{d} {gamma}: {residual}");
            }
        }
    }

    /// The square-root-free rotation of small angles is the exact formulas' to rounding, across
    /// the range where it is taken.
    #[test]
    fn small_rotations_are_the_exact_ones() {
        for gamma in [1.0f64, -0.3, 1e-7, -2e-40] {
            for ratio in [2.0001e4f64, 3e4, 1e6, 1e9, -2.5e4, -1e12] {
                let d = ratio * gamma.abs();
                let zeta = d / (2.0 * gamma);
                let tangent = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + tangent * tangent).sqrt();
                let (fast_c, fast_tangent) = small_rotation(d, gamma);
                assert!((fast_tangent - tangent).abs() <= 2.0 * f64::EPSILON * tangent.abs(), "{d} {gamma}");
                assert!((fast_c - c).abs() <= f64::EPSILON, "{d} {gamma}");
            }
        }
    }

    #[test]
    fn bad_input_is_refused() {
        let mut columns = pseudo_random(3, 1);
        columns[1][2] = f64::NAN;
        assert!(matches!(small_svd(&columns, 0, 6, 1e-9), Err(KinematicsError::NonFiniteInput { .. })));
        assert!(small_svd(&pseudo_random(9, 1), 0, 6, 1e-9).is_err());
        assert!(small_svd(&pseudo_random(3, 1), 4, 3, 1e-9).is_err());
        // Huge and tiny entries are scaled, not overflowed.
        let mut huge = pseudo_random(4, 2);
        for c in &mut huge {
            for x in c.iter_mut() {
                *x *= 1e200;
            }
        }
        let svd = small_svd(&huge, 0, 6, 0.0).unwrap();
        assert!(svd.singular_values().iter().all(|s| s.is_finite() && *s > 1e190));
    }
}
