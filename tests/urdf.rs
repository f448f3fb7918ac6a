//! URDF chains from the files in `tests/data/`: every loader rule, agreement with the DH
//! built-ins, and one test per kind of bad file.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use std::path::{Path, PathBuf};

use common::{Numeric, Rng, max_diff, numeric_jacobian, robot};
use jaclab::kinematics::{Chain, Transform};
use jaclab::robots::{self, RobotError, urdf};
use nalgebra::{Isometry3, Matrix4, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

fn load(name: &str, base: Option<&str>, tip: Option<&str>) -> Result<Chain, RobotError> {
    urdf::load_file(&data(name), base, tip)
}

/// `<origin xyz rpy>` as URDF defines it, built from explicit axis rotations Rz(y) Ry(p) Rx(r).
fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> Matrix4<f64> {
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), rpy[2])
        * Rotation3::from_axis_angle(&Vector3::y_axis(), rpy[1])
        * Rotation3::from_axis_angle(&Vector3::x_axis(), rpy[0]);
    Isometry3::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), UnitQuaternion::from_rotation_matrix(&r))
        .to_homogeneous()
}

fn spin(axis: [f64; 3], angle: f64) -> Matrix4<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::from(axis)), angle).to_homogeneous()
}

fn slide(axis: [f64; 3], distance: f64) -> Matrix4<f64> {
    Translation3::from(Vector3::from(axis).normalize() * distance).to_homogeneous()
}

/// features.urdf from `world` to `tool`, composed by hand from the file's numbers.
fn features_by_hand(q: &[f64]) -> Matrix4<f64> {
    origin([0.1, -0.2, 0.3], [0.1, 0.2, 0.3])
        * origin([0.0, 0.0, 0.25], [0.0, 0.0, 0.5])
        * spin([0.0, 0.0, 2.0], q[0])
        * origin([0.05, 0.0, 0.1], [std::f64::consts::FRAC_PI_2, 0.0, 0.0])
        * spin([0.0, 0.0, 1.0], q[1])
        * origin([0.4, 0.02, 0.0], [0.0, 0.0, -0.3])
        * origin([0.0, 0.0, 0.0], [0.0, -0.4, 0.0])
        * slide([1.0, 1.0, 0.0], q[2])
        * origin([0.1, 0.0, 0.0], [0.2, 0.0, 0.0])
        * spin([0.3, 0.4, 1.2], q[3])
        * origin([0.0, 0.05, 0.08], [0.0, 0.3, 0.0])
        * spin([0.0, 1.0, 0.0], -0.5 * q[1] + 0.2)
        * origin([0.0, 0.0, 0.12], [0.0, 0.0, 1.0])
}

fn check_against_differences(chain: &Chain, q: &[f64]) {
    let cases = [
        (chain.spatial_jacobian(q).unwrap(), Numeric::Spatial),
        (chain.body_jacobian(q).unwrap(), Numeric::Body),
        (chain.geometric_jacobian(q).unwrap(), Numeric::Geometric { point: Vector3::zeros(), tool_axes: false }),
    ];
    for (j, what) in cases {
        let d = max_diff(&j, &numeric_jacobian(chain, q, what));
        assert!(d < 1e-8, "{} {what:?} at {q:?}: {d}", chain.name());
    }
}

#[test]
fn default_tip_with_two_fingers_is_ambiguous_and_lists_them() {
    let err = load("features.urdf", None, None).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, RobotError::AmbiguousTip { count: 6, .. }), "{text}");
    assert!(text.contains("finger_left, finger_right"), "{text}");
}

