//! The web entry point (wasm32 only): starts the app on `#jaclab_canvas`, keeps
//! `document.body.dataset.status` (`loading` → `ready` | `error`), shows panics and GPU failures
//! on the page, exposes `jaclab_state()` / `jaclab_set(json)` behind `window.jaclab`, and
//! fetches what a robot by link needs (`fetch`, answered through `take_fetched`), and talks to
//! an embedding course page (`postMessage` both ways, progress in `localStorage`).

use std::cell::RefCell;

use wasm_bindgen::{JsCast, prelude::*};

use super::JaclabApp;
use super::web_recovery::{self, Carried};

thread_local! {
    /// The running app's runner (replaced when the GPU is lost and the renderer starts again).
    pub(super) static RUNNER: RefCell<Option<eframe::WebRunner>> = const { RefCell::new(None) };
    /// Messages posted to the page (origin, data as JSON), for the app's next frame.
    static MESSAGES: RefCell<Vec<(String, serde_json::Value)>> = const { RefCell::new(Vec::new()) };
}

/// The browser's `localStorage` (`None` where it is off, e.g. blocked third-party storage).
fn storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok().flatten()
}

/// The stored value of `key`.
pub fn storage_get(key: &str) -> Option<String> {
    storage()?.get_item(key).ok().flatten()
}

/// Stores `value` under `key` (silently nothing where storage is off or full).
pub fn storage_set(key: &str, value: &str) {
    if let Some(s) = storage() {
        let _ = s.set_item(key, value);
    }
}

/// Removes `key`.
pub fn storage_remove(key: &str) {
    if let Some(s) = storage() {
        let _ = s.remove_item(key);
    }
}

/// Listens for messages posted to the page (a course page's commands); they wait in
/// [`MESSAGES`] for the app's next frame, which is asked for.
fn listen_for_messages() {
    let Some(window) = web_sys::window() else { return };
    let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(|event: web_sys::MessageEvent| {
        // Structured data only; a string is read as JSON if it is JSON.
        let data = js_sys::JSON::stringify(&event.data())
            .ok()
            .and_then(|t| t.as_string())
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        let Some(data) = data else { return };
        if data.get("type").and_then(|t| t.as_str()).is_none_or(|t| !t.starts_with("jaclab:")) {
            return;
        }
        MESSAGES.with(|m| {
            let mut m = m.borrow_mut();
            if m.len() < 100 {
                m.push((event.origin(), data));
            }
        });
        let _ = with_app(|app| {
            if let Some(ctx) = &app.ctx {
                ctx.request_repaint();
            }
            Ok(())
        });
    });
    let _ = window.add_event_listener_with_callback("message", on_message.as_ref().unchecked_ref());
    on_message.forget();
}

/// The messages posted since the last call.
pub fn take_messages() -> Vec<(String, serde_json::Value)> {
    MESSAGES.with(|m| std::mem::take(&mut *m.borrow_mut()))
}

/// Posts `events` to the embedding page (none when the app is not in a frame): to each of
/// `hosts`, or to any origin when there are none (the events hold nothing private).
pub fn post_to_parent(events: &[serde_json::Value], hosts: &[String]) {
    let Some(window) = web_sys::window() else { return };
    let Ok(Some(parent)) = window.parent() else { return };
    if events.is_empty() || js_sys::Object::is(&parent, &window) {
        return;
    }
    for event in events {
        let Ok(value) = js_sys::JSON::parse(&event.to_string()) else { continue };
        if hosts.is_empty() {
            let _ = parent.post_message(&value, "*");
        }
        for host in hosts {
            let _ = parent.post_message(&value, host);
        }
    }
}

/// Whether the CSS media query `query` matches (`(prefers-reduced-motion: reduce)`, …).
pub fn media_matches(query: &str) -> bool {
    web_sys::window().and_then(|w| w.match_media(query).ok().flatten()).is_some_and(|m| m.matches())
}

fn body() -> Option<web_sys::HtmlElement> {
    web_sys::window()?.document()?.body()
}

