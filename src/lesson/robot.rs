//! A lesson step's robot: a built-in (with its parameters), a robot defined in the app (the
//! link's `def=` form, or the robot definition JSON inline), or a robot by link (a URDF's URL
//! relative to the lesson file, with `base`, `tip` and `packages`), so a course can teach on its
//! own lab's arm.
//!
//! In the file:
//!
//! ```json
//! "robot": "scara"
//! "robot": {"def": "dh;standard;arm;r,0,pi/2,0.4,0;r,0.5,0,0,0"}
//! "robot": {"definition": {"name": "arm", "dh": {"convention": "standard", "joints": [...]}}}
//! "robot": {"urdf": "../robots/arm_description/urdf/arm.urdf", "base": "base_link", "tip": "tool0",
//!           "packages": {"arm_description": "../robots/arm_description"}}
//! ```
//!
//! A built-in's and a defined robot's chain is known when the lesson is read (so every pose,
//! range and question is checked then); a robot by link's once its URDF has been read, when the
//! app or `jaclab lesson` checks the step again ([`super::Lesson::check_step_on`]).

use serde_json::{Map, Value, json};

use super::{Fields, LessonError};
use crate::kinematics::{Chain, RowSet};
use crate::robots::builtin::{self, BuiltinRobot};
use crate::robots::definition::RobotDefinition;

/// A robot by link: where its URDF is and which chain of it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RobotLink {
    /// The URDF's URL as written: relative to the lesson's own URL (or file), or absolute.
    pub urdf: String,
    /// The base link (`None`: the URDF's default).
    pub base: Option<String>,
    /// The tip link (`None`: the URDF's default).
    pub tip: Option<String>,
    /// `package://NAME` overrides: `NAME` → base URL as written (relative to the lesson).
    pub packages: Vec<(String, String)>,
}

impl RobotLink {
    /// The packages as a link writes them (`NAME=URL,…`).
    pub fn packages_text(&self) -> String {
        self.packages.iter().map(|(n, u)| format!("{n}={u}")).collect::<Vec<_>>().join(",")
    }
}

/// A step's robot.
#[derive(Debug, Clone)]
pub enum StepRobot {
    /// A built-in robot (its parameters are the step's `params`).
    Builtin(&'static BuiltinRobot),
    /// A robot defined by a DH table or a screw list.
    Defined(Box<RobotDefinition>),
    /// A URDF by URL.
    Link(RobotLink),
}

impl PartialEq for StepRobot {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (StepRobot::Builtin(a), StepRobot::Builtin(b)) => a.name == b.name,
            (StepRobot::Defined(a), StepRobot::Defined(b)) => a == b,
            (StepRobot::Link(a), StepRobot::Link(b)) => a == b,
            _ => false,
        }
    }
}

impl StepRobot {
    /// How the app's state names it: the built-in's name, `defined:NAME`, or `url:URDF` (as
    /// written in the lesson).
    pub fn label(&self) -> String {
        match self {
            StepRobot::Builtin(b) => b.name.to_owned(),
            StepRobot::Defined(d) => format!("defined:{}", d.name()),
            StepRobot::Link(l) => format!("url:{}", l.urdf),
        }
    }

    /// The built-in, if it is one.
    pub fn builtin(&self) -> Option<&'static BuiltinRobot> {
        match self {
            StepRobot::Builtin(b) => Some(b),
            _ => None,
        }
    }

    /// The rows its singularity analysis uses (a built-in's task rows; all six otherwise).
    pub fn task_rows(&self) -> RowSet {
        self.builtin().map_or(RowSet::All, |b| b.task_rows)
    }

    /// Its chain with `params` (built-ins), or `None` for a robot by link (known once its URDF
    /// is read).
    pub fn chain(&self, params: &[f64]) -> Option<Result<Chain, String>> {
        match self {
            StepRobot::Builtin(b) => Some(b.chain_with_values(params).map_err(|e| e.to_string())),
            StepRobot::Defined(d) => Some(d.chain().map_err(|e| e.to_string())),
            StepRobot::Link(_) => None,
        }
    }

    /// As the lesson file writes it.
    pub fn to_json(&self) -> Value {
        match self {
            StepRobot::Builtin(b) => Value::from(b.name),
            StepRobot::Defined(d) => {
                // The definition's own JSON, inline (it parses back to the same definition).
                let inline: Value = serde_json::from_str(&d.to_json()).unwrap_or(Value::Null);
                json!({ "definition": inline })
            }
            StepRobot::Link(l) => {
                let mut out = Map::new();
                out.insert("urdf".into(), Value::from(l.urdf.clone()));
                if let Some(base) = &l.base {
                    out.insert("base".into(), Value::from(base.clone()));
                }
                if let Some(tip) = &l.tip {
                    out.insert("tip".into(), Value::from(tip.clone()));
                }
                if !l.packages.is_empty() {
                    let packages: Map<String, Value> =
                        l.packages.iter().map(|(n, u)| (n.clone(), Value::from(u.clone()))).collect();
                    out.insert("packages".into(), Value::Object(packages));
                }
                Value::Object(out)
            }
        }
    }
}

