//! The WebGL2 fallback's renderer: the same frames as [`super::renderer::SceneRenderer`] (the
//! same [`DrawList`], the same lighting in `shaders/webgl/`, the same depth convention, MSAA and
//! blending), drawn through the browser's own WebGL2 API (`web_sys`) instead of wgpu.
//!
//! Why a second renderer: wgpu reaches WebGL2 through wgpu-core and naga (a shader compiler
//! and a validation layer compiled into the page, 0.65 MB gzipped), which kept the fallback
//! bundle over issue 13's 2.0 MB. The browser already validates every WebGL2 call, and these
//! are the only GL calls the scene needs. Built only into that bundle (`wasm32` with the
//! `webgl` feature); the app's view (`app/view_webgl.rs`) composites the picture into egui.
//!
//! A frame goes into a multisampled sRGB framebuffer and is resolved into an sRGB texture
//! ([`WebGlTarget`]), which the page draws onto its canvas ([`Compositor`]) or reads back for
//! a PNG ([`WebGlTarget::read_rgba`]).

use std::collections::HashMap;

use web_sys::{
    WebGl2RenderingContext as Gl, WebGlBuffer, WebGlFramebuffer, WebGlProgram, WebGlRenderbuffer, WebGlShader,
    WebGlTexture, WebGlUniformLocation, WebGlVertexArrayObject,
};

use super::camera::OrbitCamera;
use super::draw_list::{
    BACKGROUND, Batch, DrawList, MeshBuffer, mesh_bytes, share_upload_budget, upload_budget, upload_chunks,
    uploads_in_chunks,
};
use super::gpu_types::{LineVertex, MeshInstance, MeshVertex};
use super::mesh::MeshData;
use super::scene::{MeshKey, MeshLibrary, Scene};

/// GLSL ES 3.00 sources of the two programs, `shaders/webgl/common.glsl` after the header.
const HEADER: &str = "#version 300 es\nprecision highp float;\n";
const COMMON: &str = include_str!("../../shaders/webgl/common.glsl");
const MESH_VERTEX: &str = include_str!("../../shaders/webgl/mesh.vert");
const MESH_FRAGMENT: &str = include_str!("../../shaders/webgl/mesh.frag");
const LINE_VERTEX: &str = include_str!("../../shaders/webgl/lines.vert");
const LINE_FRAGMENT: &str = include_str!("../../shaders/webgl/lines.frag");
const COMPOSITE_VERTEX: &str = include_str!("../../shaders/webgl/composite.vert");
const COMPOSITE_FRAGMENT: &str = include_str!("../../shaders/webgl/composite.frag");

/// A WebGL2 failure, in words for the view's message.
pub type WebGlError = String;

/// A program and the locations of its uniforms.
struct Program {
    program: WebGlProgram,
    clip_from_world: Option<WebGlUniformLocation>,
    camera_position: Option<WebGlUniformLocation>,
    light_direction: Option<WebGlUniformLocation>,
}

fn compile(gl: &Gl, kind: u32, body: &str) -> Result<WebGlShader, WebGlError> {
    let shader = gl.create_shader(kind).ok_or("WebGL2 could not create a shader (context lost?)")?;
    gl.shader_source(&shader, &format!("{HEADER}{COMMON}{body}"));
    gl.compile_shader(&shader);
    if gl.get_shader_parameter(&shader, Gl::COMPILE_STATUS).as_bool() == Some(true) {
        Ok(shader)
    } else {
        Err(format!("a WebGL2 shader did not compile: {}", gl.get_shader_info_log(&shader).unwrap_or_default()))
    }
}

impl Program {
    fn new(gl: &Gl, vertex: &str, fragment: &str) -> Result<Self, WebGlError> {
        let program = gl.create_program().ok_or("WebGL2 could not create a program (context lost?)")?;
        let vs = compile(gl, Gl::VERTEX_SHADER, vertex)?;
        let fs = compile(gl, Gl::FRAGMENT_SHADER, fragment)?;
        gl.attach_shader(&program, &vs);
        gl.attach_shader(&program, &fs);
        gl.link_program(&program);
        gl.delete_shader(Some(&vs));
        gl.delete_shader(Some(&fs));
        if gl.get_program_parameter(&program, Gl::LINK_STATUS).as_bool() != Some(true) {
            return Err(format!(
                "a WebGL2 program did not link: {}",
                gl.get_program_info_log(&program).unwrap_or_default()
            ));
        }
        Ok(Self {
            clip_from_world: gl.get_uniform_location(&program, "clip_from_world"),
            camera_position: gl.get_uniform_location(&program, "camera_position"),
            light_direction: gl.get_uniform_location(&program, "light_direction"),
            program,
        })
    }

