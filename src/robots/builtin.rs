//! The built-in robots, each with named parameters (`--param name=value`) and their ranges.
//!
//! | name | model | entry |
//! |---|---|---|
//! | `planar2r` | Spong's two-link planar arm, zero pose along +x | standard DH |
//! | `scara` | the seed's SCARA (its Ex 1): joints 1–3 about +z, joint 4 along +z, zero pose along +y | PoE screws |
//! | `elbow` | Spong's elbow manipulator with a spherical wrist | standard DH |
//! | `puma560` | Robotics Toolbox `DH.Puma560` | standard DH |
//! | `stanford` | Robotics Toolbox `DH.Stanford` | standard DH |
//! | `ur5` | Universal Robots' published DH | standard DH |
//! | `panda` | Franka's modified DH, flange, no hand | modified DH |

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::RobotError;
use super::dh::{DhConvention, DhRow, DhTable, RIGHT_ANGLE};
use crate::kinematics::chain::{Chain, JointKind, JointLimits, ScrewJoint};
use crate::kinematics::se3::{prismatic_twist, revolute_twist};
use crate::kinematics::{KinematicsError, RowSet, Transform};

/// A named, bounded parameter of a built-in robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// Name used with `--param`.
    pub name: &'static str,
    /// Default value.
    pub default: f64,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// What it is.
    pub description: &'static str,
}

/// A built-in robot model.
#[derive(Debug, Clone, Copy)]
pub struct BuiltinRobot {
    /// Name used with `--robot`.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// How the model is defined (`standard DH`, `modified DH`, `PoE screws`).
    pub model: &'static str,
    /// Where its numbers come from (the default parameters and limits equal it to the last
    /// printed digit; `tests/builtin_sources.rs` checks them against values copied from it).
    pub source: &'static str,
    /// Its parameters, in the order `build` takes them.
    pub params: &'static [ParamSpec],
    /// Named poses at the default parameters: `home` (regular) first, then singular poses named
    /// by their kind (`wrist`, `elbow`, `shoulder`, `boundary`); each is checked by a test.
    pub poses: &'static [(&'static str, &'static [f64])],
    /// The rows of the geometric Jacobian that make up the robot's task (a planar arm moves in
    /// its plane: its singularities show in the linear rows, its 6-row Jacobian never loses rank).
    pub task_rows: RowSet,
    build: fn(&[f64]) -> Result<Chain, KinematicsError>,
}

const fn length(name: &'static str, default: f64, description: &'static str) -> ParamSpec {
    ParamSpec { name, default, min: 0.0, max: 10.0, description }
}

const fn signed(name: &'static str, default: f64, description: &'static str) -> ParamSpec {
    ParamSpec { name, default, min: -10.0, max: 10.0, description }
}

const DEG: f64 = PI / 180.0;

/// An inch in metres (Robotics Toolbox writes several lengths in inches).
const INCH: f64 = 0.0254;

