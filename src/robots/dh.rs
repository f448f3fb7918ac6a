//! Denavit–Hartenberg tables, standard (Spong, Robotics Toolbox `DHRobot`) and modified
//! (Craig), turned into the one [`Chain`] model.
//!
//! Standard row i: `ᶦ⁻¹Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ)`; joint i moves about/along `zᵢ₋₁`.
//! Modified row i (Craig's layout, each row holds `αᵢ₋₁, aᵢ₋₁, dᵢ, θᵢ`):
//! `ᶦ⁻¹Tᵢ = Rx(αᵢ₋₁) Tx(aᵢ₋₁) Rz(θᵢ) Tz(dᵢ)`; joint i moves about/along `zᵢ`.
//! For a revolute row `θ` is the joint value plus the row's `theta` (offset); for a prismatic
//! row `d` is the joint value plus the row's `d`.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Translation3, UnitQuaternion, Vector3};

use crate::kinematics::chain::{Chain, Dof, Joint, JointDrive, JointKind, JointLimits};
use crate::kinematics::{KinematicsError, Transform};

/// Which DH convention a table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH.
    Standard,
    /// Modified (proximal, Craig) DH.
    Modified,
}

/// One row of a DH table (metres, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct DhRow {
    /// The joint's name.
    pub name: String,
    /// Revolute (θ varies) or prismatic (d varies).
    pub kind: JointKind,
    /// Link length `a` (modified: `aᵢ₋₁`).
    pub a: f64,
    /// Link twist `α` (modified: `αᵢ₋₁`).
    pub alpha: f64,
    /// Link offset `d` (the constant part for a prismatic joint).
    pub d: f64,
    /// Joint angle `θ` (the constant offset for a revolute joint).
    pub theta: f64,
    /// Position limits of the joint variable.
    pub limits: Option<JointLimits>,
}

impl DhRow {
    /// A revolute row with zero offset.
    pub fn revolute(name: &str, a: f64, alpha: f64, d: f64, limits: Option<(f64, f64)>) -> Self {
        Self {
            name: name.to_owned(),
            kind: JointKind::Revolute,
            a,
            alpha,
            d,
            theta: 0.0,
            limits: limits.map(|(lower, upper)| JointLimits { lower, upper }),
        }
    }

    /// A prismatic row with constant angle `theta`.
    pub fn prismatic(name: &str, a: f64, alpha: f64, theta: f64, limits: Option<(f64, f64)>) -> Self {
        Self {
            name: name.to_owned(),
            kind: JointKind::Prismatic,
            a,
            alpha,
            d: 0.0,
            theta,
            limits: limits.map(|(lower, upper)| JointLimits { lower, upper }),
        }
    }
}

/// A DH table with optional base and tool transforms.
#[derive(Debug, Clone, PartialEq)]
pub struct DhTable {
    /// Standard or modified.
    pub convention: DhConvention,
    /// The rows, base to tool.
    pub rows: Vec<DhRow>,
    /// Transform from the robot's base frame to DH frame 0.
    pub base_from_frame0: Transform,
    /// Transform from the last DH frame to the tool.
    pub last_frame_from_tool: Transform,
}

fn rot_x(angle: f64) -> Transform {
    Transform::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle))
}

fn rot_z(angle: f64) -> Transform {
    Transform::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle))
}

fn trans(x: f64, y: f64, z: f64) -> Transform {
    Transform::translation(x, y, z)
}

/// `π/2`, for DH twists typed as multiples of right angles.
pub const RIGHT_ANGLE: f64 = FRAC_PI_2;

impl DhTable {
    /// A table without base or tool transforms.
    pub fn new(convention: DhConvention, rows: Vec<DhRow>) -> Self {
        Self { convention, rows, base_from_frame0: Transform::identity(), last_frame_from_tool: Transform::identity() }
    }

    /// Sets the tool transform (e.g. a flange offset).
    pub fn with_tool(mut self, last_frame_from_tool: Transform) -> Self {
        self.last_frame_from_tool = last_frame_from_tool;
        self
    }

