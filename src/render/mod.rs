//! The renderer: the arm, joint axes, frames, screw axes, ellipsoids and twist arrows, in wgpu
//! (and, for the WebGL2 fallback bundle only, through WebGL2 itself: `webgl`).
//!
//! Structure (after rerun's `re_renderer`): [`scene::build_scene`] turns the kinematic state
//! into per-frame draw data (CPU, `f64`); [`draw_list::DrawList`] makes one frame's instances,
//! batches and lines of it (the one `f64 → f32` boundary is [`gpu_types`]);
//! [`renderer::SceneRenderer`] is long-lived, owns the pipelines and meshes, uploads a frame and
//! records draws into any render pass; [`target::OffscreenTarget`] is the one offscreen target
//! used both for PNGs and by the app's view. `webgl::WebGlRenderer` draws the same draw lists
//! with the same shading (GLSL ES in `shaders/webgl/`) where wgpu's GL path would cost the
//! fallback bundle wgpu-core and naga. Nothing here knows about egui. WGSL lives in `shaders/`.

pub mod blit;
pub mod camera;
pub mod cloud;
pub mod collada;
pub mod colormap;
pub mod draw_list;
pub mod gpu;
pub mod gpu_types;
pub mod labels;
pub mod map_image;
pub mod mesh;
pub mod mesh_library;
pub mod renderer;
pub mod scene;
pub mod show;
pub mod simplify;
pub mod stl_slices;
pub mod target;
pub mod teaching;
#[cfg(all(target_arch = "wasm32", feature = "webgl"))]
pub mod webgl;

/// The wgpu this renderer is built on (the same crate eframe re-exports as `eframe::wgpu`).
pub use wgpu;

use std::path::PathBuf;

use crate::kinematics::KinematicsError;
use crate::robots::Robot;
use camera::OrbitCamera;
use gpu::GpuContext;
use renderer::SceneRenderer;
use scene::{MeshLibrary, Scene, SceneOptions, build_scene};
use target::OffscreenTarget;

