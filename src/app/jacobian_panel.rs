//! The Jacobian panel: the kind shown, construction mode, the matrix (rows `[v; ω]` or, when
//! switched, `[ω; v]`; joint columns; hovering a column lights its joint in 3-D, a tap or click
//! keeps it lit until the next tap), the finite-difference columns beside it, the reference
//! point, and what other tools call the matrix.

use eframe::egui;

use egui::accesskit::Role;

use super::access::table::{cell, in_row, table_row};

use super::access::name as name_node;
use super::{JaclabApp, cell_text};
use crate::kinematics::conventions::RowOrder;
use crate::kinematics::{JacobianKind, KinematicsError, ReferenceFrame};

impl JaclabApp {
    pub(super) fn jacobian_panel(&mut self, ui: &mut egui::Ui) {
        super::access::heading(ui, "Jacobian", 2);
        let before = self.state.kind;
        egui::ComboBox::from_label("kind").selected_text(self.state.kind.name()).show_ui(ui, |ui| {
            for kind in JacobianKind::ALL {
                ui.selectable_value(&mut self.state.kind, kind, kind.name());
            }
        });
        if before != self.state.kind && self.state.build_step.is_some() {
            self.set_build_step(self.state.build_step);
        }
        if self.state.kind == JacobianKind::Geometric {
            ui.horizontal(|ui| {
                ui.label("axes");
                ui.radio_value(&mut self.state.frame, ReferenceFrame::Base, "base");
                ui.radio_value(&mut self.state.frame, ReferenceFrame::Tool, "tool");
            });
        }
        if matches!(
            self.state.kind,
            JacobianKind::Geometric | JacobianKind::AnalyticalZyz | JacobianKind::AnalyticalRpy
        ) || self.state.show.point_velocity
        {
            ui.horizontal_wrapped(|ui| {
                ui.label("point on the tool (m, tool frame)").on_hover_text(
                    "the reference point of the geometric and analytical Jacobians, and the point whose velocity \
                     v_p = v + ω × r the point-velocity overlay draws",
                );
                for (axis, value) in ["x", "y", "z"].iter().zip(self.state.point.iter_mut()) {
                    ui.add(egui::DragValue::new(value).speed(0.005).max_decimals(4).prefix(format!("{axis} ")));
                }
            });
        }
        ui.horizontal(|ui| {
            ui.label("rows");
            ui.radio_value(&mut self.state.row_order, RowOrder::LinearFirst, "[v; ω]")
                .on_hover_text("linear first: ours, the note's, Pinocchio's, Robotics Toolbox's");
            ui.radio_value(&mut self.state.row_order, RowOrder::AngularFirst, "[ω; v]")
                .on_hover_text("angular first: Modern Robotics, MATLAB (display and exports)");
        });
        ui.label(self.rows_caption());
        ui.checkbox(&mut self.compare, "side by side: spatial, body and geometric, with Ad(g)");
        self.construction_panel(ui);
        self.matrix_view(ui);
        self.conventions_panel(ui);
    }

