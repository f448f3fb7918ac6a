//! Rigid motions and twists: the `SE(3)` / `se(3)` algebra the Jacobians are built from.
//!
//! Twists are 6-vectors `[v; ω]`, linear part first (Murray–Li–Sastry, Spong, Pinocchio).
//! Transforms are named by the frames they connect: `base_from_tool` maps coordinates in the
//! tool frame to coordinates in the base frame (`point_in_base = base_from_tool * point_in_tool`).
//! Nothing here knows about chains, GPUs or UIs.

use nalgebra::{Isometry3, Matrix3, Matrix4, Matrix6, Translation3, Unit, UnitQuaternion, Vector3, Vector6};

/// A rigid transform `a_from_b` in `SE(3)` (rotation then translation), `f64`.
pub type Transform = Isometry3<f64>;

/// A twist `[v; ω]` (linear velocity first, then angular velocity), in metres/s and rad/s.
pub type Twist = Vector6<f64>;

/// The linear part `v` of a twist `[v; ω]`.
pub fn twist_linear(twist: &Twist) -> Vector3<f64> {
    twist.fixed_rows::<3>(0).into_owned()
}

/// The angular part `ω` of a twist `[v; ω]`.
pub fn twist_angular(twist: &Twist) -> Vector3<f64> {
    twist.fixed_rows::<3>(3).into_owned()
}

/// Builds the twist `[v; ω]` from its two halves.
pub fn twist_from_parts(linear: &Vector3<f64>, angular: &Vector3<f64>) -> Twist {
    Twist::new(linear.x, linear.y, linear.z, angular.x, angular.y, angular.z)
}

/// The skew-symmetric matrix `â` with `â b = a × b`.
///
/// ```
/// use jaclab::kinematics::se3::skew;
/// use nalgebra::Vector3;
/// let a = Vector3::new(1.0, 2.0, 3.0);
/// let b = Vector3::new(-4.0, 0.5, 2.0);
/// assert_eq!(skew(&a) * b, a.cross(&b));
/// ```
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The 4×4 matrix `ξ̂ = [[ω̂, v], [0, 0]]` of a twist, as in Murray–Li–Sastry (2.30).
pub fn twist_hat(twist: &Twist) -> Matrix4<f64> {
    let w = skew(&twist_angular(twist));
    let v = twist_linear(twist);
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&v);
    m
}

/// The exponential `e^{ξ̂θ}` of a twist, by Murray–Li–Sastry (2.36).
///
/// For `ω ≠ 0` the twist is normalised to a unit rotation axis first (so any pitch is
/// handled); for `ω = 0` it is the pure translation `v θ`.
///
/// ```
/// use jaclab::kinematics::se3::{exp_twist, Twist};
/// use nalgebra::{Point3, Vector3};
/// // A rotation by π/2 about the z axis through the point (1, 0, 0): v = −ω × q.
/// let xi = Twist::new(0.0, -1.0, 0.0, 0.0, 0.0, 1.0);
/// let g = exp_twist(&xi, std::f64::consts::FRAC_PI_2);
/// let moved = g * Point3::origin();
/// assert!((moved - Point3::new(1.0, -1.0, 0.0)).norm() < 1e-15);
/// ```
pub fn exp_twist(twist: &Twist, theta: f64) -> Transform {
    let w = twist_angular(twist);
    let v = twist_linear(twist);
    let w_norm = w.norm();
    if w_norm == 0.0 {
        return Transform::from_parts(Translation3::from(v * theta), UnitQuaternion::identity());
    }
    let axis = w / w_norm;
    let v = v / w_norm;
    let angle = w_norm * theta;
    let rotation = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(axis), angle);
    let point = axis.cross(&v);
    let translation = point - rotation * point + axis * axis.dot(&v) * angle;
    Transform::from_parts(Translation3::from(translation), rotation)
}

/// The 6×6 adjoint `Ad_g = [[R, p̂ R], [0, R]]` acting on `[v; ω]` twists.
pub fn adjoint(g: &Transform) -> Matrix6<f64> {
    let r = g.rotation.to_rotation_matrix().into_inner();
    let p = g.translation.vector;
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(skew(&p) * r));
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    m
}

