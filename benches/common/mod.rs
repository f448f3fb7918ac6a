//! What the benchmarks share: the poses they time and the built-in chains.

use jaclab::kinematics::Chain;
use jaclab::robots::builtin;

/// A regular UR5 pose (rank 6, no pattern).
pub const UR5_Q: [f64; 6] = [0.3, -1.1, 1.4, -0.6, 1.2, 0.4];
/// A regular Panda pose.
pub const PANDA_Q: [f64; 7] = [0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.6];

/// The built-in robot `name` as a chain (a benchmark cannot go on without it).
pub fn chain(name: &str) -> Chain {
    match builtin::find(name).map(|r| r.chain(&[])) {
        Some(Ok(chain)) => chain,
        _ => panic!("built-in robot {name} must load"),
    }
}
