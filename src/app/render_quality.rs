//! How much the 3-D view draws per frame, for the machine it runs on. Where the browser (or
//! the native app) renders on the CPU — SwiftShader in Chromium without GPU acceleration, Mesa's
//! llvmpipe: virtual desktops, remote labs, virtual machines, a blocklisted GPU — every pixel
//! costs, and a frame of the full picture takes a fifth of a second or more (benches/README.md).
//! There, while the view moves (a drag, a scroll, a snap or a played motion), the picture is
//! drawn at a lower resolution and smoothly scaled up; a moment after it stops, the full
//! picture is drawn once (progressive refinement, as map viewers do). A still picture, an
//! exported PNG and every picture on a GPU are the full one.
//!
//! The user can override the choice in the *keys and display* window, and a link can carry
//! `quality=full` (never reduced) or `quality=fast` (reduced while moving on any machine);
//! `auto` (the default) reduces only on a software renderer. `state().display.quality`
//! reports the choice, whether the renderer is software and what the last frame drew.

/// Whether a GPU's renderer string (WebGL's unmasked renderer, an adapter's name) names a
/// software rasteriser: SwiftShader, llvmpipe/lavapipe/softpipe, Microsoft's Basic Render Driver
/// (WARP), or a renderer that says "software". (web/main.js tests a WebGPU adapter's names for
/// the same words.)
pub fn names_software_renderer(renderer: &str) -> bool {
    let r = renderer.to_lowercase();
    ["swiftshader", "llvmpipe", "lavapipe", "softpipe", "software", "basic render driver"].iter().any(|n| r.contains(n))
}

/// Whether a WebGL2 context draws on the CPU: its unmasked renderer (WEBGL_debug_renderer_info)
/// names a software rasteriser ([`names_software_renderer`]). A browser that hides the
/// renderer counts as a GPU.
#[cfg(all(target_arch = "wasm32", feature = "webgl"))]
pub fn webgl2_is_software(gl: &web_sys::WebGl2RenderingContext) -> bool {
    const UNMASKED_RENDERER_WEBGL: u32 = 0x9246;
    let renderer = gl
        .get_extension("WEBGL_debug_renderer_info")
        .ok()
        .flatten()
        .and_then(|_| gl.get_parameter(UNMASKED_RENDERER_WEBGL).ok())
        .and_then(|v| v.as_string())
        .unwrap_or_default();
    names_software_renderer(&renderer)
}

/// The choice of the user (or the link).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QualityChoice {
    /// Reduced while moving on a software renderer only.
    #[default]
    Auto,
    /// Never reduced.
    Full,
    /// Reduced while moving, on any renderer.
    Fast,
}

impl QualityChoice {
    /// Every choice, in the order offered.
    pub const ALL: [Self; 3] = [Self::Auto, Self::Full, Self::Fast];

    /// The name in links and `state()`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Full => "full",
            Self::Fast => "fast",
        }
    }

    /// The choice named `text`.
    pub fn parse(text: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == text.trim())
    }

    /// Its label in the display window.
    pub fn label(self) -> &'static str {
        match self {
            Self::Auto => "automatic",
            Self::Full => "always full",
            Self::Fast => "lower while moving",
        }
    }
}

/// Render pixels per point of a moving view when reduced (at most half the screen's density):
/// 0.5 on a desktop screen, 0.75 on a phone's (a quarter of its pixels in each direction).
pub const MOVING_PIXELS_PER_POINT: f32 = 0.75;

/// Seconds the view stays reduced after it last moved, so that the full picture is not drawn
/// between two moves of one gesture (nor in the frame that answers the pointer's release).
pub const SETTLE_SECONDS: f64 = 0.3;

/// Seconds a view stays still before its reduced picture is first drawn, unseen, into the
/// target kept for it (`Viewport::warm`): the first drag then finds the target made and, in
/// SwiftShader, the pipelines for one sample compiled, instead of paying for both in the frame
/// that answers the press. Late enough not to add to start-up's first frames, nor to the frames
/// that answer a page's first changes (tried at 0.1 s: layout.mjs's resizes each waited behind a
/// warm-up, 5–6 tasks over 100 ms on WebGL2 against 1–3; benches/README.md).
pub const WARM_AFTER_SECONDS: f64 = 0.5;

/// The view's quality state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RenderQuality {
    /// What the user chose.
    pub choice: QualityChoice,
    /// The renderer draws on the CPU (found when the view was made).
    pub software: bool,
    /// When the view last moved (egui's input time, seconds).
    last_moved: Option<f64>,
    /// When the first frame was drawn (egui's input time, seconds).
    first_frame: Option<f64>,
    /// The render scale of the last frame (1 = the screen's pixels).
    pub last_scale: f32,
}

impl RenderQuality {
    /// Whether a moving view is reduced.
    pub fn reduces(&self) -> bool {
        match self.choice {
            QualityChoice::Auto => self.software,
            QualityChoice::Full => false,
            QualityChoice::Fast => true,
        }
    }

    /// This frame's render scale (render pixels per screen pixel) for a view that is `moving`
    /// at time `now` on a screen of `pixels_per_point`, and when to draw again to refine it
    /// (seconds from now; `None` when the picture is the full one). `full` forces the full
    /// picture (a PNG is being made).
    pub fn frame(&mut self, moving: bool, now: f64, pixels_per_point: f32, full: bool) -> (f32, Option<f64>) {
        if moving {
            self.last_moved = Some(now);
        }
        self.first_frame.get_or_insert(now);
        let settling = self.last_moved.map(|t| now - t).filter(|&dt| (0.0..SETTLE_SECONDS).contains(&dt));
        let scale = match settling {
            Some(_) if !full => self.moving_scale(now, pixels_per_point).map_or(1.0, |(scale, _)| scale),
            _ => 1.0,
        };
        self.last_scale = scale;
        let refine = (scale < 1.0).then(|| SETTLE_SECONDS - settling.unwrap_or(0.0));
        (scale, refine)
    }

