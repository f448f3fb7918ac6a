//! The manipulator Jacobians of the seed note, all rows `[v; ω]`:
//!
//! - spatial `Jˢ` by the PoE formula `ξ'ᵢ = Ad(e^{ξ̂₁θ₁}⋯e^{ξ̂ᵢ₋₁θᵢ₋₁}) ξᵢ` (base frame, velocity of
//!   the body point at the base origin; Pinocchio `WORLD`, Robotics Toolbox has no direct one);
//! - body `Jᵇ` by `ξ†ᵢ = Ad⁻¹(e^{ξ̂ᵢθᵢ}⋯e^{ξ̂ₙθₙ} g_st(0)) ξᵢ` (tool frame and origin; Pinocchio
//!   `LOCAL`, RTB `jacobe`);
//! - geometric `J` (Spong): columns `[zᵢ₋₁ × (oₙ − oᵢ₋₁); zᵢ₋₁]` or `[zᵢ₋₁; 0]`, base axes, tool
//!   origin (Pinocchio `LOCAL_WORLD_ALIGNED`, RTB `jacob0`), optionally expressed in the tool
//!   frame and/or for another point attached to the tool.
//!
//! The spatial and body Jacobians come from the exponentials, the geometric one from the
//! chain's local frames: two independent paths, tied together by `Jˢ = Ad(g_st) Jᵇ` and by
//! finite differences in the tests. The `_into` forms write into a caller-owned matrix and
//! allocate nothing.

use nalgebra::{Matrix3, Vector3};

use super::KinematicsError;
use super::analytical::{EulerConvention, analytical_from_geometric};
use super::chain::{Chain, JointDrive, JointKind};
use super::forward::transform_from_matrix;
pub use super::jacobian_matrix::{Jacobian, TWIST_ROWS, rotate_rows, rotate_rows_block};
use super::se3::{Transform, twist_from_parts};

/// Which Jacobian.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JacobianKind {
    /// Spatial `Jˢ` (base frame, base origin).
    Spatial,
    /// Body `Jᵇ` (tool frame, tool origin).
    Body,
    /// Geometric `J` (Spong): base axes, tool origin, unless a [`GeometricReference`] says
    /// otherwise.
    Geometric,
    /// Analytical with ZYZ Euler angles `R = Rz(φ) Ry(θ) Rz(ψ)`, rows `[x, y, z, φ, θ, ψ]`.
    AnalyticalZyz,
    /// Analytical with roll-pitch-yaw `R = Rz(yaw) Ry(pitch) Rx(roll)`,
    /// rows `[x, y, z, roll, pitch, yaw]`.
    AnalyticalRpy,
}

impl JacobianKind {
    /// Every kind, in the order the CLI lists them.
    pub const ALL: [JacobianKind; 5] = [
        JacobianKind::Spatial,
        JacobianKind::Body,
        JacobianKind::Geometric,
        JacobianKind::AnalyticalZyz,
        JacobianKind::AnalyticalRpy,
    ];

    /// The CLI / JSON name (`spatial`, `body`, `geometric`, `analytical-zyz`, `analytical-rpy`).
    pub fn name(self) -> &'static str {
        match self {
            JacobianKind::Spatial => "spatial",
            JacobianKind::Body => "body",
            JacobianKind::Geometric => "geometric",
            JacobianKind::AnalyticalZyz => "analytical-zyz",
            JacobianKind::AnalyticalRpy => "analytical-rpy",
        }
    }

    /// The kind with the given [`name`](Self::name).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The row labels: `vx … wz` for twists, `x y z φ θ ψ` / `x y z roll pitch yaw` for the
    /// analytical kinds.
    pub fn row_labels(self) -> [&'static str; 6] {
        match self {
            JacobianKind::AnalyticalZyz => ["x", "y", "z", "phi", "theta", "psi"],
            JacobianKind::AnalyticalRpy => ["x", "y", "z", "roll", "pitch", "yaw"],
            _ => TWIST_ROWS,
        }
    }

    /// The Euler convention of an analytical kind.
    pub fn euler_convention(self) -> Option<EulerConvention> {
        match self {
            JacobianKind::AnalyticalZyz => Some(EulerConvention::Zyz),
            JacobianKind::AnalyticalRpy => Some(EulerConvention::Rpy),
            _ => None,
        }
    }
}

/// The frame whose axes a geometric Jacobian's rows are expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ReferenceFrame {
    /// The base frame's axes (the default).
    #[default]
    Base,
    /// The tool frame's axes at the current configuration.
    Tool,
}

impl ReferenceFrame {
    /// `base` or `tool`.
    pub fn name(self) -> &'static str {
        match self {
            ReferenceFrame::Base => "base",
            ReferenceFrame::Tool => "tool",
        }
    }
}

