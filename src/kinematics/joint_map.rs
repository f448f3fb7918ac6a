//! Joint-space manipulability maps: a measure of the task Jacobian over a 2-D slice of joint
//! space (two joints vary, the others stay at `Q`), with the curves where the arm is singular.
//!
//! Values come from [`TaskEvaluator`] (frames reused along the inner loop, one LU or QR per cell,
//! no full analysis). The singular curves are the zero set of `det J`, found by marching squares
//! on its sign and refined on each grid edge to the determinant's accuracy (see
//! [`super::contour`]). `det(J Jᵀ) = (det J)²` for a square task Jacobian, so this is the zero set
//! of `det(J Jᵀ)`; where the task Jacobian is not square the singular set has codimension
//! `|n − m| + 1 ≥ 2` in joint space and meets a generic 2-D slice in isolated points at most, so
//! no curves are drawn ([`CurveSource::NotSquare`]).

use super::KinematicsError;
use super::chain::{Chain, Dof, JointKind};
use super::contour::{Crossings, EdgeRoot, Grid, crossings};
use super::dexterity::{Measure, TaskEvaluator};
use super::singularity::RowSet;

/// The largest map side.
pub const MAX_MAP_SIZE: usize = 2048;

/// The range of a joint when none is given: its limits, else `[−π, π]` (revolute) or
/// `[−1, 1]` m (prismatic).
pub fn default_range(dof: &Dof) -> (f64, f64) {
    match (dof.limits, dof.kind) {
        (Some(l), _) => (l.lower, l.upper),
        (None, JointKind::Revolute) => (-std::f64::consts::PI, std::f64::consts::PI),
        (None, JointKind::Prismatic) => (-1.0, 1.0),
    }
}

/// What to map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// The joint along x (index into `q`).
    pub x: usize,
    /// The joint along y.
    pub y: usize,
    /// The x range (default: [`default_range`]).
    pub x_range: Option<(f64, f64)>,
    /// The y range.
    pub y_range: Option<(f64, f64)>,
    /// Samples along x (at least 2, at most [`MAX_MAP_SIZE`]).
    pub width: usize,
    /// Samples along y.
    pub height: usize,
    /// The measure.
    pub measure: Measure,
    /// Rows of the geometric Jacobian.
    pub rows: RowSet,
    /// Rank tolerance: the condition number is infinite where `σ_min ≤ tolerance`, and a grid
    /// edge is a singular crossing only where one end has `|det J| > tolerance`.
    pub tolerance: f64,
}

impl MapSpec {
    /// A `size × size` map of `measure` over joints `x`, `y` at their default ranges.
    pub fn new(x: usize, y: usize, size: usize, measure: Measure) -> Self {
        Self {
            x,
            y,
            x_range: None,
            y_range: None,
            width: size,
            height: size,
            measure,
            rows: RowSet::All,
            tolerance: super::DEFAULT_RANK_TOLERANCE,
        }
    }
}

/// Why a map cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapError {
    /// A joint index beyond the chain.
    #[error("joint {index} does not exist: the chain has joints 1 to {count}")]
    NoSuchJoint {
        /// 1-based, as the user wrote it.
        index: usize,
        /// The number of joints.
        count: usize,
    },
    /// Both axes are the same joint.
    #[error("the map needs two different joints, got {name} twice")]
    SameJoint {
        /// The joint.
        name: String,
    },
    /// A range with `lo ≥ hi` or non-finite ends.
    #[error("the range of {joint} is empty: {lower} to {upper} (it needs lo < hi, both finite)")]
    EmptyRange {
        /// The joint.
        joint: String,
        /// Lower end.
        lower: f64,
        /// Upper end.
        upper: f64,
    },
    /// Size out of `2..=2048`.
    #[error("the map size must be 2 to 2048 samples per side, got {width}x{height}")]
    Size {
        /// Width.
        width: usize,
        /// Height.
        height: usize,
    },
    /// The kinematics refused the pose or tolerance.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// Where the singular curves come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveSource {
    /// The sign changes of `det J` (square task Jacobian).
    Determinant,
    /// None: the task Jacobian is `rows × dofs`, not square.
    NotSquare {
        /// m.
        rows: usize,
        /// n.
        dofs: usize,
    },
}

