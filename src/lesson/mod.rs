//! Lessons: guided walks through the seed note, as JSON files (schema in
//! `assets/lessons/README.md`). A lesson is data; the app's lesson panel shows it and the CLI's
//! `jaclab lesson` renders it to slides.
//!
//! Parsing checks everything before a lesson is shown: every field of every step (which step,
//! which field, why), robot names and parameters, the pose's length for the step's robot, the
//! construction step's range, and every question. [`Lesson::resolve`] then gives the full state
//! of step `k`, folding steps 1 … k (a step says only what changes).

pub mod formula;
pub mod markdown;
pub mod question;

use serde_json::{Map, Value};

use crate::kinematics::{JacobianKind, ReferenceFrame};
use crate::render::show::Show;
use crate::robots::builtin::{self, BuiltinRobot};
pub use question::{Answer, Compute, Given, Live, Question, QuestionKind, Verdict};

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
    /// A built-in robot.
    pub robot: Option<String>,
    /// Parameter values by name.
    pub params: Vec<(String, f64)>,
    /// Joint values.
    pub q: Option<Vec<f64>>,
    /// Joint rates.
    pub qdot: Option<Vec<f64>>,
    /// The Jacobian shown.
    pub kind: Option<JacobianKind>,
    /// Axes of the geometric Jacobian.
    pub frame: Option<ReferenceFrame>,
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
    /// The built-in robot.
    pub robot: &'static BuiltinRobot,
    /// Its parameter values, in its parameter order.
    pub params: Vec<f64>,
    /// Joint values.
    pub q: Vec<f64>,
    /// Joint rates.
    pub qdot: Vec<f64>,
    /// The Jacobian shown.
    pub kind: JacobianKind,
    /// Axes of the geometric Jacobian.
    pub frame: ReferenceFrame,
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

const STEP_FIELDS: [&str; 14] = [
    "title",
    "text",
    "robot",
    "params",
    "q",
    "qdot",
    "kind",
    "frame",
    "point",
    "show",
    "camera",
    "build_step",
    "highlight_column",
    "question",
];

/// Reads the typed fields of one JSON object, naming the place of every problem.
pub(crate) struct Fields<'a> {
    pub(crate) lesson: &'a str,
    pub(crate) place: String,
    pub(crate) object: &'a Map<String, Value>,
}

impl<'a> Fields<'a> {
    pub(crate) fn error(&self, field: &str, reason: impl Into<String>) -> LessonError {
        let place = if field.is_empty() { self.place.clone() } else { format!("{}field '{field}'", self.place) };
        LessonError::Field { name: self.lesson.to_owned(), place, reason: reason.into() }
    }

    pub(crate) fn only(&self, known: &[&str]) -> Result<(), LessonError> {
        for key in self.object.keys() {
            if !known.contains(&key.as_str()) {
                return Err(self.error(key, format!("unknown field (fields: {})", known.join(", "))));
            }
        }
        Ok(())
    }

