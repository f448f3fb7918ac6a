//! Layouts by width class, for every screen from a phone to a desktop and for iframes.
//!
//! - *wide* (≥ [`WIDE_FROM`] points): three columns, robot and joints on the left, Jacobian,
//!   singularities and motion on the right, the 3-D view between them.
//! - *medium* (≥ [`MEDIUM_FROM`]): the 3-D view dominant, the panels in one drawer beside it
//!   with a tab per panel; the drawer can be hidden (the view takes the whole width).
//! - *narrow*: the 3-D view on top ([`NARROW_VIEW_SHARE`] of the height), below it a tab bar
//!   and one panel at a time, scrolling.
//!
//! The class follows the live size (a resize or an orientation change re-lays out in the next
//! frame, nothing else changes). Every panel scrolls when it is taller than its space. In
//! medium and narrow, controls are at least [`TOUCH_TARGET`] points high; no text is smaller
//! than [`MIN_TEXT`] points in any class. egui points are CSS pixels on the web (the page's
//! devicePixelRatio and zoom set the pixels per point), so [`Layout`] is in CSS pixels:
//! `window.jaclab.layout()` is [`Layout::to_json`].

use eframe::egui;
use serde_json::{Value, json};

use super::JaclabApp;

/// Width (points) from which the layout is *wide*.
pub const WIDE_FROM: f32 = 1280.0;
/// Width (points) from which the layout is *medium* (below it: *narrow*).
pub const MEDIUM_FROM: f32 = 768.0;
/// Share of the window's height the 3-D view takes in the narrow layout.
pub const NARROW_VIEW_SHARE: f32 = 0.5;
/// Least height (points) of a control in the medium and narrow layouts (fingers).
pub const TOUCH_TARGET: f32 = 32.0;
/// Least text size (points) anywhere.
pub const MIN_TEXT: f32 = 12.0;

/// The layout class of a window width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WidthClass {
    /// Three columns.
    Wide,
    /// The view with a drawer of tabbed panels beside it.
    Medium,
    /// The view above a tab bar and one panel.
    Narrow,
}

impl WidthClass {
    /// The class of a window `width` points wide.
    pub fn of(width: f32) -> Self {
        if width >= WIDE_FROM {
            WidthClass::Wide
        } else if width >= MEDIUM_FROM {
            WidthClass::Medium
        } else {
            WidthClass::Narrow
        }
    }

    /// `"wide"`, `"medium"` or `"narrow"` (the contract's `class`).
    pub fn name(self) -> &'static str {
        match self {
            WidthClass::Wide => "wide",
            WidthClass::Medium => "medium",
            WidthClass::Narrow => "narrow",
        }
    }

    /// Whether controls are sized for fingers.
    pub fn touch(self) -> bool {
        self != WidthClass::Wide
    }
}

/// The app's panels, in tab order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelName {
    /// The lesson being followed (shown only while one is open).
    Lesson,
    /// Which robot, its chain, parameters, overlays.
    Robot,
    /// Joint values, named poses, joint rates.
    Joints,
    /// The matrix, its kind, exports.
    Jacobian,
    /// Rank, singular values, patterns.
    Singularities,
    /// Resolved-rate motion.
    Move,
}

impl PanelName {
    /// Every panel, in tab order.
    pub const ALL: [PanelName; 6] = [
        PanelName::Lesson,
        PanelName::Robot,
        PanelName::Joints,
        PanelName::Jacobian,
        PanelName::Singularities,
        PanelName::Move,
    ];

    /// The contract's name of the panel (`layout().panels` keys).
    pub fn key(self) -> &'static str {
        match self {
            PanelName::Lesson => "lesson",
            PanelName::Robot => "robot",
            PanelName::Joints => "joints",
            PanelName::Jacobian => "jacobian",
            PanelName::Singularities => "singularities",
            PanelName::Move => "move",
        }
    }

    /// The tab's label.
    pub fn title(self) -> &'static str {
        match self {
            PanelName::Lesson => "Lesson",
            PanelName::Robot => "Robot",
            PanelName::Joints => "Joints",
            PanelName::Jacobian => "Jacobian",
            PanelName::Singularities => "Singular",
            PanelName::Move => "Move",
        }
    }

    /// Its name for a screen reader (the tab's label, unabbreviated).
    pub fn region(self) -> &'static str {
        match self {
            PanelName::Singularities => "Singularities",
            other => other.title(),
        }
    }

    /// Its place in [`PanelName::ALL`] (the declaration order).
    fn index(self) -> usize {
        self as usize
    }
}

