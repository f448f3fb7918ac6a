//! The view's WebGL2 side (the fallback page, `wasm32` with the `webgl` feature): the scene is
//! drawn by `render::webgl::WebGlRenderer` into its own offscreen target in update, and an egui
//! paint callback draws that picture onto the canvas where egui paints the view, under egui's
//! clip (`render::webgl::Compositor`). The canvas's WebGL2 context is the one eframe paints
//! egui with.

use std::cell::RefCell;
use std::rc::Rc;

use eframe::egui;
use wasm_bindgen::JsCast;
use web_sys::WebGl2RenderingContext as Gl;

use super::view_frame::{Held, LastPicture, TargetSize, Targets, UPLOAD_BYTES_PER_FRAME, ViewFrame};
use crate::render::webgl::{Compositor, WebGlRenderer, WebGlTarget};

/// What the paint callback draws: the context, the picture and the program that copies it.
type Shown = (Gl, Rc<WebGlTarget>, Rc<Compositor>);

thread_local! {
    /// The picture the paint callback draws: egui's callbacks must be `Send`, and WebGL
    /// objects are not, so the page's one thread keeps it here.
    static SHOWN: RefCell<Option<Shown>> = const { RefCell::new(None) };
}

/// The WebGL2 context eframe paints with (the page's canvas).
fn context() -> Option<Gl> {
    let canvas = web_sys::window()?.document()?.get_element_by_id("jaclab_canvas")?;
    let canvas: web_sys::HtmlCanvasElement = canvas.dyn_into().ok()?;
    canvas.get_context("webgl2").ok()??.dyn_into().ok()
}

/// Whether `gl` draws on the CPU: its renderer (WEBGL_debug_renderer_info) is SwiftShader,
/// llvmpipe or another software rasteriser.
fn is_software(gl: &Gl) -> bool {
    const UNMASKED_RENDERER_WEBGL: u32 = 0x9246;
    let renderer = gl
        .get_extension("WEBGL_debug_renderer_info")
        .ok()
        .flatten()
        .and_then(|_| gl.get_parameter(UNMASKED_RENDERER_WEBGL).ok())
        .and_then(|v| v.as_string())
        .unwrap_or_default();
    super::render_quality::names_software_renderer(&renderer)
}

/// A new target of `size` (width, height, samples); `linear` on a software renderer.
fn make_target(gl: &Gl, (width, height, samples): TargetSize, linear: bool) -> Result<Rc<WebGlTarget>, String> {
    WebGlTarget::new(gl, width, height, samples, linear).map(Rc::new).map_err(|e| e.to_string())
}

/// WebGL2 resources of the view.
pub struct WebGlView {
    /// The context draws on the CPU (its target is then linear, see `render::webgl::WebGlTarget`).
    pub software: bool,
    gl: Gl,
    renderer: Result<(WebGlRenderer, Rc<Compositor>), String>,
    samples: u32,
    /// The target shown and the other size's, each with what it holds.
    targets: Targets<Rc<WebGlTarget>>,
    /// A PNG of the next drawn frame was asked for.
    png_requested: bool,
    /// The PNG read back, until collected.
    png: Option<Result<Vec<u8>, String>>,
}

impl WebGlView {
    /// The view on the page's WebGL2 context, drawing with `samples` per pixel; `None` when
    /// the page has no WebGL2 context.
    pub fn new(samples: u32) -> Option<Self> {
        let gl = context()?;
        // A view of an earlier start (a lost context) lets go of its context and picture.
        SHOWN.with(|s| s.borrow_mut().take());
        let renderer = WebGlRenderer::new(&gl).and_then(|mut r| {
            r.set_upload_budget(Some(UPLOAD_BYTES_PER_FRAME));
            Ok((r, Rc::new(Compositor::new(&gl)?)))
        });
        let software = is_software(&gl);
        Some(Self { software, gl, renderer, samples, targets: Targets::default(), png_requested: false, png: None })
    }

    /// Drops the GPU buffers of freed library meshes.
    pub fn forget_meshes(&mut self, indices: &[usize]) {
        if let Ok((renderer, _)) = &mut self.renderer {
            renderer.forget(&self.gl, indices);
        }
    }

    /// A PNG has been asked for and not yet drawn.
    pub fn png_pending(&self) -> bool {
        self.png_requested
    }

    /// Asks for a PNG of the next frame drawn.
    pub fn request_png(&mut self) {
        if self.png.is_none() {
            self.png_requested = true;
        }
    }

