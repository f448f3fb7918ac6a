//! Per-frame draw data built from the kinematic state: which unit mesh goes where, in what
//! colour. Pure CPU work in `f64`; the renderer converts to `f32` when uploading.
//!
//! Scale rules (all relative to the robot's size `s`, the largest distance between its base,
//! joint origins and tool):
//! - velocity ellipsoids: semi-axes `σᵢ · 0.25 s / σ₁` (the shape is exact, the largest semi-axis
//!   is a quarter of the robot), at least `0.002 s` thick so a flattened one shows as a disc;
//! - force ellipsoid: semi-axes `min(0.1 s · σ₁ / σᵢ, 0.5 s)` (its shortest axis is `0.1 s`;
//!   directions lost at a singularity are drawn capped at `0.5 s`);
//! - twist arrows: `v = J_v q̇` and `ω = J_ω q̇` at the tool, both scaled by `0.3 s / max(|v|, |ω|)`.

use nalgebra::{Matrix3, Matrix4, Point3, Rotation3, Translation3, Vector3};

use super::RenderError;
use super::mesh::MeshData;
pub use super::mesh_library::{MeshLibrary, MeshMiss};
// Re-exported: `Show` was declared here before show.rs held it.
pub use super::show::Show;
use super::teaching::{self, Shape};
use crate::kinematics::jacobian::{GeometricReference, JacobianKind};
use crate::kinematics::{Chain, JointKind, Transform};
use crate::robots::Robot;
use crate::robots::visual::{Attachment, Geometry};

/// Which unit mesh an item uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeshKey {
    /// Radius 1, z from 0 to 1.
    Cylinder,
    /// Base radius 1 at z = 0, apex at z = 1.
    Cone,
    /// Radius 1.
    Sphere,
    /// Side 1, centred.
    Cube,
    /// A file mesh, by index into the [`MeshLibrary`].
    File(usize),
}

/// One mesh instance to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawItem {
    /// The mesh.
    pub mesh: MeshKey,
    /// `world_from_model` (may scale, even flatten).
    pub world_from_model: Matrix4<f64>,
    /// Linear RGBA.
    pub color: [f32; 4],
    /// Added emission for highlights.
    pub glow: [f32; 3],
}

/// Everything that shapes the scene besides the robot and `q`.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneOptions {
    /// Overlays.
    pub show: Show,
    /// Joint rates for the twist arrows (length n).
    pub qdot: Option<Vec<f64>>,
    /// Physical joints to glow (e.g. those of a detected singularity pattern).
    pub highlight_joints: Vec<usize>,
    /// A Jacobian column whose joint axes and screw glow (the app's hover).
    pub highlight_column: Option<usize>,
    /// Rank tolerance for the ellipsoids (see `kinematics::ellipsoid`).
    pub rank_tolerance: f64,
    /// A resolved-rate target point (base frame), drawn as a ball joined to the tool origin.
    pub target: Option<Point3<f64>>,
    /// Construction mode: the kind built, its reference and the step drawn (1-based).
    pub construction: Option<(JacobianKind, GeometricReference, usize)>,
    /// The point attached to the tool (tool coordinates) of the `point-velocity` overlay.
    pub point_in_tool: Vector3<f64>,
    /// A task direction `[v; ω]` the arm cannot move in (a unit lost direction at a singular
    /// pose), drawn at the tool: `v` as a red arrow, `ω` as a purple one.
    pub lost_direction: Option<[f64; 6]>,
    /// The dots of the `workspace` overlay; computed from the defaults
    /// ([`super::cloud::DEFAULT_SAMPLES`], manipulability of all rows) when `None`.
    pub cloud: Option<std::sync::Arc<Vec<super::cloud::Dot>>>,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            show: Show { arm: true, axes: true, ..Show::default() },
            qdot: None,
            highlight_joints: Vec::new(),
            highlight_column: None,
            rank_tolerance: crate::kinematics::DEFAULT_RANK_TOLERANCE,
            target: None,
            construction: None,
            point_in_tool: Vector3::zeros(),
            lost_direction: None,
            cloud: None,
        }
    }
}

/// The draw data of one frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    /// Opaque items.
    pub opaque: Vec<DrawItem>,
    /// Translucent items (drawn after the opaque ones, without depth writes).
    pub translucent: Vec<DrawItem>,
    /// Line segments (pairs of points) with colours: the ground grid.
    pub lines: Vec<(Point3<f64>, Point3<f64>, [f32; 4])>,
    /// Bounds of the robot.
    pub bounds: (Point3<f64>, Point3<f64>),
    /// Corners of every drawn item's box, for tight camera framing.
    pub frame_points: Vec<Point3<f64>>,
    /// Mesh files that could not be found or read (drawn as primitives instead).
    pub missing_meshes: Vec<String>,
    /// Text tags at points of the scene (base frame), so that nothing is told by colour alone:
    /// the app paints them over the view, headless images stamp them ([`super::labels`]).
    pub labels: Vec<SceneLabel>,
}