/// Where things were on screen in the last frame (points = CSS pixels).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The window's size.
    pub width: f32,
    /// The window's height.
    pub height: f32,
    /// The class of the width.
    pub class: WidthClass,
    /// The 3-D view.
    pub view: egui::Rect,
    /// Each panel's visible part, `None` while it is collapsed, on a hidden tab or scrolled out
    /// of its column (index: [`PanelName::ALL`]).
    pub panels: [Option<egui::Rect>; 6],
    /// Each tab button (medium and narrow), `None` where there are no tabs.
    pub tabs: [Option<egui::Rect>; 6],
    /// The manipulability map's picture, while its window is open.
    pub map: Option<egui::Rect>,
}

impl Default for Layout {
    fn default() -> Self {
        Self {
            width: 0.0,
            height: 0.0,
            class: WidthClass::Wide,
            view: egui::Rect::NOTHING,
            panels: [None; 6],
            tabs: [None; 6],
            map: None,
        }
    }
}

fn rect_json(rect: Option<egui::Rect>) -> Value {
    match rect {
        Some(r) if r.is_positive() => json!([r.min.x, r.min.y, r.width(), r.height()]),
        _ => Value::Null,
    }
}

impl Layout {
    /// `window.jaclab.layout()`: `{width, height, class, view: [x, y, w, h], panels: {robot,
    /// joints, jacobian, singularities, move: [x, y, w, h] | null}}`, plus `tabs` (each tab
    /// button's `[x, y, w, h]`, or `null` where there are no tabs) and `drawer` (medium: whether
    /// the drawer is open). While a lesson is shown, `panels` and `tabs` have a `lesson` entry
    /// too.
    pub fn to_json(&self, drawer_open: bool) -> Value {
        let lesson_shown =
            self.panels[PanelName::Lesson.index()].is_some() || self.tabs[PanelName::Lesson.index()].is_some();
        let by_name = |rects: &[Option<egui::Rect>; 6]| -> serde_json::Map<String, Value> {
            PanelName::ALL
                .iter()
                .zip(rects)
                .filter(|(p, _)| **p != PanelName::Lesson || lesson_shown)
                .map(|(p, r)| (p.key().to_owned(), rect_json(*r)))
                .collect()
        };
        json!({
            "width": self.width,
            "height": self.height,
            "class": self.class.name(),
            "view": rect_json(Some(self.view)),
            "panels": by_name(&self.panels),
            "tabs": by_name(&self.tabs),
            "drawer": self.class == WidthClass::Medium && drawer_open,
            "map": rect_json(self.map),
        })
    }

    fn panel(&mut self, name: PanelName, rect: egui::Rect) {
        self.panels[name.index()] = Some(rect).filter(|r| r.is_positive());
    }
}

/// The first frames, in which a side panel that takes its content's width is laid out again
/// before it is shown (`wide`).
const SETTLING_FRAMES: u64 = 3;

/// Passes egui may run in one of the first frames: a new grid's sizing pass (egui's own, the
/// Jacobian table's) and then a side panel taking the grid's width (`wide`) each need one more
/// than the one shown; egui's default (two) otherwise.
const SETTLING_PASSES: usize = 3;

/// Lets egui run [`SETTLING_PASSES`] in the frames before `SETTLING_FRAMES`, its default after:
/// called when the app gets its context (before the first frame) and at every frame's start.
pub(super) fn settle_passes(ctx: &egui::Context) {
    let passes = if ctx.cumulative_frame_nr() < SETTLING_FRAMES {
        std::num::NonZeroUsize::MIN.saturating_add(SETTLING_PASSES - 1)
    } else {
        egui::Options::default().max_passes
    };
    if ctx.options(|o| o.max_passes) != passes {
        ctx.options_mut(|o| o.max_passes = passes);
    }
}

