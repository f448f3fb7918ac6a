//! The singularities panel: the rows analysed, rank against an explicit tolerance, singular
//! values, manipulability, condition number, the detected patterns (their joints glow in the
//! view), det J of a square matrix shown and, for a spherical wrist, the arm and wrist
//! determinants.

use eframe::egui;

use super::JaclabApp;
use crate::kinematics::SingularityAnalysis;

impl JaclabApp {
    pub(super) fn singularities_panel(&mut self, ui: &mut egui::Ui) {
        super::access::heading(ui, "Singularities", 2);
        match self.analysis() {
            Ok(a) => self.analysis_panel(ui, &a),
            Err(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e.to_string());
            }
        }
        self.explore_section(ui);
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
                let bar = ui.add(egui::ProgressBar::new((s / largest) as f32).desired_width(120.0));
                let _ = super::access::name(bar, &format!("σ{} as a fraction of σ1", i + 1));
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
            let text = format!("pattern {}: {}", p.kind.name(), joints.join(", "));
            if a.singular {
                ui.colored_label(ui.visuals().warn_fg_color, text);
            } else {
                // A redundant chain (more joints than rows) can hold the pattern and keep its rank.
                ui.label(format!("{text} (present, but the other joints keep the rank: not singular)"));
            }
        }
        if let Some(w) = a.wrist {
            ui.label(format!("spherical wrist: det J₁₁ (arm) {:.3e}, det J₂₂ (wrist) {:.3e}", w.det_j11, w.det_j22));
        }
        // A square matrix shown (six joints) has a determinant. It is the one of the rows
        // [v; ω] (what lesson questions compute); rows [ω; v] swap three pairs: −det.
        if let Ok(j) = self.jacobian()
            && j.ncols() == 6
        {
            let det = nalgebra::Matrix6::from_iterator(j.iter().copied()).determinant();
            let kind = self.state.kind.name();
            ui.label(format!("det J (the 6 × 6 {kind} J, rows [v; ω]) {det:.4e}"));
        }
    }
}
