//! The analytical Jacobian `Jₐ(q)`: rows `[ḋ; α̇]` for a minimal orientation representation `α`.
//!
//! `ω = B(α) α̇`, so `Jₐ = diag(I, B(α)⁻¹) J` wherever `det B(α) ≠ 0`.
//!
//! **A correction to the seed note.** For ZYZ Euler angles `R = Rz(φ) Ry(θ) Rz(ψ)` the note gives
//! `B(α) = [[cψ sθ, −sψ, 0], [sψ sθ, cψ, 0], [cθ, 0, 1]]`, which is the angular velocity of
//! `Rz(ψ) Ry(θ) Rz(φ)`, not of the stated `R`. For the stated convention
//! `ω = φ̇ ẑ + θ̇ Rz(φ) ŷ + ψ̇ Rz(φ) Ry(θ) ẑ`, i.e.
//! `B(α) = [[0, −sφ, cφ sθ], [0, cφ, sφ sθ], [1, 0, cθ]]` with `det B = −sin θ`; this module
//! implements that one, and the tests check it against finite differences of `R(α)`.
//!
//! For roll-pitch-yaw `R = Rz(yaw) Ry(pitch) Rx(roll)` with `α = (roll, pitch, yaw)`:
//! `B(α) = [[cy cp, −sy, 0], [sy cp, cy, 0], [−sp, 0, 1]]`, `det B = cos(pitch)`.
//!
//! Where `|det B| ≤ tolerance` the *representation* is singular, not the arm: the functions
//! here refuse with [`KinematicsError::RepresentationSingular`] instead of returning huge
//! numbers.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::KinematicsError;
use super::jacobian_matrix::{Jacobian, rotate_rows_block};

/// An Euler-angle convention for the analytical Jacobian.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EulerConvention {
    /// `R = Rz(φ) Ry(θ) Rz(ψ)`, `α = (φ, θ, ψ)`, `θ ∈ [0, π]`.
    Zyz,
    /// `R = Rz(yaw) Ry(pitch) Rx(roll)`, `α = (roll, pitch, yaw)`, `pitch ∈ [−π/2, π/2]`
    /// (the URDF `rpy` convention).
    Rpy,
}

impl EulerConvention {
    /// A readable name: `ZYZ` or `roll-pitch-yaw`.
    pub fn name(self) -> &'static str {
        match self {
            EulerConvention::Zyz => "ZYZ",
            EulerConvention::Rpy => "roll-pitch-yaw",
        }
    }

    /// The matching Jacobian kind's name (`analytical-zyz`, `analytical-rpy`).
    pub fn kind_name(self) -> &'static str {
        match self {
            EulerConvention::Zyz => "analytical-zyz",
            EulerConvention::Rpy => "analytical-rpy",
        }
    }

    /// The angle names in `α` order.
    pub fn angle_names(self) -> [&'static str; 3] {
        match self {
            EulerConvention::Zyz => ["phi", "theta", "psi"],
            EulerConvention::Rpy => ["roll", "pitch", "yaw"],
        }
    }

    /// Where `det B(α) = 0` for this convention, in words.
    pub fn singular_condition(self) -> &'static str {
        match self {
            EulerConvention::Zyz => "sin θ = 0, i.e. θ = 0 or π",
            EulerConvention::Rpy => "cos(pitch) = 0, i.e. pitch = ±π/2",
        }
    }
}

/// The rotation matrix `R(α)` of Euler angles `α` in `convention`.
pub fn rotation_from_euler(angles: &Vector3<f64>, convention: EulerConvention) -> Matrix3<f64> {
    let rz = |a: f64| Rotation3::from_axis_angle(&Vector3::z_axis(), a);
    let ry = |a: f64| Rotation3::from_axis_angle(&Vector3::y_axis(), a);
    let rx = |a: f64| Rotation3::from_axis_angle(&Vector3::x_axis(), a);
    let r = match convention {
        EulerConvention::Zyz => rz(angles[0]) * ry(angles[1]) * rz(angles[2]),
        EulerConvention::Rpy => rz(angles[2]) * ry(angles[1]) * rx(angles[0]),
    };
    r.into_inner()
}

