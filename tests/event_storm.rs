//! The app under abuse: a seeded random storm of UI events (issue 12) — clicks on every
//! button, checkbox, radio button and tab the screen shows, slider values from sane to absurd,
//! garbage typed into text fields, robot and Jacobian-kind switches, uploads of fuzz-corpus
//! files (URDFs, zips, meshes), key presses and drags across the window (the 3-D view, the map),
//! resolved-rate motion left running into singularities — with invariants checked after every
//! event: no panic, one finite value per joint inside its limits, every number on screen finite
//! or written `∞`, `state()` is JSON, and a failed upload leaves the robot that was there.
//!
//! `JACLAB_STORM_EVENTS` and `JACLAB_STORM_SEED` (default 12) set the storm; a failure prints
//! the seed, the event number and the last events. A plain `cargo test` runs 300 events (a
//! debug frame with the map window open takes ~150 ms); `.ci/test` runs the full 10 000 in the
//! optimised `storm` profile: `JACLAB_STORM_EVENTS=10000 cargo test --profile storm --test
//! event_storm`.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use std::collections::VecDeque;

use eframe::egui;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{By, NodeT, Queryable};
use jaclab::app::JaclabApp;
use jaclab::robots::files::FileSet;

/// Buttons a storm must not press: they leave the test's world (a native path typed into the
/// "Open" field is loaded, which is fine, but not from the whole disk).
const SKIPPED: [&str; 0] = [];

/// Garbage for text fields: numbers that are not, units, overflow, markup, very long input.
/// (NaN and infinity in spellings the number parser takes but Rust does not print.)
const GARBAGE: [&str; 18] = [
    "",
    "abc",
    "1e309",
    "-0",
    "nAn",
    "nan",
    "Inf",
    "-Infinity",
    "pi/0",
    "30deg",
    "1,2,3,,",
    "∞",
    "(((",
    "𝔘𝔫𝔦",
    "0x10",
    "<robot>",
    "-1e-400",
    "99999999999999999999999999999999999999",
];

const BUILTINS: [&str; 7] = ["planar2r", "scara", "elbow", "puma560", "stanford", "ur5", "panda"];
const KINDS: [&str; 6] = ["spatial", "body", "geometric", "analytical-zyz", "analytical-rpy", "geometric-tool"];

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Small files of the fuzz corpus (the fuzzer's own finds, which are meant to be hostile),
/// each as an upload: `(name in the upload, bytes)`.
fn uploads() -> Vec<(String, Vec<u8>)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let mut out = Vec::new();
    for (target, name) in [("urdf", "robot.urdf"), ("zip", "robot.zip"), ("mesh", "m.stl")] {
        let mut files: Vec<_> = std::fs::read_dir(root.join(target)).unwrap().flatten().map(|e| e.path()).collect();
        files.sort();
        for path in files.iter().step_by(7).take(60) {
            let bytes = std::fs::read(path).unwrap();
            if bytes.len() <= 64 * 1024 {
                out.push((name.to_owned(), bytes));
            }
        }
    }
    out
}

fn check(h: &Harness<'_, JaclabApp>, what: &str) {
    let app = h.state();
    let q = &app.state().q;
    let chain = &app.robot().chain;
    assert_eq!(q.len(), chain.dof_count(), "{what}: {q:?}");
    for (value, dof) in q.iter().zip(chain.dofs()) {
        assert!(value.is_finite(), "{what}: q = {q:?}");
        if let Some(l) = dof.limits {
            assert!(l.lower - 1e-9 <= *value && *value <= l.upper + 1e-9, "{what}: {value} outside {l:?}");
        }
    }
    let state: serde_json::Value =
        serde_json::from_str(&app.state_json()).unwrap_or_else(|e| panic!("{what}: state() {e}"));
    assert!(state.is_object(), "{what}");
    // Every number on screen is finite or ∞: no NaN, no "inf" spelt out.
    for node in h.query_all(By::new()) {
        let node = node.accesskit_node();
        let typed = |n: &egui_kittest::kittest::AccessKitNode<'_>| n.role() == Role::TextInput;
        if typed(&node) || node.parent().is_some_and(|p| typed(&p)) {
            continue; // what the user typed, not a number the app shows
        }
        for text in [node.label(), node.value()].into_iter().flatten() {
            // Rust writes a NaN `NaN` and an infinity `inf`; the garbage typed spells them
            // otherwise (`nan`, `Inf`), so a message quoting it is not mistaken for one.
            let bad = text.split(|c: char| !c.is_alphanumeric()).any(|w| w == "NaN" || w == "inf");
            assert!(!bad, "{what}: {text:?} on screen");
        }
    }
}

