//! The interactive app (egui via eframe): pick a robot, move its joints, watch the Jacobian and
//! its singularities live, in a 3-D view drawn by `crate::render`.
//!
//! Rows are always shown as `[v; ω]`, linear first. The app never panics on input: a robot
//! that fails to load leaves the previous one in place and shows the reason.

mod compare;
mod export;
mod open;
mod rate;
mod viewport;
#[cfg(target_arch = "wasm32")]
pub mod web;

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
pub use export::{ExportFile, TextExport};
pub use rate::RateControl;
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

impl AppState {
    /// The state as a URL fragment (without `#`): `robot=puma560&q=0.1,0.2,…&kind=geometric&…`.
    /// Numbers are written in shortest round-trip form, so restoring gives the same pose.
    pub fn to_hash(&self) -> String {
        let list = |v: &[f64]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",");
        let mut parts = vec![format!("robot={}", encode(&self.robot)), format!("q={}", list(&self.q))];
        if !self.params.is_empty() {
            parts.push(format!("params={}", list(&self.params)));
        }
        parts.push(format!("kind={}", self.kind.name()));
        if self.frame == ReferenceFrame::Tool {
            parts.push("frame=tool".to_owned());
        }
        if self.point != [0.0; 3] {
            parts.push(format!("point={}", list(&self.point)));
        }
        parts.push(format!("show={}", self.show.names().join(",")));
        parts.join("&")
    }
}

