//! Reading a lesson file's step: every field typed and checked, each problem named by its step
//! and field ([`Fields`], shared with the question and robot readers).

use serde_json::{Map, Value};

use super::{LessonError, Step, question, robot};
use crate::kinematics::conventions::RowOrder;
use crate::kinematics::{JacobianKind, ReferenceFrame};
use crate::render::show::Show;

const STEP_FIELDS: [&str; 15] = [
    "title",
    "text",
    "robot",
    "params",
    "q",
    "qdot",
    "kind",
    "frame",
    "row_order",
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

    pub(crate) fn triple(&self, field: &str) -> Result<Option<[f64; 3]>, LessonError> {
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

pub(super) fn parse_step(lesson: &str, index: usize, value: &Value) -> Result<Step, LessonError> {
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
    let robot = f.get("robot").map(|v| robot::parse(&f, v)).transpose()?;
    let row_order = match f.string("row_order")? {
        None => None,
        Some(text) => Some(RowOrder::from_name(&text).ok_or_else(|| {
            f.error("row_order", format!("'{text}' is neither 'vw' ([v; ω], linear first) nor 'wv' ([ω; v])"))
        })?),
    };
    Ok(Step {
        title: f.required_string("title")?,
        text: f.required_string("text")?,
        robot,
        params,
        q: f.numbers("q")?,
        qdot: f.numbers("qdot")?,
        kind,
        frame,
        row_order,
        point: f.triple("point")?,
        show: parse_show(&f)?,
        camera: f.triple("camera")?,
        build_step: f.count("build_step")?,
        highlight_column: f.count("highlight_column")?,
        question,
    })
}