    fn use_with(&self, gl: &Gl, list: &DrawList) {
        gl.use_program(Some(&self.program));
        let g = &list.globals;
        let clip: Vec<f32> = g.clip_from_world.iter().flatten().copied().collect();
        gl.uniform_matrix4fv_with_f32_array(self.clip_from_world.as_ref(), false, &clip);
        gl.uniform4fv_with_f32_array(self.camera_position.as_ref(), &g.camera_position);
        gl.uniform4fv_with_f32_array(self.light_direction.as_ref(), &g.light_direction);
    }
}

fn buffer(gl: &Gl) -> Result<WebGlBuffer, WebGlError> {
    gl.create_buffer().ok_or_else(|| "WebGL2 could not create a buffer (context lost?)".to_owned())
}

/// A mesh's buffers; `left` bytes still to upload (0 once it can be drawn).
struct GlMesh {
    vertices: WebGlBuffer,
    indices: WebGlBuffer,
    index_count: u32,
    left: u64,
}

/// Takes WebGL's pending errors (at most a few: one per kind); whether one was
/// `OUT_OF_MEMORY`.
fn out_of_memory(gl: &Gl) -> bool {
    let mut out = false;
    for _ in 0..8 {
        match gl.get_error() {
            Gl::NO_ERROR => break,
            error => out |= error == Gl::OUT_OF_MEMORY,
        }
    }
    out
}

impl GlMesh {
    /// Buffers sized for `mesh`, filled at once (`whole`) or later by [`GlMesh::upload`];
    /// `Ok(None)` when the GPU has no memory for them (WebGL says so only through `getError`).
    fn new(gl: &Gl, mesh: &MeshData, whole: bool) -> Result<Option<Self>, WebGlError> {
        let (vertices, indices) = mesh_bytes(mesh);
        out_of_memory(gl);
        let (vb, ib) = (buffer(gl)?, buffer(gl)?);
        // The index buffer binding belongs to the bound vertex array: none.
        gl.bind_vertex_array(None);
        for (target, b, data) in [(Gl::ARRAY_BUFFER, &vb, vertices), (Gl::ELEMENT_ARRAY_BUFFER, &ib, indices)] {
            gl.bind_buffer(target, Some(b));
            if whole {
                gl.buffer_data_with_u8_array(target, data, Gl::STATIC_DRAW);
            } else {
                gl.buffer_data_with_i32(target, data.len() as i32, Gl::STATIC_DRAW);
            }
            gl.bind_buffer(target, None);
        }
        let left = if whole { 0 } else { (vertices.len() + indices.len()) as u64 };
        let made = Self { vertices: vb, indices: ib, index_count: mesh.indices.len() as u32, left };
        if out_of_memory(gl) {
            made.delete(gl);
            return Ok(None);
        }
        Ok(Some(made))
    }

    fn upload(&mut self, gl: &Gl, mesh: &MeshData, budget: u64) -> Option<u64> {
        gl.bind_vertex_array(None);
        let (vertices, indices) = (&self.vertices, &self.indices);
        upload_chunks(mesh, self.index_count, &mut self.left, budget, |which, at, bytes| {
            let (target, b) = match which {
                MeshBuffer::Vertices => (Gl::ARRAY_BUFFER, vertices),
                MeshBuffer::Indices => (Gl::ELEMENT_ARRAY_BUFFER, indices),
            };
            gl.bind_buffer(target, Some(b));
            gl.buffer_sub_data_with_i32_and_u8_array(target, at as i32, bytes);
            gl.bind_buffer(target, None);
        })
    }