#[test]
fn every_loader_rule_on_the_feature_arm() {
    let chain = load("features.urdf", None, Some("tool")).unwrap();
    assert_eq!(chain.dof_names(), ["j1", "j2", "slide", "wrist"]);
    assert_eq!(chain.joints().len(), 5, "the mimic joint is on the chain");
    let limits: Vec<_> = chain.dofs().iter().map(|d| d.limits.map(|l| (l.lower, l.upper))).collect();
    assert_eq!(limits, [Some((-2.0, 2.0)), None, Some((0.0, 0.3)), Some((-3.0, 3.0))]);
    let mut rng = Rng::new(20);
    for _ in 0..20 {
        let q = rng.pose(&chain);
        let g = chain.base_from_tool(&q).unwrap().to_homogeneous();
        let expected = features_by_hand(&q);
        assert!((g - expected).abs().max() < 1e-14, "at {q:?}:\n{g}\n{expected}");
        check_against_differences(&chain, &q);
    }
}

#[test]
fn mimic_of_a_leader_off_the_chain_is_held_at_its_offset() {
    // finger_right follows finger_left (off this chain): fixed at offset 0.015 along −y.
    let right = load("features.urdf", None, Some("finger_right")).unwrap();
    assert_eq!(right.dof_names(), ["j1", "j2", "slide", "wrist"]);
    let q = [0.3, -0.2, 0.1, 0.7];
    let hand_to_right = origin([0.0, -0.01, 0.06], [0.0; 3]) * slide([0.0, -1.0, 0.0], 0.015);
    let hand = features_by_hand(&q) * origin([0.0, 0.0, 0.12], [0.0, 0.0, 1.0]).try_inverse().unwrap();
    let expected = hand * hand_to_right;
    assert!((right.base_from_tool(&q).unwrap().to_homogeneous() - expected).abs().max() < 1e-14);
    // The left finger is a degree of freedom of its own chain.
    let left = load("features.urdf", None, Some("finger_left")).unwrap();
    assert_eq!(left.dof_names(), ["j1", "j2", "slide", "wrist", "finger_left_joint"]);
    check_against_differences(&left, &[0.3, -0.2, 0.1, 0.7, 0.02]);
}

#[test]
fn base_link_option_starts_the_chain_there_and_holds_joints_above_at_zero() {
    let chain = load("features.urdf", Some("l2"), Some("tool")).unwrap();
    // wrist_follow mimics j2, which is above the base now: fixed at its offset 0.2.
    assert_eq!(chain.dof_names(), ["slide", "wrist"]);
    let q = [0.1, 0.4];
    let expected = origin([0.4, 0.02, 0.0], [0.0, 0.0, -0.3])
        * origin([0.0; 3], [0.0, -0.4, 0.0])
        * slide([1.0, 1.0, 0.0], q[0])
        * origin([0.1, 0.0, 0.0], [0.2, 0.0, 0.0])
        * spin([0.3, 0.4, 1.2], q[1])
        * origin([0.0, 0.05, 0.08], [0.0, 0.3, 0.0])
        * spin([0.0, 1.0, 0.0], 0.2)
        * origin([0.0, 0.0, 0.12], [0.0, 0.0, 1.0]);
    assert!((chain.base_from_tool(&q).unwrap().to_homogeneous() - expected).abs().max() < 1e-14);
}

#[test]
fn link_errors() {
    assert!(matches!(load("features.urdf", None, Some("nope")), Err(RobotError::UnknownLink { .. })));
    assert!(matches!(load("features.urdf", Some("nope"), None), Err(RobotError::UnknownLink { .. })));
    let err = load("features.urdf", Some("hand"), Some("l2")).unwrap_err();
    assert!(matches!(err, RobotError::NotBelow { .. }), "{err}");
    // A chain of fixed joints only (camera hangs off l2 by a fixed joint).
    let err = load("features.urdf", Some("l2"), Some("camera")).unwrap_err();
    assert!(matches!(err, RobotError::ZeroDofChain { .. }), "{err}");
}

