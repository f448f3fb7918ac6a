//! The robot panel: which robot (a built-in, your own files, a robot you define), its chain
//! (URDF, base and tip pickers), its parameters, overlays. What a pointer's hover tells on a
//! desktop is also written out, for touch screens.

use eframe::egui;

use super::JaclabApp;
use super::robot_source::RobotSource;
use crate::robots::builtin::BUILTINS;

impl JaclabApp {
    pub(super) fn robot_panel(&mut self, ui: &mut egui::Ui) {
        super::access::heading(ui, "Robot", 2);
        let mut chosen = self.state.robot.clone();
        egui::ComboBox::from_label("robot").selected_text(shorten(&chosen, 28)).show_ui(ui, |ui| {
            for r in BUILTINS {
                ui.selectable_value(&mut chosen, r.name.to_owned(), r.name).on_hover_text(r.description);
            }
        });
        if chosen != self.state.robot {
            self.load_robot(&chosen);
        }
        if let RobotSource::Builtin(spec) = self.source {
            ui.label(egui::RichText::new(spec.description).small());
        }
        self.open_controls(ui);
        if ui.button("define a robot…").on_hover_text("your own DH table or screw list (PoE)").clicked() {
            // Edit the defined robot that is shown (from a link or file), else the last tables.
            if let RobotSource::Defined(definition) = &self.source {
                let definition = definition.as_ref().clone();
                self.define.load(&definition);
            }
            self.define.open = true;
        }
        if ui
            .button("write a lesson…")
            .on_hover_text("record views as lesson steps, add questions, share the lesson")
            .clicked()
        {
            if self.editor.draft.steps.is_empty() && self.lesson.is_some() {
                self.edit_lesson(true);
            }
            self.editor.open = true;
        }
        self.chain_picker(ui);
        if let RobotSource::Builtin(spec) = self.source {
            self.fit_sliders(ui, spec.params.iter().map(|p| p.name));
            let mut changed = false;
            for (p, value) in spec.params.iter().zip(self.state.params.iter_mut()) {
                let range = if p.min < 0.0 { -2.0..=2.0 } else { 0.0..=2.0 };
                let slider = egui::Slider::new(value, range).text(p.name).clamping(egui::SliderClamping::Edits);
                changed |= ui.add(slider).on_hover_text(p.description).changed();
            }
            if changed {
                self.rebuild_with_params();
            }
            if !spec.params.is_empty() {
                // The sliders' hover texts, also for touch screens.
                ui.collapsing("what the parameters are", |ui| {
                    for p in spec.params {
                        ui.label(egui::RichText::new(format!("{}: {}", p.name, p.description)).small());
                    }
                });
            }
        }

        ui.separator();
        super::access::heading(ui, "Overlays", 3);
        let show = &mut self.state.show;
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut show.arm, "arm");
            ui.checkbox(&mut show.axes, "joint axes");
            ui.checkbox(&mut show.frames, "frames");
            ui.checkbox(&mut show.link_frames, "link frames");
            ui.checkbox(&mut show.screws, "screw axes");
            ui.checkbox(&mut show.ellipsoids, "velocity ellipsoids");
            ui.checkbox(&mut show.force_ellipsoid, "force ellipsoid");
            ui.checkbox(&mut show.twist, "twist arrows");
            ui.checkbox(&mut show.point_velocity, "point velocity")
                .on_hover_text("the point (Jacobian panel) and v_p = v + ω × r for the joint rates");
            ui.checkbox(&mut show.frame_twists, "twist in base and tool frames")
                .on_hover_text("one twist of the joint rates: Vˢ at the base origin, Vᵇ at the tool, Vˢ = Ad(g) Vᵇ");
            ui.checkbox(&mut show.workspace, "workspace cloud").on_hover_text(
                "tool positions of 3000 sampled joint values, coloured by manipulability (viridis: yellow dexterous, purple near singular)",
            );
        });
        if (show.twist || show.point_velocity || show.frame_twists) && self.state.qdot.iter().all(|x| *x == 0.0) {
            ui.label(egui::RichText::new("set joint rates q̇ (Joints panel) to see the arrows").small());
        }
    }
}

/// `text` cut to `max` characters from the left (`…/robots/ur5.urdf`), for narrow labels.
pub(super) fn shorten(text: &str, max: usize) -> String {
    let count = text.chars().count();
    if count <= max {
        text.to_owned()
    } else {
        let tail: String = text.chars().skip(count - (max - 1)).collect();
        format!("…{tail}")
    }
}
