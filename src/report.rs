//! Text reports of a Jacobian, an analysis and the built-in robots: aligned tables for people,
//! JSON/CSV/LaTeX for programs. The command line prints them and the app exports them, so both
//! give the same digits. Every output names the row order (`[v; ω]`, linear first).

use std::fmt::Write as _;

use serde_json::{Value, json};

use crate::kinematics::conventions::RowOrder;
use crate::kinematics::ellipsoid::Ellipsoid;
use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::singularity::SingularityPattern;
use crate::kinematics::{Chain, Jacobian, JacobianKind, ReferenceFrame, SingularityAnalysis, Transform};
use crate::robots::builtin::BUILTINS;

/// Turns `-0.0` into `0.0` so outputs never show a negative zero.
fn clean(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x }
}

/// Fixed six-decimal text for tables (wide enough for any sane robot).
fn fixed(x: f64) -> String {
    let s = format!("{:.6}", clean(x));
    if s == "-0.000000" { "0.000000".to_owned() } else { s }
}

/// Shortest text that reads back as the same `f64` (exponent for tiny numbers).
fn exact(x: f64) -> String {
    format!("{:?}", clean(x))
}

fn rows_json(m: &Jacobian) -> Value {
    Value::Array((0..m.nrows()).map(|r| json!((0..m.ncols()).map(|c| clean(m[(r, c)])).collect::<Vec<_>>())).collect())
}

fn transform_json(t: &Transform) -> Value {
    let h = t.to_homogeneous();
    Value::Array((0..4).map(|r| json!((0..4).map(|c| clean(h[(r, c)])).collect::<Vec<_>>())).collect())
}

fn vector_json(v: &[f64]) -> Value {
    json!(v.iter().map(|x| clean(*x)).collect::<Vec<_>>())
}

fn q_text(chain: &Chain, q: &[f64]) -> String {
    chain.dofs().iter().zip(q).map(|(d, v)| format!("{}={}", d.name, exact(*v))).collect::<Vec<_>>().join(" ")
}

/// A printed matrix with row labels and column names.
fn matrix_table(out: &mut String, row_labels: &[&str], columns: &[String], value: impl Fn(usize, usize) -> f64) {
    let width = columns.iter().map(|c| c.len()).max().unwrap_or(0).max(11) + 2;
    let label_width = row_labels.iter().map(|l| l.len()).max().unwrap_or(0).max(2) + 2;
    let _ = write!(out, "{:label_width$}", "");
    for c in columns {
        let _ = write!(out, "{c:>width$}");
    }
    out.push('\n');
    for (r, label) in row_labels.iter().enumerate() {
        let _ = write!(out, "  {label:<w$}", w = label_width - 2);
        for c in 0..columns.len() {
            let _ = write!(out, "{:>width$}", fixed(value(r, c)));
        }
        out.push('\n');
    }
}

fn kind_description(kind: JacobianKind, reference: &GeometricReference) -> String {
    let point = if reference.point_in_tool == nalgebra::Vector3::zeros() {
        "tool origin".to_owned()
    } else {
        let p = reference.point_in_tool;
        format!("point ({}, {}, {}) of the tool, in tool coordinates", exact(p.x), exact(p.y), exact(p.z))
    };
    match kind {
        JacobianKind::Spatial => "spatial Jˢ: base axes, velocity of the body point at the base origin".to_owned(),
        JacobianKind::Body => "body Jᵇ: tool axes, tool origin".to_owned(),
        JacobianKind::Geometric => {
            let axes = match reference.frame {
                ReferenceFrame::Base => "base axes",
                ReferenceFrame::Tool => "tool axes",
            };
            format!("geometric J (Spong): {axes}, {point}")
        }
        JacobianKind::AnalyticalZyz => format!("analytical Jₐ, ZYZ Euler R = Rz(φ)Ry(θ)Rz(ψ): base axes, {point}"),
        JacobianKind::AnalyticalRpy => {
            format!("analytical Jₐ, roll-pitch-yaw R = Rz(yaw)Ry(pitch)Rx(roll): base axes, {point}")
        }
    }
}

