//! The lesson editor window: a lecturer writes a lesson inside the app. *Add this view as a
//! step* records what is shown; each step gets a title and a text (the lesson markdown, with a
//! live preview); steps move, are copied and deleted; every edit can be undone. Questions are
//! made by pointing at a live quantity (the answer is computed at the recorded step and shown),
//! at the joints of a detected pattern, or as choices with the right ones marked. The lesson is
//! downloaded as JSON, opened from JSON, tried as a student sees it, or shared as a link that
//! holds it whole (`#lessondata=`, for small lessons).

use eframe::egui;

use super::JaclabApp;
use super::lesson_record::LessonLink;
use crate::lesson::Compute;
use crate::lesson::draft::Draft;
pub use crate::lesson::question_form::{FormKind, NUMERIC, QuestionForm};
use crate::lesson::share::MAX_LINK_CHARS;

/// The editor's state.
#[derive(Debug, Default)]
pub struct LessonEditor {
    /// The window is open.
    pub open: bool,
    /// The lesson being written.
    pub draft: Draft,
    /// The step being edited (0-based).
    pub selected: Option<usize>,
    /// Its question, being made.
    pub form: QuestionForm,
    /// What the last action did, or why it could not.
    pub message: Option<String>,
    /// Where to host the files of a robot recorded from this computer.
    pub hosting: Option<String>,
    /// Natively: the path of a lesson JSON to open.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    path: String,
}

impl LessonEditor {
    /// Selects step `i` and shows its question in the form.
    pub fn select(&mut self, i: Option<usize>) {
        self.selected = i.filter(|i| *i < self.draft.steps.len());
        let question = self.selected.and_then(|i| self.draft.steps[i].question.as_ref());
        self.form = QuestionForm::from_question(question);
    }
}

impl JaclabApp {
    /// The lesson editor.
    pub fn lesson_editor(&mut self) -> &mut LessonEditor {
        &mut self.editor
    }

    /// Opens the editor on a new lesson (`None`) or on the open lesson.
    pub fn edit_lesson(&mut self, open_one: bool) {
        self.editor.draft = match (&self.lesson, open_one) {
            (Some(run), true) => Draft::from_lesson(&run.lesson),
            _ => Draft::new(),
        };
        let first = (!self.editor.draft.steps.is_empty()).then_some(0);
        self.editor.select(first);
        self.editor.message = None;
        self.editor.open = true;
    }

    /// Records the view as a new step after the selected one.
    pub fn add_view_as_step(&mut self) -> Result<usize, String> {
        let n = self.editor.draft.steps.len() + 1;
        let step = self.step_from_view(&format!("Step {n}"), "")?;
        let note = super::lesson_record::hosting_note(&step);
        let at = self.editor.draft.insert(self.editor.selected, step);
        self.editor.select(Some(at));
        self.editor.hosting = note;
        Ok(at)
    }

    /// A matrix entry clicked (row in `[v; ω]` order and column, from 1): the entry of the
    /// editor's question, while it asks for one.
    pub(super) fn point_at_entry(&mut self, entry: (usize, usize)) {
        let form = &mut self.editor.form;
        if self.editor.open && form.kind == FormKind::Numeric && matches!(NUMERIC[form.quantity].1, Compute::Entry(..))
        {
            form.entry = entry;
        }
    }

    /// Sets the selected step's question from the form.
    pub fn apply_question_form(&mut self) -> Result<(), String> {
        let i = self.editor.selected.ok_or("select a step first")?;
        let question = self.editor.form.question()?;
        self.editor.draft.set_question(i, question);
        Ok(())
    }

    pub(super) fn lesson_editor_window(&mut self, ctx: &egui::Context) {
        if !self.editor.open {
            return;
        }
        let mut open = true;
        let screen = ctx.content_rect();
        egui::Window::new("Lesson editor")
            // Moved by dragging anywhere, with no collapse: egui's title-bar widget for either is
            // a button without a name for a screen reader (axe-core's aria-command-name).
            .collapsible(false)
            .drag_area(egui::WindowDrag::Anywhere)
            .open(&mut open)
            .default_width(440.0_f32.min(screen.width()))
            .default_height(screen.height() * 0.85)
            .vscroll(true)
            .show(ctx, |ui| self.editor_contents(ui));
        self.editor.open &= open;
    }

