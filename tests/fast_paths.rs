//! The fast paths equal the reference ones: `Chain::analyze` (stack SVD, one pass, no
//! allocation) against `Chain::analyze_reference` (nalgebra's dynamic SVD, as before), to
//! 1e-12, across random poses of every built-in robot, the test URDFs and the real robot
//! descriptions, at their preset (singular) poses too, for all three row sets.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use std::path::Path;

use jaclab::kinematics::{AnalysisOptions, Chain, RowSet, SingularityAnalysis};
use jaclab::robots::builtin::BUILTINS;
use jaclab::robots::urdf::{TipPolicy, UrdfDocument};
use nalgebra::{DMatrix, Matrix3};

mod common;

const TOLERANCE: f64 = 1e-12;

/// A small linear congruential generator: the same poses on every run.
struct Poses(u64);

impl Poses {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn pose(&mut self, chain: &Chain) -> Vec<f64> {
        chain
            .dofs()
            .iter()
            .map(|d| {
                let (lo, hi) = d.limits.map_or((-3.2, 3.2), |l| (l.lower.max(-10.0), l.upper.min(10.0)));
                lo + (hi - lo) * self.unit()
            })
            .collect()
    }
}

fn projector(vectors: &[Vec<f64>], dim: usize) -> DMatrix<f64> {
    let mut p = DMatrix::zeros(dim, dim);
    for v in vectors {
        assert_eq!(v.len(), dim);
        let v = DMatrix::from_column_slice(dim, 1, v);
        p += &v * v.transpose();
    }
    p
}

fn close(a: f64, b: f64, what: &str, context: &str) {
    assert!((a - b).abs() <= TOLERANCE || a == b, "{context}: {what} {a} vs {b}");
}

/// How far an ellipsoid's `A diag(s²) Aᵀ` is from `B Bᵀ`, the identity its axes and lengths
/// must satisfy (lengths `s` on the velocity side: the force ellipsoid's are `1 / max(σ, tol)`).
fn ellipsoid_residual(e: &jaclab::kinematics::ellipsoid::Ellipsoid, block: &DMatrix<f64>, force: bool) -> f64 {
    let s = if force { e.semi_axes.map(|x| 1.0 / x) } else { e.semi_axes };
    let shape =
        e.axes * Matrix3::from_diagonal(&s.map(|x| if force && x <= 1e-9 { 0.0 } else { x * x })) * e.axes.transpose();
    let bbt = block * block.transpose();
    (DMatrix::from_iterator(3, 3, shape.iter().copied()) - bbt).abs().max()
}

/// The singular values' identity `Σ σᵢ² = ‖A‖²_F`: off where a decomposition is wrong.
fn values_residual(values: &[f64], a: &DMatrix<f64>) -> f64 {
    (values.iter().map(|s| s * s).sum::<f64>() - a.norm_squared()).abs()
}

/// Where the reference's own identities fail: nalgebra 0.35's SVD with vectors returns wrong
/// values for some (mostly rank-deficient) matrices, dimforge/nalgebra#1172.
/// A reference decomposition counts as right where its identities hold to [`TOLERANCE`].
const REFERENCE_SLACK: f64 = TOLERANCE;

/// Reference singular values off by more than 1e-9 in `Σσ²` (printed with `--nocapture`).
static GROSS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