/// Percent-encodes what a fragment value must not contain.
fn encode(text: &str) -> String {
    let mut out = String::new();
    for b in text.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'/' | b'~' => out.push(b as char),
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

fn decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && i + 2 < bytes.len()
            && let Some(hex) = text.get(i + 1..i + 3)
            && let Ok(b) = u8::from_str_radix(hex, 16)
        {
            out.push(b);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The Jacobian Lab app.
pub struct JaclabApp {
    state: AppState,
    robot: Robot,
    /// A message about the last failed action (kept until the next success).
    error: Option<String>,
    /// A message about the last successful export or copy.
    notice: Option<String>,
    /// Folder that native exports are written into.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    export_dir: String,
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    urdf_path: String,
    library: MeshLibrary,
    viewport: Option<Viewport>,
    camera: CameraControl,
    hovered_column: Option<usize>,
    /// The side-by-side window of Jˢ, Jᵇ and J is open.
    compare: bool,
    rate: RateControl,
    /// The GPU backend drawing the view (`webgpu`, `webgl2`, `vulkan`, …), or `none`.
    backend: String,
    /// The fragment last written to the URL (web).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    last_hash: String,
    /// Whether a frame with the robot has been drawn (web: `data-status="ready"`).
    drawn: bool,
    /// The egui context, to repaint after a change from outside (`window.jaclab.set`).
    ctx: Option<egui::Context>,
}

fn builtin(name: &str) -> Option<&'static BuiltinRobot> {
    BUILTINS.iter().find(|r| r.name == name)
}

impl JaclabApp {
    /// The app at its start-up state (PUMA 560 at home), on eframe's GPU.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Result<Self, RobotError> {
        Self::with_samples(cc, viewport::ON_SCREEN_SAMPLES)
    }

    /// [`JaclabApp::new`] with the 3-D view drawn at `samples` (1 or 4) per pixel; screen
    /// snapshots use 1, so they are deterministic.
    pub fn with_samples(cc: &eframe::CreationContext<'_>, samples: u32) -> Result<Self, RobotError> {
        let mut app = Self::headless()?;
        app.ctx = Some(cc.egui_ctx.clone());
        if let Some(render_state) = cc.wgpu_render_state.as_ref() {
            app.viewport = Some(Viewport::new(render_state, samples));
            app.backend = match render_state.adapter.get_info().backend {
                crate::render::wgpu::Backend::BrowserWebGpu => "webgpu".to_owned(),
                crate::render::wgpu::Backend::Gl if cfg!(target_arch = "wasm32") => "webgl2".to_owned(),
                other => format!("{other:?}").to_lowercase(),
            };
        }
        Ok(app)
    }

    /// The app without a GPU view (tests of the panels, or a GPU failure).
    pub fn headless() -> Result<Self, RobotError> {
        let name = "puma560";
        let robot = robots::load_robot(name, &robots::LoadOptions::default())?;
        let params = builtin(name).map(BuiltinRobot::defaults).unwrap_or_default();
        let q = open::home_pose(name, &robot);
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
            notice: None,
            export_dir: ".".to_owned(),
            urdf_path: String::new(),
            library: MeshLibrary::default(),
            viewport: None,
            camera: CameraControl::default(),
            hovered_column: None,
            compare: false,
            rate: RateControl::default(),
            backend: "none".to_owned(),
            last_hash: String::new(),
            drawn: false,
            ctx: None,
        })
    }

    /// Where the resolved-rate target ball was drawn in the last frame (egui points).
    pub fn target_on_screen(&self) -> Option<egui::Pos2> {
        self.viewport.as_ref().and_then(|v| v.target_on_screen)
    }

    /// The folder native exports are written into.
    pub fn set_export_dir(&mut self, dir: &str) {
        self.export_dir = dir.to_owned();
    }

    /// What is shown.
    pub fn state(&self) -> &AppState {
        &self.state
    }

    /// What is shown, as the JSON object of `window.jaclab.state()`: `robot`, `q`, `kind`,
    /// `rows`, `jacobian` (rows of n numbers), `singular_values`, `manipulability`, `singular`,
    /// `backend`, plus `analysis_rows` (the rows the singularity read-outs use) and
    /// `missing_meshes` (mesh URIs of the URDF that were not found).
    pub fn state_json(&self) -> String {
        let jacobian = self.jacobian().ok().map(|j| {
            (0..j.nrows()).map(|r| (0..j.ncols()).map(|c| j[(r, c)]).collect::<Vec<f64>>()).collect::<Vec<_>>()
        });
        let analysis = self.analysis().ok();
        let value = serde_json::json!({
            "robot": self.state.robot,
            "q": self.state.q,
            "kind": self.state.kind.name(),
            "rows": self.state.kind.row_labels(),
            "jacobian": jacobian,
            "singular_values": analysis.as_ref().map(|a| a.singular_values.clone()),
            "manipulability": analysis.as_ref().map(|a| a.manipulability),
            "singular": analysis.as_ref().map(|a| a.singular),
            "analysis_rows": analysis.as_ref().map(|a| a.rows.name()),
            "missing_meshes": self.robot.visuals.as_ref().map_or(&[][..], |v| v.missing_meshes.as_slice()),
            "backend": self.backend,
        });
        value.to_string()
    }

    /// `window.jaclab.set(…)`: applies `robot`, then `q`, then `kind` from a JSON object.
    pub fn set_json(&mut self, json: &str) -> Result<(), String> {
        let value: serde_json::Value = serde_json::from_str(json).map_err(|e| format!("not JSON: {e}"))?;
        if let Some(robot) = value.get("robot").and_then(|v| v.as_str())
            && robot != self.state.robot
        {
            self.load_robot(robot);
            if let Some(error) = &self.error {
                return Err(error.clone());
            }
        }
        if let Some(q) = value.get("q") {
            let q: Vec<f64> = serde_json::from_value(q.clone()).map_err(|e| format!("q: {e}"))?;
            self.robot.chain.check_q(&q).map_err(|e| e.to_string())?;
            self.state.q = q;
        }
        if let Some(kind) = value.get("kind").and_then(|v| v.as_str()) {
            self.state.kind = JacobianKind::from_name(kind).ok_or_else(|| format!("unknown kind '{kind}'"))?;
        }
        if let Some(ctx) = &self.ctx {
            ctx.request_repaint();
        }
        #[cfg(target_arch = "wasm32")]
        {
            self.last_hash = self.state.to_hash();
            web::write_hash(&self.last_hash);
        }
        Ok(())
    }

    /// Applies a URL fragment written by [`AppState::to_hash`] (or typed by hand). Unknown keys
    /// are ignored; a bad value leaves that part of the state as it was and is reported.
    pub fn apply_hash(&mut self, hash: &str) {
        let hash = hash.trim_start_matches('#');
        let mut fields: Vec<(String, String)> = Vec::new();
        for pair in hash.split('&').filter(|p| !p.is_empty()) {
            let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
            fields.push((key.to_owned(), decode(value)));
        }
        let get = |key: &str| fields.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone());
        let numbers = |text: &str| -> Result<Vec<f64>, String> {
            text.split(',')
                .filter(|t| !t.is_empty())
                .map(|t| crate::units::parse_number("q", t).map_err(|e| e.to_string()))
                .collect()
        };
        let mut problems = Vec::new();
        if let Some(robot) = get("robot")
            && robot != self.state.robot
        {
            if let Some(name) = robot.strip_prefix(open::UPLOAD_PREFIX) {
                self.error =
                    Some(format!("the link shows '{name}', which was opened from files: open its files again"));
                return;
            }
            self.load_robot(&robot);
        }
        if let Some(params) = get("params") {
            match numbers(&params) {
                Ok(v) if v.len() == self.state.params.len() => {
                    self.state.params = v;
                    self.rebuild_with_params();
                }
                _ => problems.push("params"),
            }
        }
        if let Some(q) = get("q") {
            match numbers(&q) {
                Ok(v) if self.robot.chain.check_q(&v).is_ok() => self.state.q = v,
                _ => problems.push("q"),
            }
        }
        if let Some(kind) = get("kind") {
            match JacobianKind::from_name(&kind) {
                Some(k) => self.state.kind = k,
                None => problems.push("kind"),
            }
        }
        if let Some(frame) = get("frame") {
            self.state.frame = if frame == "tool" { ReferenceFrame::Tool } else { ReferenceFrame::Base };
        }
        if let Some(point) = get("point") {
            match numbers(&point) {
                Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => self.state.point = [v[0], v[1], v[2]],
                _ => problems.push("point"),
            }
        }
        if let Some(show) = get("show") {
            match Show::parse(&show) {
                Ok(s) => self.state.show = s,
                Err(_) => problems.push("show"),
            }
        }
        if !problems.is_empty() {
            self.error = Some(format!("ignored bad link values: {}", problems.join(", ")));
        }
    }

    /// Switches robot (built-in name or URDF path); on failure the current robot stays and
    /// the reason is shown.
    pub fn load_robot(&mut self, spec: &str) {
        match robots::load_robot(spec, &robots::LoadOptions::default()) {
            Ok(robot) => self.adopt(spec.to_owned(), robot),
            Err(e) => self.error = Some(format!("could not load '{spec}': {e}")),
        }
    }

    fn rebuild_with_params(&mut self) {
        let Some(spec) = builtin(&self.state.robot) else { return };
        let overrides: Vec<(String, f64)> =
            spec.params.iter().zip(&self.state.params).map(|(p, v)| (p.name.to_owned(), *v)).collect();
        match spec.chain(&overrides) {
            Ok(chain) => {
                self.robot = Robot::new(chain);
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Frame and reference point of the shown kind (the geometric kind's choice; base axes for
    /// the analytical kinds; the defaults for the spatial and body kinds, which fix their own).
    pub fn reference(&self) -> GeometricReference {
        let reference = GeometricReference { frame: self.state.frame, point_in_tool: Vector3::from(self.state.point) };
        match self.state.kind {
            JacobianKind::Geometric => reference,
            JacobianKind::AnalyticalZyz | JacobianKind::AnalyticalRpy => {
                GeometricReference { frame: ReferenceFrame::Base, ..reference }
            }
            _ => GeometricReference::default(),
        }
    }

    /// The shown Jacobian, or why it does not exist here.
    pub fn jacobian(&self) -> Result<Jacobian, KinematicsError> {
        self.robot.chain.jacobian(self.state.kind, &self.state.q, &self.reference(), DEFAULT_REPRESENTATION_TOLERANCE)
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
        self.open_controls(ui);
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
                self.state.q = open::start_pose(&self.robot);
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
        ui.checkbox(&mut self.compare, "side by side: spatial, body and geometric, with Ad(g)");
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
                            if ui.monospace(cell_text(j[(r, c)])).hovered() {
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

impl eframe::App for JaclabApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        #[cfg(target_arch = "wasm32")]
        if !self.drawn {
            web::mark("jaclab:first-ui");
        }
        self.poll_png(frame);
        #[cfg(not(target_arch = "wasm32"))]
        self.open_dropped(ui.ctx());
        if self.rate_active() {
            let dt = f64::from(ui.input(|i| i.stable_dt)).min(rate::MAX_STEP);
            if let Err(e) = self.rate_step(dt) {
                self.error = Some(e.to_string());
                self.rate.running = false;
                // Target mode waits for the target to move instead of retrying every frame.
                self.rate.stalled_at = self.rate.target;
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
                ui.separator();
                self.export_panel(ui);
            });
        });
        self.compare_window(ui.ctx());
        egui::CentralPanel::default().show(ui, |ui| {
            let analysis = self.analysis().ok();
            let options = SceneOptions {
                show: self.state.show,
                qdot: Some(self.state.qdot.clone()),
                highlight_joints: analysis
                    .map(|a| a.patterns.iter().flat_map(|p| p.joints.iter().copied()).collect())
                    .unwrap_or_default(),
                highlight_column: self.hovered_column,
                target: self.rate.target,
                ..Default::default()
            };
            let scene = build_scene(&self.robot, &self.state.q, &options, &mut self.library);
            #[cfg(target_arch = "wasm32")]
            if !self.drawn {
                web::mark("jaclab:scene-built");
            }
            match (scene, self.viewport.as_mut(), frame.wgpu_render_state()) {
                (Ok(scene), Some(viewport), Some(render_state)) => {
                    viewport.show(ui, render_state, &scene, &self.library, &mut self.camera, self.rate.target.as_mut());
                    self.drawn = true;
                }
                (Err(e), _, _) => {
                    ui.colored_label(ui.visuals().error_fg_color, e.to_string());
                }
                _ => {
                    ui.label("3-D view needs a GPU (wgpu) renderer");
                }
            }
        });
        #[cfg(target_arch = "wasm32")]
        {
            let hash = self.state.to_hash();
            if hash != self.last_hash {
                web::write_hash(&hash);
                self.last_hash = hash;
            }
            if self.drawn {
                web::set_status("ready");
            }
            web::check_panics();
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}

/// A matrix entry as the app shows it: four decimals with a sign; display rounding only, so
/// |x| below half the last shown digit reads `+0.0000` rather than `-0.0000`.
fn cell_text(x: f64) -> String {
    let value = if x.abs() < 5e-5 { 0.0 } else { x };
    format!("{value:+.4}")
}

/// Opens the native window; returns when it closes.
#[cfg(not(target_arch = "wasm32"))]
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
    fn the_url_fragment_round_trips_the_state() {
        let mut app = JaclabApp::headless().unwrap();
        app.apply_hash("#robot=ur5&q=0.1,-1.2,pi/4,0.3,0.5,0.6&kind=body&show=arm,screws");
        assert!(app.error.is_none(), "{:?}", app.error);
        assert_eq!(app.state().robot, "ur5");
        assert_eq!(app.state().q, vec![0.1, -1.2, std::f64::consts::FRAC_PI_4, 0.3, 0.5, 0.6]);
        assert_eq!(app.state().kind, JacobianKind::Body);
        assert!(app.state().show.screws && app.state().show.arm && !app.state().show.axes);
        let hash = app.state().to_hash();
        let mut other = JaclabApp::headless().unwrap();
        other.apply_hash(&hash);
        assert_eq!(other.state(), app.state());
        // Bad values are reported and leave the rest alone.
        other.apply_hash("q=1,2&kind=sideways");
        assert_eq!(other.state().q, app.state().q);
        assert!(other.error.as_deref().is_some_and(|e| e.contains("q") && e.contains("kind")));
        assert_eq!(encode("a b&c"), "a%20b%26c");
        assert_eq!(decode("a%20b%26c"), "a b&c");
    }

    #[test]
    fn state_json_and_set_json() {
        let mut app = JaclabApp::headless().unwrap();
        app.set_json(r#"{"robot": "ur5", "q": [0.1, -1.0, 0.0, -0.8, 1.1, 0.4], "kind": "spatial"}"#).unwrap();
        let v: serde_json::Value = serde_json::from_str(&app.state_json()).unwrap();
        assert_eq!(v["robot"], "ur5");
        assert_eq!(v["kind"], "spatial");
        assert_eq!(v["rows"], serde_json::json!(["vx", "vy", "vz", "wx", "wy", "wz"]));
        assert_eq!(v["singular"], true, "UR5 with q3 = 0 is at its elbow singularity");
        let chain = crate::robots::builtin::find("ur5").unwrap().chain(&[]).unwrap();
        let j = chain.spatial_jacobian(&[0.1, -1.0, 0.0, -0.8, 1.1, 0.4]).unwrap();
        assert_eq!(v["jacobian"][2][4].as_f64().unwrap(), j[(2, 4)]);
        assert!(app.set_json(r#"{"q": [1, 2]}"#).is_err());
        assert!(app.set_json(r#"{"kind": "sideways"}"#).is_err());
        assert!(app.set_json(r#"{"robot": "ur6"}"#).is_err());
        assert_eq!(app.state().robot, "ur5");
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
