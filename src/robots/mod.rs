//! Robot models: the built-ins (DH tables and PoE screws), URDF files (alone, in a folder, in a
//! `.zip` or at a URL), and robots defined by the user (a DH table or a screw list, as JSON), each
//! turned into the one [`Chain`] model of `crate::kinematics`. No GPU or UI code here.

pub mod builtin;
pub mod definition;
pub mod dh;
pub mod files;
pub mod lynch_park;
pub mod remote;
pub mod urdf;
pub mod visual;
pub mod zip;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::kinematics::{Chain, KinematicsError};
pub use visual::Robot;

/// Everything that can go wrong while choosing or loading a robot.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The name is neither a built-in robot nor an existing file or folder.
    #[error("unknown robot '{name}': not a built-in ({known}) and not an existing .urdf, robot .json, folder or .zip")]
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
    /// `--param` given for a robot that is not a built-in.
    #[error("--param applies to built-in robots only; edit '{path}' instead")]
    ParamsOnUrdf {
        /// The URDF path.
        path: PathBuf,
    },
    /// `--base`/`--tip` given for a robot that is not a URDF.
    #[error("--base/--tip apply to URDF robots only; '{robot}' is a single chain")]
    LinksOnBuiltin {
        /// The robot.
        robot: String,
    },
    /// `--urdf` given for something that is not a folder or `.zip`.
    #[error("--urdf picks a URDF inside a folder or .zip; '{robot}' is not one")]
    UrdfOnNonFolder {
        /// The robot.
        robot: String,
    },
    /// A xacro source was given where a URDF is needed.
    #[error(
        "'{path}' is xacro, not URDF: expand it first with `xacro {path} > robot.urdf` (ROS: `ros2 run xacro xacro …`) and open robot.urdf"
    )]
    Xacro {
        /// The file.
        path: PathBuf,
    },
    /// A robot definition file (JSON) that does not define a robot.
    #[error("robot file '{path}': {source}")]
    Definition {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where.
        #[source]
        source: definition::DefinitionError,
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
    /// The URDF is not text (UTF-8, UTF-16 with a byte-order mark, or declared Latin-1).
    #[error("URDF '{path}' is not text (UTF-8 or UTF-16)")]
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
        source: urdf::UrdfParseError,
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
    /// The tip is not below the base in the tree.
    #[error("link '{tip}' is not below link '{base}' in the URDF's tree; pick a tip below the base")]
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
    /// A non-finite number in a link's `<visual>`.
    #[error("link '{link}': a visual origin is not a finite number")]
    NonFiniteVisual {
        /// The link.
        link: String,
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

/// How to load a robot beyond its name: built-in parameters, and for URDF robots the URDF
/// inside a folder or `.zip`, the base link and the tip link.
#[derive(Debug, Clone, Copy, Default)]
pub struct LoadOptions<'a> {
    /// Built-in parameter overrides (`--param`).
    pub params: &'a [(String, f64)],
    /// The URDF inside a folder or `.zip` (`--urdf`; default: [`files::choose_urdf`]'s rule).
    pub urdf: Option<&'a str>,
    /// The base link (default: the root).
    pub base: Option<&'a str>,
    /// The tip link (default: the end of the longest movable chain, refused when ambiguous).
    pub tip: Option<&'a str>,
    /// An ambiguous default tip is chosen as the app chooses it (by name, with a note) rather
    /// than refused (`jaclab lesson` draws a lesson's robots as the app shows them).
    pub lenient_tip: bool,
}

/// What a `--robot` value names.
enum Spec<'a> {
    Builtin(&'static builtin::BuiltinRobot),
    Definition(&'a Path),
    Folder(&'a Path),
    Zip(&'a Path),
    UrdfFile(&'a Path),
}

fn classify(spec: &str) -> Result<Spec<'_>, RobotError> {
    if let Some(robot) = builtin::find(spec) {
        return Ok(Spec::Builtin(robot));
    }
    let path = Path::new(spec);
    let lower = spec.to_ascii_lowercase();
    if urdf::is_xacro(path) {
        return Err(RobotError::Xacro { path: path.to_owned() });
    }
    if path.is_dir() {
        return Ok(Spec::Folder(path));
    }
    if path.is_file() && lower.ends_with(".zip") {
        return Ok(Spec::Zip(path));
    }
    if path.is_file() && lower.ends_with(".json") {
        return Ok(Spec::Definition(path));
    }
    if files::is_urdf(&lower) || path.is_file() {
        return Ok(Spec::UrdfFile(path));
    }
    Err(RobotError::UnknownRobot {
        name: spec.to_owned(),
        known: builtin::BUILTINS.iter().map(|r| r.name).collect::<Vec<_>>().join(", "),
    })
}

/// The start pose of a robot without named poses: zero, moved inside each joint's limits.
pub fn start_pose(chain: &Chain) -> Vec<f64> {
    // (The chain checks lower ≤ upper; max/min cannot panic even if it did not.)
    chain.dofs().iter().map(|d| d.limits.map_or(0.0, |l| 0.0f64.max(l.lower).min(l.upper))).collect()
}

/// Loads a robot's chain: `spec` is a built-in name, a `.urdf` file, a folder or `.zip` holding
/// URDFs and their meshes, or a robot definition `.json` ([`definition`]).
pub fn load(spec: &str, options: &LoadOptions<'_>) -> Result<Chain, RobotError> {
    Ok(load_kinematics(spec, options)?.chain)
}

/// Like [`load`], with the notes of what was tolerated or chosen while loading (the command
/// line prints them as warnings), but no visuals: nothing of how the robot looks is read.
pub fn load_kinematics(spec: &str, options: &LoadOptions<'_>) -> Result<Robot, RobotError> {
    load_with(spec, options, false)
}

/// Like [`load_kinematics`], with the URDF's visual geometry (for drawing).
pub fn load_robot(spec: &str, options: &LoadOptions<'_>) -> Result<Robot, RobotError> {
    load_with(spec, options, true)
}

fn load_with(spec: &str, options: &LoadOptions<'_>, with_visuals: bool) -> Result<Robot, RobotError> {
    let kind = classify(spec)?;
    let is_urdf_source = matches!(kind, Spec::Folder(_) | Spec::Zip(_) | Spec::UrdfFile(_));
    if !options.params.is_empty() && !matches!(kind, Spec::Builtin(_)) {
        return Err(RobotError::ParamsOnUrdf { path: PathBuf::from(spec) });
    }
    if !is_urdf_source && (options.base.is_some() || options.tip.is_some()) {
        return Err(RobotError::LinksOnBuiltin { robot: spec.to_owned() });
    }
    if options.urdf.is_some() && !matches!(kind, Spec::Folder(_) | Spec::Zip(_)) {
        return Err(RobotError::UrdfOnNonFolder { robot: spec.to_owned() });
    }
    let policy = if options.lenient_tip { urdf::TipPolicy::Lenient } else { urdf::TipPolicy::Strict };
    let pick = |document: &urdf::UrdfDocument| {
        if with_visuals {
            document.pick(options.base, options.tip, policy)
        } else {
            document.pick_chain(options.base, options.tip, policy)
        }
    };
    match kind {
        Spec::Builtin(robot) => Ok(Robot::new(robot.chain(options.params)?)),
        Spec::Definition(path) => {
            let io = |source| RobotError::Io { path: path.to_owned(), source };
            let text = std::fs::read_to_string(path).map_err(io)?;
            let defined = definition::RobotDefinition::from_json(&text)
                .and_then(|d| d.chain())
                .map_err(|source| RobotError::Definition { path: path.to_owned(), source })?;
            Ok(Robot::new(defined))
        }
        Spec::UrdfFile(path) => Ok(urdf::UrdfDocument::read_file(path)?.pick(options.base, options.tip, policy)?.robot),
        Spec::Folder(dir) => {
            // On disk the URDF is loaded in place, so its meshes resolve like ROS (packages in
            // folders above, absolute paths) rather than only inside the folder.
            let io = |source| RobotError::Io { path: dir.to_owned(), source };
            let found = files::urdfs_in(dir).map_err(io)?;
            let all: Vec<(PathBuf, String)> = files::robot_files_in(dir).map_err(io)?;
            let names: Vec<&str> = all.iter().map(|(_, n)| n.as_str()).collect();
            let name = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let chosen = files::choose_urdf(&name, &names, options.urdf)?;
            let path = found.iter().find(|(_, n)| n == chosen).map(|(p, _)| p.clone()).unwrap_or_default();
            let mut robot = pick(&urdf::UrdfDocument::read_file_within(&path, dir)?)?.robot;
            robot.notes.extend(several_urdfs_note(
                &name,
                chosen,
                &found.iter().map(|(_, n)| n.as_str()).collect::<Vec<_>>(),
                options.urdf,
            ));
            Ok(robot)
        }
        Spec::Zip(path) => {
            let io = |source| RobotError::Io { path: path.to_owned(), source };
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            if std::fs::metadata(path).map_err(io)?.len() > files::MAX_FILE_SET_BYTES {
                return Err(files::FilesError::TooLarge { name, limit: files::MAX_FILE_SET_BYTES }.into());
            }
            let mut set = files::FileSet::new(&name);
            set.add(&name, std::fs::read(path).map_err(io)?)?;
            let chosen = set.choose_urdf(options.urdf)?.to_owned();
            let note = several_urdfs_note(&name, &chosen, &set.urdfs(), options.urdf);
            let mut robot =
                urdf::UrdfDocument::from_upload(Arc::new(set), &chosen)?.pick(options.base, options.tip, policy)?.robot;
            robot.notes.extend(note);
            Ok(robot)
        }
    }
}

/// When a folder or zip holds several URDFs and none was asked for: which one is shown.
fn several_urdfs_note(name: &str, chosen: &str, urdfs: &[&str], asked: Option<&str>) -> Option<String> {
    (asked.is_none() && urdfs.len() > 1).then(|| {
        let others: Vec<&str> = urdfs.iter().copied().filter(|u| *u != chosen).collect();
        format!(
            "{name} holds {} URDFs; using {chosen} (choose another with --urdf: {})",
            urdfs.len(),
            others.join(", ")
        )
    })
}