#[test]
fn a_storm_of_random_events_breaks_nothing() {
    let events: usize = std::env::var("JACLAB_STORM_EVENTS").ok().and_then(|v| v.parse().ok()).unwrap_or(300);
    let seed: u64 = std::env::var("JACLAB_STORM_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(12);
    let export_dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("storm-exports");
    std::fs::create_dir_all(&export_dir).unwrap();
    let uploads = uploads();
    assert!(uploads.len() > 50, "{} corpus files", uploads.len());
    let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    // As in the product, a character no font has is drawn as a box (kittest's default panics).
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 950.0))
        .allow_missing_glyphs()
        .wgpu()
        .build_eframe(|cc| JaclabApp::with_samples(cc, 1).unwrap());
    h.state_mut().set_export_dir(export_dir.to_str().unwrap());
    h.run();
    let mut log: VecDeque<String> = VecDeque::new();
    let mut counts = [0usize; 9];
    let (mut step_time, mut check_time) = (0.0, 0.0);
    for event in 0..events {
        let pick = rng.below(100);
        let what = match pick {
            // Click anything clickable.
            0..=34 => {
                counts[0] += 1;
                let roles = [Role::Button, Role::CheckBox, Role::RadioButton, Role::Tab, Role::ComboBox, Role::Link];
                let nodes: Vec<_> = h
                    .query_all(By::new())
                    .filter(|n| {
                        let a = n.accesskit_node();
                        roles.contains(&a.role())
                            && !a.is_disabled()
                            && !SKIPPED.contains(&a.label().unwrap_or_default().as_str())
                    })
                    .collect();
                if nodes.is_empty() {
                    "no clickable".to_owned()
                } else {
                    let node = &nodes[rng.below(nodes.len())];
                    let label = node.accesskit_node().label().unwrap_or_default();
                    node.click();
                    format!("click {:?} {label:?}", node.accesskit_node().role())
                }
            }
            // A slider to a value: inside, at the ends, far outside, not finite.
            35..=54 => {
                counts[1] += 1;
                let nodes: Vec<_> = h.query_all(By::new().role(Role::Slider)).collect();
                if nodes.is_empty() {
                    "no slider".to_owned()
                } else {
                    let node = &nodes[rng.below(nodes.len())];
                    let value = match rng.below(6) {
                        0 => f64::NAN,
                        1 => f64::INFINITY,
                        2 => -1e300,
                        3 => 1e6 * (rng.unit() - 0.5),
                        _ => 8.0 * (rng.unit() - 0.5),
                    };
                    let label = node.accesskit_node().label().unwrap_or_default();
                    node.set_value_accesskit(value);
                    format!("slider {label:?} = {value}")
                }
            }
            // Garbage typed into a text field, then Enter or Tab.
            55..=64 => {
                counts[2] += 1;
                let nodes: Vec<_> = h.query_all(By::new().role(Role::TextInput)).collect();
                if nodes.is_empty() {
                    "no text field".to_owned()
                } else {
                    let node = &nodes[rng.below(nodes.len())];
                    let label = node.accesskit_node().label().unwrap_or_default();
                    let text = GARBAGE[rng.below(GARBAGE.len())];
                    node.focus();
                    node.type_text(text);
                    h.key_press(if rng.below(2) == 0 { egui::Key::Enter } else { egui::Key::Tab });
                    format!("type {text:?} into {label:?}")
                }
            }
            // Another robot or Jacobian kind through the page's own contract.
            65..=72 => {
                counts[3] += 1;
                let json = if rng.below(2) == 0 {
                    format!(r#"{{"robot": "{}"}}"#, BUILTINS[rng.below(BUILTINS.len())])
                } else {
                    format!(r#"{{"kind": "{}"}}"#, KINDS[rng.below(KINDS.len())])
                };
                let result = h.state_mut().set_json(&json);
                format!("set {json} → {result:?}")
            }
            // An upload of a hostile file: a failure must leave the robot that was there.
            73..=78 => {
                counts[4] += 1;
                let (name, bytes) = &uploads[rng.below(uploads.len())];
                let before = h.state().robot().chain.name().to_owned();
                let mut files = FileSet::new("storm");
                let result = match files.add(name, bytes.clone()) {
                    Ok(()) => h.state_mut().open_files(files),
                    Err(e) => Err(e.to_string()),
                };
                if result.is_err() {
                    assert_eq!(
                        h.state().robot().chain.name(),
                        before,
                        "event {event}: a failed upload replaced the robot"
                    );
                }
                format!("upload {name} ({} bytes) → {}", bytes.len(), if result.is_ok() { "ok" } else { "refused" })
            }
            // Keys.
            79..=84 => {
                counts[5] += 1;
                let keys = [
                    egui::Key::Escape,
                    egui::Key::Enter,
                    egui::Key::Tab,
                    egui::Key::ArrowLeft,
                    egui::Key::ArrowRight,
                    egui::Key::ArrowUp,
                    egui::Key::Space,
                    egui::Key::Backspace,
                    egui::Key::R,
                ];
                let key = keys[rng.below(keys.len())];
                h.key_press(key);
                format!("key {key:?}")
            }
            // A drag somewhere (the 3-D view, the map, a window's title bar, a splitter).
            85..=94 => {
                counts[6] += 1;
                let size = h.ctx.content_rect().size();
                let at = |rng: &mut Rng| egui::pos2(rng.unit() as f32 * size.x, rng.unit() as f32 * size.y);
                let (from, to) = (at(&mut rng), at(&mut rng));
                h.drag_at(from);
                h.step();
                h.hover_at(to);
                h.step();
                h.drop_at(to);
                format!("drag {from:?} → {to:?}")
            }
            // Resolved-rate motion into a singularity: the stretched elbow or a locked wrist.
            _ => {
                counts[7] += 1;
                let json = match rng.below(3) {
                    0 => r#"{"robot": "planar2r", "q": [0.0, 0.0]}"#,
                    1 => r#"{"robot": "puma560", "q": [0.0, 0.5, -0.3, 0.2, 0.0, 0.1]}"#,
                    _ => r#"{"robot": "ur5", "q": [0.1, -1.0, 0.0, -0.8, 0.0, 0.4]}"#,
                };
                let result = h.state_mut().set_json(json);
                format!("singular pose {json} → {result:?}")
            }
        };
        log.push_back(format!("{event}: {what}"));
        if log.len() > 12 {
            log.pop_front();
        }
        let t0 = std::time::Instant::now();
        h.step();
        step_time += t0.elapsed().as_secs_f64();
        // Typed garbage or Backspace may have reached the export folder field: reset it, so
        // that an export never lands outside the test's folder.
        h.state_mut().set_export_dir(export_dir.to_str().unwrap());
        let t0 = std::time::Instant::now();
        let context =
            format!("seed {seed}, event {event}; last events:\n{}", log.iter().cloned().collect::<Vec<_>>().join("\n"));
        check(&h, &context);
        check_time += t0.elapsed().as_secs_f64();
    }
    eprintln!("step {step_time:.1} s, checks {check_time:.1} s");
    counts[8] = events;
    eprintln!(
        "storm of {events} events (seed {seed}): clicks {}, sliders {}, typing {}, switches {}, uploads {}, keys {}, drags {}, singular poses {}",
        counts[0], counts[1], counts[2], counts[3], counts[4], counts[5], counts[6], counts[7]
    );
}
