//! Jacobian Lab (`jaclab`): manipulator Jacobians, singularity analysis and resolved-rate
//! motion for serial robots from DH tables, product-of-exponentials screws and URDF files.
//!
//! - [`kinematics`]: the chain model, forward kinematics, every Jacobian, singularities (no GPU,
//!   no UI);
//! - [`robots`]: the built-in robots, DH tables and URDF loading;
//! - [`cli`]: the `jaclab` command line.
//!
//! Conventions: twists and Jacobian rows are `[v; ω]`, linear first; radians and metres;
//! transforms are named by frames, `point_in_base = base_from_tool * point_in_tool`.

pub mod app;
pub mod cli;
pub mod kinematics;
pub mod render;
pub mod robots;
