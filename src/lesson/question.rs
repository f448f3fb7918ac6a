//! A step's question and its check. A question's answer is either fixed in the file or
//! computed from the live state when the student answers ([`Compute`]), so it checks right
//! after the student has moved the arm. Joints, columns and choices count from 1.

use serde_json::{Map, Value};

pub use super::compute::{Compute, Live};
use super::{Fields, LessonError};
use crate::kinematics::Chain;

/// The kind of answer asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QuestionKind {
    /// A number, within a tolerance.
    Numeric,
    /// One of the choices.
    Single,
    /// A set of the choices.
    Multiple,
    /// A set of joints (or columns).
    Joints,
}

impl QuestionKind {
    /// `numeric`, `single`, `multiple`, `joints`.
    pub fn name(self) -> &'static str {
        match self {
            QuestionKind::Numeric => "numeric",
            QuestionKind::Single => "single",
            QuestionKind::Multiple => "multiple",
            QuestionKind::Joints => "joints",
        }
    }
}

/// A fixed answer key (choices and joints 1-based, as in the file).
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    /// A number.
    Number(f64),
    /// A choice number.
    Choice(usize),
    /// A set of choice or joint numbers, sorted.
    Set(Vec<usize>),
}

/// What the student gave.
#[derive(Debug, Clone, PartialEq)]
pub enum Given {
    /// A number.
    Number(f64),
    /// A choice number (1-based).
    Choice(usize),
    /// A set of choice or joint numbers (1-based).
    Set(Vec<usize>),
}

impl std::fmt::Display for Given {
    /// As a course page records the response: `0.25`, `2`, `[4, 6]`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Given::Number(x) => write!(f, "{x}"),
            Given::Choice(k) => write!(f, "{k}"),
            Given::Set(set) => {
                let items: Vec<String> = set.iter().map(usize::to_string).collect();
                write!(f, "[{}]", items.join(", "))
            }
        }
    }
}

/// A question of a step.
#[derive(Debug, Clone, PartialEq)]
pub struct Question {
    /// What is asked for.
    pub kind: QuestionKind,
    /// The question.
    pub prompt: String,
    /// The choices (`single`, `multiple`).
    pub choices: Vec<String>,
    /// A fixed key, or `None` when computed.
    pub answer: Option<Answer>,
    /// The quantity computed from the live state, or `None` when fixed.
    pub compute: Option<Compute>,
    /// Absolute tolerance (numeric).
    pub tolerance: f64,
    /// Numeric answers checked to this many significant figures instead of `tolerance`.
    pub significant_figures: Option<u32>,
    /// A singular value `σ ≤ rank_tolerance` counts as zero (rank, singular).
    pub rank_tolerance: f64,
    /// Shown with the verdict.
    pub explanation: String,
}

/// The verdict on an answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Right or wrong.
    pub correct: bool,
    /// The explanation, with the expected answer.
    pub explanation: String,
}

impl Question {
    /// Reads one question object as a lesson file writes it (the editor builds its questions
    /// so, with every check of a file).
    pub fn from_json(value: &Value) -> Result<Question, LessonError> {
        let object = value.as_object().ok_or_else(|| LessonError::Field {
            name: "the editor".to_owned(),
            place: "question".to_owned(),
            reason: "must be an object".to_owned(),
        })?;
        parse("the editor", 0, object)
    }
}

