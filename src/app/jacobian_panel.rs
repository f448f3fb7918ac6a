//! The Jacobian panel: the kind shown, the matrix (rows `[v; ω]`, joint columns; hovering or
//! tapping a column lights its joint in 3-D) and the singularity read-outs.

use eframe::egui;

use super::{JaclabApp, cell_text};
use crate::kinematics::{JacobianKind, KinematicsError, ReferenceFrame, SingularityAnalysis};

impl JaclabApp {
    pub(super) fn jacobian_panel(&mut self, ui: &mut egui::Ui) {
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