fn row_order_description(kind: JacobianKind, order: RowOrder) -> &'static str {
    match (kind, order) {
        (JacobianKind::AnalyticalZyz, RowOrder::LinearFirst) => {
            "[d; α] = (x, y, z, φ, θ, ψ): position rates first, then Euler-angle rates"
        }
        (JacobianKind::AnalyticalZyz, RowOrder::AngularFirst) => {
            "[α; d] = (φ, θ, ψ, x, y, z): Euler-angle rates first, then position rates (--row-order wv)"
        }
        (JacobianKind::AnalyticalRpy, RowOrder::LinearFirst) => {
            "[d; α] = (x, y, z, roll, pitch, yaw): position rates first, then angle rates"
        }
        (JacobianKind::AnalyticalRpy, RowOrder::AngularFirst) => {
            "[α; d] = (roll, pitch, yaw, x, y, z): angle rates first, then position rates (--row-order wv)"
        }
        (_, RowOrder::LinearFirst) => "[v; ω], linear first (m/s, then rad/s, per unit joint rate)",
        (_, RowOrder::AngularFirst) => {
            "[ω; v], angular first as Modern Robotics and MATLAB write it (--row-order wv; ours is [v; ω])"
        }
    }
}

/// Everything `jaclab jacobian` prints.
pub struct JacobianReport<'a> {
    /// The robot.
    pub chain: &'a Chain,
    /// The configuration.
    pub q: &'a [f64],
    /// The kind.
    pub kind: JacobianKind,
    /// Frame and point (geometric / analytical).
    pub reference: GeometricReference,
    /// The matrix.
    pub jacobian: &'a Jacobian,
    /// The tool pose.
    pub base_from_tool: Transform,
    /// The order the rows are printed in (`[v; ω]` unless asked otherwise).
    pub row_order: RowOrder,
}