    fn delete(&self, gl: &Gl) {
        gl.delete_buffer(Some(&self.vertices));
        gl.delete_buffer(Some(&self.indices));
    }
}

/// A picture being copied into a buffer of the GPU's ([`WebGlTarget::start_read`]).
pub struct PendingRead {
    buffer: WebGlBuffer,
    width: usize,
    height: usize,
}

impl PendingRead {
    /// The picture as RGBA8 rows (sRGB-encoded), top row first; frees the buffer. Read after a
    /// fence sent after [`WebGlTarget::start_read`] has passed, it does not wait for the GPU.
    pub fn finish(self, gl: &Gl) -> Result<Vec<u8>, WebGlError> {
        let mut bottom_up = vec![0u8; self.width * self.height * 4];
        gl.bind_buffer(Gl::PIXEL_PACK_BUFFER, Some(&self.buffer));
        gl.get_buffer_sub_data_with_i32_and_u8_array(Gl::PIXEL_PACK_BUFFER, 0, &mut bottom_up);
        gl.bind_buffer(Gl::PIXEL_PACK_BUFFER, None);
        gl.delete_buffer(Some(&self.buffer));
        if gl.is_context_lost() {
            return Err("the WebGL2 context was lost while the picture was read".into());
        }
        Ok(bottom_up.chunks_exact(self.width * 4).rev().flatten().copied().collect())
    }
}

/// The offscreen picture: a multisampled sRGB framebuffer (when `samples` > 1) resolved into a
/// single-sample SRGB8_ALPHA8 texture of the same size. sRGB, as the WebGPU page's target is:
/// the shaders write linear colour, blending happens in linear light, and the stored bytes are
/// sRGB-encoded (what a PNG holds). A `linear` target (a software renderer: writing and
/// resolving sRGB samples costs SwiftShader more than the drawing, benches/README.md) is plain
/// RGBA8 into which the shaders write sRGB-encoded colour themselves: the same bytes where
/// nothing blends, blending and edge smoothing in gamma space.
pub struct WebGlTarget {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Plain RGBA8, the shaders encoding sRGB (else SRGB8_ALPHA8).
    pub linear: bool,
    /// Samples per pixel asked for (the framebuffer may have fewer: [`WebGlTarget::new`]).
    pub asked_samples: u32,
    samples: u32,
    draw: WebGlFramebuffer,
    resolved: WebGlFramebuffer,
    picture: WebGlTexture,
    renderbuffers: Vec<WebGlRenderbuffer>,
    framebuffers: Vec<WebGlFramebuffer>,
}

impl WebGlTarget {
    /// A target of `width` × `height` with `samples` per pixel (1, or up to the device's
    /// `MAX_SAMPLES`; one sample where the multisampled framebuffer is refused), `linear` or sRGB.
    ///
    /// `check`: ask WebGL whether each framebuffer is complete. The question waits for the GPU
    /// process to finish everything sent before it, which on a software renderer is the frames
    /// still being drawn on the CPU: four such waits were 66 ms of a 100 ms frame after a window
    /// resize (`web/tests/longtasks.mjs`). WebGL2 guarantees these attachments complete (RGBA8,
    /// SRGB8_ALPHA8 and DEPTH_COMPONENT24 are required renderable formats, at most `MAX_SAMPLES`
    /// samples, the size inside the limits checked here), so the view skips the question where
    /// the renderer is software and asks it on a GPU, where it costs nothing.
    pub fn new(gl: &Gl, width: u32, height: u32, samples: u32, linear: bool, check: bool) -> Result<Self, WebGlError> {
        let made = match Self::with_samples(gl, width, height, samples, linear, check) {
            Err(_) if samples > 1 => Self::with_samples(gl, width, height, 1, linear, check),
            made => made,
        };
        made.map(|target| Self { asked_samples: samples, ..target })
    }