#[test]
fn dh_and_urdf_versions_of_the_ur5_agree() {
    let from_urdf = load("ur5_dh.urdf", None, None).unwrap();
    assert_eq!(from_urdf.dof_count(), 6);
    let from_dh = robot("ur5");
    let mut rng = Rng::new(21);
    for _ in 0..30 {
        let q = rng.pose(&from_dh);
        let a = from_urdf.base_from_tool(&q).unwrap().to_homogeneous();
        let b = from_dh.base_from_tool(&q).unwrap().to_homogeneous();
        assert!((a - b).abs().max() < 1e-14);
        assert!(max_diff(&from_urdf.spatial_jacobian(&q).unwrap(), &from_dh.spatial_jacobian(&q).unwrap()) < 1e-14);
        assert!(max_diff(&from_urdf.body_jacobian(&q).unwrap(), &from_dh.body_jacobian(&q).unwrap()) < 1e-14);
        let (ja, jb) = (from_urdf.geometric_jacobian(&q).unwrap(), from_dh.geometric_jacobian(&q).unwrap());
        assert!(max_diff(&ja, &jb) < 1e-14);
    }
}

/// One standard-DH row: (a, α, d, θ, prismatic?).
type DhRow = (f64, f64, f64, f64, bool);

/// Which error a bad file must give.
type Expect = fn(&RobotError) -> bool;

/// Writes a standard-DH table (a, α, d, θ, prismatic?) as URDF: joint i's origin is
/// `Tz(d) Tx(a) Rx(α)` of row i − 1 (d omitted for a prismatic row) times `Rz(θ)` for a
/// prismatic row.
fn dh_as_urdf(rows: &[DhRow]) -> String {
    let mut text = String::from("<robot name=\"generated\">\n");
    for i in 0..=rows.len() {
        text.push_str(&format!("  <link name=\"link{i}\"/>\n"));
    }
    let mut previous = Transform::identity();
    for (i, &(a, alpha, d, theta, prismatic)) in rows.iter().enumerate() {
        let joint_origin = if prismatic {
            previous
                * Transform::from_parts(Translation3::identity(), UnitQuaternion::from_euler_angles(0.0, 0.0, theta))
        } else {
            previous
        };
        let (r, p, y) = joint_origin.rotation.euler_angles();
        let t = joint_origin.translation.vector;
        let kind = if prismatic { "prismatic" } else { "revolute" };
        text.push_str(&format!(
            "  <joint name=\"j{}\" type=\"{kind}\"><parent link=\"link{i}\"/><child link=\"link{}\"/>\
             <origin xyz=\"{:?} {:?} {:?}\" rpy=\"{r:?} {p:?} {y:?}\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i + 1,
            i + 1,
            t.x,
            t.y,
            t.z
        ));
        let dz = if prismatic { 0.0 } else { d };
        previous = Transform::from_parts(
            Translation3::new(a, 0.0, dz),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha),
        );
    }
    let (r, p, y) = previous.rotation.euler_angles();
    let t = previous.translation.vector;
    let n = rows.len();
    text.push_str(&format!(
        "  <link name=\"tool\"/><joint name=\"flange\" type=\"fixed\"><parent link=\"link{n}\"/><child link=\"tool\"/>\
         <origin xyz=\"{:?} {:?} {:?}\" rpy=\"{r:?} {p:?} {y:?}\"/></joint>\n</robot>\n",
        t.x, t.y, t.z
    ));
    text
}