fn same_ellipsoid(
    fast: &jaclab::kinematics::ellipsoid::Ellipsoid,
    reference: &jaclab::kinematics::ellipsoid::Ellipsoid,
    block: &DMatrix<f64>,
    force: bool,
    context: &str,
) -> bool {
    assert_eq!(fast.centre, reference.centre, "{context}");
    let residual = ellipsoid_residual(fast, block, force);
    assert!(residual <= TOLERANCE, "{context}: the fast ellipsoid misses B Bᵀ by {residual}");
    if ellipsoid_residual(reference, block, force) > REFERENCE_SLACK {
        return false;
    }
    // Force semi-axes are 1 / max(σ, tol): compare the σ side.
    let lengths = |e: &jaclab::kinematics::ellipsoid::Ellipsoid| {
        if force { e.semi_axes.map(|s| 1.0 / s) } else { e.semi_axes }
    };
    let (sf, sr) = (lengths(fast), lengths(reference));
    for i in 0..3 {
        close(sf[i], sr[i], "semi-axis", context);
    }
    assert!((fast.axes.determinant() - 1.0).abs() < 1e-12, "{context}: axes not a rotation");
    // The ellipsoid itself, A diag(s) Aᵀ, and each axis with a distinct length, up to sign.
    let shape = |axes: &Matrix3<f64>, s: &nalgebra::Vector3<f64>| axes * Matrix3::from_diagonal(s) * axes.transpose();
    let diff = (shape(&fast.axes, &sf) - shape(&reference.axes, &sr)).abs().max();
    assert!(diff <= TOLERANCE, "{context}: ellipsoid shapes differ by {diff}");
    for i in 0..3 {
        if (0..3).all(|j| j == i || (sr[i] - sr[j]).abs() > 1e-6) {
            let dot = fast.axes.column(i).dot(&reference.axes.column(i)).abs();
            assert!(dot >= 1.0 - TOLERANCE, "{context}: axis {i} differs ({dot})");
        }
    }
    true
}

