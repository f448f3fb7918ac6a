//! The chain from a base link to a tip link of a URDF tree.
//!
//! Rules: fixed joints are folded into the next joint's transform (or the tool transform);
//! joints off the path are held at zero; `continuous` is a revolute without limits; origins
//! use URDF's `rpy` (`R = Rz(y) Ry(p) Rx(r)`); non-unit axes are normalised and a zero axis is
//! an error; a mimic joint on the path follows `offset + multiplier · leader` (its leader off the
//! path counts as zero) and off the path is ignored; floating, planar and spherical joints on
//! the path are errors. Limits are kept (revolute and prismatic with `lower < upper`).

use std::collections::{BTreeSet, HashMap};

use nalgebra::{Translation3, Unit, UnitQuaternion, Vector3};

use super::model::{JointType, Pose, UrdfJoint};
use super::tree::LinkTree;
use crate::kinematics::chain::{Chain, Dof, Joint, JointDrive, JointKind, JointLimits};
use crate::kinematics::{KinematicsError, Transform};
use crate::robots::RobotError;

/// A chain and how it sits in the URDF tree.
pub struct Extraction {
    /// The chain.
    pub chain: Chain,
    /// The base link's index.
    pub base: usize,
    /// URDF joint index → chain joint index, for the movable joints on the path.
    pub chain_joint: HashMap<usize, usize>,
}

fn finite3(v: &[f64; 3], joint: &str, what: &'static str) -> Result<Vector3<f64>, RobotError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::new(v[0], v[1], v[2]))
    } else {
        Err(RobotError::NonFinite { joint: joint.to_owned(), what })
    }
}

/// `parent_from_child` of a URDF `<origin xyz rpy>` (`joint` names it in errors).
pub fn pose_transform(pose: &Pose, joint: &str) -> Result<Transform, RobotError> {
    let xyz = finite3(&pose.xyz, joint, "origin xyz")?;
    let rpy = finite3(&pose.rpy, joint, "origin rpy")?;
    // URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z = Rz Ry Rx.
    let rotation = UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z);
    Ok(Transform::from_parts(Translation3::from(xyz), rotation))
}

fn kind_of(joint: &UrdfJoint) -> JointKind {
    if joint.joint_type == JointType::Prismatic { JointKind::Prismatic } else { JointKind::Revolute }
}

/// The chain from link `base` to link `tip` (indices in `tree`).
pub fn extract(tree: &LinkTree<'_>, base: usize, tip: usize) -> Result<Extraction, RobotError> {
    let model = tree.model();
    let path = tree.path(base, tip)?;

    // Degrees of freedom: movable, non-mimic joints on the path, in order.
    let mut dof_of_joint: HashMap<&str, usize> = HashMap::new();
    let mut dofs = Vec::new();
    for &j in &path {
        let joint = &model.joints[j];
        if matches!(joint.joint_type, JointType::Floating | JointType::Planar | JointType::Spherical) {
            return Err(RobotError::UnsupportedJoint { joint: joint.name.clone(), kind: joint.joint_type.name() });
        }
        if joint.joint_type.is_movable() && joint.mimic.is_none() {
            dof_of_joint.insert(joint.name.as_str(), dofs.len());
            let limits = joint
                .limit
                .filter(|l| {
                    joint.joint_type != JointType::Continuous
                        && l.lower.is_finite()
                        && l.upper.is_finite()
                        && l.lower < l.upper
                })
                .map(|l| JointLimits { lower: l.lower, upper: l.upper });
            dofs.push(Dof { name: joint.name.clone(), kind: kind_of(joint), limits });
        }
    }
    let by_name: HashMap<&str, &UrdfJoint> = model.joints.iter().map(|j| (j.name.as_str(), j)).collect();

    let mut joints = Vec::new();
    let mut chain_joint = HashMap::new();
    let mut pending = Transform::identity();
    for &j in &path {
        let joint = &model.joints[j];
        let joint_origin = pose_transform(&joint.origin, &joint.name)?;
        if !joint.joint_type.is_movable() {
            pending *= joint_origin;
            continue;
        }
        chain_joint.insert(j, joints.len());
        let axis = finite3(&joint.axis, &joint.name, "axis")?;
        let axis = Unit::try_new(axis, 0.0).ok_or_else(|| RobotError::ZeroAxis { joint: joint.name.clone() })?;
        let drive = drive_of(joint, &by_name, &dof_of_joint)?;
        joints.push(Joint {
            name: joint.name.clone(),
            kind: kind_of(joint),
            parent_from_joint: pending * joint_origin,
            axis,
            drive,
        });
        pending = Transform::identity();
    }
    let zero_dof = || RobotError::ZeroDofChain { base: tree.name(base).to_owned(), tip: tree.name(tip).to_owned() };
    if dofs.is_empty() {
        return Err(zero_dof());
    }
    let chain = Chain::new(model.name.clone(), joints, dofs, pending).map_err(|e| match e {
        KinematicsError::ZeroDof => zero_dof(),
        other => RobotError::Kinematics(other),
    })?;
    Ok(Extraction { chain, base, chain_joint })
}

/// The drive of a movable joint on the path: its own dof, or a mimic of a leader (following
/// mimic-of-mimic links; a leader off the path, or fixed, counts as zero).
fn drive_of(
    joint: &UrdfJoint,
    by_name: &HashMap<&str, &UrdfJoint>,
    dof_of_joint: &HashMap<&str, usize>,
) -> Result<JointDrive, RobotError> {
    let mut multiplier = 1.0;
    let mut offset = 0.0;
    let mut current = joint;
    let mut seen = BTreeSet::new();
    loop {
        if let Some(&dof) = dof_of_joint.get(current.name.as_str()) {
            return Ok(JointDrive { dof: Some(dof), multiplier, offset });
        }
        let Some(mimic) = &current.mimic else {
            // A leader off the path (or not movable) is held at zero.
            return Ok(JointDrive { dof: None, multiplier, offset });
        };
        if !seen.insert(current.name.as_str()) {
            return Err(RobotError::Mimic {
                joint: joint.name.clone(),
                reason: "the mimic joints form a cycle".to_owned(),
            });
        }
        let (m, o) = (mimic.multiplier, mimic.offset);
        if !(m.is_finite() && o.is_finite()) {
            return Err(RobotError::NonFinite { joint: current.name.clone(), what: "mimic multiplier or offset" });
        }
        // value = o + m · leader, composed with what we have so far.
        offset += multiplier * o;
        multiplier *= m;
        let Some(leader) = by_name.get(mimic.joint.as_str()) else {
            return Err(RobotError::Mimic {
                joint: joint.name.clone(),
                reason: format!("it follows joint '{}', which is not in the URDF", mimic.joint),
            });
        };
        if !leader.joint_type.is_movable() {
            return Ok(JointDrive { dof: None, multiplier, offset });
        }
        current = leader;
    }
}