    fn with_samples(
        gl: &Gl,
        width: u32,
        height: u32,
        samples: u32,
        linear: bool,
        check: bool,
    ) -> Result<Self, WebGlError> {
        let format = if linear { Gl::RGBA8 } else { Gl::SRGB8_ALPHA8 };
        let limit = |name| gl.get_parameter(name).ok().and_then(|v| v.as_f64()).unwrap_or(0.0);
        let max_size = limit(Gl::MAX_RENDERBUFFER_SIZE).min(limit(Gl::MAX_TEXTURE_SIZE));
        if width == 0 || height == 0 || f64::from(width.max(height)) > max_size {
            return Err(format!("a {width}×{height} view is beyond this WebGL2's {max_size} pixels per side"));
        }
        let samples = samples.min(limit(Gl::MAX_SAMPLES) as u32).max(1);
        let (w, h) = (width as i32, height as i32);
        let picture = gl.create_texture().ok_or("WebGL2 could not create a texture (context lost?)")?;
        gl.bind_texture(Gl::TEXTURE_2D, Some(&picture));
        gl.tex_storage_2d(Gl::TEXTURE_2D, 1, format, w, h);
        for (name, value) in [
            (Gl::TEXTURE_MIN_FILTER, Gl::LINEAR),
            (Gl::TEXTURE_MAG_FILTER, Gl::LINEAR),
            (Gl::TEXTURE_WRAP_S, Gl::CLAMP_TO_EDGE),
            (Gl::TEXTURE_WRAP_T, Gl::CLAMP_TO_EDGE),
        ] {
            gl.tex_parameteri(Gl::TEXTURE_2D, name, value as i32);
        }
        gl.bind_texture(Gl::TEXTURE_2D, None);
        let mut renderbuffers = Vec::new();
        let mut framebuffers = Vec::new();
        let made = (|| {
            let mut storage = |format: u32| -> Result<WebGlRenderbuffer, WebGlError> {
                let rb = gl.create_renderbuffer().ok_or("WebGL2 could not create a renderbuffer (context lost?)")?;
                gl.bind_renderbuffer(Gl::RENDERBUFFER, Some(&rb));
                if samples > 1 {
                    gl.renderbuffer_storage_multisample(Gl::RENDERBUFFER, samples as i32, format, w, h);
                } else {
                    gl.renderbuffer_storage(Gl::RENDERBUFFER, format, w, h);
                }
                gl.bind_renderbuffer(Gl::RENDERBUFFER, None);
                renderbuffers.push(rb.clone());
                Ok(rb)
            };
            let depth = storage(Gl::DEPTH_COMPONENT24)?;
            let color = if samples > 1 { Some(storage(format)?) } else { None };
            let mut framebuffer = |color: Option<&WebGlRenderbuffer>, depth: Option<&WebGlRenderbuffer>| {
                let fb = gl.create_framebuffer().ok_or("WebGL2 could not create a framebuffer (context lost?)")?;
                framebuffers.push(fb.clone());
                gl.bind_framebuffer(Gl::FRAMEBUFFER, Some(&fb));
                match color {
                    Some(rb) => {
                        gl.framebuffer_renderbuffer(Gl::FRAMEBUFFER, Gl::COLOR_ATTACHMENT0, Gl::RENDERBUFFER, Some(rb))
                    }
                    None => gl.framebuffer_texture_2d(
                        Gl::FRAMEBUFFER,
                        Gl::COLOR_ATTACHMENT0,
                        Gl::TEXTURE_2D,
                        Some(&picture),
                        0,
                    ),
                }
                if let Some(depth) = depth {
                    gl.framebuffer_renderbuffer(Gl::FRAMEBUFFER, Gl::DEPTH_ATTACHMENT, Gl::RENDERBUFFER, Some(depth));
                }
                let status =
                    if check { gl.check_framebuffer_status(Gl::FRAMEBUFFER) } else { Gl::FRAMEBUFFER_COMPLETE };
                gl.bind_framebuffer(Gl::FRAMEBUFFER, None);
                if status == Gl::FRAMEBUFFER_COMPLETE {
                    Ok(fb)
                } else {
                    Err(format!("WebGL2 framebuffer incomplete (status 0x{status:x})"))
                }
            };
            match &color {
                Some(rb) => Ok((framebuffer(Some(rb), Some(&depth))?, framebuffer(None, None)?)),
                None => {
                    let fb = framebuffer(None, Some(&depth))?;
                    Ok((fb.clone(), fb))
                }
            }
        })();
        match made {
            Ok((draw, resolved)) => Ok(Self {
                width,
                height,
                linear,
                asked_samples: samples,
                samples,
                draw,
                resolved,
                picture,
                renderbuffers,
                framebuffers,
            }),
            Err(e) => {
                Self::free(gl, &picture, &framebuffers, &renderbuffers);
                Err(e)
            }
        }
    }

