//! Snapshot tests of the renderer: each scene is drawn headless without MSAA on Vulkan
//! (lavapipe in CI) and compared with `tests/snapshots/NAME.png` by `check_snapshot`
//! (tests/common/snapshot.rs), the one place the tolerance is set. `UPDATE_SNAPSHOTS=1` rewrites the references; a missing
//! reference is a failure. A failing comparison writes the new image to
//! `target/snapshot-failures/NAME.png`.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use std::path::Path;
use std::sync::{Mutex, OnceLock};

use jaclab::render::gpu::GpuContext;
use jaclab::render::scene::SceneOptions;
use jaclab::render::show::Show;
use jaclab::render::{HeadlessRenderer, ImageRequest, RenderedImage};
use jaclab::robots::{self, Robot};

mod common;
use common::colour_vision::{Vision, delta_e, differing, lab, mean_lab};
use common::snapshot::{check_snapshot, snapshot_dir};

const WIDTH: u32 = 480;
const HEIGHT: u32 = 360;

/// One Vulkan renderer shared by the tests (lavapipe is slow to start).
fn renderer() -> &'static Mutex<HeadlessRenderer> {
    static RENDERER: OnceLock<Mutex<HeadlessRenderer>> = OnceLock::new();
    RENDERER.get_or_init(|| {
        let gpu = GpuContext::headless_on(&[jaclab::render::wgpu::Backends::VULKAN])
            .expect("snapshot tests need Vulkan (apt-get install mesa-vulkan-drivers libvulkan1)");
        Mutex::new(HeadlessRenderer::with_gpu(gpu))
    })
}

fn robot(spec: &str) -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(spec);
    let spec = if path.is_file() { path.to_str().unwrap().to_owned() } else { spec.to_owned() };
    robots::load_robot(&spec, &robots::LoadOptions::default()).unwrap()
}

fn snapshot(name: &str, robot: &Robot, q: &[f64], show: &str, edit: impl FnOnce(&mut SceneOptions)) {
    let mut options = SceneOptions { show: Show::parse(show).unwrap(), ..Default::default() };
    let analysis = robot.chain.analyze(q, &Default::default()).unwrap();
    options.highlight_joints = analysis.patterns.iter().flat_map(|p| p.joints.clone()).collect();
    edit(&mut options);
    let request = ImageRequest { width: WIDTH, height: HEIGHT, camera: None, sample_count: 1 };
    let image = renderer().lock().unwrap_or_else(|e| e.into_inner()).render(robot, q, &options, &request).unwrap();
    let update = common::snapshot::updating();
    check_snapshot(&snapshot_dir(), name, &image, update).unwrap();
}

#[test]
fn puma_regular_with_ellipsoids() {
    snapshot("puma_regular", &robot("puma560"), &[0.0, 0.5, -0.3, 0.2, 0.4, 0.1], "arm,axes,ellipsoids", |_| {});
}

#[test]
fn puma_wrist_singular_with_ellipsoids() {
    let q = [0.0, 0.5, -0.3, 0.2, 0.0, 0.1];
    snapshot("puma_wrist_singular", &robot("puma560"), &q, "arm,axes,ellipsoids,force-ellipsoid", |_| {});
}

#[test]
fn ur5_elbow_stretched() {
    snapshot("ur5_elbow_stretched", &robot("ur5"), &[0.3, -1.2, 0.0, -1.2, 1.57, 0.0], "arm,axes,ellipsoids", |_| {});
}

#[test]
fn panda_with_frames_and_screws() {
    let q = [0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.6];
    snapshot("panda_frames_screws", &robot("panda"), &q, "arm,frames,link-frames,screws", |_| {});
}

#[test]
fn scara_with_axes_and_frames() {
    snapshot("scara", &robot("scara"), &[0.4, 0.6, 0.2, -0.1], "arm,axes,frames", |_| {});
}

#[test]
fn planar2r_at_the_workspace_boundary() {
    snapshot("planar2r_boundary", &robot("planar2r"), &[0.5, 0.0], "arm,axes,ellipsoids,force-ellipsoid", |_| {});
}

#[test]
fn urdf_with_meshes() {
    let bot = robot("tests/data/meshbot/urdf/meshbot.urdf");
    snapshot("meshbot", &bot, &[0.5, 0.6, 0.8], "arm,axes,frames", |_| {});
}

