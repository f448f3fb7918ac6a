//! Exploring singularities from the singularities panel: *snap to the nearest singularity*
//! (the arm moves there and back, the lost direction is drawn at the tool, the null-space
//! motion loops as a preview) and *self-motion* for chains with a null space (a slider and
//! *play* along the path that keeps the tool still, with its drift); and the workspace
//! overlay's cloud, sampled once per chain.

use eframe::egui;

use super::JaclabApp;
use crate::kinematics::self_motion::{SelfMotionOptions, Stop};
use crate::kinematics::snap::{SnapOptions, SnapSearch};
use crate::kinematics::{AnalysisOptions, RowSet};

/// Milliseconds of the snap search computed per frame.
pub const SNAP_SLICE_MS: f64 = 12.0;

/// Seconds the arm takes to move to the singular pose (or back).
pub const SNAP_SECONDS: f64 = 1.0;
/// Amplitude (rad, m) of the null-space preview at the singular pose.
const PREVIEW_AMPLITUDE: f64 = 0.25;
/// Seconds per loop of the preview.
const PREVIEW_PERIOD: f64 = 2.0;
/// With reduced motion a played self-motion path jumps this many poses every [`HELD_SECONDS`].
pub const JUMP_POSES: usize = 60;
/// How long reduced motion holds each pose it jumps to.
pub const HELD_SECONDS: f64 = 0.75;

/// Steps of the self-motion path each way, and their length.
const PATH_STEPS: usize = 300;
const PATH_STEP: f64 = 0.01;

/// A snap in progress or done: where it started, the singular pose, what it loses there.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapRun {
    /// The pose the snap started from.
    pub from: Vec<f64>,
    /// The nearest singular pose.
    pub to: Vec<f64>,
    /// `|to − from|` (rad, m).
    pub distance: f64,
    /// 0 at `from`, 1 at `to`.
    pub t: f64,
    /// +1 moving to the singular pose, −1 back, 0 still.
    pub heading: f64,
    /// The first lost task direction at `to`, as a twist `[v; ω]` (zeros for rows not analysed).
    pub lost: Option<[f64; 6]>,
    /// A null-space joint motion at `to` (for the preview).
    pub null: Option<Vec<f64>>,
    /// The null-space preview is playing.
    pub preview: bool,
    /// Seconds into the preview loop.
    pub phase: f64,
    /// The pose last written to the app (a pose changed by anything else ends the snap).
    pub shown: Vec<f64>,
}

impl SnapRun {
    /// The pose at the current point of the animation (smoothstep in time); with `held` (reduced
    /// motion) the null-space preview holds each end of its swing for half a loop instead of
    /// moving.
    pub fn pose(&self, held: bool) -> Vec<f64> {
        let s = self.t * self.t * (3.0 - 2.0 * self.t);
        let mut q: Vec<f64> = self.from.iter().zip(&self.to).map(|(a, b)| a + (b - a) * s).collect();
        if self.preview
            && self.t >= 1.0
            && let Some(n) = &self.null
        {
            let swing = if held {
                if self.phase < PREVIEW_PERIOD / 2.0 { 1.0 } else { -1.0 }
            } else {
                (std::f64::consts::TAU * self.phase / PREVIEW_PERIOD).sin()
            };
            let k = PREVIEW_AMPLITUDE * swing;
            for (x, dn) in q.iter_mut().zip(n) {
                *x += k * dn;
            }
        }
        q
    }
}

/// A self-motion path through the pose it was made at: poses one way reversed, the start, the
/// other way.
#[derive(Debug, Clone, PartialEq)]
pub struct SelfMotionPath {
    /// The rows held still.
    pub rows: RowSet,
    /// The poses along the path.
    pub poses: Vec<Vec<f64>>,
    /// The index of the pose shown.
    pub index: usize,
    /// Largest tool drift over the path (m, rad).
    pub drift: (f64, f64),
    /// Why each end stopped early, if it did.
    pub stops: [Option<Stop>; 2],
    /// Playing back and forth.
    pub playing: bool,
    /// +1 or −1 while playing.
    pub heading: i64,
    /// When (egui's clock, s) the last jump was made (reduced motion plays in [`HELD_SECONDS`]
    /// steps).
    pub clock: f64,
}

