//! The 3-D view inside egui: camera input and target dragging here, the drawing by one of two
//! GPU sides: `view_wgpu` (native and the WebGPU page: `render::renderer::SceneRenderer` into
//! an offscreen target that egui shows as a native texture) or `view_webgl` (the WebGL2
//! fallback page: `render::webgl`, composited onto the canvas). Dragging (one finger) orbits,
//! right-dragging (or two fingers) pans, scrolling or pinching zooms, a double click or double
//! tap frames the robot again; in resolved-rate target mode, dragging the target ball moves it
//! in the view plane, and with the point-velocity overlay (no target) dragging the point moves
//! it on the tool.

use eframe::egui;

use nalgebra::Point3;

use super::JaclabApp;
use super::render_quality::WARM_AFTER_SECONDS;
use super::view_frame::{ViewFrame, picture_size};
#[cfg(all(target_arch = "wasm32", feature = "webgl"))]
use super::view_webgl::WebGlView;
#[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
use super::view_wgpu::WgpuView;
use crate::render::camera::{DEFAULT_PITCH, DEFAULT_YAW, OrbitCamera};
use crate::render::scene::{MeshLibrary, Scene, SceneOptions, build_scene};

/// Multisampling on screen (screen snapshots use none: [`super::JaclabApp::with_samples`]).
pub const ON_SCREEN_SAMPLES: u32 = 4;

/// Where the user has moved the camera relative to the automatic framing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraControl {
    /// Yaw (radians).
    pub yaw: f64,
    /// Pitch (radians).
    pub pitch: f64,
    /// Zoom factor on the framed distance.
    pub zoom: f64,
    /// Pan offset in the view plane, as a fraction of the distance.
    pub pan: (f64, f64),
}

impl Default for CameraControl {
    fn default() -> Self {
        Self { yaw: DEFAULT_YAW, pitch: DEFAULT_PITCH, zoom: 1.0, pan: (0.0, 0.0) }
    }
}

/// The view: its GPU side and what the pointer is doing.
pub struct Viewport {
    gpu: ViewGpu,
    /// The current primary drag moves the resolved-rate target, not the camera.
    dragging_target: bool,
    /// Where the target ball was drawn last frame (egui points), for tests and embedders.
    pub target_on_screen: Option<egui::Pos2>,
    /// In target mode the framing is held (look-at point, distance), so the ball stays under
    /// the pointer while the arm moves after it.
    held_framing: Option<(Point3<f64>, f64)>,
    /// The renderer draws on the CPU (`render_quality`).
    pub software: bool,
    /// Render pixels per screen pixel of the next frames (1, or less while a reduced view
    /// moves: `render_quality`).
    pub render_scale: f32,
    /// The render scale a moving view would get and how long (seconds) the view has been
    /// still, where a moving view is reduced (`RenderQuality::moving_scale`): a still view
    /// draws its reduced picture once, unseen, before the first drag needs it.
    pub warm: Option<(f32, f64)>,
    /// The reduced picture's size last drawn that way.
    warmed: Option<(u32, u32)>,
    /// The shown picture's size, and since when (egui's input time): a size that is still
    /// changing (the window being resized) is not warmed for.
    shown_size: ((u32, u32), f64),
}

/// What draws the view: wgpu (native, the WebGPU page) or WebGL2 (the fallback page).
enum ViewGpu {
    #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
    Wgpu(WgpuView),
    #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
    WebGl(WebGlView),
}

/// How close (points) to the target ball a drag must start to grab it.
const GRAB_RADIUS: f32 = 24.0;

/// The camera for `scene` as the user has moved it. With `held` framing (look-at point and
/// distance) the camera stays put while the arm moves, instead of re-framing every frame.
fn camera_for(scene: &Scene, control: &CameraControl, aspect: f64, held: Option<(Point3<f64>, f64)>) -> OrbitCamera {
    let mut camera = if scene.frame_points.is_empty() {
        OrbitCamera::framing(&scene.bounds.0, &scene.bounds.1, aspect, control.yaw, control.pitch)
    } else {
        OrbitCamera::framing_points(&scene.frame_points, aspect, control.yaw, control.pitch)
    };
    if let Some((target, distance)) = held {
        camera.target = target;
        camera.distance = distance;
    }
    let (right, up) = view_plane(&camera);
    camera.target += (right * control.pan.0 + up * control.pan.1) * camera.distance;
    camera.distance *= control.zoom;
    camera
}

