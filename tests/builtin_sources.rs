//! Each built-in robot's default parameters and joint limits equal its documented source to the
//! last printed digit. The values below are copied from the sources (named on each table), not
//! from our code; a source written in other units is converted here the way the source does it.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use std::f64::consts::PI;

use jaclab::robots::builtin::{BUILTINS, find};

const DEG: f64 = PI / 180.0;
const INCH: f64 = 0.0254;

/// (robot, parameter values in `--param` order, joint limits in radians/metres, source).
type Source = (&'static str, Vec<f64>, Vec<(f64, f64)>, &'static str);

fn sources() -> Vec<Source> {
    vec![
        (
            "puma560",
            // Puma560.py: `base = 26.45 * inch` (d of link 1), a = 0.4318 (link 2),
            // d = 0.15005, a = 0.0203 (link 3), d = 0.4318 (link 4);
            // qlim ±160°, [−45°, 225°], [−225°, 45°], [−110°, 170°], ±100°, ±266°.
            vec![26.45 * INCH, 0.4318, 0.15005, 0.0203, 0.4318],
            vec![
                (-160.0 * DEG, 160.0 * DEG),
                (-45.0 * DEG, 225.0 * DEG),
                (-225.0 * DEG, 45.0 * DEG),
                (-110.0 * DEG, 170.0 * DEG),
                (-100.0 * DEG, 100.0 * DEG),
                (-266.0 * DEG, 266.0 * DEG),
            ],
            "Robotics Toolbox for Python 1.5.0, roboticstoolbox/models/DH/Puma560.py",
        ),
        (
            "stanford",
            // Stanford.py: d = 0.412, d = 0.154, prismatic a = 0.0203 (θ = −π/2),
            // qlim ±170°, ±170°, [12 in, (12 + 38) in], ±170°, ±90°, ±170°.
            vec![0.412, 0.154, 0.0203],
            vec![
                (-170.0 * DEG, 170.0 * DEG),
                (-170.0 * DEG, 170.0 * DEG),
                (12.0 * INCH, (12.0 + 38.0) * INCH),
                (-170.0 * DEG, 170.0 * DEG),
                (-90.0 * DEG, 90.0 * DEG),
                (-170.0 * DEG, 170.0 * DEG),
            ],
            "Robotics Toolbox for Python 1.5.0, roboticstoolbox/models/DH/Stanford.py",
        ),
        (
            "ur5",
            // UR5: d1 = 0.089159, a2 = −0.425, a3 = −0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823.
            vec![0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823],
            vec![(-2.0 * PI, 2.0 * PI); 6],
            "Universal Robots, \"DH parameters for calculations of kinematics and dynamics\"",
        ),
        (
            "panda",
            // d1 = 0.333, d3 = 0.316, a4 = 0.0825, d5 = 0.384, a7 = 0.088, flange d = 0.107;
            // q limits ±2.8973, ±1.7628, ±2.8973, [−3.0718, −0.0698], ±2.8973, [−0.0175, 3.7525], ±2.8973.
            vec![0.333, 0.316, 0.0825, 0.384, 0.088, 0.107],
            vec![
                (-2.8973, 2.8973),
                (-1.7628, 1.7628),
                (-2.8973, 2.8973),
                (-3.0718, -0.0698),
                (-2.8973, 2.8973),
                (-0.0175, 3.7525),
                (-2.8973, 2.8973),
            ],
            "Franka Emika documentation, \"Robot and interface specifications\"",
        ),
    ]
}

#[test]
fn defaults_and_limits_equal_their_sources_exactly() {
    for (name, params, limits, citation) in sources() {
        let robot = find(name).unwrap();
        assert!(robot.source.starts_with(citation), "{name}: source says '{}'", robot.source);
        assert_eq!(robot.defaults(), params, "{name}: defaults differ from {citation}");
        let chain = robot.chain(&[]).unwrap();
        let actual: Vec<(f64, f64)> =
            chain.dofs().iter().map(|d| d.limits.map(|l| (l.lower, l.upper)).unwrap()).collect();
        assert_eq!(actual, limits, "{name}: joint limits differ from {citation}");
    }
}

#[test]
fn the_puma_tool_is_where_the_toolbox_puts_it() {
    // With d1 = 26.45 in the tool at qz is at z = d1 + d4 = 1.10363 m (the old 0.6718 put it 3e-5 m low).
    let chain = find("puma560").unwrap().chain(&[]).unwrap();
    let z = chain.base_from_tool(&[0.0; 6]).unwrap().translation.vector.z;
    assert_eq!(z, 26.45 * INCH + 0.4318);
    assert!((z - 1.10363).abs() < 1e-12);
}

#[test]
fn every_builtin_names_its_source_and_the_readme_shows_its_defaults() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for robot in BUILTINS {
        assert!(!robot.source.is_empty(), "{}", robot.name);
        let row = readme
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", robot.name)))
            .unwrap_or_else(|| panic!("README has no row for {}", robot.name));
        for p in robot.params {
            // The README prints each default with up to 12 significant digits, as `jaclab robots` does.
            let shown: f64 = format!("{:.11e}", p.default).parse().unwrap();
            assert!(
                row.contains(&format!("{}={shown}", p.name)),
                "README row of {}: {row}\n(expected {}={shown})",
                robot.name,
                p.name
            );
        }
    }
}