/// What the layout remembers between frames.
#[derive(Debug, Clone)]
pub struct LayoutState {
    /// The panel shown in the medium drawer and under the narrow tab bar.
    pub tab: PanelName,
    /// Whether the medium drawer is open.
    pub drawer_open: bool,
    /// The class whose style is applied.
    styled: Option<WidthClass>,
    /// Where things were in the last frame.
    pub last: Layout,
    /// Being filled in this frame.
    pub(super) current: Layout,
    /// The wide layout's side panels' widths in the last pass (points).
    side_widths: [f32; 2],
}

impl Default for LayoutState {
    fn default() -> Self {
        Self {
            tab: PanelName::Joints,
            drawer_open: true,
            styled: None,
            last: Layout::default(),
            current: Layout::default(),
            side_widths: [0.0; 2],
        }
    }
}

/// The style of a class: [`MIN_TEXT`] for the smallest text everywhere; in the touch classes
/// larger text and [`TOUCH_TARGET`]-high controls with more room between them.
pub fn style_class(style: &mut egui::Style, class: WidthClass) {
    use egui::{FontFamily, FontId, TextStyle};
    let sizes: [(TextStyle, f32, FontFamily); 5] = if class.touch() {
        [
            (TextStyle::Small, 12.0, FontFamily::Proportional),
            (TextStyle::Body, 14.0, FontFamily::Proportional),
            (TextStyle::Button, 14.0, FontFamily::Proportional),
            (TextStyle::Monospace, 13.0, FontFamily::Monospace),
            (TextStyle::Heading, 18.0, FontFamily::Proportional),
        ]
    } else {
        [
            (TextStyle::Small, 12.0, FontFamily::Proportional),
            (TextStyle::Body, 12.5, FontFamily::Proportional),
            (TextStyle::Button, 12.5, FontFamily::Proportional),
            (TextStyle::Monospace, 12.0, FontFamily::Monospace),
            (TextStyle::Heading, 18.0, FontFamily::Proportional),
        ]
    };
    for (text_style, size, family) in sizes {
        style.text_styles.insert(text_style, FontId::new(size, family));
    }
    let defaults = egui::style::Spacing::default();
    if class.touch() {
        style.spacing.interact_size.y = TOUCH_TARGET;
        style.spacing.item_spacing = egui::vec2(8.0, 6.0);
        style.spacing.button_padding = egui::vec2(8.0, 4.0);
        style.spacing.icon_width = 20.0;
        style.spacing.icon_width_inner = 12.0;
        style.spacing.combo_height = 320.0;
    } else {
        style.spacing.interact_size.y = defaults.interact_size.y;
        style.spacing.item_spacing = defaults.item_spacing;
        style.spacing.button_padding = defaults.button_padding;
        style.spacing.icon_width = defaults.icon_width;
        style.spacing.icon_width_inner = defaults.icon_width_inner;
        style.spacing.combo_height = defaults.combo_height;
    }
}

impl JaclabApp {
    /// Where things were on screen in the last frame.
    pub fn layout(&self) -> &Layout {
        &self.layout.last
    }

    /// `window.jaclab.layout()` as JSON text.
    pub fn layout_json(&self) -> String {
        self.layout.last.to_json(self.layout.drawer_open).to_string()
    }

    /// Lays out the frame for the window's class: panels, then the 3-D view in what is left.
    pub(super) fn lay_out(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let screen = ui.max_rect();
        let class = WidthClass::of(screen.width());
        if self.layout.styled != Some(class) {
            ui.ctx().all_styles_mut(|style| style_class(style, class));
            self.layout.styled = Some(class);
            // The new sizes apply from the next pass on: in the first frames that pass is laid
            // out again before it is shown (the first frame's title bar was 11 points taller,
            // and the view was drawn at two sizes), later in the next frame.
            if ui.ctx().cumulative_frame_nr() < SETTLING_FRAMES {
                ui.ctx().request_discard("the width class's style");
            }
            ui.ctx().request_repaint();
        }
        self.layout.current = Layout { width: screen.width(), height: screen.height(), class, ..Layout::default() };
        if self.lesson.is_none() && self.layout.tab == PanelName::Lesson {
            self.layout.tab = PanelName::Joints;
        }
        if self.embedded() {
            self.embedded_layout(ui, frame);
        } else {
            self.title_bar(ui, class);
            match class {
                WidthClass::Wide => self.wide(ui, frame),
                WidthClass::Medium => self.medium(ui, frame),
                WidthClass::Narrow => self.narrow(ui, frame),
            }
        }
        self.layout.last = self.layout.current.clone();
    }