/// Every built-in robot.
pub const BUILTINS: &[BuiltinRobot] = &[
    BuiltinRobot {
        name: "planar2r",
        description: "Spong's two-link planar arm (revolute, revolute), zero pose along +x",
        model: "standard DH",
        source: "the seed note's two-link planar manipulator (Spong; symbolic a1, a2; defaults 1 m and limits ±π chosen here)",
        params: &[length("a1", 1.0, "link 1 length (m)"), length("a2", 1.0, "link 2 length (m)")],
        poses: &[("home", &[0.3, 1.2]), ("boundary", &[0.3, 0.0]), ("folded", &[0.3, PI])],
        task_rows: RowSet::Linear,
        build: |p| planar2r(p[0], p[1]),
    },
    BuiltinRobot {
        name: "scara",
        description: "the seed note's SCARA: joints 1-3 revolute about +z, joint 4 prismatic along +z, zero pose along +y",
        model: "PoE screws",
        source: "the seed note's Ex 1, SCARA robot (symbolic l0, l1, l2; defaults and limits chosen here)",
        params: &[
            length("l0", 0.5, "height of the arm plane and home tool height (m)"),
            length("l1", 0.4, "link 1 length (m)"),
            length("l2", 0.3, "link 2 length (m)"),
        ],
        poses: &[("home", &[0.4, 0.6, 0.2, -0.1]), ("boundary", &[0.4, 0.0, 0.2, -0.1])],
        task_rows: RowSet::All,
        build: |p| scara(p[0], p[1], p[2]),
    },
    BuiltinRobot {
        name: "elbow",
        description: "Spong's elbow manipulator with a spherical wrist (RMC Tables 3.1 and 3.3)",
        model: "standard DH",
        source: "Spong et al., Robot Modeling and Control, Tables 3.1 and 3.3 (symbolic; defaults chosen here; limits ±π chosen here)",
        params: &[
            length("d1", 0.4, "shoulder height (m)"),
            length("a2", 0.5, "upper arm length (m)"),
            length("a3", 0.5, "forearm length, elbow to wrist centre (m)"),
            length("d6", 0.1, "wrist centre to tool (m)"),
        ],
        poses: &[
            ("home", &[0.0, 0.6, -1.2, 0.0, 0.8, 0.0]),
            ("wrist", &[0.0, 0.6, -1.2, 0.0, 0.0, 0.0]),
            ("elbow", &[0.0, 0.6, 0.0, 0.0, 0.8, 0.0]),
            ("shoulder", &[0.0, 0.6, PI - 1.2, 0.3, 0.8, 0.2]),
        ],
        task_rows: RowSet::All,
        build: |p| elbow(p[0], p[1], p[2], p[3]),
    },
    BuiltinRobot {
        name: "puma560",
        description: "Unimation PUMA 560 as in Robotics Toolbox for Python (rtb.models.DH.Puma560)",
        model: "standard DH",
        source: "Robotics Toolbox for Python 1.5.0, roboticstoolbox/models/DH/Puma560.py (base = 26.45 * inch = 0.67183 m)",
        params: &[
            length("d1", 26.45 * INCH, "mounting surface to shoulder axis, 26.45 in (m)"),
            length("a2", 0.4318, "upper arm length (m)"),
            length("d3", 0.15005, "shoulder offset (m)"),
            signed("a3", 0.0203, "elbow offset (m)"),
            length("d4", 0.4318, "forearm length (m)"),
        ],
        poses: &[("home", &[0.0, 0.5, -0.3, 0.2, 0.4, 0.1]), ("wrist", &[0.0, 0.5, -0.3, 0.2, 0.0, 0.1])],
        task_rows: RowSet::All,
        build: |p| puma560(p[0], p[1], p[2], p[3], p[4]),
    },
    BuiltinRobot {
        name: "stanford",
        description: "the Stanford arm as in Robotics Toolbox for Python (rtb.models.DH.Stanford); joint 3 prismatic",
        model: "standard DH",
        source: "Robotics Toolbox for Python 1.5.0, roboticstoolbox/models/DH/Stanford.py",
        params: &[
            length("d1", 0.412, "base height (m)"),
            signed("d2", 0.154, "shoulder offset (m)"),
            signed("a3", 0.0203, "boom offset (m)"),
        ],
        poses: &[("home", &[0.3, -0.8, 0.6, 0.4, 0.7, 0.2]), ("wrist", &[0.3, -0.8, 0.6, 0.4, 0.0, 0.2])],
        task_rows: RowSet::All,
        build: |p| stanford(p[0], p[1], p[2]),
    },
    BuiltinRobot {
        name: "ur5",
        description: "Universal Robots UR5, published DH parameters",
        model: "standard DH",
        source: "Universal Robots, \"DH parameters for calculations of kinematics and dynamics\" (UR5 column); limits ±2π as UR's URDF",
        params: &[
            length("d1", 0.089159, "base height (m)"),
            signed("a2", -0.425, "upper arm (m)"),
            signed("a3", -0.39225, "forearm (m)"),
            signed("d4", 0.10915, "wrist 1 offset (m)"),
            signed("d5", 0.09465, "wrist 2 offset (m)"),
            signed("d6", 0.0823, "wrist 3 to flange (m)"),
        ],
        poses: &[
            ("home", &[0.3, -1.2, 1.4, -1.6, -1.4, 0.2]),
            ("elbow", &[0.3, -1.2, 0.0, -1.2, 1.4, 0.2]),
            ("wrist", &[0.3, -1.2, 1.4, -1.6, 0.0, 0.2]),
        ],
        task_rows: RowSet::All,
        build: |p| ur5(&[p[0], p[1], p[2], p[3], p[4], p[5]]),
    },
    BuiltinRobot {
        name: "panda",
        description: "Franka Emika Panda, Franka's modified DH, flange frame, no hand",
        model: "modified DH",
        source: "Franka Emika documentation, \"Robot and interface specifications\" (kinematics table, flange d = 0.107, joint limits)",
        params: &[
            length("d1", 0.333, "base to joint 2 (m)"),
            length("d3", 0.316, "joint 2 to joint 4, along the arm (m)"),
            signed("a4", 0.0825, "elbow offset a3 = -a4 (m)"),
            length("d5", 0.384, "joint 4 to joint 6, along the arm (m)"),
            signed("a7", 0.088, "wrist offset (m)"),
            length("flange", 0.107, "joint 7 to flange (m)"),
        ],
        poses: &[("home", &[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])],
        task_rows: RowSet::All,
        build: |p| panda(&[p[0], p[1], p[2], p[3], p[4], p[5]]),
    },
];

