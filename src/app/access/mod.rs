//! Accessibility: what a screen reader and a keyboard-only user get.
//!
//! egui builds an AccessKit tree of the widgets every pass. Natively eframe hands it to the
//! operating system (`accesskit` feature); on the web this module mirrors it into a parallel DOM
//! over the canvas (`web_mirror`, from the pure mapping in [`aria`]) and routes the browser's
//! focus, clicks, keys and typing back into egui as AccessKit action requests and key events.
//!
//! - [`aria`]: AccessKit nodes → ARIA elements (roles, names, values, states), and the keys of
//!   a slider;
//! - [`announce`]: the polite live region's messages, rate-limited while something is dragged;
//! - `narration`: what the app announces (rank changes, lesson steps, answers, robots) and the
//!   description of the 3-D view;
//! - [`AccessPlugin`]: the egui plugin that feeds the mirror, injects its requests, and draws
//!   the keyboard focus ring;
//! - helpers that give widgets their roles and names ([`heading`], [`name`], [`role`]).

pub mod announce;
pub mod aria;
pub mod narration;
pub mod table;
#[cfg(target_arch = "wasm32")]
pub(super) mod web_mirror;

use eframe::egui;
use egui::accesskit::{Live, Role};

pub use announce::Announcer;

/// The id of the polite live region's node.
pub const LIVE_REGION: &str = "jaclab live region";

/// The keyboard shortcuts, as the `?` window lists them: (keys, what they do).
pub const SHORTCUTS: [(&str, &str); 13] = [
    ("Tab / Shift+Tab", "next / previous control"),
    ("Enter, Space", "press a button, tick a box, pick a choice"),
    ("← → ↑ ↓", "step a slider (Shift: finer; PageUp / PageDown: coarser; Home / End: its limits)"),
    ("Escape", "close a window or a list"),
    ("?", "this list of shortcuts"),
    ("3-D view: ← → ↑ ↓", "orbit"),
    ("3-D view: Shift + arrows", "pan"),
    ("3-D view: + / −", "zoom in / out"),
    ("3-D view: 0", "reset the camera"),
    ("construction mode: ← / →", "previous / next column (when no control has the focus)"),
    ("lesson: Alt+← / Alt+→", "previous / next step"),
    ("matrix: Enter on a column header", "light that joint in the view"),
    ("map: ← → ↑ ↓", "move its two joints a cell"),
];

/// Gives the widget `response` the role `role` in the accessibility tree.
pub fn role(response: &egui::Response, role: Role) {
    response.ctx.accesskit_node_builder(response.id, |node| node.set_role(role));
}

/// Names the widget `response` for a screen reader (an icon button: "◀" reads "previous step").
pub fn name(response: egui::Response, name: &str) -> egui::Response {
    response.ctx.accesskit_node_builder(response.id, |node| node.set_label(name));
    response
}

/// A heading at `level` (1 the page's title, 2 a panel's, 3 a section's): it looks like
/// `ui.heading` and is a heading for a screen reader.
pub fn heading(ui: &mut egui::Ui, text: &str, level: usize) -> egui::Response {
    let response = if level <= 2 { ui.heading(text) } else { ui.strong(text) };
    response.ctx.accesskit_node_builder(response.id, |node| {
        node.set_role(Role::Heading);
        node.set_level(level);
        node.set_label(text);
    });
    response
}

/// The polite live region: a node with no pixels whose text is `message` (the newest
/// announcement); screen readers read it when it changes.
pub fn live_region(ui: &mut egui::Ui, message: &str) {
    let id = egui::Id::unique(LIVE_REGION);
    let response =
        ui.interact(egui::Rect::from_min_size(ui.max_rect().left_bottom(), egui::Vec2::ZERO), id, egui::Sense::hover());
    response.ctx.accesskit_node_builder(response.id, |node| {
        node.set_role(Role::Status);
        node.set_live(Live::Polite);
        node.set_label("announcements");
        node.set_value(message);
    });
}

