//! The chain as steps between joint axes made `z`: the fast form the spatial and geometric
//! Jacobians and the analysis walk.
//!
//! Each joint's frame is turned (once, at construction) so its axis is `z`: `Aᵢ` with
//! `Aᵢ e_z = axisᵢ` (the identity for the usual `z` axis of DH and most URDFs). The walk is then
//! `Xᵢ₊₁ = Xᵢ · M(qᵢ) · Kᵢ₊₁` with the joint motion `M` a rotation about or a translation along
//! `z` (12 multiplications, or 3) and the constant step `Kᵢ₊₁ = Aᵢᵀ · parent_from_jointᵢ₊₁ · Aᵢ₊₁`.
//! The joint's world axis is then `Xᵢ`'s third column and its origin `Xᵢ`'s translation, read,
//! not computed: 54 multiplications per revolute joint, where the product of exponentials
//! takes 84. Kept as rotation matrices (no quaternions), which the compiler unrolls.

use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::chain::{Joint, JointDrive, JointKind};
use super::se3::Transform;

/// How a step turns: DH steps are turns about `x` (one column pair changes), many URDF steps
/// none at all; the rest take the whole product.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Turn {
    /// No rotation.
    None,
    /// `Rx` with this cosine and sine.
    AboutX(f64, f64),
    /// Any rotation: this entry of [`AxisSteps::rotations`] (kept apart so the steps of a
    /// long DH chain stay small enough for the first-level cache).
    General(usize),
}

impl Turn {
    fn of(r: &Matrix3<f64>, rotations: &mut Vec<Matrix3<f64>>) -> Self {
        let x_fixed = r[(0, 0)] == 1.0 && r[(0, 1)] == 0.0 && r[(0, 2)] == 0.0 && r[(1, 0)] == 0.0 && r[(2, 0)] == 0.0;
        if *r == Matrix3::identity() {
            Turn::None
        } else if x_fixed && r[(1, 1)] == r[(2, 2)] && r[(2, 1)] == -r[(1, 2)] {
            Turn::AboutX(r[(1, 1)], r[(2, 1)])
        } else {
            rotations.push(*r);
            Turn::General(rotations.len() - 1)
        }
    }

    /// `r ← r · K` for the step's rotation `k` (the products a zero or one entry would add
    /// change nothing, so every case gives the general product's bits).
    #[inline]
    fn apply(self, r: &mut Matrix3<f64>, rotations: &[Matrix3<f64>]) {
        match self {
            Turn::None => {}
            Turn::AboutX(c, s) => {
                for row in 0..3 {
                    let (y, z) = (r[(row, 1)], r[(row, 2)]);
                    r[(row, 1)] = y * c + z * s;
                    r[(row, 2)] = z * c - y * s;
                }
            }
            Turn::General(i) => *r *= rotations[i],
        }
    }
}

/// The steps of a chain: one per joint, then the one to the tool.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AxisSteps {
    steps: Vec<AxisStep>,
    tool: AxisStep,
    /// The rotations of the [`Turn::General`] steps.
    rotations: Vec<Matrix3<f64>>,
}

/// One constant step of the walk and the joint that ends it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AxisStep {
    /// How `Kᵢ` turns.
    pub turn: Turn,
    /// `Kᵢ`'s translation.
    pub translation: Vector3<f64>,
    /// Revolute (rotation about `z`) or prismatic (translation along `z`).
    pub kind: JointKind,
    /// The joint's drive.
    pub drive: JointDrive,
}

/// A rotation taking `e_z` to the unit `axis`: the identity for `+z`.
fn axis_frame(axis: &Vector3<f64>) -> Matrix3<f64> {
    if axis == &Vector3::z() {
        return Matrix3::identity();
    }
    // x ⟂ axis from the basis vector least aligned with it, y = axis × x.
    let helper = if axis.x.abs() <= axis.y.abs() && axis.x.abs() <= axis.z.abs() {
        Vector3::x()
    } else if axis.y.abs() <= axis.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let x = helper.cross(axis).normalize();
    let y = axis.cross(&x);
    Matrix3::from_columns(&[x, y, *axis])
}

