//! Dexterity measures of the task Jacobian (the geometric Jacobian's rows asked for, base axes,
//! tool origin, as [`Chain::analyze`]) evaluated fast and many times: the manipulability maps
//! and the workspace cloud call this once per cell or sample.
//!
//! [`TaskEvaluator`] keeps the joint frames of the last pose and, when one joint value
//! changes, recomputes only the frames from the first joint that value drives. A square task
//! Jacobian is factored by LU with partial pivoting: `det J = (−1)^swaps ∏ U_kk` and
//! `w = |det J|`. Otherwise (and for the singular values) a Householder QR of `J` or `Jᵀ`,
//! whichever is tall: `A = Q R`, so `sqrt(det(J Jᵀ)) = ∏ |R_kk|` (the product of the singular
//! values, backward stable even near a singularity), and the singular values of `J` are those
//! of the small triangle `R`.

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::KinematicsError;
use super::chain::{Chain, JointDrive, JointKind};
use super::singularity::RowSet;

/// What a map or cloud shows at each pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measure {
    /// Yoshikawa's manipulability `w = sqrt(det(J Jᵀ))`, the product of the singular values.
    Manipulability,
    /// The smallest singular value `σ_min` (the worst-case speed per unit joint rate).
    SigmaMin,
    /// The condition number `σ_max / σ_min` (infinite where `σ_min ≤` the rank tolerance).
    Condition,
    /// `log10 w` (minus infinity at a singular pose).
    LogManipulability,
}

impl Measure {
    /// Every measure, in the order the CLI lists them.
    pub const ALL: [Measure; 4] =
        [Measure::Manipulability, Measure::SigmaMin, Measure::Condition, Measure::LogManipulability];

    /// The CLI / JSON / URL name.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Manipulability => "manipulability",
            Measure::SigmaMin => "sigma-min",
            Measure::Condition => "condition",
            Measure::LogManipulability => "log-manipulability",
        }
    }

    /// The measure with the given [`name`](Self::name).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Its formula, for captions.
    pub fn formula(self) -> &'static str {
        match self {
            Measure::Manipulability => "w = sqrt(det(J Jᵀ))",
            Measure::SigmaMin => "σ_min(J)",
            Measure::Condition => "κ = σ_max / σ_min",
            Measure::LogManipulability => "log10 w",
        }
    }
}

/// One joint of the chain with the constants the evaluator needs, in its parent's frame.
#[derive(Debug, Clone)]
struct LocalJoint {
    kind: JointKind,
    parent_rotation: Matrix3<f64>,
    parent_translation: Vector3<f64>,
    /// The joint axis in the parent frame (`R_parent · axis`).
    axis_in_parent: Vector3<f64>,
    /// `R_parent [axis]×` and `R_parent [axis]×²`: the joint's rotation in its parent frame is
    /// `R_parent (I + sin θ [a]× + (1 − cos θ) [a]×²) = R_parent + sin θ · A + (1 − cos θ) · B`.
    parent_hat: Matrix3<f64>,
    parent_hat2: Matrix3<f64>,
    drive: JointDrive,
}

/// The dexterity of one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dexterity {
    /// `sqrt(det(J Jᵀ))` (or `sqrt(det(Jᵀ J))` for a tall `J`), the product of the singular values.
    pub manipulability: f64,
    /// `det J` with its sign, for a square task Jacobian.
    pub determinant: Option<f64>,
}

/// Evaluates the task Jacobian and its measures at many poses of one chain, reusing the frames
/// that a change of joint values leaves alone. [`TaskEvaluator::dexterity`] and the
/// manipulability measures allocate nothing; the singular values (`σ_min`, `κ`) take an SVD.
#[derive(Debug, Clone)]
pub struct TaskEvaluator {
    joints: Vec<LocalJoint>,
    tool_translation: Vector3<f64>,
    one_to_one: bool,
    rows: RowSet,
    dofs: usize,
    /// The first joint each dof drives (`usize::MAX` for none).
    first_joint: Vec<usize>,
    q: Vec<f64>,
    /// `frame_rotation[i]`, `frame_translation[i]`: base_from_frame before joint `i`; index
    /// `joints.len()` is the last joint's moved frame.
    frame_rotation: Vec<Matrix3<f64>>,
    frame_translation: Vec<Vector3<f64>>,
    z: Vec<Vector3<f64>>,
    o: Vec<Vector3<f64>>,
    /// Frames `0..=valid` are up to date.
    valid: usize,
    /// The task Jacobian (m × n, column-major) and the QR work matrix.
    jacobian: Vec<f64>,
    work: Vec<f64>,
    diagonal: Vec<f64>,
}

