//! URDF robots: the file read as ROS reads it ([`xml`]), its link tree with the valid bases
//! and tips and the default chain ([`tree`]), the chain between two links ([`chain`]) and the
//! visuals attached to it ([`visuals`]).
//!
//! [`UrdfDocument`] is a URDF read once, with where its mesh files are (a folder on disk, an
//! upload, files fetched from the web); any chain of it can then be picked without reading it
//! again, which is what the app's base and tip pickers do.

pub mod chain;
pub mod model;
pub mod tree;
pub mod visuals;
pub mod xml;

use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::RobotError;
use super::files::FileSet;
use super::remote::RemoteUrdf;
use super::visual::Robot;
use crate::kinematics::Chain;
pub use model::UrdfModel;
pub use tree::{LinkTree, TOOL_FRAME_NAMES, TipChoice, TipInfo, TipPolicy};
pub use xml::UrdfParseError;

/// URDF files larger than this (64 MiB) are refused before reading.
pub const MAX_URDF_BYTES: u64 = 64 * 1024 * 1024;

/// URDF bytes as text: UTF-8 (with or without a byte-order mark), UTF-16 with a byte-order
/// mark, or Latin-1 when the XML declaration says so (with a note).
pub fn decode<'a>(bytes: &'a [u8], source: &Path) -> Result<(Cow<'a, str>, Option<String>), RobotError> {
    let not_text = || RobotError::NotText { path: source.to_owned() };
    if let Some(rest) = bytes.strip_prefix(b"\xEF\xBB\xBF") {
        return std::str::from_utf8(rest).map(|t| (Cow::Borrowed(t), None)).map_err(|_| not_text());
    }
    let utf16 = |big_endian: bool| -> Result<(Cow<'a, str>, Option<String>), RobotError> {
        let body = &bytes[2..];
        if !body.len().is_multiple_of(2) {
            return Err(not_text());
        }
        let units = body
            .chunks_exact(2)
            .map(|c| if big_endian { u16::from_be_bytes([c[0], c[1]]) } else { u16::from_le_bytes([c[0], c[1]]) });
        let text: String = char::decode_utf16(units).collect::<Result<_, _>>().map_err(|_| not_text())?;
        Ok((Cow::Owned(text), None))
    };
    if bytes.starts_with(&[0xFF, 0xFE]) {
        return utf16(false);
    }
    if bytes.starts_with(&[0xFE, 0xFF]) {
        return utf16(true);
    }
    if let Ok(text) = std::str::from_utf8(bytes) {
        return Ok((Cow::Borrowed(text), None));
    }
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(200)]).to_ascii_lowercase();
    let declared_latin = head.starts_with("<?xml")
        && ["iso-8859-1", "iso8859-1", "latin1", "latin-1", "windows-1252"].iter().any(|e| head.contains(e));
    if declared_latin {
        let text: String = bytes.iter().map(|&b| char::from(b)).collect();
        return Ok((Cow::Owned(text), Some("the file is Latin-1 text (read as declared)".to_owned())));
    }
    Err(not_text())
}

/// A robot's name when its `<robot>` has none: the file's name without `.urdf`.
fn fallback_name(source: &Path) -> String {
    let name = source.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let stem = name.strip_suffix(".urdf").or_else(|| name.strip_suffix(".urdf.xml")).unwrap_or(&name);
    if stem.is_empty() { "robot".to_owned() } else { stem.to_owned() }
}

/// Parses URDF `text` (named `source` in errors), refusing more than [`MAX_URDF_BYTES`].
pub fn parse(text: &str, source: &Path) -> Result<UrdfModel, RobotError> {
    if text.len() as u64 > MAX_URDF_BYTES {
        return Err(RobotError::TooLarge { path: source.to_owned(), size: text.len() as u64, limit: MAX_URDF_BYTES });
    }
    xml::parse(text, &fallback_name(source)).map_err(|e| RobotError::Parse { path: source.to_owned(), source: e })
}

/// Parses URDF bytes ([`decode`], then [`parse`]).
pub fn parse_bytes(bytes: &[u8], source: &Path) -> Result<UrdfModel, RobotError> {
    if bytes.len() as u64 > MAX_URDF_BYTES {
        return Err(RobotError::TooLarge { path: source.to_owned(), size: bytes.len() as u64, limit: MAX_URDF_BYTES });
    }
    let (text, note) = decode(bytes, source)?;
    let mut model = parse(&text, source)?;
    model.notes.extend(note);
    Ok(model)
}

/// Reads and parses a URDF file, refusing files over [`MAX_URDF_BYTES`] before reading them.
fn read_file(path: &Path) -> Result<UrdfModel, RobotError> {
    let io = |source| RobotError::Io { path: path.to_owned(), source };
    if is_xacro(path) {
        return Err(RobotError::Xacro { path: path.to_owned() });
    }
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_URDF_BYTES {
        return Err(RobotError::TooLarge { path: path.to_owned(), size, limit: MAX_URDF_BYTES });
    }
    parse_bytes(&std::fs::read(path).map_err(io)?, path)
}