    fn editor_contents(&mut self, ui: &mut egui::Ui) {
        let mut outcome: Option<Result<(), String>> = None;
        ui.horizontal_wrapped(|ui| {
            if ui.button("new lesson").clicked() {
                self.edit_lesson(false);
            }
            if ui.add_enabled(self.lesson.is_some(), egui::Button::new("edit the open lesson")).clicked() {
                self.edit_lesson(true);
            }
            if ui.add_enabled(self.editor.draft.can_undo(), egui::Button::new("undo")).clicked() {
                self.editor.draft.undo();
                let selected = self.editor.selected.map(|i| i.min(self.editor.draft.steps.len().saturating_sub(1)));
                self.editor.select(selected);
            }
            if ui.add_enabled(self.editor.draft.can_redo(), egui::Button::new("redo")).clicked() {
                self.editor.draft.redo();
                let selected = self.editor.selected.map(|i| i.min(self.editor.draft.steps.len().saturating_sub(1)));
                self.editor.select(selected);
            }
        });
        let draft = &mut self.editor.draft;
        let label = ui.label("lesson title");
        let r = ui.add(egui::TextEdit::singleline(&mut draft.title).desired_width(f32::INFINITY)).labelled_by(label.id);
        if r.gained_focus() {
            draft.checkpoint();
        }
        let label = ui.label("description (for the lesson list)");
        let r = ui
            .add(egui::TextEdit::multiline(&mut draft.description).desired_rows(2).desired_width(f32::INFINITY))
            .labelled_by(label.id);
        if r.gained_focus() {
            draft.checkpoint();
        }
        ui.separator();
        super::access::heading(ui, "Steps", 3);
        if ui
            .button("add this view as a step")
            .on_hover_text("records the robot, pose, kind, overlays and camera shown")
            .clicked()
        {
            outcome = Some(self.add_view_as_step().map(|_| ()));
        }
        self.step_list(ui, &mut outcome);
        if let Some(i) = self.editor.selected {
            ui.separator();
            self.step_fields(ui, i, &mut outcome);
            ui.separator();
            self.question_fields(ui, i, &mut outcome);
        }
        ui.separator();
        super::access::heading(ui, "Keep and share the lesson", 3);
        self.keep_and_share(ui, &mut outcome);
        match outcome {
            Some(Ok(())) => self.editor.message = None,
            Some(Err(e)) => self.editor.message = Some(e),
            None => {}
        }
        if let Some(note) = &self.editor.hosting {
            ui.add(egui::Label::new(egui::RichText::new(note).small()).wrap());
        }
        if let Some(message) = &self.editor.message {
            let text = egui::RichText::new(message).color(ui.visuals().warn_fg_color);
            let response = ui.add(egui::Label::new(text).wrap());
            super::access::role(&response, egui::accesskit::Role::Status);
        }
    }

