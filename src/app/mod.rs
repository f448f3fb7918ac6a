//! The interactive app (egui via eframe): pick a robot, move its joints, watch the Jacobian and
//! its singularities live, in a 3-D view drawn by `crate::render`.
//!
//! Rows are always shown as `[v; ω]`, linear first. The app never panics on input: a robot
//! that fails to load leaves the previous one in place and shows the reason.

mod viewport;

use eframe::egui;
use nalgebra::Vector3;

use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::{
    AnalysisOptions, DEFAULT_REPRESENTATION_TOLERANCE, Jacobian, JacobianKind, KinematicsError, ReferenceFrame,
    SingularityAnalysis,
};
use crate::render::scene::{MeshLibrary, SceneOptions, Show, build_scene};
use crate::robots::builtin::{BUILTINS, BuiltinRobot};
use crate::robots::{self, Robot, RobotError};
use viewport::{CameraControl, Viewport};

/// What the user is looking at: enough to restore the view.
#[derive(Debug, Clone, PartialEq)]
pub struct AppState {
    /// Built-in robot name, or a URDF path.
    pub robot: String,
    /// Built-in parameter values (in the robot's parameter order).
    pub params: Vec<f64>,
    /// Joint values.
    pub q: Vec<f64>,
    /// Joint rates for the twist arrows.
    pub qdot: Vec<f64>,
    /// The Jacobian shown.
    pub kind: JacobianKind,
    /// Axes of the geometric Jacobian.
    pub frame: ReferenceFrame,
    /// Reference point in tool coordinates (geometric and analytical kinds).
    pub point: [f64; 3],
    /// Overlays of the 3-D view.
    pub show: Show,
}

/// Resolved-rate motion: the tool follows a desired twist by `q̇ = J⁺ ξ` or damped least squares.
#[derive(Debug, Clone, PartialEq)]
pub struct RateControl {
    /// Integrating (the app repaints continuously only while this is on).
    pub running: bool,
    /// Desired tool twist `[v; ω]` (geometric: base axes, tool origin), m/s and rad/s.
    pub twist: [f64; 6],
    /// Damped least squares instead of the pseudo-inverse.
    pub damped: bool,
    /// The damping `λ`.
    pub damping: f64,
    /// Recent `|q̇|`, oldest first.
    pub history: std::collections::VecDeque<f64>,
    /// Set when a joint limit stopped a joint.
    pub limited: bool,
}

impl Default for RateControl {
    fn default() -> Self {
        Self {
            running: false,
            twist: [0.0; 6],
            damped: false,
            damping: 0.05,
            history: std::collections::VecDeque::new(),
            limited: false,
        }
    }
}

/// How many `|q̇|` samples the plot keeps.
const HISTORY: usize = 400;
/// The longest time step integrated in one frame (s); slower frames slow the motion down.
const MAX_STEP: f64 = 0.05;

/// The Jacobian Lab app.
pub struct JaclabApp {
    state: AppState,
    robot: Robot,
    /// A message about the last failed action (kept until the next success).
    error: Option<String>,
    urdf_path: String,
    library: MeshLibrary,
    viewport: Option<Viewport>,
    camera: CameraControl,
    hovered_column: Option<usize>,
    rate: RateControl,
}

fn builtin(name: &str) -> Option<&'static BuiltinRobot> {
    BUILTINS.iter().find(|r| r.name == name)
}

fn home_pose(name: &str, dofs: usize) -> Vec<f64> {
    builtin(name).and_then(|r| r.poses.first()).map_or(vec![0.0; dofs], |(_, q)| q.to_vec())
}

