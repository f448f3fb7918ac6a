//! The teaching parts of the command line: `jacobian --row-order`, `render --build-step` and
//! `lesson NAME --out DIR` (the slides and their offline handout).
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use common::cli::json;
use common::cli::{ok, run};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("jaclab-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Decoded RGBA pixels of a PNG file.
fn pixels(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// How many distinct colours an image has (a blank or one-colour image has one).
fn colours(rgba: &[u8]) -> usize {
    let mut seen: Vec<[u8; 4]> = rgba.chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]).collect();
    seen.sort_unstable();
    seen.dedup();
    seen.len()
}

#[test]
fn the_row_order_switch_swaps_the_blocks_and_says_so() {
    let q = "0.1,-0.7,1.2,0.4,-0.3,0.9";
    let vw = json(&["jacobian", "--robot", "puma560", "--q", q, "--kind", "body", "--format", "json"]);
    let wv =
        json(&["jacobian", "--robot", "puma560", "--q", q, "--kind", "body", "--format", "json", "--row-order", "wv"]);
    assert_eq!(vw["row_order"], "vw");
    assert_eq!(wv["row_order"], "wv");
    assert_eq!(vw["rows"], serde_json::json!(["vx", "vy", "vz", "wx", "wy", "wz"]));
    assert_eq!(wv["rows"], serde_json::json!(["wx", "wy", "wz", "vx", "vy", "vz"]));
    for r in 0..6 {
        assert_eq!(wv["jacobian"][r], vw["jacobian"][(r + 3) % 6], "row {r}");
    }
    let scara_wv = |format: &str| {
        let args =
            ["jacobian", "--robot", "scara", "--q", "0,0,0,0", "--kind", "spatial", "--row-order", "wv", "--format"];
        let mut args = args.to_vec();
        args.push(format);
        run(&args).1
    };
    let csv = scara_wv("csv");
    assert!(csv.lines().nth(1).unwrap().starts_with("wx,"), "{csv}");
    let latex = scara_wv("latex");
    assert!(latex.contains(r"% rows (\omega_x, \omega_y, \omega_z, v_x, v_y, v_z)"), "{latex}");
    let (code, _, stderr) =
        run(&["jacobian", "--robot", "scara", "--q", "0,0,0,0", "--kind", "spatial", "--row-order", "xyz"]);
    assert_eq!(code, 2, "{stderr}");
}

