//! What the web page does when something below the app fails (wasm32 only).
//!
//! - **The GPU goes away**: a WebGL2 context loss (`webglcontextlost`: a driver reset, a
//!   laptop switching GPUs, the browser reclaiming contexts) or a lost WebGPU device. The app
//!   itself is kept: its renderer is started again on a fresh canvas with the same robot, pose,
//!   lesson, uploaded files and panels, and a notice says what happened. If the GPU is lost
//!   [`MAX_LOSSES`] times within [`LOSS_WINDOW_MS`], the page shows why and a Reload button
//!   instead of trying forever.
//! - **A panic** (a bug): the wasm cannot go on, so the page shows the panic's message, sets
//!   `data-status="error"` and offers Reload (the address keeps the robot, pose and lesson
//!   step). [`take_test_panic`] and `jaclab_test_panic` are the deliberate trigger the browser
//!   tests use (`web/tests/abuse.mjs`); `index.html` offers them as `window.jaclabTest` only on
//!   a page opened with `?jaclab-test`.

use std::cell::{Cell, RefCell};

use wasm_bindgen::{JsCast, prelude::*};

use super::JaclabApp;
use super::web::{self, RUNNER};

/// GPU losses within [`LOSS_WINDOW_MS`] after which the page stops restarting the renderer.
pub const MAX_LOSSES: usize = 3;
/// The window (milliseconds) in which [`MAX_LOSSES`] losses give up.
pub const LOSS_WINDOW_MS: f64 = 60_000.0;

thread_local! {
    /// Which start of the renderer is the current one. A loss reported for an older one is
    /// ignored: giving a device back reports it as lost too.
    static GENERATION: Cell<u32> = const { Cell::new(0) };
    /// When (ms since navigation) each recent loss happened.
    static LOSSES: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
    /// A restart is on its way (a loss reported twice, by the canvas and the device, is one).
    static RESTARTING: Cell<bool> = const { Cell::new(false) };
    /// The panic hook is installed.
    static HOOKED: Cell<bool> = const { Cell::new(false) };
    /// The test trigger asked for a panic in the next frame.
    static PANIC_NEXT_FRAME: Cell<bool> = const { Cell::new(false) };
}

/// After eframe's own hook: a panic shows its message and the Reload button on the page
/// (installed once; later calls do nothing).
pub fn install_panic_hook() {
    if HOOKED.with(|h| h.replace(true)) {
        return;
    }
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        previous(info);
        web::show_error(&format!(
            "Jacobian Lab stopped because of a bug ({info}). Reload the page to go on: the address keeps \
             the robot, pose and lesson step (an uploaded robot has to be opened again)."
        ));
    }));
}

/// Watches the renderer that `cc` describes, on `canvas`, for a loss of its GPU.
pub fn watch_gpu(cc: &eframe::CreationContext<'_>, canvas: &web_sys::HtmlCanvasElement) {
    let generation = GENERATION.with(Cell::get);
    let _ = cc;
    #[cfg(feature = "webgpu")]
    if let Some(render_state) = cc.wgpu_render_state.as_ref() {
        render_state.device.set_device_lost_callback(move |reason, message| {
            let why = if message.is_empty() { format!("{reason:?}") } else { format!("{reason:?}: {message}") };
            gpu_lost(generation, format!("the WebGPU device was lost ({why})"));
        });
    }
    let on_lost = Closure::<dyn FnMut(web_sys::Event)>::new(move |event: web_sys::Event| {
        event.prevent_default();
        gpu_lost(generation, "the WebGL2 context was lost".to_owned());
    });
    let _ = canvas.add_event_listener_with_callback("webglcontextlost", on_lost.as_ref().unchecked_ref());
    // The listener lives as long as the page (one per start, and starts are bounded).
    on_lost.forget();
}

/// A loss of the renderer of start `generation`: restarts it, outside the callback that said so.
fn gpu_lost(generation: u32, why: String) {
    if generation != GENERATION.with(Cell::get) || RESTARTING.with(|r| r.replace(true)) {
        return;
    }
    web::mark("jaclab:gpu-lost");
    web_sys::console::warn_1(&JsValue::from_str(&format!("Jacobian Lab: {why}")));
    wasm_bindgen_futures::spawn_local(async move {
        restart(&why);
        RESTARTING.with(|r| r.set(false));
    });
}

