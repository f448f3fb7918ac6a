//! Teaching in the app (egui_kittest on a wgpu device): every step of every built-in lesson,
//! construction mode column by column, the finite-difference view, questions answered right
//! and wrong, the embedded layout, and snapshots of construction steps.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use jaclab::app::JaclabApp;
use jaclab::kinematics::JacobianKind;
use jaclab::lesson::{BUILTIN_LESSONS, Lesson};

mod common;

use common::screen::{harness_sized, screen_snapshot};

fn state(h: &Harness<'_, JaclabApp>) -> serde_json::Value {
    serde_json::from_str(&h.state().state_json()).unwrap()
}

#[test]
fn every_step_of_every_built_in_lesson_shows_its_state() {
    let mut h = harness_sized(1500.0, 1000.0);
    h.run();
    for (name, _) in BUILTIN_LESSONS {
        let lesson = Lesson::builtin(name).unwrap();
        h.state_mut().open_lesson(name, 1);
        h.run();
        for k in 1..=lesson.len() {
            let expected = lesson.resolve(k).unwrap();
            let s = h.state().state();
            assert_eq!(s.robot, expected.robot.label(), "{name} step {k}");
            assert_eq!(s.q, expected.q, "{name} step {k}");
            assert_eq!(s.kind, expected.kind, "{name} step {k}");
            assert_eq!(s.show, expected.show, "{name} step {k}");
            assert_eq!(s.build_step, expected.build_step, "{name} step {k}");
            assert!(h.query_by_label_contains(&format!("step {k} of {}", lesson.len())).is_some());
            assert!(h.state().error().is_none(), "{name} step {k}: {:?}", h.state().error());
            if k < lesson.len() {
                h.get_by_label("next lesson step").click();
                h.run();
            }
        }
        let json: serde_json::Value = serde_json::from_str(&h.state().lesson_json()).unwrap();
        assert_eq!(json["step"], lesson.len());
        h.get_by_label("previous lesson step").click();
        h.run();
        assert_eq!(h.state().lesson_run().unwrap().step, lesson.len() - 1);
    }
}

