//! The Jacobians built one column at a time, as the seed note derives them: what each step
//! computes, the pieces to draw, and the step's formula in the note's notation with the live
//! numbers substituted.
//!
//! - spatial: step `i` is `ξ'ᵢ = Ad(e^{ξ̂₁θ₁}⋯e^{ξ̂ᵢ₋₁θᵢ₋₁}) ξᵢ`, steps in joint order;
//! - body: step `k` is `ξ†ᵢ = Ad⁻¹(e^{ξ̂ᵢθᵢ}⋯e^{ξ̂ₙθₙ} g_st(0)) ξᵢ` for `i = n − k + 1`, counting from
//!   the tool (the product grows from the tool end);
//! - geometric (Spong): step `i` is `[zᵢ₋₁ × (oₙ − oᵢ₋₁); zᵢ₋₁]` (prismatic: `[zᵢ₋₁; 0]`), for the
//!   reference point and axes asked for;
//! - analytical: the geometric steps, then one more with `B(α)` and `Jₐ = diag(I, B(α)⁻¹) J`,
//!   which cannot be taken where `det B(α) = 0` (a representation singularity).
//!
//! A step belongs to a physical joint; for coupled (mimic) joints its column is added, times
//! the joint's multiplier, into its degree of freedom's column, so the last step always gives
//! the full Jacobian of [`Chain::jacobian`].

use nalgebra::{Matrix3, Vector3};

use super::KinematicsError;
use super::analytical::{EulerConvention, euler_angles, euler_rate_matrix};
use super::chain::{Chain, JointKind};
use super::forward::transform_from_matrix;
use super::jacobian::{GeometricReference, JacobianKind, ReferenceFrame};
use super::jacobian_matrix::{Jacobian, rotate_rows_block};
use super::se3::{Transform, Twist, apply_adjoint, apply_adjoint_inverse, twist_angular, twist_linear};

/// A screw axis in base coordinates: a line (revolute) or a direction (prismatic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScrewAxis {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// A point on the line (revolute: the one nearest the joint's origin; prismatic: the
    /// joint's origin, where the arrow is drawn).
    pub point: Vector3<f64>,
    /// Unit direction (`ω` or, prismatic, `v`).
    pub direction: Vector3<f64>,
}

/// What a step draws.
#[derive(Debug, Clone, PartialEq)]
pub enum StepPicture {
    /// Spatial or body: the frame of the product (`g` or `G`), the joint's zero-pose screw
    /// `ξᵢ` and its image at `q` (in base coordinates for drawing).
    Screw {
        /// `g = e^{ξ̂₁θ₁}⋯e^{ξ̂ᵢ₋₁θᵢ₋₁}` (spatial) or `G = e^{ξ̂ᵢθᵢ}⋯e^{ξ̂ₙθₙ} g_st(0)` (body), as a
        /// pose in the base frame.
        frame: Transform,
        /// `ξᵢ` at the zero pose.
        zero: ScrewAxis,
        /// `ξ'ᵢ` (spatial) or `ξ†ᵢ` drawn where it acts (body), at `q`.
        current: ScrewAxis,
    },
    /// Geometric: `zᵢ₋₁` at `oᵢ₋₁`, the lever arm to the reference point and the cross product.
    Lever {
        /// Revolute or prismatic.
        kind: JointKind,
        /// `oᵢ₋₁`, base coordinates.
        origin: Vector3<f64>,
        /// `zᵢ₋₁`, unit, base axes.
        axis: Vector3<f64>,
        /// The reference point (`oₙ`, or the point attached to the tool), base coordinates.
        reference: Vector3<f64>,
        /// `zᵢ₋₁ × (oₙ − oᵢ₋₁)` (zero for a prismatic joint).
        cross: Vector3<f64>,
    },
    /// Analytical: the Euler-angle rate matrix at the tool's orientation.
    Representation {
        /// The convention.
        convention: EulerConvention,
        /// `α`.
        angles: Vector3<f64>,
        /// `B(α)`.
        b: Matrix3<f64>,
        /// `det B(α)`.
        det: f64,
        /// Whether `|det B(α)|` is above the tolerance, so `Jₐ` exists.
        invertible: bool,
    },
}

