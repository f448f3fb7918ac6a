//! "The Jacobian is a derivative": every kind's columns by central differences of forward
//! kinematics, independent of the closed forms in [`super::jacobian`].
//!
//! Column `k` moves `q_k` by `±ε` (all other values held) and differentiates the tool pose
//! `g = base_from_tool`:
//! - spatial: `(ġ g⁻¹)∨`; body: `(g⁻¹ ġ)∨`, with `ġ ≈ (g(q + εe_k) − g(q − εe_k)) / 2ε`;
//! - geometric: `[ṗ; ω]` with `ṗ` of the reference point and `S(ω) = Ṙ Rᵀ`, then the asked axes;
//! - analytical: `[ṗ; α̇]` with the Euler angles' differences wrapped to `(−π, π]`.
//!
//! The error is `O(ε²)` plus rounding `O(u/ε)`: about `1e-10` near `ε = 1e-5` for arms of a
//! metre.

use nalgebra::{Matrix3, Matrix4, Vector3};

use super::KinematicsError;
use super::analytical::euler_angles;
use super::chain::Chain;
use super::jacobian::{GeometricReference, JacobianKind, ReferenceFrame};
use super::jacobian_matrix::Jacobian;

/// `(S + Sᵀ)`-free vee of a 3×3 matrix that should be skew: the average of both halves.
fn vee3(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) / 2.0
}

fn wrap(angle: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let a = angle.rem_euclid(two_pi);
    if a > std::f64::consts::PI { a - two_pi } else { a }
}

impl Chain {
    /// The Jacobian of `kind` at `q` by central differences with step `epsilon` (> 0): see the
    /// module documentation. `reference` applies as in [`Chain::jacobian`].
    pub fn finite_difference_jacobian(
        &self,
        kind: JacobianKind,
        q: &[f64],
        reference: &GeometricReference,
        epsilon: f64,
    ) -> Result<Jacobian, KinematicsError> {
        self.check_q(q)?;
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return Err(KinematicsError::BadTolerance { what: "the finite-difference step ε", value: epsilon });
        }
        if matches!(kind, JacobianKind::Spatial | JacobianKind::Body) && !reference.is_default() {
            return Err(KinematicsError::ReferenceNotApplicable { kind: kind.name() });
        }
        let g = self.base_from_tool(q)?;
        let g_inverse = g.inverse().to_homogeneous();
        let rotation = g.rotation.to_rotation_matrix().into_inner();
        let point = |t: &super::se3::Transform| (t * nalgebra::Point3::from(reference.point_in_tool)).coords;
        let mut out = Jacobian::zeros(self.dof_count());
        let mut moved = q.to_vec();
        for k in 0..self.dof_count() {
            moved[k] = q[k] + epsilon;
            let plus = self.base_from_tool(&moved)?;
            moved[k] = q[k] - epsilon;
            let minus = self.base_from_tool(&moved)?;
            moved[k] = q[k];
            let dg: Matrix4<f64> = (plus.to_homogeneous() - minus.to_homogeneous()) / (2.0 * epsilon);
            let column = match kind {
                JacobianKind::Spatial | JacobianKind::Body => {
                    let xi = if kind == JacobianKind::Spatial { dg * g_inverse } else { g_inverse * dg };
                    let w = vee3(&xi.fixed_view::<3, 3>(0, 0).into_owned());
                    let v = xi.fixed_view::<3, 1>(0, 3).into_owned();
                    super::se3::twist_from_parts(&v, &w)
                }
                JacobianKind::Geometric => {
                    let dr = dg.fixed_view::<3, 3>(0, 0).into_owned();
                    let w = vee3(&(dr * rotation.transpose()));
                    let v = (point(&plus) - point(&minus)) / (2.0 * epsilon);
                    if reference.frame == ReferenceFrame::Tool {
                        super::se3::twist_from_parts(&(rotation.transpose() * v), &(rotation.transpose() * w))
                    } else {
                        super::se3::twist_from_parts(&v, &w)
                    }
                }
                JacobianKind::AnalyticalZyz | JacobianKind::AnalyticalRpy => {
                    if reference.frame != ReferenceFrame::Base {
                        return Err(KinematicsError::ReferenceNotApplicable { kind: kind.name() });
                    }
                    let convention = kind.euler_convention().unwrap_or(super::EulerConvention::Zyz);
                    let a_plus = euler_angles(&plus.rotation.to_rotation_matrix().into_inner(), convention);
                    let a_minus = euler_angles(&minus.rotation.to_rotation_matrix().into_inner(), convention);
                    let rate = (a_plus - a_minus).map(wrap) / (2.0 * epsilon);
                    let v = (point(&plus) - point(&minus)) / (2.0 * epsilon);
                    super::se3::twist_from_parts(&v, &rate)
                }
            };
            out.set_column(k, &column);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::DEFAULT_REPRESENTATION_TOLERANCE;
    use crate::robots::builtin;

    #[test]
    fn every_kind_matches_its_closed_form() {
        let cases: [(&str, &[f64]); 3] = [
            ("scara", &[0.4, 0.6, 0.2, -0.1]),
            ("puma560", &[0.1, 0.5, -0.3, 0.2, 0.4, 0.1]),
            ("stanford", &[0.3, -0.8, 0.6, 0.4, 0.7, 0.2]),
        ];
        for (name, q) in cases {
            let chain = builtin::find(name).unwrap().chain(&[]).unwrap();
            let point =
                GeometricReference { frame: ReferenceFrame::Tool, point_in_tool: Vector3::new(0.1, -0.05, 0.2) };
            for kind in JacobianKind::ALL {
                for reference in [GeometricReference::default(), point] {
                    let Ok(exact) = chain.jacobian(kind, q, &reference, DEFAULT_REPRESENTATION_TOLERANCE) else {
                        continue;
                    };
                    let fd = chain.finite_difference_jacobian(kind, q, &reference, 1e-5).unwrap();
                    let worst = (exact - fd).abs().max();
                    assert!(worst < 1e-8, "{name} {kind:?} {reference:?}: {worst:e}");
                }
            }
        }
    }

    #[test]
    fn a_bad_step_is_refused() {
        let chain = builtin::find("planar2r").unwrap().chain(&[]).unwrap();
        for eps in [0.0, -1e-3, f64::NAN] {
            assert!(
                chain
                    .finite_difference_jacobian(JacobianKind::Geometric, &[0.1, 0.2], &Default::default(), eps)
                    .is_err()
            );
        }
    }
}