/// Sets `document.body.dataset.status`; once it is `error` it stays so (the page's message
/// says what to do).
pub fn set_status(status: &str) {
    if let Some(body) = body() {
        let now = body.dataset().get("status");
        if now.as_deref() == Some("error") {
            return;
        }
        if now.as_deref() != Some(status) {
            mark(&format!("jaclab:{status}"));
        }
        let _ = body.dataset().set("status", status);
    }
}

/// Milliseconds since navigation start (`performance.now()`), for timing work in the page.
pub fn now_ms() -> f64 {
    web_sys::window().and_then(|w| w.performance()).map_or(0.0, |p| p.now())
}

/// A `performance.mark` (start-up phases show in the browser's profiler and in the browser
/// tests' timing line).
pub fn mark(name: &str) {
    if let Some(performance) = web_sys::window().and_then(|w| w.performance()) {
        let _ = performance.mark(name);
    }
}

/// Shows `message` in `#jaclab_error` (its `#jaclab_error_text`, beside the Reload button)
/// and sets the status to `error`. The first message stays: what follows a failure is its echo.
pub fn show_error(message: &str) {
    if body().and_then(|b| b.dataset().get("status")).as_deref() == Some("error") {
        return;
    }
    set_status("error");
    let Some(document) = web_sys::window().and_then(|w| w.document()) else { return };
    if let Some(text) =
        document.get_element_by_id("jaclab_error_text").or_else(|| document.get_element_by_id("jaclab_error"))
    {
        text.set_text_content(Some(message));
    }
    if let Some(element) = document.get_element_by_id("jaclab_error") {
        let _ = element.remove_attribute("hidden");
    }
}

/// The URL fragment without `#`.
pub fn read_hash() -> String {
    web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default().trim_start_matches('#').to_owned()
}

/// Replaces the URL fragment without adding a history entry.
pub fn write_hash(hash: &str) {
    if let Some(window) = web_sys::window()
        && let Ok(history) = window.history()
    {
        let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{hash}")));
    }
}

/// A finished fetch: the URL, and its bytes or why not.
type Fetched = (String, Result<Vec<u8>, String>);

thread_local! {
    static LAST_DOWNLOAD: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
    static FETCHED: RefCell<Vec<Fetched>> = const { RefCell::new(Vec::new()) };
}

/// What a rejected promise or thrown value says.
fn describe(value: &JsValue) -> String {
    value
        .as_string()
        .or_else(|| value.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message())))
        .unwrap_or_else(|| format!("{value:?}"))
}

/// Fetches `url` in the background; the answer is kept for [`take_fetched`] and a repaint is
/// asked for (of the app running then: the renderer may have started again since).
pub fn fetch(url: String, ctx: eframe::egui::Context) {
    wasm_bindgen_futures::spawn_local(async move {
        let result = fetch_bytes(&url).await;
        FETCHED.with(|f| f.borrow_mut().push((url, result)));
        let now = RUNNER.with(|r| {
            r.borrow().as_ref().and_then(|runner| runner.app_mut::<JaclabApp>().and_then(|app| app.ctx.clone()))
        });
        now.unwrap_or(ctx).request_repaint();
    });
}

async fn fetch_bytes(url: &str) -> Result<Vec<u8>, String> {
    use wasm_bindgen_futures::JsFuture;
    let window = web_sys::window().ok_or("no window")?;
    let response = JsFuture::from(window.fetch_with_str(url)).await.map_err(|e| {
        format!("network error ({}); is the server up, and does it allow this page (CORS)?", describe(&e))
    })?;
    let response: web_sys::Response = response.dyn_into().map_err(|_| "the answer is not an HTTP response")?;
    if !response.ok() {
        return Err(format!("HTTP {} {}", response.status(), response.status_text()).trim_end().to_owned());
    }
    let body = JsFuture::from(response.array_buffer().map_err(|e| describe(&e))?).await.map_err(|e| describe(&e))?;
    Ok(js_sys::Uint8Array::new(&body).to_vec())
}