    pub(crate) fn get(&self, field: &str) -> Option<&'a Value> {
        self.object.get(field).filter(|v| !v.is_null())
    }

    pub(crate) fn string(&self, field: &str) -> Result<Option<String>, LessonError> {
        match self.get(field) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.clone())),
            Some(_) => Err(self.error(field, "must be a string")),
        }
    }

    pub(crate) fn required_string(&self, field: &str) -> Result<String, LessonError> {
        self.string(field)?.ok_or_else(|| self.error(field, "is required"))
    }

    pub(crate) fn number_value(&self, field: &str, value: &Value) -> Result<f64, LessonError> {
        let x = match value {
            Value::Number(n) => n.as_f64().ok_or_else(|| self.error(field, "is not a number"))?,
            Value::String(s) => {
                crate::units::parse_number("lesson", s).map_err(|e| self.error(field, e.to_string()))?
            }
            _ => return Err(self.error(field, "must be a number (or a string such as \"pi/2\")")),
        };
        if x.is_finite() { Ok(x) } else { Err(self.error(field, "must be finite")) }
    }

    pub(crate) fn number(&self, field: &str) -> Result<Option<f64>, LessonError> {
        self.get(field).map(|v| self.number_value(field, v)).transpose()
    }

    pub(crate) fn numbers(&self, field: &str) -> Result<Option<Vec<f64>>, LessonError> {
        match self.get(field) {
            None => Ok(None),
            Some(Value::Array(items)) => {
                items.iter().map(|v| self.number_value(field, v)).collect::<Result<_, _>>().map(Some)
            }
            Some(_) => Err(self.error(field, "must be an array of numbers")),
        }
    }

    pub(crate) fn count(&self, field: &str) -> Result<Option<usize>, LessonError> {
        match self.get(field) {
            None => Ok(None),
            Some(Value::Number(n)) => match n.as_u64() {
                Some(k) if k >= 1 => Ok(Some(k as usize)),
                _ => Err(self.error(field, "must be a whole number from 1")),
            },
            Some(_) => Err(self.error(field, "must be a whole number from 1")),
        }
    }

    fn triple(&self, field: &str) -> Result<Option<[f64; 3]>, LessonError> {
        match self.numbers(field)? {
            None => Ok(None),
            Some(v) if v.len() == 3 => Ok(Some([v[0], v[1], v[2]])),
            Some(v) => Err(self.error(field, format!("expected 3 numbers, got {}", v.len()))),
        }
    }
}

fn parse_show(fields: &Fields<'_>) -> Result<Option<Show>, LessonError> {
    let text = match fields.get("show") {
        None => return Ok(None),
        Some(Value::String(s)) => s.clone(),
        Some(Value::Array(items)) => {
            let names: Option<Vec<&str>> = items.iter().map(Value::as_str).collect();
            names.ok_or_else(|| fields.error("show", "must be an array of overlay names"))?.join(",")
        }
        Some(_) => return Err(fields.error("show", "must be an array of overlay names")),
    };
    Show::parse(&text).map(Some).map_err(|e| fields.error("show", e.to_string()))
}

fn parse_step(lesson: &str, index: usize, value: &Value) -> Result<Step, LessonError> {
    let place = format!("step {}, ", index + 1);
    let object = value.as_object().ok_or_else(|| LessonError::Field {
        name: lesson.to_owned(),
        place: format!("step {}", index + 1),
        reason: "must be an object".to_owned(),
    })?;
    let f = Fields { lesson, place, object };
    f.only(&STEP_FIELDS)?;
    let kind = match f.string("kind")? {
        None => None,
        Some(k) => Some(JacobianKind::from_name(&k).ok_or_else(|| {
            let known: Vec<&str> = JacobianKind::ALL.iter().map(|k| k.name()).collect();
            f.error("kind", format!("unknown kind '{k}' (kinds: {})", known.join(", ")))
        })?),
    };
    let frame = match f.string("frame")?.as_deref() {
        None => None,
        Some("base") => Some(ReferenceFrame::Base),
        Some("tool") => Some(ReferenceFrame::Tool),
        Some(other) => return Err(f.error("frame", format!("'{other}' is neither 'base' nor 'tool'"))),
    };
    let params = match f.get("params") {
        None => Vec::new(),
        Some(Value::Object(map)) => {
            let mut out = Vec::new();
            for (name, v) in map {
                out.push((name.clone(), f.number_value(&format!("params.{name}"), v)?));
            }
            out
        }
        Some(_) => return Err(f.error("params", "must be an object such as {\"l1\": 0.4}")),
    };
    let question = match f.get("question") {
        None => None,
        Some(Value::Object(map)) => Some(question::parse(lesson, index, map)?),
        Some(_) => return Err(f.error("question", "must be an object")),
    };
    Ok(Step {
        title: f.required_string("title")?,
        text: f.required_string("text")?,
        robot: f.string("robot")?,
        params,
        q: f.numbers("q")?,
        qdot: f.numbers("qdot")?,
        kind,
        frame,
        point: f.triple("point")?,
        show: parse_show(&f)?,
        camera: f.triple("camera")?,
        build_step: f.count("build_step")?,
        highlight_column: f.count("highlight_column")?,
        question,
    })
}

