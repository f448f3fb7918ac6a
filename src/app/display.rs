//! How the app is shown to its user: the theme (the system's light or dark, light, dark, or
//! high contrast) and reduced motion. On the web the browser's `prefers-contrast: more` and
//! `forced-colors: active` start it in high contrast and `prefers-reduced-motion: reduce` with
//! reduced motion; the *keys and display* window changes them, and a link can carry
//! `theme=light|dark|high-contrast` and `motion=reduce|full` (written into the link only when
//! they differ from the system's).
//!
//! Reduced motion turns egui's animations off and makes the app's own animations jump: a snap
//! lands on the singular pose at once, the null-space preview and a played self-motion path
//! move in a few held steps instead of smoothly. Nothing in the app plays by itself: the
//! construction and self-motion only play when asked.

use eframe::egui;

use super::theme;

/// The theme asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ThemeChoice {
    /// The system's (or browser's) light or dark.
    #[default]
    System,
    /// Light.
    Light,
    /// Dark.
    Dark,
    /// White on black, yellow focus ([`theme::high_contrast`]).
    HighContrast,
}

impl ThemeChoice {
    /// Every choice, in the order offered.
    pub const ALL: [Self; 4] = [Self::System, Self::Light, Self::Dark, Self::HighContrast];

    /// The name in links and `state().display`.
    pub fn name(self) -> &'static str {
        match self {
            Self::System => "system",
            Self::Light => "light",
            Self::Dark => "dark",
            Self::HighContrast => "high-contrast",
        }
    }

    /// The choice named `text` (as [`ThemeChoice::name`] writes it).
    pub fn parse(text: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == text.trim())
    }

    fn label(self) -> &'static str {
        match self {
            Self::System => "as the system",
            Self::Light => "light",
            Self::Dark => "dark",
            Self::HighContrast => "high contrast",
        }
    }
}

/// The display preferences and what the system asked for.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Display {
    /// The theme shown.
    pub theme: ThemeChoice,
    /// Animations jump instead of moving.
    pub reduce_motion: bool,
    /// What the system asked for (the web page's media queries; nothing natively).
    system: (ThemeChoice, bool),
    /// What was last put into egui, so that the styles change only when this does.
    applied: Option<(ThemeChoice, bool)>,
}

impl Display {
    /// Preferences that follow `theme` and `reduce_motion` as the system's.
    pub fn with_system(theme: ThemeChoice, reduce_motion: bool) -> Self {
        Self { theme, reduce_motion, system: (theme, reduce_motion), applied: None }
    }

    /// The browser's media queries (web); the defaults natively.
    pub fn from_system() -> Self {
        #[cfg(target_arch = "wasm32")]
        {
            let contrast = super::web::media_matches("(prefers-contrast: more)")
                || super::web::media_matches("(forced-colors: active)");
            let theme = if contrast { ThemeChoice::HighContrast } else { ThemeChoice::System };
            Self::with_system(theme, super::web::media_matches("(prefers-reduced-motion: reduce)"))
        }
        #[cfg(not(target_arch = "wasm32"))]
        Self::default()
    }

    /// Puts the theme and the animation settings into `ctx` when they changed (or were never
    /// put into this context).
    pub fn apply(&mut self, ctx: &egui::Context) {
        let wanted = (self.theme, self.reduce_motion);
        if self.applied == Some(wanted) {
            return;
        }
        theme::install(ctx);
        match self.theme {
            ThemeChoice::System => ctx.set_theme(egui::ThemePreference::System),
            ThemeChoice::Light => ctx.set_theme(egui::ThemePreference::Light),
            ThemeChoice::Dark => ctx.set_theme(egui::ThemePreference::Dark),
            ThemeChoice::HighContrast => {
                ctx.set_visuals_of(egui::Theme::Dark, theme::high_contrast());
                ctx.set_theme(egui::ThemePreference::Dark);
            }
        }
        let animation_time = egui::Style::default().animation_time;
        let reduce = self.reduce_motion;
        ctx.all_styles_mut(|style| {
            style.animation_time = if reduce { 0.0 } else { animation_time };
            style.scroll_animation =
                if reduce { egui::style::ScrollAnimation::none() } else { egui::style::ScrollAnimation::default() };
        });
        self.applied = Some(wanted);
    }

    /// Forgets what was put into egui (a new context after the GPU was lost).
    pub fn forget_applied(&mut self) {
        self.applied = None;
    }

    /// The link's part for the preferences that differ from the system's (`&theme=…`,
    /// `&motion=…`), empty when they are the system's.
    pub fn hash_part(&self) -> String {
        let mut part = String::new();
        if self.theme != self.system.0 {
            part.push_str(&format!("&theme={}", self.theme.name()));
        }
        if self.reduce_motion != self.system.1 {
            part.push_str(if self.reduce_motion { "&motion=reduce" } else { "&motion=full" });
        }
        part
    }

    /// Applies a link's `theme` and `motion`; returns the keys it did not understand.
    pub fn apply_link(&mut self, theme: Option<&str>, motion: Option<&str>) -> Vec<String> {
        let mut problems = Vec::new();
        if let Some(text) = theme {
            match ThemeChoice::parse(text) {
                Some(choice) => self.theme = choice,
                None => problems.push(format!("theme ({text:?}: light, dark, high-contrast or system)")),
            }
        }
        match motion.map(str::trim) {
            None => {}
            Some("reduce") => self.reduce_motion = true,
            Some("full") => self.reduce_motion = false,
            Some(other) => problems.push(format!("motion ({other:?}: reduce or full)")),
        }
        problems
    }

    /// The display section of the keys and display window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        super::access::heading(ui, "Display", 3);
        ui.horizontal_wrapped(|ui| {
            ui.label("theme");
            for choice in ThemeChoice::ALL {
                ui.radio_value(&mut self.theme, choice, choice.label());
            }
        });
        ui.checkbox(&mut self.reduce_motion, "reduce motion")
            .on_hover_text("animations jump to their end; egui's own animations are off");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_carry_only_what_differs_from_the_system() {
        let mut d = Display::with_system(ThemeChoice::HighContrast, true);
        assert_eq!(d.hash_part(), "");
        d.theme = ThemeChoice::Light;
        d.reduce_motion = false;
        assert_eq!(d.hash_part(), "&theme=light&motion=full");
        let mut other = Display::default();
        assert!(other.apply_link(Some("light"), Some("full")).is_empty());
        assert_eq!((other.theme, other.reduce_motion), (ThemeChoice::Light, false));
        assert_eq!(other.apply_link(Some("neon"), Some("slow")).len(), 2);
        assert_eq!((other.theme, other.reduce_motion), (ThemeChoice::Light, false));
        for choice in ThemeChoice::ALL {
            assert_eq!(ThemeChoice::parse(choice.name()), Some(choice));
        }
    }

    #[test]
    fn applying_sets_the_theme_and_turns_animations_off() {
        let ctx = egui::Context::default();
        let mut d = Display { theme: ThemeChoice::HighContrast, reduce_motion: true, ..Default::default() };
        d.apply(&ctx);
        assert!(theme::is_high_contrast(&ctx.global_style().visuals));
        assert_eq!(ctx.global_style().animation_time, 0.0);
        d.theme = ThemeChoice::Light;
        d.reduce_motion = false;
        d.apply(&ctx);
        assert!(!ctx.global_style().visuals.dark_mode);
        assert!(ctx.global_style().animation_time > 0.0);
    }
}
