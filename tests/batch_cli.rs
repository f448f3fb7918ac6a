//! `jaclab analyze|jacobian --q-file`: one output line per pose, equal to the single-pose
//! command line by line; headers by joint name in any order; bad lines named by number and
//! field, stopping (default) or going on (`--keep-going`); stdin; threads and blocks keep the
//! order.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use std::io::Write;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::Value;

mod common;

use common::Rng;
use common::cli::{BIN, json, run};

/// Writes `text` to a file of its own: tests run in parallel threads of one process, and two
/// of them once wrote `panda.csv` in the same folder, so each call gets a numbered folder.
fn write_file(name: &str, text: &str) -> String {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let call = NEXT.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("jaclab-batch-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

fn poses(robot: &str, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let chain = common::robot(robot);
    let mut rng = Rng::new(seed);
    let mut all: Vec<Vec<f64>> = (0..count).map(|_| rng.pose(&chain)).collect();
    // A singular one too: the preset poses (UR5 "elbow" is straight).
    let preset = jaclab::robots::builtin::find(robot).unwrap().poses;
    all.extend(preset.iter().map(|(_, q)| q.to_vec()));
    all
}

fn q_text(q: &[f64]) -> String {
    q.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(",")
}

fn number(cell: &str) -> f64 {
    if cell == "inf" { f64::INFINITY } else { cell.parse().unwrap() }
}

#[test]
fn analyze_csv_rows_equal_single_calls() {
    for robot in ["ur5", "panda", "scara"] {
        let all = poses(robot, 25, 7);
        let file = write_file(&format!("{robot}.csv"), &all.iter().map(|q| q_text(q) + "\n").collect::<String>());
        let (code, stdout, stderr) = run(&["analyze", "--robot", robot, "--q-file", &file]);
        assert_eq!(code, 0, "{stderr}");
        let mut lines = stdout.lines();
        let joints =
            json(&["analyze", "--robot", robot, "--q", &q_text(&all[0]), "--format", "json"])["joints"].clone();
        let mut header: Vec<String> =
            joints.as_array().unwrap().iter().map(|j| j.as_str().unwrap().to_owned()).collect();
        header.extend(
            ["rank", "sigma_min", "manipulability", "condition_number", "singular", "patterns"].map(String::from),
        );
        assert_eq!(lines.next().unwrap(), header.join(","));
        let mut singular = 0;
        for q in &all {
            let row: Vec<&str> = lines.next().unwrap().split(',').collect();
            let single = json(&["analyze", "--robot", robot, "--q", &q_text(q), "--format", "json"]);
            let n = q.len();
            for (i, v) in q.iter().enumerate() {
                assert_eq!(number(row[i]), *v, "{robot}: the pose is echoed exactly");
            }
            assert_eq!(row[n].parse::<u64>().unwrap(), single["rank"].as_u64().unwrap());
            let values = single["singular_values"].as_array().unwrap();
            assert_eq!(number(row[n + 1]), values.last().unwrap().as_f64().unwrap(), "sigma_min");
            assert_eq!(number(row[n + 2]), single["manipulability"].as_f64().unwrap());
            assert_eq!(number(row[n + 3]), single["condition_number"].as_f64().unwrap_or(f64::INFINITY));
            assert_eq!(row[n + 4], single["singular"].as_bool().unwrap().to_string());
            let patterns: Vec<String> = single["patterns"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| {
                    let names: Vec<&str> =
                        p["joints"].as_array().unwrap().iter().map(|j| j.as_str().unwrap()).collect();
                    format!("{}({})", p["kind"].as_str().unwrap(), names.join(" "))
                })
                .collect();
            assert_eq!(row[n + 5], patterns.join(";"));
            singular += usize::from(row[n + 4] == "true");
        }
        assert!(lines.next().is_none());
        if robot == "ur5" {
            assert!(singular >= 2, "the preset singular poses are in the file");
        }
    }
}

#[test]
fn jsonl_lines_equal_single_json() {
    let all = poses("panda", 10, 3);
    let text: String = all.iter().map(|q| q_text(q) + "\n").collect();
    let file = write_file("panda.csv", &text);
    for (command, extra) in [("analyze", &["--rows", "linear"][..]), ("jacobian", &["--kind", "analytical-rpy"][..])] {
        let mut args = vec![command, "--robot", "panda", "--q-file", &file, "--format", "jsonl"];
        args.extend(extra);
        let (code, stdout, stderr) = run(&args);
        assert_eq!(code, 0, "{stderr}");
        let lines: Vec<&str> = stdout.lines().collect();
        assert_eq!(lines.len(), all.len());
        for (line, q) in lines.iter().zip(&all) {
            let batch: Value = serde_json::from_str(line).unwrap();
            let q = q_text(q);
            let mut single = vec![command, "--robot", "panda", "--q", &q, "--format", "json"];
            single.extend(extra);
            assert_eq!(batch, json(&single), "{command} at {q}");
        }
    }
}

#[test]
fn jacobian_csv_rows_are_the_matrices() {
    let all = poses("ur5", 8, 11);
    let file = write_file("ur5-jacobian.csv", &all.iter().map(|q| q_text(q) + "\n").collect::<String>());
    for (kind, order) in [("spatial", "vw"), ("body", "wv"), ("geometric", "vw")] {
        let (code, stdout, stderr) =
            run(&["jacobian", "--robot", "ur5", "--kind", kind, "--row-order", order, "--q-file", &file]);
        assert_eq!(code, 0, "{stderr}");
        let mut lines = stdout.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header.len(), 6 + 36);
        let first_row = if order == "vw" { "vx" } else { "wx" };
        assert_eq!(header[6], format!("{first_row}:shoulder_pan"));
        assert_eq!(header[41], format!("{}:wrist_3", if order == "vw" { "wz" } else { "vz" }));
        for q in &all {
            let row: Vec<f64> = lines.next().unwrap().split(',').map(number).collect();
            let single = json(&[
                "jacobian",
                "--robot",
                "ur5",
                "--kind",
                kind,
                "--row-order",
                order,
                "--q",
                &q_text(q),
                "--format",
                "json",
            ]);
            let matrix: Vec<f64> = single["jacobian"]
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
                .collect();
            assert_eq!(&row[..6], q.as_slice());
            assert_eq!(&row[6..], matrix.as_slice(), "{kind} at {q:?}");
        }
    }
}

#[test]
fn a_header_names_the_columns_in_any_order() {
    let q = [0.3, -1.1, 1.4, -0.6, 1.2, 0.4];
    let plain = write_file("plain.csv", &format!("{}\n", q_text(&q)));
    let headed = write_file(
        "headed.csv",
        "time,wrist_3,wrist_2,wrist_1,elbow,shoulder_lift,shoulder_pan\r\n\r\n0.25, 0.4,1.2,-0.6,1.4,-1.1,0.3\r\n",
    );
    let (_, expected, _) = run(&["analyze", "--robot", "ur5", "--q-file", &plain]);
    let (code, stdout, stderr) = run(&["analyze", "--robot", "ur5", "--q-file", &headed]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stdout, expected, "CRLF, spaces, a blank line and the column order change nothing");
    assert_eq!(stderr.trim(), "warning: --q-file: ignoring the columns that name no joint: time");
    // A header that misses a joint is refused, naming it.
    let missing = write_file("missing.csv", "shoulder_pan,shoulder_lift,elbow,wrist_1,wrist_2\n0,0,0,0,0\n");
    let (code, stdout, stderr) = run(&["analyze", "--robot", "ur5", "--q-file", &missing]);
    assert_eq!((code, stdout.as_str()), (1, ""));
    assert!(stderr.contains("line 1") && stderr.contains("no column 'wrist_3'"), "{stderr}");
}

#[test]
fn bad_lines_stop_the_run_or_are_reported_with_keep_going() {
    let text = "0,0\n0.1,0.2\n0.1,abc\n0.3\n0.4,pi/4\n0.5,nan\n0.6,90deg\n";
    let file = write_file("bad.csv", text);
    let (code, stdout, stderr) = run(&["analyze", "--robot", "planar2r", "--q-file", &file, "--threads", "2"]);
    assert_eq!(code, 1);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 3, "the header and the two good lines before the bad one: {stdout}");
    assert!(lines[2].starts_with("0.1,0.2,"));
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("line 3: field 2 (q2): cannot read 'abc'"), "{stderr}");

    let (code, stdout, stderr) = run(&["analyze", "--robot", "planar2r", "--q-file", &file, "--keep-going"]);
    assert_eq!(code, 1);
    let firsts: Vec<&str> = stdout.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(firsts, ["0.0", "0.1", "0.4", "0.6"]);
    assert!(stdout.contains("0.4,0.7853981633974483,") && stdout.contains("0.6,1.5707963267948966,"));
    let errors: Vec<&str> = stderr.lines().collect();
    assert_eq!(errors.len(), 4, "{stderr}");
    assert!(errors[0].contains("line 3: field 2 (q2)"));
    assert!(errors[1].contains("line 4: expected 2 comma-separated values (q1, q2), got 1"));
    assert!(errors[2].contains("line 6: field 2 (q2): cannot read 'nan' as a finite number"));
    assert!(errors[3].contains("3 bad lines") && errors[3].contains("4 good poses"), "{}", errors[3]);

    // A pose the kinematics refuses (a representation singularity) is a bad line too.
    let file = write_file("zyz.csv", "0,0\n0.3,0.4\n");
    let (code, stdout, stderr) =
        run(&["jacobian", "--robot", "planar2r", "--kind", "analytical-zyz", "--q-file", &file, "--keep-going"]);
    assert_eq!(code, 1);
    assert_eq!(stdout.lines().count(), 1, "only the header: both poses are representation-singular (θ = 0)");
    assert!(stderr.contains("line 1:") && stderr.contains("representation is singular"), "{stderr}");
}