    fn step_list(&mut self, ui: &mut egui::Ui, outcome: &mut Option<Result<(), String>>) {
        /// What a step's buttons asked for (applied after the list: a delete or a move inside the
        /// loop would change the steps it walks; found by the UI event storm).
        enum Asked {
            Select(usize),
            Up(usize),
            Down(usize),
            Copy(usize),
            Delete(usize),
            Show(usize),
        }
        let count = self.editor.draft.steps.len();
        if count == 0 {
            ui.label("no steps yet: set up the view, then add it as a step");
        }
        let mut asked = None;
        for i in 0..count {
            let step = &self.editor.draft.steps[i];
            let asks = if step.question.is_some() { " · question" } else { "" };
            let label = format!("{}. {}{asks}", i + 1, step.title);
            let selected = self.editor.selected == Some(i);
            ui.horizontal_wrapped(|ui| {
                if ui.selectable_label(selected, label).clicked() {
                    asked = Some(Asked::Select(i));
                }
                let name = |what: &str| format!("{what} step {}", i + 1);
                if super::access::name(ui.add_enabled(i > 0, egui::Button::new("↑")), &name("move up")).clicked() {
                    asked = Some(Asked::Up(i));
                }
                if super::access::name(ui.add_enabled(i + 1 < count, egui::Button::new("↓")), &name("move down"))
                    .clicked()
                {
                    asked = Some(Asked::Down(i));
                }
                if super::access::name(ui.button("copy"), &name("duplicate")).clicked() {
                    asked = Some(Asked::Copy(i));
                }
                if super::access::name(ui.button("delete"), &name("delete")).clicked() {
                    asked = Some(Asked::Delete(i));
                }
                if super::access::name(ui.button("show"), &name("show as the student sees")).clicked() {
                    asked = Some(Asked::Show(i));
                }
            });
        }
        let editor = &mut self.editor;
        match asked {
            None => {}
            Some(Asked::Select(i)) => editor.select(Some(i)),
            Some(Asked::Up(i)) => {
                let j = editor.draft.move_step(i, true);
                editor.select(Some(j));
            }
            Some(Asked::Down(i)) => {
                let j = editor.draft.move_step(i, false);
                editor.select(Some(j));
            }
            Some(Asked::Copy(i)) => {
                let j = editor.draft.duplicate(i);
                editor.select(Some(j));
            }
            Some(Asked::Delete(i)) => {
                editor.draft.delete(i);
                let left = editor.draft.steps.len();
                editor.select((left > 0).then(|| i.min(left - 1)));
            }
            Some(Asked::Show(i)) => {
                let draft = editor.draft.clone();
                *outcome = Some(self.try_draft(&draft, i + 1));
            }
        }
    }

    fn step_fields(&mut self, ui: &mut egui::Ui, i: usize, outcome: &mut Option<Result<(), String>>) {
        super::access::heading(ui, &format!("Step {}", i + 1), 3);
        let draft = &mut self.editor.draft;
        let label = ui.label("step title");
        let r = ui
            .add(egui::TextEdit::singleline(&mut draft.steps[i].title).desired_width(f32::INFINITY))
            .labelled_by(label.id);
        if r.gained_focus() {
            draft.checkpoint();
        }
        let label = ui.label("text (**bold**, *italic*, `code`, - lists, formulas such as e^{ξ̂θ})");
        let r = ui
            .add(egui::TextEdit::multiline(&mut draft.steps[i].text).desired_rows(5).desired_width(f32::INFINITY))
            .labelled_by(label.id);
        if r.gained_focus() {
            draft.checkpoint();
        }
        let text = draft.steps[i].text.clone();
        if !text.trim().is_empty() {
            ui.label(egui::RichText::new("preview").small());
            egui::Frame::group(ui.style()).show(ui, |ui| super::lesson_panel::lesson_text(ui, &text));
        }
        if ui
            .button("record the view into this step")
            .on_hover_text("the robot, pose and view shown now; title, text and question stay")
            .clicked()
        {
            let (title, text) = (draft.steps[i].title.clone(), draft.steps[i].text.clone());
            let question = draft.steps[i].question.clone();
            *outcome = Some(self.step_from_view(&title, &text).map(|mut step| {
                step.question = question;
                self.editor.draft.replace(i, step);
            }));
        }
    }