    /// The render scale a moving view gets on a screen of `pixels_per_point` and how long
    /// (seconds) the view has been still at `now` (since the first frame when it never moved);
    /// `None` where a moving view is not reduced.
    pub fn moving_scale(&self, now: f64, pixels_per_point: f32) -> Option<(f32, f64)> {
        let still = now - self.last_moved.or(self.first_frame).unwrap_or(now);
        self.reduces().then(|| ((MOVING_PIXELS_PER_POINT / pixels_per_point.max(0.01)).min(0.5), still))
    }

    /// The link's part when the choice is not the default (`&quality=…`).
    pub fn hash_part(&self) -> String {
        match self.choice {
            QualityChoice::Auto => String::new(),
            other => format!("&quality={}", other.name()),
        }
    }

    /// Its part of the display section of the keys and display window.
    pub fn ui(&mut self, ui: &mut eframe::egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label("3-D view while it moves");
            for choice in QualityChoice::ALL {
                ui.radio_value(&mut self.choice, choice, choice.label());
            }
        })
        .response
        .on_hover_text(if self.software {
            "this browser draws on the CPU: automatic draws a moving view at a lower resolution"
        } else {
            "this browser draws on a GPU: automatic keeps the full picture"
        });
    }

    /// `state().display.quality`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "choice": self.choice.name(),
            "software_renderer": self.software,
            "reduces_while_moving": self.reduces(),
            "last_render_scale": self.last_scale,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_moving_view_is_reduced_only_where_chosen_and_refined_after_it_settles() {
        let mut gpu = RenderQuality { software: false, ..Default::default() };
        assert_eq!(gpu.frame(true, 1.0, 1.0, false), (1.0, None));
        let mut cpu = RenderQuality { software: true, ..Default::default() };
        assert_eq!(cpu.frame(false, 0.5, 1.0, false), (1.0, None), "still: full");
        assert_eq!(cpu.frame(true, 1.0, 1.0, false), (0.5, Some(SETTLE_SECONDS)));
        let (scale, refine) = cpu.frame(false, 1.1, 1.0, false);
        assert_eq!(scale, 0.5, "just released: still reduced");
        assert!((refine.unwrap() - (SETTLE_SECONDS - 0.1)).abs() < 1e-9);
        assert_eq!(cpu.frame(false, 1.0 + SETTLE_SECONDS, 1.0, false), (1.0, None), "settled: full");
        // A phone's 3 pixels per point: a quarter of them in each direction.
        assert_eq!(cpu.frame(true, 2.0, 3.0, false).0, 0.25);
        assert_eq!(cpu.frame(true, 2.1, 3.0, true).0, 1.0, "a PNG is full");
        cpu.choice = QualityChoice::Full;
        assert_eq!(cpu.frame(true, 3.0, 1.0, false), (1.0, None));
        gpu.choice = QualityChoice::Fast;
        assert_eq!(gpu.frame(true, 3.0, 1.0, false).0, 0.5);
    }

    #[test]
    fn a_reduced_views_stillness_is_counted_from_its_last_move_or_first_frame() {
        let mut gpu = RenderQuality { software: false, ..Default::default() };
        gpu.frame(false, 1.0, 1.0, false);
        assert_eq!(gpu.moving_scale(2.0, 1.0), None, "a GPU's moving view is not reduced");
        let mut cpu = RenderQuality { software: true, ..Default::default() };
        assert_eq!(cpu.moving_scale(5.0, 1.0), Some((0.5, 0.0)), "before any frame: still for no time");
        cpu.frame(false, 1.0, 1.0, false);
        assert_eq!(cpu.moving_scale(1.25, 1.0), Some((0.5, 0.25)), "from the first frame");
        cpu.frame(true, 2.0, 1.0, false);
        assert_eq!(cpu.moving_scale(2.5, 3.0), Some((0.25, 0.5)), "from the last move");
    }

    #[test]
    fn software_renderers_are_named() {
        for software in [
            "ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device (Subzero) (0x0000C0DE)), SwiftShader driver)",
            "llvmpipe (LLVM 15.0.6, 256 bits)",
            "ANGLE (Microsoft, Microsoft Basic Render Driver Direct3D11 vs_5_0 ps_5_0, D3D11)",
        ] {
            assert!(names_software_renderer(software), "{software}");
        }
        for gpu in
            ["ANGLE (NVIDIA, NVIDIA GeForce RTX 3060 Direct3D11 vs_5_0 ps_5_0, D3D11)", "Apple M2", "Mali-G78", ""]
        {
            assert!(!names_software_renderer(gpu), "{gpu}");
        }
    }

    #[test]
    fn choices_round_trip_through_links() {
        for choice in QualityChoice::ALL {
            assert_eq!(QualityChoice::parse(choice.name()), Some(choice));
        }
        assert_eq!(QualityChoice::parse("ultra"), None);
        let q = RenderQuality { choice: QualityChoice::Full, ..Default::default() };
        assert_eq!(q.hash_part(), "&quality=full");
        assert_eq!(RenderQuality::default().hash_part(), "");
    }
}
