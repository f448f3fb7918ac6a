//! `analyze_into` allocates nothing after the first pose of a batch unless a pattern is found
//! (issue 13: "no allocation in the hot path"), counted by allocation-counter's global
//! allocator.

use jaclab::kinematics::{AnalysisOptions, SingularityAnalysis};
use jaclab::robots::builtin;

/// The allocations `run` makes on this thread (allocation-counter's global allocator).
fn allocations(run: impl FnOnce()) -> u64 {
    allocation_counter::measure(run).count_total
}

#[test]
fn analyze_into_allocates_only_for_found_patterns() {
    let options = AnalysisOptions::default();
    let cases: [(&str, &[f64]); 3] = [
        ("ur5", &[0.3, -1.1, 1.4, -0.6, 1.2, 0.4]),
        ("panda", &[0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.6]),
        ("scara", &[0.4, -0.7, 0.1, 0.2]),
    ];
    for (name, q) in cases {
        let Some(Ok(chain)) = builtin::find(name).map(|r| r.chain(&[])) else { panic!("{name} loads") };
        let mut out = SingularityAnalysis::empty();
        let first = chain.analyze_into(q, &options, &mut out);
        assert!(first.is_ok(), "{name}: {first:?}");
        let mut shifted = q.to_vec();
        let count = allocations(|| {
            for i in 0..100 {
                shifted[i % q.len()] += 1e-3;
                let result = chain.analyze_into(&shifted, &options, &mut out);
                assert!(result.is_ok());
            }
        });
        let patterns = out.patterns.len();
        assert_eq!(patterns, 0, "{name}: a pose without patterns ({:?})", out.patterns);
        assert_eq!(count, 0, "{name}: {count} allocations in 100 analyses");
    }
    // A found pattern is one vector of joint indices each, with the set that orders them and
    // the result's vector (the UR5 stretched out: its three parallel axes in one plane).
    let Some(Ok(ur5)) = builtin::find("ur5").map(|r| r.chain(&[])) else { panic!("ur5 loads") };
    let mut out = SingularityAnalysis::empty();
    let q = [0.3, -1.1, 0.0, -0.6, 1.2, 0.4];
    assert!(ur5.analyze_into(&q, &options, &mut out).is_ok());
    let patterns = out.patterns.len() as u64;
    let count = allocations(|| assert!(ur5.analyze_into(&q, &options, &mut out).is_ok()));
    assert!(patterns > 0, "{:?}", out.patterns);
    assert!(count <= patterns + 2, "{count} allocations for {patterns} patterns");
}
