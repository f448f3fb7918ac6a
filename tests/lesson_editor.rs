//! A lecturer writes a lesson in the app (egui_kittest on a wgpu device): three steps recorded
//! from the view (a built-in, a defined robot, a robot by link served from `web/robots`),
//! reordered, questions made by pointing at live quantities, undo and redo, the JSON downloaded
//! and read back, the lesson tried as a student with answers checked at the live pose, and the
//! `#lessondata=` link that holds the whole lesson.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use jaclab::app::JaclabApp;
use jaclab::lesson::question_form::FormKind;
use jaclab::lesson::{Given, Lesson, StepRobot};

mod common;

use common::screen::harness_sized;

const PAGE: &str = "http://127.0.0.1:8000/course/index.html";

/// Answers the app's fetches from `web/` as a server at `http://127.0.0.1:8000/course/` would
/// (natively nothing fetches: a frame drawn with requests left would refuse them).
fn serve(h: &mut Harness<'_, JaclabApp>) {
    for _ in 0..6 {
        let asked = h.state_mut().take_fetch_requests();
        if asked.is_empty() {
            break;
        }
        for url in asked {
            let path = url.strip_prefix("http://127.0.0.1:8000/course/").unwrap_or("");
            let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web").join(path);
            let answer = std::fs::read(&file).map_err(|_| "HTTP 404 Not Found".to_owned());
            h.state_mut().fetched(&url, answer);
        }
        // One frame: the meshes are asked for after the first frame with the robot.
        h.step();
    }
    h.run();
}

fn click(h: &mut Harness<'_, JaclabApp>, label: &str) {
    h.get_by_label(label).click();
    h.run();
}

