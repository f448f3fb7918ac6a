//! Forward kinematics: the tool pose `base_from_tool(q)`, by the chain's local transforms and
//! by the product of exponentials `g_st(θ) = e^{ξ̂₁θ₁} ⋯ e^{ξ̂ₙθₙ} g_st(0)`, plus the joint axes in
//! the base frame that the singularity patterns and the renderer use.

use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::KinematicsError;
use super::chain::{Chain, JointKind};
use super::se3::Transform;

/// A joint axis at the current configuration, in base coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointAxis {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit direction `zᵢ₋₁` of the axis.
    pub direction: Vector3<f64>,
    /// A point `oᵢ₋₁` on the axis (the joint frame's origin).
    pub point: Vector3<f64>,
}

impl Chain {
    /// The tool pose `base_from_tool(q)` (Spong's `T⁰ₙ`), by composing the local transforms
    /// (as rotation matrices, walking the joint axes: `kinematics/axis_steps.rs`).
    ///
    /// ```
    /// use jaclab::robots::builtin;
    /// let chain = builtin::planar2r(1.0, 1.0).unwrap();
    /// let base_from_tool = chain.base_from_tool(&[std::f64::consts::FRAC_PI_2, 0.0]).unwrap();
    /// let p = base_from_tool.translation.vector;
    /// assert!(p.x.abs() < 1e-15 && (p.y - 2.0).abs() < 1e-15);
    /// ```
    pub fn base_from_tool(&self, q: &[f64]) -> Result<Transform, KinematicsError> {
        self.check_q(q)?;
        let (r, p) = self.walk_axes(q, |_, _, _| {});
        Ok(crate::kinematics::axis_steps::transform(&r, &p))
    }

    /// The tool pose by the product of exponentials of the seed note,
    /// `g_st(θ) = e^{ξ̂₁θ₁} ⋯ e^{ξ̂ₙθₙ} g_st(0)`. Equal to [`Chain::base_from_tool`] up to rounding.
    pub fn base_from_tool_poe(&self, q: &[f64]) -> Result<Transform, KinematicsError> {
        self.check_q(q)?;
        let mut g = Transform::identity();
        for (i, joint) in self.joints().iter().enumerate() {
            g *= self.joint_exponential(i, joint.drive.value(q));
        }
        Ok(g * self.home_base_from_tool())
    }

    /// `e^{ξ̂ᵢθ}` for joint `i` (Rodrigues with precomputed constants).
    #[inline]
    pub(crate) fn joint_exponential(&self, i: usize, theta: f64) -> Transform {
        let (r, p) = self.poe_joints()[i].exp(theta);
        transform_from_matrix(&r, &p)
    }

    /// `base_from_joint` for every joint at configuration `q`: the joint's frame before its own
    /// motion, whose origin lies on the joint axis (Spong's frame `i − 1` for joint `i`).
    pub fn joint_frames(&self, q: &[f64]) -> Result<Vec<Transform>, KinematicsError> {
        self.check_q(q)?;
        let mut frames = Vec::with_capacity(self.joints().len());
        let mut base_from_frame = Transform::identity();
        for joint in self.joints() {
            let base_from_joint = base_from_frame * joint.parent_from_joint;
            frames.push(base_from_joint);
            base_from_frame = base_from_joint * joint.motion(joint.drive.value(q));
        }
        Ok(frames)
    }

    /// `base_from_link` for every joint's child link at `q`: the joint frame after its own motion
    /// (what a URDF calls the child link's frame).
    pub fn link_frames(&self, q: &[f64]) -> Result<Vec<Transform>, KinematicsError> {
        self.check_q(q)?;
        let mut frames = Vec::with_capacity(self.joints().len());
        let mut base_from_frame = Transform::identity();
        for joint in self.joints() {
            base_from_frame = base_from_frame * joint.parent_from_joint * joint.motion(joint.drive.value(q));
            frames.push(base_from_frame);
        }
        Ok(frames)
    }

    /// Every joint's axis in base coordinates at configuration `q`.
    pub fn joint_axes(&self, q: &[f64]) -> Result<Vec<JointAxis>, KinematicsError> {
        self.check_q(q)?;
        let mut axes = Vec::with_capacity(self.joints().len());
        self.visit_joint_axes(q, |_, axis| axes.push(axis));
        Ok(axes)
    }

    /// One pass of the local transforms: calls `visit(i, axis)` for every joint in order and
    /// returns `base_from_tool(q)`. Allocates nothing; `q` must have been checked.
    #[inline]
    pub(crate) fn visit_joint_axes(&self, q: &[f64], mut visit: impl FnMut(usize, JointAxis)) -> Transform {
        let joints = self.joints();
        let (r, p) =
            self.walk_axes(q, |i, z, o| visit(i, JointAxis { kind: joints[i].kind, direction: *z, point: *o }));
        crate::kinematics::axis_steps::transform(&r, &p)
    }
}

impl JointAxis {
    /// A placeholder (a revolute z axis through the origin) for fixed-size arrays.
    pub const PLACEHOLDER: JointAxis = JointAxis {
        kind: JointKind::Revolute,
        direction: Vector3::new(0.0, 0.0, 1.0),
        point: Vector3::new(0.0, 0.0, 0.0),
    };
}

/// A transform from a rotation matrix (orthonormal up to rounding) and a translation.
#[inline]
pub(crate) fn transform_from_matrix(r: &Matrix3<f64>, p: &Vector3<f64>) -> Transform {
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    Transform::from_parts(Translation3::from(*p), rotation)
}