    fn free(gl: &Gl, picture: &WebGlTexture, framebuffers: &[WebGlFramebuffer], renderbuffers: &[WebGlRenderbuffer]) {
        gl.delete_texture(Some(picture));
        for fb in framebuffers {
            gl.delete_framebuffer(Some(fb));
        }
        for rb in renderbuffers {
            gl.delete_renderbuffer(Some(rb));
        }
    }

    /// Frees the target's GL objects.
    pub fn delete(&self, gl: &Gl) {
        Self::free(gl, &self.picture, &self.framebuffers, &self.renderbuffers);
    }

    /// Starts copying the resolved picture into a buffer of the GPU's, to be read with
    /// [`PendingRead::finish`] once the GPU has done it (a fence passed): unlike
    /// [`WebGlTarget::read_rgba`], nothing waits for the GPU.
    pub fn start_read(&self, gl: &Gl) -> Result<PendingRead, WebGlError> {
        let bytes = self.width as i32 * self.height as i32 * 4;
        let buffer = gl.create_buffer().ok_or("WebGL2 could not create a buffer (context lost?)")?;
        gl.bind_buffer(Gl::PIXEL_PACK_BUFFER, Some(&buffer));
        gl.buffer_data_with_i32(Gl::PIXEL_PACK_BUFFER, bytes, Gl::STREAM_READ);
        gl.bind_framebuffer(Gl::FRAMEBUFFER, Some(&self.resolved));
        let read = gl.read_pixels_with_i32(0, 0, self.width as i32, self.height as i32, Gl::RGBA, Gl::UNSIGNED_BYTE, 0);
        gl.bind_framebuffer(Gl::FRAMEBUFFER, None);
        gl.bind_buffer(Gl::PIXEL_PACK_BUFFER, None);
        if let Err(e) = read {
            gl.delete_buffer(Some(&buffer));
            return Err(format!("WebGL2 readPixels failed: {e:?}"));
        }
        Ok(PendingRead { buffer, width: self.width as usize, height: self.height as usize })
    }

    /// The resolved picture as RGBA8 rows (sRGB-encoded), top row first.
    pub fn read_rgba(&self, gl: &Gl) -> Result<Vec<u8>, WebGlError> {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut bottom_up = vec![0u8; w * h * 4];
        gl.bind_framebuffer(Gl::FRAMEBUFFER, Some(&self.resolved));
        let read = gl.read_pixels_with_opt_u8_array(
            0,
            0,
            w as i32,
            h as i32,
            Gl::RGBA,
            Gl::UNSIGNED_BYTE,
            Some(&mut bottom_up),
        );
        gl.bind_framebuffer(Gl::FRAMEBUFFER, None);
        read.map_err(|e| format!("WebGL2 readPixels failed: {e:?}"))?;
        Ok(bottom_up.chunks_exact(w * 4).rev().flatten().copied().collect())
    }
}

/// Draws a [`WebGlTarget`]'s picture into the current viewport of the bound framebuffer (the
/// canvas, inside egui's paint callback, which has set the viewport and the clip's scissor).
pub struct Compositor {
    program: WebGlProgram,
    picture: Option<WebGlUniformLocation>,
    encode: Option<WebGlUniformLocation>,
    vao: WebGlVertexArrayObject,
}

impl Compositor {
    /// Compiles the program.
    pub fn new(gl: &Gl) -> Result<Self, WebGlError> {
        let Program { program, camera_position, .. } = Program::new(gl, COMPOSITE_VERTEX, COMPOSITE_FRAGMENT)?;
        let vao = gl.create_vertex_array().ok_or("WebGL2 could not create a vertex array (context lost?)")?;
        Ok(Self { picture: gl.get_uniform_location(&program, "picture"), encode: camera_position, program, vao })
    }