/// The camera's right and up directions (world).
fn view_plane(camera: &OrbitCamera) -> (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>) {
    let eye_dir = (camera.eye() - camera.target).normalize();
    let right = nalgebra::Vector3::z().cross(&eye_dir).try_normalize(1e-12).unwrap_or_else(nalgebra::Vector3::x);
    (right, eye_dir.cross(&right))
}

/// Where `point` lands in `rect`, or `None` behind the camera.
fn project(camera: &OrbitCamera, aspect: f64, rect: egui::Rect, point: &nalgebra::Point3<f64>) -> Option<egui::Pos2> {
    let clip_from_world = camera.clip_from_world(aspect);
    let [x, y] =
        crate::render::labels::project(&clip_from_world, f64::from(rect.width()), f64::from(rect.height()), point)?;
    Some(rect.min + egui::vec2(x as f32, y as f32))
}

impl JaclabApp {
    /// The 3-D view, filling `ui`: the scene of the current pose with the joints of singular
    /// patterns and the lit Jacobian column highlighted.
    pub(super) fn view(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.layout.current.view = ui.max_rect();
        let analysis = self.analysis().ok();
        let cloud = self.state.show.workspace.then(|| self.workspace_dots());
        let options = SceneOptions {
            show: self.state.show,
            qdot: Some(self.state.qdot.clone()),
            highlight_joints: analysis
                .as_ref()
                .map(|a| a.patterns.iter().flat_map(|p| p.joints.iter().copied()).collect())
                .unwrap_or_default(),
            highlight_column: self.hovered_column.or(self.lit_column),
            target: self.rate.target,
            construction: self.state.build_step.map(|step| (self.state.kind, self.reference(), step)),
            point_in_tool: nalgebra::Vector3::from(self.state.point),
            lost_direction: self.snap.as_ref().filter(|r| r.t >= 1.0).and_then(|r| r.lost),
            cloud,
            ..Default::default()
        };
        // A big STL or COLLADA file is read a slice per frame (render::mesh_library), so the page
        // stays responsive, and a big mesh's stand-in for moving views is made in a frame of its
        // own (or, where loading runs between frames, in a task after this frame: `loading`).
        if !self.loads_between_frames() && self.library.advance() {
            ui.ctx().request_repaint();
        }
        let scene = build_scene(&self.robot, &self.state.q, &options, &mut self.library);
        let waiting = self.library.waiting();
        let reading = self
            .library
            .reading()
            .first()
            .map(|(path, fraction, triangles)| match triangles {
                Some(n) => format!("reading {}: {:.0} % of {n} triangles", path.display(), fraction * 100.0),
                None => format!("reading {}: {:.0} %", path.display(), fraction * 100.0),
            })
            .or_else(|| (waiting > 0).then(|| format!("reading mesh files: {waiting} to go")))
            .or_else(|| self.upload_progress());
        if reading.is_some() {
            ui.ctx().request_repaint();
        }
        #[cfg(target_arch = "wasm32")]
        if !self.drawn {
            super::web::mark("jaclab:scene-built");
        }
        // The point of the point-velocity overlay is dragged like the target ball (when there
        // is no target), in the view plane, and kept in tool coordinates.
        let base_from_tool = (self.rate.target.is_none() && self.state.show.point_velocity)
            .then(|| self.robot.chain.base_from_tool(&self.state.q).ok())
            .flatten();
        let dragged_point = base_from_tool.map(|g| g * Point3::from(nalgebra::Vector3::from(self.state.point)));
        let mut point = dragged_point;
        // A scene still filling in (meshes being read, an upload taken in) changes every frame
        // too: drawn as a moving one, the full picture once it is complete.
        let moving = self.view_moving(ui) || reading.is_some();
        match (scene, self.viewport.as_mut()) {
            (Ok(scene), Some(viewport)) => {
                // A moving view on a software renderer draws fewer pixels, and the full
                // picture once it has settled (render_quality).
                let (now, ppp) = (ui.input(|i| i.time), ui.ctx().pixels_per_point());
                let (scale, refine) = self.quality.frame(moving, now, ppp, viewport.png_pending());
                viewport.render_scale = scale;
                viewport.warm = self.quality.moving_scale(now, ppp);
                if let Some(after) = refine {
                    ui.ctx().request_repaint_after(std::time::Duration::from_secs_f64(after.max(0.0)));
                }
                let hold = self.rate.target.is_some();
                let draggable = match self.rate.target.as_mut() {
                    Some(target) => Some(target),
                    None => point.as_mut(),
                };
                let draggable = draggable.map(|p| (p, hold));
                let response = viewport.show(ui, frame, &scene, &self.library, &mut self.camera, draggable);
                // (Described only while the tree is built: the closure runs only then.)
                response.ctx.accesskit_node_builder(response.id, |node| {
                    node.set_role(egui::accesskit::Role::Application);
                    node.set_role_description("3-D view");
                    node.set_label("3-D view: arrows orbit, Shift+arrows pan, + and − zoom, 0 resets");
                    node.set_description(self.view_description(analysis.as_ref()));
                });
                if let Some(text) = reading {
                    show_progress(ui, text);
                }
                // (The frame of the first picture leaves the accessibility mirror for the next.)
                #[cfg(target_arch = "wasm32")]
                if !self.drawn {
                    super::access::web_mirror::wait_a_frame();
                }
                self.drawn = true;
                // (A robot or lesson by link still on its way is not the picture `ready` waits
                // for: the one before it is drawn meanwhile. Both arrive before the panels are
                // laid out, so the frame kept is the first to draw the robot shown at `ready`.)
                if !ui.ctx().will_discard() && !self.waiting_for_urdf() && !self.waiting_for_lesson() {
                    self.pictured.get_or_insert(ui.ctx().cumulative_frame_nr());
                }
                self.after_frame_drawn();
                if let (Some(moved), Some(before), Some(g)) = (point, dragged_point, base_from_tool)
                    && moved != before
                {
                    let in_tool = g.inverse() * moved;
                    self.state.point = [in_tool.x, in_tool.y, in_tool.z];
                }
            }
            (Err(e), _) => {
                ui.colored_label(ui.visuals().error_fg_color, e.to_string());
            }
            (Ok(_), None) => {
                ui.label("3-D view needs a GPU renderer (wgpu or WebGL2)");
            }
        }
    }
}