/// Whether a path names a xacro source (`.xacro`, `.urdf.xacro`).
pub fn is_xacro(path: &Path) -> bool {
    path.to_string_lossy().to_ascii_lowercase().ends_with(".xacro")
}

/// Where the mesh files of a URDF are.
#[derive(Debug, Clone)]
pub enum UrdfFiles {
    /// On disk: looked up as ROS does from the URDF's folder `dir`, then by path tail among
    /// the files below `search_root` (the folder the user opened, or the URDF's package).
    Folder {
        /// The URDF's folder.
        dir: PathBuf,
        /// Where a reference that ROS's rule misses is searched.
        search_root: PathBuf,
    },
    /// In an upload.
    Upload {
        /// The upload.
        files: Arc<FileSet>,
        /// The URDF's path in it.
        urdf_path: String,
    },
    /// Fetched from the web ([`RemoteUrdf`]'s rule), as far as they have arrived.
    Remote {
        /// The fetched files (the URDF and the meshes so far).
        files: Arc<FileSet>,
        /// The URDF's URL and package overrides.
        remote: RemoteUrdf,
    },
}

/// Whether a pick builds the visuals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Visuals {
    Build,
    Skip,
}

/// A URDF read once: its model and where its files are.
#[derive(Debug, Clone)]
pub struct UrdfDocument {
    model: UrdfModel,
    files: UrdfFiles,
    source: PathBuf,
}

/// A chain picked from a URDF: the robot, its base and tip links, and the tied candidates the
/// default tip was chosen from (empty when it was not a choice).
#[derive(Debug, Clone)]
pub struct PickedChain {
    /// The chain and its visuals.
    pub robot: Robot,
    /// The base link.
    pub base: String,
    /// The tip link.
    pub tip: String,
    /// Tied leaves the default tip was chosen from.
    pub alternatives: Vec<String>,
}

impl UrdfDocument {
    /// Reads a URDF file; meshes are looked up from its folder as ROS does, then by path tail
    /// in its package (the folder above a `urdf/` or `robots/` folder, else its own folder).
    pub fn read_file(path: &Path) -> Result<Self, RobotError> {
        let dir = path.parent().map(Path::to_owned).unwrap_or_default();
        let package = match dir.file_name().and_then(|n| n.to_str()) {
            Some("urdf" | "robots") => dir.parent().map(Path::to_owned).unwrap_or_else(|| dir.clone()),
            _ => dir.clone(),
        };
        Self::read_file_within(path, &package)
    }

    /// Reads a URDF file found in the folder `search_root` that the user opened; meshes are
    /// looked up as ROS does, then by path tail among the folder's files.
    pub fn read_file_within(path: &Path, search_root: &Path) -> Result<Self, RobotError> {
        let model = read_file(path)?;
        let dir = path.parent().map(Path::to_owned).unwrap_or_default();
        Ok(Self {
            model,
            files: UrdfFiles::Folder { dir, search_root: search_root.to_owned() },
            source: path.to_owned(),
        })
    }

    /// Reads the URDF at `urdf_path` of an upload; meshes are looked up in the upload.
    pub fn from_upload(files: Arc<FileSet>, urdf_path: &str) -> Result<Self, RobotError> {
        let source = Path::new(files.name()).join(urdf_path);
        let bytes = files.get(urdf_path).ok_or_else(|| {
            RobotError::Files(super::files::FilesError::UnknownUrdf {
                name: files.name().to_owned(),
                asked: urdf_path.to_owned(),
                known: files.urdfs().join(", "),
            })
        })?;
        let model = parse_bytes(bytes, &source)?;
        Ok(Self { model, files: UrdfFiles::Upload { files, urdf_path: urdf_path.to_owned() }, source })
    }

    /// Reads URDF bytes fetched from `remote`'s URL; meshes are looked up in `files`, under
    /// [`RemoteUrdf::file_path`] of their URLs.
    pub fn from_remote(bytes: &[u8], remote: RemoteUrdf, files: Arc<FileSet>) -> Result<Self, RobotError> {
        let source = PathBuf::from(remote.url());
        let model = parse_bytes(bytes, &source)?;
        Ok(Self { model, files: UrdfFiles::Remote { files, remote }, source })
    }

    /// The same URDF with its files somewhere else (meshes that arrived later).
    pub fn with_files(&self, files: UrdfFiles) -> Self {
        Self { model: self.model.clone(), files, source: self.source.clone() }
    }

    /// What the file says.
    pub fn model(&self) -> &UrdfModel {
        &self.model
    }

    /// Where its files are.
    pub fn files(&self) -> &UrdfFiles {
        &self.files
    }

