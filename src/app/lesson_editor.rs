//! The lesson editor window: a lecturer writes a lesson inside the app. *Add this view as a
//! step* records what is shown; each step gets a title and a text (the lesson markdown, with a
//! live preview); steps move, are copied and deleted; every edit can be undone. Questions are
//! made by pointing at a live quantity (the answer is computed at the recorded step and shown),
//! at the joints of a detected pattern, or as choices with the right ones marked. The lesson is
//! downloaded as JSON, opened from JSON, tried as a student sees it, or shared as a link that
//! holds it whole (`#lessondata=`, for small lessons).

use eframe::egui;
use serde_json::{Value, json};

use super::JaclabApp;
use super::lesson_record::LessonLink;
use crate::kinematics::singularity::PatternKind;
use crate::lesson::draft::Draft;
use crate::lesson::share::MAX_LINK_CHARS;
use crate::lesson::{Answer, Compute, Question, QuestionKind};

/// The quantities a numeric question can be made from, as the editor lists them.
const NUMERIC: [(&str, Compute); 12] = [
    ("rank of J", Compute::Rank),
    ("σ_min, the smallest singular value", Compute::SigmaMin),
    ("an entry (i, j) of the matrix shown", Compute::Entry(0, 0)),
    ("det J (a square J)", Compute::Det),
    ("det J₁₁ (arm, spherical wrist)", Compute::DetJ11),
    ("det J₂₂ (wrist, spherical wrist)", Compute::DetJ22),
    ("det B(α) (analytical kinds)", Compute::DetB),
    ("manipulability √det(J Jᵀ)", Compute::Manipulability),
    ("condition number σ_max / σ_min", Compute::ConditionNumber),
    ("speed of the reference point |v_p|", Compute::PointSpeed),
    ("tool x in the base (m)", Compute::Tool(0)),
    ("number of joints", Compute::Dof),
];

const PATTERNS: [PatternKind; 4] = [
    PatternKind::CollinearRevolute,
    PatternKind::ParallelCoplanar,
    PatternKind::FourIntersecting,
    PatternKind::FourParallel,
];

/// Which kind of question the form makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FormKind {
    /// The step asks nothing.
    #[default]
    None,
    /// A number from a live quantity.
    Numeric,
    /// Joints: a detected pattern's, or the columns that do not depend on a joint.
    Joints,
    /// One right choice.
    Single,
    /// Several right choices.
    Multiple,
}

/// The question being made for the selected step.
#[derive(Debug, Clone, PartialEq)]
pub struct QuestionForm {
    /// The kind.
    pub kind: FormKind,
    /// What is asked.
    pub prompt: String,
    /// Index into the numeric quantities.
    pub quantity: usize,
    /// Entry row and column (from 1), rows in `[v; ω]` order.
    pub entry: (usize, usize),
    /// Significant figures (else an absolute tolerance).
    pub by_figures: bool,
    /// How many significant figures.
    pub figures: u32,
    /// The absolute tolerance.
    pub tolerance: f64,
    /// The rank's tolerance on singular values.
    pub rank_tolerance: f64,
    /// Joints: `0..4` a pattern kind, 4 the columns independent of `joint`, 5 the prismatic joints.
    pub joints_from: usize,
    /// The joint (from 1) of "columns independent of".
    pub joint: usize,
    /// Choices, one per line.
    pub choices: String,
    /// Which choices are right.
    pub right: Vec<bool>,
    /// Shown with the verdict.
    pub explanation: String,
}

impl Default for QuestionForm {
    fn default() -> Self {
        Self {
            kind: FormKind::None,
            prompt: String::new(),
            quantity: 0,
            entry: (1, 1),
            by_figures: true,
            figures: 3,
            tolerance: 1e-3,
            rank_tolerance: crate::kinematics::DEFAULT_RANK_TOLERANCE,
            joints_from: 0,
            joint: 1,
            choices: String::new(),
            right: Vec::new(),
            explanation: String::new(),
        }
    }
}

impl QuestionForm {
    /// The form showing `question`.
    pub fn from_question(question: Option<&Question>) -> Self {
        let Some(q) = question else { return Self::default() };
        let mut form = Self { prompt: q.prompt.clone(), explanation: q.explanation.clone(), ..Self::default() };
        form.rank_tolerance = q.rank_tolerance;
        form.choices = q.choices.join("\n");
        form.right = vec![false; q.choices.len()];
        match q.kind {
            QuestionKind::Numeric => {
                form.kind = FormKind::Numeric;
                if let Some(c) = q.compute {
                    form.quantity = NUMERIC
                        .iter()
                        .position(|(_, n)| std::mem::discriminant(n) == std::mem::discriminant(&c))
                        .unwrap_or(0);
                    if let Compute::Entry(r, col) = c {
                        form.entry = (r + 1, col + 1);
                    }
                }
                form.by_figures = q.significant_figures.is_some();
                form.figures = q.significant_figures.unwrap_or(3);
                form.tolerance = q.tolerance;
            }
            QuestionKind::Joints => {
                form.kind = FormKind::Joints;
                form.joints_from = match q.compute {
                    Some(Compute::Pattern(kind)) => PATTERNS.iter().position(|p| *p == kind).unwrap_or(0),
                    Some(Compute::ColumnsIndependentOf(k)) => {
                        form.joint = k + 1;
                        4
                    }
                    _ => 5,
                };
            }
            QuestionKind::Single | QuestionKind::Multiple => {
                form.kind = if q.kind == QuestionKind::Single { FormKind::Single } else { FormKind::Multiple };
                match &q.answer {
                    Some(Answer::Choice(k)) => form.right.iter_mut().enumerate().for_each(|(i, r)| *r = i + 1 == *k),
                    Some(Answer::Set(set)) => {
                        form.right.iter_mut().enumerate().for_each(|(i, r)| *r = set.contains(&(i + 1)))
                    }
                    _ => {}
                }
            }
        }
        form
    }

