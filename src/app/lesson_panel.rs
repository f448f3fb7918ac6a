//! The lesson panel: the lesson's title and progress, the step's text (markdown subset), its
//! construction step and matrix, its question with feedback at once, prev / next and *back to
//! the step*.

use eframe::egui;

use super::JaclabApp;
use crate::lesson::formula;
use crate::lesson::markdown::{Block, Span, parse};
use crate::lesson::{Given, QuestionKind};

/// One block of a lesson text as one label: its styled spans, exponents raised (`e^{ξ̂₁θ₁}`
/// drawn without its markup), `prefix` (a bullet or a number) first; for a screen reader the
/// whole block is one text, its formulas spoken ([`formula::spoken`]).
fn spans(ui: &mut egui::Ui, spans: &[Span], prefix: Option<String>) {
    let style = ui.style().clone();
    let body = egui::TextStyle::Body.resolve(&style);
    let mut job = egui::text::LayoutJob::default();
    let mut plain = String::new();
    if let Some(prefix) = &prefix {
        job.append(prefix, 0.0, egui::TextFormat::simple(body.clone(), ui.visuals().text_color()));
        plain.push_str(prefix.trim_start());
    }
    for span in spans {
        for piece in formula::pieces(&span.text) {
            let mut rich = egui::RichText::new(&piece.text);
            if span.bold {
                rich = rich.strong();
            }
            if span.italic {
                rich = rich.italics();
            }
            if span.code {
                rich = rich.code();
            }
            if piece.raised {
                rich = rich.size(body.size * 0.72).raised();
            }
            rich.append_to(&mut job, &style, egui::FontSelection::Default, egui::Align::BOTTOM);
        }
        plain.push_str(&span.text);
    }
    job.wrap.max_width = ui.available_width();
    let response = ui.add(egui::Label::new(job).wrap());
    let spoken = formula::spoken(&plain);
    response.ctx.accesskit_node_builder(response.id, |node| node.set_value(spoken));
}

/// Draws a lesson text.
pub(super) fn lesson_text(ui: &mut egui::Ui, text: &str) {
    for block in parse(text) {
        match block {
            Block::Paragraph(s) => spans(ui, &s, None),
            Block::Bullet(s) => spans(ui, &s, Some("  • ".to_owned())),
            Block::Numbered(n, s) => spans(ui, &s, Some(format!("  {n}. "))),
        }
        ui.add_space(4.0);
    }
}

