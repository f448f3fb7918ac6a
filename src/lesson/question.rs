//! A step's question and its check. A question's answer is either fixed in the file or
//! computed from the live state when the student answers ([`Compute`]), so it checks right
//! after the student has moved the arm. Joints, columns and choices count from 1.

use serde_json::{Map, Value};

use super::{Fields, LessonError};
use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::singularity::PatternKind;
use crate::kinematics::{AnalysisOptions, Chain, EulerConvention, JacobianKind, JointKind, RowSet};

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

/// A quantity computed from the live state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Compute {
    /// Rank over the robot's task rows.
    Rank,
    /// Number of joints.
    Dof,
    /// Smallest singular value.
    SigmaMin,
    /// `√det(J Jᵀ)`.
    Manipulability,
    /// `σ_max / σ_min`.
    ConditionNumber,
    /// Entry `(row, column)` of the shown Jacobian, 0-based.
    Entry(usize, usize),
    /// Determinant of the shown (square) Jacobian.
    Det,
    /// `det B(α)`.
    DetB,
    /// Tool origin coordinate (0 = x, 1 = y, 2 = z).
    Tool(usize),
    /// `|v_p|`.
    PointSpeed,
    /// `yes` / `no`: the pose is singular.
    Singular,
    /// `yes` / `no`: `det B(α) = 0` (ZYZ).
    RepresentationSingular,
    /// Joints of the detected patterns of one kind.
    Pattern(PatternKind),
    /// Columns that do not change when joint `k` (0-based) moves.
    ColumnsIndependentOf(usize),
    /// The prismatic joints.
    Prismatic,
}

impl Compute {
    fn parse(text: &str) -> Option<Self> {
        let simple = match text {
            "rank" => Some(Compute::Rank),
            "dof" => Some(Compute::Dof),
            "sigma_min" => Some(Compute::SigmaMin),
            "manipulability" => Some(Compute::Manipulability),
            "condition_number" => Some(Compute::ConditionNumber),
            "det" => Some(Compute::Det),
            "det_b" => Some(Compute::DetB),
            "tool:x" => Some(Compute::Tool(0)),
            "tool:y" => Some(Compute::Tool(1)),
            "tool:z" => Some(Compute::Tool(2)),
            "point_speed" => Some(Compute::PointSpeed),
            "singular" => Some(Compute::Singular),
            "representation-singular" => Some(Compute::RepresentationSingular),
            "prismatic" => Some(Compute::Prismatic),
            _ => None,
        };
        if simple.is_some() {
            return simple;
        }
        if let Some(rest) = text.strip_prefix("entry:") {
            let (r, c) = rest.split_once(',')?;
            let (r, c): (usize, usize) = (r.trim().parse().ok()?, c.trim().parse().ok()?);
            return ((1..=6).contains(&r) && c >= 1).then(|| Compute::Entry(r - 1, c - 1));
        }
        if let Some(rest) = text.strip_prefix("columns-independent-of:") {
            let k: usize = rest.trim().parse().ok()?;
            return (k >= 1).then(|| Compute::ColumnsIndependentOf(k - 1));
        }
        if let Some(rest) = text.strip_prefix("pattern:") {
            let kind = [
                PatternKind::CollinearRevolute,
                PatternKind::ParallelCoplanar,
                PatternKind::FourIntersecting,
                PatternKind::FourParallel,
            ]
            .into_iter()
            .find(|k| k.name() == rest)?;
            return Some(Compute::Pattern(kind));
        }
        None
    }

    /// The answer kind this quantity fits.
    fn fits(self) -> QuestionKind {
        match self {
            Compute::Singular | Compute::RepresentationSingular => QuestionKind::Single,
            Compute::Pattern(_) | Compute::ColumnsIndependentOf(_) | Compute::Prismatic => QuestionKind::Joints,
            _ => QuestionKind::Numeric,
        }
    }

    fn is_integer(self) -> bool {
        matches!(self, Compute::Rank | Compute::Dof)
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
    /// Shown with the verdict.
    pub explanation: String,
}

/// The live state a computed answer is evaluated on.
pub struct Live<'a> {
    /// The chain shown.
    pub chain: &'a Chain,
    /// Joint values.
    pub q: &'a [f64],
    /// Joint rates.
    pub qdot: &'a [f64],
    /// The kind shown.
    pub kind: JacobianKind,
    /// Its reference.
    pub reference: GeometricReference,
    /// The rows the singularity analysis uses.
    pub rows: RowSet,
    /// The point attached to the tool (tool coordinates) of the point-velocity overlay,
    /// whatever the kind shown.
    pub point: nalgebra::Vector3<f64>,
}

/// The verdict on an answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Right or wrong.
    pub correct: bool,
    /// The explanation, with the expected answer.
    pub explanation: String,
}