impl Scene {
    /// This scene with each big file mesh's stand-in of fewer triangles in its place
    /// ([`MeshLibrary::simplified`]), for a moving view's reduced picture; `None` when no mesh
    /// drawn has one.
    pub fn simplified(&self, library: &MeshLibrary) -> Option<Scene> {
        let stand_in = |item: &DrawItem| match item.mesh {
            MeshKey::File(i) => library.simplified(i),
            _ => None,
        };
        if !self.opaque.iter().chain(&self.translucent).any(|item| stand_in(item).is_some()) {
            return None;
        }
        let mut scene = self.clone();
        for item in scene.opaque.iter_mut().chain(scene.translucent.iter_mut()) {
            if let Some(i) = stand_in(item) {
                item.mesh = MeshKey::File(i);
            }
        }
        Some(scene)
    }
}

/// What a [`SceneLabel`] names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LabelKind {
    /// A joint of a detected singularity pattern (its name, `q4` or `wrist_1`).
    PatternJoint,
    /// A joint of the lit (hovered or tapped) Jacobian column (`column 3`).
    LitJoint,
    /// The tip of a frame's axis (`x`, `y`, `z`); `from` is the axis' origin, so that a
    /// painter can leave out axes too short on screen to label.
    Axis {
        /// The frame's origin.
        from: Point3<f64>,
    },
}

/// A text tag at a point of the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneLabel {
    /// Where (base frame).
    pub at: Point3<f64>,
    /// The text.
    pub text: String,
    /// What it names.
    pub kind: LabelKind,
}

pub use super::teaching::srgb;

/// The linear velocity ellipsoid's sRGB colour and opacity (%). The three ellipsoids' colours
/// stay apart for protanopia, deuteranopia and tritanopia (tests/snapshots.rs simulates them).
pub const LINEAR_VELOCITY_COLOUR: [u8; 4] = [33, 150, 243, 35];
/// The angular velocity ellipsoid's sRGB colour and opacity (%).
pub const ANGULAR_VELOCITY_COLOUR: [u8; 4] = [230, 159, 0, 35];
/// The force ellipsoid's sRGB colour and opacity (%).
pub const FORCE_COLOUR: [u8; 4] = [100, 20, 100, 40];

const NO_GLOW: [f32; 3] = [0.0; 3];
const PATTERN_GLOW: [f32; 3] = [0.75, 0.02, 0.08];
const COLUMN_GLOW: [f32; 3] = [0.45, 0.38, 0.0];

/// `world_from_model` of the unit cylinder (or cone) from `a` to `b` with `radius`.
fn along(a: &Point3<f64>, b: &Point3<f64>, radius: f64) -> Option<Matrix4<f64>> {
    let d = b - a;
    let length = d.norm();
    if length <= 0.0 || !length.is_finite() {
        return None;
    }
    let rotation = rotation_from_z(&(d / length));
    Some(
        Translation3::from(a.coords).to_homogeneous()
            * rotation.to_homogeneous()
            * Matrix4::new_nonuniform_scaling(&Vector3::new(radius, radius, length)),
    )
}

/// A rotation taking +z to the unit vector `dir`.
fn rotation_from_z(dir: &Vector3<f64>) -> Rotation3<f64> {
    Rotation3::rotation_between(&Vector3::z(), dir)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
}

struct Builder {
    scene: Scene,
    size: f64,
}

impl Builder {
    fn item(&mut self, mesh: MeshKey, world_from_model: Matrix4<f64>, color: [f32; 4], glow: [f32; 3]) {
        let item = DrawItem { mesh, world_from_model, color, glow };
        if color[3] < 1.0 { self.scene.translucent.push(item) } else { self.scene.opaque.push(item) }
    }

    fn cylinder(&mut self, a: &Point3<f64>, b: &Point3<f64>, radius: f64, color: [f32; 4], glow: [f32; 3]) {
        if let Some(m) = along(a, b, radius) {
            self.item(MeshKey::Cylinder, m, color, glow);
        }
    }

    fn arrow(&mut self, from: &Point3<f64>, vector: &Vector3<f64>, radius: f64, color: [f32; 4], glow: [f32; 3]) {
        let length = vector.norm();
        if length <= 0.0 || !length.is_finite() {
            return;
        }
        let dir = vector / length;
        let head = (length * 0.35).min(radius * 7.0);
        let neck = from + dir * (length - head);
        self.cylinder(from, &neck, radius, color, glow);
        if let Some(m) = along(&neck, &(from + vector), radius * 2.4) {
            self.item(MeshKey::Cone, m, color, glow);
        }
    }

