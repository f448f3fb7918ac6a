//! URDF files (via `urdf-rs`) turned into a [`Chain`]: the path from a base link (default: the
//! root) to a tip link (default: the end of the longest movable chain).
//!
//! Rules: fixed joints are folded into the next joint's transform (or the tool transform);
//! joints off the path are held at zero; `continuous` is a revolute without limits; origins
//! use URDF's `rpy` (`R = Rz(y) Ry(p) Rx(r)`); non-unit axes are normalised and a zero axis is
//! an error; a mimic joint on the path follows `offset + multiplier · leader` (its leader off the
//! path counts as zero) and off the path is ignored; floating, planar and spherical joints on
//! the path are errors. Limits are kept (revolute and prismatic with `lower < upper`).

use std::collections::{BTreeSet, HashMap};
use std::path::Path;
use std::sync::Arc;

use nalgebra::{Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::JointType;

use super::RobotError;
use super::files::FileSet;
use super::visual::{Attachment, Geometry, LinkVisuals, MeshSource, Robot, RobotVisuals, Visual, resolve_mesh_path};
use crate::kinematics::chain::{Chain, Dof, Joint, JointDrive, JointKind, JointLimits};
use crate::kinematics::{KinematicsError, Transform};

/// URDF files larger than this (64 MiB) are refused before reading.
pub const MAX_URDF_BYTES: u64 = 64 * 1024 * 1024;

/// Reads and parses a URDF file, refusing files over [`MAX_URDF_BYTES`] before reading them.
fn read_file(path: &Path) -> Result<urdf_rs::Robot, RobotError> {
    let io = |source| RobotError::Io { path: path.to_owned(), source };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_URDF_BYTES {
        return Err(RobotError::TooLarge { path: path.to_owned(), size, limit: MAX_URDF_BYTES });
    }
    let text = std::fs::read_to_string(path).map_err(io)?;
    parse(&text, path)
}

/// Parses URDF `text` (named `source` in errors), refusing more than [`MAX_URDF_BYTES`].
fn parse(text: &str, source: &Path) -> Result<urdf_rs::Robot, RobotError> {
    if text.len() as u64 > MAX_URDF_BYTES {
        return Err(RobotError::TooLarge { path: source.to_owned(), size: text.len() as u64, limit: MAX_URDF_BYTES });
    }
    urdf_rs::read_from_string(text).map_err(|e| RobotError::Parse { path: source.to_owned(), source: e })
}

/// Loads the chain from `base` to `tip` of the URDF file at `path`.
pub fn load_file(path: &Path, base: Option<&str>, tip: Option<&str>) -> Result<Chain, RobotError> {
    chain_from_robot(&read_file(path)?, base, tip)
}

/// Parses URDF `text` (named `source` in errors) and extracts the chain from `base` to `tip`.
pub fn chain_from_str(text: &str, source: &Path, base: Option<&str>, tip: Option<&str>) -> Result<Chain, RobotError> {
    chain_from_robot(&parse(text, source)?, base, tip)
}

/// The link tree of a parsed URDF.
struct Tree<'a> {
    robot: &'a urdf_rs::Robot,
    /// Link name → index of the joint whose child it is.
    parent_joint: HashMap<&'a str, usize>,
    /// Link name → indices of joints whose parent it is.
    child_joints: HashMap<&'a str, Vec<usize>>,
}

fn is_movable(kind: &JointType) -> bool {
    matches!(kind, JointType::Revolute | JointType::Continuous | JointType::Prismatic)
}

fn list(names: impl IntoIterator<Item = String>, limit: usize) -> String {
    let names: Vec<String> = names.into_iter().collect();
    if names.len() > limit {
        format!("{}, … ({} in all)", names[..limit].join(", "), names.len())
    } else {
        names.join(", ")
    }
}

impl<'a> Tree<'a> {
    fn new(robot: &'a urdf_rs::Robot) -> Result<Self, RobotError> {
        let mut links = BTreeSet::new();
        for link in &robot.links {
            if !links.insert(link.name.as_str()) {
                return Err(RobotError::DuplicateName { kind: "link", name: link.name.clone() });
            }
        }
        let mut joint_names = BTreeSet::new();
        let mut parent_joint = HashMap::new();
        let mut child_joints: HashMap<&str, Vec<usize>> = HashMap::new();
        for (i, joint) in robot.joints.iter().enumerate() {
            if !joint_names.insert(joint.name.as_str()) {
                return Err(RobotError::DuplicateName { kind: "joint", name: joint.name.clone() });
            }
            for link in [&joint.parent.link, &joint.child.link] {
                if !links.contains(link.as_str()) {
                    return Err(RobotError::MissingLink { joint: joint.name.clone(), link: link.clone() });
                }
            }
            if parent_joint.insert(joint.child.link.as_str(), i).is_some() {
                return Err(RobotError::MultipleParents { link: joint.child.link.clone() });
            }
            child_joints.entry(joint.parent.link.as_str()).or_default().push(i);
        }
        let roots: Vec<String> = robot
            .links
            .iter()
            .filter(|l| !parent_joint.contains_key(l.name.as_str()))
            .map(|l| l.name.clone())
            .collect();
        if roots.len() != 1 {
            let listed = if roots.is_empty() { String::new() } else { format!(": {}", list(roots.clone(), 10)) };
            return Err(RobotError::Roots { count: roots.len(), roots: listed });
        }
        Ok(Self { robot, parent_joint, child_joints })
    }