impl JaclabApp {
    /// The app at its start-up state (PUMA 560 at home), on eframe's GPU.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Result<Self, RobotError> {
        let mut app = Self::headless()?;
        if let Some(render_state) = cc.wgpu_render_state.as_ref() {
            app.viewport = Some(Viewport::new(render_state));
        }
        Ok(app)
    }

    /// The app without a GPU view (tests of the panels, or a GPU failure).
    pub fn headless() -> Result<Self, RobotError> {
        let name = "puma560";
        let robot = robots::load_robot(name, &[], None, None)?;
        let params = builtin(name).map(BuiltinRobot::defaults).unwrap_or_default();
        let q = home_pose(name, robot.chain.dof_count());
        let qdot = vec![0.0; robot.chain.dof_count()];
        Ok(Self {
            state: AppState {
                robot: name.to_owned(),
                params,
                q,
                qdot,
                kind: JacobianKind::Geometric,
                frame: ReferenceFrame::Base,
                point: [0.0; 3],
                show: Show { arm: true, axes: true, ellipsoids: true, ..Show::default() },
            },
            robot,
            error: None,
            urdf_path: String::new(),
            library: MeshLibrary::default(),
            viewport: None,
            camera: CameraControl::default(),
            hovered_column: None,
            rate: RateControl::default(),
        })
    }

    /// What is shown.
    pub fn state(&self) -> &AppState {
        &self.state
    }

    /// The resolved-rate controls.
    pub fn rate(&self) -> &RateControl {
        &self.rate
    }

    /// One resolved-rate step of `dt` seconds: integrates `q̇` (clamped to joint limits) and
    /// records `|q̇|`.
    pub fn rate_step(&mut self, dt: f64) -> Result<(), KinematicsError> {
        use crate::kinematics::resolved_rate::{RateSolver, resolved_rate_step};
        let solver = if self.rate.damped {
            RateSolver::DampedLeastSquares { damping: self.rate.damping }
        } else {
            RateSolver::PseudoInverse { tolerance: crate::kinematics::DEFAULT_RANK_TOLERANCE }
        };
        let desired = nalgebra::DVector::from_column_slice(&self.rate.twist);
        let (mut next, qd) =
            resolved_rate_step(&self.robot.chain, &self.state.q, &desired, crate::kinematics::RowSet::All, dt, solver)?;
        self.rate.limited = false;
        for (value, dof) in next.iter_mut().zip(self.robot.chain.dofs()) {
            if let Some(l) = dof.limits {
                let clamped = value.clamp(l.lower, l.upper);
                self.rate.limited |= clamped != *value;
                *value = clamped;
            }
        }
        self.state.q = next;
        self.rate.history.push_back(qd.norm());
        while self.rate.history.len() > HISTORY {
            self.rate.history.pop_front();
        }
        Ok(())
    }

    fn rate_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Move without inverse kinematics");
        ui.label("joint rates from a desired tool twist [v; ω] (base axes, tool origin)");
        ui.checkbox(&mut self.rate.running, "run");
        for (i, label) in TWIST_LABELS.iter().enumerate() {
            let range = if i < 3 { -0.2..=0.2 } else { -0.5..=0.5 };
            ui.add(egui::Slider::new(&mut self.rate.twist[i], range).text(*label));
        }
        ui.horizontal(|ui| {
            ui.radio_value(&mut self.rate.damped, false, "pseudo-inverse");
            ui.radio_value(&mut self.rate.damped, true, "damped least squares");
        });
        if self.rate.damped {
            ui.add(egui::Slider::new(&mut self.rate.damping, 0.001..=0.5).logarithmic(true).text("damping λ"));
        }
        ui.horizontal(|ui| {
            if ui.button("stop").clicked() {
                self.rate.running = false;
                self.rate.twist = [0.0; 6];
            }
            if ui.button("clear plot").clicked() {
                self.rate.history.clear();
            }
        });
        if self.rate.limited {
            ui.colored_label(ui.visuals().warn_fg_color, "a joint limit stopped a joint");
        }
        rate_plot(ui, &self.rate.history);
    }

    /// Switches robot (built-in name or URDF path); on failure the current robot stays and
    /// the reason is shown.
    pub fn load_robot(&mut self, spec: &str) {
        let params: Vec<(String, f64)> = Vec::new();
        match robots::load_robot(spec, &params, None, None) {
            Ok(robot) => {
                let dofs = robot.chain.dof_count();
                self.state.robot = spec.to_owned();
                self.state.params = builtin(spec).map(BuiltinRobot::defaults).unwrap_or_default();
                self.state.q = home_pose(spec, dofs);
                self.state.qdot = vec![0.0; dofs];
                self.robot = robot;
                self.error = None;
                self.camera = CameraControl::default();
            }
            Err(e) => self.error = Some(format!("could not load '{spec}': {e}")),
        }
    }

    fn rebuild_with_params(&mut self) {
        let Some(spec) = builtin(&self.state.robot) else { return };
        let overrides: Vec<(String, f64)> =
            spec.params.iter().zip(&self.state.params).map(|(p, v)| (p.name.to_owned(), *v)).collect();
        match spec.chain(&overrides) {
            Ok(chain) => {
                self.robot = Robot { chain, visuals: None };
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// The shown Jacobian, or why it does not exist here.
    pub fn jacobian(&self) -> Result<Jacobian, KinematicsError> {
        let reference = GeometricReference { frame: self.state.frame, point_in_tool: Vector3::from(self.state.point) };
        let reference = match self.state.kind {
            JacobianKind::Geometric => reference,
            JacobianKind::AnalyticalZyz | JacobianKind::AnalyticalRpy => {
                GeometricReference { frame: ReferenceFrame::Base, ..reference }
            }
            _ => GeometricReference::default(),
        };
        self.robot.chain.jacobian(self.state.kind, &self.state.q, &reference, DEFAULT_REPRESENTATION_TOLERANCE)
    }

    /// The singularity analysis of the current pose, over the robot's task rows (all six, or
    /// the linear ones for a planar arm).
    pub fn analysis(&self) -> Result<SingularityAnalysis, KinematicsError> {
        let rows = builtin(&self.state.robot).map_or(crate::kinematics::RowSet::All, |r| r.task_rows);
        self.robot.chain.analyze(&self.state.q, &AnalysisOptions { rows, ..Default::default() })
    }

    fn robot_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Robot");
        let mut chosen = self.state.robot.clone();
        egui::ComboBox::from_label("robot").selected_text(&chosen).show_ui(ui, |ui| {
            for r in BUILTINS {
                ui.selectable_value(&mut chosen, r.name.to_owned(), r.name).on_hover_text(r.description);
            }
        });
        if chosen != self.state.robot {
            self.load_robot(&chosen);
        }
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.urdf_path).hint_text("path/to/robot.urdf").desired_width(150.0),
            );
            if ui.button("Open URDF").clicked() && !self.urdf_path.trim().is_empty() {
                let path = self.urdf_path.trim().to_owned();
                self.load_robot(&path);
            }
        });
        if let Some(spec) = builtin(&self.state.robot) {
            let mut changed = false;
            for (p, value) in spec.params.iter().zip(self.state.params.iter_mut()) {
                let range = if p.min < 0.0 { -2.0..=2.0 } else { 0.0..=2.0 };
                changed |= ui.add(egui::Slider::new(value, range).text(p.name)).on_hover_text(p.description).changed();
            }
            if changed {
                self.rebuild_with_params();
            }
        }

        ui.separator();
        ui.heading("Joints (rad, m)");
        let dofs = self.robot.chain.dofs().to_vec();
        for (i, dof) in dofs.iter().enumerate() {
            let (lo, hi) = match dof.limits {
                Some(l) => (l.lower, l.upper),
                None => match dof.kind {
                    crate::kinematics::JointKind::Revolute => (-std::f64::consts::PI, std::f64::consts::PI),
                    crate::kinematics::JointKind::Prismatic => (-1.0, 1.0),
                },
            };
            if let Some(q) = self.state.q.get_mut(i) {
                ui.add(egui::Slider::new(q, lo..=hi).text(&dof.name).max_decimals(4));
            }
        }
        ui.horizontal_wrapped(|ui| {
            let poses = builtin(&self.state.robot).map(|r| r.poses).unwrap_or(&[]);
            if poses.is_empty() && ui.button("home").clicked() {
                self.state.q = vec![0.0; self.robot.chain.dof_count()];
            }
            for (name, q) in poses {
                if ui.button(*name).on_hover_text("named pose (singular unless 'home')").clicked() {
                    self.state.q = q.to_vec();
                }
            }
        });
        ui.collapsing("Joint rates dq/dt (twist arrows)", |ui| {
            for (i, name) in self.robot.chain.dof_names().iter().enumerate() {
                if let Some(v) = self.state.qdot.get_mut(i) {
                    ui.add(egui::Slider::new(v, -1.0..=1.0).text(format!("{name} rate")));
                }
            }
        });

        ui.separator();
        ui.heading("Overlays");
        let show = &mut self.state.show;
        ui.checkbox(&mut show.arm, "arm");
        ui.checkbox(&mut show.axes, "joint axes");
        ui.checkbox(&mut show.frames, "frames");
        ui.checkbox(&mut show.link_frames, "link frames");
        ui.checkbox(&mut show.screws, "screw axes");
        ui.checkbox(&mut show.ellipsoids, "velocity ellipsoids");
        ui.checkbox(&mut show.force_ellipsoid, "force ellipsoid");
        ui.checkbox(&mut show.twist, "twist arrows");
    }

    fn jacobian_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Jacobian");
        egui::ComboBox::from_label("kind").selected_text(self.state.kind.name()).show_ui(ui, |ui| {
            for kind in JacobianKind::ALL {
                ui.selectable_value(&mut self.state.kind, kind, kind.name());
            }
        });
        if self.state.kind == JacobianKind::Geometric {
            ui.horizontal(|ui| {
                ui.label("axes");
                ui.radio_value(&mut self.state.frame, ReferenceFrame::Base, "base");
                ui.radio_value(&mut self.state.frame, ReferenceFrame::Tool, "tool");
            });
        }
        ui.label(match self.state.kind {
            JacobianKind::AnalyticalZyz => "rows: rates of (x, y, z, φ, θ, ψ); R = Rz(φ)Ry(θ)Rz(ψ)",
            JacobianKind::AnalyticalRpy => "rows: rates of (x, y, z, roll, pitch, yaw); R = Rz(yaw)Ry(pitch)Rx(roll)",
            _ => "rows [v; ω], linear first",
        });
        self.hovered_column = None;
        match self.jacobian() {
            Ok(j) => {
                let names = self.robot.chain.dof_names();
                let labels = self.state.kind.row_labels();
                egui::Grid::new("jacobian").striped(true).show(ui, |ui| {
                    ui.label("");
                    for (c, name) in names.iter().enumerate() {
                        if ui.strong(name).hovered() {
                            self.hovered_column = Some(c);
                        }
                    }
                    ui.end_row();
                    for (r, label) in labels.iter().enumerate() {
                        ui.strong(*label);
                        for c in 0..j.ncols() {
                            // Display rounding only: |x| below half the last shown digit reads 0.
                            let value = if j[(r, c)].abs() < 5e-5 { 0.0 } else { j[(r, c)] };
                            if ui.monospace(format!("{value:+.4}")).hovered() {
                                self.hovered_column = Some(c);
                            }
                        }
                        ui.end_row();
                    }
                });
            }
            Err(e @ KinematicsError::RepresentationSingular { .. }) => {
                ui.colored_label(ui.visuals().warn_fg_color, format!("Euler-angle representation singularity: {e}"));
            }
            Err(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e.to_string());
            }
        }

        ui.separator();
        ui.heading("Singularities");
        match self.analysis() {
            Ok(a) => self.analysis_panel(ui, &a),
            Err(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e.to_string());
            }
        }
    }

    fn analysis_panel(&self, ui: &mut egui::Ui, a: &SingularityAnalysis) {
        let full = a.rows.labels().len().min(self.robot.chain.dof_count());
        ui.label(format!("rows analysed: {} [{}]", a.rows.name(), a.rows.labels().join(", ")));
        if a.singular {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!("Kinematic singularity: rank {} of {} (tolerance {:e})", a.rank, full, a.tolerance),
            );
        } else {
            ui.label(format!("rank {} of {}: regular", a.rank, full));
        }
        let largest = a.singular_values.first().copied().unwrap_or(1.0).max(f64::MIN_POSITIVE);
        for (i, s) in a.singular_values.iter().enumerate() {
            ui.horizontal(|ui| {
                ui.monospace(format!("σ{} {s:.4}", i + 1));
                ui.add(egui::ProgressBar::new((s / largest) as f32).desired_width(120.0));
            });
        }
        ui.label(format!("manipulability {:.4e}", a.manipulability));
        ui.label(if a.condition_number.is_finite() {
            format!("condition number {:.3}", a.condition_number)
        } else {
            "condition number infinite".to_owned()
        });
        for p in &a.patterns {
            let joints: Vec<&str> = p.joints.iter().map(|&j| self.robot.chain.joints()[j].name.as_str()).collect();
            ui.colored_label(ui.visuals().warn_fg_color, format!("pattern {}: {}", p.kind.name(), joints.join(", ")));
        }
        if let Some(w) = a.wrist {
            ui.label(format!("spherical wrist: det J₁₁ (arm) {:.3e}, det J₂₂ (wrist) {:.3e}", w.det_j11, w.det_j22));
        }
    }
}

