//! `jaclab map` and `jaclab workspace`: cells equal `analyze` at the same pose, the singular
//! curves pass through known singular poses, the PNG matches its snapshot, the cloud is
//! reproducible and exact, and bad requests exit 1 with one line.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use serde_json::Value;

mod common;

use common::cli::{json, ok, run};

const UR5_Q: &str = "0.3,-1.2,1.4,-1.6,-1.4,0.2";

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("map_cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn map_json(args: &[&str]) -> Value {
    let out = temp(&format!("{}.json", args.join("_").replace(['/', ',', ':'], "-")));
    let out_text = out.to_str().unwrap();
    let mut all = vec!["map"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", out_text]);
    let printed = ok(&all);
    assert!(printed.starts_with("wrote "), "{printed}");
    serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap()
}

#[test]
fn cells_equal_analyze_at_the_same_pose() {
    for measure in ["manipulability", "sigma-min", "condition"] {
        let v = map_json(&[
            "--robot",
            "ur5",
            "--q",
            UR5_Q,
            "--joints",
            "2,elbow",
            "--range",
            "-2:2.5,-pi:1",
            "--size",
            "5x4",
            "--measure",
            measure,
        ]);
        for key in ["robot", "joints", "rows", "measure", "x", "y", "values", "singular_curves"] {
            assert!(v.get(key).is_some(), "{key} missing");
        }
        assert_eq!(v["measure"], measure);
        assert_eq!(v["x"]["joint"], "shoulder_lift");
        assert_eq!(v["y"]["joint"], "elbow");
        let (xs, ys) = (numbers(&v["x"]["values"]), numbers(&v["y"]["values"]));
        assert_eq!((xs.len(), ys.len()), (5, 4));
        assert_eq!((xs[0], xs[4], ys[0], ys[3]), (-2.0, 2.5, -std::f64::consts::PI, 1.0));
        for (iy, ix) in [(0, 0), (1, 3), (3, 4)] {
            let mut q: Vec<f64> = UR5_Q.split(',').map(|x| x.parse().unwrap()).collect();
            q[1] = xs[ix];
            q[2] = ys[iy];
            let q_text = q.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",");
            let a = json(&["analyze", "--robot", "ur5", "--q", &q_text, "--format", "json"]);
            let expected = match measure {
                "manipulability" => a["manipulability"].as_f64().unwrap(),
                "sigma-min" => numbers(&a["singular_values"])[5],
                _ if a["condition_number"].is_null() => {
                    // Singular (q3 = −π): infinite in both, written as null.
                    assert!(v["values"][iy][ix].is_null());
                    continue;
                }
                _ => a["condition_number"].as_f64().unwrap(),
            };
            let got = v["values"][iy][ix].as_f64().unwrap();
            let scale = if measure == "condition" { expected } else { 1.0 };
            assert!((got - expected).abs() <= 1e-12 * scale, "{measure} ({ix},{iy}): {got} vs {expected}");
        }
    }
}

#[test]
fn the_singular_curves_pass_through_known_singular_poses() {
    // UR5 q2–q3: the elbow is singular along q3 = 0 across the whole map.
    let v = map_json(&["--robot", "ur5", "--q", UR5_Q, "--joints", "2,3", "--range", "-pi:pi,-pi:pi", "--size", "48"]);
    let points: Vec<Vec<f64>> = v["singular_curves"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|c| c.as_array().unwrap().iter().map(numbers))
        .collect();
    let on_elbow: Vec<&Vec<f64>> = points.iter().filter(|p| p[1].abs() < 1e-12).collect();
    assert!(on_elbow.len() >= 47, "{}", on_elbow.len());
    assert!(on_elbow.iter().any(|p| p[0] < -3.0) && on_elbow.iter().any(|p| p[0] > 3.0));
    // Every curve point is singular by the CLI's own analysis.
    for p in points.iter().step_by(9) {
        let q = format!("0.3,{:?},{:?},-1.6,-1.4,0.2", p[0], p[1]);
        let a = json(&["analyze", "--robot", "ur5", "--q", &q, "--format", "json"]);
        assert!(numbers(&a["singular_values"])[5] < 1e-9, "{p:?}");
    }
    // The PUMA's wrist (q5 = 0) in a q4–q5 map: a straight line.
    let v = map_json(&["--robot", "puma560", "--q", "0,0.5,-0.3,0.2,0.4,0.1", "--joints", "4,5", "--size", "32"]);
    let curves = v["singular_curves"].as_array().unwrap();
    assert!(curves.iter().any(|c| c.as_array().unwrap().iter().all(|p| p[1].as_f64().unwrap().abs() < 1e-12)));
    // The two-link arm's linear rows are 3 × 2: no curves, and the JSON says why.
    let v = map_json(&["--robot", "planar2r", "--q", "0,0", "--joints", "1,2", "--rows", "linear", "--size", "8"]);
    assert_eq!(v["singular_curves"].as_array().unwrap().len(), 0);
    assert!(
        v["curves_from"].as_str().unwrap().contains("not square") || v["curves_from"].as_str().unwrap().contains("3×2")
    );
}

