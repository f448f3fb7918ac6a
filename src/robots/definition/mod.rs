//! Your own arm without a URDF: a robot defined by a DH table (Spong, Craig, Corke) or by a
//! product-of-exponentials screw list (Murray–Li–Sastry, Lynch–Park's `Slist`/`Blist` and `M`),
//! as a JSON file (`--robot FILE.json`, the app's *define a robot* download) and as the compact
//! text that carries it in a link (`#def=…`).
//!
//! JSON, DH (exact keys):
//! `{"name", "convention": "standard"|"modified", "joints": [{"type": "revolute"|"prismatic",
//! "a", "alpha", "d", "theta", "offset", "limits": [lo, hi]}], "base", "tool"}`. A revolute
//! joint has `θ = q + offset` and a fixed `d` (no `theta`); a prismatic joint has `d = q +
//! offset` and a fixed `theta` (no `d`). `offset` (default 0), `limits`, `base` and `tool`
//! (4×4, rows) are optional; each joint may have a `name` (default `q1`, `q2`, …).
//!
//! JSON, PoE: `{"name", "home": 4×4, "frame": "space"|"body", "order": "vw"|"wv", "screws":
//! [[6 numbers], …], "limits": [[lo, hi], …]}` (`order` is required: Lynch–Park's lists are
//! `wv`; `limits` optional; `joint_names` optional). A screw with `|ω| = 1` and zero pitch is a
//! revolute joint, one with `ω = 0` and `|v| = 1` a prismatic joint; body screws are moved to
//! the space frame by `Sᵢ = Ad(M) Bᵢ`.
//!
//! In a link (`#def=…`) a definition is one line, fields separated by `;` and numbers by `,`
//! (names percent-encoded, numbers in shortest round-trip form, so the link restores it
//! exactly): `dh;standard|modified;NAME;ROW;ROW…[;base,16 numbers][;tool,16 numbers]` with
//! `ROW = r,a,alpha,d,offset[,lo,hi]` or `p,a,alpha,theta,offset[,lo,hi]`, and
//! `poe;space|body;vw|wv;NAME;home,16 numbers;s,6 numbers[,lo,hi];…` (rows of the 4×4s in
//! order). A joint's own name follows its letter: `r~elbow,…`.
//!
//! Angles are radians and lengths metres; a number may also be written as a string that
//! [`crate::units::parse_number`] reads (`"pi/2"`, `"30deg"`). Every field is checked and an
//! error names the field (`joints[2].alpha`) and why. Unit lengths, zero pitch and rotation
//! matrices are checked to [`DEFINITION_TOLERANCE`] and then made exact.

use nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6};

use super::dh::{DhConvention, DhRow, DhTable};
use crate::kinematics::chain::{Chain, JointKind, JointLimits, ScrewJoint};
use crate::kinematics::se3::{adjoint, twist_angular, twist_from_parts, twist_linear};
use crate::kinematics::{KinematicsError, Transform};

mod compact;
mod json;

/// How far a typed unit vector, zero pitch or rotation matrix may be from exact (absolute).
pub const DEFINITION_TOLERANCE: f64 = 1e-6;

/// A robot file or link that does not define a robot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DefinitionError {
    /// Not JSON at all.
    #[error("not a JSON robot definition: {reason}")]
    Json {
        /// The JSON parser's message.
        reason: String,
    },
    /// A field is missing, has the wrong type or an impossible value.
    #[error("{field}: {problem}")]
    Field {
        /// Where (`joints[2].alpha`).
        field: String,
        /// What is wrong.
        problem: FieldProblem,
    },
    /// The definition is well formed but the chain it gives is not.
    #[error("the defined robot is not a valid chain: {0}")]
    Chain(#[from] KinematicsError),
}

