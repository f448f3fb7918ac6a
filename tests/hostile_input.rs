//! Nothing a user can type, paste, upload or link breaks anything: random text, and valid
//! inputs with random cuts, insertions and replacements, go through every parser of user input
//! (URDF, robot definitions as JSON and in the link, Lynch–Park paste, numbers with units, the
//! URL fragment, `set()`), and whatever comes back is an `Ok` that works or a typed error,
//! never a panic. A parsed robot's Jacobian and analysis are computed too.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use std::path::Path;

use jaclab::app::JaclabApp;
use jaclab::kinematics::{AnalysisOptions, Chain, JacobianKind};
use jaclab::robots::definition::RobotDefinition;
use jaclab::robots::lynch_park::parse_pasted;
use proptest::prelude::*;

const URDF: &str = include_str!("../web/robots/jaclab_sample_description/urdf/two_arms.urdf");
const DH_JSON: &str = include_str!("data/robots/spong_elbow.json");
const POE_JSON: &str = include_str!("data/robots/lynch_park_ur5.json");
const PASTE: &str = "M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
Slist = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T";
const HASH: &str = "robot=ur5&q=0.1,0.2,pi/2,30deg,-1,0&kind=body&frame=tool&point=0,0,0.1&show=arm,axes,frames";

/// Where the parsers' errors are typed: every chain that comes out is used.
/// A lesson with every question kind and carried-over fields.
const LESSON: &str = r#"{"version": 1, "title": "t", "steps": [
  {"title": "a", "text": "**b** `c` *d*\n\n- e\n1. f", "robot": "ur5", "q": [0.3, -1.2, 0, -1.2, 1.4, 0.2], "kind": "body", "build_step": 3,
   "question": {"kind": "joints", "prompt": "?", "compute": "pattern:parallel-coplanar"}},
  {"title": "g", "text": "h", "params": {"d1": 0.1}, "show": "arm,screws", "camera": [0.1, 0.2, 1.5], "highlight_column": 2,
   "question": {"kind": "single", "prompt": "?", "choices": ["yes", "no"], "compute": "singular"}},
  {"title": "i", "text": "j", "robot": "scara", "qdot": [1, 0, 0, 0], "point": [0, 0, "0.1"], "frame": "tool",
   "question": {"kind": "numeric", "prompt": "?", "answer": "pi/2", "tolerance": 0.01}}
]}"#;

fn exercise(chain: &Chain) {
    let q = vec![0.3; chain.dof_count()];
    for kind in JacobianKind::ALL {
        let _ = chain.jacobian(kind, &q, &Default::default(), 1e-9);
    }
    let _ = chain.analyze(&q, &AnalysisOptions::default());
}

/// A char boundary at or below `at`.
fn floor(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

/// One random edit of `text`: a cut, an insertion of `piece`, or a replacement by it.
fn mutate(text: &str, edit: u8, a: usize, b: usize, piece: &str) -> String {
    let (a, b) = (floor(text, a % (text.len() + 1)), floor(text, b % (text.len() + 1)));
    let (lo, hi) = (a.min(b), a.max(b));
    match edit % 3 {
        0 => format!("{}{}", &text[..lo], &text[hi..]),
        1 => format!("{}{piece}{}", &text[..lo], &text[lo..]),
        _ => format!("{}{piece}{}", &text[..lo], &text[hi..]),
    }
}

/// `n` cases, or `PROPTEST_CASES` for a longer hunt (`PROPTEST_CASES=20000 cargo test --test
/// hostile_input`); CI runs the short one.
fn cases(n: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(n);
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

/// Pieces that parsers of these formats trip on.
fn piece() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<String>(),
        Just("NaN".to_owned()),
        Just("inf".to_owned()),
        Just("-1e309".to_owned()),
        Just("<joint name=\"x\" type=\"revolute\">".to_owned()),
        Just("<!DOCTYPE r [<!ENTITY e \"&e;\">]>".to_owned()),
        Just("]]]]".to_owned()),
        Just("[[[[[[[[[[".to_owned()),
        Just("\u{0}\u{200B}\u{FEFF}".to_owned()),
        Just("\"limits\": [3, -3]".to_owned()),
        Just("pi/0".to_owned()),
        Just("&q=".to_owned()),
        Just("%ZZ%".to_owned()),
    ]
}

