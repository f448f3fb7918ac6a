//! What a robot looks like, independent of any GPU: URDF `<visual>` geometry attached to the
//! chain's frames, with mesh paths resolved as ROS does (`package://NAME/…` against the URDF's
//! folder and its ancestors, relative paths against the URDF's folder).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::files::FileSet;

use crate::kinematics::{Chain, Transform};

/// A robot: its kinematic chain and, for URDF robots, its visual geometry.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The chain every Jacobian is computed on.
    pub chain: Chain,
    /// URDF visuals (`None`: draw generated geometry from the chain).
    pub visuals: Option<RobotVisuals>,
    /// What was tolerated or chosen while loading it (one line each; the command line prints
    /// them as warnings, the app as a notice).
    pub notes: Vec<String>,
}

impl Robot {
    /// A robot drawn from its chain alone (no URDF visuals, no notes).
    pub fn new(chain: Chain) -> Self {
        Self { chain, visuals: None, notes: Vec::new() }
    }
}

/// A visual shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box with full side lengths (metres), centred on its origin.
    Box {
        /// Side lengths.
        size: [f64; 3],
    },
    /// A cylinder along z, centred on its origin.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A mesh file.
    Mesh {
        /// The filename as written in the URDF.
        uri: String,
        /// Where the file was found, if it was.
        source: Option<MeshSource>,
        /// Per-axis scale.
        scale: [f64; 3],
    },
}

/// Where a mesh file's bytes are.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshSource {
    /// A file on disk.
    File(PathBuf),
    /// A file of an uploaded [`FileSet`].
    Memory {
        /// The upload.
        files: Arc<FileSet>,
        /// The path inside it.
        path: String,
    },
}

impl MeshSource {
    /// The path, for messages and for the file type (by extension).
    pub fn path(&self) -> &Path {
        match self {
            MeshSource::File(p) => p,
            MeshSource::Memory { path, .. } => Path::new(path),
        }
    }
}

/// One `<visual>` of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    /// `link_from_visual` (the visual's `<origin>`).
    pub link_from_visual: Transform,
    /// The shape.
    pub geometry: Geometry,
    /// Linear RGBA from the material, if any.
    pub color: Option<[f64; 4]>,
}

/// Which chain frame a link moves with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attachment {
    /// The base frame.
    Base,
    /// The moved frame of chain joint `i` (its child link's frame).
    Joint(usize),
}

/// The visuals of one link and where the link sits.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkVisuals {
    /// The link's name.
    pub link: String,
    /// The frame it moves with.
    pub attachment: Attachment,
    /// `frame_from_link`: fixed transform from that frame to the link frame.
    pub frame_from_link: Transform,
    /// Its shapes.
    pub visuals: Vec<Visual>,
}

/// All visuals of a URDF robot.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RobotVisuals {
    /// Links with at least one visual.
    pub links: Vec<LinkVisuals>,
    /// Mesh files named in the URDF that were not found (the renderer draws a primitive instead).
    pub missing_meshes: Vec<String>,
}

impl RobotVisuals {
    /// The id of the upload ([`FileSet::id`]) the meshes come from, if they come from one.
    pub fn upload_id(&self) -> Option<u64> {
        self.links.iter().flat_map(|l| &l.visuals).find_map(|v| match &v.geometry {
            Geometry::Mesh { source: Some(MeshSource::Memory { files, .. }), .. } => Some(files.id()),
            _ => None,
        })
    }
}

/// [`resolve_mesh_path`], then, for a reference that names no file there, the file below
/// `search_root` whose path ends with the longest tail of the reference that only one file
/// ends with ([`super::files::by_tail`], as for uploads): a description folder whose URDF
/// names its meshes by another package's path (`package://example-robot-data/robots/…`)
/// still finds them. The folder is listed once, on the first miss.
pub fn resolve_mesh_path_within(
    uri: &str,
    urdf_dir: &Path,
    search_root: &Path,
    listing: &std::cell::OnceCell<Vec<(PathBuf, String)>>,
) -> Option<PathBuf> {
    if let Some(found) = resolve_mesh_path(uri, urdf_dir) {
        return Some(found);
    }
    let files = listing.get_or_init(|| super::files::robot_files_in(search_root).unwrap_or_default());
    let names: Vec<&str> = files.iter().map(|(_, n)| n.as_str()).collect();
    let (reference, package) = match uri.strip_prefix("package://") {
        Some(rest) => {
            let (package, inner) = rest.split_once('/')?;
            (inner, Some(package))
        }
        None => (uri.strip_prefix("file://").unwrap_or(uri), None),
    };
    let name = super::files::by_tail(&names, reference, package)?;
    files.iter().find(|(_, n)| n == name).map(|(p, _)| p.clone())
}

/// Resolves a URDF mesh `uri` for a URDF in folder `urdf_dir`: `package://NAME/rest` is looked
/// up as `DIR/NAME/rest` (or `DIR/rest` when DIR itself is named NAME) for DIR the URDF's folder
/// and each of its ancestors; `file://` paths and plain paths are taken as they are, relative
/// ones against the URDF's folder.
pub fn resolve_mesh_path(uri: &str, urdf_dir: &Path) -> Option<PathBuf> {
    if let Some(rest) = uri.strip_prefix("package://") {
        let (package, inner) = rest.split_once('/')?;
        for dir in urdf_dir.ancestors() {
            let candidate = dir.join(package).join(inner);
            if candidate.is_file() {
                return Some(candidate);
            }
            if dir.file_name().is_some_and(|n| n == package) && dir.join(inner).is_file() {
                return Some(dir.join(inner));
            }
        }
        return None;
    }
    let plain = uri.strip_prefix("file://").unwrap_or(uri);
    let path = Path::new(plain);
    let candidate = if path.is_absolute() { path.to_owned() } else { urdf_dir.join(path) };
    candidate.is_file().then_some(candidate)
}