/// One step of the construction.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstructionStep {
    /// The physical joint (0-based) whose column this step writes; `None` for the analytical
    /// kinds' `B(α)` step.
    pub joint: Option<usize>,
    /// The Jacobian column (degree of freedom, 0-based) it writes into.
    pub column: Option<usize>,
    /// The joint's column as computed by this step (before a mimic multiplier).
    pub value: Option<Twist>,
    /// The joint's multiplier on its degree of freedom (1 unless coupled).
    pub multiplier: f64,
    /// The step's formula, note notation, live numbers (Unicode, one or more lines).
    pub formula: String,
    /// What the step means, in words.
    pub explanation: String,
    /// What to draw.
    pub picture: StepPicture,
}

/// The whole construction of one Jacobian at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Construction {
    /// The kind built.
    pub kind: JacobianKind,
    /// The steps, in the order they are taken.
    pub steps: Vec<ConstructionStep>,
    dof_count: usize,
    final_matrix: Option<Jacobian>,
    /// Why the last step cannot be taken (analytical kinds at a representation singularity).
    pub refusal: Option<String>,
}

/// Subscript digits for `n` (`12` → `₁₂`).
pub fn subscript(n: usize) -> String {
    const DIGITS: [char; 10] = ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'];
    n.to_string().chars().map(|c| c.to_digit(10).map_or(c, |d| DIGITS[d as usize])).collect()
}

/// A number as the construction formulas show it: four decimals, a true minus sign, no
/// negative zero.
pub fn number(x: f64) -> String {
    let x = if x.abs() < 5e-5 { 0.0 } else { x };
    format!("{x:.4}").replace('-', "−")
}

/// A 3-vector as `[a, b, c]`.
pub fn vector_text(v: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", number(v.x), number(v.y), number(v.z))
}

/// A twist as `[vx, vy, vz; ωx, ωy, ωz]` (linear first).
pub fn twist_text(t: &Twist) -> String {
    format!(
        "[{}, {}, {}; {}, {}, {}]",
        number(t[0]),
        number(t[1]),
        number(t[2]),
        number(t[3]),
        number(t[4]),
        number(t[5])
    )
}

/// A 3×3 matrix as `[[a, b, c], [d, e, f], [g, h, i]]`.
pub fn matrix_text(m: &Matrix3<f64>) -> String {
    let row = |r: usize| format!("[{}, {}, {}]", number(m[(r, 0)]), number(m[(r, 1)]), number(m[(r, 2)]));
    format!("[{}, {}, {}]", row(0), row(1), row(2))
}

/// `e^{ξ̂ₐθₐ}⋯e^{ξ̂_bθ_b}` for joints `a ..= b` (1-based), shortened past three factors.
fn product(a: usize, b: usize) -> String {
    let factor = |i: usize| format!("e^{{ξ̂{}θ{}}}", subscript(i), subscript(i));
    match b.saturating_sub(a) {
        0 => factor(a),
        1 => format!("{}{}", factor(a), factor(b)),
        _ => format!("{}⋯{}", factor(a), factor(b)),
    }
}

fn axis_of(twist: &Twist, kind: JointKind, anchor: &Vector3<f64>) -> ScrewAxis {
    let v = twist_linear(twist);
    let w = twist_angular(twist);
    match kind {
        JointKind::Revolute => {
            let n2 = w.norm_squared();
            if n2 == 0.0 {
                return ScrewAxis { kind, point: *anchor, direction: Vector3::z() };
            }
            // The line through ω × v / |ω|² along ω; drawn from its point nearest the joint.
            let direction = w / n2.sqrt();
            let on_line = w.cross(&v) / n2;
            let point = on_line + direction * direction.dot(&(anchor - on_line));
            ScrewAxis { kind, point, direction }
        }
        JointKind::Prismatic => ScrewAxis { kind, point: *anchor, direction: v.normalize() },
    }
}

