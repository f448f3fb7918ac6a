//! The app's side of the course page ([`super::course`]): progress read from and written to
//! the browser's storage (`localStorage`, key `jaclab:progress:` + the lesson's id; nothing is
//! stored natively), the events posted to the embedding page each frame, and the page's
//! commands applied with `set()`'s checks.

use super::JaclabApp;
use super::course::{Command, Progress};

/// The storage key of a lesson's progress.
fn key(id: &str) -> String {
    format!("jaclab:progress:{id}")
}

/// The stored progress of the lesson `id` of `steps` steps (web), if any and still valid.
pub(super) fn load_progress(id: &str, steps: usize) -> Option<Progress> {
    #[cfg(target_arch = "wasm32")]
    {
        let text = super::web::storage_get(&key(id))?;
        let value: serde_json::Value = serde_json::from_str(&text).ok()?;
        Progress::from_json(&value, steps)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = (key(id), steps);
        None
    }
}

impl JaclabApp {
    /// Writes the open lesson's progress to the browser's storage (web).
    pub(super) fn save_progress(&self) {
        #[cfg(target_arch = "wasm32")]
        if let Some((id, progress)) = &self.course.lesson {
            super::web::storage_set(&key(id), &progress.to_json().to_string());
        }
    }

    /// *reset progress*: forgets the steps seen and the answers given (and the stored copy),
    /// and goes back to step 1.
    pub fn reset_progress(&mut self) {
        self.course.reset();
        #[cfg(target_arch = "wasm32")]
        if let Some((id, _)) = &self.course.lesson {
            super::web::storage_remove(&key(id));
        }
        if let Some(run) = self.lesson.as_mut() {
            run.verdict = None;
            run.typed.clear();
        }
        if self.lesson.is_some() {
            let _ = self.go_to_step(1);
        }
    }

    /// The events made for the course page and not yet taken (natively nothing posts them; tests
    /// read them here).
    pub fn take_course_events(&mut self) -> Vec<serde_json::Value> {
        self.course.take_events()
    }

    /// A message posted to the app from `origin` (its `data` as JSON): a command from an
    /// allowed course page is applied with `set()`'s checks; anything else is ignored.
    pub fn course_message(&mut self, origin: &str, data: &serde_json::Value) {
        let step = self.lesson.as_ref().map_or(0, |r| r.step);
        let outcome = match self.course.read_command(origin, data) {
            None => return,
            Some(Err(e)) => Err(e),
            Some(Ok(Command::Set(json))) => self.set_json(&json),
            Some(Ok(Command::Goto(k))) => self.go_to_step(k),
        };
        if let Err(e) = outcome {
            self.course.refused(step, &e);
        }
        if let Some(ctx) = &self.ctx {
            ctx.request_repaint();
        }
    }

    /// Once a frame: `jaclab:ready` when the lesson's first picture has been painted
    /// (`picture_painted`, as `data-status`), the page's messages in, the events out (web).
    pub(super) fn exchange_course(&mut self) {
        if self.ctx.as_ref().is_some_and(|ctx| self.picture_painted(ctx))
            && let Some(run) = &self.lesson
            && !self.course.ready_told()
        {
            let step = run.step;
            self.course.ready(step);
            self.save_progress();
        }
        #[cfg(target_arch = "wasm32")]
        {
            for (origin, data) in super::web::take_messages() {
                self.course_message(&origin, &data);
            }
            let events = self.course.take_events();
            super::web::post_to_parent(&events, &self.course.hosts);
        }
    }
}
