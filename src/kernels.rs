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

/// Calls `call` untimed for `budget_ms` of `now()` (milliseconds).
fn warm_up(now: &dyn Fn() -> f64, budget_ms: f64, call: &mut dyn FnMut()) {
    let start = now();
    let mut calls = 0u64;
    while now() - start < budget_ms && calls < 1 << 30 {
        for _ in 0..64 {
            call();
        }
        calls += 64;
    }
}

/// Times `call`: batches doubled until one takes `budget_ms` of `now()` (milliseconds), then two
/// more batches of that size; the fastest of the three, in nanoseconds per call, and the batch.
fn time(now: &dyn Fn() -> f64, budget_ms: f64, call: &mut dyn FnMut()) -> (f64, u64) {
    let mut timed = |batch: u64| {
        let start = now();
        for _ in 0..batch {
            call();
        }
        now() - start
    };
    let mut batch = 256u64;
    let mut elapsed = timed(batch);
    while elapsed < budget_ms && batch < 1 << 30 {
        batch *= 2;
        elapsed = timed(batch);
    }
    let fastest = (0..2).map(|_| timed(batch)).fold(elapsed, f64::min);
    (fastest * 1e6 / batch as f64, batch)
}

// The kernels, each a function of its own, called many times: V8 puts a wasm function's
// optimised code in place for its next call, so a kernel inlined into the timing loop (one long
// call for the whole measurement) could be timed in baseline code throughout.

#[inline(never)]
fn jacobian(chain: &Chain, q: &[f64], out: &mut Jacobian) {
    let _ = black_box(chain.spatial_jacobian_into(q, out));
}

#[inline(never)]
fn forward(chain: &Chain, q: &[f64]) {
    let _ = black_box(chain.base_from_tool(q));
}

#[inline(never)]
fn analyze(chain: &Chain, q: &[f64], options: &AnalysisOptions, out: &mut SingularityAnalysis) {
    let _ = black_box(chain.analyze_into(q, options, out));
}

/// A kernel: its criterion id and one call.
type Kernel<'a> = (&'static str, Box<dyn FnMut() + 'a>);

fn robot(name: &str) -> Option<Chain> {
    builtin::find(name).and_then(|r| r.chain(&[]).ok())
}

/// Times every kernel for about `budget_ms` each with the clock `now` (milliseconds).
///
/// Every kernel is first called untimed for `budget_ms`, all of them before any is timed, so that
/// in the browser each runs in V8's optimised code (a wasm function starts in the baseline
/// compiler and is recompiled in the background once it is hot). Each figure is the fastest of
/// three batches: this VM has phases, seconds long, in which everything runs about 1.6× slower
/// (native criterion runs of `jacobian/spatial/ur5` too: 148–157 ns, and 234–239 ns in 3 of 12),
/// and one slow batch should not decide the figure.
pub fn time_kernels(now: &dyn Fn() -> f64, budget_ms: f64) -> Vec<KernelTiming> {
    let (Some(ur5), Some(panda)) = (robot("ur5"), robot("panda")) else { return Vec::new() };
    let options = AnalysisOptions::default();
    let mut j6 = Jacobian::zeros(6);
    let mut j7 = Jacobian::zeros(7);
    let mut analysis_ur5 = SingularityAnalysis::empty();
    let mut analysis_panda = SingularityAnalysis::empty();
    let mut kernels: [Kernel<'_>; 5] = [
        (
            "jacobian/spatial/ur5",
            Box::new(|| {
                jacobian(&ur5, black_box(&UR5_Q), &mut j6);
            }),
        ),
        (
            "jacobian/spatial/panda",
            Box::new(|| {
                jacobian(&panda, black_box(&PANDA_Q), &mut j7);
            }),
        ),
        (
            "forward/ur5",
            Box::new(|| {
                forward(&ur5, black_box(&UR5_Q));
            }),
        ),
        (
            "analyze/ur5",
            Box::new(|| {
                analyze(&ur5, black_box(&UR5_Q), &options, &mut analysis_ur5);
            }),
        ),
        (
            "analyze/panda",
            Box::new(|| {
                analyze(&panda, black_box(&PANDA_Q), &options, &mut analysis_panda);
            }),
        ),
    ];
    for (_, call) in &mut kernels {
        warm_up(now, budget_ms, call.as_mut());
    }
    kernels
        .iter_mut()
        .map(|(id, call)| {
            let (ns_per_call, calls) = time(now, budget_ms, call.as_mut());
            KernelTiming { id, ns_per_call, calls }
        })
        .collect()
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
