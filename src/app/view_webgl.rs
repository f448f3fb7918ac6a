//! The view's WebGL2 side (the fallback page, `wasm32` with the `webgl` feature): the scene is
//! drawn by `render::webgl::WebGlRenderer` into its own offscreen target in update (on a
//! software renderer a changed full picture between frames: `view_webgl_between`), and an egui
//! paint callback draws that picture onto the canvas where egui paints the view, under egui's
//! clip (`render::webgl::Compositor`). The canvas's WebGL2 context is the one eframe paints
//! egui with.

use std::cell::RefCell;
use std::rc::Rc;

use eframe::egui;
use wasm_bindgen::JsCast;
use web_sys::WebGl2RenderingContext as Gl;

use super::view_frame::{Held, LastPicture, TargetSize, Targets, UPLOAD_BYTES_PER_FRAME, ViewFrame};
use super::view_webgl_between::{Between, MadeLater};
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

/// A new target of `size` (width, height, samples), linear and unchecked on a `software` renderer.
fn make_target(gl: &Gl, (width, height, samples): TargetSize, software: bool) -> Result<Rc<WebGlTarget>, String> {
    // (A software renderer's target is linear, and its framebuffers are not asked about: see
    // WebGlTarget::new.)
    WebGlTarget::new(gl, width, height, samples, software, !software).map(Rc::new).map_err(|e| e.to_string())
}

