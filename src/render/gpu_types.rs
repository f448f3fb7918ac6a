//! The structs the GPU reads, `#[repr(C)]` + bytemuck, mirroring the WGSL in `shaders/` field for
//! field, and the one place where `f64` kinematics becomes `f32` GPU data.

use bytemuck::{Pod, Zeroable};
use nalgebra::{Matrix3, Matrix4, Point3, Vector3};

/// `Globals` in `shaders/globals.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Globals {
    /// `clip_from_world`, column-major.
    pub clip_from_world: [[f32; 4]; 4],
    /// Camera position (xyz); w = 1 asks the shaders to sRGB-encode their output (non-sRGB target).
    pub camera_position: [f32; 4],
    /// Unit direction towards the key light (xyz); w: ambient level.
    pub light_direction: [f32; 4],
}

/// A mesh vertex: `VertexIn` locations 0–1 in `shaders/mesh.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    /// Position in model coordinates.
    pub position: [f32; 3],
    /// Unit normal in model coordinates.
    pub normal: [f32; 3],
}

/// One instance of a mesh: `VertexIn` locations 2–10 in `shaders/mesh.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MeshInstance {
    /// `world_from_model`, columns.
    pub world_from_model: [[f32; 4]; 4],
    /// Inverse transpose of the linear part, columns (w unused).
    pub normal_from_model: [[f32; 4]; 3],
    /// Linear RGBA; alpha < 1 is drawn by the translucent pipeline.
    pub color: [f32; 4],
    /// Added emission (rgb), for highlights; w unused.
    pub glow: [f32; 4],
}

/// A line vertex: `LineIn` in `shaders/lines.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LineVertex {
    /// Position in world coordinates.
    pub position: [f32; 3],
    /// Linear RGBA.
    pub color: [f32; 4],
}

fn mat4(m: &Matrix4<f64>) -> [[f32; 4]; 4] {
    let mut out = [[0.0f32; 4]; 4];
    for (c, column) in out.iter_mut().enumerate() {
        for (r, value) in column.iter_mut().enumerate() {
            *value = m[(r, c)] as f32;
        }
    }
    out
}

impl Globals {
    /// From the camera's `f64` matrices; `encode_gamma` when the target is not sRGB.
    pub fn new(
        clip_from_world: &Matrix4<f64>,
        camera_position: &Point3<f64>,
        key_light: &Vector3<f64>,
        ambient: f64,
        encode_gamma: bool,
    ) -> Self {
        let l = key_light.normalize();
        let w = if encode_gamma { 1.0 } else { 0.0 };
        Self {
            clip_from_world: mat4(clip_from_world),
            camera_position: [camera_position.x as f32, camera_position.y as f32, camera_position.z as f32, w],
            light_direction: [l.x as f32, l.y as f32, l.z as f32, ambient as f32],
        }
    }
}

impl MeshInstance {
    /// From an `f64` `world_from_model` (any invertible affine map) and colours.
    pub fn new(world_from_model: &Matrix4<f64>, color: [f32; 4], glow: [f32; 3]) -> Self {
        let linear: Matrix3<f64> = world_from_model.fixed_view::<3, 3>(0, 0).into_owned();
        // Degenerate (flattened) scales keep a finite normal matrix: invert what can be inverted.
        let normal = linear.try_inverse().map(|m| m.transpose()).unwrap_or_else(|| {
            let svd = linear.svd(true, true);
            match (svd.u, svd.v_t) {
                (Some(u), Some(v_t)) => u * v_t,
                _ => Matrix3::identity(),
            }
        });
        let mut normal_from_model = [[0.0f32; 4]; 3];
        for (c, column) in normal_from_model.iter_mut().enumerate() {
            for r in 0..3 {
                column[r] = normal[(r, c)] as f32;
            }
        }
        Self {
            world_from_model: mat4(world_from_model),
            normal_from_model,
            color,
            glow: [glow[0], glow[1], glow[2], 0.0],
        }
    }
}

impl LineVertex {
    /// From an `f64` world position.
    pub fn new(position: &Point3<f64>, color: [f32; 4]) -> Self {
        Self { position: [position.x as f32, position.y as f32, position.z as f32], color }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_match_the_wgsl_layouts() {
        // mat4x4 + 2 vec4 (uniform layout, 16-byte aligned).
        assert_eq!(std::mem::size_of::<Globals>(), 64 + 16 + 16);
        assert_eq!(std::mem::size_of::<MeshVertex>(), 24);
        assert_eq!(std::mem::size_of::<MeshInstance>(), 4 * (16 + 12 + 4 + 4));
        assert_eq!(std::mem::size_of::<LineVertex>(), 28);
    }

    #[test]
    fn flattened_instances_have_finite_normals() {
        let flat = Matrix4::new_nonuniform_scaling(&Vector3::new(1.0, 0.5, 0.0));
        let i = MeshInstance::new(&flat, [1.0; 4], [0.0; 3]);
        assert!(i.normal_from_model.iter().flatten().all(|x| x.is_finite()));
    }
}
