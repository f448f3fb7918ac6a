//! The fallback font for formulas and lesson texts: egui's default fonts lack most of the
//! note's notation (`ξ̂`, `ᵢ`, `⁻¹`, `ˢ`, `⋯`, `∨`, arrows), so a subset of DejaVu Sans Mono with
//! those Unicode ranges (`assets/fonts/`, 92 KB) is added after them in both families.

use eframe::egui;
use eframe::epaint::text::{FontInsert, FontPriority, InsertFontFamily};

/// The subset font, compiled in.
const MATH_FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSansMono-math.ttf");

/// Adds the fallback font to `ctx` (glyphs the default fonts have keep their look).
pub fn install(ctx: &egui::Context) {
    let families = [egui::FontFamily::Proportional, egui::FontFamily::Monospace]
        .into_iter()
        .map(|family| InsertFontFamily { family, priority: FontPriority::Lowest })
        .collect();
    ctx.add_font(FontInsert::new("jaclab-math", egui::FontData::from_static(MATH_FONT), families));
}
