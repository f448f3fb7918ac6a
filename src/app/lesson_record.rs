//! The editor's side of the app: the view recorded as a lesson step (robot, pose, rates, kind,
//! frame, point, row order, overlays, camera, construction step, lit column), answers computed at
//! a recorded step, and lessons that come without a file: a `#lessondata=` link, a lesson JSON
//! opened or set as an object (`set({lesson})`), the editor's draft tried out.

use super::JaclabApp;
use super::export::{ExportFile, file_stem};
use super::robot_source::{RobotSource, UrdfOrigin};
use crate::lesson::draft::Draft;
use crate::lesson::{Lesson, RobotLink, Step, StepRobot, share};

/// The progress-store and course-page id of a lesson without a file: `lessondata:` and a
/// 64-bit FNV-1a hash of its packed text (the same lesson, the same id, on any page).
pub(super) fn data_id(data: &str) -> String {
    let hash = data.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3));
    format!("lessondata:{hash:016x}")
}

/// Where a lesson names a robot opened from files on this computer: `../robots/PATH` (the
/// lesson in `lessons/`, the robot's folder in `robots/` beside it on the course site).
pub(super) fn upload_link(urdf_in_upload: &str) -> String {
    format!("../robots/{}", urdf_in_upload.trim_start_matches('/'))
}

/// What a lecturer must do for a step recorded on a robot opened from files, or `None`.
pub(super) fn hosting_note(step: &Step) -> Option<String> {
    let Some(StepRobot::Link(link)) = &step.robot else { return None };
    let inside = link.urdf.strip_prefix("../robots/")?;
    let folder = inside.split('/').next().unwrap_or(inside);
    Some(format!(
        "This robot came from files on this computer: the lesson names it as {}. On the course site, put the \
         folder '{folder}' into robots/ beside the folder of the lesson file (lessons/arm.json next to \
         robots/{folder}/).",
        link.urdf
    ))
}

/// What a shareable link for a lesson is, or why there is none.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LessonLink {
    /// The link (the page's address natively left out: `#lessondata=…`).
    Link(String),
    /// The packed lesson is longer than [`share::MAX_LINK_CHARS`].
    TooLong {
        /// Its length.
        chars: usize,
    },
}

impl JaclabApp {
    /// The view as a lesson step titled `title` with `text`: everything a step can hold.
    /// A robot opened from files on this computer cannot be named by a lesson: the reason says
    /// how to host it.
    pub fn step_from_view(&self, title: &str, text: &str) -> Result<Step, String> {
        let (robot, params) = match &self.source {
            RobotSource::Builtin(b) => {
                let params = b.params.iter().zip(&self.state.params).map(|(p, v)| (p.name.to_owned(), *v)).collect();
                (StepRobot::Builtin(b), params)
            }
            RobotSource::Defined(d) => (StepRobot::Defined(d.clone()), Vec::new()),
            RobotSource::Urdf(u) => {
                let urdf = match &u.origin {
                    UrdfOrigin::Url { remote, .. } => remote.url().to_owned(),
                    UrdfOrigin::File(path) => path.to_string_lossy().into_owned(),
                    UrdfOrigin::Folder(dir) => dir.join(&u.urdf).to_string_lossy().into_owned(),
                    // Files from this computer: named where the course will host them,
                    // `robots/` beside the lesson's folder (`hosting_note` says so).
                    UrdfOrigin::Upload(_) => upload_link(&u.urdf),
                };
                let packages = match &u.origin {
                    UrdfOrigin::Url { remote, .. } => remote.packages().to_vec(),
                    _ => Vec::new(),
                };
                let link = RobotLink { urdf, base: Some(u.base.clone()), tip: Some(u.tip.clone()), packages };
                (StepRobot::Link(link), Vec::new())
            }
        };
        Ok(Step {
            title: title.to_owned(),
            text: text.to_owned(),
            robot: Some(robot),
            params,
            q: Some(self.state.q.clone()),
            qdot: Some(self.state.qdot.clone()),
            kind: Some(self.state.kind),
            frame: Some(self.state.frame),
            row_order: Some(self.state.row_order),
            point: Some(self.state.point),
            show: Some(self.state.show),
            camera: Some([self.camera.yaw, self.camera.pitch, self.camera.zoom]),
            build_step: self.state.build_step,
            highlight_column: self.lit_column.map(|c| c + 1),
            question: None,
        })
    }

