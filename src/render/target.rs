//! The offscreen render target: a colour texture (plus a multisampled one when MSAA is on) and
//! a depth buffer. The CLI reads it back into a PNG; the app's egui callback samples it.

use super::RenderError;

/// Colour format of every target (sRGB, so shaders output linear colour).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The format egui samples the colour texture as (same bytes, no sRGB decode).
pub const DISPLAY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Depth format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;

/// A colour + depth target of a fixed size and sample count.
pub struct OffscreenTarget {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// 1 (snapshot mode) or 4.
    pub sample_count: u32,
    /// [`COLOR_FORMAT`], or [`DISPLAY_FORMAT`] where sRGB views are unavailable.
    pub format: wgpu::TextureFormat,
    /// The resolved colour texture.
    pub color: wgpu::Texture,
    /// Its view.
    pub color_view: wgpu::TextureView,
    /// The same texels viewed as plain `Rgba8Unorm` (gamma-encoded values), which is what egui
    /// expects of a native texture.
    pub display_view: wgpu::TextureView,
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

impl OffscreenTarget {
    /// A target of `width` × `height` with `sample_count` 1 or 4, in [`COLOR_FORMAT`].
    pub fn new(device: &wgpu::Device, width: u32, height: u32, sample_count: u32) -> Result<Self, RenderError> {
        Self::with_format(device, width, height, sample_count, COLOR_FORMAT)
    }

    /// The colour format for a display target on `device`: [`COLOR_FORMAT`] (with a
    /// [`DISPLAY_FORMAT`] view for egui) where texture views may reinterpret formats, else
    /// [`DISPLAY_FORMAT`] itself, into which the shaders write sRGB-encoded colour (a native GL
    /// adapter).
    pub fn display_format(adapter: &wgpu::Adapter) -> wgpu::TextureFormat {
        if adapter.get_downlevel_capabilities().flags.contains(wgpu::DownlevelFlags::VIEW_FORMATS) {
            COLOR_FORMAT
        } else {
            DISPLAY_FORMAT
        }
    }

    /// A target in `format` ([`COLOR_FORMAT`] or [`DISPLAY_FORMAT`]).
    pub fn with_format(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        sample_count: u32,
        format: wgpu::TextureFormat,
    ) -> Result<Self, RenderError> {
        let max = device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::BadSize { width, height, max });
        }
        if sample_count != 1 && sample_count != 4 {
            return Err(RenderError::BadSampleCount { sample_count });
        }
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label, format, samples, usage, view_formats: &[wgpu::TextureFormat]| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats,
            })
        };
        let srgb = format.is_srgb();
        let color = texture(
            "jaclab colour",
            format,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            if srgb { &[DISPLAY_FORMAT] } else { &[] },
        );
        let color_view = color.create_view(&wgpu::TextureViewDescriptor::default());
        let display_view = if srgb {
            color.create_view(&wgpu::TextureViewDescriptor { format: Some(DISPLAY_FORMAT), ..Default::default() })
        } else {
            color.create_view(&wgpu::TextureViewDescriptor::default())
        };
        let msaa_view = (sample_count > 1).then(|| {
            texture("jaclab msaa", format, sample_count, wgpu::TextureUsages::RENDER_ATTACHMENT, &[])
                .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let depth_view =
            texture("jaclab depth", DEPTH_FORMAT, sample_count, wgpu::TextureUsages::RENDER_ATTACHMENT, &[])
                .create_view(&wgpu::TextureViewDescriptor::default());
        Ok(Self { width, height, sample_count, format, color, color_view, display_view, msaa_view, depth_view })
    }

    /// The colour attachment (rendering into the MSAA texture and resolving, when on), cleared
    /// to the linear colour `clear` (sRGB-encoded here when the target is not sRGB).
    pub fn color_attachment(&self, clear: wgpu::Color) -> wgpu::RenderPassColorAttachment<'_> {
        let encode = super::draw_list::srgb_encode;
        let clear = if self.format.is_srgb() {
            clear
        } else {
            wgpu::Color { r: encode(clear.r), g: encode(clear.g), b: encode(clear.b), a: clear.a }
        };
        let (view, resolve_target) = match &self.msaa_view {
            Some(msaa) => (msaa, Some(&self.color_view)),
            None => (&self.color_view, None),
        };
        wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
        }
    }

    /// The depth attachment, cleared to far.
    pub fn depth_attachment(&self) -> wgpu::RenderPassDepthStencilAttachment<'_> {
        wgpu::RenderPassDepthStencilAttachment {
            view: &self.depth_view,
            depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
            stencil_ops: None,
        }
    }

    /// Copies the colour texture back as tightly packed RGBA8 rows (top row first), waiting
    /// for the GPU (native only: a browser cannot block).
    pub fn read_rgba(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Vec<u8>, RenderError> {
        let pending = self.start_readback(device, queue);
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback { reason: e.to_string() })?;
        pending.finish().unwrap_or_else(|| Err(RenderError::Readback { reason: "the copy never finished".to_owned() }))
    }

    /// Starts copying the colour texture back without waiting; poll the result with
    /// [`PendingReadback::finish`] on later frames (the app does this, native and on the web).
    pub fn start_readback(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> PendingReadback {
        let unpadded = self.width * 4;
        let padded = unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("jaclab readback"),
            size: u64::from(padded) * u64::from(self.height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
        encoder.copy_texture_to_buffer(
            self.color.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded), rows_per_image: None },
            },
            wgpu::Extent3d { width: self.width, height: self.height, depth_or_array_layers: 1 },
        );
        queue.submit([encoder.finish()]);
        let state = std::sync::Arc::new(std::sync::Mutex::new(None));
        let sink = std::sync::Arc::clone(&state);
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |result| {
            if let Ok(mut slot) = sink.lock() {
                *slot = Some(result.map_err(|e| e.to_string()));
            }
        });
        PendingReadback { buffer, width: self.width, height: self.height, padded, state }
    }
}

/// A colour readback on its way from the GPU.
pub struct PendingReadback {
    buffer: wgpu::Buffer,
    /// Width of the image.
    pub width: u32,
    /// Height of the image.
    pub height: u32,
    padded: u32,
    state: std::sync::Arc<std::sync::Mutex<Option<Result<(), String>>>>,
}

impl PendingReadback {
    /// The RGBA8 rows (top first) once the copy is done, `None` while it is still running.
    pub fn finish(&self) -> Option<Result<Vec<u8>, RenderError>> {
        let outcome = self.state.lock().ok()?.clone()?;
        let read = || -> Result<Vec<u8>, RenderError> {
            outcome.map_err(|reason| RenderError::Readback { reason })?;
            let unpadded = (self.width * 4) as usize;
            let data = self
                .buffer
                .slice(..)
                .get_mapped_range()
                .map_err(|e| RenderError::Readback { reason: e.to_string() })?;
            let mut pixels = Vec::with_capacity(unpadded * self.height as usize);
            for row in data.chunks(self.padded as usize) {
                pixels.extend_from_slice(&row[..unpadded]);
            }
            drop(data);
            self.buffer.unmap();
            Ok(pixels)
        };
        Some(read())
    }
}