impl StepState {
    /// The step's chain (its robot with its parameters).
    pub fn chain(&self) -> Result<crate::kinematics::Chain, crate::robots::RobotError> {
        self.robot.chain_with_values(&self.params)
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

    fn next_state(&self, previous: Option<&StepState>, k: usize) -> Result<StepState, LessonError> {
        let step = &self.steps[k];
        let err = |field: &str, reason: String| LessonError::Field {
            name: self.name.clone(),
            place: format!("step {}, field '{field}'", k + 1),
            reason,
        };
        let robot_name = step.robot.as_deref().or(previous.map(|p| p.robot.name));
        let Some(robot_name) = robot_name else {
            return Err(err("robot", "the first step must name a robot".to_owned()));
        };
        let robot = builtin::find(robot_name).ok_or_else(|| {
            let known: Vec<&str> = builtin::BUILTINS.iter().map(|r| r.name).collect();
            err("robot", format!("unknown robot '{robot_name}' (built-in: {})", known.join(", ")))
        })?;
        let same_robot = previous.is_some_and(|p| p.robot.name == robot.name);
        let mut params = match previous {
            Some(p) if same_robot => p.params.clone(),
            _ => robot.defaults(),
        };
        for (name, value) in &step.params {
            let Some(i) = robot.params.iter().position(|p| p.name == name) else {
                let known: Vec<&str> = robot.params.iter().map(|p| p.name).collect();
                return Err(err(
                    "params",
                    format!("{} has no parameter '{name}' (it has: {})", robot.name, known.join(", ")),
                ));
            };
            params[i] = *value;
        }
        let chain = robot.chain_with_values(&params).map_err(|e| err("params", e.to_string()))?;
        let n = chain.dof_count();
        let home = robot.poses.first().map(|(_, q)| q.to_vec()).unwrap_or_else(|| vec![0.0; n]);
        let q = match (&step.q, previous) {
            (Some(q), _) => q.clone(),
            (None, Some(p)) if same_robot => p.q.clone(),
            _ => home,
        };
        if q.len() != n {
            return Err(err(
                "q",
                format!("{} has {n} joints ({}); got {} values", robot.name, chain.dof_names().join(", "), q.len()),
            ));
        }
        let qdot = match (&step.qdot, previous) {
            (Some(v), _) => v.clone(),
            (None, Some(p)) if same_robot => p.qdot.clone(),
            _ => vec![0.0; n],
        };
        if qdot.len() != n {
            return Err(err("qdot", format!("{} has {n} joints; got {} rates", robot.name, qdot.len())));
        }
        let kind = step.kind.or(previous.map(|p| p.kind)).unwrap_or(JacobianKind::Geometric);
        let steps_of_kind = chain.joints().len() + usize::from(kind.euler_convention().is_some());
        if let Some(b) = step.build_step
            && b > steps_of_kind
        {
            return Err(err(
                "build_step",
                format!("{} kind on {} has construction steps 1 to {steps_of_kind}", kind.name(), robot.name),
            ));
        }
        if let Some(c) = step.highlight_column
            && c > n
        {
            return Err(err("highlight_column", format!("{} has columns 1 to {n}", robot.name)));
        }
        if let Some(question) = &step.question {
            question.check_fits(n).map_err(|reason| err("question", reason))?;
        }
        Ok(StepState {
            number: k + 1,
            robot,
            params,
            q,
            qdot,
            kind,
            frame: step.frame.or(previous.map(|p| p.frame)).unwrap_or_default(),
            point: step.point.or(previous.map(|p| p.point)).unwrap_or([0.0; 3]),
            show: step.show.or(previous.map(|p| p.show)).unwrap_or(Show { arm: true, axes: true, ..Show::default() }),
            camera: step.camera,
            build_step: step.build_step,
            highlight_column: step.highlight_column.map(|c| c - 1),
        })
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
        assert_eq!((s1.robot.name, s1.kind, s1.build_step), ("scara", JacobianKind::Spatial, Some(2)));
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
    fn the_built_in_lessons_parse() {
        for (name, _) in BUILTIN_LESSONS {
            let lesson = Lesson::builtin(name).unwrap();
            assert!(lesson.len() >= 20, "{name} has {} steps", lesson.len());
        }
    }
}
