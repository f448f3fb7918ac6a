//! What other tools call each Jacobian, the exact maps between the kinds, and the row order
//! switch `[v; ω]` ⇄ `[ω; v]`.
//!
//! Our rows are `[v; ω]` (linear first) as in the seed note, Murray–Li–Sastry, Spong,
//! Pinocchio and Robotics Toolbox. Modern Robotics (Lynch & Park) and MATLAB's Robotics System
//! Toolbox write `[ω; v]`: the same matrix with the two row blocks swapped.

use nalgebra::{Matrix3, Matrix6};

use super::jacobian::{GeometricReference, JacobianKind, ReferenceFrame};
use super::jacobian_matrix::Jacobian;
use super::se3::{Transform, adjoint, skew};

/// The order of a Jacobian's two row blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum RowOrder {
    /// `[v; ω]`: linear rows first (ours, the note's, Pinocchio's, Robotics Toolbox's).
    #[default]
    LinearFirst,
    /// `[ω; v]`: angular rows first (Modern Robotics, MATLAB).
    AngularFirst,
}

impl RowOrder {
    /// `vw` or `wv` (the CLI's `--row-order` and JSON's `row_order`).
    pub fn name(self) -> &'static str {
        match self {
            RowOrder::LinearFirst => "vw",
            RowOrder::AngularFirst => "wv",
        }
    }

    /// The order called `vw` or `wv`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "vw" => Some(RowOrder::LinearFirst),
            "wv" => Some(RowOrder::AngularFirst),
            _ => None,
        }
    }

    /// `[v; ω]` or `[ω; v]`, for headings.
    pub fn symbol(self) -> &'static str {
        match self {
            RowOrder::LinearFirst => "[v; ω]",
            RowOrder::AngularFirst => "[ω; v]",
        }
    }

    /// The row labels of `kind` in this order.
    pub fn labels(self, kind: JacobianKind) -> [&'static str; 6] {
        let l = kind.row_labels();
        match self {
            RowOrder::LinearFirst => l,
            RowOrder::AngularFirst => [l[3], l[4], l[5], l[0], l[1], l[2]],
        }
    }

    /// Row `r` in this order is row `source_row(r)` of our `[v; ω]` matrix.
    pub fn source_row(self, r: usize) -> usize {
        match self {
            RowOrder::LinearFirst => r,
            RowOrder::AngularFirst => (r + 3) % 6,
        }
    }

    /// `j` (rows `[v; ω]`) with its rows in this order.
    pub fn apply(self, j: &Jacobian) -> Jacobian {
        let mut out = j.clone();
        if self == RowOrder::AngularFirst {
            for r in 0..6 {
                out.row_mut(r).copy_from(&j.row(self.source_row(r)));
            }
        }
        out
    }
}

/// One other tool's name for a matrix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OtherName {
    /// The tool (`Pinocchio`, `Robotics Toolbox`, `Modern Robotics`, `MATLAB`).
    pub tool: &'static str,
    /// The call that returns it.
    pub call: &'static str,
    /// Its row order there.
    pub rows: RowOrder,
}

/// What other tools call the Jacobian of `kind` with `reference` (empty where no tool has
/// it, e.g. a point away from the tool origin).
pub fn other_names(kind: JacobianKind, reference: &GeometricReference) -> Vec<OtherName> {
    let at_tool_origin = reference.point_in_tool == nalgebra::Vector3::zeros();
    let name = |tool, call, rows| OtherName { tool, call, rows };
    let body = || {
        vec![
            name("Pinocchio", "getFrameJacobian(model, data, frame, LOCAL)", RowOrder::LinearFirst),
            name("Robotics Toolbox", "robot.jacobe(q)", RowOrder::LinearFirst),
            name("Modern Robotics", "JacobianBody(Blist, thetalist)", RowOrder::AngularFirst),
        ]
    };
    match kind {
        JacobianKind::Spatial => vec![
            name("Pinocchio", "getFrameJacobian(model, data, frame, WORLD)", RowOrder::LinearFirst),
            name("Modern Robotics", "JacobianSpace(Slist, thetalist)", RowOrder::AngularFirst),
        ],
        JacobianKind::Body => body(),
        JacobianKind::Geometric if !at_tool_origin => Vec::new(),
        JacobianKind::Geometric if reference.frame == ReferenceFrame::Tool => body(),
        JacobianKind::Geometric => vec![
            name("Pinocchio", "getFrameJacobian(model, data, frame, LOCAL_WORLD_ALIGNED)", RowOrder::LinearFirst),
            name("Robotics Toolbox", "robot.jacob0(q)", RowOrder::LinearFirst),
            name("MATLAB", "geometricJacobian(robot, config, endeffector)", RowOrder::AngularFirst),
        ],
        JacobianKind::AnalyticalZyz => {
            vec![name("Robotics Toolbox", "eul2jac(φ, θ, ψ) gives its B(α)", RowOrder::LinearFirst)]
        }
        JacobianKind::AnalyticalRpy => {
            vec![name("Robotics Toolbox", "rpy2jac(…) gives its B(α)", RowOrder::LinearFirst)]
        }
    }
}