/// The built-in robot called `name`.
pub fn find(name: &str) -> Option<&'static BuiltinRobot> {
    BUILTINS.iter().find(|r| r.name == name)
}

impl BuiltinRobot {
    /// The default parameter values.
    pub fn defaults(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.default).collect()
    }

    /// The chain with the given parameter overrides (`name → value`); unknown names and
    /// out-of-range or non-finite values are errors.
    pub fn chain(&self, overrides: &[(String, f64)]) -> Result<Chain, RobotError> {
        let mut values = self.defaults();
        for (name, value) in overrides {
            let Some(index) = self.params.iter().position(|p| p.name == name) else {
                return Err(RobotError::UnknownParameter {
                    robot: self.name.to_owned(),
                    name: name.clone(),
                    known: self.params.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
                });
            };
            let spec = &self.params[index];
            if !(value.is_finite() && *value >= spec.min && *value <= spec.max) {
                return Err(RobotError::ParameterOutOfRange {
                    robot: self.name.to_owned(),
                    name: name.clone(),
                    value: *value,
                    min: spec.min,
                    max: spec.max,
                });
            }
            values[index] = *value;
        }
        Ok((self.build)(&values)?)
    }

    /// The chain with every parameter given, in [`BuiltinRobot::params`] order (checked as
    /// [`BuiltinRobot::chain`] checks overrides).
    pub fn chain_with_values(&self, values: &[f64]) -> Result<Chain, RobotError> {
        let overrides: Vec<(String, f64)> =
            self.params.iter().zip(values).map(|(p, v)| (p.name.to_owned(), *v)).collect();
        self.chain(&overrides)
    }
}

/// Spong's two-link planar arm with link lengths `a1`, `a2`.
pub fn planar2r(a1: f64, a2: f64) -> Result<Chain, KinematicsError> {
    DhTable::new(
        DhConvention::Standard,
        vec![
            DhRow::revolute("q1", a1, 0.0, 0.0, Some((-PI, PI))),
            DhRow::revolute("q2", a2, 0.0, 0.0, Some((-PI, PI))),
        ],
    )
    .to_chain("planar2r")
}

/// The seed's SCARA from its screws: `ξ₁, ξ₂, ξ₃` revolute about +z through `(0, 0)`,
/// `(0, l1)`, `(0, l1 + l2)` and `ξ₄` prismatic along +z; `g_st(0) = (I, (0, l1 + l2, l0))`.
/// The axis points sit at height `l0` (where the arm is); the twists do not depend on it.
pub fn scara(l0: f64, l1: f64, l2: f64) -> Result<Chain, KinematicsError> {
    let z = Vector3::z();
    let screw = |name: &str, kind, twist| ScrewJoint {
        name: name.to_owned(),
        kind,
        twist,
        limits: Some(match kind {
            JointKind::Revolute => JointLimits { lower: -PI, upper: PI },
            JointKind::Prismatic => JointLimits { lower: -l0, upper: 0.0 },
        }),
    };
    let screws = [
        screw("q1", JointKind::Revolute, revolute_twist(&z, &Vector3::new(0.0, 0.0, l0))),
        screw("q2", JointKind::Revolute, revolute_twist(&z, &Vector3::new(0.0, l1, l0))),
        screw("q3", JointKind::Revolute, revolute_twist(&z, &Vector3::new(0.0, l1 + l2, l0))),
        screw("q4", JointKind::Prismatic, prismatic_twist(&z)),
    ];
    Chain::from_screws("scara", &screws, Transform::translation(0.0, l1 + l2, l0))
}

/// Spong's elbow manipulator (Table 3.1: `a2`, `a3`, shoulder height `d1`) with his spherical
/// wrist (Table 3.3, `d6` to the tool). The wrist centre is `o₃`; `det J₁₁ = ±a₂ a₃ s₃ (a₂ c₂ + a₃ c₂₃)`.
pub fn elbow(d1: f64, a2: f64, a3: f64, d6: f64) -> Result<Chain, KinematicsError> {
    let r = RIGHT_ANGLE;
    let lim = Some((-PI, PI));
    DhTable::new(
        DhConvention::Standard,
        vec![
            DhRow::revolute("q1", 0.0, r, d1, lim),
            DhRow::revolute("q2", a2, 0.0, 0.0, lim),
            DhRow::revolute("q3", a3, 0.0, 0.0, lim),
            DhRow::revolute("q4", 0.0, -r, 0.0, lim),
            DhRow::revolute("q5", 0.0, r, 0.0, lim),
            DhRow::revolute("q6", 0.0, 0.0, d6, lim),
        ],
    )
    .to_chain("elbow")
}

