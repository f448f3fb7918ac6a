//! Shared helpers of the integration tests: robots, reproducible random poses and
//! finite-difference Jacobians computed from forward kinematics alone.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

pub mod cli;
pub mod colour_vision;
pub mod screen;
pub mod snapshot;

use jaclab::kinematics::analytical::euler_angles;
use jaclab::kinematics::{Chain, EulerConvention, Jacobian, Transform};
use jaclab::robots::builtin::{self, BUILTINS};
use nalgebra::{Matrix3, Matrix4, Vector3};
use std::path::{Path, PathBuf};

/// A built-in robot with default parameters.
pub fn robot(name: &str) -> Chain {
    builtin::find(name).unwrap().chain(&[]).unwrap()
}

/// Every built-in robot with default parameters.
pub fn all_robots() -> Vec<Chain> {
    BUILTINS.iter().map(|r| r.chain(&[]).unwrap()).collect()
}

/// A small deterministic generator (SplitMix64) so failures reproduce.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// A configuration inside the joint limits (or ±π without limits).
    pub fn pose(&mut self, chain: &Chain) -> Vec<f64> {
        chain
            .dofs()
            .iter()
            .map(|d| match d.limits {
                Some(l) => self.uniform(l.lower.max(-3.0), l.upper.min(3.0)),
                None => self.uniform(-3.0, 3.0),
            })
            .collect()
    }
}

const H: f64 = 1e-6;

fn h(chain: &Chain, q: &[f64]) -> Matrix4<f64> {
    chain.base_from_tool(q).unwrap().to_homogeneous()
}

fn rotation(m: &Matrix4<f64>) -> Matrix3<f64> {
    m.fixed_view::<3, 3>(0, 0).into_owned()
}

fn translation(m: &Matrix4<f64>) -> Vector3<f64> {
    m.fixed_view::<3, 1>(0, 3).into_owned()
}

fn vee(s: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(s[(2, 1)] - s[(1, 2)], s[(0, 2)] - s[(2, 0)], s[(1, 0)] - s[(0, 1)]) / 2.0
}

/// Central difference of `base_from_tool` along joint `k`: (g, ġ).
fn derivative(chain: &Chain, q: &[f64], k: usize) -> (Matrix4<f64>, Matrix4<f64>) {
    let mut plus = q.to_vec();
    let mut minus = q.to_vec();
    plus[k] += H;
    minus[k] -= H;
    (h(chain, q), (h(chain, &plus) - h(chain, &minus)) / (2.0 * H))
}

/// What to differentiate.
#[derive(Clone, Copy, Debug)]
pub enum Numeric {
    /// ġ g⁻¹ → [v; ω]
    Spatial,
    /// g⁻¹ ġ → [v; ω]
    Body,
    /// [d/dt (p + R point); ω] in base axes, or rotated into tool axes.
    Geometric { point: Vector3<f64>, tool_axes: bool },
    /// [d/dt (p + R point); d/dt α(R)]
    Analytical { point: Vector3<f64>, convention: EulerConvention },
}

/// The Jacobian by finite differences of forward kinematics only.
pub fn numeric_jacobian(chain: &Chain, q: &[f64], what: Numeric) -> Jacobian {
    let mut j = Jacobian::zeros(chain.dof_count());
    for k in 0..chain.dof_count() {
        let (g, gd) = derivative(chain, q, k);
        let g_inv = g.try_inverse().unwrap();
        let column: [f64; 6] = match what {
            Numeric::Spatial => {
                let m = gd * g_inv;
                let w = vee(&rotation(&m));
                let v = translation(&m);
                [v.x, v.y, v.z, w.x, w.y, w.z]
            }
            Numeric::Body => {
                let m = g_inv * gd;
                let w = vee(&rotation(&m));
                let v = translation(&m);
                [v.x, v.y, v.z, w.x, w.y, w.z]
            }
            Numeric::Geometric { point, tool_axes } => {
                let r = rotation(&g);
                let mut v = translation(&gd) + rotation(&gd) * point;
                let mut w = vee(&(rotation(&gd) * r.transpose()));
                if tool_axes {
                    v = r.transpose() * v;
                    w = r.transpose() * w;
                }
                [v.x, v.y, v.z, w.x, w.y, w.z]
            }
            Numeric::Analytical { point, convention } => {
                let v = translation(&gd) + rotation(&gd) * point;
                let mut plus = q.to_vec();
                let mut minus = q.to_vec();
                plus[k] += H;
                minus[k] -= H;
                let ap = euler_angles(&rotation(&h(chain, &plus)), convention);
                let am = euler_angles(&rotation(&h(chain, &minus)), convention);
                let wrap = |d: f64| d.sin().atan2(d.cos());
                let a = (ap - am).map(wrap) / (2.0 * H);
                [v.x, v.y, v.z, a.x, a.y, a.z]
            }
        };
        j.set_column(k, &nalgebra::Vector6::from_row_slice(&column));
    }
    j
}

/// Largest absolute difference of two matrices of the same shape.
pub fn max_diff(a: &Jacobian, b: &Jacobian) -> f64 {
    (a - b).abs().max()
}

/// The 4×4 of a transform.
pub fn homogeneous(t: &Transform) -> Matrix4<f64> {
    t.to_homogeneous()
}

/// The unpacked descriptions (`JACLAB_DESCRIPTIONS`, or where the fetch script puts them).
pub fn descriptions() -> PathBuf {
    let dir = std::env::var_os("JACLAB_DESCRIPTIONS")
        .map_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target/robot-descriptions/robots"), PathBuf::from);
    assert!(
        dir.join("ur_description/urdf/ur5_robot.urdf").is_file(),
        "the real robot descriptions are not installed in {}: run `bash tests/fetch-descriptions.sh` \
         (`.ci/test` does) or set JACLAB_DESCRIPTIONS",
        dir.display()
    );
    dir
}

pub fn urdfs(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "urdf") {
                found.push(path);
            }
        }
    }
    found.sort();
    found
}
