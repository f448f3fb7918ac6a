//! The course page's side of a lesson (issue 33 §3): what an embedded app tells the page that
//! embeds it, what that page may ask of it, and the student's progress.
//!
//! - **Events** (`window.parent.postMessage`, version [`EVENT_VERSION`]), each with `type`,
//!   `version`, `lesson` (the lesson's URL, or the page's `#lesson=NAME` for a built-in) and
//!   `step`: `jaclab:ready` (`steps`), `jaclab:step` (`steps`), `jaclab:answer` (`question`
//!   kind, `value` given, `correct`), `jaclab:completed` once every step has been seen and
//!   every question answered (`visited`, `right`, `asked`: the last answers), and
//!   `jaclab:error` (`message`) for a command refused. Answers and completion carry an
//!   xAPI-shaped `statement` (`verb`, `object`, `result`) for platform plugins. No personal data.
//! - **Commands** from the page: `jaclab:set` (`set`, the keys of `window.jaclab.set`) and
//!   `jaclab:goto` (`step`), applied with the same checks as `set()`, and only from an origin
//!   the link allows (`&host=https://moodle.example.edu`, several by commas or repeats; no
//!   `host`, no command). Events go to those origins only, or to any embedding page without
//!   `host` (they hold nothing private).
//! - **Progress**: steps seen and answers given, per lesson, kept in the browser's storage
//!   (web) so that a student coming back continues where they left off; *reset progress*
//!   clears it.
//!
//! This module is plain data and JSON; `web.rs` posts, listens and stores.

use std::collections::{BTreeMap, BTreeSet};

use serde_json::{Value, json};

/// The events' `version`.
pub const EVENT_VERSION: u32 = 1;

/// xAPI's verbs (ADL's registry).
const ANSWERED: &str = "http://adlnet.gov/expapi/verbs/answered";
const COMPLETED: &str = "http://adlnet.gov/expapi/verbs/completed";

/// An answer given to a step's question.
#[derive(Debug, Clone, PartialEq)]
pub struct AnswerRecord {
    /// Right or wrong.
    pub correct: bool,
    /// What was given, as text.
    pub response: String,
}

/// A student's progress through one lesson.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Progress {
    /// The step last shown (from 1).
    pub step: usize,
    /// Steps seen.
    pub seen: BTreeSet<usize>,
    /// The last answer to each step's question.
    pub answers: BTreeMap<usize, AnswerRecord>,
    /// `jaclab:completed` was sent.
    pub completed: bool,
}

impl Progress {
    /// As stored: `{step, seen, answers: {"3": {correct, response}}, completed}`.
    pub fn to_json(&self) -> Value {
        let answers: serde_json::Map<String, Value> = self
            .answers
            .iter()
            .map(|(k, a)| (k.to_string(), json!({"correct": a.correct, "response": a.response})))
            .collect();
        json!({"step": self.step, "seen": self.seen, "answers": answers, "completed": self.completed})
    }

    /// Reads what [`Progress::to_json`] stored, for a lesson of `steps` steps; anything else
    /// (another version, a hand-edited store, steps that no longer exist) gives `None`.
    pub fn from_json(value: &Value, steps: usize) -> Option<Self> {
        let in_range = |k: usize| (1..=steps).contains(&k);
        let step = usize::try_from(value.get("step")?.as_u64()?).ok().filter(|k| in_range(*k))?;
        let seen = value
            .get("seen")?
            .as_array()?
            .iter()
            .map(|k| k.as_u64().and_then(|k| usize::try_from(k).ok()).filter(|k| in_range(*k)))
            .collect::<Option<BTreeSet<usize>>>()?;
        let mut answers = BTreeMap::new();
        for (k, a) in value.get("answers")?.as_object()? {
            let k: usize = k.parse().ok().filter(|k| in_range(*k))?;
            let record = AnswerRecord {
                correct: a.get("correct")?.as_bool()?,
                response: a.get("response")?.as_str()?.chars().take(200).collect(),
            };
            answers.insert(k, record);
        }
        let completed = value.get("completed").and_then(Value::as_bool).unwrap_or(false);
        Some(Self { step, seen, answers, completed })
    }
}

