//! Renderer benchmarks on the headless GPU (lavapipe here). Figures in `benches/README.md`.
//!
//! `cargo bench --bench render -- --output-format bencher`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use jaclab::render::scene::SceneOptions;
use jaclab::render::show::Show;
use jaclab::render::target::OffscreenTarget;
use jaclab::render::{HeadlessRenderer, ImageRequest};
use jaclab::robots::{self, Robot};

const Q: [f64; 6] = [0.0, 0.5, -0.3, 0.2, 0.4, 0.1];

fn puma() -> Robot {
    match robots::load_robot("puma560", &robots::LoadOptions::default()) {
        Ok(robot) => robot,
        Err(e) => panic!("puma560 must load: {e}"),
    }
}

fn render(c: &mut Criterion) {
    let robot = puma();
    let mut renderer = match HeadlessRenderer::new() {
        Ok(r) => r,
        Err(e) => panic!("the render benchmarks need a GPU adapter: {e}"),
    };
    let options = SceneOptions {
        show: Show { arm: true, axes: true, frames: true, screws: true, ellipsoids: true, ..Show::default() },
        ..Default::default()
    };
    c.bench_function("render/scene_build/puma560", |b| {
        b.iter(|| renderer.build_scene(&robot, black_box(&Q), &options).map(|s| s.opaque.len()))
    });
    let scene = match renderer.build_scene(&robot, &Q, &options) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    for (samples, name) in [(1, "render/frame_1024x768/msaa1"), (4, "render/frame_1024x768/msaa4")] {
        let request = ImageRequest { width: 1024, height: 768, camera: None, sample_count: samples };
        let target = match OffscreenTarget::new(&renderer.gpu.device, 1024, 768, samples) {
            Ok(t) => t,
            Err(e) => panic!("{e}"),
        };
        // Warm: pipelines and shaders compiled before timing.
        if let Err(e) = renderer.draw(&scene, &request, &target) {
            panic!("{e}");
        }
        c.bench_function(name, |b| b.iter(|| renderer.draw(&scene, &request, &target).is_ok()));
    }
    let request = ImageRequest { width: 640, height: 480, camera: None, sample_count: 4 };
    c.bench_function("render/png_640x480/msaa4", |b| {
        b.iter(|| renderer.render_scene(&scene, &request).and_then(|image| image.png()).map(|png| png.len()))
    });
    // The encoding alone, of a picture the size of the app's view on a 1366 × 800 page: the
    // CLI's default compression and the app's quickest one (RenderedImage::png_quick).
    let request = ImageRequest { width: 733, height: 747, camera: None, sample_count: 4 };
    let image = match renderer.render_scene(&scene, &request) {
        Ok(image) => image,
        Err(e) => panic!("{e}"),
    };
    c.bench_function("render/png_encode_733x747/default", |b| b.iter(|| image.png().map(|png| png.len())));
    c.bench_function("render/png_encode_733x747/quick", |b| b.iter(|| image.png_quick().map(|png| png.len())));
    for (name, png) in [("default", image.png()), ("quick", image.png_quick())] {
        println!("render/png_encode_733x747/{name}: {} bytes", png.map_or(0, |p| p.len()));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = render
}
criterion_main!(benches);