pub(crate) fn parse(lesson: &str, index: usize, object: &Map<String, Value>) -> Result<Question, LessonError> {
    let f = Fields { lesson, place: format!("step {}, question, ", index + 1), object };
    f.only(&[
        "kind",
        "prompt",
        "choices",
        "answer",
        "compute",
        "tolerance",
        "significant_figures",
        "rank_tolerance",
        "explanation",
    ])?;
    let kind = match f.required_string("kind")?.as_str() {
        "numeric" => QuestionKind::Numeric,
        "single" => QuestionKind::Single,
        "multiple" => QuestionKind::Multiple,
        "joints" => QuestionKind::Joints,
        other => return Err(f.error("kind", format!("'{other}' is not numeric, single, multiple or joints"))),
    };
    let choices = match f.get("choices") {
        None => Vec::new(),
        Some(Value::Array(items)) => items
            .iter()
            .map(|v| v.as_str().map(str::to_owned))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| f.error("choices", "must be an array of strings"))?,
        Some(_) => return Err(f.error("choices", "must be an array of strings")),
    };
    let needs_choices = matches!(kind, QuestionKind::Single | QuestionKind::Multiple);
    if needs_choices && choices.len() < 2 {
        return Err(f.error("choices", "a choice question needs at least two choices"));
    }
    if !needs_choices && !choices.is_empty() {
        return Err(f.error("choices", format!("a {} question has no choices", kind.name())));
    }
    let compute = match f.string("compute")? {
        None => None,
        Some(text) => {
            let c = Compute::parse(&text).ok_or_else(|| {
                f.error("compute", format!("unknown quantity '{text}' (see assets/lessons/README.md)"))
            })?;
            if c.fits() != kind {
                return Err(f.error(
                    "compute",
                    format!("'{text}' answers a {} question, not a {} one", c.fits().name(), kind.name()),
                ));
            }
            if matches!(c, Compute::Singular | Compute::RepresentationSingular)
                && !(choices.iter().any(|c| c == "yes") && choices.iter().any(|c| c == "no"))
            {
                return Err(
                    f.error("choices", format!("'{text}' answers yes or no: give the choices \"yes\" and \"no\""))
                );
            }
            Some(c)
        }
    };
    let answer = match f.get("answer") {
        None => None,
        Some(value) => Some(match kind {
            QuestionKind::Numeric => Answer::Number(f.number_value("answer", value)?),
            QuestionKind::Single => {
                let k = value.as_u64().filter(|k| *k >= 1 && (*k as usize) <= choices.len());
                Answer::Choice(
                    k.ok_or_else(|| f.error("answer", format!("must be a choice number from 1 to {}", choices.len())))?
                        as usize,
                )
            }
            QuestionKind::Multiple | QuestionKind::Joints => {
                let items = value.as_array().ok_or_else(|| f.error("answer", "must be an array of numbers from 1"))?;
                let mut set = Vec::new();
                for item in items {
                    let k = item
                        .as_u64()
                        .filter(|k| *k >= 1)
                        .ok_or_else(|| f.error("answer", "must be an array of numbers from 1"))?;
                    if kind == QuestionKind::Multiple && k as usize > choices.len() {
                        return Err(f.error("answer", format!("choice {k} does not exist (1 to {})", choices.len())));
                    }
                    set.push(k as usize);
                }
                set.sort_unstable();
                set.dedup();
                Answer::Set(set)
            }
        }),
    };
    if answer.is_some() == compute.is_some() {
        return Err(f.error("", "a question has exactly one of 'answer' (a fixed key) and 'compute'"));
    }
    let tolerance = match f.number("tolerance")? {
        // Only a number has a tolerance; on other kinds the field means nothing and is dropped
        // (so the lesson writes back the same: found by fuzzing the `lesson` target).
        Some(_) if kind != QuestionKind::Numeric => 1e-3,
        Some(t) if t >= 0.0 => t,
        Some(_) => return Err(f.error("tolerance", "must not be negative")),
        None if compute.is_some_and(Compute::is_integer) => 0.5,
        None => 1e-3,
    };
    let significant_figures = match f.get("significant_figures") {
        None => None,
        Some(_) if kind != QuestionKind::Numeric => {
            return Err(f.error("significant_figures", "belongs to a numeric question"));
        }
        Some(_) if f.get("tolerance").is_some() => {
            return Err(f.error("significant_figures", "give either 'tolerance' or 'significant_figures', not both"));
        }
        Some(Value::Number(n)) => match n.as_u64() {
            Some(k @ 1..=15) => Some(k as u32),
            _ => return Err(f.error("significant_figures", "must be a whole number from 1 to 15")),
        },
        Some(_) => return Err(f.error("significant_figures", "must be a whole number from 1 to 15")),
    };
    let rank_tolerance = match f.number("rank_tolerance")? {
        Some(t) if t > 0.0 => t,
        Some(_) => return Err(f.error("rank_tolerance", "must be positive")),
        None => crate::kinematics::DEFAULT_RANK_TOLERANCE,
    };
    Ok(Question {
        kind,
        prompt: f.required_string("prompt")?,
        choices,
        answer,
        compute,
        tolerance,
        significant_figures,
        rank_tolerance,
        explanation: f.string("explanation")?.unwrap_or_default(),
    })
}

