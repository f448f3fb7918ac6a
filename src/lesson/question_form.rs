//! A question described by what it points at, as the lesson editor's form holds it: a live
//! quantity (with the author's precision), the joints of a detected pattern, or choices with
//! the right ones marked. [`QuestionForm::question`] turns it into a [`Question`] through the
//! lesson file's own reader, so an editor question passes every check a file's does.

use serde_json::{Value, json};

use super::{Answer, Compute, Question, QuestionKind};
use crate::kinematics::singularity::PatternKind;

/// The quantities a numeric question can be made from, as the editor lists them.
pub const NUMERIC: [(&str, Compute); 12] = [
    ("rank of J", Compute::Rank),
    ("σ_min, the smallest singular value", Compute::SigmaMin),
    ("an entry (i, j) of the matrix shown", Compute::Entry(0, 0)),
    ("det J (a square J)", Compute::Det),
    ("det J₁₁ (arm, spherical wrist)", Compute::DetJ11),
    ("det J₂₂ (wrist, spherical wrist)", Compute::DetJ22),
    ("det B(α) (analytical kinds)", Compute::DetB),
    ("manipulability √det(J Jᵀ)", Compute::Manipulability),
    ("condition number σ_max / σ_min", Compute::ConditionNumber),
    ("speed of the reference point |v_p|", Compute::PointSpeed),
    ("tool x in the base (m)", Compute::Tool(0)),
    ("number of joints", Compute::Dof),
];

/// The singularity patterns a joints question can point at, in the editor's order.
pub const PATTERNS: [PatternKind; 4] = [
    PatternKind::CollinearRevolute,
    PatternKind::ParallelCoplanar,
    PatternKind::FourIntersecting,
    PatternKind::FourParallel,
];

/// Which kind of question the form makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FormKind {
    /// The step asks nothing.
    #[default]
    None,
    /// A number from a live quantity.
    Numeric,
    /// Joints: a detected pattern's, or the columns that do not depend on a joint.
    Joints,
    /// One right choice.
    Single,
    /// Several right choices.
    Multiple,
}

/// The question being made for the selected step.
#[derive(Debug, Clone, PartialEq)]
pub struct QuestionForm {
    /// The kind.
    pub kind: FormKind,
    /// What is asked.
    pub prompt: String,
    /// Index into the numeric quantities.
    pub quantity: usize,
    /// Entry row and column (from 1), rows in `[v; ω]` order.
    pub entry: (usize, usize),
    /// Significant figures (else an absolute tolerance).
    pub by_figures: bool,
    /// How many significant figures.
    pub figures: u32,
    /// The absolute tolerance.
    pub tolerance: f64,
    /// The rank's tolerance on singular values.
    pub rank_tolerance: f64,
    /// Joints: `0..4` a pattern kind, 4 the columns independent of `joint`, 5 the prismatic joints.
    pub joints_from: usize,
    /// The joint (from 1) of "columns independent of".
    pub joint: usize,
    /// Choices, one per line.
    pub choices: String,
    /// Which choices are right.
    pub right: Vec<bool>,
    /// Shown with the verdict.
    pub explanation: String,
}

impl Default for QuestionForm {
    fn default() -> Self {
        Self {
            kind: FormKind::None,
            prompt: String::new(),
            quantity: 0,
            entry: (1, 1),
            by_figures: true,
            figures: 3,
            tolerance: 1e-3,
            rank_tolerance: crate::kinematics::DEFAULT_RANK_TOLERANCE,
            joints_from: 0,
            joint: 1,
            choices: String::new(),
            right: Vec::new(),
            explanation: String::new(),
        }
    }
}

