//! Lessons: guided walks through the seed note, as JSON files (schema in
//! `assets/lessons/README.md`). A lesson is data; the app's lesson panel shows it and the CLI's
//! `jaclab lesson` renders it to slides.
//!
//! Parsing checks everything before a lesson is shown: every field of every step (which step,
//! which field, why), robot names and parameters, the pose's length for the step's robot, the
//! construction step's range, and every question. [`Lesson::resolve`] then gives the full state
//! of step `k`, folding steps 1 … k (a step says only what changes).

pub mod compute;
pub mod draft;
pub mod formula;
pub mod markdown;
pub mod question;
pub mod question_form;
mod read;
pub mod robot;
pub mod share;
mod write;

use serde_json::Value;

#[cfg(test)]
use crate::robots::builtin;

use crate::kinematics::conventions::RowOrder;
use crate::kinematics::{JacobianKind, ReferenceFrame};
use crate::render::show::Show;
pub use question::{Answer, Compute, Given, Live, Question, QuestionKind, Verdict};
pub(crate) use read::Fields;
use read::parse_step;
pub use robot::{RobotLink, StepRobot};
pub(crate) use write::file_json;

/// The lessons compiled in: `(name, JSON text)`.
pub const BUILTIN_LESSONS: &[(&str, &str)] = &[("note", include_str!("../../assets/lessons/note.json"))];

/// The largest lesson file accepted (bytes).
pub const MAX_LESSON_BYTES: usize = 4 * 1024 * 1024;

/// Why a lesson file cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LessonError {
    /// Not JSON.
    #[error("lesson '{name}' is not valid JSON: {reason}")]
    Json {
        /// The lesson's name or URL.
        name: String,
        /// serde_json's message (with line and column).
        reason: String,
    },
    /// Larger than [`MAX_LESSON_BYTES`].
    #[error("lesson '{name}' is {bytes} bytes; lessons are at most {MAX_LESSON_BYTES} bytes")]
    TooLarge {
        /// The lesson's name or URL.
        name: String,
        /// Its size.
        bytes: usize,
    },
    /// A field is missing or wrong.
    #[error("lesson '{name}', {place}: {reason}")]
    Field {
        /// The lesson's name or URL.
        name: String,
        /// `step 3, field 'q'` or `field 'version'`.
        place: String,
        /// What is wrong.
        reason: String,
    },
    /// No built-in lesson has this name.
    #[error("no built-in lesson '{name}' (built-in: {known}); a lesson of your own opens by its URL or file")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The built-in names.
        known: String,
    },
    /// A step's robot is by link and its URDF has not been read.
    #[error("step {step}'s robot is by link ({urdf}): its chain is known once its URDF is read")]
    RobotByLink {
        /// The step.
        step: usize,
        /// The robot's label.
        urdf: String,
    },
    /// A step number out of range.
    #[error("lesson '{name}' has steps 1 to {steps}; there is no step {step}")]
    NoSuchStep {
        /// The lesson.
        name: String,
        /// The step asked for.
        step: usize,
        /// How many there are.
        steps: usize,
    },
}

/// One step as written in the file (absent fields keep the previous step's value).
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The step's title.
    pub title: String,
    /// Its text (markdown subset, see [`markdown`]).
    pub text: String,
    /// The robot (a built-in, a defined robot or a robot by link).
    pub robot: Option<StepRobot>,
    /// Parameter values by name (built-ins).
    pub params: Vec<(String, f64)>,
    /// Joint values.
    pub q: Option<Vec<f64>>,
    /// Joint rates.
    pub qdot: Option<Vec<f64>>,
    /// The Jacobian shown.
    pub kind: Option<JacobianKind>,
    /// Axes of the geometric Jacobian.
    pub frame: Option<ReferenceFrame>,
    /// The order the matrix's rows are shown in (`vw` or `wv`).
    pub row_order: Option<RowOrder>,
    /// Reference point, tool coordinates.
    pub point: Option<[f64; 3]>,
    /// Overlays.
    pub show: Option<Show>,
    /// `[yaw, pitch, distance factor]`.
    pub camera: Option<[f64; 3]>,
    /// Construction step, 1-based.
    pub build_step: Option<usize>,
    /// Lit column, 1-based.
    pub highlight_column: Option<usize>,
    /// A question.
    pub question: Option<Question>,
}

