//! The URDF model as [`super::xml`] reads it: links with their visuals, joints with their
//! origins, axes, limits and mimic rules, and the robot's materials, in the file's own terms
//! (no chain yet: `super::tree` and `super::chain` give it meaning).

use std::collections::HashMap;

/// `<origin xyz rpy>`: metres, and fixed-axis roll, pitch, yaw in radians (`R = Rz Ry Rx`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Translation.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw.
    pub rpy: [f64; 3],
}

/// The type of a URDF joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointType {
    /// Rotation within limits.
    Revolute,
    /// Rotation without limits.
    Continuous,
    /// Translation within limits.
    Prismatic,
    /// No motion.
    Fixed,
    /// Six degrees of freedom.
    Floating,
    /// Motion in a plane.
    Planar,
    /// A ball joint (not in urdfdom; some files use it).
    Spherical,
}

impl JointType {
    /// Whether the joint has exactly one degree of freedom (a chain joint).
    pub fn is_movable(self) -> bool {
        matches!(self, JointType::Revolute | JointType::Continuous | JointType::Prismatic)
    }

    /// The URDF name.
    pub fn name(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
            JointType::Floating => "floating",
            JointType::Planar => "planar",
            JointType::Spherical => "spherical",
        }
    }
}

/// `<limit lower upper>` (effort and velocity are not needed here).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// Lower bound (URDF default 0).
    pub lower: f64,
    /// Upper bound (URDF default 0).
    pub upper: f64,
}

/// `<mimic joint multiplier offset>`: `value = offset + multiplier · leader`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// The leader joint.
    pub joint: String,
    /// Default 1.
    pub multiplier: f64,
    /// Default 0.
    pub offset: f64,
}

/// One `<joint>`.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfJoint {
    /// Its name.
    pub name: String,
    /// Its type.
    pub joint_type: JointType,
    /// The parent link.
    pub parent: String,
    /// The child link.
    pub child: String,
    /// `parent_from_joint` at joint value zero.
    pub origin: Pose,
    /// The axis in the joint frame (URDF default `1 0 0`; not normalised here).
    pub axis: [f64; 3],
    /// `<limit>`, if given.
    pub limit: Option<Limit>,
    /// `<mimic>`, if given.
    pub mimic: Option<Mimic>,
    /// The line of the `<joint>` element.
    pub line: u32,
}

/// A `<visual>` shape.
#[derive(Debug, Clone, PartialEq)]
pub enum UrdfGeometry {
    /// `<box size>`.
    Box {
        /// Full side lengths.
        size: [f64; 3],
    },
    /// `<cylinder radius length>`.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// `<capsule radius length>` (drawn as a cylinder).
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the straight part.
        length: f64,
    },
    /// `<sphere radius>`.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// `<mesh filename scale>`.
    Mesh {
        /// As written.
        filename: String,
        /// Per-axis scale (default 1).
        scale: [f64; 3],
    },
}

/// One `<visual>`.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfVisual {
    /// `link_from_visual`.
    pub origin: Pose,
    /// The shape.
    pub geometry: UrdfGeometry,
    /// The material's own colour, or the name of a top-level material to take it from.
    pub material: Option<MaterialRef>,
}

/// A visual's `<material>`.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialRef {
    /// Its name (looked up among the top-level materials when it has no colour).
    pub name: String,
    /// `<color rgba>`, if given and readable.
    pub color: Option<[f64; 4]>,
}

/// One `<link>`.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfLink {
    /// Its name.
    pub name: String,
    /// Its visuals (unreadable ones are skipped with a note).
    pub visuals: Vec<UrdfVisual>,
}

/// What a URDF says about a robot.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfModel {
    /// `<robot name>` (or a name given by the caller when the file has none).
    pub name: String,
    /// Links in file order.
    pub links: Vec<UrdfLink>,
    /// Joints in file order.
    pub joints: Vec<UrdfJoint>,
    /// Colours of the top-level `<material>`s, by name.
    pub materials: HashMap<String, [f64; 4]>,
    /// Oddities tolerated while reading (one line each, with the line number).
    pub notes: Vec<String>,
}