impl JacobianReport<'_> {
    /// Aligned text.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "robot   {}", self.chain.name());
        let _ = writeln!(out, "kind    {}", kind_description(self.kind, &self.reference));
        let _ = writeln!(out, "q       {}  (rad, m)", q_text(self.chain, self.q));
        let _ = writeln!(out, "rows    {}", row_order_description(self.kind, self.row_order));
        out.push('\n');
        let columns = self.chain.dof_names();
        let j = self.row_order.apply(self.jacobian);
        matrix_table(&mut out, &self.row_order.labels(self.kind), &columns, |r, c| j[(r, c)]);
        out.push('\n');
        let _ = writeln!(out, "base_from_tool");
        let h = self.base_from_tool.to_homogeneous();
        let cols: Vec<String> = ["", "", "", ""].iter().map(|s| s.to_string()).collect();
        let mut pose = String::new();
        matrix_table(&mut pose, &["", "", "", ""], &cols, |r, c| h[(r, c)]);
        // Drop the empty header line of the pose block.
        out.push_str(pose.split_once('\n').map(|(_, rest)| rest).unwrap_or(&pose));
        out
    }

    /// One JSON object (keys documented in the README).
    pub fn json(&self) -> String {
        let mut text = serde_json::to_string_pretty(&self.json_value()).unwrap_or_default();
        text.push('\n');
        text
    }

    /// The object of [`Self::json`].
    pub fn json_value(&self) -> Value {
        let mut object = json!({
            "robot": self.chain.name(),
            "kind": self.kind.name(),
            "rows": self.row_order.labels(self.kind),
            "row_order": self.row_order.name(),
            "row_order_description": row_order_description(self.kind, self.row_order),
            "joints": self.chain.dof_names(),
            "q": vector_json(self.q),
            "jacobian": rows_json(&self.row_order.apply(self.jacobian)),
            "base_from_tool": transform_json(&self.base_from_tool),
        });
        if matches!(self.kind, JacobianKind::Geometric | JacobianKind::AnalyticalZyz | JacobianKind::AnalyticalRpy) {
            let p = self.reference.point_in_tool;
            object["frame"] = json!(self.reference.frame.name());
            object["point_in_tool"] = vector_json(&[p.x, p.y, p.z]);
        }
        if let Some(convention) = self.kind.euler_convention() {
            let r = self.base_from_tool.rotation.to_rotation_matrix().into_inner();
            let angles = crate::kinematics::analytical::euler_angles(&r, convention);
            object["euler_angles"] = vector_json(angles.as_slice());
        }
        object
    }

    /// CSV with a header row; numbers in shortest round-trip form.
    pub fn csv(&self) -> String {
        let mut out = String::from("row");
        for name in self.chain.dof_names() {
            out.push(',');
            out.push_str(&name);
        }
        out.push('\n');
        let j = self.row_order.apply(self.jacobian);
        for (r, label) in self.row_order.labels(self.kind).iter().enumerate() {
            out.push_str(label);
            for c in 0..j.ncols() {
                out.push(',');
                out.push_str(&exact(j[(r, c)]));
            }
            out.push('\n');
        }
        out
    }

    /// A LaTeX `bmatrix` with a comment naming robot, kind, rows and q.
    pub fn latex(&self) -> String {
        let (symbol, linear_first) = match self.kind {
            JacobianKind::Spatial => ("J^{s}", r"(v_x, v_y, v_z, \omega_x, \omega_y, \omega_z)"),
            JacobianKind::Body => ("J^{b}", r"(v_x, v_y, v_z, \omega_x, \omega_y, \omega_z)"),
            JacobianKind::Geometric => ("J", r"(v_x, v_y, v_z, \omega_x, \omega_y, \omega_z)"),
            JacobianKind::AnalyticalZyz => ("J_{a}", r"(\dot x, \dot y, \dot z, \dot\phi, \dot\theta, \dot\psi)"),
            JacobianKind::AnalyticalRpy => ("J_{a}", r"(\dot x, \dot y, \dot z, \dot r, \dot p, \dot y)"),
        };
        let mut out = String::new();
        let _ = writeln!(out, "% Jacobian Lab: {} Jacobian of {}", self.kind.name(), self.chain.name());
        let _ = writeln!(out, "% q = ({})", self.q.iter().map(|v| exact(*v)).collect::<Vec<_>>().join(", "));
        let rows = match self.row_order {
            RowOrder::LinearFirst => linear_first.to_owned(),
            RowOrder::AngularFirst => {
                // The same six symbols, angular ones first.
                let inner = linear_first.trim_start_matches('(').trim_end_matches(')');
                let parts: Vec<&str> = inner.split(", ").collect();
                format!("({}, {})", parts[3..].join(", "), parts[..3].join(", "))
            }
        };
        let _ = writeln!(out, "% rows {rows}; columns {}", self.chain.dof_names().join(", "));
        let _ = writeln!(out, "{symbol} = \\begin{{bmatrix}}");
        let j = self.row_order.apply(self.jacobian);
        for r in 0..6 {
            let cells: Vec<String> = (0..j.ncols()).map(|c| fixed(j[(r, c)])).collect();
            let _ = writeln!(out, "  {} \\\\", cells.join(" & "));
        }
        out.push_str("\\end{bmatrix}\n");
        out
    }
}

/// Everything `jaclab analyze` prints.
pub struct AnalysisReport<'a> {
    /// The robot.
    pub chain: &'a Chain,
    /// The configuration.
    pub q: &'a [f64],
    /// The analysis.
    pub analysis: &'a SingularityAnalysis,
}

fn pattern_json(chain: &Chain, p: &SingularityPattern) -> Value {
    json!({
        "kind": p.kind.name(),
        "joints": p.joints.iter().map(|&j| chain.joints()[j].name.clone()).collect::<Vec<_>>(),
        "indices": p.joints,
    })
}

