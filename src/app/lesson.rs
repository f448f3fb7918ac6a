//! A lesson being followed: which lesson and step, the student's answer in progress, moving
//! between steps (a step sets robot, pose, kind, overlays, camera and construction step; the
//! student may then change anything, and *back to the step* restores it), lessons fetched by
//! URL, and the page contract's `lesson()` / `answer()`.

use serde_json::{Value, json};

use super::JaclabApp;
use super::viewport::CameraControl;
use crate::lesson::{BUILTIN_LESSONS, Given, Lesson, Live, QuestionKind, Verdict};
use crate::robots::remote::resolve_url;

/// A lesson open in the app.
#[derive(Debug, Clone)]
pub struct LessonRun {
    /// The lesson.
    pub lesson: Lesson,
    /// The step shown, from 1.
    pub step: usize,
    /// The numeric answer being typed.
    pub typed: String,
    /// The choices or joints picked (index from 0).
    pub picked: Vec<bool>,
    /// The verdict on the last answer to this step's question.
    pub verdict: Option<Verdict>,
    /// The absolute URL it was fetched from (`None` for a built-in or a local file).
    pub url: Option<String>,
    /// The lesson packed for a link (`#lessondata=`), when it came without a file: by such a
    /// link, from the editor, or as an object through `set({lesson})`.
    pub data: Option<String>,
}

/// A lesson on its way by URL.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct PendingLesson {
    /// The absolute URL fetched.
    pub url: String,
    /// As the link gave it.
    pub as_given: String,
    /// The step to open at.
    pub step: usize,
    /// More of the link, applied once the lesson has set its step.
    pub rest: String,
}

impl JaclabApp {
    /// Opens the lesson `name` (a built-in name, or a URL relative to the page or absolute)
    /// at `step` (from 1). A lesson by URL is fetched first (web). On failure everything stays
    /// as it was and the reason is shown.
    pub fn open_lesson(&mut self, name: &str, step: usize) {
        if let Err(e) = self.try_open_lesson(name, step) {
            self.error = Some(e);
        }
    }

    fn try_open_lesson(&mut self, name: &str, step: usize) -> Result<(), String> {
        if self.lesson.as_ref().is_some_and(|run| run.lesson.name == name && run.data.is_none()) {
            return self.go_to_step(step);
        }
        if BUILTIN_LESSONS.iter().any(|(n, _)| *n == name) {
            let lesson = Lesson::builtin(name).map_err(|e| e.to_string())?;
            return self.show_lesson(lesson, step, None);
        }
        let lower = name.to_ascii_lowercase();
        let looks_like_a_link = name.contains('/') || lower.ends_with(".json") || lower.starts_with("http");
        if !looks_like_a_link {
            let known: Vec<&str> = BUILTIN_LESSONS.iter().map(|(n, _)| *n).collect();
            return Err(format!(
                "no built-in lesson '{name}' (built-in: {}); a lesson of your own opens by its URL",
                known.join(", ")
            ));
        }
        #[cfg(not(target_arch = "wasm32"))]
        if !lower.starts_with("http") && std::path::Path::new(name).is_file() {
            let text = std::fs::read_to_string(name).map_err(|e| format!("could not read lesson '{name}': {e}"))?;
            let lesson = Lesson::parse(name, &text).map_err(|e| e.to_string())?;
            return self.show_lesson(lesson, step, None);
        }
        let url = if lower.starts_with("http://") || lower.starts_with("https://") {
            name.to_owned()
        } else {
            self.page_address
                .as_deref()
                .and_then(|page| resolve_url(page, name))
                .ok_or_else(|| format!("the lesson '{name}' is relative, and there is no page to resolve it against"))?
        };
        if self.pending_lesson.as_ref().is_some_and(|p| p.url == url) {
            return Ok(());
        }
        self.fetch_requests.push(url.clone());
        self.pending_lesson = Some(PendingLesson { url, as_given: name.to_owned(), step, rest: String::new() });
        Ok(())
    }

