//! The long-lived scene renderer: it owns the pipelines, the unit meshes and the uploaded file
//! meshes; each frame it takes a [`Scene`] and a camera and records draws into a render pass.
//! Everything stays within WebGL2-level limits (uniform + vertex + index buffers, instancing),
//! so wgpu's GL backend runs it natively.

use std::collections::HashMap;

use wgpu::util::DeviceExt;

use super::camera::OrbitCamera;
use super::draw_list::{
    BACKGROUND as BACKGROUND_RGBA, Batch, DrawList, MeshBuffer, mesh_bytes, share_upload_budget, upload_budget,
    upload_chunks, uploads_in_chunks,
};
use super::gpu_types::{Globals, LineVertex, MeshInstance, MeshVertex};
use super::mesh::MeshData;
use super::scene::{MeshKey, MeshLibrary, Scene};
use super::target::{DEPTH_FORMAT, OffscreenTarget};

/// The WGSL sources, each with the shared globals prepended (validated by a naga test).
pub const MESH_SHADER: &str =
    concat!(include_str!("../../shaders/globals.wgsl"), include_str!("../../shaders/mesh.wgsl"));
/// Line shader source.
pub const LINE_SHADER: &str =
    concat!(include_str!("../../shaders/globals.wgsl"), include_str!("../../shaders/lines.wgsl"));

/// The clear colour behind the robot ([`super::draw_list::BACKGROUND`]).
pub const BACKGROUND: wgpu::Color =
    wgpu::Color { r: BACKGROUND_RGBA[0], g: BACKGROUND_RGBA[1], b: BACKGROUND_RGBA[2], a: BACKGROUND_RGBA[3] };

struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    /// Bytes still to write (vertices, then indices) when the mesh is uploaded over several
    /// frames; 0 once it can be drawn.
    left: u64,
}

impl GpuMesh {
    /// Buffers for `mesh`, filled later by [`SceneRenderer::prepare`] within its budget.
    fn empty(device: &wgpu::Device, mesh: &MeshData) -> Self {
        let (vertices, indices) = mesh_bytes(mesh);
        let buffer = |label, size: usize, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size as u64,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        Self {
            vertices: buffer("mesh vertices", vertices.len(), wgpu::BufferUsages::VERTEX),
            indices: buffer("mesh indices", indices.len(), wgpu::BufferUsages::INDEX),
            index_count: mesh.indices.len() as u32,
            left: (vertices.len() + indices.len()) as u64,
        }
    }

    /// Writes up to `budget` more bytes of `mesh`; returns the bytes written, or `None` when
    /// `mesh` is not the one these buffers were made for (freed meanwhile).
    fn upload(&mut self, queue: &wgpu::Queue, mesh: &MeshData, budget: u64) -> Option<u64> {
        let (vertices, indices) = (&self.vertices, &self.indices);
        upload_chunks(mesh, self.index_count, &mut self.left, budget, |buffer, at, bytes| {
            let buffer = match buffer {
                MeshBuffer::Vertices => vertices,
                MeshBuffer::Indices => indices,
            };
            queue.write_buffer(buffer, at, bytes);
        })
    }

    fn new(device: &wgpu::Device, mesh: &MeshData) -> Self {
        Self {
            vertices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("mesh vertices"),
                contents: bytemuck::cast_slice(&mesh.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            }),
            indices: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("mesh indices"),
                contents: bytemuck::cast_slice(&mesh.indices),
                usage: wgpu::BufferUsages::INDEX,
            }),
            index_count: mesh.indices.len() as u32,
            left: 0,
        }
    }
}

/// Buffers of one prepared frame.
pub struct PreparedFrame {
    instances: Option<wgpu::Buffer>,
    /// Opaque then translucent batches.
    opaque: Vec<Batch>,
    translucent: Vec<Batch>,
    lines: Option<(wgpu::Buffer, u32)>,
}

/// The pipelines for one sample count.
struct Pipelines {
    sample_count: u32,
    opaque: wgpu::RenderPipeline,
    translucent: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
}

/// Pipelines and meshes for drawing scenes.
pub struct SceneRenderer {
    /// For each sample count it draws with (the first is the default).
    pipelines: Vec<Pipelines>,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    primitives: HashMap<MeshKey, GpuMesh>,
    files: HashMap<usize, GpuMesh>,
    /// Bytes of mesh data uploaded per [`SceneRenderer::prepare`] (`None`: all at once).
    upload_budget: Option<u64>,
    encode_gamma: bool,
}