    /// The PNG asked for, once a frame with every mesh has been drawn.
    pub fn poll_png(&mut self) -> Option<Result<Vec<u8>, String>> {
        self.png.take()
    }

    /// Draws `view` into `held` unless it holds that picture already (and no mesh is still
    /// arriving, and no PNG is asked for).
    fn render(
        gl: &Gl,
        renderer: &mut WebGlRenderer,
        held: &mut Held<Rc<WebGlTarget>>,
        view: &ViewFrame<'_>,
        png: bool,
    ) -> Result<(), String> {
        if png || renderer.uploading() || !held.picture.is(view) {
            if let Err(e) = renderer.draw(gl, &held.target, view.scene, view.library, view.camera) {
                held.picture = LastPicture::default();
                return Err(e);
            }
            held.picture.set(view);
            // A picture drawn while a mesh is still arriving lacks it: not kept as the view's
            // (the other target is not drawn again when the upload ends).
            if renderer.uploading() {
                held.picture = LastPicture::default();
            }
        }
        Ok(())
    }

    /// Draws `view` into the target that is not shown, and leaves it there: the first draw of
    /// a size (a moving view's reduced picture) done before it is needed (`Viewport::warm`).
    pub fn warm(&mut self, view: &ViewFrame<'_>) -> Result<(), String> {
        let size = view.target_size(self.samples);
        let (gl, software) = (&self.gl, self.software);
        let (renderer, _) = self.renderer.as_mut().map_err(|e| e.clone())?;
        let make = || make_target(gl, size, software);
        if let Some(held) = self.targets.other(size, make, |stale| stale.delete(gl))? {
            Self::render(gl, renderer, held, view, false)?;
        }
        Ok(())
    }

    /// Draws `view` and has egui show it in its rectangle (a picture the target holds already
    /// is not drawn again).
    pub fn draw(&mut self, ui: &egui::Ui, view: &ViewFrame<'_>) -> Result<(), String> {
        let size = view.target_size(self.samples);
        let (gl, software) = (&self.gl, self.software);
        let (renderer, compositor) = self.renderer.as_mut().map_err(|e| e.clone())?;
        let make = || make_target(gl, size, software);
        let shown = self.targets.show(size, make, |stale| stale.delete(gl))?;
        Self::render(gl, renderer, shown, view, self.png_requested)?;
        let target = Rc::clone(&shown.target);
        let (width, height) = (view.width, view.height);
        if renderer.uploading() {
            ui.ctx().request_repaint();
        }
        let failed = renderer.failed_meshes();
        if failed > 0 {
            let text = format!("{failed} mesh file(s) did not fit in the GPU's memory and are left out");
            let at = view.rect.left_bottom() + egui::vec2(10.0, -10.0);
            ui.painter().text(
                at,
                egui::Align2::LEFT_BOTTOM,
                text,
                egui::FontId::default(),
                ui.visuals().error_fg_color,
            );
        }
        if self.png_requested && !renderer.uploading() {
            self.png_requested = false;
            let png = target.read_rgba(&self.gl).and_then(|rgba| {
                let image = crate::render::RenderedImage { width, height, rgba, missing_meshes: Vec::new() };
                image.png().map_err(|e| e.to_string())
            });
            self.png = Some(png);
            ui.ctx().request_repaint();
        }
        SHOWN.with(|s| *s.borrow_mut() = Some((self.gl.clone(), Rc::clone(&target), Rc::clone(compositor))));
        // The picture goes pixel for pixel where egui put the view (egui_glow's own viewport
        // is clamped to the canvas, which would squash it), under egui's clip (the scissor).
        let callback = eframe::egui_glow::CallbackFn::new(|info, _painter| {
            SHOWN.with(|s| {
                if let Some((gl, target, compositor)) = s.borrow().as_ref() {
                    let ppp = info.pixels_per_point;
                    let left = (info.viewport.min.x * ppp).round() as i32;
                    let top = (info.viewport.min.y * ppp).round() as i32;
                    let width = (info.viewport.width() * ppp).round() as i32;
                    let height = (info.viewport.height() * ppp).round() as i32;
                    let bottom = info.screen_size_px[1] as i32 - top - height;
                    compositor.draw(gl, target, [left, bottom, width, height]);
                }
            });
        });
        ui.painter().add(egui::PaintCallback { rect: view.rect, callback: std::sync::Arc::new(callback) });
        Ok(())
    }
}