/// The web mirror's size and cost: `{elements, update_ms}` (the elements in the page and the
/// milliseconds its last update took, mapping and DOM changes), `null` natively, where eframe
/// hands the tree to the operating system.
pub fn mirror_json() -> serde_json::Value {
    #[cfg(target_arch = "wasm32")]
    if let Some((elements, ms)) = web_mirror::stats() {
        return serde_json::json!({ "elements": elements, "update_ms": ms });
    }
    serde_json::Value::Null
}

/// Where the keyboard is: set from the input of each pass (a Tab, an arrow key or a request from
/// assistive technology turns the focus ring on; a pointer press turns it off).
#[derive(Debug, Default, Clone, Copy)]
struct KeyboardMode(bool);

/// The egui plugin of this module: feeds the web mirror with each pass's tree and hands its
/// requests to egui (web), and draws a focus ring around the focused widget while the keyboard
/// is in use (web and native).
pub struct AccessPlugin {
    keyboard: KeyboardMode,
}

impl AccessPlugin {
    /// The plugin; [`install`] adds it.
    fn new() -> Self {
        Self { keyboard: KeyboardMode(false) }
    }
}

/// Turns the accessibility tree on for `ctx` and adds the plugin (once per context).
pub fn install(ctx: &egui::Context) {
    ctx.enable_accesskit();
    ctx.add_plugin(AccessPlugin::new());
}

/// The colour of the focus ring on `visuals` (at least 3:1 against the panels: checked by
/// `theme`'s tests).
pub fn focus_ring_color(visuals: &egui::Visuals) -> egui::Color32 {
    if visuals.dark_mode { egui::Color32::from_rgb(255, 214, 10) } else { egui::Color32::from_rgb(0, 70, 200) }
}

impl egui::Plugin for AccessPlugin {
    fn debug_name(&self) -> &'static str {
        "jaclab accessibility"
    }

    fn input_hook(&mut self, _ctx: &egui::Context, input: &mut egui::RawInput) {
        #[cfg(target_arch = "wasm32")]
        web_mirror::feed(input);
        for event in &input.events {
            match event {
                egui::Event::Key {
                    key: egui::Key::Tab | egui::Key::ArrowDown | egui::Key::ArrowUp,
                    pressed: true,
                    ..
                }
                | egui::Event::AccessKitActionRequest(_) => self.keyboard.0 = true,
                egui::Event::PointerButton { pressed: true, .. } | egui::Event::Touch { .. } => self.keyboard.0 = false,
                _ => {}
            }
        }
    }

    fn on_end_pass(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if !self.keyboard.0 || !ctx.input(|i| i.focused) {
            return;
        }
        let Some(id) = ctx.memory(|m| m.focused()) else { return };
        let Some(response) = ctx.read_response(id) else { return };
        let color = focus_ring_color(&ctx.global_style().visuals);
        let painter =
            ctx.layer_painter(egui::LayerId::new(egui::Order::Tooltip, egui::Id::unique("jaclab focus ring")));
        let rect = response.rect.expand(2.0).intersect(ctx.content_rect());
        painter.rect_stroke(rect, 3.0, egui::Stroke::new(2.5, color), egui::StrokeKind::Outside);
    }

    fn output_hook(&mut self, _ctx: &egui::Context, output: &mut egui::FullOutput) {
        // (egui calls this at the end of every pass, also of one it discards and runs again
        // (a panel that changed size): only the pass it shows is mirrored. The condition is
        // egui's own for another pass; where it misjudges, the repaint asked for mirrors the
        // tree in the next frame.)
        #[cfg(target_arch = "wasm32")]
        {
            let platform = &output.platform_output;
            let another_pass =
                platform.requested_discard() && platform.num_completed_passes < _ctx.options(|o| o.max_passes.get());
            if another_pass {
                _ctx.request_repaint();
            } else if let Some(update) = platform.accesskit_update.as_ref() {
                web_mirror::apply(update, _ctx);
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        let _ = output;
    }
}