/// The fetches finished since the last call: (URL, bytes or why not).
pub fn take_fetched() -> Vec<Fetched> {
    FETCHED.with(|f| std::mem::take(&mut *f.borrow_mut()))
}

/// The page's address without its fragment (for the copy-link button).
pub fn page_address() -> String {
    let Some(location) = web_sys::window().map(|w| w.location()) else { return String::new() };
    let href = location.href().unwrap_or_default();
    href.split('#').next().unwrap_or_default().to_owned()
}

/// Offers `bytes` to the user as a download called `name`.
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    let describe = |e: JsValue| e.as_string().unwrap_or_else(|| format!("{e:?}"));
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(describe)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(describe)?;
    let anchor = document
        .create_element("a")
        .map_err(describe)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| "cannot create a link")?;
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    // The browser reads the blob after this returns, so the previous download's URL is the
    // one released now.
    if let Some(previous) = LAST_DOWNLOAD.with(|last| last.borrow_mut().replace(url)) {
        web_sys::Url::revoke_object_url(&previous).map_err(describe)?;
    }
    Ok(())
}

/// Starts the app (called once by the page's module script).
#[wasm_bindgen(start)]
pub fn start() {
    set_status("loading");
    listen_for_messages();
    let canvas = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("jaclab_canvas"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok());
    let Some(canvas) = canvas else {
        show_error("Jacobian Lab: the page has no <canvas id=\"jaclab_canvas\">.");
        return;
    };
    run_on(canvas, Carried::Fresh);
}

/// The renderer's options. The WebGPU bundle (the `webgpu` feature) paints through wgpu on the
/// browser's WebGPU; the WebGL2 one (the `webgl` feature alone, which web/main.js loads where
/// WebGPU gives no adapter or only a software one, or on `?backend=webgl2`) paints egui with
/// glow and the view through WebGL2 itself (`render::webgl`).
///
/// Where that WebGL2 draws in `software`, egui's dithering (a noise of under one 8-bit step
/// added to every pixel against banding, invisible in the app's flat colours) is off: egui_glow's
/// fragment shader then costs SwiftShader less for every pixel of the canvas, and a slider
/// drag's frames came about 15 % more often (`web/tests/smooth.mjs`, benches/README.md). (The
/// WebGPU bundle is never told `software`: it dithers, as eframe does by default.)
fn web_options(software: bool) -> eframe::WebOptions {
    let options = eframe::WebOptions { dithering: !software, ..Default::default() };
    #[cfg(not(feature = "webgpu"))]
    let options = eframe::WebOptions {
        renderer: eframe::Renderer::Glow,
        webgl_context_option: eframe::WebGlContextOption::WebGl2,
        ..options
    };
    options
}

/// The WebGL2 bundle makes the canvas's context itself, before eframe asks for one (which then
/// gets this one): no multisampling, depth or stencil in the canvas's own framebuffer (egui
/// smooths its shapes itself, and the 3-D view has its own multisampled target), and opaque.
/// The browser's default (antialias: true) multisampled every egui triangle and resolved the
/// whole canvas each frame, a cost a software renderer feels (benches/README.md). Returns
/// whether the browser's WebGL2 draws on the CPU.
///
/// Where the browser's WebGL2 draws on the CPU (SwiftShader: a throwaway context is asked
/// first), the canvas is also `desynchronized`: measured in Chromium there, the browser tests'
/// tasks over 100 ms fell (12 to 1 in layout.mjs) and the longest pointer event of a slider
/// drag was 64–80 ms against 112–144 ms, with about as many frames (benches/README.md). After a
/// GPU loss it is made again, on the new canvas. On a GPU the canvas stays synchronized with
/// the page's other content (a desynchronized canvas may be drawn straight to the screen
/// there, and tear).
#[cfg(not(feature = "webgpu"))]
fn make_webgl2_context(canvas: &web_sys::HtmlCanvasElement) -> bool {
    let desynchronized = software_webgl2();
    let options = js_sys::Object::new();
    for (key, value) in [
        ("antialias", false),
        ("depth", false),
        ("stencil", false),
        ("alpha", false),
        ("desynchronized", desynchronized),
    ] {
        // (Setting a key on a fresh plain object cannot fail.)
        let _ = js_sys::Reflect::set(&options, &key.into(), &value.into());
    }
    // (No context here is no failure: eframe asks again and reports it.)
    let _ = canvas.get_context_with_context_options("webgl2", &options);
    if desynchronized {
        mark("jaclab:canvas-desynchronized");
    }
    desynchronized
}