/// The PUMA 560 of Robotics Toolbox for Python (standard DH, limits from `DH.Puma560`).
pub fn puma560(d1: f64, a2: f64, d3: f64, a3: f64, d4: f64) -> Result<Chain, KinematicsError> {
    let r = RIGHT_ANGLE;
    DhTable::new(
        DhConvention::Standard,
        vec![
            DhRow::revolute("q1", 0.0, r, d1, Some((-160.0 * DEG, 160.0 * DEG))),
            DhRow::revolute("q2", a2, 0.0, 0.0, Some((-45.0 * DEG, 225.0 * DEG))),
            DhRow::revolute("q3", a3, -r, d3, Some((-225.0 * DEG, 45.0 * DEG))),
            DhRow::revolute("q4", 0.0, r, d4, Some((-110.0 * DEG, 170.0 * DEG))),
            DhRow::revolute("q5", 0.0, -r, 0.0, Some((-100.0 * DEG, 100.0 * DEG))),
            DhRow::revolute("q6", 0.0, 0.0, 0.0, Some((-266.0 * DEG, 266.0 * DEG))),
        ],
    )
    .to_chain("puma560")
}

/// The Stanford arm of Robotics Toolbox for Python; joint 3 is prismatic with `θ = −90°`.
pub fn stanford(d1: f64, d2: f64, a3: f64) -> Result<Chain, KinematicsError> {
    let r = RIGHT_ANGLE;
    DhTable::new(
        DhConvention::Standard,
        vec![
            DhRow::revolute("q1", 0.0, -r, d1, Some((-170.0 * DEG, 170.0 * DEG))),
            DhRow::revolute("q2", 0.0, r, d2, Some((-170.0 * DEG, 170.0 * DEG))),
            DhRow::prismatic("q3", a3, 0.0, -r, Some((12.0 * INCH, 50.0 * INCH))),
            DhRow::revolute("q4", 0.0, -r, 0.0, Some((-170.0 * DEG, 170.0 * DEG))),
            DhRow::revolute("q5", 0.0, r, 0.0, Some((-90.0 * DEG, 90.0 * DEG))),
            DhRow::revolute("q6", 0.0, 0.0, 0.0, Some((-170.0 * DEG, 170.0 * DEG))),
        ],
    )
    .to_chain("stanford")
}

/// The UR5 from Universal Robots' published DH: `p = [d1, a2, a3, d4, d5, d6]`.
pub fn ur5(p: &[f64; 6]) -> Result<Chain, KinematicsError> {
    let r = RIGHT_ANGLE;
    let lim = Some((-2.0 * PI, 2.0 * PI));
    DhTable::new(
        DhConvention::Standard,
        vec![
            DhRow::revolute("shoulder_pan", 0.0, r, p[0], lim),
            DhRow::revolute("shoulder_lift", p[1], 0.0, 0.0, lim),
            DhRow::revolute("elbow", p[2], 0.0, 0.0, lim),
            DhRow::revolute("wrist_1", 0.0, r, p[3], lim),
            DhRow::revolute("wrist_2", 0.0, -r, p[4], lim),
            DhRow::revolute("wrist_3", 0.0, 0.0, p[5], lim),
        ],
    )
    .to_chain("ur5")
}

/// The Panda from Franka's modified DH table: `p = [d1, d3, a4, d5, a7, flange]`
/// (rows `a = (0, 0, 0, a4, −a4, 0, a7)`, `d = (d1, 0, d3, 0, d5, 0, 0)`,
/// `α = (0, −90°, 90°, 90°, −90°, 90°, 90°)`, then `Tz(flange)`), with Franka's joint limits.
pub fn panda(p: &[f64; 6]) -> Result<Chain, KinematicsError> {
    let r = RIGHT_ANGLE;
    DhTable::new(
        DhConvention::Modified,
        vec![
            DhRow::revolute("q1", 0.0, 0.0, p[0], Some((-2.8973, 2.8973))),
            DhRow::revolute("q2", 0.0, -r, 0.0, Some((-1.7628, 1.7628))),
            DhRow::revolute("q3", 0.0, r, p[1], Some((-2.8973, 2.8973))),
            DhRow::revolute("q4", p[2], r, 0.0, Some((-3.0718, -0.0698))),
            DhRow::revolute("q5", -p[2], -r, p[3], Some((-2.8973, 2.8973))),
            DhRow::revolute("q6", 0.0, r, 0.0, Some((-0.0175, 3.7525))),
            DhRow::revolute("q7", p[4], r, 0.0, Some((-2.8973, 2.8973))),
        ],
    )
    .with_tool(Transform::translation(0.0, 0.0, p[5]))
    .to_chain("panda")
}
