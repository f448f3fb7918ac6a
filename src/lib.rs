//! Jacobian Lab (`jaclab`): manipulator Jacobians, singularity analysis and resolved-rate
//! motion for serial robots from DH tables, product-of-exponentials screws and URDF files.
//!
//! - [`kinematics`]: the chain model, forward kinematics, every Jacobian, singularities (no GPU,
//!   no UI);
//! - [`robots`]: the built-in robots, DH tables and URDF loading;
//! - [`render`]: the wgpu renderer (on screen and off screen), and the WebGL2 page's own;
//! - [`app`]: the egui app (native window and web page);
//! - [`lesson`]: lesson files (guided steps with checked questions) and their text format;
//! - [`report`]: tables, JSON, CSV and LaTeX of Jacobians and analyses;
//! - [`units`]: numbers as people type them (`pi/2`, `90deg`);
//! - [`cli`]: the `jaclab` command line (not in the web build).
//!
//! Conventions: twists and Jacobian rows are `[v; ω]`, linear first; radians and metres;
//! transforms are named by frames, `point_in_base = base_from_tool * point_in_tool`.

// On the web the two features are two bundles (web/build.sh): with both, eframe would take wgpu,
// whose only web backend is then WebGPU, and the WebGL2 path could never run.
#[cfg(all(target_arch = "wasm32", feature = "webgpu", feature = "webgl"))]
compile_error!(
    "the `webgpu` and `webgl` features are two separate web bundles: build the WebGL2 one with \
     `--no-default-features --features webgl` (web/build.sh builds both)"
);

pub mod app;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod kernels;
pub mod kinematics;
pub mod lesson;
pub mod render;
pub mod report;
pub mod robots;
pub mod units;
