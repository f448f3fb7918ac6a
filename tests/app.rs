//! The app, driven like a user would (egui_kittest on a wgpu device): sliders found by role and
//! label, buttons by label, read-outs by their text.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use jaclab::app::JaclabApp;

fn harness() -> Harness<'static, JaclabApp> {
    Harness::builder().with_size(egui::vec2(1500.0, 950.0)).wgpu().build_eframe(|cc| JaclabApp::new(cc).unwrap())
}

fn cell(h: &Harness<'_, JaclabApp>, r: usize, c: usize) -> String {
    let value = h.state().jacobian().unwrap()[(r, c)];
    format!("{:+.4}", if value.abs() < 5e-5 { 0.0 } else { value })
}

#[test]
fn moving_a_joint_slider_changes_the_matrix() {
    let mut h = harness();
    h.run();
    let before = cell(&h, 0, 1);
    assert!(h.query_all_by_label(&before).next().is_some(), "matrix shows {before}");
    h.get_by_role_and_label(Role::Slider, "q2").set_value_accesskit(1.2);
    h.run();
    assert_eq!(h.state().state().q[1], 1.2);
    let after = cell(&h, 0, 1);
    assert_ne!(before, after);
    assert!(h.query_all_by_label(&after).next().is_some(), "matrix shows {after}");
    assert!(h.query_by_label_contains("[v; ω], linear first").is_some());
}

#[test]
fn a_singular_preset_shows_the_warning_and_the_pattern() {
    let mut h = harness();
    h.run();
    assert!(h.query_by_label_contains("regular").is_some());
    h.get_by_label("wrist").click();
    h.run();
    assert_eq!(h.state().state().q[4], 0.0);
    assert!(h.query_by_label_contains("Kinematic singularity").is_some());
    assert!(h.query_by_label_contains("collinear-revolute: q4, q6").is_some());
    assert!(h.query_by_label_contains("condition number infinite").is_some());
}

#[test]
fn every_kind_and_overlay_draws_and_representation_singularities_are_named() {
    let mut h = harness();
    h.run();
    for kind in ["spatial", "body", "geometric", "analytical-zyz", "analytical-rpy"] {
        h.get_by_label("kind").click();
        h.run();
        h.get_by_label(kind).click();
        h.run();
        assert_eq!(h.state().state().kind.name(), kind);
    }
    for overlay in ["frames", "link frames", "screw axes", "force ellipsoid", "twist arrows"] {
        h.get_by_label(overlay).click();
        h.run();
    }
    // The planar arm's tool z stays on base z: ZYZ θ = 0, a representation singularity.
    h.get_by_label("robot").click();
    h.run();
    h.get_by_label("planar2r").click();
    h.run();
    h.get_by_label("kind").click();
    h.run();
    h.get_by_label("analytical-zyz").click();
    h.run();
    assert!(h.query_by_label_contains("Euler-angle representation singularity").is_some());
    assert!(h.query_by_label_contains("not of the arm").is_some());
}

#[test]
fn resolved_rate_moves_the_tool_along_the_desired_direction() {
    let mut h = harness();
    h.run();
    let start = h.state().state().q.clone();
    let p0 = jaclab::robots::builtin::find("puma560").unwrap().chain(&[]).unwrap().base_from_tool(&start).unwrap();
    h.get_by_role_and_label(Role::Slider, "vx (m/s)").set_value_accesskit(0.1);
    h.run();
    h.get_by_label("run").click();
    for _ in 0..30 {
        h.step();
    }
    h.get_by_label("stop").click();
    h.run();
    assert!(!h.state().rate().running);
    let q = h.state().state().q.clone();
    assert_ne!(q, start);
    let p1 = jaclab::robots::builtin::find("puma560").unwrap().chain(&[]).unwrap().base_from_tool(&q).unwrap();
    let moved = p1.translation.vector - p0.translation.vector;
    assert!(moved.x > 0.01, "tool moved by {moved}");
    assert!(moved.y.abs() < 0.1 * moved.x && moved.z.abs() < 0.1 * moved.x, "mostly along x: {moved}");
    assert!(h.state().rate().history.len() >= 20);
    assert!(h.query_by_label_contains("peak").is_some());
}
