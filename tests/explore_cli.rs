//! `jaclab snap` and `jaclab nullspace`: the nearest singular pose is singular by an
//! independent SVD of the CLI's own Jacobian, within the limits and no farther than the
//! single-joint singular moves; self-motion keeps the tool still to 1e-9 and stops where it
//! must; bad requests exit 1 with one line.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use serde_json::Value;

mod common;

use common::cli::json_with_warnings as json;
use common::cli::run;

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// σ_min of `jaclab jacobian --kind geometric` at `q`, by nalgebra's SVD.
fn sigma_min(robot: &str, q: &[f64]) -> f64 {
    let q_text = q.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",");
    let v = json(&["jacobian", "--robot", robot, "--q", &q_text, "--kind", "geometric", "--format", "json"]);
    let rows: Vec<Vec<f64>> = v["jacobian"].as_array().unwrap().iter().map(numbers).collect();
    let j = nalgebra::DMatrix::from_fn(6, rows[0].len(), |r, c| rows[r][c]);
    j.singular_values().iter().copied().fold(f64::INFINITY, f64::min)
}

#[test]
fn snap_finds_a_singular_pose_no_farther_than_the_single_joint_ones() {
    // (robot, start, a single-joint singular move and its distance)
    let cases: [(&str, &str, f64); 2] =
        [("puma560", "0,0.5,-0.3,0.2,0.4,0.1", 0.4), ("ur5", "0.3,-1.2,1.4,-1.6,-1.4,0.2", 1.4)];
    for (robot, q, single_joint) in cases {
        let v = json(&["snap", "--robot", robot, "--q", q, "--format", "json"]);
        for key in [
            "robot",
            "joints",
            "rows",
            "tolerance",
            "q_start",
            "q",
            "distance",
            "iterations",
            "singular_values",
            "rank",
            "lost_directions",
            "null_space",
            "patterns",
        ] {
            assert!(v.get(key).is_some(), "{robot}: missing {key}");
        }
        let found = numbers(&v["q"]);
        let start = numbers(&v["q_start"]);
        let distance = found.iter().zip(&start).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
        assert!((distance - v["distance"].as_f64().unwrap()).abs() < 1e-12);
        assert!(distance <= single_joint + 1e-9, "{robot}: {distance} is farther than a single-joint move");
        assert!(sigma_min(robot, &found) <= 1e-9, "{robot}: σ_min {}", sigma_min(robot, &found));
        assert!(v["rank"].as_u64().unwrap() < 6);
        assert!(!v["lost_directions"].as_array().unwrap().is_empty());
    }
    // The table names both poses and the distance.
    let (code, table, _) = run(&["snap", "--robot", "puma560", "--q", "0,0.5,-0.3,0.2,0.1,0.1"]);
    assert_eq!(code, 0);
    assert!(
        table.contains("nearest") && table.contains("q5=0.000000") && table.contains("distance    0.100000"),
        "{table}"
    );
}

