//! The nearest singular pose in joint space: from `Q`, the `q` within the joint limits with
//! `σ_min(J(q)) ≤ tol` (geometric `J`, the rows asked for) that minimises `|q − Q|` (radians and
//! metres, Euclidean).
//!
//! Candidates: every single-joint move that reaches a singular pose (a scan of `σ_min` along
//! each joint, refined by golden-section search), and minimum-norm Newton projections
//! `q ← Q − ∇σ (σ + ∇σ·(Q − q)) / |∇σ|²` onto the linearised singular set, started from `Q`, from
//! each single-joint candidate, from the lowest manipulability of every pair of joints moved
//! together (on a grid; these reach the codimension-2 singular sets of wide Jacobians) and from
//! seeded perturbations of `Q`. Where the Jacobian is not
//! square the singular set has codimension `|n − m| + 1`, and every vanishing product
//! `uᵀ J v` is a constraint of the projection (see `deficiency`). A projection that converges
//! satisfies the optimality condition (`q − Q` in the span of the constraints' gradients). The
//! gradients are `u_jᵀ (∂J/∂q_k) v_j` with `∂J/∂q_k` in closed form (`∂ξ'ᵢ/∂θ_k = ad(ξ'_k) ξ'ᵢ`,
//! see [`super::jacobian_derivative`]). The nearest candidate wins, so no single-joint singular move is nearer.

use nalgebra::{DMatrix, DVector};

use super::KinematicsError;
use super::chain::Chain;
use super::singularity::RowSet;

/// Options of [`Chain::nearest_singularity`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnapOptions {
    /// Rows of the geometric Jacobian.
    pub rows: RowSet,
    /// A pose is singular where `σ_min ≤ tolerance`.
    pub tolerance: f64,
    /// Seeded random starts besides the deterministic ones.
    pub random_starts: usize,
}

impl Default for SnapOptions {
    fn default() -> Self {
        Self { rows: RowSet::All, tolerance: super::DEFAULT_RANK_TOLERANCE, random_starts: 6 }
    }
}

/// The nearest singular pose found.
#[derive(Debug, Clone, PartialEq)]
pub struct Snap {
    /// The singular pose.
    pub q: Vec<f64>,
    /// `|q − Q|`.
    pub distance: f64,
    /// Newton iterations spent on the winning candidate.
    pub iterations: usize,
    /// `σ_min` there.
    pub sigma_min: f64,
}

/// The rows of the geometric Jacobian asked for, as a dense matrix.
pub fn task_jacobian(chain: &Chain, q: &[f64], rows: RowSet) -> Result<DMatrix<f64>, KinematicsError> {
    let j = chain.geometric_jacobian(q)?;
    let (start, count) = rows.range();
    Ok(DMatrix::from_fn(count, j.ncols(), |r, c| j[(start + r, c)]))
}

/// `σ_min` of the task Jacobian (the min(m, n)-th singular value).
fn sigma_min(j: &DMatrix<f64>) -> Result<f64, KinematicsError> {
    if !j.iter().all(|x| x.is_finite()) {
        return Err(KinematicsError::NonFiniteInput { what: "the Jacobian" });
    }
    let svd = nalgebra::SVD::try_new(j.clone(), false, false, f64::EPSILON, 0).ok_or(KinematicsError::SvdFailed)?;
    Ok(svd.singular_values.iter().copied().fold(f64::INFINITY, f64::min))
}

/// What must vanish for the task Jacobian to lose rank: `σ_min = u_minᵀ J v_min`, and where
/// the matrix is not square the products `u_minᵀ J v` with the right null vectors `v` (wide)
/// or `uᵀ J v_min` with the left null vectors `u` (tall), which are zero here and must stay
/// zero: the singular set then has codimension `|n − m| + 1`. Returns `σ_min` and the pairs.
type Pairs = Vec<(DVector<f64>, DVector<f64>)>;
fn deficiency(j: &DMatrix<f64>) -> Result<(f64, Pairs), KinematicsError> {
    let (m, n) = j.shape();
    let k = m.min(n);
    let svd = super::svd::full_svd(j)?;
    let sigma = svd.singular_values[k - 1];
    let (u_min, v_min) = (svd.u.column(k - 1).into_owned(), svd.v.column(k - 1).into_owned());
    let mut pairs = vec![(u_min.clone(), v_min.clone())];
    for extra in k..n {
        pairs.push((u_min.clone(), svd.v.column(extra).into_owned()));
    }
    for extra in k..m {
        pairs.push((svd.u.column(extra).into_owned(), v_min.clone()));
    }
    Ok((sigma, pairs))
}

