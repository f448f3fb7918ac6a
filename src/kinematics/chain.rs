//! The one chain model every robot is turned into: a serial list of revolute and prismatic
//! joints, each with a fixed transform from the previous joint's (moved) frame, an axis and a
//! drive `value = offset + multiplier · q[dof]` (which covers DH joint offsets and URDF mimic
//! joints), plus the fixed transform from the last joint's frame to the tool.
//!
//! At construction the chain also derives its product-of-exponentials form: the unit twists
//! `ξᵢ` in the base frame at joint values zero and the home pose `g_st(0)`, so the seed's PoE
//! formulas can be evaluated directly.

use nalgebra::{Matrix3, Unit, Vector3};

use super::KinematicsError;
use super::axis_steps::{AxisSteps, axis_steps};
use super::se3::{Transform, Twist, prismatic_twist, revolute_twist, skew, twist_angular, twist_linear};

/// The type of a movable joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// Rotation about the axis (radians).
    Revolute,
    /// Translation along the axis (metres).
    Prismatic,
}

impl JointKind {
    /// The lowercase name, as in URDF.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// Position limits of a degree of freedom, in radians or metres.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JointLimits {
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

/// How a physical joint's value follows the chain's generalised coordinates:
/// `value = offset + multiplier · q[dof]`, or just `offset` when `dof` is `None` (a mimic joint
/// whose leader is off the chain and held at zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointDrive {
    /// The degree of freedom driving this joint, if any.
    pub dof: Option<usize>,
    /// The factor applied to `q[dof]`.
    pub multiplier: f64,
    /// The constant added (DH θ offset, prismatic `d`, URDF mimic offset).
    pub offset: f64,
}

impl JointDrive {
    /// A joint driven one-to-one by degree of freedom `dof`, plus `offset`.
    pub fn direct(dof: usize, offset: f64) -> Self {
        Self { dof: Some(dof), multiplier: 1.0, offset }
    }

    /// The joint value for generalised coordinates `q` (already validated).
    #[inline]
    pub fn value(&self, q: &[f64]) -> f64 {
        match self.dof {
            Some(i) => self.offset + self.multiplier * q[i],
            None => self.offset,
        }
    }
}

/// One movable joint of a [`Chain`].
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The fixed transform from the previous joint's moved frame (or the base) to this joint's
    /// frame at joint value zero.
    pub parent_from_joint: Transform,
    /// The joint axis in this joint's frame; the axis passes through the frame's origin.
    pub axis: Unit<Vector3<f64>>,
    /// How the joint's value follows `q`.
    pub drive: JointDrive,
}

impl Joint {
    /// The joint's own motion for joint value `value`: a rotation about, or a translation
    /// along, its axis.
    #[inline]
    pub fn motion(&self, value: f64) -> Transform {
        match self.kind {
            JointKind::Revolute => Transform::from_parts(
                nalgebra::Translation3::identity(),
                // nalgebra's from_axis_angle, with the inlined sin_cos.
                {
                    let (s, c) = super::trig::sin_cos(value * 0.5);
                    nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::from_parts(
                        c,
                        self.axis.into_inner() * s,
                    ))
                },
            ),
            JointKind::Prismatic => Transform::from_parts(
                nalgebra::Translation3::from(self.axis.into_inner() * value),
                nalgebra::UnitQuaternion::identity(),
            ),
        }
    }
}

/// A generalised coordinate of the chain: one entry of `q`, one Jacobian column.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Dof {
    /// The name shown in tables (the joint's name).
    pub name: String,
    /// Revolute or prismatic (the kind of the first joint it drives).
    pub kind: JointKind,
    /// Position limits, if the source gave any.
    pub limits: Option<JointLimits>,
}

/// A serial kinematic chain from a base frame to a tool frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    name: String,
    joints: Vec<Joint>,
    dofs: Vec<Dof>,
    last_joint_from_tool: Transform,
    /// True when joint i is driven by dof i with multiplier 1 for every i.
    one_to_one: bool,
    home_twists: Vec<Twist>,
    poe: Vec<PoeJoint>,
    home_base_from_tool: Transform,
    /// The walk between joint axes made `z` ([`super::axis_steps`]).
    steps: AxisSteps,
}

