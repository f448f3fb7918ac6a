//! What a screen reader gets natively (the AccessKit tree eframe hands the operating system),
//! read with egui_kittest: controls by role and name, the matrix as a table whose cells are the
//! numbers shown, the lesson's formulas spoken, the view described, and the polite live region's
//! announcements; and the keyboard (Tab, the view's keys, Escape, `?`).
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use eframe::egui;
use egui::accesskit::{Live, Role};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use jaclab::app::JaclabApp;

mod common;

use common::screen::{harness_sized, screen_snapshot};

fn harness() -> Harness<'static, JaclabApp> {
    harness_sized(1500.0, 950.0)
}

fn entry(x: f64) -> String {
    format!("{:+.4}", if x.abs() < 5e-5 { 0.0 } else { x })
}

/// The live region's text.
fn announcement(h: &Harness<'_, JaclabApp>) -> String {
    let node = h.get_by_role(Role::Status);
    assert_eq!(node.accesskit_node().data().live(), Some(Live::Polite));
    node.value().unwrap_or_default()
}

#[test]
fn controls_have_roles_and_names() {
    let mut h = harness();
    h.state_mut().set_json(r#"{"robot": "ur5"}"#).unwrap();
    h.run();
    for joint in ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"] {
        let slider = h.get_by_role_and_label(Role::Slider, joint);
        let value = slider.value().unwrap();
        assert!(value.starts_with(joint) && value.ends_with(" rad"), "value text {value}");
    }
    assert!(h.query_by_role_and_label(Role::ComboBox, "kind").is_some());
    assert!(h.query_by_role_and_label(Role::Heading, "Joints (rad, m)").is_some());
    assert!(h.query_by_role_and_label(Role::Heading, "Jacobian Lab").is_some());
    assert!(h.query_by_role_and_label(Role::Region, "Singularities panel").is_some());
    assert!(h.query_by_role_and_label(Role::Button, "keys ?").is_some());
    // Construction mode's icon buttons read as words.
    h.get_by_label("build it step by step").click();
    h.run();
    for name in ["first step", "previous step", "next step", "last step"] {
        assert!(h.query_by_role_and_label(Role::Button, name).is_some(), "{name}");
    }
}

#[test]
fn the_matrix_is_a_table_of_the_numbers_shown() {
    let mut h = harness();
    h.run();
    let j = h.state().jacobian().unwrap();
    let table = h.get_by_role(Role::Table);
    assert_eq!(table.accesskit_node().label().unwrap(), "Jacobian matrix, linear rows first, a column per joint");
    let rows: Vec<_> = table.query_all_by_role(Role::Row).collect();
    assert_eq!(rows.len(), 7, "a header row and six matrix rows");
    let headers: Vec<String> =
        rows[0].query_all_by_role(Role::ColumnHeader).map(|n| n.accesskit_node().label().unwrap()).collect();
    assert_eq!(headers, h.state().robot().chain.dof_names());
    for (r, row) in rows[1..].iter().enumerate() {
        let header = row.get_by_role(Role::RowHeader).accesskit_node().label().unwrap();
        assert_eq!(header, jaclab::kinematics::jacobian::TWIST_ROWS[r]);
        let cells: Vec<String> =
            row.query_all_by_role(Role::Cell).map(|n| n.accesskit_node().label().unwrap()).collect();
        let want: Vec<String> = (0..j.ncols()).map(|c| entry(j[(r, c)])).collect();
        assert_eq!(cells, want, "row {header}");
    }
}

#[test]
fn a_singular_pose_is_announced_and_named() {
    let mut h = harness();
    h.run();
    assert_eq!(announcement(&h), "", "nothing is said at the start");
    h.get_by_label("wrist").click();
    h.run();
    let said = announcement(&h);
    assert_eq!(said, "rank 5 of 6: joints 4 and 6 collinear, a wrist singularity");
    h.get_by_label("home").click();
    // Within a second of the last announcement the next one waits, then is said.
    h.run();
    for _ in 0..90 {
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(15));
    }
    h.run();
    assert_eq!(announcement(&h), "rank 6 of 6: regular again");
}