/// Whether the browser's WebGL2 draws on the CPU. Where `web/main.js` found so before it chose
/// this bundle (its mark `jaclab:webgl2-draws-in-software`), that is the answer; else it is
/// asked of a throwaway canvas's context (given back at once): the page's canvas takes its
/// attributes from its first context. (That second throwaway context cost the start about 20 ms
/// of the page's thread where the browser draws in software: benches/README.md.)
#[cfg(not(feature = "webgpu"))]
fn software_webgl2() -> bool {
    let Some(window) = web_sys::window() else { return false };
    if window.performance().is_some_and(|p| p.get_entries_by_name("jaclab:webgl2-draws-in-software").length() > 0) {
        return true;
    }
    let Some(document) = window.document() else { return false };
    let Some(canvas) =
        document.create_element("canvas").ok().and_then(|c| c.dyn_into::<web_sys::HtmlCanvasElement>().ok())
    else {
        return false;
    };
    let Some(gl) =
        canvas.get_context("webgl2").ok().flatten().and_then(|c| c.dyn_into::<web_sys::WebGl2RenderingContext>().ok())
    else {
        return false;
    };
    let software = super::render_quality::webgl2_is_software(&gl);
    if let Ok(Some(lose)) = gl.get_extension("WEBGL_lose_context") {
        lose.unchecked_into::<web_sys::WebglLoseContext>().lose_context();
    }
    software
}

/// Starts a renderer on `canvas` with the app `carried` (a new one, or the one that ran
/// before its GPU was lost) and keeps it in [`RUNNER`].
pub(super) fn run_on(canvas: web_sys::HtmlCanvasElement, carried: Carried) {
    let runner = eframe::WebRunner::new();
    web_recovery::install_panic_hook();
    RUNNER.with(|r| *r.borrow_mut() = Some(runner.clone()));
    #[cfg(not(feature = "webgpu"))]
    let software = make_webgl2_context(&canvas);
    #[cfg(feature = "webgpu")]
    let software = false;
    wasm_bindgen_futures::spawn_local(async move {
        let watched = canvas.clone();
        let result = runner
            .start(
                canvas,
                web_options(software),
                Box::new(move |cc| {
                    mark("jaclab:gpu-ready");
                    Ok(Box::new(carried.into_app(cc, &watched)?))
                }),
            )
            .await;
        if let Err(e) = result {
            show_error(&format!("Jacobian Lab could not start its GPU renderer (WebGPU or WebGL2): {e:?}"));
        }
    });
}

/// Called every frame by the app: reports panics on the page.
pub fn check_panics() {
    RUNNER.with(|r| {
        if let Some(runner) = r.borrow().as_ref()
            && let Some(summary) = runner.panic_summary()
        {
            show_error(&format!("Jacobian Lab crashed: {}", summary.message()));
        }
    });
}

/// `window.jaclab.state()`: what is shown, as JSON.
#[wasm_bindgen]
pub fn jaclab_state() -> String {
    read_app(JaclabApp::state_json)
}

/// What `read` says of the running app, or `null` while it is not running or is busy drawing.
fn read_app(read: impl FnOnce(&JaclabApp) -> String) -> String {
    RUNNER.with(|r| {
        r.borrow()
            .as_ref()
            .and_then(|runner| runner.app_mut::<JaclabApp>().map(|app| read(&app)))
            .unwrap_or_else(|| "null".to_owned())
    })
}

thread_local! {
    /// The frame in which [`keep_canvas_at_device_pixels`] last resized the canvas.
    static RESIZED_IN_FRAME: std::cell::Cell<Option<u64>> = const { std::cell::Cell::new(None) };
}