impl TaskEvaluator {
    /// An evaluator of `chain`'s `rows` at `q`.
    pub fn new(chain: &Chain, rows: RowSet, q: &[f64]) -> Result<Self, KinematicsError> {
        chain.check_q(q)?;
        let joints: Vec<LocalJoint> = chain
            .joints()
            .iter()
            .map(|joint| {
                let parent_rotation = joint.parent_from_joint.rotation.to_rotation_matrix().into_inner();
                let axis = joint.axis.into_inner();
                let hat = super::se3::skew(&axis);
                LocalJoint {
                    kind: joint.kind,
                    parent_rotation,
                    parent_translation: joint.parent_from_joint.translation.vector,
                    axis_in_parent: parent_rotation * axis,
                    parent_hat: parent_rotation * hat,
                    parent_hat2: parent_rotation * hat * hat,
                    drive: joint.drive,
                }
            })
            .collect();
        let n = chain.dof_count();
        let mut first_joint = vec![usize::MAX; n];
        for (i, joint) in joints.iter().enumerate() {
            if let Some(d) = joint.drive.dof {
                first_joint[d] = first_joint[d].min(i);
            }
        }
        let count = joints.len();
        let m = rows.range().1;
        Ok(Self {
            tool_translation: chain.last_joint_from_tool().translation.vector,
            one_to_one: chain.is_one_to_one(),
            rows,
            dofs: n,
            first_joint,
            q: q.to_vec(),
            frame_rotation: vec![Matrix3::identity(); count + 1],
            frame_translation: vec![Vector3::zeros(); count + 1],
            z: vec![Vector3::zeros(); count],
            o: vec![Vector3::zeros(); count],
            valid: 0,
            jacobian: vec![0.0; m * n],
            work: vec![0.0; m * n],
            diagonal: vec![0.0; m.min(n)],
            joints,
        })
    }

    /// The current joint values.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Sets joint `dof` to `value` (finite; the caller checks), invalidating the frames from
    /// the first joint it drives.
    pub fn set(&mut self, dof: usize, value: f64) {
        if self.q[dof] != value {
            self.q[dof] = value;
            self.valid = self.valid.min(self.first_joint[dof]);
        }
    }

    /// Sets every joint value.
    pub fn set_all(&mut self, q: &[f64]) {
        for (dof, &value) in q.iter().enumerate().take(self.dofs) {
            self.set(dof, value);
        }
    }

    /// The order in which two dofs should vary for the most reuse: the one whose first joint
    /// is nearer the tool goes in the inner loop. Returns `(outer, inner)`.
    pub fn loop_order(&self, a: usize, b: usize) -> (usize, usize) {
        if self.first_joint[a] <= self.first_joint[b] { (a, b) } else { (b, a) }
    }

    /// Brings the frames up to date and returns the tool origin in the base frame.
    fn update_frames(&mut self) -> Vector3<f64> {
        let count = self.joints.len();
        for i in self.valid..count {
            let joint = &self.joints[i];
            let r = self.frame_rotation[i];
            let t = self.frame_translation[i];
            let o = r * joint.parent_translation + t;
            let z = r * joint.axis_in_parent;
            let value = joint.drive.value(&self.q);
            let (rotation, translation) = match joint.kind {
                JointKind::Revolute => {
                    let (s, c) = super::trig::sin_cos(value);
                    (r * (joint.parent_rotation + joint.parent_hat * s + joint.parent_hat2 * (1.0 - c)), o)
                }
                JointKind::Prismatic => (r * joint.parent_rotation, o + z * value),
            };
            self.o[i] = o;
            self.z[i] = z;
            self.frame_rotation[i + 1] = rotation;
            self.frame_translation[i + 1] = translation;
        }
        self.valid = count;
        self.frame_rotation[count] * self.tool_translation + self.frame_translation[count]
    }