    /// Draws `target`'s picture, sRGB-encoded, over `width` × `height` pixels with its bottom
    /// left corner at (`left`, `bottom`) in the bound framebuffer (pixel for pixel at the
    /// target's size, smoothly scaled up from a smaller one); leaves no program, vertex array
    /// or texture bound (and the viewport changed).
    pub fn draw(&self, gl: &Gl, target: &WebGlTarget, [left, bottom, width, height]: [i32; 4]) {
        gl.viewport(left, bottom, width, height);
        gl.use_program(Some(&self.program));
        // An sRGB picture samples as linear colour and is encoded here; a linear target holds
        // encoded bytes already.
        let encode = if target.linear { 0.0 } else { 1.0 };
        gl.uniform4fv_with_f32_array(self.encode.as_ref(), &[0.0, 0.0, 0.0, encode]);
        gl.uniform1i(self.picture.as_ref(), 0);
        gl.active_texture(Gl::TEXTURE0);
        gl.bind_texture(Gl::TEXTURE_2D, Some(&target.picture));
        gl.bind_vertex_array(Some(&self.vao));
        gl.disable(Gl::BLEND);
        gl.disable(Gl::DEPTH_TEST);
        gl.disable(Gl::CULL_FACE);
        gl.draw_arrays(Gl::TRIANGLES, 0, 3);
        gl.bind_vertex_array(None);
        gl.bind_texture(Gl::TEXTURE_2D, None);
        gl.use_program(None);
    }
}

/// The programs, the unit meshes, the uploaded file meshes and the per-frame buffers.
pub struct WebGlRenderer {
    mesh_program: Program,
    line_program: Program,
    mesh_vao: WebGlVertexArrayObject,
    line_vao: WebGlVertexArrayObject,
    instances: WebGlBuffer,
    lines: WebGlBuffer,
    primitives: HashMap<MeshKey, GlMesh>,
    files: HashMap<usize, GlMesh>,
    /// Library meshes the GPU had no memory for (left out, not tried again).
    failed: std::collections::HashSet<usize>,
    upload_budget: Option<u64>,
}

/// Points `location` (`components` floats at `offset`) at the bound `ARRAY_BUFFER`.
fn attribute(gl: &Gl, location: u32, components: i32, stride: usize, offset: usize, per_instance: bool) {
    gl.enable_vertex_attrib_array(location);
    gl.vertex_attrib_pointer_with_i32(location, components, Gl::FLOAT, false, stride as i32, offset as i32);
    gl.vertex_attrib_divisor(location, u32::from(per_instance));
}

impl WebGlRenderer {
    /// Compiles the programs and uploads the unit meshes.
    pub fn new(gl: &Gl) -> Result<Self, WebGlError> {
        let mesh_program = Program::new(gl, MESH_VERTEX, MESH_FRAGMENT)?;
        let line_program = Program::new(gl, LINE_VERTEX, LINE_FRAGMENT)?;
        let vao = || gl.create_vertex_array().ok_or("WebGL2 could not create a vertex array (context lost?)");
        let (mesh_vao, line_vao) = (vao()?, vao()?);
        let mut primitives = HashMap::new();
        for (key, mesh) in [
            (MeshKey::Cylinder, MeshData::unit_cylinder()),
            (MeshKey::Cone, MeshData::unit_cone()),
            (MeshKey::Sphere, MeshData::unit_sphere()),
            (MeshKey::Cube, MeshData::unit_cube()),
        ] {
            let made = GlMesh::new(gl, &mesh, true)?.ok_or("WebGL2 has no memory for the unit meshes")?;
            primitives.insert(key, made);
        }
        Ok(Self {
            mesh_program,
            line_program,
            mesh_vao,
            line_vao,
            instances: buffer(gl)?,
            lines: buffer(gl)?,
            primitives,
            files: HashMap::new(),
            failed: Default::default(),
            upload_budget: None,
        })
    }

    /// As [`super::renderer::SceneRenderer::set_upload_budget`].
    pub fn set_upload_budget(&mut self, bytes: Option<u64>) {
        self.upload_budget = upload_budget(bytes);
    }

    /// Whether a mesh is still being uploaded (a frame drawn now leaves it out).
    pub fn uploading(&self) -> bool {
        self.files.values().any(|m| m.left > 0)
    }

