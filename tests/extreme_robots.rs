//! Robots far from the textbook's: a 200-joint snake as URDF and as a DH table (loads, analyses,
//! Jacobians equal finite differences, draws), and the same arm scaled from 0.1 mm to 1 km with
//! prismatic and revolute joints mixed, where rank decisions must keep their meaning (README,
//! "Tolerances": `σ ≤ tol` is absolute, so near a singular pose an arm of length L is called
//! singular within about tol / L radians; at the singular pose itself rounding stays far below
//! the default tolerance at every one of these scales).
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

mod common;

use common::{Numeric, Rng, max_diff, numeric_jacobian};
use jaclab::kinematics::AnalysisOptions;
use jaclab::render::gpu::GpuContext;
use jaclab::render::scene::SceneOptions;
use jaclab::render::{HeadlessRenderer, ImageRequest};
use jaclab::robots::{self, Robot, builtin};

const JOINTS: usize = 200;

fn write(name: &str, text: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

fn load(spec: &str) -> Robot {
    robots::load_robot(spec, &robots::LoadOptions::default()).unwrap()
}

/// A snake of `n` revolute joints, 5 cm links, axes alternating z and y.
fn snake_urdf(n: usize) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"snake\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        let axis = if i % 2 == 0 { "0 1 0" } else { "0 0 1" };
        let z = if i == 1 { 0.0 } else { 0.05 };
        s.push_str(&format!(
            "<link name=\"l{i}\"><visual><geometry><cylinder radius=\"0.01\" length=\"0.05\"/></geometry></visual></link>\n\
             <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0 0 {z}\"/><axis xyz=\"{axis}\"/><limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        ));
    }
    s.push_str("</robot>\n");
    s
}

/// The same kind of snake as a standard DH table.
fn snake_dh(n: usize) -> String {
    let joints: Vec<String> = (0..n)
        .map(|i| {
            let alpha = if i % 2 == 0 { "pi/2" } else { "-pi/2" };
            format!("{{\"type\": \"revolute\", \"a\": 0.05, \"alpha\": \"{alpha}\", \"d\": 0.0, \"limits\": [-2, 2]}}")
        })
        .collect();
    format!("{{\"name\": \"snake_dh\", \"convention\": \"standard\", \"joints\": [{}]}}", joints.join(", "))
}

fn check_chain_and_draw(robot: &Robot) {
    let chain = &robot.chain;
    assert_eq!(chain.dof_count(), JOINTS);
    let mut rng = Rng::new(200);
    let q = rng.pose(chain);
    // Jacobians against finite differences of forward kinematics.
    let spatial = chain.spatial_jacobian(&q).unwrap();
    let d = max_diff(&spatial, &numeric_jacobian(chain, &q, Numeric::Spatial));
    assert!(d < 1e-6, "spatial vs finite differences: {d}");
    let geometric = chain.geometric_jacobian(&q).unwrap();
    let d = max_diff(
        &geometric,
        &numeric_jacobian(chain, &q, Numeric::Geometric { point: Default::default(), tool_axes: false }),
    );
    assert!(d < 1e-6, "geometric vs finite differences: {d}");
    // The analysis: six rows, a 194-dimensional null space, everything finite.
    let a = chain.analyze(&q, &AnalysisOptions::default()).unwrap();
    assert_eq!(a.rank, 6);
    assert_eq!(a.null_space.len(), JOINTS - 6);
    assert!(a.singular_values.iter().all(|s| s.is_finite() && *s > 1e-6), "{:?}", a.singular_values);
    assert!(a.manipulability.is_finite() && a.condition_number.is_finite());
    // Drawn: the robot covers part of the picture.
    let gpu = GpuContext::headless_on(&[jaclab::render::wgpu::Backends::VULKAN]).expect("needs Vulkan (lavapipe)");
    let mut renderer = HeadlessRenderer::with_gpu(gpu);
    let request = ImageRequest { width: 320, height: 240, camera: None, sample_count: 1 };
    let image = renderer.render(robot, &q, &SceneOptions::default(), &request).unwrap();
    let background = &image.rgba[..4];
    let covered = image.rgba.chunks(4).filter(|p| p != &background).count();
    assert!(covered > 2000, "only {covered} pixels drawn");
}

#[test]
fn a_200_joint_urdf_loads_analyses_and_draws() {
    let robot = load(&write("snake200.urdf", &snake_urdf(JOINTS)));
    check_chain_and_draw(&robot);
}

#[test]
fn a_200_joint_dh_table_loads_analyses_and_draws() {
    let robot = load(&write("snake200.json", &snake_dh(JOINTS)));
    check_chain_and_draw(&robot);
}

#[test]
fn rank_decisions_keep_their_meaning_from_a_tenth_of_a_millimetre_to_a_kilometre() {
    let tol = AnalysisOptions::default().rank_tolerance;
    let analyze = |chain: &jaclab::kinematics::Chain, q: &[f64]| chain.analyze(q, &AnalysisOptions::default()).unwrap();
    for s in [1e-4, 1e-2, 1.0, 1e2, 1e3] {
        // UR5 scaled by s: the elbow stretched (q3 = 0) is singular at every scale, rounding
        // keeping the lost singular value far below the tolerance.
        let ur5 = builtin::ur5(&[0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823].map(|x| x * s)).unwrap();
        let mut q = [0.3, -0.7, 0.0, 0.4, 0.9, 0.2];
        let a = analyze(&ur5, &q);
        assert!(a.singular && a.rank == 5, "s = {s}: {:?}", a.singular_values);
        assert!(
            a.singular_values[5] < 1e-12 * s.max(1.0),
            "s = {s}: σ_min {:e} at the singular pose",
            a.singular_values[5]
        );
        // 1e-3 rad away it is regular at every scale; σ_min ≈ L·δ along the stretch.
        q[2] = 1e-3;
        let a = analyze(&ur5, &q);
        assert!(!a.singular && a.rank == 6 && a.singular_values[5] > 10.0 * tol, "s = {s}: {:?}", a.singular_values);
        // So the default calls a pose singular within about tol / (s · 0.2) rad of the elbow
        // singularity (the README's "Tolerances"): 1e-7 rad is singular at s ≤ 1e-2 only.
        q[2] = 1e-7;
        assert_eq!(analyze(&ur5, &q).singular, s <= 1e-2, "s = {s}, δ = 1e-7");

        // The Stanford arm (joint 3 prismatic) scaled by s, its prismatic joint extended to
        // 0.5 s: the wrist singularity (q5 = 0) is an angular loss, decided alike at every scale.
        let stanford = builtin::stanford(0.412 * s, 0.154 * s, 0.0203 * s).unwrap();
        let mut q = [0.3, -0.8, 0.5 * s, 0.4, 0.0, 0.2];
        let a = analyze(&stanford, &q);
        assert!(a.singular && a.rank == 5, "stanford s = {s}: {:?}", a.singular_values);
        assert!(a.singular_values[5] < 1e-12 * s.max(1.0), "stanford s = {s}: {:e}", a.singular_values[5]);
        q[4] = 1e-3;
        let a = analyze(&stanford, &q);
        assert!(!a.singular && a.rank == 6, "stanford s = {s}: {:?}", a.singular_values);
    }
}

/// 200 revolute axes in random directions all through the base origin: one four-intersecting
/// set of all 200 (the pattern search once tried every quadruple, 6.6 · 10⁷ of them).
#[test]
fn two_hundred_axes_through_one_point_are_one_pattern() {
    let mut rng = Rng::new(7);
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"star\">\n<link name=\"l0\"/>\n");
    for i in 1..=JOINTS {
        let axis = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
        s.push_str(&format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <axis xyz=\"{} {} {}\"/><limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1,
            axis[0],
            axis[1],
            axis[2]
        ));
    }
    s.push_str(&format!(
        "<link name=\"tip\"/><joint name=\"jt\" type=\"fixed\"><parent link=\"l{JOINTS}\"/><child link=\"tip\"/><origin xyz=\"0.1 0 0\"/></joint>\n</robot>\n"
    ));
    let robot = load(&write("star200.urdf", &s));
    let q = vec![0.1; JOINTS];
    let a = robot.chain.analyze(&q, &AnalysisOptions::default()).unwrap();
    assert_eq!(a.rank, 3, "only rotations about the point: {:?}", &a.singular_values);
    assert_eq!(a.patterns.len(), 1, "{:?}", a.patterns);
    assert_eq!(a.patterns[0].joints, (0..JOINTS).collect::<Vec<_>>());
}