/// Per-joint constants of the product of exponentials, precomputed so that
/// `e^{ξ̂θ} = (I + sin θ ω̂ + (1 − cos θ) ω̂², −sin θ a − (1 − cos θ) b)` costs a `sin_cos` and a few
/// multiply-adds (Rodrigues; `a = ω × q`, `b = ω × (ω × q)` for the axis point `q`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PoeJoint {
    pub kind: JointKind,
    /// `ω` (revolute) or `v` (prismatic), unit, base frame at home.
    pub axis: Vector3<f64>,
    /// The point of the axis nearest the base origin (revolute).
    pub point: Vector3<f64>,
    /// `v = −ω × q` (revolute) or the slide direction (prismatic).
    pub linear: Vector3<f64>,
    pub hat: Matrix3<f64>,
    pub hat2: Matrix3<f64>,
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub drive: JointDrive,
}

impl PoeJoint {
    /// `e^{ξ̂θ}` as a rotation matrix and a translation.
    #[inline]
    pub fn exp(&self, theta: f64) -> (Matrix3<f64>, Vector3<f64>) {
        match self.kind {
            JointKind::Revolute => {
                let (s, c) = super::trig::sin_cos(theta);
                let k = 1.0 - c;
                (Matrix3::identity() + self.hat * s + self.hat2 * k, -(self.a * s + self.b * k))
            }
            JointKind::Prismatic => (Matrix3::identity(), self.axis * theta),
        }
    }
}

/// The product-of-exponentials description of one joint, for [`Chain::from_screws`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScrewJoint {
    /// The joint's name.
    pub name: String,
    /// Revolute (`ξ = [−ω × q; ω]`, `|ω| = 1`) or prismatic (`ξ = [v; 0]`, `|v| = 1`).
    pub kind: JointKind,
    /// The unit twist `ξᵢ` in the base frame at the home configuration.
    pub twist: Twist,
    /// Position limits.
    pub limits: Option<JointLimits>,
}

fn check_transform(t: &Transform, what: &'static str, joint: &str) -> Result<(), KinematicsError> {
    let finite = t.translation.vector.iter().all(|x| x.is_finite()) && t.rotation.coords.iter().all(|x| x.is_finite());
    if finite { Ok(()) } else { Err(KinematicsError::NonFiniteParameter { what, joint: joint.to_owned() }) }
}