fn angle_list(chain: &Chain, joint: usize, q: &[f64]) -> String {
    let theta = chain.joints()[joint].drive.value(q);
    format!("θ{} = {}", subscript(joint + 1), number(theta))
}

impl Chain {
    /// The construction of `kind` at `q`, for the reference (frame and point) of the geometric
    /// and analytical kinds; `representation_tolerance` decides where `B(α)` is singular.
    pub fn construction(
        &self,
        kind: JacobianKind,
        q: &[f64],
        reference: &GeometricReference,
        representation_tolerance: f64,
    ) -> Result<Construction, KinematicsError> {
        self.check_q(q)?;
        let n = self.joints().len();
        let mut steps = Vec::with_capacity(n + 1);
        let mut refusal = None;
        let mut final_matrix = None;
        match kind {
            JacobianKind::Spatial | JacobianKind::Body if !reference.is_default() => {
                return Err(KinematicsError::ReferenceNotApplicable { kind: kind.name() });
            }
            JacobianKind::Spatial => {
                let frames = self.joint_frames(q)?;
                let mut g = Transform::identity();
                for (i, joint) in self.poe_joints().iter().enumerate() {
                    let xi = self.home_twists()[i];
                    let image = apply_adjoint(&g, &xi);
                    let origin = frames[i].translation.vector;
                    let home_origin = g.inverse() * nalgebra::Point3::from(origin);
                    let zero = axis_of(&xi, joint.kind, &home_origin.coords);
                    let current = axis_of(&image, joint.kind, &origin);
                    let (i1, prime) = (subscript(i + 1), format!("ξ'{}", subscript(i + 1)));
                    let formula = if i == 0 {
                        format!("{prime} = ξ{i1} = {}", twist_text(&image))
                    } else {
                        let angles: Vec<String> = (0..i).map(|k| angle_list(self, k, q)).collect();
                        format!(
                            "{prime} = Ad({}) ξ{i1}\n     = Ad(g) {}\n     = {}\nwith {}",
                            product(1, i),
                            twist_text(&xi),
                            twist_text(&image),
                            angles.join(", ")
                        )
                    };
                    let explanation = if i == 0 {
                        "Nothing moves joint 1's axis: its column is its own zero-pose screw ξ₁.".to_owned()
                    } else {
                        let movers =
                            if i == 1 { "Joint 1 carries".to_owned() } else { format!("Joints 1…{i} carry") };
                        format!(
                            "{movers} joint {}'s axis from where it was at the zero pose (faint) to where it is now \
                             (bold): the column is that screw in base coordinates.",
                            i + 1
                        )
                    };
                    steps.push(ConstructionStep {
                        joint: Some(i),
                        column: joint.drive.dof,
                        value: Some(image),
                        multiplier: joint.drive.multiplier,
                        formula,
                        explanation,
                        picture: StepPicture::Screw { frame: g, zero, current },
                    });
                    let (re, pe) = joint.exp(joint.drive.value(q));
                    g *= transform_from_matrix(&re, &pe);
                }
            }
            JacobianKind::Body => {
                let frames = self.joint_frames(q)?;
                let home = *self.home_base_from_tool();
                let base_from_tool = self.base_from_tool(q)?;
                let mut big_g = home;
                let mut reversed = Vec::with_capacity(n);
                let home_frames = self.joint_frames(&vec![0.0; self.dof_count()])?;
                for (i, joint) in self.poe_joints().iter().enumerate().rev() {
                    let (re, pe) = joint.exp(joint.drive.value(q));
                    big_g = transform_from_matrix(&re, &pe) * big_g;
                    let xi = self.home_twists()[i];
                    let dagger = apply_adjoint_inverse(&big_g, &xi);
                    // ξ†ᵢ is in tool coordinates: drawn where it acts, through the tool frame.
                    let in_base = apply_adjoint(&base_from_tool, &dagger);
                    let origin = frames[i].translation.vector;
                    let zero = axis_of(&xi, joint.kind, &home_frames[i].translation.vector);
                    let current = axis_of(&in_base, joint.kind, &origin);
                    let (i1, dag) = (subscript(i + 1), format!("ξ†{}", subscript(i + 1)));
                    let angles: Vec<String> = (i..n).map(|k| angle_list(self, k, q)).collect();
                    let formula = format!(
                        "{dag} = Ad⁻¹({} g_st(0)) ξ{i1}\n     = Ad⁻¹(G) {}\n     = {}\nwith {}",
                        product(i + 1, n),
                        twist_text(&xi),
                        twist_text(&dagger),
                        angles.join(", ")
                    );
                    let explanation = format!(
                        "Counting from the tool: G carries the tool frame back through joints {}…{n}; the \
                         column is joint {}'s screw written in the tool frame at the current pose.",
                        i + 1,
                        i + 1
                    );
                    reversed.push(ConstructionStep {
                        joint: Some(i),
                        column: joint.drive.dof,
                        value: Some(dagger),
                        multiplier: joint.drive.multiplier,
                        formula,
                        explanation,
                        picture: StepPicture::Screw { frame: big_g, zero, current },
                    });
                }
                steps = reversed;
            }
            JacobianKind::Geometric | JacobianKind::AnalyticalZyz | JacobianKind::AnalyticalRpy => {
                let convention = kind.euler_convention();
                if convention.is_some() && reference.frame != ReferenceFrame::Base {
                    return Err(KinematicsError::ReferenceNotApplicable { kind: kind.name() });
                }
                let axes = self.joint_axes(q)?;
                let base_from_tool = self.base_from_tool(q)?;
                let r = base_from_tool.rotation;
                let reference_point = base_from_tool * nalgebra::Point3::from(reference.point_in_tool);
                let o_n = reference_point.coords;
                let tool_axes = reference.frame == ReferenceFrame::Tool;
                let n_sub = subscript(n);
                let target = if reference.point_in_tool == Vector3::zeros() {
                    format!("o{n_sub}")
                } else {
                    format!("p (the point {} on the tool)", vector_text(&reference.point_in_tool))
                };
                for (i, axis) in axes.iter().enumerate() {
                    let z = axis.direction;
                    let o = axis.point;
                    let (lever_sub, col_sub) = (subscript(i), subscript(i + 1));
                    let (value_in_base, cross, formula) = match axis.kind {
                        JointKind::Revolute => {
                            let cross = z.cross(&(o_n - o));
                            let formula = format!(
                                "J{col_sub} = [z{lever_sub} × ({target} − o{lever_sub}); z{lever_sub}]\n     = [{} × {}; {}]\n     = {}",
                                vector_text(&z),
                                vector_text(&(o_n - o)),
                                vector_text(&z),
                                twist_text(&super::se3::twist_from_parts(&cross, &z)),
                            );
                            (super::se3::twist_from_parts(&cross, &z), cross, formula)
                        }
                        JointKind::Prismatic => {
                            let value = super::se3::twist_from_parts(&z, &Vector3::zeros());
                            let formula = format!(
                                "J{col_sub} = [z{lever_sub}; 0]\n     = {}  (prismatic: no rotation)",
                                twist_text(&value)
                            );
                            (value, Vector3::zeros(), formula)
                        }
                    };
                    let (value, formula) = if tool_axes {
                        let inv = r.inverse();
                        let v = super::se3::twist_from_parts(
                            &(inv * twist_linear(&value_in_base)),
                            &(inv * twist_angular(&value_in_base)),
                        );
                        (v, format!("{formula}\nin tool axes, diag(Rᵀ, Rᵀ) J{col_sub} = {}", twist_text(&v)))
                    } else {
                        (value_in_base, formula)
                    };
                    let explanation = match axis.kind {
                        JointKind::Revolute => format!(
                            "Joint {} turns about z{lever_sub} through o{lever_sub}: the reference point moves as \
                             z{lever_sub} × (lever arm), and the tool turns about z{lever_sub}.",
                            i + 1
                        ),
                        JointKind::Prismatic => format!(
                            "Joint {} slides along z{lever_sub}: the reference point moves along it and nothing turns.",
                            i + 1
                        ),
                    };
                    steps.push(ConstructionStep {
                        joint: Some(i),
                        column: self.joints()[i].drive.dof,
                        value: Some(value),
                        multiplier: self.joints()[i].drive.multiplier,
                        formula,
                        explanation,
                        picture: StepPicture::Lever { kind: axis.kind, origin: o, axis: z, reference: o_n, cross },
                    });
                }
                if let Some(convention) = convention {
                    let rotation = r.to_rotation_matrix().into_inner();
                    let angles = euler_angles(&rotation, convention);
                    let b = euler_rate_matrix(&angles, convention);
                    let det = b.determinant();
                    let invertible = det.abs() > representation_tolerance;
                    let names = convention.angle_names();
                    let (symbolic, det_symbolic) = match convention {
                        EulerConvention::Zyz => ("[[0, −sφ, cφ sθ], [0, cφ, sφ sθ], [1, 0, cθ]]", "−sin θ"),
                        EulerConvention::Rpy => ("[[cy cp, −sy, 0], [sy cp, cy, 0], [−sp, 0, 1]]", "cos(pitch)"),
                    };
                    let mut formula = format!(
                        "α = ({}, {}, {}) = ({}, {}, {})\nB(α) = {symbolic}\n     = {}\ndet B(α) = {det_symbolic} = {}",
                        names[0],
                        names[1],
                        names[2],
                        number(angles[0]),
                        number(angles[1]),
                        number(angles[2]),
                        matrix_text(&b),
                        number(det),
                    );
                    if invertible {
                        formula.push_str("\nJₐ = diag(I, B(α)⁻¹) J");
                    } else {
                        formula.push_str(&format!(
                            "\n|det B(α)| ≤ {representation_tolerance:e}: B(α)⁻¹ does not exist, so Jₐ does not"
                        ));
                    }
                    let mut explanation = "The angular rows change from ω to the Euler-angle rates α̇ = B(α)⁻¹ ω; \
                                           the linear rows stay."
                        .to_owned();
                    if convention == EulerConvention::Zyz {
                        explanation.push_str(
                            " The note prints B(α) = [[cψ sθ, −sψ, 0], [sψ sθ, cψ, 0], [cθ, 0, 1]], which is the rate \
                             matrix of Rz(ψ) Ry(θ) Rz(φ), not of its R = Rz(φ) Ry(θ) Rz(ψ); the one above is checked \
                             by finite differences.",
                        );
                    }
                    if !invertible {
                        let why = format!(
                            "This step cannot be taken: {} is a representation singularity of the {} angles \
                             ({}), not a kinematic one. J itself still has full rank; another set of angles \
                             (or the geometric Jacobian) describes these velocities fine.",
                            convention.singular_condition(),
                            convention.name(),
                            format_args!("det B(α) = {}", number(det)),
                        );
                        explanation.push(' ');
                        explanation.push_str(&why);
                        refusal = Some(why);
                    }
                    steps.push(ConstructionStep {
                        joint: None,
                        column: None,
                        value: None,
                        multiplier: 1.0,
                        formula,
                        explanation,
                        picture: StepPicture::Representation { convention, angles, b, det, invertible },
                    });
                    if invertible {
                        let mut j = self.geometric_jacobian_with(q, reference)?;
                        let b_inv = b.try_inverse().ok_or(KinematicsError::RepresentationSingular {
                            convention: convention.name(),
                            condition: convention.singular_condition(),
                            det: det.abs(),
                            tolerance: representation_tolerance,
                        })?;
                        rotate_rows_block(&mut j, &Matrix3::identity(), &b_inv);
                        final_matrix = Some(j);
                    }
                }
            }
        }
        Ok(Construction { kind, steps, dof_count: self.dof_count(), final_matrix, refusal })
    }
}