/// The Euler angles `α` of rotation matrix `r` in `convention` (principal branch:
/// ZYZ `θ ∈ [0, π]`, RPY `pitch ∈ [−π/2, π/2]`).
///
/// ```
/// use jaclab::kinematics::analytical::{euler_angles, rotation_from_euler};
/// use jaclab::kinematics::EulerConvention;
/// use nalgebra::Vector3;
/// let alpha = Vector3::new(0.3, 1.1, -2.0);
/// let r = rotation_from_euler(&alpha, EulerConvention::Zyz);
/// assert!((euler_angles(&r, EulerConvention::Zyz) - alpha).norm() < 1e-14);
/// ```
pub fn euler_angles(r: &Matrix3<f64>, convention: EulerConvention) -> Vector3<f64> {
    match convention {
        EulerConvention::Zyz => {
            let theta = (r[(0, 2)].hypot(r[(1, 2)])).atan2(r[(2, 2)]);
            let phi = r[(1, 2)].atan2(r[(0, 2)]);
            let psi = r[(2, 1)].atan2(-r[(2, 0)]);
            Vector3::new(phi, theta, psi)
        }
        EulerConvention::Rpy => {
            let pitch = (-r[(2, 0)]).atan2(r[(0, 0)].hypot(r[(1, 0)]));
            let yaw = r[(1, 0)].atan2(r[(0, 0)]);
            let roll = r[(2, 1)].atan2(r[(2, 2)]);
            Vector3::new(roll, pitch, yaw)
        }
    }
}

/// `B(α)` with `ω = B(α) α̇` (angular velocity in base axes) for `convention`. See the module
/// documentation for the formulas and for the seed note's error this corrects.
pub fn euler_rate_matrix(angles: &Vector3<f64>, convention: EulerConvention) -> Matrix3<f64> {
    match convention {
        EulerConvention::Zyz => {
            let (sp, cp) = angles[0].sin_cos();
            let (st, ct) = angles[1].sin_cos();
            Matrix3::new(0.0, -sp, cp * st, 0.0, cp, sp * st, 1.0, 0.0, ct)
        }
        EulerConvention::Rpy => {
            let (sp, cp) = angles[1].sin_cos();
            let (sy, cy) = angles[2].sin_cos();
            Matrix3::new(cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0)
        }
    }
}

