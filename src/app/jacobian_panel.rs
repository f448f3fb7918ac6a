//! The Jacobian panel: the kind shown, the matrix (rows `[v; ω]`, joint columns; hovering a
//! column lights its joint in 3-D, a tap or click keeps it lit until the next tap).

use eframe::egui;

use super::{JaclabApp, cell_text};
use crate::kinematics::{JacobianKind, KinematicsError, ReferenceFrame};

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
        if self.lit_column.is_some_and(|c| c >= self.robot.chain.dof_count()) {
            self.lit_column = None;
        }
        match self.jacobian() {
            Ok(j) => {
                let names = self.robot.chain.dof_names();
                let labels = self.state.kind.row_labels();
                let mut tapped = None;
                let (lit, mut hovered) = (self.lit_column, None);
                let mut grid = |ui: &mut egui::Ui| {
                    egui::Grid::new("jacobian").striped(true).show(ui, |ui| {
                        ui.label("");
                        for (c, name) in names.iter().enumerate() {
                            let text = egui::RichText::new(name).strong();
                            let text = if lit == Some(c) { text.underline() } else { text };
                            let response = ui.add(egui::Label::new(text).sense(egui::Sense::click()));
                            if response.hovered() {
                                hovered = Some(c);
                            }
                            if response.clicked() {
                                tapped = Some(c);
                            }
                        }
                        ui.end_row();
                        for (r, label) in labels.iter().enumerate() {
                            ui.strong(*label);
                            for c in 0..j.ncols() {
                                let cell = egui::Label::new(egui::RichText::new(cell_text(j[(r, c)])).monospace())
                                    .sense(egui::Sense::click());
                                let response = ui.add(cell);
                                if response.hovered() {
                                    hovered = Some(c);
                                }
                                if response.clicked() {
                                    tapped = Some(c);
                                }
                            }
                            ui.end_row();
                        }
                    });
                };
                if self.touch_layout() {
                    // Sideways scrolling when the columns do not fit (7 joints on a phone); on
                    // a desktop the column widens to the matrix instead.
                    egui::ScrollArea::horizontal().id_salt("matrix").show(ui, grid);
                } else {
                    grid(ui);
                }
                self.hovered_column = hovered;
                if let Some(c) = tapped {
                    self.lit_column = if self.lit_column == Some(c) { None } else { Some(c) };
                }
                ui.label(egui::RichText::new("tap or hover a column: its joint glows in the view").small());
            }
            Err(e @ KinematicsError::RepresentationSingular { .. }) => {
                ui.colored_label(ui.visuals().warn_fg_color, format!("Euler-angle representation singularity: {e}"));
            }
            Err(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e.to_string());
            }
        }
    }
}