#[test]
fn urdf_with_meshes_from_a_zip_upload_draws_the_same_picture() {
    let mut files = jaclab::robots::files::FileSet::new("meshbot.zip");
    let zip = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/meshbot.zip")).unwrap();
    files.add("meshbot.zip", zip).unwrap();
    let bot = robots::urdf::load_robot_from_files(std::sync::Arc::new(files), None, None).unwrap();
    snapshot("meshbot", &bot, &[0.5, 0.6, 0.8], "arm,axes,frames", |_| {});
}

#[test]
fn urdf_with_a_missing_mesh_falls_back_to_primitives() {
    let bot = robot("tests/data/meshbot/urdf/meshbot_missing.urdf");
    let missing = &bot.visuals.as_ref().unwrap().missing_meshes;
    assert_eq!(missing, &["package://meshbot/meshes/missing_hand.stl"]);
    snapshot("meshbot_missing_mesh", &bot, &[0.5, 0.6, 0.8], "arm,axes", |_| {});
}

#[test]
fn twist_arrows() {
    let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
    snapshot("ur5_twist", &robot("ur5"), &q, "arm,twist", |o| o.qdot = Some(vec![0.4, -0.3, 0.5, 0.2, -0.6, 0.8]));
}

#[test]
fn the_workspace_cloud_and_a_lost_direction() {
    // The planar arm stretched (singular): its cloud fills the disc of radius 2, and the lost
    // direction (along the arm) is drawn at the tool.
    let arm = robot("planar2r");
    let spec = jaclab::kinematics::workspace::CloudSpec {
        samples: 3000,
        rows: jaclab::kinematics::RowSet::Linear,
        ..Default::default()
    };
    let dots = jaclab::render::cloud::cloud_dots(&arm.chain, &spec).unwrap();
    snapshot("planar2r_workspace_lost", &arm, &[0.4, 0.0], "arm,workspace", |o| {
        o.lost_direction = Some([0.4f64.cos(), 0.4f64.sin(), 0.0, 0.0, 0.0, 0.0]);
        o.cloud = Some(std::sync::Arc::new(dots));
    });
}

#[test]
fn stanford_with_a_highlighted_column() {
    let q = [0.3, -0.8, 0.6, 0.4, 0.7, 0.2];
    snapshot("stanford_column", &robot("stanford"), &q, "arm,axes,screws", |o| o.highlight_column = Some(2));
}

