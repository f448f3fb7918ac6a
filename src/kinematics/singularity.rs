//! Singularity analysis of the geometric Jacobian: SVD, rank at an explicit tolerance,
//! manipulability, condition number, lost end-effector directions, null-space joint motions,
//! the seed note's geometric singularity patterns and spherical-wrist decoupling.
//!
//! Tolerances are always arguments ([`AnalysisOptions`]): `rank_tolerance` is an absolute bound
//! on singular values; `geometry_tolerance` bounds `|a × b|` for unit axis directions and
//! distances between axes in metres.

use std::collections::BTreeSet;

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::chain::{Chain, JointKind};
use super::ellipsoid::{Ellipsoid, Ellipsoids, ellipsoids};
use super::forward::JointAxis;
use super::jacobian::TWIST_ROWS;
pub use super::svd::{FullSvd, full_svd};
use super::{DEFAULT_GEOMETRY_TOLERANCE, DEFAULT_RANK_TOLERANCE, KinematicsError};

/// Which rows of the geometric Jacobian to analyse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum RowSet {
    /// All six rows `[v; ω]`.
    #[default]
    All,
    /// The linear rows `v` (position-only tasks).
    Linear,
    /// The angular rows `ω` (orientation-only tasks).
    Angular,
}

impl RowSet {
    /// `all`, `linear` or `angular`.
    pub fn name(self) -> &'static str {
        match self {
            RowSet::All => "all",
            RowSet::Linear => "linear",
            RowSet::Angular => "angular",
        }
    }

    /// First row and row count in `[v; ω]`.
    pub fn range(self) -> (usize, usize) {
        match self {
            RowSet::All => (0, 6),
            RowSet::Linear => (0, 3),
            RowSet::Angular => (3, 3),
        }
    }

    /// The labels of the selected rows.
    pub fn labels(self) -> &'static [&'static str] {
        let (start, count) = self.range();
        &TWIST_ROWS[start..start + count]
    }
}

/// Options of [`Chain::analyze`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisOptions {
    /// Rows of the geometric Jacobian to analyse.
    pub rows: RowSet,
    /// A singular value `σ ≤ rank_tolerance` counts as zero.
    pub rank_tolerance: f64,
    /// Tolerance of the geometric pattern tests (unit-vector cross products, metres).
    pub geometry_tolerance: f64,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            rows: RowSet::All,
            rank_tolerance: DEFAULT_RANK_TOLERANCE,
            geometry_tolerance: DEFAULT_GEOMETRY_TOLERANCE,
        }
    }
}

/// Makes a basis vector's sign canonical (largest-magnitude component positive) so output is
/// reproducible.
fn canonical_sign(v: Vec<f64>) -> Vec<f64> {
    if canonical_sign_is_negative(&v) { v.into_iter().map(|x| -x).collect() } else { v }
}

/// Whether [`canonical_sign`] flips `v`: its first component of largest magnitude (by more
/// than 1e-12) is negative.
pub(crate) fn canonical_sign_is_negative(v: &[f64]) -> bool {
    let mut best = 0.0f64;
    for &x in v {
        if x.abs() > best.abs() + 1e-12 {
            best = x;
        }
    }
    best < 0.0
}

/// The note's singularity patterns (plus four parallel axes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PatternKind {
    /// Two (or more) revolute axes on one line.
    CollinearRevolute,
    /// Three (or more) parallel revolute axes in one plane.
    ParallelCoplanar,
    /// Four (or more) revolute axes through one point.
    FourIntersecting,
    /// Four (or more) parallel revolute axes.
    FourParallel,
}

impl PatternKind {
    /// `collinear-revolute`, `parallel-coplanar`, `four-intersecting`, `four-parallel`.
    pub fn name(self) -> &'static str {
        match self {
            PatternKind::CollinearRevolute => "collinear-revolute",
            PatternKind::ParallelCoplanar => "parallel-coplanar",
            PatternKind::FourIntersecting => "four-intersecting",
            PatternKind::FourParallel => "four-parallel",
        }
    }
}

