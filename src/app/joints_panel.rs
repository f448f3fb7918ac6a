//! The joints panel: a slider per joint (radians, metres; the limits of the robot, else ±π or
//! ±1 m), the robot's named poses, and joint rates for the twist arrows.

use eframe::egui;

use super::JaclabApp;
use super::open::start_pose;
use super::robot_source::RobotSource;
use crate::kinematics::JointKind;

impl JaclabApp {
    pub(super) fn joints_panel(&mut self, ui: &mut egui::Ui) {
        super::access::heading(ui, "Joints (rad, m)", 2);
        let dofs = self.robot.chain.dofs().to_vec();
        self.fit_sliders(ui, dofs.iter().map(|d| d.name.as_str()));
        for (i, dof) in dofs.iter().enumerate() {
            let (lo, hi) = match dof.limits {
                Some(l) => (l.lower, l.upper),
                None => match dof.kind {
                    JointKind::Revolute => (-std::f64::consts::PI, std::f64::consts::PI),
                    JointKind::Prismatic => (-1.0, 1.0),
                },
            };
            if let Some(q) = self.state.q.get_mut(i) {
                // Clamped and rounded only when edited: a pose from a link or a lesson stays exact
                // to the bit (the default clamping rewrites the value, rounded, every frame).
                // An edit is rounded to four decimals after egui clamps it, which can step past
                // a limit (2.96706 → 2.9671): clamp again, and keep the old value for a NaN.
                let before = *q;
                let slider =
                    egui::Slider::new(q, lo..=hi).text(&dof.name).max_decimals(4).clamping(egui::SliderClamping::Edits);
                let response = ui.add(slider);
                if response.changed() {
                    *q = if q.is_finite() { q.max(lo).min(hi) } else { before };
                }
                let unit = match dof.kind {
                    JointKind::Revolute => "rad",
                    JointKind::Prismatic => "m",
                };
                let spoken = format!("{} {:.2} {unit}", dof.name, *q);
                response.ctx.accesskit_node_builder(response.id, |node| node.set_value(spoken));
            }
        }
        ui.horizontal_wrapped(|ui| {
            let poses = match self.source {
                RobotSource::Builtin(r) => r.poses,
                _ => &[],
            };
            if poses.is_empty() && ui.button("home").clicked() {
                self.state.q = start_pose(&self.robot);
            }
            if !poses.is_empty() {
                ui.label("named poses (singular unless 'home'):");
            }
            for (name, q) in poses {
                if ui.button(*name).clicked() {
                    self.state.q = q.to_vec();
                }
            }
        });
        ui.collapsing("Joint rates dq/dt (twist arrows)", |ui| {
            let names: Vec<String> = self.robot.chain.dof_names().iter().map(|n| format!("{n} rate")).collect();
            self.fit_sliders(ui, names.iter().map(String::as_str));
            for (i, name) in self.robot.chain.dof_names().iter().enumerate() {
                if let Some(v) = self.state.qdot.get_mut(i) {
                    let before = *v;
                    let slider = egui::Slider::new(v, -1.0..=1.0)
                        .text(format!("{name} rate"))
                        .clamping(egui::SliderClamping::Edits);
                    let response = ui.add(slider);
                    if response.changed() && !v.is_finite() {
                        *v = before;
                    }
                    let spoken = format!("{name} rate {:.2}", *v);
                    response.ctx.accesskit_node_builder(response.id, |node| node.set_value(spoken));
                }
            }
        });
    }
}