/// Starts the renderer again with the running app, or says why not.
fn restart(why: &str) {
    let now = web::now_ms();
    let recent = LOSSES.with(|losses| {
        let mut losses = losses.borrow_mut();
        losses.retain(|t| now - t < LOSS_WINDOW_MS);
        losses.push(now);
        losses.len()
    });
    if recent > MAX_LOSSES {
        stop_runner();
        web::show_error(&format!(
            "Jacobian Lab lost its GPU {recent} times within a minute (last: {why}), so it stopped \
             trying. Reload the page to go on: the address keeps the robot, pose and lesson step."
        ));
        return;
    }
    let Some(app) = take_app() else {
        web::show_error(&format!("Jacobian Lab lost its GPU ({why}) and could not keep the app. Reload the page."));
        return;
    };
    // The old device, given back now, reports itself lost too: that report is ignored.
    GENERATION.with(|g| g.set(g.get() + 1));
    stop_runner();
    let Some(canvas) = fresh_canvas() else {
        web::show_error(&format!(
            "Jacobian Lab lost its GPU ({why}) and could not make a new canvas. Reload the page."
        ));
        return;
    };
    web::set_status("loading");
    let notice = format!("{why}: the view was started again; nothing else changed");
    web::run_on(canvas, Carried::App(Box::new(app), notice));
}

/// What a start of the renderer runs: a new app, or the one that was running.
pub enum Carried {
    /// A new app from the page's address.
    Fresh,
    /// The app that was running, with the notice to show.
    App(Box<JaclabApp>, String),
}

impl Carried {
    /// The app for a renderer just started (`cc`) on `canvas`.
    pub fn into_app(
        self,
        cc: &eframe::CreationContext<'_>,
        canvas: &web_sys::HtmlCanvasElement,
    ) -> Result<JaclabApp, super::RobotError> {
        watch_gpu(cc, canvas);
        match self {
            Carried::Fresh => {
                let mut app = JaclabApp::new(cc)?;
                web::mark("jaclab:app-created");
                app.apply_hash(&web::read_hash());
                Ok(app)
            }
            Carried::App(mut app, notice) => {
                app.attach_gpu(cc, super::viewport::ON_SCREEN_SAMPLES);
                app.gpu_restarts += 1;
                app.notice = Some(notice);
                web::mark("jaclab:gpu-restarted");
                Ok(*app)
            }
        }
    }
}

/// The running app, taken out of its runner (`None` when it panicked or is busy).
fn take_app() -> Option<JaclabApp> {
    let placeholder = JaclabApp::headless().ok()?;
    RUNNER.with(|r| {
        let runner = r.borrow();
        let mut app = runner.as_ref()?.app_mut::<JaclabApp>()?;
        Some(std::mem::replace(&mut *app, placeholder))
    })
}

/// Stops the running renderer and forgets it.
fn stop_runner() {
    if let Some(runner) = RUNNER.with(|r| r.borrow_mut().take()) {
        runner.destroy();
    }
}

/// Replaces `#jaclab_canvas` by a new one (a canvas whose context was lost keeps it).
fn fresh_canvas() -> Option<web_sys::HtmlCanvasElement> {
    let document = web_sys::window()?.document()?;
    let old = document.get_element_by_id("jaclab_canvas")?;
    let canvas: web_sys::HtmlCanvasElement = document.create_element("canvas").ok()?.dyn_into().ok()?;
    canvas.set_id("jaclab_canvas");
    old.replace_with_with_node_1(&canvas).ok()?;
    Some(canvas)
}

/// The test trigger: whether a panic in this frame was asked for (once).
pub fn take_test_panic() -> bool {
    PANIC_NEXT_FRAME.with(|p| p.replace(false))
}

/// Test only (`window.jaclabTest.panic(where)` on a page opened with `?jaclab-test`): a
/// deliberate panic, at once in this call (`where` = `call`) or in the next frame (`frame`).
#[wasm_bindgen]
pub fn jaclab_test_panic(place: &str) -> Result<(), JsValue> {
    match place {
        "call" => panic!("a deliberate test panic (in a call from the page)"),
        "frame" => {
            PANIC_NEXT_FRAME.with(|p| p.set(true));
            RUNNER.with(|r| {
                if let Some(app) = r.borrow().as_ref().and_then(|runner| runner.app_mut::<JaclabApp>())
                    && let Some(ctx) = &app.ctx
                {
                    ctx.request_repaint();
                }
            });
            Ok(())
        }
        other => Err(JsValue::from_str(&format!("jaclab_test_panic: '{other}' is neither 'call' nor 'frame'"))),
    }
}
