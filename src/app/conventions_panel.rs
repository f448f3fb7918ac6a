//! "What other tools call this": for the matrix shown, its names in Pinocchio, Robotics
//! Toolbox, Modern Robotics and MATLAB (with their row orders), and the exact maps between the
//! spatial, body and geometric Jacobians, checked on the live numbers.

use eframe::egui;

use super::JaclabApp;
use crate::kinematics::conventions::{kind_maps, other_names};

impl JaclabApp {
    pub(super) fn conventions_panel(&mut self, ui: &mut egui::Ui) {
        egui::CollapsingHeader::new("what other tools call this matrix").id_salt("conventions").show(ui, |ui| {
            let names = other_names(self.state.kind, &self.reference());
            if names.is_empty() {
                ui.label("no other tool has a name for the Jacobian of a point away from the tool origin");
            }
            for name in &names {
                let order = if name.rows == self.state.row_order {
                    format!("rows {} as shown", name.rows.symbol())
                } else {
                    format!("rows {}: switch the row order to compare", name.rows.symbol())
                };
                ui.label(format!("{}: {} ({order})", name.tool, name.call));
            }
            let chain = &self.robot.chain;
            let q = &self.state.q;
            let maps = (|| -> Result<_, crate::kinematics::KinematicsError> {
                let g = chain.base_from_tool(q)?;
                Ok(kind_maps(&g, &chain.spatial_jacobian(q)?, &chain.body_jacobian(q)?, &chain.geometric_jacobian(q)?))
            })();
            ui.label(egui::RichText::new("between the kinds, at this pose (g = base_from_tool = (R, p)):").small());
            match maps {
                Ok(maps) => {
                    for m in maps {
                        ui.monospace(format!("{}   max residual {:.1e}", m.formula, m.residual));
                    }
                    ui.monospace("Jₐ = diag(I, B(α)⁻¹) J   (analytical kinds)");
                    ui.monospace("J at the point r: v ↦ v + ω × r   (the reference point)");
                }
                Err(e) => {
                    ui.colored_label(ui.visuals().error_fg_color, e.to_string());
                }
            }
        });
    }
}