    fn shapes(&mut self, shapes: &[Shape]) {
        for shape in shapes {
            match shape {
                Shape::Arrow { from, vector, radius, color } => self.arrow(from, vector, *radius, *color, NO_GLOW),
                Shape::Rod { a, b, radius, color } => self.cylinder(a, b, *radius, *color, NO_GLOW),
                Shape::Ball { centre, radius, color } => {
                    self.item(MeshKey::Sphere, sphere_at(centre, *radius), *color, NO_GLOW);
                }
                Shape::Triad { frame, length } => self.triad(frame, *length),
            }
        }
    }

    fn triad(&mut self, frame: &Transform, length: f64) {
        let origin = Point3::from(frame.translation.vector);
        let colors = [srgb(220, 50, 47, 1.0), srgb(50, 160, 60, 1.0), srgb(38, 110, 220, 1.0)];
        for (k, (color, name)) in colors.into_iter().zip(["x", "y", "z"]).enumerate() {
            let axis = frame.rotation * Vector3::ith(k, 1.0);
            self.arrow(&origin, &(axis * length), length * 0.045, color, NO_GLOW);
            self.scene.labels.push(SceneLabel {
                at: origin + axis * (length * 1.12),
                text: name.to_owned(),
                kind: LabelKind::Axis { from: origin },
            });
        }
    }

    /// A ring of alternating black and white dashes around the joint at `o` with axis `z`:
    /// the pattern joints' outline, seen without colour (luminance against any background).
    fn dashed_ring(&mut self, o: &Point3<f64>, z: &Vector3<f64>, radius: f64) {
        let r = rotation_from_z(z);
        let (u, v) = (r * Vector3::x(), r * Vector3::y());
        const DASHES: usize = 16;
        let point = |k: usize| {
            let a = std::f64::consts::TAU * k as f64 / DASHES as f64;
            o + (u * a.cos() + v * a.sin()) * radius
        };
        for k in 0..DASHES {
            let color = if k % 2 == 0 { srgb(255, 255, 255, 1.0) } else { srgb(10, 10, 10, 1.0) };
            self.cylinder(&point(k), &point(k + 1), self.size * 0.009, color, NO_GLOW);
        }
    }

    fn ellipsoid(&mut self, centre: &Vector3<f64>, axes: &Matrix3<f64>, semi: &Vector3<f64>, color: [f32; 4]) {
        let model = Translation3::from(*centre).to_homogeneous()
            * axes.to_homogeneous()
            * Matrix4::new_nonuniform_scaling(semi);
        self.item(MeshKey::Sphere, model, color, NO_GLOW);
        let solid = [color[0], color[1], color[2], 1.0];
        for k in 0..3 {
            let u = axes.column(k) * semi[k];
            let (a, b) = (Point3::from(centre - u), Point3::from(centre + u));
            self.cylinder(&a, &b, self.size * 0.003, solid, NO_GLOW);
        }
    }
}

/// The robot's characteristic size `s`: the largest distance between its base, joint origins
/// and tool at `q` (at least 0.1 m).
fn robot_size(points: &[Point3<f64>]) -> f64 {
    let mut size: f64 = 0.1;
    for a in points {
        for b in points {
            size = size.max((a - b).norm());
        }
    }
    size
}