/// Where a geometric (or analytical) Jacobian is referred: which frame's axes, and which point
/// attached to the tool (in tool coordinates) the linear velocity is of.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GeometricReference {
    /// Axes of the rows.
    pub frame: ReferenceFrame,
    /// The point attached to the tool, in tool coordinates (zero: the tool origin).
    pub point_in_tool: Vector3<f64>,
}

impl GeometricReference {
    /// True for the plain Spong Jacobian (base axes, tool origin).
    pub fn is_default(&self) -> bool {
        self.frame == ReferenceFrame::Base && self.point_in_tool == Vector3::zeros()
    }
}

fn check_columns(chain: &Chain, out: &Jacobian) -> Result<(), KinematicsError> {
    if out.ncols() != chain.dof_count() {
        return Err(KinematicsError::ShapeMismatch {
            what: "Jacobian columns",
            expected: chain.dof_count(),
            got: out.ncols(),
        });
    }
    Ok(())
}

/// Adds `multiplier · column` to column `dof` (the mimic-joint chain rule).
#[inline]
fn accumulate(out: &mut Jacobian, dof: Option<usize>, multiplier: f64, column: &nalgebra::Vector6<f64>) {
    if let Some(k) = dof {
        let mut col = out.column_mut(k);
        col.axpy(multiplier, column, 1.0);
    }
}

/// Writes joint `i`'s column: directly when joints and dofs are one-to-one, else by the chain
/// rule into its dof's column (which the caller zeroed).
#[inline]
fn store(out: &mut Jacobian, one_to_one: bool, i: usize, drive: &JointDrive, column: &nalgebra::Vector6<f64>) {
    if one_to_one {
        out.set_column(i, column);
    } else {
        accumulate(out, drive.dof, drive.multiplier, column);
    }
}

impl Chain {
    /// The spatial Jacobian `Jˢ(q)`, written into `out` (6 × n); returns `base_from_tool(q)`.
    /// Allocates nothing. Column i is `[oᵢ × zᵢ; zᵢ]` (revolute) or `[zᵢ; 0]` (prismatic) of
    /// joint i's world axis `zᵢ` through `oᵢ`, read off the walk between axes
    /// (`kinematics/axis_steps.rs`): the same twists as the seed's product-of-exponentials formula
    /// ([`Chain::spatial_jacobian_poe_into`], which the tests hold it to).
    pub fn spatial_jacobian_into(&self, q: &[f64], out: &mut Jacobian) -> Result<Transform, KinematicsError> {
        self.check_q(q)?;
        check_columns(self, out)?;
        let one_to_one = self.is_one_to_one();
        if !one_to_one {
            out.fill(0.0);
        }
        let joints = self.joints();
        let (r, p) = self.walk_axes(q, |i, z, o| {
            let column = match joints[i].kind {
                JointKind::Revolute => twist_from_parts(&o.cross(z), z),
                JointKind::Prismatic => twist_from_parts(z, &Vector3::zeros()),
            };
            store(out, one_to_one, i, &joints[i].drive, &column);
        });
        Ok(super::axis_steps::transform(&r, &p))
    }

    /// The spatial Jacobian by the seed's product-of-exponentials formula
    /// `ξ'ᵢ = Ad(e^{ξ̂₁θ₁}⋯e^{ξ̂ᵢ₋₁θᵢ₋₁}) ξᵢ`, written into `out`; returns `base_from_tool(q)`.
    pub fn spatial_jacobian_poe_into(&self, q: &[f64], out: &mut Jacobian) -> Result<Transform, KinematicsError> {
        self.check_q(q)?;
        check_columns(self, out)?;
        if !self.is_one_to_one() {
            out.fill(0.0);
        }
        // g = e^{ξ̂₁θ₁} ⋯ e^{ξ̂ᵢ₋₁θᵢ₋₁} as (R, p); column i = Ad_g ξᵢ = [R v + p × R ω; R ω].
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        for (i, joint) in self.poe_joints().iter().enumerate() {
            let column = match joint.kind {
                JointKind::Revolute => {
                    let w = r * joint.axis;
                    twist_from_parts(&(r * joint.linear + p.cross(&w)), &w)
                }
                JointKind::Prismatic => twist_from_parts(&(r * joint.axis), &Vector3::zeros()),
            };
            store(out, self.is_one_to_one(), i, &joint.drive, &column);
            let (re, pe) = joint.exp(joint.drive.value(q));
            p += r * pe;
            r *= re;
        }
        Ok(transform_from_matrix(&r, &p) * self.home_base_from_tool())
    }