#[test]
fn render_draws_a_construction_step_and_refuses_one_out_of_range() {
    let dir = temp_dir("build-step");
    std::fs::create_dir_all(&dir).unwrap();
    let plain = dir.join("plain.png");
    let built = dir.join("built.png");
    let args = |out: &std::path::Path| {
        vec![
            "render".to_owned(),
            "--robot".into(),
            "scara".into(),
            "--q".into(),
            "0.4,0.6,0.2,-0.1".into(),
            "--width".into(),
            "320".into(),
            "--height".into(),
            "240".into(),
            "--msaa".into(),
            "1".into(),
            "--camera".into(),
            "0.8,0.5,2.5".into(),
            "--out".into(),
            out.display().to_string(),
        ]
    };
    let (code, _, stderr) = run(&args(&plain).iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{stderr}");
    let mut with_step = args(&built);
    with_step.extend(["--build-step", "2", "--kind", "spatial"].map(str::to_owned));
    let (code, _, stderr) = run(&with_step.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{stderr}");
    let (a, b) = (pixels(&plain), pixels(&built));
    assert_eq!((a.0, a.1), (b.0, b.1));
    let changed = a.2.chunks_exact(4).zip(b.2.chunks_exact(4)).filter(|(p, q)| p != q).count();
    assert!(changed > 200, "the construction step draws its screws and frame ({changed} pixels differ)");
    let mut too_far = args(&built);
    too_far.extend(["--build-step", "5", "--kind", "spatial"].map(str::to_owned));
    let (code, stdout, stderr) = run(&too_far.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!((code, stdout.as_str()), (1, ""));
    assert!(stderr.contains("built in steps 1 to 4"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn lesson_slides_are_written_with_a_handout_that_links_them() {
    let dir = temp_dir("slides");
    let out = dir.display().to_string();
    let (code, stdout, stderr) = run(&["lesson", "note", "--out", &out, "--width", "320", "--height", "240"]);
    assert_eq!(code, 0, "{stderr}");
    let steps = jaclab::lesson::Lesson::builtin("note").unwrap().len();
    assert!(stdout.contains(&format!("wrote {steps} steps")), "{stdout}");
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    for k in 1..=steps {
        let png = dir.join(format!("step-{k:02}.png"));
        let (w, h, rgba) = pixels(&png);
        assert_eq!((w, h), (320, 240));
        assert!(colours(&rgba) > 50, "step {k}: the picture is not blank");
        assert!(html.contains(&format!("src=\"step-{k:02}.png\"")), "the handout links step {k}");
        assert!(html.contains(&format!("id=\"step-{k}\"")));
    }
    assert!(html.contains("<pre class=\"formula\">"), "construction formulas are in the handout");
    assert!(html.contains("<details><summary>Answer</summary>"), "questions come with their answers");
    assert!(html.contains("[v; ω]"));
    // A bad lesson file: the step and field, exit 1, nothing written.
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"version": 1, "title": "t", "steps": [{"title": "a", "text": "b", "robot": "scara", "kind": "sideways"}]}"#,
    )
    .unwrap();
    let (code, stdout, stderr) =
        run(&["lesson", &bad.display().to_string(), "--out", &dir.join("bad").display().to_string()]);
    assert_eq!((code, stdout.as_str()), (1, ""));
    assert!(stderr.contains("step 1, field 'kind'"), "{stderr}");
    assert!(!dir.join("bad").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_authored_lesson_draws_its_defined_robot_and_its_robots_by_link() {
    let dir = temp_dir("authored");
    std::fs::create_dir_all(&dir).unwrap();
    let lesson = dir.join("arm.json");
    std::fs::write(
        &lesson,
        r#"{"version": 1, "title": "Our lab's arm", "steps": [
          {"title": "A defined arm", "text": "three joints from a DH table",
           "robot": {"def": "dh;standard;three;r,0,pi/2,0.4,0;r,0.5,0,0,0;r,0.4,0,0,0"}, "q": [0.1, 0.4, -0.6]},
          {"title": "Our arm, by link", "text": "the course hosts its files",
           "robot": {"urdf": "robots/jaclab_sample_description/urdf/one_arm.urdf", "tip": "tool0"},
           "q": [0.2, -0.4, 0.9, 0.1, 0.6, 0.3], "row_order": "vw",
           "question": {"kind": "numeric", "prompt": "σ_min?", "compute": "sigma_min", "significant_figures": 3}},
          {"title": "The same arm by an absolute URL", "text": "x",
           "robot": {"urdf": "https://course.example.edu/robots/jaclab_sample_description/urdf/one_arm.urdf"}}
        ]}"#,
    )
    .unwrap();
    let out = dir.join("handout");
    let robots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("web");
    let args =
        ["lesson", lesson.to_str().unwrap(), "--out", out.to_str().unwrap(), "--width", "320", "--height", "240"];
    // Without the robots' files: which step, which URDF, and how to give them.
    let (code, stdout, stderr) = run(&args);
    assert_eq!((code, stdout.as_str()), (1, ""));
    assert!(stderr.contains("step 2's robot 'robots/jaclab_sample_description/urdf/one_arm.urdf'"), "{stderr}");
    assert!(stderr.contains("--robots DIR"), "{stderr}");
    let mut with_robots: Vec<&str> = args.to_vec();
    with_robots.extend(["--robots", robots.to_str().unwrap()]);
    let stdout = ok(&with_robots);
    assert!(stdout.contains("wrote 3 steps"), "{stdout}");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("defined:three · geometric · q = (0.1000, 0.4000, −0.6000)"), "{html}");
    assert!(html.contains("url:robots/jaclab_sample_description/urdf/one_arm.urdf"));
    assert!(html.contains("<em>(to 3 significant figures)</em>"));
    // The URDF's joints head the matrix of steps 2 and 3.
    assert!(html.matches("<th>shoulder_pan</th>").count() >= 2, "{html}");
    let (_, _, first) = pixels(&out.join("step-01.png"));
    let (_, _, second) = pixels(&out.join("step-02.png"));
    assert!(colours(&first) > 50 && colours(&second) > 50);
    assert_ne!(first, second, "two robots, two pictures");
    std::fs::remove_dir_all(&dir).unwrap();
}
