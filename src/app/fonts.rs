//! The app's fonts, compiled in: egui's defaults (Ubuntu Light for text, Hack for code, the
//! `egui-icons` glyphs) without the font tables egui never reads (`assets/fonts/slim_fonts.py`:
//! 35 kB less gzipped in the web bundle, the same glyphs and pixels), and a fallback for formulas
//! and lesson texts. egui's default fonts lack most of the note's notation (`ξ̂`, `ᵢ`, `⁻¹`,
//! `ˢ`, `⋯`, `∨`, arrows), so a subset of DejaVu Sans Mono with those Unicode ranges
//! (`assets/fonts/README.md`, 92 KB) comes after them in both families.

use std::collections::BTreeMap;
use std::sync::Arc;

use eframe::egui::{self, FontData, FontDefinitions, FontFamily, FontTweak};

/// Ubuntu Light (the Ubuntu Font Licence's "derivative" naming, `assets/fonts/`).
const UBUNTU_LIGHT: &[u8] = include_bytes!("../../assets/fonts/Ubuntu-Light-derivative.ttf");
/// Hack Regular.
const HACK_REGULAR: &[u8] = include_bytes!("../../assets/fonts/Hack-Regular.ttf");
/// The five icons of `egui::special_emojis`, as egui ships them.
const EGUI_ICONS: &[u8] = include_bytes!("../../assets/fonts/egui-icons.ttf");
/// The formula fallback, a subset of DejaVu Sans Mono.
const MATH_FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSansMono-math.ttf");

/// egui's default font definitions (`epaint`'s with its `default_fonts` feature, which this
/// crate turns off so that the fonts are not compiled in twice) with the formula fallback last
/// in both families: glyphs the default fonts have keep their look.
pub fn definitions() -> FontDefinitions {
    let font_data = BTreeMap::from([
        ("Hack".to_owned(), Arc::new(FontData::from_static(HACK_REGULAR))),
        ("Ubuntu-Light".to_owned(), Arc::new(FontData::from_static(UBUNTU_LIGHT))),
        (
            "egui-icons".to_owned(),
            Arc::new(FontData::from_static(EGUI_ICONS).tweak(FontTweak { scale: 0.90, ..Default::default() })),
        ),
        ("jaclab-math".to_owned(), Arc::new(FontData::from_static(MATH_FONT))),
    ]);
    let family = |fonts: &[&str]| fonts.iter().map(|name| (*name).to_owned()).collect::<Vec<_>>();
    let families = BTreeMap::from([
        (FontFamily::Monospace, family(&["Hack", "Ubuntu-Light", "egui-icons", "jaclab-math"])),
        (FontFamily::Proportional, family(&["Ubuntu-Light", "egui-icons", "jaclab-math"])),
    ]);
    FontDefinitions { font_data, families }
}

/// Gives `ctx` the app's fonts ([`definitions`]).
pub fn install(ctx: &egui::Context) {
    ctx.set_fonts(definitions());
}