/// A detected pattern and the (physical, zero-based) joints taking part.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SingularityPattern {
    /// Which pattern.
    pub kind: PatternKind,
    /// Indices into [`Chain::joints`], ascending.
    pub joints: Vec<usize>,
}

/// `|v| ≤ tol`, without the square root.
#[inline]
fn within(v: &Vector3<f64>, tol: f64) -> bool {
    v.norm_squared() <= tol * tol
}

fn parallel(a: &JointAxis, b: &JointAxis, tol: f64) -> bool {
    within(&a.direction.cross(&b.direction), tol)
}

/// Whether `point` lies within `tol` of the line.
fn near_line(point: &Vector3<f64>, line: &JointAxis, tol: f64) -> bool {
    within(&(point - line.point).cross(&line.direction), tol)
}

fn collinear(a: &JointAxis, b: &JointAxis, tol: f64) -> bool {
    parallel(a, b, tol) && near_line(&b.point, a, tol)
}

/// Whether two lines come within `limit` of each other: the distance of either's point from
/// the other (what it is for parallel lines, and what keeps nearly parallel ones, whose common
/// normal is rounding noise, from reading farther apart than they are), or along the common
/// normal `n = a × b`, `|(p_b − p_a) · n| ≤ limit |n|`.
fn lines_within(a: &JointAxis, b: &JointAxis, limit: f64) -> bool {
    if near_line(&b.point, a, limit) || near_line(&a.point, b, limit) {
        return true;
    }
    let normal = a.direction.cross(&b.direction);
    let along = (b.point - a.point).dot(&normal);
    normal != Vector3::zeros() && along * along <= limit * limit * normal.norm_squared()
}

/// The least-squares common point of some lines, if every line passes within `tol` of it:
/// the minimum-norm solution of `Σ (I − d dᵀ) x = Σ (I − d dᵀ) p`, eigenvalues at most `tol`
/// counted as zero (parallel lines leave their direction free).
///
/// For two lines the eigenvectors are known in closed form (`pair_eigen`), which is most of the
/// calls (every crossing pair of the four-axes test); three or more take [`symmetric_eigen3`].
fn common_point(lines: &[&JointAxis], tol: f64) -> Option<Vector3<f64>> {
    let mut b = Vector3::zeros();
    for line in lines {
        b += line.point - line.direction * line.direction.dot(&line.point);
    }
    let (values, vectors) = match lines {
        [first, second] => pair_eigen(&first.direction, &second.direction)?,
        _ => {
            let mut a = Matrix3::zeros();
            for line in lines {
                a += Matrix3::identity() - line.direction * line.direction.transpose();
            }
            symmetric_eigen3(&a)?
        }
    };
    let mut x = Vector3::zeros();
    for i in 0..3 {
        if values[i] > tol {
            let v = vectors.column(i);
            x += v * (v.dot(&b) / values[i]);
        }
    }
    lines.iter().all(|line| near_line(&x, line, tol)).then_some(x)
}