#[test]
fn dh_and_urdf_versions_of_puma_elbow_and_stanford_agree() {
    use std::f64::consts::FRAC_PI_2 as R;
    let tables: [(&str, Vec<DhRow>); 3] = [
        (
            "puma560",
            vec![
                (0.0, R, 26.45 * 0.0254, 0.0, false),
                (0.4318, 0.0, 0.0, 0.0, false),
                (0.0203, -R, 0.15005, 0.0, false),
                (0.0, R, 0.4318, 0.0, false),
                (0.0, -R, 0.0, 0.0, false),
                (0.0, 0.0, 0.0, 0.0, false),
            ],
        ),
        (
            "elbow",
            vec![
                (0.0, R, 0.4, 0.0, false),
                (0.5, 0.0, 0.0, 0.0, false),
                (0.5, 0.0, 0.0, 0.0, false),
                (0.0, -R, 0.0, 0.0, false),
                (0.0, R, 0.0, 0.0, false),
                (0.0, 0.0, 0.1, 0.0, false),
            ],
        ),
        (
            "stanford",
            vec![
                (0.0, -R, 0.412, 0.0, false),
                (0.0, R, 0.154, 0.0, false),
                (0.0203, 0.0, 0.0, -R, true),
                (0.0, -R, 0.0, 0.0, false),
                (0.0, R, 0.0, 0.0, false),
                (0.0, 0.0, 0.0, 0.0, false),
            ],
        ),
    ];
    let mut rng = Rng::new(22);
    for (name, rows) in tables {
        let text = dh_as_urdf(&rows);
        let from_urdf = urdf::chain_from_str(&text, Path::new("<generated>"), None, None).unwrap();
        let from_dh = robot(name);
        for _ in 0..20 {
            let q = rng.pose(&from_dh);
            let a = from_urdf.base_from_tool(&q).unwrap().to_homogeneous();
            let b = from_dh.base_from_tool(&q).unwrap().to_homogeneous();
            assert!((a - b).abs().max() < 1e-13, "{name} at {q:?}");
            let (ja, jb) = (from_urdf.geometric_jacobian(&q).unwrap(), from_dh.geometric_jacobian(&q).unwrap());
            assert!(max_diff(&ja, &jb) < 1e-13, "{name}");
        }
    }
}

#[test]
fn bad_files_give_typed_errors() {
    let cases: [(&str, Expect); 7] = [
        ("bad/malformed.urdf", |e| matches!(e, RobotError::Parse { .. })),
        ("bad/zero_axis.urdf", |e| matches!(e, RobotError::ZeroAxis { .. })),
        ("bad/floating_on_chain.urdf", |e| matches!(e, RobotError::UnsupportedJoint { kind: "floating", .. })),
        ("bad/fixed_only.urdf", |e| matches!(e, RobotError::ZeroDofChain { .. })),
        ("bad/mimic_unknown.urdf", |e| matches!(e, RobotError::Mimic { .. })),
        ("bad/two_roots.urdf", |e| matches!(e, RobotError::Roots { count: 2, .. })),
        ("bad/nan_origin.urdf", |e| matches!(e, RobotError::NonFinite { what: "origin xyz", .. })),
    ];
    for (file, expected) in cases {
        let err = load(file, None, None).unwrap_err();
        assert!(expected(&err), "{file}: {err:?}");
        assert!(!err.to_string().contains('\n') || matches!(err, RobotError::Parse { .. }), "{file}: {err}");
    }
    let missing = load("does_not_exist.urdf", None, None).unwrap_err();
    assert!(matches!(missing, RobotError::Io { .. }), "{missing}");
}