/// Keeps the canvas at devicePixelRatio pixels per CSS pixel, so that egui lays out for the
/// window's CSS size and text stays sharp. Some browsers (seen: Chromium's device emulation)
/// report the canvas's devicePixelContentBoxSize in CSS pixels; eframe then sizes the canvas
/// one pixel per CSS pixel and lays out for a window 1/dpr as wide. Where the canvas is that
/// far off (more than a pixel of rounding), this puts it right and asks for another frame.
///
/// Returns whether the frame that called it was laid out for the wrong size, and so had better
/// draw nothing (on an emulated phone at 3×, the whole app in the top-left ninth of the screen,
/// and a view picture made only to be thrown away: benches/README.md). Never in two frames in
/// a row: a canvas that kept refusing its size would otherwise never be drawn.
pub fn keep_canvas_at_device_pixels(ctx: &eframe::egui::Context) -> bool {
    let Some(window) = web_sys::window() else { return false };
    let canvas = window
        .document()
        .and_then(|d| d.get_element_by_id("jaclab_canvas"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok());
    let Some(canvas) = canvas else { return false };
    let dpr = window.device_pixel_ratio();
    let want = |css: i32| (f64::from(css) * dpr).round();
    let (width, height) = (want(canvas.client_width()), want(canvas.client_height()));
    let off = |have: u32, want: f64| (f64::from(have) - want).abs() > dpr + 1.0;
    if width < 1.0 || height < 1.0 || !(off(canvas.width(), width) || off(canvas.height(), height)) {
        return false;
    }
    canvas.set_width(width as u32);
    canvas.set_height(height as u32);
    ctx.request_repaint();
    mark("jaclab:canvas-resized");
    let frame = ctx.cumulative_frame_nr();
    let before = RESIZED_IN_FRAME.with(|r| r.replace(Some(frame)));
    before.is_none_or(|before| before.saturating_add(1) != frame)
}

/// `window.jaclab.benchmark()`: times the kinematics kernels of `benches/kinematics.rs` in
/// this browser (about 0.5 s each, 3 s in all, on the page's thread: the page does not draw meanwhile), as
/// JSON `[{id, ns_per_call, calls}]`.
#[wasm_bindgen]
pub fn jaclab_benchmark() -> String {
    let performance = web_sys::window().and_then(|w| w.performance());
    let Some(performance) = performance else { return "[]".to_owned() };
    let now = move || performance.now();
    let timings = crate::kernels::time_kernels(&now, 100.0);
    serde_json::to_string(&timings).unwrap_or_else(|_| "[]".to_owned())
}

/// `window.jaclab.layout()`: where the 3-D view and each panel are (CSS pixels), as JSON.
#[wasm_bindgen]
pub fn jaclab_layout() -> String {
    read_app(JaclabApp::layout_json)
}

/// `window.jaclab.set({lesson, step, robot, urdf, base, tip, q, kind, build_step,
/// row_order})`: changes what is shown.
#[wasm_bindgen]
pub fn jaclab_set(json: &str) -> Result<(), JsValue> {
    with_app(|app| app.set_json(json))
}

/// `window.jaclab.lesson()`: the open lesson and step, as JSON (`null` when none).
#[wasm_bindgen]
pub fn jaclab_lesson() -> String {
    read_app(JaclabApp::lesson_json)
}

/// `window.jaclab.answer(value)`: checks an answer to the step's question (`value` as JSON);
/// returns `{correct, explanation}` as JSON.
#[wasm_bindgen]
pub fn jaclab_answer(value: &str) -> Result<String, JsValue> {
    with_app(|app| app.answer_json(value))
}

/// Clicks the page element `id` (the hidden file and folder inputs of `index.html`); the
/// browser allows it because the user's click on the egui button happened just before.
pub fn click_element(id: &str) {
    if let Some(element) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(id))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        element.click();
    }
}