/// Generated geometry for a chain: a base plate, a link cylinder along each offset (split into
/// the part along the joint axis and the rest, as DH links are), a housing per joint (cylinder
/// for revolute, box for prismatic) and a tool flange.
fn generated_arm(b: &mut Builder, chain: &Chain, frames: &[Transform], base_from_tool: &Transform, glow: &[[f32; 3]]) {
    let s = b.size;
    let link = srgb(242, 140, 40, 1.0);
    let housing = srgb(58, 64, 74, 1.0);
    let plate = srgb(90, 96, 106, 1.0);
    b.cylinder(&Point3::new(0.0, 0.0, -0.025 * s), &Point3::origin(), 0.14 * s, plate, NO_GLOW);
    let mut points: Vec<(Point3<f64>, Vector3<f64>)> = frames
        .iter()
        .zip(chain.joints())
        .map(|(f, j)| (Point3::from(f.translation.vector), f.rotation * j.axis.into_inner()))
        .collect();
    points.insert(0, (Point3::origin(), Vector3::z()));
    points.push((Point3::from(base_from_tool.translation.vector), base_from_tool.rotation * Vector3::z()));
    let radius = 0.028 * s;
    for pair in points.windows(2) {
        let ((a, axis), (c, _)) = (pair[0], pair[1]);
        let along_axis = axis * axis.dot(&(c - a));
        let corner = a + along_axis;
        b.cylinder(&a, &corner, radius, link, NO_GLOW);
        b.cylinder(&corner, &c, radius, link, NO_GLOW);
        b.item(MeshKey::Sphere, sphere_at(&corner, radius), link, NO_GLOW);
    }
    for (i, (frame, joint)) in frames.iter().zip(chain.joints()).enumerate() {
        let o = Point3::from(frame.translation.vector);
        let z = frame.rotation * joint.axis.into_inner();
        let glow = glow.get(i).copied().unwrap_or(NO_GLOW);
        if glow == PATTERN_GLOW {
            b.dashed_ring(&o, &z, 0.085 * s);
        }
        match joint.kind {
            JointKind::Revolute => {
                b.cylinder(&(o - z * 0.06 * s), &(o + z * 0.06 * s), 0.055 * s, housing, glow);
            }
            JointKind::Prismatic => {
                let r = rotation_from_z(&z);
                let model = Translation3::from(o.coords).to_homogeneous()
                    * r.to_homogeneous()
                    * Matrix4::new_nonuniform_scaling(&Vector3::new(0.09 * s, 0.09 * s, 0.16 * s));
                b.item(MeshKey::Cube, model, housing, glow);
            }
        }
    }
    let tool = Point3::from(base_from_tool.translation.vector);
    let tz = base_from_tool.rotation * Vector3::z();
    b.cylinder(&(tool - tz * 0.012 * s), &tool, 0.045 * s, srgb(150, 156, 166, 1.0), NO_GLOW);
}

fn sphere_at(centre: &Point3<f64>, radius: f64) -> Matrix4<f64> {
    Translation3::from(centre.coords).to_homogeneous() * Matrix4::new_scaling(radius)
}

