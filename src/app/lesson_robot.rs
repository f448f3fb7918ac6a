//! A lesson step's robot, shown: a built-in with its parameters, a defined robot, or a robot by
//! link. A robot by link's URDF is resolved against the lesson's own URL (so a course hosts
//! `lessons/arm.json` next to `robots/arm_description/…` and it works from any page), fetched
//! like a `#urdf=` link (the step is shown once it has arrived, its meshes after that), and
//! natively read from the file next to the lesson file.

use super::JaclabApp;
use super::robot_source::{RobotSource, UrdfOrigin};
use crate::lesson::{RobotLink, StepRobot, StepState};
use crate::robots::remote::{RemoteUrdf, resolve_url};

/// Where a robot by link of the open lesson is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum LinkPlace {
    /// An absolute http(s) URL, with its packages resolved as `NAME=URL,…`.
    Url { url: String, packages: String },
    /// A file on this machine (a lesson opened from a file, natively).
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    File(String),
}

/// What showing a step's robot did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum RobotShown {
    /// The step's robot is shown.
    Ready,
    /// Its URDF is on its way; the step is shown when it arrives.
    Fetching,
}

impl JaclabApp {
    /// Where the open lesson's robot by link is: its URL against the lesson's URL (natively, a
    /// lesson opened from a file: next to the file; otherwise against the page).
    pub(super) fn link_place(&self, link: &RobotLink) -> Result<LinkPlace, String> {
        // (The editor's draft has no lesson open: its links are the page's.)
        let run = self.lesson.as_ref();
        let lower = link.urdf.to_ascii_lowercase();
        let is_url = lower.starts_with("http://") || lower.starts_with("https://");
        #[cfg(not(target_arch = "wasm32"))]
        if run.is_none_or(|r| r.url.is_none()) && !is_url && self.page_address.is_none() {
            // Natively: relative to the lesson file (or to the working folder).
            let name = run.map_or("", |r| r.lesson.name.as_str());
            let folder = std::path::Path::new(name).parent().unwrap_or(std::path::Path::new(""));
            // (`package://` meshes resolve as for any URDF file: in the folders above it.)
            return Ok(LinkPlace::File(folder.join(&link.urdf).to_string_lossy().into_owned()));
        }
        let base = run.and_then(|r| r.url.clone()).or_else(|| self.page_address.clone());
        let resolve = |reference: &str| -> Result<String, String> {
            if is_url && reference == link.urdf {
                return Ok(reference.to_owned());
            }
            base.as_deref().and_then(|b| resolve_url(b, reference)).ok_or_else(|| {
                format!("the lesson's robot '{reference}' is relative, and there is no lesson URL or page to resolve it against")
            })
        };
        let url = resolve(&link.urdf)?;
        let packages = link
            .packages
            .iter()
            .map(|(name, u)| Ok(format!("{name}={}", resolve(u)?)))
            .collect::<Result<Vec<_>, String>>()?
            .join(",");
        // The same checks as a `#urdf=` link (http(s) only).
        RemoteUrdf::parse_packages(&url, &packages)
            .and_then(|p| RemoteUrdf::new(&url, p))
            .map_err(|e| format!("the lesson's robot: {e}"))?;
        Ok(LinkPlace::Url { url, packages })
    }

    /// Shows the robot of step `state` (from `step`, 1-based): loads it when another is shown.
    pub(super) fn show_step_robot(&mut self, state: &StepState, step: usize) -> Result<RobotShown, String> {
        match &state.robot {
            StepRobot::Builtin(b) => {
                let same = matches!(self.source, RobotSource::Builtin(spec) if spec.name == b.name)
                    && self.state.definition.is_none();
                if !same {
                    let prepared = Self::prepare_robot(b.name).map_err(|e| e.to_string())?;
                    self.adopt(prepared);
                }
                if self.state.params != state.params {
                    self.state.params = state.params.clone();
                    self.rebuild_with_params();
                }
            }
            StepRobot::Defined(d) => {
                if self.state.definition.as_ref() != Some(d.as_ref()) {
                    self.show_definition(d.as_ref().clone(), false)?;
                }
            }
            StepRobot::Link(link) => match self.link_place(link)? {
                LinkPlace::Url { url, packages } => {
                    if !self.shows_url(&url, &packages) {
                        self.start_remote(&url, &packages, String::new());
                        if self.waiting_for_urdf() {
                            self.step_waiting_for_robot = Some(step);
                            return Ok(RobotShown::Fetching);
                        }
                        return Err(self.error.take().unwrap_or_else(|| format!("could not open {url}")));
                    }
                    self.pick_link_chain(link)?;
                }
                LinkPlace::File(path) => {
                    if !self.shows_file(&path) {
                        let prepared = Self::prepare_robot(&path)
                            .map_err(|e| format!("could not load the lesson's robot '{path}': {e}"))?;
                        self.adopt(prepared);
                    }
                    self.pick_link_chain(link)?;
                }
            },
        }
        Ok(RobotShown::Ready)
    }

