//! Every WGSL shader in `shaders/` is parsed and validated by naga, so a broken shader fails
//! here rather than in a user's browser; the GPU structs match the WGSL layouts; the WebGL2
//! bundle's GLSL (`shaders/webgl/`) shades with the WGSL's constants.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

use jaclab::render::blit::BLIT_SHADER;
use jaclab::render::renderer::{LINE_SHADER, MESH_SHADER};

fn validate(name: &str, source: &str) -> naga::Module {
    let module =
        naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {e:?}"));
    module
}

#[test]
fn shipped_shaders_validate_with_no_optional_capabilities() {
    // Capabilities::empty(): what WebGL2 can run.
    for (name, source) in [("mesh.wgsl", MESH_SHADER), ("lines.wgsl", LINE_SHADER), ("blit.wgsl", BLIT_SHADER)] {
        let module = validate(name, source);
        let stages: Vec<_> = module.entry_points.iter().map(|e| (e.name.as_str(), e.stage)).collect();
        assert!(stages.contains(&("vs_main", naga::ShaderStage::Vertex)), "{name}");
        assert!(stages.contains(&("fs_main", naga::ShaderStage::Fragment)), "{name}");
    }
}

#[test]
fn every_file_in_shaders_is_used_and_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let globals = std::fs::read_to_string(dir.join("globals.wgsl")).unwrap();
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "wgsl") && path.file_name().is_some_and(|n| n != "globals.wgsl") {
            let body = std::fs::read_to_string(&path).unwrap();
            let source = format!("{globals}{body}");
            validate(&path.display().to_string(), &source);
            assert!(
                [MESH_SHADER, LINE_SHADER, BLIT_SHADER].contains(&source.as_str()),
                "{} is not used by the renderer",
                path.display()
            );
            count += 1;
        }
    }
    assert_eq!(count, 3);
}

#[test]
fn uniform_struct_size_matches_wgsl() {
    let module = validate("mesh.wgsl", MESH_SHADER);
    let (_, globals) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some("Globals")).unwrap();
    let size = globals.inner.size(module.to_ctx());
    assert_eq!(size as usize, std::mem::size_of::<jaclab::render::gpu_types::Globals>());
}

/// The decimal literals of the function of `source` that starts at `start` (up to its closing
/// brace at the start of a line), in order; digits inside names are not numbers.
fn literals_in(source: &str, start: &str) -> Vec<String> {
    let at = source.find(start).unwrap_or_else(|| panic!("no `{start}`"));
    let end = source[at..].find("\n}").map_or(source.len(), |e| at + e);
    let mut out = Vec::new();
    let mut number = String::new();
    let mut previous = ' ';
    for c in source[at..end].chars().chain(std::iter::once(' ')) {
        let in_name = previous.is_ascii_alphanumeric() || previous == '_';
        if (c.is_ascii_digit() && (!number.is_empty() || !in_name)) || (c == '.' && !number.is_empty()) {
            number.push(c);
        } else {
            if number.contains('.') {
                out.push(number.clone());
            }
            number.clear();
        }
        previous = c;
    }
    out
}

#[test]
fn the_webgl_shaders_shade_with_the_wgsl_numbers() {
    // The WebGL2 bundle draws with `shaders/webgl/` (GLSL ES 3.00, compiled by the browser and
    // compared with the WebGPU picture by web/tests/e2e.mjs); their lighting and sRGB encoding
    // must stay the WGSL's, constant for constant.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    let pairs = [
        (read("mesh.wgsl"), "fn fs_main", read("webgl/mesh.frag"), "void main"),
        (read("mesh.wgsl"), "fn vs_main", read("webgl/mesh.vert"), "void main"),
        (read("globals.wgsl"), "fn output_color", read("webgl/common.glsl"), "vec4 output_color"),
    ];
    for (wgsl, from, glsl, glsl_from) in &pairs {
        let (a, b) = (literals_in(wgsl, from), literals_in(glsl, glsl_from));
        assert!(!a.is_empty() && a == b, "{from}: WGSL {a:?}, GLSL {b:?}");
    }
    // Every GLSL file is compiled into the WebGL2 renderer.
    let renderer = std::fs::read_to_string(dir.join("../src/render/webgl.rs")).unwrap();
    let mut count = 0;
    for entry in std::fs::read_dir(dir.join("webgl")).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        assert!(renderer.contains(&format!("shaders/webgl/{name}\"")), "{name} is not used by render/webgl.rs");
        count += 1;
    }
    assert_eq!(count, 7);
}