    /// Writes the task Jacobian (m × n, column-major) at the current joint values into the
    /// internal buffer and returns the tool origin.
    fn fill_jacobian(&mut self) -> Vector3<f64> {
        let p = self.update_frames();
        let (start, m) = self.rows.range();
        if !self.one_to_one {
            self.jacobian.fill(0.0);
        }
        for i in 0..self.joints.len() {
            let joint = &self.joints[i];
            let Some(dof) = joint.drive.dof else { continue };
            let z = self.z[i];
            let (linear, angular) = match joint.kind {
                JointKind::Revolute => (z.cross(&(p - self.o[i])), z),
                JointKind::Prismatic => (z, Vector3::zeros()),
            };
            let column = [linear.x, linear.y, linear.z, angular.x, angular.y, angular.z];
            let out = &mut self.jacobian[dof * m..(dof + 1) * m];
            if self.one_to_one {
                out.copy_from_slice(&column[start..start + m]);
            } else {
                for (o, c) in out.iter_mut().zip(&column[start..start + m]) {
                    *o += joint.drive.multiplier * c;
                }
            }
        }
        p
    }

    /// The task Jacobian at the current joint values (m × n).
    pub fn jacobian(&mut self) -> DMatrix<f64> {
        self.fill_jacobian();
        DMatrix::from_column_slice(self.rows.range().1, self.dofs, &self.jacobian)
    }

    /// The tool origin at the current joint values, in the base frame.
    pub fn tool_position(&mut self) -> Vector3<f64> {
        self.update_frames()
    }

    /// LU with partial pivoting of a square `J` into `work`: `diagonal` gets `U_kk`; returns
    /// the number of row swaps. `det J = (−1)^swaps ∏ U_kk`, backward stable like the QR and
    /// half its cost.
    fn factor_lu(&mut self) -> usize {
        let n = self.dofs;
        self.work.copy_from_slice(&self.jacobian);
        let a = &mut self.work;
        let mut swaps = 0;
        for k in 0..n {
            // The pivot: the largest entry of column k at or below the diagonal.
            let column = &a[k * n..(k + 1) * n];
            let mut p = k;
            for i in k + 1..n {
                if column[i].abs() > column[p].abs() {
                    p = i;
                }
            }
            if p != k {
                for j in k..n {
                    a.swap(j * n + k, j * n + p);
                }
                swaps += 1;
            }
            let pivot = a[k * n + k];
            self.diagonal[k] = pivot;
            if pivot == 0.0 {
                continue;
            }
            let (left, right) = a.split_at_mut((k + 1) * n);
            let multipliers = &mut left[k * n + k + 1..(k + 1) * n];
            for m in multipliers.iter_mut() {
                *m /= pivot;
            }
            for column in right.chunks_exact_mut(n) {
                let head = column[k];
                if head != 0.0 {
                    for (c, m) in column[k + 1..].iter_mut().zip(multipliers.iter()) {
                        *c -= m * head;
                    }
                }
            }
        }
        swaps
    }

    /// Householder QR of the tall one of `J`, `Jᵀ` into `work` (r × c, column-major, r ≥ c);
    /// `diagonal` gets `R_kk`. Returns `(c, reflections)`.
    fn factor(&mut self) -> (usize, usize) {
        let (m, n) = (self.rows.range().1, self.dofs);
        let (r, c) = if m <= n { (n, m) } else { (m, n) };
        if m <= n {
            // work = Jᵀ: work[i + k r] = J[k, i] = jacobian[k + i m].
            for k in 0..c {
                for i in 0..r {
                    self.work[i + k * r] = self.jacobian[k + i * m];
                }
            }
        } else {
            self.work.copy_from_slice(&self.jacobian);
        }
        let mut reflections = 0;
        for k in 0..c {
            let (done, rest) = self.work[..r * c].split_at_mut((k + 1) * r);
            let x = &mut done[k * r + k..];
            let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm == 0.0 {
                self.diagonal[k] = 0.0;
                continue;
            }
            let head = x[0];
            let alpha = if head > 0.0 { -norm } else { norm };
            // v = x − α e₁, stored in place of x; |v|² = 2 |α| (|α| + |x₀|).
            x[0] = head - alpha;
            let v_norm2 = 2.0 * norm * (norm + head.abs());
            for column in rest.chunks_exact_mut(r) {
                let tail = &mut column[k..];
                let dot: f64 = x.iter().zip(tail.iter()).map(|(a, b)| a * b).sum();
                let s = 2.0 * dot / v_norm2;
                for (t, v) in tail.iter_mut().zip(x.iter()) {
                    *t -= s * v;
                }
            }
            self.diagonal[k] = alpha;
            reflections += 1;
        }
        (c, reflections)
    }