impl Chain {
    /// Builds a chain from joints in base-to-tool order, their degrees of freedom, and the
    /// transform from the last joint's moved frame to the tool.
    ///
    /// Errors: no degrees of freedom, non-finite numbers, a drive that names a missing
    /// degree of freedom, or a degree of freedom that drives nothing.
    pub fn new(
        name: impl Into<String>,
        joints: Vec<Joint>,
        dofs: Vec<Dof>,
        last_joint_from_tool: Transform,
    ) -> Result<Self, KinematicsError> {
        if dofs.is_empty() || joints.is_empty() {
            return Err(KinematicsError::ZeroDof);
        }
        let mut used = vec![false; dofs.len()];
        for joint in &joints {
            check_transform(&joint.parent_from_joint, "origin", &joint.name)?;
            if !joint.axis.iter().all(|x| x.is_finite()) {
                return Err(KinematicsError::NonFiniteParameter { what: "axis", joint: joint.name.clone() });
            }
            if !joint.drive.multiplier.is_finite() || !joint.drive.offset.is_finite() {
                return Err(KinematicsError::NonFiniteParameter {
                    what: "drive multiplier or offset",
                    joint: joint.name.clone(),
                });
            }
            if let Some(dof) = joint.drive.dof {
                if dof >= dofs.len() {
                    return Err(KinematicsError::BadDrive { joint: joint.name.clone(), dof, dofs: dofs.len() });
                }
                used[dof] = true;
            }
        }
        if let Some(i) = used.iter().position(|u| !u) {
            return Err(KinematicsError::UnusedDof { name: dofs[i].name.clone() });
        }
        for dof in &dofs {
            if let Some(l) = dof.limits
                && !(l.lower.is_finite() && l.upper.is_finite() && l.lower <= l.upper)
            {
                return Err(KinematicsError::BadLimits { joint: dof.name.clone(), lower: l.lower, upper: l.upper });
            }
        }
        check_transform(&last_joint_from_tool, "tool transform", "tool")?;
        let one_to_one = joints.len() == dofs.len()
            && joints.iter().enumerate().all(|(i, j)| j.drive.dof == Some(i) && j.drive.multiplier == 1.0);

        // The PoE form at joint values zero (not q = 0: DH offsets are part of the drive).
        let mut base_from_joint = Transform::identity();
        let mut home_twists = Vec::with_capacity(joints.len());
        let mut poe = Vec::with_capacity(joints.len());
        for joint in &joints {
            base_from_joint *= joint.parent_from_joint;
            let axis = base_from_joint.rotation * joint.axis.into_inner();
            let point = base_from_joint.translation.vector;
            home_twists.push(match joint.kind {
                JointKind::Revolute => revolute_twist(&axis, &point),
                JointKind::Prismatic => prismatic_twist(&axis),
            });
            // The point on the axis closest to the base origin, used by the exponentials.
            let nearest = point - axis * axis.dot(&point);
            let hat = skew(&axis);
            let a = axis.cross(&nearest);
            poe.push(PoeJoint {
                kind: joint.kind,
                axis,
                point: nearest,
                linear: match joint.kind {
                    JointKind::Revolute => -a,
                    JointKind::Prismatic => axis,
                },
                hat,
                hat2: hat * hat,
                a,
                b: axis.cross(&a),
                drive: joint.drive,
            });
        }
        let home_base_from_tool = base_from_joint * last_joint_from_tool;
        let steps = axis_steps(&joints, &last_joint_from_tool);
        Ok(Self {
            name: name.into(),
            joints,
            dofs,
            last_joint_from_tool,
            one_to_one,
            home_twists,
            poe,
            home_base_from_tool,
            steps,
        })
    }

    /// Builds a chain from the product-of-exponentials data of the seed note: one unit twist
    /// `ξᵢ` per joint (base frame, home configuration) and the home pose `g_st(0)`.
    ///
    /// Revolute twists need `|ω| = 1` and zero pitch (`ω · v = 0`); prismatic twists need
    /// `ω = 0`, `|v| = 1` (within `1e-9`, the accuracy of hand-typed unit vectors; they are then
    /// normalised exactly).
    pub fn from_screws(
        name: impl Into<String>,
        screws: &[ScrewJoint],
        home_base_from_tool: Transform,
    ) -> Result<Self, KinematicsError> {
        const UNIT_TOLERANCE: f64 = 1e-9;
        if screws.is_empty() {
            return Err(KinematicsError::ZeroDof);
        }
        let mut joints = Vec::with_capacity(screws.len());
        let mut dofs = Vec::with_capacity(screws.len());
        let mut previous_point = Vector3::zeros();
        for (i, screw) in screws.iter().enumerate() {
            if !screw.twist.iter().all(|x| x.is_finite()) {
                return Err(KinematicsError::NonFiniteParameter { what: "twist", joint: screw.name.clone() });
            }
            let w = twist_angular(&screw.twist);
            let v = twist_linear(&screw.twist);
            let bad =
                |reason: String, expected| KinematicsError::BadScrew { joint: screw.name.clone(), expected, reason };
            let (axis, point) = match screw.kind {
                JointKind::Revolute => {
                    if (w.norm() - 1.0).abs() > UNIT_TOLERANCE {
                        return Err(bad(format!("|ω| = {} (must be 1)", w.norm()), "revolute"));
                    }
                    if w.dot(&v).abs() > UNIT_TOLERANCE {
                        return Err(bad(format!("pitch ω·v = {} (must be 0)", w.dot(&v)), "revolute"));
                    }
                    let axis = w.normalize();
                    // For v = −ω × q, ω × v is the axis point nearest the base origin; the joint
                    // frame sits at the axis point nearest the home tool origin instead, where a
                    // drawing of the arm expects the joint (for the SCARA: at the arm's height).
                    let nearest_origin = axis.cross(&v);
                    let tool = home_base_from_tool.translation.vector;
                    (axis, nearest_origin + axis * axis.dot(&(tool - nearest_origin)))
                }
                JointKind::Prismatic => {
                    if w.norm() > UNIT_TOLERANCE {
                        return Err(bad(format!("|ω| = {} (must be 0)", w.norm()), "prismatic"));
                    }
                    if (v.norm() - 1.0).abs() > UNIT_TOLERANCE {
                        return Err(bad(format!("|v| = {} (must be 1)", v.norm()), "prismatic"));
                    }
                    (v.normalize(), previous_point)
                }
            };
            // Joint frames keep the base orientation; only their origins move.
            joints.push(Joint {
                name: screw.name.clone(),
                kind: screw.kind,
                parent_from_joint: Transform::translation(
                    point.x - previous_point.x,
                    point.y - previous_point.y,
                    point.z - previous_point.z,
                ),
                axis: Unit::new_normalize(axis),
                drive: JointDrive::direct(i, 0.0),
            });
            dofs.push(Dof { name: screw.name.clone(), kind: screw.kind, limits: screw.limits });
            previous_point = point;
        }
        let last_joint_from_tool =
            Transform::translation(-previous_point.x, -previous_point.y, -previous_point.z) * home_base_from_tool;
        Self::new(name, joints, dofs, last_joint_from_tool)
    }

