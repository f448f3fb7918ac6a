//! Pictures drawn between frames, on the WebGL2 side of a software renderer (`view_webgl`).
//!
//! Where Chromium composites in software, a frame that changed the WebGL canvas copies it back
//! to the CPU on the page's thread, so that frame's task waits until the GPU process has drawn
//! everything sent before it: a full picture that SwiftShader takes 100–200 ms to draw made
//! its frame a task that long, and a PNG read back with `readPixels` waited the same way
//! (benches/README.md). Drawing into a target of our own leaves the canvas unchanged, so such a
//! picture's draws are sent from a task of their own after the frame (a zero timeout), followed
//! by a fence; a PNG is copied into a buffer of the GPU's and read once the fence has passed.
//! The frames meanwhile show the reduced picture. The window's `jaclab-gpu-work` event hands
//! `web/main.js` the promise of the work and the function that starts it: the page starts it
//! after the commit of the animation frame it was asked in (or, asked in an input event, of the
//! next one), and holds the app's next frame until the work is done, so no frame's task waits
//! for it either; that frame shows the picture. Without the page's script the work starts after
//! a zero timeout. The target of a new size that such a picture is drawn into is made between
//! frames too ([`MadeLater`]).

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use wasm_bindgen::JsValue;
use web_sys::WebGl2RenderingContext as Gl;

use super::view_frame::{LastPicture, TargetSize};
use crate::render::draw_list::DrawList;
use crate::render::webgl::{WebGlRenderer, WebGlTarget};

/// Milliseconds between two looks at a fence.
const FENCE_POLL_MS: i32 = 4;

/// Looks at a fence before giving up on it (about two seconds: a lost context, a browser that
/// never answers).
const FENCE_POLLS: u32 = 500;

/// What the task of a [`Between`] shares with the view.
#[derive(Default)]
struct Work {
    /// The draws, until the task takes them; none for a read alone.
    draws: RefCell<Option<DrawList>>,
    /// Called off before the task began (or by the task, when the renderer was busy).
    called_off: Cell<bool>,
    /// The task has sent the draws (the target holds the picture for whatever is drawn after).
    sent: Cell<bool>,
    /// Read the picture back as a PNG after the draws.
    read: Cell<bool>,
    /// The PNG, once read and encoded.
    png: RefCell<Option<Result<Vec<u8>, String>>>,
    /// The task is over.
    done: Cell<bool>,
}

/// A picture drawn into a target between two frames (or one read back from it).
pub(super) struct Between {
    /// The target (the one of `Targets` not shown, while it is drawn into).
    pub target: Rc<WebGlTarget>,
    /// The picture it holds once the draws are sent.
    pub picture: LastPicture,
    /// The view has taken the picture in (marked its target as holding it), once.
    pub taken_in: bool,
    work: Rc<Work>,
}

impl Between {
    /// Draws `list` into `target` (to hold `picture`) between frames, and reads it back as a
    /// PNG after when `read`.
    pub fn draw(
        gl: &Gl,
        renderer: &Rc<RefCell<WebGlRenderer>>,
        target: Rc<WebGlTarget>,
        picture: LastPicture,
        list: DrawList,
        read: bool,
    ) -> Self {
        let work = Rc::new(Work { draws: RefCell::new(Some(list)), ..Work::default() });
        work.read.set(read);
        Self::start(gl, renderer, &target, &work);
        Self { target, picture, taken_in: false, work }
    }

    /// Reads back the picture `target` holds as a PNG, between frames.
    pub fn read(gl: &Gl, renderer: &Rc<RefCell<WebGlRenderer>>, target: Rc<WebGlTarget>, picture: LastPicture) -> Self {
        let work = Rc::new(Work::default());
        work.read.set(true);
        Self::start(gl, renderer, &target, &work);
        Self { target, picture, taken_in: false, work }
    }

    /// Whether its draws are sent.
    pub fn sent(&self) -> bool {
        self.work.sent.get()
    }

    /// Whether its task is over (done, or ended at once: called off, or the context lost).
    pub fn over(&self) -> bool {
        self.work.done.get()
    }

    /// Whether a PNG is read after it (and not yet handed over).
    pub fn reads(&self) -> bool {
        self.work.read.get() && !self.work.done.get()
    }