/// `x` to `figures` significant figures, in decimals (`0.00123`, `1230`, `-4.50`).
pub fn significant(x: f64, figures: u32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exponent = x.abs().log10().floor() as i32;
    let decimals = (figures as i32 - 1 - exponent).max(0) as usize;
    let scale = 10f64.powi(exponent - figures as i32 + 1);
    let rounded = (x / scale).round() * scale;
    format!("{rounded:.decimals$}")
}

/// `[1, 3]` as `1, 3` (or `none`).
fn set_text(set: &[usize]) -> String {
    if set.is_empty() { "none".to_owned() } else { set.iter().map(usize::to_string).collect::<Vec<_>>().join(", ") }
}

impl Question {
    /// Checks what can be checked before the step's robot is known to the app: joint numbers
    /// of a fixed key and of computes against `n` joints.
    pub(crate) fn check_fits(&self, n: usize) -> Result<(), String> {
        if self.kind == QuestionKind::Joints
            && let Some(Answer::Set(set)) = &self.answer
            && let Some(bad) = set.iter().find(|k| **k > n)
        {
            return Err(format!("joint {bad} does not exist (1 to {n})"));
        }
        match self.compute {
            Some(Compute::Entry(_, c)) if c >= n => Err(format!("column {} does not exist (1 to {n})", c + 1)),
            Some(Compute::ColumnsIndependentOf(k)) if k >= n => {
                Err(format!("joint {} does not exist (1 to {n})", k + 1))
            }
            _ => Ok(()),
        }
    }

    /// The expected answer at the live state, as an answer key.
    pub fn expected(&self, live: &Live<'_>) -> Result<Answer, String> {
        if let Some(answer) = &self.answer {
            return Ok(answer.clone());
        }
        let Some(compute) = self.compute else { return Err("the question has no answer".to_owned()) };
        compute.value(live, &self.choices, self.rank_tolerance)
    }

    /// Reads an answer given as JSON (`window.jaclab.answer(value)`): a number or an
    /// expression string (`numeric`), a choice number or its text (`single`), an array of
    /// choice numbers or texts (`multiple`), an array of joint numbers or names (`joints`).
    pub fn read_given(&self, value: &Value, chain: &Chain) -> Result<Given, String> {
        let choice = |v: &Value| -> Result<usize, String> {
            match v {
                Value::Number(n) => n
                    .as_u64()
                    .map(|k| k as usize)
                    .filter(|k| *k >= 1 && *k <= self.choices.len())
                    .ok_or_else(|| format!("choices are numbered 1 to {}", self.choices.len())),
                Value::String(s) => self
                    .choices
                    .iter()
                    .position(|c| c.eq_ignore_ascii_case(s.trim()))
                    .map(|i| i + 1)
                    .ok_or_else(|| format!("'{s}' is not one of the choices ({})", self.choices.join(" | "))),
                _ => Err("give a choice number (from 1) or the choice's text".to_owned()),
            }
        };
        let joint = |v: &Value| -> Result<usize, String> {
            let n = chain.joints().len();
            match v {
                Value::Number(x) => x
                    .as_u64()
                    .map(|k| k as usize)
                    .filter(|k| *k >= 1 && *k <= n)
                    .ok_or_else(|| format!("joints are numbered 1 to {n}")),
                Value::String(s) => chain
                    .joints()
                    .iter()
                    .position(|j| j.name == s.trim())
                    .map(|i| i + 1)
                    .or_else(|| s.trim().parse::<usize>().ok().filter(|k| *k >= 1 && *k <= n))
                    .ok_or_else(|| format!("no joint '{s}'")),
                _ => Err("give joint numbers (from 1) or names".to_owned()),
            }
        };
        let set = |v: &Value, item: &dyn Fn(&Value) -> Result<usize, String>| -> Result<Given, String> {
            let items = v.as_array().ok_or("give an array, e.g. [1, 3]")?;
            let mut out = items.iter().map(item).collect::<Result<Vec<_>, _>>()?;
            out.sort_unstable();
            out.dedup();
            Ok(Given::Set(out))
        };
        match self.kind {
            QuestionKind::Numeric => match value {
                Value::Number(n) => {
                    n.as_f64().filter(|x| x.is_finite()).map(Given::Number).ok_or("not a finite number".to_owned())
                }
                Value::String(s) => {
                    crate::units::parse_number("answer", s).map(Given::Number).map_err(|e| e.to_string())
                }
                _ => Err("give a number".to_owned()),
            },
            QuestionKind::Single => choice(value).map(Given::Choice),
            QuestionKind::Multiple => set(value, &choice),
            QuestionKind::Joints => set(value, &joint),
        }
    }