/// What is wrong with a field of a robot definition.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldProblem {
    /// A required field is absent.
    #[error("missing")]
    Missing,
    /// A field this format does not have (a typo?).
    #[error("unknown field (allowed: {allowed})")]
    Unknown {
        /// The fields allowed here.
        allowed: &'static str,
    },
    /// The wrong JSON type.
    #[error("expected {expected}")]
    WrongType {
        /// What was expected.
        expected: &'static str,
    },
    /// A value outside what is allowed, with the reason.
    #[error("{0}")]
    Invalid(String),
}

/// How a robot is defined.
#[derive(Debug, Clone, PartialEq)]
pub enum RobotDefinition {
    /// A DH table.
    Dh(DhDefinition),
    /// A screw list.
    Poe(PoeDefinition),
}

/// One DH row as the user wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct DhJointDef {
    /// Its name (`None`: `q1`, `q2`, …).
    pub name: Option<String>,
    /// Revolute (`θ` varies) or prismatic (`d` varies).
    pub kind: JointKind,
    /// Link length `a` (modified: `aᵢ₋₁`).
    pub a: f64,
    /// Link twist `α` (modified: `αᵢ₋₁`).
    pub alpha: f64,
    /// The fixed parameter: `d` of a revolute joint, `θ` of a prismatic joint.
    pub fixed: f64,
    /// Added to the joint value (`θ = q + offset` or `d = q + offset`).
    pub offset: f64,
    /// Position limits.
    pub limits: Option<(f64, f64)>,
}

/// A DH robot.
#[derive(Debug, Clone, PartialEq)]
pub struct DhDefinition {
    /// The robot's name.
    pub name: String,
    /// Standard or modified.
    pub convention: DhConvention,
    /// Rows, base to tool.
    pub joints: Vec<DhJointDef>,
    /// `base_from_frame0` (4×4), if given.
    pub base: Option<Matrix4<f64>>,
    /// `last_frame_from_tool` (4×4), if given.
    pub tool: Option<Matrix4<f64>>,
}

/// The frame screws are written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScrewFrame {
    /// Space (base) frame at home: `Sᵢ`.
    Space,
    /// Body (tool) frame at home: `Bᵢ`.
    Body,
}

/// The order of a screw's six numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TwistOrder {
    /// `[v; ω]` (Murray–Li–Sastry, this program).
    Vw,
    /// `[ω; v]` (Lynch–Park).
    Wv,
}

/// A product-of-exponentials robot.
#[derive(Debug, Clone, PartialEq)]
pub struct PoeDefinition {
    /// The robot's name.
    pub name: String,
    /// `M = g_st(0)`, the tool at home (4×4).
    pub home: Matrix4<f64>,
    /// The frame of the screws.
    pub frame: ScrewFrame,
    /// The order of their numbers.
    pub order: TwistOrder,
    /// One screw per joint, as written.
    pub screws: Vec<[f64; 6]>,
    /// Limits per joint, if given.
    pub limits: Option<Vec<(f64, f64)>>,
    /// Joint names, if given (default `q1`, `q2`, …).
    pub joint_names: Option<Vec<String>>,
}

fn field(path: &str, problem: FieldProblem) -> DefinitionError {
    DefinitionError::Field { field: path.to_owned(), problem }
}

fn invalid(path: &str, why: impl Into<String>) -> DefinitionError {
    field(path, FieldProblem::Invalid(why.into()))
}

/// The transform of a 4×4 matrix whose rotation part is within [`DEFINITION_TOLERANCE`] of a
/// rotation and whose last row is `[0, 0, 0, 1]`.
pub fn rigid(m: &Matrix4<f64>) -> Result<Transform, String> {
    if m.row(3).iter().zip([0.0, 0.0, 0.0, 1.0]).any(|(a, b)| (a - b).abs() > DEFINITION_TOLERANCE) {
        return Err(format!("the last row must be [0, 0, 0, 1], got {:?}", m.row(3).iter().collect::<Vec<_>>()));
    }
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let error = (r.transpose() * r - Matrix3::identity()).abs().max();
    if error > DEFINITION_TOLERANCE || r.determinant() <= 0.0 {
        return Err(format!(
            "the upper-left 3×3 is not a rotation (|RᵀR − I| = {error:.1e}, det = {:.6}; tolerance {DEFINITION_TOLERANCE:e})",
            r.determinant()
        ));
    }
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Transform::from_parts(Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]), rotation))
}