impl CurveSource {
    /// One sentence for captions and JSON.
    pub fn describe(self) -> String {
        match self {
            CurveSource::Determinant => {
                "zero set of det J (= zero set of det(J Jᵀ)), marching squares on its sign, refined on each grid edge"
                    .to_owned()
            }
            CurveSource::NotSquare { rows, dofs } => format!(
                "none: the task Jacobian is {rows}×{dofs}, its singular set has codimension {} and meets a 2-D slice in isolated points at most",
                rows.abs_diff(dofs) + 1
            ),
        }
    }
}

/// A computed map.
#[derive(Debug, Clone, PartialEq)]
pub struct JointMap {
    /// The spec with its ranges resolved.
    pub spec: MapSpec,
    /// The pose the other joints are held at.
    pub q: Vec<f64>,
    /// Joint values along x.
    pub xs: Vec<f64>,
    /// Joint values along y.
    pub ys: Vec<f64>,
    /// The measure, rows over y, columns over x: `values[iy * width + ix]`.
    pub values: Vec<f64>,
    /// `det J` at each cell (square task Jacobians), same layout.
    pub determinants: Option<Vec<f64>>,
    /// Polylines `[[x, y], …]` in joint values where the arm is singular.
    pub singular_curves: Vec<Vec<[f64; 2]>>,
    /// Where the curves come from.
    pub curves: CurveSource,
}

fn samples(range: (f64, f64), count: usize) -> Vec<f64> {
    let (lo, hi) = range;
    let mut values: Vec<f64> = (0..count).map(|i| lo + (hi - lo) * (i as f64 / (count - 1) as f64)).collect();
    values[count - 1] = hi;
    values
}

/// A map computed a few lines at a time, then its curves' points a few at a time (the app
/// computes one slice per frame so that no frame freezes). [`Chain::joint_map`] runs the same
/// job to the end at once.
#[derive(Debug, Clone)]
pub struct MapJob {
    spec: MapSpec,
    q: Vec<f64>,
    xs: Vec<f64>,
    ys: Vec<f64>,
    values: Vec<f64>,
    determinants: Vec<f64>,
    evaluator: TaskEvaluator,
    /// Whether the outer loop runs over x.
    outer_is_x: bool,
    next_line: usize,
    /// The chain's degrees of freedom (the task Jacobian's columns).
    dofs: usize,
    /// Once every cell is computed (square task Jacobians): the sign changes of `det J` on the
    /// grid's edges, and the points found so far on the first of them, in order.
    curve_points: Option<(Crossings, Vec<[f64; 2]>)>,
}

/// The share of [`MapJob::progress`] given to the cells; the curves' points take the rest.
const CELLS_SHARE: f64 = 0.9;

/// About how many evaluations of `det J` it takes to find a root on a grid edge (the Illinois
/// iterations): a slice of `lines` lines refines `lines × inner / ROOT_EVALUATIONS` roots, so a
/// slice of points costs about as much as a slice of cells.
const ROOT_EVALUATIONS: usize = 8;