#[test]
fn construction_mode_fills_the_columns_and_ends_at_the_full_jacobian() {
    let mut h = harness_sized(1500.0, 1100.0);
    h.run();
    for kind in JacobianKind::ALL {
        let set = format!(
            r#"{{"robot": "puma560", "q": [0.1, 0.5, -0.3, 0.2, 0.4, 0.1], "kind": "{}", "build_step": null}}"#,
            kind.name()
        );
        h.state_mut().set_json(&set).unwrap();
        h.run();
        h.get_by_label("build it step by step").click();
        h.run();
        assert_eq!(h.state().state().build_step, Some(1));
        let steps = h.state().construction_steps();
        assert_eq!(steps, 6 + usize::from(kind.euler_convention().is_some()));
        let (first, filled) = h.state().shown_matrix().unwrap();
        assert_eq!(filled.iter().filter(|f| **f).count(), 1, "{kind:?}: one column after step 1");
        assert!(h.query_all_by_label("not built yet").count() >= 6 * 5, "blank cells for the columns to come");
        let column = if kind == JacobianKind::Body { 5 } else { 0 };
        let full = h.state().jacobian().unwrap();
        if kind.euler_convention().is_none() {
            assert!((first.column(column) - full.column(column)).abs().max() < 1e-14);
        }
        for _ in 1..steps {
            h.get_by_label("next step").click();
            h.run();
        }
        assert_eq!(h.state().state().build_step, Some(steps));
        let (last, filled) = h.state().shown_matrix().unwrap();
        assert!(filled.iter().all(|f| *f));
        assert!((last - full).abs().max() < 1e-13, "{kind:?}: the last step is the Jacobian");
        assert!(h.query_by_label_contains(&format!("step {steps} of {steps}")).is_some());
    }
    // The formula of a step reads in the note's notation with the live numbers.
    h.state_mut()
        .set_json(r#"{"robot": "scara", "q": [0.4, 0.6, 0.2, -0.1], "kind": "spatial", "build_step": 2}"#)
        .unwrap();
    h.run();
    // The formula as a screen reader gets it (spoken; the picture draws the exponent raised).
    let spoken = jaclab::lesson::formula::spoken;
    assert!(h.query_by_label_contains(&spoken("ξ'₂ = Ad(e^{ξ̂₁θ₁}) ξ₂")).is_some());
    assert!(h.query_by_label_contains(&spoken("θ₁ = 0.4000")).is_some());
    h.get_by_label("build it step by step").click();
    h.run();
    assert_eq!(h.state().state().build_step, None);
}

#[test]
fn the_arrow_keys_and_play_step_through_the_construction() {
    let mut h = harness_sized(1500.0, 1000.0);
    h.run();
    h.state_mut().set_json(r#"{"robot": "scara", "kind": "geometric", "build_step": 1}"#).unwrap();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert_eq!(h.state().state().build_step, Some(2));
    h.key_press(egui::Key::ArrowLeft);
    h.run();
    assert_eq!(h.state().state().build_step, Some(1));
    h.get_by_label("play").click();
    for _ in 0..120 {
        h.step();
    }
    assert!(h.state().state().build_step.unwrap() > 1, "play moves on by itself");
}

#[test]
fn the_finite_difference_view_agrees_with_the_closed_form() {
    let mut h = harness_sized(1500.0, 1100.0);
    h.run();
    for kind in ["spatial", "body", "geometric", "analytical-rpy"] {
        h.state_mut()
            .set_json(&format!(r#"{{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, -1.4, 0.2], "kind": "{kind}"}}"#))
            .unwrap();
        h.run();
        if state(&h)["finite_difference_gap"].is_null() {
            h.get_by_label("the Jacobian is a derivative: finite differences").click();
            h.run();
        }
        let gap = state(&h)["finite_difference_gap"].as_f64().unwrap();
        assert!(gap < 1e-6, "{kind}: max |J − FD| = {gap:e}");
        assert!(h.query_by_label_contains("max |J − FD|").is_some());
    }
}

/// The first step of the note whose question has this kind, computed or not.
fn step_with_question(lesson: &Lesson, kind: &str, computed: bool) -> usize {
    lesson
        .steps
        .iter()
        .position(|s| s.question.as_ref().is_some_and(|q| q.kind.name() == kind && q.compute.is_some() == computed))
        .map(|i| i + 1)
        .unwrap_or_else(|| panic!("the note has no {kind} question (computed: {computed})"))
}

#[test]
fn questions_check_right_and_wrong_answers_from_the_live_state() {
    let mut h = harness_sized(1500.0, 1100.0);
    h.run();
    let lesson = Lesson::builtin("note").unwrap();
    let numeric = step_with_question(&lesson, "numeric", true);
    h.state_mut().open_lesson("note", numeric);
    h.run();
    let question = lesson.steps[numeric - 1].question.clone().unwrap();
    // The right answer, typed into the field.
    let right: serde_json::Value = serde_json::from_str(&h.state_mut().answer_json("0").unwrap()).unwrap();
    let expected = {
        let text = right["explanation"].as_str().unwrap();
        let after = text.split("the answer is ").nth(1).unwrap();
        after.split([' ', '(']).next().unwrap().trim_end_matches('.').to_owned()
    };
    // The prompt is there, its formulas spoken (as a screen reader gets it).
    h.get_by_label(&jaclab::lesson::formula::spoken(&question.prompt));
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "your answer").click();
    h.run();
    h.get_by_role_and_label(egui::accesskit::Role::TextInput, "your answer").type_text(&expected);
    h.run();
    h.get_by_label("check").click();
    h.run();
    assert!(h.state().lesson_run().unwrap().verdict.as_ref().unwrap().correct, "typed {expected}");
    assert!(h.query_by_label_contains("Right: the answer is").is_some());
    let wrong: serde_json::Value = serde_json::from_str(
        &h.state_mut().answer_json(&format!("{}", expected.parse::<f64>().unwrap() + 7.0)).unwrap(),
    )
    .unwrap();
    assert_eq!(wrong["correct"], false);
    h.run();
    assert!(h.query_by_label_contains("Not quite").is_some());

    // A joints question by the check boxes.
    let joints = step_with_question(&lesson, "joints", true);
    h.state_mut().go_to_step(joints).unwrap();
    h.run();
    let asked: serde_json::Value = serde_json::from_str(&h.state_mut().answer_json("[]").unwrap()).unwrap();
    let text = asked["explanation"].as_str().unwrap().to_owned();
    let list = text.split("the answer is ").nth(1).unwrap().split(" (").next().unwrap().to_owned();
    let picks: Vec<usize> = list.split(", ").filter_map(|k| k.parse().ok()).collect();
    assert!(!picks.is_empty(), "{text}");
    let names: Vec<String> = h.state().robot().chain.joints().iter().map(|j| j.name.clone()).collect();
    for k in &picks {
        h.get_by_label(&format!("{k} ({})", names[k - 1])).click();
        h.run();
    }
    h.get_by_label("check").click();
    h.run();
    assert!(h.state().lesson_run().unwrap().verdict.as_ref().unwrap().correct, "picked {picks:?}");

    // A single choice question with a computed answer changes its key when the arm moves.
    let single = step_with_question(&lesson, "single", true);
    h.state_mut().go_to_step(single).unwrap();
    h.run();
    let now: serde_json::Value = serde_json::from_str(&h.state_mut().answer_json("\"yes\"").unwrap()).unwrap();
    let q = h.state().state().q.clone();
    let moved: Vec<f64> = q.iter().enumerate().map(|(i, x)| x + 0.3 + 0.1 * i as f64).collect();
    h.state_mut().set_json(&serde_json::json!({ "q": moved }).to_string()).unwrap();
    let later: serde_json::Value = serde_json::from_str(&h.state_mut().answer_json("\"yes\"").unwrap()).unwrap();
    assert_ne!(now["correct"], later["correct"], "the same answer checks differently at another pose");
}

#[test]
fn the_embedded_lesson_shows_only_the_lesson_and_the_view() {
    let mut h = harness_sized(900.0, 600.0);
    h.state_mut().apply_hash("lesson=note&step=3&embed=1");
    h.run();
    assert!(h.state().embedded());
    let layout: serde_json::Value = serde_json::from_str(&h.state().layout_json()).unwrap();
    assert!(!layout["panels"]["lesson"].is_null(), "{layout}");
    for other in ["robot", "joints", "jacobian", "singularities", "move"] {
        assert!(layout["panels"][other].is_null(), "{other} is hidden when embedded");
    }
    assert!(h.query_by_label_contains("step 3 of").is_some());
    assert!(h.query_by_label("close the lesson").is_none());
    assert!(h.state().hash().starts_with("lesson=note&step=3&embed=1&"));
    screen_snapshot(&mut h, "app_lesson_embed");
}

#[test]
fn construction_steps_match_their_snapshots() {
    let mut h = harness_sized(1280.0, 800.0);
    h.run();
    h.state_mut()
        .set_json(r#"{"robot": "scara", "q": [0.4, 0.6, 0.2, -0.1], "kind": "spatial", "build_step": 2}"#)
        .unwrap();
    h.run();
    screen_snapshot(&mut h, "app_build_spatial");
    h.state_mut().set_json(r#"{"robot": "planar2r", "q": [0.3, 1.2], "kind": "geometric", "build_step": 1}"#).unwrap();
    h.run();
    screen_snapshot(&mut h, "app_build_geometric");
    h.state_mut()
        .set_json(
            r#"{"robot": "elbow", "q": [0.3, 0.6, -1.2, 0.4, 0.8, 0.2], "kind": "analytical-zyz", "build_step": 7}"#,
        )
        .unwrap();
    h.run();
    assert!(h.query_by_label_contains(&jaclab::lesson::formula::spoken("det B(α) = −sin θ")).is_some());
    screen_snapshot(&mut h, "app_build_analytical");
}

#[test]
fn the_point_on_the_tool_is_dragged_in_the_view_and_its_velocity_is_the_points_jacobian() {
    let mut h = harness_sized(1500.0, 950.0);
    h.run();
    h.state_mut().set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, -1.4, 0.2], "kind": "geometric"}"#).unwrap();
    h.state_mut().apply_hash("point=0,0,0.08&show=arm,point-velocity");
    h.run();
    let before = h.state().state().point;
    let at = h.state().target_on_screen().expect("the point is drawn and can be grabbed");
    h.hover_at(at);
    h.step();
    h.drag_at(at);
    h.step();
    for k in 1..=8 {
        h.hover_at(at + egui::vec2(6.0 * k as f32, -3.0 * k as f32));
        h.step();
    }
    h.drop_at(at + egui::vec2(48.0, -24.0));
    h.step();
    let after = h.state().state().point;
    let moved = nalgebra::Vector3::from(after) - nalgebra::Vector3::from(before);
    assert!(moved.norm() > 0.005, "the drag moved the point by {} m", moved.norm());
    assert_eq!(
        h.state().state().q,
        [0.3, -1.2, 1.4, -1.6, -1.4, 0.2],
        "dragging the point does not orbit or move the arm"
    );
    // The Jacobian shown is the one of the dragged point: v_p = J(p) q̇ for any q̇.
    let chain = h.state().robot().chain.clone();
    let q = h.state().state().q.clone();
    let qdot = [0.2, -0.4, 0.5, 0.1, 0.7, -0.3];
    let v = chain.point_velocity(&q, &qdot, &nalgebra::Vector3::from(after)).unwrap().velocity;
    let jv = h.state().jacobian().unwrap() * nalgebra::DVector::from_column_slice(&qdot);
    assert!((v - jv.fixed_rows::<3>(0)).norm() < 1e-14);
}

#[test]
fn an_embedded_lesson_tells_its_course_page_and_obeys_only_allowed_origins() {
    let mut h = harness_sized(1100.0, 800.0);
    h.state_mut().set_page_address("https://jaclab.example.org/");
    h.state_mut().apply_hash("lesson=note&step=1&embed=1&host=https://moodle.example.edu");
    h.run();
    let events = h.state_mut().take_course_events();
    let types: Vec<&str> = events.iter().map(|e| e["type"].as_str().unwrap()).collect();
    assert_eq!(types, ["jaclab:ready"], "{events:?}");
    assert_eq!(events[0]["lesson"], "https://jaclab.example.org/#lesson=note");
    assert_eq!((events[0]["step"].clone(), events[0]["steps"].clone()), (serde_json::json!(1), serde_json::json!(36)));
    // Step 1 asks how many columns the SCARA's Jˢ has: a wrong answer, then the right one.
    h.state_mut().answer_json("3").unwrap();
    h.state_mut().answer_json("4").unwrap();
    let answers = h.state_mut().take_course_events();
    let correct: Vec<bool> = answers.iter().map(|e| e["correct"].as_bool().unwrap()).collect();
    assert_eq!(correct, [false, true]);
    assert_eq!(answers[1]["statement"]["result"]["response"], "4");
    assert_eq!(answers[1]["statement"]["object"]["id"], "https://jaclab.example.org/#lesson=note&step=1");
    // The course page moves the lesson; another origin cannot.
    let goto = serde_json::json!({"type": "jaclab:goto", "step": 3});
    h.state_mut().course_message("https://evil.example.com", &goto);
    h.run();
    assert_eq!(h.state().lesson_run().unwrap().step, 1);
    h.state_mut().course_message("https://moodle.example.edu", &goto);
    h.run();
    assert_eq!(h.state().lesson_run().unwrap().step, 3);
    h.state_mut().course_message("https://moodle.example.edu", &serde_json::json!({"type": "jaclab:goto", "step": 99}));
    h.run();
    let told = h.state_mut().take_course_events();
    assert_eq!(told.first().map(|e| e["type"].clone()), Some(serde_json::json!("jaclab:step")));
    assert!(
        told.iter().any(|e| e["type"] == "jaclab:error" && e["message"].as_str().unwrap().contains("no step 99")),
        "{told:?}"
    );
    let now = state(&h);
    assert_eq!(now["course"]["hosts"], serde_json::json!(["https://moodle.example.edu"]));
    assert_eq!(now["course"]["progress"]["seen"], serde_json::json!([1, 3]));
    assert_eq!(now["course"]["progress"]["answers"]["1"]["correct"], true);
    assert!(h.state().hash().contains("&embed=1&host=https%3A//moodle.example.edu&"), "{}", h.state().hash());
    // Reset progress: back to step 1 with nothing seen but it.
    h.get_by_label("reset progress").click();
    h.run();
    let after = state(&h);
    assert_eq!(after["course"]["progress"]["seen"], serde_json::json!([1]));
    assert_eq!(after["course"]["progress"]["answers"], serde_json::json!({}));
}

#[test]
fn a_focused_control_keeps_its_arrows_from_the_construction() {
    let mut h = harness_sized(1500.0, 1000.0);
    h.state_mut().set_json(r#"{"robot": "scara", "kind": "geometric", "build_step": 2}"#).unwrap();
    h.run();
    // The 3-D view focused: → orbits it and leaves the construction's column alone.
    let yaw = h.state().camera().yaw;
    h.get_by_role(Role::Application).focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert!(h.state().camera().yaw > yaw, "→ orbits the focused view");
    assert_eq!(h.state().state().build_step, Some(2));
    // A joint slider focused: → moves that joint only.
    let q1 = h.state().state().q[0];
    h.get_by_role_and_label(Role::Slider, "q1").focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    assert!(h.state().state().q[0] > q1, "→ moves the focused slider");
    assert_eq!(h.state().state().build_step, Some(2));
}
