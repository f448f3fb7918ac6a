//! The teaching overlays, as plain shapes that [`super::scene`] turns into draw items:
//! a construction step (the product's frame, the zero-pose screw faint and its image bold, or
//! Spong's `zᵢ₋₁`, lever arm and cross product, or the columns of `B(α)`), the velocity of a
//! point attached to the tool, and the one twist of `q̇` seen in the base and the tool frame.
//!
//! Sizes are fractions of the robot's size `s`; lever arms and cross products of a geometric
//! step are drawn at their true length (metres), velocities scaled by `0.3 s / largest`.

use nalgebra::{Point3, Vector3};

use crate::kinematics::construction::{ScrewAxis, StepPicture};
use crate::kinematics::jacobian::{GeometricReference, JacobianKind};
use crate::kinematics::se3::{Transform, twist_angular, twist_linear};
use crate::kinematics::{Chain, JointKind, KinematicsError};

/// A colour as linear RGBA.
pub type Color = [f32; 4];

/// One shape to draw.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// An arrow from `from` along `vector`.
    Arrow {
        /// Tail.
        from: Point3<f64>,
        /// Direction and length.
        vector: Vector3<f64>,
        /// Shaft radius (m).
        radius: f64,
        /// Colour.
        color: Color,
    },
    /// A rod from `a` to `b`.
    Rod {
        /// One end.
        a: Point3<f64>,
        /// The other end.
        b: Point3<f64>,
        /// Radius (m).
        radius: f64,
        /// Colour.
        color: Color,
    },
    /// A ball.
    Ball {
        /// Centre.
        centre: Point3<f64>,
        /// Radius (m).
        radius: f64,
        /// Colour.
        color: Color,
    },
    /// An RGB triad of a frame.
    Triad {
        /// The frame's pose in the base frame.
        frame: Transform,
        /// Axis length (m).
        length: f64,
    },
}

