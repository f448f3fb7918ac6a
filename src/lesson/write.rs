//! Writing a lesson file: what [`super::Lesson::parse`] reads back to the same lesson (the
//! editor's downloads, `#lessondata=` links).

use serde_json::{Map, Value};

use super::Step;
use crate::kinematics::ReferenceFrame;

/// A lesson file's text (`"version": 1`) from its parts.
pub(crate) fn file_json(title: &str, description: &str, steps: &[Step]) -> String {
    let mut out = Map::new();
    out.insert("version".into(), Value::from(1));
    out.insert("title".into(), Value::from(title));
    if !description.is_empty() {
        out.insert("description".into(), Value::from(description));
    }
    out.insert("steps".into(), Value::Array(steps.iter().map(Step::to_json).collect()));
    serde_json::to_string_pretty(&Value::Object(out)).unwrap_or_default()
}

impl Step {
    /// The step as the lesson file writes it (fields it does not set are left out).
    pub fn to_json(&self) -> Value {
        let mut out = Map::new();
        let mut put = |key: &str, value: Value| {
            out.insert(key.to_owned(), value);
        };
        put("title", Value::from(self.title.clone()));
        put("text", Value::from(self.text.clone()));
        if let Some(robot) = &self.robot {
            put("robot", robot.to_json());
        }
        if !self.params.is_empty() {
            put("params", Value::Object(self.params.iter().map(|(n, v)| (n.clone(), Value::from(*v))).collect()));
        }
        if let Some(q) = &self.q {
            put("q", Value::from(q.clone()));
        }
        if let Some(qdot) = &self.qdot {
            put("qdot", Value::from(qdot.clone()));
        }
        if let Some(kind) = self.kind {
            put("kind", Value::from(kind.name()));
        }
        if let Some(frame) = self.frame {
            put("frame", Value::from(if frame == ReferenceFrame::Tool { "tool" } else { "base" }));
        }
        if let Some(order) = self.row_order {
            put("row_order", Value::from(order.name()));
        }
        if let Some(point) = self.point {
            put("point", Value::from(point.to_vec()));
        }
        if let Some(show) = self.show {
            put("show", Value::from(show.names()));
        }
        if let Some(camera) = self.camera {
            put("camera", Value::from(camera.to_vec()));
        }
        if let Some(b) = self.build_step {
            put("build_step", Value::from(b));
        }
        if let Some(c) = self.highlight_column {
            put("highlight_column", Value::from(c));
        }
        if let Some(question) = &self.question {
            put("question", question.to_json());
        }
        Value::Object(out)
    }
}