    /// The chain's name (the robot's).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The movable joints, base to tool.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The degrees of freedom: one per entry of `q` and per Jacobian column.
    pub fn dofs(&self) -> &[Dof] {
        &self.dofs
    }

    /// Number of degrees of freedom `n` (the length of `q`).
    pub fn dof_count(&self) -> usize {
        self.dofs.len()
    }

    /// Names of the degrees of freedom, in order.
    pub fn dof_names(&self) -> Vec<String> {
        self.dofs.iter().map(|d| d.name.clone()).collect()
    }

    /// The fixed transform from the last joint's moved frame to the tool.
    pub fn last_joint_from_tool(&self) -> &Transform {
        &self.last_joint_from_tool
    }

    /// True when joint `i` is driven by `q[i]` with multiplier 1 (no mimic couplings).
    pub fn is_one_to_one(&self) -> bool {
        self.one_to_one
    }

    /// The unit twists `ξᵢ` (base frame, joint values zero) of the PoE form, one per joint.
    pub fn home_twists(&self) -> &[Twist] {
        &self.home_twists
    }

    /// The home pose `g_st(0)` (all joint values zero).
    pub fn home_base_from_tool(&self) -> &Transform {
        &self.home_base_from_tool
    }

    pub(crate) fn poe_joints(&self) -> &[PoeJoint] {
        &self.poe
    }

    /// Walks the joint axes at `q` (unchecked): `visit(i, z, o)` with joint i's world axis
    /// and a point on it; returns the tool pose as rotation matrix and translation.
    #[inline]
    pub(crate) fn walk_axes(
        &self,
        q: &[f64],
        visit: impl FnMut(usize, &Vector3<f64>, &Vector3<f64>),
    ) -> (Matrix3<f64>, Vector3<f64>) {
        super::axis_steps::walk(&self.steps, q, visit)
    }

    /// Checks that `q` has one finite value per degree of freedom.
    pub fn check_q(&self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() != self.dofs.len() {
            return Err(KinematicsError::WrongJointCount {
                expected: self.dofs.len(),
                names: self.dof_names().join(", "),
                got: q.len(),
            });
        }
        if let Some(index) = q.iter().position(|v| !v.is_finite()) {
            return Err(KinematicsError::NonFiniteJointValue {
                index,
                name: self.dofs[index].name.clone(),
                value: q[index],
            });
        }
        Ok(())
    }
}
