//! The app in a test window and whole-screen snapshots (tests/app.rs, tests/lessons.rs).

use eframe::egui;
use egui_kittest::Harness;
use jaclab::app::JaclabApp;

/// The app in a window of `width` × `height` points, its 3-D view without MSAA.
pub fn harness_sized(width: f32, height: f32) -> Harness<'static, JaclabApp> {
    Harness::builder()
        .with_size(egui::vec2(width, height))
        .wgpu()
        .build_eframe(|cc| JaclabApp::with_samples(cc, 1).unwrap())
}

/// Renders the whole window and compares it with `tests/snapshots/NAME.png`.
pub fn screen_snapshot(h: &mut Harness<'_, JaclabApp>, name: &str) {
    let image = h.render().unwrap();
    let (width, height) = (image.width(), image.height());
    let image = jaclab::render::RenderedImage { width, height, rgba: image.into_raw(), missing_meshes: Vec::new() };
    let dir = super::snapshot::snapshot_dir();
    super::snapshot::check_snapshot(&dir, name, &image, super::snapshot::updating()).unwrap();
}
