//! The side-by-side view: the spatial Jˢ, the body Jᵇ and the geometric J (base axes, tool
//! origin) of the same pose, with the two relations that tie them and how exactly they hold
//! here: `Jˢ = Ad(g) Jᵇ` and `J = [I −[p]×; 0 I] Jˢ` (moving the reference point from the base
//! origin to the tool origin `p`).

use eframe::egui;
use nalgebra::Matrix6;

use super::JaclabApp;
use crate::kinematics::construction::twist_text;
use crate::kinematics::conventions::kind_maps;
use crate::kinematics::{Chain, Jacobian, KinematicsError, Transform};

/// The three Jacobians of one pose and the residuals of their relations.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Spatial Jˢ.
    pub spatial: Jacobian,
    /// Body Jᵇ.
    pub body: Jacobian,
    /// Geometric J (Spong), base axes, tool origin.
    pub geometric: Jacobian,
    /// `g = base_from_tool`.
    pub base_from_tool: Transform,
    /// `Ad(g)`.
    pub adjoint: Matrix6<f64>,
    /// `max |Jˢ − Ad(g) Jᵇ|`.
    pub adjoint_residual: f64,
    /// `max |J − [I −[p]×; 0 I] Jˢ|`.
    pub shift_residual: f64,
}

impl Comparison {
    /// Computes all three Jacobians independently (PoE for Jˢ and Jᵇ, Spong's cross products
    /// for J), so the residuals test the identities rather than restate them.
    pub fn new(chain: &Chain, q: &[f64]) -> Result<Self, KinematicsError> {
        let spatial = chain.spatial_jacobian(q)?;
        let body = chain.body_jacobian(q)?;
        let geometric = chain.geometric_jacobian(q)?;
        let base_from_tool = chain.base_from_tool(q)?;
        // [Jˢ = Ad(g) Jᵇ, J = diag(R, R) Jᵇ, J = [I −[p]×; 0 I] Jˢ]
        let maps = kind_maps(&base_from_tool, &spatial, &body, &geometric);
        let (adjoint, adjoint_residual, shift_residual) = (maps[0].matrix, maps[0].residual, maps[2].residual);
        Ok(Self { spatial, body, geometric, base_from_tool, adjoint, adjoint_residual, shift_residual })
    }
}

/// Text with raised pieces (`true`): `Jˢ` is `[("J", false), ("s", true)]`. The default fonts
/// lack the superscript letters, so they are drawn as raised text, no smaller than the least
/// text size of the layouts.
pub(super) fn math(ui: &egui::Ui, pieces: &[(&str, bool)]) -> egui::text::LayoutJob {
    let color = ui.visuals().strong_text_color();
    let size = egui::TextStyle::Body.resolve(ui.style()).size;
    let mut job = egui::text::LayoutJob::default();
    for (text, raised) in pieces {
        let (size, valign) = if *raised {
            ((size * 0.7).max(super::layout::MIN_TEXT), egui::Align::TOP)
        } else {
            (size, egui::Align::BOTTOM)
        };
        job.append(
            text,
            0.0,
            egui::TextFormat { font_id: egui::FontId::proportional(size), color, valign, ..Default::default() },
        );
    }
    job
}

/// `m` as a table (a screen reader reads it as one, captioned `caption`).
fn matrix_grid(ui: &mut egui::Ui, id: &str, caption: &str, m: &Jacobian, rows: &[&str], columns: &[String]) {
    super::access::table::matrix_table(ui, id, caption, (m.nrows(), m.ncols()), rows, columns, |r, c| {
        super::cell_text(m[(r, c)])
    });
}

