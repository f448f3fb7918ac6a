//! The interactive app (egui via eframe): pick a robot, move its joints, watch the Jacobian and
//! its singularities live, in a 3-D view drawn by `crate::render`.
//!
//! Rows are always shown as `[v; ω]`, linear first. The app never panics on input: a robot
//! that fails to load leaves the previous one in place and shows the reason.
//!
//! One file per part: the panels (`robot_panel`, `chain_picker`, `jacobian_panel`, `define`,
//! `rate`, `compare`, `export`, `construction_panel`, `conventions_panel`, `lesson_panel`,
//! `explore_panel` (snap, self-motion), `map_panel`), the
//! lesson being followed (`lesson`), where the robot comes from and switching it (`robot_source`,
//! `open`, `remote`, `upload`), the URL fragment (`url_state`), the page contract (`contract`), the 3-D
//! view (`viewport`) and the web entry (`web`).

pub mod access;
mod chain_picker;
mod compare;
mod construction_panel;
mod contract;
mod conventions_panel;
pub mod course;
mod course_link;
mod define;
pub mod display;
mod explore_panel;
mod export;
mod fonts;
mod jacobian_panel;
mod joints_panel;
pub mod layout;
mod lesson;
pub mod lesson_editor;
mod lesson_panel;
mod lesson_record;
mod lesson_robot;
mod loading;
mod map_panel;
mod open;
mod rate;
mod remote;
pub mod render_quality;
mod robot_panel;
mod robot_source;
mod shortcuts;
mod singularities_panel;
pub mod theme;
mod upload;
mod url_state;
mod view_frame;
#[cfg(all(target_arch = "wasm32", feature = "webgl"))]
mod view_webgl;
#[cfg(all(target_arch = "wasm32", feature = "webgl"))]
mod view_webgl_between;
#[cfg(any(not(target_arch = "wasm32"), feature = "webgpu"))]
mod view_wgpu;
mod viewport;
#[cfg(target_arch = "wasm32")]
pub mod web;
#[cfg(target_arch = "wasm32")]
mod web_recovery;

use eframe::egui;
use nalgebra::Vector3;

use crate::kinematics::conventions::RowOrder;
use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::{
    AnalysisOptions, DEFAULT_REPRESENTATION_TOLERANCE, Jacobian, JacobianKind, KinematicsError, ReferenceFrame,
    SingularityAnalysis,
};
use crate::render::scene::MeshLibrary;
use crate::render::show::Show;
use crate::robots::{Robot, RobotError};
pub use define::{DefineEditor, DefineKind, DhText, ScrewText};
pub use export::{ExportFile, TextExport};
pub use lesson::LessonRun;
pub use rate::RateControl;
pub use robot_source::{RobotSource, UrdfOrigin, UrdfSource};
pub use url_state::AppState;
pub use viewport::CameraControl;
use viewport::Viewport;