    /// Whether the robot shown is the URDF at `url` with `packages` (`NAME=URL,…`, absolute),
    /// however its link wrote them (relative to the page, or absolute).
    fn shows_url(&self, url: &str, packages: &str) -> bool {
        let Some(urdf) = self.source.urdf() else { return false };
        match &urdf.origin {
            UrdfOrigin::Url { remote, .. } => {
                let wanted = RemoteUrdf::parse_packages(url, packages).and_then(|p| RemoteUrdf::new(url, p));
                wanted.is_ok_and(|w| w.url() == remote.url() && w.packages() == remote.packages())
            }
            // Files opened from this computer, recorded as `../robots/PATH` (to be hosted
            // there): while they are open, they are that robot.
            UrdfOrigin::Upload(_) => url.ends_with(&super::lesson_record::upload_link(&urdf.urdf)[2..]),
            _ => false,
        }
    }

    /// Whether the robot shown is the URDF file at `path` (natively), or files opened from this
    /// computer that a lesson names there (`…/robots/PATH`).
    fn shows_file(&self, path: &str) -> bool {
        if self.state.robot == path {
            return true;
        }
        let Some(urdf) = self.source.urdf() else { return false };
        let path = path.replace('\\', "/");
        matches!(urdf.origin, UrdfOrigin::Upload(_))
            && path.ends_with(&super::lesson_record::upload_link(&urdf.urdf)[2..])
    }

    /// The base and tip a robot by link names, picked in the URDF shown.
    fn pick_link_chain(&mut self, link: &RobotLink) -> Result<(), String> {
        let differs = |now: &Option<String>, asked: &Option<String>| asked.is_some() && asked != now;
        if differs(&self.state.base, &link.base) || differs(&self.state.tip, &link.tip) {
            self.repick_chain(None, link.base.as_deref(), link.tip.as_deref())?;
        }
        Ok(())
    }

    /// The chain step `state` applies to, if it is known now: a built-in's or a defined
    /// robot's, or the robot by link's when it is the one shown.
    pub(super) fn step_chain(&self, state: &StepState) -> Result<Option<crate::kinematics::Chain>, String> {
        match &state.robot {
            StepRobot::Link(link) => {
                let shown = match self.link_place(link)? {
                    LinkPlace::Url { url, packages } => self.shows_url(&url, &packages),
                    LinkPlace::File(path) => self.shows_file(&path),
                };
                let same_chain = |now: &Option<String>, asked: &Option<String>| asked.is_none() || asked == now;
                Ok((shown && same_chain(&self.state.base, &link.base) && same_chain(&self.state.tip, &link.tip))
                    .then(|| self.robot.chain.clone()))
            }
            _ => state.chain().map(Some).map_err(|e| e.to_string()),
        }
    }

    /// A robot by link has arrived: shows the step that waited for it.
    pub(super) fn robot_arrived_for_step(&mut self) {
        let Some(step) = self.step_waiting_for_robot.take() else { return };
        let rest = std::mem::take(&mut self.rest_after_robot);
        match self.go_to_step(step) {
            Ok(()) if !rest.is_empty() => self.apply_hash(&rest),
            Ok(()) => {}
            Err(e) => self.error = Some(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lesson::Lesson;

    fn sample(path: &str) -> Vec<u8> {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web/robots/jaclab_sample_description");
        std::fs::read(root.join(path)).unwrap()
    }

    const ARM_LESSON: &str = r#"{"version": 1, "title": "Our arm", "steps": [
        {"title": "a", "text": "the SCARA first", "robot": "scara"},
        {"title": "b", "text": "our arm", "robot": {"urdf": "../robots/jaclab_sample_description/urdf/one_arm.urdf",
            "tip": "tool0", "packages": {"jaclab_sample_description": "../robots/jaclab_sample_description"}},
            "q": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6], "kind": "body", "highlight_column": 6,
            "question": {"kind": "numeric", "prompt": "rank?", "compute": "rank"}},
        {"title": "c", "text": "still our arm", "kind": "spatial"},
        {"title": "d", "text": "a defined arm", "robot": {"def": "dh;standard;two;r,0.5,0,0,0;r,0.4,0,0,0"}, "q": [0.3, 0.9]}
    ]}"#;

