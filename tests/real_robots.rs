//! Real robot descriptions, as robotics courses and labs hand them out: the ROS description
//! packages of example-robot-data 6.0.0 (installed by `tests/fetch-descriptions.sh`, which
//! `.ci/test` runs first). Every URDF that ROS's parser reads opens here, the default chains
//! are the ones a user expects, and the numbers equal Pinocchio's on the same files.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use std::path::Path;

use jaclab::robots::urdf::{TipPolicy, UrdfDocument};
use jaclab::robots::{self, LoadOptions, RobotError};
use serde_json::Value;

mod common;

use common::{descriptions, urdfs};

#[test]
fn every_urdf_that_ros_reads_opens_in_the_app() {
    let dir = descriptions();
    let all = urdfs(&dir);
    assert_eq!(all.len(), 69, "example-robot-data 6.0.0 has 69 URDFs");
    let mut opened = 0;
    for path in &all {
        let name = path.strip_prefix(&dir).unwrap().to_string_lossy().into_owned();
        let document = match UrdfDocument::read_file(path) {
            Ok(d) => d,
            // ur3.urdf is an empty <robot> (xacro output of a macro file); urdfdom refuses it too.
            Err(e) => {
                assert_eq!(name, "ur_description/urdf/ur3.urdf", "{name}: {e}");
                assert!(e.to_string().contains("the URDF has no links"), "{e}");
                continue;
            }
        };
        match document.pick(None, None, TipPolicy::Lenient) {
            Ok(picked) => {
                assert!(picked.robot.chain.dof_count() > 0, "{name}");
                opened += 1;
            }
            // Two descriptions have no movable joint at all (a quadrotor body): nothing to open.
            Err(RobotError::ZeroDofChain { .. }) => assert!(
                name.ends_with("quadrotor_base.urdf") || name.ends_with("iris_simple.urdf"),
                "{name} has a movable chain but did not open"
            ),
            Err(e) => panic!("{name}: {e}"),
        }
    }
    assert_eq!(opened, 66);
}

#[test]
fn what_urdfdom_tolerates_is_noted() {
    // iCub and Romeo have a <texture/> without filename, which urdfdom ignores.
    for file in ["icub_description/robots/icub.urdf", "romeo_description/urdf/romeo_laas_small.urdf"] {
        let document = UrdfDocument::read_file(&descriptions().join(file)).unwrap();
        let notes = document.model().notes.join("\n");
        assert!(notes.contains("<texture/> without filename"), "{file}: {notes}");
    }
}

#[test]
fn default_chains_are_the_arm_a_user_expects() {
    let dir = descriptions();
    let cases = [
        ("ur_description/urdf/ur5_robot.urdf", "world", "tool0", 6, &["ee_link", "tool0"][..]),
        (
            "panda_description/urdf/panda.urdf",
            "panda_link0",
            "panda_hand_tcp",
            7,
            &["panda_leftfinger", "panda_rightfinger"][..],
        ),
        (
            "kinova_description/robots/kinova.urdf",
            "base",
            "j2s6s200_end_effector",
            6,
            &["j2s6s200_end_effector", "j2s6s200_link_finger_tip_1", "j2s6s200_link_finger_tip_2"][..],
        ),
    ];
    for (file, base, tip, dofs, alternatives) in cases {
        let document = UrdfDocument::read_file(&dir.join(file)).unwrap();
        let picked = document.pick(None, None, TipPolicy::Lenient).unwrap();
        assert_eq!((picked.base.as_str(), picked.tip.as_str()), (base, tip), "{file}");
        assert_eq!(picked.robot.chain.dof_count(), dofs, "{file}");
        assert_eq!(picked.alternatives, alternatives, "{file}");
        // The command line refuses the same ambiguity and lists the candidates.
        let strict = document.pick(None, None, TipPolicy::Strict).unwrap_err();
        assert!(matches!(strict, RobotError::AmbiguousTip { .. }), "{file}: {strict}");
        for candidate in alternatives {
            assert!(strict.to_string().contains(candidate), "{strict}");
        }
        // Every tip is listed with its degrees of freedom.
        let tips = document.tips(base).unwrap();
        assert!(tips.iter().any(|t| t.link == tip && t.dofs == dofs), "{file}: {tips:?}");
        assert!(tips.windows(2).all(|w| w[0].link < w[1].link), "sorted");
    }
}