/// A parsed, checked lesson.
#[derive(Debug, Clone, PartialEq)]
pub struct Lesson {
    /// Its name (a built-in's name, or the URL / file it came from).
    pub name: String,
    /// Its title.
    pub title: String,
    /// One paragraph about it.
    pub description: String,
    /// The steps, at least one.
    pub steps: Vec<Step>,
}

/// Everything a step shows: the file's step with every carried-over value filled in.
#[derive(Debug, Clone)]
pub struct StepState {
    /// Step number, 1-based.
    pub number: usize,
    /// The robot.
    pub robot: StepRobot,
    /// A built-in's parameter values, in its parameter order (empty for other robots).
    pub params: Vec<f64>,
    /// Joint values (empty for a robot by link whose steps gave none: its start pose, filled
    /// in by [`StepState::settle`] once its chain is known).
    pub q: Vec<f64>,
    /// Joint rates (empty like `q`: zeros).
    pub qdot: Vec<f64>,
    /// The Jacobian shown.
    pub kind: JacobianKind,
    /// Axes of the geometric Jacobian.
    pub frame: ReferenceFrame,
    /// The rows' order shown (`None`: as the student has it).
    pub row_order: Option<RowOrder>,
    /// Reference point (tool coordinates).
    pub point: [f64; 3],
    /// Overlays.
    pub show: Show,
    /// `[yaw, pitch, distance factor]`, or the default view.
    pub camera: Option<[f64; 3]>,
    /// Construction step, 1-based, or off.
    pub build_step: Option<usize>,
    /// Lit column, 0-based (the file counts from 1).
    pub highlight_column: Option<usize>,
}

impl StepState {
    /// The step's chain (its robot with its parameters); a robot by link has none before its
    /// URDF is read.
    pub fn chain(&self) -> Result<crate::kinematics::Chain, LessonError> {
        match self.robot.chain(&self.params) {
            Some(chain) => chain.map_err(|reason| LessonError::Field {
                name: String::new(),
                place: format!("step {}, field 'robot'", self.number),
                reason,
            }),
            None => Err(LessonError::RobotByLink { step: self.number, urdf: self.robot.label() }),
        }
    }

    /// The step's live state on `chain` (its chain), as its question is checked at the step.
    pub fn live<'a>(&'a self, chain: &'a crate::kinematics::Chain) -> Live<'a> {
        Live {
            chain,
            q: &self.q,
            qdot: &self.qdot,
            kind: self.kind,
            reference: self.reference(),
            rows: self.robot.task_rows(),
            point: nalgebra::Vector3::from(self.point),
        }
    }

    /// Fills in what waits for the chain (a robot by link's start pose and zero rates) and
    /// checks the step against it: pose and rate lengths, construction step, lit column and
    /// the question's joints. `lesson` names the lesson in errors.
    pub fn settle(
        &mut self,
        chain: &crate::kinematics::Chain,
        question: Option<&Question>,
        lesson: &str,
    ) -> Result<(), LessonError> {
        let err = |field: &str, reason: String| LessonError::Field {
            name: lesson.to_owned(),
            place: format!("step {}, field '{field}'", self.number),
            reason,
        };
        let n = chain.dof_count();
        let robot = self.robot.label();
        if self.q.is_empty() {
            self.q = crate::robots::start_pose(chain);
        }
        if self.qdot.is_empty() {
            self.qdot = vec![0.0; n];
        }
        if self.q.len() != n {
            return Err(err(
                "q",
                format!("{robot} has {n} joints ({}); got {} values", chain.dof_names().join(", "), self.q.len()),
            ));
        }
        if self.qdot.len() != n {
            return Err(err("qdot", format!("{robot} has {n} joints; got {} rates", self.qdot.len())));
        }
        let steps_of_kind = chain.joints().len() + usize::from(self.kind.euler_convention().is_some());
        if let Some(b) = self.build_step
            && b > steps_of_kind
        {
            return Err(err(
                "build_step",
                format!("{} kind on {robot} has construction steps 1 to {steps_of_kind}", self.kind.name()),
            ));
        }
        if let Some(c) = self.highlight_column
            && c >= n
        {
            return Err(err("highlight_column", format!("{robot} has columns 1 to {n}")));
        }
        if let Some(question) = question {
            question.check_fits(n).map_err(|reason| err("question", reason))?;
        }
        Ok(())
    }