    /// Manipulability and (square `J`) the signed determinant at the current joint values.
    pub fn dexterity(&mut self) -> Dexterity {
        self.fill_jacobian();
        self.dexterity_of_filled()
    }

    fn dexterity_of_filled(&mut self) -> Dexterity {
        if self.rows.range().1 == self.dofs {
            let swaps = self.factor_lu();
            return self.dexterity_of_factored(self.dofs, swaps);
        }
        let (c, reflections) = self.factor();
        self.dexterity_of_factored(c, reflections)
    }

    fn dexterity_of_factored(&self, c: usize, reflections: usize) -> Dexterity {
        let product: f64 = self.diagonal[..c].iter().product();
        let square = self.rows.range().1 == self.dofs;
        let sign = if reflections.is_multiple_of(2) { 1.0 } else { -1.0 };
        Dexterity { manipulability: product.abs(), determinant: square.then_some(sign * product) }
    }

    /// The singular values of `R` after [`Self::factor`].
    fn singular_values_of_factored(&self, c: usize) -> Result<Vec<f64>, KinematicsError> {
        let r_rows = self.work.len() / c.max(1);
        let triangle = DMatrix::from_fn(c, c, |i, j| match i.cmp(&j) {
            std::cmp::Ordering::Equal => self.diagonal[i],
            std::cmp::Ordering::Less => self.work[i + j * r_rows],
            std::cmp::Ordering::Greater => 0.0,
        });
        if !triangle.iter().all(|x| x.is_finite()) {
            return Err(KinematicsError::NonFiniteInput { what: "the Jacobian" });
        }
        let svd = nalgebra::SVD::try_new(triangle, false, false, f64::EPSILON, 0).ok_or(KinematicsError::SvdFailed)?;
        let mut values: Vec<f64> = svd.singular_values.iter().copied().collect();
        values.sort_by(|a, b| b.total_cmp(a));
        Ok(values)
    }

