//! The orbit camera: yaw and pitch about a target point, at a distance; z is up. Matrices are
//! `f64` and use wgpu's clip space (depth 0..1, right-handed view looking down −z).

use nalgebra::{Matrix4, Point3, Vector3};

/// An orbit camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// Rotation about world z of the eye around the target (radians, 0 = eye on +x).
    pub yaw: f64,
    /// Elevation of the eye above the target's horizontal plane (radians).
    pub pitch: f64,
    /// Eye-to-target distance (metres).
    pub distance: f64,
    /// The point looked at.
    pub target: Point3<f64>,
    /// Vertical field of view (radians).
    pub fov_y: f64,
}

/// Default yaw: looking from the front-right (+x, −y) quadrant.
pub const DEFAULT_YAW: f64 = -50.0 * std::f64::consts::PI / 180.0;
/// Default pitch: slightly from above.
pub const DEFAULT_PITCH: f64 = 22.0 * std::f64::consts::PI / 180.0;
const FOV_Y: f64 = 40.0 * std::f64::consts::PI / 180.0;

impl OrbitCamera {
    /// A camera at `yaw`, `pitch` that frames the box `[min, max]` in an image of `aspect`
    /// (width / height): the closest distance at which all eight corners are inside the view,
    /// plus a 6 % margin.
    pub fn framing(min: &Point3<f64>, max: &Point3<f64>, aspect: f64, yaw: f64, pitch: f64) -> Self {
        let target = nalgebra::center(min, max);
        let mut camera = Self { yaw, pitch, distance: 1.0, target, fov_y: FOV_Y };
        let forward = (camera.eye() - target).normalize(); // towards the eye
        let right = Vector3::z().cross(&forward).try_normalize(1e-12).unwrap_or_else(Vector3::x);
        let up = forward.cross(&right);
        let tan_y = (FOV_Y / 2.0).tan() / 1.06;
        let tan_x = tan_y * aspect;
        let mut distance: f64 = 1e-3;
        for i in 0..8 {
            let corner = Point3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            );
            let d = corner - target;
            let (x, y, z) = (d.dot(&right), d.dot(&up), d.dot(&forward));
            distance = distance.max(z + x.abs() / tan_x).max(z + y.abs() / tan_y);
        }
        camera.distance = distance;
        camera
    }

    /// The eye position.
    pub fn eye(&self) -> Point3<f64> {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + Vector3::new(cp * cy, cp * sy, sp) * self.distance
    }

    /// `view_from_world`.
    pub fn view_from_world(&self) -> Matrix4<f64> {
        Matrix4::look_at_rh(&self.eye(), &self.target, &Vector3::z())
    }

    /// `clip_from_view` for `aspect` (width / height), depth mapped to 0..1.
    pub fn clip_from_view(&self, aspect: f64) -> Matrix4<f64> {
        let near = (self.distance * 0.01).max(1e-4);
        let far = self.distance * 10.0 + 10.0;
        let f = 1.0 / (self.fov_y / 2.0).tan();
        #[rustfmt::skip]
        let m = Matrix4::new(
            f / aspect, 0.0, 0.0, 0.0,
            0.0, f, 0.0, 0.0,
            0.0, 0.0, far / (near - far), near * far / (near - far),
            0.0, 0.0, -1.0, 0.0,
        );
        m
    }

    /// `clip_from_world`.
    pub fn clip_from_world(&self, aspect: f64) -> Matrix4<f64> {
        self.clip_from_view(aspect) * self.view_from_world()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framing_keeps_every_corner_inside_the_image() {
        let (min, max) = (Point3::new(-0.2, -0.5, 0.0), Point3::new(0.9, 0.4, 1.3));
        for aspect in [4.0 / 3.0, 0.6, 2.0] {
            for (yaw, pitch) in [(DEFAULT_YAW, DEFAULT_PITCH), (1.0, -0.3), (3.0, 1.2)] {
                let camera = OrbitCamera::framing(&min, &max, aspect, yaw, pitch);
                let m = camera.clip_from_world(aspect);
                for i in 0..8 {
                    let p = Point3::new(
                        if i & 1 == 0 { min.x } else { max.x },
                        if i & 2 == 0 { min.y } else { max.y },
                        if i & 4 == 0 { min.z } else { max.z },
                    );
                    let clip = m * p.to_homogeneous();
                    let ndc = clip.xyz() / clip.w;
                    assert!(clip.w > 0.0 && ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0, "{aspect} {yaw}: {ndc}");
                    assert!((0.0..=1.0).contains(&ndc.z), "depth {ndc}");
                }
            }
        }
    }

    #[test]
    fn target_projects_to_the_centre() {
        let camera = OrbitCamera::framing(&Point3::new(0.0, 0.0, 0.0), &Point3::new(1.0, 1.0, 1.0), 1.5, 0.3, 0.4);
        let clip = camera.clip_from_world(1.5) * camera.target.to_homogeneous();
        assert!((clip.x / clip.w).abs() < 1e-12 && (clip.y / clip.w).abs() < 1e-12);
    }
}