    /// The step's reference (frame and point) for its kind, as the app applies it.
    pub fn reference(&self) -> crate::kinematics::jacobian::GeometricReference {
        use crate::kinematics::jacobian::GeometricReference;
        let point = nalgebra::Vector3::from(self.point);
        match self.kind {
            JacobianKind::Geometric => GeometricReference { frame: self.frame, point_in_tool: point },
            JacobianKind::AnalyticalZyz | JacobianKind::AnalyticalRpy => {
                GeometricReference { frame: ReferenceFrame::Base, point_in_tool: point }
            }
            _ => GeometricReference::default(),
        }
    }
}

impl Lesson {
    /// A built-in lesson by name.
    pub fn builtin(name: &str) -> Result<Self, LessonError> {
        let known = || BUILTIN_LESSONS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ");
        let (_, text) = BUILTIN_LESSONS
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| LessonError::Unknown { name: name.to_owned(), known: known() })?;
        Self::parse(name, text)
    }

    /// Parses and checks a lesson file; `name` names it in errors and in `lesson()`.
    pub fn parse(name: &str, text: &str) -> Result<Self, LessonError> {
        if text.len() > MAX_LESSON_BYTES {
            return Err(LessonError::TooLarge { name: name.to_owned(), bytes: text.len() });
        }
        let value: Value = serde_json::from_str(text)
            .map_err(|e| LessonError::Json { name: name.to_owned(), reason: e.to_string() })?;
        let object = value.as_object().ok_or_else(|| LessonError::Field {
            name: name.to_owned(),
            place: "the file".to_owned(),
            reason: "must be a JSON object with version, title and steps".to_owned(),
        })?;
        let f = Fields { lesson: name, place: String::new(), object };
        f.only(&["version", "title", "description", "steps"])?;
        match f.get("version") {
            Some(Value::Number(n)) if n.as_u64() == Some(1) => {}
            Some(other) => return Err(f.error("version", format!("this app reads version 1, not {other}"))),
            None => return Err(f.error("version", "is required (1)")),
        }
        let steps = match f.get("steps") {
            Some(Value::Array(items)) if !items.is_empty() => {
                items.iter().enumerate().map(|(i, v)| parse_step(name, i, v)).collect::<Result<Vec<_>, _>>()?
            }
            Some(Value::Array(_)) => return Err(f.error("steps", "must hold at least one step")),
            Some(_) => return Err(f.error("steps", "must be an array of steps")),
            None => return Err(f.error("steps", "is required")),
        };
        let lesson = Self {
            name: name.to_owned(),
            title: f.required_string("title")?,
            description: f.string("description")?.unwrap_or_default(),
            steps,
        };
        // Resolving every step checks robots, parameters, pose lengths and ranges.
        let mut state = None;
        for k in 0..lesson.steps.len() {
            state = Some(lesson.next_state(state.as_ref(), k)?);
        }
        Ok(lesson)
    }

    /// The number of steps.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Never true for a parsed lesson.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The full state of step `number` (1-based).
    pub fn resolve(&self, number: usize) -> Result<StepState, LessonError> {
        if number == 0 || number > self.steps.len() {
            return Err(LessonError::NoSuchStep { name: self.name.clone(), step: number, steps: self.steps.len() });
        }
        let mut state = None;
        for k in 0..number {
            state = Some(self.next_state(state.as_ref(), k)?);
        }
        state.ok_or(LessonError::NoSuchStep { name: self.name.clone(), step: number, steps: self.steps.len() })
    }

    /// Resolves step `number` (from 1) and settles it on `chain`, the chain its robot has
    /// (the app and `jaclab lesson` call this for a robot by link once its URDF is read).
    pub fn resolve_on(&self, number: usize, chain: &crate::kinematics::Chain) -> Result<StepState, LessonError> {
        let mut state = self.resolve(number)?;
        state.settle(chain, self.steps[number - 1].question.as_ref(), &self.name)?;
        Ok(state)
    }

    fn next_state(&self, previous: Option<&StepState>, k: usize) -> Result<StepState, LessonError> {
        let step = &self.steps[k];
        let err = |field: &str, reason: String| LessonError::Field {
            name: self.name.clone(),
            place: format!("step {}, field '{field}'", k + 1),
            reason,
        };
        let Some(robot) = step.robot.clone().or_else(|| previous.map(|p| p.robot.clone())) else {
            return Err(err("robot", "the first step must name a robot".to_owned()));
        };
        let same_robot = previous.is_some_and(|p| p.robot == robot);
        let mut params = match (previous, robot.builtin()) {
            (Some(p), Some(_)) if same_robot => p.params.clone(),
            (_, Some(b)) => b.defaults(),
            (_, None) => Vec::new(),
        };
        if let Some(b) = robot.builtin() {
            for (name, value) in &step.params {
                let Some(i) = b.params.iter().position(|p| p.name == name) else {
                    let known: Vec<&str> = b.params.iter().map(|p| p.name).collect();
                    return Err(err(
                        "params",
                        format!("{} has no parameter '{name}' (it has: {})", b.name, known.join(", ")),
                    ));
                };
                params[i] = *value;
            }
        } else if !step.params.is_empty() {
            return Err(err("params", "parameters belong to built-in robots; edit the definition instead".to_owned()));
        }
        let chain = robot.chain(&params).transpose().map_err(|reason| err("robot", reason))?;
        let home = match (robot.builtin(), &chain) {
            (Some(b), Some(c)) => b.poses.first().map(|(_, q)| q.to_vec()).unwrap_or_else(|| vec![0.0; c.dof_count()]),
            (None, Some(c)) => crate::robots::start_pose(c),
            (_, None) => Vec::new(),
        };
        let q = match (&step.q, previous) {
            (Some(q), _) => q.clone(),
            (None, Some(p)) if same_robot => p.q.clone(),
            _ => home,
        };
        let qdot = match (&step.qdot, previous) {
            (Some(v), _) => v.clone(),
            (None, Some(p)) if same_robot => p.qdot.clone(),
            _ => chain.as_ref().map_or_else(|| vec![0.0; q.len()], |c| vec![0.0; c.dof_count()]),
        };
        let mut state = StepState {
            number: k + 1,
            robot,
            params,
            q,
            qdot,
            kind: step.kind.or(previous.map(|p| p.kind)).unwrap_or(JacobianKind::Geometric),
            frame: step.frame.or(previous.map(|p| p.frame)).unwrap_or_default(),
            row_order: step.row_order.or(previous.and_then(|p| p.row_order)),
            point: step.point.or(previous.map(|p| p.point)).unwrap_or([0.0; 3]),
            show: step.show.or(previous.map(|p| p.show)).unwrap_or(Show { arm: true, axes: true, ..Show::default() }),
            camera: step.camera,
            build_step: step.build_step,
            highlight_column: step.highlight_column.map(|c| c - 1),
        };
        if let Some(chain) = &chain {
            state.settle(chain, step.question.as_ref(), &self.name)?;
        }
        Ok(state)
    }

    /// Whether any step shows a robot by link (checked in full only once its URDF is read).
    pub fn has_robots_by_link(&self) -> bool {
        self.steps.iter().any(|s| matches!(s.robot, Some(StepRobot::Link(_))))
    }

    /// The lesson as a file (`"version": 1`): what [`Lesson::parse`] reads back to the same
    /// lesson. Numbers keep every digit.
    pub fn to_json(&self) -> String {
        file_json(&self.title, &self.description, &self.steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"{"version": 1, "title": "t", "steps": [
        {"title": "a", "text": "x", "robot": "scara", "kind": "spatial", "build_step": 2},
        {"title": "b", "text": "y", "q": [0.1, "pi/4", 0, 0.2]},
        {"title": "c", "text": "z", "robot": "planar2r", "show": ["arm", "screws"]}
    ]}"#;

    #[test]
    fn steps_carry_over_and_resolve_the_same_from_any_start() {
        let lesson = Lesson::parse("small", SMALL).unwrap();
        assert_eq!(lesson.len(), 3);
        let s1 = lesson.resolve(1).unwrap();
        assert_eq!((s1.robot.label().as_str(), s1.kind, s1.build_step), ("scara", JacobianKind::Spatial, Some(2)));
        assert_eq!(s1.q, builtin::find("scara").unwrap().poses[0].1);
        let s2 = lesson.resolve(2).unwrap();
        assert_eq!(s2.q, [0.1, std::f64::consts::FRAC_PI_4, 0.0, 0.2]);
        assert_eq!((s2.kind, s2.build_step), (JacobianKind::Spatial, None), "kind carries, build step does not");
        let s3 = lesson.resolve(3).unwrap();
        assert_eq!(s3.q, builtin::find("planar2r").unwrap().poses[0].1, "a new robot starts at its home pose");
        assert!(s3.show.screws && !s3.show.axes);
        assert!(matches!(lesson.resolve(4), Err(LessonError::NoSuchStep { step: 4, steps: 3, .. })));
        assert!(lesson.resolve(0).is_err());
    }

    #[test]
    fn a_bad_file_names_the_step_and_the_field() {
        let cases = [
            ("{", "not valid JSON"),
            (r#"{"version": 2, "title": "t", "steps": []}"#, "field 'version'"),
            (r#"{"version": 1, "title": "t", "steps": []}"#, "at least one step"),
            (r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x"}]}"#, "must name a robot"),
            (
                r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x", "robot": "r2d2"}]}"#,
                "unknown robot 'r2d2'",
            ),
            (
                r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x", "robot": "scara", "q": [1, 2]}]}"#,
                "step 1, field 'q': scara has 4 joints",
            ),
            (
                r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x", "robot": "scara"}, {"title": "b", "text": "y", "qq": 1}]}"#,
                "step 2, field 'qq': unknown field",
            ),
            (
                r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x", "robot": "scara", "build_step": 5}]}"#,
                "construction steps 1 to 4",
            ),
            (
                r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x", "robot": "scara", "params": {"l9": 1}}]}"#,
                "no parameter 'l9'",
            ),
            (
                r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x", "robot": "scara", "show": ["glitter"]}]}"#,
                "field 'show'",
            ),
            (
                r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x", "robot": "scara", "q": [1, 2, "lots", 3]}]}"#,
                "field 'q'",
            ),
            (
                r#"{"version": 1, "title": "t", "steps": [{"text": "x", "robot": "scara"}]}"#,
                "step 1, field 'title': is required",
            ),
        ];
        for (text, expected) in cases {
            let e = Lesson::parse("bad", text).unwrap_err().to_string();
            assert!(e.contains(expected), "{text}\n→ {e}");
        }
        assert!(matches!(Lesson::builtin("nope"), Err(LessonError::Unknown { .. })));
    }

    #[test]
    fn steps_on_defined_robots_and_robots_by_link_read_back_from_their_json() {
        let text = r#"{"version": 1, "title": "t", "steps": [
            {"title": "a", "text": "x", "robot": {"def": "dh;standard;two;r,0.5,0,0,0;r,0.4,0,0,0"}, "row_order": "wv",
             "question": {"kind": "numeric", "prompt": "?", "compute": "tool:x", "significant_figures": 3}},
            {"title": "b", "text": "y", "robot": {"urdf": "robots/arm.urdf", "base": "base_link", "tip": "tool0",
             "packages": "arm=robots/arm"}, "q": [0, 1, 2]},
            {"title": "c", "text": "z", "robot": "scara", "params": {"l1": 0.5}, "camera": [0.1, 0.2, 1.5],
             "highlight_column": 2, "build_step": 3, "point": [0, 0, 0.1], "show": ["arm", "screws"]}
        ]}"#;
        let lesson = Lesson::parse("t", text).unwrap();
        let s1 = lesson.resolve(1).unwrap();
        assert_eq!((s1.robot.label().as_str(), s1.q.as_slice()), ("defined:two", [0.0, 0.0].as_slice()));
        assert_eq!(s1.row_order, Some(RowOrder::AngularFirst));
        let s2 = lesson.resolve(2).unwrap();
        let StepRobot::Link(link) = &s2.robot else { panic!("{:?}", s2.robot) };
        assert_eq!((link.tip.as_deref(), link.packages_text().as_str()), (Some("tool0"), "arm=robots/arm"));
        assert_eq!(s2.row_order, Some(RowOrder::AngularFirst), "the row order carries over");
        assert!(matches!(s2.chain(), Err(LessonError::RobotByLink { step: 2, .. })));
        assert!(lesson.has_robots_by_link());
        let back = Lesson::parse("t", &lesson.to_json()).unwrap();
        assert_eq!(back.steps, lesson.steps);
        assert_eq!(back.steps[1].robot, lesson.steps[1].robot);
        // Settling on a chain of the wrong size names the step and field.
        let three = builtin::find("planar2r").unwrap().chain(&[]).unwrap();
        let e = lesson.resolve_on(2, &three).unwrap_err().to_string();
        assert!(e.contains("step 2, field 'q'") && e.contains("2 joints"), "{e}");
        for (robot, says) in [
            (r#"{"def": "dh;standard;x;r,0,zero,0,0"}"#, "field 'def'"),
            (r#"{"urdf": "a.urdf", "def": "dh;standard;x;r,0,0,0,0"}"#, "exactly one of"),
            (r#"{"def": "dh;standard;x;r,0,0,0,0", "tip": "t"}"#, "belongs to a robot by link"),
            (r#"{"urdf": "a.urdf", "packages": {"p": 3}}"#, "non-empty URL"),
            (r#"{"urdf": "a.urdf", "colour": 1}"#, "unknown field"),
            (r#"7"#, "must be a built-in's name or an object"),
        ] {
            let text = format!(
                r#"{{"version": 1, "title": "t", "steps": [{{"title": "a", "text": "x", "robot": {robot}}}]}}"#
            );
            let e = Lesson::parse("bad", &text).unwrap_err().to_string();
            assert!(e.contains(says), "{robot} → {e}");
        }
        let params_on_defined = r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "x",
            "robot": {"def": "dh;standard;x;r,0,0,0,0"}, "params": {"l1": 1}}]}"#;
        assert!(Lesson::parse("bad", params_on_defined).unwrap_err().to_string().contains("built-in robots"));
    }

    #[test]
    fn the_built_in_lessons_parse() {
        for (name, _) in BUILTIN_LESSONS {
            let lesson = Lesson::builtin(name).unwrap();
            assert!(lesson.len() >= 20, "{name} has {} steps", lesson.len());
        }
    }
}