    /// What the rows of the matrix shown are, in the order shown.
    pub(super) fn rows_caption(&self) -> &'static str {
        match (self.shown_kind(), self.state.row_order) {
            (JacobianKind::AnalyticalZyz, RowOrder::LinearFirst) => {
                "rows: rates of (x, y, z, φ, θ, ψ); R = Rz(φ)Ry(θ)Rz(ψ)"
            }
            (JacobianKind::AnalyticalZyz, RowOrder::AngularFirst) => {
                "rows: rates of (φ, θ, ψ, x, y, z); R = Rz(φ)Ry(θ)Rz(ψ)"
            }
            (JacobianKind::AnalyticalRpy, RowOrder::LinearFirst) => {
                "rows: rates of (x, y, z, roll, pitch, yaw); R = Rz(yaw)Ry(pitch)Rx(roll)"
            }
            (JacobianKind::AnalyticalRpy, RowOrder::AngularFirst) => {
                "rows: rates of (roll, pitch, yaw, x, y, z); R = Rz(yaw)Ry(pitch)Rx(roll)"
            }
            (kind, order) if kind != self.state.kind => match order {
                RowOrder::LinearFirst => "rows [v; ω]: the geometric columns so far; the last step turns ω into α̇",
                RowOrder::AngularFirst => "rows [ω; v]: the geometric columns so far; the last step turns ω into α̇",
            },
            (_, RowOrder::LinearFirst) => "rows [v; ω], linear first",
            (_, RowOrder::AngularFirst) => "rows [ω; v], angular first (as Modern Robotics writes them)",
        }
    }

    /// The matrix shown (construction mode: the columns built so far), with the
    /// finite-difference columns beside each column when that overlay is on.
    pub(super) fn matrix_view(&mut self, ui: &mut egui::Ui) {
        self.hovered_column = None;
        if self.lit_column.is_some_and(|c| c >= self.robot.chain.dof_count()) {
            self.lit_column = None;
        }
        let fd_on = self.state.show.finite_differences;
        if fd_on {
            ui.add(
                egui::Slider::new(&mut self.fd_epsilon, 1e-8..=1e-2).logarithmic(true).text("finite-difference step ε"),
            );
        }
        match self.shown_matrix() {
            Ok((j, filled)) => {
                let order = self.state.row_order;
                let j = order.apply(&j);
                let fd = if fd_on {
                    match self.robot.chain.finite_difference_jacobian(
                        self.shown_kind(),
                        &self.state.q,
                        &self.reference(),
                        self.fd_epsilon,
                    ) {
                        Ok(fd) => Some(order.apply(&fd)),
                        Err(e) => {
                            ui.colored_label(ui.visuals().error_fg_color, e.to_string());
                            None
                        }
                    }
                } else {
                    None
                };
                let names = self.robot.chain.dof_names();
                let labels = order.labels(self.shown_kind());
                let mut tapped = None;
                let mut picked_entry: Option<(usize, usize)> = None;
                let (lit, mut hovered) = (self.lit_column, None);
                let first = match order {
                    RowOrder::LinearFirst => "linear",
                    RowOrder::AngularFirst => "angular",
                };
                let caption = format!("Jacobian matrix, {first} rows first, a column per joint");
                let grid = |ui: &mut egui::Ui| {
                    // For a screen reader a table: a row node per matrix row, with a row header
                    // (vx … ωz, in the order shown) and a cell per entry; the joints are the
                    // column headers (each one lights its joint, by Enter as by a click).
                    let table = egui::UiBuilder::new().accessibility_role(Role::Table).accessibility_label(caption);
                    ui.scope_builder(table, |ui| {
                        egui::Grid::new("jacobian").striped(true).show(ui, |ui| {
                            let header = table_row(ui, "columns");
                            in_row(ui, header, |ui| cell(&ui.label(""), Role::Cell));
                            for (c, name) in names.iter().enumerate() {
                                let text = egui::RichText::new(name).strong();
                                let text = if lit == Some(c) { text.underline() } else { text };
                                let response =
                                    in_row(ui, header, |ui| ui.add(egui::Label::new(text).sense(egui::Sense::click())));
                                cell(&response, Role::ColumnHeader);
                                if response.hovered() || response.has_focus() {
                                    hovered = Some(c);
                                }
                                if response.clicked() {
                                    tapped = Some(c);
                                }
                                if fd.is_some() {
                                    let fd_header =
                                        in_row(ui, header, |ui| ui.label(egui::RichText::new("FD").small()));
                                    cell(&fd_header, Role::ColumnHeader);
                                    let _ = name_node(fd_header, &format!("{name}, finite differences"));
                                }
                            }
                            ui.end_row();
                            for (r, label) in labels.iter().enumerate() {
                                let row = table_row(ui, label);
                                cell(&in_row(ui, row, |ui| ui.strong(*label)), Role::RowHeader);
                                for c in 0..j.ncols() {
                                    let text = if filled[c] { cell_text(j[(r, c)]) } else { "·".to_owned() };
                                    let entry = egui::Label::new(egui::RichText::new(text).monospace())
                                        .sense(egui::Sense::click());
                                    let response = in_row(ui, row, |ui| ui.add(entry));
                                    cell(&response, Role::Cell);
                                    if !filled[c] {
                                        let _ = name_node(response.clone(), "not built yet");
                                    }
                                    if response.hovered() {
                                        hovered = Some(c);
                                    }
                                    if response.clicked() {
                                        tapped = Some(c);
                                        // The lesson editor's entry question points at a cell.
                                        let row_in_vw = match order {
                                            RowOrder::LinearFirst => r,
                                            RowOrder::AngularFirst => (r + 3) % 6,
                                        };
                                        picked_entry = Some((row_in_vw + 1, c + 1));
                                    }
                                    if let Some(fd) = &fd {
                                        let text = egui::RichText::new(cell_text(fd[(r, c)])).monospace().weak();
                                        cell(&in_row(ui, row, |ui| ui.label(text)), Role::Cell);
                                    }
                                }
                                ui.end_row();
                            }
                            if let Some(fd) = &fd {
                                let row = table_row(ui, "max |J − FD|");
                                cell(&in_row(ui, row, |ui| ui.label("max |J − FD|")), Role::RowHeader);
                                for (c, built) in filled.iter().enumerate() {
                                    let worst = (j.column(c) - fd.column(c)).abs().max();
                                    let text = if *built { format!("{worst:.1e}") } else { "·".to_owned() };
                                    cell(
                                        &in_row(ui, row, |ui| ui.label(egui::RichText::new(text).monospace().small())),
                                        Role::Cell,
                                    );
                                    cell(&in_row(ui, row, |ui| ui.label("")), Role::Cell);
                                }
                                ui.end_row();
                            }
                        });
                    });
                };
                if self.touch_layout() || fd.is_some() {
                    // Sideways scrolling when the columns do not fit (7 joints on a phone, or
                    // the finite-difference columns); on a desktop the panel widens otherwise.
                    egui::ScrollArea::horizontal().id_salt("matrix").show(ui, grid);
                } else {
                    grid(ui);
                }
                self.hovered_column = hovered;
                if let Some(c) = tapped {
                    self.lit_column = if self.lit_column == Some(c) { None } else { Some(c) };
                }
                if let Some(entry) = picked_entry {
                    self.point_at_entry(entry);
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
        ui.checkbox(&mut self.state.show.finite_differences, "the Jacobian is a derivative: finite differences")
            .on_hover_text("central differences of forward kinematics beside each column, and their difference");
    }

    /// The largest difference between the shown matrix and its finite differences (the
    /// check the `finite-differences` view shows), or `None` when that view is off.
    pub fn finite_difference_gap(&self) -> Option<f64> {
        if !self.state.show.finite_differences {
            return None;
        }
        let (j, filled) = self.shown_matrix().ok()?;
        let fd = self
            .robot
            .chain
            .finite_difference_jacobian(self.shown_kind(), &self.state.q, &self.reference(), self.fd_epsilon)
            .ok()?;
        let gaps = filled
            .iter()
            .enumerate()
            .filter(|(_, built)| **built)
            .map(|(c, _)| (j.column(c) - fd.column(c)).abs().max());
        Some(gaps.fold(0.0, f64::max))
    }
}