/// Builds the scene of `robot` at `q`.
pub fn build_scene(
    robot: &Robot,
    q: &[f64],
    options: &SceneOptions,
    library: &mut MeshLibrary,
) -> Result<Scene, RenderError> {
    let chain = &robot.chain;
    let base_from_tool = chain.base_from_tool(q)?;
    let frames = chain.joint_frames(q)?;
    let links = chain.link_frames(q)?;
    let mut key_points: Vec<Point3<f64>> = frames.iter().map(|f| Point3::from(f.translation.vector)).collect();
    key_points.push(Point3::origin());
    key_points.push(Point3::from(base_from_tool.translation.vector));
    let size = robot_size(&key_points);
    let mut b = Builder { scene: Scene::default(), size };

    // Glow per physical joint: pattern highlights, then the hovered column's joints.
    let mut glow = vec![NO_GLOW; chain.joints().len()];
    for &j in &options.highlight_joints {
        if let Some(g) = glow.get_mut(j) {
            *g = PATTERN_GLOW;
        }
    }
    if let Some(column) = options.highlight_column {
        for (g, joint) in glow.iter_mut().zip(chain.joints()) {
            if joint.drive.dof == Some(column) {
                *g = COLUMN_GLOW;
            }
        }
    }

    // Named as well as lit: a pattern's joints by their names (as the singularities panel
    // lists them), the lit column's joints as `column 3`.
    for (i, frame) in frames.iter().enumerate() {
        let kind = if glow[i] == PATTERN_GLOW {
            LabelKind::PatternJoint
        } else if glow[i] == COLUMN_GLOW {
            LabelKind::LitJoint
        } else {
            continue;
        };
        let text = match (kind, chain.joints()[i].drive.dof) {
            (LabelKind::LitJoint, Some(dof)) => format!("column {}", dof + 1),
            _ => chain.joints()[i].name.clone(),
        };
        b.scene.labels.push(SceneLabel { at: Point3::from(frame.translation.vector), text, kind });
    }

    if options.show.arm {
        let mut drew_visuals = false;
        let mut reading = false;
        if let Some(visuals) = &robot.visuals {
            let mut missing = visuals.missing_meshes.clone();
            for link in &visuals.links {
                let frame = match link.attachment {
                    Attachment::Base => Transform::identity(),
                    Attachment::Joint(i) => links.get(i).copied().unwrap_or_else(Transform::identity),
                };
                let base_from_link = frame * link.frame_from_link;
                for visual in &link.visuals {
                    let pose = (base_from_link * visual.link_from_visual).to_homogeneous();
                    let color = visual.color.map_or(srgb(200, 202, 206, 1.0), |c| {
                        [c[0] as f32, c[1] as f32, c[2] as f32, (c[3] as f32).clamp(0.0, 1.0)]
                    });
                    let (mesh, scale) = match &visual.geometry {
                        Geometry::Box { size } => {
                            (MeshKey::Cube, Matrix4::new_nonuniform_scaling(&Vector3::from(*size)))
                        }
                        Geometry::Cylinder { radius, length } => (
                            MeshKey::Cylinder,
                            Matrix4::new_nonuniform_scaling(&Vector3::new(*radius, *radius, *length))
                                * Translation3::new(0.0, 0.0, -0.5).to_homogeneous(),
                        ),
                        Geometry::Sphere { radius } => (MeshKey::Sphere, Matrix4::new_scaling(*radius)),
                        Geometry::Mesh { source: Some(source), scale, uri } => match library.get(source) {
                            Ok(i) => (MeshKey::File(i), Matrix4::new_nonuniform_scaling(&Vector3::from(*scale))),
                            // Drawn once read; until then the generated arm stands in.
                            Err(MeshMiss::Reading) => {
                                reading = true;
                                continue;
                            }
                            Err(MeshMiss::Failed(reason)) => {
                                missing.push(format!("{uri} ({reason})"));
                                continue;
                            }
                        },
                        Geometry::Mesh { source: None, .. } => continue,
                    };
                    b.item(mesh, pose * scale, color, NO_GLOW);
                    drew_visuals = true;
                }
            }
            missing.dedup();
            b.scene.missing_meshes = missing;
        }
        let fallback = !drew_visuals || reading || !b.scene.missing_meshes.is_empty();
        if robot.visuals.is_none() || fallback {
            generated_arm(&mut b, chain, &frames, &base_from_tool, &glow);
        } else {
            // URDF visuals carry no joint housings; mark highlighted joints with a glowing ring
            // (and the pattern's with the dashed outline too).
            for (i, (frame, joint)) in frames.iter().zip(chain.joints()).enumerate() {
                if glow[i] != NO_GLOW {
                    let o = Point3::from(frame.translation.vector);
                    let z = frame.rotation * joint.axis.into_inner();
                    if glow[i] == PATTERN_GLOW {
                        b.dashed_ring(&o, &z, 0.1 * size);
                    }
                    b.cylinder(
                        &(o - z * 0.03 * size),
                        &(o + z * 0.03 * size),
                        0.07 * size,
                        srgb(255, 140, 0, 1.0),
                        glow[i],
                    );
                }
            }
        }
    }

    if options.show.axes {
        for (i, (frame, joint)) in frames.iter().zip(chain.joints()).enumerate() {
            let o = Point3::from(frame.translation.vector);
            let z = frame.rotation * joint.axis.into_inner();
            let color = match joint.kind {
                JointKind::Revolute => srgb(40, 110, 235, 1.0),
                JointKind::Prismatic => srgb(150, 60, 210, 1.0),
            };
            b.arrow(&(o - z * 0.13 * size), &(z * 0.26 * size), 0.008 * size, color, glow[i]);
        }
    }

    if options.show.frames {
        b.triad(&Transform::identity(), 0.18 * size);
        b.triad(&base_from_tool, 0.12 * size);
    }
    if options.show.link_frames {
        for frame in &links {
            b.triad(frame, 0.08 * size);
        }
    }

    if options.show.screws {
        let js = chain.spatial_jacobian(q)?;
        let palette = [
            srgb(0, 150, 136, 1.0),
            srgb(233, 30, 99, 1.0),
            srgb(63, 81, 181, 1.0),
            srgb(255, 152, 0, 1.0),
            srgb(121, 85, 72, 1.0),
            srgb(0, 188, 212, 1.0),
            srgb(139, 195, 74, 1.0),
        ];
        for (c, column) in js.column_iter().enumerate() {
            let v = Vector3::new(column[0], column[1], column[2]);
            let w = Vector3::new(column[3], column[4], column[5]);
            let color = palette[c % palette.len()];
            let column_glow = if options.highlight_column == Some(c) { COLUMN_GLOW } else { NO_GLOW };
            // The joint this column belongs to, to centre the drawn piece of the line near it.
            let anchor = chain
                .joints()
                .iter()
                .position(|j| j.drive.dof == Some(c))
                .map(|j| Point3::from(frames[j].translation.vector))
                .unwrap_or_else(Point3::origin);
            if w.norm() > 1e-12 {
                // Revolute twist [−ω × q; ω]: the line through ω × v / |ω|² along ω.
                let dir = w.normalize();
                let point = Point3::from(w.cross(&v) / w.norm_squared());
                let centre = point + dir * dir.dot(&(anchor - point));
                let half = dir * 0.45 * size;
                b.cylinder(&(centre - half), &(centre + half), 0.004 * size, color, column_glow);
            } else if v.norm() > 1e-12 {
                b.arrow(&anchor, &(v.normalize() * 0.3 * size), 0.006 * size, color, column_glow);
            }
        }
    }

    if options.show.ellipsoids || options.show.force_ellipsoid {
        let j = chain.geometric_jacobian(q)?;
        let full = nalgebra::DMatrix::from_iterator(6, chain.dof_count(), j.iter().copied());
        let centre = base_from_tool.translation.vector;
        let e = crate::kinematics::ellipsoid::ellipsoids(&full, &centre, options.rank_tolerance)?;
        let thin = 0.002 * size;
        if options.show.ellipsoids {
            for (ellipsoid, [r, g, bl, a]) in
                [(e.linear_velocity, LINEAR_VELOCITY_COLOUR), (e.angular_velocity, ANGULAR_VELOCITY_COLOUR)]
            {
                let largest = ellipsoid.semi_axes.max();
                if largest > options.rank_tolerance {
                    let semi = ellipsoid.semi_axes.map(|s| (s * 0.25 * size / largest).max(thin));
                    b.ellipsoid(&centre, &ellipsoid.axes, &semi, srgb(r, g, bl, f32::from(a) / 100.0));
                }
            }
        }
        if options.show.force_ellipsoid {
            let velocity = e.linear_velocity.semi_axes;
            let largest = velocity.max();
            if largest > options.rank_tolerance {
                let semi = velocity.map(|s| (0.1 * size * largest / s).min(0.5 * size));
                let [r, g, bl, a] = FORCE_COLOUR;
                b.ellipsoid(&centre, &e.force.axes, &semi, srgb(r, g, bl, f32::from(a) / 100.0));
            }
        }
    }

    if options.show.twist
        && let Some(qdot) = &options.qdot
    {
        if qdot.len() != chain.dof_count() || !qdot.iter().all(|x| x.is_finite()) {
            return Err(RenderError::BadQdot { expected: chain.dof_count(), got: qdot.len() });
        }
        let j = chain.geometric_jacobian(q)?;
        let twist = &j * nalgebra::DVector::from_column_slice(qdot);
        let v = Vector3::new(twist[0], twist[1], twist[2]);
        let w = Vector3::new(twist[3], twist[4], twist[5]);
        let largest = v.norm().max(w.norm());
        if largest > 0.0 {
            let k = 0.3 * size / largest;
            let tool = Point3::from(base_from_tool.translation.vector);
            b.arrow(&tool, &(v * k), 0.009 * size, srgb(250, 200, 20, 1.0), NO_GLOW);
            b.arrow(&tool, &(w * k), 0.009 * size, srgb(200, 40, 200, 1.0), NO_GLOW);
        }
    }

    if let Some((kind, reference, step)) = options.construction {
        let tolerance = crate::kinematics::DEFAULT_REPRESENTATION_TOLERANCE;
        b.shapes(&teaching::construction_shapes(chain, q, kind, &reference, step, tolerance, size)?);
    }
    if let Some(qdot) = options.qdot.as_deref().filter(|_| options.show.point_velocity || options.show.frame_twists) {
        if qdot.len() != chain.dof_count() || !qdot.iter().all(|x| x.is_finite()) {
            return Err(RenderError::BadQdot { expected: chain.dof_count(), got: qdot.len() });
        }
        if options.show.point_velocity {
            b.shapes(&teaching::point_velocity_shapes(chain, q, qdot, &options.point_in_tool, size)?);
        }
        if options.show.frame_twists {
            b.shapes(&teaching::frame_twist_shapes(chain, q, qdot, size)?);
        }
    }

    if let Some(d) = options.lost_direction.filter(|d| d.iter().all(|x| x.is_finite())) {
        let tool = Point3::from(base_from_tool.translation.vector);
        let (v, w) = (Vector3::new(d[0], d[1], d[2]), Vector3::new(d[3], d[4], d[5]));
        for (part, colour) in [(v, srgb(230, 57, 53, 1.0)), (w, srgb(142, 68, 173, 1.0))] {
            if part.norm() > 1e-6 {
                b.arrow(&tool, &(part * (0.35 * size)), 0.012 * size, colour, NO_GLOW);
            }
        }
    }

    // Before framing: the camera takes in the whole cloud, the arm's reach.
    if options.show.workspace {
        let computed;
        let dots: &[super::cloud::Dot] = match &options.cloud {
            Some(dots) => dots,
            None => {
                computed = super::cloud::overlay_dots(chain, crate::kinematics::RowSet::All)?;
                &computed
            }
        };
        let side = 0.012 * size;
        for dot in dots.iter().filter(|d| d.position.iter().all(|x| x.is_finite())) {
            let model = Translation3::from(dot.position.coords).to_homogeneous()
                * Matrix4::new_nonuniform_scaling(&Vector3::new(side, side, side));
            b.item(MeshKey::Cube, model, dot.colour, NO_GLOW);
        }
    }
    let (points, box_bounds) = bounds(&b.scene, library, &key_points);
    b.scene.frame_points = points;
    b.scene.bounds = box_bounds;
    // After framing, so dragging the target never moves the camera under the pointer.
    if let Some(target) = options.target
        && target.iter().all(|x| x.is_finite())
    {
        let tool = Point3::from(base_from_tool.translation.vector);
        let color = srgb(255, 87, 34, 1.0);
        b.item(MeshKey::Sphere, sphere_at(&target, 0.025 * size), color, NO_GLOW);
        b.cylinder(&tool, &target, 0.003 * size, color, NO_GLOW);
    }
    grid(&mut b.scene, size);
    Ok(b.scene)
}