impl JaclabApp {
    /// The side-by-side window (open while `self.compare` is on).
    pub(super) fn compare_window(&mut self, ctx: &egui::Context) {
        if !self.compare {
            return;
        }
        let mut open = self.compare;
        let comparison = Comparison::new(&self.robot.chain, &self.state.q);
        let names = self.robot.chain.dof_names();
        let rows = crate::kinematics::jacobian::TWIST_ROWS;
        // A matrix's width: its row labels, then per joint the wider of name and number.
        let matrix_width = 40.0 + names.iter().map(|n| (n.chars().count() as f32 * 6.5).max(60.0) + 8.0).sum::<f32>();
        let window = egui::Window::new("Jacobians side by side")
            // Moved by dragging anywhere, with no collapse: egui's title-bar widget for either is
            // a button without a name for a screen reader (axe-core's aria-command-name).
            .collapsible(false)
            .drag_area(egui::WindowDrag::Anywhere)
            .open(&mut open)
            .default_width((3.0 * (matrix_width + 16.0)).min(ctx.content_rect().width() * 0.95))
            .default_height(ctx.content_rect().height() * 0.8)
            .max_height(ctx.content_rect().height() * 0.9)
            .max_width(ctx.content_rect().width() * 0.95)
            .scroll([true, true]);
        window.show(ctx, |ui| {
            let c = match comparison {
                Ok(c) => c,
                Err(e) => {
                    ui.colored_label(ui.visuals().error_fg_color, e.to_string());
                    return;
                }
            };
            ui.label("rows [v; ω], linear first; columns are joints");
            let p = c.base_from_tool.translation.vector;
            ui.label(format!("g = base_from_tool, tool origin p = ({:.4}, {:.4}, {:.4}) m", p.x, p.y, p.z));
            let relation = math(ui, &[("J", false), ("s", true), (" = Ad(g) J", false), ("b", true)]);
            ui.horizontal(|ui| {
                ui.label(relation);
                ui.label(format!("with Ad(g) = [R  [p]×R; 0  R]: largest difference {:.1e}", c.adjoint_residual));
            });
            ui.horizontal(|ui| {
                ui.label(math(ui, &[("J = [I  −[p]×; 0  I] J", false), ("s", true)]));
                ui.label(format!("(reference point moved to the tool): largest difference {:.1e}", c.shift_residual));
            });
            ui.separator();
            let panels = [
                (
                    "spatial",
                    &c.spatial,
                    math(ui, &[("J", false), ("s", true), (" spatial", false)]),
                    "base axes, base origin",
                ),
                ("body", &c.body, math(ui, &[("J", false), ("b", true), (" body", false)]), "tool axes, tool origin"),
                ("geometric", &c.geometric, math(ui, &[("J geometric (Spong)", false)]), "base axes, tool origin"),
            ];
            // Side by side where the window is wide enough, two or one per row where it is not
            // (egui cannot wrap a group it has not measured, so the width is estimated).
            let per_row = ((ui.available_width() / (matrix_width + 16.0)) as usize).clamp(1, 3);
            let mut panels = panels.into_iter().peekable();
            while panels.peek().is_some() {
                ui.horizontal_top(|ui| {
                    for (id, m, job, what) in panels.by_ref().take(per_row) {
                        ui.vertical(|ui| {
                            ui.label(job);
                            ui.label(what);
                            let caption = format!("{id} Jacobian, {what}, a column per joint");
                            matrix_grid(ui, id, &caption, m, &rows, &names);
                        });
                        ui.add_space(16.0);
                    }
                });
            }
            ui.separator();
            ui.checkbox(&mut self.state.show.frame_twists, "draw the twist of q̇ in both frames")
                .on_hover_text("Vˢ at the base origin, Vᵇ at the tool, and their common screw axis, in the view");
            match self.robot.chain.tool_velocity(&self.state.q, &self.state.qdot) {
                Ok(t) if t.spatial.iter().any(|x| *x != 0.0) => {
                    ui.label(math(
                        ui,
                        &[("V", false), ("s", true), (&format!(" = Jˢ q̇ = {}", twist_text(&t.spatial)), false)],
                    ));
                    ui.label(math(
                        ui,
                        &[("V", false), ("b", true), (&format!(" = Jᵇ q̇ = {}", twist_text(&t.body)), false)],
                    ));
                    ui.label(math(
                        ui,
                        &[("Ad(g) V", false), ("b", true), (&format!(" = {}", twist_text(&t.body_in_base)), false)],
                    ));
                    ui.label("one motion: the same screw, its coordinates in two frames");
                }
                Ok(_) => {
                    ui.label("set joint rates q̇ (Joints panel, dq/dt) to see one twist in both frames");
                }
                Err(e) => {
                    ui.colored_label(ui.visuals().error_fg_color, e.to_string());
                }
            }
            ui.collapsing("Ad(g)", |ui| {
                let ad = Jacobian::from_column_slice(c.adjoint.as_slice());
                let columns: Vec<String> = rows.iter().map(|r| (*r).to_owned()).collect();
                matrix_grid(ui, "adjoint", "Ad(g), six by six, from body to spatial twists", &ad, &rows, &columns);
            });
        });
        self.compare = open;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_relations_hold_to_rounding_for_every_builtin() {
        for robot in crate::robots::builtin::BUILTINS {
            let chain = robot.chain(&[]).unwrap();
            let q: Vec<f64> = (0..chain.dof_count()).map(|i| 0.3 + 0.2 * i as f64).collect();
            let c = Comparison::new(&chain, &q).unwrap();
            assert!(c.adjoint_residual < 1e-12, "{}: {}", robot.name, c.adjoint_residual);
            assert!(c.shift_residual < 1e-12, "{}: {}", robot.name, c.shift_residual);
            assert!(
                (&c.spatial - &c.geometric).abs().max() > 1e-3,
                "{}: Jˢ and J differ off the base origin",
                robot.name
            );
        }
    }
}