    fn root(&self) -> &'a str {
        self.robot.links.iter().map(|l| l.name.as_str()).find(|l| !self.parent_joint.contains_key(l)).unwrap_or("")
    }

    fn check_link(&self, link: &str) -> Result<(), RobotError> {
        if self.robot.links.iter().any(|l| l.name == link) {
            Ok(())
        } else {
            Err(RobotError::UnknownLink {
                link: link.to_owned(),
                known: list(self.robot.links.iter().map(|l| l.name.clone()), 12),
            })
        }
    }

    /// The default tip: the unique leaf below `base` with the most movable joints on its path.
    fn default_tip(&self, base: &'a str) -> Result<&'a str, RobotError> {
        let mut best = 0usize;
        let mut candidates: Vec<&str> = Vec::new();
        let mut stack = vec![(base, 0usize)];
        while let Some((link, count)) = stack.pop() {
            let children = self.child_joints.get(link).map(Vec::as_slice).unwrap_or(&[]);
            if children.is_empty() {
                if count > best {
                    best = count;
                    candidates.clear();
                }
                if count == best {
                    candidates.push(link);
                }
            }
            for &j in children {
                let joint = &self.robot.joints[j];
                stack.push((joint.child.link.as_str(), count + usize::from(is_movable(&joint.joint_type))));
            }
        }
        match candidates.as_slice() {
            [one] => Ok(one),
            _ => {
                let mut names: Vec<String> = candidates.iter().map(|s| (*s).to_owned()).collect();
                names.sort();
                Err(RobotError::AmbiguousTip { base: base.to_owned(), count: best, candidates: list(names, 12) })
            }
        }
    }

    /// Joint indices from `base` down to `tip`.
    fn path(&self, base: &str, tip: &str) -> Result<Vec<usize>, RobotError> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(&j) = self.parent_joint.get(link) else {
                return Err(RobotError::NotBelow { base: base.to_owned(), tip: tip.to_owned() });
            };
            path.push(j);
            link = self.robot.joints[j].parent.link.as_str();
        }
        path.reverse();
        Ok(path)
    }
}

fn finite3(v: &[f64; 3], joint: &str, what: &'static str) -> Result<Vector3<f64>, RobotError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::new(v[0], v[1], v[2]))
    } else {
        Err(RobotError::NonFinite { joint: joint.to_owned(), what })
    }
}

/// `parent_from_joint` of a URDF `<origin xyz rpy>`.
fn origin(joint: &urdf_rs::Joint) -> Result<Transform, RobotError> {
    let xyz = finite3(&joint.origin.xyz.0, &joint.name, "origin xyz")?;
    let rpy = finite3(&joint.origin.rpy.0, &joint.name, "origin rpy")?;
    // URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z = Rz Ry Rx.
    let rotation = UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z);
    Ok(Transform::from_parts(Translation3::from(xyz), rotation))
}

/// Builds the chain from `base` (default: root) to `tip` (default: see [`Tree::default_tip`]).
pub fn chain_from_robot(robot: &urdf_rs::Robot, base: Option<&str>, tip: Option<&str>) -> Result<Chain, RobotError> {
    Ok(extract(robot, base, tip)?.chain)
}

/// A chain and how it sits in the URDF tree.
struct Extraction<'a> {
    chain: Chain,
    tree: Tree<'a>,
    base: String,
    /// URDF joint index → chain joint index, for the movable joints on the path.
    chain_joint: HashMap<usize, usize>,
}