    fn question_fields(&mut self, ui: &mut egui::Ui, i: usize, outcome: &mut Option<Result<(), String>>) {
        super::access::heading(ui, "Question", 3);
        let n = self.robot.chain.dof_count();
        let form = &mut self.editor.form;
        egui::ComboBox::from_label("question kind")
            .selected_text(match form.kind {
                FormKind::None => "nothing",
                FormKind::Numeric => "a number from a live quantity",
                FormKind::Joints => "joints",
                FormKind::Single => "one choice",
                FormKind::Multiple => "several choices",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut form.kind, FormKind::None, "nothing");
                ui.selectable_value(&mut form.kind, FormKind::Numeric, "a number from a live quantity");
                ui.selectable_value(&mut form.kind, FormKind::Joints, "joints");
                ui.selectable_value(&mut form.kind, FormKind::Single, "one choice");
                ui.selectable_value(&mut form.kind, FormKind::Multiple, "several choices");
            });
        if form.kind != FormKind::None {
            let label = ui.label("the question");
            ui.add(egui::TextEdit::multiline(&mut form.prompt).desired_rows(2).desired_width(f32::INFINITY))
                .labelled_by(label.id);
        }
        match form.kind {
            FormKind::None => {}
            FormKind::Numeric => {
                egui::ComboBox::from_label("quantity").selected_text(NUMERIC[form.quantity].0).show_ui(ui, |ui| {
                    for (k, (name, _)) in NUMERIC.iter().enumerate() {
                        ui.selectable_value(&mut form.quantity, k, *name);
                    }
                });
                if matches!(NUMERIC[form.quantity].1, Compute::Entry(..)) {
                    ui.horizontal(|ui| {
                        ui.add(egui::DragValue::new(&mut form.entry.0).range(1..=6).prefix("row "));
                        ui.add(egui::DragValue::new(&mut form.entry.1).range(1..=n.max(1)).prefix("column "));
                        ui.label("(rows [v; ω]: vx vy vz ωx ωy ωz)");
                    });
                    ui.label(egui::RichText::new("or click the entry in the Jacobian panel's matrix").small());
                }
                let whole = NUMERIC[form.quantity].1.is_integer();
                if whole {
                    ui.label("a whole number: right within ±0.5");
                } else {
                    ui.horizontal_wrapped(|ui| {
                        ui.radio_value(&mut form.by_figures, true, "significant figures");
                        ui.radio_value(&mut form.by_figures, false, "absolute tolerance");
                        if form.by_figures {
                            ui.add(egui::DragValue::new(&mut form.figures).range(1..=15).suffix(" figures"));
                        } else {
                            ui.add(egui::DragValue::new(&mut form.tolerance).range(0.0..=1e6).speed(1e-4).prefix("± "));
                        }
                    });
                }
                if NUMERIC[form.quantity].1.uses_rank_tolerance() {
                    ui.add(
                        egui::DragValue::new(&mut form.rank_tolerance)
                            .range(1e-15..=1.0)
                            .speed(0.0)
                            .custom_formatter(|v, _| format!("{v:e}"))
                            .custom_parser(|t| t.trim().parse::<f64>().ok())
                            .prefix("rank tolerance: σ ≤ "),
                    );
                }
            }
            FormKind::Joints => {
                let names =
                    ["collinear axes", "parallel coplanar axes", "four axes through a point", "four parallel axes"];
                let text = match form.joints_from {
                    k @ 0..4 => format!("the joints of the detected pattern: {}", names[k]),
                    4 => "the columns that do not depend on a joint".to_owned(),
                    _ => "the prismatic joints".to_owned(),
                };
                egui::ComboBox::from_label("right answer").selected_text(text).show_ui(ui, |ui| {
                    for (k, name) in names.iter().enumerate() {
                        ui.selectable_value(&mut form.joints_from, k, format!("the detected pattern: {name}"));
                    }
                    ui.selectable_value(&mut form.joints_from, 4, "the columns that do not depend on a joint");
                    ui.selectable_value(&mut form.joints_from, 5, "the prismatic joints");
                });
                if form.joints_from == 4 {
                    ui.add(egui::DragValue::new(&mut form.joint).range(1..=n.max(1)).prefix("joint "));
                }
            }
            FormKind::Single | FormKind::Multiple => {
                let label = ui.label("choices, one per line");
                ui.add(egui::TextEdit::multiline(&mut form.choices).desired_rows(3)).labelled_by(label.id);
                let choices = form.choice_list();
                form.right.resize(choices.len(), false);
                ui.label("right:");
                ui.horizontal_wrapped(|ui| {
                    for (k, choice) in choices.iter().enumerate() {
                        ui.checkbox(&mut form.right[k], choice);
                    }
                });
            }
        }
        if form.kind != FormKind::None {
            let label = ui.label("explanation (shown with the verdict)");
            ui.add(egui::TextEdit::multiline(&mut form.explanation).desired_rows(2).desired_width(f32::INFINITY))
                .labelled_by(label.id);
        }
        if ui.button("set the question").clicked() {
            *outcome = Some(self.apply_question_form());
        }
        // The answer computed at the recorded step, as the student's check will compute it.
        if self.editor.draft.steps[i].question.is_some() {
            let shown =
                self.editor.draft.lesson(&self.editor.draft.title).map_err(|e| e.to_string()).and_then(|lesson| {
                    let q = lesson.steps[i].question.clone();
                    let answer = self.answer_at_step(&lesson, i + 1)?;
                    let precision = q.map(|q| q.precision_text()).unwrap_or_default();
                    Ok(if precision.is_empty() { answer } else { format!("{answer} ({precision})") })
                });
            let text = match shown {
                Ok(answer) => format!("answer at the recorded step: {answer}"),
                Err(e) => format!("no answer yet: {e}"),
            };
            ui.add(egui::Label::new(text).wrap());
        }
    }

    fn keep_and_share(&mut self, ui: &mut egui::Ui, outcome: &mut Option<Result<(), String>>) {
        ui.horizontal_wrapped(|ui| {
            if ui.button("try the lesson").on_hover_text("as a student sees it").clicked() {
                let draft = self.editor.draft.clone();
                let at = self.editor.selected.map_or(1, |i| i + 1);
                *outcome = Some(self.try_draft(&draft, at));
            }
            if ui.button("download lesson JSON").clicked() {
                let draft = self.editor.draft.clone();
                *outcome = Some(self.download_draft(&draft));
            }
            #[cfg(target_arch = "wasm32")]
            if ui.button("open lesson JSON…").clicked() {
                super::web::click_element("jaclab_lesson_file");
            }
            if ui.button("copy lesson link").clicked() {
                *outcome = Some(match self.draft_link(&self.editor.draft) {
                    Ok(LessonLink::Link(link)) => {
                        ui.ctx().copy_text(link.clone());
                        self.notice = Some(format!("copied a link of {} characters that holds the lesson", link.len()));
                        Ok(())
                    }
                    Ok(LessonLink::TooLong { chars }) => Err(format!(
                        "the lesson packs to {chars} characters, more than a link should hold ({MAX_LINK_CHARS}): \
                         download the JSON, put it on the course site, and link it as #lesson=URL"
                    )),
                    Err(e) => Err(e),
                });
            }
        });
        #[cfg(not(target_arch = "wasm32"))]
        ui.horizontal(|ui| {
            let label = ui.label("lesson file");
            ui.add(egui::TextEdit::singleline(&mut self.editor.path).hint_text("lesson.json").desired_width(180.0))
                .labelled_by(label.id);
            if ui.button("open").clicked() {
                let path = self.editor.path.trim().to_owned();
                *outcome = Some(
                    std::fs::read_to_string(&path)
                        .map_err(|e| format!("could not read '{path}': {e}"))
                        .and_then(|text| self.open_lesson_json(&path, &text)),
                );
            }
        });
        ui.label(
            egui::RichText::new(format!(
                "A link holds a lesson of up to {MAX_LINK_CHARS} packed characters; a larger one is hosted as JSON \
                 (#lesson=URL), with its robots' files next to it."
            ))
            .small(),
        );
    }

    /// A lesson JSON opened from this computer: shown, and loaded into the editor.
    pub fn open_lesson_json(&mut self, name: &str, text: &str) -> Result<(), String> {
        self.lesson_step_given = true;
        self.open_lesson_text(name, text, 1)?;
        if let Some(run) = &self.lesson {
            self.editor.draft = Draft::from_lesson(&run.lesson);
            self.editor.select(Some(0));
        }
        Ok(())
    }
}