    /// The answer of step `number`'s question (from 1) computed at the step as recorded (not at
    /// what is shown now), as the student would read it.
    pub fn answer_at_step(&self, lesson: &Lesson, number: usize) -> Result<String, String> {
        let question = lesson
            .steps
            .get(number.wrapping_sub(1))
            .and_then(|s| s.question.as_ref())
            .ok_or("the step asks nothing")?;
        let mut state = lesson.resolve(number).map_err(|e| e.to_string())?;
        let chain = self
            .step_chain(&state)?
            .ok_or("the step's robot is by link: show the step once, and its answer is computed")?;
        state.settle(&chain, Some(question), &lesson.name).map_err(|e| e.to_string())?;
        question.expected(&state.live(&chain)).map(|a| question.answer_text(&a))
    }

    /// Opens the lesson packed in a `#lessondata=` link at `step`.
    pub fn open_lesson_data(&mut self, data: &str, step: usize) -> Result<(), String> {
        if self.lesson.as_ref().is_some_and(|run| run.data.as_deref() == Some(data)) {
            return self.go_to_step(step);
        }
        let lesson = share::lesson_from_link("the lesson in the link", data).map_err(|e| e.to_string())?;
        self.show_lesson_from(lesson, step, None, Some(data.to_owned()))
    }

    /// Opens a lesson file's `text` (opened from this computer, or set as an object by the
    /// page), named `name`, at `step`; it travels in the page's link as `#lessondata=`.
    pub fn open_lesson_text(&mut self, name: &str, text: &str, step: usize) -> Result<(), String> {
        let lesson = Lesson::parse(name, text).map_err(|e| e.to_string())?;
        self.show_packed(lesson, step)
    }

    /// Shows the editor's draft as the lesson, at step `number` (from 1), as a student sees it.
    pub(super) fn try_draft(&mut self, draft: &Draft, number: usize) -> Result<(), String> {
        let lesson = draft.lesson(&draft.title).map_err(|e| e.to_string())?;
        self.show_packed(lesson, number)
    }

    /// Shows `lesson`, which came without a file, at `step`: packed for the page's link, and
    /// when it is the lesson already open (the same packed text), only moved to the step, so
    /// the student's progress stays.
    fn show_packed(&mut self, lesson: Lesson, step: usize) -> Result<(), String> {
        let data = share::encode(&lesson.to_json());
        if self.lesson.as_ref().is_some_and(|run| run.data.as_deref() == Some(data.as_str())) {
            return self.go_to_step(step);
        }
        self.show_lesson_from(lesson, step, None, Some(data))
    }

    /// The draft as a file to download (`TITLE.json`).
    pub(super) fn download_draft(&mut self, draft: &Draft) -> Result<(), String> {
        // Only a draft that reads back as a lesson is offered.
        draft.lesson(&draft.title).map_err(|e| e.to_string())?;
        let mut stem = file_stem(&draft.title);
        if stem.is_empty() {
            stem = "lesson".to_owned();
        }
        self.deliver(ExportFile {
            name: format!("{stem}.json"),
            mime: "application/json",
            bytes: draft.to_json().into_bytes(),
        });
        Ok(())
    }

    /// A link that holds the whole draft, or its length when it is too long for one.
    pub fn draft_link(&self, draft: &Draft) -> Result<LessonLink, String> {
        let lesson = draft.lesson(&draft.title).map_err(|e| e.to_string())?;
        let data = share::encode(&lesson.to_json());
        if data.len() > share::MAX_LINK_CHARS {
            return Ok(LessonLink::TooLong { chars: data.len() });
        }
        let fragment = format!("#lessondata={data}");
        #[cfg(target_arch = "wasm32")]
        {
            Ok(LessonLink::Link(super::web::page_address() + &fragment))
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            Ok(LessonLink::Link(fragment))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_lesson_has_the_same_id() {
        assert_eq!(data_id("abc"), data_id("abc"));
        assert_ne!(data_id("abc"), data_id("abd"));
        // FNV-1a's published value for "a".
        assert_eq!(data_id("a"), "lessondata:af63dc4c8601ec8c");
    }
}