    /// Whether a PNG was asked of it.
    pub fn asked_to_read(&self) -> bool {
        self.work.read.get()
    }

    /// Asks for a PNG after the draws; `false` when they are sent already (too late).
    pub fn read_too(&self) -> bool {
        if self.sent() {
            return false;
        }
        self.work.read.set(true);
        true
    }

    /// Calls it off unless its task has begun; `false` when it has (it then runs to its end).
    pub fn call_off(&self) -> bool {
        if self.sent() {
            return false;
        }
        self.work.called_off.set(true);
        self.work.draws.borrow_mut().take();
        true
    }

    /// The PNG read, once the task is over.
    pub fn take_png(&self) -> Option<Result<Vec<u8>, String>> {
        self.work.png.borrow_mut().take()
    }

    /// Starts the task: in a task of its own (after the frame that asks, and its commit:
    /// [`after_commit`]), sends the draws and the read, then waits for them on a fence and
    /// encodes the PNG.
    fn start(gl: &Gl, renderer: &Rc<RefCell<WebGlRenderer>>, target: &Rc<WebGlTarget>, work: &Rc<Work>) {
        let (gl, renderer, target, work) = (gl.clone(), Rc::clone(renderer), Rc::clone(target), Rc::clone(work));
        after_commit(async move {
            run(&gl, &renderer, &target, &work).await;
            if work.read.get() && !work.called_off.get() && work.png.borrow().is_none() {
                let lost = "the picture could not be read back: the WebGL2 context was lost".to_owned();
                *work.png.borrow_mut() = Some(Err(lost));
            }
            work.done.set(true);
        });
    }
}

/// A target made between frames. Its storage (a multisampled colour and depth buffer the size
/// of the view) costs SwiftShader 20–40 ms of the GPU process's time in the frame that makes
/// it, which after a window resize pushed that frame over 100 ms (benches/README.md): the
/// view's full picture for a new size is drawn between frames anyway, so its target is made
/// there too, in a task of its own (after the frame's commit, the next frame waiting for it);
/// so is the target of a still view's unseen reduced picture (the warm-up). The target a frame
/// shows is made in that frame, as it must be.
pub(super) struct MadeLater {
    /// The target's size.
    pub size: TargetSize,
    gl: Gl,
    state: Rc<Making>,
}

/// What the task of a [`MadeLater`] shares with the view.
#[derive(Default)]
struct Making {
    /// The target, once made and the GPU past its making (or why it could not be made).
    made: RefCell<Option<Result<Rc<WebGlTarget>, String>>>,
    /// Not wanted any more: the task makes nothing, or frees what it made.
    called_off: Cell<bool>,
}

impl MadeLater {
    /// Has `make` (a target of `size`) run between frames.
    pub fn start(gl: &Gl, size: TargetSize, make: impl FnOnce() -> Result<Rc<WebGlTarget>, String> + 'static) -> Self {
        let state = Rc::new(Making::default());
        let (task_gl, task_state) = (gl.clone(), Rc::clone(&state));
        after_commit(async move {
            if task_state.called_off.get() {
                return;
            }
            if task_gl.is_context_lost() {
                *task_state.made.borrow_mut() = Some(Err("the WebGL2 context was lost".to_owned()));
                return;
            }
            let made = make();
            wait_for_gpu(&task_gl).await;
            match made {
                Ok(target) if task_state.called_off.get() => target.delete(&task_gl),
                made => *task_state.made.borrow_mut() = Some(made),
            }
        });
        Self { size, gl: gl.clone(), state }
    }

    /// The target (or the error), once made.
    pub fn take(&self) -> Option<Result<Rc<WebGlTarget>, String>> {
        self.state.made.borrow_mut().take()
    }
}

impl Drop for MadeLater {
    /// A target no longer wanted (the view's size changed again, the view went) is not made,
    /// or freed once made.
    fn drop(&mut self) {
        self.state.called_off.set(true);
        if let Some(Ok(target)) = self.state.made.borrow_mut().take() {
            target.delete(&self.gl);
        }
    }
}