/// A command from the course page.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// `jaclab:set`: the JSON of `window.jaclab.set`.
    Set(String),
    /// `jaclab:goto`: a step, from 1.
    Goto(usize),
}

/// The lesson's link with the course page: allowed origins, the events to post, progress.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Course {
    /// Origins allowed to send commands, as `scheme://host[:port]`.
    pub hosts: Vec<String>,
    /// Events not yet posted.
    outbox: Vec<Value>,
    /// Every event made since the start (tests and `state().course` read it).
    sent: usize,
    /// The open lesson's id and its progress.
    pub lesson: Option<(String, Progress)>,
    /// The open lesson's number of steps, and the steps that ask a question.
    shape: (usize, BTreeSet<usize>),
    /// `jaclab:ready` was told for the open lesson (steps are told only after it).
    ready_told: bool,
}

/// `origin` as browsers write `MessageEvent.origin`: lower-case scheme and host, no path and
/// no trailing slash; `None` for what is not an http(s) origin.
pub fn normalise_origin(origin: &str) -> Option<String> {
    let origin = origin.trim().trim_end_matches('/').to_ascii_lowercase();
    let rest = origin.strip_prefix("https://").or_else(|| origin.strip_prefix("http://"))?;
    let ok = !rest.is_empty() && !rest.contains(['/', '?', '#', '@', ' ']);
    ok.then_some(origin)
}