/// Slider labels of the desired twist.
const TWIST_LABELS: [&str; 6] = ["vx (m/s)", "vy (m/s)", "vz (m/s)", "wx (rad/s)", "wy (rad/s)", "wz (rad/s)"];

/// A line plot of `|q̇|` over the last samples, with its peak written above it.
fn rate_plot(ui: &mut egui::Ui, history: &std::collections::VecDeque<f64>) {
    let peak = history.iter().copied().fold(0.0f64, f64::max);
    let last = history.back().copied().unwrap_or(0.0);
    ui.label(format!("|dq/dt| now {last:.3}, peak {peak:.3} (blows up near a singularity)"));
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.available_width().min(320.0), 90.0), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, ui.visuals().extreme_bg_color);
    if history.len() < 2 || peak <= 0.0 {
        return;
    }
    let n = (history.len() - 1) as f32;
    let points: Vec<egui::Pos2> = history
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let x = rect.left() + rect.width() * i as f32 / n;
            let y = rect.bottom() - rect.height() * (v / peak) as f32 * 0.95;
            egui::pos2(x, y)
        })
        .collect();
    painter.add(egui::Shape::line(points, egui::Stroke::new(1.5, ui.visuals().selection.bg_fill)));
}

impl eframe::App for JaclabApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if self.rate.running {
            let dt = f64::from(ui.input(|i| i.stable_dt)).min(MAX_STEP);
            if let Err(e) = self.rate_step(dt) {
                self.error = Some(e.to_string());
                self.rate.running = false;
            }
            ui.ctx().request_repaint();
        }
        egui::Panel::top("title").show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.heading("Jacobian Lab");
                ui.label(format!("{} · {} DOF", self.robot.chain.name(), self.robot.chain.dof_count()));
                if let Some(error) = &self.error {
                    ui.colored_label(ui.visuals().error_fg_color, error);
                }
            });
        });
        egui::Panel::left("robot").resizable(true).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| self.robot_panel(ui));
        });
        egui::Panel::right("jacobian").resizable(true).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                self.jacobian_panel(ui);
                ui.separator();
                self.rate_panel(ui);
            });
        });
        egui::CentralPanel::default().show(ui, |ui| {
            let analysis = self.analysis().ok();
            let options = SceneOptions {
                show: self.state.show,
                qdot: Some(self.state.qdot.clone()),
                highlight_joints: analysis
                    .map(|a| a.patterns.iter().flat_map(|p| p.joints.iter().copied()).collect())
                    .unwrap_or_default(),
                highlight_column: self.hovered_column,
                ..Default::default()
            };
            let scene = build_scene(&self.robot, &self.state.q, &options, &mut self.library);
            match (scene, self.viewport.as_mut(), frame.wgpu_render_state()) {
                (Ok(scene), Some(viewport), Some(render_state)) => {
                    viewport.show(ui, render_state, &scene, &self.library, &mut self.camera);
                }
                (Err(e), _, _) => {
                    ui.colored_label(ui.visuals().error_fg_color, e.to_string());
                }
                _ => {
                    ui.label("3-D view needs a GPU (wgpu) renderer");
                }
            }
        });
    }
}