    /// The file's name in messages (a path, a path inside an upload, or a URL).
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The link tree.
    pub fn tree(&self) -> Result<LinkTree<'_>, RobotError> {
        LinkTree::new(&self.model)
    }

    /// The valid tips below link `base`, sorted by name.
    pub fn tips(&self, base: &str) -> Result<Vec<TipInfo>, RobotError> {
        let tree = self.tree()?;
        Ok(tree.tips(tree.link(base)?))
    }

    /// The links that have at least one valid tip below them, in file order.
    pub fn bases(&self) -> Result<Vec<String>, RobotError> {
        let tree = self.tree()?;
        Ok((0..self.model.links.len()).filter(|&l| !tree.tips(l).is_empty()).map(|l| tree.name(l).to_owned()).collect())
    }

    /// The chain from `base` to `tip` with its visuals. Without a base: the root
    /// ([`TipPolicy::Strict`]) or [`LinkTree::default_base`] ([`TipPolicy::Lenient`]); without
    /// a tip: [`LinkTree::default_tip`] under `policy`.
    pub fn pick(&self, base: Option<&str>, tip: Option<&str>, policy: TipPolicy) -> Result<PickedChain, RobotError> {
        self.pick_with(base, tip, policy, Visuals::Build)
    }

    /// [`UrdfDocument::pick`] without the visuals (for numbers only: no mesh is looked up).
    pub fn pick_chain(
        &self,
        base: Option<&str>,
        tip: Option<&str>,
        policy: TipPolicy,
    ) -> Result<PickedChain, RobotError> {
        self.pick_with(base, tip, policy, Visuals::Skip)
    }

    fn pick_with(
        &self,
        base: Option<&str>,
        tip: Option<&str>,
        policy: TipPolicy,
        visuals: Visuals,
    ) -> Result<PickedChain, RobotError> {
        let tree = self.tree()?;
        let base = match (base, policy) {
            (Some(b), _) => tree.link(b)?,
            (None, TipPolicy::Strict) => tree.link(tree.root())?,
            (None, TipPolicy::Lenient) => tree.default_base(),
        };
        let (tip, alternatives) = match tip {
            Some(t) => (tree.link(t)?, Vec::new()),
            None => {
                let choice = tree.default_tip(base, policy)?;
                (tree.link(&choice.tip)?, choice.alternatives)
            }
        };
        let extraction = chain::extract(&tree, base, tip)?;
        let picked = |robot| PickedChain {
            robot,
            base: tree.name(base).to_owned(),
            tip: tree.name(tip).to_owned(),
            alternatives,
        };
        if visuals == Visuals::Skip {
            let robot = Robot { chain: extraction.chain, visuals: None, notes: self.model.notes.clone() };
            return Ok(picked(robot));
        }
        let lookup = match &self.files {
            UrdfFiles::Folder { dir, search_root } => {
                visuals::MeshLookup::Folder { dir, search_root, listing: std::cell::OnceCell::new() }
            }
            UrdfFiles::Upload { files, urdf_path } => visuals::MeshLookup::Upload { files, urdf_path },
            UrdfFiles::Remote { files, remote } => visuals::MeshLookup::Remote { files, remote },
        };
        let shapes = visuals::visuals(&tree, &extraction, &lookup)?;
        Ok(picked(Robot { chain: extraction.chain, visuals: Some(shapes), notes: self.model.notes.clone() }))
    }

    /// Only the chain from `base` to `tip` (defaults as [`UrdfDocument::pick`] with
    /// [`TipPolicy::Strict`]).
    pub fn chain(&self, base: Option<&str>, tip: Option<&str>) -> Result<Chain, RobotError> {
        let tree = self.tree()?;
        let base = match base {
            Some(b) => tree.link(b)?,
            None => tree.link(tree.root())?,
        };
        let tip = match tip {
            Some(t) => tree.link(t)?,
            None => tree.link(&tree.default_tip(base, TipPolicy::Strict)?.tip)?,
        };
        Ok(chain::extract(&tree, base, tip)?.chain)
    }
}

/// Loads the chain from `base` to `tip` of the URDF file at `path`.
pub fn load_file(path: &Path, base: Option<&str>, tip: Option<&str>) -> Result<Chain, RobotError> {
    UrdfDocument::read_file(path)?.chain(base, tip)
}

/// Parses URDF `text` (named `source` in errors) and extracts the chain from `base` to `tip`.
pub fn chain_from_str(text: &str, source: &Path, base: Option<&str>, tip: Option<&str>) -> Result<Chain, RobotError> {
    let model = parse(text, source)?;
    let files = UrdfFiles::Folder { dir: PathBuf::new(), search_root: PathBuf::new() };
    UrdfDocument { model, files, source: source.to_owned() }.chain(base, tip)
}

/// Loads a URDF file with its visual geometry (meshes resolved against the file's folder).
pub fn load_robot_file(path: &Path, base: Option<&str>, tip: Option<&str>) -> Result<Robot, RobotError> {
    Ok(UrdfDocument::read_file(path)?.pick(base, tip, TipPolicy::Strict)?.robot)
}

/// Loads the main URDF of an upload ([`FileSet::main_urdf`]) with its visuals, meshes looked up
/// in the upload.
pub fn load_robot_from_files(files: Arc<FileSet>, base: Option<&str>, tip: Option<&str>) -> Result<Robot, RobotError> {
    let urdf_path = files.main_urdf()?.to_owned();
    Ok(UrdfDocument::from_upload(files, &urdf_path)?.pick(base, tip, TipPolicy::Strict)?.robot)
}
