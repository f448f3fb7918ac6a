//! An upload taken in a step per frame: files or a folder opened or dropped in the web page, or
//! given to `window.jaclab.open`, are handed over at once (`web::jaclab_open_files`), and their
//! zip entries unpacked a few megabytes a frame ([`crate::robots::files::FileSetBuilder`]);
//! once every file is in, the set opens as the robot ([`JaclabApp::open_files`]). The page
//! answers meanwhile, the view says how far it is, and `state().loading` counts the upload.

use eframe::egui;

use super::JaclabApp;
use crate::robots::files::FileSetBuilder;

/// Bytes of zip entries unpacked a frame (always at least one entry). Universal Robots'
/// description as a zip (7.9 MB packed, 25 MB unpacked) was one task of 350–400 ms unpacked at
/// once; 2 MB a frame gave frames of 105–140 ms on the WebGL2 page under SwiftShader, whose
/// frame costs 60–70 ms before any unpacking (egui's pass and the canvas read back for the
/// compositor), so a frame unpacks 1 MB (`web/tests/upload.mjs`, benches/README.md). (A time
/// budget of 15 ms a frame, in steps of 256 KiB, measured worse: an entry is unpacked whole, so
/// the last step of a frame overran it.)
pub const UNZIP_BYTES_PER_FRAME: u64 = 1 << 20;

impl JaclabApp {
    /// Starts taking in `files` (an upload still being taken in is dropped for it).
    pub fn start_upload(&mut self, files: FileSetBuilder) {
        self.upload = Some(files);
    }

    /// Takes the next step of the upload being taken in, and opens it once it is all in (a
    /// bad file is the app's error, and the robot shown stays).
    pub(crate) fn continue_upload(&mut self, ctx: &egui::Context) {
        let Some(files) = self.upload.as_mut() else { return };
        ctx.request_repaint();
        match files.step(UNZIP_BYTES_PER_FRAME) {
            Ok(false) => {}
            Ok(true) => {
                if let Some(files) = self.upload.take() {
                    // (A refusal is already the app's error.)
                    let _ = self.open_files(files.finish());
                }
            }
            Err(e) => {
                self.error = Some(format!("could not open '{}': {e}", files.name()));
                self.upload = None;
            }
        }
    }

    /// What the view says while an upload is taken in.
    pub(crate) fn upload_progress(&self) -> Option<String> {
        self.upload.as_ref().map(|files| format!("opening {}: {} files so far", files.name(), files.files_in()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_zip() -> Vec<u8> {
        std::fs::read(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/meshbot.zip")).unwrap()
    }

    #[test]
    fn an_upload_opens_after_its_steps_and_a_bad_one_keeps_the_robot() {
        let ctx = egui::Context::default();
        let mut app = JaclabApp::headless().unwrap();
        let mut files = FileSetBuilder::new("meshbot.zip");
        files.push("meshbot.zip", sample_zip());
        app.start_upload(files);
        assert!(app.upload_progress().is_some_and(|p| p.starts_with("opening meshbot.zip: 0 files")));
        let mut frames = 0;
        while app.upload.is_some() && frames < 100 {
            app.continue_upload(&ctx);
            frames += 1;
        }
        assert_eq!(frames, 1, "a small zip is in at the first frame");
        assert_eq!(app.state.robot, "upload:meshbot.zip");
        assert_eq!(app.robot.chain.dof_count(), 3);
        assert!(app.upload_progress().is_none());

        let mut bad = FileSetBuilder::new("bad.zip");
        bad.push("bad.zip", b"PK not really".to_vec());
        app.start_upload(bad);
        app.continue_upload(&ctx);
        assert!(app.upload.is_none());
        assert_eq!(app.state.robot, "upload:meshbot.zip", "the robot shown stays");
        let error = app.error.clone().unwrap_or_default();
        assert!(error.starts_with("could not open 'bad.zip': bad.zip: not a readable zip archive"), "{error}");
    }
}