    /// How many of the scene's mesh files the GPU had no memory for (drawn without them).
    pub fn failed_meshes(&self) -> usize {
        self.failed.len()
    }

    /// Drops the buffers of library meshes `indices`.
    pub fn forget(&mut self, gl: &Gl, indices: &[usize]) {
        for i in indices {
            self.failed.remove(i);
            if let Some(mesh) = self.files.remove(i) {
                mesh.delete(gl);
            }
        }
    }

    /// Uploads what `scene` needs (within the budget) and draws it into `target`, cleared to
    /// [`BACKGROUND`]; leaves the canvas's framebuffer bound and no program or vertex array.
    pub fn draw(
        &mut self,
        gl: &Gl,
        target: &WebGlTarget,
        scene: &Scene,
        library: &MeshLibrary,
        camera: &OrbitCamera,
    ) -> Result<(), WebGlError> {
        let list = self.prepare(gl, target, scene, library, camera)?;
        self.draw_list(gl, target, &list);
        Ok(())
    }

    /// Uploads what `scene` needs (within the budget) and returns its draws into `target`, for
    /// [`WebGlRenderer::draw_list`] now or later (a file mesh forgotten in between is left out).
    pub fn prepare(
        &mut self,
        gl: &Gl,
        target: &WebGlTarget,
        scene: &Scene,
        library: &MeshLibrary,
        camera: &OrbitCamera,
    ) -> Result<DrawList, WebGlError> {
        self.upload_meshes(gl, scene, library)?;
        let aspect = f64::from(target.width) / f64::from(target.height);
        // An sRGB target: the shaders write linear colour; a linear one: they encode it.
        Ok(DrawList::new(scene, camera, aspect, target.linear))
    }