    #[test]
    fn a_step_on_a_robot_by_link_fetches_it_next_to_the_lesson_and_then_shows_the_step() {
        let mut app = JaclabApp::headless().unwrap();
        app.set_page_address("https://lms.example.edu/mod/page/view.php");
        app.open_lesson("https://course.example.edu/ee/lessons/arm.json", 2);
        let lesson_url = "https://course.example.edu/ee/lessons/arm.json";
        assert_eq!(app.take_fetch_requests(), [lesson_url]);
        assert!(app.lesson_fetched(lesson_url, &Ok(ARM_LESSON.as_bytes().to_vec())));
        // The URDF is resolved against the lesson's URL, not the page's.
        let urdf = "https://course.example.edu/ee/robots/jaclab_sample_description/urdf/one_arm.urdf";
        assert_eq!(app.take_fetch_requests(), [urdf]);
        assert!(app.waiting_for_urdf());
        assert_eq!(app.lesson_run().map(|r| r.step), Some(2));
        app.fetched(urdf, Ok(sample("urdf/one_arm.urdf")));
        assert!(app.error().is_none(), "{:?}", app.error());
        assert_eq!(app.state().robot, format!("url:{urdf}"));
        assert_eq!(app.state().q, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
        assert_eq!((app.state().kind, app.lit_column), (crate::kinematics::JacobianKind::Body, Some(5)));
        assert_eq!(app.state().tip.as_deref(), Some("tool0"));
        assert_eq!(
            app.state().packages,
            "jaclab_sample_description=https://course.example.edu/ee/robots/jaclab_sample_description"
        );
        // The meshes come after the first frame, from the package folder the lesson names.
        app.after_frame_drawn();
        let meshes = app.take_fetch_requests();
        assert!(
            !meshes.is_empty()
                && meshes
                    .iter()
                    .all(|m| m.starts_with("https://course.example.edu/ee/robots/jaclab_sample_description/")),
            "{meshes:?}"
        );
        // The recorded question checks on the robot by link.
        let verdict = app.answer(&crate::lesson::Given::Number(6.0)).unwrap();
        assert!(verdict.correct, "{verdict:?}");
        // The next step keeps the robot (no fetch) and the pose.
        app.go_to_step(3).unwrap();
        assert!(app.take_fetch_requests().is_empty());
        assert_eq!(app.state().kind, crate::kinematics::JacobianKind::Spatial);
        assert_eq!(app.state().q, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
        app.go_to_step(4).unwrap();
        assert_eq!(app.state().robot, "defined:two");
        assert_eq!(app.state().q, [0.3, 0.9]);
        // Back to the robot by link: fetched again, then shown.
        app.go_to_step(2).unwrap();
        assert_eq!(app.take_fetch_requests(), [urdf]);
        app.fetched(urdf, Ok(sample("urdf/one_arm.urdf")));
        assert_eq!(app.state().q, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    }

    #[test]
    fn a_missing_robot_by_link_says_why_and_a_pose_of_the_wrong_length_is_refused_once_it_is_read() {
        let mut app = JaclabApp::headless().unwrap();
        let lesson_url = "https://course.example.edu/lessons/arm.json";
        app.open_lesson(lesson_url, 2);
        let _ = app.take_fetch_requests();
        assert!(app.lesson_fetched(lesson_url, &Ok(ARM_LESSON.as_bytes().to_vec())));
        let urdf = app.take_fetch_requests().remove(0);
        app.fetched(&urdf, Err("HTTP 404 Not Found".to_owned()));
        assert!(app.error().is_some_and(|e| e.contains("404")), "{:?}", app.error());
        assert_eq!(app.state().robot, "puma560", "the robot shown before stays");
        // A lesson whose pose does not fit the URDF read.
        let wrong = ARM_LESSON.replace("[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]", "[0.1, 0.2]");
        let lesson = Lesson::parse("wrong", &wrong).expect("the pose is checked once the URDF is read");
        let mut app = JaclabApp::headless().unwrap();
        app.set_page_address("https://course.example.edu/lessons/page.html");
        app.show_lesson(lesson, 1, Some(lesson_url.to_owned())).unwrap();
        app.go_to_step(2).unwrap();
        let urdf = app.take_fetch_requests().remove(0);
        app.fetched(&urdf, Ok(sample("urdf/one_arm.urdf")));
        assert!(app.error().is_some_and(|e| e.contains("step 2, field 'q'")), "{:?}", app.error());
    }

    #[test]
    fn natively_a_robot_by_link_is_the_file_next_to_the_lesson() {
        let dir = std::env::temp_dir().join(format!("jaclab-lesson-robot-{}", std::process::id()));
        let robots = dir.join("robots/jaclab_sample_description");
        std::fs::create_dir_all(robots.join("urdf")).unwrap();
        std::fs::write(robots.join("urdf/one_arm.urdf"), sample("urdf/one_arm.urdf")).unwrap();
        std::fs::create_dir_all(dir.join("lessons")).unwrap();
        let file = dir.join("lessons/arm.json");
        std::fs::write(&file, ARM_LESSON).unwrap();
        let mut app = JaclabApp::headless().unwrap();
        app.open_lesson(file.to_str().unwrap(), 2);
        assert!(app.error().is_none(), "{:?}", app.error());
        assert_eq!(app.robot.chain.dof_count(), 6);
        assert_eq!(app.state().q, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
        assert!(app.state().robot.ends_with("one_arm.urdf"), "{}", app.state().robot);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