proptest! {
    #![proptest_config(cases(200))]

    #[test]
    fn urdf_text_never_panics(edit in any::<u8>(), a in any::<usize>(), b in any::<usize>(), p in piece(), noise in any::<String>()) {
        for text in [mutate(URDF, edit, a, b, &p), noise] {
            let _ = jaclab::robots::urdf::parse(&text, Path::new("fuzz.urdf"));
            if let Ok(chain) = jaclab::robots::urdf::chain_from_str(&text, Path::new("fuzz.urdf"), None, None) {
                exercise(&chain);
            }
            let _ = jaclab::robots::urdf::parse_bytes(text.as_bytes(), Path::new("fuzz.urdf"));
        }
    }

    #[test]
    fn robot_definitions_never_panic(edit in any::<u8>(), a in any::<usize>(), b in any::<usize>(), p in piece(), noise in any::<String>()) {
        for text in [mutate(DH_JSON, edit, a, b, &p), mutate(POE_JSON, edit, a, b, &p), noise.clone()] {
            if let Ok(definition) = RobotDefinition::from_json(&text) {
                if let Ok(chain) = definition.chain() {
                    exercise(&chain);
                }
                // What goes into a link comes back out of it.
                let compact = definition.to_compact();
                prop_assert!(RobotDefinition::from_compact(&compact).is_ok(), "{compact}");
            }
        }
        let compact = RobotDefinition::from_json(DH_JSON).unwrap().to_compact();
        for text in [mutate(&compact, edit, a, b, &p), noise] {
            if let Ok(chain) = RobotDefinition::from_compact(&text).and_then(|d| d.chain()) {
                exercise(&chain);
            }
        }
    }

    #[test]
    fn pasted_screw_lists_never_panic(edit in any::<u8>(), a in any::<usize>(), b in any::<usize>(), p in piece(), noise in any::<String>()) {
        for text in [mutate(PASTE, edit, a, b, &p), noise] {
            if let Ok(poe) = parse_pasted(&text, "pasted")
                && let Ok(chain) = RobotDefinition::Poe(poe).chain()
            {
                exercise(&chain);
            }
        }
    }

    #[test]
    fn lesson_files_and_texts_never_panic(edit in any::<u8>(), a in any::<usize>(), b in any::<usize>(), p in piece(), noise in any::<String>()) {
        let example = include_str!("../web/lessons/scara-columns.json");
        for text in [mutate(example, edit, a, b, &p), mutate(LESSON, edit, a, b, &p), noise.clone()] {
            if let Ok(lesson) = jaclab::lesson::Lesson::parse("fuzz.json", &text) {
                // Every step of a lesson that parsed resolves and its robot computes.
                for k in 1..=lesson.len() {
                    let state = lesson.resolve(k);
                    prop_assert!(state.is_ok(), "step {k}: {state:?}");
                    if let Ok(state) = state {
                        let chain = state.chain();
                        prop_assert!(chain.is_ok());
                        if let Ok(chain) = chain {
                            prop_assert_eq!(state.q.len(), chain.dof_count());
                            exercise(&chain);
                        }
                    }
                }
            }
            let _ = jaclab::lesson::markdown::to_html(&text);
        }
        let _ = jaclab::lesson::markdown::parse(&noise);
    }

    #[test]
    fn map_requests_never_panic(x in 0usize..9, y in 0usize..9, lo in prop::num::f64::ANY, hi in prop::num::f64::ANY,
                               w in 0usize..40, h in 0usize..40, measure in 0usize..4, rows in 0usize..3, tol in prop::num::f64::ANY,
                               robot in 0usize..7, q in prop::collection::vec(prop::num::f64::ANY, 0..8)) {
        use jaclab::kinematics::dexterity::Measure;
        use jaclab::kinematics::joint_map::MapSpec;
        use jaclab::kinematics::RowSet;
        let spec_robot = &jaclab::robots::builtin::BUILTINS[robot % jaclab::robots::builtin::BUILTINS.len()];
        let chain = spec_robot.chain(&[]).unwrap();
        let spec = MapSpec {
            x,
            y,
            x_range: Some((lo, hi)),
            y_range: None,
            width: w,
            height: h,
            measure: Measure::ALL[measure],
            rows: [RowSet::All, RowSet::Linear, RowSet::Angular][rows],
            tolerance: tol,
        };
        // Garbage joint values, and then a valid pose: both are an Ok map or a typed error.
        let _ = chain.joint_map(&q, &spec);
        let valid = vec![0.3; chain.dof_count()];
        if let Ok(map) = chain.joint_map(&valid, &spec) {
            prop_assert_eq!(map.values.len(), w * h);
            let _ = jaclab::render::map_image::map_image(&map, 1, Some([0.0, 0.0]));
        }
    }

    #[test]
    fn numbers_with_units_never_panic(edit in any::<u8>(), a in any::<usize>(), b in any::<usize>(), p in piece(), noise in any::<String>()) {
        // `nan`, `inf` and `pi/0` do parse (module docs): what takes the number refuses it.
        for text in [mutate("-2*pi/3 + 30deg", edit, a, b, &p), noise] {
            let _ = jaclab::units::parse_number("value", &text);
        }
    }
}

