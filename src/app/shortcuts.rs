//! The keys that work wherever the focus is (Escape closes the top window, `?` lists the
//! shortcuts, Alt+← / Alt+→ step the lesson) and the keys and display window they open (the
//! shortcuts, the theme, reduced motion).

use eframe::egui;

use super::JaclabApp;
use super::access;

impl JaclabApp {
    /// Escape closes the topmost window (shortcuts, map, define, side by side), `?` toggles the
    /// shortcuts window, Alt+← / Alt+→ go to the previous / next lesson step.
    pub(super) fn global_keys(&mut self, ctx: &egui::Context) {
        // A `?` typed into a text field is text.
        let typing =
            ctx.memory(|m| m.focused()).is_some_and(|id| egui::text_edit::TextEditState::load(ctx, id).is_some());
        let (escape, question) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::Escape),
                i.key_pressed(egui::Key::Questionmark)
                    || i.events.iter().any(|e| matches!(e, egui::Event::Text(t) if t == "?")),
            )
        });
        // (By each key event's own modifiers.)
        let alt_left = ctx.input_mut(|i| i.consume_key(egui::Modifiers::ALT, egui::Key::ArrowLeft));
        let alt_right = ctx.input_mut(|i| i.consume_key(egui::Modifiers::ALT, egui::Key::ArrowRight));
        if escape {
            if self.shortcuts {
                self.shortcuts = false;
            } else if self.map.is_some() {
                self.map = None;
            } else if self.define.open {
                self.define.open = false;
            } else if self.compare {
                self.compare = false;
            }
        }
        if question && !typing {
            self.shortcuts = !self.shortcuts;
        }
        if let Some(step) = self.lesson.as_ref().map(|l| l.step) {
            let steps = self.lesson.as_ref().map_or(0, |l| l.lesson.len());
            if alt_left && step > 1 {
                let _ = self.go_to_step(step - 1);
            }
            if alt_right && step < steps {
                let _ = self.go_to_step(step + 1);
            }
        }
    }

    /// The window that lists the keyboard shortcuts (`?`, or the title bar's *keys* button).
    pub(super) fn shortcuts_window(&mut self, ctx: &egui::Context) {
        if !self.shortcuts {
            return;
        }
        let mut open = true;
        let display = &mut self.display;
        let quality = &mut self.quality;
        let window = egui::Window::new("Keys and display").open(&mut open).collapsible(false);
        // (Dragged anywhere: egui's title-bar drag widget is a button without a name.)
        window.drag_area(egui::WindowDrag::Anywhere).show(ctx, |ui| {
            access::heading(ui, "Keyboard shortcuts", 3);
            egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                for (keys, what) in access::SHORTCUTS {
                    ui.strong(keys);
                    ui.label(what);
                    ui.end_row();
                }
            });
            ui.separator();
            display.ui(ui);
            quality.ui(ui);
        });
        self.shortcuts &= open;
    }

    /// Whether the shortcuts window is open.
    pub fn shortcuts_open(&self) -> bool {
        self.shortcuts
    }
}