/// WebGL2 resources of the view.
pub struct WebGlView {
    /// The context draws on the CPU (its target is then linear, see `render::webgl::WebGlTarget`).
    pub software: bool,
    gl: Gl,
    renderer: Result<(Rc<RefCell<WebGlRenderer>>, Rc<Compositor>), String>,
    samples: u32,
    /// The target shown and the other size's, each with what it holds.
    targets: Targets<Rc<WebGlTarget>>,
    /// The picture being drawn (or read back) between frames, on a software renderer.
    between: Option<Between>,
    /// Targets to free once the picture between frames is over (it draws into one of them).
    doomed: Vec<Rc<WebGlTarget>>,
    /// The last full picture drawn between frames has not been shown yet (the view changed
    /// again first): the next one waits until the view holds still for a frame, so that a view
    /// that changes every frame without counting as moving (an arrow key held on the view)
    /// shows reduced pictures without a wasted full one behind each.
    unseen_full: bool,
    /// The other target, of a new size, being made between frames (software renderer).
    making: Option<MadeLater>,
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
            Ok((Rc::new(RefCell::new(r)), Rc::new(Compositor::new(&gl)?)))
        });
        let software = super::render_quality::webgl2_is_software(&gl);
        let targets = Targets::default();
        Some(Self {
            software,
            gl,
            renderer,
            samples,
            targets,
            between: None,
            doomed: Vec::new(),
            unseen_full: false,
            making: None,
            png_requested: false,
            png: None,
        })
    }

    /// Drops the GPU buffers of freed library meshes.
    pub fn forget_meshes(&mut self, indices: &[usize]) {
        if let Ok((renderer, _)) = &self.renderer {
            renderer.borrow_mut().forget(&self.gl, indices);
        }
    }

    /// A PNG has been asked for and not yet drawn (or read back).
    pub fn png_pending(&self) -> bool {
        self.png_requested || self.between.as_ref().is_some_and(Between::reads)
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
            if let Err(e) = renderer.draw(gl, &held.target, &view.drawn_scene(), view.library, view.camera) {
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
    /// On a software renderer the picture is drawn between frames (`view_webgl_between`), as
    /// its first draw pays for SwiftShader's pipelines, into a target made between frames too;
    /// `false` while something else is drawn there or a target is still being made (ask again
    /// later).
    pub fn warm(&mut self, view: &ViewFrame<'_>) -> Result<bool, String> {
        let size = view.target_size(self.samples);
        if self.between.is_some() || self.making.as_ref().is_some_and(|m| m.size != size) {
            return Ok(false);
        }
        if !self.other_ready(size)? {
            return Ok(false);
        }
        let (gl, software) = (&self.gl, self.software);
        let (renderer, _) = self.renderer.as_ref().map_err(|e| e.clone())?;
        let make = || make_target(gl, size, software);
        let Some(held) = self.targets.other(size, make, |stale| stale.delete(gl))? else {
            return Ok(true);
        };
        if !software {
            Self::render(gl, &mut renderer.borrow_mut(), held, view, false)?;
            return Ok(true);
        }
        if !held.picture.is(view) {
            self.between = Some(Self::draw_later(gl, renderer, held, view, false)?);
        }
        Ok(true)
    }

    /// Has `view` drawn into `held` between frames (and read back as a PNG when `read`);
    /// `held` is taken in as holding it once the draws are sent (`take_in_between`).
    fn draw_later(
        gl: &Gl,
        renderer: &Rc<RefCell<WebGlRenderer>>,
        held: &mut Held<Rc<WebGlTarget>>,
        view: &ViewFrame<'_>,
        read: bool,
    ) -> Result<Between, String> {
        // (What it held is drawn over.)
        held.picture = LastPicture::default();
        let list = renderer
            .borrow_mut()
            .prepare(gl, &held.target, &view.drawn_scene(), view.library, view.camera)
            .map_err(|e| e.to_string())?;
        Ok(Between::draw(gl, renderer, Rc::clone(&held.target), LastPicture::of(view), list, read))
    }

    /// Takes in the picture drawn between frames once its draws are sent (the target then
    /// holds it: whatever is drawn after them waits for them), and its PNG once it is over.
    fn take_in_between(&mut self) {
        let Some(between) = &mut self.between else { return };
        if between.sent() && !between.taken_in {
            between.taken_in = true;
            if let Some(held) = self.targets.find(|t| Rc::ptr_eq(t, &between.target)) {
                held.picture.clone_from(&between.picture);
            }
        }
        if between.over() {
            match between.take_png() {
                Some(png) => self.png = Some(png),
                // (Called off by its task: asked for again.)
                None if between.asked_to_read() => self.png_requested = true,
                None => {}
            }
            self.end_between();
        }
    }

    /// Forgets the picture between frames (over or called off) and frees the targets that
    /// waited for it.
    fn end_between(&mut self) {
        self.between = None;
        for target in self.doomed.drain(..) {
            target.delete(&self.gl);
        }
    }

    /// Calls off the picture between frames unless it has begun; `false` when it has (the
    /// view then waits for it before starting another).
    fn call_off_between(&mut self) -> bool {
        let Some(between) = &self.between else { return true };
        if !between.call_off() {
            return false;
        }
        if between.reads() {
            // (Asked for again, of the picture drawn next.)
            self.png_requested = true;
        }
        self.end_between();
        true
    }

    /// The size of the reduced picture to show while `view`'s full one is drawn between
    /// frames; `None` when the full picture is drawn in this frame (on a GPU, the first picture,
    /// a reduced or unchanged picture, a choice of *always full*, meshes still arriving).
    fn interim_size(&self, view: &ViewFrame<'_>, full: TargetSize) -> Option<TargetSize> {
        let (width, height) = view.interim?;
        let uploading = self.renderer.as_ref().is_ok_and(|(r, _)| r.borrow().uploading());
        let defer = self.software
            && !view.reduced
            && !uploading
            && self.targets.shown().is_some()
            && (width, height) != (full.0, full.1)
            && !self.targets.holds(full, view);
        defer.then_some((width, height, 1))
    }

    /// Has `view`'s full picture (of `full` size) drawn between frames into the target not
    /// shown, and read back when a PNG is asked for, unless that is under way already; `steady`
    /// when the shown reduced picture held `view` before this frame (see `unseen_full`).
    /// `false` when it waits for a steady view.
    fn draw_between(&mut self, view: &ViewFrame<'_>, full: TargetSize, steady: bool) -> Result<bool, String> {
        if let Some(between) = &self.between
            && between.picture.is(view)
            && (between.target.width, between.target.height) == (full.0, full.1)
        {
            if self.png_requested && between.read_too() {
                self.png_requested = false;
            }
            return Ok(true);
        }
        if self.unseen_full && !steady {
            return Ok(false);
        }
        if !self.call_off_between() {
            return Ok(true);
        }
        // (A target of a new size is made between frames first: the next frame asks again.)
        if !self.other_ready(full)? {
            return Ok(true);
        }
        let (gl, software) = (&self.gl, self.software);
        let (renderer, _) = self.renderer.as_ref().map_err(|e| e.clone())?;
        let make = || make_target(gl, full, software);
        let Some(held) = self.targets.other(full, make, |stale| stale.delete(gl))? else {
            return Ok(true);
        };
        self.between = Some(Self::draw_later(gl, renderer, held, view, self.png_requested)?);
        self.png_requested = false;
        self.unseen_full = true;
        Ok(true)
    }

    /// Whether the target not shown can be had at `size` in this frame: on a software renderer
    /// a target of a new size is made between frames ([`MadeLater`]), and until it is, `false`
    /// (the view asks again in a later frame); once made, it is the other target (a stale one
    /// freed). Asked only while nothing is drawn between frames (so no picture is drawn into the
    /// stale one).
    fn other_ready(&mut self, size: TargetSize) -> Result<bool, String> {
        debug_assert!(self.between.is_none(), "a target is swapped only while nothing is drawn between frames");
        if !self.software || self.targets.has(size) {
            return Ok(true);
        }
        let (gl, software) = (&self.gl, self.software);
        match self.making.as_ref().filter(|m| m.size == size).map(MadeLater::take) {
            Some(Some(made)) => {
                self.making = None;
                self.targets.put_other(size, made?, |stale| stale.delete(gl));
                Ok(true)
            }
            Some(None) => Ok(false),
            None => {
                let task_gl = gl.clone();
                self.making = Some(MadeLater::start(gl, size, move || make_target(&task_gl, size, software)));
                Ok(false)
            }
        }
    }

    /// Has the picture of `view` that `target` holds read back as a PNG between frames
    /// (unless something else is under way between frames: then later).
    fn read_between(&mut self, view: &ViewFrame<'_>, target: &Rc<WebGlTarget>) -> Result<(), String> {
        if self.between.is_some() {
            return Ok(());
        }
        let (renderer, _) = self.renderer.as_ref().map_err(|e| e.clone())?;
        self.png_requested = false;
        self.between = Some(Between::read(&self.gl, renderer, Rc::clone(target), LastPicture::of(view)));
        Ok(())
    }

    /// Draws `view` and has egui show it in its rectangle (a picture the target holds already
    /// is not drawn again).
    pub fn draw(&mut self, ui: &egui::Ui, view: &ViewFrame<'_>) -> Result<(), String> {
        let full = view.target_size(self.samples);
        self.take_in_between();
        // (A picture between frames of another size, the view's size changing, is not needed.)
        let sizes = [Some((full.0, full.1)), view.interim];
        if self.between.as_ref().is_some_and(|b| !sizes.contains(&Some((b.target.width, b.target.height)))) {
            self.call_off_between();
        }
        // (Nor a target being made between frames that is of neither size, or that a frame has
        // made meanwhile.)
        if self
            .making
            .as_ref()
            .is_some_and(|m| !sizes.contains(&Some((m.size.0, m.size.1))) || self.targets.has(m.size))
        {
            self.making = None;
        }
        let interim = self.interim_size(view, full);
        if interim.is_none() && self.between.as_ref().is_some_and(|b| !b.picture.is(view)) {
            self.call_off_between();
        }
        let size = interim.unwrap_or(full);
        let shown_view = match interim {
            Some((width, height, _)) => ViewFrame { width, height, reduced: true, ..*view },
            None => *view,
        };
        let (gl, software) = (&self.gl, self.software);
        let (renderer, compositor) = self.renderer.as_ref().map_err(|e| e.clone())?;
        let (renderer, compositor) = (Rc::clone(renderer), Rc::clone(compositor));
        let make = || make_target(gl, size, software);
        let (between, doomed) = (&self.between, &mut self.doomed);
        // A target drawn into or read between frames is freed once that is over (its draws
        // would go to a freed target).
        let free = |stale: Rc<WebGlTarget>| match between {
            Some(b) if Rc::ptr_eq(&b.target, &stale) => doomed.push(stale),
            _ => stale.delete(gl),
        };
        let shown = self.targets.show(size, make, free)?;
        let steady = shown.picture.is(&shown_view);
        // (On a software renderer a PNG is read back between frames, of what the target holds.)
        let png_now = self.png_requested && !software;
        Self::render(gl, &mut renderer.borrow_mut(), shown, &shown_view, png_now)?;
        let kept = shown.picture.is(&shown_view);
        let target = Rc::clone(&shown.target);
        // (Meshes that began to arrive in this frame's draw: the full picture waits for them.)
        let uploading = renderer.borrow().uploading();
        if interim.is_some() && !uploading {
            if !self.draw_between(view, full, steady)? && kept {
                // (Asked again next frame, when the view may hold still.)
                ui.ctx().request_repaint();
            }
        } else if interim.is_none() {
            if !view.reduced {
                // The full picture is shown.
                self.unseen_full = false;
            }
            if self.png_requested && software && !uploading {
                self.read_between(view, &target)?;
            }
        }
        if self.between.is_some() || self.making.is_some() {
            ui.ctx().request_repaint();
        }
        let (width, height) = (shown_view.width, shown_view.height);
        let renderer = renderer.borrow();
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
        if png_now && !renderer.uploading() {
            self.png_requested = false;
            let png = target.read_rgba(&self.gl).and_then(|rgba| {
                let image = crate::render::RenderedImage { width, height, rgba, missing_meshes: Vec::new() };
                image.png_quick().map_err(|e| e.to_string())
            });
            self.png = Some(png);
            ui.ctx().request_repaint();
        }
        SHOWN.with(|s| *s.borrow_mut() = Some((self.gl.clone(), Rc::clone(&target), Rc::clone(&compositor))));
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