/// Reads a step's `robot` field.
pub(crate) fn parse(f: &Fields<'_>, value: &Value) -> Result<StepRobot, LessonError> {
    let unknown = |name: &str| {
        let known: Vec<&str> = builtin::BUILTINS.iter().map(|r| r.name).collect();
        f.error("robot", format!("unknown robot '{name}' (built-in: {})", known.join(", ")))
    };
    let object = match value {
        Value::String(name) => return builtin::find(name).map(StepRobot::Builtin).ok_or_else(|| unknown(name)),
        Value::Object(object) => object,
        _ => {
            return Err(f.error("robot", "must be a built-in's name or an object with 'def', 'definition' or 'urdf'"));
        }
    };
    let r = Fields { lesson: f.lesson, place: format!("{}robot, ", f.place), object };
    r.only(&["def", "definition", "urdf", "base", "tip", "packages"])?;
    let given: Vec<&str> = ["def", "definition", "urdf"].into_iter().filter(|k| r.get(k).is_some()).collect();
    if given.len() != 1 {
        return Err(
            r.error("", "give exactly one of 'def' (a link's def= text), 'definition' (JSON) and 'urdf' (a URL)")
        );
    }
    let link_only = ["base", "tip", "packages"].into_iter().find(|k| r.get(k).is_some());
    match given[0] {
        "def" => {
            if let Some(k) = link_only {
                return Err(r.error(k, "belongs to a robot by link ('urdf')"));
            }
            let text = r.required_string("def")?;
            let definition = RobotDefinition::from_compact(&text).map_err(|e| r.error("def", e.to_string()))?;
            Ok(StepRobot::Defined(Box::new(definition)))
        }
        "definition" => {
            if let Some(k) = link_only {
                return Err(r.error(k, "belongs to a robot by link ('urdf')"));
            }
            let text = r.get("definition").map(Value::to_string).unwrap_or_default();
            let definition = RobotDefinition::from_json(&text).map_err(|e| r.error("definition", e.to_string()))?;
            Ok(StepRobot::Defined(Box::new(definition)))
        }
        _ => {
            let urdf = r.required_string("urdf")?;
            if urdf.trim().is_empty() {
                return Err(r.error("urdf", "is empty"));
            }
            let packages = match r.get("packages") {
                None => Vec::new(),
                Some(Value::Object(map)) => map
                    .iter()
                    .map(|(name, url)| match url {
                        Value::String(u) if !name.is_empty() && !u.trim().is_empty() => Ok((name.clone(), u.clone())),
                        _ => Err(r.error("packages", format!("'{name}' must map to a non-empty URL"))),
                    })
                    .collect::<Result<_, _>>()?,
                Some(Value::String(text)) => text
                    .split(',')
                    .filter(|e| !e.trim().is_empty())
                    .map(|entry| match entry.split_once('=') {
                        Some((n, u)) if !n.trim().is_empty() && !u.trim().is_empty() => {
                            Ok((n.trim().to_owned(), u.trim().to_owned()))
                        }
                        _ => Err(r.error("packages", format!("'{entry}' is not NAME=URL"))),
                    })
                    .collect::<Result<_, _>>()?,
                Some(_) => return Err(r.error("packages", "must be an object {\"NAME\": \"URL\"} or \"NAME=URL,…\"")),
            };
            Ok(StepRobot::Link(RobotLink { urdf, base: r.string("base")?, tip: r.string("tip")?, packages }))
        }
    }
}
