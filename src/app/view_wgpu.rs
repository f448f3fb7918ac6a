//! The view's wgpu side (native, and the WebGPU page): `render::renderer::SceneRenderer` draws
//! into the renderer's own offscreen target (depth, MSAA), and an egui paint callback copies
//! that picture into egui's pass where egui lays out the view (`render::blit`, no blending:
//! cheaper per pixel than egui's own image shader, which matters where the browser renders in
//! software).

use eframe::egui;
use eframe::egui_wgpu::{self, RenderState};

use super::view_frame::{Held, LastPicture, TargetSize, Targets, UPLOAD_BYTES_PER_FRAME, ViewFrame};
use crate::render::blit::Blit;
use crate::render::renderer::SceneRenderer;
use crate::render::target::{OffscreenTarget, PendingReadback};
use crate::render::wgpu;

/// wgpu resources of the view.
pub struct WgpuView {
    renderer: SceneRenderer,
    format: wgpu::TextureFormat,
    samples: u32,
    /// The targets (the shown one and the other size's), each with what the paint callback
    /// copies from it.
    targets: Targets<Bound>,
    /// The copy onto egui's pass (in eframe's output format).
    blit: Blit,
    /// A PNG of the next drawn frame was asked for.
    png_requested: bool,
    /// The copy of a drawn frame on its way back.
    readback: Option<PendingReadback>,
}

/// A target and the blit's binding of its picture.
type Bound = (OffscreenTarget, wgpu::BindGroup);

impl WgpuView {
    /// Pipelines on eframe's device, drawing with `samples` (1 or 4) per pixel; the backend's
    /// name; whether the adapter renders on the CPU (a fallback adapter on the web:
    /// SwiftShader; llvmpipe or lavapipe natively). There the target is not sRGB (the shaders
    /// encode): SwiftShader's writing and resolving of sRGB samples costs more than the
    /// drawing itself (benches/README.md).
    pub fn new(render_state: &RenderState, samples: u32) -> (Self, String, bool) {
        let info = render_state.adapter.get_info();
        let software = info.device_type == wgpu::DeviceType::Cpu;
        let format = if software {
            crate::render::target::DISPLAY_FORMAT
        } else {
            OffscreenTarget::display_format(&render_state.adapter)
        };
        // A reduced picture of a moving view is drawn with one sample (render_quality).
        let counts: &[u32] = if samples > 1 { &[samples, 1] } else { &[samples] };
        let mut renderer = SceneRenderer::with_sample_counts(&render_state.device, format, counts);
        renderer.set_upload_budget(Some(UPLOAD_BYTES_PER_FRAME));
        let backend = match info.backend {
            wgpu::Backend::BrowserWebGpu => "webgpu".to_owned(),
            other => format!("{other:?}").to_lowercase(),
        };
        let blit = Blit::new(&render_state.device, render_state.target_format);
        let view =
            Self { renderer, format, samples, targets: Targets::default(), blit, png_requested: false, readback: None };
        (view, backend, software)
    }

    /// Drops the GPU buffers of freed library meshes.
    pub fn forget_meshes(&mut self, indices: &[usize]) {
        self.renderer.forget(indices);
    }

    /// A PNG has been asked for and not yet drawn.
    pub fn png_pending(&self) -> bool {
        self.png_requested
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
            image.png_quick().map_err(|e| e.to_string())
        }))
    }

    /// Draws `view` into `held` unless it holds that picture already (and no mesh is still
    /// arriving, and no PNG is asked for).
    fn render(
        renderer: &mut SceneRenderer,
        render_state: &RenderState,
        held: &mut Held<Bound>,
        view: &ViewFrame<'_>,
        png: bool,
    ) {
        if png || renderer.uploading() || !held.picture.is(view) {
            held.picture.set(view);
            let aspect = f64::from(view.width) / f64::from(view.height);
            let (device, queue) = (&render_state.device, &render_state.queue);
            let frame = renderer.prepare(device, queue, &view.drawn_scene(), view.library, view.camera, aspect);
            let mut encoder =
                device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("jaclab view") });
            renderer.encode_pass(&mut encoder, &held.target.0, &frame);
            queue.submit([encoder.finish()]);
            // A picture drawn while a mesh is still arriving lacks it: not kept as the view's
            // (the other target is not drawn again when the upload ends).
            if renderer.uploading() {
                held.picture = LastPicture::default();
            }
        }
    }

    /// Draws `view` into the target that is not shown, and leaves it there: the first draw of
    /// a size (a moving view's reduced picture) done before it is needed (`Viewport::warm`).
    pub fn warm(&mut self, render_state: &RenderState, view: &ViewFrame<'_>) -> Result<(), String> {
        let size = view.target_size(self.samples);
        let device = &render_state.device;
        let make = || make_target(device, &self.blit, self.format, size);
        if let Some(held) = self.targets.other(size, make, drop)? {
            Self::render(&mut self.renderer, render_state, held, view, false);
        }
        Ok(())
    }

    /// Draws `view` and shows it in its rectangle.
    pub fn draw(&mut self, ui: &egui::Ui, render_state: &RenderState, view: &ViewFrame<'_>) -> Result<(), String> {
        let size = view.target_size(self.samples);
        let device = &render_state.device;
        let make = || make_target(device, &self.blit, self.format, size);
        let held = self.targets.show(size, make, drop)?;
        Self::render(&mut self.renderer, render_state, held, view, self.png_requested);
        // A big mesh goes to the GPU a slice per frame (it is drawn once it is all there).
        if self.renderer.uploading() {
            ui.ctx().request_repaint();
        }
        let (target, bound) = &held.target;
        // The PNG waits for every mesh to be on the GPU.
        if self.png_requested && !self.renderer.uploading() {
            self.png_requested = false;
            self.readback = Some(target.start_readback(device, &render_state.queue));
        }
        if self.readback.is_some() {
            ui.ctx().request_repaint();
        }
        let copy = ViewCopy { blit: self.blit.clone(), bound: bound.clone() };
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(view.rect, copy));
        Ok(())
    }
}

/// A new target of `size` (width, height, samples) and the blit's binding of its picture.
fn make_target(
    device: &wgpu::Device,
    blit: &Blit,
    format: wgpu::TextureFormat,
    (width, height, samples): TargetSize,
) -> Result<Bound, String> {
    let target = OffscreenTarget::with_format(device, width, height, samples, format).map_err(|e| e.to_string())?;
    let bound = blit.bind(device, &target.display_view);
    Ok((target, bound))
}

/// The paint callback: the picture copied over the view's rectangle (egui has set the pass's
/// viewport to it and its scissor to the view's clip).
struct ViewCopy {
    blit: Blit,
    bound: wgpu::BindGroup,
}

impl egui_wgpu::CallbackTrait for ViewCopy {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        _resources: &egui_wgpu::CallbackResources,
    ) {
        self.blit.draw(render_pass, &self.bound);
    }
}