    /// A fetch finished that may be the lesson on its way; returns whether it was (the page
    /// hands each answer here first, then to [`JaclabApp::fetched`]).
    pub fn lesson_fetched(&mut self, url: &str, result: &Result<Vec<u8>, String>) -> bool {
        let Some(pending) = self.pending_lesson.take_if(|p| p.url == url) else { return false };
        let opened = result
            .as_ref()
            .map_err(|e| format!("could not fetch the lesson {url}: {e}"))
            .and_then(|bytes| {
                let text = std::str::from_utf8(bytes).map_err(|_| format!("the lesson {url} is not UTF-8 text"))?;
                Lesson::parse(&pending.as_given, text).map_err(|e| e.to_string())
            })
            .and_then(|lesson| self.show_lesson(lesson, pending.step, Some(pending.url.clone())));
        match opened {
            Ok(()) if self.step_waiting_for_robot.is_some() => self.rest_after_robot = pending.rest,
            Ok(()) if !pending.rest.is_empty() => self.apply_hash(&pending.rest),
            Ok(()) => {}
            Err(e) => self.error = Some(e),
        }
        true
    }

    /// Whether a lesson is on its way (the page is not `ready` before it is shown or failed).
    pub fn waiting_for_lesson(&self) -> bool {
        self.pending_lesson.is_some()
    }

    pub(super) fn show_lesson(&mut self, lesson: Lesson, step: usize, url: Option<String>) -> Result<(), String> {
        self.show_lesson_from(lesson, step, url, None)
    }

    /// [`Self::show_lesson`] for a lesson that came without a file, packed as `data`.
    pub(super) fn show_lesson_from(
        &mut self,
        lesson: Lesson,
        step: usize,
        url: Option<String>,
        data: Option<String>,
    ) -> Result<(), String> {
        // Check the step before anything changes.
        lesson.resolve(step).map_err(|e| e.to_string())?;
        let id = match &data {
            Some(data) => super::lesson_record::data_id(data),
            None => self.lesson_id(&lesson.name, url.as_deref()),
        };
        let stored = super::course_link::load_progress(&id, lesson.len());
        let questions = (1..=lesson.len()).filter(|k| lesson.steps[k - 1].question.is_some()).collect();
        self.course.opened(&id, lesson.len(), questions, stored);
        // A link without `step` continues where the student left off.
        let step = match (self.lesson_step_given, self.course.resume_step()) {
            (false, Some(k)) if k <= lesson.len() => k,
            _ => step,
        };
        self.lesson_step_given = true;
        self.lesson =
            Some(LessonRun { lesson, step, typed: String::new(), picked: Vec::new(), verdict: None, url, data });
        self.layout.tab = super::layout::PanelName::Lesson;
        self.go_to_step(step)
    }

    /// The lesson's id for the course page and the progress store: its URL, or the page's
    /// `#lesson=NAME` for a built-in (a file's path natively).
    fn lesson_id(&self, name: &str, url: Option<&str>) -> String {
        match (url, &self.page_address) {
            (Some(url), _) => url.to_owned(),
            (None, Some(page)) if BUILTIN_LESSONS.iter().any(|(n, _)| *n == name) => format!("{page}#lesson={name}"),
            _ => name.to_owned(),
        }
    }