/// sRGB bytes to linear RGBA.
pub fn srgb(r: u8, g: u8, b: u8, alpha: f32) -> Color {
    let lin = |c: u8| {
        let c = f32::from(c) / 255.0;
        if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    [lin(r), lin(g), lin(b), alpha]
}

/// The colour of the step being built (bold screw, cross product).
pub const BUILD_COLOR: [u8; 3] = [214, 40, 120];

fn screw_shapes(out: &mut Vec<Shape>, axis: &ScrewAxis, s: f64, color: Color, radius: f64) {
    let p = Point3::from(axis.point);
    let d = axis.direction;
    match axis.kind {
        JointKind::Revolute => {
            out.push(Shape::Rod { a: p - d * 0.45 * s, b: p + d * 0.45 * s, radius, color });
            out.push(Shape::Arrow { from: p, vector: d * 0.22 * s, radius: radius * 2.0, color });
            out.push(Shape::Ball { centre: p, radius: radius * 3.5, color });
        }
        JointKind::Prismatic => {
            out.push(Shape::Arrow { from: p, vector: d * 0.3 * s, radius: radius * 2.0, color });
        }
    }
}

/// The shapes of construction step `step` (1-based) of `kind` at `q`, for a robot of size `s`.
pub fn construction_shapes(
    chain: &Chain,
    q: &[f64],
    kind: JacobianKind,
    reference: &GeometricReference,
    step: usize,
    representation_tolerance: f64,
    s: f64,
) -> Result<Vec<Shape>, KinematicsError> {
    let construction = chain.construction(kind, q, reference, representation_tolerance)?;
    let mut out = Vec::new();
    let Some(index) = step.checked_sub(1) else { return Ok(out) };
    let Some(this) = construction.steps.get(index) else { return Ok(out) };
    let bold = srgb(BUILD_COLOR[0], BUILD_COLOR[1], BUILD_COLOR[2], 1.0);
    match &this.picture {
        StepPicture::Screw { frame, zero, current } => {
            out.push(Shape::Triad { frame: *frame, length: 0.15 * s });
            screw_shapes(&mut out, zero, s, srgb(120, 130, 150, 0.35), 0.004 * s);
            screw_shapes(&mut out, current, s, bold, 0.007 * s);
        }
        StepPicture::Lever { kind, origin, axis, reference, cross } => {
            let o = Point3::from(*origin);
            let r = Point3::from(*reference);
            out.push(Shape::Ball { centre: o, radius: 0.02 * s, color: srgb(38, 110, 220, 1.0) });
            out.push(Shape::Arrow {
                from: o,
                vector: axis * 0.25 * s,
                radius: 0.008 * s,
                color: srgb(38, 110, 220, 1.0),
            });
            match kind {
                JointKind::Revolute => {
                    out.push(Shape::Arrow { from: o, vector: r - o, radius: 0.005 * s, color: srgb(90, 96, 106, 1.0) });
                    out.push(Shape::Arrow { from: r, vector: *cross, radius: 0.008 * s, color: bold });
                }
                JointKind::Prismatic => {
                    out.push(Shape::Arrow { from: r, vector: axis * 0.25 * s, radius: 0.008 * s, color: bold });
                }
            }
            out.push(Shape::Ball { centre: r, radius: 0.018 * s, color: bold });
        }
        StepPicture::Representation { b, .. } => {
            // B(α)'s columns are the axes the three angles turn about: where two coincide
            // (θ = 0 for ZYZ), B(α) is singular and the picture shows it.
            let g = chain.base_from_tool(q)?;
            let tool = Point3::from(g.translation.vector);
            out.push(Shape::Triad { frame: g, length: 0.12 * s });
            let colors = [srgb(0, 150, 136, 1.0), srgb(255, 152, 0, 1.0), bold];
            for (k, color) in colors.into_iter().enumerate() {
                let column = b.column(k).into_owned();
                let scale = 0.25 * s * (1.0 + 0.15 * k as f64);
                out.push(Shape::Arrow { from: tool, vector: column * scale, radius: 0.006 * s, color });
            }
        }
    }
    Ok(out)
}

/// The point `point_in_tool` attached to the tool, its lever from the tool origin and its
/// velocity `v_p = v + ω × r` (with `v` and `ω × r` faint) for `qdot`.
pub fn point_velocity_shapes(
    chain: &Chain,
    q: &[f64],
    qdot: &[f64],
    point_in_tool: &Vector3<f64>,
    s: f64,
) -> Result<Vec<Shape>, KinematicsError> {
    let pv = chain.point_velocity(q, qdot, point_in_tool)?;
    let p = Point3::from(pv.point_in_base);
    let tool = p - pv.lever_in_base;
    let color = srgb(255, 87, 34, 1.0);
    let mut out = vec![
        Shape::Rod { a: tool, b: p, radius: 0.004 * s, color: srgb(90, 96, 106, 1.0) },
        Shape::Ball { centre: p, radius: 0.02 * s, color },
    ];
    let largest = pv.velocity.norm().max(pv.tool_velocity.norm());
    if largest > 0.0 && largest.is_finite() {
        let k = 0.3 * s / largest;
        out.push(Shape::Arrow { from: p, vector: pv.velocity * k, radius: 0.009 * s, color });
        let faint = srgb(250, 200, 20, 0.5);
        out.push(Shape::Arrow { from: p, vector: pv.tool_velocity * k, radius: 0.005 * s, color: faint });
        let spin = pv.angular_velocity.cross(&pv.lever_in_base);
        out.push(Shape::Arrow { from: p + pv.tool_velocity * k, vector: spin * k, radius: 0.005 * s, color: faint });
    }
    Ok(out)
}

/// The twist of `qdot` as the base frame sees it (`Vˢ`, drawn at the base origin) and as the
/// tool frame sees it (`Vᵇ`, drawn at the tool origin along the tool's axes), with their common
/// screw axis: one physical motion, `Vˢ = Ad(g) Vᵇ`.
pub fn frame_twist_shapes(chain: &Chain, q: &[f64], qdot: &[f64], s: f64) -> Result<Vec<Shape>, KinematicsError> {
    let t = chain.tool_velocity(q, qdot)?;
    let g = t.base_from_tool;
    let (vs, ws) = (twist_linear(&t.spatial), twist_angular(&t.spatial));
    let (vb, wb) = (g.rotation * twist_linear(&t.body), g.rotation * twist_angular(&t.body));
    let largest = vs.norm().max(vb.norm()).max(ws.norm());
    let mut out = vec![
        Shape::Triad { frame: Transform::identity(), length: 0.15 * s },
        Shape::Triad { frame: g, length: 0.1 * s },
    ];
    if !(largest > 0.0 && largest.is_finite()) {
        return Ok(out);
    }
    let k = 0.3 * s / largest;
    let (linear, angular) = (srgb(250, 200, 20, 1.0), srgb(200, 40, 200, 1.0));
    let base = Point3::origin();
    let tool = Point3::from(g.translation.vector);
    out.push(Shape::Arrow { from: base, vector: vs * k, radius: 0.008 * s, color: linear });
    out.push(Shape::Arrow { from: base, vector: ws * k, radius: 0.008 * s, color: angular });
    out.push(Shape::Arrow { from: tool, vector: vb * k, radius: 0.008 * s, color: linear });
    out.push(Shape::Arrow { from: tool, vector: wb * k, radius: 0.008 * s, color: angular });
    if ws.norm_squared() > 1e-24 {
        // The instantaneous screw axis: the points whose velocity is along ω.
        let dir = ws.normalize();
        let point = Point3::from(ws.cross(&vs) / ws.norm_squared());
        let centre = point + dir * dir.dot(&(tool - point));
        out.push(Shape::Rod {
            a: centre - dir * 0.6 * s,
            b: centre + dir * 0.6 * s,
            radius: 0.003 * s,
            color: srgb(120, 130, 150, 0.6),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots::builtin;

    #[test]
    fn a_geometric_step_draws_the_true_lever_and_cross_product() {
        let chain = builtin::planar2r(1.0, 1.0).unwrap();
        let q = [0.3, 1.2];
        let shapes =
            construction_shapes(&chain, &q, JacobianKind::Geometric, &Default::default(), 1, 1e-9, 2.0).unwrap();
        let tool = chain.base_from_tool(&q).unwrap().translation.vector;
        let arrows: Vec<(Point3<f64>, Vector3<f64>)> = shapes
            .iter()
            .filter_map(|s| if let Shape::Arrow { from, vector, .. } = s { Some((*from, *vector)) } else { None })
            .collect();
        // z₀ × (o₂ − o₀) drawn at o₂, equal to J's first column's linear part.
        let j = chain.geometric_jacobian(&q).unwrap();
        assert!(arrows.iter().any(|(from, v)| (from.coords - tool).norm() < 1e-15
            && (v - Vector3::new(j[(0, 0)], j[(1, 0)], j[(2, 0)])).norm() < 1e-15));
        assert!(
            arrows.iter().any(|(from, v)| from.coords.norm() < 1e-15 && (v - tool).norm() < 1e-15),
            "the lever arm"
        );
        assert!(
            construction_shapes(&chain, &q, JacobianKind::Geometric, &Default::default(), 9, 1e-9, 2.0)
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn the_two_frames_see_one_screw_axis() {
        let chain = builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let qdot = [0.2, -0.4, 0.5, 0.1, 0.7, -0.3];
        let shapes = frame_twist_shapes(&chain, &q, &qdot, 1.0).unwrap();
        assert_eq!(shapes.iter().filter(|s| matches!(s, Shape::Arrow { .. })).count(), 4);
        let Some(Shape::Rod { a, b, .. }) = shapes.last() else { panic!("the screw axis") };
        // Every point of the axis moves along ω: v(p) = vˢ + ω × p ∥ ω.
        let t = chain.tool_velocity(&q, &qdot).unwrap();
        let (vs, w) = (twist_linear(&t.spatial), twist_angular(&t.spatial));
        for p in [a, b] {
            let v = vs + w.cross(&p.coords);
            assert!(v.cross(&w).norm() < 1e-12 * (1.0 + v.norm()), "{v} not along {w}");
        }
        let pv = point_velocity_shapes(&chain, &q, &qdot, &Vector3::new(0.0, 0.0, 0.1), 1.0).unwrap();
        assert!(pv.len() >= 5);
    }
}