fn unit_bounds(mesh: MeshKey, library: &MeshLibrary) -> ([f64; 3], [f64; 3]) {
    match mesh {
        MeshKey::Cylinder | MeshKey::Cone => ([-1.0, -1.0, 0.0], [1.0, 1.0, 1.0]),
        MeshKey::Sphere => ([-1.0; 3], [1.0; 3]),
        MeshKey::Cube => ([-0.5; 3], [0.5; 3]),
        MeshKey::File(i) => library
            .mesh(i)
            .and_then(MeshData::bounds)
            .map_or(([0.0; 3], [0.0; 3]), |b| (b.min.map(f64::from), b.max.map(f64::from))),
    }
}

/// The corners of every drawn item's box (and the key points), and the box around them all.
type Corners = Vec<Point3<f64>>;
fn bounds(scene: &Scene, library: &MeshLibrary, points: &[Point3<f64>]) -> (Corners, (Point3<f64>, Point3<f64>)) {
    let mut corners: Corners = points.to_vec();
    let mut min = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut max = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut add = |p: &Point3<f64>| {
        for k in 0..3 {
            min[k] = min[k].min(p[k]);
            max[k] = max[k].max(p[k]);
        }
    };
    points.iter().for_each(&mut add);
    for item in scene.opaque.iter().chain(&scene.translucent) {
        let (lo, hi) = unit_bounds(item.mesh, library);
        for i in 0..8 {
            let corner = Point3::new(
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            );
            let p = item.world_from_model.transform_point(&corner);
            if p.iter().all(|x| x.is_finite()) {
                add(&p);
                corners.push(p);
            }
        }
    }
    (corners, (min, max))
}