#[test]
fn the_view_is_described_and_turns_by_keys() {
    let mut h = harness();
    h.run();
    let view = h.get_by_role(Role::Application);
    let description = view.accesskit_node().description().unwrap();
    assert!(description.starts_with("3-D view of puma560 (6 joints)."), "{description}");
    assert!(description.contains("Tool at x") && description.contains("Velocity ellipsoid"), "{description}");
    view.focus();
    h.run();
    let before = *h.state().camera();
    h.key_press(egui::Key::ArrowLeft);
    h.run();
    assert!(h.state().camera().yaw < before.yaw, "← orbits");
    h.key_press_modifiers(egui::Modifiers::SHIFT, egui::Key::ArrowUp);
    h.run();
    assert!(h.state().camera().pan.1 > before.pan.1, "Shift+↑ pans");
    h.key_press(egui::Key::Plus);
    h.run();
    assert!(h.state().camera().zoom < before.zoom, "+ zooms in");
    h.key_press(egui::Key::Num0);
    h.run();
    assert_eq!(*h.state().camera(), before, "0 resets");
}

#[test]
fn shortcuts_open_with_a_question_mark_and_escape_closes_them() {
    let mut h = harness();
    h.run();
    h.key_press(egui::Key::Questionmark);
    h.run();
    assert!(h.state().shortcuts_open());
    assert!(h.query_by_label("Keys and display").is_some());
    h.key_press(egui::Key::Escape);
    h.run();
    assert!(!h.state().shortcuts_open());
}

#[test]
fn lesson_formulas_are_spoken_not_markup() {
    let mut h = harness();
    h.state_mut().set_json(r#"{"lesson": "note", "step": 3}"#).unwrap();
    h.run();
    assert!(h.query_by_role_and_label(Role::Button, "next lesson step").is_some());
    let text = h.get_by_label_contains("Construction mode is on").value().unwrap();
    assert!(text.contains("e to the power ξ hat 1 θ 1"), "{text}");
    assert!(!text.contains("^{"), "{text}");
    h.get_by_label("next lesson step").click();
    h.run();
    assert!(announcement(&h).starts_with("lesson step 4 of "), "{}", announcement(&h));
}

#[test]
fn the_display_window_picks_high_contrast_and_a_link_keeps_it() {
    let mut h = harness();
    h.run();
    h.get_by_role_and_label(Role::Button, "keys ?").click();
    h.run();
    h.get_by_role_and_label(Role::RadioButton, "high contrast").click();
    h.run();
    let state: serde_json::Value = serde_json::from_str(&h.state().state_json()).unwrap();
    assert_eq!(state["display"]["theme"], "high-contrast");
    assert_eq!(state["display"]["high_contrast"], true);
    assert_eq!(h.ctx.global_style().visuals.panel_fill, egui::Color32::BLACK);
    assert!(h.state().hash().ends_with("&theme=high-contrast"), "{}", h.state().hash());
    screen_snapshot(&mut h, "app_high_contrast");
    h.get_by_role_and_label(Role::CheckBox, "reduce motion").click();
    h.run();
    assert!(h.state().hash().ends_with("&theme=high-contrast&motion=reduce"), "{}", h.state().hash());
    assert_eq!(h.ctx.global_style().animation_time, 0.0);
    // A link's theme and motion, and a bad one said in the error line.
    h.state_mut().apply_hash("robot=ur5&theme=light&motion=full");
    h.run();
    assert!(!h.ctx.global_style().visuals.dark_mode);
    assert!(h.ctx.global_style().animation_time > 0.0);
    h.state_mut().apply_hash("robot=ur5&theme=neon");
    assert!(h.state().error().is_some_and(|e| e.contains("theme")), "{:?}", h.state().error());
}

#[test]
fn the_side_by_side_matrices_are_tables() {
    let mut h = harness();
    h.run();
    h.get_by_label("side by side: spatial, body and geometric, with Ad(g)").click();
    h.run();
    for (kind, what) in [
        ("spatial", "base axes, base origin"),
        ("body", "tool axes, tool origin"),
        ("geometric", "base axes, tool origin"),
    ] {
        let caption = format!("{kind} Jacobian, {what}, a column per joint");
        let table = h.get_by_role_and_label(Role::Table, &caption);
        let cells = table.query_all_by_role(Role::Cell).count();
        let headers = table.query_all_by_role(Role::RowHeader).count();
        assert_eq!((cells, headers), (1 + 36, 6), "{caption}: the corner and 6 × 6 entries, 6 row headers");
    }
    // The spatial table's first entry is the spatial Jacobian's.
    let chain = jaclab::robots::builtin::find("puma560").unwrap().chain(&[]).unwrap();
    let js = chain.spatial_jacobian(&h.state().state().q).unwrap();
    let table = h.get_by_role_and_label(Role::Table, "spatial Jacobian, base axes, base origin, a column per joint");
    let first = table.query_all_by_role(Role::Cell).nth(1).unwrap();
    assert_eq!(first.accesskit_node().label().unwrap(), entry(js[(0, 0)]));
}