    /// An answer key as the student would read it (`5`, `yes`, `2, 3`).
    pub fn answer_text(&self, answer: &Answer) -> String {
        match answer {
            Answer::Number(want) if self.compute.is_some_and(Compute::is_integer) => format!("{want}"),
            Answer::Number(want) if want.is_infinite() => "∞".to_owned(),
            Answer::Number(want) => match self.significant_figures {
                Some(figures) => significant(*want, figures),
                None => format!("{want:.4}"),
            },
            Answer::Choice(want) => self.choices.get(want - 1).cloned().unwrap_or_default(),
            Answer::Set(want) if self.kind == QuestionKind::Multiple => {
                let names: Vec<&str> =
                    want.iter().filter_map(|k| self.choices.get(k - 1)).map(String::as_str).collect();
                if names.is_empty() { "none".to_owned() } else { names.join("; ") }
            }
            Answer::Set(want) => set_text(want),
        }
    }

    /// How far a numeric answer may be from `want`: the absolute tolerance, or half a unit in
    /// the last significant figure asked for (`0.0005` for 3 figures of `0.123`).
    pub fn allowed_error(&self, want: f64) -> f64 {
        match self.significant_figures {
            Some(figures) if want != 0.0 && want.is_finite() => {
                let exponent = want.abs().log10().floor() as i32 - figures as i32 + 1;
                0.5 * 10f64.powi(exponent) * (1.0 + 1e-9)
            }
            // Zero has no significant figures: to that many decimals.
            Some(figures) => 0.5 * 10f64.powi(-(figures as i32)),
            None => self.tolerance,
        }
    }

    /// How exact a numeric answer must be, as the student reads it ("to 3 significant figures",
    /// "within ±0.001"); empty for other kinds and for whole-number quantities.
    pub fn precision_text(&self) -> String {
        if self.kind != QuestionKind::Numeric {
            return String::new();
        }
        match self.significant_figures {
            Some(1) => "to 1 significant figure".to_owned(),
            Some(k) => format!("to {k} significant figures"),
            None if self.compute.is_some_and(Compute::is_integer) && self.tolerance == 0.5 => String::new(),
            None => format!("within ±{}", self.tolerance),
        }
    }

