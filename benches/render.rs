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

/// A COLLADA file shaped like Universal Robots' Blender exports (`ur10/visual/wrist2.dae`: 2.4
/// MB, 37 368 triangles): positions and normals with six decimals, `<triangles>` indexing both.
fn collada_file(triangles: usize) -> Vec<u8> {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let vertices = triangles / 2;
    let mut positions = String::new();
    let mut normals = String::new();
    for _ in 0..vertices {
        positions += &format!("{:.6} {:.6} {:.6} ", next() * 0.1, next() * 0.1, next() * 0.2);
    }
    for _ in 0..triangles {
        normals += &format!("{:.6} {:.6} {:.6} ", next(), next(), next());
    }
    let mut indices = String::new();
    for t in 0..triangles {
        for k in 0..3 {
            indices += &format!("{} {t} ", (t + k * 7) % vertices);
        }
    }
    format!(
        r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g" name="wrist"><mesh>
    <source id="p"><float_array id="pa" count="{}">{positions}</float_array>
      <technique_common><accessor source="#pa" count="{vertices}" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <source id="n"><float_array id="na" count="{}">{normals}</float_array>
      <technique_common><accessor source="#na" count="{triangles}" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="{triangles}"><input semantic="VERTEX" source="#v" offset="0"/>
      <input semantic="NORMAL" source="#n" offset="1"/><p>{indices}</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node><matrix>1 0 0 0 0 1 0 0 0 0 1 0.1 0 0 0 1</matrix>
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##,
        3 * vertices,
        3 * triangles
    )
    .into_bytes()
}

/// COLLADA reading (no GPU): the whole read, and the app's parts of it
/// (`render::collada::ColladaReader`): the XML parsed in one frame, then a share of the numbers
/// (`SLICE_NUMBERS`) in each of the next.
fn collada(c: &mut Criterion) {
    use jaclab::render::collada::{self, ColladaReader};
    let bytes = collada_file(37_368);
    println!("render/collada: {} bytes", bytes.len());
    c.bench_function("render/collada_read_37k/whole", |b| {
        b.iter(|| collada::read(black_box(&bytes), usize::MAX).map(|t| t.positions.len()))
    });
    c.bench_function("render/collada_read_37k/start", |b| {
        b.iter(|| ColladaReader::start(black_box(&bytes), usize::MAX).map(|r| r.fraction()))
    });
    let steps = match ColladaReader::start(&bytes, usize::MAX) {
        Ok(mut reader) => (1..).find(|_| reader.step(collada::SLICE_NUMBERS).unwrap_or(true)).unwrap_or(0),
        Err(e) => panic!("{e}"),
    };
    println!("render/collada: {steps} steps after the start");
    c.bench_function("render/collada_read_37k/first_step", |b| {
        b.iter_batched(
            || ColladaReader::start(&bytes, usize::MAX).ok(),
            |reader| reader.map(|mut r| r.step(collada::SLICE_NUMBERS).is_ok()),
            criterion::BatchSize::LargeInput,
        )
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = render, collada
}
criterion_main!(benches);