/// The Jacobian Lab app.
pub struct JaclabApp {
    state: AppState,
    robot: Robot,
    /// Where the robot comes from (and, for a URDF, the chain picked from it).
    source: RobotSource,
    /// What was chosen or tolerated while loading the robot (shown under the pickers).
    notes: Vec<String>,
    /// A message about the last failed action (kept until the next success).
    error: Option<String>,
    /// A message about the last successful export or copy.
    notice: Option<String>,
    /// Folder that native exports are written into.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    export_dir: String,
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    urdf_path: String,
    library: MeshLibrary,
    viewport: Option<Viewport>,
    camera: CameraControl,
    /// The Jacobian column under the pointer this frame, or of the focused header (its joint glows).
    hovered_column: Option<usize>,
    /// The Jacobian column lit by a tap or click (tap again to clear).
    lit_column: Option<usize>,
    /// The layout by width class, the tab shown, where everything was last frame.
    layout: layout::LayoutState,
    /// The side-by-side window of Jˢ, Jᵇ and J is open.
    compare: bool,
    rate: RateControl,
    /// The *define a robot* editor.
    define: DefineEditor,
    /// A robot by link being fetched.
    remote: Option<remote::RemoteLoad>,
    /// An upload being taken in, a step per frame (`upload`).
    upload: Option<crate::robots::files::FileSetBuilder>,
    /// URLs to fetch (the web layer takes them each frame).
    fetch_requests: Vec<String>,
    /// The page's address without its fragment (web), to resolve relative links against.
    page_address: Option<String>,
    /// The GPU backend drawing the view (`webgpu`, `webgl2`, `vulkan`, …), or `none`.
    backend: String,
    /// The fragment last written to the URL (web).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    last_hash: String,
    /// Whether a frame with the robot has been drawn.
    drawn: bool,
    /// The frame (egui's count) whose shown pass first drew the robot (not one egui laid out
    /// again before showing it): `data-status="ready"` is said in a later frame, once that
    /// one's picture has been painted and handed to the browser (web).
    pictured: Option<u64>,
    /// How often the GPU was lost and the renderer started again (web).
    gpu_restarts: u32,
    /// The egui context, to repaint after a change from outside (`window.jaclab.set`).
    ctx: Option<egui::Context>,
    /// The lesson being followed.
    lesson: Option<lesson::LessonRun>,
    /// A lesson by URL on its way.
    pending_lesson: Option<lesson::PendingLesson>,
    /// Only the lesson and the 3-D view (`&embed=1`).
    embed: bool,
    /// Construction mode plays one step per [`construction_panel::PLAY_STEP_SECONDS`].
    construction_playing: bool,
    /// Seconds since the last played step.
    play_clock: f64,
    /// The finite-difference step ε of the `finite-differences` view.
    fd_epsilon: f64,
    /// A snap to the nearest singularity, moving or done.
    snap: Option<explore_panel::SnapRun>,
    /// The search for the nearest singular pose, computed a slice per frame.
    snap_search: Option<crate::kinematics::snap::SnapSearch>,
    /// A self-motion path being followed.
    self_motion: Option<explore_panel::SelfMotionPath>,
    /// The manipulability map window, while open.
    map: Option<map_panel::MapView>,
    /// The workspace overlay's dots for the chain shown.
    cloud: Option<explore_panel::CloudCache>,
    /// What the live region says as things change (screen readers).
    narrator: access::narration::Narrator,
    /// The keyboard shortcuts window (`?`) is open.
    shortcuts: bool,
    /// The theme and reduced motion.
    display: display::Display,
    /// The course page: allowed origins, events, progress.
    course: course::Course,
    /// The link gave the lesson's step (else a student coming back resumes where they were).
    lesson_step_given: bool,
    /// The lesson step shown once its robot by link has arrived.
    step_waiting_for_robot: Option<usize>,
    /// The rest of a link, applied once that step is shown.
    rest_after_robot: String,
    /// The lesson editor.
    editor: lesson_editor::LessonEditor,
    /// How much the 3-D view draws while it moves (`render_quality`).
    quality: render_quality::RenderQuality,
    /// The panels leave their background to the frame's clear colour (the same colour, one
    /// full-screen fill less per frame: `layout::JaclabApp::panel_frame`). On in the real
    /// runners; off in kittest, whose renderer clears to transparent.
    clear_paints_panels: bool,
}