impl JaclabApp {
    /// Whether the view is moving this frame: a pointer held down (a slider, the camera or the
    /// target dragged), a scroll or pinch, or one of the app's own motions (resolved rate, a
    /// snap, a played construction or self-motion path, the null-space preview).
    fn view_moving(&self, ui: &egui::Ui) -> bool {
        let input = ui
            .input(|i| i.pointer.any_down() || i.smooth_scroll_delta != egui::Vec2::ZERO || i.multi_touch().is_some());
        input
            || self.rate_active()
            || self.construction_playing
            || self.snap.as_ref().is_some_and(|r| r.heading != 0.0 || r.preview)
            || self.self_motion.as_ref().is_some_and(|p| p.playing)
    }
}

impl Viewport {
    /// The view on the renderer eframe started (`cc`), drawing with `samples` (1 or 4) per
    /// pixel, and the backend's name for `window.jaclab.state().backend` (`webgpu`, `webgl2`,
    /// `vulkan`, …); `None` without a GPU.
    pub fn new(cc: &eframe::CreationContext<'_>, samples: u32) -> Option<(Self, String)> {
        let made: Option<(ViewGpu, String, bool)> = None;
        #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
        let made = made.or_else(|| {
            let (view, backend, software) = WgpuView::new(cc.wgpu_render_state.as_ref()?, samples);
            Some((ViewGpu::Wgpu(view), backend, software))
        });
        #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
        let made = made.or_else(|| {
            let view = WebGlView::new(samples)?;
            let software = view.software;
            Some((ViewGpu::WebGl(view), "webgl2".to_owned(), software))
        });
        let _ = (cc, samples);
        let (gpu, backend, software) = made?;
        let view = Self {
            gpu,
            dragging_target: false,
            target_on_screen: None,
            held_framing: None,
            software,
            render_scale: 1.0,
            warm: None,
            warmed: None,
            shown_size: ((0, 0), 0.0),
        };
        Some((view, backend))
    }

