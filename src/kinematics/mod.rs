//! The kinematics core: serial chains, forward kinematics, every Jacobian of the seed note,
//! singularity analysis, ellipsoids and resolved-rate motion, snapping to singular poses,
//! self-motion, manipulability maps and workspace clouds.
//!
//! Pure `f64` math on nalgebra. Nothing in this module may depend on the GPU, the UI or file
//! formats: robots are turned into a [`Chain`] in `crate::robots`, and pictures are drawn in
//! `crate::render`.
//!
//! Conventions: twists and Jacobian rows are `[v; ω]` (linear first); radians and metres;
//! transforms are named by frames (`base_from_tool`).

pub mod analytical;
pub mod analyze;
pub(crate) mod axis_steps;
pub mod chain;
pub mod construction;
pub mod contour;
pub mod conventions;
pub mod dexterity;
pub mod ellipsoid;
pub mod finite_difference;
pub mod forward;
mod householder;
pub mod jacobian;
pub mod jacobian_derivative;
pub mod jacobian_matrix;
pub mod joint_map;
pub(crate) mod lines;
pub mod pattern_masks;
pub mod patterns;
pub mod resolved_rate;
pub mod sampling;
pub mod se3;
pub mod self_motion;
pub mod singularity;
pub mod small_svd;
pub mod snap;
pub mod svd;
pub mod symmetric3;
pub mod trig;
pub mod velocity;
pub mod workspace;

pub use analytical::EulerConvention;
pub use chain::{Chain, Dof, Joint, JointDrive, JointKind, JointLimits};
pub use jacobian::{Jacobian, JacobianKind, ReferenceFrame};
pub use se3::{Transform, Twist};
pub use singularity::{AnalysisOptions, RowSet, SingularityAnalysis};

/// Default absolute tolerance on singular values for rank decisions (see
/// [`AnalysisOptions`]): a singular value `σ ≤ 1e-9` counts as zero.
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-9;

/// Default tolerance for the geometric singularity patterns (parallel axes, distances
/// between axes), in metres and unit-vector components.
pub const DEFAULT_GEOMETRY_TOLERANCE: f64 = 1e-9;

/// Default tolerance on `|det B(α)|` below which an Euler-angle representation is refused
/// as singular.
pub const DEFAULT_REPRESENTATION_TOLERANCE: f64 = 1e-9;

/// Everything that can go wrong in the kinematics core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// The chain has no movable joint.
    #[error("the chain has no movable joints (0 degrees of freedom); a Jacobian needs at least one")]
    ZeroDof,
    /// The wrong number of joint values was given.
    #[error("expected {expected} joint values ({names}), got {got}")]
    WrongJointCount {
        /// Degrees of freedom of the chain.
        expected: usize,
        /// Joint names, comma separated.
        names: String,
        /// Number of values given.
        got: usize,
    },
    /// A joint value is NaN or infinite.
    #[error("joint value {index} ({name}) is {value}; joint values must be finite numbers")]
    NonFiniteJointValue {
        /// Zero-based index of the value.
        index: usize,
        /// The joint's name.
        name: String,
        /// The offending value.
        value: f64,
    },
    /// A number in the chain description is NaN or infinite.
    #[error("{what} of joint '{joint}' is not a finite number")]
    NonFiniteParameter {
        /// Which quantity.
        what: &'static str,
        /// The joint's name.
        joint: String,
    },
    /// A joint axis has zero length.
    #[error("joint '{joint}' has a zero-length axis")]
    ZeroAxis {
        /// The joint's name.
        joint: String,
    },
    /// A joint refers to a degree of freedom that does not exist.
    #[error("joint '{joint}' is driven by degree of freedom {dof}, but the chain has only {dofs}")]
    BadDrive {
        /// The joint's name.
        joint: String,
        /// The requested degree of freedom.
        dof: usize,
        /// The number of degrees of freedom.
        dofs: usize,
    },
    /// Joint limits that are not finite or not in order.
    #[error("limits of joint '{joint}' are [{lower}, {upper}]; the lower must be below the upper, both finite")]
    BadLimits {
        /// The degree of freedom's name.
        joint: String,
        /// The lower limit given.
        lower: f64,
        /// The upper limit given.
        upper: f64,
    },
    /// A degree of freedom drives no joint.
    #[error("degree of freedom '{name}' drives no joint")]
    UnusedDof {
        /// The degree of freedom's name.
        name: String,
    },
    /// A screw given for a revolute joint has a non-zero pitch (`ω · v ≠ 0`) or zero `ω`.
    #[error("screw of joint '{joint}' is not a {expected} joint twist: {reason}")]
    BadScrew {
        /// The joint's name.
        joint: String,
        /// "revolute" or "prismatic".
        expected: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A tolerance or damping argument is not a positive finite number.
    #[error("{what} must be a positive finite number, got {value}")]
    BadTolerance {
        /// Which argument.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A count (samples, steps) outside what is accepted.
    #[error("{what} must be 1 to {max}, got {value}")]
    BadCount {
        /// Which count.
        what: &'static str,
        /// The value given.
        value: usize,
        /// The largest accepted.
        max: usize,
    },
    /// A matrix or vector has the wrong shape for the operation.
    #[error("{what}: expected {expected}, got {got}")]
    ShapeMismatch {
        /// The operation.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Given size.
        got: usize,
    },
    /// An Euler-angle representation is singular: the analytical Jacobian does not exist here,
    /// although the arm itself may be perfectly regular.
    #[error(
        "the {convention} Euler-angle representation is singular here ({condition}, |det B(α)| = {det:.3e} ≤ {tolerance:.1e}): \
         this is a singularity of the angle representation, not of the arm; use the geometric Jacobian or another representation"
    )]
    RepresentationSingular {
        /// "ZYZ" or "roll-pitch-yaw".
        convention: &'static str,
        /// Which angle condition, e.g. `sin θ = 0`.
        condition: &'static str,
        /// The determinant found.
        det: f64,
        /// The tolerance used.
        tolerance: f64,
    },
    /// A frame or reference point was asked of a Jacobian that has its own fixed reference.
    #[error(
        "the {kind} Jacobian has a fixed reference (spatial: base frame and origin; body: tool frame and origin; \
         analytical: base axes); --frame/--point apply to the geometric Jacobian (analytical: --point only)"
    )]
    ReferenceNotApplicable {
        /// The kind's name.
        kind: &'static str,
    },
    /// The SVD did not converge (only possible for non-finite input).
    #[error("the singular value decomposition did not converge")]
    SvdFailed,
    /// A reference point or other vector argument is not finite.
    #[error("{what} must be finite")]
    NonFiniteInput {
        /// Which argument.
        what: &'static str,
    },
    /// Self-motion asked of a chain without a null space at the pose.
    #[error(
        "no null space: the Jacobian's rows [{rows}] have rank {rank} with {dof} joints here, so no joint can move without moving the tool (hold fewer rows, e.g. --rows linear, or take a redundant arm such as the panda)"
    )]
    NoNullSpace {
        /// The rows held (labels, comma separated).
        rows: String,
        /// Degrees of freedom.
        dof: usize,
        /// The rank there.
        rank: usize,
    },
}