impl JaclabApp {
    /// The app at its start-up state (PUMA 560 at home), on eframe's GPU.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Result<Self, RobotError> {
        let mut app = Self::with_samples(cc, viewport::ON_SCREEN_SAMPLES)?;
        app.clear_paints_panels = true;
        Ok(app)
    }

    /// [`JaclabApp::new`] with the 3-D view drawn at `samples` (1 or 4) per pixel; screen
    /// snapshots use 1, so they are deterministic.
    pub fn with_samples(cc: &eframe::CreationContext<'_>, samples: u32) -> Result<Self, RobotError> {
        let mut app = Self::headless()?;
        app.attach_gpu(cc, samples);
        #[cfg(target_arch = "wasm32")]
        {
            app.page_address = Some(web::page_address());
        }
        Ok(app)
    }

    /// Draws with the renderer and egui context of `cc` from now on (a new app, or one whose
    /// GPU was lost and whose renderer started again); the view is drawn afresh.
    fn attach_gpu(&mut self, cc: &eframe::CreationContext<'_>, samples: u32) {
        // Panel widths, open sections and window places stay as they were; textures belong
        // to the old renderer and are made again.
        if let Some(old) = &self.ctx {
            let memory = old.memory(|m| m.clone());
            cc.egui_ctx.memory_mut(|m| {
                *m = memory;
                m.caches = Default::default();
            });
        }
        if let Some(map) = &mut self.map {
            map.forget_texture();
        }
        fonts::install(&cc.egui_ctx);
        // The themes go in at the first frame (`display.apply`), as on every change.
        self.display.forget_applied();
        access::install(&cc.egui_ctx);
        layout::settle_passes(&cc.egui_ctx);
        self.ctx = Some(cc.egui_ctx.clone());
        self.viewport = None;
        self.drawn = false;
        self.pictured = None;
        if let Some((viewport, backend)) = Viewport::new(cc, samples) {
            self.quality.software = viewport.software;
            if viewport.loads_between_frames() {
                self.library.defer_reads();
            }
            self.viewport = Some(viewport);
            self.backend = backend;
        }
    }

    /// The app without a GPU view (tests of the panels, or a GPU failure).
    pub fn headless() -> Result<Self, RobotError> {
        let name = "puma560";
        let robot_spec = crate::robots::builtin::find(name)
            .ok_or_else(|| RobotError::UnknownRobot { name: name.to_owned(), known: String::new() })?;
        let robot = Robot::new(robot_spec.chain(&[])?);
        let q = open::home_pose(name, &robot);
        let qdot = vec![0.0; robot.chain.dof_count()];
        Ok(Self {
            state: AppState {
                robot: name.to_owned(),
                params: robot_spec.defaults(),
                urdf: None,
                base: None,
                tip: None,
                packages: String::new(),
                definition: None,
                q,
                qdot,
                kind: JacobianKind::Geometric,
                frame: ReferenceFrame::Base,
                point: [0.0; 3],
                show: Show { arm: true, axes: true, ellipsoids: true, ..Show::default() },
                row_order: RowOrder::LinearFirst,
                build_step: None,
            },
            robot,
            source: RobotSource::Builtin(robot_spec),
            notes: Vec::new(),
            error: None,
            notice: None,
            export_dir: ".".to_owned(),
            urdf_path: String::new(),
            library: MeshLibrary::sliced(crate::render::stl_slices::SLICE_TRIANGLES),
            viewport: None,
            camera: CameraControl::default(),
            hovered_column: None,
            lit_column: None,
            layout: layout::LayoutState::default(),
            compare: false,
            rate: RateControl::default(),
            define: DefineEditor::default(),
            remote: None,
            upload: None,
            fetch_requests: Vec::new(),
            page_address: None,
            backend: "none".to_owned(),
            last_hash: String::new(),
            drawn: false,
            pictured: None,
            gpu_restarts: 0,
            ctx: None,
            lesson: None,
            pending_lesson: None,
            embed: false,
            construction_playing: false,
            play_clock: 0.0,
            fd_epsilon: construction_panel::DEFAULT_FD_EPSILON,
            snap: None,
            snap_search: None,
            self_motion: None,
            map: None,
            cloud: None,
            narrator: access::narration::Narrator::default(),
            shortcuts: false,
            display: display::Display::from_system(),
            course: course::Course::default(),
            lesson_step_given: true,
            step_waiting_for_robot: None,
            rest_after_robot: String::new(),
            editor: lesson_editor::LessonEditor::default(),
            quality: render_quality::RenderQuality::default(),
            clear_paints_panels: false,
        })
    }

    /// Where the resolved-rate target ball was drawn in the last frame (egui points).
    pub fn target_on_screen(&self) -> Option<egui::Pos2> {
        self.viewport.as_ref().and_then(|v| v.target_on_screen)
    }

    /// Where the user has moved the camera (orbit, zoom, pan).
    pub fn camera(&self) -> &CameraControl {
        &self.camera
    }

    /// The folder native exports are written into.
    pub fn set_export_dir(&mut self, dir: &str) {
        self.export_dir = dir.to_owned();
    }

    /// The page address relative links (`#urdf=robots/…`) are resolved against.
    pub fn set_page_address(&mut self, address: &str) {
        self.page_address = Some(address.to_owned());
    }

    /// What is shown.
    pub fn state(&self) -> &AppState {
        &self.state
    }

    /// Where the robot comes from.
    pub fn source(&self) -> &RobotSource {
        &self.source
    }

    /// The robot shown.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The theme and reduced-motion preferences.
    pub fn display(&self) -> &display::Display {
        &self.display
    }

    /// Changes the theme and reduced-motion preferences (applied at the next frame).
    pub fn display_mut(&mut self) -> &mut display::Display {
        &mut self.display
    }

    /// The last error shown, if any.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The *define a robot* editor.
    pub fn define_editor(&mut self) -> &mut DefineEditor {
        &mut self.define
    }

    /// Hands the fetch requests to the page and its answers to the app (web); natively there is
    /// nothing that fetches, so a robot by link says so.
    fn exchange_fetches(&mut self, ctx: &egui::Context) {
        #[cfg(target_arch = "wasm32")]
        {
            for url in self.take_fetch_requests() {
                web::fetch(url, ctx.clone());
            }
            for (url, result) in web::take_fetched() {
                if !self.lesson_fetched(&url, &result) {
                    self.fetched(&url, result);
                }
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = ctx;
            let asked = self.take_fetch_requests();
            if let Some(url) = asked.first() {
                self.remote = None;
                self.pending_lesson = None;
                self.error = Some(format!(
                    "robots and lessons by link ({url}) open in the web app; natively, open the file or folder"
                ));
            }
        }
    }

    /// Frame and reference point of the shown kind (the geometric kind's choice; base axes for
    /// the analytical kinds; the defaults for the spatial and body kinds, which fix their own).
    pub fn reference(&self) -> GeometricReference {
        let reference = GeometricReference { frame: self.state.frame, point_in_tool: Vector3::from(self.state.point) };
        match self.state.kind {
            JacobianKind::Geometric => reference,
            JacobianKind::AnalyticalZyz | JacobianKind::AnalyticalRpy => {
                GeometricReference { frame: ReferenceFrame::Base, ..reference }
            }
            _ => GeometricReference::default(),
        }
    }

    /// The shown Jacobian, or why it does not exist here.
    pub fn jacobian(&self) -> Result<Jacobian, KinematicsError> {
        self.robot.chain.jacobian(self.state.kind, &self.state.q, &self.reference(), DEFAULT_REPRESENTATION_TOLERANCE)
    }

    /// The singularity analysis of the current pose, over the robot's task rows (all six, or
    /// the linear ones for a planar arm).
    pub fn analysis(&self) -> Result<SingularityAnalysis, KinematicsError> {
        self.robot.chain.analyze(&self.state.q, &AnalysisOptions { rows: self.task_rows(), ..Default::default() })
    }

    /// The rows the singularity read-outs use: the robot's task rows (the linear ones for a
    /// planar arm), all six for robots not built in.
    pub fn task_rows(&self) -> crate::kinematics::RowSet {
        match self.source {
            RobotSource::Builtin(r) => r.task_rows,
            _ => crate::kinematics::RowSet::All,
        }
    }
}