/// The eigen-decomposition of `2 I − d₁d₁ᵀ − d₂d₂ᵀ` (two lines' normal equations) for unit
/// `d₁`, `d₂`: with `d₂` turned so that `c = d₁·d₂ ≥ 0` (a line has no orientation), the
/// eigenvalue `1 − c = |d₁ − d₂|²/2` along `d₁ + d₂`, and `2` and `1 + c` on the plane normal
/// to it (along `n = d₁ × d₂` and `n × (d₁ + d₂)`; any basis of that plane when `n` vanishes,
/// where both values are 2). A non-finite direction gives `None`.
fn pair_eigen(d1: &Vector3<f64>, d2: &Vector3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
    if !(d1.iter().chain(d2.iter()).all(|x| x.is_finite())) {
        return None;
    }
    let d2 = if d1.dot(d2) < 0.0 { -d2 } else { *d2 };
    let small = 0.5 * (d1 - d2).norm_squared();
    let along = (d1 + d2).normalize();
    let normal = d1.cross(&d2);
    let length = normal.norm();
    let normal = if length > 0.0 {
        normal / length
    } else {
        // Any unit vector normal to `along`: cross it with the axis it is farthest from.
        let k = along.iamin();
        along.cross(&Vector3::ith(k, 1.0)).normalize()
    };
    let third = normal.cross(&along);
    Some((Vector3::new(small, 2.0, 2.0 - small), Matrix3::from_columns(&[along, normal, third])))
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3 × 3 matrix by cyclic Jacobi
/// rotations; `None` for a non-finite matrix. (nalgebra's 3 × 3 SVD, used here before, costs
/// about five times as much.)
fn symmetric_eigen3(m: &Matrix3<f64>) -> Option<(Vector3<f64>, Matrix3<f64>)> {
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

/// Detects the seed note's patterns among the revolute axes (prismatic axes take no part).
///
/// Each pattern is reported once with all joints that satisfy it (maximal sets). A parallel
/// triple that contains a collinear pair is left to the collinear pattern that explains it.
pub fn detect_patterns(axes: &[JointAxis], tol: f64) -> Vec<SingularityPattern> {
    let revolute: Vec<usize> = (0..axes.len()).filter(|&i| axes[i].kind == JointKind::Revolute).collect();
    let mut found: BTreeSet<SingularityPattern> = BTreeSet::new();
    let add = |found: &mut BTreeSet<SingularityPattern>, kind, mut joints: Vec<usize>| {
        joints.sort_unstable();
        found.insert(SingularityPattern { kind, joints });
    };

    // Collinear axes: each maximal set once (a pair already inside a set found adds nothing).
    let mut collinear_sets: Vec<Vec<usize>> = Vec::new();
    for (ai, &i) in revolute.iter().enumerate() {
        for &j in &revolute[ai + 1..] {
            if collinear_sets.iter().any(|set| set.contains(&i) && set.contains(&j)) {
                continue;
            }
            if collinear(&axes[i], &axes[j], tol) {
                let set: Vec<usize> =
                    revolute.iter().copied().filter(|&k| collinear(&axes[i], &axes[k], tol)).collect();
                collinear_sets.push(set.clone());
                add(&mut found, PatternKind::CollinearRevolute, set);
            }
        }
    }

    // Parallel classes.
    let mut classes: Vec<Vec<usize>> = Vec::new();
    for &i in &revolute {
        match classes.iter_mut().find(|c| parallel(&axes[c[0]], &axes[i], tol)) {
            Some(class) => class.push(i),
            None => classes.push(vec![i]),
        }
    }
    for class in &classes {
        if class.len() >= 4 {
            add(&mut found, PatternKind::FourParallel, class.clone());
        }
        let d = axes[class[0]].direction;
        // Points projected onto the plane normal to the common direction: coplanar parallel
        // lines project onto one straight line. Each pair of distinct projections spans one
        // such line; a pair inside a set already found spans that set's line again and is
        // skipped (a class of 200 coplanar axes is one set, found once, not 200⁴ tests).
        let flat = |k: usize| {
            let p = axes[k].point;
            p - d * d.dot(&p)
        };
        let mut coplanar_sets: Vec<Vec<bool>> = Vec::new();
        for (x, &a) in class.iter().enumerate() {
            for (y, &b) in class.iter().enumerate().skip(x + 1) {
                let e = flat(b) - flat(a);
                if within(&e, tol) || coplanar_sets.iter().any(|set| set[x] && set[y]) {
                    continue; // a collinear pair, or a line already found
                }
                let e = e.normalize();
                let in_plane: Vec<bool> = class.iter().map(|&k| within(&(flat(k) - flat(a)).cross(&e), tol)).collect();
                // A third axis in that plane, apart from both (a collinear pair is not three).
                let third = class.iter().zip(&in_plane).any(|(&c, &inside)| {
                    inside && !within(&(flat(c) - flat(a)), tol) && !within(&(flat(c) - flat(b)), tol)
                });
                if third {
                    let set = class.iter().zip(&in_plane).filter(|(_, inside)| **inside).map(|(&k, _)| k).collect();
                    add(&mut found, PatternKind::ParallelCoplanar, set);
                    coplanar_sets.push(in_plane);
                }
            }
        }
    }

    // Four axes through one point. Identical lines (collinear axes) are taken once, with their
    // count; every point where two distinct lines cross is a candidate, and its set is all the
    // axes through it (the point refined to their least-squares common point); a pair inside a
    // set found already crosses at that set's point and is skipped. A line held by four or
    // more axes is a set by itself. Quadratic in the distinct lines, where trying every
    // quadruple was quartic in the axes (a 200-joint chain: seconds).
    let n = revolute.len();
    let line = |k: usize| &axes[revolute[k]];
    let mut same_as: Vec<usize> = (0..n).collect();
    for k in 0..n {
        if let Some(r) = (0..k).find(|&r| same_as[r] == r && collinear(line(r), line(k), tol)) {
            same_as[k] = r;
        }
    }
    let distinct: Vec<usize> = (0..n).filter(|&k| same_as[k] == k).collect();
    let mut sets: Vec<Vec<bool>> = Vec::new();
    // The sets of more than two lines already refined: the refinement depends on the set alone,
    // so a set met again (three axes through a shoulder: one for each of their three pairs)
    // would give the same point and the same result.
    let mut refined: Vec<Vec<bool>> = Vec::new();
    let mut through_point = |x: Vector3<f64>, sets: &mut Vec<Vec<bool>>, found: &mut BTreeSet<SingularityPattern>| {
        let near = |x: &Vector3<f64>| -> Vec<bool> { (0..n).map(|k| near_line(x, line(k), tol)).collect() };
        let mut through = near(&x);
        // Two lines only: their common point is `x` itself (the same computation), no refinement.
        if through.iter().filter(|t| **t).count() > 2 {
            if refined.contains(&through) {
                return;
            }
            refined.push(through.clone());
            let members: Vec<&JointAxis> = (0..n).filter(|&k| through[k]).map(line).collect();
            if let Some(refined) = common_point(&members, tol) {
                through = near(&refined);
            }
        }
        if through.iter().filter(|t| **t).count() >= 4 {
            add(found, PatternKind::FourIntersecting, (0..n).filter(|&k| through[k]).map(|k| revolute[k]).collect());
            sets.push(through);
        }
    };
    for &r in &distinct {
        if (0..n).filter(|&k| same_as[k] == r).count() < 4 {
            continue;
        }
        let copies: Vec<&JointAxis> = (0..n).filter(|&k| same_as[k] == r).map(line).collect();
        if let Some(x) = common_point(&copies, tol) {
            through_point(x, &mut sets, &mut found);
        }
    }
    for (i, &a) in distinct.iter().enumerate() {
        for &b in &distinct[i + 1..] {
            if parallel(line(a), line(b), tol)
                || !lines_within(line(a), line(b), 2.0 * tol)
                || sets.iter().any(|set| set[a] && set[b])
            {
                continue;
            }
            if let Some(x) = common_point(&[line(a), line(b)], tol) {
                through_point(x, &mut sets, &mut found);
            }
        }
    }
    found.into_iter().collect()
}

/// Arm/wrist decoupling for a 6-joint chain whose last three revolute axes meet at a point
/// (a spherical wrist): `det J = det J₁₁ · det J₂₂`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WristDecoupling {
    /// The wrist centre `o` in base coordinates.
    pub centre: Vector3<f64>,
    /// The wrist joints (zero-based indices).
    pub joints: [usize; 3],
    /// `det J₁₁`, columns `zᵢ₋₁ × (o − oᵢ₋₁)` (revolute) or `zᵢ₋₁` (prismatic) of joints 1–3:
    /// zero at an arm singularity.
    pub det_j11: f64,
    /// `det J₂₂ = det [z₃ z₄ z₅]`: zero at a wrist singularity.
    pub det_j22: f64,
    /// `det J` of the 6 × 6 geometric Jacobian.
    pub det_j: f64,
}

/// The decoupling, if the chain has a spherical wrist at this configuration.
pub fn wrist_decoupling(
    chain: &Chain,
    axes: &[JointAxis],
    geometric: &DMatrix<f64>,
    tol: f64,
) -> Option<WristDecoupling> {
    wrist_decoupling_with(chain, axes, tol, || geometric.determinant())
}

/// [`wrist_decoupling`] with `det J` from `det_j`, called only where there is a wrist.
pub(crate) fn wrist_decoupling_with(
    chain: &Chain,
    axes: &[JointAxis],
    tol: f64,
    det_j: impl FnOnce() -> f64,
) -> Option<WristDecoupling> {
    if chain.dof_count() != 6 || axes.len() != 6 || !chain.is_one_to_one() {
        return None;
    }
    if axes[3..].iter().any(|a| a.kind != JointKind::Revolute) {
        return None;
    }
    let centre = common_point(&[&axes[3], &axes[4], &axes[5]], tol)?;
    let mut j11 = Matrix3::zeros();
    for (i, axis) in axes[..3].iter().enumerate() {
        let column = match axis.kind {
            JointKind::Revolute => axis.direction.cross(&(centre - axis.point)),
            JointKind::Prismatic => axis.direction,
        };
        j11.set_column(i, &column);
    }
    let j22 = Matrix3::from_columns(&[axes[3].direction, axes[4].direction, axes[5].direction]);
    Some(WristDecoupling {
        centre,
        joints: [3, 4, 5],
        det_j11: j11.determinant(),
        det_j22: j22.determinant(),
        det_j: det_j(),
    })
}

/// The result of [`Chain::analyze`].
#[derive(Debug, Clone, PartialEq)]
pub struct SingularityAnalysis {
    /// The rows analysed.
    pub rows: RowSet,
    /// The rank tolerance used.
    pub tolerance: f64,
    /// The geometry tolerance used for patterns and the wrist.
    pub geometry_tolerance: f64,
    /// The min(m, n) singular values, descending.
    pub singular_values: Vec<f64>,
    /// Number of singular values above the tolerance.
    pub rank: usize,
    /// Product of the min(m, n) singular values.
    pub manipulability: f64,
    /// `σ_max / σ_min`, infinite when singular.
    pub condition_number: f64,
    /// `rank < min(m, n)`.
    pub singular: bool,
    /// Unit task-space directions (over `rows`) the tool cannot move in: the left null space.
    pub lost_directions: Vec<Vec<f64>>,
    /// Unit joint-space motions that do not move the tool (over `rows`): the null space.
    pub null_space: Vec<Vec<f64>>,
    /// Geometric patterns found among the joint axes.
    pub patterns: Vec<SingularityPattern>,
    /// Arm/wrist decoupling, for 6-joint chains with a spherical wrist.
    pub wrist: Option<WristDecoupling>,
    /// Velocity and force ellipsoids at the tool (from all six rows).
    pub ellipsoids: Ellipsoids,
}

/// SVD read-outs of any m × n matrix at `tolerance`, as in [`SingularityAnalysis`].
#[derive(Debug, Clone, PartialEq)]
pub struct RankReport {
    /// Singular values, descending.
    pub singular_values: Vec<f64>,
    /// `#{σ > tolerance}`.
    pub rank: usize,
    /// Product of the singular values.
    pub manipulability: f64,
    /// `σ_max / σ_min`, infinite when rank-deficient.
    pub condition_number: f64,
    /// Left null space (columns of `U` with `σ ≤ tolerance`, and those beyond n).
    pub lost_directions: Vec<Vec<f64>>,
    /// Null space (columns of `V` with `σ ≤ tolerance`, and those beyond m).
    pub null_space: Vec<Vec<f64>>,
}

/// Rank, manipulability, condition number and null spaces of `j` at an explicit `tolerance`.
///
/// ```
/// use jaclab::kinematics::singularity::rank_report;
/// use nalgebra::DMatrix;
/// let j = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
/// let r = rank_report(&j, 1e-9).unwrap();
/// assert_eq!(r.rank, 1);
/// assert!(r.condition_number.is_infinite());
/// assert_eq!(r.null_space.len(), 1);
/// ```
pub fn rank_report(j: &DMatrix<f64>, tolerance: f64) -> Result<RankReport, KinematicsError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(KinematicsError::BadTolerance { what: "the rank tolerance", value: tolerance });
    }
    let (m, n) = j.shape();
    let svd = full_svd(j)?;
    let rank = svd.singular_values.iter().filter(|&&s| s > tolerance).count();
    let min_mn = m.min(n);
    let manipulability = svd.singular_values.iter().product();
    let condition_number = if rank < min_mn || min_mn == 0 {
        f64::INFINITY
    } else {
        svd.singular_values[0] / svd.singular_values[min_mn - 1]
    };
    let column = |mat: &DMatrix<f64>, c: usize| canonical_sign(mat.column(c).iter().copied().collect());
    let lost_directions = (rank..m).map(|c| column(&svd.u, c)).collect();
    let null_space = (rank..n).map(|c| column(&svd.v, c)).collect();
    Ok(RankReport {
        singular_values: svd.singular_values,
        rank,
        manipulability,
        condition_number,
        lost_directions,
        null_space,
    })
}