/// `tests/data/pinocchio_real_robots.json`: frame Jacobians by Pinocchio (urdfdom) on the same
/// files, written by `tests/reference/pinocchio_real_robots.py`.
#[test]
fn numbers_equal_pinocchio_on_the_real_files() {
    let dir = descriptions();
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pinocchio_real_robots.json"))
            .unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let chains = reference["chains"].as_array().unwrap();
    assert_eq!(chains.len(), 30);
    let mut worst: f64 = 0.0;
    for case in chains {
        let urdf = dir.join(case["urdf"].as_str().unwrap());
        let tip = case["tip"].as_str().unwrap();
        let chain =
            robots::load(urdf.to_str().unwrap(), &LoadOptions { tip: Some(tip), ..LoadOptions::default() }).unwrap();
        let names: Vec<&str> = case["joints"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
        assert_eq!(chain.dof_names(), names, "{urdf:?}");
        let q: Vec<f64> = case["q"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let j = chain.geometric_jacobian(&q).unwrap();
        let g = chain.base_from_tool(&q).unwrap().to_homogeneous();
        for (r, row) in case["geometric_jacobian"].as_array().unwrap().iter().enumerate() {
            for (c, x) in row.as_array().unwrap().iter().enumerate() {
                worst = worst.max((j[(r, c)] - x.as_f64().unwrap()).abs());
            }
        }
        for (r, row) in case["base_from_tool"].as_array().unwrap().iter().enumerate() {
            for (c, x) in row.as_array().unwrap().iter().enumerate() {
                worst = worst.max((g[(r, c)] - x.as_f64().unwrap()).abs());
            }
        }
    }
    assert!(worst < 1e-13, "largest difference from Pinocchio: {worst:e}");
}

#[test]
fn a_description_folder_and_its_zip_pick_urdfs_by_path() {
    let dir = descriptions();
    let folder = dir.join("ur_description");
    let zip = dir.parent().unwrap().join("ur_description.zip");
    let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
    let on_disk = robots::load(
        dir.join("ur_description/urdf/ur5_robot.urdf").to_str().unwrap(),
        &LoadOptions { tip: Some("tool0"), ..LoadOptions::default() },
    )
    .unwrap();
    for spec in [&folder, &zip] {
        let options = LoadOptions { urdf: Some("urdf/ur5_robot.urdf"), tip: Some("tool0"), ..LoadOptions::default() };
        let robot = robots::load_robot(spec.to_str().unwrap(), &options).unwrap();
        assert_eq!(robot.chain.geometric_jacobian(&q).unwrap(), on_disk.geometric_jacobian(&q).unwrap(), "{spec:?}");
        assert!(robot.visuals.unwrap().missing_meshes.is_empty(), "{spec:?}");
        // Without --urdf: the first by the rule, and a note naming the others.
        let default =
            robots::load_robot(spec.to_str().unwrap(), &LoadOptions { tip: Some("tool0"), ..LoadOptions::default() });
        let notes = default.unwrap().notes.join("\n");
        assert!(notes.contains("holds 9 URDFs; using ") && notes.contains("urdf/ur5_robot.urdf"), "{notes}");
        let unknown = LoadOptions { urdf: Some("urdf/ur7.urdf"), ..LoadOptions::default() };
        let err = robots::load(spec.to_str().unwrap(), &unknown).unwrap_err().to_string();
        assert!(err.contains("no URDF 'urdf/ur7.urdf'") && err.contains("ur5_robot.urdf"), "{err}");
    }
}