/// Opens the native window; returns when it closes.
pub fn run_native() -> Result<(), eframe::Error> {
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default().with_inner_size([1280.0, 800.0]).with_title("Jacobian Lab"),
        ..Default::default()
    };
    eframe::run_native("Jacobian Lab", options, Box::new(|cc| Ok(Box::new(JaclabApp::new(cc)?))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_that_fails_to_load_keeps_the_previous_one() {
        let mut app = JaclabApp::headless().unwrap();
        let before = app.state().clone();
        app.load_robot("/no/such/robot.urdf");
        assert_eq!(app.state(), &before);
        assert!(app.error.as_deref().is_some_and(|e| e.contains("could not load")));
        app.load_robot("ur5");
        assert_eq!(app.state().robot, "ur5");
        assert_eq!(app.state().q.len(), 6);
        assert!(app.error.is_none());
    }

    #[test]
    fn shown_jacobian_equals_the_cli_numbers() {
        let app = JaclabApp::headless().unwrap();
        let j = app.jacobian().unwrap();
        let chain = crate::robots::builtin::find("puma560").unwrap().chain(&[]).unwrap();
        assert_eq!(j, chain.geometric_jacobian(&app.state().q).unwrap());
        assert_eq!(crate::kinematics::jacobian::TWIST_ROWS, app.state().kind.row_labels());
    }
}