fn extract<'a>(robot: &'a urdf_rs::Robot, base: Option<&str>, tip: Option<&str>) -> Result<Extraction<'a>, RobotError> {
    let tree = Tree::new(robot)?;
    let base = match base {
        Some(b) => {
            tree.check_link(b)?;
            robot.links.iter().map(|l| l.name.as_str()).find(|l| *l == b).unwrap_or(b)
        }
        None => tree.root(),
    };
    let tip = match tip {
        Some(t) => {
            tree.check_link(t)?;
            t
        }
        None => tree.default_tip(base)?,
    };
    let path = tree.path(base, tip)?;

    // Degrees of freedom: movable, non-mimic joints on the path, in order.
    let mut dof_of_joint: HashMap<&str, usize> = HashMap::new();
    let mut dofs = Vec::new();
    for &j in &path {
        let joint = &robot.joints[j];
        match joint.joint_type {
            JointType::Floating => {
                return Err(RobotError::UnsupportedJoint { joint: joint.name.clone(), kind: "floating" });
            }
            JointType::Planar => {
                return Err(RobotError::UnsupportedJoint { joint: joint.name.clone(), kind: "planar" });
            }
            JointType::Spherical => {
                return Err(RobotError::UnsupportedJoint { joint: joint.name.clone(), kind: "spherical" });
            }
            _ => {}
        }
        if is_movable(&joint.joint_type) && joint.mimic.is_none() {
            dof_of_joint.insert(joint.name.as_str(), dofs.len());
            let kind =
                if joint.joint_type == JointType::Prismatic { JointKind::Prismatic } else { JointKind::Revolute };
            let limits = (joint.joint_type != JointType::Continuous
                && joint.limit.lower.is_finite()
                && joint.limit.upper.is_finite()
                && joint.limit.lower < joint.limit.upper)
                .then_some(JointLimits { lower: joint.limit.lower, upper: joint.limit.upper });
            dofs.push(Dof { name: joint.name.clone(), kind, limits });
        }
    }
    let by_name: HashMap<&str, &urdf_rs::Joint> = robot.joints.iter().map(|j| (j.name.as_str(), j)).collect();

    let mut joints = Vec::new();
    let mut chain_joint = HashMap::new();
    let mut pending = Transform::identity();
    for &j in &path {
        let joint = &robot.joints[j];
        let joint_origin = origin(joint)?;
        if !is_movable(&joint.joint_type) {
            pending *= joint_origin;
            continue;
        }
        chain_joint.insert(j, joints.len());
        let axis = finite3(&joint.axis.xyz.0, &joint.name, "axis")?;
        let axis = Unit::try_new(axis, 0.0).ok_or_else(|| RobotError::ZeroAxis { joint: joint.name.clone() })?;
        let drive = drive_of(joint, &by_name, &dof_of_joint)?;
        let kind = if joint.joint_type == JointType::Prismatic { JointKind::Prismatic } else { JointKind::Revolute };
        joints.push(Joint { name: joint.name.clone(), kind, parent_from_joint: pending * joint_origin, axis, drive });
        pending = Transform::identity();
    }
    if dofs.is_empty() {
        return Err(RobotError::ZeroDofChain { base: base.to_owned(), tip: tip.to_owned() });
    }
    let chain = Chain::new(robot.name.clone(), joints, dofs, pending).map_err(|e| match e {
        KinematicsError::ZeroDof => RobotError::ZeroDofChain { base: base.to_owned(), tip: tip.to_owned() },
        other => RobotError::Kinematics(other),
    })?;
    Ok(Extraction { chain, base: base.to_owned(), tree, chain_joint })
}

/// Loads a URDF file with its visual geometry (meshes resolved against the file's folder).
pub fn load_robot_file(path: &Path, base: Option<&str>, tip: Option<&str>) -> Result<Robot, RobotError> {
    let robot = read_file(path)?;
    let extraction = extract(&robot, base, tip)?;
    let dir = path.parent().map(Path::to_owned).unwrap_or_default();
    let visuals = visuals(&robot, &extraction, &MeshLookup::Folder(&dir))?;
    Ok(Robot { chain: extraction.chain, visuals: Some(visuals) })
}

/// Loads the main URDF of an upload ([`FileSet::main_urdf`]) with its visuals, meshes looked up
/// in the upload.
pub fn load_robot_from_files(files: Arc<FileSet>, base: Option<&str>, tip: Option<&str>) -> Result<Robot, RobotError> {
    let urdf_path = files.main_urdf()?.to_owned();
    let source = Path::new(files.name()).join(&urdf_path);
    let bytes = files.get(&urdf_path).unwrap_or_default();
    let text = std::str::from_utf8(bytes).map_err(|_| RobotError::NotText { path: source.clone() })?;
    let robot = parse(text, &source)?;
    let extraction = extract(&robot, base, tip)?;
    let visuals = visuals(&robot, &extraction, &MeshLookup::Upload { files: &files, urdf_path: &urdf_path })?;
    Ok(Robot { chain: extraction.chain, visuals: Some(visuals) })
}

