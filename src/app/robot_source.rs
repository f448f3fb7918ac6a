//! Where the shown robot comes from (a built-in, a URDF from a file, folder, upload or URL, or a
//! robot defined in the app), and switching: to another robot (a fresh view), or to another
//! chain of the same URDF — its file, base or tip — in place (camera kept, joint values kept
//! where joint names match).
//!
//! Nothing changes until the new robot or chain has loaded: every switch is prepared first and
//! then adopted, so a failure leaves what is shown as it was and says why.

use std::path::PathBuf;
use std::sync::Arc;

use super::JaclabApp;
use super::open::{UPLOAD_PREFIX, home_pose, start_pose};
use super::viewport::CameraControl;
use crate::robots::builtin::BuiltinRobot;
use crate::robots::definition::RobotDefinition;
use crate::robots::files::{self, FileSet};
use crate::robots::remote::RemoteUrdf;
use crate::robots::urdf::{PickedChain, TipInfo, TipPolicy, UrdfDocument};
use crate::robots::{self, Robot, RobotError};

/// How a robot fetched from a URL is named in the state (`url:` and the URL as given).
pub const URL_PREFIX: &str = "url:";
/// How a robot defined in the app is named in the state (`defined:` and its name).
pub const DEFINED_PREFIX: &str = "defined:";

/// Where a URDF robot's files came from.
#[derive(Debug, Clone)]
pub enum UrdfOrigin {
    /// A `.urdf` file on disk (native).
    File(PathBuf),
    /// A folder on disk (native), loaded in place.
    Folder(PathBuf),
    /// Files opened in the app (web uploads, native drops, a `.zip`).
    Upload(Arc<FileSet>),
    /// Fetched from a URL (web).
    Url {
        /// The URL as given (relative to the page or absolute), for links.
        as_given: String,
        /// The absolute URL and package overrides.
        remote: RemoteUrdf,
        /// The URDF and the meshes fetched so far.
        files: Arc<FileSet>,
    },
}

impl UrdfOrigin {
    /// The URDFs to choose from (paths inside the folder or upload; the file itself otherwise).
    fn urdfs(&self) -> Result<Vec<String>, RobotError> {
        Ok(match self {
            UrdfOrigin::File(path) => vec![path.to_string_lossy().into_owned()],
            UrdfOrigin::Folder(dir) => files::urdfs_in(dir)
                .map_err(|source| RobotError::Io { path: dir.clone(), source })?
                .into_iter()
                .map(|(_, name)| name)
                .collect(),
            UrdfOrigin::Upload(set) => set.urdfs().into_iter().map(str::to_owned).collect(),
            UrdfOrigin::Url { as_given, .. } => vec![as_given.clone()],
        })
    }

    /// Which URDF to show: `asked`, or the default rule ([`files::choose_urdf`]).
    fn choose(&self, asked: Option<&str>) -> Result<String, RobotError> {
        match self {
            UrdfOrigin::File(_) | UrdfOrigin::Url { .. } => {
                let only = self.urdfs()?.remove(0);
                match asked {
                    Some(a) if a != only => {
                        Err(files::FilesError::UnknownUrdf { name: only.clone(), asked: a.to_owned(), known: only }
                            .into())
                    }
                    _ => Ok(only),
                }
            }
            UrdfOrigin::Folder(dir) => {
                let all = files::robot_files_in(dir).map_err(|source| RobotError::Io { path: dir.clone(), source })?;
                let names: Vec<&str> = all.iter().map(|(_, n)| n.as_str()).collect();
                let label = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                Ok(files::choose_urdf(&label, &names, asked)?.to_owned())
            }
            UrdfOrigin::Upload(set) => Ok(set.choose_urdf(asked)?.to_owned()),
        }
    }

    /// Reads URDF `urdf` (a value of [`UrdfOrigin::urdfs`]).
    fn read(&self, urdf: &str) -> Result<UrdfDocument, RobotError> {
        match self {
            UrdfOrigin::File(path) => UrdfDocument::read_file(path),
            UrdfOrigin::Folder(dir) => UrdfDocument::read_file_within(&dir.join(urdf), dir),
            UrdfOrigin::Upload(set) => UrdfDocument::from_upload(Arc::clone(set), urdf),
            UrdfOrigin::Url { remote, files, .. } => {
                let bytes = files.get(&RemoteUrdf::file_path(remote.url())).unwrap_or_default();
                UrdfDocument::from_remote(bytes, remote.clone(), Arc::clone(files))
            }
        }
    }
}