/// `Ad_g ξ` without forming the 6×6 matrix: `[R v + p × R ω; R ω]`.
pub fn apply_adjoint(g: &Transform, twist: &Twist) -> Twist {
    let w = g.rotation * twist_angular(twist);
    let v = g.rotation * twist_linear(twist) + g.translation.vector.cross(&w);
    twist_from_parts(&v, &w)
}

/// `Ad_g⁻¹ ξ` without inverting `g`: `[Rᵀ (v − p × ω); Rᵀ ω]`.
pub fn apply_adjoint_inverse(g: &Transform, twist: &Twist) -> Twist {
    let w = twist_angular(twist);
    let v = twist_linear(twist) - g.translation.vector.cross(&w);
    let inv = g.rotation.inverse();
    twist_from_parts(&(inv * v), &(inv * w))
}

/// The unit twist of a revolute joint with unit axis `axis` through `point`: `[−ω × q; ω]`.
pub fn revolute_twist(axis: &Vector3<f64>, point: &Vector3<f64>) -> Twist {
    twist_from_parts(&(-axis.cross(point)), axis)
}

/// The unit twist of a prismatic joint sliding along unit `axis`: `[v; 0]`.
pub fn prismatic_twist(axis: &Vector3<f64>) -> Twist {
    twist_from_parts(axis, &Vector3::zeros())
}

/// The 3×3 rotation matrix of a transform.
pub fn rotation_matrix(g: &Transform) -> Matrix3<f64> {
    g.rotation.to_rotation_matrix().into_inner()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn sample_transform() -> Transform {
        Transform::from_parts(Translation3::new(0.3, -1.2, 0.7), UnitQuaternion::from_euler_angles(0.4, -0.9, 2.1))
    }

    #[test]
    fn exp_matches_matrix_exponential_of_hat() {
        // Compare with the power series of the 4×4 matrix exponential.
        let xi = Twist::new(0.2, -0.5, 0.9, 0.3, -0.4, 0.5);
        let theta = 0.8;
        let a = twist_hat(&xi) * theta;
        let mut term = Matrix4::identity();
        let mut sum = Matrix4::identity();
        for k in 1..40 {
            term = term * a / k as f64;
            sum += term;
        }
        let g = exp_twist(&xi, theta).to_homogeneous();
        assert!((g - sum).abs().max() < 1e-14, "{g} vs {sum}");
    }

    #[test]
    fn adjoint_matrix_and_fast_form_agree_and_invert() {
        let g = sample_transform();
        let xi = Twist::new(1.0, 2.0, -3.0, 0.5, -0.25, 0.75);
        let by_matrix = adjoint(&g) * xi;
        let fast = apply_adjoint(&g, &xi);
        assert!((by_matrix - fast).norm() < 1e-14);
        let back = apply_adjoint_inverse(&g, &fast);
        assert!((back - xi).norm() < 1e-14);
        let by_inverse = adjoint(&g.inverse()) * fast;
        assert!((by_inverse - xi).norm() < 1e-14);
    }

    #[test]
    fn adjoint_conjugates_hat() {
        // (Ad_g ξ)^ = g ξ̂ g⁻¹
        let g = sample_transform();
        let xi = Twist::new(0.1, 0.2, 0.3, -0.7, 0.2, 0.1);
        let lhs = twist_hat(&apply_adjoint(&g, &xi));
        let rhs = g.to_homogeneous() * twist_hat(&xi) * g.inverse().to_homogeneous();
        assert!((lhs - rhs).abs().max() < 1e-14);
    }

    #[test]
    fn revolute_exp_keeps_axis_points_fixed() {
        let axis = Vector3::new(1.0, 2.0, 2.0) / 3.0;
        let q = Vector3::new(0.5, -1.0, 2.0);
        let g = exp_twist(&revolute_twist(&axis, &q), 1.3);
        let p = Point3::from(q + axis * 0.7);
        assert!((g * p - p).norm() < 1e-15);
    }

    #[test]
    fn prismatic_exp_translates() {
        let axis = Vector3::new(0.0, 0.6, 0.8);
        let g = exp_twist(&prismatic_twist(&axis), 2.0);
        assert_eq!(g.rotation, UnitQuaternion::identity());
        assert!((g.translation.vector - Vector3::new(0.0, 1.2, 1.6)).norm() < 1e-15);
    }
}