#[test]
fn the_png_matches_its_snapshot() {
    let out = temp("ur5_q2_q3.png");
    ok(&[
        "map",
        "--robot",
        "ur5",
        "--q",
        UR5_Q,
        "--joints",
        "2,3",
        "--range",
        "-pi:pi,-pi:pi",
        "--size",
        "128",
        "--out",
        out.to_str().unwrap(),
    ]);
    let (width, height, rgba) = common::snapshot::decode(&std::fs::read(&out).unwrap()).unwrap();
    let image = jaclab::render::RenderedImage { width, height, rgba, missing_meshes: Vec::new() };
    let update = common::snapshot::updating();
    common::snapshot::check_snapshot(&common::snapshot::snapshot_dir(), "map_ur5_q2_q3", &image, update).unwrap();
}

#[test]
fn the_workspace_cloud_is_reproducible_and_exact() {
    let csv = ok(&["workspace", "--robot", "ur5", "--samples", "20", "--seed", "3"]);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 21);
    assert_eq!(lines[0], "x,y,z,manipulability,shoulder_pan,shoulder_lift,elbow,wrist_1,wrist_2,wrist_3");
    assert_eq!(csv, ok(&["workspace", "--robot", "ur5", "--samples", "20", "--seed", "3"]));
    assert_ne!(csv, ok(&["workspace", "--robot", "ur5", "--samples", "20", "--seed", "4"]));
    for line in &lines[1..4] {
        let fields: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let q = fields[4..].iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",");
        let a = json(&["analyze", "--robot", "ur5", "--q", &q, "--format", "json"]);
        assert!((a["manipulability"].as_f64().unwrap() - fields[3]).abs() < 1e-12);
        let j = json(&["jacobian", "--robot", "ur5", "--q", &q, "--kind", "geometric", "--format", "json"]);
        let g = j["base_from_tool"].as_array().unwrap();
        assert!((0..3).all(|k| (g[k][3].as_f64().unwrap() - fields[k]).abs() < 1e-12), "{g:?} {fields:?}");
    }
    let v = json(&[
        "workspace",
        "--robot",
        "planar2r",
        "--samples",
        "5",
        "--format",
        "json",
        "--measure",
        "sigma-min",
        "--rows",
        "linear",
    ]);
    assert_eq!(v["measure"], "sigma-min");
    assert_eq!(v["points"].as_array().unwrap().len(), 5);
    assert!(v["points"][0]["position"].as_array().unwrap().len() == 3);
}

#[test]
fn bad_requests_exit_1_with_one_line() {
    let out = temp("bad.png");
    let out = out.to_str().unwrap();
    let base = ["map", "--robot", "ur5", "--q", UR5_Q, "--out", out];
    let cases: [(&[&str], &str); 8] = [
        (&["--joints", "2,7"], "joint 7 does not exist"),
        (&["--joints", "3,3"], "two different joints"),
        (&["--joints", "2,3", "--range", "1:0,0:1"], "is empty"),
        (&["--joints", "2,3", "--range", "0:1"], "--range"),
        (&["--joints", "2,3", "--size", "0"], "2 to 2048"),
        (&["--joints", "2,3", "--size", "2049x8"], "2 to 2048"),
        (&["--joints", "2,wrist_9"], "no joint 'wrist_9'"),
        (&["--joints", "2"], "two joints"),
    ];
    for (extra, expected) in cases {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = run(&args);
        assert_eq!(code, 1, "{extra:?}");
        assert!(stdout.is_empty());
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(expected), "{extra:?}: {stderr}");
    }
    let (code, _, stderr) = run(&["map", "--robot", "ur5", "--q", UR5_Q, "--joints", "2,3", "--out", "/tmp/map.gif"]);
    assert_eq!(code, 1);
    assert!(stderr.contains(".png, .json or .csv"));
    let (code, _, stderr) = run(&["workspace", "--robot", "ur5", "--samples", "0"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("samples must be 1 to"), "{stderr}");
}