#[test]
fn a_missing_reference_fails_and_a_changed_image_fails() {
    let dir = std::env::temp_dir().join(format!("jaclab-snapshots-{}", std::process::id()));
    let image = RenderedImage { width: 4, height: 4, rgba: vec![200; 64], missing_meshes: Vec::new() };
    assert!(check_snapshot(&dir, "nothing_here", &image, false).unwrap_err().contains("no reference"));
    check_snapshot(&dir, "square", &image, true).unwrap();
    check_snapshot(&dir, "square", &image, false).unwrap();
    let mut changed = image.rgba.clone();
    changed[0] = 0;
    let changed = RenderedImage { rgba: changed, ..image };
    assert!(check_snapshot(&dir, "square", &changed, false).unwrap_err().contains("differ"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_webgl2_colour_path_matches_the_srgb_one() {
    // Where sRGB texture views are unavailable (WebGL2) the shaders encode sRGB themselves into
    // an Rgba8Unorm target; the picture must be the same up to rounding.
    use jaclab::render::target::{DISPLAY_FORMAT, OffscreenTarget};
    let bot = robot("ur5");
    let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
    let options = SceneOptions { show: Show::parse("arm,axes,frames").unwrap(), ..Default::default() };
    let request = ImageRequest { width: WIDTH, height: HEIGHT, camera: None, sample_count: 1 };
    let mut renderer = renderer().lock().unwrap_or_else(|e| e.into_inner());
    let scene = renderer.build_scene(&bot, &q, &options).unwrap();
    let srgb = renderer.render_scene(&scene, &request).unwrap();
    let target = OffscreenTarget::with_format(&renderer.gpu.device, WIDTH, HEIGHT, 1, DISPLAY_FORMAT).unwrap();
    renderer.draw(&scene, &request, &target).unwrap();
    let mut encoded = target.read_rgba(&renderer.gpu.device, &renderer.gpu.queue).unwrap();
    jaclab::render::HeadlessRenderer::stamp_labels(&scene, &request, &mut encoded);
    let diffs: Vec<(usize, u8, u8)> = srgb
        .rgba
        .iter()
        .zip(&encoded)
        .enumerate()
        .filter(|(_, (a, b))| a.abs_diff(**b) > 2)
        .map(|(i, (a, b))| (i, *a, *b))
        .collect();
    assert!(diffs.is_empty(), "{} channels differ, e.g. {:?}", diffs.len(), &diffs[..diffs.len().min(12)]);
}

#[test]
fn a_mesh_uploaded_a_slice_per_frame_is_drawn_once_it_is_all_there() {
    // The app sends big meshes to the GPU a budget per frame; until the last byte is there the
    // mesh is left out, then the picture is the one drawn with everything uploaded at once.
    use jaclab::render::renderer::SceneRenderer;
    use jaclab::render::target::OffscreenTarget;
    let bot = robot("tests/data/meshbot/urdf/meshbot.urdf");
    let q = [0.5, 0.6, 0.8];
    let options = SceneOptions { show: Show::parse("arm").unwrap(), ..Default::default() };
    let request = ImageRequest { width: WIDTH, height: HEIGHT, camera: None, sample_count: 1 };
    let mut headless = renderer().lock().unwrap_or_else(|e| e.into_inner());
    let scene = headless.build_scene(&bot, &q, &options).unwrap();
    assert!(scene.missing_meshes.is_empty());
    let at_once = headless.render_scene(&scene, &request).unwrap().rgba;
    let (gpu, library) = (&headless.gpu, headless.library());
    let target = OffscreenTarget::new(&gpu.device, WIDTH, HEIGHT, 1).unwrap();
    let mut renderer = SceneRenderer::new(&gpu.device, target.format, 1);
    renderer.set_upload_budget(Some(512));
    let camera = HeadlessRenderer::camera_for(&scene, &request);
    let mut frame = || {
        let prepared =
            renderer.prepare(&gpu.device, &gpu.queue, &scene, library, &camera, f64::from(WIDTH) / f64::from(HEIGHT));
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        renderer.encode_pass(&mut encoder, &target, &prepared);
        gpu.queue.submit([encoder.finish()]);
        (target.read_rgba(&gpu.device, &gpu.queue).unwrap(), renderer.uploading())
    };
    let (first, mut uploading) = frame();
    assert!(uploading, "512 bytes per frame cannot hold the meshes (the largest has 2.7 kB)");
    assert_ne!(first, at_once, "the first frame leaves the meshes out");
    let mut frames = 1;
    let mut last = first;
    while uploading {
        (last, uploading) = frame();
        frames += 1;
        assert!(frames < 10_000);
    }
    assert!(frames > 2, "{frames} frames");
    assert_eq!(last, at_once, "after {frames} frames the picture is the one uploaded at once");
}

#[test]
fn colour_vision_simulation_keeps_greys_and_confuses_red_with_green_for_the_red_green_blind() {
    for v in Vision::ALL {
        let grey = lab([128, 128, 128], v);
        assert!(grey[1].abs() < 1.5 && grey[2].abs() < 1.5, "{v:?} keeps grey grey: {grey:?}");
    }
    // A textbook confusion pair: this red and this green differ hugely for normal vision and
    // hardly at all for a deuteranope.
    let (red, green) = ([200, 80, 60], [120, 110, 40]);
    assert!(delta_e(lab(red, Vision::Normal), lab(green, Vision::Normal)) > 30.0);
    assert!(delta_e(lab(red, Vision::Deuteranopia), lab(green, Vision::Deuteranopia)) < 15.0);
}

/// `scene` drawn without its labels (the colours alone).
fn colours_only(scene: &jaclab::render::scene::Scene) -> Vec<u8> {
    use jaclab::render::target::OffscreenTarget;
    let request = ImageRequest { width: WIDTH, height: HEIGHT, camera: None, sample_count: 1 };
    let mut renderer = renderer().lock().unwrap_or_else(|e| e.into_inner());
    let target = OffscreenTarget::new(&renderer.gpu.device, WIDTH, HEIGHT, 1).unwrap();
    renderer.draw(scene, &request, &target).unwrap();
    target.read_rgba(&renderer.gpu.device, &renderer.gpu.queue).unwrap()
}

fn scene_of(robot: &Robot, q: &[f64], options: &SceneOptions) -> jaclab::render::scene::Scene {
    renderer().lock().unwrap_or_else(|e| e.into_inner()).build_scene(robot, q, options).unwrap()
}

#[test]
fn pattern_joints_stand_out_for_every_colour_vision_even_without_their_labels() {
    // The PUMA's wrist singularity (q5 = 0): joints 4 and 6 glow and get the dashed outline.
    let bot = robot("puma560");
    let q = [0.0, 0.5, -0.3, 0.2, 0.0, 0.1];
    let analysis = bot.chain.analyze(&q, &Default::default()).unwrap();
    let lit: Vec<usize> = analysis.patterns.iter().flat_map(|p| p.joints.clone()).collect();
    assert_eq!(lit, [3, 5]);
    let plain = SceneOptions { show: Show::parse("arm,axes").unwrap(), ..Default::default() };
    let marked = SceneOptions { highlight_joints: lit, ..plain.clone() };
    let (a, b) = (colours_only(&scene_of(&bot, &q, &marked)), colours_only(&scene_of(&bot, &q, &plain)));
    let region = differing(&a, &b);
    assert!(region.len() > 300, "the marks cover {} pixels", region.len());
    for vision in Vision::ALL {
        let mean: f64 = region.iter().map(|&i| delta_e(lab(px(&a, i), vision), lab(px(&b, i), vision))).sum::<f64>()
            / region.len() as f64;
        assert!(mean >= 25.0, "{vision:?}: the marked joints differ from unmarked ones by ΔE {mean:.1} only");
    }
}

fn px(rgba: &[u8], i: usize) -> [u8; 3] {
    common::colour_vision::pixel(rgba, i)
}

#[test]
fn the_three_ellipsoids_stay_distinguishable_for_every_colour_vision() {
    // Linear velocity, angular velocity and force ellipsoids, each drawn alone over the arm:
    // their mean colours as each vision sees them stay apart.
    use jaclab::render::scene::{ANGULAR_VELOCITY_COLOUR, FORCE_COLOUR, LINEAR_VELOCITY_COLOUR, srgb};
    let bot = robot("puma560");
    let q = [0.0, 0.5, -0.3, 0.2, 0.4, 0.1];
    let options = SceneOptions { show: Show::parse("arm,ellipsoids,force-ellipsoid").unwrap(), ..Default::default() };
    let full = scene_of(&bot, &q, &options);
    let colour = |[r, g, b, _]: [u8; 4]| srgb(r, g, b, 1.0);
    let kinds = [
        ("linear velocity", colour(LINEAR_VELOCITY_COLOUR)),
        ("angular velocity", colour(ANGULAR_VELOCITY_COLOUR)),
        ("force", colour(FORCE_COLOUR)),
    ];
    let is = |item: &jaclab::render::scene::DrawItem, c: [f32; 4]| item.color[..3] == c[..3];
    let keep = |c: Option<[f32; 4]>| {
        let mut s = full.clone();
        let wanted = |item: &jaclab::render::scene::DrawItem| {
            let ellipsoid = kinds.iter().any(|(_, k)| is(item, *k));
            !ellipsoid || c.is_some_and(|c| is(item, c))
        };
        s.opaque.retain(wanted);
        s.translucent.retain(wanted);
        s
    };
    let base = colours_only(&keep(None));
    let means: Vec<(&str, Vec<[f64; 3]>)> = kinds
        .iter()
        .map(|(name, c)| {
            let image = colours_only(&keep(Some(*c)));
            let region = differing(&image, &base);
            assert!(region.len() > 500, "{name} covers {} pixels", region.len());
            (*name, Vision::ALL.iter().map(|v| mean_lab(&image, &region, *v)).collect())
        })
        .collect();
    for (k, vision) in Vision::ALL.iter().enumerate() {
        for i in 0..means.len() {
            for j in i + 1..means.len() {
                let d = delta_e(means[i].1[k], means[j].1[k]);
                assert!(d >= 12.0, "{vision:?}: {} and {} ellipsoids are ΔE {d:.1} apart", means[i].0, means[j].0);
            }
        }
    }
}