impl QuestionForm {
    /// The form showing `question`.
    pub fn from_question(question: Option<&Question>) -> Self {
        let Some(q) = question else { return Self::default() };
        let mut form = Self { prompt: q.prompt.clone(), explanation: q.explanation.clone(), ..Self::default() };
        form.rank_tolerance = q.rank_tolerance;
        form.choices = q.choices.join("\n");
        form.right = vec![false; q.choices.len()];
        match q.kind {
            QuestionKind::Numeric => {
                form.kind = FormKind::Numeric;
                if let Some(c) = q.compute {
                    form.quantity = NUMERIC
                        .iter()
                        .position(|(_, n)| std::mem::discriminant(n) == std::mem::discriminant(&c))
                        .unwrap_or(0);
                    if let Compute::Entry(r, col) = c {
                        form.entry = (r + 1, col + 1);
                    }
                }
                form.by_figures = q.significant_figures.is_some();
                form.figures = q.significant_figures.unwrap_or(3);
                form.tolerance = q.tolerance;
            }
            QuestionKind::Joints => {
                form.kind = FormKind::Joints;
                form.joints_from = match q.compute {
                    Some(Compute::Pattern(kind)) => PATTERNS.iter().position(|p| *p == kind).unwrap_or(0),
                    Some(Compute::ColumnsIndependentOf(k)) => {
                        form.joint = k + 1;
                        4
                    }
                    _ => 5,
                };
            }
            QuestionKind::Single | QuestionKind::Multiple => {
                form.kind = if q.kind == QuestionKind::Single { FormKind::Single } else { FormKind::Multiple };
                match &q.answer {
                    Some(Answer::Choice(k)) => form.right.iter_mut().enumerate().for_each(|(i, r)| *r = i + 1 == *k),
                    Some(Answer::Set(set)) => {
                        form.right.iter_mut().enumerate().for_each(|(i, r)| *r = set.contains(&(i + 1)))
                    }
                    _ => {}
                }
            }
        }
        form
    }

    /// The choices written so far.
    pub fn choice_list(&self) -> Vec<String> {
        self.choices.lines().map(str::trim).filter(|c| !c.is_empty()).map(str::to_owned).collect()
    }

    /// The question the form describes (with every check a lesson file gets), or `None`.
    pub fn question(&self) -> Result<Option<Question>, String> {
        let mut value = json!({ "prompt": self.prompt.trim() });
        let put = |value: &mut Value, key: &str, v: Value| {
            value[key] = v;
        };
        match self.kind {
            FormKind::None => return Ok(None),
            FormKind::Numeric => {
                let compute = match NUMERIC[self.quantity.min(NUMERIC.len() - 1)].1 {
                    Compute::Entry(..) => Compute::Entry(self.entry.0.max(1) - 1, self.entry.1.max(1) - 1),
                    other => other,
                };
                put(&mut value, "kind", json!("numeric"));
                put(&mut value, "compute", json!(compute.name()));
                // Whole numbers (rank, joints) are right within ±0.5, the default.
                if compute.is_integer() {
                } else if self.by_figures {
                    put(&mut value, "significant_figures", json!(self.figures));
                } else {
                    put(&mut value, "tolerance", json!(self.tolerance));
                }
                if compute.uses_rank_tolerance() {
                    put(&mut value, "rank_tolerance", json!(self.rank_tolerance));
                }
            }
            FormKind::Joints => {
                let compute = match self.joints_from {
                    k @ 0..4 => Compute::Pattern(PATTERNS[k]),
                    4 => Compute::ColumnsIndependentOf(self.joint.max(1) - 1),
                    _ => Compute::Prismatic,
                };
                put(&mut value, "kind", json!("joints"));
                put(&mut value, "compute", json!(compute.name()));
            }
            FormKind::Single | FormKind::Multiple => {
                let choices = self.choice_list();
                let right: Vec<usize> = (0..choices.len())
                    .filter(|i| self.right.get(*i).copied().unwrap_or(false))
                    .map(|i| i + 1)
                    .collect();
                if self.kind == FormKind::Single {
                    let [one] = right.as_slice() else {
                        return Err("mark exactly one choice as right".to_owned());
                    };
                    put(&mut value, "kind", json!("single"));
                    put(&mut value, "answer", json!(one));
                } else {
                    put(&mut value, "kind", json!("multiple"));
                    put(&mut value, "answer", json!(right));
                }
                put(&mut value, "choices", json!(choices));
            }
        }
        if !self.explanation.trim().is_empty() {
            put(&mut value, "explanation", json!(self.explanation.trim()));
        }
        if self.prompt.trim().is_empty() {
            return Err("write what the question asks".to_owned());
        }
        Question::from_json(&value).map(Some).map_err(|e| e.to_string())
    }
}
