//! A URDF's `<visual>`s attached to the frames of an extracted chain, with mesh files looked up
//! on disk, in an upload, or among files fetched from the web.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use nalgebra::{Translation3, UnitQuaternion};

use super::chain::{Extraction, pose_transform};
use super::model::UrdfGeometry;
use super::tree::LinkTree;
use crate::kinematics::Transform;
use crate::robots::RobotError;
use crate::robots::files::FileSet;
use crate::robots::remote::RemoteUrdf;
use crate::robots::visual::{
    Attachment, Geometry, LinkVisuals, MeshSource, RobotVisuals, Visual, resolve_mesh_path_within,
};

/// Where mesh references of a URDF are looked up.
pub enum MeshLookup<'a> {
    /// On disk, as ROS does from the URDF's folder, then by path tail below a search root
    /// ([`resolve_mesh_path_within`]).
    Folder {
        /// The URDF's folder.
        dir: &'a Path,
        /// The folder searched when ROS's rule finds nothing.
        search_root: &'a Path,
        /// Its robot files, listed on the first miss.
        listing: std::cell::OnceCell<Vec<(std::path::PathBuf, String)>>,
    },
    /// In an upload, relative to the URDF's path in it.
    Upload {
        /// The upload.
        files: &'a Arc<FileSet>,
        /// The URDF's path in it.
        urdf_path: &'a str,
    },
    /// Among files fetched from the web, stored under their URLs' paths
    /// ([`RemoteUrdf::file_path`]).
    Remote {
        /// The fetched files.
        files: &'a Arc<FileSet>,
        /// How references become URLs.
        remote: &'a RemoteUrdf,
    },
}

impl MeshLookup<'_> {
    fn resolve(&self, uri: &str) -> Option<MeshSource> {
        match self {
            MeshLookup::Folder { dir, search_root, listing } => {
                resolve_mesh_path_within(uri, dir, search_root, listing).map(MeshSource::File)
            }
            MeshLookup::Upload { files, urdf_path } => {
                files.resolve(uri, urdf_path).map(|path| MeshSource::Memory { files: Arc::clone(files), path })
            }
            MeshLookup::Remote { files, remote } => {
                let path = RemoteUrdf::file_path(&remote.mesh_url(uri)?);
                files.get(&path).is_some().then(|| MeshSource::Memory { files: Arc::clone(files), path })
            }
        }
    }
}

fn geometry(g: &UrdfGeometry, lookup: &MeshLookup<'_>, missing: &mut Vec<String>) -> Geometry {
    match g {
        UrdfGeometry::Box { size } => Geometry::Box { size: *size },
        UrdfGeometry::Cylinder { radius, length } | UrdfGeometry::Capsule { radius, length } => {
            Geometry::Cylinder { radius: *radius, length: *length }
        }
        UrdfGeometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        UrdfGeometry::Mesh { filename, scale } => {
            let source = lookup.resolve(filename);
            if source.is_none() && !missing.contains(filename) {
                missing.push(filename.clone());
            }
            Geometry::Mesh { uri: filename.clone(), source, scale: *scale }
        }
    }
}

/// Every link's visuals and attachment: links move with the chain joint above them, joints off
/// the chain are held at zero, links above the base hang from it by the inverse path.
pub fn visuals(
    tree: &LinkTree<'_>,
    extraction: &Extraction,
    lookup: &MeshLookup<'_>,
) -> Result<RobotVisuals, RobotError> {
    let model = tree.model();
    let root = tree.link(tree.root())?;
    // root_from_base with every joint between them at zero.
    let mut root_from_base = Transform::identity();
    for j in tree.path(root, extraction.base)? {
        root_from_base *= pose_transform(&model.joints[j].origin, &model.joints[j].name)?;
    }
    let mut attach: HashMap<usize, (Attachment, Transform)> = HashMap::new();
    let mut stack = vec![(root, Attachment::Base, root_from_base.inverse())];
    while let Some((link, frame, offset)) = stack.pop() {
        attach.insert(link, (frame, offset));
        for &j in tree.child_joints(link) {
            let joint = &model.joints[j];
            let child = tree.link(&joint.child)?;
            match extraction.chain_joint.get(&j) {
                Some(&i) => stack.push((child, Attachment::Joint(i), Transform::identity())),
                None => stack.push((child, frame, offset * pose_transform(&joint.origin, &joint.name)?)),
            }
        }
    }
    let mut missing = Vec::new();
    let mut links = Vec::new();
    for (index, link) in model.links.iter().enumerate() {
        if link.visuals.is_empty() {
            continue;
        }
        let Some(&(attachment, frame_from_link)) = attach.get(&index) else { continue };
        let mut shapes = Vec::new();
        for visual in &link.visuals {
            let (xyz, rpy) = (visual.origin.xyz, visual.origin.rpy);
            if !xyz.iter().chain(rpy.iter()).all(|x| x.is_finite()) {
                return Err(RobotError::NonFiniteVisual { link: link.name.clone() });
            }
            let color = visual
                .material
                .as_ref()
                .and_then(|m| m.color.or_else(|| model.materials.get(m.name.as_str()).copied()));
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