/// An exact map from one kind to another at the current pose, checked on the numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct KindMap {
    /// The identity, e.g. `Jˢ = Ad(g) Jᵇ`.
    pub formula: &'static str,
    /// The 6×6 matrix applied (on the left) at this pose.
    pub matrix: Matrix6<f64>,
    /// `max |lhs − matrix · rhs|` on the live numbers.
    pub residual: f64,
}

fn block(top_left: &Matrix3<f64>, top_right: &Matrix3<f64>, bottom_right: &Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(top_left);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(top_right);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(bottom_right);
    m
}

/// The maps between the spatial, body and geometric (base axes, tool origin) Jacobians at the
/// tool pose `g = base_from_tool = (R, p)`, each with its residual on `js`, `jb`, `j`:
/// `Jˢ = Ad(g) Jᵇ`, `J = diag(R, R) Jᵇ`, `J = [I −[p]×; 0 I] Jˢ`.
pub fn kind_maps(g: &Transform, js: &Jacobian, jb: &Jacobian, j: &Jacobian) -> Vec<KindMap> {
    let r = g.rotation.to_rotation_matrix().into_inner();
    let p = skew(&g.translation.vector);
    let identity = Matrix3::identity();
    let residual = |lhs: &Jacobian, m: &Matrix6<f64>, rhs: &Jacobian| (lhs - m * rhs).abs().max();
    let ad = adjoint(g);
    let rr = block(&r, &Matrix3::zeros(), &r);
    let shift = block(&identity, &(-p), &identity);
    vec![
        KindMap { formula: "Jˢ = Ad(g) Jᵇ,  Ad(g) = [R [p]×R; 0 R]", residual: residual(js, &ad, jb), matrix: ad },
        KindMap { formula: "J = diag(R, R) Jᵇ", residual: residual(j, &rr, jb), matrix: rr },
        KindMap { formula: "J = [I −[p]×; 0 I] Jˢ", residual: residual(j, &shift, js), matrix: shift },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots::builtin;

    #[test]
    fn maps_hold_on_the_numbers_and_row_order_swaps_blocks() {
        let chain = builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let (js, jb, j) = (
            chain.spatial_jacobian(&q).unwrap(),
            chain.body_jacobian(&q).unwrap(),
            chain.geometric_jacobian(&q).unwrap(),
        );
        let g = chain.base_from_tool(&q).unwrap();
        let maps = kind_maps(&g, &js, &jb, &j);
        assert_eq!(maps.len(), 3);
        for m in &maps {
            assert!(m.residual < 1e-14, "{}: {:e}", m.formula, m.residual);
        }
        let wv = RowOrder::AngularFirst.apply(&j);
        assert_eq!(wv.row(0), j.row(3));
        assert_eq!(wv.row(5), j.row(2));
        assert_eq!(RowOrder::AngularFirst.labels(JacobianKind::Spatial), ["wx", "wy", "wz", "vx", "vy", "vz"]);
        assert_eq!(RowOrder::LinearFirst.apply(&j), j);
        assert_eq!(RowOrder::from_name("wv"), Some(RowOrder::AngularFirst));
        assert_eq!(RowOrder::from_name("xyz"), None);
        // The tool-axes geometric Jacobian at the tool origin is Jᵇ, and has Jᵇ's names.
        let tool = GeometricReference { frame: ReferenceFrame::Tool, ..Default::default() };
        assert_eq!(other_names(JacobianKind::Geometric, &tool), other_names(JacobianKind::Body, &Default::default()));
        let jt = chain.geometric_jacobian_with(&q, &tool).unwrap();
        assert!((jt - &jb).abs().max() < 1e-14);
    }
}