    /// Draws the reduced picture of `shown` (a still, full one) into the target kept for a
    /// moving view, once for each size, after the view has been still for
    /// `render_quality::WARM_AFTER_SECONDS`; the picture shown is not changed.
    fn warm(&mut self, ui: &egui::Ui, frame: &eframe::Frame, shown: &ViewFrame<'_>) {
        // (`shown.interim` is the reduced picture's size where `self.warm` says a moving view is
        // reduced.)
        let Some(((_, still), (width, height))) =
            self.warm.zip(shown.interim).filter(|_| self.render_scale >= 1.0 && !self.png_pending())
        else {
            return;
        };
        let now = ui.input(|i| i.time);
        if self.shown_size.0 != (shown.width, shown.height) {
            self.shown_size = ((shown.width, shown.height), now);
        }
        let still = still.min(now - self.shown_size.1);
        if self.warmed == Some((width, height)) {
            return;
        }
        if still < WARM_AFTER_SECONDS {
            ui.ctx().request_repaint_after(std::time::Duration::from_secs_f64(WARM_AFTER_SECONDS - still));
            return;
        }
        // (The camera's aspect is the shown picture's: the reduced one has the same rectangle.)
        let view = ViewFrame { width, height, reduced: true, ..*shown };
        let warmed: Result<bool, String> = match &mut self.gpu {
            #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
            ViewGpu::Wgpu(gpu) => match frame.wgpu_render_state() {
                Some(render_state) => gpu.warm(render_state, &view).map(|()| true),
                None => Ok(true),
            },
            #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
            ViewGpu::WebGl(gpu) => gpu.warm(&view),
        };
        let _ = frame;
        // (Its GPU side is busy with another picture, or still making the target: asked again
        // in a later frame.)
        if warmed == Ok(false) {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(100));
            return;
        }
        // (Tried once per size: a failure shows when the reduced picture is drawn for real.)
        self.warmed = Some((width, height));
        #[cfg(target_arch = "wasm32")]
        if warmed.is_ok() {
            super::web::mark("jaclab:moving-view-warmed");
        }
        let _ = warmed;
    }

    /// Whether work that can wait for the next frame runs between frames instead of in them
    /// (`app::loading`): the WebGL2 view on a software renderer, whose frame Chromium copies
    /// back on the page's thread (60–70 ms of every frame under SwiftShader before any work).
    pub fn loads_between_frames(&self) -> bool {
        match &self.gpu {
            #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
            ViewGpu::Wgpu(_) => false,
            #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
            ViewGpu::WebGl(_) => self.software,
        }
    }

    /// Whether a PNG of the view has been asked for and not yet drawn (it is drawn in full).
    pub fn png_pending(&self) -> bool {
        match &self.gpu {
            #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
            ViewGpu::Wgpu(view) => view.png_pending(),
            #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
            ViewGpu::WebGl(view) => view.png_pending(),
        }
    }

    /// Drops the GPU buffers of freed library meshes.
    pub fn forget_meshes(&mut self, indices: &[usize]) {
        match &mut self.gpu {
            #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
            ViewGpu::Wgpu(view) => view.forget_meshes(indices),
            #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
            ViewGpu::WebGl(view) => view.forget_meshes(indices),
        }
    }

    /// Asks for a PNG of the next frame drawn (collect it with [`Viewport::poll_png`]); a
    /// request while one is on its way is the same request.
    pub fn request_png(&mut self) {
        match &mut self.gpu {
            #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
            ViewGpu::Wgpu(view) => view.request_png(),
            #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
            ViewGpu::WebGl(view) => view.request_png(),
        }
    }

    /// The PNG asked for, once it is back from the GPU (`None` while waiting or when none was
    /// asked for; [`Viewport::show`] keeps repainting while a copy is on its way).
    pub fn poll_png(&mut self, frame: &eframe::Frame) -> Option<Result<Vec<u8>, String>> {
        let _ = frame;
        match &mut self.gpu {
            #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
            ViewGpu::Wgpu(view) => view.poll_png(frame.wgpu_render_state()?),
            #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
            ViewGpu::WebGl(view) => view.poll_png(),
        }
    }

    /// Draws `scene` to fill `ui`'s available space and handles camera input; `target` (the
    /// resolved-rate target, or the point on the tool) can be dragged in the view plane, and its
    /// flag keeps the framing still while it exists (not only while it is dragged).
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        frame: &eframe::Frame,
        scene: &Scene,
        library: &MeshLibrary,
        control: &mut CameraControl,
        target: Option<(&mut nalgebra::Point3<f64>, bool)>,
    ) -> egui::Response {
        let (target, hold_framing) = match target {
            Some((point, hold)) => (Some(point), hold),
            None => (None, false),
        };
        let size = ui.available_size();
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        let aspect = f64::from(rect.width().max(1.0)) / f64::from(rect.height().max(1.0));
        let drawn_target = target.as_deref().copied();
        // Target mode holds the framing all along; a dragged point only while it is dragged.
        if drawn_target.is_none() || !(hold_framing || self.dragging_target) {
            self.held_framing = None;
        } else if self.held_framing.is_none() {
            let framed = camera_for(scene, &CameraControl { pan: (0.0, 0.0), zoom: 1.0, ..*control }, aspect, None);
            self.held_framing = Some((framed.target, framed.distance));
        }
        if let Some(point) = target {
            let camera = camera_for(scene, control, aspect, self.held_framing);
            if response.drag_started_by(egui::PointerButton::Primary) {
                let press = ui.input(|i| i.pointer.press_origin());
                self.dragging_target = matches!(
                    (press, project(&camera, aspect, rect, point)),
                    (Some(p), Some(t)) if p.distance(t) <= GRAB_RADIUS
                );
            }
            if self.dragging_target && response.dragged_by(egui::PointerButton::Primary) {
                // Move in the plane through the target facing the camera, one pixel per pixel.
                let (right, up) = view_plane(&camera);
                let depth = (*point - camera.eye()).dot(&(camera.target - camera.eye()).normalize()).max(1e-6);
                let scale = 2.0 * depth * (camera.fov_y / 2.0).tan() / f64::from(rect.height().max(1.0));
                let d = response.drag_delta();
                *point += (right * f64::from(d.x) - up * f64::from(d.y)) * scale;
            }
        }
        if response.drag_stopped() {
            self.dragging_target = false;
        }
        let several_fingers = ui.input(|i| i.multi_touch().is_some());
        if self.dragging_target || several_fingers {
            // The target drag owns the pointer; two fingers pan and pinch, they do not orbit.
        } else if response.dragged_by(egui::PointerButton::Primary) {
            let d = response.drag_delta();
            control.yaw -= f64::from(d.x) * 0.01;
            control.pitch = (control.pitch + f64::from(d.y) * 0.01).clamp(-1.5, 1.5);
        }
        if response.dragged_by(egui::PointerButton::Secondary) {
            let d = response.drag_delta();
            control.pan.0 -= f64::from(d.x) / f64::from(rect.width().max(1.0));
            control.pan.1 += f64::from(d.y) / f64::from(rect.height().max(1.0));
        }
        if response.hovered() {
            let (scroll, pinch, touch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta(), i.multi_touch()));
            if scroll != 0.0 {
                control.zoom = (control.zoom * (-f64::from(scroll) * 0.002).exp()).clamp(0.05, 20.0);
            }
            // Pinch (and ctrl+scroll) zooms; two fingers moving together pan.
            if pinch != 1.0 && pinch > 0.0 {
                control.zoom = (control.zoom / f64::from(pinch)).clamp(0.05, 20.0);
            }
            if let Some(touch) = touch {
                let d = touch.translation_delta;
                control.pan.0 -= f64::from(d.x) / f64::from(rect.width().max(1.0));
                control.pan.1 += f64::from(d.y) / f64::from(rect.height().max(1.0));
            }
        }
        if response.double_clicked() {
            *control = CameraControl::default();
            self.held_framing = None;
        }
        if response.has_focus() && keyboard_camera(ui, response.id, control) {
            self.held_framing = None;
        }
        let ppp = ui.ctx().pixels_per_point();
        let (width, height) = picture_size(rect, ppp * self.render_scale);
        let aspect = f64::from(width) / f64::from(height);
        let camera = camera_for(scene, control, aspect, self.held_framing);
        self.target_on_screen = drawn_target.and_then(|t| project(&camera, aspect, rect, &t));
        let interim = self.warm.map(|(scale, _)| picture_size(rect, ppp * scale));
        let reduced = self.render_scale < 1.0;
        let view = ViewFrame { scene, library, camera: &camera, rect, width, height, reduced, interim };
        let _ = (frame, &view);
        // A pass that egui lays out again before showing it (a side panel took its content's
        // width: `layout`) is not drawn: the next pass draws the view at its real size.
        if ui.ctx().will_discard() {
            return response;
        }
        let drawn: Result<(), String> = match &mut self.gpu {
            #[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
            ViewGpu::Wgpu(gpu) => match frame.wgpu_render_state() {
                Some(render_state) => gpu.draw(ui, render_state, &view),
                None => Err("no wgpu renderer".to_owned()),
            },
            #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
            ViewGpu::WebGl(gpu) => gpu.draw(ui, &view),
        };
        if drawn.is_ok() {
            paint_labels(ui, scene, &camera, aspect, rect);
            self.warm(ui, frame, &view);
        }
        if let Err(e) = drawn {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                format!("3-D view unavailable: {e}"),
                egui::FontId::default(),
                ui.visuals().error_fg_color,
            );
        }
        response
    }
}