impl SingularityAnalysis {
    /// An empty analysis (no values, no vectors), to be filled by [`Chain::analyze_into`].
    pub fn empty() -> Self {
        let nothing = Ellipsoid { centre: Vector3::zeros(), axes: Matrix3::identity(), semi_axes: Vector3::zeros() };
        Self {
            rows: RowSet::All,
            tolerance: DEFAULT_RANK_TOLERANCE,
            geometry_tolerance: DEFAULT_GEOMETRY_TOLERANCE,
            singular_values: Vec::new(),
            rank: 0,
            manipulability: 0.0,
            condition_number: f64::INFINITY,
            singular: true,
            lost_directions: Vec::new(),
            null_space: Vec::new(),
            patterns: Vec::new(),
            wrist: None,
            ellipsoids: Ellipsoids { linear_velocity: nothing, angular_velocity: nothing, force: nothing },
        }
    }
}

impl Chain {
    /// The singularity analysis the straightforward way: nalgebra's dynamic SVD (twice when the
    /// matrix is not square, for both full factors), once more per ellipsoid block, and the axes
    /// from a second pass. [`Chain::analyze`] computes the same to rounding without allocating;
    /// this is the reference the tests compare it with, and what it uses past
    /// [`super::small_svd::MAX_SMALL_COLS`] joints.
    pub fn analyze_reference(
        &self,
        q: &[f64],
        options: &AnalysisOptions,
    ) -> Result<SingularityAnalysis, KinematicsError> {
        if !(options.geometry_tolerance.is_finite() && options.geometry_tolerance > 0.0) {
            return Err(KinematicsError::BadTolerance {
                what: "the geometry tolerance",
                value: options.geometry_tolerance,
            });
        }
        let mut j = super::Jacobian::zeros(self.dof_count());
        let base_from_tool = self.geometric_jacobian_into(q, &mut j)?;
        let full = DMatrix::from_iterator(6, self.dof_count(), j.iter().copied());
        let (start, count) = options.rows.range();
        let selected = full.rows(start, count).into_owned();
        let report = rank_report(&selected, options.rank_tolerance)?;
        let axes = self.joint_axes(q)?;
        let patterns = detect_patterns(&axes, options.geometry_tolerance);
        let wrist = wrist_decoupling(self, &axes, &full, options.geometry_tolerance);
        let ellipsoids = ellipsoids(&full, &base_from_tool.translation.vector, options.rank_tolerance)?;
        Ok(SingularityAnalysis {
            rows: options.rows,
            tolerance: options.rank_tolerance,
            geometry_tolerance: options.geometry_tolerance,
            singular: report.rank < count.min(self.dof_count()),
            singular_values: report.singular_values,
            rank: report.rank,
            manipulability: report.manipulability,
            condition_number: report.condition_number,
            lost_directions: report.lost_directions,
            null_space: report.null_space,
            patterns,
            wrist,
            ellipsoids,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_eigen3_diagonalises() {
        for m in [
            Matrix3::new(2.0, 0.3, -0.1, 0.3, 1.0, 0.4, -0.1, 0.4, 0.5),
            Matrix3::new(1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0), // eigenvalues 2, 0, 0
            Matrix3::identity() * 3.0,
        ] {
            let (values, vectors) = symmetric_eigen3(&m).unwrap();
            let rebuilt = vectors * Matrix3::from_diagonal(&values) * vectors.transpose();
            assert!((rebuilt - m).abs().max() < 1e-15, "{m}");
            assert!((vectors.transpose() * vectors - Matrix3::identity()).abs().max() < 1e-15);
            assert!((values.sum() - m.trace()).abs() < 1e-15);
        }
        assert!(symmetric_eigen3(&Matrix3::from_element(f64::NAN)).is_none());
    }

    /// The closed form diagonalises two lines' normal matrix, as Jacobi does, for crossing,
    /// nearly parallel, opposite and identical directions.
    #[test]
    fn pair_eigen_diagonalises_the_normal_matrix() {
        let directions = [
            (Vector3::new(1.0, 0.2, -0.3), Vector3::new(-0.4, 1.0, 0.5)),
            (Vector3::new(0.0, 0.0, 1.0), Vector3::new(1e-7, 0.0, 1.0)),
            (Vector3::new(0.3, -0.2, 0.9), Vector3::new(-0.3, 0.2, -0.9)),
            (Vector3::new(0.3, -0.2, 0.9), Vector3::new(0.3, -0.2, 0.9)),
            (Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0)),
        ];
        for (d1, d2) in directions {
            let (d1, d2) = (d1.normalize(), d2.normalize());
            let m = Matrix3::identity() * 2.0 - d1 * d1.transpose() - d2 * d2.transpose();
            let (values, vectors) = pair_eigen(&d1, &d2).unwrap();
            let rebuilt = vectors * Matrix3::from_diagonal(&values) * vectors.transpose();
            assert!((rebuilt - m).abs().max() < 1e-15, "{d1} {d2}: {rebuilt} vs {m}");
            assert!((vectors.transpose() * vectors - Matrix3::identity()).abs().max() < 1e-15);
            let (jacobi, _) = symmetric_eigen3(&m).unwrap();
            let (mut a, mut b) = (values.as_slice().to_vec(), jacobi.as_slice().to_vec());
            a.sort_by(f64::total_cmp);
            b.sort_by(f64::total_cmp);
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() < 1e-15, "{a:?} vs {b:?}");
            }
        }
        assert!(pair_eigen(&Vector3::new(f64::NAN, 0.0, 1.0), &Vector3::z()).is_none());
    }