    /// Shows step `step` (from 1) of the open lesson: robot, parameters, pose, kind, frame,
    /// point, overlays, camera, construction step and lit column are the step's.
    pub fn go_to_step(&mut self, step: usize) -> Result<(), String> {
        let Some(run) = self.lesson.as_ref() else { return Err("no lesson is open".to_owned()) };
        let mut state = run.lesson.resolve(step).map_err(|e| e.to_string())?;
        let (question, name) = (run.lesson.steps[step - 1].question.clone(), run.lesson.name.clone());
        self.step_waiting_for_robot = None;
        if self.show_step_robot(&state, step)? == super::lesson_robot::RobotShown::Fetching {
            // The step shows once its robot has arrived (`robot_arrived_for_step`).
            if let Some(run) = self.lesson.as_mut() {
                run.step = step;
                run.verdict = None;
                run.typed.clear();
            }
            return Ok(());
        }
        state.settle(&self.robot.chain, question.as_ref(), &name).map_err(|e| e.to_string())?;
        self.robot.chain.check_q(&state.q).map_err(|e| e.to_string())?;
        self.state.q = state.q;
        self.state.qdot = state.qdot;
        self.state.kind = state.kind;
        self.state.frame = state.frame;
        if let Some(order) = state.row_order {
            self.state.row_order = order;
        }
        self.state.point = state.point;
        self.state.show = state.show;
        self.state.build_step = state.build_step;
        self.lit_column = state.highlight_column;
        self.construction_playing = false;
        self.camera = match state.camera {
            Some([yaw, pitch, zoom]) => CameraControl { yaw, pitch, zoom: zoom.clamp(0.05, 20.0), pan: (0.0, 0.0) },
            None => CameraControl::default(),
        };
        self.rate.running = false;
        self.rate.target = None;
        if let Some(run) = self.lesson.as_mut() {
            if run.step != step {
                run.verdict = None;
                run.typed.clear();
            }
            run.step = step;
            let n = match run.lesson.steps[step - 1].question.as_ref() {
                Some(q) if q.kind == QuestionKind::Joints => self.robot.chain.joints().len(),
                Some(q) => q.choices.len(),
                None => 0,
            };
            if run.picked.len() != n || run.verdict.is_none() {
                run.picked = vec![false; n];
            }
            self.course.step_shown(step);
            self.save_progress();
        }
        self.error = None;
        Ok(())
    }

    /// Closes the lesson (the state stays as it is).
    pub fn close_lesson(&mut self) {
        self.lesson = None;
        self.embed = false;
        if self.layout.tab == super::layout::PanelName::Lesson {
            self.layout.tab = super::layout::PanelName::Joints;
        }
    }

    /// The open lesson.
    pub fn lesson_run(&self) -> Option<&LessonRun> {
        self.lesson.as_ref()
    }

    /// Shows only the lesson and the 3-D view (`&embed=1`, for an `<iframe>`).
    pub fn set_embed(&mut self, embed: bool) {
        self.embed = embed;
    }

    /// Whether only the lesson and the view are shown.
    pub fn embedded(&self) -> bool {
        self.embed && self.lesson.is_some()
    }