#[test]
fn snap_refuses_a_robot_without_singular_poses() {
    let dir = std::env::temp_dir().join(format!("jaclab-cartesian-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("cartesian.urdf");
    let mut text = String::from(r#"<robot name="cartesian"><link name="base"/>"#);
    for (i, axis) in ["1 0 0", "0 1 0", "0 0 1"].iter().enumerate() {
        let parent = if i == 0 { "base".to_owned() } else { format!("l{i}") };
        text.push_str(&format!(
            r#"<link name="l{n}"/><joint name="j{n}" type="prismatic"><parent link="{parent}"/><child link="l{n}"/><axis xyz="{axis}"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
            n = i + 1
        ));
    }
    text.push_str("</robot>");
    std::fs::write(&urdf, text).unwrap();
    let path = urdf.display().to_string();
    let (code, stdout, stderr) = run(&["snap", "--robot", &path, "--q", "0.1,0.2,0.3", "--rows", "linear"]);
    assert_eq!((code, stdout.as_str()), (1, ""));
    assert!(stderr.starts_with("error: no singular pose") && stderr.lines().count() == 1, "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn nullspace_keeps_the_tool_still_and_stops_where_it_must() {
    let q = "0,-0.785,0,-2.356,0,1.571,0.785";
    let v = json(&["nullspace", "--robot", "panda", "--q", q, "--steps", "200"]);
    for key in ["robot", "joints", "rows", "q", "tool_drift", "path_length", "stopped"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let path: Vec<Vec<f64>> = v["q"].as_array().unwrap().iter().map(numbers).collect();
    assert_eq!(path.len(), 201, "the start and 200 steps");
    assert!(v["tool_drift"]["position"].as_f64().unwrap() <= 1e-9);
    assert!(v["tool_drift"]["orientation"].as_f64().unwrap() <= 1e-9);
    assert!((v["path_length"].as_f64().unwrap() - 2.0).abs() < 0.05, "{} steps of 0.01", path.len() - 1);
    assert!(v["stopped"].is_null());
    // The tool pose at the end equals the start's, by the CLI's own forward kinematics.
    let pose = |q: &[f64]| {
        let text = q.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",");
        json(&["jacobian", "--robot", "panda", "--q", &text, "--kind", "geometric", "--format", "json"])["base_from_tool"].clone()
    };
    let (first, last) = (pose(&path[0]), pose(path.last().unwrap()));
    for r in 0..3 {
        for c in 0..4 {
            assert!((first[r][c].as_f64().unwrap() - last[r][c].as_f64().unwrap()).abs() < 1e-9);
        }
    }
    // A long walk ends at a joint limit and says which; -1 goes the other way.
    let far = json(&["nullspace", "--robot", "panda", "--q", q, "--steps", "3000", "--step", "0.02"]);
    assert!(far["stopped"].as_str().is_some_and(|s| s.starts_with("joint-limit: q")), "{}", far["stopped"]);
    let back = json(&["nullspace", "--robot", "panda", "--q", q, "--steps", "3", "--direction", "-1"]);
    let ahead = json(&["nullspace", "--robot", "panda", "--q", q, "--steps", "3"]);
    let step = |w: &Value| -> Vec<f64> {
        let p: Vec<Vec<f64>> = w["q"].as_array().unwrap().iter().map(numbers).collect();
        p[1].iter().zip(&p[0]).map(|(a, b)| a - b).collect()
    };
    let dot: f64 = step(&back).iter().zip(step(&ahead)).map(|(a, b)| a * b).sum();
    assert!(dot < 0.0);
    // CSV: a header of joint names, one line per pose.
    let (_, csv, _) = run(&[
        "nullspace",
        "--robot",
        "ur5",
        "--q",
        "0.3,-1.2,1.4,-1.6,-1.4,0.2",
        "--rows",
        "linear",
        "--steps",
        "10",
        "--format",
        "csv",
    ]);
    assert!(csv.starts_with("shoulder_pan,shoulder_lift,elbow,wrist_1,wrist_2,wrist_3\n"));
    assert_eq!(csv.lines().count(), 12);
    // A regular 6-DOF arm holding its whole pose has no null space.
    let (code, stdout, stderr) = run(&["nullspace", "--robot", "ur5", "--q", "0.3,-1.2,1.4,-1.6,-1.4,0.2"]);
    assert_eq!((code, stdout.as_str()), (1, ""));
    assert!(stderr.contains("no null space") && stderr.lines().count() == 1, "{stderr}");
    for bad in [["--direction", "2"], ["--step", "0"], ["--step", "5"], ["--step", "nan"]] {
        let mut args = vec!["nullspace", "--robot", "panda", "--q", q];
        args.extend(bad);
        let (code, stdout, stderr) = run(&args);
        assert_eq!((code, stdout.as_str()), (1, ""), "{bad:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
    // Rows that are always rank-deficient (a SCARA's orientation) still walk.
    let angular =
        json(&["nullspace", "--robot", "scara", "--q", "0.4,0.6,0.2,-0.1", "--rows", "angular", "--steps", "20"]);
    assert!(angular["stopped"].is_null(), "{}", angular["stopped"]);
    assert!(angular["tool_drift"]["orientation"].as_f64().unwrap() <= 1e-9);
}

#[test]
fn snap_on_wide_and_tall_jacobians_finds_singular_poses_and_refuses_a_zero_tolerance() {
    // Redundant (6 × 7), linear rows of a 6-joint arm (3 × 6) and a tall one (6 × 4).
    for (robot, q, rows) in [
        ("panda", "0,-0.785,0,-2.356,0,1.571,0.785", "all"),
        ("ur5", "0.3,-1.2,1.4,-1.6,-1.4,0.2", "linear"),
        ("scara", "0.4,0.6,0.2,-0.1", "all"),
    ] {
        let v = json(&["snap", "--robot", robot, "--q", q, "--rows", rows, "--format", "json"]);
        let sigma = *numbers(&v["singular_values"]).last().unwrap();
        assert!(sigma <= 1e-9, "{robot} {rows}: σ_min {sigma}");
        assert!(v["distance"].as_f64().unwrap() > 0.0);
    }
    let (code, _, stderr) = run(&["snap", "--robot", "ur5", "--q", "0,0,0,0,0,0", "--tol", "0"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("positive"), "{stderr}");
}