/// `Jₐ = diag(I, B(α)⁻¹) J` from a base-axes geometric Jacobian `j` and the tool orientation;
/// also returns `α`. Refuses where `|det B(α)| ≤ tolerance` (a representation singularity).
pub fn analytical_from_geometric(
    j: &Jacobian,
    base_from_tool_rotation: &UnitQuaternion<f64>,
    convention: EulerConvention,
    tolerance: f64,
) -> Result<(Jacobian, Vector3<f64>), KinematicsError> {
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(KinematicsError::BadTolerance { what: "the representation tolerance", value: tolerance });
    }
    let r = base_from_tool_rotation.to_rotation_matrix().into_inner();
    let angles = euler_angles(&r, convention);
    let b = euler_rate_matrix(&angles, convention);
    let det = b.determinant();
    let singular = || KinematicsError::RepresentationSingular {
        convention: convention.name(),
        condition: convention.singular_condition(),
        det: det.abs(),
        tolerance,
    };
    if det.abs() <= tolerance {
        return Err(singular());
    }
    let b_inv = b.try_inverse().ok_or_else(singular)?;
    let mut ja = j.clone();
    rotate_rows_block(&mut ja, &Matrix3::identity(), &b_inv);
    Ok((ja, angles))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ω from finite differences of R(α(t)): S(ω) ≈ Ṙ Rᵀ.
    fn omega_by_differences(alpha: &Vector3<f64>, rate: &Vector3<f64>, convention: EulerConvention) -> Vector3<f64> {
        let h = 1e-6;
        let rp = rotation_from_euler(&(alpha + rate * h), convention);
        let rm = rotation_from_euler(&(alpha - rate * h), convention);
        let r = rotation_from_euler(alpha, convention);
        let s = (rp - rm) / (2.0 * h) * r.transpose();
        Vector3::new(s[(2, 1)] - s[(1, 2)], s[(0, 2)] - s[(2, 0)], s[(1, 0)] - s[(0, 1)]) / 2.0
    }

    #[test]
    fn b_matrix_matches_finite_differences_for_both_conventions() {
        for convention in [EulerConvention::Zyz, EulerConvention::Rpy] {
            for alpha in [Vector3::new(0.3, 0.8, -1.2), Vector3::new(-2.0, 1.3, 0.4), Vector3::new(1.0, -0.4, 2.5)] {
                for rate in [Vector3::x(), Vector3::y(), Vector3::z(), Vector3::new(0.3, -0.2, 0.7)] {
                    let fd = omega_by_differences(&alpha, &rate, convention);
                    let b = euler_rate_matrix(&alpha, convention) * rate;
                    assert!((fd - b).norm() < 1e-9, "{convention:?} α={alpha:?}: {fd:?} vs {b:?}");
                }
            }
        }
    }

    #[test]
    fn seed_note_b_matrix_is_wrong_for_its_own_convention() {
        // The note's B(α) for ZYZ: [[cψ sθ, −sψ, 0], [sψ sθ, cψ, 0], [cθ, 0, 1]].
        let alpha: Vector3<f64> = Vector3::new(0.3, 0.8, -1.2);
        let (sps, cps) = alpha[2].sin_cos();
        let (st, ct) = alpha[1].sin_cos();
        let note_b = Matrix3::new(cps * st, -sps, 0.0, sps * st, cps, 0.0, ct, 0.0, 1.0);
        let rate = Vector3::new(1.0, 0.0, 0.0);
        let fd = omega_by_differences(&alpha, &rate, EulerConvention::Zyz);
        assert!((note_b * rate - fd).norm() > 0.1, "the note's B(α) unexpectedly matches");
        // ...but it is right for the reversed product Rz(ψ) Ry(θ) Rz(φ).
        let reversed = |a: &Vector3<f64>| rotation_from_euler(&Vector3::new(a[2], a[1], a[0]), EulerConvention::Zyz);
        let h = 1e-6;
        let s =
            (reversed(&(alpha + rate * h)) - reversed(&(alpha - rate * h))) / (2.0 * h) * reversed(&alpha).transpose();
        let w = Vector3::new(s[(2, 1)], s[(0, 2)], s[(1, 0)]);
        assert!((note_b * rate - w).norm() < 1e-9);
    }

    #[test]
    fn determinants_are_the_documented_ones() {
        let alpha = Vector3::new(0.7, 0.4, -0.9);
        let zyz = euler_rate_matrix(&alpha, EulerConvention::Zyz).determinant();
        assert!((zyz + alpha[1].sin()).abs() < 1e-15);
        let rpy = euler_rate_matrix(&alpha, EulerConvention::Rpy).determinant();
        assert!((rpy - alpha[1].cos()).abs() < 1e-15);
    }

    #[test]
    fn angles_round_trip() {
        for convention in [EulerConvention::Zyz, EulerConvention::Rpy] {
            let alpha = Vector3::new(-0.5, 0.9, 2.9);
            let r = rotation_from_euler(&alpha, convention);
            assert!((euler_angles(&r, convention) - alpha).norm() < 1e-14);
        }
    }

    #[test]
    fn refuses_at_representation_singularity() {
        let j = Jacobian::identity(6);
        let r = UnitQuaternion::identity(); // θ = 0 for ZYZ
        let err = analytical_from_geometric(&j, &r, EulerConvention::Zyz, 1e-9);
        assert!(matches!(err, Err(KinematicsError::RepresentationSingular { convention: "ZYZ", .. })));
        // The same orientation is fine in roll-pitch-yaw.
        assert!(analytical_from_geometric(&j, &r, EulerConvention::Rpy, 1e-9).is_ok());
    }
}
