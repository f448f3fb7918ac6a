//! The app, driven like a user would (egui_kittest on a wgpu device): sliders found by role and
//! label, buttons by label, read-outs by their text; and snapshots of a few whole screens
//! (`tests/snapshots/app_*.png`, compared by the one helper in tests/common/snapshot.rs).
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use jaclab::app::JaclabApp;

mod common;

use common::screen::{harness_sized, screen_snapshot};

fn harness() -> Harness<'static, JaclabApp> {
    harness_sized(1500.0, 950.0)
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
fn a_pattern_on_a_redundant_arm_that_keeps_its_rank_is_not_called_singular() {
    let mut h = harness();
    // Panda with q2 = q3 = 0: axes 1 and 3 are collinear, and the other five joints keep rank 6.
    h.state_mut().set_json(r#"{"robot": "panda", "q": [0, 0, 0, -1.5, 0, 1.571, 0.785]}"#).unwrap();
    h.run();
    assert!(h.query_by_label_contains("rank 6 of 6: regular").is_some());
    let line = "pattern collinear-revolute: q1, q3 (present, but the other joints keep the rank: not singular)";
    assert!(h.query_by_label(line).is_some(), "the pattern is named, not as a singularity");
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
    // Tall enough that the motion panel under the matrix and the read-outs is on screen.
    let mut h = harness_sized(1500.0, 1400.0);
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

#[test]
fn the_side_by_side_view_shows_the_three_jacobians_and_their_relation() {
    let mut h = harness();
    h.run();
    h.get_by_label("side by side: spatial, body and geometric, with Ad(g)").click();
    h.run();
    assert!(h.query_by_label_contains("Jacobians side by side").is_some());
    for what in ["base axes, base origin", "tool axes, tool origin", "base axes, tool origin"] {
        assert!(h.query_all_by_label_contains(what).next().is_some(), "{what}");
    }
    // The residual of Jˢ = Ad(g) Jᵇ is shown and is at rounding level.
    let text = h
        .query_by_label_contains("with Ad(g) = [R  [p]×R; 0  R]")
        .unwrap()
        .accesskit_node()
        .value()
        .unwrap_or_default();
    let residual: f64 = text.rsplit(' ').next().unwrap().parse().unwrap_or_else(|e| panic!("{e}: {text:?}"));
    assert!(residual < 1e-12, "{text}");
}

#[test]
fn dragging_the_target_ball_moves_the_arm_after_it() {
    let mut h = harness();
    h.run();
    h.get_by_label("follow a target (drag the orange ball in the view)").click();
    h.run();
    let start = h.state().rate().target.unwrap();
    let at = h.state().target_on_screen().expect("the target ball is drawn");
    h.hover_at(at);
    h.step();
    h.drag_at(at);
    h.step();
    for k in 1..=8 {
        h.hover_at(at + egui::vec2(-5.0 * k as f32, 4.0 * k as f32));
        h.step();
    }
    h.drop_at(at + egui::vec2(-40.0, 32.0));
    h.step();
    let target = h.state().rate().target.unwrap();
    let moved = (target - start).norm();
    assert!(moved > 0.01, "the drag moved the target by {moved} m");
    for _ in 0..300 {
        if !h.state().rate_active() {
            break;
        }
        h.step();
    }
    let chain = jaclab::robots::builtin::find("puma560").unwrap().chain(&[]).unwrap();
    let tool = chain.base_from_tool(&h.state().state().q).unwrap().translation.vector;
    assert!((tool - target.coords).norm() < 1e-3, "the tool followed: {}", (tool - target.coords).norm());
}

#[test]
fn exports_write_the_cli_text_and_the_view_png() {
    let dir = std::env::temp_dir().join(format!("jaclab-app-exports-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Tall enough that the export buttons at the bottom of the right panel are on screen.
    let mut h = harness_sized(1500.0, 1400.0);
    h.run();
    h.state_mut().set_export_dir(dir.to_str().unwrap());
    h.get_by_label("Jacobian CSV").click();
    h.run();
    h.get_by_label("view PNG").click();
    // The PNG is read back from the GPU (lavapipe here) while frames go on: frames until it is
    // written, however long a busy machine takes (at most a minute).
    let started = std::time::Instant::now();
    for _ in 0..20 {
        h.step();
    }
    while !dir.join("jaclab-puma560.png").exists() && started.elapsed() < std::time::Duration::from_secs(60) {
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let listing: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    let csv = std::fs::read_to_string(dir.join("jaclab-puma560-geometric.csv"))
        .unwrap_or_else(|e| panic!("{e}: {listing:?}"));
    assert!(csv.starts_with("row,q1,q2,q3,q4,q5,q6\nvx,"), "{csv}");
    let png = std::fs::read(dir.join("jaclab-puma560.png")).unwrap();
    let info = png::Decoder::new(std::io::Cursor::new(&png)).read_info().unwrap().info().clone();
    assert!(info.width > 300 && info.height > 300, "{}×{}", info.width, info.height);
    assert!(h.query_by_label_contains("saved").is_some());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn screens_match_their_snapshots() {
    let mut h = harness_sized(1280.0, 800.0);
    h.run();
    screen_snapshot(&mut h, "app_home");
    h.get_by_label("wrist").click();
    h.run();
    screen_snapshot(&mut h, "app_wrist_singularity");
    h.state_mut().set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, -1.4, 0.2], "kind": "body"}"#).unwrap();
    h.run();
    h.get_by_label("side by side: spatial, body and geometric, with Ad(g)").click();
    h.run();
    screen_snapshot(&mut h, "app_side_by_side");
}

#[test]
fn the_idle_app_stops_repainting() {
    // `run` steps until no frame is requested (it panics if frames keep coming).
    let mut h = harness();
    h.run();
    assert!(h.run() <= 1, "an idle app draws at most the frame it is asked for");
    // Target mode: frames come while the arm moves, and stop once it has arrived.
    h.get_by_label("follow a target (drag the orange ball in the view)").click();
    h.run();
    assert!(!h.state().rate_active());
    assert!(h.run() <= 1);
}

fn sample_upload() -> jaclab::robots::files::FileSet {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web/robots/jaclab_sample_description");
    jaclab::robots::files::FileSet::read_dir(&dir).unwrap()
}

/// A binary STL of `n` triangles (a sheet of 1 mm triangles, 0.5 m wide), 84 + 50·n bytes.
fn binary_stl(n: usize) -> Vec<u8> {
    let mut bytes = vec![0u8; 80];
    bytes.extend((n as u32).to_le_bytes());
    for i in 0..n {
        let (x, y) = ((i % 500) as f32 * 1e-3, (i / 500) as f32 * 1e-3);
        for f in [0.0, 0.0, 1.0, x, y, 0.0, x + 1e-3, y, 0.0, x, y + 1e-3, 0.0] {
            bytes.extend(f.to_le_bytes());
        }
        bytes.extend([0, 0]);
    }
    bytes
}

#[test]
fn a_big_stl_is_read_a_slice_per_frame_while_the_app_keeps_working() {
    let mut h = harness();
    h.run();
    let mut files = jaclab::robots::files::FileSet::new("big");
    let urdf = r#"<robot name="big"><link name="base"/><link name="l1"><visual><geometry><mesh filename="big.stl"/></geometry></visual></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>"#;
    files.add("big.urdf", urdf.as_bytes().to_vec()).unwrap();
    let slice = jaclab::render::stl_slices::SLICE_TRIANGLES;
    files.add("big.stl", binary_stl(2 * slice + slice / 2)).unwrap();
    h.state_mut().open_files(files).unwrap();
    let loading = |h: &Harness<'_, JaclabApp>| {
        serde_json::from_str::<serde_json::Value>(&h.state().state_json()).unwrap()["loading"].as_u64()
    };
    // The first frame starts the reading (the line's layer shows from the second frame on).
    h.step();
    assert_eq!(loading(&h), Some(1));
    h.step();
    assert!(h.query_by_label("reading big.stl: 40 % of 250000 triangles").is_some());
    // The app answers while the mesh comes in: a joint moves.
    h.get_by_role_and_label(Role::Slider, "j1").set_value_accesskit(0.5);
    h.step();
    assert_eq!(h.state().state().q, [0.5]);
    assert!(h.query_by_label("reading big.stl: 80 % of 250000 triangles").is_some());
    h.run();
    assert!(h.query_by_label_contains("reading big.stl").is_none());
    assert_eq!(loading(&h), Some(0));
    assert!(h.state().missing_meshes().is_empty());
}

#[test]
fn the_urdf_base_and_tip_pickers_switch_the_chain_in_two_clicks() {
    let mut h = harness();
    h.run();
    h.state_mut().open_files(sample_upload()).unwrap();
    h.run();
    // Two tips end the longest chain: the app opens anyway, says which it took and from what.
    assert!(h.query_by_label_contains("'tool0' chosen: several links end a longest chain (ee_link, tool0)").is_some());
    h.get_by_label("tip").click();
    h.run();
    assert!(h.query_by_label("tool0 (6 DOF)").is_some(), "each tip shows its DOF");
    h.get_by_label("ee_link (6 DOF)").click();
    h.run();
    assert_eq!(h.state().state().tip.as_deref(), Some("ee_link"));
    // Another URDF of the folder, then a 1-DOF chain of it: the matrix follows.
    h.get_by_label("URDF").click();
    h.run();
    h.get_by_label("jaclab_sample_description/urdf/two_arms.urdf").click();
    h.run();
    assert_eq!(h.state().state().tip.as_deref(), Some("left_tool0"));
    assert_eq!(h.state().robot().chain.dof_count(), 4);
    h.get_by_label("tip").click();
    h.run();
    h.get_by_label("head_camera (1 DOF)").click();
    h.run();
    assert_eq!(h.state().robot().chain.dof_names(), ["head_pan"]);
    assert_eq!(h.state().jacobian().unwrap().ncols(), 1);
    assert!(h.query_all_by_label("head_pan").count() >= 2, "a slider and the matrix column");
}

#[test]
fn defining_a_robot_shows_it_live() {
    let mut h = harness();
    h.run();
    h.get_by_label("define a robot…").click();
    h.run();
    assert!(h.query_by_label("DH table").is_some());
    h.get_by_label("add joint").click();
    h.run();
    assert_eq!(h.state().state().robot, "defined:my_arm");
    assert_eq!(h.state().robot().chain.dof_count(), 4);
    // Typing into a cell rebuilds the robot live.
    h.get_by_label("q4 a").focus();
    h.get_by_label("q4 a").type_text("1");
    h.run();
    assert_eq!(h.state().state().definition.as_ref().map(|d| d.to_compact().contains("r,0.51,")), Some(true));
    h.get_by_label("screw list (PoE)").click();
    h.run();
    assert_eq!(h.state().robot().chain.dof_count(), 6, "Lynch–Park's UR5 screw list");
    assert!(h.state().state().to_hash().starts_with("def=poe;space;wv;my_arm;home,-1.0,0.0,0.0,0.817,"));
}

/// The layout of the last frame, from the app's side of `window.jaclab.layout()`.
fn layout(h: &Harness<'_, JaclabApp>) -> serde_json::Value {
    serde_json::from_str(&h.state().layout_json()).unwrap()
}

/// `[x, y, w, h]` as numbers.
fn rect(value: &serde_json::Value) -> [f64; 4] {
    let v: Vec<f64> = value.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    [v[0], v[1], v[2], v[3]]
}

/// The panels shown (not null), each checked to lie inside the window.
fn visible_panels(layout: &serde_json::Value) -> Vec<String> {
    let (width, height) = (layout["width"].as_f64().unwrap(), layout["height"].as_f64().unwrap());
    let mut shown = Vec::new();
    for (name, r) in layout["panels"].as_object().unwrap() {
        if r.is_null() {
            continue;
        }
        let [x, y, w, hh] = rect(r);
        assert!(
            x >= 0.0 && y >= 0.0 && x + w <= width + 0.5 && y + hh <= height + 0.5,
            "{name} {r} in {width}×{height}"
        );
        shown.push(name.clone());
    }
    shown
}

#[test]
fn each_width_class_has_its_own_layout_and_snapshot() {
    let ur5 = r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, -1.4, 0.2]}"#;
    for (width, height, class, name) in [
        (1366.0, 768.0, "wide", "app_wide"),
        (1024.0, 768.0, "medium", "app_medium"),
        (390.0, 844.0, "narrow", "app_narrow"),
    ] {
        let mut h = harness_sized(width, height);
        h.state_mut().set_json(ur5).unwrap();
        h.run();
        let layout = layout(&h);
        assert_eq!(layout["class"], class, "{width}×{height}");
        let [_, _, vw, vh] = rect(&layout["view"]);
        let shown = visible_panels(&layout);
        match class {
            "wide" => {
                assert!(vw >= 0.35 * f64::from(width), "view {vw} wide");
                assert!(shown.contains(&"robot".to_owned()) && shown.contains(&"jacobian".to_owned()), "{shown:?}");
            }
            "medium" => {
                assert!(vw >= 0.6 * f64::from(width) && vh >= 0.8 * f64::from(height), "the view dominates: {vw}×{vh}");
                assert_eq!(shown, ["joints"], "one tab in the drawer");
            }
            _ => {
                assert!(vh >= 0.45 * f64::from(height) && vw >= f64::from(width) - 1.0, "view on top: {vw}×{vh}");
                assert_eq!(shown, ["joints"], "one panel under the tab bar");
            }
        }
        screen_snapshot(&mut h, name);
    }
}

#[test]
fn a_tap_on_a_tab_shows_its_panel_and_a_resize_keeps_the_state() {
    let mut h = harness_sized(390.0, 844.0);
    h.run();
    h.get_by_role_and_label(Role::Slider, "q2").set_value_accesskit(0.7);
    h.run();
    h.get_by_label("Singular").click();
    h.run();
    assert_eq!(visible_panels(&layout(&h)), ["singularities"]);
    assert!(h.query_by_label_contains("condition number").is_some());
    let tabs = layout(&h)["tabs"].clone();
    for name in ["robot", "joints", "jacobian", "singularities", "move"] {
        let [_, _, w, hh] = rect(&tabs[name]);
        assert!(w >= 60.0 && hh >= 32.0, "the {name} tab is finger-sized: {w}×{hh}");
    }
    let before = h.state().state().clone();
    // Narrow → wide → medium: the pose, the robot and the tab stay.
    h.set_size(egui::vec2(1400.0, 900.0));
    h.run();
    assert_eq!(layout(&h)["class"], "wide");
    assert_eq!(h.state().state(), &before);
    h.set_size(egui::vec2(1000.0, 700.0));
    h.run();
    assert_eq!(layout(&h)["class"], "medium");
    assert_eq!(visible_panels(&layout(&h)), ["singularities"]);
    assert_eq!(h.state().state().q[1], 0.7);
    // The drawer hides: the view takes the whole width, no panel is shown.
    h.get_by_label("hide panels").click();
    h.run();
    let hidden = layout(&h);
    assert!(visible_panels(&hidden).is_empty());
    assert!(rect(&hidden["view"])[2] >= 0.95 * 1000.0, "{hidden}");
    h.get_by_label("show panels").click();
    h.run();
    assert_eq!(visible_panels(&layout(&h)), ["singularities"]);
}

#[test]
fn a_tap_on_a_matrix_column_lights_its_joint_until_the_next_tap() {
    let mut h = harness();
    h.run();
    let lit = |h: &Harness<'_, JaclabApp>| -> serde_json::Value {
        serde_json::from_str::<serde_json::Value>(&h.state().state_json()).unwrap()["lit_column"].clone()
    };
    let tap_header = |h: &mut Harness<'_, JaclabApp>| {
        h.query_all_by_label("q3").find(|n| n.accesskit_node().role() == Role::ColumnHeader).unwrap().click();
        h.event(egui::Event::PointerGone);
        h.run();
    };
    tap_header(&mut h);
    assert_eq!(lit(&h), 2, "q3 stays lit after the finger has gone");
    tap_header(&mut h);
    assert!(lit(&h).is_null(), "a second tap clears it");
}

