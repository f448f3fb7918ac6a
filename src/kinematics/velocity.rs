//! The end effector's velocity for joint rates `q̇`: one physical twist seen in two frames
//! (`Vˢ = Ad(g) Vᵇ`), and the velocity of a point attached to the tool, `v_p = v + ω × r`.

use nalgebra::Vector3;

use super::KinematicsError;
use super::chain::Chain;
use super::se3::{Transform, Twist, apply_adjoint, twist_angular, twist_linear};

/// The tool's velocity at `q` for `q̇`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolVelocity {
    /// `base_from_tool(q)`.
    pub base_from_tool: Transform,
    /// `Vˢ = Jˢ q̇`: base axes, the velocity of the body point at the base origin.
    pub spatial: Twist,
    /// `Vᵇ = Jᵇ q̇`: tool axes, the velocity of the tool origin.
    pub body: Twist,
    /// `Ad(g) Vᵇ`, equal to `Vˢ` (the identity the side-by-side view shows).
    pub body_in_base: Twist,
}

/// The velocity of a point attached to the tool.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointVelocity {
    /// The point, base coordinates.
    pub point_in_base: Vector3<f64>,
    /// The lever `r` from the tool origin to the point, base axes.
    pub lever_in_base: Vector3<f64>,
    /// `v` of the tool origin, base axes.
    pub tool_velocity: Vector3<f64>,
    /// `ω`, base axes.
    pub angular_velocity: Vector3<f64>,
    /// `v_p = v + ω × r`, base axes.
    pub velocity: Vector3<f64>,
}

fn check_rates(chain: &Chain, qdot: &[f64]) -> Result<(), KinematicsError> {
    if qdot.len() != chain.dof_count() {
        return Err(KinematicsError::ShapeMismatch {
            what: "joint rates q̇",
            expected: chain.dof_count(),
            got: qdot.len(),
        });
    }
    if !qdot.iter().all(|x| x.is_finite()) {
        return Err(KinematicsError::NonFiniteInput { what: "the joint rates q̇" });
    }
    Ok(())
}

impl Chain {
    /// `Vˢ`, `Vᵇ` and `Ad(g) Vᵇ` at `q` for `qdot`.
    pub fn tool_velocity(&self, q: &[f64], qdot: &[f64]) -> Result<ToolVelocity, KinematicsError> {
        check_rates(self, qdot)?;
        let rates = nalgebra::DVector::from_column_slice(qdot);
        let spatial = self.spatial_jacobian(q)? * &rates;
        let body = self.body_jacobian(q)? * &rates;
        let base_from_tool = self.base_from_tool(q)?;
        let (spatial, body) = (Twist::from_column_slice(spatial.as_slice()), Twist::from_column_slice(body.as_slice()));
        Ok(ToolVelocity { base_from_tool, spatial, body, body_in_base: apply_adjoint(&base_from_tool, &body) })
    }

    /// The velocity of the point `point_in_tool` attached to the tool, at `q` for `qdot`.
    pub fn point_velocity(
        &self,
        q: &[f64],
        qdot: &[f64],
        point_in_tool: &Vector3<f64>,
    ) -> Result<PointVelocity, KinematicsError> {
        check_rates(self, qdot)?;
        if !point_in_tool.iter().all(|x| x.is_finite()) {
            return Err(KinematicsError::NonFiniteInput { what: "the point" });
        }
        let j = self.geometric_jacobian(q)?;
        let twist = j * nalgebra::DVector::from_column_slice(qdot);
        let twist = Twist::from_column_slice(twist.as_slice());
        let base_from_tool = self.base_from_tool(q)?;
        let lever = base_from_tool.rotation * point_in_tool;
        let (v, w) = (twist_linear(&twist), twist_angular(&twist));
        Ok(PointVelocity {
            point_in_base: base_from_tool.translation.vector + lever,
            lever_in_base: lever,
            tool_velocity: v,
            angular_velocity: w,
            velocity: v + w.cross(&lever),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::jacobian::{GeometricReference, ReferenceFrame};
    use crate::robots::builtin;

    #[test]
    fn one_twist_in_two_frames_and_the_point_velocity_is_the_points_jacobian() {
        let chain = builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let qdot = [0.2, -0.4, 0.5, 0.1, 0.7, -0.3];
        let t = chain.tool_velocity(&q, &qdot).unwrap();
        assert!((t.spatial - t.body_in_base).abs().max() < 1e-14);
        let point = Vector3::new(0.05, -0.02, 0.1);
        let p = chain.point_velocity(&q, &qdot, &point).unwrap();
        let reference = GeometricReference { frame: ReferenceFrame::Base, point_in_tool: point };
        let j = chain.geometric_jacobian_with(&q, &reference).unwrap();
        let expected = j * nalgebra::DVector::from_column_slice(&qdot);
        for k in 0..3 {
            assert!((p.velocity[k] - expected[k]).abs() < 1e-14);
        }
        // By finite differences of the point's position.
        let h = 1e-6;
        let at = |s: f64| {
            let qs: Vec<f64> = q.iter().zip(&qdot).map(|(a, b)| a + s * b).collect();
            chain.base_from_tool(&qs).unwrap() * nalgebra::Point3::from(point)
        };
        let fd = (at(h) - at(-h)) / (2.0 * h);
        assert!((fd - p.velocity).norm() < 1e-8);
        assert!(chain.point_velocity(&q, &qdot[..3], &point).is_err());
        assert!(chain.point_velocity(&q, &[f64::NAN; 6], &point).is_err());
    }
}