    /// `measure` at the current joint values, with `tolerance` deciding where the condition
    /// number is infinite (`σ_min ≤ tolerance`, as in [`Chain::analyze`]); also returns the
    /// signed determinant of a square task Jacobian.
    pub fn measure(&mut self, measure: Measure, tolerance: f64) -> Result<(f64, Option<f64>), KinematicsError> {
        self.fill_jacobian();
        match measure {
            Measure::Manipulability | Measure::LogManipulability => {
                let dexterity = self.dexterity_of_filled();
                let w = dexterity.manipulability;
                Ok((if measure == Measure::Manipulability { w } else { w.log10() }, dexterity.determinant))
            }
            Measure::SigmaMin | Measure::Condition => {
                let (c, reflections) = self.factor();
                let dexterity = self.dexterity_of_factored(c, reflections);
                let values = self.singular_values_of_factored(c)?;
                let (max, min) = (values[0], values[values.len() - 1]);
                let value = match measure {
                    Measure::SigmaMin => min,
                    _ if min <= tolerance => f64::INFINITY,
                    _ => max / min,
                };
                Ok((value, dexterity.determinant))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::AnalysisOptions;
    use crate::kinematics::sampling::Xorshift64;
    use crate::robots::builtin;

    fn random_q(chain: &Chain, rng: &mut Xorshift64) -> Vec<f64> {
        chain.dofs().iter().map(|_| rng.uniform(-3.0, 3.0)).collect()
    }

    #[test]
    fn the_task_jacobian_is_the_geometric_one_after_any_single_joint_change() {
        let mut rng = Xorshift64::new(11);
        for robot in builtin::BUILTINS {
            let Ok(chain) = robot.chain(&[]) else { panic!("{} loads", robot.name) };
            for rows in [RowSet::All, RowSet::Linear, RowSet::Angular] {
                let q = random_q(&chain, &mut rng);
                let Ok(mut eval) = TaskEvaluator::new(&chain, rows, &q) else { panic!() };
                for _ in 0..8 {
                    let dof = (rng.next_u64() % chain.dof_count() as u64) as usize;
                    eval.set(dof, rng.uniform(-3.0, 3.0));
                    let q = eval.q().to_vec();
                    let Ok(expected) = crate::kinematics::snap::task_jacobian(&chain, &q, rows) else { panic!() };
                    let got = eval.jacobian();
                    assert!((got - &expected).abs().max() < 1e-13, "{} {rows:?}", robot.name);
                }
            }
        }
    }

    #[test]
    fn measures_equal_the_analysis_and_the_determinant_has_its_sign() {
        let mut rng = Xorshift64::new(5);
        for robot in builtin::BUILTINS {
            let Ok(chain) = robot.chain(&[]) else { panic!() };
            for rows in [RowSet::All, RowSet::Linear] {
                let q = random_q(&chain, &mut rng);
                let Ok(mut eval) = TaskEvaluator::new(&chain, rows, &q) else { panic!() };
                let options = AnalysisOptions { rows, ..Default::default() };
                let Ok(analysis) = chain.analyze(&q, &options) else { panic!() };
                let Ok((w, det)) = eval.measure(Measure::Manipulability, 1e-9) else { panic!() };
                assert!((w - analysis.manipulability).abs() <= 1e-12 * analysis.manipulability.max(1.0));
                let Ok((s, _)) = eval.measure(Measure::SigmaMin, 1e-9) else { panic!() };
                let last = analysis.singular_values[analysis.singular_values.len() - 1];
                assert!((s - last).abs() < 1e-12, "{} {s} {last}", robot.name);
                let Ok((k, _)) = eval.measure(Measure::Condition, 1e-9) else { panic!() };
                let relative = (k - analysis.condition_number).abs() / analysis.condition_number;
                assert!(relative < 1e-10 || k == analysis.condition_number, "{} {k}", robot.name);
                if let Some(det) = det {
                    let j = eval.jacobian();
                    let expected = j.determinant();
                    assert!((det - expected).abs() < 1e-12 * expected.abs().max(1.0), "{det} {expected}");
                }
            }
        }
    }

    #[test]
    fn the_two_link_arm_has_its_closed_form_determinant() {
        // Spong: the xy block of the planar 2R's Jacobian has det = l1 l2 sin q2.
        let Ok(chain) = builtin::planar2r(1.0, 0.7) else { panic!() };
        let q = [0.4, 1.1];
        let Ok(mut eval) = TaskEvaluator::new(&chain, RowSet::Linear, &q) else { panic!() };
        let j = eval.jacobian();
        let xy = j.rows(0, 2).into_owned();
        assert!((xy.determinant() - 0.7 * 1.1f64.sin()).abs() < 1e-15);
        // The linear rows are 3 × 2 with a zero vz row, so ∏σ = |det| of the xy block.
        let Ok((w, det)) = eval.measure(Measure::Manipulability, 1e-9) else { panic!() };
        assert!((w - 0.7 * 1.1f64.sin()).abs() < 1e-15);
        assert_eq!(det, None);
        let Ok((log, _)) = eval.measure(Measure::LogManipulability, 1e-9) else { panic!() };
        assert!((log - w.log10()).abs() < 1e-15);
        eval.set(1, 0.0);
        let Ok((k, _)) = eval.measure(Measure::Condition, 1e-9) else { panic!() };
        assert!(k.is_infinite());
    }

    #[test]
    fn measure_names_round_trip() {
        for m in Measure::ALL {
            assert_eq!(Measure::from_name(m.name()), Some(m));
        }
        assert_eq!(Measure::from_name("dexterity"), None);
    }
}
