//! Construction mode: "build the Jacobian", one column at a time. A step control (buttons,
//! ← / → keys, *play*), the step's formula with the live numbers, and what it means; the
//! matrix view fills the columns built so far (`jacobian_panel`), the 3-D view draws the step
//! (`render::teaching`).

use eframe::egui;

use super::JaclabApp;
use crate::kinematics::DEFAULT_REPRESENTATION_TOLERANCE;
use crate::kinematics::construction::Construction;
use crate::kinematics::{Jacobian, JacobianKind, KinematicsError};

/// Seconds per step while playing.
pub const PLAY_STEP_SECONDS: f64 = 1.5;

/// The default finite-difference step ε.
pub const DEFAULT_FD_EPSILON: f64 = 1e-5;

impl JaclabApp {
    /// The construction of the kind shown at the current pose.
    pub fn construction(&self) -> Result<Construction, KinematicsError> {
        self.robot.chain.construction(
            self.state.kind,
            &self.state.q,
            &self.reference(),
            DEFAULT_REPRESENTATION_TOLERANCE,
        )
    }

    /// How many construction steps the kind shown has (joints, plus `B(α)` for the analytical
    /// kinds).
    pub fn construction_steps(&self) -> usize {
        self.robot.chain.joints().len() + usize::from(self.state.kind.euler_convention().is_some())
    }

    /// Construction mode at step `step` (from 1), or off.
    pub fn set_build_step(&mut self, step: Option<usize>) {
        self.state.build_step = step.map(|s| s.clamp(1, self.construction_steps()));
    }

    /// The matrix the view shows: in construction mode the columns built so far (the others
    /// blank), else the whole Jacobian. `filled[c]` says whether column `c` is there.
    pub fn shown_matrix(&self) -> Result<(Jacobian, Vec<bool>), KinematicsError> {
        match self.state.build_step {
            Some(step) => {
                let construction = self.construction()?;
                if construction.refusal.is_some() && step >= construction.len() {
                    // The B(α) step cannot be taken: no Jₐ, and the reason (the kind's error).
                    self.jacobian()?;
                }
                Ok(construction.partial(step))
            }
            None => {
                let j = self.jacobian()?;
                let n = j.ncols();
                Ok((j, vec![true; n]))
            }
        }
    }

    /// The kind of the matrix the view shows: the analytical kinds' construction shows the
    /// geometric columns until its last step (`B(α)`).
    pub fn shown_kind(&self) -> JacobianKind {
        match self.state.build_step {
            Some(step) if self.state.kind.euler_convention().is_some() && step < self.construction_steps() => {
                JacobianKind::Geometric
            }
            _ => self.state.kind,
        }
    }

    /// Advances a playing construction by the frame's time.
    pub(super) fn play_construction(&mut self, ctx: &egui::Context) {
        let steps = self.construction_steps();
        if self.state.build_step.is_some_and(|s| s > steps) {
            self.state.build_step = Some(steps);
        }
        if !self.construction_playing {
            return;
        }
        let Some(step) = self.state.build_step else {
            self.construction_playing = false;
            return;
        };
        self.play_clock += f64::from(ctx.input(|i| i.stable_dt)).min(0.25);
        if self.play_clock >= PLAY_STEP_SECONDS {
            self.play_clock = 0.0;
            if step >= steps {
                self.construction_playing = false;
            } else {
                self.state.build_step = Some(step + 1);
            }
        }
        ctx.request_repaint_after(std::time::Duration::from_millis(100));
    }

    /// ← and → step through the construction when no control has the keyboard focus: a
    /// focused slider, the 3-D view or the map owns its arrows (a mouse click focuses nothing
    /// but text fields, so pointer users keep the keys).
    pub(super) fn construction_keys(&mut self, ctx: &egui::Context) {
        let Some(step) = self.state.build_step else { return };
        if ctx.egui_wants_keyboard_input() || ctx.memory(|m| m.focused()).is_some() {
            return;
        }
        let (left, right) = ctx.input(|i| (i.key_pressed(egui::Key::ArrowLeft), i.key_pressed(egui::Key::ArrowRight)));
        if left && step > 1 {
            self.state.build_step = Some(step - 1);
            self.construction_playing = false;
        }
        if right && step < self.construction_steps() {
            self.state.build_step = Some(step + 1);
            self.construction_playing = false;
        }
    }

    /// The construction controls and the step's formula.
    pub(super) fn construction_panel(&mut self, ui: &mut egui::Ui) {
        let mut on = self.state.build_step.is_some();
        if ui
            .checkbox(&mut on, "build it step by step")
            .on_hover_text("one column at a time, as the note derives it (← / → step)")
            .changed()
        {
            self.set_build_step(on.then_some(1));
            self.construction_playing = false;
        }
        let Some(step) = self.state.build_step else { return };
        let steps = self.construction_steps();
        ui.horizontal_wrapped(|ui| {
            if super::access::name(
                ui.add_enabled(step > 1, egui::Button::new("⇤")).on_hover_text("first step"),
                "first step",
            )
            .clicked()
            {
                self.state.build_step = Some(1);
            }
            if super::access::name(
                ui.add_enabled(step > 1, egui::Button::new("◀")).on_hover_text("previous step (←)"),
                "previous step",
            )
            .clicked()
            {
                self.state.build_step = Some(step - 1);
            }
            ui.label(format!("step {step} of {steps}"));
            if super::access::name(
                ui.add_enabled(step < steps, egui::Button::new("▶")).on_hover_text("next step (→)"),
                "next step",
            )
            .clicked()
            {
                self.state.build_step = Some(step + 1);
            }
            if super::access::name(
                ui.add_enabled(step < steps, egui::Button::new("⇥")).on_hover_text("last step"),
                "last step",
            )
            .clicked()
            {
                self.state.build_step = Some(steps);
            }
            let label = if self.construction_playing { "pause" } else { "play" };
            if ui.button(label).clicked() {
                self.construction_playing = !self.construction_playing;
                self.play_clock = 0.0;
                if self.construction_playing && step >= steps {
                    self.state.build_step = Some(1);
                }
            }
        });
        match self.construction() {
            Ok(c) => {
                if let Some(s) = c.steps.get(step - 1) {
                    let heading = match (s.joint, s.column) {
                        (Some(joint), Some(column)) => {
                            let name = &self.robot.chain.joints()[joint].name;
                            format!("joint {} ({name}) → column {}", joint + 1, column + 1)
                        }
                        _ => "the Euler-angle rates".to_owned(),
                    };
                    ui.strong(heading);
                    egui::Frame::group(ui.style()).show(ui, |ui| {
                        let response = ui.add(egui::Label::new(egui::RichText::new(&s.formula).monospace()).wrap());
                        let spoken = crate::lesson::formula::spoken(&s.formula);
                        response.ctx.accesskit_node_builder(response.id, |node| node.set_value(spoken));
                    });
                    let color = if c.refusal.is_some() && s.joint.is_none() {
                        ui.visuals().warn_fg_color
                    } else {
                        ui.visuals().text_color()
                    };
                    ui.add(egui::Label::new(egui::RichText::new(&s.explanation).color(color)).wrap());
                }
            }
            Err(e) => {
                ui.colored_label(ui.visuals().error_fg_color, e.to_string());
            }
        }
    }
}