#[test]
fn formats_that_do_not_fit_are_refused() {
    let file = write_file("one.csv", "0,0\n");
    for (args, expected) in [
        (vec!["analyze", "--robot", "planar2r", "--q", "0,0", "--format", "csv"], "--format csv is for a batch"),
        (
            vec!["analyze", "--robot", "planar2r", "--q-file", &file, "--format", "table"],
            "--format table prints one pose",
        ),
        (
            vec!["jacobian", "--robot", "planar2r", "--kind", "body", "--q", "0,0", "--format", "jsonl"],
            "is for a batch",
        ),
        (vec!["analyze", "--robot", "planar2r", "--q-file", &file, "--threads", "0"], "--threads must be at least 1"),
    ] {
        let (code, stdout, stderr) = run(&args);
        assert_eq!((code, stdout.as_str()), (1, ""), "{args:?}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
    // --q and --q-file together, or neither: clap's usage error.
    let (code, _, _) = run(&["analyze", "--robot", "planar2r", "--q", "0,0", "--q-file", &file]);
    assert_eq!(code, 2);
    let (code, _, stderr) = run(&["analyze", "--robot", "planar2r"]);
    assert_eq!(code, 2, "{stderr}");
}

/// More lines than a block, from stdin, on 1 and 3 threads: the same bytes, in order.
#[test]
fn stdin_blocks_and_threads_keep_the_order() {
    let count = jaclab_block_lines() * 2 + 123;
    let mut rng = Rng::new(5);
    let text: String =
        (0..count).map(|_| format!("{:?},{:?}\n", rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0))).collect();
    let file = write_file("many.csv", &text);
    let mut outputs = Vec::new();
    for threads in ["1", "3"] {
        let mut child = Command::new(BIN)
            .args(["analyze", "--robot", "planar2r", "--q-file", "-", "--threads", threads])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        let input = text.clone();
        let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
        let out = child.wait_with_output().unwrap();
        writer.join().unwrap().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        outputs.push(String::from_utf8(out.stdout).unwrap());
    }
    assert_eq!(outputs[0], outputs[1]);
    let lines: Vec<&str> = outputs[0].lines().collect();
    assert_eq!(lines.len(), count + 1);
    for (line, input) in lines[1..].iter().zip(text.lines()) {
        assert!(line.starts_with(&format!("{input},")), "{line} for {input}");
    }
    let (_, from_file, _) = run(&["analyze", "--robot", "planar2r", "--q-file", &file]);
    assert_eq!(from_file, outputs[0]);
}

fn jaclab_block_lines() -> usize {
    16_384
}