/// The workspace overlay's dots, kept while the chain and its task rows stay the same.
pub struct CloudCache {
    chain: crate::kinematics::Chain,
    rows: RowSet,
    dots: std::sync::Arc<Vec<crate::render::cloud::Dot>>,
}

impl JaclabApp {
    /// The dots of the `workspace` overlay for the robot shown (sampled once per chain, coloured
    /// by the manipulability of the task rows); none, and the reason in the error line, if
    /// sampling fails.
    pub(super) fn workspace_dots(&mut self) -> std::sync::Arc<Vec<crate::render::cloud::Dot>> {
        let rows = self.task_rows();
        if let Some(cache) = &self.cloud
            && cache.chain == self.robot.chain
            && cache.rows == rows
        {
            return cache.dots.clone();
        }
        let dots = match crate::render::cloud::overlay_dots(&self.robot.chain, rows) {
            Ok(dots) => std::sync::Arc::new(dots),
            Err(e) => {
                self.error = Some(format!("workspace cloud: {e}"));
                std::sync::Arc::new(Vec::new())
            }
        };
        self.cloud = Some(CloudCache { chain: self.robot.chain.clone(), rows, dots: dots.clone() });
        dots
    }

    /// Snaps to the nearest singular pose of the task rows: searches for it (a slice of at most
    /// [`SNAP_SLICE_MS`] now and in each frame after, so the page's thread is never blocked for
    /// long: a UR5 takes about 0.1 s, a Panda more) and starts moving there once it is found.
    pub fn start_snap(&mut self) {
        let rows = self.task_rows();
        let options = SnapOptions { rows, ..Default::default() };
        match SnapSearch::new(&self.robot.chain, &self.state.q, &options) {
            Ok(search) => {
                self.snap = None;
                self.snap_search = Some(search);
                self.continue_snap_search();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// The snap search's progress (0 to 1) while it runs.
    pub(super) fn snap_search_progress(&self) -> Option<f64> {
        self.snap_search.as_ref().map(SnapSearch::progress)
    }

    /// Computes the next slice of the snap search; once it is done, starts the snap.
    pub(super) fn continue_snap_search(&mut self) {
        let Some(search) = self.snap_search.as_mut() else { return };
        // A pose changed meanwhile (a slider, a link) ends the search: its answer would be stale.
        if search.start() != self.state.q.as_slice() || search.chain_dofs() != self.robot.chain.dof_count() {
            self.snap_search = None;
            return;
        }
        let until = super::map_panel::now_ms() + SNAP_SLICE_MS;
        loop {
            match search.step() {
                Ok(true) if super::map_panel::now_ms() < until => {}
                Ok(true) => {
                    if let Some(ctx) = &self.ctx {
                        ctx.request_repaint();
                    }
                    return;
                }
                Ok(false) => break,
                Err(e) => {
                    self.error = Some(e.to_string());
                    self.snap_search = None;
                    return;
                }
            }
        }
        let rows = search.rows();
        let found = search.result().flatten();
        self.snap_search = None;
        match found {
            Some(snap) => {
                let chain = &self.robot.chain;
                let analysis = chain.analyze(&snap.q, &AnalysisOptions { rows, ..Default::default() }).ok();
                let lost = analysis.as_ref().and_then(|a| a.lost_directions.first()).map(|d| {
                    let (start, _) = rows.range();
                    let mut twist = [0.0; 6];
                    for (k, x) in d.iter().enumerate() {
                        twist[start + k] = *x;
                    }
                    twist
                });
                let null = analysis.and_then(|a| a.null_space.into_iter().next());
                self.self_motion = None;
                self.snap = Some(SnapRun {
                    from: self.state.q.clone(),
                    distance: snap.distance,
                    to: snap.q,
                    t: 0.0,
                    heading: 1.0,
                    lost,
                    null,
                    preview: false,
                    phase: 0.0,
                    shown: self.state.q.clone(),
                });
                self.error = None;
                if let Some(ctx) = &self.ctx {
                    ctx.request_repaint();
                }
            }
            None => {
                self.error = Some(format!("no singular pose of the {} rows within the joint limits", rows.name()));
            }
        }
    }

    /// Moves the snap animation and the self-motion play on by the frame's time.
    pub(super) fn animate_explore(&mut self, ctx: &egui::Context) {
        self.continue_snap_search();
        let dt = f64::from(ctx.input(|i| i.stable_dt)).min(0.1);
        let reduce = self.display.reduce_motion;
        if let Some(run) = &mut self.snap {
            // A pose changed by hand ends the snap (its arrow would describe another pose).
            if self.state.q != run.shown {
                self.snap = None;
            } else {
                let moving = run.heading != 0.0 || run.preview;
                if run.heading != 0.0 {
                    // Reduced motion: the snap lands at once.
                    let step = if reduce { 1.0 } else { dt / SNAP_SECONDS };
                    run.t = (run.t + run.heading * step).clamp(0.0, 1.0);
                    if run.t <= 0.0 || run.t >= 1.0 {
                        run.heading = 0.0;
                    }
                } else if run.preview {
                    run.phase = (run.phase + dt) % PREVIEW_PERIOD;
                }
                // The null-space preview swings about a pose that can sit on a joint limit: it
                // stops there (found by the UI event storm: a snapped pose at −π swung to −3.176).
                let mut shown = run.pose(reduce);
                for (x, dof) in shown.iter_mut().zip(self.robot.chain.dofs()) {
                    if let Some(l) = dof.limits {
                        *x = x.max(l.lower).min(l.upper);
                    }
                }
                run.shown = shown;
                self.state.q = run.shown.clone();
                if moving {
                    ctx.request_repaint();
                }
            }
        }
        if let Some(path) = &mut self.self_motion {
            if self.state.q != path.poses[path.index] {
                self.self_motion = None;
            } else if path.playing {
                let last = path.poses.len() - 1;
                // Reduced motion: a jump of JUMP_POSES every HELD_SECONDS, not a pose a frame.
                let stride = if reduce { JUMP_POSES as i64 } else { 1 };
                let now = ctx.input(|i| i.time);
                if !reduce || now - path.clock >= HELD_SECONDS {
                    path.clock = now;
                    let next = path.index as i64 + path.heading * stride;
                    if next < 0 || next > last as i64 {
                        path.heading = -path.heading;
                        path.index = next.clamp(0, last as i64) as usize;
                    } else {
                        path.index = next as usize;
                    }
                    self.state.q = path.poses[path.index].clone();
                }
                if reduce {
                    let wait = (HELD_SECONDS - (now - path.clock)).max(0.0);
                    ctx.request_repaint_after(std::time::Duration::from_secs_f64(wait));
                } else {
                    ctx.request_repaint();
                }
            }
        }
    }

    /// The self-motion path through the current pose, holding `rows`.
    pub fn start_self_motion(&mut self, rows: RowSet) {
        let chain = &self.robot.chain;
        let walk = |direction: f64| {
            chain.self_motion(
                &self.state.q,
                &SelfMotionOptions { rows, steps: PATH_STEPS, step: PATH_STEP, direction, ..Default::default() },
            )
        };
        match (walk(-1.0), walk(1.0)) {
            (Ok(back), Ok(ahead)) => {
                let mut poses: Vec<Vec<f64>> = back.q.into_iter().rev().collect();
                let index = poses.len() - 1;
                poses.extend(ahead.q.into_iter().skip(1));
                self.snap = None;
                self.self_motion = Some(SelfMotionPath {
                    rows,
                    poses,
                    index,
                    drift: (
                        back.position_drift.max(ahead.position_drift),
                        back.orientation_drift.max(ahead.orientation_drift),
                    ),
                    stops: [back.stopped, ahead.stopped],
                    playing: false,
                    heading: 1,
                    clock: 0.0,
                });
                self.error = None;
            }
            (Err(e), _) | (_, Err(e)) => self.error = Some(e.to_string()),
        }
    }

    /// The explore section of the singularities panel.
    pub(super) fn explore_section(&mut self, ui: &mut egui::Ui) {
        ui.separator();
        ui.label(egui::RichText::new("Explore").strong());
        ui.horizontal_wrapped(|ui| {
            if ui
                .button("snap to nearest singularity")
                .on_hover_text("walk to the nearest singular pose in joint space, within the limits")
                .clicked()
            {
                self.start_snap();
            }
            if let Some(progress) = self.snap_search_progress() {
                ui.add(egui::ProgressBar::new(progress as f32).desired_width(90.0).text("searching…"))
                    .on_hover_text("the nearest singular pose is being searched for, a slice per frame");
            }
            let mut open = self.map.is_some();
            if ui.toggle_value(&mut open, "manipulability map").changed() {
                self.map = open.then(|| super::map_panel::MapView::new(&self.robot.chain));
            }
        });
        if let Some(run) = &mut self.snap {
            ui.label(format!("nearest singular pose: {:.4} away (rad, m, joint space)", run.distance));
            ui.horizontal(|ui| {
                if ui.add_enabled(run.t > 0.0, egui::Button::new("back")).clicked() {
                    run.heading = -1.0;
                    run.preview = false;
                }
                if ui.add_enabled(run.t < 1.0, egui::Button::new("to the singularity")).clicked() {
                    run.heading = 1.0;
                }
                if run.t >= 1.0 && run.null.is_some() {
                    ui.checkbox(&mut run.preview, "null-space motion");
                }
            });
            if run.t >= 1.0 {
                if let Some(d) = run.lost {
                    ui.label(format!(
                        "lost direction [v; ω] (red arrow at the tool): [{}]",
                        d.iter().map(|x| format!("{x:+.3}")).collect::<Vec<_>>().join(", ")
                    ));
                }
                if run.null.is_none() {
                    ui.label("no null-space motion at this pose (the chain has as many joints as rows and loses rank only in the task)");
                }
            }
        }
        // Offered where a null space can exist: more joints than rows, or the robot's own task
        // rows (a planar arm's linear rows have a zero vz row).
        let task = self.task_rows();
        let mut rows_choice = None;
        ui.horizontal_wrapped(|ui| {
            ui.label("self-motion, holding");
            for rows in [RowSet::All, RowSet::Linear] {
                let enabled = self.robot.chain.dof_count() > rows.range().1 || rows == task;
                let label = if rows == RowSet::All { "the tool pose" } else { "the tool position" };
                if ui.add_enabled(enabled, egui::Button::new(label)).clicked() {
                    rows_choice = Some(rows);
                }
            }
        });
        if let Some(rows) = rows_choice {
            self.start_self_motion(rows);
        }
        if let Some(path) = &mut self.self_motion {
            let last = path.poses.len() - 1;
            let mut index = path.index;
            ui.horizontal(|ui| {
                let slider = egui::Slider::new(&mut index, 0..=last).show_value(false).text("along the null space");
                if ui.add(slider).changed() {
                    path.playing = false;
                }
                let label = if path.playing { "pause" } else { "play" };
                if ui.button(label).clicked() {
                    path.playing = !path.playing;
                }
            });
            if index != path.index {
                path.index = index;
                self.state.q = path.poses[index].clone();
            }
            ui.label(format!(
                "the tool stays put: drift ≤ {:.1e} m, {:.1e} rad over {} poses ({} rows)",
                path.drift.0,
                path.drift.1,
                path.poses.len(),
                path.rows.name()
            ));
            for (end, stop) in ["one end", "the other end"].iter().zip(&path.stops) {
                match stop {
                    Some(Stop::JointLimit(name)) => {
                        ui.label(format!("{end} stops at the limit of {name}"));
                    }
                    Some(Stop::Singular) => {
                        ui.label(format!("{end} stops at a singularity"));
                    }
                    None => {}
                }
            }
        }
    }
}
