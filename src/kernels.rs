//! The kinematics kernels timed outside criterion: in the browser by `window.jaclab.benchmark()`
//! (the same calls, at the same poses, as `benches/kinematics.rs` under the same ids), so the
//! WebAssembly build's speed can be put next to the native figures of `benches/README.md`.

use std::hint::black_box;

use crate::kinematics::{AnalysisOptions, Chain, Jacobian, SingularityAnalysis};
use crate::robots::builtin;

/// The UR5 pose of the benchmarks.
pub const UR5_Q: [f64; 6] = [0.3, -1.1, 1.4, -0.6, 1.2, 0.4];
/// The Panda pose of the benchmarks.
pub const PANDA_Q: [f64; 7] = [0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.6];

/// One kernel's time.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KernelTiming {
    /// The criterion id (`jacobian/spatial/ur5`, `analyze/panda`, …).
    pub id: &'static str,
    /// Mean time per call, nanoseconds.
    pub ns_per_call: f64,
    /// Calls timed.
    pub calls: u64,
}

/// Times `call` for at least `budget_ms` of `now()` (milliseconds), doubling the batch.
fn time(now: &dyn Fn() -> f64, budget_ms: f64, mut call: impl FnMut()) -> (f64, u64) {
    for _ in 0..100 {
        call();
    }
    let mut batch = 256u64;
    loop {
        let start = now();
        for _ in 0..batch {
            call();
        }
        let elapsed = now() - start;
        if elapsed >= budget_ms || batch >= 1 << 30 {
            return (elapsed * 1e6 / batch as f64, batch);
        }
        batch *= 2;
    }
}

fn robot(name: &str) -> Option<Chain> {
    builtin::find(name).and_then(|r| r.chain(&[]).ok())
}

/// Times every kernel for about `budget_ms` each with the clock `now` (milliseconds).
pub fn time_kernels(now: &dyn Fn() -> f64, budget_ms: f64) -> Vec<KernelTiming> {
    let (Some(ur5), Some(panda)) = (robot("ur5"), robot("panda")) else { return Vec::new() };
    let options = AnalysisOptions::default();
    let mut j6 = Jacobian::zeros(6);
    let mut j7 = Jacobian::zeros(7);
    let mut analysis = SingularityAnalysis::empty();
    let mut out = Vec::new();
    let mut record = |id: &'static str, (ns_per_call, calls): (f64, u64)| {
        out.push(KernelTiming { id, ns_per_call, calls });
    };
    record(
        "jacobian/spatial/ur5",
        time(now, budget_ms, || {
            let _ = black_box(ur5.spatial_jacobian_into(black_box(&UR5_Q), &mut j6));
        }),
    );
    record(
        "jacobian/spatial/panda",
        time(now, budget_ms, || {
            let _ = black_box(panda.spatial_jacobian_into(black_box(&PANDA_Q), &mut j7));
        }),
    );
    record(
        "forward/ur5",
        time(now, budget_ms, || {
            let _ = black_box(ur5.base_from_tool(black_box(&UR5_Q)));
        }),
    );
    record(
        "analyze/ur5",
        time(now, budget_ms, || {
            let _ = black_box(ur5.analyze_into(black_box(&UR5_Q), &options, &mut analysis));
        }),
    );
    record(
        "analyze/panda",
        time(now, budget_ms, || {
            let _ = black_box(panda.analyze_into(black_box(&PANDA_Q), &options, &mut analysis));
        }),
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kernel_is_timed() {
        let start = std::time::Instant::now();
        let now = move || start.elapsed().as_secs_f64() * 1e3;
        let timings = time_kernels(&now, 2.0);
        let ids: Vec<&str> = timings.iter().map(|t| t.id).collect();
        assert_eq!(
            ids,
            ["jacobian/spatial/ur5", "jacobian/spatial/panda", "forward/ur5", "analyze/ur5", "analyze/panda"]
        );
        for t in &timings {
            assert!(t.ns_per_call > 0.0 && t.ns_per_call.is_finite() && t.calls >= 256, "{t:?}");
        }
        // An analysis does more than a Jacobian (debug build or not).
        assert!(timings[3].ns_per_call > timings[0].ns_per_call);
    }
}
