//! Exploring singularities in the app (egui_kittest on a wgpu device): the snap button moves
//! the arm to the nearest singular pose and back, the self-motion slider moves the joints
//! with the tool still, and clicking the manipulability map moves its two joints.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use jaclab::app::JaclabApp;
use serde_json::Value;

mod common;

use common::screen::{harness_sized, screen_snapshot};

fn state(h: &Harness<'_, JaclabApp>) -> Value {
    serde_json::from_str(&h.state().state_json()).unwrap()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Steps until `done` holds (at most `frames` frames), then lets the app settle.
/// Steps frame by frame until the snap search has found its pose (it runs a slice per frame,
/// longer in a debug build) and the snap has started.
fn until_snap_found(h: &mut Harness<'_, JaclabApp>) {
    for _ in 0..200 {
        if !state(h)["snap"].is_null() {
            return;
        }
        h.step();
    }
    panic!("the snap search did not finish: {}", state(h));
}

fn step_until(h: &mut Harness<'_, JaclabApp>, frames: usize, done: impl Fn(&Value) -> bool) {
    for _ in 0..frames {
        if done(&state(h)) {
            break;
        }
        h.step();
    }
    assert!(done(&state(h)), "not reached: {}", state(h));
    h.run();
}

#[test]
fn the_snap_button_moves_to_the_nearest_singularity_and_back() {
    let mut h = harness_sized(1500.0, 1300.0);
    h.state_mut().set_json(r#"{"robot": "planar2r", "q": [0.3, 0.4]}"#).unwrap();
    h.run();
    h.get_by_label("snap to nearest singularity").click();
    until_snap_found(&mut h);
    let snap = &state(&h)["snap"];
    // The nearest singular pose of the two-link arm from q2 = 0.4 is q2 = 0 (stretched).
    let to = numbers(&snap["to"]);
    assert!((to[0] - 0.3).abs() < 1e-9 && to[1].abs() < 1e-9, "{to:?}");
    assert!((snap["distance"].as_f64().unwrap() - 0.4).abs() < 1e-9);
    step_until(&mut h, 200, |s| s["snap"]["t"] == 1.0);
    let s = state(&h);
    assert_eq!(numbers(&s["q"]), to);
    assert_eq!(s["singular"], true);
    // The lost direction: the tool cannot move along the stretched arm (x at q1 = 0.3).
    let lost = numbers(&s["snap"]["lost_direction"]);
    assert!((lost[0].abs() - 0.3f64.cos()).abs() < 1e-9 && (lost[1].abs() - 0.3f64.sin()).abs() < 1e-9, "{lost:?}");
    assert!(h.query_by_label_contains("lost direction [v; ω]").is_some());
    // The null-space preview moves the arm; turned off, the arm is back at the singular pose.
    h.get_by_label("null-space motion").click();
    for _ in 0..20 {
        h.step();
    }
    assert_ne!(numbers(&state(&h)["q"]), to, "the preview moves the joints");
    h.get_by_label("null-space motion").click();
    h.run();
    assert_eq!(numbers(&state(&h)["q"]), to);
    assert!(!state(&h)["snap"].is_null(), "turning the preview off keeps the snap");
    h.get_by_label("back").click();
    step_until(&mut h, 200, |s| s["snap"]["t"] == 0.0);
    assert_eq!(numbers(&state(&h)["q"]), [0.3, 0.4]);
    // Moving a joint by hand ends the snap.
    h.get_by_role_and_label(Role::Slider, "q2").set_value_accesskit(1.0);
    h.run();
    assert!(state(&h)["snap"].is_null());
}

#[test]
fn the_self_motion_slider_moves_the_elbow_and_keeps_the_tool() {
    let mut h = harness_sized(1500.0, 1300.0);
    h.state_mut().set_json(r#"{"robot": "panda", "q": [0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.6]}"#).unwrap();
    h.run();
    let chain = jaclab::robots::builtin::find("panda").unwrap().chain(&[]).unwrap();
    let start = numbers(&state(&h)["q"]);
    let tool = chain.base_from_tool(&start).unwrap();
    h.get_by_label("the tool pose").click();
    h.run();
    let motion = state(&h)["self_motion"].clone();
    assert_eq!(motion["rows"], "all");
    assert!(motion["poses"].as_u64().unwrap() > 100);
    assert!(motion["tool_drift"]["position"].as_f64().unwrap() <= 1e-9);
    let index = motion["index"].as_u64().unwrap() as f64;
    h.get_by_role_and_label(Role::Slider, "along the null space").set_value_accesskit(index + 80.0);
    h.run();
    let q = numbers(&state(&h)["q"]);
    let moved: f64 = q.iter().zip(&start).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    assert!(moved > 0.3, "the joints moved {moved}");
    let now = chain.base_from_tool(&q).unwrap();
    assert!((now.translation.vector - tool.translation.vector).norm() < 1e-9);
    assert!(now.rotation.angle_to(&tool.rotation) < 1e-9);
    assert!(h.query_by_label_contains("the tool stays put").is_some());
    // A six-joint arm holding its whole pose has no self-motion: the button is off.
    h.state_mut().set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, -1.4, 0.2]}"#).unwrap();
    h.run();
    h.get_by_label("the tool pose").click();
    h.run();
    assert!(state(&h)["self_motion"].is_null());
    h.get_by_label("the tool position").click();
    h.run();
    assert_eq!(state(&h)["self_motion"]["rows"], "linear");
}

#[test]
fn clicking_the_map_moves_its_two_joints() {
    let mut h = harness_sized(1500.0, 1300.0);
    h.state_mut().set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, -1.4, 0.2]}"#).unwrap();
    h.run();
    h.get_by_label("manipulability map").click();
    step_until(&mut h, 100, |s| s["map"]["progress"] == 1.0);
    let s = state(&h);
    assert_eq!(s["map"]["joints"], serde_json::json!([2, 3]));
    assert!(s["map"]["singular_curves"].as_u64().unwrap() >= 1);
    let layout: Value = serde_json::from_str(&h.state().layout_json()).unwrap();
    let r = numbers(&layout["map"]);
    let (x_range, y_range) = (numbers(&s["map"]["x_range"]), numbers(&s["map"]["y_range"]));
    // A click a quarter in from the left and the bottom.
    let at = egui::pos2((r[0] + 0.25 * r[2]) as f32, (r[1] + 0.75 * r[3]) as f32);
    h.hover_at(at);
    h.event(egui::Event::PointerButton {
        pos: at,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    h.event(egui::Event::PointerButton {
        pos: at,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    h.run();
    let q = numbers(&state(&h)["q"]);
    let expect_x = x_range[0] + 0.25 * (x_range[1] - x_range[0]);
    let expect_y = y_range[0] + 0.25 * (y_range[1] - y_range[0]);
    let cell = (x_range[1] - x_range[0]) / 128.0;
    assert!((q[1] - expect_x).abs() < 2.0 * cell && (q[2] - expect_y).abs() < 2.0 * cell, "{q:?}");
    assert_eq!((q[0], q[3], q[4], q[5]), (0.3, -1.6, -1.4, 0.2), "the other joints stay");
    // The map stays (its own joints moved); another joint restarts it.
    assert_eq!(state(&h)["map"]["progress"], 1.0);
    h.state_mut()
        .set_json(
            r#"{"q": [0.3, -1.2, 1.4, -1.6, 0.0, 0.2], "map": {"joints": [5, 6], "measure": "sigma-min", "size": 64}}"#,
        )
        .unwrap();
    step_until(&mut h, 100, |s| s["map"]["progress"] == 1.0);
    assert_eq!(state(&h)["map"]["measure"], "sigma-min");
    assert!(h.state_mut().set_json(r#"{"map": {"joints": [2, 2]}}"#).unwrap_err().contains("two different joints"));
    assert!(h.state_mut().set_json(r#"{"map": {"joints": [2, 9]}}"#).unwrap_err().contains("1 to 6"));
    h.state_mut().set_json(r#"{"map": null}"#).unwrap();
    h.run();
    assert!(state(&h)["map"].is_null());
}

#[test]
fn the_map_window_matches_its_snapshot() {
    let mut h = harness_sized(1280.0, 800.0);
    h.state_mut()
        .set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, -1.4, 0.2], "map": {"joints": [2, 3], "size": 128}}"#)
        .unwrap();
    step_until(&mut h, 100, |s| s["map"]["progress"] == 1.0);
    screen_snapshot(&mut h, "app_map");
}

#[test]
fn with_reduced_motion_the_snap_lands_at_once_and_self_motion_jumps() {
    let mut h = harness_sized(1500.0, 1300.0);
    h.state_mut().display_mut().reduce_motion = true;
    h.state_mut().set_json(r#"{"robot": "planar2r", "q": [0.3, 0.4]}"#).unwrap();
    h.run();
    assert_eq!(state(&h)["display"]["reduced_motion"], true);
    h.get_by_label("snap to nearest singularity").click();
    until_snap_found(&mut h);
    h.step();
    // One frame after the snap is found the arm is at the singular pose: no 1 s animation.
    let s = state(&h);
    assert_eq!(s["snap"]["t"], 1.0);
    assert!((numbers(&s["q"])[1]).abs() < 1e-9, "{}", s["q"]);
    h.get_by_label("back").click();
    h.step();
    h.step();
    assert_eq!(numbers(&state(&h)["q"]), [0.3, 0.4]);

    // A played self-motion path jumps JUMP_POSES at a time and holds each pose.
    h.state_mut().set_json(r#"{"robot": "panda", "q": [0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.6]}"#).unwrap();
    h.run();
    h.get_by_label("the tool pose").click();
    h.run();
    let start = state(&h)["self_motion"]["index"].as_u64().unwrap();
    h.get_by_label("play").click();
    let mut seen = vec![start];
    for _ in 0..40 {
        h.step();
        let index = state(&h)["self_motion"]["index"].as_u64().unwrap();
        if seen.last() != Some(&index) {
            seen.push(index);
        }
    }
    assert!(seen.len() >= 2, "it played: {seen:?}");
    for pair in seen.windows(2) {
        assert_eq!(pair[0].abs_diff(pair[1]), 60, "jumps of 60 poses, never one pose a frame: {seen:?}");
    }
}

#[test]
fn the_map_is_described_and_moves_its_joints_by_keys() {
    let mut h = harness_sized(1500.0, 1300.0);
    h.state_mut().set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, -1.4, 0.2]}"#).unwrap();
    h.run();
    h.get_by_label("manipulability map").click();
    step_until(&mut h, 100, |s| s["map"]["progress"] == 1.0);
    let map = h.get_by_label("manipulability map over shoulder_lift and elbow: arrows move the two joints a cell");
    assert_eq!(map.accesskit_node().role(), Role::Application);
    let description = map.accesskit_node().description().unwrap().to_owned();
    assert!(description.starts_with("This pose: shoulder_lift -1.20, elbow 1.40, manipulability "), "{description}");
    assert!(description.contains("singular curve(s)"), "{description}");
    map.focus();
    h.run();
    let before = numbers(&state(&h)["q"]);
    h.key_press(egui::Key::ArrowRight);
    h.run();
    h.key_press(egui::Key::ArrowDown);
    h.run();
    let after = numbers(&state(&h)["q"]);
    // One cell of the 128-cell map: the UR5's limits are ±2π, so 4π / 127.
    let s = state(&h);
    assert_eq!(numbers(&s["map"]["x_range"]), [-std::f64::consts::TAU, std::f64::consts::TAU]);
    let cell = 2.0 * std::f64::consts::TAU / 127.0;
    assert!((after[1] - before[1] - cell).abs() < 1e-9, "→ moves shoulder_lift a cell: {before:?} → {after:?}");
    assert!((after[2] - before[2] + cell).abs() < 1e-9, "↓ moves elbow a cell back: {before:?} → {after:?}");
    assert_eq!(after[0], before[0]);
}
