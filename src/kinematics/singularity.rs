//! Singularity analysis of the geometric Jacobian: SVD, rank at an explicit tolerance,
//! manipulability, condition number, lost end-effector directions, null-space joint motions,
//! the seed note's geometric singularity patterns and spherical-wrist decoupling.
//!
//! Tolerances are always arguments ([`AnalysisOptions`]): `rank_tolerance` is an absolute bound
//! on singular values; `geometry_tolerance` bounds `|a × b|` for unit axis directions and
//! distances between axes in metres.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::chain::{Chain, JointKind};
use super::ellipsoid::{Ellipsoid, Ellipsoids, ellipsoids};
use super::forward::JointAxis;
use super::jacobian::TWIST_ROWS;
use super::lines::common_point;
pub use super::pattern_masks::detect_patterns;
pub use super::patterns::{PatternKind, SingularityPattern, detect_patterns_reference};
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
    /// from a second pass. [`Chain::analyze`] computes the same to rounding with its matrices on the stack;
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
        let patterns = detect_patterns_reference(&axes, options.geometry_tolerance);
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
