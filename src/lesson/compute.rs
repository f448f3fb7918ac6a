//! The quantities a question's answer is computed from, at the live state (the robot shown,
//! its pose, rates, kind and reference): rank, σ_min, an entry, the determinants, the detected
//! patterns, … Joints, columns and entries count from 1 in the file, from 0 here.

use super::question::{Answer, QuestionKind};
use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::singularity::PatternKind;
use crate::kinematics::{AnalysisOptions, Chain, EulerConvention, JacobianKind, JointKind, RowSet};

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
    /// `det J₁₁` of a spherical-wrist arm (the arm's 3 × 3 block about the wrist centre).
    DetJ11,
    /// `det J₂₂` of a spherical-wrist arm (the wrist's axes).
    DetJ22,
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
    pub(crate) fn parse(text: &str) -> Option<Self> {
        let simple = match text {
            "rank" => Some(Compute::Rank),
            "dof" => Some(Compute::Dof),
            "sigma_min" => Some(Compute::SigmaMin),
            "manipulability" => Some(Compute::Manipulability),
            "condition_number" => Some(Compute::ConditionNumber),
            "det" => Some(Compute::Det),
            "det_b" => Some(Compute::DetB),
            "det_j11" => Some(Compute::DetJ11),
            "det_j22" => Some(Compute::DetJ22),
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

    /// As the lesson file writes it (`rank`, `entry:2,1`, `pattern:four-parallel`; numbers from 1).
    pub fn name(self) -> String {
        match self {
            Compute::Rank => "rank".into(),
            Compute::Dof => "dof".into(),
            Compute::SigmaMin => "sigma_min".into(),
            Compute::Manipulability => "manipulability".into(),
            Compute::ConditionNumber => "condition_number".into(),
            Compute::Entry(r, c) => format!("entry:{},{}", r + 1, c + 1),
            Compute::Det => "det".into(),
            Compute::DetB => "det_b".into(),
            Compute::DetJ11 => "det_j11".into(),
            Compute::DetJ22 => "det_j22".into(),
            Compute::Tool(k) => format!("tool:{}", ["x", "y", "z"][k.min(2)]),
            Compute::PointSpeed => "point_speed".into(),
            Compute::Singular => "singular".into(),
            Compute::RepresentationSingular => "representation-singular".into(),
            Compute::Pattern(kind) => format!("pattern:{}", kind.name()),
            Compute::ColumnsIndependentOf(k) => format!("columns-independent-of:{}", k + 1),
            Compute::Prismatic => "prismatic".into(),
        }
    }

    /// Reads a name written by [`Compute::name`].
    pub fn from_name(text: &str) -> Option<Self> {
        Self::parse(text)
    }

    /// Whether the analysis's rank tolerance decides it (rank, singular, the patterns).
    pub fn uses_rank_tolerance(self) -> bool {
        matches!(self, Compute::Rank | Compute::Singular)
    }

    /// The answer kind this quantity fits.
    pub fn fits(self) -> QuestionKind {
        match self {
            Compute::Singular | Compute::RepresentationSingular => QuestionKind::Single,
            Compute::Pattern(_) | Compute::ColumnsIndependentOf(_) | Compute::Prismatic => QuestionKind::Joints,
            _ => QuestionKind::Numeric,
        }
    }

    /// Whether its value is a whole number (rank, number of joints): right within ±0.5.
    pub fn is_integer(self) -> bool {
        matches!(self, Compute::Rank | Compute::Dof)
    }

    /// Its value at the live state, as an answer key: `choices` for yes / no answers,
    /// `rank_tolerance` for the analysis.
    pub(crate) fn value(self, live: &Live<'_>, choices: &[String], rank_tolerance: f64) -> Result<Answer, String> {
        let analysis = || {
            live.chain
                .analyze(live.q, &AnalysisOptions { rows: live.rows, rank_tolerance, ..Default::default() })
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
            Answer::Choice(choices.iter().position(|c| c == wanted).map_or(1, |i| i + 1))
        };
        Ok(match self {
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
            Compute::DetJ11 | Compute::DetJ22 => {
                let wrist = analysis()?.wrist.ok_or_else(|| {
                    "det J₁₁ and det J₂₂ need a six-joint arm with a spherical wrist (its last three axes meeting)"
                        .to_owned()
                })?;
                Answer::Number(if self == Compute::DetJ11 { wrist.det_j11 } else { wrist.det_j22 })
            }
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