    /// The chain of this table.
    pub fn to_chain(&self, name: &str) -> Result<Chain, KinematicsError> {
        let mut joints = Vec::with_capacity(self.rows.len());
        let mut dofs = Vec::with_capacity(self.rows.len());
        // The fixed transform still to apply before the next joint's frame.
        let mut pending = self.base_from_frame0;
        for (i, row) in self.rows.iter().enumerate() {
            for (what, x) in [("a", row.a), ("alpha", row.alpha), ("d", row.d), ("theta", row.theta)] {
                if !x.is_finite() {
                    return Err(KinematicsError::NonFiniteParameter { what, joint: row.name.clone() });
                }
            }
            let (pre, post, offset) = match (self.convention, row.kind) {
                (DhConvention::Standard, JointKind::Revolute) => (
                    Transform::identity(),
                    trans(0.0, 0.0, row.d) * trans(row.a, 0.0, 0.0) * rot_x(row.alpha),
                    row.theta,
                ),
                (DhConvention::Standard, JointKind::Prismatic) => {
                    (rot_z(row.theta), trans(row.a, 0.0, 0.0) * rot_x(row.alpha), row.d)
                }
                (DhConvention::Modified, JointKind::Revolute) => (
                    rot_x(row.alpha) * trans(row.a, 0.0, 0.0) * trans(0.0, 0.0, row.d),
                    Transform::identity(),
                    row.theta,
                ),
                (DhConvention::Modified, JointKind::Prismatic) => {
                    (rot_x(row.alpha) * trans(row.a, 0.0, 0.0) * rot_z(row.theta), Transform::identity(), row.d)
                }
            };
            joints.push(Joint {
                name: row.name.clone(),
                kind: row.kind,
                parent_from_joint: pending * pre,
                axis: Vector3::z_axis(),
                drive: JointDrive::direct(i, offset),
            });
            dofs.push(Dof { name: row.name.clone(), kind: row.kind, limits: row.limits });
            pending = post;
        }
        Chain::new(name, joints, dofs, pending * self.last_frame_from_tool)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The textbook product of DH matrices, written out independently of `to_chain`.
    fn standard_dh_product(rows: &[(f64, f64, f64, f64)]) -> nalgebra::Matrix4<f64> {
        let mut t = nalgebra::Matrix4::identity();
        for &(a, alpha, d, theta) in rows {
            let (st, ct) = theta.sin_cos();
            let (sa, ca) = alpha.sin_cos();
            #[rustfmt::skip]
            let a_i = nalgebra::Matrix4::new(
                ct, -st * ca, st * sa, a * ct,
                st, ct * ca, -ct * sa, a * st,
                0.0, sa, ca, d,
                0.0, 0.0, 0.0, 1.0,
            );
            t *= a_i;
        }
        t
    }

    fn modified_dh_product(rows: &[(f64, f64, f64, f64)]) -> nalgebra::Matrix4<f64> {
        let mut t = nalgebra::Matrix4::identity();
        for &(a, alpha, d, theta) in rows {
            let (st, ct) = theta.sin_cos();
            let (sa, ca) = alpha.sin_cos();
            #[rustfmt::skip]
            let a_i = nalgebra::Matrix4::new(
                ct, -st, 0.0, a,
                st * ca, ct * ca, -sa, -sa * d,
                st * sa, ct * sa, ca, ca * d,
                0.0, 0.0, 0.0, 1.0,
            );
            t *= a_i;
        }
        t
    }

    #[test]
    fn standard_and_modified_match_the_textbook_matrices() {
        let params = [(0.3, 0.4, 0.2, 0.1), (0.5, -1.2, 0.0, 0.0), (0.0, 0.9, 0.25, -0.3)];
        let q = [0.7, -0.4, 1.9];
        for convention in [DhConvention::Standard, DhConvention::Modified] {
            let rows = vec![
                DhRow { theta: params[0].3, ..DhRow::revolute("j1", params[0].0, params[0].1, params[0].2, None) },
                DhRow { d: params[1].2, ..DhRow::prismatic("j2", params[1].0, params[1].1, params[1].3, None) },
                DhRow { theta: params[2].3, ..DhRow::revolute("j3", params[2].0, params[2].1, params[2].2, None) },
            ];
            let chain = DhTable::new(convention, rows).to_chain("t").unwrap();
            let actual = chain.base_from_tool(&q).unwrap().to_homogeneous();
            let numeric: Vec<(f64, f64, f64, f64)> = vec![
                (params[0].0, params[0].1, params[0].2, params[0].3 + q[0]),
                (params[1].0, params[1].1, params[1].2 + q[1], params[1].3),
                (params[2].0, params[2].1, params[2].2, params[2].3 + q[2]),
            ];
            let expected = match convention {
                DhConvention::Standard => standard_dh_product(&numeric),
                DhConvention::Modified => modified_dh_product(&numeric),
            };
            assert!((actual - expected).abs().max() < 1e-14, "{convention:?}: {actual} vs {expected}");
        }
    }
}