/// The scene's labels over the view: a pattern's joints by name (`q4`), `column 3` at the lit
/// column's, x / y / z at the tips of frame axes long enough on screen; white on a near-black
/// tag, so they read over any part of the scene.
fn paint_labels(ui: &egui::Ui, scene: &Scene, camera: &OrbitCamera, aspect: f64, rect: egui::Rect) {
    let clip_from_world = camera.clip_from_world(aspect);
    let placed =
        crate::render::labels::place(scene, &clip_from_world, f64::from(rect.width()), f64::from(rect.height()));
    let painter = ui.painter_at(rect);
    for p in placed {
        let size = if matches!(p.label.kind, crate::render::scene::LabelKind::Axis { .. }) { 12.0 } else { 13.0 };
        let galley =
            painter.layout_no_wrap(p.label.text.clone(), egui::FontId::proportional(size), egui::Color32::WHITE);
        let anchor = rect.min + egui::vec2(p.at[0] as f32 + 6.0, p.at[1] as f32 - 6.0 - galley.size().y);
        let tag = egui::Rect::from_min_size(anchor, galley.size()).expand2(egui::vec2(4.0, 1.0));
        painter.rect_filled(tag, 3.0, egui::Color32::from_rgba_unmultiplied(20, 20, 20, 230));
        painter.galley(anchor, galley, egui::Color32::WHITE);
    }
}