#[derive(Debug, Clone)]
struct Limits {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Limits {
    fn of(chain: &Chain, q0: &[f64]) -> Self {
        let (mut lower, mut upper) = (Vec::new(), Vec::new());
        for (dof, q) in chain.dofs().iter().zip(q0) {
            let (lo, hi) = match dof.limits {
                Some(l) => (l.lower, l.upper),
                None => match dof.kind {
                    super::JointKind::Revolute => (q - std::f64::consts::PI, q + std::f64::consts::PI),
                    super::JointKind::Prismatic => (q - 1.0, q + 1.0),
                },
            };
            lower.push(lo);
            upper.push(hi);
        }
        Self { lower, upper }
    }

    fn contains(&self, q: &[f64]) -> bool {
        q.iter().zip(self.lower.iter().zip(&self.upper)).all(|(x, (lo, hi))| *x >= lo - 1e-12 && *x <= hi + 1e-12)
    }

    fn clamp(&self, q: &mut [f64]) {
        for (x, (lo, hi)) in q.iter_mut().zip(self.lower.iter().zip(&self.upper)) {
            *x = x.clamp(*lo, *hi);
        }
    }
}

/// The Euclidean distance between two joint vectors (rad, m).
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// The constraint values `c` (`σ_min`, then zeros) and their gradients `G` (one row each) at
/// `q`: `G_jk = u_jᵀ (∂J/∂q_k) v_j`, with `∂J/∂q_k` in closed form
/// ([`super::jacobian_derivative`]).
fn constraints(chain: &Chain, q: &[f64], rows: RowSet) -> Result<(DVector<f64>, DMatrix<f64>), KinematicsError> {
    let j = task_jacobian(chain, q, rows)?;
    let (sigma, pairs) = deficiency(&j)?;
    let (start, count) = rows.range();
    let derivatives = super::jacobian_derivative::geometric_jacobian_derivatives(chain, q)?;
    let mut g = DMatrix::zeros(pairs.len(), q.len());
    for (k, d) in derivatives.iter().enumerate() {
        let dj = DMatrix::from_fn(count, d.ncols(), |r, c| d[(start + r, c)]);
        for (row, (u, v)) in pairs.iter().enumerate() {
            g[(row, k)] = (u.transpose() * &dj * v)[(0, 0)];
        }
    }
    let mut c = DVector::zeros(pairs.len());
    c[0] = sigma;
    Ok((c, g))
}

/// The smallest `σ_min` along joint `k` from `q0` within `[lo, hi]`: the sample minima refined
/// by golden-section search; returns the singular ones.
fn single_joint_candidates(
    chain: &Chain,
    q0: &[f64],
    k: usize,
    (lo, hi): (f64, f64),
    options: &SnapOptions,
) -> Result<Vec<Vec<f64>>, KinematicsError> {
    let sigma_at = |t: f64| -> Result<f64, KinematicsError> {
        let mut q = q0.to_vec();
        q[k] = t;
        sigma_min(&task_jacobian(chain, &q, options.rows)?)
    };
    let samples = 121;
    let ts: Vec<f64> = (0..samples).map(|i| lo + (hi - lo) * i as f64 / (samples - 1) as f64).collect();
    let values: Vec<f64> = ts.iter().map(|t| sigma_at(*t)).collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    // A joint that does not change σ_min (the tool on its axis) reaches no singularity.
    let (lowest, highest) = values.iter().fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    if highest - lowest <= options.tolerance && lowest > options.tolerance {
        return Ok(out);
    }
    for i in 0..samples {
        let left = if i == 0 { f64::INFINITY } else { values[i - 1] };
        let right = if i + 1 == samples { f64::INFINITY } else { values[i + 1] };
        if values[i] > left || values[i] > right {
            continue;
        }
        // Golden-section search on [t_{i−1}, t_{i+1}].
        let (mut a, mut b) = (ts[i.saturating_sub(1)], ts[(i + 1).min(samples - 1)]);
        let ratio = (5f64.sqrt() - 1.0) / 2.0;
        let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
        let (mut fc, mut fd) = (sigma_at(c)?, sigma_at(d)?);
        for _ in 0..90 {
            if (b - a).abs() < 1e-14 {
                break;
            }
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - ratio * (b - a);
                fc = sigma_at(c)?;
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + ratio * (b - a);
                fd = sigma_at(d)?;
            }
        }
        let t = if fc < fd { c } else { d };
        if sigma_at(t)? <= options.tolerance {
            let mut q = q0.to_vec();
            q[k] = t;
            out.push(q);
        }
    }
    Ok(out)
}