#[test]
fn a_lecturer_records_three_robots_adds_questions_and_the_downloaded_lesson_reads_back() {
    let mut h = harness_sized(1500.0, 1100.0);
    h.state_mut().set_page_address(PAGE);
    h.run();
    click(&mut h, "write a lesson…");
    click(&mut h, "new lesson");
    // 1. A built-in: the UR5 with θ₅ = 0 (four parallel axes: rank 5).
    h.state_mut().set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, 0, 0.2]}"#).unwrap();
    h.run();
    click(&mut h, "add this view as a step");
    // 2. A robot defined in the app (a link's def=).
    h.state_mut().apply_hash("def=dh;standard;arm;r,0,pi/2,0.4,0;r,0.5,0,0,0;r,0.4,0,0,0&q=0.1,0.2,0.3");
    h.run();
    click(&mut h, "add this view as a step");
    // 3. A robot by link, fetched from the course site, at a pose of its own.
    h.state_mut().apply_hash("urdf=robots/jaclab_sample_description/urdf/one_arm.urdf");
    serve(&mut h);
    assert!(h.state().error().is_none(), "{:?}", h.state().error());
    h.state_mut().set_json(r#"{"q": [0.2, -0.4, 0.9, 0.1, 0.6, 0.3]}"#).unwrap();
    h.run();
    click(&mut h, "add this view as a step");
    assert_eq!(h.state_mut().lesson_editor().draft.steps.len(), 3);
    // Reorder: the robot by link second.
    click(&mut h, "move up step 3");
    let labels: Vec<String> =
        h.state_mut().lesson_editor().draft.steps.iter().map(|s| s.robot.as_ref().unwrap().label()).collect();
    assert_eq!(labels[0], "ur5");
    assert_eq!(labels[1], "url:http://127.0.0.1:8000/course/robots/jaclab_sample_description/urdf/one_arm.urdf");
    assert_eq!(labels[2], "defined:arm");
    // A joints question on step 1: the detected four-parallel pattern.
    click(&mut h, "1. Step 1");
    {
        let editor = h.state_mut().lesson_editor();
        editor.draft.steps[0].title = "The UR5 with θ₅ = 0".to_owned();
        editor.form.kind = FormKind::Joints;
        editor.form.joints_from = 3;
        editor.form.prompt = "Which four axes are parallel?".to_owned();
    }
    h.run();
    click(&mut h, "set the question");
    let draft = h.state_mut().lesson_editor().draft.lesson("draft").unwrap();
    let message = h.state_mut().lesson_editor().message.clone();
    assert_eq!(h.state().answer_at_step(&draft, 1), Ok("2, 3, 4, 6".to_owned()), "{message:?}");
    assert!(h.query_by_label_contains("answer at the recorded step: 2, 3, 4, 6").is_some());
    // A numeric question on step 2: σ_min of the lab's arm, to 3 significant figures.
    click(&mut h, "2. Step 3");
    {
        let editor = h.state_mut().lesson_editor();
        editor.form.kind = FormKind::Numeric;
        editor.form.quantity = 1;
        editor.form.by_figures = true;
        editor.form.figures = 3;
        editor.form.prompt = "What is σ_min here?".to_owned();
    }
    h.run();
    click(&mut h, "set the question");
    let recorded = h.state_mut().lesson_editor().draft.clone();
    let lesson = recorded.lesson("draft").unwrap();
    let sigma = h.state().answer_at_step(&lesson, 2).unwrap();
    assert!(
        h.query_by_label_contains(&format!("answer at the recorded step: {sigma} (to 3 significant figures)"))
            .is_some()
    );
    // Undo takes the question away, redo brings it back.
    click(&mut h, "undo");
    assert!(h.state_mut().lesson_editor().draft.steps[1].question.is_none());
    click(&mut h, "redo");
    assert!(h.state_mut().lesson_editor().draft.steps[1].question.is_some());
    // Download, and read the file back: the same steps and answers.
    let dir = std::env::temp_dir().join(format!("jaclab-editor-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    h.state_mut().set_export_dir(dir.to_str().unwrap());
    click(&mut h, "download lesson JSON");
    let text = std::fs::read_to_string(dir.join("A_new_lesson.json"))
        .unwrap_or_else(|_| panic!("downloaded: {:?}", std::fs::read_dir(&dir).unwrap().collect::<Vec<_>>()));
    std::fs::remove_dir_all(&dir).unwrap();
    let file = Lesson::parse("downloaded", &text).unwrap();
    assert_eq!(file.steps, recorded.steps);
    assert!(matches!(file.steps[1].robot, Some(StepRobot::Link(_))));
    assert!(matches!(file.steps[2].robot, Some(StepRobot::Defined(_))));
    assert_eq!(h.state().answer_at_step(&file, 2).unwrap(), sigma);
    // Tried as a student: step 1 right, then the arm moves and the same answer is wrong.
    click(&mut h, "1. The UR5 with θ₅ = 0 · question");
    click(&mut h, "try the lesson");
    assert_eq!(h.state().lesson_run().map(|r| r.step), Some(1));
    assert!(h.state_mut().answer(&Given::Set(vec![2, 3, 4, 6])).unwrap().correct);
    h.state_mut().set_json(r#"{"q": [0.3, -1.2, 1.4, -1.6, 0.4, 0.2]}"#).unwrap();
    h.run();
    assert!(!h.state_mut().answer(&Given::Set(vec![2, 3, 4, 6])).unwrap().correct, "no four parallel axes now");
    assert!(h.state_mut().answer(&Given::Set(vec![])).unwrap().correct);
    // Step 2 shows the robot by link at its recorded pose; σ_min to 3 figures is right.
    h.state_mut().go_to_step(2).unwrap();
    serve(&mut h);
    assert_eq!(h.state().state().q, [0.2, -0.4, 0.9, 0.1, 0.6, 0.3]);
    let typed: f64 = sigma.parse().unwrap();
    assert!(h.state_mut().answer(&Given::Number(typed)).unwrap().correct, "{typed}");
    assert!(!h.state_mut().answer(&Given::Number(typed * 1.01)).unwrap().correct);
    // The link that holds the whole lesson opens it in a fresh app at the same step.
    let hash = h.state().hash();
    assert!(hash.starts_with("lessondata="), "{hash}");
    let mut other = JaclabApp::headless().unwrap();
    other.set_page_address(PAGE);
    other.apply_hash(&hash);
    assert_eq!(other.lesson_run().map(|r| (r.step, r.lesson.steps.clone())), Some((2, recorded.steps.clone())));
}

#[test]
fn a_robot_opened_from_files_is_recorded_where_the_course_will_host_it() {
    let mut h = harness_sized(1500.0, 1000.0);
    h.state_mut().set_page_address(PAGE);
    h.run();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web/robots");
    let mut files = jaclab::robots::files::FileSet::new("jaclab_sample_description");
    files.add_dir(&root.join("jaclab_sample_description")).unwrap();
    h.state_mut().open_files(files).unwrap();
    h.state_mut()
        .set_json(r#"{"urdf": "urdf/one_arm.urdf", "tip": "tool0", "q": [0.2, -0.4, 0.9, 0.1, 0.6, 0.3]}"#)
        .unwrap();
    h.run();
    click(&mut h, "write a lesson…");
    click(&mut h, "add this view as a step");
    let editor = h.state_mut().lesson_editor();
    let Some(StepRobot::Link(link)) = editor.draft.steps[0].robot.clone() else { panic!("{:?}", editor.draft.steps) };
    assert_eq!(link.urdf, "../robots/jaclab_sample_description/urdf/one_arm.urdf");
    let note = editor.hosting.clone().unwrap_or_default();
    assert!(note.contains("put the folder 'jaclab_sample_description' into robots/"), "{note}");
    assert!(h.query_by_label_contains("beside the folder of the lesson file").is_some());
    // While the files are open they are that robot: the answer is computed, the lesson tried.
    {
        let editor = h.state_mut().lesson_editor();
        editor.form.kind = FormKind::Numeric;
        editor.form.quantity = 0;
        editor.form.prompt = "rank?".to_owned();
    }
    h.run();
    click(&mut h, "set the question");
    let draft = h.state_mut().lesson_editor().draft.lesson("d").unwrap();
    assert_eq!(h.state().answer_at_step(&draft, 1), Ok("6".to_owned()));
    assert!(h.query_by_label_contains("answer at the recorded step: 6").is_some());
    click(&mut h, "try the lesson");
    assert!(h.state_mut().take_fetch_requests().is_empty(), "no fetch: the open files are the robot");
    assert!(h.state_mut().answer(&Given::Number(6.0)).unwrap().correct);
    // Hosted as the note says (lessons/x.json beside robots/), the same lesson fetches it there.
    let text = h.state_mut().lesson_editor().draft.to_json();
    let mut hosted = JaclabApp::headless().unwrap();
    hosted.set_page_address("https://lms.example.edu/course/view.php");
    hosted.open_lesson("https://site.example.edu/lessons/x.json", 1);
    let _ = hosted.take_fetch_requests();
    assert!(hosted.lesson_fetched("https://site.example.edu/lessons/x.json", &Ok(text.into_bytes())));
    assert_eq!(
        hosted.take_fetch_requests(),
        ["https://site.example.edu/robots/jaclab_sample_description/urdf/one_arm.urdf"]
    );
    // A lesson link of a small lesson fits.
    click(&mut h, "copy lesson link");
    assert!(h.state_mut().lesson_editor().message.is_none(), "{:?}", h.state_mut().lesson_editor().message);
}

#[test]
fn every_control_of_the_editor_is_named_for_a_screen_reader() {
    use eframe::egui::accesskit::Role;
    use egui_kittest::kittest::NodeT;
    let mut h = harness_sized(1500.0, 1100.0);
    h.run();
    click(&mut h, "write a lesson…");
    click(&mut h, "add this view as a step");
    h.state_mut().lesson_editor().draft.steps[0].text = "The **PUMA** at home: e^{ξ̂₁θ₁}".to_owned();
    for kind in [FormKind::Numeric, FormKind::Joints, FormKind::Multiple] {
        {
            let editor = h.state_mut().lesson_editor();
            editor.form.kind = kind;
            editor.form.quantity = 2; // an entry (i, j): row and column controls
            editor.form.joints_from = 4; // columns independent of a joint: the joint control
            editor.form.choices = "yes\nno".to_owned();
        }
        h.run();
        let window = h.get_by_label("Lesson editor");
        let window = window.parent().unwrap_or(window);
        let controls = [
            Role::Button,
            Role::TextInput,
            Role::MultilineTextInput,
            Role::CheckBox,
            Role::ComboBox,
            Role::RadioButton,
            Role::SpinButton,
            Role::Slider,
        ];
        let mut seen = 0;
        for node in window.children_recursive() {
            let a = node.accesskit_node();
            if controls.contains(&a.role()) {
                seen += 1;
                let name = a.label().unwrap_or_default();
                assert!(!name.trim().is_empty(), "{kind:?}: an unnamed {:?} in the editor ({:?})", a.role(), a.value());
            }
        }
        assert!(seen >= 15, "{kind:?}: {seen} controls found");
        // Nothing in the whole screen is a command without a name (egui's window title bar
        // was one: axe-core's aria-command-name in the browser).
        for node in h.root().children_recursive() {
            let a = node.accesskit_node();
            let pressable = a.data().supports_action(eframe::egui::accesskit::Action::Click);
            let command = matches!(a.role(), Role::Button | Role::Unknown | Role::GenericContainer);
            if pressable && command {
                let name = a.label().or(a.value()).unwrap_or_default();
                assert!(
                    !name.trim().is_empty(),
                    "{kind:?}: a nameless {:?} you can press at {:?} ({:?})",
                    a.role(),
                    a.bounding_box(),
                    a.data()
                );
            }
        }
    }
    // The preview reads the formula as words, as the lesson panel does.
    let window = h.get_by_label("Lesson editor");
    let window = window.parent().unwrap_or(window);
    let spoken: Vec<String> = window.children_recursive().filter_map(|n| n.accesskit_node().value()).collect();
    assert!(spoken.iter().any(|v| v.contains("PUMA") && v.contains("to the power")), "{spoken:?}");
}

#[test]
fn an_entry_question_points_at_the_matrix_cell_clicked() {
    let mut h = harness_sized(1500.0, 1100.0);
    h.run();
    h.state_mut().set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, 0.7, 0.2], "row_order": "wv"}"#).unwrap();
    h.run();
    click(&mut h, "write a lesson…");
    click(&mut h, "add this view as a step");
    {
        let editor = h.state_mut().lesson_editor();
        editor.form.kind = FormKind::Numeric;
        editor.form.quantity = 2;
        editor.form.by_figures = false;
        editor.form.prompt = "What is this entry?".to_owned();
    }
    h.run();
    // Row vy (2 in [v; ω]), column 3: shown in the fifth row with ω first.
    let j = h.state().jacobian().unwrap();
    let text = format!("{:+.4}", j[(1, 2)]);
    let same = (0..6).flat_map(|r| (0..6).map(move |c| (r, c))).filter(|&(r, c)| format!("{:+.4}", j[(r, c)]) == text);
    assert_eq!(same.count(), 1, "{text} is one cell");
    h.get_by_label(&text).click();
    h.run();
    assert_eq!(h.state_mut().lesson_editor().form.entry, (2, 3));
    click(&mut h, "set the question");
    let draft = h.state_mut().lesson_editor().draft.lesson("d").unwrap();
    assert_eq!(h.state().answer_at_step(&draft, 1).unwrap(), format!("{:.4}", j[(1, 2)]));
}

#[test]
fn a_lesson_file_opened_or_dropped_opens_the_lesson_and_the_editor_on_it() {
    let mut h = harness_sized(1500.0, 1000.0);
    h.run();
    let text = std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web/lessons/scara-columns.json"));
    let mut files = jaclab::robots::files::FileSet::new("scara-columns.json");
    files.add("scara-columns.json", text.unwrap()).unwrap();
    h.state_mut().open_files(files).unwrap();
    h.run();
    assert_eq!(h.state().lesson_run().map(|r| (r.step, r.lesson.len())), Some((1, 3)));
    assert_eq!(h.state().state().robot, "scara");
    assert_eq!(h.state_mut().lesson_editor().draft.steps.len(), 3);
    let mut bad = jaclab::robots::files::FileSet::new("bad.json");
    bad.add("bad.json", br#"{"version": 1, "title": "t", "steps": [{"title": "a"}]}"#.to_vec()).unwrap();
    let e = h.state_mut().open_files(bad).unwrap_err();
    assert!(e.contains("step 1, field 'text'"), "{e}");
    assert_eq!(h.state().lesson_run().map(|r| r.lesson.len()), Some(3), "the open lesson stays");
}

#[test]
fn the_editor_matches_its_snapshot() {
    let mut h = harness_sized(1500.0, 1000.0);
    h.state_mut().set_json(r#"{"robot": "ur5", "q": [0.3, -1.2, 1.4, -1.6, 0, 0.2]}"#).unwrap();
    h.run();
    click(&mut h, "write a lesson…");
    click(&mut h, "add this view as a step");
    {
        let editor = h.state_mut().lesson_editor();
        editor.draft.title = "The UR5's singularities".to_owned();
        editor.draft.steps[0].title = "Wrist 2 at zero".to_owned();
        editor.draft.steps[0].text =
            "Four axes are parallel: **rank 5**. The columns are ξ'ᵢ = Ad(e^{ξ̂₁θ₁}) ξᵢ.".to_owned();
        editor.form.kind = FormKind::Numeric;
        editor.form.quantity = 0;
        editor.form.prompt = "What is the rank of J?".to_owned();
    }
    h.run();
    click(&mut h, "set the question");
    common::screen::screen_snapshot(&mut h, "app_lesson_editor");
}

#[test]
fn deleting_a_step_from_the_list_keeps_the_editor_running() {
    // Found by the UI event storm: a delete inside the list's loop left it walking steps that
    // were gone.
    let mut h = harness_sized(1500.0, 1000.0);
    h.run();
    click(&mut h, "write a lesson…");
    click(&mut h, "add this view as a step");
    click(&mut h, "add this view as a step");
    click(&mut h, "delete step 1");
    assert_eq!(h.state_mut().lesson_editor().draft.steps.len(), 1);
    assert_eq!(h.state_mut().lesson_editor().selected, Some(0));
    click(&mut h, "duplicate step 1");
    click(&mut h, "move up step 2");
    click(&mut h, "delete step 2");
    click(&mut h, "delete step 1");
    assert!(h.state_mut().lesson_editor().draft.steps.is_empty());
    assert_eq!(h.state_mut().lesson_editor().selected, None);
}

#[test]
fn a_lesson_set_by_the_page_is_drawn_without_waiting_for_an_input() {
    // (A course page's set({lesson}) changed the lesson but asked for no frame: the page kept
    // showing the old one until the pointer moved.)
    let mut h = harness_sized(1400.0, 900.0);
    h.state_mut().set_json(r#"{"robot": "planar2r", "q": [0.3, 1.1]}"#).unwrap();
    h.run();
    assert!(!h.ctx.has_requested_repaint(), "the harness ran until nothing more was asked");
    let lesson = r#"{"lesson": {"version": 1, "title": "A new lesson", "steps": [
        {"title": "Step 1", "text": "Look at the arm.", "robot": "planar2r", "q": [0.3, 1.1]},
        {"title": "A second step", "text": "Two joints.", "q": [0.5, 0.2],
         "question": {"kind": "numeric", "prompt": "How many joints?", "compute": "dof"}}]}, "step": 2}"#;
    h.state_mut().set_json(lesson).unwrap();
    assert!(h.ctx.has_requested_repaint(), "set({{lesson}}) asks for the frame that shows it");
    h.run();
    assert_eq!(h.state().lesson_run().map(|r| (r.step, r.lesson.len())), Some((2, 2)));
    assert_eq!(h.state().state().q, vec![0.5, 0.2]);
    // The same lesson again, at its first step: only the step moves, and that is drawn too.
    h.state_mut().set_json(&lesson.replace(r#""step": 2}"#, r#""step": 1}"#)).unwrap();
    assert!(h.ctx.has_requested_repaint(), "a step of the open lesson asks for its frame");
}