impl MapJob {
    /// Checks `spec` against `chain` and `q` and prepares the job.
    pub fn new(chain: &Chain, q: &[f64], spec: &MapSpec) -> Result<Self, MapError> {
        chain.check_q(q)?;
        let count = chain.dof_count();
        for index in [spec.x, spec.y] {
            if index >= count {
                return Err(MapError::NoSuchJoint { index: index + 1, count });
            }
        }
        let dofs = chain.dofs();
        if spec.x == spec.y {
            return Err(MapError::SameJoint { name: dofs[spec.x].name.clone() });
        }
        if !(2..=MAX_MAP_SIZE).contains(&spec.width) || !(2..=MAX_MAP_SIZE).contains(&spec.height) {
            return Err(MapError::Size { width: spec.width, height: spec.height });
        }
        if !(spec.tolerance.is_finite() && spec.tolerance > 0.0) {
            return Err(KinematicsError::BadTolerance { what: "the rank tolerance", value: spec.tolerance }.into());
        }
        let x_range = spec.x_range.unwrap_or_else(|| default_range(&dofs[spec.x]));
        let y_range = spec.y_range.unwrap_or_else(|| default_range(&dofs[spec.y]));
        for (dof, (lower, upper)) in [(spec.x, x_range), (spec.y, y_range)] {
            if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                return Err(MapError::EmptyRange { joint: dofs[dof].name.clone(), lower, upper });
            }
        }
        let evaluator = TaskEvaluator::new(chain, spec.rows, q)?;
        let (outer, _) = evaluator.loop_order(spec.x, spec.y);
        let cells = spec.width * spec.height;
        let spec = MapSpec { x_range: Some(x_range), y_range: Some(y_range), ..spec.clone() };
        Ok(Self {
            xs: samples(x_range, spec.width),
            ys: samples(y_range, spec.height),
            q: q.to_vec(),
            values: vec![f64::NAN; cells],
            determinants: vec![f64::NAN; cells],
            evaluator,
            outer_is_x: outer == spec.x,
            next_line: 0,
            dofs: count,
            spec,
            curve_points: None,
        })
    }

    /// The number of outer lines.
    fn lines(&self) -> usize {
        if self.outer_is_x { self.spec.width } else { self.spec.height }
    }

    /// The cells of one outer line.
    fn inner(&self) -> usize {
        if self.outer_is_x { self.spec.height } else { self.spec.width }
    }

    /// Whether every cell is computed.
    fn cells_done(&self) -> bool {
        self.next_line >= self.lines()
    }

    /// Whether the task Jacobian is square (the map has singular curves to trace).
    fn square(&self) -> bool {
        self.spec.rows.range().1 == self.dofs
    }

    /// The fraction done, 0 to 1: the cells up to [`CELLS_SHARE`], then the curves' points.
    pub fn progress(&self) -> f64 {
        if self.is_done() {
            return 1.0;
        }
        let cells = self.next_line as f64 / self.lines() as f64;
        let points = self
            .curve_points
            .as_ref()
            .map_or(0.0, |(found, located)| located.len() as f64 / found.roots.len().max(1) as f64);
        if self.square() { CELLS_SHARE * cells + (1.0 - CELLS_SHARE) * points } else { cells }
    }

    /// True when every cell is computed and, for a square task Jacobian, every point of the
    /// singular curves found ([`MapJob::finish`] then only joins them).
    pub fn is_done(&self) -> bool {
        self.cells_done()
            && (!self.square()
                || self.curve_points.as_ref().is_some_and(|(found, located)| located.len() == found.roots.len()))
    }

    /// The spec with its ranges resolved.
    pub fn spec(&self) -> &MapSpec {
        &self.spec
    }

    /// Joint values along x and y.
    pub fn axes(&self) -> (&[f64], &[f64]) {
        (&self.xs, &self.ys)
    }

    /// The values so far (NaN where not computed yet), rows over y.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Computes up to `lines` more outer lines, or once the cells are done, about as much work
    /// of the curves' points; returns true when the map is complete ([`MapJob::is_done`]).
    pub fn advance(&mut self, lines: usize) -> Result<bool, MapError> {
        if !self.cells_done() {
            self.compute_cells(lines)?;
        } else {
            self.locate_points(lines.saturating_mul(self.inner()) / ROOT_EVALUATIONS);
        }
        Ok(self.is_done())
    }

    /// Computes up to `lines` more outer lines of cells, here.
    fn compute_cells(&mut self, lines: usize) -> Result<(), MapError> {
        let end = self.next_line.saturating_add(lines).min(self.lines());
        let results =
            compute_lines(&mut self.evaluator, &self.spec, &self.xs, &self.ys, self.outer_is_x, self.next_line..end)?;
        self.store(self.next_line, &results);
        self.next_line = end;
        Ok(())
    }

    /// Finds the next `count` points of the singular curves (at least one; the rest with
    /// `usize::MAX`), once the cells are done; the sign changes are found first.
    fn locate_points(&mut self, count: usize) {
        if !self.cells_done() || !self.square() {
            return;
        }
        let (grid, tolerance) = (Grid { xs: &self.xs, ys: &self.ys, values: &self.determinants }, self.spec.tolerance);
        let (found, located) = self.curve_points.get_or_insert_with(|| (crossings(grid, tolerance), Vec::new()));
        let end = located.len().saturating_add(count.max(1)).min(found.roots.len());
        let next = refine_roots(&self.evaluator, self.spec.x, self.spec.y, &found.roots[located.len()..end]);
        located.extend(next);
    }

    fn store(&mut self, first_line: usize, results: &[(f64, f64)]) {
        let inner = if self.outer_is_x { self.spec.height } else { self.spec.width };
        for (k, (value, det)) in results.iter().enumerate() {
            let (line, i) = (first_line + k / inner, k % inner);
            let index = if self.outer_is_x { i * self.spec.width + line } else { line * self.spec.width + i };
            self.values[index] = *value;
            self.determinants[index] = *det;
        }
    }

    /// Runs the rest (on every core natively) and traces the singular curves.
    pub fn finish(mut self) -> Result<JointMap, MapError> {
        self.run_parallel()?;
        self.locate_points(usize::MAX);
        let square = self.square();
        let (curves, singular_curves) = match &self.curve_points {
            Some((found, located)) => {
                let grid = Grid { xs: &self.xs, ys: &self.ys, values: &self.determinants };
                (CurveSource::Determinant, found.contours(grid, located))
            }
            None => (CurveSource::NotSquare { rows: self.spec.rows.range().1, dofs: self.dofs }, Vec::new()),
        };
        Ok(JointMap {
            determinants: square.then_some(self.determinants),
            spec: self.spec,
            q: self.q,
            xs: self.xs,
            ys: self.ys,
            values: self.values,
            singular_curves,
            curves,
        })
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn run_parallel(&mut self) -> Result<(), MapError> {
        let (start, lines) = (self.next_line, self.lines());
        let threads = worker_threads().min(lines - start);
        if threads <= 1 {
            return self.compute_cells(lines);
        }
        let chunk = (lines - start).div_ceil(threads);
        let (spec, xs, ys, outer_is_x) = (&self.spec, &self.xs, &self.ys, self.outer_is_x);
        let results: Vec<Result<Vec<(f64, f64)>, MapError>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..threads)
                .map(|t| {
                    let mut evaluator = self.evaluator.clone();
                    let range = (start + t * chunk).min(lines)..(start + (t + 1) * chunk).min(lines);
                    scope.spawn(move || compute_lines(&mut evaluator, spec, xs, ys, outer_is_x, range))
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err(KinematicsError::SvdFailed.into()))).collect()
        });
        for (t, result) in results.into_iter().enumerate() {
            self.store(start + t * chunk, &result?);
        }
        self.next_line = lines;
        Ok(())
    }

    #[cfg(target_arch = "wasm32")]
    fn run_parallel(&mut self) -> Result<(), MapError> {
        self.compute_cells(self.lines())
    }
}