/// A URDF robot: where it came from, the URDF shown, and the chain picked from it.
#[derive(Debug, Clone)]
pub struct UrdfSource {
    /// Where the files are.
    pub origin: UrdfOrigin,
    /// The URDF shown, read once.
    pub document: UrdfDocument,
    /// Its path inside the folder or upload (the file's path, or the URL as given, otherwise).
    pub urdf: String,
    /// All URDFs of the folder or upload.
    pub urdfs: Vec<String>,
    /// The base link.
    pub base: String,
    /// The tip link.
    pub tip: String,
    /// Links that have a valid tip below them (the base picker), in file order.
    pub bases: Vec<String>,
    /// The valid tips below the base with their degrees of freedom, sorted by name.
    pub tips: Vec<TipInfo>,
    /// The tied candidates the default tip was chosen from (empty when it was not a choice).
    pub alternatives: Vec<String>,
}

impl UrdfSource {
    /// Opens `origin`: URDF `urdf` (default: the rule), links `base` and `tip` (default: the
    /// app's rule, which never refuses a robot that has a movable chain).
    pub fn open(
        origin: UrdfOrigin,
        urdf: Option<&str>,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<(Self, Robot), RobotError> {
        let urdfs = origin.urdfs()?;
        let chosen = origin.choose(urdf)?;
        let document = origin.read(&chosen)?;
        Self::from_document(origin, document, chosen, urdfs, base, tip)
    }

    fn from_document(
        origin: UrdfOrigin,
        document: UrdfDocument,
        urdf: String,
        urdfs: Vec<String>,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<(Self, Robot), RobotError> {
        let PickedChain { robot, base, tip, alternatives } = document.pick(base, tip, TipPolicy::Lenient)?;
        let tips = document.tips(&base)?;
        let bases = document.bases()?;
        Ok((Self { origin, document, urdf, urdfs, base, tip, bases, tips, alternatives }, robot))
    }

    /// Another chain of the same origin: a new `urdf` (its default links unless given), a new
    /// `base` (the tip kept when it is still below it), or a new `tip`.
    pub fn repick(
        &self,
        urdf: Option<&str>,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<(Self, Robot), RobotError> {
        if let Some(asked) = urdf {
            let chosen = self.origin.choose(Some(asked))?;
            if chosen != self.urdf {
                let document = self.origin.read(&chosen)?;
                return Self::from_document(self.origin.clone(), document, chosen, self.urdfs.clone(), base, tip);
            }
        }
        let new_base = base.unwrap_or(&self.base);
        let new_tip = match tip {
            Some(t) => Some(t),
            None if new_base == self.base => Some(self.tip.as_str()),
            None => {
                let below = self.document.tips(new_base)?;
                below.iter().any(|t| t.link == self.tip).then_some(self.tip.as_str())
            }
        };
        Self::from_document(
            self.origin.clone(),
            self.document.clone(),
            self.urdf.clone(),
            self.urdfs.clone(),
            Some(new_base),
            new_tip,
        )
    }

    /// The same chain with the meshes of `files` (they arrived from the web).
    pub fn with_files(&self, files: Arc<FileSet>) -> Result<(Self, Robot), RobotError> {
        let UrdfOrigin::Url { as_given, remote, .. } = &self.origin else {
            return self.repick(None, None, None);
        };
        let origin = UrdfOrigin::Url { as_given: as_given.clone(), remote: remote.clone(), files: Arc::clone(&files) };
        let document = self.document.with_files(robots::urdf::UrdfFiles::Remote { files, remote: remote.clone() });
        Self::from_document(origin, document, self.urdf.clone(), self.urdfs.clone(), Some(&self.base), Some(&self.tip))
    }

    /// One-line notices about what was chosen for the user, and what the file had that ROS
    /// tolerates (shown under the pickers).
    pub fn notices(&self) -> Vec<String> {
        let mut out = Vec::new();
        if !self.alternatives.is_empty() {
            out.push(format!(
                "tip '{}' chosen: several links end a longest chain ({}); pick another under tip",
                self.tip,
                self.alternatives.join(", ")
            ));
        }
        out.extend(self.document.model().notes.iter().cloned());
        out
    }
}

/// Where the shown robot comes from.
#[derive(Debug, Clone)]
pub enum RobotSource {
    /// A built-in robot.
    Builtin(&'static BuiltinRobot),
    /// A URDF robot.
    Urdf(Box<UrdfSource>),
    /// A robot defined in the app (DH table or screw list).
    Defined(Box<RobotDefinition>),
}

impl RobotSource {
    /// The URDF source, for URDF robots.
    pub fn urdf(&self) -> Option<&UrdfSource> {
        match self {
            RobotSource::Urdf(u) => Some(u),
            _ => None,
        }
    }
}

/// A robot ready to be shown (loaded, not yet adopted).
pub(super) struct Prepared {
    /// The state's `robot` label.
    pub label: String,
    pub source: RobotSource,
    pub robot: Robot,
}

impl Prepared {
    /// A URDF robot from `origin`, labelled `label`, with its default chain.
    pub fn urdf(label: String, origin: UrdfOrigin) -> Result<Self, RobotError> {
        let (source, robot) = UrdfSource::open(origin, None, None, None)?;
        Ok(Self { label, source: RobotSource::Urdf(Box::new(source)), robot })
    }
}

impl JaclabApp {
    /// Switches robot: a built-in name or, natively, a path to a `.urdf`, a folder, a `.zip` or
    /// a robot definition `.json`. On failure the current robot stays and the reason is shown.
    pub fn load_robot(&mut self, spec: &str) {
        match Self::prepare_robot(spec) {
            Ok(prepared) => self.adopt(prepared),
            Err(e) => self.error = Some(format!("could not load '{spec}': {e}")),
        }
    }

    /// Loads `spec` ([`JaclabApp::load_robot`]) without showing it.
    pub(super) fn prepare_robot(spec: &str) -> Result<Prepared, RobotError> {
        if let Some(robot) = robots::builtin::find(spec) {
            return Ok(Prepared {
                label: spec.to_owned(),
                source: RobotSource::Builtin(robot),
                robot: Robot::new(robot.chain(&[])?),
            });
        }
        let path = PathBuf::from(spec);
        let lower = spec.to_ascii_lowercase();
        if robots::urdf::is_xacro(&path) {
            return Err(RobotError::Xacro { path });
        }
        if path.is_dir() {
            return Prepared::urdf(spec.to_owned(), UrdfOrigin::Folder(path));
        }
        if path.is_file() && lower.ends_with(".zip") {
            let io = |source| RobotError::Io { path: path.clone(), source };
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            if std::fs::metadata(&path).map_err(io)?.len() > files::MAX_FILE_SET_BYTES {
                return Err(files::FilesError::TooLarge { name, limit: files::MAX_FILE_SET_BYTES }.into());
            }
            let mut set = FileSet::new(&name);
            set.add(&name, std::fs::read(&path).map_err(io)?)?;
            return Prepared::urdf(spec.to_owned(), UrdfOrigin::Upload(Arc::new(set)));
        }
        if path.is_file() && lower.ends_with(".json") {
            let text =
                std::fs::read_to_string(&path).map_err(|source| RobotError::Io { path: path.clone(), source })?;
            let definition = RobotDefinition::from_json(&text)
                .map_err(|source| RobotError::Definition { path: path.clone(), source })?;
            return Self::prepare_definition(definition).map_err(|source| RobotError::Definition { path, source });
        }
        if path.is_file() || files::is_urdf(&lower) {
            return Prepared::urdf(spec.to_owned(), UrdfOrigin::File(path));
        }
        Err(RobotError::UnknownRobot {
            name: spec.to_owned(),
            known: robots::builtin::BUILTINS.iter().map(|r| r.name).collect::<Vec<_>>().join(", "),
        })
    }

    /// A defined robot ready to be shown.
    pub(super) fn prepare_definition(
        definition: RobotDefinition,
    ) -> Result<Prepared, crate::robots::definition::DefinitionError> {
        let chain = definition.chain()?;
        Ok(Prepared {
            label: format!("{DEFINED_PREFIX}{}", definition.name()),
            source: RobotSource::Defined(Box::new(definition)),
            robot: Robot::new(chain),
        })
    }

    /// Shows a robot defined in the app. `in_place` keeps the camera and the joint values by
    /// name (live editing); otherwise the robot starts at its start pose in a fresh view.
    pub fn show_definition(&mut self, definition: RobotDefinition, in_place: bool) -> Result<(), String> {
        let prepared = Self::prepare_definition(definition).map_err(|e| e.to_string())?;
        if in_place {
            self.adopt_in_place(prepared);
        } else {
            self.adopt(prepared);
        }
        Ok(())
    }

    /// Shows `prepared` as a new robot: its home pose, a fresh camera.
    pub(super) fn adopt(&mut self, prepared: Prepared) {
        let Prepared { label, source, robot } = prepared;
        self.state.q = home_pose(&label, &robot);
        self.state.qdot = vec![0.0; robot.chain.dof_count()];
        self.camera = CameraControl::default();
        self.rate.target = None;
        self.set_source(label, source, robot);
    }

    /// Shows `prepared` in place of the current robot: camera kept, joint values (and rates)
    /// kept where joint names match, the others at the start pose.
    pub(super) fn adopt_in_place(&mut self, prepared: Prepared) {
        let Prepared { label, source, robot } = prepared;
        let old_names = self.robot.chain.dof_names();
        let start = start_pose(&robot);
        let keep = |old: &[f64], fallback: &[f64]| -> Vec<f64> {
            robot
                .chain
                .dof_names()
                .iter()
                .enumerate()
                .map(|(i, name)| {
                    old_names.iter().position(|n| n == name).and_then(|k| old.get(k).copied()).unwrap_or(fallback[i])
                })
                .collect()
        };
        let q = keep(&self.state.q, &start);
        let qdot = keep(&self.state.qdot, &vec![0.0; start.len()]);
        // A kept value must still be a valid joint value of the new chain.
        self.state.q = if robot.chain.check_q(&q).is_ok() { q } else { start };
        self.state.qdot = qdot;
        self.set_source(label, source, robot);
    }

    fn set_source(&mut self, label: String, source: RobotSource, robot: Robot) {
        self.state.params = match &source {
            RobotSource::Builtin(b) => b.defaults(),
            _ => Vec::new(),
        };
        let urdf = source.urdf();
        let in_folder = urdf.is_some_and(|u| matches!(u.origin, UrdfOrigin::Folder(_) | UrdfOrigin::Upload(_)));
        self.state.urdf = urdf.filter(|_| in_folder).map(|u| u.urdf.clone());
        self.state.base = urdf.map(|u| u.base.clone());
        self.state.tip = urdf.map(|u| u.tip.clone());
        // Robots by link keep the link's `packages` (set when they arrive); others have none,
        // and a link still loading is dropped (its late answer must not replace this robot).
        if !matches!(urdf.map(|u| &u.origin), Some(UrdfOrigin::Url { .. })) {
            self.state.packages.clear();
            self.remote = None;
        }
        self.state.definition = match &source {
            RobotSource::Defined(d) => Some(d.as_ref().clone()),
            _ => None,
        };
        self.state.robot = label;
        let keep = robot.visuals.as_ref().and_then(|v| v.upload_id());
        let freed = self.library.release_uploads_except(keep);
        if let Some(viewport) = self.viewport.as_mut() {
            viewport.forget_meshes(&freed);
        }
        self.notes = match &source {
            RobotSource::Urdf(u) => u.notices(),
            _ => robot.notes.clone(),
        };
        self.robot = robot;
        self.source = source;
        self.error = None;
    }

    /// Picks another URDF, base or tip of the URDF shown (each `None`: as now, see
    /// [`UrdfSource::repick`]), in place. Nothing changes on failure.
    pub fn repick_chain(&mut self, urdf: Option<&str>, base: Option<&str>, tip: Option<&str>) -> Result<(), String> {
        let prepared = self.prepare_repick(urdf, base, tip)?;
        self.adopt_in_place(prepared);
        Ok(())
    }

    /// [`JaclabApp::repick_chain`] without showing it.
    pub(super) fn prepare_repick(
        &self,
        urdf: Option<&str>,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<Prepared, String> {
        let Some(current) = self.source.urdf() else {
            return Err(format!("'{}' is not a URDF robot: it has no URDF, base or tip to pick", self.state.robot));
        };
        let (source, robot) = current.repick(urdf, base, tip).map_err(|e| e.to_string())?;
        Ok(Prepared { label: self.state.robot.clone(), source: RobotSource::Urdf(Box::new(source)), robot })
    }

    /// Rebuilds a built-in with the parameters in the state.
    pub(super) fn rebuild_with_params(&mut self) {
        let RobotSource::Builtin(spec) = self.source else { return };
        match spec.chain_with_values(&self.state.params) {
            Ok(chain) => {
                // Limits can follow the parameters (the SCARA's stroke is l0; found by the UI
                // event storm): keep every joint inside its new limits.
                for (q, dof) in self.state.q.iter_mut().zip(chain.dofs()) {
                    if let Some(l) = dof.limits {
                        *q = q.max(l.lower).min(l.upper);
                    }
                }
                self.robot = Robot::new(chain);
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Opens `files` (an upload: a folder, loose files or a `.zip`): its URDF by the default rule
    /// with its meshes, or a robot definition `.json` when it has no URDF (a lesson `.json`
    /// opens as the lesson, and in the lesson editor).
    pub fn open_files(&mut self, files: FileSet) -> Result<(), String> {
        let name = files.name().to_owned();
        // A robot definition when the files hold no URDF and no xacro (which gets its own message).
        let has_xacro = files.paths().any(|p| p.to_ascii_lowercase().ends_with(".xacro"));
        let definition = (files.urdfs().is_empty() && !has_xacro)
            .then(|| files.paths().find(|p| p.to_ascii_lowercase().ends_with(".json")).map(str::to_owned))
            .flatten();
        // A lesson file (an object with `steps`) opens as a lesson, into the editor too.
        if let Some(json) = &definition {
            let text = String::from_utf8_lossy(files.get(json).unwrap_or_default()).into_owned();
            let is_lesson = serde_json::from_str::<serde_json::Value>(&text).is_ok_and(|v| v.get("steps").is_some());
            if is_lesson {
                return self.open_lesson_json(json, &text).inspect_err(|e| self.error = Some(e.clone()));
            }
        }
        let prepared = match definition {
            Some(json) => {
                let text = String::from_utf8_lossy(files.get(&json).unwrap_or_default()).into_owned();
                RobotDefinition::from_json(&text)
                    .and_then(Self::prepare_definition)
                    .map_err(|source| RobotError::Definition { path: PathBuf::from(&json), source })
            }
            None => Prepared::urdf(format!("{UPLOAD_PREFIX}{name}"), UrdfOrigin::Upload(Arc::new(files))),
        };
        match prepared {
            Ok(prepared) => {
                self.adopt(prepared);
                let missing = self.robot.visuals.as_ref().map_or(0, |v| v.missing_meshes.len());
                self.notice =
                    (missing > 0).then(|| format!("{missing} mesh files were not among the files; drawn as boxes"));
                Ok(())
            }
            Err(e) => {
                let message = format!("could not open '{name}': {e}");
                self.error = Some(message.clone());
                Err(message)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_upload() -> FileSet {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web/robots");
        let mut set = FileSet::new("jaclab_sample_description");
        set.add_dir(&root.join("jaclab_sample_description")).unwrap();
        set
    }

    #[test]
    fn an_ambiguous_tip_opens_with_a_notice_and_the_pickers_switch_chains_in_place() {
        let mut app = JaclabApp::headless().unwrap();
        app.open_files(sample_upload()).unwrap();
        let source = app.source.urdf().unwrap();
        assert_eq!(
            source.urdfs,
            ["jaclab_sample_description/urdf/one_arm.urdf", "jaclab_sample_description/urdf/two_arms.urdf"]
        );
        assert_eq!((source.base.as_str(), source.tip.as_str()), ("base_link", "tool0"));
        assert!(
            app.notes[0].contains("'tool0' chosen: several links end a longest chain (ee_link, tool0)"),
            "{:?}",
            app.notes
        );
        assert_eq!(app.robot.chain.dof_count(), 6);
        // Another URDF of the upload: its default chain (two arms tie: the first tool0 by name).
        app.camera.yaw = 1.234;
        app.repick_chain(Some("jaclab_sample_description/urdf/two_arms.urdf"), None, None).unwrap();
        assert_eq!(app.state().urdf.as_deref(), Some("jaclab_sample_description/urdf/two_arms.urdf"));
        assert_eq!(app.state().tip.as_deref(), Some("left_tool0"));
        assert_eq!(app.camera.yaw, 1.234, "the camera is kept");
        let tips: Vec<(String, usize)> =
            app.source.urdf().unwrap().tips.iter().map(|t| (t.link.clone(), t.dofs)).collect();
        assert!(
            tips.contains(&("head_camera".to_owned(), 1)) && tips.contains(&("right_tool0".to_owned(), 4)),
            "{tips:?}"
        );
        // Switching the tip changes the DOF and the matrix; joint values of the same joints stay.
        app.state.q = vec![0.1, 0.2, 0.3, 0.4];
        app.repick_chain(None, None, Some("head_camera")).unwrap();
        assert_eq!(app.robot.chain.dof_names(), ["head_pan"]);
        assert_eq!(app.jacobian().unwrap().ncols(), 1);
        app.state.q = vec![0.7];
        app.repick_chain(None, Some("torso"), None).unwrap();
        assert_eq!(app.state().tip.as_deref(), Some("head_camera"), "a tip still below the new base is kept");
        assert_eq!(app.state().q, [0.7]);
        // A new base the tip is not below: the default tip below it.
        app.repick_chain(None, Some("left_shoulder"), None).unwrap();
        assert_eq!(app.state().tip.as_deref(), Some("left_tool0"));
        assert_eq!(app.robot.chain.dof_names(), ["left_shoulder_pitch", "left_elbow", "left_wrist_roll"]);
        // An unknown link is a readable error and changes nothing.
        let before = app.state().clone();
        let err = app.set_json(r#"{"tip": "right_hand"}"#).unwrap_err();
        assert!(err.contains("no link 'right_hand'"), "{err}");
        let err = app.set_json(r#"{"urdf": "urdf/three_arms.urdf", "q": [0, 0, 0]}"#).unwrap_err();
        assert!(err.contains("no URDF 'urdf/three_arms.urdf'"), "{err}");
        assert_eq!(app.state(), &before);
        // set() takes the URDF by its path inside the upload, with or without the upload's folder.
        app.set_json(
            r#"{"urdf": "urdf/two_arms.urdf", "base": "world", "tip": "right_tool0", "q": [0.1, 0.2, 0.3, 0.4]}"#,
        )
        .unwrap();
        let v: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
        assert_eq!(v["urdf"], "jaclab_sample_description/urdf/two_arms.urdf");
        assert_eq!(v["tip"], "right_tool0");
        assert_eq!(v["urdfs"].as_array().unwrap().len(), 2);
        assert!(v["tips"].as_array().unwrap().iter().any(|t| t == "left_tool0"));
        assert_eq!(v["tip_dofs"]["right_tool0"], 4);
        assert_eq!(v["q"], serde_json::json!([0.1, 0.2, 0.3, 0.4]));
    }

    #[test]
    fn the_app_numbers_equal_the_cli_on_the_same_folder() {
        let mut app = JaclabApp::headless().unwrap();
        app.open_files(sample_upload()).unwrap();
        app.set_json(
            r#"{"urdf": "urdf/two_arms.urdf", "tip": "right_tool0", "q": [0.3, -0.4, 0.5, 0.6], "kind": "spatial"}"#,
        )
        .unwrap();
        let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web/robots/jaclab_sample_description");
        let options =
            robots::LoadOptions { urdf: Some("urdf/two_arms.urdf"), tip: Some("right_tool0"), ..Default::default() };
        let chain = robots::load(folder.to_str().unwrap(), &options).unwrap();
        assert_eq!(app.jacobian().unwrap(), chain.spatial_jacobian(&[0.3, -0.4, 0.5, 0.6]).unwrap());
    }

    #[test]
    fn a_robot_without_a_movable_chain_behind_a_floating_joint_still_opens() {
        let mut set = FileSet::new("floating");
        let text = std::fs::read(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad/floating_on_chain.urdf"),
        )
        .unwrap();
        set.add("floating_on_chain.urdf", text).unwrap();
        let mut app = JaclabApp::headless().unwrap();
        app.open_files(set).unwrap();
        assert_eq!(app.state().base.as_deref(), Some("body"), "the default base is below the floating joint");
        assert_eq!(app.robot.chain.dof_names(), ["shoulder"]);
    }

    #[test]
    fn a_parameter_that_moves_a_limit_keeps_the_joint_inside_it() {
        // The SCARA's prismatic stroke is [−l0, 0]: a shorter l0 must pull q4 in with it.
        let mut app = JaclabApp::headless().unwrap();
        app.load_robot("scara");
        app.state.q[3] = -0.4;
        let l0 = app.robot.chain.dofs()[3].limits.unwrap().lower.abs();
        assert!(l0 >= 0.4, "the default stroke {l0}");
        app.state.params[0] = 0.1;
        app.rebuild_with_params();
        assert!(app.error.is_none(), "{:?}", app.error);
        assert_eq!(app.robot.chain.dofs()[3].limits.unwrap().lower, -0.1);
        assert_eq!(app.state.q[3], -0.1);
    }
}