#[test]
fn huge_files_are_refused_before_reading() {
    let dir = std::env::temp_dir().join(format!("jaclab-huge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("huge.urdf");
    let file = std::fs::File::create(&path).unwrap();
    file.set_len(urdf::MAX_URDF_BYTES + 1).unwrap(); // sparse: no data written
    let err = urdf::load_file(&path, None, None).unwrap_err();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(matches!(err, RobotError::TooLarge { .. }), "{err}");
}

#[test]
fn mimic_cycles_and_planar_joints_are_errors() {
    let cycle = r#"<robot name="cycle">
        <link name="a"/><link name="b"/><link name="c"/>
        <joint name="x" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="y"/></joint>
        <joint name="y" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="x"/></joint>
    </robot>"#;
    let err = urdf::chain_from_str(cycle, Path::new("<cycle>"), None, None).unwrap_err();
    assert!(matches!(err, RobotError::Mimic { .. }), "{err}");
    let planar = r#"<robot name="planar">
        <link name="a"/><link name="b"/>
        <joint name="p" type="planar"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
    </robot>"#;
    let err = urdf::chain_from_str(planar, Path::new("<planar>"), None, None).unwrap_err();
    assert!(matches!(err, RobotError::UnsupportedJoint { kind: "planar", .. }), "{err}");
}

#[test]
fn robots_load_dispatches_and_refuses_mixed_options() {
    let path = data("ur5_dh.urdf");
    let spec = path.to_str().unwrap();
    use robots::LoadOptions;
    let tip = |t| LoadOptions { tip: Some(t), ..LoadOptions::default() };
    let params = |p: &[(String, f64)]| robots::load("planar2r", &LoadOptions { params: p, ..LoadOptions::default() });
    assert_eq!(robots::load(spec, &tip("flange")).unwrap().dof_count(), 6);
    let a = [("a".to_owned(), 1.0)];
    let with_param = LoadOptions { params: &a, ..LoadOptions::default() };
    assert!(matches!(robots::load(spec, &with_param), Err(RobotError::ParamsOnUrdf { .. })));
    let base = LoadOptions { base: Some("x"), ..LoadOptions::default() };
    assert!(matches!(robots::load("ur5", &base), Err(RobotError::LinksOnBuiltin { .. })));
    let urdf = LoadOptions { urdf: Some("x.urdf"), ..LoadOptions::default() };
    assert!(matches!(robots::load(spec, &urdf), Err(RobotError::UrdfOnNonFolder { .. })));
    assert!(matches!(robots::load("ur6", &LoadOptions::default()), Err(RobotError::UnknownRobot { .. })));
    let err = params(&[("a1".into(), -1.0)]).unwrap_err();
    assert!(matches!(err, RobotError::ParameterOutOfRange { .. }), "{err}");
    let err = params(&[("a3".into(), 1.0)]).unwrap_err();
    assert!(matches!(err, RobotError::UnknownParameter { .. }), "{err}");
    let custom = params(&[("a2".into(), 0.5)]).unwrap();
    let p = custom.base_from_tool(&[0.0, 0.0]).unwrap().translation.vector;
    assert_eq!(p.x, 1.5);
}

#[test]
fn visuals_resolve_package_and_relative_mesh_paths() {
    use jaclab::robots::visual::{Attachment, Geometry, resolve_mesh_path};
    let robot = urdf::load_robot_file(&data("meshbot/urdf/meshbot.urdf"), None, None).unwrap();
    let visuals = robot.visuals.unwrap();
    assert!(visuals.missing_meshes.is_empty(), "{:?}", visuals.missing_meshes);
    let attachments: Vec<(&str, Attachment)> = visuals.links.iter().map(|l| (l.link.as_str(), l.attachment)).collect();
    assert_eq!(
        attachments,
        [
            ("base", Attachment::Base),
            ("upper", Attachment::Joint(0)),
            ("fore", Attachment::Joint(1)),
            ("hand", Attachment::Joint(2))
        ]
    );
    let meshes: Vec<PathBuf> = visuals
        .links
        .iter()
        .flat_map(|l| &l.visuals)
        .filter_map(|v| match &v.geometry {
            Geometry::Mesh { source, .. } => source.as_ref().map(|s| s.path().to_owned()),
            _ => None,
        })
        .collect();
    assert_eq!(meshes.len(), 4);
    assert!(meshes.iter().all(|p| p.is_file()));
    // Named materials give colours; scale is kept.
    let fore = &visuals.links[2].visuals[0];
    assert_eq!(fore.color, Some([0.95, 0.45, 0.1, 1.0]));
    assert!(matches!(fore.geometry, Geometry::Mesh { scale: [1.0, 1.0, 0.8], .. }));
    let dir = data("meshbot/urdf");
    assert!(resolve_mesh_path("package://meshbot/meshes/base.stl", &dir).is_some());
    assert!(resolve_mesh_path("package://other/meshes/base.stl", &dir).is_none());
    assert!(resolve_mesh_path("../meshes/link.obj", &dir).is_some());
    let missing = urdf::load_robot_file(&data("meshbot/urdf/meshbot_missing.urdf"), None, None).unwrap();
    assert_eq!(missing.visuals.unwrap().missing_meshes, ["package://meshbot/meshes/missing_hand.stl"]);
}

#[test]
fn an_uploaded_folder_or_zip_loads_like_the_file_on_disk() {
    use jaclab::robots::files::FileSet;
    use jaclab::robots::visual::{Geometry, MeshSource};
    use std::sync::Arc;
    let from_disk = urdf::load_robot_file(&data("meshbot/urdf/meshbot.urdf"), None, None).unwrap();
    // A dropped folder: the browser gives paths relative to the dropped folder's parent.
    let mut folder = FileSet::new("meshbot (folder)");
    for p in ["urdf/meshbot.urdf", "urdf/meshbot_missing.urdf", "meshes/base.stl", "meshes/link.obj", "meshes/hand.dae"]
    {
        folder.add(&format!("meshbot/{p}"), std::fs::read(data(&format!("meshbot/{p}"))).unwrap()).unwrap();
    }
    let mut zip = FileSet::new("meshbot.zip");
    zip.add("meshbot.zip", std::fs::read(data("meshbot.zip")).unwrap()).unwrap();
    for set in [folder, zip] {
        let name = set.name().to_owned();
        assert_eq!(set.main_urdf().unwrap(), "meshbot/urdf/meshbot.urdf", "{name}");
        let robot = urdf::load_robot_from_files(Arc::new(set), None, None).unwrap();
        assert_eq!(robot.chain.base_from_tool(&[0.3, 0.2, 0.1]), from_disk.chain.base_from_tool(&[0.3, 0.2, 0.1]));
        let visuals = robot.visuals.unwrap();
        assert!(visuals.missing_meshes.is_empty(), "{name}: {:?}", visuals.missing_meshes);
        let sources: Vec<String> = visuals
            .links
            .iter()
            .flat_map(|l| &l.visuals)
            .filter_map(|v| match &v.geometry {
                Geometry::Mesh { source: Some(MeshSource::Memory { path, .. }), .. } => Some(path.clone()),
                _ => None,
            })
            .collect();
        assert_eq!(sources.len(), 4, "{name}");
        assert!(sources.iter().all(|p| p.starts_with("meshbot/meshes/")), "{name}: {sources:?}");
    }
}

#[test]
fn bad_uploads_are_typed_errors() {
    use jaclab::robots::files::{FileSet, FilesError};
    use std::sync::Arc;
    let mut set = FileSet::new("notes");
    set.add("readme.txt", b"no robot here".to_vec()).unwrap();
    let err = urdf::load_robot_from_files(Arc::new(set), None, None).unwrap_err();
    assert!(matches!(err, RobotError::Files(FilesError::NoUrdf { count: 1, .. })), "{err}");
    let mut set = FileSet::new("broken.zip");
    assert!(matches!(set.add("broken.zip", b"PK not really".to_vec()), Err(FilesError::BadZip { .. })));
    let mut set = FileSet::new("binary");
    set.add("robot.urdf", vec![0xff, 0xfe, 0x00]).unwrap();
    let err = urdf::load_robot_from_files(Arc::new(set), None, None).unwrap_err();
    assert!(matches!(err, RobotError::NotText { .. }), "{err}");
    let mut set = FileSet::new("bad xml");
    set.add("robot.urdf", b"<robot name='x'><link name='a'>".to_vec()).unwrap();
    let err = urdf::load_robot_from_files(Arc::new(set), None, None).unwrap_err();
    assert!(err.to_string().contains("bad xml/robot.urdf"), "{err}");
}