    /// The question as the lesson file writes it.
    pub fn to_json(&self) -> Value {
        let mut out = Map::new();
        out.insert("kind".into(), Value::from(self.kind.name()));
        out.insert("prompt".into(), Value::from(self.prompt.clone()));
        if !self.choices.is_empty() {
            out.insert("choices".into(), Value::from(self.choices.clone()));
        }
        match &self.answer {
            Some(Answer::Number(x)) => {
                out.insert("answer".into(), Value::from(*x));
            }
            Some(Answer::Choice(k)) => {
                out.insert("answer".into(), Value::from(*k));
            }
            Some(Answer::Set(set)) => {
                out.insert("answer".into(), Value::from(set.clone()));
            }
            None => {}
        }
        if let Some(c) = self.compute {
            out.insert("compute".into(), Value::from(c.name()));
        }
        if self.kind == QuestionKind::Numeric {
            match self.significant_figures {
                Some(k) => {
                    out.insert("significant_figures".into(), Value::from(k));
                }
                None => {
                    out.insert("tolerance".into(), Value::from(self.tolerance));
                }
            }
        }
        if self.rank_tolerance != crate::kinematics::DEFAULT_RANK_TOLERANCE {
            out.insert("rank_tolerance".into(), Value::from(self.rank_tolerance));
        }
        if !self.explanation.is_empty() {
            out.insert("explanation".into(), Value::from(self.explanation.clone()));
        }
        Value::Object(out)
    }

