//! Robot models: the built-ins (DH tables and PoE screws) and URDF files, each turned into the
//! one [`Chain`] model of `crate::kinematics`. No GPU or UI code here.

pub mod builtin;
pub mod dh;
pub mod files;
pub mod urdf;
pub mod visual;

use std::path::PathBuf;

use crate::kinematics::{Chain, KinematicsError};
pub use visual::Robot;

/// Everything that can go wrong while choosing or loading a robot.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The name is neither a built-in robot nor an existing `.urdf` file.
    #[error("unknown robot '{name}': not a built-in ({known}) and not a readable .urdf file")]
    UnknownRobot {
        /// What was asked for.
        name: String,
        /// Built-in names.
        known: String,
    },
    /// A `--param` name the robot does not have.
    #[error("robot '{robot}' has no parameter '{name}' (parameters: {known})")]
    UnknownParameter {
        /// The robot.
        robot: String,
        /// The name given.
        name: String,
        /// Its parameters.
        known: String,
    },
    /// A `--param` value outside the parameter's range.
    #[error("parameter {name} = {value} of robot '{robot}' is outside its range [{min}, {max}]")]
    ParameterOutOfRange {
        /// The robot.
        robot: String,
        /// The parameter.
        name: String,
        /// The value given.
        value: f64,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// `--param` given for a URDF robot.
    #[error("--param applies to built-in robots only; edit the URDF '{path}' instead")]
    ParamsOnUrdf {
        /// The URDF path.
        path: PathBuf,
    },
    /// `--base`/`--tip` given for a built-in robot.
    #[error("--base/--tip apply to URDF robots only; '{robot}' is a built-in chain")]
    LinksOnBuiltin {
        /// The robot.
        robot: String,
    },
    /// The URDF file could not be read.
    #[error("cannot read URDF '{path}': {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The URDF file is larger than [`urdf::MAX_URDF_BYTES`].
    #[error("URDF '{path}' is {size} bytes, more than the limit of {limit} bytes")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// The uploaded URDF is not UTF-8 text.
    #[error("URDF '{path}' is not UTF-8 text")]
    NotText {
        /// The file.
        path: PathBuf,
    },
    /// An upload could not be read.
    #[error(transparent)]
    Files(#[from] files::FilesError),
    /// The URDF text is not valid URDF/XML.
    #[error("cannot parse URDF '{path}': {source}")]
    Parse {
        /// The file (or `<string>`).
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: urdf_rs::UrdfError,
    },
    /// Two links or two joints share a name.
    #[error("the URDF has two {kind}s named '{name}'")]
    DuplicateName {
        /// `link` or `joint`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A joint names a parent or child link that does not exist.
    #[error("joint '{joint}' refers to link '{link}', which is not in the URDF")]
    MissingLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// A link is the child of two joints (the URDF is not a tree).
    #[error("link '{link}' is the child of more than one joint; a URDF must be a tree")]
    MultipleParents {
        /// The link.
        link: String,
    },
    /// The URDF has no links, or no root link (a cycle), or several roots.
    #[error("the URDF must have exactly one root link, found {count}{roots}")]
    Roots {
        /// How many roots.
        count: usize,
        /// `: a, b` listing them, or empty.
        roots: String,
    },
    /// A link asked for with `--base`/`--tip` is not in the URDF.
    #[error("no link '{link}' in the URDF (links: {known})")]
    UnknownLink {
        /// The link asked for.
        link: String,
        /// Some of the links that exist.
        known: String,
    },
    /// `--tip` is not below `--base` in the tree.
    #[error("link '{tip}' is not a descendant of link '{base}'; pick a --tip below --base")]
    NotBelow {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// The default tip is ambiguous.
    #[error(
        "several links end a longest movable chain from '{base}' ({count} movable joints): {candidates}; choose one with --tip"
    )]
    AmbiguousTip {
        /// The base link.
        base: String,
        /// Number of movable joints on each.
        count: usize,
        /// The candidate links.
        candidates: String,
    },
    /// The chain from base to tip has no movable joint.
    #[error("the chain from '{base}' to '{tip}' has no movable joints (0 degrees of freedom)")]
    ZeroDofChain {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// A floating, planar or spherical joint on the chain.
    #[error(
        "joint '{joint}' on the chain is {kind}; only revolute, continuous, prismatic and fixed joints are supported on a serial chain"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: &'static str,
    },
    /// A movable joint with a zero axis.
    #[error("joint '{joint}' has a zero-length axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A non-finite number in the URDF.
    #[error("joint '{joint}': {what} is not a finite number")]
    NonFinite {
        /// The joint.
        joint: String,
        /// Which quantity.
        what: &'static str,
    },
    /// A mimic joint that follows a joint that does not exist, or a mimic cycle.
    #[error("mimic joint '{joint}': {reason}")]
    Mimic {
        /// The mimic joint.
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// The chain itself is invalid.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// Loads a robot: `spec` is a built-in name, a path to a `.urdf` file, or a folder or `.zip`
/// holding a URDF and its meshes (the `.urdf` nearest the top is used). `params` are
/// built-in parameter overrides; `base`/`tip` pick links of a URDF.
pub fn load(spec: &str, params: &[(String, f64)], base: Option<&str>, tip: Option<&str>) -> Result<Chain, RobotError> {
    if let Some(robot) = builtin::find(spec) {
        if base.is_some() || tip.is_some() {
            return Err(RobotError::LinksOnBuiltin { robot: spec.to_owned() });
        }
        return robot.chain(params);
    }
    let path = PathBuf::from(spec);
    if path.is_dir() || (path.is_file() && spec.to_ascii_lowercase().ends_with(".zip")) {
        if !params.is_empty() {
            return Err(RobotError::ParamsOnUrdf { path });
        }
        return load_robot(spec, params, base, tip).map(|r| r.chain);
    }
    let looks_like_file = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf")) || path.is_file();
    if !looks_like_file {
        return Err(RobotError::UnknownRobot {
            name: spec.to_owned(),
            known: builtin::BUILTINS.iter().map(|r| r.name).collect::<Vec<_>>().join(", "),
        });
    }
    if !params.is_empty() {
        return Err(RobotError::ParamsOnUrdf { path });
    }
    urdf::load_file(&path, base, tip)
}

/// Like [`load`], with the URDF's visual geometry (for drawing).
pub fn load_robot(
    spec: &str,
    params: &[(String, f64)],
    base: Option<&str>,
    tip: Option<&str>,
) -> Result<Robot, RobotError> {
    if builtin::find(spec).is_none() && params.is_empty() {
        let path = PathBuf::from(spec);
        let io = |source| RobotError::Io { path: path.clone(), source };
        if path.is_dir() {
            // On disk the URDF is loaded in place, so its meshes resolve like ROS (packages in
            // folders above, absolute paths) rather than only inside the folder.
            let urdf = files::main_urdf_in(&path).map_err(io)?;
            return urdf::load_robot_file(&urdf, base, tip);
        }
        if path.is_file() && spec.to_ascii_lowercase().ends_with(".zip") {
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            if std::fs::metadata(&path).map_err(io)?.len() > files::MAX_FILE_SET_BYTES {
                return Err(files::FilesError::TooLarge { name, limit: files::MAX_FILE_SET_BYTES }.into());
            }
            let mut files = files::FileSet::new(&name);
            files.add(&name, std::fs::read(&path).map_err(io)?)?;
            return urdf::load_robot_from_files(std::sync::Arc::new(files), base, tip);
        }
        if path.is_file() {
            return urdf::load_robot_file(&path, base, tip);
        }
    }
    Ok(Robot { chain: load(spec, params, base, tip)?, visuals: None })
}