impl Course {
    /// Reads the link's `host` values (each may hold several, by commas); returns the ones
    /// that are not origins.
    pub fn set_hosts<'a>(&mut self, values: impl IntoIterator<Item = &'a str>) -> Vec<String> {
        let mut bad = Vec::new();
        self.hosts.clear();
        for value in values {
            for part in value.split(',').filter(|p| !p.trim().is_empty()) {
                match normalise_origin(part) {
                    Some(o) if !self.hosts.contains(&o) => self.hosts.push(o),
                    Some(_) => {}
                    None => bad.push(part.trim().to_owned()),
                }
            }
        }
        bad
    }

    /// Whether a command from `origin` is obeyed.
    pub fn allows(&self, origin: &str) -> bool {
        normalise_origin(origin).is_some_and(|o| self.hosts.contains(&o))
    }

    /// Reads a posted message (its `data` as JSON) from `origin`: a command, or `None` for a
    /// message from an origin not allowed, or one that is not a jaclab command (ignored).
    pub fn read_command(&self, origin: &str, data: &Value) -> Option<Result<Command, String>> {
        if !self.allows(origin) {
            return None;
        }
        match data.get("type")?.as_str()? {
            "jaclab:set" => Some(match data.get("set") {
                Some(set @ Value::Object(_)) => Ok(Command::Set(set.to_string())),
                _ => Err("jaclab:set needs `set`, an object of set()'s keys".to_owned()),
            }),
            "jaclab:goto" => Some(
                data.get("step")
                    .and_then(Value::as_u64)
                    .and_then(|k| usize::try_from(k).ok())
                    .map(Command::Goto)
                    .ok_or_else(|| "jaclab:goto needs `step`, a whole number from 1".to_owned()),
            ),
            _ => None,
        }
    }

    /// Takes the events to post.
    pub fn take_events(&mut self) -> Vec<Value> {
        std::mem::take(&mut self.outbox)
    }

    /// How many events were made.
    pub fn events_made(&self) -> usize {
        self.sent
    }

    fn post(&mut self, kind: &str, step: usize, mut fields: Value) {
        let Some((lesson, _)) = &self.lesson else { return };
        if let Value::Object(map) = &mut fields {
            map.insert("type".into(), kind.into());
            map.insert("version".into(), EVENT_VERSION.into());
            map.insert("lesson".into(), lesson.clone().into());
            map.insert("step".into(), step.into());
        }
        self.sent += 1;
        // A page that never reads them must not grow the app's memory.
        if self.outbox.len() < 1000 {
            self.outbox.push(fields);
        }
    }

    /// A lesson `id` of `steps` steps, of which `questions` ask one, was opened, with its
    /// stored progress (if any).
    pub fn opened(&mut self, id: &str, steps: usize, questions: BTreeSet<usize>, stored: Option<Progress>) {
        if self.lesson.as_ref().is_some_and(|(l, _)| l == id) {
            return;
        }
        self.lesson = Some((id.to_owned(), stored.unwrap_or_default()));
        self.shape = (steps, questions);
        self.ready_told = false;
    }

    /// Whether `jaclab:ready` was told for the open lesson.
    pub fn ready_told(&self) -> bool {
        self.ready_told
    }

    /// The step to resume at, if the student has been here before.
    pub fn resume_step(&self) -> Option<usize> {
        self.lesson.as_ref().map(|(_, p)| p.step).filter(|k| *k >= 1)
    }

    /// The page is ready with step `step` shown.
    pub fn ready(&mut self, step: usize) {
        if self.lesson.is_none() {
            return;
        }
        self.ready_told = true;
        let steps = self.shape.0;
        self.post("jaclab:ready", step, json!({"steps": steps}));
        self.check_completed(step);
    }

    /// Step `step` is shown: recorded, told (once the page was told it is ready), and
    /// completion checked.
    pub fn step_shown(&mut self, step: usize) {
        let Some((_, progress)) = &mut self.lesson else { return };
        let moved = progress.step != step;
        progress.step = step;
        progress.seen.insert(step);
        if moved && self.ready_told {
            let steps = self.shape.0;
            self.post("jaclab:step", step, json!({"steps": steps}));
        }
        self.check_completed(step);
    }

    /// An answer to step `step`'s question (`kind`, `response`): recorded and told.
    pub fn answered(&mut self, step: usize, title: &str, kind: &str, response: &str, correct: bool) {
        let Some((lesson, progress)) = &mut self.lesson else { return };
        progress.answers.insert(step, AnswerRecord { correct, response: response.to_owned() });
        let statement = json!({
            "verb": {"id": ANSWERED, "display": {"en-US": "answered"}},
            "object": {
                "objectType": "Activity",
                // (A built-in's id is already a `#lesson=` link: its step is one more key.)
                "id": format!("{lesson}{}step={step}", if lesson.contains('#') { '&' } else { '#' }),
                "definition": {
                    "name": {"en-US": title},
                    "type": "http://adlnet.gov/expapi/activities/cmi.interaction",
                },
            },
            "result": {
                "success": correct,
                "response": response,
                "score": {"raw": u8::from(correct), "min": 0, "max": 1, "scaled": u8::from(correct)},
            },
        });
        self.post(
            "jaclab:answer",
            step,
            json!({"question": kind, "value": response, "correct": correct, "statement": statement}),
        );
        self.check_completed(step);
    }

    /// `jaclab:completed`, once: every step seen and every question answered (right or wrong).
    fn check_completed(&mut self, step: usize) {
        let (steps, questions) = (self.shape.0, &self.shape.1);
        let Some((lesson, progress)) = &mut self.lesson else { return };
        let answered_all = questions.iter().all(|k| progress.answers.contains_key(k));
        if progress.completed || !self.ready_told || progress.seen.len() < steps || !answered_all {
            return;
        }
        progress.completed = true;
        let asked = questions.len();
        let right = progress.answers.iter().filter(|(k, a)| a.correct && questions.contains(k)).count();
        let scaled = if asked == 0 { 1.0 } else { right as f64 / asked as f64 };
        let statement = json!({
            "verb": {"id": COMPLETED, "display": {"en-US": "completed"}},
            "object": {"objectType": "Activity", "id": lesson.clone()},
            "result": {
                "completion": true,
                "success": right == asked,
                "score": {"raw": right, "min": 0, "max": asked, "scaled": scaled},
            },
        });
        self.post(
            "jaclab:completed",
            step,
            json!({"visited": steps, "right": right, "asked": asked, "statement": statement}),
        );
    }

    /// Forgets the open lesson's progress (*reset progress*).
    pub fn reset(&mut self) {
        if let Some((_, progress)) = &mut self.lesson {
            *progress = Progress::default();
        }
    }

    /// The error of a command refused, told to the page.
    pub fn refused(&mut self, step: usize, message: &str) {
        self.post("jaclab:error", step, json!({"message": message}));
    }

    /// `state().course`: `{hosts, events, progress}`.
    pub fn to_json(&self) -> Value {
        json!({
            "hosts": self.hosts,
            "events": self.sent,
            "progress": self.lesson.as_ref().map(|(_, p)| p.to_json()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_allowed_origins_command_and_bad_hosts_are_said() {
        let mut c = Course::default();
        let bad = c.set_hosts(["https://Moodle.example.edu/, http://localhost:8080", "javascript:alert(1)"]);
        assert_eq!(c.hosts, ["https://moodle.example.edu", "http://localhost:8080"]);
        assert_eq!(bad, ["javascript:alert(1)"]);
        let goto = json!({"type": "jaclab:goto", "step": 3});
        assert_eq!(c.read_command("https://moodle.example.edu", &goto), Some(Ok(Command::Goto(3))));
        assert_eq!(c.read_command("https://evil.example.com", &goto), None);
        assert_eq!(c.read_command("https://moodle.example.edu.evil.com", &goto), None);
        assert!(matches!(c.read_command("http://localhost:8080", &json!({"type": "jaclab:goto"})), Some(Err(_))));
        assert_eq!(c.read_command("http://localhost:8080", &json!({"type": "other"})), None);
        let set = json!({"type": "jaclab:set", "set": {"q": [0, 1]}});
        assert_eq!(c.read_command("http://localhost:8080", &set), Some(Ok(Command::Set(r#"{"q":[0,1]}"#.into()))));
        // No host, no command.
        assert_eq!(Course::default().read_command("https://moodle.example.edu", &goto), None);
    }

    #[test]
    fn a_walk_makes_step_answer_and_completed_events_with_statements() {
        let mut c = Course::default();
        c.opened("https://course.example.edu/lessons/arm.json", 3, BTreeSet::from([1, 2]), None);
        // The first step is shown before the page is ready: told by ready, not by a step event.
        c.step_shown(1);
        c.ready(1);
        c.answered(1, "The rank", "numeric", "5", true);
        c.step_shown(2);
        c.step_shown(3);
        c.step_shown(3);
        // Every step seen, but step 2's question not answered yet: not completed.
        c.step_shown(2);
        c.answered(2, "Joints", "joints", "[4, 6]", false);
        let events = c.take_events();
        let types: Vec<&str> = events.iter().map(|e| e["type"].as_str().unwrap()).collect();
        assert_eq!(
            types,
            [
                "jaclab:ready",
                "jaclab:answer",
                "jaclab:step",
                "jaclab:step",
                "jaclab:step",
                "jaclab:answer",
                "jaclab:completed"
            ]
        );
        for e in &events {
            assert_eq!(e["version"], 1);
            assert_eq!(e["lesson"], "https://course.example.edu/lessons/arm.json");
        }
        let wrong = &events[5];
        assert_eq!(
            (wrong["step"].clone(), wrong["correct"].clone(), wrong["value"].clone()),
            (json!(2), json!(false), json!("[4, 6]"))
        );
        assert_eq!(wrong["statement"]["verb"]["id"], ANSWERED);
        assert_eq!(wrong["statement"]["object"]["id"], "https://course.example.edu/lessons/arm.json#step=2");
        assert_eq!(wrong["statement"]["result"]["score"]["scaled"], 0);
        let done = &events[6];
        assert_eq!((done["right"].clone(), done["asked"].clone()), (json!(1), json!(2)));
        assert_eq!(done["statement"]["verb"]["id"], COMPLETED);
        assert_eq!(done["statement"]["result"]["score"]["scaled"], 0.5);
        // Progress round-trips through the store, and nothing else is accepted.
        let (_, progress) = c.lesson.clone().unwrap();
        let stored = progress.to_json();
        assert_eq!(Progress::from_json(&stored, 3), Some(progress));
        assert_eq!(Progress::from_json(&stored, 2), None, "step 3 no longer exists");
        assert_eq!(Progress::from_json(&json!({"step": "1"}), 3), None);
        // Completion is told once; reset forgets.
        c.step_shown(1);
        assert_eq!(c.take_events().len(), 1);
        c.reset();
        assert!(c.lesson.as_ref().unwrap().1.seen.is_empty());
    }
}