/// The most joints whose pairs [`pair_seeds`] scans (66 pairs).
const MAX_PAIR_JOINTS: usize = 12;

/// Seeds for the projections from every pair of joints moved together: on a grid over the two
/// joints' ranges (the others at `q0`), the local minima of `w = sqrt(det(J Jᵀ))`, the two lowest
/// per pair. Where the task Jacobian is wide its singular set has codimension 2 or more, and
/// single-joint moves rarely reach it; a pair of joints often does (the Panda's `q2 = q6 = 0`).
fn pair_seeds(
    chain: &Chain,
    q0: &[f64],
    limits: &Limits,
    options: &SnapOptions,
) -> Result<Vec<Vec<f64>>, KinematicsError> {
    let n = chain.dof_count();
    // The pairs grow as n²: beyond MAX_PAIR_JOINTS joints the search keeps the other seeds.
    if n > MAX_PAIR_JOINTS {
        return Ok(Vec::new());
    }
    let side = if n <= 8 { 41 } else { 21 };
    let mut evaluator = super::dexterity::TaskEvaluator::new(chain, options.rows, q0)?;
    let mut seeds = Vec::new();
    let mut grid = vec![0.0; side * side];
    for i in 0..n {
        for j in i + 1..n {
            let at = |k: usize, s: usize| {
                limits.lower[k] + (limits.upper[k] - limits.lower[k]) * s as f64 / (side - 1) as f64
            };
            evaluator.set_all(q0);
            for a in 0..side {
                evaluator.set(i, at(i, a));
                for b in 0..side {
                    evaluator.set(j, at(j, b));
                    grid[a * side + b] = evaluator.dexterity().manipulability;
                }
            }
            let mut minima: Vec<(f64, usize, usize)> = Vec::new();
            for a in 0..side {
                for b in 0..side {
                    let w = grid[a * side + b];
                    let lowest = (a.saturating_sub(1)..=(a + 1).min(side - 1))
                        .flat_map(|x| (b.saturating_sub(1)..=(b + 1).min(side - 1)).map(move |y| (x, y)))
                        .all(|(x, y)| grid[x * side + y] >= w);
                    if lowest && w.is_finite() {
                        minima.push((w, a, b));
                    }
                }
            }
            minima.sort_by(|x, y| x.0.total_cmp(&y.0));
            for &(_, a, b) in minima.iter().take(2) {
                let mut seed = q0.to_vec();
                seed[i] = at(i, a);
                seed[j] = at(j, b);
                seeds.push(seed);
            }
        }
    }
    Ok(seeds)
}

/// Minimum-norm Newton projections from `start` towards the point of the singular set nearest
/// `target`: `q ← Q − G⁺ (c + G (Q − q))`, every constraint linearised at once.
fn project(
    chain: &Chain,
    target: &[f64],
    start: &[f64],
    limits: &Limits,
    options: &SnapOptions,
) -> Result<Option<(Vec<f64>, usize, f64)>, KinematicsError> {
    let mut q = start.to_vec();
    let target_v = DVector::from_column_slice(target);
    for iteration in 1..=100 {
        let (c, g) = constraints(chain, &q, options.rows)?;
        if !g.iter().all(|x| x.is_finite()) || g.norm() <= 1e-12 {
            break;
        }
        let offset = &target_v - DVector::from_column_slice(&q);
        let Ok(g_pinv) = g.clone().pseudo_inverse(1e-12) else { break };
        let correction = g_pinv * (c + &g * offset);
        let mut next: Vec<f64> = target.iter().zip(correction.iter()).map(|(t, d)| t - d).collect();
        // At most half a radian (or half a metre) per step.
        let step = distance(&next, &q);
        if step > 0.5 {
            for (x, n) in next.iter_mut().zip(&q) {
                *x = n + (*x - n) * 0.5 / step;
            }
        }
        limits.clamp(&mut next);
        let moved = distance(&next, &q);
        q = next;
        if moved < 1e-12 {
            let sigma = sigma_min(&task_jacobian(chain, &q, options.rows)?)?;
            return Ok((sigma <= options.tolerance).then(|| (q.clone(), iteration, sigma)));
        }
    }
    let sigma = sigma_min(&task_jacobian(chain, &q, options.rows)?)?;
    Ok((sigma <= options.tolerance).then_some((q, 100, sigma)))
}