/// A square ground grid on z = 0 with a spacing of 1, 2 or 5 × 10ᵏ metres near `s / 5`.
fn grid(scene: &mut Scene, size: f64) {
    let raw = size / 5.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let spacing = [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(raw);
    let lines = ((1.6 * size / spacing).ceil() as i64).clamp(2, 60);
    let extent = lines as f64 * spacing;
    let minor = srgb(196, 200, 206, 1.0);
    let x_axis = srgb(230, 150, 150, 1.0);
    let y_axis = srgb(150, 205, 150, 1.0);
    for k in -lines..=lines {
        let t = k as f64 * spacing;
        let (cx, cy) = if k == 0 { (x_axis, y_axis) } else { (minor, minor) };
        scene.lines.push((Point3::new(-extent, t, 0.0), Point3::new(extent, t, 0.0), cx));
        scene.lines.push((Point3::new(t, -extent, 0.0), Point3::new(t, extent, 0.0), cy));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots::builtin;
    use crate::robots::visual::RobotVisuals;

    fn robot(name: &str) -> Robot {
        Robot::new(builtin::find(name).unwrap().chain(&[]).unwrap())
    }

    #[test]
    fn drawn_velocity_ellipsoid_has_the_svd_axes_and_proportions() {
        let robot = robot("puma560");
        let q = [0.0, 0.5, -0.3, 0.2, 0.4, 0.1];
        let options = SceneOptions { show: Show { ellipsoids: true, ..Show::default() }, ..Default::default() };
        let scene = build_scene(&robot, &q, &options, &mut MeshLibrary::default()).unwrap();
        let spheres: Vec<&DrawItem> = scene.translucent.iter().filter(|i| i.mesh == MeshKey::Sphere).collect();
        assert_eq!(spheres.len(), 2, "linear and angular velocity ellipsoids");
        let j = robot.chain.geometric_jacobian(&q).unwrap();
        let full = nalgebra::DMatrix::from_iterator(6, 6, j.iter().copied());
        let centre = robot.chain.base_from_tool(&q).unwrap().translation.vector;
        let e = crate::kinematics::ellipsoid::ellipsoids(&full, &centre, 1e-9).unwrap().linear_velocity;
        // The sphere's model matrix columns are the principal axes times the drawn semi-axes,
        // which are proportional to the singular values.
        let linear = spheres.iter().find(|s| s.color[2] > s.color[0]).unwrap();
        let m = linear.world_from_model;
        let ratio = m.fixed_view::<3, 1>(0, 0).norm() / e.semi_axes[0];
        for k in 0..3 {
            let column = m.fixed_view::<3, 1>(0, k).into_owned();
            assert!((column.norm() - e.semi_axes[k] * ratio).abs() < 1e-12);
            assert!((column.normalize() - e.axes.column(k)).norm() < 1e-12);
        }
        assert!((m.fixed_view::<3, 1>(0, 3).into_owned() - centre).norm() < 1e-12);
    }

    #[test]
    fn flattened_ellipsoid_at_a_singularity_is_finite() {
        let robot = robot("planar2r");
        let options = SceneOptions {
            show: Show { ellipsoids: true, force_ellipsoid: true, ..Show::default() },
            ..Default::default()
        };
        let scene = build_scene(&robot, &[0.3, 0.0], &options, &mut MeshLibrary::default()).unwrap();
        assert!(!scene.translucent.is_empty());
        for item in scene.translucent.iter().chain(&scene.opaque) {
            assert!(item.world_from_model.iter().all(|x| x.is_finite()), "{item:?}");
        }
    }

    #[test]
    fn reopening_an_upload_frees_the_previous_copy_of_its_meshes() {
        let zip =
            std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/meshbot.zip")).unwrap();
        let open = || {
            let mut files = crate::robots::files::FileSet::new("meshbot.zip");
            files.add("meshbot.zip", zip.clone()).unwrap();
            crate::robots::urdf::load_robot_from_files(std::sync::Arc::new(files), None, None).unwrap()
        };
        let (first, second) = (open(), open());
        let mut library = MeshLibrary::default();
        let q = [0.1, 0.2, 0.3];
        let files_of = |scene: &Scene| -> Vec<usize> {
            scene.opaque.iter().filter_map(|d| if let MeshKey::File(i) = d.mesh { Some(i) } else { None }).collect()
        };
        let before = files_of(&build_scene(&first, &q, &SceneOptions::default(), &mut library).unwrap());
        let after = files_of(&build_scene(&second, &q, &SceneOptions::default(), &mut library).unwrap());
        assert_eq!(before.len(), 4);
        assert!(before.iter().all(|i| !after.contains(i)), "two uploads never share a mesh");
        let keep = second.visuals.as_ref().and_then(RobotVisuals::upload_id);
        let mut freed = library.release_uploads_except(keep);
        freed.sort_unstable();
        let mut expected = before.clone();
        expected.sort_unstable();
        expected.dedup();
        assert_eq!(freed, expected);
        assert!(before.iter().all(|&i| library.mesh(i).is_some_and(|m| m.indices.is_empty())));
        assert!(after.iter().all(|&i| library.mesh(i).is_some_and(|m| !m.indices.is_empty())));
        // The shown robot still draws from the same meshes.
        assert_eq!(files_of(&build_scene(&second, &q, &SceneOptions::default(), &mut library).unwrap()), after);
    }

    #[test]
    fn show_parses_every_overlay_and_rejects_unknown_ones() {
        let all = Show::parse(&Show::NAMES.join(",")).unwrap();
        assert_eq!(all.names(), Show::NAMES);
        assert_eq!(Show::parse("twist,arm").unwrap().names(), ["arm", "twist"]);
        assert!(all.arm && all.axes && all.frames && all.link_frames && all.screws);
        assert!(all.ellipsoids && all.force_ellipsoid && all.twist);
        assert!(matches!(Show::parse("arm,glitter"), Err(RenderError::UnknownOverlay { .. })));
    }

    #[test]
    fn bounds_cover_the_tool_and_the_base() {
        let robot = robot("ur5");
        let q = [0.3, -1.2, 1.4, -1.6, -1.4, 0.2];
        let scene = build_scene(&robot, &q, &SceneOptions::default(), &mut MeshLibrary::default()).unwrap();
        let tool = robot.chain.base_from_tool(&q).unwrap().translation.vector;
        let (min, max) = scene.bounds;
        for p in [tool, Vector3::zeros()] {
            assert!((0..3).all(|k| min[k] <= p[k] && p[k] <= max[k]), "{p} outside {min}..{max}");
        }
    }
}
