//! The accessibility mirror's cost per frame on the wide UR5 screen (1500 × 950 points):
//! `Mirror::from_update`, the ARIA elements of one pass's AccessKit tree (what the web page's
//! mirror computes before it touches the DOM), and, for scale, a whole frame of the app with the
//! tree built (egui_kittest, no GPU view). Figures in benches/README.md.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use std::sync::{Arc, Mutex};

use criterion::{Criterion, criterion_group, criterion_main};
use eframe::egui;
use egui::accesskit::TreeUpdate;
use egui_kittest::Harness;
use jaclab::app::JaclabApp;
use jaclab::app::access::aria::Mirror;

/// Keeps each pass's tree (before the harness takes it).
struct Capture(Arc<Mutex<Option<TreeUpdate>>>);

impl egui::Plugin for Capture {
    fn debug_name(&self) -> &'static str {
        "capture the accesskit tree"
    }

    fn output_hook(&mut self, _ctx: &egui::Context, output: &mut egui::FullOutput) {
        *self.0.lock().unwrap() = output.platform_output.accesskit_update.clone();
    }
}

fn mirror(c: &mut Criterion) {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1500.0, 950.0))
        .build_eframe(|cc| JaclabApp::with_samples(cc, 1).unwrap());
    let tree = Arc::new(Mutex::new(None));
    h.ctx.add_plugin(Capture(tree.clone()));
    h.state_mut().set_json(r#"{"robot": "ur5"}"#).unwrap();
    h.run();
    let update = tree.lock().unwrap().clone().expect("a tree");
    let elements = Mirror::from_update(&update).elements.len();
    println!("wide UR5 screen: {} AccessKit nodes, {elements} mirror elements", update.nodes.len());
    c.bench_function("access/mirror_from_update_ur5_wide", |b| {
        b.iter(|| Mirror::from_update(std::hint::black_box(&update)))
    });
    c.bench_function("access/frame_ur5_wide_with_tree", |b| b.iter(|| h.step()));
}

criterion_group!(benches, mirror);
criterion_main!(benches);
