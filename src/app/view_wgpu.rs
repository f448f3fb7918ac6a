//! The view's wgpu side (native, and the WebGPU page): `render::renderer::SceneRenderer` draws
//! into the renderer's own offscreen target (depth, MSAA), which egui shows as a native texture.

use eframe::egui;
use eframe::egui_wgpu::RenderState;

use super::viewport::{UPLOAD_BYTES_PER_FRAME, ViewFrame};
use crate::render::renderer::SceneRenderer;
use crate::render::target::{OffscreenTarget, PendingReadback};
use crate::render::wgpu;

/// wgpu resources of the view.
pub struct WgpuView {
    renderer: SceneRenderer,
    format: wgpu::TextureFormat,
    samples: u32,
    target: Option<(OffscreenTarget, egui::TextureId)>,
    /// A PNG of the next drawn frame was asked for.
    png_requested: bool,
    /// The copy of a drawn frame on its way back.
    readback: Option<PendingReadback>,
}

impl WgpuView {
    /// Pipelines on eframe's device, drawing with `samples` (1 or 4) per pixel, and the
    /// backend's name.
    pub fn new(render_state: &RenderState, samples: u32) -> (Self, String) {
        let format = OffscreenTarget::display_format(&render_state.adapter);
        let mut renderer = SceneRenderer::new(&render_state.device, format, samples);
        renderer.set_upload_budget(Some(UPLOAD_BYTES_PER_FRAME));
        let backend = match render_state.adapter.get_info().backend {
            wgpu::Backend::BrowserWebGpu => "webgpu".to_owned(),
            other => format!("{other:?}").to_lowercase(),
        };
        let view = Self { renderer, format, samples, target: None, png_requested: false, readback: None };
        (view, backend)
    }

    /// Drops the GPU buffers of freed library meshes.
    pub fn forget_meshes(&mut self, indices: &[usize]) {
        self.renderer.forget(indices);
    }

    /// Asks for a PNG of the next frame drawn.
    pub fn request_png(&mut self) {
        if self.readback.is_none() {
            self.png_requested = true;
        }
    }

    /// The PNG asked for, once the GPU has copied it back.
    pub fn poll_png(&mut self, render_state: &RenderState) -> Option<Result<Vec<u8>, String>> {
        let pending = self.readback.as_ref()?;
        // Runs the map callback where wgpu must (native); on WebGPU the browser does.
        let _ = render_state.device.poll(wgpu::PollType::Poll);
        let result = pending.finish()?;
        let (width, height) = (pending.width, pending.height);
        self.readback = None;
        Some(result.map_err(|e| e.to_string()).and_then(|rgba| {
            let image = crate::render::RenderedImage { width, height, rgba, missing_meshes: Vec::new() };
            image.png().map_err(|e| e.to_string())
        }))
    }

    /// Draws `view` and shows it in its rectangle.
    pub fn draw(&mut self, ui: &egui::Ui, render_state: &RenderState, view: &ViewFrame<'_>) -> Result<(), String> {
        let (width, height) = (view.width, view.height);
        let device = &render_state.device;
        let resize = self.target.as_ref().is_none_or(|(t, _)| t.width != width || t.height != height);
        if resize {
            let target = OffscreenTarget::with_format(device, width, height, self.samples, self.format)
                .map_err(|e| e.to_string())?;
            let mut egui_renderer = render_state.renderer.write();
            let id = match self.target.take() {
                Some((_, id)) => {
                    egui_renderer.update_egui_texture_from_wgpu_texture(
                        device,
                        &target.display_view,
                        wgpu::FilterMode::Linear,
                        id,
                    );
                    id
                }
                None => egui_renderer.register_native_texture(device, &target.display_view, wgpu::FilterMode::Linear),
            };
            self.target = Some((target, id));
        }
        let Some((target, texture)) = &self.target else { return Ok(()) };
        let aspect = f64::from(width) / f64::from(height);
        let frame = self.renderer.prepare(device, &render_state.queue, view.scene, view.library, view.camera, aspect);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("jaclab view") });
        self.renderer.encode_pass(&mut encoder, target, &frame);
        render_state.queue.submit([encoder.finish()]);
        // A big mesh goes to the GPU a slice per frame (it is drawn once it is all there).
        if self.renderer.uploading() {
            ui.ctx().request_repaint();
        }
        // The PNG waits for every mesh to be on the GPU.
        if self.png_requested && !self.renderer.uploading() {
            self.png_requested = false;
            self.readback = Some(target.start_readback(device, &render_state.queue));
        }
        if self.readback.is_some() {
            ui.ctx().request_repaint();
        }
        ui.painter().image(
            *texture,
            view.rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            egui::Color32::WHITE,
        );
        Ok(())
    }
}