/// The camera by keys while the view has the focus: arrows orbit, Shift+arrows pan, + and −
/// (or PageUp / PageDown) zoom, 0 or Home frames the robot again. The arrows are the view's
/// while it is focused (they do not move the focus). Returns whether the camera was reset.
fn keyboard_camera(ui: &egui::Ui, id: egui::Id, control: &mut CameraControl) -> bool {
    ui.memory_mut(|m| {
        m.set_focus_lock_filter(
            id,
            egui::EventFilter { horizontal_arrows: true, vertical_arrows: true, ..Default::default() },
        )
    });
    const ORBIT: f64 = 0.1;
    const PAN: f64 = 0.05;
    const ZOOM: f64 = 1.15;
    ui.input(|i| {
        let shift = i.modifiers.shift;
        let pressed = |k: egui::Key| i.key_pressed(k);
        let (left, right, up, down) = (
            pressed(egui::Key::ArrowLeft),
            pressed(egui::Key::ArrowRight),
            pressed(egui::Key::ArrowUp),
            pressed(egui::Key::ArrowDown),
        );
        let step = |a: bool, b: bool| f64::from(u8::from(b)) - f64::from(u8::from(a));
        if shift {
            control.pan.0 += PAN * step(left, right);
            control.pan.1 += PAN * step(down, up);
        } else {
            control.yaw += ORBIT * step(left, right);
            control.pitch = (control.pitch + ORBIT * step(down, up)).clamp(-1.5, 1.5);
        }
        if pressed(egui::Key::Plus) || pressed(egui::Key::Equals) || pressed(egui::Key::PageUp) {
            control.zoom = (control.zoom / ZOOM).clamp(0.05, 20.0);
        }
        if pressed(egui::Key::Minus) || pressed(egui::Key::PageDown) {
            control.zoom = (control.zoom * ZOOM).clamp(0.05, 20.0);
        }
        let reset = pressed(egui::Key::Num0) || pressed(egui::Key::Home);
        if reset {
            *control = CameraControl::default();
        }
        reset
    })
}

/// A line over the top left of the view (a mesh still being read), in its own layer.
fn show_progress(ui: &egui::Ui, text: String) {
    let at = ui.clip_rect().left_top() + egui::vec2(10.0, 10.0);
    egui::Area::new(egui::Id::unique("mesh_reading"))
        .order(egui::Order::Foreground)
        .fixed_pos(at)
        .interactable(false)
        .show(ui.ctx(), |ui| egui::Frame::popup(ui.style()).show(ui, |ui| ui.label(text)));
}
