//! The messages of the polite live region, rate-limited: while a slider is dragged the rank can
//! flip many times a second, and a screen reader should hear the newest state, not a queue.

/// The shortest time between two announcements (seconds). A message said meanwhile waits, and
/// only the newest waiting one is said when the time is up.
pub const MIN_INTERVAL: f64 = 1.0;

/// What the live region says, and what waits to be said.
#[derive(Debug, Clone, Default)]
pub struct Announcer {
    /// The text in the live region now.
    shown: String,
    /// When it was shown (seconds, the app's clock).
    shown_at: Option<f64>,
    /// The newest message not shown yet.
    waiting: Option<String>,
}

impl Announcer {
    /// Asks for `message` to be said.
    pub fn say(&mut self, message: impl Into<String>) {
        self.waiting = Some(message.into());
    }

    /// Shows the waiting message if [`MIN_INTERVAL`] has passed at `now` (seconds); returns the
    /// seconds until it may be shown otherwise (the app asks for a repaint then).
    pub fn tick(&mut self, now: f64) -> Option<f64> {
        self.waiting.as_ref()?;
        let due = self.shown_at.map_or(now, |t| t + MIN_INTERVAL);
        if now + 1e-9 < due {
            return Some(due - now);
        }
        if let Some(message) = self.waiting.take() {
            // The same words twice in a row change the region's text only with a trailing space
            // (not read), so the screen reader hears them again.
            self.shown = if message == self.shown.trim_end() && !self.shown.ends_with(' ') {
                format!("{message} ")
            } else {
                message
            };
            self.shown_at = Some(now);
        }
        None
    }

    /// The live region's text now.
    pub fn shown(&self) -> &str {
        &self.shown
    }

    /// The message waiting to be said, if any.
    pub fn waiting(&self) -> Option<&str> {
        self.waiting.as_deref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_rate_limited_and_the_newest_wins() {
        let mut a = Announcer::default();
        a.say("rank 5 of 6");
        assert_eq!(a.tick(0.0), None);
        assert_eq!(a.shown(), "rank 5 of 6");
        a.say("rank 6 of 6: regular again");
        a.say("rank 5 of 6 again");
        assert_eq!(a.tick(0.25), Some(0.75));
        assert_eq!(a.shown(), "rank 5 of 6");
        assert_eq!(a.tick(1.0), None);
        assert_eq!(a.shown(), "rank 5 of 6 again", "the newest waiting message, the older one dropped");
        assert_eq!(a.tick(5.0), None, "nothing waits");
        a.say("rank 5 of 6 again");
        a.tick(6.0);
        assert_eq!(a.shown(), "rank 5 of 6 again ", "a repeat changes the region's text so it is read");
    }
}