    /// Draws `list` (from [`WebGlRenderer::prepare`] for `target`) into `target`, cleared to
    /// [`BACKGROUND`]; leaves the canvas's framebuffer bound and no program or vertex array.
    pub fn draw_list(&self, gl: &Gl, target: &WebGlTarget, list: &DrawList) {
        gl.bind_framebuffer(Gl::FRAMEBUFFER, Some(&target.draw));
        gl.viewport(0, 0, target.width as i32, target.height as i32);
        gl.disable(Gl::SCISSOR_TEST);
        gl.color_mask(true, true, true, true);
        gl.depth_mask(true);
        let [r, g, b, a] = BACKGROUND;
        let encode = |c: f64| if target.linear { super::draw_list::srgb_encode(c) } else { c };
        gl.clear_color(encode(r) as f32, encode(g) as f32, encode(b) as f32, a as f32);
        gl.clear_depth(1.0);
        gl.clear(Gl::COLOR_BUFFER_BIT | Gl::DEPTH_BUFFER_BIT);
        gl.enable(Gl::DEPTH_TEST);
        gl.depth_func(Gl::LEQUAL);

        if !list.lines.is_empty() {
            self.line_program.use_with(gl, list);
            gl.bind_vertex_array(Some(&self.line_vao));
            gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&self.lines));
            gl.buffer_data_with_u8_array(Gl::ARRAY_BUFFER, bytemuck::cast_slice(&list.lines), Gl::STREAM_DRAW);
            let stride = std::mem::size_of::<LineVertex>();
            attribute(gl, 0, 3, stride, 0, false);
            attribute(gl, 1, 4, stride, 12, false);
            gl.enable(Gl::BLEND);
            gl.blend_func_separate(Gl::SRC_ALPHA, Gl::ONE_MINUS_SRC_ALPHA, Gl::ONE, Gl::ONE_MINUS_SRC_ALPHA);
            gl.disable(Gl::CULL_FACE);
            gl.draw_arrays(Gl::LINES, 0, list.lines.len() as i32);
        }
        if !list.instances.is_empty() {
            self.mesh_program.use_with(gl, list);
            gl.bind_vertex_array(Some(&self.mesh_vao));
            gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&self.instances));
            gl.buffer_data_with_u8_array(Gl::ARRAY_BUFFER, bytemuck::cast_slice(&list.instances), Gl::STREAM_DRAW);
            // Opaque meshes are not culled (URDF meshes often have inconsistent winding);
            // translucent ones are blended without writing depth, back faces culled.
            gl.disable(Gl::BLEND);
            gl.disable(Gl::CULL_FACE);
            self.draw_batches(gl, &list.opaque);
            gl.enable(Gl::BLEND);
            gl.blend_func_separate(Gl::SRC_ALPHA, Gl::ONE_MINUS_SRC_ALPHA, Gl::ONE, Gl::ONE_MINUS_SRC_ALPHA);
            gl.depth_mask(false);
            gl.enable(Gl::CULL_FACE);
            gl.cull_face(Gl::BACK);
            self.draw_batches(gl, &list.translucent);
        }
        gl.bind_vertex_array(None);
        gl.bind_buffer(Gl::ARRAY_BUFFER, None);
        gl.use_program(None);
        gl.depth_mask(true);
        gl.disable(Gl::DEPTH_TEST);
        gl.disable(Gl::CULL_FACE);
        if target.samples > 1 {
            gl.bind_framebuffer(Gl::READ_FRAMEBUFFER, Some(&target.draw));
            gl.bind_framebuffer(Gl::DRAW_FRAMEBUFFER, Some(&target.resolved));
            let (w, h) = (target.width as i32, target.height as i32);
            gl.blit_framebuffer(0, 0, w, h, 0, 0, w, h, Gl::COLOR_BUFFER_BIT, Gl::NEAREST);
        }
        gl.bind_framebuffer(Gl::FRAMEBUFFER, None);
    }

    /// Instance attributes from the batch's first instance (WebGL2 has no base instance),
    /// the mesh's own vertices, one instanced draw per batch.
    fn draw_batches(&self, gl: &Gl, batches: &[Batch]) {
        let stride = std::mem::size_of::<MeshInstance>();
        for &Batch { mesh, first, count } in batches {
            let gpu = match mesh {
                MeshKey::File(i) => self.files.get(&i),
                other => self.primitives.get(&other),
            };
            let Some(gpu) = gpu.filter(|m| m.left == 0) else { continue };
            gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&gpu.vertices));
            let vertex = std::mem::size_of::<MeshVertex>();
            attribute(gl, 0, 3, vertex, 0, false);
            attribute(gl, 1, 3, vertex, 12, false);
            gl.bind_buffer(Gl::ARRAY_BUFFER, Some(&self.instances));
            let base = first as usize * stride;
            for k in 0..9 {
                attribute(gl, 2 + k as u32, 4, stride, base + 16 * k, true);
            }
            gl.bind_buffer(Gl::ELEMENT_ARRAY_BUFFER, Some(&gpu.indices));
            gl.draw_elements_instanced_with_i32(
                Gl::TRIANGLES,
                gpu.index_count as i32,
                Gl::UNSIGNED_INT,
                0,
                count as i32,
            );
        }
    }

    /// Makes buffers for the file meshes `scene` draws and goes on with big uploads.
    fn upload_meshes(&mut self, gl: &Gl, scene: &Scene, library: &MeshLibrary) -> Result<(), WebGlError> {
        for item in scene.opaque.iter().chain(&scene.translucent) {
            if let MeshKey::File(i) = item.mesh
                && !self.files.contains_key(&i)
                && !self.failed.contains(&i)
                && let Some(mesh) = library.mesh(i)
            {
                let big = uploads_in_chunks(mesh, self.upload_budget);
                match GlMesh::new(gl, mesh, !big)? {
                    Some(made) => {
                        self.files.insert(i, made);
                    }
                    None => {
                        self.failed.insert(i);
                    }
                }
            }
        }
        let Some(budget) = self.upload_budget else { return Ok(()) };
        let pending: Vec<usize> = self.files.iter().filter(|(_, m)| m.left > 0).map(|(&i, _)| i).collect();
        let files = &mut self.files;
        let gone = share_upload_budget(pending, budget, |i, left| match (files.get_mut(&i), library.mesh(i)) {
            (Some(gpu), Some(mesh)) => gpu.upload(gl, mesh, left),
            _ => None,
        });
        for i in gone {
            if let Some(mesh) = self.files.remove(&i) {
                mesh.delete(gl);
            }
        }
        Ok(())
    }
}