impl eframe::App for JaclabApp {
    /// Before egui starts a frame: how many passes it may run (`layout::settle_passes`; egui
    /// reads the limit when the frame starts, so it is set here, not in the frame).
    fn raw_input_hook(&mut self, ctx: &egui::Context, _raw_input: &mut egui::RawInput) {
        layout::settle_passes(ctx);
    }

    /// The panels' own colour (they leave their background to it: `clear_paints_panels`).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        // (The theme first: even a frame that draws nothing is cleared in its colour.)
        self.display.apply(ui.ctx());
        #[cfg(target_arch = "wasm32")]
        {
            if web_recovery::take_test_panic() {
                panic!("a deliberate test panic (in a frame)");
            }
            // The canvas goes wrong only when it is sized: at the start and on a resize.
            let size = ui.max_rect().size();
            // A frame laid out for a canvas that was the wrong size draws nothing: the next
            // one, at once, has the right size.
            let sized = !self.drawn || size != egui::vec2(self.layout().width, self.layout().height);
            if sized && web::keep_canvas_at_device_pixels(ui.ctx()) {
                return;
            }
            if !self.drawn {
                web::mark("jaclab:first-ui");
            }
        }
        // (Also here: a harness that runs frames without eframe's hook.)
        layout::settle_passes(ui.ctx());
        self.poll_png(frame);
        #[cfg(not(target_arch = "wasm32"))]
        self.open_dropped(ui.ctx());
        self.exchange_fetches(ui.ctx());
        self.load_in_frame(ui.ctx());
        if self.rate_active() {
            let dt = f64::from(ui.input(|i| i.stable_dt)).min(rate::MAX_STEP);
            if let Err(e) = self.rate_step(dt) {
                self.error = Some(e.to_string());
                self.rate.running = false;
                // Target mode waits for the target to move instead of retrying every frame.
                self.rate.stalled_at = self.rate.target;
            }
            ui.ctx().request_repaint();
        }
        self.play_construction(ui.ctx());
        self.animate_explore(ui.ctx());
        self.construction_keys(ui.ctx());
        self.global_keys(ui.ctx());
        self.lay_out(ui, frame);
        self.shortcuts_window(ui.ctx());
        // (`ready`, for the page and a course page, waits for the frame after the first picture.)
        if self.pictured.is_some() && !self.picture_painted(ui.ctx()) {
            ui.ctx().request_repaint();
        }
        self.exchange_course();
        let now = ui.input(|i| i.time);
        if let Some(wait) = self.narrate(now) {
            ui.ctx().request_repaint_after(std::time::Duration::from_secs_f64(wait));
        }
        access::live_region(ui, self.narrator.announcer.shown());
        // While a link's URDF is on its way the address keeps the link (a failed fetch can be
        // corrected or reloaded).
        #[cfg(target_arch = "wasm32")]
        {
            let hash = self.hash();
            if hash != self.last_hash && !self.waiting_for_urdf() && !self.waiting_for_lesson() {
                web::write_hash(&hash);
                self.last_hash = hash;
            }
            // A robot by link is `ready` once its URDF is shown (or failed, and said why).
            if self.picture_painted(ui.ctx()) {
                web::set_status("ready");
            }
            web::check_panics();
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}

/// A matrix entry as the app shows it: four decimals with a sign; display rounding only, so
/// |x| below half the last shown digit reads `+0.0000` rather than `-0.0000`.
fn cell_text(x: f64) -> String {
    let value = if x.abs() < 5e-5 { 0.0 } else { x };
    format!("{value:+.4}")
}

/// Opens the native window; returns when it closes.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native() -> Result<(), eframe::Error> {
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Wgpu,
        viewport: egui::ViewportBuilder::default().with_inner_size([1280.0, 800.0]).with_title("Jacobian Lab"),
        ..Default::default()
    };
    eframe::run_native("Jacobian Lab", options, Box::new(|cc| Ok(Box::new(JaclabApp::new(cc)?))))
}

