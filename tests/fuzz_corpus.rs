//! Replays the fuzzing corpus (`fuzz/corpus/TARGET/*`, minimised by `cargo fuzz cmin`) through
//! the same properties the fuzz targets check (`fuzz/checks.rs`), on stable, so CI catches a
//! regression of anything the fuzzer once found without running the fuzzer. A target without a
//! corpus is a failure.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failing test panics; that is its report

#[path = "../fuzz/checks.rs"]
mod checks;

/// Every input of one target's corpus through its check.
fn replay(target: &str) {
    let (_, check) = checks::TARGETS.iter().find(|(name, _)| *name == target).unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut inputs: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("no corpus for {target} in {}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .collect();
    inputs.sort();
    assert!(!inputs.is_empty(), "the {target} corpus is empty");
    for input in inputs {
        let data = std::fs::read(&input).unwrap();
        let outcome = std::panic::catch_unwind(|| check(&data));
        assert!(outcome.is_ok(), "{target}: {} breaks a property (see the panic above)", input.display());
    }
}

#[test]
fn every_target_has_a_test_here() {
    let here = ["urdf", "zip", "mesh", "fragment", "set", "numbers", "definition", "lesson"];
    for (target, _) in checks::TARGETS {
        assert!(here.contains(&target), "{target} has no replay test");
    }
}

macro_rules! replay_tests {
    ($($name:ident),*) => {$(
        #[test]
        fn $name() {
            replay(stringify!($name));
        }
    )*};
}

replay_tests!(urdf, zip, mesh, fragment, set, numbers, definition, lesson);