/// Runs `task` in a task of its own after the commit of the frame that asks (the pictures here,
/// and `app::loading`'s steps). The window's `jaclab-gpu-work` event carries `{work, start}` to
/// `web/main.js`: the promise of the task, and the function that lets it begin (the page calls
/// it when the frame's commit is past, cancels the event to say it will, and holds the app's
/// next frame until the promise has settled). Without the page's script it begins after a zero
/// timeout.
pub(super) fn after_commit(task: impl std::future::Future<Output = ()> + 'static) {
    let mut start = None;
    let go = js_sys::Promise::new(&mut |resolve, _| start = Some(resolve));
    let promise = wasm_bindgen_futures::future_to_promise(async move {
        let _ = wasm_bindgen_futures::JsFuture::from(go).await;
        task.await;
        Ok(JsValue::UNDEFINED)
    });
    let Some(start) = start else { return };
    let detail = js_sys::Object::new();
    let _ = js_sys::Reflect::set(&detail, &"work".into(), &promise);
    let _ = js_sys::Reflect::set(&detail, &"start".into(), &start);
    let init = web_sys::CustomEventInit::new();
    init.set_detail(&detail);
    init.set_cancelable(true);
    let taken = web_sys::window().is_some_and(|window| {
        web_sys::CustomEvent::new_with_event_init_dict("jaclab-gpu-work", &init)
            .is_ok_and(|event| window.dispatch_event(&event).is_ok_and(|not_cancelled| !not_cancelled))
    });
    // (No page script took it: after a zero timeout, a task after this one.)
    if !taken && let Some(window) = web_sys::window() {
        let _ = window.set_timeout_with_callback_and_timeout_and_arguments_0(&start, 0);
    }
}

/// The task's body (see [`Between::start`]).
async fn run(gl: &Gl, renderer: &RefCell<WebGlRenderer>, target: &WebGlTarget, work: &Work) {
    if work.called_off.get() || gl.is_context_lost() {
        return;
    }
    let list = work.draws.borrow_mut().take();
    if let Some(list) = list {
        // (The view never holds the renderer across tasks; a borrow that fails calls it off.)
        let Ok(renderer) = renderer.try_borrow() else {
            work.called_off.set(true);
            return;
        };
        renderer.draw_list(gl, target, &list);
    }
    work.sent.set(true);
    let read = work.read.get().then(|| target.start_read(gl));
    wait_for_gpu(gl).await;
    if let Some(read) = read {
        let png = read.and_then(|pending| pending.finish(gl)).and_then(|rgba| {
            let image = crate::render::RenderedImage {
                width: target.width,
                height: target.height,
                rgba,
                missing_meshes: Vec::new(),
            };
            image.png_quick().map_err(|e| e.to_string())
        });
        *work.png.borrow_mut() = Some(png);
    }
    mark_once();
}

/// Waits (in later tasks) until the GPU has done what was sent before (a fence; at most
/// [`FENCE_POLLS`] looks).
async fn wait_for_gpu(gl: &Gl) {
    let Some(fence) = gl.fence_sync(Gl::SYNC_GPU_COMMANDS_COMPLETE, 0) else { return };
    gl.flush();
    // (The page's copy of a fence's state changes only between tasks.)
    for _ in 0..FENCE_POLLS {
        let status = gl.get_sync_parameter(&fence, Gl::SYNC_STATUS).as_f64();
        if status == Some(f64::from(Gl::SIGNALED)) || gl.is_context_lost() {
            break;
        }
        next_task(FENCE_POLL_MS).await;
    }
    gl.delete_sync(Some(&fence));
}

/// A future that ends in a task of its own, `ms` milliseconds or more from now.
async fn next_task(ms: i32) {
    let timeout = js_sys::Promise::new(&mut |resolve, _| {
        if let Some(window) = web_sys::window() {
            let _ = window.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(timeout).await;
}

/// Marks `jaclab:picture-between-frames` on the page's timeline, the first time only (tests
/// read it).
fn mark_once() {
    thread_local! {
        static MARKED: Cell<bool> = const { Cell::new(false) };
    }
    if !MARKED.with(|m| m.replace(true))
        && let Some(performance) = web_sys::window().and_then(|w| w.performance())
    {
        let _ = performance.mark("jaclab:picture-between-frames");
    }
}