    /// The choices written so far.
    fn choice_list(&self) -> Vec<String> {
        self.choices.lines().map(str::trim).filter(|c| !c.is_empty()).map(str::to_owned).collect()
    }

    /// The question the form describes (with every check a lesson file gets), or `None`.
    pub fn question(&self) -> Result<Option<Question>, String> {
        let mut value = json!({ "prompt": self.prompt.trim() });
        let put = |value: &mut Value, key: &str, v: Value| {
            value[key] = v;
        };
        match self.kind {
            FormKind::None => return Ok(None),
            FormKind::Numeric => {
                let compute = match NUMERIC[self.quantity.min(NUMERIC.len() - 1)].1 {
                    Compute::Entry(..) => Compute::Entry(self.entry.0.max(1) - 1, self.entry.1.max(1) - 1),
                    other => other,
                };
                put(&mut value, "kind", json!("numeric"));
                put(&mut value, "compute", json!(compute.name()));
                // Whole numbers (rank, joints) are right within ±0.5, the default.
                if compute.is_integer() {
                } else if self.by_figures {
                    put(&mut value, "significant_figures", json!(self.figures));
                } else {
                    put(&mut value, "tolerance", json!(self.tolerance));
                }
                if compute.uses_rank_tolerance() {
                    put(&mut value, "rank_tolerance", json!(self.rank_tolerance));
                }
            }
            FormKind::Joints => {
                let compute = match self.joints_from {
                    k @ 0..4 => Compute::Pattern(PATTERNS[k]),
                    4 => Compute::ColumnsIndependentOf(self.joint.max(1) - 1),
                    _ => Compute::Prismatic,
                };
                put(&mut value, "kind", json!("joints"));
                put(&mut value, "compute", json!(compute.name()));
            }
            FormKind::Single | FormKind::Multiple => {
                let choices = self.choice_list();
                let right: Vec<usize> = (0..choices.len())
                    .filter(|i| self.right.get(*i).copied().unwrap_or(false))
                    .map(|i| i + 1)
                    .collect();
                if self.kind == FormKind::Single {
                    let [one] = right.as_slice() else {
                        return Err("mark exactly one choice as right".to_owned());
                    };
                    put(&mut value, "kind", json!("single"));
                    put(&mut value, "answer", json!(one));
                } else {
                    put(&mut value, "kind", json!("multiple"));
                    put(&mut value, "answer", json!(right));
                }
                put(&mut value, "choices", json!(choices));
            }
        }
        if !self.explanation.trim().is_empty() {
            put(&mut value, "explanation", json!(self.explanation.trim()));
        }
        if self.prompt.trim().is_empty() {
            return Err("write what the question asks".to_owned());
        }
        Question::from_json(&value).map(Some).map_err(|e| e.to_string())
    }
}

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
            // (A collapsible title bar is a button without a name for a screen reader.)
            .collapsible(false)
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
        let count = self.editor.draft.steps.len();
        if count == 0 {
            ui.label("no steps yet: set up the view, then add it as a step");
        }
        for i in 0..count {
            let title = self.editor.draft.steps[i].title.clone();
            let asks = if self.editor.draft.steps[i].question.is_some() { " · question" } else { "" };
            ui.horizontal_wrapped(|ui| {
                let selected = self.editor.selected == Some(i);
                if ui.selectable_label(selected, format!("{}. {title}{asks}", i + 1)).clicked() {
                    self.editor.select(Some(i));
                }
                let name = |what: &str| format!("{what} step {}", i + 1);
                if super::access::name(ui.add_enabled(i > 0, egui::Button::new("↑")), &name("move up")).clicked() {
                    let j = self.editor.draft.move_step(i, true);
                    self.editor.select(Some(j));
                }
                if super::access::name(ui.add_enabled(i + 1 < count, egui::Button::new("↓")), &name("move down"))
                    .clicked()
                {
                    let j = self.editor.draft.move_step(i, false);
                    self.editor.select(Some(j));
                }
                if super::access::name(ui.button("copy"), &name("duplicate")).clicked() {
                    let j = self.editor.draft.duplicate(i);
                    self.editor.select(Some(j));
                }
                if super::access::name(ui.button("delete"), &name("delete")).clicked() {
                    self.editor.draft.delete(i);
                    let left = self.editor.draft.steps.len();
                    self.editor.select((left > 0).then(|| i.min(left - 1)));
                }
                if super::access::name(ui.button("show"), &name("show as the student sees")).clicked() {
                    let draft = self.editor.draft.clone();
                    *outcome = Some(self.try_draft(&draft, i + 1));
                }
            });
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