proptest! {
    #![proptest_config(cases(48))]

    /// A link or a page's `set()` with anything in it leaves the app consistent: as many joint
    /// values as joints, a Jacobian or a reason.
    #[test]
    fn links_and_set_never_break_the_app(edit in any::<u8>(), a in any::<usize>(), b in any::<usize>(), p in piece(), noise in any::<String>()) {
        let mut app = JaclabApp::headless().unwrap();
        app.apply_hash(&mutate(HASH, edit, a, b, &p));
        prop_assert_eq!(app.state().q.len(), app.robot().chain.dof_count());
        prop_assert!(app.state().q.iter().all(|x| x.is_finite()), "{:?}", app.state().q);
        let set = mutate(r#"{"robot": "panda", "q": [0, 0.1, 0, -1.5, 0, 1.6, 0.7], "kind": "analytical-zyz"}"#, edit, a, b, &p);
        let _ = app.set_json(&set);
        let _ = app.set_json(&noise);
        prop_assert_eq!(app.state().q.len(), app.robot().chain.dof_count());
        prop_assert!(app.state().q.iter().all(|x| x.is_finite()), "{:?}", app.state().q);
        let _ = app.jacobian();
        let _ = app.analysis();
        let _ = app.state_json();
        // Lessons by link, moved by set() and answered with anything.
        app.apply_hash(&mutate("lesson=note&step=4&embed=1&build=2", edit, a, b, &p));
        let _ = app.set_json(&mutate(r#"{"lesson": "note", "step": 26, "build_step": 3, "row_order": "wv"}"#, edit, a, b, &p));
        let _ = app.answer_json(&noise);
        let _ = app.answer_json(&mutate("[4, 6]", edit, a, b, &p));
        let _ = app.lesson_json();
        let _ = app.shown_matrix();
        prop_assert_eq!(app.state().q.len(), app.robot().chain.dof_count());
        prop_assert!(app.state().q.iter().all(|x| x.is_finite()), "{:?}", app.state().q);
        prop_assert!(app.state().build_step.is_none_or(|k| k >= 1 && k <= app.construction_steps()));
    }
}

#[test]
fn joint_values_that_are_not_finite_stay_out_of_the_app() {
    for hash in ["robot=ur5&q=pi/0,0,0,0,0,0", "robot=ur5&q=nan,0,0,0,0,0", "robot=ur5&q=inf,-inf,0,0,0,0"] {
        let mut app = JaclabApp::headless().unwrap();
        app.apply_hash(hash);
        assert_eq!(app.state().robot, "ur5", "{hash}");
        assert!(app.state().q.iter().all(|x| x.is_finite()), "{hash}: {:?}", app.state().q);
    }
}
