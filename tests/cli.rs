//! The `jaclab` binary: output formats carry the library's exact numbers, and every class of
//! bad input exits non-zero with one line on stderr and nothing on stdout.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use std::process::Command;

use common::cli::{BIN, json, ok, run};
use common::robot;
use serde_json::Value;

fn data(name: &str) -> String {
    format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn jacobian_json_has_the_documented_keys_and_exact_numbers() {
    let q = [0.1, -0.7, 1.2, 0.4, -0.3, 0.9];
    let q_text = q.map(|x| x.to_string()).join(",");
    let v = json(&["jacobian", "--robot", "puma560", "--q", &q_text, "--kind", "spatial", "--format", "json"]);
    for key in ["robot", "kind", "rows", "joints", "q", "jacobian", "base_from_tool"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["robot"], "puma560");
    assert_eq!(v["kind"], "spatial");
    assert_eq!(v["rows"], serde_json::json!(["vx", "vy", "vz", "wx", "wy", "wz"]));
    assert_eq!(v["joints"], serde_json::json!(["q1", "q2", "q3", "q4", "q5", "q6"]));
    let expected = robot("puma560").spatial_jacobian(&q).unwrap();
    let rows = v["jacobian"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    for (r, row) in rows.iter().enumerate() {
        let row = row.as_array().unwrap();
        assert_eq!(row.len(), 6);
        for (c, x) in row.iter().enumerate() {
            let x = x.as_f64().unwrap();
            let e = expected[(r, c)];
            assert!(x == e || (x == 0.0 && e == 0.0), "J[{r},{c}] = {x} vs {e}");
        }
    }
    let pose = v["base_from_tool"].as_array().unwrap();
    assert_eq!(pose.len(), 4);
    assert_eq!(pose[3], serde_json::json!([0.0, 0.0, 0.0, 1.0]));
}

#[test]
fn analytical_rows_are_named_by_angle() {
    let v = json(&[
        "jacobian",
        "--robot",
        "ur5",
        "--q",
        "0.1,-1,1,0.4,0.5,0.2",
        "--kind",
        "analytical-zyz",
        "--format",
        "json",
    ]);
    assert_eq!(v["rows"], serde_json::json!(["x", "y", "z", "phi", "theta", "psi"]));
    let v = json(&[
        "jacobian",
        "--robot",
        "ur5",
        "--q",
        "0.1,-1,1,0.4,0.5,0.2",
        "--kind",
        "analytical-rpy",
        "--format",
        "json",
    ]);
    assert_eq!(v["rows"], serde_json::json!(["x", "y", "z", "roll", "pitch", "yaw"]));
}

#[test]
fn csv_latex_and_table_formats() {
    let args = ["jacobian", "--robot", "planar2r", "--q", "pi/2,-pi/2", "--kind", "geometric"];
    let csv = ok(&[&args[..], &["--format", "csv"]].concat());
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "row,q1,q2");
    assert_eq!(lines.len(), 7);
    // Spong: at q = (π/2, −π/2) the tool is at (1, 1): J_v = [[-1, 0], [1, 1]].
    let vx: Vec<f64> = lines[1].split(',').skip(1).map(|x| x.parse().unwrap()).collect();
    let vy: Vec<f64> = lines[2].split(',').skip(1).map(|x| x.parse().unwrap()).collect();
    assert!((vx[0] + 1.0).abs() < 1e-15 && vx[1].abs() < 1e-15, "{vx:?}");
    assert!((vy[0] - 1.0).abs() < 1e-15 && (vy[1] - 1.0).abs() < 1e-15, "{vy:?}");
    let latex = ok(&[&args[..], &["--format", "latex"]].concat());
    assert!(latex.contains("J = \\begin{bmatrix}") && latex.trim_end().ends_with("\\end{bmatrix}"), "{latex}");
    assert_eq!(latex.matches("\\\\\n").count(), 6);
    let table = ok(&args);
    assert!(table.contains("[v; ω], linear first"), "{table}");
    for label in ["vx", "vy", "vz", "wx", "wy", "wz", "q1", "q2", "base_from_tool"] {
        assert!(table.contains(label), "{label} missing from\n{table}");
    }
}

#[test]
fn frame_and_point_options_change_the_geometric_jacobian() {
    let base =
        json(&["jacobian", "--robot", "ur5", "--q", "0.1,-1,1,0.4,0.5,0.2", "--kind", "geometric", "--format", "json"]);
    let tool = json(&[
        "jacobian",
        "--robot",
        "ur5",
        "--q",
        "0.1,-1,1,0.4,0.5,0.2",
        "--kind",
        "geometric",
        "--frame",
        "tool",
        "--format",
        "json",
    ]);
    let body =
        json(&["jacobian", "--robot", "ur5", "--q", "0.1,-1,1,0.4,0.5,0.2", "--kind", "body", "--format", "json"]);
    assert_eq!(tool["frame"], "tool");
    assert_ne!(base["jacobian"], tool["jacobian"]);
    let (a, b) = (tool["jacobian"].as_array().unwrap(), body["jacobian"].as_array().unwrap());
    for (ra, rb) in a.iter().zip(b) {
        for (x, y) in ra.as_array().unwrap().iter().zip(rb.as_array().unwrap()) {
            assert!((x.as_f64().unwrap() - y.as_f64().unwrap()).abs() < 1e-13);
        }
    }
    let point = json(&[
        "jacobian",
        "--robot",
        "ur5",
        "--q",
        "0.1,-1,1,0.4,0.5,0.2",
        "--kind",
        "geometric",
        "--point",
        "0,0,0.1",
        "--format",
        "json",
    ]);
    assert_eq!(point["point_in_tool"], serde_json::json!([0.0, 0.0, 0.1]));
    assert_ne!(point["jacobian"], base["jacobian"]);
}

#[test]
fn analyze_json_reports_a_wrist_singularity() {
    let v = json(&["analyze", "--robot", "puma560", "--q", "0,0.5,-0.3,0.2,0,0.1", "--format", "json"]);
    for key in [
        "rank",
        "tolerance",
        "rows",
        "singular_values",
        "manipulability",
        "condition_number",
        "singular",
        "lost_directions",
        "null_space",
        "patterns",
        "wrist",
        "ellipsoids",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["rank"], 5);
    assert_eq!(v["tolerance"], 1e-9);
    assert_eq!(v["singular"], true);
    assert_eq!(v["condition_number"], Value::Null);
    assert_eq!(v["patterns"][0]["kind"], "collinear-revolute");
    assert_eq!(v["patterns"][0]["joints"], serde_json::json!(["q4", "q6"]));
    assert!(v["wrist"]["det_j22"].as_f64().unwrap().abs() < 1e-12);
    for name in ["linear_velocity", "angular_velocity", "force"] {
        assert_eq!(v["ellipsoids"][name]["semi_axes"].as_array().unwrap().len(), 3);
    }
    let linear = json(&["analyze", "--robot", "planar2r", "--q", "0,0", "--rows", "linear", "--format", "json"]);
    assert_eq!(linear["rows"], serde_json::json!(["vx", "vy", "vz"]));
    assert_eq!(linear["rank"], 1);
    assert_eq!(linear["wrist"], Value::Null);
    let table = ok(&["analyze", "--robot", "ur5", "--q", "0.2,-1,0,-0.8,1.1,0.4"]);
    assert!(table.contains("parallel-coplanar") && table.contains("shoulder_lift, elbow, wrist_1"), "{table}");
}

#[test]
fn robots_lists_every_builtin() {
    let text = ok(&["robots"]);
    for name in ["planar2r", "scara", "elbow", "puma560", "stanford", "ur5", "panda"] {
        assert!(text.contains(name), "{name}");
    }
    let v = json(&["robots", "--format", "json"]);
    assert_eq!(v["robots"].as_array().unwrap().len(), 7);
    assert_eq!(v["robots"][6]["dof"], 7);
}

#[test]
fn urdf_robots_work_from_the_command_line() {
    let v = json(&[
        "jacobian",
        "--robot",
        &data("ur5_dh.urdf"),
        "--q",
        "0,0,0,0,0,0",
        "--kind",
        "geometric",
        "--format",
        "json",
    ]);
    assert_eq!(v["robot"], "ur5_dh");
    assert_eq!(v["joints"][0], "shoulder_pan_joint");
    let v = json(&[
        "jacobian",
        "--robot",
        &data("features.urdf"),
        "--tip",
        "tool",
        "--q",
        "0,0,0,0",
        "--kind",
        "body",
        "--format",
        "json",
    ]);
    assert_eq!(v["joints"], serde_json::json!(["j1", "j2", "slide", "wrist"]));
}

/// One line on stderr, nothing on stdout, exit status 1; the message names the problem.
fn fails(args: &[&str], needle: &str) {
    let (code, stdout, stderr) = run(args);
    assert_eq!(code, 1, "{args:?}: exit {code}, stderr {stderr}");
    assert!(stdout.is_empty(), "{args:?} printed {stdout}");
    assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(stderr.contains(needle), "{args:?}: '{needle}' not in {stderr}");
}

#[test]
fn bad_input_classes() {
    let j = |robot: &'static str, q: &'static str| vec!["jacobian", "--robot", robot, "--q", q, "--kind", "spatial"];
    fails(&j("ur6", "0"), "unknown robot 'ur6'");
    fails(&j("puma560", "0,0,0,0,0"), "expected 6 joint values");
    fails(&j("puma560", "0,0,nan,0,0,0"), "is NaN");
    fails(&j("puma560", "0,0,0,inf,0,0"), "is inf");
    fails(&j("puma560", "0,0,zero,0,0,0"), "cannot read 'zero'");
    fails(&[&j("planar2r", "0,0")[..], &["--param", "a1=-2"]].concat(), "outside its range");
    fails(&[&j("planar2r", "0,0")[..], &["--param", "a9=1"]].concat(), "has no parameter 'a9'");
    fails(&[&j("planar2r", "0,0")[..], &["--param", "a1"]].concat(), "expected name=value");
    fails(&[&j("planar2r", "0,0")[..], &["--tip", "link2"]].concat(), "URDF robots only");
    let missing = data("missing.urdf");
    fails(&["jacobian", "--robot", &missing, "--q", "0", "--kind", "body"], "cannot read URDF");
    let malformed = data("bad/malformed.urdf");
    fails(&["jacobian", "--robot", &malformed, "--q", "0", "--kind", "body"], "cannot parse URDF");
    let features = data("features.urdf");
    fails(&["jacobian", "--robot", &features, "--q", "0", "--kind", "body"], "choose one with --tip");
    fails(&["jacobian", "--robot", &features, "--tip", "nope", "--q", "0", "--kind", "body"], "no link 'nope'");
    let fixed = data("bad/fixed_only.urdf");
    fails(&["jacobian", "--robot", &fixed, "--q", "0", "--kind", "body"], "0 degrees of freedom");
    let zero_axis = data("bad/zero_axis.urdf");
    fails(&["analyze", "--robot", &zero_axis, "--q", "0"], "zero-length axis");
    let floating = data("bad/floating_on_chain.urdf");
    fails(&["analyze", "--robot", &floating, "--q", "0"], "floating");
    // Euler-angle representation singularity: a planar arm's tool z stays on base z (θ = 0).
    fails(&["jacobian", "--robot", "planar2r", "--q", "0.3,0.4", "--kind", "analytical-zyz"], "not of the arm");
    fails(&[&j("ur5", "0,0,0,0,0,0")[..], &["--point", "0,0,1"]].concat(), "fixed reference");
    fails(&["jacobian", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--kind", "geometric", "--point", "1,2"], "expected 3");
    fails(&["analyze", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--tol", "nan"], "positive finite");
    fails(&["analyze", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--tol", "-1"], "positive finite");
    // Unexpanded xacro, a robot file with a typo, --urdf where there is no folder.
    let xacro = data("only.urdf.xacro");
    fails(&["analyze", "--robot", &xacro, "--q", "0"], "expand it first with `xacro");
    let typo = data("robots/bad_field.json");
    fails(&["analyze", "--robot", &typo, "--q", "0"], "joints[0].alhpa: unknown field");
    fails(&["analyze", "--robot", &features, "--urdf", "x.urdf", "--q", "0"], "--urdf picks a URDF inside a folder");
    fails(
        &["analyze", "--robot", &data("meshbot"), "--urdf", "urdf/none.urdf", "--q", "0,0,0"],
        "no URDF 'urdf/none.urdf'",
    );
    // An empty robot says so.
    let dir = std::env::temp_dir().join(format!("jaclab-empty-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let empty = dir.join("empty.urdf");
    std::fs::write(&empty, "<robot name='nothing'/>").unwrap();
    fails(&["analyze", "--robot", empty.to_str().unwrap(), "--q", "0"], "the URDF has no links");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn robot_files_work_everywhere_a_robot_does() {
    // Spong's elbow arm typed as a DH table file equals the built-in, to the bit.
    let q = "0.1,0.6,-1.2,0.3,0.8,0.2";
    for kind in ["spatial", "body", "geometric"] {
        let file = json(&[
            "jacobian",
            "--robot",
            &data("robots/spong_elbow.json"),
            "--q",
            q,
            "--kind",
            kind,
            "--format",
            "json",
        ]);
        let builtin = json(&["jacobian", "--robot", "elbow", "--q", q, "--kind", kind, "--format", "json"]);
        assert_eq!(file["jacobian"], builtin["jacobian"], "{kind}");
        assert_eq!(file["robot"], "spong_elbow");
    }
    let a =
        json(&["analyze", "--robot", &data("robots/spong_elbow.json"), "--q", "0,0.6,0,0,0.8,0", "--format", "json"]);
    assert_eq!(a["singular"], true, "the elbow singularity (q3 = 0)");
    // Lynch–Park's UR5 as a screw list: Example 4.5's pose.
    let v = json(&[
        "jacobian",
        "--robot",
        &data("robots/lynch_park_ur5.json"),
        "--q",
        "0,-pi/2,0,0,pi/2,0",
        "--kind",
        "spatial",
        "--format",
        "json",
    ]);
    let p = &v["base_from_tool"];
    let expected = [[0.0, -1.0, 0.0, 0.095], [1.0, 0.0, 0.0, 0.109], [0.0, 0.0, 1.0, 0.988]];
    for (r, row) in expected.iter().enumerate() {
        for (c, x) in row.iter().enumerate() {
            assert!((p[r][c].as_f64().unwrap() - x).abs() < 1e-12, "T[{r}][{c}] = {}", p[r][c]);
        }
    }
    let dir = std::env::temp_dir().join(format!("jaclab-json-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("ur5.png");
    let (code, _, stderr) = run(&[
        "render",
        "--robot",
        &data("robots/lynch_park_ur5.json"),
        "--q",
        "0,0,0,0,0,0",
        "--out",
        png.to_str().unwrap(),
        "--width",
        "200",
        "--height",
        "150",
    ]);
    std::fs::remove_dir_all(&dir).unwrap();
    // Rendering needs a GPU adapter; without one the command says what to install.
    assert!(code == 0 || stderr.contains("mesa-vulkan-drivers"), "{stderr}");
}

#[test]
fn what_ros_tolerates_loads_with_a_warning_line() {
    let (code, stdout, stderr) =
        run(&["jacobian", "--robot", &data("tolerated.urdf"), "--q", "0.3", "--kind", "geometric", "--format", "json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["robot"], "tolerated", "a robot without a name is named after its file");
    for note in ["<texture/> without filename", "has no name", "no <geometry>", "'gazebo'", "no <limit>"] {
        assert!(stderr.lines().any(|l| l.starts_with("warning: ") && l.contains(note)), "{note} not in:\n{stderr}");
    }
}

#[test]
fn usage_errors_and_help() {
    let (code, stdout, _) = run(&["--help"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("jacobian") && stdout.contains("analyze") && stdout.contains("robots"));
    let (code, stdout, stderr) = run(&["jacobian", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--kind", "sideways"]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty() && stderr.contains("sideways"));
}

#[test]
fn render_is_deterministic_and_refuses_bad_options() {
    let dir = std::env::temp_dir().join(format!("jaclab-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let a = dir.join("a.png");
    let b = dir.join("b.png");
    let args = |out: &std::path::Path| {
        vec![
            "render".to_owned(),
            "--robot".into(),
            "ur5".into(),
            "--q".into(),
            "0.3,-1.2,1.4,-1.6,-1.4,0.2".into(),
            "--width".into(),
            "320".into(),
            "--height".into(),
            "240".into(),
            "--show".into(),
            "arm,axes,frames,ellipsoids".into(),
            "--out".into(),
            out.to_str().unwrap().into(),
        ]
    };
    for out in [&a, &b] {
        let status = Command::new(BIN).args(args(out)).env("XDG_RUNTIME_DIR", &dir).status().unwrap();
        assert!(status.success());
    }
    let (pa, pb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_eq!(&pa[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(pa, pb, "the same command must give the same bytes");
    let out = dir.join("x.png");
    let out = out.to_str().unwrap();
    fails(
        &["render", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--out", out, "--show", "arm,glitter"],
        "unknown overlay",
    );
    fails(&["render", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--out", out, "--show", "twist"], "--qdot");
    fails(&["render", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--out", out, "--qdot", "1,2"], "expected 6");
    fails(&["render", "--robot", "ur5", "--q", "0,0,0", "--out", out], "expected 6 joint values");
    fails(&["render", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--out", out, "--camera", "0,0,-1"], "--camera");
    assert!(!std::path::Path::new(out).exists(), "a failed render writes no file");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn render_without_a_gpu_adapter_says_what_to_install() {
    let dir = std::env::temp_dir().join(format!("jaclab-noadapter-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("none.png");
    let output = Command::new(BIN)
        .args(["render", "--robot", "planar2r", "--q", "0,0", "--out", out.to_str().unwrap()])
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", dir.join("no-such-driver.json"))
        .env("VK_DRIVER_FILES", dir.join("no-such-driver.json"))
        .env("XDG_RUNTIME_DIR", &dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(output.stdout.is_empty());
    assert!(stderr.contains("no GPU adapter") && stderr.contains("mesa-vulkan-drivers"), "{stderr}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_zip_or_a_folder_works_as_robot() {
    let q = ["--q", "0.3,-0.2,0.5", "--kind", "spatial", "--format", "json"];
    let file = json(&[&["jacobian", "--robot", &data("meshbot/urdf/meshbot.urdf")][..], &q].concat());
    let (zip, folder) = (data("meshbot.zip"), data("meshbot/urdf"));
    for args in [vec!["--robot", &zip], vec!["--robot", &folder, "--urdf", "meshbot.urdf"]] {
        let v = json(&[&["jacobian"][..], &args, &q].concat());
        assert_eq!(v["jacobian"], file["jacobian"], "{args:?}");
        assert_eq!(v["robot"], "meshbot");
    }
    // A folder with several URDFs and no --urdf: the default one, and a warning naming the others.
    let (code, stdout, stderr) = run(&[&["jacobian", "--robot", &folder][..], &q].concat());
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(serde_json::from_str::<Value>(&stdout).unwrap()["jacobian"], file["jacobian"]);
    assert_eq!(
        stderr,
        "warning: urdf holds 2 URDFs; using meshbot.urdf (choose another with --urdf: meshbot_missing.urdf)\n"
    );
    let (code, stdout, stderr) = run(&["jacobian", "--robot", &data("bad"), "--q", "0", "--kind", "spatial"]);
    assert_eq!(code, 1);
    assert!(stdout.is_empty());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}