#[test]
fn two_fingers_pan_and_pinch_in_the_view_without_orbiting() {
    let mut h = harness_sized(1024.0, 768.0);
    h.run();
    let [x, y, w, hh] = rect(&layout(&h)["view"]);
    let center = egui::pos2((x + w / 2.0) as f32, (y + hh / 2.0) as f32);
    h.hover_at(center);
    h.run();
    // As the web backend sends them: every touch, and the first finger as the pointer too.
    let fingers = |h: &mut Harness<'_, JaclabApp>, phase: egui::TouchPhase, a: egui::Pos2, b: egui::Pos2| {
        let button = |pressed| egui::Event::PointerButton {
            pos: a,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        match phase {
            egui::TouchPhase::Start => h.event(button(true)),
            egui::TouchPhase::End | egui::TouchPhase::Cancel => h.event(button(false)),
            egui::TouchPhase::Move => h.event(egui::Event::PointerMoved(a)),
        }
        for (id, pos) in [(1, a), (2, b)] {
            h.event(egui::Event::Touch {
                device_id: egui::TouchDeviceId(1),
                id: egui::TouchId(id),
                phase,
                pos,
                force: None,
            });
        }
        h.step();
    };
    let before = *h.state().camera();
    let (left, right) = (center - egui::vec2(60.0, 0.0), center + egui::vec2(60.0, 0.0));
    fingers(&mut h, egui::TouchPhase::Start, left, right);
    for i in 1..=6 {
        let shift = egui::vec2(10.0 * i as f32, 6.0 * i as f32);
        fingers(&mut h, egui::TouchPhase::Move, left + shift, right + shift);
    }
    let panned = *h.state().camera();
    assert_ne!(panned.pan, before.pan, "two fingers moving together pan");
    assert_eq!((panned.yaw, panned.pitch), (before.yaw, before.pitch), "and do not orbit");
    let shift = egui::vec2(60.0, 36.0);
    for i in 1..=6 {
        let spread = egui::vec2(12.0 * i as f32, 0.0);
        fingers(&mut h, egui::TouchPhase::Move, left + shift - spread, right + shift + spread);
    }
    fingers(&mut h, egui::TouchPhase::End, left + shift, right + shift);
    let pinched = *h.state().camera();
    assert!(pinched.zoom < panned.zoom, "fingers spreading apart zoom in: {} -> {}", panned.zoom, pinched.zoom);
    assert_eq!((pinched.yaw, pinched.pitch), (before.yaw, before.pitch));
}