/// `standard` or `modified`.
pub fn dh_convention_name(convention: DhConvention) -> &'static str {
    match convention {
        DhConvention::Standard => "standard",
        DhConvention::Modified => "modified",
    }
}

impl RobotDefinition {
    /// The robot's name.
    pub fn name(&self) -> &str {
        match self {
            RobotDefinition::Dh(d) => &d.name,
            RobotDefinition::Poe(p) => &p.name,
        }
    }

    /// The chain this definition describes.
    pub fn chain(&self) -> Result<Chain, DefinitionError> {
        match self {
            RobotDefinition::Dh(d) => d.chain(),
            RobotDefinition::Poe(p) => p.chain(),
        }
    }
}

impl DhDefinition {
    fn joint_name(&self, i: usize) -> String {
        self.joints[i].name.clone().unwrap_or_else(|| format!("q{}", i + 1))
    }

    /// The chain of this table.
    pub fn chain(&self) -> Result<Chain, DefinitionError> {
        let rows = self
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let name = self.joint_name(i);
                let lim = j.limits;
                match j.kind {
                    JointKind::Revolute => {
                        DhRow { theta: j.offset, d: j.fixed, ..DhRow::revolute(&name, j.a, j.alpha, 0.0, lim) }
                    }
                    JointKind::Prismatic => {
                        DhRow { d: j.offset, ..DhRow::prismatic(&name, j.a, j.alpha, j.fixed, lim) }
                    }
                }
            })
            .collect();
        let mut table = DhTable::new(self.convention, rows);
        if let Some(base) = &self.base {
            table.base_from_frame0 = rigid(base).map_err(|why| invalid("base", why))?;
        }
        if let Some(tool) = &self.tool {
            table.last_frame_from_tool = rigid(tool).map_err(|why| invalid("tool", why))?;
        }
        Ok(table.to_chain(&self.name)?)
    }
}

impl PoeDefinition {
    /// The screws as exact unit twists `[v; ω]` in the space frame, with each joint's kind.
    pub fn space_screws(&self) -> Result<Vec<(JointKind, Vector6<f64>)>, DefinitionError> {
        let home = rigid(&self.home).map_err(|why| invalid("home", why))?;
        let ad = adjoint(&home);
        self.screws
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let path = format!("screws[{i}]");
                let (w, v) = match self.order {
                    TwistOrder::Wv => (Vector3::new(s[0], s[1], s[2]), Vector3::new(s[3], s[4], s[5])),
                    TwistOrder::Vw => (Vector3::new(s[3], s[4], s[5]), Vector3::new(s[0], s[1], s[2])),
                };
                let (kind, v, w) = exact_screw(v, w).map_err(|why| invalid(&path, why))?;
                let twist = twist_from_parts(&v, &w);
                Ok((kind, if self.frame == ScrewFrame::Body { ad * twist } else { twist }))
            })
            .collect()
    }

    /// The chain of this screw list.
    pub fn chain(&self) -> Result<Chain, DefinitionError> {
        let screws: Vec<ScrewJoint> = self
            .space_screws()?
            .into_iter()
            .enumerate()
            .map(|(i, (kind, twist))| {
                // Ad(M) of an exact unit screw is a unit screw to rounding; make it exact again.
                let (v, w) = (twist_linear(&twist), twist_angular(&twist));
                let (kind, v, w) = exact_screw(v, w).unwrap_or((kind, v, w));
                ScrewJoint {
                    name: self.joint_names.as_ref().map_or_else(|| format!("q{}", i + 1), |n| n[i].clone()),
                    kind,
                    twist: twist_from_parts(&v, &w),
                    limits: self.limits.as_ref().map(|l| JointLimits { lower: l[i].0, upper: l[i].1 }),
                }
            })
            .collect();
        let home = rigid(&self.home).map_err(|why| invalid("home", why))?;
        Ok(Chain::from_screws(self.name.clone(), &screws, home)?)
    }
}