fn parts(t: &Transform) -> (Matrix3<f64>, Vector3<f64>) {
    (t.rotation.to_rotation_matrix().into_inner(), t.translation.vector)
}

/// The steps of `joints` and the last one, to the tool (`Aₙᵀ · last_joint_from_tool`).
pub(crate) fn axis_steps(joints: &[Joint], last_joint_from_tool: &Transform) -> AxisSteps {
    let mut steps = Vec::with_capacity(joints.len());
    let mut rotations = Vec::new();
    let mut previous = Matrix3::identity(); // Aᵢ₋₁
    for joint in joints {
        let a = axis_frame(&joint.axis.into_inner());
        let (r, t) = parts(&joint.parent_from_joint);
        let rotation = previous.transpose() * r * a;
        steps.push(AxisStep {
            turn: Turn::of(&rotation, &mut rotations),
            translation: previous.transpose() * t,
            kind: joint.kind,
            drive: joint.drive,
        });
        previous = a;
    }
    let (r, t) = parts(last_joint_from_tool);
    let rotation = previous.transpose() * r;
    let tool = AxisStep {
        turn: Turn::of(&rotation, &mut rotations),
        translation: previous.transpose() * t,
        kind: JointKind::Revolute,
        drive: JointDrive { dof: None, multiplier: 0.0, offset: 0.0 },
    };
    AxisSteps { steps, tool, rotations }
}

/// Walks the steps at `q`: calls `visit(i, z, o)` with joint i's world axis and origin, and
/// returns the tool pose as a rotation matrix and a translation.
#[inline]
pub(crate) fn walk(
    AxisSteps { steps, tool, rotations }: &AxisSteps,
    q: &[f64],
    mut visit: impl FnMut(usize, &Vector3<f64>, &Vector3<f64>),
) -> (Matrix3<f64>, Vector3<f64>) {
    let mut r = Matrix3::identity();
    let mut p = Vector3::zeros();
    for (stretch, chunk) in steps.chunks(STRETCH).enumerate() {
        // Sines and cosines first: they do not wait for the products.
        let sin_cos = stretch_sin_cos(chunk, q);
        for (k, step) in chunk.iter().enumerate() {
            p += r * step.translation;
            step.turn.apply(&mut r, rotations);
            let z = Vector3::new(r[(0, 2)], r[(1, 2)], r[(2, 2)]);
            visit(stretch * STRETCH + k, &z, &p);
            match step.kind {
                JointKind::Revolute => {
                    let (s, c) = sin_cos[k];
                    // R · Rz(θ): only the first two columns change.
                    for row in 0..3 {
                        let (x, y) = (r[(row, 0)], r[(row, 1)]);
                        r[(row, 0)] = c * x + s * y;
                        r[(row, 1)] = c * y - s * x;
                    }
                }
                JointKind::Prismatic => p += z * step.drive.value(q),
            }
        }
    }
    p += r * tool.translation;
    tool.turn.apply(&mut r, rotations);
    (r, p)
}

/// Joints per stretch of [`walk`]: their sines and cosines are taken together.
const STRETCH: usize = 8;

/// The sines and cosines of a stretch's revolute joints (`(0, 1)` for the others), in a
/// function of its own that the walk calls: `trig::sin_cos` is inlined here, eight in a row,
/// and the walk's own loop stays small (inlined into the walk, they made a 200-joint chain's
/// Jacobian 30 % slower while a UR5's got faster).
#[inline(never)]
fn stretch_sin_cos(chunk: &[AxisStep], q: &[f64]) -> [(f64, f64); STRETCH] {
    let mut sin_cos = [(0.0, 1.0); STRETCH];
    for (sc, step) in sin_cos.iter_mut().zip(chunk) {
        if step.kind == JointKind::Revolute {
            *sc = super::trig::sin_cos(step.drive.value(q));
        }
    }
    sin_cos
}

/// A transform from the walk's rotation matrix and translation.
#[inline]
pub(crate) fn transform(r: &Matrix3<f64>, p: &Vector3<f64>) -> Transform {
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    Transform::from_parts(Translation3::from(*p), rotation)
}
