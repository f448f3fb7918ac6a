//! Where the app's loading work runs. An upload being taken in (`upload`: a zip unpacked a
//! megabyte at a time) and mesh files being read (`render::mesh_library`: files read whole up to
//! half a megabyte, a slice of a big one, or a big mesh's stand-in) advance a step at a time.
//! Natively and on the WebGPU page a step is taken in each frame. On the WebGL2 page with a
//! software renderer, where Chromium copies every frame back on the page's thread (60–70 ms of a
//! frame under SwiftShader before any work, benches/README.md), a frame with a step passed
//! 100 ms: there the frame takes none, and the mesh library reads nothing when the scene asks
//! for a mesh ([`crate::render::mesh_library::MeshLibrary::defer_reads`]); the step runs in a
//! task of its own after the frame's commit (`view_webgl_between::after_commit`, which also
//! holds the next frame until it is done), and the next frame shows what it read.

use eframe::egui;

use super::JaclabApp;

impl JaclabApp {
    /// Whether loading steps run between frames (see the module).
    pub(super) fn loads_between_frames(&self) -> bool {
        self.viewport.as_ref().is_some_and(super::viewport::Viewport::loads_between_frames)
    }

    /// The frame's part: the upload's next step (the mesh library's is taken by the view,
    /// before it builds its scene), or, where loading runs between frames, a step asked for
    /// after this frame while there is one to take.
    pub(super) fn load_in_frame(&mut self, ctx: &egui::Context) {
        if !self.loads_between_frames() {
            self.continue_upload(ctx);
            return;
        }
        if self.upload.is_some() || self.library.pending() {
            #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
            between::ask(ctx);
        }
    }

    /// A step between frames: the upload's and the mesh library's (the task that takes it asks
    /// for the frame that shows it).
    #[cfg(all(target_arch = "wasm32", feature = "webgl"))]
    fn load_step(&mut self, ctx: &egui::Context) {
        self.continue_upload(ctx);
        self.library.advance();
    }
}

/// The task between two frames (the WebGL2 page).
#[cfg(all(target_arch = "wasm32", feature = "webgl"))]
mod between {
    use std::cell::Cell;

    use eframe::egui;

    thread_local! {
        /// A step has been asked for and has not run yet.
        static ASKED: Cell<bool> = const { Cell::new(false) };
    }

    /// Asks for a loading step in a task after this frame, unless one is on its way.
    pub(super) fn ask(ctx: &egui::Context) {
        if ASKED.with(|a| a.replace(true)) {
            return;
        }
        let ctx = ctx.clone();
        super::super::view_webgl_between::after_commit(async move {
            // (An app busy in a frame — never between frames — takes the step in a later task.)
            super::super::web::with_running_app(|app| app.load_step(&ctx));
            ASKED.with(|a| a.set(false));
            // The frame that shows the step (or, where the app was busy, asks for it again).
            ctx.request_repaint();
        });
    }
}
