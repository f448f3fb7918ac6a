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
    /// (width / height), see [`OrbitCamera::framing_points`].
    pub fn framing(min: &Point3<f64>, max: &Point3<f64>, aspect: f64, yaw: f64, pitch: f64) -> Self {
        let corners: Vec<Point3<f64>> = (0..8)
            .map(|i| {
                Point3::new(
                    if i & 1 == 0 { min.x } else { max.x },
                    if i & 2 == 0 { min.y } else { max.y },
                    if i & 4 == 0 { min.z } else { max.z },
                )
            })
            .collect();
        Self::framing_points(&corners, aspect, yaw, pitch)
    }

    /// A camera at `yaw`, `pitch` at the closest distance that shows every point, with a 6 %
    /// margin, aimed so the points' silhouette is centred in the image.
    pub fn framing_points(points: &[Point3<f64>], aspect: f64, yaw: f64, pitch: f64) -> Self {
        let (mut min, mut max) = (Point3::<f64>::origin(), Point3::<f64>::origin());
        for (i, p) in points.iter().enumerate() {
            for k in 0..3 {
                min[k] = if i == 0 { p[k] } else { min[k].min(p[k]) };
                max[k] = if i == 0 { p[k] } else { max[k].max(p[k]) };
            }
        }
        let mut camera = Self { yaw, pitch, distance: 1.0, target: nalgebra::center(&min, &max), fov_y: FOV_Y };
        let forward = (camera.eye() - camera.target).normalize(); // towards the eye
        let right = Vector3::z().cross(&forward).try_normalize(1e-12).unwrap_or_else(Vector3::x);
        let up = forward.cross(&right);
        let tan_y = (FOV_Y / 2.0).tan() / 1.06;
        let tan_x = tan_y * aspect;
        // The closest distance at which every point is inside the view: a point at depth
        // `distance − z` needs |x| ≤ (distance − z) tan_x and |y| ≤ (distance − z) tan_y.
        let fit = |target: &Point3<f64>| {
            points.iter().fold(1e-3f64, |distance, p| {
                let d = p - target;
                let (x, y, z) = (d.dot(&right), d.dot(&up), d.dot(&forward));
                distance.max(z + x.abs() / tan_x).max(z + y.abs() / tan_y)
            })
        };
        // Fit the distance, re-aim at the centre of the projected silhouette, repeat.
        for _ in 0..3 {
            let distance = fit(&camera.target);
            let (mut lo_x, mut hi_x, mut lo_y, mut hi_y) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for p in points {
                let d = p - camera.target;
                let depth = distance - d.dot(&forward);
                let (sx, sy) = (d.dot(&right) / (depth * tan_x), d.dot(&up) / (depth * tan_y));
                lo_x = lo_x.min(sx);
                hi_x = hi_x.max(sx);
                lo_y = lo_y.min(sy);
                hi_y = hi_y.max(sy);
            }
            let shift =
                right * ((lo_x + hi_x) / 2.0 * distance * tan_x) + up * ((lo_y + hi_y) / 2.0 * distance * tan_y);
            camera.target += shift;
        }
        camera.distance = fit(&camera.target);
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