/// Files from the page (file input, folder input or a drop): `manifest` is a JSON array of
/// `[path, length]` pairs and `data` their bytes one after another. Opens the URDF among them
/// once the frames after have taken them in (`app::upload`: a zip is unpacked a few megabytes
/// a frame); an error (shown in the app) leaves the robot as it was.
#[wasm_bindgen]
pub fn jaclab_open_files(name: &str, manifest: &str, data: &[u8]) -> Result<(), JsValue> {
    // The files are handed over here; a zip among them is unpacked over the next frames and
    // the set opened once it is all in (app::upload).
    let files = (|| -> Result<crate::robots::files::FileSetBuilder, String> {
        let entries: Vec<(String, usize)> =
            serde_json::from_str(manifest).map_err(|e| format!("bad file list: {e}"))?;
        let mut files = crate::robots::files::FileSetBuilder::new(name);
        let mut at = 0usize;
        for (path, length) in entries {
            let bytes = data.get(at..at.saturating_add(length)).ok_or("the file list does not match the bytes")?;
            at += length;
            files.push(&path, bytes.to_vec());
        }
        Ok(files)
    })();
    with_app(|app| {
        let result = match files {
            Ok(files) => {
                app.start_upload(files);
                Ok(())
            }
            Err(e) => {
                let message = format!("could not open '{name}': {e}");
                app.error = Some(message.clone());
                Err(message)
            }
        };
        if let Some(ctx) = &app.ctx {
            ctx.request_repaint();
        }
        result
    })
}

/// A lesson JSON opened from this computer (the lesson editor's *open lesson JSON…*): shown,
/// and loaded into the editor. A bad file is shown as the app's error and changes nothing.
#[wasm_bindgen]
pub fn jaclab_open_lesson(name: &str, text: &str) -> Result<(), JsValue> {
    with_app(|app| {
        let result = app.open_lesson_json(name, text);
        if let Err(e) = &result {
            app.editor.message = Some(e.clone());
        }
        if let Some(ctx) = &app.ctx {
            ctx.request_repaint();
        }
        result
    })
}

/// Runs `f` on the running app, outside eframe's frames (a task of the page's own); `false`
/// where there is none or it is busy.
#[cfg(feature = "webgl")]
pub(super) fn with_running_app(f: impl FnOnce(&mut JaclabApp)) -> bool {
    with_app(|app| {
        f(app);
        Ok(())
    })
    .is_ok()
}

/// Runs `f` on the running app (`Err` when it is not running or is busy drawing).
fn with_app<T>(f: impl FnOnce(&mut JaclabApp) -> Result<T, String>) -> Result<T, JsValue> {
    RUNNER.with(|r| {
        let borrowed = r.borrow();
        let runner = borrowed.as_ref().ok_or_else(|| JsValue::from_str("Jacobian Lab is not running"))?;
        let mut app = runner.app_mut::<JaclabApp>().ok_or_else(|| JsValue::from_str("Jacobian Lab is busy"))?;
        f(&mut app).map_err(|e| JsValue::from_str(&e))
    })
}

/// A problem the page met before the app saw the files (too large, unreadable): shown in the
/// app's error line, the robot stays.
#[wasm_bindgen]
pub fn jaclab_report(message: &str) -> Result<(), JsValue> {
    with_app(|app| {
        app.error = Some(message.to_owned());
        if let Some(ctx) = &app.ctx {
            ctx.request_repaint();
        }
        Ok(())
    })
}

/// `window.jaclab.export(what)`: the text of an export (`json`, `csv`, `latex`, `analysis`)
/// for what is shown, the same as the downloaded file.
#[wasm_bindgen]
pub fn jaclab_export(what: &str) -> Result<String, JsValue> {
    with_app(|app| {
        let kind = super::TextExport::from_name(what)
            .ok_or_else(|| format!("unknown export '{what}' (json, csv, latex, analysis)"))?;
        let file = app.export_text(kind)?;
        String::from_utf8(file.bytes).map_err(|e| e.to_string())
    })
}

/// `window.jaclab.download(what)`: what the export buttons do (`png` or a text export).
#[wasm_bindgen]
pub fn jaclab_download(what: &str) -> Result<(), JsValue> {
    with_app(|app| app.request_export(what))
}
