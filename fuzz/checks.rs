//! What must hold for every input a user can reach, one function per fuzz target. Shared by
//! the cargo-fuzz targets (`fuzz_targets/*.rs`, nightly, libFuzzer) and the stable replay of
//! the corpus (`tests/fuzz_corpus.rs`, run by `cargo test` and so by CI). Each function panics
//! only when a property is broken: a panic inside jaclab, an answer that is not finite, a
//! round trip that does not come back.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::sync::Arc;

use jaclab::app::JaclabApp;
use jaclab::kinematics::{AnalysisOptions, Chain};
use jaclab::render::stl_slices::StlReader;
use jaclab::robots::definition::RobotDefinition;
use jaclab::robots::files::{FileSet, FileSetBuilder, MAX_FILE_SET_BYTES};

/// A property check of one target.
pub type Check = fn(&[u8]);

/// Every target, by the name of its corpus folder.
pub const TARGETS: [(&str, Check); 8] = [
    ("urdf", urdf),
    ("zip", zip),
    ("mesh", mesh),
    ("fragment", fragment),
    ("set", set),
    ("numbers", numbers),
    ("definition", definition),
    ("lesson", lesson),
];

/// A chain that loaded works: finite spatial, body and geometric Jacobians and a finite
/// analysis at its zero pose.
pub fn check_chain(chain: &Chain) {
    let q = vec![0.0; chain.dof_count()];
    for j in [chain.spatial_jacobian(&q), chain.body_jacobian(&q), chain.geometric_jacobian(&q)] {
        let j = j.expect("a loaded chain has its Jacobians at q = 0");
        assert!(j.iter().all(|x| x.is_finite()), "{}: a Jacobian at q = 0 is not finite", chain.name());
    }
    let analysis = chain.analyze(&q, &AnalysisOptions::default()).expect("a loaded chain can be analysed at q = 0");
    assert!(analysis.singular_values.iter().all(|s| s.is_finite() && *s >= 0.0));
}

/// URDF text: parsed alone, as a chain, and as an upload with its visuals.
pub fn urdf(data: &[u8]) {
    let _ = jaclab::robots::urdf::parse_bytes(data, Path::new("fuzz.urdf"));
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(chain) = jaclab::robots::urdf::chain_from_str(text, Path::new("fuzz.urdf"), None, None)
    {
        check_chain(&chain);
    }
    let mut files = FileSet::new("fuzz");
    if files.add("robot.urdf", data.to_vec()).is_ok()
        && let Ok(robot) = jaclab::robots::urdf::load_robot_from_files(Arc::new(files), None, None)
    {
        check_chain(&robot.chain);
    }
}

/// `.zip` bytes: unpacked within the budget into normalised paths inside the zip's folder,
/// and any URDF in it loads or is refused.
pub fn zip(data: &[u8]) {
    let mut files = FileSet::new("fuzz.zip");
    let added = files.add("upload/fuzz.zip", data.to_vec());
    // Taken in an entry at a time (as the web page takes an upload in over frames): the same
    // files, or the same refusal.
    let mut builder = FileSetBuilder::new("fuzz.zip");
    builder.push("upload/fuzz.zip", data.to_vec());
    let stepped = loop {
        match builder.step(1) {
            Ok(true) => break Ok(builder.finish()),
            Ok(false) => {}
            Err(e) => break Err(e),
        }
    };
    match (&added, stepped) {
        (Ok(()), Ok(set)) => {
            assert!(set.paths().eq(files.paths()), "stepped and whole unpacking differ");
            assert!(set.paths().all(|p| set.get(p) == files.get(p)), "stepped and whole bytes differ");
        }
        (Err(a), Err(b)) => assert_eq!(a, &b),
        (a, b) => panic!("whole {a:?}, stepped {:?}", b.map(|s| s.len())),
    }
    if added.is_err() {
        return;
    }
    let mut total = 0u64;
    for path in files.paths() {
        assert!(path.starts_with("upload/") && !path.split('/').any(|p| p == ".." || p.is_empty()), "{path}");
        total += files.get(path).map_or(0, |b| b.len() as u64);
    }
    assert!(total <= MAX_FILE_SET_BYTES);
    if let Ok(robot) = jaclab::robots::urdf::load_robot_from_files(Arc::new(files), None, None) {
        check_chain(&robot.chain);
    }
}