fn ellipsoid_json(e: &Ellipsoid) -> Value {
    json!({
        "centre": vector_json(e.centre.as_slice()),
        "axes": (0..3).map(|c| vector_json(e.axes.column(c).iter().copied().collect::<Vec<_>>().as_slice())).collect::<Vec<_>>(),
        "semi_axes": vector_json(e.semi_axes.as_slice()),
    })
}

fn list_text(values: &[f64]) -> String {
    values.iter().map(|v| fixed(*v)).collect::<Vec<_>>().join("  ")
}

impl AnalysisReport<'_> {
    fn condition(&self) -> Option<f64> {
        self.analysis.condition_number.is_finite().then_some(self.analysis.condition_number)
    }

    /// One JSON object.
    pub fn json(&self) -> String {
        let mut text = serde_json::to_string_pretty(&self.json_value()).unwrap_or_default();
        text.push('\n');
        text
    }

    /// The object of [`Self::json`].
    pub fn json_value(&self) -> Value {
        let a = self.analysis;
        let wrist = a.wrist.map(|w| {
            json!({
                "centre": vector_json(w.centre.as_slice()),
                "joints": w.joints.iter().map(|&j| self.chain.joints()[j].name.clone()).collect::<Vec<_>>(),
                "det_j11": clean(w.det_j11),
                "det_j22": clean(w.det_j22),
                "det_j": clean(w.det_j),
            })
        });
        json!({
            "robot": self.chain.name(),
            "joints": self.chain.dof_names(),
            "q": vector_json(self.q),
            "rows": a.rows.labels(),
            "row_order": "vw",
            "row_order_description": "[v; ω], linear first",
            "tolerance": a.tolerance,
            "geometry_tolerance": a.geometry_tolerance,
            "rank": a.rank,
            "singular_values": vector_json(&a.singular_values),
            "manipulability": clean(a.manipulability),
            "condition_number": self.condition(),
            "singular": a.singular,
            "lost_directions": a.lost_directions.iter().map(|d| vector_json(d)).collect::<Vec<_>>(),
            "null_space": a.null_space.iter().map(|d| vector_json(d)).collect::<Vec<_>>(),
            "patterns": a.patterns.iter().map(|p| pattern_json(self.chain, p)).collect::<Vec<_>>(),
            "wrist": wrist,
            "ellipsoids": {
                "linear_velocity": ellipsoid_json(&a.ellipsoids.linear_velocity),
                "angular_velocity": ellipsoid_json(&a.ellipsoids.angular_velocity),
                "force": ellipsoid_json(&a.ellipsoids.force),
            },
        })
    }

    /// Aligned text.
    pub fn table(&self) -> String {
        let a = self.analysis;
        let names = self.chain.dof_names();
        let mut out = String::new();
        let full_rank = a.rows.labels().len().min(self.chain.dof_count());
        let _ = writeln!(out, "robot            {}", self.chain.name());
        let _ = writeln!(out, "q                {}  (rad, m)", q_text(self.chain, self.q));
        let _ = writeln!(
            out,
            "rows             {} [{}] of the geometric J, [v; ω] linear first",
            a.rows.name(),
            a.rows.labels().join(", ")
        );
        let _ = writeln!(out, "tolerance        {:e} (singular values at most this count as zero)", a.tolerance);
        let _ = writeln!(out, "singular values  {}", list_text(&a.singular_values));
        let _ = writeln!(out, "rank             {} of {}", a.rank, full_rank);
        let _ = writeln!(out, "manipulability   {:.6e}", a.manipulability);
        let _ = writeln!(
            out,
            "condition number {}",
            self.condition().map_or("infinite (singular)".to_owned(), |c| format!("{c:.6}"))
        );
        let _ = writeln!(out, "singular         {}", if a.singular { "yes" } else { "no" });
        if !a.lost_directions.is_empty() {
            let _ = writeln!(out, "\nlost tool directions (unit vectors over {})", a.rows.labels().join(", "));
            for d in &a.lost_directions {
                let _ = writeln!(out, "  {}", list_text(d));
            }
        }
        if !a.null_space.is_empty() {
            let _ = writeln!(out, "\nnull-space joint motions (unit vectors over {})", names.join(", "));
            for d in &a.null_space {
                let _ = writeln!(out, "  {}", list_text(d));
            }
        }
        let _ = writeln!(out, "\nsingularity patterns (geometry tolerance {:e})", a.geometry_tolerance);
        if a.patterns.is_empty() {
            let _ = writeln!(out, "  none");
        }
        for p in &a.patterns {
            let joints: Vec<&str> = p.joints.iter().map(|&j| self.chain.joints()[j].name.as_str()).collect();
            let _ = writeln!(out, "  {:<19} {}", p.kind.name(), joints.join(", "));
        }
        if let Some(w) = a.wrist {
            let c = w.centre;
            let _ = writeln!(out, "\nspherical wrist  centre ({}, {}, {})", fixed(c.x), fixed(c.y), fixed(c.z));
            let _ = writeln!(out, "  det J11 (arm)    {:.6e}", w.det_j11);
            let _ = writeln!(out, "  det J22 (wrist)  {:.6e}", w.det_j22);
            let _ = writeln!(out, "  det J            {:.6e}  (= det J11 · det J22)", w.det_j);
        }
        let _ = writeln!(out, "\nellipsoids at the tool (semi-axes; principal axes as columns)");
        for (name, e) in [
            ("linear velocity", &a.ellipsoids.linear_velocity),
            ("angular velocity", &a.ellipsoids.angular_velocity),
            ("force", &a.ellipsoids.force),
        ] {
            let _ = writeln!(out, "  {:<17} {}", name, list_text(e.semi_axes.as_slice()));
        }
        out
    }
}