impl Construction {
    /// Number of steps (joints, plus one for the analytical kinds).
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// True when there are no steps (never for a valid chain).
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The matrix after the first `done` steps (`done` from 0 to [`len`](Self::len)), and which
    /// columns are filled so far (a column of coupled joints is filled when all of its joints
    /// are). After the analytical kinds' last step it is `Jₐ`; before it, the geometric columns.
    pub fn partial(&self, done: usize) -> (Jacobian, Vec<bool>) {
        let done = done.min(self.steps.len());
        if done == self.steps.len()
            && let Some(j) = &self.final_matrix
        {
            return (j.clone(), vec![true; self.dof_count]);
        }
        let mut j = Jacobian::zeros(self.dof_count);
        let mut started = vec![false; self.dof_count];
        let mut remaining = vec![0usize; self.dof_count];
        for step in &self.steps {
            if let Some(c) = step.column {
                remaining[c] += 1;
            }
        }
        for step in &self.steps[..done] {
            if let (Some(c), Some(value)) = (step.column, step.value) {
                let mut col = j.column_mut(c);
                col.axpy(step.multiplier, &value, 1.0);
                started[c] = true;
                remaining[c] -= 1;
            }
        }
        let filled = started.iter().zip(&remaining).map(|(s, r)| *s && *r == 0).collect();
        (j, filled)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::DEFAULT_REPRESENTATION_TOLERANCE;
    use crate::robots::builtin;

    #[test]
    fn the_last_step_gives_the_full_jacobian_of_every_kind() {
        let point = GeometricReference { frame: ReferenceFrame::Base, point_in_tool: Vector3::new(0.02, 0.0, 0.1) };
        let tool = GeometricReference { frame: ReferenceFrame::Tool, ..Default::default() };
        for robot in builtin::BUILTINS {
            let chain = robot.chain(&[]).unwrap();
            let q = robot.poses[0].1;
            for kind in JacobianKind::ALL {
                for reference in [GeometricReference::default(), point, tool] {
                    let Ok(exact) = chain.jacobian(kind, q, &reference, DEFAULT_REPRESENTATION_TOLERANCE) else {
                        continue;
                    };
                    let c = chain.construction(kind, q, &reference, DEFAULT_REPRESENTATION_TOLERANCE).unwrap();
                    let extra = usize::from(kind.euler_convention().is_some());
                    assert_eq!(c.len(), chain.joints().len() + extra);
                    let (j, filled) = c.partial(c.len());
                    assert!(filled.iter().all(|f| *f));
                    assert!((j - exact).abs().max() < 1e-13, "{} {kind:?}", robot.name);
                }
            }
        }
    }

    #[test]
    fn scara_spatial_columns_fill_one_by_one_as_in_the_note() {
        // The note's Ex 1 at θ = (θ₁, θ₂, θ₃, θ₄): ξ'₂ = [l1 c1, l1 s1, 0; 0, 0, 1].
        let (l1, t1) = (0.4, 0.4);
        let chain = builtin::scara(0.5, l1, 0.3).unwrap();
        let q = [t1, 0.6, 0.2, -0.1];
        let c = chain.construction(JacobianKind::Spatial, &q, &GeometricReference::default(), 1e-9).unwrap();
        let (j1, filled1) = c.partial(1);
        assert_eq!(filled1, [true, false, false, false]);
        assert!(j1.column(1).iter().all(|x| *x == 0.0), "later columns are blank");
        let (j2, _) = c.partial(2);
        let expected = [l1 * t1.cos(), l1 * t1.sin(), 0.0, 0.0, 0.0, 1.0];
        for (got, want) in j2.column(1).iter().zip(expected) {
            assert!((got - want).abs() < 1e-15);
        }
        assert_eq!(j2.column(0), j1.column(0), "earlier columns stay");
        assert!(c.steps[1].formula.starts_with("ξ'₂ = Ad(e^{ξ̂₁θ₁}) ξ₂"), "{}", c.steps[1].formula);
        assert!(c.steps[1].formula.contains("θ₁ = 0.4000"));
        // The drawn current axis is the joint's axis now: through (−l1 s1, l1 c1) (the SCARA's
        // zero pose is along +y), along z, drawn from the height of the joint.
        let StepPicture::Screw { current, .. } = &c.steps[1].picture else { panic!("spatial steps draw screws") };
        assert!((current.point.xy() - nalgebra::Vector2::new(-l1 * t1.sin(), l1 * t1.cos())).norm() < 1e-15);
        assert!((current.direction - Vector3::z()).norm() < 1e-15);
    }

    #[test]
    fn body_counts_from_the_tool_and_analytical_refuses_at_a_representation_singularity() {
        let chain = builtin::find("puma560").unwrap().chain(&[]).unwrap();
        let q = [0.0, 0.5, -0.3, 0.2, 0.4, 0.1];
        let c = chain.construction(JacobianKind::Body, &q, &GeometricReference::default(), 1e-9).unwrap();
        assert_eq!(c.steps[0].column, Some(5));
        assert!(c.steps[0].formula.starts_with("ξ†₆ = Ad⁻¹(e^{ξ̂₆θ₆} g_st(0)) ξ₆"), "{}", c.steps[0].formula);
        let (partial, filled) = c.partial(2);
        assert_eq!(filled, [false, false, false, false, true, true]);
        let jb = chain.body_jacobian(&q).unwrap();
        assert!((partial.column(4) - jb.column(4)).abs().max() < 1e-15);
        // The planar two-link arm keeps the tool's z along base z: θ = 0 for ZYZ.
        let arm = builtin::planar2r(1.0, 1.0).unwrap();
        let c =
            arm.construction(JacobianKind::AnalyticalZyz, &[0.3, 1.2], &GeometricReference::default(), 1e-9).unwrap();
        assert_eq!(c.len(), 3);
        assert!(c.refusal.as_deref().is_some_and(|r| r.contains("representation singularity")));
        let StepPicture::Representation { invertible, det, .. } = c.steps[2].picture else { panic!() };
        assert!(!invertible && det.abs() < 1e-12);
        assert!(c.steps[2].explanation.contains("Rz(ψ) Ry(θ) Rz(φ)"), "the erratum is said");
        // Before the B(α) step the geometric columns are there.
        let (j, _) = c.partial(2);
        assert_eq!(j, arm.geometric_jacobian(&[0.3, 1.2]).unwrap());
    }

    #[test]
    fn geometric_steps_draw_the_lever_and_prismatic_joints_have_no_cross_product() {
        let chain = builtin::find("stanford").unwrap().chain(&[]).unwrap();
        let q = [0.3, -0.8, 0.6, 0.4, 0.7, 0.2];
        let c = chain.construction(JacobianKind::Geometric, &q, &GeometricReference::default(), 1e-9).unwrap();
        let StepPicture::Lever { kind, cross, .. } = c.steps[2].picture else { panic!() };
        assert_eq!((kind, cross), (JointKind::Prismatic, Vector3::zeros()));
        assert!(c.steps[2].formula.starts_with("J₃ = [z₂; 0]"));
        let StepPicture::Lever { origin, axis, reference, cross, .. } = c.steps[0].picture else { panic!() };
        assert!((cross - axis.cross(&(reference - origin))).norm() < 1e-15);
        assert!(c.steps[0].formula.starts_with("J₁ = [z₀ × (o₆ − o₀); z₀]"), "{}", c.steps[0].formula);
        assert_eq!(subscript(12), "₁₂");
        assert_eq!(number(-0.00001), "0.0000");
        assert_eq!(number(-1.5), "−1.5000");
    }
}