/// Compares a fast analysis with the reference; returns the number of the reference's
/// decompositions (main, two blocks) found wrong by their identities, where the fast one's
/// identities are checked instead.
fn same_analysis(
    fast: &SingularityAnalysis,
    reference: &SingularityAnalysis,
    jacobian: &DMatrix<f64>,
    context: &str,
) -> usize {
    let dofs = jacobian.ncols();
    assert_eq!(
        (fast.rows, fast.tolerance, fast.geometry_tolerance),
        (reference.rows, reference.tolerance, reference.geometry_tolerance)
    );
    let (start, count) = fast.rows.range();
    let analysed = jacobian.rows(start, count).into_owned();
    // The fast decomposition's own identities: Σσ² = ‖A‖², A v = 0 on the null space, uᵀ A = 0
    // on the lost directions.
    // Past the fast path's size, `analyze` is the reference: nothing independent to check.
    let fast_path = dofs <= jaclab::kinematics::small_svd::MAX_SMALL_COLS;
    let residual = values_residual(&fast.singular_values, &analysed);
    assert!(!fast_path || residual <= TOLERANCE, "{context}: fast Σσ² misses ‖A‖² by {residual}");
    for v in &fast.null_space {
        let moved = (&analysed * DMatrix::from_column_slice(dofs, 1, v)).abs().max();
        assert!(moved <= 1e-9 + TOLERANCE, "{context}: a null-space motion moves the tool by {moved}");
    }
    let mut wrong = 0;
    let (linear, angular) = (jacobian.rows(0, 3).into_owned(), jacobian.rows(3, 3).into_owned());
    let (e, r) = (&fast.ellipsoids, &reference.ellipsoids);
    for (fast_e, reference_e, block, force) in [
        (&e.linear_velocity, &r.linear_velocity, &linear, false),
        (&e.angular_velocity, &r.angular_velocity, &angular, false),
        (&e.force, &r.force, &linear, true),
    ] {
        if fast_path {
            wrong += usize::from(!same_ellipsoid(fast_e, reference_e, block, force, context));
        } else {
            assert_eq!(fast_e, reference_e, "{context}");
        }
    }
    assert_eq!(fast.patterns, reference.patterns, "{context}");
    let reference_residual = values_residual(&reference.singular_values, &analysed);
    if reference_residual > 1e-9 {
        GROSS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
    if reference_residual > REFERENCE_SLACK {
        return wrong + 1;
    }
    assert_eq!((fast.rank, fast.singular), (reference.rank, reference.singular), "{context}");
    assert_eq!(fast.singular_values.len(), reference.singular_values.len(), "{context}");
    for (a, b) in fast.singular_values.iter().zip(&reference.singular_values) {
        close(*a, *b, "singular value", context);
    }
    let relative = (fast.manipulability - reference.manipulability).abs() / reference.manipulability.abs().max(1.0);
    assert!(relative <= TOLERANCE, "{context}: manipulability {} vs {}", fast.manipulability, reference.manipulability);
    close(1.0 / fast.condition_number, 1.0 / reference.condition_number, "1 / condition number", context);
    let rows = reference.rows.range().1;
    assert_eq!(fast.lost_directions.len(), reference.lost_directions.len(), "{context}");
    assert_eq!(fast.null_space.len(), reference.null_space.len(), "{context}");
    for (fast_vectors, reference_vectors, dim, what) in [
        (&fast.lost_directions, &reference.lost_directions, rows, "lost directions"),
        (&fast.null_space, &reference.null_space, dofs, "null space"),
    ] {
        // One rounding of A (ε σ_max) moves these subspaces by up to ε σ_max / σ_r (Wedin),
        // σ_r the smallest singular value kept: near the tolerance the subspace itself is that
        // uncertain, whichever algorithm computes it.
        let values = &reference.singular_values;
        let kept = values.iter().copied().filter(|s| *s > reference.tolerance).fold(f64::INFINITY, f64::min);
        let bound = (64.0 * f64::EPSILON * values.first().copied().unwrap_or(0.0) / kept).max(10.0 * TOLERANCE);
        let gram = projector(fast_vectors, dim);
        let diff = (&gram - projector(reference_vectors, dim)).abs().max();
        assert!(diff <= bound, "{context}: {what} span other subspaces ({diff}, bound {bound})");
        for (i, v) in fast_vectors.iter().enumerate() {
            for (j, w) in fast_vectors.iter().enumerate() {
                let dot: f64 = v.iter().zip(w).map(|(a, b)| a * b).sum();
                close(dot, if i == j { 1.0 } else { 0.0 }, "orthonormality", context);
            }
        }
        // A one-dimensional space is one vector, in the same canonical sign.
        if fast_vectors.len() == 1 {
            for (a, b) in fast_vectors[0].iter().zip(&reference_vectors[0]) {
                close(*a, *b, what, context);
            }
        }
    }
    match (&fast.wrist, &reference.wrist) {
        (None, None) => {}
        (Some(a), Some(b)) => {
            assert_eq!(a.joints, b.joints);
            for i in 0..3 {
                close(a.centre[i], b.centre[i], "wrist centre", context);
            }
            close(a.det_j11, b.det_j11, "det J11", context);
            close(a.det_j22, b.det_j22, "det J22", context);
            close(a.det_j, b.det_j, "det J", context);
        }
        _ => panic!("{context}: wrist {:?} vs {:?}", fast.wrist, reference.wrist),
    }
    wrong
}

/// `poses` random poses, the given ones and zero, every row set; `analyze_into` reusing one
/// result equals a fresh `analyze`, bit for bit. Returns (analyses compared, reference
/// decompositions found wrong).
fn compare(name: &str, chain: &Chain, presets: &[Vec<f64>], poses: usize) -> (usize, usize) {
    let mut random = Poses(0x5eed ^ name.len() as u64);
    let mut all: Vec<Vec<f64>> = presets.to_vec();
    all.push(vec![0.0; chain.dof_count()]);
    all.extend((0..poses).map(|_| random.pose(chain)));
    let mut reused = SingularityAnalysis::empty();
    let (mut compared, mut wrong) = (0, 0);
    for rows in [RowSet::All, RowSet::Linear, RowSet::Angular] {
        let options = AnalysisOptions { rows, ..Default::default() };
        for q in &all {
            let context = format!("{name} at {q:?}, rows {}", rows.name());
            let fast = chain.analyze(q, &options).unwrap();
            let reference = chain.analyze_reference(q, &options).unwrap();
            let jacobian = chain.geometric_jacobian(q).unwrap();
            let jacobian = DMatrix::from_iterator(6, jacobian.ncols(), jacobian.iter().copied());
            wrong += same_analysis(&fast, &reference, &jacobian, &context);
            chain.analyze_into(q, &options, &mut reused).unwrap();
            assert_eq!(reused, fast, "{context}: analyze_into reusing a result");
            compared += 1;
        }
    }
    if wrong > 0 {
        let gross = GROSS.load(std::sync::atomic::Ordering::Relaxed);
        println!(
            "{name}: {wrong} of the reference's decompositions in {compared} analyses miss their identities by > 1e-12 \
             (values off by > 1e-9 so far, all tests: {gross})"
        );
    }
    (compared, wrong)
}

#[test]
fn analyze_equals_the_reference_on_every_builtin() {
    let (mut compared, mut wrong) = (0, 0);
    for robot in BUILTINS {
        let chain = robot.chain(&[]).unwrap();
        let presets: Vec<Vec<f64>> = robot.poses.iter().map(|(_, q)| q.to_vec()).collect();
        let (c, w) = compare(robot.name, &chain, &presets, 300);
        compared += c;
        wrong += w;
    }
    assert!(compared > 3 * 300 * BUILTINS.len());
    // A few in a hundred (where some block is rank-deficient, or two values are close).
    assert!(wrong * 20 < compared, "{wrong} wrong reference decompositions in {compared}");
}

#[test]
fn analyze_equals_the_reference_on_the_test_urdfs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    for file in ["features.urdf", "ur5_dh.urdf", "tolerated.urdf"] {
        let document = UrdfDocument::read_file(&dir.join(file)).unwrap();
        let picked = document.pick(None, None, TipPolicy::Lenient).unwrap();
        compare(file, &picked.robot.chain, &[], 200);
    }
}