/// The threads the map shares its work out to natively: one per core, at most 16.
#[cfg(not(target_arch = "wasm32"))]
fn worker_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 16)
}

/// The roots of `det J` on the crossed grid edges (on every core natively).
fn refine_roots(evaluator: &TaskEvaluator, x: usize, y: usize, roots: &[EdgeRoot]) -> Vec<[f64; 2]> {
    let refine = |evaluator: &mut TaskEvaluator, roots: &[EdgeRoot]| -> Vec<[f64; 2]> {
        roots
            .iter()
            .map(|root| {
                root.refined(|xv, yv| {
                    evaluator.set(x, xv);
                    evaluator.set(y, yv);
                    evaluator.dexterity().determinant.unwrap_or(f64::NAN)
                })
            })
            .collect()
    };
    #[cfg(not(target_arch = "wasm32"))]
    {
        let threads = worker_threads();
        if threads > 1 && roots.len() >= 64 {
            let chunk = roots.len().div_ceil(threads);
            let parts: Vec<Vec<[f64; 2]>> = std::thread::scope(|scope| {
                let handles: Vec<_> = roots
                    .chunks(chunk)
                    .map(|part| {
                        let mut own = evaluator.clone();
                        scope.spawn(move || refine(&mut own, part))
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().unwrap_or_default()).collect()
            });
            if parts.iter().map(Vec::len).sum::<usize>() == roots.len() {
                return parts.concat();
            }
        }
    }
    refine(&mut evaluator.clone(), roots)
}

/// The `(value, det J)` of every cell of the outer `lines`, line by line.
fn compute_lines(
    evaluator: &mut TaskEvaluator,
    spec: &MapSpec,
    xs: &[f64],
    ys: &[f64],
    outer_is_x: bool,
    lines: std::ops::Range<usize>,
) -> Result<Vec<(f64, f64)>, MapError> {
    let (outer_dof, inner_dof, outer_values, inner_values) =
        if outer_is_x { (spec.x, spec.y, xs, ys) } else { (spec.y, spec.x, ys, xs) };
    let mut out = Vec::with_capacity(lines.len() * inner_values.len());
    for line in lines {
        evaluator.set(outer_dof, outer_values[line]);
        for &value in inner_values {
            evaluator.set(inner_dof, value);
            let (measure, det) = evaluator.measure(spec.measure, spec.tolerance)?;
            out.push((measure, det.unwrap_or(f64::NAN)));
        }
    }
    Ok(out)
}

impl Chain {
    /// The manipulability map of `spec` with the joints other than `spec.x`, `spec.y` at `q`.
    ///
    /// ```
    /// use jaclab::kinematics::dexterity::Measure;
    /// use jaclab::kinematics::joint_map::MapSpec;
    /// use jaclab::robots::builtin;
    /// // The two-link arm's linear rows: w = l1 l2 |sin q2|, singular along q2 = 0.
    /// let arm = builtin::planar2r(1.0, 1.0).unwrap();
    /// let mut spec = MapSpec::new(0, 1, 9, Measure::Manipulability);
    /// spec.rows = jaclab::kinematics::RowSet::Linear;
    /// let map = arm.joint_map(&[0.0, 0.0], &spec).unwrap();
    /// assert!((map.values[2 * 9 + 4] - map.ys[2].sin().abs()).abs() < 1e-15);
    /// ```
    pub fn joint_map(&self, q: &[f64], spec: &MapSpec) -> Result<JointMap, MapError> {
        MapJob::new(self, q, spec)?.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::AnalysisOptions;
    use crate::robots::builtin;

    fn ur5() -> Chain {
        match builtin::find("ur5").map(|r| r.chain(&[])) {
            Some(Ok(c)) => c,
            _ => panic!("ur5"),
        }
    }

    #[test]
    fn cells_equal_the_analysis_at_the_same_pose() {
        let chain = ur5();
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        for measure in Measure::ALL {
            let mut spec = MapSpec::new(1, 2, 7, measure);
            spec.x_range = Some((-3.0, 3.0));
            spec.y_range = Some((-2.5, 2.9));
            let Ok(map) = chain.joint_map(&q, &spec) else { panic!() };
            for iy in 0..7 {
                for ix in 0..7 {
                    let mut pose = q.to_vec();
                    pose[1] = map.xs[ix];
                    pose[2] = map.ys[iy];
                    let Ok(a) = chain.analyze(&pose, &AnalysisOptions::default()) else { panic!() };
                    let expected = match measure {
                        Measure::Manipulability => a.manipulability,
                        Measure::LogManipulability => a.manipulability.log10(),
                        Measure::SigmaMin => a.singular_values[5],
                        Measure::Condition => a.condition_number,
                    };
                    let got = map.values[iy * 7 + ix];
                    let scale = if measure == Measure::Condition { expected.abs() } else { 1.0 };
                    assert!((got - expected).abs() <= 1e-12 * scale, "{measure:?} {ix},{iy}: {got} vs {expected}");
                }
            }
        }
    }

    #[test]
    fn the_ur5_elbow_curve_runs_along_q3_zero() {
        let chain = ur5();
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let mut spec = MapSpec::new(1, 2, 64, Measure::Manipulability);
        spec.x_range = Some((-std::f64::consts::PI, std::f64::consts::PI));
        spec.y_range = Some((-std::f64::consts::PI, std::f64::consts::PI));
        let Ok(map) = chain.joint_map(&q, &spec) else { panic!() };
        assert_eq!(map.curves, CurveSource::Determinant);
        let on_elbow: Vec<&[f64; 2]> = map.singular_curves.iter().flatten().filter(|p| p[1].abs() < 1e-12).collect();
        // The curve q3 = 0 crosses every column of the map.
        assert!(on_elbow.len() >= 63, "{}", on_elbow.len());
        // Every curve point is singular per an independent SVD.
        for p in map.singular_curves.iter().flatten() {
            let mut pose = q.to_vec();
            pose[1] = p[0];
            pose[2] = p[1];
            let Ok(a) = chain.analyze(&pose, &AnalysisOptions::default()) else { panic!() };
            assert!(a.singular_values[5] < 1e-9, "{p:?}: σ_min {}", a.singular_values[5]);
        }
        // Both orders of the axes give the same map, transposed.
        let swapped = MapSpec { x: 2, y: 1, x_range: spec.y_range, y_range: spec.x_range, ..spec.clone() };
        let Ok(t) = chain.joint_map(&q, &swapped) else { panic!() };
        for iy in 0..64 {
            for ix in 0..64 {
                assert!((t.values[ix * 64 + iy] - map.values[iy * 64 + ix]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn progressive_and_parallel_give_the_same_map() {
        let chain = ur5();
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let spec = MapSpec { width: 33, height: 17, ..MapSpec::new(4, 0, 2, Measure::SigmaMin) };
        let Ok(whole) = chain.joint_map(&q, &spec) else { panic!() };
        let Ok(mut job) = MapJob::new(&chain, &q, &spec) else { panic!() };
        let (mut cell_slices, mut point_slices, mut before) = (0, 0, 0.0);
        loop {
            // (Once every cell is computed, the curves' points are found a slice at a time.)
            let cells_done = job.values().iter().all(|v| v.is_finite());
            let Ok(done) = job.advance(3) else { panic!() };
            if cells_done {
                point_slices += 1
            } else {
                cell_slices += 1
            }
            let progress = job.progress();
            assert!(progress > before && cell_slices + point_slices < 100, "{before} → {progress}");
            assert_eq!(progress == 1.0, done);
            assert!(progress >= CELLS_SHARE || !cells_done);
            if done {
                break;
            }
            before = progress;
        }
        // The outer loop runs over the 17 values of q1: 6 slices of 3 lines of 33 cells, then
        // the points, 3 · 33 / 8 = 12 a slice.
        assert_eq!(cell_slices, 6);
        assert!(point_slices >= 3, "{point_slices} slices of points");
        assert!(job.values().iter().all(|v| v.is_finite()));
        let Ok(done) = job.finish() else { panic!() };
        assert_eq!(done.values, whole.values);
        assert_eq!(done.singular_curves, whole.singular_curves);
        // q5 = 0 is a wrist singularity: a straight curve at x = 0.
        assert!(whole.singular_curves.iter().flatten().any(|p| p[0].abs() < 1e-12));
    }

    #[test]
    fn bad_specs_are_refused() {
        let chain = ur5();
        let q = [0.0; 6];
        let spec = MapSpec::new(0, 1, 8, Measure::Manipulability);
        let err = |s: MapSpec| chain.joint_map(&q, &s).err();
        assert_eq!(err(MapSpec { x: 6, ..spec.clone() }), Some(MapError::NoSuchJoint { index: 7, count: 6 }));
        assert!(matches!(err(MapSpec { y: 0, ..spec.clone() }), Some(MapError::SameJoint { .. })));
        assert!(matches!(
            err(MapSpec { x_range: Some((1.0, 1.0)), ..spec.clone() }),
            Some(MapError::EmptyRange { .. })
        ));
        assert!(matches!(
            err(MapSpec { y_range: Some((0.0, f64::NAN)), ..spec.clone() }),
            Some(MapError::EmptyRange { .. })
        ));
        assert!(matches!(err(MapSpec { width: 0, ..spec.clone() }), Some(MapError::Size { .. })));
        assert!(matches!(err(MapSpec { height: 2049, ..spec.clone() }), Some(MapError::Size { .. })));
        assert!(matches!(err(MapSpec { tolerance: 0.0, ..spec.clone() }), Some(MapError::Kinematics(_))));
        assert!(matches!(chain.joint_map(&[0.0; 5], &spec), Err(MapError::Kinematics(_))));
    }

    #[test]
    fn a_redundant_arm_has_no_curves_and_says_why() {
        let Some(Ok(panda)) = builtin::find("panda").map(|r| r.chain(&[])) else { panic!() };
        let q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
        let Ok(map) = panda.joint_map(&q, &MapSpec::new(1, 3, 8, Measure::Manipulability)) else { panic!() };
        assert_eq!(map.curves, CurveSource::NotSquare { rows: 6, dofs: 7 });
        assert!(map.singular_curves.is_empty() && map.determinants.is_none());
        assert!(map.curves.describe().contains("codimension 2"));
    }
}