/// Where a [`SnapSearch`] is.
#[derive(Debug, Clone, PartialEq)]
enum Stage {
    /// The single-joint scan of joint `k`.
    Single(usize),
    /// The pairs' grid and the seeded perturbations.
    Seeds,
    /// The projection from start `i`.
    Project(usize),
    /// Finished.
    Done,
}

/// [`Chain::nearest_singularity`] in steps, for a caller that must not block (the app's page
/// thread computes a step at a time between frames): the same candidates in the same order, so
/// the same answer. Each [`SnapSearch::step`] is one joint's scan, the pairs' grid, or one
/// projection.
#[derive(Debug, Clone)]
pub struct SnapSearch {
    chain: Chain,
    q0: Vec<f64>,
    options: SnapOptions,
    limits: Limits,
    stage: Stage,
    starts: Vec<Vec<f64>>,
    candidates: Vec<(Vec<f64>, usize, f64)>,
    /// Set at once where `q0` itself is singular.
    found_at_start: Option<Snap>,
}

impl SnapSearch {
    /// A search from `q0` on `chain` (checked here: a wrong length or a bad tolerance is an
    /// error now, not at a step).
    pub fn new(chain: &Chain, q0: &[f64], options: &SnapOptions) -> Result<Self, KinematicsError> {
        chain.check_q(q0)?;
        if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
            return Err(KinematicsError::BadTolerance { what: "the rank tolerance", value: options.tolerance });
        }
        let limits = Limits::of(chain, q0);
        let sigma0 = sigma_min(&task_jacobian(chain, q0, options.rows)?)?;
        let found_at_start = (sigma0 <= options.tolerance && limits.contains(q0)).then(|| Snap {
            q: q0.to_vec(),
            distance: 0.0,
            iterations: 0,
            sigma_min: sigma0,
        });
        let stage = if found_at_start.is_some() {
            Stage::Done
        } else if chain.dof_count() > 0 {
            Stage::Single(0)
        } else {
            Stage::Seeds
        };
        Ok(Self {
            chain: chain.clone(),
            q0: q0.to_vec(),
            options: *options,
            limits,
            stage,
            starts: vec![q0.to_vec()],
            candidates: Vec::new(),
            found_at_start,
        })
    }

    /// Does the next part of the search; returns whether there is more to do.
    pub fn step(&mut self) -> Result<bool, KinematicsError> {
        let (chain, q0, options, limits) = (&self.chain, &self.q0, &self.options, &self.limits);
        match self.stage {
            Stage::Single(k) => {
                for q in single_joint_candidates(chain, q0, k, (limits.lower[k], limits.upper[k]), options)? {
                    let sigma = sigma_min(&task_jacobian(chain, &q, options.rows)?)?;
                    self.candidates.push((q.clone(), 0, sigma));
                    self.starts.push(q);
                }
                self.stage = if k + 1 < chain.dof_count() { Stage::Single(k + 1) } else { Stage::Seeds };
            }
            Stage::Seeds => {
                self.starts.extend(pair_seeds(chain, q0, limits, options)?);
                // Seeded perturbations, reproducible.
                let mut rng = super::sampling::Xorshift64::new(0x9E37_79B9_7F4A_7C15);
                for _ in 0..options.random_starts {
                    let start: Vec<f64> = q0.iter().map(|x| x + (rng.next_unit() - 0.5)).collect();
                    self.starts.push(start);
                }
                self.stage = Stage::Project(0);
            }
            Stage::Project(i) => {
                if let Some(found) = project(chain, q0, &self.starts[i], limits, options)? {
                    self.candidates.push(found);
                }
                self.stage = if i + 1 < self.starts.len() { Stage::Project(i + 1) } else { Stage::Done };
            }
            Stage::Done => {}
        }
        Ok(self.stage != Stage::Done)
    }

    /// The pose the search started from.
    pub fn start(&self) -> &[f64] {
        &self.q0
    }

    /// The joints of the chain searched.
    pub fn chain_dofs(&self) -> usize {
        self.chain.dof_count()
    }

    /// The task rows searched.
    pub fn rows(&self) -> RowSet {
        self.options.rows
    }

    /// How far the search is, from 0 to 1 (the projections counted once their starts are known).
    pub fn progress(&self) -> f64 {
        let n = self.chain.dof_count() as f64;
        match self.stage {
            Stage::Single(k) => 0.3 * k as f64 / n.max(1.0),
            Stage::Seeds => 0.3,
            Stage::Project(i) => 0.4 + 0.6 * i as f64 / self.starts.len().max(1) as f64,
            Stage::Done => 1.0,
        }
    }

    /// The answer once [`SnapSearch::step`] has returned `false`: the nearest singular pose, or
    /// `None` where none was found; `None` too while the search is not finished.
    pub fn result(&self) -> Option<Option<Snap>> {
        if self.stage != Stage::Done {
            return None;
        }
        if let Some(found) = &self.found_at_start {
            return Some(Some(found.clone()));
        }
        let q0 = &self.q0;
        let best = self
            .candidates
            .iter()
            .filter(|(q, _, _)| self.limits.contains(q))
            .min_by(|a, b| distance(&a.0, q0).total_cmp(&distance(&b.0, q0)));
        Some(best.map(|(q, iterations, sigma_min)| Snap {
            distance: distance(q, q0),
            q: q.clone(),
            iterations: *iterations,
            sigma_min: *sigma_min,
        }))
    }
}