#[test]
fn a_square_jacobian_shows_its_determinant_equal_to_the_arm_and_wrist_product() {
    let mut h = harness();
    h.state_mut().set_json(r#"{"robot": "elbow", "q": [0, 0.6, -1.2, 0, 0.8, 0]}"#).unwrap();
    h.run();
    let prefix = "det J (the 6 × 6 geometric J, rows [v; ω]) ";
    let node = h.get_by_label_contains(prefix);
    let label = node.accesskit_node().label().or_else(|| node.value()).unwrap();
    let shown: f64 = label.strip_prefix(prefix).unwrap().parse().unwrap();
    let chain = jaclab::robots::builtin::find("elbow").unwrap().chain(&[]).unwrap();
    let q = [0.0, 0.6, -1.2, 0.0, 0.8, 0.0];
    let wrist = chain.analyze(&q, &Default::default()).unwrap().wrist.unwrap();
    let product = wrist.det_j11 * wrist.det_j22;
    // Four significant digits shown; the block-triangular identity holds to rounding.
    assert!((shown - product).abs() <= 1e-3 * product.abs(), "{shown} vs det J₁₁ · det J₂₂ = {product}");
    // A 7-joint arm's J is not square: no determinant line.
    h.state_mut().set_json(r#"{"robot": "panda"}"#).unwrap();
    h.run();
    assert!(h.query_by_label_contains("det J (the 6 × 6").is_none());
}