/// Where mesh references of a URDF are looked up.
enum MeshLookup<'a> {
    /// On disk, relative to the URDF's folder.
    Folder(&'a Path),
    /// In an upload, relative to the URDF's path in it.
    Upload { files: &'a Arc<FileSet>, urdf_path: &'a str },
}

impl MeshLookup<'_> {
    fn resolve(&self, uri: &str) -> Option<MeshSource> {
        match self {
            MeshLookup::Folder(dir) => resolve_mesh_path(uri, dir).map(MeshSource::File),
            MeshLookup::Upload { files, urdf_path } => {
                files.resolve(uri, urdf_path).map(|path| MeshSource::Memory { files: Arc::clone(files), path })
            }
        }
    }
}

fn geometry(g: &urdf_rs::Geometry, lookup: &MeshLookup<'_>, missing: &mut Vec<String>) -> Geometry {
    match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
        urdf_rs::Geometry::Cylinder { radius, length } | urdf_rs::Geometry::Capsule { radius, length } => {
            Geometry::Cylinder { radius: *radius, length: *length }
        }
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let source = lookup.resolve(filename);
            if source.is_none() && !missing.contains(filename) {
                missing.push(filename.clone());
            }
            Geometry::Mesh { uri: filename.clone(), source, scale: scale.map(|s| s.0).unwrap_or([1.0; 3]) }
        }
    }
}

/// Every link's visuals and attachment: links move with the chain joint above them, joints off
/// the chain are held at zero, links above the base hang from it by the inverse path.
fn visuals(
    robot: &urdf_rs::Robot,
    extraction: &Extraction<'_>,
    lookup: &MeshLookup<'_>,
) -> Result<RobotVisuals, RobotError> {
    let tree = &extraction.tree;
    let named_colors: HashMap<&str, [f64; 4]> =
        robot.materials.iter().filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), c.rgba.0))).collect();
    // base_from_root with every joint between them at zero.
    let mut root_from_base = Transform::identity();
    for j in tree.path(tree.root(), &extraction.base)? {
        root_from_base *= origin(&robot.joints[j])?;
    }
    let mut attach: HashMap<&str, (Attachment, Transform)> = HashMap::new();
    let mut stack = vec![(tree.root(), Attachment::Base, root_from_base.inverse())];
    while let Some((link, frame, offset)) = stack.pop() {
        attach.insert(link, (frame, offset));
        for &j in tree.child_joints.get(link).map(Vec::as_slice).unwrap_or(&[]) {
            let joint = &robot.joints[j];
            let child = joint.child.link.as_str();
            match extraction.chain_joint.get(&j) {
                Some(&i) => stack.push((child, Attachment::Joint(i), Transform::identity())),
                None => stack.push((child, frame, offset * origin(joint)?)),
            }
        }
    }
    let mut missing = Vec::new();
    let mut links = Vec::new();
    for link in &robot.links {
        if link.visual.is_empty() {
            continue;
        }
        let Some(&(attachment, frame_from_link)) = attach.get(link.name.as_str()) else { continue };
        let mut shapes = Vec::new();
        for visual in &link.visual {
            let xyz = visual.origin.xyz.0;
            let rpy = visual.origin.rpy.0;
            if !xyz.iter().chain(rpy.iter()).all(|x| x.is_finite()) {
                return Err(RobotError::NonFinite { joint: link.name.clone(), what: "visual origin" });
            }
            let color = visual.material.as_ref().and_then(|m| {
                m.color.as_ref().map(|c| c.rgba.0).or_else(|| named_colors.get(m.name.as_str()).copied())
            });
            shapes.push(Visual {
                link_from_visual: Transform::from_parts(
                    Translation3::new(xyz[0], xyz[1], xyz[2]),
                    UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                ),
                geometry: geometry(&visual.geometry, lookup, &mut missing),
                color,
            });
        }
        links.push(LinkVisuals { link: link.name.clone(), attachment, frame_from_link, visuals: shapes });
    }
    Ok(RobotVisuals { links, missing_meshes: missing })
}

/// The drive of a movable joint on the path: its own dof, or a mimic of a leader (following
/// mimic-of-mimic links; a leader off the path, or fixed, counts as zero).
fn drive_of(
    joint: &urdf_rs::Joint,
    by_name: &HashMap<&str, &urdf_rs::Joint>,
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
        let m = mimic.multiplier.unwrap_or(1.0);
        let o = mimic.offset.unwrap_or(0.0);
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
        if !is_movable(&leader.joint_type) {
            return Ok(JointDrive { dof: None, multiplier, offset });
        }
        current = leader;
    }
}