    /// The spatial Jacobian `Jˢ(q)` (6 × n).
    ///
    /// ```
    /// use jaclab::robots::builtin;
    /// // The seed's SCARA at θ = 0: column 2 is [l1, 0, 0, 0, 0, 1].
    /// let scara = builtin::scara(0.5, 0.4, 0.3).unwrap();
    /// let js = scara.spatial_jacobian(&[0.0; 4]).unwrap();
    /// assert_eq!(js.column(1).as_slice(), &[0.4, 0.0, 0.0, 0.0, 0.0, 1.0]);
    /// ```
    pub fn spatial_jacobian(&self, q: &[f64]) -> Result<Jacobian, KinematicsError> {
        let mut out = Jacobian::zeros(self.dof_count());
        self.spatial_jacobian_into(q, &mut out)?;
        Ok(out)
    }

    /// The body Jacobian `Jᵇ(q)` by the seed's formula
    /// `ξ†ᵢ = Ad⁻¹(e^{ξ̂ᵢθᵢ}⋯e^{ξ̂ₙθₙ} g_st(0)) ξᵢ`, written into `out`; returns `base_from_tool(q)`.
    /// Allocates nothing.
    pub fn body_jacobian_into(&self, q: &[f64], out: &mut Jacobian) -> Result<Transform, KinematicsError> {
        self.check_q(q)?;
        check_columns(self, out)?;
        if !self.is_one_to_one() {
            out.fill(0.0);
        }
        // G = e^{ξ̂ᵢθᵢ} ⋯ e^{ξ̂ₙθₙ} g_st(0) as (R, p); column i = Ad_G⁻¹ ξᵢ = [Rᵀ(v − p × ω); Rᵀ ω].
        let home = self.home_base_from_tool();
        let mut r = home.rotation.to_rotation_matrix().into_inner();
        let mut p = home.translation.vector;
        for (i, joint) in self.poe_joints().iter().enumerate().rev() {
            let (re, pe) = joint.exp(joint.drive.value(q));
            p = re * p + pe;
            r = re * r;
            let column = match joint.kind {
                JointKind::Revolute => {
                    twist_from_parts(&r.tr_mul(&(joint.linear - p.cross(&joint.axis))), &r.tr_mul(&joint.axis))
                }
                JointKind::Prismatic => twist_from_parts(&r.tr_mul(&joint.axis), &Vector3::zeros()),
            };
            store(out, self.is_one_to_one(), i, &joint.drive, &column);
        }
        Ok(transform_from_matrix(&r, &p))
    }

    /// The body Jacobian `Jᵇ(q)` (6 × n).
    pub fn body_jacobian(&self, q: &[f64]) -> Result<Jacobian, KinematicsError> {
        let mut out = Jacobian::zeros(self.dof_count());
        self.body_jacobian_into(q, &mut out)?;
        Ok(out)
    }

    /// Spong's geometric Jacobian (base axes, tool origin) from the local frames, written into
    /// `out`; returns `base_from_tool(q)`. Allocates nothing.
    pub fn geometric_jacobian_into(&self, q: &[f64], out: &mut Jacobian) -> Result<Transform, KinematicsError> {
        self.check_q(q)?;
        check_columns(self, out)?;
        if self.is_one_to_one() {
            // One pass: park oᵢ₋₁ in the linear rows, then replace it by zᵢ₋₁ × (oₙ − oᵢ₋₁).
            let joints = self.joints();
            let (r, p) = self.walk_axes(q, |i, z, o| {
                let column = match joints[i].kind {
                    JointKind::Revolute => twist_from_parts(o, z),
                    JointKind::Prismatic => twist_from_parts(z, &Vector3::zeros()),
                };
                out.set_column(i, &column);
            });
            let base_from_tool = super::axis_steps::transform(&r, &p);
            let o_n = base_from_tool.translation.vector;
            for (i, joint) in self.joints().iter().enumerate() {
                if joint.kind == JointKind::Revolute {
                    let z = Vector3::new(out[(3, i)], out[(4, i)], out[(5, i)]);
                    let o = Vector3::new(out[(0, i)], out[(1, i)], out[(2, i)]);
                    out.fixed_view_mut::<3, 1>(0, i).copy_from(&z.cross(&(o_n - o)));
                }
            }
            Ok(base_from_tool)
        } else {
            // Coupled (mimic) joints share columns: find oₙ first, then sum the chain rule.
            let base_from_tool = self.base_from_tool(q)?;
            let o_n = base_from_tool.translation.vector;
            out.fill(0.0);
            let mut base_from_frame = Transform::identity();
            for joint in self.joints() {
                let base_from_joint = base_from_frame * joint.parent_from_joint;
                let z = base_from_joint.rotation * joint.axis.into_inner();
                let o = base_from_joint.translation.vector;
                let column = match joint.kind {
                    JointKind::Revolute => twist_from_parts(&z.cross(&(o_n - o)), &z),
                    JointKind::Prismatic => twist_from_parts(&z, &Vector3::zeros()),
                };
                accumulate(out, joint.drive.dof, joint.drive.multiplier, &column);
                base_from_frame = base_from_joint * joint.motion(joint.drive.value(q));
            }
            Ok(base_from_tool)
        }
    }