    fn title_bar(&mut self, ui: &mut egui::Ui, class: WidthClass) {
        egui::Panel::top("title").frame(self.panel_frame(ui, false)).show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                if class == WidthClass::Narrow {
                    let title = ui.strong("Jacobian Lab");
                    super::access::role(&title, egui::accesskit::Role::Heading);
                    title.ctx.accesskit_node_builder(title.id, |n| n.set_level(1));
                } else {
                    super::access::heading(ui, "Jacobian Lab", 1);
                }
                ui.label(format!("{} · {} DOF", self.robot.chain.name(), self.robot.chain.dof_count()));
                if let Some(error) = &self.error {
                    ui.colored_label(ui.visuals().error_fg_color, error);
                }
                if ui.button("keys ?").on_hover_text("the keyboard shortcuts (?)").clicked() {
                    self.shortcuts = !self.shortcuts;
                }
                if class == WidthClass::Medium {
                    let label = if self.layout.drawer_open { "hide panels" } else { "show panels" };
                    if ui.button(label).on_hover_text("the drawer of panels beside the view").clicked() {
                        self.layout.drawer_open = !self.layout.drawer_open;
                    }
                }
            });
        });
    }

    /// Whether this frame's controls are sized for fingers (medium and narrow).
    pub(super) fn touch_layout(&self) -> bool {
        self.layout.current.class.touch()
    }

    /// In the touch classes, slider rails as wide as the panel allows while the longest of
    /// `labels` and the value box still fit beside them (wide keeps egui's compact rails).
    pub(super) fn fit_sliders<'a>(&self, ui: &mut egui::Ui, labels: impl IntoIterator<Item = &'a str>) {
        if !self.touch_layout() {
            return;
        }
        let font = egui::TextStyle::Body.resolve(ui.style());
        let color = ui.visuals().text_color();
        let label = labels
            .into_iter()
            .map(|text| ui.fonts_mut(|f| f.layout_no_wrap(text.to_owned(), font.clone(), color).size().x))
            .fold(0.0_f32, f32::max);
        let spacing = ui.spacing().item_spacing.x;
        let value_box = 64.0;
        ui.spacing_mut().slider_width = (ui.available_width() - label - value_box - 3.0 * spacing).clamp(80.0, 420.0);
    }

    /// One panel's contents.
    fn panel_contents(&mut self, ui: &mut egui::Ui, name: PanelName) {
        let region = egui::UiBuilder::new()
            .accessibility_role(egui::accesskit::Role::Region)
            .accessibility_label(format!("{} panel", name.region()));
        ui.scope_builder(region, |ui| self.panel_contents_in(ui, name));
    }

    fn panel_contents_in(&mut self, ui: &mut egui::Ui, name: PanelName) {
        match name {
            PanelName::Lesson => self.lesson_panel(ui),
            PanelName::Robot => self.robot_panel(ui),
            PanelName::Joints => self.joints_panel(ui),
            PanelName::Jacobian => {
                self.jacobian_panel(ui);
                ui.separator();
                self.export_panel(ui);
            }
            PanelName::Singularities => self.singularities_panel(ui),
            PanelName::Move => self.rate_panel(ui),
        }
    }

    /// Panels one after the other in one scrolling column; each reports its visible part.
    fn column(&mut self, ui: &mut egui::Ui, names: &[PanelName]) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            for (i, name) in names.iter().enumerate() {
                if i > 0 {
                    ui.separator();
                }
                let rect = ui.scope(|ui| self.panel_contents(ui, *name)).response.rect;
                let visible = rect.intersect(ui.clip_rect());
                self.layout.current.panel(*name, visible);
            }
        });
    }

    /// The panels shown as tabs (the lesson's only while one is open).
    fn tabs(&self) -> Vec<PanelName> {
        PanelName::ALL.into_iter().filter(|p| *p != PanelName::Lesson || self.lesson.is_some()).collect()
    }

    fn wide(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let left = egui::Panel::left("robot").resizable(true).frame(self.panel_frame(ui, false)).show(ui, |ui| {
            if self.lesson.is_some() {
                self.column(ui, &[PanelName::Lesson, PanelName::Robot, PanelName::Joints]);
            } else {
                self.column(ui, &[PanelName::Robot, PanelName::Joints]);
            }
        });
        let right = egui::Panel::right("jacobian").resizable(true).frame(self.panel_frame(ui, false)).show(ui, |ui| {
            self.column(ui, &[PanelName::Jacobian, PanelName::Singularities, PanelName::Move]);
        });
        // A side panel grows to its content a pass after the content is laid out. In the first
        // frames that pass is laid out again before it is shown, so the page does not show the
        // panels and the view at one size and a frame later at another (and the view is not
        // drawn twice, at two sizes). Only then: a second pass repeats what a frame does once
        // (the resolved-rate step, a played motion, a map's or a search's slice, the input), so
        // a width that changes later (another robot, a wider table) still takes a frame.
        let widths = [left.response.rect.width(), right.response.rect.width()];
        let grew = widths.iter().zip(self.layout.side_widths).any(|(w, before)| (w - before).abs() > 0.5);
        self.layout.side_widths = widths;
        let no_input = ui.input(|i| {
            !i.pointer.any_down()
                && i.events.iter().all(|e| matches!(e, egui::Event::PointerMoved(_) | egui::Event::PointerGone))
        });
        if grew && no_input && ui.ctx().cumulative_frame_nr() < SETTLING_FRAMES {
            ui.ctx().request_discard("a side panel took its content's width");
        }
        self.windows(ui.ctx());
        egui::CentralPanel::default().frame(self.panel_frame(ui, true)).show(ui, |ui| self.view(ui, frame));
    }

    /// The tab buttons, `width` points each (or as wide as their labels).
    fn tab_bar(&mut self, ui: &mut egui::Ui, width: Option<f32>) {
        for name in self.tabs() {
            let button = egui::Button::selectable(self.layout.tab == name, name.title());
            let response = match width {
                Some(w) => ui.add_sized([w, TOUCH_TARGET + 4.0], button),
                None => ui.add(button),
            };
            if response.clicked() {
                self.layout.tab = name;
            }
            self.layout.current.tabs[name.index()] = Some(response.rect);
        }
    }

    /// The shown tab's panel, scrolling in what is left of `ui`.
    fn tab_panel(&mut self, ui: &mut egui::Ui) {
        let name = self.layout.tab;
        let output = egui::ScrollArea::vertical()
            .id_salt(("tab", name.key()))
            .auto_shrink([false, false])
            .show(ui, |ui| self.panel_contents(ui, name));
        self.layout.current.panel(name, output.inner_rect);
    }

    fn medium(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let width = (ui.max_rect().width() * 0.38).clamp(320.0, 460.0);
        if self.layout.drawer_open {
            egui::Panel::right("drawer").resizable(false).exact_size(width).frame(self.panel_frame(ui, false)).show(
                ui,
                |ui| {
                    ui.horizontal_wrapped(|ui| self.tab_bar(ui, None));
                    ui.separator();
                    self.tab_panel(ui);
                },
            );
        }
        self.windows(ui.ctx());
        egui::CentralPanel::default().frame(self.panel_frame(ui, true)).show(ui, |ui| self.view(ui, frame));
    }

    fn narrow(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let height = (ui.ctx().content_rect().height() * NARROW_VIEW_SHARE).round();
        egui::Panel::top("view")
            .resizable(false)
            .exact_size(height)
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.view(ui, frame));
        egui::Panel::top("tabs").resizable(false).frame(self.panel_frame(ui, false)).show(ui, |ui| {
            ui.horizontal(|ui| {
                let gap = ui.spacing().item_spacing.x;
                let count = self.tabs().len() as f32;
                let each = ((ui.available_width() - gap * (count - 1.0)) / count).floor();
                self.tab_bar(ui, Some(each));
            });
        });
        self.windows(ui.ctx());
        egui::CentralPanel::default().frame(self.panel_frame(ui, true)).show(ui, |ui| self.tab_panel(ui));
    }

    /// `&embed=1`: the lesson panel and the 3-D view only, side by side from 640 points wide,
    /// else the view above the lesson.
    fn embedded_layout(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let screen = ui.max_rect();
        let lesson = |app: &mut Self, ui: &mut egui::Ui| {
            let output = egui::ScrollArea::vertical()
                .id_salt("embedded lesson")
                .auto_shrink([false, false])
                .show(ui, |ui| app.lesson_panel(ui));
            app.layout.current.panel(PanelName::Lesson, output.inner_rect);
        };
        if screen.width() >= 640.0 {
            let width = (screen.width() * 0.42).clamp(300.0, 520.0);
            egui::Panel::left("lesson")
                .resizable(false)
                .exact_size(width)
                .frame(self.panel_frame(ui, false))
                .show(ui, |ui| lesson(self, ui));
        } else {
            let height = (ui.ctx().content_rect().height() * 0.45).round();
            egui::Panel::top("view").resizable(false).exact_size(height).frame(egui::Frame::NONE).show(ui, |ui| {
                self.view(ui, frame);
            });
            egui::CentralPanel::default().frame(self.panel_frame(ui, true)).show(ui, |ui| lesson(self, ui));
            return;
        }
        egui::CentralPanel::default().frame(self.panel_frame(ui, true)).show(ui, |ui| self.view(ui, frame));
    }

    /// A panel's frame: egui's own (`central` or side/top), its fill left to the frame's clear
    /// colour, which is the same colour, where the runner paints it (`clear_paints_panels`):
    /// the same picture with one full-screen fill less per frame, which a software renderer
    /// feels (benches/README.md).
    fn panel_frame(&self, ui: &egui::Ui, central: bool) -> egui::Frame {
        let frame =
            if central { egui::Frame::central_panel(ui.style()) } else { egui::Frame::side_top_panel(ui.style()) };
        if self.clear_paints_panels { frame.fill(egui::Color32::TRANSPARENT) } else { frame }
    }

    /// The floating windows (side-by-side Jacobians, define a robot, the map, the lesson editor).
    fn windows(&mut self, ctx: &egui::Context) {
        self.compare_window(ctx);
        self.define_window(ctx);
        self.map_window(ctx);
        self.lesson_editor_window(ctx);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_follow_the_width() {
        assert_eq!(WidthClass::of(1920.0), WidthClass::Wide);
        assert_eq!(WidthClass::of(1280.0), WidthClass::Wide);
        assert_eq!(WidthClass::of(1279.9), WidthClass::Medium);
        assert_eq!(WidthClass::of(768.0), WidthClass::Medium);
        assert_eq!(WidthClass::of(767.0), WidthClass::Narrow);
        assert_eq!(WidthClass::of(390.0), WidthClass::Narrow);
    }

    #[test]
    fn no_text_is_under_the_minimum_and_touch_controls_are_finger_sized() {
        for class in [WidthClass::Wide, WidthClass::Medium, WidthClass::Narrow] {
            let mut style = egui::Style::default();
            style_class(&mut style, class);
            for (text_style, font) in &style.text_styles {
                assert!(font.size >= MIN_TEXT, "{class:?}: {text_style:?} is {} points", font.size);
            }
            if class.touch() {
                assert!(style.spacing.interact_size.y >= TOUCH_TARGET, "{class:?}");
            }
        }
    }

    #[test]
    fn the_contract_names_every_panel() {
        let mut layout = Layout { width: 390.0, height: 844.0, class: WidthClass::Narrow, ..Layout::default() };
        layout.view = egui::Rect::from_min_size(egui::pos2(0.0, 30.0), egui::vec2(390.0, 422.0));
        layout.panel(PanelName::Joints, egui::Rect::from_min_size(egui::pos2(0.0, 500.0), egui::vec2(390.0, 344.0)));
        let json = layout.to_json(true);
        assert_eq!(json["class"], "narrow");
        assert_eq!(json["view"], json!([0.0, 30.0, 390.0, 422.0]));
        assert_eq!(json["panels"]["joints"], json!([0.0, 500.0, 390.0, 344.0]));
        for name in ["lesson", "robot", "jacobian", "singularities", "move"] {
            assert!(json["panels"][name].is_null(), "{name}");
        }
        assert_eq!(json["drawer"], false, "no drawer in the narrow layout");
        for (i, name) in PanelName::ALL.into_iter().enumerate() {
            assert_eq!(name.index(), i, "{name:?}");
        }
    }
}