const MESH_ATTRIBUTES: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 9] = wgpu::vertex_attr_array![
    2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
    6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4, 10 => Float32x4
];
const LINE_ATTRIBUTES: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];

/// Depth test `≤` against the target's depth buffer, writing depth when `write`.
fn depth_state(write: bool) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(wgpu::CompareFunction::LessEqual),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

impl SceneRenderer {
    /// Pipelines for colour `format` and `sample_count` (1 or 4).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        Self::with_sample_counts(device, format, &[sample_count])
    }

    /// Pipelines for colour `format` and each of `sample_counts` (1 or 4; a target of any of
    /// them can be drawn into: the app's view on a software renderer draws a moving view with
    /// one sample: `app::render_quality`).
    pub fn with_sample_counts(device: &wgpu::Device, format: wgpu::TextureFormat, sample_counts: &[u32]) -> Self {
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<Globals>() as u64),
                },
                count: None,
            }],
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &bind_group_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let mesh_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("mesh.wgsl"),
            source: wgpu::ShaderSource::Wgsl(MESH_SHADER.into()),
        });
        let line_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lines.wgsl"),
            source: wgpu::ShaderSource::Wgsl(LINE_SHADER.into()),
        });
        let pipelines_for = |sample_count: u32| {
            let multisample =
                wgpu::MultisampleState { count: sample_count, mask: !0, alpha_to_coverage_enabled: false };
            let mesh_buffers = [
                Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<MeshVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &MESH_ATTRIBUTES,
                }),
                Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<MeshInstance>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &INSTANCE_ATTRIBUTES,
                }),
            ];
            let mesh_pipeline = |label, blend, depth_write_enabled, cull_mode| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&layout),
                    vertex: wgpu::VertexState {
                        module: &mesh_module,
                        entry_point: Some("vs_main"),
                        compilation_options: Default::default(),
                        buffers: &mesh_buffers,
                    },
                    fragment: Some(wgpu::FragmentState {
                        module: &mesh_module,
                        entry_point: Some("fs_main"),
                        compilation_options: Default::default(),
                        targets: &[Some(wgpu::ColorTargetState { format, blend, write_mask: wgpu::ColorWrites::ALL })],
                    }),
                    primitive: wgpu::PrimitiveState { cull_mode, ..Default::default() },
                    depth_stencil: Some(depth_state(depth_write_enabled)),
                    multisample,
                    multiview_mask: None,
                    cache: None,
                })
            };
            // Opaque meshes are not culled: URDF meshes often have inconsistent winding.
            // (No blend state at all: a REPLACE blend is still a blend to a renderer on the CPU.)
            let opaque_pipeline = mesh_pipeline("opaque meshes", None, true, None);
            let translucent_pipeline = mesh_pipeline(
                "translucent meshes",
                Some(wgpu::BlendState::ALPHA_BLENDING),
                false,
                Some(wgpu::Face::Back),
            );
            let line_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("lines"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &line_module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<LineVertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &LINE_ATTRIBUTES,
                    })],
                },
                fragment: Some(wgpu::FragmentState {
                    module: &line_module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                primitive: wgpu::PrimitiveState { topology: wgpu::PrimitiveTopology::LineList, ..Default::default() },
                depth_stencil: Some(depth_state(true)),
                multisample,
                multiview_mask: None,
                cache: None,
            });
            Pipelines { sample_count, opaque: opaque_pipeline, translucent: translucent_pipeline, lines: line_pipeline }
        };
        let pipelines = sample_counts.iter().map(|&n| pipelines_for(n)).collect();
        let primitives = [
            (MeshKey::Cylinder, MeshData::unit_cylinder()),
            (MeshKey::Cone, MeshData::unit_cone()),
            (MeshKey::Sphere, MeshData::unit_sphere()),
            (MeshKey::Cube, MeshData::unit_cube()),
        ]
        .into_iter()
        .map(|(key, mesh)| (key, GpuMesh::new(device, &mesh)))
        .collect();
        Self {
            pipelines,
            globals,
            bind_group,
            primitives,
            files: HashMap::new(),
            upload_budget: None,
            // A non-sRGB target gets sRGB-encoded colour from the shaders themselves.
            encode_gamma: !format.is_srgb(),
        }
    }

    /// Uploads a mesh file of more than `bytes` (rounded down to a multiple of 4, at least 4)
    /// over several [`SceneRenderer::prepare`] calls, `bytes` per call, and draws it once it
    /// is all there; `None` (the default, for one-frame pictures) uploads every mesh at once.
    pub fn set_upload_budget(&mut self, bytes: Option<u64>) {
        self.upload_budget = upload_budget(bytes);
    }

    /// Whether a mesh is still being uploaded (a frame drawn now leaves it out).
    pub fn uploading(&self) -> bool {
        self.files.values().any(|m| m.left > 0)
    }

    /// Drops the GPU buffers of library meshes `indices` (freed by
    /// [`MeshLibrary::release_uploads_except`]).
    pub fn forget(&mut self, indices: &[usize]) {
        for i in indices {
            self.files.remove(i);
        }
    }

    /// Uploads the frame's globals, instances and lines (and any file mesh not yet on the GPU).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        library: &MeshLibrary,
        camera: &OrbitCamera,
        aspect: f64,
    ) -> PreparedFrame {
        let list = DrawList::new(scene, camera, aspect, self.encode_gamma);
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&list.globals));

        for item in scene.opaque.iter().chain(&scene.translucent) {
            if let MeshKey::File(i) = item.mesh
                && !self.files.contains_key(&i)
                && let Some(mesh) = library.mesh(i)
            {
                let big = uploads_in_chunks(mesh, self.upload_budget);
                self.files.insert(i, if big { GpuMesh::empty(device, mesh) } else { GpuMesh::new(device, mesh) });
            }
        }
        if let Some(budget) = self.upload_budget {
            let pending: Vec<usize> = self.files.iter().filter(|(_, m)| m.left > 0).map(|(&i, _)| i).collect();
            let files = &mut self.files;
            let gone = share_upload_budget(pending, budget, |i, left| match (files.get_mut(&i), library.mesh(i)) {
                (Some(gpu), Some(mesh)) => gpu.upload(queue, mesh, left),
                _ => None,
            });
            for i in gone {
                self.files.remove(&i);
            }
        }
        let DrawList { instances, opaque, translucent, lines: line_vertices, .. } = list;
        let instances = (!instances.is_empty()).then(|| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("instances"),
                contents: bytemuck::cast_slice(&instances),
                usage: wgpu::BufferUsages::VERTEX,
            })
        });
        let lines = (!line_vertices.is_empty()).then(|| {
            (
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("lines"),
                    contents: bytemuck::cast_slice(&line_vertices),
                    usage: wgpu::BufferUsages::VERTEX,
                }),
                line_vertices.len() as u32,
            )
        });
        PreparedFrame { instances, opaque, translucent, lines }
    }

    /// Records a pass that clears `target` to [`BACKGROUND`] and draws `frame` into it.
    pub fn encode_pass(&self, encoder: &mut wgpu::CommandEncoder, target: &OffscreenTarget, frame: &PreparedFrame) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("jaclab scene"),
            color_attachments: &[Some(target.color_attachment(BACKGROUND))],
            depth_stencil_attachment: Some(target.depth_attachment()),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.render(&mut pass, frame, target.sample_count);
    }

    /// Records the frame's draws (grid, opaque meshes, translucent meshes) into a pass whose
    /// target has `sample_count` samples (one the renderer was made for; else nothing).
    pub fn render<'pass>(
        &'pass self,
        pass: &mut wgpu::RenderPass<'pass>,
        frame: &'pass PreparedFrame,
        sample_count: u32,
    ) {
        let Some(pipelines) = self.pipelines.iter().find(|p| p.sample_count == sample_count) else { return };
        pass.set_bind_group(0, &self.bind_group, &[]);
        if let Some((buffer, count)) = &frame.lines {
            pass.set_pipeline(&pipelines.lines);
            pass.set_vertex_buffer(0, buffer.slice(..));
            pass.draw(0..*count, 0..1);
        }
        let Some(instances) = &frame.instances else { return };
        pass.set_vertex_buffer(1, instances.slice(..));
        for (pipeline, batches) in [(&pipelines.opaque, &frame.opaque), (&pipelines.translucent, &frame.translucent)] {
            pass.set_pipeline(pipeline);
            for &Batch { mesh: key, first, count } in batches {
                let mesh = match key {
                    MeshKey::File(i) => self.files.get(&i),
                    other => self.primitives.get(&other),
                };
                let Some(mesh) = mesh.filter(|m| m.left == 0) else { continue };
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, first..first + count);
            }
        }
    }
}