/// Everything that can go wrong while drawing.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter (no driver).
    #[error(
        "no GPU adapter found ({reason}); install a Vulkan driver, e.g. `apt-get install mesa-vulkan-drivers libvulkan1` (software rendering works), or try WGPU_BACKEND=gl"
    )]
    NoAdapter {
        /// wgpu's reason.
        reason: String,
    },
    /// The adapter refused the device.
    #[error("the GPU refused to open a device: {reason}")]
    Device {
        /// wgpu's reason.
        reason: String,
    },
    /// A zero or too large image size.
    #[error("image size {width}×{height} is not between 1 and {max} pixels per side")]
    BadSize {
        /// Width.
        width: u32,
        /// Height.
        height: u32,
        /// The device's limit.
        max: u32,
    },
    /// MSAA other than 1 or 4.
    #[error("sample count {sample_count} is not supported (use 1 or 4)")]
    BadSampleCount {
        /// The count asked for.
        sample_count: u32,
    },
    /// Reading the image back failed.
    #[error("reading the image back from the GPU failed: {reason}")]
    Readback {
        /// Why.
        reason: String,
    },
    /// An unknown `--show` name.
    #[error("unknown overlay '{name}' (overlays: {known})")]
    UnknownOverlay {
        /// The name given.
        name: String,
        /// The known names.
        known: String,
    },
    /// `q̇` of the wrong length or not finite.
    #[error("--qdot needs {expected} finite joint rates, got {got} values")]
    BadQdot {
        /// Degrees of freedom.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A mesh file with an unsupported extension.
    #[error("mesh '{path}' is not STL, COLLADA (.dae) or OBJ")]
    MeshFormat {
        /// The file.
        path: PathBuf,
    },
    /// A mesh file that could not be read.
    #[error("cannot read mesh '{path}': {source}")]
    MeshLoad {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A COLLADA file that could not be read.
    #[error("cannot read mesh '{path}': {source}")]
    Collada {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: collada::ColladaError,
    },
    /// A mesh file with more triangles than [`mesh::MAX_MESH_TRIANGLES`].
    #[error("mesh '{path}' has more than {limit} triangles")]
    TooManyTriangles {
        /// The file.
        path: PathBuf,
        /// The limit.
        limit: usize,
    },
    /// A mesh file without triangles (or with bad indices).
    #[error("mesh '{path}' has no usable triangles")]
    EmptyMesh {
        /// The file.
        path: PathBuf,
    },
    /// A mesh with a vertex that is not a finite number (NaN or infinite coordinates).
    #[error("mesh '{path}' has vertices that are not finite numbers")]
    NonFiniteMesh {
        /// The file.
        path: PathBuf,
    },
    /// Encoding the PNG failed.
    #[error("cannot encode PNG: {0}")]
    Png(#[from] png::EncodingError),
    /// The kinematics refused the state.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// How to render a still image.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageRequest {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `(yaw, pitch, distance)`; `None` frames the robot from the default direction.
    pub camera: Option<(f64, f64, f64)>,
    /// 1 for snapshots (deterministic), 4 for nicer edges.
    pub sample_count: u32,
}

/// A headless renderer: GPU, pipelines and the mesh cache, reused across images.
pub struct HeadlessRenderer {
    /// The GPU.
    pub gpu: GpuContext,
    renderer: Option<((u32, wgpu::TextureFormat), SceneRenderer)>,
    library: MeshLibrary,
}

/// A rendered image.
pub struct RenderedImage {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// RGBA8 rows, top first (sRGB).
    pub rgba: Vec<u8>,
    /// Meshes that were missing (drawn as primitives).
    pub missing_meshes: Vec<String>,
}

impl HeadlessRenderer {
    /// Opens the GPU.
    pub fn new() -> Result<Self, RenderError> {
        Ok(Self::with_gpu(GpuContext::headless()?))
    }

    /// Uses an already opened GPU.
    pub fn with_gpu(gpu: GpuContext) -> Self {
        Self { gpu, renderer: None, library: MeshLibrary::default() }
    }

    /// The camera framing `scene` from `yaw` and `pitch` for an image of `request`'s size (as
    /// the app frames it before the user zooms).
    pub fn framing(scene: &Scene, request: &ImageRequest, yaw: f64, pitch: f64) -> OrbitCamera {
        let aspect = f64::from(request.width) / f64::from(request.height);
        if scene.frame_points.is_empty() {
            OrbitCamera::framing(&scene.bounds.0, &scene.bounds.1, aspect, yaw, pitch)
        } else {
            OrbitCamera::framing_points(&scene.frame_points, aspect, yaw, pitch)
        }
    }

    /// The camera a request implies for a scene.
    pub fn camera_for(scene: &Scene, request: &ImageRequest) -> OrbitCamera {
        let (yaw, pitch) = request.camera.map_or((camera::DEFAULT_YAW, camera::DEFAULT_PITCH), |(y, p, _)| (y, p));
        let mut camera = Self::framing(scene, request, yaw, pitch);
        if let Some((_, _, distance)) = request.camera {
            camera.distance = distance;
        }
        camera
    }

    /// Builds the scene of `robot` at `q` and draws it.
    pub fn render(
        &mut self,
        robot: &Robot,
        q: &[f64],
        options: &SceneOptions,
        request: &ImageRequest,
    ) -> Result<RenderedImage, RenderError> {
        let scene = self.build_scene(robot, q, options)?;
        self.render_scene(&scene, request)
    }

    /// Stamps the scene's labels (pattern joints, the lit column, axis letters) in the pixel
    /// font into `rgba`, an image drawn for `request`.
    pub fn stamp_labels(scene: &Scene, request: &ImageRequest, rgba: &mut [u8]) {
        let camera = Self::camera_for(scene, request);
        let (w, h) = (f64::from(request.width), f64::from(request.height));
        let placed = labels::place(scene, &camera.clip_from_world(w / h.max(1.0)), w, h);
        labels::stamp(rgba, request.width as usize, request.height as usize, &placed);
    }

    /// Draws a scene already built, reads the image back and stamps its labels.
    pub fn render_scene(&mut self, scene: &Scene, request: &ImageRequest) -> Result<RenderedImage, RenderError> {
        let target = OffscreenTarget::new(&self.gpu.device, request.width, request.height, request.sample_count)?;
        self.draw(scene, request, &target)?;
        let mut rgba = target.read_rgba(&self.gpu.device, &self.gpu.queue)?;
        Self::stamp_labels(scene, request, &mut rgba);
        Ok(RenderedImage {
            width: request.width,
            height: request.height,
            rgba,
            missing_meshes: scene.missing_meshes.clone(),
        })
    }

    /// Draws `scene` into `target` (whose size and sample count must match `request`) and waits
    /// for the GPU to finish.
    pub fn draw(&mut self, scene: &Scene, request: &ImageRequest, target: &OffscreenTarget) -> Result<(), RenderError> {
        let device = &self.gpu.device;
        let key = (target.sample_count, target.format);
        if self.renderer.as_ref().is_none_or(|(k, _)| *k != key) {
            self.renderer = Some((key, SceneRenderer::new(device, target.format, target.sample_count)));
        }
        let Some((_, renderer)) = self.renderer.as_mut() else {
            return Err(RenderError::Device { reason: "renderer was not created".to_owned() });
        };
        let camera = Self::camera_for(scene, request);
        let aspect = f64::from(target.width) / f64::from(target.height);
        let frame = renderer.prepare(device, &self.gpu.queue, scene, &self.library, &camera, aspect);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        renderer.encode_pass(&mut encoder, target, &frame);
        self.gpu.queue.submit([encoder.finish()]);
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback { reason: e.to_string() })?;
        Ok(())
    }

    /// The mesh files loaded so far (for drawing a scene this renderer built with another
    /// [`SceneRenderer`]).
    pub fn library(&self) -> &MeshLibrary {
        &self.library
    }

    /// Builds a scene with this renderer's mesh cache (as [`HeadlessRenderer::render`] does).
    pub fn build_scene(&mut self, robot: &Robot, q: &[f64], options: &SceneOptions) -> Result<Scene, RenderError> {
        build_scene(robot, q, options, &mut self.library)
    }
}

impl RenderedImage {
    /// The image as PNG bytes (deterministic for the same pixels).
    pub fn png(&self) -> Result<Vec<u8>, RenderError> {
        self.png_compressed(png::Compression::Balanced)
    }

    /// The image as PNG bytes compressed the quickest way (deterministic for the same pixels):
    /// the app's PNG of its view, encoded on the page's thread in the browser, where the
    /// default compression of a 733 × 747 view took 50–80 ms of one task. The same pixels in a
    /// file about twice as big (benches/README.md).
    pub fn png_quick(&self) -> Result<Vec<u8>, RenderError> {
        self.png_compressed(png::Compression::Fast)
    }

    fn png_compressed(&self, compression: png::Compression) -> Result<Vec<u8>, RenderError> {
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, self.width, self.height);
            encoder.set_color(png::ColorType::Rgba);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.set_compression(compression);
            let mut writer = encoder.write_header()?;
            writer.write_image_data(&self.rgba)?;
        }
        Ok(bytes)
    }
}