impl JaclabApp {
    pub(super) fn lesson_panel(&mut self, ui: &mut egui::Ui) {
        let Some(run) = &self.lesson else {
            ui.label("no lesson is open");
            return;
        };
        let (title, step, steps) = (run.lesson.title.clone(), run.step, run.lesson.len());
        let current = run.lesson.steps[step - 1].clone();
        super::access::heading(ui, &title, 2);
        ui.horizontal_wrapped(|ui| {
            if super::access::name(ui.add_enabled(step > 1, egui::Button::new("◀ previous")), "previous lesson step")
                .clicked()
            {
                let _ = self.go_to_step(step - 1);
            }
            ui.label(format!("step {step} of {steps}"));
            if super::access::name(ui.add_enabled(step < steps, egui::Button::new("next ▶")), "next lesson step")
                .clicked()
            {
                let _ = self.go_to_step(step + 1);
            }
        });
        let progress = ui.add(egui::ProgressBar::new(step as f32 / steps as f32).desired_height(6.0));
        let _ = super::access::name(progress, "lesson progress");
        ui.horizontal_wrapped(|ui| {
            if ui
                .button("back to the step")
                .on_hover_text("the step's robot, pose, overlays and camera again")
                .clicked()
            {
                let _ = self.go_to_step(step);
            }
            if !self.embed && ui.button("close the lesson").clicked() {
                self.close_lesson();
            }
            if !self.embed && ui.button("edit this lesson").on_hover_text("open it in the lesson editor").clicked() {
                self.edit_lesson(true);
            }
            if ui
                .button("reset progress")
                .on_hover_text("forget the steps seen and the answers given (kept in this browser only)")
                .clicked()
            {
                self.reset_progress();
            }
        });
        if let Some((_, progress)) = &self.course.lesson {
            let right = progress.answers.values().filter(|a| a.correct).count();
            let mut text = format!("seen {} of {steps} steps", progress.seen.len());
            if !progress.answers.is_empty() {
                text.push_str(&format!("; {right} of {} answers right", progress.answers.len()));
            }
            ui.label(egui::RichText::new(text).small());
        }
        if let Some(error) = &self.error
            && self.embedded()
        {
            ui.colored_label(ui.visuals().error_fg_color, error);
        }
        ui.separator();
        super::access::heading(ui, &current.title, 3);
        lesson_text(ui, &current.text);
        if self.state.build_step.is_some() {
            ui.separator();
            self.construction_panel(ui);
        }
        if self.embedded() {
            ui.separator();
            ui.label(format!("{} Jacobian; {}", self.state.kind.name(), self.rows_caption()));
            self.matrix_view(ui);
        }
        if let Some(question) = &current.question {
            ui.separator();
            super::access::heading(ui, "Question", 3);
            lesson_text(ui, &question.prompt);
            let precision = question.precision_text();
            if !precision.is_empty() {
                ui.label(egui::RichText::new(format!("answer {precision}")).small());
            }
            let mut submit: Option<Given> = None;
            let Some(run) = self.lesson.as_mut() else { return };
            match question.kind {
                QuestionKind::Numeric => {
                    ui.horizontal(|ui| {
                        let label = ui.label("your answer");
                        let response = ui
                            .add(
                                egui::TextEdit::singleline(&mut run.typed)
                                    .hint_text("a number, pi/2, 30deg")
                                    .desired_width(140.0),
                            )
                            .labelled_by(label.id);
                        let enter = response.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                        if ui.button("check").clicked() || enter {
                            match crate::units::parse_number("answer", &run.typed) {
                                Ok(x) => submit = Some(Given::Number(x)),
                                Err(e) => {
                                    run.verdict =
                                        Some(crate::lesson::Verdict { correct: false, explanation: e.to_string() })
                                }
                            }
                        }
                    });
                }
                QuestionKind::Single => {
                    for (i, choice) in question.choices.iter().enumerate() {
                        if ui.radio(run.picked.get(i).copied().unwrap_or(false), choice).clicked() {
                            run.picked.iter_mut().enumerate().for_each(|(k, p)| *p = k == i);
                            submit = Some(Given::Choice(i + 1));
                        }
                    }
                }
                QuestionKind::Multiple | QuestionKind::Joints => {
                    let labels: Vec<String> = if question.kind == QuestionKind::Joints {
                        self.robot
                            .chain
                            .joints()
                            .iter()
                            .enumerate()
                            .map(|(i, j)| format!("{} ({})", i + 1, j.name))
                            .collect()
                    } else {
                        question.choices.clone()
                    };
                    if run.picked.len() != labels.len() {
                        run.picked = vec![false; labels.len()];
                    }
                    ui.horizontal_wrapped(|ui| {
                        for (i, label) in labels.iter().enumerate() {
                            ui.checkbox(&mut run.picked[i], label);
                        }
                    });
                    if ui.button("check").clicked() {
                        let set = run.picked.iter().enumerate().filter(|(_, p)| **p).map(|(i, _)| i + 1).collect();
                        submit = Some(Given::Set(set));
                    }
                }
            }
            if let Some(given) = submit
                && let Err(e) = self.answer(&given)
            {
                self.error = Some(e);
            }
            if let Some(verdict) = self.lesson.as_ref().and_then(|r| r.verdict.clone()) {
                let color = if verdict.correct {
                    super::theme::success_color(ui.visuals())
                } else {
                    ui.visuals().warn_fg_color
                };
                let said = if verdict.correct { "Correct." } else { "Not right." };
                let response = ui.add(egui::Label::new(egui::RichText::new(&verdict.explanation).color(color)).wrap());
                let spoken = format!("{said} {}", formula::spoken(&verdict.explanation));
                response.ctx.accesskit_node_builder(response.id, |node| node.set_value(spoken));
            }
        }
    }
}
