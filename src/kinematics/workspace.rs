//! The workspace cloud: tool positions of joint values sampled uniformly within the joint
//! ranges ([`super::joint_map::default_range`]), each with a dexterity measure, to see where in
//! space the arm is dexterous. Reproducible from its seed.

use nalgebra::Vector3;

use super::chain::Chain;
use super::dexterity::{Measure, TaskEvaluator};
use super::joint_map::default_range;
use super::sampling::Xorshift64;
use super::singularity::RowSet;
use super::{DEFAULT_RANK_TOLERANCE, KinematicsError};

/// The most samples one cloud takes (each keeps its joint values; the CLI writes them all).
pub const MAX_SAMPLES: usize = 1_000_000;

/// What to sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudSpec {
    /// Number of samples.
    pub samples: usize,
    /// The generator's seed.
    pub seed: u64,
    /// The measure at each sample.
    pub measure: Measure,
    /// Rows of the geometric Jacobian.
    pub rows: RowSet,
    /// Rank tolerance (the condition number is infinite where `σ_min ≤ tolerance`).
    pub tolerance: f64,
}

impl Default for CloudSpec {
    fn default() -> Self {
        Self {
            samples: 10_000,
            seed: 1,
            measure: Measure::Manipulability,
            rows: RowSet::All,
            tolerance: DEFAULT_RANK_TOLERANCE,
        }
    }
}

/// One sample of the cloud.
#[derive(Debug, Clone, PartialEq)]
pub struct CloudPoint {
    /// The joint values.
    pub q: Vec<f64>,
    /// The tool origin in the base frame (m).
    pub position: Vector3<f64>,
    /// The measure there.
    pub value: f64,
}

impl Chain {
    /// `spec.samples` tool positions with their measure.
    ///
    /// ```
    /// use jaclab::kinematics::workspace::CloudSpec;
    /// use jaclab::robots::builtin;
    /// let arm = builtin::planar2r(1.0, 1.0).unwrap();
    /// let cloud = arm.workspace_cloud(&CloudSpec { samples: 100, ..Default::default() }).unwrap();
    /// assert!(cloud.iter().all(|p| p.position.norm() <= 2.0 + 1e-12));
    /// ```
    pub fn workspace_cloud(&self, spec: &CloudSpec) -> Result<Vec<CloudPoint>, KinematicsError> {
        if spec.samples == 0 || spec.samples > MAX_SAMPLES {
            return Err(KinematicsError::BadCount { what: "samples", value: spec.samples, max: MAX_SAMPLES });
        }
        if !(spec.tolerance.is_finite() && spec.tolerance > 0.0) {
            return Err(KinematicsError::BadTolerance { what: "the rank tolerance", value: spec.tolerance });
        }
        let ranges: Vec<(f64, f64)> = self.dofs().iter().map(default_range).collect();
        let mut rng = Xorshift64::seeded(spec.seed);
        let start: Vec<f64> = ranges.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect();
        let mut evaluator = TaskEvaluator::new(self, spec.rows, &start)?;
        let mut points = Vec::with_capacity(spec.samples);
        for _ in 0..spec.samples {
            let q: Vec<f64> = ranges.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
            evaluator.set_all(&q);
            let (value, _) = evaluator.measure(spec.measure, spec.tolerance)?;
            let position = evaluator.tool_position();
            points.push(CloudPoint { q, position, value });
        }
        Ok(points)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::AnalysisOptions;
    use crate::robots::builtin;

    #[test]
    fn samples_are_in_range_reproducible_and_exact() {
        let Some(Ok(ur5)) = builtin::find("ur5").map(|r| r.chain(&[])) else { panic!() };
        let spec = CloudSpec { samples: 50, seed: 9, ..Default::default() };
        let Ok(cloud) = ur5.workspace_cloud(&spec) else { panic!() };
        let Ok(again) = ur5.workspace_cloud(&spec) else { panic!() };
        assert_eq!(cloud, again);
        let Ok(other) = ur5.workspace_cloud(&CloudSpec { seed: 10, ..spec }) else { panic!() };
        assert_ne!(cloud[0].q, other[0].q);
        for p in &cloud {
            assert!(p.q.iter().all(|x| x.abs() <= 2.0 * std::f64::consts::PI));
            let Ok(tool) = ur5.base_from_tool(&p.q) else { panic!() };
            assert!((tool.translation.vector - p.position).norm() < 1e-14);
            let Ok(a) = ur5.analyze(&p.q, &AnalysisOptions::default()) else { panic!() };
            assert!((a.manipulability - p.value).abs() < 1e-12);
        }
        assert!(ur5.workspace_cloud(&CloudSpec { samples: 0, ..spec }).is_err());
    }
}