/// Classifies a screw `(v, ω)` and makes it exact: revolute (`|ω| = 1`, `v ⟂ ω`: ω normalised,
/// the pitch component of v removed) or prismatic (`ω = 0`, `|v| = 1`: v normalised), each
/// within [`DEFINITION_TOLERANCE`].
fn exact_screw(v: Vector3<f64>, w: Vector3<f64>) -> Result<(JointKind, Vector3<f64>, Vector3<f64>), String> {
    let tol = DEFINITION_TOLERANCE;
    if w.norm() > tol {
        if (w.norm() - 1.0).abs() > tol {
            return Err(format!("|ω| = {} must be 1 for a revolute joint (or 0 for a prismatic one)", w.norm()));
        }
        let w = w.normalize();
        let pitch = w.dot(&v);
        if pitch.abs() > tol * v.norm().max(1.0) {
            return Err(format!("pitch ω·v = {pitch} must be 0: only revolute and prismatic joints are supported"));
        }
        Ok((JointKind::Revolute, v - w * pitch, w))
    } else {
        if (v.norm() - 1.0).abs() > tol {
            return Err(format!("ω = 0 (prismatic) needs |v| = 1, got |v| = {}", v.norm()));
        }
        Ok((JointKind::Prismatic, v.normalize(), Vector3::zeros()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lynch–Park's Example 4.5, the UR5 as a screw list (`W1 = 0.109, W2 = 0.082, L1 = 0.425,
    /// L2 = 0.392, H1 = 0.089, H2 = 0.095`), `[ω; v]` in the space frame.
    const UR5_SPACE: &str = r#"{"name": "mr_ur5",
        "home": [[-1, 0, 0, 0.817], [0, 0, 1, 0.191], [0, 1, 0, -0.006], [0, 0, 0, 1]],
        "frame": "space", "order": "wv", "screws": [
          [0, 0, 1, 0, 0, 0], [0, 1, 0, -0.089, 0, 0], [0, 1, 0, -0.089, 0, 0.425],
          [0, 1, 0, -0.089, 0, 0.817], [0, 0, -1, -0.109, 0.817, 0], [0, 1, 0, 0.006, 0, 0.817]]}"#;

    fn ur5_pose(chain: &Chain) -> Matrix4<f64> {
        use std::f64::consts::FRAC_PI_2;
        chain.base_from_tool(&[0.0, -FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, 0.0]).unwrap().to_homogeneous()
    }

    #[test]
    fn the_modern_robotics_ur5_gives_the_books_pose() {
        // Example 4.5: T(θ) = [[0, −1, 0, 0.095], [1, 0, 0, 0.109], [0, 0, 1, 0.988], [0, 0, 0, 1]].
        let def = RobotDefinition::from_json(UR5_SPACE).unwrap();
        let chain = def.chain().unwrap();
        assert_eq!(chain.dof_names(), ["q1", "q2", "q3", "q4", "q5", "q6"]);
        #[rustfmt::skip]
        let expected = Matrix4::new(0.0, -1.0, 0.0, 0.095, 1.0, 0.0, 0.0, 0.109, 0.0, 0.0, 1.0, 0.988, 0.0, 0.0, 0.0, 1.0);
        let g = ur5_pose(&chain);
        assert!((g - expected).abs().max() < 1e-12, "{g}");
        // The same robot with body screws Bᵢ = Ad(M⁻¹) Sᵢ, written [v; ω]: the same pose.
        let RobotDefinition::Poe(space) = &def else { panic!("a screw list") };
        let m_inv = rigid(&space.home).unwrap().inverse();
        let body: Vec<Vec<f64>> = space
            .screws
            .iter()
            .map(|s| {
                let b = adjoint(&m_inv) * Vector6::new(s[3], s[4], s[5], s[0], s[1], s[2]);
                b.iter().copied().collect()
            })
            .collect();
        let json = serde_json::json!({"name": "mr_ur5_body", "home": [[-1, 0, 0, 0.817], [0, 0, 1, 0.191], [0, 1, 0, -0.006], [0, 0, 0, 1]],
            "frame": "body", "order": "vw", "screws": body});
        let body = RobotDefinition::from_json(&json.to_string()).unwrap().chain().unwrap();
        assert!((ur5_pose(&body) - expected).abs().max() < 1e-12);
    }

    #[test]
    fn a_screw_with_pitch_is_refused_by_name() {
        // `modern_robotics.FKinSpace`'s docstring robot: its third joint is a screw joint (pitch 0.1).
        let text = r#"{"name": "mr_fkin", "home": [[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]],
            "frame": "space", "order": "wv", "screws": [[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]}"#;
        let err = RobotDefinition::from_json(text).unwrap_err().to_string();
        assert!(err.starts_with("screws[2]: pitch ω·v = 0.1"), "{err}");
    }

    #[test]
    fn dh_files_equal_the_built_in_tables() {
        let text = r#"{"name": "two_link", "convention": "standard", "joints": [
            {"type": "revolute", "a": 1, "alpha": 0, "d": 0, "limits": ["-pi", "pi"]},
            {"type": "revolute", "a": 0.5, "alpha": 0, "d": 0, "offset": "30deg"}]}"#;
        let def = RobotDefinition::from_json(text).unwrap();
        let chain = def.chain().unwrap();
        let builtin = crate::robots::builtin::planar2r(1.0, 0.5).unwrap();
        let q = [0.3, -0.2];
        let shifted = [0.3, -0.2 + std::f64::consts::PI / 6.0];
        assert_eq!(chain.base_from_tool(&q).unwrap(), builtin.base_from_tool(&shifted).unwrap());
        // The written JSON reads back to the same definition.
        assert_eq!(RobotDefinition::from_json(&def.to_json()).unwrap(), def);
        let mr = RobotDefinition::from_json(UR5_SPACE).unwrap();
        assert_eq!(RobotDefinition::from_json(&mr.to_json()).unwrap(), mr);
        // And the link form, exactly.
        for d in [&def, &mr] {
            assert_eq!(&RobotDefinition::from_compact(&d.to_compact()).unwrap(), d);
        }
        assert_eq!(
            def.to_compact(),
            "dh;standard;two_link;r,1.0,0.0,0.0,0.0,-3.141592653589793,3.141592653589793;r,0.5,0.0,0.0,0.5235987755982988"
        );
        let named = r#"{"name": "my arm", "convention": "modified", "joints": [{"name": "j 1;x", "type": "prismatic", "a": 0, "alpha": 0, "theta": 0}],
            "tool": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.1], [0, 0, 0, 1]]}"#;
        let named = RobotDefinition::from_json(named).unwrap();
        assert_eq!(RobotDefinition::from_compact(&named.to_compact()).unwrap(), named);
        assert!(named.to_compact().starts_with("dh;modified;my%20arm;p~j%201%3Bx,"), "{}", named.to_compact());
        // Hand-written links may use expressions; bad ones name the field.
        let typed = RobotDefinition::from_compact("dh;standard;arm;r,0,pi/2,0.4,0;r,0.5,0,0,30deg").unwrap();
        assert!(matches!(typed, RobotDefinition::Dh(ref d) if d.joints[0].alpha == std::f64::consts::FRAC_PI_2));
        let err = RobotDefinition::from_compact("dh;standard;arm;r,0,pi/2,x,0").unwrap_err().to_string();
        assert!(err.starts_with("joints[0][2]"), "{err}");
    }

    #[test]
    fn a_table_written_out_in_full_reads() {
        // Every key given, the joint variable's as 0: the same as without it.
        let full = r#"{"name": "x", "convention": "standard", "joints": [{"type": "revolute", "a": 1, "alpha": 0, "d": 0, "theta": 0, "offset": 0}]}"#;
        let short =
            r#"{"name": "x", "convention": "standard", "joints": [{"type": "revolute", "a": 1, "alpha": 0, "d": 0}]}"#;
        assert_eq!(RobotDefinition::from_json(full).unwrap(), RobotDefinition::from_json(short).unwrap());
    }

    #[test]
    fn every_field_is_checked() {
        let cases = [
            (
                r#"{"name": "x", "convention": "standard", "joints": [{"type": "revolute", "a": 0, "alpha": 0}]}"#,
                "joints[0].d: missing",
            ),
            (r#"{"name": "x", "convention": "std", "joints": []}"#, "convention"),
            (r#"{"name": "x", "convention": "standard", "joints": []}"#, "at least one joint"),
            (
                r#"{"name": "x", "convention": "standard", "joints": [{"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 1}]}"#,
                "joints[0].theta",
            ),
            (
                r#"{"name": "x", "convention": "standard", "joints": [{"type": "prismatic", "a": 0, "alpha": 0, "theta": 0, "d": 1}]}"#,
                "joints[0].d",
            ),
            (
                r#"{"name": "x", "convention": "standard", "joints": [{"type": "revolute", "a": "two", "alpha": 0, "d": 0}]}"#,
                "joints[0].a",
            ),
            (
                r#"{"name": "x", "convention": "standard", "joints": [{"type": "revolute", "a": 0, "alhpa": 0, "d": 0}]}"#,
                "joints[0].alhpa: unknown field",
            ),
            (
                r#"{"name": "x", "convention": "standard", "joints": [{"type": "revolute", "a": 0, "alpha": 0, "d": 0, "limits": [1, 0]}]}"#,
                "joints[0].limits",
            ),
            (
                r#"{"name": "x", "convention": "standard", "joints": [{"type": "revolute", "a": 0, "alpha": 0, "d": 0}], "tool": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#,
                "tool: the upper-left 3×3 is not a rotation",
            ),
            (
                r#"{"name": "x", "home": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "frame": "space", "screws": [[0,0,1,0,0,0]]}"#,
                "order: missing",
            ),
            (
                r#"{"name": "x", "home": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "frame": "space", "order": "wv", "screws": [[0,0,2,0,0,0]]}"#,
                "screws[0]: |ω|",
            ),
            (
                r#"{"name": "x", "home": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "frame": "space", "order": "wv", "screws": [[0,0,1,0,0,0.5]]}"#,
                "screws[0]: pitch",
            ),
            (
                r#"{"name": "x", "home": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "frame": "space", "order": "wv", "screws": [[0,0,1,0,0]]}"#,
                "screws[0]: expected 6",
            ),
            (
                r#"{"name": "x", "home": [[1,0,0,0],[0,1,0,0],[0,0,1,0]], "frame": "space", "order": "wv", "screws": [[0,0,1,0,0,0]]}"#,
                "home: expected 4 rows",
            ),
            (
                r#"{"name": "x", "home": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "frame": "space", "order": "wv", "screws": [[0,0,1,0,0,0]], "limits": [[0, 1], [0, 1]]}"#,
                "limits: 2 entries for 1 screws",
            ),
            ("[1, 2]", "expected an object"),
            ("{\"name\": ", "not a JSON"),
        ];
        for (text, expected) in cases {
            let err = RobotDefinition::from_json(text).unwrap_err().to_string();
            assert!(err.contains(expected), "{text}\n→ {err}\n(expected {expected})");
        }
    }
}