impl Chain {
    /// The nearest singular pose to `q0` within the joint limits (see the module
    /// documentation), or `None` where none was found (a Cartesian robot has none). All at
    /// once; [`SnapSearch`] does the same in steps.
    pub fn nearest_singularity(&self, q0: &[f64], options: &SnapOptions) -> Result<Option<Snap>, KinematicsError> {
        let mut search = SnapSearch::new(self, q0, options)?;
        while search.step()? {}
        Ok(search.result().flatten())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots::builtin;

    #[test]
    fn the_puma_snaps_to_its_wrist_and_the_planar_arm_stretches() {
        let puma = builtin::find("puma560").unwrap().chain(&[]).unwrap();
        let q = [0.0, 0.5, -0.3, 0.2, 0.1, 0.1];
        let snap = puma.nearest_singularity(&q, &SnapOptions::default()).unwrap().unwrap();
        assert!(snap.sigma_min <= 1e-9, "{}", snap.sigma_min);
        assert!(snap.distance <= 0.1 + 1e-9, "q5 → 0 is 0.1 away; found {}", snap.distance);
        let planar = builtin::find("planar2r").unwrap().chain(&[]).unwrap();
        let options = SnapOptions { rows: RowSet::Linear, ..Default::default() };
        let snap = planar.nearest_singularity(&[0.3, 0.2], &options).unwrap().unwrap();
        assert!((snap.q[1]).abs() < 1e-9 && (snap.distance - 0.2).abs() < 1e-9, "{snap:?}");
    }

    #[test]
    fn a_search_in_steps_gives_the_same_answer_and_reports_progress() {
        let ur5 = builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let options = SnapOptions::default();
        let whole = ur5.nearest_singularity(&q, &options).unwrap().unwrap();
        let mut search = SnapSearch::new(&ur5, &q, &options).unwrap();
        let (mut steps, mut last) = (0, 0.0);
        assert!(search.result().is_none(), "no answer before the end");
        while search.step().unwrap() {
            steps += 1;
            assert!(search.progress() >= last && search.progress() < 1.0);
            last = search.progress();
        }
        assert!(steps > 6, "{steps} steps");
        assert_eq!(search.progress(), 1.0);
        assert_eq!(search.result().unwrap().unwrap(), whole);
        // A singular start is the answer at once; a wrong length is refused up front.
        let stretched = [0.0, -1.2, 0.0, -1.6, -1.4, 0.2];
        let at_start = SnapSearch::new(&ur5, &stretched, &options).unwrap();
        assert_eq!(at_start.result().unwrap().unwrap().distance, 0.0);
        assert!(SnapSearch::new(&ur5, &[0.0; 5], &options).is_err());
    }
}
