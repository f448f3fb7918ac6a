//! The derivatives `∂J/∂q_k` of the geometric Jacobian (base axes, tool origin) in closed form,
//! from the spatial columns: `∂ξ'ᵢ/∂θ_k = ad(ξ'_k) ξ'ᵢ` for `k < i` (zero otherwise), with
//! `ad([v; ω]) = [[ω]× [v]×; 0 [ω]×]`, and the geometric column `[vᵢ + ωᵢ × p; ωᵢ]` of the tool
//! origin `p`, whose own derivative is `∂p/∂θ_k = v_k + ω_k × p`. Coupled (mimic) joints add by
//! the chain rule. The snap search (`snap.rs`) takes its gradients from here.

use nalgebra::Vector3;

use super::KinematicsError;
use super::chain::{Chain, JointKind};
use super::jacobian::Jacobian;

/// `[∂J/∂q_1, …, ∂J/∂q_n]` at `q`, each 6 × n with rows `[v; ω]`.
pub fn geometric_jacobian_derivatives(chain: &Chain, q: &[f64]) -> Result<Vec<Jacobian>, KinematicsError> {
    chain.check_q(q)?;
    // The spatial twist of every joint: ξ'ᵢ = Ad(e^{ξ̂₁θ₁}⋯e^{ξ̂ᵢ₋₁θᵢ₋₁}) ξᵢ.
    let (mut r, mut p) = (nalgebra::Matrix3::identity(), Vector3::zeros());
    let mut twists: Vec<(Vector3<f64>, Vector3<f64>)> = Vec::with_capacity(chain.joints().len());
    for joint in chain.poe_joints() {
        twists.push(match joint.kind {
            JointKind::Revolute => {
                let w = r * joint.axis;
                (r * joint.linear + p.cross(&w), w)
            }
            JointKind::Prismatic => (r * joint.axis, Vector3::zeros()),
        });
        let (re, pe) = joint.exp(joint.drive.value(q));
        p += r * pe;
        r *= re;
    }
    // g_st(q) = e^{ξ̂₁θ₁}⋯e^{ξ̂ₙθₙ} g_st(0): its origin is R t₀ + p.
    let tool = r * chain.home_base_from_tool().translation.vector + p;
    let n = chain.dof_count();
    let mut out = vec![Jacobian::zeros(n); n];
    let drives: Vec<_> = chain.poe_joints().iter().map(|j| j.drive).collect();
    for (b, (vb, wb)) in twists.iter().enumerate() {
        let Some(k) = drives[b].dof else { continue };
        let dp = vb + wb.cross(&tool);
        for (a, (va, wa)) in twists.iter().enumerate() {
            let Some(column) = drives[a].dof else { continue };
            // ad(ξ'_b) ξ'_a where joint b comes before joint a.
            let (dv, dw) =
                if b < a { (wb.cross(va) + vb.cross(wa), wb.cross(wa)) } else { (Vector3::zeros(), Vector3::zeros()) };
            let linear = dv + dw.cross(&tool) + wa.cross(&dp);
            let scale = drives[a].multiplier * drives[b].multiplier;
            let mut target = out[k].column_mut(column);
            for i in 0..3 {
                target[i] += scale * linear[i];
                target[3 + i] += scale * dw[i];
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::sampling::Xorshift64;
    use crate::robots::builtin;

    #[test]
    fn the_closed_form_equals_central_differences_of_the_jacobian() {
        let mut rng = Xorshift64::seeded(3);
        for robot in builtin::BUILTINS {
            let Ok(chain) = robot.chain(&[]) else { panic!() };
            for _ in 0..3 {
                let q: Vec<f64> = chain.dofs().iter().map(|_| rng.uniform(-2.5, 2.5)).collect();
                let Ok(d) = geometric_jacobian_derivatives(&chain, &q) else { panic!() };
                let h = 1e-6;
                for k in 0..q.len() {
                    let mut moved = q.clone();
                    moved[k] = q[k] + h;
                    let Ok(plus) = chain.geometric_jacobian(&moved) else { panic!() };
                    moved[k] = q[k] - h;
                    let Ok(minus) = chain.geometric_jacobian(&moved) else { panic!() };
                    let numeric = (plus - minus) / (2.0 * h);
                    let gap = (&d[k] - numeric).abs().max();
                    assert!(gap < 1e-8, "{} ∂J/∂q{}: {gap}", robot.name, k + 1);
                }
            }
        }
    }

    #[test]
    fn the_two_link_arm_has_its_textbook_derivative() {
        // J's vx row is [−l1 s1 − l2 s12, −l2 s12]: ∂/∂q2 = [−l2 c12, −l2 c12].
        let Ok(arm) = builtin::planar2r(1.0, 0.5) else { panic!() };
        let q = [0.3, 0.9];
        let Ok(d) = geometric_jacobian_derivatives(&arm, &q) else { panic!() };
        let c12 = (q[0] + q[1]).cos();
        assert!((d[1][(0, 0)] + 0.5 * c12).abs() < 1e-15 && (d[1][(0, 1)] + 0.5 * c12).abs() < 1e-15);
    }
}