    #[test]
    fn common_point_of_lines_through_a_point_and_of_parallel_lines() {
        let centre = Vector3::new(0.3, -0.2, 0.7);
        let axis = |d: Vector3<f64>, offset: f64| JointAxis {
            kind: JointKind::Revolute,
            direction: d.normalize(),
            point: centre + d.normalize() * offset,
        };
        let lines =
            [axis(Vector3::x(), 1.0), axis(Vector3::new(0.0, 1.0, 1.0), -0.4), axis(Vector3::new(1.0, 2.0, -1.0), 2.0)];
        let x = common_point(&[&lines[0], &lines[1], &lines[2]], 1e-9).unwrap();
        assert!((x - centre).norm() < 1e-14, "{x}");
        // Two parallel lines 0.1 apart share no point; the same line twice shares all of it
        // (the minimum-norm point: the one nearest the origin).
        let apart = JointAxis { point: lines[0].point + Vector3::y() * 0.1, ..lines[0] };
        assert!(common_point(&[&lines[0], &apart], 1e-9).is_none());
        let x = common_point(&[&lines[0], &lines[0]], 1e-9).unwrap();
        assert!(x.x.abs() < 1e-15 && (x - Vector3::new(0.0, centre.y, centre.z)).norm() < 1e-15, "{x}");
    }
}