    /// Checks `given` against the answer at the live state.
    pub fn check(&self, given: &Given, live: &Live<'_>) -> Result<Verdict, String> {
        let expected = self.expected(live)?;
        let correct = match (&expected, given) {
            (Answer::Number(want), Given::Number(got)) => {
                if want.is_infinite() {
                    got.is_infinite() && got.signum() == want.signum()
                } else {
                    (got - want).abs() <= self.allowed_error(*want)
                }
            }
            (Answer::Choice(want), Given::Choice(got)) => want == got,
            (Answer::Set(want), Given::Set(got)) => want == got,
            _ => return Err(format!("a {} question takes a different kind of answer", self.kind.name())),
        };
        let verdict = if correct { "Right" } else { "Not quite" };
        let here = if self.compute.is_some() { " (computed at the pose shown)" } else { "" };
        let mut explanation = format!("{verdict}: the answer is {}{here}.", self.answer_text(&expected));
        if !self.explanation.is_empty() {
            explanation.push(' ');
            explanation.push_str(&self.explanation);
        }
        Ok(Verdict { correct, explanation })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::jacobian::GeometricReference;
    use crate::kinematics::{AnalysisOptions, JacobianKind, RowSet};
    use crate::robots::builtin;

    fn question(json: &str) -> Result<Question, LessonError> {
        let value: Value = serde_json::from_str(json).unwrap();
        parse("t", 0, value.as_object().unwrap())
    }

    fn live<'a>(chain: &'a Chain, q: &'a [f64], qdot: &'a [f64], kind: JacobianKind) -> Live<'a> {
        Live {
            chain,
            q,
            qdot,
            kind,
            reference: GeometricReference::default(),
            rows: RowSet::All,
            point: nalgebra::Vector3::zeros(),
        }
    }

    #[test]
    fn computed_answers_follow_the_arm() {
        let chain = builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let rank =
            question(r#"{"kind": "numeric", "prompt": "rank?", "compute": "rank", "explanation": "σ₆ = 0."}"#).unwrap();
        let singular = [0.3, -1.2, 0.0, -1.2, 1.4, 0.2];
        let regular = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let qdot = [0.0; 6];
        let at_elbow = live(&chain, &singular, &qdot, JacobianKind::Geometric);
        let five = rank.read_given(&Value::from(5), &chain).unwrap();
        let v = rank.check(&five, &at_elbow).unwrap();
        assert!(v.correct, "{v:?}");
        assert!(v.explanation.starts_with("Right: the answer is 5") && v.explanation.ends_with("σ₆ = 0."));
        // The student moves the elbow: the same answer is now wrong.
        let moved = live(&chain, &regular, &qdot, JacobianKind::Geometric);
        assert!(!rank.check(&five, &moved).unwrap().correct);
        let parallel =
            question(r#"{"kind": "joints", "prompt": "which?", "compute": "pattern:parallel-coplanar"}"#).unwrap();
        let expected = parallel.expected(&at_elbow).unwrap();
        let Answer::Set(set) = &expected else { panic!() };
        assert!(set.contains(&2) && set.contains(&3), "{expected:?}");
        assert!(!parallel.check(&Given::Set(vec![1]), &at_elbow).unwrap().correct);
        let by_name = parallel.read_given(&serde_json::json!([chain.joints()[1].name, 3]), &chain).unwrap();
        assert_eq!(by_name, Given::Set(vec![2, 3]));
        assert!(parallel.check(&Given::Set(set.clone()), &at_elbow).unwrap().correct);
        let yes =
            question(r#"{"kind": "single", "prompt": "singular?", "choices": ["yes", "no"], "compute": "singular"}"#)
                .unwrap();
        assert!(yes.check(&Given::Choice(1), &at_elbow).unwrap().correct);
        assert!(yes.check(&yes.read_given(&Value::from("no"), &chain).unwrap(), &moved).unwrap().correct);
    }

    #[test]
    fn spatial_columns_up_to_k_do_not_depend_on_joint_k() {
        let chain = builtin::find("scara").unwrap().chain(&[]).unwrap();
        let q = [0.4, 0.6, 0.2, -0.1];
        let qdot = [0.0; 4];
        let q3 = question(r#"{"kind": "joints", "prompt": "?", "compute": "columns-independent-of:3"}"#).unwrap();
        let spatial = live(&chain, &q, &qdot, JacobianKind::Spatial);
        assert_eq!(q3.expected(&spatial).unwrap(), Answer::Set(vec![1, 2, 3, 4]), "θ₃ turns about the prismatic axis");
        let q2 = question(r#"{"kind": "joints", "prompt": "?", "compute": "columns-independent-of:2"}"#).unwrap();
        assert_eq!(q2.expected(&spatial).unwrap(), Answer::Set(vec![1, 2, 4]));
        let entry =
            question(r#"{"kind": "numeric", "prompt": "?", "compute": "entry:1,2", "tolerance": 1e-9}"#).unwrap();
        let js = chain.spatial_jacobian(&q).unwrap();
        assert!(entry.check(&Given::Number(js[(0, 1)]), &spatial).unwrap().correct);
        assert!(!entry.check(&Given::Number(js[(0, 1)] + 1e-6), &spatial).unwrap().correct);
        let prismatic = question(r#"{"kind": "joints", "prompt": "?", "compute": "prismatic"}"#).unwrap();
        assert_eq!(prismatic.expected(&spatial).unwrap(), Answer::Set(vec![4]));
    }

    #[test]
    fn significant_figures_and_the_wrist_determinants() {
        let chain = builtin::find("puma560").unwrap().chain(&[]).unwrap();
        let q = [0.1, 0.5, -0.3, 0.2, 0.4, 0.1];
        let qdot = [0.0; 6];
        let l = live(&chain, &q, &qdot, JacobianKind::Geometric);
        let sig =
            question(r#"{"kind": "numeric", "prompt": "?", "compute": "det_j11", "significant_figures": 3}"#).unwrap();
        let Answer::Number(want) = sig.expected(&l).unwrap() else { panic!() };
        let analysis = chain.analyze(&q, &AnalysisOptions::default()).unwrap();
        let wrist = analysis.wrist.unwrap();
        assert_eq!(want, wrist.det_j11);
        // det J₁₁ · det J₂₂ = det J (the decoupling), each from its own compute.
        let j22 = question(r#"{"kind": "numeric", "prompt": "?", "compute": "det_j22"}"#).unwrap();
        let Answer::Number(d22) = j22.expected(&l).unwrap() else { panic!() };
        assert!((want * d22 - wrist.det_j).abs() <= 1e-12 * wrist.det_j.abs().max(1.0));
        let rounded: f64 = significant(want, 3).parse().unwrap();
        assert!(sig.check(&Given::Number(rounded), &l).unwrap().correct, "{rounded} for {want}");
        let off = rounded + 2.0 * sig.allowed_error(want);
        assert!(!sig.check(&Given::Number(off), &l).unwrap().correct, "{off} for {want}");
        assert_eq!(sig.precision_text(), "to 3 significant figures");
        assert_eq!((significant(0.0012345, 3).as_str(), significant(-1234.5, 2).as_str()), ("0.00123", "-1200"));
        assert_eq!(significant(2.5, 3), "2.50");
        // Half a unit in the third figure of 0.123 is 0.0005.
        assert!((sig.allowed_error(0.123) - 0.0005).abs() < 1e-12);
        let both = r#"{"kind": "numeric", "prompt": "?", "answer": 1, "tolerance": 0.1, "significant_figures": 2}"#;
        assert!(question(both).unwrap_err().to_string().contains("not both"));
        // A planar arm has no spherical wrist: the determinants say so.
        let planar = builtin::find("planar2r").unwrap().chain(&[]).unwrap();
        let lp = live(&planar, &[0.1, 0.2], &[0.0, 0.0], JacobianKind::Geometric);
        assert!(sig.expected(&lp).unwrap_err().contains("spherical wrist"));
        // The rank's own tolerance decides it, and the question writes back as it was read.
        let rank = question(r#"{"kind": "numeric", "prompt": "?", "compute": "rank", "rank_tolerance": 10}"#).unwrap();
        assert_eq!(rank.expected(&l).unwrap(), Answer::Number(0.0), "every σ is below 10");
        let back = Question::from_json(&rank.to_json()).unwrap();
        assert_eq!(back, rank);
        // A tolerance means nothing to a joints question: dropped, so the question writes back the same.
        let joints =
            question(r#"{"kind": "joints", "prompt": "?", "compute": "prismatic", "tolerance": 1.001}"#).unwrap();
        assert_eq!(Question::from_json(&joints.to_json()).unwrap(), joints);
        for name in ["entry:2,3", "pattern:four-parallel", "columns-independent-of:4", "tool:z", "det_j22"] {
            assert_eq!(Compute::from_name(name).unwrap().name(), name);
        }
    }

    #[test]
    fn fixed_keys_and_bad_questions() {
        let chain = builtin::find("scara").unwrap().chain(&[]).unwrap();
        let multiple =
            question(r#"{"kind": "multiple", "prompt": "?", "choices": ["a", "b", "c"], "answer": [3, 1]}"#).unwrap();
        let (q, qdot) = ([0.0; 4], [0.0; 4]);
        let l = live(&chain, &q, &qdot, JacobianKind::Spatial);
        assert!(
            multiple.check(&multiple.read_given(&serde_json::json!(["c", 1]), &chain).unwrap(), &l).unwrap().correct
        );
        assert!(!multiple.check(&Given::Set(vec![1]), &l).unwrap().correct);
        assert!(multiple.read_given(&serde_json::json!([4]), &chain).is_err());
        let numeric = question(r#"{"kind": "numeric", "prompt": "?", "answer": "pi/2", "tolerance": 0.01}"#).unwrap();
        assert!(numeric.check(&numeric.read_given(&Value::from("90deg"), &chain).unwrap(), &l).unwrap().correct);
        for (bad, says) in [
            (r#"{"kind": "numeric", "prompt": "?"}"#, "exactly one of"),
            (r#"{"kind": "numeric", "prompt": "?", "answer": 1, "compute": "rank"}"#, "exactly one of"),
            (r#"{"kind": "joints", "prompt": "?", "compute": "rank"}"#, "answers a numeric question"),
            (r#"{"kind": "single", "prompt": "?", "choices": ["a"], "answer": 1}"#, "at least two choices"),
            (r#"{"kind": "single", "prompt": "?", "choices": ["a", "b"], "answer": 3}"#, "from 1 to 2"),
            (
                r#"{"kind": "single", "prompt": "?", "choices": ["a", "b"], "compute": "singular"}"#,
                "\"yes\" and \"no\"",
            ),
            (r#"{"kind": "numeric", "prompt": "?", "compute": "entry:7,1"}"#, "unknown quantity"),
            (r#"{"kind": "essay", "prompt": "?"}"#, "not numeric"),
        ] {
            let e = question(bad).unwrap_err().to_string();
            assert!(e.contains(says), "{bad} → {e}");
        }
    }
}
