//! The app's colours: egui's dark and light themes (the browser's or system's
//! `prefers-color-scheme` picks one) made to meet WCAG 2.2 AA contrast, and a high-contrast
//! theme (white on black, yellow focus and selection) that meets AAA's 7:1 for text, checked by
//! this file's tests over the actual colours: text at least 4.5:1 (7:1) against every
//! background it is drawn on, and controls' boundaries and the focus ring at least 3:1 (4.5:1)
//! against the panels.

use eframe::egui::{self, Color32, Visuals};

/// WCAG's relative luminance of an sRGB colour (alpha ignored).
pub fn luminance(c: Color32) -> f64 {
    let channel = |v: u8| {
        let v = f64::from(v) / 255.0;
        if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
    };
    0.2126 * channel(c.r()) + 0.7152 * channel(c.g()) + 0.0722 * channel(c.b())
}

/// WCAG's contrast ratio of two colours, from 1 (the same) to 21 (black on white).
pub fn contrast(a: Color32, b: Color32) -> f64 {
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// The green of a right answer on `visuals` (4.5:1 or more against the panels).
pub fn success_color(visuals: &Visuals) -> Color32 {
    if visuals.dark_mode { Color32::from_rgb(90, 200, 110) } else { Color32::from_rgb(20, 110, 40) }
}

/// `visuals` with the contrast WCAG 2.2 AA asks for: controls get a boundary of at least 3:1
/// against the panel (egui's are a fill barely lighter than the panel), weak text and the
/// warning and error colours are made readable (4.5:1).
pub fn accessible(mut visuals: Visuals) -> Visuals {
    let dark = visuals.dark_mode;
    let boundary = if dark { Color32::from_gray(125) } else { Color32::from_gray(118) };
    for w in [&mut visuals.widgets.inactive, &mut visuals.widgets.hovered, &mut visuals.widgets.active] {
        w.bg_stroke.color = boundary;
        w.bg_stroke.width = w.bg_stroke.width.max(1.0);
    }
    visuals.widgets.hovered.bg_stroke.color = if dark { Color32::from_gray(200) } else { Color32::from_gray(60) };
    visuals.widgets.noninteractive.fg_stroke.color =
        if dark { Color32::from_gray(215) } else { Color32::from_gray(40) };
    visuals.widgets.inactive.fg_stroke.color = if dark { Color32::from_gray(225) } else { Color32::from_gray(30) };
    visuals.weak_text_color = Some(if dark { Color32::from_gray(165) } else { Color32::from_gray(90) });
    if dark {
        visuals.warn_fg_color = Color32::from_rgb(255, 170, 60);
        visuals.error_fg_color = Color32::from_rgb(255, 110, 110);
        visuals.hyperlink_color = Color32::from_rgb(120, 180, 255);
    } else {
        visuals.warn_fg_color = Color32::from_rgb(160, 80, 0);
        visuals.error_fg_color = Color32::from_rgb(190, 20, 20);
        visuals.hyperlink_color = Color32::from_rgb(0, 80, 200);
    }
    visuals.selection.bg_fill = if dark { Color32::from_rgb(60, 140, 230) } else { Color32::from_rgb(40, 100, 200) };
    visuals.selection.stroke.color = if dark { Color32::BLACK } else { Color32::WHITE };
    visuals
}

/// The high-contrast theme: white text and control outlines on black, yellow for focus,
/// hover, selection and a pressed control (black text on it). For `prefers-contrast: more`,
/// `forced-colors: active`, or the user's choice in the display settings. A pressed control
/// keeps white text (egui's strong text is the pressed control's) inside a thick yellow edge.
pub fn high_contrast() -> Visuals {
    let mut v = Visuals::dark();
    let (black, white, yellow) = (Color32::BLACK, Color32::WHITE, Color32::from_rgb(255, 230, 0));
    v.panel_fill = black;
    v.window_fill = black;
    v.extreme_bg_color = black;
    v.faint_bg_color = Color32::from_gray(30);
    v.code_bg_color = Color32::from_gray(30);
    v.window_stroke = egui::Stroke::new(1.5, white);
    v.weak_text_color = Some(Color32::from_gray(225));
    v.warn_fg_color = Color32::from_rgb(255, 200, 60);
    v.error_fg_color = Color32::from_rgb(255, 140, 140);
    v.hyperlink_color = Color32::from_rgb(130, 200, 255);
    v.widgets.noninteractive.bg_stroke = egui::Stroke::new(1.0, Color32::from_gray(200));
    v.widgets.noninteractive.fg_stroke = egui::Stroke::new(1.0, white);
    v.widgets.noninteractive.bg_fill = black;
    // A slider's rail is its inactive fill; the part up to the handle is filled in yellow.
    v.slider_trailing_fill = true;
    for w in [&mut v.widgets.inactive, &mut v.widgets.open] {
        w.bg_fill = Color32::from_gray(60);
        w.weak_bg_fill = black;
        w.bg_stroke = egui::Stroke::new(1.5, white);
        w.fg_stroke = egui::Stroke::new(1.5, white);
    }
    v.widgets.hovered.bg_fill = black;
    v.widgets.hovered.weak_bg_fill = black;
    v.widgets.hovered.bg_stroke = egui::Stroke::new(2.0, yellow);
    v.widgets.hovered.fg_stroke = egui::Stroke::new(1.5, yellow);
    v.widgets.active.bg_fill = black;
    v.widgets.active.weak_bg_fill = black;
    v.widgets.active.bg_stroke = egui::Stroke::new(3.0, yellow);
    v.widgets.active.fg_stroke = egui::Stroke::new(2.0, white);
    v.selection.bg_fill = yellow;
    v.selection.stroke = egui::Stroke::new(1.5, black);
    v
}

/// Whether `visuals` is the high-contrast theme.
pub fn is_high_contrast(visuals: &Visuals) -> bool {
    visuals.panel_fill == Color32::BLACK && visuals.text_color() == Color32::WHITE
}

/// Puts the accessible dark and light themes in `ctx`.
pub fn install(ctx: &egui::Context) {
    ctx.set_visuals_of(egui::Theme::Dark, accessible(Visuals::dark()));
    ctx.set_visuals_of(egui::Theme::Light, accessible(Visuals::light()));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `top` (premultiplied, as egui keeps colours) painted over the opaque `under`.
    fn over(top: Color32, under: Color32) -> Color32 {
        let a = f32::from(top.a()) / 255.0;
        let mix = |t: u8, u: u8| (f32::from(t) + f32::from(u) * (1.0 - a)).round().min(255.0) as u8;
        Color32::from_rgb(mix(top.r(), under.r()), mix(top.g(), under.g()), mix(top.b(), under.b()))
    }

    /// Every pair the app draws (foreground, background, what it is, the ratio it needs).
    fn pairs(v: &Visuals) -> Vec<(Color32, Color32, &'static str, f64)> {
        let mut out = Vec::new();
        for (bg, where_) in [
            (v.panel_fill, "panel"),
            (v.window_fill, "window"),
            (v.extreme_bg_color, "text field"),
            (over(v.faint_bg_color, v.panel_fill), "striped row"),
        ] {
            out.push((v.text_color(), bg, where_, 4.5));
            out.push((v.weak_text_color(), bg, where_, 4.5));
            out.push((v.strong_text_color(), bg, where_, 4.5));
            out.push((v.warn_fg_color, bg, where_, 4.5));
            out.push((v.error_fg_color, bg, where_, 4.5));
            out.push((success_color(v), bg, where_, 4.5));
            out.push((v.hyperlink_color, bg, where_, 4.5));
            out.push((crate::app::access::focus_ring_color(v), bg, where_, 3.0));
        }
        for w in [&v.widgets.inactive, &v.widgets.hovered, &v.widgets.active] {
            out.push((w.fg_stroke.color, w.weak_bg_fill, "button label on its button", 4.5));
            out.push((w.fg_stroke.color, w.bg_fill, "control text on its fill", 4.5));
            // A control's boundary: its outline (or its fill, where that is the contrast).
            let edge = if contrast(w.bg_stroke.color, v.panel_fill) >= contrast(w.weak_bg_fill, v.panel_fill) {
                w.bg_stroke.color
            } else {
                w.weak_bg_fill
            };
            out.push((edge, v.panel_fill, "control boundary on the panel", 3.0));
        }
        out.push((v.selection.stroke.color, v.selection.bg_fill, "selected text", 4.5));
        out.push((v.selection.bg_fill, v.panel_fill, "selected control on the panel", 3.0));
        out
    }

    #[test]
    fn contrast_follows_wcag_examples() {
        assert!((contrast(Color32::BLACK, Color32::WHITE) - 21.0).abs() < 1e-9);
        assert!((contrast(Color32::from_gray(118), Color32::WHITE) - 4.54).abs() < 0.01);
        assert_eq!(contrast(Color32::RED, Color32::RED), 1.0);
    }

    #[test]
    fn every_theme_meets_wcag_aa_contrast() {
        for (name, visuals) in [("dark", accessible(Visuals::dark())), ("light", accessible(Visuals::light()))] {
            let failing: Vec<String> = pairs(&visuals)
                .into_iter()
                .filter(|(fg, bg, _, need)| contrast(*fg, *bg) < *need)
                .map(|(fg, bg, what, need)| format!("{what}: {fg:?} on {bg:?} is {:.2}:1 < {need}", contrast(fg, bg)))
                .collect();
            assert!(failing.is_empty(), "{name} theme: {failing:#?}");
        }
    }

    #[test]
    fn the_high_contrast_theme_meets_aaa_text_contrast() {
        let v = high_contrast();
        assert!(is_high_contrast(&v) && !is_high_contrast(&accessible(Visuals::dark())));
        // AAA (1.4.6): text 7:1; here non-text boundaries and the focus ring 4.5:1 as well.
        let failing: Vec<String> = pairs(&v)
            .into_iter()
            .map(|(fg, bg, what, need)| (fg, bg, what, if need > 4.0 { 7.0 } else { 4.5 }))
            .filter(|(fg, bg, _, need)| contrast(*fg, *bg) < *need)
            .map(|(fg, bg, what, need)| format!("{what}: {fg:?} on {bg:?} is {:.2}:1 < {need}", contrast(fg, bg)))
            .collect();
        assert!(failing.is_empty(), "high contrast: {failing:#?}");
        // Every widget state keeps a visible boundary; hovering and pressing change more than hue.
        assert!(contrast(v.widgets.hovered.bg_stroke.color, v.panel_fill) >= 7.0);
        assert!(contrast(v.widgets.active.bg_stroke.color, v.panel_fill) >= 7.0);
        assert!(v.widgets.active.bg_stroke.width > v.widgets.inactive.bg_stroke.width);
    }

    #[test]
    fn egui_alone_does_not_meet_it() {
        // Why `accessible` exists: egui's own dark buttons are a fill barely lighter than the panel.
        let v = Visuals::dark();
        let w = &v.widgets.inactive;
        assert!(contrast(w.weak_bg_fill, v.panel_fill) < 3.0 && contrast(w.bg_stroke.color, v.panel_fill) < 3.0);
    }
}