/// `jaclab robots` as text.
pub fn robots_table() -> String {
    let mut out = String::new();
    for robot in BUILTINS {
        let chain = robot.chain(&[]);
        let dof = chain.as_ref().map(|c| c.dof_count()).unwrap_or(0);
        let _ = writeln!(out, "{:<10} {} DOF, {}: {}", robot.name, dof, robot.model, robot.description);
        let params: Vec<String> = robot.params.iter().map(|p| format!("{}={}", p.name, short(p.default))).collect();
        let _ = writeln!(out, "{:<10} --param {}", "", params.join(","));
        let _ = writeln!(out, "{:<10} source: {}", "", robot.source);
    }
    out.push_str(
        "\n--robot also takes a .urdf file, a folder or .zip holding URDFs (--urdf to pick one), and a robot\n\
         definition .json (a DH table or a screw list); --base/--tip pick the links of a URDF.\n",
    );
    out
}

/// A parameter value as people read it: twelve significant digits, trailing zeros dropped
/// (`26.45 * 0.0254` shows as `0.67183`; the JSON output keeps every bit).
fn short(x: f64) -> String {
    let text = format!("{:.*e}", 11, x);
    let value: f64 = text.parse().unwrap_or(x);
    format!("{value}")
}

/// `jaclab robots --format json`.
pub fn robots_json() -> String {
    let robots: Vec<Value> = BUILTINS
        .iter()
        .map(|robot| {
            let chain = robot.chain(&[]).ok();
            json!({
                "name": robot.name,
                "description": robot.description,
                "model": robot.model,
                "source": robot.source,
                "dof": chain.as_ref().map(|c| c.dof_count()),
                "joints": chain.as_ref().map(|c| c.dof_names()),
                "params": robot.params.iter().map(|p| json!({
                    "name": p.name, "default": p.default, "min": p.min, "max": p.max, "description": p.description,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let mut text = serde_json::to_string_pretty(&json!({ "robots": robots })).unwrap_or_default();
    text.push('\n');
    text
}