pub(crate) fn parse(lesson: &str, index: usize, object: &Map<String, Value>) -> Result<Question, LessonError> {
    let f = Fields { lesson, place: format!("step {}, question, ", index + 1), object };
    f.only(&["kind", "prompt", "choices", "answer", "compute", "tolerance", "explanation"])?;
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
        Some(t) if t >= 0.0 => t,
        Some(_) => return Err(f.error("tolerance", "must not be negative")),
        None if compute.is_some_and(Compute::is_integer) => 0.5,
        None => 1e-3,
    };
    Ok(Question {
        kind,
        prompt: f.required_string("prompt")?,
        choices,
        answer,
        compute,
        tolerance,
        explanation: f.string("explanation")?.unwrap_or_default(),
    })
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
        let analysis = || {
            live.chain
                .analyze(live.q, &AnalysisOptions { rows: live.rows, ..Default::default() })
                .map_err(|e| e.to_string())
        };
        let shown = || {
            live.chain
                .jacobian(live.kind, live.q, &live.reference, crate::kinematics::DEFAULT_REPRESENTATION_TOLERANCE)
                .map_err(|e| e.to_string())
        };
        let det_b = || -> Result<f64, String> {
            let convention = live.kind.euler_convention().unwrap_or(EulerConvention::Zyz);
            let g = live.chain.base_from_tool(live.q).map_err(|e| e.to_string())?;
            let r = g.rotation.to_rotation_matrix().into_inner();
            let angles = crate::kinematics::analytical::euler_angles(&r, convention);
            Ok(crate::kinematics::analytical::euler_rate_matrix(&angles, convention).determinant())
        };
        let yes_no = |yes: bool| -> Answer {
            let wanted = if yes { "yes" } else { "no" };
            Answer::Choice(self.choices.iter().position(|c| c == wanted).map_or(1, |i| i + 1))
        };
        Ok(match compute {
            Compute::Rank => Answer::Number(analysis()?.rank as f64),
            Compute::Dof => Answer::Number(live.chain.dof_count() as f64),
            Compute::SigmaMin => Answer::Number(analysis()?.singular_values.last().copied().unwrap_or(0.0)),
            Compute::Manipulability => Answer::Number(analysis()?.manipulability),
            Compute::ConditionNumber => Answer::Number(analysis()?.condition_number),
            Compute::Entry(r, c) => {
                let j = shown()?;
                if c >= j.ncols() {
                    return Err(format!("the robot shown has no column {}", c + 1));
                }
                Answer::Number(j[(r, c)])
            }
            Compute::Det => {
                let j = shown()?;
                if j.ncols() != 6 {
                    return Err(format!("det needs a square Jacobian; this one is 6 × {}", j.ncols()));
                }
                Answer::Number(nalgebra::DMatrix::from_iterator(6, 6, j.iter().copied()).determinant())
            }
            Compute::DetB => Answer::Number(det_b()?),
            Compute::Tool(k) => {
                Answer::Number(live.chain.base_from_tool(live.q).map_err(|e| e.to_string())?.translation.vector[k])
            }
            Compute::PointSpeed => {
                let v = live.chain.point_velocity(live.q, live.qdot, &live.point).map_err(|e| e.to_string())?;
                Answer::Number(v.velocity.norm())
            }
            Compute::Singular => yes_no(analysis()?.singular),
            Compute::RepresentationSingular => {
                yes_no(det_b()?.abs() <= crate::kinematics::DEFAULT_REPRESENTATION_TOLERANCE)
            }
            Compute::Pattern(kind) => {
                let mut set: Vec<usize> = analysis()?
                    .patterns
                    .iter()
                    .filter(|p| p.kind == kind)
                    .flat_map(|p| p.joints.iter().map(|j| j + 1))
                    .collect();
                set.sort_unstable();
                set.dedup();
                Answer::Set(set)
            }
            Compute::ColumnsIndependentOf(k) => {
                if k >= live.chain.dof_count() {
                    return Err(format!("the robot shown has no joint {}", k + 1));
                }
                let j = shown()?;
                let mut unchanged = vec![true; j.ncols()];
                for delta in [0.37, -0.81] {
                    let mut moved = live.q.to_vec();
                    moved[k] += delta;
                    let jm = live
                        .chain
                        .jacobian(
                            live.kind,
                            &moved,
                            &live.reference,
                            crate::kinematics::DEFAULT_REPRESENTATION_TOLERANCE,
                        )
                        .map_err(|e| e.to_string())?;
                    for (c, same) in unchanged.iter_mut().enumerate() {
                        *same &= (j.column(c) - jm.column(c)).abs().max() <= 1e-12;
                    }
                }
                Answer::Set(unchanged.iter().enumerate().filter(|(_, s)| **s).map(|(c, _)| c + 1).collect())
            }
            Compute::Prismatic => Answer::Set(
                live.chain
                    .joints()
                    .iter()
                    .enumerate()
                    .filter(|(_, j)| j.kind == JointKind::Prismatic)
                    .map(|(i, _)| i + 1)
                    .collect(),
            ),
        })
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
            Answer::Number(want) => format!("{want:.4}"),
            Answer::Choice(want) => self.choices.get(want - 1).cloned().unwrap_or_default(),
            Answer::Set(want) if self.kind == QuestionKind::Multiple => {
                let names: Vec<&str> =
                    want.iter().filter_map(|k| self.choices.get(k - 1)).map(String::as_str).collect();
                if names.is_empty() { "none".to_owned() } else { names.join("; ") }
            }
            Answer::Set(want) => set_text(want),
        }
    }

    /// Checks `given` against the answer at the live state.
    pub fn check(&self, given: &Given, live: &Live<'_>) -> Result<Verdict, String> {
        let expected = self.expected(live)?;
        let correct = match (&expected, given) {
            (Answer::Number(want), Given::Number(got)) => {
                if want.is_infinite() {
                    got.is_infinite() && got.signum() == want.signum()
                } else {
                    (got - want).abs() <= self.tolerance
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