    /// Spong's geometric Jacobian `J(q)` (base axes, tool origin), 6 × n.
    ///
    /// ```
    /// use jaclab::robots::builtin;
    /// // Spong's two-link planar arm, stretched along +x: J's vy row is [2, 1].
    /// let arm = builtin::planar2r(1.0, 1.0).unwrap();
    /// let j = arm.geometric_jacobian(&[0.0, 0.0]).unwrap();
    /// assert_eq!((j[(1, 0)], j[(1, 1)]), (2.0, 1.0));
    /// ```
    pub fn geometric_jacobian(&self, q: &[f64]) -> Result<Jacobian, KinematicsError> {
        let mut out = Jacobian::zeros(self.dof_count());
        self.geometric_jacobian_into(q, &mut out)?;
        Ok(out)
    }

    /// The geometric Jacobian of the point `reference.point_in_tool` attached to the tool,
    /// with rows expressed in `reference.frame`'s axes (the note's block-diagonal rotation).
    pub fn geometric_jacobian_with(
        &self,
        q: &[f64],
        reference: &GeometricReference,
    ) -> Result<Jacobian, KinematicsError> {
        if !reference.point_in_tool.iter().all(|x| x.is_finite()) {
            return Err(KinematicsError::NonFiniteInput { what: "the reference point" });
        }
        let mut j = Jacobian::zeros(self.dof_count());
        let base_from_tool = self.geometric_jacobian_into(q, &mut j)?;
        let offset_in_base = base_from_tool.rotation * reference.point_in_tool;
        shift_reference_point(&mut j, &offset_in_base);
        if reference.frame == ReferenceFrame::Tool {
            rotate_rows(&mut j, &base_from_tool.rotation.inverse().to_rotation_matrix().into_inner());
        }
        Ok(j)
    }

    /// Any [`JacobianKind`] at `q`. `reference` applies to the geometric kind (frame and point)
    /// and to the analytical kinds (point only); `representation_tolerance` is the threshold on
    /// `|det B(α)|` for the analytical kinds.
    pub fn jacobian(
        &self,
        kind: JacobianKind,
        q: &[f64],
        reference: &GeometricReference,
        representation_tolerance: f64,
    ) -> Result<Jacobian, KinematicsError> {
        match kind {
            JacobianKind::Spatial | JacobianKind::Body if !reference.is_default() => {
                Err(KinematicsError::ReferenceNotApplicable { kind: kind.name() })
            }
            JacobianKind::Spatial => self.spatial_jacobian(q),
            JacobianKind::Body => self.body_jacobian(q),
            JacobianKind::Geometric => self.geometric_jacobian_with(q, reference),
            JacobianKind::AnalyticalZyz => {
                self.analytical_jacobian(q, reference, EulerConvention::Zyz, representation_tolerance)
            }
            JacobianKind::AnalyticalRpy => {
                self.analytical_jacobian(q, reference, EulerConvention::Rpy, representation_tolerance)
            }
        }
    }

    /// The analytical Jacobian `Jₐ = diag(I, B(α)⁻¹) J` for the Euler `convention`, of the
    /// point `reference.point_in_tool` (base axes only). Refuses with
    /// [`KinematicsError::RepresentationSingular`] where `|det B(α)| ≤ representation_tolerance`.
    pub fn analytical_jacobian(
        &self,
        q: &[f64],
        reference: &GeometricReference,
        convention: EulerConvention,
        representation_tolerance: f64,
    ) -> Result<Jacobian, KinematicsError> {
        if reference.frame != ReferenceFrame::Base {
            return Err(KinematicsError::ReferenceNotApplicable { kind: convention.kind_name() });
        }
        let j = self.geometric_jacobian_with(q, reference)?;
        let base_from_tool = self.base_from_tool(q)?;
        let (ja, _angles) =
            analytical_from_geometric(&j, &base_from_tool.rotation, convention, representation_tolerance)?;
        Ok(ja)
    }
}

/// Moves the reference point of a base-axes Jacobian by `offset_in_base`: the rows then give
/// the velocity of the point `o + offset` attached to the tool, `v' = v + ω × offset`.
pub fn shift_reference_point(j: &mut Jacobian, offset_in_base: &Vector3<f64>) {
    for mut col in j.column_iter_mut() {
        let w = Vector3::new(col[3], col[4], col[5]);
        let dv = w.cross(offset_in_base);
        col[0] += dv.x;
        col[1] += dv.y;
        col[2] += dv.z;
    }
}