    fn live(&self) -> Live<'_> {
        Live {
            chain: &self.robot.chain,
            q: &self.state.q,
            qdot: &self.state.qdot,
            kind: self.state.kind,
            reference: self.reference(),
            rows: self.task_rows(),
            point: nalgebra::Vector3::from(self.state.point),
        }
    }

    /// Checks `given` against the open step's question at the live state, and keeps the verdict.
    pub fn answer(&mut self, given: &Given) -> Result<Verdict, String> {
        let run = self.lesson.as_ref().ok_or("no lesson is open")?;
        let question = run.lesson.steps[run.step - 1].question.as_ref().ok_or("this step asks no question")?;
        let verdict = question.check(given, &self.live())?;
        let (kind, title) = (question.kind.name(), run.lesson.steps[run.step - 1].title.clone());
        let step = run.step;
        if let Some(run) = self.lesson.as_mut() {
            run.verdict = Some(verdict.clone());
        }
        self.course.answered(step, &title, kind, &given.to_string(), verdict.correct);
        self.save_progress();
        Ok(verdict)
    }

    /// `window.jaclab.answer(value)`: `value` as JSON; returns `{correct, explanation}`.
    pub fn answer_json(&mut self, value: &str) -> Result<String, String> {
        let value: Value = serde_json::from_str(value).map_err(|e| format!("answer(): not JSON: {e}"))?;
        let run = self.lesson.as_ref().ok_or("answer(): no lesson is open")?;
        let question =
            run.lesson.steps[run.step - 1].question.as_ref().ok_or("answer(): this step asks no question")?;
        let given = question.read_given(&value, &self.robot.chain).map_err(|e| format!("answer(): {e}"))?;
        // The panel shows what was answered from outside too.
        if let Some(run) = self.lesson.as_mut() {
            match &given {
                Given::Number(x) => run.typed = format!("{x}"),
                Given::Choice(k) => run.picked.iter_mut().enumerate().for_each(|(i, p)| *p = i + 1 == *k),
                Given::Set(set) => run.picked.iter_mut().enumerate().for_each(|(i, p)| *p = set.contains(&(i + 1))),
            }
        }
        let verdict = self.answer(&given)?;
        if let Some(ctx) = &self.ctx {
            ctx.request_repaint();
        }
        Ok(json!({"correct": verdict.correct, "explanation": verdict.explanation}).to_string())
    }

    /// `window.jaclab.lesson()`: `{name, title, step, steps, step_title, question}` with
    /// `question` `null` or `{kind, prompt, answered, correct}` (plus `choices`), or `null`
    /// when no lesson is open.
    pub fn lesson_json(&self) -> String {
        let Some(run) = &self.lesson else { return "null".to_owned() };
        let step = &run.lesson.steps[run.step - 1];
        let question = step.question.as_ref().map(|q| {
            json!({
                "kind": q.kind.name(),
                "prompt": q.prompt,
                "choices": q.choices,
                "answered": run.verdict.is_some(),
                "correct": run.verdict.as_ref().map(|v| v.correct),
            })
        });
        json!({
            "name": run.lesson.name,
            "title": run.lesson.title,
            "step": run.step,
            "steps": run.lesson.len(),
            "step_title": step.title,
            "question": question,
            "embed": self.embedded(),
            "build_step": self.state.build_step,
        })
        .to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::KinematicsError;

    #[test]
    fn steps_set_the_state_and_back_to_the_step_restores_it() {
        let mut app = JaclabApp::headless().unwrap();
        app.open_lesson("note", 1);
        assert!(app.error().is_none(), "{:?}", app.error());
        let lesson = Lesson::builtin("note").unwrap();
        for k in 1..=lesson.len() {
            app.go_to_step(k).unwrap();
            let expected = lesson.resolve(k).unwrap();
            assert_eq!(app.state().robot, expected.robot.label());
            assert_eq!(app.state().q, expected.q, "step {k}");
            assert_eq!(app.state().kind, expected.kind);
            assert_eq!(app.state().show, expected.show);
            assert_eq!(app.state().build_step, expected.build_step);
        }
        app.go_to_step(1).unwrap();
        let at_step = app.state().clone();
        app.state.q[0] += 0.5;
        app.state.kind = crate::kinematics::JacobianKind::Body;
        app.go_to_step(1).unwrap();
        assert_eq!(app.state(), &at_step);
        let v: Value = serde_json::from_str(&app.lesson_json()).unwrap();
        assert_eq!(
            (v["name"].clone(), v["step"].clone(), v["steps"].clone()),
            (json!("note"), json!(1), json!(lesson.len()))
        );
        assert!(app.go_to_step(lesson.len() + 1).is_err());
        assert_eq!(app.lesson_run().unwrap().step, 1);
        app.open_lesson("nosuch", 1);
        assert!(app.error().is_some_and(|e| e.contains("no built-in lesson 'nosuch'")));
        assert_eq!(app.lesson_run().unwrap().lesson.name, "note", "the open lesson stays");
    }

    #[test]
    fn a_lesson_by_url_is_fetched_and_a_bad_one_changes_nothing() {
        let mut app = JaclabApp::headless().unwrap();
        app.set_page_address("http://127.0.0.1:8000/course/index.html");
        let before = app.state().clone();
        app.open_lesson("lessons/mine.json", 2);
        assert_eq!(app.take_fetch_requests(), ["http://127.0.0.1:8000/course/lessons/mine.json"]);
        assert!(app.waiting_for_lesson());
        let bad =
            br#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "b", "robot": "scara", "q": [1]}]}"#;
        assert!(app.lesson_fetched("http://127.0.0.1:8000/course/lessons/mine.json", &Ok(bad.to_vec())));
        assert!(app.error().is_some_and(|e| e.contains("step 1, field 'q'")), "{:?}", app.error());
        assert_eq!(app.state(), &before);
        assert!(app.lesson_run().is_none());
        app.open_lesson("lessons/mine.json", 2);
        let _ = app.take_fetch_requests();
        let good = br#"{"version": 1, "title": "Mine", "steps": [
            {"title": "a", "text": "b", "robot": "scara"},
            {"title": "c", "text": "d", "q": [0, 0.5, 0, 0.1]}]}"#;
        assert!(app.lesson_fetched("http://127.0.0.1:8000/course/lessons/mine.json", &Ok(good.to_vec())));
        assert_eq!(app.lesson_run().map(|r| r.step), Some(2));
        assert_eq!(app.state().q, [0.0, 0.5, 0.0, 0.1]);
        assert!(!app.lesson_fetched("http://elsewhere/x.json", &Err("HTTP 404".to_owned())));
    }

    #[test]
    fn a_lesson_link_restores_what_the_student_changed_after_the_step() {
        let mut app = JaclabApp::headless().unwrap();
        let lesson = Lesson::builtin("note").unwrap();
        let built = lesson.steps.iter().position(|s| s.build_step.is_some()).unwrap() + 1;
        app.open_lesson("note", built);
        assert!(app.state().build_step.is_some());
        app.state.build_step = None;
        app.state.q[0] += 0.25;
        let hash = app.hash();
        assert!(hash.contains("&build=off"), "{hash}");
        let mut other = JaclabApp::headless().unwrap();
        other.apply_hash(&hash);
        assert_eq!(other.state(), app.state());
        assert_eq!(other.lesson_run().map(|r| r.step), Some(built));
    }

    #[test]
    fn set_checks_everything_against_the_step_before_moving() {
        let mut app = JaclabApp::headless().unwrap();
        app.open_lesson("note", 1);
        let before = app.state().clone();
        for bad in [
            r#"{"lesson": "note", "step": 5, "row_order": "xy"}"#,
            r#"{"step": 12, "q": [0, 0, 0, 0]}"#,
            r#"{"step": 3, "build_step": 9}"#,
            r#"{"lesson": "lessons/x.json", "q": [0, 0]}"#,
            r#"{"step": 3, "tip": "tool0"}"#,
        ] {
            assert!(app.set_json(bad).is_err(), "{bad}");
            assert_eq!(app.state(), &before, "{bad} changed nothing");
            assert_eq!(app.lesson_run().map(|r| r.step), Some(1), "{bad}");
        }
        // The step's robot is what q is checked against (step 12 shows the planar arm).
        let planar = Lesson::builtin("note").unwrap().resolve(12).unwrap();
        assert_eq!(planar.robot.label(), "planar2r");
        app.set_json(r#"{"step": 12, "q": [0.1, 0.2], "build_step": 2}"#).unwrap();
        assert_eq!((app.state().q.clone(), app.state().build_step), (vec![0.1, 0.2], Some(2)));
    }

    #[test]
    fn the_rest_of_a_link_waits_for_its_lesson_and_a_refused_b_step_shows_no_matrix() {
        let mut app = JaclabApp::headless().unwrap();
        app.set_page_address("http://127.0.0.1:8000/index.html");
        app.apply_hash("lesson=lessons/mine.json&step=2&q=0.5,0.25,0,0");
        let _ = app.take_fetch_requests();
        let good = br#"{"version": 1, "title": "Mine", "steps": [
            {"title": "a", "text": "b", "robot": "scara"},
            {"title": "c", "text": "d", "q": [0, 0.5, 0, 0.1]}]}"#;
        assert!(app.lesson_fetched("http://127.0.0.1:8000/lessons/mine.json", &Ok(good.to_vec())));
        assert_eq!(app.state().q, [0.5, 0.25, 0.0, 0.0], "the link's pose, applied after the step's");
        // The planar arm keeps θ = 0 (ZYZ): the B(α) step is refused, and no matrix is shown.
        app.set_json(r#"{"robot": "planar2r", "q": [0.3, 1.2], "kind": "analytical-zyz", "build_step": 3}"#).unwrap();
        assert!(matches!(app.shown_matrix(), Err(KinematicsError::RepresentationSingular { .. })));
        app.set_json(r#"{"build_step": 2}"#).unwrap();
        let (j, filled) = app.shown_matrix().unwrap();
        assert_eq!(filled, [true, true]);
        assert_eq!(app.shown_kind(), crate::kinematics::JacobianKind::Geometric, "the geometric columns so far");
        assert_eq!(j, app.robot.chain.geometric_jacobian(&[0.3, 1.2]).unwrap());
    }
}