/// Mesh bytes (the first byte picks STL, COLLADA or OBJ): a mesh that loads has whole
/// triangles, indices inside its vertices and finite vertices.
pub fn mesh(data: &[u8]) {
    let Some((&kind, bytes)) = data.split_first() else { return };
    let path = ["m.stl", "m.dae", "m.obj"][usize::from(kind) % 3];
    let mut files = FileSet::new("fuzz");
    if files.add(path, bytes.to_vec()).is_err() {
        return;
    }
    let source = jaclab::robots::visual::MeshSource::Memory { files: Arc::new(files), path: path.to_owned() };
    let whole = jaclab::render::mesh::MeshData::load_source(&source);
    // A binary STL read in slices (as the app reads big ones) is the same mesh, or the same
    // refusal.
    if path == "m.stl"
        && let Ok(Some(mut reader)) = StlReader::start(Path::new(path), bytes.to_vec(), 1)
    {
        while !reader.step(7) {}
        match (reader.finish(), &whole) {
            (Ok(sliced), Ok(whole)) => assert_eq!(&sliced, whole, "sliced and whole reads differ"),
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
            (sliced, whole) => panic!("sliced {sliced:?}, whole {whole:?}"),
        }
    }
    // A COLLADA file read a few numbers a step (as the app reads big ones) gives the same
    // triangles, or the same refusal, as read whole.
    if path == "m.dae" {
        let max = jaclab::render::mesh::MAX_MESH_TRIANGLES;
        let sliced = jaclab::render::collada::ColladaReader::start(bytes, max).and_then(|mut reader| {
            while !reader.step(7)? {}
            reader.finish()
        });
        assert_eq!(sliced, jaclab::render::collada::read(bytes, max), "sliced and whole reads differ");
    }
    if let Ok(mesh) = whole {
        assert_eq!(mesh.indices.len() % 3, 0);
        assert!(mesh.indices.len() / 3 <= jaclab::render::mesh::MAX_MESH_TRIANGLES);
        assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
        assert!(mesh.vertices.iter().all(|v| v.position.iter().chain(&v.normal).all(|x| x.is_finite())));
    }
}

/// The app after `apply_hash`: as many finite joint values as joints, `state()` is JSON, and the
/// fragment it writes restores the same state in a fresh app.
pub fn fragment(data: &[u8]) {
    let Ok(hash) = std::str::from_utf8(data) else { return };
    let mut app = JaclabApp::headless().unwrap();
    app.apply_hash(hash);
    consistent(&app);
    let written = app.hash();
    let mut again = JaclabApp::headless().unwrap();
    again.apply_hash(&written);
    assert_eq!(again.state(), app.state(), "{written}");
    assert_eq!(again.hash(), written);
}

/// `window.jaclab.set(…)` with anything: refused or applied, the app stays consistent.
pub fn set(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let mut app = JaclabApp::headless().unwrap();
    let before = app.state().clone();
    if app.set_json(text).is_err() {
        assert_eq!(app.state(), &before, "a refused set() changed the state");
    }
    consistent(&app);
}

fn consistent(app: &JaclabApp) {
    let q = &app.state().q;
    assert_eq!(q.len(), app.robot().chain.dof_count());
    assert!(q.iter().all(|x| x.is_finite()), "{q:?}");
    let state: serde_json::Value = serde_json::from_str(&app.state_json()).expect("state() is JSON");
    assert!(state.is_object());
    let _ = app.jacobian();
    let _ = app.analysis();
}

/// Numbers as people type them: a typed error, or a number that prints and reads back.
pub fn numbers(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(value) = jaclab::units::parse_number("value", text)
        && value.is_finite()
    {
        assert_eq!(jaclab::units::parse_number("value", &format!("{value:?}")).ok(), Some(value));
    }
    let _ = jaclab::cli::parse_params(&[text.to_owned()]);
    let _ = jaclab::cli::parse_vector("--q", text, None);
}

/// Robot definitions (JSON, the link's compact text, a pasted Lynch–Park screw list): a chain
/// that builds works, and a definition goes through a link and back.
pub fn definition(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(definition) = RobotDefinition::from_json(text) {
        if let Ok(chain) = definition.chain() {
            check_chain(&chain);
        }
        let compact = definition.to_compact();
        assert!(RobotDefinition::from_compact(&compact).is_ok(), "{compact}");
    }
    if let Ok(chain) = RobotDefinition::from_compact(text).and_then(|d| d.chain()) {
        check_chain(&chain);
    }
    if let Ok(poe) = jaclab::robots::lynch_park::parse_pasted(text, "pasted")
        && let Ok(chain) = RobotDefinition::Poe(poe).chain()
    {
        check_chain(&chain);
    }
}

/// Lesson files: a lesson that parses resolves every step to a chain that works.
pub fn lesson(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(lesson) = jaclab::lesson::Lesson::parse("fuzz", text) {
        for number in 1..=lesson.steps.len() {
            let step = lesson.resolve(number).expect("a parsed lesson resolves every step");
            if let Ok(chain) = step.chain() {
                check_chain(&chain);
            }
        }
        // What the editor writes (and a #lessondata= link carries) reads back the same.
        let written = lesson.to_json();
        let again = jaclab::lesson::Lesson::parse("fuzz", &written).expect("a lesson written reads back");
        assert_eq!(again.steps, lesson.steps, "a lesson written reads back to the same steps");
        let link = jaclab::lesson::share::encode(&written);
        assert_eq!(jaclab::lesson::share::decode(&link).as_deref(), Ok(written.as_str()));
    }
    let _ = jaclab::lesson::markdown::parse(text);
}