/// Every real description that opens (example-robot-data, fetched by `tests/fetch-descriptions.sh`):
/// the arms take the fast path, the humanoids' long chains the reference one.
#[test]
fn analyze_equals_the_reference_on_real_robots() {
    let dir = common::descriptions();
    let files = common::urdfs(&dir);
    let mut fast = 0;
    for path in &files {
        let Ok(document) = UrdfDocument::read_file(path) else { continue };
        let Ok(picked) = document.pick(None, None, TipPolicy::Lenient) else { continue };
        let chain = &picked.robot.chain;
        let name = path.strip_prefix(&dir).unwrap().to_string_lossy().into_owned();
        compare(&name, chain, &[], 20);
        fast += usize::from(chain.dof_count() <= jaclab::kinematics::small_svd::MAX_SMALL_COLS);
    }
    assert!(fast >= 30, "only {fast} descriptions took the fast path");
}

/// A redundant 8-joint arm (the fast path's largest) and a 9-joint one (the reference path),
/// with prismatic joints and a straight (singular) pose.
#[test]
fn analyze_equals_the_reference_at_the_size_limit() {
    use jaclab::robots::dh::{DhConvention, DhRow, DhTable};
    for joints in [8usize, 9] {
        let rows: Vec<DhRow> = (0..joints)
            .map(|i| match i % 3 {
                2 => DhRow::prismatic(&format!("p{i}"), 0.1, std::f64::consts::FRAC_PI_2, 0.0, Some((0.0, 0.5))),
                1 => DhRow::revolute(&format!("r{i}"), 0.3, -std::f64::consts::FRAC_PI_2, 0.05, None),
                _ => DhRow::revolute(&format!("r{i}"), 0.2, 0.0, 0.0, None),
            })
            .collect();
        let chain = DhTable::new(DhConvention::Standard, rows).to_chain("long").unwrap();
        compare(&format!("{joints}-joint arm"), &chain, &[vec![0.0; joints]], 100);
    }
}

/// The spatial Jacobian read off the walk between axes equals the seed's product of
/// exponentials, and the walk's tool pose the local transforms composed as quaternions.
#[test]
fn spatial_jacobian_equals_the_product_of_exponentials() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let mut chains: Vec<Chain> = BUILTINS.iter().map(|r| r.chain(&[]).unwrap()).collect();
    for file in ["features.urdf", "ur5_dh.urdf", "tolerated.urdf"] {
        let document = UrdfDocument::read_file(&dir.join(file)).unwrap();
        chains.push(document.pick(None, None, TipPolicy::Lenient).unwrap().robot.chain);
    }
    for chain in &chains {
        let mut random = Poses(99);
        for _ in 0..200 {
            let q = random.pose(chain);
            let mut fast = jaclab::kinematics::Jacobian::zeros(chain.dof_count());
            let mut poe = fast.clone();
            let g = chain.spatial_jacobian_into(&q, &mut fast).unwrap();
            let g_poe = chain.spatial_jacobian_poe_into(&q, &mut poe).unwrap();
            let diff = (&fast - &poe).abs().max();
            assert!(diff < 1e-14, "{} at {q:?}: {diff}", chain.name());
            let frames = chain.link_frames(&q).unwrap();
            let composed = frames.last().unwrap() * chain.last_joint_from_tool();
            for pose in [g_poe, composed] {
                assert!((g.to_homogeneous() - pose.to_homogeneous()).abs().max() < 1e-14, "{}", chain.name());
            }
        }
    }
}