impl JaclabApp {
    /// Whether the app is ready to be said so (`data-status="ready"`, a course page's
    /// `jaclab:ready`): a frame after the first whose shown pass drew the robot (`pictured`,
    /// nothing by link still on its way) has begun, so that picture has been painted and handed
    /// to the browser. The first frame lays out, tessellates and paints for a while after its
    /// `ui` (200-400 ms on SwiftShader; benches/README.md), and `ready` was said inside it before.
    fn picture_painted(&self, ctx: &egui::Context) -> bool {
        self.pictured.is_some_and(|first| ctx.cumulative_frame_nr() > first)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_that_fails_to_load_keeps_the_previous_one() {
        let mut app = JaclabApp::headless().unwrap();
        let before = app.state().clone();
        app.load_robot("/no/such/robot.urdf");
        assert_eq!(app.state(), &before);
        assert!(app.error.as_deref().is_some_and(|e| e.contains("could not load")));
        app.load_robot("ur5");
        assert_eq!(app.state().robot, "ur5");
        assert_eq!(app.state().q.len(), 6);
        assert!(app.error.is_none());
    }

    #[test]
    fn shown_jacobian_equals_the_cli_numbers() {
        let app = JaclabApp::headless().unwrap();
        let j = app.jacobian().unwrap();
        let chain = crate::robots::builtin::find("puma560").unwrap().chain(&[]).unwrap();
        assert_eq!(j, chain.geometric_jacobian(&app.state().q).unwrap());
        assert_eq!(crate::kinematics::jacobian::TWIST_ROWS, app.state().kind.row_labels());
    }
}
